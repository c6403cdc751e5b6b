//! The default grid of the strip model: chosen from the texture in x and across the strip
//! in y, so that a dimpled strip is resolved without the user picking `nx` and `ny`
//! (docs/model.md §11).
//!
//! Along x the rule is the line model's ([`super::line_grid`]) with its own density:
//!
//! `nx = 1 + ceil(STRIP_NODES_PER_FEATURE (domain_inlet + domain_outlet) b_max / feature)`
//!
//! rounded up to a multiple of [`STRIP_NODE_QUANTUM`], never fewer than [`SMOOTH_NODES`];
//! across the strip of width `W` (`strip_periods` y periods of the pattern)
//!
//! `ny = ceil(STRIP_ROWS_PER_FEATURE W / feature)`,
//!
//! rounded up to a multiple of [`STRIP_ROW_QUANTUM`], never fewer than [`STRIP_SMOOTH_ROWS`].
//! A pattern uniform in y (a profile, grooves across the rolling direction) makes the strip
//! the line model in x: it takes the line rule's nodes and [`STRIP_SMOOTH_ROWS`] rows.
//! A stated `[solver] nx` (`--nx`) or `ny` (`--ny`) overrides its half of the rule. A smooth
//! strip, or a pattern without a feature length or y period, keeps [`SMOOTH_NODES`] by
//! [`STRIP_SMOOTH_ROWS`]. The grid is capped at [`MAX_AREA_NODES`] nodes (both counts
//! scaled down alike); `discretization.nodes_per_wavelength` then reports what was reached.

use super::Problem;
use super::line_grid::{MAX_NODES, SMOOTH_NODES, needed_count, rounded_count, shortest_feature};
use crate::lubrication::area::MAX_AREA_NODES;

/// Nodes per shortest texture feature along x the strip's default grid aims at, at the
/// widest static contact of the path.
///
/// Measured on the dimpled gear strip of `problems/paper-dimples-strip.toml` at B (D = 40 µm,
/// 1 µm deep, density 0.2, two lattice periods, thermal, JFO; 2026-12-25): refining x and y
/// together, 5.5, 11, 22 and 44 nodes per diameter along x (4, 8, 16, 32 across) give mu
/// 0.08506, 0.08450, 0.08436, 0.08425, and the central film 1.1557, 1.1646, 1.1667, 1.1673
/// µm (second order). At 11 (with 8 across) mu is 0.3 % from the 44-node value and the
/// run's own estimate from half the nodes is 0.66 %, under the 2 % resolution tolerance.
/// Refined alone, x and y move mu the opposite ways (x from 11 to 22 nodes: -1.5 %; y from
/// 8 to 16 rows: +1.4 %), so the rule keeps the ratio of the two densities at which the
/// estimate was measured ([`STRIP_ROWS_PER_FEATURE`]), and the error estimate halves both.
pub const STRIP_NODES_PER_FEATURE: f64 = 11.0;

/// Rows per shortest texture feature across the strip (y) the default grid aims at (see
/// [`STRIP_NODES_PER_FEATURE`]).
pub const STRIP_ROWS_PER_FEATURE: f64 = 8.0;

/// The strip's default nx is a multiple of this.
pub const STRIP_NODE_QUANTUM: usize = 32;

/// The strip's default ny is a multiple of this.
pub const STRIP_ROW_QUANTUM: usize = 8;

/// Rows of a smooth strip's default grid (and the fewest of a textured one).
pub const STRIP_SMOOTH_ROWS: usize = 32;

/// Most rows the strip's default grid takes (the range of `solver.ny`).
pub const MAX_ROWS: usize = 4096;

/// The strip model's grid and how it was chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripGrid {
    /// Grid nodes along x.
    pub nx: usize,
    /// Grid nodes across the strip (y).
    pub ny: usize,
    /// True when the texture rule chose at least one of the two counts (the other may be
    /// stated).
    pub from_texture: bool,
}

impl Problem {
    /// The strip model's grid (module doc) for a strip that is `textured` or smooth.
    pub fn strip_grid(&self, textured: bool) -> StripGrid {
        let (stated_x, stated_y) = (self.solver.nx, self.solver.ny);
        let fixed = |from_texture| StripGrid {
            nx: stated_x.unwrap_or(SMOOTH_NODES),
            ny: stated_y.unwrap_or(STRIP_SMOOTH_ROWS),
            from_texture,
        };
        if !textured || (stated_x.is_some() && stated_y.is_some()) {
            return fixed(false);
        }
        let spec = &self.texture.spec;
        if !spec.varies_across_face() {
            // Uniform in y: the strip is the line model in x, on the line rule's nodes.
            let line = self.line_grid();
            return StripGrid {
                nx: line.nodes,
                ny: stated_y.unwrap_or(STRIP_SMOOTH_ROWS),
                from_texture: stated_x.is_none() && line.needed.is_some(),
            };
        }
        let (Some(feature), Some(period), Some(b_max)) = (
            shortest_feature(spec),
            crate::coupled::strip_period(spec),
            self.b_max(),
        ) else {
            return fixed(false);
        };
        let width = period * self.solver.strip_periods.max(1) as f64;
        let span = self.solver.domain_inlet + self.solver.domain_outlet;
        let mut nx = stated_x.unwrap_or_else(|| {
            let needed = needed_count(STRIP_NODES_PER_FEATURE * span * b_max / feature, 1);
            rounded_count(needed, STRIP_NODE_QUANTUM, SMOOTH_NODES, MAX_NODES)
        });
        let mut ny = stated_y.unwrap_or_else(|| {
            let needed = needed_count(STRIP_ROWS_PER_FEATURE * width / feature, 0);
            rounded_count(needed, STRIP_ROW_QUANTUM, STRIP_SMOOTH_ROWS, MAX_ROWS)
        });
        if nx.saturating_mul(ny) > MAX_AREA_NODES {
            // Scale the rule's counts down alike (a stated count stays).
            let f = match (stated_x, stated_y) {
                (None, None) => (MAX_AREA_NODES as f64 / (nx * ny) as f64).sqrt(),
                _ => MAX_AREA_NODES as f64 / (nx * ny) as f64,
            };
            if stated_x.is_none() {
                nx = ((nx as f64 * f) as usize).max(16);
            }
            if stated_y.is_none() {
                ny = ((ny as f64 * f) as usize).max(4);
            }
        }
        StripGrid {
            nx,
            ny,
            from_texture: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::TextureSpec;

    fn dimpled(diameter: f64) -> Problem {
        let mut p = Problem::load("problems/paper-dimples-strip.toml").unwrap();
        p.solver.nx = None;
        p.solver.ny = None;
        if let TextureSpec::Dimples { diameter: d, .. } = &mut p.texture.spec {
            *d = diameter;
        }
        p
    }

    /// The rule's counts for the shipped dimples (D = 40 µm, density 0.2, two periods):
    /// `b_max` along the path is the line rule's; nx = 1 + ceil(11 * 6 b_max / D) rounded up
    /// to 32, ny = ceil(8 W / D) rounded up to 8, and at least 11 nodes per diameter on the
    /// widest contact; half the diameter needs twice the x nodes and the same rows (W / D
    /// depends on the density alone).
    #[test]
    fn the_strip_grid_follows_the_dimple_diameter() {
        let p = dimpled(40e-6);
        let g = p.strip_grid(true);
        let b = p.b_max().unwrap();
        let needed = 1.0 + (11.0 * 6.0 * b / 40e-6).ceil();
        assert!(g.from_texture);
        assert_eq!(g.nx % 32, 0, "{g:?}");
        assert!(
            g.nx as f64 >= needed && (g.nx as f64) < needed + 32.0,
            "{g:?} {needed}"
        );
        assert!(p.nodes_per_feature(g.nx).unwrap() >= 11.0 - 1e-9);
        let width = 2.0 * crate::coupled::strip_period(&p.texture.spec).unwrap();
        assert_eq!(
            g.ny,
            ((8.0 * width / 40e-6).ceil() as usize).div_ceil(8) * 8
        );
        assert_eq!(g.ny, 32);
        let half = dimpled(20e-6).strip_grid(true);
        assert!(
            half.nx >= 2 * g.nx - 64 && half.nx <= 2 * g.nx,
            "{half:?} {g:?}"
        );
        assert_eq!(half.ny, g.ny);
        // Large dimples: the smooth contact's 256 x 32 at least.
        let big = dimpled(150e-6).strip_grid(true);
        assert_eq!((big.nx, big.ny), (SMOOTH_NODES, STRIP_SMOOTH_ROWS));
    }

    /// A stated count wins its axis; a smooth strip keeps 256 x 32; the problem's
    /// `[solver] nx`/`ny` (128 x 16 in the shipped file) are both stated.
    #[test]
    fn stated_counts_and_smooth_strips_keep_their_grid() {
        let shipped = Problem::load("problems/paper-dimples-strip.toml").unwrap();
        let g = shipped.strip_grid(true);
        assert_eq!((g.nx, g.ny, g.from_texture), (128, 16, false));
        let mut p = dimpled(40e-6);
        p.solver.ny = Some(24);
        let g = p.strip_grid(true);
        assert_eq!(g.ny, 24);
        assert_eq!(g.nx, dimpled(40e-6).strip_grid(true).nx);
        let s = dimpled(40e-6).strip_grid(false);
        assert_eq!((s.nx, s.ny, s.from_texture), (256, 32, false));
    }
}
