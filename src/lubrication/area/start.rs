//! The starts of an area solve: grid sequencing (a cold start solved on the next coarser grid
//! and interpolated), the Hertzian start with the film-formula H0, and the JFO unknowns
//! transported by Couette flow from a Reynolds-condition solution.

use super::grid::resample_field;
use super::model::Model;
use super::newton::NewtonOut;
use super::{
    AreaContact, AreaProblem, AreaSolution, AreaSolver, AreaSolverSettings, AreaSqueeze, COARSEST,
    Cavitation,
};
use crate::error::Result;
use crate::lubrication::film_formulas::{hamrock_dowson_point_central, moes_line_central};
use crate::lubrication::line::LineContact;

/// Residual target of a coarse-start grid of the grid sequencing.
pub(super) const COARSE_START_RESIDUAL: f64 = 1e-6;
/// Error tolerance (of P, units of p_H) of a coarse-start grid: far below the O(h^2)
/// difference between the levels (the first finer Newton update is 1e-2..1e-1).
pub(super) const COARSE_START_TOLERANCE: f64 = 1e-4;

impl AreaSolver {
    /// Grid sequencing: a cold start is solved on the grid with every other node in x (and in
    /// a non-periodic y; half the rows of a periodic y), down to [`COARSEST`] nodes, and
    /// interpolated bilinearly; `None` when the grid cannot be coarsened or the coarse solve
    /// failed.
    pub(super) fn coarse_start(
        &mut self,
        problem: &AreaProblem,
    ) -> Result<Option<(Vec<f64>, f64)>> {
        self.coarse_iterations = 0;
        let g = self.g;
        let Some((nxc, nyc)) = self.coarser_shape() else {
            return Ok(None);
        };
        if self.coarse.is_none() {
            let settings = AreaSolverSettings {
                nx: nxc,
                ny: nyc,
                tolerance: self.settings.tolerance.max(COARSE_START_TOLERANCE),
                // The sequencing runs under the Reynolds condition; a JFO solve switches on
                // its own grid (see `solve`).
                cavitation: Cavitation::Reynolds,
                ..self.settings.clone()
            };
            let mut coarse = AreaSolver::new(&problem.contact, &settings)?;
            coarse.residual_target = COARSE_START_RESIDUAL;
            self.coarse = Some(Box::new(coarse));
        }
        let Some(coarse) = self.coarse.as_mut() else {
            return Ok(None);
        };
        let periodic = g.periodic_y;
        let restrict = |v: &[f64]| resample_field(v, (g.nx, g.ny), (nxc, nyc), periodic);
        let cp = AreaProblem {
            contact: problem.contact.clone(),
            texture: restrict(&problem.texture),
            temperature_rise: restrict(&problem.temperature_rise),
            squeeze: problem.squeeze.as_ref().map(|q| AreaSqueeze {
                dt: q.dt,
                previous_mass_per_area: restrict(&q.previous_mass_per_area),
            }),
        };
        let sol = coarse.solve(&cp, None)?;
        self.coarse_iterations = sol.iterations + sol.coarse_iterations;
        if !sol.converged() {
            return Ok(None);
        }
        // Bilinear prolongation of P (dimensionless); H0 carries over.
        let pc: Vec<f64> = sol.pressure.iter().map(|p| p / self.g.p_h).collect();
        let p = resample_field(&pc, (nxc, nyc), (g.nx, g.ny), periodic);
        Ok(Some((p, sol.h0 / self.g.h_scale())))
    }

    /// Node counts `(nx, ny)` of the next coarser grid of the grid sequencing: every other
    /// node in x (and in a non-periodic y), half the rows of a periodic y (kept below 8 rows),
    /// any grid size, the levels matched by position; `None` below [`COARSEST`] nodes.
    pub(super) fn coarser_shape(&self) -> Option<(usize, usize)> {
        let g = self.g;
        let nxc = (g.nx - 1) / 2 + 1;
        if nxc < COARSEST {
            return None;
        }
        let nyc = if g.periodic_y {
            if g.ny / 2 >= 4 { g.ny / 2 } else { g.ny }
        } else {
            let m = (g.ny - 1) / 2 + 1;
            if m < COARSEST {
                return None;
            }
            m
        };
        Some((nxc, nyc))
    }

    /// A solver of `contact` on the next coarser grid of the grid sequencing (every other
    /// node in x, as the cold start of the film solve uses; the same settings otherwise),
    /// `None` when this grid cannot be coarsened: the levels of the thermal start
    /// ([`crate::lubrication::area_thermal::solve_thermal_area_cold`]).
    pub fn coarser(&self, contact: &AreaContact) -> Result<Option<AreaSolver>> {
        let Some((nx, ny)) = self.coarser_shape() else {
            return Ok(None);
        };
        let settings = AreaSolverSettings {
            nx,
            ny,
            ..self.settings.clone()
        };
        AreaSolver::new(contact, &settings).map(Some)
    }

    /// A nodal field of `other`'s grid (row-major, x fastest; the same extent) resampled
    /// bilinearly onto this solver's grid; empty stays empty.
    pub fn resample_from(&self, other: &AreaSolver, field: &[f64]) -> Vec<f64> {
        resample_field(
            field,
            (other.g.nx, other.g.ny),
            (self.g.nx, self.g.ny),
            self.g.periodic_y,
        )
    }

    /// A warm start on this grid from a solution `sol` of the coarser solver `coarse`: its
    /// pressure and film fraction resampled onto this grid and its `h0`. Only those fields
    /// are meaningful (they are all a warm start reads); the others are the coarse ones.
    pub fn warm_start_from(&self, coarse: &AreaSolver, sol: &AreaSolution) -> AreaSolution {
        AreaSolution {
            x: self.x(),
            y: self.y(),
            pressure: self.resample_from(coarse, &sol.pressure),
            film_fraction: self.resample_from(coarse, &sol.film_fraction),
            ..sol.clone()
        }
    }

    /// JFO unknowns from a Reynolds-condition solution: `P` where it is pressurized, and in its
    /// zones of `P = 0` the film fraction that conserves the Couette flux `theta rho H` along
    /// x from the last pressurized node of the row (`phi = theta - 1`).
    pub(super) fn transported_fraction(&self, problem: &AreaProblem, out: &NewtonOut) -> Vec<f64> {
        // Above the round-off the complementarity leaves at cavitated nodes (about 1e-40).
        const PRESSURIZED: f64 = 1e-12;
        let g = self.g;
        let l = &problem.contact.lubricant;
        let m = Model::new(problem, &self.settings, g);
        let mut phi = out.p.clone();
        for j in 0..g.ny {
            let mut flux = f64::INFINITY;
            for i in 0..g.nx {
                let k = j * g.nx + i;
                let (p, h) = (out.p[k].max(0.0), out.h[k].max(0.0));
                let mass = l.density(p * g.p_h, m.rheology.temperature(k)) / l.rho0 * h;
                if !g.is_unknown(i, j) || p > PRESSURIZED {
                    flux = mass;
                    phi[k] = p;
                } else if mass > flux {
                    phi[k] = flux / mass - 1.0;
                } else {
                    // The transported oil fills the gap: the film reforms.
                    phi[k] = 0.0;
                    flux = mass;
                }
            }
        }
        phi
    }

    /// Hertz pressure and an H0 that puts the central film at the Hamrock–Dowson (point) or
    /// Moes (strip) estimate.
    pub(super) fn hertz_start(&mut self, problem: &AreaProblem) -> (Vec<f64>, f64) {
        let g = self.g;
        let c = &problem.contact;
        let mut p = vec![0.0; g.n()];
        for j in 0..g.ny {
            for i in 0..g.nx {
                if !g.is_unknown(i, j) {
                    continue;
                }
                let (x, y) = (g.x(i), g.y(j));
                let q = if g.periodic_y {
                    1.0 - x * x
                } else {
                    1.0 - x * x - y * y
                };
                p[j * g.nx + i] = q.max(0.0).sqrt();
            }
        }
        let hc = match c.point_film_inputs() {
            Some(f) => hamrock_dowson_point_central(&f),
            None => {
                let line = LineContact {
                    load_per_length: c.load,
                    radius: c.radius_x(),
                    e_reduced: c.e_reduced,
                    u1: c.u1,
                    u2: c.u2,
                    lubricant: c.lubricant,
                    temperature: c.temperature,
                };
                moes_line_central(&line.film_inputs())
            }
        } / g.h_scale();
        // Rescale to the load target.
        let sum: f64 = p.iter().sum::<f64>() * g.dx * g.dy;
        if sum > 0.0 {
            p.iter_mut().for_each(|v| *v *= g.load_target / sum);
        }
        let v = self.elastic(&p);
        let ic = ((-g.x0 / g.dx).round() as usize).min(g.nx - 1);
        let jc = if g.periodic_y { 0 } else { g.ny / 2 };
        let k = jc * g.nx + ic;
        let tex = problem.texture.get(k).copied().unwrap_or(0.0) / g.h_scale();
        (p, hc - g.geometry(ic, jc) - v[k] - tex)
    }
}
