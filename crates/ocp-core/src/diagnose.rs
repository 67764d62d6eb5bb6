//! Infeasibility diagnosis: the elastic problem.
//!
//! When a problem has no feasible point (or the solver cannot find one),
//! "RestorationFailed" says nothing a user can act on. The elastic problem
//! answers which constraints must give, and by how much:
//!
//! ```text
//! min  Σ_k (p_k + n_k) + w · f(x)
//! s.t. g_L <= g_j(x) − p_j + n_j <= g_U    (every relaxed row j)
//!      x_L,i <= x_i − p_i + n_i <= x_U,i    (every relaxed bound, as a row)
//!      integral rows as they are,  p, n >= 0
//! ```
//!
//! in the NLP's scaled units (rows divided by their nominals, variables by
//! theirs), so one unit of violation weighs the same in every group. The ℓ₁
//! penalty makes the violation sparse: the groups that come out violated are
//! the ones that cannot all hold together, ranked by their share. Groups
//! are named after the problem: each phase's dynamics (defects and implicit
//! residuals), each path constraint, each event, and the bounds of each
//! named variable (states, controls, algebraics, durations, parameters,
//! event variables; fixed values included: a prescribed initial state is a
//! bound). The integrals' defining rows are never relaxed (they define a
//! variable, they constrain nothing).

use serde::{Deserialize, Serialize};

use crate::nlp::OcpNlp;
use crate::problem::Problem;
use crate::solution::Solution;
use crate::{Guess, Mesh, Result, TranscriptionKind};

/// Options of [`Problem::diagnose`].
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DiagnosisOptions {
    /// Weight w of the problem's own (scaled) objective beside the ℓ₁
    /// violation; 0 = pure feasibility. A small weight picks, among the
    /// least-violating points, a cheap one.
    pub objective_weight: f64,
    /// Relax the variable bounds too (not only the constraint rows).
    pub relax_bounds: bool,
    /// Relax the collocation defects and implicit-dynamics residuals too
    /// (off: the dynamics hold exactly, and the answer is in terms of the
    /// constraints a user can change).
    pub relax_dynamics: bool,
    /// Groups kept as hard constraints: a group is kept when its name
    /// contains one of these (e.g. a model identity such as an equation of
    /// motion written as a path constraint).
    pub keep: Vec<String>,
    /// Bound groups dropped (no bound at all in the elastic problem): a group
    /// whose name contains one of these, e.g. a copy of another variable
    /// whose bounds would otherwise be paid twice.
    pub drop_bounds: Vec<String>,
    /// Group violations (scaled ℓ₁) below this are reported as satisfied.
    pub report_threshold: f64,
    /// Options of the interior-point solve of the elastic problem.
    pub nlp: nlp_ipm::Options,
}

impl Default for DiagnosisOptions {
    fn default() -> Self {
        Self {
            objective_weight: 0.0,
            relax_bounds: true,
            relax_dynamics: false,
            keep: vec![],
            drop_bounds: vec![],
            report_threshold: 1e-6,
            nlp: nlp_ipm::Options {
                print_level: 0,
                ..Default::default()
            },
        }
    }
}

/// What a group of constraints is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GroupKind {
    /// A phase's dynamics (collocation defects, implicit residuals).
    Dynamics,
    /// A path constraint.
    Path,
    /// An event (boundary condition, periodicity, impact, ...).
    Event,
    /// The bounds of one named variable.
    Bounds,
}

/// The violation one group needs in the least-violating point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupViolation {
    /// Group name, e.g. `phase 'stance' path 'clearance'`.
    pub group: String,
    /// What the group is.
    pub kind: GroupKind,
    /// Sum of the rows' violations |p − n| in scaled units.
    pub l1_scaled: f64,
    /// Share of the total scaled violation, in [0, 1].
    pub share: f64,
    /// Largest violation of one row, in the constraint's own (physical)
    /// units: positive when the upper bound must move up, negative when the
    /// lower bound must move down.
    pub worst_physical: f64,
    /// Where the largest violation sits (row or variable description).
    pub worst_at: String,
    /// Number of rows of the group violated by more than the threshold.
    pub rows_violated: usize,
}

/// Result of [`Problem::diagnose`].
#[derive(Clone, Debug)]
pub struct Diagnosis {
    /// Status of the elastic solve (it always has a feasible point, so
    /// anything but success is a solver failure, not an answer).
    pub status: nlp_ipm::Status,
    /// Iterations of the elastic solve.
    pub iterations: usize,
    /// Total scaled ℓ₁ violation Σ|p − n| (at the optimum, Σ(p + n)).
    pub total_violation: f64,
    /// Violated groups, largest first (groups below the threshold omitted).
    pub groups: Vec<GroupViolation>,
    /// The least-violating point, decoded as a solution of the problem.
    pub solution: Solution,
}

impl Diagnosis {
    /// True when no group needs a violation above the threshold: the
    /// problem is feasible (the elastic optimum satisfies every constraint).
    pub fn is_feasible(&self) -> bool {
        self.groups.is_empty()
    }

    /// One line per violated group, for a terminal.
    pub fn report(&self) -> String {
        if self.is_feasible() {
            return format!(
                "diagnosis ({:?}): feasible, no constraint group needs to be violated",
                self.status
            );
        }
        let mut s = if self.status.is_success() {
            format!(
                "diagnosis ({:?}): these constraint groups cannot all hold (total scaled violation {:.3e}):\n",
                self.status, self.total_violation
            )
        } else {
            format!(
                "diagnosis ({:?}): the elastic problem did not converge; the violations of its last iterate (total {:.3e}) are not a least set:\n",
                self.status, self.total_violation
            )
        };
        for g in &self.groups {
            s.push_str(&format!(
                "  {:5.1} %  {}: largest {:+.4e} at {} ({} rows)\n",
                100.0 * g.share,
                g.group,
                g.worst_physical,
                g.worst_at,
                g.rows_violated
            ));
        }
        s
    }
}

/// A row or bound of the elastic problem and the group it belongs to.
struct Relaxed {
    /// Original row, or `None` for a bound.
    row: Option<usize>,
    /// (event, output) of an event row, for its name.
    event: Option<(usize, usize)>,
    /// The bounded variable of a bound row.
    var: usize,
    group: usize,
}

/// The elastic NLP around a transcribed problem.
struct ElasticNlp<'a> {
    base: &'a OcpNlp,
    n0: usize,
    m0: usize,
    relaxed: Vec<Relaxed>,
    weight: f64,
    x_lower: Vec<f64>,
    x_upper: Vec<f64>,
    /// Bounds of the bound rows (the variables' original bounds).
    bound_rows: Vec<(usize, f64, f64)>,
    base_jac: Vec<(usize, usize)>,
    base_hess: Vec<(usize, usize)>,
}

impl ElasticNlp<'_> {
    fn k(&self) -> usize {
        self.relaxed.len()
    }
}

impl nlp_ipm::NlpProblem for ElasticNlp<'_> {
    fn num_variables(&self) -> usize {
        self.n0 + 2 * self.k()
    }
    fn num_constraints(&self) -> usize {
        self.m0 + self.bound_rows.len()
    }
    fn variable_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        lower[..self.n0].copy_from_slice(&self.x_lower);
        upper[..self.n0].copy_from_slice(&self.x_upper);
        lower[self.n0..].iter_mut().for_each(|v| *v = 0.0);
        upper[self.n0..].iter_mut().for_each(|v| *v = f64::INFINITY);
    }
    fn constraint_bounds(&self, lower: &mut [f64], upper: &mut [f64]) {
        self.base
            .constraint_bounds(&mut lower[..self.m0], &mut upper[..self.m0]);
        for (b, &(_, l, u)) in self.bound_rows.iter().enumerate() {
            lower[self.m0 + b] = l;
            upper[self.m0 + b] = u;
        }
    }
    fn initial_point(&self, x: &mut [f64]) {
        self.base.initial_point(&mut x[..self.n0]);
        let mut g = vec![0.0; self.m0];
        self.base.constraints(&x[..self.n0], &mut g);
        let (mut gl, mut gu) = (vec![0.0; self.m0], vec![0.0; self.m0]);
        self.base.constraint_bounds(&mut gl, &mut gu);
        let k = self.k();
        let mut b = 0;
        for (s, r) in self.relaxed.iter().enumerate() {
            let (v, l, u) = match r.row {
                Some(j) => (g[j], gl[j], gu[j]),
                None => {
                    let (_, l, u) = self.bound_rows[b];
                    b += 1;
                    (x[r.var], l, u)
                }
            };
            // Start each pair just outside what the row needs.
            let (p, n) = if v > u {
                (v - u, 0.0)
            } else if v < l {
                (0.0, l - v)
            } else {
                (0.0, 0.0)
            };
            x[self.n0 + s] = p + 1e-2;
            x[self.n0 + k + s] = n + 1e-2;
        }
    }
    fn objective(&self, x: &[f64]) -> f64 {
        let pen: f64 = x[self.n0..].iter().sum();
        if self.weight != 0.0 {
            pen + self.weight * self.base.objective(&x[..self.n0])
        } else {
            pen
        }
    }
    fn gradient(&self, x: &[f64], grad: &mut [f64]) {
        if self.weight != 0.0 {
            self.base.gradient(&x[..self.n0], &mut grad[..self.n0]);
            grad[..self.n0].iter_mut().for_each(|g| *g *= self.weight);
        } else {
            grad[..self.n0].iter_mut().for_each(|g| *g = 0.0);
        }
        grad[self.n0..].iter_mut().for_each(|g| *g = 1.0);
    }
    fn constraints(&self, x: &[f64], g: &mut [f64]) {
        self.base.constraints(&x[..self.n0], &mut g[..self.m0]);
        for (b, &(var, _, _)) in self.bound_rows.iter().enumerate() {
            g[self.m0 + b] = x[var];
        }
        let k = self.k();
        let mut b = 0;
        for (s, r) in self.relaxed.iter().enumerate() {
            let row = match r.row {
                Some(j) => j,
                None => {
                    b += 1;
                    self.m0 + b - 1
                }
            };
            g[row] += -x[self.n0 + s] + x[self.n0 + k + s];
        }
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let mut s = self.base_jac.clone();
        for (b, &(var, _, _)) in self.bound_rows.iter().enumerate() {
            s.push((self.m0 + b, var));
        }
        let k = self.k();
        let mut b = 0;
        for (i, r) in self.relaxed.iter().enumerate() {
            let row = match r.row {
                Some(j) => j,
                None => {
                    b += 1;
                    self.m0 + b - 1
                }
            };
            s.push((row, self.n0 + i));
            s.push((row, self.n0 + k + i));
        }
        s
    }
    fn jacobian_values(&self, x: &[f64], values: &mut [f64]) {
        let nb = self.base_jac.len();
        self.base.jacobian_values(&x[..self.n0], &mut values[..nb]);
        let mut at = nb;
        for _ in &self.bound_rows {
            values[at] = 1.0;
            at += 1;
        }
        for _ in &self.relaxed {
            values[at] = -1.0;
            values[at + 1] = 1.0;
            at += 2;
        }
    }
    fn hessian_structure(&self) -> Vec<(usize, usize)> {
        self.base_hess.clone()
    }
    fn hessian_values(&self, x: &[f64], obj_factor: f64, lambda: &[f64], values: &mut [f64]) {
        self.base.hessian_values(
            &x[..self.n0],
            obj_factor * self.weight,
            &lambda[..self.m0],
            values,
        );
    }
    fn variable_name(&self, i: usize) -> Option<String> {
        if i < self.n0 {
            return Some(self.base.describe_variable(i));
        }
        let s = (i - self.n0) % self.k();
        let which = if i - self.n0 < self.k() { "p" } else { "n" };
        Some(format!("elastic {which} of relaxed row {s}"))
    }
}

/// Groups of rows and bounds, named after the problem.
struct Groups {
    names: Vec<(String, GroupKind)>,
    relaxed: Vec<Relaxed>,
    bound_rows: Vec<(usize, f64, f64)>,
    /// Variables whose bounds are dropped.
    dropped: Vec<usize>,
}

fn build_groups(problem: &Problem, nlp: &OcpNlp, opts: &DiagnosisOptions) -> Groups {
    let kept = |name: &str| opts.keep.iter().any(|k| name.contains(k.as_str()));
    let lay = nlp.layout();
    let mut names: Vec<(String, GroupKind)> = Vec::new();
    let group = |name: String, kind: GroupKind, names: &mut Vec<(String, GroupKind)>| {
        if let Some(i) = names.iter().position(|(n, _)| *n == name) {
            i
        } else {
            names.push((name, kind));
            names.len() - 1
        }
    };
    let mut relaxed = Vec::new();
    for (ph, pl) in problem.phases.iter().zip(&lay.phases) {
        let dyn_g = group(
            format!("phase '{}' dynamics", pl.name),
            GroupKind::Dynamics,
            &mut names,
        );
        let path_g: Vec<(usize, usize)> = ph
            .path
            .iter()
            .map(|c| {
                (
                    group(
                        format!("phase '{}' path '{}'", pl.name, c.name),
                        GroupKind::Path,
                        &mut names,
                    ),
                    c.num_outputs,
                )
            })
            .collect();
        let n_path: usize = path_g.iter().map(|&(_, n)| n).sum();
        let n_res = pl.rows_per_point - n_path;
        let relax_dyn = opts.relax_dynamics && !kept(&names[dyn_g].0);
        for &r0 in &pl.point_rows {
            if relax_dyn {
                for j in r0..r0 + n_res {
                    relaxed.push(Relaxed {
                        row: Some(j),
                        event: None,
                        var: 0,
                        group: dyn_g,
                    });
                }
            }
            let mut j = r0 + n_res;
            for &(g, n) in &path_g {
                let relax = !kept(&names[g].0);
                for _ in 0..n {
                    if relax {
                        relaxed.push(Relaxed {
                            row: Some(j),
                            event: None,
                            var: 0,
                            group: g,
                        });
                    }
                    j += 1;
                }
            }
        }
        if relax_dyn {
            for &r in &pl.defect_rows {
                for j in r..r + pl.nx {
                    relaxed.push(Relaxed {
                        row: Some(j),
                        event: None,
                        var: 0,
                        group: dyn_g,
                    });
                }
            }
        }
    }
    for (ei, (e, &(r, c))) in problem.events.iter().zip(&lay.event_rows).enumerate() {
        let g = group(
            format!("event '{}'", e.name()),
            GroupKind::Event,
            &mut names,
        );
        if kept(&names[g].0) {
            continue;
        }
        for j in r..r + c {
            relaxed.push(Relaxed {
                row: Some(j),
                event: Some((ei, j - r)),
                var: 0,
                group: g,
            });
        }
    }
    let mut bound_rows = Vec::new();
    let mut dropped = Vec::new();
    if opts.relax_bounds {
        let (mut xl, mut xu) = (vec![0.0; lay.num_variables], vec![0.0; lay.num_variables]);
        nlp_ipm::NlpProblem::variable_bounds(nlp, &mut xl, &mut xu);
        let mut bound = |var: usize, name: String, names: &mut Vec<(String, GroupKind)>| {
            if opts.drop_bounds.iter().any(|k| name.contains(k.as_str())) {
                dropped.push(var);
                return;
            }
            if (xl[var].is_finite() || xu[var].is_finite()) && !kept(&name) {
                let g = group(name, GroupKind::Bounds, names);
                bound_rows.push((var, xl[var], xu[var]));
                relaxed.push(Relaxed {
                    row: None,
                    event: None,
                    var,
                    group: g,
                });
            }
        };
        for (ph, pl) in problem.phases.iter().zip(&lay.phases) {
            for p in 0..pl.num_points {
                for (i, v) in ph.states.iter().enumerate() {
                    bound(
                        pl.x(p, i),
                        format!("phase '{}' bounds of state '{}'", pl.name, v.name),
                        &mut names,
                    );
                }
                for (i, v) in ph.controls.iter().enumerate() {
                    bound(
                        pl.u(p, i),
                        format!("phase '{}' bounds of control '{}'", pl.name, v.name),
                        &mut names,
                    );
                }
                for (i, v) in ph.algebraics.iter().enumerate() {
                    bound(
                        pl.z(p, i),
                        format!("phase '{}' bounds of algebraic '{}'", pl.name, v.name),
                        &mut names,
                    );
                }
            }
            bound(
                pl.t0,
                format!("phase '{}' initial time", pl.name),
                &mut names,
            );
            bound(
                pl.duration,
                format!("phase '{}' duration", pl.name),
                &mut names,
            );
        }
        for (i, v) in problem.parameters.iter().enumerate() {
            bound(
                lay.parameters + i,
                format!("bounds of parameter '{}'", v.name),
                &mut names,
            );
        }
        for (e, &(o, c)) in problem.events.iter().zip(&lay.event_variables) {
            for i in 0..c {
                bound(
                    o + i,
                    format!("bounds of variables of event '{}'", e.name()),
                    &mut names,
                );
            }
        }
    }
    Groups {
        names,
        relaxed,
        bound_rows,
        dropped,
    }
}

impl Problem {
    /// Solve the elastic problem on `meshes` from `guess` and report which
    /// constraint groups must be violated, and by how much (module
    /// [`crate::diagnose`]). Errors are those of transcription; a failed
    /// elastic solve is reported in [`Diagnosis::status`].
    pub fn diagnose(
        &self,
        meshes: &[Mesh],
        transcription: TranscriptionKind,
        guess: &Guess,
        options: &DiagnosisOptions,
    ) -> Result<Diagnosis> {
        let base = self.transcribe(meshes, transcription, guess)?;
        let n0 = base.layout().num_variables;
        let m0 = base.layout().num_constraints;
        let groups = build_groups(self, &base, options);
        let (mut x_lower, mut x_upper) = (vec![0.0; n0], vec![0.0; n0]);
        nlp_ipm::NlpProblem::variable_bounds(&base, &mut x_lower, &mut x_upper);
        let unbounded = groups.bound_rows.iter().map(|b| b.0);
        for var in unbounded.chain(groups.dropped.iter().copied()) {
            x_lower[var] = f64::NEG_INFINITY;
            x_upper[var] = f64::INFINITY;
        }
        let elastic = ElasticNlp {
            base: &base,
            n0,
            m0,
            relaxed: groups.relaxed,
            weight: options.objective_weight,
            x_lower,
            x_upper,
            bound_rows: groups.bound_rows,
            base_jac: nlp_ipm::NlpProblem::jacobian_structure(&base),
            base_hess: nlp_ipm::NlpProblem::hessian_structure(&base),
        };
        let res = nlp_ipm::solve(&elastic, &options.nlp)?;
        let k = elastic.k();
        let nominal = base.nominals();
        let row_scale = base.row_scales();
        let mut per_group: Vec<(f64, f64, usize, usize)> =
            vec![(0.0, 0.0, usize::MAX, 0); groups.names.len()];
        let mut total = 0.0;
        let mut b = 0;
        for (s, r) in elastic.relaxed.iter().enumerate() {
            // the row's violation p − n (p and n are both > 0 only by the
            // interior point's margin)
            let v = res.x[n0 + s] - res.x[n0 + k + s];
            let a = v.abs();
            total += a;
            let phys = match r.row {
                Some(j) => v / row_scale[j],
                None => v * nominal[elastic.bound_rows[b].0],
            };
            if r.row.is_none() {
                b += 1;
            }
            let e = &mut per_group[r.group];
            e.0 += a;
            if v.abs() > options.report_threshold {
                e.3 += 1;
                if e.2 == usize::MAX || phys.abs() > e.1.abs() {
                    e.1 = phys;
                    e.2 = s;
                }
            }
        }
        let mut out: Vec<GroupViolation> = Vec::new();
        for (g, &(l1, worst, at, count)) in per_group.iter().enumerate() {
            if l1 <= options.report_threshold || at == usize::MAX {
                continue;
            }
            let r = &elastic.relaxed[at];
            let worst_at = match (r.event, r.row) {
                (Some((e, i)), _) => {
                    let ev = &self.events[e];
                    format!("event '{}' {}", ev.name(), ev.output_name(i))
                }
                (None, Some(j)) => base.describe_constraint(j),
                (None, None) => base.describe_variable(r.var),
            };
            out.push(GroupViolation {
                group: groups.names[g].0.clone(),
                kind: groups.names[g].1,
                l1_scaled: l1,
                share: if total > 0.0 { l1 / total } else { 0.0 },
                worst_physical: worst,
                worst_at,
                rows_violated: count,
            });
        }
        out.sort_by(|a, b| b.l1_scaled.total_cmp(&a.l1_scaled));
        let mut inner = res.clone();
        inner.x.truncate(n0);
        inner.constraint_values.truncate(m0);
        inner.lambda.truncate(m0);
        inner.z_lower.truncate(n0);
        inner.z_upper.truncate(n0);
        let solution = Solution::from_nlp(self, &base, transcription, &inner);
        Ok(Diagnosis {
            status: res.status,
            iterations: res.iterations,
            total_violation: total,
            groups: out,
            solution,
        })
    }
}
