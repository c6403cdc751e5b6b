//! The default grid of the line model: chosen from the texture, so that a textured result is
//! resolved without the user picking `nx` (docs/model.md §11).
//!
//! The line model's domain at each position spans `domain_inlet + domain_outlet` Hertz
//! half-widths `b` of that position, so its spacing grows with the load. The rule takes the
//! largest `b` along the path of contact under the static load rule (the static tooth load
//! `T / r_b1` on the pairs in contact, sampled at [`PATH_SAMPLES`] points from A to E; the
//! `[contact]`'s own `b` for a contact problem) and asks for [`NODES_PER_FEATURE`] nodes per
//! shortest texture feature there:
//!
//! `nodes = 1 + ceil(NODES_PER_FEATURE (domain_inlet + domain_outlet) b_max / feature)`,
//!
//! rounded up to a multiple of [`NODE_QUANTUM`], never fewer than [`SMOOTH_NODES`] (what the
//! smooth contact needs) and never more than [`MAX_NODES`]. A stated `[solver] nx` or `--nx`
//! overrides the rule. The dynamic mesh force can exceed the static one, so the coarsest
//! position of a coupled run may see somewhat fewer nodes per feature; `summary.json`
//! `discretization.nodes_per_wavelength` reports the value actually reached.

use crate::gear::GearPair;
use crate::lubrication::film_formulas::hertz_line;
use crate::problem::Problem;
use crate::problem::sections::Model;
use crate::texture::TextureSpec;

/// Nodes per shortest texture feature the default grid aims at. With the limited Couette
/// scheme, the textured thermal line contact of the paper case at B (`cimt ehl --at B --nx
/// N`) is within 1.2 % of its 8,192-node friction from 22 nodes per wavelength on. The coupled
/// paper case's mean friction and OLOA RMS change by 0.8 % and 0.9 % from 1,536 to 3,072 nodes.
/// The run must also be able to show this with its own estimate from half the nodes. At 32
/// nodes per feature (1,536 nodes) that estimate is 2.3 % in friction, above the 2 %
/// resolution tolerance, because the half grid of 16 nodes per feature is outside the
/// asymptotic range. At 48 (2,304 nodes) it is 1.0 % and 0.9 %, so the run is resolved by its
/// own measure, in about 3 s on 2 cores with the estimate (docs/model.md §11).
pub const NODES_PER_FEATURE: f64 = 48.0;
/// Nodes of the default grid of a smooth line contact (and the fewest of a textured one).
pub const SMOOTH_NODES: usize = 256;
/// The default grid's node count is a multiple of this.
pub const NODE_QUANTUM: usize = 256;
/// Most nodes the default grid takes (the range of `solver.nx`); a texture that needs more is
/// reported as not resolved.
pub const MAX_NODES: usize = 16_384;
/// Points along the path of contact at which the rule evaluates the Hertz half-width.
pub const PATH_SAMPLES: usize = 65;

/// The shortest length a pattern needs resolved, m: the profile wavelength, the dimple
/// diameter (minor axis; `2 R` for the Mourier dimple), the groove or chevron width, the fractal's shortest wavelength
/// where it states one; None for a smooth surface or a pattern without one.
pub fn shortest_feature(spec: &TextureSpec) -> Option<f64> {
    match *spec {
        TextureSpec::Smooth => None,
        TextureSpec::Random { wavelength, .. }
        | TextureSpec::Sine { wavelength, .. }
        | TextureSpec::SemiEllipse { wavelength, .. } => Some(wavelength),
        TextureSpec::Dimples { diameter, .. } => Some(diameter),
        TextureSpec::EllipticDimples { minor, major, .. } => Some(minor.min(major)),
        TextureSpec::Grooves { width, .. } | TextureSpec::Chevrons { width, .. } => Some(width),
        TextureSpec::FractalWm { wavelength, .. } => wavelength,
        TextureSpec::SelfAffine { short_cutoff, .. } => short_cutoff,
        TextureSpec::Sierpinski { .. } => None,
        TextureSpec::MourierDimple { radius, .. } => Some(2.0 * radius),
    }
}

/// Where a run's grid along x came from (`grid_rule` in the `discretization` objects).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GridRule {
    /// `--nx` or `[solver] nx`.
    Stated,
    /// The texture rule: the line model's [`NODES_PER_FEATURE`] nodes per shortest feature,
    /// or the strip model's ([`Problem::strip_grid`]).
    Texture,
    /// The fixed default of a smooth contact ([`SMOOTH_NODES`]; the strip's 32 rows).
    Default,
}

/// How the line model's grid of a problem was chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineGrid {
    /// Grid nodes along x.
    pub nodes: usize,
    /// True when `[solver] nx` set them; false when the texture rule chose them.
    pub stated: bool,
    /// Nodes the rule asked for before rounding and the bounds (None: stated, smooth, or a
    /// texture without a feature length).
    pub needed: Option<usize>,
    /// Largest static Hertz half-width along the path, m (None: stated or smooth).
    pub b_max: Option<f64>,
}

impl LineGrid {
    /// True when the rule wanted more than [`MAX_NODES`] nodes.
    pub fn capped(&self) -> bool {
        self.needed.is_some_and(|n| n > MAX_NODES)
    }
}

impl Problem {
    /// The line model's grid nodes: `[solver] nx` when stated, else the texture rule of this
    /// module.
    pub fn line_nodes(&self) -> usize {
        self.line_grid().nodes
    }

    /// Grid nodes along x of a run with `model` (`textured`: the texture is on): `[solver]
    /// nx` when stated; else the texture rule of a textured line model, the strip model's
    /// rule ([`Problem::strip_grid`]), [`SMOOTH_NODES`] otherwise.
    pub fn solver_nodes(&self, model: Model, textured: bool) -> usize {
        match self.solver.nx {
            Some(n) => n,
            None if model == Model::Line && textured => self.line_nodes(),
            None if model == Model::Strip => self.strip_grid(textured).nx,
            None => SMOOTH_NODES,
        }
    }

    /// Where the x grid of a run with `model` comes from (`flag_nx`: `--nx`; `textured`: the
    /// texture is on): the rule behind [`Problem::solver_nodes`].
    pub fn grid_rule(&self, model: Model, textured: bool, flag_nx: Option<usize>) -> GridRule {
        if flag_nx.is_some() || self.solver.nx.is_some() {
            GridRule::Stated
        } else if (model == Model::Line && textured && self.line_grid().needed.is_some())
            || (model == Model::Strip && self.strip_grid(textured).from_texture)
        {
            GridRule::Texture
        } else {
            GridRule::Default
        }
    }

    /// The line model's grid and how it was chosen (see the module doc).
    pub fn line_grid(&self) -> LineGrid {
        if let Some(nodes) = self.solver.nx {
            return LineGrid {
                nodes,
                stated: true,
                needed: None,
                b_max: None,
            };
        }
        let smooth = LineGrid {
            nodes: SMOOTH_NODES,
            stated: false,
            needed: None,
            b_max: None,
        };
        let (Some(feature), Some(b_max)) = (shortest_feature(&self.texture.spec), self.b_max())
        else {
            return smooth;
        };
        let span = self.solver.domain_inlet + self.solver.domain_outlet;
        let needed = needed_count(NODES_PER_FEATURE * span * b_max / feature, 1);
        let nodes = rounded_count(needed, NODE_QUANTUM, SMOOTH_NODES, MAX_NODES);
        LineGrid {
            nodes,
            stated: false,
            needed: Some(needed),
            b_max: Some(b_max),
        }
    }

    /// Nodes per shortest texture feature that a line or strip grid of `nodes` nodes along x
    /// puts on the widest static contact of the path (the half-width of the grid rule of
    /// this module): `feature / (dX b_max)`. None when smooth, when the pattern has no
    /// feature length, or when the geometry gives no half-width.
    pub fn nodes_per_feature(&self, nodes: usize) -> Option<f64> {
        let feature = shortest_feature(&self.texture.spec)?;
        let b_max = self.b_max()?;
        let span = self.solver.domain_inlet + self.solver.domain_outlet;
        let dx = span / (nodes.max(2) - 1) as f64 * b_max;
        Some(feature / dx).filter(|v| v.is_finite())
    }

    /// The largest static Hertz half-width of the line contact, m (None when the geometry
    /// or materials do not give one: validation reports those).
    pub(super) fn b_max(&self) -> Option<f64> {
        let e = self.reduced_modulus().ok()?;
        // None for an invalid load or radius (validation names the field).
        let half_width = |load_per_length: f64, radius: f64| {
            hertz_line(load_per_length, radius, e)
                .ok()
                .map(|h| h.half_width)
        };
        if let Some(c) = &self.contact {
            return half_width(c.load, c.radius).filter(|b| b.is_finite() && *b > 0.0);
        }
        let pair = GearPair::new(self.gear_pair_spec().ok()?).ok()?;
        let op = self.operating().ok()?;
        let tooth_load = op.torque / pair.base_radius[0];
        let (s_a, s_e) = (pair.s_a, pair.s_e);
        (0..PATH_SAMPLES)
            .filter_map(|k| {
                let s = s_a + (s_e - s_a) * k as f64 / (PATH_SAMPLES - 1) as f64;
                let p = pair.point(s, op.speed_rpm);
                let pairs = pair.static_pairs_in_contact(s) as f64;
                half_width(tooth_load / pairs / pair.spec.face_width, p.reduced_radius)
            })
            .filter(|b| b.is_finite() && *b > 0.0)
            .reduce(f64::max)
    }
}

/// `extra + ceil(cells)`: the nodes (or rows) a grid rule asks for, `usize::MAX` when `cells`
/// is not finite or absurdly large.
pub(super) fn needed_count(cells: f64, extra: usize) -> usize {
    let cells = cells.ceil();
    if cells.is_finite() && cells < 1e9 {
        extra + cells as usize
    } else {
        usize::MAX
    }
}

/// `needed` rounded up to a multiple of `quantum`, within `[least, most]`.
pub(super) fn rounded_count(needed: usize, quantum: usize, least: usize, most: usize) -> usize {
    needed
        .div_ceil(quantum)
        .saturating_mul(quantum)
        .clamp(least, most)
}
