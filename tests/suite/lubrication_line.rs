//! The Newton line-contact EHL solver against film formulas, Hertz, and conservation laws.

use cimt::lubrication::film_formulas::{
    moes_line_central, pan_hamrock_line_central, pan_hamrock_line_min,
};
use cimt::lubrication::line::{
    self, LineContact, LineProblem, LineSolution, LineSolverSettings, Rheology,
};
use cimt::lubrication::{LimitingShear, Lubricant};

const R: f64 = 11.4e-3;
const E: f64 = 229e9;
const ETA0: f64 = 0.1;

/// The paper case at the pitch point (docs/model.md §17), pure rolling: M ≈ 5.8, L ≈ 22.
fn paper_case(dh_b: f64) -> LineContact {
    LineContact {
        load_per_length: 1.95e5,
        radius: R,
        e_reduced: E,
        u1: 2.18,
        u2: 2.18,
        lubricant: Lubricant {
            dh_b,
            ..Lubricant::default()
        },
        temperature: 313.15,
    }
}

/// A pure-rolling contact with target Moes M and L at load w' (eta0 = 0.1 Pa s; u and alpha
/// chosen to hit M and L).
fn moes_case(m: f64, l: f64, w: f64, dh_b: f64) -> LineContact {
    let big_w = w / (E * R);
    let two_u = (big_w / m).powi(2);
    let u = two_u * E * R / (2.0 * ETA0);
    let alpha = l / (two_u.powf(0.25) * E);
    let lub = Lubricant {
        dh_b,
        ..Lubricant::with_alpha(ETA0, alpha).unwrap()
    };
    LineContact {
        load_per_length: w,
        radius: R,
        e_reduced: E,
        u1: u,
        u2: u,
        lubricant: lub,
        temperature: 313.15,
    }
}

fn settings(nodes: usize, x_start: f64) -> LineSolverSettings {
    LineSolverSettings {
        nodes,
        x_start,
        rheology: Rheology::Newtonian,
        ..Default::default()
    }
}

fn solve(c: &LineContact, s: &LineSolverSettings) -> LineSolution {
    let sol = line::solve_dense(&LineProblem::smooth(c.clone()), s).unwrap();
    assert!(
        sol.converged(),
        "not converged: {:?} residual {:.2e}",
        sol.status,
        sol.residual
    );
    sol
}

fn check_basic(sol: &LineSolution, w: f64) {
    assert!(sol.load_error < 1e-6, "load error {:.2e}", sol.load_error);
    assert!(((sol.load - w) / w).abs() < 1e-6);
    assert!(sol.pressure.iter().all(|&p| p >= 0.0), "negative pressure");
    assert!(sol.pressure[0] == 0.0 && *sol.pressure.last().unwrap() == 0.0);
}

/// (M, L, w', nodes, x_start) spanning M ≈ 6 .. 500.
const CASES: [(f64, f64, f64, usize, f64); 6] = [
    (5.8, 22.0, 1.95e5, 512, -4.5),
    (12.0, 10.0, 3.1e5, 512, -4.5),
    (30.0, 10.0, 3.1e5, 512, -4.5),
    (80.0, 8.0, 3.1e5, 1024, -2.5),
    (200.0, 6.0, 3.1e5, 1024, -2.5),
    (500.0, 5.0, 3.1e5, 1024, -2.5),
];

/// Central film (incompressible, the assumption of Moes' fit) within 10 % of Moes, and the
/// minimum film (Dowson–Higginson compressible) within 10 % of Pan–Hamrock, at six conditions.
#[test]
fn smooth_film_matches_moes_and_pan_hamrock() {
    for &(m, l, w, n, xs) in &CASES {
        let inc = moes_case(m, l, w, 1.0);
        let fi = inc.film_inputs();
        assert!((fi.moes_m() / m - 1.0).abs() < 1e-9 && (fi.moes_l() / l - 1.0).abs() < 1e-9);
        let s = settings(n, xs);
        let a = solve(&inc, &s);
        check_basic(&a, w);
        let moes = moes_line_central(&fi);
        let e_c = a.central_film / moes - 1.0;
        let comp = moes_case(m, l, w, 1.34);
        let b = solve(&comp, &s);
        check_basic(&b, w);
        let ph_min = pan_hamrock_line_min(&fi);
        let ph_c = pan_hamrock_line_central(&fi);
        let e_m = b.min_film / ph_min - 1.0;
        println!(
            "M {m:5.1} L {l:4.1} p_H {:.3e}: h_c(inc) {:.4e} Moes {:.4e} ({:+.1}%) | h_min(DH) {:.4e} PH {:.4e} ({:+.1}%) | h_c(DH) {:.4e} PH {:.4e} ({:+.1}%) | iters {} {}",
            a.hertz.max_pressure,
            a.central_film,
            moes,
            100.0 * e_c,
            b.min_film,
            ph_min,
            100.0 * e_m,
            b.central_film,
            ph_c,
            100.0 * (b.central_film / ph_c - 1.0),
            a.iterations,
            b.iterations
        );
        assert!(
            e_c.abs() < 0.10,
            "M {m} L {l}: h_c {:.4e} vs Moes {moes:.4e}",
            a.central_film
        );
        assert!(
            e_m.abs() < 0.10,
            "M {m} L {l}: h_min {:.4e} vs Pan-Hamrock {ph_min:.4e}",
            b.min_film
        );
        assert!(b.min_film < b.central_film);
    }
}

#[test]
fn paper_case_spike_and_constriction() {
    let c = paper_case(1.34);
    let sol = solve(&c, &settings(512, -4.5));
    check_basic(&sol, c.load_per_length);
    let b = sol.hertz.half_width;
    // Film magnitudes of docs/model.md §17 (h_c 1.0–1.3 µm).
    assert!(
        sol.central_film > 1.0e-6 && sol.central_film < 1.3e-6,
        "h_c {:.3e}",
        sol.central_film
    );
    // A local pressure maximum downstream of the centre, above the pressure at the centre,
    // with a dip between.
    let n = sol.x.len();
    let ic = sol.x.iter().position(|&x| x >= 0.0).unwrap();
    let ispike = (ic..n - 1)
        .max_by(|&i, &j| sol.pressure[i].total_cmp(&sol.pressure[j]))
        .unwrap();
    assert!(
        sol.x[ispike] > 0.5 * b,
        "spike at x/b = {}",
        sol.x[ispike] / b
    );
    assert!(
        sol.pressure[ispike] > sol.pressure[ispike - 1]
            && sol.pressure[ispike] > sol.pressure[ispike + 1]
    );
    let dip = (ic..ispike)
        .map(|i| sol.pressure[i])
        .fold(f64::INFINITY, f64::min);
    assert!(dip < sol.pressure[ispike] && sol.pressure[ispike] > sol.pressure[ic]);
    println!(
        "paper case: h_c {:.4e} h_min {:.4e} at x/b {:.3}, spike {:.3e} Pa at x/b {:.3}",
        sol.central_film,
        sol.min_film,
        sol.min_film_x / b,
        sol.pressure[ispike],
        sol.x[ispike] / b
    );
    // Constriction: h_min < h_c near the outlet.
    assert!(sol.min_film < 0.95 * sol.central_film);
    assert!(
        sol.min_film_x > 0.5 * b && sol.min_film_x < 1.5 * b,
        "h_min at x/b = {}",
        sol.min_film_x / b
    );
}

#[test]
fn heavy_load_pressure_is_hertzian_away_from_spike() {
    let (m, l, w, n, xs) = CASES[5];
    let c = moes_case(m, l, w, 1.34);
    let sol = solve(&c, &settings(n, xs));
    check_basic(&sol, w);
    let b = sol.hertz.half_width;
    let ph = sol.hertz.max_pressure;
    assert!(ph > 0.95e9 && ph < 1.05e9, "p_H {ph:.3e}");
    let mut worst = 0.0f64;
    for (x, p) in sol.x.iter().zip(&sol.pressure) {
        let xb = x / b;
        if (-0.9..=0.8).contains(&xb) {
            worst = worst.max((p - ph * (1.0 - xb * xb).sqrt()).abs() / ph);
        }
    }
    println!(
        "heavy load: max |p - Hertz| / p_H on [-0.9, 0.8] b = {worst:.3e}, p_max/p_H = {:.3}",
        sol.peak_pressure / ph
    );
    assert!(worst < 0.03, "max |p - Hertz| / p_H = {worst:.3e}");
}

#[test]
fn grid_convergence_of_central_film() {
    for (c, xs) in [
        (paper_case(1.34), -4.5),
        (moes_case(30.0, 10.0, 3.1e5, 1.34), -4.5),
    ] {
        let coarse = solve(&c, &settings(512, xs));
        let fine = solve(&c, &settings(1024, xs));
        let d = (fine.central_film / coarse.central_film - 1.0).abs();
        let dm = (fine.min_film / coarse.min_film - 1.0).abs();
        println!(
            "h_c 512 {:.5e} 1024 {:.5e} change {:.2e}; h_min change {:.2e}",
            coarse.central_film, fine.central_film, d, dm
        );
        assert!(d < 0.02, "h_c changes by {d:.3e} on halving the grid step");
    }
}

#[test]
fn friction_outputs_with_sliding() {
    // Paper pitch-point speeds with 20 % slide-to-roll, Ree–Eyring.
    let mut c = paper_case(1.34);
    c.u1 = 2.18 * 1.1;
    c.u2 = 2.18 * 0.9;
    let s = LineSolverSettings {
        nodes: 512,
        rheology: Rheology::ReeEyring,
        ..Default::default()
    };
    let sol = solve(&c, &s);
    check_basic(&sol, c.load_per_length);
    let u_s = c.sliding_speed();
    // No asperity contact on a smooth surface.
    assert_eq!(sol.contact_load_ratio, 0.0);
    // F_s = C_m u_s (no contact cells) and equals the mid-film friction of Eq. 21.
    assert!((sol.sliding_friction - sol.damping * u_s).abs() <= 1e-9 * sol.sliding_friction.abs());
    assert!((sol.friction_force / sol.sliding_friction - 1.0).abs() < 1e-9);
    // Independent recomputation of Eq. 21 from the fields: Σ tau0 asinh(eta u_s/(tau0 h)) dx.
    let l = &c.lubricant;
    let dx = sol.x[1] - sol.x[0];
    let f: f64 = (0..sol.x.len())
        .map(|i| {
            let eta = l.viscosity(sol.pressure[i], c.temperature);
            l.tau0 * (eta * u_s / (l.tau0 * sol.film[i])).asinh() * dx
        })
        .sum();
    assert!(
        (sol.friction_force / f - 1.0).abs() < 1e-9,
        "{} vs {f}",
        sol.friction_force
    );
    // Pure Ree–Eyring has no ceiling: mu well above boundary values is expected
    // (docs/model.md §6).
    assert!(
        sol.friction_coefficient > 0.0,
        "mu {}",
        sol.friction_coefficient
    );
    println!(
        "Ree-Eyring mu {:.4} C_m {:.4e} N s/m^2 F_r {:.4e} N/m",
        sol.friction_coefficient, sol.damping, sol.rolling_friction
    );
    // Limiting shear lowers the friction.
    c.lubricant.limiting_shear = LimitingShear::Proportional { lambda: 0.03 };
    let lim = solve(&c, &s);
    assert!(lim.friction_coefficient <= sol.friction_coefficient + 1e-12);
    assert!(
        lim.friction_coefficient <= 0.03 + 1e-9,
        "mu {}",
        lim.friction_coefficient
    );
    // Eyring -> Newtonian as tau0 -> infinity (same film, Newtonian shear).
    let mut cn = paper_case(1.34);
    cn.u1 = c.u1;
    cn.u2 = c.u2;
    cn.lubricant.tau0 = 1e20;
    let ey = solve(&cn, &s);
    let nw = solve(
        &cn,
        &LineSolverSettings {
            rheology: Rheology::Newtonian,
            ..s.clone()
        },
    );
    assert!((ey.central_film / nw.central_film - 1.0).abs() < 1e-8);
    assert!((ey.friction_force / nw.friction_force - 1.0).abs() < 1e-6);
}

#[test]
fn textured_contact_carries_asperity_load() {
    // A stationary sinusoidal profile (amplitude 0.9 µm, wavelength 40 µm) on the paper case
    // (h_c ≈ 1.17 µm smooth). The crests flatten elastically (micro-EHL); cells with a film
    // below `contact_film` = 0.7 µm count as contact, to exercise the accounting.
    let amp = 0.9e-6;
    let c = paper_case(1.34);
    let s = LineSolverSettings {
        nodes: 1024,
        rheology: Rheology::Newtonian,
        couette: cimt::lubrication::CouetteScheme::FirstOrder,
        contact_film: 0.7e-6,
        ..Default::default()
    };
    let b = c.hertz().unwrap().half_width;
    let dx = s.dx() * b;
    let texture: Vec<f64> = (0..s.nodes)
        .map(|i| {
            let x = s.x_start * b + i as f64 * dx;
            amp * (2.0 * std::f64::consts::PI * x / 40e-6).cos()
        })
        .collect();
    let problem = LineProblem {
        contact: c.clone(),
        texture,
        temperature_rise: Vec::new(),
        squeeze: None,
    };
    let sol = line::solve_dense(&problem, &s).unwrap();
    println!(
        "textured: {:?} iters {} h_min {:.3e} contact ratio {:.3} p_max {:.3e}",
        sol.status, sol.iterations, sol.min_film, sol.contact_load_ratio, sol.peak_pressure
    );
    assert!(
        sol.converged(),
        "{:?} residual {:.2e}",
        sol.status,
        sol.residual
    );
    check_basic(&sol, c.load_per_length);
    assert!(sol.contact_load_ratio > 0.0 && sol.contact_load_ratio < 1.0);
    // Independent recomputation of the ratio from the fields: each cell carries the share
    // w = clamp(1 - h / contact_film, 0, 1) of its pressure by asperity contact.
    let (mut pc, mut pt) = (0.0, 0.0);
    for (h, p) in sol.film.iter().zip(&sol.pressure) {
        pt += p;
        pc += (1.0 - h / 0.7e-6).clamp(0.0, 1.0) * p;
    }
    assert!((sol.contact_load_ratio - pc / pt).abs() < 1e-12);
    // The texture ripples the pressure far above the smooth peak.
    assert!(sol.peak_pressure > 2.0 * sol.hertz.max_pressure);
}

#[test]
fn transient_step_from_steady_state_stays_steady_and_squeeze_carries_load() {
    let c = paper_case(1.34);
    let s = settings(256, -4.5);
    let steady = solve(&c, &s);
    // An implicit-Euler step whose previous level is the steady state returns it.
    let dt = 1e-6;
    let p = LineProblem {
        squeeze: Some(line::Squeeze {
            dt,
            previous_mass_per_area: steady.mass_per_area.clone(),
            older_mass_per_area: Vec::new(),
            scheme: line::TimeScheme::ImplicitEuler,
        }),
        ..LineProblem::smooth(c.clone())
    };
    let mut d = cimt::lubrication::DenseLineDeformation::hertzian(s.nodes, s.dx());
    let step = line::solve(&p, &s, &mut d, Some(&steady)).unwrap();
    assert!(step.converged());
    let dh = (step.central_film / steady.central_film - 1.0).abs();
    assert!(
        dh < 1e-8,
        "steady state moved by {dh:.2e} in a transient step"
    );
    // A sudden 20 % load rise: squeeze film resists, so after one short step the film is
    // thicker than the new steady film (the film cannot drain instantly).
    let mut c2 = c.clone();
    c2.load_per_length *= 1.2;
    let steady2 = solve(&c2, &s);
    let p2 = LineProblem {
        squeeze: Some(line::Squeeze {
            dt,
            previous_mass_per_area: steady.mass_per_area.clone(),
            older_mass_per_area: Vec::new(),
            scheme: line::TimeScheme::ImplicitEuler,
        }),
        ..LineProblem::smooth(c2.clone())
    };
    let mut d2 = cimt::lubrication::DenseLineDeformation::hertzian(s.nodes, s.dx());
    let jump = line::solve(&p2, &s, &mut d2, Some(&steady)).unwrap();
    assert!(jump.converged(), "{:?}", jump.status);
    check_basic(&jump, c2.load_per_length);
    println!(
        "squeeze: h_c old steady {:.4e}, after step {:.4e}, new steady {:.4e}",
        steady.central_film, jump.central_film, steady2.central_film
    );
    assert!(jump.central_film > steady2.central_film);
}

/// Solves `problem` with the dense path (dense deformation, dense LU every Newton step) and
/// the fast path (DC-FFT deformation, GMRES with the banded preconditioner) and checks that
/// both reach the same discrete solution: h_c, h_min, p_max and h0 within 1e-6 relative.
fn fast_equals_dense(label: &str, problem: &LineProblem, s: &LineSolverSettings) {
    use cimt::lubrication::line::NewtonLinearSolver;
    use cimt::lubrication::{DenseLineDeformation, FftLineDeformation};
    let dense_settings = LineSolverSettings {
        linear_solver: NewtonLinearSolver::DenseLu,
        ..s.clone()
    };
    let fast_settings = LineSolverSettings {
        linear_solver: NewtonLinearSolver::Gmres,
        ..s.clone()
    };
    let mut dd = DenseLineDeformation::hertzian(s.nodes, s.dx());
    let dense = line::solve(problem, &dense_settings, &mut dd, None).unwrap();
    let mut df = FftLineDeformation::hertzian(s.nodes, s.dx()).unwrap();
    let fast = line::solve(problem, &fast_settings, &mut df, None).unwrap();
    println!(
        "{label}: dense {:?} {} its; fast {:?} {} its, {} GMRES its, {} dense steps",
        dense.status,
        dense.iterations,
        fast.status,
        fast.iterations,
        fast.linear_iterations,
        fast.dense_steps
    );
    assert!(dense.converged() && fast.converged(), "{label}");
    assert_eq!(dense.linear_iterations, 0, "{label}: dense path used GMRES");
    assert!(
        fast.linear_iterations > 0,
        "{label}: fast path did not use GMRES"
    );
    check_basic(&fast, problem.contact.load_per_length);
    for (name, a, b) in [
        ("h_c", dense.central_film, fast.central_film),
        ("h_min", dense.min_film, fast.min_film),
        ("p_max", dense.peak_pressure, fast.peak_pressure),
        ("h0", dense.h0, fast.h0),
    ] {
        let rel = (a - b).abs() / a.abs();
        println!("  {name}: dense {a:.12e} fast {b:.12e} rel {rel:.2e}");
        assert!(
            rel < 1e-6,
            "{label} {name}: dense {a:e} fast {b:e} (rel {rel:.2e})"
        );
    }
}

#[test]
fn fast_newton_krylov_equals_dense_newton() {
    // (a) Heavy smooth case at p_H ≈ 1 GPa (the benchmark case), 512 nodes.
    let heavy = LineContact {
        load_per_length: 3.1e5,
        ..paper_case(1.34)
    };
    fast_equals_dense(
        "heavy smooth",
        &LineProblem::smooth(heavy),
        &settings(512, -4.5),
    );
    // (b) Textured: a stationary sine of amplitude 0.5 h_c and wavelength b/4 on the paper
    // case (first-order Couette, as the CLI uses with textures).
    let c = paper_case(1.34);
    let s = LineSolverSettings {
        couette: cimt::lubrication::CouetteScheme::FirstOrder,
        ..settings(512, -4.5)
    };
    let smooth = solve(&c, &s);
    let b = c.hertz().unwrap().half_width;
    let amp = 0.5 * smooth.central_film;
    let texture: Vec<f64> = (0..s.nodes)
        .map(|i| {
            let x = (s.x_start + i as f64 * s.dx()) * b;
            amp * (2.0 * std::f64::consts::PI * x / (0.25 * b)).sin()
        })
        .collect();
    let textured = LineProblem {
        texture,
        ..LineProblem::smooth(c.clone())
    };
    fast_equals_dense("textured", &textured, &s);
    // (c) Ree–Eyring with sliding (slide-to-roll ratio 0.3).
    let sliding = LineContact {
        u1: 2.5,
        u2: 1.86,
        ..paper_case(1.34)
    };
    let s = LineSolverSettings {
        rheology: Rheology::ReeEyring,
        ..settings(512, -4.5)
    };
    fast_equals_dense("Ree-Eyring sliding", &LineProblem::smooth(sliding), &s);
}

#[test]
fn non_converged_gmres_level_is_redone_by_the_dense_newton() {
    // Three Newton steps cannot converge from Hertz: the GMRES level fails, and the solver
    // redoes it from the same start with the dense LU, so the result is exactly the dense
    // solve's (same start, same steps), with the work of both attempts counted.
    use cimt::lubrication::DenseLineDeformation;
    use cimt::lubrication::line::{NewtonLinearSolver, SolveStatus};
    let c = paper_case(1.34);
    let base = LineSolverSettings {
        max_iterations: 3,
        grid_sequencing: false,
        ..settings(256, -4.5)
    };
    let run = |linear_solver| {
        let s = LineSolverSettings {
            linear_solver,
            ..base.clone()
        };
        let mut d = DenseLineDeformation::hertzian(s.nodes, s.dx());
        line::solve(&LineProblem::smooth(c.clone()), &s, &mut d, None).unwrap()
    };
    let dense = run(NewtonLinearSolver::DenseLu);
    let fast = run(NewtonLinearSolver::Gmres);
    assert_eq!(dense.status, SolveStatus::MaxIterations);
    assert_eq!(fast.status, dense.status);
    assert_eq!(
        fast.pressure, dense.pressure,
        "rescued result differs from the dense one"
    );
    assert_eq!(fast.h0, dense.h0);
    assert_eq!(dense.iterations, 3);
    assert_eq!(fast.iterations, 6, "both attempts counted");
    assert_eq!(dense.dense_steps, 3);
    // The dense attempt's 3 steps, plus any step the GMRES attempt had to take densely.
    assert!(fast.dense_steps >= 3 && fast.dense_steps <= 6);
    assert!(fast.linear_iterations > 0);
}
