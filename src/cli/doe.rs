//! `cimt doe`: run a plan's design of experiments into `DIR/results.csv` (parallel, flushed
//! per point, resumable, shardable) with `DIR/manifest.json` (plan MD5, seeds, shard), and
//! `cimt doe merge` to join shard directories (refused when their manifests name different
//! plans).

use std::path::PathBuf;

use clap::{Args, Subcommand};
use serde::Serialize;

use cimt::optimize::runner::{RunnerSettings, Shard, merge_results, run_points};
use cimt::optimize::score::Scoring;
use cimt::optimize::{Plan, doe};

use super::UsageError;
use super::optimize::{Manifest, create_output, evaluator_for};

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

#[derive(Debug, Serialize)]
struct Summary {
    points: usize,
    evaluated: usize,
    skipped: usize,
    failed: usize,
    not_converged: usize,
    shard: Option<String>,
    best_index: Option<usize>,
    best_objective: Option<f64>,
    results: String,
}

/// Runs `cimt doe`.
pub fn run(args: &DoeArgs) -> anyhow::Result<()> {
    if let Some(DoeCommand::Merge(m)) = &args.command {
        return merge(m);
    }
    let (Some(plan_path), Some(output)) = (&args.plan, &args.output) else {
        return Err(UsageError("cimt doe needs PLAN and -o DIR".into()).into());
    };
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let plan = Plan::load(plan_path)?;
    let designs = doe::designs(&plan.design_space(), plan.doe()?)?;
    let evaluator = evaluator_for(&plan)?;
    create_output(output)?;
    let manifest = Manifest::new("doe", plan_path, &plan, args.shard.clone())?;
    if args.resume
        && let Some(old) = Manifest::read(output)?
        && (old.plan_md5 != manifest.plan_md5 || old.shard != manifest.shard)
    {
        return Err(UsageError(format!(
            "--resume: {} was written by another plan or shard (plan MD5 {}, shard {:?}; now {}, {:?})",
            output.display(),
            old.plan_md5,
            old.shard,
            manifest.plan_md5,
            manifest.shard
        ))
        .into());
    }
    manifest.write(output)?;
    let scoring = Scoring::from_plan(&plan);
    let settings = RunnerSettings {
        fidelity: plan.doe()?.fidelity,
        resume: args.resume,
        shard,
        stop_after: None,
        progress: !args.no_progress,
    };
    let path = output.join("results.csv");
    let s = run_points(&designs, evaluator.as_ref(), &scoring, &path, &settings)?;
    let summary = Summary {
        points: designs.len(),
        evaluated: s.evaluated,
        skipped: s.skipped,
        failed: s.failed,
        not_converged: s.not_converged,
        shard: args.shard.clone(),
        best_index: s.best.map(|b| b.0),
        best_objective: s.best.map(|b| b.1),
        results: path.display().to_string(),
    };
    if args.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        eprintln!(
            "{} of {} points evaluated ({} already done, {} failed, {} not converged); wrote {}",
            s.evaluated,
            designs.len(),
            s.skipped,
            s.failed,
            s.not_converged,
            path.display()
        );
    }
    Ok(())
}

fn merge(m: &MergeArgs) -> anyhow::Result<()> {
    let inputs: Vec<PathBuf> = m.inputs.iter().map(|d| d.join("results.csv")).collect();
    for p in &inputs {
        if !p.exists() {
            return Err(UsageError(format!(
                "{} does not exist (merge takes shard output directories)",
                p.display()
            ))
            .into());
        }
    }
    let mut plan_md5: Option<(String, &PathBuf)> = None;
    for d in &m.inputs {
        if let Some(man) = Manifest::read(d)? {
            match &plan_md5 {
                None => plan_md5 = Some((man.plan_md5, d)),
                Some((md5, first)) if *md5 != man.plan_md5 => {
                    return Err(UsageError(format!(
                        "{} and {} were run from different plans (plan MD5 {} vs {}): not shards of one DOE",
                        first.display(),
                        d.display(),
                        md5,
                        man.plan_md5
                    ))
                    .into());
                }
                Some(_) => {}
            }
        }
    }
    create_output(&m.output)?;
    let out = m.output.join("results.csv");
    let rows = merge_results(&inputs, &out)?;
    if m.json {
        println!(
            "{}",
            serde_json::json!({"rows": rows, "inputs": inputs.len(), "results": out.display().to_string()})
        );
    } else {
        eprintln!(
            "merged {} rows from {} shards into {}",
            rows,
            inputs.len(),
            out.display()
        );
    }
    Ok(())
}
