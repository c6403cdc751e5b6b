//! The runs of the command line, owned by the library: each takes a validated problem (or
//! plan) and typed options, and returns a typed result that serializes to the command's JSON.
//! The command line only parses arguments, calls one of these and prints or writes what it
//! returns, so scripts that use the library get exactly what `cimt` prints.
//!
//! * [`ehl`]: one lubricated contact (`cimt ehl`): line, strip or point model, steady or with
//!   moving textures; at a gear position through the coupled loop's own contact models;
//! * [`simulate`]: the coupled gear–TEHL run (`cimt simulate`) and its summary;
//! * [`export`]: the texture map of a design, as the optimizer exports it;
//! * [`position`]: gear positions (A–E or a distance) and the static load rule;
//! * [`iso`]: the ISO/TS 6336-20 rating at a position.

pub mod ehl;
pub mod export;
pub mod iso;
pub mod position;
pub mod simulate;

pub use ehl::{EhlOptions, EhlReport, EhlRun, run_ehl};
pub use position::{LoadSource, parse_position, static_position};
pub use simulate::{SimulateOptions, SimulateRun, Summary, run_simulate};
