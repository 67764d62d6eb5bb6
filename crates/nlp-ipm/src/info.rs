//! Statistics of one solve (Clarabel's `Info`): the iteration counter,
//! timers, the recorded iteration table, the user callback, and the step
//! information shown in one row of the table.

use std::time::Instant;

use crate::IterationRecord;

/// A read-only view of the current iterate, passed to the callback.
pub struct IterateView<'a> {
    /// The iteration statistics (one row of the table).
    pub record: &'a IterationRecord,
    /// Current primal point (original variables, unscaled).
    pub x: &'a [f64],
    /// Current constraint multipliers (unscaled).
    pub lambda: &'a [f64],
}

/// Solve-wide state shared by the main algorithm and the restoration
/// phase's algorithm: one iteration counter, one table, one callback.
pub(crate) struct SolveInfo<'c> {
    pub iter: usize,
    pub start: Instant,
    /// Factorization and solve time of finished restoration phases (the
    /// running algorithms keep their own).
    pub t_factor: f64,
    pub t_solve: f64,
    pub t_symbolic: f64,
    pub history: Vec<IterationRecord>,
    pub rows_printed: usize,
    pub print: bool,
    pub record: bool,
    pub callback: Option<&'c mut dyn FnMut(&IterateView<'_>) -> bool>,
    /// Unscaled point and multipliers handed to the callback.
    pub view_x: Vec<f64>,
    pub view_lam: Vec<f64>,
}

/// Information about the step that led to the current iterate (for the table).
#[derive(Clone, Copy, Debug)]
pub(crate) struct StepInfo {
    pub d_norm: f64,
    pub reg: f64,
    pub alpha_du: f64,
    pub alpha_pr: f64,
    pub tag: char,
    pub ls: usize,
}

impl Default for StepInfo {
    fn default() -> Self {
        Self {
            d_norm: 0.0,
            reg: 0.0,
            alpha_du: 0.0,
            alpha_pr: 0.0,
            tag: ' ',
            ls: 0,
        }
    }
}
