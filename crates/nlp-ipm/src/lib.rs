// Index loops over several parallel arrays are the clearest form here.
#![allow(clippy::needless_range_loop)]
//! # nlp-ipm
//!
//! A primal-dual interior-point solver for sparse nonlinear programs,
//! implementing the filter line-search algorithm of Wächter & Biegler (2006)
//! as IPOPT does, with the KKT system factored by its own multifrontal LDLᵀ
//! with threshold pivoting (on faer's AMD ordering and symbolic analysis).
//!
//! ```text
//! min f(x)   s.t.   g_L <= g(x) <= g_U,   x_L <= x <= x_U
//! ```
//!
//! Write the problem as an [`NlpProblem`] (shaped like IPOPT's TNLP) and call
//! [`solve`].

pub mod derivative_check;
pub mod error;
pub mod options;
pub mod problem;
pub mod solution;

mod convergence;
mod info;
mod init;
mod iterate;
mod iterate_data;
mod kkt;
mod ldl;
mod line_search;
mod linear_solver;
mod mu_update;
mod output;
mod perturbation;
mod problem_data;
mod residuals;
mod restoration;
mod search_direction;
mod solver;

pub use derivative_check::{
    DerivativeCheckOptions, DerivativeCheckReport, DerivativeEntry, DerivativeKind,
    check_derivatives,
};
pub use error::ProblemError;
pub use info::IterateView;
pub use options::{MuOracle, MuStrategy, Options};
pub use problem::NlpProblem;
pub use solution::{EvaluationCounts, IterationRecord, SolveResult, Status, Timings};

/// Solve `problem` with `options`.
///
/// Returns `Err` only for an ill-formed problem (structure index out of
/// range, Hessian entry above the diagonal, lower > upper bounds, …); every
/// numerical outcome, including failure, is a [`Status`] in the
/// [`SolveResult`], which carries the last iterate.
pub fn solve<P: NlpProblem + ?Sized>(
    problem: &P,
    options: &Options,
) -> Result<SolveResult, ProblemError> {
    solver::solve_impl(problem, options, None)
}

/// Like [`solve`], with a callback called once per iteration (after the
/// iteration's statistics are known). Returning `false` stops the solve with
/// [`Status::UserStop`].
pub fn solve_with_callback<P: NlpProblem + ?Sized>(
    problem: &P,
    options: &Options,
    callback: &mut dyn FnMut(&IterateView<'_>) -> bool,
) -> Result<SolveResult, ProblemError> {
    solver::solve_impl(problem, options, Some(callback))
}
