//! The area (strip and point) EHL solver against independent references: the Hamrock–Dowson
//! point-contact formulas, the line solver (a y-uniform strip is a line contact), symmetry,
//! and the load and cavitation conditions.

use cimt::lubrication::Lubricant;
use cimt::lubrication::area::{
    AreaContact, AreaGeometry, AreaPreconditioner, AreaProblem, AreaSolution, AreaSolver,
    AreaSolverSettings, Cavitation,
};
use cimt::lubrication::film_formulas::{hamrock_dowson_point_central, hamrock_dowson_point_min};
use cimt::lubrication::line::{self, LineContact, LineProblem, LineSolverSettings, Rheology};

/// The smooth ball-on-disc case of Mourier et al. (2006) (`data/mourier-2006/`):
/// R = 12.5 mm, F = 15 N, E' = 110 GPa, eta0 = 0.25 Pa s, alpha = 22 GPa^-1, u_m = 0.09 m/s.
fn mourier() -> AreaContact {
    let lubricant = Lubricant {
        eta0: 0.25,
        roelands_z: 0.52054,
        roelands_p0: 1.96e8,
        rho0: 850.0,
        dh_a: 5.9e8,
        dh_b: 1.34,
        ..Lubricant::default()
    };
    AreaContact {
        load: 15.0,
        geometry: AreaGeometry::Point {
            radius_x: 12.5e-3,
            radius_y: 12.5e-3,
        },
        e_reduced: 110e9,
        u1: 0.09,
        u2: 0.09,
        lubricant,
        temperature: lubricant.t0,
    }
}

/// The paper's pitch-point line contact (1.95e5 N/m, R = 11.4 mm, E' = 229 GPa, u = 2.5 and
/// 1.86 m/s, the default oil at 40 °C).
fn pitch_point_line() -> LineContact {
    LineContact {
        load_per_length: 1.95e5,
        radius: 11.4e-3,
        e_reduced: 229e9,
        u1: 2.5,
        u2: 1.86,
        lubricant: Lubricant::default(),
        temperature: 313.15,
    }
}

fn point_settings(n: usize, x_start: f64) -> AreaSolverSettings {
    AreaSolverSettings {
        nx: n,
        ny: n,
        x_start,
        x_end: 2.0,
        y_half: 3.0,
        rheology: Rheology::Newtonian,
        ..Default::default()
    }
}

fn solve(c: &AreaContact, s: &AreaSolverSettings) -> AreaSolution {
    let mut solver = AreaSolver::new(c, s).unwrap();
    let sol = solver.solve(&AreaProblem::smooth(c.clone()), None).unwrap();
    assert!(
        sol.converged(),
        "{:?}: residual {:.2e}",
        sol.status,
        sol.residual
    );
    check_basic(&sol);
    sol
}

/// Load balance (Eq. 19) to 1e-6 and p >= 0 everywhere.
fn check_basic(sol: &AreaSolution) {
    assert!(sol.load_error < 1e-6, "load error {:.2e}", sol.load_error);
    let pmin = sol.pressure.iter().fold(f64::INFINITY, |a, &v| a.min(v));
    assert!(pmin >= 0.0, "negative pressure {pmin:.3e} Pa");
}

/// The Mourier oil with Roelands' law replaced by the exponential (Barus) law of the same
/// ambient pressure–viscosity coefficient: Roelands with `z = 1` and
/// `p0 = (ln eta0 + 9.67)/alpha` is exactly `eta0 exp(alpha p)`.
fn barus(l: Lubricant) -> Lubricant {
    let alpha = l.alpha();
    Lubricant {
        roelands_z: 1.0,
        roelands_p0: (l.eta0.ln() + cimt::lubrication::rheology::ROELANDS_LN_ETA_INF) / alpha,
        ..l
    }
}

/// Smooth circular contact, isothermal, Newtonian, pure rolling, 129 x 129 nodes: central and
/// minimum film against Hamrock & Dowson (1977) at four load/speed conditions, Moes
/// `M = W (2U)^(-3/4)` 23.2–70.1 and `L = G (2U)^(1/4)` 5.8–8.9 (elastic–piezoviscous): the
/// central film within 5 %, the minimum within the 10 %, and the numerical
/// `h_c/h_min` rising with M.
///
/// Like for like with the fit: HD's numerical solutions used a Barus viscosity and the
/// Dowson–Higginson density, and `k = a/b = 1` for a ball on a plate, so the oil here is the
/// Mourier oil with the Barus law of the same alpha (22 GPa^-1) and the formulas get the exact
/// Hertz `k = 1` (their simplified `k ≈ 1.03` would raise HD's h_min by 2.3 %).
///
/// Measured (F N, u m/s, M: h_c vs HD; h_min vs HD; h_c/h_min), 129^2:
/// 8, 0.15, 23.2: -3.0 %; +6.5 %; 1.54 | 30, 0.5, 35.3: -1.8 %; +3.4 %; 1.60 |
/// 15, 0.09, 63.8: -2.8 % [257^2: -1.2]; -8.4 % [-6.9]; 1.81 |
/// 30, 0.2, 70.1: -2.9 % [-0.8]; -9.4 % [-7.4]; 1.82.
/// The minimum (side lobes, y ≈ ±0.84 a) is insensitive to the domain (|y| 3 -> 4.5 a, x_end
/// 2 -> 3 a, x_start -4 -> -6 a: within 0.8 %). HD's `h_c/h_min` is nearly constant
/// (1.69–1.71) while the numerical ratio grows with M (Šperka, Křupka & Hartl, Lubricants 6
/// (2018) 80; "A quantitative determination of minimum film thickness in elastohydrodynamic
/// circular contacts", Tribol. Lett. (2021), doi:10.1007/s11249-021-01512-z: classical formulae
/// cannot predict the minimum film), so HD's minimum is good to 10 % only over a middle band of
/// M. Outside it (not asserted here): M = 9.1 (15 N, 1.2 m/s, 161^2) h_c -5.8 %, h_min +16.4 %,
/// ratio 1.35; M = 17.6 (15 N, 0.5 m/s) h_c -3.4 %, h_min +10.7 %, ratio 1.47; M = 255 (60 N,
/// 0.09 m/s, 257^2) h_c -3.9 %, h_min -29.7 %, ratio 2.35. At M = 17.6 and 255 this solver
/// matches the Venner–Lubrecht program to 0.1 % (asserted in
/// `point_contact_film_matches_the_venner_lubrecht_program`), so those misfits are the
/// formula's. With the Roelands oil of the same alpha the films are thinner (central -6.3 ..
/// -7.6 %, minimum -11.8 .. +6.6 % vs HD at k = 1, measured at the session-4 conditions).
#[test]
fn point_contact_film_matches_hamrock_dowson() {
    let mut ratios = Vec::new();
    // (load N, speed m/s, inlet x_start / a)
    for (load, u, x_start) in [
        (15.0, 0.09, -3.5),
        (8.0, 0.15, -4.5),
        (30.0, 0.5, -4.5),
        (30.0, 0.2, -4.0),
    ] {
        let base = mourier();
        let c = AreaContact {
            load,
            u1: u,
            u2: u,
            lubricant: barus(base.lubricant),
            ..base
        };
        let sol = solve(&c, &point_settings(129, x_start));
        let f = c.point_film_inputs().unwrap();
        assert_eq!(f.ellipticity(), 1.0);
        let hc = hamrock_dowson_point_central(&f);
        let hm = hamrock_dowson_point_min(&f);
        let ec = sol.central_film / hc - 1.0;
        let em = sol.min_film / hm - 1.0;
        let u_sum = f.eta0 * 2.0 * u / (f.e_reduced * f.radius_x);
        let moes_m = load / (f.e_reduced * f.radius_x * f.radius_x) * u_sum.powf(-0.75);
        let ratio = sol.central_film / sol.min_film;
        eprintln!(
            "F {load} N, u {u} m/s, M {moes_m:.1}: h_c {:.1} nm (HD {:.1}, {:+.1} %), h_min {:.1} nm (HD {:.1}, {:+.1} %), h_c/h_min {ratio:.3} (HD {:.3}), {}+{} Newton, {} GMRES",
            sol.central_film * 1e9,
            hc * 1e9,
            ec * 100.0,
            sol.min_film * 1e9,
            hm * 1e9,
            em * 100.0,
            hc / hm,
            sol.iterations,
            sol.coarse_iterations,
            sol.krylov_iterations
        );
        assert!(ec.abs() < 0.05, "F {load} u {u}: central {ec:+.3}");
        assert!(em.abs() < 0.10, "F {load} u {u}: minimum {em:+.3}");
        ratios.push((moes_m, ratio));
    }
    // h_c/h_min rises with M: 1.54, 1.60, 1.81, 1.82 at M = 23.2, 35.3, 63.8, 70.1.
    ratios.sort_by(|a, b| a.0.total_cmp(&b.0));
    for w in ratios.windows(2) {
        assert!(w[1].1 > w[0].1, "h_c/h_min not rising with M: {ratios:?}");
    }
    let rise = ratios[3].1 - ratios[0].1;
    assert!(rise > 0.2, "h_c/h_min rises by {rise:.3} over M 23-70");
}

/// The smooth circular contact against an independent implementation of the same discrete
/// equations: the full-multigrid circular-contact program of Venner & Lubrecht, *Multilevel
/// methods in lubrication* (Elsevier, 2000), run at the same (M, L) with its Barus viscosity,
/// its Dowson–Higginson density option, its domain x in [-4.5, 1.5] a, |y| <= 3 a, and 4 levels
/// from its 16 x 16 coarsest grid (129 x 129 nodes), W-cycles, 8 per level (start level 1 at
/// M = 17.6 and 70.1; 2 at M = 255, where start level 1 diverges). Its dimensionless films in
/// Moes units `H = (h/R_x)(2U)^(-1/2)` (central at x = y = 0, minimum over the grid) are the
/// references; this solver's differ by 0.001–0.11 %. M = 17.6 and 255 are where Hamrock–Dowson's
/// minimum film misses by more than 10 %: the program's 513^2 solutions deviate from it
/// (k = 1) as this solver's do, central -2.6 .. +0.6 %, minimum +11.1 % (M = 17.6),
/// -4.7 .. -7.0 % (M = 64–71), -28.0 % (M = 255), i.e. the minimum-film misfit is the formula's.
/// (The program, compiled C on one core, takes 2.8 s for the M = 17.6 solve at 129^2 here.)
#[test]
fn point_contact_film_matches_the_venner_lubrecht_program() {
    // (load N, speed m/s, program's H_c, H_min at 129^2)
    for (load, u, hc_ref, hm_ref) in [
        (30.0, 0.2, 3.31238, 1.81755),
        (60.0, 0.09, 2.48603, 1.03970),
        (15.0, 0.5, 4.03612, 2.75208),
    ] {
        let base = mourier();
        let c = AreaContact {
            load,
            u1: u,
            u2: u,
            lubricant: barus(base.lubricant),
            ..base
        };
        let s = AreaSolverSettings {
            x_end: 1.5,
            ..point_settings(129, -4.5)
        };
        let sol = solve(&c, &s);
        let f = c.point_film_inputs().unwrap();
        let u_sum = f.eta0 * 2.0 * u / (f.e_reduced * f.radius_x);
        let moes_m = load / (f.e_reduced * f.radius_x * f.radius_x) * u_sum.powf(-0.75);
        let moes_l = f.alpha * f.e_reduced * u_sum.powf(0.25);
        let scale = f.radius_x * u_sum.sqrt();
        let (hc, hm) = (sol.central_film / scale, sol.min_film / scale);
        eprintln!(
            "M {moes_m:.2}, L {moes_l:.3}: H_c {hc:.5} (program {hc_ref}, {:+.3} %), H_min {hm:.5} (program {hm_ref}, {:+.3} %)",
            (hc / hc_ref - 1.0) * 100.0,
            (hm / hm_ref - 1.0) * 100.0
        );
        assert!((hc / hc_ref - 1.0).abs() < 0.005, "M {moes_m}: H_c {hc}");
        assert!((hm / hm_ref - 1.0).abs() < 0.005, "M {moes_m}: H_min {hm}");
    }
}

/// The smooth Mourier et al. (2006) contact on their domain (|x|, |y| <= 3a): the centre-line
/// plateau film against the measured and simulated 209–212 nm, the centre-line outlet minimum
/// against the 163–185 nm of the 20 digitised profiles, the peak pressure against Hertz
/// (383 MPa) and the side-lobe minimum off the centre line.
/// The preconditioner changes the path, not the answer: the smooth Mourier ball at 129^2 by
/// Newton–GMRES with one multigrid V-cycle (three levels: 129, 65 and 33 x lines) and with the
/// exact sparse LU of the truncated Jacobian. Both stop at a Newton update below 1e-8 p_H, so
/// the fields agree to about that; asserted 1e-6 of p_H and of h_c. The multigrid run must not
/// have fallen back to the LU.
#[test]
fn multigrid_and_sparse_lu_preconditioners_give_the_same_solution() {
    let c = mourier();
    let solve_with = |preconditioner| {
        let s = AreaSolverSettings {
            preconditioner,
            ..point_settings(129, -3.0)
        };
        solve(&c, &s)
    };
    let mg = solve_with(AreaPreconditioner::Multigrid);
    let lu = solve_with(AreaPreconditioner::SparseLu);
    assert_eq!(mg.preconditioner, AreaPreconditioner::Multigrid);
    assert_eq!(lu.preconditioner, AreaPreconditioner::SparseLu);
    let p_h = mg.hertz.1;
    let dp = mg
        .pressure
        .iter()
        .zip(&lu.pressure)
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    let dh = mg
        .film
        .iter()
        .zip(&lu.film)
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    assert!(dp < 1e-6 * p_h, "max |dp| {dp:.3e} Pa");
    assert!(dh < 1e-6 * lu.central_film, "max |dh| {dh:.3e} m");
    assert!((mg.min_film - lu.min_film).abs() < 1e-6 * lu.min_film);
}

#[test]
fn mourier_smooth_contact_matches_measured_film() {
    let c = mourier();
    let s = AreaSolverSettings {
        x_start: -3.0,
        x_end: 3.0,
        ..point_settings(129, -3.0)
    };
    let sol = solve(&c, &s);
    let a = sol.hertz.0;
    let j0 = sol.row_near(0.0);
    let (_, h) = sol.row(j0);
    // Plateau: mean over |x| <= 0.4 a.
    let plateau: Vec<f64> = sol
        .x
        .iter()
        .zip(&h)
        .filter(|(x, _)| x.abs() <= 0.4 * a)
        .map(|(_, h)| *h)
        .collect();
    let plateau = plateau.iter().sum::<f64>() / plateau.len() as f64;
    let outlet = sol
        .x
        .iter()
        .zip(&h)
        .filter(|(x, _)| **x > 0.5 * a && **x < 1.2 * a)
        .fold(f64::INFINITY, |m, (_, h)| m.min(*h));
    eprintln!(
        "plateau {:.1} nm, centre-line outlet minimum {:.1} nm, global minimum {:.1} nm at y = {:.2} a, p_max {:.1} MPa",
        plateau * 1e9,
        outlet * 1e9,
        sol.min_film * 1e9,
        sol.min_film_at.1 / a,
        sol.peak_pressure / 1e6
    );
    assert!(
        (plateau / 210.5e-9 - 1.0).abs() < 0.05,
        "plateau {plateau:.3e}"
    );
    assert!(
        outlet > 0.95 * 163e-9 && outlet < 1.05 * 185e-9,
        "outlet {outlet:.3e}"
    );
    assert!((sol.peak_pressure / 383e6 - 1.0).abs() < 0.03);
    assert!(
        sol.min_film_at.1.abs() > 0.3 * a,
        "side lobes: {:?}",
        sol.min_film_at
    );
    assert!(sol.min_film < outlet);
    // Symmetry about y = 0 (the problem is symmetric; the solver is not told).
    let (nx, ny) = (sol.x.len(), sol.y.len());
    let mut asym = 0.0f64;
    for j in 0..ny {
        for i in 0..nx {
            let d = sol.pressure[j * nx + i] - sol.pressure[(ny - 1 - j) * nx + i];
            asym = asym.max(d.abs());
        }
    }
    assert!(asym < 1e-6 * sol.hertz.1, "asymmetry {asym:.3e} Pa");
}

/// A smooth strip (periodic in y, 4 rows) is a line contact: its film and pressure equal the
/// line solver's on the same x grid. Paper case at the pitch point with sliding and Ree–Eyring.
#[test]
fn uniform_strip_reproduces_the_line_solver() {
    let lc = pitch_point_line();
    let nodes = 257;
    let ls = LineSolverSettings {
        nodes,
        rheology: Rheology::ReeEyring,
        ..Default::default()
    };
    let line_sol = line::solve_fft(&LineProblem::smooth(lc.clone()), &ls).unwrap();
    assert!(line_sol.converged());
    let width = 40e-6;
    let c = AreaContact::strip(&lc, width);
    let s = AreaSolverSettings {
        nx: nodes,
        ny: 4,
        x_start: ls.x_start,
        x_end: ls.x_end,
        rheology: Rheology::ReeEyring,
        ..Default::default()
    };
    let sol = solve(&c, &s);
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    eprintln!(
        "line h_c {:.4e} h_min {:.4e} p_max {:.4e} mu {:.5}; strip {:.4e} {:.4e} {:.4e} {:.5}",
        line_sol.central_film,
        line_sol.min_film,
        line_sol.peak_pressure,
        line_sol.friction_coefficient,
        sol.central_film,
        sol.min_film,
        sol.peak_pressure,
        sol.friction_coefficient
    );
    assert!(rel(sol.central_film, line_sol.central_film) < 1e-4);
    assert!(rel(sol.min_film, line_sol.min_film) < 1e-4);
    assert!(rel(sol.peak_pressure, line_sol.peak_pressure) < 1e-4);
    assert!(rel(sol.friction_coefficient, line_sol.friction_coefficient) < 1e-4);
    assert!(rel(sol.damping, line_sol.damping) < 1e-4);
    // Every row carries the same pressure.
    let nx = sol.x.len();
    for j in 1..4 {
        for i in 0..nx {
            let d = sol.pressure[j * nx + i] - sol.pressure[i];
            assert!(d.abs() < 1e-6 * sol.hertz.1);
        }
    }
}

/// Bad settings name the field.
#[test]
fn bad_settings_name_the_field() {
    let c = mourier();
    for (s, field) in [
        (
            AreaSolverSettings {
                ny: 8,
                ..Default::default()
            },
            "ny",
        ),
        (
            AreaSolverSettings {
                y_half: 0.5,
                ..Default::default()
            },
            "y_half",
        ),
        (
            AreaSolverSettings {
                x_end: 0.5,
                ..Default::default()
            },
            "x_start..x_end",
        ),
    ] {
        let e = AreaSolver::new(&c, &s)
            .err()
            .expect("must fail")
            .to_string();
        assert!(e.contains(field), "{e}");
    }
    let bad = AreaContact {
        u1: -1.0,
        u2: 0.0,
        ..mourier()
    };
    let e = AreaSolver::new(&bad, &AreaSolverSettings::default())
        .err()
        .expect("must fail")
        .to_string();
    assert!(e.contains("u1 + u2"), "{e}");
}

/// The thermal coupling of a y-uniform strip equals the line model's (same heat partition and
/// relaxation, applied per row): paper case at the pitch point with 20 % slide-to-roll,
/// Ree–Eyring with a limiting shear stress 0.05 p.
#[test]
fn uniform_strip_thermal_matches_line_thermal() {
    use cimt::lubrication::FftLineDeformation;
    use cimt::lubrication::area_thermal::solve_thermal_area;
    use cimt::lubrication::thermal::{ThermalSettings, solve_thermal_line_with};
    let lc = LineContact {
        load_per_length: 1.95e5,
        radius: 11.4e-3,
        e_reduced: 229e9,
        u1: 2.18 * 1.1,
        u2: 2.18 * 0.9,
        lubricant: Lubricant {
            limiting_shear: cimt::lubrication::LimitingShear::Proportional { lambda: 0.05 },
            ..Lubricant::default()
        },
        temperature: 313.15,
    };
    let nodes = 129;
    let ls = LineSolverSettings {
        nodes,
        rheology: Rheology::ReeEyring,
        ..Default::default()
    };
    let ts = ThermalSettings {
        relaxation: 0.3,
        tolerance: 0.05,
        max_iterations: 60,
        ..ThermalSettings::default()
    };
    let mut d = FftLineDeformation::hertzian(nodes, ls.dx()).unwrap();
    let line_t =
        solve_thermal_line_with(&LineProblem::smooth(lc.clone()), &ls, &ts, &mut d, None).unwrap();
    assert!(
        line_t.converged,
        "line thermal: {} it, last change {:.3e} K, EHL {:?}",
        line_t.iterations, line_t.last_change, line_t.line.status
    );
    let c = AreaContact::strip(&lc, 30e-6);
    let s = AreaSolverSettings {
        nx: nodes,
        ny: 4,
        x_start: ls.x_start,
        x_end: ls.x_end,
        rheology: Rheology::ReeEyring,
        ..Default::default()
    };
    let mut solver = AreaSolver::new(&c, &s).unwrap();
    let area_t =
        solve_thermal_area(&mut solver, &AreaProblem::smooth(c.clone()), &ts, None).unwrap();
    assert!(area_t.converged);
    let rise_line = line_t.max_contact_temperature - lc.temperature;
    let rise_area = area_t.max_contact_temperature - lc.temperature;
    eprintln!(
        "flash: line {rise_line:.3} K ({} it), strip {rise_area:.3} K ({} it); mu {:.5} vs {:.5}",
        line_t.iterations,
        area_t.iterations,
        line_t.line.friction_coefficient,
        area_t.area.friction_coefficient
    );
    assert!(rise_line > 5.0, "a sliding contact heats up: {rise_line}");
    assert!((rise_area / rise_line - 1.0).abs() < 1e-3);
    assert!(
        (area_t.area.friction_coefficient / line_t.line.friction_coefficient - 1.0).abs() < 1e-3
    );
    assert!((area_t.area.central_film / line_t.line.central_film - 1.0).abs() < 1e-3);
}

/// A smooth point contact marched in time stays on its steady solution (the squeeze term of a
/// steady state vanishes), and the step mass balance, recomputed in SI from the fields, closes
/// to round-off.
#[test]
fn smooth_transient_point_contact_stays_steady_and_conserves_mass() {
    use cimt::lubrication::area_transient::{AreaWindow, solve_area_window};
    let c = mourier();
    let s = point_settings(65, -3.0);
    let mut solver = AreaSolver::new(&c, &s).unwrap();
    let a = c.hertz_scales().unwrap().0;
    let smooth = |x: &[f64], y: &[f64], _t: f64| vec![0.0; x.len() * y.len()];
    let dt = (5.0 * a / 64.0) / c.entrainment_speed();
    let w = AreaWindow {
        dt,
        steps: 4,
        warmup_steps: 0,
    };
    let r = solve_area_window(&mut solver, &c, &smooth, &w, |_, _, _| {}).unwrap();
    assert!(r.converged_all);
    let dh = (r.last.central_film / r.initial.central_film - 1.0).abs();
    assert!(dh < 1e-6, "drift {dh:.2e}");
    assert!(r.h_central.std / r.h_central.mean < 1e-6);
    assert!(
        r.mass_balance_error < 1e-6,
        "mass {:.2e}",
        r.mass_balance_error
    );
    check_basic(&r.last);
}

/// The shallow dimple of Mourier et al. (SRR 0, R = 15.5 µm, d = 175 nm) passing into the
/// contact, on a coarse grid (65 x 65 over |x|, |y| <= 3a: 12.8 µm cells), up to the third
/// snapshot: the centre-line film matches Mourier's simulated profiles of snapshots 1–3 within
/// 30 nm RMS (measured 17.7, 22.5, 19.5 nm on this grid, biased -17 nm by its low plateau;
/// 2–19 nm at 129^2, see docs/mourier-2006), and the step mass balance of the moving texture,
/// recomputed from the fields, closes to 1e-9 (measured 4e-15).
#[test]
fn mourier_shallow_dimple_matches_the_published_simulation() {
    use cimt::lubrication::mourier2006::{
        self, RunSettings, compare_film, load_case, read_profile,
    };
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/mourier-2006");
    let groups = load_case(&dir).unwrap();
    let g = groups.iter().find(|g| g.id == "ssr0_sim").unwrap();
    let snaps = &g.snapshots[..3];
    let last = snaps
        .iter()
        .map(|s| s.dimple_x)
        .fold(f64::NEG_INFINITY, f64::max);
    let settings = RunSettings {
        nodes: 65,
        ..RunSettings::default()
    };
    let hist = mourier2006::run_group(g, &settings, last, |_, _| {}).unwrap();
    assert!(hist.converged);
    eprintln!(
        "mass balance {:.2e}, {:.1} s",
        hist.mass_balance_error, hist.seconds
    );
    assert!(hist.mass_balance_error < 1e-9);
    for s in snaps {
        let (h, _) = hist.at(s.dimple_x).unwrap();
        let (dx, dh) = read_profile(&s.film_file, 1e-9).unwrap();
        let c = compare_film(&hist.x, &h, &dx, &dh);
        eprintln!(
            "snapshot {}: RMS {:.1} nm, bias {:+.1} nm over {} points",
            s.number,
            c.rms * 1e9,
            c.bias * 1e9,
            c.points
        );
        assert!(
            c.points >= 10 && c.rms < 30e-9,
            "snapshot {}: {c:?}",
            s.number
        );
    }
}

/// The paper's pitch-point strip (w' = 1.95e5 N/m, R = 11.4 mm, 2.5/1.86 m/s, 40 µm wide,
/// 4 rows) with a sine of `amplitude` (m) and 200 µm wavelength on the faster flank, moving at
/// its speed: the contact, the moving map and the Hertz half-width b (m).
fn moving_sine_strip(
    amplitude: f64,
) -> (
    AreaContact,
    cimt::lubrication::area_transient::MovingMaps,
    f64,
) {
    use cimt::lubrication::area_transient::{MovingMap, MovingMaps};
    let lc = pitch_point_line();
    let (n, wl) = (400usize, 200e-6);
    let heights: Vec<f64> = (0..n * 4)
        .map(|k| amplitude * (2.0 * std::f64::consts::PI * (k % n) as f64 / n as f64).sin())
        .collect();
    let maps = MovingMaps(vec![MovingMap {
        heights,
        nx: n,
        ny: 4,
        dx: wl / n as f64,
        dy: 10e-6,
        speed: lc.u1,
    }]);
    (
        AreaContact::strip(&lc, 40e-6),
        maps,
        lc.hertz().unwrap().half_width,
    )
}

/// A sine texture (0.2 µm, 200 µm) moving with flank 1 through a strip with sliding: every
/// implicit-Euler step conserves mass to 1e-9 relative (recomputed in SI from the fields over
/// the pressurized inlet box; measured about 1e-13), for both upwind schemes.
#[test]
fn moving_texture_on_a_strip_conserves_mass_every_step() {
    use cimt::lubrication::area_transient::{AreaWindow, solve_area_window};
    use cimt::lubrication::line::CouetteScheme;
    let (c, maps, b) = moving_sine_strip(0.2e-6);
    for couette in [CouetteScheme::FirstOrder, CouetteScheme::SecondOrder] {
        let s = AreaSolverSettings {
            nx: 129,
            ny: 4,
            rheology: Rheology::Newtonian,
            couette,
            ..Default::default()
        };
        let mut solver = AreaSolver::new(&c, &s).unwrap();
        let dt = 6.0 * b / 128.0 / c.entrainment_speed();
        let w = AreaWindow {
            dt,
            steps: 5,
            warmup_steps: 0,
        };
        let r = solve_area_window(&mut solver, &c, &maps, &w, |_, _, _| {}).unwrap();
        assert!(r.converged_all);
        for st in &r.steps {
            assert!(
                st.mass_balance_error < 1e-9,
                "{couette:?} t {}: {:.3e}",
                st.t,
                st.mass_balance_error
            );
        }
        // The texture moves: the film changes between steps.
        assert!(r.h_min.max - r.h_min.min > 1e-9, "{:?}", r.h_min);
    }
}

/// JFO cavitation on the smooth ball on disc (383 and 1000 MPa, 129^2): a fully flooded smooth
/// contact ruptures once, at the outlet, and never reforms inside the domain, so the mass-
/// conserving solution is the Reynolds-condition one (measured: central and minimum film and
/// peak pressure equal to 1e-6 relative) with a film fraction below 1 only where P = 0
/// (measured min theta 0.06 and 0.001, far downstream in the outlet).
#[test]
fn mass_conserving_cavitation_equals_the_reynolds_condition_on_a_smooth_contact() {
    for load in [15.0, 15.0 * (1.0f64 / 0.383).powi(3)] {
        let c = AreaContact { load, ..mourier() };
        let reynolds = solve(&c, &point_settings(129, -3.0));
        let jfo = solve(
            &c,
            &AreaSolverSettings {
                cavitation: Cavitation::MassConserving,
                ..point_settings(129, -3.0)
            },
        );
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        let theta_min = jfo.film_fraction.iter().fold(1.0f64, |a, &t| a.min(t));
        eprintln!(
            "{load:.1} N: h_c {:.4e} vs {:.4e}, h_min {:.4e} vs {:.4e}, p_max {:.4e} vs {:.4e}, \
             min theta {theta_min:.3}, Newton {} vs {}",
            jfo.central_film,
            reynolds.central_film,
            jfo.min_film,
            reynolds.min_film,
            jfo.peak_pressure,
            reynolds.peak_pressure,
            jfo.iterations,
            reynolds.iterations
        );
        assert!(rel(jfo.central_film, reynolds.central_film) < 1e-6);
        assert!(rel(jfo.min_film, reynolds.min_film) < 1e-6);
        assert!(rel(jfo.peak_pressure, reynolds.peak_pressure) < 1e-6);
        assert!(theta_min < 0.9, "no ruptured zone: min theta {theta_min}");
        for (k, (&th, &p)) in jfo.film_fraction.iter().zip(&jfo.pressure).enumerate() {
            assert!((0.0..=1.0).contains(&th), "node {k}: theta {th}");
            assert!(th == 1.0 || p == 0.0, "node {k}: theta {th} with p {p} Pa");
        }
    }
}

/// A deep sine texture (2 µm, 200 µm, on the faster flank) moving through a strip of the
/// paper's pitch-point contact ruptures and reforms inside the contact inlet (min film fraction
/// 0.60–0.72 upstream of x = 0.9 b). Under JFO every implicit-Euler step conserves mass over
/// the whole interior, ruptured zones included, to 1e-9 relative (measured at most 5e-10; the
/// limited scheme 1.1e-12), for the three upwind schemes; the Reynolds condition's solution of the same steps, put through the
/// same balance, loses or makes 190–360 % of the inflow (it is not mass-conserving where
/// P = 0).
#[test]
fn mass_conserving_cavitation_conserves_mass_through_rupture_and_reformation() {
    use cimt::lubrication::area_transient::{AreaWindow, area_mass_balance, solve_area_window};
    use cimt::lubrication::line::CouetteScheme;
    let (c, maps, b) = moving_sine_strip(2e-6);
    let dt = 6.0 * b / 128.0 / c.entrainment_speed();
    let w = AreaWindow {
        dt,
        steps: 5,
        warmup_steps: 0,
    };
    for couette in [
        CouetteScheme::FirstOrder,
        CouetteScheme::SecondOrder,
        CouetteScheme::Limited,
    ] {
        // The whole-interior balance of every step (the JFO box), for both models.
        let balance = |cavitation: Cavitation| {
            let s = AreaSolverSettings {
                nx: 129,
                ny: 4,
                rheology: Rheology::Newtonian,
                couette,
                cavitation,
                ..Default::default()
            };
            let mut solver = AreaSolver::new(&c, &s).unwrap();
            let mut prev: Option<AreaSolution> = None;
            let mut errors = Vec::new();
            let r = solve_area_window(&mut solver, &c, &maps, &w, |_, _, sol| {
                if let Some(p) = &prev {
                    let whole = AreaSolution {
                        cavitation: Cavitation::MassConserving,
                        ..sol.clone()
                    };
                    errors.push(area_mass_balance(&c, couette, p, &whole, dt));
                }
                prev = Some(sol.clone());
            })
            .unwrap();
            assert!(r.converged_all, "{cavitation:?} {couette:?}");
            check_basic(&r.last);
            (r, errors)
        };
        let (jfo, errors) = balance(Cavitation::MassConserving);
        let show = |v: &[f64]| v.iter().map(|e| format!("{e:.1e}")).collect::<Vec<_>>();
        eprintln!("{couette:?}: JFO step balances {:?}", show(&errors));
        assert_eq!(errors.len(), 4);
        for e in &errors {
            assert!(*e < 1e-9, "{couette:?}: JFO step balance {e:.2e}");
        }
        // The steps' own balance (the window's) is the same whole-interior one.
        assert!(jfo.mass_balance_error < 1e-9);
        let nx = jfo.last.x.len();
        let inlet_theta = (0..nx * 4)
            .filter(|k| jfo.last.x[k % nx] < 0.9 * b)
            .map(|k| jfo.last.film_fraction[k])
            .fold(1.0f64, f64::min);
        assert!(
            inlet_theta < 0.8,
            "{couette:?}: no rupture in the inlet (min theta {inlet_theta})"
        );
        let (_, errors) = balance(Cavitation::Reynolds);
        eprintln!(
            "{couette:?}: Reynolds-condition step balances {:?}",
            show(&errors)
        );
        for e in &errors {
            assert!(*e > 0.5, "{couette:?}: Reynolds-condition balance {e:.2e}");
        }
    }
}

/// Under JFO the limited Couette scheme keeps the second-order accuracy of the smooth film:
/// on the paper's pitch-point strip (smooth, Newtonian, sliding, ruptured outlet) the central
/// film's successive differences over 129, 257 and 513 nodes shrink by 2^p with an observed
/// order p of 1.7 to 2.3 (measured 1.94; against 2,049 nodes the errors are -6.3e-3, -1.6e-3,
/// -4.2e-4), where the first-order scheme's is below 1.2 (measured 0.82, errors +3.2e-2,
/// +1.6e-2, +7.1e-3).
#[test]
fn limited_couette_scheme_is_second_order_on_a_smooth_mass_conserving_film() {
    use cimt::lubrication::line::CouetteScheme;
    let lc = pitch_point_line();
    let c = AreaContact::strip(&lc, 40e-6);
    for (couette, orders) in [
        (CouetteScheme::Limited, 1.7..2.3),
        (CouetteScheme::FirstOrder, 0.0..1.2),
    ] {
        let films: Vec<f64> = [129usize, 257, 513]
            .iter()
            .map(|&nx| {
                let s = AreaSolverSettings {
                    nx,
                    ny: 4,
                    rheology: Rheology::Newtonian,
                    couette,
                    cavitation: Cavitation::MassConserving,
                    ..Default::default()
                };
                let sol = solve(&c, &s);
                let theta_min = sol.film_fraction.iter().fold(1.0f64, |a, &t| a.min(t));
                assert!(
                    theta_min < 0.9,
                    "{couette:?} {nx}: no rupture ({theta_min})"
                );
                sol.central_film
            })
            .collect();
        let order = ((films[1] - films[0]) / (films[2] - films[1])).log2();
        eprintln!("{couette:?}: central films {films:?}, observed order {order:.3}");
        assert!(
            orders.contains(&order),
            "{couette:?}: observed order {order:.3} outside {orders:?}"
        );
    }
}

/// The inexact solve an outer fixed point may ask for (`AreaSolver::set_inexact`: residual
/// 1e-6, P to 1e-5 p_H) on a textured JFO strip whose film ruptures behind each trough
/// (pitch-point line contact with sliding, a 0.6 µm sine of 100 µm along x, 129 x 4,
/// Newtonian, limited Couette term): it takes fewer Newton iterations than the exact solve
/// (measured 15 against 25) and its pressure is within 1e-4 of the peak pressure of the
/// exact one (measured 1.6e-6); an exact solve started from it meets the exact cold
/// solution to 1e-7 of the peak pressure (measured 8e-9) and 1e-6 in the film fraction (the
/// film fraction's own tolerance; measured 2e-8).
#[test]
fn inexact_area_solve_is_close_and_an_exact_solve_from_it_is_exact() {
    use cimt::lubrication::line::CouetteScheme;
    let lc = pitch_point_line();
    let c = AreaContact::strip(&lc, 40e-6);
    let s = AreaSolverSettings {
        nx: 129,
        ny: 4,
        rheology: Rheology::Newtonian,
        couette: CouetteScheme::Limited,
        cavitation: Cavitation::MassConserving,
        ..Default::default()
    };
    let mut solver = AreaSolver::new(&c, &s).unwrap();
    let x = solver.x();
    let ny = solver.y().len();
    let texture: Vec<f64> = (0..x.len() * ny)
        .map(|k| 0.6e-6 * (2.0 * std::f64::consts::PI * x[k % x.len()] / 100e-6).sin())
        .collect();
    let problem = AreaProblem {
        contact: c.clone(),
        texture,
        temperature_rise: Vec::new(),
        squeeze: None,
    };
    let exact = solver.solve(&problem, None).unwrap();
    assert!(exact.converged());
    let theta_min = exact.film_fraction.iter().cloned().fold(1.0f64, f64::min);
    assert!(theta_min < 0.9, "no rupture: min theta {theta_min}");
    let mut fresh = AreaSolver::new(&c, &s).unwrap();
    fresh.set_inexact(true);
    let loose = fresh.solve(&problem, None).unwrap();
    assert!(loose.converged());
    let peak = exact.pressure.iter().cloned().fold(0.0f64, f64::max);
    let gap = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()))
    };
    let d_loose = gap(&loose.pressure, &exact.pressure) / peak;
    eprintln!(
        "Newton iterations: exact {}, inexact {}; inexact pressure off by {d_loose:.2e} of the peak",
        exact.iterations, loose.iterations
    );
    assert!(loose.iterations < exact.iterations);
    assert!(d_loose < 1e-4, "inexact pressure off by {d_loose:.2e}");
    fresh.set_inexact(false);
    let again = fresh.solve(&problem, Some(&loose)).unwrap();
    assert!(again.converged());
    let d_again = gap(&again.pressure, &exact.pressure) / peak;
    let d_theta = gap(&again.film_fraction, &exact.film_fraction);
    eprintln!(
        "exact from inexact: pressure {d_again:.2e} of the peak, film fraction {d_theta:.2e}"
    );
    assert!(d_again < 1e-7, "pressure off by {d_again:.2e}");
    assert!(d_theta < 1e-6, "film fraction off by {d_theta:.2e}");
}

/// The dimpled strip of the thermal cold-start tests: the pitch-point line contact with 20 %
/// slide-to-roll as a 40 um strip, 129 x 8 nodes, Ree–Eyring, limited Couette term,
/// mass-conserving cavitation; spherical-cap dimples 30 um across and 0.5 um deep, one per
/// strip row and every 80 um along x, the row centred on the strip.
fn dimpled_thermal_strip() -> (AreaContact, AreaSolverSettings, AreaProblem) {
    use cimt::lubrication::line::CouetteScheme;
    let lc = LineContact {
        u1: 2.18 * 1.1,
        u2: 2.18 * 0.9,
        ..pitch_point_line()
    };
    let c = AreaContact::strip(&lc, 40e-6);
    let s = AreaSolverSettings {
        nx: 129,
        ny: 8,
        rheology: Rheology::ReeEyring,
        couette: CouetteScheme::Limited,
        cavitation: Cavitation::MassConserving,
        ..Default::default()
    };
    let grid = AreaSolver::new(&c, &s).unwrap();
    let (x, y) = (grid.x(), grid.y());
    let (radius, depth, pitch) = (15e-6, 0.5e-6, 80e-6);
    let texture: Vec<f64> = (0..x.len() * y.len())
        .map(|k| {
            let xr = x[k % x.len()].rem_euclid(pitch) - 0.5 * pitch;
            let r2 = (xr * xr + y[k / x.len()].powi(2)) / (radius * radius);
            if r2 < 1.0 { depth * (1.0 - r2) } else { 0.0 }
        })
        .collect();
    let problem = AreaProblem {
        texture,
        ..AreaProblem::smooth(c.clone())
    };
    (c, s, problem)
}

/// The cold thermal start by grid sequencing (`solve_thermal_area_cold`: the coupling first
/// converged on the next coarser grid, its temperature rise and film resampled onto this one)
/// reaches the same thermal solution as the plain start (the amplitude ramp on this grid, then
/// the coupling from zero rise) in fewer fine-grid coupling iterations: dimpled strip with
/// mass-conserving cavitation, Ree–Eyring, 20 % slide-to-roll.
#[test]
fn sequenced_cold_thermal_start_reaches_the_plain_start_solution() {
    use cimt::lubrication::area_thermal::{solve_thermal_area, solve_thermal_area_cold};
    use cimt::lubrication::area_transient::amplitude_ramp;
    use cimt::lubrication::thermal::ThermalSettings;
    let ts = ThermalSettings {
        tolerance: 0.05,
        max_iterations: 60,
        ..ThermalSettings::default()
    };
    let (c, s, problem) = dimpled_thermal_strip();
    let mut plain = AreaSolver::new(&c, &s).unwrap();
    let (ramped, _) = amplitude_ramp(&mut plain, &problem).unwrap();
    assert!(ramped.converged());
    let reference = solve_thermal_area(&mut plain, &problem, &ts, Some(&ramped)).unwrap();
    let mut sequenced = AreaSolver::new(&c, &s).unwrap();
    let (cold, ramp_steps) = solve_thermal_area_cold(&mut sequenced, &problem, &ts).unwrap();
    assert!(reference.converged && cold.converged);
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    let (mu_a, mu_b) = (
        cold.area.friction_coefficient,
        reference.area.friction_coefficient,
    );
    let theta_min = cold
        .area
        .film_fraction
        .iter()
        .cloned()
        .fold(1.0f64, f64::min);
    eprintln!(
        "coupling iterations: plain {}, sequenced {} (coarse ramp {ramp_steps:?}); mu {mu_b:.6} \
         vs {mu_a:.6}; h_c {:.4e} vs {:.4e} m; T_max {:.3} vs {:.3} K; min theta {theta_min:.3}",
        reference.iterations,
        cold.iterations,
        reference.area.central_film,
        cold.area.central_film,
        reference.max_contact_temperature,
        cold.max_contact_temperature
    );
    assert!(
        theta_min < 0.99,
        "the dimples cavitate: min theta {theta_min}"
    );
    assert!(
        ramp_steps.is_some(),
        "a textured cold start reports its ramp"
    );
    // Both couplings stop within 0.05 K of the fixed point: the solutions agree far closer
    // than the 1e-3 held here.
    assert!(rel(mu_a, mu_b) < 1e-3, "mu {mu_a} vs {mu_b}");
    assert!(rel(cold.area.central_film, reference.area.central_film) < 1e-3);
    assert!(
        (cold.max_contact_temperature - reference.max_contact_temperature).abs() < 0.2,
        "T_max {} vs {} K",
        cold.max_contact_temperature,
        reference.max_contact_temperature
    );
    assert!(
        cold.iterations < reference.iterations,
        "sequenced {} vs plain {} fine iterations",
        cold.iterations,
        reference.iterations
    );
}

/// A relative thermal tolerance (`ThermalSettings::relative_tolerance`, as the strip model's
/// gear contacts use on their finest grid) on the dimpled strip of the test above, cold
/// start by grid sequencing: the coupling ends at a residual below 0.2 % of the largest
/// implied rise and in no more fine-grid iterations than with the absolute 0.05 K
/// (measured 6 against 7), and mu, the central film and the largest contact temperature stay
/// within 1e-4 of the absolute tolerance's (measured 1.7e-5, 2.1e-6 and 2.0e-6): a small
/// fraction of the strip's discretisation error (0.66 % in mu at B on 256 x 32).
#[test]
fn relative_thermal_tolerance_ends_the_strip_coupling_close_to_the_absolute_one() {
    use cimt::lubrication::area_thermal::solve_thermal_area_cold;
    use cimt::lubrication::thermal::ThermalSettings;
    let (c, s, problem) = dimpled_thermal_strip();
    let absolute = ThermalSettings {
        tolerance: 0.05,
        max_iterations: 60,
        ..ThermalSettings::default()
    };
    let relative = ThermalSettings {
        relative_tolerance: 2e-3,
        ..absolute.clone()
    };
    let mut a_solver = AreaSolver::new(&c, &s).unwrap();
    let (a, _) = solve_thermal_area_cold(&mut a_solver, &problem, &absolute).unwrap();
    let mut r_solver = AreaSolver::new(&c, &s).unwrap();
    let (r, _) = solve_thermal_area_cold(&mut r_solver, &problem, &relative).unwrap();
    assert!(a.converged && r.converged);
    let largest = r
        .film_temperature_rise
        .iter()
        .cloned()
        .fold(0.0f64, f64::max);
    let rel = |u: f64, v: f64| (u / v - 1.0).abs();
    let d_mu = rel(r.area.friction_coefficient, a.area.friction_coefficient);
    let d_h = rel(r.area.central_film, a.area.central_film);
    let d_t = rel(r.max_contact_temperature, a.max_contact_temperature);
    eprintln!(
        "fine couplings: absolute {} (residual {:.3} K), relative {} (residual {:.3} K, \
         0.2 % of {largest:.1} K); mu {d_mu:.2e}, h_c {d_h:.2e}, T_max {d_t:.2e} apart",
        a.iterations, a.last_change, r.iterations, r.last_change
    );
    assert!(r.last_change < 2e-3 * largest + 1e-12);
    assert!(r.iterations <= a.iterations);
    assert!(d_mu < 1e-4, "mu {d_mu:.2e} apart");
    assert!(d_h < 1e-4, "h_c {d_h:.2e} apart");
    assert!(d_t < 1e-4, "T_max {d_t:.2e} apart");
}
