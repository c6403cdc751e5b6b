//! 6-DoF gear dynamics: equilibrium, energy conservation, natural frequencies, integrator
//! agreement and order, friction sign, periodic steady state.
#![allow(clippy::needless_range_loop)]
use cimt::gear::dynamics::{STATE, harmonic_amplitude};
use cimt::gear::ode::rk4_step;
use cimt::gear::*;

fn pair() -> GearPair {
    GearPair::new(GearPairSpec::paper_case()).unwrap()
}

/// Conservative or equilibrium check configurations: constant stiffness, no excitation.
fn constant_spec(k: f64, damped: bool) -> DynamicsSpec {
    let mut s = DynamicsSpec::paper_case();
    s.stiffness = StiffnessModel::Constant(k);
    s.transmission_error = TransmissionError::Constant(0.0);
    if !damped {
        s.mesh_damping = MeshDamping::None;
        s.support_damping_x = [0.0; 2];
        s.support_damping_y = [0.0; 2];
    }
    s
}

#[test]
fn static_state_under_constant_stiffness_stays_at_t_over_rb() {
    let model = GearDynamics::new(pair(), constant_spec(7.7e8, true)).unwrap();
    let set = SolverSettings {
        report_periods: 5,
        ..Default::default()
    };
    let r = model.simulate(&set).unwrap();
    let f0 = 500.0 / model.pair.base_radius[0];
    let worst = r
        .series
        .force_total
        .iter()
        .map(|f| (f - f0).abs() / f0)
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "mesh force deviates by {worst:.2e}");
    assert!(r.converged && r.periods == set.min_periods);
    assert!(
        r.summary.x_p.peak_to_peak == 0.0,
        "no friction, no OLOA motion"
    );
}

#[test]
fn undamped_constant_stiffness_conserves_energy() {
    let model = GearDynamics::new(pair(), constant_spec(7.678e8, false)).unwrap();
    let ys = model.static_state();
    let mut y0 = ys;
    y0[2] += 1e-6;
    y0[3] -= 0.5e-6;
    y0[4] += 1e-6;
    y0[5] -= 1e-6;
    y0[6] += 0.01;
    y0[9] += 0.01;
    let e_vib = model.mechanical_energy(0.0, &y0) - model.mechanical_energy(0.0, &ys);
    let set = SolverSettings::default();
    let periods = 10;
    let st = model.period_states(y0, periods, &set).unwrap();
    let e0 = model.mechanical_energy(0.0, &y0);
    let mut worst: f64 = 0.0;
    for p in 1..=periods {
        let e = model.mechanical_energy(0.0, &st[p]);
        worst = worst.max((e - e0).abs() / e_vib / p as f64);
    }
    println!("energy drift per period {worst:.2e} of the vibration energy ({e_vib:.3e} J)");
    assert!(worst < 1e-8, "energy drift per period {worst:.2e}");
    // Rigid-body momentum J_p theta_p'/r_bp + J_g theta_g'/r_bg is conserved (it is zero).
    let rb = model.pair.base_radius;
    let mom = |y: &[f64; STATE]| 5.4e-3 * y[6] / rb[0] + 7.8e-3 * y[7] / rb[1];
    let scale = st
        .iter()
        .map(|y| 5.4e-3 * y[6].abs() / rb[0])
        .fold(0.0, f64::max);
    assert!((mom(&st[periods]) - mom(&y0)).abs() < 1e-11 * scale);
}

#[test]
fn torsional_limit_has_natural_frequency_sqrt_k_over_me() {
    let k = 7.7e8;
    let mut s = constant_spec(k, false);
    s.support_stiffness_y = [1e18; 2];
    let model = GearDynamics::new(pair(), s).unwrap();
    let modal = modal_analysis(&model).unwrap();
    let f_ref = (k / model.equivalent_mass).sqrt() / (2.0 * std::f64::consts::PI);
    let rb = model.pair.base_radius;
    let me = 5.4e-3 * 7.8e-3 / (5.4e-3 * rb[1] * rb[1] + 7.8e-3 * rb[0] * rb[0]);
    assert!((model.equivalent_mass - me).abs() < 1e-15);
    let f = modal
        .modes
        .iter()
        .filter(|m| !m.rigid_body)
        .map(|m| m.frequency_hz)
        .fold(f64::INFINITY, |a, b| {
            if (b - f_ref).abs() < (a - f_ref).abs() {
                b
            } else {
                a
            }
        });
    assert!((f - f_ref).abs() / f_ref < 1e-6, "{f} vs {f_ref}");
    assert!(modal.modes.iter().filter(|m| m.rigid_body).count() == 1);
}

#[test]
fn simulated_free_vibration_oscillates_at_the_modal_frequency() {
    let model = GearDynamics::new(pair(), constant_spec(7.7e8, false)).unwrap();
    let modal = modal_analysis(&model).unwrap();
    let mode = modal.modes.iter().find(|m| !m.rigid_body).unwrap();
    let ys = model.static_state();
    let mut y = ys;
    let amp = 1e-7 / mode.shape.iter().map(|v| v.abs()).fold(0.0, f64::max);
    for i in 0..6 {
        y[i] += amp * mode.shape[i];
    }
    let ctx = model.context_at(0.5);
    let h = 1.0 / (mode.frequency_hz * 400.0);
    let mut f = |_t: f64, s: &[f64; STATE]| model.derivative(0.5, s, &ctx);
    // Zero crossings (upward) of theta_p deviation, interpolated linearly.
    let mut crossings = Vec::new();
    let mut prev = y[0] - ys[0];
    let mut t = 0.0;
    while crossings.len() < 21 {
        y = rk4_step(&mut f, t, &y, h);
        t += h;
        let cur = y[0] - ys[0];
        if prev < 0.0 && cur >= 0.0 {
            crossings.push(t - h * cur / (cur - prev));
        }
        prev = cur;
    }
    let period = (crossings[20] - crossings[0]) / 20.0;
    let f_sim = 1.0 / period;
    assert!(
        (f_sim - mode.frequency_hz).abs() / mode.frequency_hz < 1e-6,
        "{f_sim} vs {}",
        mode.frequency_hz
    );
}

fn paper_model(friction: FrictionModel) -> GearDynamics {
    let mut s = DynamicsSpec::paper_case();
    s.friction = friction;
    GearDynamics::new(pair(), s).unwrap()
}

#[test]
fn rk4_and_dopri5_agree_on_the_paper_case() {
    let model = paper_model(FrictionModel::Coulomb { mu: 0.05 });
    let rk = model.simulate(&SolverSettings::default()).unwrap();
    let dp = model
        .simulate(&SolverSettings {
            method: Method::Dopri5,
            ..Default::default()
        })
        .unwrap();
    assert!(rk.converged && dp.converged);
    let fmax = rk.summary.force_total.max;
    let worst = rk
        .series
        .force_total
        .iter()
        .zip(&dp.series.force_total)
        .map(|(a, b)| (a - b).abs() / fmax)
        .fold(0.0, f64::max);
    println!(
        "RK4 vs Dopri5 steady mesh force: {worst:.2e}; Dopri5 steps {} rejected {}",
        dp.steps, dp.rejected_steps
    );
    assert!(worst < 1e-6, "{worst:.2e}");
    let xr = (rk.summary.x_p.rms - dp.summary.x_p.rms).abs() / rk.summary.x_p.rms;
    assert!(xr < 1e-6, "OLOA RMS differs by {xr:.2e}");
}

#[test]
fn rk4_converges_at_fourth_order_on_the_paper_case() {
    let model = paper_model(FrictionModel::Coulomb { mu: 0.05 });
    let y0 = model.static_state();
    let run = |n: usize| {
        let set = SolverSettings {
            steps_per_period: n,
            ..Default::default()
        };
        model.period_states(y0, 2, &set).unwrap()[2]
    };
    let reference = run(16_000);
    let rb = model.pair.base_radius;
    let dte_err = |y: &[f64; STATE]| {
        (rb[0] * (y[0] - reference[0]) - rb[1] * (y[1] - reference[1]) + y[2] - reference[2] - y[3]
            + reference[3])
            .abs()
    };
    let e1 = dte_err(&run(1000));
    let e2 = dte_err(&run(2000));
    let ratio = e1 / e2;
    println!("DTE error {e1:.3e} -> {e2:.3e}, ratio {ratio:.2}");
    assert!((12.0..20.0).contains(&ratio), "ratio {ratio}");
}

#[test]
fn coulomb_friction_opposes_sliding_and_reverses_at_the_pitch_point() {
    let mu = 0.05;
    let model = paper_model(FrictionModel::Coulomb { mu });
    let r = model.simulate(&SolverSettings::default()).unwrap();
    assert!(r.converged);
    let ser = &r.series;
    let mut seen_pos = false;
    let mut seen_neg = false;
    for i in 0..ser.phase.len() {
        for j in 0..2 {
            let (s, f, ff) = (ser.s[j][i], ser.force[j][i], ser.friction[j][i]);
            assert!((ff.abs() - mu * f).abs() <= 1e-9 * f.max(1.0));
            if f > 0.0 && s != 0.0 {
                // Force on the pinion along -u_s: positive before the pitch point.
                assert!(ff * s < 0.0);
                seen_pos |= ff > 0.0;
                seen_neg |= ff < 0.0;
            }
        }
    }
    assert!(seen_pos && seen_neg);
    assert!(r.summary.x_p.rms > 0.0 && r.summary.x_g.rms > 0.0);
    println!(
        "paper case, mu = {mu}: OLOA RMS x_p {:.4e} m x_g {:.4e} m, p2p {:.4e}; LOA RMS y_p {:.4e}",
        r.summary.x_p.rms, r.summary.x_g.rms, r.summary.x_p.peak_to_peak, r.summary.y_p.rms
    );
}

#[test]
fn steady_state_is_periodic_and_mean_force_balances_the_torque() {
    let model = paper_model(FrictionModel::None);
    let set = SolverSettings {
        report_periods: 2,
        ..Default::default()
    };
    let r = model.simulate(&set).unwrap();
    assert!(r.converged);
    assert!(*r.periodicity_residuals.last().unwrap() < set.periodic_tolerance);
    // Two reported periods are identical sample by sample.
    let n = set.steps_per_period;
    let f = &r.series.force_total;
    let scale = r.summary.force_total.max;
    let worst = (0..n)
        .map(|i| (f[i] - f[i + n]).abs() / scale)
        .fold(0.0, f64::max);
    assert!(worst < 1e-7, "period-to-period change {worst:.2e}");
    // Torque balance over a period: mean force = T_p / r_bp (to the sampling of the jumps).
    let rel = (r.summary.force_total.mean - r.summary.static_force).abs() / r.summary.static_force;
    assert!(rel < 2e-4, "mean force off by {rel:.2e}");
    // Spectrum: the mesh harmonics of a stiffness-excited response are non-zero.
    assert!(r.summary.force_total.harmonics[0] > 0.0 && r.summary.dte.harmonics.len() == 10);
    // The load along the path covers the whole path of contact.
    let path = r.load_along_path(&model.pair);
    let smin = path.iter().map(|p| p.s).fold(f64::INFINITY, f64::min);
    let smax = path.iter().map(|p| p.s).fold(f64::NEG_INFINITY, f64::max);
    assert!((smin - model.pair.s_a).abs() < 1e-12);
    assert!(model.pair.s_e - smax < model.pair.base_pitch / n as f64 * 1.01);
}

#[test]
fn contact_loss_gives_zero_force() {
    let model = paper_model(FrictionModel::None);
    let mut y = model.static_state();
    y[0] = -1e-3; // rotate the pinion back: teeth separate
    let ctx = model.context_at(0.1);
    let pf = model.forces(0.1, &y, &ctx);
    assert!(pf.delta[0] < 0.0 && pf.force == [0.0, 0.0]);
}

#[test]
fn harmonic_amplitude_of_a_sampled_sine() {
    let n = 1000;
    let v: Vec<f64> = (0..n)
        .map(|j| 0.3 + 2.5 * (2.0 * std::f64::consts::PI * 3.0 * j as f64 / n as f64 + 0.4).sin())
        .collect();
    assert!((harmonic_amplitude(&v, 3) - 2.5).abs() < 1e-12);
    assert!(harmonic_amplitude(&v, 2).abs() < 1e-12);
}

#[test]
fn bad_dynamics_input_names_the_field() {
    let mut s = DynamicsSpec::paper_case();
    s.mass = [2.89, -1.0];
    let e = GearDynamics::new(pair(), s).unwrap_err().to_string();
    assert!(e.contains("inertia.mass[1]"), "{e}");
    let mut s = DynamicsSpec::paper_case();
    s.friction = FrictionModel::Coulomb { mu: -0.1 };
    assert!(
        GearDynamics::new(pair(), s)
            .unwrap_err()
            .to_string()
            .contains("friction.mu")
    );
    let bad = SolverSettings {
        steps_per_period: 3,
        ..Default::default()
    };
    let model = paper_model(FrictionModel::None);
    assert!(
        model
            .simulate(&bad)
            .unwrap_err()
            .to_string()
            .contains("solver.steps_per_period")
    );
}

#[test]
fn hysteresis_damping_follows_eq_11_with_the_delta_factor() {
    let v = 0.2;
    let mut s = DynamicsSpec::paper_case();
    s.mesh_damping = MeshDamping::Hysteresis {
        approach_velocity: v,
    };
    let model = GearDynamics::new(pair(), s).unwrap();
    let mut y = model.static_state();
    y[6] = 0.3; // pinion vibratory speed: delta' = r_bp * 0.3
    let tau = 0.8; // single contact
    let ctx = model.context_at(tau);
    assert!(ctx.active[0] && !ctx.active[1]);
    let pf = model.forces(tau, &y, &ctx);
    let a = 1.0 - 0.022 * v.powf(0.36);
    let c = pf.k[0] * pf.delta[0] * 6.0 * (1.0 - a) / (v * ((2.0 * a - 1.0).powi(2) + 3.0));
    let expect = pf.k[0] * pf.delta[0] + c * model.pair.base_radius[0] * 0.3;
    assert!(
        (pf.force[0] - expect).abs() < 1e-9 * expect,
        "{} vs {expect}",
        pf.force[0]
    );
    let r = model.simulate(&SolverSettings::default()).unwrap();
    assert!(
        r.converged,
        "residuals {:?}",
        r.periodicity_residuals.last()
    );
}

#[test]
fn friction_table_forcing_gives_the_static_oloa_offset() {
    // Only a constant sliding-friction force F0 on every loaded pair: in the periodic state the
    // mean of x_p is mean(sum F_fp) / k_px = eps F0 / k_px (pairs carry it eps of the time).
    let f0 = 120.0;
    let table = FrictionTable {
        s: vec![-0.02, 0.02],
        c_m: vec![0.0, 0.0],
        f_s: vec![f0, f0],
        f_r: vec![0.0, 0.0],
    };
    let model = paper_model(FrictionModel::Table(table));
    let r = model.simulate(&SolverSettings::default()).unwrap();
    assert!(r.converged);
    let expect = model.pair.contact_ratio * f0 / 5.82e8;
    let got = r.summary.x_p.mean;
    assert!((got - expect).abs() / expect < 1e-3, "{got} vs {expect}");
    let got_g = r.summary.x_g.mean;
    assert!(
        (got_g + expect).abs() / expect < 1e-3,
        "{got_g} vs {}",
        -expect
    );
}

#[test]
fn viscous_friction_coupling_is_dissipative() {
    // Conservative system plus the C_m coupling alone: the mechanical energy must fall every
    // period (the coupling's power is -C_m du_s^2), and stays constant without it.
    let run = |cm: f64| {
        let mut s = constant_spec(7.678e8, false);
        s.friction = FrictionModel::Table(FrictionTable {
            s: vec![-0.02, 0.02],
            c_m: vec![cm, cm],
            f_s: vec![0.0, 0.0],
            f_r: vec![0.0, 0.0],
        });
        let model = GearDynamics::new(pair(), s).unwrap();
        let ys = model.static_state();
        let mut y0 = ys;
        y0[4] = 1e-6;
        y0[2] += 1e-6;
        let st = model
            .period_states(y0, 5, &SolverSettings::default())
            .unwrap();
        let e_s = model.mechanical_energy(0.0, &ys);
        st.iter()
            .map(|y| model.mechanical_energy(0.0, y) - e_s)
            .collect::<Vec<f64>>()
    };
    let e0 = run(0.0);
    let e1 = run(2000.0);
    for w in e1.windows(2) {
        assert!(w[1] < w[0], "energy rose: {e1:?}");
    }
    assert!(e1[5] < 0.99 * e1[0], "{e1:?}");
    assert!((e0[5] - e0[0]).abs() < 1e-7 * e0[0], "{e0:?}");
}

#[test]
fn prepared_integrator_matches_period_states() {
    let model = paper_model(FrictionModel::Coulomb { mu: 0.05 });
    let set = SolverSettings::default();
    let y0 = model.static_state();
    let st = model.period_states(y0, 3, &set).unwrap();
    let mut integ = PeriodIntegrator::new(&model, &set).unwrap();
    let mut y = y0;
    for _ in 0..3 {
        y = integ.period(y);
    }
    assert_eq!(y, st[3]);
    // Work pinned: 4 RHS evaluations per RK4 step, steps = 4000 + switching phases per period.
    let extra = model.rk4_grid(4000).len() - 1 - 4000;
    assert_eq!(integ.rhs_evaluations(), 3 * 4 * (4000 + extra) as u64);
    assert!(extra <= 3);
}

#[test]
fn dynamics_result_serializes_for_the_summary_json() {
    let model = paper_model(FrictionModel::Coulomb { mu: 0.05 });
    let set = SolverSettings {
        steps_per_period: 400,
        max_periods: 5,
        ..Default::default()
    };
    let r = model.simulate(&set).unwrap();
    let v = serde_json::to_value(&r).unwrap();
    assert!(v["converged"].is_boolean());
    assert!(v["summary"]["x_p"]["rms"].is_number());
    assert_eq!(
        v["summary"]["force_total"]["harmonics"]
            .as_array()
            .unwrap()
            .len(),
        10
    );
    assert_eq!(v["series"]["force_total"].as_array().unwrap().len(), 400);
    assert_eq!(v["method"], "Rk4");
    // Not periodic within 5 periods at 1e-8: reported as such, not hidden.
    assert!(!r.converged && r.periods == 5);
}
