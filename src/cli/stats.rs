//! `cimt stats`: ISO 25178-2 areal statistics of a height map file.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use super::UsageError;

/// Arguments of `cimt stats`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct StatsArgs {
    /// Height map (.npy, .csv, .png, .x3p), heights in metres.
    pub file: PathBuf,
    /// Grid spacing, m, where the file (or its sidecar) does not carry it.
    #[arg(long, allow_hyphen_values = true, value_parser = super::flags::map_dx)]
    pub dx: Option<f64>,
    /// Print one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
}

/// The JSON record of `cimt stats --json` (`docs/interface.md` §3).
#[derive(Debug, Serialize)]
struct StatsRecord {
    sq: f64,
    sa: f64,
    ssk: f64,
    sku: f64,
    sp: f64,
    sv: f64,
    sz: f64,
    sdq: f64,
    sdr: f64,
    nx: usize,
    ny: usize,
    dx: f64,
}

/// Runs `cimt stats`.
pub fn run(args: &StatsArgs) -> anyhow::Result<()> {
    if let Some(dx) = args.dx
        && !(dx.is_finite() && dx > 0.0)
    {
        return Err(UsageError(format!(
            "invalid --dx = {dx}: must be a finite spacing > 0 m"
        ))
        .into());
    }
    let surface = cimt::io::read_surface(&args.file, args.dx)?;
    let s = cimt::texture::areal_stats(&surface);
    let rec = StatsRecord {
        sq: s.sq,
        sa: s.sa,
        ssk: s.ssk,
        sku: s.sku,
        sp: s.sp,
        sv: s.sv,
        sz: s.sz,
        sdq: s.sdq,
        sdr: s.sdr,
        nx: surface.nx,
        ny: surface.ny,
        dx: surface.dx,
    };
    if args.json {
        println!("{}", serde_json::to_string(&rec)?);
    } else {
        println!(
            "{} ({} x {}, dx = {:e} m)",
            args.file.display(),
            rec.nx,
            rec.ny,
            rec.dx
        );
        for (name, v, unit) in [
            ("Sq", rec.sq, "m"),
            ("Sa", rec.sa, "m"),
            ("Ssk", rec.ssk, ""),
            ("Sku", rec.sku, ""),
            ("Sp", rec.sp, "m"),
            ("Sv", rec.sv, "m"),
            ("Sz", rec.sz, "m"),
            ("Sdq", rec.sdq, ""),
            ("Sdr", rec.sdr, ""),
        ] {
            println!("  {name:<4} {v:>14.6e} {unit}");
        }
    }
    Ok(())
}
