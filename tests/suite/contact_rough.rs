//! Rough-surface contact: the fast solver against the Clarabel QP on a 32 x 32 patch, and the
//! `cimt contact` library function.

use cimt::contact::{
    Boundary, DrySettings, FftDeformation, Loading, dry_contact_of_map, qp_dry_contact, solve_dry,
};
use cimt::texture::Surface;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

const SEED: u64 = 7;
const E_PRIME: f64 = 2.31e11;

/// Gaussian noise smoothed twice with a periodic 3x3 box: a rough patch of RMS ~ 0.1 um.
fn rough_patch(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut h: Vec<f64> = (0..n * n)
        .map(|_| StandardNormal.sample(&mut rng))
        .collect();
    for _ in 0..2 {
        let mut s = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                let mut a = 0.0;
                for dj in [n - 1, 0, 1] {
                    for di in [n - 1, 0, 1] {
                        a += h[((j + dj) % n) * n + (i + di) % n];
                    }
                }
                s[j * n + i] = a / 9.0;
            }
        }
        h = s;
    }
    let m = h.iter().sum::<f64>() / (n * n) as f64;
    let rq = (h.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n * n) as f64).sqrt();
    h.iter().map(|x| (x - m) / rq * 1e-7).collect()
}

fn compare_with_qp(boundary: Boundary) {
    let (n, dx) = (32usize, 1e-6);
    let h = rough_patch(n, SEED);
    let s: Vec<f64> = h.iter().map(|x| -x).collect();
    let mut op = FftDeformation::surface(n, n, dx, dx, E_PRIME, boundary).unwrap();
    let mean = 0.02 * E_PRIME * 0.1; // a few per cent of E' Sdq / 2 for this patch
    let settings = DrySettings {
        tolerance: 1e-12,
        ..DrySettings::default()
    };
    let fast = solve_dry(&mut op, &s, Loading::MeanPressure(mean), &settings, None).unwrap();
    assert!(fast.converged);
    let qp = qp_dry_contact(&op, &s, mean).unwrap();
    let pmax = fast.max_pressure;
    let err = fast
        .pressure
        .iter()
        .zip(&qp)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / pmax;
    println!(
        "{boundary:?}: contact {:.3}, iterations {}, max |p_fft - p_qp| / p_max = {err:e}",
        fast.contact_area_fraction, fast.iterations
    );
    assert!(fast.contact_area_fraction > 0.05 && fast.contact_area_fraction < 0.8);
    assert!(err < 1e-6, "{boundary:?}: {err:e}");
}

#[test]
fn fast_solver_matches_qp_isolated() {
    compare_with_qp(Boundary::Isolated);
}

#[test]
fn fast_solver_matches_qp_periodic() {
    compare_with_qp(Boundary::Periodic);
}

#[test]
fn contact_of_map_summary() {
    let n = 64;
    let h = rough_patch(n, SEED + 1);
    let surf = Surface::new(n, n, 1e-6, 1e-6, h).unwrap();
    let e = 2.1e11;
    let sum = dry_contact_of_map(&surf, e, 0.3, e, 0.3, 5e8, true, 1e-8).unwrap();
    assert!(sum.converged);
    assert!(sum.residual <= 1e-8);
    assert!((sum.mean_pressure / 5e8 - 1.0).abs() < 1e-10);
    assert!(sum.contact_area_fraction > 0.0 && sum.contact_area_fraction < 1.0);
    assert!(sum.max_pressure > 5e8 && sum.mean_gap > 0.0);
    let json = serde_json::to_value(&sum).unwrap();
    for key in [
        "contact_area_fraction",
        "mean_gap",
        "max_pressure",
        "mean_pressure",
        "iterations",
        "residual",
        "converged",
        "seconds",
    ] {
        assert!(json.get(key).is_some(), "missing {key}");
    }
    // bad input names the field
    let err = dry_contact_of_map(&surf, e, 0.3, e, 0.7, 5e8, true, 1e-8).unwrap_err();
    assert!(err.to_string().contains("poisson2"), "{err}");
    assert!(dry_contact_of_map(&surf, e, 0.3, e, 0.3, 0.0, true, 1e-8).is_err());
    // a profile (ny == 1) is solved with the plane-strain model
    let prof = Surface::new(n, 1, 1e-6, 1e-6, rough_patch(n, 3)[..n].to_vec()).unwrap();
    let s1 = dry_contact_of_map(&prof, e, 0.3, e, 0.3, 5e8, false, 1e-8).unwrap();
    assert!(s1.converged);
}
