//! Mesh refinement and convergence studies.
//!
//! Error estimate (after Betts, *Practical Methods for Optimal Control*,
//! §4.7): on each mesh interval the dynamics residual of the solution's
//! interpolant (cubic Hermite for Hermite–Simpson, quadratic for
//! trapezoidal) is integrated with composite Simpson's rule on 10
//! sub-intervals,
//!
//! ```text
//! ε_k,i = ∫_{t_k}^{t_k+1} | dx̃ᵢ/dt − fᵢ(t, x̃, ũ, z̃, p) | dt      (explicit)
//! ε_k,i = ∫_{t_k}^{t_k+1} | Fᵢ(t, x̃, dx̃/dt, ũ, z̃, p) | dt        (implicit)
//! η_k   = maxᵢ ε_k,i / (1 + maxₚ |xᵢ(p)|)
//! ```
//!
//! and [`refine`] splits every interval with η_k above the tolerance into
//! ⌈(η_k / tol)^{1/(order+1)}⌉ pieces (at least 2, at most `max_split`),
//! re-solving warm-started from the previous solution until max η ≤ tol.

use crate::error::{OcpError, Result};
use crate::guess::Guess;
use crate::mesh::Mesh;
use crate::problem::{DynamicsSpec, Problem};
use crate::solution::Solution;
use crate::solve::SolveOptions;
use serde::{Deserialize, Serialize};

/// Per phase, per mesh interval: the relative local error η_k.
pub fn error_estimate(problem: &Problem, sol: &Solution) -> Result<Vec<Vec<f64>>> {
    if sol.phases.len() != problem.phases.len() {
        return Err(OcpError::DimensionMismatch {
            location: format!("problem '{}'", problem.name),
            field: "solution phases".into(),
            expected: problem.phases.len(),
            got: sol.phases.len(),
        });
    }
    let np = problem.parameters.len();
    let mut out = Vec::new();
    for (pi, ph) in problem.phases.iter().enumerate() {
        let sp = &sol.phases[pi];
        let dims = ph.point_dims(np);
        let (func, implicit) = match ph.dynamics.as_ref() {
            Some(DynamicsSpec::Explicit(f, _)) => (f(dims), false),
            Some(DynamicsSpec::Implicit(f, _, _)) => (f(dims), true),
            None => {
                return Err(OcpError::Missing {
                    location: ph.location(),
                    field: "dynamics".into(),
                });
            }
        };
        let nx = dims.nx;
        let w: Vec<f64> = (0..nx)
            .map(|i| sp.states.iter().map(|x| x[i].abs()).fold(0.0, f64::max))
            .collect();
        let nodes: Vec<f64> = sp.node_points.iter().map(|&p| sp.time[p]).collect();
        let mut etas = Vec::with_capacity(nodes.len() - 1);
        let mut v = vec![0.0; dims.num_inputs()];
        let mut y = vec![0.0; nx];
        for k in 0..nodes.len() - 1 {
            let (a, b) = (nodes[k], nodes[k + 1]);
            let m = 10;
            let h = (b - a) / m as f64;
            let mut eps = vec![0.0; nx];
            if h > 0.0 {
                for j in 0..=m {
                    let t = a + h * j as f64;
                    // stay inside the interval for the interpolant
                    let tt = t.clamp(a + 1e-12 * (b - a), b - 1e-12 * (b - a));
                    let (x, xd) = sol.state_at(pi, tt);
                    let u = sol.control_at(pi, tt);
                    let z = sol.algebraic_at(pi, tt);
                    v[0] = tt;
                    v[dims.off_x()..dims.off_xd()].copy_from_slice(&x);
                    if implicit {
                        v[dims.off_xd()..dims.off_u()].copy_from_slice(&xd);
                    }
                    v[dims.off_u()..dims.off_z()].copy_from_slice(&u);
                    v[dims.off_z()..dims.off_p()].copy_from_slice(&z);
                    v[dims.off_p()..dims.off_dur()].copy_from_slice(&sol.parameters);
                    v[dims.off_dur()] = 1.0;
                    func.value(&v, &mut y);
                    let sw = if j == 0 || j == m {
                        1.0
                    } else if j % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    for i in 0..nx {
                        let r = if implicit { y[i] } else { xd[i] - y[i] };
                        eps[i] += sw * h / 3.0 * r.abs();
                    }
                }
            }
            let eta = (0..nx).map(|i| eps[i] / (1.0 + w[i])).fold(0.0, f64::max);
            etas.push(eta);
        }
        out.push(etas);
    }
    Ok(out)
}

/// Options of [`refine`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RefineOptions {
    /// Target max relative local error η.
    pub tolerance: f64,
    /// Maximum number of re-solves after the first solve.
    pub max_iterations: usize,
    /// Most pieces an interval is split into per iteration.
    pub max_split: usize,
    /// Stop refining once a phase would exceed this many intervals.
    pub max_intervals: usize,
    /// Warm-start each re-solve from the previous solution (primal +
    /// multipliers, `warm_start_init_point`, `mu_init = warm_mu_init`).
    pub warm_start: bool,
    /// Initial barrier parameter for warm starts.
    pub warm_mu_init: f64,
}

impl Default for RefineOptions {
    fn default() -> Self {
        RefineOptions {
            tolerance: 1e-6,
            max_iterations: 6,
            max_split: 4,
            max_intervals: 5000,
            warm_start: true,
            warm_mu_init: 1e-6,
        }
    }
}

/// One solve of a refinement loop or convergence study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeshStep {
    /// Intervals per phase.
    pub intervals: Vec<usize>,
    /// Objective.
    pub objective: f64,
    /// Max relative local error η over all intervals.
    pub max_error: f64,
    /// NLP iterations.
    pub iterations: usize,
    /// Solve wall time (s).
    pub solve_seconds: f64,
    /// NLP status.
    pub status: nlp_ipm::Status,
}

/// Result of [`refine`].
#[derive(Clone, Debug)]
pub struct RefineReport {
    /// One entry per solve.
    pub steps: Vec<MeshStep>,
    /// The last solution.
    pub solution: Solution,
    /// Its error estimate per phase and interval.
    pub errors: Vec<Vec<f64>>,
    /// True if max η ≤ tolerance at the end.
    pub converged: bool,
}

fn warm_options(opts: &SolveOptions, r: &RefineOptions) -> SolveOptions {
    let mut o = opts.clone();
    if r.warm_start {
        o.nlp.warm_start_init_point = true;
        o.nlp.mu_init = r.warm_mu_init;
    }
    o
}

fn step_of(sol: &Solution, errors: &[Vec<f64>]) -> MeshStep {
    MeshStep {
        intervals: sol.phases.iter().map(|p| p.mesh.num_intervals()).collect(),
        objective: sol.objective,
        max_error: errors.iter().flatten().copied().fold(0.0, f64::max),
        iterations: sol.iterations,
        solve_seconds: sol.solve_seconds,
        status: sol.status,
    }
}

/// Solve on the phases' meshes, then refine until the error estimate is
/// below `ropts.tolerance` (or the limits are reached).
pub fn refine(
    problem: &Problem,
    guess: &Guess,
    opts: &SolveOptions,
    ropts: &RefineOptions,
) -> Result<RefineReport> {
    if ropts.tolerance.is_nan() || ropts.tolerance <= 0.0 || ropts.max_split < 2 {
        return Err(OcpError::InvalidOption {
            field: "RefineOptions".into(),
            value: format!(
                "tolerance {}, max_split {}",
                ropts.tolerance, ropts.max_split
            ),
            expected: "tolerance > 0 and max_split >= 2".into(),
        });
    }
    let order = opts.transcription.scheme().order() as f64;
    let mut meshes = problem.meshes();
    let mut sol = problem.solve_on(&meshes, guess, opts)?;
    let mut errors = error_estimate(problem, &sol)?;
    let mut steps = vec![step_of(&sol, &errors)];
    for _ in 0..ropts.max_iterations {
        if steps.last().expect("one step").max_error <= ropts.tolerance {
            break;
        }
        let mut changed = false;
        let mut new_meshes = Vec::new();
        for (mesh, err) in meshes.iter().zip(&errors) {
            let splits: Vec<usize> = err
                .iter()
                .map(|&e| {
                    if e > ropts.tolerance {
                        ((e / ropts.tolerance).powf(1.0 / (order + 1.0)).ceil() as usize)
                            .clamp(2, ropts.max_split)
                    } else {
                        1
                    }
                })
                .collect();
            let m = mesh.refined(&splits);
            if m.num_intervals() > ropts.max_intervals {
                new_meshes.push(mesh.clone());
            } else {
                changed |= m.num_intervals() != mesh.num_intervals();
                new_meshes.push(m);
            }
        }
        if !changed {
            break;
        }
        meshes = new_meshes;
        let g = if ropts.warm_start {
            Guess::Solution(Box::new(sol.clone()))
        } else {
            guess.clone()
        };
        sol = problem.solve_on(&meshes, &g, &warm_options(opts, ropts))?;
        errors = error_estimate(problem, &sol)?;
        steps.push(step_of(&sol, &errors));
    }
    let converged = steps.last().expect("one step").max_error <= ropts.tolerance;
    Ok(RefineReport {
        steps,
        solution: sol,
        errors,
        converged,
    })
}

/// Options of [`continuation`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ContinuationOptions {
    /// Stop once the measured objective changes by less than this relative
    /// amount between two successive meshes (`|ΔJ| / |J|`); 0 never stops
    /// early.
    pub objective_tolerance: f64,
    /// Solve every mesh of the schedule, whatever the change.
    pub solve_all: bool,
    /// Stop at the first solve that does not end in success or an
    /// acceptable point (its solution is the last one returned).
    pub stop_on_failure: bool,
    /// Warm-start each solve after the first from the previous solution
    /// (`mu_init = warm_mu_init`; primal–dual warm start when the previous
    /// solution has the same transcription); otherwise every mesh starts
    /// from the guess with the given options.
    pub warm_start: bool,
    /// Initial barrier parameter of warm starts.
    pub warm_mu_init: f64,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            objective_tolerance: 0.0,
            solve_all: true,
            stop_on_failure: false,
            warm_start: true,
            warm_mu_init: 1e-6,
        }
    }
}

/// One solve of a [`continuation`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContinuationStep {
    /// Index of the mesh in the schedule.
    pub mesh: usize,
    /// Intervals per phase.
    pub intervals: Vec<usize>,
    /// The measured objective of the solution.
    pub objective: f64,
    /// `|J − J_prev| / |J|` against the previous mesh (`None` on the first).
    pub relative_change: Option<f64>,
    /// NLP status.
    pub status: nlp_ipm::Status,
    /// NLP iterations.
    pub iterations: usize,
    /// Wall time of the solve, transcription included (s).
    pub seconds: f64,
}

/// A mesh continuation: solve on `schedule[0]` from `guess` (or, when
/// `warm` is given, warm-started from it), then on each following mesh set
/// warm-started from the previous solution (see
/// [`ContinuationOptions::warm_start`]). `measure` gives the objective that
/// the stopping test compares (e.g. an unscaled cost); `on_solve` sees each
/// solution as it is found. Returns one [`ContinuationStep`] per solve and
/// the last solution.
#[allow(clippy::too_many_arguments)] // the problem, its schedule and start, and the two callbacks
pub fn continuation(
    problem: &Problem,
    schedule: &[Vec<Mesh>],
    guess: &Guess,
    warm: Option<&Solution>,
    opts: &SolveOptions,
    copts: &ContinuationOptions,
    measure: impl Fn(&Solution) -> f64,
    mut on_solve: impl FnMut(&Solution) -> Result<()>,
) -> Result<(Vec<ContinuationStep>, Solution)> {
    if schedule.is_empty() {
        return Err(OcpError::InvalidOption {
            field: "continuation schedule".into(),
            value: "[]".into(),
            expected: "at least one mesh".into(),
        });
    }
    let mut steps: Vec<ContinuationStep> = Vec::new();
    let mut prev: Option<Solution> = warm.cloned();
    let mut last: Option<Solution> = None;
    for (k, meshes) in schedule.iter().enumerate() {
        let mut o = opts.clone();
        let g = match (&prev, copts.warm_start) {
            (Some(s), true) => {
                o.nlp.mu_init = copts.warm_mu_init;
                o.nlp.warm_start_init_point = s.transcription == opts.transcription;
                Guess::Solution(Box::new(s.clone()))
            }
            _ => guess.clone(),
        };
        let t0 = std::time::Instant::now();
        let sol = problem.solve_on(meshes, &g, &o)?;
        let seconds = t0.elapsed().as_secs_f64();
        on_solve(&sol)?;
        let j = measure(&sol);
        let rel = steps
            .last()
            .filter(|h| h.status.is_success())
            .map(|h| (j - h.objective).abs() / j.abs().max(1e-300));
        steps.push(ContinuationStep {
            mesh: k,
            intervals: meshes.iter().map(Mesh::num_intervals).collect(),
            objective: j,
            relative_change: rel,
            status: sol.status,
            iterations: sol.iterations,
            seconds,
        });
        let ok = sol.status.is_success();
        if !ok && copts.stop_on_failure {
            last = Some(sol);
            break;
        }
        let converged = rel.is_some_and(|r| r < copts.objective_tolerance);
        let stop = converged && !copts.solve_all && k + 1 < schedule.len();
        if stop {
            last = Some(sol);
            break;
        }
        prev = Some(sol.clone());
        last = Some(sol);
    }
    Ok((steps, last.expect("the schedule is not empty")))
}

/// Solve on uniform meshes with `intervals[j]` intervals per phase, in
/// order; each solve after the first is warm-started from the previous
/// one if `warm_start`. Returns one [`MeshStep`] per mesh.
pub fn convergence_study(
    problem: &Problem,
    intervals: &[usize],
    guess: &Guess,
    opts: &SolveOptions,
    warm_start: bool,
) -> Result<Vec<MeshStep>> {
    let schedule: Vec<Vec<Mesh>> = intervals
        .iter()
        .map(|&n| {
            (0..problem.phases.len())
                .map(|_| Mesh::uniform(n))
                .collect::<Result<_>>()
        })
        .collect::<Result<_>>()?;
    let copts = ContinuationOptions {
        warm_start,
        warm_mu_init: RefineOptions::default().warm_mu_init,
        ..Default::default()
    };
    let mut rows = Vec::new();
    if schedule.is_empty() {
        return Ok(rows);
    }
    continuation(
        problem,
        &schedule,
        guess,
        None,
        opts,
        &copts,
        |s| s.objective,
        |sol| {
            let errors = error_estimate(problem, sol)?;
            rows.push(step_of(sol, &errors));
            Ok(())
        },
    )?;
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problems::{brachistochrone, cli::example_options};
    use crate::transcription::TranscriptionKind;

    fn schedule(problem: &Problem, ns: &[usize]) -> Vec<Vec<Mesh>> {
        ns.iter()
            .map(|&n| {
                (0..problem.phases.len())
                    .map(|_| Mesh::uniform(n).unwrap())
                    .collect()
            })
            .collect()
    }

    /// The continuation stops once the measured objective settles, solves
    /// every mesh with `solve_all`, and reports the relative changes.
    #[test]
    fn continuation_stops_when_the_objective_settles() {
        let inst = brachistochrone(10).unwrap();
        let opts = example_options(TranscriptionKind::Trapezoidal, 0);
        let sched = schedule(&inst.problem, &[10, 20, 40, 80]);
        let run = |copts: &ContinuationOptions| {
            let mut seen = 0;
            let (steps, last) = continuation(
                &inst.problem,
                &sched,
                &inst.guess,
                None,
                &opts,
                copts,
                |s| s.objective,
                |_| {
                    seen += 1;
                    Ok(())
                },
            )
            .unwrap();
            assert_eq!(seen, steps.len());
            assert_eq!(last.objective, steps.last().unwrap().objective);
            steps
        };
        let all = run(&ContinuationOptions::default());
        assert_eq!(all.len(), 4);
        assert!(all[0].relative_change.is_none());
        let r1 = all[1].relative_change.unwrap();
        let expect = (all[1].objective - all[0].objective).abs() / all[1].objective.abs();
        assert_eq!(r1, expect);
        assert_eq!(all[2].intervals, vec![40]);
        // a tolerance between the 2nd and 3rd changes stops after the 3rd
        let (c2, c3) = (r1, all[2].relative_change.unwrap());
        assert!(c3 < c2);
        let stop = run(&ContinuationOptions {
            objective_tolerance: 0.5 * (c2 + c3),
            solve_all: false,
            ..Default::default()
        });
        assert_eq!(stop.len(), 3);
        assert!(
            continuation(
                &inst.problem,
                &[],
                &inst.guess,
                None,
                &opts,
                &ContinuationOptions::default(),
                |s| s.objective,
                |_| Ok(()),
            )
            .is_err()
        );
    }
}
