//! The trajectories of a run as GeoJSON (RFC 7946), for map viewers.
//!
//! One `Feature` per UAV, its geometry a `LineString` of the positions flown, its
//! `properties` the UAV's id and the run's scenario and method. When the scenario has an
//! origin the coordinates are `[longitude, latitude, height]` (degrees, degrees, metres on
//! WGS-84), as GeoJSON requires; otherwise they are the local `[x, y, z]` metres and the
//! collection's `properties.crs_note` says so (GeoJSON has no local frames, so such a file
//! only makes sense to tools told to read it as planar).

use std::io::{self, Write};
use std::path::Path;

use serde_json::{Value, json};

use crate::geo::{EnuFrame, GeoPoint};
use crate::math::Vec3;
use crate::sim::RunResult;

/// The note written instead of geographic coordinates.
pub const LOCAL_NOTE: &str = "local metres [x east, y north, z up] of the scenario's frame, \
                              not longitude and latitude: the scenario has no [origin]";

/// Rounds to `decimals` places so that files are short and stable.
fn round(x: f64, decimals: i32) -> f64 {
    let f = 10f64.powi(decimals);
    (x * f).round() / f
}

/// The FeatureCollection of `run`'s trajectories; `origin` is the scenario's.
///
/// Geographic coordinates keep 9 decimals of a degree (0.1 mm) and millimetres of height;
/// local ones millimetres. A UAV's line holds every row of `run.rows` for it, in time order.
///
/// # Complexity
/// O(rows) time and space.
pub fn trajectories_geojson(run: &RunResult, origin: Option<GeoPoint>) -> Value {
    let frame = origin.map(EnuFrame::wgs84);
    let mut lines: Vec<Vec<Value>> = vec![Vec::new(); run.ids.len()];
    let point = |p: Vec3| -> Value {
        match &frame {
            Some(f) => {
                let g = f.to_geodetic(p);
                json!([round(g.lon_deg, 9), round(g.lat_deg, 9), round(g.alt_m, 3)])
            }
            None => json!([round(p.x, 3), round(p.y, 3), round(p.z, 3)]),
        }
    };
    for r in &run.rows {
        if let Some(line) = lines.get_mut(r.uav) {
            line.push(point(r.pos));
        }
    }
    let features: Vec<Value> = lines
        .into_iter()
        .enumerate()
        .map(|(i, coords)| {
            // A LineString needs two positions: a UAV seen once is a Point.
            let geometry = if coords.len() >= 2 {
                json!({"type": "LineString", "coordinates": coords})
            } else {
                let c = coords.into_iter().next().unwrap_or_else(|| json!([]));
                json!({"type": "Point", "coordinates": c})
            };
            json!({
                "type": "Feature",
                "properties": {"id": run.ids[i], "scenario": run.scenario, "method": run.method},
                "geometry": geometry,
            })
        })
        .collect();
    let mut properties = json!({"scenario": run.scenario, "method": run.method});
    match origin {
        Some(o) => {
            properties["origin"] =
                json!({"lat_deg": o.lat_deg, "lon_deg": o.lon_deg, "alt_m": o.alt_m});
        }
        None => properties["crs_note"] = json!(LOCAL_NOTE),
    }
    json!({"type": "FeatureCollection", "properties": properties, "features": features})
}

/// Writes [`trajectories_geojson`] to `path` (`trajectories.geojson` in a run's folder).
///
/// # Errors
/// When the file cannot be written.
pub fn write_trajectories_geojson(
    run: &RunResult,
    origin: Option<GeoPoint>,
    path: &Path,
) -> io::Result<()> {
    let value = trajectories_geojson(run, origin);
    let mut w = io::BufWriter::new(std::fs::File::create(path)?);
    serde_json::to_writer(&mut w, &value).map_err(io::Error::other)?;
    w.write_all(b"\n")?;
    w.flush()
}
