//! The mixed regime of the line solver: a Stribeck-type sweep. A fixed sinusoidal texture
//! (Rq = 0.3 µm, wavelength 30 µm, 2049 nodes: 24 nodes per wavelength) on the paper's
//! pitch-point contact with 20 % slide-to-roll, Ree–Eyring with a limiting shear stress 0.05 p;
//! the entrainment speed falls from 0.3 to 0.003 m/s, so Rq / h_c (smooth h_c) rises from
//! about 1 to 24.

use cimt::lubrication::line::{self, CouetteScheme, LineContact, LineProblem, LineSolverSettings};
use cimt::lubrication::transient::amplitude_ramp;
use cimt::lubrication::{FftLineDeformation, LimitingShear, LineSolution, Lubricant, Rheology};

/// As Rq / h_c rises, the asperity load ratio rises monotonically from 0 towards 1 and the
/// friction coefficient moves from the film value towards mu_b = 0.1, bounded by both.
/// Measured (one run): ratio 0 up to Rq/h_c = 6.2, then 0.0025, 0.20, 0.56, 0.79 at
/// Rq/h_c = 8.9, 12.8, 18.4, 26.3; mu 0.044–0.049 (film, near the 0.05 p limit) rising to
/// 0.088. The last two points have minimum films of -0.4 and -1.1 nm: the unified equation
/// has no h >= 0 constraint, asperity contact is the contact weight of cells below 5 nm.
#[test]
fn stribeck_sweep_is_monotone_and_bounded() {
    let (rq, wavelength, nodes) = (0.3e-6, 30e-6, 2049usize);
    let mu_b = Lubricant::default().mu_boundary;
    let mut warm: Option<LineSolution> = None;
    let mut rows = Vec::new();
    for k in 0..10 {
        let ue = 0.3 * (0.01f64).powf(k as f64 / 9.0);
        let c = LineContact {
            load_per_length: 1.95e5,
            radius: 11.4e-3,
            e_reduced: 229e9,
            u1: ue * 1.1,
            u2: ue * 0.9,
            lubricant: Lubricant {
                limiting_shear: LimitingShear::Proportional { lambda: 0.05 },
                ..Lubricant::default()
            },
            temperature: 313.15,
        };
        let s = LineSolverSettings {
            nodes,
            x_start: -3.0,
            x_end: 1.5,
            rheology: Rheology::ReeEyring,
            couette: CouetteScheme::FirstOrder,
            ..Default::default()
        };
        let b = c.hertz().unwrap().half_width;
        let dx = s.dx() * b;
        let mut d = FftLineDeformation::hertzian(nodes, s.dx()).unwrap();
        let smooth = line::solve(&LineProblem::smooth(c.clone()), &s, &mut d, None).unwrap();
        assert!(smooth.converged());
        let texture: Vec<f64> = (0..nodes)
            .map(|i| {
                let x = s.x_start * b + i as f64 * dx;
                -rq * std::f64::consts::SQRT_2 * (2.0 * std::f64::consts::PI * x / wavelength).sin()
            })
            .collect();
        let p = LineProblem {
            texture,
            ..LineProblem::smooth(c.clone())
        };
        let sol = match warm.as_ref() {
            Some(w) => line::solve(&p, &s, &mut d, Some(w)).unwrap(),
            None => amplitude_ramp(&p, &s, &mut d).unwrap().0,
        };
        assert!(sol.converged(), "u_e {ue}: {:?}", sol.status);
        eprintln!(
            "u_e {ue:.4} m/s: Rq/h_c {:.2}, load ratio {:.4}, mu {:.4} (smooth {:.4}), h_min {:.3e} m",
            rq / smooth.central_film,
            sol.contact_load_ratio,
            sol.friction_coefficient,
            smooth.friction_coefficient,
            sol.min_film
        );
        rows.push((
            rq / smooth.central_film,
            sol.contact_load_ratio,
            sol.friction_coefficient,
            smooth.friction_coefficient,
        ));
        warm = Some(sol);
    }
    for w in rows.windows(2) {
        assert!(w[1].0 > w[0].0, "Rq/h_c must rise along the sweep");
        assert!(w[1].1 >= w[0].1 - 1e-9, "load ratio fell: {w:?}");
    }
    let (first, last) = (rows[0], rows[rows.len() - 1]);
    assert!(first.1 < 1e-3, "full film at the start: {first:?}");
    assert!(
        last.1 > 0.5 && last.1 <= 1.0,
        "mostly asperity load at the end: {last:?}"
    );
    for r in &rows {
        assert!(
            r.2 > 0.85 * first.3 && r.2 < mu_b,
            "mu out of [film, mu_b]: {r:?}"
        );
    }
    // Once asperities carry load, friction rises with the ratio, towards mu_b.
    let mixed: Vec<_> = rows.iter().filter(|r| r.1 > 0.01).collect();
    assert!(mixed.len() >= 2);
    for w in mixed.windows(2) {
        assert!(w[1].2 > w[0].2, "mu fell in the mixed regime: {w:?}");
    }
    assert!(
        last.2 > first.2 + 0.5 * (mu_b - first.2),
        "mu {} vs film {}",
        last.2,
        first.2
    );
}
