//! The files of a batch folder: streaming the rows into it, resuming, finishing it (the
//! statistics, the plots, the manifest) ([`write`]), reading it back ([`read`]) and merging
//! shards ([`merge`]). The names of the files are [`super::folder`]'s.

mod merge;
mod read;
mod write;

pub use merge::merge_into;
pub use read::read_batch_dir;
pub use write::{CHECKPOINT_INTERVAL, Finished, FolderOptions, run_batch_into, write_batch};

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    use crate::experiment::folder::{BATCH_FILE, RESULTS_FILE};
    use crate::experiment::run_batch;
    use crate::experiment::{BatchSpec, ExperimentError};

    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("cacn-batch-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn tiny() -> BatchSpec {
        BatchSpec {
            sizes: vec![3],
            runs: 2,
            methods: vec!["degree".into(), "none".into()],
            ..BatchSpec::default()
        }
    }

    #[test]
    fn written_folder_reads_back_to_the_same_results() {
        let spec = tiny();
        let results = run_batch(&spec, &|_| {}).unwrap();
        let dir = temp_dir("roundtrip");
        write_batch(&dir, &spec, &results).unwrap();
        let (spec2, results2) = read_batch_dir(&dir).unwrap();
        assert_eq!(spec2, spec);
        assert_eq!(results2, results);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_folder_with_a_missing_or_altered_row_is_refused() {
        let spec = tiny();
        let results = run_batch(&spec, &|_| {}).unwrap();
        let dir = temp_dir("altered");
        write_batch(&dir, &spec, &results).unwrap();
        let path = dir.join(RESULTS_FILE);
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        std::fs::write(&path, lines[..lines.len() - 1].join("\n") + "\n").unwrap();
        let err = read_batch_dir(&dir).unwrap_err().to_string();
        assert!(
            err.contains("3 rows") && err.contains("calls for 4"),
            "{err}"
        );
        let swapped = text.replacen(",degree,", ",none,", 1);
        std::fs::write(&path, swapped).unwrap();
        let err = read_batch_dir(&dir).unwrap_err().to_string();
        assert!(err.contains("line 2") && err.contains("expected"), "{err}");
        // Same rows, one digit changed: only the checksum sees it.
        std::fs::write(&path, text.replacen(",0,", ",1,", 1)).unwrap();
        let err = read_batch_dir(&dir).unwrap_err().to_string();
        assert!(err.contains("SHA-256"), "{err}");
        std::fs::write(dir.join(BATCH_FILE), "{\"sizes\": [3]}").unwrap();
        assert!(matches!(
            read_batch_dir(&dir),
            Err(ExperimentError::Input { .. })
        ));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
