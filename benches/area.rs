//! The area (x, y) EHL solver: a smooth point contact (the Mourier 2006 ball on disc,
//! p_H = 383 MPa; and the same ball at 1 GPa) at three grid sizes, and the strip model of the
//! paper's pitch-point contact with a dimple texture at three sizes up to 512 x 64; cold steady
//! solves (grid sequencing from the Hertz start). Prints the work per solve once per size.
//!
//! `cargo bench --profile dev --bench area`

use std::hint::black_box;

use cimt::lubrication::area::{
    AreaContact, AreaProblem, AreaSolution, AreaSolver, AreaSolverSettings,
};
use cimt::lubrication::line::{CouetteScheme, LineContact, Rheology};
use cimt::lubrication::{Lubricant, mourier2006};
use cimt::texture::{DimpleProfile, Layout, TextureSpec};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn report(label: &str, sol: &AreaSolution, seconds: f64) {
    println!(
        "{label}: {:?} in {seconds:.3} s, Newton {} (+{} on coarser grids), GMRES products {}, \
         preconditioner builds {} ({:?} at the end), deformation evaluations {}, h_c {:.4e} m, \
         p_max {:.4e} Pa",
        sol.status,
        sol.iterations,
        sol.coarse_iterations,
        sol.krylov_iterations,
        sol.factorizations,
        sol.preconditioner,
        sol.deformation_evaluations,
        sol.central_film,
        sol.peak_pressure
    );
}

fn point_settings(n: usize) -> AreaSolverSettings {
    AreaSolverSettings {
        nx: n,
        ny: n,
        x_start: -3.0,
        x_end: 2.0,
        y_half: 3.0,
        rheology: Rheology::Newtonian,
        ..Default::default()
    }
}

fn bench_point(c: &mut Criterion) {
    let mut group = c.benchmark_group("area_point_smooth_cold");
    group.sample_size(10);
    for (label, load) in [("383MPa", 15.0), ("1GPa", 15.0 * (1.0f64 / 0.383).powi(3))] {
        let contact = AreaContact {
            load,
            ..mourier2006::contact(0.09, 0.0)
        };
        for n in [65usize, 129, 257] {
            let s = point_settings(n);
            let problem = AreaProblem::smooth(contact.clone());
            let t = std::time::Instant::now();
            let mut solver = AreaSolver::new(&contact, &s).unwrap();
            let sol = solver.solve(&problem, None).unwrap();
            report(
                &format!("point {label} {n}x{n}"),
                &sol,
                t.elapsed().as_secs_f64(),
            );
            group.bench_with_input(BenchmarkId::new(label, n), &n, |b, _| {
                b.iter(|| {
                    let mut solver = AreaSolver::new(&contact, &s).unwrap();
                    black_box(solver.solve(&problem, None).unwrap())
                })
            });
        }
    }
    group.finish();
}

fn bench_strip(c: &mut Criterion) {
    // The paper's pitch-point contact (w' = 1.95e5 N/m, R = 11.4 mm) with 40 µm dimples at
    // 20 % density, 1 µm deep, on one flank; the strip is 2 lattice periods wide.
    let line = LineContact {
        load_per_length: 1.95e5,
        radius: 11.4e-3,
        e_reduced: 229e9,
        u1: 2.3,
        u2: 2.06,
        lubricant: Lubricant::default(),
        temperature: 313.15,
    };
    let spec = TextureSpec::Dimples {
        diameter: 40e-6,
        depth: 1.0e-6,
        density: 0.2,
        layout: Layout::Square,
        profile: DimpleProfile::default(),
        rq: None,
    };
    let period = cimt::coupled::strip_period(&spec).unwrap();
    let width = 2.0 * period;
    let contact = AreaContact::strip(&line, width);
    let mut group = c.benchmark_group("area_strip_dimples_cold");
    group.sample_size(10);
    for (nx, ny) in [(128usize, 16usize), (256, 32), (512, 64)] {
        let s = AreaSolverSettings {
            nx,
            ny,
            x_start: -4.0,
            x_end: 2.0,
            rheology: Rheology::ReeEyring,
            couette: CouetteScheme::FirstOrder,
            ..Default::default()
        };
        let mut solver = AreaSolver::new(&contact, &s).unwrap();
        let (x, y) = (solver.x(), solver.y());
        let map = spec
            .generate(x.len(), y.len(), x[1] - x[0], width / ny as f64, 1)
            .unwrap();
        let texture: Vec<f64> = map.heights.iter().map(|z| -z).collect();
        let problem = AreaProblem {
            texture,
            ..AreaProblem::smooth(contact.clone())
        };
        let t = std::time::Instant::now();
        let sol = solver.solve(&problem, None).unwrap();
        report(&format!("strip {nx}x{ny}"), &sol, t.elapsed().as_secs_f64());
        group.bench_with_input(
            BenchmarkId::new("dimples", format!("{nx}x{ny}")),
            &nx,
            |b, _| {
                b.iter(|| {
                    let mut solver = AreaSolver::new(&contact, &s).unwrap();
                    black_box(solver.solve(&problem, None).unwrap())
                })
            },
        );
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .without_plots()
        .warm_up_time(std::time::Duration::from_millis(500));
    targets = bench_point, bench_strip
}
criterion_main!(benches);
