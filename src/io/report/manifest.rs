//! `manifest.json` of `cimt optimize` and `cimt doe`: the inputs that made the results (plan
//! and problem files with their MD5, seeds, shard, crate version), so a `--resume` or a
//! `doe merge` can refuse results of another plan.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{CimtError, Result};
use crate::io::atomic::{read_bytes, write_json_atomic};
use crate::optimize::Plan;

/// File name of the manifest in an output directory.
pub const MANIFEST_FILE: &str = "manifest.json";

/// `manifest.json` of an optimize or doe run: the inputs that made the results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// `optimize` or `doe`.
    pub command: String,
    /// The plan file as given.
    pub plan_file: String,
    /// MD5 of the plan file's bytes (hex).
    pub plan_md5: String,
    /// The problem file (problem-file plans) or texture base, resolved.
    pub problem_file: Option<String>,
    /// MD5 of the problem file's bytes (hex), if any.
    pub problem_md5: Option<String>,
    /// The optimizer seed and the DOE seed.
    pub seeds: BTreeMap<String, u64>,
    /// The shard `K/N`, if any.
    pub shard: Option<String>,
    /// Crate version.
    pub crate_version: String,
}

/// The MD5 digest of `bytes` as lower-case hex.
pub fn md5_hex(bytes: &[u8]) -> String {
    use md5::{Digest, Md5};
    Md5::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl Manifest {
    /// The manifest of a `command` run of `plan` (read from `plan_path`) whose problem file
    /// (or texture base) is `problem`, in shard `shard` (`K/N`).
    ///
    /// Errors: [`CimtError::Io`] if the plan or problem file cannot be read.
    pub fn new(
        command: &str,
        plan_path: &Path,
        plan: &Plan,
        problem: Option<&Path>,
        shard: Option<String>,
    ) -> Result<Self> {
        let bytes = read_bytes(plan_path)?;
        let problem_md5 = problem.map(read_bytes).transpose()?.map(|b| md5_hex(&b));
        let mut seeds = BTreeMap::from([("optimizer".to_string(), plan.optimizer.seed)]);
        if let Some(d) = &plan.doe {
            seeds.insert("doe".into(), d.seed);
        }
        Ok(Manifest {
            command: command.into(),
            plan_file: plan_path.display().to_string(),
            plan_md5: md5_hex(&bytes),
            problem_file: problem.map(|p| p.display().to_string()),
            problem_md5,
            seeds,
            shard,
            crate_version: env!("CARGO_PKG_VERSION").into(),
        })
    }

    /// Reads `dir/manifest.json`, if present.
    ///
    /// Errors: [`CimtError::Io`] if it cannot be read, [`CimtError::Format`] if it is not a
    /// manifest.
    pub fn read(dir: &Path) -> Result<Option<Manifest>> {
        let p = dir.join(MANIFEST_FILE);
        if !p.exists() {
            return Ok(None);
        }
        let bytes = read_bytes(&p)?;
        serde_json::from_slice(&bytes)
            .map(Some)
            .map_err(|e| CimtError::Format {
                path: p.display().to_string(),
                message: e.to_string(),
            })
    }

    /// Writes `dir/manifest.json`, atomically.
    pub fn write(&self, dir: &Path) -> Result<()> {
        write_json_atomic(&dir.join(MANIFEST_FILE), self)
    }
}
