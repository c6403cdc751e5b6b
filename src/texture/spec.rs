//! [`TextureSpec`]: which texture to generate and with what parameters.
//!
//! This is the shape of the `[texture]` section of a problem file and of the `cimt texture`
//! flags. Lengths are metres, angles degrees (`_deg`). Parameters with `Option` have documented
//! defaults applied by the generator.

use serde::{Deserialize, Serialize};

/// Arrangement of the features of a parametric texture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// Features on a square lattice.
    #[default]
    Square,
    /// Features on a hexagonal (triangular) lattice.
    Hexagonal,
}

/// Cross-section of a dimple.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum DimpleProfile {
    /// Flat bottom at the full depth.
    Flat,
    /// Spherical cap.
    #[default]
    Spherical,
    /// Cone, deepest at the centre.
    Conical,
}

/// A texture and its parameters. Serialized with a `pattern` tag, e.g. `pattern = "sine"`.
///
/// `rq` is the target RMS height Sq, m: where it is given the generated map is scaled to it
/// exactly (relative 1e-12); for the parametric patterns it is optional and, when absent, the
/// stated `depth` is kept.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "pattern", rename_all = "kebab-case", deny_unknown_fields)]
pub enum TextureSpec {
    /// No texture (a smooth surface).
    Smooth,
    /// The paper's Case 1: Gaussian random heights whose autocorrelation length is tied to the
    /// wavelength (see the generator for the exact definition).
    Random {
        /// RMS height, m.
        rq: f64,
        /// Wavelength L, m.
        wavelength: f64,
    },
    /// The paper's Case 2: sinusoid of period L along x.
    Sine {
        /// RMS height, m.
        rq: f64,
        /// Period L, m.
        wavelength: f64,
    },
    /// The paper's Case 3: periodic semi-ellipse bumps of period L along x.
    SemiEllipse {
        /// RMS height, m.
        rq: f64,
        /// Period L, m.
        wavelength: f64,
    },
    /// Circular laser dimples.
    Dimples {
        /// Dimple diameter, m.
        diameter: f64,
        /// Dimple depth, m.
        depth: f64,
        /// Area density: dimpled area over total area, (0, 0.9).
        density: f64,
        /// Lattice.
        #[serde(default)]
        layout: Layout,
        /// Cross-section.
        #[serde(default)]
        profile: DimpleProfile,
        /// Optional target RMS height, m (overrides `depth` by scaling).
        #[serde(default)]
        rq: Option<f64>,
    },
    /// Elliptic laser dimples.
    EllipticDimples {
        /// Axis of the ellipse along its own major direction, m.
        major: f64,
        /// Minor axis, m.
        minor: f64,
        /// Angle of the major axis from x, degrees.
        #[serde(default)]
        angle_deg: f64,
        /// Depth, m.
        depth: f64,
        /// Area density, (0, 0.9).
        density: f64,
        /// Lattice.
        #[serde(default)]
        layout: Layout,
        /// Cross-section.
        #[serde(default)]
        profile: DimpleProfile,
        /// Optional target RMS height, m.
        #[serde(default)]
        rq: Option<f64>,
    },
    /// Straight grooves.
    Grooves {
        /// Groove width, m.
        width: f64,
        /// Groove depth, m.
        depth: f64,
        /// Groove pitch (centre to centre), m.
        pitch: f64,
        /// Angle of the grooves from the y axis, degrees (0: grooves across the rolling
        /// direction).
        #[serde(default)]
        angle_deg: f64,
        /// Optional target RMS height, m.
        #[serde(default)]
        rq: Option<f64>,
    },
    /// Chevron (herring-bone) grooves.
    Chevrons {
        /// Groove width, m.
        width: f64,
        /// Groove depth, m.
        depth: f64,
        /// Pitch along x, m.
        pitch: f64,
        /// Half-angle of the chevron arms from the y axis, degrees.
        #[serde(default = "default_chevron_angle")]
        angle_deg: f64,
        /// Optional target RMS height, m.
        #[serde(default)]
        rq: Option<f64>,
    },
    /// Weierstrass–Mandelbrot fractal (Yan & Komvopoulos 1998, 2-D).
    FractalWm {
        /// RMS height, m.
        rq: f64,
        /// Fractal dimension D, (2, 3).
        fractal_dimension: f64,
        /// Frequency density gamma (default 1.5).
        #[serde(default)]
        gamma: Option<f64>,
        /// Number of superposed ridges M (default 10).
        #[serde(default)]
        ridges: Option<usize>,
        /// Longest wavelength L of the series, m (default: the map's length).
        #[serde(default)]
        wavelength: Option<f64>,
    },
    /// Self-affine random surface from a power spectrum with roll-off.
    SelfAffine {
        /// RMS height, m.
        rq: f64,
        /// Hurst exponent H, (0, 1].
        hurst: f64,
        /// Roll-off wavelength (PSD flat above it), m (default: the long cut-off).
        #[serde(default)]
        rolloff_wavelength: Option<f64>,
        /// Long cut-off wavelength, m (default: the map's length).
        #[serde(default)]
        long_cutoff: Option<f64>,
        /// Short cut-off wavelength, m (default: two grid steps).
        #[serde(default)]
        short_cutoff: Option<f64>,
    },
    /// Sierpinski carpet of pits.
    Sierpinski {
        /// Carpet level (iterations), 1..=6.
        level: u32,
        /// Pit depth, m.
        depth: f64,
        /// Optional target RMS height, m.
        #[serde(default)]
        rq: Option<f64>,
    },
    /// One dimple of the profile of Mourier et al. (Tribol. Int. 39, 2006, 1745): depth
    /// `d cos(pi s / 2) exp(-2 s^2)` below the plateau, `s = r / (1.2 R)`, `r` the distance
    /// from the centre; without `truncate` the expression is used everywhere (for `s > 1` it
    /// is a raised rim of up to 0.01735 d at `s = 1.2`, as the published reproduction uses it),
    /// with it the map is 0 beyond `s = 1`. The centre is in the coordinates of the map's
    /// user: a contact's x and y (`cimt ehl`: the Hertzian centre at 0, the inlet at negative
    /// x; in a moving window the flank coordinate at t = 0, which then moves with its
    /// flank).
    MourierDimple {
        /// Dimple radius R, m (the recess ends at 1.2 R).
        radius: f64,
        /// Depth d at the centre, m.
        depth: f64,
        /// Centre x at t = 0, m.
        center_x: f64,
        /// Centre y, m.
        #[serde(default)]
        center_y: f64,
        /// Zero beyond `r = 1.2 R` (no rim).
        #[serde(default)]
        truncate: bool,
    },
}

fn default_chevron_angle() -> f64 {
    30.0
}
