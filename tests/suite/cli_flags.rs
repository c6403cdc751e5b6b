//! Every numeric flag of every command is range-checked: 0, a negative value, NaN, infinities
//! and huge values (1e300, u64::MAX) exit with status 2 and a message naming the flag, the
//! value and the accepted range — never a panic, an allocation failure or a run that does not
//! return. Values a flag legitimately accepts are listed per flag and must run without a panic.
//! The flag list is checked against each command's `--help`, so a value-taking flag added
//! later must be listed here (with a range, or as a non-numeric flag).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Longest a single call may take before it counts as a hang.
const TIMEOUT: Duration = Duration::from_secs(20);

/// The probe values given to every numeric flag.
const PROBES: &[&str] = &[
    "0",
    "-1",
    "NaN",
    "inf",
    "-inf",
    "1e300",
    "18446744073709551615",
];

/// One numeric flag of one command.
struct Flag {
    /// Subcommand words, e.g. `["doe"]`.
    command: &'static [&'static str],
    flag: &'static str,
    /// Probe values the flag legitimately accepts (the run must then not panic).
    accepts: &'static [&'static str],
    /// Probe values in the range table but rejected by the run itself (exit 2 naming the flag,
    /// with the run's own message instead of the table's range).
    run_rejects: &'static [&'static str],
    /// Text every range-table rejection contains.
    range_text: &'static str,
}

const fn flag(command: &'static [&'static str], flag: &'static str) -> Flag {
    Flag {
        command,
        flag,
        accepts: &[],
        run_rejects: &[],
        range_text: "accepted range",
    }
}

const fn accepting(
    command: &'static [&'static str],
    flag: &'static str,
    accepts: &'static [&'static str],
) -> Flag {
    Flag {
        accepts,
        ..self::flag(command, flag)
    }
}

const TEXTURE: &[&str] = &["texture"];
const STATS: &[&str] = &["stats"];
const CONTACT: &[&str] = &["contact"];
const MESH: &[&str] = &["mesh"];
const DYNAMICS: &[&str] = &["dynamics"];
const EHL: &[&str] = &["ehl"];
const SIMULATE: &[&str] = &["simulate"];
const SWEEP: &[&str] = &["sweep"];
const OPTIMIZE: &[&str] = &["optimize"];
const DOE: &[&str] = &["doe"];
const DOE_MERGE: &[&str] = &["doe", "merge"];

/// Every command, as its subcommand words.
const COMMANDS: &[&[&str]] = &[
    TEXTURE, STATS, CONTACT, MESH, DYNAMICS, EHL, SIMULATE, SWEEP, OPTIMIZE, DOE, DOE_MERGE,
];

/// Every numeric flag of every command.
const NUMERIC: &[Flag] = &[
    flag(TEXTURE, "--nx"),
    flag(TEXTURE, "--ny"),
    flag(TEXTURE, "--dx"),
    flag(TEXTURE, "--dy"),
    flag(TEXTURE, "--rq"),
    flag(TEXTURE, "--wavelength"),
    flag(TEXTURE, "--depth"),
    flag(TEXTURE, "--diameter"),
    flag(TEXTURE, "--density"),
    flag(TEXTURE, "--major"),
    flag(TEXTURE, "--minor"),
    flag(TEXTURE, "--width"),
    flag(TEXTURE, "--pitch"),
    // A feature angle in [-180, 180] degrees: 0 and -1 are angles.
    accepting(TEXTURE, "--angle-deg", &["0", "-1"]),
    flag(TEXTURE, "--fractal-dimension"),
    flag(TEXTURE, "--hurst"),
    flag(TEXTURE, "--short-cutoff"),
    flag(TEXTURE, "--rolloff"),
    flag(TEXTURE, "--level"),
    flag(TEXTURE, "--radius"),
    // A Mourier dimple's centre lies anywhere within a metre of the map's first point.
    accepting(TEXTURE, "--center-x", &["0", "-1"]),
    accepting(TEXTURE, "--center-y", &["0", "-1"]),
    // Any u64 is a seed (the gear flank uses seed + 1, wrapping).
    accepting(TEXTURE, "--seed", &["0", "18446744073709551615"]),
    flag(STATS, "--dx"),
    flag(CONTACT, "--dx"),
    flag(CONTACT, "--modulus"),
    // Poisson's ratio lies in [0, 0.5): 0 is a material.
    accepting(CONTACT, "--poisson", &["0"]),
    flag(CONTACT, "--modulus2"),
    accepting(CONTACT, "--poisson2", &["0"]),
    flag(CONTACT, "--pressure"),
    flag(CONTACT, "--tolerance"),
    flag(MESH, "--samples"),
    // 0 switches the dry friction off.
    accepting(DYNAMICS, "--mu", &["0"]),
    // A position in m from the pitch point: 0 is the pitch point; -1 m is inside the table's
    // [-10, 10] m but off this pair's path of contact, which the run reports.
    Flag {
        accepts: &["0"],
        run_rejects: &["-1"],
        ..flag(EHL, "--at")
    },
    flag(EHL, "--nx"),
    flag(EHL, "--ny"),
    flag(EHL, "--max-iterations"),
    accepting(EHL, "--seed", &["0", "18446744073709551615"]),
    flag(SIMULATE, "--nx"),
    flag(SIMULATE, "--positions"),
    flag(SIMULATE, "--max-iterations"),
    accepting(SIMULATE, "--seed", &["0", "18446744073709551615"]),
    flag(SIMULATE, "--threads"),
    flag(SWEEP, "--jobs"),
    // K/N with 1 <= K <= N (a string, checked as such).
    Flag {
        range_text: "K/N",
        ..flag(DOE, "--shard")
    },
];

/// Every flag that takes a value but is not numeric: paths, enumerations, model names.
const NON_NUMERIC: &[(&[&str], &str)] = &[
    (TEXTURE, "--pattern"),
    (TEXTURE, "--problem"),
    (TEXTURE, "--layout"),
    (TEXTURE, "--profile"),
    (TEXTURE, "--output"),
    (MESH, "--csv"),
    (DYNAMICS, "--output"),
    (EHL, "--model"),
    (EHL, "--fields"),
    (SIMULATE, "--output"),
    (SWEEP, "--output"),
    (OPTIMIZE, "--output"),
    (DOE, "--output"),
    (DOE_MERGE, "--output"),
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn paper_case() -> String {
    root()
        .join("problems/paper-case.toml")
        .display()
        .to_string()
}

/// Runs `cimt args`, killing it after [`TIMEOUT`]; returns (exit code, stderr).
fn run(args: &[String]) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_cimt"))
        .args(args)
        .current_dir(root())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start cimt");
    let started = Instant::now();
    loop {
        if child.try_wait().expect("wait for cimt").is_some() {
            break;
        }
        if started.elapsed() > TIMEOUT {
            child.kill().ok();
            child.wait().ok();
            panic!("cimt {args:?} did not return within {TIMEOUT:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let out = child.wait_with_output().expect("collect cimt output");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A valid, quick invocation of `command` as (flag, value) pairs after the positional
/// arguments; `dir` holds the inputs and outputs.
fn base(command: &[&str], dir: &Path) -> (Vec<String>, Vec<(&'static str, String)>) {
    let d = |name: &str| dir.join(name).display().to_string();
    let map = d("map.npy");
    let s = |v: &str| v.to_string();
    match command {
        ["texture"] => (
            vec![],
            vec![
                ("--pattern", s("sine")),
                ("--nx", s("64")),
                ("--dx", s("1e-6")),
                ("--wavelength", s("16e-6")),
                ("-o", d("texture.npy")),
            ],
        ),
        ["stats"] => (vec![map], vec![("--dx", s("1e-6"))]),
        ["contact"] => (
            vec![map],
            vec![
                ("--modulus", s("210e9")),
                ("--poisson", s("0.3")),
                ("--pressure", s("1e8")),
            ],
        ),
        ["mesh"] => (vec![paper_case()], vec![]),
        ["dynamics"] => (vec![paper_case()], vec![("-o", d("dynamics"))]),
        ["ehl"] => (
            vec![paper_case()],
            vec![("--at", s("C")), ("--isothermal", s(""))],
        ),
        ["simulate"] => (
            vec![paper_case()],
            vec![
                ("-o", d("simulate")),
                ("--nx", s("32")),
                ("--positions", s("2")),
                ("--max-iterations", s("1")),
                ("--quiet", s("")),
            ],
        ),
        ["sweep"] => (
            vec![
                root()
                    .join("problems/sweeps/fig12-wavelength.toml")
                    .display()
                    .to_string(),
            ],
            vec![("-o", d("sweep")), ("--quiet", s(""))],
        ),
        ["doe"] => (
            vec![
                root()
                    .join("problems/plans/analytic-doe.toml")
                    .display()
                    .to_string(),
            ],
            vec![("-o", d("doe"))],
        ),
        other => panic!("no base invocation for {other:?}"),
    }
}

/// The arguments of `command` with `flag` set to `value` (replacing the base's value).
fn with_flag(command: &[&str], dir: &Path, flag: &str, value: &str) -> Vec<String> {
    let (positional, pairs) = base(command, dir);
    let mut args: Vec<String> = command.iter().map(|w| w.to_string()).collect();
    args.extend(positional);
    for (f, v) in pairs.into_iter().filter(|(f, _)| *f != flag) {
        args.push(f.to_string());
        if !v.is_empty() {
            args.push(v);
        }
    }
    args.push(flag.to_string());
    args.push(value.to_string());
    args
}

/// A 32 x 32 sine map (the input of `stats` and `contact`).
fn write_map(dir: &Path) {
    let map = dir.join("map.npy").display().to_string();
    let args: Vec<String> = [
        "texture",
        "--pattern",
        "sine",
        "--nx",
        "32",
        "--ny",
        "32",
        "--dx",
        "1e-6",
        "--rq",
        "1e-7",
        "--wavelength",
        "8e-6",
        "-o",
        &map,
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let (code, err) = run(&args);
    assert_eq!(code, Some(0), "{err}");
}

#[test]
fn every_numeric_flag_rejects_out_of_range_values_with_status_2() {
    let dir = tempfile::tempdir().unwrap();
    write_map(dir.path());
    let mut failures = Vec::new();
    for f in NUMERIC {
        for &value in PROBES {
            let args = with_flag(f.command, dir.path(), f.flag, value);
            let (code, err) = run(&args);
            let shown = format!("cimt {}", args.join(" "));
            if err.contains("panicked") || matches!(code, Some(101) | Some(134) | None) {
                failures.push(format!("{shown}: exit {code:?}, crashed:\n{err}"));
                continue;
            }
            if f.accepts.contains(&value) {
                // Legitimately accepted: it ran (0, or 1 for a run cut short by the base's
                // small iteration limits) without a panic.
                if !matches!(code, Some(0) | Some(1)) {
                    failures.push(format!(
                        "{shown}: accepted value gave exit {code:?}:\n{err}"
                    ));
                }
                continue;
            }
            if code != Some(2) {
                failures.push(format!("{shown}: exit {code:?}, expected 2:\n{err}"));
                continue;
            }
            if !(err.contains(f.flag) && err.contains(value)) {
                failures.push(format!("{shown}: message names no flag and value:\n{err}"));
            }
            if !f.run_rejects.contains(&value) && !err.contains(f.range_text) {
                failures.push(format!(
                    "{shown}: message gives no `{}`:\n{err}",
                    f.range_text
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn every_value_taking_flag_is_listed() {
    // The commands of `cimt --help` (and `cimt doe --help`) are the listed ones.
    let commands = |words: &[&str]| -> BTreeSet<String> {
        let mut args: Vec<String> = words.iter().map(|w| w.to_string()).collect();
        args.push("--help".into());
        let help = help_text(&args);
        let Some(list) = help.split("Commands:\n").nth(1) else {
            return BTreeSet::new();
        };
        list.lines()
            .take_while(|l| l.starts_with("  "))
            .filter_map(|l| l.split_whitespace().next())
            .filter(|c| *c != "help")
            .map(|c| format!("{} {c}", words.join(" ")).trim().to_string())
            .collect()
    };
    let mut seen = commands(&[]);
    seen.extend(commands(&["doe"]));
    let listed: BTreeSet<String> = COMMANDS.iter().map(|c| c.join(" ")).collect();
    assert_eq!(seen, listed, "commands of --help vs COMMANDS");

    for command in COMMANDS {
        let mut args: Vec<String> = command.iter().map(|w| w.to_string()).collect();
        args.push("--help".into());
        let help = help_text(&args);
        let taking: BTreeSet<String> = help
            .lines()
            .filter_map(|l| {
                let l = l.trim_start();
                let l = l
                    .strip_prefix('-')
                    .filter(|r| !r.starts_with('-'))
                    .and_then(|r| r.get(1..)?.strip_prefix(", "))
                    .unwrap_or(l);
                let (name, rest) = l.split_once(' ')?;
                (name.starts_with("--") && rest.starts_with('<')).then(|| name.to_string())
            })
            .collect();
        let numeric = NUMERIC
            .iter()
            .filter(|f| f.command == *command)
            .map(|f| f.flag.to_string());
        let other = NON_NUMERIC
            .iter()
            .filter(|(c, _)| c == command)
            .map(|(_, f)| f.to_string());
        let listed: BTreeSet<String> = numeric.chain(other).collect();
        assert_eq!(
            taking,
            listed,
            "cimt {} --help: value-taking flags vs the lists of this test",
            command.join(" ")
        );
    }
}

fn help_text(args: &[String]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_cimt"))
        .args(args)
        .output()
        .expect("run cimt --help");
    assert!(out.status.success(), "cimt {args:?}");
    String::from_utf8(out.stdout).expect("utf-8 help")
}

#[test]
fn area_grids_beyond_the_solver_memory_are_rejected() {
    // Each size is inside its own range, the product is not: the point contact's ny defaults
    // to its nx, and the strip's nx and ny multiply.
    let ball = root().join("problems/ball-on-disc-mourier.toml");
    let ball = ball.display().to_string();
    let paper = paper_case();
    let cases: [&[&str]; 2] = [
        &["ehl", &ball, "--nx", "16384"],
        &[
            "ehl", &paper, "--at", "C", "--model", "strip", "--nx", "16384", "--ny", "4096",
        ],
    ];
    for case in cases {
        let args: Vec<String> = case.iter().map(|s| s.to_string()).collect();
        let (code, err) = run(&args);
        assert_eq!(code, Some(2), "cimt {args:?}: {err}");
        assert!(err.contains("--nx") && err.contains("nx * ny"), "{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// docs/interface.md states the accepted range of every flag without a problem-file field,
/// generated from the same table the parser checks.
#[test]
fn interface_doc_lists_the_flag_ranges() {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("docs/interface.md");
    let doc = std::fs::read_to_string(&path).unwrap();
    let table = cimt::problem::flag_ranges_markdown();
    assert!(
        doc.contains(&table),
        "{} is out of date: put this flag range table in section 1\n{table}",
        path.display()
    );
}
