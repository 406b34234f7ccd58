//! A run's [`Summary`] as the cells of a CSV row, and the little CSV reading and writing a
//! batch needs.

use serde::de::{Deserializer, IgnoredAny, MapAccess, Visitor};
use serde_json::Value;

use crate::metrics::Summary;

/// The key columns of `results.csv` and `timing.csv`.
pub(crate) const KEYS: [&str; 4] = ["size", "run", "seed", "method"];
/// The keys of `summary.json` that are wall times, not deterministic: they go to
/// `timing.csv`, not `results.csv`.
pub const TIMING_KEYS: [&str; 3] = ["compute_s", "detect_s", "resolve_s"];

/// Keys of `summary.json` left out of `results.csv` besides [`TIMING_KEYS`]: `method` (already
/// a key column) and the per-UAV extra times (a list, not one value).
const SKIPPED: [&str; 2] = ["method", "extra_time_per_uav_s"];

fn skipped(key: &str) -> bool {
    SKIPPED.contains(&key) || TIMING_KEYS.contains(&key)
}

/// A value that fits one cell: a scalar, or an array of scalars (written joined by `;`).
fn is_cell(value: &Value) -> bool {
    match value {
        Value::Array(items) => items
            .iter()
            .all(|v| !matches!(v, Value::Array(_) | Value::Object(_))),
        Value::Object(_) => false,
        _ => true,
    }
}

/// The keys of [`Summary`] in declaration order, as `summary.json` writes them.
fn ordered_keys(summary: &Summary) -> Vec<String> {
    struct Keys;
    impl<'de> Visitor<'de> for Keys {
        type Value = Vec<String>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("an object")
        }
        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
            let mut keys = Vec::new();
            while let Some((k, IgnoredAny)) = map.next_entry::<String, IgnoredAny>()? {
                keys.push(k);
            }
            Ok(keys)
        }
    }
    let text = serde_json::to_string(summary).expect("a Summary always serialises");
    let mut de = serde_json::Deserializer::from_str(&text);
    de.deserialize_map(Keys)
        .expect("a Summary serialises to an object")
}

/// The metric columns of `results.csv`, after `size,run,seed,method`: every key of
/// `summary.json` in its order, except `method`, the per-UAV list and [`TIMING_KEYS`].
pub fn metric_columns() -> Vec<String> {
    ordered_keys(&Summary::default())
        .into_iter()
        .filter(|k| !skipped(k))
        .collect()
}

/// The cells of [`metric_columns`] for `summary`: integers as integers, other numbers in the
/// shortest form that reads back to the same `f64`, `null` as an empty cell, pairs joined by
/// `;`, anything else (a field added to [`Summary`] later that is not one value) as compact
/// JSON.
pub fn metric_cells(summary: &Summary) -> Vec<String> {
    let value = serde_json::to_value(summary).expect("a Summary always serialises");
    ordered_keys(summary)
        .into_iter()
        .filter(|k| !skipped(k))
        .map(|k| cell(&value[k.as_str()]))
        .collect()
}

/// One value as a cell.
fn cell(value: &Value) -> String {
    match value {
        Value::Null => String::new(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => {
            if let Some(u) = n.as_u64() {
                u.to_string()
            } else if let Some(i) = n.as_i64() {
                i.to_string()
            } else {
                number(n.as_f64().unwrap_or(f64::NAN))
            }
        }
        Value::String(s) => s.clone(),
        Value::Array(items) if is_cell(value) => {
            items.iter().map(cell).collect::<Vec<_>>().join(";")
        }
        Value::Array(_) | Value::Object(_) => value.to_string(),
    }
}

/// A number in the shortest decimal form that reads back to the same `f64`, zero without a
/// sign; empty if not finite.
pub(crate) fn number(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.is_finite() {
        format!("{x}")
    } else {
        String::new()
    }
}

/// An optional number: empty for `None`.
pub(crate) fn opt_number(x: Option<f64>) -> String {
    x.map(number).unwrap_or_default()
}

/// Appends one CSV record (RFC 4180 through the `csv` crate: fields with a comma, quote or
/// line break are quoted).
pub(crate) fn push_record<S: AsRef<str>>(out: &mut String, fields: &[S]) {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_writer(Vec::new());
    // Writing to memory cannot fail; the bytes are the UTF-8 of the fields and separators.
    if w.write_record(fields.iter().map(|f| f.as_ref().as_bytes()))
        .is_ok()
        && let Ok(bytes) = w.into_inner()
    {
        out.push_str(&String::from_utf8_lossy(&bytes));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_follow_summary_json_and_skip_lists_and_timing() {
        let cols = metric_columns();
        assert_eq!(cols[0], "scenario");
        for k in [
            "uav_count",
            "los_events",
            "conflicts",
            "maneuvers",
            "rtf_mean",
            "extra_time_s",
            "ipr",
        ] {
            assert!(cols.iter().any(|c| c == k), "{k} missing from {cols:?}");
        }
        for k in [
            "method",
            "extra_time_per_uav_s",
            "compute_s",
            "detect_s",
            "resolve_s",
        ] {
            assert!(!cols.iter().any(|c| c == k), "{k} should be skipped");
        }
        // Every other key of summary.json is a column, and one value of a real run.
        let value = serde_json::to_value(Summary::default()).unwrap();
        let n_keys = value.as_object().unwrap().len();
        assert_eq!(cols.len(), n_keys - SKIPPED.len() - TIMING_KEYS.len());
        let run = crate::sim::run(
            &crate::case_study::case_study(),
            crate::resolve::resolver_by_name("contraction", 1)
                .unwrap()
                .as_mut(),
        );
        let value = serde_json::to_value(&run.summary).unwrap();
        for c in &cols {
            assert!(
                is_cell(&value[c.as_str()]),
                "{c} is not one value: {}",
                value[c.as_str()]
            );
        }
        assert_eq!(metric_cells(&run.summary).len(), cols.len());
    }

    #[test]
    fn cells_round_trip_numbers_exactly() {
        let s = Summary {
            extra_time_s: 0.1 + 0.2,
            rtf_mean: 1e-7,
            ipr: None,
            los_time_s: -0.0,
            min_separation_pair: Some(("UAV1".into(), "UAV9".into())),
            ..Summary::default()
        };
        let cols = metric_columns();
        let cells = metric_cells(&s);
        let at = |k: &str| &cells[cols.iter().position(|c| c == k).unwrap()];
        assert_eq!(at("extra_time_s").parse::<f64>().unwrap(), 0.1 + 0.2);
        assert_eq!(at("rtf_mean"), "0.0000001");
        assert_eq!(at("ipr"), "");
        assert_eq!(at("los_time_s"), "0");
        assert_eq!(at("min_separation_pair"), "UAV1;UAV9");
    }

    #[test]
    fn csv_quotes_only_what_needs_it() {
        let mut out = String::new();
        push_record(&mut out, &["a", "b,c", "say \"hi\"", ""]);
        push_record(&mut out, &["x\ny", "2", "3", "4"]);
        assert_eq!(out, "a,\"b,c\",\"say \"\"hi\"\"\",\n\"x\ny\",2,3,4\n");
    }
}
