//! The elastic problem (`Problem::diagnose`) on a problem whose
//! infeasibility is known in closed form.

mod common;
use common::{DoubleIntegrator, Effort, ScaledIntegral};
use ocp_core::*;

/// Rest to rest over 1 m with |u| ≤ 2 m/s² in a fixed time T: feasible
/// only for T ≥ 2 √(d/a) = √2 s (bang-bang).
fn rest_to_rest(duration: f64) -> Problem {
    let mut ph = Phase::new("move", Mesh::uniform(40).unwrap());
    ph.add_state(Variable::new("x").fixed_initial(0.0).fixed_final(1.0));
    ph.add_state(Variable::new("v").fixed_initial(0.0).fixed_final(0.0));
    ph.add_control(Variable::new("u").bounds(-2.0, 2.0));
    ph.set_duration(TimeSpec::fixed(duration));
    ph.set_dynamics(DoubleIntegrator);
    ph.add_integrand(&["u2"], Effort(1.0));
    let mut pb = Problem::new("rest to rest");
    pb.add_phase(ph);
    pb.set_objective(vec![], ScaledIntegral(0.5));
    pb
}

fn diagnose(pb: &Problem) -> Diagnosis {
    pb.diagnose(
        &pb.meshes(),
        TranscriptionKind::HermiteSimpson,
        &Guess::Auto,
        &DiagnosisOptions::default(),
    )
    .unwrap()
}

/// In 1 s the cheapest repair (scaled ℓ₁) is the duration: it must grow to
/// √2 s (0.414 s more), cheaper than leaving 0.5 m of the distance (the
/// farthest rest-to-rest move in 1 s), than jumps in the dynamics or than a
/// larger |u| at every node. The diagnosis names the duration, gives the
/// amount, and nothing else.
#[test]
fn an_impossible_move_names_the_duration_and_its_shortfall() {
    let pb = rest_to_rest(1.0);
    let plain = pb.solve(&Guess::Auto, &SolveOptions::default()).unwrap();
    assert!(!plain.status.is_success(), "{:?}", plain.status);
    let d = diagnose(&pb);
    println!("{}", d.report());
    assert!(d.status.is_success(), "{:?}", d.status);
    assert!(!d.is_feasible());
    let top = &d.groups[0];
    assert_eq!(top.group, "phase 'move' duration");
    assert_eq!(top.kind, GroupKind::Bounds);
    let needed = 2.0f64.sqrt() - 1.0;
    assert!(
        (top.worst_physical - needed).abs() < 1e-2,
        "duration must grow by {} s, expected {needed}",
        top.worst_physical
    );
    assert!(top.share > 0.99, "share {}", top.share);
    assert!(d.groups.len() == 1, "{}", d.report());
    // The least-violating point is the bang-bang move in √2 s.
    let t = &d.solution.phases[0];
    let dur = t.time.last().unwrap() - t.time[0];
    assert!((dur - 2.0f64.sqrt()).abs() < 1e-2, "T = {dur}");
}

#[test]
fn a_feasible_problem_needs_no_violation() {
    let d = diagnose(&rest_to_rest(2.0));
    assert!(d.status.is_success(), "{:?}", d.status);
    assert!(d.is_feasible(), "{}", d.report());
    assert!(d.total_violation < 1e-5, "{}", d.total_violation);
}

/// Without relaxed bounds (duration, end states and |u| ≤ 2 hold) but with
/// relaxed dynamics, the only repair left is in the dynamics: jumps totalling the 0.5 m the move
/// falls short by (the farthest rest-to-rest move in 1 s with |u| ≤ 2 is
/// a T²/4 = 0.5 m); no bound group may be reported.
#[test]
fn groups_follow_the_options() {
    let pb = rest_to_rest(1.0);
    let opts = DiagnosisOptions {
        relax_bounds: false,
        relax_dynamics: true,
        ..Default::default()
    };
    let d = pb
        .diagnose(
            &pb.meshes(),
            TranscriptionKind::HermiteSimpson,
            &Guess::Auto,
            &opts,
        )
        .unwrap();
    println!("{}", d.report());
    assert!(d.status.is_success(), "{:?}", d.status);
    assert!(!d.is_feasible());
    assert!(
        d.groups.iter().all(|g| g.kind != GroupKind::Bounds),
        "{}",
        d.report()
    );
    assert_eq!(d.groups[0].group, "phase 'move' dynamics");
    // A jump of 0.5 m in x, or an equivalent set of jumps.
    assert!(
        (d.total_violation - 0.5).abs() < 2e-2,
        "total {}",
        d.total_violation
    );
}
