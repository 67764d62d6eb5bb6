//! The files a run writes to its output directory:
//! `summary.json`, `solution.json`, `trajectories.csv`,
//! `stick_figures.svg` and `trajectories.svg`.
//!
//! The trajectories come in as [`CycleSamples`]: the solution resampled on a
//! fine grid per phase in the model's full coordinates
//! `q = [x, y, σ, φ, θ]` (m, rad), `q̇`, the shoulder moment τ and the
//! contact forces λ (the ground reaction on feet / crutch tips, N; `None`
//! where the contact is open).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::model::CrutchModel;
use crate::plots::{
    Panel, PanelFigure, PlotError, Series, StickFigureData, StickFrame, VerticalMarker,
    plot_panels, plot_stick_figures,
};
use crate::summary::Summary;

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

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// One phase of the resampled cycle.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PhaseSamples {
    /// Phase name, e.g. "stance-on-feet".
    pub name: String,
    /// True if the feet are on the ground in this phase.
    pub foot_contact: bool,
    /// True if the crutch tips are on the ground in this phase.
    pub crutch_contact: bool,
    /// Cycle time of each sample \[s\].
    pub time_s: Vec<f64>,
    /// Generalized coordinates `[x, y, σ, φ, θ]` [m, m, rad, rad, rad].
    pub q: Vec<[f64; 5]>,
    /// Generalized velocities [m/s, m/s, rad/s, rad/s, rad/s].
    pub qdot: Vec<[f64; 5]>,
    /// Shoulder moment τ (both shoulders, on the arms, CCW +) [N m].
    pub tau_nm: Vec<f64>,
    /// Ground reaction on the feet `[λx, λy]` \[N\], if closed.
    pub foot_force_n: Option<Vec<[f64; 2]>>,
    /// Ground reaction on the crutch tips `[λx, λy]` \[N\], if closed.
    pub crutch_force_n: Option<Vec<[f64; 2]>>,
}

/// The resampled cycle: phases in order and the names of the events
/// between them (`events[i]` ends phase `i`; the last one closes the cycle).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CycleSamples {
    /// The phases.
    pub phases: Vec<PhaseSamples>,
    /// Event names, e.g. "crutch strike", "foot strike".
    pub events: Vec<String>,
}

impl CycleSamples {
    /// Checks that every per-sample vector of every phase has the length of
    /// its time vector.
    pub fn validate(&self) -> Result<(), PlotError> {
        for p in &self.phases {
            let n = p.time_s.len();
            let lens = [
                ("q", p.q.len()),
                ("qdot", p.qdot.len()),
                ("tau_nm", p.tau_nm.len()),
                ("foot_force_n", p.foot_force_n.as_ref().map_or(n, Vec::len)),
                (
                    "crutch_force_n",
                    p.crutch_force_n.as_ref().map_or(n, Vec::len),
                ),
            ];
            for (what, len) in lens {
                if len != n {
                    return Err(PlotError::InvalidData {
                        what: format!("phase '{}'", p.name),
                        reason: format!("{what} has {len} samples, time has {n}"),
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
}

/// Writes `trajectories.csv`: one row per sample with the phase name, t \[s\],
/// q (m, rad), q̇ (m/s, rad/s), τ [N m] and the contact forces \[N\] (empty
/// where the contact is open).
pub fn write_trajectories_csv(c: &CycleSamples, path: &Path) -> Result<(), OutputError> {
    use std::io::Write;
    let err = io_err(path);
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(&err)?);
    writeln!(
        f,
        "phase,t_s,x_m,y_m,sigma_rad,phi_rad,theta_rad,xdot_m_per_s,ydot_m_per_s,\
         sigmadot_rad_per_s,phidot_rad_per_s,thetadot_rad_per_s,tau_nm,\
         foot_lambda_x_n,foot_lambda_y_n,crutch_lambda_x_n,crutch_lambda_y_n"
    )
    .map_err(&err)?;
    for p in &c.phases {
        for i in 0..p.time_s.len() {
            let mut cells = vec![p.name.clone(), format!("{}", p.time_s[i])];
            cells.extend(p.q[i].iter().map(|v| format!("{v}")));
            cells.extend(p.qdot[i].iter().map(|v| format!("{v}")));
            cells.push(format!("{}", p.tau_nm[i]));
            for forces in [&p.foot_force_n, &p.crutch_force_n] {
                match forces {
                    Some(l) => cells.extend(l[i].iter().map(|v| format!("{v}"))),
                    None => cells.extend([String::new(), String::new()]),
                }
            }
            writeln!(f, "{}", cells.join(",")).map_err(&err)?;
        }
    }
    f.flush().map_err(&err)
}

/// The panels of `trajectories.svg`: positions, angles, linear and angular
/// velocities, shoulder moment, contact forces, against time, with a marker
/// at every phase boundary labelled with the event there.
pub fn trajectory_figure(c: &CycleSamples, title: &str) -> PanelFigure {
    let per_phase = |label: &str, f: &dyn Fn(&PhaseSamples, usize) -> Option<f64>| -> Series {
        // one series across phases, NaN-separated at the boundaries (the
        // velocities jump at the impacts)
        let mut x = Vec::new();
        let mut y = Vec::new();
        for p in &c.phases {
            if !x.is_empty() {
                x.push(f64::NAN);
                y.push(f64::NAN);
            }
            for i in 0..p.time_s.len() {
                x.push(p.time_s[i]);
                y.push(f(p, i).unwrap_or(f64::NAN));
            }
        }
        Series {
            label: label.into(),
            x,
            y,
        }
    };
    let q = |k: usize, scale: f64| move |p: &PhaseSamples, i: usize| Some(p.q[i][k] * scale);
    let v = |k: usize, scale: f64| move |p: &PhaseSamples, i: usize| Some(p.qdot[i][k] * scale);
    let deg = 180.0 / std::f64::consts::PI;
    let foot =
        |k: usize| move |p: &PhaseSamples, i: usize| p.foot_force_n.as_ref().map(|l| l[i][k]);
    let crutch =
        |k: usize| move |p: &PhaseSamples, i: usize| p.crutch_force_n.as_ref().map(|l| l[i][k]);
    let panels = vec![
        Panel {
            title: "q: CoM of arms + crutches".into(),
            y_label: "position [m]".into(),
            series: vec![per_phase("x", &q(0, 1.0)), per_phase("y", &q(1, 1.0))],
        },
        Panel {
            title: "q: segment angles".into(),
            y_label: "angle [deg]".into(),
            series: vec![
                per_phase("sigma (crutches)", &q(2, deg)),
                per_phase("phi (trunk)", &q(3, deg)),
                per_phase("theta (legs)", &q(4, deg)),
            ],
        },
        Panel {
            title: "q-dot: linear velocities".into(),
            y_label: "velocity [m/s]".into(),
            series: vec![
                per_phase("x-dot", &v(0, 1.0)),
                per_phase("y-dot", &v(1, 1.0)),
            ],
        },
        Panel {
            title: "q-dot: angular velocities".into(),
            y_label: "rate [rad/s]".into(),
            series: vec![
                per_phase("sigma-dot", &v(2, 1.0)),
                per_phase("phi-dot", &v(3, 1.0)),
                per_phase("theta-dot", &v(4, 1.0)),
            ],
        },
        Panel {
            title: "tau: shoulder moment (both shoulders)".into(),
            y_label: "moment [N m]".into(),
            series: vec![per_phase("tau", &|p: &PhaseSamples, i: usize| {
                Some(p.tau_nm[i])
            })],
        },
        Panel {
            title: "contact forces (ground reactions)".into(),
            y_label: "force [N]".into(),
            series: vec![
                per_phase("feet lambda_x", &foot(0)),
                per_phase("feet lambda_y", &foot(1)),
                per_phase("crutches lambda_x", &crutch(0)),
                per_phase("crutches lambda_y", &crutch(1)),
            ],
        },
    ];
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
    PanelFigure {
        title: title.into(),
        x_label: "time [s]".into(),
        panels,
        markers,
        show_points: false,
    }
}

/// The stick figures of the cycle: `frames` instants evenly spaced in time
/// (first and last included), each taken at the nearest sample, with the
/// model's points and the contact flags of its phase. The head circle is
/// centred above the shoulder on the trunk axis, with its top at the
/// subject's height H in the upright pose.
pub fn stick_figure_data(
    c: &CycleSamples,
    model: &CrutchModel,
    frames: usize,
    title: &str,
) -> StickFigureData {
    let samples: Vec<(&PhaseSamples, usize)> = c
        .phases
        .iter()
        .flat_map(|p| (0..p.time_s.len()).map(move |i| (p, i)))
        .collect();
    let mut out = StickFigureData {
        title: title.into(),
        frames: vec![],
    };
    if samples.is_empty() || frames == 0 {
        return out;
    }
    let t0 = samples[0].0.time_s[samples[0].1];
    let (pl, il) = samples[samples.len() - 1];
    let t1 = pl.time_s[il];
    // head circle centred on the trunk axis, its top at the subject's height
    // in the upright pose
    let head_len = (1.0 - model.params.shoulder_height_frac) * model.params.height_m;
    let head_offset = (head_len - crate::plots::HEAD_RADIUS_M).max(0.0);
    let mut last: Option<usize> = None;
    for k in 0..frames {
        let t = if frames == 1 {
            t0
        } else {
            t0 + (t1 - t0) * k as f64 / (frames - 1) as f64
        };
        let j = samples
            .iter()
            .enumerate()
            .min_by(|a, b| {
                let ta = a.1.0.time_s[a.1.1];
                let tb = b.1.0.time_s[b.1.1];
                (ta - t).abs().total_cmp(&(tb - t).abs())
            })
            .map(|(j, _)| j)
            .unwrap_or(0);
        if last == Some(j) {
            continue;
        }
        last = Some(j);
        let (p, i) = samples[j];
        let pts = model.points(&p.q[i]);
        let (sx, sy) = (pts.shoulder[0] - pts.hip[0], pts.shoulder[1] - pts.hip[1]);
        let n = (sx * sx + sy * sy).sqrt().max(1e-9);
        out.frames.push(StickFrame {
            time_s: p.time_s[i],
            shoulder: pts.shoulder,
            hip: pts.hip,
            foot: pts.foot,
            crutch_tip: pts.tip,
            head: Some([
                pts.shoulder[0] + head_offset * sx / n,
                pts.shoulder[1] + head_offset * sy / n,
            ]),
            foot_contact: p.foot_contact,
            crutch_contact: p.crutch_contact,
        });
    }
    out
}

/// Resamples a solution of a built gait problem with
/// [`crate::gait::resample`]: `per_phase` points per phase, evenly spaced in
/// time (ends included), interpolated consistently with the transcription,
/// in full coordinates and cycle time. Events are named after the strikes of
/// the problem ("lift-off" for the velocity-continuous transitions of the
/// four-phase style).
pub fn cycle_samples(
    gp: &crate::styles::GaitProblem,
    sol: &ocp_core::Solution,
    per_phase: usize,
) -> CycleSamples {
    use crate::model::Contact;
    let points = crate::gait::resample(gp, sol, per_phase.max(2) - 1);
    let mut out = CycleSamples::default();
    for (k, info) in gp.phases.iter().enumerate() {
        let contacts = info.phase.contacts();
        let mut p = PhaseSamples {
            name: info.name.clone(),
            foot_contact: contacts.contains(&Contact::Foot),
            crutch_contact: contacts.contains(&Contact::Tip),
            ..Default::default()
        };
        let mut foot = Vec::new();
        let mut crutch = Vec::new();
        for s in points.iter().filter(|s| s.phase == k) {
            p.time_s.push(s.t_cycle);
            p.q.push(s.q);
            p.qdot.push(s.v);
            p.tau_nm.push(s.tau);
            for (c, f) in &s.lambda {
                match c {
                    Contact::Foot => foot.push(*f),
                    Contact::Tip => crutch.push(*f),
                }
            }
        }
        p.foot_force_n = (!foot.is_empty()).then_some(foot);
        p.crutch_force_n = (!crutch.is_empty()).then_some(crutch);
        out.phases.push(p);
        let event = gp
            .strikes
            .iter()
            .find(|e| e.pre_phase == k)
            .map(|e| e.name.clone())
            .unwrap_or_else(|| "lift-off".to_string());
        out.events.push(event);
    }
    out
}

/// Writes a JSON file (pretty-printed), atomically ([`write_atomically`]).
pub fn write_json<T: Serialize>(value: &T, path: &Path) -> Result<(), OutputError> {
    let s = serde_json::to_string_pretty(value).map_err(|e| OutputError::Json {
        what: path.display().to_string(),
        message: e.to_string(),
    })?;
    write_atomically(path, |tmp| std::fs::write(tmp, &s).map_err(io_err(tmp)))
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
/// `summary.json`; `solution.json` if given; and, if the cycle samples are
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
    summary: &Summary,
    solution: Option<&serde_json::Value>,
    samples: Option<&CycleSamples>,
    model: &CrutchModel,
    stick_frames: usize,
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
                if first_err.is_none() {
                    first_err = Some(e);
                }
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
    if let Some(c) = samples {
        match c.validate() {
            Err(e) => {
                if first_err.is_none() {
                    first_err = Some(e.into());
                }
            }
            Ok(()) => {
                stage("trajectories.csv", &|tmp| write_trajectories_csv(c, tmp));
                let title = format!(
                    "{} {} gait cycle: stride {:.2} m, cycle {:.2} s, J = {:.1} ({})",
                    summary.style,
                    summary.formulation,
                    summary.stride_length_m,
                    summary.cycle_time_s,
                    summary.objective,
                    summary.status
                );
                stage("trajectories.svg", &|tmp| {
                    plot_panels(&trajectory_figure(c, &title), tmp).map_err(Into::into)
                });
                stage("stick_figures.svg", &|tmp| {
                    let data = stick_figure_data(c, model, stick_frames, &title);
                    plot_stick_figures(&data, tmp).map_err(Into::into)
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
                if first_err.is_none() {
                    first_err = Some(io_err(&path)(e));
                }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::CrutchParameters;
    use crate::plots::{MARKER_COLOR, svg_census, svg_color};

    /// A kinematically simple cycle: the model placed in a sequence of poses
    /// (not a solution of the dynamics), to exercise the output code.
    fn cycle(model: &CrutchModel) -> CycleSamples {
        let d = &model.derived;
        let mk = |name: &str, t0: f64, foot: bool, n: usize, sign: f64| {
            let mut p = PhaseSamples {
                name: name.into(),
                foot_contact: foot,
                crutch_contact: !foot,
                ..Default::default()
            };
            for i in 0..n {
                let s = i as f64 / (n - 1) as f64;
                let th = sign * (0.4 - 0.8 * s);
                let q = [s, d.l3 + d.l2s - d.d1s, -th, -0.05, th];
                p.time_s.push(t0 + s);
                p.q.push(q);
                p.qdot.push([1.0, 0.0, 0.8, 0.0, -0.8]);
                p.tau_nm.push(10.0 * s);
            }
            let f = vec![[0.0, 700.0]; n];
            if foot {
                p.foot_force_n = Some(f);
            } else {
                p.crutch_force_n = Some(f);
            }
            p
        };
        CycleSamples {
            phases: vec![
                mk("stance-on-feet", 0.0, true, 30, 1.0),
                mk("swing-on-crutches", 1.0, false, 30, -1.0),
            ],
            events: vec!["crutch strike".into(), "foot strike".into()],
        }
    }

    #[test]
    fn writes_all_files_with_panels_and_markers() {
        let model = CrutchModel::new(&CrutchParameters::default()).unwrap();
        let c = cycle(&model);
        let dir = std::env::temp_dir().join(format!("crutch_out_{}", std::process::id()));
        let summary = crate::summary::tests_support::example();
        let files = write_all(
            &dir,
            &summary,
            Some(&serde_json::json!({"x": 1})),
            Some(&c),
            &model,
            10,
        )
        .unwrap();
        assert_eq!(files.len(), 5);
        let csv = std::fs::read_to_string(dir.join("trajectories.csv")).unwrap();
        assert_eq!(csv.lines().count(), 61);
        let row = csv.lines().nth(1).unwrap();
        assert_eq!(row.split(',').count(), 17);
        assert!(row.ends_with(",,"), "crutch forces empty in stance: {row}");
        let svg = std::fs::read_to_string(dir.join("trajectories.svg")).unwrap();
        let cen = svg_census(&svg);
        // 6 panels × 2 event markers
        assert_eq!(cen.polylines_by_color[&svg_color(MARKER_COLOR)], 12);
        for t in [
            "q: segment angles",
            "tau: shoulder moment (both shoulders)",
            "contact forces (ground reactions)",
            "q-dot: angular velocities",
            "crutches lambda_y",
        ] {
            assert!(cen.texts.iter().any(|x| x == t), "missing {t}");
        }
        assert_eq!(
            cen.texts.iter().filter(|t| *t == "crutch strike").count(),
            6
        );
        let stick = svg_census(&std::fs::read_to_string(dir.join("stick_figures.svg")).unwrap());
        let trunk = stick.polylines_by_color[&svg_color(crate::plots::TRUNK_COLOR)];
        assert_eq!(trunk, 10 + 1);
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(s["style"], "two-phase");
        std::fs::remove_dir_all(&dir).ok();
    }

    /// A run that writes only a summary (a failed solve) removes the files
    /// of a previous run, so the directory never mixes two runs.
    #[test]
    fn a_summary_only_run_removes_the_previous_runs_files() {
        let model = CrutchModel::new(&CrutchParameters::default()).unwrap();
        let c = cycle(&model);
        let dir = std::env::temp_dir().join(format!("crutch_out_stale_{}", std::process::id()));
        let summary = crate::summary::tests_support::example();
        let sol = serde_json::json!({ "phases": [] });
        let all = write_all(&dir, &summary, Some(&sol), Some(&c), &model, 10).unwrap();
        assert_eq!(all.len(), RUN_FILES.len());
        let only = write_all(&dir, &summary, None, None, &model, 10).unwrap();
        assert_eq!(only, vec![dir.join("summary.json")]);
        for f in &RUN_FILES[1..] {
            assert!(
                !dir.join(f).exists(),
                "stale {f} left beside the new summary"
            );
        }
        let names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, vec!["summary.json".to_string()]);
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn inconsistent_samples_are_an_error_but_summary_is_written() {
        let model = CrutchModel::new(&CrutchParameters::default()).unwrap();
        let mut c = cycle(&model);
        c.phases[1].tau_nm.pop();
        let dir = std::env::temp_dir().join(format!("crutch_out_bad_{}", std::process::id()));
        let summary = crate::summary::tests_support::example();
        let e = write_all(&dir, &summary, None, Some(&c), &model, 10).unwrap_err();
        assert!(e.to_string().contains("tau_nm"), "{e}");
        assert!(dir.join("summary.json").exists());
        std::fs::remove_dir_all(&dir).ok();
    }
}
