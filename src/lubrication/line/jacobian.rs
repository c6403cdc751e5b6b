//! The complementarity form `min(P_i, -R_i/d_i, c H_i) = 0` of the cavitation and contact
//! conditions, its row scaling `d_i`, and the structured Jacobian `[A + B K | c ; l 1^T | 0]`
//! of the Newton system (matrix-free product, dense form, banded pressure block).

use std::f64::consts::PI;

use super::linear::BandLu;
use super::model::{Evaluation, Model};
use crate::lubrication::deformation::LineDeformation;

/// The branch of the complementarity function a node's row takes at a Newton iterate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Row {
    /// `P_i = 0`: the film ruptured (cavitation), an identity row.
    Cavitated,
    /// `-R_i/d_i = 0`: the Reynolds equation.
    Reynolds,
    /// `c H_i = 0`: the surfaces touch; the node's pressure is the contact pressure that
    /// keeps the film at zero (the mixed regime's asperity contact).
    Contact,
}

/// The scaling `c = 1/|K_0|` of the contact rows `c H_i`: the elastic self-influence
/// `dH_i/dP_i` inverted, so that `c H_i` is the pressure change that closes the film locally,
/// in units of P like the other two branches.
pub(super) fn contact_scale<D: LineDeformation>(def: &D) -> f64 {
    1.0 / def.diagonal().abs().max(1e-300)
}

/// The complementarity residual F (n - 1 entries: interior nodes, then load) in the min form
/// `phi = min(P_i, -R_i/d_i, c H_i)` (the last only with `contact = Some(c)`), and the branch
/// each node's row takes. Its zeros are the cavitated nodes (`P = 0`, `R <= 0`, `H >= 0`),
/// the lubricated ones (`R = 0`, `P >= 0`, `H >= 0`) and the touching ones (`H = 0`,
/// `P >= 0`, `R <= 0`: the film's mass arriving there is no more than the pressure drives
/// away), so no film is negative.
pub(super) fn complementarity(
    ev: &Evaluation,
    p: &[f64],
    diag: &[f64],
    dx: f64,
    load_target: f64,
    contact: Option<f64>,
) -> (Vec<f64>, Vec<Row>) {
    let n = p.len();
    let mut f = vec![0.0; n - 1];
    let mut rows = vec![Row::Cavitated; n];
    for i in 1..n - 1 {
        let a = p[i];
        let b = -ev.r[i] / diag[i];
        let (mut v, mut row) = if a <= b {
            (a, Row::Cavitated)
        } else {
            (b, Row::Reynolds)
        };
        if let Some(c) = contact {
            let h = c * ev.h[i];
            if h < v {
                (v, row) = (h, Row::Contact);
            }
        }
        f[i - 1] = v;
        rows[i] = row;
    }
    let load: f64 = p.iter().sum::<f64>() * dx;
    f[n - 2] = (load - load_target) / load_target;
    (f, rows)
}

/// The positive scaling `d_i` of the complementarity rows: the Poiseuille diagonal plus the
/// elastic self-influence of the Couette term, `(eps_{i+1/2} + eps_{i-1/2})/dX + rho_i K_0`
/// (plus the compressibility part). Any positive scaling gives the same solution set; this one
/// makes `-R_i/d_i` the local (Gauss–Seidel) pressure update, so `min(P_i, -R_i/d_i) = 0` is
/// the Christopherson condition.
pub(super) fn diagonal<D: LineDeformation>(
    m: &Model,
    def: &D,
    ev: &Evaluation,
    p: &[f64],
) -> Vec<f64> {
    let n = p.len();
    let dx = m.settings.dx();
    let k0 = def.diagonal();
    (0..n)
        .map(|i| {
            if i == 0 || i == n - 1 {
                return 1.0;
            }
            let ep = 0.5 * (ev.locals[i].eps + ev.locals[i + 1].eps);
            let em = 0.5 * (ev.locals[i].eps + ev.locals[i - 1].eps);
            let v =
                (ep + em) / dx + ev.locals[i].rho * k0.abs() + (ev.locals[i].drho * ev.h[i]).abs();
            v.max(1e-300)
        })
        .collect()
}

/// The Jacobian of F in structured form. Rows `r = 0..N-3` are the complementarity rows of the
/// interior nodes `i = r + 1`, row `N-2` the load row; columns `0..N-3` are `P_1..P_{N-2}`,
/// column `N-2` is `H0`:
/// `J = [A + B K_int | c ; l 1^T | 0]`, with `A` the direct pressure derivatives (band offsets
/// -2..=1, the `dphi/da` weight on the diagonal), `B` the film derivatives (row `r` couples the
/// films of nodes `r-1..=r+2`), `K_int` the interior columns of the elastic kernel, `c = B 1`
/// the film constant column and `l = dX/(pi/2)` the load row. A contact row is `c H_i`: no
/// direct pressure part, the film of its own node with weight `c`.
pub(super) struct StructuredJacobian {
    /// Per row: coefficients of the columns `r + o - 2`, `o = 0..4`.
    pub(super) a: Vec<[f64; 4]>,
    /// Per row: coefficients of the films of nodes `r + o - 1`, `o = 0..4`.
    pub(super) b: Vec<[f64; 4]>,
    /// The `H0` column.
    pub(super) c: Vec<f64>,
    /// The load-row entry of every pressure column.
    pub(super) load: f64,
}

impl StructuredJacobian {
    pub(super) fn new(
        m: &Model,
        ev: &Evaluation,
        p: &[f64],
        diag: &[f64],
        rows: &[Row],
        contact_scale: f64,
    ) -> Self {
        let settings = m.settings;
        let n = p.len();
        let dx = settings.dx();
        let load_target = 0.5 * PI;
        let mut a = vec![[0.0f64; 4]; n - 2];
        let mut b = vec![[0.0f64; 4]; n - 2];
        let mut c = vec![0.0f64; n - 2];
        for i in 1..n - 1 {
            let r = i - 1;
            match rows[i] {
                Row::Cavitated => {
                    a[r][2] = 1.0;
                    continue;
                }
                Row::Contact => {
                    // Film of node i (offset 2) and the H0 column.
                    b[r][2] = contact_scale;
                    c[r] = contact_scale;
                    continue;
                }
                Row::Reynolds => {}
            }
            let l = &ev.locals;
            let mass = |k: usize| l[k].rho * ev.h[k];
            let upstream2 = if i >= 2 { mass(i - 2) } else { 0.0 };
            let [c2, c1, c0, c3] = m
                .couette_row(i, [upstream2, mass(i - 1), mass(i), mass(i + 1)])
                .weights;
            let ep = 0.5 * (l[i].eps + l[i + 1].eps);
            let em = 0.5 * (l[i].eps + l[i - 1].eps);
            let gp = p[i + 1] - p[i];
            let gm = p[i] - p[i - 1];
            // Direct pressure derivatives.
            let mut dp = [0.0f64; 4]; // P_{i-2}, P_{i-1}, P_i, P_{i+1}
            dp[3] = ep / dx + 0.5 * l[i + 1].deps_dp * gp / dx;
            if c3 != 0.0 {
                dp[3] -= c3 * l[i + 1].drho * ev.h[i + 1];
            }
            let k_sq = m.squeeze.as_ref().map_or(0.0, |q| q.k * q.a0[i]);
            dp[2] = -(ep + em) / dx + 0.5 * l[i].deps_dp * (gp - gm) / dx
                - (c0 + k_sq) * l[i].drho * ev.h[i];
            dp[1] = em / dx - 0.5 * l[i - 1].deps_dp * gm / dx - c1 * l[i - 1].drho * ev.h[i - 1];
            if c2 != 0.0 {
                dp[0] = -c2 * l[i - 2].drho * ev.h[i - 2];
            }
            // Film derivatives.
            let mut dh = [0.0f64; 4];
            dh[3] = 0.5 * l[i + 1].deps_dh * gp / dx;
            if c3 != 0.0 {
                dh[3] -= c3 * l[i + 1].rho;
            }
            dh[2] = 0.5 * l[i].deps_dh * (gp - gm) / dx - (c0 + k_sq) * l[i].rho;
            dh[1] = -0.5 * l[i - 1].deps_dh * gm / dx - c1 * l[i - 1].rho;
            if c2 != 0.0 {
                dh[0] = -c2 * l[i - 2].rho;
            }
            let scale = -1.0 / diag[i];
            for (o, &d) in dp.iter().enumerate() {
                let node = i + o;
                if (2..n + 1).contains(&node) {
                    let node = node - 2;
                    if node >= 1 && node <= n - 2 {
                        a[r][o] += scale * d;
                    }
                }
            }
            let mut dh0 = 0.0;
            for (o, &d) in dh.iter().enumerate() {
                if d == 0.0 || i + o < 2 {
                    continue;
                }
                dh0 += d;
                b[r][o] = scale * d;
            }
            c[r] = scale * dh0;
        }
        StructuredJacobian {
            a,
            b,
            c,
            load: dx / load_target,
        }
    }

    /// Number of unknowns (`N - 1`).
    pub(super) fn len(&self) -> usize {
        self.c.len() + 1
    }

    /// `out = J v` with one kernel application (`e`, `u`: scratch of N entries).
    pub(super) fn apply<D: LineDeformation>(
        &self,
        def: &mut D,
        v: &[f64],
        out: &mut [f64],
        e: &mut [f64],
        u: &mut [f64],
    ) {
        let np = self.c.len();
        let n = np + 2;
        e[0] = 0.0;
        e[n - 1] = 0.0;
        e[1..n - 1].copy_from_slice(&v[..np]);
        def.apply(e, u);
        let vh = v[np];
        for r in 0..np {
            let (ar, br) = (&self.a[r], &self.b[r]);
            let mut s = self.c[r] * vh;
            for o in 0..4 {
                // Column r + o - 2 (pressure), node r + o - 1 (film).
                if r + o >= 2 && r + o - 2 < np {
                    s += ar[o] * v[r + o - 2];
                }
                if r + o >= 1 {
                    s += br[o] * u[r + o - 1];
                }
            }
            out[r] = s;
        }
        out[np] = self.load * v[..np].iter().sum::<f64>();
    }

    /// The dense Jacobian (row-major, `len()^2`).
    pub(super) fn dense(&self, kernel: &[f64], jac: &mut [f64]) {
        let np = self.c.len();
        let nu = np + 1;
        jac.iter_mut().for_each(|v| *v = 0.0);
        for r in 0..np {
            let row = &mut jac[r * nu..(r + 1) * nu];
            for o in 0..4 {
                if r + o >= 2 && r + o - 2 < np {
                    row[r + o - 2] = self.a[r][o];
                }
            }
            for o in 0..4 {
                let sd = self.b[r][o];
                if sd == 0.0 || r + o < 1 {
                    continue;
                }
                let mnode = r + o - 1;
                for k in 1..np + 1 {
                    row[k - 1] += sd * kernel[mnode.abs_diff(k)];
                }
            }
            row[nu - 1] += self.c[r];
        }
        let row = &mut jac[np * nu..nu * nu];
        for v in row.iter_mut().take(np) {
            *v = self.load;
        }
    }

    /// The pressure block `A + B K_int` truncated to the band `|column - row| <= w`
    /// (`w >= 2`), LU-factored.
    pub(super) fn banded(&self, kernel: &[f64], w: usize) -> BandLu {
        let np = self.c.len();
        let mut lu = BandLu::zeros(np, w, w);
        let width = lu.width;
        // The kernel at the signed offsets (col + 1) - node of the band, -(w + 2) ..= w + 1
        // (node = r + o - 1 for o in 0..4, |col - r| <= w), at index offset + w + 2: each
        // row's entries are then one contiguous run of it.
        let reach = w + 2;
        let kernel_at = |d: usize| kernel.get(d).copied().unwrap_or(0.0);
        let signed: Vec<f64> = (0..2 * reach + 1)
            .map(|j| kernel_at(j.abs_diff(reach)))
            .collect();
        for r in 0..np {
            let lo = r.saturating_sub(w);
            let hi = (r + w).min(np - 1);
            // Row r holds column col at offset col + w - r.
            let row = &mut lu.ab[r * width + lo + w - r..=r * width + hi + w - r];
            let len = hi - lo + 1;
            for o in 0..4 {
                let bo = self.b[r][o];
                if bo == 0.0 || r + o < 1 {
                    continue;
                }
                // Film node r + o - 1 against pressure node col + 1: offset lo + 1 - node
                // at the row's first column.
                let node = r + o - 1;
                let first = lo + 1 + reach - node;
                for (v, k) in row.iter_mut().zip(&signed[first..first + len]) {
                    *v += bo * k;
                }
            }
            for o in 0..4 {
                if r + o >= 2 && r + o - 2 < np {
                    lu.add(r, r + o - 2, self.a[r][o]);
                }
            }
        }
        lu.factor();
        lu
    }
}
