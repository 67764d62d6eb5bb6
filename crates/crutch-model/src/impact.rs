//! Perfectly inelastic impacts (spec §4): the impact map, both release
//! candidates of §4.1, the release test and Carnot's energy loss.
//!
//! At a strike the configuration is continuous and the velocities jump:
//! `M(q)(q̇⁺ − q̇⁻) = Cᵀ Λ`, `C q̇⁺ = 0`, with `C` the stacked Jacobian of the
//! contacts that are active after the impact and `Λ` their impulses [N s]
//! (x tangential forward, y normal upward).

use num_dual::DualNum;
use serde::{Deserialize, Serialize};

use crate::linalg::solve_dense;
use crate::model::{Contact, CrutchModel};

/// Result of one impact map.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImpactMap {
    /// Contacts active after the impact, in the order of `impulse`.
    pub contacts: Vec<Contact>,
    /// Post-impact velocities q̇⁺.
    pub v_plus: [f64; 5],
    /// Impulses Λ, 2 per contact (x, y) [N s].
    pub impulse: Vec<f64>,
    /// Kinetic energy change T⁺ − T⁻ = −½ Δq̇ᵀ M Δq̇ \[J\] (≤ 0).
    pub energy_change: f64,
}

/// Solve the impact map `[M −Cᵀ; C 0][q̇⁺; Λ] = [M q̇⁻; 0]` (7×7 or 9×9),
/// generic over the number type. Returns `(q̇⁺, Λ)` or `None` if singular.
pub fn impact_velocities<D: DualNum<Primitive = f64> + Copy>(
    model: &CrutchModel,
    q: &[D; 5],
    v_minus: &[D; 5],
    contacts: &[Contact],
) -> Option<([D; 5], Vec<D>)> {
    let nc = 2 * contacts.len();
    let n = 5 + nc;
    let m = model.mass_matrix(q);
    let mut a = vec![D::zero(); n * n];
    let mut b = vec![D::zero(); n];
    for i in 0..5 {
        let mut s = D::zero();
        for j in 0..5 {
            a[i * n + j] = m[i][j];
            s += m[i][j] * v_minus[j];
        }
        b[i] = s;
    }
    for (ci, &c) in contacts.iter().enumerate() {
        let cj = model.contact_jacobian(c, q);
        for r in 0..2 {
            let row = 5 + 2 * ci + r;
            for j in 0..5 {
                a[row * n + j] = cj[r][j];
                a[j * n + row] = -cj[r][j];
            }
        }
    }
    solve_dense(n, &mut a, &mut b)?;
    let mut v = [D::zero(); 5];
    v.copy_from_slice(&b[..5]);
    Some((v, b[5..].to_vec()))
}

/// Kinetic energy change of a velocity jump by Carnot's theorem,
/// `−½ (q̇⁺ − q̇⁻)ᵀ M (q̇⁺ − q̇⁻)` \[J\].
pub fn carnot_loss(
    model: &CrutchModel,
    q: &[f64; 5],
    v_minus: &[f64; 5],
    v_plus: &[f64; 5],
) -> f64 {
    let m = model.mass_matrix(q);
    let dv: Vec<f64> = (0..5).map(|i| v_plus[i] - v_minus[i]).collect();
    let mut s = 0.0;
    for i in 0..5 {
        for j in 0..5 {
            s += dv[i] * m[i][j] * dv[j];
        }
    }
    -0.5 * s
}

/// The impact map for a contact set (f64), with the energy change.
pub fn impact(
    model: &CrutchModel,
    q: &[f64; 5],
    v_minus: &[f64; 5],
    contacts: &[Contact],
) -> Option<ImpactMap> {
    let (v_plus, impulse) = impact_velocities(model, q, v_minus, contacts)?;
    Some(ImpactMap {
        contacts: contacts.to_vec(),
        energy_change: model.kinetic_energy(q, &v_plus) - model.kinetic_energy(q, v_minus),
        v_plus,
        impulse,
    })
}

/// Both candidates of §4.1 at a strike of `new` while `old` was in contact,
/// and which of them is consistent.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StrikeAnalysis {
    /// The striking contact.
    pub new: Contact,
    /// The contact that was closed before the impact.
    pub old: Contact,
    /// Candidate 1, keep both contacts (`[C_new; C_old]`).
    pub keep_both: ImpactMap,
    /// Normal impulse on the new contact under keep-both [N s].
    pub keep_both_new_normal_impulse: f64,
    /// Normal impulse on the old contact under keep-both [N s] (negative ⇒ inconsistent).
    pub keep_both_old_normal_impulse: f64,
    /// Candidate 1 consistent: both normal impulses ≥ 0.
    pub keep_both_consistent: bool,
    /// Candidate 2, release the old contact (`C_new` only).
    pub release: ImpactMap,
    /// Normal impulse on the new contact under release [N s].
    pub release_new_normal_impulse: f64,
    /// Post-impact normal velocity of the old contact under release [m/s].
    pub release_old_normal_velocity: f64,
    /// Candidate 2 consistent: new normal impulse ≥ 0 and old contact separates.
    pub release_consistent: bool,
    /// |Λ_x| / Λ_y of the new contact under release (impulse friction ratio).
    pub release_friction_ratio: f64,
}

impl StrikeAnalysis {
    /// True if exactly the release candidate is consistent (a direct
    /// stance ↔ swing transition, the paper's finding).
    pub fn is_direct_transition(&self) -> bool {
        self.release_consistent && !self.keep_both_consistent
    }
}

/// Evaluate both release candidates at a strike (spec §4.1). `tol` is the
/// sign tolerance on impulses [N s] and velocities [m/s] (use 0 for the
/// strict test; a small positive value accepts round-off at a bound).
/// Returns `None` if an impact system is singular.
pub fn analyse_strike(
    model: &CrutchModel,
    q: &[f64; 5],
    v_minus: &[f64; 5],
    new: Contact,
    old: Contact,
    tol: f64,
) -> Option<StrikeAnalysis> {
    let keep_both = impact(model, q, v_minus, &[new, old])?;
    let release = impact(model, q, v_minus, &[new])?;
    let kb_new = keep_both.impulse[1];
    let kb_old = keep_both.impulse[3];
    let rel_new = release.impulse[1];
    let old_vel = model.contact_velocity(old, q, &release.v_plus)[1];
    Some(StrikeAnalysis {
        new,
        old,
        keep_both_new_normal_impulse: kb_new,
        keep_both_old_normal_impulse: kb_old,
        keep_both_consistent: kb_new >= -tol && kb_old >= -tol,
        release_new_normal_impulse: rel_new,
        release_old_normal_velocity: old_vel,
        release_consistent: rel_new >= -tol && old_vel >= -tol,
        release_friction_ratio: release.impulse[0].abs() / rel_new.abs().max(1e-300),
        keep_both,
        release,
    })
}

/// The keep-both admissible approach cone at a configuration (§4.1,
/// candidate 1): the directions of the striking contact's pre-impact
/// velocity `w = C_new q̇⁻` for which the keep-both impact is consistent.
///
/// With the old contact at rest (`C_old q̇⁻ = 0`) the keep-both impulses
/// are linear in `w`: `Λ = −(C M⁻¹ Cᵀ)⁻¹ [w; 0]`, so the normal impulses are
/// `Λ_new,y = a·w` and `Λ_old,y = b·w` [N s per m/s]. The consistent and
/// approaching directions are `{w : a·w ≥ 0, b·w ≥ 0, w_y ≤ 0}`, a cone
/// through the origin. When it is empty (width 0), the only keep-both
/// consistent strike at this configuration is one with `w = 0`: an
/// impact-free touchdown at rest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KeepBothCone {
    /// `a`: new-contact normal impulse per unit approach velocity [N s/(m/s)].
    pub new_normal_per_velocity: [f64; 2],
    /// `b`: old-contact normal impulse per unit approach velocity [N s/(m/s)].
    pub old_normal_per_velocity: [f64; 2],
    /// Angular width of the admissible cone \[deg\] (0: only `w = 0`),
    /// resolved to [`KEEP_BOTH_CONE_RESOLUTION_DEG`].
    pub width_deg: f64,
    /// Admissible direction range `[from, to]` \[deg\] (0° = forward,
    /// −90° = straight down), if the cone is not empty.
    pub range_deg: Option<[f64; 2]>,
}

/// Angular resolution of [`keep_both_cone`] \[deg\].
pub const KEEP_BOTH_CONE_RESOLUTION_DEG: f64 = 0.01;

/// The keep-both admissible approach cone of a strike of `new` while `old`
/// is closed, at configuration `q` ([`KeepBothCone`]). `None` if the impact
/// system is singular.
pub fn keep_both_cone(
    model: &CrutchModel,
    q: &[f64; 5],
    new: Contact,
    old: Contact,
) -> Option<KeepBothCone> {
    let m = model.mass_matrix(q);
    let cn = model.contact_jacobian(new, q);
    let co = model.contact_jacobian(old, q);
    let c: [[f64; 5]; 4] = [cn[0], cn[1], co[0], co[1]];
    // M⁻¹ Cᵀ, column by column
    let mut minv_ct = [[0.0; 4]; 5];
    for k in 0..4 {
        let mut a: Vec<f64> = m.iter().flatten().copied().collect();
        let mut b: Vec<f64> = (0..5).map(|j| c[k][j]).collect();
        solve_dense(5, &mut a, &mut b)?;
        for j in 0..5 {
            minv_ct[j][k] = b[j];
        }
    }
    let mut amat = vec![0.0; 16];
    for i in 0..4 {
        for k in 0..4 {
            amat[i * 4 + k] = (0..5).map(|j| c[i][j] * minv_ct[j][k]).sum();
        }
    }
    // Λ for w = e_x and w = e_y
    let mut lam = [[0.0; 4]; 2];
    for (d, l) in lam.iter_mut().enumerate() {
        let mut a = amat.clone();
        let mut b = vec![0.0; 4];
        b[d] = -1.0;
        solve_dense(4, &mut a, &mut b)?;
        l.copy_from_slice(&b);
    }
    let a = [lam[0][1], lam[1][1]];
    let b = [lam[0][3], lam[1][3]];
    let steps = (180.0 / KEEP_BOTH_CONE_RESOLUTION_DEG).round() as usize;
    let mut first: Option<f64> = None;
    let mut last: Option<f64> = None;
    let mut count = 0usize;
    // the lower half-plane, −180° … 0°, inclusive
    for k in 0..=steps {
        let deg = -180.0 + k as f64 * KEEP_BOTH_CONE_RESOLUTION_DEG;
        let (s, cs) = deg.to_radians().sin_cos();
        let ok = a[0] * cs + a[1] * s >= 0.0 && b[0] * cs + b[1] * s >= 0.0;
        if ok {
            first.get_or_insert(deg);
            last = Some(deg);
            count += 1;
        }
    }
    Some(KeepBothCone {
        new_normal_per_velocity: a,
        old_normal_per_velocity: b,
        width_deg: count.saturating_sub(1) as f64 * KEEP_BOTH_CONE_RESOLUTION_DEG,
        range_deg: first.zip(last).map(|(f, l)| [f, l]),
    })
}
