//! clap value parsers of every numeric flag: each checks the flag's text against its entry of
//! the library's range table ([`cimt::problem::check_flag`]), so a bad value stops the command
//! line parse with exit status 2 and a message naming the flag, the value and the accepted
//! range, before anything is read or allocated.
//!
//! A flag that overrides a problem-file field uses that field's entry (`--nx` -> `solver.nx`);
//! the others use their [`cimt::problem::FLAG_RANGES`] entry.

use cimt::CimtError;
use cimt::problem::{check_flag, check_flag_count};

type Parsed<T> = Result<T, CimtError>;

/// A count flag as `usize` (every count bound is far below `usize::MAX` on 64-bit targets).
fn usize_flag(flag: &str, key: &str, text: &str) -> Parsed<usize> {
    let n = check_flag_count(flag, key, text)?;
    usize::try_from(n).map_err(|_| CimtError::invalid(flag, text, "exceeds this platform's usize"))
}

/// Declares one value parser per flag: `name(flag, key) -> type`.
macro_rules! flags {
    ($($(#[$doc:meta])* $name:ident($flag:literal, $key:literal) -> $kind:ident;)*) => {
        $( $(#[$doc])* pub fn $name(text: &str) -> Parsed<flags!(@type $kind)> {
            flags!(@parse $kind, $flag, $key, text)
        } )*
    };
    (@type real) => { f64 };
    (@type count) => { usize };
    (@type seed) => { u64 };
    (@type level) => { u32 };
    (@parse real, $flag:literal, $key:literal, $text:ident) => { check_flag($flag, $key, $text) };
    (@parse count, $flag:literal, $key:literal, $text:ident) => { usize_flag($flag, $key, $text) };
    (@parse seed, $flag:literal, $key:literal, $text:ident) => {
        check_flag_count($flag, $key, $text)
    };
    (@parse level, $flag:literal, $key:literal, $text:ident) => {
        // texture.level is at most 6.
        check_flag_count($flag, $key, $text).map(|n| n as u32)
    };
}

flags! {
    // Height maps: cimt texture, stats, contact.
    /// `--nx` of a height map: nodes along x.
    map_nx("--nx", "map.nx") -> count;
    /// `--ny` of a height map: nodes along y.
    map_ny("--ny", "map.ny") -> count;
    /// `--dx` of a height map: grid spacing along x, m.
    map_dx("--dx", "map.dx") -> real;
    /// `--dy` of a height map: grid spacing along y, m.
    map_dy("--dy", "map.dy") -> real;
    // cimt texture: the generator parameters are the `[texture]` fields.
    /// `--rq`: RMS height, m.
    rq("--rq", "texture.rq") -> real;
    /// `--wavelength`, m.
    wavelength("--wavelength", "texture.wavelength") -> real;
    /// `--depth`, m.
    depth("--depth", "texture.depth") -> real;
    /// `--diameter`, m.
    diameter("--diameter", "texture.diameter") -> real;
    /// `--density`: dimple area density.
    density("--density", "texture.density") -> real;
    /// `--major`, m.
    major("--major", "texture.major") -> real;
    /// `--minor`, m.
    minor("--minor", "texture.minor") -> real;
    /// `--width`, m.
    width("--width", "texture.width") -> real;
    /// `--pitch`, m.
    pitch("--pitch", "texture.pitch") -> real;
    /// `--angle-deg`, degrees.
    angle_deg("--angle-deg", "texture.angle_deg") -> real;
    /// `--fractal-dimension`.
    fractal_dimension("--fractal-dimension", "texture.fractal_dimension") -> real;
    /// `--hurst`.
    hurst("--hurst", "texture.hurst") -> real;
    /// `--short-cutoff`, m.
    short_cutoff("--short-cutoff", "texture.short_cutoff") -> real;
    /// `--rolloff`, m.
    rolloff("--rolloff", "texture.rolloff_wavelength") -> real;
    /// `--radius` of the Mourier dimple, m.
    radius("--radius", "texture.radius") -> real;
    /// `--center-x` of the Mourier dimple, m.
    center_x("--center-x", "texture.center_x") -> real;
    /// `--center-y` of the Mourier dimple, m.
    center_y("--center-y", "texture.center_y") -> real;
    /// `--level` of the Sierpinski carpet.
    level("--level", "texture.level") -> level;
    /// `--seed` of random textures.
    seed("--seed", "run.seed") -> seed;
    // cimt contact.
    /// `--modulus`, Pa.
    modulus("--modulus", "dry_contact.modulus") -> real;
    /// `--modulus2`, Pa.
    modulus2("--modulus2", "dry_contact.modulus") -> real;
    /// `--poisson`.
    poisson("--poisson", "dry_contact.poisson_ratio") -> real;
    /// `--poisson2`.
    poisson2("--poisson2", "dry_contact.poisson_ratio") -> real;
    /// `--pressure`, Pa.
    pressure("--pressure", "dry_contact.pressure") -> real;
    /// `--tolerance` of the dry-contact solver.
    contact_tolerance("--tolerance", "dry_contact.tolerance") -> real;
    // cimt mesh, dynamics.
    /// `--samples` over one mesh period.
    samples("--samples", "mesh_report.samples") -> count;
    /// `--mu`: dry Coulomb friction coefficient.
    mu("--mu", "dry_dynamics.mu") -> real;
    // cimt ehl, simulate: overrides of `[solver]` fields.
    /// `--nx` of a TEHL solve (`solver.nx`).
    solver_nx("--nx", "solver.nx") -> count;
    /// `--ny` of a TEHL solve (`solver.ny`).
    solver_ny("--ny", "solver.ny") -> count;
    /// `--max-iterations` of `cimt ehl`: Newton iterations per grid level.
    newton_max_iterations("--max-iterations", "newton.max_iterations") -> count;
    /// `--positions` of `cimt simulate` (`solver.ehl_positions`).
    positions("--positions", "solver.ehl_positions") -> count;
    /// `--max-iterations` of `cimt simulate`: coupling iterations (`solver.max_iterations`).
    coupling_max_iterations("--max-iterations", "solver.max_iterations") -> count;
    /// `--threads` of `cimt simulate`.
    threads("--threads", "run.threads") -> count;
    /// `--jobs` of `cimt sweep`.
    jobs("--jobs", "run.jobs") -> count;
}

/// `cimt ehl --at`: a position in m is checked against `gear_position.at` (finite, within the
/// largest path of contact; the run then checks the problem's own [s_A, s_E]); any other text
/// (A to E, or a typo that the run reports with the problem's path) is kept as given.
pub fn at(text: &str) -> Parsed<String> {
    if text.trim().parse::<f64>().is_ok() {
        check_flag("--at", "gear_position.at", text)?;
    }
    Ok(text.to_string())
}

/// `cimt doe --shard K/N` (1 <= K <= N), kept as given.
pub fn shard(text: &str) -> Parsed<String> {
    cimt::optimize::runner::Shard::parse(text)?;
    Ok(text.to_string())
}
