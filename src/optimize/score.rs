//! Scoring an evaluated design: the weighted objective, the constraint margins (linear
//! manufacturing constraints from the design values, the scuffing-safety margin and the
//! evaluator's own margins), a dimensionless violation, the penalized search cost and
//! feasibility.
//!
//! Penalty: `cost = J + rho (1 + |J|) v`, `v = sum_i max(0, -m_i / s_i)` with `s_i` the
//! constraint's scale (for a linear constraint `sum_k |a_k| (upper_k - lower_k)`, for the
//! scuffing safety the required value, for evaluator margins 1) and `rho` = [`PENALTY`].
//! The penalty only steers the search; the reported best is always chosen among the feasible
//! (and converged) evaluations.

use std::collections::BTreeMap;

use crate::optimize::constraints::{self, BoundConstraint, LinearConstraint};
use crate::optimize::evaluator::Evaluation;
use crate::optimize::plan::{ObjectiveMode, Plan, SCUFFING_SAFETY};
use crate::optimize::space::{Design, DesignSpace};

/// Penalty factor rho of the dimensionless constraint violation.
pub const PENALTY: f64 = 1.0e4;

/// The scoring rules of a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Scoring {
    /// The design space.
    pub space: DesignSpace,
    /// `(objective, weight)` for every weighted objective (zero weights included).
    pub weights: Vec<(String, f64)>,
    /// Weighted sum or Pareto.
    pub mode: ObjectiveMode,
    /// The linear constraints.
    pub linear: Vec<LinearConstraint>,
    /// Smallest scuffing safety, if constrained.
    pub min_scuffing_safety: Option<f64>,
}

/// The score of one evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Score {
    /// Weighted objective `sum w_k J_k` (infinite if an objective is missing or not finite).
    pub objective: f64,
    /// Constraint margins by name (>= 0 feasible).
    pub margins: Vec<(String, f64)>,
    /// Dimensionless violation (0 when feasible).
    pub violation: f64,
    /// The part of `violation` due to the linear constraints.
    pub linear_violation: f64,
    /// Penalized search cost.
    pub cost: f64,
    /// Feasible, converged and with a finite objective.
    pub feasible: bool,
    /// Standard error of `objective` over the texture realizations (None: one realization).
    pub objective_std: Option<f64>,
    /// Texture realizations the objective is the mean of.
    pub realizations: usize,
}

/// The violation of a constraint with margin `m` (>= 0 satisfied) scaled by `scale`: `-m /
/// scale` when negative, 0 when satisfied, including an unbounded margin (+inf: a design
/// without temperature rise has infinite scuffing safety), and 1 when the figure is missing
/// or undefined (NaN, -inf: the evaluation could not say).
fn margin_violation(m: f64, scale: f64) -> f64 {
    if m.is_nan() || m == f64::NEG_INFINITY {
        1.0
    } else {
        (-m / scale).max(0.0)
    }
}

impl Scoring {
    /// The scoring rules of `plan`.
    pub fn from_plan(plan: &Plan) -> Self {
        Scoring {
            space: plan.design_space(),
            weights: plan
                .objectives
                .weights
                .iter()
                .map(|(n, w)| (n.clone(), *w))
                .collect(),
            mode: plan.objectives.mode,
            linear: plan.linear_constraints(),
            min_scuffing_safety: plan.constraints.min_scuffing_safety,
        }
    }

    /// The objective columns of result tables: the weighted names (and `scuffing_safety` when
    /// it is constrained).
    pub fn objective_columns(&self) -> Vec<String> {
        let mut cols: Vec<String> = self.weights.iter().map(|(n, _)| n.clone()).collect();
        if self.min_scuffing_safety.is_some() {
            cols.push(SCUFFING_SAFETY.into());
        }
        cols
    }

    /// The constraint columns of result tables (the plan's constraints, in order).
    pub fn constraint_columns(&self) -> Vec<String> {
        let mut cols: Vec<String> = self.linear.iter().map(|c| c.name.clone()).collect();
        if self.min_scuffing_safety.is_some() {
            cols.push("min_scuffing_safety".into());
        }
        cols
    }

    /// The linear constraints bound to `pattern`.
    pub fn bound(&self, pattern: Option<&str>) -> Vec<BoundConstraint> {
        constraints::bind(&self.space, &self.linear, pattern)
    }

    /// The weighted objective of an evaluation.
    pub fn objective(&self, e: &Evaluation) -> f64 {
        self.weighted(&e.objectives)
    }

    /// The weighted objective of the figures `figures` (infinite if one is missing or not
    /// finite).
    fn weighted(&self, figures: &BTreeMap<String, f64>) -> f64 {
        let mut j = 0.0;
        for (n, w) in &self.weights {
            if *w == 0.0 {
                continue;
            }
            match figures.get(n) {
                Some(v) if v.is_finite() => j += w * v,
                _ => return f64::INFINITY,
            }
        }
        j
    }

    /// The standard error of the weighted objective over the realizations of `e` (the
    /// sample standard deviation of the per-realization objectives over sqrt(n)); None for
    /// a single realization.
    pub fn objective_std(&self, e: &Evaluation) -> Option<f64> {
        let n = e.samples.len();
        if n < 2 {
            return None;
        }
        let v: Vec<f64> = e.samples.iter().map(|f| self.weighted(f)).collect();
        let mean = v.iter().sum::<f64>() / n as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        Some((var / n as f64).sqrt())
    }

    /// The standard error of the difference of the weighted objectives of `a` and `b` over
    /// their paired texture realizations (the same seeds for every design: common random
    /// numbers): the sample standard deviation of `J(a_k) - J(b_k)` over sqrt(n). None
    /// unless both were scored over the same number (>= 2) of realizations.
    pub fn difference_std(&self, a: &Evaluation, b: &Evaluation) -> Option<f64> {
        let n = a.samples.len();
        if n < 2 || b.samples.len() != n {
            return None;
        }
        let d: Vec<f64> = a
            .samples
            .iter()
            .zip(&b.samples)
            .map(|(x, y)| self.weighted(x) - self.weighted(y))
            .collect();
        let mean = d.iter().sum::<f64>() / n as f64;
        let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let se = (var / n as f64).sqrt();
        se.is_finite().then_some(se)
    }

    /// Scores an evaluation of `design`.
    pub fn score(&self, design: &Design, e: &Evaluation) -> Score {
        let objective = self.objective(e);
        let mut margins = Vec::new();
        let mut violation = 0.0;
        let bound = self.bound(design.pattern.as_deref());
        let margin_values = constraints::margins(&self.space, &self.linear, design);
        for (c, (name, m)) in bound.iter().zip(margin_values) {
            violation += (-m / c.scale).max(0.0);
            margins.push((name, m));
        }
        let linear_violation = violation;
        if let Some(s) = self.min_scuffing_safety {
            let m = e
                .objectives
                .get(SCUFFING_SAFETY)
                .map_or(f64::NEG_INFINITY, |v| v - s);
            violation += margin_violation(m, s);
            margins.push(("min_scuffing_safety".into(), m));
        }
        for (n, m) in &e.constraints {
            violation += margin_violation(*m, 1.0);
            margins.push((n.clone(), *m));
        }
        let cost = if objective.is_finite() {
            objective + PENALTY * (1.0 + objective.abs()) * violation
        } else {
            f64::INFINITY
        };
        Score {
            objective,
            objective_std: self.objective_std(e),
            realizations: e.samples.len().max(1),
            feasible: violation == 0.0 && e.converged && objective.is_finite(),
            margins,
            violation,
            linear_violation,
            cost,
        }
    }
}

impl Score {
    /// The value the surrogate models: the objective plus the penalty of the non-linear
    /// constraints only (the linear ones enter the trust-region program exactly).
    pub fn model_value(&self) -> f64 {
        self.objective
            + PENALTY * (1.0 + self.objective.abs()) * (self.violation - self.linear_violation)
    }
}

/// Indices of the non-dominated points (minimization) of `points` (rows of objective
/// values); points with a non-finite value are excluded. Duplicates are all kept.
pub fn pareto_front(points: &[Vec<f64>]) -> Vec<usize> {
    let dominates = |a: &[f64], b: &[f64]| {
        a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
    };
    (0..points.len())
        .filter(|&i| points[i].iter().all(|v| v.is_finite()))
        .filter(|&i| {
            !(0..points.len()).any(|j| {
                j != i
                    && points[j].iter().all(|v| v.is_finite())
                    && dominates(&points[j], &points[i])
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paired standard error by hand: differences 0.5, 1, 1 have mean 5/6, sample
    /// variance 1/12 and standard error sqrt(1/36) = 1/6.
    #[test]
    fn difference_std_is_the_standard_error_of_the_paired_differences() {
        let scoring = Scoring {
            space: DesignSpace::default(),
            weights: vec![("f".into(), 1.0)],
            mode: ObjectiveMode::Weighted,
            linear: vec![],
            min_scuffing_safety: None,
        };
        let eval = |v: &[f64]| Evaluation {
            samples: v
                .iter()
                .map(|x| BTreeMap::from([("f".to_string(), *x)]))
                .collect(),
            ..Evaluation::default()
        };
        let (a, b) = (eval(&[1.0, 2.0, 4.0]), eval(&[0.5, 1.0, 3.0]));
        let se = scoring.difference_std(&a, &b).unwrap();
        assert!((se - 1.0 / 6.0).abs() < 1e-15, "{se}");
        assert_eq!(scoring.difference_std(&a, &eval(&[1.0, 2.0])), None);
        assert_eq!(scoring.difference_std(&eval(&[1.0]), &eval(&[2.0])), None);
    }

    #[test]
    fn pareto_front_matches_a_brute_force_definition() {
        let pts = vec![
            vec![1.0, 5.0],
            vec![2.0, 2.0],
            vec![3.0, 3.0], // dominated by (2, 2)
            vec![5.0, 1.0],
            vec![2.0, 2.0], // duplicate: kept
            vec![f64::NAN, 0.0],
        ];
        assert_eq!(pareto_front(&pts), vec![0, 1, 3, 4]);
    }
}
