//! Response-surface slices through the best design: a full quadratic response surface of the
//! weighted objective ([`crate::optimize::surrogate::fit_quadratic`]), fitted by least
//! squares to all evaluations of the best pattern at the search fidelity on the search grid,
//! evaluated along each variable over its whole range with the others held at the best
//! design.
//!
//! This is the classical quadratic response surface of a design of experiments: a global
//! smooth summary, not an interpolant (a function far from quadratic is smoothed), and it
//! costs no evaluations.

use crate::optimize::evaluator::Fidelity;
use crate::optimize::score::Scoring;
use crate::optimize::search::OptimizeResult;
use crate::optimize::surrogate::{dist, fit_quadratic, n_coefficients};

/// One slice of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Slice {
    /// Variable name.
    pub variable: String,
    /// Physical values of the variable along the slice, in its unit.
    pub x: Vec<f64>,
    /// Response-surface values of the weighted objective at `x`.
    pub y: Vec<f64>,
    /// How well the response surface fits the evaluations it was fitted to (the same for
    /// every slice of one surface).
    pub fit: FitQuality,
}

/// The fit quality of a response surface to its `points` evaluations.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FitQuality {
    /// Evaluations the surface was fitted to.
    pub points: usize,
    /// Coefficients of the quadratic.
    pub coefficients: usize,
    /// Coefficient of determination `1 - SS_res / SS_tot` on the fitted points (1: exact;
    /// NaN when the values do not vary).
    pub r2: f64,
    /// RMS of the residuals at the fitted points, in the objective's unit.
    pub rms: f64,
    /// Leave-one-out RMS prediction error: each point predicted by the surface fitted to
    /// the others, in the objective's unit (None with no more points than coefficients, or
    /// when no refit is well posed). Compare it with the objective differences the slice
    /// shows: a slice whose swing is below it says nothing.
    pub loo_rms: Option<f64>,
}

/// The fit quality of the quadratic `model` fitted about `center` to `(pts, vals)`.
fn fit_quality(
    model: &crate::optimize::surrogate::Quadratic,
    pts: &[Vec<f64>],
    vals: &[f64],
    center: &[f64],
) -> FitQuality {
    let n = pts.len();
    let mean = vals.iter().sum::<f64>() / n as f64;
    let ss_tot: f64 = vals.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = pts
        .iter()
        .zip(vals)
        .map(|(p, v)| (v - model.value(p)).powi(2))
        .sum();
    let m = n_coefficients(center.len());
    let mut errors = Vec::new();
    if n > m {
        for k in 0..n {
            let (p, v): (Vec<Vec<f64>>, Vec<f64>) = pts
                .iter()
                .zip(vals)
                .enumerate()
                .filter(|(i, _)| *i != k)
                .map(|(_, (p, v))| (p.clone(), *v))
                .unzip();
            if let Ok(q) = fit_quadratic(&p, &v, center) {
                errors.push(vals[k] - q.value(&pts[k]));
            }
        }
    }
    FitQuality {
        points: n,
        coefficients: m,
        r2: if ss_tot > 0.0 {
            1.0 - ss_res / ss_tot
        } else {
            f64::NAN
        },
        rms: (ss_res / n as f64).sqrt(),
        loo_rms: (!errors.is_empty())
            .then(|| (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt()),
    }
}

/// The slices of `points` points each through the best design at the search fidelity on the search grid
/// `fidelity`; empty when there is no best or too few evaluations for a quadratic.
pub fn slices(
    result: &OptimizeResult,
    scoring: &Scoring,
    fidelity: Fidelity,
    points: usize,
) -> Vec<Slice> {
    let Some(best) = &result.best else {
        return vec![];
    };
    let pattern = best.design.pattern.as_deref();
    let active = scoring.space.active(pattern);
    let d = active.len();
    if d == 0 || points < 2 {
        return vec![];
    }
    let x0 = scoring.space.unit(&best.design);
    let mut recs: Vec<(f64, Vec<f64>, f64)> = result
        .history
        .iter()
        .filter(|r| {
            r.design.pattern.as_deref() == pattern && r.fidelity == fidelity && r.level == 0
        })
        .filter(|r| r.evaluation.is_some() && r.score.objective.is_finite())
        .map(|r| (dist(&r.unit, &x0), r.unit.clone(), r.score.objective))
        .collect();
    recs.sort_by(|a, b| a.0.total_cmp(&b.0));
    recs.dedup_by(|a, b| a.1 == b.1);
    if recs.len() < n_coefficients(d) {
        return vec![];
    }
    let pts: Vec<Vec<f64>> = recs.iter().map(|r| r.1.clone()).collect();
    let vals: Vec<f64> = recs.iter().map(|r| r.2).collect();
    let Ok(model) = fit_quadratic(&pts, &vals, &x0) else {
        return vec![];
    };
    let fit = fit_quality(&model, &pts, &vals, &x0);
    (0..d)
        .map(|k| {
            let (lo, hi) = (0.0, 1.0);
            let var = &scoring.space.variables[active[k]];
            let (mut x, mut y) = (Vec::with_capacity(points), Vec::with_capacity(points));
            for j in 0..points {
                let mut u = x0.clone();
                u[k] = lo + (hi - lo) * j as f64 / (points - 1) as f64;
                x.push(var.from_unit(u[k]));
                y.push(model.value(&u));
            }
            Slice {
                variable: var.name.clone(),
                x,
                y,
                fit,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::{Plan, optimize};

    /// The constrained quadratic is exactly quadratic, so its response surface through the
    /// best design is the function itself: f(x0, 1.5) = (x0 - 1)^2 + 0.25 (+ the line bias).
    #[test]
    fn slices_of_an_exact_quadratic_are_exact() {
        let p = Plan::from_toml_str(
            include_str!("../../problems/plans/analytic-constrained.toml"),
            std::path::Path::new("."),
        )
        .unwrap();
        let scoring = Scoring::from_plan(&p);
        let r = optimize(
            &scoring,
            &p.optimizer,
            &p.analytic_evaluator().unwrap(),
            &mut |_| {},
        )
        .unwrap();
        let s = slices(&r, &scoring, Fidelity::Line, 11);
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].variable, "x0");
        let x1 = r.best.as_ref().unwrap().design.value("x1").unwrap();
        for (x, y) in s[0].x.iter().zip(&s[0].y) {
            let exact = (x - 1.0).powi(2)
                + (x1 - 2.0).powi(2)
                + crate::optimize::evaluator::ANALYTIC_LINE_BIAS;
            assert!((y - exact).abs() < 1e-9, "x0 = {x}: {y} vs {exact}");
        }
        assert_eq!((s[0].x[0], s[0].x[10]), (-2.0, 2.0), "whole range");
        // An exact quadratic: R^2 = 1 and every left-out point predicted exactly.
        let fit = s[0].fit;
        assert!(fit.points > fit.coefficients, "{fit:?}");
        assert!((fit.r2 - 1.0).abs() < 1e-12, "{fit:?}");
        assert!(fit.loo_rms.unwrap() < 1e-9 && fit.rms < 1e-9, "{fit:?}");
    }

    /// The leave-one-out error of a least-squares fit obeys the PRESS identity: the
    /// left-out residual of point k is its fitted residual over (1 - h_kk), h the hat matrix.
    /// Checked on a one-variable quadratic fitted to a cubic.
    #[test]
    fn leave_one_out_error_matches_the_press_identity() {
        let xs: Vec<f64> = (0..9).map(|i| i as f64 / 8.0).collect();
        let vals: Vec<f64> = xs.iter().map(|x| x * x * x + 0.1 * x).collect();
        let pts: Vec<Vec<f64>> = xs.iter().map(|x| vec![*x]).collect();
        let center = [0.5];
        let model = fit_quadratic(&pts, &vals, &center).unwrap();
        let fit = fit_quality(&model, &pts, &vals, &center);
        // Hat matrix of the basis (1, x, x^2): h_kk = |row k of Q|^2 of a thin QR.
        let v = faer::Mat::<f64>::from_fn(xs.len(), 3, |i, j| xs[i].powi(j as i32));
        let q = v.qr().compute_thin_Q();
        let press: f64 = xs
            .iter()
            .zip(&vals)
            .enumerate()
            .map(|(k, (x, val))| {
                let h: f64 = (0..3).map(|j| q[(k, j)] * q[(k, j)]).sum();
                ((val - model.value(&[*x])) / (1.0 - h)).powi(2)
            })
            .sum();
        let expected = (press / xs.len() as f64).sqrt();
        let got = fit.loo_rms.unwrap();
        assert!(
            (got - expected).abs() < 1e-9 * expected,
            "{got} vs {expected}"
        );
        assert!(fit.r2 < 1.0 && fit.r2 > 0.9, "{fit:?}");
    }
}
