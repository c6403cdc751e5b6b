//! Where a single-contact run is solved and under what load: a point of a gear pair's path of
//! contact (A–E or a distance from the pitch point) with the static load rule, or the
//! problem's explicit `[contact]`.

use serde::Serialize;

use crate::coupled::PositionInput;
use crate::error::{CimtError, Result};
use crate::gear::GearPair;
use crate::lubrication::LineContact;
use crate::lubrication::thermal::SolidThermal;
use crate::problem::Problem;

/// How the contact load of a run was obtained (the `load_source` object of `cimt ehl`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoadSource {
    /// The rule in words.
    pub rule: &'static str,
    /// Tooth pairs sharing the static tooth load (None for a `[contact]`).
    pub pairs_in_contact: Option<usize>,
    /// Static tooth load T / r_b1, N (None for a `[contact]`).
    pub tooth_load: Option<f64>,
    /// Face width, m (None for a `[contact]`: results per unit length).
    pub face_width: Option<f64>,
}

/// The static load rule of a gear position, in words.
pub const STATIC_LOAD_RULE: &str = "static: T / r_b1 shared equally by the pairs in contact (2 \
                                    in A-B and D-E, 1 in B-D), per unit face width";

/// Parses a position on the path of contact: `A`, `B`, `C` (the pitch point, s = 0), `D`,
/// `E` or a number, m from the pitch point, which must lie within [s_A, s_E].
///
/// Errors: an invalid parameter naming `at` (the command line shows it as `--at`) with the
/// accepted range.
pub fn parse_position(at: &str, pair: &GearPair) -> Result<f64> {
    let range = format!(
        "A, B, C, D, E or a position in m on the path of contact [s_A, s_E] = [{:.6e}, {:.6e}]",
        pair.s_a, pair.s_e
    );
    let s = match at.trim().to_ascii_uppercase().as_str() {
        "A" => pair.s_a,
        "B" => pair.s_b,
        "C" => 0.0,
        "D" => pair.s_d,
        "E" => pair.s_e,
        other => other
            .parse::<f64>()
            .map_err(|_| CimtError::invalid("at", at, range.clone()))?,
    };
    if !(s.is_finite() && s >= pair.s_a && s <= pair.s_e) {
        return Err(CimtError::invalid("at", at, range));
    }
    Ok(s)
}

/// A gear position under the static load rule: the tooth-pair input the coupled loop's
/// contact models take, and how the load was obtained.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticPosition {
    /// Load, radius and surface speeds of the tooth pair at the position.
    pub input: PositionInput,
    /// The load rule and its figures.
    pub source: LoadSource,
}

/// The tooth pair at LOA position `s` (m) of a gear problem under the static load rule: the
/// static tooth load T / r_b1 shared equally by the pairs in contact in the static sense (2 in
/// A–B and D–E, 1 in B–D). At the pitch point (s = 0 exactly) both surface speeds are the
/// entrainment speed: pure rolling by definition, without the round-off sliding speed (about
/// 1e-16 m/s) that the unthinned Roelands viscosity of the Hertz zone would turn into a
/// spurious friction.
pub fn static_position(problem: &Problem, s: f64) -> Result<StaticPosition> {
    let pair = GearPair::new(problem.gear_pair_spec()?)?;
    let op = problem.operating()?;
    let p = pair.point(s, op.speed_rpm);
    let tooth_load = op.torque / pair.base_radius[0];
    let pairs = pair.static_pairs_in_contact(s);
    let face_width = pair.spec.face_width;
    let (u1, u2) = if s == 0.0 {
        (p.entrainment_speed, p.entrainment_speed)
    } else {
        (p.u1, p.u2)
    };
    Ok(StaticPosition {
        input: PositionInput {
            s,
            force: tooth_load / pairs as f64,
            face_width,
            radius: p.reduced_radius,
            u1,
            u2,
        },
        source: LoadSource {
            rule: STATIC_LOAD_RULE,
            pairs_in_contact: Some(pairs),
            tooth_load: Some(tooth_load),
            face_width: Some(face_width),
        },
    })
}

/// The line contact of a run: a gear position (`at`, required) or the problem's
/// `[contact]` (a line contact per unit length; `at` ignored).
#[derive(Debug, Clone)]
pub struct Conditions {
    /// The contact per unit length.
    pub contact: LineContact,
    /// The gear position's tooth-pair input (None for a `[contact]`).
    pub position: Option<PositionInput>,
    /// How the load was obtained.
    pub source: LoadSource,
    /// The two solids' thermal properties.
    pub solids: [SolidThermal; 2],
}

impl Conditions {
    /// The LOA position, m (None for a `[contact]`).
    pub fn s(&self) -> Option<f64> {
        self.position.map(|p| p.s)
    }
}

/// The conditions of `problem` at `at` (see [`Conditions`]).
///
/// Errors: a gear problem without `at` or with a position off the path names `at`.
pub fn conditions(problem: &Problem, at: Option<&str>) -> Result<Conditions> {
    let lubricant = problem.lubricant.lubricant_model()?;
    let temperature = problem.lubricant.temperature;
    let solids = problem.solid_thermal();
    if let Some(c) = &problem.contact {
        let [u1, u2] = c.surface_speeds();
        return Ok(Conditions {
            contact: LineContact {
                load_per_length: c.load,
                radius: c.radius,
                e_reduced: problem.reduced_modulus()?,
                u1,
                u2,
                lubricant,
                temperature,
            },
            position: None,
            source: LoadSource {
                rule: "[contact] load per unit length",
                pairs_in_contact: None,
                tooth_load: None,
                face_width: None,
            },
            solids,
        });
    }
    let at = at.ok_or_else(|| {
        CimtError::invalid(
            "at",
            "(missing)",
            "a gear problem needs A, B, C, D, E or a position in m",
        )
    })?;
    let pair = GearPair::new(problem.gear_pair_spec()?)?;
    let s = parse_position(at, &pair)?;
    let StaticPosition { input, source } = static_position(problem, s)?;
    Ok(Conditions {
        contact: LineContact {
            load_per_length: input.force / input.face_width,
            radius: input.radius,
            e_reduced: problem.reduced_modulus()?,
            u1: input.u1,
            u2: input.u2,
            lubricant,
            temperature,
        },
        position: Some(input),
        source,
        solids,
    })
}
