//! The paper's three textures (Wang et al. 2022, Fig. 4): profiles along x with the same RMS
//! height Rq and wavelength L, extruded in y (all rows equal) when the map has `ny > 1`.
//!
//! * Case 1, `random`: a stationary Gaussian profile with the Gaussian autocorrelation
//!   `ACF(tau) = Rq^2 exp(-(tau / beta)^2)` and correlation length
//!   `beta = L / (pi sqrt 2)` ([`random_correlation_length`]). With this choice L is the mean
//!   spacing of zero up-crossings (Rice's formula: up-crossing rate
//!   `sqrt(-ACF''(0) / ACF(0)) / (2 pi) = sqrt 2 / (2 pi beta)`), as for a sine of period L, and
//!   the RMS slope `Rq sqrt 2 / beta = 2 pi Rq / L` equals the sine's. `beta` is the 1/e decay
//!   length of the ACF, about 0.225 L.
//! * Case 2, `sine`: `z(x) = sin(2 pi x / L)`.
//! * Case 3, `semi-ellipse`: contiguous semi-elliptic bumps, one per period, each spanning the
//!   whole period (bump width L, adjacent bumps meet in cusps at `x = k L`):
//!   `z(x) = sqrt(1 - (2 xi / L)^2)`, `xi = x - (k + 1/2) L` the distance to the nearest bump
//!   centre.
//!
//! All three are afterwards shifted to zero mean and scaled to the requested Rq by the caller.

use std::f64::consts::{PI, SQRT_2, TAU};

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::fft2::RealFft2;

/// Correlation length of the `random` texture (Case 1), m: `beta = L / (pi sqrt 2)`, with
/// `ACF(tau) = Rq^2 exp(-(tau / beta)^2)`; `wavelength` is L, m.
pub fn random_correlation_length(wavelength: f64) -> f64 {
    wavelength / (PI * SQRT_2)
}

/// A Gaussian profile of `nx` points with Gaussian autocorrelation of length
/// [`random_correlation_length`]`(wavelength)`, periodic over `nx dx`, zero mean, unscaled.
///
/// Spectral filtering: white Gaussian noise from `ChaCha8Rng::seed_from_u64(seed)` is
/// transformed, multiplied by `sqrt(PSD) = exp(-(q beta)^2 / 8)` (the PSD of the Gaussian ACF is
/// proportional to `exp(-(q beta)^2 / 4)`) and transformed back.
pub(crate) fn random_profile(nx: usize, dx: f64, wavelength: f64, seed: u64) -> Vec<f64> {
    let beta = random_correlation_length(wavelength);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise: Vec<f64> = (0..nx).map(|_| rng.sample(StandardNormal)).collect();
    let plan = RealFft2::new(nx, 1);
    let mut spec = plan.forward(&noise);
    let dq = TAU / (nx as f64 * dx);
    for (k, c) in spec.iter_mut().enumerate() {
        let q = k as f64 * dq;
        *c *= (-(q * beta).powi(2) / 8.0).exp();
    }
    spec[0] = 0.0.into();
    plan.inverse(spec)
}

/// `sin(2 pi x / L)` at `x = x0 + i dx`, `i = 0..nx`.
pub(crate) fn sine_profile(nx: usize, dx: f64, wavelength: f64, x0: f64) -> Vec<f64> {
    (0..nx)
        .map(|i| (TAU * (x0 + i as f64 * dx) / wavelength).sin())
        .collect()
}

/// Contiguous unit semi-ellipses of width `wavelength` (see the module documentation) at
/// `x = x0 + i dx`, `i = 0..nx`.
pub(crate) fn semi_ellipse_profile(nx: usize, dx: f64, wavelength: f64, x0: f64) -> Vec<f64> {
    (0..nx)
        .map(|i| {
            let x = x0 + i as f64 * dx;
            let xi = x.rem_euclid(wavelength) - 0.5 * wavelength;
            let s = 2.0 * xi / wavelength;
            (1.0 - s * s).max(0.0).sqrt()
        })
        .collect()
}

/// Repeats a profile along x as every row of an `(ny, nx)` map.
pub(crate) fn extrude(profile: &[f64], ny: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(profile.len() * ny);
    for _ in 0..ny {
        out.extend_from_slice(profile);
    }
    out
}
