//! Feasibility restoration phase (Wächter & Biegler 2006, Sec. 3.3; IPOPT
//! `RestoMinC_1Nrm`, `RestoIpoptNLP`, `RestoIterateInitializer`,
//! `RestoConvCheck`).
//!
//! The restoration NLP, solved by a second run of the algorithm with its own
//! symbolic factorization:
//!
//! ```text
//! min  ρ Σ (p + n) + ζ/2 ‖D_R (x − x_R)‖²
//! s.t. g_L <= g(x) − p + n <= g_U,   x_L <= x <= x_U,   p, n >= 0
//! ```
//!
//! with ρ = `resto_penalty_parameter`, ζ = √μ and D_R = diag(1/max(1,|x_R|)).
//! It returns to the original problem as soon as the original trial point is
//! acceptable to the original filter and θ is reduced by the factor
//! `required_infeasibility_reduction`; if instead it converges to a
//! stationary point of the infeasibility that is not feasible, the problem is
//! declared locally infeasible.
//!
//! [`RestorationPhase::begin`] builds the restoration NLP and its options,
//! [`RestorationPhase::starting_point`] its first iterate; the algorithm runs
//! on it, and [`RestorationPhase::conclude`] with [`return_to_original`]
//! judge the outcome and map the result back.

use crate::convergence::RunExit;
use crate::iterate::Layout;
use crate::iterate_data::IterateData;
use crate::line_search::{Filter, FilterLineSearch};
use crate::problem_data::InnerNlp;
use crate::residuals::{barrier_objective, norm_inf, norm1, primal_residual};
use crate::{MuStrategy, Options, Status};

/// IPOPT `bound_mult_reset_threshold`.
const BOUND_MULT_RESET_THRESHOLD: f64 = 1e3;

/// The restoration NLP wrapping the original internal NLP.
pub(crate) struct RestoNlp<'a> {
    orig: &'a mut dyn InnerNlp,
    n: usize,
    m: usize,
    rho: f64,
    zeta: f64,
    x_ref: Vec<f64>,
    dr2: Vec<f64>,
    xl: Vec<f64>,
    xu: Vec<f64>,
    gl: Vec<f64>,
    gu: Vec<f64>,
    jac_struct: Vec<(usize, usize)>,
    hess_struct: Vec<(usize, usize)>,
    nj: usize,
    nh: usize,
    // Exit test against the original problem.
    orig_lay: Layout,
    orig_filter: Filter,
    orig_mu: f64,
    theta_target: f64,
    w_orig: Vec<f64>,
    g_orig: Vec<f64>,
    rc_orig: Vec<f64>,
    /// Original θ (1-norm, scaled) and max-norm at the last check.
    pub last_theta: f64,
    pub last_inf: f64,
    last_report: (f64, f64),
}

impl InnerNlp for RestoNlp<'_> {
    fn n(&self) -> usize {
        self.n + 2 * self.m
    }
    fn m(&self) -> usize {
        self.m
    }
    fn x_lower(&self) -> &[f64] {
        &self.xl
    }
    fn x_upper(&self) -> &[f64] {
        &self.xu
    }
    fn g_lower(&self) -> &[f64] {
        &self.gl
    }
    fn g_upper(&self) -> &[f64] {
        &self.gu
    }
    fn jac_structure(&self) -> &[(usize, usize)] {
        &self.jac_struct
    }
    fn hess_structure(&self) -> &[(usize, usize)] {
        &self.hess_struct
    }
    fn eval_f(&mut self, x: &[f64]) -> Option<f64> {
        let (n, m) = (self.n, self.m);
        let mut f = 0.0;
        for v in &x[n..n + 2 * m] {
            f += self.rho * v;
        }
        for i in 0..n {
            let d = x[i] - self.x_ref[i];
            f += 0.5 * self.zeta * self.dr2[i] * d * d;
        }
        if f.is_finite() { Some(f) } else { None }
    }
    fn eval_grad(&mut self, x: &[f64], grad: &mut [f64]) -> bool {
        let (n, m) = (self.n, self.m);
        for i in 0..n {
            grad[i] = self.zeta * self.dr2[i] * (x[i] - self.x_ref[i]);
        }
        for v in &mut grad[n..n + 2 * m] {
            *v = self.rho;
        }
        true
    }
    fn eval_g(&mut self, x: &[f64], g: &mut [f64]) -> bool {
        let (n, m) = (self.n, self.m);
        if !self.orig.eval_g(&x[..n], g) {
            return false;
        }
        for j in 0..m {
            g[j] += -x[n + j] + x[n + m + j];
        }
        true
    }
    fn eval_jac(&mut self, x: &[f64], vals: &mut [f64]) -> bool {
        let (n, m, nj) = (self.n, self.m, self.nj);
        if !self.orig.eval_jac(&x[..n], &mut vals[..nj]) {
            return false;
        }
        for j in 0..m {
            vals[nj + j] = -1.0;
            vals[nj + m + j] = 1.0;
        }
        true
    }
    fn eval_hess(&mut self, x: &[f64], sigma: f64, lambda: &[f64], vals: &mut [f64]) -> bool {
        let (n, nh) = (self.n, self.nh);
        if !self.orig.eval_hess(&x[..n], 0.0, lambda, &mut vals[..nh]) {
            return false;
        }
        for i in 0..n {
            vals[nh + i] = sigma * self.zeta * self.dr2[i];
        }
        true
    }
    fn report(&mut self, _x: &[f64], _f: f64, _g: &[f64]) -> (f64, f64) {
        self.last_report
    }
    fn reset_elastic(&self, x: &mut [f64], rc: &[f64], mu: f64) -> bool {
        let (n, m) = (self.n, self.m);
        for j in 0..m {
            // rc = c(x) − p + n, so the original residual is rc + p − n.
            let c = rc[j] + x[n + j] - x[n + m + j];
            let (p, nn) = elastic_pair(c, mu, self.rho);
            x[n + j] = p;
            x[n + m + j] = nn;
        }
        true
    }
    fn resto_exit_check(&mut self, w: &[f64]) -> bool {
        let (n, m) = (self.n, self.m);
        let nr = n + 2 * m;
        let md = self.orig_lay.md;
        self.w_orig[..n].copy_from_slice(&w[..n]);
        self.w_orig[n..].copy_from_slice(&w[nr..nr + md]);
        let f = match self.orig.eval_f(&w[..n]) {
            Some(f) => f,
            None => return false,
        };
        if !self.orig.eval_g(&w[..n], &mut self.g_orig) {
            return false;
        }
        self.last_report = self.orig.report(&w[..n], f, &self.g_orig);
        primal_residual(
            &self.orig_lay,
            &self.g_orig,
            &self.w_orig,
            &mut self.rc_orig,
        );
        let theta = norm1(&self.rc_orig);
        self.last_theta = theta;
        self.last_inf = norm_inf(&self.rc_orig);
        let phi = barrier_objective(&self.orig_lay, f, &self.w_orig, self.orig_mu);
        theta <= self.theta_target && phi.is_finite() && self.orig_filter.acceptable(theta, phi)
    }
}

/// One restoration phase: the restoration NLP over the original one, the
/// options of its solve, and what its starting point needs.
pub(crate) struct RestorationPhase<'a> {
    pub nlp: RestoNlp<'a>,
    pub opts: Options,
    /// μ_R = max(μ, ‖r_c‖∞): the restoration problem's initial μ.
    mu_r: f64,
    rho: f64,
}

impl<'a> RestorationPhase<'a> {
    /// Set up the restoration phase at the current iterate `data` of `nlp`.
    /// With `augment_filter` the current point goes into the filter of `ls`
    /// first (it is there already when the soft restoration phase started).
    /// `Err` at a (numerically) feasible point: there is nothing to restore,
    /// the line search failed for another reason.
    pub fn begin(
        data: &IterateData,
        ls: &mut FilterLineSearch,
        opts: &Options,
        nlp: &'a mut dyn InnerNlp,
        augment_filter: bool,
    ) -> Result<Self, Status> {
        if data.theta() <= opts.tol.min(opts.constr_viol_tol) * 1e-2 {
            return Err(Status::RestorationFailed);
        }
        let lay = &data.lay;
        let (n, m) = (lay.n, lay.m);
        let theta = data.theta();
        let phi = barrier_objective(lay, data.f, &data.it.w, data.mu);
        if augment_filter {
            ls.filter.add(theta, phi);
        }
        let rho = opts.resto_penalty_parameter;
        let mu = data.mu;
        let mu_r = mu.max(norm_inf(&data.res.rc));
        let x_ref = data.it.w[..n].to_vec();
        let dr2: Vec<f64> = x_ref
            .iter()
            .map(|v| 1.0 / v.abs().max(1.0).powi(2))
            .collect();
        let mut xl = lay.lo[..n].to_vec();
        let mut xu = lay.up[..n].to_vec();
        xl.extend(std::iter::repeat_n(0.0, 2 * m));
        xu.extend(std::iter::repeat_n(f64::INFINITY, 2 * m));
        // Constraint bounds as the original (current, possibly moved) slack bounds.
        let mut gl = vec![0.0; m];
        let mut gu = vec![0.0; m];
        for j in 0..m {
            let k = lay.slack_of[j];
            if k == usize::MAX {
                gl[j] = lay.eq_rhs[j];
                gu[j] = lay.eq_rhs[j];
            } else {
                gl[j] = lay.lo[n + k];
                gu[j] = lay.up[n + k];
            }
        }
        let nj = nlp.jac_structure().len();
        let nh = nlp.hess_structure().len();
        let mut jac_struct = nlp.jac_structure().to_vec();
        for j in 0..m {
            jac_struct.push((j, n + j));
        }
        for j in 0..m {
            jac_struct.push((j, n + m + j));
        }
        let mut hess_struct = nlp.hess_structure().to_vec();
        for i in 0..n {
            hess_struct.push((i, i));
        }
        let kappa = opts.required_infeasibility_reduction;
        let theta_target = (kappa * theta).max(opts.tol.min(opts.constr_viol_tol));
        let rn = RestoNlp {
            orig: nlp,
            n,
            m,
            rho,
            zeta: mu.sqrt(),
            x_ref,
            dr2,
            xl,
            xu,
            gl,
            gu,
            jac_struct,
            hess_struct,
            nj,
            nh,
            orig_lay: lay.clone(),
            orig_filter: ls.filter.clone(),
            orig_mu: mu,
            theta_target,
            w_orig: vec![0.0; lay.nw],
            g_orig: vec![0.0; m],
            rc_orig: vec![0.0; m],
            last_theta: theta,
            last_inf: norm_inf(&data.res.rc),
            last_report: (data.report_obj, data.report_inf_pr),
        };
        let mut ropts = opts.clone();
        ropts.mu_init = mu_r;
        ropts.constr_mult_init_max = 0.0;
        ropts.warm_start_init_point = false;
        // The restoration problem always uses the monotone update: its μ starts
        // at μ_R and follows the Fiacco–McCormick rule.
        ropts.mu_strategy = MuStrategy::Monotone;
        Ok(Self {
            nlp: rn,
            opts: ropts,
            mu_r,
            rho,
        })
    }

    /// Starting point of the restoration problem in `resto`: x_R, p and n
    /// from the quadratic formula, the same slacks, bound multipliers capped
    /// at ρ, y = 0.
    pub fn starting_point(&self, orig: &IterateData, resto: &mut IterateData) {
        let lay = &orig.lay;
        let (n, m, md) = (lay.n, lay.m, lay.md);
        let (mu_r, rho) = (self.mu_r, self.rho);
        let nr = n + 2 * m;
        let w = &mut resto.it.w;
        w[..n].copy_from_slice(&orig.it.w[..n]);
        for j in 0..m {
            let (pp, nn) = elastic_pair(orig.res.rc[j], mu_r, rho);
            w[n + j] = pp;
            w[n + m + j] = nn;
        }
        w[nr..nr + md].copy_from_slice(&orig.it.w[n..]);
        let rl = &resto.lay;
        let rit = &mut resto.it;
        for i in 0..n {
            rit.zl[i] = if rl.has_lo[i] {
                orig.it.zl[i].min(rho)
            } else {
                0.0
            };
            rit.zu[i] = if rl.has_up[i] {
                orig.it.zu[i].min(rho)
            } else {
                0.0
            };
        }
        for i in n..nr {
            rit.zl[i] = mu_r / rit.w[i];
            rit.zu[i] = 0.0;
        }
        for k in 0..md {
            let (ri, oi) = (nr + k, n + k);
            rit.zl[ri] = if rl.has_lo[ri] {
                orig.it.zl[oi].min(rho)
            } else {
                0.0
            };
            rit.zu[ri] = if rl.has_up[ri] {
                orig.it.zu[oi].min(rho)
            } else {
                0.0
            };
        }
        rit.y.iter_mut().for_each(|v| *v = 0.0);
    }

    /// Judge how the restoration run ended. A converged restoration problem
    /// whose point is still infeasible means local infeasibility; a feasible
    /// one that the filter does not accept restarts the filter of `ls`.
    pub fn conclude(
        self,
        exit: RunExit,
        ls: &mut FilterLineSearch,
        opts: &Options,
    ) -> Result<(), Status> {
        let last_inf = self.nlp.last_inf;
        drop(self);
        let feasible_threshold = 1e2 * opts.tol;
        match exit {
            RunExit::RestoSuccess => Ok(()),
            RunExit::Finished(Status::Success)
            | RunExit::Finished(Status::Acceptable)
            | RunExit::Finished(Status::StepTooSmall) => {
                if last_inf > feasible_threshold {
                    Err(Status::Infeasible)
                } else {
                    // Feasible, but not acceptable to the filter: restart it.
                    ls.reset();
                    Ok(())
                }
            }
            RunExit::Finished(
                st @ (Status::MaxIterations
                | Status::MaxWallTime
                | Status::UserStop
                | Status::InvalidNumber
                | Status::Diverging),
            ) => Err(st),
            RunExit::Finished(_) => Err(Status::RestorationFailed),
        }
    }
}

/// Back to the original problem: x, the slacks and the bound multipliers
/// of the restoration iterate `resto` into `data` (the bound multipliers
/// reset to `bound_mult_init_val` if any exceeds 1e3), y = 0. The caller
/// evaluates the new point.
pub(crate) fn return_to_original(resto: &IterateData, data: &mut IterateData, opts: &Options) {
    let lay = &data.lay;
    let (n, m, md) = (lay.n, lay.m, lay.md);
    let nr = n + 2 * m;
    let (it, rit) = (&mut data.it, &resto.it);
    it.w[..n].copy_from_slice(&rit.w[..n]);
    it.w[n..].copy_from_slice(&rit.w[nr..nr + md]);
    let mut zmax = 0.0f64;
    for i in 0..n {
        it.zl[i] = rit.zl[i];
        it.zu[i] = rit.zu[i];
    }
    for k in 0..md {
        it.zl[n + k] = rit.zl[nr + k];
        it.zu[n + k] = rit.zu[nr + k];
    }
    for i in 0..lay.nw {
        zmax = zmax.max(it.zl[i]).max(it.zu[i]);
    }
    if zmax > BOUND_MULT_RESET_THRESHOLD {
        let z0 = opts.bound_mult_init_val;
        for i in 0..lay.nw {
            it.zl[i] = if lay.has_lo[i] { z0 } else { 0.0 };
            it.zu[i] = if lay.has_up[i] { z0 } else { 0.0 };
        }
    }
    it.y.iter_mut().for_each(|v| *v = 0.0);
}

/// The elastic pair (p, n) ≥ 0 with p − n = c that minimises
/// ρ (p + n) − μ (ln p + ln n): n solves n² − (μ/ρ − c) n − μ c/(2ρ) = 0
/// (IPOPT's quadratic formula, used both to start the restoration phase and
/// for the second-level restoration).
fn elastic_pair(c: f64, mu: f64, rho: f64) -> (f64, f64) {
    let a = mu / (2.0 * rho) - 0.5 * c;
    let nn = (a + (a * a + mu * c / (2.0 * rho)).max(0.0).sqrt()).max(1e-300);
    ((c + nn).max(1e-300), nn)
}

#[cfg(test)]
mod tests {
    use super::elastic_pair;

    /// p − n = c, both positive, and the barrier stationarity
    /// 2ρ = μ/p + μ/n holds (the pair minimises ρ(p + n) − μ(ln p + ln n)).
    #[test]
    fn elastic_pair_is_the_barrier_minimiser() {
        for &(c, mu, rho) in &[
            (3.0, 0.1, 1000.0),
            (-2.5, 1e-3, 1000.0),
            (0.0, 1.0, 10.0),
            (1e-8, 1e-9, 1000.0),
            (-40.0, 3.0, 1.0),
        ] {
            let (p, n) = elastic_pair(c, mu, rho);
            assert!(p > 0.0 && n > 0.0, "c = {c}: p = {p}, n = {n}");
            assert!(
                (p - n - c).abs() <= 1e-12 * (1.0 + c.abs()),
                "c = {c}: p − n = {}",
                p - n
            );
            let stat = 2.0 * rho - mu / p - mu / n;
            assert!(stat.abs() <= 1e-8 * rho, "c = {c}: stationarity {stat}");
        }
    }
}
