//! Involute spur gear pair: radii, working pressure angle, centre distance, path of contact,
//! contact ratio, the points A–E on the line of action, and the kinematics along it.
//!
//! Textbook relations (e.g. Niemann/Winter, ISO 21771; `docs/model.md` §2):
//! `r = m z / 2`, `r_b = r cos(alpha)`, `r_a = r + m (h_a* + x)`, `r_f = r - m (h_a* + c* - x)`,
//! `inv(alpha_w) = inv(alpha) + 2 tan(alpha) (x1 + x2) / (z1 + z2)`,
//! `a_w = a cos(alpha) / cos(alpha_w)`,
//! `g = sqrt(r_a1^2 - r_b1^2) + sqrt(r_a2^2 - r_b2^2) - a_w sin(alpha_w)`, `eps = g / p_b`.
//!
//! Along the line of action (LOA) the position `s` is measured from the pitch point C, positive
//! towards the end of contact E (the pinion tip). Curvature radii:
//! `rho1 = r_b1 tan(alpha_w) + s`, `rho2 = r_b2 tan(alpha_w) - s`.
//! Index 0 / 1 (or subscript 1 / 2, "p" / "g") is the pinion (driving) / the wheel (driven).

use crate::error::{CimtError, Result};
use serde::Serialize;
use std::f64::consts::PI;

/// Involute function `inv(a) = tan(a) - a` (a in rad).
pub fn involute(a: f64) -> f64 {
    a.tan() - a
}

/// Inverse involute by Newton's method: the angle `a` in [0, pi/2) with `tan(a) - a = v`, `v >= 0`.
/// Converges to machine precision in a handful of iterations.
pub fn inverse_involute(v: f64) -> f64 {
    if v <= 0.0 {
        return 0.0;
    }
    // Start from the series inversion a ≈ (3 v)^(1/3) (good for small v), capped below pi/2.
    let mut a = (3.0 * v).cbrt().min(1.4);
    for _ in 0..60 {
        let f = a.tan() - a - v;
        let fp = a.tan().powi(2);
        let step = f / fp;
        let mut next = a - step;
        if next <= 0.0 {
            next = 0.5 * a;
        }
        if next >= 0.5 * PI {
            next = 0.5 * (a + 0.5 * PI);
        }
        let done = (next - a).abs() <= 1e-15 * a.max(1e-300);
        a = next;
        if done {
            break;
        }
    }
    a
}

/// Plain description of a spur gear pair (SI units: m, rad, Pa). Index 0 = pinion, 1 = wheel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GearPairSpec {
    /// Numbers of teeth `[z1, z2]`.
    pub teeth: [u32; 2],
    /// Module `m`, m.
    pub module: f64,
    /// Reference (generating rack) pressure angle `alpha`, rad.
    pub pressure_angle: f64,
    /// Face width `b` (length of the contact line), m.
    pub face_width: f64,
    /// Addendum coefficient `h_a*` (1.0 for the standard rack).
    pub addendum_coeff: f64,
    /// Clearance (bottom clearance) coefficient `c*` (0.25 for the standard rack).
    pub clearance_coeff: f64,
    /// Profile shift coefficients `[x1, x2]`.
    pub profile_shift: [f64; 2],
    /// Young's moduli `[E1, E2]`, Pa.
    pub youngs_modulus: [f64; 2],
    /// Poisson ratios `[nu1, nu2]`.
    pub poisson: [f64; 2],
    /// Bore (hub hole) radii `[r_int1, r_int2]`, m, used by the fillet-foundation term
    /// (`h_f = r_f / r_int`). `None` means `r_int = 0.4 r_f` (a solid gear on a shaft of 0.4 times
    /// the root diameter, `h_f = 2.5`); see [`GearPairSpec::bore_radius_of`].
    pub bore_radius: Option<[f64; 2]>,
    /// Centre distance stated by the user, m; checked against the one the shifts give.
    pub center_distance: Option<f64>,
}

impl GearPairSpec {
    /// The paper's pair (Wang et al. 2022, Table 1) with the fix of `docs/model.md` §2:
    /// 27/33 teeth, m = 4.5 mm, 20°, b = 45 mm, h_a* = 1, c* = 0.25, no shift, steel
    /// E = 207 GPa, nu = 0.31, a = 135 mm.
    pub fn paper_case() -> Self {
        GearPairSpec {
            teeth: [27, 33],
            module: 4.5e-3,
            pressure_angle: 20f64.to_radians(),
            face_width: 45e-3,
            addendum_coeff: 1.0,
            clearance_coeff: 0.25,
            profile_shift: [0.0, 0.0],
            youngs_modulus: [207e9, 207e9],
            poisson: [0.31, 0.31],
            bore_radius: None,
            center_distance: Some(135e-3),
        }
    }

    /// Bore radius of gear `i` (m): the given one, or by default `0.4 r_f` (so that
    /// `h_f = r_f / r_int = 2.5`, inside the range of Sainsot's fit for solid gears).
    pub fn bore_radius_of(&self, i: usize) -> f64 {
        match self.bore_radius {
            Some(b) => b[i],
            None => 0.4 * root_radius(self, i),
        }
    }
}

fn root_radius(spec: &GearPairSpec, i: usize) -> f64 {
    let r = spec.module * spec.teeth[i] as f64 / 2.0;
    r - spec.module * (spec.addendum_coeff + spec.clearance_coeff - spec.profile_shift[i])
}

/// Which side of the pitch point a LOA position lies on, and the curvature/kinematics there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LoaPoint {
    /// Position along the LOA from the pitch point, m (positive towards E).
    pub s: f64,
    /// Pinion curvature radius `rho1`, m.
    pub rho1: f64,
    /// Wheel curvature radius `rho2`, m.
    pub rho2: f64,
    /// Reduced radius `R = rho1 rho2 / (rho1 + rho2)`, m.
    #[serde(rename = "R")]
    pub reduced_radius: f64,
    /// Pinion surface speed `u1 = omega1 rho1`, m/s.
    pub u1: f64,
    /// Wheel surface speed `u2 = omega2 rho2`, m/s.
    pub u2: f64,
    /// Sliding speed `u_s = u1 - u2`, m/s (changes sign at the pitch point).
    pub sliding_speed: f64,
    /// Entrainment (mean rolling) speed `u_e = (u1 + u2) / 2`, m/s.
    pub entrainment_speed: f64,
    /// Slide-to-roll ratio `u_s / u_e`.
    pub slide_roll_ratio: f64,
}

/// A checked spur gear pair with all derived geometry (SI).
#[derive(Debug, Clone, Serialize)]
pub struct GearPair {
    /// The specification it was built from.
    pub spec: GearPairSpec,
    /// Pitch (reference) radii, m.
    pub pitch_radius: [f64; 2],
    /// Base radii, m.
    pub base_radius: [f64; 2],
    /// Tip radii, m.
    pub tip_radius: [f64; 2],
    /// Root radii, m.
    pub root_radius: [f64; 2],
    /// Working pressure angle `alpha_w`, rad.
    pub working_pressure_angle: f64,
    /// Reference centre distance `a = m (z1 + z2) / 2`, m.
    pub reference_center_distance: f64,
    /// Working centre distance `a_w`, m.
    pub center_distance: f64,
    /// Base pitch `p_b = pi m cos(alpha)`, m.
    pub base_pitch: f64,
    /// Length of the path of contact `g`, m.
    pub path_of_contact: f64,
    /// Transverse contact ratio `eps = g / p_b`.
    pub contact_ratio: f64,
    /// Start of contact A (wheel tip), m from the pitch point (negative).
    pub s_a: f64,
    /// Lowest point of single-tooth contact on the pinion, B = E - p_b, m.
    pub s_b: f64,
    /// Highest point of single-tooth contact on the pinion, D = A + p_b, m.
    pub s_d: f64,
    /// End of contact E (pinion tip), m from the pitch point (positive).
    pub s_e: f64,
}

fn check_pos(field: &str, v: f64) -> Result<()> {
    if !(v.is_finite() && v > 0.0) {
        return Err(CimtError::invalid(field, v, "must be finite and > 0"));
    }
    Ok(())
}

impl GearPair {
    /// Builds and checks the pair. Errors name the offending field: teeth below 6, non-positive
    /// sizes, pressure angle outside (0, 45°), pointed teeth, interference (contact starting
    /// below the base circle), a stated centre distance that differs from the one the profile
    /// shifts give (by more than 1 µm), and a contact ratio outside [1, 2) (the dynamics tracks
    /// at most two tooth pairs).
    pub fn new(spec: GearPairSpec) -> Result<Self> {
        for i in 0..2 {
            if spec.teeth[i] < 6 {
                return Err(CimtError::invalid(
                    format!("gear.teeth[{i}]"),
                    spec.teeth[i],
                    "must be >= 6",
                ));
            }
            check_pos(&format!("gear.youngs_modulus[{i}]"), spec.youngs_modulus[i])?;
            let nu = spec.poisson[i];
            if !(nu.is_finite() && (0.0..0.5).contains(&nu)) {
                return Err(CimtError::invalid(
                    format!("gear.poisson[{i}]"),
                    nu,
                    "must lie in [0, 0.5)",
                ));
            }
            let x = spec.profile_shift[i];
            if !(x.is_finite() && (-1.0..=1.5).contains(&x)) {
                return Err(CimtError::invalid(
                    format!("gear.profile_shift[{i}]"),
                    x,
                    "must lie in [-1, 1.5]",
                ));
            }
        }
        check_pos("gear.module", spec.module)?;
        check_pos("gear.face_width", spec.face_width)?;
        check_pos("gear.addendum_coeff", spec.addendum_coeff)?;
        if !(spec.clearance_coeff.is_finite() && spec.clearance_coeff >= 0.0) {
            return Err(CimtError::invalid(
                "gear.clearance_coeff",
                spec.clearance_coeff,
                "must be >= 0",
            ));
        }
        let alpha = spec.pressure_angle;
        if !(alpha.is_finite() && alpha > 0.0 && alpha < 45f64.to_radians()) {
            return Err(CimtError::invalid(
                "gear.pressure_angle",
                alpha,
                "must lie in (0, 45°) (given in rad)",
            ));
        }
        let m = spec.module;
        let z = [spec.teeth[0] as f64, spec.teeth[1] as f64];
        let r = [m * z[0] / 2.0, m * z[1] / 2.0];
        let rb = [r[0] * alpha.cos(), r[1] * alpha.cos()];
        let ra = [
            r[0] + m * (spec.addendum_coeff + spec.profile_shift[0]),
            r[1] + m * (spec.addendum_coeff + spec.profile_shift[1]),
        ];
        let rf = [root_radius(&spec, 0), root_radius(&spec, 1)];
        if let Some(b) = spec.bore_radius {
            for i in 0..2 {
                if !(b[i].is_finite() && b[i] > 0.0 && b[i] < rf[i]) {
                    return Err(CimtError::invalid(
                        format!("gear.bore_radius[{i}]"),
                        b[i],
                        format!("must lie in (0, root radius {:.6} m)", rf[i]),
                    ));
                }
            }
        }
        // Tooth thickness at the tip must stay positive.
        for i in 0..2 {
            let beta_b = half_tooth_angle_base(z[i], spec.profile_shift[i], alpha);
            let alpha_a = (rb[i] / ra[i]).acos();
            if beta_b - involute(alpha_a) <= 0.0 {
                return Err(CimtError::invalid(
                    format!("gear.profile_shift[{i}]"),
                    spec.profile_shift[i],
                    "gives a pointed tooth (zero tip thickness)",
                ));
            }
        }
        let inv_w = involute(alpha)
            + 2.0 * alpha.tan() * (spec.profile_shift[0] + spec.profile_shift[1]) / (z[0] + z[1]);
        let alpha_w = inverse_involute(inv_w);
        let a = m * (z[0] + z[1]) / 2.0;
        let a_w = a * alpha.cos() / alpha_w.cos();
        if let Some(ac) = spec.center_distance
            && (!(ac.is_finite() && ac > 0.0) || (ac - a_w).abs() > 1e-6)
        {
            {
                return Err(CimtError::invalid(
                    "gear.center_distance",
                    ac,
                    format!(
                        "must equal the working centre distance {:.6} m that teeth, module and \
                         profile shifts give (a_w = a cos(alpha)/cos(alpha_w)); change the \
                         profile shifts to reach another centre distance",
                        a_w
                    ),
                ));
            }
        }
        let pb = PI * m * alpha.cos();
        let l1 = (ra[0] * ra[0] - rb[0] * rb[0]).sqrt();
        let l2 = (ra[1] * ra[1] - rb[1] * rb[1]).sqrt();
        let g = l1 + l2 - a_w * alpha_w.sin();
        let eps = g / pb;
        let s_a = rb[1] * alpha_w.tan() - l2;
        let s_e = l1 - rb[0] * alpha_w.tan();
        if rb[0] * alpha_w.tan() + s_a <= 0.0 || rb[1] * alpha_w.tan() - s_e <= 0.0 {
            return Err(CimtError::invalid(
                "gear.teeth",
                format!("{:?}", spec.teeth),
                "give involute interference (contact beyond the base-circle tangency point)",
            ));
        }
        if !(1.0..2.0).contains(&eps) {
            return Err(CimtError::invalid(
                "gear",
                format!("contact ratio {eps:.4}"),
                "the contact ratio must lie in [1, 2) for this model",
            ));
        }
        Ok(GearPair {
            spec,
            pitch_radius: r,
            base_radius: rb,
            tip_radius: ra,
            root_radius: rf,
            working_pressure_angle: alpha_w,
            reference_center_distance: a,
            center_distance: a_w,
            base_pitch: pb,
            path_of_contact: g,
            contact_ratio: eps,
            s_a,
            s_b: s_e - pb,
            s_d: s_a + pb,
            s_e,
        })
    }

    /// Length of the active profile of each flank `[pinion, gear]`, m: the involute arc
    /// between the points of the flank that meet the path of contact at A and at E. An
    /// involute's arc length from the base circle to roll radius `rho` is `rho^2 / (2 r_b)`,
    /// so the active length is `|rho(E)^2 - rho(A)^2| / (2 r_b)` with the curvature radii of
    /// [`GearPair::curvature_radii`].
    pub fn active_flank_length(&self) -> [f64; 2] {
        let (a1, a2) = self.curvature_radii(self.s_a);
        let (e1, e2) = self.curvature_radii(self.s_e);
        let arc = |a: f64, e: f64, rb: f64| (e * e - a * a).abs() / (2.0 * rb);
        [
            arc(a1, e1, self.base_radius[0]),
            arc(a2, e2, self.base_radius[1]),
        ]
    }

    /// Curvature radii `(rho1, rho2)` at LOA position `s` (m).
    pub fn curvature_radii(&self, s: f64) -> (f64, f64) {
        let t = self.working_pressure_angle.tan();
        (self.base_radius[0] * t + s, self.base_radius[1] * t - s)
    }

    /// Angular speeds `(omega1, omega2)` (rad/s) for a pinion speed in rev/min.
    pub fn angular_speeds(&self, pinion_rpm: f64) -> (f64, f64) {
        let w1 = pinion_rpm * 2.0 * PI / 60.0;
        (
            w1,
            w1 * self.spec.teeth[0] as f64 / self.spec.teeth[1] as f64,
        )
    }

    /// Tooth pairs in contact at LOA position `s` (m) in the static sense: 2 in the
    /// double-contact zones A–B and D–E, 1 in the single-contact zone B–D.
    pub fn static_pairs_in_contact(&self, s: f64) -> usize {
        if s < self.s_b || s > self.s_d { 2 } else { 1 }
    }

    /// Curvature and kinematics at LOA position `s` (m) for a pinion speed (rev/min).
    pub fn point(&self, s: f64, pinion_rpm: f64) -> LoaPoint {
        let (rho1, rho2) = self.curvature_radii(s);
        let (w1, w2) = self.angular_speeds(pinion_rpm);
        let u1 = w1 * rho1;
        let u2 = w2 * rho2;
        let ue = 0.5 * (u1 + u2);
        LoaPoint {
            s,
            rho1,
            rho2,
            reduced_radius: rho1 * rho2 / (rho1 + rho2),
            u1,
            u2,
            sliding_speed: u1 - u2,
            entrainment_speed: ue,
            slide_roll_ratio: if ue != 0.0 { (u1 - u2) / ue } else { 0.0 },
        }
    }

    /// Mesh frequency `f_m = z1 n1 / 60` (Hz) for a pinion speed (rev/min).
    pub fn mesh_frequency(&self, pinion_rpm: f64) -> f64 {
        self.spec.teeth[0] as f64 * pinion_rpm / 60.0
    }

    /// Pinion rotation (rad) that moves the contact by one base pitch: `2 pi / z1`.
    pub fn mesh_angle(&self) -> f64 {
        2.0 * PI / self.spec.teeth[0] as f64
    }

    /// LOA position of tooth-pair slot `j` (0 = the pair that entered last, 1 = the leading
    /// pair) at mesh phase `tau` in [0, 1): `s = s_A + (tau + j) p_b`.
    pub fn slot_position(&self, tau: f64, j: usize) -> f64 {
        self.s_a + (tau + j as f64) * self.base_pitch
    }

    /// Whether LOA position `s` lies on the path of contact, half-open `[s_A, s_E)`
    /// (right-continuous in time: a pair is in contact from the instant it enters at A and
    /// out of contact from the instant it reaches E).
    pub fn on_path(&self, s: f64) -> bool {
        s >= self.s_a && s < self.s_e
    }

    /// Tooth pairs in contact at mesh phase `tau` (any real; its fractional part is used):
    /// `[slot 0, slot 1]` as (in contact, LOA position).
    pub fn pairs_in_contact(&self, tau: f64) -> [(bool, f64); 2] {
        let t = tau - tau.floor();
        let s0 = self.slot_position(t, 0);
        let s1 = self.slot_position(t, 1);
        [(self.on_path(s0), s0), (self.on_path(s1), s1)]
    }

    /// Mesh phase at which tooth-pair slot 1 leaves contact at E: `eps - 1`.
    pub fn exit_phase(&self) -> f64 {
        self.contact_ratio - 1.0
    }

    /// Mesh phase in [0, 1) at which slot 0 passes the pitch point (friction reversal).
    pub fn pitch_phase(&self) -> f64 {
        let t = -self.s_a / self.base_pitch;
        t - t.floor()
    }

    /// Points A, B, C, D, E along the LOA for a pinion speed (rev/min).
    pub fn points(&self, pinion_rpm: f64) -> MeshPoints {
        MeshPoints {
            a: self.point(self.s_a, pinion_rpm),
            b: self.point(self.s_b, pinion_rpm),
            c: self.point(0.0, pinion_rpm),
            d: self.point(self.s_d, pinion_rpm),
            e: self.point(self.s_e, pinion_rpm),
        }
    }
}

/// Half tooth angle at the base circle (rad), measured at the gear centre from the tooth
/// centre line: `beta_b = pi/(2z) + 2 x tan(alpha)/z + inv(alpha)`.
pub fn half_tooth_angle_base(z: f64, x: f64, alpha: f64) -> f64 {
    PI / (2.0 * z) + 2.0 * x * alpha.tan() / z + involute(alpha)
}

/// The five characteristic points of the path of contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeshPoints {
    /// A: start of contact (wheel tip on the pinion root flank).
    #[serde(rename = "A")]
    pub a: LoaPoint,
    /// B: lowest point of single-tooth contact on the pinion (`s_E - p_b`).
    #[serde(rename = "B")]
    pub b: LoaPoint,
    /// C: pitch point (`s = 0`).
    #[serde(rename = "C")]
    pub c: LoaPoint,
    /// D: highest point of single-tooth contact on the pinion (`s_A + p_b`).
    #[serde(rename = "D")]
    pub d: LoaPoint,
    /// E: end of contact (pinion tip).
    #[serde(rename = "E")]
    pub e: LoaPoint,
}
