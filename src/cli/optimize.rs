//! `cimt optimize`: search a plan's design space for the best texture and export it
//! ([`cimt::run::optimize`] lists the files written into `-o DIR`).

use std::path::PathBuf;

use clap::Args;

use cimt::optimize::Plan;
use cimt::run::optimize::{evaluator_for, run_optimize};

use super::{RunFailed, create_output};

/// Arguments of `cimt optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// Plan file (TOML): problem, design space, objectives, constraints, optimizer.
    pub plan: PathBuf,
    /// Output directory (created if missing).
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// Print the best design as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
    /// Do not draw the progress bar on standard error.
    #[arg(long)]
    pub no_progress: bool,
}

/// Runs `cimt optimize`.
pub fn run(args: &OptimizeArgs) -> anyhow::Result<()> {
    let plan = Plan::load(&args.plan)?;
    let evaluator = evaluator_for(&plan)?;
    create_output(&args.output)?;
    let run = run_optimize(
        &plan,
        &args.plan,
        evaluator.as_ref(),
        &args.output,
        !args.no_progress,
    )?;
    let result = &run.result;
    for w in &run.best.warnings {
        eprintln!("warning: {w}");
    }
    if args.json {
        println!("{}", serde_json::to_string(&run.best)?);
    } else {
        match &result.best {
            Some(b) => eprintln!(
                "best {} objective {:.6e} ({} fidelity) after {} evaluations{}; wrote {}",
                b.design
                    .pattern
                    .as_deref()
                    .map(|p| format!("{p} "))
                    .unwrap_or_default()
                    + &b.design
                        .values
                        .iter()
                        .map(|(n, v)| format!("{n} = {v:.6e}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                b.objective,
                b.fidelity.name(),
                result.evaluations(),
                if !result.converged {
                    " (budget exhausted before the tolerance)"
                } else if result.patterns.iter().any(|p| p.noise_limited) {
                    " (stopped at the realization noise)"
                } else {
                    ""
                },
                args.output.display()
            ),
            None => eprintln!("no feasible design in {} evaluations", result.evaluations()),
        }
    }
    match run.failure {
        Some(msg) => Err(RunFailed(msg).into()),
        None => Ok(()),
    }
}
