//! Does double support survive when the phase sequence is not imposed?
//! The contact-implicit two-phase statement (not a test):
//!
//! ```sh
//! cargo run --release -p gaitopt-research --bin double_support_mpcc -- [N] [EPS_LIST] [SEED]
//! ```
//!
//! `N` intervals per phase (20; 0: the default run's mesh continuation
//! first, then all solves on its final mesh).
//!
//! The stance may load the crutch tips and the swing the feet, under
//! Scholtes-relaxed complementarity (`StyleOptions::contact_implicit_epsilon`,
//! `parts::PotentialContact`): a double support is then a stretch of a single
//! support in which the swinging contact rests on the floor and carries a
//! force, entered at rest and left at the strike event. The example solves
//! the spec's two-phase problem, then the contact-implicit one for each ε
//! of `EPS_LIST` (comma-separated, default `1e-1,1e-2,1e-3,1e-4,1e-6`),
//! each warm-started from the previous one, and prints J, the phase
//! durations and the double-support time (where the potential contact's
//! λy exceeds 1 % of the body weight).
//!
//! `SEED_FOUR=1` seeds the first solve with real double supports instead:
//! a four-phase solution (soft touchdowns, DS1 shoulder-flexed, DS2
//! extended) with the cycle closure relaxed (`cycle_closure_tolerance` 10,
//! so not periodic), reached by a touchdown-tolerance continuation from the
//! two-phase optimum; its ph1+ph2 become the stance and ph3+ph4 the swing.
//!
//! `TO_FOUR=1` splits the last solution at the start of each double support
//! into the four-phase style's phases and solves that problem from it.
//! `REFINE=40,80` re-solves the last ε on finer meshes.
//!
//! `FORCE_DS=d,β` imposes a double support: in both single supports the
//! potential contact must carry at least β m g over the last `d` seconds
//! (`λy ≥ β m g w(t)`, w a smooth step of 5 ms width), so the optimiser
//! has to find the cheapest gait that has one. `LIFT=step` makes
//! `TO_FOUR` use lift-offs by a moment step.
//!
//! `SEED` (a fraction, e.g. 0.2) seeds the first solve with a double
//! support: the potential contact's λy guess is 0.3 m g over that final
//! fraction of each single support (the trajectories stay the two-phase
//! optimum's), to see whether the optimiser keeps a double support when
//! it starts with one.
use std::sync::Arc;

use crutch_model::config::RunConfig;
use crutch_model::gait::{
    GaitResult, SolveSettings, solve_gait, solve_gait_from, style_options_from,
};
use crutch_model::model::CrutchModel;
use crutch_model::styles::{GaitStyle, TwoPhase};
use ocp_core::Trajectory;

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(20);
    let eps: Vec<f64> = args
        .next()
        .unwrap_or_else(|| "1e-1,1e-2,1e-3,1e-4,1e-6".into())
        .split(',')
        .map(|v| v.parse().expect("EPS_LIST: comma-separated numbers"))
        .collect();
    let seed: f64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(0.0);
    let cfg = RunConfig::default();
    let model = Arc::new(CrutchModel::new(&cfg.model).expect("default parameters"));
    let mut opts = style_options_from(&cfg);
    opts.intervals = n;
    let mut settings = SolveSettings {
        schedule: vec![n],
        ..SolveSettings::from_config(&cfg)
    };
    settings.nlp.print_level = 0;
    // N = 0: the default run's mesh continuation, then everything on its final mesh
    let two = if n == 0 {
        let s = SolveSettings {
            nlp: settings.nlp.clone(),
            ..SolveSettings::from_config(&cfg)
        };
        let o = style_options_from(&cfg);
        let r = solve_gait(TwoPhase.build(model.clone(), &o).expect("problem"), &s)
            .expect("two-phase solve");
        opts.intervals = r.intervals;
        settings.schedule = vec![r.intervals];
        r
    } else {
        solve_gait(
            TwoPhase.build(model.clone(), &opts).expect("problem"),
            &settings,
        )
        .expect("two-phase solve")
    };
    println!(
        "| statement | ε | status | J | T1 | T3 [s] | L1 | L2 [m] | double support in stance, swing [s] | peak λy of the potential contact [N] | W–E residual | iterations |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    row("two-phase (spec)", None, &two, &model);
    let mg = model.derived.m * model.derived.g;
    let mut prev: Option<ocp_core::Solution> = None;
    for &e in &eps {
        let mut o = opts.clone();
        o.contact_implicit_epsilon = Some(e);
        let mut gp = TwoPhase.build(model.clone(), &o).expect("problem");
        force_double_support(&mut gp, mg);
        if prev.is_none() && std::env::var("SEED_FOUR").is_ok() {
            let Some(four) = relaxed_four_phase(&model, &opts, &settings, &two) else {
                println!("no relaxed four-phase solution to seed from");
                return;
            };
            seed_from_four_phase(&mut gp, &four, &model);
        } else if prev.is_none() {
            // the two-phase optimum, with the potential contact's λ appended
            TwoPhase::contact_implicit_guess(&mut gp, &two.solution, seed, 0.3 * mg);
        }
        let r = solve_gait_from(gp, &settings, prev.as_ref()).expect("solve");
        row("contact-implicit", Some(e), &r, &model);
        prev = Some(r.solution);
    }
    // TO_FOUR=1: the last solution, if it has double supports, split into
    // the four-phase style's phases and solved as a four-phase problem
    if std::env::var("TO_FOUR").is_ok()
        && let Some(sol) = &prev
    {
        to_four_phase(&model, &opts, &settings, sol);
    }
    // REFINE="40,80": the last ε on finer meshes, each from the previous
    if let (Ok(list), Some(&e)) = (std::env::var("REFINE"), eps.last()) {
        for m in list
            .split(',')
            .map(|v| v.parse::<usize>().expect("REFINE: mesh sizes"))
        {
            let mut o = opts.clone();
            o.intervals = m;
            o.contact_implicit_epsilon = Some(e);
            let mut gp = TwoPhase.build(model.clone(), &o).expect("problem");
            force_double_support(&mut gp, mg);
            let mut s = settings.clone();
            s.schedule = vec![m];
            let r = solve_gait_from(gp, &s, prev.as_ref()).expect("solve");
            row(&format!("contact-implicit, N = {m}"), Some(e), &r, &model);
            prev = Some(r.solution);
        }
    }
}

/// `FORCE_DS=d,β`: the potential contact of each single support carries at
/// least β m g over the phase's last d seconds.
fn force_double_support(gp: &mut crutch_model::styles::GaitProblem, mg: f64) {
    let Ok(spec) = std::env::var("FORCE_DS") else {
        return;
    };
    let v: Vec<f64> = spec
        .split(',')
        .map(|x| x.parse().expect("FORCE_DS: d,β"))
        .collect();
    let (window_s, beta) = (v[0], v[1]);
    for k in 0..gp.phases.len() {
        let layout = gp.phases[k].layout.clone();
        if layout.potential.is_none() {
            continue;
        }
        let name = gp.problem.phases()[k].name().to_string();
        let param = gp
            .problem
            .parameters()
            .iter()
            .position(|p| p.name == format!("T {name} (copy)"))
            .expect("duration copy");
        let offset = layout.num_accels() + 2 * layout.contacts.len() + 1;
        gp.problem
            .phase_mut(k)
            .expect("phase")
            .add_scaled_path_constraint(
                "forced double support",
                ForcedLoad {
                    offset,
                    param,
                    window_s,
                    load_n: beta * mg,
                },
                vec![0.0],
                vec![f64::INFINITY],
                vec![mg],
            );
    }
}

/// `λy − load · w(t) ≥ 0`, `w = ½(1 + tanh((t − T + d)/5 ms))`.
struct ForcedLoad {
    offset: usize,
    param: usize,
    window_s: f64,
    load_n: f64,
}

impl ocp_core::PhaseFunction for ForcedLoad {
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<D: num_dual::DualNum<Primitive = f64> + Copy>(
        &self,
        a: &ocp_core::PointArgs<'_, D>,
        out: &mut [D],
    ) {
        let x = (a.t - a.p[self.param] + self.window_s) / 0.005;
        // flat beyond ±30 widths (avoids overflow in the derivatives)
        let w = if x.re() > 30.0 {
            D::one()
        } else if x.re() < -30.0 {
            D::zero()
        } else {
            x.tanh() * 0.5 + 0.5
        };
        out[0] = a.z[self.offset] - w * self.load_n;
    }
}

fn row(name: &str, eps: Option<f64>, r: &GaitResult, model: &CrutchModel) {
    let mg = model.derived.m * model.derived.g;
    // double-support time per phase as the run reports it (empty for the
    // spec's statement)
    let ds: Vec<f64> = if r.metrics.double_support_s.is_empty() {
        vec![0.0; 2]
    } else {
        r.metrics.double_support_s.clone()
    };
    let mut peak = [0.0f64; 2];
    for (k, ph) in r.solution.phases.iter().enumerate() {
        let layout = &r.gait.phases[k].layout;
        if layout.potential.is_none() {
            continue;
        }
        let off = layout.num_accels() + 2 * layout.contacts.len();
        let c = layout
            .potential
            .map(|p| p.contact)
            .unwrap_or(crutch_model::Contact::Tip);
        let (mut work, mut vmax, mut ymax) = (0.0, 0.0f64, 0.0f64);
        let mut prev_power = None;
        for i in 0..ph.tau.len() {
            let (q, v) = layout.q_v(model, &ph.states[i], &r.solution.parameters);
            let vp = model.contact_velocity(c, &q, &v);
            let (lx, ly0) = (ph.algebraics[i][off], ph.algebraics[i][off + 1]);
            let power = lx * vp[0] + ly0 * vp[1];
            if let Some((t0, p0)) = prev_power {
                work += 0.5 * (power + p0) * (ph.tau[i] - t0) * ph.duration;
            }
            prev_power = Some((ph.tau[i], power));
            if ly0 > 0.01 * mg {
                vmax = vmax.max(vp[0].hypot(vp[1]));
                ymax = ymax.max(model.contact_point(c, &q)[1].abs());
            }
        }
        println!(
            "    {}: work of the potential contact {work:.3} J; under load max speed {vmax:.2e} m/s, max height {ymax:.2e} m; ∫τ² = {:.1}",
            r.gait.phases[k].name, ph.integrals[0]
        );
        peak[k] = ph.algebraics.iter().map(|z| z[off + 1]).fold(0.0, f64::max);
    }
    let d = &r.metrics.phase_durations_s;
    let l = &r.metrics.step_lengths_m;
    println!(
        "| {name} | {} | {:?} | {:.2} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3}, {:.3} | {:.0}, {:.0} | {:.1e} | {} |",
        eps.map_or("-".into(), |e| format!("{e:.0e}")),
        r.status,
        r.metrics.objective,
        d[0],
        d[1],
        l[0],
        l[1],
        ds[0],
        ds[1],
        peak[0],
        peak[1],
        r.checks.work_energy_residual,
        r.iterations
    );
}

/// The four-phase style with soft touchdowns and the cycle closure relaxed
/// (not a gait: a seed with double supports), by a touchdown-tolerance
/// continuation 5 → 0 m/s from the two-phase optimum.
fn relaxed_four_phase(
    model: &Arc<CrutchModel>,
    opts: &crutch_model::styles::StyleOptions,
    settings: &SolveSettings,
    two: &GaitResult,
) -> Option<GaitResult> {
    use crutch_model::config::AssemblyMode;
    use crutch_model::styles::FourPhase;
    let mut prev: Option<ocp_core::Solution> = None;
    let mut last = None;
    for tol in [5.0, 3.0, 2.0, 1.0, 0.5, 0.2, 0.0] {
        let mut o = opts.clone();
        o.intervals = 10;
        o.double_support_intervals = 5;
        o.double_support_modes = [AssemblyMode::ShoulderFlexed, AssemblyMode::ShoulderExtended];
        o.cycle_closure_tolerance = 10.0;
        o.touchdown_speed_tolerance_m_per_s = tol;
        let mut gp = FourPhase.build(model.clone(), &o).ok()?;
        if prev.is_none() {
            let mut o2 = opts.clone();
            o2.intervals = 10;
            let mut s2 = settings.clone();
            s2.schedule = vec![10];
            let two10 = solve_gait(TwoPhase.build(model.clone(), &o2).ok()?, &s2).ok()?;
            FourPhase::guess_from_two_phase(&mut gp, &two10.gait, &two10.solution, 0.05);
        }
        let mut s4 = settings.clone();
        s4.schedule = vec![10];
        let r = solve_gait_from(gp, &s4, prev.as_ref()).ok()?;
        println!(
            "    seed: four-phase, touchdown tolerance {tol} m/s, closure relaxed: {:?}, J = {:.1}, T = {:.3?} s",
            r.status, r.metrics.objective, r.metrics.phase_durations_s
        );
        if !r.success() {
            return None;
        }
        prev = Some(r.solution.clone());
        last = Some(r);
    }
    let _ = two;
    last
}

/// Replace the guess of the contact-implicit two-phase problem `gp` by the
/// four-phase result `four`: stance = ph1 then ph2, swing = ph3 then ph4
/// (angles, rates, accelerations and both contact forces), zero impulses.
fn seed_from_four_phase(
    gp: &mut crutch_model::styles::GaitProblem,
    four: &GaitResult,
    model: &CrutchModel,
) {
    let s = &four.solution;
    let p = &s.parameters;
    let mut phases = Vec::new();
    for (a, b) in [(0usize, 1usize), (2, 3)] {
        let (mut times, mut xs, mut zs) = (Vec::new(), Vec::new(), Vec::new());
        let mut t0 = 0.0;
        for k in [a, b] {
            let ph = &s.phases[k];
            let layout = &four.gait.phases[k].layout;
            let nf = layout.contacts.len();
            for i in 0..ph.tau.len() {
                if k == b && i == 0 {
                    continue;
                }
                let (q, v) = layout.q_v(model, &ph.states[i], p);
                let acc = layout.accel(model, &q, &v, &ph.algebraics[i]);
                let lam = layout.lambdas(&ph.algebraics[i]);
                let mut z = vec![acc[2], acc[3], acc[4]];
                z.extend_from_slice(&lam[..2]);
                if nf == 2 {
                    z.extend_from_slice(&lam[2..4]);
                } else {
                    z.extend([0.0, 0.0]);
                }
                times.push(t0 + ph.tau[i] * ph.duration);
                xs.push(vec![q[2], q[3], q[4], v[2], v[3], v[4]]);
                zs.push(z);
            }
            t0 += ph.duration;
        }
        phases.push(ocp_core::PhaseGuess {
            initial_time: None,
            duration: Some(t0),
            states: Trajectory::Samples {
                times: times.clone(),
                values: xs,
            },
            controls: Trajectory::Samples {
                times: times.clone(),
                values: {
                    let mut u = Vec::new();
                    for k in [a, b] {
                        let ph = &s.phases[k];
                        for i in 0..ph.tau.len() {
                            if k == b && i == 0 {
                                continue;
                            }
                            u.push(ph.controls[i].clone());
                        }
                    }
                    u
                },
            },
            algebraics: Trajectory::Samples { times, values: zs },
        });
    }
    let d = &four.metrics.phase_durations_s;
    gp.guess.phases = phases;
    gp.guess.parameters = Some(vec![p[0], p[1], d[0] + d[1], d[2] + d[3]]);
    gp.guess.event_variables = vec![None; gp.problem.events().len()];
}

/// Split a contact-implicit two-phase solution with double supports at the
/// start of each double support (the first point from which the potential
/// contact carries more than 1 % of the body weight to the phase end) into
/// a four-phase guess, in the assembly modes of the double-support poses,
/// and solve the four-phase style from it.
fn to_four_phase(
    model: &Arc<CrutchModel>,
    opts: &crutch_model::styles::StyleOptions,
    settings: &SolveSettings,
    sol: &ocp_core::Solution,
) {
    use crutch_model::config::AssemblyMode;
    use crutch_model::model::Phase;
    use crutch_model::styles::parts::Formulation;
    use crutch_model::styles::{FourPhase, layout_of};
    let mg = model.derived.m * model.derived.g;
    let p = &sol.parameters;
    let mut guesses = Vec::new();
    let mut durations = Vec::new();
    let mut modes = [AssemblyMode::ShoulderFlexed; 2];
    for (k, (single, double)) in [
        (Phase::StanceOnFeet, Phase::DoubleSupport1),
        (Phase::SwingOnCrutches, Phase::DoubleSupport2),
    ]
    .into_iter()
    .enumerate()
    {
        let ph = &sol.phases[k];
        let mut ls = layout_of(single, Formulation::Partitioned);
        ls.potential = Some(crutch_model::styles::parts::Potential {
            contact: if k == 0 {
                crutch_model::Contact::Tip
            } else {
                crutch_model::Contact::Foot
            },
            epsilon: 0.0,
        });
        let off = ls.num_accels() + 2 * ls.contacts.len();
        let n = ph.tau.len();
        let mut start = n - 1;
        while start > 0 && ph.algebraics[start - 1][off + 1] > 0.01 * mg {
            start -= 1;
        }
        if start + 2 >= n {
            let profile: Vec<String> = ph
                .algebraics
                .iter()
                .map(|z| format!("{:.0}", z[off + 1]))
                .collect();
            println!(
                "    to four-phase: no double support up to the end of phase {k}; potential λy [N]: {}",
                profile.join(" ")
            );
            return;
        }
        let (q, _) = ls.q_v(model, &ph.states[start], p);
        modes[k] = if (q[2] - q[3]).sin() > 0.0 {
            AssemblyMode::ShoulderFlexed
        } else {
            AssemblyMode::ShoulderExtended
        };
        let mut ld = layout_of(double, Formulation::Partitioned);
        ld.assembly = modes[k];
        let t_split = ph.tau[start] * ph.duration;
        let (mut t_a, mut x_a, mut u_a, mut z_a) = (vec![], vec![], vec![], vec![]);
        let (mut t_b, mut x_b, mut u_b, mut z_b) = (vec![], vec![], vec![], vec![]);
        for i in 0..n {
            let t = ph.tau[i] * ph.duration;
            let z = &ph.algebraics[i];
            if i <= start {
                t_a.push(t);
                x_a.push(ph.states[i].clone());
                u_a.push(ph.controls[i].clone());
                // drop the potential contact's force in the single support
                z_a.push(z[..off].to_vec());
            }
            if i >= start {
                let (q, v) = ls.q_v(model, &ph.states[i], p);
                let a = ls.accel(model, &q, &v, z);
                t_b.push(t - t_split);
                x_b.push(ld.states_from(&q, &v));
                u_b.push(ph.controls[i].clone());
                z_b.push(ld.algebraics_from(&a, &z[off - 2..off + 2]));
            }
        }
        let g = |times: Vec<f64>, xs, us, zs| ocp_core::PhaseGuess {
            initial_time: None,
            duration: times.last().copied(),
            states: Trajectory::Samples {
                times: times.clone(),
                values: xs,
            },
            controls: Trajectory::Samples {
                times: times.clone(),
                values: us,
            },
            algebraics: Trajectory::Samples { times, values: zs },
        };
        durations.extend([t_split, ph.duration - t_split]);
        guesses.push(g(t_a, x_a, u_a, z_a));
        guesses.push(g(t_b, x_b, u_b, z_b));
    }
    let mut o = opts.clone();
    o.contact_implicit_epsilon = None;
    o.double_support_modes = modes;
    if std::env::var("LIFT").is_ok_and(|v| v == "step") {
        o.lift_off = crutch_model::config::LiftOffKind::MomentStep;
    }
    o.double_support_intervals = (opts.intervals / 2).max(5);
    let mut gp = FourPhase
        .build(model.clone(), &o)
        .expect("four-phase problem");
    gp.guess.phases = guesses;
    gp.guess.parameters = Some(vec![
        p[0],
        p[1],
        durations[0],
        durations[1],
        durations[2],
        durations[3],
    ]);
    let r = solve_gait(gp, settings).expect("four-phase solve");
    let d = &r.metrics.phase_durations_s;
    println!(
        "    four-phase from it ({modes:?}): {:?}, J = {:.2}, T = ({:.3}, {:.3}, {:.3}, {:.3}) s, L = {:.3?} m, W–E residual {:.1e}, checks {}, iterations {}",
        r.status,
        r.metrics.objective,
        d[0],
        d[1],
        d[2],
        d[3],
        r.metrics.step_lengths_m,
        r.checks.work_energy_residual,
        r.checks.all_passed,
        r.iterations
    );
}
