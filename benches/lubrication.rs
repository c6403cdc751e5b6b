//! Smooth line-contact EHL solve at p_H ≈ 1 GPa: the dense Newton (dense deformation, dense
//! LU every step, the reference) against the fast Newton–Krylov path (DC-FFT deformation,
//! GMRES preconditioned by a banded LU), cold (grid sequencing) and warm (from a neighbour).

use std::hint::black_box;

use cimt::lubrication::line::{
    self, LineContact, LineProblem, LineSolution, LineSolverSettings, NewtonLinearSolver, Rheology,
};
use cimt::lubrication::{DenseLineDeformation, FftLineDeformation, Lubricant};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn heavy_contact() -> LineContact {
    // Paper oil and pitch-point geometry, load raised to p_H ≈ 0.995 GPa (M ≈ 9.6, L ≈ 22).
    LineContact {
        load_per_length: 3.1e5,
        radius: 11.4e-3,
        e_reduced: 229e9,
        u1: 2.18,
        u2: 2.18,
        lubricant: Lubricant::default(),
        temperature: 313.15,
    }
}

fn report(label: &str, n: usize, sol: &LineSolution) {
    println!(
        "{label} n {n}: p_max {:.6e} Pa, h_c {:.6e} m, Newton iterations {} (all levels), \
         GMRES iterations {}, dense LU steps {}, deformation evaluations {}",
        sol.peak_pressure,
        sol.central_film,
        sol.iterations,
        sol.linear_iterations,
        sol.dense_steps,
        sol.deformation_evaluations
    );
}

/// Dense deformation, dense LU (the solver before the Newton–Krylov path).
fn solve_dense_lu(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    warm: Option<&LineSolution>,
) -> LineSolution {
    let mut d = DenseLineDeformation::hertzian(settings.nodes, settings.dx());
    line::solve(problem, settings, &mut d, warm).unwrap()
}

/// DC-FFT deformation, the default linear solver (GMRES from 128 nodes).
fn solve_fast(
    problem: &LineProblem,
    settings: &LineSolverSettings,
    warm: Option<&LineSolution>,
) -> LineSolution {
    let mut d = FftLineDeformation::hertzian(settings.nodes, settings.dx()).unwrap();
    line::solve(problem, settings, &mut d, warm).unwrap()
}

type Solver = fn(&LineProblem, &LineSolverSettings, Option<&LineSolution>) -> LineSolution;

fn bench_group(c: &mut Criterion, name: &str, linear_solver: NewtonLinearSolver, solver: Solver) {
    let problem = LineProblem::smooth(heavy_contact());
    let mut group = c.benchmark_group(name);
    group.sample_size(10);
    for &n in &[256usize, 512, 1024] {
        let settings = LineSolverSettings {
            nodes: n,
            rheology: Rheology::Newtonian,
            linear_solver,
            ..Default::default()
        };
        let sol = solver(&problem, &settings, None);
        assert!(sol.converged());
        report(&format!("{name} cold"), n, &sol);
        group.bench_with_input(BenchmarkId::new("cold", n), &n, |b, _| {
            b.iter(|| black_box(solver(&problem, &settings, None)))
        });
        // Warm start from a solution at 2 % lower load (neighbouring mesh position).
        let mut near = heavy_contact();
        near.load_per_length *= 0.98;
        let warm = solver(&LineProblem::smooth(near), &settings, None);
        let sol = solver(&problem, &settings, Some(&warm));
        assert!(sol.converged());
        report(&format!("{name} warm"), n, &sol);
        group.bench_with_input(BenchmarkId::new("warm", n), &n, |b, _| {
            b.iter(|| black_box(solver(&problem, &settings, Some(&warm))))
        });
    }
    group.finish();
}

fn bench_line(c: &mut Criterion) {
    bench_group(
        c,
        "line_ehl_newton_dense",
        NewtonLinearSolver::DenseLu,
        solve_dense_lu,
    );
    bench_group(
        c,
        "line_ehl_newton_krylov",
        NewtonLinearSolver::Auto,
        solve_fast,
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench_line
}
criterion_main!(benches);
