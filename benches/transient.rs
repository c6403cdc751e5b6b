//! One time step of the moving-texture window, implicit Euler and characteristic (paper
//! contact, SRR 0.2, 50 nm sine of L ≈ 100 µm on flank 1, 256 to 8,192 nodes, and of 800 µm
//! on 2,048 nodes), DC-FFT deformation, warm-started from the previous step and solved as the
//! window solves its steps (to its step residual, with the contact constraint); and a whole window in the mixed regime (two sliding sines that
//! touch) with its warm-up on the window's grid or mostly on coarser grids.

use std::f64::consts::PI;
use std::hint::black_box;

use cimt::lubrication::line::{
    self, CouetteScheme, LineContact, LineProblem, LineSolverSettings, Squeeze, TimeScheme,
};
use cimt::lubrication::transient::{
    COARSE_WARMUP_REWARM, CoarseWarmup, MovingTexture, WindowSettings, composite_gap, solve_window,
};
use cimt::lubrication::{FftLineDeformation, Lubricant};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

/// The paper contact at the pitch point's load, entrainment 2.18 m/s, slide-to-roll 0.2.
fn sliding_contact() -> LineContact {
    let ue = 2.18;
    LineContact {
        load_per_length: 1.95e5,
        radius: 11.4e-3,
        e_reduced: 229e9,
        u1: ue * 1.1,
        u2: ue * 0.9,
        lubricant: Lubricant::default(),
        temperature: 313.15,
    }
}

fn bench_step(c: &mut Criterion) {
    let ue = 2.18;
    let contact = sliding_contact();
    let b = contact.hertz().unwrap().half_width;
    let mut group = c.benchmark_group("transient_step_fft");
    group.sample_size(10);
    // (nodes, wavelength m): the step against N at L = 100 µm, and a long wave at 2,048 nodes
    // (the 800 µm, 5 Hertz half-widths: the step should not depend on it).
    for &(n, wavelength) in &[
        (256usize, 100e-6),
        (1024, 100e-6),
        (2048, 100e-6),
        (4096, 100e-6),
        (8192, 100e-6),
        (2048, 800e-6),
    ] {
        let settings = LineSolverSettings {
            nodes: n,
            couette: CouetteScheme::FirstOrder,
            ..Default::default()
        };
        let dx = settings.dx() * b;
        let cells = (wavelength / dx).round() as usize;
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
            // The step as the window solves it: to the window's step residual, with the
            // contact constraint.
            let settings = LineSolverSettings {
                residual_tolerance: w.step_residual,
                contact_constraint: w.contact_constraint,
                ..settings.clone()
            };
            let step = line::solve(&problem, &settings, &mut def, Some(&r.last)).unwrap();
            println!(
                "n {n} L {:.0} um {}: step iterations {}, converged {}",
                wavelength * 1e6,
                scheme.name(),
                step.iterations,
                step.converged()
            );
            let id = BenchmarkId::new(
                format!("step_{}_L{:.0}um", scheme.name(), wavelength * 1e6),
                n,
            );
            group.bench_with_input(id, &n, |bch, _| {
                bch.iter(|| {
                    black_box(line::solve(&problem, &settings, &mut def, Some(&r.last)).unwrap())
                })
            });
        }
    }
    group.finish();
}

/// A whole window on 1,024 nodes (Ree–Eyring, limited Couette term): both flanks carry a
/// sine of Rq 0.8 µm and 40 cells a period, which touch as they slide (0.5 % asperity load
/// share in the window mean); warm-up one domain transit at the slower speed, window four
/// periods. The warm-up on the window's grid (`full`) or its first three quarters on 512
/// and 256 nodes (`coarse`, [`CoarseWarmup`]). Measured (2 cores, 2026-12-24): 3.70 s
/// against 1.95 s, mean mu 0.178321 against 0.178337.
fn bench_window_warmup(c: &mut Criterion) {
    let contact = sliding_contact();
    let b = contact.hertz().unwrap().half_width;
    let settings = LineSolverSettings {
        nodes: 1024,
        ..Default::default()
    };
    let dx = settings.dx() * b;
    let cells = 40;
    let sine = |speed: f64| MovingTexture::sine(0.8e-6 * 2f64.sqrt(), cells, dx, speed);
    let textures = [sine(contact.u1), sine(contact.u2)];
    let warmup = (settings.x_end - settings.x_start) * b / contact.u2;
    let mut group = c.benchmark_group("transient_window_mixed_1024");
    group.sample_size(10);
    for (label, coarse_warmup) in [
        ("full", None),
        (
            "coarse",
            Some(CoarseWarmup {
                rewarm: COARSE_WARMUP_REWARM * warmup,
                shortest_feature: cells as f64 * dx,
            }),
        ),
    ] {
        let w = WindowSettings {
            warmup,
            duration: Some(4.0 * textures[0].period() / contact.u1),
            coarse_warmup,
            ..Default::default()
        };
        let mut def = FftLineDeformation::hertzian(settings.nodes, settings.dx()).unwrap();
        let r = solve_window(&contact, &settings, &textures, &w, &mut def).unwrap();
        println!(
            "{label}: {} + {} coarse warm-up steps, mean mu {:.6}, load share {:.4}, converged {}",
            r.warmup_steps,
            r.coarse_warmup_steps,
            r.mu.mean,
            r.contact_load_ratio.mean,
            r.converged_all
        );
        group.bench_function(label, |bch| {
            bch.iter(|| {
                black_box(solve_window(&contact, &settings, &textures, &w, &mut def).unwrap())
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // criterion's plots need system fonts, which this project does not require
    config = Criterion::default().without_plots();
    targets = bench_step, bench_window_warmup
}
criterion_main!(benches);
