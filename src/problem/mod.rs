//! The problem file (TOML): schema, defaults and validation.
//!
//! A problem file describes one gear pair and its duty, or one explicit contact:
//!
//! | section | required | content |
//! |---|---|---|
//! | `[gear]` | gear problems | teeth, module, pressure angle, face width, h_a*, c*, shifts, a_w |
//! | `[material]` | gear problems; contact problems unless `contact.reduced_modulus` is given and `solver.isothermal = true` | E, nu, density, conductivity, specific heat |
//! | `[inertia]` | gear problems | masses, polar moments of inertia |
//! | `[support]` | gear problems | bearing stiffness and damping in x and y |
//! | `[operating]` | gear problems | pinion torque, pinion speed, transmission error |
//! | `[lubricant]` | always | viscosity, Roelands, Dowson–Higginson, Eyring, thermal, scuffing |
//! | `[texture]` | no (smooth) | a [`TextureSpec`](crate::texture::TextureSpec) plus `flanks` |
//! | `[solver]` | no (defaults) | fidelity, grids, tolerances, iteration limits |
//! | `[contact]` | makes it a contact problem | kind, radius, load, speeds, E' |
//!
//! A file is a *gear problem* without `[contact]` and a *contact problem* with it; sections that
//! a contact problem does not need may still be given and are then validated too.
//!
//! Unknown sections and keys are errors that name the key. After parsing, [`Problem::validate`]
//! range-checks every numeric field against [`FIELD_RANGES`] (the error names the field with its
//! section, e.g. `gear.module`, the value and the accepted range) and checks the involute
//! consistency of the pair (docs/model.md §2): a stated `gear.center_distance` must equal the
//! working centre distance of the stated shifts, the contact ratio must be at least 1, the tips
//! must not be pointed, interfere with the mating base circle or hit the mating root. The
//! sections, keys, defaults and ranges are listed in `docs/interface.md` §12.

mod flags;
mod involute;
mod line_grid;
pub mod overrides;
mod per_gear;
mod ranges;
mod sections;
mod strip_grid;
mod texture_section;
mod to_gear;
mod to_lubrication;
mod validate;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{CimtError, Result};

pub use flags::{FLAG_RANGES, check_flag, check_flag_count, flag_range, flag_ranges_markdown};
pub use line_grid::{
    GridRule, LineGrid, MAX_NODES, NODE_QUANTUM, NODES_PER_FEATURE, PATH_SAMPLES, SMOOTH_NODES,
    shortest_feature,
};
pub use per_gear::PerGear;
pub use ranges::{FIELD_RANGES, FieldRange, field_range, ranges_markdown};
pub use sections::{
    ContactKind, ContactSection, DEFAULT_TEMPERATURE_VISCOSITY_COEFF, GearSection, InertiaSection,
    LubricantSection, MaterialSection, Model, OperatingSection, SolverSection, SupportSection,
    TextureMotion,
};
pub use strip_grid::{
    MAX_ROWS, STRIP_NODE_QUANTUM, STRIP_NODES_PER_FEATURE, STRIP_ROW_QUANTUM,
    STRIP_ROWS_PER_FEATURE, STRIP_SMOOTH_ROWS, StripGrid,
};
pub use texture_section::{Flanks, TextureSection};
pub use to_gear::{DEFAULT_MESH_DAMPING_RATIO, STIFFNESS_TABLE_POINTS};

/// Accepted mismatch between a stated `gear.center_distance` and the working centre distance of
/// the stated shifts, m (1 µm: below gearbox centre-distance tolerances and of the order of the
/// transmission error).
pub const CENTER_DISTANCE_TOLERANCE: f64 = 1.0e-6;

/// The paper case file, `problems/paper-case.toml`, embedded in the library.
pub const PAPER_CASE_TOML: &str = include_str!("../../problems/paper-case.toml");

/// A whole problem file. See the module documentation for which sections are required when.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Problem {
    /// `[gear]`: the pair's design data.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gear: Option<GearSection>,
    /// `[material]`: the gear material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<MaterialSection>,
    /// `[inertia]`: masses and moments of inertia.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<InertiaSection>,
    /// `[support]`: bearing stiffness and damping.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub support: Option<SupportSection>,
    /// `[operating]`: torque, speed, transmission error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub operating: Option<OperatingSection>,
    /// `[lubricant]`: oil properties.
    pub lubricant: LubricantSection,
    /// `[texture]`: the flank texture (default smooth).
    #[serde(default)]
    pub texture: TextureSection,
    /// `[solver]`: numerical settings (all defaulted).
    #[serde(default)]
    pub solver: SolverSection,
    /// `[contact]`: an explicit contact; its presence makes this a contact problem.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<ContactSection>,
}

/// Derived involute geometry of the pair, as used by the checks (the full geometry and
/// kinematics are in `crate::gear`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearCheck {
    /// Working pressure angle alpha_w, rad.
    pub working_pressure_angle: f64,
    /// Working centre distance a_w, m.
    pub center_distance: f64,
    /// Transverse contact ratio.
    pub contact_ratio: f64,
    /// Tooth thickness at the tip circle `[pinion, gear]`, m.
    pub tip_thickness: [f64; 2],
    /// Smallest profile shift without undercut by a rack cutter, h_a* - z sin^2(alpha)/2.
    pub min_shift_no_undercut: [f64; 2],
}

impl GearSection {
    /// Working pressure angle, centre distance, contact ratio and tip thickness of the pair.
    /// Errors when the shifts admit no working pressure angle.
    pub fn geometry_check(&self) -> Result<GearCheck> {
        let g = validate::pair_geometry_of(self)?;
        Ok(GearCheck {
            working_pressure_angle: g.alpha_w,
            center_distance: g.a_w,
            contact_ratio: g.contact_ratio,
            tip_thickness: g.tip_thickness,
            min_shift_no_undercut: g.min_shift_no_undercut,
        })
    }
}

fn missing(section: &str, why: &str) -> CimtError {
    CimtError::invalid(
        section,
        "(missing)",
        format!("a [{section}] section is required {why}"),
    )
}

impl Problem {
    /// Parses and validates a problem from TOML text. Syntax, type and unknown-key errors are
    /// [`CimtError::Parse`] with the parser's message (line, column and key); range and
    /// consistency errors are [`CimtError::InvalidParameter`] naming the field.
    pub fn from_toml_str(s: &str) -> Result<Problem> {
        Self::from_toml_str_named(s, "problem file")
    }

    /// Reads, parses and validates a problem file.
    pub fn load(path: impl AsRef<Path>) -> Result<Problem> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| CimtError::io(path, e))?;
        Self::from_toml_str_named(&text, &path.display().to_string())
    }

    /// The paper case (`problems/paper-case.toml`, embedded): Tables 1–2, a_w = 135 mm,
    /// 500 N m, 1000 r/min, Case 2 texture (sine, L = 20 µm, Rq = 1 µm).
    pub fn paper_case() -> Problem {
        Self::from_toml_str_named(PAPER_CASE_TOML, "problems/paper-case.toml")
            .expect("the shipped paper case is valid (tested)")
    }

    fn from_toml_str_named(s: &str, what: &str) -> Result<Problem> {
        let problem: Problem = toml::from_str(s).map_err(|e| CimtError::Parse {
            what: what.to_string(),
            message: e.to_string(),
        })?;
        problem.validate()?;
        Ok(problem)
    }

    /// Serializes the problem as TOML (every key written, defaults included; parsing the
    /// result gives back an equal problem).
    pub fn to_toml_string(&self) -> Result<String> {
        toml::to_string(self).map_err(|e| CimtError::Format {
            path: "(problem)".to_string(),
            message: format!("cannot serialize the problem as TOML: {e}"),
        })
    }

    /// Range-checks every numeric field and checks the cross-field conditions (see the module
    /// documentation). Call it after changing a problem in code.
    pub fn validate(&self) -> Result<()> {
        validate::validate(self)
    }

    /// Non-fatal remarks: undercut of a tooth by a rack cutter, a thin tooth tip (< 0.25 m).
    pub fn warnings(&self) -> Vec<String> {
        validate::warnings(self)
    }

    /// Warnings about deprecated keys the file sets: they are accepted and have no effect.
    pub fn deprecations(&self) -> Vec<String> {
        let mut w = Vec::new();
        if self.solver.load_tolerance.is_some() {
            w.push(
                "[solver] load_tolerance is deprecated and has no effect: the load balance is                  an equation of every EHL solver's Newton system, met to pressure_tolerance"
                    .to_string(),
            );
        }
        w
    }

    /// True when the problem has a `[contact]` section (a single contact, no gear mesh).
    pub fn is_contact_problem(&self) -> bool {
        self.contact.is_some()
    }

    /// The `[gear]` section, or an error naming it when absent.
    pub fn gear(&self) -> Result<&GearSection> {
        self.gear
            .as_ref()
            .ok_or_else(|| missing("gear", "for a gear mesh"))
    }

    /// The `[material]` section, or an error naming it when absent.
    pub fn material(&self) -> Result<&MaterialSection> {
        self.material
            .as_ref()
            .ok_or_else(|| missing("material", "here"))
    }

    /// The `[inertia]` section, or an error naming it when absent.
    pub fn inertia(&self) -> Result<&InertiaSection> {
        self.inertia
            .as_ref()
            .ok_or_else(|| missing("inertia", "for the gear dynamics"))
    }

    /// The `[support]` section, or an error naming it when absent.
    pub fn support(&self) -> Result<&SupportSection> {
        self.support
            .as_ref()
            .ok_or_else(|| missing("support", "for the gear dynamics"))
    }

    /// The `[operating]` section, or an error naming it when absent.
    pub fn operating(&self) -> Result<&OperatingSection> {
        self.operating
            .as_ref()
            .ok_or_else(|| missing("operating", "for a gear mesh"))
    }

    /// The `[contact]` section, or an error naming it when absent.
    pub fn contact(&self) -> Result<&ContactSection> {
        self.contact
            .as_ref()
            .ok_or_else(|| missing("contact", "for an explicit contact"))
    }

    /// Combined plane-strain modulus E' of the contact, Pa: `contact.reduced_modulus` when
    /// given, else from `[material]`.
    pub fn reduced_modulus(&self) -> Result<f64> {
        if let Some(e) = self.contact.as_ref().and_then(|c| c.reduced_modulus) {
            return Ok(e);
        }
        Ok(self.material()?.reduced_modulus())
    }
}
