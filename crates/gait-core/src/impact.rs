//! Perfectly inelastic impacts at a strike, for any [`GaitModel`]: the
//! impact map of a contact set, both candidates of a strike (keep both
//! contacts, or release the old one), their consistency tests, Carnot's
//! energy loss, and the keep-both admissible approach cone.
//!
//! At a strike the configuration `q` is continuous and the velocities jump:
//! `M(q)(q̇⁺ − q̇⁻) = Cᵀ Λ`, `C q̇⁺ = 0`, with `C` the stacked Jacobian of the
//! contacts closed after the impact and `Λ` their impulses \[N s\] (world
//! axes: `x` tangential forward, `y` normal upward, on the model by the
//! ground). The candidates' consistency is the complementarity
//! `Λ_n ≥ 0 ⟂ v_n⁺ ≥ 0` of each contact (see
//! `autodiff_dyn::planar::PlanarModel::separation_velocities`).
//!
//! Everything here is f64 post-analysis of a solution; the strike that an
//! OCP differentiates is [`crate::stance::strike_residual`].

use crate::error::{Result, invalid};
use crate::model::GaitModel;
use crate::stance::solve_impact_set;
use autodiff_dyn::planar::solve_dense_in_place;
use serde::{Deserialize, Serialize};

/// The impact map of one contact set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImpactMap {
    /// Contacts closed after the impact (model indices), in the order of
    /// `impulse`.
    pub contacts: Vec<usize>,
    /// Post-impact velocities `q̇⁺` (length `n`).
    pub qd_plus: Vec<f64>,
    /// Impulses `Λ`, `(x, y)` per contact \[N s\].
    pub impulse: Vec<f64>,
    /// Kinetic energy change `T⁺ − T⁻` \[J\] (≤ 0; minus the Carnot loss).
    pub energy_change: f64,
}

/// Solve the impact map `[M −Cᵀ; C 0][q̇⁺; Λ] = [M q̇⁻; 0]` for the contacts
/// `contacts` closed after the impact.
pub fn impact<M: GaitModel>(
    model: &M,
    q: &[f64],
    qd_minus: &[f64],
    contacts: &[usize],
) -> Result<ImpactMap> {
    let (qd_plus, impulse) = solve_impact_set(model, contacts, q, qd_minus)?;
    let (t_minus, _) = model.energy(q, qd_minus)?;
    let (t_plus, _) = model.energy(q, &qd_plus)?;
    Ok(ImpactMap {
        contacts: contacts.to_vec(),
        energy_change: t_plus - t_minus,
        qd_plus,
        impulse,
    })
}

/// Carnot's energy loss of a velocity jump, `½ (q̇⁻ − q̇⁺)ᵀ M(q) (q̇⁻ − q̇⁺)`
/// \[J\] (≥ 0). For a perfectly inelastic impact it equals the kinetic
/// energy drop `T⁻ − T⁺`.
pub fn carnot_loss<M: GaitModel>(
    model: &M,
    q: &[f64],
    qd_minus: &[f64],
    qd_plus: &[f64],
) -> Result<f64> {
    let n = model.num_coordinates();
    if qd_minus.len() != n || qd_plus.len() != n {
        return Err(invalid(
            "velocity length",
            qd_minus.len().min(qd_plus.len()) as f64,
            &format!("n = {n}"),
        ));
    }
    let mut m = vec![0.0; n * n];
    model.mass_matrix(q, &mut m)?;
    let d: Vec<f64> = (0..n).map(|i| qd_minus[i] - qd_plus[i]).collect();
    let mut s = 0.0;
    for i in 0..n {
        for j in 0..n {
            s += d[i] * m[i * n + j] * d[j];
        }
    }
    Ok(0.5 * s)
}

/// Velocity `J_c q̇` of contact `c` \[m/s\] (world axes).
pub fn contact_velocity<M: GaitModel>(
    model: &M,
    c: usize,
    q: &[f64],
    qd: &[f64],
) -> Result<[f64; 2]> {
    let n = q.len();
    let mut jac = vec![0.0; 2 * n];
    model.contact_kinematics(c, q, qd, &mut jac)?;
    let mut v = [0.0; 2];
    for (r, vr) in v.iter_mut().enumerate() {
        for j in 0..n {
            *vr += jac[r * n + j] * qd[j];
        }
    }
    Ok(v)
}

/// Normal velocity `(J_c q̇)_y` of contact `c` \[m/s\] (> 0: leaving the ground).
pub fn normal_velocity<M: GaitModel>(model: &M, c: usize, q: &[f64], qd: &[f64]) -> Result<f64> {
    Ok(contact_velocity(model, c, q, qd)?[1])
}

/// Both candidates at a strike of `new` while `old` was closed, and which
/// of them is consistent.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StrikeAnalysis {
    /// The striking contact.
    pub new: usize,
    /// The contact that was closed before the impact.
    pub old: usize,
    /// Candidate 1, keep both contacts (`C = [C_new; C_old]`).
    pub keep_both: ImpactMap,
    /// Normal impulse on the new contact under keep-both \[N s\].
    pub keep_both_new_normal_impulse: f64,
    /// Normal impulse on the old contact under keep-both \[N s\]
    /// (negative: inconsistent).
    pub keep_both_old_normal_impulse: f64,
    /// Candidate 1 consistent: both normal impulses ≥ −tol.
    pub keep_both_consistent: bool,
    /// Candidate 2, release the old contact (`C = C_new`).
    pub release: ImpactMap,
    /// Normal impulse on the new contact under release \[N s\].
    pub release_new_normal_impulse: f64,
    /// Post-impact normal velocity of the old contact under release \[m/s\].
    pub release_old_normal_velocity: f64,
    /// Candidate 2 consistent: new normal impulse ≥ −tol and the old
    /// contact separates (normal velocity ≥ −tol).
    pub release_consistent: bool,
    /// `|Λ_x| / Λ_y` of the new contact under release (the friction
    /// coefficient the impact needs).
    pub release_friction_ratio: f64,
}

impl StrikeAnalysis {
    /// True if exactly the release candidate is consistent (a direct
    /// single-support to single-support transition).
    pub fn is_direct_transition(&self) -> bool {
        self.release_consistent && !self.keep_both_consistent
    }
}

/// Evaluate both candidates at a strike of `new` while `old` was closed.
/// `tol` is the sign tolerance on impulses \[N s\] and velocities \[m/s\]
/// (0 for the strict test).
pub fn analyse_strike<M: GaitModel>(
    model: &M,
    q: &[f64],
    qd_minus: &[f64],
    new: usize,
    old: usize,
    tol: f64,
) -> Result<StrikeAnalysis> {
    let keep_both = impact(model, q, qd_minus, &[new, old])?;
    let release = impact(model, q, qd_minus, &[new])?;
    let kb_new = keep_both.impulse[1];
    let kb_old = keep_both.impulse[3];
    let rel_new = release.impulse[1];
    let old_vel = normal_velocity(model, old, q, &release.qd_plus)?;
    Ok(StrikeAnalysis {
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

/// The keep-both admissible approach cone at a configuration: the
/// directions of the striking contact's pre-impact velocity `w = C_new q̇⁻`
/// for which the keep-both impact is consistent.
///
/// With the old contact at rest (`C_old q̇⁻ = 0`) the keep-both impulses are
/// linear in `w`: `Λ = −(C M⁻¹ Cᵀ)⁻¹ [w; 0]`, so the normal impulses are
/// `Λ_new,y = a·w` and `Λ_old,y = b·w` \[N s per m/s\]. The consistent and
/// approaching directions are `{w : a·w ≥ 0, b·w ≥ 0, w_y ≤ 0}`, a cone
/// through the origin. When it is empty (width 0), the only keep-both
/// consistent strike at this configuration is one with `w = 0`: an
/// impact-free touchdown at rest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct KeepBothCone {
    /// `a`: new-contact normal impulse per unit approach velocity \[N s/(m/s)\].
    pub new_normal_per_velocity: [f64; 2],
    /// `b`: old-contact normal impulse per unit approach velocity \[N s/(m/s)\].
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
/// is closed, at configuration `q` ([`KeepBothCone`]).
pub fn keep_both_cone<M: GaitModel>(
    model: &M,
    q: &[f64],
    new: usize,
    old: usize,
) -> Result<KeepBothCone> {
    let n = model.num_coordinates();
    let mut m = vec![0.0; n * n];
    model.mass_matrix(q, &mut m)?;
    let zero = vec![0.0; n];
    // C (4×n): rows x, y of the new contact, then of the old one
    let mut c = vec![0.0; 4 * n];
    for (k, &contact) in [new, old].iter().enumerate() {
        model.contact_kinematics(contact, q, &zero, &mut c[2 * k * n..(2 * k + 2) * n])?;
    }
    // M⁻¹ Cᵀ, column by column (n×4)
    let mut minv_ct = vec![0.0; n * 4];
    for k in 0..4 {
        let mut a = m.clone();
        let mut b = c[k * n..(k + 1) * n].to_vec();
        solve_dense_in_place(&mut a, &mut b, n)?;
        for j in 0..n {
            minv_ct[j * 4 + k] = b[j];
        }
    }
    let mut amat = vec![0.0; 16];
    for i in 0..4 {
        for k in 0..4 {
            amat[i * 4 + k] = (0..n).map(|j| c[i * n + j] * minv_ct[j * 4 + k]).sum();
        }
    }
    // Λ for w = e_x and w = e_y
    let mut lam = [[0.0; 4]; 2];
    for (d, l) in lam.iter_mut().enumerate() {
        let mut a = amat.clone();
        let mut b = vec![0.0; 4];
        b[d] = -1.0;
        solve_dense_in_place(&mut a, &mut b, 4)?;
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
        if a[0] * cs + a[1] * s >= 0.0 && b[0] * cs + b[1] * s >= 0.0 {
            first.get_or_insert(deg);
            last = Some(deg);
            count += 1;
        }
    }
    Ok(KeepBothCone {
        new_normal_per_velocity: a,
        old_normal_per_velocity: b,
        width_deg: count.saturating_sub(1) as f64 * KEEP_BOTH_CONE_RESOLUTION_DEG,
        range_deg: first.zip(last).map(|(f, l)| [f, l]),
    })
}
