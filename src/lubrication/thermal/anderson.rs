//! Anderson acceleration of a fixed-point iteration `x = g(x)` (Walker & Ni 2011, "Anderson
//! acceleration for fixed-point iterations", SIAM J. Numer. Anal. 49:1715, Algorithm AA with
//! mixing `beta`; type II, the form of Walker & Ni's section 4).
//!
//! With the residual `f_k = g(x_k) - x_k` and the differences of the last `m` iterates
//! `dX = [x_{i+1} - x_i]`, `dF = [f_{i+1} - f_i]`, the step solves the small least-squares
//! problem `gamma = argmin ||f_k - dF gamma||_2` and moves to
//! `x_{k+1} = x_k + beta f_k - (dX + beta dF) gamma`.
//! With an empty history (or `m = 0`) this is the damped step `x_k + beta f_k`. For a linear
//! map the step is the secant (GMRES-like) extrapolation to the fixed point over the span of
//! the history, which removes the slow and the oscillating modes that damping alone only
//! shrinks.
//!
//! The least-squares problem is solved by a QR factorization of `dF` by modified Gram–Schmidt,
//! orthogonalized twice ("twice is enough") for stability; the newest columns are taken first
//! and an older column that is (numerically) in the span of the newer ones is deleted from the
//! history, as Walker & Ni recommend for the ill-conditioning of long histories.

use std::collections::VecDeque;

/// A column of `dF` whose component orthogonal to the newer columns is below this fraction of
/// its norm is dropped from the history (keeps the condition number of `R` below ~1e7).
const DROP_TOLERANCE: f64 = 1e-7;

/// The history and state of an Anderson-accelerated fixed-point iteration.
#[derive(Debug, Clone, Default)]
pub struct Anderson {
    /// Depth `m`: at most this many difference columns are kept (0: plain damped iteration).
    depth: usize,
    /// The previous iterate and its residual.
    previous: Option<(Vec<f64>, Vec<f64>)>,
    /// Iterate differences `x_{i+1} - x_i`, oldest first.
    dx: VecDeque<Vec<f64>>,
    /// Residual differences `f_{i+1} - f_i`, oldest first.
    df: VecDeque<Vec<f64>>,
}

impl Anderson {
    /// An empty history of depth `depth` (the number of previous iterates combined, 0: the
    /// damped iteration `x + beta f`).
    pub fn new(depth: usize) -> Self {
        Anderson {
            depth,
            ..Anderson::default()
        }
    }

    /// Number of difference columns currently held.
    pub fn history_len(&self) -> usize {
        self.dx.len()
    }

    /// Forgets the history; the next [`Anderson::step`] pairs its iterate with `x` and its
    /// residual `f` (same length) as the first difference, if given.
    pub fn restart(&mut self, from: Option<(&[f64], &[f64])>) {
        self.dx.clear();
        self.df.clear();
        self.previous = from.map(|(x, f)| (x.to_vec(), f.to_vec()));
    }

    /// The next iterate from the iterate `x` and its residual `f = g(x) - x` (same units as
    /// `x`), with mixing (damping) `beta` in (0, 1]. Records `(x, f)` in the history.
    pub fn step(&mut self, x: &[f64], f: &[f64], beta: f64) -> Vec<f64> {
        assert_eq!(x.len(), f.len(), "iterate and residual lengths differ");
        if let Some((xp, fp)) = self.previous.take()
            && self.depth > 0
            && xp.len() == x.len()
        {
            self.dx
                .push_back(x.iter().zip(&xp).map(|(a, b)| a - b).collect());
            self.df
                .push_back(f.iter().zip(&fp).map(|(a, b)| a - b).collect());
            while self.dx.len() > self.depth {
                self.dx.pop_front();
                self.df.pop_front();
            }
        }
        self.previous = Some((x.to_vec(), f.to_vec()));
        let gamma = self.least_squares(f);
        let mut next: Vec<f64> = x.iter().zip(f).map(|(a, b)| a + beta * b).collect();
        for (j, g) in gamma {
            for ((n, dx), df) in next.iter_mut().zip(&self.dx[j]).zip(&self.df[j]) {
                *n -= g * (dx + beta * df);
            }
        }
        next
    }

    /// `gamma = argmin ||f - dF gamma||_2` as (history column, coefficient) pairs; columns in
    /// the numerical span of newer ones are deleted from the history first.
    fn least_squares(&mut self, f: &[f64]) -> Vec<(usize, f64)> {
        // Orthogonalize the newest column first, so the oldest are the ones dropped.
        let mut q: Vec<Vec<f64>> = Vec::new();
        let mut r: Vec<Vec<f64>> = Vec::new(); // r[k][i]: coefficient of q_i in column k
        let mut kept: Vec<usize> = Vec::new();
        let mut dropped = Vec::new();
        for j in (0..self.df.len()).rev() {
            let mut v = self.df[j].clone();
            let norm0 = norm(&v);
            let mut coef = vec![0.0; q.len()];
            for _ in 0..2 {
                for (i, qi) in q.iter().enumerate() {
                    let c = dot(qi, &v);
                    coef[i] += c;
                    axpy(-c, qi, &mut v);
                }
            }
            let nv = norm(&v);
            if !(norm0 > 0.0 && nv > DROP_TOLERANCE * norm0) {
                dropped.push(j);
                continue;
            }
            v.iter_mut().for_each(|e| *e /= nv);
            coef.push(nv);
            q.push(v);
            r.push(coef);
            kept.push(j);
        }
        // Back substitution of R gamma = Q^T f (R upper triangular in the kept order).
        let qtf: Vec<f64> = q.iter().map(|qi| dot(qi, f)).collect();
        let k = kept.len();
        let mut g = vec![0.0; k];
        for a in (0..k).rev() {
            let mut s = qtf[a];
            for (b, gb) in g.iter().enumerate().skip(a + 1) {
                s -= r[b][a] * gb;
            }
            g[a] = s / r[a][a];
        }
        let mut out: Vec<(usize, f64)> = kept.into_iter().zip(g).collect();
        // Delete the dropped columns (indices descending) and renumber the kept ones.
        dropped.sort_unstable_by(|a, b| b.cmp(a));
        for &j in &dropped {
            self.dx.remove(j);
            self.df.remove(j);
            for o in out.iter_mut() {
                if o.0 > j {
                    o.0 -= 1;
                }
            }
        }
        out
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// g(x) = A x + b with a Jacobian eigenvalue -1.5: the undamped iteration diverges, and
    /// damping beta = 0.7 leaves the factor 1 - 0.7 (1 + 1.5) = -0.75 (slow oscillation) on
    /// that mode and 1 - 0.7 (1 - 0.95) = 0.965 (creep) on an eigenvalue 0.95. A linear map of
    /// dimension 3 is solved exactly by depth >= 3 after at most 3 + 1 steps (the secant
    /// space spans the Krylov space).
    #[test]
    fn linear_map_with_eigenvalues_minus_one_and_a_half_and_near_one() {
        // A = V diag(-1.5, 0.95, 0.2) V^-1 with a non-orthogonal V.
        let v = [[1.0, 0.5, 0.0], [0.0, 1.0, 0.3], [0.2, 0.0, 1.0]];
        let lam = [-1.5, 0.95, 0.2];
        let vinv = inverse3(&v);
        let a: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).map(|k| v[i][k] * lam[k] * vinv[k][j]).sum())
        });
        let b = [1.0, -2.0, 0.5];
        // Fixed point: (I - A) x = b.
        let ima: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 } - a[i][j])
        });
        let inv = inverse3(&ima);
        let xs: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| inv[i][j] * b[j]).sum())
            .collect();
        let g = |x: &[f64]| -> Vec<f64> {
            (0..3)
                .map(|i| (0..3).map(|j| a[i][j] * x[j]).sum::<f64>() + b[i])
                .collect()
        };
        let err = |x: &[f64]| {
            x.iter()
                .zip(&xs)
                .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()))
        };
        // Damped iteration: still 0.965^k slow after 40 steps.
        let mut x = vec![0.0; 3];
        for _ in 0..40 {
            let f: Vec<f64> = g(&x).iter().zip(&x).map(|(p, q)| p - q).collect();
            x = x.iter().zip(&f).map(|(p, q)| p + 0.7 * q).collect();
        }
        eprintln!("damped error after 40 steps {:.3e}", err(&x));
        assert!(err(&x) > 0.1, "damped error {}", err(&x));
        // Anderson, depth 3: exact (to round-off) after 4 steps.
        let mut aa = Anderson::new(3);
        let mut x = vec![0.0; 3];
        for _ in 0..5 {
            let f: Vec<f64> = g(&x).iter().zip(&x).map(|(p, q)| p - q).collect();
            x = aa.step(&x, &f, 0.7);
        }
        eprintln!("Anderson error after 5 steps {:.3e}", err(&x));
        assert!(err(&x) < 1e-10, "Anderson error {:e}", err(&x));
    }

    #[test]
    fn collinear_history_is_dropped() {
        // g(x) = 0.5 x in 1-D: every difference is parallel; depth 3 keeps one column.
        let mut aa = Anderson::new(3);
        let mut x = vec![4.0];
        for _ in 0..4 {
            let f = vec![-0.5 * x[0]];
            x = aa.step(&x, &f, 1.0);
        }
        assert!(aa.history_len() <= 1);
        assert!(x[0].abs() < 1e-12, "{}", x[0]);
    }

    fn inverse3(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
        let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let (a, b) = ((j + 1) % 3, (j + 2) % 3);
                let (c, d) = ((i + 1) % 3, (i + 2) % 3);
                (m[a][c] * m[b][d] - m[a][d] * m[b][c]) / det
            })
        })
    }
}
