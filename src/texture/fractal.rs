//! Fractal textures: the Weierstrass–Mandelbrot surface, self-affine surfaces from a power
//! spectrum, and the Sierpinski carpet of pits.
//!
//! **Weierstrass–Mandelbrot** (Yan & Komvopoulos 1998, J. Appl. Phys. 84, 3617,
//! doi:10.1063/1.368536, Eq. 11):
//!
//! `z(x, y) = L (G/L)^(D-2) (ln(gamma) / M)^(1/2) sum_{m=1}^{M} sum_{n=0}^{n_max}
//!   gamma^((D-3) n) [cos(phi_mn) - cos(2 pi gamma^n r / L cos(theta - pi m / M) + phi_mn)]`
//!
//! with `r = sqrt(x^2 + y^2)`, `theta = atan2(y, x)`, `2 < D < 3` the surface's fractal
//! dimension, `gamma > 1` the frequency density, `M` ridges, `phi_mn` uniform random phases and
//! `n_max = floor(ln(L / L_s) / ln(gamma))` with the short cut-off `L_s` two grid steps. Since
//! `r cos(theta - alpha_m) = x cos(alpha_m) + y sin(alpha_m)` every term is a plane wave, which
//! is evaluated separably (`cos(a + b) = cos a cos b - sin a sin b`). The prefactor (with `G`) is
//! irrelevant because the map is rescaled to the requested Rq. The amplitudes `gamma^((D-3) n)`
//! give a 2-D PSD `C(q) ~ q^(-2(1+H))`, `H = 3 - D`, and a profile structure function
//! `S(tau) ~ tau^(2 H)`.
//!
//! **Self-affine** (e.g. Persson et al. 2005, J. Phys.: Condens. Matter 17, R1; Jacobs et al.
//! 2017, Surf. Topogr.: Metrol. Prop. 5, 013001): every Fourier mode of the periodic map with
//! wavenumber `q_l <= |q| <= q_s` gets the amplitude `sqrt(C(|q|))`, with the isotropic PSD
//! `C(q) = q^(-2(1+H))` for `q >= q_r` and `C(q) = q_r^(-2(1+H))` below the roll-off `q_r`
//! (`q = 2 pi / wavelength` for the long cut-off, roll-off and short cut-off); all other modes
//! are zero. The phases are random: those of the FFT of white Gaussian noise from the seed (which
//! keeps the spectrum Hermitian, so the map is real). A profile (`ny = 1`) uses the 1-D PSD of
//! the same surface, `C1(q) ~ q^(-(1+2H))`.
//!
//! **Sierpinski carpet**: the map (as the unit square) is divided into 3 x 3 cells `level`
//! times; a grid point is a pit (height `-depth`) if at some level both of its base-3 cell
//! digits are 1 (it lies in a removed centre square). The pit area fraction is
//! `1 - (8/9)^level`. For a profile (`ny = 1`) the row at `y = 1/2` is taken.

use std::f64::consts::TAU;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::fft2::{RealFft2, signed_index};

/// Number of the WM series' last term, `n_max = floor(ln(L / L_s) / ln(gamma))`.
pub(crate) fn wm_n_max(wavelength: f64, short: f64, gamma: f64) -> usize {
    ((wavelength / short).ln() / gamma.ln() + 1e-12)
        .floor()
        .max(0.0) as usize
}

/// The WM surface (without the constant prefactor) on the grid `x = origin[0] + i dx`,
/// `y = origin[1] + j dy` (m): a fixed function of the coordinates for a given seed, so maps
/// at different origins agree where they overlap.
#[allow(clippy::too_many_arguments)]
pub(crate) fn wm_map(
    nx: usize,
    ny: usize,
    dx: f64,
    dy: f64,
    origin: [f64; 2],
    dimension: f64,
    gamma: f64,
    ridges: usize,
    wavelength: f64,
    short: f64,
    seed: u64,
) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n_max = wm_n_max(wavelength, short, gamma);
    let mut z = vec![0.0; nx * ny];
    let (mut ca, mut sa) = (vec![0.0; nx], vec![0.0; nx]);
    let mut constant = 0.0;
    for m in 1..=ridges {
        let alpha = std::f64::consts::PI * m as f64 / ridges as f64;
        let (sn, cs) = alpha.sin_cos();
        for n in 0..=n_max {
            let phi = TAU * rng.random::<f64>();
            let amp = gamma.powf((dimension - 3.0) * n as f64);
            let k = TAU * gamma.powi(n as i32) / wavelength;
            constant += amp * phi.cos();
            for i in 0..nx {
                let (s, c) = (k * cs * (origin[0] + i as f64 * dx) + phi).sin_cos();
                ca[i] = amp * c;
                sa[i] = amp * s;
            }
            for j in 0..ny {
                let (sb, cb) = (k * sn * (origin[1] + j as f64 * dy)).sin_cos();
                let row = &mut z[j * nx..(j + 1) * nx];
                for i in 0..nx {
                    // - cos(A + B) = -(cos A cos B - sin A sin B)
                    row[i] -= ca[i] * cb - sa[i] * sb;
                }
            }
        }
    }
    for v in &mut z {
        *v += constant;
    }
    z
}

/// Cut-offs of a self-affine spectrum as wavenumbers, rad/m.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SelfAffineSpectrum {
    /// Hurst exponent.
    pub hurst: f64,
    /// Long cut-off wavenumber `q_l`.
    pub q_long: f64,
    /// Roll-off wavenumber `q_r`.
    pub q_rolloff: f64,
    /// Short cut-off wavenumber `q_s`.
    pub q_short: f64,
}

impl SelfAffineSpectrum {
    /// Amplitude `sqrt(C(q))` of a mode of wavenumber `q` for a spectrum of `dim` dimensions
    /// (2: map, 1: profile); 0 outside the cut-offs.
    #[inline]
    fn amplitude(&self, q: f64, dim: usize) -> f64 {
        let tol = 1e-9;
        if q <= 0.0 || q < self.q_long * (1.0 - tol) || q > self.q_short * (1.0 + tol) {
            return 0.0;
        }
        let exponent = match dim {
            1 => 1.0 + 2.0 * self.hurst,
            _ => 2.0 * (1.0 + self.hurst),
        };
        q.max(self.q_rolloff).powf(-0.5 * exponent)
    }
}

/// A self-affine map (zero mean, unscaled) from its spectrum, see the module documentation.
pub(crate) fn self_affine_map(
    nx: usize,
    ny: usize,
    dx: f64,
    dy: f64,
    spectrum: SelfAffineSpectrum,
    seed: u64,
) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise: Vec<f64> = (0..nx * ny).map(|_| rng.sample(StandardNormal)).collect();
    let plan = RealFft2::new(nx, ny);
    let mut spec = plan.forward(&noise);
    let nh = plan.half_len();
    let dqx = TAU / (nx as f64 * dx);
    let dqy = TAU / (ny as f64 * dy);
    let dim = if ny == 1 { 1 } else { 2 };
    for ky in 0..ny {
        let qy = signed_index(ky, ny) * dqy;
        let line = &mut spec[ky * nh..(ky + 1) * nh];
        for (kx, c) in line.iter_mut().enumerate() {
            let qx = kx as f64 * dqx;
            let amp = spectrum.amplitude(qx.hypot(qy), dim);
            let norm = c.norm();
            *c = if amp == 0.0 {
                0.0.into()
            } else if norm > 0.0 {
                *c * (amp / norm)
            } else {
                amp.into()
            };
        }
    }
    plan.inverse(spec)
}

/// The Sierpinski carpet of pits of `level` levels, heights `0` or `-depth`.
pub(crate) fn sierpinski_map(nx: usize, ny: usize, level: u32, depth: f64) -> Vec<f64> {
    let cells = 3u64.pow(level);
    // Finest-level cell index of the centre of grid cell k of n: floor((k + 1/2) cells / n).
    let index = |k: usize, n: usize| ((2 * k as u64 + 1) * cells) / (2 * n as u64);
    let mut out = vec![0.0; nx * ny];
    for j in 0..ny {
        let cy = index(j, ny);
        for i in 0..nx {
            let (mut a, mut b) = (index(i, nx), cy);
            let mut pit = false;
            for _ in 0..level {
                if a % 3 == 1 && b % 3 == 1 {
                    pit = true;
                    break;
                }
                a /= 3;
                b /= 3;
            }
            if pit {
                out[j * nx + i] = -depth;
            }
        }
    }
    out
}
