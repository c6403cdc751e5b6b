//! The moving-texture time window, shared by `cimt ehl --transient` (line and area models)
//! and the coupled loop's moving line model: how long the warm-up and the window last, and
//! each textured flank's heights over the flank coordinates that pass the domain in that time.

use crate::error::Result;
use crate::lubrication::line::{CouetteScheme, LineSolverSettings};
use crate::problem::Problem;
use crate::texture::TextureSpec;

/// Window duration, s: the time the slowest textured flank needs to carry one profile period
/// past the contact (a flank at rest is floored at 1e-3 `u_e`), or one transit of the domain
/// of length `domain` (m) at the entrainment speed `u_e` (m/s) for dimples, other patterns
/// and smooth pairs; for a single feature (`mourier-dimple`) one transit of the domain at the
/// slowest textured flank's speed. `u` are the surface speeds of the pinion and the gear, m/s.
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
        Some(l) => [(p_on, u[0]), (g_on, u[1])]
            .iter()
            .filter(|f| f.0)
            .map(|f| pass(l, f.1))
            .fold(0.0, f64::max),
        None => pass(domain, ue),
    }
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

/// One textured flank's heights for a window: `nx` columns at the solver spacing by `ny`
/// rows, row-major, moving at `speed` (m/s).
pub(crate) struct FlankWindow {
    /// Heights, m, row-major `(ny, nx)`.
    pub heights: Vec<f64>,
    /// Columns.
    pub nx: usize,
    /// Surface speed of the flank, m/s.
    pub speed: f64,
}

/// The textured flanks (pinion `seed` at `u[0]`, gear `seed + 1` at `u[1]`) for a window of
/// `duration` s over the domain `[x0, x1]` (m): each generated at spacing `dx` (m) over the
/// flank coordinates that pass the domain in that time and on `ny` rows at spacing `dy` (m),
/// stored rotated so that the periodic seam stays outside the range the window samples (rows
/// shifted by `j0`, the index of the first solver row).
#[allow(clippy::too_many_arguments)]
pub(crate) fn flank_windows(
    problem: &Problem,
    u: [f64; 2],
    (x0, x1): (f64, f64),
    dx: f64,
    (ny, dy, j0): (usize, f64, i64),
    duration: f64,
    seed: u64,
) -> Result<Vec<FlankWindow>> {
    let (p, g) = problem.textured_flanks();
    let mut out = Vec::new();
    for (on, sd, speed) in [(p, seed, u[0]), (g, seed.wrapping_add(1), u[1])] {
        if !on {
            continue;
        }
        let lo = x0 - (speed * duration).max(0.0);
        let hi = x1 - (speed * duration).min(0.0);
        let i0 = (lo / dx).floor() as i64 - 2;
        let len = ((hi - lo) / dx).ceil() as usize + 5;
        // The map's column m lands at flank coordinate (m + i0) dx and its row k at
        // y = (k + j0) dy: generated there, a pattern placed in contact coordinates (a single
        // dimple) sits where its parameters put it at t = 0.
        let origin = [i0 as f64 * dx, j0 as f64 * dy];
        let surf = problem
            .texture
            .spec
            .generate_at(len, ny, dx, dy, sd, origin)?;
        let mut heights = vec![0.0; len * ny];
        for k in 0..ny {
            let row = (k as i64 + j0).rem_euclid(ny as i64) as usize;
            for m in 0..len {
                let col = (m as i64 + i0).rem_euclid(len as i64) as usize;
                heights[row * len + col] = surf.heights[k * len + m];
            }
        }
        out.push(FlankWindow {
            heights,
            nx: len,
            speed,
        });
    }
    Ok(out)
}

/// The solver settings of a moving-texture window (characteristic scheme): `settings` with the
/// second-order Couette scheme, so that the characteristic step is second order
/// ([`crate::lubrication::line::TimeScheme::Characteristic`]). The first-order scheme, which
/// the steady textured solve keeps for robustness at texture edges, biases the film of a
/// window by about one cell of upwind smearing: 2 % in the central film and 0.5–1 % in the
/// friction at B on 256 nodes even for a 1 nm texture (tests/coupled_moving.rs).
pub(crate) fn window_settings(settings: &LineSolverSettings) -> LineSolverSettings {
    LineSolverSettings {
        couette: CouetteScheme::SecondOrder,
        ..settings.clone()
    }
}
