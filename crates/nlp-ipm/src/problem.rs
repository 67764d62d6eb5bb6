//! The problem interface, shaped like IPOPT's `TNLP`.
//!
//! ```text
//! min f(x)   s.t.   g_L <= g(x) <= g_U,   x_L <= x <= x_U
//! ```
//!
//! Bounds use `f64::INFINITY` / `-f64::INFINITY`; any bound with |b| >= 1e19
//! is treated as infinite, as IPOPT does. `lower == upper` is an equality
//! constraint, or for a variable a fixed value that is taken out of the
//! iteration (IPOPT's `fixed_variable_treatment = make_parameter`).
//! Duplicate (row, col) entries in the Jacobian or Hessian structure are
//! summed.

/// A smooth nonlinear program with sparse first and second derivatives.
///
/// The required methods and their signatures are fixed (external harnesses
/// are written against them); the provided methods may be overridden.
pub trait NlpProblem {
    /// Number of variables n.
    fn num_variables(&self) -> usize;
    /// Number of constraints m.
    fn num_constraints(&self) -> usize;
    /// Variable bounds x_L, x_U (length n each).
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]);
    /// Constraint bounds g_L, g_U (length m each).
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]);
    /// Starting point x0 (length n).
    fn initial_point(&self, x: &mut [f64]);
    /// Objective f(x).
    fn objective(&self, x: &[f64]) -> f64;
    /// Gradient ∇f(x) (length n).
    fn gradient(&self, x: &[f64], grad: &mut [f64]);
    /// Constraint values g(x) (length m).
    fn constraints(&self, x: &[f64], g: &mut [f64]);
    /// (row, col) of each Jacobian nonzero; fixed for the whole solve.
    fn jacobian_structure(&self) -> Vec<(usize, usize)>;
    /// Jacobian values in `jacobian_structure` order.
    fn jacobian_values(&self, x: &[f64], values: &mut [f64]);
    /// (row, col) with row >= col: lower triangle of the Lagrangian Hessian.
    fn hessian_structure(&self) -> Vec<(usize, usize)>;
    /// obj_factor * ∇²f(x) + Σ lambda\[i\] ∇²g_i(x), in hessian_structure order.
    fn hessian_values(&self, x: &[f64], obj_factor: f64, lambda: &[f64], values: &mut [f64]);

    /// Starting multipliers for a warm start: constraint multipliers λ
    /// (length m, IPOPT's sign convention) and bound multipliers z_L, z_U
    /// (length n, both >= 0). Return `false` (the default) if none are
    /// available; they are used only with `Options::warm_start_init_point`.
    fn initial_multipliers(
        &self,
        _lambda: &mut [f64],
        _z_lower: &mut [f64],
        _z_upper: &mut [f64],
    ) -> bool {
        false
    }

    /// Optional name of variable `i`, used in error messages and logs.
    fn variable_name(&self, _i: usize) -> Option<String> {
        None
    }

    /// Optional name of constraint `j`, used in error messages and logs.
    fn constraint_name(&self, _j: usize) -> Option<String> {
        None
    }
}
