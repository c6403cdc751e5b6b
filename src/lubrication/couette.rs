//! The Couette (wedge) term of the Reynolds equation, `d(theta rho H)/dX` with the entrainment
//! toward +x, as an upwind difference of face values of the film mass `m = theta rho H`
//! (dimensionless). The line and area models share it: the residual takes [`couette_row`]'s
//! value, the Jacobian its weights, the mass balances [`face_mass`].
//!
//! The limited scheme ([`CouetteScheme::Limited`]) writes the face value as the upwind node's
//! mass plus half a limited slope, `F(i+1/2) = m_i + sigma(m_i - m_{i-1}, m_{i+1} - m_i) / 2`,
//! with van Leer's harmonic limiter `sigma(a, b) = 2ab/(a + b)` when `ab > 0`, else 0. On a
//! smooth monotone profile `sigma` is the local slope to second order, so the scheme has the
//! accuracy of the second-order upwind difference; at an extremum or a jump it falls to the
//! first-order one, so a transported film fraction gains no new extrema (total variation
//! diminishing). `sigma` is continuous and piecewise smooth, so Newton sees a semismooth
//! residual with bounded derivatives `2b^2/(a+b)^2`, `2a^2/(a+b)^2`.

use super::line::CouetteScheme;

/// The Couette difference `F(i+1/2) - F(i-1/2)` of one row and its derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct CouetteRow {
    /// The difference (units of the film mass; the caller divides by nothing: the rows are
    /// scaled by dX).
    pub(super) value: f64,
    /// Derivatives of `value` with respect to the film mass at nodes i-2, i-1, i, i+1 (the
    /// first is 0 at the first interior node, which has no node i-2).
    pub(super) weights: [f64; 4],
}

impl CouetteRow {
    /// No Couette term (the characteristic time scheme carries it).
    pub(super) const NONE: CouetteRow = CouetteRow {
        value: 0.0,
        weights: [0.0; 4],
    };
}

/// The relative film-mass difference per cell, squared, below which the limiter blends
/// smoothly into the first-order scheme: the ramp's width is `e = LIMITER_FLAT m_i^2` (see
/// [`van_leer`]), so the scheme is the same in any unit of the mass (the solvers' Hertzian
/// units and the SI units of the mass balances). 1e-9 rather than the first 1e-12: the ramp
/// then covers the round-off differences behind a rupture boundary, where the other
/// difference is the boundary's jump, and Newton needs about half the work on Mourier's
/// dimple (81 s against 139 s at 129^2), while the smooth film keeps its observed order of
/// 1.94 (the slope's relative bias `e/(2ab)` is 5e-4 there).
const LIMITER_FLAT: f64 = 1e-9;

/// Van Leer's limited slope of the differences `a` (upwind) and `b` (downwind) with the ramp
/// width `e`, and its derivatives with respect to `a`, `b` and `e`: `2 r(ab)/(a + b)` with
/// the ramp `r(z) = z - e/2` for `z >= e`, `z^2/(2e)` on `(0, e)` and 0 below. The ramp
/// makes the slope continuously differentiable where the mass is flat: a ruptured zone's
/// film mass is constant along x, so its differences are round-off of either sign and a
/// plain limiter's derivative jumps between 0 and 1/2 from node to node, which stalls
/// Newton. `r(z) <= z`, so the slope stays within van Leer's (total variation diminishing)
/// bounds; where `ab >> e` it is van Leer's to a relative `e/(2ab)`.
fn van_leer(a: f64, b: f64, e: f64) -> (f64, f64, f64, f64) {
    let z = a * b;
    if z <= 0.0 {
        return (0.0, 0.0, 0.0, 0.0);
    }
    let (r, dr_dz, dr_de) = if z < e {
        let q = z / e;
        (0.5 * z * q, q, -0.5 * q * q)
    } else {
        (z - 0.5 * e, 1.0, -0.5)
    };
    let s = a + b;
    let sigma = 2.0 * r / s;
    let tail = sigma / s;
    (
        sigma,
        2.0 * dr_dz * b / s - tail,
        2.0 * dr_dz * a / s - tail,
        2.0 * dr_de / s,
    )
}

/// The limited face value `m_i + sigma/2` from `m[i-1], m[i], m[i+1]` and its derivatives with
/// respect to those three masses.
fn limited_face(up: f64, node: f64, down: f64) -> (f64, [f64; 3]) {
    let (s, da, db, de) = van_leer(node - up, down - node, LIMITER_FLAT * node * node);
    let de_dnode = 2.0 * LIMITER_FLAT * node;
    (
        node + 0.5 * s,
        [-0.5 * da, 1.0 + 0.5 * (da - db + de * de_dnode), 0.5 * db],
    )
}

/// The Couette difference of row `i` (an interior node, `i >= 1`) of the film masses
/// `m = [m(i-2), m(i-1), m(i), m(i+1)]` (`m(i-2)` is not read at `i = 1`). First order at
/// `i = 1` for the second-order scheme; the limited scheme's face `i - 1/2` is first order
/// there (no node i-2), its face `i + 1/2` limited.
pub(super) fn couette_row(scheme: CouetteScheme, i: usize, m: [f64; 4]) -> CouetteRow {
    match scheme {
        CouetteScheme::SecondOrder if i >= 2 => CouetteRow {
            value: 1.5 * m[2] - 2.0 * m[1] + 0.5 * m[0],
            weights: [0.5, -2.0, 1.5, 0.0],
        },
        CouetteScheme::FirstOrder | CouetteScheme::SecondOrder => CouetteRow {
            value: m[2] - m[1],
            weights: [0.0, -1.0, 1.0, 0.0],
        },
        CouetteScheme::Limited => {
            let (plus, dp) = limited_face(m[1], m[2], m[3]);
            let (minus, dm) = if i >= 2 {
                limited_face(m[0], m[1], m[2])
            } else {
                (m[1], [0.0, 1.0, 0.0])
            };
            CouetteRow {
                value: plus - minus,
                weights: [-dm[0], dp[0] - dm[1], dp[1] - dm[2], dp[2]],
            }
        }
    }
}

/// A nominal weight of a row's own node in its Couette difference (1 first order, 1.5
/// second order and limited from the third node on): a state-independent scale, for row
/// scalings that must not jump when the limiter switches.
pub(super) fn couette_self_weight(scheme: CouetteScheme, i: usize) -> f64 {
    match scheme {
        CouetteScheme::SecondOrder | CouetteScheme::Limited if i >= 2 => 1.5,
        _ => 1.0,
    }
}

/// The film mass carried through the face between nodes i and i+1 by the scheme, from
/// `upstream = m(i-1)` (`None` at the inlet node), `node = m(i)` and `downstream = m(i+1)`:
/// first order `m(i)`; second order `1.5 m(i) - 0.5 m(i-1)`, and the mean of the two nodes
/// at the inlet face; limited as [`couette_row`] differences it (`m(i)` at the inlet face).
pub(super) fn face_mass(
    scheme: CouetteScheme,
    upstream: Option<f64>,
    node: f64,
    downstream: f64,
) -> f64 {
    match (scheme, upstream) {
        (CouetteScheme::FirstOrder, _) => node,
        (CouetteScheme::SecondOrder, Some(up)) => 1.5 * node - 0.5 * up,
        (CouetteScheme::SecondOrder, None) => 0.5 * (node + downstream),
        (CouetteScheme::Limited, Some(up)) => limited_face(up, node, downstream).0,
        (CouetteScheme::Limited, None) => node,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The limited row is conservative: the sum of its rows telescopes to the difference of
    /// the outer faces, which are [`face_mass`]'s.
    #[test]
    fn limited_rows_telescope_to_the_outer_faces() {
        let m: Vec<f64> = (0..40)
            .map(|i| {
                let x = i as f64 * 0.3;
                (x.sin() + 0.3 * (3.1 * x).cos()).abs() + if i > 25 { 2.0 } else { 0.0 }
            })
            .collect();
        let n = m.len();
        let row = |i: usize| {
            let mm2 = if i >= 2 { m[i - 2] } else { 0.0 };
            couette_row(CouetteScheme::Limited, i, [mm2, m[i - 1], m[i], m[i + 1]]).value
        };
        let sum: f64 = (1..n - 1).map(row).sum();
        let outer = face_mass(CouetteScheme::Limited, Some(m[n - 3]), m[n - 2], m[n - 1])
            - face_mass(CouetteScheme::Limited, None, m[0], m[1]);
        assert!((sum - outer).abs() < 1e-12, "{sum} vs {outer}");
    }

    /// On a smooth profile the limited difference is second order: its error against the
    /// exact derivative falls by about 4 per halving of the spacing (away from extrema), the
    /// first-order one's by 2.
    #[test]
    fn limited_difference_is_second_order_on_a_smooth_profile() {
        let error = |scheme: CouetteScheme, dx: f64| {
            // m = exp(x) on x = 0.5 (monotone, no extremum), the row at node i = 10.
            let x = |k: f64| 0.5 + (k - 10.0) * dx;
            let m = [x(8.0).exp(), x(9.0).exp(), x(10.0).exp(), x(11.0).exp()];
            (couette_row(scheme, 10, m).value / dx - 0.5f64.exp()).abs()
        };
        for (scheme, order) in [
            (CouetteScheme::Limited, 2.0),
            (CouetteScheme::SecondOrder, 2.0),
            (CouetteScheme::FirstOrder, 1.0),
        ] {
            let ratio = error(scheme, 0.02) / error(scheme, 0.01);
            let observed = ratio.log2();
            assert!(
                (observed - order).abs() < 0.1,
                "{scheme:?}: observed order {observed:.3}, expected {order}"
            );
        }
    }

    /// The weights are the derivatives of the value (central differences), including at the
    /// first interior node, where the limiter is active on one side only, and inside the
    /// flat ramp (differences of 1e-7 of the mass, where the central difference's step must
    /// be 1e-9 and round-off limits it to about 1e-6).
    #[test]
    fn limited_weights_are_the_derivatives_of_the_value() {
        for (i, m, step, tolerance) in [
            (5, [1.0, 1.3, 1.9, 2.0], 1e-7, 1e-7),
            (5, [1.0, 1.3, 1.2, 2.0], 1e-7, 1e-7),
            (1, [0.0, 0.4, 0.7, 1.6], 1e-7, 1e-7),
            (3, [2.0, 0.1, 0.3, 0.35], 1e-7, 1e-7),
            (4, [1.0, 1.0 + 1e-7, 1.0 + 2.5e-7, 1.0 + 3e-7], 1e-9, 1e-5),
        ] {
            let r = couette_row(CouetteScheme::Limited, i, m);
            for q in 0..4 {
                let (mut mp, mut mm) = (m, m);
                mp[q] += step;
                mm[q] -= step;
                let fd = (couette_row(CouetteScheme::Limited, i, mp).value
                    - couette_row(CouetteScheme::Limited, i, mm).value)
                    / (2.0 * step);
                assert!(
                    (fd - r.weights[q]).abs() < tolerance * (1.0 + r.weights[q].abs()),
                    "row {i} {m:?}: weight {q} {} vs {fd}",
                    r.weights[q]
                );
            }
        }
    }

    /// The scheme does not depend on the unit of the mass: rows of masses scaled by 1e-4
    /// (kg/m^2 against Hertzian units) are the rows scaled by 1e-4, inside the flat ramp too.
    #[test]
    fn limited_rows_are_unit_free() {
        for m in [
            [1.0, 1.2, 1.3, 1.5],
            [1.0, 1.0 + 1e-7, 1.0 + 2.5e-7, 1.0 + 3e-7],
        ] {
            let r = couette_row(CouetteScheme::Limited, 5, m);
            let scaled = couette_row(CouetteScheme::Limited, 5, m.map(|v| 1e-4 * v));
            // Round-off of differences of masses near 1: 1e-15 of the mass.
            let err = (scaled.value - 1e-4 * r.value).abs() / 1e-4;
            assert!(err < 1e-15, "{m:?}: {err:.2e}");
        }
    }

    /// A step of the film mass carried by the rows (explicit Euler, Courant number 0.4,
    /// 60 steps) gains no new extrema with the limited scheme (total variation
    /// diminishing): it stays within [0, 1] to round-off, where the second-order upwind
    /// rows overshoot by more than 5 %.
    #[test]
    fn limited_transport_of_a_step_gains_no_new_extrema() {
        let n = 80;
        for (scheme, bounded) in [
            (CouetteScheme::Limited, true),
            (CouetteScheme::SecondOrder, false),
        ] {
            let mut m: Vec<f64> = (0..n).map(|i| if i < 10 { 1.0 } else { 0.0 }).collect();
            let mut worst = 0.0f64;
            for _ in 0..60 {
                let old = m.clone();
                for i in 1..n - 1 {
                    let mm2 = if i >= 2 { old[i - 2] } else { 0.0 };
                    let row = couette_row(scheme, i, [mm2, old[i - 1], old[i], old[i + 1]]);
                    m[i] = old[i] - 0.4 * row.value;
                }
                for &v in &m {
                    worst = worst.max(v - 1.0).max(-v);
                }
            }
            // The front has moved about 24 nodes: the test sees a transported step.
            assert!(
                m[30] > 0.5 && m[40] < 0.5,
                "{scheme:?}: front at the wrong place"
            );
            if bounded {
                assert!(worst < 1e-12, "{scheme:?}: out of [0, 1] by {worst:.3e}");
            } else {
                assert!(
                    worst > 0.05,
                    "{scheme:?}: expected an overshoot, got {worst:.3e}"
                );
            }
        }
    }
}
