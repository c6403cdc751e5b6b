//! The ISO/TS 6336-20 flash temperature method against Blok's flash temperature computed here
//! independently from the gear pair's curvature and kinematics (GearPair::point) and the Hertz
//! half-width, plus the pitch point, the load scaling, the standard's mu_m and the safety factor.

use cimt::gear::{GearPair, GearPairSpec};
use cimt::lubrication::iso_scuffing::{
    ISO_BLOK_CONSTANT, IsoScuffingInput, iso_flash_temperature, iso_scuffing_rating,
    scuffing_safety, thermal_contact_coefficient,
};

const TORQUE: f64 = 500.0;
const RPM: f64 = 1000.0;

fn pair() -> GearPair {
    GearPair::new(GearPairSpec::paper_case()).unwrap()
}

fn steel_b_m() -> f64 {
    thermal_contact_coefficient(46.0, 7850.0, 470.0)
}

fn input(pair: &GearPair) -> IsoScuffingInput {
    let b = steel_b_m();
    IsoScuffingInput::for_gear_pair(pair, TORQUE, RPM, [b, b], 40.0, 150.0)
}

/// Blok (1937), as ISO/TS 6336-20 states it:
/// 1.11 mu w_n |v1 - v2| / ((2 b_H)^0.5 (B1 v1^0.5 + B2 v2^0.5)), b_H the Hertz half-width.
fn blok(pair: &GearPair, s: f64, mu: f64, w_n: f64, b: [f64; 2]) -> f64 {
    let p = pair.point(s, RPM);
    let spec = &pair.spec;
    let e_prime = 2.0
        / ((1.0 - spec.poisson[0].powi(2)) / spec.youngs_modulus[0]
            + (1.0 - spec.poisson[1].powi(2)) / spec.youngs_modulus[1]);
    let b_h = (8.0 * w_n * p.reduced_radius / (std::f64::consts::PI * e_prime)).sqrt();
    1.11 * mu * w_n * (p.u1 - p.u2).abs()
        / ((2.0 * b_h).sqrt() * (b[0] * p.u1.sqrt() + b[1] * p.u2.sqrt()))
}

/// The standard's constants 0.51 * 1.22 over Blok's exact 1.11 pi^0.25 / 2^1.25.
fn rounding() -> f64 {
    ISO_BLOK_CONSTANT / (1.11 * std::f64::consts::PI.powf(0.25) / 2f64.powf(1.25))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn single_contact_flash_temperature_is_blok_formula() {
    let pair = pair();
    let mut inp = input(&pair);
    inp.friction_override = Some(0.05);
    let w_n = TORQUE / pair.base_radius[0] / pair.spec.face_width;
    let b = steel_b_m();
    for s in [
        0.9 * pair.s_b,
        0.3 * pair.s_b,
        0.5 * pair.s_d,
        0.95 * pair.s_d,
    ] {
        let iso = iso_flash_temperature(&inp, s).unwrap();
        let reference = blok(&pair, s, 0.05, w_n, [b, b]) * rounding();
        assert!(
            rel(iso, reference) < 1e-9,
            "s {s}: iso {iso} K, Blok {reference} K"
        );
        assert!(iso > 1.0, "s {s}: {iso} K");
    }
    // The rounding of the standard's constants is 0.13 %.
    assert!((rounding() - 1.0).abs() < 1.5e-3, "{}", rounding());
}

#[test]
fn unequal_thermal_coefficients_follow_blok_partition() {
    let pair = pair();
    let mut inp = input(&pair);
    let b = [steel_b_m(), 0.6 * steel_b_m()];
    inp.thermal_contact_coefficient = b;
    inp.friction_override = Some(0.07);
    let w_n = TORQUE / pair.base_radius[0] / pair.spec.face_width;
    for s in [0.8 * pair.s_b, 0.7 * pair.s_d] {
        let iso = iso_flash_temperature(&inp, s).unwrap();
        let reference = blok(&pair, s, 0.07, w_n, b) * rounding();
        assert!(
            rel(iso, reference) < 1e-9,
            "s {s}: iso {iso}, Blok {reference}"
        );
    }
}

#[test]
fn double_contact_load_sharing_is_one_third_at_the_tips_and_two_thirds_at_b_d() {
    let pair = pair();
    let mut inp = input(&pair);
    inp.friction_override = Some(0.05);
    let w_n = TORQUE / pair.base_radius[0] / pair.spec.face_width;
    let b = steel_b_m();
    let mid_ab = 0.5 * (pair.s_a + pair.s_b);
    for (s, x) in [
        (pair.s_a, 1.0 / 3.0),
        (mid_ab, 0.5),
        (pair.s_e, 1.0 / 3.0),
        (pair.s_b - 1e-12, 2.0 / 3.0),
    ] {
        let iso = iso_flash_temperature(&inp, s).unwrap();
        let reference = blok(&pair, s, 0.05, x * w_n, [b, b]) * rounding();
        assert!(
            rel(iso, reference) < 1e-8,
            "s {s}: iso {iso}, Blok {reference}"
        );
    }
}

#[test]
fn no_flash_temperature_at_the_pitch_point() {
    let pair = pair();
    let inp = input(&pair);
    assert_eq!(iso_flash_temperature(&inp, 0.0).unwrap(), 0.0);
    let r = iso_scuffing_rating(&inp).unwrap();
    let at_c: Vec<_> = r.along_path.iter().filter(|p| p.0 == 0.0).collect();
    assert_eq!(at_c.len(), 2, "C ends B-C and starts C-D");
    assert!(at_c.iter().all(|p| p.1 == 0.0));
    assert!(r.along_path.iter().all(|p| p.1 >= 0.0));
}

#[test]
fn flash_temperature_scales_with_load_to_the_power_three_quarters() {
    let pair = pair();
    let mut inp = input(&pair);
    inp.friction_override = Some(0.06);
    let mut doubled = inp.clone();
    doubled.unit_load *= 2.0;
    for s in [pair.s_a, 0.5 * pair.s_b, 0.5 * pair.s_d, pair.s_e] {
        let r =
            iso_flash_temperature(&doubled, s).unwrap() / iso_flash_temperature(&inp, s).unwrap();
        assert!(rel(r, 2f64.powf(0.75)) < 1e-12, "s {s}: {r}");
    }
    // With the standard's mu_m (proportional to w^0.2) the exponent is 0.95.
    inp.friction_override = None;
    doubled.friction_override = None;
    let s = 0.5 * pair.s_d;
    let r = iso_flash_temperature(&doubled, s).unwrap() / iso_flash_temperature(&inp, s).unwrap();
    assert!(rel(r, 2f64.powf(0.95)) < 1e-12, "{r}");
}

#[test]
fn mean_friction_is_the_standard_formula_in_its_units() {
    let pair = pair();
    let inp = input(&pair);
    let c = pair.point(0.0, RPM);
    // w_Bt = F_t / b in N/mm (F_t at the reference circle), v_SigmaC in m/s, rho_relC in mm.
    let w_bt = TORQUE / (pair.spec.module * 27.0 / 2.0) / (pair.spec.face_width * 1e3);
    let v_sum = c.u1 + c.u2;
    let rho = c.reduced_radius * 1e3;
    let mu = 0.060 * (w_bt / (v_sum * rho)).powf(0.2);
    assert!(
        rel(inp.mean_friction(), mu) < 1e-12,
        "{} vs {mu}",
        inp.mean_friction()
    );
    assert!(mu > 0.03 && mu < 0.08, "{mu}");
    // Roughness factor X_R = 2.2 (Ra / rho_relC)^0.25, Ra in um.
    let mut rough = inp.clone();
    rough.roughness_ra = Some(0.5e-6);
    let x_r = 2.2 * (0.5 / rho).powf(0.25);
    assert!(rel(rough.mean_friction(), mu * x_r) < 1e-12);
}

#[test]
fn bulk_contact_temperature_and_safety_follow_the_standard() {
    let pair = pair();
    let mut inp = input(&pair);
    inp.lubrication_factor = 1.2;
    let r = iso_scuffing_rating(&inp).unwrap();
    // Mean flash temperature: composite midpoint rule on each piece (never evaluated at A, B,
    // C, D, E, where X_Gamma jumps or theta_fl has a kink), 20000 cells per piece.
    let midpoint = |a: f64, b: f64| {
        let n = 20000;
        let h = (b - a) / n as f64;
        (0..n)
            .map(|i| iso_flash_temperature(&inp, a + (i as f64 + 0.5) * h).unwrap())
            .sum::<f64>()
            * h
    };
    let integral = midpoint(pair.s_a, pair.s_b)
        + midpoint(pair.s_b, 0.0)
        + midpoint(0.0, pair.s_d)
        + midpoint(pair.s_d, pair.s_e);
    let mean = integral / (pair.s_e - pair.s_a);
    assert!(
        rel(r.theta_fl_mean, mean) < 1e-7,
        "{} vs {mean}",
        r.theta_fl_mean
    );
    let theta_m = 40.0 + 1.2 * 0.47 * 1.0 * r.theta_fl_mean;
    assert!(rel(r.theta_m, theta_m) < 1e-12);
    let max = r.along_path.iter().map(|p| p.1).fold(0.0, f64::max);
    assert_eq!(r.theta_fl_max, max);
    assert!(rel(r.theta_b_max, theta_m + max) < 1e-12);
    let s_b = (150.0 - 40.0) / (theta_m + max - 40.0);
    assert!(rel(r.safety, s_b) < 1e-12, "{} vs {s_b}", r.safety);
    assert_eq!(scuffing_safety(150.0, 40.0, 95.0), 2.0);
    assert!(scuffing_safety(150.0, 40.0, 40.0).is_infinite());
    // The maximum lies at a point of the path where theta_fl is as large as anywhere.
    let at = iso_flash_temperature(&inp, r.s_at_max).unwrap();
    assert!(rel(at, r.theta_fl_max) < 1e-12);
    assert!(r.safety > 0.0 && r.safety.is_finite());
}

#[test]
fn bad_inputs_are_errors_naming_the_field() {
    let pair = pair();
    let inp = input(&pair);
    let e = iso_flash_temperature(&inp, pair.s_e * 1.01).unwrap_err();
    assert!(e.to_string().contains('s'), "{e}");
    let mut bad = inp.clone();
    bad.unit_load = -1.0;
    assert!(
        iso_scuffing_rating(&bad)
            .unwrap_err()
            .to_string()
            .contains("unit_load")
    );
    let mut bad = inp.clone();
    bad.scuffing_temperature_c = 30.0;
    assert!(
        iso_scuffing_rating(&bad)
            .unwrap_err()
            .to_string()
            .contains("scuffing_temperature_c")
    );
    let mut bad = inp;
    bad.path = [0.0, -1.0, 1.0, 2.0];
    assert!(
        iso_scuffing_rating(&bad)
            .unwrap_err()
            .to_string()
            .contains("path")
    );
}
