//! The results of a dynamics run: the time series over the steady periods ([`TimeSeries`]),
//! their statistics and mesh-harmonic spectra ([`SignalStats`], [`DynamicsSummary`]), the run
//! record ([`DynamicsResult`]) and the load along the path of contact ([`PathSample`]).

use super::STATE;
use super::model::GearDynamics;
use super::spec::Method;
use crate::gear::geometry::GearPair;
use serde::Serialize;
use std::f64::consts::PI;

/// Time series over the reported steady periods (one sample per output phase).
#[derive(Debug, Clone, Serialize)]
pub struct TimeSeries {
    /// Time from the start of the first reported period, s.
    pub time: Vec<f64>,
    /// Mesh phase in [0, 1).
    pub phase: Vec<f64>,
    /// Pinion vibratory rotation, rad.
    pub theta_p: Vec<f64>,
    /// Wheel vibratory rotation, rad.
    pub theta_g: Vec<f64>,
    /// Pinion LOA displacement, m.
    pub y_p: Vec<f64>,
    /// Wheel LOA displacement, m.
    pub y_g: Vec<f64>,
    /// Pinion OLOA displacement, m.
    pub x_p: Vec<f64>,
    /// Wheel OLOA displacement, m.
    pub x_g: Vec<f64>,
    /// LOA positions of slots 0 and 1, m.
    pub s: [Vec<f64>; 2],
    /// Dynamic mesh force of slots 0 and 1, N.
    pub force: [Vec<f64>; 2],
    /// Total dynamic mesh force, N.
    pub force_total: Vec<f64>,
    /// Friction x-force on the pinion of slots 0 and 1, N.
    pub friction: [Vec<f64>; 2],
    /// Dynamic transmission error `r_bp theta_p - r_bg theta_g + y_p - y_g`, m.
    pub dte: Vec<f64>,
}

impl TimeSeries {
    /// The series of the recorded states `states` at times `time` (s) and mesh phases `phase`:
    /// displacements, slot positions, pair and friction forces (evaluated by `model`) and DTE.
    pub(super) fn from_states(
        model: &GearDynamics,
        time: Vec<f64>,
        phase: Vec<f64>,
        states: &[[f64; STATE]],
    ) -> Self {
        let n = time.len();
        let mut series = TimeSeries {
            time,
            phase,
            theta_p: Vec::with_capacity(n),
            theta_g: Vec::with_capacity(n),
            y_p: Vec::with_capacity(n),
            y_g: Vec::with_capacity(n),
            x_p: Vec::with_capacity(n),
            x_g: Vec::with_capacity(n),
            s: [Vec::with_capacity(n), Vec::with_capacity(n)],
            force: [Vec::with_capacity(n), Vec::with_capacity(n)],
            force_total: Vec::with_capacity(n),
            friction: [Vec::with_capacity(n), Vec::with_capacity(n)],
            dte: Vec::with_capacity(n),
        };
        let rb = model.rb;
        for (i, y) in states.iter().enumerate() {
            let tau = series.phase[i];
            let ctx = model.context_at(tau);
            let pf = model.forces(tau, y, &ctx);
            series.theta_p.push(y[0]);
            series.theta_g.push(y[1]);
            series.y_p.push(y[2]);
            series.y_g.push(y[3]);
            series.x_p.push(y[4]);
            series.x_g.push(y[5]);
            for j in 0..2 {
                series.s[j].push(pf.s[j]);
                series.force[j].push(pf.force[j]);
                series.friction[j].push(pf.friction[j]);
            }
            series.force_total.push(pf.force[0] + pf.force[1]);
            series.dte.push(rb[0] * y[0] - rb[1] * y[1] + y[2] - y[3]);
        }
        series
    }
}

/// Statistics of one signal over the steady periods.
#[derive(Debug, Clone, Serialize)]
pub struct SignalStats {
    /// Mean.
    pub mean: f64,
    /// RMS about the mean.
    pub rms: f64,
    /// Peak-to-peak.
    pub peak_to_peak: f64,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// Amplitudes at mesh harmonics 1..=N (single-sided, DFT of the steady periods).
    pub harmonics: Vec<f64>,
}

impl SignalStats {
    /// Statistics of `v` sampled uniformly over `periods` mesh periods.
    pub fn of(v: &[f64], harmonics: usize, periods: usize) -> Self {
        let n = v.len().max(1);
        let mean = v.iter().sum::<f64>() / n as f64;
        let rms = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
        let min = v.iter().cloned().fold(f64::INFINITY, f64::min);
        let max = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let amps = (1..=harmonics)
            .map(|h| harmonic_amplitude(v, h * periods))
            .collect();
        SignalStats {
            mean,
            rms,
            peak_to_peak: max - min,
            min,
            max,
            harmonics: amps,
        }
    }
}

/// Single-sided amplitude of DFT bin `k` of a uniformly sampled record: `2 |X_k| / N`.
pub fn harmonic_amplitude(v: &[f64], k: usize) -> f64 {
    let n = v.len();
    if n == 0 {
        return 0.0;
    }
    let (mut re, mut im) = (0.0, 0.0);
    for (j, x) in v.iter().enumerate() {
        let a = -2.0 * PI * (k * j % n) as f64 / n as f64;
        re += x * a.cos();
        im += x * a.sin();
    }
    2.0 * (re * re + im * im).sqrt() / n as f64
}

/// Summary of a dynamics run over the steady periods.
#[derive(Debug, Clone, Serialize)]
pub struct DynamicsSummary {
    /// Static mesh force `T_p / r_bp`, N.
    pub static_force: f64,
    /// Total dynamic mesh force, N.
    pub force_total: SignalStats,
    /// Dynamic transmission error, m.
    pub dte: SignalStats,
    /// Pinion OLOA displacement, m.
    pub x_p: SignalStats,
    /// Wheel OLOA displacement, m.
    pub x_g: SignalStats,
    /// Pinion LOA displacement, m.
    pub y_p: SignalStats,
    /// Wheel LOA displacement, m.
    pub y_g: SignalStats,
}

impl DynamicsSummary {
    /// Statistics of `series` (sampled uniformly over `periods` mesh periods) with mesh
    /// harmonics 1..=`harmonics`; `static_force` (N) is stored as given.
    pub(super) fn of(
        series: &TimeSeries,
        static_force: f64,
        harmonics: usize,
        periods: usize,
    ) -> Self {
        let stat = |v: &Vec<f64>| SignalStats::of(v, harmonics, periods);
        DynamicsSummary {
            static_force,
            force_total: stat(&series.force_total),
            dte: stat(&series.dte),
            x_p: stat(&series.x_p),
            x_g: stat(&series.x_g),
            y_p: stat(&series.y_p),
            y_g: stat(&series.y_g),
        }
    }
}

/// Result of [`GearDynamics::simulate`].
#[derive(Debug, Clone, Serialize)]
pub struct DynamicsResult {
    /// Integration method.
    pub method: Method,
    /// True when the periodicity criterion was met within `max_periods`.
    pub converged: bool,
    /// Periods integrated before the reported ones.
    pub periods: usize,
    /// Periodicity residual after each period.
    pub periodicity_residuals: Vec<f64>,
    /// The tolerance the residual was compared with.
    pub periodic_tolerance: f64,
    /// Accepted steps (all periods).
    pub steps: u64,
    /// Rejected steps (Dopri5).
    pub rejected_steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Mesh frequency, Hz.
    pub mesh_frequency: f64,
    /// Samples per period in the series.
    pub samples_per_period: usize,
    /// Reported steady periods.
    pub report_periods: usize,
    /// Mean mesh stiffness, N/m.
    pub k_mean: f64,
    /// State at the end of the run.
    pub final_state: [f64; STATE],
    /// Time series over the steady periods.
    pub series: TimeSeries,
    /// Statistics and spectra.
    pub summary: DynamicsSummary,
}

/// Load and kinematics of one tooth pair at one position on the path of contact, for the
/// lubrication solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathSample {
    /// LOA position, m.
    pub s: f64,
    /// Dynamic normal force of the pair, N.
    pub force: f64,
}

impl DynamicsResult {
    /// The force of one tooth pair along its whole path of contact, assembled from the first
    /// reported period: slot 0 over `[s_A, s_A + p_b)`, then slot 1 up to `s_E`.
    pub fn load_along_path(&self, pair: &GearPair) -> Vec<PathSample> {
        let n = self.samples_per_period.min(self.series.phase.len());
        let mut out = Vec::with_capacity(2 * n);
        for i in 0..n {
            out.push(PathSample {
                s: self.series.s[0][i],
                force: self.series.force[0][i],
            });
        }
        for i in 0..n {
            let s = self.series.s[1][i];
            if s < pair.s_e {
                out.push(PathSample {
                    s,
                    force: self.series.force[1][i],
                });
            }
        }
        out
    }
}
