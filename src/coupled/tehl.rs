//! The one driver of a thermal EHL position solve, shared by the line and strip models: the
//! cold start (continuation in the texture amplitude from the smooth solution), the warm start
//! from the previous pass at the same position (its fields, temperature and physical grid),
//! the flash-temperature coupling with one set of thermal settings, and the cold retry when a
//! warm start fails. Both `cimt ehl` at a gear position and the coupled loop go through it, so
//! a position solved either way gives the same numbers.

use crate::error::Result;
use crate::lubrication::area::AreaSolution;
use crate::lubrication::area_thermal::ThermalAreaSolution;
use crate::lubrication::line::LineSolution;
use crate::lubrication::thermal::{SolidThermal, ThermalLineSolution, ThermalSettings};

use super::contact_model::{PositionInput, PositionOutput, SolveFigures, WindowFigures};

/// Mixing of the temperature update of the thermal coupling of a gear contact (also `cimt
/// ehl`'s): the damped step of the Anderson-accelerated fixed point
/// ([`crate::lubrication::thermal::couple_temperature`]). Chosen under the former damped-only
/// scheme, where the library default 0.7 oscillated at the sliding-dominated ends A and E of
/// the paper case; with the acceleration the paper case converges at every position in at
/// most 11 iterations on its last pass (was 14).
pub const THERMAL_RELAXATION: f64 = 0.3;
/// Convergence of the thermal coupling per position, K (tighter than the library's 0.2 K:
/// the coupled loop compares mesh forces to 1e-5). The one tolerance of every gear contact,
/// in `cimt ehl` and in the coupled loop alike.
pub const THERMAL_TOLERANCE: f64 = 0.05;
/// Maximum thermal coupling iterations per position solve.
pub const THERMAL_MAX_ITERATIONS: usize = 60;

/// The thermal coupling settings of every gear contact (line, strip and point models):
/// the two solids, [`THERMAL_MAX_ITERATIONS`], [`THERMAL_RELAXATION`], [`THERMAL_TOLERANCE`].
pub fn thermal_settings(solids: [SolidThermal; 2]) -> ThermalSettings {
    ThermalSettings {
        solid1: solids[0],
        solid2: solids[1],
        max_iterations: THERMAL_MAX_ITERATIONS,
        relaxation: THERMAL_RELAXATION,
        tolerance: THERMAL_TOLERANCE,
        ..ThermalSettings::default()
    }
}

/// A TEHL solution (line or area) as the driver sees it: its headline figures per unit face
/// width and whether its EHL solve converged.
pub trait TehlSolution: Clone + Send + Sync {
    /// The per-width figures the coupled loop and `cimt ehl` report.
    fn figures(&self) -> SolveFigures;
}

impl TehlSolution for LineSolution {
    fn figures(&self) -> SolveFigures {
        SolveFigures {
            friction: self.friction_force,
            mu: self.friction_coefficient,
            c_m: self.damping,
            f_s: self.sliding_friction,
            f_r: self.rolling_friction,
            h_central: self.central_film,
            h_min: self.min_film,
            p_max: self.peak_pressure,
            contact_load_ratio: self.contact_load_ratio,
            iterations: self.iterations,
            status: self.status,
            residual: self.residual,
        }
    }
}

impl TehlSolution for AreaSolution {
    fn figures(&self) -> SolveFigures {
        SolveFigures {
            friction: self.friction_force,
            mu: self.friction_coefficient,
            c_m: self.damping,
            f_s: self.sliding_friction,
            f_r: self.rolling_friction,
            h_central: self.central_film,
            h_min: self.min_film,
            p_max: self.peak_pressure,
            contact_load_ratio: self.contact_load_ratio,
            iterations: self.iterations,
            status: self.status,
            residual: self.residual,
        }
    }
}

/// The parts of a flash-temperature coupling's outcome that [`TehlSolve::thermal`] keeps.
pub struct ThermalParts<S> {
    /// The last EHL solution (solved with `film_rise`).
    pub solution: S,
    /// Temperature rise the viscosity saw (surface plus mid-film), K per node.
    pub film_rise: Vec<f64>,
    /// Surface flash temperature rise, K per node.
    pub surface_rise: Vec<f64>,
    /// Bulk temperature plus the largest surface rise, K.
    pub max_contact_temperature: f64,
    /// Coupling iterations.
    pub iterations: usize,
    /// Fixed-point residual of the last iteration, K.
    pub last_change: f64,
    /// The tolerance that residual was held to, K.
    pub tolerance: f64,
    /// The coupling met its tolerance and its last solve converged.
    pub converged: bool,
}

/// The outcome of a flash-temperature coupling (line or area), as [`TehlSolve::thermal`]
/// takes it.
pub trait ThermalOutcome<S> {
    /// The outcome's parts.
    fn into_parts(self) -> ThermalParts<S>;
}

impl ThermalOutcome<LineSolution> for ThermalLineSolution {
    fn into_parts(self) -> ThermalParts<LineSolution> {
        ThermalParts {
            solution: self.line,
            film_rise: self.film_temperature_rise,
            surface_rise: self.surface_temperature_rise,
            max_contact_temperature: self.max_contact_temperature,
            iterations: self.iterations,
            last_change: self.last_change,
            tolerance: self.tolerance,
            converged: self.converged,
        }
    }
}

impl ThermalOutcome<AreaSolution> for ThermalAreaSolution {
    fn into_parts(self) -> ThermalParts<AreaSolution> {
        ThermalParts {
            solution: self.area,
            film_rise: self.film_temperature_rise,
            surface_rise: self.surface_temperature_rise,
            max_contact_temperature: self.max_contact_temperature,
            iterations: self.iterations,
            last_change: self.last_change,
            tolerance: self.tolerance,
            converged: self.converged,
        }
    }
}

/// One TEHL solve of a position: the solution and how it was reached.
#[derive(Debug, Clone)]
pub struct TehlSolve<S> {
    /// The EHL solution (the last one of the thermal coupling when thermal).
    pub solution: S,
    /// Film temperature rise above the bulk temperature at the nodes, K (zeros when
    /// isothermal).
    pub film_temperature_rise: Vec<f64>,
    /// Surface flash-temperature rise at the nodes, K (empty when isothermal).
    pub surface_temperature_rise: Vec<f64>,
    /// Largest surface flash-temperature rise, K (0 when isothermal).
    pub flash_temperature_max: f64,
    /// Maximum contact temperature of the thermal model, K (None when isothermal).
    pub max_contact_temperature: Option<f64>,
    /// Thermal coupling iterations (0 when isothermal).
    pub thermal_iterations: usize,
    /// Fixed-point residual of the thermal coupling, K (None when isothermal).
    pub thermal_last_change: Option<f64>,
    /// The tolerance that residual was held to, K (None when isothermal).
    pub thermal_tolerance: Option<f64>,
    /// Converged steps of the texture-amplitude continuation of a cold textured start (None
    /// for a smooth contact or a warm start).
    pub ramp_steps: Option<usize>,
    /// The EHL solve converged, and the thermal coupling too unless isothermal.
    pub converged: bool,
    /// Hertz half-width whose physical grid this solve used, m (the warm state's, or this
    /// load's on a cold start).
    pub half_width: f64,
    /// True when the solve started from a warm state (and was not retried cold).
    pub warm: bool,
    /// What failed, in the model's own terms, when the solve did not converge and the
    /// EHL solve's status says too little (a moving window: how many of its time steps
    /// failed); replaces the generic note of [`PositionOutput`]. None otherwise.
    pub failure_note: Option<String>,
    /// The window's spread per unit face width (`c_m_std` N s/m^2) when the solve is a
    /// moving-texture window; None otherwise.
    pub window: Option<WindowFigures>,
}

/// The warm state of one position: the last converged solution, the film temperature rise it
/// was solved with, and the Hertz half-width of its physical grid.
#[derive(Debug, Clone)]
pub struct TehlState<S> {
    pub(crate) solution: S,
    pub(crate) temperature_rise: Vec<f64>,
    /// Hertz half-width of the solve that made this state, m: later solves from it keep its
    /// physical grid (nodes at the same flank coordinates, so the sampled texture is the same
    /// whatever the load).
    pub(crate) half_width: f64,
}

impl<S: TehlSolution> TehlSolve<S> {
    /// An isothermal solve: `solution` on `nodes` nodes (zero temperature rise), reached from
    /// a continuation of `ramp_steps` (cold textured starts), on the grid of `half_width` (m).
    pub fn isothermal(
        solution: S,
        converged: bool,
        nodes: usize,
        ramp_steps: Option<usize>,
        half_width: f64,
        warm: bool,
    ) -> Self {
        TehlSolve {
            solution,
            film_temperature_rise: vec![0.0; nodes],
            surface_temperature_rise: Vec::new(),
            flash_temperature_max: 0.0,
            max_contact_temperature: None,
            thermal_iterations: 0,
            thermal_last_change: None,
            thermal_tolerance: None,
            ramp_steps,
            converged,
            half_width,
            warm,
            failure_note: None,
            window: None,
        }
    }

    /// A thermal solve from the coupling's outcome `t` (see `ThermalOutcome`).
    pub fn thermal(
        t: impl ThermalOutcome<S>,
        ramp_steps: Option<usize>,
        half_width: f64,
        warm: bool,
    ) -> Self {
        let t = t.into_parts();
        let flash = t.surface_rise.iter().cloned().fold(0.0, f64::max);
        TehlSolve {
            solution: t.solution,
            film_temperature_rise: t.film_rise,
            surface_temperature_rise: t.surface_rise,
            flash_temperature_max: flash,
            max_contact_temperature: Some(t.max_contact_temperature),
            thermal_iterations: t.iterations,
            thermal_last_change: Some(t.last_change),
            thermal_tolerance: Some(t.tolerance),
            ramp_steps,
            converged: t.converged,
            half_width,
            warm,
            failure_note: None,
            window: None,
        }
    }

    /// The solve with a warm retry rule: `solve_once(warm)`, and when a warm start did not
    /// converge, `solve_once(None)` (a warm start from another load can fail where a cold
    /// start does not); the cold result is kept only if it converged.
    pub(crate) fn with_cold_retry(
        warm: Option<&TehlState<S>>,
        solve_once: impl Fn(Option<&TehlState<S>>) -> Result<TehlSolve<S>>,
    ) -> Result<TehlSolve<S>> {
        let attempt = solve_once(warm)?;
        if !attempt.converged && warm.is_some() {
            let cold = solve_once(None)?;
            if cold.converged {
                return Ok(cold);
            }
        }
        Ok(attempt)
    }

    /// The coupled loop's output at `input`: per-width figures times the face width, the
    /// flash temperature above `bulk_temperature`, and a note when the solve did not converge
    /// or the minimum film is negative.
    pub fn output(
        &self,
        input: &PositionInput,
        isothermal: bool,
        bulk_temperature: f64,
        seconds: f64,
    ) -> PositionOutput {
        let mut out = PositionOutput::of_solve(
            input,
            &self.solution.figures(),
            self.converged,
            isothermal,
            self.flash_temperature_max,
            bulk_temperature,
            self.thermal_iterations,
            seconds,
        );
        if let (false, Some(note)) = (self.converged, &self.failure_note) {
            out.note = note.clone();
        }
        out.window = self.window.map(|w| WindowFigures {
            c_m_std: w.c_m_std * input.face_width,
            ..w
        });
        out
    }

    /// The warm state this solve leaves for the next pass (None when it did not converge).
    pub fn state(self) -> Option<TehlState<S>> {
        self.converged.then_some(TehlState {
            solution: self.solution,
            temperature_rise: self.film_temperature_rise,
            half_width: self.half_width,
        })
    }
}
