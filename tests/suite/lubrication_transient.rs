//! Moving-texture time marching (lubrication::transient) against the steady special case,
//! discrete mass conservation, and the periodicity of a pattern translating in pure rolling.

use std::f64::consts::PI;

use cimt::lubrication::line::{
    self, CouetteScheme, LineContact, LineProblem, LineSolverSettings, Squeeze, TimeScheme,
};
use cimt::lubrication::transient::{
    MovingTexture, STEP_RESIDUAL, WindowSettings, solve_window, step_mass_balance,
};
use cimt::lubrication::{DenseLineDeformation, Lubricant};

/// The paper case at the pitch point (b ≈ 157 µm, p_H ≈ 0.79 GPa), entrainment 2.18 m/s,
/// slide-to-roll ratio `srr = (u1 - u2)/u_e`.
fn contact(srr: f64) -> LineContact {
    let ue = 2.18;
    LineContact {
        load_per_length: 1.95e5,
        radius: 11.4e-3,
        e_reduced: 229e9,
        u1: ue * (1.0 + 0.5 * srr),
        u2: ue * (1.0 - 0.5 * srr),
        lubricant: Lubricant::default(),
        temperature: 313.15,
    }
}

fn settings(nodes: usize) -> LineSolverSettings {
    LineSolverSettings {
        nodes,
        couette: CouetteScheme::FirstOrder,
        ..Default::default()
    }
}

/// Default settings (second-order Couette scheme) with Newtonian rheology on `nodes` nodes.
fn newtonian_settings(nodes: usize) -> LineSolverSettings {
    LineSolverSettings {
        nodes,
        rheology: cimt::lubrication::line::Rheology::Newtonian,
        ..Default::default()
    }
}

/// A sine of RMS height `rq` over `cells` samples of spacing `dx` (one period).
fn sine(rq: f64, cells: usize, dx: f64, speed: f64) -> MovingTexture {
    MovingTexture::sine(rq * 2f64.sqrt(), cells, dx, speed)
}

fn smooth_flank(speed: f64) -> MovingTexture {
    MovingTexture {
        profile: vec![0.0; 8],
        spacing: 1e-6,
        speed,
    }
}

#[test]
fn smooth_window_reproduces_the_steady_solution_every_step() {
    let c = contact(0.2);
    let s = settings(128);
    let steady = line::solve_dense(&LineProblem::smooth(c.clone()), &s).unwrap();
    assert!(steady.converged());
    let mut d = DenseLineDeformation::hertzian(s.nodes, s.dx());
    let dt = s.dx() * c.hertz().unwrap().half_width / c.entrainment_speed();
    let w = WindowSettings {
        duration: Some(6.0 * dt),
        ..Default::default()
    };
    let r = solve_window(
        &c,
        &s,
        &[smooth_flank(c.u1), smooth_flank(c.u2)],
        &w,
        &mut d,
    )
    .unwrap();
    assert!(r.converged_all);
    assert_eq!(r.steps.len(), 6);
    assert!((r.dt / dt - 1.0).abs() < 1e-12);
    let mut worst = 0.0f64;
    for st in &r.steps {
        let e = (st.h_central / steady.central_film - 1.0).abs();
        worst = worst.max(e);
        assert!((st.mu / steady.friction_coefficient - 1.0).abs() < 1e-6);
    }
    println!("smooth: max |h_c/h_c,steady - 1| = {worst:.2e}");
    assert!(worst < 1e-8, "h_c drift {worst:.2e}");
    assert!(r.h_central.std / r.h_central.mean < 1e-8);
}

#[test]
fn every_step_conserves_mass_in_the_solver_discretization() {
    for scheme in [TimeScheme::Characteristic, TimeScheme::ImplicitEuler] {
        // Solved to the steady solver's residual the steps conserve mass to round-off
        // (measured 2.0e-12 and 1.3e-12); to the window's own step residual, to what that
        // residual leaves (6.8e-8 and 2.0e-8).
        conserves_mass(scheme, 1e-10, 1e-10);
        conserves_mass(scheme, STEP_RESIDUAL, 1e-6);
    }
}

fn conserves_mass(scheme: TimeScheme, step_residual: f64, bound: f64) {
    // Sliding, a 50 nm sine on flank 1 (27 cells per period at 256 nodes).
    let c = contact(0.2);
    let s = settings(256);
    let b = c.hertz().unwrap().half_width;
    let dx = s.dx() * b;
    let tex = sine(50e-9, 27, dx, c.u1);
    let mut d = DenseLineDeformation::hertzian(s.nodes, s.dx());
    let w = WindowSettings {
        duration: Some(12.0 * dx / c.entrainment_speed()),
        scheme,
        step_residual,
        ..Default::default()
    };
    let r = solve_window(&c, &s, &[tex, smooth_flank(c.u2)], &w, &mut d).unwrap();
    assert!(r.converged_all);
    assert_eq!(r.steps.len(), 12);
    for st in &r.steps {
        println!(
            "{scheme:?} t {:.3e} s: mass balance error {:.2e}",
            st.t, st.mass_balance_error
        );
    }
    println!(
        "step residual {step_residual:e}: max mass balance error {:.2e}",
        r.mass_balance_error
    );
    assert!(r.mass_balance_error < bound, "{:.2e}", r.mass_balance_error);
    // The check sees the squeeze term: the film changes by much more than the tolerance.
    let dg: f64 = r
        .initial
        .mass_per_area
        .iter()
        .zip(&r.last.mass_per_area)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let gmax = r.initial.mass_per_area.iter().cloned().fold(0.0, f64::max);
    println!(
        "max |delta rho h| over the window / max rho h = {:.2e}",
        dg / gmax
    );
    assert!(dg / gmax > 1e-3);
    // The check is sensitive: a one-step window balances with its dt, not with 2 dt.
    let tex = sine(50e-9, 27, dx, c.u1);
    let w1 = WindowSettings {
        duration: Some(r.dt),
        scheme,
        ..Default::default()
    };
    let r1 = solve_window(&c, &s, &[tex, smooth_flank(c.u2)], &w1, &mut d).unwrap();
    assert_eq!(r1.steps.len(), 1);
    let step = |dt: f64| Squeeze {
        dt,
        previous_mass_per_area: r1.initial.mass_per_area.clone(),
        older_mass_per_area: Vec::new(),
        scheme,
    };
    let good = step_mass_balance(&c, &s, &step(r1.dt), &r1.last);
    let wrong = step_mass_balance(&c, &s, &step(2.0 * r1.dt), &r1.last);
    println!("one step: balance error {good:.2e} with dt, {wrong:.2e} with 2 dt");
    assert!(good < 1e-6 && wrong > 1e-4, "{good:.2e} {wrong:.2e}");
}

#[test]
fn pure_rolling_pattern_repeats_after_one_period() {
    let c = contact(0.0);
    let s = settings(128);
    let b = c.hertz().unwrap().half_width;
    let dx = s.dx() * b;
    let cells = 16;
    const NP: usize = 12;
    let tex = sine(50e-9, cells, dx, c.u1);
    let mut d = DenseLineDeformation::hertzian(s.nodes, s.dx());
    let w = WindowSettings {
        periods: NP as f64,
        ..Default::default()
    };
    let r = solve_window(&c, &s, &[tex, smooth_flank(c.u2)], &w, &mut d).unwrap();
    assert!(r.converged_all);
    assert_eq!(r.steps.len(), NP * cells);
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    let period_change = |j: usize| {
        (0..cells).fold(0.0f64, |e, k| {
            e.max(rel(
                r.steps[k + j * cells].h_central,
                r.steps[k + (j - 1) * cells].h_central,
            ))
        })
    };
    for j in 1..NP {
        eprintln!("period {j}: {:.3e}", period_change(j));
    }
    let e_first = period_change(1);
    let e_last = period_change(NP - 1);
    let var = r.h_central.std / r.h_central.mean;
    println!(
        "pure rolling: h_c change over period 1->2 {e_first:.2e}, last {e_last:.2e}, \
         h_c std/mean {var:.2e}"
    );
    assert!(e_last < 1e-3, "{e_last:.2e}");
    // The same periodic state after a warm-up of 10 periods, then a window of 2 periods.
    let w2 = WindowSettings {
        periods: 2.0,
        warmup: 10.0 * cells as f64 * r.dt,
        ..Default::default()
    };
    let tex = sine(50e-9, cells, dx, c.u1);
    let r2 = solve_window(&c, &s, &[tex, smooth_flank(c.u2)], &w2, &mut d).unwrap();
    assert!(r2.converged_all);
    assert_eq!((r2.warmup_steps, r2.steps.len()), (10 * cells, 2 * cells));
    let e2 = (0..cells).fold(0.0f64, |e, k| {
        e.max(rel(r2.steps[k + cells].h_central, r2.steps[k].h_central))
    });
    let e_same = (0..2 * cells).fold(0.0f64, |e, k| {
        e.max(rel(
            r2.steps[k].h_central,
            r.steps[k + 10 * cells].h_central,
        ))
    });
    println!("warm-up 10 periods: period change {e2:.2e}, vs the long run {e_same:.2e}");
    assert!(e2 < 1e-3, "{e2:.2e}");
    assert!(e_same < 1e-9, "{e_same:.2e}");
    // The texture does move the film (periodicity is not trivially met).
    assert!(var > 1e-3, "{var:.2e}");
}

#[test]
fn sliding_small_sine_window_mean_is_near_smooth_with_spread() {
    let c = contact(0.2);
    let s = settings(256);
    let smooth = line::solve_dense(&LineProblem::smooth(c.clone()), &s).unwrap();
    let b = c.hertz().unwrap().half_width;
    let dx = s.dx() * b;
    // Rq 50 nm, L = 27 dx ≈ 100 µm.
    let tex = sine(50e-9, 27, dx, c.u1);
    println!("L = {:.1} µm", tex.period() * 1e6);
    let mut d = DenseLineDeformation::hertzian(s.nodes, s.dx());
    let r = solve_window(
        &c,
        &s,
        &[tex, smooth_flank(c.u2)],
        &WindowSettings::default(),
        &mut d,
    )
    .unwrap();
    println!(
        "steps {}, h_c mean {:.4e} (smooth {:.4e}) min {:.4e} max {:.4e}; mu mean {:.4e} \
         (smooth {:.4e}) std {:.2e}; mass {:.2e}",
        r.steps.len(),
        r.h_central.mean,
        smooth.central_film,
        r.h_central.min,
        r.h_central.max,
        r.mu.mean,
        smooth.friction_coefficient,
        r.mu.std,
        r.mass_balance_error
    );
    assert!(r.converged_all);
    assert!((r.h_central.mean / smooth.central_film - 1.0).abs() < 0.1);
    assert!(r.h_central.std > 0.0 && r.h_central.max - r.h_central.min > 1e-3 * r.h_central.mean);
    assert!(r.mu.std > 0.0);
    assert!((r.mu.mean / smooth.friction_coefficient - 1.0).abs() < 0.2);
    assert!(r.mu.min <= r.mu.mean && r.mu.mean <= r.mu.max);
}

/// Deformed-to-initial amplitude ratio `A_d/A_i` at the contact centre of a one-sided sine
/// (amplitude `amp`, wavelength about `lambda_b` Hertz half-widths, on flank 1) in pure
/// rolling at `load_factor` times the paper pitch-point load, isothermal Newtonian, 512
/// nodes (1024 and 2048 nodes give the same ratios within 0.003); warm-up one domain transit, then whole periods covering at least 4 b. Returns
/// `(nabla, ratio)` with `nabla = (lambda/b) M^(3/4) / L^(1/2)` (Moes M, L).
fn amplitude_ratio(load_factor: f64, lambda_b: f64, amp: f64) -> (f64, f64) {
    use cimt::lubrication::FftLineDeformation;
    use cimt::lubrication::film_formulas::LineFilmInputs;
    let mut c = contact(0.0);
    c.load_per_length *= load_factor;
    let fi = LineFilmInputs {
        load_per_length: c.load_per_length,
        radius: c.radius,
        entrainment_speed: c.entrainment_speed(),
        e_reduced: c.e_reduced,
        eta0: c.lubricant.viscosity(0.0, c.temperature),
        alpha: c.lubricant.alpha(),
    };
    let s = newtonian_settings(512);
    let b = c.hertz().unwrap().half_width;
    let dx = s.dx() * b;
    let cells = (lambda_b * b / dx).round() as usize;
    let tex = MovingTexture::sine(amp, cells, dx, c.u1);
    let lambda = tex.period();
    let period = lambda / c.u1;
    let w = WindowSettings {
        warmup: (s.x_end - s.x_start) * b / c.u1,
        duration: Some(period * (4.0 * b / lambda).ceil()),
        ..Default::default()
    };
    let mut d = FftLineDeformation::hertzian(s.nodes, s.dx()).unwrap();
    let r = solve_window(&c, &s, &[tex], &w, &mut d).unwrap();
    assert!(r.converged_all);
    let nabla = lambda / b * fi.moes_m().powf(0.75) / fi.moes_l().sqrt();
    let ratio = r.central_film_harmonic(period) / amp;
    println!(
        "load x{load_factor}: lambda/b {:.3}, nabla {nabla:.3}, A_d/A_i {ratio:.4}",
        lambda / b
    );
    (nabla, ratio)
}

/// Venner, Couhier, Lubrecht & Greenwood (1997; abstract in the docs): one-sided waviness
/// shorter than the contact passes hardly deformed, long waves nearly disappear, the ratio is
/// independent of a small amplitude, and it is one function of nabla for all (M, L). Pure
/// rolling, paper pitch-point contact (M = 5.8, L = 22).
#[test]
fn waviness_amplitude_reduction_follows_the_published_trend() {
    let amp = 20e-9;
    let r: Vec<(f64, f64)> = [0.5, 2.0, 4.0, 8.0]
        .iter()
        .map(|&l| amplitude_ratio(1.0, l, amp))
        .collect();
    // Short waves (nabla ≈ 0.4, 43 cells per wave) pass with at most 5 % reduction.
    assert!(r[0].1 > 0.95, "{:?}", r[0]);
    // Monotone in nabla, and long waves (nabla ≈ 6.4) keep less than 35 %.
    for w in r.windows(2) {
        assert!(w[1].1 < w[0].1 - 0.05, "{r:?}");
    }
    assert!(r[3].1 < 0.35, "{:?}", r[3]);
    // Independent of the amplitude below the film (A_i = 20 nm and 40 nm, h_c ≈ 1.17 µm).
    let (_, twice) = amplitude_ratio(1.0, 2.0, 2.0 * amp);
    assert!((twice - r[1].1).abs() < 0.005, "{twice} vs {:?}", r[1]);
}

/// The same function of nabla at a four times higher load (M = 23, the same L): at nabla =
/// 2.26 the two contacts' ratios agree within 0.02 although lambda/b differs by 2.8x.
#[test]
fn waviness_amplitude_reduction_collapses_on_nabla() {
    let amp = 20e-9;
    let (n4, r4) = amplitude_ratio(4.0, 1.0, amp);
    // lambda/b on the paper load giving the same nabla (nabla ∝ lambda/b M^(3/4)).
    let (n1, r1) = amplitude_ratio(1.0, 4f64.powf(0.75) * 1.0, amp);
    assert!((n1 / n4 - 1.0).abs() < 0.01, "{n1} {n4}");
    assert!((r1 - r4).abs() < 0.02, "{r1} vs {r4}");
    // Not trivially equal: this nabla is well inside the transition.
    assert!(r4 < 0.85 && r4 > 0.4, "{r4}");
}

/// Fraction of the variance of `v(x)` over `zone` explained by a least-squares fit of an
/// offset plus sines of the wavelengths `waves` (m).
fn explained_variance(zone: &[(f64, f64)], waves: &[f64]) -> f64 {
    let basis = |x: f64| {
        let mut b = vec![1.0];
        for &l in waves {
            let k = 2.0 * PI / l;
            b.push((k * x).cos());
            b.push((k * x).sin());
        }
        b
    };
    let m = 1 + 2 * waves.len();
    // Normal equations, solved by Gaussian elimination with partial pivoting.
    let mut a = vec![vec![0.0; m + 1]; m];
    for &(x, v) in zone {
        let phi = basis(x);
        for r in 0..m {
            for c in 0..m {
                a[r][c] += phi[r] * phi[c];
            }
            a[r][m] += phi[r] * v;
        }
    }
    for col in 0..m {
        let piv = (col..m)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap();
        a.swap(col, piv);
        let pivot = a[col].clone();
        for (r, row) in a.iter_mut().enumerate() {
            if r != col {
                let f = row[col] / pivot[col];
                for (v, p) in row.iter_mut().zip(&pivot).skip(col) {
                    *v -= f * p;
                }
            }
        }
    }
    let coef: Vec<f64> = (0..m).map(|r| a[r][m] / a[r][r]).collect();
    let mean = zone.iter().map(|z| z.1).sum::<f64>() / zone.len() as f64;
    let (mut res, mut tot) = (0.0, 0.0);
    for &(x, v) in zone {
        let fit: f64 = basis(x).iter().zip(&coef).map(|(p, c)| p * c).sum();
        res += (v - fit).powi(2);
        tot += (v - mean).powi(2);
    }
    1.0 - res / tot
}

/// Greenwood & Morales-Espejel (1994), Venner & Lubrecht (1998): with sliding, the film
/// perturbation inside the Hertzian zone is the waviness itself, reduced, moving with its own
/// surface speed u_r, plus the complementary function generated at the inlet and carried with
/// the entrainment speed u_e, of wavelength `lambda u_e / u_r` (0.8 lambda at SRR 0.5 with the
/// waviness on the faster surface). On the last step's film minus the smooth film over
/// |x| < 0.8 b, sines of both wavelengths explain the ripple, the waviness wavelength alone
/// does not; in pure rolling the two coincide and the waviness wavelength alone explains it.
#[test]
fn sliding_film_ripple_holds_the_complementary_wavelength() {
    let sliding = ripple_fit(0.5);
    let rolling = ripple_fit(0.0);
    println!(
        "SRR 0.5: explained by lambda {:.3}, by lambda and lambda u_e/u_r {:.3}, by lambda \
         and the wrong lambda u_r/u_e {:.3}",
        sliding.0, sliding.1, sliding.2
    );
    println!("SRR 0:   explained by lambda {:.3}", rolling.0);
    // The remainder is the complementary wave's decay along x (a fixed-amplitude sine).
    assert!(sliding.1 > 0.9, "{sliding:?}");
    assert!(sliding.0 < 0.7, "{sliding:?}");
    assert!(sliding.2 < 0.8, "{sliding:?}");
    assert!(rolling.0 > 0.99, "{rolling:?}");
}

/// `(explained by lambda alone, by lambda and lambda u_e/u_1, by lambda and the wrong
/// lambda u_1/u_e)` of the film ripple of a 20 nm sine of wavelength 0.3 b on flank 1 at
/// slide-to-roll ratio `srr`, 512 nodes, Newtonian.
fn ripple_fit(srr: f64) -> (f64, f64, f64) {
    use cimt::lubrication::FftLineDeformation;
    let c = contact(srr);
    let s = newtonian_settings(512);
    let b = c.hertz().unwrap().half_width;
    let dx = s.dx() * b;
    let cells = (0.3 * b / dx).round() as usize;
    let amp = 20e-9;
    let tex = MovingTexture::sine(amp, cells, dx, c.u1);
    let lambda = tex.period();
    let w = WindowSettings {
        warmup: (s.x_end - s.x_start) * b / c.u2,
        duration: Some(lambda / c.u1),
        ..Default::default()
    };
    let mut d = FftLineDeformation::hertzian(s.nodes, s.dx()).unwrap();
    let r = solve_window(&c, &s, &[tex], &w, &mut d).unwrap();
    assert!(r.converged_all);
    let smooth = line::solve(&LineProblem::smooth(c.clone()), &s, &mut d, None).unwrap();
    let zone: Vec<(f64, f64)> = r
        .last
        .x
        .iter()
        .zip(r.last.film.iter().zip(&smooth.film))
        .filter(|(x, _)| x.abs() < 0.8 * b)
        .map(|(&x, (h, h0))| (x, h - h0))
        .collect();
    let ripple = zone.iter().map(|z| z.1).fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(ripple > 0.2 * amp, "{ripple}");
    let complementary = lambda * c.entrainment_speed() / c.u1;
    (
        explained_variance(&zone, &[lambda]),
        explained_variance(&zone, &[lambda, complementary]),
        explained_variance(&zone, &[lambda, lambda * lambda / complementary]),
    )
}

/// The mixed regime of a moving window: both flanks carry a sine of Rq = 0.3 µm and period
/// 30 µm (32 cells at 1,024 nodes), 20 % slide-to-roll, about the smooth film's size, so the
/// composite ridges touch as the flanks slide. With the contact constraint (the window
/// default) no film of any step is below round-off and every step converges; without it the
/// same window has interpenetrating films. The load balance holds in every step.
#[test]
fn moving_window_in_contact_keeps_the_film_non_negative() {
    let c = contact(0.2);
    let s = settings(1024);
    let b = c.hertz().unwrap().half_width;
    let dx = s.dx() * b;
    let cells = 32;
    let textures = [sine(0.8e-6, cells, dx, c.u1), sine(0.8e-6, cells, dx, c.u2)];
    let dt = dx / c.entrainment_speed();
    let run = |contact_constraint: bool| {
        let mut d = cimt::lubrication::FftLineDeformation::hertzian(s.nodes, s.dx()).unwrap();
        let w = WindowSettings {
            duration: Some(160.0 * dt),
            contact_constraint,
            ..Default::default()
        };
        solve_window(&c, &s, &textures, &w, &mut d).unwrap()
    };
    let with = run(true);
    let without = run(false);
    for (label, r) in [("with", &with), ("without", &without)] {
        eprintln!(
            "{label} the constraint: h_min {:.3e} m, load ratio max {:.3}, mean mu {:.4}, \
             converged {}, rescued {}",
            r.h_min.min, r.contact_load_ratio.max, r.mu.mean, r.converged_all, r.rescued_steps
        );
    }
    assert!(
        with.converged_all,
        "every step converges with the constraint"
    );
    assert!(
        with.h_min.min >= -line::FILM_ROUND_OFF,
        "film {:.3e} m",
        with.h_min.min
    );
    assert!(
        with.contact_load_ratio.max > 0.01,
        "the ridges touch: load ratio {:.3e}",
        with.contact_load_ratio.max
    );
    assert!(
        without.h_min.min < -1e-9,
        "without the constraint the films interpenetrate: {:.3e} m",
        without.h_min.min
    );
    assert!(
        with.last.load_error < 1e-6,
        "load {:.2e}",
        with.last.load_error
    );
}

/// A window resumed from a kept march state ([`WindowSettings::rewarm`]) marches only the
/// re-warm-up, and forgets over it most of the temperature rise the state was marched with:
/// the thermal iteration of a moving window resumes a window from an earlier window's state
/// when their rises are close (docs/model.md §13). Both flanks carry sines (50 nm, about 100
/// and 70 µm) at 30 % slide-to-roll, 256 nodes; the re-warm-up is half the warm-up (one
/// domain transit at the slower speed). A state marched at the bulk temperature, resumed
/// with a uniform 1 K rise, keeps less than 8 % of the two rises' difference of the window
/// means of the central film and of mu (measured 4.0 % and 1.6 %; a quarter of the warm-up
/// keeps 19 % and 13 %), while that difference is over 1 % (3.4 % and 1.1 %); resumed at
/// the same rise it repeats the full march to 1e-8.
#[test]
fn resumed_window_forgets_a_stale_temperature_rise() {
    use cimt::lubrication::FftLineDeformation;
    use cimt::lubrication::transient::{WindowStart, solve_window_from};
    let c = contact(0.3);
    let s = settings(256);
    let b = c.hertz().unwrap().half_width;
    let dx = s.dx() * b;
    let cells = (100e-6 / dx).round() as usize;
    let textures = [
        sine(50e-9, cells, dx, c.u1),
        sine(50e-9, (0.7 * cells as f64).round() as usize, dx, c.u2),
    ];
    let warmup = (s.x_end - s.x_start) * b / c.u2;
    let w = WindowSettings {
        warmup,
        duration: Some(textures[0].period() / c.u1),
        rewarm: Some(0.5 * warmup),
        ..Default::default()
    };
    let mut d = FftLineDeformation::hertzian(s.nodes, s.dx()).unwrap();
    let rise = vec![1.0; s.nodes];
    let mut run = |temperature_rise: &[f64], resume| {
        let r = solve_window_from(
            &c,
            &s,
            &textures,
            &w,
            &mut d,
            WindowStart {
                temperature_rise,
                warm: None,
                resume,
                progress: None,
            },
            |_| {},
        )
        .unwrap();
        assert!(r.converged_all);
        r
    };
    let cold = run(&[], None);
    let state = cold.resume_state.clone().expect("a kept state");
    let hot = run(&rise, None);
    let hot_resumed = run(&rise, Some(&state));
    let repeat = run(&[], Some(&state));
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    let kept = |f: fn(&cimt::lubrication::transient::WindowResult) -> f64| {
        (f(&hot_resumed) - f(&hot)).abs() / (f(&cold) - f(&hot)).abs()
    };
    let (kept_h, kept_mu) = (kept(|r| r.h_central.mean), kept(|r| r.mu.mean));
    let rewarm_steps = (0.5 * warmup / cold.dt - 1e-9).ceil() as usize;
    println!(
        "warm-up {} / resumed {} steps; rise changes h_c by {:.2e}, mu by {:.2e}; the resumed \
         window keeps {kept_h:.3} and {kept_mu:.3} of it; repeat {:.2e}",
        cold.warmup_steps,
        hot_resumed.warmup_steps,
        rel(hot.h_central.mean, cold.h_central.mean),
        rel(hot.mu.mean, cold.mu.mean),
        rel(repeat.mu.mean, cold.mu.mean)
    );
    assert!(!cold.resumed && hot_resumed.resumed);
    assert_eq!(hot_resumed.warmup_steps, rewarm_steps);
    assert_eq!(state.step, cold.warmup_steps - rewarm_steps);
    assert_eq!(hot_resumed.steps.len(), hot.steps.len());
    assert!(hot_resumed.effort.steps < hot.effort.steps);
    assert!(rel(hot.h_central.mean, cold.h_central.mean) > 0.01);
    assert!(rel(hot.mu.mean, cold.mu.mean) > 0.005);
    assert!(kept_h < 0.08 && kept_mu < 0.08, "{kept_h} {kept_mu}");
    assert!(rel(repeat.h_central.mean, cold.h_central.mean) < 1e-8);
    assert!(rel(repeat.mu.mean, cold.mu.mean) < 1e-8);
}

/// A warm-up marched mostly on coarser grids ([`CoarseWarmup`]) gives the window of the full
/// warm-up on the window's grid: the mixed regime of two sliding sines (Rq 0.8 µm, 20 cells a
/// period at 512 nodes, 20 % slide-to-roll, Ree–Eyring: the ridges touch, 12 % asperity load
/// share), warm-up one domain transit at the slower speed, window four periods. With the last
/// quarter of the warm-up on the window's grid (the rest on 256 nodes, 10 nodes per period)
/// the window means of mu, the central film and the asperity load share are those of the
/// full warm-up within 1e-3, 1.5e-3 and 5e-3 (measured 1.9e-4, 6.3e-4, 7.8e-4); the coarse
/// state resampled straight into the window (no re-warm-up on the window's grid) is not
/// (6.1e-3, 2.5e-3, 1.1e-2): the re-warm-up carries the coarse grid's state out. The
/// progress hook is told of every step of every grid, in time order, up to each march's end.
#[test]
fn coarse_warmup_gives_the_window_of_the_full_warmup() {
    use cimt::lubrication::FftLineDeformation;
    use cimt::lubrication::transient::{
        COARSE_WARMUP_MIN_NODES, CoarseWarmup, MarchProgress, ProgressHook, WindowStart,
        solve_window_from,
    };
    let c = contact(0.2);
    let s = LineSolverSettings {
        nodes: 512,
        ..Default::default()
    };
    let b = c.hertz().unwrap().half_width;
    let dx = s.dx() * b;
    let cells = 20;
    let textures = [sine(0.8e-6, cells, dx, c.u1), sine(0.8e-6, cells, dx, c.u2)];
    let warmup = (s.x_end - s.x_start) * b / c.u2;
    // Every step of the march is told to the progress hook, coarse ones included.
    let told = std::cell::RefCell::new(Vec::<MarchProgress>::new());
    let tell = |m: MarchProgress| told.borrow_mut().push(m);
    let run = |coarse_warmup: Option<CoarseWarmup>| {
        told.borrow_mut().clear();
        let mut d = FftLineDeformation::hertzian(s.nodes, s.dx()).unwrap();
        let w = WindowSettings {
            warmup,
            duration: Some(4.0 * textures[0].period() / c.u1),
            coarse_warmup,
            ..Default::default()
        };
        let start = WindowStart {
            progress: Some(ProgressHook(&tell)),
            ..WindowStart::default()
        };
        let r = solve_window_from(&c, &s, &textures, &w, &mut d, start, |_| {}).unwrap();
        assert!(r.converged_all);
        r
    };
    let feature = textures[0].period();
    let full = run(None);
    assert_eq!(told.borrow().len(), full.effort.steps);
    let coarse = run(Some(CoarseWarmup {
        rewarm: 0.25 * warmup,
        shortest_feature: feature,
    }));
    {
        let told = told.borrow();
        let on = |nodes: usize| told.iter().filter(|m| m.nodes == nodes).collect::<Vec<_>>();
        let (fine, coarse_told) = (on(512), on(256));
        // The coarse march takes one window step past its warm-up (to keep its state).
        assert_eq!(coarse_told.len(), coarse.coarse_warmup_steps + 1);
        assert_eq!(fine.len(), coarse.effort.steps);
        assert_eq!(fine.len() + coarse_told.len(), told.len());
        for level in [&fine, &coarse_told] {
            assert!(level.windows(2).all(|p| p[1].t > p[0].t), "time advances");
            let last = level.last().unwrap();
            assert!((last.t / last.end - 1.0).abs() < 1e-12, "{last:?}");
        }
        assert!((fine[0].t / (coarse.coarse_warmup_duration + coarse.dt) - 1.0).abs() < 1e-12);
    }
    let straight = run(Some(CoarseWarmup {
        rewarm: 0.0,
        shortest_feature: feature,
    }));
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    let change = |r: &cimt::lubrication::transient::WindowResult| {
        (
            rel(r.mu.mean, full.mu.mean),
            rel(r.h_central.mean, full.h_central.mean),
            rel(r.contact_load_ratio.mean, full.contact_load_ratio.mean),
        )
    };
    let (dmu, dh, dload) = change(&coarse);
    let (smu, sh, sload) = change(&straight);
    println!(
        "full: {} steps, mu {:.6}, h_c {:.4e} m, load share {:.4}; coarse: {} + {} steps \
         ({} nodes), changes {dmu:.2e} {dh:.2e} {dload:.2e}; straight: {smu:.2e} {sh:.2e} \
         {sload:.2e}",
        full.warmup_steps,
        full.mu.mean,
        full.h_central.mean,
        full.contact_load_ratio.mean,
        coarse.coarse_warmup_steps,
        coarse.warmup_steps,
        coarse.coarse_warmup_nodes,
    );
    assert!(full.contact_load_ratio.mean > 0.01, "the ridges touch");
    assert_eq!(coarse.coarse_warmup_nodes, 256);
    assert!(coarse.coarse_warmup_nodes >= COARSE_WARMUP_MIN_NODES);
    assert_eq!(
        coarse.warmup_steps,
        (0.25 * warmup / full.dt - 1e-9).ceil() as usize
    );
    assert!(coarse.coarse_warmup_steps > 0);
    assert!(
        ((coarse.warmup_steps as f64 * coarse.dt + coarse.coarse_warmup_duration)
            / (full.warmup_steps as f64 * full.dt)
            - 1.0)
            .abs()
            < 2.0 * full.dt / warmup,
        "the same warm-up time"
    );
    assert_eq!(coarse.steps.len(), full.steps.len());
    assert!(
        dmu < 1e-3 && dh < 1.5e-3 && dload < 5e-3,
        "{dmu} {dh} {dload}"
    );
    assert!(smu > 3e-3 && sload > 5e-3, "{smu} {sload}");
}
