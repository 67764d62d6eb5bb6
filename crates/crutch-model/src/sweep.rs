//! Design studies: `crutch-model sweep --param NAME=START:STOP:COUNT [--param …]`.
//!
//! Any numeric key of the run configuration can be swept, by its dotted
//! path in the TOML tree (`model.crutch_shortening_m`, `model.body_mass_kg`,
//! `gait.bounds.l2_m.0` for the lower L₂ bound, `gait.prescribed_speed_m_per_s`, …).
//! With several parameters the sweep covers their grid: the **first**
//! parameter varies along a *chain*. The base configuration is solved first
//! from the default initial guess. A chain starts at its *pivot*, the value
//! nearest the base configuration's, warm-started from the base solution;
//! the values above and below the pivot are then solved outward, in
//! two parallel branches, each point warm-started from its neighbour's
//! solution (the nearest one towards the pivot that converged). The chains
//! (one per combination of the other parameters) are independent and run in
//! parallel with rayon. A point that fails — invalid
//! configuration at that value, or a solver failure — is recorded with its
//! status and the sweep goes on.
//!
//! Outputs: [`write_csv`] (`sweep.csv`) and [`plot`] (`sweep.svg`:
//! objective, stride and speed against the first parameter, one curve per chain).

use std::path::Path;
use std::str::FromStr;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::config::{ConfigError, RunConfig};
use crate::plots::{Panel, PanelFigure, PlotError, Series, VerticalMarker, plot_panels};
use crate::summary::Summary;

/// One swept parameter: `NAME=START:STOP:COUNT` (COUNT evenly spaced values
/// from START to STOP inclusive; COUNT = 1 gives START only).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParamRange {
    /// Dotted path of a numeric config key.
    pub path: String,
    /// First value.
    pub start: f64,
    /// Last value.
    pub stop: f64,
    /// Number of values (>= 1).
    pub count: usize,
}

/// Errors of parsing a `--param` argument.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error(
    "invalid --param `{arg}`: {reason} (expected NAME=START:STOP:COUNT, e.g. model.body_mass_kg=60:90:4)"
)]
pub struct ParamRangeError {
    /// The argument as given.
    pub arg: String,
    /// What is wrong.
    pub reason: String,
}

impl FromStr for ParamRange {
    type Err = ParamRangeError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let err = |reason: &str| ParamRangeError {
            arg: s.to_string(),
            reason: reason.to_string(),
        };
        let (name, range) = s.split_once('=').ok_or_else(|| err("missing `=`"))?;
        let name = name.trim();
        if name.is_empty() {
            return Err(err("empty parameter name"));
        }
        let parts: Vec<&str> = range.split(':').collect();
        if parts.len() != 3 {
            return Err(err("the range must have three fields START:STOP:COUNT"));
        }
        let num = |t: &str, what: &str| -> Result<f64, ParamRangeError> {
            let v: f64 = t
                .trim()
                .parse()
                .map_err(|_| err(&format!("{what} `{t}` is not a number")))?;
            if !v.is_finite() {
                return Err(err(&format!("{what} must be finite")));
            }
            Ok(v)
        };
        let start = num(parts[0], "START")?;
        let stop = num(parts[1], "STOP")?;
        let count_text = parts[2].trim();
        let count: usize = match count_text.parse() {
            Ok(c) => c,
            // an integer too large for usize, or written as 1e11
            Err(_)
                if count_text
                    .parse::<f64>()
                    .is_ok_and(|c| c > MAX_SWEEP_POINTS as f64) =>
            {
                return Err(err(&format!(
                    "COUNT {count_text} is more than the {MAX_SWEEP_POINTS} points a sweep may have"
                )));
            }
            Err(_) => {
                return Err(err(&format!(
                    "COUNT `{count_text}` is not a positive integer"
                )));
            }
        };
        if count == 0 {
            return Err(err("COUNT must be at least 1"));
        }
        if count > MAX_SWEEP_POINTS {
            return Err(err(&format!(
                "COUNT {count} is more than the {MAX_SWEEP_POINTS} points a sweep may have"
            )));
        }
        Ok(ParamRange {
            path: name.to_string(),
            start,
            stop,
            count,
        })
    }
}

impl ParamRange {
    /// The values of the range.
    pub fn values(&self) -> Vec<f64> {
        if self.count == 1 {
            return vec![self.start];
        }
        let n = (self.count - 1) as f64;
        (0..self.count)
            .map(|i| self.start + (self.stop - self.start) * i as f64 / n)
            .collect()
    }
}

/// Largest number of points of a sweep (the product of the COUNTs): at a
/// few seconds per solve, 10 000 points are already a day on two cores.
pub const MAX_SWEEP_POINTS: usize = 10_000;

/// Checks a sweep's parameters before anything is solved or allocated:
/// each key once, and at most [`MAX_SWEEP_POINTS`] points in the grid.
/// Returns the number of points.
pub fn check_grid(params: &[ParamRange]) -> Result<usize, ConfigError> {
    if params.is_empty() {
        return Err(ConfigError::BadPath {
            path: String::new(),
            reason: "no --param given".into(),
        });
    }
    for (i, p) in params.iter().enumerate() {
        if params[..i].iter().any(|q| q.path == p.path) {
            return Err(ConfigError::Invalid {
                field: format!("--param {}", p.path),
                value: format!(
                    "given {} times",
                    params.iter().filter(|q| q.path == p.path).count()
                ),
                expected: "each swept key once (one range per key)".into(),
            });
        }
    }
    let total = params
        .iter()
        .try_fold(1usize, |n, p| n.checked_mul(p.count))
        .filter(|&n| n <= MAX_SWEEP_POINTS);
    total.ok_or_else(|| ConfigError::Invalid {
        field: "--param".into(),
        value: params
            .iter()
            .map(|p| p.count.to_string())
            .collect::<Vec<_>>()
            .join(" × "),
        expected: format!("a grid of at most {MAX_SWEEP_POINTS} points"),
    })
}

/// What solving one point returns to the sweep.
#[derive(Clone, Debug)]
pub struct PointOutcome<W> {
    /// Solver status name (e.g. "Success", "MaxIterations").
    pub status: String,
    /// The summary, if the solve produced a solution (also for failed solves
    /// that have a last iterate).
    pub summary: Option<Summary>,
    /// Warm start for the next point of the chain; used only if the point
    /// converged.
    pub warm: Option<W>,
    /// Error message if the point could not be solved at all.
    pub error: Option<String>,
    /// A remark on how the point was solved (e.g. a retry from the default
    /// guess after a failed warm start).
    pub note: Option<String>,
}

/// The solve of one sweep point, warm-started from its neighbour.
pub trait PointSolver: Sync {
    /// The warm-start data passed along a chain (e.g. the previous solution).
    type Warm: Send + Sync;
    /// Solves the problem of `config`, starting from `warm` if given.
    fn solve_point(
        &self,
        config: &RunConfig,
        warm: Option<&Self::Warm>,
    ) -> PointOutcome<Self::Warm>;
}

/// One row of `sweep.csv`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepRow {
    /// Values of the swept parameters, in `--param` order.
    pub values: Vec<f64>,
    /// Index of the chain this point belongs to.
    pub chain: usize,
    /// Status ("Success", a solver failure, or "InvalidConfig").
    pub status: String,
    /// True if the solver converged.
    pub success: bool,
    /// Whether this point was warm-started from a neighbour.
    pub warm_started: bool,
    /// The solve's summary, if any.
    pub summary: Option<Summary>,
    /// Error message for points that could not be solved.
    pub error: Option<String>,
    /// How the point was solved, if notable (see [`PointOutcome::note`]).
    pub note: Option<String>,
}

/// Runs the sweep of `params` around `base`. Returns an error only if a
/// parameter path is not a numeric key of the configuration (checked before
/// any solve); failures at individual points are recorded in the rows.
/// `progress` is incremented once per point and once for the base solve
/// (its length should be the number of points + 1).
pub fn run<S: PointSolver>(
    base: &RunConfig,
    params: &[ParamRange],
    solver: &S,
    progress: Option<&ProgressBar>,
) -> Result<Vec<SweepRow>, ConfigError> {
    run_resuming(
        base,
        params,
        solver,
        progress,
        &Finished::new(),
        &|_| {},
        Shard::ALL,
    )
}

/// One slice of a sweep's grid, `--shard K/N`: the chains `K − 1`,
/// `K − 1 + N`, `K − 1 + 2N`, … (chains, not points, so that every point
/// is warm-started exactly as in the whole sweep and the shards' results
/// equal the unsharded sweep's). The shards of one grid run as separate
/// processes, e.g. the tasks of a batch array job, and `sweep merge` joins
/// them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// K, from 1.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl Shard {
    /// The whole grid.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Whether chain `chain` (from 0) belongs to this shard.
    pub fn has_chain(&self, chain: usize) -> bool {
        chain % self.count == self.index - 1
    }

    /// The number of points of `params`' grid in this shard.
    pub fn points(&self, params: &[ParamRange]) -> usize {
        let per_chain = params.first().map_or(0, |p| p.count);
        let chains: usize = params.iter().skip(1).map(|p| p.count).product();
        (0..chains).filter(|&c| self.has_chain(c)).count() * per_chain
    }
}

impl FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || format!("invalid --shard `{s}`: expected K/N with 1 <= K <= N, e.g. 3/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || k > n || n > MAX_SWEEP_POINTS {
            return Err(bad());
        }
        Ok(Shard { index: k, count: n })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The points of a sweep already solved, by their parameter values (see
/// [`point_key`]).
pub type Finished = std::collections::HashMap<Vec<u64>, SweepRow>;

/// The key of a point in [`Finished`]: the bit patterns of its values.
pub fn point_key(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// [`run`] on the chains of `shard`, skipping the points in `finished`
/// (their rows are returned as they are) and calling `on_row` with each
/// newly solved point as soon as it is done (from the solving thread), so
/// that a caller can record progress incrementally. A chain whose pivot is
/// finished starts its other points from the base solution; the base is not
/// solved if every point is finished.
pub fn run_resuming<S: PointSolver>(
    base: &RunConfig,
    params: &[ParamRange],
    solver: &S,
    progress: Option<&ProgressBar>,
    finished: &Finished,
    on_row: &(dyn Fn(&SweepRow) + Sync),
    shard: Shard,
) -> Result<Vec<SweepRow>, ConfigError> {
    check_grid(params)?;
    for p in params {
        if base.value_at(&p.path).is_none() {
            // optional keys are absent from the tree: try setting them
            base.with_value(&p.path, p.start).map_err(|e| match e {
                ConfigError::Invalid { .. } => ConfigError::BadPath {
                    path: p.path.clone(),
                    reason: e.to_string(),
                },
                other => other,
            })?;
        }
    }
    let first = params[0].values();
    // Combinations of the other parameters: one chain each.
    let mut combos: Vec<Vec<f64>> = vec![vec![]];
    for p in &params[1..] {
        combos = combos
            .into_iter()
            .flat_map(|c| {
                p.values().into_iter().map(move |v| {
                    let mut c = c.clone();
                    c.push(v);
                    c
                })
            })
            .collect();
    }
    // The pivot of every chain: the value nearest the base configuration's
    // (solved first, warm-started from the base solution); the points above
    // and below it are then solved outward in two parallel branches, each
    // warm-started from its neighbour towards the pivot.
    let base_value = base.value_at(&params[0].path);
    let pivot = match base_value {
        Some(b) => (0..first.len())
            .min_by(|&i, &j| (first[i] - b).abs().total_cmp(&(first[j] - b).abs()))
            .unwrap_or(0),
        None => first.len() / 2,
    };
    // The base configuration itself, solved from the default guess, warm-starts
    // every chain's pivot, so that the whole sweep continues from the base
    // optimum (the problem is multimodal: cold starts at other parameter
    // values can land in other local optima).
    let combos: Vec<(usize, Vec<f64>)> = combos
        .into_iter()
        .enumerate()
        .filter(|(chain, _)| shard.has_chain(*chain))
        .collect();
    let grid_done = combos.iter().all(|(_, rest)| {
        first.iter().all(|&v| {
            let mut values = vec![v];
            values.extend_from_slice(rest);
            finished.contains_key(&point_key(&values))
        })
    });
    let base_warm = if grid_done {
        None
    } else {
        solve_one(base, &[], &[], usize::MAX, solver, None).1
    };
    if let Some(pb) = progress {
        pb.inc(1);
    }
    // a finished point is taken as it is; a new one is solved and reported
    let solve_or_skip = |values: &[f64], chain: usize, warm: Option<&S::Warm>| {
        if let Some(row) = finished.get(&point_key(values)) {
            return (row.clone(), None);
        }
        let (row, w) = solve_one(base, params, values, chain, solver, warm);
        on_row(&row);
        (row, w)
    };
    let chains: Vec<Vec<SweepRow>> = combos
        .par_iter()
        .map(|&(chain, ref rest)| {
            let point = |i: usize| {
                let mut values = vec![first[i]];
                values.extend_from_slice(rest);
                values
            };
            let tick = || {
                if let Some(pb) = progress {
                    pb.inc(1);
                }
            };
            let (pivot_row, pivot_warm) = solve_or_skip(&point(pivot), chain, base_warm.as_ref());
            tick();
            let chain_warm = pivot_warm.as_ref().or(base_warm.as_ref());
            let branch = |indices: Vec<usize>| {
                let mut rows = Vec::with_capacity(indices.len());
                let mut own: Option<S::Warm> = None;
                for i in indices {
                    let warm = own.as_ref().or(chain_warm);
                    let (row, w) = solve_or_skip(&point(i), chain, warm);
                    if w.is_some() {
                        own = w;
                    }
                    tick();
                    rows.push((i, row));
                }
                rows
            };
            let (up, down) = rayon::join(
                || branch((pivot + 1..first.len()).collect()),
                || branch((0..pivot).rev().collect()),
            );
            let mut rows: Vec<(usize, SweepRow)> = up.into_iter().chain(down).collect();
            rows.push((pivot, pivot_row));
            rows.sort_by_key(|(i, _)| *i);
            rows.into_iter().map(|(_, r)| r).collect()
        })
        .collect();
    Ok(chains.into_iter().flatten().collect())
}

/// Solves one point; returns its row and, if it converged, its warm start
/// for the next point.
fn solve_one<S: PointSolver>(
    base: &RunConfig,
    params: &[ParamRange],
    values: &[f64],
    chain: usize,
    solver: &S,
    warm: Option<&S::Warm>,
) -> (SweepRow, Option<S::Warm>) {
    let mut cfg = base.clone();
    for (p, &v) in params.iter().zip(values) {
        match cfg.with_value(&p.path, v) {
            Ok(c) => cfg = c,
            Err(e) => {
                let row = SweepRow {
                    values: values.to_vec(),
                    chain,
                    status: "InvalidConfig".into(),
                    success: false,
                    warm_started: false,
                    summary: None,
                    error: Some(e.to_string()),
                    note: None,
                };
                return (row, None);
            }
        }
    }
    let warm_started = warm.is_some();
    let out = solver.solve_point(&cfg, warm);
    let success = out.summary.as_ref().is_some_and(|s| s.success) && out.error.is_none();
    let row = SweepRow {
        values: values.to_vec(),
        chain,
        status: out.status,
        success,
        warm_started,
        summary: out.summary,
        error: out.error,
        note: out.note,
    };
    (row, if success { out.warm } else { None })
}

/// The first line of a sweep's progress file (`sweep.jsonl`): what the
/// sweep is, so that a resume continues only the same sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProgressHeader {
    /// The swept parameters.
    pub params: Vec<ParamRange>,
    /// The base configuration, as TOML.
    pub base: String,
    /// The slice of the grid this file records (`--shard`); `None` for the
    /// whole grid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
}

/// The progress file of a sweep: `sweep.jsonl` in the output directory,
/// append-only, a [`ProgressHeader`] line, then one [`SweepRow`] line per
/// point as it finishes (each line written by one `write` of a complete
/// line and flushed, so an interrupted sweep loses at most the point being
/// written).
pub struct ProgressFile {
    file: std::sync::Mutex<std::fs::File>,
    path: std::path::PathBuf,
}

/// Errors of opening a sweep's progress file.
#[derive(Debug, thiserror::Error)]
pub enum ProgressError {
    /// The file exists but records another sweep.
    #[error(
        "{path} records a different sweep (other parameters or base configuration); remove it or use another --out to start this one"
    )]
    OtherSweep {
        /// The progress file.
        path: std::path::PathBuf,
    },
    /// The file cannot be read or written.
    #[error("cannot use the sweep progress file {path}: {source}")]
    Io {
        /// The progress file.
        path: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

impl ProgressFile {
    /// File name in the output directory.
    pub const NAME: &'static str = "sweep.jsonl";

    /// Opens `dir/sweep.jsonl` for `header`'s sweep: an existing file of the
    /// same sweep is continued (its finished points are returned), a new
    /// one is created with the header. A line that does not parse (the
    /// last one of an interrupted write) is ignored; its point is solved
    /// again.
    pub fn open(dir: &Path, header: &ProgressHeader) -> Result<(Self, Finished), ProgressError> {
        use std::io::Write;
        let path = dir.join(Self::NAME);
        let io = |source| ProgressError::Io {
            path: path.clone(),
            source,
        };
        let mut finished = Finished::new();
        let existing = match std::fs::read_to_string(&path) {
            Ok(t) => Some(t),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(io(e)),
        };
        let file = match existing {
            Some(text) => {
                let (h, rows) = parse_progress(&text);
                if h.as_ref() != Some(header) {
                    return Err(ProgressError::OtherSweep { path });
                }
                finished = rows;
                let mut f = std::fs::OpenOptions::new()
                    .append(true)
                    .open(&path)
                    .map_err(io)?;
                // an interrupted write may have left a partial last line
                if !text.is_empty() && !text.ends_with('\n') {
                    f.write_all(b"\n").map_err(io)?;
                }
                f
            }
            None => {
                let mut f = std::fs::File::create(&path).map_err(io)?;
                let line = serde_json::to_string(header).map_err(|e| io(e.into()))?;
                f.write_all(format!("{line}\n").as_bytes()).map_err(io)?;
                f.flush().map_err(io)?;
                f
            }
        };
        Ok((
            ProgressFile {
                file: std::sync::Mutex::new(file),
                path,
            },
            finished,
        ))
    }

    /// Appends one finished point.
    pub fn append(&self, row: &SweepRow) -> Result<(), ProgressError> {
        use std::io::Write;
        let io = |source| ProgressError::Io {
            path: self.path.clone(),
            source,
        };
        let mut line = serde_json::to_string(row).map_err(|e| io(e.into()))?;
        line.push('\n');
        let mut f = self
            .file
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        f.write_all(line.as_bytes()).map_err(io)?;
        f.flush().map_err(io)
    }
}

/// The header and the finished points of a progress file's text; lines
/// that do not parse (an interrupted last write) are left out.
fn parse_progress(text: &str) -> (Option<ProgressHeader>, Finished) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .and_then(|l| serde_json::from_str::<ProgressHeader>(l).ok());
    let rows = lines
        .filter_map(|l| serde_json::from_str::<SweepRow>(l).ok())
        .map(|row| (point_key(&row.values), row))
        .collect();
    (header, rows)
}

/// Errors of `sweep merge`.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// A shard directory has no readable progress file.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The progress file.
        path: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The files do not make up one complete sweep.
    #[error("cannot merge: {0}")]
    Inconsistent(String),
}

/// Joins the progress files (`sweep.jsonl`) of the shards of one sweep:
/// they must record the same parameters and base configuration, and
/// together every shard `1/N … N/N` and every point of the grid. Returns the
/// parameters and the rows in the order of the unsharded sweep (chain by
/// chain, each along the first parameter).
pub fn merge(dirs: &[std::path::PathBuf]) -> Result<(Vec<ParamRange>, Vec<SweepRow>), MergeError> {
    let mut header: Option<ProgressHeader> = None;
    let mut shards: Vec<Shard> = Vec::new();
    let mut rows = Finished::new();
    for dir in dirs {
        let path = dir.join(ProgressFile::NAME);
        let text = std::fs::read_to_string(&path).map_err(|source| MergeError::Io {
            path: path.clone(),
            source,
        })?;
        let (h, r) = parse_progress(&text);
        let h = h.ok_or_else(|| {
            MergeError::Inconsistent(format!("{} has no sweep header", path.display()))
        })?;
        if let Some(first) = &header
            && (first.params != h.params || first.base != h.base)
        {
            return Err(MergeError::Inconsistent(format!(
                "{} records a different sweep than {}",
                path.display(),
                dirs[0].join(ProgressFile::NAME).display()
            )));
        }
        let shard = h.shard.unwrap_or(Shard::ALL);
        if shards.contains(&shard) {
            return Err(MergeError::Inconsistent(format!(
                "shard {shard} given twice ({})",
                path.display()
            )));
        }
        shards.push(shard);
        rows.extend(r);
        header.get_or_insert(h);
    }
    let Some(header) = header else {
        return Err(MergeError::Inconsistent("no shard directory given".into()));
    };
    let n = shards[0].count;
    if let Some(s) = shards.iter().find(|s| s.count != n) {
        return Err(MergeError::Inconsistent(format!(
            "shard {s} does not belong to a split into {n}"
        )));
    }
    let missing: Vec<String> = (1..=n)
        .filter(|&k| !shards.iter().any(|s| s.index == k))
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        return Err(MergeError::Inconsistent(format!(
            "shard(s) {} missing",
            missing.join(", ")
        )));
    }
    let params = header.params;
    let total: usize = params.iter().map(|p| p.count).product();
    if rows.len() != total {
        return Err(MergeError::Inconsistent(format!(
            "{} of {total} points finished; resume the unfinished shards first",
            rows.len()
        )));
    }
    let first: Vec<u64> = params[0].values().iter().map(|v| v.to_bits()).collect();
    let mut rows: Vec<SweepRow> = rows.into_values().collect();
    rows.sort_by_key(|r| {
        let i = first.iter().position(|&b| b == r.values[0].to_bits());
        (r.chain, i)
    });
    Ok((params, rows))
}

/// A progress bar for `total` points, drawn only when stderr is a terminal.
pub fn progress_bar(total: u64) -> ProgressBar {
    let pb = ProgressBar::new(total);
    if let Ok(style) = ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} points ({eta} left)",
    ) {
        pb.set_style(style);
    }
    pb
}

fn csv_num(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        String::new()
    }
}

fn csv_text(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Phases per cycle the CSV has columns for (the four-phase style).
pub const CSV_PHASES: usize = 4;
/// Phases of the contact-implicit statement (two-phase style) with a
/// double-support column.
pub const CSV_CONTACT_IMPLICIT_PHASES: usize = 2;

/// The header of `sweep.csv` for `params`: the swept keys, then a fixed set
/// of columns whatever the results (so files of different sweeps and of
/// failed points line up), none with spaces. Phase k is the k-th phase of
/// the style's sequence, named in the `phases` column.
pub fn csv_header(params: &[ParamRange]) -> Vec<String> {
    let mut header: Vec<String> = params.iter().map(|p| csv_text(&p.path)).collect();
    header.extend(
        [
            "chain",
            "status",
            "success",
            "warm_started",
            "objective",
            "stride_length_m",
            "cycle_time_s",
            "speed_m_per_s",
            "l1_m",
            "l2_m",
            "phases",
        ]
        .map(String::from),
    );
    header.extend((1..=CSV_PHASES).map(|k| format!("t_phase{k}_s")));
    header
        .extend((1..=CSV_CONTACT_IMPLICIT_PHASES).map(|k| format!("double_support_in_phase{k}_s")));
    header.extend(
        (1..=CSV_CONTACT_IMPLICIT_PHASES).map(|k| format!("potential_impulse_in_phase{k}_n_s")),
    );
    header.extend(
        [
            "peak_shoulder_moment_nm",
            "work_energy_residual",
            "checks_passed",
            "iterations",
            "solve_seconds",
            "error",
            "note",
        ]
        .map(String::from),
    );
    header
}

/// The cells of one row of `sweep.csv`, in [`csv_header`] order (empty
/// where the point has no value).
pub fn csv_row(r: &SweepRow) -> Vec<String> {
    let mut cells: Vec<String> = r.values.iter().map(|&v| csv_num(v)).collect();
    cells.push(r.chain.to_string());
    cells.push(csv_text(&r.status));
    cells.push(r.success.to_string());
    cells.push(r.warm_started.to_string());
    let per_phase = |v: Option<&Vec<f64>>, n: usize| -> Vec<String> {
        (0..n)
            .map(|i| {
                v.and_then(|v| v.get(i))
                    .map(|&x| csv_num(x))
                    .unwrap_or_default()
            })
            .collect()
    };
    let s = r.summary.as_ref();
    let num = |f: fn(&Summary) -> f64| s.map(|s| csv_num(f(s))).unwrap_or_default();
    cells.push(num(|s| s.objective));
    cells.push(num(|s| s.stride_length_m));
    cells.push(num(|s| s.cycle_time_s));
    cells.push(num(|s| s.speed_m_per_s));
    cells.push(num(|s| s.step_lengths_m[0]));
    cells.push(num(|s| s.step_lengths_m[1]));
    cells.push(
        s.map(|s| csv_text(&s.phase_names.join(";")))
            .unwrap_or_default(),
    );
    cells.extend(per_phase(s.map(|s| &s.phase_durations_s), CSV_PHASES));
    cells.extend(per_phase(
        s.map(|s| &s.double_support_s),
        CSV_CONTACT_IMPLICIT_PHASES,
    ));
    cells.extend(per_phase(
        s.map(|s| &s.potential_impulse_n_s),
        CSV_CONTACT_IMPLICIT_PHASES,
    ));
    cells.push(num(|s| s.peak_shoulder_moment_nm));
    cells.push(num(|s| s.work_energy_residual));
    cells.push(s.map(|s| s.checks_passed.to_string()).unwrap_or_default());
    cells.push(s.map(|s| s.iterations.to_string()).unwrap_or_default());
    cells.push(num(|s| s.solve_seconds));
    cells.push(r.error.as_deref().map(csv_text).unwrap_or_default());
    cells.push(r.note.as_deref().map(csv_text).unwrap_or_default());
    cells
}

/// Writes `sweep.csv` atomically: [`csv_header`], then one [`csv_row`] per
/// point.
pub fn write_csv(rows: &[SweepRow], params: &[ParamRange], path: &Path) -> std::io::Result<()> {
    let mut text = csv_header(params).join(",");
    text.push('\n');
    for r in rows {
        text.push_str(&csv_row(r).join(","));
        text.push('\n');
    }
    crate::output::write_atomically(path, |tmp| {
        std::fs::write(tmp, &text).map_err(OutputIo::from)
    })
    .map_err(|e| e.0)
}

/// An I/O error passed through [`crate::output::write_atomically`].
struct OutputIo(std::io::Error);

impl From<std::io::Error> for OutputIo {
    fn from(e: std::io::Error) -> Self {
        OutputIo(e)
    }
}

impl From<crate::output::OutputError> for OutputIo {
    fn from(e: crate::output::OutputError) -> Self {
        match e {
            crate::output::OutputError::Io { source, .. } => OutputIo(source),
            other => OutputIo(std::io::Error::other(other.to_string())),
        }
    }
}

/// Writes `sweep.svg` (atomically): objective, stride and speed against the
/// first parameter, one curve per chain. A point that did not converge
/// leaves a gap in its curve and is marked by a vertical line labelled
/// "failed" with its status, so no point disappears silently.
pub fn plot(
    rows: &[SweepRow],
    params: &[ParamRange],
    path: &Path,
) -> Result<(), crate::output::OutputError> {
    let Some(p0) = params.first() else {
        return Err(PlotError::InvalidData {
            what: "sweep".into(),
            reason: "no parameter".into(),
        }
        .into());
    };
    let nchains = rows.iter().map(|r| r.chain + 1).max().unwrap_or(0);
    let quantity = |title: &str, unit: &str, f: fn(&Summary) -> f64| Panel {
        title: title.into(),
        y_label: unit.into(),
        series: (0..nchains)
            .map(|c| {
                let pts: Vec<&SweepRow> = rows.iter().filter(|r| r.chain == c).collect();
                let label = pts
                    .first()
                    .filter(|_| params.len() > 1)
                    .map(|r| {
                        params[1..]
                            .iter()
                            .zip(&r.values[1..])
                            .map(|(p, v)| format!("{}={v:.4}", p.path))
                            .collect::<Vec<_>>()
                            .join(", ")
                    })
                    .unwrap_or_else(|| title.to_string());
                Series {
                    label,
                    x: pts.iter().map(|r| r.values[0]).collect(),
                    y: pts
                        .iter()
                        .map(|r| match (&r.summary, r.success) {
                            (Some(s), true) => f(s),
                            _ => f64::NAN,
                        })
                        .collect(),
                }
            })
            .collect(),
    };
    let fig = PanelFigure {
        title: format!("sweep over {}", p0.path),
        x_label: p0.path.clone(),
        panels: vec![
            quantity("objective J", "J [N^2 m s/m]", |s| s.objective),
            quantity("stride L1+L2", "stride [m]", |s| s.stride_length_m),
            quantity("average speed", "speed [m/s]", |s| s.speed_m_per_s),
        ],
        markers: failure_markers(rows, params),
        show_points: true,
    };
    crate::output::write_atomically(path, |tmp| plot_panels(&fig, tmp).map_err(Into::into))
}

/// One marker per failed point of the first parameter: its value and the
/// statuses there (with the other parameters' values on a grid).
fn failure_markers(rows: &[SweepRow], params: &[ParamRange]) -> Vec<VerticalMarker> {
    let mut markers: Vec<VerticalMarker> = Vec::new();
    for r in rows.iter().filter(|r| !r.success) {
        let Some(&x) = r.values.first() else {
            continue;
        };
        let what = if params.len() > 1 {
            let rest = params[1..]
                .iter()
                .zip(&r.values[1..])
                .map(|(p, v)| format!("{}={v:.4}", p.path))
                .collect::<Vec<_>>()
                .join(", ");
            format!("{} at {rest}", r.status)
        } else {
            r.status.clone()
        };
        match markers.iter_mut().find(|m| m.x == x) {
            Some(m) => {
                m.label.push_str("; ");
                m.label.push_str(&what);
            }
            None => markers.push(VerticalMarker {
                x,
                label: format!("failed: {what}"),
            }),
        }
    }
    markers
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn parse_ranges() {
        let p: ParamRange = "model.body_mass_kg=60:90:4".parse().unwrap();
        assert_eq!(p.path, "model.body_mass_kg");
        assert_eq!(p.values(), vec![60.0, 70.0, 80.0, 90.0]);
        let p: ParamRange = "gait.bounds.l2_m.0=0.2:0.2:1".parse().unwrap();
        assert_eq!(p.values(), vec![0.2]);
        for bad in [
            "x",
            "=1:2:3",
            "a=1:2",
            "a=1:b:3",
            "a=1:2:0",
            "a=1:2:-1",
            "a=inf:2:2",
        ] {
            assert!(bad.parse::<ParamRange>().is_err(), "{bad} accepted");
        }
        let e = "a=1:2".parse::<ParamRange>().unwrap_err();
        assert!(e.to_string().contains("START:STOP:COUNT"));
    }

    /// A solver for the sweep machinery: a closed-form "optimum" of the
    /// config (not the crutch model), failing for body masses above 85 kg,
    /// recording whether it was warm-started.
    struct Analytic {
        calls: AtomicUsize,
    }

    impl PointSolver for Analytic {
        type Warm = f64;
        fn solve_point(&self, c: &RunConfig, warm: Option<&f64>) -> PointOutcome<f64> {
            self.calls.fetch_add(1, Ordering::Relaxed);
            let m = c.model.body_mass_kg;
            if m > 85.0 {
                return PointOutcome {
                    status: "MaxIterations".into(),
                    summary: None,
                    warm: None,
                    error: None,
                    note: None,
                };
            }
            let mut s = crate::summary::tests_support::example();
            s.objective = m * m + c.model.crutch_shortening_m;
            s.stride_length_m = warm.copied().unwrap_or(0.0) + 1.0;
            PointOutcome {
                status: "Success".into(),
                summary: Some(s),
                warm: Some(m),
                error: None,
                note: None,
            }
        }
    }

    #[test]
    fn sweep_chains_warm_start_and_record_failures() {
        let base = RunConfig::default();
        let params = vec![
            "model.body_mass_kg=60:90:4".parse().unwrap(),
            "model.crutch_shortening_m=-0.01:0.05:3".parse().unwrap(),
        ];
        let solver = Analytic {
            calls: AtomicUsize::new(0),
        };
        let rows = run(&base, &params, &solver, None).unwrap();
        assert_eq!(rows.len(), 12);
        // Δ = -0.01 is invalid: recorded, not solved
        let invalid: Vec<_> = rows
            .iter()
            .filter(|r| r.status == "InvalidConfig")
            .collect();
        assert_eq!(invalid.len(), 4);
        assert!(
            invalid[0]
                .error
                .as_ref()
                .unwrap()
                .contains("model.crutch_shortening_m")
        );
        assert_eq!(solver.calls.load(Ordering::Relaxed), 8 + 1);
        // 90 kg fails with its status, the sweep goes on
        let failed: Vec<_> = rows
            .iter()
            .filter(|r| r.status == "MaxIterations")
            .collect();
        assert_eq!(failed.len(), 2);
        // the base (70 kg) is solved cold and warm-starts the pivot 70 kg; 60 and
        // 80 are warm-started from the pivot, 90 (fails) from 80
        for r in rows.iter().filter(|r| r.success) {
            assert!(r.warm_started, "{:?}", r.values);
            let s = r.summary.as_ref().unwrap();
            assert_eq!(s.stride_length_m, 71.0, "{:?}", r.values);
        }
        let r90: Vec<_> = rows
            .iter()
            .filter(|r| r.values[0] == 90.0 && r.status != "InvalidConfig")
            .collect();
        assert_eq!(r90.len(), 2);
        assert!(r90.iter().all(|r| r.warm_started && !r.success));
        // rows come in grid order: first parameter fastest
        let firsts: Vec<f64> = rows.iter().take(4).map(|r| r.values[0]).collect();
        assert_eq!(firsts, vec![60.0, 70.0, 80.0, 90.0]);
        let dir = std::env::temp_dir().join(format!("crutch_sweep_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        write_csv(&rows, &params, &dir.join("sweep.csv")).unwrap();
        let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 13);
        let ncol = lines[0].split(',').count();
        assert!(lines[0].starts_with("model.body_mass_kg,model.crutch_shortening_m,chain,status"));
        assert!(lines[0].contains(",t_phase1_s,t_phase2_s,t_phase3_s,t_phase4_s,"));
        assert!(!lines[0].contains(' '), "{}", lines[0]);
        for l in &lines[1..] {
            if !l.contains('"') {
                assert_eq!(l.split(',').count(), ncol, "{l}");
            }
        }
        // contact-implicit summaries fill the double-support columns, and
        // the columns stay the same
        let mut rows_ds = rows.clone();
        for r in rows_ds.iter_mut() {
            if let Some(s) = r.summary.as_mut() {
                s.double_support_s = vec![0.0, 0.125];
                s.potential_impulse_n_s = vec![0.5, 2.5];
            }
        }
        write_csv(&rows_ds, &params, &dir.join("sweep_ds.csv")).unwrap();
        let csv = std::fs::read_to_string(dir.join("sweep_ds.csv")).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert!(lines[0].contains("double_support_in_phase1_s"));
        let ncol_ds = lines[0].split(',').count();
        assert!(lines[0].contains("potential_impulse_in_phase2_n_s"));
        assert_eq!(ncol_ds, ncol);
        for l in &lines[1..] {
            if !l.contains('"') {
                assert_eq!(l.split(',').count(), ncol_ds, "{l}");
            }
        }
        assert!(lines.iter().skip(1).any(|l| l.contains(",0.125,")));
        plot(&rows, &params, &dir.join("sweep.svg")).unwrap();
        let c = crate::plots::svg_census(&std::fs::read_to_string(dir.join("sweep.svg")).unwrap());
        for t in ["objective J", "stride L1+L2", "average speed"] {
            assert!(c.texts.iter().any(|x| x == t), "missing {t}");
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    /// Each new point is reported as it finishes; a rerun with some points
    /// finished solves only the others and returns the finished rows as
    /// they were; with every point finished nothing is solved.
    #[test]
    fn a_resumed_sweep_solves_only_the_unfinished_points() {
        let base = RunConfig::default();
        let params: Vec<ParamRange> = vec!["model.body_mass_kg=60:80:3".parse().unwrap()];
        let solver = Analytic {
            calls: AtomicUsize::new(0),
        };
        let reported = std::sync::Mutex::new(Vec::new());
        let report = |r: &SweepRow| reported.lock().unwrap().push(r.clone());
        let all = run_resuming(
            &base,
            &params,
            &solver,
            None,
            &Finished::new(),
            &report,
            Shard::ALL,
        )
        .unwrap();
        assert_eq!(solver.calls.load(Ordering::Relaxed), 3 + 1);
        assert_eq!(reported.lock().unwrap().len(), 3);
        // 60 kg finished, with a marked objective to see that it is kept
        let mut kept = all[0].clone();
        kept.summary.as_mut().unwrap().objective = -1.0;
        let finished: Finished = [(point_key(&kept.values), kept)].into();
        solver.calls.store(0, Ordering::Relaxed);
        reported.lock().unwrap().clear();
        let again = run_resuming(
            &base,
            &params,
            &solver,
            None,
            &finished,
            &report,
            Shard::ALL,
        )
        .unwrap();
        assert_eq!(solver.calls.load(Ordering::Relaxed), 2 + 1);
        assert_eq!(again.len(), 3);
        assert_eq!(again[0].summary.as_ref().unwrap().objective, -1.0);
        assert_eq!(again[1..], all[1..]);
        assert_eq!(reported.lock().unwrap().len(), 2);
        let done: Finished = all
            .iter()
            .map(|r| (point_key(&r.values), r.clone()))
            .collect();
        solver.calls.store(0, Ordering::Relaxed);
        let none = run_resuming(&base, &params, &solver, None, &done, &|_| {}, Shard::ALL).unwrap();
        assert_eq!(solver.calls.load(Ordering::Relaxed), 0);
        assert_eq!(none, all);
    }

    /// The progress file continues the same sweep only, and reads back
    /// the rows it recorded, NaN numbers included.
    #[test]
    fn progress_file_resumes_the_same_sweep_only() {
        let dir = std::env::temp_dir().join(format!("crutch_progress_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::remove_file(dir.join(ProgressFile::NAME)).ok();
        let header = ProgressHeader {
            params: vec!["model.body_mass_kg=60:80:3".parse().unwrap()],
            base: "base".into(),
            shard: None,
        };
        let (file, finished) = ProgressFile::open(&dir, &header).unwrap();
        assert!(finished.is_empty());
        let mut s = crate::summary::tests_support::example();
        s.objective = f64::NAN;
        let row = SweepRow {
            values: vec![60.0],
            chain: 0,
            status: "MaxIterations".into(),
            success: false,
            warm_started: true,
            summary: Some(s),
            error: None,
            note: None,
        };
        file.append(&row).unwrap();
        drop(file);
        // an interrupted write of the next point
        let path = dir.join(ProgressFile::NAME);
        let mut text = std::fs::read_to_string(&path).unwrap();
        text.push_str("{\"values\":[70.0],\"cha");
        std::fs::write(&path, &text).unwrap();
        let (file, finished) = ProgressFile::open(&dir, &header).unwrap();
        assert_eq!(finished.len(), 1);
        let back = &finished[&point_key(&[60.0])];
        assert!(back.summary.as_ref().unwrap().objective.is_nan());
        assert_eq!(back.status, "MaxIterations");
        file.append(&SweepRow {
            values: vec![70.0],
            ..row.clone()
        })
        .unwrap();
        drop(file);
        let (_, finished) = ProgressFile::open(&dir, &header).unwrap();
        assert_eq!(finished.len(), 2);
        let other = ProgressHeader {
            base: "another base".into(),
            ..header
        };
        assert!(matches!(
            ProgressFile::open(&dir, &other),
            Err(ProgressError::OtherSweep { .. })
        ));
        std::fs::remove_dir_all(&dir).ok();
    }

    /// The shards of a grid solve disjoint sets of chains that together
    /// are the whole sweep, with the same rows.
    #[test]
    fn shards_split_the_grid_by_chain() {
        let base = RunConfig::default();
        let params: Vec<ParamRange> = vec![
            "model.body_mass_kg=60:80:3".parse().unwrap(),
            "model.crutch_shortening_m=0.02:0.05:4".parse().unwrap(),
        ];
        let solver = Analytic {
            calls: AtomicUsize::new(0),
        };
        let whole = run(&base, &params, &solver, None).unwrap();
        let mut joined = Vec::new();
        for k in 1..=3 {
            let shard: Shard = format!("{k}/3").parse().unwrap();
            let rows = run_resuming(
                &base,
                &params,
                &solver,
                None,
                &Finished::new(),
                &|_| {},
                shard,
            )
            .unwrap();
            assert_eq!(rows.len(), shard.points(&params));
            assert!(rows.iter().all(|r| shard.has_chain(r.chain)));
            joined.extend(rows);
        }
        joined.sort_by_key(|r| r.chain);
        assert_eq!(joined, whole);
        for bad in ["0/3", "4/3", "1", "a/b", "1/0"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn grids_are_checked_before_solving() {
        let p = |s: &str| s.parse::<ParamRange>().unwrap();
        let e = check_grid(&[
            p("model.body_mass_kg=60:90:4"),
            p("model.body_mass_kg=1:2:2"),
        ])
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("model.body_mass_kg") && e.contains("2 times"),
            "{e}"
        );
        let e = check_grid(&[p("model.body_mass_kg=60:90:200"), p("model.n_hip=0:4:200")])
            .unwrap_err()
            .to_string();
        assert!(e.contains("200 × 200") && e.contains("10000"), "{e}");
        assert_eq!(
            check_grid(&[p("model.body_mass_kg=60:90:100"), p("model.n_hip=0:4:100")]).unwrap(),
            10_000
        );
        for huge in [
            "a=1:2:100000000000",
            "a=1:2:18446744073709551615",
            "a=1:2:1e11",
        ] {
            let e = huge.parse::<ParamRange>().unwrap_err().to_string();
            assert!(e.contains("10000"), "{huge}: {e}");
        }
    }

    #[test]
    fn bad_path_is_rejected_before_solving() {
        let solver = Analytic {
            calls: AtomicUsize::new(0),
        };
        let params = vec!["model.no_such_key=1:2:2".parse().unwrap()];
        let e = run(&RunConfig::default(), &params, &solver, None).unwrap_err();
        assert!(e.to_string().contains("no_such_key"), "{e}");
        assert_eq!(solver.calls.load(Ordering::Relaxed), 0);
        let params = vec!["gait.prescribed_speed_m_per_s=0.5:1.0:2".parse().unwrap()];
        let rows = run(&RunConfig::default(), &params, &solver, None).unwrap();
        assert_eq!(rows.len(), 2);
    }
}
