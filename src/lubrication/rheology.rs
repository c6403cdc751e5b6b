//! Lubricant rheology: Roelands viscosity, Dowson–Higginson density, Ree–Eyring shear thinning
//! with an optional limiting shear stress.
//!
//! * Roelands (1966), in the form with the universal constants `-9.67` (ln Pa s) and
//!   `p0 = 1.96e8 Pa`, and a temperature index `S0` (Roelands' temperature–viscosity law
//!   referred to 138 K):
//!   `eta(p, T) = eta0 exp{ (ln eta0 + 9.67) [ -1 + (1 + p/p0)^z ((T - 138)/(T0 - 138))^(-S0) ] }`.
//!   The pressure–viscosity coefficient at ambient pressure is `alpha = z (ln eta0 + 9.67) / p0`
//!   (the paper's Table 2 gives `z = 0.71`, `eta0 = 0.1 Pa s`, hence `alpha ≈ 2.67e-8 1/Pa`).
//! * Dowson & Higginson (1966) density with a linear thermal expansion:
//!   `rho(p, T) = rho0 (A + B p)/(A + p) (1 - beta (T - T0))`, `A = 5.9e8 Pa`, `B = 1.34`.
//! * Ree–Eyring (paper Eq. 15): `1/eta# = tau0/(eta tau_e) sinh(tau_e/tau0)`. For the film shear
//!   stress the Couette form is used: `eta u_s / h = tau0 sinh(tau_e/tau0)`, i.e.
//!   `tau_e = tau0 asinh(eta u_s/(tau0 h))`, hence `eta# = tau_e h / u_s`
//!   (→ `eta` as `tau0 → ∞`). An optional limiting shear stress caps `tau_e`.

use serde::{Deserialize, Serialize};

use crate::error::{CimtError, Result};

/// Roelands' universal constant `ln(eta_inf / 1 Pa s) = -9.67`, so the bracket factor is
/// `ln eta0 + 9.67` with `eta0` in Pa s.
pub const ROELANDS_LN_ETA_INF: f64 = 9.67;
/// Roelands' reference temperature of the temperature–viscosity law, K.
pub const ROELANDS_T_INF: f64 = 138.0;

/// Limiting shear stress model applied on top of Ree–Eyring.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum LimitingShear {
    /// Pure Ree–Eyring, no ceiling (the paper's model).
    #[default]
    None,
    /// `tau_L = lambda p` (lambda dimensionless, of order 0.05–0.1).
    Proportional {
        /// Limiting shear stress–pressure coefficient Lambda, dimensionless.
        lambda: f64,
    },
    /// A constant limiting shear stress `tau_L`, Pa.
    Constant {
        /// Limiting shear stress, Pa.
        tau_l: f64,
    },
}

/// The properties of a lubricant (and the boundary friction of the surfaces it separates).
///
/// Defaults: the paper's Table 2 (`eta0`, `z`, `rho0`, `tau0`) plus textbook values for a
/// mineral gear oil where the paper is silent (`S0`, `T0`, expansion, conductivity, heat capacity).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Lubricant {
    /// Viscosity at ambient pressure and the reference temperature `t0`, Pa s (Table 2: 0.10).
    pub eta0: f64,
    /// Roelands pressure index z, dimensionless (Table 2: 0.71).
    pub roelands_z: f64,
    /// Roelands temperature index S0, dimensionless (mineral oil: about 1.1; paper silent).
    pub roelands_s0: f64,
    /// Roelands pressure constant p0, Pa (1.96e8).
    pub roelands_p0: f64,
    /// Reference (inlet) temperature at which `eta0` and `rho0` hold, K (default 313.15 = 40 °C).
    pub t0: f64,
    /// Density at ambient pressure and `t0`, kg/m^3 (Table 2: 886).
    pub rho0: f64,
    /// Dowson–Higginson constant A, Pa (5.9e8).
    pub dh_a: f64,
    /// Dowson–Higginson constant B, dimensionless (1.34: the density ratio as p → ∞).
    pub dh_b: f64,
    /// Volumetric thermal expansion coefficient beta, 1/K (default 6.5e-4).
    pub thermal_expansion: f64,
    /// Ree–Eyring reference shear stress tau0, Pa (Table 2: 18.2 MPa).
    pub tau0: f64,
    /// Optional limiting shear stress (default: none, pure Ree–Eyring).
    pub limiting_shear: LimitingShear,
    /// Boundary friction coefficient of asperity contact mu_b, dimensionless (paper: 0.1).
    pub mu_boundary: f64,
    /// Thermal conductivity of the oil, W/(m K) (default 0.14).
    pub conductivity: f64,
    /// Specific heat of the oil, J/(kg K) (default 2000).
    pub specific_heat: f64,
}

impl Default for Lubricant {
    fn default() -> Self {
        Lubricant {
            eta0: 0.10,
            roelands_z: 0.71,
            roelands_s0: 1.1,
            roelands_p0: 1.96e8,
            t0: 313.15,
            rho0: 886.0,
            dh_a: 5.9e8,
            dh_b: 1.34,
            thermal_expansion: 6.5e-4,
            tau0: 18.2e6,
            limiting_shear: LimitingShear::None,
            mu_boundary: 0.1,
            conductivity: 0.14,
            specific_heat: 2000.0,
        }
    }
}

fn positive(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(CimtError::invalid(field, v, "must be finite and > 0"))
    }
}

impl Lubricant {
    /// A lubricant with the given ambient viscosity (Pa s) and pressure–viscosity coefficient
    /// alpha (1/Pa); the Roelands index is set to `z = alpha p0 / (ln eta0 + 9.67)` so both
    /// agree at ambient pressure. Other properties are the defaults.
    pub fn with_alpha(eta0: f64, alpha: f64) -> Result<Self> {
        positive("lubricant.eta0", eta0)?;
        positive("lubricant.alpha", alpha)?;
        let base = Lubricant::default();
        let k = eta0.ln() + ROELANDS_LN_ETA_INF;
        if k <= 0.0 {
            return Err(CimtError::invalid(
                "lubricant.eta0",
                eta0,
                "must exceed exp(-9.67) Pa s for the Roelands law",
            ));
        }
        let l = Lubricant {
            eta0,
            roelands_z: alpha * base.roelands_p0 / k,
            ..base
        };
        l.validate()?;
        Ok(l)
    }

    /// Checks every field; names the offending one.
    pub fn validate(&self) -> Result<()> {
        positive("lubricant.eta0", self.eta0)?;
        if self.eta0.ln() + ROELANDS_LN_ETA_INF <= 0.0 {
            return Err(CimtError::invalid(
                "lubricant.eta0",
                self.eta0,
                "must exceed exp(-9.67) Pa s for the Roelands law",
            ));
        }
        positive("lubricant.roelands_z", self.roelands_z)?;
        if !(self.roelands_s0.is_finite() && self.roelands_s0 >= 0.0) {
            return Err(CimtError::invalid(
                "lubricant.roelands_s0",
                self.roelands_s0,
                "must be >= 0",
            ));
        }
        positive("lubricant.roelands_p0", self.roelands_p0)?;
        if !(self.t0.is_finite() && self.t0 > ROELANDS_T_INF) {
            return Err(CimtError::invalid(
                "lubricant.t0",
                self.t0,
                "must be > 138 K",
            ));
        }
        positive("lubricant.rho0", self.rho0)?;
        positive("lubricant.dh_a", self.dh_a)?;
        positive("lubricant.dh_b", self.dh_b)?;
        if !(self.thermal_expansion.is_finite() && self.thermal_expansion >= 0.0) {
            return Err(CimtError::invalid(
                "lubricant.thermal_expansion",
                self.thermal_expansion,
                "must be >= 0 1/K",
            ));
        }
        positive("lubricant.tau0", self.tau0)?;
        match self.limiting_shear {
            LimitingShear::None => {}
            LimitingShear::Proportional { lambda } => {
                positive("lubricant.limiting_shear.lambda", lambda)?
            }
            LimitingShear::Constant { tau_l } => positive("lubricant.limiting_shear.tau_l", tau_l)?,
        }
        if !(self.mu_boundary.is_finite() && self.mu_boundary >= 0.0) {
            return Err(CimtError::invalid(
                "lubricant.mu_boundary",
                self.mu_boundary,
                "must be >= 0",
            ));
        }
        positive("lubricant.conductivity", self.conductivity)?;
        positive("lubricant.specific_heat", self.specific_heat)?;
        Ok(())
    }

    /// The ambient-pressure pressure–viscosity coefficient implied by Roelands, 1/Pa:
    /// `alpha = z (ln eta0 + 9.67) / p0`.
    pub fn alpha(&self) -> f64 {
        self.roelands_z * (self.eta0.ln() + ROELANDS_LN_ETA_INF) / self.roelands_p0
    }

    fn temperature_factor(&self, t: f64) -> f64 {
        if t == self.t0 {
            // The base is exactly 1: the power's value, without its cost (isothermal solves).
            return 1.0;
        }
        ((t - ROELANDS_T_INF) / (self.t0 - ROELANDS_T_INF)).powf(-self.roelands_s0)
    }

    /// The temperature-dependent factors of the viscosity and density laws at temperature
    /// `t` (K), for evaluations at many pressures and one temperature (a node of a solve).
    pub fn at_temperature(&self, t: f64) -> TemperatureFactors {
        TemperatureFactors {
            roelands_k: self.eta0.ln() + ROELANDS_LN_ETA_INF,
            roelands_ft: self.temperature_factor(t),
            expansion: 1.0 - self.thermal_expansion * (t - self.t0),
        }
    }

    /// Roelands exponent `(ln eta0 + 9.67)[-1 + (1 + p/p0)^z f(T)]` and its p-derivative (1/Pa).
    fn roelands_exponent(&self, p: f64, f: TemperatureFactors) -> (f64, f64) {
        let p = p.max(0.0);
        let k = f.roelands_k;
        let ft = f.roelands_ft;
        let base = 1.0 + p / self.roelands_p0;
        let pz = base.powf(self.roelands_z);
        let e = k * (-1.0 + pz * ft);
        let de = k * ft * self.roelands_z * pz / base / self.roelands_p0;
        (e, de)
    }

    /// Low-shear (Newtonian) viscosity by Roelands, Pa s, at pressure `p` (Pa, negative values
    /// are taken as 0) and temperature `t` (K).
    pub fn viscosity(&self, p: f64, t: f64) -> f64 {
        self.viscosity_in(p, self.at_temperature(t))
    }

    /// [`Lubricant::viscosity`] (Pa s) at pressure `p` (Pa) and the temperature of `f`.
    pub fn viscosity_in(&self, p: f64, f: TemperatureFactors) -> f64 {
        self.eta0 * self.roelands_exponent(p, f).0.exp()
    }

    /// [`Lubricant::viscosity`] (Pa s) and [`Lubricant::dln_viscosity_dp`] (1/Pa) at (p, t)
    /// from one evaluation of the Roelands exponent.
    pub fn viscosity_and_dln_dp(&self, p: f64, t: f64) -> (f64, f64) {
        self.viscosity_and_dln_dp_in(p, self.at_temperature(t))
    }

    /// [`Lubricant::viscosity_and_dln_dp`] at pressure `p` (Pa) and the temperature of `f`.
    pub fn viscosity_and_dln_dp_in(&self, p: f64, f: TemperatureFactors) -> (f64, f64) {
        let (e, de) = self.roelands_exponent(p, f);
        (self.eta0 * e.exp(), if p < 0.0 { 0.0 } else { de })
    }

    /// `d ln(eta)/dp` at (p, t), 1/Pa (zero for p < 0 where the viscosity is held constant).
    pub fn dln_viscosity_dp(&self, p: f64, t: f64) -> f64 {
        if p < 0.0 {
            0.0
        } else {
            self.roelands_exponent(p, self.at_temperature(t)).1
        }
    }

    /// Dowson–Higginson density, kg/m^3, at pressure `p` (Pa, negative taken as 0) and
    /// temperature `t` (K).
    pub fn density(&self, p: f64, t: f64) -> f64 {
        self.density_in(p, self.at_temperature(t))
    }

    /// [`Lubricant::density`] (kg/m^3) at pressure `p` (Pa) and the temperature of `f`.
    pub fn density_in(&self, p: f64, f: TemperatureFactors) -> f64 {
        let p = p.max(0.0);
        self.rho0 * (self.dh_a + self.dh_b * p) / (self.dh_a + p) * f.expansion
    }

    /// `d rho/dp`, kg/(m^3 Pa).
    pub fn ddensity_dp(&self, p: f64, t: f64) -> f64 {
        self.ddensity_dp_in(p, self.at_temperature(t))
    }

    /// [`Lubricant::ddensity_dp`] (kg/(m^3 Pa)) at pressure `p` (Pa) and the temperature of
    /// `f`.
    pub fn ddensity_dp_in(&self, p: f64, f: TemperatureFactors) -> f64 {
        if p < 0.0 {
            return 0.0;
        }
        let a = self.dh_a;
        self.rho0 * a * (self.dh_b - 1.0) / (a + p).powi(2) * f.expansion
    }

    /// The limiting shear stress at pressure `p`, Pa (`f64::INFINITY` when none is set).
    pub fn limiting_shear_stress(&self, p: f64) -> f64 {
        match self.limiting_shear {
            LimitingShear::None => f64::INFINITY,
            LimitingShear::Proportional { lambda } => lambda * p.max(0.0),
            LimitingShear::Constant { tau_l } => tau_l,
        }
    }

    /// Magnitude of the Couette (mid-film) shear stress, Pa, for low-shear viscosity `eta`
    /// (Pa s), sliding speed `u_s` (m/s) and film thickness `h` (m), by Ree–Eyring
    /// `tau = tau0 asinh(eta |u_s| / (tau0 h))`, capped by the limiting shear stress at `p` (Pa).
    /// Returns 0 for `u_s = 0`; for `h <= 0` returns the cap (infinite without one).
    pub fn shear_stress(&self, eta: f64, u_s: f64, h: f64, p: f64) -> f64 {
        if u_s == 0.0 {
            return 0.0;
        }
        let cap = self.limiting_shear_stress(p);
        if h <= 0.0 {
            return cap;
        }
        let g = eta * u_s.abs() / (self.tau0 * h);
        (self.tau0 * asinh(g)).min(cap)
    }

    /// Logarithmic slopes of the uncapped Ree–Eyring effective viscosity
    /// `eta# = eta asinh(g)/g`, `g = eta |u_s|/(tau0 h)`: `(d ln eta#/d ln eta,
    /// d ln eta#/d ln h)`, dimensionless, both from `psi = d ln(asinh(g)/g)/d ln g =
    /// g/(sqrt(1 + g^2) asinh g) - 1` as `(1 + psi, -psi)`. `(1, 0)` for `u_s = 0` or `h <= 0`
    /// (Newtonian). The analytic form of what the EHL Jacobians differenced before (three
    /// extra Roelands and four Ree–Eyring evaluations per node).
    pub fn effective_viscosity_log_slopes(&self, eta: f64, u_s: f64, h: f64) -> (f64, f64) {
        if u_s == 0.0 || h <= 0.0 {
            return (1.0, 0.0);
        }
        let g = eta * u_s.abs() / (self.tau0 * h);
        let psi = if g < 1e-4 {
            // Series: asinh(g)/g = 1 - g^2/6 + 3 g^4/40.
            -g * g / 3.0
        } else {
            g / ((1.0 + g * g).sqrt() * asinh(g)) - 1.0
        };
        (1.0 + psi, -psi)
    }

    /// The Ree–Eyring flow viscosity without a limiting shear stress and its log-slopes in
    /// one evaluation: `(eta#, d ln eta#/d ln eta, d ln eta#/d ln h)` for low-shear viscosity
    /// `eta` (Pa s), sliding speed `u_s` (m/s) and film `h` (m): the values of
    /// [`Lubricant::effective_viscosity`] (with no cap) and
    /// [`Lubricant::effective_viscosity_log_slopes`], bit for bit, from one `asinh` and one
    /// square root instead of two each (the Reynolds coefficient of every node in every
    /// residual evaluation needs both).
    pub fn uncapped_viscosity_and_log_slopes(&self, eta: f64, u_s: f64, h: f64) -> (f64, f64, f64) {
        if u_s == 0.0 || h <= 0.0 {
            return (eta, 1.0, 0.0);
        }
        let g = eta * u_s.abs() / (self.tau0 * h);
        if g < 1e-4 {
            let psi = -g * g / 3.0;
            return (eta * (1.0 - g * g / 6.0), 1.0 + psi, -psi);
        }
        let root = (1.0 + g * g).sqrt();
        let a = if g > 1e150 {
            g.asinh()
        } else {
            (g + g * g / (1.0 + root)).ln_1p()
        };
        let psi = g / (root * a) - 1.0;
        (eta * (a / g), 1.0 + psi, -psi)
    }

    /// Ree–Eyring effective viscosity eta# (paper Eq. 15), Pa s: `eta# = tau_e h / |u_s|` with
    /// `tau_e` from [`Lubricant::shear_stress`]; equals `eta` when `u_s = 0` or `h <= 0`.
    pub fn effective_viscosity(&self, eta: f64, u_s: f64, h: f64, p: f64) -> f64 {
        if u_s == 0.0 || h <= 0.0 {
            return eta;
        }
        let g = eta * u_s.abs() / (self.tau0 * h);
        let phi = if g < 1e-4 {
            1.0 - g * g / 6.0
        } else {
            asinh(g) / g
        };
        let cap = self.limiting_shear_stress(p);
        if self.tau0 * g * phi > cap {
            cap * h / u_s.abs()
        } else {
            eta * phi
        }
    }
}

/// The temperature-dependent factors of [`Lubricant`]'s laws at one temperature, from
/// [`Lubricant::at_temperature`]: a solve evaluates its nodes at many pressures and one
/// temperature field, so these are computed once per node and solve instead of once per
/// evaluation (the same values, so the same results bit for bit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TemperatureFactors {
    /// `ln eta0 + 9.67`, the Roelands prefactor (dimensionless).
    roelands_k: f64,
    /// Roelands temperature factor `((T - 138) / (T0 - 138))^-S0` (dimensionless).
    roelands_ft: f64,
    /// Thermal-expansion factor of the density `1 - beta (T - T0)` (dimensionless).
    expansion: f64,
}

/// `asinh(x)` for `x >= 0` as `ln_1p(x + x^2/(1 + sqrt(1 + x^2)))`: as accurate as
/// `f64::asinh` (which costs a `hypot` more, about a tenth of a gear simulation's time) for
/// every non-negative `x` below 1e150.
fn asinh(x: f64) -> f64 {
    if x > 1e150 {
        return x.asinh();
    }
    (x + x * x / (1.0 + (1.0 + x * x).sqrt())).ln_1p()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn asinh_matches_the_standard_library() {
        for k in -300..=300 {
            let x = 10f64.powf(k as f64 / 2.0);
            let (a, b) = (asinh(x), x.asinh());
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON * b,
                "x {x:e}: {a:e} vs {b:e}"
            );
        }
        assert_eq!(asinh(0.0), 0.0);
    }

    /// The one-asinh evaluation of the viscosity and its log-slopes equals the separate
    /// `effective_viscosity` and `effective_viscosity_log_slopes` bit for bit, for g from
    /// 1e-10 to 1e165, and is Newtonian without sliding or film.
    #[test]
    fn one_evaluation_equals_the_two_bit_for_bit() {
        let l = Lubricant {
            limiting_shear: LimitingShear::None,
            ..Lubricant::default()
        };
        let (u, h) = (0.7, 2e-7);
        for k in -20..=330 {
            // g from 1e-10 to 1e165, through the series and the large-argument branches.
            let eta = 10f64.powf(k as f64 / 2.0) * l.tau0 * h / u;
            let (e, se, sh) = l.uncapped_viscosity_and_log_slopes(eta, u, h);
            assert_eq!(e, l.effective_viscosity(eta, u, h, 1e9), "k {k}");
            assert_eq!(
                (se, sh),
                l.effective_viscosity_log_slopes(eta, u, h),
                "k {k}"
            );
        }
        assert_eq!(
            l.uncapped_viscosity_and_log_slopes(0.3, 0.0, h),
            (0.3, 1.0, 0.0)
        );
        assert_eq!(
            l.uncapped_viscosity_and_log_slopes(0.3, u, 0.0),
            (0.3, 1.0, 0.0)
        );
    }

    /// The analytic log-slopes against central differences of `effective_viscosity` in
    /// ln eta and ln h, across the Newtonian, transition and shear-thinning ranges of g.
    #[test]
    fn effective_viscosity_log_slopes_match_differences() {
        let l = Lubricant {
            limiting_shear: LimitingShear::None,
            ..Lubricant::default()
        };
        let (u, h) = (0.5, 1e-7);
        for k in -8..=8 {
            // g = eta u / (tau0 h) = 10^(k/2).
            let eta = 10f64.powf(k as f64 / 2.0) * l.tau0 * h / u;
            let (se, sh) = l.effective_viscosity_log_slopes(eta, u, h);
            let d = 1e-5;
            let f = |eta: f64, h: f64| l.effective_viscosity(eta, u, h, 1e9).ln();
            let fe =
                (f(eta * (1.0 + d), h) - f(eta * (1.0 - d), h)) / ((1.0 + d).ln() - (1.0 - d).ln());
            let fh =
                (f(eta, h * (1.0 + d)) - f(eta, h * (1.0 - d))) / ((1.0 + d).ln() - (1.0 - d).ln());
            assert!(
                (se - fe).abs() < 1e-6,
                "g 1e{}: {se} vs {fe}",
                k as f64 / 2.0
            );
            assert!(
                (sh - fh).abs() < 1e-6,
                "g 1e{}: {sh} vs {fh}",
                k as f64 / 2.0
            );
        }
        assert_eq!(l.effective_viscosity_log_slopes(1.0, 0.0, h), (1.0, 0.0));
    }

    #[test]
    fn viscosity_at_ambient_is_eta0() {
        let l = Lubricant::default();
        assert!((l.viscosity(0.0, l.t0) - l.eta0).abs() < 1e-15);
        assert!((l.density(0.0, l.t0) - l.rho0).abs() < 1e-12);
    }

    #[test]
    fn viscosity_is_monotone_in_pressure_and_alpha_matches_slope() {
        let l = Lubricant::default();
        let mut prev = 0.0;
        for k in 0..50 {
            let p = k as f64 * 4e7;
            let e = l.viscosity(p, l.t0);
            assert!(e > prev, "not monotone at p = {p}");
            prev = e;
        }
        // Initial slope d ln(eta)/dp = alpha.
        let dp = 1e3;
        let slope = (l.viscosity(dp, l.t0) / l.eta0).ln() / dp;
        assert!((slope / l.alpha() - 1.0).abs() < 1e-4);
        // Paper Table 2: alpha ≈ 2.67e-8 1/Pa.
        assert!(
            (l.alpha() - 2.669e-8).abs() < 0.005e-8,
            "alpha {}",
            l.alpha()
        );
        // Analytic derivative against a central difference.
        let p = 5e8;
        let h = 1e3;
        let fd = ((l.viscosity(p + h, l.t0)).ln() - (l.viscosity(p - h, l.t0)).ln()) / (2.0 * h);
        assert!((l.dln_viscosity_dp(p, l.t0) / fd - 1.0).abs() < 1e-6);
    }

    #[test]
    fn viscosity_falls_with_temperature() {
        let l = Lubricant::default();
        assert!(l.viscosity(1e8, l.t0 + 20.0) < l.viscosity(1e8, l.t0));
    }

    #[test]
    fn density_limits_and_derivative() {
        let l = Lubricant::default();
        let big = l.density(1e15, l.t0) / l.rho0;
        assert!((big - 1.34).abs() < 1e-5);
        let p = 4e8;
        let fd = (l.density(p + 1e3, l.t0) - l.density(p - 1e3, l.t0)) / 2e3;
        assert!((l.ddensity_dp(p, l.t0) / fd - 1.0).abs() < 1e-6);
    }

    #[test]
    fn eyring_tends_to_newtonian_and_thins() {
        let mut l = Lubricant::default();
        let (eta, us, h) = (1e5, 1.0, 1e-6);
        // Strong shear: eta# well below eta.
        let e1 = l.effective_viscosity(eta, us, h, 5e8);
        assert!(e1 < 0.01 * eta);
        // tau = tau0 asinh(eta u / (tau0 h)).
        let tau = l.shear_stress(eta, us, h, 5e8);
        assert!((tau - l.tau0 * (eta * us / (l.tau0 * h)).asinh()).abs() < 1e-6);
        // tau0 -> infinity: Newtonian.
        l.tau0 = 1e30;
        let e2 = l.effective_viscosity(eta, us, h, 5e8);
        assert!((e2 / eta - 1.0).abs() < 1e-9, "{e2}");
        // Limiting shear caps.
        let l2 = Lubricant {
            limiting_shear: LimitingShear::Proportional { lambda: 0.05 },
            ..Lubricant::default()
        };
        assert!((l2.shear_stress(1e6, 1.0, 1e-6, 1e9) - 5e7).abs() < 1e-6);
    }

    #[test]
    fn bad_input_names_field() {
        let l = Lubricant {
            t0: 100.0,
            ..Lubricant::default()
        };
        let e = l.validate().unwrap_err().to_string();
        assert!(e.contains("lubricant.t0"), "{e}");
        assert!(Lubricant::with_alpha(0.1, -1.0).is_err());
        let l = Lubricant::with_alpha(0.1, 2e-8).unwrap();
        assert!((l.alpha() - 2e-8).abs() < 1e-20);
    }
}
