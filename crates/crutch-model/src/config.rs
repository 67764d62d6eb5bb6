//! The run configuration of the `crutch-model` command line, read from TOML
//! (`--config FILE.toml`) and printed, annotated with units, by
//! `--print-default-config`.
//!
//! Sections:
//! - `[model]`: the subject and devices, [`CrutchParameters`] (spec §1);
//! - `[gait]`: the gait style, formulation, optional prescribed speed or
//!   stride, and `[gait.bounds]`, every bound of spec §5.5 (`[lo, hi]` pairs);
//! - `[mesh]`: transcription and mesh-continuation schedule (spec §5.7);
//! - `[solver]`: interior-point options (IPOPT names, see `nlp_ipm::Options`);
//! - `[output]`: output directory and figure settings.
//!
//! Every key of the default configuration has a unit/description entry in
//! [`KEY_DOCS`] (a test checks that the table covers the tree exactly);
//! [`RunConfig::to_annotated_toml`] writes them as comments. Unknown keys are
//! rejected; [`RunConfig::validate`] checks every value and names the field
//! by its dotted path (e.g. `model.body_mass_kg`).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::params::{CrutchParameters, ParamError};

/// Errors of reading, editing and validating a [`RunConfig`].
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

impl From<ParamError> for ConfigError {
    fn from(e: ParamError) -> Self {
        let ParamError::Invalid {
            field,
            value,
            expected,
        } = e;
        ConfigError::Invalid {
            field: format!("model.{field}"),
            value: value.to_string(),
            expected: expected.to_string(),
        }
    }
}

/// Collocation scheme (converted to ocp-core's transcription by the solve).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum TranscriptionKind {
    /// Trapezoidal collocation (second order).
    Trapezoidal,
    /// Hermite–Simpson collocation with midpoints (fourth order).
    #[default]
    HermiteSimpson,
}

impl TranscriptionKind {
    /// Name as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            TranscriptionKind::Trapezoidal => "trapezoidal",
            TranscriptionKind::HermiteSimpson => "hermite-simpson",
        }
    }
}

/// Gait style (phase sequence), spec §5.1.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum StyleKind {
    /// Recommended: stance on feet → crutch strike (release feet) → swing on
    /// crutches → foot strike (release crutches).
    #[default]
    TwoPhase,
    /// With both double-support phases (keep-both impacts, `T2, T4 >= T_min`).
    FourPhase,
}

impl StyleKind {
    /// Name as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            StyleKind::TwoPhase => "two-phase",
            StyleKind::FourPhase => "four-phase",
        }
    }
}

/// How the four-phase style leaves double support at its two lift-offs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum LiftOffKind {
    /// The spec's §5.1 statement: the opening contact's whole force
    /// vanishes at the end of the double support (`λ_old = 0`), the
    /// lift-off of a continuous shoulder moment.
    #[default]
    ForceFree,
    /// The shoulder moment may step at the lift-off, as at every event: the
    /// opening contact may carry a force up to the event, and the released
    /// point must not accelerate into the floor afterwards
    /// (`ÿ_P(0⁺) ≥ 0`). Contains [`LiftOffKind::ForceFree`].
    MomentStep,
}

/// How the four-phase style enters double support at its two strikes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum TouchdownKind {
    /// Impact-free touchdown at rest (`C_new q̇⁻ = 0`, no impulse): the
    /// keep-both strikes apart from a sliver of grazing approaches (see
    /// `crate::impact::keep_both_cone`); regular for the solver.
    #[default]
    Soft,
    /// The spec's keep-both impact with impulse variables and the validity
    /// constraints `Λ_new,y ≥ 0`, `Λ_old,y ≥ 0`: nearly degenerate (the
    /// admissible approach cone is a sliver of a few degrees or empty).
    KeepBothImpact,
}

/// Assembly mode of a closed four-bar (a double support): the side of the
/// hip → crutch-tip line the shoulder is on, which is the sign of the
/// shoulder flexion ψ = σ − φ ([`crate::model::CrutchModel::assembly_side`]).
/// A closed four-bar has one pose of each mode per leg angle θ, and the mode
/// cannot change within a double support without passing ψ = 0, where
/// trunk and crutch are collinear and the four-bar is singular.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum AssemblyMode {
    /// ψ > 0: arms and crutches forward of the trunk line.
    ShoulderFlexed,
    /// ψ < 0: arms and crutches behind the trunk line.
    ShoulderExtended,
}

impl AssemblyMode {
    /// +1 (flexed) or −1 (extended), the `mode` of
    /// [`crate::model::CrutchModel::four_bar_pose`].
    pub fn sign(self) -> f64 {
        match self {
            AssemblyMode::ShoulderFlexed => 1.0,
            AssemblyMode::ShoulderExtended => -1.0,
        }
    }
    /// Name as in the configuration.
    pub fn name(self) -> &'static str {
        match self {
            AssemblyMode::ShoulderFlexed => "shoulder-flexed",
            AssemblyMode::ShoulderExtended => "shoulder-extended",
        }
    }
}

/// Dynamics formulation in collocation, spec §5.3.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum FormulationKind {
    /// Coordinate partitioning (angles as states, x, y from the contact): no drift.
    #[default]
    Partitioned,
    /// Full coordinates, index-1 form with invariants at the first node only (drifts).
    Full,
}

impl FormulationKind {
    /// Name as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            FormulationKind::Partitioned => "partitioned",
            FormulationKind::Full => "full",
        }
    }
}

/// Bounds of spec §5.5, each `[lower, upper]`. Angles in degrees in the file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Bounds {
    /// Arms + crutches angle σ \[deg\].
    pub sigma_deg: [f64; 2],
    /// Trunk angle φ \[deg\] (> 0 leaning backward).
    pub phi_deg: [f64; 2],
    /// Legs angle θ \[deg\] (> 0 feet ahead of the hip).
    pub theta_deg: [f64; 2],
    /// Hip flexion θ − φ \[deg\] (also the validity range of the hip model).
    pub hip_flexion_deg: [f64; 2],
    /// Shoulder flexion σ − φ \[deg\].
    pub shoulder_flexion_deg: [f64; 2],
    /// x of CoM1 \[m\].
    pub x_m: [f64; 2],
    /// y of CoM1 \[m\].
    pub y_m: [f64; 2],
    /// Linear velocities ẋ, ẏ [m/s].
    pub linear_velocity_m_per_s: [f64; 2],
    /// Angular velocities σ̇, φ̇, θ̇ [rad/s].
    pub angular_velocity_rad_per_s: [f64; 2],
    /// Shoulder moment τ, both shoulders [N m].
    pub tau_nm: [f64; 2],
    /// Normal contact force λ_y in body weights (m g).
    pub lambda_y_body_weights: [f64; 2],
    /// Tangential contact force λ_x in body weights (m g).
    pub lambda_x_body_weights: [f64; 2],
    /// Single-support phase durations T1, T3 \[s\].
    pub single_support_s: [f64; 2],
    /// Double-support phase durations T2, T4 (four-phase style) \[s\].
    pub double_support_s: [f64; 2],
    /// Crutch step L1 \[m\].
    pub l1_m: [f64; 2],
    /// Body/foot step L2 \[m\]; its lower bound is active at the optimum (spec §5.5 note).
    pub l2_m: [f64; 2],
}

impl Default for Bounds {
    fn default() -> Self {
        Self {
            sigma_deg: [-60.0, 60.0],
            phi_deg: [-50.0, 30.0],
            theta_deg: [-60.0, 60.0],
            hip_flexion_deg: [-30.0, 100.0],
            shoulder_flexion_deg: [-60.0, 100.0],
            x_m: [-1.5, 3.5],
            y_m: [0.6, 1.6],
            linear_velocity_m_per_s: [-5.0, 5.0],
            angular_velocity_rad_per_s: [-15.0, 15.0],
            tau_nm: [-200.0, 200.0],
            lambda_y_body_weights: [0.0, 5.0],
            lambda_x_body_weights: [-3.0, 3.0],
            single_support_s: [0.15, 2.0],
            double_support_s: [0.02, 1.0],
            l1_m: [0.2, 1.6],
            l2_m: [0.2, 1.6],
        }
    }
}

impl Bounds {
    /// All pairs with their key names, in file order.
    pub fn pairs(&self) -> [(&'static str, [f64; 2]); 16] {
        [
            ("sigma_deg", self.sigma_deg),
            ("phi_deg", self.phi_deg),
            ("theta_deg", self.theta_deg),
            ("hip_flexion_deg", self.hip_flexion_deg),
            ("shoulder_flexion_deg", self.shoulder_flexion_deg),
            ("x_m", self.x_m),
            ("y_m", self.y_m),
            ("linear_velocity_m_per_s", self.linear_velocity_m_per_s),
            (
                "angular_velocity_rad_per_s",
                self.angular_velocity_rad_per_s,
            ),
            ("tau_nm", self.tau_nm),
            ("lambda_y_body_weights", self.lambda_y_body_weights),
            ("lambda_x_body_weights", self.lambda_x_body_weights),
            ("single_support_s", self.single_support_s),
            ("double_support_s", self.double_support_s),
            ("l1_m", self.l1_m),
            ("l2_m", self.l2_m),
        ]
    }
}

/// Default assembly modes of the two double supports: shoulder flexed in
/// both, the mode of the two-phase optimum's strike poses (the crutch-strike
/// pose of the default run has ψ = 13°, the foot-strike pose ψ = 8°).
pub const DEFAULT_DOUBLE_SUPPORT_MODES: [AssemblyMode; 2] =
    [AssemblyMode::ShoulderFlexed, AssemblyMode::ShoulderFlexed];

/// Gait options: style, formulation, prescribed speed/stride, bounds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaitConfig {
    /// Phase sequence.
    pub style: StyleKind,
    /// Dynamics formulation.
    pub formulation: FormulationKind,
    /// Four-phase style: how double support is entered at the strikes.
    pub touchdown: TouchdownKind,
    /// Four-phase style: how double support is left at the lift-offs.
    pub lift_off: LiftOffKind,
    /// Four-phase soft touchdowns: allowed residual velocity of the
    /// touching-down contact, per component [m/s] (0: at rest, exact; a
    /// positive value is a relaxation for continuation studies).
    pub touchdown_speed_tolerance_m_per_s: f64,
    /// Four-phase style: the four-bar assembly mode of the first and the
    /// second double support.
    pub double_support_modes: [AssemblyMode; 2],
    /// Two-phase style: if set, also solve the contact-implicit statement
    /// (the crutch tips may carry load in stance and the feet in swing,
    /// under complementarity relaxed by this ε, dimensionless ≥ 0), from the
    /// two-phase optimum on its final mesh along ε = 1e-3, 1e-4, … down to
    /// this value; the result reports the double-support time it finds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_implicit_epsilon: Option<f64>,
    /// Four-phase style: start from this solution file of the reference
    /// implementation `benches/casadi_four_phase.py` (path relative to the
    /// working directory; read by
    /// `styles::four_phase::guess_from_reference_json`) instead of the
    /// two-phase optimum; the first solve then uses `mesh.warm_start_mu_init`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference_guess: Option<String>,
    /// If set, the average speed (L1 + L2)/(T1 + T3) is fixed to this value [m/s].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prescribed_speed_m_per_s: Option<f64>,
    /// If set, the stride L1 + L2 is fixed to this value \[m\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prescribed_stride_m: Option<f64>,
    /// Bounds of spec §5.5.
    pub bounds: Bounds,
}

impl Default for GaitConfig {
    fn default() -> Self {
        Self {
            style: StyleKind::TwoPhase,
            formulation: FormulationKind::Partitioned,
            touchdown: TouchdownKind::Soft,
            lift_off: LiftOffKind::ForceFree,
            touchdown_speed_tolerance_m_per_s: 0.0,
            double_support_modes: DEFAULT_DOUBLE_SUPPORT_MODES,
            contact_implicit_epsilon: None,
            reference_guess: None,
            prescribed_speed_m_per_s: None,
            prescribed_stride_m: None,
            bounds: Bounds::default(),
        }
    }
}

/// Transcription and mesh continuation (spec §5.7).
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
        match self.fixed_intervals {
            Some(n) => {
                let mut s: Vec<usize> =
                    std::iter::successors(Some(self.initial_intervals), |&k| Some(k * f))
                        .take_while(|&k| k < n)
                        .collect();
                s.push(n);
                s
            }
            None => std::iter::successors(Some(self.initial_intervals), |&k| Some(k * f))
                .take_while(|&k| k <= self.max_intervals)
                .collect(),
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
    /// keep a solution pinned to many bounds (the four-phase cycle) near
    /// its active set.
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

/// The complete run configuration.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunConfig {
    /// Subject and devices.
    pub model: CrutchParameters,
    /// Gait style, formulation, prescriptions and bounds.
    pub gait: GaitConfig,
    /// Transcription and mesh continuation.
    pub mesh: MeshConfig,
    /// Interior-point solver options.
    pub solver: SolverConfig,
    /// Output settings.
    pub output: OutputConfig,
}

/// Unit and description of every key of the configuration, by dotted path;
/// optional keys (absent from the default) are marked with an example value
/// written as a commented-out line by [`RunConfig::to_annotated_toml`].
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

const fn k(path: &'static str, unit: &'static str, description: &'static str) -> KeyDoc {
    KeyDoc {
        path,
        unit,
        description,
        optional_example: None,
    }
}

const fn opt(
    path: &'static str,
    unit: &'static str,
    description: &'static str,
    example: &'static str,
) -> KeyDoc {
    KeyDoc {
        path,
        unit,
        description,
        optional_example: Some(example),
    }
}

/// The unit/description table of every configuration key.
pub const KEY_DOCS: &[KeyDoc] = &[
    k(
        "model.body_mass_kg",
        "kg",
        "subject body mass M, without devices",
    ),
    k("model.height_m", "m", "subject height H"),
    k(
        "model.shoulder_height_frac",
        "1 (of H)",
        "glenohumeral joint height / H (Winter)",
    ),
    k(
        "model.hip_height_frac",
        "1 (of H)",
        "greater-trochanter height / H (Winter)",
    ),
    k(
        "model.wrist_height_frac",
        "1 (of H)",
        "wrist (ulnar styloid) height / H = handgrip height",
    ),
    k(
        "model.ankle_height_frac",
        "1 (of H)",
        "medial malleolus height / H",
    ),
    k(
        "model.arm_mass_frac",
        "1 (of M)",
        "mass of one total arm / M",
    ),
    k(
        "model.arm_com_frac",
        "1 (of arm length)",
        "arm CoM distance from the shoulder / arm length",
    ),
    k(
        "model.arm_gyration_frac",
        "1 (of arm length)",
        "arm radius of gyration about its CoM / arm length",
    ),
    k(
        "model.trunk_mass_frac",
        "1 (of M)",
        "trunk + head + neck mass / M",
    ),
    k(
        "model.trunk_com_frac",
        "1 (of trunk length)",
        "trunk CoM distance above the hip / trunk length",
    ),
    k(
        "model.trunk_gyration_frac",
        "1 (of trunk length)",
        "trunk radius of gyration / trunk length",
    ),
    k(
        "model.leg_mass_frac",
        "1 (of M)",
        "mass of one total leg incl. foot / M",
    ),
    k(
        "model.leg_com_frac",
        "1 (of leg length)",
        "leg CoM distance below the hip / leg length",
    ),
    k(
        "model.leg_gyration_frac",
        "1 (of leg length)",
        "leg radius of gyration / leg length",
    ),
    k(
        "model.crutch_mass_kg",
        "kg",
        "mass of one forearm crutch (uniform rod grip -> tip)",
    ),
    k(
        "model.crutch_shortening_m",
        "m",
        "crutch shortening Delta = l2s + l3 - l1 (flexed elbow); must be > 0",
    ),
    k(
        "model.kafo_mass_kg",
        "kg",
        "mass of one KAFO (uniform rod hip -> sole)",
    ),
    k(
        "model.n_hip",
        "1",
        "number of hips in parallel = scale of the passive hip moment (0 = off)",
    ),
    k(
        "model.hip_a1",
        "1",
        "Riener & Edrich constant of the flexion exponential",
    ),
    k(
        "model.hip_k1",
        "1/deg",
        "Riener & Edrich knee coefficient of the flexion exponential",
    ),
    k(
        "model.hip_b1",
        "1/deg",
        "Riener & Edrich hip coefficient of the flexion exponential",
    ),
    k(
        "model.hip_a2",
        "1",
        "Riener & Edrich constant of the extension exponential",
    ),
    k(
        "model.hip_k2",
        "1/deg",
        "Riener & Edrich knee coefficient of the extension exponential",
    ),
    k(
        "model.hip_b2",
        "1/deg",
        "Riener & Edrich hip coefficient of the extension exponential",
    ),
    k("model.hip_c", "N m", "Riener & Edrich constant term"),
    k(
        "model.knee_angle_deg",
        "deg",
        "knee flexion of the locked KAFO (0 = fully extended)",
    ),
    k(
        "model.hip_damping_nms_per_rad",
        "N m s/rad",
        "optional viscous hip damping c_H (addition; 0 = none)",
    ),
    k(
        "model.gravity_m_per_s2",
        "m/s^2",
        "gravitational acceleration g",
    ),
    k(
        "model.friction_coefficient",
        "1",
        "Coulomb friction coefficient mu of tips and feet",
    ),
    k(
        "gait.style",
        "-",
        "phase sequence: \"two-phase\" (recommended) or \"four-phase\" (with double support)",
    ),
    k(
        "gait.formulation",
        "-",
        "dynamics: \"partitioned\" (coordinate partitioning, default) or \"full\" (index-1, drifts)",
    ),
    k(
        "gait.touchdown",
        "-",
        "four-phase strikes: \"soft\" (touchdown at rest, default) or \"keep-both-impact\" (spec form; almost no feasible interior)",
    ),
    k(
        "gait.lift_off",
        "-",
        "four-phase lift-offs: \"force-free\" (spec: the opening contact's force vanishes, default) or \"moment-step\" (the shoulder moment may step; the released point must not accelerate into the floor)",
    ),
    k(
        "gait.touchdown_speed_tolerance_m_per_s",
        "m/s",
        "four-phase soft touchdowns: allowed residual contact velocity per component (0 = at rest; > 0 relaxes, for continuation)",
    ),
    k(
        "gait.double_support_modes",
        "-",
        "four-phase: four-bar assembly mode of the 1st and 2nd double support, \"shoulder-flexed\" (arms forward of the trunk line) or \"shoulder-extended\"",
    ),
    opt(
        "gait.contact_implicit_epsilon",
        "-",
        "two-phase: also solve the contact-implicit statement (tips may carry load in stance, feet in swing; complementarity relaxed by this ε) from the optimum, and report the double support it finds; omit for the spec's statement",
        "0.000001",
    ),
    opt(
        "gait.reference_guess",
        "-",
        "four-phase: start from this solution file of benches/casadi_four_phase.py (a relative path is relative to the config file's directory) instead of the two-phase optimum",
        "\"benches/results/casadi_four_phase_solution_gap-td-cold_moment-step_fe_N10x5_refined_N80x20.json\"",
    ),
    opt(
        "gait.prescribed_speed_m_per_s",
        "m/s",
        "fix the average speed (L1+L2)/(T1+T3); omit to predict it",
        "0.99",
    ),
    opt(
        "gait.prescribed_stride_m",
        "m",
        "fix the stride L1+L2; omit to predict it",
        "2.01",
    ),
    k(
        "gait.bounds.sigma_deg",
        "deg",
        "[lo, hi] arms + crutches angle sigma",
    ),
    k(
        "gait.bounds.phi_deg",
        "deg",
        "[lo, hi] trunk angle phi (> 0 leaning backward)",
    ),
    k(
        "gait.bounds.theta_deg",
        "deg",
        "[lo, hi] legs angle theta (> 0 feet ahead of the hip)",
    ),
    k(
        "gait.bounds.hip_flexion_deg",
        "deg",
        "[lo, hi] hip flexion theta - phi (validity range of the hip model)",
    ),
    k(
        "gait.bounds.shoulder_flexion_deg",
        "deg",
        "[lo, hi] shoulder flexion sigma - phi",
    ),
    k(
        "gait.bounds.x_m",
        "m",
        "[lo, hi] x of the arms + crutches CoM",
    ),
    k(
        "gait.bounds.y_m",
        "m",
        "[lo, hi] y of the arms + crutches CoM",
    ),
    k(
        "gait.bounds.linear_velocity_m_per_s",
        "m/s",
        "[lo, hi] xdot, ydot",
    ),
    k(
        "gait.bounds.angular_velocity_rad_per_s",
        "rad/s",
        "[lo, hi] sigmadot, phidot, thetadot",
    ),
    k(
        "gait.bounds.tau_nm",
        "N m",
        "[lo, hi] shoulder moment tau (both shoulders)",
    ),
    k(
        "gait.bounds.lambda_y_body_weights",
        "m g",
        "[lo, hi] normal contact force, in body weights",
    ),
    k(
        "gait.bounds.lambda_x_body_weights",
        "m g",
        "[lo, hi] tangential contact force, in body weights",
    ),
    k(
        "gait.bounds.single_support_s",
        "s",
        "[lo, hi] durations T1 (on feet) and T3 (on crutches)",
    ),
    k(
        "gait.bounds.double_support_s",
        "s",
        "[lo, hi] durations T2, T4 (four-phase style only)",
    ),
    k("gait.bounds.l1_m", "m", "[lo, hi] crutch step L1"),
    k(
        "gait.bounds.l2_m",
        "m",
        "[lo, hi] foot step L2 (lower bound active at the optimum: swing-through, not swing-to)",
    ),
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
    opt(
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

/// The [`KeyDoc`] of a dotted path, if any.
pub fn key_doc(path: &str) -> Option<&'static KeyDoc> {
    KEY_DOCS.iter().find(|d| d.path == path)
}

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

fn invalid(field: &str, value: impl ToString, expected: impl ToString) -> ConfigError {
    ConfigError::Invalid {
        field: field.to_string(),
        value: value.to_string(),
        expected: expected.to_string(),
    }
}

/// Largest number of mesh intervals per phase (`--nodes`, `mesh.*_intervals`):
/// the default run converges at 160; 2000 already takes minutes per solve.
pub const MAX_INTERVALS: usize = 2000;
/// Largest number of stick figures (`output.stick_frames`); more pile up
/// into an unreadable figure.
pub const MAX_STICK_FRAMES: usize = 200;
/// Largest resampling density (`output.resample_points_per_phase`).
pub const MAX_RESAMPLE_POINTS: usize = 10_000;

/// serde reads a `[f64; 2]` from the first two elements of a longer array
/// and ignores the rest, so the length of every `[gait.bounds]` entry is
/// checked on the TOML tree.
fn check_bound_lengths(tree: &toml::Value) -> Result<(), ConfigError> {
    let Some(bounds) = tree
        .get("gait")
        .and_then(|g| g.get("bounds"))
        .and_then(|b| b.as_table())
    else {
        return Ok(());
    };
    for (key, v) in bounds {
        if let Some(a) = v.as_array()
            && a.len() != 2
        {
            return Err(invalid(
                &format!("gait.bounds.{key}"),
                v.to_string(),
                format!("a pair [lower, upper] of 2 numbers, not {}", a.len()),
            ));
        }
    }
    Ok(())
}

impl RunConfig {
    /// Parses TOML text (unknown keys are an error) and validates it.
    pub fn from_toml_str(s: &str) -> Result<Self, ConfigError> {
        let parse_error = |e: toml::de::Error| ConfigError::Parse {
            origin: None,
            message: e.to_string(),
        };
        // the lengths first: serde's own message for a short array does not
        // give the key's full path
        check_bound_lengths(&toml::from_str::<toml::Value>(s).map_err(parse_error)?)?;
        let c: RunConfig = toml::from_str(s).map_err(parse_error)?;
        c.validate()?;
        Ok(c)
    }

    /// Reads, parses and validates a TOML file. Relative paths in it
    /// (`gait.reference_guess`, `output.dir`) are taken relative to the
    /// file's directory, so a config runs the same from any working
    /// directory.
    pub fn from_file(path: &Path) -> Result<Self, ConfigError> {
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
        if let Some(g) = &c.gait.reference_guess
            && Path::new(g).is_relative()
        {
            c.gait.reference_guess = Some(base.join(g).to_string_lossy().into_owned());
        }
        // only a directory the file names; the default stays relative to the
        // working directory
        let names_dir = toml::from_str::<toml::Value>(&s)
            .ok()
            .is_some_and(|t| t.get("output").and_then(|o| o.get("dir")).is_some());
        if names_dir && c.output.dir.is_relative() {
            c.output.dir = base.join(&c.output.dir);
        }
        Ok(c)
    }

    /// Checks the input files the configuration names, before any solve:
    /// `gait.reference_guess` must be a readable JSON file (whether it fits
    /// the problem is checked when the problem is built, also before
    /// solving).
    pub fn check_input_files(&self) -> Result<(), ConfigError> {
        if let Some(path) = &self.gait.reference_guess {
            let text = std::fs::read_to_string(path).map_err(|e| {
                invalid(
                    "gait.reference_guess",
                    format!("\"{path}\""),
                    format!("a readable solution file ({e})"),
                )
            })?;
            serde_json::from_str::<serde_json::Value>(&text).map_err(|e| {
                invalid(
                    "gait.reference_guess",
                    format!("\"{path}\""),
                    format!("a JSON solution file of benches/casadi_four_phase.py ({e})"),
                )
            })?;
        }
        Ok(())
    }

    /// Checks every value; the error names the key by its dotted path.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.model.validate()?;
        let g = &self.gait;
        let tol = g.touchdown_speed_tolerance_m_per_s;
        if !(tol.is_finite() && tol >= 0.0) {
            return Err(invalid(
                "gait.touchdown_speed_tolerance_m_per_s",
                tol.to_string(),
                "a non-negative speed in m/s",
            ));
        }
        for (name, [lo, hi]) in g.bounds.pairs() {
            let field = format!("gait.bounds.{name}");
            if !(lo.is_finite() && hi.is_finite()) {
                return Err(invalid(&field, format!("[{lo}, {hi}]"), "finite bounds"));
            }
            if lo > hi {
                return Err(invalid(
                    &field,
                    format!("[{lo}, {hi}]"),
                    "lower bound <= upper bound",
                ));
            }
        }
        let b = &g.bounds;
        for (name, pair) in [
            ("single_support_s", b.single_support_s),
            ("double_support_s", b.double_support_s),
        ] {
            if pair[0] <= 0.0 {
                return Err(invalid(
                    &format!("gait.bounds.{name}"),
                    format!("[{}, {}]", pair[0], pair[1]),
                    "a positive lower bound on the phase duration (zero-length phases are degenerate, spec §5.1)",
                ));
            }
        }
        if b.lambda_y_body_weights[0] < 0.0 {
            return Err(invalid(
                "gait.bounds.lambda_y_body_weights",
                format!(
                    "[{}, {}]",
                    b.lambda_y_body_weights[0], b.lambda_y_body_weights[1]
                ),
                "a lower bound >= 0 (unilateral contact: the floor cannot pull)",
            ));
        }
        for (name, pair) in [("l1_m", b.l1_m), ("l2_m", b.l2_m)] {
            if pair[0] < 0.0 {
                return Err(invalid(
                    &format!("gait.bounds.{name}"),
                    format!("[{}, {}]", pair[0], pair[1]),
                    "a non-negative lower bound on the step length",
                ));
            }
        }
        if let Some(e) = g.contact_implicit_epsilon {
            if !(e.is_finite() && e >= 0.0) {
                return Err(invalid(
                    "gait.contact_implicit_epsilon",
                    e,
                    "a non-negative complementarity relaxation",
                ));
            }
            if g.style != StyleKind::TwoPhase || g.formulation != FormulationKind::Partitioned {
                return Err(invalid(
                    "gait.contact_implicit_epsilon",
                    e,
                    "used with style \"two-phase\" and formulation \"partitioned\" only",
                ));
            }
        }
        if let Some(path) = &g.reference_guess
            && g.style != StyleKind::FourPhase
        {
            return Err(invalid(
                "gait.reference_guess",
                path,
                "used with style \"four-phase\" only",
            ));
        }
        if let Some(v) = g.prescribed_speed_m_per_s
            && !(v.is_finite() && v > 0.0)
        {
            return Err(invalid(
                "gait.prescribed_speed_m_per_s",
                v,
                "a positive speed in m/s",
            ));
        }
        if let Some(v) = g.prescribed_stride_m {
            let (lo, hi) = (b.l1_m[0] + b.l2_m[0], b.l1_m[1] + b.l2_m[1]);
            if !(v.is_finite() && v >= lo && v <= hi) {
                return Err(invalid(
                    "gait.prescribed_stride_m",
                    v,
                    format!("a stride within the step-length bounds, [{lo}, {hi}] m"),
                ));
            }
        }
        let m = &self.mesh;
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
        let s = &self.solver;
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
        let o = &self.output;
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

    /// The configuration as a TOML tree.
    pub fn to_toml_value(&self) -> toml::Value {
        toml::Value::try_from(self).expect("RunConfig is always representable in TOML")
    }

    /// The configuration as TOML, every key preceded by a comment with its
    /// unit and description from [`KEY_DOCS`]; optional keys that are unset
    /// are written as commented-out examples. [`RunConfig::from_toml_str`]
    /// accepts the output unchanged.
    pub fn to_annotated_toml(&self) -> String {
        let plain = toml::to_string(self).expect("RunConfig is always representable in TOML");
        let mut out = String::from(
            "# crutch-model run configuration (print with --print-default-config,\n\
             # read with --config FILE.toml). Units in [brackets]; angles in degrees.\n",
        );
        let mut section = String::new();
        let mut present: Vec<String> = Vec::new();
        let flush_optional = |section: &str, present: &[String], out: &mut String| {
            for d in KEY_DOCS.iter().filter(|d| d.optional_example.is_some()) {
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
                if let Some(d) = key_doc(&path) {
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
    /// validated. Optional keys of [`KEY_DOCS`] may be set when absent.
    pub fn with_value(&self, path: &str, value: f64) -> Result<RunConfig, ConfigError> {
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
                        let example = key_doc(path).and_then(|d| d.optional_example);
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

    /// Reads the numeric value at a dotted path (see [`RunConfig::with_value`]).
    pub fn value_at(&self, path: &str) -> Option<f64> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_docs_cover_every_key_exactly() {
        let tree = RunConfig::default().to_toml_value();
        let leaves = leaf_paths(&tree);
        for p in &leaves {
            assert!(
                key_doc(p).is_some(),
                "config key `{p}` has no unit/description in KEY_DOCS"
            );
        }
        for d in KEY_DOCS {
            let present = leaves.iter().any(|p| p == d.path);
            match d.optional_example {
                None => assert!(
                    present,
                    "KEY_DOCS entry `{}` is not a key of the default config",
                    d.path
                ),
                Some(ex) => {
                    assert!(!present, "optional `{}` is present in the default", d.path);
                    // the example must be accepted at that key
                    if let Ok(v) = ex.parse::<f64>() {
                        RunConfig::default().with_value(d.path, v).unwrap();
                    } else {
                        // a string key (the four-phase style's reference guess)
                        let (section, key) = d.path.rsplit_once('.').unwrap();
                        let text = format!("[{section}]\nstyle = \"four-phase\"\n{key} = {ex}\n");
                        RunConfig::from_toml_str(&text).unwrap();
                    }
                }
            }
        }
        let mut seen = std::collections::HashSet::new();
        for d in KEY_DOCS {
            assert!(seen.insert(d.path), "duplicate KEY_DOCS entry {}", d.path);
        }
    }

    #[test]
    fn annotated_default_round_trips_and_documents_every_key() {
        let c = RunConfig::default();
        let text = c.to_annotated_toml();
        assert_eq!(RunConfig::from_toml_str(&text).unwrap(), c);
        // every present key is preceded by its comment
        let lines: Vec<&str> = text.lines().collect();
        let mut keyed = 0;
        for (i, l) in lines.iter().enumerate() {
            if !l.starts_with('#') && l.contains(" = ") {
                keyed += 1;
                assert!(
                    i > 0 && lines[i - 1].starts_with("# ["),
                    "key line without unit comment: {l}"
                );
            }
        }
        assert_eq!(keyed, leaf_paths(&c.to_toml_value()).len());
        assert!(text.contains("# prescribed_speed_m_per_s = 0.99"));
        // a non-default config with the optional keys set also round-trips
        let mut c2 = c.clone();
        c2.gait.prescribed_speed_m_per_s = Some(0.8);
        c2.mesh.fixed_intervals = Some(30);
        c2.gait.style = StyleKind::FourPhase;
        c2.mesh.transcription = TranscriptionKind::Trapezoidal;
        assert_eq!(
            RunConfig::from_toml_str(&c2.to_annotated_toml()).unwrap(),
            c2
        );
    }

    #[test]
    fn bad_configs_name_the_field() {
        let e = RunConfig::from_toml_str("[model]\nbody_mass_kg = -3.0\n").unwrap_err();
        assert!(e.to_string().contains("model.body_mass_kg"), "{e}");
        let e = RunConfig::from_toml_str("[model]\nbody_mas_kg = 70.0\n").unwrap_err();
        assert!(e.to_string().contains("body_mas_kg"), "{e}");
        let e = RunConfig::from_toml_str("[gait.bounds]\nl2_m = [0.5, 0.1]\n").unwrap_err();
        assert!(e.to_string().contains("gait.bounds.l2_m"), "{e}");
        let e = RunConfig::from_toml_str("[gait]\nstyle = \"hop\"\n").unwrap_err();
        assert!(e.to_string().contains("hop"), "{e}");
        let e = RunConfig::from_toml_str("[mesh]\ninitial_intervals = 1\n").unwrap_err();
        assert!(e.to_string().contains("mesh.initial_intervals"), "{e}");
        let e = RunConfig::from_toml_str("[gait]\nprescribed_stride_m = 9.0\n").unwrap_err();
        assert!(e.to_string().contains("gait.prescribed_stride_m"), "{e}");
        let e =
            RunConfig::from_toml_str("[gait.bounds]\nsingle_support_s = [0.0, 2.0]\n").unwrap_err();
        assert!(e.to_string().contains("single_support_s"), "{e}");
        let e = RunConfig::from_toml_str("[gait]\ncontact_implicit_epsilon = -1e-6\n").unwrap_err();
        assert!(
            e.to_string().contains("gait.contact_implicit_epsilon"),
            "{e}"
        );
        let e = RunConfig::from_toml_str(
            "[gait]\nstyle = \"four-phase\"\ncontact_implicit_epsilon = 1e-6\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("two-phase"), "{e}");
        let e = RunConfig::from_toml_str(
            "[gait]\ndouble_support_modes = [\"shoulder-flexed\", \"bent\"]\n",
        )
        .unwrap_err();
        assert!(e.to_string().contains("bent"), "{e}");
        let e = RunConfig::from_toml_str("[gait]\nreference_guess = \"x.json\"\n").unwrap_err();
        assert!(e.to_string().contains("gait.reference_guess"), "{e}");
        let e = RunConfig::from_toml_str("[gait]\nlift_off = \"jump\"\n").unwrap_err();
        assert!(e.to_string().contains("jump"), "{e}");
        let c = RunConfig::from_toml_str("[gait]\nlift_off = \"moment-step\"\n").unwrap();
        assert_eq!(c.gait.lift_off, LiftOffKind::MomentStep);
        let c = RunConfig::from_toml_str("[gait]\ncontact_implicit_epsilon = 1e-6\n").unwrap();
        assert_eq!(c.gait.contact_implicit_epsilon, Some(1e-6));
    }

    #[test]
    fn dotted_paths_set_numeric_keys() {
        let c = RunConfig::default();
        let c2 = c.with_value("model.body_mass_kg", 80.0).unwrap();
        assert_eq!(c2.model.body_mass_kg, 80.0);
        let c3 = c.with_value("gait.bounds.l2_m.0", 0.35).unwrap();
        assert_eq!(c3.gait.bounds.l2_m, [0.35, 1.6]);
        assert_eq!(c3.value_at("gait.bounds.l2_m.0"), Some(0.35));
        let c4 = c.with_value("mesh.initial_intervals", 10.0).unwrap();
        assert_eq!(c4.mesh.initial_intervals, 10);
        let c5 = c.with_value("gait.prescribed_speed_m_per_s", 0.7).unwrap();
        assert_eq!(c5.gait.prescribed_speed_m_per_s, Some(0.7));
        assert!(matches!(
            c.with_value("model.nope", 1.0),
            Err(ConfigError::BadPath { .. })
        ));
        assert!(matches!(
            c.with_value("gait.style", 1.0),
            Err(ConfigError::BadPath { .. })
        ));
        assert!(c.with_value("mesh.initial_intervals", 10.5).is_err());
        let e = c.with_value("model.body_mass_kg", -1.0).unwrap_err();
        assert!(e.to_string().contains("model.body_mass_kg"), "{e}");
    }

    #[test]
    fn mesh_schedule() {
        let m = MeshConfig::default();
        assert_eq!(m.schedule(), vec![20, 40, 80, 160]);
        let m = MeshConfig {
            fixed_intervals: Some(50),
            ..Default::default()
        };
        assert_eq!(m.schedule(), vec![20, 40, 50]);
        let m = MeshConfig {
            fixed_intervals: Some(10),
            ..Default::default()
        };
        assert_eq!(m.schedule(), vec![10]);
    }
}
