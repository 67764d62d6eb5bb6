//! Staged solves as data: a sequence of styles on one model, each stage
//! warm-started from the solution of the previous one (a homotopy from an
//! easy problem to the one wanted, or a mesh continuation when only the
//! intervals change).

use crate::build::GaitProblem;
use crate::error::{GaitError, Result};
use crate::metrics::GaitSolution;
use crate::model::GaitModel;
use crate::style::GaitStyle;
use ocp_core::{Guess, SolveOptions};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// What one stage did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StageReport {
    /// The stage's style name.
    pub name: String,
    /// Solver status (Debug form).
    pub status: String,
    /// Interior-point iterations.
    pub iterations: usize,
    /// Objective.
    pub objective: f64,
    /// Solve time \[s\].
    pub solve_seconds: f64,
}

/// The final problem and solution of a staged solve, and every stage's report.
pub struct Staged<M: GaitModel> {
    /// The last stage's problem.
    pub problem: GaitProblem<M>,
    /// The last stage's solution.
    pub solution: GaitSolution,
    /// One report per stage, in order.
    pub stages: Vec<StageReport>,
}

/// Solve `stages` in order on `model`: the first from `first_guess(problem)`,
/// every later one from the previous solution. A stage that does not end in
/// success or an acceptable point stops the sequence with an error naming it.
pub fn solve_stages<M: GaitModel>(
    model: Arc<M>,
    stages: Vec<GaitStyle>,
    first_guess: impl FnOnce(&GaitProblem<M>) -> Result<Guess>,
    options: &SolveOptions,
) -> Result<Staged<M>> {
    let count = stages.len();
    let mut it = stages.into_iter().enumerate();
    let (_, first) = it.next().ok_or_else(|| GaitError::Inconsistent {
        field: "stages".into(),
        reason: "no stage to solve".into(),
    })?;
    let mut problem = GaitProblem::new(model.clone(), first)?;
    let mut guess = first_guess(&problem)?;
    let mut reports = vec![];
    loop {
        let sol = problem.solve(&guess, options)?;
        let status = sol.solution.status;
        reports.push(StageReport {
            name: problem.style().name.clone(),
            status: format!("{status:?}"),
            iterations: sol.solution.iterations,
            objective: sol.solution.objective,
            solve_seconds: sol.solution.solve_seconds,
        });
        let ok = status.is_success(); // success or acceptable
        let index = reports.len() - 1;
        if !ok && index + 1 < count {
            return Err(GaitError::Inconsistent {
                field: format!("stages[{index}] ('{}')", problem.style().name),
                reason: format!("ended with status {status:?}; later stages need its solution"),
            });
        }
        match it.next() {
            None => {
                return Ok(Staged {
                    problem,
                    solution: sol,
                    stages: reports,
                });
            }
            Some((_, style)) => {
                guess = Guess::Solution(Box::new(sol.solution));
                problem = GaitProblem::new(model.clone(), style)?;
            }
        }
    }
}
