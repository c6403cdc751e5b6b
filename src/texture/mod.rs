//! Surface textures: the [`Surface`] height map, its generators and its areal statistics.
//!
//! * [`TextureSpec::generate`] makes a [`Surface`] from a [`TextureSpec`] on a grid, with a seed
//!   (conventions and defaults: module `generate`; the paper's Cases 1–3: [`profiles`];
//!   dimples, grooves and chevrons: [`parametric`]; fractal textures: [`fractal`]).
//! * [`defaults`]: the parameters `cimt texture` uses for flags not given.
//! * [`layout`]: the features of a dimple or groove texture in real dimensions (what a laser
//!   marks), listed in a rectangle of the map.
//! * [`areal_stats`] gives the ISO 25178-2 parameters Sq, Sa, Ssk, Sku, Sp, Sv, Sz, Sdq, Sdr.

pub mod defaults;
mod fft2;
pub mod fractal;
mod generate;
pub mod layout;
pub mod parametric;
pub mod profiles;
mod spec;
pub mod stats;
mod surface;

pub use generate::{
    HeightScale, MAX_POINTS, MapGrid, WM_DEFAULT_GAMMA, WM_DEFAULT_RIDGES,
    pattern_is_two_dimensional,
};
pub use parametric::{dimple_lattice_spacing, max_dimple_density};
pub use profiles::random_correlation_length;
pub use spec::{DimpleProfile, Layout, TextureSpec};
pub use stats::{ArealStats, areal_stats, gradients};
pub use surface::Surface;
