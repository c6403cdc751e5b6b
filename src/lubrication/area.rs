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
//! ([`FftDeformation`]: Love's rectangles, isolated; periodic in y for the strip).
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

use faer::Mat;
use faer::sparse::{SparseColMat, Triplet};
use serde::{Deserialize, Serialize};

use super::film_formulas::{
    PointFilmInputs, hamrock_dowson_point_central, hertz_line, hertz_point, moes_line_central,
};
use super::krylov::{GmresReport, gmres};
use super::line::{CouetteScheme, LineContact, Rheology, SolveStatus};
use super::multigrid::{GridShape, Multigrid, MultigridSettings};
use super::rheology::{LimitingShear, Lubricant};
use super::sparse_lu::{LuKernel, SparseLu};
use crate::contact::{Boundary, Deformation, FftDeformation};
use crate::error::{CimtError, Result};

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
    /// One Galerkin multigrid V-cycle ([`Multigrid`]): cost linear in the nodes.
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
    /// film fraction is transported by the Couette scheme: the first-order one is monotone;
    /// with the second-order one (not monotone) Newton stalled on Mourier's 7 µm dimple at
    /// 129^2, where the first-order scheme marched through.
    MassConserving,
}

/// The factorized preconditioner of the current Jacobian.
enum Preconditioner {
    Lu(SparseLu),
    Multigrid(Multigrid),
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
    /// Couette upwind scheme (default second order).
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

/// Dimensionless description of the grid and its scales.
#[derive(Debug, Clone, Copy)]
struct Grid {
    nx: usize,
    ny: usize,
    dx: f64,
    dy: f64,
    x0: f64,
    y0: f64,
    periodic_y: bool,
    b: f64,
    p_h: f64,
    r: f64,
    /// `R / R_y` (0 for the strip).
    curvature_y: f64,
    lambda: f64,
    load_target: f64,
}

impl Grid {
    fn new(c: &AreaContact, s: &AreaSolverSettings) -> Result<Self> {
        let (b, p_h) = c.hertz_scales()?;
        let r = c.radius_x();
        let dx = (s.x_end - s.x_start) / (s.nx - 1) as f64;
        let (dy, y0, periodic_y, curvature_y, load_target) = match c.geometry {
            AreaGeometry::Point { radius_x, radius_y } => (
                2.0 * s.y_half / (s.ny - 1) as f64,
                -s.y_half,
                false,
                radius_x / radius_y,
                c.load / (p_h * b * b),
            ),
            AreaGeometry::Strip { width, .. } => (
                width / b / s.ny as f64,
                0.0,
                true,
                0.0,
                c.load * width / (p_h * b * b),
            ),
        };
        let lambda = 12.0 * c.lubricant.eta0 * c.entrainment_speed() * r * r / (b.powi(3) * p_h);
        Ok(Grid {
            nx: s.nx,
            ny: s.ny,
            dx,
            dy,
            x0: s.x_start,
            y0,
            periodic_y,
            b,
            p_h,
            r,
            curvature_y,
            lambda,
            load_target,
        })
    }
    fn n(&self) -> usize {
        self.nx * self.ny
    }
    fn h_scale(&self) -> f64 {
        self.b * self.b / self.r
    }
    fn x(&self, i: usize) -> f64 {
        self.x0 + i as f64 * self.dx
    }
    fn y(&self, j: usize) -> f64 {
        self.y0 + j as f64 * self.dy
    }
    /// True for nodes whose pressure is an unknown (not on a Dirichlet boundary).
    fn is_unknown(&self, i: usize, j: usize) -> bool {
        i > 0 && i + 1 < self.nx && (self.periodic_y || (j > 0 && j + 1 < self.ny))
    }
    /// Node index of (i, j + dj), wrapping in a periodic y.
    fn j_shift(&self, j: usize, dj: isize) -> usize {
        let ny = self.ny as isize;
        let jj = j as isize + dj;
        if self.periodic_y {
            jj.rem_euclid(ny) as usize
        } else {
            jj.clamp(0, ny - 1) as usize
        }
    }
    fn geometry(&self, i: usize, j: usize) -> f64 {
        let (x, y) = (self.x(i), self.y(j));
        0.5 * x * x + 0.5 * self.curvature_y * y * y
    }
}

/// Film properties at a node in Hertzian units.
#[derive(Debug, Clone, Copy)]
struct Local {
    rho: f64,
    drho: f64,
    eps: f64,
    deps_dp: f64,
    deps_dh: f64,
}

/// The solver of one contact on one grid: owns the deformation operator (planned once, run
/// for every solve and every time step) and the preconditioner's kernel window.
pub struct AreaSolver {
    settings: AreaSolverSettings,
    contact: AreaContact,
    g: Grid,
    deformation: FftDeformation,
    /// Dimensionless kernel window `K(di, dj)`, `|di|, |dj| <= window`, row-major.
    window: Vec<f64>,
    /// `R/b^2 * p_H`: converts SI displacement per unit P into H.
    k_scale: f64,
    /// The preconditioner (an LU's pattern is analysed once per grid and kept).
    lu: Option<Preconditioner>,
    /// The multigrid preconditioner was given up (GMRES did not converge with it, or its
    /// line smoother met a zero pivot): the sparse LU is used from then on.
    lu_fallback: bool,
    /// GMRES products the current factorization needed when fresh; `None`: no valid
    /// factorization (none yet, or stale).
    lu_fresh: Option<usize>,
    /// Newton iterations spent on coarser grids by the last cold start.
    coarse_iterations: usize,
    /// The next coarser grid's solver (grid sequencing of cold starts), built on first use.
    coarse: Option<Box<AreaSolver>>,
    /// Newton stops once max |F| is below this and the estimated error of P below the
    /// tolerance: [`NEWTON_RESIDUAL`] on the grid the caller asked for, looser on the grids
    /// of the grid sequencing, whose solutions only start the next finer grid.
    residual_target: f64,
}

/// Max-norm Newton residual (scaled rows) a solve must reach to count as converged.
const NEWTON_RESIDUAL: f64 = 1e-8;
/// Residual target of a transient (squeeze) step: its mass balance against the previous step
/// holds to about the residual, and the window's per-step check asks for 1e-9.
const TRANSIENT_RESIDUAL: f64 = 1e-12;
/// Non-monotone (watchdog) full steps a JFO solve may take when its line search fails.
const JFO_WATCHDOG: usize = 8;
/// Largest growth of the merit a watchdog step may cause.
const JFO_WATCHDOG_GROWTH: f64 = 10.0;
/// The unknown of a node that has just ruptured under JFO: `theta = 1 - JFO_RUPTURE`.
const JFO_RUPTURE: f64 = 1e-12;
/// Residual target of a coarse-start grid of the grid sequencing.
const COARSE_START_RESIDUAL: f64 = 1e-6;
/// Error tolerance (of P, units of p_H) of a coarse-start grid: far below the O(h^2)
/// difference between the levels (the first finer Newton update is 1e-2..1e-1).
const COARSE_START_TOLERANCE: f64 = 1e-4;

impl AreaSolver {
    /// Plans the solver for `contact` on the grid of `settings` (validates both).
    pub fn new(contact: &AreaContact, settings: &AreaSolverSettings) -> Result<Self> {
        contact.validate()?;
        settings.validate(&contact.geometry)?;
        let g = Grid::new(contact, settings)?;
        let boundary = if g.periodic_y {
            Boundary::PeriodicY
        } else {
            Boundary::Isolated
        };
        let mut deformation = FftDeformation::surface(
            g.nx,
            g.ny,
            g.dx * g.b,
            g.dy * g.b,
            contact.e_reduced,
            boundary,
        )?;
        let k_scale = g.p_h * g.r / (g.b * g.b);
        // The kernel window from one impulse response: the operator is translation invariant.
        let w = settings.window as isize;
        let (ic, jc) = (g.nx / 2, g.ny / 2);
        let mut e = vec![0.0; g.n()];
        e[jc * g.nx + ic] = 1.0;
        let mut v = vec![0.0; g.n()];
        deformation.apply(&e, &mut v);
        let side = (2 * w + 1) as usize;
        let mut window = vec![0.0; side * side];
        for dj in -w..=w {
            for di in -w..=w {
                let i = (ic as isize + di) as usize;
                let j = g.j_shift(jc, dj);
                window[((dj + w) as usize) * side + (di + w) as usize] = v[j * g.nx + i] * k_scale;
            }
        }
        Ok(AreaSolver {
            settings: settings.clone(),
            contact: contact.clone(),
            g,
            deformation,
            window,
            k_scale,
            lu: None,
            lu_fallback: false,
            lu_fresh: None,
            coarse_iterations: 0,
            coarse: None,
            residual_target: NEWTON_RESIDUAL,
        })
    }

    /// The preconditioner the next Newton step uses: the setting, or the sparse LU after a
    /// fallback or on a grid too narrow in y for a coarser multigrid level (fewer than 65
    /// lines, or 66 periodic: the cycle would be the LU alone).
    pub fn preconditioner_in_use(&self) -> AreaPreconditioner {
        let shape = GridShape {
            nx: self.g.nx,
            ny: self.g.ny,
            periodic_y: self.g.periodic_y,
        };
        if self.lu_fallback || !Multigrid::coarsens(shape, &MultigridSettings::default()) {
            AreaPreconditioner::SparseLu
        } else {
            self.settings.preconditioner
        }
    }

    /// Node x positions, m.
    pub fn x(&self) -> Vec<f64> {
        (0..self.g.nx).map(|i| self.g.x(i) * self.g.b).collect()
    }

    /// Node y positions, m.
    pub fn y(&self) -> Vec<f64> {
        (0..self.g.ny).map(|j| self.g.y(j) * self.g.b).collect()
    }

    /// The settings this solver was planned with.
    pub fn settings(&self) -> &AreaSolverSettings {
        &self.settings
    }

    /// Solves `problem` (whose contact must have the planned geometry and elastic modulus;
    /// load, speeds, lubricant and temperature may differ only if the Hertz scales do not).
    /// `warm` is a previous solution on this grid. Non-convergence is reported in
    /// [`AreaSolution::status`], not as an error.
    pub fn solve(
        &mut self,
        problem: &AreaProblem,
        warm: Option<&AreaSolution>,
    ) -> Result<AreaSolution> {
        problem.contact.validate()?;
        let g2 = Grid::new(&problem.contact, &self.settings)?;
        if problem.contact.geometry != self.contact.geometry
            || problem.contact.e_reduced != self.contact.e_reduced
            || (g2.b - self.g.b).abs() > 1e-12 * self.g.b
        {
            return Err(CimtError::invalid(
                "problem.contact",
                "geometry, modulus or load differ",
                "must match the contact the solver was planned for",
            ));
        }
        self.g = g2;
        let n = self.g.n();
        for (name, v) in [
            ("texture", &problem.texture),
            ("temperature_rise", &problem.temperature_rise),
        ] {
            if !v.is_empty() && (v.len() != n || v.iter().any(|t| !t.is_finite())) {
                return Err(CimtError::invalid(
                    name,
                    v.len(),
                    format!("must be empty or hold nx*ny = {n} finite values"),
                ));
            }
        }
        if let Some(q) = &problem.squeeze {
            if !(q.dt.is_finite() && q.dt > 0.0) {
                return Err(CimtError::invalid("squeeze.dt", q.dt, "must be > 0 s"));
            }
            if q.previous_mass_per_area.len() != n
                || q.previous_mass_per_area.iter().any(|v| !v.is_finite())
            {
                return Err(CimtError::invalid(
                    "squeeze.previous_mass_per_area",
                    q.previous_mass_per_area.len(),
                    format!("must hold {n} finite values (kg/m^2)"),
                ));
            }
        }
        let start = match warm {
            Some(w) if w.pressure.len() == n => (w.unknowns(self.g.p_h), w.h0 / self.g.h_scale()),
            _ => match self.coarse_start(problem)? {
                Some(st) => st,
                None => self.hertz_start(problem),
            },
        };
        let evals0 = self.deformation.evaluations();
        let jfo = self.settings.cavitation == Cavitation::MassConserving;
        let out = if jfo && start.0.iter().all(|&v| v >= 0.0) {
            // A JFO solve without film fractions to start from (a cold start, or a warm one
            // from the Reynolds condition): from scratch, Newton moves the rupture boundary
            // about one node per step. So the Reynolds-condition problem is solved first and
            // its ruptured zone filled by Couette transport, which is the JFO film fraction
            // of a zone without pressure gradients; JFO's Newton then starts next to its root.
            let first = self.newton(problem, start, warm.is_none(), Cavitation::Reynolds)?;
            let phi = self.transported_fraction(problem, &first);
            let mut out =
                self.newton(problem, (phi, first.h0), false, Cavitation::MassConserving)?;
            out.iterations += first.iterations;
            out.krylov += first.krylov;
            out.factorizations += first.factorizations;
            out
        } else {
            self.newton(problem, start, warm.is_none(), self.settings.cavitation)?
        };
        let mut sol = self.outputs(problem, out, evals0);
        sol.coarse_iterations = self.coarse_iterations;
        Ok(sol)
    }

    /// Grid sequencing: a cold start is solved on the grid with every other node in x (and in
    /// a non-periodic y; half the rows of a periodic y), down to [`COARSEST`] nodes, and
    /// interpolated bilinearly; `None` when the grid cannot be coarsened or the coarse solve
    /// failed.
    fn coarse_start(&mut self, problem: &AreaProblem) -> Result<Option<(Vec<f64>, f64)>> {
        self.coarse_iterations = 0;
        let g = self.g;
        // Every other node in x (and in a non-periodic y), half the rows of a periodic y:
        // any grid size, the levels matched by position (bilinear resampling).
        let nxc = (g.nx - 1) / 2 + 1;
        if nxc < COARSEST {
            return Ok(None);
        }
        let nyc = if g.periodic_y {
            if g.ny / 2 >= 4 { g.ny / 2 } else { g.ny }
        } else {
            let m = (g.ny - 1) / 2 + 1;
            if m < COARSEST {
                return Ok(None);
            }
            m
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

    /// JFO unknowns from a Reynolds-condition solution: `P` where it is pressurized, and in its
    /// zones of `P = 0` the film fraction that conserves the Couette flux `theta rho H` along
    /// x from the last pressurized node of the row (`phi = theta - 1`).
    fn transported_fraction(&self, problem: &AreaProblem, out: &NewtonOut) -> Vec<f64> {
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
                let mass = l.density(p * g.p_h, m.temperature(k)) / l.rho0 * h;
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
    fn hertz_start(&mut self, problem: &AreaProblem) -> (Vec<f64>, f64) {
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

    /// Dimensionless elastic film `K P` (one deformation evaluation).
    fn elastic(&mut self, p: &[f64]) -> Vec<f64> {
        let mut v = vec![0.0; p.len()];
        self.deformation.apply(p, &mut v);
        v.iter_mut().for_each(|x| *x *= self.k_scale);
        v
    }
}

/// State of one Newton iterate.
struct Evaluation {
    /// Pressure P per node (the unknown itself under the Reynolds condition).
    p: Vec<f64>,
    h: Vec<f64>,
    /// Film fraction theta per node (1 everywhere under the Reynolds condition).
    theta: Vec<f64>,
    locals: Vec<Local>,
    /// Reynolds residual (scaled by dX) at unknown nodes, 0 elsewhere.
    r: Vec<f64>,
}

/// Per-node model: rheology in Hertzian units.
struct Model<'a> {
    problem: &'a AreaProblem,
    settings: &'a AreaSolverSettings,
    g: Grid,
    /// Squeeze: (dX/dT, previous rho_bar H per node).
    squeeze: Option<(f64, Vec<f64>)>,
    /// Texture in H units (empty = smooth).
    texture: Vec<f64>,
}

impl<'a> Model<'a> {
    fn new(problem: &'a AreaProblem, settings: &'a AreaSolverSettings, g: Grid) -> Self {
        let squeeze = problem.squeeze.as_ref().map(|q| {
            let dt_bar = q.dt * problem.contact.entrainment_speed() / g.b;
            let scale = problem.contact.lubricant.rho0 * g.h_scale();
            (
                g.dx / dt_bar,
                q.previous_mass_per_area.iter().map(|v| v / scale).collect(),
            )
        });
        let texture = problem.texture.iter().map(|t| t / g.h_scale()).collect();
        Model {
            problem,
            settings,
            g,
            squeeze,
            texture,
        }
    }

    /// Temperature at node `k`, K.
    fn temperature(&self, k: usize) -> f64 {
        self.problem.contact.temperature
            + self.problem.temperature_rise.get(k).copied().unwrap_or(0.0)
    }

    /// Effective viscosity eta#/eta0 at node `k` and dimensionless (P, H).
    fn eta_bar(&self, k: usize, p: f64, h: f64) -> f64 {
        let l = &self.problem.contact.lubricant;
        self.eta_bar_from(l.viscosity(p * self.g.p_h, self.temperature(k)), p, h)
    }

    /// [`Model::eta_bar`] from the low-shear viscosity `eta` (Pa s) at P.
    fn eta_bar_from(&self, eta: f64, p: f64, h: f64) -> f64 {
        let c = &self.problem.contact;
        let l = &c.lubricant;
        let pp = p * self.g.p_h;
        let e = match self.settings.rheology {
            Rheology::Newtonian => eta,
            Rheology::ReeEyring => {
                let uncapped = Lubricant {
                    limiting_shear: LimitingShear::None,
                    ..*l
                };
                uncapped.effective_viscosity(
                    eta,
                    c.sliding_speed(),
                    h.max(1e-12) * self.g.h_scale(),
                    pp,
                )
            }
        };
        e / l.eta0
    }

    fn local(&self, k: usize, p: f64, h: f64) -> Local {
        let c = &self.problem.contact;
        let l = &c.lubricant;
        let t = self.temperature(k);
        let pp = p * self.g.p_h;
        let rho = l.density(pp, t) / l.rho0;
        let drho = l.ddensity_dp(pp, t) * self.g.p_h / l.rho0;
        if h <= 0.0 {
            return Local {
                rho,
                drho,
                eps: 0.0,
                deps_dp: 0.0,
                deps_dh: 0.0,
            };
        }
        let eta_p = l.viscosity(pp, t);
        let eta = self.eta_bar_from(eta_p, p, h);
        let eps = rho * h.powi(3) / (eta * self.g.lambda);
        let (dln_eta_dp, dln_eta_dh) = match self.settings.rheology {
            Rheology::Newtonian => (l.dln_viscosity_dp(pp, t) * self.g.p_h, 0.0),
            Rheology::ReeEyring if c.sliding_speed() == 0.0 => {
                (l.dln_viscosity_dp(pp, t) * self.g.p_h, 0.0)
            }
            Rheology::ReeEyring => {
                let (s_eta, s_h) = l.effective_viscosity_log_slopes(
                    eta_p,
                    c.sliding_speed(),
                    h.max(1e-12) * self.g.h_scale(),
                );
                (l.dln_viscosity_dp(pp, t) * self.g.p_h * s_eta, s_h / h)
            }
        };
        Local {
            rho,
            drho,
            eps,
            deps_dp: eps * (drho / rho - dln_eta_dp),
            deps_dh: eps * (3.0 / h - dln_eta_dh),
        }
    }

    /// True for the mass-conserving (JFO) cavitation model.
    fn mass_conserving(&self) -> bool {
        self.settings.cavitation == Cavitation::MassConserving
    }

    /// Pressure P and film fraction theta of the unknown `phi` at a node: the unknown itself
    /// and 1 under the Reynolds condition; `max(phi, 0)` and `1 + min(phi, 0)` under JFO.
    fn state(&self, phi: f64) -> (f64, f64) {
        if self.mass_conserving() {
            (phi.max(0.0), (1.0 + phi.min(0.0)).max(0.0))
        } else {
            (phi, 1.0)
        }
    }

    fn couette(&self, i: usize) -> (f64, f64, f64) {
        match self.settings.couette {
            CouetteScheme::SecondOrder if i >= 2 => (1.5, -2.0, 0.5),
            _ => (1.0, -1.0, 0.0),
        }
    }
}

/// The derivatives of one Reynolds row with respect to P and H at its stencil nodes.
#[derive(Debug, Clone, Copy, Default)]
struct Row {
    /// Stencil node indices: (i+1, i-1, i, j+1, j-1, i-2); `usize::MAX` when absent.
    nodes: [usize; 6],
    dp: [f64; 6],
    dh: [f64; 6],
    /// `-w_b / d`: 0 for a cavitation (P = 0) row.
    scale: f64,
    /// The row's own node is pressurized (its unknown is P, so its column has an elastic
    /// part); false for a cavitated node under JFO, whose unknown is its film fraction.
    pressurized: bool,
}

const NONE: usize = usize::MAX;

/// The sparse LU kernel of the preconditioner: faer's choice (supernodal on these grids).
/// Measured on the Mourier transient at 129^2: simplicial 2.4x slower per step.
const LU_KERNEL: LuKernel = LuKernel::Auto;

/// Bilinear resampling of a nodal field (row-major, x fastest) from an `src` grid to a `dst`
/// grid over the same extent: x (and a non-periodic y) from the first to the last node, a
/// periodic y over one period. Empty stays empty.
fn resample_field(
    v: &[f64],
    (sx, sy): (usize, usize),
    (dx, dy): (usize, usize),
    periodic_y: bool,
) -> Vec<f64> {
    if v.is_empty() {
        return Vec::new();
    }
    let frac = |k: usize, s: usize, d: usize, periodic: bool| -> (usize, usize, f64) {
        if periodic {
            let f = k as f64 * s as f64 / d as f64;
            let i = (f.floor() as usize).min(s - 1);
            (i, (i + 1) % s, f - i as f64)
        } else if s == 1 || d == 1 {
            (0, 0, 0.0)
        } else {
            let f = k as f64 * (s - 1) as f64 / (d - 1) as f64;
            let i = (f.floor() as usize).min(s - 2);
            (i, i + 1, f - i as f64)
        }
    };
    let mut out = Vec::with_capacity(dx * dy);
    for j in 0..dy {
        let (j0, j1, tj) = frac(j, sy, dy, periodic_y);
        for i in 0..dx {
            let (i0, i1, ti) = frac(i, sx, dx, false);
            let at = |a: usize, b: usize| v[b * sx + a];
            out.push(
                (1.0 - tj) * ((1.0 - ti) * at(i0, j0) + ti * at(i1, j0))
                    + tj * ((1.0 - ti) * at(i0, j1) + ti * at(i1, j1)),
            );
        }
    }
    out
}

/// Fewest nodes per direction of a grid-sequencing level.
pub const COARSEST: usize = 33;

impl AreaSolver {
    fn evaluate(&mut self, m: &Model, phi: &[f64], h0: f64) -> Evaluation {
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
        let locals: Vec<Local> = (0..g.n()).map(|k| m.local(k, p[k], h[k])).collect();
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
                let (c0, c1, c2) = m.couette(i);
                let mass = |k: usize| theta[k] * l[k].rho * h[k];
                let mut couette = c0 * mass(k) + c1 * mass(k - 1);
                if c2 != 0.0 {
                    couette += c2 * mass(k - 2);
                }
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
    fn diagonal(&self, m: &Model, ev: &Evaluation) -> Vec<f64> {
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
                    v += (m.couette(i).0 + k_sq) * l[k].rho * ev.h[k].max(0.0);
                }
                v.max(1e-300)
            })
            .collect()
    }

    /// The complementarity residual (nodes, then the load row) and the per-row derivatives.
    fn rows(
        &self,
        m: &Model,
        ev: &Evaluation,
        phi: &[f64],
        diag: &[f64],
        with_rows: bool,
    ) -> (Vec<f64>, Vec<Row>) {
        let p = &ev.p;
        let jfo = m.mass_conserving();
        let g = m.g;
        let n = g.n();
        let mut f = vec![0.0; n + 1];
        let mut rows = Vec::new();
        if with_rows {
            rows = vec![Row::default(); n];
        }
        let cy = g.dx / (g.dy * g.dy);
        let k_sq = m.squeeze.as_ref().map_or(0.0, |q| q.0);
        for j in 0..g.ny {
            for i in 0..g.nx {
                let k = j * g.nx + i;
                if !g.is_unknown(i, j) {
                    f[k] = phi[k];
                    if with_rows {
                        rows[k].pressurized = true;
                    }
                    continue;
                }
                let b = -ev.r[k] / diag[k];
                // JFO: the Reynolds row everywhere (the film fraction carries the cavitated
                // nodes); Reynolds condition: the complementarity min(P, -R/d).
                let reynolds = jfo || p[k] > b;
                f[k] = if reynolds { b } else { p[k] };
                if !with_rows {
                    continue;
                }
                let (kn, ks) = (g.j_shift(j, 1) * g.nx + i, g.j_shift(j, -1) * g.nx + i);
                let l = &ev.locals;
                let h = &ev.h;
                let (c0, c1, c2) = m.couette(i);
                let exp = 0.5 * (l[k].eps + l[k + 1].eps);
                let exm = 0.5 * (l[k].eps + l[k - 1].eps);
                let eyp = 0.5 * (l[k].eps + l[kn].eps);
                let eym = 0.5 * (l[k].eps + l[ks].eps);
                let (gxp, gxm) = (p[k + 1] - p[k], p[k] - p[k - 1]);
                let (gyp, gym) = (p[kn] - p[k], p[k] - p[ks]);
                let mut row = Row {
                    nodes: [
                        k + 1,
                        k - 1,
                        k,
                        kn,
                        ks,
                        if c2 != 0.0 { k - 2 } else { NONE },
                    ],
                    scale: if reynolds { -1.0 / diag[k] } else { 0.0 },
                    ..Default::default()
                };
                // Poiseuille parts.
                row.dp[0] = exp / g.dx + 0.5 * l[k + 1].deps_dp * gxp / g.dx;
                row.dp[1] = exm / g.dx - 0.5 * l[k - 1].deps_dp * gxm / g.dx;
                row.dp[2] = -(exp + exm) / g.dx - cy * (eyp + eym)
                    + 0.5 * l[k].deps_dp * ((gxp - gxm) / g.dx + cy * (gyp - gym));
                row.dp[3] = cy * (eyp + 0.5 * l[kn].deps_dp * gyp);
                row.dp[4] = cy * (eym - 0.5 * l[ks].deps_dp * gym);
                row.dh[0] = 0.5 * l[k + 1].deps_dh * gxp / g.dx;
                row.dh[1] = -0.5 * l[k - 1].deps_dh * gxm / g.dx;
                row.dh[2] = 0.5 * l[k].deps_dh * ((gxp - gxm) / g.dx + cy * (gyp - gym));
                row.dh[3] = 0.5 * cy * l[kn].deps_dh * gyp;
                row.dh[4] = -0.5 * cy * l[ks].deps_dh * gym;
                // Couette and squeeze parts, `-c theta rho H` at (i-1, i, i-2). A cavitated
                // node's unknown is its film fraction (P = 0 there): its column is
                // `-c rho H`, and it has no pressure (nor elastic) part.
                for (o, c) in [(1usize, c1), (2, c0 + k_sq), (5, c2)] {
                    if c == 0.0 {
                        continue;
                    }
                    let q = row.nodes[o];
                    let th = ev.theta[q];
                    row.dh[o] -= c * th * l[q].rho;
                    if jfo && phi[q] < 0.0 {
                        row.dp[o] = -c * l[q].rho * h[q];
                    } else {
                        row.dp[o] -= c * th * l[q].drho * h[q];
                    }
                }
                if jfo {
                    for o in [0usize, 3, 4] {
                        if phi[row.nodes[o]] < 0.0 {
                            row.dp[o] = 0.0;
                        }
                    }
                }
                row.pressurized = !(jfo && phi[k] < 0.0);
                if ks == kn {
                    // ny == 2 periodic: both neighbours are one node (not used: ny >= 4).
                    row.nodes[4] = NONE;
                    row.dp[3] += row.dp[4];
                    row.dh[3] += row.dh[4];
                }
                rows[k] = row;
            }
        }
        let load: f64 = p.iter().sum::<f64>() * g.dx * g.dy;
        f[n] = (load - g.load_target) / g.load_target;
        (f, rows)
    }

    /// `w = J v` with the exact (full-kernel) Jacobian.
    fn jacobian_apply(&mut self, rows: &[Row], v: &[f64], w: &mut [f64]) {
        let g = self.g;
        let n = g.n();
        // Only pressure unknowns deform the surfaces (and carry load); a cavitated node's
        // unknown under JFO is its film fraction. Under the Reynolds condition every node is
        // a pressure unknown and `v` is used as it is.
        let vp: std::borrow::Cow<[f64]> = if rows.iter().all(|r| r.pressurized) {
            std::borrow::Cow::Borrowed(&v[..n])
        } else {
            std::borrow::Cow::Owned(
                v[..n]
                    .iter()
                    .zip(rows)
                    .map(|(&x, r)| if r.pressurized { x } else { 0.0 })
                    .collect(),
            )
        };
        let kv = self.elastic(&vp);
        let vh0 = v[n];
        for k in 0..n {
            let row = &rows[k];
            if row.scale == 0.0 {
                w[k] = v[k];
                continue;
            }
            let mut s = 0.0;
            for o in 0..6 {
                let node = row.nodes[o];
                if node == NONE {
                    continue;
                }
                s += row.dp[o] * v[node] + row.dh[o] * (kv[node] + vh0);
            }
            w[k] = row.scale * s;
        }
        w[n] = vp.iter().sum::<f64>() * g.dx * g.dy / g.load_target;
    }

    /// Factorizes the locally truncated Jacobian (P block only) into `self.lu`.
    fn factorize(&mut self, rows: &[Row]) -> Result<()> {
        let g = self.g;
        let n = g.n();
        let w = self.settings.window as isize;
        let side = (2 * w + 1) as usize;
        let mut entries: Vec<(usize, usize, f64)> = Vec::with_capacity(n * 40);
        let mut acc: Vec<(usize, f64)> = Vec::with_capacity(64);
        for (k, row) in rows.iter().enumerate() {
            let (i, j) = (k % g.nx, k / g.nx);
            if !g.is_unknown(i, j) {
                entries.push((k, k, 1.0));
                continue;
            }
            acc.clear();
            // Pattern is the same for both branches (the symbolic factorization is reused).
            let cav = row.scale == 0.0;
            for o in 0..6 {
                let node = row.nodes[o];
                if node == NONE {
                    continue;
                }
                acc.push((node, if cav { 0.0 } else { row.dp[o] }));
                let (si, sj) = ((node % g.nx) as isize, node / g.nx);
                for dj in -w..=w {
                    let jj = if g.periodic_y {
                        g.j_shift(sj, dj)
                    } else {
                        let jj = sj as isize + dj;
                        if jj < 0 || jj >= g.ny as isize {
                            continue;
                        }
                        jj as usize
                    };
                    for di in -w..=w {
                        let ii = si + di;
                        if ii < 0 || ii >= g.nx as isize {
                            continue;
                        }
                        let kk = jj * g.nx + ii as usize;
                        let kern = self.window[((dj + w) as usize) * side + (di + w) as usize];
                        let elastic = !cav && rows[kk].pressurized;
                        acc.push((kk, if elastic { row.dh[o] * kern } else { 0.0 }));
                    }
                }
            }
            acc.sort_unstable_by_key(|e| e.0);
            let mut last = NONE;
            for &(col, val) in acc.iter() {
                let val = if cav { 0.0 } else { row.scale * val };
                if col == last {
                    if let Some(e) = entries.last_mut() {
                        e.2 += val;
                    }
                } else {
                    entries.push((k, col, val));
                    last = col;
                }
            }
            if cav {
                // Identity row: P_k = 0 (the diagonal entry is in the pattern: node k is the
                // stencil centre).
                for e in entries.iter_mut().rev() {
                    if e.0 != k {
                        break;
                    }
                    if e.1 == k {
                        e.2 = 1.0;
                    }
                }
            }
        }
        let triplets: Vec<Triplet<usize, usize, f64>> = entries
            .iter()
            .map(|&(r, c, v)| Triplet::new(r, c, v))
            .collect();
        let mat = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
            .map_err(|e| CimtError::Numerical(format!("preconditioner assembly: {e:?}")))?;
        match self.preconditioner_in_use() {
            AreaPreconditioner::SparseLu => {
                if !matches!(self.lu, Some(Preconditioner::Lu(_))) {
                    self.lu = Some(Preconditioner::Lu(SparseLu::analyse(
                        mat.as_ref(),
                        LU_KERNEL,
                    )?));
                }
                match self.lu.as_mut() {
                    Some(Preconditioner::Lu(lu)) => lu.factorize(&mat),
                    _ => Ok(()),
                }
            }
            AreaPreconditioner::Multigrid => {
                let shape = GridShape {
                    nx: g.nx,
                    ny: g.ny,
                    periodic_y: g.periodic_y,
                };
                self.lu = None;
                match Multigrid::new(&mat, shape, MultigridSettings::default()) {
                    Ok(mg) => {
                        self.lu = Some(Preconditioner::Multigrid(mg));
                        Ok(())
                    }
                    Err(_) => {
                        // A zero pivot of the line smoother: the exact LU instead.
                        self.lu_fallback = true;
                        self.factorize(rows)
                    }
                }
            }
        }
    }

    /// One GMRES solve of the Newton system `J step = rhs`, preconditioned by the cached LU.
    fn krylov_step(
        &mut self,
        rows: &[Row],
        rhs: &[f64],
        step: &mut [f64],
        forcing: f64,
        max_products: usize,
    ) -> GmresReport {
        let n = self.g.n();
        let Some(mut pre) = self.lu.take() else {
            return GmresReport {
                iterations: 0,
                relative_residual: f64::INFINITY,
                converged: false,
            };
        };
        let (restart, max_it) = (
            self.settings.gmres_restart,
            self.settings.gmres_max_iterations.min(max_products),
        );
        let mut col = Mat::<f64>::zeros(n, 1);
        let report = gmres(
            |v, w| self.jacobian_apply(rows, v, w),
            |v, z| {
                match &mut pre {
                    Preconditioner::Lu(lu) => {
                        for k in 0..n {
                            col[(k, 0)] = v[k];
                        }
                        lu.solve_in_place(col.as_mut());
                        for k in 0..n {
                            z[k] = col[(k, 0)];
                        }
                    }
                    Preconditioner::Multigrid(mg) => mg.apply(&v[..n], &mut z[..n]),
                }
                z[n] = v[n];
            },
            rhs,
            step,
            forcing,
            restart,
            max_it,
        );
        self.lu = Some(pre);
        report
    }

    fn newton(
        &mut self,
        problem: &AreaProblem,
        start: (Vec<f64>, f64),
        cold: bool,
        cavitation: Cavitation,
    ) -> Result<NewtonOut> {
        let settings = AreaSolverSettings {
            cavitation,
            ..self.settings.clone()
        };
        let g = self.g;
        let m = Model::new(problem, &settings, g);
        let n = g.n();
        let (mut p, mut h0) = start;
        // The unknown's floor: P >= 0 (Reynolds condition), theta = 1 + phi >= 0 (JFO).
        let floor = if m.mass_conserving() { -1.0 } else { 0.0 };
        let mut watchdog = if m.mass_conserving() { JFO_WATCHDOG } else { 0 };
        for (k, v) in p.iter_mut().enumerate() {
            if !g.is_unknown(k % g.nx, k / g.nx) {
                *v = 0.0;
            }
            *v = v.max(floor);
        }
        let mut ev = self.evaluate(&m, &p, h0);
        let mut diag = self.diagonal(&m, &ev);
        let (mut f, mut rows) = self.rows(&m, &ev, &p, &diag, true);
        let norm = |f: &[f64]| f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let merit = |f: &[f64]| f.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut fnorm = norm(&f);
        let mut fmerit = merit(&f);
        let mut update = f64::INFINITY;
        let mut status = SolveStatus::MaxIterations;
        let (mut iterations, mut krylov, mut factorizations) = (0, 0, 0);
        for _ in 0..settings.max_iterations {
            iterations += 1;
            // The preconditioner is refactorized only when it has gone stale: GMRES needed
            // clearly more products than right after the last factorization (the Jacobian
            // drifts slowly between Newton steps and between time steps), or failed.
            let rhs: Vec<f64> = f.iter().map(|v| -v).collect();
            let fnorm_before = fnorm;
            // Inexact Newton: a loose linear solve far from the solution, tight near it. The
            // forcing 0.5 |F|^(1/2) keeps the convergence superlinear (order 1.5) without
            // over-solving the last steps, as 0.1 |F| did: cold 257^2 point contact 146 -> 101
            // GMRES products (383 MPa), 307 -> 197 (1 GPa); strip 512 x 64 210 -> 158.
            let forcing = (0.5 * fmerit.sqrt()).clamp(1e-8, 1e-2);
            let mut report;
            let mut step;
            let mut fresh = false;
            loop {
                if self.lu_fresh.is_none() || (cold && iterations == 1 && !fresh) {
                    self.factorize(&rows)?;
                    factorizations += 1;
                    fresh = true;
                }
                step = vec![0.0; n + 1];
                // A fresh multigrid cycle gets two restart cycles to converge GMRES; if it
                // does not, the exact sparse LU takes over for the rest of this solver's life.
                let trial = fresh && self.preconditioner_in_use() == AreaPreconditioner::Multigrid;
                let max_products = if trial {
                    2 * settings.gmres_restart
                } else {
                    usize::MAX
                };
                report = self.krylov_step(&rows, &rhs, &mut step, forcing, max_products);
                if trial && !report.converged {
                    krylov += report.iterations;
                    self.lu_fallback = true;
                    self.lu_fresh = None;
                    fresh = false;
                    continue;
                }
                if fresh {
                    self.lu_fresh = Some(report.iterations);
                    break;
                }
                let fresh_its = self.lu_fresh.unwrap_or(0);
                let stale =
                    !report.converged || report.iterations > fresh_its.saturating_mul(2) + 10;
                if stale {
                    // The products of the failed attempt count too.
                    krylov += report.iterations;
                    self.lu_fresh = None;
                    continue;
                }
                break;
            }
            krylov += report.iterations;
            if step.iter().any(|v| !v.is_finite()) {
                status = SolveStatus::Stalled;
                break;
            }
            let smax = step[..n].iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let mut t = if smax > 5.0 { 5.0 / smax } else { 1.0 };
            // The accepted trial point (unknowns, H0, its evaluation).
            let mut chosen: Option<(Vec<f64>, f64, Evaluation)> = None;
            // JFO's first (longest) trial, kept for the watchdog below, with its merit.
            let mut first_trial: Option<(Vec<f64>, f64, Evaluation, f64)> = None;
            for _ in 0..30 {
                let mut pt = p.clone();
                for k in 0..n {
                    pt[k] = p[k] + t * step[k];
                }
                if floor < 0.0 {
                    // JFO: a node changes state without carrying its step over the kink (a
                    // pressurized node whose P would go negative ruptures with theta = 1, a
                    // ruptured one whose theta would pass 1 fills with P = 0), as in a
                    // primal-dual active-set step; theta stays >= 0.
                    for k in 0..n {
                        let v = pt[k];
                        pt[k] = if p[k] >= 0.0 {
                            if v < 0.0 { -JFO_RUPTURE } else { v }
                        } else if v > 0.0 {
                            0.0
                        } else {
                            v.max(floor)
                        };
                    }
                }
                let h0t = h0 + t * step[n];
                let evt = self.evaluate(&m, &pt, h0t);
                let (ft, _) = self.rows(&m, &evt, &pt, &diag, false);
                let fm_t = merit(&ft);
                if fm_t.is_finite() && (fm_t < (1.0 - 1e-4 * t) * fmerit || norm(&ft) < 1e-13) {
                    chosen = Some((pt, h0t, evt));
                    break;
                }
                if floor < 0.0 && first_trial.is_none() && fm_t.is_finite() {
                    first_trial = Some((pt, h0t, evt, fm_t));
                }
                t *= 0.5;
            }
            if chosen.is_none() && watchdog > 0 {
                // JFO: where the iterate sits on the kink of a node's state (phi = 0), the
                // Jacobian takes one branch and the step may need the other, so the step need
                // not descend. A few non-monotone full steps (a watchdog, bounded growth of
                // the merit) let the active set change instead of stalling.
                if let Some((pt, h0t, evt, fm_t)) = first_trial.take()
                    && fm_t < JFO_WATCHDOG_GROWTH * fmerit
                {
                    watchdog -= 1;
                    chosen = Some((pt, h0t, evt));
                }
            }
            let accepted = chosen.is_some();
            if let Some((pt, h0t, evt)) = chosen {
                update = (0..n).fold(0.0f64, |a, k| a.max((pt[k] - p[k]).abs()));
                p = pt;
                h0 = h0t;
                ev = evt;
                diag = self.diagonal(&m, &ev);
                let (fnew, rnew) = self.rows(&m, &ev, &p, &diag, true);
                f = fnew;
                rows = rnew;
                fnorm = norm(&f);
                fmerit = merit(&f);
            }
            if !accepted {
                status = if fnorm < 1e-10 {
                    SolveStatus::Converged
                } else {
                    SolveStatus::Stalled
                };
                break;
            }
            // The error left in P, estimated as the last update times the residual's
            // contraction over the step: near the solution Newton converges superlinearly and
            // the next update is about that small (257^2 point contact: estimate 1.7e-9,
            // next update 1.5e-9), so the step that would only confirm it is saved. A slowly
            // contracting residual (ratio >= 1/2) falls back to the update itself.
            let ratio = fnorm / fnorm_before;
            let error = if ratio < 0.5 {
                update * ratio / (1.0 - ratio)
            } else {
                update
            };
            let target = if problem.squeeze.is_some() {
                TRANSIENT_RESIDUAL.min(self.residual_target)
            } else {
                self.residual_target
            };
            if error < settings.tolerance && fnorm < target {
                status = SolveStatus::Converged;
                break;
            }
        }
        Ok(NewtonOut {
            p,
            h: ev.h,
            h0,
            iterations,
            krylov,
            factorizations,
            update,
            residual: fnorm,
            status,
        })
    }

    fn outputs(&self, problem: &AreaProblem, out: NewtonOut, evals0: usize) -> AreaSolution {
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
            .map(|&h| {
                if settings.contact_film > 0.0 {
                    (1.0 - h / settings.contact_film).clamp(0.0, 1.0)
                } else if h <= 0.0 {
                    1.0
                } else {
                    0.0
                }
            })
            .collect();
        let (mut damping, mut boundary, mut film_shear, mut rolling, mut contact_load) =
            (0.0, 0.0, 0.0, 0.0, 0.0);
        let mut shear_stress = vec![0.0; n];
        for k in 0..n {
            let chi = weight[k];
            boundary += chi * l.mu_boundary * pressure[k] * da;
            contact_load += chi * pressure[k] * da;
            if chi < 1.0 {
                let eta = l.viscosity(pressure[k], m.temperature(k));
                let tau = match settings.rheology {
                    Rheology::Newtonian => {
                        (eta * u_s.abs() / film[k]).min(l.limiting_shear_stress(pressure[k]))
                    }
                    Rheology::ReeEyring => l.shear_stress(eta, u_s, film[k], pressure[k]),
                } * sign
                    * (1.0 - chi)
                    // A ruptured (JFO) film shears over its fraction theta of the gap.
                    * film_fraction[k];
                shear_stress[k] = tau;
                film_shear += tau * da;
                if u_s != 0.0 {
                    damping += tau / u_s * da;
                } else {
                    damping +=
                        (1.0 - chi) * film_fraction[k] * m.eta_bar(k, p_bar[k], out.h[k]) * l.eta0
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
            .map(|k| m.eta_bar(k, p_bar[k], out.h[k]) * l.eta0)
            .collect();
        let mass_per_area: Vec<f64> = (0..n)
            .map(|k| film_fraction[k] * l.density(pressure[k], m.temperature(k)) * film[k])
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

struct NewtonOut {
    p: Vec<f64>,
    h: Vec<f64>,
    h0: f64,
    iterations: usize,
    krylov: usize,
    factorizations: usize,
    update: f64,
    residual: f64,
    status: SolveStatus,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(geometry: AreaGeometry, load: f64) -> AreaContact {
        AreaContact {
            load,
            geometry,
            e_reduced: 229e9,
            u1: 2.5,
            u2: 1.5,
            lubricant: Lubricant::default(),
            temperature: 313.15,
        }
    }

    /// The stopping rule's error estimate is honest: a point contact and a strip stopped by
    /// it (tolerance 1e-8) lie within 1e-8 p_H of the same solves driven further
    /// (tolerance 1e-12; measured 1.2e-10 and 1.0e-10), and stopping saves at least one
    /// Newton step on the finest grid (7 vs 8, 6 vs 8).
    #[test]
    fn newton_error_estimate_bounds_the_true_error() {
        for (geometry, load, nx, ny) in [
            (
                AreaGeometry::Point {
                    radius_x: 0.01,
                    radius_y: 0.02,
                },
                50.0,
                65,
                65,
            ),
            (
                AreaGeometry::Strip {
                    radius: 0.0114,
                    width: 60e-6,
                },
                1.95e5,
                128,
                8,
            ),
        ] {
            let c = contact(geometry, load);
            let run = |tolerance: f64| {
                let settings = AreaSolverSettings {
                    nx,
                    ny,
                    tolerance,
                    ..Default::default()
                };
                let mut solver = AreaSolver::new(&c, &settings).unwrap();
                let sol = solver.solve(&AreaProblem::smooth(c.clone()), None).unwrap();
                assert!(sol.converged(), "{tolerance}: {:?}", sol.status);
                sol
            };
            let (stopped, exact) = (run(1e-8), run(1e-12));
            let err = stopped
                .pressure
                .iter()
                .zip(&exact.pressure)
                .fold(0.0f64, |a, (s, e)| a.max((s - e).abs()));
            let p_h = c.hertz_scales().unwrap().1;
            eprintln!(
                "{nx}x{ny}: error {:.2e} p_H, Newton {} vs {}",
                err / p_h,
                stopped.iterations,
                exact.iterations
            );
            assert!(err / p_h < 1e-8, "{nx}x{ny}: error {:.2e} p_H", err / p_h);
            assert!(
                stopped.iterations < exact.iterations,
                "{nx}x{ny}: {} vs {} Newton steps",
                stopped.iterations,
                exact.iterations
            );
        }
    }

    /// The matrix-free Jacobian (exact kernel) equals a central finite difference of the
    /// Reynolds rows, for a textured point contact and a textured strip with sliding and
    /// Ree–Eyring, including the H0 column and the load row; under both cavitation models
    /// (JFO with a ruptured outlet, theta 0.6..0.8, so both kinds of column are checked).
    #[test]
    fn jacobian_product_matches_finite_differences() {
        for (cavitation, geometry, load, ny) in [Cavitation::Reynolds, Cavitation::MassConserving]
            .into_iter()
            .flat_map(|cav| {
                [
                    (
                        AreaGeometry::Point {
                            radius_x: 0.01,
                            radius_y: 0.02,
                        },
                        50.0,
                        17,
                    ),
                    (
                        AreaGeometry::Strip {
                            radius: 0.0114,
                            width: 60e-6,
                        },
                        1.95e5,
                        6,
                    ),
                ]
                .map(|(geo, load, ny)| (cav, geo, load, ny))
            })
        {
            let c = contact(geometry, load);
            let settings = AreaSolverSettings {
                nx: 21,
                ny,
                cavitation,
                ..Default::default()
            };
            let mut solver = AreaSolver::new(&c, &settings).unwrap();
            let g = solver.g;
            let n = g.n();
            let texture: Vec<f64> = (0..n)
                .map(|k| 0.2e-6 * ((k % g.nx) as f64 * 0.9 + (k / g.nx) as f64 * 1.3).sin())
                .collect();
            let problem = AreaProblem {
                texture,
                ..AreaProblem::smooth(c)
            };
            let (mut p, h0) = solver.hertz_start(&problem);
            for (k, v) in p.iter_mut().enumerate() {
                if g.is_unknown(k % g.nx, k / g.nx) {
                    *v = (*v + 0.05) * (1.0 + 0.1 * (k as f64).sin());
                    if cavitation == Cavitation::MassConserving && k % g.nx > 14 {
                        *v = -0.3 + 0.1 * (k as f64).sin();
                    }
                }
            }
            let m = Model::new(&problem, &settings, g);
            let ev = solver.evaluate(&m, &p, h0);
            let diag = solver.diagonal(&m, &ev);
            let (_, mut rows) = solver.rows(&m, &ev, &p, &diag, true);
            for (k, r) in rows.iter_mut().enumerate() {
                if g.is_unknown(k % g.nx, k / g.nx) {
                    r.scale = -1.0 / diag[k];
                }
            }
            let mut worst = 0.0f64;
            let mut e = vec![0.0; n + 1];
            let mut jv = vec![0.0; n + 1];
            for col in (0..n).step_by(7).chain([n]) {
                if col < n && !g.is_unknown(col % g.nx, col / g.nx) {
                    continue;
                }
                e.iter_mut().for_each(|v| *v = 0.0);
                e[col] = 1.0;
                solver.jacobian_apply(&rows, &e, &mut jv);
                let hstep = 1e-6;
                let (mut pp, mut pm) = (p.clone(), p.clone());
                let (mut h0p, mut h0m) = (h0, h0);
                if col < n {
                    pp[col] += hstep;
                    pm[col] -= hstep;
                } else {
                    h0p += hstep;
                    h0m -= hstep;
                }
                let rp = solver.evaluate(&m, &pp, h0p).r;
                let rm = solver.evaluate(&m, &pm, h0m).r;
                for k in 0..n {
                    if !g.is_unknown(k % g.nx, k / g.nx) {
                        continue;
                    }
                    let fd = -(rp[k] - rm[k]) / (2.0 * hstep) / diag[k];
                    let scale = 1.0 + fd.abs().max(jv[k].abs());
                    worst = worst.max((jv[k] - fd).abs() / scale);
                }
                // Load row: dX dY / W per pressure unknown, 0 for H0.
                let expect = if col < n {
                    g.dx * g.dy / g.load_target
                } else {
                    0.0
                };
                assert!((jv[n] - expect).abs() < 1e-12);
            }
            assert!(
                worst < 1e-5,
                "{geometry:?}: worst relative error {worst:.3e}"
            );
        }
    }
}
