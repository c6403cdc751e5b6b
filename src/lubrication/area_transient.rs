//! Moving textures on an area (strip or point) contact: implicit-Euler time marching of the
//! [`AreaSolver`] over a window, with time means and spread of the outputs and a per-step
//! mass-balance check (issue 5 item 3, the 2-D form of [`super::transient`]).
//!
//! Each flank's texture moves with its own surface speed, so the composite gap
//! `delta(x, y, t)` is supplied per time by a [`MovingGap`]: [`MovingMaps`] for periodic
//! height maps of both flanks (the strip model of a gear mesh), or any closure (a single
//! dimple on a ball, as in Mourier et al. 2006). The march starts from the steady solution
//! of the gap at t = 0, reached by continuation in the texture amplitude, then each step is a
//! Newton–Krylov solve warm-started from the previous one with the squeeze term
//! `(rho h - rho h_prev)/dt`.

use super::area::{AreaContact, AreaProblem, AreaSolution, AreaSolver, AreaSqueeze};
use super::couette::face_mass;
use super::line::CouetteScheme;
use super::transient::{RAMP_MIN_STEP, Spread, StepSummary};
use crate::error::{CimtError, Result};

/// A composite gap perturbation that changes in time.
pub trait MovingGap {
    /// `delta(x_i, y_j, t)` on the grid (row-major, x fastest), m (positive = deeper gap).
    fn gap(&self, x: &[f64], y: &[f64], t: f64) -> Vec<f64>;
}

impl<F: Fn(&[f64], &[f64], f64) -> Vec<f64>> MovingGap for F {
    fn gap(&self, x: &[f64], y: &[f64], t: f64) -> Vec<f64> {
        self(x, y, t)
    }
}

/// One flank's periodic height map moving in +x with the flank's surface speed.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingMap {
    /// Heights, row-major `(ny, nx)`, m (positive = peak: narrows the gap).
    pub heights: Vec<f64>,
    /// Samples in x.
    pub nx: usize,
    /// Samples in y.
    pub ny: usize,
    /// Sample spacing in x, m.
    pub dx: f64,
    /// Sample spacing in y, m.
    pub dy: f64,
    /// Surface speed in +x, m/s.
    pub speed: f64,
}

impl MovingMap {
    /// Checks the map; names the offending field.
    pub fn validate(&self) -> Result<()> {
        if self.nx == 0 || self.ny == 0 || self.heights.len() != self.nx * self.ny {
            return Err(CimtError::invalid(
                "heights",
                self.heights.len(),
                format!("must hold nx*ny = {} values", self.nx * self.ny),
            ));
        }
        if self.heights.iter().any(|v| !v.is_finite()) {
            return Err(CimtError::invalid(
                "heights",
                "non-finite",
                "must be finite",
            ));
        }
        for (f, v) in [("dx", self.dx), ("dy", self.dy)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CimtError::invalid(f, v, "must be finite and > 0 m"));
            }
        }
        if !self.speed.is_finite() {
            return Err(CimtError::invalid("speed", self.speed, "must be finite"));
        }
        Ok(())
    }

    /// Height at (x, y) and time t, periodic, bilinear, m.
    pub fn height(&self, x: f64, y: f64, t: f64) -> f64 {
        let sx = ((x - self.speed * t) / self.dx).rem_euclid(self.nx as f64);
        let sy = (y / self.dy).rem_euclid(self.ny as f64);
        let (i, j) = (
            (sx.floor() as usize) % self.nx,
            (sy.floor() as usize) % self.ny,
        );
        let (fx, fy) = (sx - sx.floor(), sy - sy.floor());
        let (i1, j1) = ((i + 1) % self.nx, (j + 1) % self.ny);
        let at = |a: usize, b: usize| self.heights[b * self.nx + a];
        (1.0 - fy) * ((1.0 - fx) * at(i, j) + fx * at(i1, j))
            + fy * ((1.0 - fx) * at(i, j1) + fx * at(i1, j1))
    }
}

/// The composite gap of both flanks' maps: `delta = -(z_1 + z_2)`.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingMaps(pub Vec<MovingMap>);

impl MovingGap for MovingMaps {
    fn gap(&self, x: &[f64], y: &[f64], t: f64) -> Vec<f64> {
        let mut out = Vec::with_capacity(x.len() * y.len());
        for &yj in y {
            for &xi in x {
                out.push(-self.0.iter().map(|m| m.height(xi, yj, t)).sum::<f64>());
            }
        }
        out
    }
}

/// Time step and length of a window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AreaWindow {
    /// Time step, s (> 0).
    pub dt: f64,
    /// Steps in the window (the statistics), >= 1.
    pub steps: usize,
    /// Steps marched before the window (excluded from the statistics).
    pub warmup_steps: usize,
}

/// The result of a window.
#[derive(Debug, Clone)]
pub struct AreaWindowResult {
    /// Steady start (gap at t = 0).
    pub initial: AreaSolution,
    /// Continuation steps of the texture amplitude to reach the start.
    pub ramp_steps: usize,
    /// The last step's solution.
    pub last: AreaSolution,
    /// Per-step summaries of the window (warm-up excluded); per contact (point) or per unit
    /// length (strip).
    pub steps: Vec<StepSummary>,
    /// Spread of the central film, m.
    pub h_central: Spread,
    /// Spread of the minimum film, m.
    pub h_min: Spread,
    /// Spread of the friction coefficient.
    pub mu: Spread,
    /// Spread of C_m.
    pub c_m: Spread,
    /// Spread of the asperity load ratio.
    pub contact_load_ratio: Spread,
    /// True when every solve converged.
    pub converged_all: bool,
    /// Largest per-step relative mass-balance error ([`area_mass_balance`]).
    pub mass_balance_error: f64,
}

/// Marches `solver` over `window` with the gap `gap` moving in time. `on_step(k, t, sol)` sees
/// every step (warm-up included, `k` from 1) for snapshots and progress.
pub fn solve_area_window(
    solver: &mut AreaSolver,
    contact: &AreaContact,
    gap: &dyn MovingGap,
    window: &AreaWindow,
    mut on_step: impl FnMut(usize, f64, &AreaSolution),
) -> Result<AreaWindowResult> {
    if !(window.dt.is_finite() && window.dt > 0.0) {
        return Err(CimtError::invalid("window.dt", window.dt, "must be > 0 s"));
    }
    if window.steps == 0 {
        return Err(CimtError::invalid("window.steps", 0, "must be >= 1"));
    }
    let (x, y) = (solver.x(), solver.y());
    let problem_at = |t: f64| AreaProblem {
        texture: gap.gap(&x, &y, t),
        ..AreaProblem::smooth(contact.clone())
    };
    let (initial, ramp_steps) = amplitude_ramp(solver, &problem_at(0.0))?;
    let mut converged_all = initial.converged();
    let mut prev = initial.clone();
    let mut steps = Vec::with_capacity(window.steps);
    let mut mass_error = 0.0f64;
    let couette = solver.settings().couette;
    if converged_all {
        for k in 1..=window.warmup_steps + window.steps {
            let t = k as f64 * window.dt;
            let p = AreaProblem {
                squeeze: Some(AreaSqueeze {
                    dt: window.dt,
                    previous_mass_per_area: prev.mass_per_area.clone(),
                }),
                ..problem_at(t)
            };
            let sol = solver.solve(&p, Some(&prev))?;
            on_step(k, t, &sol);
            if !sol.converged() {
                converged_all = false;
                prev = sol;
                break;
            }
            if k > window.warmup_steps {
                let mb = area_mass_balance(contact, couette, &prev, &sol, window.dt);
                if mb.is_finite() {
                    mass_error = mass_error.max(mb);
                }
                steps.push(StepSummary {
                    t,
                    h_central: sol.central_film,
                    h_min: sol.min_film,
                    p_max: sol.peak_pressure,
                    friction: sol.friction_force,
                    mu: sol.friction_coefficient,
                    c_m: sol.damping,
                    f_s: sol.sliding_friction,
                    f_r: sol.rolling_friction,
                    contact_load_ratio: sol.contact_load_ratio,
                    converged: true,
                    mass_balance_error: mb,
                });
            }
            prev = sol;
        }
    }
    let spread = |f: fn(&StepSummary) -> f64| Spread::of(&steps.iter().map(f).collect::<Vec<_>>());
    Ok(AreaWindowResult {
        h_central: spread(|s| s.h_central),
        h_min: spread(|s| s.h_min),
        mu: spread(|s| s.mu),
        c_m: spread(|s| s.c_m),
        contact_load_ratio: spread(|s| s.contact_load_ratio),
        initial,
        ramp_steps,
        last: prev,
        steps,
        converged_all,
        mass_balance_error: mass_error,
    })
}

/// Steady solution of `problem` reached from the smooth one by continuation in the texture
/// amplitude (the line solver's [`super::transient::amplitude_ramp`] on the area grid).
pub fn amplitude_ramp(
    solver: &mut AreaSolver,
    problem: &AreaProblem,
) -> Result<(AreaSolution, usize)> {
    let smooth = AreaProblem {
        texture: Vec::new(),
        ..problem.clone()
    };
    let mut warm = solver.solve(&smooth, None)?;
    if !warm.converged() || problem.texture.iter().all(|&d| d == 0.0) {
        return Ok((warm, 0));
    }
    let direct = solver.solve(problem, Some(&warm))?;
    if direct.converged() {
        return Ok((direct, 1));
    }
    let (mut f, mut step, mut steps) = (0.0f64, 0.25f64, 0);
    while f < 1.0 {
        let next = (f + step).min(1.0);
        let p = AreaProblem {
            texture: problem.texture.iter().map(|d| next * d).collect(),
            ..problem.clone()
        };
        let sol = solver.solve(&p, Some(&warm))?;
        if sol.converged() {
            f = next;
            steps += 1;
            warm = sol;
            step = (1.5 * step).min(0.5);
        } else {
            step *= 0.5;
            if step < RAMP_MIN_STEP {
                return Ok((sol, steps));
            }
        }
    }
    Ok((warm, steps))
}

/// Relative mass-balance error of one implicit-Euler step, recomputed in SI units from the
/// solution fields with the solver's flux discretization: over the box of columns
/// `1..=k` (k the last column before the first cavitated node of any row, so the box is
/// fully pressurized; cavitated = below 1e-9 of the peak pressure; under JFO cavitation the
/// whole interior, `theta rho h` carrying the ruptured film) and all interior rows, the storage `Σ (rho h - rho h_prev)/dt dA` plus
/// the net outflow through the box faces (x faces: Poiseuille + upwind Couette; y faces:
/// Poiseuille side leakage, zero net for a periodic strip) divided by the inflow. NaN when no
/// such box exists.
pub fn area_mass_balance(
    contact: &AreaContact,
    couette: CouetteScheme,
    prev: &AreaSolution,
    cur: &AreaSolution,
    dt: f64,
) -> f64 {
    let (nx, ny) = (cur.x.len(), cur.y.len());
    if nx < 4 || ny < 2 || prev.mass_per_area.len() != nx * ny {
        return f64::NAN;
    }
    let periodic = matches!(contact.geometry, super::area::AreaGeometry::Strip { .. });
    let dx = cur.x[1] - cur.x[0];
    let dy = cur.y[1] - cur.y[0];
    let ue = contact.entrainment_speed();
    let l = &contact.lubricant;
    let p = &cur.pressure;
    let g = &cur.mass_per_area;
    let eps: Vec<f64> = (0..nx * ny)
        .map(|k| {
            let rho = l.density(p[k], contact.temperature);
            rho * cur.film[k].max(0.0).powi(3) / (12.0 * cur.viscosity[k])
        })
        .collect();
    let (j0, j1) = if periodic { (0, ny - 1) } else { (1, ny - 2) };
    // Last column such that every node of columns 1..=k in the box is pressurized. A cavitated
    // node holds P = 0 only to the round-off of the Newton steps (its row is `P = 0`, not
    // Reynolds): "pressurized" is above 1e-9 of the peak pressure.
    let floor = 1e-9 * p.iter().fold(0.0f64, |a, &v| a.max(v));
    let mut k = 0;
    if cur.cavitation == super::area::Cavitation::MassConserving {
        // JFO: every interior node is a Reynolds row (theta carries the ruptured film), so
        // the box is the whole interior.
        k = nx - 2;
    }
    'cols: while k + 2 < nx {
        for j in j0..=j1 {
            if p[j * nx + k + 1] <= floor {
                break 'cols;
            }
        }
        k += 1;
    }
    if k == 0 {
        return f64::NAN;
    }
    let couette_face = |j: usize, i: usize| -> f64 {
        let r = j * nx;
        face_mass(
            couette,
            i.checked_sub(1).map(|u| g[r + u]),
            g[r + i],
            g[r + i + 1],
        )
    };
    // x flux through the face between columns i and i+1 of row j, per unit y.
    let flux_x = |j: usize, i: usize| -> f64 {
        let (a, b) = (j * nx + i, j * nx + i + 1);
        -0.5 * (eps[a] + eps[b]) * (p[b] - p[a]) / dx + ue * couette_face(j, i)
    };
    let flux_y = |j: usize, jn: usize, i: usize| -> f64 {
        let (a, b) = (j * nx + i, jn * nx + i);
        -0.5 * (eps[a] + eps[b]) * (p[b] - p[a]) / dy
    };
    let (mut storage, mut f_in, mut f_out) = (0.0, 0.0, 0.0);
    for j in j0..=j1 {
        for i in 1..=k {
            storage += (g[j * nx + i] - prev.mass_per_area[j * nx + i]) / dt * dx * dy;
        }
        f_in += flux_x(j, 0) * dy;
        f_out += flux_x(j, k) * dy;
    }
    if !periodic {
        for i in 1..=k {
            f_out += flux_y(j1, j1 + 1, i) * dx - flux_y(j0 - 1, j0, i) * dx;
        }
    }
    (storage + f_out - f_in).abs() / f_in.abs()
}
