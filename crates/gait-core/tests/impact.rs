//! gait-core's strike candidates and keep-both cone against `planar`'s
//! impact map and separation velocities, and against a direct evaluation
//! of the keep-both impulses for sampled approach directions.

use autodiff_dyn::planar::PlanarModel;
use gait_core::impact::{analyse_strike, carnot_loss, impact, keep_both_cone};
use gait_core::stance::solve_impact_set;
use gait_core::{GaitModel, PlanarGait};

/// A three-body chain with two contact points on different bodies.
fn chain() -> PlanarGait {
    let mut pm = PlanarModel::new();
    pm.set_gravity([0.0, -9.81]).unwrap();
    let a = pm.add_base_body(3.0, 0.4).unwrap();
    let b = pm
        .add_body_jointed(a, [0.0, 0.4], [0.0, 0.3], 20.0, 1.5)
        .unwrap();
    let c = pm
        .add_body_jointed(b, [0.0, -0.3], [0.0, 0.45], 12.0, 0.9)
        .unwrap();
    let tip = pm.add_point(a, [0.0, -0.6]).unwrap();
    let foot = pm.add_point(c, [0.0, -0.5]).unwrap();
    PlanarGait::new(pm)
        .unwrap()
        .with_contact("tip", tip)
        .unwrap()
        .with_contact("foot", foot)
        .unwrap()
}

const Q: [f64; 5] = [0.2, 1.1, 0.35, -0.2, -0.3];
const V: [f64; 5] = [0.9, -0.4, 0.8, -0.5, 1.2];

#[test]
fn candidates_equal_the_planar_impact_and_release_test() {
    let g = chain();
    let pm = g.planar();
    let s = analyse_strike(&g, &Q, &V, 0, 1, 0.0).unwrap();
    let (p_new, p_old) = (g.contact_point(0).unwrap(), g.contact_point(1).unwrap());
    let mut qd = [0.0; 5];
    let mut imp = [0.0; 2];
    pm.impact(&Q, &V, &[p_new], &mut qd, &mut imp).unwrap();
    for (a, b) in qd.iter().zip(&s.release.qd_plus) {
        assert!((a - b).abs() < 1e-12);
    }
    assert!((imp[1] - s.release_new_normal_impulse).abs() < 1e-10);
    let mut sep = [0.0];
    pm.separation_velocities(&Q, &qd, &[p_old], [0.0, 1.0], &mut sep)
        .unwrap();
    assert!((sep[0] - s.release_old_normal_velocity).abs() < 1e-12);
    assert_eq!(
        s.release_consistent,
        s.release_new_normal_impulse >= 0.0 && s.release_old_normal_velocity >= 0.0
    );
    let mut qd2 = [0.0; 5];
    let mut imp2 = [0.0; 4];
    pm.impact(&Q, &V, &[p_new, p_old], &mut qd2, &mut imp2)
        .unwrap();
    assert!((imp2[3] - s.keep_both_old_normal_impulse).abs() < 1e-10);
    // Carnot: the loss equals the kinetic-energy drop and the planar value
    for m in [&s.release, &s.keep_both] {
        let loss = carnot_loss(&g, &Q, &V, &m.qd_plus).unwrap();
        assert!(loss >= 0.0);
        assert!((loss + m.energy_change).abs() < 1e-10 * (1.0 + loss));
        let planar = pm.carnot_loss(&Q, &V, &m.qd_plus).unwrap();
        assert!((loss - planar).abs() < 1e-10 * (1.0 + loss));
    }
    let single = impact(&g, &Q, &V, &[0]).unwrap();
    assert_eq!(single, s.release);
}

/// A velocity with the old contact at rest and the new one moving at `w`:
/// the least-norm solution of `[C_new; C_old] q̇ = [w; 0]`.
fn velocity_with(g: &PlanarGait, w: [f64; 2]) -> Vec<f64> {
    let n = 5;
    let mut c = vec![0.0; 4 * n];
    let z = [0.0; 5];
    g.contact_kinematics(0, &Q, &z, &mut c[..2 * n]).unwrap();
    g.contact_kinematics(1, &Q, &z, &mut c[2 * n..]).unwrap();
    let cm = nalgebra::DMatrix::from_row_slice(4, n, &c);
    let rhs = nalgebra::DVector::from_row_slice(&[w[0], w[1], 0.0, 0.0]);
    let y = (&cm * cm.transpose()).lu().solve(&rhs).unwrap();
    (cm.transpose() * y).iter().copied().collect()
}

#[test]
fn keep_both_cone_matches_sampled_impulses() {
    let g = chain();
    let cone = keep_both_cone(&g, &Q, 0, 1).unwrap();
    for k in 0..=36 {
        let deg = -180.0 + 5.0 * k as f64;
        let w = [deg.to_radians().cos(), deg.to_radians().sin()];
        let qd = velocity_with(&g, w);
        let (_, lam) = solve_impact_set(&g, &[0, 1], &Q, &qd).unwrap();
        // the linear model of the cone
        let a = cone.new_normal_per_velocity;
        let b = cone.old_normal_per_velocity;
        assert!((lam[1] - (a[0] * w[0] + a[1] * w[1])).abs() < 1e-9);
        assert!((lam[3] - (b[0] * w[0] + b[1] * w[1])).abs() < 1e-9);
        let consistent = lam[1] >= 0.0 && lam[3] >= 0.0;
        let inside = cone
            .range_deg
            .is_some_and(|[f, l]| f - 1e-9 <= deg && deg <= l + 1e-9);
        // away from the cone's edges the sampled test and the range agree
        let margin = lam[1].abs().min(lam[3].abs());
        if margin > 1e-6 {
            assert_eq!(consistent, inside, "direction {deg}°");
        }
    }
}
