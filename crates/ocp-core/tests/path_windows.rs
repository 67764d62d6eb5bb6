//! Path constraints restricted to windows of normalised time
//! (`Phase::add_path_constraint_in`) and the periodicity event.

mod common;
use common::{DoubleIntegrator, Effort, ScaledIntegral};
use ocp_core::*;

struct Pos;
impl PhaseFunction for Pos {
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<D: num_dual::DualNum<Primitive = f64> + Copy>(
        &self,
        a: &PointArgs<'_, D>,
        o: &mut [D],
    ) {
        o[0] = a.x[0];
    }
}

/// Bryson–Denham (x ≤ 1/9) with the bound imposed only for τ ≤ 0.25: the
/// optimum lies strictly between the unconstrained J = 2 and the fully
/// constrained J = 4, satisfies the bound inside the window and exceeds it
/// outside.
fn bryson_denham(windows: Option<Vec<(f64, f64)>>) -> Solution {
    let mut ph = Phase::new("p", Mesh::uniform(40).unwrap());
    ph.add_state(Variable::new("x").fixed_initial(0.0).fixed_final(0.0));
    ph.add_state(Variable::new("v").fixed_initial(1.0).fixed_final(-1.0));
    ph.add_control(Variable::new("u"));
    ph.set_duration(TimeSpec::fixed(1.0));
    ph.set_dynamics(DoubleIntegrator);
    ph.add_integrand(&["u2"], Effort(1.0));
    match windows {
        Some(w) => {
            ph.add_path_constraint_in("x max", Pos, vec![f64::NEG_INFINITY], vec![1.0 / 9.0], w)
        }
        None => ph.add_path_constraint("x max", Pos, vec![f64::NEG_INFINITY], vec![1.0 / 9.0]),
    };
    let mut pb = Problem::new("bd");
    pb.add_phase(ph);
    pb.set_objective(vec![], ScaledIntegral(0.5));
    pb.solve(&Guess::Auto, &SolveOptions::default()).unwrap()
}

#[test]
fn windowed_path_constraint_applies_only_inside_its_window() {
    let full = bryson_denham(None);
    assert!(
        (full.objective - 4.0).abs() < 1e-3,
        "J = {}",
        full.objective
    );
    let w = bryson_denham(Some(vec![(0.0, 0.25)]));
    assert!(w.status.is_success(), "{:?}", w.status);
    assert!(
        w.objective > 2.0 + 1e-3 && w.objective < 4.0 - 1e-3,
        "J = {}",
        w.objective
    );
    let ph = &w.phases[0];
    let mut max_out: f64 = 0.0;
    for (tau, x) in ph.tau.iter().zip(&ph.states) {
        if *tau <= 0.25 {
            assert!(x[0] <= 1.0 / 9.0 + 1e-7, "x({tau}) = {}", x[0]);
        } else {
            max_out = max_out.max(x[0]);
        }
    }
    assert!(
        max_out > 1.0 / 9.0 + 0.01,
        "max x outside the window {max_out}"
    );
}

#[test]
fn window_outside_the_unit_interval_is_a_typed_error() {
    let mut ph = Phase::new("p", Mesh::uniform(4).unwrap());
    ph.add_state(Variable::new("x"));
    ph.add_state(Variable::new("v"));
    ph.add_control(Variable::new("u"));
    ph.set_dynamics(DoubleIntegrator);
    ph.add_path_constraint_in("bad", Pos, vec![0.0], vec![1.0], vec![(0.5, 1.5)]);
    let mut pb = Problem::new("bad");
    pb.add_phase(ph);
    pb.set_objective(vec![], ScaledIntegral(0.5));
    let e = pb.validate().unwrap_err().to_string();
    assert!(e.contains("window") && e.contains("1.5"), "{e}");
}

/// x(0) = v(T) and v(0) = −x(T) + 1 (a signed swap with a shift) on a free
/// oscillator: the event holds at the optimum.
#[test]
fn periodicity_event_imposes_the_signed_permutation_with_shift() {
    let mut ph = Phase::new("p", Mesh::uniform(20).unwrap());
    ph.add_state(Variable::new("x").bounds(-5.0, 5.0));
    ph.add_state(Variable::new("v").bounds(-5.0, 5.0));
    ph.add_control(Variable::new("u").bounds(-3.0, 3.0));
    ph.set_duration(TimeSpec::fixed(1.0));
    ph.set_dynamics(DoubleIntegrator);
    ph.add_integrand(&["u2"], Effort(1.0));
    let mut pb = Problem::new("per");
    pb.add_phase(ph);
    let map = Periodicity::permuted(&[1, 0], [0, 1])
        .unwrap()
        .with_sign(1, -1.0)
        .unwrap()
        .with_shift(1, 1.0)
        .unwrap();
    pb.add_periodicity("swap", Endpoint::end(0), Endpoint::start(0), map)
        .unwrap();
    assert!(
        pb.add_periodicity(
            "bad",
            Endpoint::end(0),
            Endpoint::start(0),
            Periodicity::identity([2])
        )
        .is_err()
    );
    pb.set_objective(vec![], ScaledIntegral(0.5));
    let s = pb.solve(&Guess::Auto, &SolveOptions::default()).unwrap();
    assert!(s.status.is_success());
    let ph = &s.phases[0];
    let (a, b) = (&ph.states[0], ph.states.last().unwrap());
    assert!((a[0] - b[1]).abs() < 1e-8);
    assert!((a[1] - (-b[0] + 1.0)).abs() < 1e-8);
}
