//! Inertia correction of the augmented system (Wächter & Biegler 2006,
//! Algorithm IC; IPOPT's `PDPerturbationHandler`): the regularizations δ_w
//! of the primal block and δ_c of the constraint block, chosen so that the
//! factored matrix has the inertia (n_w, m, 0).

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
    /// No perturbation yet; `always_cd` is `perturb_always_cd`, `predict`
    /// is `predict_singular_first_trial`.
    pub fn new(always_cd: bool, predict: bool) -> Self {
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
            predict,
            predicted: false,
        }
    }
    /// δ_c = δ̄_c μ^κ_c.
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
    pub fn start(&mut self, mu: f64) {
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
    pub fn observe_first_trial(&mut self, singular: bool) {
        if singular {
            self.sing_streak += 1;
        } else {
            self.sing_streak = 0;
        }
    }
    /// Singular matrix (zero pivot, too few negative eigenvalues, or bad
    /// refinement): IC-2, then the δ_w increase.
    pub fn singular(&mut self) -> bool {
        if self.dc == 0.0 {
            self.dc = self.delta_cd();
            true
        } else {
            self.wrong_inertia()
        }
    }
    /// Too many negative eigenvalues: IC-3/IC-5/IC-6.
    pub fn wrong_inertia(&mut self) -> bool {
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
    pub fn finalize(&mut self) {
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
