//! The problem's mixed thermal EHL strip model (x and y, periodic in y over
//! `[solver] strip_periods` texture periods) as the contact model of the coupled loop: the
//! 2-D counterpart of [`super::LineTehl`], for patterns the line model cannot see (dimples,
//! angled grooves, chevrons), on the [`AreaSolver`].

use std::time::Instant;

use crate::error::{CimtError, Result};
use crate::lubrication::area::{
    AreaContact, AreaProblem, AreaSolution, AreaSolver, AreaSolverSettings, Cavitation,
};
use crate::lubrication::area_thermal::{solve_thermal_area, solve_thermal_area_cold};
use crate::lubrication::area_transient::amplitude_ramp;
use crate::lubrication::thermal::{SolidThermal, ThermalSettings};
use crate::lubrication::{CouetteScheme, Lubricant};
use crate::problem::Problem;
use crate::texture::TextureSpec;

use super::contact_model::{ContactModel, PositionInput, PositionOutput};
use super::flank_grid::{FlankGrid, FlankSurface, flank_spacing, sample_clamped};
use super::line_tehl::LineTehlOptions;
use super::tehl::{TehlSolve, TehlState, thermal_settings};

/// Relative tolerance of the strip model's thermal coupling on its finest grid (fraction of
/// the largest implied rise; the coarser grids of its cold start keep the absolute 0.05 K,
/// [`crate::lubrication::area_thermal::solve_thermal_area_cold`]). The mid-film rises inside
/// resolved dimples reach 200-230 K, where the absolute 0.05 K is 2e-4 of the rise, far below
/// the strip's own discretisation error: on the dimpled strip at B (256 x 32) the error
/// estimate of mu is 0.66 %, and 0.2 % of the largest rise (0.46 K) moves mu and C_m by
/// 2.4e-5 relative (0.4 % of that estimate) while ending the fine-grid coupling after 9
/// iterations instead of 12 (Newton iterations 47 -> 40, Krylov products 926 -> 801).
pub const STRIP_THERMAL_RELATIVE_TOLERANCE: f64 = 2e-3;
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
    /// The grid the flanks were drawn on.
    grid: FlankGrid,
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
        let grid = FlankGrid {
            nx: (2.0 * half_length / spacing).ceil() as usize + 2,
            ny,
            dx: spacing,
            dy: width / ny as f64,
            seed,
        };
        Ok(FlankMap {
            origin: -half_length,
            spacing,
            nx: grid.nx,
            ny,
            heights: grid.summed_heights(problem)?,
            grid,
        })
    }

    /// Composite texture `delta = -(sum of heights)` on the solver rows at the flank
    /// coordinates `x` (m), row-major `(ny, x.len())`.
    fn composite(&self, x: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(x.len() * self.ny);
        for j in 0..self.ny {
            let row = &self.heights[j * self.nx..(j + 1) * self.nx];
            out.extend(
                x.iter()
                    .map(|&xi| -sample_clamped(row, self.origin, self.spacing, xi)),
            );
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

/// True when the strip model takes the pattern called `name` (its `pattern = "..."`): the
/// patterns with a y period ([`strip_period`]), that is the profiles, the grooves and the
/// dimple lattices. Chevrons, the fractal patterns, the Sierpinski carpet and the single
/// Mourier dimple have none, so only the line model (their profile along the contact centre
/// line) takes them.
pub fn strip_takes_pattern(name: &str) -> bool {
    matches!(
        name,
        "smooth" | "random" | "sine" | "semi-ellipse" | "grooves" | "dimples" | "elliptic-dimples"
    )
}

/// The area solver settings of a gear strip with `options`: `options.nodes` by the strip's
/// rows ([`Problem::strip_grid`]: `[solver] ny`, else the texture rule), the `[solver]`
/// domain, the cavitation model (`SolverSection::cavitation_for`), the rheology, the Couette
/// scheme of a `textured` contact or a smooth one (`area_couette_scheme`), the Newton limit
/// and tolerance (the solver's defaults when not given).
pub fn strip_solver_settings(
    problem: &Problem,
    options: &LineTehlOptions,
    textured: bool,
) -> AreaSolverSettings {
    let defaults = AreaSolverSettings::default();
    let cavitation = problem
        .solver
        .cavitation_for(&problem.texture.spec, textured);
    AreaSolverSettings {
        nx: options.nodes,
        ny: problem.strip_grid(textured).ny,
        max_iterations: options.max_iterations.unwrap_or(defaults.max_iterations),
        tolerance: options.pressure_tolerance.unwrap_or(defaults.tolerance),
        x_start: -problem.solver.domain_inlet,
        x_end: problem.solver.domain_outlet,
        rheology: options.rheology(),
        couette: area_couette_scheme(
            textured,
            cavitation,
            problem.nodes_per_feature(options.nodes),
        ),
        cavitation,
        ..defaults
    }
}

/// The Couette scheme of an area contact: second order when smooth; when textured, the
/// limited scheme under mass-conserving cavitation (second order, and monotone at the
/// texture's walls, where JFO's film fraction ruptures and reforms: validated on Mourier's
/// dimples, `docs/mourier-2006.md`), else the line model's rule for `nodes_per_feature`
/// ([`CouetteScheme::for_texture`]), so that a strip of a profile texture stays the line
/// model.
pub fn area_couette_scheme(
    textured: bool,
    cavitation: Cavitation,
    nodes_per_feature: Option<f64>,
) -> CouetteScheme {
    match (textured, cavitation) {
        (true, Cavitation::MassConserving) => CouetteScheme::Limited,
        _ => CouetteScheme::for_texture(textured, nodes_per_feature),
    }
}

/// The warm state of one position of the strip model.
pub type StripTehlState = TehlState<AreaSolution>;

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
    /// The textured flanks as this model scores them (empty when smooth): each flank's map
    /// on the flank grid (the strip's rows across the face), with its seed; `problem` is the
    /// problem this model was built from.
    pub fn flank_surfaces(&self, problem: &Problem) -> Result<Vec<FlankSurface>> {
        match &self.map {
            Some(m) => m.grid.surfaces(problem),
            None => Ok(Vec::new()),
        }
    }

    /// Builds the model of `problem` (a gear problem) with `options` (`nodes` is nx; ny
    /// comes from [`Problem::strip_grid`], the strip width from `strip_periods`).
    pub fn new(problem: &Problem, options: LineTehlOptions) -> Result<Self> {
        let textured = !options.smooth && problem.texture.spec != TextureSpec::Smooth;
        let ny = problem.strip_grid(textured).ny;
        let settings = strip_solver_settings(problem, &options, textured);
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
            let spacing = flank_spacing(
                &problem.texture.spec,
                dx,
                (settings.x_end - settings.x_start) * b_max,
            );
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

    /// The flash-temperature coupling settings of every position: [`thermal_settings`] with
    /// the relative tolerance [`STRIP_THERMAL_RELATIVE_TOLERANCE`] on the finest grid.
    pub fn thermal(&self) -> ThermalSettings {
        ThermalSettings {
            relative_tolerance: STRIP_THERMAL_RELATIVE_TOLERANCE,
            ..thermal_settings(self.solids)
        }
    }

    /// The options the model was built with.
    pub fn options(&self) -> &LineTehlOptions {
        &self.options
    }

    /// Solves the position `input`, warm-started from `warm` (the previous pass at the same
    /// position) when given, and retried cold when a warm start fails.
    pub fn solve_position(
        &self,
        input: &PositionInput,
        warm: Option<&StripTehlState>,
    ) -> Result<TehlSolve<AreaSolution>> {
        TehlSolve::with_cold_retry(warm, |w| self.solve_once(input, w))
    }

    fn solve_once(
        &self,
        input: &PositionInput,
        warm: Option<&StripTehlState>,
    ) -> Result<TehlSolve<AreaSolution>> {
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
        let thermal = !self.options.isothermal;
        if thermal && warm.is_none() {
            let (t, ramp_steps) = solve_thermal_area_cold(&mut solver, &problem, &self.thermal())?;
            return Ok(TehlSolve::thermal(t, ramp_steps, b_grid, false));
        }
        let mut ramp_steps = None;
        let start = match warm {
            Some(w) => {
                if thermal {
                    problem.temperature_rise = w.temperature_rise.clone();
                }
                Some(w.solution.clone())
            }
            None if self.textured => {
                let (sol, steps) = amplitude_ramp(&mut solver, &problem)?;
                ramp_steps = Some(steps);
                sol.converged().then_some(sol)
            }
            None => None,
        };
        let n = settings.nx * settings.ny;
        if self.options.isothermal {
            let sol = solver.solve(&problem, start.as_ref())?;
            let converged = sol.converged();
            return Ok(TehlSolve::isothermal(
                sol,
                converged,
                n,
                ramp_steps,
                b_grid,
                warm.is_some(),
            ));
        }
        let t = solve_thermal_area(&mut solver, &problem, &self.thermal(), start.as_ref())?;
        Ok(TehlSolve::thermal(t, ramp_steps, b_grid, warm.is_some()))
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
        let solve = self.solve_position(input, warm)?;
        let mut out = solve.output(
            input,
            self.options.isothermal,
            self.temperature,
            started.elapsed().as_secs_f64(),
        );
        out.grid_spacing = (self.settings.x_end - self.settings.x_start)
            / (self.settings.nx - 1) as f64
            * solve.half_width;
        Ok((out, solve.state()))
    }

    fn bulk_temperature(&self) -> f64 {
        self.temperature
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::{DimpleProfile, Layout};

    /// The name test the optimizer's plan uses agrees with the strip model's own check (a y
    /// period) for one specification of every pattern.
    #[test]
    fn strip_takes_exactly_the_patterns_with_a_y_period() {
        let (rq, l, d) = (1e-6, 40e-6, 2e-6);
        let specs = [
            TextureSpec::Smooth,
            TextureSpec::Random { rq, wavelength: l },
            TextureSpec::Sine { rq, wavelength: l },
            TextureSpec::SemiEllipse { rq, wavelength: l },
            TextureSpec::Dimples {
                diameter: l,
                depth: d,
                density: 0.2,
                layout: Layout::Square,
                profile: DimpleProfile::Spherical,
                rq: None,
            },
            TextureSpec::EllipticDimples {
                major: 2.0 * l,
                minor: l,
                angle_deg: 10.0,
                depth: d,
                density: 0.2,
                layout: Layout::Hexagonal,
                profile: DimpleProfile::Flat,
                rq: None,
            },
            TextureSpec::Grooves {
                width: l,
                depth: d,
                pitch: 4.0 * l,
                angle_deg: 30.0,
                rq: None,
            },
            TextureSpec::Chevrons {
                width: l,
                depth: d,
                pitch: 4.0 * l,
                angle_deg: 30.0,
                rq: None,
            },
            TextureSpec::FractalWm {
                rq,
                fractal_dimension: 2.4,
                gamma: None,
                ridges: None,
                wavelength: Some(l),
            },
            TextureSpec::SelfAffine {
                rq,
                hurst: 0.8,
                rolloff_wavelength: None,
                long_cutoff: None,
                short_cutoff: Some(l),
            },
            TextureSpec::Sierpinski {
                level: 3,
                depth: d,
                rq: None,
            },
            TextureSpec::MourierDimple {
                radius: l,
                depth: d,
                center_x: 0.0,
                center_y: 0.0,
                truncate: false,
            },
        ];
        let mut taken = 0;
        for spec in &specs {
            let has_period = *spec == TextureSpec::Smooth || strip_period(spec).is_some();
            assert_eq!(
                strip_takes_pattern(spec.name()),
                has_period,
                "{}",
                spec.name()
            );
            taken += usize::from(has_period);
        }
        assert_eq!(
            taken, 7,
            "smooth, three profiles, grooves and two dimple lattices"
        );
    }
}
