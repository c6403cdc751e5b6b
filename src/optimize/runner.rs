//! The batch runner: evaluates a list of design points in parallel (rayon) and appends one row
//! per finished point to `results.csv`, flushed after each row, so a killed run loses at most
//! the points in flight.
//!
//! Rows may finish out of order; each carries its point `index`, and the file is rewritten
//! sorted by index when the run ends. `resume` skips the indices already in the file (a
//! truncated last line from a kill is dropped first); a [`Shard`] `K/N` runs the indices
//! `i` with `i % N == K - 1`; [`merge_results`] joins shard files into one sorted,
//! de-duplicated table.
//!
//! Columns: `index, pattern, <variables>, <objectives>, margin:<constraint>..., converged,
//! seconds`. Numbers are written in Rust's shortest round-trip form; a variable that does not
//! apply to the row's pattern, and the objectives of a failed evaluation, are empty.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use crate::error::{CimtError, Result};
use crate::optimize::evaluator::{Evaluation, Evaluator, Fidelity};
use crate::optimize::progress::Progress;
use crate::optimize::score::{Score, Scoring};
use crate::optimize::space::Design;

/// The columns of a result table (`results.csv`, `history.csv`).
#[derive(Debug, Clone, PartialEq)]
pub struct ResultColumns {
    /// Variable names, in space order.
    pub variables: Vec<String>,
    /// Objective names.
    pub objectives: Vec<String>,
    /// Constraint names (written as `margin:<name>`).
    pub constraints: Vec<String>,
}

impl ResultColumns {
    /// The columns of a plan's scoring.
    pub fn from_scoring(s: &Scoring) -> Self {
        ResultColumns {
            variables: s.space.variables.iter().map(|v| v.name.clone()).collect(),
            objectives: s.objective_columns(),
            constraints: s.constraint_columns(),
        }
    }

    /// Header of the design part: `pattern, <variables>, <objectives>, margin:<c>...`.
    pub fn header(&self) -> Vec<String> {
        let mut h = vec!["pattern".to_string()];
        h.extend(self.variables.iter().cloned());
        h.extend(self.objectives.iter().cloned());
        h.extend(self.constraints.iter().map(|c| format!("margin:{c}")));
        h
    }

    /// Cells of the design part of a row (same order as [`ResultColumns::header`]).
    pub fn cells(
        &self,
        design: &Design,
        e: Option<&Evaluation>,
        score: Option<&Score>,
    ) -> Vec<String> {
        let mut row = vec![design.pattern.clone().unwrap_or_default()];
        for v in &self.variables {
            row.push(design.value(v).map(|x| x.to_string()).unwrap_or_default());
        }
        for o in &self.objectives {
            row.push(
                e.and_then(|e| e.objectives.get(o))
                    .map(|x| x.to_string())
                    .unwrap_or_default(),
            );
        }
        for c in &self.constraints {
            row.push(
                score
                    .and_then(|s| s.margins.iter().find(|(n, _)| n == c))
                    .map(|(_, m)| m.to_string())
                    .unwrap_or_default(),
            );
        }
        row
    }

    /// The full `results.csv` header.
    pub fn results_header(&self) -> Vec<String> {
        let mut h = vec!["index".to_string()];
        h.extend(self.header());
        h.push("converged".into());
        h.push("seconds".into());
        h
    }
}

/// A CSV table held as text, the first column an integer index.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ResultTable {
    /// Column names.
    pub header: Vec<String>,
    /// Rows (same length as the header).
    pub rows: Vec<Vec<String>>,
}

impl ResultTable {
    /// Reads a result file. Rows with the wrong number of fields or a non-integer index (a
    /// line cut by a kill) are dropped.
    pub fn read(path: &Path) -> Result<ResultTable> {
        let file = File::open(path).map_err(|e| CimtError::io(path, e))?;
        let mut reader = csv::ReaderBuilder::new().flexible(true).from_reader(file);
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| format_err(path, e))?
            .iter()
            .map(str::to_string)
            .collect();
        let mut rows = Vec::new();
        for rec in reader.records() {
            let Ok(rec) = rec else { continue };
            if rec.len() != header.len()
                || rec.get(0).and_then(|s| s.parse::<usize>().ok()).is_none()
            {
                continue;
            }
            rows.push(rec.iter().map(str::to_string).collect());
        }
        Ok(ResultTable { header, rows })
    }

    /// The index of a row.
    pub fn index(row: &[String]) -> usize {
        row[0].parse().expect("rows are checked on reading")
    }

    /// Sorts by index and keeps the first row of each index.
    pub fn sort_dedup(&mut self) {
        self.rows.sort_by_key(|r| Self::index(r));
        self.rows.dedup_by_key(|r| Self::index(r));
    }

    /// Writes the table atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&self.header)
            .map_err(|e| format_err(path, e))?;
        for r in &self.rows {
            w.write_record(r).map_err(|e| format_err(path, e))?;
        }
        let bytes = w.into_inner().map_err(|e| CimtError::Format {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        crate::io::write_bytes_atomic(path, &bytes)
    }
}

fn format_err(path: &Path, e: csv::Error) -> CimtError {
    CimtError::Format {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// A deterministic share `K/N` of a plan: the indices `i` with `i % N == K - 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Shard number, 1-based.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl Shard {
    /// Parses `K/N` (1 <= K <= N); the error names `--shard`.
    pub fn parse(s: &str) -> Result<Shard> {
        let bad = || CimtError::invalid("--shard", s, "K/N with integers 1 <= K <= N, e.g. 2/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// True if point `i` belongs to this shard.
    pub fn contains(self, i: usize) -> bool {
        i % self.n == self.k - 1
    }
}

/// Settings of [`run_points`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunnerSettings {
    /// Model fidelity of the evaluations.
    pub fidelity: Fidelity,
    /// Skip the indices already in the output file (else the file must not exist).
    pub resume: bool,
    /// Run only this share of the points.
    pub shard: Option<Shard>,
    /// Stop after this many points have been started in this run (for tests of
    /// kill-and-resume; `None`: all).
    pub stop_after: Option<usize>,
    /// Show a progress bar on standard error (only drawn on a terminal).
    pub progress: bool,
}

/// What a [`run_points`] call did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Points evaluated in this run.
    pub evaluated: usize,
    /// Points skipped because they were already in the file.
    pub skipped: usize,
    /// Points whose evaluation returned an error (written with empty objectives).
    pub failed: usize,
    /// Points that did not converge (failed ones included).
    pub not_converged: usize,
    /// Points of this shard not run because of `stop_after`.
    pub remaining: usize,
    /// The best feasible row of this run: `(index, weighted objective)`.
    pub best: Option<(usize, f64)>,
    /// The output file.
    pub path: PathBuf,
}

/// Evaluates `designs` (index = position) into the result file `path` (see the module doc).
pub fn run_points(
    designs: &[Design],
    evaluator: &dyn Evaluator,
    scoring: &Scoring,
    path: &Path,
    settings: &RunnerSettings,
) -> Result<RunSummary> {
    let columns = ResultColumns::from_scoring(scoring);
    let header = columns.results_header();
    let mut done = std::collections::BTreeSet::new();
    if path.exists() {
        if !settings.resume {
            return Err(CimtError::invalid(
                "--resume",
                "(not given)",
                format!(
                    "{} exists: pass --resume to continue it, or choose another output directory",
                    path.display()
                ),
            ));
        }
        let mut table = ResultTable::read(path)?;
        if table.header != header {
            return Err(CimtError::Format {
                path: path.display().to_string(),
                message: format!(
                    "its columns [{}] are not those of this plan [{}]; it was written by another plan",
                    table.header.join(","),
                    header.join(",")
                ),
            });
        }
        table.rows.retain(|r| ResultTable::index(r) < designs.len());
        done.extend(table.rows.iter().map(|r| ResultTable::index(r)));
        // Rewrite without any cut last line, then append.
        table.write(path)?;
    } else {
        ResultTable {
            header: header.clone(),
            rows: vec![],
        }
        .write(path)?;
    }
    let file = std::fs::OpenOptions::new()
        .append(true)
        .open(path)
        .map_err(|e| CimtError::io(path, e))?;
    let writer = Mutex::new(
        csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(file),
    );
    let todo: Vec<usize> = (0..designs.len())
        .filter(|&i| settings.shard.is_none_or(|s| s.contains(i)))
        .filter(|i| !done.contains(i))
        .collect();
    let skipped = (0..designs.len())
        .filter(|&i| settings.shard.is_none_or(|s| s.contains(i)) && done.contains(&i))
        .count();
    let limit = settings.stop_after.unwrap_or(usize::MAX);
    let started = AtomicUsize::new(0);
    let progress = Progress::new(todo.len().min(limit), "doe", settings.progress);
    let best: Mutex<Option<(usize, f64)>> = Mutex::new(None);
    let failed = AtomicUsize::new(0);
    let not_converged = AtomicUsize::new(0);
    let write_error: Mutex<Option<CimtError>> = Mutex::new(None);
    todo.par_iter().for_each(|&i| {
        if started.fetch_add(1, Ordering::SeqCst) >= limit {
            return;
        }
        let design = &designs[i];
        let t0 = std::time::Instant::now();
        let outcome = evaluator.evaluate(design, settings.fidelity);
        let (eval, score) = match &outcome {
            Ok(e) => (Some(e), Some(scoring.score(design, e))),
            Err(_) => {
                failed.fetch_add(1, Ordering::SeqCst);
                (None, None)
            }
        };
        let converged = eval.is_some_and(|e| e.converged);
        if !converged {
            not_converged.fetch_add(1, Ordering::SeqCst);
        }
        let seconds = eval.map_or(t0.elapsed().as_secs_f64(), |e| e.seconds);
        let mut row = vec![i.to_string()];
        row.extend(columns.cells(design, eval, score.as_ref()));
        row.push(converged.to_string());
        row.push(seconds.to_string());
        let current_best = {
            let mut b = best.lock().expect("no panics while holding the lock");
            if let Some(s) = &score
                && s.feasible
                && b.is_none_or(|(_, f)| s.objective < f)
            {
                *b = Some((i, s.objective));
            }
            b.map(|(_, f)| f)
        };
        {
            let mut w = writer.lock().expect("no panics while holding the lock");
            let r = w
                .write_record(&row)
                .and_then(|_| w.flush().map_err(csv::Error::from));
            if let Err(e) = r {
                write_error
                    .lock()
                    .expect("no panics while holding the lock")
                    .get_or_insert(format_err(path, e));
            }
        }
        progress.step(current_best);
    });
    progress.finish();
    drop(writer);
    if let Some(e) = write_error.into_inner().expect("lock not poisoned") {
        return Err(e);
    }
    let mut table = ResultTable::read(path)?;
    table.sort_dedup();
    table.write(path)?;
    let evaluated = todo.len().min(limit);
    Ok(RunSummary {
        evaluated,
        skipped,
        failed: failed.into_inner(),
        not_converged: not_converged.into_inner(),
        remaining: todo.len() - evaluated,
        best: best.into_inner().expect("lock not poisoned"),
        path: path.to_path_buf(),
    })
}

/// Joins result files (e.g. the shards' `results.csv`) into `output`, sorted by index, one
/// row per index (the first file's row wins). All inputs must have the same columns. Returns
/// the number of rows written.
pub fn merge_results(inputs: &[PathBuf], output: &Path) -> Result<usize> {
    let mut merged: Option<ResultTable> = None;
    for p in inputs {
        let t = ResultTable::read(p)?;
        match &mut merged {
            None => merged = Some(t),
            Some(m) => {
                if m.header != t.header {
                    return Err(CimtError::Format {
                        path: p.display().to_string(),
                        message: format!(
                            "its columns differ from those of {}: not a shard of the same plan",
                            inputs[0].display()
                        ),
                    });
                }
                m.rows.extend(t.rows);
            }
        }
    }
    let mut m = merged
        .ok_or_else(|| CimtError::invalid("merge inputs", "(none)", "at least one result file"))?;
    m.sort_dedup();
    m.write(output)?;
    Ok(m.rows.len())
}
