//! How well a steady `cimt ehl` result is resolved: the grid, the nodes per shortest texture
//! feature, and an estimate of the discretisation error of the headline outputs from one
//! coarser grid (half the nodes in each direction of the grid).
//!
//! The estimate is `|f(N) - f(N/2)| / |f(N)|` for each headline output `f`: for a first-order
//! scheme (the first-order or limited Couette term of textured contacts; the limiter is
//! first order at the film's extrema) the error of the N-node result is
//! about the difference to the half-resolution result (Richardson: `e(N) ≈ (f(N) - f(N/2)) /
//! (2^p - 1)` with `p = 1`); for the second-order smooth scheme it overstates the error by 3x.
//! A result whose largest estimate exceeds [`RESOLVED_TOLERANCE`], or whose grid has fewer
//! than [`MIN_NODES_PER_FEATURE`] nodes per shortest texture feature, is reported as not
//! resolved, with a warning.

use serde::Serialize;

use crate::texture::TextureSpec;

/// Largest relative error estimate of a resolved result (2 %).
pub const RESOLVED_TOLERANCE: f64 = 0.02;

/// Fewest nodes per shortest texture feature of a result called resolved: with fewer, the
/// half-resolution grid has under 4 nodes per feature, and two grids that both miss the
/// feature can agree by accident (the 1 µm dimples of the shipped strip problem at 5.5 nodes
/// per diameter change by only 2 % at 2.7). The same number is where textured contacts switch
/// to the limited Couette scheme, so a result called resolved never used the first-order one.
pub const MIN_NODES_PER_FEATURE: f64 = crate::lubrication::line::LIMITED_MIN_NODES_PER_FEATURE;

use crate::problem::GridRule;
pub use crate::problem::shortest_feature;

/// The resolution rule of every result: at least [`MIN_NODES_PER_FEATURE`] nodes per
/// shortest texture feature (`nodes_per_wavelength`; None: no feature) and a largest relative
/// error estimate `max_estimate` of at most [`RESOLVED_TOLERANCE`].
pub fn is_resolved(nodes_per_wavelength: Option<f64>, max_estimate: f64) -> bool {
    nodes_per_wavelength.is_none_or(|n| n >= MIN_NODES_PER_FEATURE)
        && max_estimate <= RESOLVED_TOLERANCE
}

/// Relative error estimates of the headline outputs (1: the fraction of the value).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ErrorEstimate {
    /// Central film.
    pub h_central: f64,
    /// Minimum film.
    pub h_min: f64,
    /// Friction coefficient.
    pub mu: f64,
    /// Damping C_m.
    #[serde(rename = "C_m")]
    pub c_m: f64,
    /// The largest of the four.
    pub max: f64,
}

impl ErrorEstimate {
    /// The estimate from the fine values `fine` and the coarse values `coarse`, both
    /// `[h_central, h_min, mu, C_m]`.
    pub fn of(fine: [f64; 4], coarse: [f64; 4]) -> Self {
        let e = |k: usize| {
            let d = (fine[k] - coarse[k]).abs() / fine[k].abs().max(f64::MIN_POSITIVE);
            if d.is_finite() { d } else { f64::INFINITY }
        };
        let v = [e(0), e(1), e(2), e(3)];
        ErrorEstimate {
            h_central: v[0],
            h_min: v[1],
            mu: v[2],
            c_m: v[3],
            max: v.iter().cloned().fold(0.0, f64::max),
        }
    }
}

/// The `discretization` object of a `cimt ehl` result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Discretization {
    /// Grid nodes along x.
    pub nodes: usize,
    /// Grid nodes along y (1 for the line model).
    pub nodes_y: usize,
    /// Where `nodes` came from: `"stated"` (`--nx`, `[solver] nx`), `"texture"` (the line
    /// or strip model's rule) or `"default"` (256 smooth, 129 point).
    pub grid_rule: GridRule,
    /// Grid spacing along x, m.
    pub dx: f64,
    /// Nodes per shortest texture feature ([`shortest_feature`] / dx; None when smooth or
    /// the pattern has none).
    pub nodes_per_wavelength: Option<f64>,
    /// Time step of a moving-texture window, s (None when steady).
    pub dt: Option<f64>,
    /// Nodes along x of the coarser grid the estimate was made with (None: no estimate).
    pub coarse_nodes: Option<usize>,
    /// Nodes along y of that grid (the strip and point models halve their rows too; 1 for
    /// the line model; None: no estimate).
    pub coarse_nodes_y: Option<usize>,
    /// Relative error estimates of the headline outputs (None: not estimated, or the coarse
    /// solve failed).
    pub error_estimate: Option<ErrorEstimate>,
    /// True when the largest estimate is at most [`RESOLVED_TOLERANCE`]; false when it is
    /// larger or there is no estimate.
    pub resolved: bool,
}

impl Discretization {
    /// The grid part of the object (no estimate yet).
    pub fn grid(nodes: usize, nodes_y: usize, dx: f64, spec: Option<&TextureSpec>) -> Self {
        Discretization {
            nodes,
            nodes_y,
            grid_rule: GridRule::Stated,
            dx,
            nodes_per_wavelength: spec.and_then(shortest_feature).map(|l| l / dx),
            dt: None,
            coarse_nodes: None,
            coarse_nodes_y: None,
            error_estimate: None,
            resolved: false,
        }
    }

    /// Adds the estimate from a coarse solve on `coarse_nodes` = `(nx, ny)` nodes (None when
    /// it failed).
    pub fn with_estimate(
        mut self,
        coarse_nodes: (usize, usize),
        estimate: Option<ErrorEstimate>,
    ) -> Self {
        self.coarse_nodes = Some(coarse_nodes.0);
        self.coarse_nodes_y = Some(coarse_nodes.1);
        self.resolved = estimate.is_some_and(|e| is_resolved(self.nodes_per_wavelength, e.max));
        self.error_estimate = estimate;
        self
    }

    /// The warning of an unresolved result (None when resolved or not estimated).
    pub fn warning(&self) -> Option<String> {
        let coarse = self.coarse_nodes?;
        Some(match self.error_estimate {
            Some(e) if e.max > RESOLVED_TOLERANCE => format!(
                "not resolved: the headline outputs change by up to {:.1} % from {coarse} to {} \
                 nodes (mu {:.1} %, h_central {:.1} %, h_min {:.1} %, C_m {:.1} %); {} nodes per \
                 shortest texture feature; refine --nx",
                100.0 * e.max,
                self.nodes,
                100.0 * e.mu,
                100.0 * e.h_central,
                100.0 * e.h_min,
                100.0 * e.c_m,
                self.nodes_per_wavelength
                    .map_or("no".to_string(), |n| format!("{n:.1}"))
            ),
            Some(_) => match self.nodes_per_wavelength {
                Some(n) if n < MIN_NODES_PER_FEATURE => format!(
                    "not resolved: {n:.1} nodes per shortest texture feature (at least \
                     {MIN_NODES_PER_FEATURE} are needed for the half-resolution estimate to \
                     mean anything); refine --nx"
                ),
                _ => return None,
            },
            None => {
                format!("no error estimate: the coarser solve on {coarse} nodes did not converge")
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimate_is_the_relative_change_and_resolution_follows_it() {
        let e = ErrorEstimate::of([1.0, 2.0, 0.1, 100.0], [1.01, 2.0, 0.097, 100.0]);
        assert!((e.h_central - 0.01).abs() < 1e-12);
        assert_eq!(e.h_min, 0.0);
        assert!((e.mu - 0.03).abs() < 1e-12);
        assert!((e.max - 0.03).abs() < 1e-12);
        let d = Discretization::grid(256, 1, 1e-6, None).with_estimate((128, 1), Some(e));
        assert!(!d.resolved);
        assert!(d.warning().unwrap().contains("3.0 %"));
        let small = ErrorEstimate::of([1.0; 4], [1.001; 4]);
        let d = Discretization::grid(256, 1, 1e-6, None).with_estimate((128, 1), Some(small));
        assert!(d.resolved && d.warning().is_none());
        let d = Discretization::grid(256, 1, 1e-6, None).with_estimate((128, 1), None);
        assert!(!d.resolved && d.warning().unwrap().contains("did not converge"));
    }

    #[test]
    fn too_few_nodes_per_feature_is_not_resolved_whatever_the_estimate() {
        let spec = TextureSpec::Dimples {
            diameter: 40e-6,
            depth: 1e-6,
            density: 0.2,
            layout: Default::default(),
            profile: Default::default(),
            rq: None,
        };
        let small = ErrorEstimate::of([1.0; 4], [1.001; 4]);
        let coarse =
            Discretization::grid(128, 16, 8e-6, Some(&spec)).with_estimate((64, 8), Some(small));
        assert!(!coarse.resolved);
        assert!(coarse.warning().unwrap().contains("5.0 nodes per shortest"));
        let fine =
            Discretization::grid(512, 64, 2e-6, Some(&spec)).with_estimate((256, 32), Some(small));
        assert!(fine.resolved && fine.warning().is_none());
    }

    #[test]
    fn nodes_per_wavelength_is_the_shortest_feature_over_dx() {
        let spec = TextureSpec::Sine {
            rq: 1e-6,
            wavelength: 20e-6,
        };
        let d = Discretization::grid(256, 1, 2.5e-6, Some(&spec));
        assert!((d.nodes_per_wavelength.unwrap() - 8.0).abs() < 1e-12);
        assert_eq!(shortest_feature(&TextureSpec::Smooth), None);
    }
}
