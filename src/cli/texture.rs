//! `cimt texture`: make a texture map and export it.

use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, ValueEnum};

use cimt::CimtError;
use cimt::run::export::{export_grid, texture_sidecar};
use cimt::texture::{DimpleProfile, Layout, TextureSpec, defaults};

use super::{UsageError, as_flag_error};

/// Texture patterns accepted by `--pattern`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PatternArg {
    /// No texture (all heights zero). Parameters: none.
    Smooth,
    /// Paper Case 1: Gaussian random profile along x, extruded in y. Uses --rq, --wavelength.
    Random,
    /// Paper Case 2: sinusoid of period --wavelength along x. Uses --rq, --wavelength.
    Sine,
    /// Paper Case 3: periodic semi-ellipse bumps of period --wavelength. Uses --rq, --wavelength.
    SemiEllipse,
    /// Circular dimples. Uses --diameter, --depth, --density, --layout, --profile, [--rq].
    Dimples,
    /// Elliptic dimples. Uses --major, --minor, --angle-deg, --depth, --density, --layout,
    /// --profile, [--rq].
    EllipticDimples,
    /// Straight grooves. Uses --width, --depth, --pitch, --angle-deg, [--rq].
    Grooves,
    /// Chevron grooves. Uses --width, --depth, --pitch, --angle-deg (half-angle, default 30),
    /// [--rq].
    Chevrons,
    /// Weierstrass-Mandelbrot fractal. Uses --rq, --fractal-dimension, [--wavelength] (longest
    /// wavelength, default the map length).
    FractalWm,
    /// Self-affine power-spectrum surface. Uses --rq, --hurst, [--wavelength] (long cut-off,
    /// default the map length), [--short-cutoff], [--rolloff].
    SelfAffine,
    /// Sierpinski carpet of pits. Uses --level, --depth, [--rq].
    Sierpinski,
    /// The single dimple of Mourier et al. (2006): depth d cos(pi s / 2) exp(-2 s^2),
    /// s = r / (1.2 R). Uses --radius, --depth, [--center-x], [--center-y] (default: the map's
    /// centre), [--truncate].
    MourierDimple,
}

/// Arguments of `cimt texture`. Lengths in metres, angles in degrees.
#[derive(Debug, Args)]
#[command(
    allow_negative_numbers = true,
    after_long_help = "Defaults: --rq 1e-6, --wavelength 20e-6, --depth 2e-6, \
--diameter 50e-6, --density 0.2, --major 80e-6, --minor 40e-6, --width 20e-6, --pitch 100e-6, \
--angle-deg 0 (chevrons 30), --fractal-dimension 2.4, --hurst 0.8, --level 3, --radius 15.5e-6, \
--seed 1.\n\
For the parametric patterns (dimples, grooves, chevrons, sierpinski) --rq is applied only when \
given (it then rescales the depth); otherwise --depth is kept exactly.\n\
Output by extension: .npy (float64, shape (ny, nx), metres), .csv, .png (16-bit grey, height \
scale in text chunks), .x3p (ISO 5436-2). A JSON sidecar FILE.json holds the generator, its \
parameters, the seed and the ISO 25178-2 statistics.\n\
Example: cimt texture --pattern sine --nx 1024 --ny 1 --dx 0.3125e-6 --rq 1e-6 --wavelength 20e-6 -o sine.npy"
)]
pub struct TextureArgs {
    /// Texture pattern (or take it from a problem file with --problem).
    #[arg(
        long,
        value_enum,
        required_unless_present = "problem",
        conflicts_with = "problem"
    )]
    pub pattern: Option<PatternArg>,
    /// Take the texture from the `[texture]` section of this problem file (TOML); the grid
    /// comes from the flags (default dx: wavelength / 64, or 1 µm).
    #[arg(long)]
    pub problem: Option<PathBuf>,
    /// Number of grid points along x (rolling direction).
    #[arg(long, default_value_t = 1024, allow_hyphen_values = true, value_parser = super::flags::map_nx)]
    pub nx: usize,
    /// Number of grid points along y (1 for a profile).
    #[arg(long, default_value_t = 1, allow_hyphen_values = true, value_parser = super::flags::map_ny)]
    pub ny: usize,
    /// Grid spacing along x, m (required with --pattern).
    #[arg(long, allow_hyphen_values = true, required_unless_present = "problem", value_parser = super::flags::map_dx)]
    pub dx: Option<f64>,
    /// Grid spacing along y, m (default: dx).
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::map_dy)]
    pub dy: Option<f64>,
    /// Target RMS height Sq, m.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::rq)]
    pub rq: Option<f64>,
    /// Wavelength L (period, or correlation wavelength for random), m.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::wavelength)]
    pub wavelength: Option<f64>,
    /// Feature depth, m.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::depth)]
    pub depth: Option<f64>,
    /// Dimple diameter, m.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::diameter)]
    pub diameter: Option<f64>,
    /// Area density of dimples, (0, 0.9).
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::density)]
    pub density: Option<f64>,
    /// Dimple layout.
    #[arg(long, value_enum, default_value_t = LayoutArg::Square)]
    pub layout: LayoutArg,
    /// Dimple cross-section.
    #[arg(long, value_enum, default_value_t = ProfileArg::Spherical)]
    pub profile: ProfileArg,
    /// Elliptic dimple major axis, m.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::major)]
    pub major: Option<f64>,
    /// Elliptic dimple minor axis, m.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::minor)]
    pub minor: Option<f64>,
    /// Groove width, m.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::width)]
    pub width: Option<f64>,
    /// Groove pitch, m.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::pitch)]
    pub pitch: Option<f64>,
    /// Feature angle, degrees.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::angle_deg)]
    pub angle_deg: Option<f64>,
    /// Fractal dimension D of the Weierstrass-Mandelbrot surface, (2, 3).
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::fractal_dimension)]
    pub fractal_dimension: Option<f64>,
    /// Hurst exponent of the self-affine surface, (0, 1].
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::hurst)]
    pub hurst: Option<f64>,
    /// Short cut-off wavelength of the self-affine spectrum, m.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::short_cutoff)]
    pub short_cutoff: Option<f64>,
    /// Roll-off wavelength of the self-affine spectrum, m.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::rolloff)]
    pub rolloff: Option<f64>,
    /// Radius R of the Mourier dimple, m.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::radius)]
    pub radius: Option<f64>,
    /// Centre x of the Mourier dimple from the map's first point, m (default: the map's centre).
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::center_x)]
    pub center_x: Option<f64>,
    /// Centre y of the Mourier dimple from the map's first point, m (default: the map's centre).
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::center_y)]
    pub center_y: Option<f64>,
    /// Mourier dimple without its raised rim (zero beyond r = 1.2 R).
    #[arg(long)]
    pub truncate: bool,
    /// Sierpinski carpet level, 1..=6.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::level)]
    pub level: Option<u32>,
    /// Random seed (random, fractal-wm, self-affine).
    #[arg(long, default_value_t = 1, allow_hyphen_values = true, value_parser = super::flags::seed)]
    pub seed: u64,
    /// Output file (.npy, .csv, .png, .x3p).
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// Print the sidecar (parameters and statistics) as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
}

/// `--layout` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LayoutArg {
    /// Square lattice.
    Square,
    /// Hexagonal lattice.
    Hexagonal,
}

/// `--profile` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ProfileArg {
    /// Flat bottom.
    Flat,
    /// Spherical cap.
    Spherical,
    /// Cone.
    Conical,
}

impl TextureArgs {
    /// The texture specification these flags describe, with the documented defaults.
    pub fn spec(&self, pattern: PatternArg) -> TextureSpec {
        let rq = self.rq.unwrap_or(defaults::RQ);
        let wavelength = self.wavelength.unwrap_or(defaults::WAVELENGTH);
        let depth = self.depth.unwrap_or(defaults::DEPTH);
        let density = self.density.unwrap_or(defaults::DENSITY);
        let layout = match self.layout {
            LayoutArg::Square => Layout::Square,
            LayoutArg::Hexagonal => Layout::Hexagonal,
        };
        let profile = match self.profile {
            ProfileArg::Flat => DimpleProfile::Flat,
            ProfileArg::Spherical => DimpleProfile::Spherical,
            ProfileArg::Conical => DimpleProfile::Conical,
        };
        match pattern {
            PatternArg::Smooth => TextureSpec::Smooth,
            PatternArg::Random => TextureSpec::Random { rq, wavelength },
            PatternArg::Sine => TextureSpec::Sine { rq, wavelength },
            PatternArg::SemiEllipse => TextureSpec::SemiEllipse { rq, wavelength },
            PatternArg::Dimples => TextureSpec::Dimples {
                diameter: self.diameter.unwrap_or(defaults::DIAMETER),
                depth,
                density,
                layout,
                profile,
                rq: self.rq,
            },
            PatternArg::EllipticDimples => TextureSpec::EllipticDimples {
                major: self.major.unwrap_or(defaults::MAJOR),
                minor: self.minor.unwrap_or(defaults::MINOR),
                angle_deg: self.angle_deg.unwrap_or(defaults::ANGLE_DEG),
                depth,
                density,
                layout,
                profile,
                rq: self.rq,
            },
            PatternArg::Grooves => TextureSpec::Grooves {
                width: self.width.unwrap_or(defaults::WIDTH),
                depth,
                pitch: self.pitch.unwrap_or(defaults::PITCH),
                angle_deg: self.angle_deg.unwrap_or(defaults::ANGLE_DEG),
                rq: self.rq,
            },
            PatternArg::Chevrons => TextureSpec::Chevrons {
                width: self.width.unwrap_or(defaults::WIDTH),
                depth,
                pitch: self.pitch.unwrap_or(defaults::PITCH),
                angle_deg: self.angle_deg.unwrap_or(defaults::CHEVRON_ANGLE_DEG),
                rq: self.rq,
            },
            PatternArg::FractalWm => TextureSpec::FractalWm {
                rq,
                fractal_dimension: self
                    .fractal_dimension
                    .unwrap_or(defaults::FRACTAL_DIMENSION),
                gamma: None,
                ridges: None,
                wavelength: self.wavelength,
            },
            PatternArg::SelfAffine => TextureSpec::SelfAffine {
                rq,
                hurst: self.hurst.unwrap_or(defaults::HURST),
                rolloff_wavelength: self.rolloff,
                long_cutoff: self.wavelength,
                short_cutoff: self.short_cutoff,
            },
            PatternArg::MourierDimple => {
                let dx = self.dx.unwrap_or(1e-6);
                let dy = self.dy.unwrap_or(dx);
                TextureSpec::MourierDimple {
                    radius: self.radius.unwrap_or(defaults::MOURIER_RADIUS),
                    depth,
                    center_x: self
                        .center_x
                        .unwrap_or(0.5 * (self.nx.max(1) - 1) as f64 * dx),
                    center_y: self
                        .center_y
                        .unwrap_or(0.5 * (self.ny.max(1) - 1) as f64 * dy),
                    truncate: self.truncate,
                }
            }
            PatternArg::Sierpinski => TextureSpec::Sierpinski {
                level: self.level.unwrap_or(defaults::SIERPINSKI_LEVEL),
                depth,
                rq: self.rq,
            },
        }
    }
}

/// Runs `cimt texture`.
pub fn run(args: &TextureArgs) -> anyhow::Result<()> {
    let spec = match (args.pattern, &args.problem) {
        (Some(pattern), _) => args.spec(pattern),
        (None, Some(path)) => cimt::problem::Problem::load(path)?.texture.spec,
        (None, None) => {
            return Err(UsageError("one of --pattern or --problem is required".into()).into());
        }
    };
    // The exported grid's spacing: 64 points per wavelength for the periodic profiles, 1 µm
    // otherwise.
    let dx = args.dx.unwrap_or_else(|| export_grid(&spec).2);
    let dy = args.dy.unwrap_or(dx);
    let surface = spec
        .generate(args.nx, args.ny, dx, dy, args.seed)
        .map_err(as_flag_error)?;
    let sidecar = texture_sidecar(&surface, &spec, args.seed)?;
    cimt::io::write_surface_with_sidecar(&args.output, &surface, &sidecar).map_err(
        |e| match e {
            CimtError::Io { .. } => anyhow::Error::from(UsageError(format!(
                "cannot write -o/--output {}: {e}",
                args.output.display()
            ))),
            CimtError::InvalidParameter { expected, .. } => anyhow::Error::from(UsageError(
                format!("invalid -o/--output {}: {expected}", args.output.display()),
            )),
            other => other.into(),
        },
    )?;
    let sidecar_path = cimt::io::sidecar_path(&args.output);
    let sidecar = cimt::io::read_sidecar(&args.output)
        .with_context(|| format!("reading back the sidecar {}", sidecar_path.display()))?
        .unwrap_or(sidecar);
    if args.json {
        println!("{}", serde_json::to_string(&sidecar)?);
    } else {
        eprintln!(
            "wrote {} ({} x {}, Sq = {:.4e} m) and {}",
            args.output.display(),
            args.nx,
            args.ny,
            sidecar.statistics["sq"].as_f64().unwrap_or(f64::NAN),
            sidecar_path.display()
        );
    }
    Ok(())
}
