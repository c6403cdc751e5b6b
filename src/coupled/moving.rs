//! The moving-texture time window, shared by `cimt ehl --transient` (line and area models)
//! and the coupled loop's moving line model: how long the warm-up and the window last, and
//! each textured flank's heights over the flank coordinates that pass the domain in that time.

use crate::error::Result;
use crate::lubrication::line::{CouetteScheme, LineSolverSettings};
use crate::problem::Problem;
use crate::texture::{MapGrid, TextureSpec};

use super::flank_grid::{flank_spacing, sample_clamped};

/// Window duration, s: the time the slowest textured flank needs to carry one profile period
/// past the contact (a flank at rest is floored at 1e-3 `u_e`), and with both flanks
/// textured at least one beat period ([`beat_period`], at most the warm-up), or one transit
/// of the domain of length `domain` (m) at the entrainment speed `u_e` (m/s) for dimples,
/// other patterns and smooth pairs; for a single feature (`mourier-dimple`) one transit of
/// the domain at the slowest textured flank's speed. `u` are the surface speeds of the pinion
/// and the gear, m/s.
pub(crate) fn duration(
    problem: &Problem,
    textured: bool,
    u: [f64; 2],
    ue: f64,
    domain: f64,
) -> f64 {
    let (p_on, g_on) = problem.textured_flanks();
    let pass = |len: f64, u: f64| len / u.abs().max(1e-3 * ue);
    if textured && matches!(problem.texture.spec, TextureSpec::MourierDimple { .. }) {
        // A single feature: until a point of the slowest textured flank has crossed the
        // domain (a dimple started at the inlet has then left it).
        return [(p_on, u[0]), (g_on, u[1])]
            .iter()
            .filter(|f| f.0)
            .map(|f| pass(domain, f.1))
            .fold(0.0, f64::max);
    }
    match problem.texture.spec.profile_period().filter(|_| textured) {
        Some(l) => {
            let period = [(p_on, u[0]), (g_on, u[1])]
                .iter()
                .filter(|f| f.0)
                .map(|f| pass(l, f.1))
                .fold(0.0, f64::max);
            let beat = beat_period(problem, u).map_or(0.0, |b| b.min(warmup(u, ue, domain)));
            period.max(beat)
        }
        None => pass(domain, ue),
    }
}

/// Beat period of two textured flanks, s: the time `L / |u1 - u2|` in which the flanks slide
/// one profile period `L` over each other, so that the film has seen every relative phase of
/// the two textures (infinite without sliding); None unless both flanks carry a texture with
/// a profile period. A window shorter than this averages over only part of the relative
/// phases, set by where the textures start rather than by the physics (`docs/model.md` §7).
pub(crate) fn beat_period(problem: &Problem, u: [f64; 2]) -> Option<f64> {
    let (p_on, g_on) = problem.textured_flanks();
    let l = problem
        .texture
        .spec
        .profile_period()
        .filter(|_| p_on && g_on)?;
    Some(l / (u[0] - u[1]).abs())
}

/// Time steps of length `dt` (s) of a window of `duration` s: whole steps, at least one (the
/// area window's count, and the line implicit-Euler window's texture extent).
pub(crate) fn whole_steps(duration: f64, dt: f64) -> usize {
    ((duration / dt - 1e-9).ceil() as usize).max(1)
}

/// Relative change of the window means of the central film, the friction and C_m allowed
/// when the window is doubled; the window is doubled until it holds (issue 16: 0.5 %).
pub(crate) const WINDOW_MEAN_TOLERANCE: f64 = 0.005;

/// Most doublings of the nominal window (at most 8 times its length).
pub(crate) const MAX_WINDOW_DOUBLINGS: usize = 3;

/// Warm-up before the window, s: the time a point of the slower surface (speeds `u`, m/s;
/// floored at 1e-3 `u_e`) needs to cross the domain of length `domain` (m), so that the start
/// from the steady solution has left the contact.
pub(crate) fn warmup(u: [f64; 2], ue: f64, domain: f64) -> f64 {
    domain / u[0].abs().min(u[1].abs()).max(1e-3 * ue)
}

/// One textured flank's heights for a window: `nx` columns at `spacing` (the solver's, or
/// the frame's for a continued `fractal-wm`) by `ny` rows, row-major, moving at `speed` (m/s).
pub(crate) struct FlankWindow {
    /// Heights, m, row-major `(ny, nx)`.
    pub heights: Vec<f64>,
    /// Columns.
    pub nx: usize,
    /// Column spacing, m: column `c` holds flank coordinate `c spacing` (periodic over `nx`).
    pub spacing: f64,
    /// Surface speed of the flank, m/s.
    pub speed: f64,
}

/// The flank map a coupled model scores, which a window continues for `fractal-wm`: its grid
/// and the flank coordinate (m) of its first point, `[x, y]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FlankFrame {
    /// The flank map's grid.
    pub grid: MapGrid,
    /// Flank coordinate of the map's first point, m.
    pub origin: [f64; 2],
}

/// The textured flanks (pinion `seed` at `u[0]`, gear `seed + 1` at `u[1]`) for a window of
/// `march` s over the domain `[x0, x1]` (m): each sampled at spacing `dx` (m) over the
/// flank coordinates that pass the domain in that time and on `ny` rows at spacing `dy` (m),
/// stored rotated so that the periodic seam stays outside the range the window samples (rows
/// shifted by `j0`, the index of the first solver row).
///
/// A deterministic pattern is generated at `dx` directly (it is a fixed function of the
/// flank coordinate). A stochastic one (`random`, `fractal-wm`, `self-affine`) is drawn on
/// the flank grid of [`flank_spacing`] over the range of `nominal` s plus [`march_margin`]
/// (both free of the grid, where `march` has a margin of a step or two) and interpolated to
/// `dx`, so that its realization does not depend on the solver grid; `march` must not
/// exceed `nominal` by more than that margin. With a `frame`, a `fractal-wm` flank is the
/// frame's map continued over that range ([`TextureSpec::continue_map`]) and kept at the
/// frame's spacing: the surface the model scores when stationary, and exports.
#[allow(clippy::too_many_arguments)]
pub(crate) fn flank_windows(
    problem: &Problem,
    u: [f64; 2],
    (x0, x1): (f64, f64),
    dx: f64,
    (ny, dy, j0): (usize, f64, i64),
    (march, nominal): (f64, f64),
    seed: u64,
    frame: Option<FlankFrame>,
) -> Result<Vec<FlankWindow>> {
    let spec = &problem.texture.spec;
    let ue = 0.5 * (u[0] + u[1]);
    let span = |duration: f64, speed: f64| {
        (
            x0 - (speed * duration).max(0.0),
            x1 - (speed * duration).min(0.0),
        )
    };
    let (p, g) = problem.textured_flanks();
    let mut out = Vec::new();
    for (on, sd, speed) in [(p, seed, u[0]), (g, seed.wrapping_add(1), u[1])] {
        if !on {
            continue;
        }
        let (lo, hi) = span(march, speed);
        let i0 = (lo / dx).floor() as i64 - 2;
        let len = ((hi - lo) / dx).ceil() as usize + 5;
        // The map's column m lands at flank coordinate (m + i0) dx and its row k at
        // y = (k + j0) dy: generated there, a pattern placed in contact coordinates (a single
        // dimple) sits where its parameters put it at t = 0.
        let origin = [i0 as f64 * dx, j0 as f64 * dy];
        // (heights, columns, flank index of the first column, column spacing)
        let (surf, len, i0, spacing) = if spec.is_stochastic() {
            let continued = frame.filter(|_| matches!(spec, TextureSpec::FractalWm { .. }));
            let step = continued.map_or_else(|| flank_spacing(spec, dx, x1 - x0), |f| f.grid.dx);
            let margin = march_margin(x1 - x0, ue.abs().max(f64::MIN_POSITIVE));
            let (clo, chi) = span(nominal + margin, speed);
            let c0 = (clo / step).floor() as i64 - 2;
            let clen = ((chi - clo) / step).ceil() as usize + 5;
            let start = [c0 as f64 * step, origin[1]];
            match continued {
                // The frame's map continued, kept at its spacing (one interpolation, at the
                // solver nodes, as the stationary composite's).
                Some(f) => {
                    let map_origin = [start[0] - f.origin[0], start[1] - f.origin[1]];
                    let fine = spec.continue_map(f.grid, sd, clen, ny, map_origin)?;
                    (fine.heights, clen, c0, step)
                }
                None => {
                    let fine = spec.generate_at(clen, ny, step, dy, sd, start)?;
                    let mut heights = Vec::with_capacity(len * ny);
                    for k in 0..ny {
                        let row = &fine.heights[k * clen..(k + 1) * clen];
                        heights.extend((0..len).map(|m| {
                            sample_clamped(row, start[0], step, (m as i64 + i0) as f64 * dx)
                        }));
                    }
                    (heights, len, i0, dx)
                }
            }
        } else {
            let surf = spec.generate_at(len, ny, dx, dy, sd, origin)?.heights;
            (surf, len, i0, dx)
        };
        let mut heights = vec![0.0; len * ny];
        for k in 0..ny {
            let row = (k as i64 + j0).rem_euclid(ny as i64) as usize;
            for m in 0..len {
                let col = (m as i64 + i0).rem_euclid(len as i64) as usize;
                heights[row * len + col] = surf[k * len + m];
            }
        }
        out.push(FlankWindow {
            heights,
            nx: len,
            spacing,
            speed,
        });
    }
    Ok(out)
}

/// Time margin of a window's texture range beyond its nominal march, s: a quarter transit
/// of the domain of length `domain` (m) at the entrainment speed `ue` (m/s). It covers the
/// march's overshoot of up to two steps (`2 dx / ue`) on any grid of 9 or more nodes and does
/// not depend on the grid, so neither does a stochastic texture's realization.
pub(crate) fn march_margin(domain: f64, ue: f64) -> f64 {
    0.25 * domain / ue
}

/// The solver settings of a moving-texture window (characteristic scheme): `settings` with the
/// second-order Couette scheme, so that the characteristic step is second order
/// ([`crate::lubrication::line::TimeScheme::Characteristic`]). The first-order scheme, which
/// the steady textured solve keeps on grids that do not resolve the texture, biases the film
/// of a window by about one cell of upwind smearing: 2 % in the central film and 0.5–1 % in
/// the friction at B on 256 nodes even for a 1 nm texture (tests/suite/coupled_moving.rs).
pub(crate) fn window_settings(settings: &LineSolverSettings) -> LineSolverSettings {
    LineSolverSettings {
        couette: CouetteScheme::SecondOrder,
        ..settings.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::Flanks;

    /// The height the window stores for flank coordinate `(m + i0) dx` of window column `m`.
    fn at(w: &FlankWindow, dx: f64, lo: f64, m: i64) -> f64 {
        let i0 = (lo / dx).floor() as i64 - 2;
        w.heights[(m + i0).rem_euclid(w.nx as i64) as usize]
    }

    /// The window: one period at the slower textured flank, and with both flanks textured at
    /// least one beat period `L/|u1 - u2|`, capped at the warm-up (one domain transit at the
    /// slower speed); without sliding the beat is infinite and the warm-up is the window.
    #[test]
    fn window_covers_the_beat_of_two_textured_flanks_up_to_the_warmup() {
        let l = 20e-6;
        let mut problem = Problem::paper_case();
        problem.texture.spec = TextureSpec::Sine {
            rq: 1e-6,
            wavelength: l,
        };
        let domain = 1e-3;
        let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
        let window = |p: &Problem, u: [f64; 2]| duration(p, true, u, 0.5 * (u[0] + u[1]), domain);
        // Sliding 1 m/s: the beat (20 µs) outlasts the slower flank's period (10 µs).
        problem.texture.flanks = Flanks::Both;
        assert!(close(beat_period(&problem, [3.0, 2.0]).unwrap(), l));
        assert!(close(window(&problem, [3.0, 2.0]), l / 1.0));
        // Fast sliding: the slower flank's period is the longer one.
        assert!(close(window(&problem, [12.0, 2.0]), l / 2.0));
        // Near the pitch point the warm-up caps the beat.
        let near = [2.0 + 1e-3, 2.0];
        assert!(close(window(&problem, near), warmup(near, 2.0, domain)));
        assert!(close(
            window(&problem, [2.0, 2.0]),
            warmup([2.0, 2.0], 2.0, domain)
        ));
        // One textured flank: no beat, its own period.
        problem.texture.flanks = Flanks::Pinion;
        assert_eq!(beat_period(&problem, [3.0, 2.0]), None);
        assert!(close(window(&problem, [3.0, 2.0]), l / 3.0));
    }

    /// A moving random texture is one realization whatever the solver grid: the window on
    /// half the spacing stores, at every flank coordinate both windows sample, the height of
    /// the coarse one (to rounding, 1e-12 Rq). Drawn at the solver spacing (before), the
    /// random windows were two unrelated realizations. A deterministic sine is a function of
    /// the flank coordinate: both windows sample it there, to 2e-3 Rq (each window is scaled
    /// to Rq over its own samples, and the two windows' lengths differ by a few cells, which
    /// moves a sine's sample RMS by about 1e-3). Anchored at each window's first column
    /// (before), the sine's phase moved by up to three cells with the grid (6e-7 m here).
    #[test]
    fn stochastic_windows_do_not_change_with_the_solver_grid() {
        let rq = 1e-6;
        let u = [4.0, 6.0];
        let domain = (-4e-4, 4e-4);
        let nominal = 2e-4;
        for spec in [
            TextureSpec::Random {
                rq,
                wavelength: 30e-6,
            },
            TextureSpec::Sine {
                rq,
                wavelength: 30e-6,
            },
        ] {
            let mut problem = Problem::paper_case();
            problem.texture.spec = spec.clone();
            let window = |dx: f64| {
                let march = nominal + 2.0 * dx / 5.0;
                flank_windows(
                    &problem,
                    u,
                    domain,
                    dx,
                    (1, dx, 0),
                    (march, nominal),
                    7,
                    None,
                )
                .unwrap()
            };
            let (dx, fine_dx) = (1e-6, 0.5e-6);
            let (coarse, fine) = (window(dx), window(fine_dx));
            assert_eq!(coarse.len(), 2);
            for (k, (c, f)) in coarse.iter().zip(&fine).enumerate() {
                let march = |d: f64| nominal + 2.0 * d / 5.0;
                let lo = |d: f64| domain.0 - (u[k] * march(d)).max(0.0);
                let i0 = (lo(dx) / dx).floor() as i64 - 2;
                let fi0 = (lo(fine_dx) / fine_dx).floor() as i64 - 2;
                let mut worst = 0.0f64;
                let mut sum = 0.0;
                for m in 0..c.nx as i64 - 1 {
                    // Coarse column m and fine column 2 (m + i0) - fi0 share a coordinate.
                    let mf = 2 * (m + i0) - fi0;
                    if mf < 0 || mf >= f.nx as i64 {
                        continue;
                    }
                    let a = at(c, dx, lo(dx), m);
                    worst = worst.max((a - at(f, fine_dx, lo(fine_dx), mf)).abs());
                    sum += a * a;
                }
                let rms = (sum / c.nx as f64).sqrt();
                assert!(rms > 0.5 * rq, "{} flank {k}: RMS {rms:e}", spec.name());
                let tol = if spec.is_stochastic() { 1e-12 } else { 2e-3 } * rq;
                assert!(worst <= tol, "{} flank {k}: {worst:e} m", spec.name());
            }
        }
    }
}
