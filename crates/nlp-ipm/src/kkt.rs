//! The augmented (KKT) system over a [`SymmetricIndefiniteSolver`] (by
//! default the multifrontal LDLᵀ [`MultifrontalLdl`]: threshold pivoting,
//! delayed pivots).
//!
//! Variable order `[x (n) | s (m_d) | y (m)]`; lower triangle stored with the
//! full diagonal in the pattern, so that δ_w/δ_c never change it:
//!
//! ```text
//! [ W + Σ_x + δ_w I        0          J_xᵀ ]
//! [ 0               Σ_s + δ_w I    −E_dᵀ  ]
//! [ J_x                 −E_d        −δ_c I ]
//! ```
//!
//! `E_d` selects the inequality rows (slack k belongs to constraint
//! `ineq[k]`). The AMD ordering and the symbolic analysis are computed once
//! in [`Kkt::new`]; [`Kkt::fill`] writes the values through a precomputed
//! slot map and [`Kkt::factor`] refactors numerically and checks the inertia
//! reported by the solver.

use crate::ldl::MultifrontalLdl;
use crate::linear_solver::SymmetricIndefiniteSolver;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::SymbolicSparseColMat;
use faer::sparse::linalg::amd;

/// Outcome of one numeric factorization.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FactorOutcome {
    /// Factorization exists with the required inertia (n_w, m, 0).
    Ok,
    /// A zero (or non-finite) pivot occurred.
    Singular,
    /// Too many negative eigenvalues.
    WrongInertia,
    /// Too few negative eigenvalues (treated as singular by the caller).
    TooFewNegative,
}

/// Pivot thresholds of the factorization: the initial u and its maximum.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PivotTolerance {
    pub initial: f64,
    pub max: f64,
}

/// The KKT matrix (pattern, ordering, values) and its factorization.
pub(crate) struct Kkt {
    pub nw: usize,
    pub m: usize,
    pub dim: usize,
    /// Values of the permuted upper triangle (CSC order).
    vals: Vec<f64>,
    solver: Box<dyn SymmetricIndefiniteSolver>,
    hess_slot: Vec<usize>,
    jac_slot: Vec<usize>,
    slack_slot: Vec<usize>,
    diag_slot: Vec<usize>,
    /// Row of each stored entry (CSC), for the mat-vec.
    row_of: Vec<usize>,
    /// Column pointers of the stored (permuted, upper) triangle.
    col_ptr_v: Vec<usize>,
    /// Fill-reducing permutation: permuted index i holds original `amd_fwd[i]`.
    amd_fwd: Vec<usize>,
    /// Permuted-order work vectors (solve, mat-vec).
    work: Vec<f64>,
    work2: Vec<f64>,
    pub n_neg: usize,
    pub n_zero: usize,
    /// Smallest and largest |pivot| of the last factorization.
    pub min_pivot: f64,
    pub max_pivot: f64,
    /// True once a factorization succeeded (the factor can be used to solve).
    pub have_factor: bool,
    /// Number of numeric factorizations and of solves (statistics).
    pub n_factorizations: usize,
    pub n_solves: usize,
    /// Columns delayed to a parent front, summed over the factorizations.
    pub n_delayed: usize,
}

impl Kkt {
    /// Build the pattern and the symbolic analysis of the multifrontal LDLᵀ.
    pub fn new(
        n: usize,
        ineq: &[usize],
        m: usize,
        hess: &[(usize, usize)],
        jac: &[(usize, usize)],
        pivot: PivotTolerance,
    ) -> Result<Self, String> {
        Self::with_solver(n, ineq, m, hess, jac, |dim, col_ptr, row_idx| {
            let mut ldl = MultifrontalLdl::new(dim, col_ptr, row_idx)?;
            ldl.pivot_tolerance = pivot.initial;
            ldl.pivot_tolerance_max = pivot.max;
            Ok(Box::new(ldl))
        })
    }

    /// Build the pattern and the ordering, and hand the permuted upper
    /// triangle (dimension, CSC column pointers, row indices) to `make`,
    /// which returns the factorization to use.
    pub fn with_solver(
        n: usize,
        ineq: &[usize],
        m: usize,
        hess: &[(usize, usize)],
        jac: &[(usize, usize)],
        make: impl FnOnce(
            usize,
            &[usize],
            &[usize],
        ) -> Result<Box<dyn SymmetricIndefiniteSolver>, String>,
    ) -> Result<Self, String> {
        let md = ineq.len();
        let nw = n + md;
        let dim = nw + m;
        // (col, row) pairs of the lower triangle.
        let mut pairs: Vec<(usize, usize)> = Vec::with_capacity(hess.len() + jac.len() + md + dim);
        for i in 0..dim {
            pairs.push((i, i));
        }
        for &(r, c) in hess {
            pairs.push((c, r));
        }
        for &(r, c) in jac {
            pairs.push((c, nw + r));
        }
        for (k, &j) in ineq.iter().enumerate() {
            pairs.push((n + k, nw + j));
        }
        pairs.sort_unstable();
        pairs.dedup();
        // Lower-triangle CSC of the unpermuted pattern, for the AMD ordering.
        let (lcp, lri) = csc_from_sorted(dim, &pairs);
        let lsymb = SymbolicSparseColMat::<usize>::new_checked(dim, dim, lcp, None, lri);
        let mut fwd = vec![0usize; dim];
        let mut inv = vec![0usize; dim];
        {
            let req = amd::order_maybe_unsorted_scratch::<usize>(dim, pairs.len());
            let mut mem = MemBuffer::try_new(req).map_err(|_| "out of memory for AMD")?;
            amd::order_maybe_unsorted(
                &mut fwd,
                &mut inv,
                lsymb.as_ref(),
                amd::Control::default(),
                MemStack::new(&mut mem),
            )
            .map_err(|e| format!("AMD ordering failed: {e:?}"))?;
        }
        drop(lsymb);
        // The permuted pattern, stored as the upper triangle (row <= col) so
        // that the numeric factorization reads it in place (Identity ordering).
        let mut ppairs: Vec<(usize, usize)> = pairs
            .iter()
            .map(|&(c, r)| {
                let (a, b) = (inv[r], inv[c]);
                (a.max(b), a.min(b))
            })
            .collect();
        ppairs.sort_unstable();
        let (col_ptr, row_idx) = csc_from_sorted(dim, &ppairs);
        drop(ppairs);
        drop(pairs);
        let slot = |r: usize, c: usize| -> usize {
            let (a, b) = (inv[r], inv[c]);
            let (row, col) = (a.min(b), a.max(b));
            let start = col_ptr[col];
            let end = col_ptr[col + 1];
            start
                + row_idx[start..end]
                    .binary_search(&row)
                    .expect("pattern contains every entry")
        };
        let hess_slot: Vec<usize> = hess.iter().map(|&(r, c)| slot(r, c)).collect();
        let jac_slot: Vec<usize> = jac.iter().map(|&(r, c)| slot(nw + r, c)).collect();
        let slack_slot: Vec<usize> = ineq
            .iter()
            .enumerate()
            .map(|(k, &j)| slot(nw + j, n + k))
            .collect();
        let diag_slot: Vec<usize> = (0..dim).map(|i| slot(i, i)).collect();
        let nnz = row_idx.len();
        let row_of = row_idx.clone();
        let col_ptr_v = col_ptr.clone();
        let solver = make(dim, &col_ptr, &row_idx)?;
        Ok(Self {
            nw,
            m,
            dim,
            vals: vec![0.0; nnz],
            solver,
            hess_slot,
            jac_slot,
            slack_slot,
            diag_slot,
            row_of,
            n_neg: 0,
            n_zero: 0,
            min_pivot: 0.0,
            max_pivot: 0.0,
            have_factor: false,
            amd_fwd: fwd,
            work: vec![0.0; dim],
            work2: vec![0.0; dim],
            col_ptr_v,
            n_factorizations: 0,
            n_solves: 0,
            n_delayed: 0,
        })
    }

    /// Fill the matrix values: `hess` (or zero if None), `sigma` (length nw)
    /// plus δ_w on the primal diagonal, −δ_c on the constraint diagonal.
    pub fn fill(
        &mut self,
        hess: Option<&[f64]>,
        jac: &[f64],
        sigma: &[f64],
        delta_w: f64,
        delta_c: f64,
    ) {
        self.vals.iter_mut().for_each(|v| *v = 0.0);
        if let Some(h) = hess {
            for (k, &s) in self.hess_slot.iter().enumerate() {
                self.vals[s] += h[k];
            }
        }
        for (k, &s) in self.jac_slot.iter().enumerate() {
            self.vals[s] += jac[k];
        }
        for &s in &self.slack_slot {
            self.vals[s] -= 1.0;
        }
        for i in 0..self.nw {
            self.vals[self.diag_slot[i]] += sigma[i] + delta_w;
        }
        for i in self.nw..self.dim {
            self.vals[self.diag_slot[i]] -= delta_c;
        }
    }

    /// Numeric factorization of the filled matrix and the inertia check
    /// against (n_w, m, 0).
    pub fn factor(&mut self) -> FactorOutcome {
        self.have_factor = false;
        self.n_factorizations += 1;
        if self.vals.iter().any(|v| !v.is_finite()) {
            return FactorOutcome::Singular;
        }
        let inertia = self.solver.factor(&self.vals);
        let stats = self.solver.stats();
        self.n_delayed += stats.delayed;
        self.min_pivot = stats.min_pivot;
        self.max_pivot = stats.max_pivot;
        self.n_neg = inertia.negative;
        self.n_zero = inertia.zero;
        if inertia.zero > 0 {
            FactorOutcome::Singular
        } else if inertia.negative > self.m {
            FactorOutcome::WrongInertia
        } else if inertia.negative < self.m {
            FactorOutcome::TooFewNegative
        } else {
            self.have_factor = true;
            FactorOutcome::Ok
        }
    }

    /// A more accurate factorization from the next [`Kkt::factor`] on
    /// (see [`SymmetricIndefiniteSolver::increase_quality`]). Returns false
    /// when the solver is at its most accurate already.
    pub fn increase_quality(&mut self) -> bool {
        self.solver.increase_quality()
    }

    /// Solve in place with the current factor (rhs length `dim`).
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        self.n_solves += 1;
        for (w, &o) in self.work.iter_mut().zip(&self.amd_fwd) {
            *w = rhs[o];
        }
        self.solver.solve(&mut self.work);
        for (&w, &o) in self.work.iter().zip(&self.amd_fwd) {
            rhs[o] = w;
        }
    }

    /// out = K v for the filled (symmetric) matrix (original ordering).
    pub fn matvec(&mut self, v: &[f64], out: &mut [f64]) {
        for (w, &o) in self.work.iter_mut().zip(&self.amd_fwd) {
            *w = v[o];
        }
        self.work2.iter_mut().for_each(|o| *o = 0.0);
        let cp = &self.col_ptr_v;
        let (vp, op) = (&self.work, &mut self.work2);
        for c in 0..self.dim {
            let vc = vp[c];
            let mut acc = 0.0;
            for k in cp[c]..cp[c + 1] {
                let (r, a) = (self.row_of[k], self.vals[k]);
                op[r] += a * vc;
                if r != c {
                    acc += a * vp[r];
                }
            }
            op[c] += acc;
        }
        for (&w, &o) in self.work2.iter().zip(&self.amd_fwd) {
            out[o] = w;
        }
    }
}

/// CSC column pointers and row indices from (col, row) pairs sorted by
/// column, then row, without duplicates.
fn csc_from_sorted(dim: usize, pairs: &[(usize, usize)]) -> (Vec<usize>, Vec<usize>) {
    let mut col_ptr = vec![0usize; dim + 1];
    let mut row_idx = Vec::with_capacity(pairs.len());
    for &(c, r) in pairs {
        col_ptr[c + 1] += 1;
        row_idx.push(r);
    }
    for c in 0..dim {
        col_ptr[c + 1] += col_ptr[c];
    }
    (col_ptr, row_idx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inertia_and_solve_small_kkt() {
        // n = 2, one equality constraint x0 + x1, W = diag(1, -1) -> K has
        // inertia (2, 1, 0) only if W is PD on the null space: null space of
        // [1 1] is (1,-1): W value 1 - 1 = 0 -> singular reduced Hessian.
        let hess = [(0, 0), (1, 1)];
        let jac = [(0, 0), (0, 1)];
        let pivot = PivotTolerance {
            initial: 1e-6,
            max: 0.1,
        };
        let mut k = Kkt::new(2, &[], 1, &hess, &jac, pivot).unwrap();
        k.fill(Some(&[2.0, 1.0]), &[1.0, 1.0], &[0.0, 0.0], 0.0, 0.0);
        assert_eq!(k.factor(), FactorOutcome::Ok);
        let mut rhs = vec![1.0, 2.0, 3.0];
        let orig = rhs.clone();
        k.solve_in_place(&mut rhs);
        let mut out = vec![0.0; 3];
        k.matvec(&rhs, &mut out);
        for i in 0..3 {
            assert!((out[i] - orig[i]).abs() < 1e-12);
        }
        k.fill(Some(&[-2.0, -1.0]), &[1.0, 1.0], &[0.0, 0.0], 0.0, 0.0);
        assert_eq!(k.factor(), FactorOutcome::WrongInertia);
    }
}
