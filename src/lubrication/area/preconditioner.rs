//! The preconditioner of the Newton–Krylov steps: the locally truncated Jacobian factorized by
//! one multigrid V-cycle or the sparse LU (selection, and the fallback to the LU), and one
//! preconditioned GMRES solve of the Newton system.

use faer::Mat;
use faer::sparse::{SparseColMat, Triplet};

use super::jacobian::{NONE, Row};
use super::{AreaPreconditioner, AreaSolver};
use crate::error::{CimtError, Result};
use crate::lubrication::krylov::{GmresReport, gmres};
use crate::lubrication::multigrid::{GridShape, Multigrid, MultigridSettings};
use crate::lubrication::sparse_lu::{LuKernel, SparseLu};

/// The factorized preconditioner of the current Jacobian.
pub(super) enum Preconditioner {
    Lu(SparseLu),
    Multigrid(Multigrid),
}

/// The sparse LU kernel of the preconditioner: faer's choice (supernodal on these grids).
/// Measured on the Mourier transient at 129^2: simplicial 2.4x slower per step.
pub(super) const LU_KERNEL: LuKernel = LuKernel::Auto;

impl AreaSolver {
    /// Factorizes the locally truncated Jacobian (P block only) into `self.lu`.
    pub(super) fn factorize(&mut self, rows: &[Row]) -> Result<()> {
        let g = self.g;
        let n = g.n();
        let w = self.settings.window as isize;
        let side = (2 * w + 1) as usize;
        let mut entries: Vec<(usize, usize, f64)> = Vec::with_capacity(n * 40);
        let mut acc: Vec<(usize, f64)> = Vec::with_capacity(64);
        for (k, row) in rows.iter().enumerate() {
            let (i, j) = (k % g.nx, k / g.nx);
            if !g.is_unknown(i, j) {
                entries.push((k, k, 1.0));
                continue;
            }
            acc.clear();
            // Pattern is the same for both branches (the symbolic factorization is reused).
            let cav = row.scale == 0.0;
            for o in 0..6 {
                let node = row.nodes[o];
                if node == NONE {
                    continue;
                }
                acc.push((node, if cav { 0.0 } else { row.dp[o] }));
                let (si, sj) = ((node % g.nx) as isize, node / g.nx);
                for dj in -w..=w {
                    let jj = if g.periodic_y {
                        g.j_shift(sj, dj)
                    } else {
                        let jj = sj as isize + dj;
                        if jj < 0 || jj >= g.ny as isize {
                            continue;
                        }
                        jj as usize
                    };
                    for di in -w..=w {
                        let ii = si + di;
                        if ii < 0 || ii >= g.nx as isize {
                            continue;
                        }
                        let kk = jj * g.nx + ii as usize;
                        let kern = self.window[((dj + w) as usize) * side + (di + w) as usize];
                        let elastic = !cav && rows[kk].pressurized;
                        acc.push((kk, if elastic { row.dh[o] * kern } else { 0.0 }));
                    }
                }
            }
            acc.sort_unstable_by_key(|e| e.0);
            let mut last = NONE;
            for &(col, val) in acc.iter() {
                let val = if cav { 0.0 } else { row.scale * val };
                if col == last {
                    if let Some(e) = entries.last_mut() {
                        e.2 += val;
                    }
                } else {
                    entries.push((k, col, val));
                    last = col;
                }
            }
            if cav {
                // Identity row: P_k = 0 (the diagonal entry is in the pattern: node k is the
                // stencil centre).
                for e in entries.iter_mut().rev() {
                    if e.0 != k {
                        break;
                    }
                    if e.1 == k {
                        e.2 = 1.0;
                    }
                }
            }
        }
        let triplets: Vec<Triplet<usize, usize, f64>> = entries
            .iter()
            .map(|&(r, c, v)| Triplet::new(r, c, v))
            .collect();
        let mat = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
            .map_err(|e| CimtError::Numerical(format!("preconditioner assembly: {e:?}")))?;
        match self.preconditioner_in_use() {
            AreaPreconditioner::SparseLu => {
                if !matches!(self.lu, Some(Preconditioner::Lu(_))) {
                    self.lu = Some(Preconditioner::Lu(SparseLu::analyse(
                        mat.as_ref(),
                        LU_KERNEL,
                    )?));
                }
                match self.lu.as_mut() {
                    Some(Preconditioner::Lu(lu)) => lu.factorize(&mat),
                    _ => Ok(()),
                }
            }
            AreaPreconditioner::Multigrid => {
                let shape = GridShape {
                    nx: g.nx,
                    ny: g.ny,
                    periodic_y: g.periodic_y,
                };
                self.lu = None;
                match Multigrid::new(&mat, shape, MultigridSettings::default()) {
                    Ok(mg) => {
                        self.lu = Some(Preconditioner::Multigrid(mg));
                        Ok(())
                    }
                    Err(_) => {
                        // A zero pivot of the line smoother: the exact LU instead.
                        self.lu_fallback = true;
                        self.factorize(rows)
                    }
                }
            }
        }
    }

    /// One GMRES solve of the Newton system `J step = rhs`, preconditioned by the cached LU.
    pub(super) fn krylov_step(
        &mut self,
        rows: &[Row],
        rhs: &[f64],
        step: &mut [f64],
        forcing: f64,
        max_products: usize,
    ) -> GmresReport {
        let n = self.g.n();
        let Some(mut pre) = self.lu.take() else {
            return GmresReport {
                iterations: 0,
                relative_residual: f64::INFINITY,
                converged: false,
            };
        };
        let (restart, max_it) = (
            self.settings.gmres_restart,
            self.settings.gmres_max_iterations.min(max_products),
        );
        let mut col = Mat::<f64>::zeros(n, 1);
        let report = gmres(
            |v, w| self.jacobian_apply(rows, v, w),
            |v, z| {
                match &mut pre {
                    Preconditioner::Lu(lu) => {
                        for k in 0..n {
                            col[(k, 0)] = v[k];
                        }
                        lu.solve_in_place(col.as_mut());
                        for k in 0..n {
                            z[k] = col[(k, 0)];
                        }
                    }
                    Preconditioner::Multigrid(mg) => mg.apply(&v[..n], &mut z[..n]),
                }
                z[n] = v[n];
            },
            rhs,
            step,
            forcing,
            restart,
            max_it,
        );
        self.lu = Some(pre);
        report
    }
}
