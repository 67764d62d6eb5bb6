//! Benchmark of the default crutch-gait solve (not a test):
//!
//! ```sh
//! cargo run --release -p crutch-model --example bench_default_solve -- [--config FILE.toml]
//!     [--nodes N] [--transcription hermite-simpson|trapezoidal] [--repeat R] [--json FILE]
//! ```
//!
//! Runs the same mesh continuation as `crutch-model` (each mesh warm-started
//! from the previous one, stopping when J changes by less than
//! `mesh.objective_tolerance`), one mesh at a time so that the solver's time
//! split of every mesh is available, and prints JSON: wall time, iterations,
//! and the split between problem evaluation (objective, constraints and
//! their exact first and second derivatives) and linear algebra (numeric
//! LDLᵀ factorizations, triangular solves, the symbolic analysis), from
//! `nlp_ipm::SolveResult::timings`. With `--repeat R` the whole continuation
//! runs R times and the fastest wall time is reported with all runs listed.

use std::time::Instant;

use clap::Parser;
use crutch_model::app::CommonArgs;
use crutch_model::gait::{SolveSettings, solve_gait_from, style_options_from};
use crutch_model::model::CrutchModel;
use crutch_model::styles::style_for;
use serde::Serialize;

#[derive(Parser, Debug)]
#[command(about = "Benchmark of the default crutch-gait solve")]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Number of repetitions of the whole continuation.
    #[arg(long, default_value_t = 1)]
    repeat: usize,
    /// Also write the JSON to this file.
    #[arg(long)]
    json: Option<std::path::PathBuf>,
}

#[derive(Serialize, Default, Clone, Copy)]
struct Split {
    total_s: f64,
    evaluation_s: f64,
    linear_algebra_s: f64,
    factorization_s: f64,
    triangular_solves_s: f64,
    symbolic_s: f64,
    other_s: f64,
    /// Numeric factorizations of the KKT matrix.
    factorizations: usize,
}

impl Split {
    fn add(&mut self, t: &nlp_ipm::Timings) {
        self.total_s += t.total;
        self.evaluation_s += t.evaluation;
        self.factorization_s += t.factorization;
        self.triangular_solves_s += t.solve;
        self.symbolic_s += t.symbolic;
        self.factorizations += t.factorizations;
        self.linear_algebra_s += t.factorization + t.solve + t.symbolic;
        self.other_s = self.total_s - self.evaluation_s - self.linear_algebra_s;
    }
}

#[derive(Serialize)]
struct MeshRun {
    intervals_per_phase: usize,
    status: String,
    objective: f64,
    iterations: usize,
    wall_s: f64,
    nlp_variables: usize,
    nlp_constraints: usize,
    jacobian_nonzeros: usize,
    hessian_nonzeros: usize,
    solver: Split,
}

#[derive(Serialize)]
struct Run {
    wall_s: f64,
    iterations: usize,
    status: String,
    objective: f64,
    stride_length_m: f64,
    cycle_time_s: f64,
    speed_m_per_s: f64,
    solver: Split,
    evaluation_fraction: f64,
    linear_algebra_fraction: f64,
    meshes: Vec<MeshRun>,
}

fn run_once(cfg: &crutch_model::config::RunConfig) -> Result<Run, String> {
    let model = std::sync::Arc::new(CrutchModel::new(&cfg.model).map_err(|e| e.to_string())?);
    let opts = style_options_from(cfg);
    let gp = style_for(cfg.gait.style)
        .build(model, &opts)
        .map_err(|e| e.to_string())?;
    let settings = SolveSettings::from_config(cfg);
    let start = Instant::now();
    let mut prev: Option<ocp_core::Solution> = None;
    let mut meshes = Vec::new();
    let mut split = Split::default();
    let mut iterations = 0;
    let mut last = None;
    for &n in &settings.schedule {
        let one = SolveSettings {
            schedule: vec![n],
            ..settings.clone()
        };
        let t0 = Instant::now();
        let res = solve_gait_from(gp.clone(), &one, prev.as_ref()).map_err(|e| e.to_string())?;
        let sol = &res.solution;
        let mut s = Split::default();
        s.add(&sol.timings);
        split.add(&sol.timings);
        iterations += sol.iterations;
        meshes.push(MeshRun {
            intervals_per_phase: n,
            status: format!("{:?}", sol.status),
            objective: res.metrics.objective,
            iterations: sol.iterations,
            wall_s: t0.elapsed().as_secs_f64(),
            nlp_variables: sol.nlp_size.0,
            nlp_constraints: sol.nlp_size.1,
            jacobian_nonzeros: sol.nlp_size.2,
            hessian_nonzeros: sol.nlp_size.3,
            solver: s,
        });
        let ok = res.success();
        let j = res.metrics.objective;
        let rel = last.as_ref().map(|r: &crutch_model::gait::GaitResult| {
            (j - r.metrics.objective).abs() / j.abs().max(1e-300)
        });
        prev = Some(res.solution.clone());
        last = Some(res);
        if !ok {
            break;
        }
        if cfg.mesh.fixed_intervals.is_none()
            && rel.is_some_and(|r| r < settings.objective_tolerance)
        {
            break;
        }
    }
    let res = last.ok_or("empty mesh schedule")?;
    let total = split.total_s.max(1e-300);
    Ok(Run {
        wall_s: start.elapsed().as_secs_f64(),
        iterations,
        status: format!("{:?}", res.status),
        objective: res.metrics.objective,
        stride_length_m: res.metrics.stride_m,
        cycle_time_s: res.metrics.cycle_s,
        speed_m_per_s: res.metrics.speed_m_per_s,
        evaluation_fraction: split.evaluation_s / total,
        linear_algebra_fraction: split.linear_algebra_s / total,
        solver: split,
        meshes,
    })
}

fn main() -> std::process::ExitCode {
    let args = Args::parse();
    let mut cfg = match args.common.resolve() {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return std::process::ExitCode::from(2);
        }
    };
    cfg.solver.print_level = 0;
    let mut runs = Vec::new();
    for _ in 0..args.repeat.max(1) {
        match run_once(&cfg) {
            Ok(r) => runs.push(r),
            Err(e) => {
                eprintln!("error: {e}");
                return std::process::ExitCode::from(1);
            }
        }
    }
    let best = runs.iter().map(|r| r.wall_s).fold(f64::INFINITY, f64::min);
    let out = serde_json::json!({
        "benchmark": "crutch-model default solve (gaitopt, Rust)",
        "style": cfg.gait.style.name(),
        "formulation": cfg.gait.formulation.name(),
        "transcription": cfg.mesh.transcription.name(),
        "schedule": cfg.mesh.schedule(),
        "threads": rayon::current_num_threads(),
        "best_wall_s": best,
        "runs": runs,
    });
    let text = serde_json::to_string_pretty(&out).expect("serializable");
    println!("{text}");
    if let Some(p) = &args.json
        && let Err(e) = std::fs::write(p, &text)
    {
        eprintln!("error: cannot write {}: {e}", p.display());
        return std::process::ExitCode::from(4);
    }
    let ok = runs
        .iter()
        .all(|r| r.status == "Success" || r.status == "Acceptable");
    std::process::ExitCode::from(if ok { 0 } else { 1 })
}
