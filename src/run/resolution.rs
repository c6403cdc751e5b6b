//! How well a coupled run is resolved: the `discretization` object of `summary.json`.
//!
//! The grid of each position is `[solver] nx` nodes over the domain in Hertz half-widths, so
//! its spacing follows the position's load; the object reports the spacing range over the
//! loaded positions and the nodes per shortest texture feature at the coarsest of them. The
//! error estimate is the relative change of the headline outputs (mean friction, OLOA RMS)
//! from the same run on half the nodes, `|f(N) - f(N/2)| / |f(N)|`, the Richardson estimate
//! of a first-order scheme (the limited Couette term of textured contacts is first order at
//! the film's extrema; the estimate overstates the error of a second-order one by 3x). A run
//! is resolved when that estimate is at most [`RESOLVED_TOLERANCE`] and the coarsest position
//! has at least [`MIN_NODES_PER_FEATURE`] nodes per feature (the rules of `cimt ehl`, [`crate::run::ehl::discretization`]).

use crate::problem::GridRule;
use serde::Serialize;

use crate::coupled::PositionOutput;
use crate::texture::TextureSpec;

pub use crate::run::ehl::discretization::{
    MIN_NODES_PER_FEATURE, RESOLVED_TOLERANCE, is_resolved, shortest_feature,
};

/// Relative error estimates of a coupled run's headline outputs (1: the fraction of the
/// value).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunErrorEstimate {
    /// Mean friction coefficient over the path.
    pub mean_friction: f64,
    /// RMS of the pinion's off-line-of-action displacement.
    pub oloa_rms: f64,
    /// The larger of the two.
    pub max: f64,
}

impl RunErrorEstimate {
    /// The estimate from the fine and the coarse `[mean_friction, oloa_rms]`.
    pub fn of(fine: [f64; 2], coarse: [f64; 2]) -> Self {
        let e = |k: usize| {
            let d = (fine[k] - coarse[k]).abs() / fine[k].abs().max(f64::MIN_POSITIVE);
            if d.is_finite() { d } else { f64::INFINITY }
        };
        let (f, o) = (e(0), e(1));
        RunErrorEstimate {
            mean_friction: f,
            oloa_rms: o,
            max: f.max(o),
        }
    }
}

/// The `discretization` object of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunDiscretization {
    /// Grid nodes along x of every position.
    pub nodes: usize,
    /// Grid nodes along y (1 for the line model).
    pub nodes_y: usize,
    /// Where `nodes` came from: `"stated"` (`--nx`, `[solver] nx`), `"texture"` (the line
    /// or strip model's texture rule) or `"default"` (256: smooth).
    pub grid_rule: GridRule,
    /// Largest grid spacing along x over the loaded positions, m (the coarsest position).
    pub dx: f64,
    /// Smallest grid spacing along x over the loaded positions, m.
    pub dx_min: f64,
    /// Nodes per shortest texture feature at the coarsest position ([`shortest_feature`] /
    /// `dx`; None when smooth or the pattern has none).
    pub nodes_per_wavelength: Option<f64>,
    /// Largest time step of the moving-texture windows over the positions, s (each window
    /// steps one cell of its position's grid at the entrainment speed, `dx / u_e`; the
    /// positions' own are `positions.csv` `window_dt`); None without windows (stationary
    /// textures, smooth).
    pub dt: Option<f64>,
    /// Nodes along x of the half-resolution run the estimate was made with (None: no
    /// estimate).
    pub coarse_nodes: Option<usize>,
    /// Nodes along y of that run (the strip model halves its rows too; 1 for the line
    /// model; None: no estimate).
    pub coarse_nodes_y: Option<usize>,
    /// Relative error estimates of the headline outputs (None: not estimated, or the coarse
    /// run failed).
    pub error_estimate: Option<RunErrorEstimate>,
    /// Why there is no estimate when one was asked for (the coarse run's error).
    pub estimate_failure: Option<String>,
    /// True when the largest estimate is at most [`RESOLVED_TOLERANCE`] and the coarsest
    /// position has at least [`MIN_NODES_PER_FEATURE`] nodes per feature; false otherwise
    /// or without an estimate.
    pub resolved: bool,
}

impl RunDiscretization {
    /// The grid part of a run on `nodes` x `nodes_y` with the positions `positions` and the
    /// texture `spec` (None: smooth).
    pub fn grid(
        nodes: usize,
        nodes_y: usize,
        positions: &[PositionOutput],
        spec: Option<&TextureSpec>,
    ) -> Self {
        let spacings = positions
            .iter()
            .filter(|p| p.force > 0.0 && p.grid_spacing.is_finite())
            .map(|p| p.grid_spacing);
        let (lo, hi) = spacings.fold((f64::INFINITY, 0.0f64), |(a, b), d| (a.min(d), b.max(d)));
        let (dx, dx_min) = if hi > 0.0 {
            (hi, lo)
        } else {
            (f64::NAN, f64::NAN)
        };
        RunDiscretization {
            nodes,
            nodes_y,
            grid_rule: GridRule::Stated,
            dx,
            dx_min,
            nodes_per_wavelength: spec
                .and_then(shortest_feature)
                .filter(|_| dx.is_finite())
                .map(|l| l / dx),
            dt: positions
                .iter()
                .filter_map(|p| p.window.as_ref().map(|w| w.dt))
                .filter(|dt| dt.is_finite())
                .reduce(f64::max),
            coarse_nodes: None,
            coarse_nodes_y: None,
            error_estimate: None,
            estimate_failure: None,
            resolved: false,
        }
    }

    /// Adds the estimate from the run on `coarse_nodes` = `(nx, ny)` nodes (`Err`: why it
    /// failed).
    pub fn with_estimate(
        mut self,
        coarse_nodes: (usize, usize),
        estimate: std::result::Result<RunErrorEstimate, String>,
    ) -> Self {
        self.coarse_nodes = Some(coarse_nodes.0);
        self.coarse_nodes_y = Some(coarse_nodes.1);
        match estimate {
            Ok(e) => {
                self.resolved = is_resolved(self.nodes_per_wavelength, e.max);
                self.error_estimate = Some(e);
            }
            Err(why) => self.estimate_failure = Some(why),
        }
        self
    }

    /// The warning of an unresolved run (None when resolved or not estimated).
    pub fn warning(&self) -> Option<String> {
        let coarse = self.coarse_nodes?;
        let per_feature = self
            .nodes_per_wavelength
            .map_or("no texture feature".to_string(), |n| {
                format!("{n:.1} nodes per shortest texture feature")
            });
        if let Some(why) = &self.estimate_failure {
            return Some(format!(
                "no discretisation error estimate: the run on {coarse} nodes failed ({why})"
            ));
        }
        let e = self.error_estimate?;
        if e.max > RESOLVED_TOLERANCE {
            Some(format!(
                "not resolved: the headline outputs change by up to {:.1} % from {coarse} to {} \
                 nodes (mean friction {:.1} %, OLOA RMS {:.1} %); {per_feature} at the coarsest \
                 position; refine --nx",
                100.0 * e.max,
                self.nodes,
                100.0 * e.mean_friction,
                100.0 * e.oloa_rms,
            ))
        } else if !self.resolved {
            Some(format!(
                "not resolved: {per_feature} at the coarsest position (at least \
                 {MIN_NODES_PER_FEATURE} are needed for the half-resolution estimate to mean \
                 anything); refine --nx"
            ))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A loaded position with grid spacing `dx` and, when given, a window of time step `dt`.
    fn position(dx: f64, dt: Option<f64>) -> PositionOutput {
        let mut p = crate::run::simulate::tests::position(0.0, dt.map(|_| 0.001));
        p.grid_spacing = dx;
        if let (Some(w), Some(dt)) = (p.window.as_mut(), dt) {
            w.dt = dt;
        }
        p
    }

    /// `dt` is the largest window time step over the positions, like `dx` the largest
    /// spacing; stationary positions count for nothing, and a run without windows has none.
    #[test]
    fn the_time_step_is_the_largest_window_step_over_the_positions() {
        let moving = [
            position(4e-7, Some(2e-7)),
            position(6e-7, Some(3e-7)),
            position(5e-7, None),
        ];
        let d = RunDiscretization::grid(1024, 1, &moving, None);
        assert_eq!(d.dt, Some(3e-7));
        assert_eq!((d.dx, d.dx_min), (6e-7, 4e-7));
        let stationary = [position(4e-7, None), position(6e-7, None)];
        assert_eq!(RunDiscretization::grid(1024, 1, &stationary, None).dt, None);
    }
}
