//! Preprocessing of the user's [`NlpProblem`]: validation (ill-formed input is
//! a [`ProblemError`] naming the entry), infinite bounds (|b| >= 1e19), fixed
//! variables taken out as parameters (IPOPT `fixed_variable_treatment =
//! make_parameter`), bound relaxation (`bound_relax_factor`), gradient-based
//! NLP scaling, and the internal problem interface [`InnerNlp`] that the
//! interior-point core iterates on (the restoration phase provides a second
//! implementation of it).

use std::time::Instant;

use crate::{EvaluationCounts, NlpProblem, Options, ProblemError};

/// Bounds with |b| >= this are infinite (IPOPT `nlp_lower_bound_inf`).
pub(crate) const INF_BOUND: f64 = 1e19;

/// The internal, preprocessed NLP seen by the interior-point core:
/// `min f(x) s.t. g_L <= g(x) <= g_U, x_L <= x <= x_U` with infinite bounds
/// stored as ±∞. Constraints with `g_L == g_U` are equalities. Evaluation
/// methods return `false`/`None` when a value is not finite.
pub(crate) trait InnerNlp {
    fn n(&self) -> usize;
    fn m(&self) -> usize;
    fn x_lower(&self) -> &[f64];
    fn x_upper(&self) -> &[f64];
    fn g_lower(&self) -> &[f64];
    fn g_upper(&self) -> &[f64];
    fn jac_structure(&self) -> &[(usize, usize)];
    fn hess_structure(&self) -> &[(usize, usize)];
    fn eval_f(&mut self, x: &[f64]) -> Option<f64>;
    fn eval_grad(&mut self, x: &[f64], grad: &mut [f64]) -> bool;
    fn eval_g(&mut self, x: &[f64], g: &mut [f64]) -> bool;
    fn eval_jac(&mut self, x: &[f64], vals: &mut [f64]) -> bool;
    fn eval_hess(&mut self, x: &[f64], sigma: f64, lambda: &[f64], vals: &mut [f64]) -> bool;
    /// Unscaled objective and unscaled constraint violation (max norm) for
    /// the iteration table, given the internal x, f and primal residual
    /// r_c = (c(x), d(x) − s) (IPOPT's `inf_pr`: relative to the relaxed bounds).
    fn report(&mut self, x: &[f64], f: f64, rc: &[f64]) -> (f64, f64);
    /// Objective scaling factor (internal f = factor · user f).
    fn obj_scale(&self) -> f64 {
        1.0
    }
    /// Restoration NLP only: true when the original problem accepts the
    /// point `w` (internal primal vector of the restoration core).
    fn resto_exit_check(&mut self, _w: &[f64]) -> bool {
        false
    }
    /// Restoration NLP only: IPOPT's second-level restoration
    /// (`RestoRestorationPhase`). Given the restoration core's primal vector
    /// `x` (its variables, without slacks), its primal residual `rc` and its
    /// μ, reset the elastic variables p, n to the minimisers of the barrier
    /// problem for the fixed original x and slacks. False when the NLP has no
    /// elastic variables.
    fn reset_elastic(&self, _x: &mut [f64], _rc: &[f64], _mu: f64) -> bool {
        false
    }
    /// Unscaled full x and λ for the user callback.
    fn unscaled_view(&mut self, _x: &[f64], _y: &[f64], _x_out: &mut [f64], _lam_out: &mut [f64]) {}
}

fn finite_or_inf(b: f64, lower: bool) -> f64 {
    if lower {
        if b <= -INF_BOUND {
            f64::NEG_INFINITY
        } else {
            b
        }
    } else if b >= INF_BOUND {
        f64::INFINITY
    } else {
        b
    }
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|a| a.is_finite())
}

/// The user's problem after validation, fixed-variable removal, scaling and
/// bound relaxation.
pub(crate) struct ProblemData<'p, P: NlpProblem + ?Sized> {
    pub problem: &'p P,
    pub n_full: usize,
    pub m: usize,
    /// Inner index -> full index of each free variable.
    pub free: Vec<usize>,
    /// Full index -> inner index, or usize::MAX for fixed variables.
    pub full_to_free: Vec<usize>,
    /// Full-length x buffer holding the fixed values.
    pub x_full: Vec<f64>,
    grad_full: Vec<f64>,
    jac_full: Vec<f64>,
    hess_full: Vec<f64>,
    /// Full Jacobian structure (validated) and the kept entries.
    pub jac_full_struct: Vec<(usize, usize)>,
    jac_keep: Vec<usize>,
    hess_keep: Vec<usize>,
    jac_struct: Vec<(usize, usize)>,
    hess_struct: Vec<(usize, usize)>,
    /// Original (unrelaxed, unscaled) bounds, infinite as ±∞.
    pub xl_orig: Vec<f64>,
    pub xu_orig: Vec<f64>,
    pub gl_orig: Vec<f64>,
    pub gu_orig: Vec<f64>,
    /// Internal bounds (relaxed; constraint bounds scaled).
    xl: Vec<f64>,
    xu: Vec<f64>,
    gl: Vec<f64>,
    gu: Vec<f64>,
    /// Objective scaling factor (including `obj_scaling_factor`).
    pub obj_scale: f64,
    /// Constraint scaling factors.
    pub con_scale: Vec<f64>,
    lam_buf: Vec<f64>,
    pub counts: EvaluationCounts,
    pub eval_secs: f64,
    /// Number of equality constraints.
    pub n_eq: usize,
}

impl<'p, P: NlpProblem + ?Sized> ProblemData<'p, P> {
    /// Validate the problem and build the unscaled, unrelaxed data.
    pub fn new(problem: &'p P, options: &Options) -> Result<Self, ProblemError> {
        validate_options(options)?;
        let n = problem.num_variables();
        let m = problem.num_constraints();
        let mut xl = vec![f64::NEG_INFINITY; n];
        let mut xu = vec![f64::INFINITY; n];
        problem.variable_bounds(&mut xl, &mut xu);
        let mut gl = vec![f64::NEG_INFINITY; m];
        let mut gu = vec![f64::INFINITY; m];
        problem.constraint_bounds(&mut gl, &mut gu);
        for i in 0..n {
            if xl[i].is_nan() || xu[i].is_nan() {
                return Err(ProblemError::NanBound {
                    what: "variable",
                    index: i,
                });
            }
            xl[i] = finite_or_inf(xl[i], true);
            xu[i] = finite_or_inf(xu[i], false);
            if xl[i] > xu[i] {
                return Err(ProblemError::InconsistentVariableBounds {
                    index: i,
                    name: name_suffix(problem.variable_name(i)),
                    lower: xl[i],
                    upper: xu[i],
                });
            }
        }
        for j in 0..m {
            if gl[j].is_nan() || gu[j].is_nan() {
                return Err(ProblemError::NanBound {
                    what: "constraint",
                    index: j,
                });
            }
            gl[j] = finite_or_inf(gl[j], true);
            gu[j] = finite_or_inf(gu[j], false);
            if gl[j] > gu[j] {
                return Err(ProblemError::InconsistentConstraintBounds {
                    index: j,
                    name: name_suffix(problem.constraint_name(j)),
                    lower: gl[j],
                    upper: gu[j],
                });
            }
        }
        let jac_full_struct = problem.jacobian_structure();
        for (index, &(row, col)) in jac_full_struct.iter().enumerate() {
            if row >= m || col >= n {
                return Err(ProblemError::JacobianEntryOutOfRange {
                    index,
                    row,
                    col,
                    rows: m,
                    cols: n,
                });
            }
        }
        let hess_full_struct = problem.hessian_structure();
        for (index, &(row, col)) in hess_full_struct.iter().enumerate() {
            if row >= n || col >= n {
                return Err(ProblemError::HessianEntryOutOfRange { index, row, col, n });
            }
            if row < col {
                return Err(ProblemError::HessianEntryAboveDiagonal { index, row, col });
            }
        }
        let mut x_full = vec![0.0; n];
        problem.initial_point(&mut x_full);
        let mut free = Vec::with_capacity(n);
        let mut full_to_free = vec![usize::MAX; n];
        for i in 0..n {
            if xl[i] == xu[i] {
                x_full[i] = xl[i];
            } else {
                full_to_free[i] = free.len();
                free.push(i);
            }
        }
        let mut jac_keep = Vec::with_capacity(jac_full_struct.len());
        let mut jac_struct = Vec::with_capacity(jac_full_struct.len());
        for (k, &(r, c)) in jac_full_struct.iter().enumerate() {
            if full_to_free[c] != usize::MAX {
                jac_keep.push(k);
                jac_struct.push((r, full_to_free[c]));
            }
        }
        let mut hess_keep = Vec::with_capacity(hess_full_struct.len());
        let mut hess_struct = Vec::with_capacity(hess_full_struct.len());
        for (k, &(r, c)) in hess_full_struct.iter().enumerate() {
            if full_to_free[r] != usize::MAX && full_to_free[c] != usize::MAX {
                hess_keep.push(k);
                hess_struct.push((full_to_free[r], full_to_free[c]));
            }
        }
        let n_eq = (0..m).filter(|&j| gl[j] == gu[j]).count();
        Ok(Self {
            problem,
            n_full: n,
            m,
            xl: free.iter().map(|&i| xl[i]).collect(),
            xu: free.iter().map(|&i| xu[i]).collect(),
            free,
            full_to_free,
            x_full,
            grad_full: vec![0.0; n],
            jac_full: vec![0.0; jac_full_struct.len()],
            hess_full: vec![0.0; hess_full_struct.len()],
            jac_full_struct,
            jac_keep,
            hess_keep,
            jac_struct,
            hess_struct,
            xl_orig: xl,
            xu_orig: xu,
            gl: gl.clone(),
            gu: gu.clone(),
            gl_orig: gl,
            gu_orig: gu,
            obj_scale: 1.0,
            con_scale: vec![1.0; m],
            lam_buf: vec![0.0; m],
            counts: EvaluationCounts::default(),
            eval_secs: 0.0,
            n_eq,
        })
    }

    /// Starting point of the free variables, projected into the bounds.
    pub fn initial_free_point(&self) -> Vec<f64> {
        self.free
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                let v = self.x_full[i];
                let v = if v.is_finite() { v } else { 0.0 };
                v.max(self.xl[k]).min(self.xu[k])
            })
            .collect()
    }

    /// The user's starting point of the free variables, unprojected
    /// (non-finite entries replaced by 0). IPOPT computes the gradient-based
    /// scaling here.
    pub fn raw_free_point(&self) -> Vec<f64> {
        self.free
            .iter()
            .map(|&i| {
                let v = self.x_full[i];
                if v.is_finite() { v } else { 0.0 }
            })
            .collect()
    }

    /// Write free x into the full buffer.
    fn load(&mut self, x: &[f64]) {
        for (k, &i) in self.free.iter().enumerate() {
            self.x_full[i] = x[k];
        }
    }

    /// Compute gradient-based scaling at `x` (free variables) and apply the
    /// bound relaxation. Returns false if ∇f or J are not finite at `x`.
    pub fn setup_scaling_and_relaxation(&mut self, x: &[f64], options: &Options) -> bool {
        self.obj_scale = options.obj_scaling_factor;
        self.con_scale.iter_mut().for_each(|v| *v = 1.0);
        if options.nlp_scaling_gradient_based {
            self.load(x);
            let t = Instant::now();
            self.problem.gradient(&self.x_full, &mut self.grad_full);
            self.counts.gradient += 1;
            self.problem
                .jacobian_values(&self.x_full, &mut self.jac_full);
            self.counts.jacobian += 1;
            self.eval_secs += t.elapsed().as_secs_f64();
            if !all_finite(&self.grad_full) || !all_finite(&self.jac_full) {
                return false;
            }
            let gmax = self
                .free
                .iter()
                .map(|&i| self.grad_full[i].abs())
                .fold(0.0, f64::max);
            let max_g = options.nlp_scaling_max_gradient;
            let minv = options.nlp_scaling_min_value;
            if gmax > max_g {
                self.obj_scale *= (max_g / gmax).max(minv);
            }
            let mut rowmax = vec![0.0f64; self.m];
            for &k in &self.jac_keep {
                let r = self.jac_full_struct[k].0;
                rowmax[r] = rowmax[r].max(self.jac_full[k].abs());
            }
            // Duplicates are summed: recompute row maxima on summed entries
            // would need a map; the per-entry maximum is a close proxy that
            // matches IPOPT when the structure has no duplicates.
            if rowmax.iter().any(|&v| v > max_g) {
                for j in 0..self.m {
                    if rowmax[j] > max_g {
                        self.con_scale[j] = (max_g / rowmax[j]).max(minv);
                    }
                }
            }
        }
        // Scaled constraint bounds, then relaxation of the inequality bounds
        // and of the variable bounds.
        let relax = |b: f64| -> f64 {
            (options.bound_relax_factor * b.abs().max(1.0)).min(options.constr_viol_tol)
        };
        for j in 0..self.m {
            let s = self.con_scale[j];
            let (lo, up) = (self.gl_orig[j] * s, self.gu_orig[j] * s);
            if self.gl_orig[j] == self.gu_orig[j] {
                self.gl[j] = lo;
                self.gu[j] = up;
            } else {
                self.gl[j] = if lo.is_finite() { lo - relax(lo) } else { lo };
                self.gu[j] = if up.is_finite() { up + relax(up) } else { up };
            }
        }
        if options.bound_relax_factor > 0.0 {
            for k in 0..self.free.len() {
                let i = self.free[k];
                let (lo, up) = (self.xl_orig[i], self.xu_orig[i]);
                self.xl[k] = if lo.is_finite() { lo - relax(lo) } else { lo };
                self.xu[k] = if up.is_finite() { up + relax(up) } else { up };
            }
        }
        true
    }

    /// Unscaled full-space solution quantities from the internal iterate:
    /// (x_full, lambda, z_lower, z_upper, g values).
    pub fn unscale_solution(
        &mut self,
        x: &[f64],
        y: &[f64],
        zl: &[f64],
        zu: &[f64],
    ) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        self.load(x);
        let df = self.obj_scale;
        let lambda: Vec<f64> = (0..self.m).map(|j| y[j] * self.con_scale[j] / df).collect();
        let mut z_lower = vec![0.0; self.n_full];
        let mut z_upper = vec![0.0; self.n_full];
        for (k, &i) in self.free.iter().enumerate() {
            z_lower[i] = zl[k] / df;
            z_upper[i] = zu[k] / df;
        }
        if self.free.len() < self.n_full {
            // Multipliers of fixed variables from the Lagrangian gradient.
            let t = Instant::now();
            self.problem.gradient(&self.x_full, &mut self.grad_full);
            self.problem
                .jacobian_values(&self.x_full, &mut self.jac_full);
            self.counts.gradient += 1;
            self.counts.jacobian += 1;
            self.eval_secs += t.elapsed().as_secs_f64();
            let mut r = self.grad_full.clone();
            for (k, &(row, col)) in self.jac_full_struct.iter().enumerate() {
                r[col] += self.jac_full[k] * lambda[row];
            }
            for i in 0..self.n_full {
                if self.full_to_free[i] == usize::MAX && r[i].is_finite() {
                    if r[i] >= 0.0 {
                        z_lower[i] = r[i];
                    } else {
                        z_upper[i] = -r[i];
                    }
                }
            }
        }
        (self.x_full.clone(), lambda, z_lower, z_upper)
    }

    /// Unscaled objective and constraint values at the full point.
    pub fn eval_unscaled(&mut self, x: &[f64]) -> (f64, Vec<f64>) {
        self.load(x);
        let t = Instant::now();
        let f = self.problem.objective(&self.x_full);
        let mut g = vec![0.0; self.m];
        self.problem.constraints(&self.x_full, &mut g);
        self.counts.objective += 1;
        self.counts.constraints += 1;
        self.eval_secs += t.elapsed().as_secs_f64();
        (f, g)
    }

    /// Max-norm violation of the original bounds of unscaled g.
    pub fn violation_unscaled(&self, g: &[f64]) -> f64 {
        let mut v = 0.0f64;
        for j in 0..self.m {
            let gj = g[j];
            if !gj.is_finite() {
                return f64::INFINITY;
            }
            v = v.max(self.gl_orig[j] - gj).max(gj - self.gu_orig[j]);
        }
        v.max(0.0)
    }
}

fn name_suffix(name: Option<String>) -> String {
    match name {
        Some(s) => format!(" ({s})"),
        None => String::new(),
    }
}

fn validate_options(o: &Options) -> Result<(), ProblemError> {
    let pos = |name: &'static str, v: f64| -> Result<(), ProblemError> {
        if v > 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(ProblemError::InvalidOption {
                name,
                value: format!("{v}"),
                expected: "a finite positive number",
            })
        }
    };
    pos("tol", o.tol)?;
    pos("mu_init", o.mu_init)?;
    pos("acceptable_tol", o.acceptable_tol)?;
    pos("constr_viol_tol", o.constr_viol_tol)?;
    pos("compl_inf_tol", o.compl_inf_tol)?;
    pos("dual_inf_tol", o.dual_inf_tol)?;
    pos("bound_push", o.bound_push)?;
    pos("slack_bound_push", o.slack_bound_push)?;
    pos("bound_mult_init_val", o.bound_mult_init_val)?;
    pos("nlp_scaling_max_gradient", o.nlp_scaling_max_gradient)?;
    pos("obj_scaling_factor", o.obj_scaling_factor)?;
    pos("barrier_tol_factor", o.barrier_tol_factor)?;
    pos("resto_penalty_parameter", o.resto_penalty_parameter)?;
    pos("warm_start_bound_push", o.warm_start_bound_push)?;
    pos("warm_start_slack_bound_push", o.warm_start_slack_bound_push)?;
    pos("warm_start_mult_bound_push", o.warm_start_mult_bound_push)?;
    let frac = |name: &'static str, v: f64| -> Result<(), ProblemError> {
        if v > 0.0 && v <= 0.5 {
            Ok(())
        } else {
            Err(ProblemError::InvalidOption {
                name,
                value: format!("{v}"),
                expected: "a number in (0, 0.5]",
            })
        }
    };
    frac("bound_frac", o.bound_frac)?;
    frac("slack_bound_frac", o.slack_bound_frac)?;
    frac("warm_start_bound_frac", o.warm_start_bound_frac)?;
    frac("warm_start_slack_bound_frac", o.warm_start_slack_bound_frac)?;
    if !(o.pivot_tolerance > 0.0 && o.pivot_tolerance < 1.0) {
        return Err(ProblemError::InvalidOption {
            name: "pivot_tolerance",
            value: format!("{}", o.pivot_tolerance),
            expected: "a number in (0, 1)",
        });
    }
    if !(o.pivot_tolerance_max >= o.pivot_tolerance && o.pivot_tolerance_max < 1.0) {
        return Err(ProblemError::InvalidOption {
            name: "pivot_tolerance_max",
            value: format!("{}", o.pivot_tolerance_max),
            expected: "a number in [pivot_tolerance, 1)",
        });
    }
    if !(o.tau_min > 0.0 && o.tau_min < 1.0) {
        return Err(ProblemError::InvalidOption {
            name: "tau_min",
            value: format!("{}", o.tau_min),
            expected: "a number in (0, 1)",
        });
    }
    if !(o.mu_linear_decrease_factor > 0.0 && o.mu_linear_decrease_factor < 1.0) {
        return Err(ProblemError::InvalidOption {
            name: "mu_linear_decrease_factor",
            value: format!("{}", o.mu_linear_decrease_factor),
            expected: "a number in (0, 1)",
        });
    }
    if !(o.mu_superlinear_decrease_power > 1.0 && o.mu_superlinear_decrease_power < 2.0) {
        return Err(ProblemError::InvalidOption {
            name: "mu_superlinear_decrease_power",
            value: format!("{}", o.mu_superlinear_decrease_power),
            expected: "a number in (1, 2)",
        });
    }
    if !(o.bound_relax_factor >= 0.0 && o.bound_relax_factor.is_finite()) {
        return Err(ProblemError::InvalidOption {
            name: "bound_relax_factor",
            value: format!("{}", o.bound_relax_factor),
            expected: "a finite number >= 0",
        });
    }
    if !(o.required_infeasibility_reduction >= 0.0 && o.required_infeasibility_reduction < 1.0) {
        return Err(ProblemError::InvalidOption {
            name: "required_infeasibility_reduction",
            value: format!("{}", o.required_infeasibility_reduction),
            expected: "a number in [0, 1)",
        });
    }
    if o.mu_min <= 0.0 || o.mu_max < o.mu_min {
        return Err(ProblemError::InvalidOption {
            name: "mu_min",
            value: format!("{}", o.mu_min),
            expected: "0 < mu_min <= mu_max",
        });
    }
    Ok(())
}

impl<P: NlpProblem + ?Sized> InnerNlp for ProblemData<'_, P> {
    fn n(&self) -> usize {
        self.free.len()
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
        self.load(x);
        let t = Instant::now();
        let f = self.problem.objective(&self.x_full);
        self.counts.objective += 1;
        self.eval_secs += t.elapsed().as_secs_f64();
        if f.is_finite() {
            Some(f * self.obj_scale)
        } else {
            None
        }
    }
    fn eval_grad(&mut self, x: &[f64], grad: &mut [f64]) -> bool {
        self.load(x);
        let t = Instant::now();
        self.problem.gradient(&self.x_full, &mut self.grad_full);
        self.counts.gradient += 1;
        self.eval_secs += t.elapsed().as_secs_f64();
        let df = self.obj_scale;
        let mut ok = true;
        for (k, &i) in self.free.iter().enumerate() {
            let v = self.grad_full[i];
            ok &= v.is_finite();
            grad[k] = v * df;
        }
        ok
    }
    fn eval_g(&mut self, x: &[f64], g: &mut [f64]) -> bool {
        self.load(x);
        let t = Instant::now();
        self.problem.constraints(&self.x_full, g);
        self.counts.constraints += 1;
        self.eval_secs += t.elapsed().as_secs_f64();
        let mut ok = true;
        for j in 0..self.m {
            ok &= g[j].is_finite();
            g[j] *= self.con_scale[j];
        }
        ok
    }
    fn eval_jac(&mut self, x: &[f64], vals: &mut [f64]) -> bool {
        self.load(x);
        let t = Instant::now();
        self.problem
            .jacobian_values(&self.x_full, &mut self.jac_full);
        self.counts.jacobian += 1;
        self.eval_secs += t.elapsed().as_secs_f64();
        let mut ok = true;
        for (k, &kk) in self.jac_keep.iter().enumerate() {
            let v = self.jac_full[kk];
            ok &= v.is_finite();
            vals[k] = v * self.con_scale[self.jac_full_struct[kk].0];
        }
        ok
    }
    fn eval_hess(&mut self, x: &[f64], sigma: f64, lambda: &[f64], vals: &mut [f64]) -> bool {
        self.load(x);
        for j in 0..self.m {
            self.lam_buf[j] = lambda[j] * self.con_scale[j];
        }
        let t = Instant::now();
        self.problem.hessian_values(
            &self.x_full,
            sigma * self.obj_scale,
            &self.lam_buf,
            &mut self.hess_full,
        );
        self.counts.hessian += 1;
        self.eval_secs += t.elapsed().as_secs_f64();
        let mut ok = true;
        for (k, &kk) in self.hess_keep.iter().enumerate() {
            let v = self.hess_full[kk];
            ok &= v.is_finite();
            vals[k] = v;
        }
        ok
    }
    fn report(&mut self, _x: &[f64], f: f64, rc: &[f64]) -> (f64, f64) {
        let mut v = 0.0f64;
        for j in 0..self.m {
            v = v.max((rc[j] / self.con_scale[j]).abs());
        }
        (f / self.obj_scale, v)
    }
    fn obj_scale(&self) -> f64 {
        self.obj_scale
    }
    fn unscaled_view(&mut self, x: &[f64], y: &[f64], x_out: &mut [f64], lam_out: &mut [f64]) {
        self.load(x);
        x_out.copy_from_slice(&self.x_full);
        for j in 0..self.m {
            lam_out[j] = y[j] * self.con_scale[j] / self.obj_scale;
        }
    }
}
