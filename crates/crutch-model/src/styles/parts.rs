//! Building blocks shared by gait styles: how the NLP variables of a phase
//! map to the model's `(q, q̇, q̈, λ)` (the phase [`Layout`]), and the
//! phase functions (dynamics, path constraints, integrands, outputs) and
//! boundary functions (impacts, lift-off, periodicity, objective) written
//! once, generic over the number type.
//!
//! A new gait style composes these parts into an `ocp_core::Problem`; it
//! does not need to touch the existing styles.

use std::sync::Arc;

use num_dual::DualNum;
use ocp_core::{BoundaryArgs, BoundaryFunction, PhaseFunction, PointArgs};
use serde::{Deserialize, Serialize};

pub use gait_core::path::{
    DurationCopy, ENDPOINT_WINDOW, EndpointAlgebraics, FrictionCone, InputContinuity,
    ReleaseWindow, endpoint_window,
};

use crate::model::{Contact, CrutchModel};

/// How the dynamics of a phase are written in collocation (spec §5.3):
/// `Partitioned` (coordinate partitioning, option 4, default: states are the
/// three angles and their rates, `x, y, ẋ, ẏ, ẍ, ÿ` follow from the phase's
/// anchor contact, no drift by construction) or `Full` (full coordinates,
/// index-1 form with the invariants at the first node only, option 3: drifts,
/// the post-checks flag it).
pub type Formulation = crate::config::FormulationKind;

/// Horizontal position of a contact on the floor, in cycle coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FloorPoint {
    /// `X_f = 0` (feet of the current stride).
    Origin,
    /// `X_c = L1` (crutch placement), `L1 = p[0]`.
    L1,
    /// `X_f' = L1 + L2` (next foot placement), `L2 = p[1]`.
    Stride,
}

impl FloorPoint {
    /// The x coordinate \[m\] from the static parameters `p = [L1, L2, …]`.
    pub fn x<D: DualNum<Primitive = f64> + Copy>(self, p: &[D]) -> D {
        match self {
            FloorPoint::Origin => D::zero(),
            FloorPoint::L1 => p[0],
            FloorPoint::Stride => p[0] + p[1],
        }
    }
}

/// Variable layout of one phase: formulation, contacts, anchor.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Layout {
    /// Formulation.
    pub formulation: Formulation,
    /// Contacts closed in this phase, in the order of λ in `z`; the first
    /// is the anchor (partitioned formulation).
    pub contacts: Vec<Contact>,
    /// Floor position of each contact of `contacts`.
    pub floor: Vec<FloorPoint>,
    /// Four-bar (double support): its assembly mode; ignored otherwise.
    #[serde(default = "default_assembly")]
    pub assembly: crate::config::AssemblyMode,
    /// Single support, contact-implicit statement: the swinging contact may
    /// also touch the floor and carry a force during the phase, under
    /// complementarity ([`PotentialContact`]); its λ follows the closed
    /// contacts' in `z`. `None`: the swinging contact carries nothing.
    #[serde(default)]
    pub potential: Option<Potential>,
}

/// A potential contact of a contact-implicit single support.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Potential {
    /// The contact (the phase's swinging one).
    pub contact: Contact,
    /// Scholtes relaxation ε of the complementarity rows (dimensionless,
    /// ≥ 0; see [`PotentialContact`]).
    pub epsilon: f64,
}

fn default_assembly() -> crate::config::AssemblyMode {
    crate::config::AssemblyMode::ShoulderFlexed
}

impl Layout {
    /// True for a closed four-bar in minimal coordinates: the partitioned
    /// formulation of a phase with two closed contacts (double support).
    /// Its only coordinate is the leg angle θ ([`CrutchModel::four_bar_pose`]):
    /// both contacts hold at position level at every point, so nothing
    /// drifts.
    pub fn is_four_bar(&self) -> bool {
        self.formulation == Formulation::Partitioned && self.contacts.len() == 2
    }
    /// Number of states (2 four-bar, 6 partitioned, 10 full).
    pub fn num_states(&self) -> usize {
        2 * self.num_accels()
    }
    /// Number of accelerations among the algebraics (1, 3 or 5).
    pub fn num_accels(&self) -> usize {
        match self.formulation {
            _ if self.is_four_bar() => 1,
            Formulation::Partitioned => 3,
            Formulation::Full => 5,
        }
    }
    /// Four-bar: the sign of its assembly mode (`mode` of
    /// [`CrutchModel::four_bar_pose`]); `None` for other layouts.
    pub fn four_bar_mode(&self) -> Option<f64> {
        self.is_four_bar().then(|| self.assembly.sign())
    }
    /// Four-bar: feet and tip floor points `[foot, tip]` [m] and the
    /// assembly mode's sign.
    fn four_bar_frame<D: DualNum<Primitive = f64> + Copy>(&self, p: &[D]) -> ([D; 2], [D; 2], f64) {
        let (fi, ti) = if self.contacts[0] == Contact::Foot {
            (0, 1)
        } else {
            (1, 0)
        };
        (
            [self.floor[fi].x(p), D::zero()],
            [self.floor[ti].x(p), D::zero()],
            self.assembly.sign(),
        )
    }
    /// Number of algebraic variables (accelerations + 2 per contact,
    /// closed or potential).
    pub fn num_algebraics(&self) -> usize {
        self.num_accels() + 2 * (self.contacts.len() + usize::from(self.potential.is_some()))
    }
    /// Contacts whose forces enter the equations of motion: the closed ones
    /// and the potential one, in the order of λ in `z`.
    pub fn force_contacts(&self) -> Vec<Contact> {
        let mut c = self.contacts.clone();
        c.extend(self.potential.map(|p| p.contact));
        c
    }
    /// Contacts enforced at acceleration level (all but the anchor when
    /// partitioned, all when full).
    pub fn acceleration_contacts(&self) -> &[Contact] {
        if self.is_four_bar() {
            return &[];
        }
        match self.formulation {
            Formulation::Partitioned => &self.contacts[1..],
            Formulation::Full => &self.contacts[..],
        }
    }
    /// The contact that swings (needs clearance), if exactly one is closed.
    pub fn swinging(&self) -> Option<Contact> {
        match self.contacts.as_slice() {
            [Contact::Foot] => Some(Contact::Tip),
            [Contact::Tip] => Some(Contact::Foot),
            _ => None,
        }
    }

    /// Full `(q, q̇)` from the states `x` and parameters `p`.
    pub fn q_v<D: DualNum<Primitive = f64> + Copy>(
        &self,
        model: &CrutchModel,
        x: &[D],
        p: &[D],
    ) -> ([D; 5], [D; 5]) {
        let (q, v, _) = self.q_v_margin(model, x, p);
        (q, v)
    }

    /// Like [`Layout::q_v`], with the four-bar's closure margin `h²` \[m²\] of
    /// [`CrutchModel::four_bar_pose`] (distance² of the shoulder from the
    /// hip → tip line; must stay positive); `None` for other layouts.
    pub fn q_v_margin<D: DualNum<Primitive = f64> + Copy>(
        &self,
        model: &CrutchModel,
        x: &[D],
        p: &[D],
    ) -> ([D; 5], [D; 5], Option<D>) {
        if self.is_four_bar() {
            let (foot, tip, mode) = self.four_bar_frame(p);
            let (q, h2) = model.four_bar_pose(x[0], foot, tip, mode);
            let v = model.four_bar_velocity(&q, x[1]);
            return (q, v, Some(h2));
        }
        let (q, v) = match self.formulation {
            Formulation::Partitioned => {
                let (q, v, _, _) = self.anchored(model, x, p);
                (q, v)
            }
            Formulation::Full => {
                let mut q = [D::zero(); 5];
                let mut v = [D::zero(); 5];
                q.copy_from_slice(&x[..5]);
                v.copy_from_slice(&x[5..10]);
                (q, v)
            }
        };
        (q, v, None)
    }

    /// Partitioned single support: `(q, q̇)` with the anchor's Jacobian `C`
    /// and `Ċ q̇`, from one kinematics pass
    /// ([`CrutchModel::anchored_state`]).
    #[allow(clippy::type_complexity)]
    pub fn anchored<D: DualNum<Primitive = f64> + Copy>(
        &self,
        model: &CrutchModel,
        x: &[D],
        p: &[D],
    ) -> ([D; 5], [D; 5], [[D; 5]; 2], [D; 2]) {
        let pt = [self.floor[0].x(p), D::zero()];
        model.anchored_state(
            &[x[0], x[1], x[2]],
            &[x[3], x[4], x[5]],
            self.contacts[0],
            pt,
        )
    }

    /// Full accelerations q̈ from `(q, q̇)` and the algebraics `z`.
    pub fn accel<D: DualNum<Primitive = f64> + Copy>(
        &self,
        model: &CrutchModel,
        q: &[D; 5],
        v: &[D; 5],
        z: &[D],
    ) -> [D; 5] {
        if self.is_four_bar() {
            return model.four_bar_acceleration(q, v, z[0]);
        }
        match self.formulation {
            Formulation::Partitioned => {
                model.consistent_acceleration(q, v, &[z[0], z[1], z[2]], self.contacts[0])
            }
            Formulation::Full => {
                let mut a = [D::zero(); 5];
                a.copy_from_slice(&z[..5]);
                a
            }
        }
    }

    /// The contact forces λ (2 per contact) within `z`.
    pub fn lambdas<'a, D>(&self, z: &'a [D]) -> &'a [D] {
        &z[self.num_accels()..]
    }

    /// States from a full `(q, q̇)` (for initial guesses).
    pub fn states_from(&self, q: &[f64; 5], v: &[f64; 5]) -> Vec<f64> {
        if self.is_four_bar() {
            return vec![q[4], v[4]];
        }
        match self.formulation {
            Formulation::Partitioned => vec![q[2], q[3], q[4], v[2], v[3], v[4]],
            Formulation::Full => q.iter().chain(v.iter()).copied().collect(),
        }
    }

    /// Algebraics from full accelerations and forces (for initial guesses).
    pub fn algebraics_from(&self, a: &[f64; 5], lambda: &[f64]) -> Vec<f64> {
        let mut z: Vec<f64> = match self.formulation {
            _ if self.is_four_bar() => vec![a[4]],
            Formulation::Partitioned => a[2..].to_vec(),
            Formulation::Full => a.to_vec(),
        };
        z.extend_from_slice(lambda);
        z
    }
}

/// Shared context of all functions of a problem.
#[derive(Clone, Debug)]
pub struct Ctx {
    /// The model.
    pub model: Arc<CrutchModel>,
}

/// Explicit dynamics `ẋ = [q̇ or rates; accelerations]`, accelerations from z.
pub struct Dynamics {
    /// Layout of the phase.
    pub layout: Layout,
}

impl PhaseFunction for Dynamics {
    fn num_outputs(&self) -> usize {
        self.layout.num_states()
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
        let nq = self.layout.num_accels();
        out[..nq].copy_from_slice(&a.x[nq..2 * nq]);
        out[nq..2 * nq].copy_from_slice(&a.z[..nq]);
    }
}

/// The equations of motion as path equalities: `M q̈ + k − kᵉ − R τ − Cᵀ λ = 0`
/// (5 rows), plus `C q̈ + Ċ q̇ = 0` (2 rows) per acceleration-level contact.
pub struct Eom {
    /// Context.
    pub ctx: Ctx,
    /// Layout of the phase.
    pub layout: Layout,
}

impl Eom {
    /// Row scaling: body weight for the force rows, m g l1 for the moment rows,
    /// g for the acceleration constraints.
    pub fn nominal(&self) -> Vec<f64> {
        let d = &self.ctx.model.derived;
        let w = d.m * d.g;
        let mut n = vec![w, w, w * 0.2, w * 0.2, w * 0.2];
        n.extend(std::iter::repeat_n(
            d.g,
            2 * self.layout.acceleration_contacts().len(),
        ));
        n
    }
}

impl PhaseFunction for Eom {
    fn num_outputs(&self) -> usize {
        5 + 2 * self.layout.acceleration_contacts().len()
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
        let m = &self.ctx.model;
        let single_partitioned =
            self.layout.formulation == Formulation::Partitioned && !self.layout.is_four_bar();
        // a partitioned single support: one kinematics pass gives q, q̇, the
        // anchor's C and Ċ q̇ for the accelerations and the residual
        let (q, v, anchor) = if single_partitioned {
            let (q, v, cj, bias) = self.layout.anchored(m, a.x, a.p);
            (q, v, Some((cj, bias)))
        } else {
            let (q, v) = self.layout.q_v(m, a.x, a.p);
            (q, v, None)
        };
        let acc = match &anchor {
            Some((cj, bias)) => {
                CrutchModel::complete_from_angles(cj, bias, &[a.z[0], a.z[1], a.z[2]])
            }
            None => self.layout.accel(m, &q, &v, a.z),
        };
        // the closed contacts, plus the potential one (no allocation
        // without it: this runs at every point of every evaluation)
        let with_potential;
        let contacts: &[Contact] = if self.layout.potential.is_some() {
            with_potential = self.layout.force_contacts();
            &with_potential
        } else {
            &self.layout.contacts
        };
        let r = m.eom_residual_with(
            &q,
            &v,
            &acc,
            a.u[0],
            contacts,
            anchor.as_ref().map(|(cj, _)| cj),
            self.layout.lambdas(a.z),
        );
        out[..5].copy_from_slice(&r);
        for (i, &c) in self.layout.acceleration_contacts().iter().enumerate() {
            let cj = m.contact_jacobian(c, &q);
            let b = m.contact_bias(c, &q, &v);
            for row in 0..2 {
                let mut s = b[row];
                for j in 0..5 {
                    s += cj[row][j] * acc[j];
                }
                out[5 + 2 * i + row] = s;
            }
        }
    }
}

/// Joint angles `[θ − φ (hip flexion), σ − φ (shoulder flexion)]` \[rad\], and for
/// the partitioned formulation also `[x, y, ẋ, ẏ]` (dependent coordinates);
/// for a four-bar also `[σ, φ, σ̇, φ̇, h²]` (the dependent angles and rates,
/// and the closure margin of [`Layout::q_v_margin`]).
pub struct Kinematics {
    /// Context.
    pub ctx: Ctx,
    /// Layout of the phase.
    pub layout: Layout,
}

impl PhaseFunction for Kinematics {
    fn num_outputs(&self) -> usize {
        match self.layout.formulation {
            _ if self.layout.is_four_bar() => 11,
            Formulation::Partitioned => 6,
            Formulation::Full => 2,
        }
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
        let (q, v, margin) = self.layout.q_v_margin(&self.ctx.model, a.x, a.p);
        out[0] = q[4] - q[3];
        out[1] = q[2] - q[3];
        if self.layout.formulation == Formulation::Partitioned {
            out[2] = q[0];
            out[3] = q[1];
            out[4] = v[0];
            out[5] = v[1];
        }
        if let Some(h2) = margin {
            out[6] = q[2];
            out[7] = q[3];
            out[8] = v[2];
            out[9] = v[3];
            out[10] = h2;
        }
    }
}

/// The potential contact of a contact-implicit single support
/// ([`Layout::potential`]) under Scholtes-relaxed complementarity, 5 rows
/// per point:
/// 1. friction cone `λx − μ λy ≤ 0`; 2. `−λx − μ λy ≤ 0`;
/// 3. no force at a distance: `(λy / m g)(y_P / 0.1 m) ≤ ε`;
/// 4. no slip under load: `|(λy / m g)(ẋ_P / 1 m/s)| ≤ ε`;
/// 5. at rest vertically under load: `|(λy / m g)(ẏ_P / 1 m/s)| ≤ ε` (the
///    end point, on the floor by the strike event, may still be moving).
///
/// With `λy ≥ 0` (variable bound) and the clearance `y_P ≥ 0` these are the
/// contact conditions of a unilateral, sticking hinge: as ε → 0 the point
/// carries a force only while it rests on the floor. A touchdown during
/// the phase is therefore at rest (collocation has no velocity jumps), as
/// in the four-phase style's soft strikes.
pub struct PotentialContact {
    /// Context.
    pub ctx: Ctx,
    /// Layout of the phase (its `potential` is the contact).
    pub layout: Layout,
    /// μ.
    pub mu: f64,
}

impl PotentialContact {
    /// `(lower, upper)` of the rows.
    pub fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let e = self.layout.potential.map_or(0.0, |p| p.epsilon);
        (
            vec![
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
                -e,
                -e,
            ],
            vec![0.0, 0.0, e, e, e],
        )
    }
}

impl PhaseFunction for PotentialContact {
    fn num_outputs(&self) -> usize {
        5
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
        let m = &self.ctx.model;
        let Some(c) = self.layout.potential.map(|p| p.contact) else {
            out.iter_mut().for_each(|o| *o = D::zero());
            return;
        };
        let (q, v) = self.layout.q_v(m, a.x, a.p);
        let k = self.layout.num_accels() + 2 * self.layout.contacts.len();
        let (lx, ly) = (a.z[k], a.z[k + 1]);
        let mg = m.derived.m * m.derived.g;
        let y = m.contact_point(c, &q)[1];
        let vp = m.contact_velocity(c, &q, &v);
        out[0] = lx - ly * self.mu;
        out[1] = -lx - ly * self.mu;
        out[2] = ly / mg * y * 10.0;
        out[3] = ly / mg * vp[0];
        out[4] = ly / mg * vp[1];
    }
}

/// Height of a (swinging) contact point above the floor \[m\].
pub struct Clearance {
    /// Context.
    pub ctx: Ctx,
    /// Layout of the phase.
    pub layout: Layout,
    /// The swinging contact.
    pub point: Contact,
    /// Index in `p` of a copy of this phase's duration (see
    /// [`DurationCopy`]): with it, the end points of the phase (where the
    /// contact is on the floor by the events) get the height offset
    /// `endpoint_offset`, so the inequality is imposed on interior points only.
    pub duration_param: Option<usize>,
    /// Offset added at the two end points \[m\].
    pub endpoint_offset: f64,
}

impl PhaseFunction for Clearance {
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
        let (q, _) = self.layout.q_v(&self.ctx.model, a.x, a.p);
        let mut g = self.ctx.model.contact_point(self.point, &q)[1];
        if let Some(k) = self.duration_param {
            g += endpoint_window(a.t, a.p[k]) * self.endpoint_offset;
        }
        out[0] = g;
    }
}

/// Integrands `[τ², τ (σ̇ − φ̇)]`: effort and shoulder power [N² m², W].
pub struct EffortAndPower {
    /// Context.
    pub ctx: Ctx,
    /// Layout of the phase.
    pub layout: Layout,
}

impl PhaseFunction for EffortAndPower {
    fn num_outputs(&self) -> usize {
        2
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
        let tau = a.u[0];
        let (_, v) = self.layout.q_v(&self.ctx.model, a.x, a.p);
        out[0] = tau * tau;
        out[1] = tau * (v[2] - v[3]);
    }
}

/// Output quantities exported with the solution.
pub struct Outputs {
    /// Context.
    pub ctx: Ctx,
    /// Layout of the phase.
    pub layout: Layout,
}

/// Names of [`Outputs`].
pub const OUTPUT_NAMES: [&str; 14] = [
    "x",
    "y",
    "sigma",
    "phi",
    "theta",
    "xd",
    "yd",
    "sigmad",
    "phid",
    "thetad",
    "tip_y",
    "foot_y",
    "hip_moment",
    "energy",
];

impl PhaseFunction for Outputs {
    fn num_outputs(&self) -> usize {
        OUTPUT_NAMES.len()
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
        let m = &self.ctx.model;
        let (q, v) = self.layout.q_v(m, a.x, a.p);
        out[..5].copy_from_slice(&q);
        out[5..10].copy_from_slice(&v);
        out[10] = m.contact_point(Contact::Tip, &q)[1];
        out[11] = m.contact_point(Contact::Foot, &q)[1];
        out[12] = m.hip_moment(&q, &v);
        out[13] = m.energy(&q, &v);
    }
}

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
    /// [`ReleaseWindow`]).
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
///    (1; [`CrutchModel::assembly_side`]). The strike's position rows close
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

/// The stride `L1 + L2 = p[0] + p[1]` \[m\] (the step lengths are the
/// first two static parameters of every style).
pub fn stride() -> gait_core::goals::ParameterDistance {
    gait_core::goals::ParameterDistance {
        parameters: vec![0, 1],
    }
}

/// The objective `J = scale · Σ_ph ∫ τ² dt / (L1 + L2)` over `phases`
/// phases (the effort is integral 0 of every phase).
pub fn effort_per_distance(phases: usize, scale: f64) -> gait_core::goals::IntegralPerDistance {
    gait_core::goals::IntegralPerDistance {
        phases,
        integral: 0,
        distance: stride(),
        scale,
    }
}
