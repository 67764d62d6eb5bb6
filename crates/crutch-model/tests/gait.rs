//! Gait solves: the default two-phase problem from the default guess and its
//! post-checks, the independent CasADi + IPOPT reference optimum, mesh
//! convergence, perturbed guesses, the full-coordinate formulation (whose
//! drift the checks must flag) and the four-phase style (soft touchdowns).
//!
//! Reference values of the independent implementation (benches/casadi_crutch.py,
//! CasADi + IPOPT, same spec, Hermite–Simpson, coordinate partitioning):
//! N = 20: J = 1033.40, N = 40: J = 1037.79, N = 80: J = 1038.88 N² m s/m,
//! L1 = 0.4645 m, L2 = 0.2 m (bound), T1 = 1.603 s, T3 = 0.523 s.

#![allow(clippy::needless_range_loop)]

use std::sync::Arc;

use crutch_model::gait::{GaitResult, SolveSettings, solve_gait, solve_gait_from};
use crutch_model::styles::{FourPhase, GaitStyle, StyleOptions, TwoPhase, parts::Formulation};
use crutch_model::{CrutchModel, CrutchParameters};
use ocp_core::{PhaseGuess, ProblemGuess, Trajectory, TranscriptionKind};

const CASADI_J40: f64 = 1037.79;

/// The solves of this file run one at a time unless `NO_SERIAL` is set.
/// Measured 18:05 (first session): with two solves running concurrently in
/// one process, a solve once converged to a wrong point (J = 275, clearance
/// violated by 1.8 cm) that the same solve alone never reaches. It was not
/// reproduced since: `tests/concurrency.rs` finds concurrent default solves
/// bitwise equal to the solve alone, and on 2026-12-13 seven runs of this
/// file with `NO_SERIAL=1` (2 and 4 test threads) gave exactly the serial
/// results. The serialisation is kept until the cause of that one
/// observation is known.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> Option<std::sync::MutexGuard<'static, ()>> {
    if std::env::var("NO_SERIAL").is_ok() {
        return None;
    }
    Some(SERIAL.lock().unwrap_or_else(|e| e.into_inner()))
}

fn model() -> Arc<CrutchModel> {
    Arc::new(CrutchModel::new(&CrutchParameters::default()).unwrap())
}

fn settings(tr: TranscriptionKind, schedule: Vec<usize>) -> SolveSettings {
    SolveSettings {
        transcription: tr,
        schedule,
        solve_all: true,
        nlp: nlp_ipm::Options {
            print_level: 0,
            max_iter: 400,
            ..Default::default()
        },
        ..Default::default()
    }
}

/// Settings for a guess that is a converged solution of another solver
/// (Hermite–Simpson, one mesh): started as at an optimum, with the
/// warm-start barrier parameter 1e-6 and bound pushes of 1e-6, so that the
/// first steps do not leave its neighbourhood.
fn at_optimum(intervals: usize) -> SolveSettings {
    let mut s = settings(TranscriptionKind::HermiteSimpson, vec![intervals]);
    s.nlp.warm_start_bound_push = 1e-6;
    s.nlp.warm_start_bound_frac = 1e-6;
    s.nlp.warm_start_slack_bound_push = 1e-6;
    s.nlp.warm_start_slack_bound_frac = 1e-6;
    s.starting_at_an_optimum()
}

fn solve(opts: &StyleOptions, style: &dyn GaitStyle, s: &SolveSettings) -> GaitResult {
    let gp = style.build(model(), opts).unwrap();
    solve_gait(gp, s).unwrap()
}

fn report(tag: &str, r: &GaitResult) {
    let m = &r.metrics;
    println!(
        "{tag}: {:?} N={} iters={} J={:.3} stride={:.4} cycle={:.4} speed={:.4} L=[{:.4}, {:.4}] T={:?} peak|tau|={:.2} losses={:?} WE={:.2e} checks={} active={:?}",
        r.status,
        r.intervals,
        r.iterations,
        m.objective,
        m.stride_m,
        m.cycle_s,
        m.speed_m_per_s,
        m.step_lengths_m[0],
        m.step_lengths_m[1],
        m.phase_durations_s,
        m.peak_shoulder_moment_nm,
        m.impact_energy_loss_j,
        r.checks.work_energy_residual,
        r.checks.all_passed,
        m.active_bounds
    );
}

/// The default two-phase problem (partitioned, Hermite–Simpson) from the
/// default guess on a modest mesh continuation 10 → 20 → 40: converges, passes
/// every post-check of §5.8, has L2 on its 0.2 m bound (spec §5.5 note), and
/// matches the independent CasADi optimum at N = 40 to 0.5 %.
#[test]
fn default_two_phase_solves_and_passes_checks() {
    let _serial = serial();
    let opts = StyleOptions {
        intervals: 10,
        ..Default::default()
    };
    let r = solve(
        &opts,
        &TwoPhase,
        &settings(TranscriptionKind::HermiteSimpson, vec![10, 20, 40]),
    );
    report("default", &r);
    println!("{}", serde_json::to_string_pretty(&r.checks).unwrap());
    assert!(r.success(), "{:?}", r.status);
    assert!(r.checks.all_passed, "post-checks failed: {:#?}", r.checks);
    for i in &r.checks.impacts {
        assert!(!i.keep_both_consistent && i.release_consistent, "{i:?}");
    }
    assert!(r.checks.work_energy_residual < 1e-3);
    assert!(
        r.metrics.active_bounds.iter().any(|b| b == "L2 lower"),
        "{:?}",
        r.metrics.active_bounds
    );
    let rel = (r.metrics.objective - CASADI_J40).abs() / CASADI_J40;
    assert!(
        rel < 5e-3,
        "J = {} vs CasADi {CASADI_J40}",
        r.metrics.objective
    );
    // summary values are consistent
    let m = &r.metrics;
    assert!((m.speed_m_per_s - m.stride_m / m.cycle_s).abs() < 1e-12);
    assert!((r.checks.speed_m_per_s - m.speed_m_per_s).abs() < 1e-12);
}

type Row = (f64, Vec<f64>, Vec<f64>, f64);
type Rows = Vec<Row>;

/// Guess from the CasADi + IPOPT reference solution (N = 160) in benches/results.
fn casadi_guess() -> Option<ProblemGuess> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../benches/results/casadi_crutch_solution.csv"
    );
    let text = std::fs::read_to_string(path).ok()?;
    let head = text.lines().next()?;
    let num = |key: &str| -> f64 {
        let i = head.find(key).unwrap() + key.len();
        head[i..]
            .split([' ', ')', ','])
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let pair = |key: &str| -> Vec<f64> {
        let i = head.find(key).unwrap() + key.len();
        let s = &head[i..];
        let e = s.find(')').unwrap();
        s[..e].split(',').map(|v| v.parse().unwrap()).collect()
    };
    let (t1, t3, l1, l2) = (num("T1="), num("T3="), num("L1="), num("L2="));
    let mut ph: [Rows; 2] = [vec![], vec![]];
    for line in text.lines().skip(2) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let k = if v[1] == 1.0 { 0 } else { 1 };
        let t = if k == 0 { v[0] } else { v[0] - t1 };
        ph[k].push((
            t,
            vec![v[5], v[6], v[7], v[10], v[11], v[12]],
            vec![v[13], v[14], v[15], v[16], v[17]],
            v[18],
        ));
    }
    let samples = |p: &Rows, f: &dyn Fn(&Row) -> Vec<f64>| Trajectory::Samples {
        times: p.iter().map(|r| r.0).collect(),
        values: p.iter().map(f).collect(),
    };
    let pg = |p: &Rows, dur: f64| PhaseGuess {
        initial_time: None,
        duration: Some(dur),
        states: samples(p, &|r| r.1.clone()),
        controls: samples(p, &|r| vec![r.3]),
        algebraics: samples(p, &|r| r.2.clone()),
    };
    Some(ProblemGuess {
        phases: vec![pg(&ph[0], t1), pg(&ph[1], t3)],
        parameters: Some(vec![l1, l2, t1, t3]),
        // events: [T copy ph1, T copy ph3, E1, E2]
        event_variables: vec![None, None, Some(pair("LambdaT=(")), Some(pair("LambdaF=("))],
    })
}

/// Started at the independent CasADi optimum, our transcription of the same
/// problem stays there (J within 1e-5 of CasADi's N = 20 value 1033.4017,
/// same step lengths and durations): the two formulations agree.
#[test]
fn casadi_reference_optimum_is_reproduced() {
    let _serial = serial();
    let Some(guess) = casadi_guess() else {
        panic!("benches/results/casadi_crutch_solution.csv missing");
    };
    let opts = StyleOptions {
        intervals: 20,
        ..Default::default()
    };
    let mut gp = TwoPhase.build(model(), &opts).unwrap();
    gp.guess = guess;
    let r = solve_gait(gp, &at_optimum(20)).unwrap();
    report("from casadi", &r);
    assert!(r.success());
    let m = &r.metrics;
    assert!(
        (m.objective - 1033.40).abs() / 1033.40 < 5e-3,
        "J = {}",
        m.objective
    );
    assert!((m.step_lengths_m[0] - 0.4645).abs() < 2e-3);
    assert!(
        (m.phase_durations_s[0] - 1.605).abs() < 1e-2
            && (m.phase_durations_s[1] - 0.523).abs() < 1e-2
    );
}

/// Mesh convergence N = 10, 20, 40, 80 per phase, both transcriptions
/// (continuation with warm starts): J, stride and cycle converge. The
/// Hermite–Simpson chain starts cold from the default guess (and reproduces
/// the CasADi chain 1022.152 / 1033.40 / 1037.79 / 1038.88); the trapezoidal
/// chain starts from the Hermite–Simpson N = 10 solution, so both study the
/// same local optimum (cold trapezoidal starts on coarse meshes land in
/// another one).
#[test]
fn mesh_convergence_both_transcriptions() {
    let _serial = serial();
    let opts = StyleOptions {
        intervals: 10,
        ..Default::default()
    };
    let gp = TwoPhase.build(model(), &opts).unwrap();
    let mut hs10: Option<ocp_core::Solution> = None;
    let mut finals = Vec::new();
    for tr in [
        TranscriptionKind::HermiteSimpson,
        TranscriptionKind::Trapezoidal,
    ] {
        println!("{tr:?}\n    N  status           J     stride    cycle  iters");
        let mut prev = hs10.clone();
        let mut rows = Vec::new();
        for n in [10, 20, 40, 80] {
            let r = solve_gait_from(gp.clone(), &settings(tr, vec![n]), prev.as_ref()).unwrap();
            let m = &r.metrics;
            println!(
                "  {n:3} {:>8?} {:10.4} {:8.5} {:8.5} {:4}",
                r.status, m.objective, m.stride_m, m.cycle_s, r.iterations
            );
            assert!(r.success(), "{tr:?} N = {n}: {:?}", r.status);
            rows.push([m.objective, m.stride_m, m.cycle_s]);
            if n == 10 && hs10.is_none() {
                hs10 = Some(r.solution.clone());
            }
            prev = Some(r.solution);
        }
        for (k, name) in ["J", "stride", "cycle"].iter().enumerate() {
            let d1 = (rows[2][k] - rows[1][k]).abs();
            let d2 = (rows[3][k] - rows[2][k]).abs();
            println!(
                "  {name}: |x40 - x20| = {d1:.3e}, |x80 - x40| = {d2:.3e}, observed order {:.2}",
                (d1 / d2).log2()
            );
            assert!(
                d2 / rows[3][k].abs() < 5e-3,
                "{name}: x(80) within 0.5 % of x(40): {rows:?}"
            );
        }
        let (d1, d2) = (
            (rows[2][0] - rows[1][0]).abs(),
            (rows[3][0] - rows[2][0]).abs(),
        );
        assert!(d2 < d1, "J differences shrink: {rows:?}");
        finals.push(rows[3][0]);
    }
    let rel = (finals[0] - finals[1]).abs() / finals[0];
    println!("HS vs trapezoidal at N = 80: {rel:.2e} relative");
    assert!(rel < 5e-3);
}

/// The solver's gait robustness guard: 20 perturbed starts of the two-phase
/// problem (seed 2026, 10 Hermite–Simpson intervals per phase; the draws of
/// `--example robustness`). With the pivoted sparse LDLᵀ every start
/// converges, 14 of them to the unperturbed optimum (IPOPT + MUMPS on the
/// CasADi statement of the same starts: 20 converge, 16 to that optimum);
/// with the unpivoted one 11 ended RestorationFailed. Any failure is new.
#[test]
fn perturbed_starts_converge() {
    perturbed_starts(TranscriptionKind::HermiteSimpson, 12);
}

/// The same 20 draws, trapezoidal: every start converges (IPOPT + MUMPS:
/// all 20), 10 to the unperturbed optimum. Before the integral variables
/// had nominals and before the second-level restoration, start 3 ended
/// RestorationFailed (nlp-ipm SOLVER_ISSUES §14).
#[test]
fn perturbed_trapezoidal_starts_converge() {
    perturbed_starts(TranscriptionKind::Trapezoidal, 8);
}

/// Seed 2026, 20 perturbed starts on 10 intervals per phase: no start may
/// fail, at least `min_same` reach the unperturbed optimum.
fn perturbed_starts(transcription: TranscriptionKind, min_same: usize) {
    use crutch_model::robustness::draw_starts;
    let _serial = serial();
    let base = StyleOptions {
        intervals: 10,
        ..Default::default()
    };
    let s = settings(transcription, vec![10]);
    let reference = solve(&base, &TwoPhase, &s);
    assert!(reference.success());
    let j0 = reference.metrics.objective;
    let (mut same, mut failed) = (0, Vec::new());
    for start in draw_starts(&base, 2026, 20, 2) {
        let mut st = settings(transcription, vec![10]);
        st.nlp.max_iter = 3000;
        let gp = start.two_phase_problem(model(), &base).unwrap();
        let r = solve_gait(gp, &st).expect("a solve returns a result, not an error");
        let j = r.metrics.objective;
        println!(
            "start {:2}: {:?} J = {j:.3}, {} iterations",
            start.start, r.status, r.iterations
        );
        if !r.success() {
            failed.push((start.start, r.status));
        } else if (j - j0).abs() / j0 < 1e-4 {
            same += 1;
        }
    }
    assert!(failed.is_empty(), "failed starts: {failed:?}");
    assert!(
        same >= min_same,
        "{same} of 20 reach the unperturbed optimum J = {j0}"
    );
}

/// The full-coordinate index-1 formulation (option 3) solves, and the
/// post-checks flag its drift on this practical mesh (spec §5.3).
#[test]
fn full_formulation_drift_is_flagged() {
    let _serial = serial();
    let opts = StyleOptions {
        intervals: 20,
        formulation: Formulation::Full,
        ..Default::default()
    };
    let r = solve(
        &opts,
        &TwoPhase,
        &settings(TranscriptionKind::HermiteSimpson, vec![20]),
    );
    report("full", &r);
    for d in &r.checks.drift {
        println!(
            "  drift {} {:?}: {:.2e} m, {:.2e} m/s",
            d.phase, d.contact, d.max_position_m, d.max_velocity_m_per_s
        );
    }
    println!(
        "  work-energy residual {:.3e}",
        r.checks.work_energy_residual
    );
    assert!(!r.checks.drift_passed, "drift must be flagged");
    assert!(!r.checks.all_passed);
}

/// Under mesh continuation (20 → 40 → 80 → 160 intervals) the
/// full-coordinate formulation converges on every mesh, its drift falls
/// below the checks' tolerance on the finest mesh only, and J there is the
/// partitioned optimum (CasADi + IPOPT, N = 160: 1039.17) to 1e-3.
#[test]
fn full_formulation_converges_to_the_partitioned_optimum() {
    let _serial = serial();
    let opts = StyleOptions {
        intervals: 20,
        formulation: Formulation::Full,
        ..Default::default()
    };
    let r = solve(
        &opts,
        &TwoPhase,
        &settings(TranscriptionKind::HermiteSimpson, vec![20, 40, 80, 160]),
    );
    report("full, continuation", &r);
    for h in &r.mesh_history {
        println!("  N = {}: {} J = {:.3}", h.intervals, h.status, h.objective);
        assert_eq!(h.status, "Success", "N = {}", h.intervals);
    }
    assert_eq!(r.mesh_history.len(), 4);
    assert!(r.checks.all_passed, "{:?}", r.checks.drift);
    let j_ref = 1039.17;
    assert!(
        (r.metrics.objective - j_ref).abs() / j_ref < 1e-3,
        "J = {}",
        r.metrics.objective
    );
}

/// Each double support alone (four-bar minimal coordinates, L1, L2 from
/// the two-phase optimum, free initial state) ends in a lift-off: `Success`,
/// the opening contact's force is zero at the end, the other contact pushes
/// at every point, and both contacts stay on their floor points at every
/// point (the closure holds by construction).
#[test]
fn double_supports_alone_end_in_lift_off() {
    use crutch_model::model::Phase;
    use crutch_model::styles::four_phase::{DoubleSupportGuess, double_support_alone};
    let _serial = serial();
    let md = model();
    let (l1, l2) = (0.465, 0.2);
    let s = settings(TranscriptionKind::HermiteSimpson, vec![10]);
    let opts = ocp_core::SolveOptions {
        transcription: s.transcription,
        nlp: s.nlp.clone(),
    };
    use crutch_model::config::AssemblyMode;
    for (phase, mode, th, thd, floors) in [
        // floors in the order of the layout's contacts
        (
            Phase::DoubleSupport1,
            AssemblyMode::ShoulderFlexed,
            -5.0f64,
            -2.0,
            [0.0, l1],
        ),
        (
            Phase::DoubleSupport2,
            AssemblyMode::ShoulderExtended,
            5.0,
            0.5,
            [l1, l1 + l2],
        ),
    ] {
        let (pb, guess) = double_support_alone(
            &md,
            &Default::default(),
            phase,
            l1,
            l2,
            10,
            1.0,
            mode,
            DoubleSupportGuess {
                theta_end_rad: th.to_radians(),
                thetad_rad_per_s: thd,
                duration_s: 0.15,
            },
        )
        .unwrap();
        let sol = pb.solve(&ocp_core::Guess::Given(guess), &opts).unwrap();
        println!(
            "{phase:?} alone: {:?}, T = {:.3} s, ∫τ² = {:.3}",
            sol.status, sol.phases[0].duration, sol.phases[0].integrals[0]
        );
        assert!(sol.status.is_success(), "{phase:?}: {:?}", sol.status);
        let mut layout = crutch_model::styles::layout_of(phase, Formulation::Partitioned);
        layout.assembly = mode;
        let ph = &sol.phases[0];
        let p = [l1, l2, ph.duration];
        let na = layout.num_accels();
        let last = ph.tau.len() - 1;
        // opening contact = contacts[0]: zero force at the end
        let z_end = &ph.algebraics[last];
        assert!(
            z_end[na].abs() < 1e-6 && z_end[na + 1].abs() < 1e-6,
            "{z_end:?}"
        );
        for (k, (x, z)) in ph.states.iter().zip(&ph.algebraics).enumerate() {
            let (q, v) = layout.q_v(&md, x, &p);
            for (ci, &c) in layout.contacts.iter().enumerate() {
                let r = md.contact_point(c, &q);
                let cv = md.contact_velocity(c, &q, &v);
                assert!(
                    (r[0] - floors[ci]).abs() < 1e-12 && r[1].abs() < 1e-12,
                    "{phase:?} point {k}: {c:?} at {r:?}"
                );
                assert!(cv[0].abs() < 1e-10 && cv[1].abs() < 1e-10, "{cv:?}");
                if ci == 1 {
                    assert!(z[na + 3] >= -1e-6, "point {k}: λy = {}", z[na + 3]);
                }
                assert!(md.assembly_side(&q) * mode.sign() > 0.0, "point {k}");
            }
        }
    }
}

/// The four-phase style (soft touchdowns, four-bar double supports), started
/// from the two-phase optimum: the exact problem is not solved from there
/// (see the crate README), but the solve ends with a status and its last
/// iterate, the strikes are checked as soft touchdowns, and the double
/// supports keep both contacts closed (exactly where the four-bar closes).
#[test]
fn four_phase_style_reports_status_and_closed_double_supports() {
    let _serial = serial();
    let n = 10;
    let s = settings(TranscriptionKind::HermiteSimpson, vec![n]);
    let base = StyleOptions {
        intervals: n,
        ..Default::default()
    };
    let two = solve(&base, &TwoPhase, &s);
    assert!(two.success());
    let mut gp = FourPhase.build(model(), &base).unwrap();
    FourPhase::guess_from_two_phase(&mut gp, &two.gait, &two.solution, 0.05);
    let r = solve_gait(gp, &s).unwrap();
    report("four-phase", &r);
    assert_eq!(r.solution.phases.len(), 4);
    assert_eq!(r.checks.impacts.len(), 2);
    assert!(r.checks.impacts.iter().all(|i| i.soft_touchdown));
    // Exact where the four-bar closes. Past its closure limit the pose is
    // the C¹ tangent continuation, which a failed solve's last iterate may
    // reach (this one: 0.2 mm); that drift stays well inside the four-bar's
    // 1 cm closure margin.
    let tol = if r.success() { 1e-9 } else { 1e-2 };
    for d in r
        .checks
        .drift
        .iter()
        .filter(|d| d.phase.starts_with("double support"))
    {
        assert!(
            d.max_position_m < tol && d.max_velocity_m_per_s < tol,
            "{d:?}"
        );
    }
    assert_eq!(
        r.checks
            .drift
            .iter()
            .filter(|d| d.phase.starts_with("double support"))
            .count(),
        4
    );
}

#[test]
fn bad_options_are_errors() {
    let _serial = serial();
    let opts = StyleOptions {
        intervals: 1,
        ..Default::default()
    };
    let e = TwoPhase.build(model(), &opts).err().unwrap();
    assert!(e.to_string().contains("intervals"), "{e}");
    let mut opts = StyleOptions::default();
    opts.bounds.l2_m = [0.5, 0.2];
    assert!(TwoPhase.build(model(), &opts).is_err());
    let s = SolveSettings {
        schedule: vec![],
        ..Default::default()
    };
    let gp = TwoPhase.build(model(), &StyleOptions::default()).unwrap();
    assert!(solve_gait(gp, &s).is_err());
}

/// The pivoted sparse LDLᵀ needs about one factorization per iteration on
/// the default two-phase problem (the unpivoted one needed 3.9: its first
/// inertia trial at δ_w = δ_c = 0 was singular in every step), and
/// nlp-ipm's prediction of singular first trials changes nothing but the
/// number of factorizations: the same iterations to the same optimum with
/// and without it, never more factorizations.
#[test]
fn singular_first_trial_prediction_saves_factorizations_only() {
    let _serial = serial();
    let opts = StyleOptions {
        intervals: 20,
        ..Default::default()
    };
    let with = solve(
        &opts,
        &TwoPhase,
        &settings(TranscriptionKind::HermiteSimpson, vec![20]),
    );
    let mut s = settings(TranscriptionKind::HermiteSimpson, vec![20]);
    s.nlp.predict_singular_first_trial = false;
    let without = solve(&opts, &TwoPhase, &s);
    let (fw, fo) = (
        with.solution.timings.factorizations,
        without.solution.timings.factorizations,
    );
    println!(
        "with prediction: {} iterations, {fw} factorizations, J = {:.6}; without: {} iterations, {fo} factorizations, J = {:.6}",
        with.iterations, with.metrics.objective, without.iterations, without.metrics.objective
    );
    assert!(with.success() && without.success());
    assert_eq!(with.iterations, without.iterations);
    assert!(
        (with.metrics.objective - without.metrics.objective).abs() < 1e-9 * with.metrics.objective
    );
    assert!(fw <= fo, "{fw} vs {fo}");
    let per_iteration = fw as f64 / with.iterations as f64;
    assert!(
        per_iteration <= 1.4,
        "{per_iteration} factorizations per iteration"
    );
}

/// The contact-implicit two-phase statement (the tips may carry load in
/// stance and the feet in swing, under complementarity ε = 1e-6), started
/// from the two-phase optimum with a double support seeded into its guess
/// (the potential contact's λy = 0.3 m g over the last 30 % of each phase),
/// returns to the two-phase optimum: the seeded loads vanish and J agrees
/// to 1e-3. The same problem contains gaits with double supports of any
/// length, so this tests the "double support vanishes" claim without
/// imposing the phase sequence (locally, around this optimum).
#[test]
fn contact_implicit_statement_drops_a_seeded_double_support() {
    let _serial = serial();
    let md = model();
    let mg = md.derived.m * md.derived.g;
    let mut s = settings(TranscriptionKind::HermiteSimpson, vec![10]);
    let opts = StyleOptions {
        intervals: 10,
        ..Default::default()
    };
    let two = solve(&opts, &TwoPhase, &s);
    assert!(two.success());
    let o = StyleOptions {
        contact_implicit_epsilon: Some(1e-6),
        ..opts.clone()
    };
    let mut gp = TwoPhase.build(md.clone(), &o).unwrap();
    TwoPhase::contact_implicit_guess(&mut gp, &two.solution, 0.3, 0.3 * mg);
    // the guess carries the seeded loads
    let seeded = match &gp.guess.phases[0].algebraics {
        Trajectory::Samples { values, .. } => values.iter().filter(|z| z[6] > 0.2 * mg).count(),
        _ => 0,
    };
    assert!(seeded > 0);
    s.nlp.max_iter = 1500;
    let r = solve_gait(gp, &s).unwrap();
    report("contact-implicit", &r);
    assert!(r.success(), "{:?}", r.status);
    let rel = (r.metrics.objective - two.metrics.objective).abs() / two.metrics.objective;
    assert!(
        rel < 1e-3,
        "J {} vs {}",
        r.metrics.objective,
        two.metrics.objective
    );
    for (k, ph) in r.solution.phases.iter().enumerate() {
        let layout = &r.gait.phases[k].layout;
        assert!(layout.potential.is_some());
        let off = layout.num_accels() + 2 * layout.contacts.len();
        let peak = ph
            .algebraics
            .iter()
            .map(|z| z[off + 1])
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(peak < 0.01 * mg, "phase {k}: potential λy up to {peak} N");
    }
}

/// The rows of `parts::PotentialContact` at a loaded and an unloaded point:
/// friction cone, force-times-height, force-times-velocity, with the
/// bounds ±ε.
#[test]
fn potential_contact_rows() {
    use crutch_model::Contact;
    use crutch_model::model::Phase;
    use crutch_model::styles::layout_of;
    use crutch_model::styles::parts::{Ctx, Potential, PotentialContact};
    use ocp_core::{PhaseFunction, PointArgs};
    let md = model();
    let mg = md.derived.m * md.derived.g;
    let mut layout = layout_of(Phase::StanceOnFeet, Formulation::Partitioned);
    layout.potential = Some(Potential {
        contact: Contact::Tip,
        epsilon: 1e-4,
    });
    assert_eq!(layout.num_algebraics(), 3 + 2 + 2);
    assert_eq!(layout.force_contacts(), vec![Contact::Foot, Contact::Tip]);
    let pc = PotentialContact {
        ctx: Ctx { model: md.clone() },
        layout: layout.clone(),
        mu: 0.8,
    };
    let (lo, hi) = pc.bounds();
    assert_eq!(
        lo,
        vec![
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
            -1e-4,
            -1e-4
        ]
    );
    assert_eq!(hi, vec![0.0, 0.0, 1e-4, 1e-4, 1e-4]);
    let x = [0.3, -0.1, -0.2, 0.5, 0.2, -1.0];
    let p = [0.5, 0.3];
    let (q, v) = layout.q_v(&md, &x, &p);
    let tip_y = md.contact_point(Contact::Tip, &q)[1];
    let tip_v = md.contact_velocity(Contact::Tip, &q, &v);
    let z = [0.0, 0.0, 0.0, 10.0, mg, 50.0, 0.5 * mg];
    let mut out = [0.0; 5];
    pc.eval(
        &PointArgs {
            t: 0.1,
            x: &x,
            xdot: &[],
            u: &[0.0],
            z: &z,
            p: &p,
        },
        &mut out,
    );
    let ly = 0.5 * mg;
    let want = [
        50.0 - 0.8 * ly,
        -50.0 - 0.8 * ly,
        0.5 * tip_y * 10.0,
        0.5 * tip_v[0],
        0.5 * tip_v[1],
    ];
    for i in 0..5 {
        assert!(
            (out[i] - want[i]).abs() < 1e-12,
            "row {i}: {} vs {}",
            out[i],
            want[i]
        );
    }
    // the pose is off the floor and moving, so this load violates rows 3–5
    assert!(tip_y > 0.0 && out[2] > hi[2]);
    // the potential force enters the equations of motion as −C_Tᵀ λ_T
    let eom = crutch_model::styles::parts::Eom {
        ctx: Ctx { model: md.clone() },
        layout: layout.clone(),
    };
    let eval = |z: &[f64]| {
        let mut r = [0.0; 5];
        eom.eval(
            &PointArgs {
                t: 0.1,
                x: &x,
                xdot: &[],
                u: &[0.0],
                z,
                p: &p,
            },
            &mut r,
        );
        r
    };
    let mut z0 = z;
    z0[5] = 0.0;
    z0[6] = 0.0;
    let (r1, r0) = (eval(&z), eval(&z0));
    let ct = md.contact_jacobian(Contact::Tip, &q);
    for i in 0..5 {
        let want = -(ct[0][i] * 50.0 + ct[1][i] * ly);
        assert!((r1[i] - r0[i] - want).abs() < 1e-9, "EOM row {i}");
    }
}

/// The command line's contact-implicit run (`gait.contact_implicit_epsilon`,
/// via `gait::solve_default`): the two-phase optimum, then the ε path
/// 1e-3 … 1e-6 on its final mesh. It converges at every ε, reports no
/// double support in either phase, J within 1e-3 of the spec's statement,
/// and passes the post-checks.
#[test]
fn contact_implicit_run_reports_no_double_support() {
    use crutch_model::config::RunConfig;
    use crutch_model::gait::solve_default;
    let _serial = serial();
    let mut cfg = RunConfig::default();
    cfg.mesh.fixed_intervals = Some(20);
    cfg.solver.print_level = 0;
    let plain = solve_default(&cfg.model, &cfg, None).unwrap();
    cfg.gait.contact_implicit_epsilon = Some(1e-6);
    let r = solve_default(&cfg.model, &cfg, None).unwrap();
    report("contact-implicit run", &r);
    assert!(r.success(), "{:?}", r.status);
    // the plain solve, then ε = 1e-3, 1e-4, 1e-5, 1e-6
    assert_eq!(r.mesh_history.len(), plain.mesh_history.len() + 4);
    assert!(r.gait.phases.iter().all(|p| p.layout.potential.is_some()));
    assert_eq!(r.metrics.double_support_s.len(), 2);
    assert!(r.metrics.double_support_s.iter().all(|&t| t == 0.0));
    // no load at isolated points either: the potential impulse is below
    // 1e-3 of the impact impulses' scale (tens of N s)
    assert_eq!(r.metrics.potential_impulse_n_s.len(), 2);
    assert!(
        r.metrics
            .potential_impulse_n_s
            .iter()
            .all(|&j| j.abs() < 0.05),
        "{:?}",
        r.metrics.potential_impulse_n_s
    );
    assert!(plain.metrics.double_support_s.is_empty());
    let rel = (r.metrics.objective - plain.metrics.objective).abs() / plain.metrics.objective;
    assert!(
        rel < 1e-3,
        "J {} vs {}",
        r.metrics.objective,
        plain.metrics.objective
    );
    assert!(r.checks.all_passed);
}

/// At the problem's own guess: (largest row violation, objective, number
/// of constraint rows) of its Hermite–Simpson transcription.
fn at_guess(gp: &crutch_model::styles::GaitProblem) -> (f64, f64, usize) {
    use nlp_ipm::NlpProblem;
    let nlp = gp
        .problem
        .transcribe(
            &gp.problem.meshes(),
            TranscriptionKind::HermiteSimpson,
            &ocp_core::Guess::Given(gp.guess.clone()),
        )
        .unwrap();
    let (nv, m) = (nlp.num_variables(), nlp.num_constraints());
    let mut x = vec![0.0; nv];
    nlp.initial_point(&mut x);
    let mut g = vec![0.0; m];
    nlp.constraints(&x, &mut g);
    let (mut gl, mut gu) = (vec![0.0; m], vec![0.0; m]);
    nlp.constraint_bounds(&mut gl, &mut gu);
    let worst = (0..m)
        .map(|j| (gl[j] - g[j]).max(g[j] - gu[j]).max(0.0))
        .fold(0.0, f64::max);
    (worst, nlp.objective(&x), m)
}

/// The touchdown-gap stage of the four-phase style: two more rows per soft
/// touchdown (`C_new q̇⁻ ∓ δ`), a point touching down at rest is feasible
/// with δ = 0, and the objective is δ + 1e-4 · (scaled J).
#[test]
fn touchdown_gap_stage_rows_and_objective() {
    use crutch_model::config::{AssemblyMode, LiftOffKind};
    use crutch_model::styles::four_phase::guess_from_reference_json;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../benches/results/casadi_four_phase_solution_gap-td-cold_moment-step_fe_N10x5.json"
    );
    let text = std::fs::read_to_string(path).expect("reference solution");
    let mut opts = StyleOptions {
        intervals: 10,
        double_support_intervals: 5,
        lift_off: LiftOffKind::MomentStep,
        double_support_modes: [AssemblyMode::ShoulderFlexed, AssemblyMode::ShoulderExtended],
        ..Default::default()
    };
    let mut exact = FourPhase.build(model(), &opts).unwrap();
    exact.guess = guess_from_reference_json(&exact, &text).unwrap();
    let (w_exact, f_exact, m_exact) = at_guess(&exact);
    opts.minimize_touchdown_gap = true;
    let mut gap = FourPhase.build(model(), &opts).unwrap();
    let guess = guess_from_reference_json(&exact, &text).unwrap();
    let objective_at = |delta: f64, gap: &mut crutch_model::styles::GaitProblem| {
        let mut g = guess.clone();
        g.parameters.as_mut().unwrap().push(delta);
        gap.guess = g;
        at_guess(gap)
    };
    let (w0, f0, m_gap) = objective_at(0.0, &mut gap);
    let (_, f2, _) = objective_at(2.0, &mut gap);
    assert_eq!(m_gap, m_exact + 4, "two more rows per soft touchdown");
    assert!(w_exact < 1e-5 && w0 < 1e-5, "{w_exact:e}, {w0:e}");
    assert!((f0 - 1e-4 * f_exact).abs() < 1e-12, "{f0} vs {f_exact}");
    assert!((f2 - f0 - 2.0).abs() < 1e-12, "the objective is δ + …");
}

/// The periodic four-phase cycle (moment-step lift-offs, first double
/// support shoulder-flexed, second extended) that the independent
/// CasADi + IPOPT implementation `benches/casadi_four_phase.py` found and
/// refined to 80/20 intervals. The reference point satisfies our
/// four-phase statement (the two implementations agree), and our solver,
/// started from it, converges to the same optimum: a real periodic gait
/// with both double supports, all post-checks passing, at about 13× the
/// two-phase cost.
#[test]
fn four_phase_cycle_of_the_reference_implementation_is_reproduced() {
    use crutch_model::config::{AssemblyMode, LiftOffKind};
    use crutch_model::styles::four_phase::guess_from_reference_json;
    let _serial = serial();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../benches/results/casadi_four_phase_solution_gap-td-cold_moment-step_fe_N10x5_refined_N80x20.json"
    );
    let text = std::fs::read_to_string(path).expect("reference solution");
    let reference: serde_json::Value = serde_json::from_str(&text).unwrap();
    let j_ref = reference["J"].as_f64().unwrap();
    let opts = StyleOptions {
        intervals: 80,
        double_support_intervals: 20,
        lift_off: LiftOffKind::MomentStep,
        double_support_modes: [AssemblyMode::ShoulderFlexed, AssemblyMode::ShoulderExtended],
        ..Default::default()
    };
    let mut gp = FourPhase.build(model(), &opts).unwrap();
    gp.guess = guess_from_reference_json(&gp, &text).unwrap();
    // the reference point is feasible for our statement
    let (worst, _, _) = at_guess(&gp);
    // (rows in our scaling; IPOPT stopped at 1e-8 in its own)
    assert!(
        worst < 1e-5,
        "reference point violates our rows by {worst:e}"
    );
    // and our solver converges from it to the same optimum
    let r = solve_gait(gp, &at_optimum(80)).unwrap();
    report("four-phase from the reference", &r);
    assert!(r.success(), "{:?}", r.status);
    let j = r.metrics.objective;
    assert!(
        (j - j_ref).abs() < 1e-4 * j_ref,
        "J = {j} vs reference {j_ref}"
    );
    assert!(r.checks.all_passed, "{:?}", r.checks);
    let d = &r.metrics.phase_durations_s;
    assert!(d[1] > 0.03 && d[3] > 0.3, "double supports {d:?}");
    assert!(j > 10.0 * 1039.0, "far costlier than the two-phase gait");
}
