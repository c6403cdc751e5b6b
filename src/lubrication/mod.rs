//! Mixed thermal elastohydrodynamic lubrication (TEHL) of a gear mesh position (`docs/model.md`,
//! the TEHL section).
//!
//! * [`rheology`]: Roelands viscosity, Dowson–Higginson density, Ree–Eyring shear thinning,
//!   limiting shear stress, all held in the serde struct [`Lubricant`];
//! * [`film_formulas`]: Hertz and film-thickness regression formulas (the references);
//! * [`deformation`]: the [`LineDeformation`] trait the solver needs, its dense reference and
//!   the adapter of the contact engine's DC-FFT operator (one kernel: `contact::line_strip`);
//! * [`line`](mod@line): the unified-Reynolds line-contact solver with friction, damping C_m, F_s, F_r
//!   (paper Eqs. 14–25);
//! * [`thermal`]: surface flash temperature from the frictional heat (Jaeger/Blok);
//! * [`iso_scuffing`]: the flash-temperature scuffing rating of ISO/TS 6336-20 (Blok's method as
//!   the standard states it), to set beside the field result.
//! * [`area`]: the strip model and the point contact (x and y) by Newton–Krylov on one code
//!   path, with [`krylov`] (GMRES) as its inner solver, and [`area_transient`]: moving
//!   textures on it (time marching, means and spread), [`area_thermal`]: its flash-temperature
//!   coupling;
//! * `couette` (crate-internal): the upwind Couette term in flux form (first order, second
//!   order, limited) and its derivatives, shared by the line and area models;
//! * `local_rheology` (crate-internal): the per-node rheology (temperature, Ree–Eyring
//!   viscosity and its slopes, Poiseuille coefficients, film shear stress) that
//!   the line and area models share;
//! * [`mourier2006`]: the published single-dimple ball-on-disc case (data in
//!   `data/mourier-2006/`), the real-world check of the transient point-contact solver;
//! * [`transient`]: moving flank textures, time marching over a window (means and spread).

pub mod area;
pub mod area_thermal;
pub mod area_transient;
mod couette;
pub mod deformation;
pub mod film_formulas;
pub mod iso_scuffing;
pub mod krylov;
pub mod line;
mod local_rheology;
pub mod mourier2006;
pub mod multigrid;
pub mod rheology;
pub mod sparse_lu;
pub mod thermal;
pub mod thermal_window;
pub mod transient;

pub use deformation::{DenseLineDeformation, FftLineDeformation, LineDeformation};
pub use line::{
    CouetteScheme, LineContact, LineProblem, LineSolution, LineSolverSettings, NewtonLinearSolver,
    Rheology, SolveStatus,
};
pub use rheology::{LimitingShear, Lubricant};
