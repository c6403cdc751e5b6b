//! The coupled loop's moving-texture line model (`[solver] texture_motion = "moving"`): at a
//! gear position it is the `cimt ehl --transient` window (one code path), and its thermal
//! window reduces to the steady thermal solution when the texture fades.

use std::path::Path;

use cimt::coupled::{ContactModel, LineTehlOptions, PositionOutput, ProblemTehl};
use cimt::gear::GearPair;
use cimt::problem::{Problem, TextureMotion};
use cimt::run::ehl::{EhlOptions, EhlReport, run_ehl};
use cimt::run::static_position;

/// The paper case with a resolvable texture (`rq` m, wavelength 200 µm: 34 nodes per
/// wavelength at B on 256 nodes) moving with the flanks.
fn moving_problem(rq: f64) -> Problem {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("problems/paper-case.toml")).unwrap();
    let text = text
        .replace("rq = 1.0e-6", &format!("rq = {rq:e}"))
        .replace("wavelength = 20.0e-6", "wavelength = 200.0e-6")
        .replace("[solver]\n", "[solver]\ntexture_motion = \"moving\"\n");
    let p = Problem::from_toml_str(&text).unwrap();
    assert_eq!(p.solver.texture_motion, TextureMotion::Moving);
    p
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The coupled loop's contact model at the static tooth-pair input at `s`.
fn loop_output(problem: &Problem, s: f64, options: LineTehlOptions) -> PositionOutput {
    let tehl = ProblemTehl::new(problem, options).unwrap();
    let input = static_position(problem, s).unwrap().input;
    let (out, state) = tehl.solve(&input, None).unwrap();
    assert!(out.converged && state.is_some(), "{}", out.note);
    out
}

/// Isothermal, at B: the loop's moving position gives the window means (and the window's
/// thinnest film) of `cimt ehl --at B --transient` to 1e-9, on the default grid (whose half
/// grid is below the coarse warm-up's 256 nodes) and on 768 nodes (warm-up mostly on 384).
#[test]
fn moving_position_is_the_ehl_transient_window() {
    moving_position_equals_the_window(None);
    moving_position_equals_the_window(Some(768));
}

fn moving_position_equals_the_window(nodes: Option<usize>) {
    let mut p = moving_problem(0.2e-6);
    p.solver.nx = nodes.or(p.solver.nx);
    let pair = GearPair::new(p.gear_pair_spec().unwrap()).unwrap();
    let options = EhlOptions {
        at: Some("B".into()),
        transient: true,
        isothermal: true,
        ..EhlOptions::new()
    };
    let run = run_ehl(&p, &options).unwrap();
    assert!(run.failure.is_none(), "{:?}", run.failure);
    let EhlReport::Line(r) = run.report else {
        panic!("line report expected")
    };
    let w = r.window.as_ref().expect("a --transient window");
    let coarse_nodes = nodes.map_or(0, |n| (n - 1) / 2 + 1);
    assert_eq!(w.coarse_warmup_nodes, coarse_nodes, "{nodes:?}");
    let out = loop_output(
        &p,
        pair.s_b,
        LineTehlOptions {
            isothermal: true,
            ..LineTehlOptions::of(&p)
        },
    );
    let pairs = [
        ("h_central", w.mean.h_central, out.h_central),
        ("h_min", w.min.h_min, out.h_min),
        ("friction", w.mean.friction, out.friction),
        ("mu", w.mean.mu, out.mu),
        ("C_m", w.mean.c_m, out.c_m),
    ];
    for (name, ehl, coupled) in pairs {
        assert!(
            rel(coupled, ehl) < 1e-9,
            "{name}: {ehl:e} (cimt ehl --transient) vs {coupled:e} (coupled loop)"
        );
    }
    // The loop's position carries the window's spread (positions.csv), the same window's.
    let spread = out.window.expect("a moving position's window");
    assert_eq!(spread.steps, w.steps);
    let change = w.mean_change.expect("a doubled window");
    for (name, ehl, coupled) in [
        ("mean_change", change, spread.mean_change),
        ("beats", w.beats.expect("two textured flanks"), spread.beats),
        ("mu_min", w.min.mu, spread.mu_min),
        ("mu_max", w.max.mu, spread.mu_max),
        ("mu_std", w.std.mu, spread.mu_std),
        ("C_m_std", w.std.c_m, spread.c_m_std),
    ] {
        assert!(
            rel(coupled, ehl) < 1e-9,
            "{name}: {ehl:e} (cimt ehl --transient) vs {coupled:e} (coupled loop)"
        );
    }
    assert!(spread.mu_min < out.mu && out.mu < spread.mu_max && spread.mu_std > 0.0);
    // Its time step (positions.csv window_dt) is the window's: one cell of the position's
    // grid at the entrainment speed.
    let rpm = p.operating.as_ref().expect("a gear problem").speed_rpm;
    let at_b = pair.point(pair.s_b, rpm);
    let ue = 0.5 * (at_b.u1 + at_b.u2);
    assert!(
        rel(spread.dt, w.dt) < 1e-12,
        "dt {:e} vs {:e}",
        spread.dt,
        w.dt
    );
    assert!(
        rel(spread.dt, out.grid_spacing / ue) < 1e-9,
        "dt {:e} against dx / u_e = {:e}",
        spread.dt,
        out.grid_spacing / ue
    );
    // The window saw the texture: the film ripples by more than 10 % of its mean.
    assert!(
        w.max.h_central - w.min.h_central > 0.1 * w.mean.h_central,
        "central film {:e}..{:e}",
        w.min.h_central,
        w.max.h_central
    );
}

/// Thermal, at B: a 1 nm texture moving with the flanks gives the smooth thermal solution
/// (friction, central film and C_m to 0.05 %, the contact temperature to 0.05 K; measured
/// 3e-5 and 1.4 mK): the window-mean heat feeds the same flash-temperature coupling as the
/// steady solve, and the window's second-order characteristic step has the steady solve's
/// fixed point (with the first-order Couette scheme of steady textured solves the central
/// film was 2 % and the friction 1 % off). The window's thinnest film lies below the smooth
/// one by at most the composite's peak, 2 sqrt(2) rq (measured 2.6 nm of 2.8).
#[test]
fn faint_moving_texture_thermal_window_is_the_smooth_thermal_solution() {
    let p = moving_problem(1e-9);
    let pair = GearPair::new(p.gear_pair_spec().unwrap()).unwrap();
    let moving = loop_output(&p, pair.s_b, LineTehlOptions::of(&p));
    let smooth = loop_output(
        &p,
        pair.s_b,
        LineTehlOptions {
            smooth: true,
            ..LineTehlOptions::of(&p)
        },
    );
    assert!(moving.thermal_iterations > 0 && smooth.thermal_iterations > 0);
    for (name, a, b) in [
        ("friction", moving.friction, smooth.friction),
        ("h_central", moving.h_central, smooth.h_central),
        ("C_m", moving.c_m, smooth.c_m),
    ] {
        assert!(rel(a, b) < 5e-4, "{name}: moving {a:e} vs smooth {b:e}");
    }
    let dip = smooth.h_min - moving.h_min;
    let peak = 2.0 * 2f64.sqrt() * 1e-9;
    assert!(
        dip > 0.0 && dip < 1.05 * peak,
        "thinnest film {:e} (moving) vs {:e} (smooth)",
        moving.h_min,
        smooth.h_min
    );
    let dt = (moving.max_contact_temperature - smooth.max_contact_temperature).abs();
    assert!(dt < 0.05, "contact temperature differs by {dt} K");
    // The heat does something: the flash temperature is well above the tolerance.
    assert!(
        smooth.flash_temperature_max > 5.0,
        "{}",
        smooth.flash_temperature_max
    );
}

/// A moving thermal position started from the converged rise of the same position on half
/// the nodes (`ContactModel::seed` / `solve_seeded`, what `cimt simulate` does from its error
/// estimate's run, model §13) reaches the cold start's fixed point in fewer thermal windows:
/// at B (0.3 µm, 200 µm texture, 256 nodes against a seed from 128) the window means of the
/// friction, the central film and `C_m` agree to 1e-3 relative and the flash temperature to
/// the window's thermal tolerance, 0.5 % of the largest rise (measured: 7 windows against 3,
/// 3e-5 to 4e-5 relative, 2 mK of a 0.08 K tolerance).
#[test]
fn a_seeded_moving_thermal_position_reaches_the_cold_fixed_point_in_fewer_windows() {
    let p = moving_problem(0.3e-6);
    let pair = GearPair::new(p.gear_pair_spec().unwrap()).unwrap();
    let input = static_position(&p, pair.s_b).unwrap().input;
    let model = |nodes: usize| {
        ProblemTehl::new(
            &p,
            LineTehlOptions {
                nodes,
                ..LineTehlOptions::of(&p)
            },
        )
        .unwrap()
    };
    let (fine, coarse) = (model(256), model(128));
    let (c_out, c_state) = coarse.solve(&input, None).unwrap();
    assert!(c_out.converged, "{}", c_out.note);
    let seed = coarse
        .seed(&c_state.unwrap())
        .expect("a moving thermal seed");
    assert_eq!(seed.x.len(), 128);
    let (cold, _) = fine.solve(&input, None).unwrap();
    let (seeded, state) = fine.solve_seeded(&input, &seed).unwrap();
    assert!(cold.converged && seeded.converged && state.is_some());
    eprintln!(
        "thermal windows: cold {}, seeded {}; mu {:.6} vs {:.6}, h_c {:e} vs {:e}, C_m {:e} vs \
         {:e}, flash {:.3} vs {:.3} K",
        cold.thermal_iterations,
        seeded.thermal_iterations,
        cold.mu,
        seeded.mu,
        cold.h_central,
        seeded.h_central,
        cold.c_m,
        seeded.c_m,
        cold.flash_temperature_max,
        seeded.flash_temperature_max
    );
    assert!(
        seeded.thermal_iterations < cold.thermal_iterations,
        "{} vs {} windows",
        seeded.thermal_iterations,
        cold.thermal_iterations
    );
    for (name, a, b, tol) in [
        ("friction", seeded.friction, cold.friction, 1e-3),
        ("h_central", seeded.h_central, cold.h_central, 1e-3),
        ("C_m", seeded.c_m, cold.c_m, 1e-3),
    ] {
        assert!(rel(a, b) < tol, "{name}: seeded {a:e} vs cold {b:e}");
    }
    let tolerance = 0.005 * cold.flash_temperature_max;
    let d = (seeded.flash_temperature_max - cold.flash_temperature_max).abs();
    assert!(d < tolerance, "flash temperature differs by {d} K");
}
