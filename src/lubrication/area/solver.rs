//! [`AreaSolver`]: the solver of one contact on one grid (deformation operator, kernel window,
//! preconditioner cache, coarser solver of the grid sequencing) and its solve entry point.

use super::grid::Grid;
use super::preconditioner::Preconditioner;
use super::{
    AreaContact, AreaPreconditioner, AreaProblem, AreaSolution, AreaSolverSettings, Cavitation,
};
use crate::contact::{Boundary, Deformation, FftDeformation};
use crate::error::{CimtError, Result};
use crate::lubrication::multigrid::{GridShape, Multigrid, MultigridSettings};

/// The solver of one contact on one grid: owns the deformation operator (planned once, run
/// for every solve and every time step) and the preconditioner's kernel window.
pub struct AreaSolver {
    pub(super) settings: AreaSolverSettings,
    pub(super) contact: AreaContact,
    pub(super) g: Grid,
    pub(super) deformation: FftDeformation,
    /// Dimensionless kernel window `K(di, dj)`, `|di|, |dj| <= window`, row-major.
    pub(super) window: Vec<f64>,
    /// `R/b^2 * p_H`: converts SI displacement per unit P into H.
    pub(super) k_scale: f64,
    /// The preconditioner (an LU's pattern is analysed once per grid and kept).
    pub(super) lu: Option<Preconditioner>,
    /// The multigrid preconditioner was given up (GMRES did not converge with it, or its
    /// line smoother met a zero pivot): the sparse LU is used from then on.
    pub(super) lu_fallback: bool,
    /// GMRES products the current factorization needed when fresh; `None`: no valid
    /// factorization (none yet, or stale).
    pub(super) lu_fresh: Option<usize>,
    /// Newton iterations spent on coarser grids by the last cold start.
    pub(super) coarse_iterations: usize,
    /// The next coarser grid's solver (grid sequencing of cold starts), built on first use.
    pub(super) coarse: Option<Box<AreaSolver>>,
    /// Newton stops once max |F| is below this and the estimated error of P below the
    /// tolerance: [`NEWTON_RESIDUAL`] on the grid the caller asked for, looser on the grids
    /// of the grid sequencing, whose solutions only start the next finer grid.
    pub(super) residual_target: f64,
    /// Solve loosely (`INEXACT_RESIDUAL`, `INEXACT_TOLERANCE`): set by an outer fixed
    /// point (the thermal coupling) while its own residual is far from its tolerance.
    pub(super) inexact: bool,
}

/// Residual target of an inexact solve (see [`AreaSolver::set_inexact`]). Such a solve only
/// steers a thermal coupling whose residual is still above ten tolerances (0.5 K or more),
/// on which a relative error of 1e-4 in the pressure and the shear heat is a few
/// hundredths of a kelvin. Tightened tenfold (1e-6 and 1e-5 for P), the cold dimpled strip
/// at B, A and D (288 x 32) and at B with 20 µm dimples (544 x 32) took 10 to 14 % more
/// GMRES products, with mu and the central film equal to 2e-5 (the coupling ends at another
/// point inside its tolerance); on 128 x 16 at B 8 % fewer (the last inexact iterate left
/// the exact solve a better start there).
pub(super) const INEXACT_RESIDUAL: f64 = 1e-5;
/// Error tolerance of P (units of p_H) of an inexact solve (see [`INEXACT_RESIDUAL`]).
pub(super) const INEXACT_TOLERANCE: f64 = 1e-4;

/// Max-norm Newton residual (scaled rows) a solve must reach to count as converged.
pub(super) const NEWTON_RESIDUAL: f64 = 1e-8;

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
            inexact: false,
        })
    }

    /// Makes the following solves inexact (`true`: scaled residual 1e-5, P error 1e-4 of
    /// p_H, JFO film fraction error 1e-4) or exact again (`false`, the default). For an outer
    /// fixed point whose early iterates only need the film to a few digits: the thermal
    /// coupling solves loosely while its temperature residual is far above its tolerance,
    /// and always ends on an exact solve. Transient (squeeze) steps ignore it.
    pub fn set_inexact(&mut self, inexact: bool) {
        self.inexact = inexact;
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

    /// Dimensionless elastic film `K P` (one deformation evaluation).
    pub(super) fn elastic(&mut self, p: &[f64]) -> Vec<f64> {
        let mut v = vec![0.0; p.len()];
        self.deformation.apply(p, &mut v);
        v.iter_mut().for_each(|x| *x *= self.k_scale);
        v
    }
}
