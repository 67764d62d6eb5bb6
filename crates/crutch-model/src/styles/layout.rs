//! How the NLP variables of a phase map to the model's `(q, q̇, q̈, λ)`:
//! the phase [`Layout`] (formulation, closed contacts and their floor
//! points, four-bar assembly, potential contact).

use num_dual::DualNum;
use serde::{Deserialize, Serialize};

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
    /// complementarity ([`super::parts::PotentialContact`]); its λ follows the closed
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
    /// ≥ 0; see [`super::parts::PotentialContact`]).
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
