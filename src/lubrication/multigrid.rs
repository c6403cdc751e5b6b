//! A Galerkin geometric multigrid V-cycle for a sparse operator on a structured node grid: the
//! preconditioner of the area EHL solver (in place of a sparse LU whose fill, and so whose
//! triangular solves, grow faster than the grid).
//!
//! The operator `A` acts on the nodes of an `nx x ny` grid (row-major, x fastest; y optionally
//! periodic). The scheme is the robust pair for operators that are strongly coupled along x
//! (the EHL Couette transport and the Hertz zone's first-kind equation) and diffusive in y:
//! - **x-line Gauss–Seidel smoothing**: every x line is solved exactly (a band LU of its
//!   in-line entries, factorized once per level) with the latest values of its neighbour
//!   lines; one sweep in increasing y before the correction, one in decreasing y after it;
//! - **semi-coarsening in y**: each coarser level keeps every other x line (the last line of a
//!   non-periodic y always), the interpolation `P` is linear in y, the restriction `P^T`, and
//!   the coarse operator the Galerkin product `A_c = P^T A P` (nothing is rediscretized: any
//!   stencil, boundary rows or identity rows of cavitated nodes carry over);
//! - the coarsest level (at least [`MultigridSettings::min_coarse_lines`] lines) is solved by
//!   faer's sparse LU.
//!
//! One [`Multigrid::apply`] is one V-cycle from a zero guess: a fixed linear map, as a right
//! preconditioner of GMRES requires. It is not robust for every operator: the band LU of a
//! line does not pivot (a zero pivot is an error), and Galerkin operators of non-diffusive
//! y couplings can make the cycle a poor preconditioner; the area solver falls back to its
//! sparse LU when GMRES does not converge with it.
//!
//! Setup is planned once per operator and reused (the hierarchy is rebuilt by
//! [`Multigrid::new`] when the operator's values change; its cost is a few sparse products).
//!
//! References: Trottenberg, Oosterlee & Schüller, *Multigrid* (2001), ch. 2 and A.2 (Galerkin
//! coarse-grid operators); Briggs, Henson & McCormick, *A multigrid tutorial*, 2nd ed. (2000).

use faer::Mat;
use faer::Par;
use faer::sparse::linalg::matmul::sparse_sparse_matmul;
use faer::sparse::{SparseColMat, Triplet};

use super::sparse_lu::{LuKernel, SparseLu};
use crate::error::{CimtError, Result};

/// The node grid of one level: `nx x ny` nodes, row-major with x fastest.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridShape {
    /// Nodes along x (no periodicity).
    pub nx: usize,
    /// Nodes along y.
    pub ny: usize,
    /// Whether y is periodic (node `ny - 1` neighbours node 0).
    pub periodic_y: bool,
}

impl GridShape {
    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// True for a grid without nodes.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// V-cycle settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MultigridSettings {
    /// Line sweeps before the coarse-grid correction, in increasing y (default 1).
    pub pre_sweeps: usize,
    /// Line sweeps after it, in decreasing y (default 1: a symmetric cycle).
    pub post_sweeps: usize,
    /// y is coarsened only while the coarser level keeps at least this many lines (default
    /// 33); the coarsest level is solved directly. Measured on the area EHL Jacobian (smooth
    /// ball, 257^2, cold, back to back): 33 lines 3.5-4.5 s at 383 MPa and 7.7-8.0 s at 1 GPa;
    /// 9 lines 6.0-6.6 s and 6.4-7.0 s (more Newton steps at 383 MPa); the band-like LU of 33
    /// lines is cheap.
    pub min_coarse_lines: usize,
    /// Operator-dependent interpolation in y (default true): a node of a dropped line takes
    /// its two coarse neighbours' values weighted by its own y couplings to them, instead of
    /// their mean. Robust where the y diffusion jumps (film and contact zones, dimples).
    pub operator_dependent: bool,
}

impl Default for MultigridSettings {
    fn default() -> Self {
        MultigridSettings {
            pre_sweeps: 1,
            post_sweeps: 1,
            min_coarse_lines: 33,
            operator_dependent: true,
        }
    }
}

/// 1-D linear interpolation from a coarse line to a fine line of `n` nodes: for each fine node
/// its (up to two) coarse nodes and weights, and the coarse count. `None` when the line is too
/// short to coarsen.
#[derive(Debug, Clone)]
struct Axis {
    coarse_len: usize,
    /// Per fine node: `(coarse index, weight)` pairs; the second has weight 0 when unused.
    weights: Vec<[(usize, f64); 2]>,
}

impl Axis {
    /// Every other node (even indices), plus the last node of a non-periodic line.
    fn coarsen(n: usize, periodic: bool) -> Option<Self> {
        if (periodic && n < 8) || (!periodic && n < 5) {
            return None;
        }
        let evens = n.div_ceil(2);
        let coarse_len = if !periodic && n.is_multiple_of(2) {
            evens + 1
        } else {
            evens
        };
        let weights = (0..n)
            .map(|i| {
                if i % 2 == 0 {
                    [(i / 2, 1.0), (i / 2, 0.0)]
                } else if !periodic && i == n - 1 {
                    [(coarse_len - 1, 1.0), (coarse_len - 1, 0.0)]
                } else {
                    let right = if i + 1 == n { 0 } else { i.div_ceil(2) };
                    [((i - 1) / 2, 0.5), (right, 0.5)]
                }
            })
            .collect();
        Some(Axis {
            coarse_len,
            weights,
        })
    }
}

/// The band LU (no pivoting) of the in-line part of an operator on every x line: the line
/// smoother's exact line solves.
struct LineFactors {
    nx: usize,
    /// Sub- and super-diagonals kept.
    kl: usize,
    ku: usize,
    /// Per line, per node: the band row `[k - kl ..= k + ku]` of `L` (unit, below) and `U`.
    band: Vec<f64>,
    /// Per node: `1 / U_kk`.
    inv_pivot: Vec<f64>,
}

impl LineFactors {
    fn width(&self) -> usize {
        self.kl + self.ku + 1
    }

    /// Factorizes the in-line entries of `level`'s rows.
    fn new(shape: GridShape, row_ptr: &[usize], col: &[usize], val: &[f64]) -> Result<Self> {
        let nx = shape.nx;
        let (mut kl, mut ku) = (0usize, 0usize);
        for k in 0..shape.len() {
            let (j, i) = (k / nx, k % nx);
            for e in row_ptr[k]..row_ptr[k + 1] {
                if col[e] / nx == j && val[e] != 0.0 {
                    let ic = col[e] % nx;
                    kl = kl.max(i.saturating_sub(ic));
                    ku = ku.max(ic.saturating_sub(i));
                }
            }
        }
        let mut f = LineFactors {
            nx,
            kl,
            ku,
            band: vec![0.0; shape.len() * (kl + ku + 1)],
            inv_pivot: vec![0.0; shape.len()],
        };
        let w = f.width();
        for k in 0..shape.len() {
            let (j, i) = (k / nx, k % nx);
            for e in row_ptr[k]..row_ptr[k + 1] {
                if col[e] / nx == j {
                    let ic = col[e] % nx;
                    f.band[k * w + kl + ic - i] += val[e];
                }
            }
        }
        for j in 0..shape.ny {
            let line = &mut f.band[j * nx * w..(j + 1) * nx * w];
            for i in 0..nx {
                let pivot = line[i * w + kl];
                f.inv_pivot[j * nx + i] = 1.0 / pivot;
                if !(pivot.is_finite() && pivot.abs() > 1e-300) {
                    return Err(CimtError::Numerical(format!(
                        "multigrid line smoother: pivot {pivot} at node ({i}, {j}) of a {}x{} \
                         level",
                        shape.nx, shape.ny
                    )));
                }
                // Eliminate column i from the rows below it.
                for r in i + 1..(i + kl + 1).min(nx) {
                    let off = kl + i - r;
                    let m = line[r * w + off] / pivot;
                    line[r * w + off] = m;
                    for c in i + 1..=(i + ku).min(nx - 1) {
                        line[r * w + kl + c - r] -= m * line[i * w + kl + c - i];
                    }
                }
            }
        }
        Ok(f)
    }

    /// Solves line `j` in place.
    fn solve(&self, j: usize, x: &mut [f64]) {
        let (nx, kl, ku, w) = (self.nx, self.kl, self.ku, self.width());
        let line = &self.band[j * nx * w..(j + 1) * nx * w];
        let inv = &self.inv_pivot[j * nx..(j + 1) * nx];
        for i in 0..nx {
            let mut s = x[i];
            for c in i.saturating_sub(kl)..i {
                s -= line[i * w + kl + c - i] * x[c];
            }
            x[i] = s;
        }
        for i in (0..nx).rev() {
            let mut s = x[i];
            for c in i + 1..=(i + ku).min(nx - 1) {
                s -= line[i * w + kl + c - i] * x[c];
            }
            x[i] = s * inv[i];
        }
    }
}

/// Interpolation in y from the next coarser level: per fine line its (up to two) coarse lines
/// (from the [`Axis`]), per fine node the weights of those two lines.
struct LineInterpolation {
    axis: Axis,
    nx: usize,
    weights: Vec<[f64; 2]>,
}

impl LineInterpolation {
    /// Linear weights, or, `operator_dependent`, for a node of a dropped line `j`, weights
    /// proportional to its couplings `-a` to lines `j - 1` and `j + 1` (their negative parts;
    /// the mean where it has none).
    fn new(level: &Level, axis: Axis, operator_dependent: bool) -> Self {
        let (nx, ny) = (level.shape.nx, level.shape.ny);
        let mut weights = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            let lines = axis.weights[j];
            for i in 0..nx {
                let mut w = [lines[0].1, lines[1].1];
                if operator_dependent && w[1] != 0.0 {
                    let k = j * nx + i;
                    let (below, above) = (j - 1, (j + 1) % ny);
                    let (mut sb, mut sa) = (0.0, 0.0);
                    for e in level.off_ptr[k]..level.off_ptr[k + 1] {
                        let line = level.off_col[e] / nx;
                        if line == below {
                            sb -= level.off_val[e];
                        } else if line == above {
                            sa -= level.off_val[e];
                        }
                    }
                    let (sb, sa) = (f64::max(sb, 0.0), f64::max(sa, 0.0));
                    if sb + sa > 0.0 {
                        w = [sb / (sb + sa), sa / (sb + sa)];
                    }
                }
                weights.push(w);
            }
        }
        LineInterpolation { axis, nx, weights }
    }

    /// The interpolation matrix `P` (fine x coarse).
    fn matrix(&self) -> Result<SparseColMat<usize, f64>> {
        let nx = self.nx;
        let ny = self.axis.weights.len();
        let mut t = Vec::with_capacity(nx * ny * 2);
        for j in 0..ny {
            for i in 0..nx {
                let k = j * nx + i;
                for (o, &(cj, _)) in self.axis.weights[j].iter().enumerate() {
                    let w = self.weights[k][o];
                    if w != 0.0 {
                        t.push(Triplet::new(k, cj * nx + i, w));
                    }
                }
            }
        }
        SparseColMat::try_new_from_triplets(nx * ny, nx * self.axis.coarse_len, &t)
            .map_err(|e| CimtError::Numerical(format!("multigrid interpolation: {e:?}")))
    }

    /// `coarse += P^T fine`.
    fn restrict(&self, fine: &[f64], coarse: &mut [f64]) {
        let nx = self.nx;
        for (j, lines) in self.axis.weights.iter().enumerate() {
            let r = &fine[j * nx..(j + 1) * nx];
            let w = &self.weights[j * nx..(j + 1) * nx];
            for (o, &(cj, _)) in lines.iter().enumerate() {
                let b = &mut coarse[cj * nx..(cj + 1) * nx];
                for i in 0..nx {
                    b[i] += w[i][o] * r[i];
                }
            }
        }
    }

    /// `fine += P coarse`.
    fn prolong(&self, coarse: &[f64], fine: &mut [f64]) {
        let nx = self.nx;
        for (j, lines) in self.axis.weights.iter().enumerate() {
            let x = &mut fine[j * nx..(j + 1) * nx];
            let w = &self.weights[j * nx..(j + 1) * nx];
            for (o, &(cj, _)) in lines.iter().enumerate() {
                let c = &coarse[cj * nx..(cj + 1) * nx];
                for i in 0..nx {
                    x[i] += w[i][o] * c[i];
                }
            }
        }
    }
}

/// One level: its operator in compressed rows (split into the in-line part, factorized per x
/// line, and the coupling to other lines), and the interpolation from the next coarser level.
struct Level {
    shape: GridShape,
    row_ptr: Vec<usize>,
    col: Vec<usize>,
    val: Vec<f64>,
    /// Entries coupling a node to other x lines.
    off_ptr: Vec<usize>,
    off_col: Vec<usize>,
    off_val: Vec<f64>,
    lines: LineFactors,
    /// Interpolation in y from the next level (absent on the coarsest).
    to_coarse: Option<LineInterpolation>,
    x: Vec<f64>,
    b: Vec<f64>,
    r: Vec<f64>,
    line: Vec<f64>,
}

impl Level {
    fn new(shape: GridShape, a: &SparseColMat<usize, f64>) -> Result<Self> {
        let csr = a
            .as_ref()
            .to_row_major()
            .map_err(|e| CimtError::Numerical(format!("multigrid operator: {e:?}")))?;
        let n = shape.len();
        let nx = shape.nx;
        let (all_ptr, all_col, all_val) = (
            csr.symbolic().row_ptr(),
            csr.symbolic().col_idx(),
            csr.val(),
        );
        let (mut row_ptr, mut col, mut val) = (vec![0], Vec::new(), Vec::new());
        for k in 0..n {
            for e in all_ptr[k]..all_ptr[k + 1] {
                if all_val[e] != 0.0 {
                    col.push(all_col[e]);
                    val.push(all_val[e]);
                }
            }
            row_ptr.push(col.len());
        }
        let (mut off_ptr, mut off_col, mut off_val) = (vec![0], Vec::new(), Vec::new());
        for k in 0..n {
            for e in row_ptr[k]..row_ptr[k + 1] {
                if col[e] / nx != k / nx && val[e] != 0.0 {
                    off_col.push(col[e]);
                    off_val.push(val[e]);
                }
            }
            off_ptr.push(off_col.len());
        }
        let lines = LineFactors::new(shape, &row_ptr, &col, &val)?;
        Ok(Level {
            shape,
            row_ptr,
            col,
            val,
            off_ptr,
            off_col,
            off_val,
            lines,
            to_coarse: None,
            x: vec![0.0; n],
            b: vec![0.0; n],
            r: vec![0.0; n],
            line: vec![0.0; nx],
        })
    }

    /// One x-line Gauss–Seidel sweep on `A x = b`: each line solved exactly with its
    /// neighbours' latest values, lines in increasing (or decreasing) y.
    fn sweep(&mut self, reverse: bool) {
        let (nx, ny) = (self.shape.nx, self.shape.ny);
        for jj in 0..ny {
            let j = if reverse { ny - 1 - jj } else { jj };
            for i in 0..nx {
                let k = j * nx + i;
                let mut s = self.b[k];
                for e in self.off_ptr[k]..self.off_ptr[k + 1] {
                    s -= self.off_val[e] * self.x[self.off_col[e]];
                }
                self.line[i] = s;
            }
            self.lines.solve(j, &mut self.line);
            self.x[j * nx..(j + 1) * nx].copy_from_slice(&self.line);
        }
    }

    /// `r = b - A x`.
    fn residual(&mut self) {
        for k in 0..self.shape.len() {
            let mut s = self.b[k];
            for e in self.row_ptr[k]..self.row_ptr[k + 1] {
                s -= self.val[e] * self.x[self.col[e]];
            }
            self.r[k] = s;
        }
    }
}

/// A V-cycle hierarchy for one operator.
pub struct Multigrid {
    settings: MultigridSettings,
    levels: Vec<Level>,
    coarse_lu: SparseLu,
    coarse_rhs: Mat<f64>,
}

impl Multigrid {
    /// Builds the hierarchy of `a` (square, `shape.len()` rows) down to the coarsest level
    /// that keeps `settings.min_coarse_lines` lines, which is factorized.
    /// Fails on a zero diagonal (Gauss–Seidel needs one) or a singular coarsest operator.
    pub fn new(
        a: &SparseColMat<usize, f64>,
        shape: GridShape,
        settings: MultigridSettings,
    ) -> Result<Self> {
        if a.nrows() != shape.len() || a.ncols() != shape.len() {
            return Err(CimtError::Numerical(format!(
                "multigrid: operator {}x{} on a {}x{} grid",
                a.nrows(),
                a.ncols(),
                shape.nx,
                shape.ny
            )));
        }
        let mut levels = Vec::new();
        let mut op = a.clone();
        let mut shape = shape;
        loop {
            let mut level = Level::new(shape, &op)?;
            let ay = Axis::coarsen(shape.ny, shape.periodic_y);
            let Some(ay) = ay.filter(|a| a.coarse_len >= settings.min_coarse_lines) else {
                levels.push(level);
                break;
            };
            let interp = LineInterpolation::new(&level, ay, settings.operator_dependent);
            let p = interp.matrix()?;
            let ap = sparse_sparse_matmul(op.as_ref(), p.as_ref(), 1.0, Par::Seq)
                .map_err(|e| CimtError::Numerical(format!("multigrid A P: {e:?}")))?;
            let pt = p
                .as_ref()
                .transpose()
                .to_col_major()
                .map_err(|e| CimtError::Numerical(format!("multigrid P^T: {e:?}")))?;
            op = sparse_sparse_matmul(pt.as_ref(), ap.as_ref(), 1.0, Par::Seq)
                .map_err(|e| CimtError::Numerical(format!("multigrid P^T A P: {e:?}")))?;
            shape = GridShape {
                nx: shape.nx,
                ny: interp.axis.coarse_len,
                periodic_y: shape.periodic_y,
            };
            level.to_coarse = Some(interp);
            levels.push(level);
        }
        let mut coarse_lu = SparseLu::analyse(op.as_ref(), LuKernel::Auto)?;
        coarse_lu.factorize(&op)?;
        let coarse_rhs = Mat::zeros(shape.len(), 1);
        Ok(Multigrid {
            settings,
            levels,
            coarse_lu,
            coarse_rhs,
        })
    }

    /// Whether `shape` has a coarser level under `settings` (otherwise the "cycle" would be
    /// the direct solve alone).
    pub fn coarsens(shape: GridShape, settings: &MultigridSettings) -> bool {
        Axis::coarsen(shape.ny, shape.periodic_y)
            .is_some_and(|a| a.coarse_len >= settings.min_coarse_lines)
    }

    /// Number of levels, the directly solved one included.
    pub fn depth(&self) -> usize {
        self.levels.len()
    }

    /// The grids of the levels, finest first.
    pub fn shapes(&self) -> Vec<GridShape> {
        self.levels.iter().map(|l| l.shape).collect()
    }

    /// One V-cycle on `A x = b` from `x = 0`: writes the approximation to `x`.
    pub fn apply(&mut self, b: &[f64], x: &mut [f64]) {
        let n = self.levels[0].shape.len();
        self.levels[0].b.copy_from_slice(&b[..n]);
        self.cycle(0);
        x[..n].copy_from_slice(&self.levels[0].x);
    }

    fn cycle(&mut self, l: usize) {
        let s = self.settings;
        if l + 1 == self.levels.len() {
            let level = &mut self.levels[l];
            for (k, &v) in level.b.iter().enumerate() {
                self.coarse_rhs[(k, 0)] = v;
            }
            self.coarse_lu.solve_in_place(self.coarse_rhs.as_mut());
            for (k, v) in level.x.iter_mut().enumerate() {
                *v = self.coarse_rhs[(k, 0)];
            }
            return;
        }
        {
            let level = &mut self.levels[l];
            level.x.iter_mut().for_each(|v| *v = 0.0);
            for _ in 0..s.pre_sweeps {
                level.sweep(false);
            }
            level.residual();
        }
        let (fine, rest) = self.levels.split_at_mut(l + 1);
        let (fine, coarse) = (&mut fine[l], &mut rest[0]);
        let Some(ay) = fine.to_coarse.as_ref() else {
            return;
        };
        coarse.b.iter_mut().for_each(|v| *v = 0.0);
        ay.restrict(&fine.r, &mut coarse.b);
        self.cycle(l + 1);
        let (fine, rest) = self.levels.split_at_mut(l + 1);
        let (fine, coarse) = (&mut fine[l], &rest[0]);
        let Some(ay) = fine.to_coarse.as_ref() else {
            return;
        };
        ay.prolong(&coarse.x, &mut fine.x);
        for _ in 0..s.post_sweeps {
            fine.sweep(true);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_coarsening_keeps_even_nodes_and_the_last() {
        let a = Axis::coarsen(6, false).unwrap();
        assert_eq!(a.coarse_len, 4);
        assert_eq!(a.weights[5][0], (3, 1.0));
        assert_eq!(a.weights[3], [(1, 0.5), (2, 0.5)]);
        let p = Axis::coarsen(8, true).unwrap();
        assert_eq!(p.coarse_len, 4);
        assert_eq!(p.weights[7], [(3, 0.5), (0, 0.5)]);
        assert!(Axis::coarsen(4, false).is_none());
        // Linear functions are interpolated exactly on a non-periodic axis.
        let b = Axis::coarsen(9, false).unwrap();
        for (i, w) in b.weights.iter().enumerate() {
            let v: f64 = w.iter().map(|&(c, wt)| wt * (2 * c) as f64).sum();
            assert!((v - i as f64).abs() < 1e-15);
        }
    }

    /// Row-major dense copy of a sparse matrix.
    fn dense(a: &SparseColMat<usize, f64>) -> Vec<Vec<f64>> {
        let mut d = vec![vec![0.0; a.ncols()]; a.nrows()];
        let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
        for c in 0..a.ncols() {
            for e in cp[c]..cp[c + 1] {
                d[ri[e]][c] += v[e];
            }
        }
        d
    }

    /// A variable-coefficient convection–diffusion operator: diffusion `d(y)` in x and y,
    /// second-order upwind convection in +x of strength `c`, identity rows on the
    /// non-periodic boundary.
    fn operator(shape: GridShape, c: f64) -> SparseColMat<usize, f64> {
        let (nx, ny) = (shape.nx, shape.ny);
        let mut t = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let k = j * nx + i;
                let edge_y = !shape.periodic_y && (j == 0 || j == ny - 1);
                if i == 0 || i == nx - 1 || edge_y {
                    t.push(Triplet::new(k, k, 1.0));
                    continue;
                }
                let d = 1.0 + 0.8 * (6.0 * j as f64 / ny as f64).sin();
                let up = |dj: isize| (j as isize + dj).rem_euclid(ny as isize) as usize * nx + i;
                let (c0, c1, c2) = if i >= 2 {
                    (1.5, -2.0, 0.5)
                } else {
                    (1.0, -1.0, 0.0)
                };
                t.push(Triplet::new(k, k, 4.0 * d + c * c0));
                t.push(Triplet::new(k, k + 1, -d));
                t.push(Triplet::new(k, k - 1, -d + c * c1));
                if c2 != 0.0 {
                    t.push(Triplet::new(k, k - 2, c * c2));
                }
                t.push(Triplet::new(k, up(1), -d));
                t.push(Triplet::new(k, up(-1), -d));
            }
        }
        SparseColMat::try_new_from_triplets(shape.len(), shape.len(), &t).unwrap()
    }

    fn apply(a: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; a.nrows()];
        let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
        for c in 0..a.ncols() {
            for e in cp[c]..cp[c + 1] {
                y[ri[e]] += v[e] * x[c];
            }
        }
        y
    }

    fn norm(v: &[f64]) -> f64 {
        v.iter().map(|a| a * a).sum::<f64>().sqrt()
    }

    /// Runs V-cycles as a stationary iteration; returns the mean residual reduction per
    /// cycle and the final relative error against the exact (sparse LU) solution.
    /// Twelve V-cycles of `settings` on `a x = b` (a fixed pseudo-random `b`) as a stationary
    /// iteration: the mean residual reduction per cycle, the iterate, `b` and the depth.
    fn stationary(
        a: &SparseColMat<usize, f64>,
        shape: GridShape,
        settings: MultigridSettings,
    ) -> (f64, Vec<f64>, Vec<f64>, usize) {
        let n = shape.len();
        let b: Vec<f64> = (0..n)
            .map(|k| ((k * 7919) % 101) as f64 / 50.0 - 1.0)
            .collect();
        let mut mg = Multigrid::new(a, shape, settings).unwrap();
        let mut x = vec![0.0; n];
        let r0 = norm(&b);
        let cycles = 12;
        let mut rn = r0;
        for _ in 0..cycles {
            let ax = apply(a, &x);
            let r: Vec<f64> = b.iter().zip(&ax).map(|(b, a)| b - a).collect();
            rn = norm(&r);
            let mut dx = vec![0.0; n];
            mg.apply(&r, &mut dx);
            x.iter_mut().zip(&dx).for_each(|(x, d)| *x += d);
        }
        let rate = (rn / r0).powf(1.0 / (cycles - 1) as f64);
        (rate, x, b, mg.depth())
    }

    fn cycle_rate(shape: GridShape, c: f64, settings: MultigridSettings) -> (f64, f64, usize) {
        let a = operator(shape, c);
        let n = shape.len();
        let (rate, x, b, depth) = stationary(&a, shape, settings);
        let mut lu = SparseLu::analyse(a.as_ref(), LuKernel::Auto).unwrap();
        lu.factorize(&a).unwrap();
        let mut exact = Mat::<f64>::zeros(n, 1);
        for k in 0..n {
            exact[(k, 0)] = b[k];
        }
        lu.solve_in_place(exact.as_mut());
        let err: f64 = (0..n)
            .map(|k| (x[k] - exact[(k, 0)]).powi(2))
            .sum::<f64>()
            .sqrt();
        let xn: f64 = (0..n).map(|k| exact[(k, 0)].powi(2)).sum::<f64>().sqrt();
        (rate, err / xn, depth)
    }

    #[test]
    fn v_cycle_converges_on_diffusion_and_convection_diffusion() {
        let s = MultigridSettings {
            min_coarse_lines: 5,
            ..Default::default()
        };
        // Diffusion, 129 x 129 non-periodic: levels 129, 65, 33, 17, 9, 5 lines.
        let shape = GridShape {
            nx: 129,
            ny: 129,
            periodic_y: false,
        };
        let (rate, err, depth) = cycle_rate(shape, 0.0, s);
        assert_eq!(depth, 6);
        assert!(rate < 0.2, "diffusion: {rate}");
        assert!(err < 1e-8, "diffusion: {err}");
        // Convection-dominated (cell Peclet 40), periodic y with an even line count.
        let shape = GridShape {
            nx: 96,
            ny: 64,
            periodic_y: true,
        };
        let (rate, err, depth) = cycle_rate(shape, 40.0, s);
        assert_eq!(depth, 4);
        assert!(rate < 0.2, "convection: {rate}");
        assert!(err < 1e-8, "convection: {err}");
    }

    /// Diffusion whose coefficient jumps by 1e4 across bands of five lines (thick film beside
    /// contact): with linear interpolation in y the V-cycle slows to a measured 0.42 per
    /// cycle, the operator-dependent one keeps 0.17 (as on smooth coefficients); asserted
    /// < 0.2 and the linear one more than twice slower.
    #[test]
    fn operator_dependent_interpolation_survives_jumping_coefficients() {
        let shape = GridShape {
            nx: 33,
            ny: 129,
            periodic_y: false,
        };
        let (nx, ny) = (shape.nx, shape.ny);
        let coeff = |j: usize| if (j / 5).is_multiple_of(2) { 1.0 } else { 1e-4 };
        let mut t = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let k = j * nx + i;
                if i == 0 || i == nx - 1 || j == 0 || j == ny - 1 {
                    t.push(Triplet::new(k, k, 1.0));
                    continue;
                }
                // Face coefficients: harmonic means of the line coefficients.
                let face = |a: f64, b: f64| 2.0 * a * b / (a + b);
                let (dn, ds) = (face(coeff(j), coeff(j + 1)), face(coeff(j), coeff(j - 1)));
                let dx = coeff(j);
                t.push(Triplet::new(k, k, 2.0 * dx + dn + ds));
                t.push(Triplet::new(k, k + 1, -dx));
                t.push(Triplet::new(k, k - 1, -dx));
                t.push(Triplet::new(k, k + nx, -dn));
                t.push(Triplet::new(k, k - nx, -ds));
            }
        }
        let a = SparseColMat::try_new_from_triplets(shape.len(), shape.len(), &t).unwrap();
        let rate = |operator_dependent| {
            let s = MultigridSettings {
                min_coarse_lines: 5,
                operator_dependent,
                ..Default::default()
            };
            stationary(&a, shape, s).0
        };
        let (linear, dependent) = (rate(false), rate(true));
        assert!(dependent < 0.2, "operator-dependent: {dependent}");
        assert!(linear > 2.0 * dependent, "linear {linear} vs {dependent}");
    }

    #[test]
    fn coarse_operator_is_the_galerkin_product() {
        let shape = GridShape {
            nx: 7,
            ny: 9,
            periodic_y: false,
        };
        let a = operator(shape, 3.0);
        let s = MultigridSettings {
            min_coarse_lines: 3,
            ..Default::default()
        };
        let mg = Multigrid::new(&a, shape, s).unwrap();
        assert_eq!(
            mg.shapes()[1],
            GridShape {
                nx: 7,
                ny: 5,
                periodic_y: false
            }
        );
        // The operator-dependent weights of a dropped line: its y couplings, normalized (the
        // operator's y coupling is -d(y) on both sides, so the mean in the interior).
        let ip = mg.levels[0].to_coarse.as_ref().unwrap();
        let ad = dense(&a);
        for j in (1..9).step_by(2) {
            for i in 1..6 {
                let k = j * 7 + i;
                let (below, above) = (-ad[k][k - 7], -ad[k][k + 7]);
                let w = ip.weights[k];
                assert!((w[0] - below / (below + above)).abs() < 1e-15, "{w:?}");
                assert!((w[0] + w[1] - 1.0).abs() < 1e-15);
            }
        }
        // Naive dense P^T A P from those weights.
        let (n, nc) = (63, 35);
        let mut p = vec![vec![0.0; nc]; n];
        for j in 0..9 {
            for i in 0..7 {
                let k = j * 7 + i;
                for (o, &(cj, _)) in ip.axis.weights[j].iter().enumerate() {
                    p[k][cj * 7 + i] += ip.weights[k][o];
                }
            }
        }
        let level = &mg.levels[1];
        let mut coarse = vec![vec![0.0; nc]; nc];
        for (k, row) in coarse.iter_mut().enumerate() {
            for e in level.row_ptr[k]..level.row_ptr[k + 1] {
                row[level.col[e]] += level.val[e];
            }
        }
        let mut worst = 0.0f64;
        for r in 0..nc {
            for c in 0..nc {
                let mut v = 0.0;
                for f in 0..n {
                    for g in 0..n {
                        v += p[f][r] * ad[f][g] * p[g][c];
                    }
                }
                worst = worst.max((v - coarse[r][c]).abs());
            }
        }
        assert!(worst < 1e-12, "{worst}");
    }

    #[test]
    fn line_factors_solve_each_line_exactly() {
        // Lines of a 12 x 3 operator: the band solve against the dense solve of the line.
        let shape = GridShape {
            nx: 12,
            ny: 3,
            periodic_y: true,
        };
        let a = operator(shape, 5.0);
        let level = Level::new(shape, &a).unwrap();
        assert_eq!((level.lines.kl, level.lines.ku), (2, 1));
        let ad = dense(&a);
        for j in 0..3 {
            let rhs: Vec<f64> = (0..12).map(|i| (i as f64 * 0.7 + j as f64).cos()).collect();
            let mut x = rhs.clone();
            level.lines.solve(j, &mut x);
            for (i, r) in rhs.iter().enumerate() {
                let k = j * 12 + i;
                let s: f64 = (0..12).map(|c| ad[k][j * 12 + c] * x[c]).sum();
                assert!((s - r).abs() < 1e-12, "line {j} node {i}: {s} vs {r}");
            }
        }
    }

    #[test]
    fn zero_pivot_is_an_error_not_a_panic() {
        let shape = GridShape {
            nx: 6,
            ny: 6,
            periodic_y: true,
        };
        let t: Vec<Triplet<usize, usize, f64>> = (0..36)
            .map(|k| Triplet::new(k, (k + 6) % 36, 1.0))
            .collect();
        let a = SparseColMat::try_new_from_triplets(36, 36, &t).unwrap();
        assert!(Multigrid::new(&a, shape, MultigridSettings::default()).is_err());
    }
}
