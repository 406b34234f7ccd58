//! Reading and writing scenario files: TOML or JSON text, parsed with serde, validated, every
//! problem located by line and column.

use std::fmt;
use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

use super::Scenario;
use super::error::{Problem, ScenarioError};
use super::locate::{LineIndex, Tree};
use super::raw::RawScenario;
use super::validate::non_finite;
use crate::formats::bluesky;

/// The largest scenario file read (32 MiB, about 240,000 UAVs): a guard against being
/// pointed at a device or a huge unrelated file. Reading TOML takes about 35 bytes of memory
/// per byte of text (the parser's tokens and spanned tree; locating problems builds a second
/// tree), so this keeps reading a scenario under about 1.2 GB.
pub const MAX_FILE_BYTES: u64 = 32 << 20;

/// The text format of a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// TOML (`.toml`), the format users write.
    Toml,
    /// JSON (`.json`), the same structure, for programs.
    Json,
    /// A BlueSky scenario (`.scn`), imported by [`crate::formats::bluesky`]; read only.
    BlueSky,
}

impl Format {
    /// The format named by the file's extension (`.toml`, `.json`, `.scn`, any case), if any.
    pub fn from_extension(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?;
        if ext.eq_ignore_ascii_case("toml") {
            Some(Format::Toml)
        } else if ext.eq_ignore_ascii_case("json") {
            Some(Format::Json)
        } else if ext.eq_ignore_ascii_case("scn") {
            Some(Format::BlueSky)
        } else {
            None
        }
    }

    /// Guesses the format of a text without a telling extension: JSON if its first
    /// non-blank character is `{` (a TOML document cannot start so), TOML otherwise.
    pub fn sniff(text: &str) -> Self {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        if text.trim_start().starts_with('{') {
            Format::Json
        } else {
            Format::Toml
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Toml => "TOML",
            Format::Json => "JSON",
            Format::BlueSky => "BlueSky",
        })
    }
}

/// Reads, parses and validates the scenario file at `path`.
///
/// The format is chosen by the extension (`.toml`, `.json`, `.scn` for a BlueSky scenario,
/// imported by [`crate::formats::bluesky`]), or else by [`Format::sniff`]. Errors name the
/// file as given, with one [`Problem`] per fault: a file
/// that cannot be read, is empty, is not UTF-8 text or holds binary data; the first syntax
/// or type error (including misspelt keys) with its line and column; or else every
/// semantic problem of [`Scenario::validate`], each located at its value in the file.
///
/// # Errors
/// A [`ScenarioError`] for any of the above; the caller reports it as bad input.
pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
    load_with_bytes(path).map(|(scenario, _)| scenario)
}

/// [`load`], also returning the bytes read (for the scenario hash of `summary.json`). The path
/// `-` reads standard input (named `<stdin>` in errors; the format by [`Format::sniff`]).
///
/// # Errors
/// As [`load`].
pub fn load_with_bytes(path: &Path) -> Result<(Scenario, Vec<u8>), ScenarioError> {
    let stdin = path == Path::new("-");
    let file = if stdin {
        "<stdin>".to_owned()
    } else {
        path.display().to_string()
    };
    let fail = |message: String| ScenarioError::single(&file, Problem::new("", message));
    let bytes = if stdin {
        read_stdin_limited().map_err(fail)?
    } else {
        read_limited(path).map_err(fail)?
    };
    let text = decode(&bytes).map_err(|p| ScenarioError::single(&file, p))?;
    let format = if stdin {
        Format::sniff(text)
    } else {
        Format::from_extension(path).unwrap_or_else(|| Format::sniff(text))
    };
    let scenario = parse_str(text, format, &file)?;
    Ok((scenario, bytes))
}

/// The text of a scenario file (or of standard input for `-`), read as [`load`] reads it: at
/// most [`MAX_FILE_BYTES`], UTF-8, located errors; for readers of other formats (`cacn import
/// bluesky`).
///
/// # Errors
/// A [`ScenarioError`] naming the file: unreadable, too large, empty, not UTF-8.
pub fn read_text(path: &Path) -> Result<String, ScenarioError> {
    let stdin = path == Path::new("-");
    let file = if stdin {
        "<stdin>".to_owned()
    } else {
        path.display().to_string()
    };
    let fail = |message: String| ScenarioError::single(&file, Problem::new("", message));
    let bytes = if stdin {
        read_stdin_limited().map_err(fail)?
    } else {
        read_limited(path).map_err(fail)?
    };
    decode(&bytes)
        .map(str::to_owned)
        .map_err(|p| ScenarioError::single(&file, p))
}

/// Standard input, up to the size limit of a scenario file.
fn read_stdin_limited() -> Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    io::stdin()
        .lock()
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read: {e}"))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(format!(
            "larger than {} MiB: not a scenario file",
            MAX_FILE_BYTES >> 20
        ));
    }
    Ok(bytes)
}

/// Parses and validates a scenario held in memory, as [`load`] does for a file; `origin`
/// names it in the errors (a file name, `"<stdin>"`, `"built-in case study"`).
///
/// # Errors
/// A [`ScenarioError`] when the text is empty, holds binary data, has a syntax or type error,
/// or describes an invalid scenario (every problem of [`Scenario::validate`], located).
pub fn parse_str(text: &str, format: Format, origin: &str) -> Result<Scenario, ScenarioError> {
    let fail = |p: Problem| ScenarioError::single(origin, p);
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if format == Format::BlueSky {
        return bluesky::import_str(text, origin);
    }
    if text.trim().is_empty() {
        return Err(fail(Problem::new(
            "",
            if text.is_empty() {
                "the file is empty; a scenario needs at least one [[uav]]"
            } else {
                "the file holds only blank space; a scenario needs at least one [[uav]]"
            },
        )));
    }
    let index = LineIndex::new(text);
    if let Some(offset) = text.find('\0') {
        let (line, column) = index.line_col(offset);
        return Err(fail(
            Problem::new("", "binary data (a NUL byte), not a TOML or JSON text file")
                .at(line, column),
        ));
    }
    let raw: RawScenario = match format {
        Format::Toml => toml::from_str(text).map_err(|e| fail(toml_problem(text, &index, &e)))?,
        Format::Json => {
            serde_json::from_str(text).map_err(|e| fail(json_problem(text, &index, &e)))?
        }
        Format::BlueSky => return bluesky::import_str(text, origin),
    };
    let (scenario, placing) = raw.into_scenario();
    let mut problems = placing.merge(scenario.validate());
    if problems.is_empty() {
        return Ok(scenario);
    }
    Tree::parse(text, format).locate_all(&index, &mut problems);
    // In file order, as a compiler lists them; problems with no place in the file last.
    problems.sort_by_key(|p| (p.line.is_none(), p.line, p.column));
    Err(ScenarioError {
        file: origin.to_owned(),
        problems,
    })
}

/// The scenario as a TOML document: every parameter written out, so the file reads back as
/// exactly this scenario whatever the defaults become.
///
/// # Errors
/// When TOML cannot hold a value: a `params.seed` above 2^63 − 1 (TOML integers are
/// signed 64-bit). Non-finite numbers are written as `nan`/`inf` and read back as such.
pub fn to_toml_string(scenario: &Scenario) -> Result<String, ScenarioError> {
    let seed = scenario.params.seed;
    if i64::try_from(seed).is_err() {
        return Err(ScenarioError::single(
            scenario.display_name(),
            Problem::new(
                "params.seed",
                format!("TOML integers are at most {}, got {seed}", i64::MAX),
            ),
        ));
    }
    toml::to_string(scenario).map_err(|e| {
        ScenarioError::single(
            scenario.display_name(),
            Problem::new("", format!("cannot write TOML: {e}")),
        )
    })
}

/// The scenario as pretty-printed JSON, each point on one line (`"start": [0.0, 0.0, 100.0]`);
/// it reads back as exactly this scenario.
///
/// # Errors
/// When a number is NaN or infinite: JSON has no such numbers (serde_json would silently
/// write `null`), so each such field is reported.
pub fn to_json_string(scenario: &Scenario) -> Result<String, ScenarioError> {
    let mut problems = non_finite(scenario);
    if !problems.is_empty() {
        for p in &mut problems {
            p.message = format!("JSON cannot represent it: {}", p.message);
        }
        return Err(ScenarioError {
            file: scenario.display_name().to_owned(),
            problems,
        });
    }
    serde_json::to_string_pretty(scenario)
        .map(|json| inline_number_arrays(&json))
        .map_err(|e| {
            ScenarioError::single(
                scenario.display_name(),
                Problem::new("", format!("cannot write JSON: {e}")),
            )
        })
}

/// Puts each array of numbers of pretty-printed JSON on one line: serde_json spreads a point
/// over five lines, which makes a scenario of many UAVs hard to read.
fn inline_number_arrays(json: &str) -> String {
    let is_numeric = |c: char| c.is_ascii_digit() || "+-.eE,".contains(c) || c.is_whitespace();
    let mut out = String::with_capacity(json.len());
    let mut in_string = false;
    let mut escaped = false;
    let mut rest = json;
    while let Some(c) = rest.chars().next() {
        rest = &rest[c.len_utf8()..];
        if in_string {
            out.push(c);
            match c {
                _ if escaped => escaped = false,
                '\\' => escaped = true,
                '"' => in_string = false,
                _ => {}
            }
            continue;
        }
        match c {
            '"' => in_string = true,
            '[' => {
                if let Some(end) = rest.find(']')
                    && rest[..end].chars().all(is_numeric)
                    && rest[..end].chars().any(|c| c.is_ascii_digit())
                {
                    let items: Vec<&str> = rest[..end].split(',').map(str::trim).collect();
                    out.push('[');
                    out.push_str(&items.join(", "));
                    out.push(']');
                    rest = &rest[end + 1..];
                    continue;
                }
            }
            _ => {}
        }
        out.push(c);
    }
    out
}

/// Reads at most [`MAX_FILE_BYTES`], turning I/O errors into plain sentences.
fn read_limited(path: &Path) -> Result<Vec<u8>, String> {
    let describe = |e: io::Error| match e.kind() {
        io::ErrorKind::NotFound => "no such file".to_owned(),
        io::ErrorKind::PermissionDenied => "cannot read: permission denied".to_owned(),
        io::ErrorKind::IsADirectory => "is a directory, not a scenario file".to_owned(),
        _ => format!("cannot read: {e}"),
    };
    let file = File::open(path).map_err(describe)?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err("is a directory, not a scenario file".to_owned());
    }
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(describe)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(format!(
            "larger than {} MiB: not a scenario file",
            MAX_FILE_BYTES >> 20
        ));
    }
    Ok(bytes)
}

/// The bytes as text, or a located problem: empty, not UTF-8.
fn decode(bytes: &[u8]) -> Result<&str, Problem> {
    if bytes.is_empty() {
        return Err(Problem::new(
            "",
            "the file is empty; a scenario needs at least one [[uav]]",
        ));
    }
    std::str::from_utf8(bytes).map_err(|e| {
        let good = e.valid_up_to();
        // The prefix is valid UTF-8 by construction; an empty one is the fallback.
        let prefix = std::str::from_utf8(&bytes[..good]).unwrap_or_default();
        let (line, column) = LineIndex::new(prefix).line_col(good);
        let byte = bytes
            .get(good)
            .map_or_else(String::new, |b| format!(" (byte 0x{b:02x})"));
        Problem::new(
            "",
            format!(
                "not UTF-8 text{byte}: binary data, or a text encoding other than UTF-8; \
                 a scenario is a TOML or JSON text file"
            ),
        )
        .at(line, column)
    })
}

/// A toml error as a problem: its span gives the line, column and (through the document's
/// keys) the field.
fn toml_problem(text: &str, index: &LineIndex<'_>, e: &toml::de::Error) -> Problem {
    let message = e.message().trim().to_owned();
    let Some(span) = e.span() else {
        return Problem::new("", message);
    };
    let field = Tree::parse(text, Format::Toml)
        .field_at(span.start)
        .map(|(field, _)| field)
        .unwrap_or_default();
    let (line, column) = index.line_col(span.start);
    let (field, message) = explain(field, message, Format::Toml);
    Problem::new(field, message).at(line, column)
}

/// A serde_json error as a problem, located. The field is found in a lenient parse of the
/// text (which also lets `NaN` and `Infinity` be named as such); a type error is placed at
/// the start of its field rather than at the last byte serde_json read.
fn json_problem(text: &str, index: &LineIndex<'_>, e: &serde_json::Error) -> Problem {
    let full = e.to_string();
    let mut message = match full.rsplit_once(" at line ") {
        Some((head, _)) => head.to_owned(),
        None => full,
    };
    if e.line() == 0 {
        return Problem::new("", message);
    }
    let mut offset = index.offset_of_json_position(e.line(), e.column());
    let found = Tree::parse(text, Format::Json).field_at(offset);
    if e.is_syntax()
        && let Some(word) = non_finite_literal_near(text, offset)
    {
        message = format!("{word} is not a JSON number: numbers must be finite");
    }
    let field = match found {
        Some((field, start)) => {
            if e.is_data() {
                offset = start;
            }
            field
        }
        None => String::new(),
    };
    let (line, column) = index.line_col(offset);
    let (field, message) = explain(field, message, Format::Json);
    Problem::new(field, message).at(line, column)
}

/// Makes serde's messages about the structure more useful: a missing field is named in the
/// path (serde reports it at its table), a misspelt key gets a suggestion, and a single
/// `uav` table is told to be a list of them.
fn explain(field: String, message: String, format: Format) -> (String, String) {
    if let Some(name) = backticked_after(&message, "missing field `") {
        let field = if field.is_empty() {
            name.to_owned()
        } else {
            format!("{field}.{name}")
        };
        return (field, message);
    }
    if let Some(name) = backticked_after(&message, "unknown field `") {
        let expected = message
            .split_once("expected")
            .map(|(_, list)| list.split('`').skip(1).step_by(2).collect::<Vec<_>>())
            .unwrap_or_default();
        if let Some(best) = closest(name, &expected) {
            let message = format!("unknown field `{name}`; did you mean `{best}`?");
            return (field, message);
        }
        return (field, message);
    }
    if field == "uav" && message.contains("expected a sequence") {
        let hint = match format {
            Format::Toml => "write each UAV as a [[uav]] table (double brackets)",
            Format::Json | Format::BlueSky => "`uav` is an array of UAV objects",
        };
        let message = format!("{message}: {hint}");
        return (field, message);
    }
    (field, message)
}

/// The name between the backticks that follow `lead` at the start of `message`.
fn backticked_after<'m>(message: &'m str, lead: &str) -> Option<&'m str> {
    message
        .strip_prefix(lead)?
        .split_once('`')
        .map(|(name, _)| name)
}

/// The candidate nearest to `name` by edit distance, if near enough to be a misspelling.
fn closest<'c>(name: &str, candidates: &[&'c str]) -> Option<&'c str> {
    let limit = (name.chars().count() / 3).clamp(1, 3);
    candidates
        .iter()
        .map(|c| (edit_distance(name, c), *c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// Levenshtein distance in characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let up = row[j + 1];
            row[j + 1] = (up + 1).min(row[j] + 1).min(diag + usize::from(ca != cb));
            diag = up;
        }
    }
    row[b.len()]
}

/// `NaN`, `Infinity` or `-Infinity` starting at or just before `offset` (serde_json points
/// at its first or second character).
fn non_finite_literal_near(text: &str, offset: usize) -> Option<&'static str> {
    const WORDS: [&str; 5] = ["-Infinity", "Infinity", "NaN", "-inf", "inf"];
    let from = offset.saturating_sub(2);
    (from..=offset.min(text.len())).find_map(|at| {
        let rest = text.get(at..)?;
        WORDS.into_iter().find(|w| rest.starts_with(w))
    })
}
