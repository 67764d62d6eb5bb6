//! The interior-point algorithm: Algorithm A of Wächter & Biegler (2006), as
//! IPOPT implements it (`IpoptAlgorithm`). An [`Algorithm`] holds the
//! iterate data and one object per role and runs them in order; the
//! restoration phase runs a second `Algorithm` on the restoration NLP.
//!
//! Per iteration (the loop in [`Algorithm::run`]):
//! 1. residuals and the optimality error; print the row; test convergence
//!    ([`ConvergenceCheck`]);
//! 2. barrier parameter update ([`MuUpdate`]: monotone or adaptive);
//! 3. search direction from the augmented system with inertia correction
//!    ([`SearchDirection`]);
//! 4. filter line search with second-order corrections and the soft
//!    restoration phase ([`FilterLineSearch`]), or the feasibility
//!    restoration phase ([`RestorationPhase`]) when it fails;
//! 5. accept the trial point, update the bound multipliers with α_z and the
//!    κ_Σ safeguard ([`IterateData::accept_trial`]).

use std::time::Instant;

use crate::convergence::{ConvergenceCheck, RunExit};
use crate::info::{IterateView, SolveInfo};
use crate::init::{IterateInitializer, WarmStart};
use crate::iterate_data::IterateData;
use crate::line_search::FilterLineSearch;
use crate::mu_update::MuUpdate;
use crate::output;
use crate::problem_data::{InnerNlp, ProblemData};
use crate::residuals::norm_inf;
use crate::restoration::{self, RestorationPhase};
use crate::search_direction::SearchDirection;
use crate::{NlpProblem, Options, ProblemError, SolveResult, Status, Timings};

/// The algorithm: options, the iterate data, and the strategy objects.
pub(crate) struct Algorithm {
    opts: Options,
    /// This algorithm solves the restoration NLP of another one.
    is_resto: bool,
    data: IterateData,
    dir: SearchDirection,
    line_search: FilterLineSearch,
    mu_update: MuUpdate,
    conv: ConvergenceCheck,
}

impl Algorithm {
    /// Storage, symbolic KKT analysis and strategies for `nlp`. `Err` if the
    /// symbolic analysis fails.
    pub fn new(nlp: &dyn InnerNlp, opts: Options, is_resto: bool) -> Result<Self, String> {
        let mu = if is_resto {
            opts.mu_init
        } else {
            MuUpdate::initial_mu(&opts)
        };
        let tau = opts.tau_min.max(1.0 - mu);
        let data = IterateData::new(nlp, mu, tau);
        let dir = SearchDirection::new(nlp, &data.lay, &opts)?;
        let line_search = FilterLineSearch::new(&data, &opts);
        let mu_update = MuUpdate::new(&data, &opts);
        let conv = ConvergenceCheck::new(&data, is_resto);
        Ok(Self {
            opts,
            is_resto,
            data,
            dir,
            line_search,
            mu_update,
            conv,
        })
    }

    /// Standard (or warm) starting point from x0 (free variables).
    pub fn initialize(
        &mut self,
        nlp: &mut dyn InnerNlp,
        x0: &[f64],
        warm: Option<&WarmStart>,
    ) -> Result<(), Status> {
        IterateInitializer { opts: &self.opts }.initialize(
            &mut self.data,
            &mut self.dir,
            nlp,
            x0,
            warm,
        )
    }

    /// The main loop. Assumes the iterate was initialized and evaluated.
    pub fn run(&mut self, nlp: &mut dyn InnerNlp, sh: &mut SolveInfo) -> RunExit {
        self.conv.obj_scale = nlp.obj_scale();
        loop {
            self.data.update_residuals();
            self.data.last_error = self.data.opt_error(0.0);
            // Restoration: leave as soon as the original problem accepts the point.
            if self.is_resto && nlp.resto_exit_check(&self.data.it.w) {
                return RunExit::RestoSuccess;
            }
            self.data.refresh_report(nlp);
            let rec = output::iteration_row(sh, &self.data, self.is_resto);
            if !self.is_resto
                && let Some(cb) = sh.callback.as_mut()
            {
                nlp.unscaled_view(
                    &self.data.it.w[..self.data.lay.n],
                    &self.data.it.y,
                    &mut sh.view_x,
                    &mut sh.view_lam,
                );
                let view = IterateView {
                    record: &rec,
                    x: &sh.view_x,
                    lambda: &sh.view_lam,
                };
                if !cb(&view) {
                    return RunExit::Finished(Status::UserStop);
                }
            }
            if let Some(st) = self.conv.check(&self.data, &self.opts, sh.iter, sh.start) {
                return RunExit::Finished(st);
            }
            if let Err(st) = self.mu_update.update_barrier_parameter(
                &mut self.data,
                &mut self.line_search,
                &self.opts,
            ) {
                let st = if st == Status::StepTooSmall
                    && self.conv.current_is_acceptable(&self.data, &self.opts)
                {
                    Status::Acceptable
                } else {
                    st
                };
                return RunExit::Finished(st);
            }
            // Hessian at the current point.
            let n = self.data.lay.n;
            if !nlp.eval_hess(
                &self.data.it.w[..n],
                1.0,
                &self.data.it.y,
                &mut self.data.hess,
            ) {
                return RunExit::Finished(Status::InvalidNumber);
            }
            let mut need_resto = !self.compute_search_direction();
            self.data.trial_derivs_valid = false;
            if !need_resto {
                self.data.step.d_norm = norm_inf(&self.data.d.w);
                let free_mu = self.mu_update.is_free_mode();
                if self.line_search.find_acceptable_trial_point(
                    &mut self.data,
                    &mut self.dir,
                    nlp,
                    free_mu,
                ) {
                    if !self.data.accept_trial(nlp) {
                        return RunExit::Finished(Status::InvalidNumber);
                    }
                } else {
                    need_resto = true;
                }
            } else {
                self.data.step.d_norm = 0.0;
                self.data.step.reg = self.dir.regularization();
            }
            if need_resto {
                let filter_has_current = self.line_search.leave_soft_restoration();
                if self.conv.current_is_acceptable(&self.data, &self.opts) {
                    return RunExit::Finished(Status::Acceptable);
                }
                if self.is_resto {
                    // The restoration phase cannot call itself: IPOPT's
                    // second-level restoration resets the elastic variables.
                    if !self.second_level_restoration(nlp, filter_has_current) {
                        return RunExit::Finished(Status::RestorationFailed);
                    }
                    sh.iter += 1;
                    continue;
                }
                match self.restoration_phase(nlp, sh, !filter_has_current) {
                    Ok(()) => {}
                    Err(Status::RestorationFailed) if self.conv.has_acceptable_point() => {
                        // IPOPT: "Restoration phase failed, but acceptable
                        // point could be restored."
                        self.conv.restore_acceptable_point(&mut self.data);
                        if self.data.evaluate_current(nlp) {
                            self.data.update_residuals();
                            self.data.last_error = self.data.opt_error(0.0);
                            self.data.refresh_report(nlp);
                            return RunExit::Finished(Status::Acceptable);
                        }
                        return RunExit::Finished(Status::RestorationFailed);
                    }
                    Err(st) => return RunExit::Finished(st),
                }
            }
            sh.iter += 1;
        }
    }

    /// IPOPT's `RestoRestorationPhase`, for the restoration algorithm whose
    /// line search failed: keep x and the slacks, reset the elastic variables
    /// p, n to their barrier minimisers for that x (the restoration
    /// problem's constraints then hold exactly), keep every multiplier. False
    /// when the point is already feasible for the restoration problem, or the
    /// NLP has no elastic variables.
    fn second_level_restoration(
        &mut self,
        nlp: &mut dyn InnerNlp,
        filter_has_current: bool,
    ) -> bool {
        let d = &mut self.data;
        if d.theta() <= 1e-2 * self.opts.tol {
            return false;
        }
        if !filter_has_current {
            self.line_search
                .filter
                .add(d.theta(), d.barrier_objective());
        }
        let n = d.lay.n;
        d.w_t.copy_from_slice(&d.it.w);
        if !nlp.reset_elastic(&mut d.w_t[..n], &d.res.rc, d.mu) || d.eval_trial(nlp).is_none() {
            return false;
        }
        d.alpha_pr = 0.0;
        d.alpha_du = 0.0;
        d.trial_derivs_valid = false;
        if !d.accept_trial(nlp) {
            return false;
        }
        d.step.tag = 'R';
        self.line_search.after_restoration();
        true
    }

    /// The search direction into `data.d`; with the adaptive μ update, μ is
    /// chosen with the factorization first and the step re-solved. Returns
    /// false if no acceptable factorization or no finite step was found.
    fn compute_search_direction(&mut self) -> bool {
        if !self.dir.factor_and_solve(&self.data) {
            return false;
        }
        if self.mu_update.choose_with_factorization(
            &mut self.data,
            &mut self.dir,
            &mut self.line_search,
            &self.opts,
        ) {
            self.dir.newton_rhs(&self.data);
            let _ = self.dir.solve_with_refinement(&self.data);
        }
        self.dir.store_direction(&mut self.data)
    }

    /// The feasibility restoration phase from the current iterate. On `Ok`
    /// the data hold a new iterate (evaluated) that is acceptable to the
    /// filter.
    fn restoration_phase(
        &mut self,
        nlp: &mut dyn InnerNlp,
        sh: &mut SolveInfo,
        augment_filter: bool,
    ) -> Result<(), Status> {
        let mut phase = RestorationPhase::begin(
            &self.data,
            &mut self.line_search,
            &self.opts,
            nlp,
            augment_filter,
        )?;
        sh.iter += 1;
        let t = Instant::now();
        let resto = Algorithm::new(&phase.nlp, phase.opts.clone(), true);
        sh.t_symbolic += t.elapsed().as_secs_f64();
        let Ok(mut resto) = resto else {
            return Err(Status::RestorationFailed);
        };
        phase.starting_point(&self.data, &mut resto.data);
        let exit = if resto.data.evaluate_current(&mut phase.nlp) {
            resto.data.step.tag = 'R';
            resto.run(&mut phase.nlp, sh)
        } else {
            RunExit::Finished(Status::RestorationFailed)
        };
        sh.t_factor += resto.dir.t_factor;
        sh.t_solve += resto.dir.t_solve;
        let outcome = phase.conclude(exit, &mut self.line_search, &self.opts);
        restoration::return_to_original(&resto.data, &mut self.data, &self.opts);
        if !self.data.evaluate_current(nlp) {
            return Err(outcome.err().unwrap_or(Status::RestorationFailed));
        }
        outcome?;
        self.data.step = resto.data.step;
        self.data.step.tag = 'r';
        self.line_search.after_restoration();
        // Iterations of the restoration phase were counted by its run; the
        // caller adds one for the step that returns to the original problem.
        sh.iter = sh.iter.saturating_sub(1);
        Ok(())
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
    let mut sh = SolveInfo {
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
        output::print_banner(&pd, n_free);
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
    let alg = Algorithm::new(&pd, options.clone(), false);
    sh.t_symbolic += t.elapsed().as_secs_f64();
    let mut alg = match alg {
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
    let status = match alg.initialize(&mut pd, &x0, warm_scaled.as_ref()) {
        Err(st) => st,
        Ok(()) => match alg.run(&mut pd, &mut sh) {
            RunExit::Finished(st) => st,
            RunExit::RestoSuccess => Status::RestorationFailed,
        },
    };
    if sh.print {
        output::print_summary(&alg.data, &alg.dir, &pd, status, &sh);
    }
    Ok(build_result(&mut alg, &mut pd, status, &sh))
}

/// The timings of the solve; `alg_t` is the main algorithm's
/// (factorization, solve) time.
fn timings<P: NlpProblem + ?Sized>(
    pd: &ProblemData<'_, P>,
    sh: &SolveInfo,
    alg_t: (f64, f64),
    factorizations: usize,
) -> Timings {
    Timings {
        total: sh.start.elapsed().as_secs_f64(),
        evaluation: pd.eval_secs,
        factorization: sh.t_factor + alg_t.0,
        factorizations,
        solve: sh.t_solve + alg_t.1,
        symbolic: sh.t_symbolic,
    }
}

/// The result of a solve that ended before the algorithm ran, at `x0`.
fn trivial_result<P: NlpProblem + ?Sized>(
    pd: &mut ProblemData<'_, P>,
    x0: &[f64],
    status: Status,
    sh: &SolveInfo,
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

/// The result at the algorithm's final iterate, unscaled.
fn build_result<P: NlpProblem + ?Sized>(
    alg: &mut Algorithm,
    pd: &mut ProblemData<'_, P>,
    status: Status,
    sh: &SolveInfo,
) -> SolveResult {
    let data = &mut alg.data;
    let n = data.lay.n;
    data.update_residuals();
    let (e0, dual, _primal, compl) = data.opt_error(0.0);
    let (x, lambda, z_lower, z_upper) = pd.unscale_solution(
        &data.it.w[..n],
        &data.it.y,
        &data.it.zl[..n],
        &data.it.zu[..n],
    );
    let (f, g) = pd.eval_unscaled(&data.it.w[..n]);
    let viol = InnerNlp::report(pd, &data.it.w[..n], data.f, &data.res.rc).1;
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
        mu: data.mu,
        evaluations: pd.counts.clone(),
        timings: timings(
            pd,
            sh,
            (alg.dir.t_factor, alg.dir.t_solve),
            alg.dir.kkt().n_factorizations,
        ),
        history: sh.history.clone(),
    }
}
