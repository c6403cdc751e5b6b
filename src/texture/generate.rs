//! [`TextureSpec::validate`], [`TextureSpec::generate`] and [`TextureSpec::name`].
//!
//! Every generator is deterministic for a seed (`rand_chacha::ChaCha8Rng::seed_from_u64`).
//! Where `rq` is given the map is shifted to zero mean and multiplied by `rq / rms`, so its RMS
//! height equals `rq` to round-off. Parametric textures without `rq` keep their plateau at 0 and
//! pits down to `-depth` (no mean removal). Defaults of the optional fields:
//!
//! | pattern | field | default |
//! |---|---|---|
//! | `fractal-wm` | `gamma` | 1.5 |
//! | `fractal-wm` | `ridges` | 10 |
//! | `fractal-wm` | `wavelength` | the map's longer side, `max(nx dx, ny dy)` |
//! | `self-affine` | `long_cutoff` | the map's longer side |
//! | `self-affine` | `rolloff_wavelength` | `long_cutoff` |
//! | `self-affine` | `short_cutoff` | two grid steps, `2 max(dx, dy)` (`2 dx` for a profile) |
//!
//! "Grid step" below is `dx` for a profile (`ny = 1`) and `max(dx, dy)` for a map.

use crate::error::{CimtError, Result};
use crate::texture::{Surface, TextureSpec};

use super::fractal::{self, SelfAffineSpectrum};
use super::parametric::{self, Dimple, Groove};
use super::profiles;

/// Largest number of grid points of a generated map.
pub const MAX_POINTS: usize = 1 << 28;

/// Default frequency density of the WM series.
pub const WM_DEFAULT_GAMMA: f64 = 1.5;
/// Default number of ridges of the WM series.
pub const WM_DEFAULT_RIDGES: usize = 10;

fn finite_positive(field: &str, v: f64, unit: &str) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(CimtError::invalid(
            field,
            v,
            format!("must be finite and > 0 {unit}"),
        ))
    }
}

/// `v` finite, > 0 and at least two grid steps.
fn resolved(field: &str, v: f64, step: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 && v >= 2.0 * step * (1.0 - 1e-12) {
        Ok(())
    } else {
        Err(CimtError::invalid(
            field,
            v,
            format!(
                "must be finite and >= 2 grid steps (2 x {step:e} = {:e} m)",
                2.0 * step
            ),
        ))
    }
}

fn optional_rq(rq: Option<f64>) -> Result<()> {
    match rq {
        Some(r) => finite_positive("rq", r, "m (or omitted to keep `depth`)"),
        None => Ok(()),
    }
}

fn density_ok(density: f64, max: f64, layout: &str) -> Result<()> {
    let top = max.min(0.9);
    if density.is_finite() && density > 0.0 && density < 0.9 && density <= top {
        Ok(())
    } else {
        Err(CimtError::invalid(
            "density",
            density,
            format!(
                "must lie in (0, 0.9) and be <= {top:.4} so that neighbouring dimples on the \
                 {layout} lattice do not overlap"
            ),
        ))
    }
}

fn angle_ok(field: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(CimtError::invalid(
            field,
            v,
            "must be a finite angle in degrees",
        ))
    }
}

/// The affine map `h = factor (raw - mean)` (m) the generator applies to a pattern's raw
/// heights to reach its `rq` ([`TextureSpec::height_scale`]): `mean` is the raw map's mean
/// and `factor = rq / rms` with `rms` the RMS of the raw map about its mean. Without `rq` it
/// is the identity (`mean = 0`, `factor = 1`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeightScale {
    /// Mean of the raw map, m.
    pub mean: f64,
    /// Scale factor, dimensionless.
    pub factor: f64,
}

impl HeightScale {
    /// No scaling.
    pub const IDENTITY: HeightScale = HeightScale {
        mean: 0.0,
        factor: 1.0,
    };

    /// The scale of the raw heights `h` to RMS `rq` (m) about their mean.
    ///
    /// Errors: [`CimtError::InvalidParameter`] on `rq` when `h` is flat (no RMS to scale).
    fn to_rq(h: &[f64], rq: f64) -> Result<Self> {
        let n = h.len() as f64;
        let mean = h.iter().sum::<f64>() / n;
        let rms = (h.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n).sqrt();
        if !(rms.is_finite() && rms > 0.0) {
            return Err(CimtError::invalid(
                "rq",
                rq,
                "cannot be reached: the generated map is flat on this grid (enlarge the map or refine it)",
            ));
        }
        Ok(HeightScale {
            mean,
            factor: rq / rms,
        })
    }

    /// The scaled height of the raw height `raw`, m.
    #[inline]
    pub fn apply(&self, raw: f64) -> f64 {
        (raw - self.mean) * self.factor
    }
}

/// The grid of a generated map: `nx` by `ny` points at spacings `dx`, `dy` (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapGrid {
    /// Points along x.
    pub nx: usize,
    /// Points along y (1 for a profile).
    pub ny: usize,
    /// Spacing along x, m.
    pub dx: f64,
    /// Spacing along y, m.
    pub dy: f64,
}

/// Shifts `h` to zero mean and scales it to RMS `rq`.
fn scale_to_rq(h: &mut [f64], rq: f64) -> Result<()> {
    let scale = HeightScale::to_rq(h, rq)?;
    for v in h.iter_mut() {
        *v = scale.apply(*v);
    }
    Ok(())
}

/// True for the pattern names (`pattern = "..."`) that vary across the face whatever their
/// parameters: `dimples`, `elliptic-dimples`, `chevrons`, `fractal-wm`, `self-affine`,
/// `sierpinski`, `mourier-dimple`. Grooves do when inclined (their angle decides, see
/// [`TextureSpec::varies_across_face`]); the profiles and `smooth` never do.
pub fn pattern_is_two_dimensional(name: &str) -> bool {
    matches!(
        name,
        "dimples"
            | "elliptic-dimples"
            | "chevrons"
            | "fractal-wm"
            | "self-affine"
            | "sierpinski"
            | "mourier-dimple"
    )
}

impl TextureSpec {
    /// The period of the texture profile along x (the rolling direction), m: the wavelength
    /// of the paper's Cases 1–3 (for Case 1 the correlation wavelength) and the groove pitch;
    /// `None` where there is no single one (dimple lattices, fractals, smooth).
    pub fn profile_period(&self) -> Option<f64> {
        match self {
            TextureSpec::Random { wavelength, .. }
            | TextureSpec::Sine { wavelength, .. }
            | TextureSpec::SemiEllipse { wavelength, .. } => Some(*wavelength),
            TextureSpec::Grooves { pitch, .. } => Some(*pitch),
            _ => None,
        }
    }

    /// True when the pattern varies across the face (along y) as well as along the rolling
    /// direction: dimple lattices, elliptic dimples, chevrons, the two-dimensional random
    /// fields (`fractal-wm`, `self-affine`), the Sierpinski carpet, the single Mourier dimple
    /// and grooves inclined to the rolling direction (`angle_deg` other than 0). Profiles
    /// (random, sine, semi-ellipse), grooves across the rolling direction and a smooth flank
    /// do not. Such a texture ruptures and refills the film around each feature, so the area
    /// models solve it with mass-conserving cavitation unless told otherwise
    /// ([`crate::problem::SolverSection::cavitation_for`]).
    pub fn varies_across_face(&self) -> bool {
        match self {
            TextureSpec::Grooves { angle_deg, .. } => *angle_deg != 0.0,
            other => pattern_is_two_dimensional(other.name()),
        }
    }

    /// True for the patterns drawn from a seed (`random`, `fractal-wm`, `self-affine`):
    /// two seeds give two realizations; the other patterns ignore the seed.
    pub fn is_stochastic(&self) -> bool {
        matches!(
            self,
            TextureSpec::Random { .. }
                | TextureSpec::FractalWm { .. }
                | TextureSpec::SelfAffine { .. }
        )
    }

    /// The pattern's name as written in a problem file and on the command line
    /// (`pattern = "..."`, `--pattern ...`).
    pub fn name(&self) -> &'static str {
        match self {
            TextureSpec::Smooth => "smooth",
            TextureSpec::Random { .. } => "random",
            TextureSpec::Sine { .. } => "sine",
            TextureSpec::SemiEllipse { .. } => "semi-ellipse",
            TextureSpec::Dimples { .. } => "dimples",
            TextureSpec::EllipticDimples { .. } => "elliptic-dimples",
            TextureSpec::Grooves { .. } => "grooves",
            TextureSpec::Chevrons { .. } => "chevrons",
            TextureSpec::FractalWm { .. } => "fractal-wm",
            TextureSpec::SelfAffine { .. } => "self-affine",
            TextureSpec::Sierpinski { .. } => "sierpinski",
            TextureSpec::MourierDimple { .. } => "mourier-dimple",
        }
    }

    /// Checks the parameters against a grid of `nx` by `ny` points spaced `dx`, `dy` (m).
    ///
    /// Errors are [`CimtError::InvalidParameter`] naming the offending field by its TOML key
    /// (`wavelength`, `rq`, `density`, ...; `nx`, `ny`, `dx`, `dy` for the grid) with the
    /// accepted range. Lengths that must be resolved on the grid (wavelength, diameter, width,
    /// cut-offs) must be at least two grid steps.
    pub fn validate(&self, nx: usize, ny: usize, dx: f64, dy: f64) -> Result<()> {
        if nx == 0 {
            return Err(CimtError::invalid("nx", nx, "must be >= 1"));
        }
        if ny == 0 {
            return Err(CimtError::invalid("ny", ny, "must be >= 1"));
        }
        if nx.saturating_mul(ny) > MAX_POINTS {
            return Err(CimtError::invalid(
                "nx",
                format!("{nx} (ny = {ny})"),
                format!("nx * ny must not exceed {MAX_POINTS} points"),
            ));
        }
        finite_positive("dx", dx, "m")?;
        finite_positive("dy", dy, "m")?;
        let step = if ny > 1 { dx.max(dy) } else { dx };
        let needs_two = |name: &str| -> Result<()> {
            if nx < 2 {
                Err(CimtError::invalid(
                    "nx",
                    nx,
                    format!("must be >= 2 for the `{name}` pattern"),
                ))
            } else {
                Ok(())
            }
        };
        match *self {
            TextureSpec::Smooth => Ok(()),
            TextureSpec::Random { rq, wavelength }
            | TextureSpec::Sine { rq, wavelength }
            | TextureSpec::SemiEllipse { rq, wavelength } => {
                needs_two(self.name())?;
                finite_positive("rq", rq, "m")?;
                resolved("wavelength", wavelength, dx)
            }
            TextureSpec::Dimples {
                diameter,
                depth,
                density,
                layout,
                rq,
                ..
            } => {
                resolved("diameter", diameter, step)?;
                finite_positive("depth", depth, "m")?;
                let area = parametric::ellipse_area(diameter, diameter);
                let max = parametric::max_dimple_density(area, diameter, layout);
                density_ok(density, max, layout_name(layout))?;
                optional_rq(rq)
            }
            TextureSpec::EllipticDimples {
                major,
                minor,
                angle_deg,
                depth,
                density,
                layout,
                rq,
                ..
            } => {
                resolved("minor", minor, step)?;
                if !(major.is_finite() && major >= minor) {
                    return Err(CimtError::invalid(
                        "major",
                        major,
                        format!("must be finite and >= minor ({minor:e} m)"),
                    ));
                }
                angle_ok("angle_deg", angle_deg)?;
                finite_positive("depth", depth, "m")?;
                let area = parametric::ellipse_area(major, minor);
                let max = parametric::max_dimple_density(area, major, layout);
                density_ok(density, max, layout_name(layout))?;
                optional_rq(rq)
            }
            TextureSpec::Grooves {
                width,
                depth,
                pitch,
                angle_deg,
                rq,
            } => {
                resolved("width", width, step)?;
                finite_positive("depth", depth, "m")?;
                if !(pitch.is_finite() && pitch > width) {
                    return Err(CimtError::invalid(
                        "pitch",
                        pitch,
                        format!("must be finite and > width ({width:e} m)"),
                    ));
                }
                angle_ok("angle_deg", angle_deg)?;
                optional_rq(rq)
            }
            TextureSpec::Chevrons {
                width,
                depth,
                pitch,
                angle_deg,
                rq,
            } => {
                resolved("width", width, step)?;
                finite_positive("depth", depth, "m")?;
                if !(angle_deg.is_finite() && (0.0..80.0).contains(&angle_deg)) {
                    return Err(CimtError::invalid(
                        "angle_deg",
                        angle_deg,
                        "must lie in [0, 80) degrees",
                    ));
                }
                let along_x = width / angle_deg.to_radians().cos();
                if !(pitch.is_finite() && pitch > along_x) {
                    return Err(CimtError::invalid(
                        "pitch",
                        pitch,
                        format!(
                            "must be finite and > width / cos(angle) = {along_x:e} m so that \
                             neighbouring chevrons do not overlap"
                        ),
                    ));
                }
                optional_rq(rq)
            }
            TextureSpec::FractalWm {
                rq,
                fractal_dimension,
                gamma,
                ridges,
                wavelength,
            } => {
                finite_positive("rq", rq, "m")?;
                if !(fractal_dimension > 2.0 && fractal_dimension < 3.0) {
                    return Err(CimtError::invalid(
                        "fractal_dimension",
                        fractal_dimension,
                        "must lie in (2, 3) for a surface",
                    ));
                }
                let g = gamma.unwrap_or(WM_DEFAULT_GAMMA);
                if !(g.is_finite() && g > 1.0 && g <= 10.0) {
                    return Err(CimtError::invalid("gamma", g, "must lie in (1, 10]"));
                }
                let m = ridges.unwrap_or(WM_DEFAULT_RIDGES);
                if !(1..=1000).contains(&m) {
                    return Err(CimtError::invalid("ridges", m, "must lie in 1..=1000"));
                }
                let l = wavelength.unwrap_or_else(|| map_length(nx, ny, dx, dy));
                resolved("wavelength", l, step)
            }
            TextureSpec::SelfAffine {
                rq,
                hurst,
                rolloff_wavelength,
                long_cutoff,
                short_cutoff,
            } => {
                finite_positive("rq", rq, "m")?;
                if !(hurst > 0.0 && hurst <= 1.0) {
                    return Err(CimtError::invalid("hurst", hurst, "must lie in (0, 1]"));
                }
                let (long, roll, short) = self_affine_cutoffs(
                    nx,
                    ny,
                    dx,
                    dy,
                    long_cutoff,
                    rolloff_wavelength,
                    short_cutoff,
                );
                resolved("short_cutoff", short, step)?;
                if !(long.is_finite() && long > short) {
                    return Err(CimtError::invalid(
                        "long_cutoff",
                        long,
                        format!("must be finite and > short_cutoff ({short:e} m)"),
                    ));
                }
                if !(roll.is_finite() && roll >= short && roll <= long) {
                    return Err(CimtError::invalid(
                        "rolloff_wavelength",
                        roll,
                        format!(
                            "must lie in [short_cutoff, long_cutoff] = [{short:e}, {long:e}] m"
                        ),
                    ));
                }
                Ok(())
            }
            TextureSpec::Sierpinski { level, depth, rq } => {
                if !(1..=6).contains(&level) {
                    return Err(CimtError::invalid("level", level, "must lie in 1..=6"));
                }
                let cells = 3usize.pow(level);
                if nx < cells || (ny > 1 && ny < cells) {
                    return Err(CimtError::invalid(
                        "level",
                        level,
                        format!(
                            "needs nx >= 3^level = {cells} and ny >= {cells} (or ny = 1); the grid \
                             is {nx} x {ny}"
                        ),
                    ));
                }
                finite_positive("depth", depth, "m")?;
                optional_rq(rq)
            }
            TextureSpec::MourierDimple {
                radius,
                depth,
                center_x,
                center_y,
                ..
            } => {
                // The recess spans 2.4 R: resolved at two grid steps across its radius.
                resolved("radius", radius, step)?;
                finite_positive("depth", depth, "m")?;
                for (field, v) in [("center_x", center_x), ("center_y", center_y)] {
                    if !v.is_finite() {
                        return Err(CimtError::invalid(field, v, "must be finite (m)"));
                    }
                }
                Ok(())
            }
        }
    }

    /// Generates the texture on an `nx` by `ny` grid spaced `dx`, `dy` (m) with `seed` (used by
    /// `random`, `fractal-wm` and `self-affine`; the others are deterministic). Calls
    /// [`TextureSpec::validate`] first. See the module documentation for the conventions.
    pub fn generate(&self, nx: usize, ny: usize, dx: f64, dy: f64, seed: u64) -> Result<Surface> {
        self.generate_at(nx, ny, dx, dy, seed, [0.0; 2])
    }

    /// [`TextureSpec::generate`] with the map's first point at `origin` = `[x, y]` (m) in the
    /// coordinates the pattern's positions are given in: the map samples
    /// `x = origin[0] + i dx`, `y = origin[1] + j dy`. The deterministic patterns are fixed
    /// functions of those coordinates: the profiles' phase, the dimple lattices, the grooves,
    /// the chevrons along x (their tips stay on the map's centre row) and the Mourier dimple
    /// (its `center_x`, `center_y`) sit where the origin puts them, so two maps of the same
    /// pattern agree where they overlap whatever their grids. `fractal-wm` is a function of
    /// the coordinates too, but its defaults (longest wavelength: the map's length; shortest:
    /// two spacings) and its RMS scaling follow the map: [`TextureSpec::continue_map`] fixes
    /// them to another map's. `random` and `self-affine` (periodic over their own map) and
    /// the Sierpinski carpet (a map-sized figure) ignore the origin.
    pub fn generate_at(
        &self,
        nx: usize,
        ny: usize,
        dx: f64,
        dy: f64,
        seed: u64,
        origin: [f64; 2],
    ) -> Result<Surface> {
        self.validate(nx, ny, dx, dy)?;
        let (mut heights, rq) = self.raw_heights(nx, ny, dx, dy, seed, origin);
        if let Some(rq) = rq {
            scale_to_rq(&mut heights, rq)?;
        }
        Surface::new(nx, ny, dx, dy, heights)
    }

    /// The map [`TextureSpec::generate`] draws on `frame` with `seed`, continued beyond its
    /// edges: an `nx` by `ny` map at the frame's spacings whose first point is at `origin`
    /// (m) in the coordinates of the frame map (whose first point is at `[0, 0]`). Where the
    /// two overlap they agree to rounding, because the heights are the pattern's function of
    /// the coordinates with the frame's defaults (a `fractal-wm` series' longest wavelength
    /// and shortest cut-off) and the frame's RMS scaling ([`TextureSpec::height_scale`]).
    ///
    /// Errors: [`CimtError::InvalidParameter`] for `random`, `self-affine` and `sierpinski`,
    /// which are not functions of the coordinates (the first two are periodic over their own
    /// map: shift them instead), when `ny > 1` and `frame.ny > 1` disagree (a map's shortest
    /// spacing rule differs), and the errors of [`TextureSpec::generate`] on either grid.
    pub fn continue_map(
        &self,
        frame: MapGrid,
        seed: u64,
        nx: usize,
        ny: usize,
        origin: [f64; 2],
    ) -> Result<Surface> {
        if matches!(
            self,
            TextureSpec::Random { .. }
                | TextureSpec::SelfAffine { .. }
                | TextureSpec::Sierpinski { .. }
        ) {
            return Err(CimtError::invalid(
                "texture.pattern",
                self.name(),
                "cannot be continued beyond its map (not a function of the coordinates); \
                 continue_map takes fractal-wm and the deterministic patterns",
            ));
        }
        if (ny > 1) != (frame.ny > 1) {
            return Err(CimtError::invalid(
                "ny",
                ny,
                format!(
                    "must be 1 exactly when the frame's ny ({}) is 1 (a profile continues a profile)",
                    frame.ny
                ),
            ));
        }
        let scale = self.height_scale(frame.nx, frame.ny, frame.dx, frame.dy, seed)?;
        let frozen = match *self {
            TextureSpec::FractalWm {
                rq,
                fractal_dimension,
                gamma,
                ridges,
                wavelength: None,
            } => TextureSpec::FractalWm {
                rq,
                fractal_dimension,
                gamma,
                ridges,
                wavelength: Some(map_length(frame.nx, frame.ny, frame.dx, frame.dy)),
            },
            ref other => other.clone(),
        };
        frozen.validate(nx, ny, frame.dx, frame.dy)?;
        let (raw, _) = frozen.raw_heights(nx, ny, frame.dx, frame.dy, seed, origin);
        let heights = raw.iter().map(|&v| scale.apply(v)).collect();
        Surface::new(nx, ny, frame.dx, frame.dy, heights)
    }

    /// The scaling [`TextureSpec::generate`] applies to this pattern's raw heights on the
    /// same grid and seed to reach its `rq` ([`HeightScale::IDENTITY`] without `rq`): a
    /// parametric pattern's features of depth `depth` are `factor depth` deep below a plateau
    /// at `apply(0) = -mean factor` in the generated map. Calls [`TextureSpec::validate`].
    pub fn height_scale(
        &self,
        nx: usize,
        ny: usize,
        dx: f64,
        dy: f64,
        seed: u64,
    ) -> Result<HeightScale> {
        self.validate(nx, ny, dx, dy)?;
        match self.raw_heights(nx, ny, dx, dy, seed, [0.0; 2]) {
            (h, Some(rq)) => HeightScale::to_rq(&h, rq),
            (_, None) => Ok(HeightScale::IDENTITY),
        }
    }

    /// The pattern's heights before any `rq` scaling, row-major `(ny, nx)`, m, and the `rq`
    /// to scale them to, with the map's first point at `origin` (see
    /// [`TextureSpec::generate_at`]). The grid must be validated.
    fn raw_heights(
        &self,
        nx: usize,
        ny: usize,
        dx: f64,
        dy: f64,
        seed: u64,
        origin: [f64; 2],
    ) -> (Vec<f64>, Option<f64>) {
        let step = if ny > 1 { dx.max(dy) } else { dx };
        match *self {
            TextureSpec::Smooth => (vec![0.0; nx * ny], None),
            TextureSpec::Random { rq, wavelength } => (
                profiles::extrude(&profiles::random_profile(nx, dx, wavelength, seed), ny),
                Some(rq),
            ),
            TextureSpec::Sine { rq, wavelength } => (
                profiles::extrude(&profiles::sine_profile(nx, dx, wavelength, origin[0]), ny),
                Some(rq),
            ),
            TextureSpec::SemiEllipse { rq, wavelength } => (
                profiles::extrude(
                    &profiles::semi_ellipse_profile(nx, dx, wavelength, origin[0]),
                    ny,
                ),
                Some(rq),
            ),
            TextureSpec::Dimples {
                diameter,
                depth,
                density,
                layout,
                profile,
                rq,
            } => {
                let area = parametric::ellipse_area(diameter, diameter);
                let a = parametric::dimple_lattice_spacing(area, density, layout);
                let d = Dimple {
                    major: diameter,
                    minor: diameter,
                    angle: 0.0,
                    depth,
                    profile,
                };
                (
                    parametric::dimple_map(nx, ny, (dx, dy), d, a, layout, origin),
                    rq,
                )
            }
            TextureSpec::EllipticDimples {
                major,
                minor,
                angle_deg,
                depth,
                density,
                layout,
                profile,
                rq,
            } => {
                let area = parametric::ellipse_area(major, minor);
                let a = parametric::dimple_lattice_spacing(area, density, layout);
                let d = Dimple {
                    major,
                    minor,
                    angle: angle_deg.to_radians(),
                    depth,
                    profile,
                };
                (
                    parametric::dimple_map(nx, ny, (dx, dy), d, a, layout, origin),
                    rq,
                )
            }
            TextureSpec::Grooves {
                width,
                depth,
                pitch,
                angle_deg,
                rq,
            }
            | TextureSpec::Chevrons {
                width,
                depth,
                pitch,
                angle_deg,
                rq,
            } => {
                let groove = Groove {
                    width,
                    depth,
                    pitch,
                    angle: angle_deg.to_radians(),
                };
                let map = if matches!(self, TextureSpec::Grooves { .. }) {
                    parametric::groove_map(nx, ny, dx, dy, groove, origin)
                } else {
                    parametric::chevron_map(nx, ny, dx, dy, groove, origin[0])
                };
                (map, rq)
            }
            TextureSpec::FractalWm {
                rq,
                fractal_dimension,
                gamma,
                ridges,
                wavelength,
            } => {
                let l = wavelength.unwrap_or_else(|| map_length(nx, ny, dx, dy));
                let map = fractal::wm_map(
                    nx,
                    ny,
                    dx,
                    dy,
                    origin,
                    fractal_dimension,
                    gamma.unwrap_or(WM_DEFAULT_GAMMA),
                    ridges.unwrap_or(WM_DEFAULT_RIDGES),
                    l,
                    2.0 * step,
                    seed,
                );
                (map, Some(rq))
            }
            TextureSpec::SelfAffine {
                rq,
                hurst,
                rolloff_wavelength,
                long_cutoff,
                short_cutoff,
            } => {
                let (long, roll, short) = self_affine_cutoffs(
                    nx,
                    ny,
                    dx,
                    dy,
                    long_cutoff,
                    rolloff_wavelength,
                    short_cutoff,
                );
                let tau = std::f64::consts::TAU;
                let spectrum = SelfAffineSpectrum {
                    hurst,
                    q_long: tau / long,
                    q_rolloff: tau / roll,
                    q_short: tau / short,
                };
                (
                    fractal::self_affine_map(nx, ny, dx, dy, spectrum, seed),
                    Some(rq),
                )
            }
            TextureSpec::Sierpinski { level, depth, rq } => {
                (fractal::sierpinski_map(nx, ny, level, depth), rq)
            }
            TextureSpec::MourierDimple {
                radius,
                depth,
                center_x,
                center_y,
                truncate,
            } => {
                let mut h = Vec::with_capacity(nx * ny);
                for j in 0..ny {
                    let y = origin[1] + j as f64 * dy - center_y;
                    for i in 0..nx {
                        let x = origin[0] + i as f64 * dx - center_x;
                        let r = (x * x + y * y).sqrt();
                        h.push(-parametric::mourier_dimple_depth(
                            r, radius, depth, truncate,
                        ));
                    }
                }
                (h, None)
            }
        }
    }
}

fn layout_name(layout: crate::texture::Layout) -> &'static str {
    match layout {
        crate::texture::Layout::Square => "square",
        crate::texture::Layout::Hexagonal => "hexagonal",
    }
}

/// The map's longer side, m (`nx dx` for a profile).
fn map_length(nx: usize, ny: usize, dx: f64, dy: f64) -> f64 {
    if ny > 1 {
        (nx as f64 * dx).max(ny as f64 * dy)
    } else {
        nx as f64 * dx
    }
}

/// `(long_cutoff, rolloff_wavelength, short_cutoff)` with the documented defaults, m.
fn self_affine_cutoffs(
    nx: usize,
    ny: usize,
    dx: f64,
    dy: f64,
    long: Option<f64>,
    roll: Option<f64>,
    short: Option<f64>,
) -> (f64, f64, f64) {
    let step = if ny > 1 { dx.max(dy) } else { dx };
    let long = long.unwrap_or_else(|| map_length(nx, ny, dx, dy));
    let roll = roll.unwrap_or(long);
    let short = short.unwrap_or(2.0 * step);
    (long, roll, short)
}
