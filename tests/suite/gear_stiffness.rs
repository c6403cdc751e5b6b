//! Potential-energy mesh stiffness against ISO 6336-1, closed forms and its own convergence.
use cimt::gear::mesh_stiffness::{gauss_legendre, mean_mesh_stiffness};
use cimt::gear::*;
use std::f64::consts::PI;

fn spec(z1: u32, z2: u32, x1: f64, x2: f64) -> GearPairSpec {
    GearPairSpec {
        teeth: [z1, z2],
        profile_shift: [x1, x2],
        center_distance: None,
        ..GearPairSpec::paper_case()
    }
}

fn mean_k(pair: &GearPair) -> f64 {
    let calc = MeshStiffness::new(pair, 16);
    let t = StiffnessTable::new(pair, &calc, 241);
    mean_mesh_stiffness(pair, &t)
}

/// ISO 6336-1 method B: c_gamma_alpha = c' (0.75 eps_alpha + 0.25), N/(mm µm), spur, solid
/// gears, standard rack (C_M = 0.8, C_R = 1, C_B = 1, beta = 0).
fn iso_c_gamma_alpha(z1: f64, z2: f64, x1: f64, x2: f64, eps: f64) -> f64 {
    let q = 0.04723 + 0.15551 / z1 + 0.25791 / z2
        - 0.00635 * x1
        - 0.11654 * x1 / z1
        - 0.00193 * x2
        - 0.24188 * x2 / z2
        + 0.00529 * x1 * x1
        + 0.00182 * x2 * x2;
    let c_single = 1.0 / q * 0.8;
    c_single * (0.75 * eps + 0.25)
}

#[test]
fn mean_mesh_stiffness_per_width_within_factor_1_5_of_iso_6336() {
    // Includes a pair whose roots lie above the base circles (45/60, unshifted: z > 41).
    for &(z1, z2, x1, x2) in &[
        (27u32, 33u32, 0.0, 0.0),
        (20, 40, 0.0, 0.0),
        (35, 35, 0.0, 0.0),
        (25, 45, 0.2, 0.1),
        (45, 60, 0.0, 0.0),
    ] {
        let pair = GearPair::new(spec(z1, z2, x1, x2)).unwrap();
        let k = mean_k(&pair) / pair.spec.face_width / 1e9; // N/(mm µm)
        let iso = iso_c_gamma_alpha(z1 as f64, z2 as f64, x1, x2, pair.contact_ratio);
        let r = k / iso;
        println!("{z1}/{z2} x {x1},{x2}: PE {k:.2} ISO {iso:.2} ratio {r:.3}");
        assert!(
            (1.0 / 1.5..1.5).contains(&r),
            "{z1}/{z2}: PE {k} vs ISO {iso}"
        );
    }
}

#[test]
fn stiffness_is_linear_in_face_width() {
    let mut s = GearPairSpec::paper_case();
    s.face_width = 20e-3;
    let p20 = GearPair::new(s.clone()).unwrap();
    s.face_width = 40e-3;
    let p40 = GearPair::new(s).unwrap();
    let c20 = MeshStiffness::new(&p20, 16);
    let c40 = MeshStiffness::new(&p40, 16);
    for &x in &[p20.s_a, -1e-3, 0.0, 4e-3, p20.s_e] {
        let r = c40.pair_stiffness(x) / c20.pair_stiffness(x);
        assert!((r - 2.0).abs() < 1e-12, "ratio {r} at {x}");
    }
}

#[test]
fn hertz_term_is_the_closed_form() {
    let pair = GearPair::new(GearPairSpec::paper_case()).unwrap();
    let c = MeshStiffness::new(&pair, 16).pair_compliance(0.0);
    let kh = PI * 207e9 * 45e-3 / (4.0 * (1.0 - 0.31f64 * 0.31));
    assert!((1.0 / c.hertz - kh).abs() / kh < 1e-14);
}

/// Independent twin: Chen & Shao (2011) bending integral in the involute angle variable
/// (composite Simpson), plus the straight root-to-base section in closed form.
#[test]
fn bending_matches_the_chen_shao_angle_integral() {
    let pair = GearPair::new(GearPairSpec::paper_case()).unwrap();
    let calc = MeshStiffness::new(&pair, 16);
    let (z, al, e, l) = (27.0f64, 20f64.to_radians(), 207e9, 45e-3);
    let a2 = PI / (2.0 * z) + al.tan() - al;
    let (rb, rf) = (pair.base_radius[0], pair.root_radius[0]);
    assert!(
        rf < rb,
        "the 27-tooth pinion has its root circle below the base circle"
    );
    for &s in &[pair.s_a, -2e-3, 0.0, 5e-3, pair.s_e] {
        let tc = pair.curvature_radii(s).0 / rb;
        let a1 = tc - a2;
        let n = 20_000;
        let h = (a2 + a1) / n as f64;
        let mut kb = 0.0;
        for i in 0..=n {
            let a = -a1 + i as f64 * h;
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let num = 3.0
                * (1.0 + a1.cos() * ((a2 - a) * a.sin() - a.cos())).powi(2)
                * (a2 - a)
                * a.cos();
            kb += w * num / (2.0 * e * l * (a.sin() + (a2 - a) * a.cos()).powi(3));
        }
        kb *= h / 3.0;
        let (hb, xb) = (rb * a2.sin(), rb * a2.cos());
        let xf = (rf * rf - hb * hb).sqrt();
        let r = rb * (1.0 + tc * tc).sqrt();
        let psi = a2 - (tc - tc.atan());
        let (xc, hc) = (r * psi.cos(), r * psi.sin());
        let m = |x: f64| a1.cos() * (xc - x) - hc * a1.sin();
        let inertia = 2.0 * hb.powi(3) * l / 3.0;
        let straight = (xb - xf) / 6.0
            * (m(xf).powi(2) + 4.0 * m(0.5 * (xf + xb)).powi(2) + m(xb).powi(2))
            / (e * inertia);
        let ours = calc.pair_compliance(s).bending[0];
        let rel = (kb + straight - ours).abs() / ours;
        assert!(
            rel < 1e-7,
            "s = {s}: {} vs {ours} (rel {rel:.2e})",
            kb + straight
        );
    }
}

#[test]
fn quadrature_is_converged_at_the_default_order() {
    let pair = GearPair::new(GearPairSpec::paper_case()).unwrap();
    let n0 = mesh_stiffness::DEFAULT_QUADRATURE_POINTS;
    let lo = MeshStiffness::new(&pair, n0);
    let hi = MeshStiffness::new(&pair, 256);
    let coarse = MeshStiffness::new(&pair, 4);
    let mut worst: f64 = 0.0;
    let mut worst_coarse: f64 = 0.0;
    for i in 0..=60 {
        let s = pair.s_a + (pair.s_e - pair.s_a) * i as f64 / 60.0;
        let kh = hi.pair_stiffness(s);
        worst = worst.max((lo.pair_stiffness(s) - kh).abs() / kh);
        worst_coarse = worst_coarse.max((coarse.pair_stiffness(s) - kh).abs() / kh);
    }
    println!("GL {n0}: max rel error {worst:.2e}; GL 4: {worst_coarse:.2e}");
    assert!(worst < 1e-8, "GL {n0} vs 256: {worst:.2e}");
    assert!(
        worst_coarse > 1e-4,
        "the check can see an under-resolved rule"
    );
}

#[test]
fn gauss_legendre_is_exact_to_degree_2n_minus_1() {
    for n in [1usize, 2, 5, 16] {
        let (x, w) = gauss_legendre(n);
        for p in 0..2 * n {
            let q: f64 = x
                .iter()
                .zip(&w)
                .map(|(xi, wi)| wi * xi.powi(p as i32))
                .sum();
            let exact = if p % 2 == 1 {
                0.0
            } else {
                2.0 / (p as f64 + 1.0)
            };
            assert!((q - exact).abs() < 1e-13, "n {n} p {p}: {q} vs {exact}");
        }
    }
}

#[test]
fn single_pair_curve_is_smooth_with_interior_maximum_and_table_is_accurate() {
    let pair = GearPair::new(GearPairSpec::paper_case()).unwrap();
    let calc = MeshStiffness::new(&pair, 16);
    let t = StiffnessTable::new(&pair, &calc, 241);
    let n = t.k.len();
    let (imax, kmax) =
        t.k.iter()
            .enumerate()
            .fold((0, 0.0), |a, (i, &k)| if k > a.1 { (i, k) } else { a });
    assert!(
        imax > n / 10 && imax < n - n / 10,
        "max at node {imax} of {n}"
    );
    // Smoothness: second differences tiny against the value (no kinks or jumps).
    let d2 = (1..n - 1)
        .map(|i| (t.k[i + 1] - 2.0 * t.k[i] + t.k[i - 1]).abs())
        .fold(0.0, f64::max);
    assert!(d2 / kmax < 1e-4, "second difference {:.2e}", d2 / kmax);
    // Spline between nodes vs direct evaluation.
    let mut worst: f64 = 0.0;
    for i in 0..n - 1 {
        let s = t.s0 + (i as f64 + 0.5) * t.ds;
        let k = calc.pair_stiffness(s);
        worst = worst.max((t.eval(s) - k).abs() / k);
    }
    assert!(worst < 1e-7, "table interpolation error {worst:.2e}");
    // ISO's c' ~ 14 N/(mm µm) band for the single-pair maximum (docs/model.md §3: factor 2).
    let per_width = kmax / 45e-3 / 1e9;
    assert!((7.0..28.0).contains(&per_width), "{per_width}");
}

#[test]
fn mesh_stiffness_alternates_between_single_and_double_contact() {
    let pair = GearPair::new(GearPairSpec::paper_case()).unwrap();
    let (rep, rows) = MeshReport::compute(&pair, 1000.0, 16, 241, 2000);
    let s = rep.stiffness;
    assert!(s.mesh_min < s.mesh_mean && s.mesh_mean < s.mesh_max);
    assert!(s.mesh_min >= s.single_min * 0.999 && s.mesh_max <= 2.0 * s.single_max);
    // Mean of the sampled rows equals the path-integral mean to the sampling resolution.
    let m: f64 = rows.iter().map(|r| r.k_mesh).sum::<f64>() / rows.len() as f64;
    assert!(
        (m - s.mesh_mean).abs() / s.mesh_mean < 2e-3,
        "{m} vs {}",
        s.mesh_mean
    );
    // Double contact where both slots carry stiffness.
    let dbl = rows.iter().filter(|r| r.k1 > 0.0 && r.k2 > 0.0).count() as f64 / rows.len() as f64;
    assert!((dbl - (pair.contact_ratio - 1.0)).abs() < 1e-3);
    println!(
        "paper case: {s:?}, per width mean {:.2} N/(mm µm)",
        s.mesh_mean / 45e-3 / 1e9
    );
}
