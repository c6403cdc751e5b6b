//! Unit tests of the area solver's internals: the Newton error estimate against the true
//! error and the analytic Jacobian product against finite differences.

use super::model::Model;
use super::*;

fn contact(geometry: AreaGeometry, load: f64) -> AreaContact {
    AreaContact {
        load,
        geometry,
        e_reduced: 229e9,
        u1: 2.5,
        u2: 1.5,
        lubricant: Lubricant::default(),
        temperature: 313.15,
    }
}

/// The stopping rule's error estimate is honest: a point contact and a strip stopped by
/// it (tolerance 1e-8) lie within 1e-8 p_H of the same solves driven further
/// (tolerance 1e-12; measured 1.2e-10 and 1.0e-10), and stopping saves at least one
/// Newton step on the finest grid (7 vs 8, 6 vs 8).
#[test]
fn newton_error_estimate_bounds_the_true_error() {
    for (geometry, load, nx, ny) in [
        (
            AreaGeometry::Point {
                radius_x: 0.01,
                radius_y: 0.02,
            },
            50.0,
            65,
            65,
        ),
        (
            AreaGeometry::Strip {
                radius: 0.0114,
                width: 60e-6,
            },
            1.95e5,
            128,
            8,
        ),
    ] {
        let c = contact(geometry, load);
        let run = |tolerance: f64| {
            let settings = AreaSolverSettings {
                nx,
                ny,
                tolerance,
                ..Default::default()
            };
            let mut solver = AreaSolver::new(&c, &settings).unwrap();
            let sol = solver.solve(&AreaProblem::smooth(c.clone()), None).unwrap();
            assert!(sol.converged(), "{tolerance}: {:?}", sol.status);
            sol
        };
        let (stopped, exact) = (run(1e-8), run(1e-12));
        let err = stopped
            .pressure
            .iter()
            .zip(&exact.pressure)
            .fold(0.0f64, |a, (s, e)| a.max((s - e).abs()));
        let p_h = c.hertz_scales().unwrap().1;
        eprintln!(
            "{nx}x{ny}: error {:.2e} p_H, Newton {} vs {}",
            err / p_h,
            stopped.iterations,
            exact.iterations
        );
        assert!(err / p_h < 1e-8, "{nx}x{ny}: error {:.2e} p_H", err / p_h);
        assert!(
            stopped.iterations < exact.iterations,
            "{nx}x{ny}: {} vs {} Newton steps",
            stopped.iterations,
            exact.iterations
        );
    }
}

/// The matrix-free Jacobian (exact kernel) equals a central finite difference of the
/// Reynolds rows, for a textured point contact and a textured strip with sliding and
/// Ree–Eyring, including the H0 column and the load row; under both cavitation models
/// (JFO with a ruptured outlet, theta 0.6..0.8, so both kinds of column are checked), and
/// with the limited Couette scheme under JFO.
#[test]
fn jacobian_product_matches_finite_differences() {
    for (couette, (cavitation, geometry, load, ny)) in [
        (CouetteScheme::SecondOrder, Cavitation::Reynolds),
        (CouetteScheme::SecondOrder, Cavitation::MassConserving),
        (CouetteScheme::Limited, Cavitation::MassConserving),
    ]
    .into_iter()
    .flat_map(|(couette, cav)| {
        [
            (
                AreaGeometry::Point {
                    radius_x: 0.01,
                    radius_y: 0.02,
                },
                50.0,
                17,
            ),
            (
                AreaGeometry::Strip {
                    radius: 0.0114,
                    width: 60e-6,
                },
                1.95e5,
                6,
            ),
        ]
        .map(|(geo, load, ny)| (couette, (cav, geo, load, ny)))
    }) {
        let c = contact(geometry, load);
        let settings = AreaSolverSettings {
            nx: 21,
            ny,
            cavitation,
            couette,
            ..Default::default()
        };
        let mut solver = AreaSolver::new(&c, &settings).unwrap();
        let g = solver.g;
        let n = g.n();
        let texture: Vec<f64> = (0..n)
            .map(|k| 0.2e-6 * ((k % g.nx) as f64 * 0.9 + (k / g.nx) as f64 * 1.3).sin())
            .collect();
        let problem = AreaProblem {
            texture,
            ..AreaProblem::smooth(c)
        };
        let (mut p, h0) = solver.hertz_start(&problem);
        for (k, v) in p.iter_mut().enumerate() {
            if g.is_unknown(k % g.nx, k / g.nx) {
                *v = (*v + 0.05) * (1.0 + 0.1 * (k as f64).sin());
                if cavitation == Cavitation::MassConserving && k % g.nx > 14 {
                    *v = -0.3 + 0.1 * (k as f64).sin();
                }
            }
        }
        let m = Model::new(&problem, &settings, g);
        let ev = solver.evaluate(&m, &p, h0);
        let diag = solver.diagonal(&m, &ev);
        let (_, mut rows) = solver.rows(&m, &ev, &p, &diag, true);
        for (k, r) in rows.iter_mut().enumerate() {
            if g.is_unknown(k % g.nx, k / g.nx) {
                r.scale = -1.0 / diag[k];
            }
        }
        let mut worst = 0.0f64;
        let mut e = vec![0.0; n + 1];
        let mut jv = vec![0.0; n + 1];
        for col in (0..n).step_by(7).chain([n]) {
            if col < n && !g.is_unknown(col % g.nx, col / g.nx) {
                continue;
            }
            e.iter_mut().for_each(|v| *v = 0.0);
            e[col] = 1.0;
            solver.jacobian_apply(&rows, &e, &mut jv);
            let hstep = 1e-6;
            let (mut pp, mut pm) = (p.clone(), p.clone());
            let (mut h0p, mut h0m) = (h0, h0);
            if col < n {
                pp[col] += hstep;
                pm[col] -= hstep;
            } else {
                h0p += hstep;
                h0m -= hstep;
            }
            let rp = solver.evaluate(&m, &pp, h0p).r;
            let rm = solver.evaluate(&m, &pm, h0m).r;
            for k in 0..n {
                if !g.is_unknown(k % g.nx, k / g.nx) {
                    continue;
                }
                let fd = -(rp[k] - rm[k]) / (2.0 * hstep) / diag[k];
                let scale = 1.0 + fd.abs().max(jv[k].abs());
                worst = worst.max((jv[k] - fd).abs() / scale);
            }
            // Load row: dX dY / W per pressure unknown, 0 for H0.
            let expect = if col < n {
                g.dx * g.dy / g.load_target
            } else {
                0.0
            };
            assert!((jv[n] - expect).abs() < 1e-12);
        }
        assert!(
            worst < 1e-5,
            "{couette:?}, {cavitation:?}, {geometry:?}: worst relative error {worst:.3e}"
        );
    }
}
