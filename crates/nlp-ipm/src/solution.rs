//! What a solve returns: a status with the last iterate, its multipliers and
//! statistics.

use serde::{Deserialize, Serialize};

/// How a solve ended (IPOPT's `ApplicationReturnStatus`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Status {
    /// Converged to the requested tolerance (`Solve_Succeeded`).
    Success,
    /// Converged to the acceptable tolerance (`Solved_To_Acceptable_Level`).
    Acceptable,
    /// Converged to a point of local infeasibility (`Infeasible_Problem_Detected`).
    Infeasible,
    /// Iteration limit reached (`Maximum_Iterations_Exceeded`).
    MaxIterations,
    /// Wall-time limit reached (`Maximum_WallTime_Exceeded`).
    MaxWallTime,
    /// The feasibility restoration phase failed (`Restoration_Failed`).
    RestorationFailed,
    /// An evaluation returned a non-finite value that the line search could
    /// not avoid, e.g. at the starting point (`Invalid_Number_Detected`).
    InvalidNumber,
    /// The search direction became too small (`Search_Direction_Becomes_Too_Small`).
    StepTooSmall,
    /// ‖x‖∞ exceeded `diverging_iterates_tol` (`Diverging_Iterates`).
    Diverging,
    /// The per-iteration callback asked to stop (`User_Requested_Stop`).
    UserStop,
    /// The step could not be computed even with perturbation (`Error_In_Step_Computation`).
    StepComputationFailed,
    /// More equality constraints than free variables (`Not_Enough_Degrees_Of_Freedom`).
    NotEnoughDegreesOfFreedom,
}

impl Status {
    /// True for `Success` and `Acceptable`.
    pub fn is_success(self) -> bool {
        matches!(self, Status::Success | Status::Acceptable)
    }
}

/// Wall-clock split of a solve, in seconds.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Timings {
    /// Total wall time of `solve`.
    pub total: f64,
    /// Time spent in problem evaluations (f, ∇f, g, J, ∇²L).
    pub evaluation: f64,
    /// Time spent in numeric factorizations of the KKT matrix.
    pub factorization: f64,
    /// Number of numeric factorizations of the main KKT matrix (the
    /// restoration phase's are timed above but not counted).
    #[serde(default)]
    pub factorizations: usize,
    /// Time spent in triangular solves and iterative refinement.
    pub solve: f64,
    /// Time of the one symbolic analysis (ordering, elimination tree).
    pub symbolic: f64,
}

/// One row of the iteration table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IterationRecord {
    /// Iteration number.
    pub iter: usize,
    /// Unscaled objective.
    pub objective: f64,
    /// Unscaled primal infeasibility (max norm).
    pub inf_pr: f64,
    /// Scaled dual infeasibility (max norm).
    pub inf_du: f64,
    /// Barrier parameter μ.
    pub mu: f64,
    /// Max norm of the primal step.
    pub d_norm: f64,
    /// Hessian regularisation δ_w (0 when none).
    pub regularization: f64,
    /// Step size for the bound multipliers.
    pub alpha_du: f64,
    /// Primal step size.
    pub alpha_pr: f64,
    /// Line-search trials.
    pub ls_trials: usize,
    /// True if this iteration is in the restoration phase.
    pub restoration: bool,
    /// IPOPT's step-type character after alpha_pr: `f`/`h` (f-/h-type step),
    /// `F`/`H` (with second-order correction), `t`/`T` (tiny step), `r`
    /// (returned from restoration), `R` (restoration start), ' ' (iteration 0).
    #[serde(default = "default_tag")]
    pub tag: char,
}

fn default_tag() -> char {
    ' '
}

/// The result of [`crate::solve`]: status, last iterate, multipliers and statistics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolveResult {
    /// How the solve ended.
    pub status: Status,
    /// Last iterate (original, unscaled variables; fixed variables at their value).
    pub x: Vec<f64>,
    /// f(x), unscaled.
    pub objective: f64,
    /// g(x), unscaled.
    pub constraint_values: Vec<f64>,
    /// Constraint multipliers (IPOPT's sign convention: ∇f + Jᵀλ − z_L + z_U = 0).
    pub lambda: Vec<f64>,
    /// Lower-bound multipliers (>= 0).
    pub z_lower: Vec<f64>,
    /// Upper-bound multipliers (>= 0).
    pub z_upper: Vec<f64>,
    /// Number of iterations (restoration iterations included).
    pub iterations: usize,
    /// Final unscaled primal infeasibility (max norm) of the internal
    /// constraints c(x) = 0, d(x) − s = 0, as IPOPT reports it: the bounds
    /// are relaxed by `bound_relax_factor`, so the original bounds of g and
    /// x may be violated by up to that relaxation.
    pub primal_infeasibility: f64,
    /// Final dual infeasibility (max norm, unscaled).
    pub dual_infeasibility: f64,
    /// Final complementarity (max norm, unscaled).
    pub complementarity: f64,
    /// Final scaled NLP error E_0.
    pub nlp_error: f64,
    /// Final barrier parameter.
    pub mu: f64,
    /// Evaluation counts: objective, gradient, constraints, Jacobian, Hessian.
    pub evaluations: EvaluationCounts,
    /// Time split.
    pub timings: Timings,
    /// Per-iteration history (only with `Options::record_history`).
    pub history: Vec<IterationRecord>,
}

/// Number of calls of each problem method.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct EvaluationCounts {
    /// `objective` calls.
    pub objective: usize,
    /// `gradient` calls.
    pub gradient: usize,
    /// `constraints` calls.
    pub constraints: usize,
    /// `jacobian_values` calls.
    pub jacobian: usize,
    /// `hessian_values` calls.
    pub hessian: usize,
}
