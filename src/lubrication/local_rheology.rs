//! The per-node local rheology of the Reynolds models, shared by the line
//! ([`super::line`](mod@super::line)) and the area ([`super::area`](mod@super::area))
//! solvers: the temperature at a node, the effective (Ree–Eyring) viscosity `eta# / eta0`
//! and its logarithmic slopes, the density, the Poiseuille coefficient
//! `eps = rho_bar H^3 / (eta_bar lambda)` with its derivatives, the upwind Couette
//! coefficients, the film shear stress and the asperity-contact weight, all in the Hertzian
//! units of the solvers (`P = p / p_H`, `H = h R / b^2`, `rho_bar = rho / rho0`).
//!
//! # Pure rolling
//! At zero sliding speed (`u_s = 0`, a spur gear's pitch point) the Ree–Eyring viscosity is
//! the low-shear one, and [`Lubricant::effective_viscosity_log_slopes`] returns exactly
//! `(1, 0)`: the film slope of `ln eta#` vanishes and its pressure slope is Roelands' own.
//! So the general form below gives, bit for bit, what a separate `u_s = 0` branch (as the
//! area model once had) gives, `dln_eta_dp * p_H * 1 = dln_eta_dp * p_H` and `0 / H = 0`;
//! there is no such branch, and the line and area models agree at the pitch point by
//! construction.
//!
//! The limiting shear stress caps the traction only (see [`film_shear_stress`]), not the
//! flow factor: its kink would stall the Newton iteration.

use super::line::Rheology;
use super::rheology::{LimitingShear, Lubricant, TemperatureFactors};

/// Film properties at a node in Hertzian units.
#[derive(Debug, Clone, Copy)]
pub(super) struct Local {
    /// Density `rho / rho0`.
    pub(super) rho: f64,
    /// `d rho_bar / dP`.
    pub(super) drho: f64,
    /// Poiseuille coefficient `eps = rho_bar H^3 / (eta_bar lambda)` (0 where `H <= 0`).
    pub(super) eps: f64,
    /// `d eps / dP` at fixed H.
    pub(super) deps_dp: f64,
    /// `d eps / dH` at fixed P.
    pub(super) deps_dh: f64,
}

/// The local rheology of one contact and one problem: the lubricant, the rheology model, the
/// nodal temperature field and the Hertzian scales that turn (P, H) into SI values.
#[derive(Debug, Clone)]
pub(super) struct LocalRheology<'a> {
    /// The lubricant as given (Roelands, density, limiting shear for the traction).
    lubricant: &'a Lubricant,
    /// The lubricant without limiting shear stress: the flow factor's viscosity.
    uncapped: Lubricant,
    rheology: Rheology,
    /// Bulk temperature of the contact, K.
    temperature: f64,
    /// Temperature rise per node, K (empty = none).
    temperature_rise: &'a [f64],
    /// The laws' temperature factors at the bulk temperature.
    bulk_factors: TemperatureFactors,
    /// The laws' temperature factors per node of `temperature_rise` (empty when it is).
    node_factors: Vec<TemperatureFactors>,
    /// Sliding speed `u_s = u1 - u2`, m/s.
    sliding_speed: f64,
    /// Hertz pressure `p_H`, Pa.
    p_h: f64,
    /// Film unit `b^2 / R`, m.
    h_scale: f64,
    /// `lambda = 12 eta0 u_e R^2 / (b^3 p_H)`.
    lambda: f64,
}

impl<'a> LocalRheology<'a> {
    /// The local rheology of `lubricant` under `rheology` at bulk temperature `temperature`
    /// (K) plus `temperature_rise` per node (K, empty = none), sliding speed `sliding_speed`
    /// (m/s), on the Hertzian scales `p_h` (Pa), `h_scale` (m) and `lambda`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn new(
        lubricant: &'a Lubricant,
        rheology: Rheology,
        temperature: f64,
        temperature_rise: &'a [f64],
        sliding_speed: f64,
        p_h: f64,
        h_scale: f64,
        lambda: f64,
    ) -> Self {
        let node_factors = temperature_rise
            .iter()
            .map(|rise| lubricant.at_temperature(temperature + rise))
            .collect();
        LocalRheology {
            bulk_factors: lubricant.at_temperature(temperature),
            node_factors,
            lubricant,
            uncapped: Lubricant {
                limiting_shear: LimitingShear::None,
                ..*lubricant
            },
            rheology,
            temperature,
            temperature_rise,
            sliding_speed,
            p_h,
            h_scale,
            lambda,
        }
    }

    /// Temperature at node `k`, K.
    pub(super) fn temperature(&self, k: usize) -> f64 {
        self.temperature + self.temperature_rise.get(k).copied().unwrap_or(0.0)
    }

    /// The laws' temperature factors at node `k` (those of [`LocalRheology::temperature`]).
    fn factors(&self, k: usize) -> TemperatureFactors {
        self.node_factors
            .get(k)
            .copied()
            .unwrap_or(self.bulk_factors)
    }

    /// Effective viscosity eta#/eta0 at node `k` and dimensionless (P, H).
    pub(super) fn eta_bar(&self, k: usize, p: f64, h: f64) -> f64 {
        let eta = self.lubricant.viscosity_in(p * self.p_h, self.factors(k));
        self.eta_bar_from(eta, p, h)
    }

    /// [`LocalRheology::eta_bar`] from the low-shear viscosity `eta` (Pa s) at P (so that
    /// film perturbations at fixed P need no new Roelands evaluation).
    pub(super) fn eta_bar_from(&self, eta: f64, p: f64, h: f64) -> f64 {
        let e = match self.rheology {
            Rheology::Newtonian => eta,
            Rheology::ReeEyring => self.uncapped.effective_viscosity(
                eta,
                self.sliding_speed,
                h.max(1e-12) * self.h_scale,
                p * self.p_h,
            ),
        };
        e / self.lubricant.eta0
    }

    /// Density, Poiseuille coefficient and their derivatives at node `k` and (P, H).
    pub(super) fn local(&self, k: usize, p: f64, h: f64) -> Local {
        let l = self.lubricant;
        let f = self.factors(k);
        let pp = p * self.p_h;
        let rho = l.density_in(pp, f) / l.rho0;
        let drho = l.ddensity_dp_in(pp, f) * self.p_h / l.rho0;
        if h <= 0.0 {
            return Local {
                rho,
                drho,
                eps: 0.0,
                deps_dp: 0.0,
                deps_dh: 0.0,
            };
        }
        let (eta_p, dln_eta_p_dp) = l.viscosity_and_dln_dp_in(pp, f);
        // The flow viscosity as `eta_bar_from` gives it, with its log-slopes from the same
        // evaluation. At u_s = 0 the log-slopes are exactly (1, 0): see the module doc.
        let (eta, (dln_eta_dp, dln_eta_dh)) = match self.rheology {
            Rheology::Newtonian => (eta_p / l.eta0, (dln_eta_p_dp * self.p_h, 0.0)),
            Rheology::ReeEyring => {
                let (e, s_eta, s_h) = self.uncapped.uncapped_viscosity_and_log_slopes(
                    eta_p,
                    self.sliding_speed,
                    h.max(1e-12) * self.h_scale,
                );
                (e / l.eta0, (dln_eta_p_dp * self.p_h * s_eta, s_h / h))
            }
        };
        let eps = rho * h.powi(3) / (eta * self.lambda);
        Local {
            rho,
            drho,
            eps,
            deps_dp: eps * (drho / rho - dln_eta_dp),
            deps_dh: eps * (3.0 / h - dln_eta_dh),
        }
    }
}

/// Magnitude of the film shear stress, Pa, of low-shear viscosity `eta` (Pa s) at sliding
/// speed `u_s` (m/s), film `h` (m) and pressure `p` (Pa): Newtonian `eta |u_s| / h` capped by
/// the limiting shear stress, or the Ree–Eyring stress (capped likewise). The caller gives it
/// the sign of `u_s`.
pub(super) fn film_shear_stress(
    l: &Lubricant,
    rheology: Rheology,
    eta: f64,
    u_s: f64,
    h: f64,
    p: f64,
) -> f64 {
    match rheology {
        Rheology::Newtonian => (eta * u_s.abs() / h).min(l.limiting_shear_stress(p)),
        Rheology::ReeEyring => l.shear_stress(eta, u_s, h, p),
    }
}

/// Asperity-contact weight of a cell of film `h` (m): 1 at `h <= 0`, 0 at
/// `h >= contact_film` (m), linear in between (a step at 0 when `contact_film` is 0), so
/// that friction, C_m and the load ratio are continuous functions of the film (a cell
/// switching from film to contact at one threshold would make them jump with the load, and
/// the coupled loop of the gear model could not converge on a jumping map).
pub(super) fn contact_weight(h: f64, contact_film: f64) -> f64 {
    if contact_film > 0.0 {
        (1.0 - h / contact_film).clamp(0.0, 1.0)
    } else if h <= 0.0 {
        1.0
    } else {
        0.0
    }
}
