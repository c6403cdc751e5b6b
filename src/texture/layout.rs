//! The feature layout of a dimple or groove texture in real dimensions: where each feature of a
//! [`TextureSpec`] lies, what a laser scanner marks.
//!
//! [`feature_layout`] lists the features of the `dimples`, `elliptic-dimples`, `grooves` and
//! `chevrons` patterns exactly as [`TextureSpec::generate`] draws them: the same lattice
//! ([`Lattice`], spacing [`dimple_lattice_spacing`]), the same groove centrelines and chevron
//! arms (the generator's pitch, angle and chevron centre line), and the depth the generated map
//! holds (after the `rq` scaling, [`HeightScale`]). Coordinates are the map's own, m: the
//! generator samples `x = i dx`, `y = j dy` (x along the rolling direction, y across the face).
//!
//! A dimple is listed when its centre lies in the closed rectangle [`LayoutArea::rect`]; a
//! groove centreline or chevron arm is clipped to the rectangle and listed when a piece of
//! positive length remains (one straight segment per groove or arm). A feature whose centre
//! lies outside but which reaches into the rectangle is not listed.

use serde::Serialize;

use crate::error::{CimtError, Result};
use crate::texture::parametric::{
    Groove, Lattice, across_grooves, chevron_centre_y, dimple_lattice_spacing, ellipse_area,
};
use crate::texture::{DimpleProfile, HeightScale, Layout, TextureSpec};

/// Largest number of features a layout lists (a larger rectangle is an error, not a file of
/// gigabytes).
pub const MAX_FEATURES: usize = 1 << 24;

/// A closed rectangle `[x_min, x_max] x [y_min, y_max]`, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rect {
    /// Lower x bound, m.
    pub x_min: f64,
    /// Upper x bound, m.
    pub x_max: f64,
    /// Lower y bound, m.
    pub y_min: f64,
    /// Upper y bound, m.
    pub y_max: f64,
}

impl Rect {
    /// Extent along x, m.
    pub fn width(&self) -> f64 {
        self.x_max - self.x_min
    }

    /// Extent along y, m.
    pub fn height(&self) -> f64 {
        self.y_max - self.y_min
    }
}

/// Where a layout lists features: the rectangle, and the line `y` the generator puts the
/// chevron tips on for the map the layout describes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayoutArea {
    /// The rectangle, m, in the map's coordinates.
    pub rect: Rect,
    /// The chevron centre line `y_c` of the map, m ([`chevron_centre_y`]).
    pub chevron_centre_y: f64,
}

impl LayoutArea {
    /// The area of an areal map of `nx` x `ny` points spaced `dx`, `dy` (m): the rectangle its
    /// grid points cover, `[0, (nx - 1) dx] x [0, (ny - 1) dy]`, chevron tips on its middle row
    /// `(ny - 1) dy / 2`, as the generator draws them.
    pub fn of_map(nx: usize, ny: usize, dx: f64, dy: f64) -> Self {
        LayoutArea {
            rect: Rect {
                x_min: 0.0,
                x_max: nx.saturating_sub(1) as f64 * dx,
                y_min: 0.0,
                y_max: ny.saturating_sub(1) as f64 * dy,
            },
            chevron_centre_y: chevron_centre_y(ny.max(1), dy),
        }
    }

    /// The area of a profile (`ny = 1`) of `nx` points spaced `dx` (m) on a flank of face
    /// width `face_width` (m): `[0, (nx - 1) dx] x [0, face_width]`. The profile is the row
    /// `y = 0` of the texture the spec defines across the face (the generator samples a
    /// profile at `y = 0`: through a row of dimple centres, and through the chevron tips,
    /// whose centre line is `y_c = 0` for a profile), so the layout extends that texture
    /// across the face from the profile's row.
    ///
    /// Errors: [`CimtError::InvalidParameter`] on `gear.face_width` unless finite and > 0.
    pub fn of_profile(nx: usize, dx: f64, face_width: f64) -> Result<Self> {
        if !(face_width.is_finite() && face_width > 0.0) {
            return Err(CimtError::invalid(
                "gear.face_width",
                face_width,
                "must be finite and > 0 m for the layout of a profile across the face",
            ));
        }
        Ok(LayoutArea {
            rect: Rect {
                x_min: 0.0,
                x_max: nx.saturating_sub(1) as f64 * dx,
                y_min: 0.0,
                y_max: face_width,
            },
            chevron_centre_y: chevron_centre_y(1, dx),
        })
    }
}

impl LayoutArea {
    /// The area of a whole flank: its active profile of length `length` (m, along the
    /// rolling direction x, from the start of the active profile) by the face width
    /// `face_width` (m), `[0, length] x [0, face_width]`, for a texture drawn as a map of
    /// `ny` rows spaced `dy` (m; `ny = 1` for the line model's profile): the lattice of the
    /// map, which is periodic, continued over the flank, with the chevron tips on the map's
    /// centre line ([`chevron_centre_y`]).
    ///
    /// Errors: [`CimtError::InvalidParameter`] on `gear.face_width` (or the active profile
    /// length) unless finite and > 0.
    pub fn of_flank(length: f64, face_width: f64, ny: usize, dy: f64) -> Result<Self> {
        for (field, v) in [
            ("gear.face_width", face_width),
            ("active profile length", length),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CimtError::invalid(
                    field,
                    v,
                    "must be finite and > 0 m for the layout of a flank",
                ));
            }
        }
        Ok(LayoutArea {
            rect: Rect {
                x_min: 0.0,
                x_max: length,
                y_min: 0.0,
                y_max: face_width,
            },
            chevron_centre_y: chevron_centre_y(ny.max(1), dy),
        })
    }
}

/// A straight segment of a groove centreline, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Start x, m.
    pub x0: f64,
    /// Start y, m.
    pub y0: f64,
    /// End x, m.
    pub x1: f64,
    /// End y, m.
    pub y1: f64,
}

/// The features of a layout.
#[derive(Debug, Clone, PartialEq)]
pub enum Features {
    /// Dimples of one shape at lattice centres.
    Dimples {
        /// Full axis along the dimple's major direction, m (the diameter of a circle).
        major: f64,
        /// Full minor axis, m.
        minor: f64,
        /// Angle of the major axis from x, degrees (counter-clockwise from +x towards +y).
        angle_deg: f64,
        /// Cross-section.
        profile: DimpleProfile,
        /// Lattice.
        layout: Layout,
        /// The centres `(x, y)`, m, by rows of increasing y.
        centres: Vec<(f64, f64)>,
    },
    /// Straight grooves or chevron arms of one width.
    Grooves {
        /// Width across a groove (or an arm), m.
        width: f64,
        /// The pattern's angle from the y axis, degrees (the arms' half-angle for chevrons).
        angle_deg: f64,
        /// True for chevron arms.
        chevron: bool,
        /// The centreline segments.
        segments: Vec<Segment>,
    },
}

/// The features of one texture in a rectangle ([`feature_layout`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FeatureLayout {
    /// The pattern's name (`dimples`, `elliptic-dimples`, `grooves`, `chevrons`).
    pub pattern: &'static str,
    /// The rectangle the features are listed in, m.
    pub area: Rect,
    /// The pitch, m: the lattice spacing (nearest-neighbour centre distance) of dimples, the
    /// pitch across straight grooves, the pitch along x of chevrons.
    pub pitch: f64,
    /// Depth of every feature below the plateau as the generated map holds it, m: the spec's
    /// `depth` times the `rq` scale factor.
    pub depth: f64,
    /// Height of the plateau (the untextured surface) in the generated map, m: 0 without `rq`,
    /// else `-mean factor` (the map is shifted to zero mean).
    pub plateau: f64,
    /// The features.
    pub features: Features,
}

impl FeatureLayout {
    /// Number of features listed (dimples, or groove / arm segments).
    pub fn count(&self) -> usize {
        match &self.features {
            Features::Dimples { centres, .. } => centres.len(),
            Features::Grooves { segments, .. } => segments.len(),
        }
    }

    /// The name of one feature: `dimple` (circular), `elliptic-dimple`, `groove` or
    /// `chevron-arm`.
    pub fn kind(&self) -> &'static str {
        match &self.features {
            Features::Dimples { .. } if self.pattern == "dimples" => "dimple",
            Features::Dimples { .. } => "elliptic-dimple",
            Features::Grooves { chevron: false, .. } => "groove",
            Features::Grooves { chevron: true, .. } => "chevron-arm",
        }
    }
}

/// True for the patterns [`feature_layout`] lists features of: dimples, elliptic dimples,
/// grooves and chevrons.
pub fn has_features(spec: &TextureSpec) -> bool {
    matches!(
        spec,
        TextureSpec::Dimples { .. }
            | TextureSpec::EllipticDimples { .. }
            | TextureSpec::Grooves { .. }
            | TextureSpec::Chevrons { .. }
    )
}

/// The features of `spec` in `area` (module doc), with depth and plateau from `scale`, the
/// scaling the generator applied to the exported map ([`TextureSpec::height_scale`] on its
/// grid). `None` for patterns without discrete features (smooth, the profiles, fractals,
/// Sierpinski carpets).
///
/// Errors: [`CimtError::InvalidParameter`] for a rectangle that is not finite and ordered, a
/// spacing or pitch that is not finite and > 0, or a rectangle holding more than
/// [`MAX_FEATURES`] features.
pub fn feature_layout(
    spec: &TextureSpec,
    area: &LayoutArea,
    scale: HeightScale,
) -> Result<Option<FeatureLayout>> {
    let r = area.rect;
    let ordered = [r.x_min, r.x_max, r.y_min, r.y_max, area.chevron_centre_y]
        .iter()
        .all(|v| v.is_finite())
        && r.x_min <= r.x_max
        && r.y_min <= r.y_max;
    if !ordered {
        return Err(CimtError::invalid(
            "layout area",
            format!("{r:?}"),
            "must be finite with x_min <= x_max and y_min <= y_max (m)",
        ));
    }
    let (pitch, depth, features) = match *spec {
        TextureSpec::Dimples {
            diameter,
            depth,
            density,
            layout,
            profile,
            ..
        } => dimples(
            &r,
            (diameter, diameter, 0.0),
            density,
            layout,
            profile,
            depth,
        )?,
        TextureSpec::EllipticDimples {
            major,
            minor,
            angle_deg,
            depth,
            density,
            layout,
            profile,
            ..
        } => dimples(
            &r,
            (major, minor, angle_deg),
            density,
            layout,
            profile,
            depth,
        )?,
        TextureSpec::Grooves {
            width,
            depth,
            pitch,
            angle_deg,
            ..
        } => {
            let g = groove(width, depth, pitch, angle_deg)?;
            (pitch, depth, groove_features(&r, g, angle_deg)?)
        }
        TextureSpec::Chevrons {
            width,
            depth,
            pitch,
            angle_deg,
            ..
        } => {
            let g = groove(width, depth, pitch, angle_deg)?;
            let f = chevron_features(&r, g, angle_deg, area.chevron_centre_y)?;
            (pitch, depth, f)
        }
        _ => return Ok(None),
    };
    Ok(Some(FeatureLayout {
        pattern: spec.name(),
        area: r,
        pitch,
        depth: depth * scale.factor,
        plateau: scale.apply(0.0),
        features,
    }))
}

fn positive(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(CimtError::invalid(field, v, "must be finite and > 0 m"))
    }
}

fn bounded(count: f64) -> Result<()> {
    if count.is_finite() && count <= MAX_FEATURES as f64 {
        Ok(())
    } else {
        Err(CimtError::invalid(
            "layout area",
            format!("about {count:.3e} features"),
            format!("must hold at most {MAX_FEATURES} features"),
        ))
    }
}

fn dimples(
    r: &Rect,
    (major, minor, angle_deg): (f64, f64, f64),
    density: f64,
    layout: Layout,
    profile: DimpleProfile,
    depth: f64,
) -> Result<(f64, f64, Features)> {
    let a = dimple_lattice_spacing(ellipse_area(major, minor), density, layout);
    positive("dimple lattice spacing", a)?;
    let lattice = Lattice::new(a, layout);
    let (xs, ys) = ((r.x_min, r.x_max), (r.y_min, r.y_max));
    bounded(lattice.count_bound(xs, ys))?;
    let features = Features::Dimples {
        major,
        minor,
        angle_deg,
        profile,
        layout,
        centres: lattice.centres_in(xs, ys),
    };
    Ok((a, depth, features))
}

fn groove(width: f64, depth: f64, pitch: f64, angle_deg: f64) -> Result<Groove> {
    positive("pitch", pitch)?;
    Ok(Groove {
        width,
        depth,
        pitch,
        angle: angle_deg.to_radians(),
    })
}

/// Straight grooves: the centrelines `u = u_k` ([`Groove::centreline`]) crossing the
/// rectangle, each clipped to it. A centreline is the line through `u_k (cos, -sin)` along
/// `(sin, cos)` of the groove angle.
fn groove_features(r: &Rect, g: Groove, angle_deg: f64) -> Result<Features> {
    let rot @ (sn, cs) = g.angle.sin_cos();
    let corners = [
        (r.x_min, r.y_min),
        (r.x_max, r.y_min),
        (r.x_min, r.y_max),
        (r.x_max, r.y_max),
    ]
    .map(|(x, y)| across_grooves(rot, x, y));
    let u_min = corners.iter().copied().fold(f64::INFINITY, f64::min);
    let u_max = corners.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    bounded((u_max - u_min) / g.pitch + 3.0)?;
    let mut segments = Vec::new();
    for k in (u_min / g.pitch - 0.5).floor() as i64 - 1..=(u_max / g.pitch - 0.5).ceil() as i64 + 1
    {
        let u = g.centreline(k);
        let start = (u * cs, -u * sn);
        if let Some(s) = clip(r, start, (sn, cs), (f64::NEG_INFINITY, f64::INFINITY)) {
            segments.push(s);
        }
    }
    Ok(Features::Grooves {
        width: g.width,
        angle_deg,
        chevron: false,
        segments,
    })
}

/// Chevron arms: from the tip `(u_k, y_c)` along `(tan, -1)` (below the centre line) and
/// `(tan, 1)` (above it), i.e. `x = u_k + |y - y_c| tan(angle)` as in the generator, each
/// clipped to the rectangle.
fn chevron_features(r: &Rect, g: Groove, angle_deg: f64, yc: f64) -> Result<Features> {
    let tn = g.angle.tan();
    let reach = (r.y_min - yc).abs().max((r.y_max - yc).abs()) * tn.abs();
    let (lo, hi) = (r.x_min - reach, r.x_max + reach);
    bounded(2.0 * ((hi - lo) / g.pitch + 3.0))?;
    let mut segments = Vec::new();
    for k in (lo / g.pitch - 0.5).floor() as i64 - 1..=(hi / g.pitch - 0.5).ceil() as i64 + 1 {
        let tip = (g.centreline(k), yc);
        for dir in [(tn, -1.0), (tn, 1.0)] {
            if let Some(s) = clip(r, tip, dir, (0.0, f64::INFINITY)) {
                segments.push(s);
            }
        }
    }
    Ok(Features::Grooves {
        width: g.width,
        angle_deg,
        chevron: true,
        segments,
    })
}

/// The part of the line `p + t d`, `t` in `[t0, t1]`, inside `r` (Liang–Barsky), when it has
/// a positive length; end points clamped onto the rectangle against round-off.
fn clip(r: &Rect, p: (f64, f64), d: (f64, f64), (mut t0, mut t1): (f64, f64)) -> Option<Segment> {
    for (pv, dv, lo, hi) in [(p.0, d.0, r.x_min, r.x_max), (p.1, d.1, r.y_min, r.y_max)] {
        if dv == 0.0 {
            if pv < lo || pv > hi {
                return None;
            }
        } else {
            let (a, b) = ((lo - pv) / dv, (hi - pv) / dv);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
    }
    if !(t0.is_finite() && t1.is_finite()) || t1 <= t0 {
        return None;
    }
    let at = |t: f64| {
        (
            (p.0 + t * d.0).clamp(r.x_min, r.x_max),
            (p.1 + t * d.1).clamp(r.y_min, r.y_max),
        )
    };
    let ((x0, y0), (x1, y1)) = (at(t0), at(t1));
    Some(Segment { x0, y0, x1, y1 })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(x_max: f64, y_max: f64) -> Rect {
        Rect {
            x_min: 0.0,
            x_max,
            y_min: 0.0,
            y_max,
        }
    }

    #[test]
    fn layout_clip_keeps_the_part_of_a_diagonal_inside_the_rectangle() {
        // The diagonal y = x through the unit square, from t = -1 to 2: the square's diagonal.
        let s = clip(&rect(1.0, 1.0), (0.0, 0.0), (1.0, 1.0), (-1.0, 2.0)).unwrap();
        assert_eq!((s.x0, s.y0, s.x1, s.y1), (0.0, 0.0, 1.0, 1.0));
        // A vertical line outside misses; one touching a corner only is no segment.
        assert!(clip(&rect(1.0, 1.0), (1.5, 0.0), (0.0, 1.0), (-9.0, 9.0)).is_none());
        assert!(clip(&rect(1.0, 1.0), (1.0, 1.0), (1.0, -1.0), (0.0, 9.0)).is_none());
    }

    #[test]
    fn layout_of_chevrons_on_a_profile_has_only_the_upper_arms() {
        // y_c = 0 for a profile: the arms below the tips have no length in [0, b].
        let spec = TextureSpec::Chevrons {
            width: 10e-6,
            depth: 2e-6,
            pitch: 100e-6,
            angle_deg: 30.0,
            rq: None,
        };
        let area = LayoutArea::of_profile(1001, 1e-6, 0.5e-3).unwrap();
        let l = feature_layout(&spec, &area, HeightScale::IDENTITY)
            .unwrap()
            .unwrap();
        let Features::Grooves { segments, .. } = &l.features else {
            panic!("chevrons are grooves")
        };
        let tn = 30f64.to_radians().tan();
        for s in segments {
            // Every arm rises from y0 to y1 along x = u_k + y tan(30 deg).
            assert!(s.y1 > s.y0, "{s:?}");
            let u0 = s.x0 - s.y0 * tn;
            let u1 = s.x1 - s.y1 * tn;
            let k = (u0 / 100e-6 - 0.5).round();
            assert!((u0 - (k + 0.5) * 100e-6).abs() < 1e-15, "{s:?}");
            assert!((u1 - u0).abs() < 1e-15, "{s:?}");
        }
        // Arms crossing [0, 1 mm] x [0, 0.5 mm]: u_k in (-0.5 tan 30 mm, 1 mm], k = -3 ..= 9.
        assert_eq!(segments.len(), 13);
    }
}
