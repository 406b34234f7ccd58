//! The command line's option parsers on arbitrary arguments: `cacn`'s own clap definition
//! (every subcommand, flag, value parser and conflict), then the option checks that run
//! before any work (`cacn_cli::check`: generate's family options and counts, batch's
//! description, detect's thresholds). Arguments are the input split at NUL bytes. Nothing is
//! read or written; it never panics.
#![no_main]

use std::sync::Mutex;

use clap::{CommandFactory, FromArgMatches};
use libfuzzer_sys::fuzz_target;

/// The command definition, built once: `Cli::try_parse_from` builds it again for every input,
/// which cost more than parsing (1,000 inputs/s). Parsing a built command keeps no state
/// between calls, so the result is the same as `try_parse_from`'s.
static COMMAND: Mutex<Option<clap::Command>> = Mutex::new(None);

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let args = std::iter::once("cacn").chain(text.split('\0'));
    let mut guard = COMMAND.lock().unwrap_or_else(|e| e.into_inner());
    let command = guard.get_or_insert_with(|| {
        let mut c = cacn_cli::Cli::command();
        c.build();
        c
    });
    let parsed = command
        .try_get_matches_from_mut(args)
        .and_then(|m| cacn_cli::Cli::from_arg_matches(&m));
    drop(guard);
    match parsed {
        Ok(cli) => {
            if let Err(e) = cacn_cli::check(&cli) {
                assert!(matches!(e.code, 1 | 2));
                assert!(!e.message.is_empty());
            }
        }
        Err(e) => {
            let _ = e.render();
        }
    }
});
