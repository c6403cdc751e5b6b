//! The problem's mixed thermal EHL strip model (x and y, periodic in y over
//! `[solver] strip_periods` texture periods) as the contact model of the coupled loop: the
//! 2-D counterpart of [`super::LineTehl`], for patterns the line model cannot see (dimples,
//! angled grooves, chevrons), on the [`AreaSolver`].

use std::time::Instant;

use crate::error::{CimtError, Result};
use crate::lubrication::area::{
    AreaContact, AreaProblem, AreaSolution, AreaSolver, AreaSolverSettings,
};
use crate::lubrication::area_thermal::solve_thermal_area;
use crate::lubrication::area_transient::amplitude_ramp;
use crate::lubrication::thermal::{SolidThermal, ThermalSettings};
use crate::lubrication::{CouetteScheme, Lubricant, Rheology};
use crate::problem::Problem;
use crate::texture::TextureSpec;

use super::contact_model::{ContactModel, PositionInput, PositionOutput, SolveFigures};
use super::line_tehl::{
    LineTehlOptions, THERMAL_MAX_ITERATIONS, THERMAL_RELAXATION, THERMAL_TOLERANCE,
};

/// Samples per texture period along x of the flank maps (linear interpolation).
const SAMPLES_PER_PERIOD: f64 = 64.0;

/// Both flanks' textures summed into one map fixed in the flank coordinates: x from
/// `origin` at `spacing`, y periodic over the strip width on the solver's `ny` rows.
#[derive(Debug, Clone)]
struct FlankMap {
    origin: f64,
    spacing: f64,
    nx: usize,
    ny: usize,
    /// Sum of the flank heights, row-major `(ny, nx)`, m.
    heights: Vec<f64>,
}

impl FlankMap {
    fn new(
        problem: &Problem,
        seed: u64,
        half_length: f64,
        spacing: f64,
        width: f64,
        ny: usize,
    ) -> Result<Self> {
        let nx = (2.0 * half_length / spacing).ceil() as usize + 2;
        let dy = width / ny as f64;
        let (p, g) = problem.textured_flanks();
        let mut heights = vec![0.0; nx * ny];
        for (on, sd) in [(p, seed), (g, seed.wrapping_add(1))] {
            if on {
                let surf = problem.texture.spec.generate(nx, ny, spacing, dy, sd)?;
                for (h, z) in heights.iter_mut().zip(&surf.heights) {
                    *h += z;
                }
            }
        }
        Ok(FlankMap {
            origin: -half_length,
            spacing,
            nx,
            ny,
            heights,
        })
    }

    /// Composite texture `delta = -(sum of heights)` on the solver rows at the flank
    /// coordinates `x` (m), row-major `(ny, x.len())`.
    fn composite(&self, x: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(x.len() * self.ny);
        for j in 0..self.ny {
            let row = &self.heights[j * self.nx..(j + 1) * self.nx];
            for &xi in x {
                let t = ((xi - self.origin) / self.spacing).clamp(0.0, (self.nx - 1) as f64);
                let i = (t.floor() as usize).min(self.nx - 2);
                let f = t - i as f64;
                out.push(-(row[i] * (1.0 - f) + row[i + 1] * f));
            }
        }
        out
    }
}

/// The y period of a pattern on the flank, m: the profile wavelength (patterns uniform in y
/// take any width), the groove pitch, or the dimple lattice's row period.
pub fn strip_period(spec: &TextureSpec) -> Option<f64> {
    use crate::texture::Layout;
    use crate::texture::parametric::{dimple_lattice_spacing, ellipse_area};
    let lattice = |area: f64, density: f64, layout: Layout| {
        let a = dimple_lattice_spacing(area, density, layout);
        match layout {
            Layout::Square => a,
            Layout::Hexagonal => a * 3f64.sqrt(),
        }
    };
    match *spec {
        TextureSpec::Dimples {
            diameter,
            density,
            layout,
            ..
        } => Some(lattice(ellipse_area(diameter, diameter), density, layout)),
        TextureSpec::EllipticDimples {
            major,
            minor,
            density,
            layout,
            ..
        } => Some(lattice(ellipse_area(major, minor), density, layout)),
        _ => spec.profile_period(),
    }
}

/// The warm state of one position.
#[derive(Debug, Clone)]
pub struct StripTehlState {
    area: AreaSolution,
    temperature_rise: Vec<f64>,
    /// Hertz half-width of the solve that made this state (its physical grid is kept), m.
    half_width: f64,
}

/// The strip model of a gear problem (see the module docs): `[solver] nx` by `ny` nodes, the
/// strip `strip_periods` y periods wide, the flanks' maps superposed into one stationary
/// composite fixed in the flank coordinates, the flash-temperature coupling unless isothermal.
#[derive(Debug, Clone)]
pub struct StripTehl {
    lubricant: Lubricant,
    solids: [SolidThermal; 2],
    e_reduced: f64,
    temperature: f64,
    settings: AreaSolverSettings,
    options: LineTehlOptions,
    width: f64,
    textured: bool,
    map: Option<FlankMap>,
}

impl StripTehl {
    /// Builds the model of `problem` (a gear problem) with `options` (`nodes` is nx; ny and
    /// the strip width come from `[solver] ny` and `strip_periods`).
    pub fn new(problem: &Problem, options: LineTehlOptions) -> Result<Self> {
        let textured = !options.smooth && problem.texture.spec != TextureSpec::Smooth;
        let ny = problem.solver.ny;
        let settings = AreaSolverSettings {
            nx: options.nodes,
            ny,
            x_start: -problem.solver.domain_inlet,
            x_end: problem.solver.domain_outlet,
            rheology: if options.newtonian {
                Rheology::Newtonian
            } else {
                Rheology::ReeEyring
            },
            couette: if textured {
                CouetteScheme::FirstOrder
            } else {
                CouetteScheme::SecondOrder
            },
            cavitation: problem.solver.cavitation,
            ..AreaSolverSettings::default()
        };
        let period = if textured {
            strip_period(&problem.texture.spec).ok_or_else(|| {
                CimtError::invalid(
                    "texture.pattern",
                    problem.texture.spec.name(),
                    "the strip model needs a pattern with a y period (profiles, grooves, \
                     dimples)",
                )
            })?
        } else {
            // Smooth: any width; a few Hertz-scale cells.
            1e-4
        };
        let width = period * problem.solver.strip_periods.max(1) as f64;
        let e_reduced = problem.reduced_modulus()?;
        let map = if textured {
            let pair = crate::gear::GearPair::new(problem.gear_pair_spec()?)?;
            let op = problem.operating()?;
            let w = 2.0 * op.torque / pair.base_radius[0] / pair.spec.face_width;
            let r_max = (0..=64)
                .map(|k| pair.s_a + (pair.s_e - pair.s_a) * k as f64 / 64.0)
                .map(|s| pair.point(s, op.speed_rpm).reduced_radius)
                .fold(0.0, f64::max);
            let b_max =
                crate::lubrication::film_formulas::hertz_line(w, r_max, e_reduced)?.half_width;
            let half_length = 1.5 * b_max * settings.x_start.abs().max(settings.x_end);
            let dx = (settings.x_end - settings.x_start) / (settings.nx - 1) as f64 * b_max;
            let spacing = match problem.texture.spec.profile_period() {
                Some(l) => l / SAMPLES_PER_PERIOD,
                None => 0.25 * dx,
            };
            Some(FlankMap::new(
                problem,
                options.seed,
                half_length,
                spacing,
                width,
                ny,
            )?)
        } else {
            None
        };
        Ok(StripTehl {
            map,
            lubricant: problem.lubricant.lubricant_model()?,
            solids: problem.solid_thermal(),
            e_reduced,
            temperature: problem.lubricant.temperature,
            settings,
            options,
            width,
            textured,
        })
    }

    /// The solver settings used at every position.
    pub fn settings(&self) -> &AreaSolverSettings {
        &self.settings
    }

    /// Width (y period) of the strip, m.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// True when the flanks are textured in this model.
    pub fn textured(&self) -> bool {
        self.textured
    }

    /// Composite texture `delta` (m, positive = deeper gap) of the flanks' map on the solver
    /// rows at the flank coordinates `x` (m, the solver's node positions), row-major
    /// `(ny, x.len())`; empty when smooth. The same map every position of the coupled loop
    /// samples.
    pub fn composite_texture(&self, x: &[f64]) -> Vec<f64> {
        match &self.map {
            Some(m) => m.composite(x),
            None => Vec::new(),
        }
    }

    /// The flash-temperature coupling settings of every position: the problem's solids,
    /// [`THERMAL_MAX_ITERATIONS`], [`THERMAL_RELAXATION`], [`THERMAL_TOLERANCE`].
    pub fn thermal(&self) -> ThermalSettings {
        ThermalSettings {
            solid1: self.solids[0],
            solid2: self.solids[1],
            max_iterations: THERMAL_MAX_ITERATIONS,
            relaxation: THERMAL_RELAXATION,
            tolerance: THERMAL_TOLERANCE,
            ..ThermalSettings::default()
        }
    }

    fn solve_once(
        &self,
        input: &PositionInput,
        warm: Option<&StripTehlState>,
    ) -> Result<(AreaSolution, Vec<f64>, f64, usize, bool, f64)> {
        let line = crate::lubrication::LineContact {
            load_per_length: input.force / input.face_width,
            radius: input.radius,
            e_reduced: self.e_reduced,
            u1: input.u1,
            u2: input.u2,
            lubricant: self.lubricant,
            temperature: self.temperature,
        };
        line.validate()?;
        let b = line.hertz()?.half_width;
        let contact = AreaContact::strip(&line, self.width);
        let b_grid = warm.map_or(b, |w| w.half_width);
        let settings = AreaSolverSettings {
            x_start: self.settings.x_start * b_grid / b,
            x_end: self.settings.x_end * b_grid / b,
            ..self.settings.clone()
        };
        let mut solver = AreaSolver::new(&contact, &settings)?;
        let texture = self.composite_texture(&solver.x());
        let mut problem = AreaProblem {
            texture,
            ..AreaProblem::smooth(contact)
        };
        let start = match warm {
            Some(w) => {
                if !self.options.isothermal {
                    problem.temperature_rise = w.temperature_rise.clone();
                }
                Some(w.area.clone())
            }
            None if self.textured => {
                let (sol, _) = amplitude_ramp(&mut solver, &problem)?;
                sol.converged().then_some(sol)
            }
            None => None,
        };
        let n = settings.nx * settings.ny;
        if self.options.isothermal {
            let sol = solver.solve(&problem, start.as_ref())?;
            let ok = sol.converged();
            return Ok((sol, vec![0.0; n], 0.0, 0, ok, b_grid));
        }
        let t = solve_thermal_area(&mut solver, &problem, &self.thermal(), start.as_ref())?;
        let flash = t
            .surface_temperature_rise
            .iter()
            .cloned()
            .fold(0.0, f64::max);
        Ok((
            t.area,
            t.film_temperature_rise,
            flash,
            t.iterations,
            t.converged,
            b_grid,
        ))
    }
}

impl ContactModel for StripTehl {
    type State = StripTehlState;

    fn solve(
        &self,
        input: &PositionInput,
        warm: Option<&StripTehlState>,
    ) -> Result<(PositionOutput, Option<StripTehlState>)> {
        let started = Instant::now();
        let mut attempt = self.solve_once(input, warm)?;
        if !attempt.4 && warm.is_some() {
            let cold = self.solve_once(input, None)?;
            if cold.4 {
                attempt = cold;
            }
        }
        let (sol, rise, flash, thermal_iterations, converged, half_width) = attempt;
        let out = PositionOutput::of_solve(
            input,
            &SolveFigures {
                friction: sol.friction_force,
                mu: sol.friction_coefficient,
                c_m: sol.damping,
                f_s: sol.sliding_friction,
                f_r: sol.rolling_friction,
                h_central: sol.central_film,
                h_min: sol.min_film,
                p_max: sol.peak_pressure,
                contact_load_ratio: sol.contact_load_ratio,
                iterations: sol.iterations,
                status: sol.status,
                residual: sol.residual,
            },
            converged,
            self.options.isothermal,
            flash,
            self.temperature,
            thermal_iterations,
            started.elapsed().as_secs_f64(),
        );
        let state = converged.then_some(StripTehlState {
            area: sol,
            temperature_rise: rise,
            half_width,
        });
        Ok((out, state))
    }

    fn bulk_temperature(&self) -> f64 {
        self.temperature
    }
}
