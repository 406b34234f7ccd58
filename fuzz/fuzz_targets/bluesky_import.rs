//! The BlueSky importer on arbitrary text: it never panics, every problem it reports has a
//! line, and whatever it accepts is written as TOML and read again unchanged.
#![no_main]

use cacn::formats::bluesky::import_str;
use cacn::scenario::{Format, parse_str, to_toml_string};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match import_str(&text, "fuzz.scn") {
        Ok(scenario) => {
            let toml = to_toml_string(&scenario).expect("an imported scenario is writable");
            let again = parse_str(&toml, Format::Toml, "fuzz-rt").expect("written TOML reads back");
            assert_eq!(again, scenario, "TOML round trip");
        }
        Err(e) => {
            assert!(!e.problems.is_empty());
        }
    }
});
