//! The four-phase variant of spec §5.1, with both double-support phases:
//!
//! ```text
//! ph1 stance on feet ──E1 crutch strike, keep both──▶ ph2 double support (T2 ≥ T_min)
//!   ──lift-off of the feet (λ_F = 0, velocity continuous)──▶ ph3 swing on crutches
//!   ──E2 foot strike, keep both──▶ ph4 double support (T4 ≥ T_min)
//!   ──lift-off of the crutches (λ_T = 0)──▶ periodicity
//! ```
//!
//! # The strikes into double support
//!
//! A keep-both strike is consistent iff both normal impulses are ≥ 0
//! (§4.1). They are linear in the striking contact's approach velocity `w`,
//! and for this model the two have opposite signs for almost every
//! approaching direction ([`crate::impact::keep_both_cone`]): at the
//! two-phase optimum's strike poses the admissible cone is 0.06° wide at
//! crutch strike and 1.65° at foot strike, a sliver of nearly horizontal,
//! backward-sliding approaches; over the pose grid σ ∈ ±40°,
//! φ ∈ [−40°, 20°], θ ∈ ±40° it is at most 13.8° (crutch strike) and 49°
//! (foot strike) wide. So apart from that grazing sliver, the only keep-both
//! consistent strike is a touchdown at rest, `w = 0`, with zero impulse.
//! Stated with impulse variables and the validity inequalities
//! ([`TouchdownKind::KeepBothImpact`]) the feasible set is that sliver,
//! nearly without interior, and the interior-point method ends in
//! `RestorationFailed`; the touchdown at rest ([`TouchdownKind::Soft`], the
//! default: [`TransitionKind::SoftStrike`], `C_new q̇⁻ = 0`, velocity
//! continuous) is regular. The post-checks report the cone width at the
//! solution's strike poses.
//!
//! Measured (crate README, `examples/four_phase_study.rs`): with the touchdown
//! relaxed to a residual contact speed of 0.5–1 m/s the four-phase problem
//! solves (J = 1423 against 1039 for the two-phase gait, T2 on its lower
//! bound); tightening the touchdown makes it ever more expensive and below
//! 0.1 m/s no solution is found.
//!
//! In the double-support phases the anchor contact (the one that lifts off
//! at the end) defines `x, y` (partitioned) and the second contact is
//! enforced at acceleration level, `C q̈ + Ċ q̇ = 0`, with its position and
//! velocity invariants set by the strike (index-1 form; its drift is
//! checked afterwards). At the lift-off the whole force of the opening
//! contact vanishes, and its unilateral and friction rows are windowed off
//! the end point ([`super::parts::ReleaseWindow`]).

use std::sync::Arc;

use ocp_core::{Endpoint, Event, Problem, ProblemGuess};

use super::parts::{FloorPoint, Transition, TransitionKind, TransitionOptions};
use super::two_phase::{add_cost_and_prescriptions, add_step_lengths, guess_steps, impulse_vars};
use super::{
    EventInfo, GaitProblem, GaitStyle, KeyPoses, PhaseInfo, StyleError, StyleOptions,
    add_contact_phase, layout_of, phase_guess_from_angles, piecewise_angles,
};
use crate::config::TouchdownKind;
use crate::model::{Contact, CrutchModel, Phase};

/// Four-phase swing-through gait with double support (keep-both impacts).
#[derive(Clone, Copy, Debug, Default)]
pub struct FourPhase;

impl GaitStyle for FourPhase {
    fn name(&self) -> &'static str {
        "four-phase"
    }

    fn build(
        &self,
        model: Arc<CrutchModel>,
        opts: &StyleOptions,
    ) -> Result<GaitProblem, StyleError> {
        opts.validate()?;
        let d = &model.derived;
        let mg = d.m * d.g;
        let seq = [
            (Phase::StanceOnFeet, "stance on feet"),
            (Phase::DoubleSupport1, "double support 1"),
            (Phase::SwingOnCrutches, "swing on crutches"),
            (Phase::DoubleSupport2, "double support 2"),
        ];
        let layouts: Vec<_> = seq
            .iter()
            .map(|(ph, _)| layout_of(*ph, opts.formulation))
            .collect();
        let mut pb = Problem::new("crutch swing-through, four-phase");
        add_step_lengths(&mut pb, opts);
        let mut idx = Vec::new();
        for (k, (ph, name)) in seq.iter().enumerate() {
            let double = matches!(ph, Phase::DoubleSupport1 | Phase::DoubleSupport2);
            let (n, dur) = if double {
                (opts.double_support_intervals, opts.bounds.double_support_s)
            } else {
                (opts.intervals, opts.bounds.single_support_s)
            };
            // the anchor of a double support lifts off at its end
            let lifts_off = double.then(|| ph.contacts()[0]);
            idx.push(add_contact_phase(
                &mut pb,
                &model,
                name,
                &layouts[k],
                n,
                dur,
                &opts.bounds,
                opts.clearance_relaxation_m,
                lifts_off,
            )?);
        }
        let ctx = super::parts::Ctx {
            model: model.clone(),
        };
        let topts = |shift| TransitionOptions {
            impulse_friction: opts.impulse_friction,
            mu: model.params.friction_coefficient,
            shift_stride: shift,
            touchdown_speed_tolerance: opts.touchdown_speed_tolerance_m_per_s,
        };
        let strike = |new, old| match opts.touchdown {
            TouchdownKind::Soft => TransitionKind::SoftStrike { new, old },
            TouchdownKind::KeepBothImpact => TransitionKind::StrikeKeepBoth { new, old },
        };
        let (e1_name, e2_name) = match opts.touchdown {
            TouchdownKind::Soft => ("E1 crutch touchdown (soft)", "E2 foot touchdown (soft)"),
            TouchdownKind::KeepBothImpact => {
                ("E1 crutch strike (keep both)", "E2 foot strike (keep both)")
            }
        };
        let transitions = [
            (
                e1_name,
                0,
                1,
                strike(Contact::Tip, Contact::Foot),
                FloorPoint::L1,
                false,
            ),
            (
                "lift-off feet",
                1,
                2,
                TransitionKind::LiftOff { old: Contact::Foot },
                FloorPoint::L1,
                false,
            ),
            (
                e2_name,
                2,
                3,
                strike(Contact::Foot, Contact::Tip),
                FloorPoint::Stride,
                false,
            ),
            (
                "lift-off crutches",
                3,
                0,
                TransitionKind::LiftOff { old: Contact::Tip },
                FloorPoint::Origin,
                true,
            ),
        ];
        let mut strikes = Vec::new();
        let mut event_variables: Vec<Option<Vec<f64>>> = vec![None; pb.events().len()];
        for (name, a, b, kind, floor, shift) in transitions {
            let tr = Transition {
                ctx: ctx.clone(),
                pre: layouts[a].clone(),
                post: layouts[b].clone(),
                kind,
                new_floor: floor,
                opts: topts(shift),
            };
            let (lo, hi) = tr.bounds();
            let nom = tr.nominal();
            let mut ev = Event::new(
                name,
                vec![Endpoint::end(idx[a]), Endpoint::start(idx[b])],
                tr,
                lo,
                hi,
            )
            .with_nominal(nom);
            if let TransitionKind::StrikeKeepBoth { new, old } = kind {
                let tag = |c: Contact| if c == Contact::Tip { "T" } else { "F" };
                let mut vars = impulse_vars(tag(new), mg);
                vars.extend(impulse_vars(tag(old), mg));
                ev = ev.with_variables(vars);
                let e = pb.add_event(ev);
                strikes.push(EventInfo {
                    name: name.into(),
                    index: e,
                    pre_phase: idx[a],
                    post_phase: idx[b],
                    new,
                    old,
                    release: false,
                    soft: false,
                });
                event_variables.resize(e + 1, None);
                event_variables[e] = Some(vec![-0.02 * mg, 0.07 * mg, 0.0, 0.01 * mg]);
            } else if let TransitionKind::SoftStrike { new, old } = kind {
                let e = pb.add_event(ev);
                strikes.push(EventInfo {
                    name: name.into(),
                    index: e,
                    pre_phase: idx[a],
                    post_phase: idx[b],
                    new,
                    old,
                    release: false,
                    soft: true,
                });
                event_variables.resize(e + 1, None);
            } else {
                let e = pb.add_event(ev);
                event_variables.resize(e + 1, None);
            }
        }
        add_cost_and_prescriptions(&mut pb, opts, 4);

        let (l1, l2, t1, t3) = guess_steps(opts);
        let t2 = opts.guess_double_support_s.clamp(
            opts.bounds.double_support_s[0],
            opts.bounds.double_support_s[1],
        );
        let poses = KeyPoses::new(&model, l1, l2)?;
        let p = [l1, l2];
        let half = [0.0, 0.5 * mg, 0.0, 0.5 * mg];
        let guesses = vec![
            phase_guess_from_angles(&model, &layouts[0], &p, t1, &[0.0, mg], |t| {
                piecewise_angles(&[poses.a, poses.m1, poses.b], t1, t)
            }),
            phase_guess_from_angles(&model, &layouts[1], &p, t2, &half, |_| poses.b),
            phase_guess_from_angles(&model, &layouts[2], &p, t3, &[0.0, mg], |t| {
                piecewise_angles(&[poses.b, poses.m3, poses.a], t3, t)
            }),
            phase_guess_from_angles(&model, &layouts[3], &p, t2, &half, |_| poses.a),
        ];
        event_variables.resize(pb.events().len(), None);
        let guess = ProblemGuess {
            phases: guesses,
            // L1, L2, then the duration copies of ph1..ph4 (clearance, release windows)
            parameters: Some(vec![l1, l2, t1, t2, t3, t2]),
            event_variables,
        };
        let phases = seq
            .iter()
            .zip(layouts)
            .map(|((ph, name), layout)| PhaseInfo {
                name: (*name).into(),
                phase: *ph,
                layout,
            })
            .collect();
        Ok(GaitProblem {
            style: self.name().into(),
            problem: pb,
            guess,
            phases,
            strikes,
            cost_scale: opts.cost_scale,
            model,
        })
    }
}

impl FourPhase {
    /// Replace the guess of a built four-phase problem `gp4` by one made
    /// from a solved two-phase gait (`two`: its problem and solution): ph1
    /// and ph3 are the two-phase phases; ph2 and ph4 hold the strike poses
    /// for `t_double` seconds with the rates of the keep-both impact map at
    /// the two-phase pre-impact states, λ split equally between the
    /// contacts; impulses from those keep-both maps; L1, L2 from the
    /// two-phase solution.
    pub fn guess_from_two_phase(
        gp4: &mut GaitProblem,
        two: &GaitProblem,
        sol: &ocp_core::Solution,
        t_double: f64,
    ) {
        use ocp_core::{PhaseGuess, Trajectory};
        let m = two.model.as_ref();
        let mg = m.derived.m * m.derived.g;
        let p = sol.parameters.clone();
        let copy = |k: usize| {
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
        };
        let hold = |k_pre: usize, layout: &super::parts::Layout, new: Contact, old: Contact| {
            let ph = &sol.phases[k_pre];
            let last = ph.tau.len() - 1;
            let (q, v) = two.phases[k_pre].layout.q_v(m, &ph.states[last], &p);
            let (vp, imp) = crate::impact::impact_velocities(m, &q, &v, &[new, old])
                .unwrap_or((v, vec![0.0; 4]));
            let x = layout.states_from(&q, &vp);
            let z = layout.algebraics_from(&[0.0; 5], &[0.0, 0.5 * mg, 0.0, 0.5 * mg]);
            let g = PhaseGuess {
                initial_time: None,
                duration: Some(t_double),
                states: Trajectory::Constant(x),
                controls: Trajectory::Constant(ph.controls[last].clone()),
                algebraics: Trajectory::Constant(z),
            };
            (g, imp)
        };
        let (g2, imp1) = hold(0, &gp4.phases[1].layout, Contact::Tip, Contact::Foot);
        let (g4, imp2) = hold(1, &gp4.phases[3].layout, Contact::Foot, Contact::Tip);
        gp4.guess.phases = vec![copy(0), g2, copy(1), g4];
        // two-phase p = [L1, L2, T1, T3]; four-phase p = [L1, L2, T1, T2, T3, T4]
        gp4.guess.parameters = Some(vec![p[0], p[1], p[2], t_double, p[3], t_double]);
        for (e, imp) in gp4.strikes.iter().zip([imp1, imp2]) {
            if e.soft {
                continue;
            }
            if let Some(slot) = gp4.guess.event_variables.get_mut(e.index) {
                *slot = Some(imp);
            }
        }
    }
}
