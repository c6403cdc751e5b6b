//! The discrete area model: the per-node state (pressure and film fraction of the unknown),
//! the film, and the Reynolds residual (central Poiseuille in x and y, upwind Couette and
//! squeeze in x) with the per-node rheology of [`crate::lubrication::local_rheology`], and
//! the positive row scaling of the complementarity rows.

use super::grid::Grid;
use super::{AreaProblem, AreaSolver, AreaSolverSettings, Cavitation};
use crate::lubrication::couette::{couette_row, couette_self_weight};
use crate::lubrication::local_rheology::{Local, LocalRheology};

/// State of one Newton iterate.
pub(super) struct Evaluation {
    /// Pressure P per node (the unknown itself under the Reynolds condition).
    pub(super) p: Vec<f64>,
    pub(super) h: Vec<f64>,
    /// Film fraction theta per node (1 everywhere under the Reynolds condition).
    pub(super) theta: Vec<f64>,
    pub(super) locals: Vec<Local>,
    /// Reynolds residual (scaled by dX) at unknown nodes, 0 elsewhere.
    pub(super) r: Vec<f64>,
}

/// Per-node model: rheology in Hertzian units, squeeze and texture.
pub(super) struct Model<'a> {
    pub(super) settings: &'a AreaSolverSettings,
    pub(super) g: Grid,
    /// Squeeze: (dX/dT, previous rho_bar H per node).
    pub(super) squeeze: Option<(f64, Vec<f64>)>,
    /// Texture in H units (empty = smooth).
    pub(super) texture: Vec<f64>,
    /// Temperature, viscosity, density and Poiseuille coefficient per node.
    pub(super) rheology: LocalRheology<'a>,
}

impl<'a> Model<'a> {
    pub(super) fn new(problem: &'a AreaProblem, settings: &'a AreaSolverSettings, g: Grid) -> Self {
        let squeeze = problem.squeeze.as_ref().map(|q| {
            let dt_bar = q.dt * problem.contact.entrainment_speed() / g.b;
            let scale = problem.contact.lubricant.rho0 * g.h_scale();
            (
                g.dx / dt_bar,
                q.previous_mass_per_area.iter().map(|v| v / scale).collect(),
            )
        });
        let texture = problem.texture.iter().map(|t| t / g.h_scale()).collect();
        let c = &problem.contact;
        let rheology = LocalRheology::new(
            &c.lubricant,
            settings.rheology,
            c.temperature,
            &problem.temperature_rise,
            c.sliding_speed(),
            g.p_h,
            g.h_scale(),
            g.lambda,
        );
        Model {
            settings,
            g,
            squeeze,
            texture,
            rheology,
        }
    }

    /// True for the mass-conserving (JFO) cavitation model.
    pub(super) fn mass_conserving(&self) -> bool {
        self.settings.cavitation == Cavitation::MassConserving
    }

    /// Pressure P and film fraction theta of the unknown `phi` at a node: the unknown itself
    /// and 1 under the Reynolds condition; `max(phi, 0)` and `1 + min(phi, 0)` under JFO.
    pub(super) fn state(&self, phi: f64) -> (f64, f64) {
        if self.mass_conserving() {
            (phi.max(0.0), (1.0 + phi.min(0.0)).max(0.0))
        } else {
            (phi, 1.0)
        }
    }
}

impl AreaSolver {
    pub(super) fn evaluate(&mut self, m: &Model, phi: &[f64], h0: f64) -> Evaluation {
        let g = m.g;
        let (p, theta): (Vec<f64>, Vec<f64>) = phi.iter().map(|&v| m.state(v)).unzip();
        let v = self.elastic(&p);
        let mut h = vec![0.0; g.n()];
        for j in 0..g.ny {
            for i in 0..g.nx {
                let k = j * g.nx + i;
                h[k] = h0 + g.geometry(i, j) + v[k] + m.texture.get(k).copied().unwrap_or(0.0);
            }
        }
        let locals: Vec<Local> = (0..g.n())
            .map(|k| m.rheology.local(k, p[k], h[k]))
            .collect();
        let mut r = vec![0.0; g.n()];
        let cy = g.dx / (g.dy * g.dy);
        for j in 0..g.ny {
            for i in 0..g.nx {
                if !g.is_unknown(i, j) {
                    continue;
                }
                let k = j * g.nx + i;
                let (kn, ks) = (g.j_shift(j, 1) * g.nx + i, g.j_shift(j, -1) * g.nx + i);
                let l = &locals;
                let exp = 0.5 * (l[k].eps + l[k + 1].eps);
                let exm = 0.5 * (l[k].eps + l[k - 1].eps);
                let eyp = 0.5 * (l[k].eps + l[kn].eps);
                let eym = 0.5 * (l[k].eps + l[ks].eps);
                let mass = |k: usize| theta[k] * l[k].rho * h[k];
                let upstream2 = if i >= 2 { mass(k - 2) } else { 0.0 };
                let mut couette = couette_row(
                    m.settings.couette,
                    i,
                    [upstream2, mass(k - 1), mass(k), mass(k + 1)],
                )
                .value;
                if let Some((ks_, old)) = m.squeeze.as_ref() {
                    couette += ks_ * (mass(k) - old[k]);
                }
                r[k] = (exp * (p[k + 1] - p[k]) - exm * (p[k] - p[k - 1])) / g.dx
                    + cy * (eyp * (p[kn] - p[k]) - eym * (p[k] - p[ks]))
                    - couette;
            }
        }
        Evaluation {
            p,
            h,
            theta,
            locals,
            r,
        }
    }

    /// The positive row scaling `d` (see the line solver's `diagonal`).
    pub(super) fn diagonal(&self, m: &Model, ev: &Evaluation) -> Vec<f64> {
        let g = m.g;
        let k0 = self.window[self.window.len() / 2].abs();
        let cy = g.dx / (g.dy * g.dy);
        let l = &ev.locals;
        let k_sq = m.squeeze.as_ref().map_or(0.0, |q| q.0);
        (0..g.n())
            .map(|k| {
                let (i, j) = (k % g.nx, k / g.nx);
                if !g.is_unknown(i, j) {
                    return 1.0;
                }
                let (kn, ks) = (g.j_shift(j, 1) * g.nx + i, g.j_shift(j, -1) * g.nx + i);
                let ex = 0.5 * (2.0 * l[k].eps + l[k + 1].eps + l[k - 1].eps);
                let ey = 0.5 * (2.0 * l[k].eps + l[kn].eps + l[ks].eps);
                let mut v = ex / g.dx + cy * ey + l[k].rho * k0 + (l[k].drho * ev.h[k]).abs();
                if m.mass_conserving() {
                    // The film-fraction column of a cavitated node (the same scale in both
                    // states, so the scaled residual stays continuous across the switch).
                    v += (couette_self_weight(m.settings.couette, i) + k_sq)
                        * l[k].rho
                        * ev.h[k].max(0.0);
                }
                v.max(1e-300)
            })
            .collect()
    }
}
