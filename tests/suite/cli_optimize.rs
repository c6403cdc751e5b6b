//! Command-line contract of `cimt optimize` and `cimt doe`: the shipped analytic plans reach
//! their known optima and write their files, bad plans exit 2 naming the field, a
//! problem-file plan runs the coupled simulation, shards
//! merged equal the whole run, and the same plan gives the same history.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn cimt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cimt"))
        .args(args)
        .output()
        .unwrap()
}

/// The paper case made cheap for plan tests: 128 nodes, 1000 steps per mesh period, and the
/// `[solver]` lines `extra` (e.g. the positions).
fn small_paper_case(extra: &str) -> String {
    std::fs::read_to_string(root().join("problems/paper-case.toml"))
        .unwrap()
        .replace(
            "coupling_tolerance = 1.0e-5",
            &format!(
                "coupling_tolerance = 1.0e-5\nnx = 128\nsteps_per_mesh_period = 1000\n{extra}"
            ),
        )
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn plan(name: &str) -> String {
    root()
        .join("problems/plans")
        .join(name)
        .display()
        .to_string()
}

fn ok(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object on stdout")
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

/// A CSV file's rows without the columns named in `drop`.
fn csv_rows(path: &Path, drop: &[&str]) -> Vec<Vec<String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !drop.contains(&header[i].as_str()))
        .collect();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            keep.iter().map(|&i| rec[i].to_string()).collect()
        })
        .collect()
}

#[test]
fn optimize_the_constrained_analytic_plan() {
    let dir = tempfile::tempdir().unwrap();
    let j = ok(&cimt(&[
        "optimize",
        &plan("analytic-constrained.toml"),
        "-o",
        &s(dir.path()),
        "--json",
    ]));
    let x0 = j["design"]["values"]["x0"].as_f64().unwrap();
    let x1 = j["design"]["values"]["x1"].as_f64().unwrap();
    assert!(
        (x0 - 0.5).abs() < 1e-4 && (x1 - 1.5).abs() < 1e-4,
        "({x0}, {x1})"
    );
    assert!(j["constraint_margins"]["sum"].as_f64().unwrap() >= 0.0);
    assert_eq!(j["fidelity"], "strip");
    assert!((j["objective"].as_f64().unwrap() - 0.5).abs() < 2e-4);
    // The confirmation of the best is reported: the strip value is the objective, the
    // search's (line) value carries the analytic line bias of 1e-3.
    let c = &j["confirmation"];
    assert_eq!(c["fidelity"], "strip", "{c}");
    assert_eq!(c["objective"], j["objective"]);
    assert_eq!(c["converged"], true);
    let bias = c["objective_search"].as_f64().unwrap() - c["objective"].as_f64().unwrap();
    assert!((bias - 1e-3).abs() < 1e-12, "line bias {bias}");
    let confirmed = j["confirmations"].as_array().unwrap();
    assert!(
        !confirmed.is_empty() && confirmed.len() <= 3,
        "{confirmed:?}"
    );
    // The line bias is a model error the search's grid estimate cannot see (an analytic
    // function has no grid: estimate 0), so the one warning says the objective moved by
    // 1e-3, more than the search's own error estimate.
    let warnings = j["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(
        warnings[0]
            .as_str()
            .unwrap()
            .starts_with("the best design's objective moved by 1.000e-3"),
        "{warnings:?}"
    );
    assert_eq!(c["error_estimate"], 0.0, "{c}");
    assert_eq!(c["within_estimate"], false, "{c}");
    let n = j["evaluations"].as_u64().unwrap() as usize;
    assert!(n <= 200);
    let best: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("best.json")).unwrap()).unwrap();
    assert_eq!(best, j, "best.json == stdout");
    let hist = csv_rows(&dir.path().join("history.csv"), &[]);
    assert_eq!(hist.len(), n, "one history row per evaluation");
    assert!(dir.path().join("convergence.png").metadata().unwrap().len() > 1000);
    assert_eq!(
        j["slice_plots"],
        serde_json::json!(["slice_0.png", "slice_1.png"])
    );
    assert!(dir.path().join("slice_1.png").exists());

    // Same plan and seed: same history (apart from the timings).
    let again = tempfile::tempdir().unwrap();
    ok(&cimt(&[
        "optimize",
        &plan("analytic-constrained.toml"),
        "-o",
        &s(again.path()),
        "--json",
    ]));
    assert_eq!(
        csv_rows(&dir.path().join("history.csv"), &["seconds"]),
        csv_rows(&again.path().join("history.csv"), &["seconds"])
    );
}

#[test]
fn optimize_exports_the_best_texture_in_every_format() {
    let dir = tempfile::tempdir().unwrap();
    let j = ok(&cimt(&[
        "optimize",
        &plan("analytic-texture.toml"),
        "-o",
        &s(dir.path()),
        "--json",
    ]));
    assert_eq!(
        j["design"]["pattern"], "sine",
        "sine (offset 0.2) beats semi-ellipse (0.3)"
    );
    let rq = j["design"]["values"]["texture.rq"].as_f64().unwrap();
    let l = j["design"]["values"]["texture.wavelength"]
        .as_f64()
        .unwrap();
    // Optimum rq = 0.8 um, L = 30 um; 1e-4 in the sphere's scaled units (1 um, 10 um).
    assert!(
        (rq - 0.8e-6).abs() < 1e-10 && (l - 30e-6).abs() < 1e-9,
        "rq {rq}, L {l}"
    );
    for ext in ["npy", "csv", "png", "x3p"] {
        let map = dir.path().join(format!("best_texture.{ext}"));
        let side: serde_json::Value =
            serde_json::from_slice(&std::fs::read(format!("{}.json", map.display())).unwrap())
                .unwrap();
        assert_eq!(side["generator"], "sine", "{ext}");
        assert_eq!(side["parameters"]["wavelength"].as_f64(), Some(l), "{ext}");
        let sq = side["statistics"]["sq"].as_f64().unwrap();
        assert!(
            (sq - rq).abs() < 1e-12 * 1e6 * rq,
            "{ext}: Sq {sq} vs rq {rq}"
        );
    }
}

#[test]
fn dimple_plan_exports_a_dimple_map_at_the_constrained_optimum() {
    let dir = tempfile::tempdir().unwrap();
    let j = ok(&cimt(&[
        "optimize",
        &plan("analytic-dimples.toml"),
        "-o",
        &s(dir.path()),
        "--json",
    ]));
    let d = j["design"]["values"]["texture.diameter"].as_f64().unwrap();
    assert!((d - 65e-6).abs() < 1e-9, "D {d}");
    for (name, m) in j["constraint_margins"].as_object().unwrap() {
        assert!(m.as_f64().unwrap() >= 0.0, "{name}: {m}");
    }
    let side: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("best_texture.x3p.json")).unwrap())
            .unwrap();
    assert_eq!(side["generator"], "dimples");
    assert_eq!(side["parameters"]["diameter"].as_f64(), Some(d));
    assert_eq!(
        side["parameters"]["density"].as_f64(),
        Some(0.2),
        "fixed field kept across the pattern change"
    );
    let map = cimt::io::read_surface(&dir.path().join("best_texture.npy"), None).unwrap();
    assert_eq!((map.nx, map.ny), (512, 512));
    // Dimples are pits below the plateau: the deepest point is the design depth (within 1%:
    // the spherical cap's lowest grid point lies near, not exactly at, the centre).
    let h = j["design"]["values"]["texture.depth"].as_f64().unwrap();
    let (lo, hi) = map
        .heights
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &z| {
            (a.min(z), b.max(z))
        });
    assert!(
        ((hi - lo) - h).abs() < 0.01 * h,
        "peak-to-valley {} vs depth {h}",
        hi - lo
    );
}

#[test]
fn pareto_mode_writes_the_front() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("pareto.toml");
    std::fs::write(
        &p,
        r#"
[problem]
analytic = "sphere"
center = { x0 = 1.0, x1 = 1.0 }
[space]
variables = [ { name = "x0", lower = -1.0, upper = 2.0 }, { name = "x1", lower = -1.0, upper = 2.0 } ]
[objectives]
mode = "pareto"
weights = { f = 1.0, g = 1.0 }
[optimizer]
budget = 80
"#,
    )
    .unwrap();
    let out = dir.path().join("out");
    ok(&cimt(&["optimize", &s(&p), "-o", &s(&out), "--json"]));
    let front = csv_rows(&out.join("pareto.csv"), &[]);
    assert!(front.len() >= 2);
    // Sorted by the first objective f (column 3: evaluation, pattern, x0, x1, f, g).
    let f: Vec<f64> = front.iter().map(|r| r[4].parse().unwrap()).collect();
    assert!(f.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
    assert!(out.join("pareto.png").exists());
}

/// A problem-file plan runs the coupled simulation: a 2-level full factorial over the sine
/// wavelength (15 and 30 µm) on the paper case with a small grid (6 positions, 128 nodes,
/// 1000 RK4 steps per mesh period) writes two converged rows whose mean friction lies in the
/// lubricated-steel band 0.01–0.12.
#[test]
fn problem_file_plans_run_the_coupled_simulation() {
    let dir = tempfile::tempdir().unwrap();
    let base = small_paper_case("ehl_positions = 6");
    let base_path = dir.path().join("base.toml");
    std::fs::write(&base_path, base).unwrap();
    let p = dir.path().join("paper.toml");
    std::fs::write(
        &p,
        format!(
            r#"
[problem]
file = "{}"
[space]
patterns = ["sine"]
variables = [ {{ name = "texture.wavelength", lower = 15e-6, upper = 30e-6 }} ]
[objectives]
weights = {{ mean_friction = 1.0 }}
[doe]
kind = "full-factorial"
levels = 2
"#,
            base_path.display()
        ),
    )
    .unwrap();
    let out_dir = dir.path().join("o");
    let out = cimt(&["doe", &s(&p), "-o", &s(&out_dir)]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(out_dir.join("results.csv")).unwrap();
    let mut rows = text.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<&str>> = rows.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(r[col("converged")], "true", "{r:?}");
        let mu: f64 = r[col("mean_friction")].parse().unwrap();
        assert!((0.01..=0.12).contains(&mu), "{mu}");
    }
}

#[test]
fn bad_plans_exit_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(plan("analytic-constrained.toml")).unwrap();
    let cases: Vec<(String, &str)> = vec![
        (
            base.replace(
                "{ name = \"x0\", lower = -2.0, upper = 2.0 }",
                "{ name = \"x0\", lower = 1.0, upper = 1.0 }",
            ),
            "space.variables[0] (x0).upper",
        ),
        (
            base.replace("[space]", "[space]\npatterns = [\"zigzag\"]"),
            "space.patterns",
        ),
        (
            base.replace("upper = 2.0\n\n[optimizer]", "upper = -5.0\n\n[optimizer]"),
            "`constraints`",
        ),
        (
            base.replace("budget = 200", "budget = 0"),
            "optimizer.budget",
        ),
        (
            base.replace("weights = { f = 1.0 }", "weights = { friction = 1.0 }"),
            "objectives.weights.friction",
        ),
        (
            base.replace("weights = { f = 1.0 }", "weights = { f = -1.0 }"),
            "objectives.weights.f",
        ),
        (base.replace("seed = 1", "seed = 1\nspeed = 2"), "speed"),
        (
            base.replace("seed = 1", "seed = 1\nrealizations = 0"),
            "optimizer.realizations",
        ),
        (
            base.replace(
                "analytic = \"constrained-quadratic\"",
                "analytic = \"himmelblau\"",
            ),
            "problem.analytic",
        ),
    ];
    for (k, (text, field)) in cases.iter().enumerate() {
        let p = dir.path().join(format!("bad{k}.toml"));
        std::fs::write(&p, text).unwrap();
        for cmd in ["optimize", "doe"] {
            let out = cimt(&[cmd, &s(&p), "-o", &s(&dir.path().join(format!("o{k}")))]);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{cmd} case {k}: {err}");
            if cmd == "optimize" || *field != "optimizer.budget" {
                assert!(
                    err.contains(field),
                    "{cmd} case {k}: expected {field} in {err}"
                );
            }
        }
    }
    // A plan without [doe] is fine for optimize but not for doe.
    let out = cimt(&[
        "doe",
        &plan("analytic-constrained.toml"),
        "-o",
        &s(&dir.path().join("od")),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("`doe`"));
    let out = cimt(&[
        "doe",
        &plan("analytic-doe.toml"),
        "-o",
        &s(&dir.path().join("os")),
        "--shard",
        "3/2",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--shard"));
}

#[test]
fn doe_shards_merged_equal_the_whole_and_resume_skips_done_points() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    let j = ok(&cimt(&[
        "doe",
        &plan("analytic-doe.toml"),
        "-o",
        &s(&whole),
        "--json",
    ]));
    assert_eq!(
        (j["points"].as_u64(), j["evaluated"].as_u64()),
        (Some(128), Some(128))
    );
    // Best: random (offset 0.1) near rq = 0.8 um, L = 30 um.
    let best = j["best_index"].as_u64().unwrap();
    assert!(best < 64, "a random-pattern point (indices 0..64): {best}");
    let again = ok(&cimt(&[
        "doe",
        &plan("analytic-doe.toml"),
        "-o",
        &s(&whole),
        "--resume",
        "--json",
    ]));
    assert_eq!(
        (again["evaluated"].as_u64(), again["skipped"].as_u64()),
        (Some(0), Some(128))
    );
    let mut shard_dirs = Vec::new();
    for k in 1..=3 {
        let d = dir.path().join(format!("shard{k}"));
        let j = ok(&cimt(&[
            "doe",
            &plan("analytic-doe.toml"),
            "-o",
            &s(&d),
            "--shard",
            &format!("{k}/3"),
            "--json",
        ]));
        assert_eq!(
            j["evaluated"].as_u64().unwrap() as usize,
            (0..128).filter(|i| i % 3 == k - 1).count()
        );
        shard_dirs.push(s(&d));
    }
    let merged = dir.path().join("merged");
    let mut args = vec!["doe", "merge"];
    args.extend(shard_dirs.iter().map(String::as_str));
    let m = s(&merged);
    args.extend(["-o", &m, "--json"]);
    let j = ok(&cimt(&args));
    assert_eq!(j["rows"].as_u64(), Some(128));
    assert_eq!(
        csv_rows(&merged.join("results.csv"), &["seconds"]),
        csv_rows(&whole.join("results.csv"), &["seconds"])
    );
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(whole.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["plan_md5"].as_str().unwrap().len(), 32);
    assert_eq!(manifest["seeds"]["doe"], 1);

    // A shard of another plan (another seed) is refused by merge and by --resume.
    let other = dir.path().join("other.toml");
    let text = std::fs::read_to_string(plan("analytic-doe.toml")).unwrap();
    std::fs::write(&other, text.replace("seed = 1", "seed = 2")).unwrap();
    let od = dir.path().join("other-shard");
    ok(&cimt(&[
        "doe",
        &s(&other),
        "-o",
        &s(&od),
        "--shard",
        "1/3",
        "--json",
    ]));
    let out = cimt(&[
        "doe",
        "merge",
        &shard_dirs[1],
        &s(&od),
        "-o",
        &s(&dir.path().join("bad")),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("different plans"));
    let out = cimt(&[
        "doe",
        &s(&other),
        "-o",
        &shard_dirs[0],
        "--shard",
        "1/3",
        "--resume",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--resume"));
}

/// An isothermal plan with a scuffing-safety floor finds a feasible design: without a
/// temperature rise the safety is unbounded (+inf), which satisfies any floor (it was scored
/// as a violation, so no isothermal design could be feasible).
#[test]
fn isothermal_plan_with_a_scuffing_floor_finds_a_feasible_design() {
    let dir = tempfile::tempdir().unwrap();
    let base = small_paper_case("isothermal = true\nehl_positions = 6");
    let base_path = dir.path().join("base.toml");
    std::fs::write(&base_path, base).unwrap();
    let p = dir.path().join("iso.toml");
    std::fs::write(
        &p,
        format!(
            r#"
[problem]
file = "{}"
[space]
patterns = ["sine"]
variables = [ {{ name = "texture.wavelength", lower = 15e-6, upper = 30e-6 }} ]
[objectives]
weights = {{ mean_friction = 1.0 }}
[constraints]
min_scuffing_safety = 1.2
[optimizer]
budget = 4
surrogate = false
confirm_top = 1
"#,
            base_path.display()
        ),
    )
    .unwrap();
    let out_dir = dir.path().join("o");
    let out = cimt(&["optimize", &s(&p), "-o", &s(&out_dir)]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out_dir.join("best.json").exists(), "{stderr}");
    let best: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("best.json")).unwrap()).unwrap();
    assert_eq!(best["feasible"], true, "{best}\n{stderr}");
    // The best is the confirmation on twice the search's 128 nodes, judged against the
    // search's own error estimate from 64 nodes.
    let c = &best["confirmation"];
    assert_eq!(c["nodes_search"], 128, "{c}");
    assert_eq!(c["nodes"], 256, "{c}");
    assert_eq!(best["nodes"], 256, "{best}");
    assert_eq!(best["objective"], c["objective"], "{best}");
    let f = |k: &str| c[k].as_f64().unwrap();
    let estimate = (f("objective_search") - f("objective_coarse")).abs();
    assert!(
        (f("error_estimate") - estimate).abs() <= 1e-12 * estimate,
        "{c}"
    );
    let history = std::fs::read_to_string(out_dir.join("history.csv")).unwrap();
    assert!(
        history.contains(",estimate,line,0.5,64,"),
        "the estimate's row on half the grid:\n{history}"
    );
    // 128 nodes do not resolve the 1 um sine (the estimate is about 17 % of the objective):
    // best.json says so.
    let warnings = best["warnings"].as_array().unwrap();
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().unwrap().contains("does not resolve")),
        "{warnings:?}"
    );
    assert!(out.status.success(), "{stderr}");
    let mu = best["objective"].as_f64().unwrap();
    assert!((0.01..=0.3).contains(&mu), "{best}");
    // No heating: flash temperature 0, the safety and its margin unbounded (JSON null).
    assert_eq!(best["objectives"]["flash_temperature_max"], 0.0, "{best}");
    assert!(
        best["constraint_margins"]["min_scuffing_safety"].is_null(),
        "{best}"
    );
}

/// What is exported is what was scored: for a random texture on both flanks of a
/// problem-file plan, the exported maps are the contact model's own flank surfaces (pinion
/// seed 1, gear seed 2, on the flank grid), height for height, for the line and the strip
/// fidelity; `texture_realization` records the seeds, grids and statistics.
#[test]
fn exported_random_texture_is_the_scored_realization() {
    use cimt::coupled::{LineTehlOptions, ProblemTehl};
    use cimt::optimize::{Design, Fidelity, Plan};
    let dir = tempfile::tempdir().unwrap();
    let base_path = dir.path().join("base.toml");
    std::fs::copy(root().join("problems/paper-case.toml"), &base_path).unwrap();
    let text = r#"
[problem]
file = "base.toml"
[space]
patterns = ["random"]
variables = [ { name = "texture.wavelength", lower = 15e-6, upper = 30e-6 } ]
fixed = { "texture.rq" = 1.0e-6 }
[objectives]
weights = { mean_friction = 1.0 }
"#;
    let plan_path = dir.path().join("plan.toml");
    std::fs::write(&plan_path, text).unwrap();
    let plan = Plan::load(&plan_path).unwrap();
    let design = Design {
        pattern: Some("random".into()),
        values: vec![("texture.wavelength".into(), 20e-6)],
    };
    for (fidelity, model) in [(Fidelity::Line, "line"), (Fidelity::Strip, "strip")] {
        let out = dir.path().join(model);
        std::fs::create_dir(&out).unwrap();
        let flanks =
            cimt::run::optimize::export_best_texture(&out, &plan, &base_path, &design, fidelity, 0)
                .unwrap();
        // The scored surfaces: the model the evaluator builds for this design.
        let base: toml::Table =
            toml::from_str(&std::fs::read_to_string(&base_path).unwrap()).unwrap();
        let mut problem = plan.design_space().problem(&base, &design).unwrap();
        problem.solver.model = if model == "strip" {
            cimt::problem::Model::Strip
        } else {
            cimt::problem::Model::Line
        };
        let tehl = ProblemTehl::new(&problem, LineTehlOptions::of(&problem)).unwrap();
        let scored = tehl.flank_surfaces(&problem).unwrap();
        assert_eq!(flanks.len(), 2, "{model}: both flanks textured");
        assert_eq!((flanks[0].flank, flanks[0].seed), ("pinion", 1));
        assert_eq!((flanks[1].flank, flanks[1].seed), ("gear", 2));
        assert_eq!(flanks[1].files[0], "best_texture_gear.npy");
        for (f, s) in flanks.iter().zip(&scored) {
            let read = cimt::io::read_surface(&out.join(&f.files[0]), None).unwrap();
            assert_eq!((read.nx, read.ny), (s.surface.nx, s.surface.ny), "{model}");
            assert_eq!(
                read.heights, s.surface.heights,
                "{model} {}: heights",
                f.flank
            );
            // Scaled to the problem's Rq = 1 µm.
            let sq = f.statistics.sq;
            assert!((sq - 1e-6).abs() < 1e-8, "{model} {}: Sq {sq}", f.flank);
        }
        assert_ne!(
            scored[0].surface.heights, scored[1].surface.heights,
            "two realizations"
        );
        if model == "strip" {
            assert!(flanks[0].ny > 1, "the strip scores a map");
        } else {
            assert_eq!(flanks[0].ny, 1, "the line model scores a profile");
        }
    }
}

/// A random texture is scored over three realizations by default (pinion seeds 1, 3, 5):
/// the objective is their mean, its standard error is the spread of the three over sqrt(3),
/// the first realization is the single-seed run, and a deterministic sine is scored once.
#[test]
fn stochastic_designs_are_scored_over_realizations() {
    use cimt::optimize::score::Scoring;
    use cimt::optimize::{Design, Fidelity, Plan};
    let dir = tempfile::tempdir().unwrap();
    let base = small_paper_case("isothermal = true\nehl_positions = 4");
    std::fs::write(dir.path().join("base.toml"), base).unwrap();
    let plan_text = |realizations: &str| {
        format!(
            r#"
[problem]
file = "base.toml"
[space]
patterns = ["random", "sine"]
variables = [ {{ name = "texture.wavelength", lower = 15e-6, upper = 60e-6 }} ]
fixed = {{ "texture.rq" = 0.3e-6 }}
[objectives]
weights = {{ mean_friction = 1.0 }}
[optimizer]
{realizations}
"#
        )
    };
    let load = |text: String, name: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        Plan::load(&p).unwrap()
    };
    let by_default = load(plan_text(""), "default.toml");
    let single = load(plan_text("realizations = 1"), "single.toml");
    let design = |pattern: &str| Design {
        pattern: Some(pattern.into()),
        values: vec![("texture.wavelength".into(), 50e-6)],
    };
    let eval = cimt::run::evaluator_for(&by_default).unwrap();
    let e = eval.evaluate(&design("random"), Fidelity::Line).unwrap();
    assert!(e.converged);
    assert_eq!(e.samples.len(), 3, "three realizations of a random texture");
    let mu: Vec<f64> = e.samples.iter().map(|f| f["mean_friction"]).collect();
    let mean = mu.iter().sum::<f64>() / 3.0;
    assert!((e.objectives["mean_friction"] - mean).abs() <= 1e-15 * mean);
    assert!(
        mu[0] != mu[1] && mu[1] != mu[2],
        "distinct realizations: {mu:?}"
    );
    let score = Scoring::from_plan(&by_default).score(&design("random"), &e);
    let sd = (mu.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
    let se = score.objective_std.unwrap();
    assert!((se - sd / 3f64.sqrt()).abs() <= 1e-12 * se, "{se} vs {sd}");
    assert_eq!(score.realizations, 3);
    // The first realization is the single-seed run (seed 1): common random numbers.
    let one = cimt::run::evaluator_for(&single)
        .unwrap()
        .evaluate(&design("random"), Fidelity::Line)
        .unwrap();
    assert!(one.samples.is_empty());
    assert_eq!(one.objectives["mean_friction"], mu[0]);
    // A sine ignores the seed: one run.
    let sine = eval.evaluate(&design("sine"), Fidelity::Line).unwrap();
    assert!(sine.samples.is_empty());
    assert_eq!(
        Scoring::from_plan(&by_default)
            .score(&design("sine"), &sine)
            .realizations,
        1
    );
}
