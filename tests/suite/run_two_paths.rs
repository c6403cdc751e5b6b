//! One code path for a contact at a gear position: `cimt ehl --at X` (the library's
//! [`run_ehl`]) and the coupled loop's contact model solving the same tooth-pair input give the
//! same film, friction and C_m, for the line and the strip model.

use std::path::Path;

use cimt::coupled::{ContactModel, LineTehlOptions, ProblemTehl};
use cimt::gear::GearPair;
use cimt::problem::Problem;
use cimt::run::ehl::{EhlOptions, EhlReport, run_ehl};
use cimt::run::static_position;

fn problem(name: &str) -> Problem {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    Problem::load(root.join("problems").join(name)).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// `(h_central, h_min, friction, mu, C_m)` of `cimt ehl` at `at` with `model`.
fn ehl_numbers(problem: &Problem, at: &str, model: &str) -> [f64; 5] {
    let options = EhlOptions {
        at: Some(at.into()),
        model: Some(model.into()),
        ..EhlOptions::new()
    };
    let run = run_ehl(problem, &options).unwrap();
    assert!(run.failure.is_none(), "{:?}", run.failure);
    match run.report {
        EhlReport::Line(r) => [r.h_central, r.h_min, r.friction, r.mu, r.c_m],
        EhlReport::Area(r) => [r.h_central, r.h_min, r.friction, r.mu, r.c_m],
    }
}

/// The same numbers from the coupled loop's contact model at the static tooth-pair input.
fn loop_numbers(problem: &Problem, s: f64) -> [f64; 5] {
    let tehl = ProblemTehl::new(problem, LineTehlOptions::of(problem)).unwrap();
    let input = static_position(problem, s).unwrap().input;
    let (out, state) = tehl.solve(&input, None).unwrap();
    assert!(out.converged && state.is_some(), "{}", out.note);
    [out.h_central, out.h_min, out.friction, out.mu, out.c_m]
}

fn assert_same(problem: &Problem, at: &str, s: f64, model: &str) {
    let a = ehl_numbers(problem, at, model);
    let b = loop_numbers(problem, s);
    for (name, (x, y)) in ["h_central", "h_min", "friction", "mu", "C_m"]
        .iter()
        .zip(a.iter().zip(&b))
    {
        assert!(
            rel(*x, *y) < 1e-9,
            "{model} at {at}: {name} {x:e} (cimt ehl) vs {y:e} (coupled loop)"
        );
    }
}

/// Line model, textured (Case 2 sine), thermal, at B (single pair) and D.
#[test]
fn line_model_at_a_gear_position_is_the_coupled_loops_solve() {
    let p = problem("paper-case.toml");
    let pair = GearPair::new(p.gear_pair_spec().unwrap()).unwrap();
    assert_same(&p, "B", pair.s_b, "line");
    assert_same(&p, "D", pair.s_d, "line");
}

/// Strip model, dimples, thermal, at B.
#[test]
fn strip_model_at_a_gear_position_is_the_coupled_loops_solve() {
    let p = problem("paper-dimples-strip.toml");
    let pair = GearPair::new(p.gear_pair_spec().unwrap()).unwrap();
    assert_same(&p, "B", pair.s_b, "strip");
}
