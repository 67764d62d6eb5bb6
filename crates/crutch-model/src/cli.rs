//! The `crutch-model` command line (clap).
//!
//! ```text
//! crutch-model [--config FILE.toml] [--nodes N]
//!              [--transcription trapezoidal|hermite-simpson]
//!              [--style two-phase|four-phase] [--formulation partitioned|full]
//!              [--out DIR] [--print-default-config]
//! crutch-model sweep --param NAME=START:STOP:COUNT [--param …] [same options]
//! ```
//!
//! Options given on the command line override the config file; the config
//! file overrides the defaults ([`RunConfig::default`]).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use crate::config::{ConfigError, FormulationKind, RunConfig, StyleKind, TranscriptionKind};
use crate::gait::{GaitError, GaitResult, solve_default};
use crate::model::CrutchModel;
use crate::output::{cycle_samples, write_all};
use crate::summary::Summary;
use crate::sweep::{ParamRange, PointOutcome, PointSolver};

/// Predictive simulation of swing-through crutch gait by optimal control.
///
/// Solves the periodic gait cycle of a KAFO user on two forearm crutches
/// (stance on the feet, crutch strike, swing on the crutches, foot strike),
/// prints the solver's iteration log and a summary beside the published
/// values, and writes summary.json, solution.json, trajectories.csv,
/// stick_figures.svg and trajectories.svg to the output directory.
#[derive(Debug, Parser)]
#[command(name = "crutch-model", version, about, long_about = None)]
pub struct Cli {
    /// Options shared with the subcommands.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Print the complete default configuration as annotated TOML and exit.
    #[arg(long)]
    pub print_default_config: bool,
    /// Print the effective configuration (file + command-line overrides,
    /// validated) as annotated TOML and exit without solving.
    #[arg(long, conflicts_with = "print_default_config")]
    pub print_config: bool,
    /// Subcommand (default: one solve).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Options of every run.
#[derive(Debug, Clone, Default, Args)]
pub struct CommonArgs {
    /// Run configuration (TOML; see --print-default-config).
    #[arg(long, value_name = "FILE.toml", global = true)]
    pub config: Option<PathBuf>,
    /// Mesh intervals per phase of the final mesh (default: mesh continuation
    /// until J changes by less than 0.1 %).
    #[arg(long, value_name = "N", global = true)]
    pub nodes: Option<usize>,
    /// Collocation scheme [default: hermite-simpson].
    #[arg(long, value_enum, global = true)]
    pub transcription: Option<TranscriptionKind>,
    /// Gait style [default: two-phase].
    #[arg(long, value_enum, global = true)]
    pub style: Option<StyleKind>,
    /// Dynamics formulation [default: partitioned].
    #[arg(long, value_enum, global = true)]
    pub formulation: Option<FormulationKind>,
    /// Output directory [default: results].
    #[arg(long, value_name = "DIR", global = true)]
    pub out: Option<PathBuf>,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Design study: solve over a grid of config values, warm-started along
    /// the first parameter, chains in parallel; writes sweep.csv and sweep.svg.
    Sweep(SweepArgs),
}

/// Options of `crutch-model sweep`.
#[derive(Debug, Clone, Args)]
#[command(subcommand_negates_reqs = true)]
pub struct SweepArgs {
    /// A numeric config key and its range, e.g. model.crutch_shortening_m=0.02:0.06:5
    /// (dotted path into the TOML tree; a number indexes an array, e.g.
    /// gait.bounds.l2_m.0 is the lower bound on L2). Repeat for a grid.
    #[arg(long = "param", value_name = "NAME=START:STOP:COUNT", required = true)]
    pub params: Vec<ParamRange>,
    /// Print each point's solver iteration log (interleaved across chains).
    #[arg(long)]
    pub verbose: bool,
    /// Start afresh: discard the progress file (sweep.jsonl) in the output
    /// directory, of an interrupted run of this sweep or of another sweep,
    /// instead of resuming from it.
    #[arg(long)]
    pub restart: bool,
    /// Solve one slice of the grid: the chains K, K+N, K+2N, … (K from 1),
    /// e.g. one task of a batch array job; `sweep merge` joins the shards'
    /// output directories.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<crate::sweep::Shard>,
    /// `merge`: join the outputs of the shards of one sweep.
    #[command(subcommand)]
    pub action: Option<SweepAction>,
}

/// Subcommands of `crutch-model sweep`.
#[derive(Debug, Clone, Subcommand)]
pub enum SweepAction {
    /// Join the shards of one sweep (their --out directories, each with its
    /// sweep.jsonl) into sweep.csv, sweep.svg and sweep.json in --out.
    Merge(MergeArgs),
}

/// Options of `crutch-model sweep merge`.
#[derive(Debug, Clone, Args)]
pub struct MergeArgs {
    /// The shards' output directories.
    #[arg(required = true, value_name = "SHARD_DIR")]
    pub dirs: Vec<PathBuf>,
}

impl CommonArgs {
    /// The run configuration: the file (or the defaults) with the command
    /// line overrides applied, validated.
    pub fn resolve(&self) -> Result<RunConfig, ConfigError> {
        let mut c = match &self.config {
            Some(p) => RunConfig::from_file(p)?,
            None => RunConfig::default(),
        };
        if let Some(n) = self.nodes {
            if !(2..=crate::config::MAX_INTERVALS).contains(&n) {
                return Err(ConfigError::Invalid {
                    field: "--nodes".into(),
                    value: n.to_string(),
                    expected: format!(
                        "2 to {} mesh intervals per phase",
                        crate::config::MAX_INTERVALS
                    ),
                });
            }
            c.mesh.fixed_intervals = Some(n);
            if n < c.mesh.initial_intervals {
                c.mesh.initial_intervals = n;
            }
        }
        if let Some(t) = self.transcription {
            c.mesh.transcription = t;
        }
        if let Some(s) = self.style {
            c.gait.style = s;
        }
        if let Some(f) = self.formulation {
            c.gait.formulation = f;
        }
        if let Some(o) = &self.out {
            if o.as_os_str().is_empty() {
                return Err(ConfigError::Invalid {
                    field: "--out".into(),
                    value: "\"\"".into(),
                    expected: "a directory name (\".\" for the working directory)".into(),
                });
            }
            c.output.dir = o.clone();
        }
        c.validate()?;
        c.check_input_files()?;
        Ok(c)
    }
}

/// Checks, before any solve, that the output directory can be created and
/// written (a probe file is created and removed), so a bad `--out` or
/// `output.dir` does not cost a whole solve or sweep.
pub fn check_output_dir(dir: &Path) -> Result<(), ConfigError> {
    let bad = |e: std::io::Error| ConfigError::Invalid {
        field: "--out / output.dir".into(),
        value: format!("\"{}\"", dir.display()),
        expected: format!("a directory that can be created and written ({e})"),
    };
    std::fs::create_dir_all(dir).map_err(bad)?;
    let probe = dir.join(format!(".crutch-model-write-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(bad)?;
    std::fs::remove_file(&probe).map_err(bad)
}

/// Exit status: solved and every post-check passed.
pub const EXIT_OK: u8 = 0;
/// Exit status: the solver failed (or could not run); the status is printed.
pub const EXIT_SOLVE_FAILED: u8 = 1;
/// Exit status: bad command line or configuration.
pub const EXIT_BAD_CONFIG: u8 = 2;
/// Exit status: solved, but a post-check of spec §5.8 failed.
pub const EXIT_CHECKS_FAILED: u8 = 3;
/// Exit status: an output file could not be written.
pub const EXIT_OUTPUT_FAILED: u8 = 4;

/// The summary of a gait result (see [`Summary`]).
pub fn summary_from(res: &GaitResult, cfg: &RunConfig) -> Summary {
    let m = &res.metrics;
    Summary {
        status: format!("{:?}", res.status),
        success: res.success(),
        checks_passed: res.checks.all_passed,
        objective: m.objective,
        stride_length_m: m.stride_m,
        cycle_time_s: m.cycle_s,
        speed_m_per_s: m.speed_m_per_s,
        step_lengths_m: m.step_lengths_m,
        phase_names: m.phase_names.clone(),
        phase_durations_s: m.phase_durations_s.clone(),
        peak_shoulder_moment_nm: m.peak_shoulder_moment_nm,
        impact_energy_loss_j: m.impact_energy_loss_j.clone(),
        shoulder_work_j: m.shoulder_work_j,
        work_energy_residual: res.checks.work_energy_residual,
        iterations: res.iterations,
        solve_seconds: res.solve_seconds,
        nodes: res.intervals,
        transcription: cfg.mesh.transcription.name().into(),
        style: cfg.gait.style.name().into(),
        formulation: cfg.gait.formulation.name().into(),
        prescribed_speed_m_per_s: cfg.gait.prescribed_speed_m_per_s,
        prescribed_stride_m: cfg.gait.prescribed_stride_m,
        active_bounds: m.active_bounds.clone(),
        double_support_s: m.double_support_s.clone(),
        potential_impulse_n_s: m.potential_impulse_n_s.clone(),
        mesh_history: res.mesh_history.clone(),
        checks: serde_json::to_value(&res.checks).unwrap_or(serde_json::Value::Null),
    }
}

/// The summary of a run that could not solve at all (`status` names why);
/// every number is NaN (`null` in JSON).
pub fn failed_summary(status: &str, message: &str, cfg: &RunConfig) -> Summary {
    Summary {
        status: status.into(),
        success: false,
        checks_passed: false,
        objective: f64::NAN,
        stride_length_m: f64::NAN,
        cycle_time_s: f64::NAN,
        speed_m_per_s: f64::NAN,
        step_lengths_m: [f64::NAN; 2],
        phase_names: vec![],
        phase_durations_s: vec![],
        peak_shoulder_moment_nm: f64::NAN,
        impact_energy_loss_j: vec![],
        shoulder_work_j: f64::NAN,
        work_energy_residual: f64::NAN,
        iterations: 0,
        solve_seconds: 0.0,
        nodes: 0,
        transcription: cfg.mesh.transcription.name().into(),
        style: cfg.gait.style.name().into(),
        formulation: cfg.gait.formulation.name().into(),
        prescribed_speed_m_per_s: cfg.gait.prescribed_speed_m_per_s,
        prescribed_stride_m: cfg.gait.prescribed_stride_m,
        active_bounds: vec![],
        double_support_s: vec![],
        potential_impulse_n_s: vec![],
        mesh_history: vec![],
        checks: serde_json::json!({ "error": message }),
    }
}

/// The mesh-continuation table printed after the iteration logs.
pub fn mesh_table(s: &Summary) -> String {
    let mut t = String::from(
        "mesh continuation:\n  intervals/phase  status           J              rel. change  iterations  time [s]\n",
    );
    for m in &s.mesh_history {
        t.push_str(&format!(
            "  {:>15}  {:<15}  {:>13.6}  {:>11}  {:>10}  {:>8.2}\n",
            m.intervals,
            m.status,
            m.objective,
            m.relative_change
                .map(|r| format!("{r:.2e}"))
                .unwrap_or_else(|| "-".into()),
            m.iterations,
            m.seconds
        ));
    }
    t
}

/// Solves one configuration and writes its outputs to `cfg.output.dir`.
/// Returns the exit status ([`EXIT_OK`], …) and the summary.
pub fn run_single(cfg: &RunConfig) -> (u8, Summary) {
    println!(
        "crutch-model: style {}, formulation {}, transcription {}, meshes {:?} intervals/phase{}",
        cfg.gait.style.name(),
        cfg.gait.formulation.name(),
        cfg.mesh.transcription.name(),
        cfg.mesh.schedule(),
        if cfg.mesh.fixed_intervals.is_some() {
            ""
        } else {
            " (stop when J changes < objective_tolerance)"
        }
    );
    let dir = cfg.output.dir.clone();
    let model = match CrutchModel::new(&cfg.model) {
        Ok(m) => m,
        Err(e) => {
            let s = failed_summary("InvalidConfig", &e.to_string(), cfg);
            eprintln!("error: {e}");
            return (EXIT_BAD_CONFIG, s);
        }
    };
    let res = match solve_default(&cfg.model, cfg, None) {
        Ok(r) => r,
        Err(e @ (GaitError::Param(_) | GaitError::Settings { .. })) => {
            // found while building the problem, before any solve: a
            // configuration error; the previous outputs stay untouched
            eprintln!("error: invalid configuration: {e}");
            return (
                EXIT_BAD_CONFIG,
                failed_summary("InvalidConfig", &e.to_string(), cfg),
            );
        }
        Err(e) => {
            let status = if matches!(e, GaitError::Style(_)) {
                "StyleError"
            } else {
                "OcpError"
            };
            eprintln!("error: the problem could not be solved: {e}");
            let s = failed_summary(status, &e.to_string(), cfg);
            if let Err(w) = write_all(&dir, &s, None, None, &model, cfg.output.stick_frames) {
                eprintln!("error: {w}");
            }
            return (EXIT_SOLVE_FAILED, s);
        }
    };
    let summary = summary_from(&res, cfg);
    println!();
    print!("{}", mesh_table(&summary));
    println!();
    print!("{}", summary.comparison_table());
    if !summary.active_bounds.is_empty() {
        println!("active bounds: {}", summary.active_bounds.join(", "));
    }
    let samples = cycle_samples(
        &res.gait,
        &res.solution,
        cfg.output.resample_points_per_phase,
    );
    let solution = serde_json::to_value(&res.solution).ok();
    let written = write_all(
        &dir,
        &summary,
        solution.as_ref(),
        Some(&samples),
        &model,
        cfg.output.stick_frames,
    );
    let code = match (&written, summary.success, summary.checks_passed) {
        (Err(_), _, _) => EXIT_OUTPUT_FAILED,
        (_, false, _) => EXIT_SOLVE_FAILED,
        (_, true, false) => EXIT_CHECKS_FAILED,
        _ => EXIT_OK,
    };
    match written {
        Ok(files) => {
            println!("\nwrote {} files to {}:", files.len(), dir.display());
            for f in files {
                println!("  {}", f.display());
            }
        }
        Err(e) => eprintln!("error: {e}"),
    }
    if !summary.success {
        eprintln!(
            "error: the solver did not converge: status {}",
            summary.status
        );
    } else if !summary.checks_passed {
        eprintln!("warning: a post-check of spec §5.8 failed; see \"checks\" in summary.json");
    }
    (code, summary)
}

/// The sweep's point solver: [`solve_default`] warm-started from the
/// neighbour's solution.
pub struct GaitPointSolver;

impl PointSolver for GaitPointSolver {
    type Warm = ocp_core::Solution;
    fn solve_point(
        &self,
        cfg: &RunConfig,
        warm: Option<&ocp_core::Solution>,
    ) -> PointOutcome<ocp_core::Solution> {
        let outcome = |r: Result<GaitResult, GaitError>| match r {
            Ok(res) => {
                let summary = summary_from(&res, cfg);
                PointOutcome {
                    status: summary.status.clone(),
                    warm: Some(res.solution),
                    summary: Some(summary),
                    error: None,
                    note: None,
                }
            }
            Err(e) => PointOutcome {
                status: "Error".into(),
                summary: None,
                warm: None,
                error: Some(e.to_string()),
                note: None,
            },
        };
        let first = outcome(solve_default(&cfg.model, cfg, warm));
        let ok =
            |o: &PointOutcome<ocp_core::Solution>| o.summary.as_ref().is_some_and(|s| s.success);
        if warm.is_none() || ok(&first) {
            return first;
        }
        // The warm start failed: retry from the default guess.
        let mut cold = outcome(solve_default(&cfg.model, cfg, None));
        if ok(&cold) {
            cold.note = Some(format!(
                "warm start failed with status {}; solved from the default guess",
                first.status
            ));
            cold
        } else {
            let mut f = first;
            f.note = Some(format!(
                "the retry from the default guess also failed: {}",
                cold.status
            ));
            f
        }
    }
}

/// Runs a sweep and writes `sweep.csv`, `sweep.svg` and `sweep.json` to
/// `cfg.output.dir`. Returns the exit status: [`EXIT_OK`] if at least one
/// point converged, [`EXIT_SOLVE_FAILED`] if none did, [`EXIT_BAD_CONFIG`]
/// for a bad parameter or grid (before any solve), [`EXIT_OUTPUT_FAILED`]
/// if a file could not be written.
pub fn run_sweep(cfg: &RunConfig, args: &SweepArgs) -> u8 {
    let grid = match crate::sweep::check_grid(&args.params) {
        Ok(n) => n,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_CONFIG;
        }
    };
    let shard = args.shard.unwrap_or(crate::sweep::Shard::ALL);
    let total = shard.points(&args.params);
    let mut base = cfg.clone();
    if !args.verbose {
        base.solver.print_level = 0;
    }
    // each finished point goes to sweep.jsonl as it completes; a rerun of
    // the same sweep into the same directory skips the points recorded there
    let progress_path = cfg.output.dir.join(crate::sweep::ProgressFile::NAME);
    if args.restart
        && let Err(e) = std::fs::remove_file(&progress_path)
        && e.kind() != std::io::ErrorKind::NotFound
    {
        eprintln!("error: cannot remove {}: {e}", progress_path.display());
        return EXIT_OUTPUT_FAILED;
    }
    let mut identity = cfg.clone();
    identity.output.dir = PathBuf::new();
    identity.solver.print_level = 0;
    let header = crate::sweep::ProgressHeader {
        params: args.params.clone(),
        base: toml::to_string(&identity).unwrap_or_default(),
        shard: args.shard.filter(|s| *s != crate::sweep::Shard::ALL),
    };
    let (progress_file, finished) = match crate::sweep::ProgressFile::open(&cfg.output.dir, &header)
    {
        Ok(p) => p,
        Err(e @ crate::sweep::ProgressError::OtherSweep { .. }) => {
            eprintln!("error: {e}");
            return EXIT_BAD_CONFIG;
        }
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_OUTPUT_FAILED;
        }
    };
    if !finished.is_empty() {
        println!(
            "resuming: {} of {} points already finished in {}",
            finished.len(),
            total,
            progress_path.display()
        );
    }
    let append_failed = std::sync::atomic::AtomicBool::new(false);
    // on a terminal the progress bar shows the progress; otherwise (a batch
    // job's log) one plain line per finished point
    let plain = !std::io::IsTerminal::is_terminal(&std::io::stderr());
    let done = std::sync::atomic::AtomicUsize::new(finished.len());
    let on_row = |row: &crate::sweep::SweepRow| {
        if let Err(e) = progress_file.append(row)
            && !append_failed.swap(true, std::sync::atomic::Ordering::Relaxed)
        {
            eprintln!("error: {e}");
        }
        if plain {
            let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            let point = args
                .params
                .iter()
                .zip(&row.values)
                .map(|(p, v)| format!("{}={v}", p.path))
                .collect::<Vec<_>>()
                .join(" ");
            eprintln!("point {k}/{total} done: {point}: {}", row.status);
        }
    };
    let of_shard = if shard == crate::sweep::Shard::ALL {
        String::new()
    } else {
        format!(" (shard {shard} of a {grid}-point grid)")
    };
    println!(
        "crutch-model sweep: {} points{of_shard} over {}",
        total,
        args.params
            .iter()
            .map(|p| format!("{} = {}..{} ({})", p.path, p.start, p.stop, p.count))
            .collect::<Vec<_>>()
            .join(" × ")
    );
    let pb = crate::sweep::progress_bar(total as u64 + 1);
    let rows = match crate::sweep::run_resuming(
        &base,
        &args.params,
        &GaitPointSolver,
        Some(&pb),
        &finished,
        &on_row,
        shard,
    ) {
        Ok(r) => r,
        Err(e) => {
            pb.abandon();
            eprintln!("error: {e}");
            return EXIT_BAD_CONFIG;
        }
    };
    pb.finish_and_clear();
    let code = write_sweep_outputs(&cfg.output.dir, &args.params, &rows);
    if append_failed.load(std::sync::atomic::Ordering::Relaxed) && code == EXIT_OK {
        return EXIT_OUTPUT_FAILED;
    }
    code
}

/// Joins the shards of a sweep (`crutch-model sweep merge DIR…`) and
/// writes sweep.csv, sweep.svg and sweep.json to `cfg.output.dir`, as the
/// unsharded sweep would have. Exit status as [`run_sweep`]; shards that do
/// not make up one complete sweep are [`EXIT_BAD_CONFIG`].
pub fn run_merge(cfg: &RunConfig, args: &MergeArgs) -> u8 {
    match crate::sweep::merge(&args.dirs) {
        Ok((params, rows)) => {
            println!(
                "crutch-model sweep merge: {} points from {} shard directories",
                rows.len(),
                args.dirs.len()
            );
            write_sweep_outputs(&cfg.output.dir, &params, &rows)
        }
        Err(e) => {
            eprintln!("error: {e}");
            EXIT_BAD_CONFIG
        }
    }
}

/// Prints the points' table and writes sweep.csv, sweep.svg and sweep.json
/// to `dir`; the exit status of a sweep with these rows.
fn write_sweep_outputs(dir: &Path, params: &[ParamRange], rows: &[crate::sweep::SweepRow]) -> u8 {
    let mut code = EXIT_OK;
    let mut report = |what: &Path, r: Result<(), String>| match r {
        Ok(()) => println!("  wrote {}", what.display()),
        Err(e) => {
            eprintln!("error: cannot write {}: {e}", what.display());
            code = EXIT_OUTPUT_FAILED;
        }
    };
    if let Err(e) = std::fs::create_dir_all(dir) {
        eprintln!("error: cannot create {}: {e}", dir.display());
        return EXIT_OUTPUT_FAILED;
    }
    println!(
        "\n{:<40}  {:<15}  {:>12}  {:>8}  {:>8}  {:>8}",
        "point", "status", "J", "stride", "cycle", "speed"
    );
    for r in rows {
        let point = params
            .iter()
            .zip(&r.values)
            .map(|(p, v)| format!("{}={v:.4}", p.path))
            .collect::<Vec<_>>()
            .join(" ");
        let f = |v: Option<f64>| {
            v.filter(|v| v.is_finite())
                .map(|v| format!("{v:.3}"))
                .unwrap_or_else(|| "-".into())
        };
        let s = r.summary.as_ref();
        println!(
            "{:<40}  {:<15}  {:>12}  {:>8}  {:>8}  {:>8}",
            point,
            r.status,
            f(s.map(|s| s.objective)),
            f(s.map(|s| s.stride_length_m)),
            f(s.map(|s| s.cycle_time_s)),
            f(s.map(|s| s.speed_m_per_s))
        );
    }
    let csv = dir.join("sweep.csv");
    report(
        &csv,
        crate::sweep::write_csv(rows, params, &csv).map_err(|e| e.to_string()),
    );
    let svg = dir.join("sweep.svg");
    report(
        &svg,
        crate::sweep::plot(rows, params, &svg).map_err(|e| e.to_string()),
    );
    let json = dir.join("sweep.json");
    report(
        &json,
        crate::output::write_json(
            &serde_json::json!({ "params": params, "points": rows }),
            &json,
        )
        .map_err(|e| e.to_string()),
    );
    let failed = rows.iter().filter(|r| !r.success).count();
    println!("{} of {} points converged", rows.len() - failed, rows.len());
    if code == EXIT_OK && failed == rows.len() {
        eprintln!("error: no point of the sweep converged");
        code = EXIT_SOLVE_FAILED;
    }
    code
}

/// Runs the parsed command line; the return value is the process exit status.
pub fn execute(cli: Cli) -> ExitCode {
    if cli.print_default_config {
        print!("{}", RunConfig::default().to_annotated_toml());
        return ExitCode::from(EXIT_OK);
    }
    let cfg = match cli.common.resolve() {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_BAD_CONFIG);
        }
    };
    if cli.print_config {
        print!("{}", cfg.to_annotated_toml());
        return ExitCode::from(EXIT_OK);
    }
    if let Err(e) = check_output_dir(&cfg.output.dir) {
        eprintln!("error: {e}");
        return ExitCode::from(EXIT_BAD_CONFIG);
    }
    let code = match &cli.command {
        None => run_single(&cfg).0,
        Some(Command::Sweep(args)) => match &args.action {
            Some(SweepAction::Merge(m)) => run_merge(&cfg, m),
            None => run_sweep(&cfg, args),
        },
    };
    ExitCode::from(code)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn clap_definition_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn overrides_apply() {
        let cli = Cli::parse_from([
            "crutch-model",
            "--nodes",
            "8",
            "--transcription",
            "trapezoidal",
            "--style",
            "four-phase",
            "--formulation",
            "full",
            "--out",
            "/tmp/x",
        ]);
        let c = cli.common.resolve().unwrap();
        assert_eq!(c.mesh.fixed_intervals, Some(8));
        assert_eq!(c.mesh.schedule(), vec![8]);
        assert_eq!(c.mesh.transcription, TranscriptionKind::Trapezoidal);
        assert_eq!(c.gait.style, StyleKind::FourPhase);
        assert_eq!(c.gait.formulation, FormulationKind::Full);
        assert_eq!(c.output.dir, PathBuf::from("/tmp/x"));
        assert!(cli.command.is_none());
    }

    #[test]
    fn sweep_subcommand_parses_params_and_global_options() {
        let cli = Cli::parse_from([
            "crutch-model",
            "sweep",
            "--param",
            "model.body_mass_kg=60:80:3",
            "--param",
            "gait.bounds.l2_m.0=0.2:0.4:2",
            "--nodes",
            "10",
        ]);
        let Some(Command::Sweep(s)) = cli.command else {
            panic!("no sweep")
        };
        assert_eq!(s.params.len(), 2);
        assert_eq!(s.params[1].values(), vec![0.2, 0.4]);
        assert_eq!(cli.common.nodes, Some(10));
        assert!(Cli::try_parse_from(["crutch-model", "sweep"]).is_err());
        assert!(Cli::try_parse_from(["crutch-model", "sweep", "--param", "a=1:2"]).is_err());
        assert!(Cli::try_parse_from(["crutch-model", "--style", "hop"]).is_err());
    }
}
