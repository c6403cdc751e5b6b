//! `cimt optimize`'s run: the plan's evaluator, the search with its history written as it
//! goes, and the result files of the best design.
//!
//! Writes into the output directory (which must exist): `manifest.json` (plan and problem
//! files with their MD5, seeds, crate version), `history.csv` (one row per evaluation,
//! flushed as it is made), `pareto.csv` (Pareto mode), `convergence.png`, `pareto.png`
//! (Pareto mode, two or more objectives), `slice_K.png` (response-surface slices: a
//! least-squares quadratic of the objective over the best pattern's evaluations, through the
//! best design along each variable, see [`crate::optimize::slices`]), `best.json`, and — when
//! the plan names a problem file (or an analytic plan a `texture_base`) — the best texture
//! map in every export format (`best_texture.{npy,csv,png,x3p}`, each with its JSON sidecar).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{CimtError, Result};
use crate::io::report::history::HistoryCsv;
use crate::io::report::manifest::Manifest;
use crate::io::report::optimize::{write_pareto, write_plots, write_slice_plots};
use crate::optimize::local::SurrogateStats;
use crate::optimize::plan::{Method, ObjectiveMode};
use crate::optimize::progress::Progress;
use crate::optimize::runner::ResultColumns;
use crate::optimize::score::Scoring;
use crate::optimize::search::{Confirmation, PatternSummary};
use crate::optimize::simulation::SimulationEvaluator;
use crate::optimize::{Design, Evaluator, Fidelity, OptimizeResult, Plan, Record, optimize};
use crate::problem::Problem;

/// Points along each response-surface slice.
const SLICE_POINTS: usize = 101;

/// The evaluator of a plan: its analytic function, or the coupled gear–TEHL simulation
/// ([`SimulationEvaluator`]) on the plan's validated problem file with its design space.
///
/// Errors: a problem file that does not load or validate (bad input).
pub fn evaluator_for(plan: &Plan) -> Result<Box<dyn Evaluator>> {
    if let Some(e) = plan.analytic_evaluator() {
        return Ok(Box::new(e));
    }
    let path = plan.problem_file().expect("validated: file or analytic");
    let base = base_document(&path)?;
    Ok(Box::new(
        SimulationEvaluator::new(plan.design_space(), base, None)
            .with_realizations(plan.optimizer.realizations),
    ))
}

/// The base problem document of a problem-file plan, validated.
fn base_document(path: &Path) -> Result<toml::Table> {
    Problem::load(path)?;
    let text = std::fs::read_to_string(path).map_err(|e| CimtError::io(path, e))?;
    toml::from_str(&text).map_err(|e| CimtError::Parse {
        what: path.display().to_string(),
        message: e.to_string(),
    })
}

/// The problem file whose texture the best design is applied to: the plan's problem file,
/// or an analytic plan's `texture_base`.
pub fn texture_base(plan: &Plan) -> Option<PathBuf> {
    plan.problem_file().or_else(|| plan.texture_base())
}

/// `best.json` of `cimt optimize` (also its `--json` line).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BestReport {
    /// The plan file as given.
    pub plan: String,
    /// The optimizer method.
    pub method: Method,
    /// The optimizer seed.
    pub seed: u64,
    /// The evaluation budget.
    pub budget: usize,
    /// Evaluator calls made.
    pub evaluations: usize,
    /// True when every pattern's search met its tolerance.
    pub converged: bool,
    /// True when a feasible design was found.
    pub feasible: bool,
    /// The best design (None: none feasible).
    pub design: Option<DesignReport>,
    /// Its weighted objective (the mean over its texture realizations).
    pub objective: Option<f64>,
    /// Standard error of the objective over the realizations (null for one realization).
    pub objective_std: Option<f64>,
    /// Texture realizations the objective is the mean of (pinion seeds 1, 3, 5, ...; the
    /// gear's seed + 1; the same seeds for every design: common random numbers).
    pub realizations: Option<usize>,
    /// Every figure the evaluator returned for it, in its units.
    pub objectives: Option<BTreeMap<String, f64>>,
    /// Its constraint margins by name (all >= 0).
    pub constraint_margins: Option<BTreeMap<String, f64>>,
    /// Fidelity of its evaluation.
    pub fidelity: Option<&'static str>,
    /// Grid nodes along x of its evaluation (the confirmation's refined grid when it was
    /// confirmed; null for an evaluator without a grid).
    pub nodes: Option<usize>,
    /// Its 1-based evaluation number in `history.csv`.
    pub best_evaluation: Option<usize>,
    /// Per-pattern summaries.
    pub patterns: Vec<PatternSummary>,
    /// Surrogate statistics.
    pub surrogate: SurrogateStats,
    /// The confirmation of the best design at the confirm fidelity (None when the plan does
    /// not confirm, or the best design was not among the confirmed leaders).
    pub confirmation: Option<Confirmation>,
    /// Every confirmation of a leader of the search, best searched first, failed ones
    /// included.
    pub confirmations: Vec<Confirmation>,
    /// Plain-language warnings about the answer (also on standard error): a pattern that
    /// varies across the face judged by the line model, a confirmation that failed or did not
    /// converge, a best design left at the search's evaluation, a confirmed objective far
    /// from the search's.
    pub warnings: Vec<String>,
    /// The best texture map files written (none without a texture base or when smooth).
    pub texture_maps: Vec<String>,
    /// The exported flanks: each with its seed, grid, files and statistics (the scored
    /// realization).
    pub texture_realization: Vec<FlankExport>,
    /// The response-surface slice plots written.
    pub slice_plots: Vec<String>,
    /// How well the response surface of the slice plots fits the evaluations (null without
    /// slices): points, coefficients, R², residual RMS, leave-one-out RMS.
    pub slice_fit: Option<crate::optimize::slices::FitQuality>,
    /// Crate version.
    pub crate_version: &'static str,
}

/// A design in `best.json`: its pattern and its variable values (SI units) by name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    /// The texture pattern (None for a plan without patterns).
    pub pattern: Option<String>,
    /// Values by variable name.
    pub values: BTreeMap<String, f64>,
}

/// A finished optimization.
#[derive(Debug, Clone)]
pub struct OptimizeRun {
    /// What `best.json` holds.
    pub best: BestReport,
    /// The search result (history, best, Pareto front).
    pub result: OptimizeResult,
    /// Why the run failed its goal: no feasible, converged design (None when one was found).
    pub failure: Option<String>,
}

/// Runs the search of `plan` (read from `plan_path`) with `evaluator` (see
/// [`evaluator_for`]) and writes its result files into the existing directory `output`
/// (module doc); `progress` draws a bar on standard error (on a terminal).
pub fn run_optimize(
    plan: &Plan,
    plan_path: &Path,
    evaluator: &dyn Evaluator,
    output: &Path,
    progress: bool,
) -> Result<OptimizeRun> {
    let base = texture_base(plan);
    Manifest::new("optimize", plan_path, plan, base.as_deref(), None)?.write(output)?;
    let scoring = Scoring::from_plan(plan);
    let mut history = HistoryCsv::create(
        &output.join("history.csv"),
        ResultColumns::from_scoring(&scoring),
    )?;
    let bar = Progress::new(plan.optimizer.budget, "optimize", progress);
    let mut best = None::<f64>;
    let result = optimize(&scoring, &plan.optimizer, evaluator, &mut |r: &Record| {
        history.row(r);
        if r.score.feasible && best.is_none_or(|b| r.score.objective < b) {
            best = Some(r.score.objective);
        }
        bar.step(best);
    })?;
    bar.finish();
    history.finish()?;
    if plan.objectives.mode == ObjectiveMode::Pareto {
        write_pareto(&output.join("pareto.csv"), &scoring, &result)?;
    }
    write_plots(output, &result)?;
    let slices = crate::optimize::slices::slices(
        &result,
        &scoring,
        plan.optimizer.search_fidelity(),
        SLICE_POINTS,
    );
    let slice_plots = write_slice_plots(output, &slices)?;
    let texture_flanks = match (&result.best, &base) {
        (Some(b), Some(base)) => {
            export_best_texture(output, plan, base, &b.design, b.fidelity, b.level)?
        }
        _ => vec![],
    };
    let texture_maps: Vec<String> = texture_flanks
        .iter()
        .flat_map(|f| f.files.iter().cloned())
        .collect();
    let b = result.best.as_ref();
    let confirmation = b.and_then(|b| {
        result
            .confirmations
            .iter()
            .find(|c| c.design == b.design)
            .cloned()
    });
    let mut warnings = plan.fidelity_warnings();
    warnings.extend(confirmation_warnings(
        &result,
        plan.optimizer.search_fidelity(),
    ));
    let report = BestReport {
        plan: plan_path.display().to_string(),
        method: plan.optimizer.method,
        seed: plan.optimizer.seed,
        budget: plan.optimizer.budget,
        evaluations: result.evaluations(),
        converged: result.converged,
        feasible: b.is_some(),
        design: b.map(|b| DesignReport {
            pattern: b.design.pattern.clone(),
            values: b.design.values.iter().cloned().collect(),
        }),
        objective: b.map(|b| b.objective),
        objective_std: b.and_then(|b| b.objective_std),
        realizations: b.map(|b| b.realizations),
        objectives: b.map(|b| b.objectives.clone()),
        constraint_margins: b.map(|b| b.margins.iter().cloned().collect()),
        fidelity: b.map(|b| b.fidelity.name()),
        nodes: b.and_then(|b| b.nodes),
        best_evaluation: b.map(|b| b.evaluation),
        patterns: result.patterns.clone(),
        surrogate: result.surrogate,
        confirmation,
        confirmations: result.confirmations.clone(),
        warnings,
        texture_maps,
        texture_realization: texture_flanks,
        slice_plots,
        slice_fit: slices.first().map(|s| s.fit),
        crate_version: env!("CARGO_PKG_VERSION"),
    };
    crate::io::write_json_atomic(&output.join("best.json"), &report)?;
    let failure = b.is_none().then(|| {
        format!(
            "no feasible, converged design was found in {} evaluations",
            result.evaluations()
        )
    });
    Ok(OptimizeRun {
        best: report,
        result,
        failure,
    })
}

/// The warnings of the confirmations of `result` (searched at `search`): each failed or
/// unconverged confirmation and each missing error estimate; a best design left at the
/// search's evaluation although leaders were confirmed; the search's runner-up promoted by
/// the confirmation; and a confirmed best whose objective moved from the search's by more
/// than the search's own error estimate (see [`Confirmation`]).
fn confirmation_warnings(result: &OptimizeResult, search: Fidelity) -> Vec<String> {
    let mut out = Vec::new();
    for c in &result.confirmations {
        if let Some(e) = &c.error {
            out.push(format!(
                "the {} confirmation (evaluation {}) failed: {e}",
                c.fidelity.name(),
                c.evaluation
            ));
        } else if !c.converged {
            out.push(format!(
                "the {} confirmation (evaluation {}) did not converge; its objective {} is not \
                 an answer",
                c.fidelity.name(),
                c.evaluation,
                c.objective.map_or("(none)".into(), |v| format!("{v:.6e}"))
            ));
        }
        if c.error_estimate.is_none() {
            out.push(format!(
                "the search's error estimate of the design of evaluation {} failed (its run on \
                 half the search grid gave no objective): its confirmation cannot be judged",
                c.evaluation
            ));
        }
    }
    let Some(b) = &result.best else {
        return out;
    };
    let Some(first) = result.confirmations.first() else {
        return out;
    };
    let Some(c) = result
        .confirmations
        .iter()
        .find(|c| c.evaluation == b.evaluation)
    else {
        out.push(format!(
            "no leader was confirmed feasible at {} on the {}x grid: best.json reports the \
             search's best design ({}, search grid) instead",
            first.fidelity.name(),
            first.refinement,
            search.name()
        ));
        return out;
    };
    if c.design != first.design {
        out.push(format!(
            "the confirmation promoted a runner-up of the search: the search's best \
             ({:.6e}) confirmed at {}, this design ({:.6e} in the search) at {}",
            first.objective_search,
            first
                .objective
                .map_or("(none)".into(), |v| format!("{v:.6e}")),
            c.objective_search,
            c.objective.map_or("(none)".into(), |v| format!("{v:.6e}")),
        ));
    }
    if let Some(e) = c.error_estimate
        && e > crate::run::resolution::RESOLVED_TOLERANCE * c.objective_search.abs()
    {
        let noise = 2.0 * c.objective_std_search.unwrap_or(0.0);
        out.push(format!(
            "the search's error estimate of the best design is {:.1} % of its objective \
             ({e:.3e} of {:.6e}: {:.3e} from half the search grid, {noise:.3e} twice the \
             standard error over the texture realizations), above the {:.0} % of a resolved \
             result: the search does not resolve the differences between the designs it ranks",
            100.0 * e / c.objective_search.abs().max(f64::MIN_POSITIVE),
            c.objective_search,
            e - noise,
            100.0 * crate::run::resolution::RESOLVED_TOLERANCE,
        ));
    }
    if let (Some(v), Some(e)) = (c.objective, c.error_estimate)
        && (v - c.objective_search).abs() > e
    {
        let grid = c.nodes.map_or(String::new(), |n| {
            format!(", {n} nodes: {}x the search's grid", c.refinement)
        });
        out.push(format!(
            "the best design's objective moved by {:.3e} from the search ({:.6e}, {}) to the \
             confirmation ({v:.6e}, {}{grid}), more than the search's own error estimate \
             {e:.3e}: the search ranked designs with a model less accurate than it claimed",
            (v - c.objective_search).abs(),
            c.objective_search,
            search.name(),
            c.fidelity.name(),
        ));
    }
    out
}

/// One exported flank of the best design: which flank, the seed and grid it was scored
/// with, the files written and the statistics of the exported heights.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlankExport {
    /// `"pinion"` or `"gear"` (`"flank"` for an analytic plan's texture base, which scores no
    /// flank).
    pub flank: &'static str,
    /// The seed it was drawn with.
    pub seed: u64,
    /// Points along x and y of the exported map.
    pub nx: usize,
    /// Points along y (1 for a profile).
    pub ny: usize,
    /// Spacing along x, m.
    pub dx: f64,
    /// Spacing along y, m.
    pub dy: f64,
    /// The files written (`best_texture.*` for the first textured flank,
    /// `best_texture_gear.*` for the gear when both are textured).
    pub files: Vec<String>,
    /// ISO 25178-2 statistics of the exported heights (Sq, Sdq, ... in SI units).
    pub statistics: crate::texture::ArealStats,
    /// The feature layout written beside the maps for a laser (`{stem}_layout.csv` in m,
    /// `{stem}_layout.svg` in mm: count, pitch, depth, rectangle and files); absent (not in
    /// the JSON) for patterns without discrete features.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub layout: Option<super::export::LayoutExport>,
}

/// Writes the best design's texture into `dir` as `{stem}.{npy,csv,png,x3p}` with sidecars.
/// For a problem-file plan the exported maps are the flanks the evaluation scored: the
/// contact model of `fidelity` built for the design on grid `level` (the problem of
/// [`SimulationEvaluator::problem_at`]) draws each textured flank on its flank grid with its
/// seed (pinion 1, gear 2), and exactly those heights are written, one file set
/// per textured flank. An analytic plan's texture base scores no flank: its map is drawn with
/// the plan's optimizer seed on [`super::export::export_grid`]. For a dimple or groove design
/// each flank's feature layout is written beside its maps as `{stem}_layout.{csv,svg}`
/// ([`super::export::export_layout`]; a scored flank's layout spans the whole flank, its
/// active profile by the face width). Returns the flanks written (none for a smooth best design).
pub fn export_best_texture(
    dir: &Path,
    plan: &Plan,
    base_path: &Path,
    design: &Design,
    fidelity: Fidelity,
    level: i32,
) -> Result<Vec<FlankExport>> {
    let base = base_document(base_path)?;
    let evaluator = SimulationEvaluator::new(plan.design_space(), base, None);
    let (problem, nodes) = evaluator.problem_at(design, fidelity, level)?;
    let spec = problem.texture.spec.clone();
    // A scored flank's layout spans the whole flank: its active profile by the face width.
    let flank_lengths = match plan.analytic() {
        Some(_) => None,
        None => {
            let pair = crate::gear::GearPair::new(problem.gear_pair_spec()?)?;
            Some((pair.active_flank_length(), pair.spec.face_width))
        }
    };
    let maps: Vec<(&'static str, u64, crate::texture::Surface)> = if plan.analytic().is_some() {
        let seed = plan.optimizer.seed;
        match super::export::export_texture(&spec, seed)? {
            Some((surface, _)) => vec![("flank", seed, surface)],
            None => vec![],
        }
    } else {
        let tehl = crate::coupled::ProblemTehl::new(
            &problem,
            crate::coupled::LineTehlOptions {
                nodes,
                ..crate::coupled::LineTehlOptions::of(&problem)
            },
        )?;
        tehl.flank_surfaces(&problem)?
            .into_iter()
            .map(|f| (f.flank, f.seed, f.surface))
            .collect()
    };
    let mut out = Vec::new();
    for (k, (flank, seed, surface)) in maps.into_iter().enumerate() {
        let stem = if k == 0 {
            "best_texture".to_string()
        } else {
            format!("best_texture_{flank}")
        };
        let sidecar = super::export::texture_sidecar(&surface, &spec, seed)?;
        let mut files = Vec::new();
        for ext in ["npy", "csv", "png", "x3p"] {
            let name = format!("{stem}.{ext}");
            crate::io::write_surface_with_sidecar(&dir.join(&name), &surface, &sidecar)?;
            files.push(name);
        }
        let flank_area = flank_lengths.map(|(lengths, b)| {
            let length = if flank == "gear" {
                lengths[1]
            } else {
                lengths[0]
            };
            (length, b)
        });
        let layout =
            super::export::export_layout(dir, &stem, flank, &spec, &surface, seed, flank_area)?;
        out.push(FlankExport {
            flank,
            seed,
            nx: surface.nx,
            ny: surface.ny,
            dx: surface.dx,
            dy: surface.dy,
            files,
            statistics: crate::texture::areal_stats(&surface),
            layout,
        });
    }
    Ok(out)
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
        let design = Design {
            pattern: Some("semi-ellipse".into()),
            values: vec![
                ("texture.wavelength".into(), 32e-6),
                ("texture.rq".into(), 0.7e-6),
            ],
        };
        let dir = tempfile::tempdir().unwrap();
        let flanks = export_best_texture(
            dir.path(),
            &plan,
            &plan.texture_base().unwrap(),
            &design,
            Fidelity::Line,
            0,
        )
        .unwrap();
        assert_eq!(flanks.len(), 1);
        let files = &flanks[0].files;
        assert_eq!(files.len(), 4);
        for f in files {
            let path = dir.path().join(f);
            let s = crate::io::read_surface(&path, None).unwrap();
            assert_eq!((s.nx, s.ny), (1024, 1));
            assert!((s.dx - 32e-6 / 64.0).abs() < 1e-18, "{f}: dx {}", s.dx);
            let sq = crate::texture::areal_stats(&s).sq;
            // png quantizes to 16 bits: half a step of the range.
            assert!((sq - 0.7e-6).abs() < 0.7e-6 * 1e-4, "{f}: Sq {sq}");
            let side = crate::io::read_sidecar(&path).unwrap().unwrap();
            assert_eq!(side.generator, "semi-ellipse");
            assert_eq!(side.parameters["wavelength"].as_f64(), Some(32e-6));
        }
        // A profile pattern has no features: no layout file, no `layout` key.
        assert!(flanks[0].layout.is_none());
        assert!(!dir.path().join("best_texture_layout.csv").exists());
        let json = serde_json::to_value(&flanks[0]).unwrap();
        assert!(json.get("layout").is_none(), "{json}");
    }

    /// Dimple sites `((i + 1/2) a, r a)` of the square lattice in `[0, lx] x [0, ly]`.
    fn square_sites(a: f64, lx: f64, ly: f64) -> usize {
        let columns = (lx / a - 0.5).floor() as usize + 1;
        let rows = (ly / a).floor() as usize + 1;
        columns * rows
    }

    /// Rows of a layout CSV after its header.
    fn csv_rows(path: &Path) -> usize {
        let text = std::fs::read_to_string(path).unwrap();
        assert!(text.starts_with("kind,x_m,y_m,major_m,minor_m,angle_deg,depth_m\n"));
        text.lines().count() - 1
    }

    fn dimple_design() -> Design {
        Design {
            pattern: Some("dimples".into()),
            values: vec![
                ("texture.diameter".into(), 50e-6),
                ("texture.depth".into(), 5e-6),
                ("texture.density".into(), 0.2),
            ],
        }
    }

    const DIMPLE_SPACE: &str = r#"
[space]
patterns = ["dimples"]
variables = [ { name = "texture.diameter", lower = 20e-6, upper = 150e-6 },
              { name = "texture.depth", lower = 0.5e-6, upper = 10e-6 },
              { name = "texture.density", lower = 0.05, upper = 0.3 } ]
"#;

    #[test]
    fn best_texture_layout_is_written_and_listed_beside_the_maps() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        // Spacing of 50 um dimples at density 0.2 on the square lattice.
        let a = (std::f64::consts::PI * 50e-6 * 50e-6 / 4.0 / 0.2).sqrt();

        // An analytic plan's texture base: one 512 x 512 map at 1 um, its own rectangle.
        let plan = Plan::from_toml_str(
            &format!(
                "[problem]\nanalytic = \"sphere\"\ntexture_base = \"problems/paper-case.toml\"\n\
                 {DIMPLE_SPACE}[objectives]\nweights = {{ f = 1.0 }}\n"
            ),
            root,
        )
        .unwrap();
        let dir = tempfile::tempdir().unwrap();
        let flanks = export_best_texture(
            dir.path(),
            &plan,
            &plan.texture_base().unwrap(),
            &dimple_design(),
            Fidelity::Line,
            0,
        )
        .unwrap();
        assert_eq!(flanks.len(), 1);
        assert_eq!(
            flanks[0].files.len(),
            4,
            "the maps alone: {:?}",
            flanks[0].files
        );
        let layout = flanks[0]
            .layout
            .as_ref()
            .expect("a dimple design has a layout");
        assert_eq!(
            layout.files,
            ["best_texture_layout.csv", "best_texture_layout.svg"]
        );
        assert_eq!((layout.area.x_max, layout.area.y_max), (511e-6, 511e-6));
        // 5 columns x 6 rows.
        assert_eq!(layout.features, square_sites(a, 511e-6, 511e-6));
        assert_eq!(layout.features, 30);
        assert_eq!(csv_rows(&dir.path().join("best_texture_layout.csv")), 30);
        let svg = std::fs::read_to_string(dir.path().join("best_texture_layout.svg")).unwrap();
        assert_eq!(svg.matches("<circle ").count(), 30);
        assert!((layout.pitch - a).abs() < 1e-15 * a && layout.depth == 5e-6);
        let json = serde_json::to_value(&flanks[0]).unwrap();
        assert_eq!(json["layout"]["features"], 30, "{json}");
        for key in [
            "flank",
            "seed",
            "nx",
            "ny",
            "dx",
            "dy",
            "files",
            "statistics",
        ] {
            assert!(json.get(key).is_some(), "key {key} kept");
        }

        // A problem-file plan at the line fidelity: both flanks' profiles, laid out over each
        // flank's active profile and the paper case's 45 mm face width.
        let plan = Plan::from_toml_str(
            &format!(
                "[problem]\nfile = \"problems/paper-case.toml\"\n{DIMPLE_SPACE}\
                 [objectives]\nweights = {{ mean_friction = 1.0 }}\n"
            ),
            root,
        )
        .unwrap();
        let dir = tempfile::tempdir().unwrap();
        let flanks = export_best_texture(
            dir.path(),
            &plan,
            &plan.problem_file().unwrap(),
            &dimple_design(),
            Fidelity::Line,
            0,
        )
        .unwrap();
        assert_eq!(flanks.len(), 2);
        for (f, stem) in flanks.iter().zip(["best_texture", "best_texture_gear"]) {
            assert_eq!(f.ny, 1);
            let l = f.layout.as_ref().unwrap();
            assert_eq!(
                l.files,
                [format!("{stem}_layout.csv"), format!("{stem}_layout.svg")]
            );
            let pair = crate::gear::GearPair::new(crate::gear::GearPairSpec::paper_case()).unwrap();
            let lx = pair.active_flank_length()[usize::from(stem == "best_texture_gear")];
            assert_eq!((l.area.x_max, l.area.y_max), (lx, 45e-3));
            let expected = square_sites(a, lx, 45e-3);
            assert_eq!(l.features, expected, "{stem}: {lx} m x 45 mm");
            assert!(expected > 1000, "{expected} sites");
            assert_eq!(csv_rows(&dir.path().join(&l.files[0])), expected);
            assert!(dir.path().join(&l.files[1]).exists());
        }
    }
}
