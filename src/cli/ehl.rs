//! `cimt ehl`: one lubricated contact, at a point of a gear pair's path of contact or the
//! problem's explicit `[contact]`, thermal unless `--isothermal`, Ree–Eyring unless
//! `--newtonian`: a line contact by the Newton line-contact EHL solver (here), the strip
//! model (`--model strip`) and the point contact (`[contact] kind = "point"`) by the area
//! (x, y) solver ([`super::ehl_area`]).

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use serde::Serialize;

use cimt::coupled::{THERMAL_MAX_ITERATIONS, THERMAL_RELAXATION};
use cimt::gear::GearPair;
use cimt::io::plot::LinePlot;
use cimt::lubrication::area::Cavitation;
use cimt::lubrication::iso_scuffing::{
    IsoScuffingInput, iso_flash_temperature, iso_scuffing_rating, thermal_contact_coefficient,
};
use cimt::lubrication::line::{self, LineContact, LineProblem, LineSolution, LineSolverSettings};
use cimt::lubrication::thermal::{SolidThermal, ThermalSettings, solve_thermal_line_with};
use cimt::lubrication::transient::{
    self, MovingTexture, Spread, WindowResult, WindowSettings, amplitude_ramp,
};
use cimt::lubrication::{CouetteScheme, FftLineDeformation, LimitingShear, Lubricant, Rheology};
use cimt::problem::{ContactKind, Model, Problem};
use cimt::texture::TextureSpec;

use super::{RunFailed, UsageError};

/// The choices `cimt ehl --help` states after the options.
const AFTER_HELP: &str = "\
Load (\"load\" in the JSON, N/m): the static tooth load T / r_b1 shared equally by the tooth \
pairs in contact in the static sense (2 in A-B and D-E, 1 in B-D), per unit face width \
(\"load_source\" in the JSON). Friction, F_s, F_r (N) and C_m (N s/m) are for the whole tooth \
pair (per unit length for a [contact] problem).
Textures: the flanks' profiles (texture.flanks; pinion seed --seed, gear --seed + 1) are \
superposed into one stationary composite profile (\"texture_motion\": \"stationary\"). With \
--transient each flank's texture moves at its own surface speed (\"texture_motion\": \"moving\"): \
isothermal implicit-Euler time marching, one grid cell per step at the entrainment speed, over \
one texture period passing the contact, from the steady solution at t = 0 (no warm-up: the \
start transient is inside the window); the headline outputs are the window means and \
\"window\" holds the steps, duration, mean, min, max, std. Textured contacts are solved by \
continuation in the texture amplitude; they need about 50 nodes per texture wavelength.
ISO/TS 6336-20 (gear problems; null for a [contact]): \"iso_flash_temperature\" at the same \
position (Blok's method as the standard states it, its mu_m and load sharing 1/3..2/3 in A-B and \
D-E, 1 in B-D), \"iso_contact_temperature_max\" along the path (K) and \"iso_scuffing_safety\"; \
oil temperature = [lubricant] temperature, all load factors and X_L, X_R, X_S, X_J = 1.
Strip model (--model strip or [solver] model = \"strip\"; gear position or line [contact]): \
the area (x, y) solver on --nx by --ny nodes ([solver] nx, ny), periodic in y over \
[solver] strip_periods y periods of the pattern (1e-4 m when smooth), the flanks' map fixed \
in flank coordinates and the thermal settings of cimt simulate's strip model, so a gear \
position gives what the coupled loop computes there; per-width results times the face width \
as for the line model.
Point contact ([contact] kind = \"point\", ball of radius R on a flat: R_x = R_y = R, load N): \
--nx by --ny nodes (default 129 by nx; [solver] nx, ny are not used: the point contact wants \
a square-ish grid), x in [-domain_inlet, domain_outlet] and |y| <= 3 Hertz radii; textures \
generated on that grid per texture.flanks as one stationary composite; results per contact \
(N, N s/m), with the Hamrock-Dowson films of the smooth contact beside them. \
Strip and point JSON add \"model\", \"nodes_x\", \"nodes_y\", \"krylov_iterations\"; --fields \
writes pressure.npy and film.npy (float64, shape (ny, nx), Pa and m; temperature_rise.npy \
when thermal), fields.csv and the pressure/film plots of the grid row at the middle of the y \
range, and film_map.png. Newton limit 60 per grid level; [solver] newtonian = true \
selects the Newtonian film like --newtonian (all models). [solver] cavitation = \
\"mass-conserving\" (strip and point only) replaces the Reynolds condition p >= 0 by JFO: a \
film fraction theta carries the ruptured film (\"cavitation\", \"film_fraction_min\" in the \
JSON, film_fraction.npy with --fields). --transient \
with them: each textured flank's map (generated on the solver grid, rows periodic in y for \
the strip) moves at its own surface speed, isothermal implicit Euler, one cell per step at \
the entrainment speed, over the window of the line model (one profile period passing, else \
one domain transit), from the steady solution at t = 0; \"window\" as for the line model.
Exit status: 0 converged, 1 not converged (JSON still printed) or not implemented, 2 bad input.";

/// Arguments of `cimt ehl`.
///
/// Load of a gear position ("load" in the JSON, N/m): the static tooth load T / r_b1 (pinion
/// torque over its base radius) shared equally by the tooth pairs in contact in the static
/// sense (2 in the double-contact zones A–B and D–E, 1 in B–D), divided by the face width.
/// Friction, F_s, F_r and C_m are reported for the whole tooth pair (per-width values times the
/// face width; per unit length for a `[contact]` problem).
///
/// Textures: both flanks' profiles (per `texture.flanks`, seed `--seed` for the pinion and
/// `--seed + 1` for the gear) are generated on the solver grid and superposed into one
/// stationary composite profile ("texture_motion": "stationary" in the JSON); with
/// `--transient` each flank's texture moves at its own speed and the outputs are means over a
/// time window ([`transient::solve_window`], isothermal). A
/// textured contact is solved by continuation in the texture amplitude from the smooth
/// solution (isothermal), which then starts the thermal coupling. At the pitch point (S = 0)
/// the surface speeds are set to the entrainment speed (pure rolling).
///
/// Solver: the Newton line solver with the contact engine's DC-FFT deformation, on `nx` nodes
/// over [-domain_inlet, domain_outlet] Hertz half-widths, its default Newton tolerance (1e-9 on
/// P = p/p_H) and iteration limit (80); thermal coupling relaxation 0.3, at most 60 iterations.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true, after_help = AFTER_HELP)]
pub struct EhlArgs {
    /// Problem file (TOML).
    pub problem: PathBuf,
    /// Position on the path of contact: A, B, C, D, E or a number S (m from the pitch point,
    /// within [s_A, s_E]). Ignored (optional) for a problem with a `[contact]` section.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::at)]
    pub at: Option<String>,
    /// TEHL model: line or strip (x and y, periodic in y); point for a `[contact]` kind =
    /// "point" (its only model). Default: `[solver] model` (point for a point contact).
    #[arg(long)]
    pub model: Option<String>,
    /// Textures off (smooth flanks).
    #[arg(long)]
    pub smooth: bool,
    /// Thermal model off (no flash temperature fed back into the viscosity).
    #[arg(long)]
    pub isothermal: bool,
    /// Newtonian film (no Ree–Eyring shear thinning).
    #[arg(long)]
    pub newtonian: bool,
    /// Grid nodes along x (overrides `[solver] nx`; point contact: default 129).
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::solver_nx)]
    pub nx: Option<usize>,
    /// Grid nodes along y of the strip (overrides `[solver] ny`; at least 4) or the point
    /// contact (default: the point contact's nx; at least 16). Unused by the line model.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::solver_ny)]
    pub ny: Option<usize>,
    /// Newton iteration limit per grid level of each EHL solve (default 80; strip and point
    /// models 60).
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::newton_max_iterations)]
    pub max_iterations: Option<usize>,
    /// Seed of random textures (pinion flank; the gear flank uses seed + 1).
    #[arg(long, default_value_t = 1, allow_hyphen_values = true, value_parser = super::flags::seed)]
    pub seed: u64,
    /// Write DIR/fields.csv and pressure/film plots (svg, png) into DIR (created if missing).
    #[arg(long)]
    pub fields: Option<PathBuf>,
    /// Print the result as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
    /// Moving textures: each flank's texture moves with its own surface speed and the
    /// squeeze term is time-marched (implicit Euler, one cell per step at the entrainment
    /// speed) over a window of one texture period passing the contact (the slowest flank's
    /// L/|u|; one domain transit for dimples or a smooth pair). Isothermal. The headline
    /// outputs become the window means; "window" holds the steps, duration, mean, min, max.
    #[arg(long)]
    pub transient: bool,
}

/// How the contact load was obtained.
#[derive(Debug, Clone, Serialize)]
pub(super) struct LoadSource {
    /// Description of the rule.
    pub(super) rule: &'static str,
    /// Tooth pairs sharing the static tooth load (null for a `[contact]`).
    pub(super) pairs_in_contact: Option<usize>,
    /// Static tooth load T / r_b1, N (null for a `[contact]`).
    pub(super) tooth_load: Option<f64>,
    /// Face width, m (null for a `[contact]`: results per unit length).
    pub(super) face_width: Option<f64>,
}

/// The JSON result of `cimt ehl`.
#[derive(Debug, Serialize)]
struct EhlOutput {
    converged: bool,
    iterations: usize,
    /// Central film thickness, m.
    h_central: f64,
    /// Minimum film thickness, m.
    h_min: f64,
    /// Peak pressure, Pa.
    p_max: f64,
    /// Load per unit face width w', N/m.
    load: f64,
    load_source: LoadSource,
    /// Friction force of the tooth pair (or per unit length), N (N/m), signed with u1 - u2.
    friction: f64,
    /// Friction coefficient.
    mu: f64,
    /// Viscous damping C_m, N s/m (per unit length: N s/m^2).
    #[serde(rename = "C_m")]
    c_m: f64,
    /// Sliding friction F_s, N (N/m).
    #[serde(rename = "F_s")]
    f_s: f64,
    /// Rolling friction F_r, N (N/m).
    #[serde(rename = "F_r")]
    f_r: f64,
    contact_load_ratio: f64,
    /// Converged steps of the texture-amplitude continuation (null when smooth).
    texture_ramp_steps: Option<usize>,
    /// Thermal coupling iterations (null when isothermal).
    thermal_iterations: Option<usize>,
    /// Fixed-point residual of the thermal coupling, K: the max difference between the
    /// temperature rise the last solve used and the rise its frictional heat implies (null:
    /// isothermal).
    thermal_last_change: Option<f64>,
    /// Maximum surface flash temperature rise, K (null when isothermal).
    flash_temperature_max: Option<f64>,
    /// Maximum contact temperature, K (null when isothermal).
    max_contact_temperature: Option<f64>,
    /// (T_scuffing - T_inlet) / (T_max contact - T_inlet) (null when isothermal, or when there
    /// is no temperature rise: pure rolling, infinite safety).
    scuffing_safety: Option<f64>,
    /// ISO/TS 6336-20 flash temperature (Blok, the standard's mu_m, load sharing X_Gamma) at
    /// the same position, K (null for a `[contact]` problem).
    iso_flash_temperature: Option<f64>,
    /// ISO/TS 6336-20 maximum contact temperature theta_B,max = theta_M + theta_fl,max along
    /// the path, K (null for a `[contact]` problem).
    iso_contact_temperature_max: Option<f64>,
    /// ISO/TS 6336-20 scuffing safety S_B = (theta_S - theta_oil) / (theta_B,max - theta_oil)
    /// (null for a `[contact]` problem).
    iso_scuffing_safety: Option<f64>,
    seconds: f64,
    /// LOA position, m from the pitch point (null for a `[contact]`).
    s: Option<f64>,
    radius: f64,
    u1: f64,
    u2: f64,
    e_reduced: f64,
    hertz_half_width: f64,
    hertz_pressure: f64,
    nodes: usize,
    model: &'static str,
    rheology: &'static str,
    limiting_shear: LimitingShear,
    thermal: bool,
    texture: &'static str,
    texture_motion: &'static str,
    /// The time window of `--transient` (absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    window: Option<WindowOut>,
    /// Plain-language warnings about results that should not be trusted (also on stderr).
    warnings: Vec<String>,
}

/// The main outputs of the `--transient` window, one statistic (units as in [`EhlOutput`]).
#[derive(Debug, Clone, Serialize)]
struct WindowStat {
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

/// The `--transient` window in the JSON.
#[derive(Debug, Clone, Serialize)]
struct WindowOut {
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
    mean: WindowStat,
    min: WindowStat,
    max: WindowStat,
    std: WindowStat,
}

impl WindowOut {
    fn of(r: &WindowResult, width: f64) -> Self {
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
            converged_all: r.converged_all,
            mass_balance_error: r.mass_balance_error,
            mean: stat(|s| s.mean),
            min: stat(|s| s.min),
            max: stat(|s| s.max),
            std: stat(|s| s.std),
        }
    }
}

/// The textured flanks of `problem` as moving textures for a window of `duration` s: each
/// profile is generated with the grid spacing `dx` over the flank coordinates that pass the
/// domain `[x0, x1]` (m) within the window (pinion seed, gear seed + 1), and stored rotated so
/// that the periodic seam stays outside that range.
fn moving_textures(
    problem: &Problem,
    contact: &LineContact,
    (x0, x1): (f64, f64),
    dx: f64,
    duration: f64,
    seed: u64,
) -> anyhow::Result<Vec<MovingTexture>> {
    let spec = &problem.texture.spec;
    let (p, g) = problem.textured_flanks();
    let mut out = Vec::new();
    for (on, sd, u) in [(p, seed, contact.u1), (g, seed.wrapping_add(1), contact.u2)] {
        if !on {
            continue;
        }
        let lo = x0 - (u * duration).max(0.0);
        let hi = x1 - (u * duration).min(0.0);
        let j0 = (lo / dx).floor() as i64 - 2;
        let len = ((hi - lo) / dx).ceil() as usize + 5;
        let surf = spec.generate(len, 1, dx, dx, sd)?;
        let mut profile = vec![0.0; len];
        for (m, z) in surf.heights.iter().take(len).enumerate() {
            profile[(m as i64 + j0).rem_euclid(len as i64) as usize] = *z;
        }
        out.push(MovingTexture {
            profile,
            spacing: dx,
            speed: u,
        });
    }
    Ok(out)
}

/// Damping above which C_m is flagged, N s/m (Table 3 of the paper: 50–1700 N s/m; the
/// 6-DoF model's mesh damping is of order 1e3 N s/m).
const C_M_IMPLAUSIBLE: f64 = 1e8;

/// Warnings about a converged solution whose numbers should not be trusted as they stand.
pub(super) fn result_warnings(h_min: f64, c_m: f64, u1: f64, u2: f64) -> Vec<String> {
    let mut w = Vec::new();
    if h_min < 0.0 {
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

/// The contact conditions, the LOA position (gear problems) and the load source.
pub(super) struct Conditions {
    pub(super) contact: LineContact,
    pub(super) s: Option<f64>,
    pub(super) source: LoadSource,
    pub(super) solids: [SolidThermal; 2],
}

fn parse_at(at: &str, pair: &GearPair) -> anyhow::Result<f64> {
    let s = match at.to_ascii_uppercase().as_str() {
        "A" => pair.s_a,
        "B" => pair.s_b,
        "C" => 0.0,
        "D" => pair.s_d,
        "E" => pair.s_e,
        other => other.parse::<f64>().map_err(|_| {
            UsageError(format!(
                "invalid --at = {at}: must be A, B, C, D, E or a position in m within \
                 [s_A, s_E] = [{:.6e}, {:.6e}]",
                pair.s_a, pair.s_e
            ))
        })?,
    };
    if !(s.is_finite() && s >= pair.s_a && s <= pair.s_e) {
        return Err(UsageError(format!(
            "invalid --at = {at}: the position must lie on the path of contact \
             [s_A, s_E] = [{:.6e}, {:.6e}] m",
            pair.s_a, pair.s_e
        ))
        .into());
    }
    Ok(s)
}

pub(super) fn conditions(
    problem: &Problem,
    args: &EhlArgs,
    lub: Lubricant,
) -> anyhow::Result<Conditions> {
    let temperature = problem.lubricant.temperature;
    let solids = problem.solid_thermal();
    if let Some(c) = &problem.contact {
        let [u1, u2] = c.surface_speeds();
        return Ok(Conditions {
            contact: LineContact {
                load_per_length: c.load,
                radius: c.radius,
                e_reduced: problem.reduced_modulus()?,
                u1,
                u2,
                lubricant: lub,
                temperature,
            },
            s: None,
            source: LoadSource {
                rule: "[contact] load per unit length",
                pairs_in_contact: None,
                tooth_load: None,
                face_width: None,
            },
            solids,
        });
    }
    let at = args.at.as_deref().ok_or_else(|| {
        UsageError("missing --at: a gear problem needs A, B, C, D, E or a position in m".into())
    })?;
    let pair = GearPair::new(problem.gear_pair_spec()?)?;
    let s = parse_at(at, &pair)?;
    let op = problem.operating()?;
    let p = pair.point(s, op.speed_rpm);
    let tooth_load = op.torque / pair.base_radius[0];
    let pairs = if s < pair.s_b || s > pair.s_d { 2 } else { 1 };
    let face_width = pair.spec.face_width;
    // The pitch point is pure rolling by definition: drop the round-off sliding speed (about
    // 1e-16 m/s), which the unthinned Roelands viscosity of the Hertz zone would turn into a
    // spurious friction.
    let (u1, u2) = if s == 0.0 {
        (p.entrainment_speed, p.entrainment_speed)
    } else {
        (p.u1, p.u2)
    };
    Ok(Conditions {
        contact: LineContact {
            load_per_length: tooth_load / pairs as f64 / face_width,
            radius: p.reduced_radius,
            e_reduced: problem.reduced_modulus()?,
            u1,
            u2,
            lubricant: lub,
            temperature,
        },
        s: Some(s),
        source: LoadSource {
            rule: "static: T / r_b1 shared equally by the pairs in contact (2 in A-B and D-E, \
                   1 in B-D), per unit face width",
            pairs_in_contact: Some(pairs),
            tooth_load: Some(tooth_load),
            face_width: Some(face_width),
        },
        solids,
    })
}

/// The ISO/TS 6336-20 rating of a gear problem at LOA position `s` (m): the flash temperature
/// there (K), the maximum contact temperature along the path (K) and the safety factor, with
/// the problem's torque, speed, geometry, materials, lubricant temperature (the oil temperature)
/// and scuffing temperature, all load factors 1, X_L = X_R = X_S = X_mp = X_J = 1.
pub(super) struct IsoNumbers {
    pub(super) flash: f64,
    pub(super) contact_max: f64,
    pub(super) safety: f64,
}

pub(super) fn iso_numbers(problem: &Problem, s: f64) -> cimt::Result<IsoNumbers> {
    let pair = GearPair::new(problem.gear_pair_spec()?)?;
    let op = problem.operating()?;
    let m = problem.material()?;
    let b_m = [0, 1].map(|i| {
        thermal_contact_coefficient(
            m.thermal_conductivity.get(i),
            m.density.get(i),
            m.specific_heat.get(i),
        )
    });
    let input = IsoScuffingInput::for_gear_pair(
        &pair,
        op.torque,
        op.speed_rpm,
        b_m,
        problem.lubricant.temperature - CELSIUS_ZERO,
        problem.lubricant.scuffing_temperature - CELSIUS_ZERO,
    );
    let rating = iso_scuffing_rating(&input)?;
    Ok(IsoNumbers {
        flash: iso_flash_temperature(&input, s)?,
        contact_max: rating.theta_b_max + CELSIUS_ZERO,
        safety: rating.safety,
    })
}

/// 0 °C in K.
const CELSIUS_ZERO: f64 = 273.15;

pub(super) fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// Runs `cimt ehl`.
pub fn run(args: &EhlArgs) -> anyhow::Result<()> {
    let started = std::time::Instant::now();
    if !args.problem.is_file() {
        return Err(UsageError(format!(
            "cannot read the problem file {}: not an existing file",
            args.problem.display()
        ))
        .into());
    }
    let problem = Problem::load(&args.problem)?;
    let point = problem.contact.as_ref().map(|c| c.kind) == Some(ContactKind::Point);
    let model = match (args.model.as_deref(), point) {
        (None | Some("point"), true) => {
            return super::ehl_area::run_point(args, problem, started);
        }
        (Some(other), true) => {
            return Err(UsageError(format!(
                "invalid --model = {other}: a [contact] kind = \"point\" is solved by the point \
                 model (omit --model or give point)"
            ))
            .into());
        }
        (None, false) => problem.solver.model,
        (Some("line"), false) => Model::Line,
        (Some("strip"), false) => Model::Strip,
        (Some(other), false) => {
            return Err(UsageError(format!(
                "invalid --model = {other}: must be line or strip (point: [contact] kind = \
                 \"point\")"
            ))
            .into());
        }
    };
    if model == Model::Strip {
        return super::ehl_area::run_strip(args, problem, started);
    }
    if problem.solver.cavitation == Cavitation::MassConserving {
        return Err(UsageError(
            "invalid [solver] cavitation = \"mass-conserving\" with the line model: it is \
             solved by the strip and point models only (--model strip, or cavitation = \
             \"reynolds\")"
                .to_string(),
        )
        .into());
    }
    let nodes = args.nx.unwrap_or(problem.solver.nx);
    if nodes < 16 {
        return Err(UsageError(format!("invalid --nx = {nodes}: must be >= 16")).into());
    }
    let lub = problem.lubricant.lubricant_model()?;
    let cond = conditions(&problem, args, lub)?;
    let textured = !args.smooth && problem.texture.spec != TextureSpec::Smooth;
    // `--newtonian` or `[solver] newtonian = true`, as for the strip and point models.
    let newtonian = args.newtonian || problem.solver.newtonian;
    let settings = LineSolverSettings {
        nodes,
        x_start: -problem.solver.domain_inlet,
        x_end: problem.solver.domain_outlet,
        rheology: if newtonian {
            Rheology::Newtonian
        } else {
            Rheology::ReeEyring
        },
        couette: if textured {
            CouetteScheme::FirstOrder
        } else {
            CouetteScheme::SecondOrder
        },
        max_iterations: args.max_iterations.unwrap_or(80),
        ..LineSolverSettings::default()
    };
    settings.validate().map_err(super::as_flag_error)?;
    cond.contact.validate()?;
    let hertz = cond.contact.hertz()?;
    let dx = settings.dx() * hertz.half_width;
    let texture = if textured {
        problem.composite_texture(nodes, dx, args.seed)?
    } else {
        Vec::new()
    };
    let lp = LineProblem {
        texture,
        ..LineProblem::smooth(cond.contact.clone())
    };
    let mut def = FftLineDeformation::hertzian(nodes, settings.dx())?;
    // --transient: the isothermal time window replaces the thermal coupling.
    let thermal = !(args.isothermal || problem.solver.isothermal || args.transient);
    let mut thermal_info = None;
    let mut window: Option<WindowResult> = None;
    // Textured: continuation in the texture amplitude from the smooth solution (isothermal),
    // the start of the thermal coupling.
    let (ramped, ramp_steps) = if args.transient {
        let b = hertz.half_width;
        let domain = (settings.x_start * b, settings.x_end * b);
        let c = &cond.contact;
        let ue = c.entrainment_speed();
        let (p_on, g_on) = problem.textured_flanks();
        // A flank at rest would never pass a period: its speed is floored at 1e-3 u_e for
        // the window length.
        let pass = |len: f64, u: f64| len / u.abs().max(1e-3 * ue);
        let duration = match problem.texture.spec.profile_period().filter(|_| textured) {
            Some(l) => [(p_on, c.u1), (g_on, c.u2)]
                .iter()
                .filter(|f| f.0)
                .map(|f| pass(l, f.1))
                .fold(0.0, f64::max),
            None => pass(domain.1 - domain.0, ue),
        };
        let textures = if textured {
            moving_textures(&problem, c, domain, dx, duration, args.seed)?
        } else {
            Vec::new()
        };
        let ws = WindowSettings {
            duration: Some(duration),
            ..WindowSettings::default()
        };
        let r = transient::solve_window(c, &settings, &textures, &ws, &mut def)?;
        let steps = textured.then_some(r.ramp_steps);
        let last = r.last.clone();
        window = Some(r);
        (Some(last), steps)
    } else if textured {
        let (sol, steps) = amplitude_ramp(&lp, &settings, &mut def)?;
        (Some(sol), Some(steps))
    } else {
        (None, None)
    };
    let ramp_ok = ramped.as_ref().is_none_or(|s| s.converged());
    let (sol, surface_rise, t_max, converged) = if thermal {
        let ts = ThermalSettings {
            solid1: cond.solids[0],
            solid2: cond.solids[1],
            max_iterations: THERMAL_MAX_ITERATIONS,
            relaxation: THERMAL_RELAXATION,
            ..ThermalSettings::default()
        };
        let warm = ramped.as_ref().filter(|s| s.converged());
        let t = solve_thermal_line_with(&lp, &settings, &ts, &mut def, warm)?;
        let converged = t.converged;
        thermal_info = Some((t.iterations, t.last_change));
        (
            t.line,
            Some(t.surface_temperature_rise),
            Some(t.max_contact_temperature),
            converged,
        )
    } else {
        let s = match ramped {
            Some(s) => s,
            None => line::solve(&lp, &settings, &mut def, None)?,
        };
        let c = s.converged();
        (s, None, None, c)
    };
    let converged = converged && ramp_ok && window.as_ref().is_none_or(|w| w.converged_all);
    let width = cond.source.face_width.unwrap_or(1.0);
    let window_out = window.as_ref().map(|w| WindowOut::of(w, width));
    // Headline outputs: the window means with --transient, else the single solve.
    let headline = match &window_out {
        Some(w) => w.mean.clone(),
        None => WindowStat {
            h_central: sol.central_film,
            h_min: sol.min_film,
            p_max: sol.peak_pressure,
            friction: sol.friction_force * width,
            mu: sol.friction_coefficient,
            c_m: sol.damping * width,
            f_s: sol.sliding_friction * width,
            f_r: sol.rolling_friction * width,
            contact_load_ratio: sol.contact_load_ratio,
        },
    };
    let t_in = cond.contact.temperature;
    let flash = surface_rise
        .as_ref()
        .map(|r| r.iter().cloned().fold(0.0, f64::max));
    let scuffing =
        t_max.and_then(|t| finite((problem.lubricant.scuffing_temperature - t_in) / (t - t_in)));
    // With --transient, the thinnest film of the window.
    let h_min_worst = window_out.as_ref().map_or(headline.h_min, |w| w.min.h_min);
    let mut iso_warning = None;
    let iso = match cond.s {
        Some(s) => match iso_numbers(&problem, s) {
            Ok(n) => Some(n),
            Err(e) => {
                iso_warning = Some(format!("no ISO/TS 6336-20 rating: {e}"));
                None
            }
        },
        None => None,
    };
    let mut out = EhlOutput {
        converged,
        iterations: sol.iterations,
        h_central: headline.h_central,
        h_min: headline.h_min,
        p_max: headline.p_max,
        load: cond.contact.load_per_length,
        load_source: cond.source.clone(),
        friction: headline.friction,
        mu: headline.mu,
        c_m: headline.c_m,
        f_s: headline.f_s,
        f_r: headline.f_r,
        contact_load_ratio: headline.contact_load_ratio,
        texture_ramp_steps: ramp_steps,
        thermal_iterations: thermal_info.map(|t| t.0),
        thermal_last_change: thermal_info.map(|t| t.1),
        flash_temperature_max: flash,
        max_contact_temperature: t_max,
        scuffing_safety: scuffing,
        iso_flash_temperature: iso.as_ref().map(|n| n.flash),
        iso_contact_temperature_max: iso.as_ref().map(|n| n.contact_max),
        iso_scuffing_safety: iso.as_ref().and_then(|n| finite(n.safety)),
        seconds: started.elapsed().as_secs_f64(),
        s: cond.s,
        radius: cond.contact.radius,
        u1: cond.contact.u1,
        u2: cond.contact.u2,
        e_reduced: cond.contact.e_reduced,
        hertz_half_width: hertz.half_width,
        hertz_pressure: hertz.max_pressure,
        nodes,
        model: "line",
        rheology: if newtonian { "newtonian" } else { "ree_eyring" },
        limiting_shear: cond.contact.lubricant.limiting_shear,
        thermal,
        texture: if textured { "on" } else { "smooth" },
        texture_motion: if args.transient {
            "moving"
        } else {
            "stationary"
        },
        window: window_out,
        warnings: result_warnings(h_min_worst, headline.c_m, cond.contact.u1, cond.contact.u2),
    };
    out.warnings.extend(iso_warning);
    for w in &out.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(dir) = &args.fields {
        write_fields(dir, &sol, surface_rise.as_deref())?;
    }
    if args.json {
        println!("{}", serde_json::to_string(&out)?);
    } else {
        eprintln!(
            "{}: h_c {:.4e} m, h_min {:.4e} m, p_max {:.4e} Pa, mu {:.4}, C_m {:.4e}, load {:.4e} N/m",
            if converged {
                "converged"
            } else {
                "NOT converged"
            },
            out.h_central,
            out.h_min,
            out.p_max,
            out.mu,
            out.c_m,
            out.load
        );
    }
    if !converged {
        let msg = if let Some(w) = window.as_ref().filter(|w| !w.converged_all) {
            let bad = w.steps.iter().filter(|s| !s.converged).count();
            format!(
                "the transient window did not converge ({bad} of {} steps unconverged{})",
                w.steps.len(),
                if w.initial.converged() {
                    ""
                } else {
                    "; the steady start did not converge"
                }
            )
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

fn write_fields(dir: &Path, sol: &LineSolution, rise: Option<&[f64]>) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)
        .map_err(|e| UsageError(format!("cannot create --fields {}: {e}", dir.display())))?;
    let n = sol.x.len();
    let rows: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            vec![
                sol.x[i],
                sol.pressure[i],
                sol.film[i],
                sol.shear_stress[i],
                rise.map_or(0.0, |r| r[i]),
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
    let um: Vec<f64> = sol.x.iter().map(|x| x * 1e6).collect();
    let pressure = LinePlot::new("EHL pressure", "x (µm)", "pressure (GPa)", um.clone())
        .with_series("p", sol.pressure.iter().map(|p| p * 1e-9).collect());
    let film = LinePlot::new("EHL film thickness", "x (µm)", "film (µm)", um)
        .with_series("h", sol.film.iter().map(|h| h * 1e6).collect());
    for (name, plot) in [("pressure", pressure), ("film", film)] {
        cimt::io::plot::line_plot_svg(&dir.join(format!("{name}.svg")), &plot)?;
        cimt::io::plot::line_plot_png(&dir.join(format!("{name}.png")), &plot)?;
    }
    Ok(())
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
