//! Physics checks: energy conservation of unforced single-phase motion
//! (τ = 0, with and without the passive hip), Carnot's energy loss of the
//! impact map, and the release test.

#![allow(clippy::needless_range_loop)]

use crutch_model::impact::{analyse_strike, carnot_loss, impact};
use crutch_model::{Contact, CrutchModel, CrutchParameters};

fn model(hip: bool) -> CrutchModel {
    let p = CrutchParameters {
        n_hip: if hip { 2.0 } else { 0.0 },
        ..Default::default()
    };
    CrutchModel::new(&p).unwrap()
}

fn rhs(md: &CrutchModel, z: &[f64; 10], contacts: &[Contact]) -> [f64; 10] {
    let q: [f64; 5] = z[..5].try_into().unwrap();
    let v: [f64; 5] = z[5..].try_into().unwrap();
    let (a, _) = md
        .constrained_accel(&q, &v, 0.0, contacts)
        .expect("regular");
    let mut d = [0.0; 10];
    d[..5].copy_from_slice(&v);
    d[5..].copy_from_slice(&a);
    d
}

/// RK4 on the index-1 form; returns (max |E − E0|, max contact drift, max |C v|, E0).
fn simulate(
    md: &CrutchModel,
    q0: [f64; 5],
    v0: [f64; 5],
    contacts: &[Contact],
    t: f64,
    h: f64,
) -> (f64, f64, f64, f64) {
    let mut z = [0.0; 10];
    z[..5].copy_from_slice(&q0);
    z[5..].copy_from_slice(&v0);
    let e0 = md.energy(&q0, &v0);
    let r0: Vec<[f64; 2]> = contacts.iter().map(|&c| md.contact_point(c, &q0)).collect();
    let (mut de, mut dc, mut dv) = (0.0f64, 0.0f64, 0.0f64);
    let n = (t / h).round() as usize;
    for _ in 0..n {
        let k1 = rhs(md, &z, contacts);
        let mut zt = z;
        for i in 0..10 {
            zt[i] = z[i] + 0.5 * h * k1[i];
        }
        let k2 = rhs(md, &zt, contacts);
        for i in 0..10 {
            zt[i] = z[i] + 0.5 * h * k2[i];
        }
        let k3 = rhs(md, &zt, contacts);
        for i in 0..10 {
            zt[i] = z[i] + h * k3[i];
        }
        let k4 = rhs(md, &zt, contacts);
        for i in 0..10 {
            z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let q: [f64; 5] = z[..5].try_into().unwrap();
        let v: [f64; 5] = z[5..].try_into().unwrap();
        de = de.max((md.energy(&q, &v) - e0).abs());
        for (c, r0) in contacts.iter().zip(&r0) {
            let r = md.contact_point(*c, &q);
            dc = dc.max((r[0] - r0[0]).abs()).max((r[1] - r0[1]).abs());
            let cv = md.contact_velocity(*c, &q, &v);
            dv = dv.max(cv[0].abs()).max(cv[1].abs());
        }
    }
    (de, dc, dv, e0)
}

fn ph1_start(md: &CrutchModel) -> ([f64; 5], [f64; 5]) {
    let q = md.place_on_contact(&[0.35, -0.10, 0.30], Contact::Foot, [0.0, 0.0]);
    let v = md.consistent_velocity(&q, &[0.8, 0.3, -1.1], Contact::Foot);
    (q, v)
}

fn ph3_start(md: &CrutchModel) -> ([f64; 5], [f64; 5]) {
    let q = md.place_on_contact(&[0.30, -0.15, -0.35], Contact::Tip, [1.0, 0.0]);
    let v = md.consistent_velocity(&q, &[-1.0, 0.2, 2.0], Contact::Tip);
    (q, v)
}

#[test]
fn stance_on_feet_conserves_energy() {
    // spec §6.3: E0 = 725.616517 J without, 721.928556 J with the hip moment
    for (hip, e_ref) in [(false, 725.616517), (true, 721.928556)] {
        let md = model(hip);
        let (q, v) = ph1_start(&md);
        let (de, dc, dv, e0) = simulate(&md, q, v, &[Contact::Foot], 1.0, 1e-4);
        assert!((e0 - e_ref).abs() < 1e-5, "E0 {e0} vs {e_ref}");
        assert!(de < 1e-6, "hip {hip}: energy drift {de:e} J");
        assert!(
            dc < 1e-7 && dv < 1e-7,
            "hip {hip}: contact drift {dc:e} m, {dv:e} m/s"
        );
    }
}

#[test]
fn swing_on_crutches_conserves_energy() {
    for (hip, e_ref) in [(false, 776.061699), (true, 780.745161)] {
        let md = model(hip);
        let (q, v) = ph3_start(&md);
        let (de, dc, dv, e0) = simulate(&md, q, v, &[Contact::Tip], 1.0, 1e-4);
        assert!((e0 - e_ref).abs() < 1e-5, "E0 {e0} vs {e_ref}");
        assert!(de < 1e-6, "hip {hip}: energy drift {de:e} J");
        assert!(
            dc < 1e-7 && dv < 1e-7,
            "hip {hip}: contact drift {dc:e} m, {dv:e} m/s"
        );
    }
}

#[test]
fn double_support_conserves_energy() {
    // the 1-DoF four-bar (spec §6.3: ph2, 0.3 s), hip on
    let md = model(true);
    let q = md
        .double_contact_pose(-0.15, 0.0, 1.0, Contact::Foot, [0.35, -0.4])
        .unwrap();
    // null-space velocity: choose θ̇, solve σ̇ from the tip constraint given foot-consistent x,y
    let ct = md.contact_jacobian(Contact::Tip, &q);
    let cf = md.contact_jacobian(Contact::Foot, &q);
    // v = [ẋ, ẏ, σ̇, φ̇, θ̇] with φ̇ = 0.5 and 4 constraint rows: solve for the other four
    let mut a = vec![0.0; 16];
    let mut b = vec![0.0; 4];
    let cols = [0usize, 1, 2, 4];
    for (r, row) in [ct[0], ct[1], cf[0], cf[1]].iter().enumerate() {
        for (k, &c) in cols.iter().enumerate() {
            a[r * 4 + k] = row[c];
        }
        b[r] = -row[3] * 0.5;
    }
    autodiff_dyn::planar::solve_dense_in_place(&mut a, &mut b, 4).unwrap();
    let v = [b[0], b[1], b[2], 0.5, b[3]];
    let (de, dc, dv, _) = simulate(&md, q, v, &[Contact::Foot, Contact::Tip], 0.3, 1e-4);
    assert!(de < 1e-6 && dc < 1e-7 && dv < 1e-7, "{de:e} {dc:e} {dv:e}");
}

/// λ of the index-1 solve is the total ground reaction (Newton for the whole
/// system: m a_com = Σλ + m g), with the CoM acceleration from the model's own
/// accelerations (a_com = Σ m_i a_Gi / m, computed from q̈ by the mass matrix's
/// first two rows: M[0..2] q̈ + k[0..2] = m a_com).
#[test]
fn lambda_is_ground_reaction() {
    let md = model(true);
    for (q, v, c) in [
        (ph1_start(&md).0, ph1_start(&md).1, Contact::Foot),
        (ph3_start(&md).0, ph3_start(&md).1, Contact::Tip),
    ] {
        let (a, lam) = md.constrained_accel(&q, &v, 7.0, &[c]).unwrap();
        // CoM acceleration by central differences of the CoM along q(t) = q + v t + a t²/2
        let com = |t: f64| {
            let qq: Vec<f64> = (0..5)
                .map(|i| q[i] + v[i] * t + 0.5 * a[i] * t * t)
                .collect();
            let p = md.points(&qq.try_into().unwrap());
            let d = &md.derived;
            [
                (d.m1 * p.com1[0] + d.m2 * p.com2[0] + d.m3 * p.com3[0]) / d.m,
                (d.m1 * p.com1[1] + d.m2 * p.com2[1] + d.m3 * p.com3[1]) / d.m,
            ]
        };
        let h = 1e-4;
        let (cp, c0, cm) = (com(h), com(0.0), com(-h));
        let d = &md.derived;
        for k in 0..2 {
            let acc = (cp[k] - 2.0 * c0[k] + cm[k]) / (h * h);
            let want = lam[k] + if k == 1 { -d.m * d.g } else { 0.0 };
            assert!(
                (d.m * acc - want).abs() < 1e-2,
                "{c:?} {k}: {} vs {want}",
                d.m * acc
            );
        }
    }
}

#[test]
fn impact_loses_energy_by_carnot() {
    let md = model(true);
    let mut seed = 7u64;
    let mut rnd = |s: f64| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * s
    };
    for _ in 0..40 {
        let q = [rnd(1.0), 1.0 + rnd(0.2), rnd(0.6), rnd(0.5), rnd(0.6)];
        let v = [rnd(2.0), rnd(2.0), rnd(3.0), rnd(3.0), rnd(3.0)];
        for set in [
            vec![Contact::Tip],
            vec![Contact::Foot],
            vec![Contact::Tip, Contact::Foot],
        ] {
            let im = impact(&md, &q, &v, &set).unwrap();
            let v_plus: [f64; 5] = im.qd_plus.clone().try_into().unwrap();
            let carnot = carnot_loss(&md, &q, &v, &v_plus);
            assert!(im.energy_change <= 1e-12, "ΔT = {}", im.energy_change);
            assert!((im.energy_change - carnot).abs() < 1e-9 * (1.0 + carnot.abs()));
            for &c in &set {
                let cv = md.contact_velocity(c, &q, &v_plus);
                assert!(cv[0].abs() < 1e-11 && cv[1].abs() < 1e-11, "C v+ = 0");
            }
            // impulse–momentum: M Δv = Cᵀ Λ
            let m = md.mass_matrix(&q);
            for i in 0..5 {
                let lhs: f64 = (0..5).map(|j| m[i][j] * (v_plus[j] - v[j])).sum();
                let mut rhs = 0.0;
                for (ci, &c) in set.iter().enumerate() {
                    let cj = md.contact_jacobian(c, &q);
                    rhs += cj[0][i] * im.impulse[2 * ci] + cj[1][i] * im.impulse[2 * ci + 1];
                }
                assert!((lhs - rhs).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn release_test_at_4_3_states() {
    let md = model(true);
    let qb = md
        .double_contact_pose(-0.15, 0.0, 1.0, Contact::Foot, [0.35, -0.4])
        .unwrap();
    let vb = md.consistent_velocity(&qb, &[0.3, -0.3, -1.3], Contact::Foot);
    let s = analyse_strike(&md, &qb, &vb, Contact::Tip, Contact::Foot, 0.0).unwrap();
    assert!(
        !s.keep_both_consistent,
        "keep-both must be inconsistent at crutch strike"
    );
    assert!(s.release_consistent);
    assert!(
        (s.keep_both_old_normal_impulse - (-58.7)).abs() < 0.05,
        "Λ_F,y = {}",
        s.keep_both_old_normal_impulse
    );
    assert!(
        (s.release.impulse[0] - (-21.5)).abs() < 0.05 && (s.release.impulse[1] - 52.7).abs() < 0.05
    );
    assert!((s.release_old_normal_velocity - 0.414).abs() < 5e-4);
    assert!((s.release.energy_change + 29.1).abs() < 0.05);

    let qc = md
        .double_contact_pose(-0.05, 2.0, 1.0, Contact::Tip, [-0.35, 0.45])
        .unwrap();
    let vc = md.consistent_velocity(&qc, &[-1.0, -0.2, 0.5], Contact::Tip);
    let s = analyse_strike(&md, &qc, &vc, Contact::Foot, Contact::Tip, 0.0).unwrap();
    assert!(!s.keep_both_consistent && s.release_consistent);
    assert!((s.keep_both_old_normal_impulse - (-52.5)).abs() < 0.05);
    assert!(
        (s.release.impulse[0] - (-42.1)).abs() < 0.05 && (s.release.impulse[1] - 49.3).abs() < 0.05
    );
    assert!((s.release_old_normal_velocity - 0.4655).abs() < 5e-4);
    assert!((s.release.energy_change + 40.6).abs() < 0.05);
    assert!(
        s.release_friction_ratio > 0.8,
        "friction cone active at foot strike"
    );
}

/// The keep-both approach cone: its linear maps reproduce the keep-both
/// impulses of the full impact map at the §4.3 crutch-strike state, an
/// approach direction inside the reported range is keep-both consistent and
/// the directions just outside it and straight down are not.
#[test]
fn keep_both_cone_matches_the_impact_map() {
    use crutch_model::impact::keep_both_cone;
    let md = model(true);
    let q = md
        .double_contact_pose(-0.15, 0.0, 1.0, Contact::Foot, [0.35, -0.4])
        .unwrap();
    let c = keep_both_cone(&md, &q, Contact::Tip, Contact::Foot).unwrap();
    // velocities with the feet at rest: Λ_y = a·w, b·w with w the tip velocity
    for rates in [[0.3, -0.3, -1.3], [-1.0, 0.4, 0.2], [2.0, 0.0, -0.5]] {
        let v = md.consistent_velocity(&q, &rates, Contact::Foot);
        let w = md.contact_velocity(Contact::Tip, &q, &v);
        let kb = impact(&md, &q, &v, &[Contact::Tip, Contact::Foot]).unwrap();
        let a = c.new_normal_per_velocity;
        let b = c.old_normal_per_velocity;
        assert!(
            (a[0] * w[0] + a[1] * w[1] - kb.impulse[1]).abs() < 1e-9 * (1.0 + kb.impulse[1].abs())
        );
        assert!(
            (b[0] * w[0] + b[1] * w[1] - kb.impulse[3]).abs() < 1e-9 * (1.0 + kb.impulse[3].abs())
        );
    }
    println!("cone at the §4.3 crutch-strike pose: {c:?}");
    // straight down is inconsistent (the §4.3 finding); the cone is a sliver
    let down = [0.0, -1.0];
    let ok = |d: [f64; 2]| {
        let a = c.new_normal_per_velocity;
        let b = c.old_normal_per_velocity;
        a[0] * d[0] + a[1] * d[1] >= 0.0 && b[0] * d[0] + b[1] * d[1] >= 0.0 && d[1] <= 0.0
    };
    assert!(!ok(down));
    assert!(c.width_deg < 30.0, "{c:?}");
    // at this pose the cone is a sliver (measured 0.71°), not empty
    let [lo, hi] = c.range_deg.expect("a non-empty cone at the §4.3 pose");
    let dir = |deg: f64| [deg.to_radians().cos(), deg.to_radians().sin()];
    let mid = 0.5 * (lo + hi);
    assert!(ok(dir(mid)), "{c:?}");
    // the impact map agrees at the mid direction
    let speed = 0.3;
    let w = dir(mid);
    // a velocity with the feet at rest and tip velocity speed·w: solve
    // for the rates by least squares over the three angular rates
    let cj_t = md.contact_jacobian(Contact::Tip, &q);
    let cj_f = md.contact_jacobian(Contact::Foot, &q);
    // tip velocity of consistent_velocity(rates, Foot) = (C_T[:,2..] − C_F[:,2..]) rates
    let g = |r: usize, j: usize| cj_t[r][2 + j] - cj_f[r][2 + j];
    // minimum-norm solution of the 2×3 system G r = speed·w
    let gg = [
        [
            (0..3).map(|j| g(0, j) * g(0, j)).sum::<f64>(),
            (0..3).map(|j| g(0, j) * g(1, j)).sum::<f64>(),
        ],
        [
            (0..3).map(|j| g(1, j) * g(0, j)).sum::<f64>(),
            (0..3).map(|j| g(1, j) * g(1, j)).sum::<f64>(),
        ],
    ];
    let det = gg[0][0] * gg[1][1] - gg[0][1] * gg[1][0];
    let rhs = [speed * w[0], speed * w[1]];
    let y = [
        (gg[1][1] * rhs[0] - gg[0][1] * rhs[1]) / det,
        (-gg[1][0] * rhs[0] + gg[0][0] * rhs[1]) / det,
    ];
    let rates = [
        g(0, 0) * y[0] + g(1, 0) * y[1],
        g(0, 1) * y[0] + g(1, 1) * y[1],
        g(0, 2) * y[0] + g(1, 2) * y[1],
    ];
    let v = md.consistent_velocity(&q, &rates, Contact::Foot);
    let wt = md.contact_velocity(Contact::Tip, &q, &v);
    assert!((wt[0] - rhs[0]).abs() < 1e-12 && (wt[1] - rhs[1]).abs() < 1e-12);
    let s = analyse_strike(&md, &q, &v, Contact::Tip, Contact::Foot, 0.0).unwrap();
    assert!(s.keep_both_consistent, "{s:?}");
    let outside = dir(lo - 1.0);
    assert!(!ok(outside) || lo - 1.0 < -180.0);
}

/// A soft foot touchdown into the second double support: the transition's
/// assembly-mode row is positive for a pre pose in the layout's mode and
/// negative for the other closed pose with the same θ (which the θ
/// continuity row alone would accept), and the mode sign is the sign of
/// the shoulder flexion σ − φ.
/// Transition options of the exact statement (no tolerances, μ = 0.8).
fn exact_options() -> crutch_model::styles::parts::TransitionOptions {
    crutch_model::styles::parts::TransitionOptions {
        impulse_friction: false,
        mu: 0.8,
        shift_stride: false,
        touchdown_speed_tolerance: 0.0,
        continuity_tolerance: 0.0,
        touchdown_gap: None,
    }
}

/// A transition's outputs at the endpoint pair (pre: states, algebraics;
/// post: states, moment τ⁺, algebraics) with parameters `p`.
#[allow(clippy::too_many_arguments)]
fn transition_outputs(
    tr: &crutch_model::styles::parts::Transition,
    x_pre: &[f64],
    z_pre: &[f64],
    x_post: &[f64],
    tau_post: f64,
    z_post: &[f64],
    p: &[f64],
) -> Vec<f64> {
    use ocp_core::{BoundaryArgs, BoundaryFunction, EndpointArgs};
    let eps = [
        EndpointArgs {
            x: x_pre,
            u: &[0.0],
            z: z_pre,
        },
        EndpointArgs {
            x: x_post,
            u: &[tau_post],
            z: z_post,
        },
    ];
    let no_integrals: [&[f64]; 0] = [];
    let args = BoundaryArgs {
        endpoints: &eps,
        t0: &[0.0, 0.0],
        duration: &[0.3, 0.3],
        integrals: &no_integrals,
        p,
        v: &[],
    };
    let mut out = vec![0.0; tr.num_outputs()];
    tr.eval(&args, &mut out);
    out
}

#[test]
fn strike_into_double_support_keeps_the_assembly_mode() {
    use crutch_model::config::AssemblyMode;
    use crutch_model::model::Phase;
    use crutch_model::styles::layout_of;
    use crutch_model::styles::parts::{Ctx, FloorPoint, Formulation, Transition, TransitionKind};
    use std::sync::Arc;
    let md = Arc::new(model(true));
    let (l1, l2) = (0.465, 0.2);
    let th = 0.22;
    for mode in [AssemblyMode::ShoulderFlexed, AssemblyMode::ShoulderExtended] {
        let pre = layout_of(Phase::SwingOnCrutches, Formulation::Partitioned);
        let mut post = layout_of(Phase::DoubleSupport2, Formulation::Partitioned);
        post.assembly = mode;
        let tr = Transition {
            ctx: Ctx { model: md.clone() },
            pre: pre.clone(),
            post: post.clone(),
            kind: TransitionKind::SoftStrike {
                new: Contact::Foot,
                old: Contact::Tip,
            },
            new_floor: FloorPoint::Stride,
            opts: exact_options(),
        };
        let (lo, hi) = tr.bounds();
        let p = [l1, l2, 0.5];
        for pre_mode in [1.0, -1.0] {
            // a closed pose at rest, in the four-bar mode `pre_mode`
            let (q, h2): ([f64; 5], f64) =
                md.four_bar_pose(th, [l1 + l2, 0.0], [l1, 0.0], pre_mode);
            assert!(h2 > 0.0);
            let flexion = (q[2] - q[3]).sin();
            assert_eq!(flexion.signum(), pre_mode, "mode = sign of σ − φ");
            let x_pre = pre.states_from(&q, &[0.0; 5]);
            let x_post = post.states_from(&q, &[0.0; 5]);
            let z_pre = vec![0.0; pre.num_algebraics()];
            let z_post = vec![0.0; post.num_algebraics()];
            let out = transition_outputs(&tr, &x_pre, &z_pre, &x_post, 0.0, &z_post, &p);
            let last = out.len() - 1;
            // every other row holds (the same θ, both contacts at rest) ...
            for i in 0..last {
                assert!(
                    out[i] >= lo[i] - 1e-9 && out[i] <= hi[i] + 1e-9,
                    "row {i}: {} in [{}, {}]",
                    out[i],
                    lo[i],
                    hi[i]
                );
            }
            // ... and the mode row decides
            let consistent = pre_mode == mode.sign();
            assert_eq!(
                out[last] >= lo[last],
                consistent,
                "{mode:?}, pre mode {pre_mode}"
            );
            assert!((out[last].abs() - h2.sqrt()).abs() < 1e-12);
        }
    }
}

/// The lift-off by a moment step: its row is the released foot's vertical
/// acceleration at the start of the swing under the swing's moment τ⁺
/// (checked against a finite difference of the foot's velocity along the
/// simulated swing), its continuity rows hold for a continuous state, and
/// the moment decides: some τ⁺ lift the feet, others would drive them
/// into the floor.
#[test]
fn moment_step_lift_off_row_is_the_released_contact_acceleration() {
    use crutch_model::config::AssemblyMode;
    use crutch_model::model::Phase;
    use crutch_model::styles::layout_of;
    use crutch_model::styles::parts::{Ctx, FloorPoint, Formulation, Transition, TransitionKind};
    use std::sync::Arc;
    let md = Arc::new(model(true));
    let (l1, l2) = (0.465, 0.2);
    let mut pre = layout_of(Phase::DoubleSupport1, Formulation::Partitioned);
    pre.assembly = AssemblyMode::ShoulderFlexed;
    let post = layout_of(Phase::SwingOnCrutches, Formulation::Partitioned);
    let tr = Transition {
        ctx: Ctx { model: md.clone() },
        pre: pre.clone(),
        post: post.clone(),
        kind: TransitionKind::LiftOffByMomentStep { old: Contact::Foot },
        new_floor: FloorPoint::L1,
        opts: exact_options(),
    };
    let (lo, hi) = tr.bounds();
    assert_eq!((lo.last(), hi.last()), (Some(&0.0), Some(&f64::INFINITY)));
    let p = [l1, l2, 0.3, 0.1];
    let (q, h2): ([f64; 5], f64) = md.four_bar_pose(-0.1, [0.0, 0.0], [l1, 0.0], 1.0);
    assert!(h2 > 0.0);
    let v = md.four_bar_velocity(&q, -1.2);
    let x_pre = pre.states_from(&q, &v);
    let x_post = post.states_from(&q, &v);
    let z_pre = vec![0.0; pre.num_algebraics()];
    let (mut lifts, mut presses) = (0, 0);
    for k in -10..=10 {
        let tau = 15.0 * k as f64;
        let (a, lam) = md
            .constrained_accel(&q, &v, tau, &[Contact::Tip])
            .expect("regular");
        let z_post = post.algebraics_from(&a, &lam);
        let out = transition_outputs(&tr, &x_pre, &z_pre, &x_post, tau, &z_post, &p);
        let last = out.len() - 1;
        for (i, r) in out[..last].iter().enumerate() {
            assert!(r.abs() < 1e-12, "continuity row {i}: {r}");
        }
        // the foot's vertical acceleration by a finite difference of its
        // velocity along the swing (RK4 step of h with the moment τ)
        let h = 1e-6;
        let f = |z: &[f64; 10]| {
            let qq: [f64; 5] = z[..5].try_into().unwrap();
            let vv: [f64; 5] = z[5..].try_into().unwrap();
            let (aa, _) = md
                .constrained_accel(&qq, &vv, tau, &[Contact::Tip])
                .unwrap();
            let mut d = [0.0; 10];
            d[..5].copy_from_slice(&vv);
            d[5..].copy_from_slice(&aa);
            d
        };
        let mut z0 = [0.0; 10];
        z0[..5].copy_from_slice(&q);
        z0[5..].copy_from_slice(&v);
        let add = |z: &[f64; 10], d: &[f64; 10], s: f64| {
            let mut r = *z;
            for i in 0..10 {
                r[i] += s * d[i];
            }
            r
        };
        let k1 = f(&z0);
        let k2 = f(&add(&z0, &k1, h / 2.0));
        let k3 = f(&add(&z0, &k2, h / 2.0));
        let k4 = f(&add(&z0, &k3, h));
        let mut z1 = z0;
        for i in 0..10 {
            z1[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let vy = |z: &[f64; 10]| {
            let qq: [f64; 5] = z[..5].try_into().unwrap();
            let vv: [f64; 5] = z[5..].try_into().unwrap();
            md.contact_velocity(Contact::Foot, &qq, &vv)[1]
        };
        assert!(vy(&z0).abs() < 1e-12, "the foot rests at the lift-off");
        let a_fd = (vy(&z1) - vy(&z0)) / h;
        assert!(
            (out[last] - a_fd).abs() < 1e-4 * (1.0 + a_fd.abs()),
            "τ = {tau}: row {} vs finite difference {a_fd}",
            out[last]
        );
        if out[last] > 0.0 {
            lifts += 1;
        } else {
            presses += 1;
        }
    }
    assert!(lifts > 0 && presses > 0, "lifts {lifts}, presses {presses}");
}

/// The touchdown-gap rows of a soft strike, `C_new q̇⁻ ∓ δ` with δ the
/// static parameter `p[k]`: they hold exactly when every component of the
/// touching-down point's velocity is at most δ in size.
#[test]
fn touchdown_gap_rows_bound_the_touchdown_speed() {
    use crutch_model::config::AssemblyMode;
    use crutch_model::model::Phase;
    use crutch_model::styles::layout_of;
    use crutch_model::styles::parts::{Ctx, FloorPoint, Formulation, Transition, TransitionKind};
    use std::sync::Arc;
    let md = Arc::new(model(true));
    let (l1, l2) = (0.465, 0.2);
    let pre = layout_of(Phase::SwingOnCrutches, Formulation::Partitioned);
    let mut post = layout_of(Phase::DoubleSupport2, Formulation::Partitioned);
    post.assembly = AssemblyMode::ShoulderFlexed;
    let mut opts = exact_options();
    opts.touchdown_gap = Some(3);
    let tr = Transition {
        ctx: Ctx { model: md.clone() },
        pre: pre.clone(),
        post: post.clone(),
        kind: TransitionKind::SoftStrike {
            new: Contact::Foot,
            old: Contact::Tip,
        },
        new_floor: FloorPoint::Stride,
        opts,
    };
    let (lo, hi) = tr.bounds();
    let (q, h2): ([f64; 5], f64) = md.four_bar_pose(0.22, [l1 + l2, 0.0], [l1, 0.0], 1.0);
    assert!(h2 > 0.0);
    // the swing's rates move the feet: (σ̇, φ̇, θ̇) = (0.3, −0.2, 0.5) rad/s
    let x_pre = {
        let mut x = pre.states_from(&q, &[0.0; 5]);
        x[3..6].copy_from_slice(&[0.3, -0.2, 0.5]);
        x
    };
    let p0 = [l1, l2, 0.5, 0.0];
    let (qf, vf) = pre.q_v(&md, &x_pre, &p0);
    let w = md.contact_velocity(Contact::Foot, &qf, &vf);
    let speed = w[0].abs().max(w[1].abs());
    assert!(speed > 0.05, "the feet move: {w:?}");
    let x_post = post.states_from(&qf, &md.four_bar_velocity(&qf, vf[4]));
    let z_pre = vec![0.0; pre.num_algebraics()];
    let z_post = vec![0.0; post.num_algebraics()];
    for (delta, holds) in [
        (0.5 * speed, false),
        (0.999 * speed, false),
        (1.001 * speed, true),
        (2.0 * speed, true),
    ] {
        let p = [l1, l2, 0.5, delta];
        let out = transition_outputs(&tr, &x_pre, &z_pre, &x_post, 0.0, &z_post, &p);
        // the 4 gap rows follow the position (2) and continuity (θ, θ̇) rows
        let rows = 4..8;
        let ok = rows
            .clone()
            .all(|i| out[i] >= lo[i] - 1e-12 && out[i] <= hi[i] + 1e-12);
        assert_eq!(ok, holds, "δ = {delta}, speed {speed}: {:?}", &out[rows]);
    }
}
