//! The constraint-handling step: a full quadratic model fitted by least squares to the
//! evaluations so far, minimized inside a trust region and the linear manufacturing
//! constraints by a second-order cone program (clarabel).
//!
//! Model (unit-cube coordinates, `z = x - x_c` about the incumbent `x_c`):
//! `q(z) = c + g.z + z^T H z / 2`, with `(d + 1)(d + 2)/2` coefficients, fitted with faer's
//! Householder QR to the evaluations nearest the incumbent (columns scaled by the radius of
//! the points used; a fit whose R has `min |R_ii| / max |R_ii| < 1e-10` is rejected as badly
//! poised).
//!
//! Step: `min_z g.z + z^T H+ z / 2` subject to `A (x_c + z) <= b`, `0 <= x_c + z <= 1` and the
//! second-order cone `||z||_2 <= Delta`. `H+` is `H` with its eigenvalues (faer self-adjoint
//! eigen-decomposition) clipped below at `EIG_FLOOR max(1, max |lambda|)`: an indefinite or
//! flat model is convexified, so the program is a convex SOCP. The solution returned by
//! clarabel satisfies its constraints to its feasibility tolerance; the step is then pulled
//! back along the segment from the (feasible) incumbent by the exact ratio test, so the
//! returned point satisfies the linear and box constraints and the ball up to round-off.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT,
    SolverStatus, SupportedConeT,
};
use faer::linalg::solvers::SolveLstsq;
use faer::{Mat, Side};

use crate::error::{CimtError, Result};
use crate::optimize::constraints::csc_from_rows;

/// Relative floor of the eigenvalues of the convexified model Hessian.
pub const EIG_FLOOR: f64 = 1.0e-8;

/// Number of coefficients of a full quadratic in `d` variables, `(d + 1)(d + 2) / 2`.
pub fn n_coefficients(d: usize) -> usize {
    (d + 1) * (d + 2) / 2
}

/// A quadratic model `q(x) = c + g.(x - center) + (x - center)^T H (x - center) / 2`.
#[derive(Debug, Clone, PartialEq)]
pub struct Quadratic {
    /// Expansion point.
    pub center: Vec<f64>,
    /// Value at the centre.
    pub c: f64,
    /// Gradient at the centre.
    pub g: Vec<f64>,
    /// Hessian (symmetric, row-major).
    pub h: Vec<Vec<f64>>,
}

impl Quadratic {
    /// The model value at `x`.
    pub fn value(&self, x: &[f64]) -> f64 {
        let z: Vec<f64> = x.iter().zip(&self.center).map(|(a, b)| a - b).collect();
        let mut q = self.c;
        for i in 0..z.len() {
            q += self.g[i] * z[i];
            for j in 0..z.len() {
                q += 0.5 * z[i] * self.h[i][j] * z[j];
            }
        }
        q
    }
}

// Matrix code: the symmetric index loops read clearer than iterator chains.
#[allow(clippy::needless_range_loop)]
/// Fits a quadratic about `center` to `(points[k], values[k])` by least squares. Needs at
/// least [`n_coefficients`] points; errors when the points do not determine a quadratic.
pub fn fit_quadratic(points: &[Vec<f64>], values: &[f64], center: &[f64]) -> Result<Quadratic> {
    let d = center.len();
    let m = n_coefficients(d);
    if points.len() < m || points.len() != values.len() {
        return Err(CimtError::invalid(
            "surrogate points",
            points.len(),
            format!("at least (d+1)(d+2)/2 = {m} points with one value each"),
        ));
    }
    let radius = points
        .iter()
        .map(|p| dist(p, center))
        .fold(0.0f64, f64::max)
        .max(f64::MIN_POSITIVE);
    let row = |p: &[f64]| -> Vec<f64> {
        let w: Vec<f64> = p
            .iter()
            .zip(center)
            .map(|(a, b)| (a - b) / radius)
            .collect();
        let mut r = Vec::with_capacity(m);
        r.push(1.0);
        r.extend_from_slice(&w);
        for i in 0..d {
            r.push(0.5 * w[i] * w[i]);
            for j in i + 1..d {
                r.push(w[i] * w[j]);
            }
        }
        r
    };
    let rows: Vec<Vec<f64>> = points.iter().map(|p| row(p)).collect();
    let v = Mat::<f64>::from_fn(points.len(), m, |i, j| rows[i][j]);
    let rhs = Mat::<f64>::from_fn(points.len(), 1, |i, _| values[i]);
    let qr = v.qr();
    let r = qr.thin_R();
    let diag: Vec<f64> = (0..m).map(|i| r[(i, i)].abs()).collect();
    let (lo, hi) = diag
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    if !(hi > 0.0 && lo / hi >= 1e-10) {
        return Err(CimtError::invalid(
            "surrogate points",
            format!("min/max |R_ii| = {:.1e}", lo / hi),
            "points that determine a quadratic (well poised)",
        ));
    }
    let coef = qr.solve_lstsq(&rhs);
    let mut g = vec![0.0; d];
    let mut h = vec![vec![0.0; d]; d];
    for i in 0..d {
        g[i] = coef[(1 + i, 0)] / radius;
    }
    let mut k = 1 + d;
    for i in 0..d {
        h[i][i] = coef[(k, 0)] / (radius * radius);
        k += 1;
        for j in i + 1..d {
            h[i][j] = coef[(k, 0)] / (radius * radius);
            h[j][i] = h[i][j];
            k += 1;
        }
    }
    Ok(Quadratic {
        center: center.to_vec(),
        c: coef[(0, 0)],
        g,
        h,
    })
}

/// The Hessian with its eigenvalues clipped below at `EIG_FLOOR max(1, max |lambda|)`, and
/// whether any was clipped.
pub fn convexify(h: &[Vec<f64>]) -> Result<(Vec<Vec<f64>>, bool)> {
    let d = h.len();
    if d == 0 {
        return Ok((vec![], false));
    }
    let a = Mat::<f64>::from_fn(d, d, |i, j| 0.5 * (h[i][j] + h[j][i]));
    let evd = a
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| CimtError::NotConverged {
            solver: format!("surrogate Hessian eigensolver ({e:?})"),
            iterations: 0,
            residual: f64::NAN,
            tolerance: 0.0,
        })?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let scale = (0..d).map(|i| s[i].abs()).fold(1.0f64, f64::max);
    let floor = EIG_FLOOR * scale;
    let mut clipped = false;
    let lam: Vec<f64> = (0..d)
        .map(|i| {
            if s[i] < floor {
                clipped = true;
                floor
            } else {
                s[i]
            }
        })
        .collect();
    let out = (0..d)
        .map(|i| {
            (0..d)
                .map(|j| (0..d).map(|k| u[(i, k)] * lam[k] * u[(j, k)]).sum())
                .collect()
        })
        .collect();
    Ok((out, clipped))
}

/// A trust-region step of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The proposed point (unit cube), feasible for the linear and box constraints.
    pub x: Vec<f64>,
    /// clarabel's solution point `x_c + z*` before the pull-back.
    pub solver_x: Vec<f64>,
    /// Largest constraint violation of `solver_x` (linear rows, box, ball), unit-cube units.
    pub solver_violation: f64,
    /// Model value at `x`.
    pub predicted: f64,
    /// Whether the Hessian was convexified.
    pub convexified: bool,
    /// Length `||x - x_c||_2`.
    pub length: f64,
}

/// The linear and box constraints `A x <= b`, `0 <= x <= 1` and the ball of the step problem.
#[derive(Debug, Clone, PartialEq)]
pub struct StepConstraints {
    /// Rows of `A` (unit-cube coordinates).
    pub a: Vec<Vec<f64>>,
    /// Right-hand sides.
    pub b: Vec<f64>,
}

impl StepConstraints {
    /// Largest violation at `x` of the rows, the box and the ball `||x - c|| <= delta`.
    pub fn violation(&self, x: &[f64], c: &[f64], delta: f64) -> f64 {
        let mut v: f64 = 0.0;
        for (row, b) in self.a.iter().zip(&self.b) {
            v = v.max(dot(row, x) - b);
        }
        for &xi in x {
            v = v.max(-xi).max(xi - 1.0);
        }
        v.max(dist(x, c) - delta)
    }
}

#[allow(clippy::needless_range_loop)]
/// Minimizes the convexified model inside `||x - center|| <= delta`, `0 <= x <= 1` and
/// `A x <= b` with clarabel; `None` when clarabel does not solve it.
pub fn trust_region_step(
    model: &Quadratic,
    delta: f64,
    cons: &StepConstraints,
) -> Result<Option<Step>> {
    let d = model.center.len();
    let xc = &model.center;
    let (hp, convexified) = convexify(&model.h)?;
    // P: upper triangle of H+.
    let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..d {
        for j in i..d {
            if hp[i][j] != 0.0 {
                pi.push(i);
                pj.push(j);
                pv.push(hp[i][j]);
            }
        }
    }
    let p = CscMatrix::new_from_triplets(d, d, pi, pj, pv);
    let q = model.g.clone();
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    for (row, b) in cons.a.iter().zip(&cons.b) {
        rows.push(row.clone());
        rhs.push(b - dot(row, xc));
    }
    for k in 0..d {
        let mut up = vec![0.0; d];
        up[k] = 1.0;
        rows.push(up);
        rhs.push(1.0 - xc[k]);
        let mut lo = vec![0.0; d];
        lo[k] = -1.0;
        rows.push(lo);
        rhs.push(xc[k]);
    }
    let n_lin = rows.len();
    rows.push(vec![0.0; d]);
    rhs.push(delta);
    for k in 0..d {
        let mut r = vec![0.0; d];
        r[k] = -1.0;
        rows.push(r);
        rhs.push(0.0);
    }
    let a = csc_from_rows(&rows, d);
    let cones: [SupportedConeT<f64>; 2] = [NonnegativeConeT(n_lin), SecondOrderConeT(d + 1)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_feas(1e-10)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .build()
        .expect("valid clarabel settings");
    let mut solver = DefaultSolver::new(&p, &q, &a, &rhs, &cones, settings)
        .map_err(|e| CimtError::invalid("surrogate step", format!("{e}"), "a well-formed SOCP"))?;
    solver.solve();
    if !matches!(
        solver.solution.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    ) {
        return Ok(None);
    }
    let z = solver.solution.x.clone();
    let solver_x: Vec<f64> = xc.iter().zip(&z).map(|(a, b)| a + b).collect();
    let solver_violation = cons.violation(&solver_x, xc, delta);
    // Exact ratio test along x_c + t z, t in [0, 1].
    let mut t: f64 = 1.0;
    for (row, b) in cons.a.iter().zip(&cons.b) {
        let (s, r) = (dot(row, &z), b - dot(row, xc));
        if s > 0.0 {
            t = t.min((r / s).max(0.0));
        }
    }
    for k in 0..d {
        if z[k] > 0.0 {
            t = t.min((1.0 - xc[k]) / z[k]);
        } else if z[k] < 0.0 {
            t = t.min(-xc[k] / z[k]);
        }
    }
    let zn = norm(&z);
    if zn > delta {
        t = t.min(delta / zn);
    }
    let t = t.max(0.0);
    let x: Vec<f64> = xc
        .iter()
        .zip(&z)
        .map(|(a, b)| (a + t * b).clamp(0.0, 1.0))
        .collect();
    Ok(Some(Step {
        predicted: model.value(&x),
        length: dist(&x, xc),
        x,
        solver_x,
        solver_violation,
        convexified,
    }))
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// Euclidean distance.
pub fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn exact(x: &[f64]) -> f64 {
        // 3 + x0 - 2 x1 + 0.5 x2 + 2 x0^2 + 0.7 x0 x1 - 1.5 x1^2 + 0.3 x1 x2 + x2^2
        3.0 + x[0] - 2.0 * x[1] + 0.5 * x[2] + 2.0 * x[0] * x[0] + 0.7 * x[0] * x[1]
            - 1.5 * x[1] * x[1]
            + 0.3 * x[1] * x[2]
            + x[2] * x[2]
    }

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn fit_recovers_an_exact_quadratic() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let pts: Vec<Vec<f64>> = (0..14)
            .map(|_| (0..3).map(|_| rng.random::<f64>()).collect())
            .collect();
        let vals: Vec<f64> = pts.iter().map(|p| exact(p)).collect();
        let c = vec![0.4, 0.5, 0.6];
        let q = fit_quadratic(&pts, &vals, &c).unwrap();
        // Analytic gradient and Hessian at c.
        let g = [
            1.0 + 4.0 * 0.4 + 0.7 * 0.5,
            -2.0 + 0.7 * 0.4 - 3.0 * 0.5 + 0.3 * 0.6,
            0.5 + 0.3 * 0.5 + 2.0 * 0.6,
        ];
        let h = [[4.0, 0.7, 0.0], [0.7, -3.0, 0.3], [0.0, 0.3, 2.0]];
        assert!((q.c - exact(&c)).abs() < 1e-10, "c {}", q.c - exact(&c));
        for i in 0..3 {
            assert!(
                (q.g[i] - g[i]).abs() < 1e-10,
                "g{i}: {} vs {}",
                q.g[i],
                g[i]
            );
            for j in 0..3 {
                assert!(
                    (q.h[i][j] - h[i][j]).abs() < 1e-10,
                    "h{i}{j}: {}",
                    q.h[i][j]
                );
            }
        }
        // Too few or degenerate (collinear) points are refused.
        assert!(fit_quadratic(&pts[..9], &vals[..9], &c).is_err());
        let line: Vec<Vec<f64>> = (0..12).map(|k| vec![k as f64 * 0.1; 3]).collect();
        let lv: Vec<f64> = line.iter().map(|p| exact(p)).collect();
        assert!(fit_quadratic(&line, &lv, &c).is_err());
    }

    #[test]
    fn step_of_a_convex_model_is_the_constrained_minimizer() {
        // q = (x0 - 1)^2 + (x1 - 0.9)^2 about c = (0.2, 0.2); constraint x0 + x1 <= 1.
        // Minimizer on the line: (0.55, 0.45); distance from c = 0.430 < delta = 0.6.
        let c = vec![0.2, 0.2];
        let model = Quadratic {
            center: c.clone(),
            c: 0.64 + 0.49,
            g: vec![2.0 * (0.2 - 1.0), 2.0 * (0.2 - 0.9)],
            h: vec![vec![2.0, 0.0], vec![0.0, 2.0]],
        };
        let cons = StepConstraints {
            a: vec![vec![1.0, 1.0]],
            b: vec![1.0],
        };
        let s = trust_region_step(&model, 0.6, &cons).unwrap().unwrap();
        assert!(
            s.solver_violation <= 1e-8,
            "clarabel violation {}",
            s.solver_violation
        );
        assert!(
            cons.violation(&s.x, &c, 0.6) <= 1e-15,
            "pulled-back violation"
        );
        assert!(
            (s.x[0] - 0.55).abs() < 1e-7 && (s.x[1] - 0.45).abs() < 1e-7,
            "{:?}",
            s.x
        );
        assert!(!s.convexified);
        // A small trust region binds: the step has length delta.
        let s = trust_region_step(&model, 0.1, &cons).unwrap().unwrap();
        assert!(
            s.solver_violation <= 1e-8,
            "clarabel violation {}",
            s.solver_violation
        );
        assert!((s.length - 0.1).abs() < 1e-7, "length {}", s.length);
    }

    #[test]
    fn indefinite_model_is_convexified_and_stays_feasible() {
        let c = vec![0.5, 0.5];
        let model = Quadratic {
            center: c.clone(),
            c: 0.0,
            g: vec![0.3, -0.1],
            h: vec![vec![-1.0, 0.2], vec![0.2, 0.5]],
        };
        let cons = StepConstraints {
            a: vec![vec![-1.0, 0.0], vec![0.5, 1.0]],
            b: vec![-0.45, 1.0],
        };
        let (hp, clipped) = convexify(&model.h).unwrap();
        assert!(clipped);
        // H+ keeps the positive eigenpair: trace(H+) = 0.5 + 0.2^2 ... check positive definiteness.
        let det = hp[0][0] * hp[1][1] - hp[0][1] * hp[1][0];
        assert!(hp[0][0] > 0.0 && det > 0.0, "{hp:?}");
        let s = trust_region_step(&model, 0.3, &cons).unwrap().unwrap();
        assert!(s.convexified);
        assert!(
            s.solver_violation <= 1e-8,
            "clarabel violation {}",
            s.solver_violation
        );
        assert!(cons.violation(&s.x, &c, 0.3) <= 1e-15);
    }
}
