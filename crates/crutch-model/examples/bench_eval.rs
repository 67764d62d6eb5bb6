//! Per-call cost of the NLP evaluations of the default crutch problem (not a
//! test):
//!
//! ```sh
//! cargo run --release -p crutch-model --example bench_eval -- [--intervals 40] [--calls 200]
//! ```
//!
//! Solves the default continuation up to `--intervals` (20, then that
//! mesh), transcribes the problem on that mesh at the optimum (with its
//! multipliers), and times `constraints`, `jacobian_values` and
//! `hessian_values` (best of `--rounds` rounds of `--calls` calls each).
//! Prints one JSON line: ms per call, µs per collocation point, and a
//! checksum of the values (bitwise comparisons across builds and thread
//! counts).

use std::time::Instant;

use clap::Parser;
use crutch_model::app::CommonArgs;
use crutch_model::gait::{SolveSettings, solve_gait_from, style_options_from};
use crutch_model::model::CrutchModel;
use crutch_model::styles::style_for;
use nlp_ipm::NlpProblem;
use ocp_core::{Guess, Mesh};

#[derive(Parser, Debug)]
#[command(about = "Per-call cost of the crutch NLP evaluations")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Intervals per phase of the timed mesh.
    #[arg(long, default_value_t = 40)]
    intervals: usize,
    /// Calls per round.
    #[arg(long, default_value_t = 200)]
    calls: usize,
    /// Rounds (the best is reported).
    #[arg(long, default_value_t = 5)]
    rounds: usize,
}

fn best_of(rounds: usize, calls: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..rounds.max(1) {
        let t = Instant::now();
        for _ in 0..calls.max(1) {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() / calls.max(1) as f64);
    }
    best
}

fn checksum(v: &[f64]) -> u64 {
    v.iter().fold(0u64, |h, x| {
        h.rotate_left(5) ^ x.to_bits().wrapping_mul(0x9e37_79b9_7f4a_7c15)
    })
}

fn main() -> Result<(), String> {
    let args = Args::parse();
    let mut cfg = args.common.resolve().map_err(|e| e.to_string())?;
    cfg.solver.print_level = 0;
    let model = std::sync::Arc::new(CrutchModel::new(&cfg.model).map_err(|e| e.to_string())?);
    let opts = style_options_from(&cfg);
    let gp = style_for(cfg.gait.style)
        .build(model, &opts)
        .map_err(|e| e.to_string())?;
    let mut settings = SolveSettings::from_config(&cfg);
    settings.schedule = vec![20, args.intervals];
    settings.solve_all = true;
    let res = solve_gait_from(gp.clone(), &settings, None).map_err(|e| e.to_string())?;
    let meshes: Vec<Mesh> = res.solution.phases.iter().map(|p| p.mesh.clone()).collect();
    let nlp = gp
        .problem
        .transcribe(
            &meshes,
            settings.transcription,
            &Guess::Solution(Box::new(res.solution.clone())),
        )
        .map_err(|e| e.to_string())?;
    let (n, m) = (nlp.num_variables(), nlp.num_constraints());
    let mut x = vec![0.0; n];
    nlp.initial_point(&mut x);
    let (mut lam, mut zl, mut zu) = (vec![0.0; m], vec![0.0; n], vec![0.0; n]);
    if !nlp.initial_multipliers(&mut lam, &mut zl, &mut zu) {
        lam.iter_mut()
            .enumerate()
            .for_each(|(i, l)| *l = 0.1 + (i % 7) as f64 * 0.1);
    }
    let points: usize = res.solution.phases.iter().map(|p| p.tau.len()).sum();
    let nj = nlp.jacobian_structure().len();
    let nh = nlp.hessian_structure().len();
    let (mut g, mut jv, mut hv) = (vec![0.0; m], vec![0.0; nj], vec![0.0; nh]);
    let tg = best_of(args.rounds, args.calls, || nlp.constraints(&x, &mut g));
    let tj = best_of(args.rounds, args.calls, || nlp.jacobian_values(&x, &mut jv));
    let th = best_of(args.rounds, args.calls, || {
        nlp.hessian_values(&x, 1.0, &lam, &mut hv)
    });
    let us = |t: f64| t * 1e6 / points as f64;
    println!(
        "{}",
        serde_json::json!({
            "intervals_per_phase": args.intervals,
            "collocation_points": points,
            "threads": rayon::current_num_threads(),
            "constraints_ms": tg * 1e3,
            "jacobian_ms": tj * 1e3,
            "hessian_ms": th * 1e3,
            "per_point_us": {"g": us(tg), "jacobian": us(tj), "hessian": us(th), "total": us(tg + tj + th)},
            "checksum": {"g": format!("{:016x}", checksum(&g)), "jacobian": format!("{:016x}", checksum(&jv)), "hessian": format!("{:016x}", checksum(&hv))},
        })
    );
    Ok(())
}
