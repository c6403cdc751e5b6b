//! `cimt mesh`: gear pair geometry, points A–E and potential-energy mesh stiffness.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;

use cimt::gear::{GearPair, MeshReport};
use cimt::problem::{Problem, STIFFNESS_TABLE_POINTS};

/// Arguments of `cimt mesh`.
#[derive(Debug, Args)]
pub struct MeshArgs {
    /// Problem file (TOML) with `[gear]`, `[material]` and `[operating]`.
    pub problem: PathBuf,
    /// Print the report as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
    /// Write the stiffness over one mesh period (angle, s, k1, k2, k_mesh) to this CSV file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Samples over one mesh period in the CSV.
    #[arg(long, default_value_t = 200, allow_hyphen_values = true, value_parser = super::flags::samples)]
    pub samples: usize,
}

/// Runs `cimt mesh`.
pub fn run(args: &MeshArgs) -> anyhow::Result<()> {
    let problem = Problem::load(&args.problem)?;
    let pair = GearPair::new(problem.gear_pair_spec()?)?;
    let rpm = problem.operating()?.speed_rpm;
    let (report, rows) = MeshReport::compute(
        &pair,
        rpm,
        cimt::gear::mesh_stiffness::DEFAULT_QUADRATURE_POINTS,
        STIFFNESS_TABLE_POINTS,
        args.samples.max(2),
    );
    if let Some(path) = &args.csv {
        let table: Vec<Vec<f64>> = rows
            .iter()
            .map(|r| vec![r.angle, r.s, r.k1, r.k2, r.k_mesh])
            .collect();
        cimt::io::table::write_table_csv(path, &["angle", "s", "k1", "k2", "k_mesh"], &table)
            .with_context(|| format!("writing --csv {}", path.display()))?;
    }
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        let st = &report.stiffness;
        println!(
            "centre distance {:.4} mm, contact ratio {:.4}, base pitch {:.4} mm, path of contact {:.4} mm",
            report.center_distance * 1e3,
            report.contact_ratio,
            report.base_pitch * 1e3,
            report.path_of_contact * 1e3
        );
        println!(
            "mesh stiffness: mean {:.4e} N/m (min {:.4e}, max {:.4e}); single pair {:.4e}..{:.4e} N/m",
            st.mesh_mean, st.mesh_min, st.mesh_max, st.single_min, st.single_max
        );
    }
    Ok(())
}
