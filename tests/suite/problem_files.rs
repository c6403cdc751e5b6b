//! Problem files: the shipped files load, every numeric field is range-checked with its name in
//! the error, the involute consistency of the centre distance is enforced, unknown keys are
//! rejected by name, serialization round-trips, and no input makes the loader panic.

use std::path::PathBuf;

use cimt::CimtError;
use cimt::problem::{
    CENTER_DISTANCE_TOLERANCE, FIELD_RANGES, FieldRange, Flanks, PAPER_CASE_TOML, PerGear, Problem,
};
use cimt::texture::TextureSpec;
use proptest::prelude::*;
use toml::{Table, Value};

fn problems_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("problems")
}

fn shipped_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(problems_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// The field named by an `InvalidParameter` error, or a description of another error.
fn invalid_field(r: cimt::Result<Problem>) -> (String, String) {
    match r {
        Err(CimtError::InvalidParameter {
            field, expected, ..
        }) => (field, expected),
        Err(e) => (format!("<not InvalidParameter: {e}>"), String::new()),
        Ok(_) => ("<accepted>".to_string(), String::new()),
    }
}

fn parse_message(r: cimt::Result<Problem>) -> String {
    match r {
        Err(CimtError::Parse { message, .. }) => message,
        Err(e) => panic!("expected a parse error, got {e}"),
        Ok(_) => panic!("expected a parse error, the input was accepted"),
    }
}

fn paper_table() -> Table {
    PAPER_CASE_TOML.parse::<Table>().unwrap()
}

fn section<'a>(t: &'a mut Table, name: &str) -> &'a mut Table {
    t.entry(name.to_string())
        .or_insert_with(|| Value::Table(Table::new()))
        .as_table_mut()
        .unwrap()
}

fn load_table(t: &Table) -> cimt::Result<Problem> {
    Problem::from_toml_str(&toml::to_string(t).unwrap())
}

#[test]
fn every_shipped_problem_file_loads_and_validates() {
    let files = shipped_files();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for expected in [
        "paper-case.toml",
        "paper-case-1.toml",
        "paper-case-2.toml",
        "paper-case-3.toml",
        "paper-smooth.toml",
        "ball-on-disc-mourier.toml",
    ] {
        assert!(
            names.iter().any(|n| n == expected),
            "{expected} not shipped"
        );
    }
    for f in &files {
        let p = Problem::load(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        p.validate().unwrap();
    }
}

#[test]
fn paper_case_values_match_tables_1_and_2() {
    let p = Problem::load(problems_dir().join("paper-case.toml")).unwrap();
    assert_eq!(p, Problem::paper_case());
    let g = p.gear().unwrap();
    assert_eq!(g.teeth, [27, 33]);
    assert_eq!(g.module, 4.5e-3);
    assert_eq!(g.face_width, 45e-3);
    assert_eq!(g.center_distance, Some(0.135));
    let m = p.material().unwrap();
    assert_eq!(m.youngs_modulus, PerGear::Both(207e9));
    assert_eq!(m.poisson_ratio.pair(), [0.31, 0.31]);
    // E' = E/(1 - nu^2) for equal bodies: 207e9/(1 - 0.0961) = 229.0 GPa (docs/model.md §5:
    // 229 GPa).
    let e_red = p.reduced_modulus().unwrap();
    assert!(
        (e_red - 207e9 / (1.0 - 0.31f64 * 0.31)).abs() < 1e-3,
        "{e_red}"
    );
    assert!((e_red - 229.0e9).abs() < 0.05e9);
    assert_eq!(p.inertia().unwrap().moment_of_inertia, [5.4e-3, 7.8e-3]);
    assert_eq!(p.support().unwrap().damping_x.pair(), [6.53e3; 2]);
    let o = p.operating().unwrap();
    assert_eq!(
        (o.torque, o.speed_rpm, o.transmission_error),
        (500.0, 1000.0, 1e-6)
    );
    assert!((o.pinion_angular_speed() - 104.719_755_119_66).abs() < 1e-9);
    let l = &p.lubricant;
    assert_eq!(
        (l.viscosity, l.density, l.eyring_stress),
        (0.1, 886.0, 18.2e6)
    );
    assert_eq!(l.roelands_z(), 0.71);
    // alpha = z (ln eta0 + 9.67)/p0 = 0.71 (ln 0.1 + 9.67)/1.96e8 = 2.6688e-8 1/Pa.
    let alpha = 0.71 * (0.1f64.ln() + 9.67) / 1.96e8;
    assert!((l.pressure_viscosity_coeff() - alpha).abs() < 1e-20);
    assert!((alpha - 2.6688e-8).abs() < 1e-12);
    assert_eq!(l.boundary_friction, 0.1);
    assert_eq!(p.texture.flanks, Flanks::Both);
    assert_eq!(
        p.texture.spec,
        TextureSpec::Sine {
            rq: 1e-6,
            wavelength: 20e-6
        }
    );
    assert_eq!(p.solver.coupling_tolerance, 1e-5);
    // Geometry of the checks: a_w = a = 135 mm, eps = 1.65195 (evaluated separately).
    let c = g.geometry_check().unwrap();
    assert!((c.center_distance - 0.135).abs() < 1e-15);
    assert!((c.working_pressure_angle - 20f64.to_radians()).abs() < 1e-14);
    assert!(
        (c.contact_ratio - 1.651_955).abs() < 1e-6,
        "{}",
        c.contact_ratio
    );
    assert!(p.warnings().is_empty(), "{:?}", p.warnings());
}

#[test]
fn case_files_differ_from_the_paper_case_only_in_the_texture() {
    let base = Problem::paper_case();
    let expect = [
        (
            "paper-case-1.toml",
            TextureSpec::Random {
                rq: 1e-6,
                wavelength: 20e-6,
            },
        ),
        (
            "paper-case-2.toml",
            TextureSpec::Sine {
                rq: 1e-6,
                wavelength: 20e-6,
            },
        ),
        (
            "paper-case-3.toml",
            TextureSpec::SemiEllipse {
                rq: 1e-6,
                wavelength: 20e-6,
            },
        ),
        ("paper-smooth.toml", TextureSpec::Smooth),
    ];
    for (file, spec) in expect {
        let mut p = Problem::load(problems_dir().join(file)).unwrap();
        assert_eq!(p.texture.spec, spec, "{file}");
        p.texture = base.texture.clone();
        assert_eq!(
            p, base,
            "{file} differs from paper-case.toml outside [texture]"
        );
    }
}

#[test]
fn mourier_ball_on_disc_is_a_contact_problem() {
    let p = Problem::load(problems_dir().join("ball-on-disc-mourier.toml")).unwrap();
    assert!(p.is_contact_problem());
    assert!(p.gear.is_none() && p.inertia.is_none() && p.material.is_none());
    let c = p.contact().unwrap();
    assert_eq!(
        (c.radius, c.load, c.entrainment_speed),
        (12.5e-3, 15.0, 0.09)
    );
    assert_eq!(p.reduced_modulus().unwrap(), 110e9);
    assert_eq!(c.surface_speeds(), [0.09, 0.09]);
    // The stated z agrees with alpha p0/(ln mu0 + 9.67) = 0.52054 (the reference's value).
    let z = 22e-9 * 1.96e8 / (0.25f64.ln() + 9.67);
    assert!((z - 0.52054).abs() < 5e-6);
    assert!(p.solver.isothermal && p.solver.newtonian);
    // Asking a contact problem for its gear is an error naming the section.
    assert!(matches!(p.gear(), Err(CimtError::InvalidParameter { field, .. }) if field == "gear"));
}

#[test]
fn the_papers_116_mm_centre_distance_is_rejected_by_name() {
    let text = PAPER_CASE_TOML.replace("center_distance = 0.135", "center_distance = 0.116");
    assert_ne!(text, PAPER_CASE_TOML);
    let err = Problem::from_toml_str(&text).unwrap_err();
    let msg = err.to_string();
    match err {
        CimtError::InvalidParameter {
            field,
            value,
            expected,
        } => {
            assert_eq!(field, "gear.center_distance");
            assert!(value.contains("0.116"), "{value}");
            // a cos(alpha)/a_w = 135 cos 20 / 116 = 1.0936.
            assert!(expected.contains("1.0936 > 1"), "{expected}");
            assert!(expected.contains("135.000000 mm"), "{expected}");
            assert!(expected.contains("no profile shift"), "{expected}");
        }
        e => panic!("wrong error {e}"),
    }
    assert!(msg.contains("gear.center_distance"));
}

/// inv(a) = tan a - a, inverted by plain bisection (independent of the library's Newton).
fn alpha_w_by_bisection(y: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.5f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid.tan() - mid > y {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn a_shifted_pair_validates_with_its_working_centre_distance_only() {
    let (x1, x2) = (0.3, -0.1);
    let alpha = 20f64.to_radians();
    let inv_a = alpha.tan() - alpha;
    let alpha_w = alpha_w_by_bisection(inv_a + 2.0 * alpha.tan() * (x1 + x2) / 60.0);
    let a_w = 0.135 * alpha.cos() / alpha_w.cos();
    // x1 + x2 = 0.2 on 60 teeth moves the centre by about 0.2 m less a little: 135.88 mm.
    assert!(a_w > 0.135 && a_w < 0.135 + 0.2 * 4.5e-3, "{a_w}");
    let make = |a: f64| {
        let mut t = paper_table();
        let g = section(&mut t, "gear");
        g.insert(
            "profile_shift".into(),
            Value::Array(vec![Value::Float(x1), Value::Float(x2)]),
        );
        g.insert("center_distance".into(), Value::Float(a));
        t
    };
    let p = load_table(&make(a_w)).unwrap();
    let c = p.gear().unwrap().geometry_check().unwrap();
    assert!((c.center_distance - a_w).abs() < 1e-12 * a_w);
    assert!((c.working_pressure_angle - alpha_w).abs() < 1e-12);
    // Within the 1 µm tolerance: accepted; beyond it: rejected with the reachable value.
    assert!(load_table(&make(a_w + 0.5 * CENTER_DISTANCE_TOLERANCE)).is_ok());
    for wrong in [a_w + 5e-6, a_w - 5e-6, 0.135] {
        let (field, expected) = invalid_field(load_table(&make(wrong)));
        assert_eq!(field, "gear.center_distance", "a = {wrong}");
        let shown = format!("{:.6} mm", a_w * 1e3);
        assert!(expected.contains(&shown), "{expected} lacks {shown}");
    }
    // The message for a reachable centre distance names the shift sum it needs: for the
    // unshifted 135 mm with these shifts, x1 + x2 = 0.
    let (_, expected) = invalid_field(load_table(&make(0.135)));
    assert!(expected.contains("x1 + x2 = 0.000000") || expected.contains("x1 + x2 = -0.000000"));
    // Without a stated centre distance the shifted pair is accepted.
    let mut t = make(a_w);
    section(&mut t, "gear").remove("center_distance");
    assert!(load_table(&t).is_ok());
}

/// The table that a field's bad values are written into: the paper case, with a `[contact]`
/// section for contact fields and a texture of the right pattern for texture fields.
fn base_for(field: &str) -> Table {
    let mut t = paper_table();
    let (sec, key) = field.split_once('.').unwrap();
    if sec == "contact" {
        let c = section(&mut t, "contact");
        c.insert("kind".into(), Value::String("line".into()));
        c.insert("radius".into(), Value::Float(0.0114));
        c.insert("load".into(), Value::Float(1.95e5));
        c.insert("entrainment_speed".into(), Value::Float(2.18));
        c.insert("slide_roll_ratio".into(), Value::Float(0.1));
        c.insert("reduced_modulus".into(), Value::Float(229e9));
    }
    if sec == "texture" {
        let tex: &str = match key {
            "rq" | "wavelength" => "pattern = 'sine'\nrq = 1e-6\nwavelength = 2e-5",
            "diameter" | "depth" | "density" => {
                "pattern = 'dimples'\ndiameter = 5e-5\ndepth = 5e-6\ndensity = 0.2"
            }
            "major" | "minor" | "angle_deg" => {
                "pattern = 'elliptic-dimples'\nmajor = 8e-5\nminor = 4e-5\nangle_deg = 30.0\n\
                 depth = 5e-6\ndensity = 0.2"
            }
            "width" | "pitch" => "pattern = 'grooves'\nwidth = 2e-5\ndepth = 3e-6\npitch = 1e-4",
            "fractal_dimension" | "gamma" | "ridges" => {
                "pattern = 'fractal-wm'\nrq = 1e-6\nfractal_dimension = 2.4\ngamma = 1.5\n\
                 ridges = 10"
            }
            "hurst" | "rolloff_wavelength" | "long_cutoff" | "short_cutoff" => {
                "pattern = 'self-affine'\nrq = 1e-6\nhurst = 0.8\nrolloff_wavelength = 1e-4\n\
                 long_cutoff = 2e-4\nshort_cutoff = 4e-6"
            }
            "level" => "pattern = 'sierpinski'\nlevel = 3\ndepth = 2e-6",
            "radius" | "center_x" | "center_y" => {
                "pattern = 'mourier-dimple'\nradius = 1.55e-5\ndepth = 1.75e-7\n\
                 center_x = -4e-4\ncenter_y = 0.0"
            }
            other => panic!("no texture base for texture.{other}"),
        };
        let mut table: Table = tex.parse().unwrap();
        table.insert("flanks".into(), Value::String("both".into()));
        t.insert("texture".into(), Value::Table(table));
    }
    t
}

/// Values outside the range: beyond each end (the end itself when it is open) and non-finite.
fn bad_values(r: &FieldRange) -> Vec<f64> {
    let step = |v: f64| {
        if r.integer {
            1.0
        } else {
            v.abs().max(1.0) * 1e-3
        }
    };
    let below = if r.min_inclusive {
        r.min - step(r.min)
    } else {
        r.min
    };
    let above = if r.max_inclusive {
        r.max + step(r.max)
    } else {
        r.max
    };
    let mut v = vec![above];
    // Integer fields are unsigned in the schema: a negative count is a parse (type) error.
    if !(r.integer && below < 0.0) {
        v.push(below);
    }
    if !r.integer {
        v.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
    }
    v
}

fn number(r: &FieldRange, v: f64) -> Value {
    if r.integer {
        Value::Integer(v as i64)
    } else {
        Value::Float(v)
    }
}

#[test]
fn every_numeric_field_is_range_checked_by_name() {
    let mut checked = 0;
    for r in FIELD_RANGES {
        let (sec, key) = r.field.split_once('.').unwrap();
        let base = base_for(r.field);
        assert!(load_table(&base).is_ok(), "base for {} is invalid", r.field);
        let existing = base
            .get(sec)
            .and_then(|s| s.get(key))
            .cloned()
            .unwrap_or(Value::Float(f64::NAN));
        for bad in bad_values(r) {
            // As a scalar (or, for pair fields, in each element of the pair).
            let mut variants: Vec<(Value, String)> = Vec::new();
            match &existing {
                Value::Array(items) => {
                    for i in 0..items.len() {
                        let mut items = items.clone();
                        items[i] = number(r, bad);
                        variants.push((Value::Array(items), format!("{}[{i}]", r.field)));
                    }
                }
                scalar => {
                    variants.push((number(r, bad), r.field.to_string()));
                    let per_gear = ["material.", "support."]
                        .iter()
                        .any(|p| r.field.starts_with(p));
                    if per_gear {
                        variants.push((
                            Value::Array(vec![scalar.clone(), number(r, bad)]),
                            format!("{}[1]", r.field),
                        ));
                    }
                }
            }
            for (value, name) in variants {
                let mut t = base.clone();
                section(&mut t, sec).insert(key.to_string(), value.clone());
                let (field, expected) = invalid_field(load_table(&t));
                assert_eq!(field, name, "{} = {value}", r.field);
                assert_eq!(expected, r.describe(), "{} = {value}", r.field);
                checked += 1;
            }
        }
        // An inclusive end is accepted by the range check (another check may still object).
        for (inclusive, end) in [(r.min_inclusive, r.min), (r.max_inclusive, r.max)] {
            if inclusive && !(r.integer && end > 1e9) {
                let mut t = base.clone();
                let value = match &existing {
                    Value::Array(items) => {
                        Value::Array(items.iter().map(|_| number(r, end)).collect())
                    }
                    _ => number(r, end),
                };
                section(&mut t, sec).insert(key.to_string(), value);
                let (_, expected) = invalid_field(load_table(&t));
                assert_ne!(expected, r.describe(), "{} = {end} is inside", r.field);
            }
        }
    }
    assert!(checked > 4 * FIELD_RANGES.len(), "{checked}");
}

/// Every numeric leaf of `v` (numbers, and arrays of numbers as one leaf) with its path.
fn numeric_leaves(prefix: &str, v: &Value, out: &mut Vec<String>) {
    match v {
        Value::Table(t) => {
            for (k, v) in t {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                numeric_leaves(&p, v, out);
            }
        }
        Value::Array(items) if items.iter().all(|i| i.is_integer() || i.is_float()) => {
            out.push(prefix.to_string())
        }
        Value::Integer(_) | Value::Float(_) => out.push(prefix.to_string()),
        _ => {}
    }
}

#[test]
fn no_numeric_field_escapes_the_range_table() {
    // The paper case with every optional key set, a contact section, and each texture pattern.
    let mut docs = Vec::new();
    for tex_field in [
        "texture.rq",
        "texture.diameter",
        "texture.major",
        "texture.width",
        "texture.gamma",
        "texture.hurst",
        "texture.level",
        "texture.radius",
        "contact.radius",
    ] {
        let mut t = base_for(tex_field);
        let l = section(&mut t, "lubricant");
        l.insert(
            "pressure_viscosity_coeff".into(),
            Value::Float(0.71 * (0.1f64.ln() + 9.67) / 1.96e8),
        );
        l.insert("limiting_shear_coeff".into(), Value::Float(0.08));
        let s0 = 0.042 * (313.15 - 138.0) / (0.1f64.ln() + 9.67);
        l.insert("roelands_s0".into(), Value::Float(s0));
        l.insert("limiting_shear_stress".into(), Value::Float(5e7));
        let solver = section(&mut t, "solver");
        solver.insert("mesh_damping_ratio".into(), Value::Float(0.05));
        solver.insert("pressure_tolerance".into(), Value::Float(1e-9));
        solver.insert("load_tolerance".into(), Value::Float(1e-4));
        solver.insert("ehl_max_iterations".into(), Value::Integer(80));
        solver.insert("nx".into(), Value::Integer(1024));
        solver.insert("ny".into(), Value::Integer(24));
        docs.push(t);
    }
    // Chevrons too (same fields as grooves).
    let mut t = paper_table();
    t.insert(
        "texture".into(),
        Value::Table(
            "pattern = 'chevrons'\nwidth = 2e-5\ndepth = 3e-6\npitch = 1e-4\nrq = 1e-6"
                .parse()
                .unwrap(),
        ),
    );
    docs.push(t);
    let mut seen = std::collections::BTreeSet::new();
    for t in &docs {
        // Serialize the parsed problem: this writes every key, defaults included.
        let p = load_table(t).unwrap();
        let full: Table = p.to_toml_string().unwrap().parse().unwrap();
        let mut leaves = Vec::new();
        numeric_leaves("", &Value::Table(full), &mut leaves);
        for leaf in leaves {
            assert!(
                FIELD_RANGES.iter().any(|r| r.field == leaf),
                "numeric field {leaf} has no entry in FIELD_RANGES"
            );
            seen.insert(leaf);
        }
    }
    // And every range entry is a real field.
    for r in FIELD_RANGES {
        assert!(
            seen.contains(r.field),
            "{} is not a field of any problem",
            r.field
        );
    }
}

#[test]
fn cross_field_conditions_name_the_field() {
    let cases: Vec<(&str, &str, &str, Value)> = vec![
        // Roelands z and alpha both given but inconsistent (z = 0.71 implies 2.67e-8).
        (
            "lubricant.pressure_viscosity_coeff",
            "lubricant",
            "pressure_viscosity_coeff",
            Value::Float(2.0e-8),
        ),
        (
            "lubricant.scuffing_temperature",
            "lubricant",
            "scuffing_temperature",
            Value::Float(300.0),
        ),
        (
            "lubricant.temperature_viscosity_coeff",
            "lubricant",
            "roelands_s0",
            Value::Float(2.0),
        ),
        (
            "solver.transient_periods",
            "solver",
            "transient_periods",
            // equal to the default solver.mesh_periods = 400: no period left for the steady state
            Value::Integer(400),
        ),
        // h_a* = 0.5 on the paper pair: eps = 0.83 < 1 (rough estimate: half the 1.65).
        (
            "gear.contact_ratio",
            "gear",
            "addendum_coeff",
            Value::Float(0.5),
        ),
        // h_a* = 2 on the paper pair: the pinion tip is pointed (inv(alpha_a) = 0.0900 exceeds
        // pi/(2 z) + inv(alpha) = 0.0731, evaluated separately).
        (
            "gear.profile_shift[0]",
            "gear",
            "addendum_coeff",
            Value::Float(2.0),
        ),
        // Shifts so negative that inv(alpha_w) < 0.
        (
            "gear.profile_shift",
            "gear",
            "profile_shift",
            Value::Array(vec![Value::Float(-1.0), Value::Float(-1.0)]),
        ),
    ];
    for (expect, sec, key, value) in cases {
        let mut t = paper_table();
        section(&mut t, "gear").remove("center_distance");
        section(&mut t, sec).insert(key.into(), value.clone());
        let (field, msg) = invalid_field(load_table(&t));
        assert_eq!(field, expect, "{sec}.{key} = {value}: {msg}");
    }
    // A value derived from a given one must be plausible, and the error names the given key:
    // eta0 = 10 Pa s, z = 1.9 implies alpha = 1.9 (ln 10 + 9.67)/1.96e8 = 1.16e-7 > 1e-7.
    let mut t = paper_table();
    let l = section(&mut t, "lubricant");
    l.insert("viscosity".into(), Value::Float(10.0));
    l.insert("roelands_z".into(), Value::Float(1.9));
    let (field, msg) = invalid_field(load_table(&t));
    assert_eq!(field, "lubricant.roelands_z", "{msg}");
    assert!(
        msg.contains("lubricant.pressure_viscosity_coeff = 1.16"),
        "{msg}"
    );
    // x1 = 1.5 on 27 teeth: the tip is not pointed but thin (0.03 mm < 0.25 m): a warning.
    let mut t = paper_table();
    let g = section(&mut t, "gear");
    g.remove("center_distance");
    g.insert(
        "profile_shift".into(),
        Value::Array(vec![Value::Float(1.5), Value::Float(-1.0)]),
    );
    let p = load_table(&t).unwrap();
    let w = p.warnings();
    assert!(w.iter().any(|m| m.contains("pinion tip is thin")), "{w:?}");
    // x2 = -1 on 33 teeth is below the undercut limit 1 - 33 sin^2(20 deg)/2 = -0.930.
    assert!(
        w.iter()
            .any(|m| m.contains("profile_shift[1]") && m.contains("undercut")),
        "{w:?}"
    );
    assert_eq!(w.len(), 2, "{w:?}");
    // Involute interference: an 8-tooth pinion with a 100-tooth gear, unshifted.
    let mut t = paper_table();
    let g = section(&mut t, "gear");
    g.remove("center_distance");
    g.insert(
        "teeth".into(),
        Value::Array(vec![Value::Integer(8), Value::Integer(100)]),
    );
    let (field, msg) = invalid_field(load_table(&t));
    assert_eq!(field, "gear.addendum_coeff", "{msg}");
    assert!(msg.contains("interference"), "{msg}");
    // Tip hits the mating root: zero clearance and a positive shift sum.
    let mut t = paper_table();
    let g = section(&mut t, "gear");
    g.remove("center_distance");
    g.insert("clearance_coeff".into(), Value::Float(0.0));
    g.insert(
        "profile_shift".into(),
        Value::Array(vec![Value::Float(0.5), Value::Float(0.5)]),
    );
    let (field, msg) = invalid_field(load_table(&t));
    assert_eq!(field, "gear.clearance_coeff", "{msg}");
}

#[test]
fn missing_sections_are_named() {
    for sec in ["gear", "material", "inertia", "support", "operating"] {
        let mut t = paper_table();
        t.remove(sec);
        let (field, _) = invalid_field(load_table(&t));
        assert_eq!(field, sec);
    }
    // A contact problem needs [material] unless E' is given and the run is isothermal.
    let text = std::fs::read_to_string(problems_dir().join("ball-on-disc-mourier.toml")).unwrap();
    let mut t: Table = text.parse().unwrap();
    section(&mut t, "contact").remove("reduced_modulus");
    assert_eq!(invalid_field(load_table(&t)).0, "material");
    let mut t: Table = text.parse().unwrap();
    section(&mut t, "solver").insert("isothermal".into(), Value::Boolean(false));
    assert_eq!(invalid_field(load_table(&t)).0, "material");
    // [lubricant] is always required: a parse error naming it.
    let mut t = paper_table();
    t.remove("lubricant");
    let msg = parse_message(load_table(&t));
    assert!(msg.contains("lubricant"), "{msg}");
}

#[test]
fn unknown_keys_and_sections_are_rejected_by_name() {
    let cases = [
        ("module = 4.5e-3", "modul = 4.5e-3", "modul"),
        ("wavelength = 20.0e-6", "wavelenght = 20.0e-6", "wavelenght"),
        (
            "viscosity = 0.10",
            "viscosity = 0.10\nviscosty = 0.1",
            "viscosty",
        ),
        ("[solver]", "[solver]\nmax_iteration = 3", "max_iteration"),
        (
            "[inertia]",
            "[inertias]\nmass = [1.0, 1.0]\n[inertia]",
            "inertias",
        ),
        (
            "mass = [2.89, 3.02]",
            "mass = [2.89, 3.02]\nmasses = 1.0",
            "masses",
        ),
        ("flanks = \"both\"", "flanks = \"left\"", "flanks"),
        ("pattern = \"sine\"", "pattern = \"sinus\"", "sinus"),
        // A per-gear value with three entries.
        (
            "density = 7850.0",
            "density = [7850.0, 7850.0, 7850.0]",
            "two numbers",
        ),
    ];
    for (from, to, needle) in cases {
        let text = PAPER_CASE_TOML.replacen(from, to, 1);
        assert_ne!(text, PAPER_CASE_TOML, "{from}");
        let msg = parse_message(Problem::from_toml_str(&text));
        assert!(msg.contains(needle), "`{needle}` not in: {msg}");
        assert!(msg.contains("line"), "no location in: {msg}");
    }
}

#[test]
fn per_gear_values_accept_a_number_or_a_pair() {
    let text = PAPER_CASE_TOML
        .replace(
            "youngs_modulus = 207.0e9",
            "youngs_modulus = [207.0e9, 200e9]",
        )
        .replace("poisson_ratio = 0.31", "poisson_ratio = [0.31, 0.29]")
        .replace("stiffness_x = 5.82e8", "stiffness_x = [5.82e8, 6e8]")
        .replace("density = 7850.0", "density = 7850")
        .replace("specific_heat = 470.0", "specific_heat = [470, 460.5]");
    let p = Problem::from_toml_str(&text).unwrap();
    let m = p.material().unwrap();
    assert_eq!(m.youngs_modulus, PerGear::Each([207e9, 200e9]));
    assert_eq!(m.density, PerGear::Both(7850.0));
    assert_eq!(m.specific_heat, PerGear::Each([470.0, 460.5]));
    assert_eq!(p.support().unwrap().stiffness_x.gear(), 6e8);
    // 2/E' = (1 - 0.31^2)/207e9 + (1 - 0.29^2)/200e9.
    let e = 2.0 / ((1.0 - 0.31f64.powi(2)) / 207e9 + (1.0 - 0.29f64.powi(2)) / 200e9);
    assert!((m.reduced_modulus() - e).abs() < 1e-6 * e);
    assert_eq!(
        Problem::from_toml_str(&p.to_toml_string().unwrap()).unwrap(),
        p
    );
}

#[test]
fn serialization_round_trips_for_every_shipped_file() {
    for f in shipped_files() {
        let p = Problem::load(&f).unwrap();
        let s = p.to_toml_string().unwrap();
        let back =
            Problem::from_toml_str(&s).unwrap_or_else(|e| panic!("{}: {e}\n{s}", f.display()));
        assert_eq!(back, p, "{}", f.display());
        assert_eq!(back.to_toml_string().unwrap(), s, "{}", f.display());
    }
    // A problem with many non-default choices, including a 2-D texture on one flank.
    let text = PAPER_CASE_TOML.replacen(
        "pattern = \"sine\"\nrq = 1.0e-6                 # Rq = 1.0 um (section 4.1, Figs. 9-10; Table 1 lists 0.5 um)\nwavelength = 20.0e-6        # L = 20 um\nflanks = \"both\"",
        "pattern = \"dimples\"\ndiameter = 5e-5\ndepth = 5e-6\ndensity = 0.2\nlayout = \"hexagonal\"\nflanks = \"gear\"",
        1,
    );
    assert_ne!(text, PAPER_CASE_TOML);
    let p = Problem::from_toml_str(&text).unwrap();
    assert_eq!(p.texture.flanks, Flanks::Gear);
    assert_eq!(
        Problem::from_toml_str(&p.to_toml_string().unwrap()).unwrap(),
        p
    );
}

#[test]
fn load_reports_a_missing_file_as_io() {
    let r = Problem::load(problems_dir().join("no-such-file.toml"));
    assert!(matches!(r, Err(CimtError::Io { .. })));
}

/// `docs/interface.md` §12 carries the range table of the code verbatim, so the document that
/// users read cannot drift from the bounds the validation applies.
#[test]
fn interface_doc_lists_the_accepted_ranges() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("docs/interface.md");
    let doc = std::fs::read_to_string(&path).unwrap();
    let table = cimt::problem::ranges_markdown();
    assert!(
        doc.contains(&table),
        "{} is out of date: replace its range table by\n{table}",
        path.display()
    );
}

#[test]
fn a_missing_problem_file_prints_its_os_error_once() {
    let path = problems_dir().join("no-such-file.toml");
    let e = Problem::load(&path).unwrap_err();
    let os = std::fs::read(&path).unwrap_err().to_string();
    let chain = format!("{:#}", anyhow::Error::from(e));
    assert_eq!(chain.matches(&os).count(), 1, "{chain}");
    assert!(chain.contains("no-such-file.toml"), "{chain}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(s in "[\\[\\]a-z_=.0-9\"' \\n#-]{0,200}") {
        let _ = Problem::from_toml_str(&s);
    }

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = Problem::from_toml_str(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn truncated_paper_case_never_panics(cut in 0usize..PAPER_CASE_TOML.len()) {
        let mut end = cut;
        while !PAPER_CASE_TOML.is_char_boundary(end) {
            end -= 1;
        }
        let _ = Problem::from_toml_str(&PAPER_CASE_TOML[..end]);
    }

    #[test]
    fn mutated_paper_case_never_panics(
        pos in 0usize..PAPER_CASE_TOML.len(),
        byte in prop::sample::select(b"0123456789.-+eE[]=\"#\n ,x".to_vec()),
    ) {
        let mut bytes = PAPER_CASE_TOML.as_bytes().to_vec();
        bytes[pos] = byte;
        let _ = Problem::from_toml_str(&String::from_utf8_lossy(&bytes));
    }
}

/// The cavitation model of an area solve follows the texture unless `[solver] cavitation`
/// says otherwise: mass-conserving (JFO) for a texture that varies across the face (the
/// shipped dimple strip, inclined grooves), the Reynolds condition for a profile (the paper
/// case's sine, grooves across the rolling direction), a smooth flank and `--smooth`; an
/// explicit choice wins either way and survives the round trip through TOML.
#[test]
fn cavitation_follows_the_texture_unless_stated() {
    use cimt::lubrication::area::Cavitation::{MassConserving, Reynolds};
    let dimples = Problem::load(problems_dir().join("paper-dimples-strip.toml")).unwrap();
    assert_eq!(dimples.solver.cavitation, None);
    let spec = &dimples.texture.spec;
    assert_eq!(dimples.solver.cavitation_for(spec, true), MassConserving);
    assert_eq!(dimples.solver.cavitation_for(spec, false), Reynolds);
    let sine = Problem::load(problems_dir().join("paper-case.toml")).unwrap();
    assert_eq!(
        sine.solver.cavitation_for(&sine.texture.spec, true),
        Reynolds
    );
    let smooth = Problem::load(problems_dir().join("paper-smooth.toml")).unwrap();
    assert_eq!(
        smooth.solver.cavitation_for(&smooth.texture.spec, true),
        Reynolds
    );
    let grooves = |angle: f64| TextureSpec::Grooves {
        width: 20e-6,
        depth: 1e-6,
        pitch: 80e-6,
        angle_deg: angle,
        rq: None,
    };
    assert_eq!(sine.solver.cavitation_for(&grooves(0.0), true), Reynolds);
    assert_eq!(
        sine.solver.cavitation_for(&grooves(30.0), true),
        MassConserving
    );
    // Stated: the file's choice, whatever the texture.
    let text = std::fs::read_to_string(problems_dir().join("paper-dimples-strip.toml"))
        .unwrap()
        .replacen("[solver]\n", "[solver]\ncavitation = \"reynolds\"\n", 1);
    let stated = Problem::from_toml_str(&text).unwrap();
    assert_eq!(stated.solver.cavitation, Some(Reynolds));
    assert_eq!(
        stated.solver.cavitation_for(&stated.texture.spec, true),
        Reynolds
    );
    let back = Problem::from_toml_str(&stated.to_toml_string().unwrap()).unwrap();
    assert_eq!(back.solver.cavitation, Some(Reynolds));
    let text = PAPER_CASE_TOML.replacen(
        "model = \"line\"",
        "model = \"strip\"\ncavitation = \"mass-conserving\"",
        1,
    );
    assert_ne!(text, PAPER_CASE_TOML);
    let stated = Problem::from_toml_str(&text).unwrap();
    assert_eq!(
        stated.solver.cavitation_for(&stated.texture.spec, true),
        MassConserving
    );
}
