//! The files a run writes to its output directory — `summary.json`,
//! `solution.json`, `trajectories.csv`, `trajectories.svg` and
//! `stick_figures.svg` ([`write_all`]) — and atomic file writing
//! ([`write_atomically`]): readers see a previous file or the new one,
//! never a partial one.
//!
//! The trajectories come in as [`Trajectories`]: the solution resampled on a
//! fine grid per phase, as named columns (a column may be undefined in a
//! phase, e.g. the force of an open contact).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::plots::{
    Panel, PanelFigure, PlotError, Series, StickFigureData, VerticalMarker, plot_panels,
    plot_stick_figures,
};

/// Errors of writing the outputs.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file or the directory could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A figure could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// JSON serialization failed.
    #[error("cannot serialize {what}: {message}")]
    Json {
        /// What was serialized.
        what: String,
        /// serde_json's message.
        message: String,
    },
}

/// The [`OutputError::Io`] of `path`.
pub fn io_err(path: &Path) -> impl Fn(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The temporary name a file is written under before it replaces `path`:
/// a hidden file in the same directory (so the rename does not cross file
/// systems), unique per process.
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Writes `path` by letting `write` fill a temporary file beside it and
/// renaming that over `path`: readers see the old file or the new one,
/// never a partial one. On failure the temporary file is removed and `path`
/// is left as it was.
pub fn write_atomically<E: From<OutputError>>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E> {
    let tmp = temp_path(path);
    match write(&tmp) {
        Ok(()) => std::fs::rename(&tmp, path).map_err(|e| {
            std::fs::remove_file(&tmp).ok();
            E::from(io_err(path)(e))
        }),
        Err(e) => {
            std::fs::remove_file(&tmp).ok();
            Err(e)
        }
    }
}

/// Writes text to `path` atomically ([`write_atomically`]).
pub fn write_text(path: &Path, text: &str) -> Result<(), OutputError> {
    write_atomically(path, |tmp| std::fs::write(tmp, text).map_err(io_err(tmp)))
}

/// Writes a JSON file (pretty-printed), atomically ([`write_atomically`]).
pub fn write_json<T: Serialize>(value: &T, path: &Path) -> Result<(), OutputError> {
    let s = serde_json::to_string_pretty(value).map_err(|e| OutputError::Json {
        what: path.display().to_string(),
        message: e.to_string(),
    })?;
    write_text(path, &s)
}

/// One phase of the resampled cycle.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseTrajectory {
    /// Phase name, e.g. "stance-on-feet".
    pub name: String,
    /// The contacts closed in this phase, by name (e.g. "feet").
    pub contacts: Vec<String>,
    /// Cycle time of each sample \[s\].
    pub time_s: Vec<f64>,
    /// Per column of [`Trajectories::columns`], its value at each sample, or
    /// `None` where the column is undefined in this phase.
    pub values: Vec<Option<Vec<f64>>>,
}

/// The resampled cycle: named columns, phases in order and the names of the
/// events between them (`events[i]` ends phase `i`; the last one closes the
/// cycle).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Trajectories {
    /// Column names with units, as in the CSV header (e.g. `x_m`).
    pub columns: Vec<String>,
    /// The phases.
    pub phases: Vec<PhaseTrajectory>,
    /// Event names, e.g. "crutch strike", "foot strike".
    pub events: Vec<String>,
}

impl Trajectories {
    /// Checks that every phase has a value vector (or `None`) per column,
    /// each of the length of its time vector, and that there are samples.
    pub fn validate(&self) -> Result<(), PlotError> {
        for p in &self.phases {
            let n = p.time_s.len();
            if p.values.len() != self.columns.len() {
                return Err(PlotError::InvalidData {
                    what: format!("phase '{}'", p.name),
                    reason: format!(
                        "{} columns of values for {} column names",
                        p.values.len(),
                        self.columns.len()
                    ),
                });
            }
            for (name, v) in self.columns.iter().zip(&p.values) {
                let len = v.as_ref().map_or(n, Vec::len);
                if len != n {
                    return Err(PlotError::InvalidData {
                        what: format!("phase '{}'", p.name),
                        reason: format!("{name} has {len} samples, time has {n}"),
                    });
                }
            }
        }
        if self.phases.iter().all(|p| p.time_s.is_empty()) {
            return Err(PlotError::InvalidData {
                what: "cycle".into(),
                reason: "no samples".into(),
            });
        }
        Ok(())
    }

    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }
}

/// Writes `trajectories.csv`: one row per sample with the phase name, t \[s\]
/// and every column (empty where undefined in the phase).
pub fn write_trajectories_csv(c: &Trajectories, path: &Path) -> Result<(), OutputError> {
    use std::io::Write;
    let err = io_err(path);
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(&err)?);
    writeln!(f, "phase,t_s,{}", c.columns.join(",")).map_err(&err)?;
    for p in &c.phases {
        for i in 0..p.time_s.len() {
            let mut cells = vec![p.name.clone(), format!("{}", p.time_s[i])];
            cells.extend(p.values.iter().map(|v| match v {
                Some(v) => format!("{}", v[i]),
                None => String::new(),
            }));
            writeln!(f, "{}", cells.join(",")).map_err(&err)?;
        }
    }
    f.flush().map_err(&err)
}

/// A curve of `trajectories.svg`: a column times a scale.
#[derive(Clone, Debug, PartialEq)]
pub struct CurveSpec {
    /// Legend label.
    pub label: String,
    /// Column name in [`Trajectories::columns`].
    pub column: String,
    /// Factor applied to the values (e.g. rad → deg).
    pub scale: f64,
}

/// A panel of `trajectories.svg`.
#[derive(Clone, Debug, PartialEq)]
pub struct PanelSpec {
    /// Panel caption.
    pub title: String,
    /// Axis description with unit.
    pub y_label: String,
    /// The curves.
    pub curves: Vec<CurveSpec>,
}

impl PanelSpec {
    /// A panel of `(label, column, scale)` curves.
    pub fn new(title: &str, y_label: &str, curves: &[(&str, &str, f64)]) -> Self {
        PanelSpec {
            title: title.into(),
            y_label: y_label.into(),
            curves: curves
                .iter()
                .map(|&(label, column, scale)| CurveSpec {
                    label: label.into(),
                    column: column.into(),
                    scale,
                })
                .collect(),
        }
    }
}

/// The panels of `trajectories.svg` against time, with a marker at every
/// phase boundary labelled with the event there. Each curve is one series
/// across phases, NaN-separated at the boundaries (velocities jump at
/// impacts), NaN where its column is undefined. An unknown column is an
/// error.
pub fn trajectory_figure(
    c: &Trajectories,
    specs: &[PanelSpec],
    title: &str,
) -> Result<PanelFigure, PlotError> {
    let mut panels = Vec::with_capacity(specs.len());
    for spec in specs {
        let mut series = Vec::with_capacity(spec.curves.len());
        for curve in &spec.curves {
            let k = c
                .column(&curve.column)
                .ok_or_else(|| PlotError::InvalidData {
                    what: format!("panel '{}'", spec.title),
                    reason: format!("no column `{}`", curve.column),
                })?;
            let (mut x, mut y) = (Vec::new(), Vec::new());
            for p in &c.phases {
                if !x.is_empty() {
                    x.push(f64::NAN);
                    y.push(f64::NAN);
                }
                for i in 0..p.time_s.len() {
                    x.push(p.time_s[i]);
                    y.push(
                        p.values[k]
                            .as_ref()
                            .map_or(f64::NAN, |v| v[i] * curve.scale),
                    );
                }
            }
            series.push(Series {
                label: curve.label.clone(),
                x,
                y,
            });
        }
        panels.push(Panel {
            title: spec.title.clone(),
            y_label: spec.y_label.clone(),
            series,
        });
    }
    let markers = c
        .phases
        .iter()
        .zip(&c.events)
        .filter_map(|(p, e)| {
            p.time_s.last().map(|&t| VerticalMarker {
                x: t,
                label: e.clone(),
            })
        })
        .collect();
    Ok(PanelFigure {
        title: title.into(),
        x_label: "time [s]".into(),
        panels,
        markers,
        show_points: false,
    })
}

/// The figures of a run with trajectories: the caption, the panels of
/// `trajectories.svg` and the stick figures.
pub struct RunFigures<'a> {
    /// Caption of both figures.
    pub title: String,
    /// The panels of `trajectories.svg`.
    pub panels: Vec<PanelSpec>,
    /// The stick figures of the trajectories, with this caption.
    pub stick: &'a dyn Fn(&Trajectories, &str) -> StickFigureData,
}

/// The files [`write_all`] may write, in the order it writes them.
pub const RUN_FILES: [&str; 5] = [
    "summary.json",
    "solution.json",
    "trajectories.csv",
    "trajectories.svg",
    "stick_figures.svg",
];

/// Writes serialised JSON (or reports why it could not be serialised).
fn json_text(text: &serde_json::Result<String>, what: &str, tmp: &Path) -> Result<(), OutputError> {
    match text {
        Ok(t) => std::fs::write(tmp, t).map_err(io_err(tmp)),
        Err(e) => Err(OutputError::Json {
            what: what.to_string(),
            message: e.to_string(),
        }),
    }
}

/// Writes every output of a run to `dir` (created if needed): always
/// `summary.json`; `solution.json` if given; and, if trajectories are
/// given, `trajectories.csv`, `trajectories.svg` and `stick_figures.svg`.
/// Returns the files written. A failure in one file does not stop the
/// others; the first error is returned after all were attempted.
///
/// Every file is first written under a temporary name; only then are they
/// renamed into place, and the files of [`RUN_FILES`] that this run did not
/// write (a previous run's solution beside a failed run's summary) are
/// removed, so the directory holds the outputs of one run only.
pub fn write_all(
    dir: &Path,
    summary: &impl Serialize,
    solution: Option<&serde_json::Value>,
    trajectories: Option<(&Trajectories, &RunFigures)>,
) -> Result<Vec<PathBuf>, OutputError> {
    std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    let mut staged: Vec<PathBuf> = Vec::new();
    let mut first_err: Option<OutputError> = None;
    // writes `name` under its temporary name; records it for the rename
    let mut stage = |name: &str, write: &dyn Fn(&Path) -> Result<(), OutputError>| {
        let path = dir.join(name);
        let tmp = temp_path(&path);
        match write(&tmp) {
            Ok(()) => staged.push(path),
            Err(e) => {
                std::fs::remove_file(&tmp).ok();
                first_err.get_or_insert(e);
            }
        }
    };
    let summary_text = serde_json::to_string_pretty(summary);
    stage("summary.json", &|tmp| {
        json_text(&summary_text, "summary.json", tmp)
    });
    if let Some(sol) = solution {
        let text = serde_json::to_string_pretty(sol);
        stage("solution.json", &|tmp| {
            json_text(&text, "solution.json", tmp)
        });
    }
    if let Some((c, fig)) = trajectories {
        match c.validate() {
            Err(e) => {
                first_err.get_or_insert(e.into());
            }
            Ok(()) => {
                stage("trajectories.csv", &|tmp| write_trajectories_csv(c, tmp));
                stage("trajectories.svg", &|tmp| {
                    plot_panels(&trajectory_figure(c, &fig.panels, &fig.title)?, tmp)
                        .map_err(Into::into)
                });
                stage("stick_figures.svg", &|tmp| {
                    plot_stick_figures(&(fig.stick)(c, &fig.title), tmp).map_err(Into::into)
                });
            }
        }
    }
    let mut written = Vec::new();
    for path in staged {
        match std::fs::rename(temp_path(&path), &path) {
            Ok(()) => written.push(path),
            Err(e) => {
                std::fs::remove_file(temp_path(&path)).ok();
                first_err.get_or_insert(io_err(&path)(e));
            }
        }
    }
    for name in RUN_FILES {
        let path = dir.join(name);
        if !written.contains(&path) && path.exists() {
            std::fs::remove_file(&path).ok();
        }
    }
    match first_err {
        Some(e) => Err(e),
        None => Ok(written),
    }
}
