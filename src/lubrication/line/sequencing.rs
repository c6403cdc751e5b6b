//! The entry points of the line solver and the grid sequencing of a cold start: validation,
//! the cascade of coarser grids (each level's solution, resampled, starts the next finer one),
//! the Hertzian start, and the dense-LU retry of a GMRES level that did not converge.

use super::model::{Scales, grid};
use super::newton::{
    DENSE_MAX_UNKNOWNS, ExactStep, NewtonOut, WIDE_RETRY_ITERATIONS, WIDE_RETRY_RESIDUAL, newton,
    start_residual as start_residual_at,
};
use super::outputs::outputs;
use super::{
    LineProblem, LineSolution, LineSolverSettings, NewtonLinearSolver, SolveStatus, Squeeze,
};
use crate::error::{CimtError, Result};
use crate::lubrication::deformation::{DenseLineDeformation, FftLineDeformation, LineDeformation};
use crate::lubrication::film_formulas::moes_line_central;

/// Solves `problem` with the dense deformation operator.
pub fn solve_dense(problem: &LineProblem, settings: &LineSolverSettings) -> Result<LineSolution> {
    let mut d = DenseLineDeformation::hertzian(settings.nodes, settings.dx());
    solve(problem, settings, &mut d, None)
}

/// Solves `problem` with the DC-FFT deformation operator of the contact engine
/// ([`FftLineDeformation`]; same numbers as [`solve_dense`] to round-off).
pub fn solve_fft(problem: &LineProblem, settings: &LineSolverSettings) -> Result<LineSolution> {
    let mut d = FftLineDeformation::hertzian(settings.nodes, settings.dx())?;
    solve(problem, settings, &mut d, None)
}

/// Solves `problem` on `settings.nodes` nodes with deformation operator `deformation`
/// (Hertzian units, see [`LineDeformation`]). `warm` is a previous solution on the same grid
/// to start from. Non-convergence is reported in [`LineSolution::status`], not as an error.
pub fn solve<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    deformation: &mut D,
    warm: Option<&LineSolution>,
) -> Result<LineSolution> {
    solve_with_retry(problem, settings, deformation, warm, ExactRetry::OnNearMiss)
}

/// [`solve`] from the warm start `warm` (a solution on the same grid) without the exact-step
/// retry of a failed final level: for a continuation step (an amplitude ramp's), whose
/// cheaper way out of a failure is a shorter step. Non-convergence is reported in
/// [`LineSolution::status`].
pub(crate) fn solve_trial<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    deformation: &mut D,
    warm: &LineSolution,
) -> Result<LineSolution> {
    solve_with_retry(
        problem,
        settings,
        deformation,
        Some(warm),
        ExactRetry::Never,
    )
}

/// Whether a final level that failed with GMRES steps is solved again with exact steps
/// ([`newton_or_dense`]).
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum ExactRetry {
    /// When it came near convergence (the solver's default).
    OnNearMiss,
    /// Never: the failure is returned as it is.
    Never,
}

fn solve_with_retry<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    deformation: &mut D,
    warm: Option<&LineSolution>,
    retry: ExactRetry,
) -> Result<LineSolution> {
    validate_inputs(problem, settings, deformation)?;
    let n = settings.nodes;
    let scales = Scales::new(&problem.contact)?;
    let mut totals = Totals::default();
    let start = match warm {
        Some(w) if w.pressure.len() == n => Start::of(w, &scales),
        _ if settings.grid_sequencing && n >= 128 => {
            // Cascade: coarsest level (>= 64 nodes) from Hertz, each finer level from the
            // interpolated coarser solution.
            let mut sizes = vec![];
            let mut m = n;
            while (m - 1) / 2 + 1 >= 64 {
                m = (m - 1) / 2 + 1;
                sizes.push(m);
            }
            sizes.reverse();
            let mut prev: Option<Start> = None;
            for &nc in &sizes {
                let coarse_settings = LineSolverSettings {
                    nodes: nc,
                    grid_sequencing: false,
                    ..settings.clone()
                };
                let coarse_problem = LineProblem {
                    contact: problem.contact.clone(),
                    texture: resample(&problem.texture, nc),
                    temperature_rise: resample(&problem.temperature_rise, nc),
                    squeeze: problem.squeeze.as_ref().map(|q| Squeeze {
                        dt: q.dt,
                        previous_mass_per_area: resample(&q.previous_mass_per_area, nc),
                        older_mass_per_area: if q.older_mass_per_area.is_empty() {
                            Vec::new()
                        } else {
                            resample(&q.older_mass_per_area, nc)
                        },
                        scheme: q.scheme,
                    }),
                };
                // A GMRES level applies the kernel once per Jacobian product: the O(N log N)
                // operator there, the dense reference with the dense LU.
                let coarse = if coarse_settings.uses_gmres() {
                    let mut dc = FftLineDeformation::hertzian(nc, coarse_settings.dx())?;
                    coarse_level(
                        &coarse_problem,
                        &coarse_settings,
                        &scales,
                        &mut dc,
                        prev.take(),
                        &mut totals,
                    )?
                } else {
                    let mut dc = DenseLineDeformation::hertzian(nc, coarse_settings.dx());
                    coarse_level(
                        &coarse_problem,
                        &coarse_settings,
                        &scales,
                        &mut dc,
                        prev.take(),
                        &mut totals,
                    )?
                };
                if coarse.status == SolveStatus::Converged {
                    prev = Some(Start {
                        p: coarse.p,
                        h0: coarse.h0,
                    });
                }
            }
            match prev {
                Some(st) => Start {
                    p: resample(&st.p, n),
                    h0: st.h0,
                },
                None => hertz_start(settings, &scales, deformation, problem),
            }
        }
        _ => hertz_start(settings, &scales, deformation, problem),
    };
    let out = newton_or_dense(problem, settings, &scales, deformation, start, retry)?;
    totals.add(&out);
    Ok(outputs(
        problem,
        settings,
        &scales,
        deformation,
        out,
        &totals,
    ))
}

/// The scaled residual (max norm of the complementarity system, the quantity the solver's
/// convergence test uses, dimensionless) of `problem` at the warm start `warm`, on the grid
/// of `settings` with `deformation`: what [`solve`] from `warm` begins with, at the cost of
/// one residual evaluation. A time march uses it to choose between candidate starts.
pub fn start_residual<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    deformation: &mut D,
    warm: &LineSolution,
) -> Result<f64> {
    validate_inputs(problem, settings, deformation)?;
    if warm.pressure.len() != settings.nodes {
        return Err(CimtError::invalid(
            "warm.pressure.len()",
            warm.pressure.len(),
            format!("must equal nodes = {}", settings.nodes),
        ));
    }
    let scales = Scales::new(&problem.contact)?;
    Ok(start_residual_at(
        problem,
        settings,
        &scales,
        deformation,
        Start::of(warm, &scales),
    ))
}

/// The checks of [`solve`]'s inputs: the contact and settings, the operator's size and the
/// lengths and finiteness of the problem's nodal fields.
fn validate_inputs<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    deformation: &D,
) -> Result<()> {
    problem.contact.validate()?;
    settings.validate()?;
    let n = settings.nodes;
    if deformation.len() != n {
        return Err(CimtError::invalid(
            "deformation.len()",
            deformation.len(),
            format!("must equal nodes = {n}"),
        ));
    }
    for (name, v) in [
        ("texture", &problem.texture),
        ("temperature_rise", &problem.temperature_rise),
    ] {
        if !v.is_empty() && v.len() != n {
            return Err(CimtError::invalid(
                name,
                v.len(),
                format!("length must be 0 or nodes = {n}"),
            ));
        }
        if v.iter().any(|t| !t.is_finite()) {
            return Err(CimtError::invalid(
                name,
                "non-finite entry",
                "all entries must be finite",
            ));
        }
    }
    if let Some(q) = &problem.squeeze {
        if !(q.dt.is_finite() && q.dt > 0.0) {
            return Err(CimtError::invalid(
                "squeeze.dt",
                q.dt,
                "must be finite and > 0 s",
            ));
        }
        if q.previous_mass_per_area.len() != n
            || q.previous_mass_per_area.iter().any(|v| !v.is_finite())
        {
            return Err(CimtError::invalid(
                "squeeze.previous_mass_per_area",
                q.previous_mass_per_area.len(),
                format!("must hold {n} finite values (kg/m^2)"),
            ));
        }
        let older = &q.older_mass_per_area;
        if !(older.is_empty() || older.len() == n) || older.iter().any(|v| !v.is_finite()) {
            return Err(CimtError::invalid(
                "squeeze.older_mass_per_area",
                older.len(),
                format!("must be empty or hold {n} finite values (kg/m^2)"),
            ));
        }
    }
    Ok(())
}

/// Work counters summed over the grid levels of one solve.
#[derive(Debug, Default)]
pub(super) struct Totals {
    pub(super) iterations: usize,
    pub(super) extra_evals: usize,
    pub(super) linear_iterations: usize,
    pub(super) dense_steps: usize,
    pub(super) wide_band_steps: usize,
}

impl Totals {
    pub(super) fn add(&mut self, out: &NewtonOut) {
        self.iterations += out.iterations;
        self.linear_iterations += out.linear_iterations;
        self.dense_steps += out.dense_steps;
        self.wide_band_steps += out.wide_band_steps;
    }
}

/// One coarse level of the grid-sequencing cascade: from the coarser solution `prev`
/// (resampled) or from Hertz.
pub(super) fn coarse_level<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    scales: &Scales,
    def: &mut D,
    prev: Option<Start>,
    totals: &mut Totals,
) -> Result<NewtonOut> {
    let nc = settings.nodes;
    let cs = match prev {
        Some(st) => Start {
            p: resample(&st.p, nc),
            h0: st.h0,
        },
        None => hertz_start(settings, scales, def, problem),
    };
    let out = newton_or_dense(problem, settings, scales, def, cs, ExactRetry::OnNearMiss)?;
    totals.add(&out);
    totals.extra_evals += def.evaluations();
    Ok(out)
}

/// Linear resampling of a nodal field onto `m` nodes over the same interval (empty stays empty).
pub(crate) fn resample(v: &[f64], m: usize) -> Vec<f64> {
    if v.is_empty() {
        return Vec::new();
    }
    let n = v.len();
    (0..m)
        .map(|k| {
            let s = k as f64 * (n - 1) as f64 / (m - 1) as f64;
            let i = (s.floor() as usize).min(n - 2);
            let t = s - i as f64;
            v[i] * (1.0 - t) + v[i + 1] * t
        })
        .collect()
}

/// [`newton`]; when a GMRES level does not converge, the level again from the same start with
/// exact steps every iteration, so the fast path is never less robust than the exact one
/// (semismooth Newton on a hard textured case can take another path with inexact steps and
/// miss the solution). The exact steps of a GMRES solve are dense LU up to
/// [`DENSE_MAX_UNKNOWNS`] unknowns and wide-band GMRES above, so no path of the default
/// solver factors a large dense matrix; a wide-band retry is spent only on a level that came
/// within [`WIDE_RETRY_RESIDUAL`] and cycled there, and gets [`WIDE_RETRY_ITERATIONS`]
/// iterations. An explicit [`NewtonLinearSolver::DenseLu`] stays
/// dense at any size (the reference).
pub(super) fn newton_or_dense<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    s: &Scales,
    def: &mut D,
    start: Start,
    retry: ExactRetry,
) -> Result<NewtonOut> {
    if !settings.uses_gmres() {
        return newton(problem, settings, s, def, start, ExactStep::Dense);
    }
    let exact = if settings.nodes - 1 <= DENSE_MAX_UNKNOWNS {
        ExactStep::Dense
    } else {
        ExactStep::WideBand
    };
    let out = newton(problem, settings, s, def, start.clone(), exact)?;
    if out.status == SolveStatus::Converged
        || retry == ExactRetry::Never
        || (exact == ExactStep::WideBand
            && (out.residual.is_nan() || out.residual > WIDE_RETRY_RESIDUAL))
    {
        return Ok(out);
    }
    let exact_settings = LineSolverSettings {
        linear_solver: NewtonLinearSolver::DenseLu,
        max_iterations: match exact {
            ExactStep::Dense => settings.max_iterations,
            ExactStep::WideBand => settings.max_iterations.min(WIDE_RETRY_ITERATIONS),
        },
        ..settings.clone()
    };
    let mut again = newton(problem, &exact_settings, s, def, start, exact)?;
    again.iterations += out.iterations;
    again.linear_iterations += out.linear_iterations;
    again.dense_steps += out.dense_steps;
    again.wide_band_steps += out.wide_band_steps;
    Ok(again)
}

/// A Newton start: dimensionless pressure per node and H0.
#[derive(Clone)]
pub(super) struct Start {
    pub(super) p: Vec<f64>,
    pub(super) h0: f64,
}

impl Start {
    /// The dimensionless start from a solution on the same grid.
    fn of(w: &LineSolution, scales: &Scales) -> Self {
        Start {
            p: w.pressure.iter().map(|p| p / scales.p_h).collect(),
            h0: w.h0 * scales.r / (scales.b * scales.b),
        }
    }
}

/// Hertz pressure and an H0 that puts the central film at the Moes estimate.
pub(super) fn hertz_start<D: LineDeformation>(
    settings: &LineSolverSettings,
    s: &Scales,
    def: &mut D,
    problem: &LineProblem,
) -> Start {
    let x = grid(settings);
    let p: Vec<f64> = x
        .iter()
        .map(|&xi| (1.0 - xi * xi).max(0.0).sqrt())
        .collect();
    let mut v = vec![0.0; p.len()];
    def.apply(&p, &mut v);
    let hc = moes_line_central(&problem.contact.film_inputs()) / s.h_scale();
    let ic = x
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .map(|(i, _)| i)
        .unwrap_or(0);
    let tex = problem.texture.get(ic).copied().unwrap_or(0.0) / s.h_scale();
    Start {
        p,
        h0: hc - 0.5 * x[ic] * x[ic] - v[ic] - tex,
    }
}
