//! The coupled gear–TEHL simulation as an [`Evaluator`]: a design's problem (the plan's base
//! problem with the fixed fields and the design's values set) is run by
//! [`crate::coupled::simulate_problem`] and its headline numbers become the objectives.

use std::time::Instant;

use crate::coupled::{CoupledMetrics, LineTehlOptions, simulate_problem};
use crate::error::Result;
use crate::gear::GearPair;
use crate::optimize::evaluator::{Evaluation, Evaluator, Fidelity};
use crate::optimize::space::{Design, DesignSpace};
use crate::problem::Model;

/// Evaluates designs by the coupled simulation.
///
/// Objectives: `mean_friction` (mean |mu| along the path), `oloa_rms` (m),
/// `flash_temperature_max` (K), `scuffing_safety` (the field result's minimum), plus
/// `loa_rms` (m), `dmf_max` (N), `contact_load_ratio` and `damping_pitch` (N s/m) for
/// reporting. `converged` is the coupled run's. The fidelity sets `[solver] model`: `Strip`
/// runs the strip model (x and y), any other the line model.
#[derive(Debug, Clone)]
pub struct SimulationEvaluator {
    space: DesignSpace,
    base: toml::Table,
    /// Contact positions per run (None: the problem's `[solver] ehl_positions`).
    pub positions: Option<usize>,
}

impl SimulationEvaluator {
    /// An evaluator of `space` on the base problem document `base`.
    pub fn new(space: DesignSpace, base: toml::Table, positions: Option<usize>) -> Self {
        SimulationEvaluator {
            space,
            base,
            positions,
        }
    }
}

impl Evaluator for SimulationEvaluator {
    fn evaluate(&self, design: &Design, fidelity: Fidelity) -> Result<Evaluation> {
        let started = Instant::now();
        let mut problem = self.space.problem(&self.base, design)?;
        // The fidelity picks the TEHL model: the search runs the line model, the
        // confirmation of the best designs the strip model.
        problem.solver.model = match fidelity {
            Fidelity::Strip => Model::Strip,
            Fidelity::Line => Model::Line,
        };
        let pair = GearPair::new(problem.gear_pair_spec()?)?;
        let r = simulate_problem(
            &problem,
            LineTehlOptions::of(&problem),
            self.positions,
            &|_| {},
        )?;
        let m = CoupledMetrics::of(
            &r,
            &pair,
            problem.lubricant.temperature,
            problem.lubricant.scuffing_temperature,
        );
        let mut e = Evaluation {
            converged: m.converged,
            seconds: started.elapsed().as_secs_f64(),
            ..Evaluation::default()
        };
        for (k, v) in [
            ("mean_friction", m.mean_friction),
            ("oloa_rms", m.oloa_rms),
            ("flash_temperature_max", m.flash_temperature_max),
            (
                "scuffing_safety",
                m.scuffing_safety_min.unwrap_or(f64::INFINITY),
            ),
            ("loa_rms", m.loa_rms),
            ("dmf_max", m.dmf_max),
            ("contact_load_ratio", m.contact_load_ratio_mean),
            ("damping_pitch", m.damping_at[2]),
        ] {
            e.objectives.insert(k.to_string(), v);
        }
        Ok(e)
    }
}
