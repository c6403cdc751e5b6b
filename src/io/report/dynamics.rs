//! The result files of a gear dynamics run (`cimt dynamics`, and the last dynamics run of
//! `cimt simulate`): `timeseries.csv` and the mesh-force, OLOA and DTE plots.

use std::path::Path;

use crate::error::Result;
use crate::gear::DynamicsResult;
use crate::io::plot::LinePlot;
use crate::io::table::write_table_csv;

use super::write_svg_png;

/// Writes the time series of a dynamics run to `path` (one row per sample: time s, mesh
/// phase, angles rad, displacements m, contact positions m, forces N, DTE m) with `extra`
/// columns (name, one value per sample; NaN past its end) appended.
pub fn write_timeseries(path: &Path, r: &DynamicsResult, extra: &[(&str, &[f64])]) -> Result<()> {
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
    write_table_csv(path, &header, &rows)
}

/// Writes the `mesh_force`, `oloa` and `dte` plots (svg and png) of a dynamics run into
/// `dir` (time in ms, displacements in µm).
pub fn write_plots(dir: &Path, r: &DynamicsResult) -> Result<()> {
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
    write_svg_png(
        dir,
        vec![("mesh_force", force), ("oloa", oloa), ("dte", dte)],
    )
}
