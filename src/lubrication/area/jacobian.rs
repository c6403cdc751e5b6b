//! The complementarity rows of the area solver (the semismooth `min(P, -R/d)` form, or the JFO
//! universal-variable form), their per-row derivatives with respect to P and H, and the
//! exact (full-kernel) Jacobian product of the GMRES steps.

use super::AreaSolver;
use super::model::{Evaluation, Model};
use crate::lubrication::couette::couette_row;

/// The derivatives of one Reynolds row with respect to P and H at its stencil nodes.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Row {
    /// Stencil node indices: (i+1, i-1, i, j+1, j-1, i-2); `usize::MAX` when absent.
    pub(super) nodes: [usize; 6],
    pub(super) dp: [f64; 6],
    pub(super) dh: [f64; 6],
    /// `-w_b / d`: 0 for a cavitation (P = 0) row.
    pub(super) scale: f64,
    /// The row's own node is pressurized (its unknown is P, so its column has an elastic
    /// part); false for a cavitated node under JFO, whose unknown is its film fraction.
    pub(super) pressurized: bool,
}

pub(super) const NONE: usize = usize::MAX;

impl AreaSolver {
    /// The complementarity residual (nodes, then the load row) and the per-row derivatives.
    pub(super) fn rows(
        &self,
        m: &Model,
        ev: &Evaluation,
        phi: &[f64],
        diag: &[f64],
        with_rows: bool,
    ) -> (Vec<f64>, Vec<Row>) {
        let p = &ev.p;
        let jfo = m.mass_conserving();
        let g = m.g;
        let n = g.n();
        let mut f = vec![0.0; n + 1];
        let mut rows = Vec::new();
        if with_rows {
            rows = vec![Row::default(); n];
        }
        let cy = g.dx / (g.dy * g.dy);
        let k_sq = m.squeeze.as_ref().map_or(0.0, |q| q.0);
        for j in 0..g.ny {
            for i in 0..g.nx {
                let k = j * g.nx + i;
                if !g.is_unknown(i, j) {
                    f[k] = phi[k];
                    if with_rows {
                        rows[k].pressurized = true;
                    }
                    continue;
                }
                let b = -ev.r[k] / diag[k];
                // JFO: the Reynolds row everywhere (the film fraction carries the cavitated
                // nodes); Reynolds condition: the complementarity min(P, -R/d).
                let reynolds = jfo || p[k] > b;
                f[k] = if reynolds { b } else { p[k] };
                if !with_rows {
                    continue;
                }
                let (kn, ks) = (g.j_shift(j, 1) * g.nx + i, g.j_shift(j, -1) * g.nx + i);
                let l = &ev.locals;
                let h = &ev.h;
                let mass = |q: usize| ev.theta[q] * l[q].rho * h[q];
                let upstream2 = if i >= 2 { mass(k - 2) } else { 0.0 };
                let [c2, c1, c0, c3] = couette_row(
                    m.settings.couette,
                    i,
                    [upstream2, mass(k - 1), mass(k), mass(k + 1)],
                )
                .weights;
                let exp = 0.5 * (l[k].eps + l[k + 1].eps);
                let exm = 0.5 * (l[k].eps + l[k - 1].eps);
                let eyp = 0.5 * (l[k].eps + l[kn].eps);
                let eym = 0.5 * (l[k].eps + l[ks].eps);
                let (gxp, gxm) = (p[k + 1] - p[k], p[k] - p[k - 1]);
                let (gyp, gym) = (p[kn] - p[k], p[k] - p[ks]);
                let mut row = Row {
                    nodes: [
                        k + 1,
                        k - 1,
                        k,
                        kn,
                        ks,
                        if c2 != 0.0 { k - 2 } else { NONE },
                    ],
                    scale: if reynolds { -1.0 / diag[k] } else { 0.0 },
                    ..Default::default()
                };
                // Poiseuille parts.
                row.dp[0] = exp / g.dx + 0.5 * l[k + 1].deps_dp * gxp / g.dx;
                row.dp[1] = exm / g.dx - 0.5 * l[k - 1].deps_dp * gxm / g.dx;
                row.dp[2] = -(exp + exm) / g.dx - cy * (eyp + eym)
                    + 0.5 * l[k].deps_dp * ((gxp - gxm) / g.dx + cy * (gyp - gym));
                row.dp[3] = cy * (eyp + 0.5 * l[kn].deps_dp * gyp);
                row.dp[4] = cy * (eym - 0.5 * l[ks].deps_dp * gym);
                row.dh[0] = 0.5 * l[k + 1].deps_dh * gxp / g.dx;
                row.dh[1] = -0.5 * l[k - 1].deps_dh * gxm / g.dx;
                row.dh[2] = 0.5 * l[k].deps_dh * ((gxp - gxm) / g.dx + cy * (gyp - gym));
                row.dh[3] = 0.5 * cy * l[kn].deps_dh * gyp;
                row.dh[4] = -0.5 * cy * l[ks].deps_dh * gym;
                if jfo {
                    // A cavitated node's P is 0 whatever its film fraction: no Poiseuille part.
                    for o in 0..6 {
                        let q = row.nodes[o];
                        if q != NONE && phi[q] < 0.0 {
                            row.dp[o] = 0.0;
                        }
                    }
                }
                // Couette and squeeze parts, `-c theta rho H` at (i-1, i, i-2, i+1). A
                // cavitated node's unknown is its film fraction: its column is `-c rho H`,
                // and it has no pressure (nor elastic) part.
                for (o, c) in [(1usize, c1), (2, c0 + k_sq), (5, c2), (0, c3)] {
                    if c == 0.0 {
                        continue;
                    }
                    let q = row.nodes[o];
                    let th = ev.theta[q];
                    row.dh[o] -= c * th * l[q].rho;
                    if jfo && phi[q] < 0.0 {
                        row.dp[o] -= c * l[q].rho * h[q];
                    } else {
                        row.dp[o] -= c * th * l[q].drho * h[q];
                    }
                }
                row.pressurized = !(jfo && phi[k] < 0.0);
                if ks == kn {
                    // ny == 2 periodic: both neighbours are one node (not used: ny >= 4).
                    row.nodes[4] = NONE;
                    row.dp[3] += row.dp[4];
                    row.dh[3] += row.dh[4];
                }
                rows[k] = row;
            }
        }
        let load: f64 = p.iter().sum::<f64>() * g.dx * g.dy;
        f[n] = (load - g.load_target) / g.load_target;
        (f, rows)
    }

    /// `w = J v` with the exact (full-kernel) Jacobian.
    pub(super) fn jacobian_apply(&mut self, rows: &[Row], v: &[f64], w: &mut [f64]) {
        let g = self.g;
        let n = g.n();
        // Only pressure unknowns deform the surfaces (and carry load); a cavitated node's
        // unknown under JFO is its film fraction. Under the Reynolds condition every node is
        // a pressure unknown and `v` is used as it is.
        let vp: std::borrow::Cow<[f64]> = if rows.iter().all(|r| r.pressurized) {
            std::borrow::Cow::Borrowed(&v[..n])
        } else {
            std::borrow::Cow::Owned(
                v[..n]
                    .iter()
                    .zip(rows)
                    .map(|(&x, r)| if r.pressurized { x } else { 0.0 })
                    .collect(),
            )
        };
        let kv = self.elastic(&vp);
        let vh0 = v[n];
        for k in 0..n {
            let row = &rows[k];
            if row.scale == 0.0 {
                w[k] = v[k];
                continue;
            }
            let mut s = 0.0;
            for o in 0..6 {
                let node = row.nodes[o];
                if node == NONE {
                    continue;
                }
                s += row.dp[o] * v[node] + row.dh[o] * (kv[node] + vh0);
            }
            w[k] = row.scale * s;
        }
        w[n] = vp.iter().sum::<f64>() * g.dx * g.dy / g.load_target;
    }
}
