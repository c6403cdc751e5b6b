//! Isothermal (or prescribed-temperature) EHL of a line contact, smooth or with a stationary
//! texture profile, by Newton–Raphson on the discretized unified Reynolds and load equations.
//!
//! # Equations
//! Steady Reynolds (paper Eq. 14 in 1-D) with the gap of Eq. 17 and the load balance Eq. 19:
//! `d/dx(rho h^3/(12 eta#) dp/dx) = u_e d(rho h)/dx`, `h = h0 + x^2/(2R) + V(x) + delta(x)`,
//! `∫ p dx = w'`, `p >= 0`. In Hertzian units `X = x/b`, `P = p/p_H`, `H = h R/b^2`,
//! `rho_bar = rho/rho0`, `eta_bar = eta#/eta0`:
//! `d/dX(eps dP/dX) - d(rho_bar H)/dX = 0`, `eps = rho_bar H^3/(eta_bar lambda)`,
//! `lambda = 12 eta0 u_e R^2/(b^3 p_H)`, `H = H0 + X^2/2 - (1/pi)∫P ln|X - S| dS + delta R/b^2`,
//! `∫P dX = pi/2`.
//!
//! Unified (Hu & Zhu 2000): one equation everywhere; `eps` uses `max(H, 0)^3`, so where the film
//! vanishes the Poiseuille term drops out and the Couette term alone fixes the pressure.
//!
//! # Discretization
//! Poiseuille term by central differences with `eps` averaged to half nodes; Couette term by
//! upwind differences (second-order backward by default, first order on request, first order at
//! the first interior node). Dirichlet `P = 0` at both ends of `[x_start, x_end] b`.
//!
//! # Why Newton, and how its steps are solved
//! In the Hertz zone `eps/dX^2` is 10^-10 or smaller: the equation is the first-kind integral
//! equation `d(rho H)/dX = 0` for P, which point relaxation cannot solve (Venner needs Jacobi
//! distributive relaxation there; Hu & Zhu keep the deformation's diagonal). Newton–Raphson
//! with the full Jacobian `dR/dP = T + D K` (T tridiagonal Poiseuille part, D the banded
//! derivative of the residual with respect to the film, K the dense influence matrix) treats all
//! of these regimes alike, and converges quadratically from a Hertzian guess even at `p_H` of
//! 1 GPa and Moes M of several hundred. Grid sequencing (solve on N/2, N/4, ... down to 64
//! nodes, interpolate upwards) cuts the fine-grid Newton steps to a few.
//!
//! The Jacobian is dense (K couples every pressure to every film), so a dense LU costs O(N^3)
//! per step ([`NewtonLinearSolver::DenseLu`], kept as the reference and as a fallback). The
//! default from [`GMRES_MIN_NODES`] nodes is inexact Newton–Krylov
//! ([`NewtonLinearSolver::Gmres`]): restarted GMRES on `J v = A v + B (K v) + ...`, one
//! O(N log N) kernel application per product, right-preconditioned by a banded LU of `A + B K`
//! with `B K` kept only within 4 columns of the diagonal (bordered by the `H0` column and the
//! load row). `B` is a difference operator along the film, so `B K` decays like the Hilbert
//! kernel `1/(X - S)` away from the diagonal; what the band drops is smooth, and GMRES removes
//! it in 2–5 products per Newton step. Eisenstat–Walker forcing terms keep early steps cheap;
//! the line search and convergence test are the dense path's, so both paths stop at the same
//! discrete solution (to ~1e-14 relative on the benchmark and test cases). Measured at 1024
//! nodes (heavy smooth case, dev profile, one core): dense ~350 ms, Newton–Krylov ~10 ms; a
//! wider band (8, 16, 32) saves GMRES products but costs more in the band LU than it saves.
//!
//! Cavitation `P >= 0` is the complementarity `P >= 0, R <= 0, P R = 0`, handled as a
//! semismooth Newton method on `min(P_i, -R_i/d_i) = 0` (`d_i = -dR_i/dP_i > 0`): each step
//! chooses per node the row `P_i = 0` (when a local Newton update would give `P_i <= 0`, the
//! Christopherson condition) or the Reynolds row. With
//! [`LineSolverSettings::contact_constraint`] (moving-texture windows) a third branch
//! `c H_i` joins the minimum, so a node whose film would close carries the contact pressure
//! that keeps it at zero. A backtracking line search on the residual norm globalizes the
//! iteration.
//!
//! References: Hu & Zhu, Tribol. Trans. 43 (2000) 443–452; Venner & Lubrecht, *Multilevel
//! methods in lubrication* (2000); Wang et al., Materials 15 (2022) 2075, Eqs. 14–25.
//!
//! # Modules
//! * `sequencing`: the entry points [`solve`], [`solve_dense`], [`solve_fft`] and the grid
//!   sequencing of a cold start;
//! * `model`: the discrete Reynolds residual on the grid (local rheology from the shared
//!   per-node module of the lubrication models);
//! * `jacobian`: the complementarity form and its structured Jacobian;
//! * `linear`: the linear solvers of the Newton steps (dense LU, banded LU, band
//!   preconditioner, GMRES);
//! * `newton`: the semismooth Newton iteration and its line search;
//! * `outputs`: film, friction, damping and forces of a converged state.

mod jacobian;
mod linear;
mod model;
mod newton;
mod outputs;
mod sequencing;
#[cfg(test)]
mod tests;

use serde::{Deserialize, Serialize};

use super::film_formulas::{HertzLine, LineFilmInputs, hertz_line};
use super::rheology::Lubricant;
use crate::error::{CimtError, Result};

pub(crate) use sequencing::{resample, solve_trial};
pub use sequencing::{solve, solve_dense, solve_fft, start_residual};

/// Operating conditions of a line contact.
#[derive(Debug, Clone, PartialEq)]
pub struct LineContact {
    /// Load per unit face width w', N/m.
    pub load_per_length: f64,
    /// Reduced radius of curvature R, m.
    pub radius: f64,
    /// Reduced (plane-strain) modulus E', Pa (`2/E' = Σ (1 - nu^2)/E`).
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

impl LineContact {
    /// Entrainment speed `u_e = (u1 + u2)/2`, m/s.
    pub fn entrainment_speed(&self) -> f64 {
        0.5 * (self.u1 + self.u2)
    }
    /// Sliding speed `u_s = u1 - u2`, m/s.
    pub fn sliding_speed(&self) -> f64 {
        self.u1 - self.u2
    }
    /// Hertz half-width and peak pressure of this contact.
    pub fn hertz(&self) -> Result<HertzLine> {
        hertz_line(self.load_per_length, self.radius, self.e_reduced)
    }
    /// The inputs of the film-thickness formulas (alpha from the lubricant's Roelands law).
    pub fn film_inputs(&self) -> LineFilmInputs {
        LineFilmInputs {
            load_per_length: self.load_per_length,
            radius: self.radius,
            entrainment_speed: self.entrainment_speed(),
            e_reduced: self.e_reduced,
            eta0: self.lubricant.eta0,
            alpha: self.lubricant.alpha(),
        }
    }
    /// Checks the inputs; names the offending field.
    pub fn validate(&self) -> Result<()> {
        for (f, v) in [
            ("load_per_length", self.load_per_length),
            ("radius", self.radius),
            ("e_reduced", self.e_reduced),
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

/// Which viscosity enters the Reynolds flow factor and the film shear. A limiting shear stress
/// of the lubricant caps the film shear (friction, C_m) only, not the flow factor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Rheology {
    /// Low-shear Roelands viscosity everywhere (shear stress `eta u_s/h`, capped by a limiting
    /// shear stress if the lubricant has one).
    Newtonian,
    /// Ree–Eyring effective viscosity eta# (paper Eq. 15) in the flow factor and the shear.
    #[default]
    ReeEyring,
}

/// Upwind scheme of the Couette (wedge) term.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CouetteScheme {
    /// First-order backward difference (most robust with sharp textures).
    FirstOrder,
    /// Second-order backward difference (smooth cases).
    #[default]
    SecondOrder,
    /// Second-order upwind face values with van Leer's limiter (total variation
    /// diminishing): second order where the film mass is smooth, first order at its extrema
    /// and jumps, so a film fraction it transports stays within [0, 1] (see the module
    /// `couette`). Under the characteristic time scheme its time-level feet are first order.
    Limited,
}

impl CouetteScheme {
    /// The scheme of a gear contact: second order when smooth; when textured, the limited
    /// scheme where the grid puts at least [`LIMITED_MIN_NODES_PER_FEATURE`] nodes on the
    /// shortest texture feature (`nodes_per_feature`), else the first-order scheme (robust on
    /// grids that do not resolve the texture, where the limited scheme's discrete problem
    /// can have more than one solution in the mixed regime; it smears the film by about one
    /// cell). A texture without a feature length (None) takes the first-order scheme.
    pub fn for_texture(textured: bool, nodes_per_feature: Option<f64>) -> Self {
        match (textured, nodes_per_feature) {
            (false, _) => CouetteScheme::SecondOrder,
            (true, Some(n)) if n >= LIMITED_MIN_NODES_PER_FEATURE => CouetteScheme::Limited,
            (true, _) => CouetteScheme::FirstOrder,
        }
    }
}

/// Nodes per shortest texture feature from which textured contacts use the limited Couette
/// scheme ([`CouetteScheme::for_texture`]): the fewest with which a textured result can be
/// called resolved (`run::ehl::discretization::MIN_NODES_PER_FEATURE`).
pub const LIMITED_MIN_NODES_PER_FEATURE: f64 = 8.0;

/// How each Newton step's linear system `J s = -F` is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum NewtonLinearSolver {
    /// [`NewtonLinearSolver::DenseLu`] below [`GMRES_MIN_NODES`] nodes, otherwise
    /// [`NewtonLinearSolver::Gmres`] (default).
    #[default]
    Auto,
    /// The dense Jacobian (O(N^2) to form) and a dense LU (O(N^3)) every step.
    DenseLu,
    /// Inexact Newton–Krylov: restarted GMRES on the matrix-free Jacobian (one deformation
    /// evaluation per product), right-preconditioned by a banded LU of the Jacobian with the
    /// elastic coupling truncated to a band, with Eisenstat–Walker forcing terms. A step that
    /// the line search rejects is retried with a tight GMRES solve, then with the dense LU; a
    /// grid level that does not converge is solved again from the same start with the dense
    /// LU, so this path is never less robust than [`NewtonLinearSolver::DenseLu`].
    Gmres,
}

/// Magnitude below which a negative film is round-off, m: where the contact constraint is
/// active the film is zero to about 1e-20 m; a film below `-FILM_ROUND_OFF` means the
/// surfaces interpenetrate.
pub const FILM_ROUND_OFF: f64 = 1e-12;

/// Grid size from which [`NewtonLinearSolver::Auto`] uses GMRES. Below it the dense LU costs
/// under a millisecond per step, and the coarsest cascade level (64 nodes, where a texture is
/// barely resolved) then follows exactly the dense path.
pub const GMRES_MIN_NODES: usize = 128;

/// Settings of the line-contact solver, with documented defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LineSolverSettings {
    /// Number of grid nodes (default 512; at least 16).
    pub nodes: usize,
    /// Inlet end of the domain in Hertz half-widths (default -4.5).
    pub x_start: f64,
    /// Outlet end of the domain in Hertz half-widths (default 1.5).
    pub x_end: f64,
    /// Rheology (default Ree–Eyring).
    pub rheology: Rheology,
    /// Couette upwind scheme (default second order).
    pub couette: CouetteScheme,
    /// Convergence: max |Newton update of P| (P = p/p_H) below this (default 1e-9).
    pub tolerance: f64,
    /// Convergence whatever the last update: the scaled residual (max norm, in units of
    /// P) below this (default 1e-10). The update test lags one iteration behind the
    /// residual (near the solution the step that brings the residual to 1e-11 still moves
    /// the pressure by about 1e-5, the next by 1e-11), and that extra iteration, the
    /// costliest in GMRES products, changes the solution by less than 1e-10. Moving-texture
    /// time steps take a looser one
    /// ([`crate::lubrication::transient::WindowSettings::step_residual`]).
    pub residual_tolerance: f64,
    /// Maximum Newton iterations per grid level (default 80).
    pub max_iterations: usize,
    /// Film below which a cell counts as asperity contact (boundary friction, excluded from
    /// C_m), m (default 5e-9).
    pub contact_film: f64,
    /// Grid sequencing: first solve on about nodes/4 and interpolate (default true; only used
    /// without a warm start and when nodes >= 128).
    pub grid_sequencing: bool,
    /// Linear solver of the Newton steps (default [`NewtonLinearSolver::Auto`]).
    pub linear_solver: NewtonLinearSolver,
    /// The contact constraint of the mixed regime: the film may not be negative, `H >= 0`,
    /// and a node where it is active carries the contact pressure that keeps the surfaces
    /// apart (through the same elastic operator). Default false: steady solves use the
    /// unified equation alone, whose films in the dry limit stay within about 1 nm of zero
    /// (validated against the dry contact solver) while the constraint made its lowest-speed
    /// solves stop converging; moving-texture windows switch it on
    /// ([`crate::lubrication::transient::WindowSettings::contact_constraint`]), where
    /// without it films of -0.18 µm appeared.
    pub contact_constraint: bool,
}

impl Default for LineSolverSettings {
    fn default() -> Self {
        LineSolverSettings {
            nodes: 512,
            x_start: -4.5,
            x_end: 1.5,
            rheology: Rheology::ReeEyring,
            couette: CouetteScheme::SecondOrder,
            tolerance: 1e-9,
            residual_tolerance: 1e-10,
            max_iterations: 80,
            contact_film: 5e-9,
            grid_sequencing: true,
            linear_solver: NewtonLinearSolver::Auto,
            contact_constraint: false,
        }
    }
}

impl LineSolverSettings {
    /// Checks the settings; names the offending field.
    pub fn validate(&self) -> Result<()> {
        if self.nodes < 16 {
            return Err(CimtError::invalid("nodes", self.nodes, "must be >= 16"));
        }
        if !(self.x_start.is_finite()
            && self.x_end.is_finite()
            && self.x_start < -1.0
            && self.x_end > 1.0)
        {
            return Err(CimtError::invalid(
                "x_start..x_end",
                format!("{}..{}", self.x_start, self.x_end),
                "must satisfy x_start < -1 < 1 < x_end (Hertz half-widths)",
            ));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(CimtError::invalid(
                "tolerance",
                self.tolerance,
                "must be > 0",
            ));
        }
        if !(self.residual_tolerance.is_finite() && self.residual_tolerance > 0.0) {
            return Err(CimtError::invalid(
                "residual_tolerance",
                self.residual_tolerance,
                "must be > 0",
            ));
        }
        if self.max_iterations == 0 {
            return Err(CimtError::invalid("max_iterations", 0, "must be >= 1"));
        }
        if !(self.contact_film.is_finite() && self.contact_film >= 0.0) {
            return Err(CimtError::invalid(
                "contact_film",
                self.contact_film,
                "must be >= 0 m",
            ));
        }
        Ok(())
    }

    /// Grid spacing in Hertz half-widths.
    pub fn dx(&self) -> f64 {
        (self.x_end - self.x_start) / (self.nodes - 1) as f64
    }

    /// True when the Newton steps on this grid are solved by GMRES (see
    /// [`NewtonLinearSolver`]).
    pub fn uses_gmres(&self) -> bool {
        match self.linear_solver {
            NewtonLinearSolver::Auto => self.nodes >= GMRES_MIN_NODES,
            NewtonLinearSolver::DenseLu => false,
            NewtonLinearSolver::Gmres => true,
        }
    }
}

/// A line-contact problem: conditions plus optional fields on the solver's grid.
#[derive(Debug, Clone, PartialEq)]
pub struct LineProblem {
    /// Operating conditions.
    pub contact: LineContact,
    /// Composite texture `delta(x)` on the grid nodes, m (added to the gap; positive = deeper
    /// gap); empty for a smooth contact.
    pub texture: Vec<f64>,
    /// Temperature rise above `contact.temperature` on the grid nodes, K (enters the viscosity
    /// and density); empty for isothermal.
    pub temperature_rise: Vec<f64>,
    /// Squeeze term of a transient (implicit Euler) step; `None` for steady state.
    pub squeeze: Option<Squeeze>,
}

/// The squeeze term `d(rho h)/dt` of a time step of length `dt`.
#[derive(Debug, Clone, PartialEq)]
pub struct Squeeze {
    /// Time step, s (> 0).
    pub dt: f64,
    /// `rho h` at the previous time level on the grid nodes, kg/m^2
    /// ([`LineSolution::mass_per_area`] of the previous step).
    pub previous_mass_per_area: Vec<f64>,
    /// `rho h` two time levels back, kg/m^2, for the second-order characteristic scheme
    /// (empty: first order).
    pub older_mass_per_area: Vec<f64>,
    /// How the time derivative and the Couette term are discretized.
    pub scheme: TimeScheme,
}

impl Squeeze {
    /// An implicit-Euler step from `previous_mass_per_area` (kg/m^2) over `dt` (s).
    pub fn implicit_euler(dt: f64, previous_mass_per_area: Vec<f64>) -> Self {
        Squeeze {
            dt,
            previous_mass_per_area,
            older_mass_per_area: Vec::new(),
            scheme: TimeScheme::ImplicitEuler,
        }
    }

    /// The time-derivative term of each node as `(dx/dt) (a0_i g_i - known_i)`, `g = rho h`:
    /// returns `(a0, known)` (known in kg/m^2) for a Courant number `courant = u_e dt/dx` and
    /// the grid's Couette scheme (see [`TimeScheme`]).
    pub fn transport_parts(&self, couette: CouetteScheme, courant: f64) -> (Vec<f64>, Vec<f64>) {
        let old = &self.previous_mass_per_area;
        let n = old.len();
        match self.scheme {
            TimeScheme::ImplicitEuler => (vec![1.0; n], old.clone()),
            TimeScheme::Characteristic => {
                let older = &self.older_mass_per_area;
                let second = couette == CouetteScheme::SecondOrder && older.len() == n;
                let mut a0 = vec![1.0; n];
                let mut known = vec![0.0; n];
                for i in 0..n {
                    let foot1 = foot_value(old, i as f64 - courant);
                    if second && i >= 2 {
                        a0[i] = 1.5;
                        known[i] = 2.0 * foot1 - 0.5 * foot_value(older, i as f64 - 2.0 * courant);
                    } else {
                        known[i] = foot1;
                    }
                }
                (a0, known)
            }
        }
    }
}

impl TimeScheme {
    /// The scheme's name in problem files and JSON.
    pub fn name(self) -> &'static str {
        match self {
            TimeScheme::ImplicitEuler => "implicit_euler",
            TimeScheme::Characteristic => "characteristic",
        }
    }
}

/// `v` at the fractional node index `s`, linear between nodes, clamped to the ends.
fn foot_value(v: &[f64], s: f64) -> f64 {
    if s <= 0.0 {
        return v[0];
    }
    let i = s.floor() as usize;
    if i + 1 >= v.len() {
        return v[v.len() - 1];
    }
    let f = s - i as f64;
    v[i] * (1.0 - f) + v[i + 1] * f
}

/// Time discretization of a transient line-contact step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TimeScheme {
    /// Implicit Euler for `d(rho h)/dt`, the Couette term by the upwind scheme of
    /// [`LineSolverSettings::couette`] at the new level. Simple, but numerically diffusive:
    /// at one cell per step a wave of 40 cells loses about 1 % of its amplitude per step, so
    /// short texture waves are flattened on their way through the contact by the scheme
    /// rather than by the physics.
    #[default]
    ImplicitEuler,
    /// The Couette and squeeze terms together as the derivative of `rho h` along the
    /// characteristic `dx/dt = u_e`: `(g_i^n - g^{n-1}(x_i - u_e dt))/dt` (first order, and at
    /// the first interior node) or `(1.5 g_i^n - 2 g^{n-1}(x_i - u_e dt) + 0.5 g^{n-2}(x_i -
    /// 2 u_e dt))/dt` (second order, when the Couette scheme is second order and two old
    /// levels are given), the foot values interpolated linearly between nodes (clamped at the
    /// inlet node). With `dt = dx/u_e` the feet are nodes and pure transport is exact: a
    /// pattern carried with the entrainment speed crosses the contact undamped. A steady
    /// field is a fixed point of the same order as the steady upwind scheme.
    Characteristic,
}

impl LineProblem {
    /// A smooth, isothermal, steady problem.
    pub fn smooth(contact: LineContact) -> Self {
        LineProblem {
            contact,
            texture: Vec::new(),
            temperature_rise: Vec::new(),
            squeeze: None,
        }
    }
}

/// How a solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolveStatus {
    /// The update and residual fell below tolerance.
    Converged,
    /// The iteration limit was reached first.
    MaxIterations,
    /// The line search could not reduce the residual.
    Stalled,
}

/// A converged (or not) line-contact solution, SI units, per unit face width.
#[derive(Debug, Clone, PartialEq)]
pub struct LineSolution {
    /// Node positions, m (Hertz centre at 0).
    pub x: Vec<f64>,
    /// Pressure, Pa.
    pub pressure: Vec<f64>,
    /// Film thickness, m.
    pub film: Vec<f64>,
    /// Mass per unit area `rho h` on the nodes, kg/m^2 (the previous level of a transient step).
    pub mass_per_area: Vec<f64>,
    /// Effective viscosity eta# used in the flow factor, Pa s.
    pub viscosity: Vec<f64>,
    /// Mid-film shear stress (signed with u_s; zero in contact cells), Pa.
    pub shear_stress: Vec<f64>,
    /// True where the cell is mostly asperity contact (`contact_weight >= 0.5`).
    pub in_contact: Vec<bool>,
    /// Asperity-contact weight per cell: 1 at `film <= 0`, 0 at `film >= contact_film`,
    /// linear in between. A cell carries `weight mu_b p` of boundary friction and
    /// `(1 - weight)` of its film shear (and C_m).
    pub contact_weight: Vec<f64>,
    /// Rigid-body film constant h0, m (includes the constant of the log kernel).
    pub h0: f64,
    /// Film at x = 0 (linear interpolation), m.
    pub central_film: f64,
    /// Minimum film over the domain, m.
    pub min_film: f64,
    /// Position of the minimum film, m.
    pub min_film_x: f64,
    /// Peak pressure, Pa.
    pub peak_pressure: f64,
    /// Integrated load ∫p dx, N/m.
    pub load: f64,
    /// Fraction of the load carried by asperity-contact cells, dimensionless.
    pub contact_load_ratio: f64,
    /// Friction per unit width at mid-film (paper Eq. 21): film shear of film cells plus
    /// mu_b p in contact cells, signed with u_s = u1 - u2, N/m.
    pub friction_force: f64,
    /// Friction coefficient `friction_force / w'`.
    pub friction_coefficient: f64,
    /// Viscous damping per unit width C_m = Σ_film eta#/h dx (paper Eq. 25), N s/m^2.
    pub damping: f64,
    /// Sliding friction per unit width F_s = C_m u_s + Σ_contact mu_b p dx (Eq. 25), N/m.
    pub sliding_friction: f64,
    /// Rolling friction per unit width F_r = Σ (h/2) dp/dx dx (Eq. 25), N/m.
    pub rolling_friction: f64,
    /// Hertz reference of the contact.
    pub hertz: HertzLine,
    /// Newton iterations (all grid levels).
    pub iterations: usize,
    /// Deformation evaluations (all grid levels; with GMRES one per Jacobian product).
    pub deformation_evaluations: usize,
    /// GMRES iterations (all grid levels; 0 with the dense LU).
    pub linear_iterations: usize,
    /// Newton steps solved by the dense LU (all grid levels).
    pub dense_steps: usize,
    /// Exact Newton steps solved by wide-band-preconditioned GMRES instead of the dense LU,
    /// on levels above 520 unknowns (all grid levels).
    pub wide_band_steps: usize,
    /// Final max |Newton update of P|.
    pub update_norm: f64,
    /// Final residual norm (max over the complementarity rows, in units of P).
    pub residual: f64,
    /// Relative load error |∫p dx - w'| / w'.
    pub load_error: f64,
    /// How the solve ended.
    pub status: SolveStatus,
}

impl LineSolution {
    /// True when the solve converged.
    pub fn converged(&self) -> bool {
        self.status == SolveStatus::Converged
    }
}
