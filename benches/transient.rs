//! One time step of the moving-texture window, implicit Euler and characteristic (paper
//! contact, SRR 0.2, 50 nm sine of L ≈ 100 µm on flank 1), DC-FFT deformation, warm-started
//! from the previous step.

use std::f64::consts::PI;
use std::hint::black_box;

use cimt::lubrication::line::{
    self, CouetteScheme, LineContact, LineProblem, LineSolverSettings, Squeeze, TimeScheme,
};
use cimt::lubrication::transient::{MovingTexture, WindowSettings, composite_gap, solve_window};
use cimt::lubrication::{FftLineDeformation, Lubricant};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn bench_step(c: &mut Criterion) {
    let ue = 2.18;
    let contact = LineContact {
        load_per_length: 1.95e5,
        radius: 11.4e-3,
        e_reduced: 229e9,
        u1: ue * 1.1,
        u2: ue * 0.9,
        lubricant: Lubricant::default(),
        temperature: 313.15,
    };
    let b = contact.hertz().unwrap().half_width;
    let mut group = c.benchmark_group("transient_step_fft");
    group.sample_size(10);
    for &n in &[256usize, 1024, 2048] {
        let settings = LineSolverSettings {
            nodes: n,
            couette: CouetteScheme::FirstOrder,
            ..Default::default()
        };
        let dx = settings.dx() * b;
        let cells = (100e-6 / dx).round() as usize;
        let tex = vec![MovingTexture {
            profile: (0..cells)
                .map(|j| 50e-9 * 2f64.sqrt() * (2.0 * PI * j as f64 / cells as f64).sin())
                .collect(),
            spacing: dx,
            speed: contact.u1,
        }];
        let mut def = FftLineDeformation::hertzian(n, settings.dx()).unwrap();
        let dt = dx / ue;
        let w = WindowSettings {
            duration: Some(3.0 * dt),
            ..Default::default()
        };
        let r = solve_window(&contact, &settings, &tex, &w, &mut def).unwrap();
        assert!(r.converged_all);
        let x: Vec<f64> = (0..n)
            .map(|i| (settings.x_start + i as f64 * settings.dx()) * b)
            .collect();
        for scheme in [TimeScheme::ImplicitEuler, TimeScheme::Characteristic] {
            let problem = LineProblem {
                texture: composite_gap(&tex, &x, 4.0 * dt),
                squeeze: Some(Squeeze {
                    scheme,
                    ..Squeeze::implicit_euler(dt, r.last.mass_per_area.clone())
                }),
                ..LineProblem::smooth(contact.clone())
            };
            let step = line::solve(&problem, &settings, &mut def, Some(&r.last)).unwrap();
            println!(
                "n {n} {}: step iterations {}, converged {}",
                scheme.name(),
                step.iterations,
                step.converged()
            );
            let id = BenchmarkId::new(format!("step_{}", scheme.name()), n);
            group.bench_with_input(id, &n, |bch, _| {
                bch.iter(|| {
                    black_box(line::solve(&problem, &settings, &mut def, Some(&r.last)).unwrap())
                })
            });
        }
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // criterion's plots need system fonts, which this project does not require
    config = Criterion::default().without_plots();
    targets = bench_step
}
criterion_main!(benches);
