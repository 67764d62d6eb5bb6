//! Termination tests (IPOPT's `OptimalityErrorConvergenceCheck`): the
//! optimality tolerances, the acceptable-level test with its counter, the
//! last acceptable point (IPOPT `StoreAcceptablePoint`), and the limits on
//! iterations, wall time and iterate size.

use std::time::Instant;

use crate::iterate::Iterate;
use crate::iterate_data::IterateData;
use crate::residuals::norm_inf;
use crate::{Options, Status};

/// How a run of the algorithm ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum RunExit {
    Finished(Status),
    /// Restoration phase only: the original problem's trial point is acceptable.
    RestoSuccess,
}

/// The convergence check with its state.
pub(crate) struct ConvergenceCheck {
    /// Checking the restoration NLP: the violation is that of the
    /// restoration problem, and no acceptable point is stored.
    is_resto: bool,
    /// Objective scaling factor of the NLP (the dual tolerances are unscaled).
    pub obj_scale: f64,
    acceptable_count: usize,
    last_obj: f64,
    /// Last iterate that passed the acceptable-level test, restored if the
    /// restoration phase fails.
    acceptable_it: Iterate,
    have_acceptable: bool,
}

impl ConvergenceCheck {
    /// A fresh check for the problem of `data`.
    pub fn new(data: &IterateData, is_resto: bool) -> Self {
        Self {
            is_resto,
            obj_scale: 1.0,
            acceptable_count: 0,
            last_obj: f64::NAN,
            acceptable_it: Iterate::zeros(data.lay.nw, data.lay.m),
            have_acceptable: false,
        }
    }

    /// Unscaled constraint violation of the problem being solved (for the
    /// restoration NLP: of the restoration problem itself).
    fn own_violation(&self, data: &IterateData) -> f64 {
        if self.is_resto {
            data.last_error.2
        } else {
            data.report_inf_pr
        }
    }

    /// Is the current iterate acceptable (IPOPT's acceptable-level test)?
    pub fn current_is_acceptable(&self, data: &IterateData, opts: &Options) -> bool {
        let (e0, dual, _primal, compl) = data.last_error;
        let o = opts;
        e0 <= o.acceptable_tol
            && dual / self.obj_scale <= o.acceptable_dual_inf_tol
            && self.own_violation(data) <= o.acceptable_constr_viol_tol
            && compl / self.obj_scale <= o.acceptable_compl_inf_tol
    }

    /// Test the current iterate (its `last_error` and report values up to
    /// date) at iteration `iter`: `Some(status)` ends the run.
    pub fn check(
        &mut self,
        data: &IterateData,
        opts: &Options,
        iter: usize,
        start: Instant,
    ) -> Option<Status> {
        let (e0, dual, _primal, compl) = data.last_error;
        let o = opts;
        if e0 <= o.tol
            && dual / self.obj_scale <= o.dual_inf_tol
            && self.own_violation(data) <= o.constr_viol_tol
            && compl / self.obj_scale <= o.compl_inf_tol
        {
            return Some(Status::Success);
        }
        if !self.is_resto && self.current_is_acceptable(data, opts) {
            self.acceptable_it.copy_from(&data.it);
            self.have_acceptable = true;
        }
        if o.acceptable_iter > 0 && self.current_is_acceptable(data, opts) {
            let change = if self.last_obj.is_finite() {
                (data.report_obj - self.last_obj).abs() / data.report_obj.abs().max(1.0)
            } else {
                0.0
            };
            if change <= o.acceptable_obj_change_tol {
                self.acceptable_count += 1;
            } else {
                self.acceptable_count = 0;
            }
            if self.acceptable_count >= o.acceptable_iter {
                return Some(Status::Acceptable);
            }
        } else {
            self.acceptable_count = 0;
        }
        self.last_obj = data.report_obj;
        if iter >= o.max_iter {
            return Some(Status::MaxIterations);
        }
        if start.elapsed().as_secs_f64() > o.max_wall_time {
            return Some(Status::MaxWallTime);
        }
        if norm_inf(&data.it.w[..data.lay.n]) > o.diverging_iterates_tol {
            return Some(Status::Diverging);
        }
        None
    }

    /// An acceptable iterate has been stored.
    pub fn has_acceptable_point(&self) -> bool {
        self.have_acceptable
    }

    /// Put the last acceptable iterate back into `data.it`.
    pub fn restore_acceptable_point(&self, data: &mut IterateData) {
        data.it.copy_from(&self.acceptable_it);
    }
}
