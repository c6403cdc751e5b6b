//! Headline numbers of a coupled run, and the whole run of a problem file in one call (for
//! sweeps and the optimizer).

use serde::Serialize;

use crate::error::{CimtError, Result};
use crate::gear::{FrictionModel, GearDynamics, GearPair};
use crate::lubrication::iso_scuffing::scuffing_safety;
use crate::problem::Problem;

use super::contact_model::PositionOutput;
use super::line_tehl::LineTehlOptions;
use super::problem_tehl::ProblemTehl;
use super::simulation::{
    CoupledProgress, CoupledResult, CoupledSettings, WarmStart, simulate_coupled,
};

/// Headline numbers of a coupled run (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CoupledMetrics {
    /// The run converged (see [`CoupledResult::converged`]).
    pub converged: bool,
    /// Contact-model passes.
    pub coupling_iterations: usize,
    /// Mean |mu| over the positions (uniform in s: the time mean along a pair's path).
    pub mean_friction: f64,
    /// Mean |friction force| of a tooth pair over the positions, N.
    pub mean_friction_force: f64,
    /// RMS of the pinion's off-line-of-action displacement over the steady periods, m.
    pub oloa_rms: f64,
    /// RMS of the pinion's line-of-action displacement, m.
    pub loa_rms: f64,
    /// Maximum total dynamic mesh force, N.
    pub dmf_max: f64,
    /// Mean total dynamic mesh force, N.
    pub dmf_mean: f64,
    /// Static mesh force T / r_b1, N.
    pub static_force: f64,
    /// Mean asperity load ratio over the loaded positions.
    pub contact_load_ratio_mean: f64,
    /// Smallest minimum film over the loaded positions, m.
    pub h_min_min: f64,
    /// Largest flash-temperature rise, K.
    pub flash_temperature_max: f64,
    /// Largest contact temperature, K.
    pub max_contact_temperature: f64,
    /// `(T_scuffing - T_bulk) / (T_max - T_bulk)` (None without a temperature rise).
    pub scuffing_safety_min: Option<f64>,
    /// Eq. 25's `C_m` (unlimited) at the points A, B, C, D, E, N s/m: interpolated between
    /// the positions (A and E: the nearest position).
    pub damping_at: [f64; 5],
    /// Friction coefficient (signed with u1 - u2) at A, B, C, D, E, interpolated likewise.
    pub friction_at: [f64; 5],
}

/// Linear interpolation of `v` over increasing `s` at `x`, constant beyond the ends.
fn interp(s: &[f64], v: &[f64], x: f64) -> f64 {
    let n = s.len();
    if n == 0 {
        return f64::NAN;
    }
    if x <= s[0] {
        return v[0];
    }
    if x >= s[n - 1] {
        return v[n - 1];
    }
    let i = s.partition_point(|&a| a <= x).clamp(1, n - 1);
    v[i - 1] + (x - s[i - 1]) / (s[i] - s[i - 1]) * (v[i] - v[i - 1])
}

/// `f` of the positions at the points A–E of `pair`.
fn at_points(pair: &GearPair, pos: &[PositionOutput], f: fn(&PositionOutput) -> f64) -> [f64; 5] {
    let s: Vec<f64> = pos.iter().map(|p| p.s).collect();
    let v: Vec<f64> = pos.iter().map(f).collect();
    [pair.s_a, pair.s_b, 0.0, pair.s_d, pair.s_e].map(|x| interp(&s, &v, x))
}

impl CoupledMetrics {
    /// The metrics of `r` (a run of `pair`) with the lubricant's bulk and scuffing
    /// temperatures (K).
    pub fn of(
        r: &CoupledResult,
        pair: &GearPair,
        bulk_temperature: f64,
        scuffing_temperature: f64,
    ) -> Self {
        let pos = &r.positions;
        let n = pos.len().max(1) as f64;
        let loaded: Vec<&PositionOutput> = pos.iter().filter(|p| p.force > 0.0).collect();
        let t_max = pos
            .iter()
            .map(|p| p.max_contact_temperature)
            .fold(bulk_temperature, f64::max);
        let d = &r.dynamics.summary;
        CoupledMetrics {
            converged: r.converged,
            coupling_iterations: r.iterations,
            mean_friction: pos.iter().map(|p| p.mu.abs()).sum::<f64>() / n,
            mean_friction_force: pos.iter().map(|p| p.friction.abs()).sum::<f64>() / n,
            oloa_rms: d.x_p.rms,
            loa_rms: d.y_p.rms,
            dmf_max: d.force_total.max,
            dmf_mean: d.force_total.mean,
            static_force: d.static_force,
            contact_load_ratio_mean: loaded.iter().map(|p| p.contact_load_ratio).sum::<f64>()
                / loaded.len().max(1) as f64,
            h_min_min: loaded.iter().map(|p| p.h_min).fold(f64::INFINITY, f64::min),
            flash_temperature_max: pos
                .iter()
                .map(|p| p.flash_temperature_max)
                .fold(0.0, f64::max),
            max_contact_temperature: t_max,
            scuffing_safety_min: Some(scuffing_safety(
                scuffing_temperature,
                bulk_temperature,
                t_max,
            ))
            .filter(|v| v.is_finite()),
            damping_at: at_points(pair, pos, |p| p.c_m),
            friction_at: at_points(pair, pos, |p| p.mu),
        }
    }
}

/// The coupled settings of a problem: `[solver] ehl_positions`, `coupling_tolerance`,
/// `max_iterations`, `reuse_load_change`, the dynamics settings, first-pass warm starts,
/// automatic `C_m` limit.
pub fn coupled_settings(problem: &Problem) -> CoupledSettings {
    CoupledSettings {
        positions: problem.solver.ehl_positions,
        tolerance: problem.solver.coupling_tolerance,
        max_iterations: problem.solver.max_iterations,
        damping_limit: None,
        warm_start: WarmStart::FirstPass,
        reuse_load_change: problem.solver.reuse_load_change,
        dynamics: problem.dynamics_settings(),
    }
}

/// Runs the coupled simulation of a gear problem with its TEHL model (`[solver] model`) and
/// `options`,
/// with [`coupled_settings`] (positions overridden by `positions` when given).
///
/// Errors: a contact problem (`[contact]`) is an invalid parameter naming the field; other
/// errors as the parts report them.
pub fn simulate_problem(
    problem: &Problem,
    options: LineTehlOptions,
    positions: Option<usize>,
    progress: &(dyn Fn(CoupledProgress) + Sync),
) -> Result<CoupledResult> {
    if problem.is_contact_problem() {
        return Err(CimtError::invalid(
            "contact",
            "a [contact] section",
            "a gear problem (no [contact]) for the coupled simulation",
        ));
    }
    let tehl = ProblemTehl::new(problem, options)?;
    let pair = GearPair::new(problem.gear_pair_spec()?)?;
    let model = GearDynamics::new(pair, problem.dynamics_spec(FrictionModel::None)?)?;
    let mut settings = coupled_settings(problem);
    if let Some(n) = positions {
        settings.positions = n;
    }
    simulate_coupled(&model, &tehl, &settings, progress)
}
