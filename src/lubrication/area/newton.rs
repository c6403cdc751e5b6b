//! The semismooth Newton iteration of the area solver: preconditioner refresh, GMRES steps,
//! the backtracking line search and, under JFO cavitation, the bounded non-monotone watchdog.

use super::model::{Evaluation, Model};
use super::solver::{INEXACT_RESIDUAL, INEXACT_TOLERANCE};
use super::{AreaPreconditioner, AreaProblem, AreaSolver, AreaSolverSettings, Cavitation};
use crate::error::Result;
use crate::lubrication::line::SolveStatus;

/// Residual target of a transient (squeeze) step: its mass balance against the previous step
/// holds to about the residual, and the window's per-step check asks for 1e-9.
pub(super) const TRANSIENT_RESIDUAL: f64 = 1e-12;
/// Convergence of the film fraction of the ruptured nodes under JFO (the update of `theta`
/// between Newton iterations, with the same contraction estimate as the pressure's). Looser
/// than the pressure's tolerance because the discrete equations determine `theta` less
/// sharply there: a ruptured zone's film mass is flat along x, so the limited Couette term's
/// differences sit inside its flat ramp, where the rows are quadratic in them and Newton only
/// halves `theta`'s error per iteration while the residual falls fourfold and then reaches
/// its round-off floor (the dimpled gear strip at B, 256 x 32: `theta` updates of 1e-4 at
/// residuals of 1e-9, and 46 % of the Newton iterations spent below 1e-9).
pub(super) const FILM_FRACTION_TOLERANCE: f64 = 1e-6;
/// The film fraction's convergence in an inexact solve ([`AreaSolver::set_inexact`]): such
/// iterates only steer the thermal coupling's temperature, which the film fraction of the
/// ruptured nodes enters only through their shear heat (about its own relative error). At
/// [`FILM_FRACTION_TOLERANCE`] they spent a third of the fine grid's GMRES products halving
/// `theta`'s error (the dimpled gear strip at B, 288 x 32, cold: 2,150 products in its nine
/// coupling iterations, 1,443 with this bound, and the exact last solve gives mu and the
/// central film to 2e-8).
pub(super) const INEXACT_FILM_FRACTION_TOLERANCE: f64 = 1e-4;
/// Non-monotone (watchdog) full steps a JFO solve may take when its line search fails.
pub(super) const JFO_WATCHDOG: usize = 8;
/// Largest growth of the merit a watchdog step may cause.
pub(super) const JFO_WATCHDOG_GROWTH: f64 = 10.0;
/// The unknown of a node that has just ruptured under JFO: `theta = 1 - JFO_RUPTURE`.
pub(super) const JFO_RUPTURE: f64 = 1e-12;

impl AreaSolver {
    /// Semismooth Newton from `start` (unknowns, H0) under `cavitation`; `cold`: no warm
    /// solution to start from.
    pub(super) fn newton(
        &mut self,
        problem: &AreaProblem,
        start: (Vec<f64>, f64),
        cold: bool,
        cavitation: Cavitation,
    ) -> Result<NewtonOut> {
        let settings = AreaSolverSettings {
            cavitation,
            ..self.settings.clone()
        };
        let g = self.g;
        let m = Model::new(problem, &settings, g);
        let n = g.n();
        let (mut p, mut h0) = start;
        // The unknown's floor: P >= 0 (Reynolds condition), theta = 1 + phi >= 0 (JFO).
        let floor = if m.mass_conserving() { -1.0 } else { 0.0 };
        let mut watchdog = if m.mass_conserving() { JFO_WATCHDOG } else { 0 };
        for (k, v) in p.iter_mut().enumerate() {
            if !g.is_unknown(k % g.nx, k / g.nx) {
                *v = 0.0;
            }
            *v = v.max(floor);
        }
        let mut ev = self.evaluate(&m, &p, h0);
        let mut diag = self.diagonal(&m, &ev);
        let (mut f, mut rows) = self.rows(&m, &ev, &p, &diag, true);
        let norm = |f: &[f64]| f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let merit = |f: &[f64]| f.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut fnorm = norm(&f);
        let mut fmerit = merit(&f);
        let (mut update, mut theta_update) = (f64::INFINITY, 0.0f64);
        let mut status = SolveStatus::MaxIterations;
        let (mut iterations, mut krylov, mut factorizations) = (0, 0, 0);
        for _ in 0..settings.max_iterations {
            iterations += 1;
            // The preconditioner is refactorized only when it has gone stale: GMRES needed
            // clearly more products than right after the last factorization (the Jacobian
            // drifts slowly between Newton steps and between time steps), or failed.
            let rhs: Vec<f64> = f.iter().map(|v| -v).collect();
            let fnorm_before = fnorm;
            // Inexact Newton: a loose linear solve far from the solution, tight near it. The
            // forcing 0.5 |F|^(1/2) keeps the convergence superlinear (order 1.5) without
            // over-solving the last steps, as 0.1 |F| did: cold 257^2 point contact 146 -> 101
            // GMRES products (383 MPa), 307 -> 197 (1 GPa); strip 512 x 64 210 -> 158.
            let forcing = (0.5 * fmerit.sqrt()).clamp(1e-8, 1e-2);
            let mut report;
            let mut step;
            let mut fresh = false;
            loop {
                if self.lu_fresh.is_none() || (cold && iterations == 1 && !fresh) {
                    self.factorize(&rows)?;
                    factorizations += 1;
                    fresh = true;
                }
                step = vec![0.0; n + 1];
                // A fresh multigrid cycle gets two restart cycles to converge GMRES; if it
                // does not, the exact sparse LU takes over for the rest of this solver's life.
                let trial = fresh && self.preconditioner_in_use() == AreaPreconditioner::Multigrid;
                let max_products = if trial {
                    2 * settings.gmres_restart
                } else {
                    usize::MAX
                };
                report = self.krylov_step(&rows, &rhs, &mut step, forcing, max_products);
                if trial && !report.converged {
                    krylov += report.iterations;
                    self.lu_fallback = true;
                    self.lu_fresh = None;
                    fresh = false;
                    continue;
                }
                if fresh {
                    self.lu_fresh = Some(report.iterations);
                    break;
                }
                let fresh_its = self.lu_fresh.unwrap_or(0);
                let stale =
                    !report.converged || report.iterations > fresh_its.saturating_mul(2) + 10;
                if stale {
                    // The products of the failed attempt count too.
                    krylov += report.iterations;
                    self.lu_fresh = None;
                    continue;
                }
                break;
            }
            krylov += report.iterations;
            if step.iter().any(|v| !v.is_finite()) {
                status = SolveStatus::Stalled;
                break;
            }
            let smax = step[..n].iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let mut t = if smax > 5.0 { 5.0 / smax } else { 1.0 };
            // The accepted trial point (unknowns, H0, its evaluation).
            let mut chosen: Option<(Vec<f64>, f64, Evaluation)> = None;
            // JFO's first (longest) trial, kept for the watchdog below, with its merit.
            let mut first_trial: Option<(Vec<f64>, f64, Evaluation, f64)> = None;
            for _ in 0..30 {
                let mut pt = p.clone();
                for k in 0..n {
                    pt[k] = p[k] + t * step[k];
                }
                if floor < 0.0 {
                    // JFO: a node changes state without carrying its step over the kink (a
                    // pressurized node whose P would go negative ruptures with theta = 1, a
                    // ruptured one whose theta would pass 1 fills with P = 0), as in a
                    // primal-dual active-set step; theta stays >= 0.
                    for k in 0..n {
                        let v = pt[k];
                        pt[k] = if p[k] >= 0.0 {
                            if v < 0.0 { -JFO_RUPTURE } else { v }
                        } else if v > 0.0 {
                            0.0
                        } else {
                            v.max(floor)
                        };
                    }
                }
                let h0t = h0 + t * step[n];
                let evt = self.evaluate(&m, &pt, h0t);
                let (ft, _) = self.rows(&m, &evt, &pt, &diag, false);
                let fm_t = merit(&ft);
                if fm_t.is_finite() && (fm_t < (1.0 - 1e-4 * t) * fmerit || norm(&ft) < 1e-13) {
                    chosen = Some((pt, h0t, evt));
                    break;
                }
                if floor < 0.0 && first_trial.is_none() && fm_t.is_finite() {
                    first_trial = Some((pt, h0t, evt, fm_t));
                }
                t *= 0.5;
            }
            if chosen.is_none() && watchdog > 0 {
                // JFO: where the iterate sits on the kink of a node's state (phi = 0), the
                // Jacobian takes one branch and the step may need the other, so the step need
                // not descend. A few non-monotone full steps (a watchdog, bounded growth of
                // the merit) let the active set change instead of stalling.
                if let Some((pt, h0t, evt, fm_t)) = first_trial.take()
                    && fm_t < JFO_WATCHDOG_GROWTH * fmerit
                {
                    watchdog -= 1;
                    chosen = Some((pt, h0t, evt));
                }
            }
            let accepted = chosen.is_some();
            if let Some((pt, h0t, evt)) = chosen {
                // The pressure's update (nodes pressurized before or after the step) and the
                // film fraction's (nodes ruptured on both sides of it).
                (update, theta_update) = (0..n).fold((0.0f64, 0.0f64), |(u, v), k| {
                    let d = (pt[k] - p[k]).abs();
                    if pt[k] < 0.0 && p[k] < 0.0 {
                        (u, v.max(d))
                    } else {
                        (u.max(d), v)
                    }
                });
                p = pt;
                h0 = h0t;
                ev = evt;
                diag = self.diagonal(&m, &ev);
                let (fnew, rnew) = self.rows(&m, &ev, &p, &diag, true);
                f = fnew;
                rows = rnew;
                fnorm = norm(&f);
                fmerit = merit(&f);
            }
            if !accepted {
                status = if fnorm < 1e-10 {
                    SolveStatus::Converged
                } else {
                    SolveStatus::Stalled
                };
                break;
            }
            // The error left in P, estimated as the last update times the residual's
            // contraction over the step: near the solution Newton converges superlinearly and
            // the next update is about that small (257^2 point contact: estimate 1.7e-9,
            // next update 1.5e-9), so the step that would only confirm it is saved. A slowly
            // contracting residual (ratio >= 1/2) falls back to the update itself.
            let ratio = fnorm / fnorm_before;
            let extrapolated = |u: f64| {
                if ratio < 0.5 {
                    u * ratio / (1.0 - ratio)
                } else {
                    u
                }
            };
            let (error, theta_error) = (extrapolated(update), extrapolated(theta_update));
            let (target, tolerance, theta_tolerance) = if problem.squeeze.is_some() {
                (
                    TRANSIENT_RESIDUAL.min(self.residual_target),
                    settings.tolerance,
                    FILM_FRACTION_TOLERANCE.max(settings.tolerance),
                )
            } else if self.inexact {
                (
                    INEXACT_RESIDUAL.max(self.residual_target),
                    INEXACT_TOLERANCE.max(settings.tolerance),
                    INEXACT_FILM_FRACTION_TOLERANCE.max(settings.tolerance),
                )
            } else {
                (
                    self.residual_target,
                    settings.tolerance,
                    FILM_FRACTION_TOLERANCE.max(settings.tolerance),
                )
            };
            if fnorm < target && error < tolerance && theta_error < theta_tolerance {
                status = SolveStatus::Converged;
                break;
            }
        }
        Ok(NewtonOut {
            p,
            h: ev.h,
            h0,
            iterations,
            krylov,
            factorizations,
            update,
            residual: fnorm,
            status,
        })
    }
}

/// The end state of one Newton solve (dimensionless) and its work counters.
pub(super) struct NewtonOut {
    pub(super) p: Vec<f64>,
    pub(super) h: Vec<f64>,
    pub(super) h0: f64,
    pub(super) iterations: usize,
    pub(super) krylov: usize,
    pub(super) factorizations: usize,
    pub(super) update: f64,
    pub(super) residual: f64,
    pub(super) status: SolveStatus,
}
