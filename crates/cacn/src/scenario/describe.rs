//! A human-readable summary of a scenario, what `cacn validate` prints.

use std::fmt::Write as _;

use serde_json::Value;

use super::Scenario;
use crate::params::Params;

/// The scenario in a few lines: its name, the number of UAVs, the parameters that differ
/// from the defaults (so a reader sees what this scenario changes), and a table of the UAVs
/// with start, goal, speed, straight-route length and nominal flight time.
///
/// Meant for people, not programs: the layout may change; use
/// [`to_json_string`](super::to_json_string) for a stable form.
///
/// # Examples
/// ```
/// use cacn::scenario::{Format, describe, parse_str};
///
/// let s = parse_str(
///     "[[uav]]\nid = \"A\"\nstart = [0, 0, 100]\ngoal = [1000, 0, 100]\n",
///     Format::Toml,
///     "example",
/// )
/// .unwrap();
/// let text = describe(&s);
/// assert!(text.contains("UAVs: 1"));
/// assert!(text.contains("100.0")); // nominal time (s) at the default 10 m/s
/// ```
pub fn describe(scenario: &Scenario) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "scenario: {}", scenario.display_name());
    let _ = writeln!(out, "UAVs: {}", scenario.uavs.len());
    let changed = changed_params(&scenario.params);
    if changed.is_empty() {
        out.push_str("parameters: all defaults\n");
    } else {
        out.push_str("parameters that differ from the defaults:\n");
        for (key, value, default) in changed {
            let _ = writeln!(out, "  {key} = {value} (default {default})");
        }
    }
    let d = &scenario.disturbance;
    if !d.is_default() {
        out.push_str("disturbance ([disturbance]):\n");
        let default = crate::disturbance::Disturbance::default();
        let stale = d
            .stale_after_s
            .map_or_else(|| "never".to_owned(), |s| format!("{s}"));
        let lines = [
            (
                "position_noise_m",
                format!("{}", d.position_noise_m),
                default.position_noise_m.to_string(),
            ),
            (
                "velocity_noise_mps",
                format!("{}", d.velocity_noise_mps),
                default.velocity_noise_mps.to_string(),
            ),
            (
                "latency_s",
                format!("{}", d.latency_s),
                default.latency_s.to_string(),
            ),
            (
                "dropout_prob",
                format!("{}", d.dropout_prob),
                default.dropout_prob.to_string(),
            ),
            ("stale_after_s", stale, "never".to_owned()),
            (
                "wind_mps",
                format!("[{}, {}]", d.wind_mps[0], d.wind_mps[1]),
                "[0, 0]".to_owned(),
            ),
            (
                "gust_mps",
                format!("{}", d.gust_mps),
                default.gust_mps.to_string(),
            ),
            (
                "gust_tau_s",
                format!("{}", d.gust_tau_s),
                default.gust_tau_s.to_string(),
            ),
            (
                "command_delay_s",
                format!("{}", d.command_delay_s),
                default.command_delay_s.to_string(),
            ),
        ];
        for (key, value, default) in lines {
            if value != default {
                let _ = writeln!(out, "  {key} = {value} (default {default})");
            }
        }
    }
    let passive: Vec<&str> = scenario
        .uavs
        .iter()
        .filter(|u| !u.cooperative)
        .map(|u| u.id.as_str())
        .collect();
    if !passive.is_empty() {
        const SHOWN: usize = 10;
        let mut names: Vec<String> = passive.iter().take(SHOWN).map(|id| clip(id)).collect();
        if passive.len() > SHOWN {
            names.push(format!("and {} more", passive.len() - SHOWN));
        }
        let _ = writeln!(
            out,
            "non-cooperative UAVs (fly their routes, ignore commands): {} ({})",
            passive.len(),
            names.join(", ")
        );
    }
    if scenario.uavs.is_empty() {
        return out;
    }
    let header = [
        "id",
        "start (m)",
        "goal (m)",
        "speed (m/s)",
        "route (m)",
        "nominal time (s)",
    ];
    let rows: Vec<[String; 6]> = scenario
        .uavs
        .iter()
        .enumerate()
        .map(|(i, u)| {
            [
                clip(&u.id),
                point(u.start.to_array()),
                point(u.goal.to_array()),
                format!("{:.1}", scenario.speed_of(i)),
                format!("{:.1}", scenario.route_length(i)),
                format!("{:.1}", scenario.nominal_time_s(i)),
            ]
        })
        .collect();
    let mut widths = header.map(str::len);
    for row in &rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let mut line = |cells: &[&str]| {
        let mut text = String::new();
        for (k, (cell, w)) in cells.iter().zip(widths).enumerate() {
            if k > 0 {
                text.push_str("  ");
            }
            // Text left-aligned, numbers right-aligned.
            if k < 3 {
                let _ = write!(text, "{cell:<w$}");
            } else {
                let _ = write!(text, "{cell:>w$}");
            }
        }
        out.push_str(text.trim_end());
        out.push('\n');
    };
    line(&header);
    for row in &rows {
        line(&row.each_ref().map(String::as_str));
    }
    out
}

/// The widest cell of the table (characters); a longer one is cut, ending in `…`. Keeps the
/// table readable, and the padding width within what `format!` takes (a width of 65,536 or
/// more panics).
const MAX_CELL_CHARS: usize = 40;

fn clip(text: &str) -> String {
    if text.chars().count() <= MAX_CELL_CHARS {
        text.to_owned()
    } else {
        let mut cut: String = text.chars().take(MAX_CELL_CHARS - 1).collect();
        cut.push('…');
        cut
    }
}

fn point(p: [f64; 3]) -> String {
    format!("({:.1}, {:.1}, {:.1})", p[0], p[1], p[2])
}

/// `(key, value, default)` for each parameter that differs from [`Params::default`], keys
/// dotted for nested tables (`sense_weights.intruders`), sorted by key. Going through
/// serde keeps this in step with `Params` as fields are added (a non-finite value, which
/// JSON cannot hold, shows as `none`).
fn changed_params(params: &Params) -> Vec<(String, String, String)> {
    let (Ok(Value::Object(now)), Ok(Value::Object(default))) = (
        serde_json::to_value(params),
        serde_json::to_value(Params::default()),
    ) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut push = |key: String, v: &Value, d: Option<&Value>| {
        if Some(v) != d {
            let d = d.map_or_else(|| "none".to_owned(), show);
            out.push((key, show(v), d));
        }
    };
    for (key, v) in &now {
        match (v, default.get(key)) {
            (Value::Object(inner), Some(Value::Object(inner_default))) => {
                for (k, v) in inner {
                    push(format!("{key}.{k}"), v, inner_default.get(k));
                }
            }
            (v, d) => push(key.clone(), v, d),
        }
    }
    out
}

fn show(v: &Value) -> String {
    match v {
        Value::Null => "none".to_owned(),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}
