//! Time-varying mesh stiffness by the potential energy method.
//!
//! Per tooth pair (`docs/model.md` §3):
//! `1/k = 1/k_h + sum_{teeth} (1/k_b + 1/k_s + 1/k_a + 1/k_f)`.
//!
//! * Hertzian (Yang & Sun 1985): `k_h = pi L / (2 [(1 - nu1^2)/E1 + (1 - nu2^2)/E2])`, which is
//!   `pi E L / (4 (1 - nu^2))` for equal materials.
//! * Bending, shear and axial compression (Yang & Lin 1987; Tian 2004; Chen & Shao 2011): the
//!   tooth is a cantilever on its centre line `X` (distance from the gear centre), of half
//!   thickness `h(X)`, loaded at the contact point `(X_c, h_c)` by the normal force along the LOA,
//!   which makes the angle `alpha_m` with the normal to the centre line:
//!   `1/k_b = ∫ [cos(alpha_m)(X_c - X) - h_c sin(alpha_m)]^2 / (E I) dX`, `I = (2h)^3 L / 12`,
//!   `1/k_s = ∫ 1.2 cos^2(alpha_m) / (G A) dX`, `1/k_a = ∫ sin^2(alpha_m) / (E A) dX`, `A = 2 h L`,
//!   from the root circle to the load point. The involute part is parametrized by the roll
//!   angle `t` (`r = r_b sqrt(1 + t^2)`, polar angle from the centre line
//!   `psi = beta_b - (t - atan t)`), in which the integrand is smooth. If the root circle lies
//!   below the base circle, the part between them is a straight (rectangular) section of the
//!   base-circle thickness (Wan et al. 2014; Ma et al. 2016).
//!   For a contact at roll angle `t_c`, `alpha_m = t_c - beta_b`.
//! * Fillet foundation (Sainsot, Velex & Duverger 2004, J. Mech. Des. 126):
//!   `1/k_f = cos^2(alpha_m)/(E L) {L* (u_f/S_f)^2 + M* (u_f/S_f) + P* (1 + Q* tan^2 alpha_m)}`,
//!   with `X_i(h_f, theta_f) = A_i/theta_f^2 + B_i h_f^2 + C_i h_f/theta_f + D_i/theta_f + E_i h_f + F_i`,
//!   `h_f = r_f / r_int`, `S_f = 2 r_f theta_f` (`theta_f` the half tooth angle at the root circle),
//!   `u_f` the distance from the root circle to where the load line crosses the centre line.
//!
//! Quadrature: Gauss–Legendre with [`DEFAULT_QUADRATURE_POINTS`] points on each segment
//! (straight part, involute part); the tests show the relative error against 256 points is below
//! 1e-9.

use super::geometry::{GearPair, half_tooth_angle_base};
use serde::Serialize;

/// Gauss–Legendre points per integration segment used by default.
pub const DEFAULT_QUADRATURE_POINTS: usize = 16;

/// Sainsot et al. (2004) coefficients `[A, B, C, D, E, F]` for `L*`, `M*`, `P*`, `Q*`.
pub const SAINSOT_COEFFS: [[f64; 6]; 4] = [
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
    [
        -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904,
    ],
];

/// Gauss–Legendre nodes and weights on [-1, 1] (Newton on the Legendre recurrence).
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    let nf = n as f64;
    for i in 0..n.div_ceil(2) {
        let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            if n == 1 {
                p0 = 1.0;
                p1 = z;
            }
            dp = nf * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        w[n - 1 - i] = w[i];
    }
    (x, w)
}

/// Compliance contributions of one tooth pair at one contact position (m/N each).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairCompliance {
    /// Hertzian compliance `1/k_h`.
    pub hertz: f64,
    /// Bending compliance of `[pinion tooth, wheel tooth]`.
    pub bending: [f64; 2],
    /// Shear compliance `[pinion, wheel]`.
    pub shear: [f64; 2],
    /// Axial-compression compliance `[pinion, wheel]`.
    pub axial: [f64; 2],
    /// Fillet-foundation compliance `[pinion, wheel]`.
    pub fillet: [f64; 2],
}

impl PairCompliance {
    /// Total compliance (m/N).
    pub fn total(&self) -> f64 {
        self.hertz
            + (0..2)
                .map(|i| self.bending[i] + self.shear[i] + self.axial[i] + self.fillet[i])
                .sum::<f64>()
    }
    /// Pair stiffness `1 / total` (N/m).
    pub fn stiffness(&self) -> f64 {
        1.0 / self.total()
    }
}

/// One tooth's geometry for the potential-energy integrals.
#[derive(Debug, Clone, Copy)]
struct Tooth {
    rb: f64,
    rf: f64,
    beta_b: f64,
    e: f64,
    g: f64,
    h_f: f64,
}

impl Tooth {
    fn psi(&self, t: f64) -> f64 {
        self.beta_b - (t - t.atan())
    }
    /// Centre-line coordinate and half thickness on the involute at roll angle t.
    fn xy(&self, t: f64) -> (f64, f64) {
        let r = self.rb * (1.0 + t * t).sqrt();
        let p = self.psi(t);
        (r * p.cos(), r * p.sin())
    }
    /// dX/dt on the involute.
    fn dx_dt(&self, t: f64) -> f64 {
        let q = (1.0 + t * t).sqrt();
        let r = self.rb * q;
        let drdt = self.rb * t / q;
        let dpsi = -t * t / (1.0 + t * t);
        let p = self.psi(t);
        drdt * p.cos() - r * p.sin() * dpsi
    }
    /// Roll angle at which the involute starts (0 if the root circle is below the base circle).
    fn t_start(&self) -> f64 {
        if self.rf <= self.rb {
            0.0
        } else {
            ((self.rf / self.rb).powi(2) - 1.0).sqrt()
        }
    }
    /// Bending, shear, axial and fillet compliances per unit face width times L (i.e. the
    /// compliance for L = 1 m) at contact roll angle `tc`, with `n` Gauss points per segment.
    fn compliance(&self, tc: f64, n_nodes: &(Vec<f64>, Vec<f64>)) -> [f64; 4] {
        let (gx, gw) = n_nodes;
        let am = tc - self.beta_b;
        let (ca, sa) = (am.cos(), am.sin());
        let (xc, hc) = self.xy(tc);
        let e = self.e;
        let g = self.g;
        let mut kb = 0.0;
        let mut ks = 0.0;
        let mut ka = 0.0;
        let mut add = |x: f64, h: f64, wdx: f64| {
            let area = 2.0 * h; // per unit width
            let inertia = (2.0 * h).powi(3) / 12.0;
            let m = ca * (xc - x) - hc * sa;
            kb += wdx * m * m / (e * inertia);
            ks += wdx * 1.2 * ca * ca / (g * area);
            ka += wdx * sa * sa / (e * area);
        };
        let t0 = self.t_start();
        // Straight part between root circle and base circle.
        let theta_f = if self.rf < self.rb {
            let hb = self.rb * self.beta_b.sin();
            let xb = self.rb * self.beta_b.cos();
            let xf = (self.rf * self.rf - hb * hb).max(0.0).sqrt();
            let half = 0.5 * (xb - xf);
            let mid = 0.5 * (xb + xf);
            for (xi, wi) in gx.iter().zip(gw) {
                add(mid + half * xi, hb, wi * half);
            }
            (hb / self.rf).asin()
        } else {
            self.psi(t0)
        };
        // Involute part from t0 to tc.
        if tc > t0 {
            let half = 0.5 * (tc - t0);
            let mid = 0.5 * (tc + t0);
            for (xi, wi) in gx.iter().zip(gw) {
                let t = mid + half * xi;
                let (x, h) = self.xy(t);
                add(x, h, wi * half * self.dx_dt(t));
            }
        }
        // Fillet foundation (Sainsot et al. 2004).
        let c = &SAINSOT_COEFFS;
        let hf = self.h_f;
        let xs: Vec<f64> = c
            .iter()
            .map(|r| {
                r[0] / (theta_f * theta_f)
                    + r[1] * hf * hf
                    + r[2] * hf / theta_f
                    + r[3] / theta_f
                    + r[4] * hf
                    + r[5]
            })
            .collect();
        let (l, m, p, q) = (xs[0], xs[1], xs[2], xs[3]);
        let x_int = xc - hc * am.tan();
        let uf = x_int - self.rf;
        let sf = 2.0 * self.rf * theta_f;
        let ratio = uf / sf;
        let kf = ca * ca / e * (l * ratio * ratio + m * ratio + p * (1.0 + q * am.tan().powi(2)));
        [kb, ks, ka, kf]
    }
}

/// Potential-energy mesh stiffness calculator for a gear pair (quadrature nodes built once).
#[derive(Debug, Clone)]
pub struct MeshStiffness {
    teeth: [Tooth; 2],
    face_width: f64,
    hertz_compliance: f64,
    tan_w: f64,
    nodes: (Vec<f64>, Vec<f64>),
    /// Gauss–Legendre points per segment.
    pub quadrature_points: usize,
}

impl MeshStiffness {
    /// Builds the calculator with `quadrature_points` Gauss–Legendre points per segment.
    pub fn new(pair: &GearPair, quadrature_points: usize) -> Self {
        let spec = &pair.spec;
        let alpha = spec.pressure_angle;
        let teeth = [0usize, 1].map(|i| {
            let e = spec.youngs_modulus[i];
            let nu = spec.poisson[i];
            Tooth {
                rb: pair.base_radius[i],
                rf: pair.root_radius[i],
                beta_b: half_tooth_angle_base(spec.teeth[i] as f64, spec.profile_shift[i], alpha),
                e,
                g: e / (2.0 * (1.0 + nu)),
                h_f: pair.root_radius[i] / spec.bore_radius_of(i),
            }
        });
        let l = spec.face_width;
        let comb = (1.0 - spec.poisson[0].powi(2)) / spec.youngs_modulus[0]
            + (1.0 - spec.poisson[1].powi(2)) / spec.youngs_modulus[1];
        let kh = std::f64::consts::PI * l / (2.0 * comb);
        MeshStiffness {
            teeth,
            face_width: l,
            hertz_compliance: 1.0 / kh,
            tan_w: pair.working_pressure_angle.tan(),
            nodes: gauss_legendre(quadrature_points.max(1)),
            quadrature_points: quadrature_points.max(1),
        }
    }

    /// Compliance contributions of one tooth pair in contact at LOA position `s` (m).
    pub fn pair_compliance(&self, s: f64) -> PairCompliance {
        let rho = [
            self.teeth[0].rb * self.tan_w + s,
            self.teeth[1].rb * self.tan_w - s,
        ];
        let mut out = PairCompliance {
            hertz: self.hertz_compliance,
            bending: [0.0; 2],
            shear: [0.0; 2],
            axial: [0.0; 2],
            fillet: [0.0; 2],
        };
        for i in 0..2 {
            let tc = rho[i] / self.teeth[i].rb;
            let c = self.teeth[i].compliance(tc, &self.nodes);
            out.bending[i] = c[0] / self.face_width;
            out.shear[i] = c[1] / self.face_width;
            out.axial[i] = c[2] / self.face_width;
            out.fillet[i] = c[3] / self.face_width;
        }
        out
    }

    /// Single-pair stiffness at LOA position `s` (N/m).
    pub fn pair_stiffness(&self, s: f64) -> f64 {
        self.pair_compliance(s).stiffness()
    }
}

/// Single-pair stiffness tabulated on a uniform grid over the path of contact `[s_A, s_E]`,
/// interpolated by a cubic spline (C2, end curvatures from the data): computed once, evaluated per time step.
#[derive(Debug, Clone, Serialize)]
pub struct StiffnessTable {
    /// First LOA position (s_A), m.
    pub s0: f64,
    /// Grid spacing, m.
    pub ds: f64,
    /// Pair stiffness at the nodes, N/m.
    pub k: Vec<f64>,
    /// Second derivatives of the spline at the nodes, N/m^3.
    pub k2: Vec<f64>,
    #[serde(skip)]
    inv_ds: f64,
    #[serde(skip)]
    h2: f64,
}

impl StiffnessTable {
    /// Tabulates `calc` on `n` (>= 4) uniform nodes from `s_A` to `s_E` of `pair`.
    pub fn new(pair: &GearPair, calc: &MeshStiffness, n: usize) -> Self {
        let n = n.max(4);
        let ds = (pair.s_e - pair.s_a) / (n - 1) as f64;
        let k: Vec<f64> = (0..n)
            .map(|i| calc.pair_stiffness(pair.s_a + i as f64 * ds))
            .collect();
        Self::from_values(pair.s_a, ds, k)
    }

    /// A table from given node values (uniform spacing `ds` from `s0`).
    pub fn from_values(s0: f64, ds: f64, k: Vec<f64>) -> Self {
        let n = k.len();
        // Cubic spline with the end second derivatives taken from the data (second-order
        // one-sided differences), interior ones from the tridiagonal continuity system.
        let mut k2 = vec![0.0; n];
        if n >= 4 {
            let h2 = ds * ds;
            k2[0] = (2.0 * k[0] - 5.0 * k[1] + 4.0 * k[2] - k[3]) / h2;
            k2[n - 1] = (2.0 * k[n - 1] - 5.0 * k[n - 2] + 4.0 * k[n - 3] - k[n - 4]) / h2;
            let mut c = vec![0.0; n];
            let mut d = vec![0.0; n];
            d[0] = k2[0];
            for i in 1..n - 1 {
                let mut rhs = 6.0 * (k[i + 1] - 2.0 * k[i] + k[i - 1]) / h2;
                if i == n - 2 {
                    rhs -= k2[n - 1];
                }
                let (lower, b) = if i == 1 {
                    (0.0, 4.0)
                } else {
                    (1.0, 4.0 - c[i - 1])
                };
                if i == 1 {
                    rhs -= k2[0];
                }
                c[i] = 1.0 / b;
                d[i] = (rhs - lower * d[i - 1]) / b;
            }
            for i in (1..n - 1).rev() {
                let next = if i == n - 2 { 0.0 } else { k2[i + 1] };
                k2[i] = d[i] - c[i] * next;
            }
        }
        StiffnessTable {
            s0,
            ds,
            k,
            k2,
            inv_ds: 1.0 / ds,
            h2: ds * ds / 6.0,
        }
    }

    /// Interpolated pair stiffness at `s` (N/m); outside the table the end cubic is extended.
    #[inline]
    pub fn eval(&self, s: f64) -> f64 {
        let n = self.k.len();
        let u = (s - self.s0) * self.inv_ds;
        // Truncation equals floor for u >= 0; negative u is clamped to the first interval anyway.
        let i = (u as isize).clamp(0, n as isize - 2) as usize;
        let b = u - i as f64;
        let a = 1.0 - b;
        let (k0, k1, c0, c1) = (self.k[i], self.k[i + 1], self.k2[i], self.k2[i + 1]);
        a * k0 + b * k1 + ((a * a * a - a) * c0 + (b * b * b - b) * c1) * self.h2
    }

    /// Last LOA position of the table (s_E), m.
    pub fn s_end(&self) -> f64 {
        self.s0 + self.ds * (self.k.len() - 1) as f64
    }
}

/// One row of the stiffness over a mesh period.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StiffnessRow {
    /// Pinion rotation angle from the entry of slot 0 at A, rad.
    pub angle: f64,
    /// LOA position of slot 0 (the pair that entered last), m.
    pub s: f64,
    /// Stiffness of slot 0, N/m (0 when out of contact).
    pub k1: f64,
    /// Stiffness of slot 1 (the leading pair), N/m (0 when out of contact).
    pub k2: f64,
    /// Mesh stiffness `k1 + k2`, N/m.
    pub k_mesh: f64,
}

/// Summary of the stiffness over a mesh period.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StiffnessSummary {
    /// Minimum single-pair stiffness over the path of contact, N/m.
    pub single_min: f64,
    /// Maximum single-pair stiffness over the path of contact, N/m.
    pub single_max: f64,
    /// Mean mesh stiffness over a mesh period, N/m.
    pub mesh_mean: f64,
    /// Minimum mesh stiffness, N/m.
    pub mesh_min: f64,
    /// Maximum mesh stiffness, N/m.
    pub mesh_max: f64,
}

/// Stiffness rows at `n` uniform mesh phases of one period, from a table.
pub fn mesh_period_rows(pair: &GearPair, table: &StiffnessTable, n: usize) -> Vec<StiffnessRow> {
    (0..n)
        .map(|j| {
            let tau = j as f64 / n as f64;
            let p = pair.pairs_in_contact(tau);
            let k1 = if p[0].0 { table.eval(p[0].1) } else { 0.0 };
            let k2 = if p[1].0 { table.eval(p[1].1) } else { 0.0 };
            StiffnessRow {
                angle: tau * pair.mesh_angle(),
                s: p[0].1,
                k1,
                k2,
                k_mesh: k1 + k2,
            }
        })
        .collect()
}

/// Mean mesh stiffness over one period (N/m), by the exact path integral of the single-pair
/// curve: `k_mean = (1/p_b) ∫_{s_A}^{s_E} k(s) ds`, evaluated by composite Gauss–Legendre on the
/// spline (each pair spends `ds / p_b` of a period at each position).
pub fn mean_mesh_stiffness(pair: &GearPair, table: &StiffnessTable) -> f64 {
    let (x, w) = gauss_legendre(8);
    let n = table.k.len() - 1;
    let mut sum = 0.0;
    for i in 0..n {
        let a = table.s0 + i as f64 * table.ds;
        let h = 0.5 * table.ds;
        for (xi, wi) in x.iter().zip(&w) {
            sum += wi * h * table.eval(a + h + h * xi);
        }
    }
    sum / pair.base_pitch
}

/// Summary over a mesh period from the table (`samples` phases for min/max of the mesh).
pub fn summarize(pair: &GearPair, table: &StiffnessTable, samples: usize) -> StiffnessSummary {
    let rows = mesh_period_rows(pair, table, samples);
    let singles =
        (0..=1000).map(|i| table.eval(pair.s_a + (pair.s_e - pair.s_a) * i as f64 / 1000.0));
    let (mut smin, mut smax) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in singles {
        smin = smin.min(k);
        smax = smax.max(k);
    }
    let (mut mmin, mut mmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for r in &rows {
        mmin = mmin.min(r.k_mesh);
        mmax = mmax.max(r.k_mesh);
    }
    StiffnessSummary {
        single_min: smin,
        single_max: smax,
        mesh_mean: mean_mesh_stiffness(pair, table),
        mesh_min: mmin,
        mesh_max: mmax,
    }
}
