//! The linear solvers of the Newton steps: the dense LU (reference and fallback), the banded
//! LU with partial pivoting, the bordered band preconditioner of the GMRES steps and the
//! GMRES wrapper with an absolute tolerance.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Mat, Par};

use super::jacobian::StructuredJacobian;

/// Dense LU solve `a x = rhs` (a overwritten), sequential.
pub(super) fn lu_solve(a: &mut Mat<f64>, rhs: &mut Mat<f64>) {
    let n = a.nrows();
    let par = Par::Seq;
    let mut perm = vec![0usize; n];
    let mut perm_inv = vec![0usize; n];
    let mut buf = MemBuffer::new(factor::lu_in_place_scratch::<usize, f64>(
        n,
        n,
        par,
        Default::default(),
    ));
    let (_, perm_ref) = factor::lu_in_place(
        a.as_mut(),
        &mut perm,
        &mut perm_inv,
        par,
        MemStack::new(&mut buf),
        Default::default(),
    );
    let mut buf2 = MemBuffer::new(solve::solve_in_place_scratch::<usize, f64>(n, 1, par));
    solve::solve_in_place(
        a.as_ref(),
        a.as_ref(),
        perm_ref,
        rhs.as_mut(),
        par,
        MemStack::new(&mut buf2),
    );
}

/// A banded LU factorization with partial pivoting (the LAPACK `gbtrf` scheme): `kl` lower
/// and `ku` upper diagonals; with row interchanges `U` gets `kl + ku` upper diagonals. Row `r`
/// is stored for the columns `r - kl ..= r + kl + ku`. faer has dense and general sparse LU
/// only; a band this narrow is cheaper by hand.
pub(super) struct BandLu {
    pub(super) n: usize,
    pub(super) kl: usize,
    pub(super) ku: usize,
    pub(super) width: usize,
    pub(super) ab: Vec<f64>,
    /// The multipliers of step j at `j * kl ..`, contiguous for the forward sweep.
    pub(super) lower: Vec<f64>,
    /// `1 / U_jj`.
    pub(super) inv_diag: Vec<f64>,
    pub(super) piv: Vec<usize>,
    /// False when a pivot vanished (the factors are then unusable).
    pub(super) ok: bool,
}

impl BandLu {
    pub(super) fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        let width = 2 * kl + ku + 1;
        BandLu {
            n,
            kl,
            ku,
            width,
            ab: vec![0.0; n * width],
            lower: vec![0.0; n * kl],
            inv_diag: vec![0.0; n],
            piv: vec![0; n],
            ok: false,
        }
    }

    #[inline]
    pub(super) fn idx(&self, r: usize, c: usize) -> usize {
        r * self.width + c + self.kl - r
    }

    #[cfg(test)]
    pub(super) fn set(&mut self, r: usize, c: usize, v: f64) {
        let k = self.idx(r, c);
        self.ab[k] = v;
    }

    pub(super) fn add(&mut self, r: usize, c: usize, v: f64) {
        let k = self.idx(r, c);
        self.ab[k] += v;
    }

    pub(super) fn factor(&mut self) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        self.ok = true;
        for j in 0..n {
            let last_row = (j + kl).min(n - 1);
            let last_col = (j + kl + ku).min(n - 1);
            let mut p = j;
            let mut best = self.ab[self.idx(j, j)].abs();
            for r in j + 1..=last_row {
                let v = self.ab[self.idx(r, j)].abs();
                if v > best {
                    best = v;
                    p = r;
                }
            }
            self.piv[j] = p;
            if !(best > 0.0 && best.is_finite()) {
                self.ok = false;
                return;
            }
            if p != j {
                for c in j..=last_col {
                    let (kj, kp) = (self.idx(j, c), self.idx(p, c));
                    self.ab.swap(kj, kp);
                }
            }
            // Eliminate below the pivot: row r -= l * row j over the columns j+1..=last_col.
            let width = self.width;
            let len = last_col - j;
            let (head, tail) = self.ab.split_at_mut((j + 1) * width);
            let kj = j * width + kl;
            let pivot = head[kj];
            self.inv_diag[j] = 1.0 / pivot;
            let prow = &head[kj + 1..kj + 1 + len];
            for r in j + 1..=last_row {
                let off = (r - j - 1) * width + j + kl - r;
                let l = tail[off] / pivot;
                tail[off] = l;
                self.lower[j * kl + r - j - 1] = l;
                if l == 0.0 {
                    continue;
                }
                tail[off + 1..off + 1 + len]
                    .iter_mut()
                    .zip(prow)
                    .for_each(|(a, b)| *a -= l * b);
            }
        }
    }

    /// Solves `A x = b` in place.
    pub(super) fn solve(&self, b: &mut [f64]) {
        if self.kl == 4 && self.ku == 4 && self.n > 16 {
            self.solve_4_4(b);
        } else if self.kl == 4 && self.ku == 4 {
            self.solve_fixed::<4, 8>(b);
        } else {
            self.solve_general(b);
        }
    }

    /// One step of the forward sweep of any band: row `j`'s interchange, then its multipliers
    /// applied to the rows below it (at most `kl`, fewer at the end).
    fn forward_row(&self, b: &mut [f64], j: usize) {
        let p = self.piv[j];
        if p != j {
            b.swap(j, p);
        }
        let bj = b[j];
        let last = (j + self.kl).min(self.n - 1);
        for (br, l) in b[j + 1..=last].iter_mut().zip(&self.lower[j * self.kl..]) {
            *br -= l * bj;
        }
    }

    /// One row of the back substitution of any band: `x_j` from the solved entries
    /// `j + 1 ..= last`.
    fn back_row(&self, b: &mut [f64], j: usize, last: usize) {
        let k = self.idx(j, j);
        let s = b[j]
            - self.ab[k + 1..=k + last - j]
                .iter()
                .zip(&b[j + 1..=last])
                .map(|(a, x)| a * x)
                .sum::<f64>();
        b[j] = s * self.inv_diag[j];
    }

    /// [`BandLu::solve_fixed`] for the preconditioner's (4, 4) band with the rows being
    /// worked on held in registers: the forward sweep carries the four partly eliminated
    /// entries below the pivot, the back substitution the eight entries just solved, so the
    /// serial chain through the rows does not pass through memory (a store and a reload per
    /// row). The same operations in the same order as `solve_fixed`: equal to it bit for
    /// bit.
    fn solve_4_4(&self, b: &mut [f64]) {
        const KL: usize = 4;
        const KLU: usize = 8;
        let n = self.n;
        debug_assert!(self.kl == KL && self.kl + self.ku == KLU && b.len() == n && n > 2 * KLU);
        // Forward: w = b[j..j + 4], partly eliminated; b[j + 4] not touched yet.
        let mut w = [b[0], b[1], b[2], b[3]];
        for j in 0..n - KL {
            let mut fresh = b[j + KL];
            let p = self.piv[j];
            if p != j {
                match p - j {
                    1 => w.swap(0, 1),
                    2 => w.swap(0, 2),
                    3 => w.swap(0, 3),
                    _ => std::mem::swap(&mut w[0], &mut fresh),
                }
            }
            let bj = w[0];
            let l: &[f64; KL] = self.lower[j * KL..(j + 1) * KL].try_into().unwrap();
            b[j] = bj;
            w = [
                w[1] - l[0] * bj,
                w[2] - l[1] * bj,
                w[3] - l[2] * bj,
                fresh - l[3] * bj,
            ];
        }
        b[n - KL..].copy_from_slice(&w);
        for j in n - KL..n {
            self.forward_row(b, j);
        }
        // Back: the last KLU rows as in `solve_fixed`, then x = b[j + 1..j + 9] in registers.
        for j in (n - KLU..n).rev() {
            self.back_row(b, j, n - 1);
        }
        let start = n - KLU - 1;
        let mut x: [f64; KLU] = b[start + 1..start + 1 + KLU].try_into().unwrap();
        for j in (0..=start).rev() {
            let k = self.idx(j, j);
            let u: &[f64; KLU] = self.ab[k + 1..k + 1 + KLU].try_into().unwrap();
            let mut acc = [0.0; 4];
            for m in 1..KLU {
                acc[m % 4] += u[m] * x[m];
            }
            let far = (acc[0] + acc[1]) + (acc[2] + acc[3]);
            let xj = (b[j] - far - u[0] * x[0]) * self.inv_diag[j];
            b[j] = xj;
            x = [xj, x[0], x[1], x[2], x[3], x[4], x[5], x[6]];
        }
    }

    /// [`BandLu::solve`] for `kl = KL`, `kl + ku = KLU` (the preconditioner's band): the rows
    /// away from the last `KLU` as fixed-length loops, the back substitution's sum split so
    /// that only its last term waits for the row just solved.
    pub(super) fn solve_fixed<const KL: usize, const KLU: usize>(&self, b: &mut [f64]) {
        let n = self.n;
        debug_assert!(self.kl == KL && self.kl + self.ku == KLU && b.len() == n);
        for j in 0..n {
            if j + KL >= n {
                self.forward_row(b, j);
                continue;
            }
            let p = self.piv[j];
            if p != j {
                b.swap(j, p);
            }
            let bj = b[j];
            let l: &[f64; KL] = self.lower[j * KL..(j + 1) * KL].try_into().unwrap();
            let t: &mut [f64; KL] = (&mut b[j + 1..j + 1 + KL]).try_into().unwrap();
            for k in 0..KL {
                t[k] -= l[k] * bj;
            }
        }
        for j in (0..n).rev() {
            if j + KLU >= n {
                self.back_row(b, j, n - 1);
                continue;
            }
            let k = self.idx(j, j);
            let u: &[f64; KLU] = self.ab[k + 1..k + 1 + KLU].try_into().unwrap();
            let x: &[f64; KLU] = b[j + 1..j + 1 + KLU].try_into().unwrap();
            let mut acc = [0.0; 4];
            for m in 1..KLU {
                acc[m % 4] += u[m] * x[m];
            }
            let far = (acc[0] + acc[1]) + (acc[2] + acc[3]);
            b[j] = (b[j] - far - u[0] * x[0]) * self.inv_diag[j];
        }
    }

    /// [`BandLu::solve`] for any band.
    fn solve_general(&self, b: &mut [f64]) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        for j in 0..n {
            let p = self.piv[j];
            if p != j {
                b.swap(j, p);
            }
            let bj = b[j];
            if bj != 0.0 {
                let last = (j + kl).min(n - 1);
                b[j + 1..=last]
                    .iter_mut()
                    .zip(&self.lower[j * kl..])
                    .for_each(|(br, l)| *br -= l * bj);
            }
        }
        for j in (0..n).rev() {
            self.back_row(b, j, (j + kl + ku).min(n - 1));
        }
    }
}

/// The preconditioner of the GMRES steps: the bordered banded approximation
/// `[M | c ; l 1^T | 0]` of the Jacobian (`M` the pressure block with the kernel truncated to
/// a band), solved by block elimination on the banded LU of `M`.
pub(super) struct BandPreconditioner {
    pub(super) lu: BandLu,
    /// `M^-1 c`.
    pub(super) z: Vec<f64>,
    /// `l 1^T M^-1 c` (the Schur complement of the border, up to sign).
    pub(super) schur: f64,
    pub(super) load: f64,
}

impl BandPreconditioner {
    pub(super) fn new(j: &StructuredJacobian, kernel: &[f64], w: usize) -> Option<Self> {
        let lu = j.banded(kernel, w);
        if !lu.ok {
            return None;
        }
        let mut z = j.c.clone();
        lu.solve(&mut z);
        let schur = j.load * z.iter().sum::<f64>();
        if !(schur.is_finite() && schur.abs() > 0.0) {
            return None;
        }
        Some(BandPreconditioner {
            lu,
            z,
            schur,
            load: j.load,
        })
    }

    /// `x = M_b^-1 x` in place (`len()` entries: pressures, then H0).
    pub(super) fn apply(&self, x: &mut [f64]) {
        let np = self.z.len();
        let f2 = x[np];
        self.lu.solve(&mut x[..np]);
        let h = (self.load * x[..np].iter().sum::<f64>() - f2) / self.schur;
        for (xi, zi) in x[..np].iter_mut().zip(&self.z) {
            *xi -= h * zi;
        }
        x[np] = h;
    }
}

/// GMRES with an absolute tolerance `tol` on `|b - J x|` and an in-place preconditioner, from
/// a zero start: the shared [`crate::lubrication::krylov::gmres`]. Returns (products, residual norm).
pub(super) fn gmres(
    matvec: impl FnMut(&[f64], &mut [f64]),
    precond: impl Fn(&mut [f64]),
    b: &[f64],
    x: &mut [f64],
    tol: f64,
    restart: usize,
    max_iter: usize,
) -> (usize, f64) {
    x.iter_mut().for_each(|v| *v = 0.0);
    let bn = b.iter().map(|a| a * a).sum::<f64>().sqrt();
    if bn == 0.0 {
        return (0, 0.0);
    }
    let report = crate::lubrication::krylov::gmres(
        matvec,
        |v, z| {
            z.copy_from_slice(v);
            precond(z);
        },
        b,
        x,
        tol / bn,
        restart,
        max_iter,
    );
    (report.iterations, report.relative_residual * bn)
}
