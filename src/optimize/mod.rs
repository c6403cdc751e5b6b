//! The texture optimizer and design-of-experiments core.
//!
//! A [`plan::Plan`] (TOML) names the problem (a problem file, or an analytic test function),
//! the [`space::DesignSpace`] (continuous variables with bounds, categorical patterns, fixed
//! fields), the objectives (weighted sum or Pareto), the constraints (linear manufacturing
//! constraints in [`constraints`], evaluator-side margins such as scuffing safety), the
//! optimizer and the DOE. Designs are evaluated through the [`evaluator::Evaluator`] trait, so
//! the search is independent of the (expensive) coupled simulation.
//!
//! * [`doe`]: full factorial, maximin Latin hypercube, scrambled Sobol;
//! * [`runner`]: parallel evaluation of a point list into `results.csv` (flushed per row,
//!   resumable, shardable, mergeable);
//! * [`local`], [`global`]: Nelder–Mead and particle swarm on argmin, multi-start;
//! * [`surrogate`]: the quadratic model and its clarabel trust-region SOCP step;
//! * [`search`]: the driver (budget, penalty, final feasibility filter, confirmation);
//! * [`session`]: the exact evaluation budget, the design cache and the history observer;
//! * [`score`]: weighted objective, constraint margins, penalty, Pareto filter;
//! * [`slices`]: response-surface slices through the best design;
//! * [`progress`]: the progress bar with the best-so-far on standard error.
//!
//! The coupled simulation plugs in as an [`evaluator::Evaluator`]; everything here is tested
//! with [`evaluator::AnalyticEvaluator`]. A simulation evaluator holds the plan's
//! [`space::DesignSpace`] and the base problem document, builds each design's problem with
//! [`space::DesignSpace::problem`], runs the model of the requested [`evaluator::Fidelity`]
//! and returns the figures named in [`plan::SIMULATION_OBJECTIVES`] (plus
//! [`plan::SCUFFING_SAFETY`] when the plan sets `min_scuffing_safety`) in
//! [`evaluator::Evaluation::objectives`]: that is [`simulation::SimulationEvaluator`], which
//! the command line takes from `cli::optimize::simulation_evaluator`.

pub mod constraints;
pub mod doe;
pub mod evaluator;
pub mod global;
pub mod local;
pub mod plan;
pub mod progress;
pub mod runner;
pub mod score;
pub mod search;
pub mod session;
pub mod simulation;
pub mod slices;
pub mod space;
pub mod surrogate;

pub use evaluator::{AnalyticEvaluator, AnalyticFunction, Evaluation, Evaluator, Fidelity};
pub use plan::Plan;
pub use search::{Best, OptimizeResult, optimize};
pub use session::{Phase, Record};
pub use space::{Design, DesignSpace, Variable};
