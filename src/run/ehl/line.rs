//! `cimt ehl` with the line model: a gear position through the coupled loop's own
//! [`LineTehl`] (cold, at the static load), a line `[contact]` on its own grid, or the
//! moving-texture window of `--transient`.

use std::time::Instant;

use serde::Serialize;

use crate::coupled::{
    LineTehl, LineTehlOptions, SolveFigures, TehlSolution, TehlSolve, line_solver_settings,
    thermal_settings,
};
use crate::error::{CimtError, Result};
use crate::lubrication::area::Cavitation;
use crate::lubrication::line::{
    self, CouetteScheme, LineProblem, LineSolution, LineSolverSettings, TimeScheme,
};
use crate::lubrication::thermal::solve_thermal_line_cold;
use crate::lubrication::transient::{
    self, MarchEffort, MarchProgress, MovingTexture, ProgressHook, Spread, WindowResult,
    WindowSettings, WindowStart, amplitude_ramp,
};
use crate::lubrication::{FftLineDeformation, LimitingShear};
use crate::problem::{Model, Problem};

use super::super::iso::{IsoNumbers, iso_numbers};
use super::super::position::{Conditions, LoadSource, conditions};
use super::discretization::Discretization;
use super::{EhlFields, EhlOptions, EhlReport, EhlRun, failure_message, finite, result_warnings};
use crate::coupled::moving::{
    MAX_WINDOW_DOUBLINGS, WINDOW_MEAN_TOLERANCE, beat_period, duration, flank_windows, warmup,
    whole_steps, window_settings,
};

/// The linear solvers behind one line EHL solve's Newton steps (all grid levels): GMRES
/// products of the inexact steps, exact steps by dense LU (levels of at most 520 unknowns)
/// and exact steps by wide-band GMRES (the scalable fallback above that size).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct LinearSolverUse {
    /// GMRES products (matrix-free Jacobian applications), inexact and wide-band steps.
    pub krylov_products: usize,
    /// Newton steps solved by a dense LU.
    pub dense_lu_steps: usize,
    /// Exact Newton steps solved by wide-band-preconditioned GMRES.
    pub wide_band_steps: usize,
}

impl LinearSolverUse {
    /// The counters of `sol`.
    pub fn of(sol: &LineSolution) -> Self {
        LinearSolverUse {
            krylov_products: sol.linear_iterations,
            dense_lu_steps: sol.dense_steps,
            wide_band_steps: sol.wide_band_steps,
        }
    }
}

/// The JSON result of `cimt ehl` with the line model. Forces are for the whole tooth pair at a
/// gear position (per-width results times the face width), per unit length for a
/// `[contact]`.
#[derive(Debug, Clone, Serialize)]
pub struct LineReport {
    /// The run converged (EHL, texture continuation, thermal coupling, every window step).
    pub converged: bool,
    /// Newton iterations of the last EHL solve.
    pub iterations: usize,
    /// Which linear solvers the last EHL solve's Newton steps used.
    pub linear_solver: LinearSolverUse,
    /// Central film thickness (x = 0), m.
    pub h_central: f64,
    /// Minimum film thickness, m.
    pub h_min: f64,
    /// Peak pressure, Pa.
    pub p_max: f64,
    /// Load per unit face width w', N/m.
    pub load: f64,
    /// How the load was obtained.
    pub load_source: LoadSource,
    /// Friction force of the tooth pair (or per unit length), N (N/m), signed with u1 - u2.
    pub friction: f64,
    /// Friction coefficient.
    pub mu: f64,
    /// Viscous damping C_m, N s/m (per unit length: N s/m^2).
    #[serde(rename = "C_m")]
    pub c_m: f64,
    /// Sliding friction F_s, N (N/m).
    #[serde(rename = "F_s")]
    pub f_s: f64,
    /// Rolling friction F_r, N (N/m).
    #[serde(rename = "F_r")]
    pub f_r: f64,
    /// Fraction of the load carried by asperity contact.
    pub contact_load_ratio: f64,
    /// Converged steps of the texture-amplitude continuation (null when smooth).
    pub texture_ramp_steps: Option<usize>,
    /// Thermal coupling iterations (null when isothermal).
    pub thermal_iterations: Option<usize>,
    /// Fixed-point residual of the thermal coupling, K: the max difference between the
    /// temperature rise the last solve used and the rise its frictional heat implies (null:
    /// isothermal).
    pub thermal_last_change: Option<f64>,
    /// The tolerance that residual was held to, K: 0.05 K, or for the strip model 0.2 % of the
    /// largest implied rise when that is larger (null: isothermal).
    pub thermal_tolerance: Option<f64>,
    /// Maximum surface flash temperature rise, K (null when isothermal).
    pub flash_temperature_max: Option<f64>,
    /// Maximum contact temperature, K (null when isothermal).
    pub max_contact_temperature: Option<f64>,
    /// (T_scuffing - T_inlet) / (T_max contact - T_inlet) (null when isothermal, or when there
    /// is no temperature rise: pure rolling, infinite safety).
    pub scuffing_safety: Option<f64>,
    /// ISO/TS 6336-20 flash temperature (Blok, the standard's mu_m, load sharing X_Gamma) at
    /// the same position, K (null for a `[contact]` problem).
    pub iso_flash_temperature: Option<f64>,
    /// ISO/TS 6336-20 maximum contact temperature theta_B,max = theta_M + theta_fl,max along
    /// the path, K (null for a `[contact]` problem).
    pub iso_contact_temperature_max: Option<f64>,
    /// ISO/TS 6336-20 scuffing safety S_B = (theta_S - theta_oil) / (theta_B,max - theta_oil)
    /// (null for a `[contact]` problem).
    pub iso_scuffing_safety: Option<f64>,
    /// Wall-clock time of the run, s.
    pub seconds: f64,
    /// LOA position, m from the pitch point (null for a `[contact]`).
    pub s: Option<f64>,
    /// Reduced radius of curvature, m.
    pub radius: f64,
    /// Pinion (body 1) surface speed, m/s.
    pub u1: f64,
    /// Gear (body 2) surface speed, m/s.
    pub u2: f64,
    /// Plane-strain combined modulus E', Pa.
    pub e_reduced: f64,
    /// Hertz half-width, m.
    pub hertz_half_width: f64,
    /// Hertz maximum pressure, Pa.
    pub hertz_pressure: f64,
    /// Grid nodes along x.
    pub nodes: usize,
    /// `"line"`.
    pub model: &'static str,
    /// `"ree_eyring"` or `"newtonian"`.
    pub rheology: &'static str,
    /// The limiting shear stress model.
    pub limiting_shear: LimitingShear,
    /// The upwind scheme of the Couette term: `"second_order"` (smooth, and the moving
    /// windows), `"limited"` (textured, at least 8 nodes per texture feature) or
    /// `"first_order"` (textured on a coarser grid).
    pub couette: CouetteScheme,
    /// The thermal coupling was on.
    pub thermal: bool,
    /// `"on"` or `"smooth"`.
    pub texture: &'static str,
    /// `"moving"` (`--transient`) or `"stationary"`.
    pub texture_motion: &'static str,
    /// The time window of `--transient` (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub window: Option<WindowOut>,
    /// The grid, the nodes per texture feature and the discretisation error estimate.
    pub discretization: Discretization,
    /// Plain-language warnings about results that should not be trusted.
    pub warnings: Vec<String>,
}

/// The main outputs of a solve or of a window statistic (units as in [`LineReport`]).
#[derive(Debug, Clone, Serialize)]
pub struct WindowStat {
    /// Central film, m.
    pub h_central: f64,
    /// Minimum film, m.
    pub h_min: f64,
    /// Peak pressure, Pa.
    pub p_max: f64,
    /// Friction force, N (N/m).
    pub friction: f64,
    /// Friction coefficient.
    pub mu: f64,
    /// Damping C_m, N s/m (N s/m^2).
    #[serde(rename = "C_m")]
    pub c_m: f64,
    /// Sliding friction F_s, N (N/m).
    #[serde(rename = "F_s")]
    pub f_s: f64,
    /// Rolling friction F_r, N (N/m).
    #[serde(rename = "F_r")]
    pub f_r: f64,
    /// Asperity load ratio.
    pub contact_load_ratio: f64,
}

impl WindowStat {
    /// The outputs of one solve's per-width figures, integrals times `width` (m; 1 per unit
    /// length).
    pub fn of_figures(f: &SolveFigures, width: f64) -> Self {
        WindowStat {
            h_central: f.h_central,
            h_min: f.h_min,
            p_max: f.p_max,
            friction: f.friction * width,
            mu: f.mu,
            c_m: f.c_m * width,
            f_s: f.f_s * width,
            f_r: f.f_r * width,
            contact_load_ratio: f.contact_load_ratio,
        }
    }
}

/// The `--transient` window in the JSON.
#[derive(Debug, Clone, Serialize)]
pub struct WindowOut {
    /// Time steps in the window.
    pub steps: usize,
    /// Window duration, s.
    pub duration: f64,
    /// Time step, s.
    pub dt: f64,
    /// `"characteristic"` or `"implicit_euler"` (model §7).
    pub time_scheme: &'static str,
    /// Warm-up marched before the window, s (excluded from the statistics).
    pub warmup: f64,
    /// Time steps of the warm-up on the window's grid.
    pub warmup_steps: usize,
    /// Time steps of the warm-up on coarser grids (model §7; 0 without).
    pub coarse_warmup_steps: usize,
    /// Nodes of the first coarser warm-up grid (0 without).
    pub coarse_warmup_nodes: usize,
    /// Times the window was doubled until its means settled.
    pub doublings: usize,
    /// Relative change of the window means of h_central, friction and C_m at the last
    /// doubling (null when the window was not doubled).
    pub mean_change: Option<f64>,
    /// Beat periods of the two textured flanks in the window (`duration |u1 - u2| / L`, model
    /// §7; null unless both flanks carry a texture with a profile period): below 1 the window
    /// has not seen every relative phase of the two textures.
    pub beats: Option<f64>,
    /// Every step converged.
    pub converged_all: bool,
    /// Steps of the window (warm-up excluded) whose solve did not converge.
    pub unconverged_steps: usize,
    /// Steps (warm-up included) that converged only when reached through intermediate
    /// texture positions (model §7).
    pub rescued_steps: usize,
    /// Max relative discrete mass-balance error of a step.
    pub mass_balance_error: f64,
    /// The solver work of the whole march (warm-up, window, doublings and retries; the
    /// steady start is the report's top-level `linear_solver`); null for the area models,
    /// which do not count it.
    pub linear_solver: Option<MarchEffort>,
    /// Means over the window.
    pub mean: WindowStat,
    /// Minima over the window.
    pub min: WindowStat,
    /// Maxima over the window.
    pub max: WindowStat,
    /// Standard deviations over the window.
    pub std: WindowStat,
}

impl WindowOut {
    /// The window of `r`, integrals times `width` (m).
    pub fn of(r: &WindowResult, width: f64) -> Self {
        let stat = |f: fn(&Spread) -> f64| WindowStat {
            h_central: f(&r.h_central),
            h_min: f(&r.h_min),
            p_max: f(&r.p_max),
            friction: f(&r.friction) * width,
            mu: f(&r.mu),
            c_m: f(&r.c_m) * width,
            f_s: f(&r.f_s) * width,
            f_r: f(&r.f_r) * width,
            contact_load_ratio: f(&r.contact_load_ratio),
        };
        WindowOut {
            steps: r.steps.len(),
            duration: r.duration,
            dt: r.dt,
            time_scheme: r.scheme.name(),
            warmup: r.warmup_steps as f64 * r.dt + r.coarse_warmup_duration,
            warmup_steps: r.warmup_steps,
            coarse_warmup_steps: r.coarse_warmup_steps,
            coarse_warmup_nodes: r.coarse_warmup_nodes,
            doublings: r.doublings,
            mean_change: r.mean_change.is_finite().then_some(r.mean_change),
            beats: None,
            converged_all: r.converged_all,
            unconverged_steps: r.steps.iter().filter(|s| !s.converged).count(),
            rescued_steps: r.rescued_steps,
            mass_balance_error: r.mass_balance_error,
            linear_solver: Some(r.effort),
            mean: stat(|s| s.mean),
            min: stat(|s| s.min),
            max: stat(|s| s.max),
            std: stat(|s| s.std),
        }
    }
}

/// The model options of a line run (the coupled loop's [`LineTehlOptions`]).
fn tehl_options(problem: &Problem, options: &EhlOptions, nodes: usize) -> LineTehlOptions {
    LineTehlOptions {
        nodes,
        smooth: options.smooth,
        isothermal: !options.thermal(problem),
        newtonian: options.newtonian(problem),
        seed: options.seed,
        max_iterations: options.newton_limit(problem),
        pressure_tolerance: problem.solver.pressure_tolerance,
    }
}

/// A steady line `[contact]` (no flank path): the composite texture generated on the solver
/// grid, reached by continuation in its amplitude, then the thermal coupling with the gear
/// contacts' settings unless isothermal.
fn solve_contact(
    problem: &Problem,
    cond: &Conditions,
    o: &LineTehlOptions,
    settings: &LineSolverSettings,
    textured: bool,
) -> Result<TehlSolve<LineSolution>> {
    let b = cond.contact.hertz()?.half_width;
    let n = settings.nodes;
    let texture = if textured {
        problem.composite_texture(n, settings.dx() * b, settings.x_start * b, o.seed)?
    } else {
        Vec::new()
    };
    let lp = LineProblem {
        texture,
        ..LineProblem::smooth(cond.contact.clone())
    };
    let mut def = FftLineDeformation::hertzian(n, settings.dx())?;
    if !o.isothermal {
        let ts = thermal_settings(cond.solids);
        let (t, ramp_steps) = solve_thermal_line_cold(&lp, settings, &ts, &mut def)?;
        return Ok(TehlSolve::thermal(t, ramp_steps, b, false));
    }
    let (start, ramp_steps) = if textured {
        let (sol, steps) = amplitude_ramp(&lp, settings, &mut def)?;
        (sol.converged().then_some(sol), Some(steps))
    } else {
        (None, None)
    };
    let sol = line::solve(&lp, settings, &mut def, start.as_ref())?;
    let converged = sol.converged();
    Ok(TehlSolve::isothermal(
        sol, converged, n, ramp_steps, b, false,
    ))
}

/// The `--transient` window (isothermal): each flank's texture moves with its own surface
/// speed, one cell per step at the entrainment speed, from the steady solution at t = 0; with
/// the characteristic scheme after a warm-up of one domain transit at the slower surface
/// speed, over [`duration`] doubled until the means settle, with implicit Euler over
/// [`duration`] without warm-up (`[solver] time_scheme`).
fn solve_window(
    problem: &Problem,
    cond: &Conditions,
    settings: &LineSolverSettings,
    textured: bool,
    seed: u64,
    progress: &dyn Fn(MarchProgress),
) -> Result<WindowResult> {
    let case = window_case(problem, cond, settings, textured, seed)?;
    let mut def = FftLineDeformation::hertzian(case.settings.nodes, case.settings.dx())?;
    transient::solve_window_from(
        &cond.contact,
        &case.settings,
        &case.textures,
        &case.window,
        &mut def,
        WindowStart {
            progress: Some(ProgressHook(progress)),
            ..WindowStart::default()
        },
        |_| {},
    )
}

/// The inputs of a `--transient` window: the solver settings of its steps, the flanks'
/// moving textures and the window's length and scheme.
struct WindowCase {
    settings: LineSolverSettings,
    textures: Vec<MovingTexture>,
    window: WindowSettings,
}

/// The [`WindowCase`] of [`solve_window`].
fn window_case(
    problem: &Problem,
    cond: &Conditions,
    settings: &LineSolverSettings,
    textured: bool,
    seed: u64,
) -> Result<WindowCase> {
    let c = &cond.contact;
    let b = c.hertz()?.half_width;
    let domain = (settings.x_start * b, settings.x_end * b);
    let dx = settings.dx() * b;
    let ue = c.entrainment_speed();
    let d = duration(problem, textured, [c.u1, c.u2], ue, domain.1 - domain.0);
    let warm = warmup([c.u1, c.u2], ue, domain.1 - domain.0);
    // The longest march: the warm-up and the window doubled MAX_WINDOW_DOUBLINGS times (the
    // first round's window: one window).
    let nominal = match problem.solver.time_scheme {
        TimeScheme::Characteristic => warm + d * (1 << MAX_WINDOW_DOUBLINGS) as f64,
        TimeScheme::ImplicitEuler => d,
    };
    let longest = match problem.solver.time_scheme {
        TimeScheme::Characteristic => nominal + 2.0 * settings.dx() * b / ue,
        // Whole steps of one cell at u_e, as the area window marches them.
        TimeScheme::ImplicitEuler => {
            let dt = settings.dx() * b / ue;
            whole_steps(d, dt) as f64 * dt
        }
    };
    let textures = if textured {
        flank_windows(
            problem,
            [c.u1, c.u2],
            domain,
            dx,
            (1, dx, 0),
            (longest, nominal),
            seed,
            None,
        )?
        .into_iter()
        .map(|f| MovingTexture {
            profile: f.heights,
            spacing: f.spacing,
            speed: f.speed,
        })
        .collect()
    } else {
        Vec::new()
    };
    let ws = match problem.solver.time_scheme {
        TimeScheme::Characteristic => WindowSettings {
            duration: Some(d),
            warmup: warm,
            doubling_tolerance: Some(WINDOW_MEAN_TOLERANCE),
            max_doublings: MAX_WINDOW_DOUBLINGS,
            coarse_warmup: transient::CoarseWarmup::isothermal_window(
                warm,
                crate::problem::shortest_feature(&problem.texture.spec),
            ),
            ..WindowSettings::default()
        },
        // The first round's window, for comparison (the strip and point windows use it).
        TimeScheme::ImplicitEuler => WindowSettings {
            duration: Some(d),
            scheme: TimeScheme::ImplicitEuler,
            ..WindowSettings::default()
        },
    };
    let settings = match problem.solver.time_scheme {
        TimeScheme::Characteristic => window_settings(settings),
        TimeScheme::ImplicitEuler => settings.clone(),
    };
    Ok(WindowCase {
        settings,
        textures,
        window: ws,
    })
}

/// Runs `cimt ehl` with the line model.
pub(super) fn run_line(
    problem: &Problem,
    options: &EhlOptions,
    started: Instant,
    progress: &dyn Fn(MarchProgress),
) -> Result<EhlRun> {
    if problem.solver.cavitation == Some(Cavitation::MassConserving) {
        return Err(CimtError::invalid(
            "solver.cavitation",
            "\"mass-conserving\"",
            "the line model has the Reynolds condition only: use --model strip, or cavitation \
             = \"reynolds\"",
        ));
    }
    let nodes = options
        .nx
        .unwrap_or_else(|| problem.solver_nodes(Model::Line, options.textured(problem)));
    if nodes < 16 {
        return Err(CimtError::invalid("nx", nodes, "must be >= 16"));
    }
    let cond = conditions(problem, options.at.as_deref())?;
    let textured = options.textured(problem);
    let o = tehl_options(problem, options, nodes);
    let settings = line_solver_settings(problem, &o, textured);
    settings.validate()?;
    cond.contact.validate()?;
    let hertz = cond.contact.hertz()?;
    let width = cond.source.face_width.unwrap_or(1.0);

    let mut window = None;
    let solve = if options.transient {
        let r = solve_window(problem, &cond, &settings, textured, options.seed, progress)?;
        let solve = TehlSolve::isothermal(
            r.last.clone(),
            r.converged_all && r.last.converged(),
            0,
            textured.then_some(r.ramp_steps),
            hertz.half_width,
            false,
        );
        window = Some(r);
        solve
    } else if let Some(input) = cond.position {
        LineTehl::new(problem, o)?.solve_position(&input, None)?
    } else {
        solve_contact(problem, &cond, &o, &settings, textured)?
    };
    let thermal = !o.isothermal;
    let beat = beat_period(problem, [cond.contact.u1, cond.contact.u2]).filter(|_| textured);
    let window_out = window.as_ref().map(|w| WindowOut {
        beats: beat.map(|b| w.duration / b),
        ..WindowOut::of(w, width)
    });
    let sol = &solve.solution;
    // Headline outputs: the window means with --transient, else the single solve.
    let head = match &window_out {
        Some(w) => w.mean.clone(),
        None => WindowStat::of_figures(&sol.figures(), width),
    };
    let t_in = cond.contact.temperature;
    let scuffing = solve.max_contact_temperature.and_then(|t| {
        finite(crate::lubrication::iso_scuffing::scuffing_safety(
            problem.lubricant.scuffing_temperature,
            t_in,
            t,
        ))
    });
    // With --transient, the thinnest film of the window.
    let h_min_worst = window_out.as_ref().map_or(head.h_min, |w| w.min.h_min);
    let (iso, iso_warning) = iso_at(problem, cond.s());
    let mut warnings = result_warnings(h_min_worst, head.c_m, cond.contact.u1, cond.contact.u2);
    warnings.extend(iso_warning);
    warnings.extend(problem.deprecations());
    warnings.extend(crate::run::simulate::grid_cap_warning(
        problem,
        options.nx,
        options.textured(problem),
    ));
    if let Some(change) = window_out
        .as_ref()
        .and_then(|w| w.mean_change)
        .filter(|&c| c > WINDOW_MEAN_TOLERANCE)
    {
        warnings.push(format!(
            "the window means still changed by {:.2} % at the last doubling of the window \
             (tolerance {:.1} %): the averages are not stationary",
            100.0 * change,
            100.0 * WINDOW_MEAN_TOLERANCE
        ));
    }
    if let Some(beats) = window_out
        .as_ref()
        .and_then(|w| w.beats)
        .filter(|&b| b < 1.0)
    {
        warnings.push(format!(
            "the window covers {beats:.2} beat periods of the two flanks' textures (their \
             relative phase changes by one texture period in L/|u1 - u2|, longer than the \
             warm-up here): the window means depend on where the textures start"
        ));
    }
    let failure = (!solve.converged).then(|| {
        failure_message(
            window.as_ref().filter(|w| !w.converged_all).map(|w| {
                (
                    w.steps.iter().filter(|s| !s.converged).count(),
                    w.steps.len(),
                    w.initial.converged(),
                )
            }),
            true,
            sol.converged(),
            Some((
                solve.thermal_iterations,
                solve.thermal_last_change.unwrap_or(f64::NAN),
            )),
            (sol.status, sol.iterations, sol.residual),
        )
    });
    let report = LineReport {
        converged: solve.converged,
        iterations: sol.iterations,
        linear_solver: LinearSolverUse::of(sol),
        h_central: head.h_central,
        h_min: head.h_min,
        p_max: head.p_max,
        load: cond.contact.load_per_length,
        load_source: cond.source.clone(),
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
        seconds: started.elapsed().as_secs_f64(),
        s: cond.s(),
        radius: cond.contact.radius,
        u1: cond.contact.u1,
        u2: cond.contact.u2,
        e_reduced: cond.contact.e_reduced,
        hertz_half_width: hertz.half_width,
        hertz_pressure: hertz.max_pressure,
        nodes,
        model: "line",
        rheology: if o.newtonian {
            "newtonian"
        } else {
            "ree_eyring"
        },
        limiting_shear: cond.contact.lubricant.limiting_shear,
        couette: if options.transient {
            crate::coupled::moving::window_settings(&settings).couette
        } else {
            settings.couette
        },
        thermal,
        texture: if textured { "on" } else { "smooth" },
        texture_motion: if options.transient {
            "moving"
        } else {
            "stationary"
        },
        discretization: Discretization {
            dt: window.as_ref().map(|w| w.dt),
            grid_rule: problem.grid_rule(Model::Line, textured, options.nx),
            ..Discretization::grid(
                nodes,
                1,
                settings.dx() * hertz.half_width,
                textured.then_some(&problem.texture.spec),
            )
        },
        window: window_out,
        warnings,
    };
    let rise = (!solve.surface_temperature_rise.is_empty())
        .then(|| solve.surface_temperature_rise.clone());
    Ok(EhlRun {
        report: EhlReport::Line(report),
        fields: EhlFields::Line(Box::new(solve.solution), rise),
        failure,
    })
}

/// The ISO/TS 6336-20 rating at `s` (None for a `[contact]`), or a warning why there is none.
pub(super) fn iso_at(problem: &Problem, s: Option<f64>) -> (Option<IsoNumbers>, Option<String>) {
    match s {
        Some(s) => match iso_numbers(problem, s) {
            Ok(n) => (Some(n), None),
            Err(e) => (None, Some(format!("no ISO/TS 6336-20 rating: {e}"))),
        },
        None => (None, None),
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;
    use crate::lubrication::transient::{StepStart, StepSummary};

    /// The first 200 steps of the paper case's `--transient` window at B (1,536 nodes, the
    /// default grid of 32 nodes per wavelength where it was measured; both flanks' 1 µm sines
    /// sliding through a film of the sines' size). Started from the previous solution, the steps where a ridge enters contact are the hardest; with a
    /// Newton budget of 24 iterations (the default is 80) some of them fail and are rescued
    /// by the shifted-texture retry (measured: 5 of 200; with 20 some are not rescued, with
    /// 28 two need it). Started from the advected solution (the default) with the default
    /// budget, none fail and fewer Newton iterations are needed than from the previous
    /// solution. Each step's solution is the same, so the marches agree to the solver's
    /// tolerance. This keeps the retry under test now that the default start no longer needs
    /// it on the shipped case (whether the previous start needs it at the default budget
    /// turns on the last bits of the linear solves: once in 200 steps before the band solve's
    /// summation order changed, never after); with 18 some are not rescued. These marches
    /// solve each step to the steady solver's residual (1e-10); the window's own, looser
    /// step residual is then checked against them.
    #[test]
    fn paper_case_steps_are_rescued_from_the_previous_start_and_agree() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper-case.toml");
        let problem = Problem::load(path).unwrap();
        let options = EhlOptions::new();
        let cond = conditions(&problem, Some("B")).unwrap();
        let nodes = 1536;
        let o = tehl_options(&problem, &options, nodes);
        let settings = line_solver_settings(&problem, &o, true);
        let case = window_case(&problem, &cond, &settings, true, options.seed).unwrap();
        let dt = case.settings.dx() * cond.contact.hertz().unwrap().half_width
            / cond.contact.entrainment_speed();
        let run_to = |step_start: StepStart, newton_budget: usize, step_residual: f64| {
            let settings = LineSolverSettings {
                max_iterations: newton_budget,
                ..case.settings.clone()
            };
            let w = WindowSettings {
                warmup: 0.0,
                duration: Some(200.0 * dt),
                doubling_tolerance: None,
                step_start,
                step_residual,
                ..case.window.clone()
            };
            let mut def =
                FftLineDeformation::hertzian(case.settings.nodes, case.settings.dx()).unwrap();
            transient::solve_window(&cond.contact, &settings, &case.textures, &w, &mut def).unwrap()
        };
        // Each step solved to the steady solver's residual, so that two starts of a step
        // must meet to round-off.
        let run =
            |step_start: StepStart, newton_budget: usize| run_to(step_start, newton_budget, 1e-10);
        let budget = case.settings.max_iterations;
        let previous = run(StepStart::Previous, budget);
        let rescued = run(StepStart::Previous, 24);
        let advected = run(StepStart::Advected, budget);
        for (label, r) in [
            ("previous", &previous),
            ("previous, budget 24", &rescued),
            ("advected", &advected),
        ] {
            eprintln!(
                "{label}: {} steps, converged {}, rescued {}, {:?}, mean mu {:.9}, h_c {:.9e}",
                r.steps.len(),
                r.converged_all,
                r.rescued_steps,
                r.effort,
                r.mu.mean,
                r.h_central.mean
            );
        }
        assert!(previous.converged_all && rescued.converged_all && advected.converged_all);
        assert!(
            rescued.rescued_steps >= 1,
            "with 24 Newton iterations the previous-solution start needs the retry (measured \
             5 steps): {:?}",
            rescued.effort
        );
        assert!(rescued.effort.retry_solves >= 2 * rescued.rescued_steps);
        // With 18 iterations the retry's intermediate texture positions themselves stop
        // short: one that ends near its solution (scaled residual at most
        // RETRY_START_RESIDUAL) still starts the next position. Measured: 7 steps rescued and
        // 1 failed; 6 and 3 when every intermediate position had to converge.
        let starved = run(StepStart::Previous, 18);
        eprintln!(
            "previous, budget 18: failed {}, rescued {}, {:?}",
            starved.failed_steps, starved.rescued_steps, starved.effort
        );
        assert!(
            starved.failed_steps <= 1 && starved.rescued_steps >= 7,
            "failed {}, rescued {}",
            starved.failed_steps,
            starved.rescued_steps
        );
        assert_eq!(advected.rescued_steps, 0, "{:?}", advected.effort);
        assert!(
            advected.effort.advected_starts >= 150,
            "the advected start is chosen on most steps (measured 179 of 200): {:?}",
            advected.effort
        );
        assert!(
            advected.effort.newton_iterations < previous.effort.newton_iterations,
            "measured 1,424 against 1,668 Newton iterations: {:?} {:?}",
            advected.effort,
            previous.effort
        );
        // The same steps: every step's friction and central film to 1e-8 (relative to the
        // window's mean), measured 7.9e-11 and 1.0e-11.
        let diff = |other: &WindowResult, f: fn(&StepSummary) -> f64, scale: f64| {
            other
                .steps
                .iter()
                .zip(&advected.steps)
                .map(|(a, b)| (f(a) - f(b)).abs() / scale.abs())
                .fold(0.0f64, f64::max)
        };
        for (label, r) in [("previous", &previous), ("rescued", &rescued)] {
            let dmu = diff(r, |s| s.mu, r.mu.mean);
            let dh = diff(r, |s| s.h_central, r.h_central.mean);
            eprintln!(
                "largest step differences from the advected march, {label}: mu {dmu:.1e}, h_c {dh:.1e}"
            );
            assert!(
                dmu < 1e-8 && dh < 1e-8,
                "{label}: mu {dmu:.1e}, h_c {dh:.1e}"
            );
        }
        // The window's own step residual (transient::STEP_RESIDUAL): fewer Newton
        // iterations, and each step within a few 1e-4 of the step solved to 1e-10.
        let loose = run_to(StepStart::Advected, budget, transient::STEP_RESIDUAL);
        let dmu = diff(&loose, |s| s.mu, loose.mu.mean);
        let dh = diff(&loose, |s| s.h_central, loose.h_central.mean);
        let dmean = (loose.mu.mean / advected.mu.mean - 1.0).abs();
        let dh_mean = (loose.h_central.mean / advected.h_central.mean - 1.0).abs();
        eprintln!(
            "step residual {:e}: {:?}; largest step differences mu {dmu:.1e}, h_c {dh:.1e}; \
             window means mu {dmean:.1e}, h_c {dh_mean:.1e}",
            transient::STEP_RESIDUAL,
            loose.effort
        );
        assert!(loose.converged_all);
        assert!(
            (loose.effort.newton_iterations as f64)
                < 0.9 * advected.effort.newton_iterations as f64,
            "{:?} against {:?}",
            loose.effort,
            advected.effort
        );
        // Measured: 1,019 against 1,428 Newton iterations; steps 1.1e-4 (mu) and 1.3e-6
        // (h_c) apart, window means 1.9e-5 and 2.9e-7.
        assert!(dmu < 5e-4 && dh < 1e-5, "mu {dmu:.1e}, h_c {dh:.1e}");
        assert!(
            dmean < 1e-4 && dh_mean < 2e-6,
            "mu {dmean:.1e}, h_c {dh_mean:.1e}"
        );
    }
}
