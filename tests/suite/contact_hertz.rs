//! The dry-contact solver against Hertz (sphere and cylinder on a flat) and Westergaard
//! (a periodic sinusoid), with the solution's own constraints checked.

use cimt::contact::analytic::{
    hertz_cylinder, hertz_sphere, westergaard_full_contact_pressure, westergaard_half_width,
};
use cimt::contact::{
    Body, Boundary, DryContact, DrySettings, FftDeformation, Loading, body_profile, solve_dry,
};

const E_PRIME: f64 = 2.31e11;

/// p >= 0, gap >= 0 to the tolerance, complementarity, load balance.
fn check_constraints(sol: &DryContact, target_mean: f64, sigma: f64, tol: f64) {
    assert!(sol.converged, "not converged: residual {:e}", sol.residual);
    assert!(sol.pressure.iter().all(|p| *p >= 0.0), "negative pressure");
    let load_err = (sol.mean_pressure - target_mean).abs() / target_mean;
    assert!(load_err < 1e-10, "load balance {load_err:e}");
    let min_gap = sol.gap.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(
        min_gap > -10.0 * tol * sigma,
        "gap {min_gap:e} (sigma {sigma:e})"
    );
    let psum: f64 = sol.pressure.iter().sum();
    let comp: f64 = sol
        .pressure
        .iter()
        .zip(&sol.gap)
        .map(|(p, g)| p * g.abs())
        .sum();
    assert!(
        comp / (psum * sigma) < 10.0 * tol,
        "complementarity {:e}",
        comp / (psum * sigma)
    );
    // residual history is recorded once per iteration and ends with the final residual
    assert_eq!(sol.residual_history.len(), sol.iterations);
    assert_eq!(*sol.residual_history.last().unwrap(), sol.residual);
    assert_eq!(sol.evaluations, 2 * sol.iterations + 1);
}

fn rms(s: &[f64]) -> f64 {
    let m = s.iter().sum::<f64>() / s.len() as f64;
    (s.iter().map(|x| (x - m).powi(2)).sum::<f64>() / s.len() as f64).sqrt()
}

#[test]
fn hertz_sphere_on_flat() {
    let (n, dx, r) = (256usize, 1e-6_f64, 0.01);
    let a_target = 64.0 * dx; // 128 cells across the contact diameter
    let w = 2.0 * E_PRIME * a_target.powi(3) / (3.0 * r);
    let h = hertz_sphere(w, r, E_PRIME);
    let s = body_profile(Body::Sphere(r), n, n, dx, dx);
    let mut op = FftDeformation::surface(n, n, dx, dx, E_PRIME, Boundary::Isolated).unwrap();
    let mean = w / ((n * n) as f64 * dx * dx);
    let settings = DrySettings::default();
    let sol = solve_dry(&mut op, &s, Loading::MeanPressure(mean), &settings, None).unwrap();
    check_constraints(&sol, mean, rms(&s), settings.tolerance);
    let area = sol.contact_area_fraction * (n * n) as f64 * dx * dx;
    let a = (area / std::f64::consts::PI).sqrt();
    let e_a = a / h.radius - 1.0;
    let e_p = sol.max_pressure / h.peak_pressure - 1.0;
    let e_d = sol.approach / h.approach - 1.0;
    println!(
        "sphere: a {e_a:e}, p0 {e_p:e}, delta {e_d:e}, iterations {}",
        sol.iterations
    );
    assert!(e_a.abs() < 0.01, "contact radius error {e_a:e}");
    assert!(e_p.abs() < 0.01, "peak pressure error {e_p:e}");
    assert!(e_d.abs() < 0.01, "approach error {e_d:e}");
    // pressure profile along the centre line, p0 sqrt(1 - r^2/a^2), within 2 % of p0 inside r < 0.9 a
    let c = (n as f64 - 1.0) / 2.0;
    let row = n / 2;
    for i in 0..n {
        let x = (i as f64 - c) * dx;
        let y = (row as f64 - c) * dx;
        let rr = (x * x + y * y).sqrt();
        if rr < 0.9 * h.radius {
            let exact = h.peak_pressure * (1.0 - (rr / h.radius).powi(2)).sqrt();
            let got = sol.pressure[row * n + i];
            assert!(
                (got - exact).abs() < 0.02 * h.peak_pressure,
                "x={x:e}: {got:e} vs {exact:e}"
            );
        }
    }
}

#[test]
fn hertz_cylinder_on_flat() {
    let (n, dx, r) = (1024usize, 1e-6_f64, 0.01);
    let b_target = 128.0 * dx; // 256 cells across the contact
    let w = std::f64::consts::PI * E_PRIME * b_target * b_target / (8.0 * r);
    let (b, p0) = hertz_cylinder(w, r, E_PRIME);
    let s = body_profile(Body::Cylinder(r), n, 1, dx, dx);
    let mut op = FftDeformation::line(n, dx, E_PRIME, false).unwrap();
    let mean = w / (n as f64 * dx);
    let settings = DrySettings::default();
    let sol = solve_dry(&mut op, &s, Loading::MeanPressure(mean), &settings, None).unwrap();
    check_constraints(&sol, mean, rms(&s), settings.tolerance);
    let half = 0.5 * sol.contact_area_fraction * n as f64 * dx;
    let e_b = half / b - 1.0;
    let e_p = sol.max_pressure / p0 - 1.0;
    println!(
        "cylinder: b {e_b:e}, p0 {e_p:e}, iterations {}",
        sol.iterations
    );
    assert!(e_b.abs() < 0.01, "half-width error {e_b:e}");
    assert!(e_p.abs() < 0.01, "peak pressure error {e_p:e}");
}

#[test]
fn westergaard_sinusoid() {
    let (n, l, g) = (1024usize, 1e-4, 1e-7);
    let dx = l / n as f64;
    let pi = std::f64::consts::PI;
    // the wave z = g cos(2 pi x / l) pressed on a flat: separation s = -z
    let s: Vec<f64> = (0..n)
        .map(|i| -g * (2.0 * pi * i as f64 / n as f64).cos())
        .collect();
    let mut op = FftDeformation::line(n, dx, E_PRIME, true).unwrap();
    let ps = westergaard_full_contact_pressure(g, l, E_PRIME);
    let settings = DrySettings::default();
    let mut warm: Option<Vec<f64>> = None;
    for frac in [0.1, 0.25, 0.5, 0.9] {
        let mean = frac * ps;
        let sol = solve_dry(
            &mut op,
            &s,
            Loading::MeanPressure(mean),
            &settings,
            warm.as_deref(),
        )
        .unwrap();
        check_constraints(&sol, mean, rms(&s), settings.tolerance);
        let a = 0.5 * sol.contact_area_fraction * l;
        let a_exact = westergaard_half_width(mean, g, l, E_PRIME);
        println!(
            "westergaard {frac}: (a - a_exact)/l = {:e}, iterations {}",
            (a - a_exact) / l,
            sol.iterations
        );
        assert!(
            (a - a_exact).abs() < 0.01 * l,
            "p/p* = {frac}: a = {a:e}, exact {a_exact:e}"
        );
        warm = Some(sol.pressure);
    }
    // full contact at p* (the trough cell carries ~0 pressure) and beyond
    let sol = solve_dry(&mut op, &s, Loading::MeanPressure(ps), &settings, None).unwrap();
    assert!(
        sol.contact_area_fraction >= 1.0 - 2.0 / n as f64,
        "{}",
        sol.contact_area_fraction
    );
    let sol = solve_dry(
        &mut op,
        &s,
        Loading::MeanPressure(1.01 * ps),
        &settings,
        None,
    )
    .unwrap();
    assert_eq!(sol.contact_area_fraction, 1.0);
    // full contact: p = p_mean + p* cos(2 pi x / l)
    for (i, p) in sol.pressure.iter().enumerate() {
        let exact = 1.01 * ps + ps * (2.0 * pi * i as f64 / n as f64).cos();
        assert!(
            (p - exact).abs() < 1e-6 * ps,
            "cell {i}: {p:e} vs {exact:e}"
        );
    }
}

#[test]
fn prescribed_approach_reproduces_the_load_controlled_solution() {
    let (n, dx, r) = (64usize, 1e-6, 0.002);
    let s = body_profile(Body::Sphere(r), n, n, dx, dx);
    let mut op = FftDeformation::surface(n, n, dx, dx, E_PRIME, Boundary::Isolated).unwrap();
    let settings = DrySettings::default();
    let mean = 2e7;
    let a = solve_dry(&mut op, &s, Loading::MeanPressure(mean), &settings, None).unwrap();
    let b = solve_dry(&mut op, &s, Loading::Approach(a.approach), &settings, None).unwrap();
    assert!(b.converged, "residual {:e}", b.residual);
    assert!(
        (b.mean_pressure / mean - 1.0).abs() < 1e-5,
        "{:e}",
        b.mean_pressure / mean - 1.0
    );
}

#[test]
fn warm_start_cuts_iterations_and_bad_input_is_rejected() {
    let (n, dx, r) = (64usize, 1e-6, 0.002);
    let s = body_profile(Body::Sphere(r), n, n, dx, dx);
    let mut op = FftDeformation::surface(n, n, dx, dx, E_PRIME, Boundary::Isolated).unwrap();
    let st = DrySettings::default();
    let cold = solve_dry(&mut op, &s, Loading::MeanPressure(2e7), &st, None).unwrap();
    let warm = solve_dry(
        &mut op,
        &s,
        Loading::MeanPressure(2e7),
        &st,
        Some(&cold.pressure),
    )
    .unwrap();
    assert!(
        warm.iterations * 4 <= cold.iterations.max(4),
        "{} vs {}",
        warm.iterations,
        cold.iterations
    );
    assert!(solve_dry(&mut op, &s, Loading::MeanPressure(-1.0), &st, None).is_err());
    assert!(solve_dry(&mut op, &s[1..], Loading::MeanPressure(1.0), &st, None).is_err());
    let few = DrySettings {
        max_iterations: 2,
        ..st
    };
    let sol = solve_dry(&mut op, &s, Loading::MeanPressure(2e7), &few, None).unwrap();
    assert!(!sol.converged);
    assert!(matches!(
        sol.require_converged(few.tolerance),
        Err(cimt::CimtError::NotConverged { iterations: 2, .. })
    ));
}
