//! The coupled gear–TEHL simulation as an [`Evaluator`]: a design's problem (the plan's base
//! problem with the fixed fields and the design's values set) is run by
//! [`crate::coupled::simulate_problem`] and its headline numbers become the objectives.

use std::collections::BTreeMap;
use std::time::Instant;

use crate::coupled::{CoupledMetrics, LineTehlOptions, simulate_problem};
use crate::error::Result;
use crate::gear::GearPair;
use crate::optimize::evaluator::{Evaluation, Evaluator, Fidelity};
use crate::optimize::plan::DEFAULT_STOCHASTIC_REALIZATIONS;
use crate::optimize::space::{Design, DesignSpace};
use crate::problem::Model;
use crate::texture::TextureSpec;

/// Evaluates designs by the coupled simulation.
///
/// Objectives: `mean_friction` (mean |mu| along the path), `oloa_rms` (m),
/// `flash_temperature_max` (K), `scuffing_safety` (the field result's minimum), plus
/// `loa_rms` (m), `dmf_max` (N), `contact_load_ratio` and `damping_pitch` (N s/m) for
/// reporting. `converged` is the coupled run's. The fidelity sets `[solver] model`: `Strip`
/// runs the strip model (x and y), any other the line model.
#[derive(Debug, Clone)]
pub struct SimulationEvaluator {
    space: DesignSpace,
    base: toml::Table,
    /// Contact positions per run (None: the problem's `[solver] ehl_positions`).
    pub positions: Option<usize>,
    /// Texture realizations per design (None: by pattern, see
    /// [`SimulationEvaluator::realizations_for`]).
    pub realizations: Option<usize>,
}

impl SimulationEvaluator {
    /// An evaluator of `space` on the base problem document `base`.
    pub fn new(space: DesignSpace, base: toml::Table, positions: Option<usize>) -> Self {
        SimulationEvaluator {
            space,
            base,
            positions,
            realizations: None,
        }
    }

    /// The evaluator scoring every design over `realizations` texture realizations (None: 3
    /// for stochastic patterns, 1 for deterministic ones; `[optimizer] realizations`).
    pub fn with_realizations(mut self, realizations: Option<usize>) -> Self {
        self.realizations = realizations;
        self
    }

    /// The problem a design is evaluated on at `fidelity` and grid `level`, and its grid nodes
    /// along x: the plan's base problem with the design set ([`DesignSpace::problem`]),
    /// `[solver] model` from the fidelity (`Strip`: the strip model, else the line model),
    /// and the grid refined `2^level` times: [`refined_nodes`] along x and, for the strip
    /// model, `[solver] ny` scaled alike (at least 2 rows). The optimizer's export draws the
    /// best design's flanks from the same problem, so what is exported is what was scored.
    pub fn problem_at(
        &self,
        design: &Design,
        fidelity: Fidelity,
        level: i32,
    ) -> Result<(crate::problem::Problem, usize)> {
        let mut problem = self.space.problem(&self.base, design)?;
        problem.solver.model = match fidelity {
            Fidelity::Strip => Model::Strip,
            Fidelity::Line => Model::Line,
        };
        if level != 0 && problem.solver.model == Model::Strip {
            let ny = problem
                .strip_grid(problem.texture.spec != TextureSpec::Smooth)
                .ny;
            problem.solver.ny = Some(if level > 0 {
                ny << level
            } else {
                (ny >> level.unsigned_abs()).max(2)
            });
        }
        let nodes = refined_nodes(&problem, level);
        Ok((problem, nodes))
    }

    /// The realizations a design with texture `spec` is scored over: the set count, else
    /// [`DEFAULT_STOCHASTIC_REALIZATIONS`] for a stochastic pattern and 1 otherwise (a
    /// deterministic pattern is the same for every seed).
    pub fn realizations_for(&self, spec: &TextureSpec) -> usize {
        match self.realizations {
            Some(r) => r,
            None if spec.is_stochastic() => DEFAULT_STOCHASTIC_REALIZATIONS,
            None => 1,
        }
    }
}

/// The grid nodes along x of `problem`'s runs refined `2^level` times: its own grid
/// ([`LineTehlOptions::of`]) doubled per level, halved per negative level (at least 16).
pub fn refined_nodes(problem: &crate::problem::Problem, level: i32) -> usize {
    let nodes = LineTehlOptions::of(problem).nodes;
    if level >= 0 {
        nodes << level
    } else {
        (nodes >> level.unsigned_abs()).max(16)
    }
}

/// The figures of one coupled run of `problem` on `nodes` grid nodes along x with the flank
/// seeds `seed`, `seed + 1`.
fn figures(
    problem: &crate::problem::Problem,
    pair: &GearPair,
    seed: u64,
    nodes: usize,
    positions: Option<usize>,
) -> Result<(BTreeMap<String, f64>, bool)> {
    let r = simulate_problem(
        problem,
        LineTehlOptions {
            seed,
            nodes,
            ..LineTehlOptions::of(problem)
        },
        positions,
        &|_| {},
    )?;
    let m = CoupledMetrics::of(
        &r,
        pair,
        problem.lubricant.temperature,
        problem.lubricant.scuffing_temperature,
    );
    let mut out = BTreeMap::new();
    for (k, v) in [
        ("mean_friction", m.mean_friction),
        ("oloa_rms", m.oloa_rms),
        ("flash_temperature_max", m.flash_temperature_max),
        (
            "scuffing_safety",
            m.scuffing_safety_min.unwrap_or(f64::INFINITY),
        ),
        ("loa_rms", m.loa_rms),
        ("dmf_max", m.dmf_max),
        ("contact_load_ratio", m.contact_load_ratio_mean),
        ("damping_pitch", m.damping_at[2]),
    ] {
        out.insert(k.to_string(), v);
    }
    Ok((out, m.converged))
}

impl Evaluator for SimulationEvaluator {
    /// [`SimulationEvaluator::evaluate_refined`] on the problem's own grid (level 0).
    fn evaluate(&self, design: &Design, fidelity: Fidelity) -> Result<Evaluation> {
        self.evaluate_refined(design, fidelity, 0)
    }

    /// One coupled run per texture realization (pinion seeds 1, 3, 5, ..., gear seed + 1, so
    /// that no two realizations share a flank); the objectives are the realizations' means
    /// (the scuffing safety their minimum: the worst realization decides a constraint), each
    /// realization's figures in `samples` when there are several.
    ///
    /// The problem and its grid are [`SimulationEvaluator::problem_at`]'s. The flanks are
    /// drawn on the flank grid of that resolution: for a pattern without a period its
    /// spacing follows the solver grid, so on another level a stochastic texture is another
    /// realization of the same statistics.
    fn evaluate_refined(
        &self,
        design: &Design,
        fidelity: Fidelity,
        level: i32,
    ) -> Result<Evaluation> {
        let started = Instant::now();
        let (problem, nodes) = self.problem_at(design, fidelity, level)?;
        let pair = GearPair::new(problem.gear_pair_spec()?)?;
        let n = self.realizations_for(&problem.texture.spec);
        let mut samples = Vec::with_capacity(n);
        let mut converged = true;
        for k in 0..n {
            let (f, c) = figures(&problem, &pair, 1 + 2 * k as u64, nodes, self.positions)?;
            samples.push(f);
            converged &= c;
        }
        let mut objectives = BTreeMap::new();
        for key in samples[0].keys() {
            let values = samples.iter().map(|f| f[key]);
            let v = if key == "scuffing_safety" {
                values.fold(f64::INFINITY, f64::min)
            } else {
                values.sum::<f64>() / n as f64
            };
            objectives.insert(key.clone(), v);
        }
        Ok(Evaluation {
            objectives,
            samples: if n > 1 { samples } else { Vec::new() },
            converged,
            seconds: started.elapsed().as_secs_f64(),
            nodes: Some(nodes),
            ..Evaluation::default()
        })
    }
}
