//! `cimt ehl`: one lubricated contact, at a point of a gear pair's path of contact or the
//! problem's explicit `[contact]`, thermal unless `--isothermal`, Ree–Eyring unless
//! `--newtonian`: a line contact by the Newton line-contact EHL solver, the strip model
//! (`--model strip`) and the point contact (`[contact] kind = "point"`) by the area (x, y)
//! solver (the run: [`cimt::run::ehl`]; `--fields`: [`cimt::io::report::ehl`]).

use std::path::PathBuf;

use clap::Args;

use cimt::io::report::ehl::{write_area_fields, write_line_fields};
use cimt::lubrication::transient::MarchProgress;
use cimt::run::ehl::{EhlFields, EhlOptions, EhlReport, run_ehl_with_progress};
use indicatif::{ProgressBar, ProgressStyle};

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
isothermal time marching, one grid cell per step at the entrainment speed, from the steady \
solution at t = 0. Line model: Couette and squeeze along the characteristic, a warm-up of one \
domain transit at the slower surface speed (its first three quarters on coarser grids, the \
last on the run's grid), then one texture period passing the contact (with both flanks \
textured at least one beat period L/|u1 - u2|, at most the warm-up: \"window\".\"beats\"), \
doubled until the window means change by at most 0.5 % ([solver] time_scheme = \
\"implicit_euler\" gives the first round's window); strip and point: implicit Euler over one \
window, no warm-up. The march's progress is drawn on stderr when it is a terminal. The \
headline outputs are the window means and \"window\" holds the steps, duration, warm-up, \
doublings, mean, min, max, std. Textured contacts are solved by \
continuation in the texture amplitude. Without [solver] nx or --nx the line grid follows \
the texture: 48 nodes per shortest feature at the widest contact of the path (at least 256, \
at most 16384); the strip grid too: 11 nodes per feature along x (at least 256) and 8 rows \
per feature across the strip (at least 32), [solver] ny or --ny overriding the rows; smooth \
contacts take 256 (by 32 rows for a strip).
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
\"mass-conserving\" (strip and point only; their default for a texture that varies across \
the face, such as dimples) replaces the Reynolds condition p >= 0 by JFO: a film fraction \
theta carries the ruptured film (\"cavitation\", \"film_fraction_min\" in the JSON, \
film_fraction.npy with --fields); cavitation = \"reynolds\" keeps the Reynolds condition. \
--transient \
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
    /// Grid nodes along x (overrides `[solver] nx`; default: the line or strip model's
    /// texture rule, 256 smooth, 129 point contact).
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::solver_nx)]
    pub nx: Option<usize>,
    /// Grid nodes along y of the strip (overrides `[solver] ny`; at least 4; default: 8 per
    /// shortest feature across the strip, at least 32) or the point contact (default: the
    /// point contact's nx; at least 16). Unused by the line model.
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
    /// L/|u|, and with both flanks textured at least their beat period L/|u1 - u2|; one
    /// domain transit for dimples or a smooth pair). Isothermal. The headline
    /// outputs become the window means; "window" holds the steps, duration, mean, min, max.
    #[arg(long)]
    pub transient: bool,
    /// Skip the discretisation error estimate (the second, half-resolution solve whose
    /// change is reported as "discretization": {"error_estimate", "resolved"}).
    #[arg(long)]
    pub no_error_estimate: bool,
}

impl EhlArgs {
    /// The library's options of these arguments.
    fn options(&self) -> EhlOptions {
        EhlOptions {
            at: self.at.clone(),
            model: self.model.clone(),
            smooth: self.smooth,
            isothermal: self.isothermal,
            newtonian: self.newtonian,
            nx: self.nx,
            ny: self.ny,
            max_iterations: self.max_iterations,
            seed: self.seed,
            transient: self.transient,
            error_estimate: !self.no_error_estimate,
        }
    }
}

/// Runs `cimt ehl`.
pub fn run(args: &EhlArgs) -> anyhow::Result<()> {
    let problem = super::load_problem(&args.problem)?;
    // A moving window marches thousands of steps: their progress on stderr (drawn only on a
    // terminal).
    let bar = if args.transient {
        let b = ProgressBar::new(1000);
        b.set_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    let report = |m: MarchProgress| {
        bar.set_position((1000.0 * m.t / m.end).clamp(0.0, 1000.0) as u64);
        let phase = if m.t <= m.warmup_end {
            "warm-up"
        } else {
            "window"
        };
        bar.set_message(format!(
            "{phase} on {} nodes: t = {:.1} of {:.1} µs",
            m.nodes,
            m.t * 1e6,
            m.end * 1e6
        ));
    };
    let run =
        run_ehl_with_progress(&problem, &args.options(), &report).map_err(super::as_flag_error);
    bar.finish_and_clear();
    let run = run?;
    for w in run.report.warnings() {
        eprintln!("warning: {w}");
    }
    if let Some(dir) = &args.fields {
        std::fs::create_dir_all(dir)
            .map_err(|e| UsageError(format!("cannot create --fields {}: {e}", dir.display())))?;
        match &run.fields {
            EhlFields::Line(sol, rise) => write_line_fields(dir, sol, rise.as_deref())?,
            EhlFields::Area(sol, rise) => write_area_fields(dir, sol, rise.as_deref())?,
        }
    }
    if args.json {
        println!("{}", serde_json::to_string(&run.report)?);
    } else {
        eprintln!("{}", one_line(&run.report));
    }
    match run.failure {
        Some(msg) => Err(RunFailed(msg).into()),
        None => Ok(()),
    }
}

/// The one-line summary printed without `--json`.
fn one_line(report: &EhlReport) -> String {
    let state = |c: bool| if c { "converged" } else { "NOT converged" };
    match report {
        EhlReport::Line(r) => format!(
            "{}: h_c {:.4e} m, h_min {:.4e} m, p_max {:.4e} Pa, mu {:.4}, C_m {:.4e}, load {:.4e} N/m",
            state(r.converged),
            r.h_central,
            r.h_min,
            r.p_max,
            r.mu,
            r.c_m,
            r.load
        ),
        EhlReport::Area(r) => format!(
            "{} ({} model, {} x {} nodes): h_c {:.4e} m, h_min {:.4e} m, p_max {:.4e} Pa, mu \
             {:.4}, C_m {:.4e}, load {:.4e} {}",
            state(r.converged),
            r.model,
            r.nodes_x,
            r.nodes_y,
            r.h_central,
            r.h_min,
            r.p_max,
            r.mu,
            r.c_m,
            r.load,
            if r.model == "point" { "N" } else { "N/m" }
        ),
    }
}
