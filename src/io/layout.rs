//! Laser-ready files of a texture's feature layout ([`crate::texture::layout`]): a CSV table in
//! metres and an SVG drawing in millimetres, both written atomically.
//!
//! CSV ([`write_layout_csv`]): a header line, then one feature per row. Dimples:
//! `kind,x_m,y_m,major_m,minor_m,angle_deg,depth_m` (kind `dimple` or `elliptic-dimple`; the
//! centre, the full axes, the major axis' angle from +x towards +y, the depth below the
//! plateau; a circle has major = minor = its diameter). Grooves and chevron arms:
//! `kind,x0_m,y0_m,x1_m,y1_m,width_m,depth_m` (kind `groove` or `chevron-arm`; one straight
//! centreline segment per row, its width across the groove). Numbers parse back to the same
//! `f64` ([`format_number`]).
//!
//! SVG ([`layout_svg`]): one user unit is 1 mm, `width` and `height` carry `mm` units and the
//! `viewBox` is the layout's rectangle in mm, so a CAD or scanner import gets real size. x of
//! the drawing is the layout's x, y its y (SVG's y points down on screen, so the drawing is
//! mirrored against a plot with y up). Elements: `<title>`, `<desc>` (pattern, shape, depth, pitch,
//! rectangle, units), a `<rect id="area">` outline of the rectangle (no fill, stroke 0.01 mm),
//! a group `<g id="dimples">` of filled `<circle>` (circular) or `<ellipse>` (rotated by
//! `transform="rotate(angle_deg cx cy)"`) elements, or a group `<g id="grooves">` of `<line>`
//! centreline segments with `stroke-width` equal to the groove width and butt caps.

use std::fmt::Write as _;
use std::path::Path;

use super::atomic::{write_atomic, write_bytes_atomic};
use super::table::format_number;
use crate::error::Result;
use crate::texture::layout::{FeatureLayout, Features};

/// Column names of a dimple layout's CSV.
pub const DIMPLE_COLUMNS: [&str; 7] = [
    "kind",
    "x_m",
    "y_m",
    "major_m",
    "minor_m",
    "angle_deg",
    "depth_m",
];

/// Column names of a groove or chevron layout's CSV.
pub const GROOVE_COLUMNS: [&str; 7] =
    ["kind", "x0_m", "y0_m", "x1_m", "y1_m", "width_m", "depth_m"];

/// Writes `layout` as the CSV table of the module doc to `path`, atomically.
///
/// Errors: [`crate::CimtError::Io`] naming the path when it cannot be written.
pub fn write_layout_csv(path: &Path, layout: &FeatureLayout) -> Result<()> {
    let kind = layout.kind();
    let depth = format_number(layout.depth);
    write_atomic(path, |w| {
        let mut out = csv::Writer::from_writer(w);
        let mut row = |cells: [&str; 7]| out.write_record(cells).map_err(std::io::Error::other);
        match &layout.features {
            Features::Dimples {
                major,
                minor,
                angle_deg,
                centres,
                ..
            } => {
                row(DIMPLE_COLUMNS)?;
                let (major, minor, angle) = (
                    format_number(*major),
                    format_number(*minor),
                    format_number(*angle_deg),
                );
                for &(x, y) in centres {
                    let (x, y) = (format_number(x), format_number(y));
                    row([kind, &x, &y, &major, &minor, &angle, &depth])?;
                }
            }
            Features::Grooves {
                width, segments, ..
            } => {
                row(GROOVE_COLUMNS)?;
                let width = format_number(*width);
                for s in segments {
                    let [x0, y0, x1, y1] = [s.x0, s.y0, s.x1, s.y1].map(format_number);
                    row([kind, &x0, &y0, &x1, &y1, &width, &depth])?;
                }
            }
        }
        out.flush()
    })
}

/// Writes [`layout_svg`] of `layout` with `title` to `path`, atomically.
///
/// Errors: [`crate::CimtError::Io`] naming the path when it cannot be written.
pub fn write_layout_svg(path: &Path, layout: &FeatureLayout, title: &str) -> Result<()> {
    write_bytes_atomic(path, layout_svg(layout, title).as_bytes())
}

/// A length in m as an SVG number in mm: shortest round-trip decimal, no exponent, no `-0`.
fn mm(v: f64) -> String {
    format!("{}", v * 1e3 + 0.0)
}

/// Escapes text for an XML element body or attribute.
fn esc(s: &str) -> String {
    quick_xml::escape::escape(s).into_owned()
}

/// The SVG document of `layout` (module doc), titled `title`.
pub fn layout_svg(layout: &FeatureLayout, title: &str) -> String {
    let r = &layout.area;
    let (x, y, w, h) = (mm(r.x_min), mm(r.y_min), mm(r.width()), mm(r.height()));
    let mut s = String::new();
    // Writing into a String cannot fail.
    let _ = writeln!(
        s,
        "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n\
         <svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{w}mm\" \
         height=\"{h}mm\" viewBox=\"{x} {y} {w} {h}\">\n  <title>{}</title>\n  <desc>{}</desc>\n  \
         <rect id=\"area\" x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\" fill=\"none\" \
         stroke=\"#0000ff\" stroke-width=\"0.01\"/>",
        esc(title),
        esc(&description(layout))
    );
    match &layout.features {
        Features::Dimples {
            major,
            minor,
            angle_deg,
            centres,
            ..
        } => {
            let _ = writeln!(s, "  <g id=\"dimples\" fill=\"#000000\" stroke=\"none\">");
            let (rx, ry) = (mm(0.5 * major), mm(0.5 * minor));
            for &(cx, cy) in centres {
                let (cx, cy) = (mm(cx), mm(cy));
                if major == minor {
                    let _ = writeln!(s, "    <circle cx=\"{cx}\" cy=\"{cy}\" r=\"{rx}\"/>");
                } else if *angle_deg == 0.0 {
                    let _ = writeln!(
                        s,
                        "    <ellipse cx=\"{cx}\" cy=\"{cy}\" rx=\"{rx}\" ry=\"{ry}\"/>"
                    );
                } else {
                    let _ = writeln!(
                        s,
                        "    <ellipse cx=\"{cx}\" cy=\"{cy}\" rx=\"{rx}\" ry=\"{ry}\" \
                         transform=\"rotate({angle_deg} {cx} {cy})\"/>"
                    );
                }
            }
        }
        Features::Grooves {
            width, segments, ..
        } => {
            let _ = writeln!(
                s,
                "  <g id=\"grooves\" fill=\"none\" stroke=\"#000000\" stroke-linecap=\"butt\">"
            );
            let sw = mm(*width);
            for g in segments {
                let _ = writeln!(
                    s,
                    "    <line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke-width=\"{sw}\"/>",
                    mm(g.x0),
                    mm(g.y0),
                    mm(g.x1),
                    mm(g.y1)
                );
            }
        }
    }
    s.push_str("  </g>\n</svg>\n");
    s
}

/// The `<desc>` text: pattern, shape, depth, pitch, rectangle and units.
fn description(l: &FeatureLayout) -> String {
    let m = |v: f64| format!("{} m", format_number(v));
    let shape = match &l.features {
        Features::Dimples {
            major,
            minor,
            angle_deg,
            profile,
            layout,
            ..
        } => {
            let size = if major == minor {
                format!("diameter {}", m(*major))
            } else {
                format!(
                    "axes {} x {} at {angle_deg} deg from x",
                    m(*major),
                    m(*minor)
                )
            };
            format!(
                "{size}, {} profile, {} lattice of spacing {}",
                serde_plain(profile),
                serde_plain(layout),
                m(l.pitch)
            )
        }
        Features::Grooves {
            width,
            angle_deg,
            chevron,
            ..
        } => {
            let (pitch, angle) = if *chevron {
                ("along x", "arms at the half-angle")
            } else {
                ("across the grooves", "at")
            };
            format!(
                "width {}, pitch {} {pitch}, {angle} {angle_deg} deg from the y axis; one line \
                 per straight centreline segment, stroke width = groove width",
                m(*width),
                m(l.pitch)
            )
        }
    };
    format!(
        "Laser layout of a cimt {} texture: {} {} features, {shape}; depth {} below the \
         plateau (the depth in the exported height map, after any rq scaling; the plateau of \
         the map lies at {}). Features whose centres lie in x in [{}, {}] m, y in [{}, {}] m \
         (grooves clipped to it). Units: 1 user unit = 1 mm; x along the rolling direction, y \
         across the face (pointing down in the drawing).",
        l.pattern,
        l.count(),
        l.kind(),
        m(l.depth),
        m(l.plateau),
        format_number(l.area.x_min),
        format_number(l.area.x_max),
        format_number(l.area.y_min),
        format_number(l.area.y_max)
    )
}

/// The kebab-case name a serde enum is written with (`spherical`, `hexagonal`).
fn serde_plain<T: serde::Serialize>(v: &T) -> String {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => s,
        _ => String::from("?"),
    }
}
