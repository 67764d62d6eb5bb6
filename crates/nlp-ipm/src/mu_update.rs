//! Barrier-parameter updates (IPOPT's `MuUpdate` strategies): monotone
//! Fiacco–McCormick (IPOPT default, `MonotoneMuUpdate`) and the adaptive
//! update of Nocedal, Wächter & Waltz (2009) (`AdaptiveMuUpdate` with the
//! quality-function or probing oracle and the KKT-error globalization that
//! falls back to monotone mode). Every change of μ resets the line search,
//! as IPOPT's updates do.

use crate::iterate::Iterate;
use crate::iterate_data::IterateData;
use crate::line_search::{
    Filter, FilterLineSearch, fraction_to_boundary_dual, fraction_to_boundary_primal,
};
use crate::residuals::{average_complementarity, damping};
use crate::search_direction::SearchDirection;
use crate::{MuOracle, MuStrategy, Options, Status};

/// IPOPT `filter_margin_fact`, `filter_max_margin`,
/// `adaptive_mu_monotone_init_factor`, `mu_max_fact`, `sigma_min`,
/// `sigma_max`, `quality_function_max_section_steps`,
/// `quality_function_section_sigma_tol`.
const FILTER_MARGIN_FACT: f64 = 1e-5;
const FILTER_MAX_MARGIN: f64 = 1.0;
const MONOTONE_INIT_FACTOR: f64 = 0.8;
const MU_MAX_FACT: f64 = 1e3;
const SIGMA_MIN: f64 = 1e-6;
const SIGMA_MAX: f64 = 1e2;
const MAX_SECTION_STEPS: usize = 8;
const SECTION_SIGMA_TOL: f64 = 1e-2;

/// The barrier-parameter strategy chosen by [`Options::mu_strategy`].
pub(crate) enum MuUpdate {
    Monotone(MonotoneMuUpdate),
    Adaptive(Box<AdaptiveMuUpdate>),
}

impl MuUpdate {
    /// The strategy of `opts` with workspace for the problem of `data`.
    pub fn new(data: &IterateData, opts: &Options) -> Self {
        match opts.mu_strategy {
            MuStrategy::Monotone => Self::Monotone(MonotoneMuUpdate),
            MuStrategy::Adaptive => Self::Adaptive(Box::new(AdaptiveMuUpdate::new(data))),
        }
    }

    /// Initial barrier parameter: IPOPT's adaptive update starts in free
    /// mode and shows μ = 1 at iteration 0; the monotone update starts at
    /// `mu_init`.
    pub fn initial_mu(opts: &Options) -> f64 {
        match opts.mu_strategy {
            MuStrategy::Adaptive => 1.0,
            MuStrategy::Monotone => opts.mu_init,
        }
    }

    /// Update μ (and τ) for the next step. `Err` ends the solve.
    pub fn update_barrier_parameter(
        &mut self,
        data: &mut IterateData,
        ls: &mut FilterLineSearch,
        opts: &Options,
    ) -> Result<(), Status> {
        match self {
            Self::Monotone(m) => m.update(data, ls, opts),
            Self::Adaptive(a) => a.update(data, ls, opts),
        }
    }

    /// After the KKT matrix is factored: let the adaptive oracle choose μ
    /// with that factorization (the matrix does not depend on μ). Returns
    /// true if μ was chosen and the Newton step must be re-solved.
    pub fn choose_with_factorization(
        &mut self,
        data: &mut IterateData,
        dir: &mut SearchDirection,
        ls: &mut FilterLineSearch,
        opts: &Options,
    ) -> bool {
        match self {
            Self::Adaptive(a) if a.pending => {
                a.pending = false;
                a.choose_mu_by_oracle(data, dir, ls, opts);
                true
            }
            _ => false,
        }
    }

    /// The adaptive update is in free mode (μ chosen by the oracle each
    /// iteration, not fixed by the monotone rule).
    pub fn is_free_mode(&self) -> bool {
        matches!(self, Self::Adaptive(a) if !a.monotone_mode)
    }
}

/// Smallest μ of the monotone strategy: min(tol, compl_inf_tol)/(κ_ε+1).
fn mu_floor(opts: &Options) -> f64 {
    opts.tol.min(opts.compl_inf_tol) / (opts.barrier_tol_factor + 1.0)
}

/// μ floor of the adaptive strategy: min(mu_min, ½ min(tol, compl_inf_tol)).
fn adaptive_mu_min(opts: &Options) -> f64 {
    opts.mu_min.min(0.5 * opts.tol.min(opts.compl_inf_tol))
}

/// Set μ, τ = max(τ_min, 1 − μ), and reset the line search.
fn set_mu(data: &mut IterateData, ls: &mut FilterLineSearch, opts: &Options, mu: f64) {
    data.mu = mu;
    data.tau = opts.tau_min.max(1.0 - mu);
    ls.reset();
}

/// The monotone Fiacco–McCormick update (stateless).
pub(crate) struct MonotoneMuUpdate;

impl MonotoneMuUpdate {
    /// Decrease μ while the barrier problem is solved to κ_ε μ
    /// (`mu_allow_fast_monotone_decrease`), or once after a tiny step.
    fn update(
        &mut self,
        data: &mut IterateData,
        ls: &mut FilterLineSearch,
        opts: &Options,
    ) -> Result<(), Status> {
        let kappa_eps = opts.barrier_tol_factor;
        let floor = mu_floor(opts);
        loop {
            let e_mu = data.opt_error(data.mu).0;
            if e_mu <= kappa_eps * data.mu || data.tiny_step_flag {
                let new_mu = floor.max(
                    (opts.mu_linear_decrease_factor * data.mu)
                        .min(data.mu.powf(opts.mu_superlinear_decrease_power)),
                );
                if new_mu >= data.mu {
                    if data.tiny_step_flag {
                        return Err(Status::StepTooSmall);
                    }
                    break;
                }
                set_mu(data, ls, opts, new_mu);
                data.tiny_step_flag = false;
            } else {
                break;
            }
        }
        Ok(())
    }
}

/// The adaptive update with its globalization state and oracle workspace.
pub(crate) struct AdaptiveMuUpdate {
    /// True while the globalization is in fixed-μ (monotone) mode.
    monotone_mode: bool,
    /// The `obj-constr-filter` globalization's filter of accepted (f, θ).
    progress_filter: Filter,
    /// Upper bound on μ: min(mu_max, mu_max_fact · initial average complementarity).
    mu_max: f64,
    initialized: bool,
    /// The oracle must choose μ once the KKT matrix is factored.
    pending: bool,
    /// Affine-scaling and centering directions and their combination.
    d_aff: Iterate,
    d_cen: Iterate,
    d_comb: Iterate,
}

impl AdaptiveMuUpdate {
    /// Free mode, empty progress filter, workspace for `data`'s problem.
    fn new(data: &IterateData) -> Self {
        let (nw, m) = (data.lay.nw, data.lay.m);
        Self {
            monotone_mode: false,
            progress_filter: Filter::default(),
            mu_max: 0.0,
            initialized: false,
            pending: false,
            d_aff: Iterate::zeros(nw, m),
            d_cen: Iterate::zeros(nw, m),
            d_comb: Iterate::zeros(nw, m),
        }
    }

    /// `obj-constr-filter` progress test: the current (f, θ) plus a margin
    /// must be acceptable to the filter of accepted free-mode points.
    fn sufficient_progress(&self, data: &IterateData) -> bool {
        let e0 = data.last_error.0;
        let margin = FILTER_MARGIN_FACT * FILTER_MAX_MARGIN.min(e0);
        let (f, th) = (data.f + margin, data.theta() + margin);
        self.progress_filter
            .entries
            .iter()
            .all(|&(fe, te)| f <= fe || th <= te)
    }

    /// Add the current (f, θ) to the progress filter.
    fn remember_accepted(&mut self, data: &IterateData) {
        let (f, th) = (data.f, data.theta());
        let flt = &mut self.progress_filter;
        flt.entries.retain(|&(fe, te)| !(f <= fe && th <= te));
        flt.entries.push((f, th));
    }

    /// Adaptive update (IPOPT `AdaptiveMuUpdate`, globalization
    /// `obj-constr-filter`). In free mode the oracle chooses μ once the KKT
    /// matrix is factored ([`MuUpdate::choose_with_factorization`]); without
    /// sufficient progress the update switches to fixed mode with μ =
    /// 0.8·(average complementarity) and Fiacco–McCormick decreases, and
    /// back to free mode when the progress test passes again.
    fn update(
        &mut self,
        data: &mut IterateData,
        ls: &mut FilterLineSearch,
        opts: &Options,
    ) -> Result<(), Status> {
        let avg = average_complementarity(&data.lay, &data.it);
        let mu_min = adaptive_mu_min(opts);
        if !self.initialized {
            self.initialized = true;
            self.mu_max = if avg > 0.0 {
                opts.mu_max.min(MU_MAX_FACT * avg)
            } else {
                opts.mu_max
            };
        }
        if data.lay.n_lo + data.lay.n_up == 0 {
            // No bounds: μ plays no role.
            data.mu = mu_min;
            data.tau = opts.tau_min;
            return Ok(());
        }
        let tiny = data.tiny_step_flag;
        data.tiny_step_flag = false;
        if self.monotone_mode {
            if self.sufficient_progress(data) && !tiny {
                self.monotone_mode = false;
                self.remember_accepted(data);
            } else {
                let e_mu = data.opt_error(data.mu).0;
                if e_mu <= opts.barrier_tol_factor * data.mu || tiny {
                    let new_mu = (opts.mu_linear_decrease_factor * data.mu)
                        .min(data.mu.powf(opts.mu_superlinear_decrease_power))
                        .max(mu_floor(opts));
                    if tiny && new_mu == data.mu {
                        return Err(Status::StepTooSmall);
                    }
                    set_mu(data, ls, opts, new_mu);
                }
                return Ok(());
            }
        } else if self.sufficient_progress(data) && !tiny {
            self.remember_accepted(data);
        } else {
            self.monotone_mode = true;
            let mu = (MONOTONE_INIT_FACTOR * avg).max(mu_min).min(self.mu_max);
            if tiny && mu == data.mu {
                return Err(Status::StepTooSmall);
            }
            set_mu(data, ls, opts, mu);
            return Ok(());
        }
        // Free mode: τ from the optimality error, μ from the oracle later.
        data.tau = opts.tau_min.max(1.0 - data.last_error.0);
        self.pending = true;
        Ok(())
    }

    /// Affine-scaling (σ = 0) and centering directions with the current
    /// factorization, into `d_aff` and `d_cen`.
    fn affine_and_centering(&mut self, data: &IterateData, dir: &mut SearchDirection, avg: f64) {
        let (lay, it) = (&data.lay, &data.it);
        let rhs = &mut dir.rhs;
        for i in 0..lay.nw {
            rhs.w[i] = -data.res.grad_lag[i];
            rhs.zl[i] = if lay.has_lo[i] {
                -(it.w[i] - lay.lo[i]) * it.zl[i]
            } else {
                0.0
            };
            rhs.zu[i] = if lay.has_up[i] {
                -(lay.up[i] - it.w[i]) * it.zu[i]
            } else {
                0.0
            };
        }
        for j in 0..lay.m {
            rhs.y[j] = -data.res.rc[j];
        }
        let _ = dir.solve_with_refinement(data);
        self.d_aff.copy_from(&dir.sol);
        let rhs = &mut dir.rhs;
        for i in 0..lay.nw {
            rhs.w[i] = -damping(lay, i, avg);
            rhs.zl[i] = if lay.has_lo[i] { avg } else { 0.0 };
            rhs.zu[i] = if lay.has_up[i] { avg } else { 0.0 };
        }
        for j in 0..lay.m {
            rhs.y[j] = 0.0;
        }
        let _ = dir.solve_with_refinement(data);
        self.d_cen.copy_from(&dir.sol);
    }

    /// Step d_aff + σ d_cen into `d_comb`.
    fn combine(&mut self, sigma: f64) {
        fn comb(out: &mut [f64], a: &[f64], b: &[f64], s: f64) {
            for i in 0..out.len() {
                out[i] = a[i] + s * b[i];
            }
        }
        let (a, c, o) = (&self.d_aff, &self.d_cen, &mut self.d_comb);
        comb(&mut o.w, &a.w, &c.w, sigma);
        comb(&mut o.y, &a.y, &c.y, sigma);
        comb(&mut o.zl, &a.zl, &c.zl, sigma);
        comb(&mut o.zu, &a.zu, &c.zu, sigma);
    }

    /// Complementarity sum of squares and mean after steps (α_p, α_d) along `d`.
    fn trial_compl(data: &IterateData, d: &Iterate, ap: f64, ad: f64) -> (f64, f64) {
        let (lay, it) = (&data.lay, &data.it);
        let (mut sq, mut sum) = (0.0, 0.0);
        for i in 0..lay.nw {
            let w = it.w[i] + ap * d.w[i];
            if lay.has_lo[i] {
                let c = (w - lay.lo[i]) * (it.zl[i] + ad * d.zl[i]);
                sq += c * c;
                sum += c;
            }
            if lay.has_up[i] {
                let c = (lay.up[i] - w) * (it.zu[i] + ad * d.zu[i]);
                sq += c * c;
                sum += c;
            }
        }
        (sq, sum)
    }

    /// IPOPT's quality function (2-norm squared, linear model of the dual and
    /// primal infeasibility, exact complementarity) at σ.
    fn quality(&mut self, data: &IterateData, sigma: f64, dual_sq: f64, primal_sq: f64) -> f64 {
        self.combine(sigma);
        let tau = data.tau;
        let (lay, it) = (&data.lay, &data.it);
        let ap = fraction_to_boundary_primal(lay, &it.w, &self.d_comb.w, tau);
        let ad =
            fraction_to_boundary_dual(lay, &it.zl, &it.zu, &self.d_comb.zl, &self.d_comb.zu, tau);
        let nb = (lay.n_lo + lay.n_up).max(1) as f64;
        let nd = lay.nw.max(1) as f64;
        let np = lay.m.max(1) as f64;
        let (csq, _) = Self::trial_compl(data, &self.d_comb, ap, ad);
        (1.0 - ad).powi(2) * dual_sq / nd + (1.0 - ap).powi(2) * primal_sq / np + csq / nb
    }

    /// Choose μ with the oracle (quality function or Mehrotra probing), using
    /// the current factorization. Called once the KKT matrix is factored.
    fn choose_mu_by_oracle(
        &mut self,
        data: &mut IterateData,
        dir: &mut SearchDirection,
        ls: &mut FilterLineSearch,
        opts: &Options,
    ) {
        let avg = average_complementarity(&data.lay, &data.it);
        if avg <= 0.0 {
            return;
        }
        self.affine_and_centering(data, dir, avg);
        let mu_min = adaptive_mu_min(opts);
        let mu_max = self.mu_max.max(mu_min);
        let sigma = match opts.mu_oracle {
            MuOracle::Probing => {
                let (lay, it) = (&data.lay, &data.it);
                let ap = fraction_to_boundary_primal(lay, &it.w, &self.d_aff.w, 1.0);
                let ad = fraction_to_boundary_dual(
                    lay,
                    &it.zl,
                    &it.zu,
                    &self.d_aff.zl,
                    &self.d_aff.zu,
                    1.0,
                );
                let (_, sum) = Self::trial_compl(data, &self.d_aff, ap, ad);
                let nb = (lay.n_lo + lay.n_up) as f64;
                let mu_aff = sum / nb;
                (mu_aff / avg).max(0.0).powi(3).min(SIGMA_MAX)
            }
            MuOracle::QualityFunction => {
                let dual_sq: f64 = data.res.grad_lag.iter().map(|v| v * v).sum();
                let primal_sq: f64 = data.res.rc.iter().map(|v| v * v).sum();
                let q1 = self.quality(data, 1.0, dual_sq, primal_sq);
                let s1m = 1.0 - SECTION_SIGMA_TOL.max(1e-4);
                let q1m = self.quality(data, s1m, dual_sq, primal_sq);
                if q1m > q1 {
                    // The quality function decreases for σ > 1.
                    let up = SIGMA_MAX.min(mu_max / avg);
                    if 1.0 >= up {
                        up
                    } else {
                        self.golden_section(data, up, -100.0, 1.0, q1, dual_sq, primal_sq)
                    }
                } else {
                    let lo = SIGMA_MIN.max(mu_min / avg);
                    let up = lo.max(s1m).min(mu_max / avg);
                    if lo >= up {
                        lo
                    } else {
                        self.golden_section(data, up, q1m, lo, -100.0, dual_sq, primal_sq)
                    }
                }
            }
        };
        let mu = (sigma * avg).max(mu_min).min(mu_max);
        // μ changes every free-mode iteration; the line search is reset (τ
        // was set from the optimality error).
        data.mu = mu;
        ls.reset();
    }

    /// IPOPT's `PerformGoldenSection` on [lo, up] (a negative q marks a
    /// value not computed yet).
    #[allow(clippy::too_many_arguments)]
    fn golden_section(
        &mut self,
        data: &IterateData,
        up_in: f64,
        mut q_up: f64,
        lo_in: f64,
        mut q_lo: f64,
        dual_sq: f64,
        primal_sq: f64,
    ) -> f64 {
        let (mut lo, mut up) = (lo_in, up_in);
        let g = (3.0 - 5f64.sqrt()) / 2.0;
        let mut m1 = lo + g * (up - lo);
        let mut m2 = lo + (1.0 - g) * (up - lo);
        let mut q1 = self.quality(data, m1, dual_sq, primal_sq);
        let mut q2 = self.quality(data, m2, dual_sq, primal_sq);
        let mut n = 0;
        while (up - lo) >= SECTION_SIGMA_TOL * up && n < MAX_SECTION_STEPS {
            n += 1;
            if q1 > q2 {
                lo = m1;
                q_lo = q1;
                m1 = m2;
                q1 = q2;
                m2 = lo + (1.0 - g) * (up - lo);
                q2 = self.quality(data, m2, dual_sq, primal_sq);
            } else {
                up = m2;
                q_up = q2;
                m2 = m1;
                q2 = q1;
                m1 = lo + g * (up - lo);
                q1 = self.quality(data, m1, dual_sq, primal_sq);
            }
        }
        let (mut sigma, mut q) = if q1 < q2 { (m1, q1) } else { (m2, q2) };
        if up == up_in {
            let qt = if q_up < 0.0 {
                self.quality(data, up, dual_sq, primal_sq)
            } else {
                q_up
            };
            if qt < q {
                sigma = up;
                q = qt;
            }
        } else if lo == lo_in {
            let qt = if q_lo < 0.0 {
                self.quality(data, lo, dual_sq, primal_sq)
            } else {
                q_lo
            };
            if qt < q {
                sigma = lo;
            }
        }
        let _ = q;
        sigma
    }
}
