//! The optimizer driver: splits the evaluation budget over the patterns, runs the chosen
//! method on each (at the search fidelity, on the search grid), confirms the leaders at the
//! confirm fidelity on the refined grid against the search's own error estimate (see
//! [`Confirmation`]), and reports the best feasible design, the history and the Pareto front.
//!
//! Budget: `optimizer.budget` evaluator calls in total, counted exactly (a repeated design is
//! served from the cache and not counted). `2 confirm_top` calls are reserved for the
//! confirmation when it confirms anything (another fidelity or a finer grid); the rest is
//! split equally over the patterns (earlier patterns get the remainder), and what a pattern
//! leaves unused passes to the next.
//!
//! Constraints: the search minimizes the penalized cost (see [`crate::optimize::score`]);
//! the reported best is the feasible, converged evaluation with the lowest weighted
//! objective, preferring confirmed evaluations (so a runner-up of the search that wins its
//! confirmation is the best). With no feasible evaluation there is no best.
//!
//! Pareto mode: the search budget is split over several scalarizations of the weights and
//! the front is the non-dominated set of all feasible screening evaluations.
//!
//! Determinism: evaluations run one at a time in a fixed order and every random choice is
//! seeded, so the same plan and seed give the same history and best.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::error::Result;
use crate::optimize::evaluator::{Evaluator, Fidelity};
use crate::optimize::global;
use crate::optimize::local::{self, LocalSettings, SurrogateStats};
use crate::optimize::plan::{Method, ObjectiveMode, OptimizerSection};
use crate::optimize::score::{Scoring, pareto_front};
use crate::optimize::session::{Phase, Record, Session};
use crate::optimize::space::Design;

/// The best design found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Best {
    /// The design.
    pub design: Design,
    /// Every figure the evaluator returned for it.
    pub objectives: BTreeMap<String, f64>,
    /// Its weighted objective.
    pub objective: f64,
    /// Standard error of the objective over the texture realizations (None: one).
    pub objective_std: Option<f64>,
    /// Texture realizations the objective is the mean of.
    pub realizations: usize,
    /// Constraint margins by name (all >= 0).
    pub margins: Vec<(String, f64)>,
    /// Fidelity of the evaluation.
    pub fidelity: Fidelity,
    /// Grid level of the evaluation: the search grid refined `2^level` times (0: the search
    /// grid; the confirmation's level when the best is confirmed).
    pub level: i32,
    /// Grid nodes along x of the evaluation (None: the evaluator has no grid).
    pub nodes: Option<usize>,
    /// 1-based evaluation number in the history.
    pub evaluation: usize,
}

/// The confirmation of one leader of the search at the confirm fidelity on the refined grid,
/// with the search's own error estimate for it: reported whether it succeeded or not, never
/// dropped.
///
/// The error estimate is the change of the search's objective on half the search grid (one
/// coarser grid: `|J(N) - J(N/2)|`, the Richardson estimate of a first-order scheme), plus
/// twice its standard error over the texture realizations when there are several. A
/// confirmation whose objective differs from the search's by more than that estimate shows
/// that the search ranked designs with a model less accurate than it claimed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Confirmation {
    /// The design.
    pub design: Design,
    /// Fidelity of the confirmation.
    pub fidelity: Fidelity,
    /// Grid refinement of the confirmation over the search grid (`[optimizer]
    /// confirm_refinement`).
    pub refinement: usize,
    /// Grid nodes along x of the confirmation (None: the evaluator has no grid).
    pub nodes: Option<usize>,
    /// Grid nodes along x of the search's evaluation.
    pub nodes_search: Option<usize>,
    /// Its weighted objective at the search fidelity on the search grid (the search's
    /// value).
    pub objective_search: f64,
    /// The search's objective on half the search grid (None when that run failed).
    pub objective_coarse: Option<f64>,
    /// Standard error of `objective_search` over the texture realizations (None: one).
    pub objective_std_search: Option<f64>,
    /// The search's error estimate of `objective_search` (see the type's documentation;
    /// None without `objective_coarse`).
    pub error_estimate: Option<f64>,
    /// Its weighted objective at the confirm fidelity on the refined grid (None when the
    /// evaluation failed or returned no finite objective).
    pub objective: Option<f64>,
    /// `|objective - objective_search| <= error_estimate` (None when either is missing).
    pub within_estimate: Option<bool>,
    /// The confirming model converged.
    pub converged: bool,
    /// The confirmed design is feasible (constraints met and converged).
    pub feasible: bool,
    /// The evaluator's error, if it failed.
    pub error: Option<String>,
    /// 1-based evaluation number of the confirmation in the history.
    pub evaluation: usize,
}

/// Per-pattern summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PatternSummary {
    /// Pattern (or `None`).
    pub pattern: Option<String>,
    /// Index of the scalarization (Pareto mode; 0 otherwise).
    pub scalarization: usize,
    /// Evaluations spent on it (search and surrogate).
    pub evaluations: usize,
    /// Best feasible weighted objective at the search fidelity on the search grid.
    pub best_objective: Option<f64>,
    /// Whether its search met the tolerance before its budget share ran out.
    pub converged: bool,
    /// Whether a local search of it stopped at the realization noise (an improvement within
    /// twice the standard error of the paired difference): converged as far as the texture
    /// realizations can tell designs apart.
    pub noise_limited: bool,
}

/// Result of [`optimize`].
#[derive(Debug, Clone, PartialEq)]
pub struct OptimizeResult {
    /// The best feasible design, if any evaluation was feasible.
    pub best: Option<Best>,
    /// Every evaluator call in order.
    pub history: Vec<Record>,
    /// Per pattern.
    pub patterns: Vec<PatternSummary>,
    /// True when every pattern's search converged.
    pub converged: bool,
    /// Positions in `history` of the non-dominated feasible screening evaluations (Pareto
    /// mode; empty otherwise), sorted by the first objective.
    pub pareto: Vec<usize>,
    /// The Pareto objectives (objectives with weight > 0).
    pub pareto_objectives: Vec<String>,
    /// Surrogate statistics.
    pub surrogate: SurrogateStats,
    /// The objective weights of each scalarization searched.
    pub scalarizations: Vec<Vec<(String, f64)>>,
    /// The confirmations of the search's leaders, best searched first (empty when the plan
    /// does not confirm).
    pub confirmations: Vec<Confirmation>,
}

impl OptimizeResult {
    /// Evaluator calls made.
    pub fn evaluations(&self) -> usize {
        self.history.len()
    }

    /// Best-so-far feasible weighted objective after each evaluation (`NaN` before the first
    /// feasible one), for convergence plots.
    pub fn best_so_far(&self) -> Vec<f64> {
        let mut best = f64::NAN;
        self.history
            .iter()
            .map(|r| {
                if r.score.feasible && (best.is_nan() || r.score.objective < best) {
                    best = r.score.objective;
                }
                best
            })
            .collect()
    }
}

/// The scalarizations of a plan: the plan's weights in weighted mode; in Pareto mode with
/// `n >= 2` objectives of positive weight, the weights multiplied by `n lambda` for
/// `lambda` = (1-t, t), t in {0, 1/4, 1/2, 3/4, 1} (two objectives), or each objective alone
/// and all together (more than two).
pub fn scalarizations(scoring: &Scoring) -> Vec<Vec<(String, f64)>> {
    let active: Vec<usize> = (0..scoring.weights.len())
        .filter(|&i| scoring.weights[i].1 > 0.0)
        .collect();
    if scoring.mode != ObjectiveMode::Pareto || active.len() < 2 {
        return vec![scoring.weights.clone()];
    }
    let n = active.len();
    let lambdas: Vec<Vec<f64>> = if n == 2 {
        [0.0, 0.25, 0.5, 0.75, 1.0]
            .iter()
            .map(|t| vec![1.0 - t, *t])
            .collect()
    } else {
        let mut l: Vec<Vec<f64>> = (0..n)
            .map(|k| (0..n).map(|j| f64::from(u8::from(j == k))).collect())
            .collect();
        l.push(vec![1.0 / n as f64; n]);
        l
    };
    lambdas
        .iter()
        .map(|lam| {
            let mut w = scoring.weights.clone();
            for (j, &i) in active.iter().enumerate() {
                w[i].1 *= n as f64 * lam[j];
            }
            w
        })
        .collect()
}

/// The per-pattern search of one scalarization on `session` (its whole limit).
fn search_patterns(
    session: &mut Session<'_>,
    settings: &OptimizerSection,
    seed: u64,
    local_settings: &LocalSettings,
    stats: &mut SurrogateStats,
    scalarization: usize,
) -> Result<Vec<PatternSummary>> {
    let levels = session.scoring().space.pattern_levels();
    let budget = session.budget;
    let mut patterns = Vec::new();
    for (k, pattern) in levels.iter().enumerate() {
        let start_used = session.used();
        let start_noise = session.noise_stops;
        let share = (budget - start_used) / (levels.len() - k);
        session.limit = start_used + share;
        let p = pattern.as_deref();
        let d = session.scoring().space.active(p).len();
        let seed = seed.wrapping_add(k as u64);
        let converged = match settings.method {
            Method::NelderMead => {
                local::local_search(session, p, &vec![0.5; d], local_settings, stats)?
            }
            Method::ParticleSwarm => global::particle_swarm(
                session,
                p,
                d,
                settings.particles,
                seed,
                local_settings,
                stats,
            )?,
            Method::MultiStart => {
                global::multi_start(session, p, d, settings.starts, seed, local_settings, stats)?
            }
        };
        let best_objective = session
            .records(p)
            .filter(|r| r.score.feasible)
            .map(|r| r.score.objective)
            .fold(None, |b: Option<f64>, v| Some(b.map_or(v, |b| b.min(v))));
        patterns.push(PatternSummary {
            pattern: pattern.clone(),
            scalarization,
            evaluations: session.used() - start_used,
            best_objective,
            converged,
            noise_limited: session.noise_stops > start_noise,
        });
    }
    Ok(patterns)
}

/// Runs the optimizer of `settings` on `scoring`'s space with `evaluator`; `observer` sees
/// every evaluation as it is made.
///
/// In Pareto mode the search budget is split equally over the [`scalarizations`] (each a
/// whole per-pattern search, seeds `seed + 1000 s`); the observer sees each record scored
/// with the scalarization that made it, and the returned history is rescored with the plan's
/// weights.
pub fn optimize(
    scoring: &Scoring,
    settings: &OptimizerSection,
    evaluator: &dyn Evaluator,
    observer: &mut dyn FnMut(&Record),
) -> Result<OptimizeResult> {
    let search_fidelity = settings.search_fidelity();
    let confirm_calls = settings.confirmation_calls().min(settings.budget);
    let search_budget = settings.budget - confirm_calls;
    let local_settings = LocalSettings {
        tolerance: settings.tolerance,
        surrogate: settings.surrogate,
        initial_size: local::MAX_SIZE,
    };
    let weight_sets = scalarizations(scoring);
    let mut stats = SurrogateStats::default();
    let mut patterns = Vec::new();
    let mut history: Vec<Record> = Vec::new();
    for (s, weights) in weight_sets.iter().enumerate() {
        let sc = Scoring {
            weights: weights.clone(),
            ..scoring.clone()
        };
        let share = (search_budget - history.len()) / (weight_sets.len() - s);
        let mut session = Session::new(evaluator, &sc, share, search_fidelity, &mut *observer)
            .with_offset(history.len());
        let seed = settings.seed.wrapping_add(1000 * s as u64);
        patterns.extend(search_patterns(
            &mut session,
            settings,
            seed,
            &local_settings,
            &mut stats,
            s,
        )?);
        history.extend(session.into_history());
    }
    if weight_sets.len() > 1 {
        for r in &mut history {
            if let Some(e) = &r.evaluation {
                r.score = scoring.score(&r.design, e);
            }
        }
        for p in &mut patterns {
            p.best_objective = history
                .iter()
                .filter(|r| r.design.pattern == p.pattern && r.score.feasible)
                .map(|r| r.score.objective)
                .fold(None, |b: Option<f64>, v| Some(b.map_or(v, |b| b.min(v))));
        }
    }
    let confirmations = if confirm_calls > 0 {
        confirm_leaders(
            scoring,
            settings,
            evaluator,
            observer,
            &mut history,
            confirm_calls,
        )
    } else {
        Vec::new()
    };
    let is_search = |r: &Record| r.fidelity == search_fidelity && r.level == 0;
    let is_confirmation = |r: &Record| r.phase == Phase::Confirm;
    let pick = |keep: &dyn Fn(&Record) -> bool| {
        history
            .iter()
            .enumerate()
            .filter(|(_, r)| r.score.feasible && keep(r))
            .min_by(|a, b| {
                a.1.score
                    .objective
                    .total_cmp(&b.1.score.objective)
                    .then(a.1.number.cmp(&b.1.number))
            })
            .map(|(k, _)| k)
    };
    let best_k = if confirm_calls > 0 {
        pick(&is_confirmation).or_else(|| pick(&is_search))
    } else {
        pick(&is_search)
    };
    let best = best_k.map(|k| {
        let r = &history[k];
        Best {
            design: r.design.clone(),
            objectives: r
                .evaluation
                .as_ref()
                .map(|e| e.objectives.clone())
                .unwrap_or_default(),
            objective: r.score.objective,
            objective_std: r.score.objective_std,
            realizations: r.score.realizations,
            margins: r.score.margins.clone(),
            fidelity: r.fidelity,
            level: r.level,
            nodes: r.evaluation.as_ref().and_then(|e| e.nodes),
            evaluation: r.number,
        }
    });
    let pareto_objectives: Vec<String> = scoring
        .weights
        .iter()
        .filter(|(_, w)| *w > 0.0)
        .map(|(n, _)| n.clone())
        .collect();
    let pareto = if scoring.mode == ObjectiveMode::Pareto {
        let cand: Vec<usize> = (0..history.len())
            .filter(|&k| history[k].score.feasible && is_search(&history[k]))
            .collect();
        let pts: Vec<Vec<f64>> = cand
            .iter()
            .map(|&k| {
                let e = history[k]
                    .evaluation
                    .as_ref()
                    .expect("feasible records are evaluated");
                pareto_objectives
                    .iter()
                    .map(|n| e.objectives.get(n).copied().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        let mut front: Vec<usize> = pareto_front(&pts).into_iter().map(|i| cand[i]).collect();
        let first = |k: usize| {
            history[k]
                .evaluation
                .as_ref()
                .and_then(|e| e.objectives.get(&pareto_objectives[0]).copied())
                .unwrap_or(f64::NAN)
        };
        front.sort_by(|&a, &b| first(a).total_cmp(&first(b)).then(a.cmp(&b)));
        front
    } else {
        vec![]
    };
    Ok(OptimizeResult {
        converged: patterns.iter().all(|p| p.converged),
        best,
        history,
        patterns,
        pareto,
        pareto_objectives,
        surrogate: stats,
        scalarizations: weight_sets,
        confirmations,
    })
}

/// Confirms the leaders of the search in `history` (its distinct feasible designs on the
/// search grid, best first, as many as `calls / 2`): each is run at the confirm fidelity on
/// the refined grid ([`Phase::Confirm`]) and at the search fidelity on half the search grid
/// ([`Phase::Estimate`], the search's error estimate). The records join `history`; the
/// confirmations are returned best searched first.
fn confirm_leaders(
    scoring: &Scoring,
    settings: &OptimizerSection,
    evaluator: &dyn Evaluator,
    observer: &mut dyn FnMut(&Record),
    history: &mut Vec<Record>,
    calls: usize,
) -> Vec<Confirmation> {
    let search_fidelity = settings.search_fidelity();
    let fidelity = settings.confirmation_fidelity();
    let level = settings.confirm_level();
    let mut leaders: Vec<&Record> = history
        .iter()
        .filter(|r| r.score.feasible && r.fidelity == search_fidelity && r.level == 0)
        .collect();
    leaders.sort_by(|a, b| {
        a.score
            .objective
            .total_cmp(&b.score.objective)
            .then(a.number.cmp(&b.number))
    });
    leaders.dedup_by(|a, b| a.design == b.design);
    struct Pick {
        pattern: Option<String>,
        unit: Vec<f64>,
        objective: f64,
        std: Option<f64>,
        nodes: Option<usize>,
    }
    let picks: Vec<Pick> = leaders
        .iter()
        .take(calls / 2)
        .map(|r| Pick {
            pattern: r.design.pattern.clone(),
            unit: r.unit.clone(),
            objective: r.score.objective,
            std: r.score.objective_std,
            nodes: r.evaluation.as_ref().and_then(|e| e.nodes),
        })
        .collect();
    let mut session = Session::new(evaluator, scoring, calls, fidelity, &mut *observer)
        .with_offset(history.len());
    let mut made = Vec::new();
    for p in picks {
        let fine = session.eval_at(
            p.pattern.as_deref(),
            &p.unit,
            Phase::Confirm,
            fidelity,
            level,
        );
        let coarse = session.eval_at(
            p.pattern.as_deref(),
            &p.unit,
            Phase::Estimate,
            search_fidelity,
            -1,
        );
        made.push((p, fine, coarse));
    }
    let records = session.history();
    let finite = |k: Option<usize>| {
        k.map(|k| &records[k])
            .map(|r| r.score.objective)
            .filter(|v| v.is_finite())
    };
    let mut out = Vec::new();
    for (p, fine, coarse) in made {
        // None: the confirmation budget ran out before this leader.
        let Some(r) = fine.map(|k| &records[k]) else {
            continue;
        };
        let objective = finite(fine);
        let objective_coarse = finite(coarse);
        let error_estimate =
            objective_coarse.map(|c| (p.objective - c).abs() + 2.0 * p.std.unwrap_or(0.0));
        out.push(Confirmation {
            design: r.design.clone(),
            fidelity: r.fidelity,
            refinement: settings.confirm_refinement,
            nodes: r.evaluation.as_ref().and_then(|e| e.nodes),
            nodes_search: p.nodes,
            objective_search: p.objective,
            objective_coarse,
            objective_std_search: p.std,
            error_estimate,
            objective,
            within_estimate: objective
                .zip(error_estimate)
                .map(|(v, e)| (v - p.objective).abs() <= e),
            converged: r.evaluation.as_ref().is_some_and(|e| e.converged),
            feasible: r.score.feasible,
            error: r.error.clone(),
            evaluation: r.number,
        });
    }
    history.extend(session.into_history());
    out
}
