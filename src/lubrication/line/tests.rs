//! Unit tests of the line solver's internals: the analytic Jacobian against finite
//! differences, the matrix-free product, the band preconditioner with GMRES and the banded LU.

use faer::Mat;

use super::jacobian::{Row, StructuredJacobian, contact_scale, diagonal};
use super::linear::{BandLu, BandPreconditioner, gmres, lu_solve};
use super::model::{Model, Scales, evaluate, grid};
use super::newton::{DENSE_MAX_UNKNOWNS, WIDE_BAND, dense_step, wide_band_step};
use super::sequencing::hertz_start;
use super::*;
use crate::lubrication::deformation::{DenseLineDeformation, LineDeformation};

fn contact(dh_b: f64) -> LineContact {
    LineContact {
        load_per_length: 1.95e5,
        radius: 11.4e-3,
        e_reduced: 229e9,
        u1: 2.5,
        u2: 1.86,
        lubricant: Lubricant {
            dh_b,
            ..Lubricant::default()
        },
        temperature: 313.15,
    }
}

/// Largest relative difference `|J - FD| / (1 + max(|J|, |FD|))` between the dense Jacobian
/// `jac` of the interior rows (columns `P_1..P_{n-2}`, `H0`) and central differences (step
/// 1e-6) of `rows(P, H0)`, the per-node row values whose derivative `jac` holds.
fn worst_against_finite_differences(
    jac: &[f64],
    p: &[f64],
    h0: f64,
    mut rows: impl FnMut(&[f64], f64) -> Vec<f64>,
) -> f64 {
    let n = p.len();
    let nu = n - 1;
    let step = 1e-6;
    let mut worst = 0.0f64;
    for k in 0..nu {
        let (mut pp, mut pm) = (p.to_vec(), p.to_vec());
        let (mut h0p, mut h0m) = (h0, h0);
        if k < nu - 1 {
            pp[k + 1] += step;
            pm[k + 1] -= step;
        } else {
            h0p += step;
            h0m -= step;
        }
        let (fp, fm) = (rows(&pp, h0p), rows(&pm, h0m));
        for i in 1..n - 1 {
            let fd = (fp[i] - fm[i]) / (2.0 * step);
            let an = jac[(i - 1) * nu + k];
            worst = worst.max((an - fd).abs() / (1.0 + an.abs().max(fd.abs())));
        }
    }
    worst
}

/// The analytic Jacobian of the Reynolds rows equals a central finite difference.
fn check_jacobian(rheology: Rheology, scheme: CouetteScheme) {
    let problem = LineProblem::smooth(contact(1.34));
    let settings = LineSolverSettings {
        nodes: 41,
        rheology,
        couette: scheme,
        ..Default::default()
    };
    let s = Scales::new(&problem.contact).unwrap();
    let m = Model::new(&problem, &settings, s);
    let n = settings.nodes;
    let nu = n - 1;
    let x = grid(&settings);
    let mut def = DenseLineDeformation::hertzian(n, settings.dx());
    let kernel: Vec<f64> = (0..n).map(|k| def.coefficient(k as isize)).collect();
    let start = hertz_start(&settings, &s, &mut def, &problem);
    let mut p = start.p.clone();
    for (i, v) in p.iter_mut().enumerate() {
        *v = (*v + 0.05) * (1.0 + 0.1 * (i as f64).sin());
    }
    p[0] = 0.0;
    p[n - 1] = 0.0;
    let h0 = start.h0;
    let mut kp = vec![0.0; n];
    let ev = evaluate(&m, &mut def, &x, &p, h0, &mut kp);
    // All Reynolds rows with unit scaling, to test dR/du itself.
    let diag = vec![1.0; n];
    let w = vec![Row::Reynolds; n];
    let mut jac = vec![0.0; nu * nu];
    StructuredJacobian::new(&m, &ev, &p, &diag, &w, 1.0).dense(&kernel, &mut jac);
    let worst = worst_against_finite_differences(&jac, &p, h0, |pt, h0t| {
        let r = evaluate(&m, &mut def, &x, pt, h0t, &mut kp).r;
        r.iter().map(|v| -v).collect()
    });
    assert!(
        worst < 1e-5,
        "{rheology:?} {scheme:?}: worst relative Jacobian error {worst:.3e}"
    );
}

/// A Newton state of the paper contact on `n` nodes (perturbed Hertz pressure, some nodes
/// cavitated) and its structured Jacobian.
fn jacobian_state(n: usize) -> (StructuredJacobian, Vec<f64>, DenseLineDeformation, Vec<f64>) {
    let problem = LineProblem::smooth(contact(1.34));
    let settings = LineSolverSettings {
        nodes: n,
        ..Default::default()
    };
    let s = Scales::new(&problem.contact).unwrap();
    let m = Model::new(&problem, &settings, s);
    let x = grid(&settings);
    let mut def = DenseLineDeformation::hertzian(n, settings.dx());
    let kernel: Vec<f64> = (0..n).map(|k| def.coefficient(k as isize)).collect();
    let start = hertz_start(&settings, &s, &mut def, &problem);
    let mut p = start.p.clone();
    for (i, v) in p.iter_mut().enumerate() {
        *v = (*v + 0.05) * (1.0 + 0.1 * (i as f64).sin());
    }
    p[0] = 0.0;
    p[n - 1] = 0.0;
    let mut kp = vec![0.0; n];
    let ev = evaluate(&m, &mut def, &x, &p, start.h0, &mut kp);
    let diag = diagonal(&m, &def, &ev, &p);
    let w = mixed_rows(n);
    let j = StructuredJacobian::new(&m, &ev, &p, &diag, &w, contact_scale(&def));
    let mut dense = vec![0.0; (n - 1) * (n - 1)];
    j.dense(&kernel, &mut dense);
    (j, kernel, def, dense)
}

/// The rows of the test states: every third node cavitated, every seventh (not cavitated) in
/// contact, the rest Reynolds rows.
fn mixed_rows(n: usize) -> Vec<Row> {
    (0..n)
        .map(|i| match (i % 3, i % 7) {
            (0, _) => Row::Cavitated,
            (_, 0) => Row::Contact,
            _ => Row::Reynolds,
        })
        .collect()
}

/// A contact row of the Jacobian is the derivative of `c H_i`: against a central finite
/// difference of the film of `evaluate` in every pressure and in `H0`, to 1e-7 relative.
#[test]
fn contact_rows_are_the_film_derivative() {
    let n = 41;
    let problem = LineProblem::smooth(contact(1.34));
    let settings = LineSolverSettings {
        nodes: n,
        ..Default::default()
    };
    let s = Scales::new(&problem.contact).unwrap();
    let m = Model::new(&problem, &settings, s);
    let nu = n - 1;
    let x = grid(&settings);
    let mut def = DenseLineDeformation::hertzian(n, settings.dx());
    let kernel: Vec<f64> = (0..n).map(|k| def.coefficient(k as isize)).collect();
    let start = hertz_start(&settings, &s, &mut def, &problem);
    let p = start.p.clone();
    let mut kp = vec![0.0; n];
    let ev = evaluate(&m, &mut def, &x, &p, start.h0, &mut kp);
    let diag = diagonal(&m, &def, &ev, &p);
    let c = contact_scale(&def);
    assert!(c > 0.0 && c.is_finite());
    let rows = vec![Row::Contact; n];
    let mut jac = vec![0.0; nu * nu];
    StructuredJacobian::new(&m, &ev, &p, &diag, &rows, c).dense(&kernel, &mut jac);
    let worst = worst_against_finite_differences(&jac, &p, start.h0, |pt, h0t| {
        let h = evaluate(&m, &mut def, &x, pt, h0t, &mut kp).h;
        h.iter().map(|v| c * v).collect()
    });
    eprintln!("contact rows vs finite differences: {worst:.3e}");
    assert!(worst < 1e-7, "contact-row Jacobian error {worst:.3e}");
    // The own-node entry is 1 by the choice of c (the scaled self-influence).
    assert!((jac[(n / 2 - 1) * nu + n / 2 - 1] - 1.0).abs() < 1e-12);
}

fn dense_mul(a: &[f64], v: &[f64]) -> Vec<f64> {
    let nu = v.len();
    (0..nu)
        .map(|r| (0..nu).map(|c| a[r * nu + c] * v[c]).sum())
        .collect()
}

/// The matrix-free product (one kernel application) equals the dense Jacobian times v.
#[test]
fn matrix_free_product_equals_dense_jacobian() {
    let n = 61;
    let (j, _, mut def, dense) = jacobian_state(n);
    let nu = n - 1;
    let v: Vec<f64> = (0..nu).map(|k| (0.37 * k as f64).cos() + 0.1).collect();
    let reference = dense_mul(&dense, &v);
    let mut out = vec![0.0; nu];
    let (mut e, mut u) = (vec![0.0; n], vec![0.0; n]);
    let before = def.evaluations();
    j.apply(&mut def, &v, &mut out, &mut e, &mut u);
    assert_eq!(
        def.evaluations(),
        before + 1,
        "one kernel application per product"
    );
    let scale = reference.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let err = reference
        .iter()
        .zip(&out)
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()))
        / scale;
    eprintln!("matrix-free vs dense product: {err:.3e}");
    assert!(err < 1e-13, "matrix-free vs dense: {err:.3e}");
}

/// With the band covering the whole matrix the preconditioner is the exact inverse; with a
/// narrow band GMRES still reaches a tight tolerance, and both match the dense LU step.
#[test]
fn band_preconditioner_and_gmres_solve_the_newton_system() {
    let n = 61;
    let (j, kernel, mut def, _) = jacobian_state(n);
    let nu = n - 1;
    let b: Vec<f64> = (0..nu).map(|k| (0.11 * k as f64).sin() + 0.2).collect();
    let exact = dense_step(&j, &kernel, &b.iter().map(|v| -v).collect::<Vec<_>>());
    let check = |x: &[f64], tol: f64, what: &str| {
        let s = exact.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let err = exact
            .iter()
            .zip(x)
            .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()))
            / s;
        eprintln!("{what}: {err:.3e} relative to the dense LU step");
        assert!(err < tol, "{what}: {err:.3e}");
    };
    let full = BandPreconditioner::new(&j, &kernel, nu).unwrap();
    let mut x = b.clone();
    full.apply(&mut x);
    check(&x, 1e-9, "full-band preconditioner");
    let narrow = BandPreconditioner::new(&j, &kernel, 4).unwrap();
    let (mut e, mut u) = (vec![0.0; n], vec![0.0; n]);
    let mut x = vec![0.0; nu];
    let bn = b.iter().map(|v| v * v).sum::<f64>().sqrt();
    let (its, res) = gmres(
        |v, out| j.apply(&mut def, v, out, &mut e, &mut u),
        |v| narrow.apply(v),
        &b,
        &mut x,
        1e-12 * bn,
        8,
        400,
    );
    eprintln!("GMRES: {its} products, residual {:.3e} of ||b||", res / bn);
    assert!(res <= 1e-12 * bn, "GMRES residual {res:.3e} after {its}");
    check(&x, 1e-8, "GMRES, band 4, restart 8");
}

/// The wide-band exact step, the fallback above the dense limit, is the dense LU's step: on
/// a Newton state larger than the limit and wider than the band (so the band preconditioner
/// is not exact and GMRES does the rest) they agree to 1e-9 relative, the cavitated rows
/// exactly.
#[test]
fn wide_band_step_equals_the_dense_step() {
    let n = 801;
    assert!(n - 1 > DENSE_MAX_UNKNOWNS);
    assert!(n - 1 > 4 * WIDE_BAND);
    let (j, kernel, mut def, _) = jacobian_state(n);
    let nu = n - 1;
    let f: Vec<f64> = (0..nu).map(|k| (0.013 * k as f64).sin() + 0.2).collect();
    let w = mixed_rows(n);
    let exact = dense_step(&j, &kernel, &f);
    let (e, u) = (&mut vec![0.0; n], &mut vec![0.0; n]);
    let (step, products) = wide_band_step(&j, &mut def, &kernel, &f, &w, e, u);
    let scale = exact.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let err = exact
        .iter()
        .zip(&step)
        .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()))
        / scale;
    eprintln!("wide-band step: {products} products, {err:.3e} relative to the dense LU step");
    assert!(err < 1e-9, "wide-band vs dense step: {err:.3e}");
    assert!(products > 1, "the band alone is not the exact inverse here");
    for r in (0..nu - 1).filter(|r| w[r + 1] == Row::Cavitated) {
        assert_eq!(step[r], -f[r], "cavitated row {r}");
    }
}

/// The banded LU with pivoting equals a dense solve on a random band matrix whose
/// diagonal is small (so rows are interchanged): a general band and the preconditioner's
/// (4, 4) band, which has its own fixed-size solve.
#[test]
fn band_lu_with_pivoting_equals_dense_solve() {
    band_lu_equals_dense_solve(40, 3, 2);
    band_lu_equals_dense_solve(40, 4, 4);
    band_lu_equals_dense_solve(7, 4, 4);
}

fn band_lu_equals_dense_solve(n: usize, kl: usize, ku: usize) {
    let mut lu = BandLu::zeros(n, kl, ku);
    let mut a = Mat::<f64>::zeros(n, n);
    for r in 0..n {
        for c in r.saturating_sub(kl)..=(r + ku).min(n - 1) {
            let v = if r == c {
                1e-3
            } else {
                ((r * 7 + c * 13) as f64).sin()
            };
            lu.set(r, c, v);
            a[(r, c)] = v;
        }
    }
    lu.factor();
    assert!(lu.ok);
    assert!(lu.piv.iter().enumerate().any(|(j, &p)| p != j));
    let b: Vec<f64> = (0..n).map(|k| 1.0 + k as f64 * 0.1).collect();
    let mut x = b.clone();
    lu.solve(&mut x);
    let mut rhs = Mat::from_fn(n, 1, |r, _| b[r]);
    lu_solve(&mut a, &mut rhs);
    let err = (0..n).fold(0.0f64, |m, r| m.max((x[r] - rhs[(r, 0)]).abs()));
    let s = (0..n).fold(0.0f64, |m, r| m.max(rhs[(r, 0)].abs()));
    eprintln!(
        "band LU ({kl}, {ku}) vs dense LU at n = {n}: {:.3e}",
        err / s
    );
    assert!(err / s < 1e-11, "({kl}, {ku}), n = {n}: {:.3e}", err / s);
}

#[test]
fn jacobian_matches_finite_differences() {
    check_jacobian(Rheology::Newtonian, CouetteScheme::SecondOrder);
    check_jacobian(Rheology::Newtonian, CouetteScheme::FirstOrder);
    check_jacobian(Rheology::ReeEyring, CouetteScheme::SecondOrder);
    check_jacobian(Rheology::ReeEyring, CouetteScheme::Limited);
}

/// The start residual is the residual the solver's convergence test reads: below its
/// tolerance at a converged solution, the solve from there takes no step, and a start moved
/// off the solution (its pressure scaled by 1.1) begins far above it. Rejects a warm start
/// from another grid.
#[test]
fn start_residual_is_the_solvers_first_residual() {
    let settings = LineSolverSettings {
        nodes: 256,
        ..Default::default()
    };
    let problem = LineProblem::smooth(contact(1.34));
    let mut d = DenseLineDeformation::hertzian(settings.nodes, settings.dx());
    let sol = solve(&problem, &settings, &mut d, None).unwrap();
    assert!(sol.converged());
    let at_solution = start_residual(&problem, &settings, &mut d, &sol).unwrap();
    assert!(at_solution < 1e-9, "{at_solution:.2e}");
    let again = solve(&problem, &settings, &mut d, Some(&sol)).unwrap();
    assert!(again.iterations <= 1, "{}", again.iterations);
    let moved = LineSolution {
        pressure: sol.pressure.iter().map(|p| 1.1 * p).collect(),
        ..sol.clone()
    };
    let off = start_residual(&problem, &settings, &mut d, &moved).unwrap();
    assert!(off > 1e-3, "{off:.2e}");
    let coarse = LineSolution {
        pressure: vec![0.0; 128],
        ..sol
    };
    assert!(start_residual(&problem, &settings, &mut d, &coarse).is_err());
}

/// The (4, 4) band solve with its rows in registers is the fixed-size solve bit for bit, with
/// and without row interchanges, on the smallest system it takes and on a long one.
#[test]
fn register_band_solve_equals_the_fixed_size_solve() {
    for n in [17, 2048] {
        for diag in [10.0, 1e-3] {
            let mut lu = BandLu::zeros(n, 4, 4);
            for r in 0..n {
                for c in r.saturating_sub(4)..=(r + 4).min(n - 1) {
                    let v = if r == c {
                        diag
                    } else {
                        ((r * 7 + c * 13) as f64).sin()
                    };
                    lu.set(r, c, v);
                }
            }
            lu.factor();
            assert!(lu.ok);
            let swaps = lu.piv.iter().enumerate().filter(|(j, p)| j != *p).count();
            assert_eq!(
                swaps == 0,
                diag > 1.0,
                "n {n}, diagonal {diag}: {swaps} swaps"
            );
            let b: Vec<f64> = (0..n).map(|k| 1.0 + k as f64 * 0.1).collect();
            let mut x = b.clone();
            lu.solve(&mut x);
            let mut y = b.clone();
            lu.solve_fixed::<4, 8>(&mut y);
            assert_eq!(x, y, "n {n}, diagonal {diag}");
        }
    }
}
