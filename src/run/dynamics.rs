//! `cimt dynamics`'s run: the dry 6-DoF gear dynamics (constant Coulomb friction) to the
//! periodic steady state, with its modal analysis, and the summary `summary.json` holds.

use std::path::Path;

use serde::Serialize;

use crate::error::{CimtError, Result};
use crate::gear::{
    DynamicsResult, DynamicsSummary, FrictionModel, GearDynamics, GearPair, ModalResult,
    modal_analysis,
};
use crate::io::report::dynamics;
use crate::problem::Problem;

/// `summary.json` of `cimt dynamics` (also its `--json` line).
#[derive(Debug, Clone, Serialize)]
pub struct DynamicsReport {
    /// True when the response became periodic within the period limit.
    pub converged: bool,
    /// Mesh periods simulated.
    pub periods: usize,
    /// The last period-to-period residual (NaN if none).
    pub periodicity_residual: f64,
    /// Its tolerance.
    pub periodic_tolerance: f64,
    /// Mesh frequency, Hz.
    pub mesh_frequency: f64,
    /// Mean mesh stiffness, N/m.
    pub k_mean: f64,
    /// The Coulomb friction coefficient of the run.
    pub friction_coefficient: f64,
    /// RMS of the pinion's off-line-of-action displacement x_p, m.
    pub oloa_rms: f64,
    /// RMS of the pinion's line-of-action displacement y_p, m.
    pub loa_rms: f64,
    /// Maximum total dynamic mesh force, N.
    pub dmf_max: f64,
    /// Mean total dynamic mesh force, N.
    pub dmf_mean: f64,
    /// Statistics of every series over the steady periods.
    pub summary: DynamicsSummary,
    /// Natural frequencies and modes of the mean-stiffness model.
    pub modal: ModalResult,
    /// Wall time of the run, s.
    pub seconds: f64,
}

/// A finished dynamics run.
#[derive(Debug, Clone)]
pub struct DynamicsRun {
    /// What `summary.json` holds.
    pub report: DynamicsReport,
    /// The run (time series of the steady periods).
    pub result: DynamicsResult,
    /// Why the run failed its goal: not periodic (None when it became periodic).
    pub failure: Option<String>,
}

impl DynamicsRun {
    /// Writes `summary.json`, `timeseries.csv` and the mesh-force, OLOA and DTE plots (svg,
    /// png) into the existing directory `dir`.
    pub fn write(&self, dir: &Path) -> Result<()> {
        crate::io::write_json_atomic(&dir.join("summary.json"), &self.report)?;
        dynamics::write_timeseries(&dir.join("timeseries.csv"), &self.result, &[])?;
        dynamics::write_plots(dir, &self.result)
    }
}

/// Runs the dry dynamics of the gear problem `problem` with Coulomb friction coefficient
/// `mu` (0 switches friction off).
///
/// Errors: `mu` outside [0, 1] (field `mu`) or a problem that is not a valid gear pair.
pub fn run_dynamics(problem: &Problem, mu: f64) -> Result<DynamicsRun> {
    if !(mu.is_finite() && (0.0..=1.0).contains(&mu)) {
        return Err(CimtError::invalid("mu", mu, "must lie in [0, 1]"));
    }
    let started = std::time::Instant::now();
    let pair = GearPair::new(problem.gear_pair_spec()?)?;
    let friction = if mu > 0.0 {
        FrictionModel::Coulomb { mu }
    } else {
        FrictionModel::None
    };
    let model = GearDynamics::new(pair, problem.dynamics_spec(friction)?)?;
    let modal = modal_analysis(&model)?;
    let result = model.simulate(&problem.dynamics_settings())?;
    let s = &result.summary;
    let report = DynamicsReport {
        converged: result.converged,
        periods: result.periods,
        periodicity_residual: result
            .periodicity_residuals
            .last()
            .copied()
            .unwrap_or(f64::NAN),
        periodic_tolerance: result.periodic_tolerance,
        mesh_frequency: result.mesh_frequency,
        k_mean: result.k_mean,
        friction_coefficient: mu,
        oloa_rms: s.x_p.rms,
        loa_rms: s.y_p.rms,
        dmf_max: s.force_total.max,
        dmf_mean: s.force_total.mean,
        summary: s.clone(),
        modal,
        seconds: started.elapsed().as_secs_f64(),
    };
    let failure = (!result.converged).then(|| {
        format!(
            "the response did not become periodic within {} mesh periods",
            result.periods
        )
    });
    Ok(DynamicsRun {
        report,
        result,
        failure,
    })
}
