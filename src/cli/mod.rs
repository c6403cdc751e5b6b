//! The command-line front: clap definitions and the mapping of errors to exit status.
//!
//! Exit status (`docs/interface.md` §1): 0 success, 1 a run that failed or did not converge, 2 bad input
//! (the message names the field or flag and the accepted range).

mod contact;
mod doe;
mod dynamics;
mod ehl;
mod flags;
mod mesh;
mod optimize;
mod simulate;
mod stats;
mod sweep;
mod texture;

use clap::{Parser, Subcommand};

use cimt::CimtError;

/// Top-level command line.
#[derive(Debug, Parser)]
#[command(
    name = "cimt",
    version,
    about = "Laser micro-textures for spur gears: coupled gear dynamics and mixed thermal EHL",
    long_about = None
)]
pub struct Cli {
    /// The subcommand to run.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands of `cimt`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Make a texture map and write it (npy, csv, png, x3p) with a JSON sidecar.
    Texture(Box<texture::TextureArgs>),
    /// ISO 25178-2 areal statistics of a height map.
    Stats(stats::StatsArgs),
    /// Dry elastic contact of a rough height map pressed on a flat.
    Contact(contact::ContactArgs),
    /// Gear pair geometry, points A-E and potential-energy mesh stiffness.
    Mesh(mesh::MeshArgs),
    /// Dry 6-DoF gear dynamics (constant Coulomb friction) to the periodic steady state.
    Dynamics(dynamics::DynamicsArgs),
    /// One lubricated contact (thermal, Ree–Eyring EHL: line, strip or point) at a gear
    /// position or `[contact]`.
    Ehl(ehl::EhlArgs),
    /// The coupled gear–TEHL simulation (Fig. 3): dynamics and mixed thermal EHL iterated
    /// until the mesh force converges.
    Simulate(simulate::SimulateArgs),
    /// A parameter sweep of the coupled simulation (any problem fields over lists or ranges).
    Sweep(sweep::SweepArgs),
    /// Search a plan's design space for the best texture; write best.json, history and maps.
    Optimize(optimize::OptimizeArgs),
    /// Run a plan's design of experiments into results.csv (or `doe merge` shards).
    Doe(doe::DoeArgs),
}

/// An error caused by the user's input: printed as is, exit status 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// A run that completed but failed its goal (e.g. did not converge): exit status 1 after its
/// output has been written.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct RunFailed(pub String);

/// Parses the command line, runs the command and returns the process exit status.
pub fn main() -> i32 {
    let cli = Cli::parse();
    let outcome = match cli.command {
        Command::Texture(args) => texture::run(&args),
        Command::Stats(args) => stats::run(&args),
        Command::Contact(args) => contact::run(&args),
        Command::Mesh(args) => mesh::run(&args),
        Command::Dynamics(args) => dynamics::run(&args),
        Command::Ehl(args) => ehl::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Optimize(args) => optimize::run(&args),
        Command::Doe(args) => doe::run(&args),
    };
    match outcome {
        Ok(()) => 0,
        Err(err) => {
            eprintln!("error: {err:#}");
            exit_status(&err)
        }
    }
}

/// The exit status for an error: 2 for bad input, 1 otherwise.
pub fn exit_status(err: &anyhow::Error) -> i32 {
    for cause in err.chain() {
        if cause.downcast_ref::<UsageError>().is_some() {
            return 2;
        }
        if let Some(e) = cause.downcast_ref::<CimtError>() {
            return if e.is_user_input() { 2 } else { 1 };
        }
    }
    1
}

/// Loads and validates a problem file; a path that is not an existing file is bad input.
pub fn load_problem(path: &std::path::Path) -> anyhow::Result<cimt::problem::Problem> {
    if !path.is_file() {
        return Err(UsageError(format!(
            "cannot read the problem file {}: not an existing file",
            path.display()
        ))
        .into());
    }
    Ok(cimt::problem::Problem::load(path)?)
}

/// Creates the output directory `-o DIR` (and its parents); failing to is bad input.
pub fn create_output(dir: &std::path::Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)
        .map_err(|e| UsageError(format!("cannot create -o/--output {}: {e}", dir.display())).into())
}

/// Rewrites a library parameter error so that it names the command-line flag instead of the
/// file key (`wavelength` -> `--wavelength`), for commands whose parameters come from flags.
pub fn as_flag_error(err: CimtError) -> anyhow::Error {
    match err {
        CimtError::InvalidParameter {
            field,
            value,
            expected,
        } => {
            let key = field.rsplit('.').next().unwrap_or(&field);
            let flag = format!("--{}", key.replace('_', "-"));
            UsageError(format!("invalid {flag} = {value}: {expected}")).into()
        }
        other => other.into(),
    }
}
