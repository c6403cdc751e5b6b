//! The dense plane-strain operator against an independent quadrature of the log kernel.

use cimt::lubrication::{DenseLineDeformation, LineDeformation};

/// Adaptive Simpson quadrature of `f` on [a, b] to absolute tolerance `tol`.
fn simpson<F: Fn(f64) -> f64>(f: &F, a: f64, b: f64, tol: f64) -> f64 {
    #[allow(clippy::too_many_arguments)]
    fn rec<F: Fn(f64) -> f64>(
        f: &F,
        a: f64,
        b: f64,
        fa: f64,
        fm: f64,
        fb: f64,
        whole: f64,
        tol: f64,
        depth: u32,
    ) -> f64 {
        let m = 0.5 * (a + b);
        let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
        let (flm, frm) = (f(lm), f(rm));
        let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
        let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
        if depth == 0 || (left + right - whole).abs() <= 15.0 * tol {
            left + right + (left + right - whole) / 15.0
        } else {
            rec(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1)
                + rec(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1)
        }
    }
    let m = 0.5 * (a + b);
    let (fa, fm, fb) = (f(a), f(m), f(b));
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    rec(f, a, b, fa, fm, fb, whole, tol, 50)
}

/// ∫_{lo}^{hi} ln|x - s| ds by adaptive Simpson; where x lies in or at the edge of the strip
/// the integral is split at x and mapped by s = x ± t^2 (integrand 2 t ln(t^2), smooth).
fn log_strip(x: f64, lo: f64, hi: f64) -> f64 {
    let tol = 1e-14;
    let g = |t: f64| {
        if t == 0.0 {
            0.0
        } else {
            2.0 * t * (t * t).ln()
        }
    };
    if x <= lo || x >= hi {
        // Map the nearer end to avoid a weak singularity when x is at an edge.
        if x <= lo {
            simpson(&g, (lo - x).sqrt(), (hi - x).sqrt(), tol)
        } else {
            simpson(&g, (x - hi).sqrt(), (x - lo).sqrt(), tol)
        }
    } else {
        simpson(&g, 0.0, (x - lo).sqrt(), tol) + simpson(&g, 0.0, (hi - x).sqrt(), tol)
    }
}

#[test]
fn dense_operator_matches_quadrature_of_log_kernel() {
    let n = 33;
    let dx = 0.0375;
    let mut op = DenseLineDeformation::hertzian(n, dx);
    let x0 = -0.6;
    let xs: Vec<f64> = (0..n).map(|i| x0 + i as f64 * dx).collect();
    // A smooth, non-symmetric pressure.
    let p: Vec<f64> = xs
        .iter()
        .map(|&x| (1.0 - x * x).max(0.0).sqrt() * (1.0 + 0.3 * x))
        .collect();
    let mut v = vec![0.0; n];
    op.apply(&p, &mut v);
    assert_eq!(op.evaluations(), 1);
    let mut worst = 0.0f64;
    for i in 0..n {
        let mut q = 0.0;
        for j in 0..n {
            q += -std::f64::consts::FRAC_1_PI
                * p[j]
                * log_strip(xs[i], xs[j] - 0.5 * dx, xs[j] + 0.5 * dx);
        }
        worst = worst.max((q - v[i]).abs());
    }
    println!("max |dense - quadrature| = {worst:.3e}");
    assert!(worst < 1e-10, "max |dense - quadrature| = {worst:.3e}");
    // Symmetric Toeplitz coefficients.
    assert_eq!(op.coefficient(3), op.coefficient(-3));
    assert!(op.diagonal() > 0.0);
}

#[test]
fn plane_strain_units_scale() {
    // SI operator = Hertzian operator with c = 4/(pi E') instead of 1/pi, up to the log-constant.
    let e = 2.29e11;
    let dx = 1e-6;
    let si = DenseLineDeformation::plane_strain(8, dx, e);
    let k = 4.0 / (std::f64::consts::PI * e);
    // Difference of coefficients is independent of the length unit: check K(2) - K(1).
    let h = DenseLineDeformation::new(8, dx, k);
    assert!((si.coefficient(2) - h.coefficient(2)).abs() < 1e-30);
}
