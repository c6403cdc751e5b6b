//! Modal analysis against an independent cyclic Jacobi eigen solve of M^-1/2 K M^-1/2.
#![allow(clippy::needless_range_loop)]
use cimt::gear::modal::linear_matrices;
use cimt::gear::*;

fn jacobi_eigenvalues(mut a: [[f64; 6]; 6]) -> [f64; 6] {
    for _sweep in 0..100 {
        let off: f64 = (0..6)
            .flat_map(|i| (0..6).map(move |j| (i, j)))
            .filter(|(i, j)| i != j)
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        let diag: f64 = (0..6).map(|i| a[i][i] * a[i][i]).sum();
        if off <= 1e-30 * diag {
            break;
        }
        for p in 0..6 {
            for q in p + 1..6 {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..6 {
                    let (akp, akq) = (a[k][p], a[k][q]);
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..6 {
                    let (apk, aqk) = (a[p][k], a[q][k]);
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    let mut ev = [0.0; 6];
    for i in 0..6 {
        ev[i] = a[i][i];
    }
    ev.sort_by(|x, y| x.partial_cmp(y).unwrap());
    ev
}

#[test]
fn eigenvalues_match_an_independent_jacobi_solve() {
    let pair = GearPair::new(GearPairSpec::paper_case()).unwrap();
    let model = GearDynamics::new(pair, DynamicsSpec::paper_case()).unwrap();
    let modal = modal_analysis(&model).unwrap();
    let (m, k) = linear_matrices(&model);
    let mut a = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            a[i][j] = k[i][j] / (m[i] * m[j]).sqrt();
        }
    }
    let ev = jacobi_eigenvalues(a);
    let lmax = ev[5];
    for (i, mode) in modal.modes.iter().enumerate() {
        // The rigid mode is reported as exactly 0 (Jacobi gives round-off of order eps lmax).
        assert!(
            (mode.eigenvalue - ev[i]).abs() < 1e-10 * lmax,
            "mode {i}: {} vs {}",
            mode.eigenvalue,
            ev[i]
        );
        // K phi = w^2 M phi residual.
        let mut r: f64 = 0.0;
        for row in 0..6 {
            let kp: f64 = (0..6).map(|c| k[row][c] * mode.shape[c]).sum();
            r = r.max((kp - mode.eigenvalue * m[row] * mode.shape[row]).abs());
        }
        assert!(r < 1e-6 * lmax.sqrt(), "residual {r}");
        println!(
            "mode {i}: {:.2} Hz (rigid {}), nearest harmonic {} (ratio {:.3})",
            mode.frequency_hz, mode.rigid_body, mode.nearest_harmonic, mode.harmonic_ratio
        );
    }
    assert!(modal.modes[0].rigid_body && modal.modes[0].frequency_hz == 0.0);
    // Rigid mode: r_bp theta_p = r_bg theta_g, no translation.
    let sh = modal.modes[0].shape;
    let rb = model.pair.base_radius;
    assert!((rb[0] * sh[0] - rb[1] * sh[1]).abs() < 1e-9 * (rb[0] * sh[0]).abs());
    // The x modes are the bearing modes sqrt(k_x / m) (no friction in the linear model).
    let fx = (5.82e8f64 / 2.89).sqrt() / (2.0 * std::f64::consts::PI);
    assert!(
        modal
            .modes
            .iter()
            .any(|m| (m.frequency_hz - fx).abs() / fx < 1e-9)
    );
}
