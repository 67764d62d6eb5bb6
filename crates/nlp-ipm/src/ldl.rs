//! Sparse symmetric indefinite LDLᵀ by the multifrontal method with
//! threshold pivoting and delayed pivots (the scheme of MA57 and MUMPS).
//!
//! The KKT matrices of interior-point methods are indefinite and often have
//! zero diagonal entries (variables without bounds and without curvature,
//! constraint rows with δ_c = 0). An unpivoted LDLᵀ breaks down or reports a
//! wrong inertia on them; a pivoted one pairs such a variable with its
//! constraint row as a 2×2 pivot. Here each front (a supernode of the
//! elimination tree, from faer's symbolic supernodal analysis) is a dense
//! matrix whose fully summed columns are eliminated with 1×1 or 2×2 pivots
//! that pass the threshold test
//!
//! ```text
//! 1×1:  |a_jj| ≥ u · max_{i≠j} |a_ij|
//! 2×2:  |B⁻¹| [γ_j, γ_r]ᵀ ≤ [1/u, 1/u]ᵀ   (B the pivot block, γ the column maxima outside it)
//! ```
//!
//! over the whole column (fully summed and not yet summed rows). Columns
//! that pass no test are *delayed*: they join the parent's front, where more
//! of the matrix is summed. A root front eliminates everything (the test is
//! then relaxed to the best available pivot). The inertia is counted from
//! the signs of D; by Sylvester's law of inertia it is the matrix's.
//!
//! Symbolic analysis once (supernodes, assembly tree, assembly maps);
//! [`MultifrontalLdl::factor`] reuses all index storage.

use crate::linear_solver::{FactorStats, Inertia, SymmetricIndefiniteSolver};
use faer::Side;
use faer::sparse::SymbolicSparseColMat;
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, SymbolicCholeskyRaw, SymmetricOrdering, factorize_symbolic_cholesky,
};

/// One eliminated front: its pivot block and the rows below.
#[derive(Default)]
struct FrontFactor {
    /// Global (permuted) indices of the front's rows after local pivoting:
    /// the first `npiv` are the eliminated variables.
    rows: Vec<usize>,
    npiv: usize,
    /// L, column-major `rows.len() × npiv`; unit diagonal not stored
    /// (entries on and above the diagonal of the pivot block are unused).
    l: Vec<f64>,
    /// D: diagonal, and the off-diagonal of 2×2 blocks at (k, k+1)
    /// (`sub[k] != 0` starts a 2×2 block).
    d: Vec<f64>,
    sub: Vec<f64>,
}

/// The multifrontal LDLᵀ of a symmetric matrix given by its upper triangle.
pub(crate) struct MultifrontalLdl {
    dim: usize,
    /// Supernode column ranges [begin, end) and their row patterns (below).
    begin: Vec<usize>,
    end: Vec<usize>,
    pattern: Vec<Vec<usize>>,
    /// Children of each supernode in the assembly tree.
    children: Vec<Vec<usize>>,
    /// Lower-triangle entries of each column j: (row i ≥ j, index into the
    /// caller's upper-triangle value array).
    col_entries: Vec<Vec<(usize, usize)>>,
    fronts: Vec<FrontFactor>,
    /// Contribution blocks waiting for their parent: (indices, lower dense).
    pending: Vec<Option<(Vec<usize>, Vec<f64>)>>,
    /// Global index → local front position (usize::MAX when absent).
    pos: Vec<usize>,
    /// Threshold u of the pivot tests.
    pub pivot_tolerance: f64,
    /// Largest threshold reached by [`SymmetricIndefiniteSolver::increase_quality`].
    pub pivot_tolerance_max: f64,
    /// Pivots with |d| at most `zero_tolerance` × the largest |entry| of
    /// the pivot's row in the original matrix (for a 2×2 block |det| against
    /// the product of its two rows' scales) count as zero.
    pub zero_tolerance: f64,
    /// Scratch of the dense front and of W = L D, reused across fronts.
    front_buf: Vec<f64>,
    w_buf: Vec<f64>,
    /// Largest |entry| of each row of the matrix being factorized.
    colscale: Vec<f64>,
    /// Symmetric scaling S of the last factorization, and the scaled values.
    scale: Vec<f64>,
    scaled: Vec<f64>,
    /// Number of delayed columns in the last factorization (statistics).
    pub delayed: usize,
    /// Smallest and largest |pivot| of the last factorization.
    pub min_pivot: f64,
    pub max_pivot: f64,
}

impl MultifrontalLdl {
    /// Symbolic analysis of the pattern of the upper triangle (CSC, rows
    /// sorted, diagonal present), already in its fill-reducing order.
    pub fn new(dim: usize, col_ptr: &[usize], row_idx: &[usize]) -> Result<Self, String> {
        let symb = SymbolicSparseColMat::<usize>::new_checked(
            dim,
            dim,
            col_ptr.to_vec(),
            None,
            row_idx.to_vec(),
        );
        let chol = factorize_symbolic_cholesky(
            symb.as_ref(),
            Side::Upper,
            SymmetricOrdering::Identity,
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            },
        )
        .map_err(|e| format!("symbolic factorization failed: {e:?}"))?;
        let SymbolicCholeskyRaw::Supernodal(sn) = chol.raw() else {
            return Err("symbolic factorization is not supernodal".into());
        };
        let ns = sn.n_supernodes();
        let begin: Vec<usize> = sn.supernode_begin().to_vec();
        let end: Vec<usize> = sn.supernode_end().to_vec();
        let pattern: Vec<Vec<usize>> = (0..ns)
            .map(|k| sn.supernode(k).pattern().to_vec())
            .collect();
        let mut owner = vec![0usize; dim];
        for k in 0..ns {
            for c in begin[k]..end[k] {
                owner[c] = k;
            }
        }
        let mut children = vec![Vec::new(); ns];
        for k in 0..ns {
            if let Some(&r) = pattern[k].first() {
                children[owner[r]].push(k);
            }
        }
        // Column j of the lower triangle is row j of the stored upper one.
        let mut col_entries = vec![Vec::new(); dim];
        for c in 0..dim {
            for (k, &r) in row_idx
                .iter()
                .enumerate()
                .take(col_ptr[c + 1])
                .skip(col_ptr[c])
            {
                col_entries[r].push((c, k));
            }
        }
        Ok(Self {
            dim,
            begin,
            end,
            pattern,
            children,
            col_entries,
            fronts: (0..ns).map(|_| FrontFactor::default()).collect(),
            pending: (0..ns).map(|_| None).collect(),
            pos: vec![usize::MAX; dim],
            pivot_tolerance: 1e-6,
            pivot_tolerance_max: 0.1,
            zero_tolerance: 1e-14,
            front_buf: Vec::new(),
            w_buf: Vec::new(),
            colscale: vec![0.0; dim],
            scale: vec![1.0; dim],
            scaled: Vec::new(),

            delayed: 0,
            min_pivot: 0.0,
            max_pivot: 0.0,
        })
    }

    /// Numeric factorization of the matrix whose upper-triangle values are
    /// `vals` (in the pattern given to [`Self::new`]). Returns the inertia.
    pub fn factor(&mut self, vals: &[f64]) -> Inertia {
        self.equilibrate(vals);
        let mut sv = std::mem::take(&mut self.scaled);
        sv.clear();
        sv.extend_from_slice(vals);
        for (j, entries) in self.col_entries.iter().enumerate() {
            for &(i, k) in entries {
                sv[k] *= self.scale[i] * self.scale[j];
            }
        }
        let vals: &[f64] = &sv;
        self.colscale.iter_mut().for_each(|v| *v = 0.0);
        for (j, entries) in self.col_entries.iter().enumerate() {
            for &(i, k) in entries {
                let a = vals[k].abs();
                self.colscale[i] = self.colscale[i].max(a);
                self.colscale[j] = self.colscale[j].max(a);
            }
        }
        let zero = ZeroTest {
            tol: self.zero_tolerance,
            scale: &self.colscale,
        };
        let mut inertia = Inertia::default();
        self.delayed = 0;
        self.min_pivot = f64::INFINITY;
        self.max_pivot = 0.0;
        let ns = self.begin.len();
        for s in 0..ns {
            // Front indices: children's delayed columns, own columns, pattern.
            let mut idx: Vec<usize> = std::mem::take(&mut self.fronts[s].rows);
            idx.clear();
            let kids = std::mem::take(&mut self.children[s]);
            for &c in &kids {
                let (cidx, _) = self.pending[c]
                    .as_ref()
                    .expect("child factored before parent");
                let nd = self.fronts[c].rows.len() - self.fronts[c].npiv;
                let ndel = nd - (self.pattern[c].len());
                idx.extend_from_slice(&cidx[..ndel]);
            }
            idx.extend(self.begin[s]..self.end[s]);
            let nfs = idx.len();
            idx.extend_from_slice(&self.pattern[s]);
            let nf = idx.len();
            for (p, &g) in idx.iter().enumerate() {
                self.pos[g] = p;
            }
            // Dense front, column-major, lower triangle assembled.
            let mut f = std::mem::take(&mut self.front_buf);
            f.clear();
            f.resize(nf * nf, 0.0);
            for j in self.begin[s]..self.end[s] {
                let pj = self.pos[j];
                for &(i, k) in &self.col_entries[j] {
                    let pi = self.pos[i];
                    let (r, c) = if pi >= pj { (pi, pj) } else { (pj, pi) };
                    f[c * nf + r] += vals[k];
                }
            }
            for &c in &kids {
                let (cidx, cb) = self.pending[c].take().expect("child contribution");
                let nc = cidx.len();
                for b in 0..nc {
                    let pb = self.pos[cidx[b]];
                    for a in b..nc {
                        let pa = self.pos[cidx[a]];
                        let (r, cc) = if pa >= pb { (pa, pb) } else { (pb, pa) };
                        f[cc * nf + r] += cb[b * nc + a];
                    }
                }
            }
            self.children[s] = kids;
            let root = self.pattern[s].is_empty();
            let mut fac = Factors {
                l: std::mem::take(&mut self.fronts[s].l),
                d: std::mem::take(&mut self.fronts[s].d),
                sub: std::mem::take(&mut self.fronts[s].sub),
                w: std::mem::take(&mut self.w_buf),
            };
            let npiv = partial_factor(
                &mut f,
                &mut fac,
                nf,
                nfs,
                &mut idx,
                if root { 0.0 } else { self.pivot_tolerance },
                &zero,
                &mut inertia,
                &mut self.min_pivot,
                &mut self.max_pivot,
            );
            for &g in &idx {
                self.pos[g] = usize::MAX;
            }
            self.w_buf = std::mem::take(&mut fac.w);
            if inertia.zero > 0 {
                // The matrix is singular; the caller does not use the factor.
                let front = &mut self.fronts[s];
                (front.rows, front.l, front.d, front.sub) = (idx, fac.l, fac.d, fac.sub);
                self.front_buf = f;
                self.scaled = sv;
                return inertia;
            }
            self.delayed += nfs - npiv;
            // Contribution block: rows/columns npiv.. of the updated front.
            let nc = nf - npiv;
            if !root && nc > 0 {
                let mut cb = vec![0.0; nc * nc];
                for b in 0..nc {
                    for a in b..nc {
                        cb[b * nc + a] = f[(npiv + b) * nf + npiv + a];
                    }
                }
                self.pending[s] = Some((idx[npiv..].to_vec(), cb));
            }
            self.front_buf = f;
            let front = &mut self.fronts[s];
            front.npiv = npiv;
            front.l = fac.l;
            front.d = fac.d;
            front.sub = fac.sub;
            front.rows = idx;
        }
        if !self.min_pivot.is_finite() {
            self.min_pivot = 0.0;
        }
        self.scaled = sv;
        inertia
    }

    /// Solve A x = b in place (b and x in the permuted order of the pattern).
    pub fn solve_in_place(&mut self, x: &mut [f64]) {
        debug_assert_eq!(x.len(), self.dim);
        // (S A S)(S⁻¹ x) = S b.
        for (v, s) in x.iter_mut().zip(&self.scale) {
            *v *= s;
        }
        // Forward: L y = b.
        for fr in &self.fronts {
            let nf = fr.rows.len();
            for p in 0..fr.npiv {
                let xp = x[fr.rows[p]];
                if xp != 0.0 {
                    let col = &fr.l[p * nf..(p + 1) * nf];
                    for i in p + 1..nf {
                        x[fr.rows[i]] -= col[i] * xp;
                    }
                }
            }
        }
        // Diagonal: D z = y.
        for fr in &self.fronts {
            let mut p = 0;
            while p < fr.npiv {
                if fr.sub[p] != 0.0 {
                    let (a, b, c) = (fr.d[p], fr.sub[p], fr.d[p + 1]);
                    let det = a * c - b * b;
                    let (i, j) = (fr.rows[p], fr.rows[p + 1]);
                    let (u, v) = (x[i], x[j]);
                    x[i] = (c * u - b * v) / det;
                    x[j] = (a * v - b * u) / det;
                    p += 2;
                } else {
                    x[fr.rows[p]] /= fr.d[p];
                    p += 1;
                }
            }
        }
        // Backward: Lᵀ x = z.
        for fr in self.fronts.iter().rev() {
            let nf = fr.rows.len();
            for p in (0..fr.npiv).rev() {
                let col = &fr.l[p * nf..(p + 1) * nf];
                let mut acc = 0.0;
                for i in p + 1..nf {
                    acc += col[i] * x[fr.rows[i]];
                }
                x[fr.rows[p]] -= acc;
            }
        }
        for (v, s) in x.iter_mut().zip(&self.scale) {
            *v *= s;
        }
    }

    /// Symmetric equilibration S = diag(s) by Ruiz's iteration
    /// s_i ← s_i / √(max_j |s_i a_ij s_j|), so that every row of S A S has
    /// its largest entry near 1 and the pivot tests compare like with like
    /// (the KKT rows of barrier terms reach 10⁸ and more).
    fn equilibrate(&mut self, vals: &[f64]) {
        const SWEEPS: usize = 3;
        self.scale.iter_mut().for_each(|v| *v = 1.0);

        let mut rmax = std::mem::take(&mut self.colscale);
        for _ in 0..SWEEPS {
            rmax.iter_mut().for_each(|v| *v = 0.0);
            for (j, entries) in self.col_entries.iter().enumerate() {
                for &(i, k) in entries {
                    let a = (vals[k] * self.scale[i] * self.scale[j]).abs();
                    rmax[i] = rmax[i].max(a);
                    rmax[j] = rmax[j].max(a);
                }
            }
            for (s, &r) in self.scale.iter_mut().zip(rmax.iter()) {
                if r > 0.0 && r.is_finite() {
                    *s /= r.sqrt();
                }
            }
        }
        self.colscale = rmax;
    }
}

impl SymmetricIndefiniteSolver for MultifrontalLdl {
    fn factor(&mut self, values: &[f64]) -> Inertia {
        MultifrontalLdl::factor(self, values)
    }

    fn solve(&mut self, rhs: &mut [f64]) {
        self.solve_in_place(rhs);
    }

    /// Raise the pivot threshold u to min(u_max, u^0.75) (IPOPT's
    /// `IncreaseQuality` of its MUMPS interface).
    fn increase_quality(&mut self) -> bool {
        let u = self.pivot_tolerance;
        if u >= self.pivot_tolerance_max {
            return false;
        }
        self.pivot_tolerance = u.powf(0.75).min(self.pivot_tolerance_max);
        true
    }

    fn stats(&self) -> FactorStats {
        FactorStats {
            min_pivot: self.min_pivot,
            max_pivot: self.max_pivot,
            delayed: self.delayed,
        }
    }
}

/// Output buffers of [`partial_factor`] (reused across factorizations): L,
/// D, D's 2×2 off-diagonals, and the scratch W = L D of the Schur update.
struct Factors {
    l: Vec<f64>,
    d: Vec<f64>,
    sub: Vec<f64>,
    w: Vec<f64>,
}

/// The zero-pivot test, relative to the scale of the pivot's rows.
struct ZeroTest<'a> {
    tol: f64,
    scale: &'a [f64],
}

impl ZeroTest<'_> {
    fn is_zero(&self, abs_pivot: f64, g: usize) -> bool {
        abs_pivot <= self.tol * self.scale[g] || abs_pivot < f64::MIN_POSITIVE
    }
    fn is_zero_2x2(&self, det: f64, g: usize, h: usize) -> bool {
        det.abs() <= self.tol * self.scale[g] * self.scale[h] || det.abs() < f64::MIN_POSITIVE
    }
}

/// Partial LDLᵀ of the dense front `f` (column-major `nf × nf`, lower
/// triangle valid): eliminate as many of the first `nfs` (fully summed)
/// columns as pass the threshold test `u` (0: accept the best pivot, for
/// roots), swapping them symmetrically to the front and permuting `idx`
/// alike. Updates the trailing block to the Schur complement, writes L, D
/// and D's 2×2 off-diagonals into `out`, and returns the number of pivots.
#[allow(clippy::too_many_arguments)]
fn partial_factor(
    f: &mut [f64],
    out: &mut Factors,
    nf: usize,
    nfs: usize,
    idx: &mut [usize],
    u: f64,
    zero: &ZeroTest,
    inertia: &mut Inertia,
    min_pivot: &mut f64,
    max_pivot: &mut f64,
) -> usize {
    // Work on the full symmetric panel of the fully summed columns: make the
    // upper part of the panel's square block explicit so that column j of
    // the panel holds every row.
    let at = |r: usize, c: usize| c * nf + r;
    for c in 0..nfs {
        for r in 0..c {
            f[at(r, c)] = f[at(c, r)];
        }
    }
    let Factors { l, d, sub, w } = out;
    d.clear();
    sub.clear();
    let mut p = 0;
    // Column maximum over rows ≥ p except `skip` rows.
    let colmax = |f: &[f64], j: usize, p: usize, skip: [usize; 2]| -> (f64, usize) {
        let mut best = (0.0f64, usize::MAX);
        for i in p..nf {
            if i == skip[0] || i == skip[1] {
                continue;
            }
            let v = f[j * nf + i].abs();
            if v > best.0 {
                best = (v, i);
            }
        }
        best
    };
    'outer: while p < nfs {
        // Candidates in order; roots (u = 0) use Bunch–Kaufman's choice on
        // the column with the largest entry.
        let mut chosen: Option<(usize, Option<usize>)> = None;
        if u > 0.0 {
            for j in p..nfs {
                let ajj = f[at(j, j)].abs();
                let (gj, _) = colmax(f, j, p, [j, usize::MAX]);
                if !zero.is_zero(ajj, idx[j]) && ajj >= u * gj {
                    chosen = Some((j, None));
                    break;
                }
                // A column that is zero now stays zero: a zero pivot, not a delay.
                if zero.is_zero(ajj.max(gj), idx[j]) {
                    chosen = Some((j, None));
                    break;
                }
                // 2×2 with the largest fully summed off-diagonal of column j.
                let mut r = usize::MAX;
                let mut best = 0.0;
                for i in p..nfs {
                    if i != j && f[at(i, j)].abs() > best {
                        best = f[at(i, j)].abs();
                        r = i;
                    }
                }
                if r == usize::MAX {
                    continue;
                }
                let (a, b, c) = (f[at(j, j)], f[at(r, j)], f[at(r, r)]);
                let det = a * c - b * b;
                if zero.is_zero_2x2(det, idx[j], idx[r]) {
                    continue;
                }
                let (gj2, _) = colmax(f, j, p, [j, r]);
                let (gr2, _) = colmax(f, r, p, [j, r]);
                // |B⁻¹| γ ≤ 1/u componentwise.
                let t1 = (c.abs() * gj2 + b.abs() * gr2) / det.abs();
                let t2 = (b.abs() * gj2 + a.abs() * gr2) / det.abs();
                if u * t1.max(t2) <= 1.0 {
                    chosen = Some((j, Some(r)));
                    break;
                }
            }
        } else {
            // Bunch–Kaufman partial pivoting on column p of the remaining block.
            let alpha = (1.0 + 17f64.sqrt()) / 8.0;
            let j = p;
            let ajj = f[at(j, j)].abs();
            let (w1, r) = colmax(f, j, p, [j, usize::MAX]);
            if w1 == 0.0 && zero.is_zero(ajj, idx[j]) {
                // Zero column: a zero pivot.
                chosen = Some((j, None));
            } else if ajj >= alpha * w1 {
                chosen = Some((j, None));
            } else {
                let (wr, _) = colmax(f, r, p, [r, usize::MAX]);
                if ajj * wr >= alpha * w1 * w1 {
                    chosen = Some((j, None));
                } else if f[at(r, r)].abs() >= alpha * wr {
                    chosen = Some((r, None));
                } else {
                    chosen = Some((j, Some(r)));
                }
            }
        }
        let Some((j, r)) = chosen else {
            break 'outer;
        };
        match r {
            None => {
                swap_sym(f, nf, nfs, idx, p, j);
                let dp = f[at(p, p)];
                let ad = dp.abs();
                *min_pivot = min_pivot.min(ad);
                *max_pivot = max_pivot.max(ad);
                if !dp.is_finite() || zero.is_zero(ad, idx[p]) {
                    inertia.zero += 1;
                    // Eliminate with the pivot as is only if nonzero; an
                    // exactly zero column contributes nothing.
                    let dp = if dp == 0.0 || !dp.is_finite() {
                        1.0
                    } else {
                        dp
                    };
                    eliminate_1x1(f, nf, nfs, p, dp);
                    d.push(dp);
                } else {
                    if dp > 0.0 {
                        inertia.positive += 1;
                    } else {
                        inertia.negative += 1;
                    }
                    eliminate_1x1(f, nf, nfs, p, dp);
                    d.push(dp);
                }
                sub.push(0.0);
                p += 1;
            }
            Some(r) => {
                // Bring j to p and r to p + 1 (r may sit at p).
                let (j, r) = if r == p { (r, j) } else { (j, r) };
                swap_sym(f, nf, nfs, idx, p, j);
                let r = if r == p { j } else { r };
                swap_sym(f, nf, nfs, idx, p + 1, r);
                let (a, b, c) = (f[at(p, p)], f[at(p + 1, p)], f[at(p + 1, p + 1)]);
                let det = a * c - b * b;
                let scale = a.abs().max(b.abs()).max(c.abs());
                *min_pivot = min_pivot.min(det.abs() / scale.max(f64::MIN_POSITIVE));
                *max_pivot = max_pivot.max(scale);
                if !det.is_finite() || zero.is_zero_2x2(det, idx[p], idx[p + 1]) {
                    inertia.zero += 2;
                } else if det < 0.0 {
                    inertia.positive += 1;
                    inertia.negative += 1;
                } else if a + c > 0.0 {
                    inertia.positive += 2;
                } else {
                    inertia.negative += 2;
                }
                eliminate_2x2(f, nf, nfs, p, a, b, c);
                d.push(a);
                d.push(c);
                sub.push(b);
                sub.push(0.0);
                p += 2;
            }
        }
    }
    let npiv = p;
    // Schur update of the block not fully summed: F22 −= L2 D L2ᵀ, where the
    // panel columns already hold L (scaled) below the pivots and W = L D is
    // rebuilt from D.
    if npiv > 0 && nf > nfs {
        let m = nf - nfs;
        w.clear();
        w.resize(m * npiv, 0.0);
        let mut k = 0;
        while k < npiv {
            if sub[k] != 0.0 {
                let (a, b, c) = (d[k], sub[k], d[k + 1]);
                for i in 0..m {
                    let (l1, l2) = (f[at(nfs + i, k)], f[at(nfs + i, k + 1)]);
                    w[k * m + i] = l1 * a + l2 * b;
                    w[(k + 1) * m + i] = l1 * b + l2 * c;
                }
                k += 2;
            } else {
                for i in 0..m {
                    w[k * m + i] = f[at(nfs + i, k)] * d[k];
                }
                k += 1;
            }
        }
        for cc in 0..m {
            for k in 0..npiv {
                let lck = f[at(nfs + cc, k)];
                if lck == 0.0 {
                    continue;
                }
                let wk = &w[k * m..(k + 1) * m];
                let col = &mut f[(nfs + cc) * nf + nfs..(nfs + cc + 1) * nf];
                for i in cc..m {
                    col[i] -= wk[i] * lck;
                }
            }
        }
    }
    l.clear();
    l.resize(nf * npiv, 0.0);
    for k in 0..npiv {
        for i in k + 1..nf {
            l[k * nf + i] = f[at(i, k)];
        }
    }
    // Delayed columns (npiv..nfs) were updated in the panel, so rows and
    // columns ≥ npiv of `f` now hold the contribution block.
    npiv
}

/// Symmetric swap of positions a and b (both < nfs) in the panel.
fn swap_sym(f: &mut [f64], nf: usize, nfs: usize, idx: &mut [usize], a: usize, b: usize) {
    if a == b {
        return;
    }
    idx.swap(a, b);
    // Swap columns a and b of the panel (all rows).
    for i in 0..nf {
        f.swap(a * nf + i, b * nf + i);
    }
    // Swap rows a and b in every panel column.
    for c in 0..nfs {
        f.swap(c * nf + a, c * nf + b);
    }
    // Rows a, b of the not-fully-summed columns are the transposes of the
    // panel entries; they are read only through the panel (lower storage of
    // the trailing block has rows ≥ nfs only), so nothing else moves.
}

/// Eliminate the 1×1 pivot at p: update the panel columns p+1..nfs (all
/// rows below p) and scale column p to L.
fn eliminate_1x1(f: &mut [f64], nf: usize, nfs: usize, p: usize, dp: f64) {
    for j in p + 1..nfs {
        let fjp = f[p * nf + j];
        if fjp == 0.0 {
            continue;
        }
        let s = fjp / dp;
        for i in p + 1..nf {
            let v = f[p * nf + i];
            f[j * nf + i] -= v * s;
        }
    }
    for i in p + 1..nf {
        f[p * nf + i] /= dp;
    }
}

/// Eliminate the 2×2 pivot [[a, b], [b, c]] at (p, p+1).
#[allow(clippy::too_many_arguments)]
fn eliminate_2x2(f: &mut [f64], nf: usize, nfs: usize, p: usize, a: f64, b: f64, c: f64) {
    let det = a * c - b * b;
    let (ia, ib, ic) = (c / det, -b / det, a / det);
    let q = p + 1;
    for j in p + 2..nfs {
        let (u, v) = (f[p * nf + j], f[q * nf + j]);
        if u == 0.0 && v == 0.0 {
            continue;
        }
        // s = B⁻¹ [u, v]
        let (s1, s2) = (ia * u + ib * v, ib * u + ic * v);
        for i in p + 2..nf {
            let (x, y) = (f[p * nf + i], f[q * nf + i]);
            f[j * nf + i] -= x * s1 + y * s2;
        }
    }
    for i in p + 2..nf {
        let (x, y) = (f[p * nf + i], f[q * nf + i]);
        f[p * nf + i] = x * ia + y * ib;
        f[q * nf + i] = x * ib + y * ic;
    }
    f[p * nf + q] = 0.0;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic pseudo-random numbers in [−1, 1) (xorshift).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// A KKT-like matrix [[H, Jᵀ], [J, −δ I]] with zero diagonal entries in
    /// H, as dense (full) and as upper-triangle CSC.
    fn kkt_like(
        n: usize,
        m: usize,
        seed: u64,
        delta: f64,
    ) -> (Vec<f64>, Vec<usize>, Vec<usize>, Vec<f64>) {
        let dim = n + m;
        let mut rng = Rng(seed);
        let mut a = vec![0.0; dim * dim];
        for i in 0..n {
            // A third of the primal diagonal is zero (free variables without curvature).
            a[i * dim + i] = if i % 3 == 0 { 0.0 } else { rng.next() * 2.0 };
            if i + 1 < n && rng.next() > 0.3 {
                let v = rng.next();
                a[i * dim + i + 1] = v;
                a[(i + 1) * dim + i] = v;
            }
        }
        for j in 0..m {
            a[(n + j) * dim + n + j] = -delta;
            // Each constraint touches a few consecutive variables.
            let c = (j * n) / m.max(1);
            for k in 0..3 {
                let i = (c + k) % n;
                let v = rng.next() + if k == 0 { 1.5 } else { 0.0 };
                a[i * dim + n + j] = v;
                a[(n + j) * dim + i] = v;
            }
        }
        let mut cp = vec![0usize];
        let mut ri = Vec::new();
        let mut vals = Vec::new();
        for c in 0..dim {
            for r in 0..=c {
                if a[c * dim + r] != 0.0 || r == c {
                    ri.push(r);
                    vals.push(a[c * dim + r]);
                }
            }
            cp.push(ri.len());
        }
        (a, cp, ri, vals)
    }

    fn dense_inertia(a: &[f64], dim: usize) -> (usize, usize) {
        let m = faer::Mat::<f64>::from_fn(dim, dim, |i, j| a[j * dim + i]);
        let ev = m.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
        let pos = ev.iter().filter(|&&v| v > 1e-10).count();
        let neg = ev.iter().filter(|&&v| v < -1e-10).count();
        (pos, neg)
    }

    #[test]
    fn factor_matches_dense_inertia_and_solves() {
        for (seed, n, m) in [(1u64, 12, 5), (7, 40, 20), (11, 90, 40), (5, 30, 29)] {
            let (a, cp, ri, vals) = kkt_like(n, m, seed, 0.0);
            let dim = n + m;
            let mut f = MultifrontalLdl::new(dim, &cp, &ri).unwrap();
            let inertia = f.factor(&vals);
            let (pos, neg) = dense_inertia(&a, dim);
            assert_eq!(inertia.zero, 0, "seed {seed}: unexpected zero pivot");
            assert_eq!(
                (inertia.positive, inertia.negative),
                (pos, neg),
                "seed {seed}"
            );
            let b: Vec<f64> = (0..dim).map(|i| (i as f64).sin()).collect();
            let mut x = b.clone();
            f.solve_in_place(&mut x);
            let mut res = 0.0f64;
            for i in 0..dim {
                let ax: f64 = (0..dim).map(|j| a[j * dim + i] * x[j]).sum();
                res = res.max((ax - b[i]).abs());
            }
            assert!(res < 1e-9, "seed {seed}: residual {res}");
        }
    }

    #[test]
    fn singular_matrix_reports_a_zero_pivot() {
        // [[0, 0], [0, 1]]: a structurally present but zero row.
        let (cp, ri) = (vec![0, 1, 3], vec![0, 0, 1]);
        let mut f = MultifrontalLdl::new(2, &cp, &ri).unwrap();
        let inertia = f.factor(&[0.0, 0.0, 1.0]);
        assert_eq!(inertia.zero, 1);
        assert_eq!(inertia.positive, 1);
    }
}
