//! Command-line contract of `cimt mesh` and `cimt dynamics` on the shipped paper case.

use std::process::Command;

fn cimt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_cimt"))
}

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

#[test]
fn mesh_report_of_the_paper_case() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("k.csv");
    let out = cimt()
        .args(["mesh", "problems/paper-case.toml", "--json", "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    let v = json(&out);
    // Contact ratio from the textbook formula, computed independently here.
    let (m, z1, z2, alpha) = (4.5e-3_f64, 27.0, 33.0, 20f64.to_radians());
    let (r1, r2) = (m * z1 / 2.0, m * z2 / 2.0);
    let (ra1, ra2) = (r1 + m, r2 + m);
    let (rb1, rb2) = (r1 * alpha.cos(), r2 * alpha.cos());
    let a = r1 + r2;
    let g = (ra1 * ra1 - rb1 * rb1).sqrt() + (ra2 * ra2 - rb2 * rb2).sqrt() - a * alpha.sin();
    let eps = g / (std::f64::consts::PI * m * alpha.cos());
    let got = v["contact_ratio"].as_f64().unwrap();
    assert!((got - eps).abs() < 1e-9, "contact ratio {got} vs {eps}");
    assert!((v["center_distance"].as_f64().unwrap() - 0.135).abs() < 1e-12);
    // Sliding speed vanishes at the pitch point and has opposite signs at A and E.
    let us = |p: &str| v["points"][p]["sliding_speed"].as_f64().unwrap();
    assert!(us("C").abs() < 1e-9);
    assert!(us("A") * us("E") < 0.0);
    // Mesh stiffness per face width within the ISO 6336 band of docs/model.md §3 (factor 2 of
    // 20 N/(mm µm)).
    let k_mean = v["stiffness"]["mesh_mean"].as_f64().unwrap() / 45.0 / 1e6;
    assert!(
        (10.0..40.0).contains(&k_mean),
        "c_gamma = {k_mean} N/(mm µm)"
    );
    let table = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(table.lines().next(), Some("angle,s,k1,k2,k_mesh"));
    assert_eq!(table.lines().count(), 201);
}

#[test]
fn dry_dynamics_run_writes_its_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let out = cimt()
        .args(["dynamics", "problems/paper-case.toml", "--json", "-o"])
        .arg(dir.path())
        .output()
        .unwrap();
    let v = json(&out);
    assert_eq!(v["converged"], serde_json::Value::Bool(true));
    // The mean dynamic mesh force equals the static load T / r_b1 (friction moves it < 1 %).
    let rb1 = 4.5e-3 * 27.0 / 2.0 * 20f64.to_radians().cos();
    let static_force = 500.0 / rb1;
    let mean = v["dmf_mean"].as_f64().unwrap();
    assert!(
        (mean / static_force - 1.0).abs() < 0.01,
        "{mean} vs {static_force}"
    );
    assert!(v["oloa_rms"].as_f64().unwrap() > 0.0);
    for f in [
        "summary.json",
        "timeseries.csv",
        "mesh_force.png",
        "oloa.svg",
        "dte.png",
    ] {
        assert!(dir.path().join(f).exists(), "{f} missing");
    }
    let ts = std::fs::read_to_string(dir.path().join("timeseries.csv")).unwrap();
    assert!(ts.starts_with("time,phase,theta_p,theta_g,x_p,y_p,x_g,y_g"));
}

#[test]
fn the_papers_116_mm_centre_distance_exits_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("problems/paper-case.toml")
        .unwrap()
        .replace("center_distance = 0.135", "center_distance = 0.116");
    let p = dir.path().join("bad.toml");
    std::fs::write(&p, text).unwrap();
    let runs = [
        cimt().arg("mesh").arg(&p).output().unwrap(),
        cimt()
            .arg("dynamics")
            .arg(&p)
            .arg("-o")
            .arg(dir.path().join("o"))
            .output()
            .unwrap(),
    ];
    for out in runs {
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("gear.center_distance"), "{err}");
    }
    assert!(
        !dir.path().join("o").exists(),
        "nothing is written for a bad problem"
    );
}
