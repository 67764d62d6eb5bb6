//! Perfectly inelastic impacts of the crutch model (spec §4), by
//! `gait_core::impact` (generic over `gait_core::GaitModel`): the impact
//! map, both release candidates of §4.1, the release test, Carnot's energy
//! loss and the keep-both approach cone, with the model's [`Contact`]s and
//! `[f64; 5]` states. Impulses are `(x, y)` per contact \[N s\] (x
//! tangential forward, y normal upward).

pub use gait_core::impact::{
    ImpactMap, KEEP_BOTH_CONE_RESOLUTION_DEG, KeepBothCone, StrikeAnalysis,
};

use crate::model::{Contact, CrutchModel};

fn indices(contacts: &[Contact]) -> Vec<usize> {
    contacts.iter().map(|c| c.index()).collect()
}

/// The impact map for the contacts `contacts` closed after the impact
/// (`[M −Cᵀ; C 0][q̇⁺; Λ] = [M q̇⁻; 0]`); `None` if the system is singular.
pub fn impact(
    model: &CrutchModel,
    q: &[f64; 5],
    v_minus: &[f64; 5],
    contacts: &[Contact],
) -> Option<ImpactMap> {
    gait_core::impact::impact(model, q, v_minus, &indices(contacts)).ok()
}

/// Kinetic energy change of a velocity jump by Carnot's theorem,
/// `T⁺ − T⁻ = −½ (q̇⁺ − q̇⁻)ᵀ M (q̇⁺ − q̇⁻)` \[J\] (≤ 0).
pub fn carnot_loss(model: &CrutchModel, q: &[f64; 5], v_minus: &[f64; 5], v_plus: &[f64]) -> f64 {
    gait_core::impact::carnot_loss(model, q, v_minus, v_plus).map_or(f64::NAN, |l| -l)
}

/// Both candidates of §4.1 at a strike of `new` while `old` was closed
/// (`tol`: sign tolerance on impulses \[N s\] and velocities \[m/s\]);
/// `None` if an impact system is singular.
pub fn analyse_strike(
    model: &CrutchModel,
    q: &[f64; 5],
    v_minus: &[f64; 5],
    new: Contact,
    old: Contact,
    tol: f64,
) -> Option<StrikeAnalysis> {
    gait_core::impact::analyse_strike(model, q, v_minus, new.index(), old.index(), tol).ok()
}

/// The keep-both admissible approach cone of a strike of `new` while `old`
/// is closed, at `q` ([`KeepBothCone`]); `None` if singular.
pub fn keep_both_cone(
    model: &CrutchModel,
    q: &[f64; 5],
    new: Contact,
    old: Contact,
) -> Option<KeepBothCone> {
    gait_core::impact::keep_both_cone(model, q, new.index(), old.index()).ok()
}
