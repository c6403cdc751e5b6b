//! The accepted range of every numeric command-line flag.
//!
//! A flag that stands for a problem-file field (`cimt simulate --nx` overrides `solver.nx`) is
//! checked against that field's entry of [`FIELD_RANGES`], so a flag and a file accept the same
//! values. A flag without a problem-file field (a height map's grid, the dry-contact materials,
//! thread counts, seeds) has its own entry in [`FLAG_RANGES`], in the same form. [`check_flag`]
//! and [`check_flag_count`] parse the text given on the command line, check it against the
//! entry and return [`CimtError::InvalidParameter`] naming the flag, the value as typed and the
//! accepted range, e.g. ``invalid `--nx` = 1e300: accepted range [16, 16384] 1 (integer)``.
//!
//! The bounds keep every run inside what a workstation (tens of GiB, a few cores) holds and
//! finishes; each entry says why.

use super::ranges::{FIELD_RANGES, FieldRange, closed, count, left_open, open, right_open};
use crate::error::{CimtError, Result};

/// Largest integer that an `f64` holds exactly (2^53); counts above it are parsed as integers.
const EXACT_F64_INTEGER: f64 = 9_007_199_254_740_992.0;

/// The accepted range of every numeric flag that has no problem-file field (see the module doc).
///
/// Keys name what the value is (`map.nx`: nodes of a height map along x), not a file section:
/// none of them is a key of [`FIELD_RANGES`].
pub const FLAG_RANGES: &[FieldRange] = &[
    // Height maps (`cimt texture`, `cimt stats`, `cimt contact`). The generator caps nx * ny at
    // `texture::MAX_POINTS` = 2^28 nodes (2 GiB of f64 per map, a few maps with the FFT buffers
    // of the random and self-affine generators: well inside 24 GiB); either count alone is
    // therefore at most that, the product is checked by the generator.
    count("map.nx", 1.0, crate::texture::MAX_POINTS as f64),
    count("map.ny", 1.0, crate::texture::MAX_POINTS as f64),
    // Grid spacing: from sub-nanometre AFM scans (1e-10 m is one atomic spacing) to the
    // largest texture length of the table (texture.wavelength <= 1e-2 m).
    closed("map.dx", 1.0e-10, 1.0e-2, "m"),
    closed("map.dy", 1.0e-10, 1.0e-2, "m"),
    // `cimt contact`: Young's moduli from soft elastomers (about 1 MPa; 1e5 Pa leaves margin)
    // to diamond (1.1e12 Pa).
    closed("dry_contact.modulus", 1.0e5, 2.0e12, "Pa"),
    // Poisson's ratio: the dry-contact solver takes [0, 0.5] and the incompressible limit 0.5
    // has no finite reduced modulus, so [0, 0.5).
    right_open("dry_contact.poisson_ratio", 0.0, 0.5, "1"),
    // Mean nominal pressure over the map: up to 10 GPa, above the hardness of any steel.
    left_open("dry_contact.pressure", 0.0, 1.0e10, "Pa"),
    // Relative complementarity residual, as the solver takes it: (0, 1). A tolerance below
    // round-off (1e-16) is legitimate: the run exhausts its 10000-iteration cap (seconds on a
    // map the generator makes) and reports non-convergence, exit 1.
    open("dry_contact.tolerance", 0.0, 1.0, "1"),
    // `cimt dynamics`: a dry Coulomb friction coefficient (0 switches friction off; above 1 is
    // no gear contact).
    closed("dry_dynamics.mu", 0.0, 1.0, "1"),
    // `cimt mesh --samples`: stiffness samples over one mesh period written to CSV. 1e6 rows
    // are a 100 MB file computed in seconds.
    count("mesh_report.samples", 2.0, 1.0e6),
    // `cimt ehl --max-iterations`: Newton iteration limit per grid level. Newton converges in
    // 5-30 iterations (defaults 80 for the line model, 60 for the strip and point models);
    // 200 leaves room for hard cases while a run that does not converge stops after minutes
    // on the largest accepted grids (a Newton step of a 16384-node line solve takes ~0.1 s).
    count("newton.max_iterations", 1.0, 200.0),
    // `cimt ehl --at S`: a position on the line of action, m from the pitch point. The path
    // of contact is shorter than the centre distance (gear.center_distance <= 10 m); the run
    // checks the problem's own [s_A, s_E].
    closed("gear_position.at", -10.0, 10.0, "m"),
    // Random-texture seeds: any u64 (the gear flank uses seed + 1, wrapping).
    count("run.seed", 0.0, u64::MAX as f64),
    // Worker threads (`cimt simulate --threads`) and points run at once (`cimt sweep --jobs`):
    // more than any workstation has cores; 1024 threads reserve 2 GiB of stack address space
    // and start in milliseconds, while 1e9 threads would never finish starting.
    count("run.threads", 1.0, 1024.0),
    count("run.jobs", 1.0, 1024.0),
];

/// The range entry of `key`: a problem-file field of [`FIELD_RANGES`] or a flag entry of
/// [`FLAG_RANGES`].
pub fn flag_range(key: &str) -> Option<&'static FieldRange> {
    FIELD_RANGES
        .iter()
        .chain(FLAG_RANGES)
        .find(|r| r.field == key)
}

fn entry(flag: &str, key: &str, text: &str) -> Result<&'static FieldRange> {
    flag_range(key).ok_or_else(|| {
        CimtError::invalid(
            flag,
            text,
            format!("no accepted range is defined for `{key}` (internal error, please report)"),
        )
    })
}

/// Parses `text`, the value given to `flag` on the command line, as a finite number inside the
/// range entry `key` ([`flag_range`]) and returns it, in the entry's unit.
///
/// The error names `flag`, the text as given and the accepted range. For an integer entry use
/// [`check_flag_count`], which also returns counts above 2^53 exactly.
pub fn check_flag(flag: &str, key: &str, text: &str) -> Result<f64> {
    let range = entry(flag, key, text)?;
    let text = text.trim();
    let value: f64 = text.parse().map_err(|_| {
        CimtError::invalid(flag, text, format!("not a number; {}", range.describe()))
    })?;
    if range.contains(value) && (!range.integer || value.fract() == 0.0) {
        Ok(value)
    } else {
        Err(CimtError::invalid(flag, text, range.describe()))
    }
}

/// Parses `text`, the value given to `flag`, as a whole number inside the integer range entry
/// `key` ([`flag_range`]) and returns it exactly.
///
/// Decimal digits are read as an integer; other number forms (`1e3`, `64.0`) are accepted when
/// they denote a whole number below 2^53. The error names `flag`, the text and the accepted
/// range.
pub fn check_flag_count(flag: &str, key: &str, text: &str) -> Result<u64> {
    let range = entry(flag, key, text)?;
    let text = text.trim();
    let bad = || CimtError::invalid(flag, text, range.describe());
    if let Ok(n) = text.parse::<u64>() {
        // Every count bound is an integer below 2^53 or u64::MAX itself, so comparing as f64
        // decides exactly.
        return if range.contains(n as f64) {
            Ok(n)
        } else {
            Err(bad())
        };
    }
    let value = check_flag(flag, key, text)?;
    if value < EXACT_F64_INTEGER {
        Ok(value as u64)
    } else {
        Err(bad())
    }
}

/// [`FLAG_RANGES`] as a Markdown table (key, accepted range, unit).
pub fn flag_ranges_markdown() -> String {
    let mut s = String::from("| key | accepted range | unit |\n|---|---|---|\n");
    for r in FLAG_RANGES {
        let unit = if r.integer { "integer" } else { r.unit };
        s.push_str(&format!("| `{}` | {} | {unit} |\n", r.field, r.interval()));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flag_keys_are_unique_ordered_and_not_file_fields() {
        for (i, a) in FLAG_RANGES.iter().enumerate() {
            assert!(a.min < a.max, "{}: min >= max", a.field);
            assert!(
                FIELD_RANGES.iter().all(|f| f.field != a.field),
                "{} is a problem-file field",
                a.field
            );
            for b in &FLAG_RANGES[i + 1..] {
                assert_ne!(a.field, b.field, "duplicate flag range entry");
            }
        }
    }

    #[test]
    fn a_flag_is_checked_against_its_file_field() {
        assert_eq!(check_flag_count("--nx", "solver.nx", "256").unwrap(), 256);
        assert_eq!(check_flag_count("--nx", "solver.nx", "1e3").unwrap(), 1000);
        let e = check_flag_count("--nx", "solver.nx", "1e300").unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid `--nx` = 1e300: accepted range [16, 16384] 1 (integer)"
        );
        assert!(check_flag_count("--nx", "solver.nx", "15").is_err());
        assert!(check_flag_count("--nx", "solver.nx", "16.5").is_err());
        assert!(check_flag_count("--nx", "solver.nx", "-16").is_err());
        let e = check_flag_count("--nx", "solver.nx", "18446744073709551615").unwrap_err();
        assert!(e.to_string().contains("= 18446744073709551615:"), "{e}");
        let e = check_flag("--rq", "texture.rq", "abc").unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid `--rq` = abc: not a number; accepted range (0, 1e-4] m"
        );
    }

    #[test]
    fn non_finite_values_are_rejected() {
        for text in ["NaN", "nan", "inf", "-inf", "infinity"] {
            assert!(check_flag("--rq", "texture.rq", text).is_err(), "{text}");
            assert!(
                check_flag("--at", "gear_position.at", text).is_err(),
                "{text}"
            );
            assert!(
                check_flag_count("--seed", "run.seed", text).is_err(),
                "{text}"
            );
        }
    }

    #[test]
    fn seeds_take_every_u64_exactly() {
        assert_eq!(check_flag_count("--seed", "run.seed", "0").unwrap(), 0);
        let max = u64::MAX.to_string();
        assert_eq!(
            check_flag_count("--seed", "run.seed", &max).unwrap(),
            u64::MAX
        );
        assert!(check_flag_count("--seed", "run.seed", "18446744073709551616").is_err());
        assert!(check_flag_count("--seed", "run.seed", "-1").is_err());
        assert!(check_flag_count("--seed", "run.seed", "1e300").is_err());
    }

    #[test]
    fn open_ends_are_respected() {
        assert!(check_flag("--poisson", "dry_contact.poisson_ratio", "0").is_ok());
        assert!(check_flag("--poisson", "dry_contact.poisson_ratio", "-0.1").is_err());
        assert!(check_flag("--poisson", "dry_contact.poisson_ratio", "0.5").is_err());
        assert!(check_flag("--pressure", "dry_contact.pressure", "0").is_err());
        let e = check_flag("--poisson", "dry_contact.poisson_ratio", "0.5").unwrap_err();
        assert!(e.to_string().ends_with("accepted range [0, 0.5) 1"), "{e}");
    }

    #[test]
    fn an_unknown_key_is_an_internal_error() {
        let e = check_flag("--x", "no.such_key", "1").unwrap_err();
        assert!(e.to_string().contains("internal error"), "{e}");
    }

    #[test]
    fn markdown_lists_every_flag_entry() {
        let md = flag_ranges_markdown();
        for r in FLAG_RANGES {
            assert!(md.contains(&format!("`{}`", r.field)));
        }
    }
}
