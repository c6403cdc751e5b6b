//! Restarted GMRES with right preconditioning: the inner linear solver of the Newton–Krylov
//! area EHL solver, whose Jacobian is only available as a product (the elastic part is a DC-FFT
//! convolution) and whose preconditioner is a sparse LU of a locally truncated Jacobian.
//!
//! Saad & Schultz (1986); the implementation follows Saad, *Iterative methods for sparse linear
//! systems*, 2nd ed., Alg. 6.9 (modified Gram–Schmidt Arnoldi, Givens rotations) with the
//! preconditioner applied on the right, so the residual it minimizes is the true one.

/// Outcome of a GMRES solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GmresReport {
    /// Matrix–vector products (= Krylov iterations) spent.
    pub iterations: usize,
    /// Final residual norm relative to `|b|`.
    pub relative_residual: f64,
    /// True when `relative_residual <= tolerance`.
    pub converged: bool,
}

/// Solves `A x = b` for `x` (in: initial guess; out: solution) by GMRES(`restart`) with right
/// preconditioner `M^-1` (`precondition(v, z)` writes `z = M^-1 v`) until
/// `|b - A x| <= tolerance |b|` or `max_iterations` products. `apply(v, w)` writes `w = A v`.
pub fn gmres(
    mut apply: impl FnMut(&[f64], &mut [f64]),
    mut precondition: impl FnMut(&[f64], &mut [f64]),
    b: &[f64],
    x: &mut [f64],
    tolerance: f64,
    restart: usize,
    max_iterations: usize,
) -> GmresReport {
    let n = b.len();
    let restart = restart.max(1);
    let bnorm = norm(b);
    if bnorm == 0.0 {
        x.iter_mut().for_each(|v| *v = 0.0);
        return GmresReport {
            iterations: 0,
            relative_residual: 0.0,
            converged: true,
        };
    }
    let mut iterations = 0;
    let mut w = vec![0.0; n];
    let mut z = vec![0.0; n];
    let mut r = vec![0.0; n];
    let mut rel;
    // From a zero start the first residual is `b` itself: no product for it (one of the
    // six or seven a Newton step of the line solver spends).
    let zero_start = x.iter().all(|v| *v == 0.0);
    loop {
        if zero_start && iterations == 0 {
            r.copy_from_slice(b);
        } else {
            apply(x, &mut w);
            for i in 0..n {
                r[i] = b[i] - w[i];
            }
        }
        let beta = norm(&r);
        rel = beta / bnorm;
        if rel <= tolerance || iterations >= max_iterations || !rel.is_finite() {
            break;
        }
        let mut v: Vec<Vec<f64>> = Vec::with_capacity(restart + 1);
        v.push(r.iter().map(|a| a / beta).collect());
        let mut h = vec![vec![0.0; restart]; restart + 1];
        let (mut cs, mut sn) = (vec![0.0; restart], vec![0.0; restart]);
        let mut g = vec![0.0; restart + 1];
        g[0] = beta;
        let mut k_used = 0;
        for k in 0..restart {
            precondition(&v[k], &mut z);
            apply(&z, &mut w);
            iterations += 1;
            for (j, vj) in v.iter().enumerate() {
                let hjk = dot(&w, vj);
                h[j][k] = hjk;
                for i in 0..n {
                    w[i] -= hjk * vj[i];
                }
            }
            let hn = norm(&w);
            h[k + 1][k] = hn;
            for j in 0..k {
                let t = cs[j] * h[j][k] + sn[j] * h[j + 1][k];
                h[j + 1][k] = -sn[j] * h[j][k] + cs[j] * h[j + 1][k];
                h[j][k] = t;
            }
            let d = (h[k][k] * h[k][k] + h[k + 1][k] * h[k + 1][k]).sqrt();
            (cs[k], sn[k]) = if d == 0.0 {
                (1.0, 0.0)
            } else {
                (h[k][k] / d, h[k + 1][k] / d)
            };
            h[k][k] = d;
            h[k + 1][k] = 0.0;
            g[k + 1] = -sn[k] * g[k];
            g[k] *= cs[k];
            k_used = k + 1;
            rel = g[k + 1].abs() / bnorm;
            if rel <= tolerance || iterations >= max_iterations || hn == 0.0 {
                break;
            }
            v.push(w.iter().map(|a| a / hn).collect());
        }
        // Back substitution for y, then x += M^-1 (V y).
        let mut y = vec![0.0; k_used];
        for i in (0..k_used).rev() {
            let mut s = g[i];
            for j in i + 1..k_used {
                s -= h[i][j] * y[j];
            }
            y[i] = if h[i][i] != 0.0 { s / h[i][i] } else { 0.0 };
        }
        let mut u = vec![0.0; n];
        for (j, yj) in y.iter().enumerate() {
            for i in 0..n {
                u[i] += yj * v[j][i];
            }
        }
        precondition(&u, &mut z);
        for i in 0..n {
            x[i] += z[i];
        }
        if iterations >= max_iterations {
            apply(x, &mut w);
            let rn: f64 = b
                .iter()
                .zip(&w)
                .map(|(a, c)| (a - c) * (a - c))
                .sum::<f64>()
                .sqrt();
            rel = rn / bnorm;
            break;
        }
    }
    GmresReport {
        iterations,
        relative_residual: rel,
        converged: rel <= tolerance,
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A nonsymmetric tridiagonal system with a known solution; unpreconditioned and with the
    /// exact inverse of its diagonal as preconditioner.
    #[test]
    fn solves_nonsymmetric_system() {
        let n = 200;
        let apply = |v: &[f64], w: &mut [f64]| {
            for i in 0..n {
                let mut s = (4.0 + i as f64 / n as f64) * v[i];
                if i > 0 {
                    s -= 1.5 * v[i - 1];
                }
                if i + 1 < n {
                    s -= 0.5 * v[i + 1];
                }
                w[i] = s;
            }
        };
        let exact: Vec<f64> = (0..n).map(|i| (0.1 * i as f64).sin() + 1.0).collect();
        let mut b = vec![0.0; n];
        apply(&exact, &mut b);
        for restart in [5usize, 50] {
            let mut x = vec![0.0; n];
            let rep = gmres(
                apply,
                |v: &[f64], z: &mut [f64]| {
                    for i in 0..n {
                        z[i] = v[i] / (4.0 + i as f64 / n as f64);
                    }
                },
                &b,
                &mut x,
                1e-12,
                restart,
                1000,
            );
            assert!(rep.converged, "{rep:?}");
            let err = x
                .iter()
                .zip(&exact)
                .fold(0.0f64, |a, (p, q)| a.max((p - q).abs()));
            assert!(err < 1e-10, "restart {restart}: max error {err:.2e}");
        }
        // GMRES is exact after n products on an n x n system (no preconditioner).
        let mut x = vec![0.0; 3];
        let a = [[2.0, 1.0, 0.0], [0.0, 3.0, 1.0], [1.0, 0.0, 4.0]];
        let ap = |v: &[f64], w: &mut [f64]| {
            for i in 0..3 {
                w[i] = (0..3).map(|j| a[i][j] * v[j]).sum();
            }
        };
        let b3 = [1.0, 2.0, 3.0];
        let rep = gmres(ap, |v, z| z.copy_from_slice(v), &b3, &mut x, 1e-14, 10, 10);
        assert!(rep.iterations <= 3 && rep.converged, "{rep:?}");
        let mut w = [0.0; 3];
        ap(&x, &mut w);
        for i in 0..3 {
            assert!((w[i] - b3[i]).abs() < 1e-12);
        }
    }
}
