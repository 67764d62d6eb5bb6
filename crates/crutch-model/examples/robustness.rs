//! Robustness benchmark of the interior-point solver on the crutch-gait NLP
//! (not a test):
//!
//! ```sh
//! cargo run --release -p crutch-model --example robustness -- \
//!     --starts 20 --seed 2026 --nodes 10 --transcription hermite-simpson [--json] \
//!     [--emit-starts FILE] [--max-iter 3000] [--opt name=value ...]
//! ```
//!
//! Draws `--starts` perturbations of the default two-phase guess (the draws
//! of the test `perturbed_guesses_never_panic` for the same seed: step
//! lengths and phase durations scaled by factors in [0.8, 1.2], the three
//! angle states of each phase offset by a constant in [−10°, 10°]), solves
//! each one cold on one mesh, and classifies the result against the
//! unperturbed solve: the same optimum (J within 1e-4 relative), another
//! local optimum, or a failure. With `--json` each start is one JSON line
//! (`start`, `status`, `objective`, `iterations`) and the last line is the
//! summary (`starts`, `success`, `default_optimum`, `other_optimum`,
//! `failed`). `--emit-starts FILE` writes the draws as JSON so that
//! `benches/casadi_crutch.py --starts FILE` applies the same starts to the
//! CasADi + IPOPT statement (`benches/robustness.sh` runs both side by
//! side). `--opt name=value` overrides a field of `nlp_ipm::Options`.

use std::sync::Arc;

use clap::Parser;
use crutch_model::gait::{GaitResult, SolveSettings, solve_gait};
use crutch_model::styles::{GaitStyle, StyleOptions, TwoPhase};
use crutch_model::{CrutchModel, CrutchParameters};
use ocp_core::{Trajectory, TranscriptionKind};
use rand::{Rng, SeedableRng};
use serde::Serialize;

#[derive(Parser, Debug)]
#[command(about = "Robustness of the solver from perturbed crutch-gait guesses")]
struct Args {
    /// Number of perturbed starts.
    #[arg(long, default_value_t = 20)]
    starts: usize,
    /// Seed of the perturbations (ChaCha8).
    #[arg(long, default_value_t = 2026)]
    seed: u64,
    /// Intervals per single-support phase.
    #[arg(long, default_value_t = 10)]
    nodes: usize,
    /// Collocation scheme: hermite-simpson or trapezoidal.
    #[arg(long, default_value = "hermite-simpson")]
    transcription: String,
    /// Iteration limit of each solve.
    #[arg(long, default_value_t = 3000)]
    max_iter: usize,
    /// Print JSON lines instead of a table.
    #[arg(long)]
    json: bool,
    /// Write the drawn starts to this file (input of benches/casadi_crutch.py --starts).
    #[arg(long)]
    emit_starts: Option<std::path::PathBuf>,
    /// Override a field of nlp_ipm::Options, e.g. `--opt mu_strategy="adaptive"`
    /// (the value is parsed as JSON, or taken as a string).
    #[arg(long = "opt")]
    opts: Vec<String>,
    /// Solver print level of each solve (0: quiet).
    #[arg(long, default_value_t = 0)]
    print_level: u8,
    /// Solve only this start (with the draws of all the others).
    #[arg(long)]
    only: Option<usize>,
}

/// One perturbed start: the absolute guess values and the angle offsets.
#[derive(Serialize, Clone, Debug)]
struct Start {
    start: usize,
    guess_l1_m: f64,
    guess_l2_m: f64,
    guess_t1_s: f64,
    guess_t3_s: f64,
    /// Per phase, the offsets of (σ, φ, θ) [rad] added to every guess sample.
    angle_offsets_rad: Vec<[f64; 3]>,
}

#[derive(Serialize)]
struct Line<'a> {
    start: usize,
    status: String,
    objective: f64,
    iterations: usize,
    class: &'a str,
}

#[derive(Serialize)]
struct SummaryLine {
    starts: usize,
    success: usize,
    default_optimum: usize,
    other_optimum: usize,
    failed: usize,
    default_objective: f64,
    nodes: usize,
    transcription: String,
    seed: u64,
}

/// The draws of `perturbed_guesses_never_panic` (same order of calls).
fn draw_starts(base: &StyleOptions, seed: u64, n: usize, phases: usize) -> Vec<Start> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|k| {
            let mut f = || 1.0 + rng.gen_range(-0.2..0.2);
            let (a, b, c, d) = (f(), f(), f(), f());
            let angle_offsets_rad = (0..phases)
                .map(|_| {
                    let mut o = [0.0; 3];
                    for v in o.iter_mut() {
                        *v = rng.gen_range(-10.0f64..10.0).to_radians();
                    }
                    o
                })
                .collect();
            Start {
                start: k,
                guess_l1_m: base.guess_l1_m * a,
                guess_l2_m: base.guess_l2_m * b,
                guess_t1_s: base.guess_t1_s * c,
                guess_t3_s: base.guess_t3_s * d,
                angle_offsets_rad,
            }
        })
        .collect()
}

fn nlp_options(args: &Args) -> Result<nlp_ipm::Options, String> {
    let mut v = serde_json::to_value(nlp_ipm::Options {
        print_level: args.print_level,
        max_iter: args.max_iter,
        ..Default::default()
    })
    .map_err(|e| e.to_string())?;
    for o in &args.opts {
        let (k, val) = o
            .split_once('=')
            .ok_or_else(|| format!("--opt {o}: expected name=value"))?;
        let obj = v.as_object_mut().expect("Options serialize to a map");
        if !obj.contains_key(k) {
            return Err(format!("--opt {k}: not a field of nlp_ipm::Options"));
        }
        let parsed = serde_json::from_str(val).unwrap_or(serde_json::Value::String(val.into()));
        obj.insert(k.to_string(), parsed);
    }
    serde_json::from_value(v).map_err(|e| format!("--opt: {e}"))
}

fn main() {
    let args = Args::parse();
    if let Err(e) = run(&args) {
        eprintln!("robustness: {e}");
        std::process::exit(2);
    }
}

fn run(args: &Args) -> Result<(), String> {
    let transcription = match args.transcription.as_str() {
        "hermite-simpson" => TranscriptionKind::HermiteSimpson,
        "trapezoidal" => TranscriptionKind::Trapezoidal,
        t => {
            return Err(format!(
                "--transcription {t}: expected hermite-simpson or trapezoidal"
            ));
        }
    };
    if args.nodes == 0 {
        return Err("--nodes 0: expected at least 1 interval per phase".into());
    }
    let model =
        Arc::new(CrutchModel::new(&CrutchParameters::default()).map_err(|e| e.to_string())?);
    let base = StyleOptions {
        intervals: args.nodes,
        ..Default::default()
    };
    let settings = SolveSettings {
        transcription,
        schedule: vec![args.nodes],
        solve_all: true,
        nlp: nlp_options(args)?,
        ..Default::default()
    };
    let phases = TwoPhase
        .build(model.clone(), &base)
        .map_err(|e| e.to_string())?
        .guess
        .phases
        .len();
    let starts = draw_starts(&base, args.seed, args.starts, phases);
    if let Some(path) = &args.emit_starts {
        let text = serde_json::to_string_pretty(&starts).map_err(|e| e.to_string())?;
        std::fs::write(path, text).map_err(|e| format!("--emit-starts {}: {e}", path.display()))?;
    }
    let reference = solve_gait(
        TwoPhase
            .build(model.clone(), &base)
            .map_err(|e| e.to_string())?,
        &settings,
    )
    .map_err(|e| e.to_string())?;
    let j0 = reference.metrics.objective;
    if !args.json {
        println!(
            "unperturbed: {:?}, J = {j0:.6}, {} iterations",
            reference.status, reference.iterations
        );
    }
    let (mut same, mut other, mut failed, mut ran) = (0, 0, 0, 0);
    for s in &starts {
        if args.only.is_some_and(|o| o != s.start) {
            continue;
        }
        ran += 1;
        let r = solve_start(&model, &base, s, &settings)?;
        let j = r.metrics.objective;
        let class = if !r.success() {
            failed += 1;
            "failed"
        } else if (j - j0).abs() / j0.abs() < 1e-4 {
            same += 1;
            "default_optimum"
        } else {
            other += 1;
            "other_optimum"
        };
        let line = Line {
            start: s.start,
            status: format!("{:?}", r.status),
            objective: j,
            iterations: r.iterations,
            class,
        };
        if args.json {
            println!(
                "{}",
                serde_json::to_string(&line).map_err(|e| e.to_string())?
            );
        } else {
            println!(
                "start {:2}: {:18} J = {j:12.4} {:5} iterations ({class})",
                s.start, line.status, r.iterations
            );
        }
    }
    let summary = SummaryLine {
        starts: ran,
        success: same + other,
        default_optimum: same,
        other_optimum: other,
        failed,
        default_objective: j0,
        nodes: args.nodes,
        transcription: args.transcription.clone(),
        seed: args.seed,
    };
    println!(
        "{}",
        serde_json::to_string(&summary).map_err(|e| e.to_string())?
    );
    Ok(())
}

fn solve_start(
    model: &Arc<CrutchModel>,
    base: &StyleOptions,
    s: &Start,
    settings: &SolveSettings,
) -> Result<GaitResult, String> {
    let opts = StyleOptions {
        guess_l1_m: s.guess_l1_m,
        guess_l2_m: s.guess_l2_m,
        guess_t1_s: s.guess_t1_s,
        guess_t3_s: s.guess_t3_s,
        ..base.clone()
    };
    let mut gp = TwoPhase
        .build(model.clone(), &opts)
        .map_err(|e| e.to_string())?;
    for (ph, offs) in gp.guess.phases.iter_mut().zip(&s.angle_offsets_rad) {
        if let Trajectory::Samples { values, .. } = &mut ph.states {
            for v in values.iter_mut() {
                for i in 0..3 {
                    v[i] += offs[i];
                }
            }
        }
    }
    solve_gait(gp, settings).map_err(|e| e.to_string())
}
