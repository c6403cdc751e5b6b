//! `cimt ehl` on the area (x, y) EHL solver ([`AreaSolver`]): the point contact of a
//! `[contact] kind = "point"` problem (ball on a flat) and the strip model (`--model strip` or
//! `[solver] model = "strip"`) of a gear position or a line `[contact]`.
//!
//! Point contact: R_x = R_y = `[contact] radius`, load in N, `nx` by `ny` nodes (default
//! 129 by nx) over x in [-domain_inlet, domain_outlet] and |y| <= 3 Hertz radii; a texture is
//! generated on the solver grid (pinion = body 1 with the seed, gear = body 2 with seed + 1,
//! per `texture.flanks`) and superposed into one stationary composite.
//!
//! Strip at a gear position: the coupled loop's own [`StripTehl`], solved cold at the static
//! load, so that a gear position here gives what `cimt simulate` with `model = "strip"`
//! computes there. A textured line `[contact]` has no flank path: its texture is generated on
//! the solver grid as for the point contact. Friction, F_s, F_r and C_m of a gear position are
//! for the whole tooth pair (per-width values times the face width).
//!
//! `transient` (isothermal): each textured flank's map, generated on the solver grid over
//! the flank coordinates that pass the domain in the window, moves with its own surface speed
//! ([`solve_area_window`]), with the line model's window and step (one profile period passing
//! the contact, else one domain transit; one cell per step at the entrainment speed).

use std::time::Instant;

use serde::Serialize;

use crate::coupled::{
    LineTehlOptions, StripTehl, TehlSolution, TehlSolve, strip_period, strip_solver_settings,
    thermal_settings,
};
use crate::error::{CimtError, Result};
use crate::lubrication::area::{
    AreaContact, AreaGeometry, AreaPreconditioner, AreaProblem, AreaSolution, AreaSolver,
    AreaSolverSettings, Cavitation,
};
use crate::lubrication::area_thermal::solve_thermal_area_cold;
use crate::lubrication::area_transient::{
    AreaWindow, AreaWindowResult, MovingMap, MovingMaps, amplitude_ramp, solve_area_window,
};
use crate::lubrication::film_formulas::{hamrock_dowson_point_central, hamrock_dowson_point_min};
use crate::lubrication::line::{CouetteScheme, TimeScheme};
use crate::lubrication::thermal::ThermalSettings;
use crate::lubrication::transient::{MarchProgress, Spread, StepSummary};
use crate::lubrication::{LimitingShear, Rheology};
use crate::problem::Problem;

use super::super::position::{LoadSource, conditions};
use super::discretization::Discretization;
use super::line::{WindowOut, WindowStat, iso_at};
use super::{EhlFields, EhlOptions, EhlReport, EhlRun, failure_message, finite, result_warnings};
use crate::coupled::moving::{beat_period, duration, flank_windows, whole_steps};

/// Default point-contact grid nodes in x (and y unless given).
pub const POINT_NODES: usize = 129;

/// Half-extent of the point-contact domain in y, Hertz radii.
const POINT_Y_HALF: f64 = 3.0;

/// Strip width of a smooth strip, m (any width is exact; [`StripTehl`]'s choice).
const SMOOTH_STRIP_WIDTH: f64 = 1e-4;

/// The JSON result of `cimt ehl` with the strip or point model (the line model's keys plus
/// the grid and Krylov counts).
#[derive(Debug, Clone, Serialize)]
pub struct AreaReport {
    /// The run converged (EHL, texture continuation, thermal coupling, every window step).
    pub converged: bool,
    /// Newton iterations on the finest grid.
    pub iterations: usize,
    /// Newton iterations on the coarser grids of the grid sequencing.
    pub coarse_iterations: usize,
    /// GMRES products over all Newton steps of the last solve.
    pub krylov_iterations: usize,
    /// The GMRES preconditioner of the last solve's last Newton step: "multigrid", or
    /// "sparse_lu" (grids under 65 lines in y, 66 periodic, or after a fallback when GMRES
    /// did not converge with the multigrid cycle).
    pub preconditioner: AreaPreconditioner,
    /// Cavitation model: "reynolds" (p >= 0) or "mass-conserving" (JFO).
    pub cavitation: Cavitation,
    /// Upwind scheme of the Couette term: "second_order" (smooth contacts), "limited" (van
    /// Leer: textured contacts under JFO, and under the Reynolds condition from 8 nodes per
    /// texture feature) or "first_order" (textured, coarser grids, Reynolds condition).
    pub couette: CouetteScheme,
    /// Smallest film fraction theta over the grid (1 under the Reynolds condition; below 1
    /// where a JFO film is ruptured).
    pub film_fraction_min: f64,
    /// Central film thickness (strip: mean over y at x = 0), m.
    pub h_central: f64,
    /// Minimum film thickness, m.
    pub h_min: f64,
    /// Position (x, y) of the minimum film, m.
    pub min_film_at: [f64; 2],
    /// Peak pressure, Pa.
    pub p_max: f64,
    /// Load: N (point) or N/m (strip).
    pub load: f64,
    /// How the load was obtained.
    pub load_source: LoadSource,
    /// Friction force (tooth pair N, point contact N, line `[contact]` strip N/m).
    pub friction: f64,
    /// Friction coefficient.
    pub mu: f64,
    /// Viscous damping C_m (N s/m; line `[contact]` strip N s/m^2).
    #[serde(rename = "C_m")]
    pub c_m: f64,
    /// Sliding friction F_s (tooth pair N, point contact N, line `[contact]` strip N/m).
    #[serde(rename = "F_s")]
    pub f_s: f64,
    /// Rolling friction F_r (units as `friction`).
    #[serde(rename = "F_r")]
    pub f_r: f64,
    /// Fraction of the load carried by asperity contact.
    pub contact_load_ratio: f64,
    /// Converged steps of the texture-amplitude continuation (null when smooth).
    pub texture_ramp_steps: Option<usize>,
    /// Thermal coupling iterations (null when isothermal).
    pub thermal_iterations: Option<usize>,
    /// Fixed-point residual of the thermal coupling, K (as in the line output).
    pub thermal_last_change: Option<f64>,
    /// The tolerance that residual was held to, K: 0.05 K, or for the strip model 0.2 % of the
    /// largest implied rise when that is larger (null: isothermal).
    pub thermal_tolerance: Option<f64>,
    /// Maximum surface flash temperature rise, K (null when isothermal).
    pub flash_temperature_max: Option<f64>,
    /// Maximum contact temperature, K (null when isothermal).
    pub max_contact_temperature: Option<f64>,
    /// (T_scuffing - T_inlet) / (T_max contact - T_inlet) (null when isothermal or without a temperature rise).
    pub scuffing_safety: Option<f64>,
    /// ISO/TS 6336-20 flash temperature at the position, K (null for a `[contact]`).
    pub iso_flash_temperature: Option<f64>,
    /// ISO/TS 6336-20 maximum contact temperature along the path, K (null for a `[contact]`).
    pub iso_contact_temperature_max: Option<f64>,
    /// ISO/TS 6336-20 scuffing safety S_B (null for a `[contact]`).
    pub iso_scuffing_safety: Option<f64>,
    /// Hamrock–Dowson (1977) central and minimum film of a smooth point contact, m (null for
    /// the strip).
    pub hamrock_dowson_central: Option<f64>,
    /// Hamrock–Dowson (1977) minimum film of the smooth point contact, m (null for the strip).
    pub hamrock_dowson_min: Option<f64>,
    /// Wall-clock time of the run, s.
    pub seconds: f64,
    /// LOA position, m from the pitch point (null for a `[contact]`).
    pub s: Option<f64>,
    /// Reduced radius in x, m.
    pub radius: f64,
    /// Pinion (body 1) surface speed, m/s.
    pub u1: f64,
    /// Gear (body 2) surface speed, m/s.
    pub u2: f64,
    /// Plane-strain combined modulus E', Pa.
    pub e_reduced: f64,
    /// Hertz half-width (strip) or contact radius (point), m.
    pub hertz_half_width: f64,
    /// Hertz maximum pressure, Pa.
    pub hertz_pressure: f64,
    /// Grid nodes along x.
    pub nodes_x: usize,
    /// Grid nodes along y.
    pub nodes_y: usize,
    /// Strip width (y period), m (null for a point contact).
    pub strip_width: Option<f64>,
    /// `"strip"` or `"point"`.
    pub model: &'static str,
    /// `"ree_eyring"` or `"newtonian"`.
    pub rheology: &'static str,
    /// The limiting shear stress model.
    pub limiting_shear: LimitingShear,
    /// The thermal coupling was on.
    pub thermal: bool,
    /// `"on"` or `"smooth"`.
    pub texture: &'static str,
    /// `"moving"` (`--transient`) or `"stationary"`.
    pub texture_motion: &'static str,
    /// The time window of `--transient` (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub window: Option<AreaWindowOut>,
    /// The grid, the nodes per texture feature and the discretisation error estimate.
    pub discretization: Discretization,
    /// Plain-language warnings about results that should not be trusted.
    pub warnings: Vec<String>,
}

/// One statistic of the main outputs of a solve or a window (the line model's, units as in
/// [`AreaReport`]; forces of a gear strip for the whole tooth pair).
pub type AreaStat = WindowStat;

/// The `--transient` window in the JSON (the line model's keys).
pub type AreaWindowOut = WindowOut;

/// The window of `r` with time step `dt` (s), integrals times `w` (m).
pub fn area_window(r: &AreaWindowResult, dt: f64, w: f64) -> AreaWindowOut {
    let spread =
        |f: fn(&StepSummary) -> f64| Spread::of(&r.steps.iter().map(f).collect::<Vec<_>>());
    let all = [
        spread(|s| s.h_central),
        spread(|s| s.h_min),
        spread(|s| s.p_max),
        spread(|s| s.friction),
        spread(|s| s.mu),
        spread(|s| s.c_m),
        spread(|s| s.f_s),
        spread(|s| s.f_r),
        spread(|s| s.contact_load_ratio),
    ];
    let stat = |g: fn(&Spread) -> f64| AreaStat {
        h_central: g(&all[0]),
        h_min: g(&all[1]),
        p_max: g(&all[2]),
        friction: g(&all[3]) * w,
        mu: g(&all[4]),
        c_m: g(&all[5]) * w,
        f_s: g(&all[6]) * w,
        f_r: g(&all[7]) * w,
        contact_load_ratio: g(&all[8]),
    };
    AreaWindowOut {
        steps: r.steps.len(),
        duration: r.steps.len() as f64 * dt,
        dt,
        // The area window starts at t = 0 and is not doubled (its moving-texture
        // conventions are those of the first round).
        time_scheme: TimeScheme::ImplicitEuler.name(),
        warmup: 0.0,
        warmup_steps: 0,
        coarse_warmup_steps: 0,
        coarse_warmup_nodes: 0,
        doublings: 0,
        mean_change: None,
        beats: None,
        converged_all: r.converged_all,
        // The area window stops at its first unconverged step, and has no retry.
        unconverged_steps: usize::from(!r.converged_all),
        rescued_steps: 0,
        mass_balance_error: r.mass_balance_error,
        linear_solver: None,
        mean: stat(|s| s.mean),
        min: stat(|s| s.min),
        max: stat(|s| s.max),
        std: stat(|s| s.std),
    }
}

/// How the steady composite texture on the solver grid is obtained.
enum Steady {
    /// The coupled loop's strip model at a gear position (its flank map, its solve).
    Gear(Box<StripTehl>, crate::coupled::PositionInput),
    /// A texture generated on the solver grid (point contact, line `[contact]` strip), or
    /// none.
    Grid,
}

/// One area case: conditions, grid, texture, thermal settings and the reporting context.
struct AreaCase {
    contact: AreaContact,
    settings: AreaSolverSettings,
    steady: Steady,
    textured: bool,
    thermal: Option<ThermalSettings>,
    /// LOA position, m (gear problems).
    s: Option<f64>,
    source: LoadSource,
    /// Multiplies the per-length integrals: the face width of a gear strip, else 1.
    width_factor: f64,
    model: &'static str,
    strip_width: Option<f64>,
}

/// Runs `cimt ehl` on a `[contact] kind = "point"` problem.
pub(super) fn run_point(
    problem: &Problem,
    options: &EhlOptions,
    started: Instant,
    progress: &dyn Fn(MarchProgress),
) -> Result<EhlRun> {
    let c = problem.contact()?;
    let [u1, u2] = c.surface_speeds();
    let contact = AreaContact {
        load: c.load,
        geometry: AreaGeometry::Point {
            radius_x: c.radius,
            radius_y: c.radius,
        },
        e_reduced: problem.reduced_modulus()?,
        u1,
        u2,
        lubricant: problem.lubricant.lubricant_model()?,
        temperature: problem.lubricant.temperature,
    };
    let textured = options.textured(problem);
    let nx = options.nx.unwrap_or(POINT_NODES);
    // The strip's settings with the point contact's grid and y extent.
    let o = LineTehlOptions {
        nodes: nx,
        smooth: options.smooth,
        isothermal: !options.thermal(problem),
        newtonian: options.newtonian(problem),
        seed: options.seed,
        max_iterations: options.newton_limit(problem),
        pressure_tolerance: problem.solver.pressure_tolerance,
    };
    let settings = AreaSolverSettings {
        ny: options.ny.unwrap_or(nx),
        y_half: POINT_Y_HALF,
        ..strip_solver_settings(problem, &o, textured)
    };
    let case = AreaCase {
        contact,
        settings,
        steady: Steady::Grid,
        textured,
        thermal: options
            .thermal(problem)
            .then(|| thermal_settings(problem.solid_thermal())),
        s: None,
        source: LoadSource {
            rule: "[contact] point load, N",
            pairs_in_contact: None,
            tooth_load: None,
            face_width: None,
        },
        width_factor: 1.0,
        model: "point",
        strip_width: None,
    };
    solve_and_report(problem, options, case, started, progress)
}

/// Runs `cimt ehl --model strip` at a gear position or on a line `[contact]`.
pub(super) fn run_strip(
    problem: &Problem,
    options: &EhlOptions,
    started: Instant,
    progress: &dyn Fn(MarchProgress),
) -> Result<EhlRun> {
    let mut problem = problem.clone();
    if let Some(ny) = options.ny {
        problem.solver.ny = Some(ny);
    }
    let problem = &problem;
    let nx = options.nx.unwrap_or_else(|| {
        problem.solver_nodes(crate::problem::Model::Strip, options.textured(problem))
    });
    let cond = conditions(problem, options.at.as_deref())?;
    let line = cond.contact.clone();
    line.validate()?;
    let textured = options.textured(problem);
    let thermal = options.thermal(problem);
    let o = LineTehlOptions {
        nodes: nx,
        smooth: options.smooth,
        isothermal: !thermal,
        newtonian: options.newtonian(problem),
        seed: options.seed,
        max_iterations: options.newton_limit(problem),
        pressure_tolerance: problem.solver.pressure_tolerance,
    };
    // The settings StripTehl uses at every position (checked here so that a bad grid names
    // its option before the flank map is built).
    let settings = strip_solver_settings(problem, &o, textured);
    let probe = AreaGeometry::Strip {
        radius: line.radius,
        width: 1.0,
    };
    settings.validate(&probe)?;
    let (width, steady) = match cond.position {
        Some(input) => {
            let strip = StripTehl::new(problem, o)?;
            (strip.width(), Steady::Gear(Box::new(strip), input))
        }
        None if textured => {
            // A line [contact] has no flank path: its texture is generated on the grid.
            let period = strip_period(&problem.texture.spec).ok_or_else(|| {
                CimtError::invalid(
                    "texture.pattern",
                    problem.texture.spec.name(),
                    "the strip model needs a pattern with a y period (profiles, grooves, \
                     dimples); use --model line or --smooth",
                )
            })?;
            let width = period * problem.solver.strip_periods.max(1) as f64;
            (width, Steady::Grid)
        }
        None => (SMOOTH_STRIP_WIDTH, Steady::Grid),
    };
    let case = AreaCase {
        contact: AreaContact::strip(&line, width),
        settings,
        steady,
        textured,
        thermal: thermal.then(|| thermal_settings(cond.solids)),
        s: cond.s(),
        width_factor: cond.source.face_width.unwrap_or(1.0),
        source: cond.source,
        model: "strip",
        strip_width: Some(width),
    };
    solve_and_report(problem, options, case, started, progress)
}

/// Composite texture `delta = -(sum of the textured flanks' heights)` (m) generated on the
/// solver grid of `x` (m) by `y` (m) nodes, row-major `(ny, nx)`, in the contact's
/// coordinates (the map's first point at `(x[0], y[0])`).
fn grid_texture(problem: &Problem, x: &[f64], y: &[f64], seed: u64) -> Result<Vec<f64>> {
    let (nx, ny) = (x.len(), y.len());
    let (dx, dy) = (x[1] - x[0], y[1] - y[0]);
    let (p, g) = problem.textured_flanks();
    let mut delta = vec![0.0; nx * ny];
    for (on, sd) in [(p, seed), (g, seed.wrapping_add(1))] {
        if on {
            let surf = problem
                .texture
                .spec
                .generate_at(nx, ny, dx, dy, sd, [x[0], y[0]])?;
            for (d, z) in delta.iter_mut().zip(&surf.heights) {
                *d -= z;
            }
        }
    }
    Ok(delta)
}

/// The steady solve of a grid-textured case: the stationary composite texture reached by
/// continuation in its amplitude from the smooth solution (isothermal, as StripTehl does),
/// then the thermal coupling unless isothermal.
fn steady_grid(
    problem: &Problem,
    case: &AreaCase,
    solver: &mut AreaSolver,
    seed: u64,
) -> Result<(TehlSolve<AreaSolution>, bool)> {
    let (x, y) = (solver.x(), solver.y());
    let texture = if case.textured {
        grid_texture(problem, &x, &y, seed)?
    } else {
        Vec::new()
    };
    let ap = AreaProblem {
        texture,
        ..AreaProblem::smooth(case.contact.clone())
    };
    let half_width = 0.0;
    if let Some(ts) = &case.thermal {
        // The cold thermal start ramps the amplitude itself (on its coarsest grid); a failed
        // ramp shows as the coupling's own failure.
        let (t, ramp_steps) = solve_thermal_area_cold(solver, &ap, ts)?;
        return Ok((TehlSolve::thermal(t, ramp_steps, half_width, false), true));
    }
    let (ramped, ramp_steps) = if case.textured {
        let (sol, steps) = amplitude_ramp(solver, &ap)?;
        (Some(sol), Some(steps))
    } else {
        (None, None)
    };
    let ramp_ok = ramped.as_ref().is_none_or(|s| s.converged());
    let sol = match ramped.filter(|s| s.converged()) {
        Some(s) => s,
        None => solver.solve(&ap, None)?,
    };
    let converged = sol.converged();
    let solve = TehlSolve::isothermal(sol, converged, 0, ramp_steps, half_width, false);
    Ok((solve, ramp_ok))
}

/// The `--transient` window (isothermal): each textured flank's map moves with its own
/// surface speed, implicit Euler with one grid cell per step at the entrainment speed, over
/// the window of [`duration`], from the steady solution at t = 0 (no warm-up). Returns the
/// window and its step, s.
fn transient_window(
    problem: &Problem,
    case: &AreaCase,
    solver: &mut AreaSolver,
    seed: u64,
    progress: &dyn Fn(MarchProgress),
) -> Result<(AreaWindowResult, f64)> {
    let (x, y) = (solver.x(), solver.y());
    let c = &case.contact;
    let ue = c.entrainment_speed();
    let d = duration(
        problem,
        case.textured,
        [c.u1, c.u2],
        ue,
        x[x.len() - 1] - x[0],
    );
    let dx = x[1] - x[0];
    let dt = dx / ue;
    let steps = whole_steps(d, dt);
    let maps = if case.textured {
        let dy = y[1] - y[0];
        let rows = (y.len(), dy, (y[0] / dy).round() as i64);
        let flanks = flank_windows(
            problem,
            [c.u1, c.u2],
            (x[0], x[x.len() - 1]),
            dx,
            rows,
            (steps as f64 * dt, d),
            seed,
            None,
        )?;
        let mut maps = Vec::new();
        for f in flanks {
            let map = MovingMap {
                heights: f.heights,
                nx: f.nx,
                ny: y.len(),
                dx,
                dy,
                speed: f.speed,
            };
            map.validate()?;
            maps.push(map);
        }
        MovingMaps(maps)
    } else {
        MovingMaps(Vec::new())
    };
    let window = AreaWindow {
        dt,
        steps,
        warmup_steps: 0,
    };
    let nodes = x.len() * y.len();
    let r = solve_area_window(solver, c, &maps, &window, |_, t, _| {
        progress(MarchProgress {
            nodes,
            t,
            warmup_end: 0.0,
            end: steps as f64 * dt,
        })
    })?;
    Ok((r, dt))
}

fn solve_and_report(
    problem: &Problem,
    options: &EhlOptions,
    case: AreaCase,
    started: Instant,
    progress: &dyn Fn(MarchProgress),
) -> Result<EhlRun> {
    case.settings.validate(&case.contact.geometry)?;
    let (nodes_x, nodes_y) = (case.settings.nx, case.settings.ny);
    let w = case.width_factor;
    let (solve, ramp_ok, window) = if options.transient {
        let mut solver = AreaSolver::new(&case.contact, &case.settings)?;
        let (r, dt) = transient_window(problem, &case, &mut solver, options.seed, progress)?;
        let c = &case.contact;
        let beat = beat_period(problem, [c.u1, c.u2]).filter(|_| case.textured);
        let out = AreaWindowOut {
            beats: beat.map(|b| r.steps.len() as f64 * dt / b),
            ..area_window(&r, dt, w)
        };
        let ramp_steps = case.textured.then_some(r.ramp_steps);
        let solve = TehlSolve::isothermal(r.last, r.converged_all, 0, ramp_steps, 0.0, false);
        (solve, r.initial.converged(), Some(out))
    } else {
        match &case.steady {
            Steady::Gear(strip, input) => (strip.solve_position(input, None)?, true, None),
            Steady::Grid => {
                let mut solver = AreaSolver::new(&case.contact, &case.settings)?;
                let (solve, ok) = steady_grid(problem, &case, &mut solver, options.seed)?;
                (solve, ok, None)
            }
        }
    };
    let textured = case.textured;
    let converged = solve.converged && ramp_ok;
    let sol = &solve.solution;
    let c = &case.contact;
    let t_in = c.temperature;
    let thermal = case.thermal.is_some();
    let scuffing = solve.max_contact_temperature.and_then(|t| {
        finite(crate::lubrication::iso_scuffing::scuffing_safety(
            problem.lubricant.scuffing_temperature,
            t_in,
            t,
        ))
    });
    let (iso, iso_warning) = iso_at(problem, case.s);
    let hd = c.point_film_inputs().filter(|_| !textured).map(|i| {
        (
            hamrock_dowson_point_central(&i),
            hamrock_dowson_point_min(&i),
        )
    });
    // Headline outputs: the window means with --transient, else the single solve.
    let head = match &window {
        Some(win) => win.mean.clone(),
        None => WindowStat::of_figures(&sol.figures(), w),
    };
    // With --transient, the thinnest film of the window.
    let h_min_worst = window.as_ref().map_or(head.h_min, |win| win.min.h_min);
    let mut warnings = result_warnings(h_min_worst, head.c_m, c.u1, c.u2);
    warnings.extend(iso_warning);
    warnings.extend(problem.deprecations());
    let failure = (!converged).then(|| {
        failure_message(
            window
                .as_ref()
                .filter(|w| !w.converged_all)
                .map(|w| (w.steps, w.steps, ramp_ok)),
            ramp_ok,
            sol.converged(),
            Some((
                solve.thermal_iterations,
                solve.thermal_last_change.unwrap_or(f64::NAN),
            )),
            (sol.status, sol.iterations, sol.residual),
        )
    });
    let report = AreaReport {
        converged,
        iterations: sol.iterations,
        coarse_iterations: sol.coarse_iterations,
        krylov_iterations: sol.krylov_iterations,
        preconditioner: sol.preconditioner,
        cavitation: sol.cavitation,
        couette: case.settings.couette,
        film_fraction_min: sol.film_fraction.iter().fold(1.0f64, |a, &t| a.min(t)),
        h_central: head.h_central,
        h_min: head.h_min,
        min_film_at: [sol.min_film_at.0, sol.min_film_at.1],
        p_max: head.p_max,
        load: c.load,
        load_source: case.source.clone(),
        friction: head.friction,
        mu: head.mu,
        c_m: head.c_m,
        f_s: head.f_s,
        f_r: head.f_r,
        contact_load_ratio: head.contact_load_ratio,
        texture_ramp_steps: if textured { solve.ramp_steps } else { None },
        thermal_iterations: thermal.then_some(solve.thermal_iterations),
        thermal_last_change: solve.thermal_last_change,
        thermal_tolerance: solve.thermal_tolerance,
        flash_temperature_max: thermal.then_some(solve.flash_temperature_max),
        max_contact_temperature: solve.max_contact_temperature,
        scuffing_safety: scuffing,
        iso_flash_temperature: iso.as_ref().map(|n| n.flash),
        iso_contact_temperature_max: iso.as_ref().map(|n| n.contact_max),
        iso_scuffing_safety: iso.as_ref().and_then(|n| finite(n.safety)),
        hamrock_dowson_central: hd.map(|h| h.0),
        hamrock_dowson_min: hd.map(|h| h.1),
        seconds: started.elapsed().as_secs_f64(),
        s: case.s,
        radius: c.radius_x(),
        u1: c.u1,
        u2: c.u2,
        e_reduced: c.e_reduced,
        hertz_half_width: sol.hertz.0,
        hertz_pressure: sol.hertz.1,
        nodes_x,
        nodes_y,
        strip_width: case.strip_width,
        model: case.model,
        rheology: match case.settings.rheology {
            Rheology::Newtonian => "newtonian",
            _ => "ree_eyring",
        },
        limiting_shear: c.lubricant.limiting_shear,
        thermal,
        texture: if textured { "on" } else { "smooth" },
        texture_motion: if options.transient {
            "moving"
        } else {
            "stationary"
        },
        discretization: Discretization {
            dt: window.as_ref().map(|w| w.dt),
            // The strip follows the texture unless told; the point contact reads only --nx.
            grid_rule: if case.model == "strip" {
                problem.grid_rule(crate::problem::Model::Strip, textured, options.nx)
            } else if options.nx.is_some() {
                crate::problem::GridRule::Stated
            } else {
                crate::problem::GridRule::Default
            },
            ..Discretization::grid(
                nodes_x,
                nodes_y,
                sol.x[1] - sol.x[0],
                textured.then_some(&problem.texture.spec),
            )
        },
        window,
        warnings,
    };
    let rise = (!solve.surface_temperature_rise.is_empty())
        .then(|| solve.surface_temperature_rise.clone());
    Ok(EhlRun {
        report: EhlReport::Area(report),
        fields: EhlFields::Area(Box::new(solve.solution), rise),
        failure,
    })
}
