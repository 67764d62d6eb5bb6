//! The model against the spec's §2.7 reference numbers (printed by
//! `crutch_model_check.py`, 6 decimals) and the planar-built equations
//! against the closed forms (1e-9).

#![allow(clippy::needless_range_loop)]

use crutch_model::closed_form::ClosedForm;
use crutch_model::impact::{analyse_strike, carnot_loss};
use crutch_model::{Contact, CrutchModel, CrutchParameters};

const Q: [f64; 5] = [0.1, 1.0, 0.3, -0.1, -0.2];
const V: [f64; 5] = [1.0, -0.2, 0.5, -0.4, 1.5];
/// The spec prints 6 decimals.
const TOL6: f64 = 1.5e-6;

fn model() -> CrutchModel {
    CrutchModel::new(&CrutchParameters::default()).unwrap()
}

fn close(name: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{name}");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol,
            "{name}[{i}]: got {g:.9}, want {w:.9} (tol {tol:e})"
        );
    }
}

#[test]
fn mass_matrix_reference() {
    let want = [
        [75.2, 0.0, -26.169348, 20.207923, 10.302725],
        [0.0, 75.2, -8.095128, -2.027555, -2.088466],
        [-26.169348, -8.095128, 12.066695, -7.647983, -3.771779],
        [20.207923, -2.027555, -7.647983, 10.529959, 5.271715],
        [10.302725, -2.088466, -3.771779, 5.271715, 6.240728],
    ];
    let m = model().mass_matrix(&Q);
    for i in 0..5 {
        close("M", &m[i], &want[i], TOL6);
        for j in 0..5 {
            assert_eq!(m[i][j], m[j][i], "M symmetric");
        }
    }
}

#[test]
fn forces_reference() {
    let md = model();
    close(
        "k",
        &md.coriolis(&Q, &V),
        &[7.047239, 19.872061, -5.153560, 1.998484, 0.430503],
        TOL6,
    );
    close(
        "ke gravity",
        &md.gravity(&Q),
        &[0.0, -737.712, 79.413206, 19.890318, 20.487849],
        TOL6,
    );
    close("M_hip", &[md.hip_moment(&Q, &V)], &[23.036643], TOL6);
    close(
        "ke",
        &md.applied(&Q, &V),
        &[0.0, -737.712, 79.413206, -3.146325, 43.524491],
        TOL6,
    );
}

#[test]
fn contacts_reference() {
    let md = model();
    close(
        "r_T",
        &md.contact_point(Contact::Tip, &Q),
        &[0.393349, 0.051683],
        TOL6,
    );
    close(
        "r_F",
        &md.contact_point(Contact::Foot, &Q),
        &[-0.255405, -0.019907],
        TOL6,
    );
    let ct = md.contact_jacobian(Contact::Tip, &Q);
    close("C_T0", &ct[0], &[1.0, 0.0, 0.948317, 0.0, 0.0], TOL6);
    close("C_T1", &ct[1], &[0.0, 1.0, 0.293349, 0.0, 0.0], TOL6);
    let cf = md.contact_jacobian(Contact::Foot, &Q);
    close(
        "C_F0",
        &cf[0],
        &[1.0, 0.0, -0.390587, 0.501482, 0.909012],
        TOL6,
    );
    close(
        "C_F1",
        &cf[1],
        &[0.0, 1.0, -0.120823, -0.050316, -0.184266],
        TOL6,
    );
    close(
        "Cdot_T",
        &md.contact_bias(Contact::Tip, &Q, &V),
        &[-0.073337, 0.237079],
        TOL6,
    );
    close(
        "Cdot_F",
        &md.contact_bias(Contact::Foot, &Q, &V),
        &[0.452854, 2.027867],
        TOL6,
    );
}

#[test]
fn energies_and_stance_reference() {
    let md = model();
    close("T", &[md.kinetic_energy(&Q, &V)], &[39.573378], TOL6);
    close("V_g", &[md.gravity_potential(&Q)], &[695.123848], TOL6);
    let (a, lam) = md
        .constrained_accel(&Q, &V, 10.0, &[Contact::Foot])
        .unwrap();
    close(
        "qdd",
        &a,
        &[1.661449, -2.668203, -2.764091, -6.643424, 0.151413],
        TOL6,
    );
    close("lambda_F", &lam, &[71.632852, 592.464583], 5e-6);
    // residual form gives zero at that solution
    let r = md.eom_residual(&Q, &V, &a, 10.0, &[Contact::Foot], &lam);
    close("residual", &r, &[0.0; 5], 1e-9);
}

#[test]
fn reference_pose_geometry() {
    // spec §1.5: all angles 0, feet at the origin: y = 1.022652, tip at (0, Δ)
    let md = model();
    let q = md.place_on_contact(&[0.0, 0.0, 0.0], Contact::Foot, [0.0, 0.0]);
    close("y", &[q[1]], &[1.022652], TOL6);
    close(
        "tip",
        &md.contact_point(Contact::Tip, &q),
        &[0.0, 0.03],
        1e-12,
    );
}

/// Planar-built model == closed form to 1e-9 on random states.
#[test]
fn planar_equals_closed_form() {
    let md = model();
    let cf = ClosedForm::new(md.derived.clone(), md.hip);
    let mut seed = 12345u64;
    let mut rnd = |s: f64| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * s
    };
    for _ in 0..50 {
        let q = [rnd(1.0), rnd(1.5), rnd(1.2), rnd(1.2), rnd(1.2)];
        let v = [rnd(3.0), rnd(3.0), rnd(5.0), rnd(5.0), rnd(5.0)];
        let (m1, m2) = (md.mass_matrix(&q), cf.mass_matrix(&q));
        for i in 0..5 {
            close("M", &m1[i], &m2[i], 1e-9);
        }
        close("k", &md.coriolis(&q, &v), &cf.coriolis(&q, &v), 1e-9);
        close("ke", &md.applied(&q, &v), &cf.applied(&q, &v), 1e-9);
        close(
            "T",
            &[md.kinetic_energy(&q, &v)],
            &[cf.kinetic_energy(&q, &v)],
            1e-9,
        );
        close(
            "V",
            &[md.gravity_potential(&q)],
            &[cf.gravity_potential(&q)],
            1e-9,
        );
        for c in [Contact::Tip, Contact::Foot] {
            close(
                "r",
                &md.contact_point(c, &q),
                &cf.contact_point(c, &q),
                1e-9,
            );
            let (j1, j2) = (md.contact_jacobian(c, &q), cf.contact_jacobian(c, &q));
            close("C0", &j1[0], &j2[0], 1e-9);
            close("C1", &j1[1], &j2[1], 1e-9);
            close(
                "Cdot",
                &md.contact_bias(c, &q, &v),
                &cf.contact_bias(c, &q, &v),
                1e-9,
            );
        }
    }
}

/// Contact points of the model agree with the stick-figure points.
#[test]
fn stick_points_consistent() {
    let md = model();
    let p = md.points(&Q);
    close("tip", &p.tip, &md.contact_point(Contact::Tip, &Q), 1e-12);
    close("foot", &p.foot, &md.contact_point(Contact::Foot, &Q), 1e-12);
}

/// The §4.3 strike states built as the script builds them.
pub fn strike_states(md: &CrutchModel) -> ([f64; 5], [f64; 5], [f64; 5], [f64; 5]) {
    let qb = md
        .double_contact_pose(-0.15, 0.0, 1.0, Contact::Foot, [0.35, -0.4])
        .expect("crutch strike pose");
    let vb = md.consistent_velocity(&qb, &[0.3, -0.3, -1.3], Contact::Foot);
    let qc = md
        .double_contact_pose(-0.05, 2.0, 1.0, Contact::Tip, [-0.35, 0.45])
        .expect("foot strike pose");
    let vc = md.consistent_velocity(&qc, &[-1.0, -0.2, 0.5], Contact::Tip);
    (qb, vb, qc, vc)
}

#[test]
fn strike_reference_numbers_4_3() {
    let md = model();
    let (qb, vb, qc, vc) = strike_states(&md);
    close(
        "pose B deg",
        &[qb[2].to_degrees(), qb[3].to_degrees(), qb[4].to_degrees()],
        &[20.24, -8.59, -28.31],
        6e-3,
    );
    close(
        "tip vy-",
        &[md.contact_velocity(Contact::Tip, &qb, &vb)[1]],
        &[-0.449],
        6e-4,
    );
    let s = analyse_strike(&md, &qb, &vb, Contact::Tip, Contact::Foot, 0.0).unwrap();
    close(
        "keep-both Lambda_T",
        &s.keep_both.impulse[..2],
        &[-36.82850571, 91.5694593],
        1e-6,
    );
    close(
        "keep-both Lambda_F",
        &s.keep_both.impulse[2..],
        &[-36.33652779, -58.73915685],
        1e-6,
    );
    close(
        "release Lambda_T",
        &s.release.impulse,
        &[-21.52332164, 52.74406119],
        1e-6,
    );
    close(
        "foot vy+",
        &[s.release_old_normal_velocity],
        &[0.4144],
        6e-5,
    );
    close("loss", &[s.release.energy_change], &[-29.116], 6e-4);
    close("ratio", &[s.release_friction_ratio], &[0.408], 6e-4);
    assert!(!s.keep_both_consistent && s.release_consistent && s.is_direct_transition());

    close(
        "pose C deg",
        &[qc[2].to_degrees(), qc[3].to_degrees(), qc[4].to_degrees()],
        &[-22.64, -2.86, 31.58],
        6e-3,
    );
    close(
        "foot vy-",
        &[md.contact_velocity(Contact::Foot, &qc, &vc)[1]],
        &[-0.292],
        6e-4,
    );
    let s = analyse_strike(&md, &qc, &vc, Contact::Foot, Contact::Tip, 0.0).unwrap();
    close(
        "keep-both Lambda_F",
        &s.keep_both.impulse[..2],
        &[-60.98043353, 73.54363823],
        1e-6,
    );
    close(
        "keep-both Lambda_T",
        &s.keep_both.impulse[2..],
        &[-22.83333694, -52.48972586],
        1e-6,
    );
    close(
        "release Lambda_F",
        &s.release.impulse,
        &[-42.05812258, 49.28173746],
        1e-6,
    );
    close(
        "crutch vy+",
        &[s.release_old_normal_velocity],
        &[0.4655],
        6e-5,
    );
    close("loss", &[s.release.energy_change], &[-40.577], 6e-4);
    close("ratio", &[s.release_friction_ratio], &[0.853], 6e-4);
    assert!(!s.keep_both_consistent && s.release_consistent);
    // Carnot's formula equals the energy difference
    close(
        "carnot",
        &[carnot_loss(&md, &qc, &vc, &s.release.qd_plus)],
        &[s.release.energy_change],
        1e-9,
    );
}

#[test]
fn static_double_support_6_3() {
    // ph2 test pose (σ = 20.2°, φ = −8.6°, θ = −28.3° = pose B), v = 0: the τ with
    // q̈ = 0 and the reactions (0, m g) (spec §6.3: τ_eq = 1.585 N m).
    let md = model();
    let qb = md
        .double_contact_pose(-0.15, 0.0, 1.0, Contact::Foot, [0.35, -0.4])
        .unwrap();
    let v = [0.0; 5];
    let contacts = [Contact::Foot, Contact::Tip];
    // q̈ is linear in τ: find τ with q̈ = 0 by two evaluations (1 DoF).
    let (a0, _) = md.constrained_accel(&qb, &v, 0.0, &contacts).unwrap();
    let (a1, _) = md.constrained_accel(&qb, &v, 1.0, &contacts).unwrap();
    let tau = -a0[2] / (a1[2] - a0[2]);
    let (a, lam) = md.constrained_accel(&qb, &v, tau, &contacts).unwrap();
    close("qdd", &a, &[0.0; 5], 1e-9);
    close("tau_eq", &[tau], &[1.585], 6e-4);
    close("lambda_F", &lam[..2], &[107.86443407, 425.00548567], 1e-5);
    close("lambda_T", &lam[2..], &[-107.86443407, 312.70651433], 1e-5);
    let mg = md.derived.m * md.derived.g;
    close("sum", &[lam[0] + lam[2], lam[1] + lam[3]], &[0.0, mg], 1e-8);
}

#[test]
fn planar_moment_maps_are_r_and_hip_map() {
    let md = model();
    assert_eq!(
        md.planar.shoulder_map(),
        crutch_model::model::SHOULDER_MAP.to_vec()
    );
    assert_eq!(md.planar.hip_map(), crutch_model::model::HIP_MAP.to_vec());
    // one-sweep dynamics terms equal the separate calls
    let (m, k, g) = md.planar.dynamics_terms(&Q, &V);
    assert_eq!(m, md.mass_matrix(&Q));
    close("k", &k, &md.coriolis(&Q, &V), 1e-12);
    close("g", &g, &md.gravity(&Q), 1e-12);
}

/// The closed four-bar of double support in minimal coordinates: the pose
/// from θ reproduces the Newton-solved closed poses of both double
/// supports (both assembly modes), the velocity keeps both contacts at
/// rest, the acceleration is the time derivative of the velocity along a
/// trajectory, and the dual-number derivative of the pose equals a central
/// difference.
#[test]
fn four_bar_minimal_coordinates() {
    use num_dual::Dual64;
    let md = model();
    // ph2: feet at 0, tips ahead at 1.0 (mode +1); ph4: tips at 1.0, feet at 2.0 (mode −1)
    let b = md
        .double_contact_pose(-0.15, 0.0, 1.0, Contact::Foot, [0.35, -0.4])
        .unwrap();
    let a = md
        .double_contact_pose(-0.05, 2.0, 1.0, Contact::Tip, [-0.35, 0.45])
        .unwrap();
    for (q0, foot, tip, mode) in [(b, 0.0, 1.0, 1.0), (a, 2.0, 1.0, -1.0)] {
        let (q, h2) = md.four_bar_pose(q0[4], [foot, 0.0], [tip, 0.0], mode);
        assert!(h2 > 0.0);
        close("four-bar pose", &q, &q0, 1e-10);
        // the other assembly mode is a different pose
        let (q_other, _) = md.four_bar_pose(q0[4], [foot, 0.0], [tip, 0.0], -mode);
        assert!((q_other[3] - q0[3]).abs() > 1e-3);
        // the assembly side tells the two poses apart: mode · h for each
        let h = h2.sqrt();
        assert!((md.assembly_side(&q) - mode * h).abs() < 1e-12);
        assert!((md.assembly_side(&q_other) + mode * h).abs() < 1e-12);
        let thd = 0.7;
        let v = md.four_bar_velocity(&q, thd);
        assert_eq!(v[4], thd);
        for c in [Contact::Foot, Contact::Tip] {
            let cv = md.contact_velocity(c, &q, &v);
            assert!(cv[0].abs() < 1e-12 && cv[1].abs() < 1e-12, "{c:?} {cv:?}");
        }
        // acceleration = d/dt of the velocity along θ(t) = θ0 + θ̇ t + ½ θ̈ t²
        let thdd = -1.3;
        let acc = md.four_bar_acceleration(&q, &v, thdd);
        let h = 1e-5;
        let vel_at = |t: f64| {
            let th = q0[4] + thd * t + 0.5 * thdd * t * t;
            let (qt, _) = md.four_bar_pose(th, [foot, 0.0], [tip, 0.0], mode);
            md.four_bar_velocity(&qt, thd + thdd * t)
        };
        let (vp, vm) = (vel_at(h), vel_at(-h));
        let fd: Vec<f64> = (0..5).map(|i| (vp[i] - vm[i]) / (2.0 * h)).collect();
        close("four-bar acceleration", &acc, &fd, 1e-6);
        // the pose's derivative in θ by dual numbers equals the velocity at θ̇ = 1
        let (qd, _) = md.four_bar_pose(
            Dual64::from(q0[4]).derivative(),
            [Dual64::from(foot), Dual64::from(0.0)],
            [Dual64::from(tip), Dual64::from(0.0)],
            mode,
        );
        let dq: Vec<f64> = qd.iter().map(|d| d.eps).collect();
        let v1 = md.four_bar_velocity(&q, 1.0);
        close("four-bar pose derivative", &dq, &v1, 1e-9);
    }
}

/// The one-pass partitioned kinematics equal the separate calls.
#[test]
fn anchored_state_matches_the_separate_kinematics() {
    let md = model();
    for (contact, angles, rates, pt) in [
        (
            Contact::Foot,
            [0.3, -0.1, -0.2],
            [0.5, 0.2, -1.0],
            [0.0, 0.0],
        ),
        (
            Contact::Tip,
            [-0.2, -0.4, 0.3],
            [-1.1, 0.7, 2.0],
            [0.6, 0.0],
        ),
    ] {
        let (q, v, cj, bias) = md.anchored_state(&angles, &rates, contact, pt);
        let q2 = md.place_on_contact(&angles, contact, pt);
        let v2 = md.consistent_velocity(&q2, &rates, contact);
        close("q", &q, &q2, 1e-14);
        close("v", &v, &v2, 1e-14);
        let cj2 = md.contact_jacobian(contact, &q2);
        for r in 0..2 {
            close("C", &cj[r], &cj2[r], 1e-14);
        }
        close("bias", &bias, &md.contact_bias(contact, &q2, &v2), 1e-14);
        let alpha = [0.4, -2.0, 1.5];
        close(
            "acceleration",
            &CrutchModel::complete_from_angles(&cj, &bias, &alpha),
            &md.consistent_acceleration(&q2, &v2, &alpha, contact),
            1e-13,
        );
    }
}

/// Where the four-bar cannot close (h² < 0) the pose stays finite, and
/// across the join of its continuation (h² = FOUR_BAR_H2_JOIN) it is
/// continuous with a continuous derivative, so an interior-point trial
/// step past the closure margin gets numbers, not NaN.
#[test]
fn four_bar_pose_is_finite_and_c1_past_the_closure_limit() {
    use crutch_model::model::FOUR_BAR_H2_JOIN;
    use num_dual::Dual64;
    let md = CrutchModel::new(&CrutchParameters::default()).unwrap();
    let (l1, l2) = (0.465, 0.2);
    let (foot, tip) = ([l1 + l2, 0.0], [l1, 0.0]);
    let h2 = |th: f64| md.four_bar_pose(th, foot, tip, 1.0).1;
    // DS2 closes for small θ and stops closing as the hip passes over the
    // tips (θ ≈ 12.5° here): bisect for the join
    let (mut a, mut b) = (0.0f64, 30f64.to_radians());
    assert!(h2(a) > FOUR_BAR_H2_JOIN && h2(b) < 0.0);
    for _ in 0..200 {
        let c = 0.5 * (a + b);
        if h2(c) > FOUR_BAR_H2_JOIN {
            a = c
        } else {
            b = c
        }
    }
    let join = 0.5 * (a + b);
    let d = 1e-7;
    let pose_d = |th: f64| {
        let (q, _) = md.four_bar_pose(
            Dual64::from(th).derivative(),
            [Dual64::from(foot[0]), Dual64::from(0.0)],
            [Dual64::from(tip[0]), Dual64::from(0.0)],
            1.0,
        );
        q
    };
    let (below, above) = (pose_d(join - d), pose_d(join + d));
    for i in 0..5 {
        assert!(
            (below[i].re - above[i].re).abs() < 1e-5,
            "q[{i}] jumps at the join"
        );
        let (s0, s1) = (below[i].eps, above[i].eps);
        assert!(
            (s0 - s1).abs() < 1e-3 * (1.0 + s0.abs()),
            "dq[{i}]/dθ jumps at the join: {s0} vs {s1}"
        );
    }
    // far past the limit: finite, and flagged by h² < 0
    for deg in [15.0, 20.0, 30.0] {
        let (q, h2v) = md.four_bar_pose(f64::to_radians(deg), foot, tip, 1.0);
        assert!(h2v < 0.0);
        assert!(q.iter().all(|v| v.is_finite()), "θ = {deg}°: {q:?}");
        let v = md.four_bar_velocity(&q, 1.0);
        assert!(v.iter().all(|x| x.is_finite()), "θ = {deg}°: {v:?}");
    }
}
