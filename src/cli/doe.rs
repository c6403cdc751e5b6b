//! `cimt doe`: run a plan's design of experiments into `DIR/results.csv` (parallel, flushed
//! per point, resumable, shardable) with `DIR/manifest.json` (plan MD5, seeds, shard), and
//! `cimt doe merge` to join shard directories (refused when their manifests name different
//! plans).

use std::path::PathBuf;

use clap::{Args, Subcommand};

use cimt::optimize::Plan;
use cimt::run::doe::{DoeOptions, merge_shards, run_doe, shard_results};
use cimt::run::optimize::evaluator_for;

use super::{UsageError, create_output};

/// Arguments of `cimt doe`.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct DoeArgs {
    /// `merge`: join shard result directories.
    #[command(subcommand)]
    pub command: Option<DoeCommand>,
    /// Plan file (TOML) with a `[doe]` section.
    #[arg(required = true)]
    pub plan: Option<PathBuf>,
    /// Output directory (created if missing); the results go to DIR/results.csv.
    #[arg(short = 'o', long = "output", required = true)]
    pub output: Option<PathBuf>,
    /// Run only the share K/N of the points (indices i with i % N == K - 1), for job arrays.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::shard)]
    pub shard: Option<String>,
    /// Continue DIR/results.csv, skipping the points already in it.
    #[arg(long)]
    pub resume: bool,
    /// Print the run summary as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
    /// Do not draw the progress bar on standard error.
    #[arg(long)]
    pub no_progress: bool,
}

/// Subcommands of `cimt doe`.
#[derive(Debug, Subcommand)]
pub enum DoeCommand {
    /// Join the results.csv of several directories (shards) into one, sorted by index.
    Merge(MergeArgs),
}

/// Arguments of `cimt doe merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard output directories (each holding results.csv).
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Output directory for the merged results.csv.
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// Print the summary as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
}

/// Runs `cimt doe`.
pub fn run(args: &DoeArgs) -> anyhow::Result<()> {
    if let Some(DoeCommand::Merge(m)) = &args.command {
        return merge(m);
    }
    let (Some(plan_path), Some(output)) = (&args.plan, &args.output) else {
        return Err(UsageError("cimt doe needs PLAN and -o DIR".into()).into());
    };
    let plan = Plan::load(plan_path)?;
    let evaluator = evaluator_for(&plan)?;
    create_output(output)?;
    let options = DoeOptions {
        shard: args.shard.clone(),
        resume: args.resume,
        progress: !args.no_progress,
    };
    let s = run_doe(&plan, plan_path, evaluator.as_ref(), output, &options)?;
    if args.json {
        println!("{}", serde_json::to_string(&s)?);
    } else {
        eprintln!(
            "{} of {} points evaluated ({} already done, {} failed, {} not converged); wrote {}",
            s.evaluated, s.points, s.skipped, s.failed, s.not_converged, s.results
        );
    }
    Ok(())
}

fn merge(m: &MergeArgs) -> anyhow::Result<()> {
    let inputs = shard_results(&m.inputs)?;
    create_output(&m.output)?;
    let s = merge_shards(&inputs, &m.output)?;
    if m.json {
        println!("{}", serde_json::to_string(&s)?);
    } else {
        eprintln!(
            "merged {} rows from {} shards into {}",
            s.rows, s.inputs, s.results
        );
    }
    Ok(())
}
