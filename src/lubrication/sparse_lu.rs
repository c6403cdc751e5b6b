//! A reusable sparse LU (faer, partial pivoting, COLAMD column ordering) for a fixed sparsity
//! pattern: the symbolic analysis is done once, each numeric factorization and every solve
//! reuse it and their scratch memory, sequentially (`Par::Seq`: the callers already run
//! contacts in parallel). Used for the preconditioner of the area EHL solver.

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
        })
    }

    /// Factorizes `mat`, which must have the analysed pattern.
    pub fn factorize(&mut self, mat: &SparseColMat<usize, f64>) -> Result<()> {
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
