//! Starting point (IPOPT `DefaultIterateInitializer` / warm start): x pushed
//! into the bounds by `bound_push`/`bound_frac`, slacks s = d(x0) pushed by
//! `slack_bound_push`/`slack_bound_frac`, bound multipliers
//! `bound_mult_init_val`, least-squares constraint multipliers computed with
//! the same KKT symbolic structure (dropped if larger than
//! `constr_mult_init_max`). A warm start uses the user's multipliers.

use crate::iterate_data::IterateData;
use crate::problem_data::InnerNlp;
use crate::residuals::norm_inf;
use crate::search_direction::SearchDirection;
use crate::{Options, Status};

/// Project `v` into [lo + p_L, up − p_U] (IPOPT `push_variables`).
pub(crate) fn push_into(v: f64, lo: f64, up: f64, push: f64, frac: f64) -> f64 {
    let (hl, hu) = (lo.is_finite(), up.is_finite());
    let mut x = if v.is_finite() { v } else { 0.0 };
    if hl && hu {
        let pl = (push * lo.abs().max(1.0)).min(frac * (up - lo));
        let pu = (push * up.abs().max(1.0)).min(frac * (up - lo));
        if lo + pl > up - pu {
            return 0.5 * (lo + up);
        }
        x = x.max(lo + pl).min(up - pu);
    } else if hl {
        x = x.max(lo + push * lo.abs().max(1.0));
    } else if hu {
        x = x.min(up - push * up.abs().max(1.0));
    }
    x
}

/// Warm-start multipliers in the internal (scaled, free-variable) space:
/// (y, z_L, z_U) with z of length n.
pub(crate) type WarmStart = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The starting-point strategy (IPOPT's `IterateInitializer`).
pub(crate) struct IterateInitializer<'o> {
    pub opts: &'o Options,
}

impl IterateInitializer<'_> {
    /// Standard (or warm) initialization from x0 (free variables): the
    /// iterate in `data` is set and evaluated.
    pub fn initialize(
        &self,
        data: &mut IterateData,
        dir: &mut SearchDirection,
        nlp: &mut dyn InnerNlp,
        x0: &[f64],
        warm: Option<&WarmStart>,
    ) -> Result<(), Status> {
        let o = self.opts;
        let (push, frac, spush, sfrac) = if warm.is_some() {
            (
                o.warm_start_bound_push,
                o.warm_start_bound_frac,
                o.warm_start_slack_bound_push,
                o.warm_start_slack_bound_frac,
            )
        } else {
            (
                o.bound_push,
                o.bound_frac,
                o.slack_bound_push,
                o.slack_bound_frac,
            )
        };
        let lay = &data.lay;
        let n = lay.n;
        for i in 0..n {
            data.it.w[i] = push_into(x0[i], lay.lo[i], lay.up[i], push, frac);
        }
        if !nlp.eval_g(&data.it.w[..n], &mut data.g) {
            return Err(Status::InvalidNumber);
        }
        for (k, &j) in lay.ineq.iter().enumerate() {
            let i = n + k;
            data.it.w[i] = push_into(data.g[j], lay.lo[i], lay.up[i], spush, sfrac);
        }
        if !data.evaluate_current(nlp) {
            return Err(Status::InvalidNumber);
        }
        let lay = &data.lay;
        let zinit = o.bound_mult_init_val;
        for i in 0..lay.nw {
            data.it.zl[i] = if lay.has_lo[i] { zinit } else { 0.0 };
            data.it.zu[i] = if lay.has_up[i] { zinit } else { 0.0 };
        }
        match warm {
            Some((y, zl, zu)) => {
                let mb = o.warm_start_mult_bound_push;
                data.it.y.copy_from_slice(y);
                for i in 0..n {
                    data.it.zl[i] = if lay.has_lo[i] { zl[i].max(mb) } else { 0.0 };
                    data.it.zu[i] = if lay.has_up[i] { zu[i].max(mb) } else { 0.0 };
                }
                // Slack multipliers from y: v_U − v_L = y_d.
                for (k, &j) in lay.ineq.iter().enumerate() {
                    let i = n + k;
                    let yj = y[j];
                    data.it.zl[i] = if lay.has_lo[i] { (-yj).max(mb) } else { 0.0 };
                    data.it.zu[i] = if lay.has_up[i] { yj.max(mb) } else { 0.0 };
                }
            }
            None => self.least_squares_multipliers(data, dir),
        }
        Ok(())
    }

    /// y = argmin ‖∇f + Aᵀy − z_L + z_U‖₂
    /// ([`SearchDirection::least_squares_multipliers`]); y = 0 if that
    /// fails or ‖y‖∞ > constr_mult_init_max.
    fn least_squares_multipliers(&self, data: &mut IterateData, dir: &mut SearchDirection) {
        data.it.y.iter_mut().for_each(|v| *v = 0.0);
        let max = self.opts.constr_mult_init_max;
        if data.lay.m == 0 || max <= 0.0 {
            return;
        }
        if let Some(y) = dir.least_squares_multipliers(data)
            && y.iter().all(|v| v.is_finite())
            && norm_inf(y) <= max
        {
            data.it.y.copy_from_slice(y);
        }
    }
}
