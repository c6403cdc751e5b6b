//! Default texture parameters of `cimt texture --pattern` (stated in its `--help`), for the
//! flags not given. Lengths in m, angles in degrees.

/// RMS height Sq, m.
pub const RQ: f64 = 1e-6;
/// Wavelength (period, or correlation wavelength for random), m.
pub const WAVELENGTH: f64 = 20e-6;
/// Feature depth, m.
pub const DEPTH: f64 = 2e-6;
/// Area density of dimples, 1.
pub const DENSITY: f64 = 0.2;
/// Dimple diameter, m.
pub const DIAMETER: f64 = 50e-6;
/// Elliptic dimple major axis, m.
pub const MAJOR: f64 = 80e-6;
/// Elliptic dimple minor axis, m.
pub const MINOR: f64 = 40e-6;
/// Groove width, m.
pub const WIDTH: f64 = 20e-6;
/// Groove pitch, m.
pub const PITCH: f64 = 100e-6;
/// Feature angle of dimples and grooves, degrees.
pub const ANGLE_DEG: f64 = 0.0;
/// Half-angle of chevrons, degrees.
pub const CHEVRON_ANGLE_DEG: f64 = 30.0;
/// Fractal dimension D of the Weierstrass–Mandelbrot surface, 1.
pub const FRACTAL_DIMENSION: f64 = 2.4;
/// Hurst exponent of the self-affine surface, 1.
pub const HURST: f64 = 0.8;
/// Sierpinski carpet level.
pub const SIERPINSKI_LEVEL: u32 = 3;
/// Radius R of the Mourier et al. (2006) dimple (the shallow dimple of that experiment), m.
pub const MOURIER_RADIUS: f64 = 15.5e-6;
