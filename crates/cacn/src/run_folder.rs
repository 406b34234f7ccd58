//! Reading a run's output folder back (the inverse of [`crate::output`]), so that its plots
//! and replay page can be drawn again from the files alone (`cacn plot DIR`).
//!
//! What the files do not hold is approximated, and only the drawing depends on it: the
//! starts are the first positions, the goals the last ones (the goal itself for a UAV that
//! arrived).

use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::math::Vec3;
use crate::metrics::Summary;
use crate::params::Params;
use crate::picture::Mode;
use crate::picture::Sense;
use crate::picture::{Event, EventKind};
use crate::sim::{EdgeSpan, NetworkSnapshot, RunResult, TrajectoryRow};

/// Why a run folder could not be read: the file, the line (0 when the whole file) and what is
/// wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{}: {message}", file.display(), if *line > 0 { format!(":{line}") } else { String::new() })]
pub struct ReadError {
    /// The file.
    pub file: PathBuf,
    /// The line, from 1; 0 for the file as a whole.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

fn err(file: &Path, line: usize, message: impl Into<String>) -> ReadError {
    ReadError {
        file: file.to_path_buf(),
        line,
        message: message.into(),
    }
}

/// Reads the run folder `dir`: `trajectories.csv` and `summary.json` are needed;
/// `events.jsonl`, `edges.csv` and `network.json` are read when present.
///
/// # Errors
/// A [`ReadError`] naming the file and line of the first problem: a missing required file or
/// column, a cell that is not a number, an unknown mode, an event naming an unknown UAV.
pub fn read_run_folder(dir: &Path) -> Result<RunResult, ReadError> {
    let summary_path = dir.join("summary.json");
    let text =
        fs::read_to_string(&summary_path).map_err(|e| err(&summary_path, 0, e.to_string()))?;
    let value: Value =
        serde_json::from_str(&text).map_err(|e| err(&summary_path, e.line(), e.to_string()))?;
    let summary: Summary =
        serde_json::from_value(value.clone()).map_err(|e| err(&summary_path, 0, e.to_string()))?;
    let params: Params = match value.get("params") {
        Some(p) => serde_json::from_value(p.clone())
            .map_err(|e| err(&summary_path, 0, format!("params: {e}")))?,
        None => Params::default(),
    };
    let disturbance = match value.get("disturbance") {
        Some(d) => serde_json::from_value(d.clone())
            .map_err(|e| err(&summary_path, 0, format!("disturbance: {e}")))?,
        None => crate::disturbance::Disturbance::default(),
    };
    let non_cooperative: Vec<String> = match value.get("non_cooperative") {
        Some(d) => serde_json::from_value(d.clone())
            .map_err(|e| err(&summary_path, 0, format!("non_cooperative: {e}")))?,
        None => Vec::new(),
    };

    let traj = dir.join("trajectories.csv");
    let (ids, rows) = read_trajectories(&traj)?;
    let index: HashMap<&str, usize> = ids
        .iter()
        .enumerate()
        .map(|(i, s)| (s.as_str(), i))
        .collect();
    let n = ids.len();
    let mut starts = vec![Vec3::ZERO; n];
    let mut goals = vec![Vec3::ZERO; n];
    let mut seen = vec![false; n];
    for r in &rows {
        if !seen[r.uav] {
            starts[r.uav] = r.pos;
            seen[r.uav] = true;
        }
        goals[r.uav] = r.pos;
    }

    let events_path = dir.join("events.jsonl");
    let events = if events_path.exists() {
        read_events(&events_path, &index)?
    } else {
        Vec::new()
    };
    let edges_path = dir.join("edges.csv");
    let edges = if edges_path.exists() {
        read_edges(&edges_path, &index)?
    } else {
        Vec::new()
    };
    let network_path = dir.join("network.json");
    let first_alert = if network_path.exists() {
        Some(read_network(&network_path, &index)?)
    } else {
        None
    };
    Ok(RunResult {
        scenario: summary.scenario.clone(),
        method: summary.method.clone(),
        ids,
        params,
        disturbance,
        non_cooperative,
        starts,
        goals,
        rows,
        events,
        edges,
        first_alert,
        summary,
    })
}

/// The mode named `s` in `trajectories.csv`.
fn mode(s: &str) -> Option<Mode> {
    Some(match s {
        "cruise" => Mode::Cruise,
        "avoid" => Mode::Avoid,
        "return" => Mode::Return,
        "arrived" => Mode::Arrived,
        _ => return None,
    })
}

/// The sense named `s`.
fn sense(s: &str) -> Option<Sense> {
    match s {
        "climb" => Some(Sense::Climb),
        "descend" => Some(Sense::Descend),
        _ => None,
    }
}

fn read_trajectories(path: &Path) -> Result<(Vec<String>, Vec<TrajectoryRow>), ReadError> {
    let mut reader = csv::ReaderBuilder::new()
        .from_path(path)
        .map_err(|e| err(path, 0, e.to_string()))?;
    let header = reader
        .headers()
        .map_err(|e| err(path, 1, e.to_string()))?
        .clone();
    let col = |name: &str| header.iter().position(|h| h == name);
    let need = |name: &str| col(name).ok_or_else(|| err(path, 1, format!("no column `{name}`")));
    let (ct, cid, cx, cy, cz) = (need("t")?, need("id")?, need("x")?, need("y")?, need("z")?);
    let (cvx, cvy, cvz, cmode) = (need("vx")?, need("vy")?, need("vz")?, need("mode")?);
    let (cpitch, ctrack, csense) = (col("pitch"), col("track_deg"), col("sense"));
    let (cstrength, capp, ccost, ckey) = (
        col("strength"),
        col("approaching_time_s"),
        col("time_cost_s"),
        col("key_node"),
    );
    let mut ids: Vec<String> = Vec::new();
    let mut index: HashMap<String, usize> = HashMap::new();
    let mut rows = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let line = k + 2;
        let record = record.map_err(|e| err(path, line, e.to_string()))?;
        let num = |c: usize, name: &str| -> Result<f64, ReadError> {
            let cell = record.get(c).unwrap_or("");
            cell.trim()
                .parse::<f64>()
                .map_err(|_| err(path, line, format!("{name}: `{cell}` is not a number")))
        };
        let opt = |c: Option<usize>, name: &str| -> Result<Option<f64>, ReadError> {
            match c.and_then(|c| record.get(c)).filter(|s| !s.is_empty()) {
                None => Ok(None),
                Some(_) => num(c.expect("present"), name).map(Some),
            }
        };
        let id = record.get(cid).unwrap_or("").to_owned();
        let uav = *index.entry(id.clone()).or_insert_with(|| {
            ids.push(id.clone());
            ids.len() - 1
        });
        let mode_cell = record.get(cmode).unwrap_or("");
        let mode = mode(mode_cell).ok_or_else(|| {
            err(
                path,
                line,
                format!("mode: `{mode_cell}` is not cruise, avoid, return or arrived"),
            )
        })?;
        let track = opt(ctrack, "track_deg")?.unwrap_or(90.0);
        rows.push(TrajectoryRow {
            t: num(ct, "t")?,
            uav,
            pos: Vec3::new(num(cx, "x")?, num(cy, "y")?, num(cz, "z")?),
            vel: Vec3::new(num(cvx, "vx")?, num(cvy, "vy")?, num(cvz, "vz")?),
            // Back from degrees clockwise from north to radians counter-clockwise from east.
            heading: (90.0 - track).to_radians(),
            pitch: opt(cpitch, "pitch")?.unwrap_or(0.0),
            mode,
            sense: csense.and_then(|c| record.get(c)).and_then(sense),
            strength: opt(cstrength, "strength")?.unwrap_or(0.0),
            approaching_time_s: opt(capp, "approaching_time_s")?,
            time_cost_s: opt(ccost, "time_cost_s")?.unwrap_or(0.0),
            key_node: ckey.and_then(|c| record.get(c)) == Some("1"),
        });
    }
    Ok((ids, rows))
}

fn read_events(path: &Path, index: &HashMap<&str, usize>) -> Result<Vec<Event>, ReadError> {
    let text = fs::read_to_string(path).map_err(|e| err(path, 0, e.to_string()))?;
    let mut events = Vec::new();
    for (k, line_text) in text.lines().enumerate() {
        let line = k + 1;
        if line_text.trim().is_empty() {
            continue;
        }
        let v: Value =
            serde_json::from_str(line_text).map_err(|e| err(path, line, e.to_string()))?;
        let uav = |key: &str| -> Result<usize, ReadError> {
            let id = v[key].as_str().unwrap_or("");
            index
                .get(id)
                .copied()
                .ok_or_else(|| err(path, line, format!("{key}: unknown UAV `{id}`")))
        };
        let pair = || -> Result<(usize, usize), ReadError> {
            let p = v["pair"]
                .as_array()
                .filter(|p| p.len() == 2)
                .ok_or_else(|| err(path, line, "pair: expected [id, id]"))?;
            let get = |x: &Value| {
                let id = x.as_str().unwrap_or("");
                index
                    .get(id)
                    .copied()
                    .ok_or_else(|| err(path, line, format!("pair: unknown UAV `{id}`")))
            };
            Ok((get(&p[0])?, get(&p[1])?))
        };
        let f = |key: &str| v[key].as_f64().unwrap_or(0.0);
        let t = v["t"]
            .as_f64()
            .ok_or_else(|| err(path, line, "t: expected a number"))?;
        let kind = match v["kind"].as_str().unwrap_or("") {
            "ta" => EventKind::Ta { pair: pair()? },
            "ta_end" => EventKind::TaEnd { pair: pair()? },
            "key_node" => EventKind::KeyNode {
                uav: uav("uav")?,
                method: v["method"].as_str().unwrap_or("").to_owned(),
                collision_space: v["collision_space"]
                    .as_array()
                    .map(|a| {
                        a.iter()
                            .filter_map(|x| x.as_str().and_then(|s| index.get(s).copied()))
                            .collect()
                    })
                    .unwrap_or_default(),
            },
            "maneuver" => EventKind::Maneuver {
                uav: uav("uav")?,
                sense: sense(v["sense"].as_str().unwrap_or(""))
                    .ok_or_else(|| err(path, line, "sense: expected climb or descend"))?,
                target_z: f("target_z"),
            },
            "return" => EventKind::Return { uav: uav("uav")? },
            "arrived" => EventKind::Arrived { uav: uav("uav")? },
            "los" => EventKind::Los {
                pair: pair()?,
                distance_m: f("distance_m"),
                duration_s: f("duration_s"),
                severity: f("severity"),
            },
            // Kinds of later versions are not drawn.
            _ => continue,
        };
        events.push(Event { t, kind });
    }
    Ok(events)
}

fn read_edges(path: &Path, index: &HashMap<&str, usize>) -> Result<Vec<EdgeSpan>, ReadError> {
    let mut reader = csv::ReaderBuilder::new()
        .from_path(path)
        .map_err(|e| err(path, 0, e.to_string()))?;
    let mut edges = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let line = k + 2;
        let r = record.map_err(|e| err(path, line, e.to_string()))?;
        let id = |c: usize| {
            let s = r.get(c).unwrap_or("");
            index
                .get(s)
                .copied()
                .ok_or_else(|| err(path, line, format!("unknown UAV `{s}`")))
        };
        let num = |c: usize| {
            let s = r.get(c).unwrap_or("");
            s.parse::<f64>()
                .map_err(|_| err(path, line, format!("`{s}` is not a number")))
        };
        edges.push(EdgeSpan {
            pair: (id(0)?, id(1)?),
            start: num(2)?,
            end: num(3)?,
        });
    }
    Ok(edges)
}

fn read_network(path: &Path, index: &HashMap<&str, usize>) -> Result<NetworkSnapshot, ReadError> {
    let text = fs::read_to_string(path).map_err(|e| err(path, 0, e.to_string()))?;
    let v: Value = serde_json::from_str(&text).map_err(|e| err(path, e.line(), e.to_string()))?;
    let n = index.len();
    let mut positions = vec![Vec3::ZERO; n];
    let mut active = vec![false; n];
    let id = |x: &Value| -> Result<usize, ReadError> {
        let s = x.as_str().unwrap_or("");
        index
            .get(s)
            .copied()
            .ok_or_else(|| err(path, 0, format!("unknown UAV `{s}`")))
    };
    for u in v["uavs"].as_array().into_iter().flatten() {
        let i = id(&u["id"])?;
        let f = |k: &str| u[k].as_f64().unwrap_or(0.0);
        positions[i] = Vec3::new(f("x"), f("y"), f("z"));
        active[i] = u["active"].as_bool().unwrap_or(true);
    }
    let pairs = |key: &str| -> Result<Vec<(usize, usize, f64)>, ReadError> {
        let mut out = Vec::new();
        for e in v[key].as_array().into_iter().flatten() {
            out.push((id(&e[0])?, id(&e[1])?, e[2].as_f64().unwrap_or(0.0)));
        }
        Ok(out)
    };
    Ok(NetworkSnapshot {
        t: v["t"].as_f64().unwrap_or(0.0),
        positions,
        active,
        edges: pairs("edges")?,
        alerts: pairs("alerts")?
            .into_iter()
            .map(|(a, b, _)| (a, b))
            .collect(),
        collision_space: v["collision_space"]
            .as_array()
            .into_iter()
            .flatten()
            .map(id)
            .collect::<Result<_, _>>()?,
        key_node: match &v["key_node"] {
            Value::Null => None,
            x => Some(id(x)?),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::{Provenance, write_run_files};

    #[test]
    fn run_folder_reads_back_what_was_written() {
        let scenario = crate::case_study::case_study();
        let mut resolver = crate::resolve::resolver_by_name("contraction", 1).unwrap();
        let run = crate::sim::run(&scenario, resolver.as_mut());
        let dir = std::env::temp_dir().join(format!("cacn-run-folder-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        write_run_files(&run, &dir, &Provenance::default()).unwrap();
        let back = read_run_folder(&dir).unwrap();
        assert_eq!(back.ids, run.ids);
        assert_eq!(back.params, run.params);
        assert_eq!(back.rows.len(), run.rows.len());
        assert_eq!(back.events.len(), run.events.len());
        assert_eq!(back.edges.len(), run.edges.len());
        assert_eq!(back.summary.conflicts, run.summary.conflicts);
        let snap = back.first_alert.as_ref().unwrap();
        assert_eq!(snap.key_node, run.first_alert.as_ref().unwrap().key_node);
        // Files written from the folder read back are those written from the run.
        let again = dir.join("again");
        write_run_files(&back, &again, &Provenance::default()).unwrap();
        for f in [
            "trajectories.csv",
            "events.jsonl",
            "edges.csv",
            "network.json",
        ] {
            assert_eq!(
                fs::read_to_string(dir.join(f)).unwrap(),
                fs::read_to_string(again.join(f)).unwrap(),
                "{f}"
            );
        }
        // A broken cell is named by file and line.
        let csv = fs::read_to_string(dir.join("trajectories.csv")).unwrap();
        let broken = csv.replacen(",cruise,", ",flying,", 1);
        fs::write(dir.join("trajectories.csv"), broken).unwrap();
        let e = read_run_folder(&dir).unwrap_err();
        assert!(e.to_string().contains("trajectories.csv:2: mode"), "{e}");
        let _ = fs::remove_dir_all(&dir);
    }
}
