//! The design space: continuous (optionally log-scaled or integer) variables with bounds, an
//! optional categorical texture pattern, and fixed problem fields; the map between the unit cube
//! `[0, 1]^d` the optimizers work in and the physical values of the problem file.
//!
//! Linear scale: `x = lower + u (upper - lower)`. Log scale: `x = lower (upper/lower)^u`
//! (requires `0 < lower`). Integer variables are rounded to the nearest integer after the map
//! (the optimizers still move continuously in `u`).

use serde::{Deserialize, Serialize};

use crate::error::{CimtError, Result};

/// The kebab-case `pattern` names of [`crate::texture::TextureSpec`], with the `[texture]` keys
/// each accepts (besides `pattern` and `flanks`).
pub const PATTERN_KEYS: &[(&str, &[&str])] = &[
    ("smooth", &[]),
    ("random", &["rq", "wavelength"]),
    ("sine", &["rq", "wavelength"]),
    ("semi-ellipse", &["rq", "wavelength"]),
    (
        "dimples",
        &["diameter", "depth", "density", "layout", "profile", "rq"],
    ),
    (
        "elliptic-dimples",
        &[
            "major",
            "minor",
            "angle_deg",
            "depth",
            "density",
            "layout",
            "profile",
            "rq",
        ],
    ),
    ("grooves", &["width", "depth", "pitch", "angle_deg", "rq"]),
    ("chevrons", &["width", "depth", "pitch", "angle_deg", "rq"]),
    (
        "fractal-wm",
        &["rq", "fractal_dimension", "gamma", "ridges", "wavelength"],
    ),
    (
        "self-affine",
        &[
            "rq",
            "hurst",
            "rolloff_wavelength",
            "long_cutoff",
            "short_cutoff",
        ],
    ),
    ("sierpinski", &["level", "depth", "rq"]),
];

/// The accepted pattern names, for messages.
pub fn pattern_names() -> Vec<&'static str> {
    PATTERN_KEYS.iter().map(|(p, _)| *p).collect()
}

/// The `[texture]` keys `pattern` accepts, or `None` for an unknown pattern.
pub fn pattern_keys(pattern: &str) -> Option<&'static [&'static str]> {
    PATTERN_KEYS
        .iter()
        .find(|(p, _)| *p == pattern)
        .map(|(_, k)| *k)
}

/// One continuous design variable: a dotted problem-file field and its bounds, in the field's
/// unit (SI, e.g. `texture.wavelength` in m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variable {
    /// Dotted problem-file field, e.g. `texture.wavelength` (for analytic plans any name).
    pub name: String,
    /// Lower bound, in the field's unit.
    pub lower: f64,
    /// Upper bound, in the field's unit (> lower).
    pub upper: f64,
    /// Sample and search `log(x)` uniformly (requires `lower > 0`).
    #[serde(default)]
    pub log_scale: bool,
    /// Round the value to the nearest integer (e.g. `texture.level`).
    #[serde(default)]
    pub integer: bool,
}

impl Variable {
    /// Physical value of the unit coordinate `u` (clamped to `[0, 1]`).
    pub fn from_unit(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        let x = if self.log_scale {
            self.lower * (self.upper / self.lower).powf(u)
        } else {
            self.lower + u * (self.upper - self.lower)
        };
        let x = if self.integer { x.round() } else { x };
        x.clamp(self.lower, self.upper)
    }

    /// Unit coordinate of the physical value `x` (clamped to the bounds).
    pub fn to_unit(&self, x: f64) -> f64 {
        let x = x.clamp(self.lower, self.upper);
        if self.log_scale {
            (x / self.lower).ln() / (self.upper / self.lower).ln()
        } else {
            (x - self.lower) / (self.upper - self.lower)
        }
    }

    /// The `[texture]` key of a `texture.*` variable, else `None`.
    pub fn texture_key(&self) -> Option<&str> {
        self.name.strip_prefix("texture.")
    }

    /// True if the variable is a field of designs with `pattern` (texture keys only apply to
    /// the patterns that accept them; every other field applies to all).
    pub fn applies_to(&self, pattern: Option<&str>) -> bool {
        match (self.texture_key(), pattern) {
            (Some(key), Some(p)) => pattern_keys(p).is_some_and(|keys| keys.contains(&key)),
            _ => true,
        }
    }

    /// Checks the bounds; errors name `space.variables[index].name`.
    pub fn validate(&self, index: usize) -> Result<()> {
        let field = format!("space.variables[{index}] ({})", self.name);
        if self.name.trim().is_empty() {
            return Err(CimtError::invalid(
                format!("space.variables[{index}].name"),
                "\"\"",
                "a dotted problem-file field such as `texture.wavelength`",
            ));
        }
        if !(self.lower.is_finite() && self.upper.is_finite()) {
            return Err(CimtError::invalid(
                format!("{field}.lower/upper"),
                format!("[{}, {}]", self.lower, self.upper),
                "finite bounds",
            ));
        }
        if self.lower >= self.upper {
            return Err(CimtError::invalid(
                format!("{field}.upper"),
                self.upper,
                format!(
                    "must be greater than lower = {} (empty or inverted bounds)",
                    self.lower
                ),
            ));
        }
        if self.log_scale && self.lower <= 0.0 {
            return Err(CimtError::invalid(
                format!("{field}.lower"),
                self.lower,
                "must be > 0 with log_scale = true",
            ));
        }
        if self.integer && self.lower.ceil() > self.upper.floor() {
            return Err(CimtError::invalid(
                format!("{field}.upper"),
                self.upper,
                format!(
                    "an integer variable needs an integer in [{}, {}]",
                    self.lower, self.upper
                ),
            ));
        }
        Ok(())
    }
}

/// One design point: the pattern (when the space has a categorical pattern) and the physical
/// values of the variables that apply to it, by name, in the order of the space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// Texture pattern (kebab-case), or `None` when the space has no categorical pattern.
    pub pattern: Option<String>,
    /// `(variable name, physical value)`, in the variable order of the space.
    pub values: Vec<(String, f64)>,
}

impl Design {
    /// The value of `name`, if the design has it.
    pub fn value(&self, name: &str) -> Option<f64> {
        self.values.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    }

    /// The problem-file fields this design sets: `texture.pattern` (if any) then the values,
    /// as floats except the names in `integer_fields` (written as TOML integers).
    pub fn fields(&self, integer_fields: &[&str]) -> Vec<(String, toml::Value)> {
        let mut out = Vec::with_capacity(self.values.len() + 1);
        if let Some(p) = &self.pattern {
            out.push(("texture.pattern".to_string(), toml::Value::from(p.as_str())));
        }
        out.extend(self.values.iter().map(|(n, v)| {
            let value = if integer_fields.contains(&n.as_str()) {
                toml::Value::Integer(v.round() as i64)
            } else {
                toml::Value::Float(*v)
            };
            (n.clone(), value)
        }));
        out
    }
}

/// The design space of a plan.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DesignSpace {
    /// Continuous variables.
    pub variables: Vec<Variable>,
    /// Categorical texture patterns (kebab-case); empty: the pattern is not a variable.
    pub patterns: Vec<String>,
    /// Fixed problem fields set on every design (nested or dotted keys).
    pub fixed: toml::Table,
}

impl DesignSpace {
    /// The categorical levels: each pattern, or the single level `None`.
    pub fn pattern_levels(&self) -> Vec<Option<String>> {
        if self.patterns.is_empty() {
            vec![None]
        } else {
            self.patterns.iter().cloned().map(Some).collect()
        }
    }

    /// True when `pattern` varies across the face (along y), so that a line model, which
    /// sees one profile through the contact centre extruded across the face, mistakes it for
    /// something else (a row of dimples for grooves): dimples, elliptic dimples, chevrons,
    /// the two-dimensional random fields (`fractal-wm`, `self-affine`), the Sierpinski
    /// carpet, and grooves inclined to the rolling direction (a fixed `texture.angle_deg`
    /// other than 0, or the angle a variable). Profiles (random, sine, semi-ellipse),
    /// grooves across the rolling direction and a smooth flank do not.
    pub fn varies_across_face(&self, pattern: &str) -> bool {
        match pattern {
            "grooves" => {
                let angle_variable = self.variables.iter().any(|v| v.name == "texture.angle_deg");
                let fixed_angle = self
                    .fixed
                    .get("texture.angle_deg")
                    .or_else(|| self.fixed.get("texture").and_then(|t| t.get("angle_deg")))
                    .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)));
                angle_variable || fixed_angle.is_some_and(|a| a != 0.0)
            }
            other => crate::texture::pattern_is_two_dimensional(other),
        }
    }

    /// Indices of the variables that apply to `pattern`.
    pub fn active(&self, pattern: Option<&str>) -> Vec<usize> {
        (0..self.variables.len())
            .filter(|&i| self.variables[i].applies_to(pattern))
            .collect()
    }

    /// The design of `pattern` at unit coordinates `u` of its active variables.
    pub fn design(&self, pattern: Option<&str>, u: &[f64]) -> Design {
        let active = self.active(pattern);
        debug_assert_eq!(active.len(), u.len());
        Design {
            pattern: pattern.map(str::to_string),
            values: active
                .iter()
                .zip(u)
                .map(|(&i, &ui)| {
                    let v = &self.variables[i];
                    (v.name.clone(), v.from_unit(ui))
                })
                .collect(),
        }
    }

    /// The unit coordinates of the active variables of a design (missing values: 0.5).
    pub fn unit(&self, design: &Design) -> Vec<f64> {
        self.active(design.pattern.as_deref())
            .iter()
            .map(|&i| {
                let v = &self.variables[i];
                design.value(&v.name).map_or(0.5, |x| v.to_unit(x))
            })
            .collect()
    }

    /// The names of the integer variables.
    pub fn integer_fields(&self) -> Vec<&str> {
        self.variables
            .iter()
            .filter(|v| v.integer)
            .map(|v| v.name.as_str())
            .collect()
    }

    /// The problem document of `design`: `base` with the fixed fields and the design's fields
    /// set (the pattern first, then the fixed fields, then the design values; see
    /// [`crate::problem::overrides::apply_fields`]).
    pub fn problem_document(&self, base: &toml::Table, design: &Design) -> Result<toml::Table> {
        let mut doc = base.clone();
        let mut fields = Vec::new();
        crate::problem::overrides::flatten("", &self.fixed, &mut fields);
        fields.extend(design.fields(&self.integer_fields()));
        // One call: a pattern change (which drops the old pattern's keys) happens before any
        // fixed or design texture key is set.
        crate::problem::overrides::apply_fields(&mut doc, &fields)?;
        Ok(doc)
    }

    /// The validated [`Problem`](crate::problem::Problem) of `design` on the base problem
    /// document `base` (what a simulation evaluator runs). Errors name the problem field
    /// (e.g. a design value outside the problem file's accepted range).
    pub fn problem(&self, base: &toml::Table, design: &Design) -> Result<crate::problem::Problem> {
        let doc = self.problem_document(base, design)?;
        let text = toml::to_string(&doc).map_err(|e| CimtError::Format {
            path: "(design problem)".into(),
            message: format!("cannot serialize the design's problem as TOML: {e}"),
        })?;
        crate::problem::Problem::from_toml_str(&text)
    }

    /// Checks variables and patterns; errors name the field (`space.patterns`,
    /// `space.variables[i]`).
    pub fn validate(&self) -> Result<()> {
        for (i, v) in self.variables.iter().enumerate() {
            v.validate(i)?;
            if self.variables[..i].iter().any(|w| w.name == v.name) {
                return Err(CimtError::invalid(
                    format!("space.variables[{i}].name"),
                    &v.name,
                    "each variable once",
                ));
            }
            if v.name == "texture.pattern" {
                return Err(CimtError::invalid(
                    format!("space.variables[{i}].name"),
                    &v.name,
                    "the pattern is categorical: list it in space.patterns",
                ));
            }
        }
        for p in &self.patterns {
            if pattern_keys(p).is_none() {
                return Err(CimtError::invalid(
                    "space.patterns",
                    format!("\"{p}\""),
                    format!("one of {}", pattern_names().join(", ")),
                ));
            }
        }
        if !self.patterns.is_empty() {
            for (i, v) in self.variables.iter().enumerate() {
                if !self.patterns.iter().any(|p| v.applies_to(Some(p))) {
                    return Err(CimtError::invalid(
                        format!("space.variables[{i}].name"),
                        &v.name,
                        format!(
                            "a field of at least one of the patterns {:?}",
                            self.patterns
                        ),
                    ));
                }
            }
        }
        if self.variables.is_empty() && self.patterns.is_empty() {
            return Err(CimtError::invalid(
                "space",
                "(empty)",
                "at least one variable or one pattern",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(name: &str, lower: f64, upper: f64, log_scale: bool) -> Variable {
        Variable {
            name: name.into(),
            lower,
            upper,
            log_scale,
            integer: false,
        }
    }

    #[test]
    fn unit_map_round_trips_linear_and_log() {
        let lin = var("a", -2.0, 3.0, false);
        let log = var("texture.wavelength", 1e-5, 1e-3, true);
        for &u in &[0.0, 0.25, 0.5, 0.9, 1.0] {
            assert!((lin.to_unit(lin.from_unit(u)) - u).abs() < 1e-15);
            assert!((log.to_unit(log.from_unit(u)) - u).abs() < 1e-12);
        }
        assert!(
            (log.from_unit(0.5) - 1e-4).abs() < 1e-16,
            "geometric midpoint"
        );
        assert_eq!(lin.from_unit(0.5), 0.5);
    }

    #[test]
    fn pattern_names_are_the_texture_spec_tags() {
        for name in pattern_names() {
            let err =
                toml::from_str::<crate::texture::TextureSpec>(&format!("pattern = \"{name}\""));
            if let Err(e) = err {
                assert!(!e.to_string().contains("unknown variant"), "{name}: {e}");
            }
        }
        let e = toml::from_str::<crate::texture::TextureSpec>("pattern = \"zigzag\"").unwrap_err();
        assert!(e.to_string().contains("unknown variant"));
    }

    #[test]
    fn texture_variables_apply_to_the_patterns_that_accept_them() {
        let w = var("texture.wavelength", 1e-5, 1e-4, false);
        assert!(w.applies_to(Some("sine")));
        assert!(!w.applies_to(Some("dimples")));
        assert!(w.applies_to(None));
        assert!(var("operating.torque", 1.0, 2.0, false).applies_to(Some("dimples")));
    }

    #[test]
    fn bad_bounds_name_the_variable() {
        let e = var("x", 1.0, 1.0, false)
            .validate(0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("space.variables[0] (x).upper"), "{e}");
        let e = var("x", 0.0, 1.0, true)
            .validate(2)
            .unwrap_err()
            .to_string();
        assert!(e.contains("space.variables[2] (x).lower"), "{e}");
    }
}
