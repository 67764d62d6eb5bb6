//! Perturbed starts of the two-phase problem, for robustness studies of the
//! solver: the step lengths and phase durations of the default guess scaled
//! by factors drawn in [0.8, 1.2] and constant offsets drawn in [−10°, 10°]
//! added to the three angle states (σ, φ, θ) of each phase. The draws are
//! reproducible from a seed (ChaCha8), so that the same starts can be given
//! to another solver (`benches/casadi_crutch.py --starts FILE` reads the
//! JSON of [`PerturbedStart`]).

use std::sync::Arc;

use ocp_core::Trajectory;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::model::CrutchModel;
use crate::styles::{GaitProblem, GaitStyle, StyleError, StyleOptions, TwoPhase};

/// One perturbed start: the guess's step lengths and durations, and the
/// angle offsets of each phase.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PerturbedStart {
    /// Index of the start in its draw.
    pub start: usize,
    /// Guessed crutch step L₁ (m).
    pub guess_l1_m: f64,
    /// Guessed foot step L₂ (m).
    pub guess_l2_m: f64,
    /// Guessed stance duration T₁ (s).
    pub guess_t1_s: f64,
    /// Guessed swing duration T₃ (s).
    pub guess_t3_s: f64,
    /// Per phase, the offsets of (σ, φ, θ) in rad added to every guess sample
    /// (counter-clockwise positive).
    pub angle_offsets_rad: Vec<[f64; 3]>,
}

/// Draw `n` perturbed starts of `base`'s guess for a style with `phases`
/// phases.
pub fn draw_starts(base: &StyleOptions, seed: u64, n: usize, phases: usize) -> Vec<PerturbedStart> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|start| {
            let mut f = || 1.0 + rng.gen_range(-0.2..0.2);
            let (a, b, c, d) = (f(), f(), f(), f());
            let angle_offsets_rad = (0..phases)
                .map(|_| {
                    let mut o = [0.0; 3];
                    for v in o.iter_mut() {
                        *v = rng.gen_range(-10.0f64..10.0).to_radians();
                    }
                    o
                })
                .collect();
            PerturbedStart {
                start,
                guess_l1_m: base.guess_l1_m * a,
                guess_l2_m: base.guess_l2_m * b,
                guess_t1_s: base.guess_t1_s * c,
                guess_t3_s: base.guess_t3_s * d,
                angle_offsets_rad,
            }
        })
        .collect()
}

impl PerturbedStart {
    /// The two-phase problem of `base` with this start as its guess.
    pub fn two_phase_problem(
        &self,
        model: Arc<CrutchModel>,
        base: &StyleOptions,
    ) -> Result<GaitProblem, StyleError> {
        let opts = StyleOptions {
            guess_l1_m: self.guess_l1_m,
            guess_l2_m: self.guess_l2_m,
            guess_t1_s: self.guess_t1_s,
            guess_t3_s: self.guess_t3_s,
            ..base.clone()
        };
        let mut gp = TwoPhase.build(model, &opts)?;
        for (ph, offs) in gp.guess.phases.iter_mut().zip(&self.angle_offsets_rad) {
            if let Trajectory::Samples { values, .. } = &mut ph.states {
                for v in values.iter_mut() {
                    for (x, o) in v.iter_mut().zip(offs) {
                        *x += o;
                    }
                }
            }
        }
        Ok(gp)
    }
}
