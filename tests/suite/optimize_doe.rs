//! The DOE runner: a run stopped after k points and resumed gives the same rows as an
//! uninterrupted run; shards 1/3, 2/3, 3/3 merged equal the whole; the plans are
//! deterministic; a cut last line from a kill is dropped on resume.

use std::path::Path;

use cimt::optimize::Plan;
use cimt::optimize::doe;
use cimt::optimize::runner::{ResultTable, RunnerSettings, Shard, merge_results, run_points};
use cimt::optimize::score::Scoring;

const PLAN: &str = r#"
[problem]
analytic = "pattern-sphere"
center = { "texture.rq" = 0.3 }
[space]
patterns = ["sine", "random"]
variables = [ { name = "texture.rq", lower = 0.0, upper = 1.0 },
              { name = "texture.wavelength", lower = 1e-5, upper = 1e-4, log_scale = true } ]
[objectives]
weights = { f = 1.0 }
[[constraints.linear]]
name = "cap"
coefficients = { "texture.rq" = 1.0 }
upper = 0.8
[doe]
kind = "latin-hypercube"
points = 20
seed = 5
"#;

/// The table without the `seconds` column (wall-clock times differ between runs).
fn rows(path: &Path) -> Vec<Vec<String>> {
    let t = ResultTable::read(path).unwrap();
    let s = t.header.iter().position(|h| h == "seconds").unwrap();
    t.rows
        .into_iter()
        .map(|mut r| {
            r.remove(s);
            r
        })
        .collect()
}

#[test]
fn resume_after_a_stop_and_merged_shards_equal_an_uninterrupted_run() {
    let plan = Plan::from_toml_str(PLAN, Path::new(".")).unwrap();
    let scoring = Scoring::from_plan(&plan);
    let eval = plan.analytic_evaluator().unwrap();
    let designs = doe::designs(&plan.design_space(), plan.doe().unwrap()).unwrap();
    assert_eq!(designs.len(), 40, "20 points per pattern");
    let dir = tempfile::tempdir().unwrap();

    let whole = dir.path().join("whole.csv");
    let s = run_points(
        &designs,
        &eval,
        &scoring,
        &whole,
        &RunnerSettings::default(),
    )
    .unwrap();
    assert_eq!(
        (s.evaluated, s.skipped, s.failed, s.remaining),
        (40, 0, 0, 0)
    );
    let reference = rows(&whole);
    assert_eq!(reference.len(), 40);
    for (i, r) in reference.iter().enumerate() {
        assert_eq!(r[0], i.to_string(), "sorted by index");
    }
    // Header: index, pattern, variables, objectives, margins, converged (seconds removed).
    let t = ResultTable::read(&whole).unwrap();
    assert_eq!(
        t.header,
        [
            "index",
            "pattern",
            "texture.rq",
            "texture.wavelength",
            "f",
            "margin:cap",
            "converged",
            "seconds"
        ]
    );
    // The best row is the random pattern nearest rq = 0.3:
    // f = 0.1 + (rq - 0.3)^2 + wavelength^2 + line bias.
    let (bi, bf) = s.best.unwrap();
    assert_eq!(designs[bi].pattern.as_deref(), Some("random"));
    let rq = designs[bi].value("texture.rq").unwrap();
    let w = designs[bi].value("texture.wavelength").unwrap();
    assert!(
        (bf - (0.1 + (rq - 0.3).powi(2) + w * w + 1e-3)).abs() < 1e-12,
        "{bf}"
    );

    // Stop after 13 points, then resume.
    let part = dir.path().join("part.csv");
    let stop = RunnerSettings {
        stop_after: Some(13),
        ..Default::default()
    };
    let s1 = run_points(&designs, &eval, &scoring, &part, &stop).unwrap();
    assert_eq!((s1.evaluated, s1.remaining), (13, 27));
    assert_eq!(rows(&part).len(), 13);
    // Without --resume an existing file is refused, naming the flag.
    let e = run_points(&designs, &eval, &scoring, &part, &RunnerSettings::default()).unwrap_err();
    assert!(e.to_string().contains("--resume"), "{e}");
    // Simulate a kill in the middle of a row: a cut last line.
    {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&part)
            .unwrap();
        write!(f, "39,random,0.5").unwrap();
    }
    let resume = RunnerSettings {
        resume: true,
        ..Default::default()
    };
    let s2 = run_points(&designs, &eval, &scoring, &part, &resume).unwrap();
    assert_eq!((s2.evaluated, s2.skipped), (27, 13));
    assert_eq!(rows(&part), reference, "resumed == uninterrupted");

    // Shards 1/3, 2/3, 3/3 then merge.
    let mut shard_files = Vec::new();
    for k in 1..=3 {
        let p = dir.path().join(format!("shard{k}.csv"));
        let settings = RunnerSettings {
            shard: Some(Shard::parse(&format!("{k}/3")).unwrap()),
            ..Default::default()
        };
        let s = run_points(&designs, &eval, &scoring, &p, &settings).unwrap();
        assert_eq!(s.evaluated, (0..40).filter(|i| i % 3 == k - 1).count());
        shard_files.push(p);
    }
    // Merging a shard twice de-duplicates.
    shard_files.push(shard_files[0].clone());
    let merged = dir.path().join("merged.csv");
    assert_eq!(merge_results(&shard_files, &merged).unwrap(), 40);
    assert_eq!(rows(&merged), reference, "merged shards == whole");
}

#[test]
fn shard_parsing_names_the_flag() {
    assert_eq!(Shard::parse("2/8").unwrap(), Shard { k: 2, n: 8 });
    for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
        let e = Shard::parse(bad).unwrap_err().to_string();
        assert!(e.contains("--shard"), "{bad}: {e}");
    }
}

#[test]
fn doe_designs_are_deterministic_and_cover_the_bounds() {
    let plan = Plan::from_toml_str(PLAN, Path::new(".")).unwrap();
    let space = plan.design_space();
    let mut d = plan.doe().unwrap().clone();
    assert_eq!(
        doe::designs(&space, &d).unwrap(),
        doe::designs(&space, &d).unwrap()
    );
    d.kind = cimt::optimize::plan::DoeKind::FullFactorial;
    d.levels = 3;
    let ff = doe::designs(&space, &d).unwrap();
    assert_eq!(ff.len(), 2 * 9);
    // Log-scaled wavelength levels: 1e-5, sqrt(1e-5 * 1e-4), 1e-4.
    let w: Vec<f64> = ff[..3]
        .iter()
        .map(|x| x.value("texture.wavelength").unwrap())
        .collect();
    assert!(
        (w[0] - 1e-5).abs() < 1e-18
            && (w[1] - 1e-4_f64.sqrt() * 1e-5_f64.sqrt()).abs() < 1e-17
            && (w[2] - 1e-4).abs() < 1e-18,
        "{w:?}"
    );
    d.kind = cimt::optimize::plan::DoeKind::Sobol;
    d.points = 16;
    let sob = doe::designs(&space, &d).unwrap();
    assert_eq!(sob.len(), 32);
    // Balance of the scrambled Sobol points in the linear variable: one per sixteenth.
    let mut strata: Vec<usize> = sob[..16]
        .iter()
        .map(|x| (x.value("texture.rq").unwrap() * 16.0) as usize)
        .collect();
    strata.sort();
    assert_eq!(strata, (0..16).collect::<Vec<_>>());
}

/// An evaluator that refuses half the space (as the simulation refuses invalid problems) and
/// reports non-convergence in another part.
struct Patchy;

impl cimt::optimize::Evaluator for Patchy {
    fn evaluate(
        &self,
        design: &cimt::optimize::Design,
        _fidelity: cimt::optimize::Fidelity,
    ) -> cimt::Result<cimt::optimize::Evaluation> {
        let x = design.value("texture.rq").unwrap();
        if x > 0.5 {
            return Err(cimt::CimtError::invalid(
                "texture.rq",
                x,
                "<= 0.5 for this model",
            ));
        }
        Ok(cimt::optimize::Evaluation {
            objectives: [("f".to_string(), (x - 0.3).powi(2))].into(),
            constraints: Default::default(),
            samples: Vec::new(),
            converged: x > 0.1,
            seconds: 0.0,
            nodes: None,
        })
    }
}

#[test]
fn failed_and_unconverged_points_are_recorded_but_never_best() {
    let plan = Plan::from_toml_str(PLAN, Path::new(".")).unwrap();
    let scoring = Scoring::from_plan(&plan);
    let designs = doe::designs(&plan.design_space(), plan.doe().unwrap()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.csv");
    let s = run_points(
        &designs,
        &Patchy,
        &scoring,
        &path,
        &RunnerSettings::default(),
    )
    .unwrap();
    let x: Vec<f64> = designs
        .iter()
        .map(|d| d.value("texture.rq").unwrap())
        .collect();
    assert_eq!(s.failed, x.iter().filter(|&&v| v > 0.5).count());
    assert_eq!(
        s.not_converged,
        x.iter().filter(|&&v| v > 0.5 || v <= 0.1).count()
    );
    let (bi, _) = s.best.unwrap();
    assert!(x[bi] > 0.1 && x[bi] <= 0.5);
    let t = ResultTable::read(&path).unwrap();
    let fcol = t.header.iter().position(|h| h == "f").unwrap();
    for (row, &v) in t.rows.iter().zip(&x) {
        assert_eq!(
            row[fcol].is_empty(),
            v > 0.5,
            "failed rows have no objective"
        );
    }
    // The optimizer: the same evaluator, the best is converged and evaluable.
    let r = cimt::optimize::optimize(&scoring, &plan.optimizer, &Patchy, &mut |_| {}).unwrap();
    let b = r.best.unwrap();
    let v = b.design.value("texture.rq").unwrap();
    assert!(v > 0.1 && v <= 0.5 && (v - 0.3).abs() < 1e-4, "best rq {v}");
    assert!(
        r.history.iter().any(|h| h.error.is_some()),
        "some evaluations failed"
    );
}
