//! The semismooth Newton iteration on the complementarity system: inexact Newton–Krylov
//! steps (Eisenstat–Walker forcing, band-preconditioned GMRES) or dense-LU steps, and the
//! backtracking line search that globalizes both.

use std::f64::consts::PI;

use faer::Mat;

use super::jacobian::{Row, StructuredJacobian, complementarity, contact_scale, diagonal};
use super::linear::{BandPreconditioner, gmres, lu_solve};
use super::model::{Evaluation, Model, Scales, evaluate, grid};
use super::sequencing::Start;
use super::{LineProblem, LineSolverSettings, SolveStatus};
use crate::error::Result;
use crate::lubrication::deformation::LineDeformation;

/// The end state of one Newton solve on one grid (dimensionless) and its work counters.
pub(super) struct NewtonOut {
    pub(super) p: Vec<f64>,
    pub(super) h: Vec<f64>,
    pub(super) h0: f64,
    pub(super) iterations: usize,
    pub(super) linear_iterations: usize,
    pub(super) dense_steps: usize,
    pub(super) wide_band_steps: usize,
    pub(super) update: f64,
    pub(super) residual: f64,
    pub(super) status: SolveStatus,
}

/// Half-width of the kernel band kept in the GMRES preconditioner (measured fastest at 256 to
/// 1024 nodes among 2, 3, 4, 6, 8, 16, 24, 32: 4 and 3 tie).
pub(super) const PRECONDITIONER_BAND: usize = 4;
/// Smallest Eisenstat–Walker forcing term (and the forcing of a retried step).
pub(super) const EW_MIN: f64 = 1e-10;
/// Krylov basis size before a restart.
pub(super) const GMRES_RESTART: usize = 40;
/// GMRES products per Newton step before the step falls back to an exact step.
pub(super) const GMRES_MAX_PRODUCTS: usize = 200;
/// Newton iterations over which the merit must move by more than [`STALL_SPREAD`]
/// (relative), or the solve stops as stalled.
pub(super) const STALL_WINDOW: usize = 10;
/// Relative spread of the merit over [`STALL_WINDOW`] iterations that counts as a cycle.
pub(super) const STALL_SPREAD: f64 = 1e-4;
/// Largest system (unknowns) whose exact Newton step is a dense LU. Above it the exact step
/// is the wide-band GMRES of [`wide_band_step`]: a dense LU of 2,048 unknowns costs ~50 ms
/// and 32 MB, of 8,192 unknowns ~3 s and 0.5 GB, per step.
pub(super) const DENSE_MAX_UNKNOWNS: usize = 520;
/// Half-width of the kernel band in the preconditioner of the wide-band exact step (32
/// halves the cost of 64 per step at 4,096 nodes for a few more products).
pub(super) const WIDE_BAND: usize = 32;
/// Krylov basis size of the wide-band exact step.
pub(super) const WIDE_RESTART: usize = 120;
/// GMRES products allowed to the wide-band exact step (a rescuing step takes 30 to 60).
pub(super) const WIDE_MAX_PRODUCTS: usize = 600;
/// Newton iterations of a level's wide-band retry. Exact steps that rescue a level converge
/// in 5 or 6 (measured: the mixed-regime Stribeck sweep at 2,049 nodes); a retry that
/// cycles for 80 iterations at ~1,500 products each took 21–28 s at 1,024 nodes and did not
/// converge either.
pub(super) const WIDE_RETRY_ITERATIONS: usize = 15;
/// Largest final residual of a failed GMRES level that earns the wide-band retry. The levels
/// exact steps rescued ended at 2e-7 to 1e-6, cycling near the solution; the retries of
/// levels that ended at 1e-2 to 10 (an amplitude-ramp step too long) never converged.
pub(super) const WIDE_RETRY_RESIDUAL: f64 = 1e-3;
/// Relative residual the wide-band exact step aims at (the dense LU's is round-off).
pub(super) const WIDE_TOLERANCE: f64 = 1e-12;

/// How an exact Newton step was solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum ExactStep {
    /// Dense LU (at most [`DENSE_MAX_UNKNOWNS`] unknowns, or asked for).
    Dense,
    /// Wide-band-preconditioned GMRES to [`WIDE_TOLERANCE`].
    WideBand,
}

/// The dense-LU Newton step `J s = -F`.
pub(super) fn dense_step(j: &StructuredJacobian, kernel: &[f64], f: &[f64]) -> Vec<f64> {
    let nu = j.len();
    let mut jac = vec![0.0; nu * nu];
    j.dense(kernel, &mut jac);
    let mut a = Mat::from_fn(nu, nu, |r, c| jac[r * nu + c]);
    let mut rhs = Mat::from_fn(nu, 1, |r, _| -f[r]);
    lu_solve(&mut a, &mut rhs);
    (0..nu).map(|r| rhs[(r, 0)]).collect()
}

/// The wide-band exact step `J s = -F`: GMRES preconditioned by the banded LU of the
/// Jacobian with [`WIDE_BAND`] kernel diagonals on each side, solved to [`WIDE_TOLERANCE`];
/// O(N w^2) to factor and O(N log N) per product, so it scales where the dense LU does not.
/// Returns the step and the products spent; a preconditioner that cannot be factored gives
/// non-finite entries (the caller's stall test).
#[allow(clippy::too_many_arguments)]
pub(super) fn wide_band_step<D: LineDeformation>(
    j: &StructuredJacobian,
    def: &mut D,
    kernel: &[f64],
    f: &[f64],
    rows: &[Row],
    e: &mut [f64],
    u: &mut [f64],
) -> (Vec<f64>, usize) {
    let nu = j.len();
    let Some(pc) = BandPreconditioner::new(j, kernel, WIDE_BAND.min(nu)) else {
        return (vec![f64::NAN; nu], 0);
    };
    let rhs: Vec<f64> = f.iter().map(|v| -v).collect();
    let fmerit = f.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut step = vec![0.0; nu];
    let (its, _) = gmres(
        |v, out| j.apply(def, v, out, e, u),
        |v| pc.apply(v),
        &rhs,
        &mut step,
        (WIDE_TOLERANCE * fmerit).max(1e-300),
        WIDE_RESTART,
        WIDE_MAX_PRODUCTS,
    );
    exact_identity_rows(&mut step, f, rows);
    (step, its)
}

/// The rows `P_i = 0` (cavitation) are exact identities: make them exact in the step too, so
/// that a cavitated node stays at exactly zero pressure.
fn exact_identity_rows(step: &mut [f64], f: &[f64], rows: &[Row]) {
    let nu = step.len();
    for (r, sr) in step[..nu - 1].iter_mut().enumerate() {
        if rows[r + 1] == Row::Cavitated {
            *sr = -f[r];
        }
    }
}

/// An accepted line-search point.
pub(super) struct Accepted {
    pub(super) p: Vec<f64>,
    pub(super) h0: f64,
    pub(super) ev: Evaluation,
    pub(super) update: f64,
}

/// Backtracking line search along `step` on the L2 merit of F (Armijo, scaling `diag`
/// frozen), with a cap of 5 on the pressure change.
#[allow(clippy::too_many_arguments)]
pub(super) fn line_search<D: LineDeformation>(
    m: &Model,
    def: &mut D,
    x: &[f64],
    p: &[f64],
    h0: f64,
    step: &[f64],
    diag: &[f64],
    contact: Option<f64>,
    fmerit: f64,
    kp: &mut [f64],
) -> Option<Accepted> {
    let n = p.len();
    let nu = n - 1;
    let dx = m.settings.dx();
    let load_target = 0.5 * PI;
    let smax = step[..nu - 1].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut t = if smax > 5.0 { 5.0 / smax } else { 1.0 };
    for _ in 0..40 {
        let mut pt = p.to_vec();
        for i in 1..n - 1 {
            pt[i] = p[i] + t * step[i - 1];
        }
        let h0t = h0 + t * step[nu - 1];
        let evt = evaluate(m, def, x, &pt, h0t, kp);
        let (ft, _) = complementarity(&evt, &pt, diag, dx, load_target, contact);
        let fn_t = ft.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let fm_t = ft.iter().map(|v| v * v).sum::<f64>().sqrt();
        // Armijo on the L2 merit (scaling frozen within the line search).
        if fm_t.is_finite() && (fm_t < (1.0 - 1e-4 * t) * fmerit || fn_t < 1e-13) {
            let update = (1..n - 1).fold(0.0f64, |a, i| a.max((pt[i] - p[i]).abs()));
            return Some(Accepted {
                p: pt,
                h0: h0t,
                ev: evt,
                update,
            });
        }
        t *= 0.5;
    }
    None
}

/// A Newton iterate and its residual: pressure and H0 (dimensionless), the model's
/// evaluation there, the row scaling and the scaled complementarity residual with its rows.
struct State {
    p: Vec<f64>,
    h0: f64,
    ev: Evaluation,
    diag: Vec<f64>,
    f: Vec<f64>,
    rows: Vec<Row>,
}

/// The first iterate of [`newton`] from `start`: the pressure clipped to `p >= 0` with zero
/// boundary values, evaluated.
fn initial_state<D: LineDeformation>(
    m: &Model,
    def: &mut D,
    x: &[f64],
    start: Start,
    contact: Option<f64>,
    kp: &mut [f64],
) -> State {
    let n = start.p.len();
    let mut p = start.p;
    p[0] = 0.0;
    p[n - 1] = 0.0;
    for v in p.iter_mut() {
        *v = v.max(0.0);
    }
    let h0 = start.h0;
    let ev = evaluate(m, def, x, &p, h0, kp);
    let diag = diagonal(m, def, &ev, &p);
    let (f, rows) = complementarity(&ev, &p, &diag, m.settings.dx(), 0.5 * PI, contact);
    State {
        p,
        h0,
        ev,
        diag,
        f,
        rows,
    }
}

/// The scaled residual (max norm) that [`newton`] would start from at `start`: one model
/// evaluation, no Newton step. Used to choose between candidate starts.
pub(super) fn start_residual<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    s: &Scales,
    def: &mut D,
    start: Start,
) -> f64 {
    let m = Model::new(problem, settings, *s);
    let x = grid(settings);
    let contact = settings.contact_constraint.then_some(contact_scale(def));
    let mut kp = vec![0.0; settings.nodes];
    let st = initial_state(&m, def, &x, start, contact, &mut kp);
    st.f.iter().fold(0.0f64, |a, v| a.max(v.abs()))
}

/// Semismooth Newton from `start` on the grid of `settings` (see the module doc of the line
/// solver for the step choice); `exact` solves the steps that GMRES does not (all of them
/// without GMRES).
pub(super) fn newton<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    s: &Scales,
    def: &mut D,
    start: Start,
    exact: ExactStep,
) -> Result<NewtonOut> {
    let m = Model::new(problem, settings, *s);
    let n = settings.nodes;
    let nu = n - 1;
    let dx = settings.dx();
    let x = grid(settings);
    let load_target = 0.5 * PI;
    let kernel: Vec<f64> = (0..n).map(|k| def.coefficient(k as isize)).collect();
    let c_contact = contact_scale(def);
    let contact = settings.contact_constraint.then_some(c_contact);
    let mut kp = vec![0.0; n];
    let State {
        mut p,
        mut h0,
        mut ev,
        mut diag,
        mut f,
        mut rows,
    } = initial_state(&m, def, &x, start, contact, &mut kp);
    let norm = |f: &[f64]| f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let merit = |f: &[f64]| f.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut fnorm = norm(&f);
    let mut fmerit = merit(&f);
    let mut update = f64::INFINITY;
    let mut status = SolveStatus::MaxIterations;
    let mut iterations = 0;
    let mut linear_iterations = 0;
    let mut dense_steps = 0;
    let mut wide_band_steps = 0;
    let use_gmres = settings.uses_gmres();
    // Eisenstat–Walker forcing (their choice 2: gamma = 0.9, alpha = 2, with the safeguard).
    let (ew_gamma, ew_max) = (0.9, 0.1);
    let mut eta = ew_max;
    let mut prev_merit = f64::NAN;
    let mut merits = vec![fmerit];
    let (mut e, mut u) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..settings.max_iterations {
        iterations += 1;
        let jac = StructuredJacobian::new(&m, &ev, &p, &diag, &rows, c_contact);
        let rhs: Vec<f64> = f.iter().map(|v| -v).collect();
        let mut accepted = None;
        let mut tight_rejected = false;
        if use_gmres {
            if prev_merit.is_finite() {
                let ratio = fmerit / prev_merit;
                let mut next = ew_gamma * ratio * ratio;
                let safeguard = ew_gamma * eta * eta;
                if safeguard > 0.1 {
                    next = next.max(safeguard);
                }
                eta = next.clamp(EW_MIN, ew_max);
            }
            if let Some(pc) = BandPreconditioner::new(&jac, &kernel, PRECONDITIONER_BAND) {
                // The forcing term first; if the line search rejects that step, a tight solve.
                let forcing = [eta, EW_MIN];
                for &eta_try in forcing.iter().take(if eta > EW_MIN { 2 } else { 1 }) {
                    let mut step = vec![0.0; nu];
                    let tol = (eta_try * fmerit).max(1e-14);
                    let (its, res) = gmres(
                        |v, out| jac.apply(def, v, out, &mut e, &mut u),
                        |v| pc.apply(v),
                        &rhs,
                        &mut step,
                        tol,
                        GMRES_RESTART,
                        GMRES_MAX_PRODUCTS,
                    );
                    linear_iterations += its;
                    exact_identity_rows(&mut step, &f, &rows);
                    // Accept an inexact step that at least halves the linear model (or meets
                    // its tolerance, at round-off).
                    if (res < 0.5 * fmerit || res <= tol) && step.iter().all(|v| v.is_finite()) {
                        accepted = line_search(
                            &m, def, &x, &p, h0, &step, &diag, contact, fmerit, &mut kp,
                        );
                        if accepted.is_some() {
                            break;
                        }
                        tight_rejected = eta_try <= EW_MIN;
                    }
                }
            }
        }
        if accepted.is_none() && tight_rejected && fnorm < 1e-10 {
            // At round-off even a tight GMRES step cannot reduce the residual: the dense
            // path's own exit below, without an O(N^3) step that could not do better.
            status = SolveStatus::Converged;
            break;
        }
        if accepted.is_none() {
            // The exact step: the only one without GMRES, the fallback with it.
            let step = match exact {
                ExactStep::Dense => {
                    dense_steps += 1;
                    dense_step(&jac, &kernel, &f)
                }
                ExactStep::WideBand => {
                    wide_band_steps += 1;
                    let (step, its) = wide_band_step(&jac, def, &kernel, &f, &rows, &mut e, &mut u);
                    linear_iterations += its;
                    step
                }
            };
            if step.iter().any(|v| !v.is_finite()) {
                status = SolveStatus::Stalled;
                break;
            }
            accepted = line_search(&m, def, &x, &p, h0, &step, &diag, contact, fmerit, &mut kp);
        }
        let Some(acc) = accepted else {
            // Converged to round-off if the residual is already tiny.
            if fnorm < 1e-10 {
                status = SolveStatus::Converged;
            } else {
                status = SolveStatus::Stalled;
            }
            break;
        };
        update = acc.update;
        p = acc.p;
        h0 = acc.h0;
        ev = acc.ev;
        // New scaling at the accepted point.
        diag = diagonal(&m, def, &ev, &p);
        let (fnew, rnew) = complementarity(&ev, &p, &diag, dx, load_target, contact);
        f = fnew;
        rows = rnew;
        fnorm = norm(&f);
        prev_merit = fmerit;
        fmerit = merit(&f);
        if (update < settings.tolerance && fnorm < 1e-8) || fnorm < settings.residual_tolerance {
            status = SolveStatus::Converged;
            break;
        }
        merits.push(fmerit);
        if merits.len() > STALL_WINDOW {
            let last = &merits[merits.len() - STALL_WINDOW - 1..];
            let hi = last.iter().fold(0.0f64, |a, &v| a.max(v));
            let lo = last.iter().fold(f64::INFINITY, |a, &v| a.min(v));
            if hi - lo <= STALL_SPREAD * hi {
                // A cycle between active sets (measured: 60 iterations within 1.4e-5 of one
                // merit), not an approach: the merit is not monotone across iterations (the
                // scaling changes), so a converging solve moves it by percents. At round-off
                // it is the dense path's own exit.
                status = if fnorm < 1e-10 {
                    SolveStatus::Converged
                } else {
                    SolveStatus::Stalled
                };
                break;
            }
        }
    }
    Ok(NewtonOut {
        p,
        h: ev.h,
        h0,
        iterations,
        linear_iterations,
        dense_steps,
        wide_band_steps,
        update,
        residual: fnorm,
        status,
    })
}
