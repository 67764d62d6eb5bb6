//! The four-phase (double-support) study of the crate README (not a test):
//!
//! ```sh
//! cargo run --release -p crutch-model --example four_phase_study -- [N] [STEPS] [T_DS_MAX] [TAU_MAX] [T_SS_MAX]
//! ```
//!
//! 1. The keep-both admissible approach cone (`impact::keep_both_cone`) at
//!    the strike poses of the two-phase optimum and over a grid of poses
//!    (σ ∈ ±40°, φ ∈ [−40°, 20°], θ ∈ ±40°, 5° steps).
//! 2. Zero-force states of the double supports: at each leg angle θ, the
//!    (θ̇², τ) for which the opening (or touching) contact carries no force.
//! 3. A continuation of the four-phase style on N intervals per
//!    single-support phase (default 10; double support N/4, at least 5).
//!    `STEPS` is a comma-separated list of `TOL[@CLOSURE][:TAU_MAX]`: the
//!    touchdown-speed tolerance [m/s], the cycle-closure tolerance and a
//!    step-specific shoulder-moment bound [N m]. Each step starts from the
//!    previous solution, and the list stops at the first failure. It prints
//!    a markdown table and the post-checks.
//!
//! `T_DS_MAX`, `TAU_MAX` and `T_SS_MAX` replace the upper bounds of the
//! double-support durations (1 s), of |τ| (200 N m) and of the
//! single-support durations (2 s).
//!
//! Environment switches:
//! - start of the first step: `BUILT=1` assembles the guess from two solved
//!   double supports (`DS1_TH`, `DS1_THD`, `DS2_TH`, `DS2_THD`: end angle
//!   [deg] and rate of their guesses; `T1`, `T3`: single-support durations);
//!   `COLD=1` uses the style's key-pose guess; otherwise the guess is the
//!   two-phase optimum;
//! - solver and problem: `ADAPTIVE=1` (adaptive μ), `MAXIT`, `KB=1` (the
//!   keep-both impact touchdown), `GUESS_DS` (double-support guess
//!   duration), `CLOSURE` (cycle-closure tolerance for all steps), `SS_MIN`
//!   (lower single-support duration bound);
//! - output: `DIAG=1` lists the largest violations after a failure;
//!   `SCAN_STEPS=1` scans the zero-force states over (L1, L2); `SUB=1`
//!   solves the first double support alone instead (`SUB2=1`: the second;
//!   `SUB_TH`, `SUB_THD`, `SUB_T0`, `SUB_T`: guess and duration bound).
use std::sync::Arc;

use crutch_model::config::RunConfig;
use crutch_model::gait::{SolveSettings, solve_gait, solve_gait_from, style_options_from};
use crutch_model::impact::keep_both_cone;
use crutch_model::model::{Contact, CrutchModel};
use crutch_model::styles::{FourPhase, GaitStyle, TwoPhase};

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(10);
    // steps "TOL[@CLOSURE][:TAU_MAX]": touchdown speed tolerance, cycle
    // closure tolerance, a step-specific shoulder-moment bound
    let steps: Vec<(f64, Option<f64>, Option<f64>)> = args
        .next()
        .unwrap_or_else(|| "1.0,0.5,0.35,0.25,0.15,0.1,0.05,0.02,0.01,0".into())
        .split(',')
        .map(|t| {
            let mut it = t.split(':');
            let head = it.next().expect("step: TOL[@CLOSURE][:TAU_MAX]");
            let tau = it.next().map(|v| v.parse().expect("step: TAU_MAX"));
            let mut h = head.split('@');
            let tol = h.next().and_then(|v| v.parse().ok()).expect("step: TOL");
            let closure = h.next().map(|v| v.parse().expect("step: CLOSURE"));
            (tol, closure, tau)
        })
        .collect();
    let ds_max: Option<f64> = args
        .next()
        .map(|s| s.parse().expect("T_DS_MAX: a duration in s"));
    let tau_max: Option<f64> = args
        .next()
        .map(|s| s.parse().expect("TAU_MAX: a moment in N m"));
    let ss_max: Option<f64> = args
        .next()
        .map(|s| s.parse().expect("T_SS_MAX: a duration in s"));
    let mut cfg = RunConfig::default();
    if let Some(t) = ds_max {
        cfg.gait.bounds.double_support_s[1] = t;
    }
    if let Some(t) = tau_max {
        cfg.gait.bounds.tau_nm = [-t, t];
    }
    if let Some(t) = ss_max {
        cfg.gait.bounds.single_support_s[1] = t;
    }
    if let Ok(t) = std::env::var("SS_MIN") {
        cfg.gait.bounds.single_support_s[0] = t.parse().expect("SS_MIN");
    }
    let model = Arc::new(CrutchModel::new(&cfg.model).expect("default parameters"));
    let mut opts = style_options_from(&cfg);
    opts.intervals = n;
    opts.double_support_intervals = std::env::var("NDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or((n / 4).max(5));
    let mut settings = SolveSettings {
        schedule: vec![n],
        ..SolveSettings::from_config(&cfg)
    };
    settings.nlp.print_level = 0;
    if std::env::var("ADAPTIVE").is_ok() {
        settings.nlp.mu_strategy = nlp_ipm::MuStrategy::Adaptive;
    }
    if let Ok(it) = std::env::var("MAXIT") {
        settings.nlp.max_iter = it.parse().expect("MAXIT");
    }
    let two = TwoPhase
        .build(model.clone(), &opts)
        .expect("two-phase problem");
    let r2 = solve_gait(two, &settings).expect("two-phase solve");
    println!(
        "two-phase optimum, N = {n}: {:?}, J = {:.2}, T = {:.3?} s, L = {:.3?} m",
        r2.status, r2.metrics.objective, r2.metrics.phase_durations_s, r2.metrics.step_lengths_m
    );
    println!("\n## keep-both approach cone at the two-phase strike poses");
    for (k, (new, old)) in [
        (0usize, (Contact::Tip, Contact::Foot)),
        (1, (Contact::Foot, Contact::Tip)),
    ] {
        let ph = &r2.solution.phases[k];
        let last = ph.tau.len() - 1;
        let (q, v) =
            r2.gait.phases[k]
                .layout
                .q_v(&model, &ph.states[last], &r2.solution.parameters);
        let c = keep_both_cone(&model, &q, new, old).expect("regular pose");
        let w = model.contact_velocity(new, &q, &v);
        println!(
            "- {new:?} strike: approach velocity ({:.3}, {:.3}) m/s; Λ_new,y = a·w, a = ({:.1}, {:.1}); Λ_old,y = b·w, b = ({:.1}, {:.1}) N s/(m/s); cone width {:.2}° {:?}",
            w[0],
            w[1],
            c.new_normal_per_velocity[0],
            c.new_normal_per_velocity[1],
            c.old_normal_per_velocity[0],
            c.old_normal_per_velocity[1],
            c.width_deg,
            c.range_deg
        );
    }
    println!("\n## lift-off from double support: the state with the opening contact's force zero");
    let (l1, l2) = (r2.metrics.step_lengths_m[0], r2.metrics.step_lengths_m[1]);
    for (name, foot, tip, mode, open) in [
        (
            "DS1 (feet at 0, tips at L1; feet open)",
            0.0,
            l1,
            1.0,
            Contact::Foot,
        ),
        (
            "DS1 (feet at 0, tips at L1; tip force zero: soft touchdown)",
            0.0,
            l1,
            1.0,
            Contact::Tip,
        ),
        (
            "DS2 (tips at L1, feet at L1+L2; tips open)",
            l1 + l2,
            l1,
            -1.0,
            Contact::Tip,
        ),
        (
            "DS2 (tips at L1, feet at L1+L2; foot force zero: soft touchdown)",
            l1 + l2,
            l1,
            -1.0,
            Contact::Foot,
        ),
    ] {
        println!("- {name}: θ [deg] → (θ̇² [rad²/s²], τ [N m]) with λ_open = 0");
        let mut line = String::new();
        for k in -9..=9 {
            let th = f64::from(k * 5).to_radians();
            if let Some((w2, tau, _)) = zero_force_state(&model, th, foot, tip, mode, open) {
                line.push_str(&format!(" {}:({w2:.1}, {tau:.0})", k * 5));
            }
        }
        println!("  {line}");
    }
    if std::env::var("SUB").is_ok() {
        ds1_subproblem(&model, &cfg, &settings, l1, l2, n);
        return;
    }
    if std::env::var("SCAN_STEPS").is_ok() {
        let mu = model.params.friction_coefficient;
        let tau_max = cfg.gait.bounds.tau_nm[1];
        println!(
            "\n## zero-force states over step lengths (θ̇² ≥ 0, |τ| ≤ {tau_max} N m, other contact unilateral and in its friction cone μ = {mu})"
        );
        for (name, ds1, open) in [
            ("DS1 soft touchdown (tip force 0)", true, Contact::Tip),
            ("DS1 lift-off (foot force 0)", true, Contact::Foot),
            ("DS2 soft touchdown (foot force 0)", false, Contact::Foot),
            ("DS2 lift-off (tip force 0)", false, Contact::Tip),
        ] {
            let (mut ok_pairs, mut pairs) = (0, 0);
            let mut example = None;
            for i in 0..=20 {
                let l1 = 0.2 + 0.05 * f64::from(i);
                for j in 0..=16 {
                    let l2 = 0.2 + 0.05 * f64::from(j);
                    let (foot, tip, mode) = if ds1 {
                        (0.0, l1, 1.0)
                    } else {
                        (l1 + l2, l1, -1.0)
                    };
                    pairs += 1;
                    let mut found = false;
                    for k in -90..=90 {
                        let th = f64::from(k).to_radians() * 0.5;
                        if let Some((w2, tau, other)) =
                            zero_force_state(&model, th, foot, tip, mode, open)
                            && w2 >= 0.0
                            && tau.abs() <= tau_max
                            && other[1] >= 0.0
                            && other[0].abs() <= mu * other[1]
                        {
                            found = true;
                            example.get_or_insert((l1, l2, f64::from(k) * 0.5, w2, tau));
                        }
                    }
                    ok_pairs += usize::from(found);
                }
            }
            println!(
                "- {name}: a zero-force state exists for {ok_pairs} of {pairs} (L1, L2) pairs on [0.2, 1.2] × [0.2, 1.0] m; first example (L1, L2, θ°, θ̇², τ) = {example:?}"
            );
        }
    }
    println!("\n## keep-both approach cone over the pose grid");
    for (new, old) in [(Contact::Tip, Contact::Foot), (Contact::Foot, Contact::Tip)] {
        let (mut empty, mut total, mut widest) = (0usize, 0usize, (0.0f64, [0i32; 3]));
        for s in (-40..=40).step_by(5) {
            for p in (-40..=20).step_by(5) {
                for t in (-40..=40).step_by(5) {
                    let q = [
                        0.0,
                        1.0,
                        f64::from(s).to_radians(),
                        f64::from(p).to_radians(),
                        f64::from(t).to_radians(),
                    ];
                    let Some(c) = keep_both_cone(&model, &q, new, old) else {
                        continue;
                    };
                    total += 1;
                    if c.width_deg == 0.0 {
                        empty += 1;
                    }
                    if c.width_deg > widest.0 {
                        widest = (c.width_deg, [s, p, t]);
                    }
                }
            }
        }
        println!(
            "- {new:?} strike: cone empty at {empty} of {total} poses; widest {:.2}° at (σ, φ, θ) = {:?}°",
            widest.0, widest.1
        );
    }
    println!(
        "\n## four-phase, soft touchdowns: continuation on the touchdown speed tolerance (N = {n}, T2, T4 in {:?} s, T1, T3 in {:?} s, tau in {:?} N m)",
        cfg.gait.bounds.double_support_s, cfg.gait.bounds.single_support_s, cfg.gait.bounds.tau_nm
    );
    println!(
        "| tolerance [m/s] | status | J | T1 | T2 | T3 | T4 [s] | L1 | L2 [m] | peak τ [N m] | iterations |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let mut prev: Option<ocp_core::Solution> = None;
    for (t, closure, tau) in steps {
        let mut o = opts.clone();
        o.touchdown_speed_tolerance_m_per_s = t;
        if let Some(c) = closure {
            o.cycle_closure_tolerance = c;
        }
        if let Some(tau) = tau {
            o.bounds.tau_nm = [-tau, tau];
        }
        if let Ok(k) = std::env::var("CLOSURE") {
            o.cycle_closure_tolerance = k.parse().expect("CLOSURE");
        }
        if std::env::var("KB").is_ok() {
            o.touchdown = crutch_model::config::TouchdownKind::KeepBothImpact;
        }
        if let Ok(g) = std::env::var("GUESS_DS") {
            o.guess_double_support_s = g.parse().expect("GUESS_DS");
        }
        let mut gp = FourPhase
            .build(model.clone(), &o)
            .expect("four-phase problem");
        if prev.is_none() && std::env::var("BUILT").is_ok() {
            use crutch_model::model::Phase;
            use crutch_model::styles::four_phase::{DoubleSupportGuess, double_support_alone};
            let env = |k: &str, d: f64| {
                std::env::var(k)
                    .ok()
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(d)
            };
            let solve_ds = |phase, th: f64, thd: f64| {
                let (pb, g) = double_support_alone(
                    &model,
                    &o.bounds,
                    phase,
                    l1,
                    l2,
                    o.double_support_intervals,
                    o.bounds.double_support_s[1],
                    DoubleSupportGuess {
                        theta_end_rad: th.to_radians(),
                        thetad_rad_per_s: thd,
                        duration_s: 0.15,
                    },
                )
                .expect("double support problem");
                let so = ocp_core::SolveOptions {
                    transcription: settings.transcription,
                    nlp: settings.nlp.clone(),
                };
                let s = pb.solve(&ocp_core::Guess::Given(g), &so).expect("solve");
                println!(
                    "    {phase:?} alone: {:?}, T = {:.3} s",
                    s.status, s.phases[0].duration
                );
                s
            };
            let d1 = solve_ds(
                Phase::DoubleSupport1,
                env("DS1_TH", -5.0),
                env("DS1_THD", -2.0),
            );
            let d2 = solve_ds(
                Phase::DoubleSupport2,
                env("DS2_TH", 5.0),
                env("DS2_THD", 0.5),
            );
            FourPhase::guess_from_double_supports(
                &mut gp,
                &d1,
                &d2,
                env("T1", 0.8),
                env("T3", 0.6),
                [0.0, (-5.0f64).to_radians(), 0.0],
                [0.0, (-30.0f64).to_radians(), 0.0],
            );
        } else if prev.is_none() && std::env::var("COLD").is_err() {
            FourPhase::guess_from_two_phase(
                &mut gp,
                &r2.gait,
                &r2.solution,
                o.guess_double_support_s,
            );
        }
        let r = solve_gait_from(gp, &settings, prev.as_ref()).expect("four-phase solve");
        let d = &r.metrics.phase_durations_s;
        println!(
            "| {t}{}{} | {:?} | {:.1} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.1} | {} |",
            closure.map_or(String::new(), |v| format!(" (closure {v})")),
            tau.map_or(String::new(), |v| format!(" (τ ≤ {v})")),
            r.status,
            r.metrics.objective,
            d[0],
            d[1],
            d[2],
            d[3],
            r.metrics.step_lengths_m[0],
            r.metrics.step_lengths_m[1],
            r.metrics.peak_shoulder_moment_nm,
            r.iterations
        );
        if !r.success() {
            if std::env::var("DIAG").is_ok() {
                violations(&r, &settings);
            }
            break;
        }
        println!(
            "    checks: all {} | λy {} (min {:.2e}) | clearance {} ({:.2e}) | drift {} {:?} | W–E {} ({:.2e}) | impacts {:?}",
            r.checks.all_passed,
            r.checks.lambda_y_passed,
            r.checks.min_lambda_y_n,
            r.checks.clearance_passed,
            r.checks.min_clearance_m,
            r.checks.drift_passed,
            r.checks
                .drift
                .iter()
                .map(|d| (d.max_position_m, d.max_velocity_m_per_s))
                .collect::<Vec<_>>(),
            r.checks.work_energy_passed,
            r.checks.work_energy_residual,
            r.checks
                .impacts
                .iter()
                .map(|i| (i.passed, i.touchdown_speed_m_per_s, i.keep_both_cone_deg))
                .collect::<Vec<_>>()
        );
        prev = Some(r.solution);
    }
}

/// The largest constraint violations at the last iterate of a failed solve.
fn violations(r: &crutch_model::gait::GaitResult, settings: &SolveSettings) {
    let meshes = r.gait.problem.meshes();
    let nlp = r
        .gait
        .problem
        .transcribe(
            &meshes,
            settings.transcription,
            &ocp_core::Guess::Solution(Box::new(r.solution.clone())),
        )
        .expect("transcription");
    print_violations(&nlp, 25);
}

/// The `count` largest constraint violations of `nlp` at its starting point.
fn print_violations(nlp: &ocp_core::OcpNlp, count: usize) {
    use nlp_ipm::NlpProblem;
    let (nv, m) = (nlp.num_variables(), nlp.num_constraints());
    let mut x = vec![0.0; nv];
    nlp.initial_point(&mut x);
    let mut g = vec![0.0; m];
    nlp.constraints(&x, &mut g);
    let (mut gl, mut gu) = (vec![0.0; m], vec![0.0; m]);
    nlp.constraint_bounds(&mut gl, &mut gu);
    let mut v: Vec<(f64, usize)> = (0..m)
        .map(|j| ((gl[j] - g[j]).max(g[j] - gu[j]).max(0.0), j))
        .collect();
    v.sort_by(|a, b| b.0.total_cmp(&a.0));
    for &(e, j) in v.iter().take(count) {
        println!(
            "    violation {e:10.3e}: g = {:10.3e} in [{:.3e}, {:.3e}] {}",
            g[j],
            gl[j],
            gu[j],
            nlp.describe_constraint(j)
        );
    }
}

/// In a double support at leg angle `th`, the (θ̇², τ) for which the
/// `open` contact's force vanishes (two equations, affine in θ̇² and τ), and
/// the other contact's force [N] there. `None` if the four-bar does not
/// close.
fn zero_force_state(
    m: &CrutchModel,
    th: f64,
    foot: f64,
    tip: f64,
    mode: f64,
    open: Contact,
) -> Option<(f64, f64, [f64; 2])> {
    let (q, h2) = m.four_bar_pose(th, [foot, 0.0], [tip, 0.0], mode);
    if h2.is_nan() || h2 <= 1e-4 {
        return None;
    }
    // λ_open as a function of (θ̇², τ): solve the 5 EOM for (θ̈, λ_F, λ_T)
    let lam = |w2: f64, tau: f64| -> [f64; 4] {
        let v = m.four_bar_velocity(&q, w2.sqrt());
        let contacts = [Contact::Foot, Contact::Tip];
        let res = |z: &[f64; 5]| {
            let acc = m.four_bar_acceleration(&q, &v, z[0]);
            m.eom_residual(&q, &v, &acc, tau, &contacts, &z[1..])
        };
        let r0 = res(&[0.0; 5]);
        let mut a = vec![0.0; 25];
        for j in 0..5 {
            let mut e = [0.0; 5];
            e[j] = 1.0;
            let r = res(&e);
            for i in 0..5 {
                a[i * 5 + j] = r[i] - r0[i];
            }
        }
        let mut b: Vec<f64> = r0.iter().map(|x| -x).collect();
        crutch_model::linalg::solve_dense(5, &mut a, &mut b).expect("regular four-bar");
        let k = if open == Contact::Foot { 1 } else { 3 };
        [b[k], b[k + 1], b[4 - k], b[5 - k]]
    };
    let l00 = lam(0.0, 0.0);
    let l10 = lam(1.0, 0.0);
    let l01 = lam(0.0, 1.0);
    let j = [
        [l10[0] - l00[0], l01[0] - l00[0]],
        [l10[1] - l00[1], l01[1] - l00[1]],
    ];
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    let w2 = (-l00[0] * j[1][1] + l00[1] * j[0][1]) / det;
    let tau = (-j[0][0] * l00[1] + j[1][0] * l00[0]) / det;
    if w2.is_nan() || w2 < 0.0 {
        return Some((w2, tau, [f64::NAN; 2]));
    }
    let l = lam(w2, tau);
    Some((w2, tau, [l[2], l[3]]))
}

/// The first double support alone: feet at 0, tips at L1 (fixed), free
/// initial state with the tip force zero (soft touchdown) and the foot force
/// zero at the end (lift-off); minimise ∫τ². Feasible iff a double support
/// can be entered softly and left by a lift-off.
fn ds1_subproblem(
    model: &Arc<CrutchModel>,
    cfg: &RunConfig,
    settings: &SolveSettings,
    l1: f64,
    l2: f64,
    n: usize,
) {
    use crutch_model::model::Phase;
    use crutch_model::styles::four_phase::{DoubleSupportGuess, double_support_alone};
    let t_max: f64 = std::env::var("SUB_T")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3.0);
    let env = |k: &str, d: f64| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    let (pb, guess) = double_support_alone(
        model,
        &cfg.gait.bounds,
        if std::env::var("SUB2").is_ok() {
            Phase::DoubleSupport2
        } else {
            Phase::DoubleSupport1
        },
        l1,
        l2,
        n,
        t_max,
        DoubleSupportGuess {
            theta_end_rad: env("SUB_TH", -5.0).to_radians(),
            thetad_rad_per_s: env("SUB_THD", -2.0),
            duration_s: env("SUB_T0", 0.15),
        },
    )
    .expect("problem");
    let opts = ocp_core::SolveOptions {
        transcription: settings.transcription,
        nlp: settings.nlp.clone(),
    };
    let sol = pb
        .solve(&ocp_core::Guess::Given(guess), &opts)
        .expect("solve");
    {
        let nlp = pb
            .transcribe(
                &pb.meshes(),
                settings.transcription,
                &ocp_core::Guess::Solution(Box::new(sol.clone())),
            )
            .expect("transcription");
        print_violations(&nlp, 12);
    }
    let ph = &sol.phases[0];
    let last = ph.tau.len() - 1;
    println!(
        "DS1 alone (L1 = {l1:.3} m, T ≤ {t_max} s): {:?}, ∫τ² = {:.1}, T = {:.3} s, θ: {:.1}° → {:.1}°, θ̇: {:.2} → {:.2} rad/s, iterations {}",
        sol.status,
        ph.integrals[0],
        ph.duration,
        ph.states[0][0].to_degrees(),
        ph.states[last][0].to_degrees(),
        ph.states[0][1],
        ph.states[last][1],
        sol.iterations
    );
}
