//! The few involute relations the problem-file checks need (docs/model.md §2). The full gear
//! geometry and kinematics live in `crate::gear`; these are kept minimal and private to
//! validation.
//!
//! inv(a) = tan(a) - a; working pressure angle from the shifts:
//! inv(alpha_w) = inv(alpha) + 2 tan(alpha) (x1 + x2)/(z1 + z2); a_w = a cos(alpha)/cos(alpha_w).

use std::f64::consts::{FRAC_PI_2, PI};

/// The involute function inv(a) = tan(a) - a, a in rad.
///
/// Below 0.1 rad the difference cancels badly (relative error 3 eps/a^2), so there the Taylor
/// series of tan(a) - a through a^15 is summed instead (truncation below 2e-17 relative).
pub(crate) fn inv(a: f64) -> f64 {
    if a.abs() < 0.1 {
        const C: [f64; 7] = [
            1.0 / 3.0,
            2.0 / 15.0,
            17.0 / 315.0,
            62.0 / 2835.0,
            1382.0 / 155_925.0,
            21_844.0 / 6_081_075.0,
            929_569.0 / 638_512_875.0,
        ];
        let a2 = a * a;
        let poly = C.iter().rev().fold(0.0, |acc, &c| acc * a2 + c);
        a * a2 * poly
    } else {
        a.tan() - a
    }
}

/// The inverse involute: the angle a in [0, pi/2) with tan(a) - a = y, for y >= 0.
///
/// Safeguarded Newton: f(a) = tan a - a - y is increasing and convex on [0, pi/2) with
/// f'(a) = tan^2 a, so a Newton iterate started right of the root converges monotonically. The
/// start (3y)^(1/3) (from inv a = a^3/3 + 2a^5/15 + ...) lies right of the root; a bracket with
/// bisection guards the steps anyway. Returns `None` for negative or non-finite y.
pub(crate) fn inv_inverse(y: f64) -> Option<f64> {
    if !(y.is_finite() && y >= 0.0) {
        return None;
    }
    if y == 0.0 {
        return Some(0.0);
    }
    let (mut lo, mut hi) = (0.0_f64, FRAC_PI_2);
    let start = (3.0 * y).cbrt();
    let mut a = if start < FRAC_PI_2 {
        start
    } else {
        0.5 * (lo + hi)
    };
    for _ in 0..200 {
        let f = inv(a) - y;
        if f > 0.0 {
            hi = a;
        } else {
            lo = a;
        }
        let t = a.tan();
        let mut next = a - f / (t * t);
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - a).abs() <= 4.0 * f64::EPSILON * a {
            return Some(next);
        }
        a = next;
    }
    Some(a)
}

/// Working pressure angle alpha_w (rad) of a pair with teeth `z`, reference pressure angle
/// `alpha` (rad) and profile shifts `x`. `None` when the shift sum is so negative that no
/// positive working pressure angle exists (inv(alpha_w) < 0).
pub(crate) fn working_pressure_angle(z: [f64; 2], alpha: f64, x: [f64; 2]) -> Option<f64> {
    let y = inv(alpha) + 2.0 * alpha.tan() * (x[0] + x[1]) / (z[0] + z[1]);
    inv_inverse(y)
}

/// Reference centre distance a = m (z1 + z2)/2, m.
pub(crate) fn reference_center_distance(module: f64, z: [f64; 2]) -> f64 {
    0.5 * module * (z[0] + z[1])
}

/// Shift sum x1 + x2 that gives the working pressure angle `alpha_w` (the inverse of
/// [`working_pressure_angle`]).
pub(crate) fn shift_sum_for(z: [f64; 2], alpha: f64, alpha_w: f64) -> f64 {
    (inv(alpha_w) - inv(alpha)) * (z[0] + z[1]) / (2.0 * alpha.tan())
}

/// Derived geometry of a gear pair used by the checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PairGeometry {
    /// Working pressure angle, rad.
    pub alpha_w: f64,
    /// Working centre distance, m.
    pub a_w: f64,
    /// Base radii, m.
    pub r_b: [f64; 2],
    /// Tip radii r + m (h_a + x), m.
    pub r_a: [f64; 2],
    /// Base pitch p_b = pi m cos(alpha), m.
    pub p_b: f64,
    /// Transverse contact ratio g / p_b.
    pub contact_ratio: f64,
    /// Distance from the pitch point to each tangent point of the line of action,
    /// r_b,i tan(alpha_w), m.
    pub tangent: [f64; 2],
    /// Length of the path of contact on each side of the pitch point,
    /// sqrt(r_a,i^2 - r_b,i^2) - r_b,i tan(alpha_w), m.
    pub approach: [f64; 2],
    /// Tooth thickness at the tip circle, m (<= 0: pointed tooth).
    pub tip_thickness: [f64; 2],
    /// Radial clearance between each tip and the mating root, m.
    pub clearance: [f64; 2],
    /// Smallest shift without undercut by a rack cutter, h_a - z sin^2(alpha)/2.
    pub min_shift_no_undercut: [f64; 2],
}

/// Computes [`PairGeometry`]; `None` when no working pressure angle exists.
pub(crate) fn pair_geometry(
    z: [f64; 2],
    module: f64,
    alpha: f64,
    ha: f64,
    c: f64,
    x: [f64; 2],
) -> Option<PairGeometry> {
    let alpha_w = working_pressure_angle(z, alpha, x)?;
    let a = reference_center_distance(module, z);
    let a_w = a * alpha.cos() / alpha_w.cos();
    let r = [0.5 * module * z[0], 0.5 * module * z[1]];
    let r_b = [r[0] * alpha.cos(), r[1] * alpha.cos()];
    let r_a = [r[0] + module * (ha + x[0]), r[1] + module * (ha + x[1])];
    let r_f = [
        r[0] - module * (ha + c - x[0]),
        r[1] - module * (ha + c - x[1]),
    ];
    let p_b = PI * module * alpha.cos();
    let tip_leg = [
        (r_a[0] * r_a[0] - r_b[0] * r_b[0]).max(0.0).sqrt(),
        (r_a[1] * r_a[1] - r_b[1] * r_b[1]).max(0.0).sqrt(),
    ];
    let g = tip_leg[0] + tip_leg[1] - a_w * alpha_w.sin();
    let tangent = [r_b[0] * alpha_w.tan(), r_b[1] * alpha_w.tan()];
    let approach = [tip_leg[0] - tangent[0], tip_leg[1] - tangent[1]];
    let tip_thickness = [0, 1].map(|i| {
        let alpha_a = (r_b[i] / r_a[i]).clamp(-1.0, 1.0).acos();
        2.0 * r_a[i] * ((FRAC_PI_2 + 2.0 * x[i] * alpha.tan()) / z[i] + inv(alpha) - inv(alpha_a))
    });
    let clearance = [a_w - r_a[0] - r_f[1], a_w - r_a[1] - r_f[0]];
    let s2 = alpha.sin().powi(2);
    Some(PairGeometry {
        alpha_w,
        a_w,
        r_b,
        r_a,
        p_b,
        contact_ratio: g / p_b,
        tangent,
        approach,
        tip_thickness,
        clearance,
        min_shift_no_undercut: [ha - 0.5 * z[0] * s2, ha - 0.5 * z[1] * s2],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn involute_of_20_degrees_matches_tables() {
        // inv(20 deg) = 0.014904383867336 (involute function tables, e.g. KHK, 15 digits).
        let v = inv(20f64.to_radians());
        assert!((v - 0.014_904_383_867_336).abs() < 1e-15, "{v}");
    }

    #[test]
    fn series_and_direct_involute_agree_at_the_switch() {
        let (below, above): (f64, f64) = (0.1 * (1.0 - 1e-12), 0.1);
        let direct = below.tan() - below;
        assert!((inv(below) - direct).abs() < 1e-13 * direct);
        assert!((inv(above) - inv(below)) > 0.0);
    }

    #[test]
    fn inverse_involute_round_trips_over_its_range() {
        for k in 1..=890 {
            let a = (k as f64 * 0.1).to_radians();
            let back = inv_inverse(inv(a)).unwrap();
            assert!(
                (back - a).abs() <= 1e-13 * a.max(1e-3),
                "a = {a}, back = {back}"
            );
        }
        assert_eq!(inv_inverse(0.0), Some(0.0));
        assert_eq!(inv_inverse(-1e-3), None);
        assert_eq!(inv_inverse(f64::NAN), None);
        // Very large y: the root tends to pi/2.
        let a = inv_inverse(1e6).unwrap();
        assert!((inv(a) - 1e6).abs() < 1e-6 * 1e6);
    }

    #[test]
    fn khk_shifted_pair_example() {
        // KHK gear technical reference, profile-shifted spur pair: m = 3 mm, z = 12/24,
        // alpha = 20 deg, x = 0.6/0.36: inv(alpha_w) = 0.034316, alpha_w = 26.0886 deg,
        // a = 56.4999 mm.
        let g = pair_geometry(
            [12.0, 24.0],
            3e-3,
            20f64.to_radians(),
            1.0,
            0.25,
            [0.6, 0.36],
        )
        .unwrap();
        assert!((inv(g.alpha_w) - 0.034_316).abs() < 5e-7);
        assert!((g.alpha_w.to_degrees() - 26.0886).abs() < 5e-5);
        assert!((g.a_w - 56.4999e-3).abs() < 1e-7);
        let x_sum = shift_sum_for([12.0, 24.0], 20f64.to_radians(), g.alpha_w);
        assert!((x_sum - 0.96).abs() < 1e-12);
    }

    #[test]
    fn paper_pair_contact_ratio() {
        // 27/33 teeth, m = 4.5 mm, 20 deg, h_a = 1, no shift. Evaluated separately (Python):
        // r_a = 65.25/78.75 mm, r_b = 57.0863/69.7722 mm, legs 31.6024/36.5158 mm,
        // a sin(alpha) = 46.1727 mm, g = 21.9455 mm, p_b = 13.2846 mm, eps = 1.65195
        // (docs/model.md §17: about 1.65).
        let g = pair_geometry(
            [27.0, 33.0],
            4.5e-3,
            20f64.to_radians(),
            1.0,
            0.25,
            [0.0; 2],
        )
        .unwrap();
        assert!((g.a_w - 0.135).abs() < 1e-15);
        assert!(
            (g.contact_ratio - 1.651_955).abs() < 1e-6,
            "{}",
            g.contact_ratio
        );
        // Unshifted: clearance is c m on both sides.
        assert!((g.clearance[0] - 0.25 * 4.5e-3).abs() < 1e-15);
        assert!(g.tip_thickness[0] > 0.0 && g.tip_thickness[1] > 0.0);
    }
}
