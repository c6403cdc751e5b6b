//! Flash temperature against Jaeger's band source, and from an EHL solution.

use cimt::lubrication::thermal::{SolidThermal, band_source_max_temperature, flash_temperature};

#[test]
fn uniform_band_source_matches_jaeger_peak() {
    let steel = SolidThermal::default();
    let b = 150e-6;
    let q = 5e8; // W/m^2
    let u = 2.0; // m/s; Peclet u b / (2 kappa) ≈ 12
    let dx = b / 100.0;
    // Grid from -2b to 2b; band |x| <= b covers 201 cells exactly.
    let n = 401;
    let xs: Vec<f64> = (0..n).map(|i| -2.0 * b + i as f64 * dx).collect();
    let qv: Vec<f64> = xs
        .iter()
        .map(|&x| if x.abs() <= b + 1e-12 { q } else { 0.0 })
        .collect();
    // One body only moving: the other stationary body takes no heat in Blok's partition (B = 0).
    let t = flash_temperature(&qv, dx, &steel, u, &steel, 0.0).unwrap();
    let tmax = t.iter().cloned().fold(0.0, f64::max);
    let reference = band_source_max_temperature(q, b, &steel, u);
    let err = (tmax / reference - 1.0).abs();
    assert!(
        err < 0.05,
        "peak {tmax:.3} K vs Jaeger {reference:.3} K, error {err:.2e}"
    );
    // Only the half cell beyond the last node differs: 2b + dx/2 of heated band upstream.
    assert!(err < 2e-3, "error {err:.2e}");
    // Peak at the trailing edge x = b.
    let imax = t
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap()
        .0;
    assert!((xs[imax] - b).abs() <= dx, "peak at {}", xs[imax]);
    // Exact per-cell integration: inside the band T(x_i) = 2 q sqrt(x_i + b + dx/2) /
    // sqrt(pi rho c k u) (the discretized band starts at -b - dx/2) to round-off.
    let c = 2.0 * q
        / (std::f64::consts::PI * steel.density * steel.specific_heat * steel.conductivity * u)
            .sqrt();
    for i in 100..=300 {
        let expect = c * (xs[i] + b + 0.5 * dx).sqrt();
        assert!(
            (t[i] / expect - 1.0).abs() < 1e-9,
            "node {i}: {} vs {expect}",
            t[i]
        );
    }
    // Downstream of the band the temperature decays: T = c [sqrt(x + b') - sqrt(x - b'')].
    let x = xs[n - 1];
    let expect = c * ((x + b + 0.5 * dx).sqrt() - (x - b - 0.5 * dx).sqrt());
    assert!(
        (t[n - 1] / expect - 1.0).abs() < 1e-9,
        "{} vs {expect}",
        t[n - 1]
    );
}

#[test]
fn blok_partition_halves_for_equal_bodies() {
    let steel = SolidThermal::default();
    let q = vec![1e8; 50];
    let one = flash_temperature(&q, 1e-6, &steel, 2.0, &steel, 0.0).unwrap();
    let two = flash_temperature(&q, 1e-6, &steel, 2.0, &steel, 2.0).unwrap();
    for (a, b) in one.iter().zip(&two) {
        assert!((b / a - 0.5).abs() < 1e-12);
    }
}

#[test]
fn zero_friction_gives_zero_temperature() {
    let steel = SolidThermal::default();
    let t = flash_temperature(&[0.0; 64], 1e-6, &steel, 2.0, &steel, 1.5).unwrap();
    assert!(t.iter().all(|&v| v == 0.0));
}

mod coupled {
    use cimt::lubrication::line::{LineContact, LineProblem, LineSolverSettings, Rheology};
    use cimt::lubrication::thermal::{ThermalSettings, solve_thermal_line};
    use cimt::lubrication::{LimitingShear, Lubricant};

    fn contact(u1: f64, u2: f64) -> LineContact {
        LineContact {
            load_per_length: 1.95e5,
            radius: 11.4e-3,
            e_reduced: 229e9,
            u1,
            u2,
            lubricant: Lubricant {
                limiting_shear: LimitingShear::Proportional { lambda: 0.05 },
                ..Lubricant::default()
            },
            temperature: 313.15,
        }
    }

    #[test]
    fn thermal_coupling_heats_and_thins() {
        let s = LineSolverSettings {
            nodes: 256,
            rheology: Rheology::ReeEyring,
            ..Default::default()
        };
        let c = contact(2.18 * 1.1, 2.18 * 0.9);
        let iso =
            cimt::lubrication::line::solve_dense(&LineProblem::smooth(c.clone()), &s).unwrap();
        let th = solve_thermal_line(
            &LineProblem::smooth(c.clone()),
            &s,
            &ThermalSettings::default(),
        )
        .unwrap();
        println!(
            "thermal: converged {} iters {} T_max {:.1} K, mu {:.4} (iso {:.4}), h_c {:.3e} (iso {:.3e})",
            th.converged,
            th.iterations,
            th.max_contact_temperature,
            th.line.friction_coefficient,
            iso.friction_coefficient,
            th.line.central_film,
            iso.central_film
        );
        assert!(th.converged);
        assert!(th.max_contact_temperature > c.temperature + 1.0);
        assert!(th.surface_temperature_rise.iter().all(|&t| t >= 0.0));
        // Hotter oil: lower viscosity, friction not above the isothermal one.
        assert!(th.line.friction_coefficient <= iso.friction_coefficient * (1.0 + 1e-9));
        // Pure rolling: no frictional heat, no temperature rise.
        let roll = solve_thermal_line(
            &LineProblem::smooth(contact(2.18, 2.18)),
            &s,
            &ThermalSettings::default(),
        )
        .unwrap();
        assert!(roll.surface_temperature_rise.iter().all(|&t| t == 0.0));
        assert_eq!(roll.max_contact_temperature, 313.15);
    }
}

/// The thermal coupling of a sliding-dominated line contact (u1 = 3.0, u2 = 1.4 m/s, R = 9 mm,
/// 195 kN/m, the paper's oil and steels from problems/paper-case.toml), the case the damped
/// iteration crept on: Anderson-accelerated it converges within 25 iterations (measured 20;
/// the damped iteration with the old relaxation halving: 45, declared at a residual of
/// 0.28 K), and its maximum flash temperature equals that of the plain damped iteration
/// (depth 0) driven to a 1e-4 K residual within 0.01 K (measured 2e-4 K): the fixed point,
/// not the path, sets the answer.
mod accelerated {
    use cimt::lubrication::line::{LineProblem, LineSolverSettings};
    use cimt::lubrication::thermal::{ThermalLineSolution, ThermalSettings, solve_thermal_line};

    fn solve(depth: usize, tolerance: f64, max_iterations: usize) -> ThermalLineSolution {
        let (c, solids) = super::paper_line_contact(9e-3, 3.0, 1.4);
        let s = LineSolverSettings {
            nodes: 256,
            ..Default::default()
        };
        let ts = ThermalSettings {
            solid1: solids[0],
            solid2: solids[1],
            max_iterations,
            relaxation: 0.3,
            tolerance,
            anderson_depth: depth,
            ..ThermalSettings::default()
        };
        solve_thermal_line(&LineProblem::smooth(c), &s, &ts).unwrap()
    }

    fn flash_max(t: &ThermalLineSolution) -> f64 {
        t.surface_temperature_rise
            .iter()
            .cloned()
            .fold(0.0, f64::max)
    }

    #[test]
    fn sliding_line_contact_converges_fast_to_the_same_temperature() {
        let fast = solve(4, 0.05, 60);
        assert!(
            fast.converged,
            "{} iterations, residual {} K",
            fast.iterations, fast.last_change
        );
        assert!(fast.iterations <= 25, "{} iterations", fast.iterations);
        assert!(fast.last_change < 0.05);
        let reference = solve(0, 1e-4, 200);
        assert!(
            reference.converged,
            "reference: {} K",
            reference.last_change
        );
        let (a, b) = (flash_max(&fast), flash_max(&reference));
        eprintln!(
            "flash max {a:.5} K ({} it) vs damped {b:.5} K ({} it)",
            fast.iterations, reference.iterations
        );
        assert!(a > 30.0, "a sliding contact heats up: {a} K");
        assert!((a - b).abs() < 0.01, "{a} vs {b} K");
    }
}

/// The strip model at gear position B of problems/paper-dimples-strip.toml on a 256 x 32 grid,
/// where the damped coupling stalled (60 iterations, residual still 35 K, relaxation cut to
/// 1/16): it converges within 20 iterations (measured 9) to its tolerance (0.2 % of the
/// largest implied rise, 0.46 K; residual 0.093 K measured) and `cimt ehl` exits 0. Dimples
/// vary across the face, so the strip solves them with mass-conserving cavitation and the
/// limited Couette term by default; the film ruptures inside the dimples (film fraction 0.38
/// measured, asserted within 0.2-0.6) and the central film is within 0.5 % of the same
/// position on 512 x 64 nodes (1.16666 µm, 351 s; here 1.16456 µm, 0.18 % off, the
/// second-order convergence of the grid study in docs/model.md §7: 1.1557, 1.1646, 1.1667 µm
/// on 128 x 16, 256 x 32, 512 x 64).
#[test]
fn dimpled_strip_at_b_on_256_by_32_converges() {
    let dir = tempfile::tempdir().unwrap();
    let src = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper-dimples-strip.toml"),
    )
    .unwrap();
    let text: String = src
        .lines()
        .map(|l| {
            if l.starts_with("nx = ") {
                "nx = 256".to_string()
            } else if l.starts_with("ny = ") {
                "ny = 32".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert!(text.contains("nx = 256") && text.contains("ny = 32"));
    let file = dir.path().join("strip.toml");
    std::fs::write(&file, text).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cimt"))
        .args(["ehl", file.to_str().unwrap(), "--at", "B", "--json"])
        .output()
        .unwrap();
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        out.status.success(),
        "{}\n{j}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(j["converged"], true);
    assert_eq!(
        (j["nodes_x"].as_u64(), j["nodes_y"].as_u64()),
        (Some(256), Some(32))
    );
    let it = j["thermal_iterations"].as_u64().unwrap();
    let change = j["thermal_last_change"].as_f64().unwrap();
    let tolerance = j["thermal_tolerance"].as_f64().unwrap();
    assert!(it <= 20, "{it} iterations");
    // The strip model's coupling ends at 0.2 % of the largest implied rise (the mid-film
    // rise inside the dimples, 230 K here: 0.46 K), at least 0.05 K.
    assert!(
        (0.05..=0.002 * 250.0).contains(&tolerance),
        "tolerance {tolerance} K"
    );
    assert!(
        change < tolerance,
        "residual {change} K, tolerance {tolerance} K"
    );
    assert_eq!(j["cavitation"], "mass-conserving");
    assert_eq!(j["couette"], "limited");
    let theta = j["film_fraction_min"].as_f64().unwrap();
    assert!((0.2..0.6).contains(&theta), "film fraction {theta}");
    let h = j["h_central"].as_f64().unwrap();
    let fine = 1.16666e-6;
    assert!(
        ((h - fine) / fine).abs() < 5e-3,
        "central film {h:.5e} m against {fine:.5e} m on 512 x 64"
    );
}

/// The paper case's line contact at 1.95e5 N/m with radius `radius` (m) and surface speeds
/// `u1`, `u2` (m/s): its steel pair, oil and inlet temperature from
/// `problems/paper-case.toml`, and the two solids' thermal properties.
fn paper_line_contact(
    radius: f64,
    u1: f64,
    u2: f64,
) -> (cimt::lubrication::line::LineContact, [SolidThermal; 2]) {
    let p = cimt::problem::Problem::load(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper-case.toml"),
    )
    .unwrap();
    let c = cimt::lubrication::line::LineContact {
        load_per_length: 1.95e5,
        radius,
        e_reduced: 207e9 / (1.0 - 0.31f64 * 0.31),
        u1,
        u2,
        lubricant: p.lubricant.lubricant_model().unwrap(),
        temperature: p.lubricant.temperature,
    };
    (c, p.solid_thermal())
}

/// The paper's Case 2 texture on the grid of `s`: a sine of 20 µm wavelength and 1 µm Rq at
/// the nodes (x in Hertz half-widths of `c`), m.
fn paper_sine_texture(
    c: &cimt::lubrication::line::LineContact,
    s: &cimt::lubrication::line::LineSolverSettings,
) -> Vec<f64> {
    let b = c.hertz().unwrap().half_width;
    let rq = 1e-6;
    (0..s.nodes)
        .map(|i| {
            let x = (s.x_start + i as f64 * s.dx()) * b;
            rq * std::f64::consts::SQRT_2 * (2.0 * std::f64::consts::PI * x / 20e-6).sin()
        })
        .collect()
}

/// The cold thermal line start by grid sequencing (`solve_thermal_line_cold`: the coupling
/// first converged on half the nodes, where the texture's amplitude ramp runs, its rise and
/// pressure resampled onto this grid) reaches the plain start's solution (the ramp and the
/// coupling on this grid): a sliding contact with a 20 µm sine of 1 µm Rq on 2,048 nodes.
#[test]
fn sequenced_cold_thermal_line_start_reaches_the_plain_start_solution() {
    use cimt::lubrication::FftLineDeformation;
    use cimt::lubrication::line::{LineProblem, LineSolverSettings, Rheology};
    use cimt::lubrication::thermal::{
        LINE_THERMAL_COARSEST_NODES, ThermalSettings, solve_thermal_line_cold,
        solve_thermal_line_with,
    };
    use cimt::lubrication::transient::amplitude_ramp;
    let (c, solids) = paper_line_contact(11.05e-3, 1.92, 2.39);
    let s = LineSolverSettings {
        nodes: 2048,
        rheology: Rheology::ReeEyring,
        ..Default::default()
    };
    assert!((s.nodes - 1) / 2 + 1 >= LINE_THERMAL_COARSEST_NODES);
    let texture = paper_sine_texture(&c, &s);
    let lp = LineProblem {
        texture,
        ..LineProblem::smooth(c)
    };
    let ts = ThermalSettings {
        solid1: solids[0],
        solid2: solids[1],
        tolerance: 0.05,
        ..ThermalSettings::default()
    };
    let mut d = FftLineDeformation::hertzian(s.nodes, s.dx()).unwrap();
    let (ramped, _) = amplitude_ramp(&lp, &s, &mut d).unwrap();
    assert!(ramped.converged());
    let plain = solve_thermal_line_with(&lp, &s, &ts, &mut d, Some(&ramped)).unwrap();
    let mut d2 = FftLineDeformation::hertzian(s.nodes, s.dx()).unwrap();
    let (seq, ramp_steps) = solve_thermal_line_cold(&lp, &s, &ts, &mut d2).unwrap();
    assert!(plain.converged && seq.converged);
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    let (mu_s, mu_p) = (
        seq.line.friction_coefficient,
        plain.line.friction_coefficient,
    );
    let tmax = |t: &cimt::lubrication::thermal::ThermalLineSolution| t.max_contact_temperature;
    eprintln!(
        "coupling iterations: plain {}, sequenced {} (coarse ramp {ramp_steps:?}); mu {mu_p:.7} \
         vs {mu_s:.7}; h_c {:.6e} vs {:.6e} m; T_max {:.3} vs {:.3} K",
        plain.iterations,
        seq.iterations,
        plain.line.central_film,
        seq.line.central_film,
        tmax(&plain),
        tmax(&seq)
    );
    assert!(
        ramp_steps.is_some(),
        "a textured cold start reports its ramp"
    );
    // Both couplings stop within 0.05 K of the fixed point; the solutions agree far closer
    // than the 1e-3 held here (the grid's own error is about 1 %).
    assert!(rel(mu_s, mu_p) < 1e-3, "mu {mu_s} vs {mu_p}");
    assert!(rel(seq.line.central_film, plain.line.central_film) < 1e-3);
    assert!((tmax(&seq) - tmax(&plain)).abs() < 0.2);
    assert!(seq.iterations <= plain.iterations);
}

/// The amplitude ramp's capped first pass (at most `RAMP_STEP_MAX_ITERATIONS` Newton
/// iterations a step, no exact retry) reaches the solution an independent continuation
/// reaches: twenty equal amplitude steps, each solved with the full budget. A sliding contact
/// with the paper's 20 µm sine of 1 µm Rq, 1,024 nodes, first-order Couette term (the
/// scheme the ramp runs). The discrete problem at full amplitude has one solution here, so
/// the two paths agree to the Newton tolerance; a capped pass that stopped early, or took a
/// step the cap had cut short for its answer, would not.
#[test]
fn capped_amplitude_ramp_reaches_the_fine_continuation_solution() {
    use cimt::lubrication::FftLineDeformation;
    use cimt::lubrication::line::{self, CouetteScheme, LineProblem, LineSolverSettings, Rheology};
    use cimt::lubrication::transient::amplitude_ramp;
    let (c, _) = paper_line_contact(11.05e-3, 1.92, 2.39);
    let s = LineSolverSettings {
        nodes: 1024,
        rheology: Rheology::ReeEyring,
        couette: CouetteScheme::FirstOrder,
        ..Default::default()
    };
    let texture = paper_sine_texture(&c, &s);
    let lp = LineProblem {
        texture: texture.clone(),
        ..LineProblem::smooth(c.clone())
    };
    let mut d = FftLineDeformation::hertzian(s.nodes, s.dx()).unwrap();
    let (ramped, steps) = amplitude_ramp(&lp, &s, &mut d).unwrap();
    assert!(ramped.converged() && steps >= 2, "{steps} ramp steps");
    let mut d2 = FftLineDeformation::hertzian(s.nodes, s.dx()).unwrap();
    let mut warm = line::solve(&LineProblem::smooth(c), &s, &mut d2, None).unwrap();
    for k in 1..=20 {
        let f = k as f64 / 20.0;
        let p = LineProblem {
            texture: texture.iter().map(|t| f * t).collect(),
            ..lp.clone()
        };
        warm = line::solve(&p, &s, &mut d2, Some(&warm)).unwrap();
        assert!(warm.converged(), "fine continuation failed at f = {f}");
    }
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    let (mu_r, mu_f) = (ramped.friction_coefficient, warm.friction_coefficient);
    eprintln!("ramp {steps} steps: mu {mu_r:.12} vs fine continuation {mu_f:.12}");
    // Both solves stop at a Newton update below 1e-9 of p_H: 1e-7 is far below any grid
    // error and far above round-off.
    assert!(rel(mu_r, mu_f) < 1e-7, "mu {mu_r} vs {mu_f}");
    assert!(rel(ramped.central_film, warm.central_film) < 1e-7);
    assert!(rel(ramped.min_film, warm.min_film) < 1e-6);
}
