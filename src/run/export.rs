//! The texture map of a design as the optimizer exports it: the grid it is drawn on and the
//! surface with its sidecar description.

use crate::error::Result;
use crate::io::Sidecar;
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
