//! The seam between the KKT system and the sparse symmetric indefinite
//! factorization (Clarabel's `DirectLDLSolver`, IPOPT's
//! `SparseSymLinearSolverInterface`).
//!
//! The KKT system (`kkt.rs`) owns the matrix pattern, the fill-reducing
//! ordering and the values; a [`SymmetricIndefiniteSolver`] only sees the permuted
//! upper triangle of a fixed pattern (given to its constructor), factors it
//! numerically, reports the inertia and solves. Any factorization with that
//! interface (multifrontal, supernodal, an external MA57/MUMPS binding) can
//! be plugged in through `Kkt::with_solver`.

/// Inertia of a factorized matrix: counts of positive, negative and zero pivots.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Inertia {
    pub positive: usize,
    pub negative: usize,
    pub zero: usize,
}

/// Statistics of the last numeric factorization.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct FactorStats {
    /// Smallest and largest |pivot|.
    pub min_pivot: f64,
    pub max_pivot: f64,
    /// Columns delayed to a later pivot step (0 for a solver that does not delay).
    pub delayed: usize,
}

/// A sparse LDLᵀ-type factorization of a symmetric indefinite matrix with a
/// pattern fixed at construction.
pub(crate) trait SymmetricIndefiniteSolver {
    /// Numeric factorization of the matrix whose upper-triangle values, in
    /// the CSC order of the construction pattern, are `values`. Returns the
    /// inertia read from the pivots.
    fn factor(&mut self, values: &[f64]) -> Inertia;
    /// Solve with the last factorization, in place.
    fn solve(&mut self, rhs: &mut [f64]);
    /// Make this and later factorizations more accurate (IPOPT's
    /// `IncreaseQuality`: a stricter pivot threshold). Returns false when
    /// the quality cannot be increased any further.
    fn increase_quality(&mut self) -> bool;
    /// Statistics of the last factorization.
    fn stats(&self) -> FactorStats;
}
