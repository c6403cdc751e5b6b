//! Time integration of the model: fixed-step RK4 on a phase grid through the switching phases
//! and Dormand–Prince 5(4) with steps aligned to them ([`PeriodIntegrator`] steps one mesh
//! period), and the run to the periodic steady state with the sampling of the reported periods
//! ([`GearDynamics::simulate`]).

use super::STATE;
use super::model::{GearDynamics, Stage, StepContext};
use super::result::{DynamicsResult, DynamicsSummary, TimeSeries};
use super::spec::{Method, SolverSettings};
use crate::error::Result;
use crate::gear::ode::dopri5_step;
use std::f64::consts::PI;

impl GearDynamics {
    /// Integrates from `y0` (state at phase 0) until periodic, then samples the steady periods.
    pub fn simulate_from(&self, y0: [f64; STATE], set: &SolverSettings) -> Result<DynamicsResult> {
        set.validate()?;
        let mut run = Runner::new(self, set);
        let mut y = y0;
        let mut residuals = Vec::new();
        let mut converged = false;
        let mut periods = 0;
        while periods < set.max_periods {
            let (y_end, scale) = run.period(y, None);
            periods += 1;
            let res = periodicity_residual(&y, &y_end, &scale, &self.rb);
            residuals.push(res);
            y = y_end;
            if periods >= set.min_periods && res < set.periodic_tolerance {
                converged = true;
                break;
            }
        }
        let mut rec = Recorder::new(set.steps_per_period * set.report_periods);
        for p in 0..set.report_periods {
            run.offset = p;
            let (y_end, _) = run.period(y, Some(&mut rec));
            y = y_end;
        }
        Ok(self.finish(rec, set, converged, periods, residuals, run.stats, y))
    }

    /// Integrates `periods` mesh periods from `y0` (state at phase 0) with the given method and
    /// returns the states at the start of every period (`periods + 1` states, the first `y0`),
    /// without the periodicity test or sampling.
    pub fn period_states(
        &self,
        y0: [f64; STATE],
        periods: usize,
        set: &SolverSettings,
    ) -> Result<Vec<[f64; STATE]>> {
        set.validate()?;
        let mut run = Runner::new(self, set);
        let mut out = Vec::with_capacity(periods + 1);
        out.push(y0);
        let mut y = y0;
        for _ in 0..periods {
            y = run.period(y, None).0;
            out.push(y);
        }
        Ok(out)
    }

    /// Integrates from the static state ([`GearDynamics::static_state`]).
    pub fn simulate(&self, set: &SolverSettings) -> Result<DynamicsResult> {
        self.simulate_from(self.static_state(), set)
    }

    #[allow(clippy::too_many_arguments)]
    fn finish(
        &self,
        rec: Recorder,
        set: &SolverSettings,
        converged: bool,
        periods: usize,
        residuals: Vec<f64>,
        stats: Stats,
        y_end: [f64; STATE],
    ) -> DynamicsResult {
        let series = TimeSeries::from_states(self, rec.time, rec.phase, &rec.state);
        let per = set.report_periods;
        let summary =
            DynamicsSummary::of(&series, self.spec.torque / self.rb[0], set.harmonics, per);
        DynamicsResult {
            method: set.method,
            converged,
            periods,
            periodicity_residuals: residuals,
            periodic_tolerance: set.periodic_tolerance,
            steps: stats.steps,
            rejected_steps: stats.rejected,
            rhs_evaluations: stats.rhs,
            mesh_frequency: self.mesh_frequency,
            samples_per_period: set.steps_per_period,
            report_periods: per,
            k_mean: self.k_mean,
            final_state: y_end,
            series,
            summary,
        }
    }
}

/// Relative periodicity residual between the states at the starts of two consecutive periods.
fn periodicity_residual(
    a: &[f64; STATE],
    b: &[f64; STATE],
    scale: &[f64; STATE],
    rb: &[f64; 2],
) -> f64 {
    let conv = |i: usize| match i {
        0 | 6 => rb[0],
        1 | 7 => rb[1],
        _ => 1.0,
    };
    let gpos = (0..6).map(|i| scale[i] * conv(i)).fold(0.0, f64::max);
    let gvel = (6..12).map(|i| scale[i] * conv(i)).fold(0.0, f64::max);
    let mut r: f64 = 0.0;
    for i in 0..STATE {
        let g = if i < 6 { gpos } else { gvel };
        let sc = (scale[i] * conv(i)).max(1e-3 * g).max(1e-300);
        r = r.max((a[i] - b[i]).abs() * conv(i) / sc);
    }
    r
}

/// A prepared period integrator (phase grid, precomputed stiffness stages and tolerances built
/// once), for callers that step many periods themselves, e.g. the coupling loop.
pub struct PeriodIntegrator<'a> {
    runner: Runner<'a>,
}

impl<'a> PeriodIntegrator<'a> {
    /// Prepares the integrator for `model` with the method and step settings of `set`.
    pub fn new(model: &'a GearDynamics, set: &'a SolverSettings) -> Result<Self> {
        set.validate()?;
        Ok(PeriodIntegrator {
            runner: Runner::new(model, set),
        })
    }

    /// Integrates one mesh period from the state `y0` at phase 0; returns the state at the end.
    pub fn period(&mut self, y0: [f64; STATE]) -> [f64; STATE] {
        self.runner.period(y0, None).0
    }

    /// Right-hand-side evaluations so far.
    pub fn rhs_evaluations(&self) -> u64 {
        self.runner.stats.rhs
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct Stats {
    steps: u64,
    rejected: u64,
    rhs: u64,
}

struct Recorder {
    time: Vec<f64>,
    phase: Vec<f64>,
    state: Vec<[f64; STATE]>,
}

impl Recorder {
    fn new(cap: usize) -> Self {
        Recorder {
            time: Vec::with_capacity(cap),
            phase: Vec::with_capacity(cap),
            state: Vec::with_capacity(cap),
        }
    }
}

struct Runner<'a> {
    model: &'a GearDynamics,
    set: &'a SolverSettings,
    grid: Vec<(f64, Option<usize>)>,
    /// Stage data at grid node w (index 2w) and interval midpoints (2w + 1).
    stages: Vec<Stage>,
    ctxs: Vec<StepContext>,
    stats: Stats,
    h_last: f64,
    atol: [f64; STATE],
    offset: usize,
}

impl<'a> Runner<'a> {
    fn new(model: &'a GearDynamics, set: &'a SolverSettings) -> Self {
        let grid = if set.method == Method::Rk4 {
            model.rk4_grid(set.steps_per_period)
        } else {
            Vec::new()
        };
        let mut stages = Vec::with_capacity(2 * grid.len());
        let mut ctxs = Vec::with_capacity(grid.len());
        for w in 0..grid.len() {
            stages.push(model.stage(grid[w].0));
            if w + 1 < grid.len() {
                let mid = 0.5 * (grid[w].0 + grid[w + 1].0);
                stages.push(model.stage(mid));
                ctxs.push(model.context_at(mid));
            }
        }
        let d = model.spec.torque / model.rb[0] / model.k_mean;
        let w = 2.0 * PI * model.mesh_frequency;
        let mut atol = [0.0; STATE];
        for (i, a) in atol.iter_mut().enumerate() {
            let len = match i % 6 {
                0 => d / model.rb[0],
                1 => d / model.rb[1],
                _ => d,
            };
            *a = set.atol_rel * if i < 6 { len } else { len * w };
        }
        Runner {
            model,
            set,
            grid,
            stages,
            ctxs,
            stats: Stats::default(),
            h_last: 1.0 / set.steps_per_period as f64,
            atol,
            offset: 0,
        }
    }

    /// Integrates one mesh period from phase 0; returns the end state and the per-component
    /// maximum magnitude over the period.
    fn period(
        &mut self,
        y0: [f64; STATE],
        rec: Option<&mut Recorder>,
    ) -> ([f64; STATE], [f64; STATE]) {
        match self.set.method {
            Method::Rk4 => self.period_rk4(y0, rec),
            Method::Dopri5 => self.period_dopri(y0, rec),
        }
    }

    fn record(&self, rec: &mut Recorder, tau: f64, y: &[f64; STATE]) {
        rec.time
            .push((self.offset as f64 + tau) / self.model.mesh_frequency);
        rec.phase.push(tau);
        rec.state.push(*y);
    }

    fn period_rk4(
        &mut self,
        y0: [f64; STATE],
        mut rec: Option<&mut Recorder>,
    ) -> ([f64; STATE], [f64; STATE]) {
        let m = self.model;
        let inv_fm = 1.0 / m.mesh_frequency;
        let mut y = y0;
        let mut scale = [0.0f64; STATE];
        let n = self.set.steps_per_period;
        let mut rhs = 0u64;
        for w in 0..self.grid.len() - 1 {
            let (ta, ja) = self.grid[w];
            let tb = self.grid[w + 1].0;
            if let (Some(r), Some(j)) = (rec.as_deref_mut(), ja)
                && j < n
            {
                self.record(r, ta, &y);
            }
            let ctx = &self.ctxs[w];
            let (s0, s1, s2) = (
                &self.stages[2 * w],
                &self.stages[2 * w + 1],
                &self.stages[2 * w + 2],
            );
            let h = (tb - ta) * inv_fm; // time step, s
            let tm = 0.5 * (ta + tb);
            let k1 = m.derivative_staged(ta, &y, ctx, s0);
            let mut tmp = [0.0; STATE];
            for i in 0..STATE {
                tmp[i] = y[i] + 0.5 * h * k1[i];
            }
            let k2 = m.derivative_staged(tm, &tmp, ctx, s1);
            for i in 0..STATE {
                tmp[i] = y[i] + 0.5 * h * k2[i];
            }
            let k3 = m.derivative_staged(tm, &tmp, ctx, s1);
            for i in 0..STATE {
                tmp[i] = y[i] + h * k3[i];
            }
            let k4 = m.derivative_staged(tb, &tmp, ctx, s2);
            for i in 0..STATE {
                y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
                scale[i] = scale[i].max(y[i].abs());
            }
            rhs += 4;
        }
        self.stats.rhs += rhs;
        self.stats.steps += (self.grid.len() - 1) as u64;
        (y, scale)
    }

    fn period_dopri(
        &mut self,
        y0: [f64; STATE],
        mut rec: Option<&mut Recorder>,
    ) -> ([f64; STATE], [f64; STATE]) {
        let m = self.model;
        let inv_fm = 1.0 / m.mesh_frequency;
        let n = self.set.steps_per_period;
        let mut y = y0;
        let mut scale = [0.0f64; STATE];
        let mut next_out = 0usize; // next output index j (phase j / n)
        let bps = m.breakpoints.clone();
        let mut rhs = 0u64;
        for w in 0..bps.len() - 1 {
            let (a, b) = (bps[w], bps[w + 1]);
            let ctx = m.context_at(0.5 * (a + b));
            let mut f = |tau: f64, s: &[f64; STATE]| {
                rhs += 1;
                let mut d = m.derivative(tau, s, &ctx);
                for v in d.iter_mut() {
                    *v *= inv_fm;
                }
                d
            };
            let mut t = a;
            let mut f0 = f(t, &y);
            let mut h = self.h_last.min(b - a);
            while t < b {
                let last = t + h >= b - 1e-14;
                if last {
                    h = b - t;
                }
                let st = dopri5_step(&mut f, t, &y, &f0, h);
                let mut err: f64 = 0.0;
                for i in 0..STATE {
                    let sc = self.atol[i] + self.set.rtol * y[i].abs().max(st.y[i].abs());
                    err = err.max(st.err[i].abs() / sc);
                }
                if err <= 1.0 {
                    let t1 = if last { b } else { t + h };
                    if let Some(r) = rec.as_deref_mut() {
                        while next_out < n && (next_out as f64 / n as f64) < t1 {
                            let tau = next_out as f64 / n as f64;
                            let yi = st.interpolate((tau - t) / h);
                            self.record(r, tau, &yi);
                            next_out += 1;
                        }
                    }
                    t = t1;
                    y = st.y;
                    f0 = st.f_end;
                    for i in 0..STATE {
                        scale[i] = scale[i].max(y[i].abs());
                    }
                    self.stats.steps += 1;
                    let fac = if err == 0.0 {
                        5.0
                    } else {
                        (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
                    };
                    if !last {
                        self.h_last = h * fac;
                    }
                    h = (h * fac).min(1.0);
                } else {
                    self.stats.rejected += 1;
                    h *= (0.9 * err.powf(-0.2)).clamp(0.1, 0.9);
                }
            }
        }
        self.stats.rhs += rhs;
        (y, scale)
    }
}
