//! A sweep's progress file (`sweep.jsonl`: what the sweep is, then one
//! line per finished point, appended as it finishes) and the merge of the
//! progress files of a sharded sweep (`sweep merge`).

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::sweep::{Finished, ParamRange, Shard, SweepRow, point_key};

/// The first line of a sweep's progress file (`sweep.jsonl`): what the
/// sweep is, so that a resume continues only the same sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProgressHeader {
    /// The swept parameters.
    pub params: Vec<ParamRange>,
    /// The base configuration, as TOML.
    pub base: String,
    /// The slice of the grid this file records (`--shard`); `None` for the
    /// whole grid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
}

/// The progress file of a sweep: `sweep.jsonl` in the output directory,
/// append-only, a [`ProgressHeader`] line, then one [`SweepRow`] line per
/// point as it finishes (each line written by one `write` of a complete
/// line and flushed, so an interrupted sweep loses at most the point being
/// written).
pub struct ProgressFile {
    file: std::sync::Mutex<std::fs::File>,
    path: std::path::PathBuf,
}

/// Errors of opening a sweep's progress file.
#[derive(Debug, thiserror::Error)]
pub enum ProgressError {
    /// The file exists but records another sweep.
    #[error(
        "{path} records a different sweep (other parameters or base configuration); remove it or use another --out to start this one"
    )]
    OtherSweep {
        /// The progress file.
        path: std::path::PathBuf,
    },
    /// The file cannot be read or written.
    #[error("cannot use the sweep progress file {path}: {source}")]
    Io {
        /// The progress file.
        path: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

impl ProgressFile {
    /// File name in the output directory.
    pub const NAME: &'static str = "sweep.jsonl";

    /// Opens `dir/sweep.jsonl` for `header`'s sweep: an existing file of the
    /// same sweep is continued (its finished points are returned), a new
    /// one is created with the header. A line that does not parse (the
    /// last one of an interrupted write) is ignored; its point is solved
    /// again.
    pub fn open<S: DeserializeOwned>(
        dir: &Path,
        header: &ProgressHeader,
    ) -> Result<(Self, Finished<S>), ProgressError> {
        use std::io::Write;
        let path = dir.join(Self::NAME);
        let io = |source| ProgressError::Io {
            path: path.clone(),
            source,
        };
        let mut finished = Finished::new();
        let existing = match std::fs::read_to_string(&path) {
            Ok(t) => Some(t),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(e) => return Err(io(e)),
        };
        let file = match existing {
            Some(text) => {
                let (h, rows) = parse_progress(&text);
                if h.as_ref() != Some(header) {
                    return Err(ProgressError::OtherSweep { path });
                }
                finished = rows;
                let mut f = std::fs::OpenOptions::new()
                    .append(true)
                    .open(&path)
                    .map_err(io)?;
                // an interrupted write may have left a partial last line
                if !text.is_empty() && !text.ends_with('\n') {
                    f.write_all(b"\n").map_err(io)?;
                }
                f
            }
            None => {
                let mut f = std::fs::File::create(&path).map_err(io)?;
                let line = serde_json::to_string(header).map_err(|e| io(e.into()))?;
                f.write_all(format!("{line}\n").as_bytes()).map_err(io)?;
                f.flush().map_err(io)?;
                f
            }
        };
        Ok((
            ProgressFile {
                file: std::sync::Mutex::new(file),
                path,
            },
            finished,
        ))
    }

    /// Appends one finished point.
    pub fn append<S: Serialize>(&self, row: &SweepRow<S>) -> Result<(), ProgressError> {
        use std::io::Write;
        let io = |source| ProgressError::Io {
            path: self.path.clone(),
            source,
        };
        let mut line = serde_json::to_string(row).map_err(|e| io(e.into()))?;
        line.push('\n');
        let mut f = self
            .file
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        f.write_all(line.as_bytes()).map_err(io)?;
        f.flush().map_err(io)
    }
}

/// The header and the finished points of a progress file's text; lines
/// that do not parse (an interrupted last write) are left out.
fn parse_progress<S: DeserializeOwned>(text: &str) -> (Option<ProgressHeader>, Finished<S>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .and_then(|l| serde_json::from_str::<ProgressHeader>(l).ok());
    let rows = lines
        .filter_map(|l| serde_json::from_str::<SweepRow<S>>(l).ok())
        .map(|row| (point_key(&row.values), row))
        .collect();
    (header, rows)
}

/// Errors of `sweep merge`.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// A shard directory has no readable progress file.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The progress file.
        path: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The files do not make up one complete sweep.
    #[error("cannot merge: {0}")]
    Inconsistent(String),
}

/// Joins the progress files (`sweep.jsonl`) of the shards of one sweep:
/// they must record the same parameters and base configuration, and
/// together every shard `1/N … N/N` and every point of the grid. Returns the
/// parameters and the rows in the order of the unsharded sweep (chain by
/// chain, each along the first parameter).
pub fn merge<S: DeserializeOwned>(
    dirs: &[std::path::PathBuf],
) -> Result<(Vec<ParamRange>, Vec<SweepRow<S>>), MergeError> {
    let mut header: Option<ProgressHeader> = None;
    let mut shards: Vec<Shard> = Vec::new();
    let mut rows = Finished::new();
    for dir in dirs {
        let path = dir.join(ProgressFile::NAME);
        let text = std::fs::read_to_string(&path).map_err(|source| MergeError::Io {
            path: path.clone(),
            source,
        })?;
        let (h, r) = parse_progress(&text);
        let h = h.ok_or_else(|| {
            MergeError::Inconsistent(format!("{} has no sweep header", path.display()))
        })?;
        if let Some(first) = &header
            && (first.params != h.params || first.base != h.base)
        {
            return Err(MergeError::Inconsistent(format!(
                "{} records a different sweep than {}",
                path.display(),
                dirs[0].join(ProgressFile::NAME).display()
            )));
        }
        let shard = h.shard.unwrap_or(Shard::ALL);
        if shards.contains(&shard) {
            return Err(MergeError::Inconsistent(format!(
                "shard {shard} given twice ({})",
                path.display()
            )));
        }
        shards.push(shard);
        rows.extend(r);
        header.get_or_insert(h);
    }
    let Some(header) = header else {
        return Err(MergeError::Inconsistent("no shard directory given".into()));
    };
    let n = shards[0].count;
    if let Some(s) = shards.iter().find(|s| s.count != n) {
        return Err(MergeError::Inconsistent(format!(
            "shard {s} does not belong to a split into {n}"
        )));
    }
    let missing: Vec<String> = (1..=n)
        .filter(|&k| !shards.iter().any(|s| s.index == k))
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        return Err(MergeError::Inconsistent(format!(
            "shard(s) {} missing",
            missing.join(", ")
        )));
    }
    let params = header.params;
    let total: usize = params.iter().map(|p| p.count).product();
    if rows.len() != total {
        return Err(MergeError::Inconsistent(format!(
            "{} of {total} points finished; resume the unfinished shards first",
            rows.len()
        )));
    }
    let first: Vec<u64> = params[0].values().iter().map(|v| v.to_bits()).collect();
    let mut rows: Vec<SweepRow<S>> = rows.into_values().collect();
    rows.sort_by_key(|r| {
        let i = first.iter().position(|&b| b == r.values[0].to_bits());
        (r.chain, i)
    });
    Ok((params, rows))
}
