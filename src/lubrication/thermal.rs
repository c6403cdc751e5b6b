//! Surface flash temperature of a line contact from the frictional heat flux, by the
//! high-Péclet moving heat source (Carslaw & Jaeger 1959; Blok 1937).
//!
//! A surface moving at speed `u` under a heat flux `q(x)` (W/m^2) entering it heats up by
//! `T(x) = 1/sqrt(pi rho c k u) ∫_{-inf}^{x} q(s)/sqrt(x - s) ds` (valid for Péclet numbers
//! `u b/(2 kappa)` well above 5). With Blok's partition the total heat `q` splits between the
//! two surfaces so that both surface temperatures agree; since the kernel is the same for both,
//! the split is the constant `B1/(B1 + B2)`, `B_i = sqrt(rho_i c_i k_i u_i)`, and
//! `T(x) = 1/(sqrt(pi) (B1 + B2)) ∫ q(s)/sqrt(x - s) ds`.
//!
//! [`solve_thermal_line`] feeds the temperature back into the viscosity (fixed-point iteration
//! [`couple_temperature`], Anderson-accelerated, each EHL solve warm-started from the previous
//! one).
//!
//! Discretization: `q` piecewise constant on the cells `[x_j - dx/2, x_j + dx/2]`; the kernel is
//! integrated exactly per cell, `∫ ds/sqrt(x - s) = 2 [sqrt(x - s_lo) - sqrt(x - s_hi)]`
//! (with negative arguments taken as 0).

pub mod anderson;

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::deformation::{FftLineDeformation, LineDeformation};
use super::line::{self, LineProblem, LineSolution, LineSolverSettings};
use crate::error::{CimtError, Result};

/// Thermal properties of a solid body.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolidThermal {
    /// Density, kg/m^3 (steel: 7850).
    pub density: f64,
    /// Specific heat, J/(kg K) (steel: 460).
    pub specific_heat: f64,
    /// Thermal conductivity, W/(m K) (steel: 46).
    pub conductivity: f64,
}

impl Default for SolidThermal {
    fn default() -> Self {
        SolidThermal {
            density: 7850.0,
            specific_heat: 460.0,
            conductivity: 46.0,
        }
    }
}

impl SolidThermal {
    /// Thermal diffusivity kappa = k/(rho c), m^2/s.
    pub fn diffusivity(&self) -> f64 {
        self.conductivity / (self.density * self.specific_heat)
    }
    /// Blok's `B = sqrt(rho c k |u|)` of this body at surface speed `u` (m/s), W/(m^(3/2) K).
    pub fn blok_b(&self, speed: f64) -> f64 {
        (self.density * self.specific_heat * self.conductivity * speed.abs()).sqrt()
    }
    fn validate(&self, field: &str) -> Result<()> {
        for (f, v) in [
            ("density", self.density),
            ("specific_heat", self.specific_heat),
            ("conductivity", self.conductivity),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CimtError::invalid(
                    format!("{field}.{f}"),
                    v,
                    "must be finite and > 0",
                ));
            }
        }
        Ok(())
    }
}

/// Surface flash temperature rise (K) at the nodes of a uniform grid of spacing `dx` (m) under
/// the heat flux `q` (W/m^2, per node, the frictional heat `|tau u_s|`), for two bodies with
/// surface speeds `u1`, `u2` (m/s) and thermal properties `s1`, `s2`, with Blok's partition.
/// Heat moves with the surfaces in +x (the upstream side is `x < x_i`).
pub fn flash_temperature(
    q: &[f64],
    dx: f64,
    s1: &SolidThermal,
    u1: f64,
    s2: &SolidThermal,
    u2: f64,
) -> Result<Vec<f64>> {
    if !(dx.is_finite() && dx > 0.0) {
        return Err(CimtError::invalid("dx", dx, "must be finite and > 0"));
    }
    s1.validate("solid1")?;
    s2.validate("solid2")?;
    let b = s1.blok_b(u1) + s2.blok_b(u2);
    if b <= 0.0 {
        return Err(CimtError::invalid(
            "u1, u2",
            format!("{u1}, {u2}"),
            "at least one surface must move",
        ));
    }
    if q.iter().any(|v| !v.is_finite()) {
        return Err(CimtError::invalid(
            "q",
            "non-finite entry",
            "all entries must be finite",
        ));
    }
    let c = 1.0 / (PI.sqrt() * b);
    let n = q.len();
    // Influence of cell j on node i depends on i - j only: w(k), k = i - j >= 0
    // (cells downstream of the node do not heat it).
    let w: Vec<f64> = (0..n)
        .map(|k| {
            let k = k as f64;
            let lo = (k + 0.5) * dx; // x_i - s_lo
            let hi = ((k - 0.5) * dx).max(0.0); // x_i - s_hi
            2.0 * (lo.sqrt() - hi.sqrt())
        })
        .collect();
    let sum = if n >= FLASH_FFT_MIN_NODES {
        causal_convolution_fft(q, &w)
    } else {
        causal_convolution_direct(q, &w)
    };
    Ok(sum.into_iter().map(|t| c * t).collect())
}

/// Grid size from which [`flash_temperature`] sums the heat sources by FFT (O(N log N))
/// instead of directly (O(N^2): 10 % of the paper case's coupled run on 2,304 nodes).
const FLASH_FFT_MIN_NODES: usize = 128;

/// `y_i = sum_{j <= i} q_j w_{i-j}`, `i = 0..n`: the direct sum (the reference).
fn causal_convolution_direct(q: &[f64], w: &[f64]) -> Vec<f64> {
    (0..q.len())
        .map(|i| (0..=i).map(|j| q[j] * w[i - j]).sum::<f64>())
        .collect()
}

thread_local! {
    /// Real FFT plans by length, kept per thread: a thermal iteration's flash temperature
    /// reuses the plans of the previous one on the same grid.
    static FLASH_PLANNER: std::cell::RefCell<realfft::RealFftPlanner<f64>> =
        std::cell::RefCell::new(realfft::RealFftPlanner::new());
}

/// [`causal_convolution_direct`] by FFT: both sequences zero-padded to a power of two of at
/// least `2n`, so the circular convolution holds the linear one in its first `n` entries.
/// Agrees with the direct sum to round-off relative to the largest entry (test below).
fn causal_convolution_fft(q: &[f64], w: &[f64]) -> Vec<f64> {
    let n = q.len();
    let m = (2 * n).next_power_of_two();
    let (fwd, inv) = FLASH_PLANNER.with(|p| {
        let mut p = p.borrow_mut();
        (p.plan_fft_forward(m), p.plan_fft_inverse(m))
    });
    let padded = |v: &[f64]| {
        let mut b = vec![0.0; m];
        b[..n].copy_from_slice(&v[..n]);
        b
    };
    let (mut a, mut b) = (padded(q), padded(w));
    let (mut sa, mut sb) = (fwd.make_output_vec(), fwd.make_output_vec());
    // The buffers have the plan's lengths, so the transforms cannot fail.
    if fwd.process(&mut a, &mut sa).is_err() || fwd.process(&mut b, &mut sb).is_err() {
        return causal_convolution_direct(q, w);
    }
    for (x, y) in sa.iter_mut().zip(&sb) {
        *x *= *y;
    }
    sa[0].im = 0.0;
    if let Some(last) = sa.last_mut() {
        last.im = 0.0;
    }
    let mut out = inv.make_output_vec();
    if inv.process(&mut sa, &mut out).is_err() {
        return causal_convolution_direct(q, w);
    }
    let scale = 1.0 / m as f64;
    out.truncate(n);
    out.iter_mut().for_each(|v| *v *= scale);
    out
}

/// Textbook maximum flash temperature of a uniform band source of half-width `b` (m) and
/// intensity `q` (W/m^2) on a surface moving at `u` (m/s), high Péclet (Jaeger):
/// `T_max = 2 q sqrt(2 b / (pi rho c k u))` (= 1.596 (q b/k) (kappa/(u b))^(1/2)), reached at the
/// trailing edge.
pub fn band_source_max_temperature(q: f64, half_width: f64, solid: &SolidThermal, u: f64) -> f64 {
    2.0 * q
        * (2.0 * half_width
            / (PI * solid.density * solid.specific_heat * solid.conductivity * u.abs()))
        .sqrt()
}

/// Mid-film temperature rise above the surfaces of a Couette film with uniform viscous heating:
/// `tau |u_s| h / (8 k_oil)`, K (shear stress `tau` Pa, sliding speed `u_s` m/s, film `h` m,
/// oil conductivity `k_oil` W/(m K)).
pub fn mid_film_temperature_rise(tau: f64, u_s: f64, h: f64, k_oil: f64) -> f64 {
    (tau * u_s).abs() * h.max(0.0) / (8.0 * k_oil)
}

/// Settings of the thermal coupling of a line-contact solve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ThermalSettings {
    /// Body 1 (moving at `u1`).
    pub solid1: SolidThermal,
    /// Body 2 (moving at `u2`).
    pub solid2: SolidThermal,
    /// Add the mid-film rise `tau |u_s| h/(8 k_oil)` to the surface flash temperature for the
    /// viscosity (default true).
    pub mid_film: bool,
    /// Maximum coupling iterations (EHL solves, default 20).
    pub max_iterations: usize,
    /// Convergence: the fixed-point residual, the max difference between the temperature rise
    /// a solve used and the rise its frictional heat implies, K (default 0.2).
    pub tolerance: f64,
    /// Convergence relative to the implied rise: the coupling also ends when the residual is
    /// below `relative_tolerance` times the largest implied rise (default 0: `tolerance`
    /// alone), in [0, 0.1]. For a heat known only to a relative accuracy (a moving window's
    /// mean, [`super::thermal_window`]) iterating below that accuracy changes nothing.
    pub relative_tolerance: f64,
    /// Mixing (under-relaxation) of the temperature update, in (0, 1] (default 0.7): the
    /// damped step `rise + relaxation (target - rise)` of an empty Anderson history; the
    /// safeguard halves it (down to 1/16 of this value) when the residual grows.
    pub relaxation: f64,
    /// Depth `m` of the Anderson acceleration of the update, the number of previous iterates
    /// combined (default 4; 0: the damped iteration alone), in 0..=10.
    pub anderson_depth: usize,
}

impl Default for ThermalSettings {
    fn default() -> Self {
        ThermalSettings {
            solid1: SolidThermal::default(),
            solid2: SolidThermal::default(),
            mid_film: true,
            max_iterations: 20,
            tolerance: 0.2,
            relative_tolerance: 0.0,
            relaxation: 0.7,
            anderson_depth: 4,
        }
    }
}

impl ThermalSettings {
    /// Checks the coupling settings and the solids; names the offending field.
    pub fn validate(&self) -> Result<()> {
        if !(self.relaxation > 0.0 && self.relaxation <= 1.0) {
            return Err(CimtError::invalid(
                "thermal.relaxation",
                self.relaxation,
                "accepted range (0, 1]",
            ));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(CimtError::invalid(
                "thermal.tolerance",
                self.tolerance,
                "must be > 0 K",
            ));
        }
        if !(0.0..=0.1).contains(&self.relative_tolerance) {
            return Err(CimtError::invalid(
                "thermal.relative_tolerance",
                self.relative_tolerance,
                "accepted range [0, 0.1]",
            ));
        }
        if self.max_iterations == 0 {
            return Err(CimtError::invalid(
                "thermal.max_iterations",
                self.max_iterations,
                "must be >= 1",
            ));
        }
        if self.anderson_depth > 10 {
            return Err(CimtError::invalid(
                "thermal.anderson_depth",
                self.anderson_depth,
                "accepted range 0..=10",
            ));
        }
        self.solid1.validate("thermal.solid1")?;
        self.solid2.validate("thermal.solid2")
    }

    /// The coupling's tolerance for an iterate whose frictional heat implies the rise
    /// `target` (K per node): `tolerance`, or `relative_tolerance` times the largest
    /// `|target|` when that is larger, K.
    pub fn tolerance_for(&self, target: &[f64]) -> f64 {
        let largest = target.iter().fold(0.0, |a: f64, v| a.max(v.abs()));
        self.tolerance.max(self.relative_tolerance * largest)
    }
}

/// A thermally coupled line-contact solution.
#[derive(Debug, Clone, PartialEq)]
pub struct ThermalLineSolution {
    /// The last EHL solution (with the temperature field below in its viscosity).
    pub line: LineSolution,
    /// Surface flash temperature rise above the bulk temperature, K, per node.
    pub surface_temperature_rise: Vec<f64>,
    /// Temperature rise used in the viscosity (surface plus mid-film rise), K, per node.
    pub film_temperature_rise: Vec<f64>,
    /// Maximum surface (contact) temperature, bulk plus flash, K.
    pub max_contact_temperature: f64,
    /// Coupling iterations performed (one EHL solve each).
    pub iterations: usize,
    /// Fixed-point residual of the last iteration, K: the max difference between the rise the
    /// last solve used and the rise its frictional heat implies (the coupling tolerance).
    pub last_change: f64,
    /// The tolerance the last residual was held to, K (the absolute tolerance, or the
    /// relative one times the largest implied rise when that is larger).
    pub tolerance: f64,
    /// True when the coupling met its tolerance and the last EHL solve converged.
    pub converged: bool,
}

/// Frictional heat flux per node, W/m^2: `|tau u_s|` of the film shear plus
/// `w mu_b p |u_s|` of the asperity contact (`w` the cell's contact weight).
pub fn frictional_heat_flux(sol: &LineSolution, u_s: f64, mu_boundary: f64) -> Vec<f64> {
    (0..sol.x.len())
        .map(|i| {
            let w = sol.contact_weight.get(i).copied().unwrap_or(0.0);
            w * mu_boundary * sol.pressure[i] * u_s.abs() + (sol.shear_stress[i] * u_s).abs()
        })
        .collect()
}

/// Solves the line contact with the flash temperature fed back into the viscosity and density:
/// EHL solve → frictional heat → flash temperature (Blok) → temperature field → EHL solve
/// (warm-started), [`couple_temperature`], until the temperature rise a solve used and the rise
/// its heat implies differ by less than `thermal.tolerance` K.
pub fn solve_thermal_line(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    thermal: &ThermalSettings,
) -> Result<ThermalLineSolution> {
    // The FFT operator: the Newton–Krylov line solver applies the kernel once per product.
    let mut d = FftLineDeformation::hertzian(settings.nodes, settings.dx())?;
    solve_thermal_line_with(problem, settings, thermal, &mut d, None)
}

/// [`solve_thermal_line`] with a given deformation operator on `settings.nodes` nodes
/// (Hertzian units, e.g. [`super::deformation::FftLineDeformation`]) and an optional warm
/// start for the first EHL solve (a solution of the same grid, e.g. the isothermal one).
pub fn solve_thermal_line_with<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    thermal: &ThermalSettings,
    deformation: &mut D,
    start: Option<&LineSolution>,
) -> Result<ThermalLineSolution> {
    thermal.validate()?;
    let c = &problem.contact;
    let u_s = c.sliding_speed();
    let n = settings.nodes;
    let mut prob = problem.clone();
    let initial = if prob.temperature_rise.is_empty() {
        vec![0.0; n]
    } else {
        prob.temperature_rise.clone()
    };
    let out = couple_temperature(
        thermal,
        initial,
        start.cloned(),
        |rise, warm, _| {
            prob.temperature_rise = rise.to_vec();
            line::solve(&prob, settings, deformation, warm)
        },
        |sol| {
            let dx = sol.x[1] - sol.x[0];
            let q = frictional_heat_flux(sol, u_s, c.lubricant.mu_boundary);
            let surface = flash_temperature(&q, dx, &thermal.solid1, c.u1, &thermal.solid2, c.u2)?;
            let target = film_temperature_target(
                thermal,
                &surface,
                &sol.shear_stress,
                &sol.film,
                |i| sol.in_contact[i],
                u_s,
                c.lubricant.conductivity,
            );
            Ok((surface, target))
        },
        |sol| {
            if sol.converged() {
                SolveQuality::Exact
            } else {
                SolveQuality::Failed
            }
        },
    )?;
    let max_rise = out.surface.iter().cloned().fold(0.0, f64::max);
    Ok(ThermalLineSolution {
        line: out.solution,
        max_contact_temperature: c.temperature + max_rise,
        surface_temperature_rise: out.surface,
        film_temperature_rise: out.rise,
        iterations: out.iterations,
        last_change: out.last_change,
        tolerance: out.tolerance,
        converged: out.converged,
    })
}

/// Fewest nodes of a level of the line model's thermal grid sequence (see
/// [`solve_thermal_line_cold`]).
pub const LINE_THERMAL_COARSEST_NODES: usize = 1024;

/// A cold thermal line solve of `problem` (no warm start) by grid sequencing: when `problem`
/// has no temperature rise and no squeeze term and `settings.grid_sequencing` is on, the
/// thermal problem is first solved on the next coarser grid (`(nodes - 1)/2 + 1` nodes over
/// the same domain, itself started the same way, down to [`LINE_THERMAL_COARSEST_NODES`]),
/// and its temperature rise and pressure, resampled linearly, start the fine coupling. A
/// textured problem is brought to its full amplitude by
/// [`super::transient::amplitude_ramp`] on the coarsest level only; where no coarser level
/// exists or its coupling fails, on this grid. Returns the solution and the ramp's amplitude
/// steps (`None` for a smooth problem). `deformation` is this grid's operator.
///
/// The amplitude ramp is the costly part of a cold textured solve and grows faster than the
/// grid; on the finer levels the coupling from the resampled start is cheap. Grids below
/// 2,048 nodes are solved on their own grid. Timings: docs/model.md §9.
pub fn solve_thermal_line_cold<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    thermal: &ThermalSettings,
    deformation: &mut D,
) -> Result<(ThermalLineSolution, Option<usize>)> {
    thermal.validate()?;
    let n = settings.nodes;
    let nc = (n - 1) / 2 + 1;
    let cold = problem.temperature_rise.is_empty() && problem.squeeze.is_none();
    if cold && settings.grid_sequencing && nc >= LINE_THERMAL_COARSEST_NODES {
        let coarse_settings = LineSolverSettings {
            nodes: nc,
            ..settings.clone()
        };
        let coarse_problem = LineProblem {
            texture: line::resample(&problem.texture, nc),
            ..problem.clone()
        };
        let mut dc = FftLineDeformation::hertzian(nc, coarse_settings.dx())?;
        let (t, ramp_steps) =
            solve_thermal_line_cold(&coarse_problem, &coarse_settings, thermal, &mut dc)?;
        if t.converged {
            let fine = LineProblem {
                temperature_rise: line::resample(&t.film_temperature_rise, n),
                ..problem.clone()
            };
            // Only the pressure and H0 of a warm start are read (the other fields coarse).
            let warm = LineSolution {
                pressure: line::resample(&t.line.pressure, n),
                ..t.line
            };
            let t = solve_thermal_line_with(&fine, settings, thermal, deformation, Some(&warm))?;
            return Ok((t, ramp_steps));
        }
    }
    let textured = problem.texture.iter().any(|&d| d != 0.0);
    let (start, ramp_steps) = if textured {
        let (sol, steps) = super::transient::amplitude_ramp(problem, settings, deformation)?;
        (sol.converged().then_some(sol), Some(steps))
    } else {
        (None, None)
    };
    let t = solve_thermal_line_with(problem, settings, thermal, deformation, start.as_ref())?;
    Ok((t, ramp_steps))
}

/// The temperature rise the viscosity sees, K per node: the surface flash rise plus, when
/// `thermal.mid_film`, the mid-film shear-heating rise of the film cells (not of the cells
/// `in_contact`).
pub fn film_temperature_target(
    thermal: &ThermalSettings,
    surface: &[f64],
    shear_stress: &[f64],
    film: &[f64],
    in_contact: impl Fn(usize) -> bool,
    u_s: f64,
    k_oil: f64,
) -> Vec<f64> {
    (0..surface.len())
        .map(|i| {
            let mid = if thermal.mid_film && !in_contact(i) {
                mid_film_temperature_rise(shear_stress[i], u_s, film[i], k_oil)
            } else {
                0.0
            };
            surface[i] + mid
        })
        .collect()
}

/// How one EHL solve inside [`couple_temperature`] ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolveQuality {
    /// The solve missed its own tolerance (for example its Newton limit): the heat it implies
    /// is not an evaluation of the temperature map, so the iterate is never kept as the best
    /// one and the coupling steps back from the best iterate instead.
    Failed,
    /// The solve met a loose tolerance: it steers the temperature but cannot end the coupling.
    Inexact,
    /// The solve met its final tolerance.
    Exact,
}

/// The outcome of [`couple_temperature`].
#[derive(Debug, Clone)]
pub struct Coupled<S> {
    /// The last solution (solved with `rise`).
    pub solution: S,
    /// Surface flash temperature rise of the last heat evaluation, K per node.
    pub surface: Vec<f64>,
    /// The temperature rise the last solution was solved with, K per node.
    pub rise: Vec<f64>,
    /// Coupling iterations (one EHL solve each).
    pub iterations: usize,
    /// Fixed-point residual `max |target - rise|` of the last solution, K.
    pub last_change: f64,
    /// The tolerance the last residual was held to, K ([`ThermalSettings::tolerance_for`] of
    /// the last implied rise).
    pub tolerance: f64,
    /// The residual met the tolerance ([`ThermalSettings::tolerance_for`]) and the last solve
    /// was [`SolveQuality::Exact`].
    pub converged: bool,
    /// The residual `max |target - rise|` of every iteration, K.
    pub history: Vec<f64>,
}

/// Growth of the residual max-norm over the best one so far beyond which the last
/// accelerated step counts as a failure: the safeguard then restarts from the best iterate
/// with a damped step and halves the mixing. Anderson steps are not monotone in the max-norm;
/// a factor 2 lets the secant steps through and stops a divergence within one step.
pub const RESIDUAL_GROWTH_LIMIT: f64 = 2.0;

/// The best iterate of [`couple_temperature`] so far: its residual max-norm, iterate,
/// residual and solution.
struct Best<S> {
    norm: f64,
    rise: Vec<f64>,
    residual: Vec<f64>,
    solution: S,
}

/// The flash-temperature fixed point shared by the line and area models: solve with the
/// current rise (`solve(rise, warm, last_residual)`, the last iteration's residual in K,
/// infinite before the first, so a solve may be looser far from the fixed point), evaluate the surface rise and the film rise it implies
/// (`heat(solution) -> (surface, target)`), and update the rise until the fixed-point
/// residual `max |target - rise|` is below `thermal.tolerance` K (or the relative
/// tolerance of [`ThermalSettings::tolerance_for`]) and the solve was
/// [`SolveQuality::Exact`] (`quality(solution)`).
///
/// The update is Anderson acceleration of depth `thermal.anderson_depth` (Walker & Ni 2011,
/// see [`anderson`]) with mixing `thermal.relaxation`; depth 0 is the damped iteration
/// `rise + relaxation (target - rise)`. Safeguard: when the residual grows beyond
/// [`RESIDUAL_GROWTH_LIMIT`] times the best one, or the solve [`SolveQuality::Failed`], the
/// history is dropped, the mixing halved (down to 1/16 of the setting; it doubles back after
/// each decreasing step) and the next iterate is a damped step from the best iterate, solved
/// from the best iterate's solution. A failed solve is never the best iterate. After a restart
/// at the floor mixing another one would repeat it exactly: a grown iterate then becomes the
/// new base (the coupling goes on from it), and a failed one ends the coupling unconverged. Rises never go below `min(0, target)`. The returned solution is the one solved
/// with the returned `rise` (no extra solve).
///
/// The map is smooth (no noise floor from the EHL solve tolerance down to 1e-6 K on a line
/// contact, 1e-4 K on the strip) but strongly nonlinear from a cold start (cold oil: a first
/// target of 500-2,000 K) and oscillating (an undamped 2-cycle). The former damping alone, with
/// its relaxation halved at every growth of the max-norm change and never restored and the
/// tolerance checked on the relaxed step, stalled: the 256 x 32 dimpled strip at position B
/// ended at a 35 K residual after 60 iterations (reported as a 0.66 K change); accelerated it
/// converges in 15. Before failed solves were excluded, one position of a dimpled gear strip
/// (both flanks, 256 x 32) kept a Newton-limited solve's 158 K as its best, restarted from it
/// 57 times at the floor mixing with the same 361 K result, and failed the coupled run.
pub fn couple_temperature<S: Clone>(
    thermal: &ThermalSettings,
    mut rise: Vec<f64>,
    start: Option<S>,
    mut solve: impl FnMut(&[f64], Option<&S>, f64) -> Result<S>,
    mut heat: impl FnMut(&S) -> Result<(Vec<f64>, Vec<f64>)>,
    quality: impl Fn(&S) -> SolveQuality,
) -> Result<Coupled<S>> {
    thermal.validate()?;
    let mut warm = start;
    let mut iterations = 0;
    let mut history = Vec::new();
    let mut accel = anderson::Anderson::new(thermal.anderson_depth);
    let floor = thermal.relaxation / 16.0;
    let mut beta = thermal.relaxation;
    let mut best: Option<Best<S>> = None;
    let mut last_residual = f64::INFINITY;
    // The current iterate is a restart from the best one at the floor mixing: another restart
    // would repeat it exactly.
    let mut floor_restart = false;
    loop {
        let sol = solve(&rise, warm.as_ref(), last_residual)?;
        iterations += 1;
        let (surface, target) = heat(&sol)?;
        let f: Vec<f64> = target.iter().zip(&rise).map(|(g, t)| g - t).collect();
        let r = f.iter().fold(0.0, |a: f64, v| a.max(v.abs()));
        history.push(r);
        last_residual = r;
        let q = quality(&sol);
        let tolerance = thermal.tolerance_for(&target);
        let ok = r < tolerance && q == SolveQuality::Exact;
        let failed = q == SolveQuality::Failed;
        let setback = best
            .as_ref()
            .is_some_and(|b| failed || r > RESIDUAL_GROWTH_LIMIT * b.norm);
        let stuck = setback && failed && floor_restart;
        if ok || stuck || iterations >= thermal.max_iterations || !r.is_finite() {
            return Ok(Coupled {
                solution: sol,
                surface,
                rise,
                iterations,
                last_change: r,
                tolerance,
                converged: ok,
                history,
            });
        }
        let next = match best.as_ref() {
            Some(b) if setback && !floor_restart => {
                beta = (0.5 * beta).max(floor);
                floor_restart = beta <= floor;
                accel.restart(Some((&b.rise, &b.residual)));
                warm = Some(b.solution.clone());
                b.rise
                    .iter()
                    .zip(&b.residual)
                    .map(|(x, f)| x + beta * f)
                    .collect()
            }
            _ => {
                floor_restart = false;
                if setback {
                    // A grown iterate after a restart at the floor mixing becomes the base.
                    accel.restart(None);
                    best = None;
                } else if best.as_ref().is_some_and(|b| r < b.norm) {
                    beta = (2.0 * beta).min(thermal.relaxation);
                }
                let step = accel.step(&rise, &f, beta);
                if !failed && best.as_ref().is_none_or(|b| r < b.norm) {
                    best = Some(Best {
                        norm: r,
                        rise,
                        residual: f,
                        solution: sol.clone(),
                    });
                }
                warm = Some(sol);
                step
            }
        };
        rise = next
            .into_iter()
            .zip(&target)
            .map(|(t, g)| t.max(g.min(0.0)))
            .collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The coupling on a synthetic map `target = map(rise)` (the "solution" is the rise
    /// itself) from a zero rise on `n` nodes: relaxation 0.7, tolerance 1e-6 K, 60 iterations.
    fn run_synthetic(
        n: usize,
        depth: usize,
        map: impl Fn(&[f64]) -> Vec<f64>,
    ) -> Coupled<Vec<f64>> {
        run_synthetic_with(n, depth, map, |_| SolveQuality::Exact)
    }

    /// [`run_synthetic`] with the quality of each "solve" given by `quality(rise)`.
    fn run_synthetic_with(
        n: usize,
        depth: usize,
        map: impl Fn(&[f64]) -> Vec<f64>,
        quality: impl Fn(&[f64]) -> SolveQuality,
    ) -> Coupled<Vec<f64>> {
        let ts = ThermalSettings {
            max_iterations: 60,
            tolerance: 1e-6,
            relaxation: 0.7,
            anderson_depth: depth,
            ..ThermalSettings::default()
        };
        couple_temperature(
            &ts,
            vec![0.0; n],
            None,
            |rise, _, _| Ok(rise.to_vec()),
            |x: &Vec<f64>| {
                let t = map(x);
                Ok((t.clone(), t))
            },
            |x: &Vec<f64>| quality(x),
        )
        .unwrap()
    }

    /// The linear map `target = 600 - 2 rise` (fixed point 200 K) whose "solve" fails above
    /// 300 K with a garbage heat `target = rise - 20` (a small 20 K residual, like a
    /// Newton-limited EHL solve). The first step (0.7 x 600 = 420 K) fails. Were the failed
    /// iterate kept as the best one, every valid iterate below 300 K (residual > 40 K) would
    /// count as a growth and restart from 420 K, creeping down by the halved mixing times
    /// 20 K per step, and 60 iterations would not reach 300 K. With failed solves excluded,
    /// the restart from 0 K lands at 210 K, and the Anderson secant of a linear map gives the
    /// fixed point at once: converged to 1e-6 K in at most 6 iterations (measured 4), at
    /// 200 K within 1e-5 K.
    #[test]
    fn a_failed_solve_is_never_the_base_of_the_temperature_iteration() {
        let out = run_synthetic_with(
            1,
            4,
            |x| {
                if x[0] > 300.0 {
                    vec![x[0] - 20.0]
                } else {
                    vec![600.0 - 2.0 * x[0]]
                }
            },
            |x| {
                if x[0] > 300.0 {
                    SolveQuality::Failed
                } else {
                    SolveQuality::Exact
                }
            },
        );
        eprintln!("{} iterations, history {:?}", out.iterations, out.history);
        assert!(out.converged, "{:?}", out.history);
        assert!(out.iterations <= 6, "{} iterations", out.iterations);
        assert!((out.rise[0] - 200.0).abs() < 1e-5, "{:?}", out.rise);
    }

    /// When every solve but the first fails, the restarts from the one valid iterate halve the
    /// mixing 0.7 down to its floor 0.7/16 (420, 210, 105, 52.5 and 26.25 K: 5 failed
    /// solves), and the coupling then ends unconverged after exactly 6 iterations instead of
    /// repeating the same failed solve to the iteration limit of 60.
    #[test]
    fn the_temperature_iteration_stops_when_restarts_cannot_change_the_iterate() {
        let out = run_synthetic_with(
            1,
            4,
            |x| vec![600.0 - 2.0 * x[0]],
            |x| {
                if x[0] > 0.0 {
                    SolveQuality::Failed
                } else {
                    SolveQuality::Exact
                }
            },
        );
        eprintln!("{} iterations, history {:?}", out.iterations, out.history);
        assert!(!out.converged);
        assert_eq!(out.iterations, 6, "{:?}", out.history);
        assert!((out.rise[0] - 26.25).abs() < 1e-9, "{:?}", out.rise);
    }

    /// The coupling on a synthetic linear map `target = A rise + b` (2 nodes, "solution" = the
    /// rise itself) with Jacobian eigenvalues -1.5 (the undamped iteration diverges in a
    /// 2-cycle) and 0.95 (slow creep): the damped iteration, relaxation 0.7, contracts those
    /// modes by -0.75 and 0.965 per step and misses 1e-6 K after 60 steps; Anderson depth 4
    /// meets it in a handful of steps (a 2-D linear map is exact after 2 differences) at the
    /// fixed point `(I - A)^-1 b`.
    #[test]
    fn anderson_converges_where_damping_stalls_on_a_linear_map() {
        // A = V diag(-1.5, 0.95) V^-1, V = [[1, 0.4], [0.3, 1]] (non-normal).
        let (v, lam) = ([[1.0, 0.4], [0.3, 1.0]], [-1.5, 0.95]);
        let det = v[0][0] * v[1][1] - v[0][1] * v[1][0];
        let vi = [
            [v[1][1] / det, -v[0][1] / det],
            [-v[1][0] / det, v[0][0] / det],
        ];
        let a: Vec<Vec<f64>> = (0..2)
            .map(|i| {
                (0..2)
                    .map(|j| (0..2).map(|k| v[i][k] * lam[k] * vi[k][j]).sum())
                    .collect()
            })
            .collect();
        let b = [40.0, 25.0];
        // Fixed point (I - A) x = b by Cramer's rule.
        let (m00, m01, m10, m11) = (1.0 - a[0][0], -a[0][1], -a[1][0], 1.0 - a[1][1]);
        let d = m00 * m11 - m01 * m10;
        let xs = [(b[0] * m11 - m01 * b[1]) / d, (m00 * b[1] - m10 * b[0]) / d];
        let run = |depth: usize| {
            run_synthetic(2, depth, |x| {
                (0..2)
                    .map(|i| a[i][0] * x[0] + a[i][1] * x[1] + b[i])
                    .collect()
            })
        };
        let damped = run(0);
        eprintln!(
            "damped: residual {:.3e} K after {} iterations",
            damped.last_change, damped.iterations
        );
        assert!(!damped.converged, "damped: {} K", damped.last_change);
        assert!(
            damped.last_change > 1e-3,
            "damped: {} K",
            damped.last_change
        );
        let fast = run(4);
        let err = (fast.rise[0] - xs[0])
            .abs()
            .max((fast.rise[1] - xs[1]).abs());
        eprintln!(
            "Anderson: {} iterations, error {err:.2e} K, residuals {:?}",
            fast.iterations, fast.history
        );
        assert!(fast.converged, "{:?}", fast.history);
        assert!(fast.iterations <= 8, "{} iterations", fast.iterations);
        assert!(err < 1e-5, "error {err:e} K at {:?} vs {xs:?}", fast.rise);
        assert_eq!(fast.history.len(), fast.iterations);
    }

    /// A nonlinear map shaped like the cold start of the coupling (the heat of cold oil:
    /// `target_i = a_i exp(-rise_i / 40 K)`, 600-2000 K at zero rise, slopes -2 to -3.5 at the
    /// fixed point, so the relaxation 0.7 step alone diverges in a 2-cycle on every node):
    /// the safeguard alone (depth 0) converges to 1e-6 K in 60 iterations (measured), with
    /// Anderson depth 4 in 37 (bound 40), to the per-node root found by Newton's method
    /// (measured error 9e-8 K, bound 1e-5 K).
    #[test]
    fn safeguard_converges_on_an_oscillating_nonlinear_map() {
        let amp: Vec<f64> = (0..16).map(|i| 600.0 + 100.0 * i as f64).collect();
        let g = |x: &[f64]| -> Vec<f64> {
            x.iter()
                .zip(&amp)
                .map(|(t, a)| a * (-t / 40.0).exp())
                .collect()
        };
        let reference: Vec<f64> = amp
            .iter()
            .map(|a| {
                let mut t: f64 = 50.0;
                for _ in 0..50 {
                    let e = a * (-t / 40.0).exp();
                    t -= (t - e) / (1.0 + e / 40.0);
                }
                t
            })
            .collect();
        let slopes: Vec<f64> = reference.iter().map(|t| -t / 40.0).collect();
        assert!(
            slopes.iter().all(|&s| 1.0 - 0.7 * (1.0 - s) < -1.0),
            "{slopes:?}"
        );
        let run = |depth: usize| run_synthetic(amp.len(), depth, |x| g(x));
        let mut counts = Vec::new();
        for depth in [0, 4] {
            let out = run(depth);
            counts.push(out.iterations);
            let err = out
                .rise
                .iter()
                .zip(&reference)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            eprintln!(
                "depth {depth}: {} iterations, error {err:.2e} K, converged {}",
                out.iterations, out.converged
            );
            if depth > 0 {
                assert!(out.converged, "{:?}", out.history);
                assert!(out.iterations <= 40, "{} iterations", out.iterations);
                assert!(err < 1e-5, "error {err:e} K");
            }
        }
        assert!(counts[1] < counts[0], "{counts:?}");
    }

    #[test]
    fn settings_out_of_range_are_named() {
        let bad = ThermalSettings {
            anderson_depth: 11,
            ..ThermalSettings::default()
        };
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("thermal.anderson_depth"), "{e}");
        let bad = ThermalSettings {
            relaxation: 0.0,
            ..ThermalSettings::default()
        };
        assert!(
            bad.validate()
                .unwrap_err()
                .to_string()
                .contains("thermal.relaxation")
        );
        assert!(ThermalSettings::default().validate().is_ok());
        for r in [-1e-3, 0.2, f64::NAN] {
            let bad = ThermalSettings {
                relative_tolerance: r,
                ..ThermalSettings::default()
            };
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.contains("thermal.relative_tolerance"), "{r}: {e}");
        }
    }

    /// The relative tolerance ends the coupling once the residual is below that fraction of
    /// the implied rise: the damped iteration (depth 0, relaxation 0.7) of the scalar map
    /// `target = 300 - 0.5 rise` (fixed point 200 K) multiplies the residual by -0.05 per
    /// step (300, -15, 0.75, -0.0375 K, ...). With the absolute tolerance 1e-6 K alone it
    /// takes 8 iterations; with a relative tolerance of 1e-3 it ends at the first residual
    /// below 1e-3 |target| (0.2 K: the fourth), its rise off the fixed point by the residual
    /// over 1.5 (the residual's slope).
    #[test]
    fn the_relative_tolerance_ends_the_coupling_at_its_fraction_of_the_rise() {
        let run = |relative_tolerance: f64| {
            let ts = ThermalSettings {
                max_iterations: 60,
                tolerance: 1e-6,
                relative_tolerance,
                relaxation: 0.7,
                anderson_depth: 0,
                ..ThermalSettings::default()
            };
            couple_temperature(
                &ts,
                vec![0.0],
                None,
                |rise, _, _| Ok(rise.to_vec()),
                |x: &Vec<f64>| {
                    let t = vec![300.0 - 0.5 * x[0]];
                    Ok((t.clone(), t))
                },
                |_| SolveQuality::Exact,
            )
            .unwrap()
        };
        let absolute = run(0.0);
        let relative = run(1e-3);
        assert!(absolute.converged && relative.converged);
        assert!(absolute.last_change < 1e-6, "{:?}", absolute.history);
        let target = 300.0 - 0.5 * relative.rise[0];
        assert!(
            relative.last_change < 1e-3 * target && relative.last_change > 1e-6,
            "{:?}",
            relative.history
        );
        // Ended at the first residual below the relative tolerance.
        let first = relative.history.iter().position(|r| *r < 0.2).unwrap();
        assert_eq!(relative.iterations, first + 1, "{:?}", relative.history);
        assert!(relative.iterations < absolute.iterations);
        let off = (relative.rise[0] - 200.0).abs();
        assert!(
            off <= relative.last_change / 1.5 * (1.0 + 1e-9),
            "{off} K off the fixed point, residual {}",
            relative.last_change
        );
        let ts = ThermalSettings {
            tolerance: 0.05,
            relative_tolerance: 5e-3,
            ..ThermalSettings::default()
        };
        assert_eq!(ts.tolerance_for(&[1.0, -2.0]), 0.05);
        assert!((ts.tolerance_for(&[30.0, -80.0]) - 0.4).abs() < 1e-12);
    }

    /// The FFT sum of the flash temperature against the direct O(N^2) sum: a rough heat flux
    /// (random, with a zero upstream part) and the half-space kernel of [`flash_temperature`],
    /// on grid sizes around the switch and of the paper case, to 1e-12 of the largest rise.
    #[test]
    fn flash_temperature_fft_sum_matches_the_direct_sum() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for n in [128usize, 129, 1000, 2304, 4097] {
            let q: Vec<f64> = (0..n)
                .map(|i| {
                    if i < n / 3 {
                        0.0
                    } else {
                        1e8 * rng.random::<f64>()
                    }
                })
                .collect();
            let dx = 1e-7;
            let w: Vec<f64> = (0..n)
                .map(|k| {
                    let k = k as f64;
                    2.0 * (((k + 0.5) * dx).sqrt() - (((k - 0.5) * dx).max(0.0)).sqrt())
                })
                .collect();
            let (fast, direct) = (
                causal_convolution_fft(&q, &w),
                causal_convolution_direct(&q, &w),
            );
            let top = direct.iter().fold(0.0f64, |a, &v| a.max(v.abs()));
            let err = fast
                .iter()
                .zip(&direct)
                .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
            assert!(top > 0.0 && err <= 1e-12 * top, "n = {n}: {err} of {top}");
        }
    }

    #[test]
    fn zero_heat_gives_zero_temperature() {
        let s = SolidThermal::default();
        let t = flash_temperature(&[0.0; 50], 1e-6, &s, 2.0, &s, 1.0).unwrap();
        assert!(t.iter().all(|&v| v == 0.0));
        assert!(flash_temperature(&[1.0], 1e-6, &s, 0.0, &s, 0.0).is_err());
    }
}
