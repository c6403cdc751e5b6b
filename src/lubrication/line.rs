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
//! Christopherson condition) or the Reynolds row. A backtracking line search on the residual
//! norm globalizes the iteration.
//!
//! References: Hu & Zhu, Tribol. Trans. 43 (2000) 443–452; Venner & Lubrecht, *Multilevel
//! methods in lubrication* (2000); Wang et al., Materials 15 (2022) 2075, Eqs. 14–25.

use std::f64::consts::PI;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Mat, Par};
use serde::{Deserialize, Serialize};

use super::deformation::{DenseLineDeformation, FftLineDeformation, LineDeformation};
use super::film_formulas::{HertzLine, LineFilmInputs, hertz_line, moes_line_central};
use super::rheology::Lubricant;
use crate::error::{CimtError, Result};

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
}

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
            max_iterations: 80,
            contact_film: 5e-9,
            grid_sequencing: true,
            linear_solver: NewtonLinearSolver::Auto,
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

/// The squeeze term `d(rho h)/dt` of an implicit-Euler time step of length `dt`.
#[derive(Debug, Clone, PartialEq)]
pub struct Squeeze {
    /// Time step, s (> 0).
    pub dt: f64,
    /// `rho h` at the previous time level on the grid nodes, kg/m^2
    /// ([`LineSolution::mass_per_area`] of the previous step).
    pub previous_mass_per_area: Vec<f64>,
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

/// Solves `problem` with the dense deformation operator.
pub fn solve_dense(problem: &LineProblem, settings: &LineSolverSettings) -> Result<LineSolution> {
    let mut d = DenseLineDeformation::hertzian(settings.nodes, settings.dx());
    solve(problem, settings, &mut d, None)
}

/// Solves `problem` with the DC-FFT deformation operator of the contact engine
/// ([`FftLineDeformation`]; same numbers as [`solve_dense`] to round-off).
pub fn solve_fft(problem: &LineProblem, settings: &LineSolverSettings) -> Result<LineSolution> {
    let mut d = FftLineDeformation::hertzian(settings.nodes, settings.dx())?;
    solve(problem, settings, &mut d, None)
}

/// Solves `problem` on `settings.nodes` nodes with deformation operator `deformation`
/// (Hertzian units, see [`LineDeformation`]). `warm` is a previous solution on the same grid
/// to start from. Non-convergence is reported in [`LineSolution::status`], not as an error.
pub fn solve<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    deformation: &mut D,
    warm: Option<&LineSolution>,
) -> Result<LineSolution> {
    problem.contact.validate()?;
    settings.validate()?;
    let n = settings.nodes;
    if deformation.len() != n {
        return Err(CimtError::invalid(
            "deformation.len()",
            deformation.len(),
            format!("must equal nodes = {n}"),
        ));
    }
    for (name, v) in [
        ("texture", &problem.texture),
        ("temperature_rise", &problem.temperature_rise),
    ] {
        if !v.is_empty() && v.len() != n {
            return Err(CimtError::invalid(
                name,
                v.len(),
                format!("length must be 0 or nodes = {n}"),
            ));
        }
        if v.iter().any(|t| !t.is_finite()) {
            return Err(CimtError::invalid(
                name,
                "non-finite entry",
                "all entries must be finite",
            ));
        }
    }
    if let Some(q) = &problem.squeeze {
        if !(q.dt.is_finite() && q.dt > 0.0) {
            return Err(CimtError::invalid(
                "squeeze.dt",
                q.dt,
                "must be finite and > 0 s",
            ));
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
    let scales = Scales::new(&problem.contact)?;
    let mut totals = Totals::default();
    let start = match warm {
        Some(w) if w.pressure.len() == n => Start {
            p: w.pressure.iter().map(|p| p / scales.p_h).collect(),
            h0: w.h0 * scales.r / (scales.b * scales.b),
        },
        _ if settings.grid_sequencing && n >= 128 => {
            // Cascade: coarsest level (>= 64 nodes) from Hertz, each finer level from the
            // interpolated coarser solution.
            let mut sizes = vec![];
            let mut m = n;
            while (m - 1) / 2 + 1 >= 64 {
                m = (m - 1) / 2 + 1;
                sizes.push(m);
            }
            sizes.reverse();
            let mut prev: Option<Start> = None;
            for &nc in &sizes {
                let coarse_settings = LineSolverSettings {
                    nodes: nc,
                    grid_sequencing: false,
                    ..settings.clone()
                };
                let coarse_problem = LineProblem {
                    contact: problem.contact.clone(),
                    texture: resample(&problem.texture, nc),
                    temperature_rise: resample(&problem.temperature_rise, nc),
                    squeeze: problem.squeeze.as_ref().map(|q| Squeeze {
                        dt: q.dt,
                        previous_mass_per_area: resample(&q.previous_mass_per_area, nc),
                    }),
                };
                // A GMRES level applies the kernel once per Jacobian product: the O(N log N)
                // operator there, the dense reference with the dense LU.
                let coarse = if coarse_settings.uses_gmres() {
                    let mut dc = FftLineDeformation::hertzian(nc, coarse_settings.dx())?;
                    coarse_level(
                        &coarse_problem,
                        &coarse_settings,
                        &scales,
                        &mut dc,
                        prev.take(),
                        &mut totals,
                    )?
                } else {
                    let mut dc = DenseLineDeformation::hertzian(nc, coarse_settings.dx());
                    coarse_level(
                        &coarse_problem,
                        &coarse_settings,
                        &scales,
                        &mut dc,
                        prev.take(),
                        &mut totals,
                    )?
                };
                if coarse.status == SolveStatus::Converged {
                    prev = Some(Start {
                        p: coarse.p,
                        h0: coarse.h0,
                    });
                }
            }
            match prev {
                Some(st) => Start {
                    p: resample(&st.p, n),
                    h0: st.h0,
                },
                None => hertz_start(settings, &scales, deformation, problem),
            }
        }
        _ => hertz_start(settings, &scales, deformation, problem),
    };
    let out = newton_or_dense(problem, settings, &scales, deformation, start)?;
    totals.add(&out);
    Ok(outputs(
        problem,
        settings,
        &scales,
        deformation,
        out,
        &totals,
    ))
}

/// Work counters summed over the grid levels of one solve.
#[derive(Debug, Default)]
struct Totals {
    iterations: usize,
    extra_evals: usize,
    linear_iterations: usize,
    dense_steps: usize,
}

impl Totals {
    fn add(&mut self, out: &NewtonOut) {
        self.iterations += out.iterations;
        self.linear_iterations += out.linear_iterations;
        self.dense_steps += out.dense_steps;
    }
}

/// One coarse level of the grid-sequencing cascade: from the coarser solution `prev`
/// (resampled) or from Hertz.
fn coarse_level<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    scales: &Scales,
    def: &mut D,
    prev: Option<Start>,
    totals: &mut Totals,
) -> Result<NewtonOut> {
    let nc = settings.nodes;
    let cs = match prev {
        Some(st) => Start {
            p: resample(&st.p, nc),
            h0: st.h0,
        },
        None => hertz_start(settings, scales, def, problem),
    };
    let out = newton_or_dense(problem, settings, scales, def, cs)?;
    totals.add(&out);
    totals.extra_evals += def.evaluations();
    Ok(out)
}

/// Linear resampling of a nodal field onto `m` nodes over the same interval (empty stays empty).
fn resample(v: &[f64], m: usize) -> Vec<f64> {
    if v.is_empty() {
        return Vec::new();
    }
    let n = v.len();
    (0..m)
        .map(|k| {
            let s = k as f64 * (n - 1) as f64 / (m - 1) as f64;
            let i = (s.floor() as usize).min(n - 2);
            let t = s - i as f64;
            v[i] * (1.0 - t) + v[i + 1] * t
        })
        .collect()
}

/// Hertzian scales of a contact.
#[derive(Debug, Clone, Copy)]
struct Scales {
    b: f64,
    p_h: f64,
    r: f64,
    lambda: f64,
    hertz: HertzLine,
}

impl Scales {
    fn new(c: &LineContact) -> Result<Self> {
        let hertz = c.hertz()?;
        let b = hertz.half_width;
        let p_h = hertz.max_pressure;
        let lambda = 12.0 * c.lubricant.eta0 * c.entrainment_speed() * c.radius * c.radius
            / (b.powi(3) * p_h);
        Ok(Scales {
            b,
            p_h,
            r: c.radius,
            lambda,
            hertz,
        })
    }
    fn h_scale(&self) -> f64 {
        self.b * self.b / self.r
    }
}

/// [`newton`]; when a GMRES level does not converge, the level again from the same start with
/// the dense LU, so the fast path is never less robust than the dense one (semismooth Newton
/// on a hard textured case can take another path with inexact steps and miss the solution).
fn newton_or_dense<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    s: &Scales,
    def: &mut D,
    start: Start,
) -> Result<NewtonOut> {
    if !settings.uses_gmres() {
        return newton(problem, settings, s, def, start);
    }
    let out = newton(problem, settings, s, def, start.clone())?;
    if out.status == SolveStatus::Converged {
        return Ok(out);
    }
    let dense_settings = LineSolverSettings {
        linear_solver: NewtonLinearSolver::DenseLu,
        ..settings.clone()
    };
    let mut again = newton(problem, &dense_settings, s, def, start)?;
    again.iterations += out.iterations;
    again.linear_iterations += out.linear_iterations;
    again.dense_steps += out.dense_steps;
    Ok(again)
}

#[derive(Clone)]
struct Start {
    p: Vec<f64>,
    h0: f64,
}

fn grid(settings: &LineSolverSettings) -> Vec<f64> {
    let dx = settings.dx();
    (0..settings.nodes)
        .map(|i| settings.x_start + i as f64 * dx)
        .collect()
}

/// Hertz pressure and an H0 that puts the central film at the Moes estimate.
fn hertz_start<D: LineDeformation>(
    settings: &LineSolverSettings,
    s: &Scales,
    def: &mut D,
    problem: &LineProblem,
) -> Start {
    let x = grid(settings);
    let p: Vec<f64> = x
        .iter()
        .map(|&xi| (1.0 - xi * xi).max(0.0).sqrt())
        .collect();
    let mut v = vec![0.0; p.len()];
    def.apply(&p, &mut v);
    let hc = moes_line_central(&problem.contact.film_inputs()) / s.h_scale();
    let ic = x
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .map(|(i, _)| i)
        .unwrap_or(0);
    let tex = problem.texture.get(ic).copied().unwrap_or(0.0) / s.h_scale();
    Start {
        p,
        h0: hc - 0.5 * x[ic] * x[ic] - v[ic] - tex,
    }
}

struct NewtonOut {
    p: Vec<f64>,
    h: Vec<f64>,
    h0: f64,
    iterations: usize,
    linear_iterations: usize,
    dense_steps: usize,
    update: f64,
    residual: f64,
    status: SolveStatus,
}

/// Local film properties at a node in Hertzian units.
struct Local {
    rho: f64,
    drho: f64,
    eps: f64,
    deps_dp: f64,
    deps_dh: f64,
}

struct Model<'a> {
    problem: &'a LineProblem,
    settings: &'a LineSolverSettings,
    s: Scales,
    /// Squeeze: (dX / dT, previous rho_bar H per node), dT = dt u_e / b.
    squeeze: Option<(f64, Vec<f64>)>,
}

impl<'a> Model<'a> {
    fn new(problem: &'a LineProblem, settings: &'a LineSolverSettings, s: Scales) -> Self {
        let squeeze = problem.squeeze.as_ref().map(|q| {
            let dt_bar = q.dt * problem.contact.entrainment_speed() / s.b;
            let scale = problem.contact.lubricant.rho0 * s.h_scale();
            (
                settings.dx() / dt_bar,
                q.previous_mass_per_area.iter().map(|v| v / scale).collect(),
            )
        });
        Model {
            problem,
            settings,
            s,
            squeeze,
        }
    }
}

impl Model<'_> {
    fn temperature(&self, i: usize) -> f64 {
        self.problem.contact.temperature
            + self.problem.temperature_rise.get(i).copied().unwrap_or(0.0)
    }

    /// Effective viscosity eta#/eta0 at dimensionless (P, H).
    fn eta_bar(&self, i: usize, p: f64, h: f64) -> f64 {
        let l = &self.problem.contact.lubricant;
        let eta = l.viscosity(p * self.s.p_h, self.temperature(i));
        self.eta_bar_from(eta, p, h)
    }

    /// [`Model::eta_bar`] from the low-shear viscosity `eta` (Pa s) at P (so that film
    /// perturbations at fixed P need no new Roelands evaluation).
    fn eta_bar_from(&self, eta: f64, p: f64, h: f64) -> f64 {
        let c = &self.problem.contact;
        let l = &c.lubricant;
        let pp = p * self.s.p_h;
        let e = match self.settings.rheology {
            Rheology::Newtonian => eta,
            Rheology::ReeEyring => {
                // The limiting shear stress caps the traction only (see `outputs`), not the
                // flow factor: its kink would stall the Newton iteration.
                let uncapped = Lubricant {
                    limiting_shear: super::rheology::LimitingShear::None,
                    ..*l
                };
                uncapped.effective_viscosity(
                    eta,
                    c.sliding_speed(),
                    h.max(1e-12) * self.s.h_scale(),
                    pp,
                )
            }
        };
        e / l.eta0
    }

    fn local(&self, i: usize, p: f64, h: f64) -> Local {
        let c = &self.problem.contact;
        let l = &c.lubricant;
        let t = self.temperature(i);
        let pp = p * self.s.p_h;
        let rho = l.density(pp, t) / l.rho0;
        let drho = l.ddensity_dp(pp, t) * self.s.p_h / l.rho0;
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
        let eps = rho * h.powi(3) / (eta * self.s.lambda);
        let (dln_eta_dp, dln_eta_dh) = match self.settings.rheology {
            Rheology::Newtonian => (l.dln_viscosity_dp(pp, t) * self.s.p_h, 0.0),
            Rheology::ReeEyring => {
                let (s_eta, s_h) = l.effective_viscosity_log_slopes(
                    eta_p,
                    c.sliding_speed(),
                    h.max(1e-12) * self.s.h_scale(),
                );
                (l.dln_viscosity_dp(pp, t) * self.s.p_h * s_eta, s_h / h)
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
}

/// Couette upwind coefficients (c0, c1, c2) on (rhoH_i, rhoH_{i-1}, rhoH_{i-2}) at node i.
fn couette_coefficients(scheme: CouetteScheme, i: usize) -> (f64, f64, f64) {
    match scheme {
        CouetteScheme::SecondOrder if i >= 2 => (1.5, -2.0, 0.5),
        _ => (1.0, -1.0, 0.0),
    }
}

struct Evaluation {
    h: Vec<f64>,
    locals: Vec<Local>,
    /// Reynolds residual (scaled by dX) at interior nodes, 0 at the ends.
    r: Vec<f64>,
}

fn evaluate<D: LineDeformation>(
    m: &Model,
    def: &mut D,
    x: &[f64],
    p: &[f64],
    h0: f64,
    kp: &mut [f64],
) -> Evaluation {
    let n = p.len();
    let dx = m.settings.dx();
    def.apply(p, kp);
    let hs = m.s.h_scale();
    let h: Vec<f64> = (0..n)
        .map(|i| {
            h0 + 0.5 * x[i] * x[i] + kp[i] + m.problem.texture.get(i).copied().unwrap_or(0.0) / hs
        })
        .collect();
    let locals: Vec<Local> = (0..n).map(|i| m.local(i, p[i], h[i])).collect();
    let mut r = vec![0.0; n];
    for i in 1..n - 1 {
        let ep = 0.5 * (locals[i].eps + locals[i + 1].eps);
        let em = 0.5 * (locals[i].eps + locals[i - 1].eps);
        let (c0, c1, c2) = couette_coefficients(m.settings.couette, i);
        let mut couette = c0 * locals[i].rho * h[i] + c1 * locals[i - 1].rho * h[i - 1];
        if c2 != 0.0 {
            couette += c2 * locals[i - 2].rho * h[i - 2];
        }
        if let Some((k, old)) = m.squeeze.as_ref() {
            couette += k * (locals[i].rho * h[i] - old[i]);
        }
        r[i] = (ep * (p[i + 1] - p[i]) - em * (p[i] - p[i - 1])) / dx - couette;
    }
    Evaluation { h, locals, r }
}

/// Dense LU solve `a x = rhs` (a overwritten), sequential.
fn lu_solve(a: &mut Mat<f64>, rhs: &mut Mat<f64>) {
    let n = a.nrows();
    let par = Par::Seq;
    let mut perm = vec![0usize; n];
    let mut perm_inv = vec![0usize; n];
    let mut buf = MemBuffer::new(factor::lu_in_place_scratch::<usize, f64>(
        n,
        n,
        par,
        Default::default(),
    ));
    let (_, perm_ref) = factor::lu_in_place(
        a.as_mut(),
        &mut perm,
        &mut perm_inv,
        par,
        MemStack::new(&mut buf),
        Default::default(),
    );
    let mut buf2 = MemBuffer::new(solve::solve_in_place_scratch::<usize, f64>(n, 1, par));
    solve::solve_in_place(
        a.as_ref(),
        a.as_ref(),
        perm_ref,
        rhs.as_mut(),
        par,
        MemStack::new(&mut buf2),
    );
}

/// The complementarity residual F (n - 1 entries: interior nodes, then load) in the min form
/// `phi(a, b) = min(a, b)`, `a = P_i`, `b = -R_i/d_i`, and the (generalized) partial
/// derivatives (dphi/da, dphi/db) per node.
fn complementarity(
    ev: &Evaluation,
    p: &[f64],
    diag: &[f64],
    dx: f64,
    load_target: f64,
) -> (Vec<f64>, Vec<(f64, f64)>) {
    let n = p.len();
    let mut f = vec![0.0; n - 1];
    let mut w = vec![(1.0, 0.0); n];
    for i in 1..n - 1 {
        let a = p[i];
        let b = -ev.r[i] / diag[i];
        if a <= b {
            f[i - 1] = a;
            w[i] = (1.0, 0.0);
        } else {
            f[i - 1] = b;
            w[i] = (0.0, 1.0);
        }
    }
    let load: f64 = p.iter().sum::<f64>() * dx;
    f[n - 2] = (load - load_target) / load_target;
    (f, w)
}

/// The positive scaling `d_i` of the complementarity rows: the Poiseuille diagonal plus the
/// elastic self-influence of the Couette term, `(eps_{i+1/2} + eps_{i-1/2})/dX + rho_i K_0`
/// (plus the compressibility part). Any positive scaling gives the same solution set; this one
/// makes `-R_i/d_i` the local (Gauss–Seidel) pressure update, so `min(P_i, -R_i/d_i) = 0` is
/// the Christopherson condition.
fn diagonal<D: LineDeformation>(m: &Model, def: &D, ev: &Evaluation, p: &[f64]) -> Vec<f64> {
    let n = p.len();
    let dx = m.settings.dx();
    let k0 = def.diagonal();
    (0..n)
        .map(|i| {
            if i == 0 || i == n - 1 {
                return 1.0;
            }
            let ep = 0.5 * (ev.locals[i].eps + ev.locals[i + 1].eps);
            let em = 0.5 * (ev.locals[i].eps + ev.locals[i - 1].eps);
            let v =
                (ep + em) / dx + ev.locals[i].rho * k0.abs() + (ev.locals[i].drho * ev.h[i]).abs();
            v.max(1e-300)
        })
        .collect()
}

/// The Jacobian of F in structured form. Rows `r = 0..N-3` are the complementarity rows of the
/// interior nodes `i = r + 1`, row `N-2` the load row; columns `0..N-3` are `P_1..P_{N-2}`,
/// column `N-2` is `H0`:
/// `J = [A + B K_int | c ; l 1^T | 0]`, with `A` the direct pressure derivatives (band offsets
/// -2..=1, the `dphi/da` weight on the diagonal), `B` the film derivatives (row `r` couples the
/// films of nodes `r-1..=r+2`), `K_int` the interior columns of the elastic kernel, `c = B 1`
/// the film constant column and `l = dX/(pi/2)` the load row.
struct StructuredJacobian {
    /// Per row: coefficients of the columns `r + o - 2`, `o = 0..4`.
    a: Vec<[f64; 4]>,
    /// Per row: coefficients of the films of nodes `r + o - 1`, `o = 0..4`.
    b: Vec<[f64; 4]>,
    /// The `H0` column.
    c: Vec<f64>,
    /// The load-row entry of every pressure column.
    load: f64,
}

impl StructuredJacobian {
    fn new(m: &Model, ev: &Evaluation, p: &[f64], diag: &[f64], fbw: &[(f64, f64)]) -> Self {
        let settings = m.settings;
        let n = p.len();
        let dx = settings.dx();
        let load_target = 0.5 * PI;
        let mut a = vec![[0.0f64; 4]; n - 2];
        let mut b = vec![[0.0f64; 4]; n - 2];
        let mut c = vec![0.0f64; n - 2];
        for i in 1..n - 1 {
            let r = i - 1;
            let (wa, wb) = fbw[i];
            a[r][2] = wa;
            if wb == 0.0 {
                continue;
            }
            let l = &ev.locals;
            let (c0, c1, c2) = couette_coefficients(settings.couette, i);
            let ep = 0.5 * (l[i].eps + l[i + 1].eps);
            let em = 0.5 * (l[i].eps + l[i - 1].eps);
            let gp = p[i + 1] - p[i];
            let gm = p[i] - p[i - 1];
            // Direct pressure derivatives.
            let mut dp = [0.0f64; 4]; // P_{i-2}, P_{i-1}, P_i, P_{i+1}
            dp[3] = ep / dx + 0.5 * l[i + 1].deps_dp * gp / dx;
            let k_sq = m.squeeze.as_ref().map_or(0.0, |q| q.0);
            dp[2] = -(ep + em) / dx + 0.5 * l[i].deps_dp * (gp - gm) / dx
                - (c0 + k_sq) * l[i].drho * ev.h[i];
            dp[1] = em / dx - 0.5 * l[i - 1].deps_dp * gm / dx - c1 * l[i - 1].drho * ev.h[i - 1];
            if c2 != 0.0 {
                dp[0] = -c2 * l[i - 2].drho * ev.h[i - 2];
            }
            // Film derivatives.
            let mut dh = [0.0f64; 4];
            dh[3] = 0.5 * l[i + 1].deps_dh * gp / dx;
            dh[2] = 0.5 * l[i].deps_dh * (gp - gm) / dx - (c0 + k_sq) * l[i].rho;
            dh[1] = -0.5 * l[i - 1].deps_dh * gm / dx - c1 * l[i - 1].rho;
            if c2 != 0.0 {
                dh[0] = -c2 * l[i - 2].rho;
            }
            let scale = -wb / diag[i];
            for (o, &d) in dp.iter().enumerate() {
                let node = i + o;
                if (2..n + 1).contains(&node) {
                    let node = node - 2;
                    if node >= 1 && node <= n - 2 {
                        a[r][o] += scale * d;
                    }
                }
            }
            let mut dh0 = 0.0;
            for (o, &d) in dh.iter().enumerate() {
                if d == 0.0 || i + o < 2 {
                    continue;
                }
                dh0 += d;
                b[r][o] = scale * d;
            }
            c[r] = scale * dh0;
        }
        StructuredJacobian {
            a,
            b,
            c,
            load: dx / load_target,
        }
    }

    /// Number of unknowns (`N - 1`).
    fn len(&self) -> usize {
        self.c.len() + 1
    }

    /// `out = J v` with one kernel application (`e`, `u`: scratch of N entries).
    fn apply<D: LineDeformation>(
        &self,
        def: &mut D,
        v: &[f64],
        out: &mut [f64],
        e: &mut [f64],
        u: &mut [f64],
    ) {
        let np = self.c.len();
        let n = np + 2;
        e[0] = 0.0;
        e[n - 1] = 0.0;
        e[1..n - 1].copy_from_slice(&v[..np]);
        def.apply(e, u);
        let vh = v[np];
        for r in 0..np {
            let (ar, br) = (&self.a[r], &self.b[r]);
            let mut s = self.c[r] * vh;
            for o in 0..4 {
                // Column r + o - 2 (pressure), node r + o - 1 (film).
                if r + o >= 2 && r + o - 2 < np {
                    s += ar[o] * v[r + o - 2];
                }
                if r + o >= 1 {
                    s += br[o] * u[r + o - 1];
                }
            }
            out[r] = s;
        }
        out[np] = self.load * v[..np].iter().sum::<f64>();
    }

    /// The dense Jacobian (row-major, `len()^2`).
    fn dense(&self, kernel: &[f64], jac: &mut [f64]) {
        let np = self.c.len();
        let nu = np + 1;
        jac.iter_mut().for_each(|v| *v = 0.0);
        for r in 0..np {
            let row = &mut jac[r * nu..(r + 1) * nu];
            for o in 0..4 {
                if r + o >= 2 && r + o - 2 < np {
                    row[r + o - 2] = self.a[r][o];
                }
            }
            for o in 0..4 {
                let sd = self.b[r][o];
                if sd == 0.0 || r + o < 1 {
                    continue;
                }
                let mnode = r + o - 1;
                for k in 1..np + 1 {
                    row[k - 1] += sd * kernel[mnode.abs_diff(k)];
                }
            }
            row[nu - 1] += self.c[r];
        }
        let row = &mut jac[np * nu..nu * nu];
        for v in row.iter_mut().take(np) {
            *v = self.load;
        }
    }

    /// The pressure block `A + B K_int` truncated to the band `|column - row| <= w`
    /// (`w >= 2`), LU-factored.
    fn banded(&self, kernel: &[f64], w: usize) -> BandLu {
        let np = self.c.len();
        let mut lu = BandLu::zeros(np, w, w);
        let width = lu.width;
        for r in 0..np {
            let lo = r.saturating_sub(w);
            let hi = (r + w).min(np - 1);
            // Row r holds column col at offset col + w - r.
            let row = &mut lu.ab[r * width + lo + w - r..=r * width + hi + w - r];
            for o in 0..4 {
                let bo = self.b[r][o];
                if bo == 0.0 || r + o < 1 {
                    continue;
                }
                // Film node r + o - 1 against pressure node col + 1.
                let node = r + o - 1;
                for (col, v) in (lo..=hi).zip(row.iter_mut()) {
                    *v += bo * kernel[node.abs_diff(col + 1)];
                }
            }
            for o in 0..4 {
                if r + o >= 2 && r + o - 2 < np {
                    lu.add(r, r + o - 2, self.a[r][o]);
                }
            }
        }
        lu.factor();
        lu
    }
}

/// Assembles the dense Jacobian of F (row-major, rows = equations, cols = P_1..P_{n-2}, H0).
#[cfg(test)]
fn assemble_jacobian(
    m: &Model,
    ev: &Evaluation,
    p: &[f64],
    diag: &[f64],
    fbw: &[(f64, f64)],
    kernel: &[f64],
    jac: &mut [f64],
) {
    StructuredJacobian::new(m, ev, p, diag, fbw).dense(kernel, jac);
}

/// A banded LU factorization with partial pivoting (the LAPACK `gbtrf` scheme): `kl` lower
/// and `ku` upper diagonals; with row interchanges `U` gets `kl + ku` upper diagonals. Row `r`
/// is stored for the columns `r - kl ..= r + kl + ku`. faer has dense and general sparse LU
/// only; a band this narrow is cheaper by hand.
struct BandLu {
    n: usize,
    kl: usize,
    ku: usize,
    width: usize,
    ab: Vec<f64>,
    /// The multipliers of step j at `j * kl ..`, contiguous for the forward sweep.
    lower: Vec<f64>,
    /// `1 / U_jj`.
    inv_diag: Vec<f64>,
    piv: Vec<usize>,
    /// False when a pivot vanished (the factors are then unusable).
    ok: bool,
}

impl BandLu {
    fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        let width = 2 * kl + ku + 1;
        BandLu {
            n,
            kl,
            ku,
            width,
            ab: vec![0.0; n * width],
            lower: vec![0.0; n * kl],
            inv_diag: vec![0.0; n],
            piv: vec![0; n],
            ok: false,
        }
    }

    #[inline]
    fn idx(&self, r: usize, c: usize) -> usize {
        r * self.width + c + self.kl - r
    }

    #[cfg(test)]
    fn set(&mut self, r: usize, c: usize, v: f64) {
        let k = self.idx(r, c);
        self.ab[k] = v;
    }

    fn add(&mut self, r: usize, c: usize, v: f64) {
        let k = self.idx(r, c);
        self.ab[k] += v;
    }

    fn factor(&mut self) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        self.ok = true;
        for j in 0..n {
            let last_row = (j + kl).min(n - 1);
            let last_col = (j + kl + ku).min(n - 1);
            let mut p = j;
            let mut best = self.ab[self.idx(j, j)].abs();
            for r in j + 1..=last_row {
                let v = self.ab[self.idx(r, j)].abs();
                if v > best {
                    best = v;
                    p = r;
                }
            }
            self.piv[j] = p;
            if !(best > 0.0 && best.is_finite()) {
                self.ok = false;
                return;
            }
            if p != j {
                for c in j..=last_col {
                    let (kj, kp) = (self.idx(j, c), self.idx(p, c));
                    self.ab.swap(kj, kp);
                }
            }
            // Eliminate below the pivot: row r -= l * row j over the columns j+1..=last_col.
            let width = self.width;
            let len = last_col - j;
            let (head, tail) = self.ab.split_at_mut((j + 1) * width);
            let kj = j * width + kl;
            let pivot = head[kj];
            self.inv_diag[j] = 1.0 / pivot;
            let prow = &head[kj + 1..kj + 1 + len];
            for r in j + 1..=last_row {
                let off = (r - j - 1) * width + j + kl - r;
                let l = tail[off] / pivot;
                tail[off] = l;
                self.lower[j * kl + r - j - 1] = l;
                if l == 0.0 {
                    continue;
                }
                tail[off + 1..off + 1 + len]
                    .iter_mut()
                    .zip(prow)
                    .for_each(|(a, b)| *a -= l * b);
            }
        }
    }

    /// Solves `A x = b` in place.
    fn solve(&self, b: &mut [f64]) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        for j in 0..n {
            let p = self.piv[j];
            if p != j {
                b.swap(j, p);
            }
            let bj = b[j];
            if bj != 0.0 {
                let last = (j + kl).min(n - 1);
                b[j + 1..=last]
                    .iter_mut()
                    .zip(&self.lower[j * kl..])
                    .for_each(|(br, l)| *br -= l * bj);
            }
        }
        for j in (0..n).rev() {
            let k = self.idx(j, j);
            let last = (j + kl + ku).min(n - 1);
            let s = b[j]
                - self.ab[k + 1..=k + last - j]
                    .iter()
                    .zip(&b[j + 1..=last])
                    .map(|(a, x)| a * x)
                    .sum::<f64>();
            b[j] = s * self.inv_diag[j];
        }
    }
}

/// The preconditioner of the GMRES steps: the bordered banded approximation
/// `[M | c ; l 1^T | 0]` of the Jacobian (`M` the pressure block with the kernel truncated to
/// a band), solved by block elimination on the banded LU of `M`.
struct BandPreconditioner {
    lu: BandLu,
    /// `M^-1 c`.
    z: Vec<f64>,
    /// `l 1^T M^-1 c` (the Schur complement of the border, up to sign).
    schur: f64,
    load: f64,
}

impl BandPreconditioner {
    fn new(j: &StructuredJacobian, kernel: &[f64], w: usize) -> Option<Self> {
        let lu = j.banded(kernel, w);
        if !lu.ok {
            return None;
        }
        let mut z = j.c.clone();
        lu.solve(&mut z);
        let schur = j.load * z.iter().sum::<f64>();
        if !(schur.is_finite() && schur.abs() > 0.0) {
            return None;
        }
        Some(BandPreconditioner {
            lu,
            z,
            schur,
            load: j.load,
        })
    }

    /// `x = M_b^-1 x` in place (`len()` entries: pressures, then H0).
    fn apply(&self, x: &mut [f64]) {
        let np = self.z.len();
        let f2 = x[np];
        self.lu.solve(&mut x[..np]);
        let h = (self.load * x[..np].iter().sum::<f64>() - f2) / self.schur;
        for (xi, zi) in x[..np].iter_mut().zip(&self.z) {
            *xi -= h * zi;
        }
        x[np] = h;
    }
}

/// GMRES with an absolute tolerance `tol` on `|b - J x|` and an in-place preconditioner, from
/// a zero start: the shared [`super::krylov::gmres`]. Returns (products, residual norm).
fn gmres(
    matvec: impl FnMut(&[f64], &mut [f64]),
    precond: impl Fn(&mut [f64]),
    b: &[f64],
    x: &mut [f64],
    tol: f64,
    restart: usize,
    max_iter: usize,
) -> (usize, f64) {
    x.iter_mut().for_each(|v| *v = 0.0);
    let bn = b.iter().map(|a| a * a).sum::<f64>().sqrt();
    if bn == 0.0 {
        return (0, 0.0);
    }
    let report = super::krylov::gmres(
        matvec,
        |v, z| {
            z.copy_from_slice(v);
            precond(z);
        },
        b,
        x,
        tol / bn,
        restart,
        max_iter,
    );
    (report.iterations, report.relative_residual * bn)
}

/// Half-width of the kernel band kept in the GMRES preconditioner (measured fastest at 256 to
/// 1024 nodes among 2, 3, 4, 6, 8, 16, 24, 32: 4 and 3 tie).
const PRECONDITIONER_BAND: usize = 4;
/// Smallest Eisenstat–Walker forcing term (and the forcing of a retried step).
const EW_MIN: f64 = 1e-10;
/// Krylov basis size before a restart.
const GMRES_RESTART: usize = 40;
/// GMRES products per Newton step before the step falls back to the dense LU.
const GMRES_MAX_PRODUCTS: usize = 200;

/// The dense-LU Newton step `J s = -F`.
fn dense_step(j: &StructuredJacobian, kernel: &[f64], f: &[f64]) -> Vec<f64> {
    let nu = j.len();
    let mut jac = vec![0.0; nu * nu];
    j.dense(kernel, &mut jac);
    let mut a = Mat::from_fn(nu, nu, |r, c| jac[r * nu + c]);
    let mut rhs = Mat::from_fn(nu, 1, |r, _| -f[r]);
    lu_solve(&mut a, &mut rhs);
    (0..nu).map(|r| rhs[(r, 0)]).collect()
}

/// An accepted line-search point.
struct Accepted {
    p: Vec<f64>,
    h0: f64,
    ev: Evaluation,
    update: f64,
}

/// Backtracking line search along `step` on the L2 merit of F (Armijo, scaling `diag`
/// frozen), with a cap of 5 on the pressure change.
#[allow(clippy::too_many_arguments)]
fn line_search<D: LineDeformation>(
    m: &Model,
    def: &mut D,
    x: &[f64],
    p: &[f64],
    h0: f64,
    step: &[f64],
    diag: &[f64],
    fmerit: f64,
    kp: &mut [f64],
) -> Option<Accepted> {
    let n = p.len();
    let nu = n - 1;
    let dx = m.settings.dx();
    let load_target = 0.5 * PI;
    let smax = step[..nu - 1].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut t = if smax > 5.0 { 5.0 / smax } else { 1.0 };
    for _ in 0..40 {
        let mut pt = p.to_vec();
        for i in 1..n - 1 {
            pt[i] = p[i] + t * step[i - 1];
        }
        let h0t = h0 + t * step[nu - 1];
        let evt = evaluate(m, def, x, &pt, h0t, kp);
        let (ft, _) = complementarity(&evt, &pt, diag, dx, load_target);
        let fn_t = ft.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let fm_t = ft.iter().map(|v| v * v).sum::<f64>().sqrt();
        // Armijo on the L2 merit (scaling frozen within the line search).
        if fm_t.is_finite() && (fm_t < (1.0 - 1e-4 * t) * fmerit || fn_t < 1e-13) {
            let update = (1..n - 1).fold(0.0f64, |a, i| a.max((pt[i] - p[i]).abs()));
            return Some(Accepted {
                p: pt,
                h0: h0t,
                ev: evt,
                update,
            });
        }
        t *= 0.5;
    }
    None
}

fn newton<D: LineDeformation>(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    s: &Scales,
    def: &mut D,
    start: Start,
) -> Result<NewtonOut> {
    let m = Model::new(problem, settings, *s);
    let n = settings.nodes;
    let nu = n - 1;
    let dx = settings.dx();
    let x = grid(settings);
    let load_target = 0.5 * PI;
    let kernel: Vec<f64> = (0..n).map(|k| def.coefficient(k as isize)).collect();
    let mut p = start.p;
    p[0] = 0.0;
    p[n - 1] = 0.0;
    for v in p.iter_mut() {
        *v = v.max(0.0);
    }
    let mut h0 = start.h0;
    let mut kp = vec![0.0; n];
    let mut ev = evaluate(&m, def, &x, &p, h0, &mut kp);
    let mut diag = diagonal(&m, def, &ev, &p);
    let (mut f, mut fbw) = complementarity(&ev, &p, &diag, dx, load_target);
    let norm = |f: &[f64]| f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let merit = |f: &[f64]| f.iter().map(|v| v * v).sum::<f64>().sqrt();
    let mut fnorm = norm(&f);
    let mut fmerit = merit(&f);
    let mut update = f64::INFINITY;
    let mut status = SolveStatus::MaxIterations;
    let mut iterations = 0;
    let mut linear_iterations = 0;
    let mut dense_steps = 0;
    let use_gmres = settings.uses_gmres();
    // Eisenstat–Walker forcing (their choice 2: gamma = 0.9, alpha = 2, with the safeguard).
    let (ew_gamma, ew_max) = (0.9, 0.1);
    let mut eta = ew_max;
    let mut prev_merit = f64::NAN;
    let (mut e, mut u) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..settings.max_iterations {
        iterations += 1;
        let jac = StructuredJacobian::new(&m, &ev, &p, &diag, &fbw);
        let rhs: Vec<f64> = f.iter().map(|v| -v).collect();
        let mut accepted = None;
        let mut tight_rejected = false;
        if use_gmres {
            if prev_merit.is_finite() {
                let ratio = fmerit / prev_merit;
                let mut next = ew_gamma * ratio * ratio;
                let safeguard = ew_gamma * eta * eta;
                if safeguard > 0.1 {
                    next = next.max(safeguard);
                }
                eta = next.clamp(EW_MIN, ew_max);
            }
            if let Some(pc) = BandPreconditioner::new(&jac, &kernel, PRECONDITIONER_BAND) {
                // The forcing term first; if the line search rejects that step, a tight solve.
                let forcing = [eta, EW_MIN];
                for &eta_try in forcing.iter().take(if eta > EW_MIN { 2 } else { 1 }) {
                    let mut step = vec![0.0; nu];
                    let tol = (eta_try * fmerit).max(1e-14);
                    let (its, res) = gmres(
                        |v, out| jac.apply(def, v, out, &mut e, &mut u),
                        |v| pc.apply(v),
                        &rhs,
                        &mut step,
                        tol,
                        GMRES_RESTART,
                        GMRES_MAX_PRODUCTS,
                    );
                    linear_iterations += its;
                    // The rows `P_i = 0` (cavitation) are exact identities: make them exact
                    // in the step too, so that a cavitated node stays at exactly zero pressure.
                    for (r, sr) in step[..nu - 1].iter_mut().enumerate() {
                        if fbw[r + 1].1 == 0.0 {
                            *sr = -f[r];
                        }
                    }
                    // Accept an inexact step that at least halves the linear model (or meets
                    // its tolerance, at round-off).
                    if (res < 0.5 * fmerit || res <= tol) && step.iter().all(|v| v.is_finite()) {
                        accepted = line_search(&m, def, &x, &p, h0, &step, &diag, fmerit, &mut kp);
                        if accepted.is_some() {
                            break;
                        }
                        tight_rejected = eta_try <= EW_MIN;
                    }
                }
            }
        }
        if accepted.is_none() && tight_rejected && fnorm < 1e-10 {
            // At round-off even a tight GMRES step cannot reduce the residual: the dense
            // path's own exit below, without an O(N^3) step that could not do better.
            status = SolveStatus::Converged;
            break;
        }
        if accepted.is_none() {
            // The dense LU step: the only one without GMRES, the fallback with it.
            dense_steps += 1;
            let step = dense_step(&jac, &kernel, &f);
            if step.iter().any(|v| !v.is_finite()) {
                status = SolveStatus::Stalled;
                break;
            }
            accepted = line_search(&m, def, &x, &p, h0, &step, &diag, fmerit, &mut kp);
        }
        let Some(acc) = accepted else {
            // Converged to round-off if the residual is already tiny.
            if fnorm < 1e-10 {
                status = SolveStatus::Converged;
            } else {
                status = SolveStatus::Stalled;
            }
            break;
        };
        update = acc.update;
        p = acc.p;
        h0 = acc.h0;
        ev = acc.ev;
        // New scaling at the accepted point.
        diag = diagonal(&m, def, &ev, &p);
        let (fnew, wnew) = complementarity(&ev, &p, &diag, dx, load_target);
        f = fnew;
        fbw = wnew;
        fnorm = norm(&f);
        prev_merit = fmerit;
        fmerit = merit(&f);
        if update < settings.tolerance && fnorm < 1e-8 {
            status = SolveStatus::Converged;
            break;
        }
    }
    Ok(NewtonOut {
        p,
        h: ev.h,
        h0,
        iterations,
        linear_iterations,
        dense_steps,
        update,
        residual: fnorm,
        status,
    })
}

fn outputs<D: LineDeformation>(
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
    // Asperity-contact weight of each cell: 1 at h <= 0, 0 at h >= contact_film, linear in
    // between, so that friction, C_m and the load ratio are continuous functions of the film
    // (a cell switching from film to contact at one threshold would make them jump with the
    // load, and the coupled loop of Fig. 3 could not converge on a jumping map).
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
    let in_contact: Vec<bool> = weight.iter().map(|&w| w >= 0.5).collect();
    let mut viscosity = Vec::with_capacity(n);
    let mut shear = Vec::with_capacity(n);
    let (mut damping, mut boundary, mut film_shear, mut rolling, mut contact_load) =
        (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..n {
        let eta_e = m.eta_bar(i, out.p[i], out.h[i]) * l.eta0;
        viscosity.push(eta_e);
        let chi = weight[i];
        boundary += chi * l.mu_boundary * pressure[i] * dx;
        contact_load += chi * pressure[i] * dx;
        if chi >= 1.0 {
            shear.push(0.0);
        } else {
            let eta = l.viscosity(pressure[i], m.temperature(i));
            let tau = match settings.rheology {
                Rheology::Newtonian => {
                    (eta * u_s.abs() / film[i]).min(l.limiting_shear_stress(pressure[i]))
                }
                Rheology::ReeEyring => l.shear_stress(eta, u_s, film[i], pressure[i]),
            };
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
        .map(|i| l.density(pressure[i], m.temperature(i)) * film[i])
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

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(dh_b: f64) -> LineContact {
        LineContact {
            load_per_length: 1.95e5,
            radius: 11.4e-3,
            e_reduced: 229e9,
            u1: 2.5,
            u2: 1.86,
            lubricant: Lubricant {
                dh_b,
                ..Lubricant::default()
            },
            temperature: 313.15,
        }
    }

    /// The analytic Jacobian of the Reynolds rows equals a central finite difference.
    fn check_jacobian(rheology: Rheology, scheme: CouetteScheme) {
        let problem = LineProblem::smooth(contact(1.34));
        let settings = LineSolverSettings {
            nodes: 41,
            rheology,
            couette: scheme,
            ..Default::default()
        };
        let s = Scales::new(&problem.contact).unwrap();
        let m = Model::new(&problem, &settings, s);
        let n = settings.nodes;
        let nu = n - 1;
        let x = grid(&settings);
        let mut def = DenseLineDeformation::hertzian(n, settings.dx());
        let kernel: Vec<f64> = (0..n).map(|k| def.coefficient(k as isize)).collect();
        let start = hertz_start(&settings, &s, &mut def, &problem);
        let mut p = start.p.clone();
        for (i, v) in p.iter_mut().enumerate() {
            *v = (*v + 0.05) * (1.0 + 0.1 * (i as f64).sin());
        }
        p[0] = 0.0;
        p[n - 1] = 0.0;
        let h0 = start.h0;
        let mut kp = vec![0.0; n];
        let ev = evaluate(&m, &mut def, &x, &p, h0, &mut kp);
        // All Reynolds rows (w = (0, 1)) with unit scaling, to test dR/du itself.
        let diag = vec![1.0; n];
        let w = vec![(0.0, 1.0); n];
        let mut jac = vec![0.0; nu * nu];
        assemble_jacobian(&m, &ev, &p, &diag, &w, &kernel, &mut jac);
        let mut worst = 0.0f64;
        for k in 0..nu {
            let hstep = 1e-6;
            let (mut pp, mut pm) = (p.clone(), p.clone());
            let (mut h0p, mut h0m) = (h0, h0);
            if k < nu - 1 {
                pp[k + 1] += hstep;
                pm[k + 1] -= hstep;
            } else {
                h0p += hstep;
                h0m -= hstep;
            }
            let rp = evaluate(&m, &mut def, &x, &pp, h0p, &mut kp).r;
            let rm = evaluate(&m, &mut def, &x, &pm, h0m, &mut kp).r;
            for i in 1..n - 1 {
                let fd = -(rp[i] - rm[i]) / (2.0 * hstep);
                let an = jac[(i - 1) * nu + k];
                let scale = 1.0 + an.abs().max(fd.abs());
                worst = worst.max((an - fd).abs() / scale);
            }
        }
        assert!(
            worst < 1e-5,
            "{rheology:?} {scheme:?}: worst relative Jacobian error {worst:.3e}"
        );
    }

    /// A Newton state of the paper contact on `n` nodes (perturbed Hertz pressure, some nodes
    /// cavitated) and its structured Jacobian.
    fn jacobian_state(n: usize) -> (StructuredJacobian, Vec<f64>, DenseLineDeformation, Vec<f64>) {
        let problem = LineProblem::smooth(contact(1.34));
        let settings = LineSolverSettings {
            nodes: n,
            ..Default::default()
        };
        let s = Scales::new(&problem.contact).unwrap();
        let m = Model::new(&problem, &settings, s);
        let x = grid(&settings);
        let mut def = DenseLineDeformation::hertzian(n, settings.dx());
        let kernel: Vec<f64> = (0..n).map(|k| def.coefficient(k as isize)).collect();
        let start = hertz_start(&settings, &s, &mut def, &problem);
        let mut p = start.p.clone();
        for (i, v) in p.iter_mut().enumerate() {
            *v = (*v + 0.05) * (1.0 + 0.1 * (i as f64).sin());
        }
        p[0] = 0.0;
        p[n - 1] = 0.0;
        let mut kp = vec![0.0; n];
        let ev = evaluate(&m, &mut def, &x, &p, start.h0, &mut kp);
        let diag = diagonal(&m, &def, &ev, &p);
        // Every third node on the cavitation row, the rest on the Reynolds row.
        let w: Vec<(f64, f64)> = (0..n)
            .map(|i| if i % 3 == 0 { (1.0, 0.0) } else { (0.0, 1.0) })
            .collect();
        let j = StructuredJacobian::new(&m, &ev, &p, &diag, &w);
        let mut dense = vec![0.0; (n - 1) * (n - 1)];
        j.dense(&kernel, &mut dense);
        (j, kernel, def, dense)
    }

    fn dense_mul(a: &[f64], v: &[f64]) -> Vec<f64> {
        let nu = v.len();
        (0..nu)
            .map(|r| (0..nu).map(|c| a[r * nu + c] * v[c]).sum())
            .collect()
    }

    /// The matrix-free product (one kernel application) equals the dense Jacobian times v.
    #[test]
    fn matrix_free_product_equals_dense_jacobian() {
        let n = 61;
        let (j, _, mut def, dense) = jacobian_state(n);
        let nu = n - 1;
        let v: Vec<f64> = (0..nu).map(|k| (0.37 * k as f64).cos() + 0.1).collect();
        let reference = dense_mul(&dense, &v);
        let mut out = vec![0.0; nu];
        let (mut e, mut u) = (vec![0.0; n], vec![0.0; n]);
        let before = def.evaluations();
        j.apply(&mut def, &v, &mut out, &mut e, &mut u);
        assert_eq!(
            def.evaluations(),
            before + 1,
            "one kernel application per product"
        );
        let scale = reference.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let err = reference
            .iter()
            .zip(&out)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()))
            / scale;
        eprintln!("matrix-free vs dense product: {err:.3e}");
        assert!(err < 1e-13, "matrix-free vs dense: {err:.3e}");
    }

    /// With the band covering the whole matrix the preconditioner is the exact inverse; with a
    /// narrow band GMRES still reaches a tight tolerance, and both match the dense LU step.
    #[test]
    fn band_preconditioner_and_gmres_solve_the_newton_system() {
        let n = 61;
        let (j, kernel, mut def, _) = jacobian_state(n);
        let nu = n - 1;
        let b: Vec<f64> = (0..nu).map(|k| (0.11 * k as f64).sin() + 0.2).collect();
        let exact = dense_step(&j, &kernel, &b.iter().map(|v| -v).collect::<Vec<_>>());
        let check = |x: &[f64], tol: f64, what: &str| {
            let s = exact.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let err = exact
                .iter()
                .zip(x)
                .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()))
                / s;
            eprintln!("{what}: {err:.3e} relative to the dense LU step");
            assert!(err < tol, "{what}: {err:.3e}");
        };
        let full = BandPreconditioner::new(&j, &kernel, nu).unwrap();
        let mut x = b.clone();
        full.apply(&mut x);
        check(&x, 1e-9, "full-band preconditioner");
        let narrow = BandPreconditioner::new(&j, &kernel, 4).unwrap();
        let (mut e, mut u) = (vec![0.0; n], vec![0.0; n]);
        let mut x = vec![0.0; nu];
        let bn = b.iter().map(|v| v * v).sum::<f64>().sqrt();
        let (its, res) = gmres(
            |v, out| j.apply(&mut def, v, out, &mut e, &mut u),
            |v| narrow.apply(v),
            &b,
            &mut x,
            1e-12 * bn,
            8,
            400,
        );
        eprintln!("GMRES: {its} products, residual {:.3e} of ||b||", res / bn);
        assert!(res <= 1e-12 * bn, "GMRES residual {res:.3e} after {its}");
        check(&x, 1e-8, "GMRES, band 4, restart 8");
    }

    /// The banded LU with pivoting equals a dense solve on a random band matrix whose
    /// diagonal is small (so rows are interchanged).
    #[test]
    fn band_lu_with_pivoting_equals_dense_solve() {
        let (n, kl, ku) = (40usize, 3usize, 2usize);
        let mut lu = BandLu::zeros(n, kl, ku);
        let mut a = Mat::<f64>::zeros(n, n);
        for r in 0..n {
            for c in r.saturating_sub(kl)..=(r + ku).min(n - 1) {
                let v = if r == c {
                    1e-3
                } else {
                    ((r * 7 + c * 13) as f64).sin()
                };
                lu.set(r, c, v);
                a[(r, c)] = v;
            }
        }
        lu.factor();
        assert!(lu.ok);
        assert!(lu.piv.iter().enumerate().any(|(j, &p)| p != j));
        let b: Vec<f64> = (0..n).map(|k| 1.0 + k as f64 * 0.1).collect();
        let mut x = b.clone();
        lu.solve(&mut x);
        let mut rhs = Mat::from_fn(n, 1, |r, _| b[r]);
        lu_solve(&mut a, &mut rhs);
        let err = (0..n).fold(0.0f64, |m, r| m.max((x[r] - rhs[(r, 0)]).abs()));
        let s = (0..n).fold(0.0f64, |m, r| m.max(rhs[(r, 0)].abs()));
        eprintln!("band LU vs dense LU: {:.3e}", err / s);
        assert!(err / s < 1e-11, "{:.3e}", err / s);
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        check_jacobian(Rheology::Newtonian, CouetteScheme::SecondOrder);
        check_jacobian(Rheology::Newtonian, CouetteScheme::FirstOrder);
        check_jacobian(Rheology::ReeEyring, CouetteScheme::SecondOrder);
    }
}
