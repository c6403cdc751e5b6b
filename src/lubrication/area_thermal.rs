//! Flash-temperature coupling of the area (strip, point) solver: the line model's Blok
//! moving-heat-source solution applied along x to every grid row (high Péclet: the heat a row
//! receives moves with the surfaces and lateral conduction is neglected), plus the mid-film
//! shear-heating rise, fed back into the viscosity and density and iterated to consistency by
//! the shared fixed point [`couple_temperature`].

use super::area::{AreaProblem, AreaSolution, AreaSolver};
use super::area_transient::amplitude_ramp;
use super::thermal::{
    SolveQuality, ThermalSettings, couple_temperature, film_temperature_target, flash_temperature,
};
use crate::error::Result;
use std::cell::Cell;

/// The thermal coupling solves the film inexactly while its temperature residual exceeds this
/// multiple of its tolerance (see [`solve_thermal_area`]).
pub const INEXACT_THERMAL_FACTOR: f64 = 10.0;

/// Fewest x nodes of a level of the thermal start's grid sequence (see
/// [`solve_thermal_area`]).
pub const THERMAL_COARSEST_NX: usize = 64;

/// A thermally coupled area solution.
#[derive(Debug, Clone, PartialEq)]
pub struct ThermalAreaSolution {
    /// The last EHL solution (solved with `film_temperature_rise`).
    pub area: AreaSolution,
    /// Surface flash temperature rise above the bulk temperature, K per node.
    pub surface_temperature_rise: Vec<f64>,
    /// Temperature rise used in the viscosity (surface plus mid-film), K per node.
    pub film_temperature_rise: Vec<f64>,
    /// Maximum surface (contact) temperature, bulk plus flash, K.
    pub max_contact_temperature: f64,
    /// Coupling iterations (one EHL solve each).
    pub iterations: usize,
    /// Fixed-point residual of the last iteration, K: the max difference between the rise the
    /// last solve used and the rise its frictional heat implies (the coupling tolerance).
    pub last_change: f64,
    /// The tolerance the last residual was held to, K (the absolute tolerance, or the
    /// relative one times the largest implied rise when that is larger).
    pub tolerance: f64,
    /// True when the coupling met its tolerance and the last solve converged.
    pub converged: bool,
}

/// Frictional heat flux per node, W/m^2: `|tau u_s|` of the film plus `w mu_b p |u_s|` of the
/// asperity contact.
pub fn area_heat_flux(sol: &AreaSolution, u_s: f64, mu_boundary: f64) -> Vec<f64> {
    (0..sol.pressure.len())
        .map(|k| {
            sol.contact_weight[k] * mu_boundary * sol.pressure[k] * u_s.abs()
                + (sol.shear_stress[k] * u_s).abs()
        })
        .collect()
}

/// Surface flash temperature rise per node, K: [`flash_temperature`] along x on every row.
pub fn area_flash_temperature(
    sol: &AreaSolution,
    q: &[f64],
    thermal: &ThermalSettings,
    u1: f64,
    u2: f64,
) -> Result<Vec<f64>> {
    let nx = sol.x.len();
    let dx = sol.x[1] - sol.x[0];
    let mut out = Vec::with_capacity(q.len());
    for row in q.chunks(nx) {
        out.extend(flash_temperature(
            row,
            dx,
            &thermal.solid1,
            u1,
            &thermal.solid2,
            u2,
        )?);
    }
    Ok(out)
}

/// Solves `problem` with the flash temperature fed back (see the module docs). `warm` is a
/// previous solution on the solver's grid. While the temperature residual of the last
/// iteration is above [`INEXACT_THERMAL_FACTOR`] times the tolerance, the film is solved
/// inexactly ([`AreaSolver::set_inexact`]): those iterates only steer the temperature, and
/// the coupling ends only on an exact solve. On the dimpled gear strip at B (256 x 32, JFO)
/// this takes 136 Newton iterations instead of 232 for the same result to 4e-8.
/// A cold coupling without a warm start is better started by [`solve_thermal_area_cold`].
pub fn solve_thermal_area(
    solver: &mut AreaSolver,
    problem: &AreaProblem,
    thermal: &ThermalSettings,
    warm: Option<&AreaSolution>,
) -> Result<ThermalAreaSolution> {
    thermal.validate()?;
    let c = &problem.contact;
    let u_s = c.sliding_speed();
    let n = solver.x().len() * solver.y().len();
    let mut prob = problem.clone();
    let initial = if prob.temperature_rise.is_empty() {
        vec![0.0; n]
    } else {
        prob.temperature_rise.clone()
    };
    // Inexact coupling: while the temperature residual of the last iteration is above
    // INEXACT_THERMAL_FACTOR times the tolerance, the EHL solve stops at a loose residual
    // (`AreaSolver::set_inexact`); the coupling only ends on an exact solve. The absolute
    // tolerance, also under a relative one: exact JFO solves cost 3-4 times the Newton
    // iterations of inexact ones while the rise still moves by a kelvin (the dimpled strip
    // at B, 256 x 32: 8, 9 and 13 against 2-4), so the exact solves start near 0.5 K.
    let loose = Cell::new(false);
    let out = couple_temperature(
        thermal,
        initial,
        warm.cloned(),
        |rise, w, last_residual| {
            loose.set(last_residual > INEXACT_THERMAL_FACTOR * thermal.tolerance);
            solver.set_inexact(loose.get());
            prob.temperature_rise = rise.to_vec();
            let r = solver.solve(&prob, w);
            solver.set_inexact(false);
            r
        },
        |sol| {
            let q = area_heat_flux(sol, u_s, c.lubricant.mu_boundary);
            let surface = area_flash_temperature(sol, &q, thermal, c.u1, c.u2)?;
            let target = film_temperature_target(
                thermal,
                &surface,
                &sol.shear_stress,
                &sol.film,
                |k| sol.contact_weight[k] >= 0.5,
                u_s,
                c.lubricant.conductivity,
            );
            Ok((surface, target))
        },
        |s| match (s.converged(), loose.get()) {
            (false, _) => SolveQuality::Failed,
            (true, true) => SolveQuality::Inexact,
            (true, false) => SolveQuality::Exact,
        },
    )?;
    let max_rise = out.surface.iter().cloned().fold(0.0, f64::max);
    Ok(ThermalAreaSolution {
        area: out.solution,
        max_contact_temperature: c.temperature + max_rise,
        surface_temperature_rise: out.surface,
        film_temperature_rise: out.rise,
        iterations: out.iterations,
        last_change: out.last_change,
        tolerance: out.tolerance,
        converged: out.converged,
    })
}

/// A cold thermal solve of `problem` (no warm start), by grid sequencing: when `problem`
/// has no temperature rise and no squeeze term, the thermal problem is first solved on the
/// next coarser grid ([`AreaSolver::coarser`], itself started the same way, down to
/// [`THERMAL_COARSEST_NX`] nodes in x), and its temperature rise and solution, resampled onto
/// this grid, start the fine coupling. A textured problem is brought to its full amplitude by
/// [`amplitude_ramp`] on the coarsest level only; where no coarser level exists or its
/// coupling fails, on this grid. Returns the solution and the ramp's amplitude steps (`None`
/// for a smooth problem).
///
/// On the dimpled gear strip at B (256 x 32, JFO) the fine grid needs 10 coupling iterations
/// instead of 15. The coarser levels are iterated to the absolute tolerance
/// (`thermal.tolerance`) even when `thermal` has a relative one: they only start this grid,
/// and a looser start costs it more than they save. The largest residual left by the
/// resampling, about 100 K, is the mid-film shear heating inside the dimples, which the
/// coarser grid samples differently.
pub fn solve_thermal_area_cold(
    solver: &mut AreaSolver,
    problem: &AreaProblem,
    thermal: &ThermalSettings,
) -> Result<(ThermalAreaSolution, Option<usize>)> {
    thermal.validate()?;
    if let Some(start) = coarse_thermal_start(solver, problem, thermal)? {
        let p = AreaProblem {
            temperature_rise: start.rise,
            ..problem.clone()
        };
        let t = solve_thermal_area(solver, &p, thermal, Some(&start.solution))?;
        return Ok((t, start.ramp_steps));
    }
    let textured = problem.texture.iter().any(|&d| d != 0.0);
    let (start, ramp_steps) = if textured {
        let (sol, steps) = amplitude_ramp(solver, problem)?;
        (sol.converged().then_some(sol), Some(steps))
    } else {
        (None, None)
    };
    let t = solve_thermal_area(solver, problem, thermal, start.as_ref())?;
    Ok((t, ramp_steps))
}

/// A fine-grid start resampled from a coarser grid's converged thermal coupling.
struct CoarseStart {
    /// Film temperature rise, K per node of the fine grid.
    rise: Vec<f64>,
    /// Warm start on the fine grid ([`AreaSolver::warm_start_from`]).
    solution: AreaSolution,
    /// Amplitude steps of the coarsest level's ramp (`None`: smooth).
    ramp_steps: Option<usize>,
}

/// The start of [`solve_thermal_area_cold`] from the next coarser grid: the temperature rise
/// and solution of the coarse coupling resampled onto `solver`'s grid, and the ramp steps of
/// the coarsest level. `None` when the problem is not cold, the grid cannot be coarsened or
/// the coarse coupling did not converge.
fn coarse_thermal_start(
    solver: &AreaSolver,
    problem: &AreaProblem,
    thermal: &ThermalSettings,
) -> Result<Option<CoarseStart>> {
    if !problem.temperature_rise.is_empty() || problem.squeeze.is_some() {
        return Ok(None);
    }
    let Some(mut coarse) = solver.coarser(&problem.contact)? else {
        return Ok(None);
    };
    if coarse.x().len() < THERMAL_COARSEST_NX {
        return Ok(None);
    }
    let cp = AreaProblem {
        contact: problem.contact.clone(),
        texture: coarse.resample_from(solver, &problem.texture),
        temperature_rise: Vec::new(),
        squeeze: None,
    };
    // The coarser levels only start this one: iterated to the absolute tolerance, as a
    // relative one there leaves this grid a worse start (the dimpled strip at B: 63 Newton
    // iterations on 256 x 32 instead of 47).
    let coarse_thermal = ThermalSettings {
        relative_tolerance: 0.0,
        ..thermal.clone()
    };
    let (t, ramp_steps) = solve_thermal_area_cold(&mut coarse, &cp, &coarse_thermal)?;
    if !t.converged {
        return Ok(None);
    }
    Ok(Some(CoarseStart {
        rise: solver.resample_from(&coarse, &t.film_temperature_rise),
        solution: solver.warm_start_from(&coarse, &t.area),
        ramp_steps,
    }))
}
