//! Model-free path and event rows of gait OCPs whose contact forces are
//! algebraic variables: the friction cone of the contact forces (with the
//! end-point window of a contact that lifts off), a static-parameter copy of
//! a phase duration (so phase functions know the normalised time), the
//! Gaussian end-point window, the continuity of an input across an event,
//! and a slice of an endpoint's algebraics.
//!
//! Contact forces are `λ = (λ_x, λ_y)` \[N\] per contact, on the model by
//! the ground in world axes (`y` the ground normal, upward), stacked in the
//! algebraic variables `z` from an offset.

use num_dual::DualNum;
use ocp_core::{BoundaryArgs, BoundaryFunction, PhaseFunction, PointArgs};

/// Width ε (in normalised time `u = t/T`) of the end-point windows: a
/// Gaussian `exp(−(u/ε)²)` at `u = 0` and `exp(−((1 − u)/ε)²)` at `u = 1`;
/// at the nearest interior point of any practical mesh (`u ≥ 1/640`) it is
/// below 1e-100 (e^{−244}).
pub const ENDPOINT_WINDOW: f64 = 1e-4;

/// `exp(−(u/ε)²) + exp(−((1 − u)/ε)²)` with `u = t / duration`: 1 at the two
/// end points of a phase that starts at `t = 0`, 0 (to round-off) inside. A
/// row `g + offset · window ≥ 0` is then imposed on the interior points only.
pub fn endpoint_window<D: DualNum<Primitive = f64> + Copy>(t: D, duration: D) -> D {
    let u = t / duration;
    let e2 = ENDPOINT_WINDOW * ENDPOINT_WINDOW;
    let w0 = (-(u * u) / e2).exp();
    let v = -u + 1.0;
    let w1 = (-(v * v) / e2).exp();
    w0 + w1
}

/// Friction cone per contact, `λ_x − μ λ_y ≤ 0` and `−λ_x − μ λ_y ≤ 0`
/// (upper bounds 0), on the forces `z[offset..offset + 2·contacts]`; with a
/// [`ReleaseWindow`] also the normal-force row `−λ_y + lower ≤ 0` of the
/// windowed contact (whose variable bound is then relaxed), all three
/// windowed off the end point.
pub struct FrictionCone {
    /// Friction coefficient μ (> 0).
    pub mu: f64,
    /// Number of contacts.
    pub contacts: usize,
    /// Offset of the first λ in `z`.
    pub offset: usize,
    /// End-of-phase window of a contact that lifts off at the end.
    pub release: Option<ReleaseWindow>,
}

/// End-point window of a contact that lifts off when its phase ends (the
/// lift-off event imposes `λ = 0` there): its friction-cone rows and its
/// normal-force row get the offset `offset · exp(−((1 − u)/ε)²)` (u = t/T
/// from the duration copy `p[param]`, ε = [`ENDPOINT_WINDOW`]), so they hold
/// on every point but the last one. Without it the end point has `λ = 0` as
/// an equality with `λ_y ≥ 0` and both cone rows active: an empty interior
/// (MFCQ fails) on which an interior-point method stalls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReleaseWindow {
    /// Index of the contact among the cone's contacts.
    pub contact: usize,
    /// Index in `p` of the copy of the phase duration \[s\] ([`DurationCopy`]).
    pub param: usize,
    /// Offset at the end point \[N\].
    pub offset: f64,
    /// Lower bound of the contact's normal force on the other points \[N\].
    pub normal_lower: f64,
}

impl FrictionCone {
    /// Number of rows: 2 per contact, plus the windowed normal-force row of
    /// a releasing contact.
    pub fn rows(contacts: usize, release: Option<ReleaseWindow>) -> usize {
        2 * contacts + usize::from(release.is_some())
    }
}

impl PhaseFunction for FrictionCone {
    fn num_outputs(&self) -> usize {
        Self::rows(self.contacts, self.release)
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &PointArgs<'_, D>, out: &mut [D]) {
        for c in 0..self.contacts {
            let lx = a.z[self.offset + 2 * c];
            let ly = a.z[self.offset + 2 * c + 1];
            out[2 * c] = lx - ly * self.mu;
            out[2 * c + 1] = -lx - ly * self.mu;
        }
        if let Some(r) = self.release {
            let c = r.contact;
            let ly = a.z[self.offset + 2 * c + 1];
            // phases start at t = 0, so u = t / T
            let w = -(a.t / a.p[r.param]) + 1.0;
            let off = (-(w * w) / (ENDPOINT_WINDOW * ENDPOINT_WINDOW)).exp() * r.offset;
            out[2 * c] -= off;
            out[2 * c + 1] -= off;
            out[2 * self.contacts] = -ly + r.normal_lower - off;
        }
    }
}

/// `T_phase − p[param] = 0` \[s\]: a static-parameter copy of a phase
/// duration, so that phase functions (which see `t` and `p`, not `T`) know
/// the normalised time `t / T` of a point.
pub struct DurationCopy {
    /// Phase index.
    pub phase: usize,
    /// Parameter index.
    pub param: usize,
}

impl BoundaryFunction for DurationCopy {
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &BoundaryArgs<'_, D>, out: &mut [D]) {
        out[0] = a.duration[self.phase] - a.p[self.param];
    }
}

/// Continuity of input `input` between the event's two endpoints,
/// `u₀[input] − u₁[input] = 0` (e.g. a periodic actuator moment across the
/// cycle closure, endpoints `[start(first), end(last)]`).
pub struct InputContinuity {
    /// Index of the input.
    pub input: usize,
}

impl BoundaryFunction for InputContinuity {
    fn num_outputs(&self) -> usize {
        1
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &BoundaryArgs<'_, D>, out: &mut [D]) {
        out[0] = a.endpoints[0].u[self.input] - a.endpoints[1].u[self.input];
    }
}

/// The algebraics `z[offset..offset + count]` of the event's single
/// endpoint (e.g. a contact force `λ` \[N\] with `count = 2`, for boundary
/// conditions such as a phase ending unloaded).
pub struct EndpointAlgebraics {
    /// Offset in the endpoint's algebraics.
    pub offset: usize,
    /// Number of outputs.
    pub count: usize,
}

impl BoundaryFunction for EndpointAlgebraics {
    fn num_outputs(&self) -> usize {
        self.count
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &BoundaryArgs<'_, D>, out: &mut [D]) {
        out.copy_from_slice(&a.endpoints[0].z[self.offset..self.offset + self.count]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    fn point<D: DualNum<Primitive = f64> + Copy>(t: D, z: &[D], p: &[D]) -> Vec<D> {
        let cone = FrictionCone {
            mu: 0.6,
            contacts: 2,
            offset: 1,
            release: Some(ReleaseWindow {
                contact: 1,
                param: 0,
                offset: 50.0,
                normal_lower: 0.0,
            }),
        };
        let a = PointArgs {
            t,
            x: &[],
            xdot: &[],
            u: &[],
            z,
            p,
        };
        let mut out = vec![D::zero(); cone.num_outputs()];
        cone.eval(&a, &mut out);
        out
    }

    /// The cone rows, their window at the end point only, and their
    /// derivatives against central differences.
    #[test]
    fn friction_cone_rows_window_and_derivatives() {
        let z = [9.0f64, 10.0, 100.0, -20.0, 80.0];
        let p = [2.0f64];
        let inside = point(1.0f64, &z, &p);
        assert_eq!(inside.len(), 5);
        assert!((inside[0] - (10.0 - 60.0)).abs() < 1e-12);
        assert!((inside[3] - (20.0 - 48.0)).abs() < 1e-12);
        assert!((inside[4] - (-80.0)).abs() < 1e-12);
        let end = point(2.0f64, &z, &p);
        assert!((end[2] - (inside[2] - 50.0)).abs() < 1e-12);
        assert!((end[4] - (inside[4] - 50.0)).abs() < 1e-12);
        assert_eq!(end[0], inside[0]);
        // window: 1 at both ends, 0 at an interior point
        assert!((endpoint_window(0.0f64, 2.0) - 1.0).abs() < 1e-15);
        assert!((endpoint_window(2.0f64, 2.0) - 1.0).abs() < 1e-15);
        assert!(endpoint_window(2.0f64 / 640.0, 2.0) < 1e-100);
        // derivatives in (t, z, T) near the end point, where the window acts
        let x0 = [2.0 - 1e-4, 9.0, 10.0, 100.0, -20.0, 80.0, 2.0];
        let dir = [0.3, 0.1, -0.2, 0.5, 0.4, -0.3, 0.2];
        let f = |x: &[Dual64]| point(x[0], &x[1..6], &x[6..7]);
        let xd: Vec<Dual64> = (0..7).map(|i| Dual64::new(x0[i], dir[i])).collect();
        let y = f(&xd);
        let at = |s: f64| -> Vec<f64> {
            let x: Vec<Dual64> = (0..7).map(|i| Dual64::from(x0[i] + s * dir[i])).collect();
            f(&x).iter().map(|v| v.re).collect()
        };
        let h = 1e-8;
        let (yp, ym) = (at(h), at(-h));
        for k in 0..y.len() {
            let fd = (yp[k] - ym[k]) / (2.0 * h);
            assert!(
                (y[k].eps - fd).abs() < 1e-4 * (1.0 + fd.abs()),
                "row {k}: {} vs {fd}",
                y[k].eps
            );
        }
    }
}
