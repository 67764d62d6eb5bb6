//! The spec's hand-written closed forms (§1.2, §2.1–§2.3, §3.1), generic
//! over the number type.
//!
//! They are the independent cross-check of the equations of motion that
//! [`crate::model::CrutchModel`] builds with `autodiff_dyn::planar`; the
//! tests compare both to 1e-9 and to the spec's §2.7 reference numbers.
//!
//! Coordinates `q = [x, y, σ, φ, θ]` (CoM of segment 1 \[m\], absolute segment
//! angles \[rad\], CCW positive from the upright reference pose).

use num_dual::DualNum;

use crate::hip::HipModel;
use crate::params::Derived;

/// A contact point of the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Contact {
    /// Crutch tips T (both crutches lumped).
    Tip,
    /// Foot contact point F (both feet lumped; sole under the ankle).
    Foot,
}

/// Closed-form model of the spec (§2.1–§3.1).
#[derive(Clone, Debug)]
pub struct ClosedForm {
    /// Derived segment values.
    pub d: Derived,
    /// Passive hip model.
    pub hip: HipModel,
}

impl ClosedForm {
    /// New closed-form model.
    pub fn new(d: Derived, hip: HipModel) -> Self {
        Self { d, hip }
    }

    /// Mass matrix M(q) (§2.1), row-major 5×5 [kg, kg m, kg m²].
    pub fn mass_matrix<D: DualNum<Primitive = f64> + Copy>(&self, q: &[D; 5]) -> [[D; 5]; 5] {
        let d = &self.d;
        let (s, p, th) = (q[2], q[3], q[4]);
        let z = D::zero();
        let m = D::from(d.m);
        let r02 = -(s.cos() * d.a);
        let r03 = p.cos() * d.b;
        let r04 = th.cos() * d.c;
        let r12 = -(s.sin() * d.a);
        let r13 = p.sin() * d.b;
        let r14 = th.sin() * d.c;
        let r23 = -((s - p).cos() * (d.b * d.d1s));
        let r24 = -((s - th).cos() * (d.c * d.d1s));
        let r34 = (p - th).cos() * (d.c * d.l2s);
        [
            [m, z, r02, r03, r04],
            [z, m, r12, r13, r14],
            [r02, r12, D::from(d.j1), r23, r24],
            [r03, r13, r23, D::from(d.j2), r34],
            [r04, r14, r24, r34, D::from(d.j3)],
        ]
    }

    /// Velocity-product vector k(q, q̇) (§2.2), left-hand side [N, N m].
    pub fn coriolis<D: DualNum<Primitive = f64> + Copy>(&self, q: &[D; 5], v: &[D; 5]) -> [D; 5] {
        let d = &self.d;
        let (s, p, th) = (q[2], q[3], q[4]);
        let (sd2, pd2, thd2) = (v[2] * v[2], v[3] * v[3], v[4] * v[4]);
        let (bd, cd, cl) = (d.b * d.d1s, d.c * d.d1s, d.c * d.l2s);
        [
            s.sin() * sd2 * d.a - p.sin() * pd2 * d.b - th.sin() * thd2 * d.c,
            -(s.cos() * sd2 * d.a) + p.cos() * pd2 * d.b + th.cos() * thd2 * d.c,
            -((s - p).sin() * pd2 * bd) - (s - th).sin() * thd2 * cd,
            -((p - s).sin() * sd2 * bd) + (p - th).sin() * thd2 * cl,
            -((th - s).sin() * sd2 * cd) + (th - p).sin() * pd2 * cl,
        ]
    }

    /// Gravity part of kᵉ (§2.3) [N, N m].
    pub fn gravity<D: DualNum<Primitive = f64> + Copy>(&self, q: &[D; 5]) -> [D; 5] {
        let d = &self.d;
        let g = d.g;
        [
            D::zero(),
            D::from(-d.m * g),
            q[2].sin() * (d.a * g),
            -(q[3].sin() * (d.b * g)),
            -(q[4].sin() * (d.c * g)),
        ]
    }

    /// kᵉ(q, q̇) = gravity + passive hip moment (+ optional damping) (§2.3–§2.4).
    pub fn applied<D: DualNum<Primitive = f64> + Copy>(&self, q: &[D; 5], v: &[D; 5]) -> [D; 5] {
        let mut f = self.gravity(q);
        let mh = self.hip.moment_with_damping(q[4] - q[3], v[4] - v[3]);
        f[3] -= mh;
        f[4] += mh;
        f
    }

    /// Contact point position r_T or r_F (§1.2) \[m\].
    pub fn contact_point<D: DualNum<Primitive = f64> + Copy>(
        &self,
        c: Contact,
        q: &[D; 5],
    ) -> [D; 2] {
        let d = &self.d;
        let (x, y, s, p, th) = (q[0], q[1], q[2], q[3], q[4]);
        match c {
            Contact::Tip => [x + s.sin() * d.d1t, y - s.cos() * d.d1t],
            Contact::Foot => [
                x - s.sin() * d.d1s + p.sin() * d.l2s + th.sin() * d.l3,
                y + s.cos() * d.d1s - p.cos() * d.l2s - th.cos() * d.l3,
            ],
        }
    }

    /// Contact Jacobian C = ∂r/∂q (§3.1), 2×5.
    pub fn contact_jacobian<D: DualNum<Primitive = f64> + Copy>(
        &self,
        c: Contact,
        q: &[D; 5],
    ) -> [[D; 5]; 2] {
        let d = &self.d;
        let (s, p, th) = (q[2], q[3], q[4]);
        let (o, z) = (D::one(), D::zero());
        match c {
            Contact::Tip => [[o, z, s.cos() * d.d1t, z, z], [z, o, s.sin() * d.d1t, z, z]],
            Contact::Foot => [
                [o, z, -(s.cos() * d.d1s), p.cos() * d.l2s, th.cos() * d.l3],
                [z, o, -(s.sin() * d.d1s), p.sin() * d.l2s, th.sin() * d.l3],
            ],
        }
    }

    /// Ċ q̇ (§3.1), the velocity term of `C q̈ + Ċ q̇ = 0` [m/s²].
    pub fn contact_bias<D: DualNum<Primitive = f64> + Copy>(
        &self,
        c: Contact,
        q: &[D; 5],
        v: &[D; 5],
    ) -> [D; 2] {
        let d = &self.d;
        let (s, p, th) = (q[2], q[3], q[4]);
        let (sd2, pd2, thd2) = (v[2] * v[2], v[3] * v[3], v[4] * v[4]);
        match c {
            Contact::Tip => [-(s.sin() * sd2 * d.d1t), s.cos() * sd2 * d.d1t],
            Contact::Foot => [
                s.sin() * sd2 * d.d1s - p.sin() * pd2 * d.l2s - th.sin() * thd2 * d.l3,
                -(s.cos() * sd2 * d.d1s) + p.cos() * pd2 * d.l2s + th.cos() * thd2 * d.l3,
            ],
        }
    }

    /// Gravitational potential V_g (§2) \[J\].
    pub fn gravity_potential<D: DualNum<Primitive = f64> + Copy>(&self, q: &[D; 5]) -> D {
        let d = &self.d;
        (q[1] * d.m + q[2].cos() * d.a - q[3].cos() * d.b - q[4].cos() * d.c) * d.g
    }

    /// Kinetic energy ½ q̇ᵀ M q̇ \[J\].
    pub fn kinetic_energy<D: DualNum<Primitive = f64> + Copy>(&self, q: &[D; 5], v: &[D; 5]) -> D {
        let m = self.mass_matrix(q);
        let mut t = D::zero();
        for i in 0..5 {
            for j in 0..5 {
                t += v[i] * m[i][j] * v[j];
            }
        }
        t * 0.5
    }
}
