//! The run configuration of a gait application, read from TOML
//! (`--config FILE.toml`) and printed, annotated with units, by
//! `--print-default-config`.
//!
//! A configuration is the model's own sections (e.g. `[model]`, `[gait]`)
//! plus the shared ones of this module: `[mesh]` ([`MeshConfig`]),
//! `[solver]` ([`SolverConfig`]) and `[output]` ([`OutputConfig`]). The
//! model's configuration type implements [`AppConfig`]; the trait's provided
//! methods read files (unknown keys rejected, relative paths resolved
//! against the file's directory), validate every value naming the field by
//! its dotted path, set numeric keys by path (`--param`) and write the
//! annotated TOML from the [`KeyDoc`] tables.

use std::fmt::Debug;
use std::path::{Path, PathBuf};

use ocp_core::TranscriptionKind;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// Errors of reading, editing and validating a configuration.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file cannot be read.
    #[error("cannot read config file {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The TOML is malformed, has an unknown key or a value of the wrong type
    /// (toml's message names the key and the line).
    #[error("invalid config{}: {message}", .origin.as_ref().map(|p| format!(" {}", p.display())).unwrap_or_default())]
    Parse {
        /// The file, if read from one.
        origin: Option<PathBuf>,
        /// toml's message.
        message: String,
    },
    /// A value is outside its admissible range.
    #[error("invalid config value `{field}` = {value}: expected {expected}")]
    Invalid {
        /// Dotted path of the key, e.g. `model.body_mass_kg`.
        field: String,
        /// The offending value as written.
        value: String,
        /// What was expected.
        expected: String,
    },
    /// A `--param` path does not name a numeric key of the configuration.
    #[error("unknown or non-numeric config key `{path}`: {reason}")]
    BadPath {
        /// The dotted path given.
        path: String,
        /// Why it cannot be set.
        reason: String,
    },
}

/// A [`ConfigError::Invalid`] for `field`.
pub fn invalid(field: &str, value: impl ToString, expected: impl ToString) -> ConfigError {
    ConfigError::Invalid {
        field: field.to_string(),
        value: value.to_string(),
        expected: expected.to_string(),
    }
}

/// Largest number of mesh intervals per phase (`--nodes`, `mesh.*_intervals`):
/// the crutch model's default run converges at 160; 2000 already takes
/// minutes per solve.
pub const MAX_INTERVALS: usize = 2000;
/// Largest number of stick figures (`output.stick_frames`); more pile up
/// into an unreadable figure.
pub const MAX_STICK_FRAMES: usize = 200;
/// Largest resampling density (`output.resample_points_per_phase`).
pub const MAX_RESAMPLE_POINTS: usize = 10_000;

/// Transcription and mesh continuation.
///
/// The solve starts on `initial_intervals` intervals per phase and
/// multiplies the count by `refinement_factor`, warm-starting each mesh from
/// the interpolated previous solution with barrier parameter
/// `warm_start_mu_init`, until the relative change of the objective J is
/// below `objective_tolerance` or `max_intervals` is reached. `--nodes N`
/// replaces the schedule by a fixed final mesh of N intervals per phase.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeshConfig {
    /// Collocation scheme.
    pub transcription: TranscriptionKind,
    /// Intervals per phase of the first (coarse) mesh.
    pub initial_intervals: usize,
    /// Largest number of intervals per phase.
    pub max_intervals: usize,
    /// Factor between successive meshes (>= 2).
    pub refinement_factor: usize,
    /// Stop when |J_k − J_{k−1}| / |J_k| is below this (0.1 % by default).
    pub objective_tolerance: f64,
    /// Initial barrier parameter of the warm-started finer solves.
    pub warm_start_mu_init: f64,
    /// If set, solve on exactly this many intervals per phase (after a
    /// continuation through the coarser meshes of the schedule); `--nodes`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fixed_intervals: Option<usize>,
}

impl Default for MeshConfig {
    fn default() -> Self {
        Self {
            transcription: TranscriptionKind::HermiteSimpson,
            initial_intervals: 20,
            max_intervals: 160,
            refinement_factor: 2,
            objective_tolerance: 1e-3,
            warm_start_mu_init: 1e-6,
            fixed_intervals: None,
        }
    }
}

impl MeshConfig {
    /// The intervals-per-phase of each mesh the continuation may solve, in
    /// order: `initial, initial·f, …` up to `max_intervals` (or up to and
    /// ending with `fixed_intervals` if set).
    pub fn schedule(&self) -> Vec<usize> {
        let f = self.refinement_factor.max(2);
        let steps = std::iter::successors(Some(self.initial_intervals), move |&k| Some(k * f));
        match self.fixed_intervals {
            Some(n) => {
                let mut s: Vec<usize> = steps.take_while(|&k| k < n).collect();
                s.push(n);
                s
            }
            None => steps.take_while(|&k| k <= self.max_intervals).collect(),
        }
    }
}

/// Interior-point solver options (IPOPT names; the rest of
/// `nlp_ipm::Options` keeps its defaults).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverConfig {
    /// Convergence tolerance on the scaled NLP error (`tol`).
    pub tol: f64,
    /// Acceptable tolerance (`acceptable_tol`).
    pub acceptable_tol: f64,
    /// Iteration limit per mesh (`max_iter`).
    pub max_iter: usize,
    /// Wall-time limit per mesh \[s\] (`max_wall_time`).
    pub max_wall_time_s: f64,
    /// Initial barrier parameter of the first (cold) solve (`mu_init`).
    pub mu_init: f64,
    /// Barrier update: "monotone" or "adaptive" (`mu_strategy`).
    pub mu_strategy: nlp_ipm::options::MuStrategy,
    /// 0 silent, >= 5 prints the iteration table (`print_level`).
    pub print_level: u8,
    /// Warm-started solves: push of the starting point from its bounds,
    /// absolute and as a fraction of the interval, for variables and slacks,
    /// and the smallest starting bound multiplier (IPOPT's
    /// `warm_start_bound_push`, `…_frac`, `warm_start_slack_bound_push`,
    /// `…_frac`, `warm_start_mult_bound_push`; 1e-3 as IPOPT). Smaller values
    /// keep a solution pinned to many bounds near its active set.
    pub warm_start_bound_push: f64,
}

impl Default for SolverConfig {
    fn default() -> Self {
        let o = nlp_ipm::options::Options::default();
        Self {
            tol: o.tol,
            acceptable_tol: o.acceptable_tol,
            max_iter: o.max_iter,
            max_wall_time_s: o.max_wall_time,
            mu_init: o.mu_init,
            mu_strategy: o.mu_strategy,
            print_level: 5,
            warm_start_bound_push: o.warm_start_bound_push,
        }
    }
}

impl SolverConfig {
    /// The full solver options: defaults with these fields set.
    pub fn to_options(&self) -> nlp_ipm::options::Options {
        nlp_ipm::options::Options {
            tol: self.tol,
            acceptable_tol: self.acceptable_tol,
            max_iter: self.max_iter,
            max_wall_time: self.max_wall_time_s,
            mu_init: self.mu_init,
            mu_strategy: self.mu_strategy,
            print_level: self.print_level,
            record_history: true,
            warm_start_bound_push: self.warm_start_bound_push,
            warm_start_bound_frac: self.warm_start_bound_push,
            warm_start_slack_bound_push: self.warm_start_bound_push,
            warm_start_slack_bound_frac: self.warm_start_bound_push,
            warm_start_mult_bound_push: self.warm_start_bound_push,
            ..Default::default()
        }
    }
}

/// Output settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputConfig {
    /// Output directory (`--out`).
    pub dir: PathBuf,
    /// Number of stick figures drawn over the cycle.
    pub stick_frames: usize,
    /// Points per phase of the fine resampling written to trajectories.csv
    /// and plotted.
    pub resample_points_per_phase: usize,
}

impl Default for OutputConfig {
    fn default() -> Self {
        Self {
            dir: PathBuf::from("results"),
            stick_frames: 14,
            resample_points_per_phase: 100,
        }
    }
}

/// Checks the shared sections; the error names the key by its dotted path.
pub fn validate_shared(
    m: &MeshConfig,
    s: &SolverConfig,
    o: &OutputConfig,
) -> Result<(), ConfigError> {
    for (name, n) in [
        ("mesh.initial_intervals", m.initial_intervals),
        ("mesh.max_intervals", m.max_intervals),
    ] {
        if n > MAX_INTERVALS {
            return Err(invalid(
                name,
                n,
                format!("at most {MAX_INTERVALS} intervals per phase"),
            ));
        }
    }
    if m.initial_intervals < 2 {
        return Err(invalid(
            "mesh.initial_intervals",
            m.initial_intervals,
            "at least 2 intervals per phase",
        ));
    }
    if m.max_intervals < m.initial_intervals {
        return Err(invalid(
            "mesh.max_intervals",
            m.max_intervals,
            format!(">= mesh.initial_intervals = {}", m.initial_intervals),
        ));
    }
    if m.refinement_factor < 2 {
        return Err(invalid(
            "mesh.refinement_factor",
            m.refinement_factor,
            "an integer factor >= 2",
        ));
    }
    if !(m.objective_tolerance.is_finite() && m.objective_tolerance > 0.0) {
        return Err(invalid(
            "mesh.objective_tolerance",
            m.objective_tolerance,
            "a positive relative tolerance",
        ));
    }
    if !(m.warm_start_mu_init.is_finite() && m.warm_start_mu_init > 0.0) {
        return Err(invalid(
            "mesh.warm_start_mu_init",
            m.warm_start_mu_init,
            "a positive barrier parameter",
        ));
    }
    if let Some(n) = m.fixed_intervals
        && !(2..=MAX_INTERVALS).contains(&n)
    {
        return Err(invalid(
            "mesh.fixed_intervals",
            n,
            format!("2 to {MAX_INTERVALS} intervals per phase"),
        ));
    }
    for (name, v) in [
        ("solver.tol", s.tol),
        ("solver.acceptable_tol", s.acceptable_tol),
        ("solver.max_wall_time_s", s.max_wall_time_s),
        ("solver.mu_init", s.mu_init),
        ("solver.warm_start_bound_push", s.warm_start_bound_push),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(invalid(name, v, "a positive number"));
        }
    }
    if s.max_iter == 0 {
        return Err(invalid("solver.max_iter", 0, "at least 1 iteration"));
    }
    if o.dir.as_os_str().is_empty() {
        return Err(invalid(
            "output.dir",
            "\"\"",
            "a directory name (use \".\" for the working directory)",
        ));
    }
    if !(2..=MAX_STICK_FRAMES).contains(&o.stick_frames) {
        return Err(invalid(
            "output.stick_frames",
            o.stick_frames,
            format!("2 to {MAX_STICK_FRAMES} frames"),
        ));
    }
    if !(2..=MAX_RESAMPLE_POINTS).contains(&o.resample_points_per_phase) {
        return Err(invalid(
            "output.resample_points_per_phase",
            o.resample_points_per_phase,
            format!("2 to {MAX_RESAMPLE_POINTS} points per phase"),
        ));
    }
    Ok(())
}

/// Unit and description of one key of the configuration, by dotted path;
/// optional keys (absent from the default) carry an example value, written
/// as a commented-out line by [`AppConfig::to_annotated_toml`].
pub struct KeyDoc {
    /// Dotted path, e.g. `model.body_mass_kg`.
    pub path: &'static str,
    /// Unit, e.g. `kg`, or `-` for dimensionless/choice keys.
    pub unit: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// For optional keys, an example value (TOML syntax); `None` for keys
    /// present in the default configuration.
    pub optional_example: Option<&'static str>,
}

impl KeyDoc {
    /// A key present in the default configuration.
    pub const fn key(path: &'static str, unit: &'static str, description: &'static str) -> Self {
        KeyDoc {
            path,
            unit,
            description,
            optional_example: None,
        }
    }

    /// An optional key, absent from the default, with an example value.
    pub const fn optional(
        path: &'static str,
        unit: &'static str,
        description: &'static str,
        example: &'static str,
    ) -> Self {
        KeyDoc {
            path,
            unit,
            description,
            optional_example: Some(example),
        }
    }
}

const fn k(path: &'static str, unit: &'static str, description: &'static str) -> KeyDoc {
    KeyDoc::key(path, unit, description)
}

/// The unit/description table of the shared sections' keys.
pub const SHARED_KEY_DOCS: &[KeyDoc] = &[
    k(
        "mesh.transcription",
        "-",
        "\"hermite-simpson\" (default) or \"trapezoidal\"",
    ),
    k(
        "mesh.initial_intervals",
        "1",
        "intervals per phase of the first (coarse) mesh",
    ),
    k(
        "mesh.max_intervals",
        "1",
        "largest intervals per phase of the continuation",
    ),
    k(
        "mesh.refinement_factor",
        "1",
        "factor between successive meshes (>= 2)",
    ),
    k(
        "mesh.objective_tolerance",
        "1",
        "stop refining when the relative change of J is below this",
    ),
    k(
        "mesh.warm_start_mu_init",
        "1",
        "initial barrier parameter of the warm-started finer solves",
    ),
    KeyDoc::optional(
        "mesh.fixed_intervals",
        "1",
        "solve on exactly this many intervals per phase (--nodes)",
        "40",
    ),
    k(
        "solver.tol",
        "1",
        "convergence tolerance on the scaled NLP error (IPOPT tol)",
    ),
    k(
        "solver.acceptable_tol",
        "1",
        "acceptable tolerance (IPOPT acceptable_tol)",
    ),
    k(
        "solver.max_iter",
        "1",
        "iteration limit per mesh (IPOPT max_iter)",
    ),
    k(
        "solver.max_wall_time_s",
        "s",
        "wall-time limit per mesh (IPOPT max_wall_time)",
    ),
    k(
        "solver.mu_init",
        "1",
        "initial barrier parameter of the cold solve (IPOPT mu_init)",
    ),
    k(
        "solver.mu_strategy",
        "-",
        "\"monotone\" or \"adaptive\" (IPOPT mu_strategy)",
    ),
    k(
        "solver.print_level",
        "1",
        "0 silent, >= 5 prints the iteration table",
    ),
    k(
        "solver.warm_start_bound_push",
        "1",
        "warm starts: push from the bounds (absolute and fraction, variables and slacks) and smallest bound multiplier (IPOPT's warm_start_*_push; 1e-3)",
    ),
    k(
        "output.dir",
        "path",
        "output directory (--out; in a config file relative to the file's directory)",
    ),
    k(
        "output.stick_frames",
        "1",
        "number of stick figures over the cycle",
    ),
    k(
        "output.resample_points_per_phase",
        "1",
        "points per phase of the resampled trajectories (csv and plots)",
    ),
];

/// Dotted paths of all leaf keys of a TOML tree (arrays are leaves).
pub fn leaf_paths(v: &toml::Value) -> Vec<String> {
    fn walk(prefix: &str, v: &toml::Value, out: &mut Vec<String>) {
        if let toml::Value::Table(t) = v {
            for (key, val) in t {
                let p = if prefix.is_empty() {
                    key.clone()
                } else {
                    format!("{prefix}.{key}")
                };
                walk(&p, val, out);
            }
        } else {
            out.push(prefix.to_string());
        }
    }
    let mut out = Vec::new();
    walk("", v, &mut out);
    out
}

/// serde reads a fixed-size array (`[f64; 2]`) from the first elements of
/// a longer array and ignores the rest, so a model whose table `section`
/// (dotted, e.g. `gait.bounds`) holds `[lower, upper]` pairs checks their
/// length on the TOML tree with this, in [`AppConfig::check_tree`].
pub fn check_pair_lengths(tree: &toml::Value, section: &str) -> Result<(), ConfigError> {
    let mut cur = tree;
    for seg in section.split('.') {
        match cur.get(seg) {
            Some(v) => cur = v,
            None => return Ok(()),
        }
    }
    let Some(table) = cur.as_table() else {
        return Ok(());
    };
    for (key, v) in table {
        if let Some(a) = v.as_array()
            && a.len() != 2
        {
            return Err(invalid(
                &format!("{section}.{key}"),
                v.to_string(),
                format!("a pair [lower, upper] of 2 numbers, not {}", a.len()),
            ));
        }
    }
    Ok(())
}

/// The six shared-section accessors of [`AppConfig`] for a configuration
/// struct with fields `mesh`, `solver` and `output`; invoke inside the
/// `impl AppConfig for …` block.
#[macro_export]
macro_rules! shared_sections {
    () => {
        fn mesh(&self) -> &$crate::app::MeshConfig {
            &self.mesh
        }
        fn mesh_mut(&mut self) -> &mut $crate::app::MeshConfig {
            &mut self.mesh
        }
        fn solver(&self) -> &$crate::app::SolverConfig {
            &self.solver
        }
        fn solver_mut(&mut self) -> &mut $crate::app::SolverConfig {
            &mut self.solver
        }
        fn output(&self) -> &$crate::app::OutputConfig {
            &self.output
        }
        fn output_mut(&mut self) -> &mut $crate::app::OutputConfig {
            &mut self.output
        }
    };
}

/// A gait application's run configuration: the model's sections and the
/// shared `[mesh]`, `[solver]` and `[output]`. Implement the required
/// methods (the accessors, [`shared_sections!`](crate::shared_sections)
/// for fields `mesh`, `solver`, `output`, and the model's checks); the
/// provided ones read,
/// validate, edit and print configurations. The type must reject unknown
/// keys (`#[serde(deny_unknown_fields, default)]` on every section).
pub trait AppConfig:
    Serialize + DeserializeOwned + Default + Clone + PartialEq + Debug + Send + Sync + 'static
{
    /// The program name, in the header of the annotated TOML.
    const PROGRAM: &'static str;
    /// Unit and description of every key of the model's sections (the
    /// shared sections' are [`SHARED_KEY_DOCS`]).
    const MODEL_KEY_DOCS: &'static [KeyDoc];

    /// `[mesh]`.
    fn mesh(&self) -> &MeshConfig;
    /// `[mesh]`, to edit.
    fn mesh_mut(&mut self) -> &mut MeshConfig;
    /// `[solver]`.
    fn solver(&self) -> &SolverConfig;
    /// `[solver]`, to edit.
    fn solver_mut(&mut self) -> &mut SolverConfig;
    /// `[output]`.
    fn output(&self) -> &OutputConfig;
    /// `[output]`, to edit.
    fn output_mut(&mut self) -> &mut OutputConfig;
    /// Checks the model's sections; the error names the key by its dotted
    /// path.
    fn validate_model(&self) -> Result<(), ConfigError>;

    /// Checks on the TOML tree before it is deserialized (e.g.
    /// [`check_pair_lengths`]).
    fn check_tree(_tree: &toml::Value) -> Result<(), ConfigError> {
        Ok(())
    }
    /// Makes the model's relative input paths relative to `base`, the
    /// directory of the config file they were read from.
    fn resolve_paths(&mut self, _base: &Path) {}
    /// Checks the input files the model's sections name, before any solve.
    fn check_input_files(&self) -> Result<(), ConfigError> {
        Ok(())
    }

    /// The [`KeyDoc`] of a dotted path, if any.
    fn key_doc(path: &str) -> Option<&'static KeyDoc> {
        Self::key_docs().find(|d| d.path == path)
    }

    /// Every [`KeyDoc`]: the model's, then the shared sections'.
    fn key_docs() -> impl Iterator<Item = &'static KeyDoc> {
        Self::MODEL_KEY_DOCS.iter().chain(SHARED_KEY_DOCS)
    }

    /// Checks every value; the error names the key by its dotted path.
    fn validate(&self) -> Result<(), ConfigError> {
        self.validate_model()?;
        validate_shared(self.mesh(), self.solver(), self.output())
    }

    /// Parses TOML text (unknown keys are an error) and validates it.
    fn from_toml_str(s: &str) -> Result<Self, ConfigError> {
        let parse_error = |e: toml::de::Error| ConfigError::Parse {
            origin: None,
            message: e.to_string(),
        };
        // the tree's checks first: serde's own messages (e.g. for a short
        // array) do not give the key's full path
        Self::check_tree(&toml::from_str::<toml::Value>(s).map_err(parse_error)?)?;
        let c: Self = toml::from_str(s).map_err(parse_error)?;
        c.validate()?;
        Ok(c)
    }

    /// Reads, parses and validates a TOML file. Relative paths in it
    /// (`output.dir` and the model's, [`AppConfig::resolve_paths`]) are taken
    /// relative to the file's directory, so a config runs the same from any
    /// working directory.
    fn from_file(path: &Path) -> Result<Self, ConfigError> {
        let s = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let mut c = Self::from_toml_str(&s).map_err(|e| match e {
            ConfigError::Parse { message, .. } => ConfigError::Parse {
                origin: Some(path.to_path_buf()),
                message,
            },
            other => other,
        })?;
        let base = path.parent().unwrap_or(Path::new(""));
        c.resolve_paths(base);
        // only a directory the file names; the default stays relative to the
        // working directory
        let names_dir = toml::from_str::<toml::Value>(&s)
            .ok()
            .is_some_and(|t| t.get("output").and_then(|o| o.get("dir")).is_some());
        if names_dir && c.output().dir.is_relative() {
            let dir = base.join(&c.output().dir);
            c.output_mut().dir = dir;
        }
        Ok(c)
    }

    /// The configuration as a TOML tree.
    fn to_toml_value(&self) -> toml::Value {
        toml::Value::try_from(self).expect("a configuration is always representable in TOML")
    }

    /// The configuration as TOML, every key preceded by a comment with its
    /// unit and description from the [`KeyDoc`] tables; optional keys that
    /// are unset are written as commented-out examples.
    /// [`AppConfig::from_toml_str`] accepts the output unchanged.
    fn to_annotated_toml(&self) -> String {
        let plain = toml::to_string(self).expect("a configuration is always representable in TOML");
        let mut out = format!(
            "# {} run configuration (print with --print-default-config,\n\
             # read with --config FILE.toml). Units in [brackets]; angles in degrees.\n",
            Self::PROGRAM
        );
        let mut section = String::new();
        let mut present: Vec<String> = Vec::new();
        let flush_optional = |section: &str, present: &[String], out: &mut String| {
            for d in Self::key_docs().filter(|d| d.optional_example.is_some()) {
                let (sec, key) = d.path.rsplit_once('.').unwrap_or(("", d.path));
                if sec == section && !present.iter().any(|p| p == d.path) {
                    out.push_str(&format!(
                        "# [{}] {} (optional)\n# {} = {}\n",
                        d.unit,
                        d.description,
                        key,
                        d.optional_example.unwrap_or_default()
                    ));
                }
            }
        };
        for line in plain.lines() {
            let t = line.trim();
            if t.starts_with('[') && t.ends_with(']') {
                flush_optional(&section, &present, &mut out);
                section = t.trim_matches(|c| c == '[' || c == ']').to_string();
                out.push('\n');
                out.push_str(line);
                out.push('\n');
                continue;
            }
            if let Some((key, _)) = t.split_once(" = ") {
                let path = if section.is_empty() {
                    key.to_string()
                } else {
                    format!("{section}.{key}")
                };
                if let Some(d) = Self::key_doc(&path) {
                    out.push_str(&format!("# [{}] {}\n", d.unit, d.description));
                }
                present.push(path);
            }
            out.push_str(line);
            out.push('\n');
        }
        flush_optional(&section, &present, &mut out);
        out
    }

    /// Returns a copy with the numeric key at `path` (dotted; a numeric
    /// segment indexes an array, e.g. `gait.bounds.l2_m.0`) set to `value`,
    /// validated. Optional keys of the [`KeyDoc`] tables may be set when
    /// absent.
    fn with_value(&self, path: &str, value: f64) -> Result<Self, ConfigError> {
        let bad = |reason: &str| ConfigError::BadPath {
            path: path.to_string(),
            reason: reason.to_string(),
        };
        let mut tree = self.to_toml_value();
        let segments: Vec<&str> = path.split('.').collect();
        if segments.iter().any(|s| s.is_empty()) {
            return Err(bad("empty path segment"));
        }
        let mut cur = &mut tree;
        for (i, seg) in segments.iter().enumerate() {
            let last = i + 1 == segments.len();
            cur = match cur {
                toml::Value::Table(t) => {
                    if !t.contains_key(*seg) {
                        let example = Self::key_doc(path).and_then(|d| d.optional_example);
                        if let (true, Some(ex)) = (last, example) {
                            // the example's TOML type (integer or float) is the key's type
                            let v = if ex.contains('.') {
                                toml::Value::Float(value)
                            } else {
                                toml::Value::Integer(0)
                            };
                            t.insert(seg.to_string(), v);
                        } else {
                            let keys: Vec<&String> = t.keys().collect();
                            return Err(bad(&format!("no key `{seg}` here; keys: {keys:?}")));
                        }
                    }
                    t.get_mut(*seg).expect("present")
                }
                toml::Value::Array(a) => {
                    let idx: usize = seg
                        .parse()
                        .map_err(|_| bad(&format!("`{seg}` must be an array index")))?;
                    let n = a.len();
                    a.get_mut(idx)
                        .ok_or_else(|| bad(&format!("index {idx} out of range (array of {n})")))?
                }
                _ => return Err(bad(&format!("`{seg}` is below a non-table value"))),
            };
        }
        match cur {
            toml::Value::Float(f) => *f = value,
            toml::Value::Integer(n) => {
                if value.fract() != 0.0 || !value.is_finite() {
                    return Err(invalid(path, value, "an integer"));
                }
                *n = value as i64;
            }
            _ => return Err(bad("not a numeric key")),
        }
        let text = toml::to_string(&tree).map_err(|e| bad(&e.to_string()))?;
        Self::from_toml_str(&text)
    }

    /// Reads the numeric value at a dotted path (see [`AppConfig::with_value`]).
    fn value_at(&self, path: &str) -> Option<f64> {
        let tree = self.to_toml_value();
        let mut cur = &tree;
        for seg in path.split('.') {
            cur = match cur {
                toml::Value::Table(t) => t.get(seg)?,
                toml::Value::Array(a) => a.get(seg.parse::<usize>().ok()?)?,
                _ => return None,
            };
        }
        match cur {
            toml::Value::Float(f) => Some(*f),
            toml::Value::Integer(n) => Some(*n as f64),
            _ => None,
        }
    }
}

/// Checks that the [`KeyDoc`] tables of `C` cover the keys of its default
/// configuration exactly (each key once; optional keys absent from the
/// default and accepted, with their example, by `accepts_example`). For
/// the configuration type's unit tests.
pub fn check_key_docs<C: AppConfig>(
    accepts_example: impl Fn(&KeyDoc) -> Result<(), ConfigError>,
) -> Result<(), String> {
    let leaves = leaf_paths(&C::default().to_toml_value());
    for p in &leaves {
        if C::key_doc(p).is_none() {
            return Err(format!("config key `{p}` has no unit/description"));
        }
    }
    let mut seen = std::collections::HashSet::new();
    for d in C::key_docs() {
        if !seen.insert(d.path) {
            return Err(format!("duplicate KeyDoc entry {}", d.path));
        }
        let present = leaves.iter().any(|p| p == d.path);
        match d.optional_example {
            None if !present => {
                return Err(format!(
                    "KeyDoc entry `{}` is not a key of the default config",
                    d.path
                ));
            }
            Some(_) if present => {
                return Err(format!("optional `{}` is present in the default", d.path));
            }
            Some(_) => accepts_example(d).map_err(|e| format!("{}: {e}", d.path))?,
            None => {}
        }
    }
    Ok(())
}
