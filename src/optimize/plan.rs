//! The optimization / design-of-experiments plan file (TOML), parsed with serde
//! (`deny_unknown_fields`) and validated with errors that name the field and the accepted
//! range.
//!
//! ```toml
//! [problem]
//! file = "../paper-case.toml"          # a problem file, relative to the plan file, OR
//! # analytic = "constrained-quadratic" # an analytic test function of the design values
//! # texture_base = "../paper-case.toml" # analytic plans: problem whose [texture] is exported
//! # center = { x0 = 0.3 }  scale = { x0 = 1.0 }   # sphere / pattern-sphere only
//!
//! [space]
//! patterns = ["sine", "semi-ellipse"]  # categorical (kebab-case TextureSpec names); may be empty
//! variables = [ { name = "texture.wavelength", lower = 10e-6, upper = 80e-6, log_scale = true } ]
//! fixed = { "operating.torque" = 500.0 }
//!
//! [objectives]
//! mode = "weighted"                    # or "pareto"
//! weights = { mean_friction = 1.0, oloa_rms = 1.0e5 }
//!
//! [constraints]
//! min_feature_size = 20e-6             # laser spot, m: diameter / width / minor >= it
//! max_depth_to_diameter = 0.1          # depth <= r diameter (width, minor)
//! density_range = [0.05, 0.4]          # texture.density in it
//! min_scuffing_safety = 1.2            # problem-file plans only
//! linear = [ { coefficients = { x0 = 1.0, x1 = 1.0 }, upper = 2.0 } ]
//!
//! [optimizer]
//! method = "nelder-mead"               # "particle-swarm", "multi-start"
//! budget = 200                         # evaluator calls, confirmations included
//! tolerance = 1e-8  seed = 1  surrogate = true
//! search_fidelity = "strip"           # default: strip for patterns that vary across the face
//! confirm_fidelity = "strip"  confirm_refinement = 2  confirm_top = 2
//! realizations = 3                     # seeds per design (default: 3 stochastic, 1 other)
//!
//! [doe]
//! kind = "latin-hypercube"             # "full-factorial", "sobol"
//! points = 64  levels = 5  seed = 1
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::coupled::strip_takes_pattern;
use crate::error::{CimtError, Result};
use crate::optimize::constraints::{self, LinearConstraint};
use crate::optimize::evaluator::{AnalyticEvaluator, AnalyticFunction, Fidelity};
use crate::optimize::space::{DesignSpace, Variable};

/// Objective names a problem-file plan may weight (the simulation's figures of merit).
pub const SIMULATION_OBJECTIVES: &[&str] = &["mean_friction", "oloa_rms", "flash_temperature_max"];

/// Objective names an analytic plan may weight: `f` (the function) and `g = sum x_i^2`.
pub const ANALYTIC_OBJECTIVES: &[&str] = &["f", "g"];

/// Most texture realizations a design may be scored over (`[optimizer] realizations`).
pub const MAX_REALIZATIONS: usize = 32;

/// Realizations of a stochastic pattern when `[optimizer] realizations` is not set.
pub const DEFAULT_STOCHASTIC_REALIZATIONS: usize = 3;

/// The name of the evaluator's scuffing-safety figure (used by `min_scuffing_safety`).
pub const SCUFFING_SAFETY: &str = "scuffing_safety";

/// Feature-size fields (m) constrained by `min_feature_size` and `max_depth_to_diameter`.
pub const FEATURE_FIELDS: &[&str] = &["texture.diameter", "texture.width", "texture.minor"];

/// `[problem]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ProblemSection {
    /// Problem file, relative to the plan file.
    #[serde(default)]
    pub file: Option<PathBuf>,
    /// Analytic test function (see [`AnalyticFunction`]).
    #[serde(default)]
    pub analytic: Option<String>,
    /// Analytic plans: a problem file whose `[texture]` the best design's texture fields are
    /// applied to for the texture export.
    #[serde(default)]
    pub texture_base: Option<PathBuf>,
    /// Sphere centre by variable name.
    #[serde(default)]
    pub center: BTreeMap<String, f64>,
    /// Sphere scale by variable name.
    #[serde(default)]
    pub scale: BTreeMap<String, f64>,
}

/// `[space]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SpaceSection {
    /// Categorical patterns.
    #[serde(default)]
    pub patterns: Vec<String>,
    /// Continuous variables.
    #[serde(default)]
    pub variables: Vec<Variable>,
    /// Fixed problem fields.
    #[serde(default)]
    pub fixed: toml::Table,
}

/// How several objectives are combined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ObjectiveMode {
    /// Minimize `sum w_k J_k`.
    #[default]
    Weighted,
    /// Search several scalarizations of the weights (see
    /// [`crate::optimize::search::scalarizations`]) and report the non-dominated set of the
    /// objectives with positive weight.
    Pareto,
}

/// `[objectives]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ObjectivesSection {
    /// Weighted sum or Pareto front.
    #[serde(default)]
    pub mode: ObjectiveMode,
    /// Weight (>= 0) per objective name.
    #[serde(default)]
    pub weights: BTreeMap<String, f64>,
}

/// One `[[constraints.linear]]`: `sum c_j x_j <= upper` in physical units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearSection {
    /// Name (default `linear_<k>`, k from 1).
    #[serde(default)]
    pub name: Option<String>,
    /// Coefficient per field.
    pub coefficients: BTreeMap<String, f64>,
    /// Right-hand side.
    pub upper: f64,
}

/// `[constraints]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ConstraintsSection {
    /// Laser spot: smallest feature size (diameter, width, minor axis), m.
    #[serde(default)]
    pub min_feature_size: Option<f64>,
    /// Largest depth over feature size.
    #[serde(default)]
    pub max_depth_to_diameter: Option<f64>,
    /// `[min, max]` of `texture.density`.
    #[serde(default)]
    pub density_range: Option<[f64; 2]>,
    /// Smallest ISO scuffing safety factor (problem-file plans).
    #[serde(default)]
    pub min_scuffing_safety: Option<f64>,
    /// Generic linear constraints.
    #[serde(default)]
    pub linear: Vec<LinearSection>,
}

/// The search method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Restarted Nelder–Mead (argmin) with surrogate steps, per pattern.
    #[default]
    NelderMead,
    /// Particle swarm (argmin) on half the budget, then Nelder–Mead from its best.
    ParticleSwarm,
    /// Nelder–Mead from several scrambled-Sobol starts.
    MultiStart,
}

/// `[optimizer]`: every key has a default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OptimizerSection {
    /// Method.
    pub method: Method,
    /// Evaluator calls in total (search, surrogate steps and confirmations).
    pub budget: usize,
    /// Stopping tolerance: the Nelder–Mead standard deviation of the simplex costs, and the
    /// smallest simplex / trust-region size in unit-cube coordinates is `sqrt(tolerance)`.
    pub tolerance: f64,
    /// Seed of the stochastic parts (swarm, starts).
    pub seed: u64,
    /// Take quadratic-surrogate trust-region steps between local iterations.
    pub surrogate: bool,
    /// Fidelity of the search (`search_fidelity`, or its older name `screen_fidelity`).
    /// None in the file: the strip model when a pattern of the plan varies across the face
    /// ([`DesignSpace::varies_across_face`]), else the line model; [`Plan::from_toml_str`]
    /// sets it, so a loaded plan always has one.
    #[serde(alias = "search_fidelity")]
    pub screen_fidelity: Option<Fidelity>,
    /// Fidelity of the confirmation of the leaders (None: the search fidelity).
    pub confirm_fidelity: Option<Fidelity>,
    /// Grid refinement of the confirmation: the leaders are re-run on a grid this many times
    /// finer in every direction than the search's (1, 2 or 4; 1 confirms on the search grid,
    /// which only means something with another confirm fidelity).
    pub confirm_refinement: usize,
    /// Number of leaders confirmed (0: none); each costs two evaluations, the confirmation
    /// and the search's error estimate on half the grid.
    pub confirm_top: usize,
    /// Texture realizations each design is scored over (pinion seeds 1, 3, 5, ..., the gear
    /// seed + 1); the objective is their mean. None: 3 for the stochastic patterns
    /// (`random`, `fractal-wm`, `self-affine`), 1 for the deterministic ones.
    pub realizations: Option<usize>,
    /// Swarm size (particle-swarm).
    pub particles: usize,
    /// Number of starts (multi-start).
    pub starts: usize,
}

impl Default for OptimizerSection {
    fn default() -> Self {
        OptimizerSection {
            method: Method::NelderMead,
            budget: 200,
            tolerance: 1e-10,
            seed: 1,
            surrogate: true,
            screen_fidelity: None,
            confirm_fidelity: None,
            confirm_refinement: 2,
            confirm_top: 2,
            realizations: None,
            particles: 12,
            starts: 4,
        }
    }
}

/// Accepted values of `[optimizer] confirm_refinement`.
pub const CONFIRM_REFINEMENTS: [usize; 3] = [1, 2, 4];

impl OptimizerSection {
    /// The fidelity of the search (the line model when not set: see
    /// [`OptimizerSection::screen_fidelity`]).
    pub fn search_fidelity(&self) -> Fidelity {
        self.screen_fidelity.unwrap_or_default()
    }

    /// The fidelity of the confirmation (the search's when not set).
    pub fn confirmation_fidelity(&self) -> Fidelity {
        self.confirm_fidelity
            .unwrap_or_else(|| self.search_fidelity())
    }

    /// The grid level of the confirmation: `log2(confirm_refinement)`.
    pub fn confirm_level(&self) -> i32 {
        self.confirm_refinement.max(1).ilog2() as i32
    }

    /// Evaluations reserved for the confirmation: two per confirmed leader (the confirmation
    /// and the search's error estimate) when it confirms anything (another fidelity or a
    /// finer grid), else 0.
    pub fn confirmation_calls(&self) -> usize {
        if self.confirmation_fidelity() != self.search_fidelity() || self.confirm_level() > 0 {
            2 * self.confirm_top
        } else {
            0
        }
    }
}

/// The design-of-experiments plan kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DoeKind {
    /// `levels` equally spaced levels per variable, times the patterns.
    FullFactorial,
    /// Maximin Latin hypercube of `points` per pattern.
    LatinHypercube,
    /// Owen-scrambled Sobol points, `points` per pattern.
    Sobol,
}

/// `[doe]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DoeSection {
    /// Plan kind.
    pub kind: DoeKind,
    /// Points per pattern (latin-hypercube, sobol).
    #[serde(default = "default_points")]
    pub points: usize,
    /// Levels per variable (full-factorial).
    #[serde(default = "default_levels")]
    pub levels: usize,
    /// Seed.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Random Latin hypercubes drawn for the maximin choice.
    #[serde(default = "default_candidates")]
    pub candidates: usize,
    /// Fidelity of the DOE evaluations.
    #[serde(default)]
    pub fidelity: Fidelity,
}

fn default_points() -> usize {
    64
}
fn default_levels() -> usize {
    5
}
fn default_seed() -> u64 {
    1
}
fn default_candidates() -> usize {
    32
}

/// A whole plan file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// `[problem]`.
    pub problem: ProblemSection,
    /// `[space]`.
    pub space: SpaceSection,
    /// `[objectives]`.
    #[serde(default)]
    pub objectives: ObjectivesSection,
    /// `[constraints]`.
    #[serde(default)]
    pub constraints: ConstraintsSection,
    /// `[optimizer]`.
    #[serde(default)]
    pub optimizer: OptimizerSection,
    /// `[doe]` (required by `cimt doe`).
    #[serde(default)]
    pub doe: Option<DoeSection>,
    /// Directory the relative paths are resolved against (not a file key).
    #[serde(skip)]
    pub base_dir: PathBuf,
}

fn positive(field: &str, v: f64, what: &str) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(CimtError::invalid(field, v, format!("a finite {what} > 0")))
    }
}

impl Plan {
    /// Parses and validates a plan; relative paths resolve against `base_dir`.
    pub fn from_toml_str(s: &str, base_dir: &Path) -> Result<Plan> {
        let mut plan: Plan = toml::from_str(s).map_err(|e| CimtError::Parse {
            what: "plan file".into(),
            message: e.to_string(),
        })?;
        plan.base_dir = base_dir.to_path_buf();
        if plan.optimizer.screen_fidelity.is_none() {
            plan.optimizer.screen_fidelity = Some(plan.default_search_fidelity());
        }
        plan.validate()?;
        Ok(plan)
    }

    /// Reads, parses and validates a plan file.
    pub fn load(path: &Path) -> Result<Plan> {
        let text = std::fs::read_to_string(path).map_err(|e| CimtError::io(path, e))?;
        let dir = path.parent().unwrap_or(Path::new("")).to_path_buf();
        Self::from_toml_str(&text, &dir).map_err(|e| match e {
            CimtError::Parse { message, .. } => CimtError::Parse {
                what: path.display().to_string(),
                message,
            },
            other => other,
        })
    }

    /// The search fidelity of a plan that does not set one: the strip model when one of its
    /// patterns varies across the face and the strip model takes every one of them (a y
    /// period, [`strip_takes_pattern`]), else the line model ([`Plan::fidelity_warnings`] then
    /// says which two-dimensional patterns it judges by their profile). The patterns are the
    /// space's; a plan without patterns has the `[texture] pattern` of its problem file (an
    /// unreadable file gives the line model here and its error later, from the evaluator).
    pub fn default_search_fidelity(&self) -> Fidelity {
        let space = self.design_space();
        let patterns = self.searched_patterns();
        if patterns.iter().any(|p| space.varies_across_face(p))
            && patterns.iter().all(|p| strip_takes_pattern(p))
        {
            Fidelity::Strip
        } else {
            Fidelity::Line
        }
    }

    /// The patterns the plan searches: the space's, or the problem file's `[texture] pattern`
    /// when the space names none (empty for an analytic or unreadable one).
    fn searched_patterns(&self) -> Vec<String> {
        let space = self.design_space();
        if space.patterns.is_empty() {
            self.base_pattern().into_iter().collect()
        } else {
            space.patterns.clone()
        }
    }

    /// Plain-language warnings about how the plan judges its patterns: each pattern that
    /// varies across the face but is searched (or confirmed) with the line model, which sees
    /// only its profile along the contact centre line, as if it were extruded across the face.
    pub fn fidelity_warnings(&self) -> Vec<String> {
        if self.problem.analytic.is_some() {
            return Vec::new();
        }
        let space = self.design_space();
        let o = &self.optimizer;
        let confirms = o.confirmation_calls() > 0;
        let line = [
            ("searched", o.search_fidelity(), true),
            ("confirmed", o.confirmation_fidelity(), confirms),
        ]
        .into_iter()
        .filter(|(_, f, runs)| *runs && *f == Fidelity::Line)
        .map(|(what, _, _)| what)
        .collect::<Vec<_>>();
        if line.is_empty() {
            return Vec::new();
        }
        self.searched_patterns()
            .iter()
            .filter(|p| space.varies_across_face(p))
            .map(|p| {
                let why = if strip_takes_pattern(p) {
                    "the plan asks for it"
                } else {
                    "the strip model needs a pattern with a y period and this one has none"
                };
                format!(
                    "`{p}` varies across the face but was {} with the line model ({why}): the \
                     line model sees only its profile along the contact centre line, as if \
                     that profile ran across the whole face",
                    line.join(" and ")
                )
            })
            .collect()
    }

    /// Checks that a strip search or confirmation only meets patterns the strip model takes;
    /// the error names `optimizer.search_fidelity` or `optimizer.confirm_fidelity`.
    fn check_strip_patterns(&self) -> Result<()> {
        let o = &self.optimizer;
        for (field, fidelity) in [
            ("optimizer.search_fidelity", o.search_fidelity()),
            ("optimizer.confirm_fidelity", o.confirmation_fidelity()),
        ] {
            if fidelity != Fidelity::Strip {
                continue;
            }
            if let Some(p) = self
                .searched_patterns()
                .into_iter()
                .find(|p| !strip_takes_pattern(p))
            {
                return Err(CimtError::invalid(
                    field,
                    "strip",
                    format!(
                        "\"line\" for the pattern `{p}`: the strip model needs a pattern with \
                         a y period (profiles, grooves, dimple lattices)"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The `[texture] pattern` of the plan's problem file (None: analytic, unreadable or
    /// smooth by omission).
    fn base_pattern(&self) -> Option<String> {
        let file = self.problem.file.as_ref()?;
        let text = std::fs::read_to_string(self.base_dir.join(file)).ok()?;
        let doc: toml::Table = toml::from_str(&text).ok()?;
        doc.get("texture")?
            .get("pattern")?
            .as_str()
            .map(str::to_string)
    }

    /// The analytic function, if the plan is analytic.
    pub fn analytic(&self) -> Option<AnalyticFunction> {
        self.problem
            .analytic
            .as_deref()
            .and_then(|n| AnalyticFunction::from_name(n).ok())
    }

    /// The evaluator of an analytic plan.
    pub fn analytic_evaluator(&self) -> Option<AnalyticEvaluator> {
        self.analytic().map(|f| AnalyticEvaluator {
            function: f,
            center: self.problem.center.clone(),
            scale: self.problem.scale.clone(),
        })
    }

    /// The problem file of a problem-file plan, resolved.
    pub fn problem_file(&self) -> Option<PathBuf> {
        self.problem.file.as_ref().map(|f| self.base_dir.join(f))
    }

    /// The texture base problem of an analytic plan, resolved.
    pub fn texture_base(&self) -> Option<PathBuf> {
        self.problem
            .texture_base
            .as_ref()
            .map(|f| self.base_dir.join(f))
    }

    /// The design space.
    pub fn design_space(&self) -> DesignSpace {
        DesignSpace {
            variables: self.space.variables.clone(),
            patterns: self.space.patterns.clone(),
            fixed: self.space.fixed.clone(),
        }
    }

    /// Objective names with their weights (zero weights included), sorted by name.
    pub fn objective_names(&self) -> Vec<String> {
        self.objectives.weights.keys().cloned().collect()
    }

    /// Objective names with positive weight (the Pareto objectives).
    pub fn active_objectives(&self) -> Vec<String> {
        self.objectives
            .weights
            .iter()
            .filter(|(_, w)| **w > 0.0)
            .map(|(n, _)| n.clone())
            .collect()
    }

    /// The linear constraints of the plan: the manufacturing constraints on the texture
    /// fields of the space (variables or numeric fixed fields), then the generic ones.
    pub fn linear_constraints(&self) -> Vec<LinearConstraint> {
        let space = self.design_space();
        let mut fixed = Vec::new();
        crate::problem::overrides::flatten("", &space.fixed, &mut fixed);
        let known = |f: &str| {
            space.variables.iter().any(|v| v.name == f) || fixed.iter().any(|(n, _)| n == f)
        };
        let c = &self.constraints;
        let mut out = Vec::new();
        if let Some(s) = c.min_feature_size {
            for f in FEATURE_FIELDS.iter().filter(|f| known(f)) {
                out.push(LinearConstraint {
                    name: format!("min_feature_size:{f}"),
                    coefficients: vec![(f.to_string(), -1.0)],
                    upper: -s,
                });
            }
        }
        if let Some(r) = c.max_depth_to_diameter
            && known("texture.depth")
        {
            for f in FEATURE_FIELDS.iter().filter(|f| known(f)) {
                out.push(LinearConstraint {
                    name: format!("max_depth_to_diameter:{f}"),
                    coefficients: vec![("texture.depth".into(), 1.0), (f.to_string(), -r)],
                    upper: 0.0,
                });
            }
        }
        if let Some([lo, hi]) = c.density_range
            && known("texture.density")
        {
            out.push(LinearConstraint {
                name: "density_min".into(),
                coefficients: vec![("texture.density".into(), -1.0)],
                upper: -lo,
            });
            out.push(LinearConstraint {
                name: "density_max".into(),
                coefficients: vec![("texture.density".into(), 1.0)],
                upper: hi,
            });
        }
        for (k, l) in c.linear.iter().enumerate() {
            out.push(LinearConstraint {
                name: l
                    .name
                    .clone()
                    .unwrap_or_else(|| format!("linear_{}", k + 1)),
                coefficients: l
                    .coefficients
                    .iter()
                    .map(|(n, c)| (n.clone(), *c))
                    .collect(),
                upper: l.upper,
            });
        }
        out
    }

    /// Names of all constraint margins a design of this plan reports: the linear ones, then
    /// `min_scuffing_safety` when set.
    pub fn constraint_names(&self) -> Vec<String> {
        let mut names: Vec<String> = self
            .linear_constraints()
            .into_iter()
            .map(|c| c.name)
            .collect();
        if self.constraints.min_scuffing_safety.is_some() {
            names.push("min_scuffing_safety".into());
        }
        names
    }

    /// The `[doe]` section, or an error naming it.
    pub fn doe(&self) -> Result<&DoeSection> {
        self.doe.as_ref().ok_or_else(|| {
            CimtError::invalid(
                "doe",
                "(missing)",
                "a [doe] section with kind = \"full-factorial\" | \"latin-hypercube\" | \"sobol\"",
            )
        })
    }

    /// Checks every section; errors name the field and the accepted range.
    pub fn validate(&self) -> Result<()> {
        let p = &self.problem;
        match (&p.file, &p.analytic) {
            (Some(_), Some(_)) | (None, None) => {
                return Err(CimtError::invalid(
                    "problem",
                    "(file and analytic)",
                    "exactly one of problem.file (a problem file) or problem.analytic (a test function)",
                ));
            }
            (None, Some(name)) => {
                AnalyticFunction::from_name(name)?;
            }
            (Some(_), None) => {
                if p.texture_base.is_some() || !p.center.is_empty() || !p.scale.is_empty() {
                    return Err(CimtError::invalid(
                        "problem.texture_base",
                        "(given)",
                        "texture_base, center and scale belong to analytic plans only",
                    ));
                }
            }
        }
        for (n, s) in &p.scale {
            positive(&format!("problem.scale.{n}"), *s, "scale")?;
        }
        let space = self.design_space();
        space.validate()?;
        if p.file.is_some() {
            self.check_strip_patterns()?;
        }
        for n in p.center.keys().chain(p.scale.keys()) {
            if !space.variables.iter().any(|v| &v.name == n) {
                return Err(CimtError::invalid(
                    format!("problem.center/scale.{n}"),
                    n,
                    "the name of a space variable",
                ));
            }
        }
        // Objectives.
        let allowed = if p.analytic.is_some() {
            ANALYTIC_OBJECTIVES
        } else {
            SIMULATION_OBJECTIVES
        };
        if self.objectives.weights.is_empty() {
            return Err(CimtError::invalid(
                "objectives.weights",
                "{}",
                format!("at least one weight for {}", allowed.join(", ")),
            ));
        }
        for (n, w) in &self.objectives.weights {
            if !allowed.contains(&n.as_str()) {
                return Err(CimtError::invalid(
                    format!("objectives.weights.{n}"),
                    n,
                    format!("an objective of this plan: {}", allowed.join(", ")),
                ));
            }
            if !(w.is_finite() && *w >= 0.0) {
                return Err(CimtError::invalid(
                    format!("objectives.weights.{n}"),
                    w,
                    "a finite weight >= 0",
                ));
            }
        }
        let active = self.active_objectives();
        if active.is_empty() {
            return Err(CimtError::invalid(
                "objectives.weights",
                "(all zero)",
                "at least one weight > 0",
            ));
        }
        if self.objectives.mode == ObjectiveMode::Pareto && active.len() < 2 {
            return Err(CimtError::invalid(
                "objectives.mode",
                "\"pareto\"",
                "at least two objectives with weight > 0 for a Pareto front",
            ));
        }
        // Constraints.
        let c = &self.constraints;
        if let Some(s) = c.min_feature_size {
            positive("constraints.min_feature_size", s, "laser spot size in m")?;
        }
        if let Some(r) = c.max_depth_to_diameter {
            positive("constraints.max_depth_to_diameter", r, "ratio")?;
        }
        if let Some([lo, hi]) = c.density_range
            && !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo < hi && hi < 1.0)
        {
            return Err(CimtError::invalid(
                "constraints.density_range",
                format!("[{lo}, {hi}]"),
                "[min, max] with 0 <= min < max < 1",
            ));
        }
        if let Some(s) = c.min_scuffing_safety {
            positive("constraints.min_scuffing_safety", s, "safety factor")?;
            if p.analytic.is_some() {
                return Err(CimtError::invalid(
                    "constraints.min_scuffing_safety",
                    s,
                    "only for problem-file plans (analytic functions have no scuffing safety)",
                ));
            }
        }
        for (k, l) in c.linear.iter().enumerate() {
            let field = format!("constraints.linear[{k}]");
            if l.coefficients.is_empty() {
                return Err(CimtError::invalid(
                    format!("{field}.coefficients"),
                    "{}",
                    "at least one field with a coefficient",
                ));
            }
            if !l.upper.is_finite() {
                return Err(CimtError::invalid(
                    format!("{field}.upper"),
                    l.upper,
                    "finite",
                ));
            }
            for (n, v) in &l.coefficients {
                if !v.is_finite() {
                    return Err(CimtError::invalid(
                        format!("{field}.coefficients.{n}"),
                        v,
                        "finite",
                    ));
                }
                let fixed = {
                    let mut flat = Vec::new();
                    crate::problem::overrides::flatten("", &space.fixed, &mut flat);
                    flat.iter().any(|(f, _)| f == n)
                };
                if !space.variables.iter().any(|v| &v.name == n) && !fixed {
                    return Err(CimtError::invalid(
                        format!("{field}.coefficients.{n}"),
                        n,
                        "the name of a space variable or a fixed field",
                    ));
                }
            }
        }
        let linear = self.linear_constraints();
        let applies = |prefix: &str| linear.iter().any(|l| l.name.starts_with(prefix));
        for (set, prefix, field, needs) in [
            (
                c.min_feature_size.is_some(),
                "min_feature_size",
                "constraints.min_feature_size",
                "a feature-size field (texture.diameter, texture.width, texture.minor) among the variables or fixed fields",
            ),
            (
                c.max_depth_to_diameter.is_some(),
                "max_depth_to_diameter",
                "constraints.max_depth_to_diameter",
                "texture.depth and a feature-size field among the variables or fixed fields",
            ),
            (
                c.density_range.is_some(),
                "density_",
                "constraints.density_range",
                "texture.density among the variables or fixed fields",
            ),
        ] {
            if set && !applies(prefix) {
                return Err(CimtError::invalid(
                    field,
                    "(given)",
                    format!("applies to nothing here: it needs {needs}"),
                ));
            }
        }
        constraints::check_feasible(&space, &linear)?;
        // Optimizer.
        let o = &self.optimizer;
        if o.budget == 0 {
            return Err(CimtError::invalid(
                "optimizer.budget",
                0,
                "at least 1 evaluation",
            ));
        }
        if let Some(r) = o.realizations
            && !(1..=MAX_REALIZATIONS).contains(&r)
        {
            return Err(CimtError::invalid(
                "optimizer.realizations",
                r,
                format!("in [1, {MAX_REALIZATIONS}]"),
            ));
        }
        if !CONFIRM_REFINEMENTS.contains(&o.confirm_refinement) {
            return Err(CimtError::invalid(
                "optimizer.confirm_refinement",
                o.confirm_refinement,
                "1, 2 or 4 (the confirmation grid over the search grid)",
            ));
        }
        let levels = space.pattern_levels().len();
        let confirm = o.confirmation_calls();
        if o.budget < levels + confirm {
            return Err(CimtError::invalid(
                "optimizer.budget",
                o.budget,
                format!(
                    "at least one evaluation per pattern plus the confirmations: >= {}",
                    levels + confirm
                ),
            ));
        }
        if !(o.tolerance.is_finite() && o.tolerance > 0.0 && o.tolerance < 1.0) {
            return Err(CimtError::invalid(
                "optimizer.tolerance",
                o.tolerance,
                "in (0, 1)",
            ));
        }
        if o.particles < 2 {
            return Err(CimtError::invalid(
                "optimizer.particles",
                o.particles,
                "at least 2",
            ));
        }
        if o.starts == 0 {
            return Err(CimtError::invalid("optimizer.starts", 0, "at least 1"));
        }
        if let Some(d) = &self.doe {
            match d.kind {
                DoeKind::FullFactorial => {
                    if d.levels < 2 {
                        return Err(CimtError::invalid("doe.levels", d.levels, "at least 2"));
                    }
                    let total = (d.levels as f64).powi(space.variables.len() as i32);
                    if total > 1e6 {
                        return Err(CimtError::invalid(
                            "doe.levels",
                            d.levels,
                            "levels^variables <= 1e6 points",
                        ));
                    }
                }
                DoeKind::LatinHypercube | DoeKind::Sobol => {
                    if d.points == 0 || d.points > 1_000_000 {
                        return Err(CimtError::invalid("doe.points", d.points, "in 1..=1000000"));
                    }
                }
            }
            if d.candidates == 0 {
                return Err(CimtError::invalid("doe.candidates", 0, "at least 1"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
[problem]
analytic = "constrained-quadratic"
[space]
variables = [ { name = "x0", lower = -2.0, upper = 2.0 }, { name = "x1", lower = -2.0, upper = 2.0 } ]
[objectives]
weights = { f = 1.0 }
[[constraints.linear]]
coefficients = { x0 = 1.0, x1 = 1.0 }
upper = 2.0
"#;

    fn err(s: &str) -> String {
        Plan::from_toml_str(s, Path::new("."))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn good_plan_parses_with_defaults() {
        let p = Plan::from_toml_str(GOOD, Path::new(".")).unwrap();
        assert_eq!(p.optimizer.budget, 200);
        assert_eq!(p.linear_constraints()[0].name, "linear_1");
        assert_eq!(p.constraint_names(), vec!["linear_1".to_string()]);
    }

    /// The search fidelity follows the patterns when the plan does not set it: the strip
    /// model for a pattern that varies across the face, the line model for profiles; the
    /// confirmation defaults to the search's fidelity on twice its grid.
    #[test]
    fn search_fidelity_defaults_to_the_strip_for_two_dimensional_patterns() {
        let with = |patterns: &str, extra: &str| {
            let text = format!(
                "[problem]\nanalytic = \"sphere\"\n[space]\npatterns = [{patterns}]\n\
                 variables = [ {{ name = \"texture.depth\", lower = 1e-6, upper = 2e-6 }} ]\n\
                 fixed = {{ {extra} }}\n[objectives]\nweights = {{ f = 1.0 }}\n"
            );
            Plan::from_toml_str(&text, Path::new("."))
                .unwrap()
                .optimizer
        };
        let dimples = with("\"dimples\"", "\"texture.density\" = 0.2");
        assert_eq!(dimples.search_fidelity(), Fidelity::Strip);
        assert_eq!(dimples.confirmation_fidelity(), Fidelity::Strip);
        assert_eq!(
            (dimples.confirm_level(), dimples.confirmation_calls()),
            (1, 4)
        );
        assert_eq!(with("\"grooves\"", "").search_fidelity(), Fidelity::Line);
        assert_eq!(
            with("\"grooves\"", "\"texture.angle_deg\" = 30.0").search_fidelity(),
            Fidelity::Strip
        );
        assert_eq!(
            with("\"grooves\", \"dimples\"", "\"texture.density\" = 0.2").search_fidelity(),
            Fidelity::Strip,
            "one two-dimensional pattern decides"
        );
        // Chevrons and the fractal patterns vary across the face, but the strip model has no
        // width for them (no y period): the line model searches them, and says so.
        assert_eq!(
            with("\"grooves\", \"chevrons\"", "").search_fidelity(),
            Fidelity::Line
        );
        for patterns in ["\"fractal-wm\"", "\"self-affine\""] {
            let text = format!(
                "[problem]\nanalytic = \"sphere\"\n[space]\npatterns = [{patterns}]\n\
                 variables = [ {{ name = \"texture.rq\", lower = 1e-7, upper = 1e-6 }} ]\n\
                 [objectives]\nweights = {{ f = 1.0 }}\n"
            );
            let o = Plan::from_toml_str(&text, Path::new("."))
                .unwrap()
                .optimizer;
            assert_eq!(o.search_fidelity(), Fidelity::Line, "{patterns}");
        }
        let set = Plan::from_toml_str(
            &format!("{GOOD}[optimizer]\nsearch_fidelity = \"strip\"\nconfirm_refinement = 1\n"),
            Path::new("."),
        )
        .unwrap()
        .optimizer;
        assert_eq!(set.search_fidelity(), Fidelity::Strip);
        assert_eq!(
            set.confirmation_calls(),
            0,
            "same fidelity, same grid: nothing to confirm"
        );
        let e = err(&format!("{GOOD}[optimizer]\nconfirm_refinement = 3\n"));
        assert!(
            e.contains("optimizer.confirm_refinement") && e.contains("1, 2 or 4"),
            "{e}"
        );
    }

    /// A simulation plan never sends a pattern to the strip model that it cannot take: asked
    /// for, the plan is refused naming the field; by default the line model searches it and
    /// the plan warns that a two-dimensional pattern is judged by its profile.
    #[test]
    fn strip_fidelity_is_refused_for_patterns_without_a_y_period() {
        let plan = |patterns: &str, optimizer: &str| {
            let text = format!(
                "[problem]\nfile = \"paper-case.toml\"\n[space]\npatterns = [{patterns}]\n\
                 variables = [ {{ name = \"texture.depth\", lower = 1e-6, upper = 2e-6 }} ]\n\
                 [objectives]\nweights = {{ mean_friction = 1.0 }}\n[optimizer]\n{optimizer}\n"
            );
            Plan::from_toml_str(
                &text,
                Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join("problems")
                    .as_path(),
            )
        };
        let e = plan("\"chevrons\"", "search_fidelity = \"strip\"")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("optimizer.search_fidelity")
                && e.contains("`chevrons`")
                && e.contains("y period"),
            "{e}"
        );
        let e = plan("\"sierpinski\"", "confirm_fidelity = \"strip\"")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("optimizer.confirm_fidelity") && e.contains("`sierpinski`"),
            "{e}"
        );
        let chevrons = plan("\"chevrons\"", "").unwrap();
        assert_eq!(chevrons.optimizer.search_fidelity(), Fidelity::Line);
        let w = chevrons.fidelity_warnings();
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].contains("`chevrons`")
                && w[0].contains("searched and confirmed")
                && w[0].contains("y period"),
            "{w:?}"
        );
        let dimples = plan("\"dimples\", \"sine\"", "").unwrap();
        assert_eq!(dimples.optimizer.search_fidelity(), Fidelity::Strip);
        assert!(dimples.fidelity_warnings().is_empty());
        let asked = plan(
            "\"dimples\"",
            "search_fidelity = \"line\"\nconfirm_fidelity = \"strip\"",
        )
        .unwrap();
        let w = asked.fidelity_warnings();
        assert!(
            w.len() == 1
                && w[0].contains("was searched with")
                && w[0].contains("the plan asks for it"),
            "{w:?}"
        );
    }

    #[test]
    fn bad_plans_name_the_field() {
        let e = err(&GOOD.replace(
            "upper = 2.0 }, { name = \"x1\"",
            "upper = -2.0 }, { name = \"x1\"",
        ));
        assert!(e.contains("space.variables[0] (x0).upper"), "{e}");
        let e = err(&GOOD.replace("upper = 2.0\n", "upper = -5.0\n"));
        assert!(e.contains("`constraints`"), "{e}");
        let e = err(&GOOD.replace("f = 1.0", "mean_friction = 1.0"));
        assert!(e.contains("objectives.weights.mean_friction"), "{e}");
        let e = err(&GOOD.replace("f = 1.0", "f = -1.0"));
        assert!(e.contains("objectives.weights.f"), "{e}");
        let e = err(&format!("{GOOD}\n[optimizer]\nbudget = 0\n"));
        assert!(e.contains("optimizer.budget"), "{e}");
        let e = err(&GOOD.replace("[space]", "[space]\npatterns = [\"zigzag\"]"));
        assert!(e.contains("space.patterns"), "{e}");
        let e = err(&GOOD.replace("[objectives]", "[objectives]\ncolour = 1"));
        assert!(e.contains("colour"), "{e}");
    }

    #[test]
    fn manufacturing_constraints_bind_texture_fields() {
        let s = r#"
[problem]
file = "paper-case.toml"
[space]
patterns = ["dimples"]
variables = [ { name = "texture.diameter", lower = 10e-6, upper = 100e-6 },
              { name = "texture.depth", lower = 1e-6, upper = 20e-6 },
              { name = "texture.density", lower = 0.02, upper = 0.6 } ]
[objectives]
weights = { mean_friction = 1.0 }
[constraints]
min_feature_size = 20e-6
max_depth_to_diameter = 0.1
density_range = [0.05, 0.3]
"#;
        let p = Plan::from_toml_str(s, Path::new(".")).unwrap();
        let names = p.constraint_names();
        assert_eq!(
            names,
            [
                "min_feature_size:texture.diameter",
                "max_depth_to_diameter:texture.diameter",
                "density_min",
                "density_max"
            ]
        );
        // A spot larger than every allowed diameter is infeasible.
        let e = err(&s.replace("min_feature_size = 20e-6", "min_feature_size = 200e-6"));
        assert!(
            e.contains("`constraints`") && e.contains("min_feature_size"),
            "{e}"
        );
    }
}
