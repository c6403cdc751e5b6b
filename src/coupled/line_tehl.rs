//! The problem's mixed thermal EHL line contact as the contact model of the coupled loop.

use std::time::Instant;

use crate::error::Result;
use crate::lubrication::line::{self, LineContact, LineProblem, LineSolution, LineSolverSettings};
use crate::lubrication::thermal::{
    SolidThermal, ThermalSettings, solve_thermal_line_cold, solve_thermal_line_with,
};
use crate::lubrication::transient::amplitude_ramp;
use crate::lubrication::{CouetteScheme, FftLineDeformation, Lubricant, Rheology};
use crate::problem::Problem;
use crate::texture::{MapGrid, TextureSpec};

use super::contact_model::{
    ContactModel, PositionInput, PositionOutput, PositionSeed, WindowFigures,
};
use super::flank_grid::{FlankGrid, FlankSurface, flank_spacing, sample_clamped};
use super::moving::{
    FlankFrame, MAX_WINDOW_DOUBLINGS, WINDOW_MEAN_TOLERANCE, beat_period, duration, flank_windows,
    warmup, window_settings,
};
use super::tehl::{TehlSolve, TehlState, ThermalOutcome, ThermalParts, thermal_settings};
use crate::lubrication::line::SolveStatus;
use crate::lubrication::thermal_window::{ThermalWindowSolution, solve_thermal_window};
use crate::lubrication::transient::{
    CoarseWarmup, MovingTexture, WindowResult, WindowSettings, WindowStart, solve_window_from,
};
use crate::problem::TextureMotion;

/// Switches of the line TEHL model (the `cimt ehl` switches).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineTehlOptions {
    /// Grid nodes along x (default: `[solver] nx`).
    pub nodes: usize,
    /// Textures off.
    pub smooth: bool,
    /// Thermal coupling off.
    pub isothermal: bool,
    /// Newtonian film (no Ree–Eyring thinning).
    pub newtonian: bool,
    /// Seed of random textures (pinion; the gear flank uses seed + 1).
    pub seed: u64,
    /// Newton iteration limit per grid level of each EHL solve (None: the solver's default,
    /// 80 for the line model, 60 for the strip model; `[solver] ehl_max_iterations`).
    pub max_iterations: Option<usize>,
    /// Newton tolerance on the dimensionless pressure update p / p_H (None: the solver's
    /// default, 1e-9 line, 1e-8 strip; `[solver] pressure_tolerance`).
    pub pressure_tolerance: Option<f64>,
}

impl LineTehlOptions {
    /// The film rheology of these options: Newtonian or Ree–Eyring.
    pub fn rheology(&self) -> Rheology {
        if self.newtonian {
            Rheology::Newtonian
        } else {
            Rheology::ReeEyring
        }
    }

    /// The problem's settings: `[solver] nx`, `[solver] isothermal`, `[solver] newtonian`,
    /// textures on, seed 1 (the `cimt ehl` default).
    pub fn of(problem: &Problem) -> Self {
        LineTehlOptions {
            nodes: problem.solver_nodes(problem.solver.model, true),
            smooth: false,
            isothermal: problem.solver.isothermal,
            newtonian: problem.solver.newtonian,
            seed: 1,
            max_iterations: problem.solver.ehl_max_iterations,
            pressure_tolerance: problem.solver.pressure_tolerance,
        }
    }
}

/// The flanks' texture as a fixed function of the flank coordinate: the sum of the textured
/// flanks' height profiles (pinion `seed`, gear `seed + 1`) on a fine grid anchored at the
/// contact centre, sampled at each solve's nodes by linear interpolation. The texture under
/// the contact centre is then the same whatever the load (and so the Hertz width and grid
/// spacing) of a solve: the contact outputs are smooth functions of the load, which the
/// coupling iteration needs.
#[derive(Debug, Clone)]
struct FlankProfile {
    /// Flank coordinate of sample 0, m.
    origin: f64,
    /// Sample spacing, m.
    spacing: f64,
    /// Sum of the flank heights, m.
    heights: Vec<f64>,
    /// The grid the flanks were drawn on.
    grid: FlankGrid,
}

impl FlankProfile {
    fn new(problem: &Problem, seed: u64, half_length: f64, spacing: f64) -> Result<Self> {
        let grid = FlankGrid {
            nx: (2.0 * half_length / spacing).ceil() as usize + 2,
            ny: 1,
            dx: spacing,
            dy: spacing,
            seed,
        };
        Ok(FlankProfile {
            origin: -half_length,
            spacing,
            heights: grid.summed_heights(problem)?,
            grid,
        })
    }

    /// Composite texture `delta = -(sum of heights)` at the flank coordinates `x` (m);
    /// constant beyond the ends of the profile.
    fn composite(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .map(|&xi| -sample_clamped(&self.heights, self.origin, self.spacing, xi))
            .collect()
    }
}

/// The warm state of one position of the line model.
pub type LineTehlState = TehlState<LineSolution>;

/// The line model (x only; the texture is a profile across the face width, each flank's
/// profile generated on the solver grid and superposed into one stationary composite) of a
/// gear problem, with the flash-temperature coupling of [`solve_thermal_line_with`] unless
/// isothermal. A textured position is started by continuation in the texture amplitude from
/// the smooth solution; later iterations start from the previous fields and temperature.
#[derive(Debug, Clone)]
pub struct LineTehl {
    lubricant: Lubricant,
    solids: [SolidThermal; 2],
    e_reduced: f64,
    temperature: f64,
    settings: LineSolverSettings,
    options: LineTehlOptions,
    textured: bool,
    profile: Option<FlankProfile>,
    motion: TextureMotion,
    /// The problem, kept to generate each flank's moving texture per position.
    problem: Box<Problem>,
}

/// The line solver settings of a gear contact with `options`: `[solver]` domain, the
/// rheology, the Couette scheme of a `textured` contact or a smooth one
/// ([`CouetteScheme::for_texture`] with the grid's nodes per feature on the path's widest
/// static contact, [`Problem::nodes_per_feature`]), the Newton limit and tolerance (the
/// solver's defaults when not given).
pub fn line_solver_settings(
    problem: &Problem,
    options: &LineTehlOptions,
    textured: bool,
) -> LineSolverSettings {
    let defaults = LineSolverSettings::default();
    LineSolverSettings {
        nodes: options.nodes,
        max_iterations: options.max_iterations.unwrap_or(defaults.max_iterations),
        tolerance: options.pressure_tolerance.unwrap_or(defaults.tolerance),
        x_start: -problem.solver.domain_inlet,
        x_end: problem.solver.domain_outlet,
        rheology: options.rheology(),
        couette: CouetteScheme::for_texture(textured, problem.nodes_per_feature(options.nodes)),
        ..defaults
    }
}

impl LineTehl {
    /// Builds the model of `problem` (a gear problem) with `options`.
    pub fn new(problem: &Problem, options: LineTehlOptions) -> Result<Self> {
        let textured = !options.smooth && problem.texture.spec != TextureSpec::Smooth;
        let settings = line_solver_settings(problem, &options, textured);
        settings.validate()?;
        let e_reduced = problem.reduced_modulus()?;
        let profile = if textured {
            // The widest contact of the path: twice the static tooth load on one pair at the
            // largest reduced radius.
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
            let spacing = flank_spacing(
                &problem.texture.spec,
                settings.dx() * b_max,
                (settings.x_end - settings.x_start) * b_max,
            );
            Some(FlankProfile::new(
                problem,
                options.seed,
                half_length,
                spacing,
            )?)
        } else {
            None
        };
        Ok(LineTehl {
            profile,
            lubricant: problem.lubricant.lubricant_model()?,
            solids: problem.solid_thermal(),
            e_reduced,
            temperature: problem.lubricant.temperature,
            settings,
            options,
            textured,
            motion: TextureMotion::Stationary,
            problem: Box::new(problem.clone()),
        })
    }

    /// The model with the flanks' textures moving as `motion` says (default stationary).
    pub fn with_motion(mut self, motion: TextureMotion) -> Self {
        self.motion = motion;
        self
    }

    /// The textured flanks as this model scores them (empty when smooth): each flank's
    /// profile on the flank grid, with its seed.
    pub fn flank_surfaces(&self) -> Result<Vec<FlankSurface>> {
        match &self.profile {
            Some(p) => p.grid.surfaces(&self.problem),
            None => Ok(Vec::new()),
        }
    }

    /// How the flanks' textures move in this model.
    pub fn motion(&self) -> TextureMotion {
        self.motion
    }

    /// The solver settings used at every position.
    pub fn settings(&self) -> &LineSolverSettings {
        &self.settings
    }

    /// True when the flanks are textured in this model.
    pub fn textured(&self) -> bool {
        self.textured
    }

    /// The options the model was built with.
    pub fn options(&self) -> &LineTehlOptions {
        &self.options
    }

    /// The flash-temperature coupling settings of every position ([`thermal_settings`]).
    pub fn thermal(&self) -> ThermalSettings {
        thermal_settings(self.solids)
    }

    /// The composite texture `delta` (m) at the flank coordinates `x` (m); empty when smooth.
    pub fn composite_texture(&self, x: &[f64]) -> Vec<f64> {
        match &self.profile {
            Some(f) => f.composite(x),
            None => Vec::new(),
        }
    }

    /// Solves the position `input`, warm-started from `warm` (the previous pass at the same
    /// position) when given, and retried cold when a warm start fails.
    pub fn solve_position(
        &self,
        input: &PositionInput,
        warm: Option<&LineTehlState>,
    ) -> Result<TehlSolve<LineSolution>> {
        TehlSolve::with_cold_retry(warm, |w| self.solve_once(input, w, None))
    }

    /// Solves the position `input` without a warm state of its own, a thermal position
    /// starting from `seed` (a coarser grid's converged solve of the same position, resampled
    /// linearly onto this position's grid): its thermal coupling from the seed's rise instead
    /// of zero, its steady solve (a moving position's steady start) from the seed's pressure
    /// instead of the cold start's continuation. Retried cold when that does not converge.
    /// Isothermal positions ignore the seed.
    pub fn solve_position_seeded(
        &self,
        input: &PositionInput,
        seed: &PositionSeed,
    ) -> Result<TehlSolve<LineSolution>> {
        if !self.takes_seeds() {
            return self.solve_position(input, None);
        }
        let attempt = self.solve_once(input, None, Some(seed))?;
        if !attempt.converged {
            let cold = self.solve_once(input, None, None)?;
            if cold.converged {
                return Ok(cold);
            }
        }
        Ok(attempt)
    }

    /// The coupled loop's output of `solve` at `input` (solved since `started`) and the state
    /// it leaves.
    fn position_output(
        &self,
        input: &PositionInput,
        solve: TehlSolve<LineSolution>,
        started: Instant,
    ) -> (PositionOutput, Option<LineTehlState>) {
        let mut out = solve.output(
            input,
            self.options.isothermal,
            self.temperature,
            started.elapsed().as_secs_f64(),
        );
        out.grid_spacing = self.settings.dx() * solve.half_width;
        (out, solve.state())
    }

    /// True when this model's positions are thermal, the ones a [`PositionSeed`] starts.
    fn takes_seeds(&self) -> bool {
        !self.options.isothermal
    }

    fn solve_once(
        &self,
        input: &PositionInput,
        warm: Option<&LineTehlState>,
        seed: Option<&PositionSeed>,
    ) -> Result<TehlSolve<LineSolution>> {
        let contact = LineContact {
            load_per_length: input.force / input.face_width,
            radius: input.radius,
            e_reduced: self.e_reduced,
            u1: input.u1,
            u2: input.u2,
            lubricant: self.lubricant,
            temperature: self.temperature,
        };
        contact.validate()?;
        let hertz = contact.hertz()?;
        let n = self.settings.nodes;
        let b = hertz.half_width;
        // The physical grid of the warm state (or of this load's Hertz width): the domain in
        // Hertz units is scaled so that the nodes sit at the same flank coordinates.
        let b_grid = warm.map_or(b, |w| w.half_width);
        let settings = LineSolverSettings {
            x_start: self.settings.x_start * b_grid / b,
            x_end: self.settings.x_end * b_grid / b,
            ..self.settings.clone()
        };
        let x: Vec<f64> = (0..n)
            .map(|i| (settings.x_start + i as f64 * settings.dx()) * b)
            .collect();
        // A seed (only without a warm state): the rise and steady solution it starts from.
        let seed = seed.filter(|_| warm.is_none());
        let seed_rise = seed.map(|sd| sd.rise_at(&x));
        let seed_start = seed.and_then(|sd| sd.line_start_on(&x));
        if self.textured && self.motion == TextureMotion::Moving {
            return self.solve_moving(
                &contact,
                &window_settings(&settings),
                b_grid,
                warm,
                seed_rise.as_deref().zip(seed_start.as_ref()),
            );
        }
        let texture = self.composite_texture(&x);
        let mut lp = LineProblem {
            texture,
            ..LineProblem::smooth(contact.clone())
        };
        let mut def = FftLineDeformation::hertzian(n, settings.dx())?;
        let thermal = !self.options.isothermal;
        if let (true, Some(rise), Some(start)) = (thermal, seed_rise, seed_start.as_ref()) {
            lp.temperature_rise = rise;
            let t =
                solve_thermal_line_with(&lp, &settings, &self.thermal(), &mut def, Some(start))?;
            return Ok(TehlSolve::thermal(t, None, b_grid, false));
        }
        if thermal && warm.is_none() {
            let (t, ramp_steps) =
                solve_thermal_line_cold(&lp, &settings, &self.thermal(), &mut def)?;
            return Ok(TehlSolve::thermal(t, ramp_steps, b_grid, false));
        }
        let mut ramp_steps = None;
        let start = match warm {
            Some(w) => {
                if thermal {
                    lp.temperature_rise = w.temperature_rise.clone();
                }
                Some(w.solution.clone())
            }
            None if self.textured => {
                let (sol, steps) = amplitude_ramp(&lp, &settings, &mut def)?;
                ramp_steps = Some(steps);
                sol.converged().then_some(sol)
            }
            None => None,
        };
        if self.options.isothermal {
            let sol = line::solve(&lp, &settings, &mut def, start.as_ref())?;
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
        let t = solve_thermal_line_with(&lp, &settings, &self.thermal(), &mut def, start.as_ref())?;
        Ok(TehlSolve::thermal(t, ramp_steps, b_grid, warm.is_some()))
    }
}

/// Re-warm-up of a moving position's later thermal windows, as a fraction of the warm-up:
/// a thermal window whose rise is near the first window's resumes from that window's march
/// state this far before the window ([`WindowSettings::rewarm`],
/// [`crate::lubrication::thermal_window::resume_rise_limit`]) instead of marching the whole
/// warm-up from the steady start (docs/model.md §13; the moving paper case on 256 nodes:
/// 102.8 s instead of 116.3 s on 2 cores, its means within 4e-7).
pub const THERMAL_REWARM: f64 = 0.5;

impl LineTehl {
    /// A position with moving textures: each textured flank's texture moves with its own
    /// surface speed over a warm-up of one domain transit at the slower speed and a window of
    /// one texture period passing the contact, doubled until the means settle to 0.5 %
    /// ([`crate::coupled::moving`]); thermal unless isothermal, from the window-mean heat
    /// ([`solve_thermal_window`]). The position's solution carries the steady start's fields
    /// (the next pass's warm start) and the window's statistics as its figures
    /// ([`window_solution`]).
    fn solve_moving(
        &self,
        contact: &LineContact,
        settings: &LineSolverSettings,
        b_grid: f64,
        warm: Option<&LineTehlState>,
        seed: Option<(&[f64], &LineSolution)>,
    ) -> Result<TehlSolve<LineSolution>> {
        let b = contact.hertz()?.half_width;
        let n = settings.nodes;
        let ue = contact.entrainment_speed();
        let domain = (settings.x_start * b, settings.x_end * b);
        let dx = settings.dx() * b;
        let u = [contact.u1, contact.u2];
        let d = duration(&self.problem, true, u, ue, domain.1 - domain.0);
        let warmup = warmup(u, ue, domain.1 - domain.0);
        let nominal = warmup + d * (1 << MAX_WINDOW_DOUBLINGS) as f64;
        let longest = nominal + 2.0 * dx / ue;
        let textures = self.moving_textures(u, domain, dx, (longest, nominal))?;
        let beat = beat_period(&self.problem, u);
        let window = WindowSettings {
            duration: Some(d),
            warmup,
            doubling_tolerance: Some(WINDOW_MEAN_TOLERANCE),
            max_doublings: MAX_WINDOW_DOUBLINGS,
            rewarm: Some(THERMAL_REWARM * warmup),
            ..WindowSettings::default()
        };
        let mut def = FftLineDeformation::hertzian(n, settings.dx())?;
        let warm_solution = warm.map(|w| &w.solution).or(seed.map(|sd| sd.1));
        if self.options.isothermal {
            // The window of `cimt ehl --transient` (its warm-up mostly on coarser grids); the
            // thermal windows below keep theirs on the position's grid (model §13).
            let window = WindowSettings {
                coarse_warmup: CoarseWarmup::isothermal_window(
                    warmup,
                    crate::problem::shortest_feature(&self.problem.texture.spec),
                ),
                ..window
            };
            let w = solve_window_from(
                contact,
                settings,
                &textures,
                &window,
                &mut def,
                WindowStart {
                    temperature_rise: &[],
                    warm: warm_solution,
                    resume: None,
                    progress: None,
                },
                |_| {},
            )?;
            let converged = w.converged_all;
            return Ok(TehlSolve {
                failure_note: window_failure(&w, None),
                window: Some(window_figures(&w, beat)),
                ..TehlSolve::isothermal(
                    window_solution(&w),
                    converged,
                    n,
                    Some(w.ramp_steps),
                    b_grid,
                    warm.is_some(),
                )
            });
        }
        // The warm state's rise, else the seed's (a coarser grid's converged rise), else zero.
        let initial_rise =
            warm.map_or(seed.map_or(&[][..], |sd| sd.0), |w| &w.temperature_rise[..]);
        let t = solve_thermal_window(
            contact,
            settings,
            &self.thermal(),
            &textures,
            &window,
            &mut def,
            initial_rise,
            warm_solution,
        )?;
        let ramp = t.window.ramp_steps;
        let note = window_failure(&t.window, Some((t.converged, t.iterations, t.last_change)));
        let figures = window_figures(&t.window, beat);
        Ok(TehlSolve {
            failure_note: note,
            window: Some(figures),
            ..TehlSolve::thermal(t, Some(ramp), b_grid, warm.is_some())
        })
    }
}

/// The spread of the window `w` per unit face width ([`WindowFigures`]), with the beat
/// period `beat` (s) of the two textured flanks when both are.
pub(crate) fn window_figures(w: &WindowResult, beat: Option<f64>) -> WindowFigures {
    WindowFigures {
        steps: w.steps.len(),
        mean_change: w.mean_change,
        beats: beat.map_or(f64::NAN, |b| w.duration / b),
        mu_min: w.mu.min,
        mu_max: w.mu.max,
        mu_std: w.mu.std,
        c_m_std: w.c_m.std,
        dt: w.dt,
    }
}

/// What failed in a moving window `w`, or None when nothing did: the steady start (no time
/// steps), some of its time steps, or (with `thermal = Some((converged, iterations, last
/// change K))`, the thermal coupling's outcome over windows of the window-mean heat) the
/// thermal coupling.
fn window_failure(w: &WindowResult, thermal: Option<(bool, usize, f64)>) -> Option<String> {
    let steps = w.effort.steps;
    let window = if w.converged_all {
        None
    } else if steps == 0 {
        Some("moving window: the steady start did not converge, no time steps".to_string())
    } else {
        Some(format!(
            "moving window: {} of {steps} time steps (warm-up included) did not converge",
            w.failed_steps
        ))
    };
    match (window, thermal) {
        (None, Some((false, iterations, change))) => Some(format!(
            "thermal coupling not converged after {iterations} windows (last change {change:.2e} K)"
        )),
        (Some(note), Some((_, iterations, change))) => Some(format!(
            "{note} (in the last of {iterations} thermal windows; last change {change:.2e} K)"
        )),
        (note, _) => note,
    }
}

impl LineTehl {
    /// The moving textures of a periodic stochastic pattern (`random`, `self-affine`: drawn by
    /// FFT, periodic over their flank grid) at the surface speeds `u` (m/s): each flank's
    /// surface of the flank grid the design is scored and exported with
    /// ([`LineTehl::flank_surfaces`]), Fourier-shifted so that sample `j` sits at the flank
    /// coordinate `j` times the grid's spacing. At t = 0 their composite is the stationary
    /// one ([`LineTehl::composite_texture`]), so a moving run scores the realization that is
    /// exported. None for the other patterns (functions of the coordinate, `fractal-wm`
    /// included: it is not periodic over its grid), which [`LineTehl::moving_textures`]
    /// draws with [`flank_windows`].
    pub(crate) fn scored_moving_textures(&self, u: [f64; 2]) -> Result<Option<Vec<MovingTexture>>> {
        let profile = match &self.profile {
            Some(p)
                if matches!(
                    self.problem.texture.spec,
                    TextureSpec::Random { .. } | TextureSpec::SelfAffine { .. }
                ) =>
            {
                p
            }
            _ => return Ok(None),
        };
        let s = profile.spacing;
        // Sample j of the moving profile sits at flank coordinate j s, that is at the
        // fractional index j + shift of the flank grid (whose sample 0 is at `origin`).
        let shift = -profile.origin / s;
        let mut out = Vec::new();
        for f in profile.grid.surfaces(&self.problem)? {
            out.push(MovingTexture {
                profile: periodic_shift(&f.surface.heights, shift),
                spacing: s,
                speed: if f.flank == "pinion" { u[0] } else { u[1] },
            });
        }
        Ok(Some(out))
    }

    /// The moving textures of a position with surface speeds `u` (m/s) over the domain
    /// `(x0, x1)` (m) at the solver spacing `dx` (m) for a march of `longest` s (nominal
    /// `nominal` s, see [`flank_windows`]): the scored flank profiles shifted
    /// ([`LineTehl::scored_moving_textures`]) for `random` and `self-affine`, the windows of
    /// [`flank_windows`] otherwise, a `fractal-wm` flank continuing the scored profile.
    pub(crate) fn moving_textures(
        &self,
        u: [f64; 2],
        domain: (f64, f64),
        dx: f64,
        (longest, nominal): (f64, f64),
    ) -> Result<Vec<MovingTexture>> {
        if let Some(t) = self.scored_moving_textures(u)? {
            return Ok(t);
        }
        let frame = self.profile.as_ref().map(|p| FlankFrame {
            grid: MapGrid {
                nx: p.grid.nx,
                ny: p.grid.ny,
                dx: p.grid.dx,
                dy: p.grid.dy,
            },
            origin: [p.origin, 0.0],
        });
        Ok(flank_windows(
            &self.problem,
            u,
            domain,
            dx,
            (1, dx, 0),
            (longest, nominal),
            self.options.seed,
            frame,
        )?
        .into_iter()
        .map(|f| MovingTexture {
            profile: f.heights,
            spacing: f.spacing,
            speed: f.speed,
        })
        .collect())
    }
}

/// The periodic band-limited profile `h` (samples `0..n`, periodic over n) at the indices
/// `j + shift`, `j = 0..n`: the Fourier shift, exact for the FFT-drawn patterns (their
/// spectra vanish long before the Nyquist bin, which is dropped).
fn periodic_shift(h: &[f64], shift: f64) -> Vec<f64> {
    let n = h.len();
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let (fwd, inv) = (planner.plan_fft_forward(n), planner.plan_fft_inverse(n));
    let mut input = h.to_vec();
    let mut spec = fwd.make_output_vec();
    fwd.process(&mut input, &mut spec)
        .expect("buffer lengths from the plan");
    let last = spec.len() - 1;
    for (k, c) in spec.iter_mut().enumerate() {
        if n.is_multiple_of(2) && k == last && k > 0 {
            *c = 0.0.into();
            continue;
        }
        let phase = std::f64::consts::TAU * k as f64 * shift.rem_euclid(n as f64) / n as f64;
        *c *= realfft::num_complex::Complex64::from_polar(1.0, phase);
    }
    spec[0].im = 0.0;
    let mut out = inv.make_output_vec();
    inv.process(&mut spec, &mut out)
        .expect("buffer lengths from the plan");
    out.iter().map(|v| v / n as f64).collect()
}

/// The position solution of a moving window: the steady start's fields (pressure, film, the
/// grid: the next pass's warm start) with the window's statistics as its figures: the window
/// means of friction, mu, C_m, F_s, F_r, the central film and the load ratio, the window's
/// thinnest film and highest pressure; converged when every step converged.
pub fn window_solution(w: &WindowResult) -> LineSolution {
    let mut s = w.initial.clone();
    s.friction_force = w.friction.mean;
    s.friction_coefficient = w.mu.mean;
    s.damping = w.c_m.mean;
    s.sliding_friction = w.f_s.mean;
    s.rolling_friction = w.f_r.mean;
    s.central_film = w.h_central.mean;
    s.min_film = w.h_min.min;
    s.peak_pressure = w.p_max.max;
    s.contact_load_ratio = w.contact_load_ratio.mean;
    if !w.converged_all {
        s.status = SolveStatus::MaxIterations;
    }
    s
}

impl ThermalOutcome<LineSolution> for ThermalWindowSolution {
    fn into_parts(self) -> ThermalParts<LineSolution> {
        ThermalParts {
            solution: window_solution(&self.window),
            film_rise: self.film_temperature_rise,
            surface_rise: self.surface_temperature_rise,
            max_contact_temperature: self.max_contact_temperature,
            iterations: self.iterations,
            last_change: self.last_change,
            tolerance: self.tolerance,
            converged: self.converged,
        }
    }
}

impl ContactModel for LineTehl {
    type State = LineTehlState;

    fn solve(
        &self,
        input: &PositionInput,
        warm: Option<&LineTehlState>,
    ) -> Result<(PositionOutput, Option<LineTehlState>)> {
        let started = Instant::now();
        let solve = self.solve_position(input, warm)?;
        Ok(self.position_output(input, solve, started))
    }

    fn bulk_temperature(&self) -> f64 {
        self.temperature
    }

    /// A thermal position's converged film temperature rise and steady solution (a moving
    /// position's steady start) over its physical grid (`x_i = b_grid (x_start + i dX)`, the
    /// solution's own nodes); isothermal positions carry nothing over.
    fn seed(&self, state: &LineTehlState) -> Option<PositionSeed> {
        let rise = &state.temperature_rise;
        let n = self.settings.nodes;
        if !self.takes_seeds() || rise.len() != n || state.solution.x.len() != n {
            return None;
        }
        Some(PositionSeed {
            x: state.solution.x.clone(),
            temperature_rise: rise.clone(),
            line: Some(state.solution.clone()),
        })
    }

    fn solve_seeded(
        &self,
        input: &PositionInput,
        seed: &PositionSeed,
    ) -> Result<(PositionOutput, Option<LineTehlState>)> {
        let started = Instant::now();
        let solve = self.solve_position_seeded(input, seed)?;
        Ok(self.position_output(input, solve, started))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lubrication::transient::composite_gap;

    /// Largest absolute difference of two equally long series.
    fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    /// A moving random texture is the scored and exported realization: at t = 0 the moving
    /// flanks' composite equals the stationary composite of the same model (to the two
    /// composites' linear interpolation between samples a fraction of a sample apart, 1e-2
    /// Rq at 64 samples per wavelength), and at t > 0 each flank has moved by its own speed
    /// times t.
    #[test]
    fn moving_random_flanks_are_the_exported_realization() {
        let rq = 1e-6;
        let mut problem = Problem::paper_case();
        problem.texture.spec = TextureSpec::Random {
            rq,
            wavelength: 30e-6,
        };
        problem.solver.nx = Some(256);
        let model = LineTehl::new(&problem, LineTehlOptions::of(&problem)).unwrap();
        let u = [5.0, 3.0];
        let moving = model.scored_moving_textures(u).unwrap().expect("random");
        assert_eq!(moving.len(), 2);
        let x: Vec<f64> = (0..500).map(|i| -0.5e-3 + 2e-6 * i as f64).collect();
        let stationary = model.composite_texture(&x);
        let at_zero = composite_gap(&moving, &x, 0.0);
        let worst = max_abs_diff(&stationary, &at_zero);
        assert!(worst < 1e-2 * rq, "t = 0: {worst:e} m");
        let t = 7e-6;
        let pinion = model.flank_surfaces().unwrap().remove(0);
        assert_eq!(pinion.flank, "pinion");
        let alone = std::slice::from_ref(&moving[0]);
        let moved = composite_gap(alone, &x, t);
        let back: Vec<f64> = x.iter().map(|xi| xi - u[0] * t).collect();
        let expected = composite_gap(alone, &back, 0.0);
        let worst = max_abs_diff(&moved, &expected);
        assert!(worst < 1e-12 * rq, "moved: {worst:e} m");
        assert!(
            model.scored_moving_textures(u).unwrap().is_some()
                && LineTehl::new(
                    &Problem::paper_case(),
                    LineTehlOptions::of(&Problem::paper_case())
                )
                .unwrap()
                .scored_moving_textures(u)
                .unwrap()
                .is_none(),
            "the sine of the paper case is drawn by flank_windows"
        );
    }

    /// A moving `fractal-wm` flank continues the scored profile: at t = 0 the moving flanks'
    /// composite equals the stationary composite of the same model at the solver nodes (to
    /// the two linear interpolations of flank-grid samples offset by a fraction of a sample:
    /// the series runs down to waves two samples long, about a tenth of its amplitude, so
    /// 5e-2 Rq; measured 4.1e-2), and two loads' windows (domains and solver spacings)
    /// sample one surface (1e-9 Rq where they overlap). Drawn per window (before), each
    /// window took its own longest wavelength and RMS scaling: another surface than the one
    /// scored stationary and exported, and another at every load.
    #[test]
    fn moving_fractal_flanks_continue_the_scored_profile() {
        let rq = 1e-6;
        let mut problem = Problem::paper_case();
        problem.texture.spec = TextureSpec::FractalWm {
            rq,
            fractal_dimension: 2.4,
            gamma: None,
            ridges: None,
            wavelength: Some(60e-6),
        };
        problem.solver.nx = Some(256);
        let model = LineTehl::new(&problem, LineTehlOptions::of(&problem)).unwrap();
        let u = [5.0, 3.0];
        assert!(model.scored_moving_textures(u).unwrap().is_none());
        let x: Vec<f64> = (0..301).map(|i| -3e-4 + 2e-6 * i as f64).collect();
        let mut composites = Vec::new();
        for (half, dx) in [(4e-4, 2e-6), (3e-4, 1.5e-6)] {
            let moving = model
                .moving_textures(u, (-half, half), dx, (2e-4, 2e-4))
                .unwrap();
            assert_eq!(moving.len(), 2);
            let stationary = model.composite_texture(&x);
            let at_zero = composite_gap(&moving, &x, 0.0);
            let worst = max_abs_diff(&stationary, &at_zero);
            assert!(worst < 5e-2 * rq, "domain {half:e} m: {worst:e} m");
            let amplitude = stationary.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            assert!(amplitude > rq, "{amplitude:e}");
            composites.push(composite_gap(&moving, &x, 3e-5));
        }
        let worst = max_abs_diff(&composites[0], &composites[1]);
        assert!(worst < 1e-9 * rq, "two loads at t = 3e-5 s: {worst:e} m");
    }

    /// The Fourier shift of a periodic profile is exact for a band-limited one: a sum of two
    /// harmonics sampled at `k + 0.37` (1e-12), and shifting back restores it.
    #[test]
    fn periodic_shift_is_exact_for_band_limited_profiles() {
        let n = 96;
        let f = |t: f64| {
            let a = std::f64::consts::TAU * t / n as f64;
            (3.0 * a).sin() + 0.5 * (7.0 * a + 0.3).cos()
        };
        let h: Vec<f64> = (0..n).map(|k| f(k as f64)).collect();
        let shifted = periodic_shift(&h, 0.37);
        for (k, v) in shifted.iter().enumerate() {
            assert!((v - f(k as f64 + 0.37)).abs() < 1e-12, "{k}: {v}");
        }
        let back = periodic_shift(&shifted, -0.37 + 5.0 * n as f64);
        for (a, b) in back.iter().zip(&h) {
            assert!((a - b).abs() < 1e-12);
        }
    }

    /// A failed moving position says what failed: the steady start, how many of its time
    /// steps, or the thermal coupling of the window-mean heat; a converged one says nothing.
    #[test]
    fn a_failed_moving_window_says_what_failed() {
        use crate::lubrication::FftLineDeformation;
        use crate::lubrication::line::LineContact;
        use crate::lubrication::transient::solve_window;
        let contact = LineContact {
            load_per_length: 1.95e5,
            radius: 11.4e-3,
            e_reduced: 229e9,
            u1: 2.4,
            u2: 2.0,
            lubricant: crate::lubrication::Lubricant::default(),
            temperature: 313.15,
        };
        let settings = LineSolverSettings {
            nodes: 64,
            ..Default::default()
        };
        let b = contact.hertz().unwrap().half_width;
        let dx = settings.dx() * b;
        let texture = MovingTexture {
            profile: (0..16)
                .map(|j| 20e-9 * (std::f64::consts::TAU * j as f64 / 16.0).sin())
                .collect(),
            spacing: dx,
            speed: contact.u1,
        };
        let window = WindowSettings {
            duration: Some(4.0 * dx / contact.entrainment_speed()),
            ..WindowSettings::default()
        };
        let mut def = FftLineDeformation::hertzian(64, settings.dx()).unwrap();
        let mut w = solve_window(&contact, &settings, &[texture], &window, &mut def).unwrap();
        assert!(w.converged_all && w.effort.steps >= 4, "{:?}", w.effort);
        assert_eq!(w.failed_steps, 0);
        assert_eq!(window_failure(&w, None), None);
        assert_eq!(window_failure(&w, Some((true, 3, 0.01))), None);
        assert_eq!(
            window_failure(&w, Some((false, 60, 0.2))).as_deref(),
            Some("thermal coupling not converged after 60 windows (last change 2.00e-1 K)")
        );
        (w.converged_all, w.failed_steps) = (false, 2);
        let steps = w.effort.steps;
        assert_eq!(
            window_failure(&w, None),
            Some(format!(
                "moving window: 2 of {steps} time steps (warm-up included) did not converge"
            ))
        );
        w.effort.steps = 0;
        let note = window_failure(&w, Some((false, 4, 1.5))).unwrap();
        assert_eq!(
            note,
            "moving window: the steady start did not converge, no time steps (in the last of 4 \
             thermal windows; last change 1.50e0 K)"
        );
    }
}
