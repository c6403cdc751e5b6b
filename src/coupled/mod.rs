//! The coupled gear–TEHL simulation (paper Fig. 3, `docs/model.md` §13).
//!
//! The loop alternates the 6-DoF gear dynamics ([`crate::gear::GearDynamics`]) and a contact
//! model solved at a fixed set of positions on the path of contact:
//!
//! 1. start with `F_s = 0`, `C_m = 0` (no friction) and integrate the dynamics to the periodic
//!    steady state;
//! 2. give every position its dynamic tooth-pair load, reduced radius and surface speeds;
//! 3. solve the contact model at every position in parallel (rayon), warm-started from the
//!    previous iteration's solution at the same position;
//! 4. feed `C_m`, `F_s`, `F_r` back into the dynamics as a [`crate::gear::FrictionTable`] and
//!    integrate again from the previous steady state;
//! 5. stop when Eq. 1's residual `Σ|F^k - F^(k-1)| / Σ F^k` over the positions is below the
//!    tolerance, or report non-convergence after the iteration limit.
//!
//! The contact model is a trait ([`ContactModel`]): [`LineTehl`] is the mixed thermal EHL line
//! solver of the problem, [`StripTehl`] its strip model (x and y, periodic in y), and
//! [`ProblemTehl`] whichever of the two `[solver] model` asks for; [`FixedFriction`] returns a given table (for checks: it must
//! reproduce the dynamics run with that table exactly).

mod contact_model;
pub mod flank_grid;
mod line_tehl;
mod metrics;
pub(crate) mod moving;
mod problem_tehl;
mod simulation;
mod strip_tehl;
pub mod sweep;
mod tehl;

pub use contact_model::{
    ContactModel, FixedFriction, PositionInput, PositionOutput, PositionSeed, SolveFigures,
    WindowFigures,
};
pub use flank_grid::{FlankGrid, FlankSurface};
pub use line_tehl::{LineTehl, LineTehlOptions, LineTehlState, line_solver_settings};
pub use metrics::{CoupledMetrics, coupled_settings, simulate_problem};
pub use problem_tehl::{ProblemTehl, ProblemTehlState};
pub use simulation::{
    CoupledProgress, CoupledResult, CoupledSettings, CoupledStart, StageSeconds, WarmStart,
    damping_limit, simulate_coupled, simulate_coupled_from,
};
pub use strip_tehl::{
    STRIP_THERMAL_RELATIVE_TOLERANCE, StripTehl, StripTehlState, strip_period,
    strip_solver_settings, strip_takes_pattern,
};
pub use tehl::{
    THERMAL_MAX_ITERATIONS, THERMAL_RELAXATION, THERMAL_TOLERANCE, TehlSolution, TehlSolve,
    TehlState, thermal_settings,
};
