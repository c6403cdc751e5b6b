//! `cimt sweep`: a small sweep through the binary, bad plans, and the shipped sweep files.

use std::path::Path;
use std::process::Command;

use cimt::coupled::sweep::SweepPlan;

fn cimt() -> Command {
    Command::new(env!("CARGO_BIN_EXE_cimt"))
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// `cimt sweep --quiet` over the torques `values` (a TOML list body) of the smooth paper case
/// on a quick grid (128 nodes, 6 positions, 1000 steps a mesh period) with `solver_extra`
/// appended to its `[solver]` section: the temporary directory, the output directory and
/// the process output.
fn quick_torque_sweep(
    solver_extra: &str,
    values: &str,
) -> (tempfile::TempDir, std::path::PathBuf, std::process::Output) {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(root().join("problems/paper-smooth.toml"))
        .unwrap()
        .replace(
            "coupling_tolerance = 1.0e-5",
            &format!(
                "coupling_tolerance = 1.0e-5\nnx = 128\nehl_positions = 6\nsteps_per_mesh_period = 1000{solver_extra}"
            ),
        );
    std::fs::write(dir.path().join("base.toml"), base).unwrap();
    let plan = dir.path().join("sweep.toml");
    std::fs::write(
        &plan,
        format!(
            "problem = \"base.toml\"\n[[field]]\nname = \"operating.torque\"\nvalues = [{values}]\n"
        ),
    )
    .unwrap();
    let out_dir = dir.path().join("o");
    let out = cimt()
        .arg("sweep")
        .arg(&plan)
        .arg("-o")
        .arg(&out_dir)
        .arg("--quiet")
        .output()
        .unwrap();
    (dir, out_dir, out)
}

/// The smooth paper case (6 positions, 128 nodes, 1000 RK4 steps per mesh period) at 400 and
/// 600 N m: two converged rows, and the mean mesh force follows the torque (its ratio within
/// 2 % of 600/400).
#[test]
fn torque_sweep_writes_one_converged_row_per_point() {
    let (_dir, out_dir, out) = quick_torque_sweep("", "400.0, 600.0");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(out_dir.join("results.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0][col("index")], "0");
    assert_eq!(rows[1][col("operating.torque")], "600.0");
    for r in &rows {
        assert_eq!(r[col("converged")], "true");
        // The point's grid: here the stated `[solver] nx`.
        assert_eq!(r[col("nodes")], "128");
    }
    let f = |k: usize| rows[k][col("dmf_mean")].parse::<f64>().unwrap();
    assert!((f(1) / f(0) - 1.5).abs() < 0.03, "{} {}", f(0), f(1));
    assert!(out_dir.join("sweep_mean_friction.svg").is_file());
}

/// A point whose run does not converge (here: one coupling pass allowed) exits 1 and says
/// why in its row's `error` column, not only `converged = false`.
#[test]
fn an_unconverged_sweep_point_says_why_in_its_row() {
    let (_dir, out_dir, out) = quick_torque_sweep("\nmax_iterations = 1", "500.0");
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut reader = csv::Reader::from_path(out_dir.join("results.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 1);
    let cell = |n: &str| &rows[0][header.iter().position(|h| h == n).unwrap()];
    assert_eq!(cell("converged"), "false");
    assert!(
        cell("error").starts_with(
            "not converged: the coupling residual stayed above 1.0e-5 after 1 iterations"
        ),
        "error cell: {:?}",
        cell("error")
    );
}

/// A misspelt field and an empty range exit 2 naming them.
#[test]
fn bad_sweep_plans_exit_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    for (text, needle) in [
        (
            "problem = \"PAPER\"\n[[field]]\nname = \"texture.wavelenght\"\nvalues = [1e-5]\n",
            "wavelenght",
        ),
        (
            "problem = \"PAPER\"\n[[field]]\nname = \"texture.wavelength\"\nrange = { from = 1e-5, to = 2e-5, steps = 1 }\n",
            "field[0].range.steps",
        ),
    ] {
        let plan = dir.path().join("bad.toml");
        let paper = root().join("problems/paper-case.toml");
        std::fs::write(&plan, text.replace("PAPER", paper.to_str().unwrap())).unwrap();
        let out = cimt()
            .arg("sweep")
            .arg(&plan)
            .arg("-o")
            .arg(dir.path().join("o"))
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(needle), "{stderr}");
    }
}

/// Every shipped sweep parses and every point's problem validates.
#[test]
fn shipped_sweeps_load() {
    let mut n = 0;
    for entry in std::fs::read_dir(root().join("problems/sweeps")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let plan = SweepPlan::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(!plan.points().is_empty());
            n += 1;
        }
    }
    assert_eq!(n, 3);
}
