//! `cimt ehl --fields DIR`: the film fields of one lubricated contact, line or area model,
//! as data and plots. The directory must exist.

use std::path::Path;

use ndarray::Array2;

use crate::error::{CimtError, Result};
use crate::io::plot::{LinePlot, heatmap_png};
use crate::io::table::write_table_csv;
use crate::lubrication::area::{AreaSolution, Cavitation};
use crate::lubrication::line::LineSolution;
use crate::texture::Surface;

use super::write_svg_png;

/// Columns of `fields.csv`: x (m), pressure (Pa), film (m), shear stress (Pa), temperature
/// rise (K).
const FIELD_COLUMNS: [&str; 5] = ["x", "pressure", "film", "shear_stress", "temperature_rise"];

/// Writes `dir/fields.csv` of a line solution (temperature rise `rise`, K, or 0 when
/// isothermal) and its `pressure` and `film` plots (svg, png; x in µm, GPa, µm).
pub fn write_line_fields(dir: &Path, sol: &LineSolution, rise: Option<&[f64]>) -> Result<()> {
    let rows: Vec<Vec<f64>> = (0..sol.x.len())
        .map(|i| {
            vec![
                sol.x[i],
                sol.pressure[i],
                sol.film[i],
                sol.shear_stress[i],
                rise.map_or(0.0, |r| r[i]),
            ]
        })
        .collect();
    write_table_csv(&dir.join("fields.csv"), &FIELD_COLUMNS, &rows)?;
    write_profile_plots(dir, &sol.x, &sol.pressure, &sol.film, "")
}

/// Writes `dir/pressure.npy`, `film.npy` (and `temperature_rise.npy` when thermal,
/// `film_fraction.npy` under JFO cavitation), float64 `(ny, nx)` in Pa, m, K and 1;
/// `fields.csv` of the grid row nearest the middle of the y range (the point contact's
/// centre line y = 0); pressure and film plots of that row (svg, png); `film_map.png`, a heat
/// map of the film thickness.
pub fn write_area_fields(dir: &Path, sol: &AreaSolution, rise: Option<&[f64]>) -> Result<()> {
    let (nx, ny) = (sol.x.len(), sol.y.len());
    let mut maps = vec![("pressure", &sol.pressure[..]), ("film", &sol.film[..])];
    if let Some(r) = rise {
        maps.push(("temperature_rise", r));
    }
    if sol.cavitation == Cavitation::MassConserving {
        maps.push(("film_fraction", &sol.film_fraction[..]));
    }
    for (name, v) in maps {
        let path = dir.join(format!("{name}.npy"));
        let a = Array2::from_shape_vec((ny, nx), v.to_vec())
            .map_err(|e| CimtError::Numerical(format!("{name} map of {nx} x {ny}: {e}")))?;
        ndarray_npy::write_npy(&path, &a)
            .map_err(|e| CimtError::io(&path, std::io::Error::other(e)))?;
    }
    let j = sol.row_near(0.5 * (sol.y[0] + sol.y[ny - 1]));
    let at = |v: &[f64], i: usize| v[j * nx + i];
    let rows: Vec<Vec<f64>> = (0..nx)
        .map(|i| {
            vec![
                sol.x[i],
                at(&sol.pressure, i),
                at(&sol.film, i),
                at(&sol.shear_stress, i),
                rise.map_or(0.0, |r| at(r, i)),
            ]
        })
        .collect();
    write_table_csv(&dir.join("fields.csv"), &FIELD_COLUMNS, &rows)?;
    let (p, h) = sol.row(j);
    let title = format!(" at y = {:.1} µm", sol.y[j] * 1e6);
    write_profile_plots(dir, &sol.x, &p, &h, &title)?;
    let surface = Surface::new(
        nx,
        ny,
        sol.x[1] - sol.x[0],
        sol.y[1] - sol.y[0],
        sol.film.clone(),
    )?;
    heatmap_png(
        &dir.join("film_map.png"),
        &surface,
        "EHL film thickness h(x, y)",
    )
}

/// The `pressure` and `film` plots (svg, png) of one profile: `x` (m), pressure `p` (Pa) and
/// film `h` (m), plotted in µm, GPa and µm; `where_` is appended to the titles.
fn write_profile_plots(dir: &Path, x: &[f64], p: &[f64], h: &[f64], where_: &str) -> Result<()> {
    let um: Vec<f64> = x.iter().map(|x| x * 1e6).collect();
    let pressure = LinePlot::new(
        format!("EHL pressure{where_}"),
        "x (µm)",
        "pressure (GPa)",
        um.clone(),
    )
    .with_series("p", p.iter().map(|p| p * 1e-9).collect());
    let film = LinePlot::new(
        format!("EHL film thickness{where_}"),
        "x (µm)",
        "film (µm)",
        um,
    )
    .with_series("h", h.iter().map(|h| h * 1e6).collect());
    write_svg_png(dir, vec![("pressure", pressure), ("film", film)])
}
