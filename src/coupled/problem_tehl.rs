//! The contact model a gear problem asks for: `[solver] model = "line"` or `"strip"`.

use crate::error::Result;
use crate::lubrication::Rheology;
use crate::problem::{Model, Problem, TextureMotion};

use super::contact_model::{ContactModel, PositionInput, PositionOutput, PositionSeed};
use super::flank_grid::FlankSurface;
use super::line_tehl::{LineTehl, LineTehlOptions, LineTehlState};
use super::strip_tehl::{StripTehl, StripTehlState};

/// The problem's TEHL model: line or strip, chosen by `[solver] model`.
#[derive(Debug, Clone)]
pub enum ProblemTehl {
    /// x only (texture profiles).
    Line(LineTehl),
    /// x and y, periodic in y.
    Strip(StripTehl),
}

/// The warm state of either model.
#[derive(Debug, Clone)]
pub enum ProblemTehlState {
    /// Of the line model.
    Line(LineTehlState),
    /// Of the strip model.
    Strip(StripTehlState),
}

impl ProblemTehl {
    /// Builds the model `problem.solver.model` of `problem` with `options`.
    pub fn new(problem: &Problem, options: LineTehlOptions) -> Result<Self> {
        Ok(match problem.solver.model {
            Model::Line => ProblemTehl::Line(
                LineTehl::new(problem, options)?.with_motion(problem.solver.texture_motion),
            ),
            Model::Strip => ProblemTehl::Strip(StripTehl::new(problem, options)?),
        })
    }

    /// `"line"` or `"strip"`.
    pub fn name(&self) -> &'static str {
        match self {
            ProblemTehl::Line(_) => "line",
            ProblemTehl::Strip(_) => "strip",
        }
    }

    /// Grid nodes `(nx, ny)` (ny = 1 for the line model).
    pub fn nodes(&self) -> (usize, usize) {
        match self {
            ProblemTehl::Line(m) => (m.settings().nodes, 1),
            ProblemTehl::Strip(m) => (m.settings().nx, m.settings().ny),
        }
    }

    /// The rheology of the film.
    pub fn rheology(&self) -> Rheology {
        match self {
            ProblemTehl::Line(m) => m.settings().rheology,
            ProblemTehl::Strip(m) => m.settings().rheology,
        }
    }

    /// How the flanks' textures move: `"moving"` or `"stationary"` (the strip model and
    /// smooth flanks are always stationary).
    pub fn texture_motion(&self) -> TextureMotion {
        match self {
            ProblemTehl::Line(m) if m.textured() => m.motion(),
            _ => TextureMotion::Stationary,
        }
    }

    /// The textured flanks as this model scores them, each with its seed and grid (empty
    /// when smooth); `problem` is the problem this model was built from.
    pub fn flank_surfaces(&self, problem: &Problem) -> Result<Vec<FlankSurface>> {
        match self {
            ProblemTehl::Line(m) => m.flank_surfaces(),
            ProblemTehl::Strip(m) => m.flank_surfaces(problem),
        }
    }

    /// True when the flanks are textured.
    pub fn textured(&self) -> bool {
        match self {
            ProblemTehl::Line(m) => m.textured(),
            ProblemTehl::Strip(m) => m.textured(),
        }
    }
}

impl ContactModel for ProblemTehl {
    type State = ProblemTehlState;

    fn solve(
        &self,
        input: &PositionInput,
        warm: Option<&ProblemTehlState>,
    ) -> Result<(PositionOutput, Option<ProblemTehlState>)> {
        match self {
            ProblemTehl::Line(m) => {
                let w = match warm {
                    Some(ProblemTehlState::Line(s)) => Some(s),
                    _ => None,
                };
                let (out, st) = m.solve(input, w)?;
                Ok((out, st.map(ProblemTehlState::Line)))
            }
            ProblemTehl::Strip(m) => {
                let w = match warm {
                    Some(ProblemTehlState::Strip(s)) => Some(s),
                    _ => None,
                };
                let (out, st) = m.solve(input, w)?;
                Ok((out, st.map(ProblemTehlState::Strip)))
            }
        }
    }

    fn bulk_temperature(&self) -> f64 {
        match self {
            ProblemTehl::Line(m) => m.bulk_temperature(),
            ProblemTehl::Strip(m) => m.bulk_temperature(),
        }
    }

    fn seed(&self, state: &ProblemTehlState) -> Option<PositionSeed> {
        match (self, state) {
            (ProblemTehl::Line(m), ProblemTehlState::Line(s)) => m.seed(s),
            (ProblemTehl::Strip(m), ProblemTehlState::Strip(s)) => m.seed(s),
            _ => None,
        }
    }

    fn solve_seeded(
        &self,
        input: &PositionInput,
        seed: &PositionSeed,
    ) -> Result<(PositionOutput, Option<ProblemTehlState>)> {
        match self {
            ProblemTehl::Line(m) => {
                let (out, st) = m.solve_seeded(input, seed)?;
                Ok((out, st.map(ProblemTehlState::Line)))
            }
            ProblemTehl::Strip(m) => {
                let (out, st) = m.solve_seeded(input, seed)?;
                Ok((out, st.map(ProblemTehlState::Strip)))
            }
        }
    }
}
