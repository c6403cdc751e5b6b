//! A reusable sparse LU (faer, partial pivoting, COLAMD column ordering) for a sparsity
//! pattern that rarely changes: the symbolic analysis is done once per pattern, each numeric
//! factorization and every solve reuse it and their scratch memory, sequentially
//! (`Par::Seq`: the callers already run contacts in parallel). Used for the preconditioner
//! of the area EHL solver.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::factor::PartialPivLuParams;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::lu::{
    LuRef, LuSymbolicParams, NumericLu, SymbolicLu, factorize_symbolic_lu,
};
use faer::sparse::{SparseColMat, SparseColMatRef};
use faer::{Conj, MatMut, Par, Spec};

use crate::error::{CimtError, Result};

/// Which factorization kernel faer uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LuKernel {
    /// faer's choice from the predicted flop-to-nonzero ratio.
    Auto,
    /// Column-by-column (left-looking) LU: best for low fill (2-D grid stencils).
    Simplicial,
    /// Dense supernodes: best for high fill.
    Supernodal,
}

/// Symbolic analysis of one sparsity pattern plus the latest numeric factorization.
pub struct SparseLu {
    symbolic: SymbolicLu<usize>,
    numeric: NumericLu<usize, f64>,
    factor_buf: MemBuffer,
    solve_buf: MemBuffer,
    factored: bool,
    /// The analysed pattern (column pointers, row indices) and the kernel it was analysed
    /// for: a matrix with another pattern is analysed again.
    pattern: (Vec<usize>, Vec<usize>),
    kernel: LuKernel,
}

impl SparseLu {
    /// Analyses the pattern of `mat` (square).
    pub fn analyse(mat: SparseColMatRef<'_, usize, f64>, kernel: LuKernel) -> Result<Self> {
        let threshold = match kernel {
            LuKernel::Auto => SupernodalThreshold::AUTO,
            LuKernel::Simplicial => SupernodalThreshold::FORCE_SIMPLICIAL,
            LuKernel::Supernodal => SupernodalThreshold::FORCE_SUPERNODAL,
        };
        let params = LuSymbolicParams {
            supernodal_flop_ratio_threshold: threshold,
            ..Default::default()
        };
        let symbolic = factorize_symbolic_lu(mat.symbolic(), params)
            .map_err(|e| CimtError::Numerical(format!("symbolic LU: {e:?}")))?;
        let factor_buf = MemBuffer::try_new(
            symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
        )
        .map_err(|e| CimtError::Numerical(format!("LU scratch: {e:?}")))?;
        let solve_buf = MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq))
            .map_err(|e| CimtError::Numerical(format!("LU scratch: {e:?}")))?;
        Ok(SparseLu {
            symbolic,
            numeric: NumericLu::new(),
            factor_buf,
            solve_buf,
            factored: false,
            pattern: (
                mat.symbolic().col_ptr().to_vec(),
                mat.symbolic().row_idx().to_vec(),
            ),
            kernel,
        })
    }

    /// Factorizes `mat`; a pattern other than the analysed one is analysed first (the area
    /// preconditioner's pattern changes where the limited Couette scheme's node i-2 comes
    /// and goes).
    pub fn factorize(&mut self, mat: &SparseColMat<usize, f64>) -> Result<()> {
        let pattern = mat.symbolic();
        if pattern.col_ptr() != self.pattern.0.as_slice()
            || pattern.row_idx() != self.pattern.1.as_slice()
        {
            *self = SparseLu::analyse(mat.as_ref(), self.kernel)?;
        }
        self.factored = false;
        let params: Spec<PartialPivLuParams, f64> = Default::default();
        self.symbolic
            .factorize_numeric_lu(
                &mut self.numeric,
                mat.as_ref(),
                Par::Seq,
                MemStack::new(&mut self.factor_buf),
                params,
            )
            .map_err(|e| CimtError::Numerical(format!("sparse LU: {e:?}")))?;
        self.factored = true;
        Ok(())
    }

    /// Solves `A x = rhs` in place with the last factorization (no-op before one).
    pub fn solve_in_place(&mut self, rhs: MatMut<'_, f64>) {
        if !self.factored {
            return;
        }
        LuRef::new_unchecked(&self.symbolic, &self.numeric).solve_in_place_with_conj(
            Conj::No,
            rhs,
            Par::Seq,
            MemStack::new(&mut self.solve_buf),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use faer::sparse::Triplet;

    /// A tridiagonal matrix of order `n` (diagonal 4, off-diagonals -1), with one more entry
    /// `(n - 1, 0)` of `corner` when given.
    fn matrix(n: usize, corner: Option<f64>) -> SparseColMat<usize, f64> {
        let mut t = Vec::new();
        for i in 0..n {
            t.push(Triplet::new(i, i, 4.0));
            if i > 0 {
                t.push(Triplet::new(i, i - 1, -1.0));
                t.push(Triplet::new(i - 1, i, -1.0));
            }
        }
        if let Some(c) = corner {
            t.push(Triplet::new(n - 1, 0, c));
        }
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    /// A factorization reused for a matrix of another pattern solves that matrix: `A x = b`
    /// to 1e-12 after analysing a pattern without the corner entry and factorizing one with
    /// it, and back, for both kernels (without the new analysis the supernodal one indexed
    /// out of range and panicked).
    #[test]
    fn a_changed_pattern_is_analysed_again() {
        let n = 12;
        let (plain, cornered) = (matrix(n, None), matrix(n, Some(1.5)));
        for kernel in [LuKernel::Simplicial, LuKernel::Supernodal] {
            check_changed_pattern(kernel, &plain, &cornered);
        }
    }

    fn check_changed_pattern(
        kernel: LuKernel,
        plain: &SparseColMat<usize, f64>,
        cornered: &SparseColMat<usize, f64>,
    ) {
        let n = plain.nrows();
        let mut lu = SparseLu::analyse(plain.as_ref(), kernel).unwrap();
        for a in [cornered, plain, cornered] {
            lu.factorize(a).unwrap();
            let x: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
            let mut b = Mat::<f64>::zeros(n, 1);
            for (j, &xj) in x.iter().enumerate() {
                for (i, v) in a.as_ref().row_idx_of_col(j).zip(a.as_ref().val_of_col(j)) {
                    b[(i, 0)] += v * xj;
                }
            }
            lu.solve_in_place(b.as_mut());
            let err = (0..n).fold(0.0f64, |m, i| m.max((b[(i, 0)] - x[i]).abs()));
            assert!(err < 1e-12, "{kernel:?}: solution error {err:.3e}");
        }
    }
}
