//! The result files of the command-line runs, one module per command: what each run writes
//! into its output directory, with the file names, CSV columns and JSON keys the interface
//! documents (`docs/interface.md`).
//!
//! * [`manifest`]: `manifest.json` of `cimt optimize` and `cimt doe` (plan and problem MD5);
//! * [`history`]: `history.csv` of `cimt optimize`, one row per evaluation, flushed as made;
//! * [`optimize`]: `pareto.csv`, the convergence, Pareto and response-surface slice plots;
//! * [`simulate`]: `positions.csv`, the plots and `manifest.json` of `cimt simulate`;
//! * [`dynamics`]: `timeseries.csv` and the mesh-force, OLOA and DTE plots of a dynamics run;
//! * [`sweep`]: `results.csv` of `cimt sweep` (streamed, then sorted) and its plots;
//! * [`ehl`]: `cimt ehl --fields`: the film fields of a line or area solution and their plots.
//!
//! The writers take finished results and only write them; they compute nothing but unit
//! conversions for the plot axes (m to µm or mm, s to ms, Pa to GPa).

pub mod dynamics;
pub mod ehl;
pub mod history;
pub mod manifest;
pub mod optimize;
pub mod simulate;
pub mod sweep;

use std::path::Path;

use crate::error::Result;
use crate::io::plot::{LinePlot, line_plot_png, line_plot_svg};

/// Writes each `(name, plot)` as `dir/name.svg` and `dir/name.png`.
pub fn write_svg_png(dir: &Path, plots: Vec<(&str, LinePlot)>) -> Result<()> {
    for (name, plot) in plots {
        line_plot_svg(&dir.join(format!("{name}.svg")), &plot)?;
        line_plot_png(&dir.join(format!("{name}.png")), &plot)?;
    }
    Ok(())
}

/// A `csv` error as the [`crate::CimtError::Io`] of `path`.
pub(crate) fn csv_error(path: &Path, e: csv::Error) -> crate::CimtError {
    crate::CimtError::io(path, std::io::Error::other(e))
}
