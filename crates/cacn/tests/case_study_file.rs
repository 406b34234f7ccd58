//! The shipped `scenarios/case-study.toml` is the built-in case study.

use std::path::Path;

#[test]
fn shipped_case_study_equals_the_built_in_one() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/case-study.toml");
    let loaded = cacn::scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded, cacn::case_study::case_study());
}
