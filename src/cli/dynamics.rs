//! `cimt dynamics`: the dry 6-DoF dynamics run (constant Coulomb friction), with summary JSON,
//! time series CSV and plots (the run: [`cimt::run::dynamics`]).

use std::path::PathBuf;

use clap::Args;

use cimt::problem::Problem;
use cimt::run::dynamics::run_dynamics;

use super::{RunFailed, create_output};

/// Arguments of `cimt dynamics`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct DynamicsArgs {
    /// Problem file (TOML).
    pub problem: PathBuf,
    /// Output directory (created if missing).
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// Constant Coulomb friction coefficient of the dry run (0 switches friction off).
    #[arg(long, default_value_t = 0.05, allow_hyphen_values = true, value_parser = super::flags::mu)]
    pub mu: f64,
    /// Print the summary as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
}

/// Runs `cimt dynamics`.
pub fn run(args: &DynamicsArgs) -> anyhow::Result<()> {
    let problem = Problem::load(&args.problem)?;
    let run = run_dynamics(&problem, args.mu)?;
    create_output(&args.output)?;
    run.write(&args.output)?;
    let (r, s) = (&run.report, &run.report.summary);
    if args.json {
        println!("{}", serde_json::to_string(r)?);
    } else {
        eprintln!(
            "{} after {} mesh periods: OLOA rms {:.4e} m, LOA rms {:.4e} m, mesh force {:.1} N mean, \
             {:.1} N max; wrote {}",
            if r.converged {
                "periodic"
            } else {
                "NOT periodic"
            },
            r.periods,
            s.x_p.rms,
            s.y_p.rms,
            s.force_total.mean,
            s.force_total.max,
            args.output.display()
        );
    }
    match run.failure {
        Some(msg) => Err(RunFailed(msg).into()),
        None => Ok(()),
    }
}
