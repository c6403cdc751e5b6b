//! The ISO/TS 6336-20 flash-temperature rating of a gear problem at a position, as `cimt ehl`
//! reports it beside the TEHL model's own flash temperature.

use crate::error::Result;
use crate::gear::GearPair;
use crate::lubrication::iso_scuffing::{
    IsoScuffingInput, iso_flash_temperature, iso_scuffing_rating, thermal_contact_coefficient,
};
use crate::problem::Problem;

/// 0 °C in K.
const CELSIUS_ZERO: f64 = 273.15;

/// The ISO/TS 6336-20 rating of a gear problem at one LOA position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsoNumbers {
    /// Flash temperature at the position, K.
    pub flash: f64,
    /// Maximum contact temperature along the path, K.
    pub contact_max: f64,
    /// Scuffing safety factor S_B.
    pub safety: f64,
}

/// The rating of `problem` at LOA position `s` (m): the problem's torque, speed, geometry,
/// materials, lubricant temperature (the oil temperature) and scuffing temperature, all load
/// factors 1, X_L = X_R = X_S = X_mp = X_J = 1.
pub fn iso_numbers(problem: &Problem, s: f64) -> Result<IsoNumbers> {
    let pair = GearPair::new(problem.gear_pair_spec()?)?;
    let op = problem.operating()?;
    let m = problem.material()?;
    let b_m = [0, 1].map(|i| {
        thermal_contact_coefficient(
            m.thermal_conductivity.get(i),
            m.density.get(i),
            m.specific_heat.get(i),
        )
    });
    let input = IsoScuffingInput::for_gear_pair(
        &pair,
        op.torque,
        op.speed_rpm,
        b_m,
        problem.lubricant.temperature - CELSIUS_ZERO,
        problem.lubricant.scuffing_temperature - CELSIUS_ZERO,
    );
    let rating = iso_scuffing_rating(&input)?;
    Ok(IsoNumbers {
        flash: iso_flash_temperature(&input, s)?,
        contact_max: rating.theta_b_max + CELSIUS_ZERO,
        safety: rating.safety,
    })
}
