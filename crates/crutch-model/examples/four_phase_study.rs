//! The four-phase (double-support) study of the crate README (not a test):
//!
//! ```sh
//! cargo run --release -p crutch-model --example four_phase_study -- [N] [TOL,TOL,…] [T_DS_MAX]
//! ```
//!
//! 1. The keep-both admissible approach cone (`impact::keep_both_cone`) at
//!    the strike poses of the two-phase optimum and over a grid of poses
//!    (σ ∈ ±40°, φ ∈ [−40°, 20°], θ ∈ ±40°, 5° steps).
//! 2. A continuation on the soft-touchdown speed tolerance of the
//!    four-phase style on N intervals per single-support phase (default
//!    10; double support N/4, at least 5): the first point starts from the
//!    two-phase optimum, each next one from the previous solution; stops at
//!    the first failure. Prints a markdown table (J, durations, steps,
//!    status) next to the two-phase optimum on the same mesh. `T_DS_MAX`
//!    replaces the upper bound of the double-support durations (default
//!    1 s, `gait.bounds.double_support_s`).
use std::sync::Arc;

use crutch_model::config::RunConfig;
use crutch_model::gait::{SolveSettings, solve_gait, solve_gait_from, style_options_from};
use crutch_model::impact::keep_both_cone;
use crutch_model::model::{Contact, CrutchModel};
use crutch_model::styles::{FourPhase, GaitStyle, TwoPhase};

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(10);
    let tols: Vec<f64> = args
        .next()
        .unwrap_or_else(|| "1.0,0.5,0.35,0.25,0.15,0.1,0.05,0.02,0.01,0".into())
        .split(',')
        .map(|t| t.parse().expect("tolerance list: comma-separated numbers"))
        .collect();
    let ds_max: Option<f64> = args
        .next()
        .map(|s| s.parse().expect("T_DS_MAX: a duration in s"));
    let mut cfg = RunConfig::default();
    if let Some(t) = ds_max {
        cfg.gait.bounds.double_support_s[1] = t;
    }
    let model = Arc::new(CrutchModel::new(&cfg.model).expect("default parameters"));
    let mut opts = style_options_from(&cfg);
    opts.intervals = n;
    opts.double_support_intervals = (n / 4).max(5);
    let settings = SolveSettings {
        schedule: vec![n],
        ..SolveSettings::from_config(&cfg)
    };
    let two = TwoPhase
        .build(model.clone(), &opts)
        .expect("two-phase problem");
    let r2 = solve_gait(two, &settings).expect("two-phase solve");
    println!(
        "two-phase optimum, N = {n}: {:?}, J = {:.2}, T = {:.3?} s, L = {:.3?} m",
        r2.status, r2.metrics.objective, r2.metrics.phase_durations_s, r2.metrics.step_lengths_m
    );
    println!("\n## keep-both approach cone at the two-phase strike poses");
    for (k, (new, old)) in [
        (0usize, (Contact::Tip, Contact::Foot)),
        (1, (Contact::Foot, Contact::Tip)),
    ] {
        let ph = &r2.solution.phases[k];
        let last = ph.tau.len() - 1;
        let (q, v) =
            r2.gait.phases[k]
                .layout
                .q_v(&model, &ph.states[last], &r2.solution.parameters);
        let c = keep_both_cone(&model, &q, new, old).expect("regular pose");
        let w = model.contact_velocity(new, &q, &v);
        println!(
            "- {new:?} strike: approach velocity ({:.3}, {:.3}) m/s; Λ_new,y = a·w, a = ({:.1}, {:.1}); Λ_old,y = b·w, b = ({:.1}, {:.1}) N s/(m/s); cone width {:.2}° {:?}",
            w[0],
            w[1],
            c.new_normal_per_velocity[0],
            c.new_normal_per_velocity[1],
            c.old_normal_per_velocity[0],
            c.old_normal_per_velocity[1],
            c.width_deg,
            c.range_deg
        );
    }
    println!("\n## keep-both approach cone over the pose grid");
    for (new, old) in [(Contact::Tip, Contact::Foot), (Contact::Foot, Contact::Tip)] {
        let (mut empty, mut total, mut widest) = (0usize, 0usize, (0.0f64, [0i32; 3]));
        for s in (-40..=40).step_by(5) {
            for p in (-40..=20).step_by(5) {
                for t in (-40..=40).step_by(5) {
                    let q = [
                        0.0,
                        1.0,
                        f64::from(s).to_radians(),
                        f64::from(p).to_radians(),
                        f64::from(t).to_radians(),
                    ];
                    let Some(c) = keep_both_cone(&model, &q, new, old) else {
                        continue;
                    };
                    total += 1;
                    if c.width_deg == 0.0 {
                        empty += 1;
                    }
                    if c.width_deg > widest.0 {
                        widest = (c.width_deg, [s, p, t]);
                    }
                }
            }
        }
        println!(
            "- {new:?} strike: cone empty at {empty} of {total} poses; widest {:.2}° at (σ, φ, θ) = {:?}°",
            widest.0, widest.1
        );
    }
    println!(
        "\n## four-phase, soft touchdowns: continuation on the touchdown speed tolerance (N = {n}, T2, T4 in {:?} s)",
        cfg.gait.bounds.double_support_s
    );
    println!("| tolerance [m/s] | status | J | T1 | T2 | T3 | T4 [s] | L1 | L2 [m] | iterations |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let mut prev: Option<ocp_core::Solution> = None;
    for t in tols {
        let mut o = opts.clone();
        o.touchdown_speed_tolerance_m_per_s = t;
        let mut gp = FourPhase
            .build(model.clone(), &o)
            .expect("four-phase problem");
        if prev.is_none() {
            FourPhase::guess_from_two_phase(
                &mut gp,
                &r2.gait,
                &r2.solution,
                o.guess_double_support_s,
            );
        }
        let r = solve_gait_from(gp, &settings, prev.as_ref()).expect("four-phase solve");
        let d = &r.metrics.phase_durations_s;
        println!(
            "| {t} | {:?} | {:.1} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {} |",
            r.status,
            r.metrics.objective,
            d[0],
            d[1],
            d[2],
            d[3],
            r.metrics.step_lengths_m[0],
            r.metrics.step_lengths_m[1],
            r.iterations
        );
        if !r.success() {
            break;
        }
        prev = Some(r.solution);
    }
}
