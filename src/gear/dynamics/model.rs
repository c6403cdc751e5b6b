//! The equations of motion: [`GearDynamics`] holds the precomputed model (stiffness table,
//! inverse inertias, damping factors, switching phases) and evaluates the right-hand side: the
//! switching state of a phase ([`StepContext`]), the tooth-pair forces ([`PairForces`]), the
//! state derivative, the static equilibrium and the mechanical energy.

use super::STATE;
use super::spec::{DynamicsSpec, MeshDamping, StiffnessModel};
use crate::error::{CimtError, Result};
use crate::gear::friction::FrictionModel;
use crate::gear::geometry::GearPair;
use crate::gear::mesh_stiffness::{MeshStiffness, StiffnessTable, mean_mesh_stiffness};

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
    /// Base radii `[r_bp, r_bg]`, m.
    pub(super) rb: [f64; 2],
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
    /// Switching phases in [0, 1], sorted ([`GearDynamics::switching_phases`]).
    pub(super) breakpoints: Vec<f64>,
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
