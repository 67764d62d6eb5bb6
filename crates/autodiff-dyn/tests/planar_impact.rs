//! Point masses, the inelastic impact map, Carnot's loss, the release test
//! and the leg-swap permutation of `planar`, checked against closed forms
//! (parallel-axis lumping, momentum balance), energy identities and finite
//! differences.

use autodiff_dyn::num_dual::Dual64;
use autodiff_dyn::planar::{BodyId, PlanarModel, PointId};

/// A free-base compass walker: stance leg (base, CoM at `a` from the foot),
/// swing leg jointed at the hip, hip point mass; q = [x, y, θ1, θ2].
fn compass() -> (PlanarModel, PointId, PointId, BodyId, BodyId) {
    let (l, a, m, mh) = (1.0, 0.5, 5.0, 10.0);
    let mut pm = PlanarModel::new();
    let b1 = pm.add_base_body(m, 0.0).unwrap();
    let b2 = pm
        .add_body_jointed(b1, [0.0, l - a], [0.0, l - a], m, 0.0)
        .unwrap();
    pm.add_point_mass(b1, [0.0, l - a], mh).unwrap();
    let f1 = pm.add_point(b1, [0.0, -a]).unwrap();
    let f2 = pm.add_point(b2, [0.0, -a]).unwrap();
    (pm, f1, f2, b1, b2)
}

/// A pinned two-body chain with a point mass at the end of body 1, and the
/// same chain with that mass lumped into body 1 (parallel-axis theorem).
#[test]
fn point_mass_equals_the_parallel_axis_lumped_body() {
    let (m1, i1, m2, i2, mp) = (3.0, 0.2, 2.0, 0.1, 4.0);
    let (c1, tip) = ([0.1, -0.3], [0.05, 0.4]); // pivot→CoM offset, CoM→tip
    let mut a = PlanarModel::new();
    let b1 = a.add_pinned_base_body(m1, i1, [0.3, 1.0], c1).unwrap();
    a.add_body_jointed(b1, [0.0, 0.4], [0.0, 0.2], m2, i2)
        .unwrap();
    a.add_point_mass(b1, tip, mp).unwrap();
    // lumped: CoM shifts by mp/(m1+mp)·tip; inertia by parallel axis
    let mt = m1 + mp;
    let d = [tip[0] * mp / mt, tip[1] * mp / mt];
    let e = [tip[0] - d[0], tip[1] - d[1]];
    let inertia = i1 + m1 * (d[0] * d[0] + d[1] * d[1]) + mp * (e[0] * e[0] + e[1] * e[1]);
    let mut b = PlanarModel::new();
    let c1b = [c1[0] - d[0], c1[1] - d[1]];
    let bb = b
        .add_pinned_base_body(mt, inertia, [0.3, 1.0], c1b)
        .unwrap();
    b.add_body_jointed(bb, [-d[0], 0.4 - d[1]], [0.0, 0.2], m2, i2)
        .unwrap();
    let q = [0.4f64, -0.7];
    let qd = [1.3f64, -2.1];
    let (mut ma, mut mb) = ([0.0f64; 4], [0.0f64; 4]);
    a.mass_matrix(&q, &mut ma).unwrap();
    b.mass_matrix(&q, &mut mb).unwrap();
    let (mut ka, mut kb, mut ga, mut gb) = ([0.0f64; 2], [0.0f64; 2], [0.0f64; 2], [0.0f64; 2]);
    a.velocity_product(&q, &qd, &mut ka).unwrap();
    b.velocity_product(&q, &qd, &mut kb).unwrap();
    a.gravity_forces(&q, &mut ga).unwrap();
    b.gravity_forces(&q, &mut gb).unwrap();
    for i in 0..4 {
        assert!(
            (ma[i] - mb[i]).abs() < 1e-12,
            "M[{i}]: {} vs {}",
            ma[i],
            mb[i]
        );
    }
    for i in 0..2 {
        assert!((ka[i] - kb[i]).abs() < 1e-12, "k[{i}]");
        assert!((ga[i] - gb[i]).abs() < 1e-12, "Q_g[{i}]");
    }
    let (ta, tb) = (
        a.kinetic_energy(&q, &qd).unwrap(),
        b.kinetic_energy(&q, &qd).unwrap(),
    );
    assert!((ta - tb).abs() < 1e-12);
    let (va, vb) = (
        a.potential_energy(&q).unwrap(),
        b.potential_energy(&q).unwrap(),
    );
    assert!((va - vb).abs() < 1e-12);
    let (ca, cb) = (a.system_com(&q).unwrap(), b.system_com(&q).unwrap());
    assert!((ca[0] - cb[0]).abs() < 1e-12 && (ca[1] - cb[1]).abs() < 1e-12);
    assert_eq!(a.total_mass(), b.total_mass());
    // dynamics_terms (the fused sweep) agrees with the separate calls
    let (mut m3, mut k3, mut g3) = ([0.0f64; 4], [0.0f64; 2], [0.0f64; 2]);
    a.dynamics_terms(&q, &qd, &mut m3, &mut k3, &mut g3)
        .unwrap();
    for i in 0..4 {
        assert!((m3[i] - ma[i]).abs() < 1e-12);
    }
    for i in 0..2 {
        assert!((k3[i] - ka[i]).abs() < 1e-12 && (g3[i] - ga[i]).abs() < 1e-12);
    }
}

#[test]
fn point_mass_rejects_bad_input() {
    let mut m = PlanarModel::new();
    let b = m.add_base_body(1.0, 0.1).unwrap();
    assert!(m.add_point_mass(b, [0.0, 1.0], -1.0).is_err());
    assert!(m.add_point_mass(b, [f64::NAN, 1.0], 1.0).is_err());
    assert!(m.add_point_mass(BodyId(3), [0.0, 1.0], 1.0).is_err());
}

/// Pre-impact state of a compass walker at heel strike: stance foot 1 at
/// the origin, swing foot 2 on the ground ahead, stance leg rotating
/// forward (clockwise), swing leg swinging forward.
fn heel_strike_state(pm: &PlanarModel, f1: PointId) -> ([f64; 4], [f64; 4]) {
    let (th1, th2) = (-0.25f64, 0.25f64);
    let (w1, w2) = (-1.1, -0.3);
    let mut q = [0.0, 0.0, th1, th2];
    let p = pm.point_position(f1, &q).unwrap();
    q[0] -= p[0];
    q[1] -= p[1];
    // q̇ with foot 1 at rest: [ẋ, ẏ] = −J_θ θ̇
    let mut jac = [0.0; 8];
    pm.point_jacobian(f1, &q, &mut jac).unwrap();
    let xd = -(jac[2] * w1 + jac[3] * w2);
    let yd = -(jac[4 + 2] * w1 + jac[4 + 3] * w2);
    (q, [xd, yd, w1, w2])
}

#[test]
fn impact_map_balances_momentum_pins_the_new_point_and_loses_carnot_energy() {
    let (pm, f1, f2, ..) = compass();
    let (q, qm) = heel_strike_state(&pm, f1);
    let foot2 = pm.point_position(f2, &q).unwrap();
    assert!(
        foot2[1].abs() < 1e-12 && foot2[0] > 0.0,
        "foot 2 on the ground ahead"
    );
    let (mut qp, mut lam) = ([0.0; 4], [0.0; 2]);
    pm.impact(&q, &qm, &[f2], &mut qp, &mut lam).unwrap();
    // C q̇⁺ = 0
    let v2 = pm.point_velocity(f2, &q, &qp).unwrap();
    assert!(v2[0].abs() < 1e-12 && v2[1].abs() < 1e-12);
    // M (q̇⁺ − q̇⁻) = Cᵀ Λ
    let mut mm = [0.0; 16];
    pm.mass_matrix(&q, &mut mm).unwrap();
    let mut rhs = [0.0; 4];
    pm.add_point_force(f2, &q, [lam[0], lam[1]], &mut rhs)
        .unwrap();
    for i in 0..4 {
        let lhs: f64 = (0..4).map(|j| mm[i * 4 + j] * (qp[j] - qm[j])).sum();
        assert!((lhs - rhs[i]).abs() < 1e-10, "row {i}: {lhs} vs {}", rhs[i]);
    }
    // Carnot: ½ Δq̇ᵀ M Δq̇ = T⁻ − T⁺ > 0
    let loss = pm.carnot_loss(&q, &qm, &qp).unwrap();
    let drop = pm.kinetic_energy(&q, &qm).unwrap() - pm.kinetic_energy(&q, &qp).unwrap();
    assert!(loss > 0.1, "a real loss: {loss}");
    assert!(
        (loss - drop).abs() < 1e-10 * drop.abs().max(1.0),
        "{loss} vs {drop}"
    );
    // release candidate consistent: Λ_n ≥ 0 at the new foot, old foot separates
    let mut sep = [0.0];
    pm.separation_velocities(&q, &qp, &[f1], [0.0, 1.0], &mut sep)
        .unwrap();
    assert!(lam[1] > 0.0, "normal impulse {}", lam[1]);
    assert!(sep[0] > 0.0, "old foot separates at {} m/s", sep[0]);
    // the impact map is linear in q̇⁻: reversing the approach reverses the
    // impulse, and the same release becomes inconsistent (pulling ground)
    let qm_rev = qm.map(|v| -v);
    let (mut qp2, mut lam2) = ([0.0; 4], [0.0; 2]);
    pm.impact(&q, &qm_rev, &[f2], &mut qp2, &mut lam2).unwrap();
    assert!((lam2[1] + lam[1]).abs() < 1e-10 && lam2[1] < 0.0);
    pm.separation_velocities(&q, &qp2, &[f1], [0.0, 1.0], &mut sep)
        .unwrap();
    assert!(sep[0] < 0.0);
}

#[test]
fn impact_derivatives_match_finite_differences() {
    let (pm, f1, f2, ..) = compass();
    let (q, qm) = heel_strike_state(&pm, f1);
    let eval = |q: &[f64; 4], qm: &[f64; 4]| -> [f64; 6] {
        let (mut qp, mut lam) = ([0.0; 4], [0.0; 2]);
        pm.impact(q, qm, &[f2], &mut qp, &mut lam).unwrap();
        [qp[0], qp[1], qp[2], qp[3], lam[0], lam[1]]
    };
    let h = 1e-6;
    for k in 0..8 {
        let mut qd: [Dual64; 4] = q.map(Dual64::from_re);
        let mut qmd: [Dual64; 4] = qm.map(Dual64::from_re);
        if k < 4 {
            qd[k].eps = 1.0;
        } else {
            qmd[k - 4].eps = 1.0;
        }
        let (mut qp, mut lam) = ([Dual64::from_re(0.0); 4], [Dual64::from_re(0.0); 2]);
        pm.impact(&qd, &qmd, &[f2], &mut qp, &mut lam).unwrap();
        let ad = [qp[0], qp[1], qp[2], qp[3], lam[0], lam[1]].map(|d| d.eps);
        let (mut qa, mut qb, mut ma, mut mb) = (q, q, qm, qm);
        if k < 4 {
            qa[k] += h;
            qb[k] -= h;
        } else {
            ma[k - 4] += h;
            mb[k - 4] -= h;
        }
        let (fa, fb) = (eval(&qa, &ma), eval(&qb, &mb));
        for i in 0..6 {
            let fd = (fa[i] - fb[i]) / (2.0 * h);
            assert!(
                (fd - ad[i]).abs() < 1e-6 * (1.0 + fd.abs()),
                "d out[{i}]/d in[{k}]: AD {} vs FD {fd}",
                ad[i]
            );
        }
        let loss = pm.carnot_loss(&qd, &qmd, &qp).unwrap();
        assert!(loss.re > 0.0);
    }
}

#[test]
fn impact_rejects_bad_input() {
    let (pm, f1, f2, ..) = compass();
    let (q, qm) = heel_strike_state(&pm, f1);
    let (mut qp, mut lam) = ([0.0; 4], [0.0; 2]);
    assert!(pm.impact(&q, &qm[..3], &[f2], &mut qp, &mut lam).is_err());
    assert!(
        pm.impact(&q, &qm, &[PointId(9)], &mut qp, &mut lam)
            .is_err()
    );
    // the same point twice: dependent constraints, singular system
    let mut lam4 = [0.0; 4];
    assert!(pm.impact(&q, &qm, &[f2, f2], &mut qp, &mut lam4).is_err());
    let mut sep = [0.0];
    assert!(
        pm.separation_velocities(&q, &qp, &[f1], [0.0, 2.0], &mut sep)
            .is_err()
    );
}

#[test]
fn leg_swap_permutation_exchanges_the_angle_coordinates() {
    let (pm, _, _, b1, b2) = compass();
    assert_eq!(pm.swap_permutation(&[(b1, b2)]).unwrap(), vec![0, 1, 3, 2]);
    assert_eq!(pm.swap_permutation(&[]).unwrap(), vec![0, 1, 2, 3]);
    assert!(pm.swap_permutation(&[(b1, b1)]).is_err());
    let mut other = PlanarModel::new();
    let a = other.add_base_body(1.0, 0.0).unwrap();
    let b = other
        .add_body_jointed(a, [0.0, 0.5], [0.0, 0.5], 2.0, 0.0)
        .unwrap();
    assert!(other.swap_permutation(&[(a, b)]).is_err());
}
