//! `results.csv` of `cimt sweep` (index, the swept fields, the metric columns, seconds,
//! error; streamed row by row as points finish, then rewritten sorted by index) and the
//! `sweep_<metric>.svg/.png` plots against the first numeric field.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::coupled::CoupledMetrics;
use crate::coupled::sweep::SweepPlan;
use crate::error::{CimtError, Result};
use crate::io::atomic::write_atomic;
use crate::io::plot::LinePlot;

use super::{csv_error, write_svg_png};

/// The metric columns of a row, in order (after the index and the fields).
pub const METRICS: [&str; 23] = [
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

/// The [`METRICS`] cells of a point's metrics (SI units as in `summary.json`; a missing
/// scuffing safety as NaN).
pub fn metric_cells(m: &CoupledMetrics) -> Vec<String> {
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

/// The [`METRICS`] cells of a point that failed: `converged` false, the others empty.
pub fn failed_cells() -> Vec<String> {
    let mut v = vec!["false".to_string()];
    v.extend(std::iter::repeat_n(String::new(), METRICS.len() - 1));
    v
}

/// The cell of a swept field's value (strings without quotes).
pub fn field_cell(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The header of `results.csv` of `plan`.
pub fn header(plan: &SweepPlan) -> Vec<String> {
    let mut header = vec!["index".to_string()];
    header.extend(plan.fields.iter().map(|f| f.name.clone()));
    header.extend(METRICS.iter().map(|s| s.to_string()));
    // The grid of the point (texture-following unless `[solver] nx` is stated).
    header.push("nodes".into());
    header.push("seconds".into());
    header.push("error".into());
    header
}

/// `results.csv` of a sweep while it runs: rows appended and flushed as points finish (from
/// any thread), so a killed sweep keeps them.
pub struct ResultsCsv {
    path: PathBuf,
    header: Vec<String>,
    writer: Mutex<csv::Writer<File>>,
}

impl ResultsCsv {
    /// Creates `path` and writes `header`.
    ///
    /// Errors: [`CimtError::Io`] naming the path.
    pub fn create(path: &Path, header: Vec<String>) -> Result<Self> {
        let file = File::create(path).map_err(|e| CimtError::io(path, e))?;
        let mut writer = csv::Writer::from_writer(file);
        writer
            .write_record(&header)
            .map_err(|e| csv_error(path, e))?;
        Ok(ResultsCsv {
            path: path.to_path_buf(),
            header,
            writer: Mutex::new(writer),
        })
    }

    /// Appends one row and flushes; a failure to write is not an error of the sweep (the
    /// sorted rewrite of [`Self::finish`] writes every row again).
    pub fn append(&self, row: &[String]) {
        if let Ok(mut w) = self.writer.lock() {
            let _ = w
                .write_record(row)
                .and_then(|_| w.flush().map_err(Into::into));
        }
    }

    /// Rewrites the file atomically with the header and `rows` (sorted by index).
    pub fn finish(self, rows: &[Vec<String>]) -> Result<()> {
        drop(self.writer);
        let mut sorted = csv::Writer::from_writer(Vec::new());
        let fail = |e| csv_error(&self.path, e);
        sorted.write_record(&self.header).map_err(fail)?;
        for r in rows {
            sorted.write_record(r).map_err(fail)?;
        }
        let bytes = sorted
            .into_inner()
            .map_err(|e| CimtError::io(&self.path, e.into_error()))?;
        write_atomic(&self.path, |w| w.write_all(&bytes))
    }
}

/// Plots of the main metrics against the first numeric field of `plan`, one series per
/// combination of the other fields (`rows` as in `results.csv`); nothing when no field is
/// numeric.
pub fn write_plots(dir: &Path, plan: &SweepPlan, rows: &[Vec<String>]) -> Result<()> {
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
        write_svg_png(dir, vec![(&format!("sweep_{metric}"), plot)])?;
    }
    Ok(())
}
