//! Setting problem-file fields by dotted name (`texture.wavelength`, `operating.torque`) in a
//! parsed problem TOML, as the optimizer and the design-of-experiments runner do for every
//! design point before [`Problem::from_toml_str`](crate::problem::Problem::from_toml_str)
//! validates the result.
//!
//! Values are in the units of the problem file (SI unless the key says otherwise).
//!
//! Changing the texture pattern: when `texture.pattern` is set to a pattern different from the
//! one in the document, every other `[texture]` key except `flanks` is dropped, because each
//! pattern accepts its own keys (a sine's `wavelength` is unknown to `dimples`). The caller then
//! sets the new pattern's keys from the same design; see [`apply_fields`], which sets the
//! pattern first for that reason.

use crate::error::{CimtError, Result};

/// Sets the field `dotted` (e.g. `texture.wavelength`) of the problem document `doc` to
/// `value`, creating missing tables on the way.
///
/// Errors name the field: an empty path segment, or a segment that exists but is not a table
/// (e.g. `operating.torque.x`).
pub fn set_field(doc: &mut toml::Table, dotted: &str, value: toml::Value) -> Result<()> {
    let parts: Vec<&str> = dotted.split('.').collect();
    if parts.iter().any(|p| p.trim().is_empty()) {
        return Err(CimtError::invalid(
            dotted,
            "(field name)",
            "a dotted problem-file field such as `texture.wavelength` (no empty segments)",
        ));
    }
    let (last, tables) = parts.split_last().expect("split gives at least one part");
    let mut table = doc;
    for (k, part) in tables.iter().enumerate() {
        let entry = table
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        table = match entry {
            toml::Value::Table(t) => t,
            other => {
                return Err(CimtError::invalid(
                    dotted,
                    other.to_string(),
                    format!(
                        "`{}` is a value, not a table, so it has no field `{}`",
                        parts[..=k].join("."),
                        parts[k + 1..].join(".")
                    ),
                ));
            }
        };
    }
    if tables.len() == 1 && tables[0] == "texture" && *last == "pattern" {
        let changed = table.get("pattern") != Some(&value);
        if changed {
            table.retain(|k, _| k == "flanks");
        }
    }
    table.insert(last.to_string(), value);
    Ok(())
}

/// Sets several fields: `texture.pattern` first (so that changing the pattern drops the old
/// pattern's keys before the new ones are set), then the others in the given order.
pub fn apply_fields(doc: &mut toml::Table, fields: &[(String, toml::Value)]) -> Result<()> {
    for (name, value) in fields.iter().filter(|(n, _)| n == "texture.pattern") {
        set_field(doc, name, value.clone())?;
    }
    for (name, value) in fields.iter().filter(|(n, _)| n != "texture.pattern") {
        set_field(doc, name, value.clone())?;
    }
    Ok(())
}

/// Sets every entry of a (possibly nested) table of fixed fields, e.g. the plan's
/// `[space.fixed]` written as `"operating.torque" = 500.0` or `[space.fixed.operating]`.
pub fn apply_table(doc: &mut toml::Table, fixed: &toml::Table) -> Result<()> {
    let mut flat = Vec::new();
    flatten("", fixed, &mut flat);
    apply_fields(doc, &flat)
}

/// Flattens nested tables into dotted names (arrays and scalars are leaves).
pub fn flatten(prefix: &str, table: &toml::Table, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in table {
        let name = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(t) => flatten(&name, t, out),
            other => out.push((name, other.clone())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::{PAPER_CASE_TOML, Problem};
    use crate::texture::TextureSpec;

    fn paper() -> toml::Table {
        toml::from_str(PAPER_CASE_TOML).unwrap()
    }

    #[test]
    fn sets_an_existing_field_and_the_problem_reads_it() {
        let mut doc = paper();
        set_field(&mut doc, "texture.wavelength", toml::Value::Float(35e-6)).unwrap();
        set_field(&mut doc, "operating.torque", toml::Value::Float(250.0)).unwrap();
        let p = Problem::from_toml_str(&toml::to_string(&doc).unwrap()).unwrap();
        assert_eq!(p.operating.unwrap().torque, 250.0);
        match p.texture.spec {
            TextureSpec::Sine { wavelength, rq } => {
                assert_eq!(wavelength, 35e-6);
                assert_eq!(rq, 1e-6);
            }
            other => panic!("expected sine, got {other:?}"),
        }
    }

    #[test]
    fn changing_the_pattern_keeps_only_flanks_and_the_new_keys() {
        let mut doc = paper();
        let fields = vec![
            ("texture.diameter".to_string(), toml::Value::Float(40e-6)),
            ("texture.pattern".to_string(), toml::Value::from("dimples")),
            ("texture.depth".to_string(), toml::Value::Float(2e-6)),
            ("texture.density".to_string(), toml::Value::Float(0.15)),
        ];
        apply_fields(&mut doc, &fields).unwrap();
        let tex = doc["texture"].as_table().unwrap();
        let mut keys: Vec<&str> = tex.keys().map(|k| k.as_str()).collect();
        keys.sort();
        assert_eq!(
            keys,
            ["density", "depth", "diameter", "flanks", "pattern"],
            "old sine keys dropped"
        );
        let p = Problem::from_toml_str(&toml::to_string(&doc).unwrap()).unwrap();
        assert_eq!(p.texture.spec.name(), "dimples");
    }

    #[test]
    fn setting_the_same_pattern_keeps_its_keys() {
        let mut doc = paper();
        set_field(&mut doc, "texture.pattern", toml::Value::from("sine")).unwrap();
        assert!(
            doc["texture"]
                .as_table()
                .unwrap()
                .contains_key("wavelength")
        );
    }

    #[test]
    fn creates_missing_tables_and_names_bad_paths() {
        let mut doc = toml::Table::new();
        set_field(&mut doc, "a.b.c", toml::Value::Integer(3)).unwrap();
        assert_eq!(doc["a"]["b"]["c"].as_integer(), Some(3));
        let err = set_field(&mut doc, "a.b.c.d", toml::Value::Integer(1)).unwrap_err();
        assert!(err.to_string().contains("a.b.c.d"), "{err}");
        let err = set_field(&mut doc, "a..b", toml::Value::Integer(1)).unwrap_err();
        assert!(err.to_string().contains("a..b"), "{err}");
    }
}
