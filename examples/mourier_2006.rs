//! Runs the transient point-contact solver on the Mourier et al. (2006) single-dimple case and
//! compares the centre-line film with the measured and simulated profiles of
//! `data/mourier-2006/` by the case's protocol. Writes `OUT/summary.json` (a list of rows
//! `{"group", "form", "snapshot", "dimple_x_um", "film_rms_nm", "film_bias_nm",
//! "pressure_rms_mpa"}`), `OUT/snapshots.json` (the whole comparison of each snapshot),
//! `OUT/runs.json` (one entry per run), one SVG and CSV per snapshot and `OUT/README.md`
//! (the table).
//!
//! `cargo run --release --example mourier_2006 -- [--nodes 129] [--out docs/mourier-2006]`
//!
//! The runs (one per group and dimple form) march side by side, one per rayon thread
//! (`RAYON_NUM_THREADS` to limit them); their results do not depend on the order.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use cimt::io::plot::{LinePlot, line_plot_svg};
use cimt::lubrication::area::Cavitation;
use cimt::lubrication::line::CouetteScheme;
use cimt::lubrication::mourier2006::{
    self, CentreLine, FilmComparison, RunSettings, compare_film, compare_pressure, interpolate,
    load_case, plateau, read_profile,
};
use rayon::prelude::*;

#[derive(serde::Serialize)]
struct SnapshotResult {
    group: String,
    form: &'static str,
    snapshot: usize,
    dimple_x_um: f64,
    film: FilmComparison,
    pressure_rms_mpa: Option<f64>,
}

/// One row of `summary.json`: a snapshot's film and pressure against its data, in nm and
/// MPa (`pressure_rms_mpa` null for the measured groups, which have no pressure).
#[derive(serde::Serialize)]
struct SummaryRow {
    group: String,
    form: &'static str,
    snapshot: usize,
    dimple_x_um: f64,
    film_rms_nm: f64,
    film_bias_nm: f64,
    pressure_rms_mpa: Option<f64>,
}

impl SummaryRow {
    fn of(s: &SnapshotResult) -> Self {
        SummaryRow {
            group: s.group.clone(),
            form: s.form,
            snapshot: s.snapshot,
            dimple_x_um: s.dimple_x_um,
            film_rms_nm: s.film.rms * 1e9,
            film_bias_nm: s.film.bias * 1e9,
            pressure_rms_mpa: s.pressure_rms_mpa,
        }
    }
}

#[derive(serde::Serialize)]
struct RunResult {
    group: String,
    form: &'static str,
    nodes: usize,
    steps: usize,
    seconds: f64,
    converged: bool,
    mass_balance_error: f64,
    plateau_nm: f64,
    centre_line_outlet_min_nm: f64,
}

fn main() -> anyhow::Result<()> {
    let mut nodes = 129usize;
    let mut out = PathBuf::from("docs/mourier-2006");
    let mut only: Option<String> = None;
    let mut only_form: Option<String> = None;
    let mut cavitation = Cavitation::Reynolds;
    let mut couette = CouetteScheme::SecondOrder;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--nodes" => nodes = args.next().unwrap_or_default().parse()?,
            "--out" => out = PathBuf::from(args.next().unwrap_or_default()),
            "--group" => only = args.next(),
            "--form" => only_form = args.next(),
            "--jfo" => cavitation = Cavitation::MassConserving,
            "--first-order" => couette = CouetteScheme::FirstOrder,
            "--limited" => couette = CouetteScheme::Limited,
            other => {
                anyhow::bail!(
                    "unknown argument {other} (use --nodes N, --out DIR, --group ID, --form rim|cut, \
                     --jfo, --first-order, --limited)"
                )
            }
        }
    }
    std::fs::create_dir_all(&out)?;
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/mourier-2006");
    let groups = load_case(&data)?;
    // One march per (group, form); the marches are independent and single-threaded, so
    // they run side by side (rayon, one per core), and the comparisons follow in order.
    let mut jobs = Vec::new();
    for g in groups
        .iter()
        .filter(|g| only.as_ref().is_none_or(|id| &g.id == id))
    {
        let forms: &[(&'static str, bool)] = if g.measured {
            &[("rim", false), ("cut", true)]
        } else {
            &[("rim", false)]
        };
        for &(form, cut) in forms
            .iter()
            .filter(|(f, _)| only_form.as_ref().is_none_or(|o| o == f))
        {
            jobs.push((g, form, cut));
        }
    }
    let started = std::time::Instant::now();
    let marches: Vec<anyhow::Result<CentreLine>> = jobs
        .par_iter()
        .map(|&(g, form, cut)| {
            let settings = RunSettings {
                nodes,
                cut,
                cavitation,
                couette,
            };
            let last = g
                .snapshots
                .iter()
                .map(|s| s.dimple_x)
                .fold(f64::NEG_INFINITY, f64::max);
            eprintln!("{} ({form}): marching {nodes}^2 ...", g.id);
            let hist = mourier2006::run_group(g, &settings, last + 5e-6, |k, n| {
                if k % 25 == 0 || k == n {
                    eprintln!("  {} ({form}): step {k}/{n}", g.id);
                }
            })?;
            Ok(hist)
        })
        .collect();
    let wall_seconds = started.elapsed().as_secs_f64();
    let threads = rayon::current_num_threads();
    let mut snaps = Vec::new();
    let mut runs = Vec::new();
    for (&(g, form, _), hist) in jobs.iter().zip(marches) {
        let hist = hist?;
        let a = mourier2006::contact(g.u_mean, g.srr).hertz_scales()?.0;
        let outlet = hist.film[0]
            .iter()
            .zip(&hist.x)
            .filter(|(_, x)| **x > 0.5 * a && **x < 1.2 * a)
            .fold(f64::INFINITY, |m, (h, _)| m.min(*h));
        runs.push(RunResult {
            group: g.id.clone(),
            form,
            nodes,
            steps: hist.dimple_x.len() - 1,
            seconds: hist.seconds,
            converged: hist.converged,
            mass_balance_error: hist.mass_balance_error,
            plateau_nm: plateau(&hist.x, &hist.film[0], a) * 1e9,
            centre_line_outlet_min_nm: outlet * 1e9,
        });
        for s in &g.snapshots {
            snaps.push(compare_snapshot(g, form, s, &hist, &out)?);
        }
    }
    // summary.json: one row per compared snapshot, the numbers a script reads first; the
    // whole comparison (alignment, clipping) in snapshots.json, the runs in runs.json.
    let rows: Vec<SummaryRow> = snaps.iter().map(SummaryRow::of).collect();
    std::fs::write(
        out.join("summary.json"),
        serde_json::to_string_pretty(&rows)?,
    )?;
    std::fs::write(
        out.join("snapshots.json"),
        serde_json::to_string_pretty(&serde_json::json!({ "nodes": nodes, "snapshots": snaps }))?,
    )?;
    std::fs::write(
        out.join("runs.json"),
        serde_json::to_string_pretty(&serde_json::json!({
            "nodes": nodes,
            "wall_seconds": wall_seconds,
            "threads": threads,
            "runs": runs
        }))?,
    )?;
    std::fs::write(
        out.join("README.md"),
        report(
            &runs,
            &snaps,
            nodes,
            cavitation,
            couette,
            (wall_seconds, threads),
        ),
    )?;
    eprintln!("wrote {}", out.display());
    Ok(())
}

fn compare_snapshot(
    g: &mourier2006::Group,
    form: &'static str,
    s: &mourier2006::Snapshot,
    hist: &CentreLine,
    out: &Path,
) -> anyhow::Result<SnapshotResult> {
    let (h, p) = hist
        .at(s.dimple_x)
        .ok_or_else(|| anyhow::anyhow!("snapshot {} outside the run", s.number))?;
    let (dx, dh) = read_profile(&s.film_file, 1e-9)?;
    let film = compare_film(&hist.x, &h, &dx, &dh);
    let pressure = match &s.pressure_file {
        Some(f) => {
            let (px, pp) = read_profile(f, 1e6)?;
            Some(compare_pressure(&hist.x, &p, &px, &pp) / 1e6)
        }
        None => None,
    };
    // Plot over the digitised range: the solver film and the data (linear between points).
    let (lo, hi) = (dx[0], dx[dx.len() - 1]);
    let xs: Vec<f64> = hist
        .x
        .iter()
        .cloned()
        .filter(|x| *x >= lo - 20e-6 && *x <= hi + 20e-6)
        .collect();
    let solver: Vec<f64> = xs
        .iter()
        .map(|&x| interpolate(&hist.x, &h, x) * 1e9)
        .collect();
    let digitised: Vec<f64> = xs
        .iter()
        .map(|&x| {
            if x < lo || x > hi {
                f64::NAN
            } else {
                interpolate(&dx, &dh, x) * 1e9
            }
        })
        .collect();
    let kind = if g.measured {
        "measured"
    } else {
        "Mourier simulation"
    };
    let plot = LinePlot::new(
        format!(
            "{} ({form}) snapshot {}: dimple at {:.1} µm",
            g.id,
            s.number,
            s.dimple_x * 1e6
        ),
        "x, µm",
        "film on y = 0, nm",
        xs.iter().map(|x| x * 1e6).collect(),
    )
    .with_series("cimt", solver)
    .with_series(
        format!("{kind} (digitised, linear between points)"),
        digitised,
    );
    line_plot_svg(
        &out.join(format!("{}-{form}-{}.svg", g.id, s.number)),
        &plot,
    )?;
    let mut csv = String::from("x_um,film_nm,pressure_mpa\n");
    for ((x, hh), pp) in hist.x.iter().zip(&h).zip(&p) {
        let _ = writeln!(csv, "{:.4},{:.3},{:.4}", x * 1e6, hh * 1e9, pp / 1e6);
    }
    std::fs::write(out.join(format!("{}-{form}-{}.csv", g.id, s.number)), csv)?;
    Ok(SnapshotResult {
        group: g.id.clone(),
        form,
        snapshot: s.number,
        dimple_x_um: s.dimple_x * 1e6,
        film,
        pressure_rms_mpa: pressure,
    })
}

fn report(
    runs: &[RunResult],
    snaps: &[SnapshotResult],
    nodes: usize,
    cavitation: Cavitation,
    couette: CouetteScheme,
    (wall_seconds, threads): (f64, usize),
) -> String {
    let (flag, cav) = match cavitation {
        Cavitation::Reynolds => (
            "",
            "Reynolds (Christopherson) cavitation (p >= 0; not mass-conserving JFO as in the \
             reproduction)",
        ),
        Cavitation::MassConserving => (" --jfo", "mass-conserving JFO cavitation"),
    };
    let (flag2, scheme) = match couette {
        CouetteScheme::FirstOrder => (" --first-order", "first-order"),
        CouetteScheme::SecondOrder => ("", "second-order"),
        CouetteScheme::Limited => (" --limited", "limited (van Leer, TVD) second-order"),
    };
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Mourier et al. (2006): cimt against the measured and simulated films\n\n\
         Generated by `cargo run --release --example mourier_2006 -- --nodes {nodes}{flag}{flag2}` \
         (case and data: `data/mourier-2006/`, protocol of its `case.json`). Isothermal, \
         Newtonian, {cav}, {scheme} upwind Couette term, {nodes} x {nodes} nodes over \
         |x|, |y| <= 3a, dt = dx/u_m, implicit Euler.\n\n\
         `rim`: the dimple expression everywhere (the reproduction's form, with a raised rim); \
         `cut`: zero beyond r = 1.2 R.\n"
    );
    let _ = writeln!(
        md,
        "## Runs\n\n| group | form | steps | wall s | converged | max mass-balance error | \
         plateau nm | centre-line outlet min nm |\n|---|---|---|---|---|---|---|---|"
    );
    for r in runs {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.0} | {} | {:.1e} | {:.1} | {:.1} |",
            r.group,
            r.form,
            r.steps,
            r.seconds,
            r.converged,
            r.mass_balance_error,
            r.plateau_nm,
            r.centre_line_outlet_min_nm
        );
    }
    let _ = writeln!(
        md,
        "\nAll {} runs: {wall_seconds:.0} s wall time, side by side on {threads} threads \
         (each run single-threaded; \"wall s\" is each run's own).",
        runs.len()
    );
    let _ = writeln!(
        md,
        "\nData: plateau 209–212 nm (SRR 0, measured and simulated; SRR -0.5 simulated), \
         216–225 nm (SRR -0.5 measured); centre-line outlet minimum 163–185 nm.\n"
    );
    let _ = writeln!(
        md,
        "## Snapshots\n\nFilm RMS and bias over |x| <= 140 µm and h <= 330 nm; clipped: \
         digitised points above 330 nm (the figures' axis limit) and how many of them the \
         solver does not exceed; best shift: the x shift of the solver profile that minimizes \
         the RMS (dimple position error), with the RMS there.\n\n\
         | group | form | snap | dimple x µm | points | RMS nm | bias nm | clipped (failed) | \
         best shift µm | RMS at shift nm | p RMS MPa |\n|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for s in snaps {
        let f = &s.film;
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.1} | {} | {:.1} | {:+.1} | {} ({}) | {:+.1} | {:.1} | {} |",
            s.group,
            s.form,
            s.snapshot,
            s.dimple_x_um,
            f.points,
            f.rms * 1e9,
            f.bias * 1e9,
            f.clipped,
            f.clipped_failed,
            f.best_shift * 1e6,
            f.rms_at_best_shift * 1e9,
            s.pressure_rms_mpa
                .map_or("-".to_string(), |v| format!("{v:.1}"))
        );
    }
    md
}
