//! The TOML and JSON scenario reader on arbitrary text: it never panics, and whatever it
//! accepts is written back (TOML and JSON) and read again unchanged.
#![no_main]

use cacn::scenario::{Format, parse_str, to_json_string, to_toml_string};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    let format = if selector & 1 == 0 {
        Format::Toml
    } else {
        Format::Json
    };
    let Ok(scenario) = parse_str(text, format, "fuzz") else {
        return;
    };
    if let Ok(toml) = to_toml_string(&scenario) {
        let again = parse_str(&toml, Format::Toml, "fuzz-rt").expect("written TOML reads back");
        assert_eq!(again, scenario, "TOML round trip");
    }
    let json = to_json_string(&scenario).expect("a valid scenario has only finite numbers");
    let again = parse_str(&json, Format::Json, "fuzz-rt").expect("written JSON reads back");
    assert_eq!(again, scenario, "JSON round trip");
});
