//! What `summary.json` reports about one solve: the [`RunSummary`] seam a
//! model's summary type implements, the mesh-continuation record
//! [`MeshStep`], and serde helpers that read `null` back as NaN.

use std::fmt::Debug;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// serde_json writes a non-finite number as `null`; these read `null` back
/// as NaN, so that the summary of a failed solve (NaN numbers) round-trips
/// through JSON (a sweep's progress file is read back on resume). Use as
/// `#[serde(deserialize_with = "gait_core::app::nan_from_null::f64")]`.
pub mod nan_from_null {
    use serde::{Deserialize, Deserializer};

    /// A number, `null` read as NaN.
    pub fn f64<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }

    /// A list of numbers, `null` entries read as NaN.
    pub fn vec<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Ok(Vec::<Option<f64>>::deserialize(d)?
            .into_iter()
            .map(|v| v.unwrap_or(f64::NAN))
            .collect())
    }

    /// A pair of numbers, `null` entries read as NaN.
    pub fn pair<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
        let [a, b] = <[Option<f64>; 2]>::deserialize(d)?;
        Ok([a.unwrap_or(f64::NAN), b.unwrap_or(f64::NAN)])
    }
}

/// One mesh of the continuation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MeshStep {
    /// Intervals per phase.
    pub intervals: usize,
    /// Solver status on this mesh.
    pub status: String,
    /// Objective J on this mesh.
    #[serde(deserialize_with = "nan_from_null::f64")]
    pub objective: f64,
    /// Interior-point iterations on this mesh.
    pub iterations: usize,
    /// Wall time of this mesh's solve \[s\].
    #[serde(deserialize_with = "nan_from_null::f64")]
    pub seconds: f64,
    /// |J − J_prev| / |J| against the previous mesh (`None` for the first).
    pub relative_change: Option<f64>,
}

/// The mesh-continuation table printed after the iteration logs.
pub fn mesh_table(history: &[MeshStep]) -> String {
    let mut t = String::from(
        "mesh continuation:\n  intervals/phase  status           J              rel. change  iterations  time [s]\n",
    );
    for m in history {
        t.push_str(&format!(
            "  {:>15}  {:<15}  {:>13.6}  {:>11}  {:>10}  {:>8.2}\n",
            m.intervals,
            m.status,
            m.objective,
            m.relative_change
                .map(|r| format!("{r:.2e}"))
                .unwrap_or_else(|| "-".into()),
            m.iterations,
            m.seconds
        ));
    }
    t
}

/// A scalar of a summary shown by sweeps: a column of the printed points'
/// table and, with a `panel`, a panel of `sweep.svg` against the first
/// swept parameter.
pub struct SweepQuantity<S> {
    /// Column header of the printed table (e.g. "J").
    pub column: &'static str,
    /// Width of that column (characters).
    pub width: usize,
    /// Panel title and y-axis label of `sweep.svg`, if plotted.
    pub panel: Option<(&'static str, &'static str)>,
    /// The value.
    pub value: fn(&S) -> f64,
}

/// A model's `summary.json`: serde, and the few fields the application
/// layer needs (status, convergence, checks, objective, the mesh history)
/// and the columns it writes to `sweep.csv`.
pub trait RunSummary:
    Serialize + DeserializeOwned + Clone + Debug + PartialEq + Send + Sync + 'static
{
    /// Solver status of the final mesh (e.g. "Success").
    fn status(&self) -> &str;
    /// True if the final solve converged.
    fn success(&self) -> bool;
    /// True if every post-check passed.
    fn checks_passed(&self) -> bool;
    /// The meshes of the continuation.
    fn mesh_history(&self) -> &[MeshStep];
    /// The columns of `sweep.csv` this summary fills, after the point's
    /// values, chain and status: the same for every point whatever its
    /// result, none with spaces.
    fn csv_columns() -> Vec<String>;
    /// The cells of those columns, in [`RunSummary::csv_columns`] order
    /// (empty where there is no value; see [`csv_num`], [`csv_text`]).
    fn csv_cells(&self) -> Vec<String>;
    /// The quantities of the sweep's table and figure.
    fn sweep_quantities() -> Vec<SweepQuantity<Self>>;
}

/// A number as a CSV cell: empty if not finite.
pub fn csv_num(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        String::new()
    }
}

/// Text as a CSV cell, quoted if it holds a comma, quote or newline.
pub fn csv_text(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Per-phase values as `n` CSV cells (empty beyond the values given).
pub fn csv_per_phase(v: &[f64], n: usize) -> Vec<String> {
    (0..n)
        .map(|i| v.get(i).map(|&x| csv_num(x)).unwrap_or_default())
        .collect()
}
