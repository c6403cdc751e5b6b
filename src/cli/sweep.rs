//! `cimt sweep`: a parameter sweep of the coupled simulation, run in parallel, one summary
//! row per point in `results.csv` (written as each point finishes) and plots of the swept
//! summaries.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use cimt::coupled::sweep::{SweepPlan, describe};
use cimt::coupled::{CoupledMetrics, LineTehlOptions, simulate_problem};
use cimt::gear::GearPair;
use cimt::io::plot::LinePlot;

use super::{RunFailed, UsageError};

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

/// The metric columns of a row, in order.
const METRICS: [&str; 23] = [
    "converged",
    "coupling_iterations",
    "mean_friction",
    "mean_friction_force",
    "oloa_rms",
    "loa_rms",
    "dmf_max",
    "dmf_mean",
    "contact_load_ratio_mean",
    "h_min_min",
    "flash_temperature_max",
    "max_contact_temperature",
    "scuffing_safety_min",
    "damping_A",
    "damping_B",
    "damping_C",
    "damping_D",
    "damping_E",
    "friction_A",
    "friction_B",
    "friction_C",
    "friction_D",
    "friction_E",
];

fn metric_cells(m: &CoupledMetrics) -> Vec<String> {
    let mut v = vec![m.converged.to_string(), m.coupling_iterations.to_string()];
    for x in [
        m.mean_friction,
        m.mean_friction_force,
        m.oloa_rms,
        m.loa_rms,
        m.dmf_max,
        m.dmf_mean,
        m.contact_load_ratio_mean,
        m.h_min_min,
        m.flash_temperature_max,
        m.max_contact_temperature,
        m.scuffing_safety_min.unwrap_or(f64::NAN),
    ] {
        v.push(x.to_string());
    }
    v.extend(m.damping_at.iter().map(|x| x.to_string()));
    v.extend(m.friction_at.iter().map(|x| x.to_string()));
    v
}

fn cell(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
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
    if args.jobs == 0 {
        return Err(UsageError("invalid --jobs = 0: must be >= 1".into()).into());
    }
    let plan = SweepPlan::load(&args.plan)?;
    let points = plan.points();
    std::fs::create_dir_all(&args.output).map_err(|e| {
        UsageError(format!(
            "cannot create -o/--output {}: {e}",
            args.output.display()
        ))
    })?;
    let mut header = vec!["index".to_string()];
    header.extend(plan.fields.iter().map(|f| f.name.clone()));
    header.extend(METRICS.iter().map(|s| s.to_string()));
    header.push("seconds".into());
    header.push("error".into());
    let path = args.output.join("results.csv");
    let file =
        std::fs::File::create(&path).with_context(|| format!("creating {}", path.display()))?;
    let writer = Mutex::new(csv::Writer::from_writer(file));
    writer
        .lock()
        .map_err(|_| anyhow::anyhow!("results writer poisoned"))?
        .write_record(&header)?;
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(points.len() as u64).with_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} points  {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        )
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs)
        .build()?;
    let rows: Vec<Vec<String>> = pool.install(|| {
        points
            .par_iter()
            .enumerate()
            .map(|(i, p)| {
                let started = std::time::Instant::now();
                let mut row = vec![i.to_string()];
                row.extend(p.iter().map(|(_, v)| cell(v)));
                let outcome = plan.problem_at(p).and_then(|problem| {
                    let pair = GearPair::new(problem.gear_pair_spec()?)?;
                    let r = simulate_problem(
                        &problem,
                        LineTehlOptions::of(&problem),
                        plan.positions,
                        &|_| {},
                    )?;
                    Ok(CoupledMetrics::of(
                        &r,
                        &pair,
                        problem.lubricant.temperature,
                        problem.lubricant.scuffing_temperature,
                    ))
                });
                match &outcome {
                    Ok(m) => row.extend(metric_cells(m)),
                    Err(_) => {
                        row.push("false".into());
                        row.extend(std::iter::repeat_n(String::new(), METRICS.len() - 1));
                    }
                }
                row.push(started.elapsed().as_secs_f64().to_string());
                row.push(
                    outcome
                        .as_ref()
                        .err()
                        .map(|e| e.to_string())
                        .unwrap_or_default(),
                );
                if let Ok(mut w) = writer.lock() {
                    // Written and flushed as each point finishes: a killed sweep keeps them.
                    let _ = w
                        .write_record(&row)
                        .and_then(|_| w.flush().map_err(Into::into));
                }
                bar.inc(1);
                bar.set_message(describe(p));
                row
            })
            .collect()
    });
    bar.finish_and_clear();
    drop(writer);
    // Rewrite sorted by index (rows finish out of order).
    let mut sorted = csv::Writer::from_writer(Vec::new());
    sorted.write_record(&header)?;
    for r in &rows {
        sorted.write_record(r)?;
    }
    let bytes = sorted.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?;
    cimt::io::write_atomic(&path, |w| w.write_all(&bytes))?;
    write_plots(&args.output, &plan, &rows)?;
    let failed = rows
        .iter()
        .filter(|r| r[plan.fields.len() + 1] != "true")
        .count();
    eprintln!(
        "{} points, {} converged; wrote {}",
        rows.len(),
        rows.len() - failed,
        path.display()
    );
    if failed > 0 {
        return Err(RunFailed(format!(
            "{failed} of {} sweep points did not converge (see the converged and error columns)",
            rows.len()
        ))
        .into());
    }
    Ok(())
}

/// Plots of the main metrics against the first numeric field, one series per combination of
/// the other fields.
fn write_plots(dir: &Path, plan: &SweepPlan, rows: &[Vec<String>]) -> anyhow::Result<()> {
    let nf = plan.fields.len();
    let Some(xf) = plan.fields.iter().position(|f| {
        f.values
            .iter()
            .all(|v| v.as_float().is_some() || v.as_integer().is_some())
    }) else {
        return Ok(());
    };
    let col = |m: &str| nf + 1 + METRICS.iter().position(|x| *x == m).unwrap_or(0);
    let xs: Vec<f64> = plan.fields[xf]
        .values
        .iter()
        .map(|v| {
            v.as_float()
                .or_else(|| v.as_integer().map(|i| i as f64))
                .unwrap_or(f64::NAN)
        })
        .collect();
    let xname = &plan.fields[xf].name;
    for (metric, label) in [
        ("mean_friction", "mean |mu|"),
        ("oloa_rms", "OLOA rms (m)"),
        ("damping_C", "C_m at the pitch point (N s/m)"),
        ("contact_load_ratio_mean", "asperity load ratio"),
        ("flash_temperature_max", "max flash temperature rise (K)"),
    ] {
        let mut plot = LinePlot::new(format!("{metric} over {xname}"), xname, label, xs.clone());
        // Group rows by the other fields' values.
        let mut groups: Vec<(String, Vec<f64>)> = Vec::new();
        for r in rows {
            let key: Vec<String> = (0..nf)
                .filter(|&k| k != xf)
                .map(|k| format!("{} = {}", plan.fields[k].name, r[k + 1]))
                .collect();
            let key = if key.is_empty() {
                metric.to_string()
            } else {
                key.join(", ")
            };
            let xi = r[xf + 1]
                .parse::<f64>()
                .ok()
                .and_then(|v| xs.iter().position(|x| (x - v).abs() <= 1e-12 * x.abs()));
            let y = r[col(metric)].parse::<f64>().unwrap_or(f64::NAN);
            let g = match groups.iter().position(|g| g.0 == key) {
                Some(g) => g,
                None => {
                    groups.push((key, vec![f64::NAN; xs.len()]));
                    groups.len() - 1
                }
            };
            if let Some(xi) = xi {
                groups[g].1[xi] = y;
            }
        }
        for (k, v) in groups {
            plot = plot.with_series(k, v);
        }
        cimt::io::plot::line_plot_svg(&dir.join(format!("sweep_{metric}.svg")), &plot)?;
        cimt::io::plot::line_plot_png(&dir.join(format!("sweep_{metric}.png")), &plot)?;
    }
    Ok(())
}
