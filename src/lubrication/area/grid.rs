//! The dimensionless grid of the area solver (`X = x/b`, `Y = y/b`, cell-centred nodes,
//! periodic or bounded in y) with its Hertzian scales, and the bilinear resampling of nodal
//! fields between two grids of the grid sequencing.

use super::{AreaContact, AreaGeometry, AreaSolverSettings};
use crate::error::Result;

#[derive(Debug, Clone, Copy)]
pub(super) struct Grid {
    pub(super) nx: usize,
    pub(super) ny: usize,
    pub(super) dx: f64,
    pub(super) dy: f64,
    pub(super) x0: f64,
    pub(super) y0: f64,
    pub(super) periodic_y: bool,
    pub(super) b: f64,
    pub(super) p_h: f64,
    pub(super) r: f64,
    /// `R / R_y` (0 for the strip).
    pub(super) curvature_y: f64,
    pub(super) lambda: f64,
    pub(super) load_target: f64,
}

impl Grid {
    pub(super) fn new(c: &AreaContact, s: &AreaSolverSettings) -> Result<Self> {
        let (b, p_h) = c.hertz_scales()?;
        let r = c.radius_x();
        let dx = (s.x_end - s.x_start) / (s.nx - 1) as f64;
        let (dy, y0, periodic_y, curvature_y, load_target) = match c.geometry {
            AreaGeometry::Point { radius_x, radius_y } => (
                2.0 * s.y_half / (s.ny - 1) as f64,
                -s.y_half,
                false,
                radius_x / radius_y,
                c.load / (p_h * b * b),
            ),
            AreaGeometry::Strip { width, .. } => (
                width / b / s.ny as f64,
                0.0,
                true,
                0.0,
                c.load * width / (p_h * b * b),
            ),
        };
        let lambda = 12.0 * c.lubricant.eta0 * c.entrainment_speed() * r * r / (b.powi(3) * p_h);
        Ok(Grid {
            nx: s.nx,
            ny: s.ny,
            dx,
            dy,
            x0: s.x_start,
            y0,
            periodic_y,
            b,
            p_h,
            r,
            curvature_y,
            lambda,
            load_target,
        })
    }
    pub(super) fn n(&self) -> usize {
        self.nx * self.ny
    }
    pub(super) fn h_scale(&self) -> f64 {
        self.b * self.b / self.r
    }
    pub(super) fn x(&self, i: usize) -> f64 {
        self.x0 + i as f64 * self.dx
    }
    pub(super) fn y(&self, j: usize) -> f64 {
        self.y0 + j as f64 * self.dy
    }
    /// True for nodes whose pressure is an unknown (not on a Dirichlet boundary).
    pub(super) fn is_unknown(&self, i: usize, j: usize) -> bool {
        i > 0 && i + 1 < self.nx && (self.periodic_y || (j > 0 && j + 1 < self.ny))
    }
    /// Node index of (i, j + dj), wrapping in a periodic y.
    pub(super) fn j_shift(&self, j: usize, dj: isize) -> usize {
        let ny = self.ny as isize;
        let jj = j as isize + dj;
        if self.periodic_y {
            jj.rem_euclid(ny) as usize
        } else {
            jj.clamp(0, ny - 1) as usize
        }
    }
    pub(super) fn geometry(&self, i: usize, j: usize) -> f64 {
        let (x, y) = (self.x(i), self.y(j));
        0.5 * x * x + 0.5 * self.curvature_y * y * y
    }
}

/// Bilinear resampling of a nodal field (row-major, x fastest) from an `src` grid to a `dst`
/// grid over the same extent: x (and a non-periodic y) from the first to the last node, a
/// periodic y over one period. Empty stays empty.
pub(super) fn resample_field(
    v: &[f64],
    (sx, sy): (usize, usize),
    (dx, dy): (usize, usize),
    periodic_y: bool,
) -> Vec<f64> {
    if v.is_empty() {
        return Vec::new();
    }
    let frac = |k: usize, s: usize, d: usize, periodic: bool| -> (usize, usize, f64) {
        if periodic {
            let f = k as f64 * s as f64 / d as f64;
            let i = (f.floor() as usize).min(s - 1);
            (i, (i + 1) % s, f - i as f64)
        } else if s == 1 || d == 1 {
            (0, 0, 0.0)
        } else {
            let f = k as f64 * (s - 1) as f64 / (d - 1) as f64;
            let i = (f.floor() as usize).min(s - 2);
            (i, i + 1, f - i as f64)
        }
    };
    let mut out = Vec::with_capacity(dx * dy);
    for j in 0..dy {
        let (j0, j1, tj) = frac(j, sy, dy, periodic_y);
        for i in 0..dx {
            let (i0, i1, ti) = frac(i, sx, dx, false);
            let at = |a: usize, b: usize| v[b * sx + a];
            out.push(
                (1.0 - tj) * ((1.0 - ti) * at(i0, j0) + ti * at(i1, j0))
                    + tj * ((1.0 - ti) * at(i0, j1) + ti * at(i1, j1)),
            );
        }
    }
    out
}
