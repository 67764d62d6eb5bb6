//! Small vector functions y = f(x) written once, generic over the number type.
//!
//! API CONTRACT (fixed; ocp-core and crutch-model are written against it).
//! Implemented for every `VectorFunction` by [`crate::AutoDiff`].

use num_dual::DualNum;

/// A small, smooth vector function y = f(x), x ∈ Rⁿ, y ∈ Rᵐ (n ≲ 60).
///
/// Write `eval` once, generic over `D`; it is called with `D = f64` for
/// values and with num-dual types for exact derivatives. Constant data
/// (model parameters, …) lives in `self`.
///
/// Rules for `eval`: write only through `y` (every entry of `y` must be set;
/// it is *not* guaranteed to be zeroed on entry); use `x * 2.0`, not
/// `2.0 * x` (num-dual does not implement `f64 * D`); branches on values
/// (`x[0] > 0.0`) take the same path for every `D` but make sparsity
/// detection point-dependent (see [`Sparsity`]).
pub trait VectorFunction: Send + Sync {
    /// Number of inputs n.
    fn num_inputs(&self) -> usize;
    /// Number of outputs m.
    fn num_outputs(&self) -> usize;
    /// Evaluate y = f(x); `x.len() == num_inputs()`, `y.len() == num_outputs()`.
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, x: &[D], y: &mut [D]);
}

/// Sparsity of the derivatives of a [`VectorFunction`].
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Sparsity {
    /// Possibly nonzero Jacobian entries (output row, input col), sorted
    /// row-major, no duplicates.
    pub jacobian: Vec<(usize, usize)>,
    /// Possibly nonzero entries (i, j), i >= j, of the Hessian of wᵀf for
    /// arbitrary weights w: the union over all outputs; sorted, no duplicates.
    pub hessian: Vec<(usize, usize)>,
}

/// Object-safe access to values and exact derivatives of a vector function.
///
/// Implemented by [`crate::AutoDiff`] for every [`VectorFunction`], so
/// callers can hold heterogeneous functions as `Box<dyn Differentiable>`.
pub trait Differentiable: Send + Sync {
    /// Number of inputs n.
    fn num_inputs(&self) -> usize;
    /// Number of outputs m.
    fn num_outputs(&self) -> usize;
    /// y = f(x).
    fn value(&self, x: &[f64], y: &mut [f64]);
    /// y = f(x) and the dense Jacobian ∂y/∂x, row-major (`jac[i * n + j] =
    /// ∂y_i/∂x_j`, length m·n).
    fn jacobian(&self, x: &[f64], y: &mut [f64], jac: &mut [f64]);
    /// The dense Hessian of the weighted sum wᵀf(x) (`w.len() == m`), full
    /// symmetric, row-major (`hess[i * n + j]`, length n·n), and its
    /// gradient (`grad`, length n) from the same pass.
    fn weighted_hessian(&self, x: &[f64], w: &[f64], grad: &mut [f64], hess: &mut [f64]);
    /// The dense Hessian of wᵀf(x) as [`Differentiable::weighted_hessian`],
    /// without the gradient (which some schemes get only from extra
    /// passes). The default calls `weighted_hessian` with a scratch gradient.
    fn weighted_hessian_only(&self, x: &[f64], w: &[f64], hess: &mut [f64]) {
        let mut g = vec![0.0; self.num_inputs()];
        self.weighted_hessian(x, w, &mut g, hess);
    }
    /// The sparsity of the Jacobian and of weighted Hessians, computed once.
    fn sparsity(&self) -> &Sparsity;
}
