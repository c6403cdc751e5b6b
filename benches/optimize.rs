//! Optimizer overhead per step, without the simulation: the quadratic fit and the clarabel
//! trust-region SOCP in 4 variables, a 64 x 4 maximin Latin hypercube (32 candidates), and a
//! whole constrained analytic optimization (the overhead the simulation adds its cost to).
//! Run with `cargo bench --profile dev --bench optimize`.

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use cimt::optimize::score::Scoring;
use cimt::optimize::surrogate::{StepConstraints, fit_quadratic, trust_region_step};
use cimt::optimize::{Plan, doe, optimize};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let d = 4;
    let pts = doe::latin_hypercube_maximin(30, d, 4, 1);
    let vals: Vec<f64> = pts
        .iter()
        .map(|p| {
            p.iter()
                .enumerate()
                .map(|(i, x)| (x - 0.2 * i as f64).powi(2) * (1.0 + i as f64))
                .sum::<f64>()
                + p[0] * p[1]
        })
        .collect();
    let center = vec![0.5; d];
    c.bench_function("surrogate_fit_d4_30pts", |b| {
        b.iter(|| fit_quadratic(black_box(&pts), black_box(&vals), &center).unwrap())
    });
    let model = fit_quadratic(&pts, &vals, &center).unwrap();
    let cons = StepConstraints {
        a: vec![vec![1.0, 1.0, 0.0, 0.0], vec![0.0, -1.0, 1.0, 0.5]],
        b: vec![1.2, 0.3],
    };
    c.bench_function("surrogate_socp_step_d4", |b| {
        b.iter(|| {
            trust_region_step(black_box(&model), 0.2, &cons)
                .unwrap()
                .unwrap()
        })
    });
    c.bench_function("lhs_maximin_64x4_32cand", |b| {
        b.iter(|| doe::latin_hypercube_maximin(64, 4, 32, black_box(7)))
    });
    let plan = Plan::from_toml_str(
        include_str!("../problems/plans/analytic-constrained.toml"),
        Path::new("."),
    )
    .unwrap();
    let scoring = Scoring::from_plan(&plan);
    let eval = plan.analytic_evaluator().unwrap();
    c.bench_function("optimize_analytic_constrained", |b| {
        b.iter(|| optimize(&scoring, &plan.optimizer, &eval, &mut |_| {}).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots().sample_size(10).measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(500));
    targets = bench
}
criterion_main!(benches);
