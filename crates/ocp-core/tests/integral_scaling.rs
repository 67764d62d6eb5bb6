//! Integrals with a nominal magnitude (`Phase::add_scaled_integrand`): the
//! optimum and the decoded integral do not depend on the nominal, the
//! starting point of the integral variable follows it, and bad nominals are
//! typed errors.

mod common;
use common::{DoubleIntegrator, Effort, ScaledIntegral};
use ocp_core::*;

/// 1000 u²: an integral of order 10³–10⁴, far from the default nominal 1.
const BIG_EFFORT: Effort = Effort(1000.0);

/// Bryson–Denham without the state bound: x(0) = x(1) = 0, v(0) = 1,
/// v(1) = −1, min ½∫u² dt, exact J = 2 (u = 6t − 4 on the continuous
/// problem; trapezoidal collocation is exact for this quadratic problem up to
/// its quadrature).
fn bryson_denham(nominal: Option<f64>) -> Problem {
    let mut ph = Phase::new("p", Mesh::uniform(20).unwrap());
    ph.add_state(Variable::new("x").fixed_initial(0.0).fixed_final(0.0));
    ph.add_state(Variable::new("v").fixed_initial(1.0).fixed_final(-1.0));
    ph.add_control(Variable::new("u"));
    ph.set_duration(TimeSpec::fixed(1.0));
    ph.set_dynamics(DoubleIntegrator);
    match nominal {
        Some(v) => ph.add_scaled_integrand(&["effort"], BIG_EFFORT, vec![v]),
        None => ph.add_integrand(&["effort"], BIG_EFFORT),
    };
    let mut pb = Problem::new("bd");
    pb.add_phase(ph);
    pb.set_objective(vec![], ScaledIntegral(0.5e-3));
    pb
}

#[test]
fn the_optimum_does_not_depend_on_the_integral_nominal() {
    let opts = SolveOptions::default();
    let plain = bryson_denham(None).solve(&Guess::Auto, &opts).unwrap();
    assert!(plain.status.is_success(), "{:?}", plain.status);
    for v in [1.0, 4000.0] {
        let s = bryson_denham(Some(v)).solve(&Guess::Auto, &opts).unwrap();
        assert!(s.status.is_success(), "nominal {v}: {:?}", s.status);
        assert!(
            (s.objective - plain.objective).abs() <= 1e-8 * plain.objective,
            "nominal {v}: J = {} against {}",
            s.objective,
            plain.objective
        );
        assert!(
            (s.objective - 4.0 / 2.0).abs() < 1e-2,
            "J = {}",
            s.objective
        );
        // The decoded integral is in its own units, whatever the nominal.
        let q = s.phases[0].integrals[0];
        assert!((q - 4000.0).abs() < 40.0, "nominal {v}: ∫1000u² = {q}");
    }
}

#[test]
fn the_integral_starts_at_the_quadrature_of_the_guess_for_any_nominal() {
    let mesh = [Mesh::uniform(20).unwrap()];
    for v in [1.0, 250.0] {
        let pb = bryson_denham(Some(v));
        let nlp = pb
            .transcribe(&mesh, TranscriptionKind::Trapezoidal, &Guess::Auto)
            .unwrap();
        let x = nlp.unscale(nlp.starting_point());
        let i = nlp.layout().phases[0].integrals;
        let mut g = vec![0.0; nlp.layout().num_constraints];
        nlp_ipm::NlpProblem::constraints(&nlp, nlp.starting_point(), &mut g);
        let row = nlp.layout().phases[0].integral_rows;
        assert!(g[row].abs() < 1e-12, "nominal {v}: integral row {}", g[row]);
        assert!(x[i].is_finite());
    }
}

#[test]
fn bad_integral_nominals_are_typed_errors() {
    for (nominal, what) in [
        (vec![0.0], "zero"),
        (vec![-1.0], "negative"),
        (vec![1.0, 2.0], "two for one integral"),
    ] {
        let mut ph = Phase::new("p", Mesh::uniform(4).unwrap());
        ph.add_state(Variable::new("x"));
        ph.add_state(Variable::new("v"));
        ph.add_control(Variable::new("u"));
        ph.set_dynamics(DoubleIntegrator);
        ph.add_scaled_integrand(&["effort"], BIG_EFFORT, nominal);
        let mut pb = Problem::new("bd");
        pb.add_phase(ph);
        pb.set_objective(vec![], ScaledIntegral(0.5e-3));
        let err = pb
            .solve(&Guess::Auto, &SolveOptions::default())
            .unwrap_err();
        let text = err.to_string();
        assert!(text.contains("integrand 'effort'"), "{what}: {text}");
    }
}
