//! Command-line contract of `cimt contact`: a periodic sinusoid (Westergaard) through the CLI,
//! and exit status 1 with `"converged": false` when the solver runs out of iterations.

use std::f64::consts::PI;
use std::process::Command;

fn cimt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_cimt"))
}

/// Writes a periodic sinusoid (one period of 20 µm on 256 points, 16 rows) and returns its path.
fn sine_map(dir: &std::path::Path, rq: f64) -> String {
    let p = dir.join("sine.npy");
    let p = p.to_str().unwrap().to_string();
    let st = cimt()
        .args([
            "texture",
            "--pattern",
            "sine",
            "--nx",
            "256",
            "--ny",
            "16",
            "--dx",
            "7.8125e-8",
        ])
        .args(["--rq", &rq.to_string(), "--wavelength", "20e-6", "-o", &p])
        .status()
        .unwrap();
    assert!(st.success());
    p
}

#[test]
fn periodic_sinusoid_follows_westergaard_through_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let rq = 10e-9;
    let map = sine_map(dir.path(), rq);
    let (e, nu, l) = (210e9, 0.3, 20e-6);
    // Johnson's combined modulus of two equal steel bodies: 1/E* = 2 (1 - nu^2) / E.
    let e_star = e / (2.0 * (1.0 - nu * nu));
    let g = rq * 2f64.sqrt();
    let p_star = PI * e_star * g / l;
    for ratio in [0.1, 0.25, 0.5, 0.9] {
        let out = cimt()
            .args([
                "contact",
                &map,
                "--modulus",
                "210e9",
                "--poisson",
                "0.3",
                "--periodic",
            ])
            .args(["--pressure", &(ratio * p_star).to_string(), "--json"])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let fraction = v["contact_area_fraction"].as_f64().unwrap();
        // p / p* = sin^2(pi a / L), contact fraction 2a / L; within 1 % of L.
        let expected = 2.0 * ratio.sqrt().asin() / PI;
        assert!(
            (fraction - expected).abs() < 0.01,
            "p/p* = {ratio}: fraction {fraction}, Westergaard {expected}"
        );
        assert_eq!(v["converged"], serde_json::Value::Bool(true));
    }
}

#[test]
fn non_convergence_exits_1_and_still_prints_the_json() {
    let dir = tempfile::tempdir().unwrap();
    let map = sine_map(dir.path(), 1e-6);
    let out = cimt()
        .args([
            "contact",
            &map,
            "--modulus",
            "210e9",
            "--poisson",
            "0.3",
            "--periodic",
        ])
        .args(["--pressure", "24.4e6", "--tolerance", "1e-300", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["converged"], serde_json::Value::Bool(false));
    assert!(v["residual"].as_f64().unwrap() > 1e-300);
}

#[test]
fn bad_contact_input_exits_2_naming_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let map = sine_map(dir.path(), 1e-6);
    for (flag, value) in [
        ("--modulus", "-1"),
        ("--poisson", "0.7"),
        ("--pressure", "0"),
    ] {
        let mut args = vec![
            "contact",
            map.as_str(),
            "--modulus",
            "210e9",
            "--poisson",
            "0.3",
        ];
        args.extend(["--pressure", "1e6"]);
        let i = args.iter().position(|a| *a == flag).unwrap();
        args[i + 1] = value;
        let out = cimt().args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{flag} {value}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(flag), "{flag}: {err}");
    }
}
