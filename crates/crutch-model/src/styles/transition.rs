//! The transition event of the crutch styles: strikes (release, keep-both,
//! soft touchdown) and lift-offs between two phase layouts, with their
//! validity inequalities, stated in one event whose row order the solver's
//! iterates depend on.

use num_dual::DualNum;
use ocp_core::{BoundaryArgs, BoundaryFunction};
use serde::{Deserialize, Serialize};

use super::layout::{FloorPoint, Formulation, Layout};
use super::parts::Ctx;
use crate::model::Contact;

/// Which kind of transition an [`Transition`] event implements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum TransitionKind {
    /// Perfectly inelastic strike of `new`; the pre-phase contact `old` is
    /// released (candidate 2 of §4.1).
    StrikeRelease {
        /// Striking contact.
        new: Contact,
        /// Released contact.
        old: Contact,
    },
    /// Strike of `new` keeping `old` closed (candidate 1, into double support).
    StrikeKeepBoth {
        /// Striking contact.
        new: Contact,
        /// Kept contact.
        old: Contact,
    },
    /// Impact-free touchdown of `new` keeping `old` closed (into double
    /// support): the striking contact arrives at rest, `C_new q̇⁻ = 0`, the
    /// velocity is continuous and no impulse acts. This is the keep-both
    /// candidate of §4.1 restricted to a vanishing approach velocity. For
    /// this model the keep-both admissible approach cone
    /// ([`crate::impact::keep_both_cone`]) is empty or a sliver of a few
    /// degrees, so this is nearly the whole set of keep-both consistent
    /// strikes, and it is regular where the
    /// [`TransitionKind::StrikeKeepBoth`] statement is not (its feasible
    /// set has almost no interior).
    SoftStrike {
        /// Touching-down contact.
        new: Contact,
        /// Kept contact.
        old: Contact,
    },
    /// Velocity-continuous lift-off of `old` (end of double support): the
    /// whole contact force vanishes at the end of the pre phase,
    /// `λ_old = (0, 0)` (with the friction cone, `λ_old,y → 0` forces
    /// `λ_old,x → 0`; imposing both keeps the statement regular, see
    /// [`super::parts::ReleaseWindow`]).
    LiftOff {
        /// The contact that opens.
        old: Contact,
    },
    /// Lift-off of `old` by a step of the shoulder moment (end of double
    /// support): position and velocity are continuous, τ may jump at the
    /// event (as at every event, and as at a soft strike, where the new
    /// contact's force may start at any value), and the opening contact's
    /// force just before the event is whatever the double support's
    /// dynamics give (≥ 0 and inside the friction cone, like on every other
    /// point). The event is consistent with the unilateral contact iff the
    /// contact point, released with the post phase's moment, does not
    /// accelerate into the floor: `(C_old q̈⁺ + Ċ_old q̇⁺)_y ≥ 0` (the
    /// complementarity `0 ≤ λ_y ⟂ ÿ_P ≥ 0` on the post side; 1 row). With
    /// a continuous moment this is [`TransitionKind::LiftOff`].
    LiftOffByMomentStep {
        /// The contact that opens.
        old: Contact,
    },
}

/// Options of a transition event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransitionOptions {
    /// Impose the impulse friction cone `|Λx| ≤ μ Λy` on the post contacts.
    pub impulse_friction: bool,
    /// μ.
    pub mu: f64,
    /// Shift of x from pre to post (`L1 + L2` when the event closes the
    /// cycle) in the full formulation; partitioned phases shift implicitly.
    pub shift_stride: bool,
    /// Soft strikes: each component of the touching-down contact's
    /// velocity `C_new q̇⁻` may be up to this large [m/s] (0: at rest, the
    /// exact statement). A positive value is a relaxation for continuation
    /// studies: the residual velocity is dropped without an impulse, which
    /// the drift post-check then reports.
    pub touchdown_speed_tolerance: f64,
    /// Soft strikes: the touchdown speed bound is the static parameter
    /// `p[k]` (δ ≥ 0 [m/s], `|C_new q̇⁻| ≤ δ` per component, 4 rows)
    /// instead of the constant `touchdown_speed_tolerance`: the first stage
    /// of [`crate::styles::FourPhase`]'s touchdown-gap start, which
    /// minimises δ. `None`: the constant.
    pub touchdown_gap: Option<usize>,
    /// Velocity-continuous transitions (soft strikes, lift-offs): each
    /// continuity row (angles \[rad\], rates [rad/s]) may be off by up to this
    /// much (0: exact). A continuation aid only; a solution with a positive
    /// value is not a gait.
    pub continuity_tolerance: f64,
}

/// An event between the end of phase `pre` and the start of phase `post`
/// (endpoints `[end(pre), start(post)]`, event variables = impulses).
///
/// Outputs (in this order; bounds from [`Transition::bounds`]):
/// 1. strikes: `r_new(q⁻) − (X_new, 0)` (2);
/// 2. position continuity: θ (1, four-bar post), angles (3, partitioned
///    post) or `q⁺ = q⁻ − shift` (5, full post);
/// 3. impacts: `M(q)(q̇⁺ − q̇⁻) − Σ Cᵢᵀ Λᵢ` (5); soft strike and lift-off:
///    `q̇⁺ − q̇⁻` (5, full), rates (3) or θ̇ (1, four-bar);
/// 4. impacts: `C_i q̇⁺ = 0` for every post contact not implied by the post
///    layout (2 each); soft strike: the touchdown at rest `C_new q̇⁻ = 0`
///    (2, within ± the tolerance; with a touchdown-gap parameter δ the 4
///    rows `C_new q̇⁻ ∓ δ`);
/// 5. impacts: approach `(C_new q̇⁻)_y ≤ 0` (1);
/// 6. release: old contact separates `(C_old q̇⁺)_y ≥ 0` (1); lift-off: `λ_old⁻ = 0` (2);
///    lift-off by a moment step: the released point accelerates upward,
///    `(C_old q̈⁺ + Ċ_old q̇⁺)_y ≥ 0` (1);
/// 7. optional impulse friction cone (2 per post contact);
/// 8. strikes into a four-bar: the pre pose is in the four-bar's assembly
///    mode, `mode · (signed shoulder offset from the hip → tip line) ≥ 0`
///    (1; [`crate::model::CrutchModel::assembly_side`]). The strike's position rows close
///    the four-bar and θ is continuous, but a closed four-bar has two poses
///    per θ: without this row σ and φ could jump between them at the event.
pub struct Transition {
    /// Context.
    pub ctx: Ctx,
    /// Pre-event phase layout.
    pub pre: Layout,
    /// Post-event phase layout.
    pub post: Layout,
    /// Kind.
    pub kind: TransitionKind,
    /// Floor point of the striking contact (strikes).
    pub new_floor: FloorPoint,
    /// Options.
    pub opts: TransitionOptions,
}

impl Transition {
    /// Contacts carrying impulses (post contacts of a strike), in `v` order.
    pub fn impulse_contacts(&self) -> Vec<Contact> {
        match self.kind {
            TransitionKind::StrikeRelease { new, .. } => vec![new],
            TransitionKind::StrikeKeepBoth { new, old } => vec![new, old],
            TransitionKind::SoftStrike { .. }
            | TransitionKind::LiftOff { .. }
            | TransitionKind::LiftOffByMomentStep { .. } => vec![],
        }
    }

    fn post_velocity_constraints(&self) -> Vec<Contact> {
        if !self.is_impact() || self.post.is_four_bar() {
            // lift-off and soft touchdown: velocity continuity; a four-bar
            // post state satisfies both contact velocities by construction
            return vec![];
        }
        let contacts = &self.post.contacts;
        match self.post.formulation {
            Formulation::Partitioned => match self.kind {
                TransitionKind::LiftOff { .. } => vec![],
                _ => contacts[1..].to_vec(),
            },
            Formulation::Full => match self.kind {
                TransitionKind::LiftOff { .. } => vec![],
                _ => contacts.clone(),
            },
        }
    }

    /// A contact touches down (position condition on the new contact).
    fn is_strike(&self) -> bool {
        !matches!(
            self.kind,
            TransitionKind::LiftOff { .. } | TransitionKind::LiftOffByMomentStep { .. }
        )
    }

    /// An impulsive strike (momentum rows instead of velocity continuity).
    fn is_impact(&self) -> bool {
        matches!(
            self.kind,
            TransitionKind::StrikeRelease { .. } | TransitionKind::StrikeKeepBoth { .. }
        )
    }

    fn is_soft(&self) -> bool {
        matches!(self.kind, TransitionKind::SoftStrike { .. })
    }

    /// A strike into a four-bar post layout: its assembly mode.
    fn strike_mode(&self) -> Option<f64> {
        self.post.four_bar_mode().filter(|_| self.is_strike())
    }

    fn n_pos(&self) -> usize {
        match self.post.formulation {
            _ if self.post.is_four_bar() => 1,
            Formulation::Partitioned => 3,
            Formulation::Full => 5,
        }
    }

    fn n_vel(&self) -> usize {
        if self.is_impact() { 5 } else { self.n_pos() }
    }

    /// `(lower, upper)` of the outputs.
    pub fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let mut lo = Vec::new();
        let mut up = Vec::new();
        let eq = |n: usize, lo: &mut Vec<f64>, up: &mut Vec<f64>| {
            lo.extend(std::iter::repeat_n(0.0, n));
            up.extend(std::iter::repeat_n(0.0, n));
        };
        if self.is_strike() {
            eq(2, &mut lo, &mut up);
        }
        let k = self.opts.continuity_tolerance;
        if k > 0.0 && !self.is_impact() {
            lo.extend(std::iter::repeat_n(-k, self.n_pos() + self.n_vel()));
            up.extend(std::iter::repeat_n(k, self.n_pos() + self.n_vel()));
        } else {
            eq(self.n_pos(), &mut lo, &mut up);
            eq(self.n_vel(), &mut lo, &mut up);
        }
        eq(2 * self.post_velocity_constraints().len(), &mut lo, &mut up);
        if self.is_soft() {
            if self.opts.touchdown_gap.is_some() {
                // v − δ ≤ 0, v + δ ≥ 0 per component
                lo.extend([f64::NEG_INFINITY, f64::NEG_INFINITY, 0.0, 0.0]);
                up.extend([0.0, 0.0, f64::INFINITY, f64::INFINITY]);
            } else {
                let t = self.opts.touchdown_speed_tolerance;
                lo.extend([-t; 2]);
                up.extend([t; 2]);
            }
        }
        match self.kind {
            TransitionKind::StrikeRelease { .. } => {
                lo.push(f64::NEG_INFINITY);
                up.push(0.0);
                lo.push(0.0);
                up.push(f64::INFINITY);
            }
            TransitionKind::StrikeKeepBoth { .. } => {
                lo.push(f64::NEG_INFINITY);
                up.push(0.0);
            }
            TransitionKind::SoftStrike { .. } => {}
            TransitionKind::LiftOff { .. } => eq(2, &mut lo, &mut up),
            TransitionKind::LiftOffByMomentStep { .. } => {
                lo.push(0.0);
                up.push(f64::INFINITY);
            }
        }
        if self.opts.impulse_friction {
            let n = 2 * self.impulse_contacts().len();
            lo.extend(std::iter::repeat_n(f64::NEG_INFINITY, n));
            up.extend(std::iter::repeat_n(0.0, n));
        }
        if self.strike_mode().is_some() {
            lo.push(0.0);
            up.push(f64::INFINITY);
        }
        (lo, up)
    }

    /// A name per output, in the order of [`Transition::bounds`] (for
    /// reports such as the infeasibility diagnosis).
    pub fn output_names(&self) -> Vec<String> {
        let mut n: Vec<String> = Vec::new();
        let add = |k: usize, what: &str, n: &mut Vec<String>| {
            n.extend((0..k).map(|i| format!("{what} {i}")));
        };
        if self.is_strike() {
            n.push("striking point x − floor point [m]".into());
            n.push("striking point height [m]".into());
        }
        add(self.n_pos(), "position continuity", &mut n);
        add(
            self.n_vel(),
            "velocity continuity / impulse balance",
            &mut n,
        );
        add(
            2 * self.post_velocity_constraints().len(),
            "post-impact contact velocity",
            &mut n,
        );
        if self.is_soft() {
            let k = if self.opts.touchdown_gap.is_some() {
                4
            } else {
                2
            };
            add(k, "touchdown velocity", &mut n);
        }
        match self.kind {
            TransitionKind::StrikeRelease { .. } => {
                n.push("striking point's normal velocity before the strike (≤ 0) [m/s]".into());
                n.push("released point's normal velocity after the strike (≥ 0) [m/s]".into());
            }
            TransitionKind::StrikeKeepBoth { .. } => {
                n.push("striking point's normal velocity before the strike (≤ 0) [m/s]".into())
            }
            TransitionKind::SoftStrike { .. } => {}
            TransitionKind::LiftOff { .. } => add(2, "lift-off force", &mut n),
            TransitionKind::LiftOffByMomentStep { .. } => n.push("lift-off acceleration".into()),
        }
        if self.opts.impulse_friction {
            add(
                2 * self.impulse_contacts().len(),
                "impulse friction cone",
                &mut n,
            );
        }
        if self.strike_mode().is_some() {
            n.push("strike mode".into());
        }
        n
    }

    /// Row scaling of the outputs.
    pub fn nominal(&self) -> Vec<f64> {
        let d = &self.ctx.model.derived;
        let mut n = Vec::new();
        if self.is_strike() {
            n.extend([1.0, 1.0]);
        }
        n.extend(std::iter::repeat_n(1.0, self.n_pos()));
        let mom = if self.is_impact() { d.m } else { 1.0 };
        n.extend(std::iter::repeat_n(mom, self.n_vel()));
        n.extend(std::iter::repeat_n(
            1.0,
            2 * self.post_velocity_constraints().len(),
        ));
        if self.is_soft() {
            n.extend(std::iter::repeat_n(
                1.0,
                if self.opts.touchdown_gap.is_some() {
                    4
                } else {
                    2
                },
            ));
        }
        match self.kind {
            TransitionKind::StrikeRelease { .. } => n.extend([1.0, 1.0]),
            TransitionKind::StrikeKeepBoth { .. } => n.push(1.0),
            TransitionKind::SoftStrike { .. } => {}
            TransitionKind::LiftOff { .. } => n.extend([d.m * d.g; 2]),
            TransitionKind::LiftOffByMomentStep { .. } => n.push(d.g),
        }
        if self.opts.impulse_friction {
            n.extend(std::iter::repeat_n(d.m, 2 * self.impulse_contacts().len()));
        }
        if self.strike_mode().is_some() {
            n.push(d.l2s);
        }
        n
    }
}

impl BoundaryFunction for Transition {
    fn num_outputs(&self) -> usize {
        self.bounds().0.len()
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &BoundaryArgs<'_, D>, out: &mut [D]) {
        let m = &self.ctx.model;
        let (pre, post) = (&a.endpoints[0], &a.endpoints[1]);
        let (qm, vm) = self.pre.q_v(m, pre.x, a.p);
        let (qp, vp) = self.post.q_v(m, post.x, a.p);
        let mut o = 0;
        let mut put = |v: D, out: &mut [D]| {
            out[o] = v;
            o += 1;
        };
        if let TransitionKind::StrikeRelease { new, .. }
        | TransitionKind::StrikeKeepBoth { new, .. }
        | TransitionKind::SoftStrike { new, .. } = self.kind
        {
            let r = m.contact_point(new, &qm);
            put(r[0] - self.new_floor.x(a.p), out);
            put(r[1], out);
        }
        let shift = if self.opts.shift_stride {
            a.p[0] + a.p[1]
        } else {
            D::zero()
        };
        match self.post.formulation {
            // θ, the four-bar's coordinate (σ, φ follow from the closure,
            // which the strike position rows make hold for the pre angles)
            _ if self.post.is_four_bar() => put(qp[4] - qm[4], out),
            Formulation::Partitioned => {
                for i in 2..5 {
                    put(qp[i] - qm[i], out);
                }
            }
            Formulation::Full => {
                put(qp[0] - (qm[0] - shift), out);
                for i in 1..5 {
                    put(qp[i] - qm[i], out);
                }
            }
        }
        let imp = self.impulse_contacts();
        if self.is_impact() {
            let mm = m.mass_matrix(&qm);
            let mut r = [D::zero(); 5];
            for i in 0..5 {
                let mut s = D::zero();
                for j in 0..5 {
                    s += mm[i][j] * (vp[j] - vm[j]);
                }
                r[i] = s;
            }
            for (ci, &c) in imp.iter().enumerate() {
                let cj = m.contact_jacobian(c, &qm);
                for i in 0..5 {
                    r[i] -= cj[0][i] * a.v[2 * ci] + cj[1][i] * a.v[2 * ci + 1];
                }
            }
            // all 5 rows: with partitioned post states they determine the 3
            // post rates and the impulses (together with rows 4.)
            r.iter().for_each(|&ri| put(ri, out));
        } else {
            match self.post.formulation {
                _ if self.post.is_four_bar() => put(vp[4] - vm[4], out),
                Formulation::Full => {
                    for i in 0..5 {
                        put(vp[i] - vm[i], out);
                    }
                }
                Formulation::Partitioned => {
                    for i in 2..5 {
                        put(vp[i] - vm[i], out);
                    }
                }
            }
        }
        for c in self.post_velocity_constraints() {
            let cv = m.contact_velocity(c, &qm, &vp);
            put(cv[0], out);
            put(cv[1], out);
        }
        if let TransitionKind::SoftStrike { new, .. } = self.kind {
            // touchdown at rest: the new contact's pre velocity (its force
            // may start at any value ≥ 0: τ can change at the event)
            let cv = m.contact_velocity(new, &qm, &vm);
            if let Some(k) = self.opts.touchdown_gap {
                put(cv[0] - a.p[k], out);
                put(cv[1] - a.p[k], out);
                put(cv[0] + a.p[k], out);
                put(cv[1] + a.p[k], out);
            } else {
                put(cv[0], out);
                put(cv[1], out);
            }
        }
        match self.kind {
            TransitionKind::StrikeRelease { new, old } => {
                put(m.contact_velocity(new, &qm, &vm)[1], out);
                put(m.contact_velocity(old, &qm, &vp)[1], out);
            }
            TransitionKind::StrikeKeepBoth { new, .. } => {
                put(m.contact_velocity(new, &qm, &vm)[1], out);
            }
            TransitionKind::SoftStrike { .. } => {}
            TransitionKind::LiftOff { old } => {
                let idx = self
                    .pre
                    .contacts
                    .iter()
                    .position(|&c| c == old)
                    .unwrap_or(0);
                put(self.pre.lambdas(pre.z)[2 * idx], out);
                put(self.pre.lambdas(pre.z)[2 * idx + 1], out);
            }
            TransitionKind::LiftOffByMomentStep { old } => {
                // the released point's vertical acceleration at the post
                // phase's start, with the post phase's moment
                let acc = self.post.accel(m, &qp, &vp, post.z);
                let cj = m.contact_jacobian(old, &qp);
                let bias = m.contact_bias(old, &qp, &vp);
                let mut ay = bias[1];
                for j in 0..5 {
                    ay += cj[1][j] * acc[j];
                }
                put(ay, out);
            }
        }
        if self.opts.impulse_friction {
            for ci in 0..imp.len() {
                let (lx, ly) = (a.v[2 * ci], a.v[2 * ci + 1]);
                put(lx - ly * self.opts.mu, out);
                put(-lx - ly * self.opts.mu, out);
            }
        }
        if let Some(mode) = self.strike_mode() {
            put(m.assembly_side(&qm) * mode, out);
        }
    }
}
