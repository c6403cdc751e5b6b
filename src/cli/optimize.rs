//! `cimt optimize`: search a plan's design space for the best texture and export it.
//!
//! Writes into `-o DIR`: `manifest.json` (plan and problem files with their MD5, seeds,
//! crate version), `history.csv` (one row per evaluation, flushed as it is made),
//! `best.json`, `pareto.csv` (Pareto mode), `convergence.png` (best-so-far feasible
//! objective against the evaluation number), `pareto.png` (Pareto mode, two or more
//! objectives: the second against the first, sorted by the first), `slice_K.png`
//! (response-surface slices: a least-squares quadratic of the objective over the best
//! pattern's evaluations, through the best design along each variable, see
//! `cimt::optimize::slices`), and — when the plan names
//! a problem file (or an analytic plan a `texture_base`) — the best texture map in every
//! export format (`best_texture.{npy,csv,png,x3p}`, each with its JSON sidecar).

use std::collections::BTreeMap;
use std::fs::File;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use serde::Serialize;

use cimt::optimize::plan::ObjectiveMode;
use cimt::optimize::runner::ResultColumns;
use cimt::optimize::score::Scoring;
use cimt::optimize::{Evaluator, OptimizeResult, Plan, Record, optimize};
use cimt::problem::Problem;

use super::{RunFailed, UsageError};

/// Arguments of `cimt optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// Plan file (TOML): problem, design space, objectives, constraints, optimizer.
    pub plan: PathBuf,
    /// Output directory (created if missing).
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// Print the best design as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
    /// Do not draw the progress bar on standard error.
    #[arg(long)]
    pub no_progress: bool,
}

/// The evaluator of a plan with `[problem] file`: the coupled gear–TEHL simulation
/// ([`cimt::optimize::simulation::SimulationEvaluator`]) on the validated base problem
/// document `base` with the plan's design space.
pub fn simulation_evaluator(plan: &Plan, base: &toml::Table) -> anyhow::Result<Box<dyn Evaluator>> {
    Ok(Box::new(
        cimt::optimize::simulation::SimulationEvaluator::new(
            plan.design_space(),
            base.clone(),
            None,
        ),
    ))
}

/// The base problem document of a problem-file plan, validated (bad files are exit 2).
fn base_document(path: &Path) -> anyhow::Result<toml::Table> {
    Problem::load(path)?;
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    Ok(toml::from_str(&text).map_err(|e| cimt::CimtError::Parse {
        what: path.display().to_string(),
        message: e.to_string(),
    })?)
}

/// The evaluator of a plan: the analytic function, or [`simulation_evaluator`].
pub fn evaluator_for(plan: &Plan) -> anyhow::Result<Box<dyn Evaluator>> {
    if let Some(e) = plan.analytic_evaluator() {
        return Ok(Box::new(e));
    }
    let path = plan.problem_file().expect("validated: file or analytic");
    let base = base_document(&path)?;
    simulation_evaluator(plan, &base)
}

/// Creates the output directory; the error names `-o`.
pub fn create_output(dir: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)
        .map_err(|e| UsageError(format!("cannot create -o/--output {}: {e}", dir.display())).into())
}

/// `manifest.json` of an optimize or doe run: the inputs that made the results.
#[derive(Debug, Serialize, serde::Deserialize)]
pub struct Manifest {
    /// `optimize` or `doe`.
    pub command: String,
    /// The plan file as given.
    pub plan_file: String,
    /// MD5 of the plan file's bytes (hex).
    pub plan_md5: String,
    /// The problem file (problem-file plans) or texture base, resolved.
    pub problem_file: Option<String>,
    /// MD5 of the problem file's bytes (hex), if any.
    pub problem_md5: Option<String>,
    /// The optimizer seed and the DOE seed.
    pub seeds: BTreeMap<String, u64>,
    /// The shard `K/N`, if any.
    pub shard: Option<String>,
    /// Crate version.
    pub crate_version: String,
}

fn md5_hex(bytes: &[u8]) -> String {
    use md5::{Digest, Md5};
    Md5::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl Manifest {
    /// The manifest of a run of `plan` (read from `plan_path`).
    pub fn new(
        command: &str,
        plan_path: &Path,
        plan: &Plan,
        shard: Option<String>,
    ) -> anyhow::Result<Self> {
        let bytes =
            std::fs::read(plan_path).with_context(|| format!("reading {}", plan_path.display()))?;
        let problem = texture_base(plan);
        let problem_md5 = match &problem {
            Some(p) => Some(md5_hex(
                &std::fs::read(p).with_context(|| format!("reading {}", p.display()))?,
            )),
            None => None,
        };
        let mut seeds = BTreeMap::from([("optimizer".to_string(), plan.optimizer.seed)]);
        if let Some(d) = &plan.doe {
            seeds.insert("doe".into(), d.seed);
        }
        Ok(Manifest {
            command: command.into(),
            plan_file: plan_path.display().to_string(),
            plan_md5: md5_hex(&bytes),
            problem_file: problem.map(|p| p.display().to_string()),
            problem_md5,
            seeds,
            shard,
            crate_version: env!("CARGO_PKG_VERSION").into(),
        })
    }

    /// Reads `DIR/manifest.json`, if present.
    pub fn read(dir: &Path) -> anyhow::Result<Option<Manifest>> {
        let p = dir.join("manifest.json");
        if !p.exists() {
            return Ok(None);
        }
        let bytes = std::fs::read(&p).with_context(|| format!("reading {}", p.display()))?;
        Ok(Some(serde_json::from_slice(&bytes).map_err(|e| {
            cimt::CimtError::Format {
                path: p.display().to_string(),
                message: e.to_string(),
            }
        })?))
    }

    /// Writes `DIR/manifest.json`.
    pub fn write(&self, dir: &Path) -> anyhow::Result<()> {
        cimt::io::write_json_atomic(&dir.join("manifest.json"), self)?;
        Ok(())
    }
}

/// `history.csv`: one row per evaluation, flushed after each.
struct History {
    writer: csv::Writer<File>,
    columns: ResultColumns,
    error: Option<csv::Error>,
}

impl History {
    fn create(path: &Path, columns: ResultColumns) -> anyhow::Result<Self> {
        let mut writer =
            csv::Writer::from_path(path).with_context(|| format!("creating {}", path.display()))?;
        let mut header = vec!["evaluation".to_string(), "phase".into(), "fidelity".into()];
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
        writer.write_record(&header)?;
        writer.flush()?;
        Ok(History {
            writer,
            columns,
            error: None,
        })
    }

    fn row(&mut self, r: &Record) {
        let mut row = vec![
            r.number.to_string(),
            r.phase.name().to_string(),
            r.fidelity.name().to_string(),
        ];
        row.extend(
            self.columns
                .cells(&r.design, r.evaluation.as_ref(), Some(&r.score)),
        );
        row.push(r.score.objective.to_string());
        row.push(r.score.cost.to_string());
        row.push(r.score.feasible.to_string());
        row.push(
            r.evaluation
                .as_ref()
                .is_some_and(|e| e.converged)
                .to_string(),
        );
        row.push(r.evaluation.as_ref().map_or(0.0, |e| e.seconds).to_string());
        row.push(r.error.clone().unwrap_or_default());
        let res = self
            .writer
            .write_record(&row)
            .and_then(|_| self.writer.flush().map_err(csv::Error::from));
        if let Err(e) = res {
            self.error.get_or_insert(e);
        }
    }
}

/// `best.json`.
#[derive(Debug, Serialize)]
struct BestJson<'a> {
    plan: String,
    method: cimt::optimize::plan::Method,
    seed: u64,
    budget: usize,
    evaluations: usize,
    converged: bool,
    feasible: bool,
    design: Option<DesignJson>,
    objective: Option<f64>,
    objectives: Option<&'a BTreeMap<String, f64>>,
    constraint_margins: Option<BTreeMap<String, f64>>,
    fidelity: Option<&'static str>,
    best_evaluation: Option<usize>,
    patterns: &'a [cimt::optimize::search::PatternSummary],
    surrogate: &'a cimt::optimize::local::SurrogateStats,
    texture_maps: Vec<String>,
    slice_plots: Vec<String>,
    crate_version: &'static str,
}

#[derive(Debug, Serialize)]
struct DesignJson {
    pattern: Option<String>,
    values: BTreeMap<String, f64>,
}

/// Runs `cimt optimize`.
pub fn run(args: &OptimizeArgs) -> anyhow::Result<()> {
    let plan = Plan::load(&args.plan)?;
    let evaluator = evaluator_for(&plan)?;
    create_output(&args.output)?;
    Manifest::new("optimize", &args.plan, &plan, None)?.write(&args.output)?;
    let scoring = Scoring::from_plan(&plan);
    let mut history = History::create(
        &args.output.join("history.csv"),
        ResultColumns::from_scoring(&scoring),
    )?;
    let progress = cimt::optimize::progress::Progress::new(
        plan.optimizer.budget,
        "optimize",
        !args.no_progress,
    );
    let mut best = None::<f64>;
    let result = optimize(
        &scoring,
        &plan.optimizer,
        evaluator.as_ref(),
        &mut |r: &Record| {
            history.row(r);
            if r.score.feasible && best.is_none_or(|b| r.score.objective < b) {
                best = Some(r.score.objective);
            }
            progress.step(best);
        },
    )?;
    progress.finish();
    if let Some(e) = history.error.take() {
        return Err(anyhow::Error::from(e).context("writing history.csv"));
    }
    if plan.objectives.mode == ObjectiveMode::Pareto {
        write_pareto(&args.output.join("pareto.csv"), &scoring, &result)?;
    }
    write_plots(&args.output, &result)?;
    let slices =
        cimt::optimize::slices::slices(&result, &scoring, plan.optimizer.screen_fidelity, 101);
    let mut slice_files = Vec::new();
    for (k, sl) in slices.iter().enumerate() {
        let name = format!("slice_{k}.png");
        let (x, label) = axis_in_micrometres(&sl.variable, &sl.x);
        let p = cimt::io::plot::LinePlot::new(
            format!(
                "Response-surface slice through the best design: {}",
                sl.variable
            ),
            label,
            "quadratic response surface of the objective",
            x,
        )
        .with_series("model (others at the best)", sl.y.clone());
        cimt::io::plot::line_plot_png(&args.output.join(&name), &p)?;
        slice_files.push(name);
    }
    let texture_maps = match (&result.best, texture_base(&plan)) {
        (Some(b), Some(base)) => export_best_texture(&args.output, &plan, &base, &b.design)?,
        _ => vec![],
    };
    let b = result.best.as_ref();
    let summary = BestJson {
        plan: args.plan.display().to_string(),
        method: plan.optimizer.method,
        seed: plan.optimizer.seed,
        budget: plan.optimizer.budget,
        evaluations: result.evaluations(),
        converged: result.converged,
        feasible: b.is_some(),
        design: b.map(|b| DesignJson {
            pattern: b.design.pattern.clone(),
            values: b.design.values.iter().cloned().collect(),
        }),
        objective: b.map(|b| b.objective),
        objectives: b.map(|b| &b.objectives),
        constraint_margins: b.map(|b| b.margins.iter().cloned().collect()),
        fidelity: b.map(|b| b.fidelity.name()),
        best_evaluation: b.map(|b| b.evaluation),
        patterns: &result.patterns,
        surrogate: &result.surrogate,
        texture_maps,
        slice_plots: slice_files,
        crate_version: env!("CARGO_PKG_VERSION"),
    };
    cimt::io::write_json_atomic(&args.output.join("best.json"), &summary)?;
    if args.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        match b {
            Some(b) => eprintln!(
                "best {} objective {:.6e} ({} fidelity) after {} evaluations{}; wrote {}",
                b.design
                    .pattern
                    .as_deref()
                    .map(|p| format!("{p} "))
                    .unwrap_or_default()
                    + &b.design
                        .values
                        .iter()
                        .map(|(n, v)| format!("{n} = {v:.6e}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                b.objective,
                b.fidelity.name(),
                result.evaluations(),
                if result.converged {
                    ""
                } else {
                    " (budget exhausted before the tolerance)"
                },
                args.output.display()
            ),
            None => eprintln!("no feasible design in {} evaluations", result.evaluations()),
        }
    }
    if b.is_none() {
        return Err(RunFailed(format!(
            "no feasible, converged design was found in {} evaluations",
            result.evaluations()
        ))
        .into());
    }
    Ok(())
}

/// Texture length fields (m) are plotted in µm.
fn axis_in_micrometres(name: &str, x: &[f64]) -> (Vec<f64>, String) {
    const LENGTHS: &[&str] = &[
        "rq",
        "wavelength",
        "depth",
        "diameter",
        "width",
        "pitch",
        "major",
        "minor",
        "rolloff_wavelength",
        "long_cutoff",
        "short_cutoff",
    ];
    match name.strip_prefix("texture.") {
        Some(key) if LENGTHS.contains(&key) => {
            (x.iter().map(|v| v * 1e6).collect(), format!("{name}, µm"))
        }
        _ => (x.to_vec(), name.to_string()),
    }
}

fn write_pareto(path: &Path, scoring: &Scoring, result: &OptimizeResult) -> anyhow::Result<()> {
    let columns = ResultColumns::from_scoring(scoring);
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["evaluation".to_string()];
    header.extend(columns.header());
    w.write_record(&header)?;
    for &k in &result.pareto {
        let r = &result.history[k];
        let mut row = vec![r.number.to_string()];
        row.extend(columns.cells(&r.design, r.evaluation.as_ref(), Some(&r.score)));
        w.write_record(&row)?;
    }
    cimt::io::write_bytes_atomic(path, &w.into_inner()?)?;
    Ok(())
}

fn write_plots(dir: &Path, result: &OptimizeResult) -> anyhow::Result<()> {
    use cimt::io::plot::{LinePlot, line_plot_png};
    if result.history.is_empty() {
        return Ok(());
    }
    let x: Vec<f64> = (1..=result.history.len()).map(|k| k as f64).collect();
    let conv = LinePlot::new(
        "Optimizer convergence",
        "evaluation",
        "best feasible weighted objective",
        x,
    )
    .with_series("best so far", result.best_so_far());
    line_plot_png(&dir.join("convergence.png"), &conv)?;
    if result.pareto.len() >= 2 && result.pareto_objectives.len() >= 2 {
        let get = |k: usize, n: &str| {
            result.history[k]
                .evaluation
                .as_ref()
                .and_then(|e| e.objectives.get(n).copied())
                .unwrap_or(f64::NAN)
        };
        let (a, b) = (&result.pareto_objectives[0], &result.pareto_objectives[1]);
        let px: Vec<f64> = result.pareto.iter().map(|&k| get(k, a)).collect();
        let py: Vec<f64> = result.pareto.iter().map(|&k| get(k, b)).collect();
        let p = LinePlot::new(
            "Pareto front (sorted by the first objective)",
            a.as_str(),
            b.as_str(),
            px,
        )
        .with_series("non-dominated evaluations", py);
        line_plot_png(&dir.join("pareto.png"), &p)?;
    }
    Ok(())
}

/// The problem file whose texture the best design is applied to: the plan's problem file,
/// or an analytic plan's `texture_base`.
fn texture_base(plan: &Plan) -> Option<PathBuf> {
    plan.problem_file().or_else(|| plan.texture_base())
}

/// Applies `design` to the base problem, generates its texture and writes it as
/// `best_texture.{npy,csv,png,x3p}` with sidecars; returns the file names written (none for a
/// smooth best design).
pub fn export_best_texture(
    dir: &Path,
    plan: &Plan,
    base_path: &Path,
    design: &cimt::optimize::Design,
) -> anyhow::Result<Vec<String>> {
    let base = base_document(base_path)?;
    let space = plan.design_space();
    let problem = space
        .problem(&base, design)
        .with_context(|| format!("the best design applied to {}", base_path.display()))?;
    let seed = plan.optimizer.seed;
    let Some((surface, sidecar)) = cimt::run::export::export_texture(&problem.texture.spec, seed)?
    else {
        return Ok(vec![]);
    };
    let mut written = Vec::new();
    for ext in ["npy", "csv", "png", "x3p"] {
        let name = format!("best_texture.{ext}");
        cimt::io::write_surface_with_sidecar(&dir.join(&name), &surface, &sidecar)?;
        written.push(name);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn best_texture_is_exported_in_every_format_with_its_design() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let plan = Plan::from_toml_str(
            r#"
[problem]
analytic = "sphere"
texture_base = "problems/paper-case.toml"
[space]
patterns = ["semi-ellipse"]
variables = [ { name = "texture.wavelength", lower = 10e-6, upper = 60e-6 },
              { name = "texture.rq", lower = 0.2e-6, upper = 2e-6 } ]
[objectives]
weights = { f = 1.0 }
"#,
            root,
        )
        .unwrap();
        let design = cimt::optimize::Design {
            pattern: Some("semi-ellipse".into()),
            values: vec![
                ("texture.wavelength".into(), 32e-6),
                ("texture.rq".into(), 0.7e-6),
            ],
        };
        let dir = tempfile::tempdir().unwrap();
        let files =
            export_best_texture(dir.path(), &plan, &plan.texture_base().unwrap(), &design).unwrap();
        assert_eq!(files.len(), 4);
        for f in &files {
            let path = dir.path().join(f);
            let s = cimt::io::read_surface(&path, None).unwrap();
            assert_eq!((s.nx, s.ny), (1024, 1));
            assert!((s.dx - 32e-6 / 64.0).abs() < 1e-18, "{f}: dx {}", s.dx);
            let sq = cimt::texture::areal_stats(&s).sq;
            // png quantizes to 16 bits: half a step of the range.
            assert!((sq - 0.7e-6).abs() < 0.7e-6 * 1e-4, "{f}: Sq {sq}");
            let side = cimt::io::read_sidecar(&path).unwrap().unwrap();
            assert_eq!(side.generator, "semi-ellipse");
            assert_eq!(side.parameters["wavelength"].as_f64(), Some(32e-6));
        }
    }
}
