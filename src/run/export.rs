//! The texture map of a design as the optimizer exports it: the grid it is drawn on, the
//! surface with its sidecar description, and the feature layout of a dimple or groove design
//! for a laser.

use std::path::Path;

use serde::Serialize;

use crate::error::Result;
use crate::io::Sidecar;
use crate::texture::layout::{LayoutArea, Rect, feature_layout, has_features};
use crate::texture::{Surface, TextureSpec};

/// Grid of an exported texture map `(nx, ny, dx)`: profile patterns (random, sine,
/// semi-ellipse) 1024 x 1 points at wavelength / 64; areal patterns 512 x 512 points at 1 µm.
pub fn export_grid(spec: &TextureSpec) -> (usize, usize, f64) {
    match spec {
        TextureSpec::Random { wavelength, .. }
        | TextureSpec::Sine { wavelength, .. }
        | TextureSpec::SemiEllipse { wavelength, .. } => (1024, 1, wavelength / 64.0),
        _ => (512, 512, 1e-6),
    }
}

/// The exported map of `spec` drawn with `seed` on [`export_grid`], and its sidecar
/// (generator, parameters, seed, ISO 25178-2 statistics); None for a smooth design.
pub fn export_texture(spec: &TextureSpec, seed: u64) -> Result<Option<(Surface, Sidecar)>> {
    if matches!(spec, TextureSpec::Smooth) {
        return Ok(None);
    }
    let (nx, ny, dx) = export_grid(spec);
    let surface: Surface = spec.generate(nx, ny, dx, dx, seed)?;
    let sidecar = texture_sidecar(&surface, spec, seed)?;
    Ok(Some((surface, sidecar)))
}

/// The sidecar of `surface` drawn from `spec` with `seed`: generator, parameters, seed and
/// ISO 25178-2 statistics (`format` and the grid are set when it is written).
pub fn texture_sidecar(surface: &Surface, spec: &TextureSpec, seed: u64) -> Result<Sidecar> {
    let stats = crate::texture::areal_stats(surface);
    let mut sidecar = Sidecar::for_surface(surface, "");
    sidecar.generator = spec.name().to_string();
    sidecar.parameters = serde_json::to_value(spec)
        .map_err(|e| crate::CimtError::Numerical(format!("texture parameters as JSON: {e}")))?;
    sidecar.seed = Some(seed);
    sidecar.statistics = serde_json::to_value(stats)
        .map_err(|e| crate::CimtError::Numerical(format!("texture statistics as JSON: {e}")))?;
    Ok(sidecar)
}

/// The feature layout written beside an exported map ([`export_layout`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LayoutExport {
    /// The files written, `{stem}_layout.csv` and `{stem}_layout.svg`.
    pub files: Vec<String>,
    /// Features listed (dimples, or groove / chevron-arm segments).
    pub features: usize,
    /// Pitch, m: dimple lattice spacing, pitch across straight grooves, chevron pitch along x.
    pub pitch: f64,
    /// Depth of the features below the plateau in the exported map, m (after `rq` scaling).
    pub depth: f64,
    /// Height of the plateau in the exported map, m (0 without `rq`).
    pub plateau: f64,
    /// The rectangle the features are listed in, m, in the map's coordinates.
    pub area: Rect,
}

/// Writes the feature layout of `surface` (drawn from `spec` with `seed`) into `dir` as
/// `{stem}_layout.csv` (m) and `{stem}_layout.svg` (mm), see [`crate::io::layout`]; `None`
/// (nothing written) for patterns without discrete features.
///
/// The rectangle ([`LayoutArea`]): with `flank_area = Some((length, face_width))` (m) the
/// whole flank, its active profile by the face width ([`LayoutArea::of_flank`]: the map's
/// periodic lattice continued over the flank, for the line model's profile and the strip
/// model's map alike); without it, the rectangle the map's grid points cover,
/// `[0, (nx - 1) dx] x [0, (ny - 1) dy]`. `flank` names the flank in the SVG title.
pub fn export_layout(
    dir: &Path,
    stem: &str,
    flank: &str,
    spec: &TextureSpec,
    surface: &Surface,
    seed: u64,
    flank_area: Option<(f64, f64)>,
) -> Result<Option<LayoutExport>> {
    if !has_features(spec) {
        return Ok(None);
    }
    let Surface { nx, ny, dx, dy, .. } = *surface;
    let area = match flank_area {
        Some((length, b)) => LayoutArea::of_flank(length, b, ny, dy)?,
        None => LayoutArea::of_map(nx, ny, dx, dy),
    };
    let scale = spec.height_scale(nx, ny, dx, dy, seed)?;
    let Some(layout) = feature_layout(spec, &area, scale)? else {
        return Ok(None);
    };
    let (csv, svg) = (format!("{stem}_layout.csv"), format!("{stem}_layout.svg"));
    crate::io::layout::write_layout_csv(&dir.join(&csv), &layout)?;
    let title = format!("cimt texture layout: {}, {flank} flank", layout.pattern);
    crate::io::layout::write_layout_svg(&dir.join(&svg), &layout, &title)?;
    Ok(Some(LayoutExport {
        files: vec![csv, svg],
        features: layout.count(),
        pitch: layout.pitch,
        depth: layout.depth,
        plateau: layout.plateau,
        area: layout.area,
    }))
}
