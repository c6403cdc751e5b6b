//! Closed-form references: Hertz contact and EHL film-thickness regression formulas.
//!
//! Conventions (all SI): reduced modulus `E'` with `2/E' = (1 - nu1^2)/E1 + (1 - nu2^2)/E2`;
//! reduced radius `1/R = 1/R1 + 1/R2`; entrainment (mean) speed `u = (u1 + u2)/2`; ambient
//! viscosity `eta0`; pressure–viscosity coefficient `alpha`. Line-contact groups:
//! `W = w'/(E' R)` (w' load per unit length), `U = eta0 u/(E' R)`, `G = alpha E'`.
//! Moes groups: `M = W (2U)^(-1/2)`, `L = G (2U)^(1/4)`, `H_Moes = (h/R) (2U)^(-1/2)`.
//!
//! Sources: Dowson & Higginson, *Elasto-hydrodynamic lubrication* (1977), `H_min = 2.65 U^0.70
//! G^0.54 W^-0.13`; Pan & Hamrock, ASME J. Tribol. 111 (1989) 246–251; Moes, *Optimum similarity
//! analysis with applications to EHL* (Wear 159, 1992) in the form given by Venner & Lubrecht,
//! *Multilevel methods in lubrication* (2000); Hamrock & Dowson, ASME J. Lubr. Technol. 99 (1977)
//! 264–276; Hertz line and point contact after Johnson, *Contact mechanics* (1985).

use std::f64::consts::PI;

use crate::error::{CimtError, Result};

/// Inputs of a lubricated line contact (per unit face width).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineFilmInputs {
    /// Load per unit length w', N/m.
    pub load_per_length: f64,
    /// Reduced radius R, m.
    pub radius: f64,
    /// Entrainment (mean) speed u = (u1 + u2)/2, m/s.
    pub entrainment_speed: f64,
    /// Reduced modulus E', Pa.
    pub e_reduced: f64,
    /// Ambient viscosity eta0, Pa s.
    pub eta0: f64,
    /// Pressure–viscosity coefficient alpha, 1/Pa.
    pub alpha: f64,
}

fn check(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(CimtError::invalid(field, v, "must be finite and > 0"))
    }
}

impl LineFilmInputs {
    /// Checks that every input is finite and positive.
    pub fn validate(&self) -> Result<()> {
        check("load_per_length", self.load_per_length)?;
        check("radius", self.radius)?;
        check("entrainment_speed", self.entrainment_speed)?;
        check("e_reduced", self.e_reduced)?;
        check("eta0", self.eta0)?;
        check("alpha", self.alpha)
    }
    /// Load group W = w'/(E' R), dimensionless.
    pub fn w(&self) -> f64 {
        self.load_per_length / (self.e_reduced * self.radius)
    }
    /// Speed group U = eta0 u/(E' R), dimensionless.
    pub fn u(&self) -> f64 {
        self.eta0 * self.entrainment_speed / (self.e_reduced * self.radius)
    }
    /// Material group G = alpha E', dimensionless.
    pub fn g(&self) -> f64 {
        self.alpha * self.e_reduced
    }
    /// Moes load parameter M = W (2U)^(-1/2).
    pub fn moes_m(&self) -> f64 {
        self.w() / (2.0 * self.u()).sqrt()
    }
    /// Moes material parameter L = G (2U)^(1/4).
    pub fn moes_l(&self) -> f64 {
        self.g() * (2.0 * self.u()).powf(0.25)
    }
}

/// Dowson–Higginson (1977) minimum film thickness of a line contact, m:
/// `h_min / R = 2.65 U^0.70 G^0.54 W^-0.13`.
pub fn dowson_higginson_line_min(c: &LineFilmInputs) -> f64 {
    2.65 * c.u().powf(0.70) * c.g().powf(0.54) * c.w().powf(-0.13) * c.radius
}

/// Pan–Hamrock (1989) central film thickness of a line contact, m:
/// `h_c / R = 2.922 W^-0.166 U^0.692 G^0.470`.
pub fn pan_hamrock_line_central(c: &LineFilmInputs) -> f64 {
    2.922 * c.w().powf(-0.166) * c.u().powf(0.692) * c.g().powf(0.470) * c.radius
}

/// Pan–Hamrock (1989) minimum film thickness of a line contact, m:
/// `h_min / R = 1.714 W^-0.128 U^0.694 G^0.568`.
pub fn pan_hamrock_line_min(c: &LineFilmInputs) -> f64 {
    1.714 * c.w().powf(-0.128) * c.u().powf(0.694) * c.g().powf(0.568) * c.radius
}

/// Moes (1992) central film thickness of a line contact, m, from the asymptotes
/// `H_RI = 3 M^-1` (rigid–isoviscous), `H_EI = 2.621 M^-1/5` (elastic–isoviscous),
/// `H_RP = 1.287 L^2/3` (rigid–piezoviscous), `H_EP = 1.311 M^-1/8 L^3/4` (elastic–piezoviscous):
/// `H = [ (H_RI^(7/3) + H_EI^(7/3))^(3s/7) + (H_RP^(-7/2) + H_EP^(-7/2))^(-2s/7) ]^(1/s)`,
/// `s = (7 + 8 exp(-2 H_EI / H_RI)) / 5`, and `h_c = H R (2U)^(1/2)`.
pub fn moes_line_central(c: &LineFilmInputs) -> f64 {
    let m = c.moes_m();
    let l = c.moes_l();
    moes_line_central_dimensionless(m, l) * c.radius * (2.0 * c.u()).sqrt()
}

/// The Moes central film `H = (h_c/R)(2U)^(-1/2)` as a function of M and L (see
/// [`moes_line_central`]).
pub fn moes_line_central_dimensionless(m: f64, l: f64) -> f64 {
    let h_ri = 3.0 / m;
    let h_ei = 2.621 * m.powf(-0.2);
    let h_rp = 1.287 * l.powf(2.0 / 3.0);
    let h_ep = 1.311 * m.powf(-0.125) * l.powf(0.75);
    let s = (7.0 + 8.0 * (-2.0 * h_ei / h_ri).exp()) / 5.0;
    let a = (h_ri.powf(7.0 / 3.0) + h_ei.powf(7.0 / 3.0)).powf(3.0 * s / 7.0);
    let b = (h_rp.powf(-3.5) + h_ep.powf(-3.5)).powf(-2.0 * s / 7.0);
    (a + b).powf(1.0 / s)
}

/// Inputs of a lubricated elliptical point contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointFilmInputs {
    /// Normal load F, N.
    pub load: f64,
    /// Reduced radius in the rolling direction R_x, m.
    pub radius_x: f64,
    /// Reduced radius across the rolling direction R_y, m (R_y >= R_x for the formulas' fit).
    pub radius_y: f64,
    /// Entrainment (mean) speed u, m/s.
    pub entrainment_speed: f64,
    /// Reduced modulus E', Pa.
    pub e_reduced: f64,
    /// Ambient viscosity eta0, Pa s.
    pub eta0: f64,
    /// Pressure–viscosity coefficient alpha, 1/Pa.
    pub alpha: f64,
}

impl PointFilmInputs {
    /// Ellipticity parameter `k = a/b` of the Hertz contact ellipse (`a` the semi-axis across,
    /// `b` along the rolling direction), dimensionless: the exact Hertz value from
    /// [`hertz_ellipticity`], so `k = 1` for a circular contact. This is the `k` of the
    /// Hamrock–Dowson fit, which covered `k = 1` (ball on plate) to 8; their simplified
    /// `1.03 (R_y/R_x)^0.64` (and Hamrock–Brewe's `1.0339 (R_y/R_x)^0.636`) gives 1.03–1.034
    /// for a circle, which would raise the formulas' `h_min` by 2.3 % and `h_c` by 1 %.
    pub fn ellipticity(&self) -> f64 {
        hertz_ellipticity(self.radius_y / self.radius_x)
    }
    fn groups(&self) -> (f64, f64, f64) {
        let w = self.load / (self.e_reduced * self.radius_x * self.radius_x);
        let u = self.eta0 * self.entrainment_speed / (self.e_reduced * self.radius_x);
        (w, u, self.alpha * self.e_reduced)
    }
}

/// The arithmetic–geometric mean form of the complete elliptic integrals of parameter
/// `m = e^2` in `[0, 1)`, given as `m` and `sqrt(1 - m)` (to keep precision near `m = 1`):
/// returns `(K(m), S)` with `E(m) = K(m) (1 - S)`, `S = sum_n 2^(n-1) c_n^2`, `c_0^2 = m`
/// (Abramowitz & Stegun 17.6). `S` keeps `K - E = K S` free of cancellation at small `m`.
fn elliptic_agm(m: f64, sqrt_one_minus_m: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0f64, sqrt_one_minus_m);
    let mut weight = 0.5;
    let mut sum = weight * m;
    for _ in 0..60 {
        let c = 0.5 * (a - b);
        let (an, bn) = (0.5 * (a + b), (a * b).sqrt());
        weight *= 2.0;
        sum += weight * c * c;
        a = an;
        b = bn;
        if c.abs() <= 1e-17 * a {
            break;
        }
    }
    (PI / (2.0 * a), sum)
}

/// Complete elliptic integrals of the first and second kind `(K(m), E(m))` (see
/// [`elliptic_agm`]).
#[cfg(test)]
fn complete_elliptic_integrals(m: f64, sqrt_one_minus_m: f64) -> (f64, f64) {
    let (k, s) = elliptic_agm(m, sqrt_one_minus_m);
    (k, k * (1.0 - s))
}

/// Radius ratio `R_y/R_x` of the Hertz contact with ellipticity `k = a/b >= 1`:
/// `R_y/R_x = (k^2 E(e) - K(e)) / (K(e) - E(e))`, `e^2 = 1 - 1/k^2` (Johnson, *Contact
/// mechanics*, 1985, Eq. 4.39 with the principal relative curvatures `1/(2 R_x)`, `1/(2 R_y)`),
/// evaluated as `k^2 (m - S)/S` (with `k^2 - 1 = k^2 m`, `E = K (1 - S)`).
fn hertz_radius_ratio(k: f64) -> f64 {
    if k <= 1.0 {
        return 1.0;
    }
    let m = (k - 1.0) * (k + 1.0) / (k * k);
    let (_, s) = elliptic_agm(m, 1.0 / k);
    k * k * (m - s) / s
}

/// Ellipticity `k = a/b` of the Hertz contact ellipse for the radius ratio `R_y/R_x`
/// (dimensionless, `a` the semi-axis across and `b` along x): the root of
/// `R_y/R_x = (k^2 E(e) - K(e)) / (K(e) - E(e))`, `e^2 = 1 - 1/k^2`; `k = 1` for a circle and
/// `k(1/r) = 1/k(r)`. Non-finite or non-positive ratios give `f64::NAN`.
pub fn hertz_ellipticity(radius_ratio: f64) -> f64 {
    if !(radius_ratio.is_finite() && radius_ratio > 0.0) {
        return f64::NAN;
    }
    if radius_ratio < 1.0 {
        return 1.0 / hertz_ellipticity(1.0 / radius_ratio);
    }
    if radius_ratio == 1.0 {
        return 1.0;
    }
    // Bracket in ln k, then bisect (the ratio grows monotonically with k).
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    while hertz_radius_ratio(hi.exp()) < radius_ratio && hi < 700.0 {
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if hertz_radius_ratio(mid.exp()) < radius_ratio {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    (0.5 * (lo + hi)).exp()
}

/// Hamrock–Dowson (1977) central film thickness of a point contact, m:
/// `h_c / R_x = 2.69 U^0.67 G^0.53 W^-0.067 (1 - 0.61 e^(-0.73 k))`, `W = F/(E' R_x^2)`,
/// `U = eta0 u/(E' R_x)` with the mean speed `u`, `G = alpha E'`, `k = a/b`
/// ([`PointFilmInputs::ellipticity`]). Their numerical solutions behind the fit used an
/// exponential (Barus) viscosity `eta0 exp(alpha p)` and the Dowson–Higginson density, so a
/// like-for-like check uses a Barus lubricant: a Roelands oil with the same ambient `alpha`
/// is less viscous at pressure (about 4 % thinner central film in tests/suite/lubrication_area.rs).
pub fn hamrock_dowson_point_central(c: &PointFilmInputs) -> f64 {
    let (w, u, g) = c.groups();
    let k = c.ellipticity();
    2.69 * u.powf(0.67)
        * g.powf(0.53)
        * w.powf(-0.067)
        * (1.0 - 0.61 * (-0.73 * k).exp())
        * c.radius_x
}

/// Hamrock–Dowson (1977) minimum film thickness of a point contact, m:
/// `h_min / R_x = 3.63 U^0.68 G^0.49 W^-0.073 (1 - e^(-0.68 k))` (groups and `k` as in
/// [`hamrock_dowson_point_central`]). With the central formula it implies a nearly constant
/// `h_c/h_min` (1.68–1.71 for the circular contacts of tests/suite/lubrication_area.rs), whereas
/// accurate numerical solutions give a ratio that grows with the Moes load parameter M
/// (Šperka, Křupka & Hartl, *Lubricants* 6 (2018) 80: from 1 to more than 3 with M and L), so
/// this formula is only an estimate of the side-lobe minimum: for a circular contact with a
/// Barus oil it is 10–14 % below this crate's area solver at M ≈ 9–18, 5–10 % above it at
/// M ≈ 64–70 and 40 % above it at M ≈ 255 (Moes `M = W (2U)^(-3/4)`; the central formula
/// stays within 6 % over that range). The multigrid program of Venner & Lubrecht (2000) gives
/// the same films to 0.1 % (tests/suite/lubrication_area.rs).
pub fn hamrock_dowson_point_min(c: &PointFilmInputs) -> f64 {
    let (w, u, g) = c.groups();
    let k = c.ellipticity();
    3.63 * u.powf(0.68) * g.powf(0.49) * w.powf(-0.073) * (1.0 - (-0.68 * k).exp()) * c.radius_x
}

/// Hertz contact of two cylinders (plane strain).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzLine {
    /// Half-width b = sqrt(8 w' R / (pi E')), m.
    pub half_width: f64,
    /// Maximum pressure p_H = 2 w' / (pi b) = sqrt(w' E' / (2 pi R)), Pa.
    pub max_pressure: f64,
}

/// Hertz line contact from the load per unit length w' (N/m), reduced radius R (m) and reduced
/// modulus E' (Pa); pressure `p(x) = p_H sqrt(1 - x^2/b^2)`.
pub fn hertz_line(load_per_length: f64, radius: f64, e_reduced: f64) -> Result<HertzLine> {
    check("load_per_length", load_per_length)?;
    check("radius", radius)?;
    check("e_reduced", e_reduced)?;
    let b = (8.0 * load_per_length * radius / (PI * e_reduced)).sqrt();
    Ok(HertzLine {
        half_width: b,
        max_pressure: 2.0 * load_per_length / (PI * b),
    })
}

/// Hertz contact of two spheres (circular contact).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzPoint {
    /// Contact radius a = (3 F R / (2 E'))^(1/3), m.
    pub radius: f64,
    /// Maximum pressure p_0 = 3 F / (2 pi a^2), Pa.
    pub max_pressure: f64,
}

/// Hertz circular contact from the load F (N), reduced radius R (m) and reduced modulus E' (Pa).
pub fn hertz_point(load: f64, radius: f64, e_reduced: f64) -> Result<HertzPoint> {
    check("load", load)?;
    check("radius", radius)?;
    check("e_reduced", e_reduced)?;
    let a = (3.0 * load * radius / (2.0 * e_reduced)).cbrt();
    Ok(HertzPoint {
        radius: a,
        max_pressure: 3.0 * load / (2.0 * PI * a * a),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_case() -> LineFilmInputs {
        LineFilmInputs {
            load_per_length: 1.95e5,
            radius: 11.4e-3,
            entrainment_speed: 2.18,
            e_reduced: 229e9,
            eta0: 0.1,
            alpha: 2.669e-8,
        }
    }

    #[test]
    fn hertz_paper_case() {
        let h = hertz_line(1.95e5, 11.4e-3, 229e9).unwrap();
        assert!((h.half_width - 157e-6).abs() < 1.5e-6, "{}", h.half_width);
        assert!((h.max_pressure - 788e6).abs() < 8e6, "{}", h.max_pressure);
        // Load balance of the semi-ellipse: pi/2 p_H b = w'.
        assert!((PI / 2.0 * h.max_pressure * h.half_width / 1.95e5 - 1.0).abs() < 1e-12);
        let hp = hertz_point(100.0, 0.01, 2.2e11).unwrap();
        assert!((2.0 / 3.0 * PI * hp.radius.powi(2) * hp.max_pressure / 100.0 - 1.0).abs() < 1e-12);
        assert!(hertz_line(-1.0, 1.0, 1.0).is_err());
    }

    #[test]
    fn moes_groups_and_film_of_paper_case() {
        let c = paper_case();
        assert!((c.moes_m() - 5.8).abs() < 0.2, "M {}", c.moes_m());
        assert!((c.moes_l() - 22.0).abs() < 0.5, "L {}", c.moes_l());
        let hc = pan_hamrock_line_central(&c);
        assert!(hc > 0.95e-6 && hc < 1.1e-6, "{hc}");
        let hm = pan_hamrock_line_min(&c);
        assert!(hm < hc && hm > 0.6e-6, "{hm}");
        let hmoes = moes_line_central(&c);
        assert!(hmoes > 1.0e-6 && hmoes < 1.5e-6, "{hmoes}");
        let hdh = dowson_higginson_line_min(&c);
        assert!(hdh > 0.6e-6 && hdh < 1.2e-6, "{hdh}");
    }

    #[test]
    fn moes_asymptotes() {
        // Rigid isoviscous limit (small M, L = 0): H -> 3/M.
        let h = moes_line_central_dimensionless(0.01, 1e-9);
        assert!((h * 0.01 / 3.0 - 1.0).abs() < 1e-3, "{h}");
        // Elastic piezoviscous limit (large M, large L): H -> H_EP.
        let (m, l) = (1e4, 20.0);
        let h = moes_line_central_dimensionless(m, l);
        let hep = 1.311 * m.powf(-0.125) * l.powf(0.75);
        assert!((h / hep - 1.0).abs() < 0.05, "{h} vs {hep}");
    }

    #[test]
    fn point_contact_ordering() {
        let c = PointFilmInputs {
            load: 100.0,
            radius_x: 0.01,
            radius_y: 0.01,
            entrainment_speed: 1.0,
            e_reduced: 2.2e11,
            eta0: 0.1,
            alpha: 2e-8,
        };
        assert_eq!(c.ellipticity(), 1.0);
        let hc = hamrock_dowson_point_central(&c);
        let hm = hamrock_dowson_point_min(&c);
        assert!(hm < hc && hm > 0.4 * hc, "{hc} {hm}");
        assert!(hc > 1e-7 && hc < 1e-5);
    }

    #[test]
    fn elliptic_integrals_and_hertz_ellipticity() {
        // Abramowitz & Stegun Table 17.1: K(1/2) = 1.854074677301372, E(1/2) = 1.350643881047675.
        let (k, e) = complete_elliptic_integrals(0.5, 0.5f64.sqrt());
        assert!((k - 1.854074677301372).abs() < 1e-13, "{k}");
        assert!((e - 1.350643881047675).abs() < 1e-13, "{e}");
        let (k0, e0) = complete_elliptic_integrals(0.0, 1.0);
        assert!((k0 - PI / 2.0).abs() < 1e-15 && (e0 - PI / 2.0).abs() < 1e-15);
        // k = 2: e^2 = 3/4, R_y/R_x = (4 E - K)/(K - E) with A&S K(3/4) = 2.156515647499643,
        // E(3/4) = 1.211056027568459.
        let (k75, e75) = (2.156515647499643, 1.211056027568459);
        let r2 = (4.0 * e75 - k75) / (k75 - e75);
        assert!(
            (hertz_ellipticity(r2) - 2.0).abs() < 1e-9,
            "{}",
            hertz_ellipticity(r2)
        );
        assert_eq!(hertz_ellipticity(1.0), 1.0);
        assert!((hertz_ellipticity(1.0 + 1e-9) - 1.0).abs() < 1e-9);
        for r in [1.5, 3.0, 10.0, 30.0] {
            let k = hertz_ellipticity(r);
            // Inverse symmetry and the Hamrock–Brewe approximation (within 3.5 % for 1..30).
            assert!((hertz_ellipticity(1.0 / r) * k - 1.0).abs() < 1e-12);
            let approx = 1.0339 * r.powf(0.636);
            assert!((approx / k - 1.0).abs() < 0.035, "r {r}: k {k} vs {approx}");
        }
        assert!(hertz_ellipticity(0.0).is_nan() && hertz_ellipticity(f64::NAN).is_nan());
    }
}
