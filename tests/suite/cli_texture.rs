//! Command-line contract of `cimt texture` and `cimt stats` (docs/interface.md §2–3, §14):
//! outputs, sidecar, determinism and exit status 2 with the flag named for bad input.

use std::path::Path;
use std::process::Command;

fn cimt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_cimt"))
}

fn run_ok(args: &[&str]) -> String {
    let out = cimt().args(args).output().expect("run cimt");
    assert!(
        out.status.success(),
        "cimt {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8 stdout")
}

/// Runs a command that must fail with status 2 and returns its standard error.
fn run_bad(args: &[&str]) -> String {
    let out = cimt().args(args).output().expect("run cimt");
    assert_eq!(out.status.code(), Some(2), "cimt {args:?}: expected exit 2");
    String::from_utf8(out.stderr).expect("utf-8 stderr")
}

#[test]
fn sine_texture_stats_match_the_analytic_values() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("sine.npy");
    let map = map.to_str().unwrap();
    run_ok(&[
        "texture",
        "--pattern",
        "sine",
        "--nx",
        "640",
        "--ny",
        "1",
        "--dx",
        "0.3125e-6",
        "--rq",
        "1e-6",
        "--wavelength",
        "20e-6",
        "-o",
        map,
    ]);
    let json = run_ok(&["stats", map, "--dx", "0.3125e-6", "--json"]);
    let v: serde_json::Value = serde_json::from_str(json.trim()).expect("one JSON object");
    let sq = v["sq"].as_f64().unwrap();
    let sku = v["sku"].as_f64().unwrap();
    let sdq = v["sdq"].as_f64().unwrap();
    // Rq exact; sine kurtosis 1.5; Sdq = 2 pi Rq / L (64 points per period).
    assert!((sq - 1e-6).abs() < 1e-6 * 1e-12, "sq = {sq}");
    assert!((sku - 1.5).abs() < 1.5e-6, "sku = {sku}");
    let sdq_exact = 2.0 * std::f64::consts::PI * 1e-6 / 20e-6;
    assert!((sdq - sdq_exact).abs() < 1e-6 * sdq_exact, "sdq = {sdq}");
    assert_eq!(v["nx"].as_u64(), Some(640));
}

#[test]
fn same_seed_gives_identical_files_and_other_seeds_differ() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = Vec::new();
    for (name, seed) in [("a.x3p", "7"), ("b.x3p", "7"), ("c.x3p", "8")] {
        let p = dir.path().join(name);
        run_ok(&[
            "texture",
            "--pattern",
            "random",
            "--nx",
            "256",
            "--ny",
            "8",
            "--dx",
            "1e-6",
            "--rq",
            "1e-6",
            "--wavelength",
            "20e-6",
            "--seed",
            seed,
            "-o",
            p.to_str().unwrap(),
        ]);
        bytes.push(std::fs::read(&p).unwrap());
    }
    assert_eq!(bytes[0], bytes[1], "same seed, same bytes");
    assert_ne!(bytes[0], bytes[2], "different seed, different map");
}

#[test]
fn every_export_format_is_written_and_read_back() {
    let dir = tempfile::tempdir().unwrap();
    for ext in ["npy", "csv", "png", "x3p"] {
        let p = dir.path().join(format!("dimples.{ext}"));
        let p = p.to_str().unwrap();
        run_ok(&[
            "texture",
            "--pattern",
            "dimples",
            "--nx",
            "200",
            "--ny",
            "200",
            "--dx",
            "1e-6",
            "--diameter",
            "40e-6",
            "--depth",
            "3e-6",
            "--density",
            "0.2",
            "-o",
            p,
        ]);
        let v: serde_json::Value =
            serde_json::from_str(run_ok(&["stats", p, "--dx", "1e-6", "--json"]).trim()).unwrap();
        // Depth is kept (no --rq): the lowest point is 3 µm below the highest one (png to
        // within its 16-bit quantization step).
        let sz = v["sz"].as_f64().unwrap();
        assert!((sz - 3e-6).abs() < 3e-6 / 65535.0 * 2.0, "{ext}: sz = {sz}");
    }
}

#[test]
fn bad_input_exits_2_and_names_the_flag() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.npy");
    let out = out.to_str().unwrap();
    let base = ["texture", "--nx", "256", "--dx", "1e-6", "-o", out];
    let cases: &[(&[&str], &str)] = &[
        (
            &["--pattern", "sine", "--wavelength", "-20e-6"],
            "--wavelength",
        ),
        (&["--pattern", "sine", "--rq", "0"], "--rq"),
        (
            &["--pattern", "sine", "--wavelength", "1.5e-6"],
            "--wavelength",
        ),
        (&["--pattern", "knurled"], "--pattern"),
    ];
    for (extra, flag) in cases {
        let mut args: Vec<&str> = base.to_vec();
        args.extend_from_slice(extra);
        let err = run_bad(&args);
        assert!(
            err.contains(flag),
            "{extra:?}: stderr does not name {flag}: {err}"
        );
    }
    let err = run_bad(&[
        "texture",
        "--pattern",
        "sine",
        "--nx",
        "64",
        "--dx",
        "1e-6",
        "-o",
        "/nonexistent-dir/x/t.npy",
    ]);
    assert!(err.contains("--output"), "unwritable output: {err}");
    assert!(!Path::new("/nonexistent-dir/x/t.npy").exists());
}

#[test]
fn the_readme_main_job_makes_the_paper_case_texture() {
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("paper-case.x3p");
    let out = cimt()
        .args([
            "texture",
            "--problem",
            "problems/paper-case.toml",
            "--json",
            "-o",
        ])
        .arg(&map)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // Case 2 of the paper: sinusoid, L = 20 µm, Rq = 1.0 µm, on 64 points per wavelength.
    assert_eq!(v["generator"], "sine");
    assert_eq!(v["parameters"]["wavelength"].as_f64(), Some(20e-6));
    let sq = v["statistics"]["sq"].as_f64().unwrap();
    assert!((sq / 1e-6 - 1.0).abs() < 1e-12, "sq = {sq}");
    assert!((v["dx"].as_f64().unwrap() - 20e-6 / 64.0).abs() < 1e-20);
    assert!(map.exists());
    let sidecar = dir.path().join("paper-case.x3p.json");
    assert!(sidecar.exists(), "sidecar beside the map");
}

/// `cimt texture --pattern mourier-dimple` draws the experiment's dimple (Mourier et al. 2006)
/// centred on the map by default: every height is minus the published profile
/// `d cos(pi s / 2) exp(-2 s^2)`, `s = r / (1.2 R)`, at the node's distance from the centre
/// (1e-12 d), deepest (-d) at the centre node, with the raised rim beyond `s = 1` unless
/// `--truncate`; `--center-x` moves it.
#[test]
fn mourier_dimple_is_the_published_profile() {
    use cimt::texture::parametric::mourier_dimple_depth;
    let dir = tempfile::tempdir().unwrap();
    let (radius, depth, dx, n) = (15.5e-6, 175e-9, 0.5e-6, 121usize);
    let draw = |name: &str, extra: &[&str]| {
        let path = dir.path().join(name);
        let p = path.to_str().unwrap();
        let n_text = n.to_string();
        let mut args = vec![
            "texture",
            "--pattern",
            "mourier-dimple",
            "--nx",
            &n_text,
            "--ny",
            &n_text,
            "--dx",
            "0.5e-6",
            "--radius",
            "15.5e-6",
            "--depth",
            "175e-9",
            "-o",
            p,
        ];
        args.extend_from_slice(extra);
        run_ok(&args);
        cimt::io::npy::read_npy(&path).unwrap()
    };
    for (name, extra, truncate, cx) in [
        ("rim.npy", &[][..], false, 30e-6),
        ("recess.npy", &["--truncate"][..], true, 30e-6),
        ("moved.npy", &["--center-x", "20e-6"][..], false, 20e-6),
    ] {
        let g = draw(name, extra);
        assert_eq!((g.nx, g.ny), (n, n), "{name}");
        let cy = 30e-6;
        let mut worst = 0.0f64;
        for j in 0..n {
            for i in 0..n {
                let r = ((i as f64 * dx - cx).powi(2) + (j as f64 * dx - cy).powi(2)).sqrt();
                let want = -mourier_dimple_depth(r, radius, depth, truncate);
                worst = worst.max((g.heights[j * n + i] - want).abs());
            }
        }
        assert!(worst <= 1e-12 * depth, "{name}: {worst:e} m");
        let min = g.heights.iter().cloned().fold(f64::INFINITY, f64::min);
        let max = g.heights.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        assert!(
            (min + depth).abs() <= 1e-12 * depth,
            "{name}: deepest {min:e}"
        );
        let ic = (cx / dx).round() as usize;
        assert_eq!(g.heights[60 * n + ic], min, "{name}: deepest at the centre");
        if truncate {
            assert_eq!(max, 0.0, "{name}: no rim");
        } else {
            // The rim peaks at 0.01735 d (s = 1.2), within the map.
            assert!(
                (max - 0.01735 * depth).abs() < 2e-3 * depth,
                "{name}: rim {max:e}"
            );
        }
    }
}
