//! The `[solver]` keys of the EHL solves do what they say: `ehl_max_iterations` limits the
//! Newton steps, `pressure_tolerance` sets where Newton stops, the deprecated `load_tolerance`
//! is accepted with a warning and changes nothing.

use std::path::Path;

use cimt::problem::Problem;
use cimt::run::ehl::{EhlOptions, EhlReport, run_ehl};

/// The paper case with `extra` appended to its `[solver]` section.
fn with_solver_keys(extra: &str) -> Problem {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("problems/paper-smooth.toml")).unwrap();
    let text = text.replacen("[solver]", &format!("[solver]\n{extra}"), 1);
    Problem::from_toml_str(&text).unwrap()
}

fn line_at_b(p: &Problem) -> (cimt::run::ehl::LineReport, Option<String>) {
    let options = EhlOptions {
        at: Some("B".into()),
        model: Some("line".into()),
        isothermal: true,
        ..EhlOptions::new()
    };
    let run = run_ehl(p, &options).unwrap();
    match run.report {
        EhlReport::Line(r) => (r, run.failure),
        EhlReport::Area(_) => unreachable!("line model asked"),
    }
}

#[test]
fn ehl_max_iterations_limits_the_newton_steps() {
    let (free, failure) = line_at_b(&with_solver_keys(""));
    assert!(failure.is_none() && free.converged);
    assert!(free.iterations >= 2, "{} Newton steps", free.iterations);
    let (capped, failure) = line_at_b(&with_solver_keys("ehl_max_iterations = 1"));
    assert!(!capped.converged);
    let msg = failure.expect("a failure message");
    assert!(msg.contains("did not converge"), "{msg}");
    // The limit is per grid level (the reported count sums the levels of the grid
    // sequencing): one step per level is far fewer than the free solve takes.
    assert!(
        capped.iterations < free.iterations,
        "capped {} vs free {} Newton steps",
        capped.iterations,
        free.iterations
    );
}

#[test]
fn pressure_tolerance_sets_where_newton_stops() {
    let (tight, _) = line_at_b(&with_solver_keys("pressure_tolerance = 1e-12"));
    let (loose, _) = line_at_b(&with_solver_keys("pressure_tolerance = 1e-3"));
    let (default, _) = line_at_b(&with_solver_keys(""));
    assert!(tight.converged && loose.converged && default.converged);
    assert!(
        loose.iterations < tight.iterations,
        "loose {} vs tight {} Newton steps",
        loose.iterations,
        tight.iterations
    );
    // The default (1e-9) and 1e-12 agree far below the looser tolerance's error.
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(default.h_central, tight.h_central) < 1e-6);
    assert!(rel(loose.h_central, tight.h_central) < 1e-2);
}

#[test]
fn load_tolerance_is_accepted_with_a_warning_and_changes_nothing() {
    let (with, _) = line_at_b(&with_solver_keys("load_tolerance = 1e-4"));
    let (without, _) = line_at_b(&with_solver_keys(""));
    assert_eq!(with.h_central, without.h_central);
    assert_eq!(with.mu, without.mu);
    assert!(
        with.warnings.iter().any(|w| w.contains("load_tolerance")),
        "{:?}",
        with.warnings
    );
    assert!(
        !without
            .warnings
            .iter()
            .any(|w| w.contains("load_tolerance"))
    );
}
