//! `cimt ehl --fields` of the area (x, y) models: maps, the centre line and plots.

use std::path::Path;

use anyhow::Context;
use ndarray::Array2;

use cimt::io::plot::LinePlot;
use cimt::lubrication::area::{AreaSolution, Cavitation};
use cimt::texture::Surface;

use super::UsageError;

/// Writes DIR/pressure.npy, film.npy (and temperature_rise.npy when thermal,
/// film_fraction.npy under JFO cavitation), float64 `(ny, nx)` in Pa, m, K and 1; fields.csv of the grid row nearest the middle of the y range
/// (the point contact's centre line y = 0); pressure and film plots of that row (svg, png);
/// film_map.png, a heat map of the film thickness.
pub(super) fn write_area_fields(
    dir: &Path,
    sol: &AreaSolution,
    rise: Option<&[f64]>,
) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)
        .map_err(|e| UsageError(format!("cannot create --fields {}: {e}", dir.display())))?;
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
        let a = Array2::from_shape_vec((ny, nx), v.to_vec())?;
        ndarray_npy::write_npy(&path, &a).with_context(|| format!("writing {}", path.display()))?;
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
    let path = dir.join("fields.csv");
    cimt::io::table::write_table_csv(
        &path,
        &["x", "pressure", "film", "shear_stress", "temperature_rise"],
        &rows,
    )
    .with_context(|| format!("writing {}", path.display()))?;
    let (p, h) = sol.row(j);
    let um: Vec<f64> = sol.x.iter().map(|x| x * 1e6).collect();
    let y_um = sol.y[j] * 1e6;
    let pressure = LinePlot::new(
        format!("EHL pressure at y = {y_um:.1} µm"),
        "x (µm)",
        "pressure (GPa)",
        um.clone(),
    )
    .with_series("p", p.iter().map(|p| p * 1e-9).collect());
    let film = LinePlot::new(
        format!("EHL film thickness at y = {y_um:.1} µm"),
        "x (µm)",
        "film (µm)",
        um,
    )
    .with_series("h", h.iter().map(|h| h * 1e6).collect());
    for (name, plot) in [("pressure", pressure), ("film", film)] {
        cimt::io::plot::line_plot_svg(&dir.join(format!("{name}.svg")), &plot)?;
        cimt::io::plot::line_plot_png(&dir.join(format!("{name}.png")), &plot)?;
    }
    let surface = Surface::new(
        nx,
        ny,
        sol.x[1] - sol.x[0],
        sol.y[1] - sol.y[0],
        sol.film.clone(),
    )?;
    cimt::io::plot::heatmap_png(
        &dir.join("film_map.png"),
        &surface,
        "EHL film thickness h(x, y)",
    )?;
    Ok(())
}
