//! Filter line search (Wächter & Biegler 2006, Sec. 2.3–2.4; IPOPT
//! `FilterLSAcceptor` / `BacktrackingLineSearch`): fraction-to-the-boundary
//! rule, switching condition, Armijo and sufficient-decrease tests, filter
//! acceptability, second-order corrections, α_min, tiny steps and
//! backtracking on non-finite evaluations.

use crate::Options;
use crate::iterate::{Iterate, Layout};
use crate::iterate_data::IterateData;
use crate::problem_data::InnerNlp;
use crate::residuals::{a_transpose_y, barrier_gradient, dual_residual, norm_inf, norm1};
use crate::search_direction::SearchDirection;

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
const MAX_SOFT_RESTO_ITERS: usize = 10;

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
struct FilterResetState {
    last_rejection_due_to_filter: bool,
    successive: usize,
    n_resets: usize,
}

/// IPOPT `watchdog_shortened_iter_trigger`, `watchdog_trial_iter_max`.
const WATCHDOG_SHORTENED_ITER_TRIGGER: usize = 10;
const WATCHDOG_TRIAL_ITER_MAX: usize = 3;

/// Watchdog state (IPOPT `BacktrackingLineSearch::StartWatchDog`) with
/// preallocated copies of the watchdog point.
#[derive(Clone, Debug)]
struct Watchdog {
    active: bool,
    shortened: usize,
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
    fn new(nw: usize, n: usize, m: usize, nj: usize) -> Self {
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

/// Reference values of the line search at the current iterate.
#[derive(Clone, Copy, Debug)]
struct Reference {
    theta: f64,
    phi: f64,
    gtd: f64,
}

/// The filter line search with its state (IPOPT's `BacktrackingLineSearch`
/// with `FilterLSAcceptor`): the filter, θ_max/θ_min, the filter-reset
/// heuristic, the watchdog, the soft restoration phase, and its scratch
/// vectors (second-order correction, barrier gradient, soft-restoration trial
/// multipliers).
pub(crate) struct FilterLineSearch {
    pub filter: Filter,
    theta_max: f64,
    theta_min: f64,
    initialized: bool,
    fr: FilterResetState,
    wd: Watchdog,
    /// The previous step was a tiny step with small ‖Δy‖∞.
    last_tiny: bool,
    /// Soft restoration phase (IPOPT `in_soft_resto_phase_`) and its counter.
    in_soft_resto: bool,
    soft_resto_count: usize,
    max_soc: usize,
    /// Second-order-correction step and its constraint right-hand side.
    d_soc: Iterate,
    rc_soc: Vec<f64>,
    /// ∇φ_μ at the current iterate (scratch, length nw).
    gbar: Vec<f64>,
    /// Trial multipliers and ∇L of the soft restoration test (scratch).
    soft_trial: Iterate,
    soft_grad_lag: Vec<f64>,
}

/// Result of the filter line search.
enum LsOutcome {
    Accepted,
    Failed,
}

impl FilterLineSearch {
    /// Empty filter and workspace for the problem of `data`.
    pub fn new(data: &IterateData, opts: &Options) -> Self {
        let lay = &data.lay;
        let (nw, m) = (lay.nw, lay.m);
        Self {
            filter: Filter::default(),
            theta_max: f64::INFINITY,
            theta_min: 0.0,
            initialized: false,
            fr: Default::default(),
            wd: Watchdog::new(nw, lay.n, m, data.jac.len()),
            last_tiny: false,
            in_soft_resto: false,
            soft_resto_count: 0,
            max_soc: opts.max_soc,
            d_soc: Iterate::zeros(nw, m),
            rc_soc: vec![0.0; m],
            gbar: vec![0.0; nw],
            soft_trial: Iterate::zeros(nw, m),
            soft_grad_lag: vec![0.0; nw],
        }
    }

    /// Find an acceptable trial point along `data.d` (IPOPT's
    /// `FindAcceptableTrialPoint`): the filter line search or, after it
    /// failed, the soft restoration phase of full primal-dual steps. On
    /// `true` the trial point and the step sizes are in `data`, ready for
    /// [`IterateData::accept_trial`]; on `false` the restoration phase must
    /// run. `free_mu` says that the adaptive μ update is in free mode (the
    /// soft restoration test then measures the primal-dual error at μ = 0).
    pub fn find_acceptable_trial_point(
        &mut self,
        data: &mut IterateData,
        dir: &mut SearchDirection,
        nlp: &mut dyn InnerNlp,
        free_mu: bool,
    ) -> bool {
        if self.in_soft_resto {
            // Soft restoration phase: primal-dual steps until the filter
            // line search accepts again.
            self.soft_resto_count += 1;
            match self.try_soft_resto_step(data, nlp, free_mu) {
                Some(orig) if self.soft_resto_count <= MAX_SOFT_RESTO_ITERS => {
                    if orig {
                        self.in_soft_resto = false;
                        self.soft_resto_count = 0;
                    }
                    data.step.tag = if orig { 'S' } else { 's' };
                    true
                }
                _ => false,
            }
        } else {
            match self.line_search(data, dir, nlp) {
                LsOutcome::Accepted => true,
                LsOutcome::Failed => {
                    // Start the soft restoration phase: the filter gets the
                    // current point, then try the full primal-dual step.
                    let theta = data.theta();
                    let phi = data.barrier_objective();
                    self.filter.add(theta, phi);
                    data.trial_derivs_valid = false;
                    match self.try_soft_resto_step(data, nlp, free_mu) {
                        Some(orig) => {
                            self.in_soft_resto = !orig;
                            self.soft_resto_count = 0;
                            data.step.tag = if orig { 'S' } else { 's' };
                            true
                        }
                        None => {
                            self.in_soft_resto = true;
                            false
                        }
                    }
                }
            }
        }
    }

    /// Leave the soft restoration phase before the restoration phase runs.
    /// Returns true if the filter already holds the current point (it was
    /// added when the soft restoration phase started).
    pub fn leave_soft_restoration(&mut self) -> bool {
        let filter_has_current = self.in_soft_resto;
        self.in_soft_resto = false;
        self.soft_resto_count = 0;
        filter_has_current
    }

    /// Back from the restoration phase: the watchdog starts afresh.
    pub fn after_restoration(&mut self) {
        self.wd.shortened = 0;
        self.wd.active = false;
    }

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
                    self.reset();
                }
            } else {
                self.fr.successive = 0;
            }
        }
        self.fr.last_rejection_due_to_filter = false;
        true
    }

    /// IPOPT's line-search `Reset()`: empty filter, heuristic counters
    /// zeroed (after every change of μ).
    pub fn reset(&mut self) {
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

    /// Reference values (θ, φ_μ, ∇φ_μᵀΔ) at the current iterate and step.
    fn reference_here(&mut self, data: &IterateData) -> Reference {
        let theta = data.theta();
        let phi = data.barrier_objective();
        barrier_gradient(&data.lay, &data.grad_f, &data.it.w, data.mu, &mut self.gbar);
        let gtd: f64 = self.gbar.iter().zip(&data.d.w).map(|(a, b)| a * b).sum();
        Reference { theta, phi, gtd }
    }

    /// The filter line search with tiny-step handling and IPOPT's watchdog
    /// (`watchdog_shortened_iter_trigger` = 10, `watchdog_trial_iter_max` =
    /// 3). On success the trial point is in `w_t, f_t, g_t`, the step in
    /// `d`, and the step sizes in `alpha_pr/du`.
    fn line_search(
        &mut self,
        data: &mut IterateData,
        dir: &mut SearchDirection,
        nlp: &mut dyn InnerNlp,
    ) -> LsOutcome {
        let r_cur = self.reference_here(data);
        if !self.initialized {
            self.theta_max = THETA_MAX_FACT * r_cur.theta.max(1.0);
            self.theta_min = THETA_MIN_FACT * r_cur.theta.max(1.0);
            self.initialized = true;
        }
        let mut tiny = data.is_tiny_step();
        if self.wd.active && tiny {
            self.stop_watchdog(data, dir);
            tiny = false;
        }
        if !self.wd.active && !tiny && self.wd.shortened >= WATCHDOG_SHORTENED_ITER_TRIGGER {
            self.start_watchdog(r_cur, data);
        }
        let tau = data.tau;
        // Tiny step: take it without a line search. As IPOPT, the μ decrease
        // is forced (tiny_step_flag) only when the previous iteration was a
        // tiny step with ‖Δy‖∞ < tiny_step_y_tol as well.
        if tiny {
            let alpha_max = fraction_to_boundary_primal(&data.lay, &data.it.w, &data.d.w, tau);
            data.set_trial(alpha_max);
            if data.eval_trial(nlp).is_some() {
                data.step.ls = 1;
                if self.last_tiny {
                    data.step.tag = 'T';
                    data.tiny_step_flag = true;
                } else {
                    data.step.tag = 't';
                }
                self.last_tiny = norm_inf(&data.d.y) < TINY_STEP_Y_TOL;
                data.alpha_pr = alpha_max;
                data.alpha_du = dual_alpha_max(data);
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
                (self.reference_here(data), None)
            };
            match self.backtrack(data, dir, nlp, &r, skip_first, alpha_test) {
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
                        self.stop_watchdog(data, dir);
                        skip_first = true;
                        continue;
                    }
                    // Take the full step anyway (tag 'w'); the trial point is
                    // the one just evaluated at α_max.
                    data.step.tag = 'w';
                    data.step.ls = 1;
                    data.alpha_pr =
                        fraction_to_boundary_primal(&data.lay, &data.it.w, &data.d.w, tau);
                    data.alpha_du = dual_alpha_max(data);
                    self.wd.shortened = 0;
                    return LsOutcome::Accepted;
                }
            }
        }
    }

    /// IPOPT's DoBacktrackingLineSearch against the reference `r`; with
    /// `alpha_test` (watchdog) the f-type/Armijo tests use that step size and
    /// only the full step is tried.
    fn backtrack(
        &mut self,
        data: &mut IterateData,
        dir: &mut SearchDirection,
        nlp: &mut dyn InnerNlp,
        r: &Reference,
        skip_first: bool,
        alpha_test: Option<f64>,
    ) -> Backtrack {
        let tau = data.tau;
        let theta_curr = data.theta();
        let alpha_max = fraction_to_boundary_primal(&data.lay, &data.it.w, &data.d.w, tau);
        let alpha_z = dual_alpha_max(data);
        let in_wd = alpha_test.is_some();
        let alpha_min = if in_wd { alpha_max } else { self.alpha_min(r) };
        let mut alpha = alpha_max;
        if skip_first {
            alpha *= ALPHA_RED_FACTOR;
        }
        let mut n_steps = 0usize;
        let mut eval_error = false;
        while alpha > alpha_min || n_steps == 0 {
            data.set_trial(alpha);
            let at = alpha_test.unwrap_or(alpha);
            match data.eval_trial(nlp) {
                Some((theta_t, phi_t)) => {
                    if self.trial_acceptable(r, at, theta_t, phi_t) {
                        let ftype = self.is_ftype(r, at) && self.armijo(r, at, phi_t);
                        if !ftype {
                            self.filter
                                .add((1.0 - GAMMA_THETA) * r.theta, r.phi - GAMMA_PHI * r.theta);
                        }
                        data.step.tag = if ftype { 'f' } else { 'h' };
                        data.step.ls = n_steps + 1;
                        data.alpha_pr = alpha;
                        data.alpha_du = alpha_z;
                        return Backtrack::Accepted {
                            first: n_steps == 0 && !skip_first,
                        };
                    }
                    if in_wd {
                        break;
                    }
                    if alpha == alpha_max
                        && theta_curr <= theta_t
                        && self.max_soc > 0
                        && let Some((alpha_soc, phi_soc)) =
                            self.second_order_correction(data, dir, nlp, r, at, theta_t)
                    {
                        let ftype = self.is_ftype(r, at) && self.armijo(r, at, phi_soc);
                        if !ftype {
                            self.filter
                                .add((1.0 - GAMMA_THETA) * r.theta, r.phi - GAMMA_PHI * r.theta);
                        }
                        data.step.tag = if ftype { 'F' } else { 'H' };
                        data.step.ls = n_steps + 1;
                        std::mem::swap(&mut data.d, &mut self.d_soc);
                        data.alpha_pr = alpha_soc;
                        data.alpha_du = dual_alpha_max(data);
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
        data.step.ls = n_steps + 1;
        Backtrack::Failed { eval_error }
    }

    /// Remember the current point, its step and the reference values.
    fn start_watchdog(&mut self, r: Reference, data: &IterateData) {
        let wd = &mut self.wd;
        wd.active = true;
        wd.trials = 0;
        wd.reference = r;
        wd.it.copy_from(&data.it);
        wd.d.copy_from(&data.d);
        wd.f = data.f;
        wd.grad_f.copy_from_slice(&data.grad_f);
        wd.g.copy_from_slice(&data.g);
        wd.jac.copy_from_slice(&data.jac);
        wd.alpha_test = fraction_to_boundary_primal(&data.lay, &data.it.w, &data.d.w, data.tau);
    }

    /// Return to the watchdog point and its step.
    fn stop_watchdog(&mut self, data: &mut IterateData, dir: &mut SearchDirection) {
        let wd = &mut self.wd;
        wd.active = false;
        wd.shortened = 0;
        data.it.copy_from(&wd.it);
        data.d.copy_from(&wd.d);
        data.f = wd.f;
        data.grad_f.copy_from_slice(&wd.grad_f);
        data.g.copy_from_slice(&wd.g);
        data.jac.copy_from_slice(&wd.jac);
        data.update_residuals();
        // The factorization belongs to the abandoned point: no SOC from it.
        dir.discard_factorization();
    }

    /// Second-order corrections (at most `max_soc`), each tested with the
    /// original α. On success the trial point holds the corrected point and
    /// `d_soc` its step; returns (α_soc, φ_trial).
    fn second_order_correction(
        &mut self,
        data: &mut IterateData,
        dir: &mut SearchDirection,
        nlp: &mut dyn InnerNlp,
        r: &Reference,
        alpha: f64,
        theta_trial0: f64,
    ) -> Option<(f64, f64)> {
        if !dir.has_factorization() {
            return None;
        }
        let mut theta_trial = theta_trial0;
        let mut theta_old = 0.0;
        let mut alpha_soc = alpha;
        self.rc_soc.copy_from_slice(&data.res.rc);
        // The Newton right-hand side is still in `dir.rhs` except for the
        // constraint part, which is replaced below.
        let mut count = 0;
        while count < self.max_soc {
            if count > 0 && theta_trial > KAPPA_SOC * theta_old {
                break;
            }
            theta_old = theta_trial;
            for j in 0..data.lay.m {
                self.rc_soc[j] = alpha_soc * self.rc_soc[j] + data.rc_t[j];
                dir.rhs.y[j] = -self.rc_soc[j];
            }
            let _ = dir.solve_with_refinement(data);
            self.d_soc.copy_from(&dir.sol);
            alpha_soc = fraction_to_boundary_primal(&data.lay, &data.it.w, &self.d_soc.w, data.tau);
            data.set_trial_along(alpha_soc, &self.d_soc.w);
            count += 1;
            match data.eval_trial(nlp) {
                Some((theta_t, phi_t)) => {
                    if self.trial_acceptable(r, alpha, theta_t, phi_t) {
                        restore_newton_rhs_y(data, dir);
                        return Some((alpha_soc, phi_t));
                    }
                    theta_trial = theta_t;
                }
                None => break,
            }
        }
        restore_newton_rhs_y(data, dir);
        None
    }

    /// IPOPT's `TrySoftRestoStep`: the full primal-dual step with the common
    /// step size min(α_max, α_z,max). `Some(true)` if the trial point is
    /// acceptable to the filter line search, `Some(false)` if it only reduces
    /// the primal-dual error by the factor 0.9999, `None` if neither. On
    /// `Some`, the trial point (with ∇f and J evaluated) is ready for
    /// `accept_trial`.
    fn try_soft_resto_step(
        &mut self,
        data: &mut IterateData,
        nlp: &mut dyn InnerNlp,
        free_mu: bool,
    ) -> Option<bool> {
        let tau = data.tau;
        let ap = fraction_to_boundary_primal(&data.lay, &data.it.w, &data.d.w, tau);
        let ad = fraction_to_boundary_dual(
            &data.lay,
            &data.it.zl,
            &data.it.zu,
            &data.d.zl,
            &data.d.zu,
            tau,
        );
        let alpha = ap.min(ad);
        let r = self.reference_here(data);
        data.set_trial(alpha);
        let (theta_t, phi_t) = data.eval_trial(nlp)?;
        data.alpha_pr = alpha;
        data.alpha_du = alpha;
        data.step.ls = 1;
        if self.trial_acceptable(&r, 0.0, theta_t, phi_t) {
            return Some(true);
        }
        let n = data.lay.n;
        if !nlp.eval_grad(&data.w_t[..n], &mut data.grad_t)
            || !nlp.eval_jac(&data.w_t[..n], &mut data.jac_t)
        {
            return None;
        }
        data.trial_derivs_valid = true;
        // Trial multipliers and residuals.
        let lay = &data.lay;
        let t = &mut self.soft_trial;
        for j in 0..lay.m {
            t.y[j] = data.it.y[j] + alpha * data.d.y[j];
        }
        for i in 0..lay.nw {
            t.zl[i] = data.it.zl[i] + alpha * data.d.zl[i];
            t.zu[i] = data.it.zu[i] + alpha * data.d.zu[i];
            t.w[i] = data.w_t[i];
        }
        a_transpose_y(lay, &data.jac_struct, &data.jac_t, &t.y, &mut self.gbar);
        dual_residual(lay, &data.grad_t, &self.gbar, t, &mut self.soft_grad_lag);
        let mu = if free_mu { 0.0 } else { data.mu };
        let e_trial = pd_error(lay, &t.w, &t.zl, &t.zu, &self.soft_grad_lag, &data.rc_t, mu);
        let e_curr = pd_error(
            lay,
            &data.it.w,
            &data.it.zl,
            &data.it.zu,
            &data.res.grad_lag,
            &data.res.rc,
            mu,
        );
        if e_trial <= SOFT_RESTO_PDERROR_REDUCTION * e_curr {
            Some(false)
        } else {
            None
        }
    }
}

/// Largest dual step along `data.d` by the fraction-to-the-boundary rule.
fn dual_alpha_max(data: &IterateData) -> f64 {
    fraction_to_boundary_dual(
        &data.lay,
        &data.it.zl,
        &data.it.zu,
        &data.d.zl,
        &data.d.zu,
        data.tau,
    )
}

/// Put the constraint part of the Newton right-hand side back after the
/// second-order corrections replaced it.
fn restore_newton_rhs_y(data: &IterateData, dir: &mut SearchDirection) {
    for j in 0..data.lay.m {
        dir.rhs.y[j] = -data.res.rc[j];
    }
}

/// Average 1-norm primal-dual error at (w, y, z) with residuals `gl`
/// (∇L) and `rc`, at barrier parameter μ.
fn pd_error(
    lay: &Layout,
    w: &[f64],
    zl: &[f64],
    zu: &[f64],
    gl: &[f64],
    rc: &[f64],
    mu: f64,
) -> f64 {
    let mut e = norm1(gl) + norm1(rc);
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
