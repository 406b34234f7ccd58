//! The output folder of a run: `summary.json`, `trajectories.csv`, `events.jsonl`,
//! `edges.csv` and, when the run had an alert, `network.json` (every file, column and key is
//! described in `docs/outputs.md`).

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use serde::Serialize;
use serde_json::{Value, json};

use super::round;
use crate::disturbance::Disturbance;
use crate::metrics::Summary;
use crate::params::Params;
use crate::picture::{Event, EventKind};
use crate::sim::RunResult;

/// The header of `trajectories.csv`: the contract's first ten columns, then the paper's node
/// attributes.
pub const TRAJECTORY_HEADER: &str = "t,id,x,y,z,vx,vy,vz,pitch,mode,track_deg,sense,strength,approaching_time_s,time_cost_s,key_node";

/// The header of `edges.csv`.
pub const EDGES_HEADER: &str = "id_a,id_b,t_start,t_end";

/// The version of this library, written into every `summary.json`.
pub const CACN_VERSION: &str = env!("CARGO_PKG_VERSION");

/// What a run cannot know about itself but its `summary.json` needs to be reproduced: which
/// scenario bytes it was read from.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Provenance {
    /// SHA-256 of the scenario file's bytes as read, lower-case hex (what `sha256sum` prints).
    pub scenario_sha256: String,
}

impl Provenance {
    /// The provenance of a scenario read from `bytes`.
    pub fn of_bytes(bytes: &[u8]) -> Self {
        use sha2::Digest;
        let digest = sha2::Sha256::digest(bytes);
        let mut hex = String::with_capacity(64);
        for b in digest {
            hex.push_str(&format!("{b:02x}"));
        }
        Self {
            scenario_sha256: hex,
        }
    }
}

/// `summary.json`: the version, the metrics, then what reproduces the run (seed, scenario
/// hash, every parameter in force, with the keys of a scenario's `[params]`).
#[derive(Serialize)]
struct SummaryFile<'a> {
    cacn_version: &'a str,
    #[serde(flatten)]
    summary: &'a Summary,
    seed: u64,
    scenario_sha256: &'a str,
    params: &'a Params,
    #[serde(skip_serializing_if = "Disturbance::is_default")]
    disturbance: &'a Disturbance,
    #[serde(skip_serializing_if = "<[String]>::is_empty")]
    non_cooperative: &'a [String],
}

/// The text of `summary.json` for `run`.
pub fn summary_json(run: &RunResult, provenance: &Provenance) -> io::Result<String> {
    let file = SummaryFile {
        cacn_version: CACN_VERSION,
        summary: &run.summary,
        seed: run.params.seed,
        scenario_sha256: &provenance.scenario_sha256,
        params: &run.params,
        disturbance: &run.disturbance,
        non_cooperative: &run.non_cooperative,
    };
    let mut text = serde_json::to_string_pretty(&file).map_err(io::Error::other)?;
    text.push('\n');
    Ok(text)
}

/// Writes the data files of `run` into `dir` (created if needed); returns their paths:
/// `summary.json`, `trajectories.csv`, `events.jsonl`, `edges.csv`, and `network.json` when
/// the run had a traffic alert.
pub fn write_run_files(
    run: &RunResult,
    dir: &Path,
    provenance: &Provenance,
) -> io::Result<Vec<PathBuf>> {
    let mut written = write_summary_files(run, dir, provenance)?;
    let traj = dir.join("trajectories.csv");
    write_trajectories(run, &mut BufWriter::new(fs::File::create(&traj)?))?;
    written.insert(1, traj);
    Ok(written)
}

/// [`write_run_files`] without `trajectories.csv` (`--summary-only`).
pub fn write_summary_files(
    run: &RunResult,
    dir: &Path,
    provenance: &Provenance,
) -> io::Result<Vec<PathBuf>> {
    fs::create_dir_all(dir)?;
    let summary = dir.join("summary.json");
    fs::write(&summary, summary_json(run, provenance)?)?;
    let events = dir.join("events.jsonl");
    write_events(run, &mut BufWriter::new(fs::File::create(&events)?))?;
    let edges = dir.join("edges.csv");
    write_edges(run, &mut BufWriter::new(fs::File::create(&edges)?))?;
    let mut written = vec![summary, events, edges];
    if let Some(text) = network_json(run) {
        let path = dir.join("network.json");
        fs::write(&path, text)?;
        written.push(path);
    }
    Ok(written)
}

/// Track angle in degrees clockwise from north, in [0, 360), of a heading θ in radians
/// counter-clockwise from east (the frame's x axis): what a navigation display shows.
pub fn track_deg(heading_rad: f64) -> f64 {
    let d = (90.0 - heading_rad.to_degrees()).rem_euclid(360.0);
    // rem_euclid of a tiny negative number can round up to 360 itself.
    if d >= 360.0 { 0.0 } else { d }
}

/// Writes `edges.csv`: one row per episode of a threat-network edge (the pair was an edge at
/// every step from `t_start` up to, not including, `t_end`).
pub fn write_edges(run: &RunResult, w: &mut impl Write) -> io::Result<()> {
    let mut csv = csv::Writer::from_writer(w);
    csv.write_record(EDGES_HEADER.split(','))?;
    let id = |i: usize| run.ids.get(i).map_or("", String::as_str);
    for e in &run.edges {
        csv.write_record([
            id(e.pair.0),
            id(e.pair.1),
            &format!("{:.3}", e.start),
            &format!("{:.3}", e.end),
        ])?;
    }
    csv.flush()
}

/// `network.json`: the threat network at the first traffic alert (the paper's Fig. 6), with
/// ids for indices; `None` if the run had no alert.
pub fn network_json(run: &RunResult) -> Option<String> {
    let snap = run.first_alert.as_ref()?;
    let id = |i: usize| run.ids.get(i).cloned().unwrap_or_default();
    let uavs: Vec<Value> = snap
        .positions
        .iter()
        .zip(&snap.active)
        .enumerate()
        .map(|(i, (p, a))| {
            json!({"id": id(i), "x": round(p.x, 3), "y": round(p.y, 3), "z": round(p.z, 3), "active": a})
        })
        .collect();
    let value = json!({
        "t": round(snap.t, 6),
        "uavs": uavs,
        "edges": snap.edges.iter().map(|&(a, b, w)| json!([id(a), id(b), round(w, 9)])).collect::<Vec<_>>(),
        "alerts": snap.alerts.iter().map(|&(a, b)| json!([id(a), id(b)])).collect::<Vec<_>>(),
        "collision_space": snap.collision_space.iter().map(|&i| id(i)).collect::<Vec<_>>(),
        "key_node": snap.key_node.map(id),
    });
    let mut text = serde_json::to_string_pretty(&value).ok()?;
    text.push('\n');
    Some(text)
}

/// Writes `trajectories.csv`: one row per UAV per step, through the `csv` crate, so that an
/// id holding a comma, a quote or a line break is quoted (RFC 4180) and every other field is
/// written as before.
pub fn write_trajectories(run: &RunResult, w: &mut impl Write) -> io::Result<()> {
    use std::fmt::Write as _;
    let mut csv = csv::Writer::from_writer(w);
    csv.write_record(TRAJECTORY_HEADER.split(','))?;
    let mut cell = String::new();
    let mut field = |csv: &mut csv::Writer<_>, args: std::fmt::Arguments<'_>| {
        cell.clear();
        let _ = cell.write_fmt(args);
        csv.write_field(cell.as_bytes())
    };
    for r in &run.rows {
        field(&mut csv, format_args!("{:.3}", r.t))?;
        csv.write_field(run.ids[r.uav].as_bytes())?;
        field(&mut csv, format_args!("{:.3}", r.pos.x))?;
        field(&mut csv, format_args!("{:.3}", r.pos.y))?;
        field(&mut csv, format_args!("{:.3}", r.pos.z))?;
        field(&mut csv, format_args!("{:.4}", r.vel.x))?;
        field(&mut csv, format_args!("{:.4}", r.vel.y))?;
        field(&mut csv, format_args!("{:.4}", r.vel.z))?;
        field(&mut csv, format_args!("{:.6}", r.pitch))?;
        csv.write_field(r.mode.as_str())?;
        field(&mut csv, format_args!("{:.3}", track_deg(r.heading)))?;
        csv.write_field(r.sense.map_or("", |s| s.as_str()))?;
        field(&mut csv, format_args!("{:.6}", r.strength))?;
        match r.approaching_time_s {
            Some(a) => field(&mut csv, format_args!("{a:.3}"))?,
            None => csv.write_field("")?,
        }
        field(&mut csv, format_args!("{:.3}", r.time_cost_s))?;
        csv.write_field(if r.key_node { "1" } else { "0" })?;
        csv.write_record(None::<&[u8]>)?;
    }
    csv.flush()?;
    Ok(())
}

/// One event as the JSON object of `events.jsonl`.
pub fn event_json(run: &RunResult, e: &Event) -> Value {
    let id = |i: usize| run.ids[i].clone();
    let t = round(e.t, 6);
    match &e.kind {
        EventKind::Ta { pair } => json!({"t": t, "kind": "ta", "pair": [id(pair.0), id(pair.1)]}),
        EventKind::TaEnd { pair } => {
            json!({"t": t, "kind": "ta_end", "pair": [id(pair.0), id(pair.1)]})
        }
        EventKind::KeyNode {
            uav,
            method,
            collision_space,
        } => json!({
            "t": t, "kind": "key_node", "uav": id(*uav), "method": method,
            "collision_space": collision_space.iter().map(|&i| id(i)).collect::<Vec<_>>(),
        }),
        EventKind::Maneuver {
            uav,
            sense,
            target_z,
        } => {
            json!({"t": t, "kind": "maneuver", "uav": id(*uav), "sense": sense.as_str(), "target_z": round(*target_z, 3)})
        }
        EventKind::Return { uav } => json!({"t": t, "kind": "return", "uav": id(*uav)}),
        EventKind::Los {
            pair,
            distance_m,
            duration_s,
            severity,
        } => json!({
            "t": t, "kind": "los", "pair": [id(pair.0), id(pair.1)],
            "distance_m": round(*distance_m, 4), "duration_s": round(*duration_s, 4),
            "severity": round(*severity, 6),
        }),
        EventKind::Arrived { uav } => json!({"t": t, "kind": "arrived", "uav": id(*uav)}),
    }
}

/// Writes `events.jsonl`: one JSON object per line, in time order.
pub fn write_events(run: &RunResult, w: &mut impl Write) -> io::Result<()> {
    for e in &run.events {
        serde_json::to_writer(&mut *w, &event_json(run, e)).map_err(io::Error::other)?;
        w.write_all(b"\n")?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_sha256_matches_the_standard_vectors() {
        assert_eq!(
            Provenance::of_bytes(b"").scenario_sha256,
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
        assert_eq!(
            Provenance::of_bytes(b"abc").scenario_sha256,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn output_track_deg_turns_east_counter_clockwise_into_north_clockwise() {
        use std::f64::consts::{FRAC_PI_2, PI};
        for (heading, track) in [
            (0.0, 90.0),
            (FRAC_PI_2, 0.0),
            (PI, 270.0),
            (-FRAC_PI_2, 180.0),
            (FRAC_PI_2 + 1e-18, 0.0),
        ] {
            assert!((track_deg(heading) - track).abs() < 1e-9, "{heading}");
        }
        assert!(track_deg(FRAC_PI_2 + 1e-15) < 360.0);
    }
}
