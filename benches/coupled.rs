//! Benchmarks of the coupled gear–TEHL simulation: the whole Fig. 3 loop on the paper case
//! (Case 2 texture and smooth) at the shipped settings (24 positions, the default grid that
//! follows the texture, 4000 RK4 steps per mesh period; no error estimate), the main job
//! (`cimt simulate problems/paper-case.toml`: the same with its error estimate, whose run on
//! half the nodes goes first and starts the run on the default grid), and one
//! position's thermal mixed EHL solve (cold and warm). `docs/performance.md` and the closing
//! notes report these with the machine's core count. The `resolution` group times
//! one textured thermal line position at B (`cimt ehl problems/paper-case.toml --at B --model
//! line --nx N`, without the error estimate) from 256 to 8,192 nodes: the cost of the
//! resolved grid (docs/model.md §7, the scalable exact-step fallback), and the strip model's
//! dimpled thermal position at B from 128 x 16 to 512 x 64 nodes and on its default grid.
use cimt::coupled::{ContactModel, LineTehl, LineTehlOptions, PositionInput, simulate_problem};
use cimt::gear::GearPair;
use cimt::problem::Problem;
use cimt::run::ehl::{EhlOptions, run_ehl};
use cimt::run::{SimulateOptions, run_simulate};
use cimt::texture::TextureSpec;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("coupled");
    g.sample_size(10);
    let textured = Problem::paper_case();
    let mut smooth = textured.clone();
    smooth.texture.spec = TextureSpec::Smooth;
    for (name, problem) in [
        ("paper_case_case2", &textured),
        ("paper_case_smooth", &smooth),
    ] {
        g.bench_function(format!("simulate_{name}_24_positions_default_grid"), |b| {
            b.iter(|| {
                let r = simulate_problem(
                    black_box(problem),
                    LineTehlOptions::of(problem),
                    None,
                    &|_| {},
                )
                .unwrap();
                assert!(r.residual_converged);
                r
            })
        });
    }
    // The main job as README runs it: `cimt simulate problems/paper-case.toml`, its error
    // estimate's run on half the nodes first and the run on the default grid from its end.
    g.bench_function("main_job_paper_case_case2_with_error_estimate", |b| {
        b.iter(|| {
            let run =
                run_simulate(black_box(&textured), &SimulateOptions::default(), &|_| {}).unwrap();
            assert!(run.summary.converged);
            run.summary.mean_friction
        })
    });
    // One position half-way between B and the pitch point, static single-pair load.
    let pair = GearPair::new(textured.gear_pair_spec().unwrap()).unwrap();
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
    let model = LineTehl::new(&textured, LineTehlOptions::of(&textured)).unwrap();
    let (_, state) = model.solve(&input, None).unwrap();
    g.bench_function("position_thermal_case2_cold", |b| {
        b.iter(|| model.solve(black_box(&input), None).unwrap())
    });
    let near = PositionInput {
        force: input.force * 1.001,
        ..input
    };
    g.bench_function("position_thermal_case2_warm_0.1pct_load_change", |b| {
        b.iter(|| model.solve(black_box(&near), state.as_ref()).unwrap())
    });
    g.finish();
}

fn resolution(c: &mut Criterion) {
    let mut g = c.benchmark_group("resolution");
    g.sample_size(10);
    let problem = Problem::paper_case();
    for n in [256usize, 512, 1024, 2048, 4096, 8192] {
        let options = EhlOptions {
            at: Some("B".into()),
            model: Some("line".into()),
            nx: Some(n),
            error_estimate: false,
            ..EhlOptions::new()
        };
        g.bench_function(format!("ehl_line_textured_thermal_B_{n}_nodes"), |b| {
            b.iter(|| {
                let run = run_ehl(black_box(&problem), &options).unwrap();
                assert!(run.failure.is_none());
                run
            })
        });
    }
    // The strip model's resolved dimple position at B (`cimt ehl problems/paper-dimples-strip.toml
    // --at B --nx N --ny N/8`, thermal, mass-conserving cavitation, cold: grid-sequenced thermal
    // start, docs/model.md §9), the search fidelity of two-dimensional patterns.
    let dimples = Problem::load("problems/paper-dimples-strip.toml").unwrap();
    for n in [128usize, 256, 512] {
        let options = EhlOptions {
            at: Some("B".into()),
            nx: Some(n),
            ny: Some(n / 8),
            error_estimate: false,
            ..EhlOptions::new()
        };
        g.bench_function(format!("ehl_strip_dimples_thermal_B_{n}x{}", n / 8), |b| {
            b.iter(|| {
                let run = run_ehl(black_box(&dimples), &options).unwrap();
                assert!(run.failure.is_none());
                run
            })
        });
    }
    // The same position on the strip's default grid, which follows the dimples (288 x 32 for
    // the shipped 40 µm dimples, docs/model.md §11): what `cimt ehl` and `cimt simulate` solve
    // when the file states no grid.
    let mut rule = dimples.clone();
    rule.solver.nx = None;
    rule.solver.ny = None;
    let grid = rule.strip_grid(true);
    let options = EhlOptions {
        at: Some("B".into()),
        error_estimate: false,
        ..EhlOptions::new()
    };
    g.bench_function(
        format!("ehl_strip_dimples_thermal_B_rule_{}x{}", grid.nx, grid.ny),
        |b| {
            b.iter(|| {
                let run = run_ehl(black_box(&rule), &options).unwrap();
                assert!(run.failure.is_none());
                run
            })
        },
    );
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench, resolution
}
criterion_main!(benches);
