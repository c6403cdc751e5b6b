//! The accepted range of every numeric field of a problem file, in one table.
//!
//! [`FIELD_RANGES`] is the single source of the bounds: validation looks each field up here, the
//! error message prints the entry ([`FieldRange::describe`]), and the documentation renders it
//! ([`ranges_markdown`]). Bounds are physical plausibility limits (a typo in an exponent lands far
//! outside them), not design recommendations. Every value must also be finite.

use crate::error::{CimtError, Result};

/// The accepted interval of one numeric field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldRange {
    /// Field path with its section prefix, e.g. `gear.module`.
    pub field: &'static str,
    /// Lower bound, in the field's unit.
    pub min: f64,
    /// Whether `min` itself is accepted.
    pub min_inclusive: bool,
    /// Upper bound, in the field's unit.
    pub max: f64,
    /// Whether `max` itself is accepted.
    pub max_inclusive: bool,
    /// The field's unit as written in the file (`"1"` for dimensionless).
    pub unit: &'static str,
    /// True for integer-valued fields (counts, teeth).
    pub integer: bool,
}

impl FieldRange {
    /// True when `value` is finite and inside the interval.
    pub fn contains(&self, value: f64) -> bool {
        if !value.is_finite() {
            return false;
        }
        let above = if self.min_inclusive {
            value >= self.min
        } else {
            value > self.min
        };
        let below = if self.max_inclusive {
            value <= self.max
        } else {
            value < self.max
        };
        above && below
    }

    /// The interval as text, e.g. `accepted range (1e-4, 0.05] m`.
    pub fn describe(&self) -> String {
        let kind = if self.integer { " (integer)" } else { "" };
        format!("accepted range {} {}{kind}", self.interval(), self.unit)
    }

    /// The interval alone, e.g. `(1e-4, 0.05]`.
    pub fn interval(&self) -> String {
        let open = if self.min_inclusive { '[' } else { '(' };
        let close = if self.max_inclusive { ']' } else { ')' };
        format!("{open}{}, {}{close}", number(self.min), number(self.max))
    }
}

/// Plain notation between 1e-3 and 1e5, exponent notation outside (`1e12`, `5.9e8`, `1e-4`).
fn number(v: f64) -> String {
    if v == 0.0 || (1e-3..1e5).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

pub(super) const fn closed(
    field: &'static str,
    min: f64,
    max: f64,
    unit: &'static str,
) -> FieldRange {
    FieldRange {
        field,
        min,
        min_inclusive: true,
        max,
        max_inclusive: true,
        unit,
        integer: false,
    }
}

/// (min, max]
pub(super) const fn left_open(
    field: &'static str,
    min: f64,
    max: f64,
    unit: &'static str,
) -> FieldRange {
    FieldRange {
        field,
        min,
        min_inclusive: false,
        max,
        max_inclusive: true,
        unit,
        integer: false,
    }
}

/// (min, max)
pub(super) const fn open(
    field: &'static str,
    min: f64,
    max: f64,
    unit: &'static str,
) -> FieldRange {
    FieldRange {
        field,
        min,
        min_inclusive: false,
        max,
        max_inclusive: false,
        unit,
        integer: false,
    }
}

/// [min, max).
pub(super) const fn right_open(
    field: &'static str,
    min: f64,
    max: f64,
    unit: &'static str,
) -> FieldRange {
    FieldRange {
        field,
        min,
        min_inclusive: true,
        max,
        max_inclusive: false,
        unit,
        integer: false,
    }
}

/// [min, max], integer.
pub(super) const fn count(field: &'static str, min: f64, max: f64) -> FieldRange {
    FieldRange {
        field,
        min,
        min_inclusive: true,
        max,
        max_inclusive: true,
        unit: "1",
        integer: true,
    }
}

/// The accepted range of every numeric field of a problem file (see the module doc).
///
/// Per-gear fields (`[a, b]` arrays or one value for both) are checked element by element; the
/// error then names the element, e.g. `inertia.mass[1]`. Cross-field conditions (involute
/// consistency, `scuffing_temperature > temperature`, ...) are checked after these.
pub const FIELD_RANGES: &[FieldRange] = &[
    // [gear]
    count("gear.teeth", 8.0, 500.0),
    left_open("gear.module", 1.0e-4, 0.05, "m"),
    open("gear.pressure_angle_deg", 10.0, 35.0, "deg"),
    left_open("gear.face_width", 0.0, 1.0, "m"),
    closed("gear.addendum_coeff", 0.5, 2.0, "1"),
    closed("gear.clearance_coeff", 0.0, 0.6, "1"),
    closed("gear.profile_shift", -1.0, 1.5, "1"),
    left_open("gear.center_distance", 0.0, 10.0, "m"),
    // [material]
    left_open("material.youngs_modulus", 1.0e9, 1.0e12, "Pa"),
    open("material.poisson_ratio", 0.0, 0.5, "1"),
    closed("material.density", 500.0, 25_000.0, "kg/m^3"),
    closed("material.thermal_conductivity", 0.1, 500.0, "W/(m K)"),
    closed("material.specific_heat", 100.0, 5000.0, "J/(kg K)"),
    // [inertia]
    left_open("inertia.mass", 0.0, 1.0e5, "kg"),
    left_open("inertia.moment_of_inertia", 0.0, 1.0e4, "kg m^2"),
    // [support]
    closed("support.stiffness_x", 1.0e3, 1.0e12, "N/m"),
    closed("support.stiffness_y", 1.0e3, 1.0e12, "N/m"),
    closed("support.damping_x", 0.0, 1.0e7, "N s/m"),
    closed("support.damping_y", 0.0, 1.0e7, "N s/m"),
    // [operating]
    left_open("operating.torque", 0.0, 1.0e6, "N m"),
    left_open("operating.speed_rpm", 0.0, 1.0e5, "r/min"),
    closed("operating.transmission_error", 0.0, 1.0e-4, "m"),
    // [lubricant]
    closed("lubricant.viscosity", 1.0e-4, 10.0, "Pa s"),
    left_open("lubricant.roelands_z", 0.0, 2.0, "1"),
    closed("lubricant.pressure_viscosity_coeff", 1.0e-9, 1.0e-7, "1/Pa"),
    closed("lubricant.roelands_p0", 1.0e7, 1.0e10, "Pa"),
    closed("lubricant.density", 500.0, 2000.0, "kg/m^3"),
    closed("lubricant.density_c1", 1.0e7, 1.0e10, "Pa"),
    left_open("lubricant.density_c2", 1.0, 3.0, "1"),
    closed("lubricant.eyring_stress", 1.0e4, 1.0e9, "Pa"),
    closed("lubricant.temperature", 200.0, 600.0, "K"),
    left_open("lubricant.temperature_viscosity_coeff", 0.0, 0.2, "1/K"),
    left_open("lubricant.roelands_s0", 0.0, 5.0, "1"),
    closed("lubricant.thermal_conductivity", 0.01, 1.0, "W/(m K)"),
    closed("lubricant.specific_heat", 500.0, 5000.0, "J/(kg K)"),
    left_open("lubricant.limiting_shear_coeff", 0.0, 0.5, "1"),
    closed("lubricant.limiting_shear_stress", 1.0e5, 1.0e9, "Pa"),
    closed("lubricant.scuffing_temperature", 250.0, 1000.0, "K"),
    closed("lubricant.boundary_friction", 0.0, 1.0, "1"),
    // [texture]
    left_open("texture.rq", 0.0, 1.0e-4, "m"),
    closed("texture.wavelength", 1.0e-7, 1.0e-2, "m"),
    closed("texture.diameter", 1.0e-7, 1.0e-2, "m"),
    left_open("texture.depth", 0.0, 1.0e-4, "m"),
    open("texture.density", 0.0, 0.9, "1"),
    closed("texture.major", 1.0e-7, 1.0e-2, "m"),
    closed("texture.minor", 1.0e-7, 1.0e-2, "m"),
    closed("texture.angle_deg", -180.0, 180.0, "deg"),
    closed("texture.width", 1.0e-7, 1.0e-2, "m"),
    closed("texture.pitch", 1.0e-7, 1.0e-2, "m"),
    open("texture.fractal_dimension", 2.0, 3.0, "1"),
    closed("texture.gamma", 1.01, 10.0, "1"),
    count("texture.ridges", 1.0, 100.0),
    left_open("texture.hurst", 0.0, 1.0, "1"),
    closed("texture.rolloff_wavelength", 1.0e-8, 1.0, "m"),
    closed("texture.long_cutoff", 1.0e-8, 1.0, "m"),
    closed("texture.short_cutoff", 1.0e-8, 1.0, "m"),
    count("texture.level", 1.0, 6.0),
    closed("texture.radius", 1.0e-7, 1.0e-2, "m"),
    closed("texture.center_x", -1.0, 1.0, "m"),
    closed("texture.center_y", -1.0, 1.0, "m"),
    // [solver]
    count("solver.nx", 16.0, 16384.0),
    count("solver.ny", 1.0, 4096.0),
    closed("solver.domain_inlet", 0.5, 50.0, "Hertz half-widths"),
    closed("solver.domain_outlet", 0.5, 50.0, "Hertz half-widths"),
    count("solver.strip_periods", 1.0, 64.0),
    // The Newton tolerance on p / p_H: below 1e-13 round-off stops Newton before it does.
    closed("solver.pressure_tolerance", 1.0e-13, 1.0e-2, "1"),
    left_open("solver.load_tolerance", 0.0, 1.0e-2, "1"),
    // Newton steps per grid level: a converging solve takes 5-30; 10,000 steps of the largest
    // grid would not finish in a day.
    count("solver.ehl_max_iterations", 1.0, 1.0e4),
    left_open("solver.coupling_tolerance", 0.0, 0.1, "1"),
    count("solver.max_iterations", 1.0, 1000.0),
    closed("solver.reuse_load_change", 0.0, 0.1, "1"),
    count("solver.steps_per_mesh_period", 16.0, 1.0e5),
    count("solver.mesh_periods", 1.0, 1.0e5),
    count("solver.transient_periods", 0.0, 1.0e5),
    count("solver.ehl_positions", 1.0, 1000.0),
    closed("solver.mesh_damping_ratio", 0.0, 0.5, "1"),
    // [contact]
    closed("contact.radius", 1.0e-5, 10.0, "m"),
    left_open("contact.load", 0.0, 1.0e8, "N (point) or N/m (line)"),
    left_open("contact.entrainment_speed", 0.0, 200.0, "m/s"),
    closed("contact.slide_roll_ratio", -1.0, 1.0, "1"),
    left_open("contact.reduced_modulus", 1.0e8, 2.0e12, "Pa"),
];

/// The entry of [`FIELD_RANGES`] for a field path (without an `[i]` element suffix).
pub fn field_range(field: &str) -> Option<&'static FieldRange> {
    FIELD_RANGES.iter().find(|r| r.field == field)
}

/// [`FIELD_RANGES`] as a Markdown table (field, accepted range, unit).
pub fn ranges_markdown() -> String {
    let mut s = String::from("| field | accepted range | unit |\n|---|---|---|\n");
    for r in FIELD_RANGES {
        let unit = if r.integer { "integer" } else { r.unit };
        s.push_str(&format!("| `{}` | {} | {unit} |\n", r.field, r.interval()));
    }
    s
}

/// Checks `value` of `field` against its table entry. `shown` is the name printed in the error
/// (the field, or the field with an element suffix such as `inertia.mass[1]`).
pub(crate) fn check_as(field: &str, shown: &str, value: f64) -> Result<()> {
    let Some(range) = field_range(field) else {
        return Err(CimtError::invalid(
            shown,
            value,
            "no accepted range is defined for this field (internal error, please report)",
        ));
    };
    if range.contains(value) && (!range.integer || value.fract() == 0.0) {
        Ok(())
    } else {
        Err(CimtError::invalid(shown, value, range.describe()))
    }
}

/// Checks `value` of `field` against its table entry, naming `field` in the error.
pub(crate) fn check(field: &str, value: f64) -> Result<()> {
    check_as(field, field, value)
}

/// Checks an optional value (absent values pass).
pub(crate) fn check_opt(field: &str, value: Option<f64>) -> Result<()> {
    value.map_or(Ok(()), |v| check(field, v))
}

/// Checks both elements of a per-gear pair, naming `field[0]` or `field[1]`.
pub(crate) fn check_pair(field: &str, values: [f64; 2]) -> Result<()> {
    for (i, v) in values.into_iter().enumerate() {
        check_as(field, &format!("{field}[{i}]"), v)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_names_are_unique_and_bounds_ordered() {
        for (i, a) in FIELD_RANGES.iter().enumerate() {
            assert!(a.min < a.max, "{}: min >= max", a.field);
            for b in &FIELD_RANGES[i + 1..] {
                assert_ne!(a.field, b.field, "duplicate range entry");
            }
        }
    }

    #[test]
    fn contains_respects_open_and_closed_ends() {
        let r = field_range("gear.module").unwrap();
        assert!(!r.contains(1.0e-4));
        assert!(r.contains(1.0e-4 * (1.0 + 1e-12)));
        assert!(r.contains(0.05));
        assert!(!r.contains(0.05 * (1.0 + 1e-12)));
        assert!(!r.contains(f64::NAN));
        assert!(!r.contains(f64::INFINITY));
        assert_eq!(r.describe(), "accepted range (1e-4, 0.05] m");
        let e = field_range("material.youngs_modulus").unwrap();
        assert_eq!(e.describe(), "accepted range (1e9, 1e12] Pa");
    }

    #[test]
    fn integer_fields_reject_fractions() {
        assert!(check("gear.teeth", 27.0).is_ok());
        assert!(check("gear.teeth", 27.5).is_err());
        assert!(check("gear.teeth", 7.0).is_err());
    }

    #[test]
    fn markdown_lists_every_field() {
        let md = ranges_markdown();
        for r in FIELD_RANGES {
            assert!(md.contains(&format!("`{}`", r.field)));
        }
    }
}
