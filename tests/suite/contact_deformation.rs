//! The FFT deformation operator against its slow twin (direct O(N^2) sums of the same
//! influence coefficients) and against closed forms.

use cimt::contact::{Boundary, Deformation, FftDeformation, naive_apply};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const SEED: u64 = 20260613;
const E_PRIME: f64 = 2.3e11;

fn random_pressure(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| 1e8 * rng.random::<f64>()).collect()
}

/// max |fft - naive| / max |naive|
fn fft_vs_naive(op: &mut FftDeformation) -> f64 {
    let (nx, ny) = op.shape();
    let p = random_pressure(nx * ny, SEED + (nx * 31 + ny) as u64);
    let mut v = vec![0.0; nx * ny];
    op.apply(&p, &mut v);
    let mut w = vec![0.0; nx * ny];
    naive_apply(&op.kernel_table(), op.padded_shape(), (nx, ny), &p, &mut w);
    let scale = w.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 0.0);
    v.iter()
        .zip(&w)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn line_operators_equal_direct_sum() {
    for &n in &[1usize, 2, 15, 16, 17, 64] {
        for periodic in [false, true] {
            if n == 1 && periodic {
                continue; // one cell of a period: only the mean mode, whose response is zero
            }
            let mut op = FftDeformation::line(n, 1.3e-6, E_PRIME, periodic).unwrap();
            let e = fft_vs_naive(&mut op);
            assert!(e < 1e-10, "line n={n} periodic={periodic}: rel err {e:e}");
            assert_eq!(op.evaluations(), 1);
        }
    }
}

#[test]
fn surface_operators_equal_direct_sum() {
    // (11, 13) pads to 24 x 28, not 22 x 26: lengths with prime factors above 7 are avoided.
    for &(nx, ny) in &[
        (8usize, 6usize),
        (9, 7),
        (7, 10),
        (16, 16),
        (1, 5),
        (5, 1),
        (11, 13),
    ] {
        for b in [Boundary::Isolated, Boundary::Periodic, Boundary::PeriodicY] {
            let mut op = FftDeformation::surface(nx, ny, 1e-6, 1.7e-6, E_PRIME, b).unwrap();
            let e = fft_vs_naive(&mut op);
            assert!(e < 1e-10, "{nx}x{ny} {b:?}: rel err {e:e}");
        }
    }
}

#[test]
fn isolated_kernel_is_loves_rectangle_and_diagonal_is_its_centre() {
    let (nx, ny, dx, dy) = (6, 5, 2e-6, 1e-6);
    let op = FftDeformation::surface(nx, ny, dx, dy, E_PRIME, Boundary::Isolated).unwrap();
    let k = op.kernel_table();
    let (mx, _) = op.padded_shape();
    let c = cimt::contact::love_rectangle(0.0, 0.0, dx, dy, E_PRIME);
    assert!((op.diagonal() - c).abs() < 1e-12 * c);
    // K(-2, 3) sits at column mx - 2, row 3
    let want = cimt::contact::love_rectangle(-2.0 * dx, 3.0 * dy, dx, dy, E_PRIME);
    assert!((k[3 * mx + mx - 2] - want).abs() < 1e-15 * want.abs());
    // padding slot is zero
    assert_eq!(k[3 * mx + nx], 0.0);
}

/// Periodic kernel: a cosine pressure of wavenumber q gives 4/(E' q) times the cosine.
#[test]
fn periodic_cosine_response_is_exact() {
    let (nx, ny, dx, dy) = (32, 12, 1e-6, 2e-6);
    let mut op = FftDeformation::surface(nx, ny, dx, dy, E_PRIME, Boundary::Periodic).unwrap();
    let (kx, ky) = (3.0, 2.0);
    let qx = 2.0 * std::f64::consts::PI * kx / (nx as f64 * dx);
    let qy = 2.0 * std::f64::consts::PI * ky / (ny as f64 * dy);
    let q = (qx * qx + qy * qy).sqrt();
    let p: Vec<f64> = (0..nx * ny)
        .map(|k| ((k % nx) as f64 * dx * qx + (k / nx) as f64 * dy * qy).cos() * 1e6)
        .collect();
    let mut v = vec![0.0; nx * ny];
    op.apply(&p, &mut v);
    let c = 4.0 / (E_PRIME * q);
    let err = v
        .iter()
        .zip(&p)
        .map(|(v, p)| (v - c * p).abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-12 * c * 1e6, "err {err:e}");

    let mut line = FftDeformation::line(nx, dx, E_PRIME, true).unwrap();
    let p1: Vec<f64> = (0..nx).map(|i| (i as f64 * dx * qx).cos()).collect();
    let mut v1 = vec![0.0; nx];
    line.apply(&p1, &mut v1);
    let c1 = 4.0 / (E_PRIME * qx);
    let err1 = v1
        .iter()
        .zip(&p1)
        .map(|(v, p)| (v - c1 * p).abs())
        .fold(0.0, f64::max);
    assert!(err1 < 1e-12 * c1, "line err {err1:e}");
}

/// Strip model: a pressure uniform in y deforms the surface like the plane-strain line model.
#[test]
fn periodic_y_kernel_of_uniform_y_pressure_is_plane_strain() {
    let (nx, ny, dx) = (20, 6, 1e-6);
    let mut strip =
        FftDeformation::surface(nx, ny, dx, 3e-6, E_PRIME, Boundary::PeriodicY).unwrap();
    let mut line = FftDeformation::line(nx, dx, E_PRIME, false).unwrap();
    let p1 = random_pressure(nx, SEED);
    let mut v1 = vec![0.0; nx];
    line.apply(&p1, &mut v1);
    let p2: Vec<f64> = (0..nx * ny).map(|k| p1[k % nx]).collect();
    let mut v2 = vec![0.0; nx * ny];
    strip.apply(&p2, &mut v2);
    let scale = v1.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for k in 0..nx * ny {
        assert!((v2[k] - v1[k % nx]).abs() < 1e-10 * scale, "cell {k}");
    }
}

/// A large period in y approaches the isolated patch (the image sum converges).
#[test]
fn periodic_y_approaches_isolated_for_far_images() {
    let (nx, ny, d) = (12, 64, 1e-6);
    let mut iso = FftDeformation::surface(nx, ny, d, d, E_PRIME, Boundary::Isolated).unwrap();
    let mut mix = FftDeformation::surface(nx, ny, d, d, E_PRIME, Boundary::PeriodicY).unwrap();
    // a load in the middle 4 rows only
    let p: Vec<f64> = (0..nx * ny)
        .map(|k| {
            if (30..34).contains(&(k / nx)) {
                1e8
            } else {
                0.0
            }
        })
        .collect();
    let (mut a, mut b) = (vec![0.0; nx * ny], vec![0.0; nx * ny]);
    iso.apply(&p, &mut a);
    mix.apply(&p, &mut b);
    // compare the displacement differences (the y-mean is defined only up to the plane-strain
    // constant): centre row minus row 20
    let c = 32 * nx + 6;
    let r = 20 * nx + 6;
    let (da, db) = (a[c] - a[r], b[c] - b[r]);
    assert!((da - db).abs() < 0.03 * da.abs(), "{da:e} vs {db:e}");
}

#[test]
fn bad_grids_are_rejected() {
    assert!(FftDeformation::line(0, 1e-6, E_PRIME, false).is_err());
    assert!(FftDeformation::line(4, -1e-6, E_PRIME, false).is_err());
    assert!(FftDeformation::surface(4, 4, 1e-6, 1e-6, 0.0, Boundary::Periodic).is_err());
}

/// Independent check of the periodic compliance 4/(E' q): the isolated (Love / strip) operators
/// on a patch of many periods of a cosine pressure give the same displacement amplitude in the
/// middle of the patch (edge effects and the cell-averaging factor below 1 %).
#[test]
fn isolated_kernels_reproduce_the_periodic_compliance() {
    let pi = std::f64::consts::PI;
    let dx = 1e-6;
    // line: 4096 cells, period 64 cells
    let n = 4096;
    let q = 2.0 * pi / (64.0 * dx);
    let p: Vec<f64> = (0..n)
        .map(|i| (q * (i as f64 - 2048.0) * dx).cos())
        .collect();
    let mut v = vec![0.0; n];
    FftDeformation::line(n, dx, E_PRIME, false)
        .unwrap()
        .apply(&p, &mut v);
    // the constant (net load) part: remove by differencing a crest and a trough
    let amp = 0.5 * (v[2048] - v[2048 + 32]);
    let want = 4.0 / (E_PRIME * q);
    assert!((amp / want - 1.0).abs() < 0.01, "line: {amp:e} vs {want:e}");
    // point: 256 x 256 cells, period 16 cells in x and y
    let m = 256;
    let q = 2.0 * pi / (16.0 * dx);
    let p: Vec<f64> = (0..m * m)
        .map(|k| (q * (k % m) as f64 * dx).cos() * (q * (k / m) as f64 * dx).cos())
        .collect();
    let mut v = vec![0.0; m * m];
    FftDeformation::surface(m, m, dx, dx, E_PRIME, Boundary::Isolated)
        .unwrap()
        .apply(&p, &mut v);
    let c = 128 * m + 128;
    let amp = 0.5 * (v[c] - v[c + 8]);
    let want = 4.0 / (E_PRIME * q * 2f64.sqrt());
    assert!(
        (amp / want - 1.0).abs() < 0.02,
        "point: {amp:e} vs {want:e}"
    );
}
