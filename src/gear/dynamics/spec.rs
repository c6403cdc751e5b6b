//! The plain inputs of the dynamics: rotor, bearing and duty parameters with the mesh damping,
//! stiffness and friction models ([`DynamicsSpec`]), and the integrator settings
//! ([`SolverSettings`]) with their range checks.

use crate::error::{CimtError, Result};
use crate::gear::excitation::TransmissionError;
use crate::gear::friction::FrictionModel;
use serde::Serialize;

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
    /// The paper's duty and rotor data (Table 1 and Sect. 4, with the unit fixes of
    /// `docs/model.md` §15): masses 2.89/3.02 kg, J 5.4e-3/7.8e-3 kg·m², bearings
    /// 5.82e8 N/m and 6.53e3 N·s/m in x and y, 500 N·m, 1000 r/min, e = 1 µm; mesh damping ratio
    /// 0.05 (the paper's Eq. 11 needs an approach velocity it does not give), no friction.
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
                quadrature_points: crate::gear::mesh_stiffness::DEFAULT_QUADRATURE_POINTS,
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

/// Solver settings of [`GearDynamics::simulate`](super::GearDynamics::simulate).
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
