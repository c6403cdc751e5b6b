//! The grid each textured flank is generated on in the coupled loop, and the flank surfaces
//! drawn on it: what a design is scored with, and so what the optimizer exports.
//!
//! Both models draw each textured flank once per model, the pinion with the seed `s`, the
//! gear with `s + 1`, on a grid fixed in the flank coordinates (x along the path, y across
//! the strip for the strip model), and superpose the two into the composite the contact sees.
//! The generators are deterministic for their grid and seed, so the same grid and seeds
//! redraw exactly the scored surfaces.

use crate::error::Result;
use crate::problem::{Problem, shortest_feature};
use crate::texture::{Surface, TextureSpec};

/// Samples per texture period of a periodic profile on the flank grid (linear interpolation
/// of a sine at 64 samples per period: relative error below 1.3e-3).
pub const SAMPLES_PER_PERIOD: f64 = 64.0;

/// Samples per shortest feature of a stochastic pattern without a period (`fractal-wm`,
/// `self-affine`) on the flank grid.
pub const SAMPLES_PER_FEATURE: f64 = 128.0;

/// Samples over the contact domain of a stochastic pattern with neither a period nor a
/// feature length (a `self-affine` surface without a short cut-off, a `fractal-wm` one
/// without a longest wavelength).
pub const SAMPLES_PER_DOMAIN: f64 = 8192.0;

/// Spacing of the flank grid a texture is drawn on, m: [`SAMPLES_PER_PERIOD`] samples per
/// period of a periodic profile; for a stochastic pattern without a period
/// [`SAMPLES_PER_FEATURE`] per shortest feature, or [`SAMPLES_PER_DOMAIN`] over the widest
/// contact domain `domain` (m); a quarter of the solver's spacing `grid_spacing` (m) for the
/// deterministic patterns without a period (dimples, grooves at an angle, ...).
///
/// Only the deterministic patterns follow the solver grid: they are fixed functions of the
/// flank coordinate, so a finer grid samples the same surface more finely. A stochastic
/// pattern's realization depends on the grid it is drawn on, so its grid must not follow
/// the solver's: then a refined solve (the optimizer's confirmation, the half-grid error
/// estimate) scores the same surface, not another realization.
pub fn flank_spacing(spec: &TextureSpec, grid_spacing: f64, domain: f64) -> f64 {
    match spec.profile_period() {
        Some(l) => l / SAMPLES_PER_PERIOD,
        None if spec.is_stochastic() => match shortest_feature(spec) {
            Some(f) => f / SAMPLES_PER_FEATURE,
            None => domain / SAMPLES_PER_DOMAIN,
        },
        None => 0.25 * grid_spacing,
    }
}

/// Linear interpolation of the samples `row` (at `origin + i * spacing`, m) at the flank
/// coordinate `x` (m); the end samples beyond the ends. `row` needs at least two samples.
pub fn sample_clamped(row: &[f64], origin: f64, spacing: f64, x: f64) -> f64 {
    let n = row.len();
    let t = ((x - origin) / spacing).clamp(0.0, (n - 1) as f64);
    let i = (t.floor() as usize).min(n - 2);
    let f = t - i as f64;
    row[i] * (1.0 - f) + row[i + 1] * f
}

/// The flank grid of a contact model: `nx` x `ny` points at spacings `dx`, `dy` (m), the
/// pinion drawn with `seed` and the gear with `seed + 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlankGrid {
    /// Points along the path (x).
    pub nx: usize,
    /// Rows across the face (y; 1 for the line model's profile).
    pub ny: usize,
    /// Spacing along x, m.
    pub dx: f64,
    /// Spacing along y, m.
    pub dy: f64,
    /// Seed of the pinion flank (the gear flank uses `seed + 1`).
    pub seed: u64,
}

/// One textured flank as the model scores it.
#[derive(Debug, Clone, PartialEq)]
pub struct FlankSurface {
    /// `"pinion"` or `"gear"`.
    pub flank: &'static str,
    /// The seed it was drawn with.
    pub seed: u64,
    /// Its heights on the flank grid, m.
    pub surface: Surface,
}

impl FlankGrid {
    /// The textured flanks of `problem` (its `[texture]` and `flanks`) drawn on this grid.
    pub fn surfaces(&self, problem: &Problem) -> Result<Vec<FlankSurface>> {
        let (p, g) = problem.textured_flanks();
        let mut out = Vec::new();
        for (on, flank, seed) in [
            (p, "pinion", self.seed),
            (g, "gear", self.seed.wrapping_add(1)),
        ] {
            if on {
                let surface = problem
                    .texture
                    .spec
                    .generate(self.nx, self.ny, self.dx, self.dy, seed)?;
                out.push(FlankSurface {
                    flank,
                    seed,
                    surface,
                });
            }
        }
        Ok(out)
    }

    /// The sum of the textured flanks' heights on this grid, row-major `(ny, nx)`, m.
    pub fn summed_heights(&self, problem: &Problem) -> Result<Vec<f64>> {
        let mut heights = vec![0.0; self.nx * self.ny];
        for f in self.surfaces(problem)? {
            for (h, z) in heights.iter_mut().zip(&f.surface.heights) {
                *h += z;
            }
        }
        Ok(heights)
    }
}
