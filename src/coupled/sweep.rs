//! Parameter sweeps of a problem file: any fields over lists or ranges, as a full product.
//!
//! A sweep plan (TOML):
//!
//! ```toml
//! problem = "../paper-case-2.toml"   # relative to the plan file
//! positions = 12                     # optional: overrides [solver] ehl_positions
//! nx = 256                           # optional: overrides [solver] nx
//!
//! [[field]]
//! name = "texture.wavelength"
//! range = { from = 8e-6, to = 32e-6, steps = 7 }   # or log = true; or values = [...]
//!
//! [[field]]
//! name = "texture.pattern"
//! values = ["sine", "semi-ellipse"]
//! ```
//!
//! The points are the product of the fields' values, the first field varying slowest. The
//! special field `problem` sweeps over problem files (paths relative to the plan), e.g. the
//! smooth pair and Cases 1–3, whose textures take different keys. Each point's problem is
//! its base file with the point's other fields set
//! ([`crate::problem::overrides::apply_fields`]) and validated like any problem file.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{CimtError, Result};
use crate::problem::Problem;
use crate::problem::overrides::apply_fields;

/// A range of numbers: `steps` values from `from` to `to` inclusive, evenly spaced (in the
/// logarithm when `log`).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RangeSpec {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (>= 2).
    pub steps: usize,
    /// Logarithmic spacing (both ends > 0).
    #[serde(default)]
    pub log: bool,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct FieldFile {
    name: String,
    values: Option<Vec<toml::Value>>,
    range: Option<RangeSpec>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanFile {
    problem: String,
    positions: Option<usize>,
    nx: Option<usize>,
    #[serde(rename = "field", default)]
    fields: Vec<FieldFile>,
}

/// One swept field and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepField {
    /// Dotted problem-file field, e.g. `texture.wavelength`.
    pub name: String,
    /// Its values, in the plan's order.
    pub values: Vec<toml::Value>,
}

/// A validated sweep plan.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    /// The base problem file (resolved against the plan's directory).
    pub problem: PathBuf,
    /// Override of `[solver] ehl_positions`.
    pub positions: Option<usize>,
    /// Override of `[solver] nx`.
    pub nx: Option<usize>,
    /// The swept fields.
    pub fields: Vec<SweepField>,
    base: toml::Table,
    /// Problem files of the `problem` field, parsed, by their value in the plan.
    bases: Vec<(String, toml::Table)>,
}

fn read_document(path: &Path) -> Result<toml::Table> {
    let text = std::fs::read_to_string(path).map_err(|e| CimtError::io(path, e))?;
    toml::from_str(&text).map_err(|e| CimtError::Parse {
        what: path.display().to_string(),
        message: e.to_string(),
    })
}

impl RangeSpec {
    /// The values of the range; errors name `field[k].range`.
    pub fn values(&self, k: usize) -> Result<Vec<f64>> {
        let field = format!("field[{k}].range");
        if !(self.from.is_finite() && self.to.is_finite()) {
            return Err(CimtError::invalid(
                field,
                format!("{}..{}", self.from, self.to),
                "finite from and to",
            ));
        }
        if self.steps < 2 {
            return Err(CimtError::invalid(
                format!("{field}.steps"),
                self.steps,
                "must be >= 2 (use values = [x] for a single value)",
            ));
        }
        if self.log && !(self.from > 0.0 && self.to > 0.0) {
            return Err(CimtError::invalid(
                field,
                format!("{}..{}", self.from, self.to),
                "both ends > 0 with log = true",
            ));
        }
        let n = self.steps - 1;
        Ok((0..=n)
            .map(|i| {
                let t = i as f64 / n as f64;
                if self.log {
                    (self.from.ln() + t * (self.to.ln() - self.from.ln())).exp()
                } else {
                    self.from + t * (self.to - self.from)
                }
            })
            .collect())
    }
}

impl SweepPlan {
    /// Reads and validates a plan: at least one field, each with exactly one of `values`
    /// (non-empty) and `range`, the base problem readable and every point's problem valid
    /// (the error names the point and the field).
    pub fn load(path: &Path) -> Result<SweepPlan> {
        let text = std::fs::read_to_string(path).map_err(|e| CimtError::io(path, e))?;
        let file: PlanFile = toml::from_str(&text).map_err(|e| CimtError::Parse {
            what: path.display().to_string(),
            message: e.to_string(),
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let problem = dir.join(&file.problem);
        let base = read_document(&problem)?;
        if file.fields.is_empty() {
            return Err(CimtError::invalid(
                "field",
                "(none)",
                "at least one [[field]] with a name and values or a range",
            ));
        }
        let mut fields = Vec::new();
        for (k, f) in file.fields.iter().enumerate() {
            let values = match (&f.values, &f.range) {
                (Some(v), None) if !v.is_empty() => v.clone(),
                (None, Some(r)) => r.values(k)?.into_iter().map(toml::Value::Float).collect(),
                _ => {
                    return Err(CimtError::invalid(
                        format!("field[{k}] ({})", f.name),
                        "values/range",
                        "exactly one of a non-empty `values` list and a `range`",
                    ));
                }
            };
            fields.push(SweepField {
                name: f.name.clone(),
                values,
            });
        }
        let mut bases = Vec::new();
        for f in fields.iter().filter(|f| f.name == "problem") {
            for v in &f.values {
                let Some(name) = v.as_str() else {
                    return Err(CimtError::invalid(
                        "field (problem).values",
                        v.to_string(),
                        "problem file paths (strings, relative to the plan)",
                    ));
                };
                bases.push((name.to_string(), read_document(&dir.join(name))?));
            }
        }
        if file.positions.is_some_and(|n| n < 2) {
            return Err(CimtError::invalid(
                "positions",
                file.positions.unwrap_or(0),
                "must be >= 2",
            ));
        }
        if file.nx.is_some_and(|n| n < 16) {
            return Err(CimtError::invalid(
                "nx",
                file.nx.unwrap_or(0),
                "must be >= 16",
            ));
        }
        let plan = SweepPlan {
            problem,
            positions: file.positions,
            nx: file.nx,
            fields,
            base,
            bases,
        };
        for (i, p) in plan.points().iter().enumerate() {
            plan.problem_at(p).map_err(|e| match e {
                CimtError::InvalidParameter {
                    field,
                    value,
                    expected,
                } => CimtError::invalid(
                    format!("{field} (sweep point {i}: {})", describe(p)),
                    value,
                    expected,
                ),
                other => other,
            })?;
        }
        Ok(plan)
    }

    /// The points: the product of the fields' values, the first field slowest.
    pub fn points(&self) -> Vec<Vec<(String, toml::Value)>> {
        let mut out: Vec<Vec<(String, toml::Value)>> = vec![Vec::new()];
        for f in &self.fields {
            let mut next = Vec::with_capacity(out.len() * f.values.len());
            for p in &out {
                for v in &f.values {
                    let mut q = p.clone();
                    q.push((f.name.clone(), v.clone()));
                    next.push(q);
                }
            }
            out = next;
        }
        out
    }

    /// The validated problem of a point (with the plan's `nx` override applied).
    pub fn problem_at(&self, point: &[(String, toml::Value)]) -> Result<Problem> {
        let file = point
            .iter()
            .find(|(n, _)| n == "problem")
            .and_then(|(_, v)| v.as_str());
        let mut doc = match file {
            Some(f) => self
                .bases
                .iter()
                .find(|(n, _)| n == f)
                .map(|(_, d)| d.clone())
                .unwrap_or_else(|| self.base.clone()),
            None => self.base.clone(),
        };
        let rest: Vec<(String, toml::Value)> = point
            .iter()
            .filter(|(n, _)| n != "problem")
            .cloned()
            .collect();
        apply_fields(&mut doc, &rest)?;
        let text = toml::to_string(&doc).map_err(|e| CimtError::Parse {
            what: "sweep point".into(),
            message: e.to_string(),
        })?;
        let mut problem = Problem::from_toml_str(&text)?;
        if let Some(nx) = self.nx {
            problem.solver.nx = Some(nx);
        }
        Ok(problem)
    }
}

/// `name = value, ...` of a point.
pub fn describe(point: &[(String, toml::Value)]) -> String {
    point
        .iter()
        .map(|(n, v)| format!("{n} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_hit_both_ends() {
        let r = RangeSpec {
            from: 1.0,
            to: 100.0,
            steps: 3,
            log: true,
        };
        let v = r.values(0).unwrap();
        assert!((v[1] - 10.0).abs() < 1e-12 && (v[2] - 100.0).abs() < 1e-12);
        let r = RangeSpec {
            from: 8e-6,
            to: 32e-6,
            steps: 7,
            log: false,
        };
        let v = r.values(0).unwrap();
        assert_eq!(v.len(), 7);
        assert!((v[3] - 20e-6).abs() < 1e-18);
        assert!(
            RangeSpec {
                steps: 1,
                ..r.clone()
            }
            .values(0)
            .is_err()
        );
    }
}
