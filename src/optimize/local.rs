//! Local search of one pattern's continuous variables: Nelder–Mead (argmin) restarted about
//! the incumbent with shrinking simplices, with quadratic-surrogate trust-region steps
//! (see [`crate::optimize::surrogate`]) between the Nelder–Mead runs.
//!
//! Bounds: the search works in the unit cube. A vertex outside it is evaluated at its
//! clamped image with an added penalty `BOX_PENALTY (1 + |f|) ||u - clamp(u)||_1`, so the
//! simplex is pushed back inside and no design outside the bounds is ever evaluated.
//!
//! Rounds: Nelder–Mead from the incumbent with a simplex of size `size` until the standard
//! deviation of the simplex costs is below `tolerance` (argmin `sd_tolerance`) or
//! `5 (d + 1)` iterations; then up to two surrogate steps (accepted if they lower the
//! incumbent's cost; the trust radius doubles after a full-length accepted step, halves after
//! a rejected one). The next simplex size is the distance moved in the round (in
//! `[sqrt(tolerance), 0.25]`), or a quarter of the size after a round without improvement.
//! The search has converged when the size falls below `sqrt(tolerance)`.
//!
//! Noise: when designs are scored over several texture realizations (the same seeds for
//! every design), a round's improvement counts only if it exceeds [`NOISE_FACTOR`] standard
//! errors of the paired difference between the old and the new incumbent; otherwise the
//! search has converged to the noise and stops (a smaller simplex would only compare designs
//! whose differences are smaller still), instead of refining differences smaller than the
//! realization noise.

use std::cell::RefCell;

use argmin::core::{CostFunction, Error as ArgminError, Executor};
use argmin::solver::neldermead::NelderMead;

use crate::error::{CimtError, Result};
use crate::optimize::session::{Phase, Session};
use crate::optimize::surrogate::{self, StepConstraints, dist, n_coefficients};

/// Penalty factor of the distance outside the unit cube.
pub const BOX_PENALTY: f64 = 1.0e3;

/// Largest initial simplex (and restart) size, unit-cube units.
pub const MAX_SIZE: f64 = 0.25;

/// Nelder–Mead iterations per round, per dimension plus one.
pub const NM_ITERATIONS_PER_DIMENSION: u64 = 5;

/// Rounds of restarted Nelder–Mead at most.
pub const MAX_ROUNDS: usize = 200;

/// An improvement of a round counts only if it exceeds this many standard errors of the
/// difference between the old and the new incumbent over their paired texture realizations
/// ([`crate::optimize::score::Scoring::difference_std`]; two: about 95 % confidence).
pub const NOISE_FACTOR: f64 = 2.0;

pub(crate) const BUDGET_EXHAUSTED: &str = "evaluation budget exhausted";

/// Settings of [`local_search`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalSettings {
    /// Nelder–Mead standard-deviation tolerance of the simplex costs; the smallest simplex
    /// and trust-region size is its square root.
    pub tolerance: f64,
    /// Take surrogate steps.
    pub surrogate: bool,
    /// Initial simplex size (unit-cube units).
    pub initial_size: f64,
}

/// Statistics of the surrogate steps.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct SurrogateStats {
    /// Steps solved by clarabel and evaluated.
    pub steps: usize,
    /// Steps that lowered the incumbent's cost.
    pub accepted: usize,
    /// Steps whose model Hessian was convexified.
    pub convexified: usize,
    /// Largest constraint violation of clarabel's solutions (unit-cube units).
    pub max_solver_violation: f64,
}

/// The argmin cost function: the session's search cost in the unit cube with the box
/// penalty.
struct Cost<'s, 'a> {
    session: RefCell<&'s mut Session<'a>>,
    pattern: Option<String>,
}

impl CostFunction for Cost<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Vec<f64>) -> std::result::Result<f64, ArgminError> {
        cost_of(&mut self.session.borrow_mut(), self.pattern.as_deref(), u)
    }
}

pub(crate) fn cost_of(
    session: &mut Session<'_>,
    pattern: Option<&str>,
    u: &[f64],
) -> std::result::Result<f64, ArgminError> {
    let c: Vec<f64> = u
        .iter()
        .map(|x| if x.is_nan() { 0.5 } else { x.clamp(0.0, 1.0) })
        .collect();
    let outside: f64 = u.iter().zip(&c).map(|(a, b)| (a - b).abs()).sum();
    match session.eval(pattern, &c, Phase::Search) {
        Some(f) => Ok(f + BOX_PENALTY * (1.0 + f.abs()) * outside),
        None => Err(ArgminError::msg(BUDGET_EXHAUSTED)),
    }
}

/// The outcome of an argmin run on the session: `Ok(true)` if it ended by its own
/// termination rule (converged or its iteration limit), `Ok(false)` if the session's budget
/// ran out (`exhausted`, read from the session after the run: the cost function's error is
/// how the budget stops argmin, and the session, not the error's text, says why).
pub(crate) fn finished(res: std::result::Result<(), ArgminError>, exhausted: bool) -> Result<bool> {
    match res {
        Ok(()) => Ok(true),
        Err(_) if exhausted => Ok(false),
        Err(e) => Err(CimtError::NotConverged {
            solver: format!("argmin ({e})"),
            iterations: 0,
            residual: f64::NAN,
            tolerance: 0.0,
        }),
    }
}

/// One Nelder–Mead run from `x` with a simplex of size `size` (vertex `k` moved by `size`
/// along axis `k`, inward at the upper bound). `Ok(false)` when the budget ran out.
pub fn nelder_mead(
    session: &mut Session<'_>,
    pattern: Option<&str>,
    x: &[f64],
    size: f64,
    tolerance: f64,
) -> Result<bool> {
    let d = x.len();
    let mut simplex = vec![x.to_vec()];
    for k in 0..d {
        let mut v = x.to_vec();
        v[k] = if v[k] + size <= 1.0 {
            v[k] + size
        } else {
            v[k] - size
        };
        simplex.push(v);
    }
    // argmin's Nelder–Mead unwraps the costs of its initial simplex (it would panic if the
    // budget ran out there): evaluate the vertices first, so that its start reads the cache.
    for v in &simplex {
        if cost_of(session, pattern, v).is_err() {
            return Ok(false);
        }
    }
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(tolerance)
        .map_err(|e| CimtError::invalid("optimizer.tolerance", tolerance, e.to_string()))?;
    let cost = Cost {
        session: RefCell::new(&mut *session),
        pattern: pattern.map(str::to_string),
    };
    let res = Executor::new(cost, solver)
        .configure(|s| s.max_iters(NM_ITERATIONS_PER_DIMENSION * (d as u64 + 1)))
        .run()
        .map(|_| ());
    finished(res, session.exhausted())
}

/// The linear constraints of `pattern` in unit-cube coordinates about `x` (log-scaled
/// variables linearized at `x`; rows scaled by the constraint's scale).
pub fn unit_constraints(
    session: &Session<'_>,
    pattern: Option<&str>,
    x: &[f64],
) -> StepConstraints {
    let scoring = session.scoring();
    let active = scoring.space.active(pattern);
    let mut a = Vec::new();
    let mut b = Vec::new();
    for c in scoring.bound(pattern) {
        let mut row = vec![0.0; active.len()];
        let mut rhs = c.b;
        for (k, &i) in active.iter().enumerate() {
            let v = &scoring.space.variables[i];
            if v.log_scale {
                let x0 = v.from_unit(x[k]);
                let slope = x0 * (v.upper / v.lower).ln();
                row[k] = c.a[k] * slope;
                rhs -= c.a[k] * (x0 - slope * x[k]);
            } else {
                row[k] = c.a[k] * (v.upper - v.lower);
                rhs -= c.a[k] * v.lower;
            }
        }
        a.push(row.iter().map(|r| r / c.scale).collect());
        b.push(rhs / c.scale);
    }
    StepConstraints { a, b }
}

/// Outcome of one surrogate step.
enum StepOutcome {
    Improved {
        length: f64,
    },
    NotImproved,
    /// The model's constrained minimizer is the incumbent itself.
    Stationary,
    Unavailable,
    Exhausted,
}

fn surrogate_step(
    session: &mut Session<'_>,
    pattern: Option<&str>,
    delta: f64,
    stats: &mut SurrogateStats,
) -> Result<StepOutcome> {
    let Some(inc) = session.incumbent(pattern) else {
        return Ok(StepOutcome::Unavailable);
    };
    let (x, f) = (inc.unit.clone(), inc.score.cost);
    let d = x.len();
    let m = n_coefficients(d);
    let (pts, vals) = session.nearest(pattern, &x, 2 * m);
    if pts.len() < m {
        return Ok(StepOutcome::Unavailable);
    }
    let Ok(model) = surrogate::fit_quadratic(&pts, &vals, &x) else {
        return Ok(StepOutcome::Unavailable);
    };
    let cons = unit_constraints(session, pattern, &x);
    let Some(step) = surrogate::trust_region_step(&model, delta, &cons)? else {
        return Ok(StepOutcome::Unavailable);
    };
    if step.length < 1e-14 {
        return Ok(StepOutcome::Stationary);
    }
    match session.eval(pattern, &step.x, Phase::Surrogate) {
        None => Ok(StepOutcome::Exhausted),
        Some(c) => {
            stats.steps += 1;
            stats.convexified += usize::from(step.convexified);
            stats.max_solver_violation = stats.max_solver_violation.max(step.solver_violation);
            if c < f {
                stats.accepted += 1;
                Ok(StepOutcome::Improved {
                    length: step.length,
                })
            } else {
                Ok(StepOutcome::NotImproved)
            }
        }
    }
}

/// Restarted Nelder–Mead with surrogate steps from `start` (unit coordinates of the
/// pattern's active variables) until converged or the session's limit. Returns whether it
/// converged (see the module documentation).
pub fn local_search(
    session: &mut Session<'_>,
    pattern: Option<&str>,
    start: &[f64],
    settings: &LocalSettings,
    stats: &mut SurrogateStats,
) -> Result<bool> {
    let d = start.len();
    if d == 0 {
        let _ = session.eval(pattern, start, Phase::Search);
        return Ok(true);
    }
    let min_size = settings.tolerance.sqrt();
    let mut size = settings.initial_size.clamp(min_size, MAX_SIZE);
    let mut delta = size;
    let mut x = start.to_vec();
    if session.eval(pattern, &x, Phase::Search).is_none() {
        return Ok(false);
    }
    for _ in 0..MAX_ROUNDS {
        let (before, before_eval) = session
            .incumbent(pattern)
            .map_or((f64::INFINITY, None), |r| {
                (r.score.cost, r.evaluation.clone())
            });
        if !nelder_mead(session, pattern, &x, size, settings.tolerance)? {
            return Ok(false);
        }
        let mut stationary = false;
        if settings.surrogate {
            for _ in 0..2 {
                match surrogate_step(session, pattern, delta, stats)? {
                    StepOutcome::Improved { length } => {
                        if length > 0.9 * delta {
                            delta = (2.0 * delta).min(0.5);
                        }
                    }
                    StepOutcome::NotImproved => {
                        delta = (0.5 * delta).max(min_size);
                        break;
                    }
                    StepOutcome::Stationary => {
                        stationary = true;
                        break;
                    }
                    StepOutcome::Unavailable => break,
                    StepOutcome::Exhausted => return Ok(false),
                }
            }
        }
        let inc = session.incumbent(pattern).expect("evaluated above");
        let after = inc.score.cost;
        let moved = dist(&inc.unit, &x);
        // The realization noise of the difference between the old and the new incumbent:
        // the search does not refine differences it cannot tell from the texture's luck.
        let noise = match (before_eval.as_ref(), inc.evaluation.as_ref()) {
            (Some(b), Some(a)) => session
                .scoring()
                .difference_std(a, b)
                .map_or(0.0, |se| NOISE_FACTOR * se),
            _ => 0.0,
        };
        x = inc.unit.clone();
        let gain = before - after;
        if noise > 0.0 && gain <= noise {
            // Noise-limited: a smaller simplex would only compare designs whose difference
            // the realizations cannot resolve either.
            session.noise_stops += 1;
            return Ok(true);
        }
        if gain > settings.tolerance * (1.0 + after.abs()) {
            size = (0.5 * moved).clamp(min_size, size);
        } else if stationary {
            return Ok(true);
        } else {
            size *= 0.25;
        }
        if size < min_size {
            return Ok(true);
        }
    }
    Ok(true)
}
