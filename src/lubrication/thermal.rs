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
//! with under-relaxation, each EHL solve warm-started from the previous one).
//!
//! Discretization: `q` piecewise constant on the cells `[x_j - dx/2, x_j + dx/2]`; the kernel is
//! integrated exactly per cell, `∫ ds/sqrt(x - s) = 2 [sqrt(x - s_lo) - sqrt(x - s_hi)]`
//! (with negative arguments taken as 0).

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
    Ok((0..n)
        .map(|i| c * (0..=i).map(|j| q[j] * w[i - j]).sum::<f64>())
        .collect())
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
    /// Maximum coupling iterations (default 20).
    pub max_iterations: usize,
    /// Convergence: max change of the temperature rise between iterations, K (default 0.2).
    pub tolerance: f64,
    /// Under-relaxation of the temperature update, in (0, 1] (default 0.7); halved each time
    /// the change between iterations grows, down to 1/16 of this value.
    pub relaxation: f64,
}

impl Default for ThermalSettings {
    fn default() -> Self {
        ThermalSettings {
            solid1: SolidThermal::default(),
            solid2: SolidThermal::default(),
            mid_film: true,
            max_iterations: 20,
            tolerance: 0.2,
            relaxation: 0.7,
        }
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
    /// Coupling iterations performed.
    pub iterations: usize,
    /// Max change of the temperature rise in the last iteration, K.
    pub last_change: f64,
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
/// (warm-started), until the temperature changes by less than `thermal.tolerance`.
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
    if !(thermal.relaxation > 0.0 && thermal.relaxation <= 1.0) {
        return Err(CimtError::invalid(
            "thermal.relaxation",
            thermal.relaxation,
            "must lie in (0, 1]",
        ));
    }
    if !(thermal.tolerance.is_finite() && thermal.tolerance > 0.0) {
        return Err(CimtError::invalid(
            "thermal.tolerance",
            thermal.tolerance,
            "must be > 0 K",
        ));
    }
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
        |rise, warm| {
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
        |sol| sol.converged(),
    )?;
    let max_rise = out.surface.iter().cloned().fold(0.0, f64::max);
    Ok(ThermalLineSolution {
        line: out.solution,
        max_contact_temperature: c.temperature + max_rise,
        surface_temperature_rise: out.surface,
        film_temperature_rise: out.rise,
        iterations: out.iterations,
        last_change: out.last_change,
        converged: out.converged,
    })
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

/// The outcome of [`couple_temperature`].
#[derive(Debug, Clone)]
pub struct Coupled<S> {
    /// The last solution (solved with `rise`).
    pub solution: S,
    /// Surface flash temperature rise of the last heat evaluation, K per node.
    pub surface: Vec<f64>,
    /// The temperature rise the last solution was solved with, K per node.
    pub rise: Vec<f64>,
    /// Coupling iterations.
    pub iterations: usize,
    /// Max change of the rise in the last iteration, K.
    pub last_change: f64,
    /// The change met `thermal.tolerance` and the last solve converged.
    pub converged: bool,
}

/// The flash-temperature fixed point shared by the line and area models: solve with the
/// current rise (`solve(rise, warm)`), evaluate the surface rise and the film rise it implies
/// (`heat(solution) -> (surface, target)`), move the rise towards the target by the
/// under-relaxation (halved whenever the change grows, down to 1/16 of the setting: the
/// oscillation of sliding-dominated contacts), until it changes by less than
/// `thermal.tolerance`; then a final solve with the final rise.
pub fn couple_temperature<S>(
    thermal: &ThermalSettings,
    mut rise: Vec<f64>,
    start: Option<S>,
    mut solve: impl FnMut(&[f64], Option<&S>) -> Result<S>,
    mut heat: impl FnMut(&S) -> Result<(Vec<f64>, Vec<f64>)>,
    converged: impl Fn(&S) -> bool,
) -> Result<Coupled<S>> {
    let mut warm = start;
    let mut iterations = 0;
    let mut last_change: f64;
    let mut surface;
    let mut relaxation = thermal.relaxation;
    let mut previous_change = f64::INFINITY;
    loop {
        let sol = solve(&rise, warm.as_ref())?;
        iterations += 1;
        let (s, target) = heat(&sol)?;
        surface = s;
        let change: f64 = rise
            .iter()
            .zip(&target)
            .fold(0.0, |a, (t, new)| a.max((new - t).abs()));
        if change > previous_change {
            relaxation = (0.5 * relaxation).max(thermal.relaxation / 16.0);
        }
        previous_change = change;
        last_change = 0.0;
        for (t, new) in rise.iter_mut().zip(&target) {
            let next = *t + relaxation * (new - *t);
            last_change = last_change.max((next - *t).abs());
            *t = next;
        }
        let done = last_change < thermal.tolerance && converged(&sol);
        warm = Some(sol);
        if done || iterations >= thermal.max_iterations {
            break;
        }
    }
    let solution = solve(&rise, warm.as_ref())?;
    let ok = last_change < thermal.tolerance && converged(&solution);
    Ok(Coupled {
        solution,
        surface,
        rise,
        iterations,
        last_change,
        converged: ok,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_heat_gives_zero_temperature() {
        let s = SolidThermal::default();
        let t = flash_temperature(&[0.0; 50], 1e-6, &s, 2.0, &s, 1.0).unwrap();
        assert!(t.iter().all(|&v| v == 0.0));
        assert!(flash_temperature(&[1.0], 1e-6, &s, 0.0, &s, 0.0).is_err());
    }
}
