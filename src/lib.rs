//! `cimt`: coupled gear dynamics and mixed thermal elastohydrodynamic lubrication (TEHL) for
//! finding the laser micro-texture of a gear flank that minimizes friction and off-line-of-action
//! vibration.
//!
//! The crate follows the data flow of the model (`docs/model.md`; the command-line contract is
//! `docs/interface.md`):
//!
//! * [`texture`]: the [`texture::Surface`] height map, its generators and ISO 25178-2 statistics;
//! * [`contact`]: influence coefficients, the DC-FFT deformation operator and the dry
//!   rough-surface contact solver;
//! * [`gear`]: involute geometry and kinematics, potential-energy mesh stiffness, 6-DoF dynamics;
//! * [`lubrication`]: TEHL of a mesh position: rheology, line and area solvers, flash temperature;
//! * [`coupled`]: the gear–TEHL loop: dynamics and contact solves until the mesh loads agree;
//! * [`optimize`]: the texture optimizer and design of experiments (plans, DOE, search);
//! * [`run`]: the command-line runs as library calls (ehl, simulate, export) with typed results;
//! * [`problem`]: the problem-file schema with validation that names the offending field;
//! * [`io`]: exports (npy, csv, 16-bit png, x3p, json sidecars), plots and manifests.
//!
//! All quantities are SI (m, N, Pa, s, rad, K) unless a name says otherwise (`_deg`, `_rpm`).

#![warn(missing_docs)]

pub mod contact;
pub mod coupled;
pub mod error;
pub mod gear;
pub mod io;
pub mod lubrication;
pub mod optimize;
pub mod problem;
pub mod run;
pub mod texture;

pub use error::{CimtError, Result};
