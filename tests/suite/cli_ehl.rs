//! Command-line contract of `cimt ehl`: the paper case's smooth film against the line-contact
//! film formulas, the friction reversal at the pitch point, a `[contact]` problem against a
//! direct library solve, and the exit statuses of bad input and unimplemented models.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use cimt::lubrication::film_formulas::{LineFilmInputs, moes_line_central, pan_hamrock_line_min};
use cimt::lubrication::line::{self, LineContact, LineProblem, LineSolverSettings, Rheology};
use cimt::lubrication::{LimitingShear, Lubricant};

fn cimt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_cimt"))
}

fn problem(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("problems")
        .join(name)
}

fn run(args: &[&str]) -> (Output, Option<serde_json::Value>) {
    let out = cimt().arg("ehl").args(args).output().unwrap();
    let json = serde_json::from_slice(&out.stdout).ok();
    (out, json)
}

/// The `[contact]` and `[lubricant]` sections of the explicit line-contact test problems.
const LINE_CONTACT: &str = r#"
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
"#;

/// Runs `cimt ehl` with `args`, asserts success and returns its JSON.
fn run_ok(args: &[&str]) -> serde_json::Value {
    let (out, json) = run(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    json.expect("one JSON object on stdout")
}

/// The `warnings` array of a JSON result.
fn warnings(v: &serde_json::Value) -> Vec<String> {
    v["warnings"]
        .as_array()
        .expect("warnings array")
        .iter()
        .map(|w| w.as_str().unwrap().to_string())
        .collect()
}

fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
}

/// The paper case at the pitch point, computed here from Tables 1–2 independently of the gear
/// model: r_1 = m z_1/2, r_b1 = r_1 cos(alpha), rho_i = r_i sin(alpha), u_i = omega_i rho_i.
struct Pitch {
    load: f64,
    radius: f64,
    speed: f64,
    e_reduced: f64,
    alpha: f64,
}

fn pitch_point() -> Pitch {
    let (m, z1, z2, a) = (4.5e-3, 27.0, 33.0, 20f64.to_radians());
    let (r1, r2) = (m * z1 / 2.0, m * z2 / 2.0);
    let load = 500.0 / (r1 * a.cos()) / 45e-3;
    let (rho1, rho2) = (r1 * a.sin(), r2 * a.sin());
    let omega1 = 1000.0 * 2.0 * PI / 60.0;
    Pitch {
        load,
        radius: rho1 * rho2 / (rho1 + rho2),
        speed: omega1 * rho1,
        e_reduced: 207e9 / (1.0 - 0.31 * 0.31),
        alpha: 0.71 * (0.1f64.ln() + 9.67) / 1.96e8,
    }
}

/// The smooth isothermal Newtonian film at C. Moes' fit assumes an incompressible lubricant,
/// so the central film is checked on a copy of the problem with `density_c2 = 1.000001` (the
/// Dowson–Higginson density ratio limit; the problem checks require > 1), the minimum film
/// with the file's compressible oil against Pan–Hamrock (as tests/lubrication_line.rs does).
#[test]
fn smooth_isothermal_newtonian_film_at_the_pitch_point_matches_formulas() {
    let dir = tempfile::tempdir().unwrap();
    let inc = dir.path().join("incompressible.toml");
    let text = std::fs::read_to_string(problem("paper-case.toml")).unwrap();
    assert!(text.contains("density_c2 = 1.34"));
    std::fs::write(
        &inc,
        text.replace("density_c2 = 1.34", "density_c2 = 1.000001"),
    )
    .unwrap();
    let hc = num(
        &run_ok(&[
            inc.to_str().unwrap(),
            "--at",
            "C",
            "--smooth",
            "--isothermal",
            "--newtonian",
            "--nx",
            "256",
            "--json",
        ]),
        "h_central",
    );
    let j = run_ok(&[
        problem("paper-case.toml").to_str().unwrap(),
        "--at",
        "C",
        "--smooth",
        "--isothermal",
        "--newtonian",
        "--nx",
        "256",
        "--json",
    ]);
    assert_eq!(j["converged"], true);
    let p = pitch_point();
    // The CLI's inputs equal the independent ones.
    for (key, want) in [
        ("load", p.load),
        ("radius", p.radius),
        ("u1", p.speed),
        ("u2", p.speed),
        ("e_reduced", p.e_reduced),
    ] {
        let got = num(&j, key);
        assert!((got / want - 1.0).abs() < 1e-9, "{key}: {got} vs {want}");
    }
    assert_eq!(j["load_source"]["pairs_in_contact"], 1);
    let fi = LineFilmInputs {
        load_per_length: p.load,
        radius: p.radius,
        entrainment_speed: p.speed,
        e_reduced: p.e_reduced,
        eta0: 0.1,
        alpha: p.alpha,
    };
    let (moes, ph_min) = (moes_line_central(&fi), pan_hamrock_line_min(&fi));
    let hmin = num(&j, "h_min");
    eprintln!(
        "h_c (incompressible) {hc:.4e} vs Moes {moes:.4e} ({:+.1} %), h_min {hmin:.4e} vs Pan-Hamrock {ph_min:.4e} ({:+.1} %)",
        100.0 * (hc / moes - 1.0),
        100.0 * (hmin / ph_min - 1.0)
    );
    assert!((hc / moes - 1.0).abs() < 0.10);
    assert!((hmin / ph_min - 1.0).abs() < 0.10);
    // Pure rolling at the pitch point: no sliding friction; isothermal: no temperatures.
    assert!(num(&j, "F_s").abs() < 1e-6 * num(&j, "F_r").abs().max(1.0));
    assert!(j["max_contact_temperature"].is_null() && j["scuffing_safety"].is_null());
    // Hertz pressure of the same inputs: p_H = sqrt(w' E'/(2 pi R)); the EHL peak is above it.
    let p_h = (p.load * p.e_reduced / (2.0 * PI * p.radius)).sqrt();
    assert!((num(&j, "hertz_pressure") / p_h - 1.0).abs() < 1e-9);
    assert!(num(&j, "p_max") > p_h);
}

#[test]
fn sliding_friction_reverses_at_the_pitch_point() {
    let path = problem("paper-case.toml");
    let mut signs = vec![];
    for at in ["A", "E"] {
        let (out, json) = run(&[
            path.to_str().unwrap(),
            "--at",
            at,
            "--smooth",
            "--nx",
            "256",
            "--json",
        ]);
        assert!(
            out.status.success(),
            "{at}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let j = json.unwrap();
        let (fs, us) = (num(&j, "F_s"), num(&j, "u1") - num(&j, "u2"));
        eprintln!(
            "{at}: F_s {fs:.4e} N, mu {:.4}, C_m {:.4e}, u_s {us:.3}, T_max {:.1} K, pairs {}",
            num(&j, "mu"),
            num(&j, "C_m"),
            num(&j, "max_contact_temperature"),
            j["load_source"]["pairs_in_contact"]
        );
        assert_eq!(
            j["load_source"]["pairs_in_contact"], 2,
            "{at} is in double contact"
        );
        assert!(fs * us > 0.0, "{at}: F_s follows the sliding direction");
        assert!(num(&j, "mu").abs() > 0.01 && num(&j, "mu").abs() < 0.2);
        assert!(num(&j, "max_contact_temperature") > 313.15);
        signs.push(fs.signum());
    }
    assert_eq!(
        signs,
        vec![-1.0, 1.0],
        "pinion root (A) slides backwards, tip (E) forwards"
    );
}

#[test]
fn position_off_the_path_is_a_usage_error_naming_at() {
    let path = problem("paper-smooth.toml");
    for at in ["0.5", "-0.02", "Q"] {
        let (out, _) = run(&[path.to_str().unwrap(), "--at", at, "--json"]);
        assert_eq!(out.status.code(), Some(2), "--at {at}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--at") && err.contains("s_A, s_E"), "{err}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn bad_problem_file_is_a_usage_error() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    let text = std::fs::read_to_string(problem("paper-smooth.toml")).unwrap();
    std::fs::write(&bad, text.replace("viscosity = 0.10", "viscosity = -0.10")).unwrap();
    let (out, _) = run(&[bad.to_str().unwrap(), "--at", "C"]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("viscosity"));
    std::fs::write(&bad, "[gear\nteeth = 3").unwrap();
    let (out, _) = run(&[bad.to_str().unwrap(), "--at", "C"]);
    assert_eq!(out.status.code(), Some(2));
    let (out, _) = run(&[
        dir.path().join("missing.toml").to_str().unwrap(),
        "--at",
        "C",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

/// A `[contact]` line problem through the CLI equals the library solve of the same inputs
/// (lubricant built here from the file's values), and `--fields` writes a consistent table.
#[test]
fn line_contact_section_matches_a_direct_solve_and_writes_fields() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("line.toml");
    std::fs::write(
        &file,
        format!(
            "{LINE_CONTACT}{}",
            r#"
[solver]
nx = 200
isothermal = true
"#
        ),
    )
    .unwrap();
    let fields = dir.path().join("f");
    let j = run_ok(&[
        file.to_str().unwrap(),
        "--json",
        "--fields",
        fields.to_str().unwrap(),
    ]);
    let lub = Lubricant {
        eta0: 0.05,
        roelands_z: 0.6,
        roelands_s0: 1.1,
        t0: 333.15,
        rho0: 870.0,
        tau0: 5.0e6,
        limiting_shear: LimitingShear::Proportional { lambda: 0.07 },
        ..Lubricant::default()
    };
    let contact = LineContact {
        load_per_length: 1.5e5,
        radius: 0.02,
        e_reduced: 2.2e11,
        u1: 3.6,
        u2: 2.4,
        lubricant: lub,
        temperature: 333.15,
    };
    let settings = LineSolverSettings {
        nodes: 200,
        x_start: -4.0,
        x_end: 2.0,
        rheology: Rheology::ReeEyring,
        ..Default::default()
    };
    let sol = line::solve_dense(&LineProblem::smooth(contact), &settings).unwrap();
    for (key, want) in [
        ("h_central", sol.central_film),
        ("h_min", sol.min_film),
        ("mu", sol.friction_coefficient),
        ("C_m", sol.damping),
        ("F_s", sol.sliding_friction),
    ] {
        let got = num(&j, key);
        assert!((got / want - 1.0).abs() < 1e-8, "{key}: {got} vs {want}");
    }
    // fields.csv: x, pressure, film, shear_stress, temperature_rise; ∫p dx = w'.
    let text = std::fs::read_to_string(fields.join("fields.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "x,pressure,film,shear_stress,temperature_rise"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 200);
    let dx = rows[1][0] - rows[0][0];
    let w: f64 = rows.iter().map(|r| r[1]).sum::<f64>() * dx;
    assert!((w / 1.5e5 - 1.0).abs() < 1e-3, "{w}");
    for f in ["pressure.svg", "pressure.png", "film.svg", "film.png"] {
        assert!(fields.join(f).metadata().unwrap().len() > 100, "{f}");
    }
}

/// The composite texture of `flanks = "both"`: with a small sine (Rq 50 nm) the CLI result
/// (reached by amplitude continuation) equals a direct library solve with the composite the
/// coupled loop's line model samples at the same nodes, and that composite is
/// `delta = -(z_pinion + z_gear)`: the sum of the one-flank composites.
#[test]
fn composite_texture_of_both_flanks_matches_a_direct_solve() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("small.toml");
    let text = std::fs::read_to_string(problem("paper-case.toml")).unwrap();
    assert!(text.contains("rq = 1.0e-6"));
    std::fs::write(&file, text.replace("rq = 1.0e-6", "rq = 5.0e-8")).unwrap();
    let j = run_ok(&[
        file.to_str().unwrap(),
        "--at",
        "D",
        "--isothermal",
        "--nx",
        "256",
        "--json",
    ]);
    assert_eq!(j["texture"], "on");
    assert_eq!(j["texture_motion"], "stationary");
    assert!(j["texture_ramp_steps"].as_u64().unwrap() >= 1);
    let contact = LineContact {
        load_per_length: num(&j, "load"),
        radius: num(&j, "radius"),
        e_reduced: num(&j, "e_reduced"),
        u1: num(&j, "u1"),
        u2: num(&j, "u2"),
        // The paper case's [lubricant]; S0 from beta = 0.042 1/K: beta (T0 - 138)/(ln eta0 + 9.67).
        lubricant: Lubricant {
            eta0: 0.1,
            roelands_z: 0.71,
            roelands_s0: 0.042 * (313.15 - 138.0) / (0.1f64.ln() + 9.67),
            roelands_p0: 1.96e8,
            t0: 313.15,
            rho0: 886.0,
            dh_a: 5.9e8,
            dh_b: 1.34,
            tau0: 18.2e6,
            mu_boundary: 0.1,
            conductivity: 0.14,
            specific_heat: 2000.0,
            ..Lubricant::default()
        },
        temperature: 313.15,
    };
    let settings = LineSolverSettings {
        nodes: 256,
        x_start: -4.0,
        x_end: 2.0,
        rheology: Rheology::ReeEyring,
        couette: cimt::lubrication::CouetteScheme::FirstOrder,
        ..Default::default()
    };
    let b = contact.hertz().unwrap().half_width;
    let x: Vec<f64> = (0..256)
        .map(|i| (settings.x_start + i as f64 * settings.dx()) * b)
        .collect();
    let composite = |flanks: &str| {
        let t = std::fs::read_to_string(&file).unwrap();
        let other = dir.path().join(format!("{flanks}.toml"));
        std::fs::write(
            &other,
            t.replace("flanks = \"both\"", &format!("flanks = \"{flanks}\"")),
        )
        .unwrap();
        let p = cimt::problem::Problem::load(&other).unwrap();
        let mut o = cimt::coupled::LineTehlOptions::of(&p);
        o.nodes = 256;
        o.isothermal = true;
        cimt::coupled::LineTehl::new(&p, o)
            .unwrap()
            .composite_texture(&x)
    };
    let texture = composite("both");
    let (zp, zg) = (composite("pinion"), composite("gear"));
    let amplitude = texture.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    assert!(amplitude > 1e-7, "composite amplitude {amplitude:e}");
    for ((d, a), g) in texture.iter().zip(&zp).zip(&zg) {
        assert!((d - (a + g)).abs() < 1e-20, "{d:e} vs {a:e} + {g:e}");
    }
    let sol = line::solve_dense(
        &LineProblem {
            texture,
            ..LineProblem::smooth(contact)
        },
        &settings,
    )
    .unwrap();
    assert!(sol.converged());
    for (key, want) in [
        ("h_central", sol.central_film),
        ("h_min", sol.min_film),
        ("p_max", sol.peak_pressure),
        ("mu", sol.friction_coefficient),
    ] {
        let got = num(&j, key);
        eprintln!("{key}: cli {got:.6e} direct {want:.6e}");
        assert!((got / want - 1.0).abs() < 1e-6, "{key}: {got} vs {want}");
    }
}

/// A solve that runs out of Newton iterations prints its JSON with "converged": false and
/// exits with status 1.
#[test]
fn non_convergence_reports_json_and_exit_1() {
    let (out, json) = run(&[
        problem("paper-smooth.toml").to_str().unwrap(),
        "--at",
        "B",
        "--isothermal",
        "--max-iterations",
        "1",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let j = json.expect("JSON on stdout");
    assert_eq!(j["converged"], false);
    assert!(String::from_utf8_lossy(&out.stderr).contains("did not converge"));
    let (out, _) = run(&[
        problem("paper-smooth.toml").to_str().unwrap(),
        "--at",
        "B",
        "--max-iterations",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--max-iterations"));
}

#[test]
fn untrustworthy_results_carry_warnings_and_sound_ones_do_not() {
    let path = problem("paper-case.toml");
    let p = path.to_str().unwrap();
    // Smooth flank at B: a sound full film (h_min about 0.93 µm), no warning.
    let (out, json) = run(&[p, "--at", "B", "--smooth", "--nx", "256", "--json"]);
    assert!(out.status.success());
    let v = json.unwrap();
    assert!(num(&v, "h_min") > 0.5e-6);
    assert!(warnings(&v).is_empty(), "{:?}", warnings(&v));
    // Case 2 texture (Rq 1 µm) on a 256-node grid: 5 nodes per wavelength, the film goes
    // negative and the result must say it is not trustworthy.
    let (_, json) = run(&[p, "--at", "B", "--isothermal", "--nx", "256", "--json"]);
    let v = json.unwrap();
    if num(&v, "h_min") < 0.0 {
        assert!(
            warnings(&v)
                .iter()
                .any(|w| w.contains("negative minimum film"))
        );
    }
    // Pure rolling at the pitch point: the unthinned C_m is flagged.
    let (_, json) = run(&[p, "--at", "C", "--smooth", "--nx", "256", "--json"]);
    let v = json.unwrap();
    assert!(warnings(&v).iter().any(|w| w.contains("pure rolling")));
}

/// `--transient`: a `[contact]` problem with a 50 nm sine on both flanks (L = 100 µm, 23
/// cells) and SRR 0.2 is time-marched, after a warm-up of one domain transit, over one beat
/// period of the two flanks (longer than one period of the slowest flank passing the
/// contact), doubled until the means settle; the headline
/// outputs are the window means, the window has a spread, conserves
/// mass, and its mean film is near the smooth film. Without the flag the JSON is unchanged.
#[test]
fn transient_window_of_moving_textures_reports_means_and_spread() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("moving.toml");
    std::fs::write(
        &file,
        format!(
            "{LINE_CONTACT}{}",
            r#"
[texture]
pattern = "sine"
rq = 5.0e-8
wavelength = 1.0e-4
flanks = "both"

[solver]
nx = 256
isothermal = true
"#
        ),
    )
    .unwrap();
    let f = file.to_str().unwrap();
    let j = run_ok(&[f, "--json", "--transient"]);
    assert_eq!(j["texture_motion"], "moving");
    let w = &j["window"];
    // The window: one period passing at the slower flank, or the flanks' beat period.
    let (u1, u2) = (num(&j, "u1"), num(&j, "u2"));
    let dt = num(w, "dt");
    let b = num(&j, "hertz_half_width");
    let nodes = num(&j, "nodes");
    // One cell per step at u_e: dt = dX b / u_e with the default domain [-4.5, 1.5] b.
    let want_dt = 6.0 / (nodes - 1.0) * b / (0.5 * (u1 + u2));
    assert!((dt / want_dt - 1.0).abs() < 1e-12, "dt {dt} vs {want_dt}");
    let period_pass = 1e-4 / u1.min(u2);
    // Two textured flanks: at least one beat period, L / |u1 - u2|, at most the warm-up.
    let transit = 6.0 * b / u1.min(u2);
    let beat = 1e-4 / (u1 - u2).abs();
    assert!(
        beat > period_pass && beat < transit,
        "{beat} {period_pass} {transit}"
    );
    let steps = w["steps"].as_u64().unwrap() as f64;
    // The window is doubled until its means change by at most 0.5 %.
    let doublings = w["doublings"].as_u64().unwrap();
    assert!((1..=3).contains(&doublings), "{doublings}");
    assert!(num(w, "mean_change") <= 0.005, "{}", num(w, "mean_change"));
    assert_eq!(steps, (beat / dt).ceil() * 2f64.powi(doublings as i32));
    assert!((num(w, "duration") - steps * dt).abs() < 1e-12 * period_pass);
    let beats = num(w, "beats");
    assert!(
        (beats - steps * dt / beat).abs() < 1e-12 && beats >= 2.0,
        "{beats}"
    );
    // After a warm-up of one domain transit at the slower surface speed.
    let warmup = num(w, "warmup");
    assert!(
        warmup >= transit && warmup < transit + dt,
        "{warmup} vs {transit}"
    );
    assert_eq!(
        w["warmup_steps"].as_u64().unwrap() as f64,
        (transit / dt - 1e-9).ceil()
    );
    // On 256 nodes the half grid is below the coarse warm-up's 256 nodes: all of it here.
    assert_eq!(w["coarse_warmup_steps"].as_u64(), Some(0));
    assert_eq!(w["coarse_warmup_nodes"].as_u64(), Some(0));
    assert_eq!(w["converged_all"], true);
    // Each step is solved to the window's step residual (1e-6 in units of P, max norm):
    // the step's mass balance is what that residual leaves, summed over the pressurized
    // nodes (measured 2.8e-5; below 1e-6 with the steps solved to 1e-8, and to round-off
    // at 1e-10, `every_step_conserves_mass_in_the_solver_discretization`).
    let balance = num(w, "mass_balance_error");
    assert!(balance < 1e-4, "{balance}");
    for key in ["h_central", "mu", "C_m", "F_s", "F_r", "contact_load_ratio"] {
        assert_eq!(num(&j, key), num(&w["mean"], key), "{key}");
        assert!(num(&w["min"], key) <= num(&w["mean"], key));
        assert!(num(&w["mean"], key) <= num(&w["max"], key));
    }
    let spread = num(&w["max"], "h_central") - num(&w["min"], "h_central");
    assert!(
        spread > 1e-2 * num(&j, "h_central"),
        "h_c spread {spread:.3e}"
    );
    // The smooth film of the same contact (steady solve, no window).
    let (out_s, json_s) = run(&[f, "--json", "--smooth"]);
    assert!(out_s.status.success());
    let js = json_s.unwrap();
    assert_eq!(js["texture_motion"], "stationary");
    assert!(js.get("window").is_none());
    let rel = num(&j, "h_central") / num(&js, "h_central") - 1.0;
    eprintln!("window mean h_c / smooth h_c - 1 = {rel:.3e}, spread {spread:.3e} m");
    assert!(rel.abs() < 0.1, "{rel}");
}

#[test]
fn iso_scuffing_rating_sits_beside_the_field_result() {
    use cimt::gear::{GearPair, GearPairSpec};
    use cimt::lubrication::iso_scuffing::{
        IsoScuffingInput, iso_flash_temperature, iso_scuffing_rating, thermal_contact_coefficient,
    };
    let p = problem("paper-case.toml");
    let args = [
        p.to_str().unwrap(),
        "--at",
        "B",
        "--smooth",
        "--isothermal",
        "--nx",
        "128",
        "--json",
    ];
    let (out, json) = run(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = json.unwrap();
    let flash = num(&v, "iso_flash_temperature");
    let t_b = num(&v, "iso_contact_temperature_max");
    let safety = num(&v, "iso_scuffing_safety");
    assert!(safety > 0.0 && safety.is_finite(), "{safety}");
    // The same numbers from the library with the problem file's values (Table 1 pair, steel
    // 46 W/(m K), 7850 kg/m^3, 470 J/(kg K), oil 40 °C, scuffing 150 °C, 500 N m, 1000 rpm).
    let pair = GearPair::new(GearPairSpec::paper_case()).unwrap();
    let b = thermal_contact_coefficient(46.0, 7850.0, 470.0);
    let input = IsoScuffingInput::for_gear_pair(&pair, 500.0, 1000.0, [b, b], 40.0, 150.0);
    let rating = iso_scuffing_rating(&input).unwrap();
    let at_b = iso_flash_temperature(&input, pair.s_b).unwrap();
    assert!((flash - at_b).abs() < 1e-9 * at_b, "{flash} vs {at_b}");
    assert!((t_b - (rating.theta_b_max + 273.15)).abs() < 1e-9 * t_b);
    assert!((safety - rating.safety).abs() < 1e-9 * safety);
    // The contact temperature exceeds the oil temperature by the flash temperature and more.
    assert!(t_b > 313.15 + rating.theta_fl_max, "{t_b}");
    // A [contact] problem has no gear: the ISO keys are present and null.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("line.toml");
    std::fs::write(
        &file,
        "[contact]\nkind = \"line\"\nradius = 0.02\nload = 1.5e5\nentrainment_speed = 3.0\n\
         slide_roll_ratio = 0.2\nreduced_modulus = 2.2e11\n[lubricant]\nviscosity = 0.05\n\
         roelands_z = 0.6\ndensity = 870.0\neyring_stress = 5.0e6\ntemperature = 333.15\n\
         roelands_s0 = 1.1\n[solver]\nnx = 128\nisothermal = true\n",
    )
    .unwrap();
    let v = run_ok(&[file.to_str().unwrap(), "--json"]);
    for key in [
        "iso_flash_temperature",
        "iso_contact_temperature_max",
        "iso_scuffing_safety",
    ] {
        assert!(v.get(key).is_some_and(|x| x.is_null()), "{key}: {v}");
    }
}

/// `[solver] newtonian = true` selects the Newtonian film on the line model exactly as
/// `--newtonian` does (the strip and point models already read both), and it matters: with
/// sliding (position B) the Ree–Eyring friction differs from the Newtonian one.
#[test]
fn solver_newtonian_in_the_problem_file_equals_the_switch() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("newtonian.toml");
    let text = std::fs::read_to_string(problem("paper-case.toml")).unwrap();
    assert!(text.contains("[solver]\n"));
    std::fs::write(
        &file,
        text.replace("[solver]\n", "[solver]\nnewtonian = true\n"),
    )
    .unwrap();
    let base = problem("paper-case.toml");
    let common = ["--at", "B", "--smooth", "--isothermal", "--json"];
    let args = |path: &str, extra: &[&'static str]| {
        let mut v = vec![path.to_string()];
        v.extend(common.iter().map(|s| s.to_string()));
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let run_v = |v: Vec<String>| run_ok(&v.iter().map(String::as_str).collect::<Vec<_>>());
    let from_file = run_v(args(file.to_str().unwrap(), &[]));
    let from_switch = run_v(args(base.to_str().unwrap(), &["--newtonian"]));
    let eyring = run_v(args(base.to_str().unwrap(), &[]));
    assert_eq!(from_file["rheology"], "newtonian");
    assert_eq!(eyring["rheology"], "ree_eyring");
    for key in ["mu", "h_central", "h_min", "p_max"] {
        assert_eq!(num(&from_file, key), num(&from_switch, key), "{key}");
    }
    let (mu_n, mu_e) = (num(&from_file, "mu"), num(&eyring, "mu"));
    assert!(
        (mu_n / mu_e - 1.0).abs() > 0.05,
        "Newtonian mu {mu_n} vs Ree-Eyring {mu_e}"
    );
}

/// Every steady result carries its discretisation: the grid, the nodes per wavelength and an
/// error estimate from the half-resolution solve, which equals that solve's change. The
/// smooth contact at 256 nodes is resolved (under 2 %); the shipped textured case (5.5 nodes
/// per 20 µm wavelength) is not, and says so.
#[test]
fn steady_results_report_their_discretization_and_error_estimate() {
    let smooth = run_ok(&[
        problem("paper-smooth.toml").to_str().unwrap(),
        "--at",
        "B",
        "--json",
    ]);
    let d = &smooth["discretization"];
    assert_eq!(d["nodes"].as_u64(), Some(256));
    assert_eq!(d["grid_rule"], "default");
    assert_eq!(d["coarse_nodes"].as_u64(), Some(128));
    assert_eq!(d["coarse_nodes_y"].as_u64(), Some(1));
    assert!(d["nodes_per_wavelength"].is_null());
    assert_eq!(d["resolved"], true, "{d}");
    let coarse = run_ok(&[
        problem("paper-smooth.toml").to_str().unwrap(),
        "--at",
        "B",
        "--nx",
        "128",
        "--no-error-estimate",
        "--json",
    ]);
    assert!(coarse["discretization"]["error_estimate"].is_null());
    let e = (num(&smooth, "mu") - num(&coarse, "mu")).abs() / num(&smooth, "mu").abs();
    let reported = d["error_estimate"]["mu"].as_f64().unwrap();
    assert!((e - reported).abs() < 1e-12, "{e} vs {reported}");
    assert!(reported < 0.02);

    // The default grid follows the texture: at least 48 nodes per wavelength at B (the
    // rule's widest contact is at least as wide as B's).
    let default = run_ok(&[
        problem("paper-case.toml").to_str().unwrap(),
        "--at",
        "B",
        "--no-error-estimate",
        "--json",
    ]);
    let d = &default["discretization"];
    let per = d["nodes_per_wavelength"].as_f64().unwrap();
    assert!((per - 20e-6 / d["dx"].as_f64().unwrap()).abs() < 1e-9);
    assert!((48.0..56.0).contains(&per), "{per}");
    assert_eq!(d["nodes"].as_u64().unwrap() % 256, 0);
    assert_eq!(d["grid_rule"], "texture");
    // The old default of 256 nodes, stated: under 8 nodes per wavelength is never resolved.
    let textured = run_ok(&[
        problem("paper-case.toml").to_str().unwrap(),
        "--at",
        "B",
        "--nx",
        "256",
        "--json",
    ]);
    let d = &textured["discretization"];
    assert_eq!(d["grid_rule"], "stated");
    let per = d["nodes_per_wavelength"].as_f64().unwrap();
    assert!((per - 20e-6 / d["dx"].as_f64().unwrap()).abs() < 1e-9);
    assert!(per < 8.0, "{per}");
    assert_eq!(d["resolved"], false);
    assert!(
        textured["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("not resolved")),
        "{textured}"
    );
}

/// `--transient` on the shipped paper case at B, on its default (texture-following) grid:
/// both flanks' 1 µm sines slide past each other on a film of about 0.3 µm, so the ridges
/// touch. The window converges in every step, no film is below round-off, asperity contact
/// carries load, and the headline outputs are the window means. Most steps start from the
/// advected previous solution, and none then needs the shifted-texture retry (which the unit
/// test `paper_case_steps_are_rescued_from_the_previous_start_and_agree` exercises).
/// Measured: 2,027 steps, 1,880 advected starts, 0 rescued (20 to 23 from the previous
/// solution), load ratio up to 0.48, mean mu 0.163, 29 to 32 s (release, 2 cores).
#[test]
fn paper_case_window_in_contact_converges_with_non_negative_films() {
    let p = problem("paper-case.toml");
    let j = run_ok(&[p.to_str().unwrap(), "--at", "B", "--transient", "--json"]);
    assert_eq!(j["texture_motion"], "moving");
    assert_eq!(j["converged"], true);
    let w = &j["window"];
    assert_eq!(w["converged_all"], true);
    assert_eq!(w["unconverged_steps"], 0);
    let rescued = w["rescued_steps"].as_u64().unwrap();
    eprintln!(
        "paper case at B, moving: {} steps, {rescued} rescued, h_min {:.3e} m, load ratio max \
         {:.3}, mean mu {:.4}",
        w["steps"],
        num(&w["min"], "h_min"),
        num(&w["max"], "contact_load_ratio"),
        num(&w["mean"], "mu")
    );
    assert!(num(&w["min"], "h_min") >= -line::FILM_ROUND_OFF);
    assert!(num(&w["max"], "contact_load_ratio") > 0.1);
    assert!(
        !warnings(&j)
            .iter()
            .any(|w| w.contains("negative minimum film")),
        "{:?}",
        warnings(&j)
    );
    assert_eq!(num(&j, "mu"), num(&w["mean"], "mu"));
    // The march's solver work: one solve per marched step plus the retries' solves, at
    // least one Newton iteration each, and the retries counted.
    let e = &w["linear_solver"];
    let marched = e["steps"].as_u64().unwrap();
    assert_eq!(
        marched,
        w["warmup_steps"].as_u64().unwrap() + w["steps"].as_u64().unwrap()
    );
    assert!(
        e["newton_iterations"].as_u64().unwrap() >= marched + e["retry_solves"].as_u64().unwrap()
    );
    assert!(e["retry_solves"].as_u64().unwrap() >= 2 * rescued, "{e}");
    assert!(
        e["advected_starts"].as_u64().unwrap() > marched / 2,
        "the advected start wins on most steps where the ridges touch (measured 1,880 of \
         2,027): {e}"
    );
    assert!(e["krylov_products"].as_u64().unwrap() > 0, "{e}");
}

/// The textured thermal line contact of the shipped paper case at B converges under grid
/// refinement with the limited Couette scheme that grids of at least 8 nodes per wavelength
/// take: on 1,024, 2,048 and 4,096 nodes (22 to 88 nodes per wavelength at the widest
/// contact) the friction coefficients lie within 1.5 % of each other (measured 2026-12-24:
/// 0.07501, 0.07480, 0.07427, at most 1.0 % apart). The first-order scheme these grids took
/// before gave 0.08088, 0.07646, 0.07505 (7.8 % apart), and 0.07452 on 8,192 nodes.
#[test]
fn textured_line_contact_converges_under_refinement_with_the_limited_scheme() {
    let mu: Vec<f64> = [1024, 2048, 4096]
        .iter()
        .map(|n| {
            let j = run_ok(&[
                problem("paper-case.toml").to_str().unwrap(),
                "--at",
                "B",
                "--nx",
                &n.to_string(),
                "--no-error-estimate",
                "--json",
            ]);
            assert_eq!(j["couette"], "limited", "{n} nodes");
            assert_eq!(j["converged"], true, "{n} nodes");
            num(&j, "mu")
        })
        .collect();
    eprintln!("mu on 1024, 2048, 4096 nodes: {mu:?}");
    let (lo, hi) = mu
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &m| {
            (a.min(m.abs()), b.max(m.abs()))
        });
    assert!(hi / lo - 1.0 < 0.015, "{mu:?}");
    assert!((0.06..0.09).contains(&lo), "{mu:?}");
}
