//! The iteration of Fig. 3: dynamics -> loads at the positions -> contact model -> friction
//! table -> dynamics, until the mesh force converges (Eq. 1).

use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use crate::error::{CimtError, Result};
use crate::gear::{DynamicsResult, FrictionModel, FrictionTable, GearDynamics, SolverSettings};

use super::contact_model::{ContactModel, PositionInput, PositionOutput, PositionSeed};

/// Settings of the coupled loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoupledSettings {
    /// Contact-model positions over the path of contact (at the midpoints of equal segments of
    /// [s_A, s_E], so neither the path ends nor, in general, the pitch point itself), >= 2.
    pub positions: usize,
    /// Convergence tolerance of Eq. 1's residual `Σ|F^k - F^(k-1)| / Σ F^k` (default 1e-5).
    pub tolerance: f64,
    /// Maximum contact-model passes (default 30).
    pub max_iterations: usize,
    /// Upper limit of the `C_m` handed to the dynamics, N s/m; `None`: the stability limit of
    /// the explicit integrator ([`damping_limit`]).
    pub damping_limit: Option<f64>,
    /// Which solution each position's contact solve starts from.
    pub warm_start: WarmStart,
    /// Relative load change below which a position keeps its last solve instead of being
    /// solved again (0: every position in every pass). A position solved at the load `F0`
    /// whose converged result stands keeps it in a later pass whose load `F` has
    /// `|F - F0| <= reuse_load_change F0`; its friction-table entries are then those of a load
    /// within that fraction of the final one (default 1e-3, `[solver] reuse_load_change`).
    pub reuse_load_change: f64,
    /// Dynamics integration settings.
    pub dynamics: SolverSettings,
}

/// Where a position's contact solve starts from in the passes after the first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum WarmStart {
    /// The first pass's converged solution at the same position (default). Each position's
    /// result is then a function of its load alone, so the loop is a true fixed-point
    /// iteration. (In the mixed regime the solution depends on the start: starting from the
    /// previous pass, the paper case's residual cycles between 1e-4 and 1e-3 indefinitely.)
    #[default]
    FirstPass,
    /// The previous pass's solution at the same position.
    Previous,
}

/// One event of a running coupled simulation, for progress displays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoupledProgress {
    /// A dynamics run finished (`iteration` 0 is the friction-free start).
    Dynamics {
        /// Coupling iteration.
        iteration: usize,
    },
    /// A contact position finished.
    Position {
        /// Coupling iteration (1-based).
        iteration: usize,
        /// Positions finished in this iteration.
        done: usize,
        /// Positions per iteration.
        total: usize,
    },
    /// Eq. 1's residual after a dynamics run.
    Residual {
        /// Coupling iteration.
        iteration: usize,
        /// The residual.
        residual: f64,
    },
    /// The discretisation error estimate's run starts: the same run on `nodes` nodes (half
    /// the problem's), with its own events. It goes first, and its converged end starts the
    /// run on the problem's grid ([`CoupledProgress::ResolvedRun`]).
    ErrorEstimate {
        /// Grid nodes of the estimate's run.
        nodes: usize,
    },
    /// The run on the problem's own grid starts, with its own events.
    ResolvedRun {
        /// Grid nodes.
        nodes: usize,
        /// True when it starts from the error estimate's converged run ([`CoupledStart`]).
        from_coarse: bool,
    },
}

/// Wall-clock seconds per stage of the loop.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StageSeconds {
    /// Dynamics integrations.
    pub dynamics: f64,
    /// Contact-model solves (wall clock of the parallel passes).
    pub contact: f64,
    /// Sum of the per-position solve times (CPU-like; divide by `contact` for the speed-up).
    pub contact_cpu: f64,
}

/// Result of [`simulate_coupled`].
#[derive(Debug, Clone, Serialize)]
pub struct CoupledResult {
    /// True when Eq. 1's residual fell below the tolerance within the iteration limit, every
    /// dynamics run became periodic and every position's contact solve of the last pass
    /// converged (a position listed in `kept_previous_at` makes it false).
    pub converged: bool,
    /// True when the residual criterion alone was met.
    pub residual_converged: bool,
    /// Contact-model passes performed.
    pub iterations: usize,
    /// Eq. 1's residual after each contact-model pass and the dynamics run that followed.
    pub residual_history: Vec<f64>,
    /// The positions' outputs of the last pass (lubrication solver's sign convention).
    pub positions: Vec<PositionOutput>,
    /// The friction table of the last pass as fed to the dynamics (x-forces on the pinion,
    /// `C_m` limited).
    pub table: FrictionTable,
    /// The `C_m` limit applied, N s/m.
    pub damping_limit: f64,
    /// Positions (m) whose `C_m` was cut to the limit in the last pass.
    pub damping_limited_at: Vec<f64>,
    /// Positions (m) whose contact solve did not converge in the last pass and has no
    /// earlier converged result.
    pub unconverged_at: Vec<f64>,
    /// Positions (m) whose contact solve did not converge in the last pass, where the
    /// previous pass's converged result was kept.
    pub kept_previous_at: Vec<f64>,
    /// Positions (m) whose result in the last pass is an earlier pass's solve, kept because
    /// their load had moved by at most `reuse_load_change` since (the output's `force` is
    /// the load it was solved at).
    pub reused_at: Vec<f64>,
    /// Contact solves performed in each pass (positions minus the reused ones).
    pub solves_per_pass: Vec<usize>,
    /// Positions (m) whose contact solve gave no result in the last pass (no finite
    /// friction: a moving window whose steady start failed, say) and had no earlier
    /// converged result: their friction-table entries were interpolated from the
    /// neighbouring positions (linear in s; the nearest one beyond the ends). They are in
    /// `unconverged_at` too.
    pub interpolated_at: Vec<f64>,
    /// The last dynamics run.
    pub dynamics: DynamicsResult,
    /// Wall-clock seconds per stage.
    pub stage_seconds: StageSeconds,
    /// Per position, the seed of its last converged solve ([`ContactModel::seed`]; `None`:
    /// none, or the model carries none over), for a run of the same problem on another grid
    /// ([`CoupledStart`]).
    #[serde(skip)]
    pub seeds: Vec<Option<PositionSeed>>,
}

impl CoupledResult {
    /// Why the run did not converge, in words naming the positions (m) concerned; `None` when
    /// it converged. `tolerance` is the coupling tolerance of Eq. 1 the run used.
    pub fn non_convergence(&self, tolerance: f64) -> Option<String> {
        if self.converged {
            return None;
        }
        Some(if !self.residual_converged {
            format!(
                "the coupling residual stayed above {:.1e} after {} iterations (last {:.2e})",
                tolerance,
                self.iterations,
                self.residual_history.last().copied().unwrap_or(f64::NAN)
            )
        } else if !self.dynamics.converged {
            "the last dynamics run did not become periodic".to_string()
        } else if !self.kept_previous_at.is_empty() {
            format!(
                "the contact solve failed in the last pass at {} position(s): s = {:?} m (the \
                 previous pass's result stood in for it)",
                self.kept_previous_at.len(),
                self.kept_previous_at
            )
        } else {
            format!(
                "the contact solve did not converge at {} position(s): s = {:?} m",
                self.unconverged_at.len(),
                self.unconverged_at
            )
        })
    }
}

/// Stability limit of `C_m` for the explicit fixed-step integrator, N s/m: a damper `C_m` on
/// the sliding-velocity perturbation `du_s = rho1 theta_p' + x_p' - rho2 theta_g' - x_g'` has
/// the rate `C_m / m_s` with `1/m_s = rho1^2/J_p + 1/m_p + rho2^2/J_g + 1/m_g`; RK4 is stable
/// up to a rate of 2.78/dt. The limit is `m_s,min / dt` (rate 1/dt: the damped sliding
/// perturbation dies within one step, which is what a larger damper does too: it locks the
/// tooth sliding). Near the pitch point Eq. 25 gives far larger values (pure rolling: no
/// shear thinning), which the integrator could not carry.
pub fn damping_limit(model: &GearDynamics, steps_per_period: usize) -> f64 {
    let [imp, img, ijp, ijg] = model.inverse_inertias();
    let pair = &model.pair;
    let (r1, r2) = pair.curvature_radii(pair.s_e);
    let (q1, q2) = pair.curvature_radii(pair.s_a);
    let inv =
        (r1 * r1 * ijp + imp + r2 * r2 * ijg + img).max(q1 * q1 * ijp + imp + q2 * q2 * ijg + img);
    let dt = 1.0 / (model.mesh_frequency * steps_per_period as f64);
    1.0 / (inv * dt)
}

/// The pair's force at `s` from the path samples (linear interpolation, 0 outside).
fn force_at(path: &[(f64, f64)], s: f64) -> f64 {
    if path.is_empty() || s < path[0].0 || s > path[path.len() - 1].0 {
        return 0.0;
    }
    let i = path.partition_point(|p| p.0 <= s).clamp(1, path.len() - 1);
    let (a, b) = (path[i - 1], path[i]);
    if b.0 == a.0 {
        return a.1;
    }
    a.1 + (s - a.0) / (b.0 - a.0) * (b.1 - a.1)
}

fn loads(result: &DynamicsResult, model: &GearDynamics, s: &[f64]) -> Vec<f64> {
    let mut path: Vec<(f64, f64)> = result
        .load_along_path(&model.pair)
        .iter()
        .map(|p| (p.s, p.force))
        .collect();
    path.sort_by(|a, b| a.0.total_cmp(&b.0));
    s.iter().map(|&x| force_at(&path, x).max(0.0)).collect()
}

/// True when a position's output can enter the friction table: finite sliding and rolling
/// friction and a `C_m` that is a number (`+inf`, Eq. 25 without sliding, is cut to the
/// damping limit). A failed solve with no figures (NaN) has none.
fn has_result(o: &PositionOutput) -> bool {
    o.f_s.is_finite() && o.f_r.is_finite() && !o.c_m.is_nan()
}

/// Fills the entries `k` with `missing[k]` of the table's `C_m`, `F_s` and `F_r` by linear
/// interpolation in `s` between the nearest present entries on either side (the nearest
/// present entry beyond the first or last). The dynamics needs a value at every position; a
/// position without a result must not stop the loop (it may converge in a later pass at its
/// new load) nor enter as noise. Error when no entry is present.
fn fill_missing(table: &mut FrictionTable, missing: &[bool]) -> Result<()> {
    let present: Vec<usize> = (0..missing.len()).filter(|&k| !missing[k]).collect();
    if present.is_empty() {
        return Err(CimtError::Numerical(format!(
            "no contact position gave a result ({} positions failed): the dynamics has no \
             friction table",
            missing.len()
        )));
    }
    for k in (0..missing.len()).filter(|&k| missing[k]) {
        let after = present.partition_point(|&j| j < k);
        let (lo, hi) = match (after.checked_sub(1), present.get(after)) {
            (Some(i), Some(&h)) => (present[i], h),
            (Some(i), None) => (present[i], present[i]),
            (None, Some(&h)) => (h, h),
            (None, None) => unreachable!("present is not empty"),
        };
        let w = if hi == lo {
            0.0
        } else {
            (table.s[k] - table.s[lo]) / (table.s[hi] - table.s[lo])
        };
        for col in [&mut table.c_m, &mut table.f_s, &mut table.f_r] {
            col[k] = col[lo] + w * (col[hi] - col[lo]);
        }
    }
    Ok(())
}

/// True when the load `force` is within the fraction `tolerance` of the load `solved` (N) a
/// standing result was solved at (never for a NaN or non-positive `solved`).
fn load_within(force: f64, solved: f64, tolerance: f64) -> bool {
    solved > 0.0 && (force - solved).abs() <= tolerance * solved
}

/// Eq. 1: `Σ|F^k - F^(k-1)| / Σ F^k`.
fn residual(new: &[f64], old: &[f64]) -> f64 {
    let num: f64 = new.iter().zip(old).map(|(a, b)| (a - b).abs()).sum();
    let den: f64 = new.iter().sum();
    if den > 0.0 { num / den } else { f64::INFINITY }
}

/// Where a coupled run's first dynamics run starts: a friction table and the dynamics state
/// at the end of a run that was periodic with it, such as the converged end of the same
/// problem on a coarser grid ([`CoupledStart::of`]).
///
/// The loop's fixed point does not depend on its start (each position's result is a
/// function of its load alone, [`WarmStart::FirstPass`]); a start near it only saves passes.
#[derive(Debug, Clone, PartialEq)]
pub struct CoupledStart {
    /// The friction table the first dynamics run takes (x-forces on the pinion, N; `C_m` in
    /// N s/m), interpolated in `s` onto the run's own positions.
    pub table: FrictionTable,
    /// The dynamics state to integrate from (that run's final state).
    pub state: [f64; crate::gear::dynamics::STATE],
    /// Per position, where its first solve starts ([`ContactModel::solve_seeded`]), used when
    /// there is one for each of the run's positions (the same `positions` count); `None`: a
    /// cold first solve.
    pub seeds: Vec<Option<PositionSeed>>,
}

impl CoupledStart {
    /// The start at the end of `result`: its last friction table, final dynamics state and
    /// the seeds of its positions' last converged solves.
    pub fn of(result: &CoupledResult) -> Self {
        Self {
            table: result.table.clone(),
            state: result.dynamics.final_state,
            seeds: result.seeds.clone(),
        }
    }
}

/// Runs the loop of Fig. 3 for `model` (the dynamics, whose friction model is replaced) with
/// the contact model `contact`, from the friction-free dynamics. `progress` is called from
/// worker threads.
pub fn simulate_coupled<M: ContactModel>(
    model: &GearDynamics,
    contact: &M,
    settings: &CoupledSettings,
    progress: &(dyn Fn(CoupledProgress) + Sync),
) -> Result<CoupledResult> {
    simulate_coupled_from(model, contact, settings, None, progress)
}

/// [`simulate_coupled`] whose first dynamics run (iteration 0) takes the friction table of
/// `start` and integrates from its state, instead of the friction-free dynamics from rest;
/// `None` is [`simulate_coupled`]. The first pass's loads are that run's, so a start near
/// the fixed point (the same run converged on a coarser grid) leaves the later passes
/// little to change, and more positions keep their solves (`reuse_load_change`).
///
/// Errors: as [`simulate_coupled`]; a start table that is not a valid friction table (its
/// positions not increasing) as the dynamics reports it.
pub fn simulate_coupled_from<M: ContactModel>(
    model: &GearDynamics,
    contact: &M,
    settings: &CoupledSettings,
    start: Option<&CoupledStart>,
    progress: &(dyn Fn(CoupledProgress) + Sync),
) -> Result<CoupledResult> {
    if settings.positions < 2 {
        return Err(CimtError::invalid(
            "solver.ehl_positions",
            settings.positions,
            "must be >= 2",
        ));
    }
    if !(settings.tolerance.is_finite() && settings.tolerance > 0.0) {
        return Err(CimtError::invalid(
            "solver.coupling_tolerance",
            settings.tolerance,
            "must be > 0",
        ));
    }
    if !(settings.reuse_load_change.is_finite()
        && (0.0..=0.1).contains(&settings.reuse_load_change))
    {
        return Err(CimtError::invalid(
            "solver.reuse_load_change",
            settings.reuse_load_change,
            "must be in [0, 0.1]",
        ));
    }
    if settings.max_iterations == 0 {
        return Err(CimtError::invalid(
            "solver.max_iterations",
            0,
            "must be >= 1",
        ));
    }
    let pair = &model.pair;
    let rpm = model.spec.speed_rpm;
    let n = settings.positions;
    let ds = (pair.s_e - pair.s_a) / n as f64;
    let s: Vec<f64> = (0..n).map(|k| pair.s_a + (k as f64 + 0.5) * ds).collect();
    let limit = settings
        .damping_limit
        .unwrap_or_else(|| damping_limit(model, settings.dynamics.steps_per_period));
    let mut stages = StageSeconds::default();

    let t0 = Instant::now();
    let (mut current, mut result) = match start {
        None => {
            let current = model.with_friction(FrictionModel::None)?;
            let result = current.simulate(&settings.dynamics)?;
            (current, result)
        }
        Some(start) => {
            let current = model.with_friction(FrictionModel::Table(start.table.clone()))?;
            let result = current.simulate_from(start.state, &settings.dynamics)?;
            (current, result)
        }
    };
    stages.dynamics += t0.elapsed().as_secs_f64();
    progress(CoupledProgress::Dynamics { iteration: 0 });
    let mut all_periodic = result.converged;

    let mut states: Vec<Option<M::State>> = vec![None; n];
    let no_seeds = vec![None; n];
    let start_seeds = start
        .map(|st| &st.seeds)
        .filter(|v| v.len() == n)
        .unwrap_or(&no_seeds);
    let mut seeds: Vec<Option<PositionSeed>> = vec![None; n];
    let mut history = Vec::new();
    let mut outputs: Vec<PositionOutput> = Vec::new();
    let mut table = FrictionTable {
        s: s.clone(),
        c_m: vec![0.0; n],
        f_s: vec![0.0; n],
        f_r: vec![0.0; n],
    };
    let mut limited = Vec::new();
    let mut kept = Vec::new();
    let mut interpolated = Vec::new();
    // The load each position's standing result was solved at (NaN: none to reuse).
    let mut solved_force = vec![f64::NAN; n];
    let mut reused = Vec::new();
    let mut solves_per_pass = Vec::new();
    let mut residual_converged = false;
    let mut iterations = 0;
    let mut force = loads(&result, &current, &s);
    let face_width = pair.spec.face_width;
    while iterations < settings.max_iterations {
        iterations += 1;
        let inputs: Vec<PositionInput> = s
            .iter()
            .zip(&force)
            .map(|(&si, &f)| {
                let p = pair.point(si, rpm);
                PositionInput {
                    s: si,
                    force: f,
                    face_width,
                    radius: p.reduced_radius,
                    u1: p.u1,
                    u2: p.u2,
                }
            })
            .collect();
        let done = std::sync::atomic::AtomicUsize::new(0);
        kept.clear();
        let previous = std::mem::take(&mut outputs);
        let reuse: Vec<bool> = (0..n)
            .map(|k| {
                previous
                    .get(k)
                    .is_some_and(|p| p.converged && has_result(p))
                    && load_within(force[k], solved_force[k], settings.reuse_load_change)
            })
            .collect();
        solves_per_pass.push(reuse.iter().filter(|r| !**r).count());
        let t1 = Instant::now();
        let solved: Vec<Result<(PositionOutput, Option<M::State>)>> = inputs
            .par_iter()
            .zip(states.par_iter())
            .enumerate()
            .map(|(k, (inp, warm))| {
                let r = if reuse[k] {
                    Ok((previous[k].clone(), None))
                } else if inp.force <= 0.0 {
                    Ok((
                        PositionOutput::unloaded(inp, contact.bulk_temperature()),
                        None,
                    ))
                } else {
                    match (warm, &start_seeds[k]) {
                        (None, Some(seed)) => contact.solve_seeded(inp, seed),
                        _ => contact.solve(inp, warm.as_ref()),
                    }
                };
                let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(CoupledProgress::Position {
                    iteration: iterations,
                    done: k,
                    total: n,
                });
                r
            })
            .collect();
        stages.contact += t1.elapsed().as_secs_f64();
        outputs = Vec::with_capacity(n);
        reused.clear();
        for (k, r) in solved.into_iter().enumerate() {
            let (mut out, state) = r?;
            if reuse[k] {
                reused.push(out.s);
                out.seconds = 0.0;
                outputs.push(out);
                continue;
            }
            solved_force[k] = if out.converged && has_result(&out) {
                inputs[k].force
            } else {
                f64::NAN
            };
            // A failed solve is no information about the load: keep the previous pass's
            // converged result at that position (flagged), rather than feed noise back.
            if let Some(p) = previous.get(k).filter(|p| p.converged && !out.converged) {
                let note = format!(
                    "kept the previous pass's result (this pass: {}; load {:.1} N)",
                    out.note, out.force
                );
                stages.contact_cpu += out.seconds;
                // The kept result is the one solved at the earlier load.
                solved_force[k] = p.force;
                out = p.clone();
                out.note = note;
                out.seconds = 0.0;
                kept.push(out.s);
            }
            stages.contact_cpu += out.seconds;
            if let Some(st) = state.as_ref().filter(|_| out.converged) {
                seeds[k] = contact.seed(st);
            }
            if state.is_some()
                && (settings.warm_start == WarmStart::Previous || states[k].is_none())
            {
                states[k] = state;
            }
            outputs.push(out);
        }
        limited.clear();
        interpolated.clear();
        let mut missing = vec![false; n];
        for (k, o) in outputs.iter().enumerate() {
            if !has_result(o) {
                missing[k] = true;
                interpolated.push(o.s);
                continue;
            }
            // +inf: Eq. 25 without sliding (no shear thinning), cut to the limit.
            let c = if o.c_m.is_finite() {
                o.c_m
            } else {
                f64::INFINITY
            };
            if c > limit {
                limited.push(o.s);
            }
            table.c_m[k] = c.min(limit);
            // Friction opposes the pinion's sliding relative to the gear; rolling friction
            // opposes the surfaces' motion (+x): both are x-forces -F on the pinion.
            table.f_s[k] = -o.f_s;
            table.f_r[k] = -o.f_r;
        }
        fill_missing(&mut table, &missing)?;
        let t2 = Instant::now();
        current = current.with_friction(FrictionModel::Table(table.clone()))?;
        result = current.simulate_from(result.final_state, &settings.dynamics)?;
        stages.dynamics += t2.elapsed().as_secs_f64();
        all_periodic &= result.converged;
        progress(CoupledProgress::Dynamics {
            iteration: iterations,
        });
        let new_force = loads(&result, &current, &s);
        let r = residual(&new_force, &force);
        history.push(r);
        progress(CoupledProgress::Residual {
            iteration: iterations,
            residual: r,
        });
        force = new_force;
        if r < settings.tolerance {
            residual_converged = true;
            break;
        }
    }
    let unconverged_at: Vec<f64> = outputs
        .iter()
        .filter(|o| !o.converged)
        .map(|o| o.s)
        .collect();
    Ok(CoupledResult {
        // A position whose last solve failed is not converged, even where the previous
        // pass's result stood in for it.
        converged: residual_converged
            && all_periodic
            && unconverged_at.is_empty()
            && kept.is_empty(),
        residual_converged,
        iterations,
        residual_history: history,
        positions: outputs,
        table,
        damping_limit: limit,
        damping_limited_at: limited,
        unconverged_at,
        kept_previous_at: kept,
        reused_at: reused,
        solves_per_pass,
        interpolated_at: interpolated,
        dynamics: result,
        stage_seconds: stages,
        seeds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_and_residual() {
        let path = [(0.0, 0.0), (1.0, 10.0), (2.0, 30.0)];
        assert_eq!(force_at(&path, 0.5), 5.0);
        assert_eq!(force_at(&path, 1.5), 20.0);
        assert_eq!(force_at(&path, 2.5), 0.0);
        assert!((residual(&[10.0, 20.0], &[11.0, 18.0]) - 0.1).abs() < 1e-15);
    }

    /// A load within the fraction of the load solved at reuses it, on either side; beyond it,
    /// or with no standing solve (NaN, or an unloaded one), it does not; 0 reuses only the
    /// same load.
    #[test]
    fn load_reuse_window() {
        assert!(load_within(1000.9, 1000.0, 1e-3));
        assert!(load_within(999.1, 1000.0, 1e-3));
        assert!(!load_within(1001.1, 1000.0, 1e-3));
        assert!(!load_within(998.9, 1000.0, 1e-3));
        assert!(!load_within(1000.0, f64::NAN, 1e-3));
        assert!(!load_within(0.0, 0.0, 1e-3));
        assert!(load_within(1000.0, 1000.0, 0.0));
        assert!(!load_within(1000.0 + 1e-9, 1000.0, 0.0));
    }

    /// Positions without a result take the linear interpolation of their neighbours in s
    /// (the nearest present entry at the ends); with none present there is no table.
    #[test]
    fn missing_positions_are_interpolated_from_their_neighbours() {
        let mut t = FrictionTable {
            s: vec![0.0, 1.0, 3.0, 4.0, 5.0],
            c_m: vec![f64::NAN, 2.0, f64::NAN, 6.0, f64::NAN],
            f_s: vec![f64::NAN, -1.0, f64::NAN, 5.0, f64::NAN],
            f_r: vec![f64::NAN, 0.5, f64::NAN, 0.5, f64::NAN],
        };
        fill_missing(&mut t, &[true, false, true, false, true]).unwrap();
        // s = 3 lies two thirds of the way from s = 1 to s = 4.
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert!(close(t.c_m[2], 2.0 + 2.0 / 3.0 * 4.0), "{:?}", t.c_m);
        assert!(close(t.f_s[2], -1.0 + 2.0 / 3.0 * 6.0), "{:?}", t.f_s);
        assert!(close(t.f_r[2], 0.5));
        assert_eq!((t.c_m[0], t.f_s[0]), (2.0, -1.0));
        assert_eq!((t.c_m[4], t.f_s[4]), (6.0, 5.0));
        t.validate().unwrap();
        let mut none = t.clone();
        assert!(fill_missing(&mut none, &[true; 5]).is_err());
        let nan = PositionOutput {
            f_s: f64::NAN,
            ..PositionOutput::unloaded(
                &PositionInput {
                    s: 0.0,
                    force: 0.0,
                    face_width: 0.01,
                    radius: 0.01,
                    u1: 1.0,
                    u2: 2.0,
                },
                300.0,
            )
        };
        assert!(!has_result(&nan));
        let pitch = PositionOutput {
            c_m: f64::INFINITY,
            f_s: 0.0,
            ..nan.clone()
        };
        assert!(has_result(&pitch));
    }
}
