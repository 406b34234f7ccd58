//! The output folder of a run (interfaces.md): `summary.json`, `trajectories.csv` and
//! `events.jsonl`. Numbers are written with fixed precision so that the same run gives the
//! same bytes.

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use crate::sim::{Event, EventKind, RunResult};

/// The header of `trajectories.csv`: the contract's first ten columns, then the paper's node
/// attributes.
pub const TRAJECTORY_HEADER: &str =
    "t,id,x,y,z,vx,vy,vz,pitch,mode,heading,sense,strength,approaching_time_s,time_cost_s,key_node";

/// Writes the three data files of `run` into `dir` (created if needed); returns their paths.
pub fn write_run_files(run: &RunResult, dir: &Path) -> io::Result<Vec<PathBuf>> {
    fs::create_dir_all(dir)?;
    let summary = dir.join("summary.json");
    let mut text = serde_json::to_string_pretty(&run.summary).map_err(io::Error::other)?;
    text.push('\n');
    fs::write(&summary, text)?;
    let traj = dir.join("trajectories.csv");
    write_trajectories(run, &mut BufWriter::new(fs::File::create(&traj)?))?;
    let events = dir.join("events.jsonl");
    write_events(run, &mut BufWriter::new(fs::File::create(&events)?))?;
    Ok(vec![summary, traj, events])
}

/// Writes `trajectories.csv`: one row per UAV per step.
pub fn write_trajectories(run: &RunResult, w: &mut impl Write) -> io::Result<()> {
    writeln!(w, "{TRAJECTORY_HEADER}")?;
    for r in &run.rows {
        writeln!(
            w,
            "{:.3},{},{:.3},{:.3},{:.3},{:.4},{:.4},{:.4},{:.6},{},{:.6},{},{:.6},{},{:.3},{}",
            r.t,
            run.ids[r.uav],
            r.pos.x,
            r.pos.y,
            r.pos.z,
            r.vel.x,
            r.vel.y,
            r.vel.z,
            r.pitch,
            r.mode.as_str(),
            r.heading,
            r.sense.map_or("", |s| s.as_str()),
            r.strength,
            r.approaching_time_s
                .map_or(String::new(), |a| format!("{a:.3}")),
            r.time_cost_s,
            u8::from(r.key_node),
        )?;
    }
    w.flush()
}

/// Rounds to a fixed number of decimals so that JSON numbers are short and stable.
fn round(x: f64, decimals: i32) -> f64 {
    let f = 10f64.powi(decimals);
    (x * f).round() / f
}

/// One event as the JSON object of `events.jsonl`.
pub fn event_json(run: &RunResult, e: &Event) -> Value {
    let id = |i: usize| run.ids[i].clone();
    let t = round(e.t, 6);
    match &e.kind {
        EventKind::Ta { pair } => json!({"t": t, "kind": "ta", "pair": [id(pair.0), id(pair.1)]}),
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
