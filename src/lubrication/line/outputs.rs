//! The outputs of a converged (or stopped) Newton state: SI fields, central and minimum film,
//! friction (film shear and boundary), damping C_m, rolling friction and the work counters.

use super::model::{Model, Scales, grid};
use super::newton::NewtonOut;
use super::sequencing::Totals;
use super::{LineProblem, LineSolution, LineSolverSettings};
use crate::lubrication::deformation::LineDeformation;
use crate::lubrication::local_rheology::{contact_weight, film_shear_stress};

/// The [`LineSolution`] of the Newton state `out` with the work counters `totals`.
pub(super) fn outputs<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    s: &Scales,
    def: &D,
    out: NewtonOut,
    totals: &Totals,
) -> LineSolution {
    let c = &problem.contact;
    let l = &c.lubricant;
    let m = Model::new(problem, settings, *s);
    let n = settings.nodes;
    let hs = s.h_scale();
    let x: Vec<f64> = grid(settings).iter().map(|v| v * s.b).collect();
    let dx = settings.dx() * s.b;
    let pressure: Vec<f64> = out.p.iter().map(|v| v * s.p_h).collect();
    let film: Vec<f64> = out.h.iter().map(|v| v * hs).collect();
    let u_s = c.sliding_speed();
    // Asperity-contact weight of each cell, continuous in the film (the coupled loop of
    // Fig. 3 could not converge on a jumping map): see `contact_weight`.
    let weight: Vec<f64> = film
        .iter()
        .map(|&h| contact_weight(h, settings.contact_film))
        .collect();
    let in_contact: Vec<bool> = weight.iter().map(|&w| w >= 0.5).collect();
    let mut viscosity = Vec::with_capacity(n);
    let mut shear = Vec::with_capacity(n);
    let (mut damping, mut boundary, mut film_shear, mut rolling, mut contact_load) =
        (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..n {
        let eta_e = m.rheology.eta_bar(i, out.p[i], out.h[i]) * l.eta0;
        viscosity.push(eta_e);
        let chi = weight[i];
        boundary += chi * l.mu_boundary * pressure[i] * dx;
        contact_load += chi * pressure[i] * dx;
        if chi >= 1.0 {
            shear.push(0.0);
        } else {
            let eta = l.viscosity(pressure[i], m.rheology.temperature(i));
            let tau = film_shear_stress(l, settings.rheology, eta, u_s, film[i], pressure[i]);
            let tau = tau * u_s.signum() * if u_s == 0.0 { 0.0 } else { 1.0 };
            let tau = (1.0 - chi) * tau;
            shear.push(tau);
            film_shear += tau * dx;
            // C_m: eta#/h with the eta# consistent with the shear actually carried.
            if u_s != 0.0 {
                damping += tau / u_s * dx;
            } else {
                damping += (1.0 - chi) * eta_e / film[i] * dx;
            }
        }
        let dpdx = if i == 0 {
            (pressure[1] - pressure[0]) / dx
        } else if i == n - 1 {
            (pressure[n - 1] - pressure[n - 2]) / dx
        } else {
            (pressure[i + 1] - pressure[i - 1]) / (2.0 * dx)
        };
        rolling += 0.5 * film[i] * dpdx * dx;
    }
    let boundary_signed = boundary * u_s.signum() * if u_s == 0.0 { 0.0 } else { 1.0 };
    let load: f64 = pressure.iter().sum::<f64>() * dx;
    let xc = -settings.x_start / settings.dx();
    let ic = (xc.floor() as usize).min(n - 2);
    let t = xc - ic as f64;
    let central_film = film[ic] * (1.0 - t) + film[ic + 1] * t;
    let (imin, &min_film) = film
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .unwrap_or((0, &0.0));
    let peak_pressure = pressure.iter().fold(0.0f64, |a, &v| a.max(v));
    let friction_force = film_shear + boundary_signed;
    let mass_per_area: Vec<f64> = (0..n)
        .map(|i| l.density(pressure[i], m.rheology.temperature(i)) * film[i])
        .collect();
    LineSolution {
        min_film_x: x[imin],
        x,
        h0: out.h0 * hs,
        central_film,
        min_film,
        peak_pressure,
        load,
        contact_load_ratio: if load > 0.0 { contact_load / load } else { 0.0 },
        friction_force,
        friction_coefficient: friction_force / c.load_per_length,
        damping,
        sliding_friction: damping * u_s + boundary_signed,
        rolling_friction: rolling,
        hertz: s.hertz,
        iterations: totals.iterations,
        deformation_evaluations: def.evaluations() + totals.extra_evals,
        linear_iterations: totals.linear_iterations,
        dense_steps: totals.dense_steps,
        wide_band_steps: totals.wide_band_steps,
        update_norm: out.update,
        residual: out.residual,
        load_error: (load - c.load_per_length).abs() / c.load_per_length,
        status: out.status,
        pressure,
        film,
        mass_per_area,
        viscosity,
        shear_stress: shear,
        in_contact,
        contact_weight: weight,
    }
}
