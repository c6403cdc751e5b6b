//! Response-surface slices through the best design: a full quadratic response surface of the
//! weighted objective ([`crate::optimize::surrogate::fit_quadratic`]), fitted by least
//! squares to all evaluations of the best pattern at the screening fidelity, evaluated along
//! each variable over its whole range with the others held at the best design.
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
}

/// The slices of `points` points each through the best design at the screening fidelity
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
        .filter(|r| r.design.pattern.as_deref() == pattern && r.fidelity == fidelity)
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
    }
}
