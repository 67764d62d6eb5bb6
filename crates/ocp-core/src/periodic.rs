//! Periodicity with relabeling: `x_to[i] = sᵢ · x_from[πᵢ] + cᵢ` for a
//! chosen set of target states, as one event.
//!
//! A permutation π with signs s maps the end of a cycle onto the start of the
//! next (a biped's leg swap exchanges the two legs' coordinates; a mirror
//! flips signs), and a constant shift c advances coordinates that grow by a
//! fixed amount per cycle (the forward position after one stride). States
//! left out of the map are not constrained by it (e.g. velocities that an
//! impact event sets instead).

use crate::error::{OcpError, Result};
use crate::functions::{BoundaryArgs, BoundaryFunction};
use crate::problem::{Endpoint, Event, Problem};
use num_dual::DualNum;
use serde::{Deserialize, Serialize};

/// One row of a [`Periodicity`]: `x_to[target] = sign · x_from[source] + shift`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PeriodicRow {
    /// State index at the `to` endpoint.
    pub target: usize,
    /// State index at the `from` endpoint.
    pub source: usize,
    /// Sign (or any constant factor) of the source.
    pub sign: f64,
    /// Constant shift added (state units).
    pub shift: f64,
}

/// A signed permutation with shifts between two endpoints' states.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Periodicity {
    /// The constrained rows, one event output each, in this order.
    pub rows: Vec<PeriodicRow>,
}

impl Periodicity {
    /// Plain periodicity `x_to[i] = x_from[i]` of the listed states.
    pub fn identity(states: impl IntoIterator<Item = usize>) -> Self {
        Periodicity {
            rows: states
                .into_iter()
                .map(|i| PeriodicRow {
                    target: i,
                    source: i,
                    sign: 1.0,
                    shift: 0.0,
                })
                .collect(),
        }
    }

    /// `x_to[target] = x_from[perm[k]]` for `targets[k]`: the relabeling of
    /// a permutation `perm` (`perm[i]` = old index of new coordinate `i`)
    /// restricted to `targets`.
    pub fn permuted(perm: &[usize], targets: impl IntoIterator<Item = usize>) -> Result<Self> {
        let mut rows = Vec::new();
        for t in targets {
            let source = *perm.get(t).ok_or_else(|| OcpError::InvalidReference {
                location: "periodicity".into(),
                field: format!("target {t}"),
                reason: format!("the permutation has {} entries", perm.len()),
            })?;
            rows.push(PeriodicRow {
                target: t,
                source,
                sign: 1.0,
                shift: 0.0,
            });
        }
        Ok(Periodicity { rows })
    }

    /// Set the shift of the row whose target is `target`.
    pub fn with_shift(mut self, target: usize, shift: f64) -> Result<Self> {
        self.row_mut(target, "shift")?.shift = shift;
        Ok(self)
    }

    /// Set the sign of the row whose target is `target`.
    pub fn with_sign(mut self, target: usize, sign: f64) -> Result<Self> {
        self.row_mut(target, "sign")?.sign = sign;
        Ok(self)
    }

    /// The row whose target is `target`; `what` names the setting in errors.
    fn row_mut(&mut self, target: usize, what: &str) -> Result<&mut PeriodicRow> {
        self.rows
            .iter_mut()
            .find(|r| r.target == target)
            .ok_or_else(|| OcpError::InvalidReference {
                location: "periodicity".into(),
                field: format!("{what} target {target}"),
                reason: "no row has this target".into(),
            })
    }

    /// Check the indices against the state counts and the values for
    /// finiteness; `location` names the event in errors.
    pub fn validate(&self, location: &str, nx_from: usize, nx_to: usize) -> Result<()> {
        for (k, r) in self.rows.iter().enumerate() {
            if r.target >= nx_to || r.source >= nx_from {
                return Err(OcpError::InvalidReference {
                    location: location.into(),
                    field: format!("row {k} (target {}, source {})", r.target, r.source),
                    reason: format!("the endpoints have {nx_from} (from) and {nx_to} (to) states"),
                });
            }
            if !(r.sign.is_finite() && r.shift.is_finite()) {
                return Err(OcpError::InvalidBounds {
                    location: location.into(),
                    field: format!("row {k} sign / shift (must be finite)"),
                    lower: r.sign,
                    upper: r.shift,
                });
            }
            if self.rows[..k].iter().any(|o| o.target == r.target) {
                return Err(OcpError::InvalidReference {
                    location: location.into(),
                    field: format!("row {k}"),
                    reason: format!("target {} appears twice", r.target),
                });
            }
        }
        Ok(())
    }
}

/// The event function: outputs `x_to[target] − sign·x_from[source] − shift`.
struct PeriodicFn(Periodicity);

impl BoundaryFunction for PeriodicFn {
    fn num_outputs(&self) -> usize {
        self.0.rows.len()
    }
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: &BoundaryArgs<'_, D>, out: &mut [D]) {
        let (from, to) = (&a.endpoints[0], &a.endpoints[1]);
        for (o, r) in out.iter_mut().zip(&self.0.rows) {
            *o = to.x[r.target] - from.x[r.source] * r.sign - r.shift;
        }
    }
}

impl Problem {
    /// Add the equality event `x_to = map(x_from)` ([`Periodicity`]) from
    /// endpoint `from` (usually the end of the last phase) to `to` (the start
    /// of the first). The indices are checked against the phases' states.
    pub fn add_periodicity(
        &mut self,
        name: impl Into<String>,
        from: Endpoint,
        to: Endpoint,
        map: Periodicity,
    ) -> Result<usize> {
        let name = name.into();
        let loc = format!("event '{name}'");
        let nx = |e: Endpoint| -> Result<usize> {
            self.phases()
                .get(e.phase)
                .map(|p| p.num_states())
                .ok_or_else(|| OcpError::InvalidReference {
                    location: loc.clone(),
                    field: "endpoint".into(),
                    reason: format!(
                        "refers to phase {}, but the problem has {} phases",
                        e.phase,
                        self.phases().len()
                    ),
                })
        };
        map.validate(&loc, nx(from)?, nx(to)?)?;
        Ok(self.add_event(Event::equality(name, vec![from, to], PeriodicFn(map))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permutation_rows_and_validation() {
        let p = Periodicity::permuted(&[0, 1, 3, 2], [2, 3])
            .unwrap()
            .with_shift(2, 0.5)
            .unwrap();
        assert_eq!(p.rows[0].source, 3);
        assert_eq!(p.rows[0].shift, 0.5);
        assert_eq!(p.rows[1].source, 2);
        assert!(p.validate("e", 4, 4).is_ok());
        assert!(p.validate("e", 3, 4).is_err());
        assert!(Periodicity::permuted(&[0, 1], [2]).is_err());
        assert!(p.clone().with_sign(7, -1.0).is_err());
        let dup = Periodicity::identity([1, 1]);
        assert!(dup.validate("e", 2, 2).is_err());
    }
}
