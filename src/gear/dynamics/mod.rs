//! Six-degree-of-freedom spur gear pair dynamics (paper Eqs. 2–12 and 26–31; `docs/model.md` §4).
//!
//! # Sign convention (used throughout)
//! * DoFs `q = [theta_p, theta_g, y_p, y_g, x_p, x_g]`: vibratory rotations (rad) superposed on
//!   the nominal rotation, both positive in the direction of the nominal motion (the wheel's in
//!   the driven direction); centre displacements along the line of action `y` (m), positive in
//!   the direction the pinion pushes the wheel; and off the line of action `x` (OLOA, m),
//!   positive along the surface velocity of both flanks at the contact.
//! * Relative displacement of tooth pair i along the LOA:
//!   `delta_i = r_bp theta_p - r_bg theta_g + y_p - y_g - e_i(t)` (compression positive).
//! * Pair force `F_i = k_i delta_i + c_i delta_i'` if `delta_i > 0`, else 0 (contact loss);
//!   it is also clamped at 0 from below (a separating pair pulls nothing).
//! * Friction of pair i: x-force on the pinion `F_fp,i` (see [`super::friction`]); on the wheel
//!   `-F_fp,i` (Eq. 23). Its moments are `+F_fp,i rho1_i` on the pinion and `-F_fp,i rho2_i` on
//!   the wheel (moment arms: the curvature radii of that pair).
//! * Equations (generalized torsional loads `Q_p`, `Q_g`):
//!   `Q_p = T_p - r_bp sum F_i + sum F_fp,i rho1_i`, `Q_g = -T_g + r_bg sum F_i - sum F_fp,i rho2_i`,
//!   `J_p theta_p'' = Q_p - J_p a_r / r_bp`, `J_g theta_g'' = Q_g - J_g a_r / r_bg`,
//!   `m_p y_p'' + c_py y_p' + k_py y_p = -sum F_i`, `m_g y_g'' + c_gy y_g' + k_gy y_g = +sum F_i`,
//!   `m_p x_p'' + c_px x_p' + k_px x_p = +sum F_fp,i`, `m_g x_g'' + c_gx x_g' + k_gx x_g = -sum F_fp,i`,
//!   with the load torque `T_g = T_p r_bg / r_bp`. With `F_fp = -C_m du_s + F_s + F_r` and
//!   `du_s = rho1 theta_p' + x_p' - rho2 theta_g' - x_g'` these are Eqs. 26–31 with their
//!   velocity-coupling (C_m) terms, in consistent signs.
//! * Free rotation: the two rotations have a rigid-body mode (`r_bp theta_p = r_bg theta_g`,
//!   no restoring force). Friction moments do not balance (`rho1/r_bp != rho2/r_bg`), so they
//!   would spin it up or down; `a_r = (Q_p/r_bp + Q_g/r_bg) / (J_p/r_bp^2 + J_g/r_bg^2)` is that
//!   rigid-body acceleration, removed by mass-orthogonal projection (an ideal speed-holding drive
//!   on the mean rotation). It leaves the relative coordinate (dynamic transmission error) and
//!   the translations exactly as in the full equations, does no work while the rigid-body
//!   momentum is zero (it stays zero from the static start), and is identically zero without
//!   friction. This is the relative-coordinate treatment of the usual reduced models, written
//!   in the six physical DoFs.
//! * Tooth pairs: slot 0 is the pair that entered contact last (at `s = s_A + tau p_b`), slot 1
//!   the leading pair (`s + p_b`), `tau` the mesh phase in [0, 1) (one unit per mesh period,
//!   nominal rotation). The stiffness is the precomputed single-pair table at each slot's `s`.
//!
//! Integration: fixed-step RK4 on a phase grid that includes the switching phases (tooth entry
//! `tau = 0`, exit `tau = eps - 1`, pitch point), and Dormand–Prince 5(4) with steps aligned to
//! the same phases; both hold the pair activity and friction direction fixed within a step (taken
//! at its midpoint) so every step integrates a smooth right-hand side. Runs continue until the
//! state at the start of consecutive mesh periods agrees to `periodic_tolerance` (relative, per
//! component, with each component scaled by its largest magnitude over the period, floored at
//! 1e-3 of the largest magnitude of its group: positions in LOA metres (`r_b theta`), velocities);
//! results are then sampled over `report_periods` steady periods.
//!
//! # Layout
//! * `spec`: the plain parameters ([`DynamicsSpec`]) and solver settings ([`SolverSettings`]);
//! * `model`: the precomputed model [`GearDynamics`] and its right-hand side (pair forces,
//!   state derivative, static state, mechanical energy);
//! * `integrate`: Runge–Kutta stepping of mesh periods ([`PeriodIntegrator`]) and the run to the
//!   periodic steady state ([`GearDynamics::simulate`]);
//! * `result`: the sampled steady-period series, their statistics and spectra
//!   ([`DynamicsResult`]).

mod integrate;
mod model;
mod result;
mod spec;

pub use integrate::PeriodIntegrator;
pub use model::{GearDynamics, PairForces, Stage, StepContext};
pub use result::{
    DynamicsResult, DynamicsSummary, PathSample, SignalStats, TimeSeries, harmonic_amplitude,
};
pub use spec::{DynamicsSpec, MeshDamping, Method, SolverSettings, StiffnessModel};

/// Number of state variables (6 positions, 6 velocities).
pub const STATE: usize = 12;
