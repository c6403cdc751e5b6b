//! `cimt dynamics`: the dry 6-DoF dynamics run (constant Coulomb friction), with summary JSON,
//! time series CSV and plots.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use serde::Serialize;

use cimt::gear::{
    DynamicsResult, DynamicsSummary, FrictionModel, GearDynamics, GearPair, ModalResult,
    modal_analysis,
};
use cimt::io::plot::LinePlot;
use cimt::problem::Problem;

use super::{RunFailed, UsageError};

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

/// `summary.json` of `cimt dynamics`.
#[derive(Debug, Serialize)]
struct Summary<'a> {
    converged: bool,
    periods: usize,
    periodicity_residual: f64,
    periodic_tolerance: f64,
    mesh_frequency: f64,
    k_mean: f64,
    friction_coefficient: f64,
    oloa_rms: f64,
    loa_rms: f64,
    dmf_max: f64,
    dmf_mean: f64,
    summary: &'a DynamicsSummary,
    modal: &'a ModalResult,
    seconds: f64,
}

/// Runs `cimt dynamics`.
pub fn run(args: &DynamicsArgs) -> anyhow::Result<()> {
    if !(args.mu.is_finite() && (0.0..=1.0).contains(&args.mu)) {
        return Err(UsageError(format!("invalid --mu = {}: must lie in [0, 1]", args.mu)).into());
    }
    let started = std::time::Instant::now();
    let problem = Problem::load(&args.problem)?;
    let pair = GearPair::new(problem.gear_pair_spec()?)?;
    let friction = if args.mu > 0.0 {
        FrictionModel::Coulomb { mu: args.mu }
    } else {
        FrictionModel::None
    };
    let model = GearDynamics::new(pair, problem.dynamics_spec(friction)?)?;
    let modal = modal_analysis(&model)?;
    let result = model.simulate(&problem.dynamics_settings())?;
    std::fs::create_dir_all(&args.output).map_err(|e| {
        UsageError(format!(
            "cannot create -o/--output {}: {e}",
            args.output.display()
        ))
    })?;
    let s = &result.summary;
    let summary = Summary {
        converged: result.converged,
        periods: result.periods,
        periodicity_residual: result
            .periodicity_residuals
            .last()
            .copied()
            .unwrap_or(f64::NAN),
        periodic_tolerance: result.periodic_tolerance,
        mesh_frequency: result.mesh_frequency,
        k_mean: result.k_mean,
        friction_coefficient: args.mu,
        oloa_rms: s.x_p.rms,
        loa_rms: s.y_p.rms,
        dmf_max: s.force_total.max,
        dmf_mean: s.force_total.mean,
        summary: s,
        modal: &modal,
        seconds: started.elapsed().as_secs_f64(),
    };
    cimt::io::write_json_atomic(&args.output.join("summary.json"), &summary)?;
    write_timeseries(&args.output.join("timeseries.csv"), &result, &[])?;
    write_plots(&args.output, &result)?;
    if args.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        eprintln!(
            "{} after {} mesh periods: OLOA rms {:.4e} m, LOA rms {:.4e} m, mesh force {:.1} N mean, \
             {:.1} N max; wrote {}",
            if result.converged {
                "periodic"
            } else {
                "NOT periodic"
            },
            result.periods,
            s.x_p.rms,
            s.y_p.rms,
            s.force_total.mean,
            s.force_total.max,
            args.output.display()
        );
    }
    if !result.converged {
        return Err(RunFailed(format!(
            "the response did not become periodic within {} mesh periods",
            result.periods
        ))
        .into());
    }
    Ok(())
}

/// Writes the time series of a dynamics run (one row per sample) with `extra` columns
/// (name, one value per sample) appended.
pub(super) fn write_timeseries(
    path: &Path,
    r: &DynamicsResult,
    extra: &[(&str, &[f64])],
) -> anyhow::Result<()> {
    let t = &r.series;
    let mut header = vec![
        "time",
        "phase",
        "theta_p",
        "theta_g",
        "x_p",
        "y_p",
        "x_g",
        "y_g",
        "s_1",
        "s_2",
        "F_T_1",
        "F_T_2",
        "F_T",
        "friction_1",
        "friction_2",
        "dte",
    ];
    header.extend(extra.iter().map(|e| e.0));
    let rows: Vec<Vec<f64>> = (0..t.time.len())
        .map(|i| {
            let mut row = vec![
                t.time[i],
                t.phase[i],
                t.theta_p[i],
                t.theta_g[i],
                t.x_p[i],
                t.y_p[i],
                t.x_g[i],
                t.y_g[i],
                t.s[0][i],
                t.s[1][i],
                t.force[0][i],
                t.force[1][i],
                t.force_total[i],
                t.friction[0][i],
                t.friction[1][i],
                t.dte[i],
            ];
            row.extend(
                extra
                    .iter()
                    .map(|e| e.1.get(i).copied().unwrap_or(f64::NAN)),
            );
            row
        })
        .collect();
    cimt::io::table::write_table_csv(path, &header, &rows)
        .with_context(|| format!("writing {}", path.display()))
}

/// Writes the mesh-force, OLOA and DTE plots (svg and png) of a dynamics run into `dir`.
pub(super) fn write_plots(dir: &Path, r: &DynamicsResult) -> anyhow::Result<()> {
    let t = &r.series;
    let ms: Vec<f64> = t.time.iter().map(|x| x * 1e3).collect();
    let force = LinePlot::new("Dynamic mesh force", "time (ms)", "force (N)", ms.clone())
        .with_series("total", t.force_total.clone())
        .with_series("pair 1", t.force[0].clone())
        .with_series("pair 2", t.force[1].clone());
    let um = |v: &[f64]| v.iter().map(|x| x * 1e6).collect::<Vec<f64>>();
    let oloa = LinePlot::new(
        "Off-line-of-action displacement",
        "time (ms)",
        "x (µm)",
        ms.clone(),
    )
    .with_series("pinion", um(&t.x_p))
    .with_series("gear", um(&t.x_g));
    let dte = LinePlot::new("Dynamic transmission error", "time (ms)", "DTE (µm)", ms)
        .with_series("DTE", um(&t.dte));
    for (name, plot) in [("mesh_force", force), ("oloa", oloa), ("dte", dte)] {
        cimt::io::plot::line_plot_svg(&dir.join(format!("{name}.svg")), &plot)?;
        cimt::io::plot::line_plot_png(&dir.join(format!("{name}.png")), &plot)?;
    }
    Ok(())
}
