//! Moving flank textures: time marching of the line-contact EHL over a window (`docs/model.md`,
//! the TEHL section; issue 5 item 3).
//!
//! Each flank carries its own height profile `z_k(x)`, which moves with that flank's surface
//! speed `u_k`: at time t the flank height at x is `z_k(x - u_k t)`. The composite gap
//! perturbation on the solver grid is `delta(x, t) = -(z_1(x - u_1 t) + z_2(x - u_2 t))`
//! (a peak narrows the gap). With sliding (`u_1 != u_2`) the composite pattern changes shape in
//! time, so the squeeze term `d(rho h)/dt` of the Reynolds equation matters; with a smooth
//! pair the window reproduces the steady solution.
//!
//! [`solve_window`] starts from the steady solution with the textures at t = 0 (reached by
//! continuation in the texture amplitude, [`amplitude_ramp`]), then takes time steps
//! ([`Squeeze`]) of length `dt` (default `dX b / u_e`: one grid cell per step at the
//! entrainment speed), each warm-started from the previous step, until the warm-up and the
//! window's duration have passed. The default time scheme is the derivative along the
//! characteristic ([`TimeScheme::Characteristic`]), which carries a film pattern through the
//! Couette-dominated Hertzian zone without numerical damping; implicit Euler damps short
//! waves (a 40-cell wave loses about 1 % of its amplitude per step) and made the deformed
//! amplitude of short waviness an artefact of the scheme. The outputs are the per-step summaries and their time mean, min, max and
//! standard deviation over the steps `t = dt, 2 dt, ..., N dt`.
//!
//! Mass conservation is checked per step from the solution fields in SI units with the
//! solver's own flux discretization ([`step_mass_balance`]).

use super::couette::face_mass;
use super::deformation::{FftLineDeformation, LineDeformation};
use super::line::{
    self, LineContact, LineProblem, LineSolution, LineSolverSettings, Squeeze, TimeScheme,
};
use crate::error::{CimtError, Result};

/// One flank's texture, moving with that flank's surface speed.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingTexture {
    /// Surface heights of one period (or of a long periodic profile), m (positive = peak:
    /// narrows the gap). Sample `j` sits at `j * spacing` in the flank's own frame.
    pub profile: Vec<f64>,
    /// Spacing of the profile samples, m (> 0).
    pub spacing: f64,
    /// Surface speed of the flank in +x, m/s (the profile is sampled at `x - speed * t`).
    pub speed: f64,
}

impl MovingTexture {
    /// A harmonic texture: `amplitude sin(2π j / cells)` (amplitude in m) at samples `j` of
    /// spacing `spacing` (m) over one period of `cells` samples, moving at `speed` (m/s).
    pub fn sine(amplitude: f64, cells: usize, spacing: f64, speed: f64) -> Self {
        MovingTexture {
            profile: (0..cells)
                .map(|j| amplitude * (2.0 * std::f64::consts::PI * j as f64 / cells as f64).sin())
                .collect(),
            spacing,
            speed,
        }
    }

    /// Period of the profile `profile.len() * spacing`, m.
    pub fn period(&self) -> f64 {
        self.profile.len() as f64 * self.spacing
    }

    /// Checks the texture; names the offending field.
    pub fn validate(&self) -> Result<()> {
        if self.profile.is_empty() || self.profile.iter().any(|v| !v.is_finite()) {
            return Err(CimtError::invalid(
                "profile",
                self.profile.len(),
                "must hold >= 1 finite heights (m)",
            ));
        }
        if !(self.spacing.is_finite() && self.spacing > 0.0) {
            return Err(CimtError::invalid(
                "spacing",
                self.spacing,
                "must be finite and > 0 m",
            ));
        }
        if !self.speed.is_finite() {
            return Err(CimtError::invalid(
                "speed",
                self.speed,
                "must be finite m/s",
            ));
        }
        Ok(())
    }

    /// Height of the flank at position x (m) and time t (s): the profile at `x - speed t`,
    /// periodic, linearly interpolated, m.
    pub fn height(&self, x: f64, t: f64) -> f64 {
        let n = self.profile.len();
        let s = ((x - self.speed * t) / self.spacing).rem_euclid(n as f64);
        let i = (s.floor() as usize).min(n - 1);
        let f = s - i as f64;
        self.profile[i] * (1.0 - f) + self.profile[(i + 1) % n] * f
    }

    /// True when the profile is identically zero (a smooth flank).
    pub fn is_smooth(&self) -> bool {
        self.profile.iter().all(|&v| v == 0.0)
    }
}

/// Composite gap perturbation `delta(x_i, t) = -Σ_k z_k(x_i - u_k t)` at the nodes `x` (m), m.
pub fn composite_gap(textures: &[MovingTexture], x: &[f64], t: f64) -> Vec<f64> {
    x.iter()
        .map(|&xi| -textures.iter().map(|tx| tx.height(xi, t)).sum::<f64>())
        .collect()
}

/// Length of the time window and the time step.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowSettings {
    /// Window length in texture periods: the duration is `periods * max_k(L_k / |u_k|)` over
    /// the textured flanks (the time for the slowest pattern to pass one period), s. Used when
    /// `duration` is `None`. Default 1.
    pub periods: f64,
    /// Explicit window duration, s (overrides `periods`).
    pub duration: Option<f64>,
    /// Time step, s; `None`: `dX b / u_e` (one grid cell per step at the entrainment speed).
    pub dt: Option<f64>,
    /// Time marched before the window starts, s (default 0), excluded from the statistics:
    /// the steady start is not the periodic state, and its difference decays only over a few
    /// passes of the pattern (pure rolling, 128 nodes, 16-cell period: the period-to-period
    /// change of h_c is 7e-3 in the first periods, then halves per period).
    pub warmup: f64,
    /// Time discretization of the steps (default [`TimeScheme::Characteristic`]: with the
    /// default `dt` a pattern carried at the entrainment speed is transported exactly).
    pub scheme: TimeScheme,
    /// Window doubling: when `Some(tol)`, after the window the march goes on for as long
    /// again, and again, until the window means of the central film, the friction and C_m
    /// change by at most `tol` (relative) from one doubling to the next, or `max_doublings`
    /// have been made ([`WindowResult::mean_change`]). `None` (default): one window.
    pub doubling_tolerance: Option<f64>,
    /// Most doublings of the window (default 3: at most 8 times the nominal window).
    pub max_doublings: usize,
    /// The contact constraint `H >= 0` in the time steps
    /// ([`LineSolverSettings::contact_constraint`]; default true). Moving textures of the
    /// size of the film make the surfaces touch: without it the paper case's window at B
    /// (1,536 nodes) had films down to -0.18 µm and 68 of 2,027 steps unconverged; with it
    /// (and the retry of `shifted_retry`) every step converged, the films are zero to
    /// round-off where the surfaces touch, the run took a quarter of the time, and the
    /// window means moved by 0.5 %.
    pub contact_constraint: bool,
    /// Where each step's Newton solve starts (default [`StepStart::Advected`]).
    pub step_start: StepStart,
    /// The scaled residual (max norm, in units of P = p/p_H) at which a time step's Newton
    /// solve has converged ([`LineSolverSettings::residual_tolerance`] of the steps; default
    /// [`STEP_RESIDUAL`]).
    pub step_residual: f64,
    /// Re-warm-up of a resumed window, s (default `None`: no march state is kept). With
    /// `Some(r)`, `r < warmup`, the march keeps its state `r` before the window starts
    /// ([`WindowResult::resume_state`]), and a later window of the same contact, grid,
    /// textures and time step started from it ([`WindowStart::resume`]) marches only `r` of
    /// warm-up: a thermal iteration whose temperature rise changed a little (the state's
    /// memory of the old rise decays over the re-warm-up, docs/model.md §13).
    pub rewarm: Option<f64>,
    /// Coarse warm-up (default `None`: the whole warm-up on the window's grid): see
    /// [`CoarseWarmup`].
    pub coarse_warmup: Option<CoarseWarmup>,
}

/// A warm-up marched mostly on coarser grids ([`WindowSettings::coarse_warmup`]): the
/// warm-up up to `warmup - rewarm` is marched on the grid of about half the nodes at twice
/// the time step (and so on down while the coarser grid keeps
/// [`COARSE_WARMUP_MIN_NODES_PER_FEATURE`] nodes per `shortest_feature` and
/// [`COARSE_WARMUP_MIN_NODES`] nodes), and only the last `rewarm` on the window's grid, from
/// the coarse state resampled onto it (`docs/model.md` §7). The coarse grid's periodic state
/// is not the fine one; the fine march's last `rewarm` carries the difference out as the full
/// warm-up carries out the steady start's. A coarse march with a step that did not converge
/// is dropped (the whole warm-up is then marched on the window's grid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoarseWarmup {
    /// The warm-up kept for the window's grid, s (>= 0).
    pub rewarm: f64,
    /// The textures' shortest feature (wavelength, dimple diameter, groove width), m: the
    /// coarse grids must resolve it.
    pub shortest_feature: f64,
}

impl CoarseWarmup {
    /// The rule of an isothermal moving window (`cimt ehl --transient` and the coupled loop's
    /// isothermal moving positions, one code path): the last [`COARSE_WARMUP_REWARM`] of a
    /// warm-up of `warmup` s on the window's grid, for textures whose shortest feature is
    /// `shortest_feature` (m; `None`, a pattern without one: no coarse warm-up).
    pub fn isothermal_window(warmup: f64, shortest_feature: Option<f64>) -> Option<Self> {
        shortest_feature.map(|feature| CoarseWarmup {
            rewarm: COARSE_WARMUP_REWARM * warmup,
            shortest_feature: feature,
        })
    }
}

/// The part of the warm-up that `cimt ehl --transient` marches on the window's grid
/// ([`CoarseWarmup::rewarm`] as a fraction of the warm-up; the rest on coarser grids).
/// Measured on the paper case at B, Ree–Eyring, isothermal (2 cores, the window means
/// against the full warm-up on the window's grid): 2,048 nodes (down to 512) mu 1.4e-5,
/// central film 7.8e-5, asperity load share 2.5e-5 apart, 18.5 s -> 8.3 s; 4,096 nodes
/// (down to 512) 3.8e-6, 3.6e-5 and 3.8e-4 apart, 118 s -> 60 s (side by side). An eighth
/// left the load share 1.7 % apart at 2,048 nodes.
pub const COARSE_WARMUP_REWARM: f64 = 0.25;

/// Fewest grid nodes per texture feature ([`CoarseWarmup::shortest_feature`]) on a coarse
/// warm-up grid.
pub const COARSE_WARMUP_MIN_NODES_PER_FEATURE: f64 = 8.0;

/// Fewest nodes of a coarse warm-up grid ([`WindowSettings::coarse_warmup`]).
pub const COARSE_WARMUP_MIN_NODES: usize = 256;

/// The start of a time step's Newton solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StepStart {
    /// The previous step's solution.
    Previous,
    /// Whichever of the previous step's solution and its pressure advected by one step (see
    /// [`advected`]) has the smaller start residual ([`line::start_residual`]; two residual
    /// evaluations a step). Where a texture ridge enters contact the contact set moves with
    /// the ridge, and a start that does not move with it makes the solve fight the contact
    /// rows of a film a cell's shift has closed (docs/model.md §16). Measured on the paper
    /// case at B (1,536 nodes): 30 % fewer Newton iterations than [`StepStart::Previous`],
    /// no shifted-texture retries instead of 49, the same window means to 5e-12.
    #[default]
    Advected,
}

/// The residual a moving-texture time step is solved to ([`WindowSettings::step_residual`]).
/// A step's own error is of the order of its time step (first or second order in `dt`), so
/// the steady solve's 1e-10 buys nothing: measured on the paper case at B (2,304 nodes,
/// Ree–Eyring, isothermal, touching textures; one window, 1,105 steps), 1e-6 against 1e-10
/// moved the window means of mu by 6e-7, the central film by 5e-8 and the asperity load
/// share by 5e-6 (relative), with 30 % fewer Newton iterations and 40 % fewer GMRES
/// products (14.6 s -> 11.0 s). 1e-5 moved them by 2e-6, 1.4e-6 and 1.5e-5, 1e-4 by 4e-5 and
/// 3e-4 (load share), 1e-3 by 2e-3: 1e-6 keeps a thousandth of the window's own 0.5 %
/// doubling tolerance. Single steps move more than the means: in the first 200 steps at B
/// (1,536 nodes) mu by up to 1.1e-4 of its mean, the central film by 1.3e-6, the window
/// means by 1.9e-5 and 2.9e-7 (`paper_case_steps_are_rescued_from_the_previous_start_and_agree`).
pub const STEP_RESIDUAL: f64 = 1e-6;

/// Steps in a row on which [`StepStart::Advected`] compares both starts after the advected one
/// last won; after that it compares them on every this-many-th step only. A march whose
/// pressure does not travel with the textures (a small texture on a Hertzian envelope, which
/// the shift moves off its place) then spends 1/16 of the comparisons' two residual
/// evaluations a step: measured +10 % time on the waviness cases without the rule.
pub const ADVECTED_PATIENCE: usize = 16;

/// `pressure` carried downstream by `cells` grid cells: the value at node i is the linear
/// interpolation of `pressure` at the fractional node `i - cells`, zero beyond the grid's
/// ends (pressure at the contact's ends is zero). Used as a step's start: the textures move,
/// and the micro-EHL pressure they raise moves with them.
pub fn advected(pressure: &[f64], cells: f64) -> Vec<f64> {
    let n = pressure.len();
    (0..n)
        .map(|i| {
            let s = i as f64 - cells;
            if !(s >= 0.0 && s <= (n - 1) as f64) {
                return 0.0;
            }
            let j = (s.floor() as usize).min(n.saturating_sub(2));
            let t = s - j as f64;
            if t == 0.0 || j + 1 >= n {
                pressure[j]
            } else {
                pressure[j] * (1.0 - t) + pressure[j + 1] * t
            }
        })
        .collect()
}

impl Default for WindowSettings {
    fn default() -> Self {
        WindowSettings {
            periods: 1.0,
            duration: None,
            dt: None,
            warmup: 0.0,
            scheme: TimeScheme::Characteristic,
            doubling_tolerance: None,
            max_doublings: 3,
            contact_constraint: true,
            step_start: StepStart::Advected,
            step_residual: STEP_RESIDUAL,
            rewarm: None,
            coarse_warmup: None,
        }
    }
}

/// The march of a window at one time step, to resume a later window from
/// ([`WindowStart::resume`], [`WindowSettings::rewarm`]).
#[derive(Debug, Clone)]
pub struct MarchState {
    /// Steps marched from t = 0 (the state is at `step * dt`).
    pub step: usize,
    /// Time step of the march, s.
    pub dt: f64,
    /// The solution at `step * dt`.
    pub solution: LineSolution,
    /// Mass per area one step earlier, kg/m^2 per node (the second-order time scheme's
    /// older level; empty at step 0).
    pub older_mass_per_area: Vec<f64>,
    /// The temperature rise the march was solved with, K per node (empty: none).
    pub temperature_rise: Vec<f64>,
}

/// The outputs of one time step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSummary {
    /// Time at the end of the step, s.
    pub t: f64,
    /// Central film, m.
    pub h_central: f64,
    /// Minimum film, m.
    pub h_min: f64,
    /// Peak pressure, Pa.
    pub p_max: f64,
    /// Friction per unit width, N/m.
    pub friction: f64,
    /// Friction coefficient.
    pub mu: f64,
    /// Viscous damping per unit width C_m, N s/m^2.
    pub c_m: f64,
    /// Sliding friction per unit width F_s, N/m.
    pub f_s: f64,
    /// Rolling friction per unit width F_r, N/m.
    pub f_r: f64,
    /// Fraction of the load carried by asperity contact.
    pub contact_load_ratio: f64,
    /// True when the step's Newton solve converged.
    pub converged: bool,
    /// Relative mass-balance error of the step ([`step_mass_balance`]).
    pub mass_balance_error: f64,
}

impl StepSummary {
    fn of(t: f64, s: &LineSolution, mass_balance_error: f64) -> Self {
        StepSummary {
            t,
            h_central: s.central_film,
            h_min: s.min_film,
            p_max: s.peak_pressure,
            friction: s.friction_force,
            mu: s.friction_coefficient,
            c_m: s.damping,
            f_s: s.sliding_friction,
            f_r: s.rolling_friction,
            contact_load_ratio: s.contact_load_ratio,
            converged: s.converged(),
            mass_balance_error,
        }
    }
}

/// Time statistics of one output over the window's steps (same unit as the output).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Spread {
    /// Time mean (steps of equal length: the arithmetic mean).
    pub mean: f64,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// Population standard deviation.
    pub std: f64,
}

impl Spread {
    /// Statistics of `v` (NaN for an empty slice).
    pub fn of(v: &[f64]) -> Self {
        if v.is_empty() {
            return Spread {
                mean: f64::NAN,
                min: f64::NAN,
                max: f64::NAN,
                std: f64::NAN,
            };
        }
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n;
        Spread {
            mean,
            min: v.iter().cloned().fold(f64::INFINITY, f64::min),
            max: v.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            std: var.sqrt(),
        }
    }
}

/// The solver work of a window's march (warm-up, window and doublings, retries included; the
/// steady start not): what a time step costs, in the units that do not depend on the machine.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct MarchEffort {
    /// Time steps marched.
    pub steps: usize,
    /// Newton iterations over all step solves.
    pub newton_iterations: usize,
    /// GMRES products (matrix-free Jacobian applications).
    pub krylov_products: usize,
    /// Newton steps solved by a dense LU (levels of at most 520 unknowns).
    pub dense_lu_steps: usize,
    /// Exact Newton steps solved by wide-band-preconditioned GMRES (the scalable fallback).
    pub wide_band_steps: usize,
    /// Solves of the shifted-texture retries (each a full step solve).
    pub retry_solves: usize,
    /// Steps started from the advected previous solution ([`StepStart::Advected`]; the
    /// others started from the previous solution itself).
    pub advected_starts: usize,
}

impl MarchEffort {
    /// Adds the work of one solve.
    fn add(&mut self, s: &LineSolution) {
        self.newton_iterations += s.iterations;
        self.krylov_products += s.linear_iterations;
        self.dense_lu_steps += s.dense_steps;
        self.wide_band_steps += s.wide_band_steps;
    }
}

/// The result of [`solve_window`].
#[derive(Debug, Clone)]
pub struct WindowResult {
    /// Time step, s.
    pub dt: f64,
    /// Window duration `steps.len() * dt`, s.
    pub duration: f64,
    /// Converged steps of the amplitude continuation to the steady start (0 when smooth).
    pub ramp_steps: usize,
    /// The steady solution at t = 0 (textures at their initial phase).
    pub initial: LineSolution,
    /// The solution at the last step (the initial one if there are no steps).
    pub last: LineSolution,
    /// Time steps marched before the window ([`WindowSettings::warmup`]; the re-warm-up
    /// only when [`WindowResult::resumed`]) on the window's grid.
    pub warmup_steps: usize,
    /// Time steps of the warm-up marched on coarser grids ([`WindowSettings::coarse_warmup`],
    /// all of them; 0 without).
    pub coarse_warmup_steps: usize,
    /// Nodes of the first coarser warm-up grid (0 without a coarse warm-up).
    pub coarse_warmup_nodes: usize,
    /// Time of the warm-up marched on coarser grids, s (0 without): the window's grid
    /// marches the warm-up from there.
    pub coarse_warmup_duration: f64,
    /// The time scheme of the steps.
    pub scheme: TimeScheme,
    /// Per-step summaries of the window, t = (warmup_steps + 1) dt, ... (empty if the steady
    /// start did not converge).
    pub steps: Vec<StepSummary>,
    /// Central film statistics, m.
    pub h_central: Spread,
    /// Minimum film statistics, m.
    pub h_min: Spread,
    /// Peak pressure statistics, Pa.
    pub p_max: Spread,
    /// Friction per unit width statistics, N/m.
    pub friction: Spread,
    /// Friction coefficient statistics.
    pub mu: Spread,
    /// C_m per unit width statistics, N s/m^2.
    pub c_m: Spread,
    /// F_s per unit width statistics, N/m.
    pub f_s: Spread,
    /// F_r per unit width statistics, N/m.
    pub f_r: Spread,
    /// Contact load ratio statistics.
    pub contact_load_ratio: Spread,
    /// True when the steady start and every step (warm-up included) converged.
    pub converged_all: bool,
    /// Max over the window's steps of the relative mass-balance error ([`step_mass_balance`]).
    pub mass_balance_error: f64,
    /// Steps (warm-up included) whose direct solve failed and that converged when reached
    /// through intermediate texture positions (`shifted_retry`).
    pub rescued_steps: usize,
    /// Steps (warm-up included) that did not converge, retry included (0 when
    /// `converged_all`, unless the steady start failed and no step was taken).
    pub failed_steps: usize,
    /// With [`WindowSettings::doubling_tolerance`]: the largest relative change of the window
    /// means of the central film, the friction and C_m between the window's first half and
    /// the whole window at the last doubling (NaN without doubling).
    pub mean_change: f64,
    /// Times the window was doubled (0 without doubling).
    pub doublings: usize,
    /// The solver work of the march.
    pub effort: MarchEffort,
    /// The march state a later window can resume from ([`WindowSettings::rewarm`]): the one
    /// this window resumed from, else the one it kept; `None` without `rewarm`.
    pub resume_state: Option<MarchState>,
    /// True when this window resumed from [`WindowStart::resume`] (its warm-up was the
    /// re-warm-up only).
    pub resumed: bool,
}

/// Largest relative change of the means of h_c, the friction and C_m between the first half
/// of `steps` and all of them.
fn doubling_change(steps: &[StepSummary]) -> f64 {
    let half = &steps[..steps.len() / 2];
    let mean = |v: &[StepSummary], f: fn(&StepSummary) -> f64| {
        v.iter().map(f).sum::<f64>() / v.len() as f64
    };
    let outputs: [fn(&StepSummary) -> f64; 3] = [|s| s.h_central, |s| s.friction, |s| s.c_m];
    outputs
        .iter()
        .map(|&f| {
            let (a, b) = (mean(half, f), mean(steps, f));
            (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
        })
        .fold(0.0, f64::max)
}

impl WindowResult {
    /// Amplitude of the harmonic of period `period` (s) in the central film over the window,
    /// m: `2 |Σ_k h_c(t_k) e^(-i 2π t_k / period)| / N` over the window's `N` steps. Over
    /// whole periods this is the deformed amplitude `A_d` of a harmonic texture at the contact
    /// centre (NaN without steps).
    pub fn central_film_harmonic(&self, period: f64) -> f64 {
        let omega = 2.0 * std::f64::consts::PI / period;
        let (c, s) = self.steps.iter().fold((0.0, 0.0), |(c, s), st| {
            (
                c + st.h_central * (omega * st.t).cos(),
                s + st.h_central * (omega * st.t).sin(),
            )
        });
        2.0 * c.hypot(s) / self.steps.len() as f64
    }
}

/// Smallest amplitude step of [`amplitude_ramp`] before it gives up.
pub const RAMP_MIN_STEP: f64 = 1.0 / 256.0;

/// Newton iterations an amplitude step of the capped pass of [`amplitude_ramp`] may take.
pub const RAMP_STEP_MAX_ITERATIONS: usize = 24;

/// Smallest amplitude step of the capped pass of [`amplitude_ramp`]: a failure that would
/// halve the step below it abandons that pass for the full-budget ramp.
pub const RAMP_CAPPED_MIN_STEP: f64 = 1.0 / 32.0;

/// Solves a textured problem by continuation in the texture amplitude: the smooth solution,
/// then the texture scaled by f = 0.1, 0.25, ... 1 (step grown by 1.5 up to 0.25 after a
/// success, halved after a failure down to [`RAMP_MIN_STEP`]), each solve warm-started from
/// the previous. Returns the last solution (converged at f = 1, or the failed attempt) and
/// the number of converged amplitude steps of the pass that produced it.
///
/// The ramp first runs a capped pass: each step at most [`RAMP_STEP_MAX_ITERATIONS`] Newton
/// iterations and no exact-step retry, so a step that is too long fails in a few
/// iterations instead of the solver's full budget (80 iterations plus a retry). Those
/// failures were about 90 % of a ramp's time: at B of the paper case (1,024 nodes) the
/// failed steps took 75–95 iterations each, the successful ones 8–16. When the capped pass
/// would need a step below [`RAMP_CAPPED_MIN_STEP`] (a hard, mixed-regime texture) it is
/// abandoned and the ramp runs again from the smooth solution with the full budget, the
/// path of the ramp before the capped pass existed, so such textures get the same answer.
/// Where the capped pass succeeds, the full-amplitude solution is the same to round-off
/// (mu at A, B and D of the paper case on 2,048–8,192 nodes within 1e-16).
///
/// Under the limited Couette scheme the ramp runs with the first-order scheme, whose discrete
/// problem is smoother where the growing texture first touches, and the full-amplitude
/// problem is then solved with the limited scheme from the ramp's solution (the two differ
/// by a few per cent in the film). Ramping the limited scheme itself took hours on the random
/// texture at L = 8 µm (Fig. 12's Case 1, 5,888 nodes): Newton's steps needed the wide-band
/// fallback at every amplitude.
pub fn amplitude_ramp<D: LineDeformation>(
    lp: &LineProblem,
    settings: &LineSolverSettings,
    def: &mut D,
) -> Result<(LineSolution, usize)> {
    if settings.couette == line::CouetteScheme::Limited {
        let first_order = LineSolverSettings {
            couette: line::CouetteScheme::FirstOrder,
            ..settings.clone()
        };
        let (start, steps) = amplitude_ramp(lp, &first_order, def)?;
        if !start.converged() {
            return Ok((start, steps));
        }
        let sol = line::solve(lp, settings, def, Some(&start))?;
        return Ok((sol, steps));
    }
    let smooth = LineProblem {
        texture: Vec::new(),
        ..lp.clone()
    };
    let warm = line::solve(&smooth, settings, def, None)?;
    if !warm.converged() || lp.texture.iter().all(|&d| d == 0.0) {
        return Ok((warm, 0));
    }
    match ramp_from(lp, settings, def, warm.clone(), true)? {
        RampEnd::Done(sol, steps) => Ok((sol, steps)),
        RampEnd::Abandoned(..) => Ok(ramp_from(lp, settings, def, warm, false)?.into_parts()),
    }
}

/// How a pass of [`ramp_from`] ended: with the last solution (converged at full amplitude,
/// or the failed attempt) and the converged amplitude steps.
enum RampEnd {
    /// The pass ended at full amplitude or below [`RAMP_MIN_STEP`].
    Done(LineSolution, usize),
    /// The capped pass needed a step below [`RAMP_CAPPED_MIN_STEP`].
    Abandoned(LineSolution, usize),
}

impl RampEnd {
    fn into_parts(self) -> (LineSolution, usize) {
        match self {
            RampEnd::Done(sol, steps) | RampEnd::Abandoned(sol, steps) => (sol, steps),
        }
    }
}

/// One pass of [`amplitude_ramp`] from the smooth solution `warm`. `capped`: every step
/// gets at most [`RAMP_STEP_MAX_ITERATIONS`] Newton iterations and no exact-step retry, and
/// the pass is abandoned when a failure would shorten the step below
/// [`RAMP_CAPPED_MIN_STEP`]; otherwise each step gets the solver's full budget down to
/// [`RAMP_MIN_STEP`].
fn ramp_from<D: LineDeformation>(
    lp: &LineProblem,
    settings: &LineSolverSettings,
    def: &mut D,
    mut warm: LineSolution,
    capped: bool,
) -> Result<RampEnd> {
    let capped_settings = LineSolverSettings {
        max_iterations: settings.max_iterations.min(RAMP_STEP_MAX_ITERATIONS),
        ..settings.clone()
    };
    let (mut f, mut step, mut steps) = (0.0f64, 0.1f64, 0);
    while f < 1.0 {
        let next = (f + step).min(1.0);
        let p = LineProblem {
            texture: lp.texture.iter().map(|d| next * d).collect(),
            ..lp.clone()
        };
        let sol = if capped {
            line::solve_trial(&p, &capped_settings, def, &warm)?
        } else {
            line::solve(&p, settings, def, Some(&warm))?
        };
        if sol.converged() {
            f = next;
            steps += 1;
            warm = sol;
            step = (1.5 * step).min(0.25);
        } else {
            step *= 0.5;
            if capped && step < RAMP_CAPPED_MIN_STEP {
                return Ok(RampEnd::Abandoned(sol, steps));
            }
            if step < RAMP_MIN_STEP {
                return Ok(RampEnd::Done(sol, steps));
            }
        }
    }
    Ok(RampEnd::Done(warm, steps))
}

/// Relative mass-balance error of one time step to `cur` (isothermal: density from
/// `contact.lubricant` at the bulk temperature), computed in SI from the solution fields and
/// the step's old levels (`step`) with the solver's discretization. Per node the solver
/// solves `T_i + F_{i+1/2} - F_{i-1/2} = 0` with the Poiseuille flux
/// `F_{i+1/2} = -(eps_i + eps_{i+1})/2 (p_{i+1} - p_i)/dx`, `eps = rho max(h, 0)^3/(12 eta#)`,
/// and the transport term `T_i` of `step.scheme`:
/// - implicit Euler: `dx (g_i - g_i^old)/dt` plus the upwind Couette flux difference of
///   `settings.couette` at the new level (`u_e G_{i+1/2}`, first order `g_i`; second order
///   `1.5 g_i - 0.5 g_{i-1}` and `(g_0 + g_1)/2` at the inlet face; limited `g_i` plus half
///   van Leer's slope), `g = rho h`
///   ([`LineSolution::mass_per_area`]);
/// - characteristic: `(dx/dt) (a0_i g_i - known_i)` ([`Squeeze::transport_parts`]), which at
///   one cell per step is the storage `dx (g_i - g_i^old)/dt` plus the old level's upwind
///   flux difference `u_e (g_i^old - g_{i-1}^old)`.
///
/// Summed over the control volume of nodes 1..=k, the pressurized run from the inlet up to
/// the first cavitated node (`p = 0`, where the Christopherson condition does not conserve
/// mass), the balance is `E = Σ T_i + F_{k+1/2} - F_{1/2}`; returned is `|E|` over the
/// inlet's mass flux `u_e g_0 + F_{1/2}`.
pub fn step_mass_balance(
    contact: &LineContact,
    settings: &LineSolverSettings,
    step: &Squeeze,
    cur: &LineSolution,
) -> f64 {
    let n = cur.pressure.len();
    if n < 3 || step.previous_mass_per_area.len() != n {
        return f64::NAN;
    }
    let dx = cur.x[1] - cur.x[0];
    let dt = step.dt;
    let ue = contact.entrainment_speed();
    let l = &contact.lubricant;
    let g = &cur.mass_per_area;
    let eps: Vec<f64> = (0..n)
        .map(|i| {
            let rho = l.density(cur.pressure[i], contact.temperature);
            rho * cur.film[i].max(0.0).powi(3) / (12.0 * cur.viscosity[i])
        })
        .collect();
    let couette = |i: usize| -> f64 {
        // Couette flux through face i + 1/2 at the new level (implicit Euler).
        face_mass(
            settings.couette,
            i.checked_sub(1).map(|u| g[u]),
            g[i],
            g[i + 1],
        )
    };
    let poiseuille = |i: usize| -> f64 {
        -0.5 * (eps[i] + eps[i + 1]) * (cur.pressure[i + 1] - cur.pressure[i]) / dx
    };
    let mut k = 0;
    while k + 1 < n - 1 && cur.pressure[k + 1] > 0.0 {
        k += 1;
    }
    if k == 0 {
        return f64::NAN;
    }
    let old = &step.previous_mass_per_area;
    let transport: f64 = match step.scheme {
        TimeScheme::ImplicitEuler => {
            (1..=k).map(|i| dx * (g[i] - old[i]) / dt).sum::<f64>() + ue * (couette(k) - couette(0))
        }
        TimeScheme::Characteristic => {
            let (a0, known) = step.transport_parts(settings.couette, ue * dt / dx);
            (1..=k)
                .map(|i| dx / dt * (a0[i] * g[i] - known[i]))
                .sum::<f64>()
        }
    };
    let inflow = ue * g[0] + poiseuille(0);
    (transport + poiseuille(k) - poiseuille(0)).abs() / inflow.abs()
}

/// Texture shifts per step of the retries of `shifted_retry`, in order (8: one warm-up step
/// of the paper case at B, docs/model.md §7).
pub const RETRY_SHIFTS: [usize; 3] = [2, 4, 8];

/// Largest scaled residual of an unconverged intermediate texture position of
/// [`RETRY_SHIFTS`] that still starts the next position (the step itself, the last
/// position, must converge).
pub const RETRY_START_RESIDUAL: f64 = 1e-3;

/// The retry of a time step whose solve from the previous step failed: a homotopy in the
/// texture position, the same step (its squeeze term fixed) solved with the textures at
/// `t0 + dt j / m`, `j = 1..=m`, each warm-started from the last, for `m` in
/// [`RETRY_SHIFTS`]. The last solve is the step itself, so a converged retry is the step's
/// solution, not an approximation of it; an intermediate one need only come within
/// [`RETRY_START_RESIDUAL`] of its solution. Measured: the failures are active-set cycles
/// where a texture ridge enters contact within one step; `None` when no retry converges.
fn shifted_retry<D: LineDeformation>(
    t0: f64,
    dt: f64,
    problem_at: &dyn Fn(f64) -> LineProblem,
    settings: &LineSolverSettings,
    deformation: &mut D,
    prev: &LineSolution,
    effort: &mut MarchEffort,
) -> Result<Option<LineSolution>> {
    'shifts: for m in RETRY_SHIFTS {
        let mut warm = prev.clone();
        for j in 1..=m {
            let sol = line::solve(
                &problem_at(t0 + dt * j as f64 / m as f64),
                settings,
                deformation,
                Some(&warm),
            )?;
            effort.add(&sol);
            effort.retry_solves += 1;
            // An intermediate position only starts the next one: near its solution
            // (measured: Newton stopping at 5e-6 after 95 iterations, the final position
            // then out of reach from the previous step) it is a start as good as any.
            let near = sol.residual.is_finite() && sol.residual <= RETRY_START_RESIDUAL;
            if !(sol.converged() || (j < m && near)) {
                continue 'shifts;
            }
            warm = sol;
        }
        return Ok(Some(warm));
    }
    Ok(None)
}

/// Time marching of a line contact whose flanks carry moving textures (module doc).
///
/// `textures` are the flanks' textures (any number; usually one per flank, with
/// `speed = contact.u1` and `contact.u2`); `deformation` must have `settings.nodes` nodes.
/// The solve is isothermal at `contact.temperature`. Non-convergence of a step is reported in
/// [`StepSummary::converged`] and [`WindowResult::converged_all`]; the march goes on from the
/// unconverged state. If the steady start does not converge, no steps are taken.
pub fn solve_window<D: LineDeformation>(
    contact: &LineContact,
    settings: &LineSolverSettings,
    textures: &[MovingTexture],
    window: &WindowSettings,
    deformation: &mut D,
) -> Result<WindowResult> {
    solve_window_from(
        contact,
        settings,
        textures,
        window,
        deformation,
        WindowStart::default(),
        |_| {},
    )
}

/// How far a march has come, after each of its time steps (for a progress display).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarchProgress {
    /// Nodes of the grid being marched (a coarse warm-up grid has fewer than the window's).
    pub nodes: usize,
    /// Time reached, s.
    pub t: f64,
    /// End of the warm-up on this grid, s (the coarse levels end theirs early).
    pub warmup_end: f64,
    /// End of the march as planned now, s (it grows when the window is doubled).
    pub end: f64,
}

/// A callback told of every time step of a march ([`WindowStart::progress`]).
#[derive(Clone, Copy)]
pub struct ProgressHook<'a>(pub &'a dyn Fn(MarchProgress));

impl std::fmt::Debug for ProgressHook<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ProgressHook")
    }
}

/// Where a window starts and what it is solved with beyond the contact.
#[derive(Debug, Clone, Copy, Default)]
pub struct WindowStart<'a> {
    /// Temperature rise above `contact.temperature` on the grid nodes, K, held fixed over the
    /// window (empty: isothermal at the bulk temperature).
    pub temperature_rise: &'a [f64],
    /// A solution on the same grid to warm-start the steady start at t = 0 from (for example
    /// the previous window's `initial`); `None`: continuation in the texture amplitude from
    /// the smooth solution. A warm start that fails falls back to the continuation.
    pub warm: Option<&'a LineSolution>,
    /// A march state to resume from (a previous window's [`WindowResult::resume_state`]):
    /// the march starts at its step instead of t = 0 when its time step equals this
    /// window's and its step is within the warm-up; otherwise it is ignored.
    pub resume: Option<&'a MarchState>,
    /// Told of every time step, coarse warm-up steps included (`None`: nobody).
    pub progress: Option<ProgressHook<'a>>,
}

/// [`solve_window`] from `start`, calling `observe` with the solution of every window step
/// (after the warm-up), in time order.
pub fn solve_window_from<D: LineDeformation>(
    contact: &LineContact,
    settings: &LineSolverSettings,
    textures: &[MovingTexture],
    window: &WindowSettings,
    deformation: &mut D,
    start: WindowStart,
    mut observe: impl FnMut(&LineSolution),
) -> Result<WindowResult> {
    contact.validate()?;
    settings.validate()?;
    for t in textures {
        t.validate()?;
    }
    let hertz = contact.hertz()?;
    let b = hertz.half_width;
    let ue = contact.entrainment_speed();
    let dt = match window.dt {
        Some(dt) if dt.is_finite() && dt > 0.0 => dt,
        Some(dt) => {
            return Err(CimtError::invalid(
                "window.dt",
                dt,
                "must be finite and > 0 s",
            ));
        }
        None => settings.dx() * b / ue,
    };
    let duration = match window.duration {
        Some(d) if d.is_finite() && d >= 0.0 => d,
        Some(d) => {
            return Err(CimtError::invalid(
                "window.duration",
                d,
                "must be finite and >= 0 s",
            ));
        }
        None => {
            if !(window.periods.is_finite() && window.periods >= 0.0) {
                return Err(CimtError::invalid(
                    "window.periods",
                    window.periods,
                    "must be finite and >= 0",
                ));
            }
            let mut pass = 0.0f64;
            for t in textures.iter().filter(|t| !t.is_smooth()) {
                if t.speed == 0.0 {
                    return Err(CimtError::invalid(
                        "texture speed",
                        0,
                        "a textured flank must move (speed != 0) for a period-based window",
                    ));
                }
                pass = pass.max(t.period() / t.speed.abs());
            }
            if pass == 0.0 {
                // Smooth: one transit of the domain.
                pass = (settings.x_end - settings.x_start) * b / ue;
            }
            window.periods * pass
        }
    };
    if !(window.warmup.is_finite() && window.warmup >= 0.0) {
        return Err(CimtError::invalid(
            "window.warmup",
            window.warmup,
            "must be finite and >= 0 s",
        ));
    }
    if !(window.step_residual.is_finite() && window.step_residual > 0.0) {
        return Err(CimtError::invalid(
            "window.step_residual",
            window.step_residual,
            "must be finite and > 0",
        ));
    }
    let nsteps = (duration / dt - 1e-9).ceil().max(0.0) as usize;
    let nwarm = (window.warmup / dt - 1e-9).ceil().max(0.0) as usize;
    // The step whose state a later window may resume from, and whether this one resumes.
    let save_step = match window.rewarm {
        Some(r) if r.is_finite() && r >= 0.0 => {
            Some(nwarm.saturating_sub((r / dt - 1e-9).ceil().max(0.0) as usize))
        }
        Some(r) => {
            return Err(CimtError::invalid(
                "window.rewarm",
                r,
                "must be finite and >= 0 s",
            ));
        }
        None => None,
    };
    let resume = start.resume.filter(|m| {
        save_step.is_some()
            && m.step <= nwarm
            && m.solution.pressure.len() == settings.nodes
            && (m.dt - dt).abs() <= 1e-12 * dt
    });
    // Without a state to resume from, most of the warm-up may be marched on a coarser grid.
    let coarse = match (resume, window.coarse_warmup) {
        (None, Some(c)) => coarse_warmup(contact, settings, textures, window, dt, nwarm, c, start)?,
        _ => None,
    };
    let (coarse_state, coarse_warmup_steps, coarse_warmup_nodes) = match coarse {
        Some(c) => (Some(c.state), c.steps, c.nodes),
        None => (None, 0, 0),
    };
    let coarse_warmup_duration = coarse_state.as_ref().map_or(0.0, |m| m.step as f64 * dt);
    let x: Vec<f64> = (0..settings.nodes)
        .map(|i| (settings.x_start + i as f64 * settings.dx()) * b)
        .collect();
    let problem_at = |t: f64| LineProblem {
        texture: if textures.iter().all(|tx| tx.is_smooth()) {
            Vec::new()
        } else {
            composite_gap(textures, &x, t)
        },
        temperature_rise: start.temperature_rise.to_vec(),
        ..LineProblem::smooth(contact.clone())
    };
    let warm_start = match start.warm.filter(|w| w.pressure.len() == settings.nodes) {
        Some(w) => Some(line::solve(
            &problem_at(0.0),
            settings,
            deformation,
            Some(w),
        )?)
        .filter(|s| s.converged()),
        None => None,
    };
    let (initial, ramp_steps) = match warm_start {
        Some(s) => (s, 0),
        None => amplitude_ramp(&problem_at(0.0), settings, deformation)?,
    };
    // The advection of a step's start: the mean speed of the textured flanks, in grid cells
    // per step (none for a smooth pair, whose steady pressure does not move).
    let moving: Vec<f64> = textures
        .iter()
        .filter(|t| !t.is_smooth())
        .map(|t| t.speed)
        .collect();
    let advection_cells = (!moving.is_empty())
        .then(|| moving.iter().sum::<f64>() / moving.len() as f64 * dt / (settings.dx() * b))
        .filter(|c| *c != 0.0);
    let mut advected_losses = 0;
    let mut rescued_steps = 0;
    let mut failed_steps = 0;
    let step_settings = LineSolverSettings {
        contact_constraint: window.contact_constraint,
        residual_tolerance: window.step_residual,
        ..settings.clone()
    };
    let mut steps = Vec::with_capacity(nsteps);
    let (mut k, mut prev, mut older) = match resume.or(coarse_state.as_ref()) {
        Some(m) => (m.step, m.solution.clone(), m.older_mass_per_area.clone()),
        None => (0, initial.clone(), Vec::new()),
    };
    let first_step = k;
    let mut resume_state = resume.cloned();
    let mut converged_all = initial.converged();
    let (mut mean_change, mut doublings) = (f64::NAN, 0);
    let mut effort = MarchEffort::default();
    if converged_all {
        let mut end = nwarm + nsteps;
        loop {
            while k < end {
                // (At the first step when a coarse warm-up went past the step to keep.)
                if resume_state.is_none() && save_step.is_some_and(|s| s <= k) {
                    resume_state = Some(MarchState {
                        step: k,
                        dt,
                        solution: prev.clone(),
                        older_mass_per_area: older.clone(),
                        temperature_rise: start.temperature_rise.to_vec(),
                    });
                }
                k += 1;
                let t = k as f64 * dt;
                let squeeze = Squeeze {
                    dt,
                    previous_mass_per_area: prev.mass_per_area.clone(),
                    older_mass_per_area: std::mem::take(&mut older),
                    scheme: window.scheme,
                };
                let p = LineProblem {
                    squeeze: Some(squeeze),
                    ..problem_at(t)
                };
                // Both starts are compared while the advected one keeps winning; after
                // ADVECTED_PATIENCE losses in a row only every ADVECTED_PATIENCE-th step.
                let compare = advected_losses < ADVECTED_PATIENCE || k % ADVECTED_PATIENCE == 0;
                let advected_start = match (window.step_start, advection_cells) {
                    (StepStart::Advected, Some(cells)) if compare => {
                        let candidate = LineSolution {
                            pressure: advected(&prev.pressure, cells),
                            ..prev.clone()
                        };
                        let r_prev = line::start_residual(&p, &step_settings, deformation, &prev)?;
                        let r_adv =
                            line::start_residual(&p, &step_settings, deformation, &candidate)?;
                        (r_adv < r_prev).then_some(candidate)
                    }
                    _ => None,
                };
                match (&advected_start, compare && advection_cells.is_some()) {
                    (Some(_), _) => {
                        effort.advected_starts += 1;
                        advected_losses = 0;
                    }
                    (None, true) => advected_losses += 1,
                    (None, false) => {}
                }
                let start_from = advected_start.as_ref().unwrap_or(&prev);
                let mut sol = line::solve(&p, &step_settings, deformation, Some(start_from))?;
                effort.steps += 1;
                effort.add(&sol);
                if !sol.converged() {
                    // The same step again, reached through intermediate texture positions.
                    let shifted = |tj: f64| LineProblem {
                        squeeze: p.squeeze.clone(),
                        ..problem_at(tj)
                    };
                    if let Some(r) = shifted_retry(
                        t - dt,
                        dt,
                        &shifted,
                        &step_settings,
                        deformation,
                        &prev,
                        &mut effort,
                    )? {
                        sol = r;
                        rescued_steps += 1;
                    }
                }
                let step = p.squeeze.as_ref().expect("the step's squeeze");
                let err = step_mass_balance(contact, settings, step, &sol);
                converged_all &= sol.converged();
                failed_steps += usize::from(!sol.converged());
                if k > nwarm {
                    steps.push(StepSummary::of(t, &sol, err));
                    observe(&sol);
                }
                older = std::mem::take(&mut prev.mass_per_area);
                prev = sol;
                if let Some(ProgressHook(tell)) = start.progress {
                    tell(MarchProgress {
                        nodes: settings.nodes,
                        t,
                        warmup_end: nwarm as f64 * dt,
                        end: end as f64 * dt,
                    });
                }
            }
            let Some(tol) = window.doubling_tolerance else {
                break;
            };
            if steps.is_empty() {
                break;
            }
            if doublings > 0 {
                mean_change = doubling_change(&steps);
                if mean_change <= tol || doublings >= window.max_doublings {
                    break;
                }
            }
            end += steps.len();
            doublings += 1;
        }
    }
    let resumed = resume.is_some();
    let col = |f: fn(&StepSummary) -> f64| Spread::of(&steps.iter().map(f).collect::<Vec<_>>());
    Ok(WindowResult {
        dt,
        duration: steps.len() as f64 * dt,
        ramp_steps,
        warmup_steps: nwarm - first_step.min(nwarm),
        coarse_warmup_steps,
        coarse_warmup_nodes,
        coarse_warmup_duration,
        scheme: window.scheme,
        h_central: col(|s| s.h_central),
        h_min: col(|s| s.h_min),
        p_max: col(|s| s.p_max),
        friction: col(|s| s.friction),
        mu: col(|s| s.mu),
        c_m: col(|s| s.c_m),
        f_s: col(|s| s.f_s),
        f_r: col(|s| s.f_r),
        contact_load_ratio: col(|s| s.contact_load_ratio),
        converged_all: converged_all && !steps.is_empty(),
        rescued_steps,
        failed_steps,
        mean_change,
        doublings,
        effort,
        mass_balance_error: steps
            .iter()
            .map(|s| s.mass_balance_error)
            .fold(0.0, f64::max),
        initial,
        last: prev,
        steps,
        resume_state,
        resumed,
    })
}

/// A warm-up marched on a coarser grid ([`WindowSettings::coarse_warmup`]): the state to
/// go on from on the window's grid, the coarse steps (all levels) and the coarse nodes.
struct CoarseMarch {
    state: MarchState,
    steps: usize,
    nodes: usize,
}

/// The coarse warm-up of a window on `settings` with time step `dt` (s) and `nwarm` warm-up
/// steps, keeping the last `rule.rewarm` (s) for the window's grid: `None` where the coarser
/// grid would be too coarse for the textures, there is nothing to march coarse, or a coarse
/// step failed.
#[allow(clippy::too_many_arguments)]
fn coarse_warmup(
    contact: &LineContact,
    settings: &LineSolverSettings,
    textures: &[MovingTexture],
    window: &WindowSettings,
    dt: f64,
    nwarm: usize,
    rule: CoarseWarmup,
    start: WindowStart,
) -> Result<Option<CoarseMarch>> {
    if !(rule.rewarm.is_finite() && rule.rewarm >= 0.0) {
        return Err(CimtError::invalid(
            "window.coarse_warmup.rewarm",
            rule.rewarm,
            "must be finite and >= 0 s",
        ));
    }
    if !(rule.shortest_feature.is_finite() && rule.shortest_feature > 0.0) {
        return Err(CimtError::invalid(
            "window.coarse_warmup.shortest_feature",
            rule.shortest_feature,
            "must be finite and > 0 m",
        ));
    }
    let b = contact.hertz()?.half_width;
    let nodes = (settings.nodes - 1) / 2 + 1;
    let coarse_settings = LineSolverSettings {
        nodes,
        ..settings.clone()
    };
    let nodes_per_feature = rule.shortest_feature / (coarse_settings.dx() * b);
    let fine_rewarm = (rule.rewarm / dt - 1e-9).ceil().max(0.0) as usize;
    let coarse_steps = nwarm.saturating_sub(fine_rewarm) / 2;
    if nodes < COARSE_WARMUP_MIN_NODES
        || nodes_per_feature < COARSE_WARMUP_MIN_NODES_PER_FEATURE
        || textures.iter().all(MovingTexture::is_smooth)
        || coarse_steps == 0
    {
        return Ok(None);
    }
    let coarse_dt = 2.0 * dt;
    // One window step past the warm-up, so that the march keeps its state at the warm-up's
    // end (`rewarm = 0`); its own warm-up may be coarse again, keeping the same `rewarm`.
    let coarse_window = WindowSettings {
        duration: Some(coarse_dt),
        dt: Some(coarse_dt),
        warmup: coarse_steps as f64 * coarse_dt,
        doubling_tolerance: None,
        rewarm: Some(0.0),
        ..window.clone()
    };
    let rise = line::resample(start.temperature_rise, nodes);
    let mut deformation = FftLineDeformation::hertzian(nodes, coarse_settings.dx())?;
    let coarse = solve_window_from(
        contact,
        &coarse_settings,
        textures,
        &coarse_window,
        &mut deformation,
        WindowStart {
            temperature_rise: &rise,
            warm: None,
            resume: None,
            progress: start.progress,
        },
        |_| {},
    )?;
    let Some(state) = coarse.resume_state.filter(|_| coarse.converged_all) else {
        return Ok(None);
    };
    let n = settings.nodes;
    let t = state.step as f64 * coarse_dt;
    let at = |m: &LineSolverSettings| -> Vec<f64> {
        (0..m.nodes)
            .map(|i| (m.x_start + i as f64 * m.dx()) * b)
            .collect()
    };
    // The film and the mass of the fine grid: the coarse ones resampled, with the coarse
    // samples of the textures replaced by the fine ones.
    let x_fine = at(settings);
    let texture_fine = composite_gap(textures, &x_fine, t);
    let texture_coarse = line::resample(&composite_gap(textures, &at(&coarse_settings), t), n);
    let pressure = line::resample(&state.solution.pressure, n);
    let film: Vec<f64> = line::resample(&state.solution.film, n)
        .iter()
        .zip(texture_fine.iter().zip(&texture_coarse))
        .map(|(h, (f, c))| h + f - c)
        .collect();
    let l = &contact.lubricant;
    let mass_per_area: Vec<f64> = line::resample(&state.solution.mass_per_area, n)
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let temperature =
                contact.temperature + start.temperature_rise.get(i).copied().unwrap_or(0.0);
            m + l.density(pressure[i], temperature) * (texture_fine[i] - texture_coarse[i])
        })
        .collect();
    let contact_weight = line::resample(&state.solution.contact_weight, n);
    Ok(Some(CoarseMarch {
        state: MarchState {
            step: 2 * state.step,
            dt,
            // Every nodal field on the window's grid; the scalars are the coarse march's.
            solution: LineSolution {
                x: x_fine,
                pressure,
                film,
                mass_per_area,
                viscosity: line::resample(&state.solution.viscosity, n),
                shear_stress: line::resample(&state.solution.shear_stress, n),
                in_contact: contact_weight.iter().map(|w| *w >= 0.5).collect(),
                contact_weight,
                ..state.solution
            },
            older_mass_per_area: Vec::new(),
            temperature_rise: start.temperature_rise.to_vec(),
        },
        steps: coarse.warmup_steps + coarse.coarse_warmup_steps,
        nodes,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn height_is_periodic_and_moves_with_the_speed() {
        let t = MovingTexture {
            profile: vec![0.0, 1.0, 2.0, 3.0],
            spacing: 1.0,
            speed: 2.0,
        };
        assert_eq!(t.height(1.5, 0.0), 1.5);
        assert_eq!(t.height(5.5, 0.0), 1.5);
        assert_eq!(t.height(3.5, 1.0), 1.5);
        assert_eq!(t.height(3.5, 0.0), 1.5); // wraps 3 -> 0
        assert_eq!(t.height(-0.5, 0.0), 1.5);
    }

    /// A whole-cell shift moves every value by that many nodes; a fractional one interpolates
    /// a linear field exactly; what enters at the inlet is zero, what leaves at the outlet is
    /// gone, and a negative shift moves upstream.
    #[test]
    fn advected_pressure_moves_downstream_by_the_shift() {
        let p: Vec<f64> = (0..8).map(|i| (i * i) as f64).collect();
        assert_eq!(
            advected(&p, 2.0),
            vec![0.0, 0.0, 0.0, 1.0, 4.0, 9.0, 16.0, 25.0]
        );
        let ramp: Vec<f64> = (0..8).map(|i| 3.0 + 0.5 * i as f64).collect();
        let a = advected(&ramp, 0.25);
        assert_eq!(a[0], 0.0);
        for (i, v) in a.iter().enumerate().skip(1) {
            let expected = 3.0 + 0.5 * (i as f64 - 0.25);
            assert!((v - expected).abs() < 1e-14, "node {i}: {v} vs {expected}");
        }
        assert_eq!(
            advected(&p, -1.0),
            vec![1.0, 4.0, 9.0, 16.0, 25.0, 36.0, 49.0, 0.0]
        );
        assert_eq!(advected(&p, 0.0), p);
        assert!(advected(&[], 1.0).is_empty());
    }
}
