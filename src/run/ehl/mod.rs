//! `cimt ehl`'s run: one lubricated contact at a gear position (static load rule) or the
//! problem's `[contact]`, with the line model ([`mod@line`]), the strip model or the point contact
//! ([`area`]), steady or with moving textures over a time window (`transient`).
//!
//! At a gear position the steady line and strip runs are the coupled loop's own contact
//! models ([`crate::coupled::LineTehl`], [`crate::coupled::StripTehl`]) solved cold at the
//! static load: one texture construction, one thermal tolerance
//! ([`crate::coupled::THERMAL_TOLERANCE`]) and one load rule, so the film, friction and C_m
//! printed here are what the coupled loop computes at the same input.

pub mod area;
pub mod discretization;
pub mod line;

use serde::Serialize;

use crate::error::{CimtError, Result};
use crate::problem::{ContactKind, Model, Problem};

pub use area::{AreaReport, AreaStat, AreaWindowOut};
pub use discretization::{Discretization, ErrorEstimate};
pub use line::{LineReport, WindowOut, WindowStat};

use crate::lubrication::area::AreaSolution;
use crate::lubrication::line::LineSolution;
use crate::lubrication::transient::MarchProgress;

/// The choices of one `cimt ehl` run (the command-line switches).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EhlOptions {
    /// Position on the path of contact: A, B, C, D, E or a number (m from the pitch point);
    /// required for a gear problem, ignored for a `[contact]`.
    pub at: Option<String>,
    /// TEHL model: `line`, `strip` or `point` (None: `[solver] model`, point for a point
    /// contact).
    pub model: Option<String>,
    /// Textures off.
    pub smooth: bool,
    /// Thermal model off.
    pub isothermal: bool,
    /// Newtonian film (also `[solver] newtonian`).
    pub newtonian: bool,
    /// Grid nodes along x (None: `[solver] nx`; point contact 129).
    pub nx: Option<usize>,
    /// Grid nodes along y (None: `[solver] ny`; point contact: nx).
    pub ny: Option<usize>,
    /// Newton iteration limit per grid level (None: `[solver] ehl_max_iterations`, else 80
    /// line and 60 strip/point).
    pub max_iterations: Option<usize>,
    /// Seed of random textures (pinion; the gear flank uses seed + 1).
    pub seed: u64,
    /// Moving textures over a time window (isothermal).
    pub transient: bool,
    /// Estimate the discretisation error of a steady result by a second solve on half the
    /// nodes in each direction (`discretization` in the report).
    pub error_estimate: bool,
}

impl EhlOptions {
    /// The defaults of the command line: seed 1, everything else off or from the problem.
    pub fn new() -> Self {
        EhlOptions {
            seed: 1,
            error_estimate: true,
            ..EhlOptions::default()
        }
    }

    /// Thermal coupling on: not `isothermal`, `[solver] isothermal` or `transient` (the time
    /// window is isothermal).
    pub fn thermal(&self, problem: &Problem) -> bool {
        !(self.isothermal || problem.solver.isothermal || self.transient)
    }

    /// Newtonian film: the switch or `[solver] newtonian`.
    pub fn newtonian(&self, problem: &Problem) -> bool {
        self.newtonian || problem.solver.newtonian
    }

    /// Textured: the problem has a texture and it is not switched off.
    pub fn textured(&self, problem: &Problem) -> bool {
        !self.smooth && problem.texture.spec != crate::texture::TextureSpec::Smooth
    }

    /// The Newton iteration limit: the option, else `[solver] ehl_max_iterations`.
    pub fn newton_limit(&self, problem: &Problem) -> Option<usize> {
        self.max_iterations.or(problem.solver.ehl_max_iterations)
    }
}

/// The JSON result of `cimt ehl`: the line model's keys, or the strip/point model's (the line
/// keys plus the grid and Krylov figures).
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum EhlReport {
    /// Line model.
    Line(LineReport),
    /// Strip model or point contact.
    Area(AreaReport),
}

impl EhlReport {
    /// The warnings of the run.
    pub fn warnings(&self) -> &[String] {
        match self {
            EhlReport::Line(r) => &r.warnings,
            EhlReport::Area(r) => &r.warnings,
        }
    }

    /// The run converged.
    pub fn converged(&self) -> bool {
        match self {
            EhlReport::Line(r) => r.converged,
            EhlReport::Area(r) => r.converged,
        }
    }

    /// `[h_central, h_min, mu, C_m]`, the outputs whose discretisation error is estimated.
    pub fn headline(&self) -> [f64; 4] {
        match self {
            EhlReport::Line(r) => [r.h_central, r.h_min, r.mu, r.c_m],
            EhlReport::Area(r) => [r.h_central, r.h_min, r.mu, r.c_m],
        }
    }

    /// The discretisation of the result.
    pub fn discretization(&self) -> &Discretization {
        match self {
            EhlReport::Line(r) => &r.discretization,
            EhlReport::Area(r) => &r.discretization,
        }
    }

    fn discretization_mut(&mut self) -> &mut Discretization {
        match self {
            EhlReport::Line(r) => &mut r.discretization,
            EhlReport::Area(r) => &mut r.discretization,
        }
    }

    fn warnings_mut(&mut self) -> &mut Vec<String> {
        match self {
            EhlReport::Line(r) => &mut r.warnings,
            EhlReport::Area(r) => &mut r.warnings,
        }
    }
}

/// The fields of the solution a run reports (the last solve of a window).
#[derive(Debug, Clone)]
pub enum EhlFields {
    /// Line model: the solution and the surface flash-temperature rise (K) when thermal.
    Line(Box<LineSolution>, Option<Vec<f64>>),
    /// Strip or point model: likewise, `(ny, nx)` row-major.
    Area(Box<AreaSolution>, Option<Vec<f64>>),
}

/// A finished `cimt ehl` run.
#[derive(Debug, Clone)]
pub struct EhlRun {
    /// What the JSON prints.
    pub report: EhlReport,
    /// The fields for `--fields`.
    pub fields: EhlFields,
    /// Why the run did not converge (None when it did).
    pub failure: Option<String>,
}

/// Runs one contact of `problem` with `options` (see the module docs).
///
/// Errors: invalid options or problem data name the field or option (`at`, `model`, `nx`,
/// `ny`, `solver.cavitation`, ...) and the accepted values; a failed solve is reported in the
/// run (`failure`), not as an error.
pub fn run_ehl(problem: &Problem, options: &EhlOptions) -> Result<EhlRun> {
    run_ehl_with_progress(problem, options, &|_| {})
}

/// [`run_ehl`], telling `progress` of every time step of a `--transient` window (the line
/// model's coarse warm-up grids included; the area models give `nodes` as nx times ny).
/// Steady runs tell nothing.
pub fn run_ehl_with_progress(
    problem: &Problem,
    options: &EhlOptions,
    progress: &dyn Fn(MarchProgress),
) -> Result<EhlRun> {
    let mut run = run_once(problem, options, progress)?;
    if options.error_estimate && !options.transient && run.failure.is_none() {
        let d = run.report.discretization().clone();
        let point = matches!(&run.report, EhlReport::Area(r) if r.model == "point");
        let coarse_nx = d.nodes.div_ceil(2);
        let coarse_ny = match (&run.report, point) {
            (EhlReport::Line(_), _) => None,
            (EhlReport::Area(_), true) => Some(d.nodes_y.div_ceil(2).max(16)),
            (EhlReport::Area(_), false) => Some((d.nodes_y / 2).max(4)),
        };
        if coarse_nx >= 16 {
            let coarse = EhlOptions {
                nx: Some(coarse_nx),
                ny: coarse_ny,
                error_estimate: false,
                ..options.clone()
            };
            let estimate = run_once(problem, &coarse, progress)
                .ok()
                .filter(|c| c.failure.is_none())
                .map(|c| ErrorEstimate::of(run.report.headline(), c.report.headline()));
            let d = d.with_estimate((coarse_nx, coarse_ny.unwrap_or(1)), estimate);
            let warning = d.warning();
            *run.report.discretization_mut() = d;
            run.report.warnings_mut().extend(warning);
        }
    }
    Ok(run)
}

/// One run of [`run_ehl`] without the error estimate.
fn run_once(
    problem: &Problem,
    options: &EhlOptions,
    progress: &dyn Fn(MarchProgress),
) -> Result<EhlRun> {
    let started = std::time::Instant::now();
    let point = problem.contact.as_ref().map(|c| c.kind) == Some(ContactKind::Point);
    let model = match (options.model.as_deref(), point) {
        (None | Some("point"), true) => {
            return area::run_point(problem, options, started, progress);
        }
        (Some(other), true) => {
            return Err(CimtError::invalid(
                "model",
                other,
                "a [contact] kind = \"point\" is solved by the point model (omit --model or \
                 give point)",
            ));
        }
        (None, false) => problem.solver.model,
        (Some("line"), false) => Model::Line,
        (Some("strip"), false) => Model::Strip,
        (Some(other), false) => {
            return Err(CimtError::invalid(
                "model",
                other,
                "line or strip (point: [contact] kind = \"point\")",
            ));
        }
    };
    match model {
        Model::Strip => area::run_strip(problem, options, started, progress),
        Model::Line => line::run_line(problem, options, started, progress),
    }
}

/// Damping above which C_m is flagged, N s/m (Table 3 of the paper: 50–1700 N s/m; the
/// 6-DoF model's mesh damping is of order 1e3 N s/m).
pub const C_M_IMPLAUSIBLE: f64 = 1e8;

/// Warnings about a converged solution whose numbers should not be trusted as they stand:
/// a negative minimum film `h_min` (m), pure rolling (`u1 = u2`, m/s) with its unthinned
/// damping, a damping `c_m` (N s/m) above [`C_M_IMPLAUSIBLE`].
pub fn result_warnings(h_min: f64, c_m: f64, u1: f64, u2: f64) -> Vec<String> {
    let mut w = Vec::new();
    if h_min < -crate::lubrication::line::FILM_ROUND_OFF {
        w.push(format!(
            "negative minimum film ({h_min:.3e} m): the surfaces interpenetrate; the asperity \
             contact of the mixed regime is not resolved at this grid, so film, pressure and \
             friction are not trustworthy (try a finer --nx)"
        ));
    }
    let sliding = (u1 - u2).abs();
    if sliding < 1e-9 * (u1.abs() + u2.abs()).max(1e-30) && c_m.is_finite() {
        w.push(
            "pure rolling: no shear thinning, so C_m sums the unthinned Roelands viscosity of \
             the Hertz zone (Eq. 25) and is far above any physical damping"
                .into(),
        );
    }
    if !c_m.is_finite() || c_m > C_M_IMPLAUSIBLE {
        w.push(format!(
            "C_m = {c_m:.3e} N s/m exceeds {C_M_IMPLAUSIBLE:.0e} N s/m: not a physical damping"
        ));
    }
    w
}

/// `v` when finite, else None (JSON has no infinities).
pub(crate) fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The message of a run that did not converge: the transient window, the texture
/// continuation, the thermal coupling or the EHL solve, whichever failed first.
pub(crate) fn failure_message(
    window: Option<(usize, usize, bool)>,
    ramp_ok: bool,
    ehl_converged: bool,
    thermal: Option<(usize, f64)>,
    ehl: (crate::lubrication::SolveStatus, usize, f64),
) -> String {
    if let Some((bad, steps, start_ok)) = window {
        return format!(
            "the transient window did not converge ({bad} of {steps} steps unconverged{})",
            if start_ok {
                ""
            } else {
                "; the steady start did not converge"
            }
        );
    }
    if !ramp_ok {
        return "the texture-amplitude continuation did not reach the full texture".to_string();
    }
    if ehl_converged {
        let (it, change) = thermal.unwrap_or((0, f64::NAN));
        return format!(
            "the thermal coupling did not converge ({it} iterations, last temperature change \
             {change:.3} K)"
        );
    }
    format!(
        "the EHL solve did not converge ({:?} after {} iterations, residual {:.2e})",
        ehl.0, ehl.1, ehl.2
    )
}

#[cfg(test)]
mod tests {
    use super::result_warnings;

    #[test]
    fn warnings_flag_negative_film_pure_rolling_and_huge_damping() {
        assert!(result_warnings(1e-6, 1e3, 2.0, 1.8).is_empty());
        let w = result_warnings(-1e-7, 1e3, 2.0, 1.8);
        assert_eq!(w.len(), 1);
        assert!(w[0].contains("negative minimum film"));
        let w = result_warnings(1e-6, 3.5e6, 2.0, 2.0);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].contains("pure rolling"));
        let w = result_warnings(1e-6, 1e35, 2.0, 2.0);
        assert_eq!(w.len(), 2);
        assert!(w[1].contains("exceeds"));
        assert_eq!(result_warnings(1e-6, f64::INFINITY, 2.0, 1.0).len(), 1);
    }
}
