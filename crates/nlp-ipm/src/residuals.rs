//! Residuals of the perturbed KKT conditions and IPOPT's scaled optimality
//! error E_μ (Wächter & Biegler 2006, Eq. (5)–(6)): the [`Residuals`] of an
//! iterate and the vector kernels they are built from.

use crate::iterate::{Iterate, Layout};

/// Barrier damping factor κ_d for variables with only one bound.
pub(crate) const KAPPA_D: f64 = 1e-5;
/// s_max of the optimality-error scaling.
pub(crate) const S_MAX: f64 = 100.0;

/// r_c = (c(x), d(x) − s): equality rows g_j − rhs_j, inequality rows g_j − s_k.
pub(crate) fn primal_residual(lay: &Layout, g: &[f64], w: &[f64], out: &mut [f64]) {
    for j in 0..lay.m {
        let k = lay.slack_of[j];
        out[j] = if k == usize::MAX {
            g[j] - lay.eq_rhs[j]
        } else {
            g[j] - w[lay.n + k]
        };
    }
}

pub(crate) fn norm1(v: &[f64]) -> f64 {
    v.iter().map(|a| a.abs()).sum()
}

pub(crate) fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, a| m.max(a.abs()))
}

/// out (length nw) = Aᵀ y with A = [J_x, −E_d].
pub(crate) fn a_transpose_y(
    lay: &Layout,
    jac_struct: &[(usize, usize)],
    jac: &[f64],
    y: &[f64],
    out: &mut [f64],
) {
    out.iter_mut().for_each(|o| *o = 0.0);
    for (k, &(r, c)) in jac_struct.iter().enumerate() {
        out[c] += jac[k] * y[r];
    }
    for (k, &j) in lay.ineq.iter().enumerate() {
        out[lay.n + k] = -y[j];
    }
}

/// Barrier objective φ_μ(w) including the κ_d damping; +∞ if a slack is not positive.
pub(crate) fn barrier_objective(lay: &Layout, f: f64, w: &[f64], mu: f64) -> f64 {
    let mut phi = f;
    let mut barr = 0.0;
    let mut damp = 0.0;
    for i in 0..lay.nw {
        let (hl, hu) = (lay.has_lo[i], lay.has_up[i]);
        if hl {
            let s = w[i] - lay.lo[i];
            if s <= 0.0 {
                return f64::INFINITY;
            }
            barr -= s.ln();
            if !hu {
                damp += s;
            }
        }
        if hu {
            let s = lay.up[i] - w[i];
            if s <= 0.0 {
                return f64::INFINITY;
            }
            barr -= s.ln();
            if !hl {
                damp += s;
            }
        }
    }
    phi += mu * barr + KAPPA_D * mu * damp;
    phi
}

/// Gradient of the barrier objective w.r.t. w: [∇f; 0] − μ/(w−l) + μ/(u−w) ± κ_d μ.
pub(crate) fn barrier_gradient(lay: &Layout, grad_f: &[f64], w: &[f64], mu: f64, out: &mut [f64]) {
    for i in 0..lay.nw {
        let mut v = if i < lay.n { grad_f[i] } else { 0.0 };
        let (hl, hu) = (lay.has_lo[i], lay.has_up[i]);
        if hl {
            v -= mu / (w[i] - lay.lo[i]);
            if !hu {
                v += KAPPA_D * mu;
            }
        }
        if hu {
            v += mu / (lay.up[i] - w[i]);
            if !hl {
                v -= KAPPA_D * mu;
            }
        }
        out[i] = v;
    }
}

/// Damping contribution to the gradient (κ_d μ for lower-only, −κ_d μ for upper-only).
pub(crate) fn damping(lay: &Layout, i: usize, mu: f64) -> f64 {
    match (lay.has_lo[i], lay.has_up[i]) {
        (true, false) => KAPPA_D * mu,
        (false, true) => -KAPPA_D * mu,
        _ => 0.0,
    }
}

/// Dual residual ∇_w L = [∇f; 0] + Aᵀy − z_L + z_U (without damping).
pub(crate) fn dual_residual(
    lay: &Layout,
    grad_f: &[f64],
    aty: &[f64],
    it: &Iterate,
    out: &mut [f64],
) {
    for i in 0..lay.nw {
        let gf = if i < lay.n { grad_f[i] } else { 0.0 };
        out[i] = gf + aty[i] - it.zl[i] + it.zu[i];
    }
}

/// Max-norm of the complementarity (w−l)z_L − μ, (u−w)z_U − μ.
pub(crate) fn complementarity_inf(lay: &Layout, it: &Iterate, mu: f64) -> f64 {
    let mut c = 0.0f64;
    for i in 0..lay.nw {
        if lay.has_lo[i] {
            c = c.max(((it.w[i] - lay.lo[i]) * it.zl[i] - mu).abs());
        }
        if lay.has_up[i] {
            c = c.max(((lay.up[i] - it.w[i]) * it.zu[i] - mu).abs());
        }
    }
    c
}

/// Average complementarity (Σ slack·z)/(#bounds), 0 without bounds.
pub(crate) fn average_complementarity(lay: &Layout, it: &Iterate) -> f64 {
    let nb = lay.n_lo + lay.n_up;
    if nb == 0 {
        return 0.0;
    }
    let mut c = 0.0;
    for i in 0..lay.nw {
        if lay.has_lo[i] {
            c += (it.w[i] - lay.lo[i]) * it.zl[i];
        }
        if lay.has_up[i] {
            c += (lay.up[i] - it.w[i]) * it.zu[i];
        }
    }
    c / nb as f64
}

/// The scaling factors (s_d, s_c) of the optimality error.
pub(crate) fn error_scaling(lay: &Layout, it: &Iterate) -> (f64, f64) {
    let nb = lay.n_lo + lay.n_up;
    let zsum = norm1(&it.zl) + norm1(&it.zu);
    let ysum = norm1(&it.y);
    let nd = lay.m + nb;
    let sd = if nd == 0 {
        1.0
    } else {
        ((ysum + zsum) / nd as f64).max(S_MAX) / S_MAX
    };
    let sc = if nb == 0 {
        1.0
    } else {
        (zsum / nb as f64).max(S_MAX) / S_MAX
    };
    (sd, sc)
}

/// The KKT residuals at one iterate: r_c, Aᵀy and ∇L.
#[derive(Clone, Debug)]
pub(crate) struct Residuals {
    /// Primal residual r_c (length m).
    pub rc: Vec<f64>,
    /// Aᵀy (length nw).
    pub aty: Vec<f64>,
    /// Dual residual ∇_w L without damping (length nw).
    pub grad_lag: Vec<f64>,
}

impl Residuals {
    /// Zeroed residuals for nw primal variables and m constraints.
    pub fn zeros(nw: usize, m: usize) -> Self {
        Self {
            rc: vec![0.0; m],
            aty: vec![0.0; nw],
            grad_lag: vec![0.0; nw],
        }
    }

    /// Recompute the residuals at `it` from the evaluations ∇f, g and J.
    pub fn update(
        &mut self,
        lay: &Layout,
        jac_struct: &[(usize, usize)],
        jac: &[f64],
        grad_f: &[f64],
        g: &[f64],
        it: &Iterate,
    ) {
        primal_residual(lay, g, &it.w, &mut self.rc);
        a_transpose_y(lay, jac_struct, jac, &it.y, &mut self.aty);
        dual_residual(lay, grad_f, &self.aty, it, &mut self.grad_lag);
    }

    /// (E_μ, dual inf, primal inf, complementarity) at `it`.
    pub fn optimality_error(&self, lay: &Layout, it: &Iterate, mu: f64) -> (f64, f64, f64, f64) {
        let (sd, sc) = error_scaling(lay, it);
        let dual = norm_inf(&self.grad_lag);
        let primal = norm_inf(&self.rc);
        let compl = complementarity_inf(lay, it, mu);
        ((dual / sd).max(primal).max(compl / sc), dual, primal, compl)
    }

    /// Constraint violation θ (1-norm).
    pub fn theta(&self) -> f64 {
        norm1(&self.rc)
    }
}
