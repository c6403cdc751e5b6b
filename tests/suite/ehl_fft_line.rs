//! The line EHL solver with the contact engine's DC-FFT operator equals the dense one.

use cimt::lubrication::Lubricant;
use cimt::lubrication::line::{self, LineContact, LineProblem, LineSolverSettings, Rheology};

/// The paper case at the pitch point (docs/model.md §17), with some sliding.
fn paper_case() -> LineContact {
    LineContact {
        load_per_length: 1.95e5,
        radius: 11.4e-3,
        e_reduced: 229e9,
        u1: 2.4,
        u2: 1.96,
        lubricant: Lubricant::default(),
        temperature: 313.15,
    }
}

#[test]
fn fft_backed_solution_equals_dense() {
    for (nodes, rheology) in [(256, Rheology::Newtonian), (201, Rheology::ReeEyring)] {
        let settings = LineSolverSettings {
            nodes,
            rheology,
            ..Default::default()
        };
        let problem = LineProblem::smooth(paper_case());
        let dense = line::solve_dense(&problem, &settings).unwrap();
        let fft = line::solve_fft(&problem, &settings).unwrap();
        assert!(dense.converged() && fft.converged());
        let e_c = (fft.central_film / dense.central_film - 1.0).abs();
        let e_m = (fft.min_film / dense.min_film - 1.0).abs();
        let e_mu = (fft.friction_coefficient / dense.friction_coefficient - 1.0).abs();
        eprintln!(
            "n = {nodes}: h_c {:.6e} (rel diff {e_c:.2e}), h_min rel diff {e_m:.2e}, mu rel diff {e_mu:.2e}",
            dense.central_film
        );
        assert!(e_c < 1e-8, "h_c: {e_c}");
        assert!(e_m < 1e-8, "h_min: {e_m}");
        assert!(e_mu < 1e-8, "mu: {e_mu}");
    }
}
