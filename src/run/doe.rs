//! `cimt doe`'s run: a plan's design of experiments into `results.csv` (parallel, flushed per
//! point, resumable, shardable) with `manifest.json` (plan MD5, seeds, shard); and `cimt doe
//! merge`, which joins shard directories (refused when their manifests name different
//! plans).

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{CimtError, Result};
use crate::io::report::manifest::Manifest;
use crate::optimize::runner::{RunnerSettings, Shard, merge_results, run_points};
use crate::optimize::score::Scoring;
use crate::optimize::{Evaluator, Plan, doe};

/// The choices of one `cimt doe` run (the command-line switches).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DoeOptions {
    /// Run only the share `K/N` of the points (indices i with i % N == K - 1).
    pub shard: Option<String>,
    /// Continue `results.csv`, skipping the points already in it.
    pub resume: bool,
    /// Draw a progress bar on standard error (on a terminal).
    pub progress: bool,
}

/// The summary of a `cimt doe` run (its `--json` line).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DoeReport {
    /// Points of the design (all shards).
    pub points: usize,
    /// Points evaluated in this run.
    pub evaluated: usize,
    /// Points skipped as already in `results.csv`.
    pub skipped: usize,
    /// Points whose evaluation returned an error.
    pub failed: usize,
    /// Points that did not converge (failed ones included).
    pub not_converged: usize,
    /// The shard `K/N`, if any.
    pub shard: Option<String>,
    /// Index of the best feasible point of this run.
    pub best_index: Option<usize>,
    /// Its weighted objective.
    pub best_objective: Option<f64>,
    /// The results file.
    pub results: String,
}

/// Runs the design of experiments of `plan` (read from `plan_path`) with `evaluator` into
/// the existing directory `output`.
///
/// Errors: a plan without `[doe]`, a bad shard, or `--resume` of a directory written by
/// another plan or shard are bad input.
pub fn run_doe(
    plan: &Plan,
    plan_path: &Path,
    evaluator: &dyn Evaluator,
    output: &Path,
    options: &DoeOptions,
) -> Result<DoeReport> {
    let shard = options.shard.as_deref().map(Shard::parse).transpose()?;
    let designs = doe::designs(&plan.design_space(), plan.doe()?)?;
    let base = super::optimize::texture_base(plan);
    let manifest = Manifest::new(
        "doe",
        plan_path,
        plan,
        base.as_deref(),
        options.shard.clone(),
    )?;
    if options.resume
        && let Some(old) = Manifest::read(output)?
        && (old.plan_md5 != manifest.plan_md5 || old.shard != manifest.shard)
    {
        return Err(CimtError::invalid(
            "--resume",
            output.display(),
            format!(
                "was written by another plan or shard (plan MD5 {}, shard {:?}; now {}, {:?})",
                old.plan_md5, old.shard, manifest.plan_md5, manifest.shard
            ),
        ));
    }
    manifest.write(output)?;
    let settings = RunnerSettings {
        fidelity: plan.doe()?.fidelity,
        resume: options.resume,
        shard,
        stop_after: None,
        progress: options.progress,
    };
    let path = output.join("results.csv");
    let scoring = Scoring::from_plan(plan);
    let s = run_points(&designs, evaluator, &scoring, &path, &settings)?;
    Ok(DoeReport {
        points: designs.len(),
        evaluated: s.evaluated,
        skipped: s.skipped,
        failed: s.failed,
        not_converged: s.not_converged,
        shard: options.shard.clone(),
        best_index: s.best.map(|b| b.0),
        best_objective: s.best.map(|b| b.1),
        results: path.display().to_string(),
    })
}

/// The summary of a `cimt doe merge` (its `--json` line; keys in this order).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MergeReport {
    /// Shard directories merged.
    pub inputs: usize,
    /// The merged results file.
    pub results: String,
    /// Rows in it.
    pub rows: usize,
}

/// The `results.csv` of each shard directory in `dirs`, checked: each must exist and their
/// manifests (where present) must name one plan.
///
/// Errors: a missing file or shards of different plans are bad input.
pub fn shard_results(dirs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let inputs: Vec<PathBuf> = dirs.iter().map(|d| d.join("results.csv")).collect();
    if let Some(p) = inputs.iter().find(|p| !p.exists()) {
        return Err(CimtError::invalid(
            "doe merge",
            p.display(),
            "does not exist (merge takes shard output directories)",
        ));
    }
    let mut plan_md5: Option<(String, &PathBuf)> = None;
    for d in dirs {
        if let Some(man) = Manifest::read(d)? {
            match &plan_md5 {
                None => plan_md5 = Some((man.plan_md5, d)),
                Some((md5, first)) if *md5 != man.plan_md5 => {
                    return Err(CimtError::invalid(
                        "doe merge",
                        format!("{} and {}", first.display(), d.display()),
                        format!(
                            "were run from different plans (plan MD5 {md5} vs {}): not shards \
                             of one DOE",
                            man.plan_md5
                        ),
                    ));
                }
                Some(_) => {}
            }
        }
    }
    Ok(inputs)
}

/// Joins the shard results `inputs` (from [`shard_results`]) into `output/results.csv`
/// (an existing directory), sorted by index.
pub fn merge_shards(inputs: &[PathBuf], output: &Path) -> Result<MergeReport> {
    let out = output.join("results.csv");
    let rows = merge_results(inputs, &out)?;
    Ok(MergeReport {
        inputs: inputs.len(),
        results: out.display().to_string(),
        rows,
    })
}
