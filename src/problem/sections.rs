//! The sections of a problem file. Key names are the contract of `docs/interface.md` §12; every
//! key with a default says so. Units are SI unless the name says otherwise (`_deg`, `_rpm`).

use serde::{Deserialize, Serialize};

use super::per_gear::PerGear;
use crate::lubrication::area::Cavitation;
use crate::lubrication::line::TimeScheme;
use crate::texture::TextureSpec;

/// `[gear]`: the spur pair's basic design data (Table 1 of the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearSection {
    /// Numbers of teeth `[z_pinion, z_gear]`.
    pub teeth: [u32; 2],
    /// Module m, m.
    pub module: f64,
    /// Reference (cutter) pressure angle, degrees. Default 20.
    #[serde(default = "default_pressure_angle_deg")]
    pub pressure_angle_deg: f64,
    /// Face width b, m.
    pub face_width: f64,
    /// Addendum coefficient h_a* (tip radius r + m (h_a* + x)). Default 1.0.
    #[serde(default = "one")]
    pub addendum_coeff: f64,
    /// Clearance coefficient c* (root radius r - m (h_a* + c* - x)). Default 0.25.
    #[serde(default = "default_clearance_coeff")]
    pub clearance_coeff: f64,
    /// Profile shift coefficients `[x_pinion, x_gear]`. Default `[0, 0]`.
    #[serde(default)]
    pub profile_shift: [f64; 2],
    /// Working centre distance a_w, m. Optional: when given it must equal the value that the
    /// shifts imply (within [`CENTER_DISTANCE_TOLERANCE`](super::CENTER_DISTANCE_TOLERANCE)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center_distance: Option<f64>,
}

/// `[material]`: the gear (or contact body) material. Each key takes one value for both bodies
/// or a `[pinion, gear]` pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSection {
    /// Young's modulus E, Pa.
    pub youngs_modulus: PerGear<f64>,
    /// Poisson's ratio nu.
    pub poisson_ratio: PerGear<f64>,
    /// Density, kg/m^3. Default 7850 (steel, Table 1).
    #[serde(default = "default_steel_density")]
    pub density: PerGear<f64>,
    /// Thermal conductivity, W/(m K). Default 46 (low-alloy steel; not in the paper).
    #[serde(default = "default_steel_conductivity")]
    pub thermal_conductivity: PerGear<f64>,
    /// Specific heat capacity, J/(kg K). Default 470 (steel; not in the paper).
    #[serde(default = "default_steel_specific_heat")]
    pub specific_heat: PerGear<f64>,
}

impl MaterialSection {
    /// Combined plane-strain modulus E' of the two bodies, Pa:
    /// 2/E' = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
    pub fn reduced_modulus(&self) -> f64 {
        let compliance: f64 = (0..2)
            .map(|i| (1.0 - self.poisson_ratio.get(i).powi(2)) / self.youngs_modulus.get(i))
            .sum();
        2.0 / compliance
    }
}

/// `[inertia]`: masses and polar moments of inertia of the two gear bodies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaSection {
    /// Masses `[m_pinion, m_gear]`, kg.
    pub mass: [f64; 2],
    /// Polar moments of inertia `[J_pinion, J_gear]`, kg m^2 (Table 1 prints "kg m^3": a typo).
    pub moment_of_inertia: [f64; 2],
}

/// `[support]`: bearing (support) stiffness and damping of each gear, in x (off the line of
/// action) and y (along it). One value for both gears or a `[pinion, gear]` pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SupportSection {
    /// Support stiffness in x (OLOA), N/m.
    pub stiffness_x: PerGear<f64>,
    /// Support stiffness in y (LOA), N/m.
    pub stiffness_y: PerGear<f64>,
    /// Support damping in x, N s/m (the paper prints "N/m": a unit typo).
    pub damping_x: PerGear<f64>,
    /// Support damping in y, N s/m.
    pub damping_y: PerGear<f64>,
}

/// `[operating]`: the duty.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingSection {
    /// Input torque on the pinion, N m.
    pub torque: f64,
    /// Pinion speed, revolutions per minute.
    pub speed_rpm: f64,
    /// Amplitude of the static transmission error e along the line of action, m.
    /// Default 1e-6 (Table 1: 1.0 µm).
    #[serde(default = "default_transmission_error")]
    pub transmission_error: f64,
}

impl OperatingSection {
    /// Pinion angular speed, rad/s.
    pub fn pinion_angular_speed(&self) -> f64 {
        self.speed_rpm * std::f64::consts::TAU / 60.0
    }
}

/// `[lubricant]`: oil properties (Table 2) and the rheology constants.
///
/// Viscosity (Roelands, with temperature): eta = eta0 exp{(ln eta0 + 9.67)
/// [(1 + p/p0)^z ((T - 138)/(T0 - 138))^(-S0) - 1]}, where z = alpha p0/(ln eta0 + 9.67) and
/// S0 = beta (T0 - 138)/(ln eta0 + 9.67) (eta0 in Pa s, T in K). Give `roelands_z` or
/// `pressure_viscosity_coeff` (or both, if consistent within 0.1 %), and `roelands_s0` or
/// `temperature_viscosity_coeff` (or both, consistent; neither: beta = 0.042 1/K).
/// Density: Dowson–Higginson rho = rho0 (C1 + C2 p)/(C1 + p).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LubricantSection {
    /// Inlet (ambient-pressure) viscosity eta0 at `temperature`, Pa s.
    pub viscosity: f64,
    /// Roelands pressure-viscosity index z (Table 2: 0.71).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roelands_z: Option<f64>,
    /// Pressure-viscosity coefficient alpha, 1/Pa.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_viscosity_coeff: Option<f64>,
    /// Roelands reference pressure p0, Pa. Default 1.96e8.
    #[serde(default = "default_roelands_p0")]
    pub roelands_p0: f64,
    /// Inlet density rho0, kg/m^3.
    pub density: f64,
    /// Dowson–Higginson C1, Pa. Default 5.9e8.
    #[serde(default = "default_density_c1")]
    pub density_c1: f64,
    /// Dowson–Higginson C2 (limit of rho/rho0 at high pressure). Default 1.34.
    #[serde(default = "default_density_c2")]
    pub density_c2: f64,
    /// Ree–Eyring reference shear stress tau0, Pa. Default 18.2e6 (Table 2).
    #[serde(default = "default_eyring_stress")]
    pub eyring_stress: f64,
    /// Inlet (bulk) temperature T0 at which `viscosity` holds, K. Default 313.15 (40 °C; the
    /// paper does not state it).
    #[serde(default = "default_temperature")]
    pub temperature: f64,
    /// Temperature-viscosity coefficient beta, 1/K.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature_viscosity_coeff: Option<f64>,
    /// Roelands temperature-viscosity index S0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roelands_s0: Option<f64>,
    /// Thermal conductivity, W/(m K). Default 0.14 (mineral oil).
    #[serde(default = "default_oil_conductivity")]
    pub thermal_conductivity: f64,
    /// Specific heat capacity, J/(kg K). Default 2000 (mineral oil).
    #[serde(default = "default_oil_specific_heat")]
    pub specific_heat: f64,
    /// Optional limiting shear stress proportional to pressure: tau_L = Lambda p. Off if absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limiting_shear_coeff: Option<f64>,
    /// Optional constant limiting shear stress, Pa. Off if absent. Not together with
    /// `limiting_shear_coeff`: both at once is an input error (the smaller of the two is not
    /// implemented).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limiting_shear_stress: Option<f64>,
    /// Maximum contact temperature at which scuffing is assumed, K. Default 423.15 (150 °C; an
    /// assumption: mineral gear oils scuff at contact temperatures of roughly 400–500 K).
    #[serde(default = "default_scuffing_temperature")]
    pub scuffing_temperature: f64,
    /// Boundary friction coefficient mu_b of asperity contact. Default 0.1 (the paper).
    #[serde(default = "default_boundary_friction")]
    pub boundary_friction: f64,
}

/// The default temperature-viscosity coefficient when neither `temperature_viscosity_coeff` nor
/// `roelands_s0` is given, 1/K (typical of mineral oils; not in the paper).
pub const DEFAULT_TEMPERATURE_VISCOSITY_COEFF: f64 = 0.042;

impl LubricantSection {
    /// ln(eta0) + 9.67, the Roelands exponent scale (eta0 in Pa s).
    pub fn roelands_scale(&self) -> f64 {
        self.viscosity.ln() + 9.67
    }

    /// Roelands pressure index z: as given, else alpha p0/(ln eta0 + 9.67).
    pub fn roelands_z(&self) -> f64 {
        match (self.roelands_z, self.pressure_viscosity_coeff) {
            (Some(z), _) => z,
            (None, Some(a)) => a * self.roelands_p0 / self.roelands_scale(),
            (None, None) => f64::NAN,
        }
    }

    /// Pressure-viscosity coefficient alpha, 1/Pa: as given, else z (ln eta0 + 9.67)/p0.
    pub fn pressure_viscosity_coeff(&self) -> f64 {
        match (self.pressure_viscosity_coeff, self.roelands_z) {
            (Some(a), _) => a,
            (None, Some(z)) => z * self.roelands_scale() / self.roelands_p0,
            (None, None) => f64::NAN,
        }
    }

    /// Roelands temperature index S0: as given, else beta (T0 - 138)/(ln eta0 + 9.67).
    pub fn roelands_s0(&self) -> f64 {
        match self.roelands_s0 {
            Some(s) => s,
            None => {
                self.temperature_viscosity_coeff() * (self.temperature - 138.0)
                    / self.roelands_scale()
            }
        }
    }

    /// Temperature-viscosity coefficient beta, 1/K: as given, else from S0, else
    /// [`DEFAULT_TEMPERATURE_VISCOSITY_COEFF`].
    pub fn temperature_viscosity_coeff(&self) -> f64 {
        match (self.temperature_viscosity_coeff, self.roelands_s0) {
            (Some(b), _) => b,
            (None, Some(s)) => s * self.roelands_scale() / (self.temperature - 138.0),
            (None, None) => DEFAULT_TEMPERATURE_VISCOSITY_COEFF,
        }
    }
}

/// TEHL model fidelity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    /// x only; the texture is a profile across the face (the paper's Cases 1–3).
    #[default]
    Line,
    /// x and y, periodic in y over `strip_periods` texture wavelengths (2-D patterns).
    Strip,
}

/// `[solver]`: numerical settings. Every key has a default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSection {
    /// TEHL fidelity. Default `"line"`.
    pub model: Model,
    /// Grid points along x (rolling direction) over the domain. Absent: chosen from the
    /// texture for the line model (48 nodes per shortest feature at the largest Hertz width,
    /// at least 256; `Problem::line_grid`) and the strip model (11 per feature, at least
    /// 256; `Problem::strip_grid`), 256 for a smooth contact.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nx: Option<usize>,
    /// Grid points along y for the strip model (the line model uses 1). Absent: chosen from
    /// the texture (8 rows per shortest feature across the strip, at least 32;
    /// `Problem::strip_grid`), 32 for a smooth strip.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ny: Option<usize>,
    /// Domain start upstream of the contact centre, in Hertz half-widths. Default 4.
    pub domain_inlet: f64,
    /// Domain end downstream of the contact centre, in Hertz half-widths. Default 2.
    pub domain_outlet: f64,
    /// Strip model: texture wavelengths across the periodic y width. Default 4.
    pub strip_periods: usize,
    /// Newton tolerance of every EHL solve on the dimensionless pressure update p / p_H
    /// (max over the nodes). Absent: the solver's own, 1e-9 for the line model and 1e-8 for
    /// the strip and point models (whose Newton stops on an error estimate).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pressure_tolerance: Option<f64>,
    /// Deprecated and ignored: the load balance is one equation of the Newton system of
    /// every EHL solver, met to the pressure tolerance. Still accepted so that older problem
    /// files load; a warning says it has no effect.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load_tolerance: Option<f64>,
    /// Newton iteration limit per grid level of every EHL solve. Absent: 80 for the line
    /// model, 60 for the strip and point models (`cimt ehl --max-iterations` overrides it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ehl_max_iterations: Option<usize>,
    /// Coupling loop tolerance: sum |F^k - F^(k-1)| / sum F^k over a mesh period
    /// (docs/model.md §13). Default 1e-5.
    pub coupling_tolerance: f64,
    /// Coupling loop iteration limit. Default 30.
    pub max_iterations: usize,
    /// Relative load change below which a coupling pass keeps a position's last converged
    /// solve instead of solving it again (docs/model.md §13; 0: solve every position in
    /// every pass). Default 1e-3.
    pub reuse_load_change: f64,
    /// Runge–Kutta (RK4) steps per mesh period of the dynamics, also the output samples per
    /// period. Default 4000 (keeps the RK4 energy error of the paper case, whose fastest mode
    /// is 6.2 kHz at a 450 Hz mesh frequency, below 1e-8 per period; 2000 gives about 1e-7).
    pub steps_per_mesh_period: usize,
    /// Maximum mesh periods integrated while waiting for the periodic steady state; a run that
    /// is not periodic by then is reported as not converged. Default 400.
    pub mesh_periods: usize,
    /// Minimum mesh periods integrated (start-up transient) before the periodicity test counts
    /// (must be < `mesh_periods`). Default 3.
    pub transient_periods: usize,
    /// Mesh positions per mesh period handed to the TEHL solver. Default 24.
    pub ehl_positions: usize,
    /// Mesh damping ratio zeta (c = 2 zeta sqrt(k m_e), stiffness-proportional per pair).
    /// Absent: 0.05 (the paper's Eq. 11 needs an approach velocity that it does not give).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh_damping_ratio: Option<f64>,
    /// Thermal model off (the flash temperature is not fed back). Default false.
    pub isothermal: bool,
    /// Ree–Eyring shear thinning off (Newtonian film shear). Default false.
    pub newtonian: bool,
    /// Cavitation model of the strip and point models: `"reynolds"` (`p >= 0`) or
    /// `"mass-conserving"` (JFO: a film fraction carries the ruptured film, so deep textures
    /// that rupture and refill the film inside the contact conserve oil). Absent: chosen by
    /// [`SolverSection::cavitation_for`] (mass-conserving for a texture that varies across
    /// the face, else Reynolds). The line model has the Reynolds condition only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cavitation: Option<Cavitation>,
    /// Time scheme of the line model's moving-texture window (`cimt ehl --transient`):
    /// `"characteristic"` (default: Couette and squeeze along the characteristic, after a
    /// warm-up of one domain transit at the slower surface speed, the window doubled until its
    /// means settle to 0.5 %) or `"implicit_euler"` (the first round's window, kept for
    /// comparison: implicit Euler from the steady start, one window, no warm-up; the strip and
    /// point windows still use it).
    pub time_scheme: TimeScheme,
    /// How the flanks' textures move in the coupled loop (`cimt simulate`, sweeps, DOE, the
    /// optimizer): `"stationary"` (default: both flanks' textures superposed into one
    /// composite fixed at the contact, an approximation) or `"moving"` (each flank's texture
    /// moves with its own surface speed; every position is a time window whose means feed the
    /// dynamics; line model only).
    pub texture_motion: TextureMotion,
}

impl SolverSection {
    /// The cavitation model of an area (strip or point) solve of a contact with `texture`,
    /// `textured` false when the texture is off (`--smooth`): `[solver] cavitation` when
    /// given; otherwise mass-conserving (JFO, with the limited Couette term) for a texture
    /// that varies across the face ([`TextureSpec::varies_across_face`]: dimples and the other
    /// two-dimensional patterns rupture and refill the film around each feature, the case
    /// validated on Mourier's dimples), and the Reynolds condition for a smooth contact or a
    /// profile texture (which keeps a strip of a profile the line model's solution).
    pub fn cavitation_for(&self, texture: &TextureSpec, textured: bool) -> Cavitation {
        self.cavitation.unwrap_or({
            if textured && texture.varies_across_face() {
                Cavitation::MassConserving
            } else {
                Cavitation::Reynolds
            }
        })
    }
}

/// How the flanks' textures move in the coupled loop (`[solver] texture_motion`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum TextureMotion {
    /// One composite of both flanks' textures, fixed at the contact (the first round).
    #[default]
    Stationary,
    /// Each flank's texture moves with its own surface speed (a time window per position).
    Moving,
}

impl TextureMotion {
    /// `"stationary"` or `"moving"`, as in problem files and JSON.
    pub fn name(self) -> &'static str {
        match self {
            TextureMotion::Stationary => "stationary",
            TextureMotion::Moving => "moving",
        }
    }
}

impl Default for SolverSection {
    fn default() -> Self {
        SolverSection {
            model: Model::Line,
            nx: None,
            ny: None,
            domain_inlet: 4.0,
            domain_outlet: 2.0,
            strip_periods: 4,
            pressure_tolerance: None,
            load_tolerance: None,
            ehl_max_iterations: None,
            coupling_tolerance: 1e-5,
            max_iterations: 30,
            reuse_load_change: 1e-3,
            steps_per_mesh_period: 4000,
            mesh_periods: 400,
            transient_periods: 3,
            ehl_positions: 24,
            mesh_damping_ratio: None,
            isothermal: false,
            newtonian: false,
            cavitation: None,
            time_scheme: TimeScheme::Characteristic,
            texture_motion: TextureMotion::Stationary,
        }
    }
}

/// Kind of an explicit contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactKind {
    /// Two cylinders (per unit face width): `load` is N/m.
    Line,
    /// A sphere on a flat (circular contact): `load` is N.
    Point,
}

/// `[contact]`: an explicit single contact for `cimt ehl` instead of a gear mesh position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSection {
    /// Line or point contact.
    pub kind: ContactKind,
    /// Reduced radius of curvature R (point: the ball radius on a flat), m.
    pub radius: f64,
    /// Normal load: N for a point contact, N/m for a line contact.
    pub load: f64,
    /// Entrainment (mean) speed u_e = (u1 + u2)/2, m/s.
    pub entrainment_speed: f64,
    /// Slide-to-roll ratio S = (u1 - u2)/(u1 + u2), so u1 = u_e (1 + S), u2 = u_e (1 - S)
    /// (body 1 = "pinion" for `texture.flanks`). Default 0 (pure rolling).
    #[serde(default)]
    pub slide_roll_ratio: f64,
    /// Combined plane-strain modulus E', Pa. Optional: absent, it follows from `[material]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reduced_modulus: Option<f64>,
}

impl ContactSection {
    /// Surface speeds `[u1, u2]`, m/s.
    pub fn surface_speeds(&self) -> [f64; 2] {
        [
            self.entrainment_speed * (1.0 + self.slide_roll_ratio),
            self.entrainment_speed * (1.0 - self.slide_roll_ratio),
        ]
    }
}

fn default_pressure_angle_deg() -> f64 {
    20.0
}
fn one() -> f64 {
    1.0
}
fn default_clearance_coeff() -> f64 {
    0.25
}
fn default_steel_density() -> PerGear<f64> {
    PerGear::Both(7850.0)
}
fn default_steel_conductivity() -> PerGear<f64> {
    PerGear::Both(46.0)
}
fn default_steel_specific_heat() -> PerGear<f64> {
    PerGear::Both(470.0)
}
fn default_transmission_error() -> f64 {
    1.0e-6
}
fn default_roelands_p0() -> f64 {
    1.96e8
}
fn default_density_c1() -> f64 {
    5.9e8
}
fn default_density_c2() -> f64 {
    1.34
}
fn default_eyring_stress() -> f64 {
    18.2e6
}
fn default_temperature() -> f64 {
    313.15
}
fn default_oil_conductivity() -> f64 {
    0.14
}
fn default_oil_specific_heat() -> f64 {
    2000.0
}
fn default_scuffing_temperature() -> f64 {
    423.15
}
fn default_boundary_friction() -> f64 {
    0.1
}
