//! `history.csv` of `cimt optimize`: one row per evaluation (number, phase, fidelity, grid
//! refinement over the search grid, grid nodes along x, the design and result columns, objective, cost, feasible, converged, seconds, error), written
//! and flushed as each evaluation is made, so a killed run keeps its history.

use std::fs::File;
use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::io::table::format_number;
use crate::optimize::Record;
use crate::optimize::runner::ResultColumns;

use super::csv_error;

/// The `history.csv` writer of an optimization run.
pub struct HistoryCsv {
    path: PathBuf,
    writer: csv::Writer<File>,
    columns: ResultColumns,
    error: Option<csv::Error>,
}

impl HistoryCsv {
    /// Creates `path` and writes the header of `columns`.
    ///
    /// Errors: [`crate::CimtError::Io`] naming the path.
    pub fn create(path: &Path, columns: ResultColumns) -> Result<Self> {
        let fail = |e| csv_error(path, e);
        let mut writer = csv::Writer::from_path(path).map_err(fail)?;
        let mut header = vec![
            "evaluation".to_string(),
            "phase".into(),
            "fidelity".into(),
            "refinement".into(),
            "nodes".into(),
        ];
        header.extend(columns.header());
        header.extend(
            [
                "objective",
                "cost",
                "feasible",
                "converged",
                "seconds",
                "error",
            ]
            .iter()
            .map(|s| s.to_string()),
        );
        writer.write_record(&header).map_err(fail)?;
        writer.flush().map_err(|e| crate::CimtError::io(path, e))?;
        Ok(HistoryCsv {
            path: path.to_path_buf(),
            writer,
            columns,
            error: None,
        })
    }

    /// Appends the row of `r` and flushes; the first failure is kept for [`Self::finish`]
    /// (the optimizer's callback cannot fail).
    pub fn row(&mut self, r: &Record) {
        let mut row = vec![
            r.number.to_string(),
            r.phase.name().to_string(),
            r.fidelity.name().to_string(),
            crate::optimize::evaluator::refinement_factor(r.level).to_string(),
            r.evaluation
                .as_ref()
                .and_then(|e| e.nodes)
                .map(|n| n.to_string())
                .unwrap_or_default(),
        ];
        row.extend(
            self.columns
                .cells(&r.design, r.evaluation.as_ref(), Some(&r.score)),
        );
        row.push(format_number(r.score.objective));
        row.push(format_number(r.score.cost));
        row.push(r.score.feasible.to_string());
        row.push(
            r.evaluation
                .as_ref()
                .is_some_and(|e| e.converged)
                .to_string(),
        );
        row.push(format_number(
            r.evaluation.as_ref().map_or(0.0, |e| e.seconds),
        ));
        row.push(r.error.clone().unwrap_or_default());
        let res = self
            .writer
            .write_record(&row)
            .and_then(|_| self.writer.flush().map_err(csv::Error::from));
        if let Err(e) = res {
            self.error.get_or_insert(e);
        }
    }

    /// The first write failure of the run, if any, as [`crate::CimtError::Io`] naming the
    /// file.
    pub fn finish(mut self) -> Result<()> {
        match self.error.take() {
            Some(e) => Err(csv_error(&self.path, e)),
            None => Ok(()),
        }
    }
}
