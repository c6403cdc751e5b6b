//! Command-line contract of `cimt simulate` (docs/interface.md §8): outputs, keys, exit status.

use std::process::Command;

fn cimt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_cimt"))
}

/// Writes the problem file `source` to `target` with the `[solver]` keys `keys` set;
/// returns `target`.
fn with_solver_keys(
    source: &str,
    target: &std::path::Path,
    keys: &[(&str, toml::Value)],
) -> std::path::PathBuf {
    let mut doc: toml::Table = std::fs::read_to_string(source).unwrap().parse().unwrap();
    let solver = doc
        .get_mut("solver")
        .and_then(|v| v.as_table_mut())
        .unwrap();
    for (k, v) in keys {
        solver.insert((*k).into(), v.clone());
    }
    std::fs::write(target, toml::to_string(&doc).unwrap()).unwrap();
    target.to_path_buf()
}

/// The smooth paper case on a small grid (6 positions, 160 nodes) converges, prints one JSON
/// object with the contract's keys and writes every file the manifest lists.
#[test]
fn smooth_paper_case_writes_the_contract_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let out = cimt()
        .args([
            "simulate",
            "problems/paper-smooth.toml",
            "--positions",
            "6",
            "--nx",
            "160",
            "--quiet",
            "--json",
            "-o",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    for key in [
        "converged",
        "coupling_iterations",
        "residual_history",
        "mean_friction",
        "oloa_rms",
        "loa_rms",
        "dmf_max",
        "dmf_mean",
        "damping_at",
        "friction_at",
        "scuffing_safety_min",
        "seconds",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["converged"], true);
    let hist = v["residual_history"].as_array().unwrap();
    assert!(hist.last().unwrap().as_f64().unwrap() < 1e-5);
    assert_eq!(
        hist.len() as u64,
        v["coupling_iterations"].as_u64().unwrap()
    );
    // The mean mesh force equals the static force T / r_b1 within 1 % (friction moments
    // shift it slightly).
    let dmf = v["dmf_mean"].as_f64().unwrap();
    let f0 = v["static_force"].as_f64().unwrap();
    assert!((dmf - f0).abs() < 0.01 * f0, "{dmf} vs {f0}");
    // Friction changes sign through the pitch point (A before, E after).
    let mu = |p: &str| v["friction_at"][p].as_f64().unwrap();
    assert!(mu("A") < 0.0 && mu("E") > 0.0);
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("manifest.json")).unwrap())
            .unwrap();
    for f in manifest["files"].as_array().unwrap() {
        let name = f[0].as_str().unwrap();
        assert!(dir.path().join(name).is_file(), "missing {name}");
    }
    let ts = std::fs::read_to_string(dir.path().join("timeseries.csv")).unwrap();
    let header = ts.lines().next().unwrap();
    for col in [
        "time",
        "theta_p",
        "x_p",
        "F_T_1",
        "friction_1",
        "C_m_1",
        "C_m_2",
    ] {
        assert!(header.split(',').any(|c| c == col), "{col} not in {header}");
    }
    let pos = std::fs::read_to_string(dir.path().join("positions.csv")).unwrap();
    assert_eq!(pos.lines().count(), 7);
    // The discretisation object: smooth (no feature), estimated on 80 nodes, resolved.
    let d = &v["discretization"];
    assert_eq!(d["nodes"], 160);
    assert_eq!(d["coarse_nodes"], 80);
    assert_eq!(d["grid_rule"], "stated", "--nx 160");
    assert!(d["nodes_per_wavelength"].is_null(), "{d}");
    let (dx, dx_min) = (d["dx"].as_f64().unwrap(), d["dx_min"].as_f64().unwrap());
    assert!(dx >= dx_min && dx_min > 0.0, "{d}");
    let e = &d["error_estimate"];
    let max = e["max"].as_f64().unwrap();
    let (ef, eo) = (
        e["mean_friction"].as_f64().unwrap(),
        e["oloa_rms"].as_f64().unwrap(),
    );
    assert_eq!(max, ef.max(eo));
    assert!(max < 0.02, "{d}");
    assert_eq!(d["resolved"], true);
}

/// The smooth contact is second order, so the half-resolution estimate bounds the error:
/// the change from 160 to 320 nodes is within the estimate of the 160-node run (about a
/// quarter of it).
#[test]
fn smooth_error_estimate_bounds_the_change_under_refinement() {
    let dir = tempfile::tempdir().unwrap();
    let run = |nx: &str, out: &str| -> serde_json::Value {
        let o = cimt()
            .args(["simulate", "problems/paper-smooth.toml", "--positions", "6"])
            .args(["--nx", nx, "--quiet", "--json", "-o"])
            .arg(dir.path().join(out))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let coarse = run("160", "a");
    let fine = run("320", "b");
    for key in ["mean_friction", "oloa_rms"] {
        let (a, b) = (coarse[key].as_f64().unwrap(), fine[key].as_f64().unwrap());
        let change = (b - a).abs() / b.abs();
        let estimate = coarse["discretization"]["error_estimate"][key]
            .as_f64()
            .unwrap();
        assert!(
            change <= estimate,
            "{key}: 160 -> 320 changes by {change:.2e}, estimate at 160 {estimate:.2e}"
        );
    }
}

/// A textured run under-resolved on purpose (the paper case's 20 µm waves on 128 nodes): the
/// estimate is the relative change to the same run on 64 nodes (checked against that run),
/// the nodes per wavelength are 20 µm over the coarsest spacing, and the run says it is not
/// resolved.
#[test]
fn textured_run_reports_its_estimate_and_that_it_is_not_resolved() {
    let dir = tempfile::tempdir().unwrap();
    let run = |extra: &[&str], out: &str| -> serde_json::Value {
        let o = cimt()
            .args(["simulate", "problems/paper-case.toml", "--positions", "6"])
            .args(extra)
            .args(["--quiet", "--json", "-o"])
            .arg(dir.path().join(out))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let fine = run(&["--nx", "128"], "fine");
    let half = run(&["--nx", "64", "--no-error-estimate"], "half");
    let d = &fine["discretization"];
    assert!(half["discretization"]["error_estimate"].is_null());
    assert_eq!(d["coarse_nodes"], 64);
    for key in ["mean_friction", "oloa_rms"] {
        let (a, b) = (fine[key].as_f64().unwrap(), half[key].as_f64().unwrap());
        let expected = (a - b).abs() / a.abs();
        let got = d["error_estimate"][key].as_f64().unwrap();
        assert!(
            (got - expected).abs() <= 1e-12 * expected.max(1e-300),
            "{key}: {got} vs {expected}"
        );
    }
    let npw = d["nodes_per_wavelength"].as_f64().unwrap();
    let dx = d["dx"].as_f64().unwrap();
    assert!((npw - 20e-6 / dx).abs() < 1e-9 * npw, "{d}");
    assert!(npw < 8.0, "{d}");
    assert_eq!(d["resolved"], false);
    let warned = fine["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w.as_str().unwrap().starts_with("not resolved"));
    assert!(warned, "{}", fine["warnings"]);
}

/// The paper's printed 116 mm centre distance is rejected with exit status 2, naming the field.
#[test]
fn inconsistent_centre_distance_exits_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("problems/paper-case.toml")
        .unwrap()
        .replace("center_distance = 0.135", "center_distance = 0.116");
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, text).unwrap();
    let out = cimt()
        .arg("simulate")
        .arg(&path)
        .arg("-o")
        .arg(dir.path().join("out"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("gear.center_distance"), "{stderr}");
    // A contact problem is not a gear problem.
    let out = cimt()
        .args(["simulate", "problems/ball-on-disc-mourier.toml", "-o"])
        .arg(dir.path().join("out2"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("[contact]"));
}

/// `[solver] model = "strip"` runs the coupled loop on the strip model: the smooth paper case
/// (4 rows, 96 nodes, 4 positions) converges and its mean friction equals the line model's on
/// the same x grid within 1e-4 relative (a y-uniform strip is a line contact).
#[test]
fn strip_model_runs_and_matches_the_line_model_when_uniform() {
    let dir = tempfile::tempdir().unwrap();
    let strip = with_solver_keys(
        "problems/paper-smooth.toml",
        &dir.path().join("strip.toml"),
        &[
            ("model", toml::Value::String("strip".into())),
            ("ny", toml::Value::Integer(4)),
        ],
    );
    let run = |file: &std::path::Path, out: &str| -> serde_json::Value {
        let o = cimt()
            .arg("simulate")
            .arg(file)
            .args(["--positions", "4", "--nx", "96", "--quiet", "--json", "-o"])
            .arg(dir.path().join(out))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let vs = run(&strip, "strip");
    let vl = run(std::path::Path::new("problems/paper-smooth.toml"), "line");
    assert_eq!(vs["converged"], true);
    let (ms, ml) = (
        vs["mean_friction"].as_f64().unwrap(),
        vl["mean_friction"].as_f64().unwrap(),
    );
    eprintln!("mean friction strip {ms:.6} line {ml:.6}");
    assert!((ms / ml - 1.0).abs() < 1e-4, "{ms} vs {ml}");
}

/// The strip model's error estimate halves both axes (as `cimt ehl` and the optimizer do,
/// docs/model.md §11): the dimpled strip on 128 x 16 nodes (4 positions) reports
/// `coarse_nodes` 64 and `coarse_nodes_y` 8, and its estimate equals, to 1e-12, the relative
/// change of mean friction and OLOA RMS to the same run on 64 x 8 nodes.
#[test]
fn strip_error_estimate_halves_both_axes() {
    let dir = tempfile::tempdir().unwrap();
    let file = |nx: i64, ny: i64| {
        with_solver_keys(
            "problems/paper-dimples-strip.toml",
            &dir.path().join(format!("strip-{nx}x{ny}.toml")),
            &[
                ("nx", toml::Value::Integer(nx)),
                ("ny", toml::Value::Integer(ny)),
            ],
        )
    };
    let run = |file: &std::path::Path, extra: &[&str], out: &str| -> serde_json::Value {
        let o = cimt()
            .arg("simulate")
            .arg(file)
            .args(["--positions", "4", "--quiet", "--json"])
            .args(extra)
            .arg("-o")
            .arg(dir.path().join(out))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let fine = run(&file(128, 16), &[], "fine");
    let half = run(&file(64, 8), &["--no-error-estimate"], "half");
    let d = &fine["discretization"];
    assert_eq!(
        (d["nodes"].as_u64(), d["nodes_y"].as_u64()),
        (Some(128), Some(16)),
        "{d}"
    );
    assert_eq!(
        (d["coarse_nodes"].as_u64(), d["coarse_nodes_y"].as_u64()),
        (Some(64), Some(8)),
        "{d}"
    );
    for key in ["mean_friction", "oloa_rms"] {
        let (a, b) = (fine[key].as_f64().unwrap(), half[key].as_f64().unwrap());
        let expected = (a - b).abs() / a.abs();
        let got = d["error_estimate"][key].as_f64().unwrap();
        eprintln!("{key}: 128 x 16 {a:.6e}, 64 x 8 {b:.6e}, estimate {got:.3e}");
        assert!(
            (got - expected).abs() <= 1e-12 * expected.max(1e-300),
            "{key}: {got} vs {expected}"
        );
    }
}
