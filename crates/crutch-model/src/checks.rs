//! Post-processing checks of spec §5.8, run on every solution.
//!
//! 1. Both impact candidates re-solved at every strike from the OCP's
//!    pre-impact state: exactly one is consistent and it is the one the style
//!    hard-codes (two-phase: release; the keep-both candidate must be
//!    inconsistent), and the OCP's post-impact velocity equals it. At a soft
//!    touchdown (four-phase) instead: the touching-down contact arrives at
//!    rest and the velocity is continuous. At every strike the keep-both
//!    admissible approach cone ([`crate::impact::keep_both_cone`]) at the
//!    strike pose is reported; when it is empty, a touchdown at rest is the
//!    only keep-both consistent strike there.
//! 2. `λ_y ≥ 0` and the clearance of the swinging contact on a fine
//!    resampling of the interpolated solution (not only at the nodes).
//! 3. Constraint drift of every closed contact: `|c| < 1e-5 m`,
//!    `|C v| < 1e-4 m/s` (the full-coordinate formulation fails this on
//!    practical meshes, spec §5.3).
//! 4. Work–energy balance over the cycle: `∮ τ (σ̇ − φ̇) dt` (same
//!    quadrature as the cost) equals the sum of the impact losses, to 1e-3
//!    relative to the gross shoulder work `∮ |τ (σ̇ − φ̇)| dt` (or the losses
//!    if larger).
//! 5. Speed `(L1 + L2)/(ΣT)`.

use ocp_core::Solution;
use serde::{Deserialize, Serialize};

use crate::decode::{GaitMetrics, decode_point, resample};
use crate::styles::GaitProblem;
use gait_core::post_checks::{
    StrikeStatement, StrikeTolerances, check_strike, contact_drift, gross_actuator_work,
    work_energy_residual,
};

/// Tolerances of the checks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CheckTolerances {
    /// Points per phase of the fine resampling.
    pub resample_points: usize,
    /// Allowed negative λ_y on the resampling \[N\].
    pub lambda_y_n: f64,
    /// Allowed penetration of the swinging contact on the resampling \[m\].
    pub clearance_m: f64,
    /// Position drift of closed contacts \[m\] (spec: 1e-5).
    pub drift_position_m: f64,
    /// Velocity drift of closed contacts [m/s] (spec: 1e-4).
    pub drift_velocity_m_per_s: f64,
    /// Relative work–energy residual (spec: 1e-3).
    pub work_energy_relative: f64,
    /// Allowed difference between the OCP's post-impact velocity and the
    /// re-solved impact map [m/s, rad/s].
    pub impact_velocity: f64,
}

impl Default for CheckTolerances {
    fn default() -> Self {
        Self {
            resample_points: 200,
            lambda_y_n: 1e-6,
            clearance_m: 1e-4,
            drift_position_m: 1e-5,
            drift_velocity_m_per_s: 1e-4,
            work_energy_relative: 1e-3,
            impact_velocity: 1e-6,
        }
    }
}

/// Result of the impact re-solve at one strike (gait-core's generic check).
pub type ImpactCheck = gait_core::post_checks::StrikeCheck;

/// Drift of one closed contact over one phase.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DriftCheck {
    /// Phase name.
    pub phase: String,
    /// Contact.
    pub contact: crate::model::Contact,
    /// max |r − r_floor| \[m\].
    pub max_position_m: f64,
    /// max |C v| [m/s].
    pub max_velocity_m_per_s: f64,
    /// Within tolerance.
    pub passed: bool,
}

/// All post-checks of one solution (serialised into summary.json).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PostChecks {
    /// Impact re-solves, per strike.
    pub impacts: Vec<ImpactCheck>,
    /// min λ_y over all closed contacts on the resampling \[N\].
    pub min_lambda_y_n: f64,
    /// λ_y ≥ −tol everywhere.
    pub lambda_y_passed: bool,
    /// min height of the swinging contact (interior of single-support phases) \[m\].
    pub min_clearance_m: f64,
    /// Clearance ≥ −tol everywhere.
    pub clearance_passed: bool,
    /// Drift of each closed contact.
    pub drift: Vec<DriftCheck>,
    /// All drifts within tolerance.
    pub drift_passed: bool,
    /// ∮ τ (σ̇ − φ̇) dt \[J\].
    pub shoulder_work_j: f64,
    /// Σ impact losses \[J\].
    pub impact_losses_j: f64,
    /// Gross shoulder work ∮ |τ (σ̇ − φ̇)| dt on the resampling \[J\].
    pub shoulder_gross_work_j: f64,
    /// |work − losses| / max(|losses|, gross work, 1e-12): relative to the
    /// energy turnover, so that it stays defined when the losses vanish
    /// (soft touchdowns); the gross work is ≥ |net work| = losses.
    pub work_energy_residual: f64,
    /// Residual within tolerance.
    pub work_energy_passed: bool,
    /// (L1 + L2)/ΣT [m/s].
    pub speed_m_per_s: f64,
    /// Every check passed.
    pub all_passed: bool,
    /// Tolerances used.
    pub tolerances: CheckTolerances,
}

/// Run every check with the default tolerances.
pub fn post_checks(gp: &GaitProblem, sol: &Solution, metrics: &GaitMetrics) -> PostChecks {
    post_checks_with(gp, sol, metrics, &CheckTolerances::default())
}

/// Run every check with the given tolerances.
pub fn post_checks_with(
    gp: &GaitProblem,
    sol: &Solution,
    metrics: &GaitMetrics,
    tol: &CheckTolerances,
) -> PostChecks {
    let m = gp.model.as_ref();
    // 1. impacts
    let strike_tol = StrikeTolerances {
        impact_velocity: tol.impact_velocity,
        touchdown_speed: tol.drift_velocity_m_per_s,
    };
    let mut impacts = Vec::new();
    for e in &gp.strikes {
        let pre = decode_point(gp, sol, e.pre_phase, sol.phases[e.pre_phase].tau.len() - 1);
        let post = decode_point(gp, sol, e.post_phase, 0);
        let statement = match (e.soft, e.release) {
            (true, _) => StrikeStatement::SoftTouchdown,
            (false, true) => StrikeStatement::Release,
            (false, false) => StrikeStatement::KeepBoth,
        };
        let ic = check_strike(
            m,
            &e.name,
            &pre.q,
            &pre.v,
            &post.v,
            e.new.index(),
            e.old.index(),
            statement,
            &strike_tol,
        )
        .unwrap_or_else(|_| ImpactCheck::failed(&e.name, statement));
        impacts.push(ic);
    }
    // 2./3. resampling: λ_y, clearance, drift
    let fine = resample(gp, sol, tol.resample_points);
    let mut min_lambda = f64::INFINITY;
    let mut min_clear = f64::INFINITY;
    let n_ph = sol.phases.len();
    let mut drift: Vec<DriftCheck> = Vec::new();
    for ph in 0..n_ph {
        let info = &gp.phases[ph];
        for (ci, &c) in info.layout.contacts.iter().enumerate() {
            let fx = info.layout.floor[ci].x(&sol.parameters);
            let samples = fine
                .iter()
                .filter(|p| p.phase == ph)
                .map(|p| (&p.q[..], &p.v[..]));
            let (dp, dv) = contact_drift(m, c.index(), fx, samples).unwrap_or((f64::NAN, f64::NAN));
            drift.push(DriftCheck {
                phase: info.name.clone(),
                contact: c,
                max_position_m: dp,
                max_velocity_m_per_s: dv,
                passed: dp < tol.drift_position_m && dv < tol.drift_velocity_m_per_s,
            });
        }
        let pts: Vec<_> = fine.iter().filter(|p| p.phase == ph).collect();
        for p in &pts {
            for (_, l) in &p.lambda {
                min_lambda = min_lambda.min(l[1]);
            }
        }
        if let Some(sw) = info.layout.swinging() {
            // interior points only: the end points are on the floor by the events
            for p in &pts[1..pts.len() - 1] {
                min_clear = min_clear.min(m.contact_point(sw, &p.q)[1]);
            }
        }
    }
    // 4. work–energy
    let losses: f64 = impacts.iter().map(|i| i.energy_loss_j).sum();
    let work = metrics.shoulder_work_j;
    let mut gross = 0.0;
    for ph in 0..n_ph {
        let taus: Vec<[f64; 1]> = fine
            .iter()
            .filter(|p| p.phase == ph)
            .map(|p| [p.tau])
            .collect();
        let samples = fine
            .iter()
            .filter(|p| p.phase == ph)
            .zip(&taus)
            .map(|(p, u)| (p.t_phase, &p.q[..], &p.v[..], &u[..]));
        gross += gross_actuator_work(m, samples).unwrap_or(f64::NAN);
    }
    let resid = work_energy_residual(work, losses, gross);
    let lambda_ok = min_lambda >= -tol.lambda_y_n;
    let clear_ok = !min_clear.is_finite() || min_clear >= -tol.clearance_m;
    let drift_ok = drift.iter().all(|d| d.passed);
    let we_ok = resid <= tol.work_energy_relative;
    let imp_ok = impacts.iter().all(|i| i.passed);
    PostChecks {
        all_passed: lambda_ok && clear_ok && drift_ok && we_ok && imp_ok,
        impacts,
        min_lambda_y_n: min_lambda,
        lambda_y_passed: lambda_ok,
        min_clearance_m: min_clear,
        clearance_passed: clear_ok,
        drift,
        drift_passed: drift_ok,
        shoulder_work_j: work,
        shoulder_gross_work_j: gross,
        impact_losses_j: losses,
        work_energy_residual: resid,
        work_energy_passed: we_ok,
        speed_m_per_s: metrics.speed_m_per_s,
        tolerances: tol.clone(),
    }
}
