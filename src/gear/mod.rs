//! Spur gear pair: involute geometry and kinematics ([`geometry`]), potential-energy mesh
//! stiffness ([`mesh_stiffness`]), transmission-error excitation ([`excitation`]), friction
//! inputs ([`friction`]), the 6-DoF dynamics ([`dynamics`], integrated by the Runge–Kutta
//! steps of [`ode`]), modal analysis ([`modal`]) and the serializable mesh report ([`report`]).
//!
//! Reference: Wang et al., Materials 2022, 15, 2075, Sect. 2 (Eqs. 2–12, 26–31), with the
//! corrections of `docs/model.md` §2–4 and §15. SI units throughout.

// Index loops over fixed-size state arrays read like the equations they implement.
#![allow(clippy::needless_range_loop)]

pub mod dynamics;
pub mod excitation;
pub mod friction;
pub mod geometry;
pub mod mesh_stiffness;
pub mod modal;
pub mod ode;
pub mod report;

pub use dynamics::{
    DynamicsResult, DynamicsSpec, DynamicsSummary, GearDynamics, MeshDamping, Method,
    PeriodIntegrator, SolverSettings, StiffnessModel,
};
pub use excitation::TransmissionError;
pub use friction::{FrictionModel, FrictionTable};
pub use geometry::{GearPair, GearPairSpec, LoaPoint, MeshPoints};
pub use mesh_stiffness::{MeshStiffness, StiffnessRow, StiffnessSummary, StiffnessTable};
pub use modal::{ModalResult, Mode, modal_analysis};
pub use report::MeshReport;
