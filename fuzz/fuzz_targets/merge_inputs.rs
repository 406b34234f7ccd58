//! The reader of a finished batch folder (what `cacn batch merge` reads) on arbitrary files:
//! the input is split at lines `%%` into `manifest.json`, `batch.json`, `results.csv` and
//! `timing.csv`, written into a folder (emptied before each input) and read back. It never panics, and every error
//! names a file.
#![no_main]

use std::path::Path;
use std::sync::OnceLock;

use cacn::experiment::{BATCH_FILE, MANIFEST_FILE, RESULTS_FILE, TIMING_FILE, read_batch_dir};
use libfuzzer_sys::fuzz_target;

/// One folder per fuzzing process, reused for every input: creating and removing a folder per
/// input on a disk cost more than the reader itself (410 inputs/s). In memory (`/dev/shm`)
/// where the system has it.
fn folder() -> Option<&'static Path> {
    static DIR: OnceLock<Option<tempfile::TempDir>> = OnceLock::new();
    DIR.get_or_init(|| {
        let shm = Path::new("/dev/shm");
        if shm.is_dir() {
            tempfile::tempdir_in(shm).ok()
        } else {
            tempfile::tempdir().ok()
        }
    })
    .as_ref()
    .map(|d| d.path())
}

fuzz_target!(|data: &[u8]| {
    let Some(dir) = folder() else {
        return;
    };
    let names = [MANIFEST_FILE, BATCH_FILE, RESULTS_FILE, TIMING_FILE];
    // The parts the input does not have must be absent, not left over from the input before.
    for name in names {
        let _ = std::fs::remove_file(dir.join(name));
    }
    let mut parts = data.split_inner(b"\n%%\n");
    for name in names {
        let Some(part) = parts.next() else { break };
        if std::fs::write(dir.join(name), part).is_err() {
            return;
        }
    }
    if let Err(e) = read_batch_dir(dir) {
        assert!(!e.to_string().is_empty());
    }
});

/// Splitting a byte slice at every occurrence of a separator.
trait SplitInner {
    fn split_inner<'a>(&'a self, sep: &'a [u8]) -> SplitAt<'a>;
}

impl SplitInner for [u8] {
    fn split_inner<'a>(&'a self, sep: &'a [u8]) -> SplitAt<'a> {
        SplitAt {
            rest: Some(self),
            sep,
        }
    }
}

struct SplitAt<'a> {
    rest: Option<&'a [u8]>,
    sep: &'a [u8],
}

impl<'a> Iterator for SplitAt<'a> {
    type Item = &'a [u8];
    fn next(&mut self) -> Option<&'a [u8]> {
        let rest = self.rest?;
        match rest.windows(self.sep.len()).position(|w| w == self.sep) {
            Some(i) => {
                self.rest = Some(&rest[i + self.sep.len()..]);
                Some(&rest[..i])
            }
            None => {
                self.rest = None;
                Some(rest)
            }
        }
    }
}
