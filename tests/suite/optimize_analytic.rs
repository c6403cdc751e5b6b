//! The optimizer on analytic functions with known (constrained) optima, placed in the plan
//! format: optimum reached within 1e-4, the reported best never violates a constraint, the
//! budget is counted exactly, the strip confirmation replaces the biased line screening, and
//! the same plan and seed give the same history.

use std::path::Path;

use cimt::optimize::evaluator::ANALYTIC_LINE_BIAS;
use cimt::optimize::score::Scoring;
use cimt::optimize::{OptimizeResult, Plan, optimize};

fn plan(text: &str) -> Plan {
    Plan::from_toml_str(text, Path::new(".")).unwrap()
}

fn run(p: &Plan) -> OptimizeResult {
    let scoring = Scoring::from_plan(p);
    let eval = p.analytic_evaluator().unwrap();
    optimize(&scoring, &p.optimizer, &eval, &mut |_| {}).unwrap()
}

/// `cimt optimize`'s run of the plan `text` (parsed as `p`) with `eval`, writing its files
/// into `DIR/out` of a fresh temporary directory (returned, to keep the files).
fn run_files(
    text: &str,
    p: &Plan,
    eval: &dyn cimt::optimize::Evaluator,
) -> (tempfile::TempDir, cimt::run::optimize::OptimizeRun) {
    let dir = tempfile::tempdir().unwrap();
    let plan_path = dir.path().join("plan.toml");
    std::fs::write(&plan_path, text).unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let run = cimt::run::run_optimize(p, &plan_path, eval, &out, false).unwrap();
    (dir, run)
}

fn value(r: &OptimizeResult, name: &str) -> f64 {
    r.best.as_ref().unwrap().design.value(name).unwrap()
}

fn assert_feasible(r: &OptimizeResult) {
    let best = r.best.as_ref().expect("a feasible best");
    for (n, m) in &best.margins {
        assert!(*m >= 0.0, "best violates {n}: margin {m}");
    }
}

const CONSTRAINED: &str = r#"
[problem]
analytic = "constrained-quadratic"
[space]
variables = [ { name = "x0", lower = -2.0, upper = 2.0 }, { name = "x1", lower = -2.0, upper = 2.0 } ]
[objectives]
weights = { f = 1.0 }
[[constraints.linear]]
name = "sum"
coefficients = { x0 = 1.0, x1 = 1.0 }
upper = 2.0
[optimizer]
method = "nelder-mead"
budget = 300
seed = 3
search_fidelity = "line"
confirm_fidelity = "strip"
confirm_top = 3
"#;

/// f = (x0 - 1)^2 + (x1 - 2)^2 with x0 + x1 <= 2: optimum (0.5, 1.5), f = 0.5, the constraint
/// active (KKT multiplier 1).
#[test]
fn constrained_quadratic_reaches_the_projection_of_the_free_optimum() {
    let p = plan(CONSTRAINED);
    let r = run(&p);
    assert_feasible(&r);
    let (x0, x1) = (value(&r, "x0"), value(&r, "x1"));
    assert!(
        (x0 - 0.5).abs() < 1e-4 && (x1 - 1.5).abs() < 1e-4,
        "({x0}, {x1})"
    );
    let best = r.best.as_ref().unwrap();
    assert_eq!(
        best.fidelity,
        cimt::optimize::Fidelity::Strip,
        "confirmed at strip"
    );
    // The strip value is exact: no line bias left in the reported objective.
    assert!(
        (best.objective - 0.5).abs() < 2e-4,
        "f = {}",
        best.objective
    );
    // Pinned work: 69 evaluations when written (63 search + surrogate, 3 confirmations and
    // their 3 error estimates on half the grid).
    assert!(r.evaluations() <= 100, "evaluations: {}", r.evaluations());
    assert!(r.converged, "stopped by the tolerance, not the budget");
    assert!(r.surrogate.steps > 0, "surrogate used");
    assert!(r.surrogate.accepted > 0, "a surrogate step helped");
    assert!(
        r.surrogate.max_solver_violation <= 1e-8,
        "clarabel violation {}",
        r.surrogate.max_solver_violation
    );
    eprintln!(
        "constrained quadratic: ({x0}, {x1}), {} evaluations, surrogate {:?}",
        r.evaluations(),
        r.surrogate
    );
}

/// The same plan without surrogate steps: the penalty search alone still ends feasible.
#[test]
fn penalty_search_without_surrogate_never_reports_an_infeasible_best() {
    let p = plan(&CONSTRAINED.replace("budget = 300", "budget = 40\nsurrogate = false"));
    let r = run(&p);
    assert_feasible(&r);
    assert_eq!(r.evaluations(), 40, "the whole budget is used, exactly");
}

/// Rosenbrock in a box whose upper x0 bound 0.5 cuts off the free optimum (1, 1): the
/// constrained optimum is x0 = 0.5, x1 = 0.25, f = 0.25.
#[test]
fn rosenbrock_with_an_active_bound() {
    let p = plan(
        r#"
[problem]
analytic = "rosenbrock"
[space]
variables = [ { name = "x0", lower = -2.0, upper = 0.5 }, { name = "x1", lower = -2.0, upper = 2.0 } ]
[objectives]
weights = { f = 1.0 }
[optimizer]
budget = 600
confirm_top = 0
"#,
    );
    let r = run(&p);
    let (x0, x1) = (value(&r, "x0"), value(&r, "x1"));
    assert!(
        (x0 - 0.5).abs() < 1e-4 && (x1 - 0.25).abs() < 1e-4,
        "({x0}, {x1})"
    );
    let f = r.best.as_ref().unwrap().objective - ANALYTIC_LINE_BIAS;
    assert!((f - 0.25).abs() < 1e-4, "f = {f}");
    eprintln!(
        "rosenbrock bound: ({x0}, {x1}) in {} evaluations",
        r.evaluations()
    );
}

/// Rosenbrock free in [-2, 2]^2 with the particle swarm then Nelder–Mead: optimum (1, 1).
#[test]
fn rosenbrock_in_a_box_by_particle_swarm_is_reproducible() {
    let text = r#"
[problem]
analytic = "rosenbrock"
[space]
variables = [ { name = "x0", lower = -2.0, upper = 2.0 }, { name = "x1", lower = -2.0, upper = 2.0 } ]
[objectives]
weights = { f = 1.0 }
[optimizer]
method = "particle-swarm"
budget = 800
seed = 42
particles = 10
"#;
    let p = plan(text);
    let r = run(&p);
    let (x0, x1) = (value(&r, "x0"), value(&r, "x1"));
    assert!(
        (x0 - 1.0).abs() < 1e-4 && (x1 - 1.0).abs() < 1e-4,
        "({x0}, {x1})"
    );
    let again = run(&p);
    assert_eq!(r.history.len(), again.history.len());
    for (a, b) in r.history.iter().zip(&again.history) {
        assert_eq!(a.design, b.design, "evaluation {}", a.number);
        assert_eq!(a.score.cost.to_bits(), b.score.cost.to_bits());
    }
    assert_eq!(r.best, again.best);
    let other = run(&plan(&text.replace("seed = 42", "seed = 43")));
    assert_ne!(
        r.history[..20]
            .iter()
            .map(|h| h.design.clone())
            .collect::<Vec<_>>(),
        other.history[..20]
            .iter()
            .map(|h| h.design.clone())
            .collect::<Vec<_>>(),
        "the seed drives the swarm"
    );
    eprintln!(
        "rosenbrock pso: ({x0}, {x1}) in {} evaluations",
        r.evaluations()
    );
}

/// Two patterns: sphere about x0 = 0.3 plus 0.1 (random) or 0.3 (semi-ellipse): random wins
/// with f = 0.1 at x0 = 0.3, found by the multi-start.
#[test]
fn categorical_pattern_choice_picks_the_better_pattern() {
    let p = plan(
        r#"
[problem]
analytic = "pattern-sphere"
center = { "texture.rq" = 0.3 }
[space]
patterns = ["semi-ellipse", "random"]
variables = [ { name = "texture.rq", lower = 0.0, upper = 1.0 } ]
[objectives]
weights = { f = 1.0 }
[optimizer]
method = "multi-start"
starts = 3
budget = 300
confirm_fidelity = "strip"
"#,
    );
    let r = run(&p);
    let best = r.best.as_ref().unwrap();
    assert_eq!(best.design.pattern.as_deref(), Some("random"));
    assert!((value(&r, "texture.rq") - 0.3).abs() < 1e-4);
    assert!(
        (best.objective - 0.1).abs() < 1e-8,
        "f = {}",
        best.objective
    );
    let semi = &r.patterns[0];
    assert_eq!(semi.pattern.as_deref(), Some("semi-ellipse"));
    assert!((semi.best_objective.unwrap() - 0.3 - ANALYTIC_LINE_BIAS).abs() < 1e-8);
    let again = run(&p);
    assert_eq!(r.best, again.best, "same seed, same best");
}

/// Pareto mode: f = (x0 - 1)^2 (sphere about 1), g = x0^2: the true front is x0 in [0, 1],
/// so no evaluated point there can be dominated and every one must be on the reported front;
/// a point outside is dominated by the evaluated points between it and the segment.
#[test]
fn pareto_front_of_two_spheres_is_the_segment_between_their_centres() {
    let p = plan(
        r#"
[problem]
analytic = "sphere"
center = { x0 = 1.0 }
[space]
variables = [ { name = "x0", lower = -1.0, upper = 2.0 } ]
[objectives]
mode = "pareto"
weights = { f = 1.0, g = 1.0 }
[optimizer]
method = "multi-start"
starts = 2
budget = 400
"#,
    );
    let r = run(&p);
    assert!(r.pareto.len() >= 4, "front of {}", r.pareto.len());
    let mut inside = 0;
    for (k, h) in r.history.iter().enumerate() {
        let x = h.design.value("x0").unwrap();
        // The front is made of the search's evaluations (the confirmations' and error
        // estimates' evaluations are not candidates).
        let searched = h.fidelity == cimt::optimize::Fidelity::Line && h.level == 0;
        if (0.0..=1.0).contains(&x) && searched {
            inside += 1;
            assert!(
                r.pareto.contains(&k),
                "x0 = {x} is Pareto-optimal but not on the front"
            );
        }
        if x < 0.0
            && r.history
                .iter()
                .any(|o| (0.0..=-x).contains(&o.design.value("x0").unwrap()))
        {
            assert!(
                !r.pareto.contains(&k),
                "x0 = {x} is dominated by a point in [0, -x0]"
            );
        }
    }
    assert!(inside >= 4);
    // The scalarizations (t = 0 ... 1) reach both ends of the true front.
    let xs: Vec<f64> = r
        .pareto
        .iter()
        .map(|&k| r.history[k].design.value("x0").unwrap())
        .collect();
    let (lo, hi) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    assert!(lo < 1e-3 && hi > 1.0 - 1e-3, "front spans [{lo}, {hi}]");
    assert_eq!(r.scalarizations.len(), 5);
    // The weighted optimum of f + g is x0 = 0.5.
    assert!((value(&r, "x0") - 0.5).abs() < 1e-4);
}

/// The shipped dimple plan: the manufacturing constraints (laser spot, depth-to-diameter,
/// density range) become linear constraints of the texture fields; the optimum is the KKT
/// point D = 65 um, h = 6.5 um with h <= 0.1 D active, f = 4.5.
#[test]
fn dimple_plan_meets_the_depth_to_diameter_limit_at_the_kkt_point() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/plans/analytic-dimples.toml");
    let p = Plan::load(&path).unwrap();
    assert_eq!(
        p.constraint_names(),
        [
            "min_feature_size:texture.diameter",
            "max_depth_to_diameter:texture.diameter",
            "density_min",
            "density_max"
        ]
    );
    let r = run(&p);
    assert_feasible(&r);
    let (d, h) = (value(&r, "texture.diameter"), value(&r, "texture.depth"));
    // 1e-4 in the function's scaled units (10 um, 1 um).
    assert!(
        (d - 65e-6).abs() < 1e-9 && (h - 6.5e-6).abs() < 1e-10,
        "D {d}, h {h}"
    );
    let best = r.best.as_ref().unwrap();
    assert!(
        (best.objective - 4.5).abs() < 1e-3,
        "f = {}",
        best.objective
    );
    let margin = |n: &str| best.margins.iter().find(|(m, _)| m == n).unwrap().1;
    assert!(
        (margin("density_min") - 0.15).abs() < 1e-12 && (margin("density_max") - 0.1).abs() < 1e-12
    );
    assert!(
        margin("max_depth_to_diameter:texture.diameter") < 1e-9,
        "active"
    );
    eprintln!("dimples: D {d}, h {h}, {} evaluations", r.evaluations());
}

/// The issue's acceptance figure, on the analytic analogue of the paper question (two
/// patterns, Rq and wavelength): the optimizer's best is at least as good as the best point of
/// a 64-point maximin Latin hypercube over the same space (32 per pattern), with fewer
/// evaluations.
#[test]
fn optimizer_beats_a_64_point_latin_hypercube_with_fewer_evaluations() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/plans/analytic-texture.toml");
    let mut p = Plan::load(&path).unwrap();
    p.optimizer.method = cimt::optimize::plan::Method::NelderMead;
    p.optimizer.budget = 60;
    p.optimizer.confirm_top = 0;
    let scoring = Scoring::from_plan(&p);
    let eval = p.analytic_evaluator().unwrap();
    let doe = cimt::optimize::plan::DoeSection {
        kind: cimt::optimize::plan::DoeKind::LatinHypercube,
        points: 32,
        levels: 2,
        seed: 1,
        candidates: 32,
        fidelity: cimt::optimize::Fidelity::Line,
    };
    let designs = cimt::optimize::doe::designs(&p.design_space(), &doe).unwrap();
    assert_eq!(designs.len(), 64);
    let lhs_best = designs
        .iter()
        .map(|d| {
            let e = cimt::optimize::Evaluator::evaluate(&eval, d, cimt::optimize::Fidelity::Line)
                .unwrap();
            scoring.score(d, &e)
        })
        .filter(|s| s.feasible)
        .map(|s| s.objective)
        .fold(f64::INFINITY, f64::min);
    let r = optimize(&scoring, &p.optimizer, &eval, &mut |_| {}).unwrap();
    let opt_best = r.best.as_ref().unwrap().objective;
    eprintln!(
        "LHS 64 points: best {lhs_best:.6e}; optimizer {} evaluations: best {opt_best:.6e}",
        r.evaluations()
    );
    assert!(r.evaluations() < 64);
    assert!(
        opt_best <= lhs_best,
        "optimizer {opt_best} vs LHS {lhs_best}"
    );
    // And it is near the true optimum 0.2 + line bias (sine, rq = 0.8 um, L = 30 um).
    assert!((opt_best - 0.201).abs() < 1e-3, "{opt_best}");
}

/// Every shipped plan parses and validates (so the documentation cannot rot).
#[test]
fn shipped_plans_load() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/plans");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            Plan::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            n += 1;
        }
    }
    assert!(n >= 4, "{n} plans");
}

/// A design applied to the paper case gives the validated problem with the new texture.
#[test]
fn design_problem_applies_pattern_fixed_fields_and_values() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/plans/analytic-dimples.toml");
    let p = Plan::load(&path).unwrap();
    let base: toml::Table = toml::from_str(cimt::problem::PAPER_CASE_TOML).unwrap();
    let space = p.design_space();
    let design = space.design(Some("dimples"), &[0.5, 0.5]);
    let problem = space.problem(&base, &design).unwrap();
    match problem.texture.spec {
        cimt::texture::TextureSpec::Dimples {
            diameter,
            depth,
            density,
            ..
        } => {
            assert_eq!(diameter, 10e-6 + 0.5 * 110e-6);
            assert_eq!(depth, 0.5e-6 + 0.5 * 14.5e-6);
            assert_eq!(density, 0.2);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        problem.operating.unwrap().torque,
        500.0,
        "the rest of the paper case kept"
    );
}

/// A budget smaller than the first Nelder–Mead simplex ends the search as "budget
/// exhausted" (not a panic inside argmin, whose simplex start unwraps the costs), with exactly
/// the budget spent.
#[test]
fn budget_smaller_than_the_simplex_ends_the_search_cleanly() {
    // One confirmed leader (2 calls) leaves 2 search calls for a 3-vertex simplex.
    let text = CONSTRAINED
        .replace("budget = 300", "budget = 4")
        .replace("confirm_top = 3", "confirm_top = 1");
    let p = plan(&text);
    let r = run(&p);
    assert!(
        !r.converged,
        "the budget, not the tolerance, ended the search"
    );
    assert!(r.evaluations() <= 4, "evaluations: {}", r.evaluations());
}

/// The analytic function whose strip confirmation does not converge (`converged = false`, as
/// an unconverged strip solve reports itself).
struct UnconvergedStrip(cimt::optimize::evaluator::AnalyticEvaluator);

impl cimt::optimize::Evaluator for UnconvergedStrip {
    fn evaluate(
        &self,
        design: &cimt::optimize::Design,
        fidelity: cimt::optimize::Fidelity,
    ) -> cimt::error::Result<cimt::optimize::evaluator::Evaluation> {
        let mut e = self.0.evaluate(design, fidelity)?;
        if fidelity == cimt::optimize::Fidelity::Strip {
            e.converged = false;
        }
        Ok(e)
    }
}

/// A confirmation that does not converge is reported, not dropped: `best.json` keeps the
/// screened best, names it as such, and lists every failed confirmation in `warnings`.
#[test]
fn unconverged_confirmations_are_reported_not_dropped() {
    let p = plan(CONSTRAINED);
    let eval = UnconvergedStrip(p.analytic_evaluator().unwrap());
    let (dir, run) = run_files(CONSTRAINED, &p, &eval);
    let out = dir.path().join("out");
    let best = &run.best;
    assert_eq!(best.fidelity, Some("line"), "the screened best stands");
    let c = best.confirmation.as_ref().expect("the best's confirmation");
    assert!(!c.converged && !c.feasible, "{c:?}");
    assert!(c.objective.is_some(), "its value is still shown");
    assert_eq!(best.confirmations.len(), 3);
    let unconverged = best
        .warnings
        .iter()
        .filter(|w| w.contains("did not converge"))
        .count();
    assert_eq!(unconverged, 3, "{:?}", best.warnings);
    assert!(
        best.warnings
            .iter()
            .any(|w| w.starts_with("no leader was confirmed")),
        "{:?}",
        best.warnings
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("best.json")).unwrap()).unwrap();
    assert_eq!(json["confirmation"]["converged"], false);
}

/// A sphere `f = (x0 - 0.3)^2` with a first-order discretization error: on the grid of
/// level `l` (2^l times the search grid, 64 nodes at level 0) the value is
/// `f + TILT x0 / 2^l`, so the search (level 0) is biased towards small x0 and every
/// refinement halves the bias.
struct GriddedSphere(cimt::optimize::evaluator::AnalyticEvaluator);

const TILT: f64 = 0.05;

impl cimt::optimize::Evaluator for GriddedSphere {
    fn evaluate(
        &self,
        design: &cimt::optimize::Design,
        fidelity: cimt::optimize::Fidelity,
    ) -> cimt::error::Result<cimt::optimize::evaluator::Evaluation> {
        self.evaluate_refined(design, fidelity, 0)
    }

    fn evaluate_refined(
        &self,
        design: &cimt::optimize::Design,
        fidelity: cimt::optimize::Fidelity,
        level: i32,
    ) -> cimt::error::Result<cimt::optimize::evaluator::Evaluation> {
        let mut e = self.0.evaluate(design, fidelity)?;
        let x = design.value("x0").unwrap();
        let f = self.0.value(design) + TILT * x / 2f64.powi(level);
        e.objectives.insert("f".into(), f);
        e.nodes = Some(((64.0 * 2f64.powi(level)) as usize).max(16));
        Ok(e)
    }
}

const GRIDDED: &str = r#"
[problem]
analytic = "sphere"
center = { x0 = 0.3 }
[space]
variables = [ { name = "x0", lower = 0.0, upper = 1.0 } ]
[objectives]
weights = { f = 1.0 }
[optimizer]
budget = 60
surrogate = false
confirm_top = 4
"#;

/// Confirmation at refinement: the leaders are re-run on twice the search grid and on half
/// of it. With the first-order error of [`GriddedSphere`] every number is known: the
/// confirmed objective is `f + TILT x / 2`, the search's error estimate `|J(N) - J(N/2)| =
/// TILT x`, so each confirmation lies within its estimate. The refined model moves the
/// optimum from `0.3 - TILT/2` to `0.3 - TILT/4`, so a leader with a larger x0 than the
/// search's best wins the confirmation: it is promoted, and `best.json` says so.
#[test]
fn confirmation_at_refinement_promotes_the_runner_up_that_wins() {
    let p = plan(GRIDDED);
    let eval = GriddedSphere(p.analytic_evaluator().unwrap());
    let (_dir, run) = run_files(GRIDDED, &p, &eval);
    let r = &run.result;
    assert_eq!(r.confirmations.len(), 4);
    for c in &r.confirmations {
        let x = c.design.value("x0").unwrap();
        let f = (x - 0.3).powi(2);
        assert!((c.objective_search - (f + TILT * x)).abs() < 1e-12, "{c:?}");
        assert!(
            (c.objective.unwrap() - (f + 0.5 * TILT * x)).abs() < 1e-12,
            "{c:?}"
        );
        assert!(
            (c.error_estimate.unwrap() - TILT * x).abs() < 1e-12,
            "{c:?}"
        );
        assert_eq!(c.within_estimate, Some(true));
        assert_eq!((c.nodes, c.nodes_search), (Some(128), Some(64)));
    }
    // The best is the confirmation with the lowest confirmed objective, not the search's
    // best: the runner-up was promoted.
    let best = r.best.as_ref().unwrap();
    let winner = r
        .confirmations
        .iter()
        .min_by(|a, b| a.objective.unwrap().total_cmp(&b.objective.unwrap()))
        .unwrap();
    assert_eq!(best.design, winner.design);
    assert_eq!(best.objective, winner.objective.unwrap());
    assert_eq!((best.level, best.nodes), (1, Some(128)));
    assert_ne!(best.design, r.confirmations[0].design, "a runner-up won");
    assert!(
        run.best
            .warnings
            .iter()
            .any(|w| w.starts_with("the confirmation promoted a runner-up")),
        "{:?}",
        run.best.warnings
    );
    assert!(
        !run.best.warnings.iter().any(|w| w.contains("moved by")),
        "within the estimate: {:?}",
        run.best.warnings
    );
    let phase = |ph: cimt::optimize::Phase| r.history.iter().filter(|h| h.phase == ph).count();
    assert_eq!(phase(cimt::optimize::Phase::Confirm), 4);
    assert_eq!(phase(cimt::optimize::Phase::Estimate), 4);
    assert!(
        r.evaluations() <= 60,
        "within the budget: {}",
        r.evaluations()
    );
}

/// A sphere `f = (x0 - 0.3)^2` scored over three "realizations" whose values carry a rough
/// noise of amplitude `NOISE` (a different one per realization, varying on a scale of 1e-5 in
/// x0, as a new texture realization does): the objective is their mean. With `samples` off
/// the evaluator reports the same means without the realizations, so the search cannot see
/// the noise.
struct NoisySphere {
    inner: cimt::optimize::evaluator::AnalyticEvaluator,
    samples: bool,
}

const NOISE: f64 = 1e-3;

impl cimt::optimize::Evaluator for NoisySphere {
    fn evaluate(
        &self,
        design: &cimt::optimize::Design,
        fidelity: cimt::optimize::Fidelity,
    ) -> cimt::error::Result<cimt::optimize::evaluator::Evaluation> {
        let mut e = self
            .inner
            .evaluate(design, cimt::optimize::Fidelity::Strip)?;
        let _ = fidelity;
        let x = design.value("x0").unwrap();
        let f = self.inner.value(design);
        let samples: Vec<std::collections::BTreeMap<String, f64>> = (0..3)
            .map(|k| {
                let v = f + NOISE * (1.0e5 * x + 2.1 * k as f64).sin();
                std::collections::BTreeMap::from([("f".to_string(), v)])
            })
            .collect();
        let mean = samples.iter().map(|s| s["f"]).sum::<f64>() / 3.0;
        e.objectives.insert("f".into(), mean);
        e.samples = if self.samples { samples } else { Vec::new() };
        Ok(e)
    }
}

/// The search stops refining differences smaller than the realization noise: with the
/// realizations visible it spends fewer evaluations than the same search blind to them, and
/// still ends within the noise of the optimum (`f <= 2 NOISE`, since the mean noise is
/// at most `NOISE` in size).
#[test]
fn search_stops_at_the_realization_noise() {
    let p = plan(
        r#"
[problem]
analytic = "sphere"
center = { x0 = 0.3 }
[space]
variables = [ { name = "x0", lower = 0.0, upper = 1.0 } ]
[objectives]
weights = { f = 1.0 }
[optimizer]
budget = 400
confirm_top = 0
"#,
    );
    let scoring = Scoring::from_plan(&p);
    let search = |samples: bool| {
        let eval = NoisySphere {
            inner: p.analytic_evaluator().unwrap(),
            samples,
        };
        optimize(&scoring, &p.optimizer, &eval, &mut |_| {}).unwrap()
    };
    let (aware, blind) = (search(true), search(false));
    assert!(aware.patterns[0].noise_limited && aware.converged);
    assert!(!blind.patterns[0].noise_limited);
    let x = value(&aware, "x0");
    assert!((x - 0.3).powi(2) <= 2.0 * NOISE, "x0 = {x}");
    assert!(
        aware.evaluations() < blind.evaluations(),
        "noise-aware {} vs blind {} evaluations",
        aware.evaluations(),
        blind.evaluations()
    );
    eprintln!(
        "noise-aware {} evaluations (x0 = {x}), blind {}",
        aware.evaluations(),
        blind.evaluations()
    );
}
