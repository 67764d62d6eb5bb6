//! # gaitopt
//!
//! Predictive simulation of human and assisted gait by optimal control.
//! This root crate re-exports the workspace crates and owns the top-level
//! `examples/` (classic optimal-control problems) and `tests/`.

pub use autodiff_dyn;
pub use crutch_model;
pub use gait_core;
pub use nlp_ipm;
pub use ocp_core;
