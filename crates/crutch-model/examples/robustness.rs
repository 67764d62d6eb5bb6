//! Robustness benchmark of the interior-point solver on the crutch-gait NLP
//! (not a test):
//!
//! ```sh
//! cargo run --release -p crutch-model --example robustness -- \
//!     --starts 20 --seed 2026 --nodes 10 --transcription hermite-simpson [--json] \
//!     [--emit-starts FILE] [--max-iter 3000] [--opt name=value ...]
//! ```
//!
//! Draws `--starts` perturbations of the default two-phase guess
//! ([`crutch_model::robustness`], the draws of the test
//! `perturbed_starts_converge` for the same seed: step lengths and phase
//! durations scaled by factors in [0.8, 1.2], the three angle states of each
//! phase offset by a constant in [−10°, 10°]), solves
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
use crutch_model::gait::{SolveSettings, solve_gait};
use crutch_model::robustness::draw_starts;
use crutch_model::styles::{GaitStyle, StyleOptions, TwoPhase};
use crutch_model::{CrutchModel, CrutchParameters};
use ocp_core::TranscriptionKind;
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
        let gp = s
            .two_phase_problem(model.clone(), &base)
            .map_err(|e| e.to_string())?;
        let r = solve_gait(gp, &settings).map_err(|e| e.to_string())?;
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
