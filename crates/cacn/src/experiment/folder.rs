//! A batch folder has one owner at a time and never holds a half-written file.
//!
//! The owner holds an exclusive lock on `.cacn.lock` in the folder for as long as it writes
//! (released by the system however the process ends, `kill -9` included), so a second batch
//! or merge into the same folder is refused instead of mixing its rows with the first one's.
//! Rows are appended to `.partial/results.csv` and `.partial/timing.csv` as they are produced;
//! `.partial/checkpoint.json` records, atomically, how many rows are safely on disk, so that
//! `--resume` continues from there. Every other file is written to a temporary name and
//! renamed, and `manifest.json` (the batch, its row count and the SHA-256 of every file) is
//! written last: a folder without it is not a finished batch.

use std::fs::File;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{BatchSpec, ExperimentError};

/// The lock file of a batch folder.
pub const LOCK_FILE: &str = ".cacn.lock";
/// The folder of the rows of an unfinished batch or merge, and its checkpoint.
pub const PARTIAL_DIR: &str = ".partial";
/// The checkpoint of an unfinished batch, in [`PARTIAL_DIR`].
pub const CHECKPOINT_FILE: &str = "checkpoint.json";
/// The manifest of a finished batch folder, written last.
pub const MANIFEST_FILE: &str = "manifest.json";

/// One row per (size, run, method): `size,run,seed,method`, then [`super::metric_columns`].
pub const RESULTS_FILE: &str = "results.csv";
/// Statistics per (size, method) ([`super::aggregate()`]).
pub const SUMMARY_FILE: &str = "summary.csv";
/// Paired differences between methods on the same scenarios.
pub const PAIRED_FILE: &str = "paired.csv";
/// The summary as markdown tables.
pub const SUMMARY_MD_FILE: &str = "summary.md";
/// Wall times per run: `size,run,seed,method,compute_s,detect_s,resolve_s`.
pub const TIMING_FILE: &str = "timing.csv";
/// Wall-time statistics per (size, method).
pub const TIMING_SUMMARY_FILE: &str = "timing_summary.csv";
/// The wall-time statistics as a markdown table.
pub const TIMING_MD_FILE: &str = "timing.md";
/// The [`BatchSpec`], for [`super::merge_into`].
pub const BATCH_FILE: &str = "batch.json";
/// The plots, when the `plot` feature is on; `compute.svg` shows wall times.
pub const PLOT_FILES: [&str; 6] = [
    "extra_time.svg",
    "conflicts.svg",
    "los.svg",
    "compute.svg",
    "extra_time_box.svg",
    "pareto.svg",
];

/// Every file a finished batch folder holds besides `manifest.json` (plots only with the
/// `plot` feature).
pub(crate) const OUTPUT_FILES: [&str; 15] = [
    RESULTS_FILE,
    PARQUET_FILE,
    SUMMARY_FILE,
    PAIRED_FILE,
    SUMMARY_MD_FILE,
    TIMING_FILE,
    TIMING_SUMMARY_FILE,
    TIMING_MD_FILE,
    BATCH_FILE,
    PLOT_FILES[0],
    PLOT_FILES[1],
    PLOT_FILES[2],
    PLOT_FILES[3],
    PLOT_FILES[4],
    PLOT_FILES[5],
];

/// The Parquet copy of `results.csv`.
pub const PARQUET_FILE: &str = "results.parquet";

/// What `.partial/checkpoint.json` holds: the rows of the batch's slice safely written, and
/// the lengths of the two tables then (what follows, written after it, is cut off on resume).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint {
    /// The batch being written.
    pub spec: BatchSpec,
    /// Rows (runs) written, from the first of the slice, in output order.
    pub rows: u64,
    /// Length of `.partial/results.csv` after those rows (bytes).
    pub results_bytes: u64,
    /// Length of `.partial/timing.csv` after those rows (bytes).
    pub timing_bytes: u64,
}

/// One file of a [`Manifest`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileDigest {
    /// Length (bytes).
    pub bytes: u64,
    /// SHA-256, lower-case hex (as `sha256sum` prints it).
    pub sha256: String,
}

/// `manifest.json`: written last into a finished batch folder; `batch merge` checks it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The arguments of the batch (the description of `batch.json`, shard included).
    pub arguments: BatchSpec,
    /// Rows of `results.csv` (and of `timing.csv`), header excluded.
    pub rows: u64,
    /// Every other file of the folder, by name.
    pub files: std::collections::BTreeMap<String, FileDigest>,
}

/// The names a batch writes into its folder; anything else is another program's.
pub(crate) fn is_batch_file(name: &str) -> bool {
    name == LOCK_FILE
        || name == PARTIAL_DIR
        || name == MANIFEST_FILE
        || OUTPUT_FILES.contains(&name)
        || (name.starts_with("robustness_") && name.ends_with(".svg"))
        || name.starts_with(".tmp-")
}

/// A batch folder owned by this process until dropped.
#[derive(Debug)]
pub(crate) struct OwnedDir {
    path: PathBuf,
    _lock: File,
}

fn output(path: &Path, source: std::io::Error) -> ExperimentError {
    ExperimentError::Output {
        path: path.to_path_buf(),
        source,
    }
}

fn input(path: &Path, message: impl Into<String>) -> ExperimentError {
    ExperimentError::input(Some(path.to_path_buf()), message)
}

/// What a folder held when it was claimed.
#[derive(Debug)]
pub(crate) struct Found {
    /// Entries no batch writes.
    pub foreign: Vec<String>,
    /// The checkpoint of an unfinished batch, if any (`Err` if unreadable).
    pub checkpoint: Option<Result<Checkpoint, String>>,
    /// The manifest of a finished batch, if any (`Err` if unreadable).
    pub manifest: Option<Result<Manifest, String>>,
}

impl OwnedDir {
    /// Creates `dir` if needed and takes its lock; refused if another process holds it.
    pub(crate) fn claim(dir: &Path) -> Result<(Self, Found), ExperimentError> {
        std::fs::create_dir_all(dir).map_err(|e| output(dir, e))?;
        let lock_path = dir.join(LOCK_FILE);
        let lock = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock_path)
            .map_err(|e| output(&lock_path, e))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(input(
                    dir,
                    "another cacn batch or merge is writing into this folder (it holds .cacn.lock); \
                     give each its own --out",
                ));
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(output(&lock_path, e)),
        }
        let owned = Self {
            path: dir.to_path_buf(),
            _lock: lock,
        };
        let mut foreign = Vec::new();
        for entry in std::fs::read_dir(dir).map_err(|e| output(dir, e))? {
            let entry = entry.map_err(|e| output(dir, e))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if !is_batch_file(&name) {
                foreign.push(name);
            }
        }
        foreign.sort();
        let checkpoint_path = owned.partial().join(CHECKPOINT_FILE);
        let checkpoint = checkpoint_path
            .exists()
            .then(|| read_json(&checkpoint_path));
        let manifest_path = dir.join(MANIFEST_FILE);
        let manifest = manifest_path.exists().then(|| read_json(&manifest_path));
        Ok((
            owned,
            Found {
                foreign,
                checkpoint,
                manifest,
            },
        ))
    }

    /// The folder.
    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    /// The folder of unfinished rows.
    pub(crate) fn partial(&self) -> PathBuf {
        self.path.join(PARTIAL_DIR)
    }

    /// Removes every file a batch writes (the manifest first, so that the folder never looks
    /// finished meanwhile) but the lock, and creates an empty [`PARTIAL_DIR`].
    pub(crate) fn clear(&self) -> Result<(), ExperimentError> {
        remove_if_present(&self.path.join(MANIFEST_FILE))?;
        for entry in std::fs::read_dir(&self.path).map_err(|e| output(&self.path, e))? {
            let entry = entry.map_err(|e| output(&self.path, e))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if name == LOCK_FILE || !is_batch_file(&name) {
                continue;
            }
            let path = entry.path();
            if name == PARTIAL_DIR {
                std::fs::remove_dir_all(&path).map_err(|e| output(&path, e))?;
            } else {
                remove_if_present(&path)?;
            }
        }
        let partial = self.partial();
        std::fs::create_dir_all(&partial).map_err(|e| output(&partial, e))
    }

    /// Writes `bytes` to `name` in the folder atomically: a temporary file, flushed to disk,
    /// renamed over the old one.
    pub(crate) fn write_atomic(
        &self,
        name: &str,
        bytes: &[u8],
    ) -> Result<PathBuf, ExperimentError> {
        write_atomic(&self.path, name, bytes)
    }

    /// Writes `name` in the folder atomically through `fill`, which writes the file at the
    /// path it is given.
    pub(crate) fn write_with(
        &self,
        name: &str,
        fill: impl FnOnce(&Path) -> Result<(), ExperimentError>,
    ) -> Result<PathBuf, ExperimentError> {
        let tmp = self.path.join(format!(".tmp-{name}"));
        let fin = self.path.join(name);
        let filled = fill(&tmp).and_then(|()| {
            File::open(&tmp)
                .and_then(|f| f.sync_all())
                .map_err(|e| output(&tmp, e))
        });
        if let Err(e) = filled {
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
        std::fs::rename(&tmp, &fin).map_err(|e| output(&fin, e))?;
        Ok(fin)
    }
}

/// Writes `bytes` to `dir/name` atomically (temporary file, flushed, renamed).
pub(crate) fn write_atomic(
    dir: &Path,
    name: &str,
    bytes: &[u8],
) -> Result<PathBuf, ExperimentError> {
    use std::io::Write;
    let tmp = dir.join(format!(".tmp-{name}"));
    let fin = dir.join(name);
    let written = File::create(&tmp).and_then(|mut f| {
        f.write_all(bytes)?;
        f.sync_all()
    });
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(output(&tmp, e));
    }
    std::fs::rename(&tmp, &fin).map_err(|e| output(&fin, e))?;
    Ok(fin)
}

fn remove_if_present(path: &Path) -> Result<(), ExperimentError> {
    match std::fs::remove_file(path) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(output(path, e)),
    }
}

/// A JSON file of at most 16 MiB (a manifest or checkpoint is a few kilobytes).
pub(crate) fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, String> {
    let len = std::fs::metadata(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?
        .len();
    if len > 16 << 20 {
        return Err(format!("{}: {len} bytes is too large", path.display()));
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// The canonical form of `path`, for a folder that may not exist yet (its parent's, then its
/// name).
pub(crate) fn canonical(path: &Path) -> PathBuf {
    if let Ok(c) = path.canonicalize() {
        return c;
    }
    match (path.parent(), path.file_name()) {
        (Some(parent), Some(name)) => {
            let parent = if parent.as_os_str().is_empty() {
                Path::new(".")
            } else {
                parent
            };
            canonical(parent).join(name)
        }
        _ => path.to_path_buf(),
    }
}
