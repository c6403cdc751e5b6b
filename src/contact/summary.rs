//! The library side of `cimt contact`: dry elastic contact of a rough height map on a flat.

use super::deformation::{Boundary, FftDeformation};
use super::dry::{DrySettings, Loading, solve_dry};
use super::influence::reduced_modulus;
use crate::error::{CimtError, Result};
use crate::texture::Surface;

/// The JSON summary of `cimt contact` (docs/interface.md §4).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ContactSummary {
    /// Fraction of the map's cells in contact.
    pub contact_area_fraction: f64,
    /// Mean gap over the map, m.
    pub mean_gap: f64,
    /// Largest contact pressure, Pa.
    pub max_pressure: f64,
    /// Mean pressure over the map (the prescribed value), Pa.
    pub mean_pressure: f64,
    /// Solver iterations (two deformation evaluations each).
    pub iterations: usize,
    /// Final relative residual of the solver.
    pub residual: f64,
    /// True when the residual reached the tolerance.
    pub converged: bool,
    /// Wall-clock time of the solve including the operator set-up, s.
    pub seconds: f64,
}

/// Dry frictionless contact of `surface` (heights, m, positive towards the counterface) pressed
/// on a rigid-or-elastic flat at `mean_pressure` (Pa). Moduli `e1`, `e2` (Pa) and Poisson's
/// ratios `nu1`, `nu2` of the two bodies; `periodic` treats the map as one period in each
/// direction, otherwise it is an isolated patch; `tol` the solver's relative tolerance
/// (see [`super::dry`]). A map with `ny == 1` is solved as a plane-strain profile.
/// Non-convergence is reported in the summary (`converged == false`), not as an error.
#[allow(clippy::too_many_arguments)]
pub fn dry_contact_of_map(
    surface: &Surface,
    e1: f64,
    nu1: f64,
    e2: f64,
    nu2: f64,
    mean_pressure: f64,
    periodic: bool,
    tol: f64,
) -> Result<ContactSummary> {
    let start = std::time::Instant::now();
    let e_prime = reduced_modulus(e1, nu1, e2, nu2)?;
    if !(mean_pressure.is_finite() && mean_pressure > 0.0) {
        return Err(CimtError::invalid(
            "pressure",
            mean_pressure,
            "must be a finite pressure > 0 Pa",
        ));
    }
    let settings = DrySettings {
        tolerance: tol,
        ..DrySettings::default()
    };
    settings.validate()?;
    let mut op = if surface.ny == 1 {
        FftDeformation::line(surface.nx, surface.dx, e_prime, periodic)?
    } else {
        let b = if periodic {
            Boundary::Periodic
        } else {
            Boundary::Isolated
        };
        FftDeformation::surface(surface.nx, surface.ny, surface.dx, surface.dy, e_prime, b)?
    };
    let top = surface
        .heights
        .iter()
        .cloned()
        .fold(f64::NEG_INFINITY, f64::max);
    let separation: Vec<f64> = surface.heights.iter().map(|h| top - h).collect();
    let sol = solve_dry(
        &mut op,
        &separation,
        Loading::MeanPressure(mean_pressure),
        &settings,
        None,
    )?;
    Ok(ContactSummary {
        contact_area_fraction: sol.contact_area_fraction,
        mean_gap: sol.mean_gap,
        max_pressure: sol.max_pressure,
        mean_pressure: sol.mean_pressure,
        iterations: sol.iterations,
        residual: sol.residual,
        converged: sol.converged,
        seconds: start.elapsed().as_secs_f64(),
    })
}
