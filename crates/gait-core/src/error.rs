//! Errors of gait-core: every variant names the offending field and value.

/// Invalid gait statements, model descriptions or solver failures.
#[derive(Debug, thiserror::Error)]
pub enum GaitError {
    /// A numeric field is out of its valid range.
    #[error("`{field}` = {value} is invalid: expected {expected}")]
    InvalidValue {
        /// The field, e.g. `phases[0].duration.lower`.
        field: String,
        /// The offending value.
        value: f64,
        /// What was expected.
        expected: String,
    },
    /// A name (contact, actuator, phase) does not refer to anything.
    #[error("`{field}` = '{name}' is unknown: {reason}")]
    UnknownName {
        /// The field.
        field: String,
        /// The offending name.
        name: String,
        /// What is known instead.
        reason: String,
    },
    /// A structural inconsistency (lengths, sequences, permutations).
    #[error("`{field}`: {reason}")]
    Inconsistent {
        /// The field.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// The model's mechanics failed (singular mass matrix, bad lengths).
    #[error("model: {0}")]
    Model(#[from] autodiff_dyn::Error),
    /// Writing an output file failed.
    #[error("writing `{path}`: {reason}")]
    Output {
        /// The file.
        path: String,
        /// The I/O error.
        reason: String,
    },
    /// The OCP layer rejected the problem or failed.
    #[error("ocp: {0}")]
    Ocp(#[from] ocp_core::OcpError),
}

/// Result alias.
pub type Result<T> = std::result::Result<T, GaitError>;

pub(crate) fn invalid(field: impl Into<String>, value: f64, expected: &str) -> GaitError {
    GaitError::InvalidValue {
        field: field.into(),
        value,
        expected: expected.into(),
    }
}
