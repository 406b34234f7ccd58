//! What a run writes: its folder ([`write_run_files`]: `summary.json`, `trajectories.csv`,
//! `events.jsonl`, `edges.csv`, `network.json`) and, on request, its trajectories on a map
//! ([`trajectories_geojson`]). Numbers are written with fixed precision so that the same run
//! gives the same bytes.

mod geojson;
mod run_files;

pub use geojson::{trajectories_geojson, write_trajectories_geojson};
pub use run_files::{
    CACN_VERSION, EDGES_HEADER, Provenance, TRAJECTORY_HEADER, event_json, network_json,
    summary_json, track_deg, write_edges, write_events, write_run_files, write_summary_files,
    write_trajectories,
};

/// Rounds to `decimals` places so that numbers are short and stable.
fn round(x: f64, decimals: i32) -> f64 {
    let f = 10f64.powi(decimals);
    (x * f).round() / f
}
