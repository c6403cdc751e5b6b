//! `cimt sweep`'s run: every point of a sweep plan through the coupled simulation, in
//! parallel, one summary row per point in `results.csv` (written as each point finishes,
//! sorted at the end) and plots of the swept summaries.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::coupled::sweep::{SweepPlan, describe};
use crate::coupled::{CoupledMetrics, LineTehlOptions, simulate_problem};
use crate::error::{CimtError, Result};
use crate::gear::GearPair;
use crate::io::report::sweep::{
    ResultsCsv, failed_cells, field_cell, header, metric_cells, write_plots,
};

/// A finished sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRun {
    /// Points run.
    pub points: usize,
    /// Points that failed or did not converge.
    pub failed: usize,
    /// The results file.
    pub results: PathBuf,
}

/// Runs every point of `plan`, `jobs` at once (each point's positions run in parallel too),
/// into the existing directory `output`; `progress` is called with each finished point's
/// description.
///
/// Errors: `jobs` = 0 (field `jobs`); a point that fails is a row with its error, not an
/// error of the sweep.
pub fn run_sweep(
    plan: &SweepPlan,
    output: &Path,
    jobs: usize,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<SweepRun> {
    if jobs == 0 {
        return Err(CimtError::invalid("jobs", 0, "must be >= 1"));
    }
    let points = plan.points();
    let path = output.join("results.csv");
    let csv = ResultsCsv::create(&path, header(plan))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| CimtError::Numerical(format!("building the thread pool: {e}")))?;
    let rows: Vec<Vec<String>> = pool.install(|| {
        points
            .par_iter()
            .enumerate()
            .map(|(i, p)| {
                let started = std::time::Instant::now();
                let mut row = vec![i.to_string()];
                row.extend(p.iter().map(|(_, v)| field_cell(v)));
                let mut nodes = None;
                let mut why_not = None;
                let outcome = plan.problem_at(p).and_then(|problem| {
                    let pair = GearPair::new(problem.gear_pair_spec()?)?;
                    let options = LineTehlOptions::of(&problem);
                    nodes = Some(options.nodes);
                    let r = simulate_problem(&problem, options, plan.positions, &|_| {})?;
                    why_not = r
                        .non_convergence(problem.solver.coupling_tolerance)
                        .map(|w| format!("not converged: {w}"));
                    Ok(CoupledMetrics::of(
                        &r,
                        &pair,
                        problem.lubricant.temperature,
                        problem.lubricant.scuffing_temperature,
                    ))
                });
                match &outcome {
                    Ok(m) => row.extend(metric_cells(m)),
                    Err(_) => row.extend(failed_cells()),
                }
                row.push(nodes.map(|n| n.to_string()).unwrap_or_default());
                row.push(started.elapsed().as_secs_f64().to_string());
                // The error column: the point's error, or why its run did not converge.
                row.push(match &outcome {
                    Err(e) => e.to_string(),
                    Ok(_) => why_not.unwrap_or_default(),
                });
                csv.append(&row);
                progress(&describe(p));
                row
            })
            .collect()
    });
    csv.finish(&rows)?;
    write_plots(output, plan, &rows)?;
    let failed = rows
        .iter()
        .filter(|r| r[plan.fields.len() + 1] != "true")
        .count();
    Ok(SweepRun {
        points: rows.len(),
        failed,
        results: path,
    })
}
