//! The coupled gear–TEHL loop (Fig. 3): convergence, the fixed-table identity, thread
//! independence and physical consistency, on small grids.

use cimt::coupled::{
    ContactModel, CoupledResult, CoupledSettings, CoupledStart, FixedFriction, LineTehl,
    LineTehlOptions, PositionInput, WarmStart, simulate_coupled, simulate_coupled_from,
};
use cimt::gear::{FrictionModel, FrictionTable, GearDynamics, GearPair};
use cimt::problem::Problem;
use cimt::texture::TextureSpec;

/// The paper case with a smooth texture and a reduced dynamics grid.
fn small_problem(texture: TextureSpec) -> Problem {
    let mut p = Problem::paper_case();
    p.texture.spec = texture;
    p.solver.steps_per_mesh_period = 1000;
    p.solver.nx = Some(192);
    p
}

fn dynamics(problem: &Problem) -> GearDynamics {
    let pair = GearPair::new(problem.gear_pair_spec().unwrap()).unwrap();
    GearDynamics::new(pair, problem.dynamics_spec(FrictionModel::None).unwrap()).unwrap()
}

fn settings(problem: &Problem, positions: usize) -> CoupledSettings {
    CoupledSettings {
        positions,
        tolerance: 1e-5,
        max_iterations: problem.solver.max_iterations,
        damping_limit: None,
        warm_start: WarmStart::FirstPass,
        reuse_load_change: 0.0,
        dynamics: problem.dynamics_settings(),
    }
}

fn run_smooth(threads: usize) -> CoupledResult {
    let problem = small_problem(TextureSpec::Smooth);
    let model = dynamics(&problem);
    let tehl = LineTehl::new(&problem, LineTehlOptions::of(&problem)).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| simulate_coupled(&model, &tehl, &settings(&problem, 8), &|_| {}))
        .unwrap()
}

/// Smooth paper case, 8 positions, 192 nodes: the residual falls below 1e-5 within the
/// iteration limit and decreases monotonically after the first pass; the result does not
/// depend on the number of threads (bit-identical); friction changes sign with sliding at
/// the pitch point; the mean friction coefficient is in the band of lubricated steel gears.
#[test]
fn smooth_paper_case_converges_identically_on_one_and_two_threads() {
    let one = run_smooth(1);
    let two = run_smooth(2);
    assert!(
        one.converged,
        "history {:?} periodic {} unconverged {:?}",
        one.residual_history, one.dynamics.converged, one.unconverged_at
    );
    let h = &one.residual_history;
    assert!(*h.last().unwrap() < 1e-5, "{h:?}");
    assert!(h.len() <= 30);
    for w in h.windows(2).skip(1) {
        assert!(w[1] < w[0], "residual not decreasing: {h:?}");
    }
    // 1 vs 2 threads: identical to the last bit.
    assert_eq!(one.residual_history, two.residual_history);
    assert_eq!(one.table, two.table);
    assert_eq!(
        one.dynamics.summary.x_p.rms.to_bits(),
        two.dynamics.summary.x_p.rms.to_bits()
    );
    // Friction opposes sliding: mu has the sign of u1 - u2 (negative before the pitch point,
    // positive after it), and the pitch point lies between two positions of opposite sign.
    for p in &one.positions {
        assert!(p.mu * p.sliding_speed > 0.0, "s {} mu {}", p.s, p.mu);
    }
    let mean: f64 =
        one.positions.iter().map(|p| p.mu.abs()).sum::<f64>() / one.positions.len() as f64;
    assert!((0.01..=0.12).contains(&mean), "mean friction {mean}");
    // The pinion x-force table opposes the pinion's sliding: -F_s.
    for (k, p) in one.positions.iter().enumerate() {
        assert_eq!(one.table.f_s[k], -p.f_s);
    }
}

/// A pass keeps the solve of a position whose load moved by at most `reuse_load_change`
/// since it was solved: on the smooth paper case (8 positions, 192 nodes) the later passes
/// solve fewer positions, and the answer stays within that fraction of the run that solves
/// every position in every pass (mean |mu| and OLOA RMS to 1e-3 relative, the tolerance's
/// own size: a table entry solved at a load within 0.1 % of the final one). Out of range
/// it is refused naming the field.
#[test]
fn settled_positions_keep_their_solve_and_the_answer() {
    let problem = small_problem(TextureSpec::Smooth);
    let model = dynamics(&problem);
    let tehl = LineTehl::new(&problem, LineTehlOptions::of(&problem)).unwrap();
    let every = simulate_coupled(&model, &tehl, &settings(&problem, 8), &|_| {}).unwrap();
    let reuse_settings = CoupledSettings {
        reuse_load_change: 1e-3,
        ..settings(&problem, 8)
    };
    let reuse = simulate_coupled(&model, &tehl, &reuse_settings, &|_| {}).unwrap();
    assert!(
        every.converged && reuse.converged,
        "{:?} {:?}",
        every.residual_history,
        reuse.residual_history
    );
    assert_eq!(every.solves_per_pass, vec![8; every.iterations]);
    assert!(every.reused_at.is_empty());
    let solves: usize = reuse.solves_per_pass.iter().sum();
    assert_eq!(reuse.solves_per_pass.len(), reuse.iterations);
    assert_eq!(reuse.solves_per_pass[0], 8);
    assert!(
        solves < 8 * reuse.iterations,
        "no position reused: {:?}",
        reuse.solves_per_pass
    );
    let mean = |r: &CoupledResult| {
        r.positions.iter().map(|p| p.mu.abs()).sum::<f64>() / r.positions.len() as f64
    };
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(mean(&reuse), mean(&every)) < 1e-3,
        "mean |mu| {} vs {}",
        mean(&reuse),
        mean(&every)
    );
    let (a, b) = (
        reuse.dynamics.summary.x_p.rms,
        every.dynamics.summary.x_p.rms,
    );
    assert!(rel(a, b) < 1e-3, "OLOA rms {a} vs {b}");
    let bad = CoupledSettings {
        reuse_load_change: 0.5,
        ..settings(&problem, 8)
    };
    let err = simulate_coupled(&model, &tehl, &bad, &|_| {}).unwrap_err();
    assert!(
        err.to_string().contains("solver.reuse_load_change"),
        "{err}"
    );
}

/// With the contact model replaced by a fixed table, the loop adds nothing: its dynamics is
/// the dynamics run with that table (x-forces -F_s, -F_r on the pinion) to within the
/// periodicity tolerance (measured 1e-9 relative; asserted 1e-7), and the second pass's
/// residual is at round-off level.
/// A run started from the converged end of the same run on half the nodes (what `cimt
/// simulate` does with its error estimate's run) reaches the same fixed point: on the smooth
/// paper case (8 positions, 192 nodes, every position solved in every pass) the mean |mu|
/// and the OLOA RMS equal the run from the friction-free start to 5e-4 relative, in fewer
/// passes. The bound is the positions' thermal coupling, which stops within 0.05 K of its
/// fixed point wherever it starts (measured: 8e-5 in mu, 1.5e-4 in OLOA RMS; 4 passes
/// against 2).
#[test]
fn a_start_from_the_coarse_run_reaches_the_same_fixed_point_in_fewer_passes() {
    let problem = small_problem(TextureSpec::Smooth);
    let model = dynamics(&problem);
    let options = LineTehlOptions::of(&problem);
    let tehl = LineTehl::new(&problem, options).unwrap();
    let coarse_tehl = LineTehl::new(
        &problem,
        LineTehlOptions {
            nodes: options.nodes / 2,
            ..options
        },
    )
    .unwrap();
    let set = settings(&problem, 8);
    let cold = simulate_coupled(&model, &tehl, &set, &|_| {}).unwrap();
    let coarse = simulate_coupled(&model, &coarse_tehl, &set, &|_| {}).unwrap();
    assert!(cold.converged && coarse.converged);
    let start = CoupledStart::of(&coarse);
    let warm = simulate_coupled_from(&model, &tehl, &set, Some(&start), &|_| {}).unwrap();
    assert!(warm.converged, "{:?}", warm.residual_history);
    eprintln!(
        "passes: cold {:?}, from the coarse run {:?}",
        cold.residual_history, warm.residual_history
    );
    assert!(
        warm.iterations < cold.iterations,
        "{} vs {} passes",
        warm.iterations,
        cold.iterations
    );
    let mean = |r: &CoupledResult| {
        r.positions.iter().map(|p| p.mu.abs()).sum::<f64>() / r.positions.len() as f64
    };
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    let (a, b) = (mean(&warm), mean(&cold));
    eprintln!("mean |mu| {a:.8} vs {b:.8}: {:.2e}", rel(a, b));
    assert!(rel(a, b) < 5e-4, "mean |mu| {a} vs {b}");
    let (a, b) = (warm.dynamics.summary.x_p.rms, cold.dynamics.summary.x_p.rms);
    eprintln!("OLOA rms {a:.6e} vs {b:.6e}: {:.2e}", rel(a, b));
    assert!(rel(a, b) < 5e-4, "OLOA rms {a} vs {b}");
    // The coarse grid's friction table is not the fine one's: the start is not a copy.
    assert!(coarse.table != warm.table);
}

#[test]
fn fixed_friction_table_reproduces_the_table_dynamics_run() {
    let problem = small_problem(TextureSpec::Smooth);
    let model = dynamics(&problem);
    let pair = &model.pair;
    let s: Vec<f64> = (0..5)
        .map(|k| pair.s_a + (pair.s_e - pair.s_a) * k as f64 / 4.0)
        .collect();
    // Lubrication sign: F_s has the sign of u1 - u2 (that of s).
    let table = FrictionTable {
        s: s.clone(),
        c_m: vec![200.0, 900.0, 3000.0, 900.0, 150.0],
        f_s: s
            .iter()
            .map(|&x| 300.0 * (x / pair.s_e).clamp(-1.0, 1.0))
            .collect(),
        f_r: vec![200.0; 5],
    };
    let fixed = FixedFriction {
        table: table.clone(),
    };
    let r = simulate_coupled(&model, &fixed, &settings(&problem, 40), &|_| {}).unwrap();
    assert!(r.residual_converged, "{:?}", r.residual_history);
    assert!(r.iterations <= 3, "{:?}", r.residual_history);
    assert!(*r.residual_history.last().unwrap() < 1e-7);
    let dyn_table = FrictionTable {
        s: r.table.s.clone(),
        c_m: r.table.c_m.clone(),
        f_s: r.table.f_s.clone(),
        f_r: r.table.f_r.clone(),
    };
    // The loop's table at its positions is the fixed table (negated forces).
    for (k, &x) in dyn_table.s.iter().enumerate() {
        let (c, fs, fr) = table.eval(x);
        assert!((dyn_table.c_m[k] - c).abs() < 1e-12 * c.max(1.0));
        assert!((dyn_table.f_s[k] + fs).abs() < 1e-12 * fs.abs().max(1.0));
        assert!((dyn_table.f_r[k] + fr).abs() < 1e-12);
    }
    let direct = model
        .with_friction(FrictionModel::Table(dyn_table))
        .unwrap()
        .simulate(&problem.dynamics_settings())
        .unwrap();
    let a = &r.dynamics.summary;
    let b = &direct.summary;
    for (x, y, what) in [
        (a.x_p.rms, b.x_p.rms, "OLOA rms"),
        (a.y_p.rms, b.y_p.rms, "LOA rms"),
        (a.force_total.max, b.force_total.max, "DMF max"),
        (a.force_total.mean, b.force_total.mean, "DMF mean"),
    ] {
        assert!(
            (x - y).abs() <= 1e-7 * y.abs(),
            "{what}: loop {x} direct {y}"
        );
    }
}

/// At the same load and kinematics (half-way between B and the pitch point, static load of
/// one pair) the smooth pair carries no load by asperity contact, and the paper's Cases 1
/// and 2 (L = 20 µm, Rq = 1 µm) carry some (asserted > 1e-3 of the load; measured 0.15 and
/// 0.12 at 256 nodes). Case 3 (semi-ellipses meeting in cusps) carries none either in this
/// model: its rounded crests are flattened and the film stays positive (asserted h_min > 0;
/// measured 0.22–0.39 µm along the path), so the issue's "smooth below every textured
/// case" does not hold for Case 3 here (see the closing note).
#[test]
fn textured_cases_carry_more_asperity_load_than_smooth() {
    let base = small_problem(TextureSpec::Smooth);
    let pair = GearPair::new(base.gear_pair_spec().unwrap()).unwrap();
    let s = 0.5 * pair.s_b;
    let p = pair.point(s, 1000.0);
    let input = PositionInput {
        s,
        force: 500.0 / pair.base_radius[0],
        face_width: pair.spec.face_width,
        radius: p.reduced_radius,
        u1: p.u1,
        u2: p.u2,
    };
    let solve = |spec: TextureSpec| {
        let mut pr = base.clone();
        pr.texture.spec = spec;
        pr.solver.nx = Some(256);
        let m = LineTehl::new(&pr, LineTehlOptions::of(&pr)).unwrap();
        m.solve(&input, None).unwrap().0
    };
    let smooth = solve(TextureSpec::Smooth);
    assert!(smooth.converged);
    assert!(
        smooth.contact_load_ratio < 1e-12,
        "smooth {}",
        smooth.contact_load_ratio
    );
    let case = |name: &str| {
        let spec = Problem::load(format!("problems/{name}"))
            .unwrap()
            .texture
            .spec;
        solve(spec)
    };
    for name in ["paper-case-1.toml", "paper-case-2.toml"] {
        let r = case(name).contact_load_ratio;
        assert!(r > 1e-3 && r <= 1.0, "{name}: {r}");
    }
    let c3 = case("paper-case-3.toml");
    assert!(c3.h_min > 0.0, "Case 3 h_min {}", c3.h_min);
    assert!(c3.contact_load_ratio < 1e-12);
}

/// The paper case itself (Case 2 texture, L = 20 µm, Rq = 1 µm; 8 positions, 192 nodes):
/// the loop converges below 1e-5 within its iteration limit, the residual decreases after the
/// first pass, and the mean friction coefficient lies in the lubricated-steel band.
#[test]
fn textured_paper_case_converges() {
    let problem = small_problem(Problem::paper_case().texture.spec);
    let model = dynamics(&problem);
    let tehl = LineTehl::new(&problem, LineTehlOptions::of(&problem)).unwrap();
    assert!(tehl.textured());
    let r = simulate_coupled(&model, &tehl, &settings(&problem, 8), &|_| {}).unwrap();
    let h = &r.residual_history;
    assert!(r.residual_converged, "{h:?}");
    assert!(*h.last().unwrap() < 1e-5 && h.len() <= 30, "{h:?}");
    for w in h.windows(2).skip(1) {
        assert!(w[1] < w[0], "residual not decreasing: {h:?}");
    }
    let mean: f64 = r.positions.iter().map(|p| p.mu.abs()).sum::<f64>() / r.positions.len() as f64;
    assert!((0.01..=0.12).contains(&mean), "mean friction {mean}");
}

/// The strip model of a texture that is uniform across the face (the paper's Case 2 sine
/// profile, extruded) is the line model: the coupled run with `[solver] model = "strip"`
/// (4 rows) reproduces the line model's converged friction table, mean friction and OLOA to
/// 1e-4 relative (same grid along x, same flank-fixed texture sampling, same thermal
/// coupling). Isothermal to keep it cheap.
#[test]
fn strip_model_of_a_profile_texture_equals_the_line_model() {
    use cimt::coupled::ProblemTehl;
    let mut problem = small_problem(TextureSpec::Sine {
        rq: 1.0e-6,
        wavelength: 20e-6,
    });
    problem.solver.nx = Some(129);
    problem.solver.ny = Some(4);
    problem.solver.isothermal = true;
    let model = dynamics(&problem);
    let options = LineTehlOptions::of(&problem);
    let line = LineTehl::new(&problem, options).unwrap();
    let r_line = simulate_coupled(&model, &line, &settings(&problem, 6), &|_| {}).unwrap();
    problem.solver.model = cimt::problem::Model::Strip;
    let strip = ProblemTehl::new(&problem, options).unwrap();
    assert!(matches!(strip, ProblemTehl::Strip(_)));
    let r_strip = simulate_coupled(&model, &strip, &settings(&problem, 6), &|_| {}).unwrap();
    assert!(r_line.converged && r_strip.converged);
    let mean = |r: &CoupledResult| {
        r.positions.iter().map(|p| p.mu.abs()).sum::<f64>() / r.positions.len() as f64
    };
    let (ml, ms) = (mean(&r_line), mean(&r_strip));
    eprintln!(
        "mean |mu| line {ml:.6} strip {ms:.6}; OLOA rms line {:.4e} strip {:.4e}; passes {} / {}",
        r_line.dynamics.summary.x_p.rms,
        r_strip.dynamics.summary.x_p.rms,
        r_line.iterations,
        r_strip.iterations
    );
    assert!((ms / ml - 1.0).abs() < 1e-4);
    for (a, b) in r_line.positions.iter().zip(&r_strip.positions) {
        assert!(
            (a.f_s - b.f_s).abs() <= 1e-4 * a.f_s.abs().max(1.0),
            "{} vs {}",
            a.f_s,
            b.f_s
        );
        assert!((a.h_central / b.h_central - 1.0).abs() < 1e-4);
    }
    let (ol, os) = (
        r_line.dynamics.summary.x_p.rms,
        r_strip.dynamics.summary.x_p.rms,
    );
    assert!((os / ol - 1.0).abs() < 1e-4, "OLOA {ol} vs {os}");
}

/// A fixed friction table whose solve fails at one position from the second pass on.
struct FailsLater {
    fixed: FixedFriction,
    /// Index of the failing position among the loop's positions (sorted by s).
    fail_near: f64,
}

impl ContactModel for FailsLater {
    type State = usize;

    fn solve(
        &self,
        input: &PositionInput,
        warm: Option<&usize>,
    ) -> cimt::Result<(cimt::coupled::PositionOutput, Option<usize>)> {
        let pass = warm.map_or(1, |p| p + 1);
        let (mut out, _) = self.fixed.solve(input, None)?;
        if pass >= 2 && (input.s - self.fail_near).abs() < 1e-12 {
            out.converged = false;
            out.note = "made to fail".into();
        }
        Ok((out, Some(pass)))
    }

    fn bulk_temperature(&self) -> f64 {
        0.0
    }
}

/// A position whose solve fails in the last pass is reported, and the run is not converged,
/// although the previous pass's result stands in for it in the friction table.
#[test]
fn a_position_failing_in_the_last_pass_makes_the_run_unconverged() {
    let problem = small_problem(TextureSpec::Smooth);
    let model = dynamics(&problem);
    let pair = &model.pair;
    let table = FrictionTable {
        s: vec![pair.s_a, 0.0, pair.s_e],
        c_m: vec![200.0, 900.0, 150.0],
        f_s: vec![-300.0, 0.0, 300.0],
        f_r: vec![200.0; 3],
    };
    let fixed = FixedFriction { table };
    // The loop's positions: midpoints of equal segments of A-E.
    let n = 12;
    let s3 = pair.s_a + (pair.s_e - pair.s_a) * 3.5 / n as f64;
    let r0 = simulate_coupled(&model, &fixed, &settings(&problem, n), &|_| {}).unwrap();
    assert!(r0.converged && r0.kept_previous_at.is_empty());
    assert!(
        r0.positions.iter().any(|p| (p.s - s3).abs() < 1e-12),
        "position {s3} is one of the loop's"
    );
    let failing = FailsLater {
        fixed,
        fail_near: s3,
    };
    let r = simulate_coupled(&model, &failing, &settings(&problem, n), &|_| {}).unwrap();
    assert!(r.residual_converged, "{:?}", r.residual_history);
    assert!(r.iterations >= 2);
    assert_eq!(r.kept_previous_at.len(), 1, "{:?}", r.kept_previous_at);
    assert!((r.kept_previous_at[0] - s3).abs() < 1e-12);
    assert!(
        !r.converged,
        "a failed last-pass solve must not be reported as converged"
    );
}

/// A fixed friction table whose solve gives no result (NaN figures, as a moving window whose
/// steady start failed) at one position in every pass.
struct NoResultAt {
    fixed: FixedFriction,
    at: f64,
}

impl ContactModel for NoResultAt {
    type State = ();

    fn solve(
        &self,
        input: &PositionInput,
        _warm: Option<&()>,
    ) -> cimt::Result<(cimt::coupled::PositionOutput, Option<()>)> {
        let (mut out, _) = self.fixed.solve(input, None)?;
        if (input.s - self.at).abs() < 1e-12 {
            out.converged = false;
            (out.c_m, out.f_s, out.f_r, out.mu) = (f64::NAN, f64::NAN, f64::NAN, f64::NAN);
            out.note = "made to give no result".into();
        }
        Ok((out, None))
    }

    fn bulk_temperature(&self) -> f64 {
        0.0
    }
}

/// A position that gives no result in any pass does not stop the loop with a friction-table
/// error (it did, naming a command-line flag the user never gave): its table entries are
/// interpolated from its neighbours, it is listed in `interpolated_at` and `unconverged_at`,
/// and the run is not converged. Where the fixed table is linear across the neighbours the
/// interpolation is its value, so the run's table there equals the healthy run's to 1e-12.
#[test]
fn a_position_without_a_result_is_interpolated_and_makes_the_run_unconverged() {
    let problem = small_problem(TextureSpec::Smooth);
    let model = dynamics(&problem);
    let pair = &model.pair;
    // Linear in s over the whole path: the neighbours' interpolation is exact.
    let table = FrictionTable {
        s: vec![pair.s_a, pair.s_e],
        c_m: vec![200.0, 400.0],
        f_s: vec![-300.0, 300.0],
        f_r: vec![200.0, 100.0],
    };
    let fixed = FixedFriction { table };
    let n = 12;
    let s3 = pair.s_a + (pair.s_e - pair.s_a) * 3.5 / n as f64;
    let r0 = simulate_coupled(&model, &fixed, &settings(&problem, n), &|_| {}).unwrap();
    assert!(r0.converged && r0.interpolated_at.is_empty());
    let broken = NoResultAt { fixed, at: s3 };
    let r = simulate_coupled(&model, &broken, &settings(&problem, n), &|_| {}).unwrap();
    assert_eq!(r.interpolated_at.len(), 1, "{:?}", r.interpolated_at);
    assert!((r.interpolated_at[0] - s3).abs() < 1e-12);
    assert!(r.unconverged_at.iter().any(|s| (s - s3).abs() < 1e-12));
    assert!(!r.converged, "a position without a result is not converged");
    let k = r
        .table
        .s
        .iter()
        .position(|s| (s - s3).abs() < 1e-12)
        .unwrap();
    for (a, b, name) in [
        (&r.table.c_m, &r0.table.c_m, "C_m"),
        (&r.table.f_s, &r0.table.f_s, "F_s"),
        (&r.table.f_r, &r0.table.f_r, "F_r"),
    ] {
        assert!(
            (a[k] - b[k]).abs() <= 1e-12 * b[k].abs().max(1.0),
            "{name} at the interpolated position: {} against {}",
            a[k],
            b[k]
        );
    }
}

/// A stochastic texture drawn for the line model is the same surface whatever the solver
/// grid: the fractal and self-affine flanks (no period) are drawn on a flank grid of their
/// own (`flank_spacing`), so the composite the contact sees and the flank surfaces the
/// optimizer exports agree on 256 and 512 nodes to rounding (1e-12 Rq), and a refined solve
/// scores the same realization. Drawn on a grid that followed the solver's, they differed by
/// the order of Rq.
#[test]
fn stochastic_flanks_do_not_change_with_the_solver_grid() {
    let rq = 1e-6;
    let specs = [
        TextureSpec::FractalWm {
            rq,
            fractal_dimension: 2.4,
            gamma: None,
            ridges: None,
            wavelength: Some(100e-6),
        },
        TextureSpec::SelfAffine {
            rq,
            hurst: 0.8,
            rolloff_wavelength: None,
            long_cutoff: Some(200e-6),
            short_cutoff: Some(10e-6),
        },
        TextureSpec::Random {
            rq,
            wavelength: 30e-6,
        },
    ];
    let x: Vec<f64> = (0..401).map(|i| -0.6e-3 + 3e-6 * i as f64).collect();
    for spec in specs {
        let name = spec.name();
        let draw = |nodes: usize| {
            let mut p = small_problem(spec.clone());
            p.solver.nx = Some(nodes);
            let m = LineTehl::new(&p, LineTehlOptions::of(&p)).unwrap();
            (m.composite_texture(&x), m.flank_surfaces().unwrap())
        };
        let (coarse, coarse_flanks) = draw(256);
        let (fine, fine_flanks) = draw(512);
        let rms = (coarse.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
        assert!(
            rms > 0.3 * rq,
            "{name}: composite RMS {rms:e} (two flanks of Rq {rq:e})"
        );
        let worst = coarse
            .iter()
            .zip(&fine)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= 1e-12 * rq,
            "{name}: composites differ by {worst:e} m"
        );
        assert_eq!(coarse_flanks.len(), 2, "{name}");
        for (a, b) in coarse_flanks.iter().zip(&fine_flanks) {
            assert_eq!((a.flank, a.seed), (b.flank, b.seed), "{name}");
            assert_eq!(a.surface.heights.len(), b.surface.heights.len(), "{name}");
            let worst = a
                .surface
                .heights
                .iter()
                .zip(&b.surface.heights)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max);
            assert!(worst <= 1e-12 * rq, "{name} {}: {worst:e} m", a.flank);
        }
    }
}

/// A stationary thermal textured position started from the converged solve of the same
/// position on half the nodes (`ContactModel::seed` / `solve_seeded`: its rise starts the
/// thermal coupling, its pressure the steady solve, in place of the cold start's coarser
/// levels and amplitude ramp) reaches the cold start's fixed point: the paper case's texture
/// at B on 1,024 nodes seeded from 512 gives the friction, the central film and `C_m` of the
/// cold solve to 1e-4 relative and the flash temperature to the coupling's 0.05 K.
#[test]
fn a_seeded_stationary_thermal_position_reaches_the_cold_fixed_point() {
    let problem = Problem::paper_case();
    let pair = GearPair::new(problem.gear_pair_spec().unwrap()).unwrap();
    let input = cimt::run::static_position(&problem, pair.s_b)
        .unwrap()
        .input;
    let model = |nodes: usize| {
        LineTehl::new(
            &problem,
            LineTehlOptions {
                nodes,
                ..LineTehlOptions::of(&problem)
            },
        )
        .unwrap()
    };
    let (fine, coarse) = (model(1024), model(512));
    let (c_out, c_state) = coarse.solve(&input, None).unwrap();
    assert!(c_out.converged, "{}", c_out.note);
    let seed = coarse.seed(&c_state.unwrap()).expect("a thermal seed");
    assert!(seed.line.is_some() && seed.x.len() == 512);
    let (cold, _) = fine.solve(&input, None).unwrap();
    let (seeded, state) = fine.solve_seeded(&input, &seed).unwrap();
    assert!(cold.converged && seeded.converged && state.is_some());
    eprintln!(
        "thermal iterations cold {} seeded {}; mu {:.8} vs {:.8}; flash {:.4} vs {:.4} K",
        cold.thermal_iterations,
        seeded.thermal_iterations,
        cold.mu,
        seeded.mu,
        cold.flash_temperature_max,
        seeded.flash_temperature_max
    );
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    for (name, a, b) in [
        ("friction", seeded.friction, cold.friction),
        ("h_central", seeded.h_central, cold.h_central),
        ("C_m", seeded.c_m, cold.c_m),
    ] {
        assert!(rel(a, b) < 1e-4, "{name}: seeded {a:e} vs cold {b:e}");
    }
    let d = (seeded.flash_temperature_max - cold.flash_temperature_max).abs();
    assert!(d < 0.05, "flash temperature differs by {d} K");
}
