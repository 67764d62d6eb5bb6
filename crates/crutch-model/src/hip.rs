//! Passive hip moment of Riener & Edrich (1999), knee locked (spec §2.4).
//!
//! The hip flexion angle is `φ_H = θ − φ` \[rad\] (legs forward of the trunk
//! positive). The moment is the total passive hip **flexion** moment of
//! `n_hip` hips [N m]; it acts `+` on the legs and `−` on the trunk, i.e. its
//! generalized force is `M_hip · [0, 0, 0, −1, 1]`.

use num_dual::DualNum;
use serde::{Deserialize, Serialize};

use crate::params::CrutchParameters;

/// Riener–Edrich constants specialised to a fixed knee angle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HipModel {
    /// Number of hips in parallel (moment scale).
    pub n_hip: f64,
    /// `a1 − k1·knee` (flexion exponential constant).
    pub a1: f64,
    /// b1 [1/deg].
    pub b1: f64,
    /// `a2 − k2·knee` (extension exponential constant).
    pub a2: f64,
    /// b2 [1/deg].
    pub b2: f64,
    /// Constant term [N m].
    pub c: f64,
    /// Viscous damping c_H [N m s/rad] (0 = purely elastic, the spec's model).
    pub damping: f64,
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

impl HipModel {
    /// From the parameters (knee angle folded into the constants).
    pub fn from_params(p: &CrutchParameters) -> Self {
        Self {
            n_hip: p.n_hip,
            a1: p.hip_a1 - p.hip_k1 * p.knee_angle_deg,
            b1: p.hip_b1,
            a2: p.hip_a2 - p.hip_k2 * p.knee_angle_deg,
            b2: p.hip_b2,
            c: p.hip_c,
            damping: p.hip_damping_nms_per_rad,
        }
    }

    /// Passive flexion moment of ONE hip [N m] at hip flexion `phi_h` \[rad\].
    pub fn moment_one<D: DualNum<Primitive = f64> + Copy>(&self, phi_h: D) -> D {
        let u = phi_h * DEG;
        (-(u * self.b1) + self.a1).exp() - (u * self.b2 + self.a2).exp() + self.c
    }

    /// Total elastic hip flexion moment of `n_hip` hips [N m] (no damping).
    pub fn moment<D: DualNum<Primitive = f64> + Copy>(&self, phi_h: D) -> D {
        self.moment_one(phi_h) * self.n_hip
    }

    /// Total hip moment including the optional damping `−c_H φ̇_H` [N m].
    pub fn moment_with_damping<D: DualNum<Primitive = f64> + Copy>(
        &self,
        phi_h: D,
        phi_h_rate: D,
    ) -> D {
        self.moment(phi_h) - phi_h_rate * self.damping
    }

    fn antiderivative<D: DualNum<Primitive = f64> + Copy>(&self, u: D) -> D {
        -((-(u * self.b1) + self.a1).exp() / self.b1) - (u * self.b2 + self.a2).exp() / self.b2
            + u * self.c
    }

    /// Elastic potential of the `n_hip` hips \[J\], `dV/dφ_H = −M_hip`, `V(0) = 0`.
    pub fn potential<D: DualNum<Primitive = f64> + Copy>(&self, phi_h: D) -> D {
        let u = phi_h * DEG;
        -(self.antiderivative(u) - self.antiderivative(D::zero())) * (self.n_hip / DEG)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    #[test]
    fn table_of_spec() {
        let h = HipModel::from_params(&CrutchParameters::default());
        for (deg, want) in [
            (-20.0, 25.401),
            (-10.0, 14.422),
            (0.0, 8.582),
            (10.0, 4.935),
            (20.0, 2.007),
            (30.0, -1.010),
            (45.0, -6.851),
            (60.0, -15.695),
        ] {
            let got: f64 = h.moment_one(f64::to_radians(deg));
            assert!((got - want).abs() < 6e-4, "{deg}: {got}");
        }
    }

    #[test]
    fn potential_derivative_is_minus_moment() {
        let h = HipModel::from_params(&CrutchParameters::default());
        for x in [-0.4, 0.0, 0.3, 1.2] {
            let v = h.potential(Dual64::from(x).derivative());
            assert!((v.eps + h.moment(x)).abs() < 1e-10);
            assert!(v.re.is_finite());
        }
    }
}
