//! `cimt ehl` on the area (x, y) EHL solver ([`AreaSolver`]): the point contact of a
//! `[contact] kind = "point"` problem (ball on a flat) and the strip model (`--model strip` or
//! `[solver] model = "strip"`) of a gear position or a line `[contact]`.
//!
//! Point contact: R_x = R_y = `[contact] radius`, load in N, `--nx` by `--ny` nodes (default
//! 129 by nx) over x in [-domain_inlet, domain_outlet] and |y| <= 3 Hertz radii; a texture is
//! generated on the solver grid (pinion = body 1 with `--seed`, gear = body 2 with seed + 1,
//! per `texture.flanks`) and superposed into one stationary composite.
//!
//! Strip: the coupled loop's [`StripTehl`] choices, so that a gear position here gives what
//! `cimt simulate` with `model = "strip"` computes there: `[solver] nx` (`--nx`) by `ny`
//! (`--ny`) nodes, width `strip_periods` y periods of the pattern ([`strip_period`]; 1e-4 m
//! when smooth), the flanks' map fixed in flank coordinates, its thermal settings. A textured
//! line `[contact]` has no flank path: its texture is generated on the solver grid as for the
//! point contact. Friction, F_s, F_r and C_m of a gear position are for the whole tooth pair
//! (per-width values times the face width).
//!
//! `--transient` (isothermal): each textured flank's map, generated on the solver grid over
//! the flank coordinates that pass the domain in the window, moves with its own surface speed
//! ([`solve_area_window`]), with the line model's window and step (one profile period passing
//! the contact, else one domain transit; one cell per step at the entrainment speed).

use std::path::Path;
use std::time::Instant;

use anyhow::Context;
use ndarray::Array2;
use serde::Serialize;

use cimt::coupled::{
    LineTehlOptions, StripTehl, THERMAL_MAX_ITERATIONS, THERMAL_RELAXATION, THERMAL_TOLERANCE,
    strip_period,
};
use cimt::io::plot::LinePlot;
use cimt::lubrication::area::{
    AreaContact, AreaGeometry, AreaPreconditioner, AreaProblem, AreaSolution, AreaSolver,
    AreaSolverSettings, Cavitation,
};
use cimt::lubrication::area_thermal::solve_thermal_area;
use cimt::lubrication::area_transient::{
    AreaWindow, AreaWindowResult, MovingMap, MovingMaps, amplitude_ramp, solve_area_window,
};
use cimt::lubrication::film_formulas::{hamrock_dowson_point_central, hamrock_dowson_point_min};
use cimt::lubrication::thermal::ThermalSettings;
use cimt::lubrication::transient::{Spread, StepSummary};
use cimt::lubrication::{CouetteScheme, LimitingShear, Rheology};
use cimt::problem::Problem;
use cimt::texture::{Surface, TextureSpec};

use super::ehl::{
    Conditions, EhlArgs, LoadSource, conditions, finite, iso_numbers, result_warnings,
};
use super::{RunFailed, UsageError};

/// Default point-contact grid nodes in x (and y unless `--ny`).
const POINT_NODES: usize = 129;

/// Half-extent of the point-contact domain in y, Hertz radii.
const POINT_Y_HALF: f64 = 3.0;

/// Strip width of a smooth strip, m (any width is exact; [`StripTehl`]'s choice).
const SMOOTH_STRIP_WIDTH: f64 = 1e-4;

/// How the composite texture on the solver grid is obtained.
enum TextureSource {
    /// Smooth (no texture or `--smooth`).
    Smooth,
    /// The coupled strip model's flank map (gear problems).
    FlankMap(Box<StripTehl>),
    /// The flanks' maps generated on the solver grid (point contact, line `[contact]` strip).
    Grid,
}

/// One area case: conditions, grid, texture, thermal settings and the reporting context.
struct AreaCase {
    contact: AreaContact,
    settings: AreaSolverSettings,
    texture: TextureSource,
    thermal: Option<ThermalSettings>,
    /// LOA position, m (gear problems).
    s: Option<f64>,
    source: LoadSource,
    /// Multiplies the per-length integrals: the face width of a gear strip, else 1.
    width_factor: f64,
    model: &'static str,
    strip_width: Option<f64>,
}

/// The JSON result of `cimt ehl` with the strip or point model (the line model's keys plus
/// the grid and Krylov counts).
#[derive(Debug, Serialize)]
struct AreaOutput {
    converged: bool,
    /// Newton iterations on the finest grid.
    iterations: usize,
    /// Newton iterations on the coarser grids of the grid sequencing.
    coarse_iterations: usize,
    /// GMRES products over all Newton steps of the last solve.
    krylov_iterations: usize,
    /// The GMRES preconditioner of the last solve's last Newton step: "multigrid", or
    /// "sparse_lu" (grids under 65 lines in y, 66 periodic, or after a fallback when GMRES
    /// did not converge with the multigrid cycle).
    preconditioner: AreaPreconditioner,
    /// Cavitation model: "reynolds" (p >= 0) or "mass-conserving" (JFO).
    cavitation: Cavitation,
    /// Smallest film fraction theta over the grid (1 under the Reynolds condition; below 1
    /// where a JFO film is ruptured).
    film_fraction_min: f64,
    /// Central film thickness (strip: mean over y at x = 0), m.
    h_central: f64,
    /// Minimum film thickness, m.
    h_min: f64,
    /// Position (x, y) of the minimum film, m.
    min_film_at: [f64; 2],
    /// Peak pressure, Pa.
    p_max: f64,
    /// Load: N (point) or N/m (strip).
    load: f64,
    load_source: LoadSource,
    /// Friction force (tooth pair N, point contact N, line `[contact]` strip N/m).
    friction: f64,
    mu: f64,
    /// Viscous damping C_m (N s/m; line `[contact]` strip N s/m^2).
    #[serde(rename = "C_m")]
    c_m: f64,
    #[serde(rename = "F_s")]
    f_s: f64,
    #[serde(rename = "F_r")]
    f_r: f64,
    contact_load_ratio: f64,
    texture_ramp_steps: Option<usize>,
    thermal_iterations: Option<usize>,
    /// Fixed-point residual of the thermal coupling, K (as in the line output).
    thermal_last_change: Option<f64>,
    /// Maximum surface flash temperature rise, K (null when isothermal).
    flash_temperature_max: Option<f64>,
    /// Maximum contact temperature, K (null when isothermal).
    max_contact_temperature: Option<f64>,
    scuffing_safety: Option<f64>,
    iso_flash_temperature: Option<f64>,
    iso_contact_temperature_max: Option<f64>,
    iso_scuffing_safety: Option<f64>,
    /// Hamrock–Dowson (1977) central and minimum film of a smooth point contact, m (null for
    /// the strip).
    hamrock_dowson_central: Option<f64>,
    hamrock_dowson_min: Option<f64>,
    seconds: f64,
    s: Option<f64>,
    /// Reduced radius in x, m.
    radius: f64,
    u1: f64,
    u2: f64,
    e_reduced: f64,
    /// Hertz half-width (strip) or contact radius (point), m.
    hertz_half_width: f64,
    hertz_pressure: f64,
    nodes_x: usize,
    nodes_y: usize,
    /// Strip width (y period), m (null for a point contact).
    strip_width: Option<f64>,
    model: &'static str,
    rheology: &'static str,
    limiting_shear: LimitingShear,
    thermal: bool,
    texture: &'static str,
    texture_motion: &'static str,
    /// The time window of `--transient` (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    window: Option<AreaWindowOut>,
    warnings: Vec<String>,
}

/// One statistic of the main outputs over the `--transient` window (units as in
/// [`AreaOutput`]; forces of a gear strip for the whole tooth pair).
#[derive(Debug, Clone, Serialize)]
struct AreaStat {
    h_central: f64,
    h_min: f64,
    p_max: f64,
    friction: f64,
    mu: f64,
    #[serde(rename = "C_m")]
    c_m: f64,
    #[serde(rename = "F_s")]
    f_s: f64,
    #[serde(rename = "F_r")]
    f_r: f64,
    contact_load_ratio: f64,
}

impl AreaStat {
    /// The outputs of one solution, integrals times `w`.
    fn of_solution(sol: &AreaSolution, w: f64) -> Self {
        AreaStat {
            h_central: sol.central_film,
            h_min: sol.min_film,
            p_max: sol.peak_pressure,
            friction: sol.friction_force * w,
            mu: sol.friction_coefficient,
            c_m: sol.damping * w,
            f_s: sol.sliding_friction * w,
            f_r: sol.rolling_friction * w,
            contact_load_ratio: sol.contact_load_ratio,
        }
    }
}

/// The `--transient` window in the JSON.
#[derive(Debug, Clone, Serialize)]
struct AreaWindowOut {
    /// Time steps in the window.
    steps: usize,
    /// Window duration, s.
    duration: f64,
    /// Time step, s.
    dt: f64,
    /// Every step converged.
    converged_all: bool,
    /// Max relative discrete mass-balance error of a step.
    mass_balance_error: f64,
    mean: AreaStat,
    min: AreaStat,
    max: AreaStat,
    std: AreaStat,
}

impl AreaWindowOut {
    fn of(r: &AreaWindowResult, dt: f64, w: f64) -> Self {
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
            converged_all: r.converged_all,
            mass_balance_error: r.mass_balance_error,
            mean: stat(|s| s.mean),
            min: stat(|s| s.min),
            max: stat(|s| s.max),
            std: stat(|s| s.std),
        }
    }
}

fn rheology(args: &EhlArgs, problem: &Problem) -> Rheology {
    if args.newtonian || problem.solver.newtonian {
        Rheology::Newtonian
    } else {
        Rheology::ReeEyring
    }
}

fn couette(textured: bool) -> CouetteScheme {
    if textured {
        CouetteScheme::FirstOrder
    } else {
        CouetteScheme::SecondOrder
    }
}

fn thermal_settings(problem: &Problem) -> ThermalSettings {
    let solids = problem.solid_thermal();
    ThermalSettings {
        solid1: solids[0],
        solid2: solids[1],
        max_iterations: THERMAL_MAX_ITERATIONS,
        relaxation: THERMAL_RELAXATION,
        tolerance: THERMAL_TOLERANCE,
        ..ThermalSettings::default()
    }
}

/// Thermal coupling on: not `--isothermal`, `[solver] isothermal` or `--transient` (the time
/// window is isothermal).
fn is_thermal(args: &EhlArgs, problem: &Problem) -> bool {
    !(args.isothermal || problem.solver.isothermal || args.transient)
}

fn is_textured(args: &EhlArgs, problem: &Problem) -> bool {
    !args.smooth && problem.texture.spec != TextureSpec::Smooth
}

/// Runs `cimt ehl` on a `[contact] kind = "point"` problem.
pub fn run_point(args: &EhlArgs, problem: Problem, started: Instant) -> anyhow::Result<()> {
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
    let textured = is_textured(args, &problem);
    let nx = args.nx.unwrap_or(POINT_NODES);
    let settings = AreaSolverSettings {
        nx,
        ny: args.ny.unwrap_or(nx),
        x_start: -problem.solver.domain_inlet,
        x_end: problem.solver.domain_outlet,
        y_half: POINT_Y_HALF,
        rheology: rheology(args, &problem),
        couette: couette(textured),
        cavitation: problem.solver.cavitation,
        max_iterations: args.max_iterations.unwrap_or(60),
        ..AreaSolverSettings::default()
    };
    let case = AreaCase {
        contact,
        settings,
        texture: if textured {
            TextureSource::Grid
        } else {
            TextureSource::Smooth
        },
        thermal: is_thermal(args, &problem).then(|| thermal_settings(&problem)),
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
    solve_and_report(args, &problem, case, started)
}

/// Runs `cimt ehl --model strip` at a gear position or on a line `[contact]`.
pub fn run_strip(args: &EhlArgs, mut problem: Problem, started: Instant) -> anyhow::Result<()> {
    if let Some(ny) = args.ny {
        problem.solver.ny = ny;
    }
    let nx = args.nx.unwrap_or(problem.solver.nx);
    let lub = problem.lubricant.lubricant_model()?;
    let Conditions {
        contact: line,
        s,
        source,
        ..
    } = conditions(&problem, args, lub)?;
    line.validate()?;
    let textured = is_textured(args, &problem);
    let mut options = LineTehlOptions::of(&problem);
    options.nodes = nx;
    options.smooth = args.smooth;
    options.isothermal = !is_thermal(args, &problem);
    options.newtonian = rheology(args, &problem) == Rheology::Newtonian;
    options.seed = args.seed;
    // The settings StripTehl uses at every position (checked here so that a bad grid names
    // its flag before the flank map is built).
    let settings = AreaSolverSettings {
        nx,
        ny: problem.solver.ny,
        x_start: -problem.solver.domain_inlet,
        x_end: problem.solver.domain_outlet,
        rheology: rheology(args, &problem),
        couette: couette(textured),
        cavitation: problem.solver.cavitation,
        max_iterations: args.max_iterations.unwrap_or(60),
        ..AreaSolverSettings::default()
    };
    let probe = AreaGeometry::Strip {
        radius: line.radius,
        width: 1.0,
    };
    settings.validate(&probe).map_err(super::as_flag_error)?;
    let (width, texture, thermal) = if s.is_some() || !textured {
        let strip = StripTehl::new(&problem, options)?;
        let width = strip.width();
        let thermal = strip.thermal();
        let texture = if strip.textured() {
            TextureSource::FlankMap(Box::new(strip))
        } else {
            TextureSource::Smooth
        };
        (width, texture, thermal)
    } else {
        let period = strip_period(&problem.texture.spec).ok_or_else(|| {
            UsageError(format!(
                "invalid texture.pattern = {}: the strip model needs a pattern with a y period \
                 (profiles, grooves, dimples); use --model line or --smooth",
                problem.texture.spec.name()
            ))
        })?;
        let width = period * problem.solver.strip_periods.max(1) as f64;
        (width, TextureSource::Grid, thermal_settings(&problem))
    };
    let width = if textured { width } else { SMOOTH_STRIP_WIDTH };
    let case = AreaCase {
        contact: AreaContact::strip(&line, width),
        settings,
        texture,
        thermal: is_thermal(args, &problem).then_some(thermal),
        s,
        width_factor: source.face_width.unwrap_or(1.0),
        source,
        model: "strip",
        strip_width: Some(width),
    };
    solve_and_report(args, &problem, case, started)
}

/// Composite texture `delta = -(sum of the textured flanks' heights)` (m) generated on the
/// solver grid of `x` (m) by `y` (m) nodes, row-major `(ny, nx)`.
fn grid_texture(problem: &Problem, x: &[f64], y: &[f64], seed: u64) -> anyhow::Result<Vec<f64>> {
    let (nx, ny) = (x.len(), y.len());
    let (dx, dy) = (x[1] - x[0], y[1] - y[0]);
    let (p, g) = problem.textured_flanks();
    let mut delta = vec![0.0; nx * ny];
    for (on, sd) in [(p, seed), (g, seed.wrapping_add(1))] {
        if on {
            let surf = problem.texture.spec.generate(nx, ny, dx, dy, sd)?;
            for (d, z) in delta.iter_mut().zip(&surf.heights) {
                *d -= z;
            }
        }
    }
    Ok(delta)
}

/// A solved case: the solution reported and how it was reached.
struct Solved {
    sol: AreaSolution,
    ramp_steps: Option<usize>,
    ramp_ok: bool,
    surface_rise: Option<Vec<f64>>,
    t_max: Option<f64>,
    /// Thermal coupling iterations and last change, K.
    thermal_info: Option<(usize, f64)>,
    converged: bool,
    textured: bool,
}

/// The steady solve: the stationary composite texture reached by continuation in its
/// amplitude from the smooth solution (isothermal, as StripTehl does), then the thermal
/// coupling unless isothermal.
fn steady(
    args: &EhlArgs,
    problem: &Problem,
    case: &AreaCase,
    solver: &mut AreaSolver,
    x: &[f64],
    y: &[f64],
) -> anyhow::Result<Solved> {
    let texture = match &case.texture {
        TextureSource::Smooth => Vec::new(),
        TextureSource::FlankMap(strip) => strip.composite_texture(x),
        TextureSource::Grid => grid_texture(problem, x, y, args.seed)?,
    };
    let textured = !texture.is_empty();
    let ap = AreaProblem {
        texture,
        ..AreaProblem::smooth(case.contact.clone())
    };
    let (ramped, ramp_steps) = if textured {
        let (sol, steps) = amplitude_ramp(solver, &ap)?;
        (Some(sol), Some(steps))
    } else {
        (None, None)
    };
    let ramp_ok = ramped.as_ref().is_none_or(|s| s.converged());
    let (sol, surface_rise, t_max, thermal_info, converged) = match &case.thermal {
        Some(ts) => {
            let start = ramped.as_ref().filter(|s| s.converged());
            let t = solve_thermal_area(solver, &ap, ts, start)?;
            let info = Some((t.iterations, t.last_change));
            (
                t.area,
                Some(t.surface_temperature_rise),
                Some(t.max_contact_temperature),
                info,
                t.converged,
            )
        }
        None => {
            let sol = match ramped.filter(|s| s.converged()) {
                Some(s) => s,
                None => solver.solve(&ap, None)?,
            };
            let ok = sol.converged();
            (sol, None, None, None, ok)
        }
    };
    Ok(Solved {
        sol,
        ramp_steps,
        ramp_ok,
        surface_rise,
        t_max,
        thermal_info,
        converged,
        textured,
    })
}

/// The `--transient` window (isothermal): each textured flank's map moves with its own
/// surface speed, implicit Euler with one grid cell per step at the entrainment speed, over
/// the time the slowest textured flank needs to pass one profile period (a flank at rest is
/// floored at 1e-3 u_e), or one domain transit at u_e for dimples, other patterns and smooth
/// pairs, from the steady solution at t = 0 (no warm-up). Returns the window and its step, s.
fn transient_window(
    args: &EhlArgs,
    problem: &Problem,
    case: &AreaCase,
    solver: &mut AreaSolver,
    x: &[f64],
    y: &[f64],
) -> anyhow::Result<(AreaWindowResult, f64)> {
    let c = &case.contact;
    let ue = c.entrainment_speed();
    let textured = !matches!(case.texture, TextureSource::Smooth);
    let (p_on, g_on) = problem.textured_flanks();
    let pass = |len: f64, u: f64| len / u.abs().max(1e-3 * ue);
    let duration = match problem.texture.spec.profile_period().filter(|_| textured) {
        Some(l) => [(p_on, c.u1), (g_on, c.u2)]
            .iter()
            .filter(|f| f.0)
            .map(|f| pass(l, f.1))
            .fold(0.0, f64::max),
        None => pass(x[x.len() - 1] - x[0], ue),
    };
    let dt = (x[1] - x[0]) / ue;
    let steps = ((duration / dt - 1e-9).ceil() as usize).max(1);
    let maps = if textured {
        moving_maps(problem, c, x, y, steps as f64 * dt, args.seed)?
    } else {
        MovingMaps(Vec::new())
    };
    let window = AreaWindow {
        dt,
        steps,
        warmup_steps: 0,
    };
    let r = solve_area_window(solver, c, &maps, &window, |_, _, _| {})?;
    Ok((r, dt))
}

/// The textured flanks (pinion `seed` at u1, gear `seed + 1` at u2) as height maps moving in
/// +x for `duration` s: generated on the solver's spacing over the flank coordinates that
/// pass the domain of `x` (m) in that time and the rows of `y` (m), stored rotated so that the
/// periodic seam of [`MovingMap`] stays outside the range the window samples.
fn moving_maps(
    problem: &Problem,
    c: &AreaContact,
    x: &[f64],
    y: &[f64],
    duration: f64,
    seed: u64,
) -> anyhow::Result<MovingMaps> {
    let (dx, dy) = (x[1] - x[0], y[1] - y[0]);
    let ny = y.len();
    let (x0, x1) = (x[0], x[x.len() - 1]);
    let j0 = (y[0] / dy).round() as i64;
    let (p, g) = problem.textured_flanks();
    let mut maps = Vec::new();
    for (on, sd, u) in [(p, seed, c.u1), (g, seed.wrapping_add(1), c.u2)] {
        if !on {
            continue;
        }
        let lo = x0 - (u * duration).max(0.0);
        let hi = x1 - (u * duration).min(0.0);
        let i0 = (lo / dx).floor() as i64 - 2;
        let len = ((hi - lo) / dx).ceil() as usize + 5;
        let surf = problem.texture.spec.generate(len, ny, dx, dy, sd)?;
        let mut heights = vec![0.0; len * ny];
        for k in 0..ny {
            let row = (k as i64 + j0).rem_euclid(ny as i64) as usize;
            for m in 0..len {
                let col = (m as i64 + i0).rem_euclid(len as i64) as usize;
                heights[row * len + col] = surf.heights[k * len + m];
            }
        }
        let map = MovingMap {
            heights,
            nx: len,
            ny,
            dx,
            dy,
            speed: u,
        };
        map.validate()?;
        maps.push(map);
    }
    Ok(MovingMaps(maps))
}

fn solve_and_report(
    args: &EhlArgs,
    problem: &Problem,
    case: AreaCase,
    started: Instant,
) -> anyhow::Result<()> {
    case.settings
        .validate(&case.contact.geometry)
        .map_err(super::as_flag_error)?;
    let mut solver = AreaSolver::new(&case.contact, &case.settings)?;
    let (x, y) = (solver.x(), solver.y());
    let w = case.width_factor;
    let (solved, window) = if args.transient {
        let (r, dt) = transient_window(args, problem, &case, &mut solver, &x, &y)?;
        let textured = !matches!(case.texture, TextureSource::Smooth);
        let out = AreaWindowOut::of(&r, dt, w);
        let solved = Solved {
            converged: r.converged_all,
            ramp_ok: r.initial.converged(),
            ramp_steps: textured.then_some(r.ramp_steps),
            sol: r.last,
            surface_rise: None,
            t_max: None,
            thermal_info: None,
            textured,
        };
        (solved, Some(out))
    } else {
        (steady(args, problem, &case, &mut solver, &x, &y)?, None)
    };
    let Solved {
        sol,
        ramp_steps,
        ramp_ok,
        surface_rise,
        t_max,
        thermal_info,
        converged,
        textured,
    } = solved;
    let converged = converged && ramp_ok;
    let c = &case.contact;
    let t_in = c.temperature;
    let flash = surface_rise
        .as_ref()
        .map(|r| r.iter().cloned().fold(0.0, f64::max));
    let scuffing =
        t_max.and_then(|t| finite((problem.lubricant.scuffing_temperature - t_in) / (t - t_in)));
    let mut iso_warning = None;
    let iso = match case.s {
        Some(s) => match iso_numbers(problem, s) {
            Ok(n) => Some(n),
            Err(e) => {
                iso_warning = Some(format!("no ISO/TS 6336-20 rating: {e}"));
                None
            }
        },
        None => None,
    };
    let hd = c.point_film_inputs().filter(|_| !textured).map(|i| {
        (
            hamrock_dowson_point_central(&i),
            hamrock_dowson_point_min(&i),
        )
    });
    // Headline outputs: the window means with --transient, else the single solve.
    let head = match &window {
        Some(win) => win.mean.clone(),
        None => AreaStat::of_solution(&sol, w),
    };
    // With --transient, the thinnest film of the window.
    let h_min_worst = window.as_ref().map_or(head.h_min, |win| win.min.h_min);
    let mut out = AreaOutput {
        converged,
        iterations: sol.iterations,
        coarse_iterations: sol.coarse_iterations,
        krylov_iterations: sol.krylov_iterations,
        preconditioner: sol.preconditioner,
        cavitation: sol.cavitation,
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
        texture_ramp_steps: ramp_steps,
        thermal_iterations: thermal_info.map(|t| t.0),
        thermal_last_change: thermal_info.map(|t| t.1),
        flash_temperature_max: flash,
        max_contact_temperature: t_max,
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
        nodes_x: x.len(),
        nodes_y: y.len(),
        strip_width: case.strip_width,
        model: case.model,
        rheology: match case.settings.rheology {
            Rheology::Newtonian => "newtonian",
            _ => "ree_eyring",
        },
        limiting_shear: c.lubricant.limiting_shear,
        thermal: case.thermal.is_some(),
        texture: if textured { "on" } else { "smooth" },
        texture_motion: if args.transient {
            "moving"
        } else {
            "stationary"
        },
        window,
        warnings: result_warnings(h_min_worst, head.c_m, c.u1, c.u2),
    };
    out.warnings.extend(iso_warning);
    for w in &out.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(dir) = &args.fields {
        write_area_fields(dir, &sol, surface_rise.as_deref())?;
    }
    if args.json {
        println!("{}", serde_json::to_string(&out)?);
    } else {
        eprintln!(
            "{} ({} model, {} x {} nodes): h_c {:.4e} m, h_min {:.4e} m, p_max {:.4e} Pa, \
             mu {:.4}, C_m {:.4e}, load {:.4e} {}",
            if converged {
                "converged"
            } else {
                "NOT converged"
            },
            out.model,
            out.nodes_x,
            out.nodes_y,
            out.h_central,
            out.h_min,
            out.p_max,
            out.mu,
            out.c_m,
            out.load,
            if out.model == "point" { "N" } else { "N/m" }
        );
    }
    if !converged {
        let msg = if let Some(win) = out.window.as_ref().filter(|w| !w.converged_all) {
            format!(
                "the transient window did not converge ({} of the planned steps converged{})",
                win.steps,
                if ramp_ok {
                    ""
                } else {
                    "; the steady start did not converge"
                }
            )
        } else if !ramp_ok {
            "the texture-amplitude continuation did not reach the full texture".to_string()
        } else if sol.converged() {
            let (it, change) = thermal_info.unwrap_or((0, f64::NAN));
            format!(
                "the thermal coupling did not converge ({it} iterations, last temperature \
                 change {change:.3} K)"
            )
        } else {
            format!(
                "the EHL solve did not converge ({:?} after {} iterations, residual {:.2e})",
                sol.status, sol.iterations, sol.residual
            )
        };
        return Err(RunFailed(msg).into());
    }
    Ok(())
}

/// Writes DIR/pressure.npy, film.npy (and temperature_rise.npy when thermal,
/// film_fraction.npy under JFO cavitation), float64 `(ny, nx)` in Pa, m, K and 1; fields.csv of the grid row nearest the middle of the y range
/// (the point contact's centre line y = 0); pressure and film plots of that row (svg, png);
/// film_map.png, a heat map of the film thickness.
fn write_area_fields(dir: &Path, sol: &AreaSolution, rise: Option<&[f64]>) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)
        .map_err(|e| UsageError(format!("cannot create --fields {}: {e}", dir.display())))?;
    let (nx, ny) = (sol.x.len(), sol.y.len());
    let mut maps = vec![("pressure", &sol.pressure[..]), ("film", &sol.film[..])];
    if let Some(r) = rise {
        maps.push(("temperature_rise", r));
    }
    if sol.cavitation == Cavitation::MassConserving {
        maps.push(("film_fraction", &sol.film_fraction[..]));
    }
    for (name, v) in maps {
        let path = dir.join(format!("{name}.npy"));
        let a = Array2::from_shape_vec((ny, nx), v.to_vec())?;
        ndarray_npy::write_npy(&path, &a).with_context(|| format!("writing {}", path.display()))?;
    }
    let j = sol.row_near(0.5 * (sol.y[0] + sol.y[ny - 1]));
    let at = |v: &[f64], i: usize| v[j * nx + i];
    let rows: Vec<Vec<f64>> = (0..nx)
        .map(|i| {
            vec![
                sol.x[i],
                at(&sol.pressure, i),
                at(&sol.film, i),
                at(&sol.shear_stress, i),
                rise.map_or(0.0, |r| at(r, i)),
            ]
        })
        .collect();
    let path = dir.join("fields.csv");
    cimt::io::table::write_table_csv(
        &path,
        &["x", "pressure", "film", "shear_stress", "temperature_rise"],
        &rows,
    )
    .with_context(|| format!("writing {}", path.display()))?;
    let (p, h) = sol.row(j);
    let um: Vec<f64> = sol.x.iter().map(|x| x * 1e6).collect();
    let y_um = sol.y[j] * 1e6;
    let pressure = LinePlot::new(
        format!("EHL pressure at y = {y_um:.1} µm"),
        "x (µm)",
        "pressure (GPa)",
        um.clone(),
    )
    .with_series("p", p.iter().map(|p| p * 1e-9).collect());
    let film = LinePlot::new(
        format!("EHL film thickness at y = {y_um:.1} µm"),
        "x (µm)",
        "film (µm)",
        um,
    )
    .with_series("h", h.iter().map(|h| h * 1e6).collect());
    for (name, plot) in [("pressure", pressure), ("film", film)] {
        cimt::io::plot::line_plot_svg(&dir.join(format!("{name}.svg")), &plot)?;
        cimt::io::plot::line_plot_png(&dir.join(format!("{name}.png")), &plot)?;
    }
    let surface = Surface::new(
        nx,
        ny,
        sol.x[1] - sol.x[0],
        sol.y[1] - sol.y[0],
        sol.film.clone(),
    )?;
    cimt::io::plot::heatmap_png(
        &dir.join("film_map.png"),
        &surface,
        "EHL film thickness h(x, y)",
    )?;
    Ok(())
}
