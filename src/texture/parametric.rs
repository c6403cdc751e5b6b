//! Parametric laser textures: dimple lattices, straight grooves and chevrons.
//!
//! Features are pits below a plateau at height 0 (heights `<= 0`, deepest `-depth`), sampled at
//! the grid points `x = i dx`, `y = j dy` without anti-aliasing: a grid point belongs to a
//! feature if it lies strictly inside it. The area density of a dimple texture is the dimple
//! area over the lattice cell area and fixes the lattice spacing
//! ([`dimple_lattice_spacing`]).
//!
//! Lattices: square, centres at `((i + 1/2) a, j a)`; hexagonal (triangular), rows at
//! `y = r a sqrt(3) / 2`, centres at `x = (i + 1/2 + (r mod 2) / 2) a`. A row of centres lies on
//! `y = 0`, so a profile (`ny = 1`) cuts through the dimples' centres.

use std::f64::consts::PI;

use crate::texture::{DimpleProfile, Layout};

/// Lattice spacing (nearest-neighbour centre distance) a, m, for features of area
/// `feature_area` (m^2) at area density `density` (dimensionless):
/// square `a = sqrt(A / rho)`, hexagonal `a = sqrt(2 A / (sqrt(3) rho))` (cell area per feature
/// `sqrt(3) a^2 / 2`).
pub fn dimple_lattice_spacing(feature_area: f64, density: f64, layout: Layout) -> f64 {
    match layout {
        Layout::Square => (feature_area / density).sqrt(),
        Layout::Hexagonal => (2.0 * feature_area / (3f64.sqrt() * density)).sqrt(),
    }
}

/// Largest area density at which dimples of area `feature_area` whose largest extent is
/// `extent` (diameter or major axis), m, cannot overlap on `layout`: `extent <= a`.
pub fn max_dimple_density(feature_area: f64, extent: f64, layout: Layout) -> f64 {
    match layout {
        Layout::Square => feature_area / (extent * extent),
        Layout::Hexagonal => 2.0 * feature_area / (3f64.sqrt() * extent * extent),
    }
}

/// An elliptic (or circular) dimple: full axes, orientation, depth and bottom shape.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Dimple {
    /// Full axis along the dimple's own u direction, m.
    pub major: f64,
    /// Full axis along v, m.
    pub minor: f64,
    /// Angle of the major axis from x, rad.
    pub angle: f64,
    /// Depth, m.
    pub depth: f64,
    /// Bottom shape.
    pub profile: DimpleProfile,
}

impl Dimple {
    /// Height (`<= 0`) at local offset `(u, v)` from the centre, or `None` outside; `(sn, cs)`
    /// are the sine and cosine of `angle`.
    ///
    /// With `s` the normalized elliptic radius (`s = 1` on the rim): flat `-h`; conical
    /// `-h (1 - s)`; spherical: the cap of a sphere through the rim with depth h across the minor
    /// axis (`r = minor / 2`, `R = (r^2 + h^2) / (2 h)`), `-(sqrt(R^2 - (s r)^2) - (R - h))`,
    /// stretched along the major axis (for a circle: the spherical cap itself).
    #[inline]
    fn height(&self, u: f64, v: f64, (sn, cs): (f64, f64)) -> Option<f64> {
        // Quick rejection outside the circumscribed circle.
        if 4.0 * (u * u + v * v) >= self.major * self.major {
            return None;
        }
        let up = u * cs + v * sn;
        let vp = -u * sn + v * cs;
        let a = 0.5 * self.major;
        let b = 0.5 * self.minor;
        let s2 = (up / a).powi(2) + (vp / b).powi(2);
        if s2 >= 1.0 {
            return None;
        }
        let h = self.depth;
        Some(match self.profile {
            DimpleProfile::Flat => -h,
            DimpleProfile::Conical => -h * (1.0 - s2.sqrt()),
            DimpleProfile::Spherical => {
                let r = b;
                let big_r = (r * r + h * h) / (2.0 * h);
                -((big_r * big_r - s2 * r * r).sqrt() - (big_r - h))
            }
        })
    }
}

/// A dimple lattice (module doc): the site `(r, c)` (row `r`, column `c`, any integers) has
/// its centre at `x = (c + s_r) a`, `y = r b`, with `a` the spacing, `b` the row pitch (`a`
/// square, `a sqrt(3) / 2` hexagonal) and `s_r = 1/2`, or `1` on the odd rows of the
/// hexagonal lattice. The dimple maps of [`crate::texture::TextureSpec::generate`] sample the
/// dimples at these centres and [`crate::texture::layout`] lists them, so the two cannot
/// disagree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lattice {
    /// Spacing a (nearest-neighbour centre distance), m.
    spacing: f64,
    /// Row pitch along y, m.
    row: f64,
    /// True for the hexagonal lattice (odd rows shifted by a / 2).
    stagger: bool,
}

impl Lattice {
    /// The lattice of spacing `spacing` (m, e.g. [`dimple_lattice_spacing`]) on `layout`.
    pub fn new(spacing: f64, layout: Layout) -> Self {
        let (row, stagger) = match layout {
            Layout::Square => (spacing, false),
            Layout::Hexagonal => (spacing * 3f64.sqrt() / 2.0, true),
        };
        Lattice {
            spacing,
            row,
            stagger,
        }
    }

    /// The x offset of row `r` in units of the spacing: 1/2, or 1 on odd hexagonal rows.
    #[inline]
    fn shift(&self, r: i64) -> f64 {
        if self.stagger && r.rem_euclid(2) == 1 {
            1.0
        } else {
            0.5
        }
    }

    /// Centre `(x, y)` of site `(r, c)`, m.
    #[inline]
    pub fn centre(&self, r: i64, c: i64) -> (f64, f64) {
        (
            (c as f64 + self.shift(r)) * self.spacing,
            r as f64 * self.row,
        )
    }

    /// The row whose centres lie nearest to `y` (m).
    #[inline]
    fn nearest_row(&self, y: f64) -> i64 {
        (y / self.row).round() as i64
    }

    /// The column of row `r` whose centre lies nearest to `x` (m).
    #[inline]
    fn nearest_column(&self, x: f64, r: i64) -> i64 {
        (x / self.spacing - self.shift(r)).round() as i64
    }

    /// Upper bound on the number of centres in `[x0, x1] x [y0, y1]` (m), as a float so that
    /// it cannot overflow: `(rows + 3) (columns + 3)`.
    pub fn count_bound(&self, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> f64 {
        ((y1 - y0) / self.row + 3.0) * ((x1 - x0) / self.spacing + 3.0)
    }

    /// Every centre `(x, y)` (m) in the closed rectangle `[x0, x1] x [y0, y1]`, by rows of
    /// increasing y, each by increasing x. Check [`Lattice::count_bound`] first: the
    /// rectangle must hold a bounded number of sites.
    pub fn centres_in(&self, (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for r in self.nearest_row(y0) - 1..=self.nearest_row(y1) + 1 {
            for c in self.nearest_column(x0, r) - 1..=self.nearest_column(x1, r) + 1 {
                let (x, y) = self.centre(r, c);
                if (x0..=x1).contains(&x) && (y0..=y1).contains(&y) {
                    out.push((x, y));
                }
            }
        }
        out
    }
}

/// A dimple lattice sampled on the grid whose first point is at `origin` (m, the lattice's
/// coordinates), heights `<= 0`, row-major `(ny, nx)`.
pub(crate) fn dimple_map(
    nx: usize,
    ny: usize,
    (dx, dy): (f64, f64),
    dimple: Dimple,
    spacing: f64,
    layout: Layout,
    origin: [f64; 2],
) -> Vec<f64> {
    let lattice = Lattice::new(spacing, layout);
    let rot = dimple.angle.sin_cos();
    let mut out = vec![0.0; nx * ny];
    for j in 0..ny {
        let y = origin[1] + j as f64 * dy;
        let r0 = lattice.nearest_row(y);
        for i in 0..nx {
            let x = origin[0] + i as f64 * dx;
            let mut z = 0.0f64;
            for r in r0 - 1..=r0 + 1 {
                let c0 = lattice.nearest_column(x, r);
                for c in c0 - 1..=c0 + 1 {
                    let (cx, cy) = lattice.centre(r, c);
                    if let Some(h) = dimple.height(x - cx, y - cy, rot) {
                        z = z.min(h);
                    }
                }
            }
            out[j * nx + i] = z;
        }
    }
    out
}

/// Section and spacing of grooves and chevrons.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Groove {
    /// Width `w`, m.
    pub width: f64,
    /// Depth `h`, m.
    pub depth: f64,
    /// Pitch `p`, m.
    pub pitch: f64,
    /// Angle from the y axis, rad.
    pub angle: f64,
}

impl Groove {
    /// Centreline `k` (any integer) of the grooves, m: `u_k = (k + 1/2) p`, with `u` the
    /// coordinate across straight grooves ([`groove_map`]) or the arm offset of chevrons
    /// ([`chevron_map`]).
    #[inline]
    pub(crate) fn centreline(&self, k: i64) -> f64 {
        (k as f64 + 0.5) * self.pitch
    }
}

/// The coordinate across straight grooves at `(x, y)` (m), `u = x cos(angle) - y sin(angle)`,
/// with `(sn, cs)` the sine and cosine of the groove angle.
#[inline]
pub(crate) fn across_grooves((sn, cs): (f64, f64), x: f64, y: f64) -> f64 {
    x * cs - y * sn
}

/// The line `y_c` (m) the chevron tips lie on in a map of `ny` rows spaced `dy` (m): its
/// middle row, `(ny - 1) dy / 2` (0 for a profile).
pub fn chevron_centre_y(ny: usize, dy: f64) -> f64 {
    (ny as f64 - 1.0) * dy / 2.0
}

/// Straight grooves of rectangular section: width `w`, depth `h`, pitch `p` (measured across
/// the grooves), at `angle` (rad) from the y axis. With `u = x cos(angle) - y sin(angle)` the
/// coordinate across the grooves ([`across_grooves`]), groove centrelines lie at
/// `u = (k + 1/2) p` ([`Groove::centreline`]); the grid's first point is at `origin` (m).
pub(crate) fn groove_map(
    nx: usize,
    ny: usize,
    dx: f64,
    dy: f64,
    g: Groove,
    origin: [f64; 2],
) -> Vec<f64> {
    let (w, h, p) = (g.width, g.depth, g.pitch);
    let rot = g.angle.sin_cos();
    let mut out = vec![0.0; nx * ny];
    for j in 0..ny {
        let y = origin[1] + j as f64 * dy;
        for i in 0..nx {
            let u = across_grooves(rot, origin[0] + i as f64 * dx, y);
            let r = u.rem_euclid(p) - 0.5 * p;
            if r.abs() < 0.5 * w {
                out[j * nx + i] = -h;
            }
        }
    }
    out
}

/// Chevrons: V-shaped grooves of rectangular section, width `w` measured across an arm, depth
/// `h`, pitch `p` along x, arms at the half-angle `angle` (rad) from the y axis, the tips on the
/// centre line `y_c = (ny - 1) dy / 2` ([`chevron_centre_y`]) pointing in -x. A grid point is
/// in a groove if `|r| cos(angle) < w / 2`, with `r` the x distance to the nearest arm
/// centreline `x = (k + 1/2) p + |y - y_c| tan(angle)`; the grid's first column is at `x = x0`
/// (m).
pub(crate) fn chevron_map(nx: usize, ny: usize, dx: f64, dy: f64, g: Groove, x0: f64) -> Vec<f64> {
    let (w, h, p) = (g.width, g.depth, g.pitch);
    let (tn, cs) = (g.angle.tan(), g.angle.cos());
    let yc = chevron_centre_y(ny, dy);
    let mut out = vec![0.0; nx * ny];
    for j in 0..ny {
        let off = (j as f64 * dy - yc).abs() * tn;
        for i in 0..nx {
            let u = x0 + i as f64 * dx - off;
            let r = u.rem_euclid(p) - 0.5 * p;
            if r.abs() * cs < 0.5 * w {
                out[j * nx + i] = -h;
            }
        }
    }
    out
}

/// Area of an ellipse of full axes `major`, `minor`, m^2.
pub(crate) fn ellipse_area(major: f64, minor: f64) -> f64 {
    PI * major * minor / 4.0
}

/// The depth below the plateau of the dimple of Mourier et al. (2006) at distance `r` (m)
/// from its centre: `d cos(pi s / 2) exp(-2 s^2)`, `s = r / (1.2 R)`, for radius `radius`
/// (R, m) and centre depth `depth` (d, m). With `truncate` it is 0 for `s >= 1` (a pure
/// recess); without it the expression holds everywhere and is negative (a raised rim, at most
/// 0.01735 d at `s = 1.2`) beyond `s = 1`.
pub fn mourier_dimple_depth(r: f64, radius: f64, depth: f64, truncate: bool) -> f64 {
    let s = r / (1.2 * radius);
    if truncate && s >= 1.0 {
        return 0.0;
    }
    depth * (std::f64::consts::FRAC_PI_2 * s).cos() * (-2.0 * s * s).exp()
}
