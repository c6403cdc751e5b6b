//! Involute geometry and kinematics of spur gear pairs against independent formulas.
use cimt::gear::geometry::{inverse_involute, involute};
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

#[test]
fn paper_case_contact_ratio_from_the_textbook_formula() {
    let pair = GearPair::new(GearPairSpec::paper_case()).unwrap();
    // Independent: unshifted, a = m (z1 + z2) / 2, r_a = m (z/2 + 1), r_b = m z/2 cos(20°).
    let m = 4.5e-3;
    let al = 20f64.to_radians();
    let (ra1, ra2) = (m * (13.5 + 1.0), m * (16.5 + 1.0));
    let (rb1, rb2) = (m * 13.5 * al.cos(), m * 16.5 * al.cos());
    let a = m * 30.0;
    let g = (ra1 * ra1 - rb1 * rb1).sqrt() + (ra2 * ra2 - rb2 * rb2).sqrt() - a * al.sin();
    let eps = g / (PI * m * al.cos());
    assert!(
        (pair.contact_ratio - eps).abs() < 1e-12,
        "{} vs {eps}",
        pair.contact_ratio
    );
    assert!((1.64..1.66).contains(&eps), "eps {eps}");
    assert!((pair.center_distance - 0.135).abs() < 1e-12);
    assert!((pair.base_pitch - PI * m * al.cos()).abs() < 1e-15);
    assert!((pair.path_of_contact - g).abs() < 1e-15);
}

#[test]
fn inverse_involute_round_trips() {
    for i in 1..200 {
        let a = i as f64 * 0.007; // up to ~80°
        let back = inverse_involute(involute(a));
        assert!((back - a).abs() < 1e-13 * a.max(1.0), "{a} -> {back}");
    }
}

#[test]
fn shifted_pairs_satisfy_centre_distance_and_involute_identities() {
    for &(z1, z2, x1, x2) in &[
        (20u32, 40u32, 0.3, 0.2),
        (17, 30, 0.5, -0.1),
        (25, 45, -0.2, 0.1),
        (27, 33, 0.4, 0.4),
    ] {
        let pair = GearPair::new(spec(z1, z2, x1, x2)).unwrap();
        let al = pair.spec.pressure_angle;
        let aw = pair.working_pressure_angle;
        let a = 4.5e-3 * (z1 + z2) as f64 / 2.0;
        // a_w cos(alpha_w) = a cos(alpha)
        let lhs = pair.center_distance * aw.cos();
        assert!(
            (lhs - a * al.cos()).abs() < 1e-14,
            "a_w cos identity for {z1}/{z2}"
        );
        // inv(alpha_w) = inv(alpha) + 2 tan(alpha) (x1 + x2) / (z1 + z2)
        let inv = aw.tan() - aw;
        let rhs = al.tan() - al + 2.0 * al.tan() * (x1 + x2) / (z1 + z2) as f64;
        assert!((inv - rhs).abs() < 1e-15, "involute identity for {z1}/{z2}");
        // Base circles: (r_b1 + r_b2) = a_w cos(alpha_w), and rho1 + rho2 = a_w sin(alpha_w).
        let (r1, r2) = pair.curvature_radii(0.37e-3);
        assert!((r1 + r2 - pair.center_distance * aw.sin()).abs() < 1e-14);
        assert!((pair.base_radius[0] + pair.base_radius[1] - lhs).abs() < 1e-14);
        // Positive shifts widen the working angle and the centre distance.
        if x1 + x2 > 0.0 {
            assert!(aw > al && pair.center_distance > a);
        }
    }
}

#[test]
fn sliding_vanishes_at_the_pitch_point_and_changes_sign() {
    let pair = GearPair::new(GearPairSpec::paper_case()).unwrap();
    let rpm = 1000.0;
    let c = pair.point(0.0, rpm);
    assert!(
        c.sliding_speed.abs() < 1e-12,
        "u_s(C) = {}",
        c.sliding_speed
    );
    let before = pair.point(-1e-4, rpm);
    let after = pair.point(1e-4, rpm);
    assert!(before.sliding_speed < 0.0 && after.sliding_speed > 0.0);
    // u_s = (omega1 + omega2) s exactly, since omega1 r_b1 = omega2 r_b2.
    let (w1, w2) = pair.angular_speeds(rpm);
    for &s in &[pair.s_a, -3e-3, 2e-3, pair.s_e] {
        let p = pair.point(s, rpm);
        assert!((p.sliding_speed - (w1 + w2) * s).abs() < 1e-12);
        assert!((p.entrainment_speed - 0.5 * (p.u1 + p.u2)).abs() < 1e-15);
        assert!(
            (1.0 / p.reduced_radius - (1.0 / p.rho1 + 1.0 / p.rho2)).abs() * p.reduced_radius
                < 1e-12
        );
    }
    // docs/model.md §17 magnitudes at the pitch point: R ≈ 11.4 mm, u_e ≈ 2.18 m/s.
    assert!(
        (c.reduced_radius - 11.4e-3).abs() < 0.1e-3,
        "R = {}",
        c.reduced_radius
    );
    assert!(
        (c.entrainment_speed - 2.18).abs() < 0.01,
        "u_e = {}",
        c.entrainment_speed
    );
}

#[test]
fn points_a_to_e_and_contact_zones() {
    let pair = GearPair::new(GearPairSpec::paper_case()).unwrap();
    assert!(pair.s_a < pair.s_b && pair.s_b < 0.0 && 0.0 < pair.s_d && pair.s_d < pair.s_e);
    assert!((pair.s_b - (pair.s_e - pair.base_pitch)).abs() < 1e-15);
    assert!((pair.s_d - (pair.s_a + pair.base_pitch)).abs() < 1e-15);
    assert!((pair.s_e - pair.s_a - pair.path_of_contact).abs() < 1e-15);
    // A: wheel tip, E: pinion tip.
    let pts = pair.points(1000.0);
    assert!(
        (pts.a.rho2 - (pair.tip_radius[1].powi(2) - pair.base_radius[1].powi(2)).sqrt()).abs()
            < 1e-14
    );
    assert!(
        (pts.e.rho1 - (pair.tip_radius[0].powi(2) - pair.base_radius[0].powi(2)).sqrt()).abs()
            < 1e-14
    );
    // Fraction of a mesh period in double contact = eps - 1.
    let n = 100_000;
    let double = (0..n)
        .filter(|&j| {
            let p = pair.pairs_in_contact(j as f64 / n as f64);
            p[0].0 && p[1].0
        })
        .count();
    let single = (0..n)
        .filter(|&j| {
            let p = pair.pairs_in_contact(j as f64 / n as f64);
            p[0].0 != p[1].0
        })
        .count();
    assert_eq!(double + single, n, "always one or two pairs in contact");
    let frac = double as f64 / n as f64;
    assert!(
        (frac - (pair.contact_ratio - 1.0)).abs() < 2.0 / n as f64,
        "{frac}"
    );
}

#[test]
fn impossible_or_bad_input_names_the_field() {
    let mut s = GearPairSpec::paper_case();
    s.center_distance = Some(0.116); // the paper's Table 1 value
    let e = GearPair::new(s).unwrap_err().to_string();
    assert!(
        e.contains("gear.center_distance") && e.contains("0.135"),
        "{e}"
    );
    let mut s = GearPairSpec::paper_case();
    s.module = -1.0;
    assert!(
        GearPair::new(s)
            .unwrap_err()
            .to_string()
            .contains("gear.module")
    );
    let mut s = GearPairSpec::paper_case();
    s.teeth = [4, 33];
    assert!(
        GearPair::new(s)
            .unwrap_err()
            .to_string()
            .contains("gear.teeth[0]")
    );
    let mut s = GearPairSpec::paper_case();
    s.poisson = [0.31, 0.6];
    assert!(
        GearPair::new(s)
            .unwrap_err()
            .to_string()
            .contains("gear.poisson[1]")
    );
    let mut s = GearPairSpec::paper_case();
    s.center_distance = None;
    s.addendum_coeff = 1.6; // contact ratio above 2
    let e = GearPair::new(s).unwrap_err();
    assert!(e.is_user_input());
}

#[test]
fn mesh_report_serializes_with_the_interface_keys() {
    let pair = GearPair::new(GearPairSpec::paper_case()).unwrap();
    let (rep, rows) = MeshReport::compute(&pair, 1000.0, 16, 241, 360);
    let v = serde_json::to_value(&rep).unwrap();
    for k in [
        "center_distance",
        "contact_ratio",
        "base_pitch",
        "path_of_contact",
    ] {
        assert!(v[k].is_number(), "{k}");
    }
    for p in ["A", "B", "C", "D", "E"] {
        for k in ["s", "rho1", "rho2", "R", "u1", "u2", "sliding_speed"] {
            assert!(v["points"][p][k].is_number(), "{p}.{k}");
        }
    }
    for k in [
        "single_min",
        "single_max",
        "mesh_mean",
        "mesh_min",
        "mesh_max",
    ] {
        assert!(v["stiffness"][k].is_number(), "{k}");
    }
    assert_eq!(rows.len(), 360);
    assert!((rows[0].k_mesh - rows[0].k1 - rows[0].k2).abs() < 1e-6);
    assert!((rows[359].angle - 359.0 / 360.0 * 2.0 * PI / 27.0).abs() < 1e-12);
    assert!((v["points"]["C"]["s"].as_f64().unwrap()).abs() < 1e-15);
}

/// The active flank lengths against the arc length of the involute curve integrated
/// numerically: the involute of base radius r_b is (x, y) = r_b (cos t + t sin t,
/// sin t - t cos t), its points at roll radius rho have t = rho / r_b, and the arc between
/// the roll radii of A and E is summed over 20,000 chords.
#[test]
fn active_flank_length_is_the_involute_arc_between_a_and_e() {
    let pair = GearPair::new(GearPairSpec::paper_case()).unwrap();
    let lengths = pair.active_flank_length();
    let (a1, a2) = pair.curvature_radii(pair.s_a);
    let (e1, e2) = pair.curvature_radii(pair.s_e);
    for (k, (ra, re)) in [(a1, e1), (a2, e2)].into_iter().enumerate() {
        let rb = pair.base_radius[k];
        let (t0, t1) = (ra.min(re) / rb, ra.max(re) / rb);
        let point = |t: f64| (rb * (t.cos() + t * t.sin()), rb * (t.sin() - t * t.cos()));
        let n = 20_000;
        let mut arc = 0.0;
        let mut prev = point(t0);
        for i in 1..=n {
            let p = point(t0 + (t1 - t0) * i as f64 / n as f64);
            arc += ((p.0 - prev.0).powi(2) + (p.1 - prev.1).powi(2)).sqrt();
            prev = p;
        }
        assert!(
            (lengths[k] - arc).abs() < 1e-8 * arc,
            "flank {k}: {} vs {arc}",
            lengths[k]
        );
        // The paper pair's active profiles are a few millimetres long.
        assert!((2e-3..2e-2).contains(&lengths[k]), "{}", lengths[k]);
    }
}
