//! The runs of the command line, owned by the library: each takes a validated problem (or
//! plan) and typed options, and returns a typed result that serializes to the command's JSON.
//! The command line only parses arguments, calls one of these and prints or writes what it
//! returns, so scripts that use the library get exactly what `cimt` prints.
//!
//! * [`ehl`]: one lubricated contact (`cimt ehl`): line, strip or point model, steady or with
//!   moving textures; at a gear position through the coupled loop's own contact models;
//! * [`simulate`]: the coupled gear–TEHL run (`cimt simulate`) and its summary;
//! * [`resolution`]: the grid and discretisation error estimate of a coupled run;
//! * [`dynamics`]: the dry gear dynamics run (`cimt dynamics`) and its summary;
//! * [`sweep`]: a parameter sweep of the coupled simulation (`cimt sweep`);
//! * [`optimize`]: the texture optimization of a plan (`cimt optimize`) and `best.json`;
//! * [`doe`]: a plan's design of experiments and the merge of its shards (`cimt doe`);
//! * [`export`]: the texture map of a design, as the optimizer exports it;
//! * [`position`]: gear positions (A–E or a distance) and the static load rule;
//! * [`iso`]: the ISO/TS 6336-20 rating at a position.
//!
//! The runs that write result directories call the writers of [`crate::io::report`]; the
//! physics modules below them never touch files.

pub mod doe;
pub mod dynamics;
pub mod ehl;
pub mod export;
pub mod iso;
pub mod optimize;
pub mod position;
pub mod resolution;
pub mod simulate;
pub mod sweep;

pub use doe::{DoeOptions, DoeReport, MergeReport, merge_shards, run_doe, shard_results};
pub use dynamics::{DynamicsReport, DynamicsRun, run_dynamics};
pub use ehl::{EhlOptions, EhlReport, EhlRun, run_ehl, run_ehl_with_progress};
pub use optimize::{BestReport, OptimizeRun, evaluator_for, run_optimize};
pub use position::{LoadSource, parse_position, static_position};
pub use simulate::{SimulateOptions, SimulateRun, Summary, run_simulate};
pub use sweep::{SweepRun, run_sweep};
