//! `cimt simulate`: the coupled gear–TEHL run of Fig. 3 on a gear problem, with summary JSON,
//! per-position and time-series CSV, a manifest and plots.

use std::path::PathBuf;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use cimt::coupled::CoupledProgress;
use cimt::run::simulate::{SimulateOptions, run_simulate};

use super::{RunFailed, UsageError, create_output};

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
    /// Grid nodes along x of each contact solve (overrides `[solver] nx`; default: 48 per
    /// shortest texture feature for the line model, 11 for the strip, at least 256; 256
    /// smooth).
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
    /// Skip the discretisation error estimate (the second run on half the nodes whose change
    /// of mean friction and OLOA RMS is reported as "discretization": {"error_estimate",
    /// "resolved"} in summary.json).
    #[arg(long)]
    pub no_error_estimate: bool,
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
            error_estimate: !self.no_error_estimate,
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
    create_output(&args.output)?;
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
        CoupledProgress::ErrorEstimate { nodes } => {
            bar.set_position(0);
            bar.set_message(format!("error estimate: the run on {nodes} nodes first"));
        }
        CoupledProgress::ResolvedRun { nodes, from_coarse } => {
            bar.set_position(0);
            bar.set_message(if from_coarse {
                format!("the run on {nodes} nodes, from the estimate's end")
            } else {
                format!("the run on {nodes} nodes")
            });
        }
    };
    let run = run_simulate(&problem, &options, &report).map_err(super::as_flag_error)?;
    bar.finish_and_clear();
    let summary = &run.summary;
    for w in &summary.warnings {
        eprintln!("warning: {w}");
    }
    let dir = &args.output;
    run.write(dir, &args.problem, &problem)?;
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
