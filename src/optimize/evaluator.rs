//! What a design point costs: the [`Evaluator`] trait the optimizers and the DOE runner call,
//! the model [`Fidelity`], the [`Evaluation`] it returns, and [`AnalyticEvaluator`], analytic
//! test functions of the design values with known optima (for tests and demonstrations).
//!
//! The coupled gear–TEHL simulation implements the same trait (the lead's
//! `SimulationEvaluator`), so everything here is tested without it.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::error::{CimtError, Result};
use crate::optimize::space::Design;

/// Model fidelity of an evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Fidelity {
    /// The line-contact (profile) TEHL model: cheap, for screening.
    #[default]
    Line,
    /// The strip (finite-width) TEHL model: expensive, for confirming the leaders.
    Strip,
}

impl Fidelity {
    /// The kebab-case name (`line`, `strip`).
    pub fn name(self) -> &'static str {
        match self {
            Fidelity::Line => "line",
            Fidelity::Strip => "strip",
        }
    }
}

/// The result of evaluating one design.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Evaluation {
    /// Every figure of merit the evaluator computes, by name, in its unit (e.g.
    /// `mean_friction` (-), `oloa_rms` (m), `flash_temperature_max` (K), `scuffing_safety`
    /// (-); analytic plans: `f`). The plan's objective weights select among them.
    pub objectives: BTreeMap<String, f64>,
    /// Constraint margins computed by the evaluator, by name (>= 0 feasible), in the unit of
    /// the constrained quantity.
    pub constraints: BTreeMap<String, f64>,
    /// The figures of each texture realization when the design was scored over several
    /// (`objectives` holds their mean); empty when it was scored once.
    pub samples: Vec<BTreeMap<String, f64>>,
    /// Whether the model converged for this design.
    pub converged: bool,
    /// Wall-clock time of the evaluation, s.
    pub seconds: f64,
    /// Grid nodes along x the model ran on (None: the evaluator has no grid, e.g. an
    /// analytic function).
    #[serde(default)]
    pub nodes: Option<usize>,
}

/// Computes objectives and constraint margins of a design. Must be callable from several
/// threads at once (the DOE runner evaluates points in parallel).
pub trait Evaluator: Sync {
    /// Evaluates `design` with the model `fidelity`. Errors are for designs the model cannot
    /// take at all (invalid problem fields); a run that merely did not converge returns
    /// `converged = false`.
    fn evaluate(&self, design: &Design, fidelity: Fidelity) -> Result<Evaluation>;

    /// Evaluates `design` with the model `fidelity` on the search grid refined `2^level`
    /// times in every direction (`level` 0: the grid [`Evaluator::evaluate`] uses; -1: half
    /// the nodes, the coarser grid of an error estimate; 1: twice the nodes, a confirmation
    /// at refinement). The default is for evaluators without a grid (analytic functions),
    /// whose value does not depend on a resolution: it ignores `level`. An evaluator with a
    /// grid must override it.
    fn evaluate_refined(
        &self,
        design: &Design,
        fidelity: Fidelity,
        level: i32,
    ) -> Result<Evaluation> {
        let _ = level;
        self.evaluate(design, fidelity)
    }
}

/// The grid refinement factor `2^level` of an evaluation at `level` (see
/// [`Evaluator::evaluate_refined`]).
pub fn refinement_factor(level: i32) -> f64 {
    2f64.powi(level)
}

/// Known bias of the line fidelity of the analytic functions: `f_line = f + LINE_BIAS`, so a
/// test can see the strip confirmation replace the screening value.
pub const ANALYTIC_LINE_BIAS: f64 = 1.0e-3;

/// Analytic test functions of the design's values `x_i` (in the space's variable order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AnalyticFunction {
    /// `f = sum ((x_i - c_i) / s_i)^2` with centre `c` and scale `s` from `[problem] center`,
    /// `[problem] scale` (defaults 0 and 1).
    Sphere,
    /// Rosenbrock: `f = sum_i 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2`, minimum 0 at all ones.
    Rosenbrock,
    /// `f = sum (x_i - (i + 1))^2`: unconstrained minimum at `(1, 2, 3, ...)`; with a linear
    /// constraint in the plan the optimum is its projection onto the feasible set.
    ConstrainedQuadratic,
    /// [`AnalyticFunction::Sphere`] plus a pattern offset `0.1 k`, `k` the position of the
    /// pattern in [`crate::optimize::space::PATTERN_KEYS`] (smooth 0, random 1, sine 2,
    /// semi-ellipse 3, dimples 4, ...): the earliest pattern of the plan wins.
    PatternSphere,
}

impl AnalyticFunction {
    /// The accepted names, for messages.
    pub const NAMES: &'static str = "sphere, rosenbrock, constrained-quadratic, pattern-sphere";

    /// Parses a kebab-case name; the error names `problem.analytic`.
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "sphere" => Ok(Self::Sphere),
            "rosenbrock" => Ok(Self::Rosenbrock),
            "constrained-quadratic" => Ok(Self::ConstrainedQuadratic),
            "pattern-sphere" => Ok(Self::PatternSphere),
            other => Err(CimtError::invalid(
                "problem.analytic",
                format!("\"{other}\""),
                format!("one of {}", Self::NAMES),
            )),
        }
    }
}

/// Evaluates an [`AnalyticFunction`] as the objective `f`, with a second objective
/// `g = sum x_i^2` (for Pareto tests: the front of a sphere `f` centred at `c` is the segment
/// from 0 to `c`). The line fidelity adds
/// [`ANALYTIC_LINE_BIAS`]; the strip fidelity is exact. No evaluator-side constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyticEvaluator {
    /// The function.
    pub function: AnalyticFunction,
    /// Sphere centre by variable name (default 0).
    pub center: BTreeMap<String, f64>,
    /// Sphere scale by variable name (default 1).
    pub scale: BTreeMap<String, f64>,
}

impl AnalyticEvaluator {
    /// An evaluator of `function` with the default centre and scale.
    pub fn new(function: AnalyticFunction) -> Self {
        AnalyticEvaluator {
            function,
            center: BTreeMap::new(),
            scale: BTreeMap::new(),
        }
    }

    /// The exact function value at `design` (no fidelity bias).
    pub fn value(&self, design: &Design) -> f64 {
        let x: Vec<f64> = design.values.iter().map(|(_, v)| *v).collect();
        let sphere = || {
            design
                .values
                .iter()
                .map(|(n, v)| {
                    let c = self.center.get(n).copied().unwrap_or(0.0);
                    let s = self.scale.get(n).copied().unwrap_or(1.0);
                    ((v - c) / s).powi(2)
                })
                .sum::<f64>()
        };
        match self.function {
            AnalyticFunction::Sphere => sphere(),
            AnalyticFunction::Rosenbrock => x
                .windows(2)
                .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
                .sum(),
            AnalyticFunction::ConstrainedQuadratic => x
                .iter()
                .enumerate()
                .map(|(i, v)| (v - (i + 1) as f64).powi(2))
                .sum(),
            AnalyticFunction::PatternSphere => {
                let k = design
                    .pattern
                    .as_deref()
                    .and_then(|p| {
                        crate::optimize::space::PATTERN_KEYS
                            .iter()
                            .position(|(q, _)| *q == p)
                    })
                    .unwrap_or(0);
                sphere() + 0.1 * k as f64
            }
        }
    }
}

impl Evaluator for AnalyticEvaluator {
    fn evaluate(&self, design: &Design, fidelity: Fidelity) -> Result<Evaluation> {
        let started = std::time::Instant::now();
        let bias = match fidelity {
            Fidelity::Line => ANALYTIC_LINE_BIAS,
            Fidelity::Strip => 0.0,
        };
        let f = self.value(design) + bias;
        Ok(Evaluation {
            objectives: BTreeMap::from([
                ("f".to_string(), f),
                (
                    "g".to_string(),
                    design.values.iter().map(|(_, v)| v * v).sum(),
                ),
            ]),
            constraints: BTreeMap::new(),
            samples: Vec::new(),
            converged: f.is_finite(),
            seconds: started.elapsed().as_secs_f64(),
            nodes: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design(pattern: Option<&str>, x: &[f64]) -> Design {
        Design {
            pattern: pattern.map(str::to_string),
            values: x
                .iter()
                .enumerate()
                .map(|(i, v)| (format!("x{i}"), *v))
                .collect(),
        }
    }

    #[test]
    fn known_values() {
        let r = AnalyticEvaluator::new(AnalyticFunction::Rosenbrock);
        assert_eq!(r.value(&design(None, &[1.0, 1.0, 1.0])), 0.0);
        assert_eq!(r.value(&design(None, &[0.0, 0.0])), 1.0);
        let q = AnalyticEvaluator::new(AnalyticFunction::ConstrainedQuadratic);
        assert_eq!(q.value(&design(None, &[0.5, 1.5])), 0.5);
        let p = AnalyticEvaluator::new(AnalyticFunction::PatternSphere);
        assert!((p.value(&design(Some("sine"), &[0.0])) - 0.2).abs() < 1e-15);
        let e = p
            .evaluate(&design(Some("random"), &[0.0]), Fidelity::Line)
            .unwrap();
        assert!((e.objectives["f"] - 0.1 - ANALYTIC_LINE_BIAS).abs() < 1e-15);
        let e = p
            .evaluate(&design(Some("random"), &[0.0]), Fidelity::Strip)
            .unwrap();
        assert!((e.objectives["f"] - 0.1).abs() < 1e-15);
    }
}
