//! `cimt simulate`: the coupled gear–TEHL run of Fig. 3 on a gear problem, with summary JSON,
//! per-position and time-series CSV, a manifest and plots.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use cimt::coupled::{CoupledProgress, CoupledResult, PositionOutput};
use cimt::io::plot::LinePlot;
use cimt::problem::Problem;
use cimt::run::simulate::{SimulateOptions, run_simulate};

use super::{RunFailed, UsageError};

/// The choices `cimt simulate --help` states after the options.
const AFTER_HELP: &str = "\
The loop (Fig. 3): dynamics without friction -> dynamic tooth-pair load at [solver] \
ehl_positions positions (midpoints of equal segments of A-E) -> thermal mixed EHL line solve at \
every position in parallel -> C_m, F_s, F_r as a friction table -> dynamics from the previous \
steady state -> ... until Eq. 1's residual sum|F^k - F^(k-1)| / sum F^k < [solver] \
coupling_tolerance, at most [solver] max_iterations passes.
C_m handed to the dynamics is limited to the stability limit of the RK4 step (\"damping_limit\" \
in summary.json; the positions where it applied are listed): near the pitch point Eq. 25 gives \
far larger values (no shear thinning), which lock the tooth sliding either way. The reported \
damping_at values are Eq. 25's, unlimited; values at A-E are interpolated between positions \
(A and E: the nearest position).
Outputs in DIR: summary.json, positions.csv (one row per position), timeseries.csv (steady \
periods of the last dynamics run), manifest.json, plots (svg, png).
The TEHL model is [solver] model: \"line\" (x only) or \"strip\" (x and y, periodic in y over \
[solver] strip_periods texture periods, [solver] nx by ny nodes).
Exit status: 0 converged, 1 not converged (outputs still written, \"converged\": false), 2 bad \
input.";

/// Arguments of `cimt simulate`.
#[derive(Debug, Args)]
#[command(after_help = AFTER_HELP)]
pub struct SimulateArgs {
    /// Problem file (TOML) of a gear pair.
    pub problem: PathBuf,
    /// Output directory (created if missing).
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// Grid nodes of each line solve (overrides `[solver] nx`).
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::solver_nx)]
    pub nx: Option<usize>,
    /// Contact positions along the path (overrides `[solver] ehl_positions`).
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::positions)]
    pub positions: Option<usize>,
    /// Coupling iteration limit (overrides `[solver] max_iterations`).
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::coupling_max_iterations)]
    pub max_iterations: Option<usize>,
    /// Textures off (smooth flanks).
    #[arg(long)]
    pub smooth: bool,
    /// Thermal model off.
    #[arg(long)]
    pub isothermal: bool,
    /// Newtonian film (no Ree–Eyring shear thinning).
    #[arg(long)]
    pub newtonian: bool,
    /// Seed of random textures (pinion flank; the gear flank uses seed + 1).
    #[arg(long, default_value_t = 1, allow_hyphen_values = true, value_parser = super::flags::seed)]
    pub seed: u64,
    /// Worker threads (default: all cores).
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::threads)]
    pub threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Print the summary as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
}

impl SimulateArgs {
    /// The library's options of these arguments.
    fn options(&self) -> SimulateOptions {
        SimulateOptions {
            nx: self.nx,
            positions: self.positions,
            max_iterations: self.max_iterations,
            smooth: self.smooth,
            isothermal: self.isothermal,
            newtonian: self.newtonian,
            seed: self.seed,
            threads: self.threads,
        }
    }
}

/// Runs `cimt simulate`.
pub fn run(args: &SimulateArgs) -> anyhow::Result<()> {
    let problem = super::load_problem(&args.problem)?;
    let options = args.options();
    let positions = options.positions.unwrap_or(problem.solver.ehl_positions);
    let max_iterations = options
        .max_iterations
        .unwrap_or(problem.solver.max_iterations);
    if problem.is_contact_problem() {
        return Err(UsageError(
            "cimt simulate needs a gear problem; this file has a [contact] section (use cimt ehl)"
                .into(),
        )
        .into());
    }
    std::fs::create_dir_all(&args.output).map_err(|e| {
        UsageError(format!(
            "cannot create -o/--output {}: {e}",
            args.output.display()
        ))
    })?;
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(positions.saturating_mul(max_iterations) as u64);
        b.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:30}] {pos}/{len} position solves  {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        b
    };
    let report = |ev: CoupledProgress| match ev {
        CoupledProgress::Position { .. } => bar.inc(1),
        CoupledProgress::Dynamics { iteration } => {
            bar.set_message(format!("iteration {iteration}: dynamics done"))
        }
        CoupledProgress::Residual {
            iteration,
            residual,
        } => bar.set_message(format!("iteration {iteration}: residual {residual:.2e}")),
    };
    let run = run_simulate(&problem, &options, &report).map_err(super::as_flag_error)?;
    bar.finish_and_clear();
    let summary = &run.summary;
    for w in &summary.warnings {
        eprintln!("warning: {w}");
    }
    let dir = &args.output;
    let result = &run.result;
    cimt::io::write_json_atomic(&dir.join("summary.json"), summary)?;
    write_positions(&dir.join("positions.csv"), &result.positions)?;
    let cm = &run.pair_damping;
    super::dynamics::write_timeseries(
        &dir.join("timeseries.csv"),
        &result.dynamics,
        &[("C_m_1", &cm[0]), ("C_m_2", &cm[1])],
    )?;
    super::dynamics::write_plots(dir, &result.dynamics)?;
    write_plots(dir, result, cm)?;
    write_manifest(dir, &args.problem, &problem)?;
    if args.json {
        println!("{}", serde_json::to_string(summary)?);
    } else {
        eprintln!(
            "{} after {} coupling iterations (residual {:.2e}): mean mu {:.4}, OLOA rms {:.4e} m, \
             mesh force {:.1} N mean / {:.1} N max, min scuffing safety {}; {:.1} s; wrote {}",
            if summary.converged {
                "converged"
            } else {
                "NOT converged"
            },
            summary.coupling_iterations,
            summary.residual_history.last().copied().unwrap_or(f64::NAN),
            summary.mean_friction,
            summary.oloa_rms,
            summary.dmf_mean,
            summary.dmf_max,
            summary
                .scuffing_safety_min
                .map_or("n/a".to_string(), |v| format!("{v:.2}")),
            summary.seconds,
            dir.display()
        );
    }
    match run.failure {
        Some(msg) => Err(RunFailed(msg).into()),
        None => Ok(()),
    }
}

fn write_positions(path: &Path, pos: &[PositionOutput]) -> anyhow::Result<()> {
    let header = [
        "s",
        "force",
        "sliding_speed",
        "converged",
        "mu",
        "friction",
        "C_m",
        "F_s",
        "F_r",
        "h_central",
        "h_min",
        "p_max",
        "contact_load_ratio",
        "flash_temperature_max",
        "max_contact_temperature",
        "iterations",
        "thermal_iterations",
        "seconds",
    ];
    let rows: Vec<Vec<f64>> = pos
        .iter()
        .map(|p| {
            vec![
                p.s,
                p.force,
                p.sliding_speed,
                f64::from(u8::from(p.converged)),
                p.mu,
                p.friction,
                p.c_m,
                p.f_s,
                p.f_r,
                p.h_central,
                p.h_min,
                p.p_max,
                p.contact_load_ratio,
                p.flash_temperature_max,
                p.max_contact_temperature,
                p.iterations as f64,
                p.thermal_iterations as f64,
                p.seconds,
            ]
        })
        .collect();
    cimt::io::table::write_table_csv(path, &header, &rows)
        .with_context(|| format!("writing {}", path.display()))
}

fn write_plots(dir: &Path, r: &CoupledResult, cm: &[Vec<f64>; 2]) -> anyhow::Result<()> {
    let t = &r.dynamics.series;
    let ms: Vec<f64> = t.time.iter().map(|x| x * 1e3).collect();
    let friction = LinePlot::new(
        "Tooth friction force on the pinion (x)",
        "time (ms)",
        "friction (N)",
        ms.clone(),
    )
    .with_series("pair 1", t.friction[0].clone())
    .with_series("pair 2", t.friction[1].clone());
    let damping = LinePlot::new(
        "Film damping C_m fed to the dynamics",
        "time (ms)",
        "C_m (N s/m)",
        ms,
    )
    .with_series("pair 1", cm[0].clone())
    .with_series("pair 2", cm[1].clone());
    let mm: Vec<f64> = r.positions.iter().map(|p| p.s * 1e3).collect();
    let mu = LinePlot::new(
        "Friction coefficient along the path",
        "s (mm from the pitch point)",
        "mu (signed with u1 - u2)",
        mm.clone(),
    )
    .with_series("mu", r.positions.iter().map(|p| p.mu).collect());
    let temp = LinePlot::new(
        "Flash temperature along the path",
        "s (mm from the pitch point)",
        "temperature rise (K)",
        mm.clone(),
    )
    .with_series(
        "max flash temperature rise",
        r.positions
            .iter()
            .map(|p| p.flash_temperature_max)
            .collect(),
    );
    let film = LinePlot::new(
        "Film thickness along the path",
        "s (mm from the pitch point)",
        "film (µm)",
        mm,
    )
    .with_series(
        "h_central",
        r.positions.iter().map(|p| p.h_central * 1e6).collect(),
    )
    .with_series("h_min", r.positions.iter().map(|p| p.h_min * 1e6).collect());
    let it: Vec<f64> = (1..=r.residual_history.len()).map(|k| k as f64).collect();
    let residual = LinePlot::new(
        "Coupling residual (Eq. 1)",
        "iteration",
        "log10 residual",
        it,
    )
    .with_series(
        "log10 residual",
        r.residual_history
            .iter()
            .map(|v| v.max(1e-300).log10())
            .collect(),
    );
    for (name, plot) in [
        ("friction", friction),
        ("damping", damping),
        ("friction_along_path", mu),
        ("flash_temperature", temp),
        ("film_along_path", film),
        ("residual", residual),
    ] {
        cimt::io::plot::line_plot_svg(&dir.join(format!("{name}.svg")), &plot)?;
        cimt::io::plot::line_plot_png(&dir.join(format!("{name}.png")), &plot)?;
    }
    Ok(())
}

/// The files of a simulate run, for scripts.
#[derive(Debug, Serialize)]
struct Manifest<'a> {
    cimt_version: &'a str,
    command: &'a str,
    problem_file: String,
    files: Vec<(&'a str, &'a str)>,
    problem: String,
}

fn write_manifest(dir: &Path, path: &Path, problem: &Problem) -> anyhow::Result<()> {
    let m = Manifest {
        cimt_version: env!("CARGO_PKG_VERSION"),
        command: "simulate",
        problem_file: path.display().to_string(),
        files: vec![
            ("summary.json", "headline results, settings, warnings"),
            (
                "positions.csv",
                "contact results at each position of the last pass",
            ),
            ("timeseries.csv", "steady periods of the last dynamics run"),
            ("mesh_force.svg", "dynamic mesh force, total and per pair"),
            ("oloa.svg", "off-line-of-action displacement"),
            ("dte.svg", "dynamic transmission error"),
            ("friction.svg", "friction force per pair over time"),
            (
                "damping.svg",
                "C_m per pair over time (as fed to the dynamics)",
            ),
            (
                "friction_along_path.svg",
                "friction coefficient along the path",
            ),
            ("flash_temperature.svg", "flash temperature along the path"),
            (
                "film_along_path.svg",
                "central and minimum film along the path",
            ),
            ("residual.svg", "coupling residual history"),
        ],
        problem: problem.to_toml_string()?,
    };
    cimt::io::write_json_atomic(&dir.join("manifest.json"), &m)?;
    Ok(())
}
