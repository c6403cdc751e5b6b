//! `cimt sweep`: a parameter sweep of the coupled simulation, run in parallel, one summary
//! row per point in `results.csv` (written as each point finishes) and plots of the swept
//! summaries (the run: [`cimt::run::sweep`]).

use std::path::PathBuf;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use cimt::coupled::sweep::SweepPlan;
use cimt::run::sweep::run_sweep;

use super::{RunFailed, UsageError, create_output};

/// Arguments of `cimt sweep`.
#[derive(Debug, Args)]
#[command(after_help = "\
Plan file (TOML): problem = \"FILE\" (relative to the plan), optional positions, nx, and one or \
more [[field]] tables with name = \"section.key\" and values = [...] or range = { from, to, \
steps, log }. The points are the product of the fields' values (first field slowest); every \
point's problem is validated before anything runs.
Outputs in DIR: results.csv (index, the fields, converged, the summary numbers of cimt \
simulate, damping_A..E, friction_A..E, seconds, error), written row by row as points finish \
and sorted at the end; sweep_<metric>.svg/.png against the first numeric field.
Exit status: 0 all points converged, 1 some did not (their rows say so), 2 bad plan.")]
pub struct SweepArgs {
    /// Sweep plan (TOML).
    pub plan: PathBuf,
    /// Output directory (created if missing).
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// Points run at once (default: 1; each point's positions already run in parallel).
    #[arg(long, default_value_t = 1, allow_hyphen_values = true, value_parser = super::flags::jobs)]
    pub jobs: usize,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs `cimt sweep`.
pub fn run(args: &SweepArgs) -> anyhow::Result<()> {
    if !args.plan.is_file() {
        return Err(UsageError(format!(
            "cannot read the sweep plan {}: not an existing file",
            args.plan.display()
        ))
        .into());
    }
    let plan = SweepPlan::load(&args.plan)?;
    create_output(&args.output)?;
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(plan.points().len() as u64).with_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} points  {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        )
    };
    let run = run_sweep(&plan, &args.output, args.jobs, &|point: &str| {
        bar.inc(1);
        bar.set_message(point.to_string());
    })?;
    bar.finish_and_clear();
    eprintln!(
        "{} points, {} converged; wrote {}",
        run.points,
        run.points - run.failed,
        run.results.display()
    );
    if run.failed > 0 {
        return Err(RunFailed(format!(
            "{} of {} sweep points did not converge (see the converged and error columns)",
            run.failed, run.points
        ))
        .into());
    }
    Ok(())
}
