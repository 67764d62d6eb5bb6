//! Post-checks of a solved gait that any model can run on states decoded
//! from its solution: the strike re-solved from the OCP's pre-impact state
//! with both candidates (is the stated one the consistent one, does the
//! OCP's post-impact velocity match it), the drift of a closed contact, the
//! gross actuator work, and the relative work–energy residual.
//!
//! Units: impulses N s, velocities m/s (contact points) and the model's
//! coordinate rates, energies J.

use crate::error::Result;
use crate::impact::{analyse_strike, carnot_loss, contact_velocity, keep_both_cone};
use crate::model::GaitModel;
use serde::{Deserialize, Serialize};

/// How a strike is stated in the OCP.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum StrikeStatement {
    /// Impulsive strike releasing the old contact.
    Release,
    /// Impulsive strike keeping the old contact closed.
    KeepBoth,
    /// Impact-free touchdown at rest (velocity continuous, no impulse).
    SoftTouchdown,
}

/// Tolerances of [`check_strike`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StrikeTolerances {
    /// Allowed difference between the OCP's post-impact velocity and the
    /// re-solved candidate (also the allowed velocity jump of a soft
    /// touchdown), at least `1e-6 (1 + max |q̇⁺|)`.
    pub impact_velocity: f64,
    /// Largest touchdown speed `max |C_new q̇⁻|` of a soft touchdown \[m/s\].
    pub touchdown_speed: f64,
}

/// The result of the impact re-solve at one strike.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StrikeCheck {
    /// Event name.
    pub event: String,
    /// Normal impulse on the old contact under keep-both \[N s\] (< 0: inconsistent).
    pub keep_both_old_normal_impulse_ns: f64,
    /// Normal impulse on the new contact under keep-both \[N s\].
    pub keep_both_new_normal_impulse_ns: f64,
    /// Keep-both candidate consistent.
    pub keep_both_consistent: bool,
    /// Normal impulse on the new contact under release \[N s\].
    pub release_new_normal_impulse_ns: f64,
    /// Post-impact normal velocity of the old contact under release \[m/s\].
    pub release_old_normal_velocity_m_per_s: f64,
    /// Release candidate consistent.
    pub release_consistent: bool,
    /// True if the style uses the release candidate at this strike.
    pub style_uses_release: bool,
    /// max |q̇⁺(OCP) − q̇⁺(re-solved candidate used by the style)| (soft
    /// touchdown: max |q̇⁺ − q̇⁻|).
    pub post_velocity_mismatch: f64,
    /// Kinetic energy lost by the OCP's jump \[J\] (positive).
    pub energy_loss_j: f64,
    /// True if the style uses an impact-free touchdown at rest here.
    pub soft_touchdown: bool,
    /// max |C_new q̇⁻| of the touching-down contact \[m/s\].
    pub touchdown_speed_m_per_s: f64,
    /// Width of the keep-both admissible approach cone at the strike pose
    /// \[deg\] (0: only a touchdown at rest is keep-both consistent).
    pub keep_both_cone_deg: f64,
    /// Check passed: the used candidate is consistent, the other is not, and
    /// the OCP agrees with it (soft touchdown: the contact arrives at rest
    /// within the tolerance and the velocity is continuous).
    pub passed: bool,
}

impl StrikeCheck {
    /// A failed check with every measured field NaN: the strike of `event`,
    /// stated as `statement`, whose states could not be evaluated.
    pub fn failed(event: &str, statement: StrikeStatement) -> Self {
        StrikeCheck {
            event: event.to_string(),
            keep_both_old_normal_impulse_ns: f64::NAN,
            keep_both_new_normal_impulse_ns: f64::NAN,
            keep_both_consistent: false,
            release_new_normal_impulse_ns: f64::NAN,
            release_old_normal_velocity_m_per_s: f64::NAN,
            release_consistent: false,
            style_uses_release: statement == StrikeStatement::Release,
            post_velocity_mismatch: f64::NAN,
            energy_loss_j: f64::NAN,
            soft_touchdown: statement == StrikeStatement::SoftTouchdown,
            touchdown_speed_m_per_s: f64::NAN,
            keep_both_cone_deg: f64::NAN,
            passed: false,
        }
    }
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Re-solve the strike of `new` (while `old` was closed) at the OCP's
/// pre-impact state `(q, qd_minus)` with both candidates and compare with
/// the OCP's post-impact velocity `qd_plus` and the style's `statement`.
/// A singular impact system leaves the candidates' fields NaN and fails.
#[allow(clippy::too_many_arguments)] // the event, its states and contacts, and how it is stated
pub fn check_strike<M: GaitModel>(
    model: &M,
    event: &str,
    q: &[f64],
    qd_minus: &[f64],
    qd_plus: &[f64],
    new: usize,
    old: usize,
    statement: StrikeStatement,
    tol: &StrikeTolerances,
) -> Result<StrikeCheck> {
    let loss = carnot_loss(model, q, qd_minus, qd_plus)?;
    let w = contact_velocity(model, new, q, qd_minus)?;
    let touchdown_speed = w[0].abs().max(w[1].abs());
    let cone_deg = keep_both_cone(model, q, new, old).map_or(f64::NAN, |c| c.width_deg);
    let jump = max_abs_diff(qd_minus, qd_plus);
    let vel_tol = tol
        .impact_velocity
        .max(1e-6 * (1.0 + qd_plus.iter().fold(0.0f64, |s, x| s.max(x.abs()))));
    let soft = statement == StrikeStatement::SoftTouchdown;
    let release = statement == StrikeStatement::Release;
    // the fields common to every case; the match fills in the rest
    let base = StrikeCheck {
        energy_loss_j: loss,
        touchdown_speed_m_per_s: touchdown_speed,
        keep_both_cone_deg: cone_deg,
        ..StrikeCheck::failed(event, statement)
    };
    let Ok(a) = analyse_strike(model, q, qd_minus, new, old, 0.0) else {
        return Ok(base);
    };
    let analysed = StrikeCheck {
        keep_both_old_normal_impulse_ns: a.keep_both_old_normal_impulse,
        keep_both_new_normal_impulse_ns: a.keep_both_new_normal_impulse,
        keep_both_consistent: a.keep_both_consistent,
        release_new_normal_impulse_ns: a.release_new_normal_impulse,
        release_old_normal_velocity_m_per_s: a.release_old_normal_velocity,
        release_consistent: a.release_consistent,
        ..base
    };
    Ok(if soft {
        StrikeCheck {
            style_uses_release: false,
            post_velocity_mismatch: jump,
            passed: touchdown_speed <= tol.touchdown_speed && jump <= vel_tol,
            ..analysed
        }
    } else {
        let used = if release { &a.release } else { &a.keep_both };
        let mismatch = max_abs_diff(&used.qd_plus, qd_plus);
        let (used_ok, other_ok) = if release {
            (a.release_consistent, a.keep_both_consistent)
        } else {
            (a.keep_both_consistent, a.release_consistent)
        };
        StrikeCheck {
            post_velocity_mismatch: mismatch,
            passed: used_ok && !other_ok && mismatch <= vel_tol,
            ..analysed
        }
    })
}

/// Drift of a closed contact `c` whose point should rest at `(floor_x, 0)`
/// \[m\], over the states `samples` `(q, q̇)`: the largest position error
/// `max(|x − floor_x|, |y|)` \[m\] and velocity `max(|v_x|, |v_y|)` \[m/s\].
pub fn contact_drift<'a, M: GaitModel>(
    model: &M,
    c: usize,
    floor_x: f64,
    samples: impl IntoIterator<Item = (&'a [f64], &'a [f64])>,
) -> Result<(f64, f64)> {
    let (mut dp, mut dv) = (0.0f64, 0.0f64);
    for (q, qd) in samples {
        let mut jac = vec![0.0; 2 * q.len()];
        let (r, _) = model.contact_kinematics(c, q, qd, &mut jac)?;
        dp = dp.max((r[0] - floor_x).abs()).max(r[1].abs());
        let v = contact_velocity(model, c, q, qd)?;
        dv = dv.max(v[0].abs()).max(v[1].abs());
    }
    Ok((dp, dv))
}

/// Actuator power `(B(q) u)·q̇` \[W\].
pub fn actuator_power<M: GaitModel>(model: &M, q: &[f64], qd: &[f64], u: &[f64]) -> Result<f64> {
    let mut f = vec![0.0; q.len()];
    model.add_actuator_forces(q, u, &mut f)?;
    Ok(f.iter().zip(qd).map(|(a, b)| a * b).sum())
}

/// Gross actuator work `∫ |(B u)·q̇| dt` \[J\] by the trapezoid rule over the
/// samples `(t, q, q̇, u)` of one phase, in time order.
pub fn gross_actuator_work<'a, M: GaitModel>(
    model: &M,
    samples: impl IntoIterator<Item = (f64, &'a [f64], &'a [f64], &'a [f64])>,
) -> Result<f64> {
    let mut gross = 0.0;
    let mut prev: Option<(f64, f64)> = None;
    for (t, q, qd, u) in samples {
        let p = actuator_power(model, q, qd, u)?.abs();
        if let Some((t0, p0)) = prev {
            gross += 0.5 * (p0 + p) * (t - t0);
        }
        prev = Some((t, p));
    }
    Ok(gross)
}

/// Relative work–energy residual of a cycle,
/// `|W − L| / max(|L|, W_gross, 1e-12)`: net actuator work `W` against the
/// impact losses `L`, relative to the energy turnover (the gross work is
/// `≥ |W|`), so that it stays defined when the losses vanish.
pub fn work_energy_residual(work: f64, losses: f64, gross_work: f64) -> f64 {
    (work - losses).abs() / losses.abs().max(gross_work).max(1e-12)
}
