//! The iterate data (IPOPT's `IpoptData` with its `IpoptCalculatedQuantities`):
//! the current primal-dual iterate with its function evaluations and KKT
//! residuals, the search direction, the trial point of the line search, the
//! barrier parameter and the step sizes. The strategies communicate through
//! this one struct: the search-direction computation writes `d`, the line
//! search the trial point and the step sizes, the μ update `mu` and `tau`.

use crate::info::StepInfo;
use crate::iterate::{Iterate, Layout};
use crate::problem_data::InnerNlp;
use crate::residuals::{Residuals, barrier_objective, norm1, primal_residual};

/// κ_Σ of the bound-multiplier safeguard (paper Eq. (16)).
const KAPPA_SIGMA: f64 = 1e10;
/// IPOPT `tiny_step_tol`.
const TINY_STEP_TOL: f64 = 10.0 * f64::EPSILON;

/// Iterates, evaluations, residuals, step and trial point of one NLP.
pub(crate) struct IterateData {
    /// Variable layout and (possibly relaxed) bounds of `w = [x; s]`.
    pub lay: Layout,
    pub jac_struct: Vec<(usize, usize)>,
    /// Current iterate and its evaluations.
    pub it: Iterate,
    pub f: f64,
    pub grad_f: Vec<f64>,
    pub g: Vec<f64>,
    pub jac: Vec<f64>,
    pub hess: Vec<f64>,
    /// Residuals at the current iterate.
    pub res: Residuals,
    /// Search direction.
    pub d: Iterate,
    /// Trial point of the line search and its evaluations.
    pub w_t: Vec<f64>,
    pub f_t: f64,
    pub g_t: Vec<f64>,
    pub rc_t: Vec<f64>,
    pub grad_t: Vec<f64>,
    pub jac_t: Vec<f64>,
    /// ∇f and J at the trial point are already in `grad_t` / `jac_t`.
    pub trial_derivs_valid: bool,
    /// Barrier parameter and fraction-to-the-boundary parameter.
    pub mu: f64,
    pub tau: f64,
    /// Primal and dual step sizes of the accepted trial point.
    pub alpha_pr: f64,
    pub alpha_du: f64,
    /// The line search took a tiny step: the μ update must decrease μ.
    pub tiny_step_flag: bool,
    /// The step that led to the current iterate (for the table).
    pub step: StepInfo,
    /// (E_0, dual inf, primal inf, complementarity) at the current iterate.
    pub last_error: (f64, f64, f64, f64),
    /// Unscaled objective and constraint violation of the current iterate.
    pub report_obj: f64,
    pub report_inf_pr: f64,
}

impl IterateData {
    /// Zeroed storage for `nlp`, starting at barrier parameter `mu`.
    pub fn new(nlp: &dyn InnerNlp, mu: f64, tau: f64) -> Self {
        let lay = Layout::new(nlp);
        let (n, nw, m) = (lay.n, lay.nw, lay.m);
        let nj = nlp.jac_structure().len();
        let nh = nlp.hess_structure().len();
        Self {
            jac_struct: nlp.jac_structure().to_vec(),
            it: Iterate::zeros(nw, m),
            f: 0.0,
            grad_f: vec![0.0; n],
            g: vec![0.0; m],
            jac: vec![0.0; nj],
            hess: vec![0.0; nh],
            res: Residuals::zeros(nw, m),
            d: Iterate::zeros(nw, m),
            w_t: vec![0.0; nw],
            f_t: 0.0,
            g_t: vec![0.0; m],
            rc_t: vec![0.0; m],
            grad_t: vec![0.0; n],
            jac_t: vec![0.0; nj],
            trial_derivs_valid: false,
            mu,
            tau,
            alpha_pr: 0.0,
            alpha_du: 0.0,
            tiny_step_flag: false,
            step: StepInfo::default(),
            last_error: (0.0, 0.0, 0.0, 0.0),
            report_obj: 0.0,
            report_inf_pr: 0.0,
            lay,
        }
    }

    /// Recompute r_c, Aᵀy and ∇L at the current iterate.
    pub fn update_residuals(&mut self) {
        self.res.update(
            &self.lay,
            &self.jac_struct,
            &self.jac,
            &self.grad_f,
            &self.g,
            &self.it,
        );
    }

    /// (E_μ, dual inf, primal inf, complementarity) at the current iterate.
    pub fn opt_error(&self, mu: f64) -> (f64, f64, f64, f64) {
        self.res.optimality_error(&self.lay, &self.it, mu)
    }

    /// Constraint violation θ (1-norm) at the current iterate.
    pub fn theta(&self) -> f64 {
        self.res.theta()
    }

    /// Barrier objective φ_μ at the current iterate.
    pub fn barrier_objective(&self) -> f64 {
        barrier_objective(&self.lay, self.f, &self.it.w, self.mu)
    }

    /// Evaluate f, ∇f, g, J at `it.w`. False on a non-finite value.
    pub fn evaluate_current(&mut self, nlp: &mut dyn InnerNlp) -> bool {
        let n = self.lay.n;
        let x = &self.it.w[..n];
        match nlp.eval_f(x) {
            Some(f) => self.f = f,
            None => return false,
        }
        nlp.eval_grad(x, &mut self.grad_f)
            && nlp.eval_g(x, &mut self.g)
            && nlp.eval_jac(x, &mut self.jac)
    }

    /// Unscaled objective and violation of the current iterate.
    pub fn refresh_report(&mut self, nlp: &mut dyn InnerNlp) {
        let (o, v) = nlp.report(&self.it.w[..self.lay.n], self.f, &self.res.rc);
        self.report_obj = o;
        self.report_inf_pr = v;
    }

    /// Trial point w + α Δw along the search direction.
    pub fn set_trial(&mut self, alpha: f64) {
        for i in 0..self.lay.nw {
            self.w_t[i] = self.it.w[i] + alpha * self.d.w[i];
        }
    }

    /// Trial point w + α Δw along another primal direction `dw`.
    pub fn set_trial_along(&mut self, alpha: f64, dw: &[f64]) {
        for i in 0..self.lay.nw {
            self.w_t[i] = self.it.w[i] + alpha * dw[i];
        }
    }

    /// Evaluate f and g at the trial point; θ and φ_μ there, or None.
    pub fn eval_trial(&mut self, nlp: &mut dyn InnerNlp) -> Option<(f64, f64)> {
        let n = self.lay.n;
        let f = nlp.eval_f(&self.w_t[..n])?;
        if !nlp.eval_g(&self.w_t[..n], &mut self.g_t) {
            return None;
        }
        self.f_t = f;
        primal_residual(&self.lay, &self.g_t, &self.w_t, &mut self.rc_t);
        let theta = norm1(&self.rc_t);
        let phi = barrier_objective(&self.lay, f, &self.w_t, self.mu);
        if theta.is_finite() && phi.is_finite() {
            Some((theta, phi))
        } else {
            None
        }
    }

    /// Move to the accepted trial point: primal step, y with α_pr, z with α_z
    /// and the κ_Σ safeguard; evaluate ∇f and J there.
    pub fn accept_trial(&mut self, nlp: &mut dyn InnerNlp) -> bool {
        let n = self.lay.n;
        if !self.trial_derivs_valid
            && (!nlp.eval_grad(&self.w_t[..n], &mut self.grad_t)
                || !nlp.eval_jac(&self.w_t[..n], &mut self.jac_t))
        {
            return false;
        }
        self.trial_derivs_valid = false;
        std::mem::swap(&mut self.grad_f, &mut self.grad_t);
        std::mem::swap(&mut self.jac, &mut self.jac_t);
        self.it.w.copy_from_slice(&self.w_t);
        self.f = self.f_t;
        self.g.copy_from_slice(&self.g_t);
        let (ap, ad) = (self.alpha_pr, self.alpha_du);
        for j in 0..self.lay.m {
            self.it.y[j] += ap * self.d.y[j];
        }
        let lay = &self.lay;
        let mu = self.mu;
        for i in 0..lay.nw {
            if lay.has_lo[i] {
                let z = self.it.zl[i] + ad * self.d.zl[i];
                let s = self.it.w[i] - lay.lo[i];
                self.it.zl[i] = z.min(KAPPA_SIGMA * mu / s).max(mu / (KAPPA_SIGMA * s));
            }
            if lay.has_up[i] {
                let z = self.it.zu[i] + ad * self.d.zu[i];
                let s = lay.up[i] - self.it.w[i];
                self.it.zu[i] = z.min(KAPPA_SIGMA * mu / s).max(mu / (KAPPA_SIGMA * s));
            }
        }
        self.adjust_tiny_slacks();
        self.step.alpha_pr = ap;
        self.step.alpha_du = ad;
        true
    }

    /// Move a bound outward when a slack becomes numerically zero (IPOPT `slack_move`).
    fn adjust_tiny_slacks(&mut self) {
        let mv = f64::EPSILON.powf(0.75);
        let smin = f64::EPSILON * self.mu.min(1.0);
        let lay = &mut self.lay;
        for i in 0..lay.nw {
            if lay.has_lo[i] && self.it.w[i] - lay.lo[i] < smin {
                lay.lo[i] -= mv * lay.lo[i].abs().max(1.0);
            }
            if lay.has_up[i] && lay.up[i] - self.it.w[i] < smin {
                lay.up[i] += mv * lay.up[i].abs().max(1.0);
            }
        }
    }

    /// Tiny-step test (IPOPT `tiny_step_tol`).
    pub fn is_tiny_step(&self) -> bool {
        let mut mx = 0.0f64;
        for i in 0..self.lay.nw {
            mx = mx.max(self.d.w[i].abs() / (1.0 + self.it.w[i].abs()));
        }
        mx < TINY_STEP_TOL && self.theta() <= 1e-4
    }
}
