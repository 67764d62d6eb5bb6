//! Filter line search (Wächter & Biegler 2006, Sec. 2.3–2.4; IPOPT
//! `FilterLSAcceptor` / `BacktrackingLineSearch`): fraction-to-the-boundary
//! rule, switching condition, Armijo and sufficient-decrease tests, filter
//! acceptability, second-order corrections, α_min, tiny steps and
//! backtracking on non-finite evaluations.

use crate::iterate::{Iterate, Layout};
use crate::problem_data::InnerNlp;
use crate::residuals::{barrier_gradient, barrier_objective, norm1, primal_residual};
use crate::solver::Core;

// IPOPT defaults.
const THETA_MAX_FACT: f64 = 1e4;
const THETA_MIN_FACT: f64 = 1e-4;
const DELTA: f64 = 1.0;
const S_PHI: f64 = 2.3;
const S_THETA: f64 = 1.1;
const ETA_PHI: f64 = 1e-8;
const GAMMA_THETA: f64 = 1e-5;
const GAMMA_PHI: f64 = 1e-8;
const ALPHA_RED_FACTOR: f64 = 0.5;
const ALPHA_MIN_FRAC: f64 = 0.05;
const KAPPA_SOC: f64 = 0.99;
const OBJ_MAX_INC: f64 = 5.0;
const TINY_STEP_Y_TOL: f64 = 1e-2;
/// IPOPT `soft_resto_pderror_reduction_factor`, `max_soft_resto_iters`.
const SOFT_RESTO_PDERROR_REDUCTION: f64 = 0.9999;
pub(crate) const MAX_SOFT_RESTO_ITERS: usize = 10;

/// IPOPT's `Compare_le`: lhs <= rhs up to 10 ε |base|.
fn compare_le(lhs: f64, rhs: f64, base: f64) -> bool {
    lhs - rhs <= 10.0 * f64::EPSILON * base.abs()
}

/// The filter: a set of (θ, φ) pairs that trial points must not be dominated by.
#[derive(Clone, Debug, Default)]
pub(crate) struct Filter {
    pub entries: Vec<(f64, f64)>,
}

impl Filter {
    pub fn acceptable(&self, theta: f64, phi: f64) -> bool {
        self.entries
            .iter()
            .all(|&(t, p)| compare_le(theta, t, t) || compare_le(phi, p, p))
    }
    /// Add (θ, φ) and drop the entries it dominates.
    pub fn add(&mut self, theta: f64, phi: f64) {
        self.entries.retain(|&(t, p)| !(t >= theta && p >= phi));
        self.entries.push((theta, phi));
    }
    pub fn clear(&mut self) {
        self.entries.clear();
    }
}

/// Largest α in (0, 1] keeping w + αΔ within (1−τ) of each finite bound.
pub(crate) fn fraction_to_boundary_primal(lay: &Layout, w: &[f64], dw: &[f64], tau: f64) -> f64 {
    let mut a = 1.0f64;
    for i in 0..lay.nw {
        let d = dw[i];
        if d < 0.0 && lay.has_lo[i] {
            a = a.min(-tau * (w[i] - lay.lo[i]) / d);
        } else if d > 0.0 && lay.has_up[i] {
            a = a.min(tau * (lay.up[i] - w[i]) / d);
        }
    }
    a
}

/// Same rule for the bound multipliers (z ≥ 0).
pub(crate) fn fraction_to_boundary_dual(
    lay: &Layout,
    zl: &[f64],
    zu: &[f64],
    dzl: &[f64],
    dzu: &[f64],
    tau: f64,
) -> f64 {
    let mut a = 1.0f64;
    for i in 0..lay.nw {
        if lay.has_lo[i] && dzl[i] < 0.0 {
            a = a.min(-tau * zl[i] / dzl[i]);
        }
        if lay.has_up[i] && dzu[i] < 0.0 {
            a = a.min(-tau * zu[i] / dzu[i]);
        }
    }
    a
}

enum Backtrack {
    Accepted { first: bool },
    Failed { eval_error: bool },
}

/// IPOPT `max_filter_resets`, `filter_reset_trigger`.
const MAX_FILTER_RESETS: usize = 5;
const FILTER_RESET_TRIGGER: usize = 5;

/// State of the filter-reset heuristic.
#[derive(Clone, Debug, Default)]
pub(crate) struct FilterResetState {
    pub last_rejection_due_to_filter: bool,
    pub successive: usize,
    pub n_resets: usize,
}

/// IPOPT `watchdog_shortened_iter_trigger`, `watchdog_trial_iter_max`.
const WATCHDOG_SHORTENED_ITER_TRIGGER: usize = 10;
const WATCHDOG_TRIAL_ITER_MAX: usize = 3;

/// Watchdog state (IPOPT `BacktrackingLineSearch::StartWatchDog`) with
/// preallocated copies of the watchdog point.
#[derive(Clone, Debug)]
pub(crate) struct Watchdog {
    pub active: bool,
    pub shortened: usize,
    trials: usize,
    alpha_test: f64,
    reference: Reference,
    it: Iterate,
    d: Iterate,
    f: f64,
    grad_f: Vec<f64>,
    g: Vec<f64>,
    jac: Vec<f64>,
}

impl Watchdog {
    pub fn new(nw: usize, n: usize, m: usize, nj: usize) -> Self {
        Self {
            active: false,
            shortened: 0,
            trials: 0,
            alpha_test: 1.0,
            reference: Reference {
                theta: 0.0,
                phi: 0.0,
                gtd: 0.0,
            },
            it: Iterate::zeros(nw, m),
            d: Iterate::zeros(nw, m),
            f: 0.0,
            grad_f: vec![0.0; n],
            g: vec![0.0; m],
            jac: vec![0.0; nj],
        }
    }
}

pub(crate) enum LsOutcome {
    Accepted,
    Failed,
}

/// Reference values of the line search at the current iterate.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Reference {
    theta: f64,
    phi: f64,
    gtd: f64,
}

impl Core {
    fn is_ftype(&self, r: &Reference, alpha: f64) -> bool {
        r.gtd < 0.0 && alpha * (-r.gtd).powf(S_PHI) > DELTA * r.theta.powf(S_THETA)
    }

    fn armijo(&self, r: &Reference, alpha: f64, phi_t: f64) -> bool {
        compare_le(phi_t - r.phi, ETA_PHI * alpha * r.gtd, r.phi)
    }

    /// IPOPT's CheckAcceptabilityOfTrialPoint, including the filter-reset
    /// heuristic (`max_filter_resets` = 5, `filter_reset_trigger` = 5): when
    /// in 5 successive accepted line searches the last rejected trial was
    /// rejected by the filter, the filter is cleared.
    fn trial_acceptable(&mut self, r: &Reference, alpha: f64, theta_t: f64, phi_t: f64) -> bool {
        if !(theta_t.is_finite() && phi_t.is_finite()) || theta_t > self.theta_max {
            return false;
        }
        let accept = if alpha > 0.0 && self.is_ftype(r, alpha) && r.theta <= self.theta_min {
            self.armijo(r, alpha, phi_t)
        } else {
            if phi_t > r.phi {
                let inc = (phi_t - r.phi).log10();
                if inc > OBJ_MAX_INC + r.phi.abs().log10().max(1.0) {
                    self.fr.last_rejection_due_to_filter = false;
                    return false;
                }
            }
            compare_le(theta_t, (1.0 - GAMMA_THETA) * r.theta, r.theta)
                || compare_le(phi_t - r.phi, -GAMMA_PHI * r.theta, r.phi)
        };
        if !accept {
            self.fr.last_rejection_due_to_filter = false;
            return false;
        }
        if !self.filter.acceptable(theta_t, phi_t) {
            self.fr.last_rejection_due_to_filter = true;
            return false;
        }
        if self.fr.n_resets < MAX_FILTER_RESETS {
            if self.fr.last_rejection_due_to_filter {
                self.fr.successive += 1;
                if self.fr.successive >= FILTER_RESET_TRIGGER {
                    self.fr.n_resets += 1;
                    self.reset_line_search();
                }
            } else {
                self.fr.successive = 0;
            }
        }
        self.fr.last_rejection_due_to_filter = false;
        true
    }

    /// IPOPT's line-search `Reset()`: empty filter, heuristic counters zeroed.
    pub(crate) fn reset_line_search(&mut self) {
        self.filter.clear();
        self.fr.successive = 0;
        self.fr.last_rejection_due_to_filter = false;
    }

    fn alpha_min(&self, r: &Reference) -> f64 {
        let mut a = GAMMA_THETA;
        if r.gtd < 0.0 {
            a = a.min(GAMMA_PHI * r.theta / (-r.gtd));
            if r.theta <= self.theta_min {
                a = a.min(DELTA * r.theta.powf(S_THETA) / (-r.gtd).powf(S_PHI));
            }
        }
        ALPHA_MIN_FRAC * a
    }

    /// Evaluate f and g at `self.w_t`; θ and φ there, or None.
    pub(crate) fn eval_trial(&mut self, nlp: &mut dyn InnerNlp) -> Option<(f64, f64)> {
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

    fn set_trial(&mut self, alpha: f64, use_soc: bool) {
        let d = if use_soc { &self.d_soc.w } else { &self.d.w };
        for i in 0..self.lay.nw {
            self.w_t[i] = self.it.w[i] + alpha * d[i];
        }
    }

    /// Reference values (θ, φ_μ, ∇φ_μᵀΔ) at the current iterate and step.
    fn reference_here(&mut self) -> Reference {
        let theta = self.theta();
        let phi = barrier_objective(&self.lay, self.f, &self.it.w, self.mu);
        barrier_gradient(&self.lay, &self.grad_f, &self.it.w, self.mu, &mut self.gbar);
        let gtd: f64 = self.gbar.iter().zip(&self.d.w).map(|(a, b)| a * b).sum();
        Reference { theta, phi, gtd }
    }

    /// The filter line search with tiny-step handling and IPOPT's watchdog
    /// (`watchdog_shortened_iter_trigger` = 10, `watchdog_trial_iter_max` =
    /// 3). On success the trial point is in `w_t, f_t, g_t`, the step in
    /// `d`, and the step sizes in `alpha_pr/du`.
    pub(crate) fn line_search(&mut self, nlp: &mut dyn InnerNlp) -> LsOutcome {
        let r_cur = self.reference_here();
        if !self.ls_initialized {
            self.theta_max = THETA_MAX_FACT * r_cur.theta.max(1.0);
            self.theta_min = THETA_MIN_FACT * r_cur.theta.max(1.0);
            self.ls_initialized = true;
        }
        let mut tiny = self.is_tiny_step();
        if self.wd.active && tiny {
            self.stop_watchdog();
            tiny = false;
        }
        if !self.wd.active && !tiny && self.wd.shortened >= WATCHDOG_SHORTENED_ITER_TRIGGER {
            self.start_watchdog(r_cur);
        }
        let tau = self.tau;
        // Tiny step: take it without a line search. As IPOPT, the μ decrease
        // is forced (tiny_step_flag) only when the previous iteration was a
        // tiny step with ‖Δy‖∞ < tiny_step_y_tol as well.
        if tiny {
            let alpha_max = fraction_to_boundary_primal(&self.lay, &self.it.w, &self.d.w, tau);
            self.set_trial(alpha_max, false);
            if self.eval_trial(nlp).is_some() {
                self.info.ls = 1;
                if self.last_tiny {
                    self.info.tag = 'T';
                    self.tiny_step_flag = true;
                } else {
                    self.info.tag = 't';
                }
                self.last_tiny = crate::residuals::norm_inf(&self.d.y) < TINY_STEP_Y_TOL;
                self.alpha_pr = alpha_max;
                self.alpha_du = self.dual_alpha_max();
                self.wd.shortened = 0;
                return LsOutcome::Accepted;
            }
        }
        self.last_tiny = false;
        let mut skip_first = false;
        loop {
            let (r, alpha_test) = if self.wd.active {
                (self.wd.reference, Some(self.wd.alpha_test))
            } else {
                (self.reference_here(), None)
            };
            match self.backtrack(nlp, &r, skip_first, alpha_test) {
                Backtrack::Accepted { first } => {
                    if self.wd.active {
                        // Watchdog successful.
                        self.wd.active = false;
                    }
                    if first {
                        self.wd.shortened = 0;
                    } else {
                        self.wd.shortened += 1;
                    }
                    return LsOutcome::Accepted;
                }
                Backtrack::Failed { eval_error } => {
                    if !self.wd.active {
                        return LsOutcome::Failed;
                    }
                    self.wd.trials += 1;
                    if eval_error || self.wd.trials > WATCHDOG_TRIAL_ITER_MAX {
                        // Back to the watchdog point, backtracking from there.
                        self.stop_watchdog();
                        skip_first = true;
                        continue;
                    }
                    // Take the full step anyway (tag 'w'); the trial point is
                    // the one just evaluated at α_max.
                    self.info.tag = 'w';
                    self.info.ls = 1;
                    self.alpha_pr =
                        fraction_to_boundary_primal(&self.lay, &self.it.w, &self.d.w, tau);
                    self.alpha_du = self.dual_alpha_max();
                    self.wd.shortened = 0;
                    return LsOutcome::Accepted;
                }
            }
        }
    }

    fn dual_alpha_max(&self) -> f64 {
        fraction_to_boundary_dual(
            &self.lay,
            &self.it.zl,
            &self.it.zu,
            &self.d.zl,
            &self.d.zu,
            self.tau,
        )
    }

    /// IPOPT's DoBacktrackingLineSearch against the reference `r`; with
    /// `alpha_test` (watchdog) the f-type/Armijo tests use that step size and
    /// only the full step is tried.
    fn backtrack(
        &mut self,
        nlp: &mut dyn InnerNlp,
        r: &Reference,
        skip_first: bool,
        alpha_test: Option<f64>,
    ) -> Backtrack {
        let tau = self.tau;
        let theta_curr = self.theta();
        let alpha_max = fraction_to_boundary_primal(&self.lay, &self.it.w, &self.d.w, tau);
        let alpha_z = self.dual_alpha_max();
        let in_wd = alpha_test.is_some();
        let alpha_min = if in_wd { alpha_max } else { self.alpha_min(r) };
        let mut alpha = alpha_max;
        if skip_first {
            alpha *= ALPHA_RED_FACTOR;
        }
        let mut n_steps = 0usize;
        let mut eval_error = false;
        while alpha > alpha_min || n_steps == 0 {
            self.set_trial(alpha, false);
            let at = alpha_test.unwrap_or(alpha);
            match self.eval_trial(nlp) {
                Some((theta_t, phi_t)) => {
                    if self.trial_acceptable(r, at, theta_t, phi_t) {
                        let ftype = self.is_ftype(r, at) && self.armijo(r, at, phi_t);
                        if !ftype {
                            self.filter
                                .add((1.0 - GAMMA_THETA) * r.theta, r.phi - GAMMA_PHI * r.theta);
                        }
                        self.info.tag = if ftype { 'f' } else { 'h' };
                        self.info.ls = n_steps + 1;
                        self.alpha_pr = alpha;
                        self.alpha_du = alpha_z;
                        return Backtrack::Accepted {
                            first: n_steps == 0 && !skip_first,
                        };
                    }
                    if in_wd {
                        break;
                    }
                    if alpha == alpha_max
                        && theta_curr <= theta_t
                        && self.opts.max_soc > 0
                        && let Some((alpha_soc, phi_soc)) =
                            self.second_order_correction(nlp, r, at, theta_t)
                    {
                        let ftype = self.is_ftype(r, at) && self.armijo(r, at, phi_soc);
                        if !ftype {
                            self.filter
                                .add((1.0 - GAMMA_THETA) * r.theta, r.phi - GAMMA_PHI * r.theta);
                        }
                        self.info.tag = if ftype { 'F' } else { 'H' };
                        self.info.ls = n_steps + 1;
                        std::mem::swap(&mut self.d, &mut self.d_soc);
                        self.alpha_pr = alpha_soc;
                        self.alpha_du = self.dual_alpha_max();
                        return Backtrack::Accepted {
                            first: n_steps == 0 && !skip_first,
                        };
                    }
                }
                None => {
                    eval_error = true;
                    if in_wd {
                        break;
                    }
                }
            }
            alpha *= ALPHA_RED_FACTOR;
            n_steps += 1;
        }
        self.info.ls = n_steps + 1;
        Backtrack::Failed { eval_error }
    }

    /// Remember the current point, its step and the reference values.
    fn start_watchdog(&mut self, r: Reference) {
        let wd = &mut self.wd;
        wd.active = true;
        wd.trials = 0;
        wd.reference = r;
        wd.it.copy_from(&self.it);
        wd.d.copy_from(&self.d);
        wd.f = self.f;
        wd.grad_f.copy_from_slice(&self.grad_f);
        wd.g.copy_from_slice(&self.g);
        wd.jac.copy_from_slice(&self.jac);
        wd.alpha_test = fraction_to_boundary_primal(&self.lay, &self.it.w, &self.d.w, self.tau);
    }

    /// Return to the watchdog point and its step.
    fn stop_watchdog(&mut self) {
        let wd = &mut self.wd;
        wd.active = false;
        wd.shortened = 0;
        self.it.copy_from(&wd.it);
        self.d.copy_from(&wd.d);
        self.f = wd.f;
        self.grad_f.copy_from_slice(&wd.grad_f);
        self.g.copy_from_slice(&wd.g);
        self.jac.copy_from_slice(&wd.jac);
        self.update_residuals();
        // The factorization belongs to the abandoned point: no SOC from it.
        self.kkt.have_factor = false;
    }

    /// Second-order corrections (at most `max_soc`), each tested with the
    /// original α. On success the trial point holds the corrected point and
    /// `d_soc` its step; returns (α_soc, φ_trial).
    fn second_order_correction(
        &mut self,
        nlp: &mut dyn InnerNlp,
        r: &Reference,
        alpha: f64,
        theta_trial0: f64,
    ) -> Option<(f64, f64)> {
        if !self.kkt.have_factor {
            return None;
        }
        let mut theta_trial = theta_trial0;
        let mut theta_old = 0.0;
        let mut alpha_soc = alpha;
        self.rc_soc.copy_from_slice(&self.rc);
        // The Newton right-hand side is still in `rhs` except for the
        // constraint part, which is replaced below.
        let mut count = 0;
        while count < self.opts.max_soc {
            if count > 0 && theta_trial > KAPPA_SOC * theta_old {
                break;
            }
            theta_old = theta_trial;
            for j in 0..self.lay.m {
                self.rc_soc[j] = alpha_soc * self.rc_soc[j] + self.rc_t[j];
                self.rhs.y[j] = -self.rc_soc[j];
            }
            let _ = self.solve_with_refinement();
            self.d_soc.copy_from(&self.sol);
            alpha_soc = fraction_to_boundary_primal(&self.lay, &self.it.w, &self.d_soc.w, self.tau);
            self.set_trial(alpha_soc, true);
            count += 1;
            match self.eval_trial(nlp) {
                Some((theta_t, phi_t)) => {
                    if self.trial_acceptable(r, alpha, theta_t, phi_t) {
                        self.restore_newton_rhs_y();
                        return Some((alpha_soc, phi_t));
                    }
                    theta_trial = theta_t;
                }
                None => break,
            }
        }
        self.restore_newton_rhs_y();
        None
    }

    /// Average 1-norm primal-dual error at (w, y, z) with residuals `gl`
    /// (∇L) and `rc`, at barrier parameter μ.
    fn pd_error(&self, w: &[f64], zl: &[f64], zu: &[f64], gl: &[f64], rc: &[f64], mu: f64) -> f64 {
        let lay = &self.lay;
        let mut e = crate::residuals::norm1(gl) + crate::residuals::norm1(rc);
        for i in 0..lay.nw {
            if lay.has_lo[i] {
                e += ((w[i] - lay.lo[i]) * zl[i] - mu).abs();
            }
            if lay.has_up[i] {
                e += ((lay.up[i] - w[i]) * zu[i] - mu).abs();
            }
        }
        e / ((lay.nw + lay.m + lay.n_lo + lay.n_up).max(1) as f64)
    }

    /// IPOPT's `TrySoftRestoStep`: the full primal-dual step with the common
    /// step size min(α_max, α_z,max). `Some(true)` if the trial point is
    /// acceptable to the filter line search, `Some(false)` if it only reduces
    /// the primal-dual error by the factor 0.9999, `None` if neither. On
    /// `Some`, the trial point (with ∇f and J evaluated) is ready for
    /// `accept_trial`.
    pub(crate) fn try_soft_resto_step(&mut self, nlp: &mut dyn InnerNlp) -> Option<bool> {
        let tau = self.tau;
        let ap = fraction_to_boundary_primal(&self.lay, &self.it.w, &self.d.w, tau);
        let ad = fraction_to_boundary_dual(
            &self.lay,
            &self.it.zl,
            &self.it.zu,
            &self.d.zl,
            &self.d.zu,
            tau,
        );
        let alpha = ap.min(ad);
        let theta = self.theta();
        let phi = barrier_objective(&self.lay, self.f, &self.it.w, self.mu);
        barrier_gradient(&self.lay, &self.grad_f, &self.it.w, self.mu, &mut self.gbar);
        let gtd: f64 = self.gbar.iter().zip(&self.d.w).map(|(a, b)| a * b).sum();
        let r = Reference { theta, phi, gtd };
        self.set_trial(alpha, false);
        let (theta_t, phi_t) = self.eval_trial(nlp)?;
        self.alpha_pr = alpha;
        self.alpha_du = alpha;
        self.info.ls = 1;
        if self.trial_acceptable(&r, 0.0, theta_t, phi_t) {
            return Some(true);
        }
        let n = self.lay.n;
        if !nlp.eval_grad(&self.w_t[..n], &mut self.grad_t)
            || !nlp.eval_jac(&self.w_t[..n], &mut self.jac_t)
        {
            return None;
        }
        self.trial_derivs_valid = true;
        // Trial multipliers and residuals (scratch: d_aff).
        let mut t = std::mem::replace(&mut self.d_aff, crate::iterate::Iterate::zeros(0, 0));
        for j in 0..self.lay.m {
            t.y[j] = self.it.y[j] + alpha * self.d.y[j];
        }
        for i in 0..self.lay.nw {
            t.zl[i] = self.it.zl[i] + alpha * self.d.zl[i];
            t.zu[i] = self.it.zu[i] + alpha * self.d.zu[i];
            t.w[i] = self.w_t[i];
        }
        crate::residuals::a_transpose_y(
            &self.lay,
            &self.jac_struct,
            &self.jac_t,
            &t.y,
            &mut self.gbar,
        );
        let mut gl = std::mem::take(&mut self.kres);
        crate::residuals::dual_residual(
            &self.lay,
            &self.grad_t,
            &self.gbar,
            &t,
            &mut gl[..self.lay.nw],
        );
        let mu = if self.opts.mu_strategy == crate::MuStrategy::Adaptive
            && !self.adaptive.monotone_mode
        {
            0.0
        } else {
            self.mu
        };
        let e_trial = self.pd_error(&t.w, &t.zl, &t.zu, &gl[..self.lay.nw], &self.rc_t, mu);
        let e_curr = self.pd_error(
            &self.it.w,
            &self.it.zl,
            &self.it.zu,
            &self.grad_lag,
            &self.rc,
            mu,
        );
        self.kres = gl;
        self.d_aff = t;
        if e_trial <= SOFT_RESTO_PDERROR_REDUCTION * e_curr {
            Some(false)
        } else {
            None
        }
    }

    fn restore_newton_rhs_y(&mut self) {
        for j in 0..self.lay.m {
            self.rhs.y[j] = -self.rc[j];
        }
    }
}
