//! The evaluation session of a search: the exact evaluation budget, a cache of designs
//! already evaluated (a repeated design costs nothing and is not counted), the history of
//! every evaluator call, and the observer hook that sees each record as it is made (history
//! rows, progress bars).

use std::collections::HashMap;

use crate::optimize::evaluator::{Evaluation, Evaluator, Fidelity};
use crate::optimize::score::{Score, Scoring};
use crate::optimize::space::Design;
use crate::optimize::surrogate::dist;

/// Search cost given to a design the evaluator could not evaluate (finite, so simplex
/// statistics stay finite).
pub const FAILED_COST: f64 = 1.0e100;

/// Which part of the search made an evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// A step of the local or global method.
    Search,
    /// A quadratic-surrogate trust-region step.
    Surrogate,
    /// Confirmation of a leader at the confirm fidelity on the refined grid.
    Confirm,
    /// A leader at the search fidelity on half the search grid: the search's error
    /// estimate.
    Estimate,
}

impl Phase {
    /// The kebab-case name.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Search => "search",
            Phase::Surrogate => "surrogate",
            Phase::Confirm => "confirm",
            Phase::Estimate => "estimate",
        }
    }
}

/// One evaluator call.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// 1-based number of the evaluation.
    pub number: usize,
    /// What made it.
    pub phase: Phase,
    /// Model fidelity.
    pub fidelity: Fidelity,
    /// Grid level: the search grid refined `2^level` times (0: the search grid; see
    /// [`Evaluator::evaluate_refined`]).
    pub level: i32,
    /// The design.
    pub design: Design,
    /// Unit-cube coordinates of the design's active variables.
    pub unit: Vec<f64>,
    /// The evaluation, or `None` when the evaluator returned an error.
    pub evaluation: Option<Evaluation>,
    /// The evaluator's error message, if any.
    pub error: Option<String>,
    /// Its score.
    pub score: Score,
}

/// The evaluation session (see the module documentation).
pub struct Session<'a> {
    evaluator: &'a dyn Evaluator,
    scoring: &'a Scoring,
    observer: &'a mut dyn FnMut(&Record),
    /// Total evaluator calls allowed.
    pub budget: usize,
    /// Calls allowed until the current phase ends (<= budget).
    pub limit: usize,
    /// Fidelity of search evaluations.
    pub fidelity: Fidelity,
    /// Local searches that ended because their improvement was within the realization
    /// noise ([`crate::optimize::local::NOISE_FACTOR`]).
    pub noise_stops: usize,
    history: Vec<Record>,
    offset: usize,
    cache: HashMap<(Option<String>, Vec<u64>, Fidelity, i32), usize>,
}

impl<'a> Session<'a> {
    /// A session of `budget` evaluator calls.
    pub fn new(
        evaluator: &'a dyn Evaluator,
        scoring: &'a Scoring,
        budget: usize,
        fidelity: Fidelity,
        observer: &'a mut dyn FnMut(&Record),
    ) -> Self {
        Session {
            evaluator,
            scoring,
            observer,
            budget,
            limit: budget,
            fidelity,
            noise_stops: 0,
            history: Vec::new(),
            offset: 0,
            cache: HashMap::new(),
        }
    }

    /// Numbers this session's records after `offset` earlier evaluations (for several
    /// sessions making one history).
    pub fn with_offset(mut self, offset: usize) -> Self {
        self.offset = offset;
        self
    }

    /// Evaluator calls made so far.
    pub fn used(&self) -> usize {
        self.history.len()
    }

    /// True when the current limit is reached.
    pub fn exhausted(&self) -> bool {
        self.used() >= self.limit.min(self.budget)
    }

    /// The history.
    pub fn history(&self) -> &[Record] {
        &self.history
    }

    /// Consumes the session, returning the history.
    pub fn into_history(self) -> Vec<Record> {
        self.history
    }

    /// The scoring rules.
    pub fn scoring(&self) -> &Scoring {
        self.scoring
    }

    /// The search cost of the design of `pattern` at unit coordinates `u` with the session's
    /// fidelity: from the cache, or by one evaluator call; `None` when the limit is reached.
    pub fn eval(&mut self, pattern: Option<&str>, u: &[f64], phase: Phase) -> Option<f64> {
        let fidelity = self.fidelity;
        self.eval_at(pattern, u, phase, fidelity, 0)
            .map(|k| self.history[k].score.cost)
    }

    /// Like [`Session::eval`] with an explicit fidelity and grid level (0: the search grid);
    /// returns the record's position.
    pub fn eval_at(
        &mut self,
        pattern: Option<&str>,
        u: &[f64],
        phase: Phase,
        fidelity: Fidelity,
        level: i32,
    ) -> Option<usize> {
        let design = self.scoring.space.design(pattern, u);
        let key = (
            design.pattern.clone(),
            design
                .values
                .iter()
                .map(|(_, v)| v.to_bits())
                .collect::<Vec<u64>>(),
            fidelity,
            level,
        );
        if let Some(&k) = self.cache.get(&key) {
            return Some(k);
        }
        if self.exhausted() {
            return None;
        }
        let unit = self.scoring.space.unit(&design);
        let (evaluation, error, score) =
            match self.evaluator.evaluate_refined(&design, fidelity, level) {
                Ok(e) => {
                    let s = self.scoring.score(&design, &e);
                    (Some(e), None, s)
                }
                Err(err) => (
                    None,
                    Some(err.to_string()),
                    Score {
                        objective: f64::INFINITY,
                        margins: vec![],
                        violation: f64::INFINITY,
                        linear_violation: 0.0,
                        cost: FAILED_COST,
                        feasible: false,
                        objective_std: None,
                        realizations: 0,
                    },
                ),
            };
        let score = if score.cost.is_finite() {
            score
        } else {
            Score {
                cost: FAILED_COST,
                ..score
            }
        };
        let record = Record {
            number: self.offset + self.history.len() + 1,
            phase,
            fidelity,
            level,
            design,
            unit,
            evaluation,
            error,
            score,
        };
        (self.observer)(&record);
        self.history.push(record);
        let k = self.history.len() - 1;
        self.cache.insert(key, k);
        Some(k)
    }

    /// The record of `pattern` with the lowest search cost at the session fidelity on the
    /// search grid (first on ties).
    pub fn incumbent(&self, pattern: Option<&str>) -> Option<&Record> {
        let mut best: Option<&Record> = None;
        for r in self.records(pattern) {
            if best.is_none_or(|b| r.score.cost < b.score.cost) {
                best = Some(r);
            }
        }
        best
    }

    /// The records of `pattern` at the session fidelity on the search grid (level 0).
    pub fn records(&self, pattern: Option<&str>) -> impl Iterator<Item = &Record> {
        let fidelity = self.fidelity;
        self.history.iter().filter(move |r| {
            r.design.pattern.as_deref() == pattern && r.fidelity == fidelity && r.level == 0
        })
    }

    /// Up to `n` evaluated points of `pattern` nearest `x` (unit coordinates) with their
    /// surrogate values (objective plus the penalty of the non-linear constraints), failed
    /// evaluations excluded.
    pub fn nearest(&self, pattern: Option<&str>, x: &[f64], n: usize) -> (Vec<Vec<f64>>, Vec<f64>) {
        let mut pts: Vec<(f64, &Record)> = self
            .records(pattern)
            .filter(|r| r.evaluation.is_some() && r.score.objective.is_finite())
            .map(|r| (dist(&r.unit, x), r))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.number.cmp(&b.1.number)));
        pts.truncate(n);
        (
            pts.iter().map(|(_, r)| r.unit.clone()).collect(),
            pts.iter().map(|(_, r)| r.score.model_value()).collect(),
        )
    }
}
