//! Laser layout of dimple and groove textures: the SVG read back with an XML parser has the
//! lattice count, pitch and feature sizes of the design; the CSV agrees with the generated height
//! map point by point, also after `rq` scaling.

use std::collections::HashMap;
use std::f64::consts::PI;
use std::path::Path;

use cimt::io::layout::{DIMPLE_COLUMNS, GROOVE_COLUMNS, write_layout_svg};
use cimt::run::export::export_layout;
use cimt::texture::layout::{LayoutArea, feature_layout};
use cimt::texture::{DimpleProfile, HeightScale, Layout, Surface, TextureSpec};
use quick_xml::XmlVersion;
use quick_xml::events::Event;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// An SVG read back: the root's attributes, every other element (name, attributes) in
/// document order, and the text of `<title>` and `<desc>`.
struct Svg {
    root: HashMap<String, String>,
    elements: Vec<(String, HashMap<String, String>)>,
    title: String,
    desc: String,
}

impl Svg {
    fn of(name: &str, svg: &Svg) -> Vec<HashMap<String, String>> {
        svg.elements
            .iter()
            .filter(|(n, _)| n == name)
            .map(|(_, a)| a.clone())
            .collect()
    }
}

fn attributes(e: &quick_xml::events::BytesStart) -> HashMap<String, String> {
    e.attributes()
        .map(|a| {
            let a = a.expect("well-formed attribute");
            let key = a.key.as_ref().to_string();
            let value = a.normalized_value(XmlVersion::Implicit1_0).unwrap();
            (key, value.into_owned())
        })
        .collect()
}

/// Parses `text` with quick-xml, failing on any error, on unbalanced tags and on a root other
/// than one `<svg>`.
fn parse_svg(text: &str) -> Svg {
    let mut reader = quick_xml::Reader::from_str(text);
    let mut stack: Vec<String> = Vec::new();
    let mut roots = 0;
    let mut svg = Svg {
        root: HashMap::new(),
        elements: Vec::new(),
        title: String::new(),
        desc: String::new(),
    };
    loop {
        let event = reader.read_event().expect("well-formed XML");
        let (name, attrs, empty) = match &event {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => (
                e.local_name().as_ref().to_string(),
                attributes(e),
                matches!(event, Event::Empty(_)),
            ),
            Event::End(_) => {
                stack.pop().expect("an end tag closes an open element");
                continue;
            }
            Event::Text(t) => {
                let text = t.xml10_content();
                match stack.last().map(String::as_str) {
                    Some("title") => svg.title.push_str(&text),
                    Some("desc") => svg.desc.push_str(&text),
                    _ => assert!(text.trim().is_empty(), "stray text {text:?}"),
                }
                continue;
            }
            Event::GeneralRef(r) => {
                let c = r.resolve_char_ref().unwrap();
                let s = match (c, r.as_ref()) {
                    (Some(c), _) => c.to_string(),
                    (None, "amp") => "&".into(),
                    (None, "lt") => "<".into(),
                    (None, "gt") => ">".into(),
                    (None, "quot") => "\"".into(),
                    (None, "apos") => "'".into(),
                    (None, other) => panic!("unknown entity {other:?}"),
                };
                match stack.last().map(String::as_str) {
                    Some("title") => svg.title.push_str(&s),
                    Some("desc") => svg.desc.push_str(&s),
                    _ => panic!("entity outside title and desc"),
                }
                continue;
            }
            _ => continue,
        };
        if stack.is_empty() {
            roots += 1;
            assert_eq!(name, "svg", "root element");
            svg.root = attrs;
        } else {
            svg.elements.push((name.clone(), attrs));
        }
        if !empty {
            stack.push(name);
        }
    }
    assert!(stack.is_empty(), "unclosed elements {stack:?}");
    assert_eq!(roots, 1, "one root element");
    svg
}

fn num(attrs: &HashMap<String, String>, key: &str) -> f64 {
    attrs
        .get(key)
        .unwrap_or_else(|| panic!("attribute {key} missing in {attrs:?}"))
        .parse()
        .unwrap_or_else(|e| panic!("attribute {key}: {e}"))
}

/// Checks the size attributes and viewBox (mm) of `svg` against the rectangle `[0, lx] x [0,
/// ly]` (m).
fn check_size(svg: &Svg, lx: f64, ly: f64) {
    for (key, len) in [("width", lx), ("height", ly)] {
        let v = &svg.root[key];
        let mm: f64 = v.strip_suffix("mm").expect("mm units").parse().unwrap();
        assert!(rel(mm, len * 1e3) < 1e-12, "{key} {v} vs {len} m");
    }
    let vb: Vec<f64> = svg.root["viewBox"]
        .split_whitespace()
        .map(|s| s.parse().unwrap())
        .collect();
    assert_eq!(vb.len(), 4);
    assert_eq!((vb[0], vb[1]), (0.0, 0.0));
    assert!(
        rel(vb[2], lx * 1e3) < 1e-12 && rel(vb[3], ly * 1e3) < 1e-12,
        "{vb:?}"
    );
    let area = Svg::of("rect", svg);
    assert_eq!(area.len(), 1, "one outline");
    assert!(rel(num(&area[0], "width"), lx * 1e3) < 1e-12);
}

/// Lattice sites `((i + 1/2 [+ 1/2 on odd hexagonal rows]) a, r b)`, `i`, `r` integers, in the
/// closed rectangle `[0, lx] x [0, ly]`, counted row by row from the lattice's definition
/// (module doc of `parametric`).
fn expected_count(a: f64, layout: Layout, lx: f64, ly: f64) -> usize {
    let b = match layout {
        Layout::Square => a,
        Layout::Hexagonal => a * 3f64.sqrt() / 2.0,
    };
    let rows = (ly / b).floor() as usize + 1;
    (0..rows)
        .map(|r| {
            let first = if layout == Layout::Hexagonal && r % 2 == 1 {
                1.0
            } else {
                0.5
            };
            // Integers i (of either sign) with 0 <= (i + first) a <= lx: on odd hexagonal rows
            // i = -1 puts a centre on x = 0.
            ((lx / a - first).floor() - (-first).ceil() + 1.0).max(0.0) as usize
        })
        .sum()
}

#[test]
fn layout_svg_dimples_have_the_lattice_count_pitch_and_diameter_of_the_design() {
    let dir = tempfile::tempdir().unwrap();
    let (d, rho) = (40e-6, 0.15);
    for layout in [Layout::Square, Layout::Hexagonal] {
        // Spacing from the area density, computed here from its definition.
        let cell = PI * d * d / 4.0 / rho;
        let a = match layout {
            Layout::Square => cell.sqrt(),
            Layout::Hexagonal => (2.0 * cell / 3f64.sqrt()).sqrt(),
        };
        assert!(
            rel(
                cimt::texture::dimple_lattice_spacing(PI * d * d / 4.0, rho, layout),
                a
            ) < 1e-15
        );
        let spec = TextureSpec::Dimples {
            diameter: d,
            depth: 3e-6,
            density: rho,
            layout,
            profile: DimpleProfile::Spherical,
            rq: None,
        };
        // An areal map (700 x 500 points at 1 um) and a line-model profile across a 2.3 mm face.
        let areas = [
            (LayoutArea::of_map(700, 500, 1e-6, 1e-6), 699e-6, 499e-6),
            (
                LayoutArea::of_profile(2001, 0.5e-6, 2.3e-3).unwrap(),
                1e-3,
                2.3e-3,
            ),
        ];
        for (area, lx, ly) in areas {
            let l = feature_layout(&spec, &area, HeightScale::IDENTITY)
                .unwrap()
                .unwrap();
            let path = dir.path().join("layout.svg");
            write_layout_svg(&path, &l, "dimples & <test>").unwrap();
            let svg = parse_svg(&std::fs::read_to_string(&path).unwrap());
            check_size(&svg, lx, ly);
            assert_eq!(svg.title, "dimples & <test>");
            assert!(
                svg.desc.contains("dimples") && svg.desc.contains("1 mm"),
                "{}",
                svg.desc
            );
            let circles = Svg::of("circle", &svg);
            let expected = expected_count(a, layout, lx, ly);
            assert_eq!(circles.len(), expected, "{layout:?} {lx} x {ly} m");
            assert!(expected > 30, "a lattice of {expected} sites tests little");
            let centres: Vec<(f64, f64)> = circles
                .iter()
                .map(|c| (num(c, "cx"), num(c, "cy")))
                .collect();
            for c in &circles {
                let diameter = 2.0 * num(c, "r");
                assert!(rel(diameter, d * 1e3) < 1e-9, "diameter {diameter} mm");
            }
            // Nearest-neighbour distance of every centre: the lattice spacing.
            let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
            for (k, p) in centres.iter().enumerate() {
                let nn = centres
                    .iter()
                    .enumerate()
                    .filter(|&(m, _)| m != k)
                    .map(|(_, q)| (p.0 - q.0).hypot(p.1 - q.1))
                    .fold(f64::INFINITY, f64::min);
                lo = lo.min(nn);
                hi = hi.max(nn);
            }
            assert!(
                rel(lo, a * 1e3) < 1e-9 && rel(hi, a * 1e3) < 1e-9,
                "{lo} .. {hi} mm vs {a}"
            );
            // Every centre inside the rectangle.
            for &(x, y) in &centres {
                assert!((0.0..=lx * 1e3).contains(&x) && (0.0..=ly * 1e3).contains(&y));
            }
        }
    }
}

#[test]
fn layout_svg_elliptic_dimples_are_rotated_ellipses_of_the_design() {
    let spec = TextureSpec::EllipticDimples {
        major: 60e-6,
        minor: 20e-6,
        angle_deg: 35.0,
        depth: 2e-6,
        density: 0.1,
        layout: Layout::Hexagonal,
        profile: DimpleProfile::Flat,
        rq: None,
    };
    let l = feature_layout(
        &spec,
        &LayoutArea::of_map(800, 600, 1e-6, 1e-6),
        HeightScale::IDENTITY,
    )
    .unwrap()
    .unwrap();
    let svg = parse_svg(&cimt::io::layout::layout_svg(&l, "ellipses"));
    let ellipses = Svg::of("ellipse", &svg);
    let a = cimt::texture::dimple_lattice_spacing(PI * 60e-6 * 20e-6 / 4.0, 0.1, Layout::Hexagonal);
    assert_eq!(
        ellipses.len(),
        expected_count(a, Layout::Hexagonal, 799e-6, 599e-6)
    );
    // SVG's rotate(a) turns +x into (cos a, sin a): the map's pits lie along that direction
    // (24 um out, inside the 30 um semi-major axis) and not across it (beyond the 10 um
    // semi-minor axis).
    let map = spec.generate(800, 600, 1e-6, 1e-6, 1).unwrap();
    let (sn, cs) = 35f64.to_radians().sin_cos();
    let height = |x: f64, y: f64| {
        let (i, j) = ((x / 1e-6).round(), (y / 1e-6).round());
        ((0.0..800.0).contains(&i) && (0.0..600.0).contains(&j))
            .then(|| map.heights[j as usize * 800 + i as usize])
    };
    let mut probed = 0;
    for e in &ellipses {
        assert!(rel(2.0 * num(e, "rx"), 0.060) < 1e-9 && rel(2.0 * num(e, "ry"), 0.020) < 1e-9);
        let expected = format!("rotate(35 {} {})", e["cx"], e["cy"]);
        assert_eq!(e["transform"], expected);
        let (cx, cy) = (num(e, "cx") * 1e-3, num(e, "cy") * 1e-3);
        for t in [-24e-6, 24e-6] {
            if let (Some(along), Some(across)) = (
                height(cx + t * cs, cy + t * sn),
                height(cx - t * sn, cy + t * cs),
            ) {
                assert_eq!((along, across), (-2e-6, 0.0), "dimple at ({cx:e}, {cy:e})");
                probed += 1;
            }
        }
    }
    assert!(probed > 60, "{probed} probes");
}

/// A `<line>` element: `((x1, y1), (x2, y2), stroke-width)`, mm.
type Line = ((f64, f64), (f64, f64), f64);

/// The `<line>` elements of `svg`.
fn lines(svg: &Svg) -> Vec<Line> {
    Svg::of("line", svg)
        .iter()
        .map(|l| {
            (
                (num(l, "x1"), num(l, "y1")),
                (num(l, "x2"), num(l, "y2")),
                num(l, "stroke-width"),
            )
        })
        .collect()
}

#[test]
fn layout_svg_grooves_have_the_pitch_and_width_of_the_design() {
    let (w, p) = (12e-6, 80e-6);
    for angle_deg in [0.0f64, 20.0] {
        let spec = TextureSpec::Grooves {
            width: w,
            depth: 1e-6,
            pitch: p,
            angle_deg,
            rq: None,
        };
        let (lx, ly) = (599e-6, 399e-6);
        let l = feature_layout(
            &spec,
            &LayoutArea::of_map(600, 400, 1e-6, 1e-6),
            HeightScale::IDENTITY,
        )
        .unwrap()
        .unwrap();
        let svg = parse_svg(&cimt::io::layout::layout_svg(&l, "grooves"));
        check_size(&svg, lx, ly);
        let lines = lines(&svg);
        // Centrelines u = x cos - y sin = (k + 1/2) p strictly inside the corners' range of u.
        let (sn, cs) = angle_deg.to_radians().sin_cos();
        let (u_min, u_max) = (-ly * sn, lx * cs);
        let expected = ((u_max / p - 0.5).floor() - (u_min / p - 0.5).ceil()) as usize + 1;
        assert_eq!(lines.len(), expected, "angle {angle_deg}");
        assert!(expected >= 7);
        let mut across = Vec::new();
        for &((x1, y1), (x2, y2), sw) in &lines {
            assert!(rel(sw, w * 1e3) < 1e-9, "stroke width {sw} mm");
            // Along (sin, cos): parallel to the design's grooves.
            let len = (x2 - x1).hypot(y2 - y1);
            assert!(((x2 - x1) / len - sn).abs() < 1e-9 && ((y2 - y1) / len - cs).abs() < 1e-9);
            across.push(0.5 * ((x1 + x2) * cs - (y1 + y2) * sn));
        }
        across.sort_by(f64::total_cmp);
        for pair in across.windows(2) {
            let pitch = pair[1] - pair[0];
            assert!(
                rel(pitch, p * 1e3) < 1e-9,
                "pitch {pitch} mm at {angle_deg} deg"
            );
        }
    }
}

#[test]
fn layout_svg_chevron_arms_have_the_pitch_and_width_of_the_design() {
    let (w, p, angle) = (10e-6, 90e-6, 30.0f64);
    let spec = TextureSpec::Chevrons {
        width: w,
        depth: 1e-6,
        pitch: p,
        angle_deg: angle,
        rq: None,
    };
    let l = feature_layout(
        &spec,
        &LayoutArea::of_map(700, 301, 1e-6, 1e-6),
        HeightScale::IDENTITY,
    )
    .unwrap()
    .unwrap();
    let svg = parse_svg(&cimt::io::layout::layout_svg(&l, "chevrons"));
    let tn = angle.to_radians().tan();
    let yc = 0.15; // mm: the middle row of 301 rows at 1 um.
    let (mut upper, mut lower) = (Vec::new(), Vec::new());
    for ((x1, y1), (x2, y2), sw) in lines(&svg) {
        assert!(rel(sw, w * 1e3) < 1e-9);
        // Arm x = u + |y - y_c| tan(angle), the same u at both ends.
        let u1 = x1 - (y1 - yc).abs() * tn;
        let u2 = x2 - (y2 - yc).abs() * tn;
        assert!((u1 - u2).abs() < 1e-12, "{u1} {u2}");
        if y1.min(y2) >= yc - 1e-12 {
            upper.push(u1)
        } else {
            lower.push(u1)
        }
    }
    for arms in [&mut upper, &mut lower] {
        arms.sort_by(f64::total_cmp);
        assert!(arms.len() >= 8);
        for pair in arms.windows(2) {
            assert!(
                rel(pair[1] - pair[0], p * 1e3) < 1e-9,
                "pitch along x {pair:?}"
            );
        }
    }
    // Arms reaching [0, 0.699] mm: u in (-0.15 tan 30, 0.699], u = (k + 1/2) 0.09 mm.
    let (lo, hi): (f64, f64) = (-0.15 * tn, 0.699);
    let expected = ((hi / 0.09 - 0.5).floor() - (lo / 0.09 - 0.5).floor()) as usize;
    assert_eq!(upper.len(), expected);
    assert_eq!(lower.len(), expected);
}

/// The rows of a layout CSV (header checked against `columns`).
fn read_csv(path: &Path, columns: [&str; 7]) -> Vec<Vec<String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, columns);
    r.records()
        .map(|rec| rec.unwrap().iter().map(String::from).collect())
        .collect()
}

fn f(s: &str) -> f64 {
    s.parse().unwrap()
}

fn flat_dimples(rq: Option<f64>) -> TextureSpec {
    TextureSpec::Dimples {
        diameter: 30e-6,
        depth: 2e-6,
        density: 0.2,
        layout: Layout::Hexagonal,
        profile: DimpleProfile::Flat,
        rq,
    }
}

#[test]
fn layout_csv_of_flat_dimples_agrees_with_the_generated_map() {
    let (nx, ny, dx) = (400, 300, 1e-6);
    let spec = flat_dimples(None);
    let s: Surface = spec.generate(nx, ny, dx, dx, 1).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = export_layout(dir.path(), "t", "pinion", &spec, &s, 1, None)
        .unwrap()
        .unwrap();
    assert_eq!(out.files, ["t_layout.csv", "t_layout.svg"]);
    let rows = read_csv(&dir.path().join("t_layout.csv"), DIMPLE_COLUMNS);
    assert_eq!(rows.len(), out.features);
    let a = cimt::texture::dimple_lattice_spacing(PI * 30e-6 * 30e-6 / 4.0, 0.2, Layout::Hexagonal);
    assert_eq!(
        rows.len(),
        expected_count(a, Layout::Hexagonal, 399e-6, 299e-6)
    );
    let centres: Vec<(f64, f64)> = rows.iter().map(|r| (f(&r[1]), f(&r[2]))).collect();
    for r in &rows {
        assert_eq!(r[0], "dimple");
        assert_eq!((f(&r[3]), f(&r[4]), f(&r[5])), (30e-6, 30e-6, 0.0));
        assert_eq!(f(&r[6]), 2e-6);
        // The grid point nearest to the centre is at the flat bottom.
        let (i, j) = (
            (f(&r[1]) / dx).round() as usize,
            (f(&r[2]) / dx).round() as usize,
        );
        let h = s.heights[j * nx + i];
        assert!(
            (h + 2e-6).abs() < 1e-12,
            "height {h} m at centre ({}, {})",
            r[1],
            r[2]
        );
    }
    // Grid points well away from every listed centre (and from the rectangle's edge, where
    // dimples centred outside reach in) are on the plateau; interior points in a pit lie in a
    // listed dimple.
    let (radius, margin) = (15e-6, 15e-6 + 1.5 * dx);
    let (lx, ly) = ((nx - 1) as f64 * dx, (ny - 1) as f64 * dx);
    let (mut plateau, mut pits) = (0, 0);
    for j in 0..ny {
        for i in 0..nx {
            let (x, y) = (i as f64 * dx, j as f64 * dx);
            if x < margin || y < margin || x > lx - margin || y > ly - margin {
                continue;
            }
            let near = centres
                .iter()
                .map(|c| (x - c.0).hypot(y - c.1))
                .fold(f64::INFINITY, f64::min);
            let h = s.heights[j * nx + i];
            if near > radius + 1.5 * dx {
                assert!(
                    h.abs() <= 1e-12,
                    "height {h} m at ({x}, {y}), {near} m from a dimple"
                );
                plateau += 1;
            }
            if h < 0.0 {
                assert!(
                    near < radius,
                    "pit at ({x}, {y}) {near} m from the nearest listed centre"
                );
                pits += 1;
            }
        }
    }
    assert!(
        plateau > 20_000 && pits > 10_000,
        "{plateau} plateau, {pits} pit points checked"
    );
}

#[test]
fn layout_csv_depth_is_the_depth_of_the_rq_scaled_map() {
    let (nx, ny, dx, rq) = (400, 300, 1e-6, 0.4e-6);
    let spec = flat_dimples(Some(rq));
    let s = spec.generate(nx, ny, dx, dx, 1).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = export_layout(dir.path(), "t", "pinion", &spec, &s, 1, None)
        .unwrap()
        .unwrap();
    let rows = read_csv(&dir.path().join("t_layout.csv"), DIMPLE_COLUMNS);
    let depth = f(&rows[0][6]);
    assert!(rows.iter().all(|r| f(&r[6]) == depth));
    assert_eq!(depth, out.depth);
    let top = s.heights.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let bottom = s.heights.iter().copied().fold(f64::INFINITY, f64::min);
    // The scaled map is zero-mean: its plateau lies above 0, the pits `depth` below it.
    assert!(
        rel(depth, top - bottom) < 1e-12,
        "csv {depth} m, map {} m",
        top - bottom
    );
    assert!(
        rel(out.plateau, top) < 1e-12,
        "plateau {} m, map max {top} m",
        out.plateau
    );
    assert!(
        rel(depth, 2e-6) > 0.05,
        "the rq scaling changed the depth: {depth} m"
    );
    let sq = cimt::texture::areal_stats(&s).sq;
    assert!(rel(sq, rq) < 1e-12);
    // Each listed centre's nearest grid point is at the bottom.
    for r in &rows {
        let (i, j) = (
            (f(&r[1]) / dx).round() as usize,
            (f(&r[2]) / dx).round() as usize,
        );
        assert!(rel(s.heights[j * nx + i], bottom) < 1e-12);
    }
}

/// Distance from `(x, y)` to the line through `(x0, y0)`, `(x1, y1)`.
fn to_line((x, y): (f64, f64), s: &[f64]) -> f64 {
    let (dx, dy) = (s[2] - s[0], s[3] - s[1]);
    ((x - s[0]) * dy - (y - s[1]) * dx).abs() / dx.hypot(dy)
}

#[test]
fn layout_csv_grooves_and_chevrons_cover_exactly_the_generated_grooves() {
    let (nx, ny, dx) = (500, 301, 1e-6);
    let (w, depth) = (9e-6, 1.5e-6);
    let specs = [
        TextureSpec::Grooves {
            width: w,
            depth,
            pitch: 70e-6,
            angle_deg: 25.0,
            rq: None,
        },
        TextureSpec::Chevrons {
            width: w,
            depth,
            pitch: 70e-6,
            angle_deg: 30.0,
            rq: None,
        },
    ];
    for spec in specs {
        let chevron = matches!(spec, TextureSpec::Chevrons { .. });
        let s = spec.generate(nx, ny, dx, dx, 1).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let out = export_layout(dir.path(), "t", "gear", &spec, &s, 1, None)
            .unwrap()
            .unwrap();
        let rows = read_csv(&dir.path().join("t_layout.csv"), GROOVE_COLUMNS);
        assert_eq!(rows.len(), out.features);
        let kind = if chevron { "chevron-arm" } else { "groove" };
        let segs: Vec<Vec<f64>> = rows
            .iter()
            .map(|r| {
                assert_eq!(r[0], kind);
                assert_eq!((f(&r[5]), f(&r[6])), (w, depth));
                r[1..5].iter().map(|v| f(v)).collect()
            })
            .collect();
        let yc = 150e-6;
        let (lx, ly) = ((nx - 1) as f64 * dx, (ny - 1) as f64 * dx);
        let (mut inside, mut outside) = (0, 0);
        for j in 0..ny {
            for i in 0..nx {
                let p = (i as f64 * dx, j as f64 * dx);
                // Away from the edges (grooves centred outside reach in) and, for chevrons,
                // from the tip row (where the two arms meet).
                if p.0 < w || p.1 < w || p.0 > lx - w || p.1 > ly - w {
                    continue;
                }
                if chevron && (p.1 - yc).abs() < w {
                    continue;
                }
                let near = segs
                    .iter()
                    .filter(|sg| !chevron || (sg[1].min(sg[3])..=sg[1].max(sg[3])).contains(&p.1))
                    .map(|sg| to_line(p, sg))
                    .fold(f64::INFINITY, f64::min);
                if (near - 0.5 * w).abs() < 1e-12 {
                    continue;
                }
                let h = s.heights[j * nx + i];
                if near < 0.5 * w {
                    assert_eq!(
                        h, -depth,
                        "{kind}: ({:e}, {:e}) {near:e} m from a centreline",
                        p.0, p.1
                    );
                    inside += 1;
                } else {
                    assert_eq!(
                        h, 0.0,
                        "{kind}: ({:e}, {:e}) {near:e} m from a centreline",
                        p.0, p.1
                    );
                    outside += 1;
                }
            }
        }
        assert!(
            inside > 10_000 && outside > 50_000,
            "{kind}: {inside} in, {outside} out"
        );
    }
}
