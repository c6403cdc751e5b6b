//! Files: texture-map exports and their readers, JSON sidecars, atomic writes and plots.
//!
//! Every writer goes through [`atomic::write_atomic`]: content goes to a temporary file in the
//! destination directory, is `fsync`ed and renamed over the final name, so an interrupted
//! export never leaves a half file under the final name. Output is deterministic: the same
//! surface gives byte-identical files.
//!
//! Texture maps ([`write_surface`] / [`read_surface`], chosen by extension):
//!
//! | ext | module | spacing in file | heights round trip |
//! | --- | --- | --- | --- |
//! | `.npy` | [`npy`] | no (sidecar or `--dx`) | exact |
//! | `.csv` | [`csv_grid`] | yes (comment line) | exact |
//! | `.png` | [`png16`] | yes (`tEXt`) | within half a step `(max - min) / 65535` |
//! | `.x3p` | [`x3p`] | yes (`main.xml`) | exact |
//!
//! A [`sidecar::Sidecar`] (`map.npy.json`) records generator, parameters, seed and statistics;
//! [`table::write_table_csv`] writes numeric tables and [`atomic::write_json_atomic`] JSON.
//! [`layout`] writes a texture's feature layout for a laser (CSV in m, SVG in mm).
//! [`report`] writes the result directories of the command-line runs (manifests, histories,
//! result tables and plots).
//! This module knows no physics: heights and spacings are metres throughout.

pub mod atomic;
pub mod csv_grid;
pub mod layout;
pub mod npy;
pub mod plot;
pub mod png16;
pub mod report;
pub mod sidecar;
pub mod table;
pub mod x3p;

use std::path::Path;

pub use atomic::{write_atomic, write_bytes_atomic, write_json_atomic};
pub use sidecar::{Sidecar, read_sidecar, sidecar_path, write_sidecar};

use crate::error::{CimtError, Result};
use crate::texture::Surface;

/// Heights read from a map file before the grid spacing is settled.
#[derive(Debug, Clone, PartialEq)]
pub struct HeightGrid {
    /// Number of points along x.
    pub nx: usize,
    /// Number of points along y.
    pub ny: usize,
    /// Heights, m, row-major `(ny, nx)` like [`Surface::heights`].
    pub heights: Vec<f64>,
    /// `(dx, dy)` in m if the file carries it.
    pub spacing: Option<(f64, f64)>,
}

/// The texture-map file formats, chosen by file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapFormat {
    /// NumPy `.npy`, float64 `(ny, nx)`.
    Npy,
    /// Comma-separated text, one line per row.
    Csv,
    /// 16-bit greyscale PNG with the scale in `tEXt` chunks.
    Png,
    /// ISO 5436-2 / OpenGPS `.x3p`.
    X3p,
}

/// The accepted map extensions, for messages.
pub const MAP_EXTENSIONS: &str = ".npy, .csv, .png, .x3p";

impl MapFormat {
    /// The format of `path` by its extension (case-insensitive), or `None`.
    pub fn of_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "npy" => Some(MapFormat::Npy),
            "csv" => Some(MapFormat::Csv),
            "png" => Some(MapFormat::Png),
            "x3p" => Some(MapFormat::X3p),
            _ => None,
        }
    }

    /// The format of `path`, or an [`CimtError::InvalidParameter`] naming `what` (e.g. `-o`) and
    /// the accepted extensions.
    pub fn require(path: &Path, what: &str) -> Result<Self> {
        Self::of_path(path).ok_or_else(|| {
            CimtError::invalid(
                what,
                path.display(),
                format!("the file extension must be one of {MAP_EXTENSIONS}"),
            )
        })
    }

    /// The lower-case extension without the dot, also the sidecar's `format` value.
    pub fn extension(self) -> &'static str {
        match self {
            MapFormat::Npy => "npy",
            MapFormat::Csv => "csv",
            MapFormat::Png => "png",
            MapFormat::X3p => "x3p",
        }
    }
}

/// Writes `s` to `path` in the format its extension names (see the module table), atomically.
///
/// Errors: [`CimtError::InvalidParameter`] for an unknown extension, [`CimtError::Io`] naming
/// the path if it cannot be written (e.g. its directory does not exist).
pub fn write_surface(path: &Path, s: &Surface) -> Result<()> {
    match MapFormat::require(path, "output file")? {
        MapFormat::Npy => npy::write_npy(path, s),
        MapFormat::Csv => csv_grid::write_csv(path, s),
        MapFormat::Png => png16::write_png16(path, s),
        MapFormat::X3p => x3p::write_x3p(path, s),
    }
}

/// Writes `s` to `path` and its sidecar next to it (`format` and grid fields of the sidecar
/// are set from the path and the surface).
pub fn write_surface_with_sidecar(path: &Path, s: &Surface, sidecar: &Sidecar) -> Result<()> {
    let format = MapFormat::require(path, "output file")?;
    write_surface(path, s)?;
    let mut meta = sidecar.clone();
    meta.nx = s.nx;
    meta.ny = s.ny;
    meta.dx = s.dx;
    meta.dy = s.dy;
    meta.format = format.extension().into();
    write_sidecar(path, &meta)
}

/// Reads the raw heights of a map file by its extension, without settling the spacing.
pub fn read_height_grid(path: &Path) -> Result<HeightGrid> {
    match MapFormat::require(path, "input file")? {
        MapFormat::Npy => npy::read_npy(path),
        MapFormat::Csv => csv_grid::read_csv(path),
        MapFormat::Png => png16::read_png16(path),
        MapFormat::X3p => x3p::read_x3p(path),
    }
}

/// Reads a texture map by its extension.
///
/// The grid spacing comes from, in order: the file itself (csv header, png `tEXt`, x3p), the
/// sidecar `<path>.json`, then `dx_hint` (m, used for both dx and dy). If none gives it the
/// error names `--dx`. A sidecar whose nx, ny disagree with the file is a format error (it
/// belongs to another map).
pub fn read_surface(path: &Path, dx_hint: Option<f64>) -> Result<Surface> {
    let grid = read_height_grid(path)?;
    let side = read_sidecar(path)?;
    if let Some(sc) = &side
        && (sc.nx, sc.ny) != (grid.nx, grid.ny)
    {
        return Err(CimtError::Format {
            path: sidecar_path(path).display().to_string(),
            message: format!(
                "sidecar describes {} x {} points but {} holds {} x {}",
                sc.nx,
                sc.ny,
                path.display(),
                grid.nx,
                grid.ny
            ),
        });
    }
    let (dx, dy) = match (grid.spacing, &side, dx_hint) {
        (Some(sp), _, _) => sp,
        (None, Some(sc), _) => (sc.dx, sc.dy),
        (None, None, Some(d)) => {
            if !(d.is_finite() && d > 0.0) {
                return Err(CimtError::invalid(
                    "--dx",
                    d,
                    "must be a finite grid spacing > 0 m",
                ));
            }
            (d, d)
        }
        (None, None, None) => {
            return Err(CimtError::invalid(
                "--dx",
                "missing",
                format!(
                    "{} does not carry the grid spacing and has no sidecar {}; give --dx in m",
                    path.display(),
                    sidecar_path(path).display()
                ),
            ));
        }
    };
    Surface::new(grid.nx, grid.ny, dx, dy, grid.heights).map_err(|e| CimtError::Format {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}
