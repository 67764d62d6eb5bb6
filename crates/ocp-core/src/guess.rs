//! Initial guesses: automatic, user functions of time, linear interpolation
//! between endpoints, samples, or a previous [`Solution`] on another mesh
//! (primal values and multipliers, for warm starts).

use crate::error::{OcpError, Result};
use crate::nlp::OcpNlp;
use crate::problem::{Problem, Variable};
use crate::solution::Solution;
use std::sync::Arc;

/// Guess of one group of variables (states, controls or algebraics) of a phase.
#[derive(Clone, Default)]
pub enum Trajectory {
    /// From the bounds: linear from the middle of the initial bounds to the
    /// middle of the final bounds where those are finite, otherwise 0
    /// clamped into the bounds.
    #[default]
    Auto,
    /// The same values at every point.
    Constant(Vec<f64>),
    /// Linear in time from the first vector (phase start) to the second (end).
    Linear(Vec<f64>, Vec<f64>),
    /// A function of time t (s) returning the values.
    Function(Arc<dyn Fn(f64) -> Vec<f64> + Send + Sync>),
    /// Samples at increasing times (s), linearly interpolated (held constant
    /// outside).
    Samples {
        /// Sample times (s), increasing.
        times: Vec<f64>,
        /// Values per sample.
        values: Vec<Vec<f64>>,
    },
}

impl std::fmt::Debug for Trajectory {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Trajectory::Auto => write!(f, "Auto"),
            Trajectory::Constant(v) => write!(f, "Constant({v:?})"),
            Trajectory::Linear(a, b) => write!(f, "Linear({a:?}, {b:?})"),
            Trajectory::Function(_) => write!(f, "Function(..)"),
            Trajectory::Samples { times, .. } => write!(f, "Samples({} points)", times.len()),
        }
    }
}

/// Guess of one phase.
#[derive(Clone, Debug, Default)]
pub struct PhaseGuess {
    /// Initial time (s); `None`: fixed value, or 0 clamped into the bounds.
    pub initial_time: Option<f64>,
    /// Duration (s); `None`: fixed value, or 1 clamped into the bounds.
    pub duration: Option<f64>,
    /// States.
    pub states: Trajectory,
    /// Controls.
    pub controls: Trajectory,
    /// Algebraic variables.
    pub algebraics: Trajectory,
}

impl PhaseGuess {
    /// The guess of one phase from phase `k` of a solution: its states,
    /// controls and algebraics sampled on its own points (times from the
    /// phase start), its duration, and no initial time. A building block
    /// for guesses of a *different* problem from a solved one (the same
    /// problem warm-starts with [`Guess::Solution`]).
    pub fn from_solution(sol: &Solution, k: usize) -> Self {
        let ph = &sol.phases[k];
        let times: Vec<f64> = ph.tau.iter().map(|t| t * ph.duration).collect();
        PhaseGuess {
            initial_time: None,
            duration: Some(ph.duration),
            states: Trajectory::Samples {
                times: times.clone(),
                values: ph.states.clone(),
            },
            controls: Trajectory::Samples {
                times: times.clone(),
                values: ph.controls.clone(),
            },
            algebraics: Trajectory::Samples {
                times,
                values: ph.algebraics.clone(),
            },
        }
    }
}

/// Guess of the whole problem.
#[derive(Clone, Debug, Default)]
pub struct ProblemGuess {
    /// One per phase (missing phases: automatic).
    pub phases: Vec<PhaseGuess>,
    /// Static parameters (`None`: 0 clamped into the bounds).
    pub parameters: Option<Vec<f64>>,
    /// Event variables per event (`None`: 0 clamped).
    pub event_variables: Vec<Option<Vec<f64>>>,
}

/// Where the starting point comes from.
#[derive(Clone, Debug, Default)]
pub enum Guess {
    /// Automatic from the bounds (see [`Trajectory::Auto`]).
    #[default]
    Auto,
    /// Given by the user.
    Given(ProblemGuess),
    /// A previous solution, possibly on other meshes: its interpolant gives
    /// the primal values; with the same transcription its multipliers are
    /// transferred too (for `warm_start_init_point`).
    Solution(Box<Solution>),
}

fn clamp(v: f64, l: f64, u: f64) -> f64 {
    v.max(l).min(u)
}

fn mid_or_zero(l: f64, u: f64) -> f64 {
    if l.is_finite() && u.is_finite() {
        0.5 * (l + u)
    } else {
        clamp(0.0, l, u)
    }
}

fn auto_value(v: &Variable, tau: f64) -> f64 {
    let (il, iu) = v.initial.unwrap_or((v.lower, v.upper));
    let (fl, fu) = v.final_.unwrap_or((v.lower, v.upper));
    let s = clamp(mid_or_zero(il, iu), v.lower, v.upper);
    let e = clamp(mid_or_zero(fl, fu), v.lower, v.upper);
    let (s, e) = if v.initial.is_some() && v.final_.is_none() {
        (s, s)
    } else if v.final_.is_some() && v.initial.is_none() {
        (e, e)
    } else {
        (s, e)
    };
    clamp(s + (e - s) * tau, v.lower, v.upper)
}

fn eval_traj(
    loc: &str,
    field: &str,
    tr: &Trajectory,
    vars: &[Variable],
    t0: f64,
    dur: f64,
    tau: &[f64],
) -> Result<Vec<Vec<f64>>> {
    let n = vars.len();
    let bad = |reason: String| OcpError::InvalidGuess {
        location: loc.to_string(),
        field: field.to_string(),
        reason,
    };
    let check = |v: &[f64]| -> Result<()> {
        if v.len() != n {
            return Err(bad(format!("expected {n} values, got {}", v.len())));
        }
        if v.iter().any(|x| !x.is_finite()) {
            return Err(bad("non-finite value".into()));
        }
        Ok(())
    };
    let mut out = Vec::with_capacity(tau.len());
    match tr {
        Trajectory::Auto => {
            for &t in tau {
                out.push(vars.iter().map(|v| auto_value(v, t)).collect());
            }
        }
        Trajectory::Constant(c) => {
            check(c)?;
            out = vec![c.clone(); tau.len()];
        }
        Trajectory::Linear(a, b) => {
            check(a)?;
            check(b)?;
            for &t in tau {
                out.push((0..n).map(|i| a[i] + (b[i] - a[i]) * t).collect());
            }
        }
        Trajectory::Function(f) => {
            for &t in tau {
                let v = f(t0 + t * dur);
                check(&v)?;
                out.push(v);
            }
        }
        Trajectory::Samples { times, values } => {
            if times.is_empty() || times.len() != values.len() {
                return Err(bad(format!(
                    "{} sample times and {} sample values; expected equal, non-zero counts",
                    times.len(),
                    values.len()
                )));
            }
            for v in values {
                check(v)?;
            }
            if times
                .windows(2)
                .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
            {
                return Err(bad("sample times must be strictly increasing".into()));
            }
            for &t in tau {
                let tt = t0 + t * dur;
                let k = times.partition_point(|&s| s <= tt);
                let v = if k == 0 {
                    values[0].clone()
                } else if k == times.len() {
                    values[k - 1].clone()
                } else {
                    let s = (tt - times[k - 1]) / (times[k] - times[k - 1]);
                    (0..n)
                        .map(|i| values[k - 1][i] * (1.0 - s) + values[k][i] * s)
                        .collect()
                };
                out.push(v);
            }
        }
    }
    Ok(out)
}

/// Apply `guess` to the starting point (and multipliers) of `nlp`.
pub(crate) fn apply_guess(nlp: &mut OcpNlp, problem: &Problem, guess: &Guess) -> Result<()> {
    let n = nlp.layout().num_variables;
    let lay = nlp.layout().clone();
    let mut phys: Vec<f64> = (0..n)
        .map(|i| clamp(0.0, nlp.x_lower[i], nlp.x_upper[i]) * nlp.nominal[i])
        .collect();
    let given = match guess {
        Guess::Given(g) => Some(g),
        _ => None,
    };
    let sol = match guess {
        Guess::Solution(s) => Some(s.as_ref()),
        _ => None,
    };
    if let Some(s) = sol
        && s.phases.len() != problem.phases.len()
    {
        return Err(OcpError::InvalidGuess {
            location: format!("problem '{}'", problem.name),
            field: "solution phases".into(),
            reason: format!(
                "solution has {} phases, problem has {}",
                s.phases.len(),
                problem.phases.len()
            ),
        });
    }
    if let Some(g) = given
        && g.phases.len() > problem.phases.len()
    {
        return Err(OcpError::InvalidGuess {
            location: format!("problem '{}'", problem.name),
            field: "phases".into(),
            reason: format!(
                "{} phase guesses for {} phases",
                g.phases.len(),
                problem.phases.len()
            ),
        });
    }
    for (pi, (ph, pl)) in problem.phases.iter().zip(&lay.phases).enumerate() {
        let loc = ph.location();
        let tau = &pl.disc.tau;
        let (t0, dur, xs, us, zs);
        if let Some(s) = sol {
            let sp = &s.phases[pi];
            let dims_ok = sp.state_names.len() == pl.nx
                && sp.control_names.len() == pl.nu
                && sp.algebraic_names.len() == pl.nz;
            if !dims_ok {
                return Err(OcpError::InvalidGuess {
                    location: loc,
                    field: "solution dimensions".into(),
                    reason: format!(
                        "solution phase has ({}, {}, {}) states/controls/algebraics, expected ({}, {}, {})",
                        sp.state_names.len(),
                        sp.control_names.len(),
                        sp.algebraic_names.len(),
                        pl.nx,
                        pl.nu,
                        pl.nz
                    ),
                });
            }
            t0 = sp.initial_time;
            dur = sp.duration;
            xs = tau
                .iter()
                .map(|&t| s.state_at(pi, t0 + t * dur).0)
                .collect::<Vec<_>>();
            us = tau
                .iter()
                .map(|&t| s.control_at(pi, t0 + t * dur))
                .collect::<Vec<_>>();
            zs = tau
                .iter()
                .map(|&t| s.algebraic_at(pi, t0 + t * dur))
                .collect::<Vec<_>>();
        } else {
            let pg = given
                .and_then(|g| g.phases.get(pi))
                .cloned()
                .unwrap_or_default();
            let it = ph.initial_time;
            let d = ph.duration;
            t0 = clamp(pg.initial_time.unwrap_or(0.0), it.lower, it.upper);
            dur = clamp(pg.duration.unwrap_or(1.0), d.lower, d.upper);
            for (v, what) in [(t0, "initial time"), (dur, "duration")] {
                if !v.is_finite() {
                    return Err(OcpError::InvalidGuess {
                        location: loc.clone(),
                        field: what.into(),
                        reason: format!("non-finite value {v}"),
                    });
                }
            }
            xs = eval_traj(&loc, "states", &pg.states, &ph.states, t0, dur, tau)?;
            us = eval_traj(&loc, "controls", &pg.controls, &ph.controls, t0, dur, tau)?;
            zs = eval_traj(
                &loc,
                "algebraics",
                &pg.algebraics,
                &ph.algebraics,
                t0,
                dur,
                tau,
            )?;
        }
        phys[pl.t0] = t0;
        phys[pl.duration] = dur;
        for p in 0..pl.num_points {
            for i in 0..pl.nx {
                phys[pl.x(p, i)] = xs[p][i];
            }
            for i in 0..pl.nu {
                phys[pl.u(p, i)] = us[p][i];
            }
            for i in 0..pl.nz {
                phys[pl.z(p, i)] = zs[p][i];
            }
        }
        if pl.nxd > 0 {
            // ẋ from the state guess: differences in τ over neighbouring points
            let np_ = pl.num_points;
            for p in 0..np_ {
                let (a, b) = if p == 0 {
                    (0, 1.min(np_ - 1))
                } else if p + 1 == np_ {
                    (p - 1, p)
                } else {
                    (p - 1, p + 1)
                };
                let dt = (tau[b] - tau[a]) * dur;
                for i in 0..pl.nx {
                    phys[pl.xdot(p, i)] = if dt > 0.0 {
                        (xs[b][i] - xs[a][i]) / dt
                    } else {
                        0.0
                    };
                }
            }
            if let Some(s) = sol {
                let sp = &s.phases[pi];
                for p in 0..np_ {
                    let xd = s.state_at(pi, sp.initial_time + tau[p] * sp.duration).1;
                    for i in 0..pl.nx {
                        phys[pl.xdot(p, i)] = xd[i];
                    }
                }
            }
        }
    }
    let np = lay.num_parameters;
    let params: Option<Vec<f64>> = match (sol, given) {
        (Some(s), _) => Some(s.parameters.clone()),
        (_, Some(g)) => g.parameters.clone(),
        _ => None,
    };
    if let Some(p) = params {
        if p.len() != np {
            return Err(OcpError::InvalidGuess {
                location: "parameters".into(),
                field: "parameters".into(),
                reason: format!("expected {np} values, got {}", p.len()),
            });
        }
        for i in 0..np {
            phys[lay.parameters + i] = p[i];
        }
    }
    for (ei, &(o, c)) in lay.event_variables.iter().enumerate() {
        let v: Option<Vec<f64>> = match (sol, given) {
            (Some(s), _) => s.event_variables.get(ei).cloned(),
            (_, Some(g)) => g.event_variables.get(ei).cloned().flatten(),
            _ => None,
        };
        if let Some(v) = v {
            if v.len() != c {
                return Err(OcpError::InvalidGuess {
                    location: format!("event '{}'", problem.events[ei].name),
                    field: "event variables".into(),
                    reason: format!("expected {c} values, got {}", v.len()),
                });
            }
            phys[o..o + c].copy_from_slice(&v);
        }
    }
    let mut x0 = nlp.scale(&phys);
    // integrals consistent with the guess: q = ∫L dt by the quadrature
    let mut g = vec![0.0; lay.num_constraints];
    for pl in &lay.phases {
        for j in 0..pl.nq {
            x0[pl.integrals + j] = 0.0;
        }
    }
    nlp_ipm::NlpProblem::constraints(nlp, &x0, &mut g);
    for pl in &lay.phases {
        for j in 0..pl.nq {
            // The scaled row is q̂ − (quadrature of L) / nominal(q): its
            // value at q̂ = 0 is minus the scaled integral.
            x0[pl.integrals + j] = -g[pl.integral_rows + j];
        }
    }
    nlp.set_starting_point(x0)?;
    if let Some(s) = sol
        && s.transcription.name() == nlp.transcription()
    {
        transfer_multipliers(nlp, s);
    }
    Ok(())
}

/// Piecewise-linear interpolation of per-point values over τ.
fn interp_points(tau: &[f64], vals: &[Vec<f64>], t: f64, i: usize) -> f64 {
    let k = tau.partition_point(|&s| s <= t);
    if k == 0 {
        vals[0][i]
    } else if k == tau.len() {
        vals[k - 1][i]
    } else {
        let s = (t - tau[k - 1]) / (tau[k] - tau[k - 1]);
        vals[k - 1][i] * (1.0 - s) + vals[k][i] * s
    }
}

fn transfer_multipliers(nlp: &mut OcpNlp, s: &Solution) {
    let lay = nlp.layout().clone();
    let mut lam = vec![0.0; lay.num_constraints];
    let mut zl = vec![0.0; lay.num_variables];
    let mut zu = vec![0.0; lay.num_variables];
    for (pi, pl) in lay.phases.iter().enumerate() {
        let sp = &s.phases[pi];
        if sp.point_multipliers.len() != sp.tau.len()
            || sp.bound_multipliers_lower.len() != sp.tau.len()
        {
            return;
        }
        if sp.point_multipliers.first().map(|v| v.len()) != Some(pl.rows_per_point)
            || sp.bound_multipliers_lower.first().map(|v| v.len()) != Some(pl.block)
        {
            return;
        }
        let w = &pl.disc.quadrature;
        for p in 0..pl.num_points {
            let t = pl.disc.tau[p];
            for r in 0..pl.rows_per_point {
                lam[pl.point_rows[p] + r] =
                    interp_points(&sp.tau, &sp.point_multipliers, t, r) * w[p];
            }
            for c in 0..pl.block {
                let i = pl.offset + p * pl.block + c;
                zl[i] = interp_points(&sp.tau, &sp.bound_multipliers_lower, t, c) * w[p];
                zu[i] = interp_points(&sp.tau, &sp.bound_multipliers_upper, t, c) * w[p];
            }
        }
        // defects: same kind, interval containing the new interval's midpoint
        let old_nodes: Vec<f64> = sp.node_points.iter().map(|&p| sp.tau[p]).collect();
        let old_defects = crate::transcription::TranscriptionKind::scheme(s.transcription)
            .discretize(&sp.mesh)
            .defects;
        if old_defects.len() != sp.defect_multipliers.len() {
            return;
        }
        for (d, def) in pl.disc.defects.iter().enumerate() {
            let k = def.interval;
            let (a, b) = (
                pl.disc.tau[pl.disc.node_points[k]],
                pl.disc.tau[pl.disc.node_points[k + 1]],
            );
            let mid = 0.5 * (a + b);
            let ok = old_nodes
                .partition_point(|&s| s <= mid)
                .clamp(1, old_nodes.len() - 1)
                - 1;
            let h_old = old_nodes[ok + 1] - old_nodes[ok];
            if let Some((od, _)) = old_defects
                .iter()
                .enumerate()
                .find(|(_, o)| o.interval == ok && o.kind == def.kind)
            {
                let f = ((b - a) / h_old).powi(def.multiplier_order);
                for i in 0..pl.nx {
                    lam[pl.defect_rows[d] + i] = sp.defect_multipliers[od][i] * f;
                }
            }
        }
        for j in 0..pl.nq.min(sp.integral_multipliers.len()) {
            lam[pl.integral_rows + j] = sp.integral_multipliers[j];
        }
        for (k, var) in [pl.t0, pl.duration].into_iter().enumerate() {
            zl[var] = sp.time_bound_multipliers[k].0;
            zu[var] = sp.time_bound_multipliers[k].1;
        }
    }
    for (ei, &(r, c)) in lay.event_rows.iter().enumerate() {
        if let Some(m) = s.event_multipliers.get(ei)
            && m.len() == c
        {
            lam[r..r + c].copy_from_slice(m);
        }
    }
    for (i, &(a, b)) in s
        .parameter_bound_multipliers
        .iter()
        .enumerate()
        .take(lay.num_parameters)
    {
        zl[lay.parameters + i] = a;
        zu[lay.parameters + i] = b;
    }
    for (ei, &(o, c)) in lay.event_variables.iter().enumerate() {
        if let Some(m) = s.event_variable_bound_multipliers.get(ei) {
            for (i, &(a, b)) in m.iter().enumerate().take(c) {
                zl[o + i] = a;
                zu[o + i] = b;
            }
        }
    }
    nlp.set_starting_multipliers(lam, zl, zu);
}
