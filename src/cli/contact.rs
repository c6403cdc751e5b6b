//! `cimt contact`: dry elastic contact of a rough height map on a flat.

use std::path::PathBuf;

use clap::Args;

use super::RunFailed;

/// Arguments of `cimt contact`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct ContactArgs {
    /// Height map (.npy, .csv, .png, .x3p), heights in metres.
    pub file: PathBuf,
    /// Grid spacing, m, where the file (or its sidecar) does not carry it.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::map_dx)]
    pub dx: Option<f64>,
    /// Young's modulus of body 1 (and of body 2 unless --modulus2 is given), Pa.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::modulus)]
    pub modulus: f64,
    /// Poisson's ratio of body 1 (and of body 2 unless --poisson2 is given).
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::poisson)]
    pub poisson: f64,
    /// Young's modulus of body 2, Pa.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::modulus2)]
    pub modulus2: Option<f64>,
    /// Poisson's ratio of body 2.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::poisson2)]
    pub poisson2: Option<f64>,
    /// Prescribed mean (nominal) pressure over the map, Pa.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::pressure)]
    pub pressure: f64,
    /// Treat the map as one period in both directions (default: an isolated patch).
    #[arg(long)]
    pub periodic: bool,
    /// Relative tolerance on the complementarity residual.
    #[arg(long, allow_hyphen_values = true, default_value_t = 1e-8, value_parser = super::flags::contact_tolerance)]
    pub tolerance: f64,
    /// Print one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
}

/// Runs `cimt contact`.
pub fn run(args: &ContactArgs) -> anyhow::Result<()> {
    // Every numeric flag was range-checked by its parser (flags.rs); the second body's
    // modulus and ratio default to the first's.
    let e2 = args.modulus2.unwrap_or(args.modulus);
    let nu2 = args.poisson2.unwrap_or(args.poisson);
    let surface = cimt::io::read_surface(&args.file, args.dx)?;
    let summary = cimt::contact::dry_contact_of_map(
        &surface,
        args.modulus,
        args.poisson,
        e2,
        nu2,
        args.pressure,
        args.periodic,
        args.tolerance,
    )?;
    if args.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        eprintln!(
            "contact area fraction {:.4}, mean gap {:.4e} m, max pressure {:.4e} Pa, \
             {} iterations, residual {:.2e}",
            summary.contact_area_fraction,
            summary.mean_gap,
            summary.max_pressure,
            summary.iterations,
            summary.residual
        );
    }
    if !summary.converged {
        return Err(RunFailed(format!(
            "the contact solver did not converge: residual {:.3e} after {} iterations",
            summary.residual, summary.iterations
        ))
        .into());
    }
    Ok(())
}
