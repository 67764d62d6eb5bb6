//! The interior-point core: Algorithm A of Wächter & Biegler (2006), as
//! IPOPT implements it. One [`Core`] iterates on one [`InnerNlp`]; the
//! restoration phase runs a second `Core` on the restoration NLP.
//!
//! Per iteration (the loop in [`Core::run`]):
//! 1. residuals and the optimality error; print the row; test convergence;
//! 2. barrier parameter update (monotone or adaptive);
//! 3. search direction from the augmented system with inertia correction;
//! 4. filter line search (with second-order corrections), or the
//!    feasibility restoration phase when it fails;
//! 5. accept the trial point, update the bound multipliers with α_z and the
//!    κ_Σ safeguard.

use std::time::Instant;

use crate::iterate::{Iterate, Layout};
use crate::kkt::{FactorOutcome, Kkt, PivotTolerance};
use crate::line_search::{Filter, LsOutcome, MAX_SOFT_RESTO_ITERS};
use crate::problem_data::{InnerNlp, ProblemData};
use crate::residuals::*;
use crate::{IterationRecord, NlpProblem, Options, ProblemError, SolveResult, Status, Timings};

/// A read-only view of the current iterate, passed to the callback.
pub struct IterateView<'a> {
    /// The iteration statistics (one row of the table).
    pub record: &'a IterationRecord,
    /// Current primal point (original variables, unscaled).
    pub x: &'a [f64],
    /// Current constraint multipliers (unscaled).
    pub lambda: &'a [f64],
}

/// κ_Σ of the bound-multiplier safeguard (paper Eq. (16)).
const KAPPA_SIGMA: f64 = 1e10;
/// IPOPT `tiny_step_tol`.
const TINY_STEP_TOL: f64 = 10.0 * f64::EPSILON;
/// IPOPT `residual_ratio_max`, `residual_ratio_singular`, `residual_improvement_factor`.
const RESIDUAL_RATIO_MAX: f64 = 1e-10;
const RESIDUAL_RATIO_SINGULAR: f64 = 1e-5;
const RESIDUAL_IMPROVEMENT_FACTOR: f64 = 0.999999999;

/// State shared between the main core and the restoration core.
pub(crate) struct Shared<'c> {
    pub iter: usize,
    pub start: Instant,
    pub t_factor: f64,
    pub t_solve: f64,
    pub t_symbolic: f64,
    pub history: Vec<IterationRecord>,
    pub rows_printed: usize,
    pub print: bool,
    pub record: bool,
    pub callback: Option<&'c mut dyn FnMut(&IterateView<'_>) -> bool>,
    pub view_x: Vec<f64>,
    pub view_lam: Vec<f64>,
}

/// Information about the step that led to the current iterate (for the table).
#[derive(Clone, Copy, Debug)]
pub(crate) struct StepInfo {
    pub d_norm: f64,
    pub reg: f64,
    pub alpha_du: f64,
    pub alpha_pr: f64,
    pub tag: char,
    pub ls: usize,
}

impl Default for StepInfo {
    fn default() -> Self {
        Self {
            d_norm: 0.0,
            reg: 0.0,
            alpha_du: 0.0,
            alpha_pr: 0.0,
            tag: ' ',
            ls: 0,
        }
    }
}

/// How a core run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CoreExit {
    Finished(Status),
    /// Restoration core only: the original problem's trial point is acceptable.
    RestoSuccess,
}

/// IPOPT's inertia-correction state (PDPerturbationHandler).
#[derive(Clone, Debug)]
pub(crate) struct Perturbation {
    pub dw: f64,
    pub dc: f64,
    dw_last: f64,
    jac_degenerate: bool,
    degen_iters: usize,
    tried_dc_retry: bool,
    always_cd: bool,
    mu: f64,
    /// Consecutive steps whose first trial (δ_w = δ_c = 0) was singular.
    sing_streak: usize,
    /// `Options::predict_singular_first_trial`.
    predict: bool,
    /// This step skipped the first trial (predicted singular, see `start`).
    pub predicted: bool,
}

const DW_MIN: f64 = 1e-20;
const DW_FIRST: f64 = 1e-4;
const DW_INC_FIRST: f64 = 100.0;
const DW_INC: f64 = 8.0;
const DW_DEC: f64 = 1.0 / 3.0;
const DW_MAX: f64 = 1e20;
const DC_BAR: f64 = 1e-8;
const KAPPA_C: f64 = 0.25;
const DEGEN_ITERS_MAX: usize = 3;

impl Perturbation {
    fn new(always_cd: bool) -> Self {
        Self {
            dw: 0.0,
            dc: 0.0,
            dw_last: 0.0,
            jac_degenerate: false,
            degen_iters: 0,
            tried_dc_retry: false,
            always_cd,
            mu: 0.1,
            sing_streak: 0,
            predict: true,
            predicted: false,
        }
    }
    pub fn delta_cd(&self) -> f64 {
        DC_BAR * self.mu.powf(KAPPA_C)
    }
    /// IC-1: start of a step computation.
    ///
    /// When the first trial (δ_w = δ_c = 0) was singular in the last two
    /// steps, it is predicted singular and skipped: the step starts at
    /// (0, δ̄_c μ^κ_c), which is where IC-2 would continue anyway, so the
    /// trial sequence and the step are IPOPT's; only the factorization that
    /// would report the singularity is saved. Every 8th step re-tests it.
    fn start(&mut self, mu: f64) {
        self.mu = mu;
        self.dw = 0.0;
        self.dc = if self.jac_degenerate || self.always_cd {
            self.delta_cd()
        } else {
            0.0
        };
        self.predicted = self.predict
            && self.dc == 0.0
            && self.sing_streak >= 2
            && !self.sing_streak.is_multiple_of(8);
        if self.predicted {
            self.dc = self.delta_cd();
            self.sing_streak += 1;
        }
        self.tried_dc_retry = false;
    }
    /// Record the outcome of an unpredicted first trial (δ_w = δ_c = 0).
    fn observe_first_trial(&mut self, singular: bool) {
        if singular {
            self.sing_streak += 1;
        } else {
            self.sing_streak = 0;
        }
    }
    /// Singular matrix (zero pivot, too few negative eigenvalues, or bad
    /// refinement): IC-2, then the δ_w increase.
    fn singular(&mut self) -> bool {
        if self.dc == 0.0 {
            self.dc = self.delta_cd();
            true
        } else {
            self.wrong_inertia()
        }
    }
    /// Too many negative eigenvalues: IC-3/IC-5/IC-6.
    fn wrong_inertia(&mut self) -> bool {
        if self.dw == 0.0 {
            self.dw = if self.dw_last == 0.0 {
                DW_FIRST
            } else {
                (DW_DEC * self.dw_last).max(DW_MIN)
            };
        } else if self.dw_last == 0.0 || 1e5 * self.dw_last < self.dw {
            self.dw *= DW_INC_FIRST;
        } else {
            self.dw *= DW_INC;
        }
        if self.dw > DW_MAX {
            if !self.tried_dc_retry && self.dc == 0.0 {
                self.tried_dc_retry = true;
                self.dc = self.delta_cd();
                self.dw = 0.0;
                return true;
            }
            self.dw_last = 0.0;
            return false;
        }
        true
    }
    /// IC-4 success: remember δ_w and update the degeneracy heuristic.
    fn finalize(&mut self) {
        if self.dw > 0.0 {
            self.dw_last = self.dw;
        }
        if !self.always_cd && !self.jac_degenerate {
            if self.dc > 0.0 && self.dw == 0.0 {
                self.degen_iters += 1;
                if self.degen_iters >= DEGEN_ITERS_MAX {
                    self.jac_degenerate = true;
                }
            } else {
                self.degen_iters = 0;
            }
        }
    }
}

/// The interior-point core with its preallocated workspace.
pub(crate) struct Core {
    pub opts: Options,
    pub is_resto: bool,
    pub lay: Layout,
    pub kkt: Kkt,
    pub jac_struct: Vec<(usize, usize)>,
    pub obj_scale: f64,
    /// Current iterate and its evaluations.
    pub it: Iterate,
    pub f: f64,
    pub grad_f: Vec<f64>,
    pub g: Vec<f64>,
    pub jac: Vec<f64>,
    pub hess: Vec<f64>,
    /// Derived quantities at the current iterate.
    pub rc: Vec<f64>,
    pub aty: Vec<f64>,
    pub grad_lag: Vec<f64>,
    pub gbar: Vec<f64>,
    pub sigma: Vec<f64>,
    /// Search direction, SOC direction, linear-solve output.
    pub d: Iterate,
    pub d_soc: Iterate,
    /// Affine and centering directions of the adaptive μ oracle.
    pub d_aff: Iterate,
    pub d_cen: Iterate,
    pub sol: Iterate,
    pub rhs: Iterate,
    pub res: Iterate,
    pub corr: Iterate,
    pub kv: Vec<f64>,
    pub kres: Vec<f64>,
    /// Trial point.
    pub w_t: Vec<f64>,
    pub f_t: f64,
    pub g_t: Vec<f64>,
    pub rc_t: Vec<f64>,
    pub rc_soc: Vec<f64>,
    pub grad_t: Vec<f64>,
    pub jac_t: Vec<f64>,
    /// Barrier parameter and fraction-to-the-boundary parameter.
    pub mu: f64,
    pub tau: f64,
    pub filter: Filter,
    pub theta_max: f64,
    pub theta_min: f64,
    pub ls_initialized: bool,
    pub pert: Perturbation,
    pub tiny_step_flag: bool,
    pub last_tiny: bool,
    /// ∇f and J at the trial point are already in grad_t / jac_t.
    pub trial_derivs_valid: bool,
    /// Watchdog of the line search.
    pub wd: crate::line_search::Watchdog,
    /// Filter-reset heuristic state.
    pub fr: crate::line_search::FilterResetState,
    /// Last iterate that passed the acceptable-level test (IPOPT
    /// `StoreAcceptablePoint`), restored if the restoration phase fails.
    pub acceptable_it: Iterate,
    pub have_acceptable: bool,
    /// Soft restoration phase (IPOPT `in_soft_resto_phase_`) and its counter.
    pub in_soft_resto: bool,
    pub soft_resto_count: usize,
    pub acceptable_count: usize,
    pub last_obj: f64,
    pub info: StepInfo,
    pub alpha_pr: f64,
    pub alpha_du: f64,
    /// Adaptive μ state.
    pub adaptive: crate::mu_update::AdaptiveState,
    /// Unscaled report values of the current iterate.
    pub report_obj: f64,
    pub report_inf_pr: f64,
    pub last_error: (f64, f64, f64, f64),
    /// Time in numeric factorizations and in solves of this core.
    pub t_factor: f64,
    pub t_solve: f64,
}

impl Core {
    pub fn new(nlp: &dyn InnerNlp, opts: Options, is_resto: bool) -> Result<Self, String> {
        let lay = Layout::new(nlp);
        let kkt = Kkt::new(
            lay.n,
            &lay.ineq,
            lay.m,
            nlp.hess_structure(),
            nlp.jac_structure(),
            PivotTolerance {
                initial: opts.pivot_tolerance,
                max: opts.pivot_tolerance_max,
            },
        )?;
        let (n, nw, m) = (lay.n, lay.nw, lay.m);
        let nj = nlp.jac_structure().len();
        let nh = nlp.hess_structure().len();
        let dim = kkt.dim;
        let z = || Iterate::zeros(nw, m);
        // IPOPT's adaptive update starts in free mode and shows μ = 1 at
        // iteration 0; the monotone update starts at mu_init.
        let mu = if opts.mu_strategy == crate::MuStrategy::Adaptive && !is_resto {
            1.0
        } else {
            opts.mu_init
        };
        let tau = opts.tau_min.max(1.0 - mu);
        let always_cd = opts.perturb_always_cd;
        Ok(Self {
            is_resto,
            jac_struct: nlp.jac_structure().to_vec(),
            obj_scale: 1.0,
            it: z(),
            f: 0.0,
            grad_f: vec![0.0; n],
            g: vec![0.0; m],
            jac: vec![0.0; nj],
            hess: vec![0.0; nh],
            rc: vec![0.0; m],
            aty: vec![0.0; nw],
            grad_lag: vec![0.0; nw],
            gbar: vec![0.0; nw],
            sigma: vec![0.0; nw],
            d: z(),
            d_soc: z(),
            d_aff: z(),
            d_cen: z(),
            sol: z(),
            rhs: z(),
            res: z(),
            corr: z(),
            kv: vec![0.0; dim],
            kres: vec![0.0; dim],
            w_t: vec![0.0; nw],
            f_t: 0.0,
            g_t: vec![0.0; m],
            rc_t: vec![0.0; m],
            rc_soc: vec![0.0; m],
            grad_t: vec![0.0; n],
            jac_t: vec![0.0; nj],
            mu,
            tau,
            filter: Filter::default(),
            theta_max: f64::INFINITY,
            theta_min: 0.0,
            ls_initialized: false,
            pert: Perturbation {
                predict: opts.predict_singular_first_trial,
                ..Perturbation::new(always_cd)
            },
            tiny_step_flag: false,
            last_tiny: false,
            trial_derivs_valid: false,
            wd: crate::line_search::Watchdog::new(nw, n, m, nj),
            fr: Default::default(),
            acceptable_it: z(),
            have_acceptable: false,
            in_soft_resto: false,
            soft_resto_count: 0,
            acceptable_count: 0,
            last_obj: f64::NAN,
            info: StepInfo::default(),
            alpha_pr: 0.0,
            alpha_du: 0.0,
            adaptive: Default::default(),
            report_obj: 0.0,
            report_inf_pr: 0.0,
            last_error: (0.0, 0.0, 0.0, 0.0),
            t_factor: 0.0,
            t_solve: 0.0,
            lay,
            kkt,
            opts,
        })
    }

    /// Recompute r_c, Aᵀy and ∇L at the current iterate.
    pub fn update_residuals(&mut self) {
        primal_residual(&self.lay, &self.g, &self.it.w, &mut self.rc);
        a_transpose_y(
            &self.lay,
            &self.jac_struct,
            &self.jac,
            &self.it.y,
            &mut self.aty,
        );
        dual_residual(
            &self.lay,
            &self.grad_f,
            &self.aty,
            &self.it,
            &mut self.grad_lag,
        );
    }

    /// (E_μ, dual inf, primal inf, complementarity) at the current iterate.
    pub fn opt_error(&self, mu: f64) -> (f64, f64, f64, f64) {
        let (sd, sc) = error_scaling(&self.lay, &self.it);
        let dual = norm_inf(&self.grad_lag);
        let primal = norm_inf(&self.rc);
        let compl = complementarity_inf(&self.lay, &self.it, mu);
        ((dual / sd).max(primal).max(compl / sc), dual, primal, compl)
    }

    /// Constraint violation θ (1-norm) at the current iterate.
    pub fn theta(&self) -> f64 {
        norm1(&self.rc)
    }

    /// Σ = Z_L (W−L)⁻¹ + Z_U (U−W)⁻¹.
    fn compute_sigma(&mut self) {
        let lay = &self.lay;
        for i in 0..lay.nw {
            let mut s = 0.0;
            if lay.has_lo[i] {
                s += self.it.zl[i] / (self.it.w[i] - lay.lo[i]);
            }
            if lay.has_up[i] {
                s += self.it.zu[i] / (lay.up[i] - self.it.w[i]);
            }
            self.sigma[i] = s;
        }
    }

    /// Newton right-hand side of the full system into `self.rhs`.
    pub fn newton_rhs(&mut self) {
        let lay = &self.lay;
        for i in 0..lay.nw {
            self.rhs.w[i] = -(self.grad_lag[i] + damping(lay, i, self.mu));
            self.rhs.zl[i] = if lay.has_lo[i] {
                self.mu - (self.it.w[i] - lay.lo[i]) * self.it.zl[i]
            } else {
                0.0
            };
            self.rhs.zu[i] = if lay.has_up[i] {
                self.mu - (lay.up[i] - self.it.w[i]) * self.it.zu[i]
            } else {
                0.0
            };
        }
        for j in 0..lay.m {
            self.rhs.y[j] = -self.rc[j];
        }
    }

    /// Solve the reduced system for the full right-hand side `rhs`, writing the
    /// full solution into `out`.
    fn reduced_solve(&mut self, which: Which) {
        let lay = &self.lay;
        let nw = lay.nw;
        let (rhs, out) = match which {
            Which::Rhs => (&self.rhs, &mut self.sol),
            Which::Res => (&self.res, &mut self.corr),
        };
        for i in 0..nw {
            let mut v = rhs.w[i];
            if lay.has_lo[i] {
                v += rhs.zl[i] / (self.it.w[i] - lay.lo[i]);
            }
            if lay.has_up[i] {
                v -= rhs.zu[i] / (lay.up[i] - self.it.w[i]);
            }
            self.kv[i] = v;
        }
        for j in 0..lay.m {
            self.kv[nw + j] = rhs.y[j];
        }
        self.kkt.solve_in_place(&mut self.kv);
        out.w.copy_from_slice(&self.kv[..nw]);
        out.y.copy_from_slice(&self.kv[nw..]);
        for i in 0..nw {
            out.zl[i] = if lay.has_lo[i] {
                (rhs.zl[i] - self.it.zl[i] * out.w[i]) / (self.it.w[i] - lay.lo[i])
            } else {
                0.0
            };
            out.zu[i] = if lay.has_up[i] {
                (rhs.zu[i] + self.it.zu[i] * out.w[i]) / (lay.up[i] - self.it.w[i])
            } else {
                0.0
            };
        }
    }

    /// res = rhs − K_full · sol; returns the residual ratio.
    fn full_residual(&mut self, nrhs: f64) -> f64 {
        let lay = &self.lay;
        let nw = lay.nw;
        self.kv[..nw].copy_from_slice(&self.sol.w);
        self.kv[nw..].copy_from_slice(&self.sol.y);
        self.kkt.matvec(&self.kv, &mut self.kres);
        let (sol, rhs, res) = (&self.sol, &self.rhs, &mut self.res);
        let (mut nres, mut nsol) = (0.0f64, 0.0f64);
        for i in 0..nw {
            let (sw, szl, szu) = (sol.w[i], sol.zl[i], sol.zu[i]);
            let rw = rhs.w[i] - (self.kres[i] - self.sigma[i] * sw - szl + szu);
            let rl = if lay.has_lo[i] {
                rhs.zl[i] - (self.it.zl[i] * sw + (self.it.w[i] - lay.lo[i]) * szl)
            } else {
                0.0
            };
            let ru = if lay.has_up[i] {
                rhs.zu[i] - (-self.it.zu[i] * sw + (lay.up[i] - self.it.w[i]) * szu)
            } else {
                0.0
            };
            res.w[i] = rw;
            res.zl[i] = rl;
            res.zu[i] = ru;
            nres = nres.max(rw.abs()).max(rl.abs()).max(ru.abs());
            nsol = nsol.max(sw.abs()).max(szl.abs()).max(szu.abs());
        }
        for j in 0..lay.m {
            let r = rhs.y[j] - self.kres[nw + j];
            res.y[j] = r;
            nres = nres.max(r.abs());
            nsol = nsol.max(sol.y[j].abs());
        }
        let denom = nsol.min(1e6 * nrhs) + nrhs;
        if !(nres.is_finite() && nsol.is_finite()) {
            f64::INFINITY
        } else if denom == 0.0 {
            if nres == 0.0 { 0.0 } else { f64::INFINITY }
        } else {
            nres / denom
        }
    }

    /// Solve with the current factorization and iterative refinement on the
    /// full system; the solution is in `self.sol`. Returns the residual ratio.
    pub fn solve_with_refinement(&mut self) -> f64 {
        let t = Instant::now();
        let nrhs = it_norm_inf(&self.rhs);
        self.reduced_solve(Which::Rhs);
        let mut ratio = self.full_residual(nrhs);
        let mut steps = 0;
        loop {
            if steps >= self.opts.max_refinement_steps {
                break;
            }
            if steps >= self.opts.min_refinement_steps && ratio <= RESIDUAL_RATIO_MAX {
                break;
            }
            self.reduced_solve(Which::Res);
            add_into(&mut self.sol, &self.corr);
            steps += 1;
            let old = ratio;
            ratio = self.full_residual(nrhs);
            if ratio > RESIDUAL_RATIO_MAX
                && steps > self.opts.min_refinement_steps
                && ratio > RESIDUAL_IMPROVEMENT_FACTOR * old
            {
                break;
            }
        }
        self.t_solve += t.elapsed().as_secs_f64();
        ratio
    }

    /// Search direction with inertia correction (Algorithm IC). The step is
    /// in `self.d`. Returns false if no acceptable factorization was found.
    pub fn compute_direction(&mut self) -> bool {
        self.compute_sigma();
        self.newton_rhs();
        self.pert.start(self.mu);
        let mut bad_refinement = 0;
        let mut first = !self.pert.predicted && self.pert.dc == 0.0;
        loop {
            self.kkt.fill(
                Some(&self.hess),
                &self.jac,
                &self.sigma,
                self.pert.dw,
                self.pert.dc,
            );
            let t = Instant::now();
            let outcome = self.kkt.factor();
            self.t_factor += t.elapsed().as_secs_f64();
            if first {
                first = false;
                self.pert.observe_first_trial(matches!(
                    outcome,
                    FactorOutcome::Singular | FactorOutcome::TooFewNegative
                ));
            }
            let ok = match outcome {
                FactorOutcome::Ok => {
                    let ratio = self.solve_with_refinement();
                    if (ratio.is_nan() || ratio > RESIDUAL_RATIO_SINGULAR) && bad_refinement < 6 {
                        bad_refinement += 1;
                        // As IPOPT: a more stable pivot sequence first, then
                        // treat the matrix as singular.
                        if self.kkt.increase_quality() {
                            continue;
                        }
                        self.pert.singular()
                    } else {
                        break;
                    }
                }
                FactorOutcome::Singular | FactorOutcome::TooFewNegative => self.pert.singular(),
                FactorOutcome::WrongInertia => self.pert.wrong_inertia(),
            };
            if !ok {
                return false;
            }
        }
        self.pert.finalize();
        if self.adaptive.pending {
            // Adaptive μ: the oracle uses the factorization just computed
            // (the matrix does not depend on μ), then the step is re-solved.
            self.adaptive.pending = false;
            self.choose_mu_by_oracle();
            self.newton_rhs();
            let _ = self.solve_with_refinement();
        }
        if !it_all_finite(&self.sol) {
            return false;
        }
        self.d.copy_from(&self.sol);
        self.info.reg = self.pert.dw;
        true
    }

    /// Unscaled objective and violation of the current iterate.
    pub fn refresh_report(&mut self, nlp: &mut dyn InnerNlp) {
        let (o, v) = nlp.report(&self.it.w[..self.lay.n], self.f, &self.rc);
        self.report_obj = o;
        self.report_inf_pr = v;
    }

    /// Evaluate f, ∇f, g, J at `self.it.w`. False on a non-finite value.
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

    /// Unscaled constraint violation of the problem this core solves (for
    /// the restoration core: of the restoration problem itself).
    pub fn own_violation(&self) -> f64 {
        if self.is_resto {
            self.last_error.2
        } else {
            self.report_inf_pr
        }
    }

    /// Is the current iterate acceptable (IPOPT's acceptable-level test)?
    pub fn current_is_acceptable(&self) -> bool {
        let (e0, dual, _primal, compl) = self.last_error;
        let o = &self.opts;
        e0 <= o.acceptable_tol
            && dual / self.obj_scale <= o.acceptable_dual_inf_tol
            && self.own_violation() <= o.acceptable_constr_viol_tol
            && compl / self.obj_scale <= o.acceptable_compl_inf_tol
    }

    /// The main loop. Assumes the iterate was initialized and evaluated.
    pub fn run(&mut self, nlp: &mut dyn InnerNlp, sh: &mut Shared) -> CoreExit {
        self.obj_scale = nlp.obj_scale();
        loop {
            self.update_residuals();
            self.last_error = self.opt_error(0.0);
            // Restoration: leave as soon as the original problem accepts the point.
            if self.is_resto && nlp.resto_exit_check(&self.it.w) {
                return CoreExit::RestoSuccess;
            }
            self.refresh_report(nlp);
            let rec = self.output_row(sh);
            if !self.is_resto
                && let Some(cb) = sh.callback.as_mut()
            {
                nlp.unscaled_view(
                    &self.it.w[..self.lay.n],
                    &self.it.y,
                    &mut sh.view_x,
                    &mut sh.view_lam,
                );
                let view = IterateView {
                    record: &rec,
                    x: &sh.view_x,
                    lambda: &sh.view_lam,
                };
                if !cb(&view) {
                    return CoreExit::Finished(Status::UserStop);
                }
            }
            let (e0, dual, _primal, compl) = self.last_error;
            let o = &self.opts;
            if e0 <= o.tol
                && dual / self.obj_scale <= o.dual_inf_tol
                && self.own_violation() <= o.constr_viol_tol
                && compl / self.obj_scale <= o.compl_inf_tol
            {
                return CoreExit::Finished(Status::Success);
            }
            if !self.is_resto && self.current_is_acceptable() {
                self.acceptable_it.copy_from(&self.it);
                self.have_acceptable = true;
            }
            if o.acceptable_iter > 0 && self.current_is_acceptable() {
                let change = if self.last_obj.is_finite() {
                    (self.report_obj - self.last_obj).abs() / self.report_obj.abs().max(1.0)
                } else {
                    0.0
                };
                if change <= o.acceptable_obj_change_tol {
                    self.acceptable_count += 1;
                } else {
                    self.acceptable_count = 0;
                }
                if self.acceptable_count >= o.acceptable_iter {
                    return CoreExit::Finished(Status::Acceptable);
                }
            } else {
                self.acceptable_count = 0;
            }
            self.last_obj = self.report_obj;
            if sh.iter >= o.max_iter {
                return CoreExit::Finished(Status::MaxIterations);
            }
            if sh.start.elapsed().as_secs_f64() > o.max_wall_time {
                return CoreExit::Finished(Status::MaxWallTime);
            }
            if norm_inf(&self.it.w[..self.lay.n]) > o.diverging_iterates_tol {
                return CoreExit::Finished(Status::Diverging);
            }
            // Barrier parameter.
            if let Err(st) = self.update_mu(sh) {
                let st = if st == Status::StepTooSmall && self.current_is_acceptable() {
                    Status::Acceptable
                } else {
                    st
                };
                return CoreExit::Finished(st);
            }
            // Hessian at the current point.
            let n = self.lay.n;
            if !nlp.eval_hess(&self.it.w[..n], 1.0, &self.it.y, &mut self.hess) {
                return CoreExit::Finished(Status::InvalidNumber);
            }
            // Search direction and line search.
            let mut need_resto = !self.compute_direction();
            self.trial_derivs_valid = false;
            if !need_resto {
                self.info.d_norm = norm_inf(&self.d.w);
                let accepted = if self.in_soft_resto {
                    // Soft restoration phase: primal-dual steps until the
                    // filter line search accepts again.
                    self.soft_resto_count += 1;
                    match self.try_soft_resto_step(nlp) {
                        Some(orig) if self.soft_resto_count <= MAX_SOFT_RESTO_ITERS => {
                            if orig {
                                self.in_soft_resto = false;
                                self.soft_resto_count = 0;
                            }
                            self.info.tag = if orig { 'S' } else { 's' };
                            true
                        }
                        _ => false,
                    }
                } else {
                    match self.line_search(nlp) {
                        LsOutcome::Accepted => true,
                        LsOutcome::Failed => {
                            // Start the soft restoration phase: the filter
                            // gets the current point, then try the full
                            // primal-dual step.
                            let theta = self.theta();
                            let phi = barrier_objective(&self.lay, self.f, &self.it.w, self.mu);
                            self.filter.add(theta, phi);
                            self.trial_derivs_valid = false;
                            match self.try_soft_resto_step(nlp) {
                                Some(orig) => {
                                    self.in_soft_resto = !orig;
                                    self.soft_resto_count = 0;
                                    self.info.tag = if orig { 'S' } else { 's' };
                                    true
                                }
                                None => {
                                    self.in_soft_resto = true;
                                    false
                                }
                            }
                        }
                    }
                };
                if accepted {
                    if let Err(st) = self.accept_trial(nlp) {
                        return CoreExit::Finished(st);
                    }
                } else {
                    need_resto = true;
                }
            } else {
                self.info.d_norm = 0.0;
                self.info.reg = self.pert.dw;
            }
            if need_resto {
                let filter_has_current = self.in_soft_resto;
                self.in_soft_resto = false;
                self.soft_resto_count = 0;
                if self.current_is_acceptable() {
                    return CoreExit::Finished(Status::Acceptable);
                }
                if self.is_resto {
                    return CoreExit::Finished(Status::RestorationFailed);
                }
                match crate::restoration::run_restoration(self, nlp, sh, !filter_has_current) {
                    Ok(()) => {}
                    Err(Status::RestorationFailed) if self.have_acceptable => {
                        // IPOPT: "Restoration phase failed, but acceptable
                        // point could be restored."
                        self.it.copy_from(&self.acceptable_it);
                        if self.evaluate_current(nlp) {
                            self.update_residuals();
                            self.last_error = self.opt_error(0.0);
                            self.refresh_report(nlp);
                            return CoreExit::Finished(Status::Acceptable);
                        }
                        return CoreExit::Finished(Status::RestorationFailed);
                    }
                    Err(st) => return CoreExit::Finished(st),
                }
            }
            sh.iter += 1;
        }
    }

    /// Move to the accepted trial point: primal step, y with α_pr, z with α_z
    /// and the κ_Σ safeguard; evaluate ∇f and J there.
    fn accept_trial(&mut self, nlp: &mut dyn InnerNlp) -> Result<(), Status> {
        let n = self.lay.n;
        if !self.trial_derivs_valid
            && (!nlp.eval_grad(&self.w_t[..n], &mut self.grad_t)
                || !nlp.eval_jac(&self.w_t[..n], &mut self.jac_t))
        {
            return Err(Status::InvalidNumber);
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
        self.info.alpha_pr = ap;
        self.info.alpha_du = ad;
        Ok(())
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

    /// Print / record one row of the table for the current iterate.
    fn output_row(&mut self, sh: &mut Shared) -> IterationRecord {
        let rec = IterationRecord {
            iter: sh.iter,
            objective: self.report_obj,
            inf_pr: self.report_inf_pr,
            inf_du: self.last_error.1,
            mu: self.mu,
            d_norm: self.info.d_norm,
            regularization: self.info.reg,
            alpha_du: self.info.alpha_du,
            alpha_pr: self.info.alpha_pr,
            ls_trials: self.info.ls,
            restoration: self.is_resto,
            tag: self.info.tag,
        };
        if sh.print {
            if sh.rows_printed.is_multiple_of(10) {
                println!("{}", crate::output::HEADER);
            }
            println!("{}", crate::output::format_row(&rec));
            sh.rows_printed += 1;
        }
        if sh.record {
            sh.history.push(rec.clone());
        }
        rec
    }
}

#[derive(Clone, Copy)]
enum Which {
    Rhs,
    Res,
}

fn it_norm_inf(v: &Iterate) -> f64 {
    norm_inf(&v.w)
        .max(norm_inf(&v.y))
        .max(norm_inf(&v.zl))
        .max(norm_inf(&v.zu))
}

fn it_all_finite(v: &Iterate) -> bool {
    v.w.iter()
        .chain(v.y.iter())
        .chain(v.zl.iter())
        .chain(v.zu.iter())
        .all(|a| a.is_finite())
}

fn add_into(a: &mut Iterate, b: &Iterate) {
    for (x, y) in a.w.iter_mut().zip(&b.w) {
        *x += y;
    }
    for (x, y) in a.y.iter_mut().zip(&b.y) {
        *x += y;
    }
    for (x, y) in a.zl.iter_mut().zip(&b.zl) {
        *x += y;
    }
    for (x, y) in a.zu.iter_mut().zip(&b.zu) {
        *x += y;
    }
}

/// Entry point behind [`crate::solve`] and [`crate::solve_with_callback`].
pub(crate) fn solve_impl<P: NlpProblem + ?Sized>(
    problem: &P,
    options: &Options,
    callback: Option<&mut dyn FnMut(&IterateView<'_>) -> bool>,
) -> Result<SolveResult, ProblemError> {
    let start = Instant::now();
    let mut pd = ProblemData::new(problem, options)?;
    let n_free = pd.free.len();
    let m = pd.m;
    // Warm-start multipliers (validated before anything runs).
    let mut warm: Option<(Vec<f64>, Vec<f64>, Vec<f64>)> = None;
    if options.warm_start_init_point {
        let mut lam = vec![0.0; m];
        let mut zl = vec![0.0; pd.n_full];
        let mut zu = vec![0.0; pd.n_full];
        if problem.initial_multipliers(&mut lam, &mut zl, &mut zu) {
            if let Some(j) = lam.iter().position(|v| !v.is_finite()) {
                return Err(ProblemError::InvalidWarmStart(format!(
                    "lambda[{j}] = {} is not finite",
                    lam[j]
                )));
            }
            for (name, v) in [("z_lower", &zl), ("z_upper", &zu)] {
                if let Some(i) = v.iter().position(|a| !a.is_finite() || *a < 0.0) {
                    return Err(ProblemError::InvalidWarmStart(format!(
                        "{name}[{i}] = {} must be finite and >= 0",
                        v[i]
                    )));
                }
            }
            warm = Some((lam, zl, zu));
        }
    }
    let mut sh = Shared {
        iter: 0,
        start,
        t_factor: 0.0,
        t_solve: 0.0,
        t_symbolic: 0.0,
        history: Vec::new(),
        rows_printed: 0,
        print: options.print_level > 0,
        record: options.record_history,
        callback,
        view_x: vec![0.0; pd.n_full],
        view_lam: vec![0.0; m],
    };
    let x0 = pd.initial_free_point();
    if sh.print {
        crate::output::print_banner(&pd, n_free);
    }
    if pd.n_eq > n_free {
        return Ok(trivial_result(
            &mut pd,
            &x0,
            Status::NotEnoughDegreesOfFreedom,
            &sh,
        ));
    }
    // Scaling at the user's point (as IPOPT), else at the projected point.
    let x_raw = pd.raw_free_point();
    if !pd.setup_scaling_and_relaxation(&x_raw, options)
        && !pd.setup_scaling_and_relaxation(&x0, options)
    {
        return Ok(trivial_result(&mut pd, &x0, Status::InvalidNumber, &sh));
    }
    if n_free == 0 {
        let (_, g) = pd.eval_unscaled(&x0);
        let viol = pd.violation_unscaled(&g);
        let st = if viol <= options.constr_viol_tol {
            Status::Success
        } else {
            Status::Infeasible
        };
        return Ok(trivial_result(&mut pd, &x0, st, &sh));
    }
    let t = Instant::now();
    let core = Core::new(&pd, options.clone(), false);
    sh.t_symbolic += t.elapsed().as_secs_f64();
    let mut core = match core {
        Ok(c) => c,
        Err(_) => {
            return Ok(trivial_result(
                &mut pd,
                &x0,
                Status::StepComputationFailed,
                &sh,
            ));
        }
    };
    // Scaled warm-start multipliers.
    let warm_scaled = warm.map(|(lam, zl, zu)| {
        let df = pd.obj_scale;
        let y: Vec<f64> = (0..m).map(|j| lam[j] * df / pd.con_scale[j]).collect();
        let zl: Vec<f64> = pd.free.iter().map(|&i| zl[i] * df).collect();
        let zu: Vec<f64> = pd.free.iter().map(|&i| zu[i] * df).collect();
        (y, zl, zu)
    });
    let status = match core.initialize(&mut pd, &x0, warm_scaled.as_ref(), &mut sh) {
        Err(st) => st,
        Ok(()) => match core.run(&mut pd, &mut sh) {
            CoreExit::Finished(st) => st,
            CoreExit::RestoSuccess => Status::RestorationFailed,
        },
    };
    if sh.print {
        crate::output::print_summary(&core, &pd, status, &sh);
    }
    Ok(build_result(&mut core, &mut pd, status, &sh))
}

fn timings<P: NlpProblem + ?Sized>(
    pd: &ProblemData<'_, P>,
    sh: &Shared,
    core_t: (f64, f64),
    factorizations: usize,
) -> Timings {
    Timings {
        total: sh.start.elapsed().as_secs_f64(),
        evaluation: pd.eval_secs,
        factorization: sh.t_factor + core_t.0,
        factorizations,
        solve: sh.t_solve + core_t.1,
        symbolic: sh.t_symbolic,
    }
}

fn trivial_result<P: NlpProblem + ?Sized>(
    pd: &mut ProblemData<'_, P>,
    x0: &[f64],
    status: Status,
    sh: &Shared,
) -> SolveResult {
    let m = pd.m;
    let nf = pd.free.len();
    let (x, lambda, z_lower, z_upper) =
        pd.unscale_solution(x0, &vec![0.0; m], &vec![0.0; nf], &vec![0.0; nf]);
    let (f, g) = pd.eval_unscaled(x0);
    let viol = pd.violation_unscaled(&g);
    SolveResult {
        status,
        x,
        objective: f,
        constraint_values: g,
        lambda,
        z_lower,
        z_upper,
        iterations: 0,
        primal_infeasibility: viol,
        dual_infeasibility: f64::NAN,
        complementarity: f64::NAN,
        nlp_error: f64::NAN,
        mu: 0.0,
        evaluations: pd.counts.clone(),
        timings: timings(pd, sh, (0.0, 0.0), 0),
        history: sh.history.clone(),
    }
}

fn build_result<P: NlpProblem + ?Sized>(
    core: &mut Core,
    pd: &mut ProblemData<'_, P>,
    status: Status,
    sh: &Shared,
) -> SolveResult {
    let n = core.lay.n;
    core.update_residuals();
    let (e0, dual, _primal, compl) = core.opt_error(0.0);
    let (x, lambda, z_lower, z_upper) = pd.unscale_solution(
        &core.it.w[..n],
        &core.it.y,
        &core.it.zl[..n],
        &core.it.zu[..n],
    );
    let (f, g) = pd.eval_unscaled(&core.it.w[..n]);
    let viol = InnerNlp::report(pd, &core.it.w[..n], core.f, &core.rc).1;
    SolveResult {
        status,
        x,
        objective: f,
        constraint_values: g,
        lambda,
        z_lower,
        z_upper,
        iterations: sh.iter,
        primal_infeasibility: viol,
        dual_infeasibility: dual / pd.obj_scale,
        complementarity: compl / pd.obj_scale,
        nlp_error: e0,
        mu: core.mu,
        evaluations: pd.counts.clone(),
        timings: timings(
            pd,
            sh,
            (core.t_factor, core.t_solve),
            core.kkt.n_factorizations,
        ),
        history: sh.history.clone(),
    }
}
