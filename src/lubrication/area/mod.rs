//! EHL of a contact resolved in x and y: the strip model (line geometry, periodic in y over a
//! few texture periods) and the point contact (ball on disc, non-periodic), by a semismooth
//! Newton–Krylov method on the unified Reynolds and load equations.
//!
//! # Equations
//! Steady or implicit-Euler Reynolds (paper Eq. 14) in units `X = x/b`, `Y = y/b`, `P = p/p_H`,
//! `H = h R/b^2` (`b` the Hertz half-width or radius, `R` the reduced radius in x):
//! `d/dX(eps dP/dX) + d/dY(eps dP/dY) - d(rho_bar H)/dX - d(rho_bar H)/dT = 0`,
//! `eps = rho_bar H^3/(eta_bar lambda)`, `lambda = 12 eta0 u_e R^2/(b^3 p_H)`,
//! `H = H0 + geometry + V + delta R/b^2`, `p >= 0` (complementarity, as in the line solver),
//! and the load balance (Eq. 19) `Σ P dX dY = W`. With mass-conserving cavitation
//! ([`Cavitation::MassConserving`], JFO) the Couette and squeeze terms carry
//! `theta rho_bar H`, with the film fraction `theta` in [0, 1] and `P (1 - theta) = 0`. The geometry is `X^2/2 + (R/R_y) Y^2/2`
//! for a point contact and `X^2/2` for the strip. Unified (Hu & Zhu 2000): where the film
//! vanishes the Poiseuille terms drop out.
//!
//! # Discretization
//! Cell-centred nodes; Poiseuille terms by central differences with `eps` averaged to the cell
//! faces, the Couette and squeeze terms by upwind differences in x (the line solver's scheme).
//! Point contact: `P = 0` on all four sides. Strip: `P = 0` at both x ends, periodic in y.
//! The elastic deformation `V` is the contact engine's DC-FFT operator
//! ([`FftDeformation`](crate::contact::deformation::FftDeformation): Love's rectangles, isolated; periodic in y for the strip).
//!
//! # Why Newton–Krylov
//! The line solver's dense Newton is not an option in 2-D (`N^2` unknowns, dense Jacobian).
//! Point relaxation stalls in the Hertz zone, where `eps/dX^2 -> 0` and the equation becomes
//! the first-kind integral equation `d(rho H)/dX = 0`; Hu & Zhu's semi-system cure is to keep
//! the deformation's near-diagonal influence coefficients in the linearization. Here that
//! *locally truncated* Jacobian (the kernel kept within `window` cells of every stencil node)
//! is the right preconditioner of GMRES on the exact Newton system, whose products cost one
//! FFT deformation each. The preconditioner is inverted approximately by one multigrid V-cycle
//! ([`super::multigrid`]: x-line Gauss–Seidel, which solves the Hertz zone's transport rows
//! exactly, and semi-coarsening in y), or exactly by a sparse LU (faer, COLAMD ordering) on
//! grids too narrow in y to coarsen and as the fallback when GMRES does not converge with the
//! cycle; the LU's triangular solves, whose fill grows faster than the grid, were 60 % of a
//! 257^2 solve. So the
//! Newton steps are exact (quadratic convergence near the solution, the line solver's
//! semismooth `min(P, -R/d)` treatment of cavitation and its line search), while the
//! preconditioner carries the stiff local coupling and GMRES the long-range elastic part.
//! One code path serves both geometries; only the kernel's boundary treatment, the y-boundary
//! condition and the load unit differ.
//!
//! References: Hu & Zhu, Tribol. Trans. 43 (2000) 443–452; Venner & Lubrecht, *Multilevel
//! methods in lubrication* (2000); Hamrock & Dowson, J. Lubr. Technol. 99 (1977) 264–276.
//!
//! # Modules
//! * `solver`: [`AreaSolver`], the planned solver of one contact on one grid, and its
//!   [`AreaSolver::solve`] (validation, start, the Reynolds-then-JFO sequence);
//! * `grid`: the dimensionless grid and the bilinear resampling between grids;
//! * `start`: the starts of a cold solve (grid sequencing, Hertz) and the JFO film fraction
//!   transported from a Reynolds-condition solution;
//! * `model`: the discrete Reynolds residual (local rheology from the shared per-node module
//!   of the lubrication models) and the row scaling;
//! * `jacobian`: the complementarity rows, their derivatives and the exact Jacobian product;
//! * `preconditioner`: the multigrid or sparse-LU preconditioner (selection, fallback) and
//!   one preconditioned GMRES solve;
//! * `newton`: the semismooth Newton iteration, its line search and the JFO watchdog;
//! * `outputs`: film, friction, damping and forces of a converged state.

mod grid;
mod jacobian;
mod model;
mod newton;
mod outputs;
mod preconditioner;
mod solver;
mod start;
#[cfg(test)]
mod tests;

use serde::{Deserialize, Serialize};

use super::film_formulas::{PointFilmInputs, hertz_line, hertz_point};
use super::line::{CouetteScheme, LineContact, Rheology, SolveStatus};
use super::rheology::Lubricant;
use crate::error::{CimtError, Result};

pub use solver::AreaSolver;

/// The shape of the gap and the unit of the load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum AreaGeometry {
    /// Point (elliptical) contact: gap `x^2/(2 R_x) + y^2/(2 R_y)`, load in N, domain isolated.
    Point {
        /// Reduced radius in the rolling direction x, m.
        radius_x: f64,
        /// Reduced radius across it, m.
        radius_y: f64,
    },
    /// Strip of a line contact: gap `x^2/(2R)`, load per unit length in N/m, periodic in y
    /// with period `width`.
    Strip {
        /// Reduced radius in x, m.
        radius: f64,
        /// Width (y period) of the strip, m.
        width: f64,
    },
}

/// Operating conditions of an area (strip or point) contact. Both surfaces move in +x.
#[derive(Debug, Clone, PartialEq)]
pub struct AreaContact {
    /// Normal load: N for a point contact, N/m for a strip.
    pub load: f64,
    /// Gap geometry.
    pub geometry: AreaGeometry,
    /// Reduced modulus E', Pa (`2/E' = Σ (1 - nu^2)/E`).
    pub e_reduced: f64,
    /// Surface speed of body 1 in +x, m/s.
    pub u1: f64,
    /// Surface speed of body 2 in +x, m/s.
    pub u2: f64,
    /// The lubricant.
    pub lubricant: Lubricant,
    /// Bulk (inlet) temperature, K.
    pub temperature: f64,
}

impl AreaContact {
    /// The strip of width `width` (m) of a line contact.
    pub fn strip(line: &LineContact, width: f64) -> Self {
        AreaContact {
            load: line.load_per_length,
            geometry: AreaGeometry::Strip {
                radius: line.radius,
                width,
            },
            e_reduced: line.e_reduced,
            u1: line.u1,
            u2: line.u2,
            lubricant: line.lubricant,
            temperature: line.temperature,
        }
    }
    /// Entrainment speed `u_e = (u1 + u2)/2`, m/s.
    pub fn entrainment_speed(&self) -> f64 {
        0.5 * (self.u1 + self.u2)
    }
    /// Sliding speed `u_s = u1 - u2`, m/s.
    pub fn sliding_speed(&self) -> f64 {
        self.u1 - self.u2
    }
    /// Reduced radius in the rolling direction, m.
    pub fn radius_x(&self) -> f64 {
        match self.geometry {
            AreaGeometry::Point { radius_x, .. } => radius_x,
            AreaGeometry::Strip { radius, .. } => radius,
        }
    }
    /// Hertz length scale `b` (half-width or contact radius, m) and peak pressure `p_H` (Pa).
    /// An elliptical contact is scaled by the circle of radius `sqrt(R_x R_y)`.
    pub fn hertz_scales(&self) -> Result<(f64, f64)> {
        match self.geometry {
            AreaGeometry::Point { radius_x, radius_y } => {
                let h = hertz_point(self.load, (radius_x * radius_y).sqrt(), self.e_reduced)?;
                Ok((h.radius, h.max_pressure))
            }
            AreaGeometry::Strip { radius, .. } => {
                let h = hertz_line(self.load, radius, self.e_reduced)?;
                Ok((h.half_width, h.max_pressure))
            }
        }
    }
    /// The inputs of the Hamrock–Dowson formulas (point contacts only).
    pub fn point_film_inputs(&self) -> Option<PointFilmInputs> {
        match self.geometry {
            AreaGeometry::Point { radius_x, radius_y } => Some(PointFilmInputs {
                load: self.load,
                radius_x,
                radius_y,
                entrainment_speed: self.entrainment_speed(),
                e_reduced: self.e_reduced,
                eta0: self.lubricant.eta0,
                alpha: self.lubricant.alpha(),
            }),
            AreaGeometry::Strip { .. } => None,
        }
    }
    /// Checks the inputs; names the offending field.
    pub fn validate(&self) -> Result<()> {
        let (r1, r2, n1, n2) = match self.geometry {
            AreaGeometry::Point { radius_x, radius_y } => {
                (radius_x, radius_y, "radius_x", "radius_y")
            }
            AreaGeometry::Strip { radius, width } => (radius, width, "radius", "width"),
        };
        for (f, v) in [
            ("load", self.load),
            ("e_reduced", self.e_reduced),
            (n1, r1),
            (n2, r2),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CimtError::invalid(f, v, "must be finite and > 0"));
            }
        }
        if !(self.u1.is_finite() && self.u2.is_finite() && self.u1 + self.u2 > 0.0) {
            return Err(CimtError::invalid(
                "u1 + u2",
                self.u1 + self.u2,
                "entrainment must be finite and > 0 (in +x)",
            ));
        }
        if !(self.temperature.is_finite() && self.temperature > 138.0) {
            return Err(CimtError::invalid(
                "temperature",
                self.temperature,
                "must be > 138 K",
            ));
        }
        self.lubricant.validate()
    }
}

/// The preconditioner of the Newton–Krylov steps: how the locally truncated Jacobian is
/// inverted approximately for GMRES.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AreaPreconditioner {
    /// One Galerkin multigrid V-cycle ([`Multigrid`](crate::lubrication::multigrid::Multigrid)): cost linear in the nodes.
    #[default]
    Multigrid,
    /// faer's sparse LU (exact inverse of the truncated Jacobian; its fill grows faster than
    /// the grid).
    SparseLu,
}

/// The cavitation model: what holds where the film ruptures (outlet, diverging texture walls).
/// In problem files and JSON: `"reynolds"` or `"mass-conserving"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Cavitation {
    /// The Reynolds (Swift–Stieber) condition as a complementarity problem: `P >= 0`, the
    /// Reynolds equation where `P > 0`, `P = 0` elsewhere. Not mass-conserving: oil appears
    /// or vanishes where the film reforms or ruptures.
    #[default]
    Reynolds,
    /// Jakobsson–Floberg–Olsson (Elrod–Adams): a film fraction `theta` in [0, 1] carries the
    /// Couette and squeeze mass, `P (1 - theta) = 0`, and the Reynolds equation holds
    /// everywhere, so mass is conserved through rupture and reformation. Solved in the
    /// universal variable `phi` (`P = max(phi, 0)`, `theta = 1 + min(phi, 0)`), from the
    /// Reynolds-condition solution with its ruptured zones filled by Couette transport. The
    /// film fraction is transported by the Couette scheme: the first-order and the limited
    /// ones are monotone; with the second-order one (not monotone) Newton stalled on
    /// Mourier's 7 µm dimple at 129^2, where the other two marched through.
    MassConserving,
}

/// Settings of the area solver, with documented defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AreaSolverSettings {
    /// Nodes in x (default 129; at least 16).
    pub nx: usize,
    /// Nodes in y (default 129; at least 4 for a strip, 16 for a point contact).
    pub ny: usize,
    /// Inlet end of the domain in Hertz lengths b (default -4.5 for a strip; -3 suits a
    /// point contact).
    pub x_start: f64,
    /// Outlet end in Hertz lengths (default 1.5).
    pub x_end: f64,
    /// Point contact: the domain is `|y| <= y_half` Hertz lengths (default 3; ignored by the
    /// strip, whose y extent is its width).
    pub y_half: f64,
    /// Rheology (default Ree–Eyring; without sliding both are Newtonian).
    pub rheology: Rheology,
    /// Couette upwind scheme (default second order; textured gear and ball-on-disc contacts
    /// under JFO use the limited one).
    pub couette: CouetteScheme,
    /// Cavitation model (default the Reynolds condition `P >= 0`).
    pub cavitation: Cavitation,
    /// Convergence: the estimated error of P (units of p_H) below this (default 1e-8), with
    /// the max-norm residual below 1e-8 (1e-12 for a transient step, whose mass balance holds
    /// to about its residual). The estimate is the last Newton update times the residual's
    /// contraction `r` over it, `r/(1 - r)` (the update itself when `r >= 1/2`).
    pub tolerance: f64,
    /// Maximum Newton iterations (default 60).
    pub max_iterations: usize,
    /// Film below which a cell counts (linearly) as asperity contact, m (default 5e-9).
    pub contact_film: f64,
    /// Half-width (cells) of the deformation kernel kept in the preconditioner (default 0: the
    /// self-influence only). Wider windows save GMRES products but fill the sparse LU:
    /// measured on the smooth Mourier ball, cold, one core: 129^2 0.53 / 1.06 / 3.06 s and
    /// 257^2 7.0 s (window 0) vs 25 s (window 2).
    pub window: usize,
    /// How the locally truncated Jacobian is inverted inside GMRES (default multigrid).
    pub preconditioner: AreaPreconditioner,
    /// GMRES restart length (default 60).
    pub gmres_restart: usize,
    /// Maximum GMRES products per Newton step (default 400).
    pub gmres_max_iterations: usize,
}

impl Default for AreaSolverSettings {
    fn default() -> Self {
        AreaSolverSettings {
            nx: 129,
            ny: 129,
            x_start: -4.5,
            x_end: 1.5,
            y_half: 3.0,
            rheology: Rheology::ReeEyring,
            couette: CouetteScheme::SecondOrder,
            cavitation: Cavitation::Reynolds,
            tolerance: 1e-8,
            max_iterations: 60,
            contact_film: 5e-9,
            window: 0,
            preconditioner: AreaPreconditioner::default(),
            gmres_restart: 60,
            gmres_max_iterations: 400,
        }
    }
}

/// Largest grid of the area solver, nodes (`nx * ny`): 2^20 = 1024 x 1024.
///
/// The Newton–Krylov solve holds about 2.2 kB per node (measured: 145 MB at 257 x 257 for the
/// point contact, the GMRES basis and the preconditioner dominate), so 2^20 nodes take about
/// 2.3 GB and one solve minutes on two cores. The largest grids the range table allows
/// separately (`solver.nx` 16384 by `solver.ny` 4096, or a point contact's ny = nx) would need
/// 150 GB and more and abort on a failed allocation.
pub const MAX_AREA_NODES: usize = 1 << 20;

impl AreaSolverSettings {
    /// Checks the settings for `geometry`; names the offending field.
    pub fn validate(&self, geometry: &AreaGeometry) -> Result<()> {
        let strip = matches!(geometry, AreaGeometry::Strip { .. });
        if self.nx < 16 {
            return Err(CimtError::invalid("nx", self.nx, "must be >= 16"));
        }
        let ny_min = if strip { 4 } else { 16 };
        if self.ny < ny_min {
            return Err(CimtError::invalid(
                "ny",
                self.ny,
                format!("must be >= {ny_min}"),
            ));
        }
        if self.nx.saturating_mul(self.ny) > MAX_AREA_NODES {
            return Err(CimtError::invalid(
                "nx",
                format!("{} (ny = {})", self.nx, self.ny),
                format!("nx * ny must not exceed {MAX_AREA_NODES} nodes (solver memory)"),
            ));
        }
        if !(self.x_start.is_finite()
            && self.x_end.is_finite()
            && self.x_start < -1.0
            && self.x_end > 1.0)
        {
            return Err(CimtError::invalid(
                "x_start..x_end",
                format!("{}..{}", self.x_start, self.x_end),
                "must satisfy x_start < -1 < 1 < x_end (Hertz lengths)",
            ));
        }
        if !(strip || self.y_half.is_finite() && self.y_half > 1.0) {
            return Err(CimtError::invalid(
                "y_half",
                self.y_half,
                "must be > 1 (Hertz radii)",
            ));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(CimtError::invalid(
                "tolerance",
                self.tolerance,
                "must be > 0",
            ));
        }
        if self.max_iterations == 0 || self.gmres_restart == 0 || self.gmres_max_iterations == 0 {
            return Err(CimtError::invalid(
                "max_iterations / gmres_restart / gmres_max_iterations",
                0,
                "must be >= 1",
            ));
        }
        if !(self.contact_film.is_finite() && self.contact_film >= 0.0) {
            return Err(CimtError::invalid(
                "contact_film",
                self.contact_film,
                "must be >= 0 m",
            ));
        }
        if self.window > 8 {
            return Err(CimtError::invalid("window", self.window, "must be <= 8"));
        }
        Ok(())
    }
}

/// An area problem: conditions plus optional fields on the solver's grid (row-major, x
/// fastest, `nx * ny`).
#[derive(Debug, Clone, PartialEq)]
pub struct AreaProblem {
    /// Operating conditions.
    pub contact: AreaContact,
    /// Composite texture `delta(x, y)` on the nodes, m (positive = deeper gap); empty = smooth.
    pub texture: Vec<f64>,
    /// Temperature rise above `contact.temperature` on the nodes, K (enters the viscosity and
    /// density); empty for isothermal.
    pub temperature_rise: Vec<f64>,
    /// Squeeze term of an implicit-Euler step; `None` for steady state.
    pub squeeze: Option<AreaSqueeze>,
}

/// The squeeze term `d(rho h)/dt` of an implicit-Euler time step of length `dt`.
#[derive(Debug, Clone, PartialEq)]
pub struct AreaSqueeze {
    /// Time step, s (> 0).
    pub dt: f64,
    /// `rho h` of the previous time level on the nodes, kg/m^2
    /// ([`AreaSolution::mass_per_area`]).
    pub previous_mass_per_area: Vec<f64>,
}

impl AreaProblem {
    /// A smooth steady problem.
    pub fn smooth(contact: AreaContact) -> Self {
        AreaProblem {
            contact,
            texture: Vec::new(),
            temperature_rise: Vec::new(),
            squeeze: None,
        }
    }
}

/// A solution of an area problem, SI units. Fields are row-major `(ny, nx)`, x fastest.
/// Integrated quantities are per contact (N, N s/m) for a point contact and per unit length
/// (N/m, N s/m^2) for a strip (the strip sums divided by its width).
#[derive(Debug, Clone, PartialEq)]
pub struct AreaSolution {
    /// Node x positions, m (Hertz centre at 0).
    pub x: Vec<f64>,
    /// Node y positions, m.
    pub y: Vec<f64>,
    /// Pressure, Pa.
    pub pressure: Vec<f64>,
    /// Film thickness, m.
    pub film: Vec<f64>,
    /// `theta rho h` on the nodes, kg/m^2 (the previous level of a transient step).
    pub mass_per_area: Vec<f64>,
    /// Film fraction theta on the nodes (JFO; 1 where the film is full and everywhere under
    /// the Reynolds condition).
    pub film_fraction: Vec<f64>,
    /// The cavitation model of the solve.
    pub cavitation: Cavitation,
    /// Effective viscosity eta# of the flow factor on the nodes, Pa s.
    pub viscosity: Vec<f64>,
    /// Mid-film shear stress on the nodes (signed with u_s; its film part only), Pa.
    pub shear_stress: Vec<f64>,
    /// Asperity-contact weight per cell (1 at `h <= 0`, 0 at `h >= contact_film`).
    pub contact_weight: Vec<f64>,
    /// Rigid-body film constant h0, m.
    pub h0: f64,
    /// Film at the contact centre (x = 0; the strip's mean over y), m.
    pub central_film: f64,
    /// Minimum film over the domain, m, and its position (x, y), m.
    pub min_film: f64,
    /// Position of the minimum film (x, y), m.
    pub min_film_at: (f64, f64),
    /// Peak pressure, Pa.
    pub peak_pressure: f64,
    /// Integrated load, N (point) or N/m (strip).
    pub load: f64,
    /// Relative load error.
    pub load_error: f64,
    /// Fraction of the load carried by asperity contact.
    pub contact_load_ratio: f64,
    /// Friction force (film shear + mu_b p in contact), signed with u_s, N or N/m.
    pub friction_force: f64,
    /// Friction coefficient `friction_force / load`.
    pub friction_coefficient: f64,
    /// Viscous damping C_m = Σ_film eta#/h dA (Eq. 25), N s/m (point) or N s/m^2 (strip).
    pub damping: f64,
    /// Sliding friction F_s = C_m u_s + Σ_contact mu_b p dA (Eq. 25), N or N/m.
    pub sliding_friction: f64,
    /// Rolling friction F_r = Σ (h/2) dp/dx dA (Eq. 25), N or N/m.
    pub rolling_friction: f64,
    /// Hertz scales (b, p_H), m and Pa.
    pub hertz: (f64, f64),
    /// Newton iterations on this grid.
    pub iterations: usize,
    /// Newton iterations on the coarser grids of the grid sequencing (cold starts).
    pub coarse_iterations: usize,
    /// GMRES products over all Newton steps.
    pub krylov_iterations: usize,
    /// Preconditioner builds (multigrid hierarchies or sparse LU factorizations).
    pub factorizations: usize,
    /// The preconditioner of the last Newton step: [`AreaPreconditioner::SparseLu`] after a
    /// fallback from a multigrid cycle under which GMRES did not converge.
    pub preconditioner: AreaPreconditioner,
    /// Deformation evaluations.
    pub deformation_evaluations: usize,
    /// Final max |Newton update of P|.
    pub update_norm: f64,
    /// Final residual norm (max over the complementarity rows).
    pub residual: f64,
    /// How the solve ended.
    pub status: SolveStatus,
}

impl AreaSolution {
    /// True when the solve converged.
    pub fn converged(&self) -> bool {
        self.status == SolveStatus::Converged
    }
    /// The solver's unknowns on the nodes: `P = p/p_h`, and under JFO `theta - 1` where the
    /// film is ruptured (`phi = P + theta - 1`, since `P (1 - theta) = 0`).
    fn unknowns(&self, p_h: f64) -> Vec<f64> {
        self.pressure
            .iter()
            .zip(&self.film_fraction)
            .map(|(p, &th)| if th < 1.0 { th - 1.0 } else { p / p_h })
            .collect()
    }
    /// Index of the grid row nearest `y` (m).
    pub fn row_near(&self, y: f64) -> usize {
        self.y
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - y).abs().total_cmp(&(b.1 - y).abs()))
            .map(|(j, _)| j)
            .unwrap_or(0)
    }
    /// Pressure (Pa) and film (m) along the grid row `j`.
    pub fn row(&self, j: usize) -> (Vec<f64>, Vec<f64>) {
        let nx = self.x.len();
        (
            self.pressure[j * nx..(j + 1) * nx].to_vec(),
            self.film[j * nx..(j + 1) * nx].to_vec(),
        )
    }
}

/// Fewest nodes per direction of a grid-sequencing level.
pub const COARSEST: usize = 33;
