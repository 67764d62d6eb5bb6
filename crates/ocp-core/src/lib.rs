//! # ocp-core
//!
//! Multiphase optimal-control problems transcribed by direct collocation
//! (trapezoidal or separated Hermite–Simpson) into a sparse NLP with exact
//! first and second derivatives, solved by [`nlp_ipm`].
//!
//! ```text
//! Problem ── phases (states, controls, algebraics, dynamics, path, integrands)
//!         ── parameters, events, objective
//!   │  Problem::transcribe(meshes, transcription, guess)
//!   ▼
//! OcpNlp: nlp_ipm::NlpProblem (layout documented in [`nlp`])
//!   │  nlp_ipm::solve
//!   ▼
//! Solution (grid, interpolation, JSON/CSV, warm starts) ── refine::refine / refine::continuation / refine::convergence_study
//! ```
//!
//! User functions are written once, generic over
//! `D: num_dual::DualNum<Primitive = f64> + Copy` ([`PhaseFunction`],
//! [`BoundaryFunction`]).
//!
//! ```no_run
//! use ocp_core::*;
//! use num_dual::DualNum;
//!
//! // ẋ = v, v̇ = u
//! struct DoubleIntegrator;
//! impl PhaseFunction for DoubleIntegrator {
//!     fn num_outputs(&self) -> usize { 2 }
//!     fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
//!         out[0] = a.x[1];
//!         out[1] = a.u[0];
//!     }
//! }
//! struct Effort; // integrand u²
//! impl PhaseFunction for Effort {
//!     fn num_outputs(&self) -> usize { 1 }
//!     fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
//!         out[0] = a.u[0] * a.u[0];
//!     }
//! }
//! struct HalfIntegral; // J = ½ ∫u² dt
//! impl BoundaryFunction for HalfIntegral {
//!     fn num_outputs(&self) -> usize { 1 }
//!     fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &BoundaryArgs<'_, D>, out: &mut [D]) {
//!         out[0] = a.integrals[0][0] * 0.5;
//!     }
//! }
//!
//! let mut ph = Phase::new("phase", Mesh::uniform(40).unwrap());
//! ph.add_state(Variable::new("x").fixed_initial(0.0).fixed_final(0.0).bounds(f64::NEG_INFINITY, 1.0 / 9.0));
//! ph.add_state(Variable::new("v").fixed_initial(1.0).fixed_final(-1.0));
//! ph.add_control(Variable::new("u"));
//! ph.set_duration(TimeSpec::fixed(1.0));
//! ph.set_dynamics(DoubleIntegrator);
//! ph.add_integrand(&["effort"], Effort);
//! let mut pb = Problem::new("bryson-denham");
//! pb.add_phase(ph);
//! pb.set_objective(vec![], HalfIntegral);
//! let sol = pb.solve(&Guess::Auto, &SolveOptions::default()).unwrap();
//! println!("J = {}", sol.objective);
//! ```

mod ad;
pub mod diagnose;
pub mod error;
pub mod functions;
pub mod guess;
pub mod mesh;
pub mod nlp;
pub mod periodic;
pub mod problem;
pub mod problems;
pub mod refine;
pub mod solution;
mod solve;
pub mod transcription;

pub use diagnose::{Diagnosis, DiagnosisOptions, GroupKind, GroupViolation};
pub use error::{OcpError, Result};
pub use functions::{BoundaryArgs, BoundaryFunction, EndpointArgs, PhaseFunction, PointArgs};
pub use guess::{Guess, PhaseGuess, ProblemGuess, Trajectory};
pub use mesh::Mesh;
pub use nlp::{Layout, OcpNlp, PhaseLayout};
pub use nlp_ipm;
pub use num_dual;
pub use periodic::{PeriodicRow, Periodicity};
pub use problem::{Endpoint, Event, Phase, Problem, Side, TimeSpec, Variable};
pub use solution::{PhaseSolution, Solution};
pub use solve::SolveOptions;
pub use transcription::{
    Defect, Discretization, HermiteSimpson, Transcription, TranscriptionKind, Trapezoidal,
};

/// Number of threads the parallel NLP evaluations use (the current rayon
/// pool; set `RAYON_NUM_THREADS` or run inside a `rayon::ThreadPool` to
/// change it).
pub fn num_threads() -> usize {
    rayon::current_num_threads()
}
