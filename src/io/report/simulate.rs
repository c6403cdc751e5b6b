//! The result files of `cimt simulate` beside `summary.json`: `positions.csv` (one row per
//! contact position of the last pass), the friction, damping, along-the-path and residual
//! plots (svg and png) and `manifest.json` (the files and the problem as run).

use std::path::Path;

use serde::Serialize;

use crate::coupled::{CoupledResult, PositionOutput};
use crate::error::Result;
use crate::io::atomic::write_json_atomic;
use crate::io::plot::LinePlot;
use crate::io::table::write_table_csv;

use super::write_svg_png;

/// Writes `path` (`positions.csv`): one row per contact position (SI units: m, N, m/s,
/// N s/m, Pa, K, s; `converged` as 0/1).
pub fn write_positions(path: &Path, pos: &[PositionOutput]) -> Result<()> {
    let header = [
        "s",
        "force",
        "sliding_speed",
        "converged",
        "mu",
        "friction",
        "C_m",
        "F_s",
        "F_r",
        "h_central",
        "h_min",
        "p_max",
        "contact_load_ratio",
        "flash_temperature_max",
        "max_contact_temperature",
        "iterations",
        "thermal_iterations",
        "seconds",
        "grid_spacing",
        "window_steps",
        "window_mean_change",
        "window_beats",
        "mu_min",
        "mu_max",
        "mu_std",
        "C_m_std",
        "window_dt",
    ];
    let rows: Vec<Vec<f64>> = pos
        .iter()
        .map(|p| {
            let mut row = vec![
                p.s,
                p.force,
                p.sliding_speed,
                f64::from(u8::from(p.converged)),
                p.mu,
                p.friction,
                p.c_m,
                p.f_s,
                p.f_r,
                p.h_central,
                p.h_min,
                p.p_max,
                p.contact_load_ratio,
                p.flash_temperature_max,
                p.max_contact_temperature,
                p.iterations as f64,
                p.thermal_iterations as f64,
                p.seconds,
                p.grid_spacing,
            ];
            // A stationary position has no window: its columns are NaN.
            let w = p.window.as_ref();
            let nan = f64::NAN;
            row.extend([
                w.map_or(nan, |w| w.steps as f64),
                w.map_or(nan, |w| w.mean_change),
                w.map_or(nan, |w| w.beats),
                w.map_or(nan, |w| w.mu_min),
                w.map_or(nan, |w| w.mu_max),
                w.map_or(nan, |w| w.mu_std),
                w.map_or(nan, |w| w.c_m_std),
                w.map_or(nan, |w| w.dt),
            ]);
            row
        })
        .collect();
    write_table_csv(path, &header, &rows)
}

/// Writes the coupled run's plots into `dir` (svg and png): `friction` and `damping` (`cm`,
/// the C_m of the two pair slots fed to the dynamics, N s/m) over time,
/// `friction_along_path`, `flash_temperature`, `film_along_path` and the coupling
/// `residual`.
pub fn write_plots(dir: &Path, r: &CoupledResult, cm: &[Vec<f64>; 2]) -> Result<()> {
    let t = &r.dynamics.series;
    let ms: Vec<f64> = t.time.iter().map(|x| x * 1e3).collect();
    let friction = LinePlot::new(
        "Tooth friction force on the pinion (x)",
        "time (ms)",
        "friction (N)",
        ms.clone(),
    )
    .with_series("pair 1", t.friction[0].clone())
    .with_series("pair 2", t.friction[1].clone());
    let damping = LinePlot::new(
        "Film damping C_m fed to the dynamics",
        "time (ms)",
        "C_m (N s/m)",
        ms,
    )
    .with_series("pair 1", cm[0].clone())
    .with_series("pair 2", cm[1].clone());
    let mm: Vec<f64> = r.positions.iter().map(|p| p.s * 1e3).collect();
    let mu = LinePlot::new(
        "Friction coefficient along the path",
        "s (mm from the pitch point)",
        "mu (signed with u1 - u2)",
        mm.clone(),
    )
    .with_series("mu", r.positions.iter().map(|p| p.mu).collect());
    let temp = LinePlot::new(
        "Flash temperature along the path",
        "s (mm from the pitch point)",
        "temperature rise (K)",
        mm.clone(),
    )
    .with_series(
        "max flash temperature rise",
        r.positions
            .iter()
            .map(|p| p.flash_temperature_max)
            .collect(),
    );
    let film = LinePlot::new(
        "Film thickness along the path",
        "s (mm from the pitch point)",
        "film (µm)",
        mm,
    )
    .with_series(
        "h_central",
        r.positions.iter().map(|p| p.h_central * 1e6).collect(),
    )
    .with_series("h_min", r.positions.iter().map(|p| p.h_min * 1e6).collect());
    let it: Vec<f64> = (1..=r.residual_history.len()).map(|k| k as f64).collect();
    let residual = LinePlot::new(
        "Coupling residual (Eq. 1)",
        "iteration",
        "log10 residual",
        it,
    )
    .with_series(
        "log10 residual",
        r.residual_history
            .iter()
            .map(|v| v.max(1e-300).log10())
            .collect(),
    );
    write_svg_png(
        dir,
        vec![
            ("friction", friction),
            ("damping", damping),
            ("friction_along_path", mu),
            ("flash_temperature", temp),
            ("film_along_path", film),
            ("residual", residual),
        ],
    )
}

/// `manifest.json` of a simulate run: the files it wrote, for scripts.
#[derive(Debug, Serialize)]
struct Manifest<'a> {
    cimt_version: &'a str,
    command: &'a str,
    problem_file: String,
    files: Vec<(&'a str, &'a str)>,
    problem: String,
}

/// Writes `dir/manifest.json` of a simulate run of `problem_file`, whose problem as run is
/// `problem_toml` (the problem's TOML text).
pub fn write_manifest(dir: &Path, problem_file: &Path, problem_toml: String) -> Result<()> {
    let m = Manifest {
        cimt_version: env!("CARGO_PKG_VERSION"),
        command: "simulate",
        problem_file: problem_file.display().to_string(),
        files: vec![
            ("summary.json", "headline results, settings, warnings"),
            (
                "positions.csv",
                "contact results at each position of the last pass",
            ),
            ("timeseries.csv", "steady periods of the last dynamics run"),
            ("mesh_force.svg", "dynamic mesh force, total and per pair"),
            ("oloa.svg", "off-line-of-action displacement"),
            ("dte.svg", "dynamic transmission error"),
            ("friction.svg", "friction force per pair over time"),
            (
                "damping.svg",
                "C_m per pair over time (as fed to the dynamics)",
            ),
            (
                "friction_along_path.svg",
                "friction coefficient along the path",
            ),
            ("flash_temperature.svg", "flash temperature along the path"),
            (
                "film_along_path.svg",
                "central and minimum film along the path",
            ),
            ("residual.svg", "coupling residual history"),
        ],
        problem: problem_toml,
    };
    write_json_atomic(&dir.join("manifest.json"), &m)
}
