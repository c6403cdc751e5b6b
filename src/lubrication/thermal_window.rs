//! The flash-temperature coupling of a moving-texture window (`docs/model.md`, §7 and §9):
//! the window is solved with a temperature rise held fixed in time, and the rise is updated
//! from the window-mean frictional heat until the rise a window used and the rise its mean
//! heat implies agree ([`couple_temperature`], the steady contact's fixed point).
//!
//! What is neglected: the fluctuation of the temperature within the window. The flash
//! temperature is linear in the heat flux, so the flash rise of the window-mean heat is the
//! window mean of the instantaneous flash rises; the viscosity and density then see that mean,
//! not the instantaneous field (the surface temperature of a texture pass follows its heat with
//! a delay of the order of the contact transit, comparable to the pass itself, so neither the
//! mean nor the instantaneous field is exact). The mid-film rise is the window mean of the
//! instantaneous mid-film rises. `max_contact_temperature` is the bulk plus the largest
//! window-mean surface rise: a flash temperature peak of a single texture pass above it is not
//! resolved.

use super::deformation::LineDeformation;
use super::line::{LineContact, LineSolution, LineSolverSettings};
use super::thermal::{
    SolveQuality, ThermalSettings, couple_temperature, film_temperature_target, flash_temperature,
    frictional_heat_flux,
};
use super::transient::{
    MovingTexture, WindowResult, WindowSettings, WindowStart, solve_window_from,
};
use crate::error::Result;

/// Smallest bound (K, at any node) on the change of the temperature rise from the rise of a
/// kept march state for which a window resumed from that state ([`WindowStart::resume`]) is
/// an answer of the coupling (see [`resume_rise_limit`]).
pub const RESUME_RISE_CHANGE: f64 = 0.5;

/// The bound of [`resume_rise_limit`] in coupling tolerances.
pub const RESUME_TOLERANCES: f64 = 10.0;

/// Residual of the previous thermal window, in coupling tolerances (the one of its implied
/// rise, [`ThermalSettings::tolerance_for`]), below which a window resumes only a state
/// within [`resume_rise_limit`] of its rise.
pub const NEAR_FIXED_POINT: f64 = 10.0;

/// Largest change of the temperature rise (K, at any node) from the rise of a kept march
/// state for which a window resumed from that state is an answer of a coupling of tolerance
/// `tolerance` K: `max(`[`RESUME_RISE_CHANGE`]`, `[`RESUME_TOLERANCES`]` tolerance)`. A
/// re-warm-up of half the warm-up keeps about 4 % of a stale state's difference to the
/// central film and 1.6 % to mu (`tests/suite/lubrication_transient.rs`), so such a window
/// is within 0.4 tolerances' worth of rise of a full march (at the 0.05 K tolerance, a few
/// hundredths of a kelvin), below the residual the coupling itself accepts. The bound is in
/// tolerances because the moving window's tolerance is relative (0.5 % of the largest rise,
/// [`window_thermal_settings`]): a fixed 0.5 K there, a seventh of the tolerance of a 76 K
/// rise, made the last windows near the fixed point march their whole warm-up for a
/// difference the re-warm-up forgets. Far from the fixed point any kept state is resumed
/// (those windows only steer the iteration); near it (the previous window's residual below
/// [`NEAR_FIXED_POINT`] tolerances) only a state within this bound, else the window marches
/// its whole warm-up and its state is kept instead; and a window resumed from a farther
/// state is never accepted as the converged one.
pub fn resume_rise_limit(tolerance: f64) -> f64 {
    RESUME_RISE_CHANGE.max(RESUME_TOLERANCES * tolerance)
}

/// Largest change (K, over the nodes) between two temperature rises `a` and `b` (an empty
/// rise is zero; a kept state's [`MarchState::temperature_rise`](super::transient::MarchState::temperature_rise) against a window's rise).
fn rise_change(a: &[f64], b: &[f64]) -> f64 {
    let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(0.0);
    (0..a.len().max(b.len()))
        .map(|i| (at(a, i) - at(b, i)).abs())
        .fold(0.0, f64::max)
}

/// The coupling settings of a moving window: `thermal` with a relative tolerance of at least
/// the window's doubling tolerance ([`WindowSettings::doubling_tolerance`]). The window means,
/// and so the mean heat and the rise it implies, are known to that relative accuracy (the
/// window is doubled until they change by less); a fixed point iterated below it moves the
/// answer by less than the window's own error. On the moving paper case (1,024 nodes, two
/// positions, window tolerance 0.5 %: 0.35-0.39 K on rises of 70-77 K instead of 0.05 K) the
/// last pass's couplings took 2 and 7 windows instead of 4 and 10, the run 108.6 s instead of
/// 168.7 s side by side, and the positions' window means of mu, C_m, the load share and the
/// flash temperature moved by at most 1e-3.
pub fn window_thermal_settings(
    thermal: &ThermalSettings,
    window: &WindowSettings,
) -> ThermalSettings {
    let window_accuracy = window.doubling_tolerance.unwrap_or(0.0).min(0.1);
    ThermalSettings {
        relative_tolerance: thermal.relative_tolerance.max(window_accuracy),
        ..thermal.clone()
    }
}

/// A thermally coupled moving-texture window.
#[derive(Debug, Clone)]
pub struct ThermalWindowSolution {
    /// The last window (solved with `film_temperature_rise`).
    pub window: WindowResult,
    /// Window-mean surface flash temperature rise above the bulk temperature, K, per node.
    pub surface_temperature_rise: Vec<f64>,
    /// The temperature rise the last window was solved with (surface plus mid-film), K.
    pub film_temperature_rise: Vec<f64>,
    /// Bulk temperature plus the largest window-mean surface rise, K.
    pub max_contact_temperature: f64,
    /// Coupling iterations (one window each).
    pub iterations: usize,
    /// Fixed-point residual of the last iteration, K.
    pub last_change: f64,
    /// The tolerance the last residual was held to, K (the absolute tolerance, or the
    /// relative one times the largest implied rise when that is larger).
    pub tolerance: f64,
    /// The coupling met its tolerance and every step of the last window converged.
    pub converged: bool,
}

/// One window and the mean heat it implies.
#[derive(Clone)]
struct Pass {
    window: WindowResult,
    surface: Vec<f64>,
    target: Vec<f64>,
    /// Marched from the steady start, or resumed from a state within
    /// [`RESUME_RISE_CHANGE`] of its rise: may be the coupling's answer.
    fresh: bool,
}

/// Solves the window of `textures` with the flash temperature fed back from the window-mean
/// frictional heat (module doc), starting from the rise `initial_rise` (K per node; empty:
/// zero) and warm-starting the first window's steady start from `warm` when given, to the
/// tolerances of [`window_thermal_settings`]. Later
/// windows warm-start from the previous window's steady start and, with
/// [`WindowSettings::rewarm`], resume its kept march state by the rule of
/// [`RESUME_RISE_CHANGE`].
#[allow(clippy::too_many_arguments)]
pub fn solve_thermal_window<D: LineDeformation>(
    contact: &LineContact,
    settings: &LineSolverSettings,
    thermal: &ThermalSettings,
    textures: &[MovingTexture],
    window: &WindowSettings,
    deformation: &mut D,
    initial_rise: &[f64],
    warm: Option<&LineSolution>,
) -> Result<ThermalWindowSolution> {
    let n = settings.nodes;
    let u_s = contact.sliding_speed();
    let k_oil = contact.lubricant.conductivity;
    let initial = if initial_rise.len() == n {
        initial_rise.to_vec()
    } else {
        vec![0.0; n]
    };
    let mut first_warm = warm.cloned();
    let thermal = &window_thermal_settings(thermal, window);
    let out = couple_temperature(
        thermal,
        initial,
        None::<Pass>,
        |rise, previous, last_residual| {
            let start_from = previous.map(|p| &p.window.initial).or(first_warm.as_ref());
            let tolerance = previous.map(|p| thermal.tolerance_for(&p.target));
            let near = tolerance.is_some_and(|t| last_residual < NEAR_FIXED_POINT * t);
            let limit = tolerance.map_or(RESUME_RISE_CHANGE, resume_rise_limit);
            let kept = previous.and_then(|p| p.window.resume_state.as_ref());
            let change = kept.map_or(f64::INFINITY, |m| rise_change(&m.temperature_rise, rise));
            let resume = kept.filter(|_| !near || change <= limit);
            let mut q_sum = vec![0.0; n];
            let mut mid_sum = vec![0.0; n];
            let zeros = vec![0.0; n];
            let mut dx = 0.0;
            let w = solve_window_from(
                contact,
                settings,
                textures,
                window,
                deformation,
                WindowStart {
                    temperature_rise: rise,
                    warm: start_from,
                    resume,
                    progress: None,
                },
                |sol| {
                    dx = sol.x[1] - sol.x[0];
                    let q = frictional_heat_flux(sol, u_s, contact.lubricant.mu_boundary);
                    let mid = film_temperature_target(
                        thermal,
                        &zeros,
                        &sol.shear_stress,
                        &sol.film,
                        |i| sol.in_contact[i],
                        u_s,
                        k_oil,
                    );
                    for i in 0..n {
                        q_sum[i] += q[i];
                        mid_sum[i] += mid[i];
                    }
                },
            )?;
            first_warm = None;
            let steps = w.steps.len().max(1) as f64;
            let (surface, target) = if w.steps.is_empty() {
                (zeros.clone(), zeros)
            } else {
                let q: Vec<f64> = q_sum.iter().map(|v| v / steps).collect();
                let surface = flash_temperature(
                    &q,
                    dx,
                    &thermal.solid1,
                    contact.u1,
                    &thermal.solid2,
                    contact.u2,
                )?;
                let target = surface
                    .iter()
                    .zip(&mid_sum)
                    .map(|(s, m)| s + m / steps)
                    .collect();
                (surface, target)
            };
            let fresh = !w.resumed || change <= limit;
            Ok(Pass {
                window: w,
                surface,
                target,
                fresh,
            })
        },
        |p| Ok((p.surface.clone(), p.target.clone())),
        // A window whose steps did not all converge still averages the heat of its steps: an
        // evaluation of the map, not a failure, but not a final one.
        |p| {
            if p.window.converged_all && p.fresh {
                SolveQuality::Exact
            } else {
                SolveQuality::Inexact
            }
        },
    )?;
    let max_rise = out.surface.iter().cloned().fold(0.0, f64::max);
    Ok(ThermalWindowSolution {
        window: out.solution.window,
        max_contact_temperature: contact.temperature + max_rise,
        surface_temperature_rise: out.surface,
        film_temperature_rise: out.rise,
        iterations: out.iterations,
        last_change: out.last_change,
        tolerance: out.tolerance,
        converged: out.converged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The change is the largest over the nodes; an empty rise counts as zero on either side.
    #[test]
    fn rise_change_is_the_largest_over_the_nodes() {
        let kept = [1.0, 2.0, 3.0];
        assert_eq!(rise_change(&kept, &[1.2, 2.0, 3.5]), 0.5);
        assert!((rise_change(&kept, &[1.0, 2.7, 3.0]) - 0.7).abs() < 1e-12);
        assert_eq!(rise_change(&kept, &[]), 3.0);
        assert_eq!(rise_change(&[], &[0.1, -0.4, 0.3]), 0.4);
    }

    /// The resume bound is 0.5 K down to the absolute 0.05 K tolerance of the gear contacts
    /// and ten tolerances above it: 3.8 K for the relative tolerance of a 76 K rise (0.5 %).
    #[test]
    fn the_resume_bound_is_ten_coupling_tolerances_and_at_least_half_a_kelvin() {
        assert_eq!(resume_rise_limit(0.01), 0.5);
        assert!((resume_rise_limit(0.05) - 0.5).abs() < 1e-15);
        let relative = ThermalSettings {
            tolerance: 0.05,
            relative_tolerance: 0.005,
            ..ThermalSettings::default()
        };
        let t = relative.tolerance_for(&[10.0, 76.0, 30.0]);
        assert!((t - 0.38).abs() < 1e-12, "tolerance {t}");
        assert!((resume_rise_limit(t) - 3.8).abs() < 1e-12);
    }
}
