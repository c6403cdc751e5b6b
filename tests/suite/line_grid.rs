//! The default line grid follows the texture: checked against an independent computation of
//! the largest static Hertz half-width (the run layer's own static positions and the Hertz
//! formula of the line contact), and against its bounds.

use cimt::gear::GearPair;
use cimt::problem::{
    Model, NODE_QUANTUM, NODES_PER_FEATURE, Problem, SMOOTH_NODES, shortest_feature,
};
use cimt::run::position::static_position;
use cimt::texture::TextureSpec;

/// Largest Hertz half-width over the static positions of the path, by the run layer's static
/// load rule and the line contact's own Hertz solution, on a finer sampling than the rule's.
fn b_max_reference(problem: &Problem) -> f64 {
    let pair = GearPair::new(problem.gear_pair_spec().unwrap()).unwrap();
    let e = problem.reduced_modulus().unwrap();
    let mut best: f64 = 0.0;
    for k in 0..=640 {
        let s = pair.s_a + (pair.s_e - pair.s_a) * k as f64 / 640.0;
        let p = static_position(problem, s).unwrap().input;
        let w = p.force / p.face_width;
        let b = (8.0 * w * p.radius / (std::f64::consts::PI * e)).sqrt();
        best = best.max(b);
    }
    best
}

#[test]
fn paper_case_grid_puts_48_nodes_on_the_wavelength_at_the_widest_contact() {
    let problem = Problem::load("problems/paper-case.toml").unwrap();
    assert_eq!(
        problem.solver.nx, None,
        "the shipped case leaves nx to the rule"
    );
    let grid = problem.line_grid();
    let b_ref = b_max_reference(&problem);
    let b = grid.b_max.unwrap();
    // The rule samples 65 points; the largest b lies at a zone boundary (B or D) or an end,
    // which the 65 points include up to the sampling: within 0.5 %.
    assert!((b - b_ref).abs() <= 5e-3 * b_ref, "b_max {b} vs {b_ref}");
    let feature = shortest_feature(&problem.texture.spec).unwrap();
    assert_eq!(feature, 20e-6);
    let span = problem.solver.domain_inlet + problem.solver.domain_outlet;
    let per_feature = |nodes: usize| (nodes - 1) as f64 * feature / (span * b);
    assert!(!grid.stated);
    assert_eq!(grid.nodes % NODE_QUANTUM, 0);
    assert!(per_feature(grid.nodes) >= NODES_PER_FEATURE);
    // The next smaller multiple would fall short: the rule takes no more than it needs.
    assert!(per_feature(grid.nodes - NODE_QUANTUM) < NODES_PER_FEATURE);
    eprintln!(
        "paper case: b_max {:.1} µm, {} nodes, {:.1} nodes per wavelength",
        b * 1e6,
        grid.nodes,
        per_feature(grid.nodes)
    );
    // 256 nodes gave about 5 nodes per wavelength; the rule gives 9 to 10 times as many.
    assert!(grid.nodes >= 2304 && grid.nodes <= 2560, "{}", grid.nodes);
}

#[test]
fn stated_smooth_strip_and_capped_grids() {
    let mut problem = Problem::load("problems/paper-case.toml").unwrap();
    // A stated nx wins.
    problem.solver.nx = Some(300);
    assert_eq!(problem.line_nodes(), 300);
    assert!(problem.line_grid().stated);
    problem.solver.nx = None;
    // The texture off (--smooth) keeps the fixed default; the strip of a profile texture
    // (uniform in y: the line model in x) takes the line rule's nodes and 32 rows.
    assert_eq!(problem.solver_nodes(Model::Line, false), SMOOTH_NODES);
    assert_eq!(problem.solver_nodes(Model::Strip, false), SMOOTH_NODES);
    assert_eq!(
        problem.solver_nodes(Model::Strip, true),
        problem.line_nodes()
    );
    assert_eq!(problem.strip_grid(true).ny, 32);
    assert_eq!(
        problem.solver_nodes(Model::Line, true),
        problem.line_nodes()
    );
    // A smooth problem.
    let mut smooth = problem.clone();
    smooth.texture.spec = TextureSpec::Smooth;
    assert_eq!(smooth.line_nodes(), SMOOTH_NODES);
    // Halving the wavelength doubles the cells (to the quantum).
    let mut fine = problem.clone();
    if let TextureSpec::Sine { wavelength, .. } = &mut fine.texture.spec {
        *wavelength = 10e-6;
    } else {
        panic!("the paper case is a sine");
    }
    let (n1, n2) = (problem.line_grid(), fine.line_grid());
    let (c1, c2) = (n1.needed.unwrap() - 1, n2.needed.unwrap() - 1);
    assert!(
        (c2 as f64 / c1 as f64 - 2.0).abs() < 2.0 / c1 as f64,
        "{c1} {c2}"
    );
    // A texture too fine for the range is capped at 16384 and says so.
    let mut tiny = problem.clone();
    if let TextureSpec::Sine { wavelength, .. } = &mut tiny.texture.spec {
        *wavelength = 1e-6;
    }
    let g = tiny.line_grid();
    assert_eq!(g.nodes, 16_384);
    assert!(g.capped());
    assert!(!n1.capped());
}

/// The Couette scheme follows the grid's resolution of the texture: `nodes_per_feature` is
/// the shortest feature over the spacing on the widest contact (against the independent
/// half-width above, 0.5 %), and the textured line and strip models take the limited scheme
/// from 8 nodes per feature (the resolution rule's minimum) and the first-order scheme below;
/// smooth contacts the second-order scheme.
#[test]
fn couette_scheme_follows_the_nodes_per_feature() {
    use cimt::coupled::{LineTehlOptions, line_solver_settings};
    use cimt::lubrication::CouetteScheme;
    use cimt::lubrication::line::LIMITED_MIN_NODES_PER_FEATURE;
    use cimt::run::resolution::MIN_NODES_PER_FEATURE;
    assert_eq!(LIMITED_MIN_NODES_PER_FEATURE, MIN_NODES_PER_FEATURE);
    let problem = Problem::load("problems/paper-case.toml").unwrap();
    let b = b_max_reference(&problem);
    let span = problem.solver.domain_inlet + problem.solver.domain_outlet;
    for nodes in [256, 512, 1536] {
        let want = 20e-6 * (nodes - 1) as f64 / (span * b);
        let got = problem.nodes_per_feature(nodes).unwrap();
        assert!((got / want - 1.0).abs() < 5e-3, "{nodes}: {got} vs {want}");
    }
    let scheme = |nodes: usize, textured: bool| {
        let mut o = LineTehlOptions::of(&problem);
        o.nodes = nodes;
        line_solver_settings(&problem, &o, textured).couette
    };
    // 8 nodes per feature fall between 256 and 512 nodes on the paper case.
    assert!(problem.nodes_per_feature(256).unwrap() < 8.0);
    assert!(problem.nodes_per_feature(512).unwrap() >= 8.0);
    assert_eq!(scheme(256, true), CouetteScheme::FirstOrder);
    assert_eq!(scheme(512, true), CouetteScheme::Limited);
    assert_eq!(scheme(problem.line_nodes(), true), CouetteScheme::Limited);
    assert_eq!(scheme(1536, false), CouetteScheme::SecondOrder);
    let smooth = Problem {
        texture: cimt::problem::TextureSection {
            spec: TextureSpec::Smooth,
            ..problem.texture.clone()
        },
        ..problem.clone()
    };
    assert_eq!(smooth.nodes_per_feature(1536), None);
}
