//! Command-line contract of `cimt ehl` on the area (x, y) solver: the Mourier (2006) ball on
//! disc against its measured film plateau and Hertz, the strip model against the line model
//! (a y-uniform strip is a line contact) and against the coupled loop's strip model at the
//! same position, the `--transient` window (smooth = steady; a moving profile on the strip =
//! the line model's window), the `--fields` maps (shape, load balance) and the exit statuses.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use cimt::coupled::{ContactModel, LineTehlOptions, PositionInput, StripTehl};
use cimt::gear::GearPair;
use cimt::problem::Problem;

fn problem(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("problems")
        .join(name)
}

fn run(args: &[&str]) -> (Output, Option<serde_json::Value>) {
    let out = Command::new(env!("CARGO_BIN_EXE_cimt"))
        .arg("ehl")
        .args(args)
        .output()
        .unwrap();
    let json = serde_json::from_slice(&out.stdout).ok();
    (out, json)
}

fn run_ok(args: &[&str]) -> serde_json::Value {
    let (out, json) = run(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    json.expect("one JSON object on stdout")
}

fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Mourier et al. (2006), smooth ball on disc, isothermal Newtonian, default 129 x 129 grid.
/// Reference: the measured central-film plateau 210 nm (tolerance 10 %) and the Hertz peak
/// pressure p_H = 3F/(2 pi a^2), a = (3 F R/(2 E'))^(1/3) = 136.7 um, 383 MPa (tolerance 3 %).
/// Measured: h_c = 208.6 nm (-0.7 %), p_max = 385.8 MPa (+0.7 %).
#[test]
fn ball_on_disc_matches_the_measured_film_and_hertz() {
    let p = problem("ball-on-disc-mourier.toml");
    let v = run_ok(&[p.to_str().unwrap(), "--isothermal", "--newtonian", "--json"]);
    assert_eq!(v["converged"], true);
    assert_eq!(v["model"], "point");
    assert_eq!(v["nodes_x"], 129);
    assert_eq!(v["nodes_y"], 129);
    // 129 lines in y: the multigrid preconditioner, without fallback.
    assert_eq!(v["preconditioner"], "multigrid");
    let (f, r, e): (f64, f64, f64) = (15.0, 12.5e-3, 110e9);
    let a = (3.0 * f * r / (2.0 * e)).cbrt();
    let p_h = 3.0 * f / (2.0 * PI * a * a);
    assert!(rel(num(&v, "hertz_pressure"), p_h) < 1e-9);
    assert!(rel(num(&v, "hertz_half_width"), a) < 1e-9);
    let h_c = num(&v, "h_central");
    let p_max = num(&v, "p_max");
    eprintln!(
        "ball on disc: h_c {:.1} nm ({:+.2} % vs 210 nm), p_max {:.1} MPa ({:+.2} % vs {:.1})",
        h_c * 1e9,
        100.0 * (h_c / 210e-9 - 1.0),
        p_max * 1e-6,
        100.0 * (p_max / p_h - 1.0),
        p_h * 1e-6
    );
    assert!(rel(h_c, 210e-9) < 0.10, "h_c = {h_c:.4e} m");
    assert!(rel(p_max, 383e6) < 0.03, "p_max = {p_max:.4e} Pa");
    assert!(num(&v, "h_min") < h_c);
    assert_eq!(num(&v, "load"), 15.0);
    for key in [
        "iterations",
        "krylov_iterations",
        "friction",
        "mu",
        "C_m",
        "F_s",
        "F_r",
        "contact_load_ratio",
        "seconds",
    ] {
        assert!(v[key].is_number(), "{key} in {v}");
    }
    assert!(v["flash_temperature_max"].is_null());
    assert!(v["max_contact_temperature"].is_null());
    assert!(v["scuffing_safety"].is_null());
}

const STRIP_KEYS: [&str; 5] = ["h_central", "h_min", "p_max", "C_m", "F_r"];

/// A y-uniform (smooth) strip is a line contact: at the pitch point C (pure rolling) and at B
/// (sliding, thermal, Ree–Eyring) of the smooth paper case, the strip (129 x 4 nodes) gives
/// the line model's numbers (129 nodes) within 1e-3 relative. Measured: 1e-14 at C, at B
/// h_c 7e-6, mu 6e-6, C_m 6e-6, h_min 5e-5, F_r 1.2e-4, p_max 5.4e-4.
#[test]
fn smooth_strip_equals_the_line_model_at_c_and_b() {
    let p = problem("paper-smooth.toml");
    let p = p.to_str().unwrap();
    for (at, extra) in [("C", &["--isothermal"][..]), ("B", &[][..])] {
        let mut common = vec![p, "--at", at, "--nx", "129", "--json"];
        common.extend_from_slice(extra);
        let line = run_ok(&[&common[..], &["--model", "line"]].concat());
        let strip = run_ok(&[&common[..], &["--model", "strip", "--ny", "4"]].concat());
        assert_eq!(strip["model"], "strip");
        assert_eq!(strip["nodes_y"], 4);
        // Four lines cannot be coarsened: the exact LU.
        assert_eq!(strip["preconditioner"], "sparse_lu");
        assert_eq!(num(&strip, "load"), num(&line, "load"));
        for key in STRIP_KEYS {
            let (a, b) = (num(&strip, key), num(&line, key));
            eprintln!(
                "{at} {key}: strip {a:.6e} line {b:.6e} rel {:.1e}",
                rel(a, b)
            );
            assert!(rel(a, b) < 1e-3, "{at} {key}: strip {a:.6e} line {b:.6e}");
        }
        let (ms, ml) = (num(&strip, "mu"), num(&line, "mu"));
        if at == "C" {
            assert_eq!(ml, 0.0);
            assert!(ms.abs() < 1e-12, "mu at C {ms}");
        } else {
            assert!(ml.abs() > 0.01);
            assert!(rel(ms, ml) < 1e-3, "mu strip {ms} line {ml}");
            let (fs, fl) = (num(&strip, "friction"), num(&line, "friction"));
            assert!(rel(fs, fl) < 1e-3, "friction strip {fs} line {fl}");
            let (ts, tl) = (
                num(&strip, "flash_temperature_max"),
                num(&line, "flash_temperature_max"),
            );
            assert!(tl > 1.0 && rel(ts, tl) < 1e-2, "flash strip {ts} line {tl}");
        }
    }
}

/// `cimt ehl --model strip` at a gear position computes what the coupled loop's strip model
/// ([`StripTehl`], `cimt simulate` with `model = "strip"`) computes there for the same force:
/// a dimple lattice on the pinion (varying in y; one lattice period wide), 129 x 16 nodes,
/// isothermal Ree–Eyring, at B
/// (one pair in contact: the static force T / r_b1). Tolerance 1e-6 relative (StripTehl
/// re-solves from the continuation's end: one more Newton step at tolerance 1e-8).
#[test]
fn gear_strip_matches_the_coupled_strip_model() {
    let text = std::fs::read_to_string(problem("paper-smooth.toml"))
        .unwrap()
        .replace(
            "pattern = \"smooth\"",
            "pattern = \"dimples\"\ndiameter = 60.0e-6\ndepth = 0.3e-6\ndensity = 0.2\n\
             flanks = \"pinion\"",
        )
        .replace("[solver]", "[solver]\nstrip_periods = 1");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("dimpled.toml");
    std::fs::write(&file, &text).unwrap();
    let v = run_ok(&[
        file.to_str().unwrap(),
        "--at",
        "B",
        "--model",
        "strip",
        "--nx",
        "129",
        "--ny",
        "16",
        "--isothermal",
        "--json",
    ]);
    assert_eq!(v["texture"], "on");
    let mut prob = Problem::load(&file).unwrap();
    prob.solver.ny = Some(16);
    let strip = StripTehl::new(
        &prob,
        LineTehlOptions {
            nodes: 129,
            smooth: false,
            isothermal: true,
            newtonian: false,
            seed: 1,
            max_iterations: None,
            pressure_tolerance: None,
        },
    )
    .unwrap();
    assert!(strip.textured());
    assert!(rel(num(&v, "strip_width"), strip.width()) < 1e-12);
    let pair = GearPair::new(prob.gear_pair_spec().unwrap()).unwrap();
    let op = prob.operating().unwrap();
    let pt = pair.point(pair.s_b, op.speed_rpm);
    let input = PositionInput {
        s: pair.s_b,
        force: op.torque / pair.base_radius[0],
        face_width: pair.spec.face_width,
        radius: pt.reduced_radius,
        u1: pt.u1,
        u2: pt.u2,
    };
    let (out, _) = strip.solve(&input, None).unwrap();
    assert!(out.converged, "{}", out.note);
    for (key, lib) in [
        ("h_central", out.h_central),
        ("h_min", out.h_min),
        ("p_max", out.p_max),
        ("friction", out.friction),
        ("mu", out.mu),
        ("C_m", out.c_m),
    ] {
        let cli = num(&v, key);
        eprintln!(
            "{key}: cli {cli:.9e} StripTehl {lib:.9e} rel {:.1e}",
            rel(cli, lib)
        );
        assert!(
            rel(cli, lib) < 1e-6,
            "{key}: cli {cli:.9e} StripTehl {lib:.9e}"
        );
    }
}

/// Reads the shape of a float64 `.npy` file from its header.
fn npy_shape(path: &Path) -> (String, Vec<f64>) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..6], b"\x93NUMPY");
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = String::from_utf8(bytes[10..10 + len].to_vec()).unwrap();
    assert!(header.contains("'descr': '<f8'"), "{header}");
    let data = bytes[10 + len..]
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    let shape = header
        .split("'shape': (")
        .nth(1)
        .and_then(|s| s.split(')').next())
        .unwrap()
        .replace(' ', "");
    (shape, data)
}

/// `--fields` with the point model (65 x 33 nodes, so that (ny, nx) cannot pass as (nx, ny)):
/// pressure.npy and film.npy of shape (33, 65); the pressure map integrates to the 15 N load
/// (sum p dx dy, tolerance 1e-6 relative: the solver's load balance); fields.csv is the
/// centre row y = 0 of the maps (exactly), with the plots and the film heat map beside it.
#[test]
fn point_fields_write_the_maps_and_the_centre_line() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("f");
    let p = problem("ball-on-disc-mourier.toml");
    let v = run_ok(&[
        p.to_str().unwrap(),
        "--nx",
        "65",
        "--ny",
        "33",
        "--fields",
        out_dir.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["nodes_x"], 65);
    assert_eq!(v["nodes_y"], 33);
    let (shape_p, pressure) = npy_shape(&out_dir.join("pressure.npy"));
    let (shape_h, film) = npy_shape(&out_dir.join("film.npy"));
    assert_eq!(shape_p, "33,65");
    assert_eq!(shape_h, "33,65");
    assert_eq!(pressure.len(), 33 * 65);
    assert_eq!(film.len(), 33 * 65);
    // Grid: x over [-3a, 3a] on 65 nodes (the file's domain), y over [-3a, 3a] on 33 nodes.
    let a = num(&v, "hertz_half_width");
    let (dx, dy) = (6.0 * a / 64.0, 6.0 * a / 32.0);
    let load: f64 = pressure.iter().sum::<f64>() * dx * dy;
    eprintln!(
        "fields: integrated load {load:.6} N (rel {:.1e})",
        rel(load, 15.0)
    );
    assert!(rel(load, 15.0) < 1e-6, "integrated load {load} N");
    let p_max = pressure.iter().cloned().fold(0.0, f64::max);
    assert_eq!(p_max, num(&v, "p_max"));
    let csv = std::fs::read_to_string(out_dir.join("fields.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..3], &["x", "pressure", "film"]);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|s| s.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 65);
    for (i, r) in rows.iter().enumerate() {
        assert!(
            (r[0] - (-3.0 * a + i as f64 * dx)).abs() < 1e-9 * a,
            "x[{i}]"
        );
        assert_eq!(r[1], pressure[16 * 65 + i]);
        assert_eq!(r[2], film[16 * 65 + i]);
    }
    for name in [
        "pressure.svg",
        "pressure.png",
        "film.svg",
        "film.png",
        "film_map.png",
    ] {
        let len = std::fs::metadata(out_dir.join(name)).unwrap().len();
        assert!(len > 1000, "{name}: {len} bytes");
    }
}

/// Bad grids and models exit 2 naming the flag and the accepted range; an unconverged solve
/// prints its JSON ("converged": false) and exits 1.
#[test]
fn bad_grids_models_and_non_convergence_are_reported() {
    let ball = problem("ball-on-disc-mourier.toml");
    let ball = ball.to_str().unwrap();
    let (out, _) = run(&[ball, "--ny", "2"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--ny") && err.contains(">= 16"), "{err}");
    let (out, _) = run(&[ball, "--model", "line"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--model"));
    let smooth = problem("paper-smooth.toml");
    let smooth = smooth.to_str().unwrap();
    let (out, _) = run(&[smooth, "--at", "C", "--model", "strip", "--ny", "2"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--ny") && err.contains(">= 4"), "{err}");
    let (out, _) = run(&[smooth, "--at", "C", "--model", "point"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--model"));
    let (out, json) = run(&[ball, "--nx", "65", "--max-iterations", "1", "--json"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("did not converge"));
    assert_eq!(
        json.expect("JSON printed when not converged")["converged"],
        false
    );
}

/// `--transient` on a smooth point contact (65 x 65): nothing moves, so every step of the
/// window reproduces the steady solve. Asserted: window mean h_c, h_min, p_max equal the
/// steady run's within 1e-9 relative, their std below 1e-9 of the mean, the discrete mass
/// balance below 1e-9. Measured: 2e-15, std 1.8e-15 of the mean, mass balance 3e-15.
#[test]
fn smooth_point_window_reproduces_the_steady_solve() {
    let p = problem("ball-on-disc-mourier.toml");
    let p = p.to_str().unwrap();
    let steady = run_ok(&[p, "--nx", "65", "--json"]);
    let moving = run_ok(&[p, "--nx", "65", "--transient", "--json"]);
    assert_eq!(moving["texture_motion"], "moving");
    let win = &moving["window"];
    assert!(win["steps"].as_u64().unwrap() >= 60, "{win}");
    assert_eq!(win["converged_all"], true);
    let mb = num(win, "mass_balance_error");
    eprintln!("smooth point window: mass balance {mb:.1e}");
    assert!(mb < 1e-9, "mass balance {mb}");
    for key in ["h_central", "h_min", "p_max"] {
        let (m, s) = (num(&moving, key), num(&steady, key));
        let std = num(&win["std"], key);
        eprintln!(
            "{key}: window {m:.9e} steady {s:.9e} rel {:.1e} std/mean {:.1e}",
            rel(m, s),
            std / m
        );
        assert!(rel(m, s) < 1e-9, "{key}: window {m} steady {s}");
        assert!(std < 1e-9 * m.abs(), "{key}: std {std}");
    }
}

/// A sine profile across the face (wavelength 200 um, Rq 0.1 um, both flanks) moving with
/// the flanks at B of the paper case: the strip window (129 x 4) is the line model's window
/// with the same (implicit-Euler) time scheme (129 nodes; a y-uniform strip is a line
/// contact, in time too). Asserted within 1e-6
/// relative: the window means of h_c, h_min, p_max, mu, friction, C_m and the std of h_c
/// and friction (non-zero: the texture moves). Measured: 1e-14.
#[test]
fn moving_profile_strip_window_equals_the_line_window() {
    let text = std::fs::read_to_string(problem("paper-case.toml")).unwrap();
    let text: String = text
        .lines()
        .map(|l| {
            if l.starts_with("rq =") {
                "rq = 0.1e-6".to_string()
            } else if l.starts_with("wavelength =") {
                "wavelength = 200.0e-6".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert!(text.contains("rq = 0.1e-6") && text.contains("wavelength = 200.0e-6"));
    // The strip window still has the first round's scheme and window: the line model's
    // `time_scheme = "implicit_euler"`.
    let text = text.replace("[solver]", "[solver]\ntime_scheme = \"implicit_euler\"");
    assert!(text.contains("time_scheme"));
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sine.toml");
    std::fs::write(&file, &text).unwrap();
    let f = file.to_str().unwrap();
    let common = [f, "--at", "B", "--nx", "129", "--transient", "--json"];
    let line = run_ok(&[&common[..], &["--model", "line"]].concat());
    let strip = run_ok(&[&common[..], &["--model", "strip", "--ny", "4"]].concat());
    assert_eq!(strip["texture_motion"], "moving");
    assert_eq!(strip["window"]["steps"], line["window"]["steps"]);
    for key in ["h_central", "h_min", "p_max", "mu", "friction", "C_m"] {
        let (a, b) = (num(&strip, key), num(&line, key));
        eprintln!(
            "window mean {key}: strip {a:.9e} line {b:.9e} rel {:.1e}",
            rel(a, b)
        );
        assert!(rel(a, b) < 1e-6, "{key}: strip {a} line {b}");
    }
    for key in ["h_central", "friction"] {
        let (a, b) = (
            num(&strip["window"]["std"], key),
            num(&line["window"]["std"], key),
        );
        assert!(b > 0.0);
        assert!(rel(a, b) < 1e-6, "std {key}: strip {a} line {b}");
    }
}

/// A line `[contact]` (no flank path) with a sine profile on both bodies (wavelength 100 um,
/// Rq 0.1 um), isothermal: the strip (129 x 4, texture generated on its grid) gives the line
/// model's h_c, h_min, mu and friction (129 nodes) within 1e-6 relative, per unit length.
/// Measured: 4e-15.
#[test]
fn textured_line_contact_strip_equals_the_line_model() {
    let text = r#"
[contact]
kind = "line"
radius = 0.02
load = 1.5e5
entrainment_speed = 3.0
slide_roll_ratio = 0.2
reduced_modulus = 2.2e11

[lubricant]
viscosity = 0.05
roelands_z = 0.6
density = 870.0
eyring_stress = 5.0e6
temperature = 333.15
roelands_s0 = 1.1
limiting_shear_coeff = 0.07

[texture]
pattern = "sine"
rq = 0.1e-6
wavelength = 100e-6
flanks = "both"

[solver]
isothermal = true
strip_periods = 4
"#;
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("line-contact.toml");
    std::fs::write(&file, text).unwrap();
    let f = file.to_str().unwrap();
    let line = run_ok(&[f, "--model", "line", "--nx", "129", "--json"]);
    let strip = run_ok(&[f, "--model", "strip", "--nx", "129", "--ny", "4", "--json"]);
    assert_eq!(strip["texture"], "on");
    assert_eq!(num(&strip, "strip_width"), 4.0 * 100e-6);
    assert!(num(&strip, "texture_ramp_steps") >= 1.0);
    for key in ["h_central", "h_min", "mu", "friction"] {
        let (a, b) = (num(&strip, key), num(&line, key));
        eprintln!(
            "[contact] {key}: strip {a:.9e} line {b:.9e} rel {:.1e}",
            rel(a, b)
        );
        assert!(rel(a, b) < 1e-6, "{key}: strip {a} line {b}");
    }
}

/// `[solver] cavitation = "mass-conserving"` on the ball on disc (65 x 65, isothermal,
/// Newtonian): the JSON names the model and the smallest film fraction, `--fields` adds
/// film_fraction.npy, and the smooth contact's films equal the Reynolds-condition run's
/// (1e-6 relative; measured to the printed digits). The line model refuses the key with
/// exit 2, naming it.
#[test]
fn mass_conserving_cavitation_from_the_problem_file() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(problem("ball-on-disc-mourier.toml")).unwrap();
    let jfo_text = text.replacen(
        "[solver]\n",
        "[solver]\ncavitation = \"mass-conserving\"\n",
        1,
    );
    assert_ne!(jfo_text, text);
    let jfo = dir.path().join("ball-jfo.toml");
    std::fs::write(&jfo, &jfo_text).unwrap();
    let fields = dir.path().join("fields");
    let common = ["--nx", "65", "--isothermal", "--newtonian", "--json"];
    let mut args = vec![jfo.to_str().unwrap(), "--fields", fields.to_str().unwrap()];
    args.extend(common);
    let v = run_ok(&args);
    assert_eq!(v["cavitation"], "mass-conserving");
    assert_eq!(v["couette"], "second_order", "a smooth contact");
    let theta_min = num(&v, "film_fraction_min");
    assert!((0.0..0.9).contains(&theta_min), "{theta_min}");
    let (shape, theta) = npy_shape(&fields.join("film_fraction.npy"));
    assert_eq!(shape, "65,65");
    assert!(theta.iter().all(|t| (0.0..=1.0).contains(t)));
    let ball = problem("ball-on-disc-mourier.toml");
    let mut args = vec![ball.to_str().unwrap()];
    args.extend(common);
    let r = run_ok(&args);
    assert_eq!(r["cavitation"], "reynolds");
    assert_eq!(num(&r, "film_fraction_min"), 1.0);
    for key in ["h_central", "h_min", "p_max"] {
        assert!(rel(num(&v, key), num(&r, key)) < 1e-6, "{key}: {v} vs {r}");
    }
    let smooth = std::fs::read_to_string(problem("paper-smooth.toml")).unwrap();
    let line = dir.path().join("line-jfo.toml");
    std::fs::write(
        &line,
        smooth.replacen(
            "[solver]\n",
            "[solver]\ncavitation = \"mass-conserving\"\n",
            1,
        ),
    )
    .unwrap();
    let (out, _) = run(&[line.to_str().unwrap(), "--at", "C"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("solver.cavitation"), "{err}");
}

/// The progress of an area window (`run_ehl_with_progress`, what `cimt ehl --transient`
/// draws on a terminal): the smooth point contact on 65 x 65 nodes tells every step of its
/// window, in time order, on 65 x 65 nodes, the last at the planned end.
#[test]
fn point_window_tells_its_progress_every_step() {
    use cimt::lubrication::transient::MarchProgress;
    use cimt::run::ehl::{EhlOptions, run_ehl_with_progress};
    let text = std::fs::read_to_string(problem("ball-on-disc-mourier.toml")).unwrap();
    let p = Problem::from_toml_str(&text).unwrap();
    let options = EhlOptions {
        nx: Some(65),
        transient: true,
        ..EhlOptions::new()
    };
    let told = std::cell::RefCell::new(Vec::<MarchProgress>::new());
    let run = run_ehl_with_progress(&p, &options, &|m| told.borrow_mut().push(m)).unwrap();
    assert!(run.failure.is_none(), "{:?}", run.failure);
    let cimt::run::ehl::EhlReport::Area(r) = run.report else {
        panic!("area report expected")
    };
    let steps = r.window.as_ref().expect("a window").steps;
    let told = told.borrow();
    assert_eq!(told.len(), steps);
    assert!(told.iter().all(|m| m.nodes == 65 * 65));
    assert!(told.windows(2).all(|w| w[1].t > w[0].t));
    let last = told.last().unwrap();
    assert!((last.t / last.end - 1.0).abs() < 1e-12, "{last:?}");
}

/// The strip's grid follows the texture when the file states none (docs/model.md §11): the
/// shipped dimples without `[solver] nx`/`ny` are solved on 288 x 32 nodes (`grid_rule`
/// "texture", at least 11 nodes per diameter), and the error estimate halves both axes
/// (`coarse_nodes` 144, `coarse_nodes_y` 16) and calls the result resolved (measured: 1.5 %
/// at most, in h_min); with the file's stated 128 x 16 the rule is "stated".
#[test]
fn strip_grid_follows_the_dimples_and_its_estimate_halves_both_axes() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(problem("paper-dimples-strip.toml")).unwrap();
    let mut doc: toml::Table = text.parse().unwrap();
    let solver = doc
        .get_mut("solver")
        .and_then(|v| v.as_table_mut())
        .unwrap();
    solver.remove("nx");
    solver.remove("ny");
    let file = dir.path().join("dimples-rule.toml");
    std::fs::write(&file, toml::to_string(&doc).unwrap()).unwrap();
    let v = run_ok(&[file.to_str().unwrap(), "--at", "B", "--json"]);
    let d = &v["discretization"];
    eprintln!("{d}");
    assert_eq!(d["grid_rule"], "texture");
    assert_eq!(
        (d["nodes"].as_u64(), d["nodes_y"].as_u64()),
        (Some(288), Some(32))
    );
    assert_eq!(
        (d["coarse_nodes"].as_u64(), d["coarse_nodes_y"].as_u64()),
        (Some(144), Some(16))
    );
    assert!(d["nodes_per_wavelength"].as_f64().unwrap() >= 11.0, "{d}");
    assert!(d["error_estimate"]["max"].as_f64().unwrap() < 0.02, "{d}");
    assert_eq!(d["resolved"], true);
    let stated = run_ok(&[
        problem("paper-dimples-strip.toml").to_str().unwrap(),
        "--at",
        "B",
        "--json",
        "--no-error-estimate",
    ]);
    let d = &stated["discretization"];
    assert_eq!(d["grid_rule"], "stated");
    assert_eq!(
        (d["nodes"].as_u64(), d["nodes_y"].as_u64()),
        (Some(128), Some(16))
    );
}
