//! Reading a finished batch folder back: its manifest and description checked against each
//! other, its tables checked row by row against the batch (keys, count, checksums).

use std::path::{Path, PathBuf};

use super::super::aggregate::{Cells, RowRef, RowSource};
use super::super::folder::{
    BATCH_FILE, CHECKPOINT_FILE, MANIFEST_FILE, Manifest, PARTIAL_DIR, RESULTS_FILE, TIMING_FILE,
    read_json,
};
use super::super::stream::{Digested, TableReader};
use super::super::table::{KEYS, TIMING_KEYS as TIMES};
use super::super::{BatchResults, BatchSpec, ExperimentError, ResultRow, TimingRow, scenario_seed};

pub(super) fn input(path: &Path, message: impl Into<String>) -> ExperimentError {
    ExperimentError::input(Some(path.to_path_buf()), message)
}

/// `results.csv` and `timing.csv` of a folder as a [`RowSource`], checked row by row against
/// the slice of `spec` (every run present once, in output order, with the right seed).
pub(super) struct Tables<'s> {
    spec: &'s BatchSpec,
    results: PathBuf,
    timing: PathBuf,
    columns: Vec<String>,
    /// The digests of the last complete read of each.
    pub(super) digests: std::cell::RefCell<[Option<Digested>; 2]>,
}

impl<'s> Tables<'s> {
    pub(super) fn new(
        spec: &'s BatchSpec,
        results: PathBuf,
        timing: PathBuf,
    ) -> Result<Self, ExperimentError> {
        let reader = TableReader::open(&results, &KEYS)?;
        let columns = reader.header[KEYS.len()..].to_vec();
        Ok(Self {
            spec,
            results,
            timing,
            columns,
            digests: Default::default(),
        })
    }
}

/// The header of `timing.csv`: the keys, the swept keys, the wall times.
pub(super) fn timing_header(spec: &BatchSpec) -> Vec<String> {
    KEYS.iter()
        .map(|k| k.to_string())
        .chain(spec.sweep.iter().map(|s| s.key.clone()))
        .chain(TIMES.iter().map(|k| k.to_string()))
        .collect()
}

/// The expected keys of row `i` of `spec`'s slice.
fn expected_keys(spec: &BatchSpec, i: u64) -> (usize, usize, u64, &str) {
    let (_, size, run) = spec.slice_scenario(i / spec.variants());
    let (_, m) = spec.variant_of(i);
    (
        size,
        run,
        scenario_seed(spec.seed, size, run),
        spec.methods[m].as_str(),
    )
}

/// Parses the key columns of a record and checks them against row `i` of the slice.
pub(super) fn check_keys<'r>(
    spec: &BatchSpec,
    path: &Path,
    line: u64,
    i: u64,
    rec: &'r csv::StringRecord,
) -> Result<(usize, usize, u64, &'r str), ExperimentError> {
    let bad = |what: &str| input(path, format!("line {line}: {what} is not a whole number"));
    let found = (
        rec[0].parse::<usize>().map_err(|_| bad("size"))?,
        rec[1].parse::<usize>().map_err(|_| bad("run"))?,
        rec[2].parse::<u64>().map_err(|_| bad("seed"))?,
        &rec[3],
    );
    if i >= spec.slice_rows() {
        return Err(input(
            path,
            format!(
                "line {line}: more rows than the {} the batch description calls for",
                spec.slice_rows()
            ),
        ));
    }
    let want = expected_keys(spec, i);
    if (found.0, found.1, found.2, found.3) != want {
        return Err(input(
            path,
            format!(
                "line {line}: expected size {} run {} seed {} method {}, found size {} run {} seed {} method {}",
                want.0, want.1, want.2, want.3, found.0, found.1, found.2, found.3
            ),
        ));
    }
    let (point, _) = spec.variant_of(i);
    for (k, (s, want)) in spec.sweep.iter().zip(spec.sweep_cells(point)).enumerate() {
        let got = rec.get(KEYS.len() + k).unwrap_or("");
        if got != want {
            return Err(input(
                path,
                format!("line {line}: expected {} {want}, found {got:?}", s.key),
            ));
        }
    }
    Ok(found)
}

impl RowSource for Tables<'_> {
    fn columns(&self) -> &[String] {
        &self.columns
    }

    fn each(
        &self,
        f: &mut dyn FnMut(RowRef<'_>) -> Result<(), ExperimentError>,
    ) -> Result<(), ExperimentError> {
        let mut reader = TableReader::open(&self.results, &KEYS)?;
        if reader.header[KEYS.len()..] != *self.columns {
            return Err(input(
                &self.results,
                "line 1: the header changed while reading",
            ));
        }
        let mut i = 0u64;
        while let Some((line, rec)) = reader.next_record()? {
            let (size, run, _, method) =
                check_keys(self.spec, reader_path(&self.results), line, i, rec)?;
            f(RowRef {
                size,
                run,
                method,
                point: self.spec.variant_of(i).0,
                cells: Cells::Record(rec),
            })?;
            i += 1;
        }
        check_count(self.spec, &self.results, i)?;
        self.digests.borrow_mut()[0] = Some(reader.digest());
        Ok(())
    }

    fn each_timing(
        &self,
        f: &mut dyn FnMut(&TimingRow) -> Result<(), ExperimentError>,
    ) -> Result<(), ExperimentError> {
        let header = timing_header(self.spec);
        let expected: Vec<&str> = header.iter().map(String::as_str).collect();
        let mut reader = TableReader::open(&self.timing, &expected)?;
        let at = KEYS.len() + self.spec.sweep.len();
        let mut i = 0u64;
        while let Some((line, rec)) = reader.next_record()? {
            let (size, run, seed, method) = check_keys(self.spec, &self.timing, line, i, rec)?;
            let t = |k: usize| {
                rec[k].parse::<f64>().map_err(|_| {
                    input(
                        &self.timing,
                        format!("line {line}: `{}` is not a number", &rec[k]),
                    )
                })
            };
            f(&TimingRow {
                size,
                run,
                seed,
                method: method.to_string(),
                point: self.spec.variant_of(i).0,
                compute_s: t(at)?,
                detect_s: t(at + 1)?,
                resolve_s: t(at + 2)?,
            })?;
            i += 1;
        }
        check_count(self.spec, &self.timing, i)?;
        self.digests.borrow_mut()[1] = Some(reader.digest());
        Ok(())
    }
}

fn reader_path(p: &Path) -> &Path {
    p
}

fn check_count(spec: &BatchSpec, path: &Path, rows: u64) -> Result<(), ExperimentError> {
    if rows != spec.slice_rows() {
        return Err(input(
            path,
            format!(
                "{rows} rows, the batch description calls for {}",
                spec.slice_rows()
            ),
        ));
    }
    Ok(())
}

/// The manifest and description of a finished folder, checked against each other.
pub(super) fn finished_folder(dir: &Path) -> Result<(Manifest, BatchSpec), ExperimentError> {
    let manifest_path = dir.join(MANIFEST_FILE);
    if !manifest_path.exists() {
        let partial = dir.join(PARTIAL_DIR).join(CHECKPOINT_FILE);
        let why = if partial.exists() {
            "the batch is unfinished (continue it with the same arguments and --resume)"
        } else if dir.is_dir() {
            "not a finished batch folder"
        } else {
            "no such folder"
        };
        return Err(input(dir, format!("no {MANIFEST_FILE}: {why}")));
    }
    let manifest: Manifest = read_json(&manifest_path).map_err(|e| input(&manifest_path, e))?;
    let batch_path = dir.join(BATCH_FILE);
    let spec: BatchSpec = read_json(&batch_path)
        .map_err(|e| input(&batch_path, format!("not a batch description: {e}")))?;
    spec.validate().map_err(|m| input(&batch_path, m))?;
    if spec != manifest.arguments {
        return Err(input(
            &batch_path,
            format!(
                "differs from the arguments of {MANIFEST_FILE} ({})",
                differences(&spec, &manifest.arguments).join(", ")
            ),
        ));
    }
    if manifest.rows != spec.slice_rows() {
        return Err(input(
            &manifest_path,
            format!(
                "{} rows, the batch description calls for {}",
                manifest.rows,
                spec.slice_rows()
            ),
        ));
    }
    Ok((manifest, spec))
}

/// Checks that a table read whole matches its manifest entry.
pub(super) fn check_digest(
    dir: &Path,
    manifest: &Manifest,
    name: &str,
    got: &Digested,
) -> Result<(), ExperimentError> {
    let path = dir.join(name);
    match manifest.files.get(name) {
        Some(want) if want.sha256 == got.sha256 && want.bytes == got.bytes => Ok(()),
        Some(want) => Err(input(
            &path,
            format!(
                "{} bytes with SHA-256 {}, {MANIFEST_FILE} records {} bytes with {}: the file was changed or damaged",
                got.bytes, got.sha256, want.bytes, want.sha256
            ),
        )),
        None => Err(input(&path, format!("not listed in {MANIFEST_FILE}"))),
    }
}

/// Reads a finished batch folder into memory: its spec and its rows, checked against the spec
/// and the manifest. For small folders and tests; [`merge_into`](super::merge_into) streams.
///
/// # Errors
/// [`ExperimentError::Input`] naming the file, and the line where there is one, if a file is
/// missing, malformed, changed since the manifest, or the rows do not match the spec.
pub fn read_batch_dir(dir: &Path) -> Result<(BatchSpec, BatchResults), ExperimentError> {
    let (manifest, spec) = finished_folder(dir)?;
    let tables = Tables::new(&spec, dir.join(RESULTS_FILE), dir.join(TIMING_FILE))?;
    let mut rows = Vec::new();
    tables.each(&mut |r| {
        let Cells::Record(rec) = r.cells else {
            unreachable!("a table gives records")
        };
        rows.push(ResultRow {
            size: r.size,
            run: r.run,
            seed: scenario_seed(spec.seed, r.size, r.run),
            method: r.method.to_string(),
            point: r.point,
            cells: rec.iter().skip(KEYS.len()).map(String::from).collect(),
        });
        Ok(())
    })?;
    let mut timing = Vec::new();
    tables.each_timing(&mut |t| {
        timing.push(t.clone());
        Ok(())
    })?;
    let digests = tables.digests.borrow().clone();
    if let [Some(r), Some(t)] = &digests {
        check_digest(dir, &manifest, RESULTS_FILE, r)?;
        check_digest(dir, &manifest, TIMING_FILE, t)?;
    }
    let columns = tables.columns.clone();
    drop(tables);
    Ok((
        spec,
        BatchResults {
            columns,
            rows,
            timing,
        },
    ))
}

/// The fields in which two specs differ, for the message.
pub(super) fn differences(a: &BatchSpec, b: &BatchSpec) -> Vec<String> {
    let (a, b) = (
        serde_json::to_value(a).unwrap_or_default(),
        serde_json::to_value(b).unwrap_or_default(),
    );
    let (Some(a), Some(b)) = (a.as_object(), b.as_object()) else {
        return Vec::new();
    };
    a.keys()
        .chain(b.keys())
        .filter(|k| a.get(*k) != b.get(*k))
        .cloned()
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect()
}
