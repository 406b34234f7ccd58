//! Writes the built-in case study as TOML (how `scenarios/case-study.toml` is made):
//! `cargo run -p cacn --example write_case_study > scenarios/case-study.toml`.

fn main() {
    let scenario = cacn::case_study::case_study();
    match cacn::scenario::to_toml_string(&scenario) {
        Ok(text) => print!("{text}"),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
