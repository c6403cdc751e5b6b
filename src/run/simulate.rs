//! `cimt simulate`'s run: the coupled gear–TEHL loop of Fig. 3 on a gear problem with its
//! TEHL model (`[solver] model`), on a thread pool of its own, and the summary that
//! `summary.json` holds.

use std::path::Path;

use serde::Serialize;

use crate::coupled::{
    CoupledMetrics, CoupledProgress, CoupledResult, CoupledStart, LineTehlOptions, ProblemTehl,
    coupled_settings, simulate_coupled, simulate_coupled_from,
};
use crate::error::{CimtError, Result};
use crate::gear::{FrictionModel, GearDynamics, GearPair};
use crate::problem::Problem;
use crate::run::resolution::{RunDiscretization, RunErrorEstimate};

/// The choices of one `cimt simulate` run (the command-line switches).
#[derive(Debug, Clone, PartialEq)]
pub struct SimulateOptions {
    /// Grid nodes along x of each position solve (None: `[solver] nx`).
    pub nx: Option<usize>,
    /// Contact positions along the path (None: `[solver] ehl_positions`).
    pub positions: Option<usize>,
    /// Coupling iteration limit (None: `[solver] max_iterations`).
    pub max_iterations: Option<usize>,
    /// Textures off.
    pub smooth: bool,
    /// Thermal model off (also `[solver] isothermal`).
    pub isothermal: bool,
    /// Newtonian film (also `[solver] newtonian`).
    pub newtonian: bool,
    /// Seed of random textures (pinion; the gear flank uses seed + 1).
    pub seed: u64,
    /// Worker threads (None: rayon's default, all cores).
    pub threads: Option<usize>,
    /// Estimate the discretisation error of the headline outputs by a second run on half the
    /// nodes (`discretization` in the summary; only when the run converged).
    pub error_estimate: bool,
}

impl Default for SimulateOptions {
    fn default() -> Self {
        SimulateOptions {
            nx: None,
            positions: None,
            max_iterations: None,
            smooth: false,
            isothermal: false,
            newtonian: false,
            seed: 1,
            threads: None,
            error_estimate: true,
        }
    }
}

/// A finished coupled run.
#[derive(Debug, Clone)]
pub struct SimulateRun {
    /// What `summary.json` holds.
    pub summary: Summary,
    /// The coupled result (positions, last dynamics run, friction table).
    pub result: CoupledResult,
    /// `C_m` of the two tooth-pair slots at every time sample of the last dynamics run, N s/m.
    pub pair_damping: [Vec<f64>; 2],
    /// Why the run did not converge (None when it did).
    pub failure: Option<String>,
}

impl SimulateRun {
    /// Writes the run's result files into the existing directory `dir`: `summary.json`,
    /// `positions.csv`, `timeseries.csv` (with the C_m of the two pair slots), the dynamics
    /// and coupled plots (svg, png) and `manifest.json` naming `problem_file`, whose problem
    /// (as run) is `problem`.
    pub fn write(&self, dir: &Path, problem_file: &Path, problem: &Problem) -> Result<()> {
        use crate::io::report::{dynamics, simulate};
        crate::io::write_json_atomic(&dir.join("summary.json"), &self.summary)?;
        simulate::write_positions(&dir.join("positions.csv"), &self.result.positions)?;
        let cm = &self.pair_damping;
        dynamics::write_timeseries(
            &dir.join("timeseries.csv"),
            &self.result.dynamics,
            &[("C_m_1", &cm[0]), ("C_m_2", &cm[1])],
        )?;
        dynamics::write_plots(dir, &self.result.dynamics)?;
        simulate::write_plots(dir, &self.result, cm)?;
        simulate::write_manifest(dir, problem_file, problem.to_toml_string()?)
    }
}

/// Runs the coupled simulation of the gear problem `problem` with `options`, reporting each
/// event to `progress`.
///
/// Errors: a `[contact]` problem, or options out of range, name the field or option.
pub fn run_simulate(
    problem: &Problem,
    options: &SimulateOptions,
    progress: &(dyn Fn(CoupledProgress) + Sync),
) -> Result<SimulateRun> {
    let started = std::time::Instant::now();
    if problem.is_contact_problem() {
        return Err(CimtError::invalid(
            "contact",
            "a [contact] section",
            "cimt simulate needs a gear problem; this file has a [contact] section (use cimt \
             ehl)",
        ));
    }
    let textured = !options.smooth && problem.texture.spec != crate::texture::TextureSpec::Smooth;
    let nodes = options
        .nx
        .unwrap_or_else(|| problem.solver_nodes(problem.solver.model, textured));
    if nodes < 16 {
        return Err(CimtError::invalid("nx", nodes, "must be >= 16"));
    }
    let positions = options.positions.unwrap_or(problem.solver.ehl_positions);
    if positions < 2 {
        return Err(CimtError::invalid("positions", positions, "must be >= 2"));
    }
    let max_iterations = options
        .max_iterations
        .unwrap_or(problem.solver.max_iterations);
    if max_iterations == 0 {
        return Err(CimtError::invalid("max_iterations", 0, "must be >= 1"));
    }
    if options.threads == Some(0) {
        return Err(CimtError::invalid("threads", 0, "must be >= 1"));
    }
    let tehl_options = LineTehlOptions {
        nodes,
        smooth: options.smooth,
        isothermal: options.isothermal || problem.solver.isothermal,
        newtonian: options.newtonian || problem.solver.newtonian,
        seed: options.seed,
        max_iterations: problem.solver.ehl_max_iterations,
        pressure_tolerance: problem.solver.pressure_tolerance,
    };
    let tehl = ProblemTehl::new(problem, tehl_options)?;
    let pair = GearPair::new(problem.gear_pair_spec()?)?;
    let model = GearDynamics::new(pair.clone(), problem.dynamics_spec(FrictionModel::None)?)?;
    let mut settings = coupled_settings(problem);
    settings.positions = positions;
    settings.max_iterations = max_iterations;
    let threads = options.threads.unwrap_or_else(rayon::current_num_threads);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CimtError::Numerical(format!("building the thread pool: {e}")))?;
    // The error estimate's run on half the nodes goes first: its converged end starts the
    // resolved run near the fixed point, which then needs fewer passes (the fixed point does
    // not depend on the start, model §13). A coarse run that fails starts nothing.
    let mut coarse_run = None;
    if options.error_estimate {
        let estimate_started = std::time::Instant::now();
        let coarse_nodes = (nodes / 2).max(16);
        progress(CoupledProgress::ErrorEstimate {
            nodes: coarse_nodes,
        });
        // The strip halves its rows too (as `cimt ehl` and the optimizer do): its x and y
        // errors are of opposite signs, so halving x alone overstates the error.
        let mut coarse_problem = problem.clone();
        let mut coarse_rows = tehl.nodes().1;
        if problem.solver.model == crate::problem::Model::Strip {
            coarse_rows = (coarse_rows / 2).max(4);
            coarse_problem.solver.ny = Some(coarse_rows);
        }
        let coarse = ProblemTehl::new(
            &coarse_problem,
            LineTehlOptions {
                nodes: coarse_nodes,
                ..tehl_options
            },
        )
        .and_then(|t| pool.install(|| simulate_coupled(&model, &t, &settings, progress)));
        coarse_run = Some((
            coarse_nodes,
            coarse_rows,
            coarse,
            estimate_started.elapsed().as_secs_f64(),
        ));
    }
    let start = match &coarse_run {
        Some((_, _, Ok(c), _)) if c.converged => Some(CoupledStart::of(c)),
        _ => None,
    };
    progress(CoupledProgress::ResolvedRun {
        nodes,
        from_coarse: start.is_some(),
    });
    let resolved_started = std::time::Instant::now();
    let result =
        pool.install(|| simulate_coupled_from(&model, &tehl, &settings, start.as_ref(), progress))?;
    let mut summary = summarize(problem, &pair, &result, &tehl, threads, resolved_started);
    let mut discretization = RunDiscretization::grid(
        tehl.nodes().0,
        tehl.nodes().1,
        &result.positions,
        tehl.textured().then_some(&problem.texture.spec),
    );
    if let Some((coarse_nodes, coarse_rows, coarse, seconds)) = coarse_run {
        summary.stage_seconds.error_estimate = seconds;
        // An unconverged run has no error to estimate (its failure is the report).
        if summary.converged {
            let estimate = match coarse {
                Ok(c) if c.converged => {
                    let m = CoupledMetrics::of(
                        &c,
                        &pair,
                        problem.lubricant.temperature,
                        problem.lubricant.scuffing_temperature,
                    );
                    Ok(RunErrorEstimate::of(
                        [summary.mean_friction, summary.oloa_rms],
                        [m.mean_friction, m.oloa_rms],
                    ))
                }
                Ok(_) => Err("it did not converge".to_string()),
                Err(e) => Err(e.to_string()),
            };
            discretization = discretization.with_estimate((coarse_nodes, coarse_rows), estimate);
        }
    }
    summary.stage_seconds.total = started.elapsed().as_secs_f64();
    summary.seconds = summary.stage_seconds.total;
    summary.warnings.extend(discretization.warning());
    summary
        .warnings
        .extend(grid_cap_warning(problem, options.nx, textured));
    discretization.grid_rule = problem.grid_rule(problem.solver.model, textured, options.nx);
    summary.discretization = discretization;
    let failure = (!summary.converged).then(|| {
        let why = result
            .non_convergence(settings.tolerance)
            .unwrap_or_default();
        format!("not converged: {why}")
    });
    let pair_damping = pair_damping(&result);
    Ok(SimulateRun {
        summary,
        result,
        pair_damping,
        failure,
    })
}

/// Values at the points A–E.
#[derive(Debug, Clone, Copy, Serialize)]
#[allow(non_snake_case)]
pub struct AtPoints {
    /// At A (start of the path).
    pub A: f64,
    /// At B.
    pub B: f64,
    /// At C (the pitch point).
    pub C: f64,
    /// At D.
    pub D: f64,
    /// At E (end of the path).
    pub E: f64,
}

/// Stage timing in summary.json.
#[derive(Debug, Clone, Serialize)]
pub struct Timing {
    /// Dynamics integration, s.
    pub dynamics: f64,
    /// TEHL position solves (wall clock), s.
    pub tehl: f64,
    /// TEHL position solves summed over threads, s.
    pub tehl_cpu: f64,
    /// The half-resolution run of the discretisation error estimate, s (0 without one).
    pub error_estimate: f64,
    /// The whole run, s.
    pub total: f64,
}

/// Settings echoed in summary.json.
#[derive(Debug, Clone, Serialize)]
pub struct RunSettings {
    /// `"line"` or `"strip"`.
    pub model: &'static str,
    /// Grid nodes along x.
    pub nodes: usize,
    /// Strip model: nodes across the strip (1 for the line model).
    pub nodes_y: usize,
    /// Contact positions along the path.
    pub positions: usize,
    /// Tolerance of Eq. 1's residual.
    pub coupling_tolerance: f64,
    /// Coupling iteration limit.
    pub max_iterations: usize,
    /// Relative load change below which a pass keeps a position's last solve.
    pub reuse_load_change: f64,
    /// The thermal coupling was on.
    pub thermal: bool,
    /// `"ree_eyring"` or `"newtonian"`.
    pub rheology: &'static str,
    /// `"on"` or `"smooth"`.
    pub texture: &'static str,
    /// `"stationary"` (the composite of both flanks fixed at the contact) or `"moving"` (each
    /// flank's texture moving at its own surface speed, window means per position).
    pub texture_motion: &'static str,
    /// Worker threads.
    pub threads: usize,
}

/// `summary.json` of `cimt simulate`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// The run converged (coupling residual, periodic dynamics, every position).
    pub converged: bool,
    /// Contact-model passes.
    pub coupling_iterations: usize,
    /// Eq. 1's residual after each pass.
    pub residual_history: Vec<f64>,
    /// The residual fell below the tolerance.
    pub residual_converged: bool,
    /// The last dynamics run reached the periodic steady state.
    pub periodic: bool,
    /// Mean |mu| over the positions (uniform in s: the time mean along a pair's path).
    pub mean_friction: f64,
    /// Mean |friction force| of a pair over the positions, N.
    pub mean_friction_force: f64,
    /// RMS of the pinion's off-line-of-action displacement, m.
    pub oloa_rms: f64,
    /// RMS of the pinion's line-of-action displacement, m.
    pub loa_rms: f64,
    /// Maximum total dynamic mesh force, N.
    pub dmf_max: f64,
    /// Mean total dynamic mesh force, N.
    pub dmf_mean: f64,
    /// Static mesh force T / r_b1, N.
    pub static_force: f64,
    /// Eq. 25's C_m (unlimited) at A–E, N s/m.
    pub damping_at: AtPoints,
    /// Friction coefficient (signed with u1 - u2) at A–E.
    pub friction_at: AtPoints,
    /// Mean asperity load ratio over the loaded positions.
    pub contact_load_ratio_mean: f64,
    /// Smallest minimum film over the loaded positions, m.
    pub h_min_min: f64,
    /// Largest flash-temperature rise, K.
    pub flash_temperature_max: f64,
    /// Largest contact temperature, K.
    pub max_contact_temperature: f64,
    /// (T_scuffing - T_bulk) / (T_max - T_bulk) (null without a temperature rise).
    pub scuffing_safety_min: Option<f64>,
    /// C_m limit of the RK4 step handed to the dynamics, N s/m.
    pub damping_limit: f64,
    /// Positions (s, m) where C_m was limited.
    pub damping_limited_at: Vec<f64>,
    /// Positions (s, m) whose contact solve did not converge.
    pub unconverged_at: Vec<f64>,
    /// Positions (s, m) whose last solve failed and the previous pass's result was kept.
    pub kept_previous_at: Vec<f64>,
    /// Positions (s, m) whose last solve gave no result at all and had no earlier one: the
    /// friction table took the interpolation of the neighbouring positions there.
    pub interpolated_at: Vec<f64>,
    /// Positions (s, m) whose result in the last pass is an earlier pass's solve, kept
    /// because their load had moved by at most `settings.reuse_load_change` since.
    pub reused_at: Vec<f64>,
    /// Contact solves in each coupling pass (positions minus the reused ones).
    pub solves_per_pass: Vec<usize>,
    /// The moving-texture windows of the last pass (null when the textures are stationary).
    pub windows: Option<WindowSummary>,
    /// The settings of the run.
    pub settings: RunSettings,
    /// The grid and the discretisation error estimate of the headline outputs.
    pub discretization: RunDiscretization,
    /// Time per stage.
    pub stage_seconds: Timing,
    /// Wall-clock time of the run, s.
    pub seconds: f64,
    /// Plain-language warnings about results that should not be trusted.
    pub warnings: Vec<String>,
}

/// The moving-texture windows of a coupled run's last pass, for scripts that check them
/// (`positions.csv` has each position's).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindowSummary {
    /// Positions solved as moving windows.
    pub positions: usize,
    /// Largest relative change of a window's means (central film, friction, C_m) at its last
    /// doubling (null when no window was doubled).
    pub mean_change_max: Option<f64>,
    /// Fewest beat periods of the two textured flanks in a window (null with one textured
    /// flank).
    pub beats_min: Option<f64>,
    /// Positions (m) whose window means changed by more than the doubling tolerance (0.5 %)
    /// at the last doubling.
    pub unsettled_at: Vec<f64>,
    /// Positions (m) whose window held less than one beat period.
    pub partial_beat_at: Vec<f64>,
}

impl WindowSummary {
    /// The windows among `pos` with the doubling tolerance `tolerance` (relative); None when
    /// no position is a window.
    pub fn of(pos: &[crate::coupled::PositionOutput], tolerance: f64) -> Option<Self> {
        let windows: Vec<(f64, crate::coupled::WindowFigures)> = pos
            .iter()
            .filter_map(|p| p.window.map(|w| (p.s, w)))
            .collect();
        if windows.is_empty() {
            return None;
        }
        let finite = |v: f64| v.is_finite().then_some(v);
        Some(WindowSummary {
            positions: windows.len(),
            mean_change_max: windows
                .iter()
                .filter_map(|w| finite(w.1.mean_change))
                .reduce(f64::max),
            beats_min: windows
                .iter()
                .filter_map(|w| finite(w.1.beats))
                .reduce(f64::min),
            unsettled_at: windows
                .iter()
                .filter(|w| w.1.mean_change > tolerance)
                .map(|w| w.0)
                .collect(),
            partial_beat_at: windows
                .iter()
                .filter(|w| w.1.beats < 1.0)
                .map(|w| w.0)
                .collect(),
        })
    }

    /// The warnings of these windows among the run's positions `pos`: means not settled
    /// beyond `tolerance` (relative), fewer than one beat period.
    pub fn warnings(&self, pos: &[crate::coupled::PositionOutput], tolerance: f64) -> Vec<String> {
        let mut out = Vec::new();
        if let (false, Some(worst)) = (self.unsettled_at.is_empty(), self.mean_change_max) {
            out.push(format!(
                "moving-texture windows not stationary at {} of {} positions (s = {:?} m): \
                 their means still changed by up to {:.2} % at the last doubling (tolerance \
                 {} %; positions.csv window_mean_change), an error of that order in the \
                 friction and damping there",
                self.unsettled_at.len(),
                pos.len(),
                self.unsettled_at,
                100.0 * worst,
                100.0 * tolerance
            ));
        }
        if let (false, Some(fewest)) = (self.partial_beat_at.is_empty(), self.beats_min) {
            out.push(format!(
                "moving-texture windows shorter than one beat period of the two flanks' \
                 textures at {} of {} positions (s = {:?} m; down to {:.2} beats, \
                 positions.csv window_beats): near the pitch point the textures' relative \
                 phase hardly changes, and the window means there depend on where the \
                 textures start",
                self.partial_beat_at.len(),
                pos.len(),
                self.partial_beat_at,
                fewest
            ));
        }
        out
    }
}

impl AtPoints {
    /// The values `[A, B, C, D, E]`.
    pub fn of(v: [f64; 5]) -> Self {
        let [a, b, c, d, e] = v;
        AtPoints {
            A: a,
            B: b,
            C: c,
            D: d,
            E: e,
        }
    }
}

fn summarize(
    problem: &Problem,
    pair: &GearPair,
    r: &CoupledResult,
    tehl: &ProblemTehl,
    threads: usize,
    started: std::time::Instant,
) -> Summary {
    let pos = &r.positions;
    let m = CoupledMetrics::of(
        r,
        pair,
        problem.lubricant.temperature,
        problem.lubricant.scuffing_temperature,
    );
    let mut warnings = Vec::new();
    let negative = pos
        .iter()
        .filter(|p| p.force > 0.0 && p.h_min < -crate::lubrication::line::FILM_ROUND_OFF)
        .count();
    if negative > 0 {
        warnings.push(format!(
            "negative minimum film at {negative} of {} positions (mixed regime not resolved by \
             the line model at this grid: the surfaces interpenetrate there; friction and load \
             ratio are not trustworthy there)",
            pos.len()
        ));
    }
    if !r.damping_limited_at.is_empty() {
        warnings.push(format!(
            "C_m limited to {:.3e} N s/m (RK4 stability) at s = {:?} m",
            r.damping_limit, r.damping_limited_at
        ));
    }
    if !r.kept_previous_at.is_empty() {
        warnings.push(format!(
            "contact solve failed in the last pass at s = {:?} m; the previous pass's converged \
             result (a load within the coupling residual) was used there",
            r.kept_previous_at
        ));
    }
    if !r.unconverged_at.is_empty() {
        warnings.push(format!(
            "contact solve not converged at s = {:?} m",
            r.unconverged_at
        ));
    }
    if !r.interpolated_at.is_empty() {
        warnings.push(format!(
            "contact solve gave no result at s = {:?} m (see positions.csv, note); the friction \
             table fed to the dynamics interpolated the neighbouring positions there",
            r.interpolated_at
        ));
    }
    let window_tolerance = crate::coupled::moving::WINDOW_MEAN_TOLERANCE;
    let windows = WindowSummary::of(pos, window_tolerance);
    if let Some(w) = &windows {
        warnings.extend(w.warnings(pos, window_tolerance));
    }
    warnings.extend(problem.deprecations());
    let settings = RunSettings {
        model: tehl.name(),
        nodes: tehl.nodes().0,
        nodes_y: tehl.nodes().1,
        positions: pos.len(),
        coupling_tolerance: problem.solver.coupling_tolerance,
        max_iterations: r.iterations.max(problem.solver.max_iterations),
        reuse_load_change: problem.solver.reuse_load_change,
        thermal: pos.iter().any(|p| p.thermal_iterations > 0),
        rheology: match tehl.rheology() {
            crate::lubrication::Rheology::Newtonian => "newtonian",
            crate::lubrication::Rheology::ReeEyring => "ree_eyring",
        },
        texture: if tehl.textured() { "on" } else { "smooth" },
        texture_motion: tehl.texture_motion().name(),
        threads,
    };
    Summary {
        converged: r.converged,
        coupling_iterations: r.iterations,
        residual_history: r.residual_history.clone(),
        residual_converged: r.residual_converged,
        periodic: r.dynamics.converged,
        mean_friction: m.mean_friction,
        mean_friction_force: m.mean_friction_force,
        oloa_rms: m.oloa_rms,
        loa_rms: m.loa_rms,
        dmf_max: m.dmf_max,
        dmf_mean: m.dmf_mean,
        static_force: m.static_force,
        damping_at: AtPoints::of(m.damping_at),
        friction_at: AtPoints::of(m.friction_at),
        contact_load_ratio_mean: m.contact_load_ratio_mean,
        h_min_min: m.h_min_min,
        flash_temperature_max: m.flash_temperature_max,
        max_contact_temperature: m.max_contact_temperature,
        scuffing_safety_min: m.scuffing_safety_min,
        damping_limit: r.damping_limit,
        damping_limited_at: r.damping_limited_at.clone(),
        unconverged_at: r.unconverged_at.clone(),
        kept_previous_at: r.kept_previous_at.clone(),
        interpolated_at: r.interpolated_at.clone(),
        reused_at: r.reused_at.clone(),
        solves_per_pass: r.solves_per_pass.clone(),
        windows,
        settings,
        discretization: RunDiscretization::grid(tehl.nodes().0, tehl.nodes().1, pos, None),
        stage_seconds: Timing {
            dynamics: r.stage_seconds.dynamics,
            tehl: r.stage_seconds.contact,
            tehl_cpu: r.stage_seconds.contact_cpu,
            error_estimate: 0.0,
            total: started.elapsed().as_secs_f64(),
        },
        seconds: started.elapsed().as_secs_f64(),
        warnings,
    }
}

/// `C_m` of the two tooth-pair slots at every time sample (the limited table value where the
/// pair carries load, 0 where it does not), N s/m.
fn pair_damping(r: &CoupledResult) -> [Vec<f64>; 2] {
    let t = &r.dynamics.series;
    [0, 1].map(|j| {
        t.s[j]
            .iter()
            .zip(&t.force[j])
            .map(|(&s, &f)| if f > 0.0 { r.table.eval(s).0 } else { 0.0 })
            .collect()
    })
}

/// The warning of a default line grid that the texture would need finer than the range
/// allows (None when `nx` was given, by flag or file, or the grid is within the range).
pub fn grid_cap_warning(
    problem: &Problem,
    flag_nx: Option<usize>,
    textured: bool,
) -> Option<String> {
    if flag_nx.is_some() || !textured || problem.solver.model != crate::problem::Model::Line {
        return None;
    }
    let grid = problem.line_grid();
    grid.capped().then(|| {
        format!(
            "the texture needs {} nodes for {} per shortest feature; the default grid is capped              at {}: the result is not resolved",
            grid.needed.unwrap_or(0),
            crate::problem::NODES_PER_FEATURE,
            grid.nodes
        )
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::coupled::{PositionInput, PositionOutput, WindowFigures};
    use crate::io::report::simulate::write_positions;

    /// A loaded position at `s` (1 kN), with a moving-texture window of doubling change
    /// `mean_change` (time step 2.5e-7 s) when given.
    pub(crate) fn position(s: f64, mean_change: Option<f64>) -> PositionOutput {
        let input = PositionInput {
            s,
            force: 1000.0,
            face_width: 0.01,
            radius: 0.01,
            u1: 2.0,
            u2: 1.0,
        };
        PositionOutput {
            window: mean_change.map(|mean_change| WindowFigures {
                steps: 40,
                mean_change,
                beats: 2.0,
                mu_min: 0.05,
                mu_max: 0.09,
                mu_std: 0.01,
                c_m_std: 3.0,
                dt: 2.5e-7,
            }),
            ..PositionOutput::unloaded(&input, 313.15)
        }
    }

    /// The windows' summary: the largest change and the fewest beats over the windows, the
    /// positions above the tolerance and below one beat named, a warning each; stationary
    /// positions (no window) count for nothing, and a run without windows has no summary.
    #[test]
    fn window_summary_names_unsettled_and_partial_windows() {
        let mut pos = vec![
            position(-0.004, Some(0.031)),
            position(0.0, None),
            position(0.002, Some(0.004)),
            position(0.005, Some(0.012)),
        ];
        pos[2].window.as_mut().unwrap().beats = 0.4;
        let w = WindowSummary::of(&pos, 0.005).expect("windows");
        assert_eq!(w.positions, 3);
        assert_eq!(w.mean_change_max, Some(0.031));
        assert_eq!(w.beats_min, Some(0.4));
        assert_eq!(w.unsettled_at, [-0.004, 0.005]);
        assert_eq!(w.partial_beat_at, [0.002]);
        let warnings = w.warnings(&pos, 0.005);
        assert_eq!(warnings.len(), 2, "{warnings:?}");
        assert!(
            warnings[0].contains("at 2 of 4 positions"),
            "{}",
            warnings[0]
        );
        assert!(warnings[0].contains("[-0.004, 0.005]"), "{}", warnings[0]);
        assert!(warnings[0].contains("up to 3.10 %"), "{}", warnings[0]);
        assert!(
            warnings[1].contains("at 1 of 4 positions"),
            "{}",
            warnings[1]
        );
        assert!(
            warnings[1].contains("down to 0.40 beats"),
            "{}",
            warnings[1]
        );
        assert_eq!(WindowSummary::of(&pos[1..2], 0.005), None);
        // A looser tolerance: only the short window is warned of; with it long, nothing.
        let loose = WindowSummary::of(&pos, 0.05).unwrap();
        assert_eq!(loose.warnings(&pos, 0.05).len(), 1);
        pos[2].window.as_mut().unwrap().beats = 2.0;
        let quiet = WindowSummary::of(&pos, 0.05).unwrap();
        assert!(quiet.warnings(&pos, 0.05).is_empty());
        let json = serde_json::to_value(&quiet).unwrap();
        assert_eq!(json["beats_min"], 2.0);
        assert_eq!(json["unsettled_at"], serde_json::json!([]));
    }

    /// positions.csv holds the window's seven columns after the others: the window's values at
    /// a moving position, NaN at a stationary one.
    #[test]
    fn positions_csv_holds_the_window_columns() {
        let dir = std::env::temp_dir().join(format!("cimt-positions-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("positions.csv");
        write_positions(&path, &[position(0.001, Some(0.02)), position(0.0, None)]).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::remove_dir_all(&dir).ok();
        let rows: Vec<Vec<&str>> = text.lines().map(|l| l.split(',').collect()).collect();
        let tail = &rows[0][rows[0].len() - 8..];
        assert_eq!(
            tail,
            [
                "window_steps",
                "window_mean_change",
                "window_beats",
                "mu_min",
                "mu_max",
                "mu_std",
                "C_m_std",
                "window_dt"
            ]
        );
        let moving: Vec<f64> = rows[1][rows[1].len() - 8..]
            .iter()
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(moving, [40.0, 0.02, 2.0, 0.05, 0.09, 0.01, 3.0, 2.5e-7]);
        assert!(rows[2][rows[2].len() - 8..].iter().all(|v| *v == "NaN"));
    }
}
