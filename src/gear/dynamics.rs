//! Six-degree-of-freedom spur gear pair dynamics (paper Eqs. 2–12 and 26–31, MODEL.md §3).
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

use super::excitation::TransmissionError;
use super::friction::FrictionModel;
use super::geometry::GearPair;
use super::mesh_stiffness::{MeshStiffness, StiffnessTable, mean_mesh_stiffness};
use super::ode::dopri5_step;
use crate::error::{CimtError, Result};
use serde::Serialize;
use std::f64::consts::PI;

/// Number of state variables (6 positions, 6 velocities).
pub const STATE: usize = 12;

/// Mesh damping model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum MeshDamping {
    /// No mesh damping.
    None,
    /// Damping ratio form: `c_i = 2 zeta sqrt(m_e / k_mean) k_i` (stiffness-proportional, total
    /// `2 zeta sqrt(k_mean m_e)` at the mean stiffness), `m_e = J_p J_g / (J_p r_bg^2 + J_g r_bp^2)`.
    Ratio {
        /// Damping ratio zeta.
        zeta: f64,
    },
    /// The paper's Eq. 11, `c_i = k_i delta_i 6 (1 - a) / (V ((2a - 1)^2 + 3))`,
    /// `a = 1 - 0.022 V^0.36`. As printed, Eq. 11 has units N·s/m² (k/V); the factor `delta_i`
    /// of the hysteresis-damping (Hunt–Crossley type) law it comes from restores N·s/m.
    Hysteresis {
        /// Initial approach (impact) velocity `V`, m/s.
        approach_velocity: f64,
    },
}

/// Which mesh stiffness the dynamics uses.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum StiffnessModel {
    /// Potential-energy single-pair stiffness, tabulated over the path of contact.
    PotentialEnergy {
        /// Table nodes over [s_A, s_E].
        table_points: usize,
        /// Gauss–Legendre points per integration segment.
        quadrature_points: usize,
    },
    /// Constant total mesh stiffness (N/m) carried by slot 0 at all times (checks).
    Constant(f64),
}

/// Plain dynamics parameters (SI). Index 0 = pinion, 1 = wheel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicsSpec {
    /// Masses `[m_p, m_g]`, kg.
    pub mass: [f64; 2],
    /// Moments of inertia `[J_p, J_g]`, kg·m².
    pub inertia: [f64; 2],
    /// Bearing stiffness along x (OLOA) `[k_px, k_gx]`, N/m.
    pub support_stiffness_x: [f64; 2],
    /// Bearing stiffness along y (LOA) `[k_py, k_gy]`, N/m.
    pub support_stiffness_y: [f64; 2],
    /// Bearing damping along x `[c_px, c_gx]`, N·s/m.
    pub support_damping_x: [f64; 2],
    /// Bearing damping along y `[c_py, c_gy]`, N·s/m.
    pub support_damping_y: [f64; 2],
    /// Input torque on the pinion `T_p`, N·m.
    pub torque: f64,
    /// Pinion speed, rev/min.
    pub speed_rpm: f64,
    /// Static transmission error excitation.
    pub transmission_error: TransmissionError,
    /// Mesh damping model.
    pub mesh_damping: MeshDamping,
    /// Tooth friction model.
    pub friction: FrictionModel,
    /// Mesh stiffness model.
    pub stiffness: StiffnessModel,
}

impl DynamicsSpec {
    /// The paper's duty and rotor data (Table 1 and Sect. 4 with MODEL.md unit fixes):
    /// masses 2.89/3.02 kg, J 5.4e-3/7.8e-3 kg·m², bearings 5.82e8 N/m and 6.53e3 N·s/m in x and
    /// y, 500 N·m, 1000 r/min, e = 1 µm; mesh damping ratio 0.05 (the paper's Eq. 11 needs an
    /// approach velocity it does not give), no friction.
    pub fn paper_case() -> Self {
        DynamicsSpec {
            mass: [2.89, 3.02],
            inertia: [5.4e-3, 7.8e-3],
            support_stiffness_x: [5.82e8; 2],
            support_stiffness_y: [5.82e8; 2],
            support_damping_x: [6.53e3; 2],
            support_damping_y: [6.53e3; 2],
            torque: 500.0,
            speed_rpm: 1000.0,
            transmission_error: TransmissionError::Constant(1e-6),
            mesh_damping: MeshDamping::Ratio { zeta: 0.05 },
            friction: FrictionModel::None,
            stiffness: StiffnessModel::PotentialEnergy {
                table_points: 241,
                quadrature_points: super::mesh_stiffness::DEFAULT_QUADRATURE_POINTS,
            },
        }
    }
}

/// Integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Method {
    /// Fixed-step classical Runge–Kutta (steps per period = `steps_per_period`, plus the
    /// switching phases).
    Rk4,
    /// Adaptive Dormand–Prince 5(4) with dense output.
    Dopri5,
}

/// Solver settings of [`GearDynamics::simulate`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolverSettings {
    /// Integration method.
    pub method: Method,
    /// RK4 steps per mesh period, and output samples per period (both methods). The default,
    /// 4000, keeps the RK4 energy error of the paper case (fastest mode 6.2 kHz, 450 Hz mesh)
    /// below 1e-8 of the vibration energy per period (2000 steps give about 1e-7).
    pub steps_per_period: usize,
    /// Dopri5 relative tolerance.
    pub rtol: f64,
    /// Dopri5 absolute tolerance relative to the static deflection scale.
    pub atol_rel: f64,
    /// Relative periodicity tolerance (state at consecutive period starts).
    pub periodic_tolerance: f64,
    /// Minimum number of periods before the periodicity test counts.
    pub min_periods: usize,
    /// Maximum number of periods before giving up (result then `converged = false`).
    pub max_periods: usize,
    /// Steady periods sampled for the results.
    pub report_periods: usize,
    /// Mesh harmonics 1..=harmonics in the spectra.
    pub harmonics: usize,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            method: Method::Rk4,
            steps_per_period: 4000,
            rtol: 1e-10,
            atol_rel: 1e-10,
            periodic_tolerance: 1e-8,
            min_periods: 3,
            max_periods: 400,
            report_periods: 1,
            harmonics: 10,
        }
    }
}

impl SolverSettings {
    /// Checks ranges.
    pub fn validate(&self) -> Result<()> {
        if self.steps_per_period < 16 {
            return Err(CimtError::invalid(
                "solver.steps_per_period",
                self.steps_per_period,
                "must be >= 16",
            ));
        }
        for (f, v) in [
            ("solver.rtol", self.rtol),
            ("solver.atol_rel", self.atol_rel),
            ("solver.periodic_tolerance", self.periodic_tolerance),
        ] {
            if !(v.is_finite() && v > 0.0 && v < 1.0) {
                return Err(CimtError::invalid(f, v, "must lie in (0, 1)"));
            }
        }
        if self.max_periods < self.min_periods.max(1) || self.report_periods == 0 {
            return Err(CimtError::invalid(
                "solver.max_periods",
                self.max_periods,
                "must be >= min_periods, and report_periods >= 1",
            ));
        }
        Ok(())
    }
}

/// Per-step frozen switching state: which slots are in contact and the sign of their nominal
/// sliding.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepContext {
    /// Slot in contact.
    pub active: [bool; 2],
    /// Sign of the nominal sliding speed of the slot (sign of s), 0 at the pitch point.
    pub sign: [f64; 2],
}

/// Phase-only data of the right-hand side (see [`GearDynamics::stage`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stage {
    /// Pair stiffness of slots 0 and 1 from the table (also outside the path), N/m.
    pub k: [f64; 2],
    /// Friction-table `[C_m, F_s + F_r]` of slots 0 and 1 (zero unless a table is used).
    pub friction: [[f64; 2]; 2],
}

/// Forces of the tooth pairs at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairForces {
    /// LOA positions of the slots, m.
    pub s: [f64; 2],
    /// Pair stiffness, N/m (0 out of contact).
    pub k: [f64; 2],
    /// Pair relative displacement `delta_i`, m.
    pub delta: [f64; 2],
    /// Normal (mesh) force of the pairs, N.
    pub force: [f64; 2],
    /// Friction x-force on the pinion tooth of the pairs, N.
    pub friction: [f64; 2],
    /// Friction moment on the pinion (N·m, positive in the rotation direction).
    pub moment_p: f64,
    /// Friction moment on the wheel (N·m, positive in the driven direction).
    pub moment_g: f64,
}

/// The gear pair dynamics model, with everything precomputed (stiffness table, constants).
#[derive(Debug, Clone)]
pub struct GearDynamics {
    /// The geometry.
    pub pair: GearPair,
    /// The parameters.
    pub spec: DynamicsSpec,
    table: Option<StiffnessTable>,
    k_const: f64,
    /// Mean mesh stiffness over a period, N/m.
    pub k_mean: f64,
    /// Equivalent torsional mass `J_p J_g / (J_p r_bg^2 + J_g r_bp^2)`, kg.
    pub equivalent_mass: f64,
    /// Mesh frequency, Hz.
    pub mesh_frequency: f64,
    rb: [f64; 2],
    rho0: [f64; 2],
    inv_mass: [f64; 2],
    inv_inertia: [f64; 2],
    inv_rb: [f64; 2],
    inv_rigid_mass: f64,
    s_a: f64,
    p_b: f64,
    load_torque_ratio: f64,
    ratio_damping: f64,
    hyst_factor: f64,
    breakpoints: Vec<f64>,
}

fn check_arr(field: &str, v: [f64; 2], allow_zero: bool) -> Result<()> {
    for (i, x) in v.iter().enumerate() {
        let ok = x.is_finite() && (*x > 0.0 || (allow_zero && *x == 0.0));
        if !ok {
            return Err(CimtError::invalid(
                format!("{field}[{i}]"),
                x,
                if allow_zero {
                    "must be finite and >= 0"
                } else {
                    "must be finite and > 0"
                },
            ));
        }
    }
    Ok(())
}

impl GearDynamics {
    /// Builds the model: checks the parameters and tabulates the mesh stiffness once.
    pub fn new(pair: GearPair, spec: DynamicsSpec) -> Result<Self> {
        check_arr("inertia.mass", spec.mass, false)?;
        check_arr("inertia.moment_of_inertia", spec.inertia, false)?;
        check_arr("support.stiffness_x", spec.support_stiffness_x, false)?;
        check_arr("support.stiffness_y", spec.support_stiffness_y, false)?;
        check_arr("support.damping_x", spec.support_damping_x, true)?;
        check_arr("support.damping_y", spec.support_damping_y, true)?;
        if !(spec.torque.is_finite() && spec.torque > 0.0) {
            return Err(CimtError::invalid(
                "operating.torque",
                spec.torque,
                "must be > 0 N·m",
            ));
        }
        if !(spec.speed_rpm.is_finite() && spec.speed_rpm > 0.0) {
            return Err(CimtError::invalid(
                "operating.speed_rpm",
                spec.speed_rpm,
                "must be > 0 rev/min",
            ));
        }
        spec.transmission_error.validate()?;
        spec.friction.validate()?;
        match spec.mesh_damping {
            MeshDamping::Ratio { zeta } if !(zeta.is_finite() && (0.0..=1.0).contains(&zeta)) => {
                return Err(CimtError::invalid(
                    "mesh_damping.zeta",
                    zeta,
                    "must lie in [0, 1]",
                ));
            }
            MeshDamping::Hysteresis {
                approach_velocity: v,
            } if !(v.is_finite() && v > 0.0 && v < 100.0) => {
                return Err(CimtError::invalid(
                    "mesh_damping.approach_velocity",
                    v,
                    "must lie in (0, 100) m/s",
                ));
            }
            _ => {}
        }
        let (table, k_const, k_mean) = match spec.stiffness {
            StiffnessModel::PotentialEnergy {
                table_points,
                quadrature_points,
            } => {
                if table_points < 8 || quadrature_points == 0 {
                    return Err(CimtError::invalid(
                        "stiffness.table_points",
                        table_points,
                        "must be >= 8 (and quadrature_points >= 1)",
                    ));
                }
                let calc = MeshStiffness::new(&pair, quadrature_points);
                let t = StiffnessTable::new(&pair, &calc, table_points);
                let km = mean_mesh_stiffness(&pair, &t);
                (Some(t), 0.0, km)
            }
            StiffnessModel::Constant(k) => {
                if !(k.is_finite() && k > 0.0) {
                    return Err(CimtError::invalid(
                        "stiffness.constant",
                        k,
                        "must be > 0 N/m",
                    ));
                }
                (None, k, k)
            }
        };
        let rb = pair.base_radius;
        let [jp, jg] = spec.inertia;
        let me = jp * jg / (jp * rb[1] * rb[1] + jg * rb[0] * rb[0]);
        let ratio_damping = match spec.mesh_damping {
            MeshDamping::Ratio { zeta } => 2.0 * zeta * (me / k_mean).sqrt(),
            _ => 0.0,
        };
        let hyst_factor = match spec.mesh_damping {
            MeshDamping::Hysteresis {
                approach_velocity: v,
            } => {
                let a = 1.0 - 0.022 * v.powf(0.36);
                6.0 * (1.0 - a) / (v * ((2.0 * a - 1.0).powi(2) + 3.0))
            }
            _ => 0.0,
        };
        let mut breakpoints = vec![0.0, pair.exit_phase(), pair.pitch_phase(), 1.0];
        breakpoints.sort_by(|a, b| a.partial_cmp(b).unwrap());
        breakpoints.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        let mesh_frequency = pair.mesh_frequency(spec.speed_rpm);
        let tan_w = pair.working_pressure_angle.tan();
        Ok(GearDynamics {
            rho0: [rb[0] * tan_w, rb[1] * tan_w],
            inv_mass: [1.0 / spec.mass[0], 1.0 / spec.mass[1]],
            inv_inertia: [1.0 / spec.inertia[0], 1.0 / spec.inertia[1]],
            inv_rb: [1.0 / rb[0], 1.0 / rb[1]],
            inv_rigid_mass: 1.0 / (jp / (rb[0] * rb[0]) + jg / (rb[1] * rb[1])),
            s_a: pair.s_a,
            p_b: pair.base_pitch,
            load_torque_ratio: rb[1] / rb[0],
            pair,
            spec,
            table,
            k_const,
            k_mean,
            equivalent_mass: me,
            mesh_frequency,
            rb,
            ratio_damping,
            hyst_factor,
            breakpoints,
        })
    }

    /// The same model with another friction model (the stiffness table and every other
    /// precomputed constant are kept): the coupled loop swaps the friction table each
    /// iteration without re-tabulating the mesh stiffness.
    pub fn with_friction(&self, friction: FrictionModel) -> Result<Self> {
        friction.validate()?;
        let mut m = self.clone();
        m.spec.friction = friction;
        Ok(m)
    }

    /// Inverse masses `1/m_p`, `1/m_g` (kg^-1) and inverse polar moments `1/J_p`, `1/J_g`
    /// (kg^-1 m^-2), in that order.
    pub fn inverse_inertias(&self) -> [f64; 4] {
        [
            self.inv_mass[0],
            self.inv_mass[1],
            self.inv_inertia[0],
            self.inv_inertia[1],
        ]
    }

    /// The precomputed single-pair stiffness table (None for a constant stiffness).
    pub fn stiffness_table(&self) -> Option<&StiffnessTable> {
        self.table.as_ref()
    }

    /// Switching phases in [0, 1] (entry, exit, pitch; including 0 and 1).
    pub fn switching_phases(&self) -> &[f64] {
        &self.breakpoints
    }

    /// Switching state at mesh phase `tau` in [0, 1) (right-continuous).
    pub fn context_at(&self, tau: f64) -> StepContext {
        let p = self.pair.pairs_in_contact(tau);
        let mut c = StepContext {
            active: [p[0].0, p[1].0],
            sign: [sgn(p[0].1), sgn(p[1].1)],
        };
        if self.table.is_none() {
            c.active = [true, false];
        }
        c
    }

    #[inline]
    fn pair_k(&self, s: f64) -> f64 {
        match &self.table {
            Some(t) => t.eval(s),
            None => self.k_const,
        }
    }

    /// Pair forces at mesh phase `tau` (within the period) for state `y`.
    #[inline]
    pub fn forces(&self, tau: f64, y: &[f64; STATE], ctx: &StepContext) -> PairForces {
        self.forces_impl(tau, y, ctx, None)
    }

    /// Phase-only data of the right-hand side at `tau` (pair stiffness and friction-table
    /// values of both slots), precomputed once per phase grid for RK4.
    pub fn stage(&self, tau: f64) -> Stage {
        let mut st = Stage::default();
        for j in 0..2 {
            let s = self.s_a + (tau + j as f64) * self.p_b;
            st.k[j] = self.pair_k(s);
            if let FrictionModel::Table(t) = &self.spec.friction {
                let (cm, fs, fr) = t.eval(s);
                st.friction[j] = [cm, fs + fr];
            }
        }
        st
    }

    #[inline(always)]
    fn forces_impl(
        &self,
        tau: f64,
        y: &[f64; STATE],
        ctx: &StepContext,
        pre: Option<&Stage>,
    ) -> PairForces {
        let (e, de_dtau) = self.spec.transmission_error.eval(tau);
        let de = de_dtau * self.mesh_frequency;
        let [rbp, rbg] = self.rb;
        let rel = rbp * y[0] - rbg * y[1] + y[2] - y[3];
        let drel = rbp * y[6] - rbg * y[7] + y[8] - y[9];
        let mut out = PairForces::default();
        for j in 0..2 {
            let s = self.s_a + (tau + j as f64) * self.p_b;
            out.s[j] = s;
            if !ctx.active[j] {
                continue;
            }
            let k = match pre {
                Some(p) => p.k[j],
                None => self.pair_k(s),
            };
            let d = rel - e;
            out.k[j] = k;
            out.delta[j] = d;
            if d <= 0.0 {
                continue;
            }
            let c = match self.spec.mesh_damping {
                MeshDamping::None => 0.0,
                MeshDamping::Ratio { .. } => self.ratio_damping * k,
                MeshDamping::Hysteresis { .. } => self.hyst_factor * k * d,
            };
            let f = (k * d + c * (drel - de)).max(0.0);
            out.force[j] = f;
            let rho1 = self.rho0[0] + s;
            let rho2 = self.rho0[1] - s;
            let ff = match &self.spec.friction {
                FrictionModel::None => 0.0,
                FrictionModel::Coulomb { mu } => -mu * f * ctx.sign[j],
                FrictionModel::Table(t) => {
                    let [cm, fsr] = match pre {
                        Some(p) => p.friction[j],
                        None => {
                            let (cm, fs, fr) = t.eval(s);
                            [cm, fs + fr]
                        }
                    };
                    let dus = rho1 * y[6] + y[10] - rho2 * y[7] - y[11];
                    -cm * dus + fsr
                }
            };
            out.friction[j] = ff;
            out.moment_p += ff * rho1;
            out.moment_g -= ff * rho2;
        }
        out
    }

    /// Time derivative of the state at mesh phase `tau`.
    #[inline]
    pub fn derivative(&self, tau: f64, y: &[f64; STATE], ctx: &StepContext) -> [f64; STATE] {
        self.derivative_impl(tau, y, ctx, None)
    }

    /// [`GearDynamics::derivative`] with the phase-only data precomputed ([`GearDynamics::stage`]).
    #[inline]
    pub fn derivative_staged(
        &self,
        tau: f64,
        y: &[f64; STATE],
        ctx: &StepContext,
        stage: &Stage,
    ) -> [f64; STATE] {
        self.derivative_impl(tau, y, ctx, Some(stage))
    }

    #[inline(always)]
    fn derivative_impl(
        &self,
        tau: f64,
        y: &[f64; STATE],
        ctx: &StepContext,
        pre: Option<&Stage>,
    ) -> [f64; STATE] {
        let pf = self.forces_impl(tau, y, ctx, pre);
        let sp = &self.spec;
        let f = pf.force[0] + pf.force[1];
        let ff = pf.friction[0] + pf.friction[1];
        let tp = sp.torque;
        let tg = self.load_torque_ratio * tp;
        let qp = tp - self.rb[0] * f + pf.moment_p;
        let qg = -tg + self.rb[1] * f + pf.moment_g;
        // Rigid-body component of the torsional load (only the friction moments contribute),
        // removed by mass-orthogonal projection: a_r = phi_r^T Q / (phi_r^T M phi_r).
        let a_r = (qp * self.inv_rb[0] + qg * self.inv_rb[1]) * self.inv_rigid_mass;
        let mut d = [0.0; STATE];
        d[..6].copy_from_slice(&y[6..]);
        let (im, ij) = (self.inv_mass, self.inv_inertia);
        d[6] = qp * ij[0] - a_r * self.inv_rb[0];
        d[7] = qg * ij[1] - a_r * self.inv_rb[1];
        d[8] = (-sp.support_damping_y[0] * y[8] - sp.support_stiffness_y[0] * y[2] - f) * im[0];
        d[9] = (-sp.support_damping_y[1] * y[9] - sp.support_stiffness_y[1] * y[3] + f) * im[1];
        d[10] = (-sp.support_damping_x[0] * y[10] - sp.support_stiffness_x[0] * y[4] + ff) * im[0];
        d[11] = (-sp.support_damping_x[1] * y[11] - sp.support_stiffness_x[1] * y[5] - ff) * im[1];
        d
    }

    /// Static equilibrium under the mean stiffness (no friction): `F0 = T_p / r_bp`,
    /// `delta = F0 / k_mean`, bearings deflected by `F0 / k_y`, `theta_g = 0`.
    pub fn static_state(&self) -> [f64; STATE] {
        let f0 = self.spec.torque / self.rb[0];
        let d = f0 / self.k_mean;
        let yp = -f0 / self.spec.support_stiffness_y[0];
        let yg = f0 / self.spec.support_stiffness_y[1];
        let e0 = self.spec.transmission_error.mean();
        let mut y = [0.0; STATE];
        y[0] = (d + e0 - yp + yg) / self.rb[0];
        y[2] = yp;
        y[3] = yg;
        y
    }

    /// Mechanical energy (J) of a conservative configuration (no damping, no friction, constant
    /// stiffness, pairs in contact): kinetic + mesh + bearing strain energy minus the potential
    /// of the constant torques `T_p theta_p - T_g theta_g`.
    pub fn mechanical_energy(&self, tau: f64, y: &[f64; STATE]) -> f64 {
        let sp = &self.spec;
        let ctx = self.context_at(tau);
        let pf = self.forces(tau, y, &ctx);
        let mut e = 0.5
            * (sp.inertia[0] * y[6] * y[6]
                + sp.inertia[1] * y[7] * y[7]
                + sp.mass[0] * (y[8] * y[8] + y[10] * y[10])
                + sp.mass[1] * (y[9] * y[9] + y[11] * y[11]));
        for j in 0..2 {
            if pf.delta[j] > 0.0 {
                e += 0.5 * pf.k[j] * pf.delta[j] * pf.delta[j];
            }
        }
        e += 0.5
            * (sp.support_stiffness_y[0] * y[2] * y[2]
                + sp.support_stiffness_y[1] * y[3] * y[3]
                + sp.support_stiffness_x[0] * y[4] * y[4]
                + sp.support_stiffness_x[1] * y[5] * y[5]);
        e - sp.torque * y[0] + self.load_torque_ratio * sp.torque * y[1]
    }

    /// Phase grid of one period for RK4: `steps_per_period` uniform nodes merged with the
    /// switching phases (a node closer than 1e-3 of a step to a switching phase moves onto it).
    /// Returns `(phase, output index)` per node; the output index is `Some(j)` for `j / n`.
    pub fn rk4_grid(&self, steps_per_period: usize) -> Vec<(f64, Option<usize>)> {
        let n = steps_per_period;
        let mut nodes: Vec<(f64, Option<usize>)> =
            (0..=n).map(|j| (j as f64 / n as f64, Some(j))).collect();
        for &b in &self.breakpoints {
            let j = (b * n as f64).round() as usize;
            if (b - j as f64 / n as f64).abs() * (n as f64) < 1e-3 {
                continue;
            }
            nodes.push((b, None));
        }
        nodes.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
        nodes
    }

    /// Integrates from `y0` (state at phase 0) until periodic, then samples the steady periods.
    pub fn simulate_from(&self, y0: [f64; STATE], set: &SolverSettings) -> Result<DynamicsResult> {
        set.validate()?;
        let mut run = Runner::new(self, set);
        let mut y = y0;
        let mut residuals = Vec::new();
        let mut converged = false;
        let mut periods = 0;
        while periods < set.max_periods {
            let (y_end, scale) = run.period(y, None);
            periods += 1;
            let res = periodicity_residual(&y, &y_end, &scale, &self.rb);
            residuals.push(res);
            y = y_end;
            if periods >= set.min_periods && res < set.periodic_tolerance {
                converged = true;
                break;
            }
        }
        let mut rec = Recorder::new(set.steps_per_period * set.report_periods);
        for p in 0..set.report_periods {
            run.offset = p;
            let (y_end, _) = run.period(y, Some(&mut rec));
            y = y_end;
        }
        Ok(self.finish(rec, set, converged, periods, residuals, run.stats, y))
    }

    /// Integrates `periods` mesh periods from `y0` (state at phase 0) with the given method and
    /// returns the states at the start of every period (`periods + 1` states, the first `y0`),
    /// without the periodicity test or sampling.
    pub fn period_states(
        &self,
        y0: [f64; STATE],
        periods: usize,
        set: &SolverSettings,
    ) -> Result<Vec<[f64; STATE]>> {
        set.validate()?;
        let mut run = Runner::new(self, set);
        let mut out = Vec::with_capacity(periods + 1);
        out.push(y0);
        let mut y = y0;
        for _ in 0..periods {
            y = run.period(y, None).0;
            out.push(y);
        }
        Ok(out)
    }

    /// Integrates from the static state ([`GearDynamics::static_state`]).
    pub fn simulate(&self, set: &SolverSettings) -> Result<DynamicsResult> {
        self.simulate_from(self.static_state(), set)
    }

    #[allow(clippy::too_many_arguments)]
    fn finish(
        &self,
        rec: Recorder,
        set: &SolverSettings,
        converged: bool,
        periods: usize,
        residuals: Vec<f64>,
        stats: Stats,
        y_end: [f64; STATE],
    ) -> DynamicsResult {
        let n = rec.time.len();
        let mut series = TimeSeries {
            time: rec.time,
            phase: rec.phase,
            theta_p: Vec::with_capacity(n),
            theta_g: Vec::with_capacity(n),
            y_p: Vec::with_capacity(n),
            y_g: Vec::with_capacity(n),
            x_p: Vec::with_capacity(n),
            x_g: Vec::with_capacity(n),
            s: [Vec::with_capacity(n), Vec::with_capacity(n)],
            force: [Vec::with_capacity(n), Vec::with_capacity(n)],
            force_total: Vec::with_capacity(n),
            friction: [Vec::with_capacity(n), Vec::with_capacity(n)],
            dte: Vec::with_capacity(n),
        };
        for (i, y) in rec.state.iter().enumerate() {
            let tau = series.phase[i];
            let ctx = self.context_at(tau);
            let pf = self.forces(tau, y, &ctx);
            series.theta_p.push(y[0]);
            series.theta_g.push(y[1]);
            series.y_p.push(y[2]);
            series.y_g.push(y[3]);
            series.x_p.push(y[4]);
            series.x_g.push(y[5]);
            for j in 0..2 {
                series.s[j].push(pf.s[j]);
                series.force[j].push(pf.force[j]);
                series.friction[j].push(pf.friction[j]);
            }
            series.force_total.push(pf.force[0] + pf.force[1]);
            series
                .dte
                .push(self.rb[0] * y[0] - self.rb[1] * y[1] + y[2] - y[3]);
        }
        let h = set.harmonics;
        let per = set.report_periods;
        let stat = |v: &Vec<f64>| SignalStats::of(v, h, per);
        let summary = DynamicsSummary {
            static_force: self.spec.torque / self.rb[0],
            force_total: stat(&series.force_total),
            dte: stat(&series.dte),
            x_p: stat(&series.x_p),
            x_g: stat(&series.x_g),
            y_p: stat(&series.y_p),
            y_g: stat(&series.y_g),
        };
        DynamicsResult {
            method: set.method,
            converged,
            periods,
            periodicity_residuals: residuals,
            periodic_tolerance: set.periodic_tolerance,
            steps: stats.steps,
            rejected_steps: stats.rejected,
            rhs_evaluations: stats.rhs,
            mesh_frequency: self.mesh_frequency,
            samples_per_period: set.steps_per_period,
            report_periods: per,
            k_mean: self.k_mean,
            final_state: y_end,
            series,
            summary,
        }
    }
}

#[inline]
fn sgn(s: f64) -> f64 {
    if s > 0.0 {
        1.0
    } else if s < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Relative periodicity residual between the states at the starts of two consecutive periods.
fn periodicity_residual(
    a: &[f64; STATE],
    b: &[f64; STATE],
    scale: &[f64; STATE],
    rb: &[f64; 2],
) -> f64 {
    let conv = |i: usize| match i {
        0 | 6 => rb[0],
        1 | 7 => rb[1],
        _ => 1.0,
    };
    let gpos = (0..6).map(|i| scale[i] * conv(i)).fold(0.0, f64::max);
    let gvel = (6..12).map(|i| scale[i] * conv(i)).fold(0.0, f64::max);
    let mut r: f64 = 0.0;
    for i in 0..STATE {
        let g = if i < 6 { gpos } else { gvel };
        let sc = (scale[i] * conv(i)).max(1e-3 * g).max(1e-300);
        r = r.max((a[i] - b[i]).abs() * conv(i) / sc);
    }
    r
}

/// A prepared period integrator (phase grid, precomputed stiffness stages and tolerances built
/// once), for callers that step many periods themselves, e.g. the coupling loop.
pub struct PeriodIntegrator<'a> {
    runner: Runner<'a>,
}

impl<'a> PeriodIntegrator<'a> {
    /// Prepares the integrator for `model` with the method and step settings of `set`.
    pub fn new(model: &'a GearDynamics, set: &'a SolverSettings) -> Result<Self> {
        set.validate()?;
        Ok(PeriodIntegrator {
            runner: Runner::new(model, set),
        })
    }

    /// Integrates one mesh period from the state `y0` at phase 0; returns the state at the end.
    pub fn period(&mut self, y0: [f64; STATE]) -> [f64; STATE] {
        self.runner.period(y0, None).0
    }

    /// Right-hand-side evaluations so far.
    pub fn rhs_evaluations(&self) -> u64 {
        self.runner.stats.rhs
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct Stats {
    steps: u64,
    rejected: u64,
    rhs: u64,
}

struct Recorder {
    time: Vec<f64>,
    phase: Vec<f64>,
    state: Vec<[f64; STATE]>,
}

impl Recorder {
    fn new(cap: usize) -> Self {
        Recorder {
            time: Vec::with_capacity(cap),
            phase: Vec::with_capacity(cap),
            state: Vec::with_capacity(cap),
        }
    }
}

struct Runner<'a> {
    model: &'a GearDynamics,
    set: &'a SolverSettings,
    grid: Vec<(f64, Option<usize>)>,
    /// Stage data at grid node w (index 2w) and interval midpoints (2w + 1).
    stages: Vec<Stage>,
    ctxs: Vec<StepContext>,
    stats: Stats,
    h_last: f64,
    atol: [f64; STATE],
    offset: usize,
}

impl<'a> Runner<'a> {
    fn new(model: &'a GearDynamics, set: &'a SolverSettings) -> Self {
        let grid = if set.method == Method::Rk4 {
            model.rk4_grid(set.steps_per_period)
        } else {
            Vec::new()
        };
        let mut stages = Vec::with_capacity(2 * grid.len());
        let mut ctxs = Vec::with_capacity(grid.len());
        for w in 0..grid.len() {
            stages.push(model.stage(grid[w].0));
            if w + 1 < grid.len() {
                let mid = 0.5 * (grid[w].0 + grid[w + 1].0);
                stages.push(model.stage(mid));
                ctxs.push(model.context_at(mid));
            }
        }
        let d = model.spec.torque / model.rb[0] / model.k_mean;
        let w = 2.0 * PI * model.mesh_frequency;
        let mut atol = [0.0; STATE];
        for (i, a) in atol.iter_mut().enumerate() {
            let len = match i % 6 {
                0 => d / model.rb[0],
                1 => d / model.rb[1],
                _ => d,
            };
            *a = set.atol_rel * if i < 6 { len } else { len * w };
        }
        Runner {
            model,
            set,
            grid,
            stages,
            ctxs,
            stats: Stats::default(),
            h_last: 1.0 / set.steps_per_period as f64,
            atol,
            offset: 0,
        }
    }

    /// Integrates one mesh period from phase 0; returns the end state and the per-component
    /// maximum magnitude over the period.
    fn period(
        &mut self,
        y0: [f64; STATE],
        rec: Option<&mut Recorder>,
    ) -> ([f64; STATE], [f64; STATE]) {
        match self.set.method {
            Method::Rk4 => self.period_rk4(y0, rec),
            Method::Dopri5 => self.period_dopri(y0, rec),
        }
    }

    fn record(&self, rec: &mut Recorder, tau: f64, y: &[f64; STATE]) {
        rec.time
            .push((self.offset as f64 + tau) / self.model.mesh_frequency);
        rec.phase.push(tau);
        rec.state.push(*y);
    }

    fn period_rk4(
        &mut self,
        y0: [f64; STATE],
        mut rec: Option<&mut Recorder>,
    ) -> ([f64; STATE], [f64; STATE]) {
        let m = self.model;
        let inv_fm = 1.0 / m.mesh_frequency;
        let mut y = y0;
        let mut scale = [0.0f64; STATE];
        let n = self.set.steps_per_period;
        let mut rhs = 0u64;
        for w in 0..self.grid.len() - 1 {
            let (ta, ja) = self.grid[w];
            let tb = self.grid[w + 1].0;
            if let (Some(r), Some(j)) = (rec.as_deref_mut(), ja)
                && j < n
            {
                self.record(r, ta, &y);
            }
            let ctx = &self.ctxs[w];
            let (s0, s1, s2) = (
                &self.stages[2 * w],
                &self.stages[2 * w + 1],
                &self.stages[2 * w + 2],
            );
            let h = (tb - ta) * inv_fm; // time step, s
            let tm = 0.5 * (ta + tb);
            let k1 = m.derivative_staged(ta, &y, ctx, s0);
            let mut tmp = [0.0; STATE];
            for i in 0..STATE {
                tmp[i] = y[i] + 0.5 * h * k1[i];
            }
            let k2 = m.derivative_staged(tm, &tmp, ctx, s1);
            for i in 0..STATE {
                tmp[i] = y[i] + 0.5 * h * k2[i];
            }
            let k3 = m.derivative_staged(tm, &tmp, ctx, s1);
            for i in 0..STATE {
                tmp[i] = y[i] + h * k3[i];
            }
            let k4 = m.derivative_staged(tb, &tmp, ctx, s2);
            for i in 0..STATE {
                y[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
                scale[i] = scale[i].max(y[i].abs());
            }
            rhs += 4;
        }
        self.stats.rhs += rhs;
        self.stats.steps += (self.grid.len() - 1) as u64;
        (y, scale)
    }

    fn period_dopri(
        &mut self,
        y0: [f64; STATE],
        mut rec: Option<&mut Recorder>,
    ) -> ([f64; STATE], [f64; STATE]) {
        let m = self.model;
        let inv_fm = 1.0 / m.mesh_frequency;
        let n = self.set.steps_per_period;
        let mut y = y0;
        let mut scale = [0.0f64; STATE];
        let mut next_out = 0usize; // next output index j (phase j / n)
        let bps = m.breakpoints.clone();
        let mut rhs = 0u64;
        for w in 0..bps.len() - 1 {
            let (a, b) = (bps[w], bps[w + 1]);
            let ctx = m.context_at(0.5 * (a + b));
            let mut f = |tau: f64, s: &[f64; STATE]| {
                rhs += 1;
                let mut d = m.derivative(tau, s, &ctx);
                for v in d.iter_mut() {
                    *v *= inv_fm;
                }
                d
            };
            let mut t = a;
            let mut f0 = f(t, &y);
            let mut h = self.h_last.min(b - a);
            while t < b {
                let last = t + h >= b - 1e-14;
                if last {
                    h = b - t;
                }
                let st = dopri5_step(&mut f, t, &y, &f0, h);
                let mut err: f64 = 0.0;
                for i in 0..STATE {
                    let sc = self.atol[i] + self.set.rtol * y[i].abs().max(st.y[i].abs());
                    err = err.max(st.err[i].abs() / sc);
                }
                if err <= 1.0 {
                    let t1 = if last { b } else { t + h };
                    if let Some(r) = rec.as_deref_mut() {
                        while next_out < n && (next_out as f64 / n as f64) < t1 {
                            let tau = next_out as f64 / n as f64;
                            let yi = st.interpolate((tau - t) / h);
                            self.record(r, tau, &yi);
                            next_out += 1;
                        }
                    }
                    t = t1;
                    y = st.y;
                    f0 = st.f_end;
                    for i in 0..STATE {
                        scale[i] = scale[i].max(y[i].abs());
                    }
                    self.stats.steps += 1;
                    let fac = if err == 0.0 {
                        5.0
                    } else {
                        (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
                    };
                    if !last {
                        self.h_last = h * fac;
                    }
                    h = (h * fac).min(1.0);
                } else {
                    self.stats.rejected += 1;
                    h *= (0.9 * err.powf(-0.2)).clamp(0.1, 0.9);
                }
            }
        }
        self.stats.rhs += rhs;
        (y, scale)
    }
}

/// Time series over the reported steady periods (one sample per output phase).
#[derive(Debug, Clone, Serialize)]
pub struct TimeSeries {
    /// Time from the start of the first reported period, s.
    pub time: Vec<f64>,
    /// Mesh phase in [0, 1).
    pub phase: Vec<f64>,
    /// Pinion vibratory rotation, rad.
    pub theta_p: Vec<f64>,
    /// Wheel vibratory rotation, rad.
    pub theta_g: Vec<f64>,
    /// Pinion LOA displacement, m.
    pub y_p: Vec<f64>,
    /// Wheel LOA displacement, m.
    pub y_g: Vec<f64>,
    /// Pinion OLOA displacement, m.
    pub x_p: Vec<f64>,
    /// Wheel OLOA displacement, m.
    pub x_g: Vec<f64>,
    /// LOA positions of slots 0 and 1, m.
    pub s: [Vec<f64>; 2],
    /// Dynamic mesh force of slots 0 and 1, N.
    pub force: [Vec<f64>; 2],
    /// Total dynamic mesh force, N.
    pub force_total: Vec<f64>,
    /// Friction x-force on the pinion of slots 0 and 1, N.
    pub friction: [Vec<f64>; 2],
    /// Dynamic transmission error `r_bp theta_p - r_bg theta_g + y_p - y_g`, m.
    pub dte: Vec<f64>,
}

/// Statistics of one signal over the steady periods.
#[derive(Debug, Clone, Serialize)]
pub struct SignalStats {
    /// Mean.
    pub mean: f64,
    /// RMS about the mean.
    pub rms: f64,
    /// Peak-to-peak.
    pub peak_to_peak: f64,
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// Amplitudes at mesh harmonics 1..=N (single-sided, DFT of the steady periods).
    pub harmonics: Vec<f64>,
}

impl SignalStats {
    /// Statistics of `v` sampled uniformly over `periods` mesh periods.
    pub fn of(v: &[f64], harmonics: usize, periods: usize) -> Self {
        let n = v.len().max(1);
        let mean = v.iter().sum::<f64>() / n as f64;
        let rms = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
        let min = v.iter().cloned().fold(f64::INFINITY, f64::min);
        let max = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let amps = (1..=harmonics)
            .map(|h| harmonic_amplitude(v, h * periods))
            .collect();
        SignalStats {
            mean,
            rms,
            peak_to_peak: max - min,
            min,
            max,
            harmonics: amps,
        }
    }
}

/// Single-sided amplitude of DFT bin `k` of a uniformly sampled record: `2 |X_k| / N`.
pub fn harmonic_amplitude(v: &[f64], k: usize) -> f64 {
    let n = v.len();
    if n == 0 {
        return 0.0;
    }
    let (mut re, mut im) = (0.0, 0.0);
    for (j, x) in v.iter().enumerate() {
        let a = -2.0 * PI * (k * j % n) as f64 / n as f64;
        re += x * a.cos();
        im += x * a.sin();
    }
    2.0 * (re * re + im * im).sqrt() / n as f64
}

/// Summary of a dynamics run over the steady periods.
#[derive(Debug, Clone, Serialize)]
pub struct DynamicsSummary {
    /// Static mesh force `T_p / r_bp`, N.
    pub static_force: f64,
    /// Total dynamic mesh force, N.
    pub force_total: SignalStats,
    /// Dynamic transmission error, m.
    pub dte: SignalStats,
    /// Pinion OLOA displacement, m.
    pub x_p: SignalStats,
    /// Wheel OLOA displacement, m.
    pub x_g: SignalStats,
    /// Pinion LOA displacement, m.
    pub y_p: SignalStats,
    /// Wheel LOA displacement, m.
    pub y_g: SignalStats,
}

/// Result of [`GearDynamics::simulate`].
#[derive(Debug, Clone, Serialize)]
pub struct DynamicsResult {
    /// Integration method.
    pub method: Method,
    /// True when the periodicity criterion was met within `max_periods`.
    pub converged: bool,
    /// Periods integrated before the reported ones.
    pub periods: usize,
    /// Periodicity residual after each period.
    pub periodicity_residuals: Vec<f64>,
    /// The tolerance the residual was compared with.
    pub periodic_tolerance: f64,
    /// Accepted steps (all periods).
    pub steps: u64,
    /// Rejected steps (Dopri5).
    pub rejected_steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Mesh frequency, Hz.
    pub mesh_frequency: f64,
    /// Samples per period in the series.
    pub samples_per_period: usize,
    /// Reported steady periods.
    pub report_periods: usize,
    /// Mean mesh stiffness, N/m.
    pub k_mean: f64,
    /// State at the end of the run.
    pub final_state: [f64; STATE],
    /// Time series over the steady periods.
    pub series: TimeSeries,
    /// Statistics and spectra.
    pub summary: DynamicsSummary,
}

/// Load and kinematics of one tooth pair at one position on the path of contact, for the
/// lubrication solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathSample {
    /// LOA position, m.
    pub s: f64,
    /// Dynamic normal force of the pair, N.
    pub force: f64,
}

impl DynamicsResult {
    /// The force of one tooth pair along its whole path of contact, assembled from the first
    /// reported period: slot 0 over `[s_A, s_A + p_b)`, then slot 1 up to `s_E`.
    pub fn load_along_path(&self, pair: &GearPair) -> Vec<PathSample> {
        let n = self.samples_per_period.min(self.series.phase.len());
        let mut out = Vec::with_capacity(2 * n);
        for i in 0..n {
            out.push(PathSample {
                s: self.series.s[0][i],
                force: self.series.force[0][i],
            });
        }
        for i in 0..n {
            let s = self.series.s[1][i];
            if s < pair.s_e {
                out.push(PathSample {
                    s,
                    force: self.series.force[1][i],
                });
            }
        }
        out
    }
}
