//! The outputs of a converged (or stopped) area Newton state: SI fields, central and minimum
//! film, friction (film shear and boundary), damping C_m, rolling friction and counters.

use super::model::Model;
use super::newton::NewtonOut;
use super::{AreaGeometry, AreaProblem, AreaSolution, AreaSolver};
use crate::contact::Deformation;
use crate::lubrication::local_rheology::{contact_weight, film_shear_stress};

impl AreaSolver {
    /// The [`AreaSolution`] of the Newton state `out` (`evals0`: deformation evaluations
    /// before the solve).
    pub(super) fn outputs(
        &self,
        problem: &AreaProblem,
        out: NewtonOut,
        evals0: usize,
    ) -> AreaSolution {
        let g = self.g;
        let c = &problem.contact;
        let l = &c.lubricant;
        let settings = &self.settings;
        let m = Model::new(problem, settings, g);
        let n = g.n();
        let hs = g.h_scale();
        let (dx, dy) = (g.dx * g.b, g.dy * g.b);
        let da = dx * dy;
        // Per contact (point) or per unit length (strip).
        let per = match c.geometry {
            AreaGeometry::Point { .. } => 1.0,
            AreaGeometry::Strip { width, .. } => 1.0 / width,
        };
        // The complementarity solution has P >= 0 up to the round-off of inexact (GMRES)
        // steps at cavitated nodes (|P| ~ 1e-40): clip that noise.
        let pressure: Vec<f64> = out.p.iter().map(|v| v.max(0.0) * g.p_h).collect();
        let p_bar: Vec<f64> = out.p.iter().map(|v| v.max(0.0)).collect();
        let film_fraction: Vec<f64> = out.p.iter().map(|&v| m.state(v).1).collect();
        let film: Vec<f64> = out.h.iter().map(|v| v * hs).collect();
        let u_s = c.sliding_speed();
        let sign = if u_s == 0.0 { 0.0 } else { u_s.signum() };
        let weight: Vec<f64> = film
            .iter()
            .map(|&h| contact_weight(h, settings.contact_film))
            .collect();
        let (mut damping, mut boundary, mut film_shear, mut rolling, mut contact_load) =
            (0.0, 0.0, 0.0, 0.0, 0.0);
        let mut shear_stress = vec![0.0; n];
        for k in 0..n {
            let chi = weight[k];
            boundary += chi * l.mu_boundary * pressure[k] * da;
            contact_load += chi * pressure[k] * da;
            if chi < 1.0 {
                let eta = l.viscosity(pressure[k], m.rheology.temperature(k));
                let tau = film_shear_stress(l, settings.rheology, eta, u_s, film[k], pressure[k])
                    * sign
                    * (1.0 - chi)
                    // A ruptured (JFO) film shears over its fraction theta of the gap.
                    * film_fraction[k];
                shear_stress[k] = tau;
                film_shear += tau * da;
                if u_s != 0.0 {
                    damping += tau / u_s * da;
                } else {
                    damping += (1.0 - chi)
                        * film_fraction[k]
                        * m.rheology.eta_bar(k, p_bar[k], out.h[k])
                        * l.eta0
                        / film[k]
                        * da;
                }
            }
            let i = k % g.nx;
            let dpdx = if i == 0 {
                (pressure[k + 1] - pressure[k]) / dx
            } else if i == g.nx - 1 {
                (pressure[k] - pressure[k - 1]) / dx
            } else {
                (pressure[k + 1] - pressure[k - 1]) / (2.0 * dx)
            };
            rolling += 0.5 * film[k] * dpdx * da;
        }
        let load = pressure.iter().sum::<f64>() * da * per;
        let xc = -g.x0 / g.dx;
        let ic = (xc.floor() as usize).min(g.nx - 2);
        let t = xc - ic as f64;
        let at = |j: usize| film[j * g.nx + ic] * (1.0 - t) + film[j * g.nx + ic + 1] * t;
        let central_film = if g.periodic_y {
            (0..g.ny).map(at).sum::<f64>() / g.ny as f64
        } else {
            let yc = -g.y0 / g.dy;
            let jc = (yc.floor() as usize).min(g.ny - 2);
            let s = yc - jc as f64;
            at(jc) * (1.0 - s) + at(jc + 1) * s
        };
        let (kmin, &min_film) = film
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .unwrap_or((0, &0.0));
        let friction_force = (film_shear + boundary * sign) * per;
        let viscosity: Vec<f64> = (0..n)
            .map(|k| m.rheology.eta_bar(k, p_bar[k], out.h[k]) * l.eta0)
            .collect();
        let mass_per_area: Vec<f64> = (0..n)
            .map(|k| film_fraction[k] * l.density(pressure[k], m.rheology.temperature(k)) * film[k])
            .collect();
        AreaSolution {
            x: self.x(),
            y: self.y(),
            h0: out.h0 * hs,
            central_film,
            min_film,
            min_film_at: (g.x(kmin % g.nx) * g.b, g.y(kmin / g.nx) * g.b),
            peak_pressure: pressure.iter().fold(0.0f64, |a, &v| a.max(v)),
            load,
            load_error: (load - c.load).abs() / c.load,
            contact_load_ratio: if load > 0.0 {
                contact_load * per / load
            } else {
                0.0
            },
            friction_force,
            friction_coefficient: friction_force / c.load,
            damping: damping * per,
            sliding_friction: (damping * u_s + boundary * sign) * per,
            rolling_friction: rolling * per,
            hertz: (g.b, g.p_h),
            iterations: out.iterations,
            coarse_iterations: 0,
            krylov_iterations: out.krylov,
            factorizations: out.factorizations,
            preconditioner: self.preconditioner_in_use(),
            deformation_evaluations: self.deformation.evaluations() - evals0,
            update_norm: out.update,
            residual: out.residual,
            status: out.status,
            pressure,
            film,
            mass_per_area,
            film_fraction,
            cavitation: settings.cavitation,
            viscosity,
            shear_stress,
            contact_weight: weight,
        }
    }
}
