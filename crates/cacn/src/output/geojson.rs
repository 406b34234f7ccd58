//! The trajectories of a run as GeoJSON (RFC 7946), for map viewers.
//!
//! One `Feature` per UAV, its geometry a `LineString` of the positions flown, its
//! `properties` the UAV's id and the run's scenario and method. The coordinates are always
//! `[longitude, latitude, height]` (degrees, degrees, metres on WGS-84), as RFC 7946 requires:
//! the local frame is placed on the Earth at an origin, the scenario's `[origin]` or one the
//! user gives (`cacn run --geojson --origin LAT,LON`). GeoJSON has no local frames, so a
//! scenario without an origin has no GeoJSON: local metres written as degrees would open in
//! GIS tools as longitudes up to thousands of degrees.

use std::io;
use std::path::Path;

use serde_json::{Value, json};

use super::round;
use crate::geo::{EnuFrame, GeoPoint};
use crate::math::Vec3;
use crate::sim::RunResult;

/// The FeatureCollection of `run`'s trajectories, the local frame placed at `origin` (the
/// scenario's, or one chosen to put a metric scenario on a map).
///
/// Coordinates keep 9 decimals of a degree (0.1 mm) and millimetres of height. A UAV's line holds every row of `run.rows` for it, in time order.
///
/// # Complexity
/// O(rows) time and space.
pub fn trajectories_geojson(run: &RunResult, origin: GeoPoint) -> Value {
    let frame = EnuFrame::wgs84(origin);
    let mut lines: Vec<Vec<Value>> = vec![Vec::new(); run.ids.len()];
    let point = |p: Vec3| -> Value {
        let g = frame.to_geodetic(p);
        json!([round(g.lon_deg, 9), round(g.lat_deg, 9), round(g.alt_m, 3)])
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
    let o = origin;
    let properties = json!({
        "scenario": run.scenario,
        "method": run.method,
        "origin": {"lat_deg": o.lat_deg, "lon_deg": o.lon_deg, "alt_m": o.alt_m},
    });
    json!({"type": "FeatureCollection", "properties": properties, "features": features})
}

/// Writes [`trajectories_geojson`] to `path` (`trajectories.geojson` in a run's folder),
/// atomically ([`crate::atomic::write_file`]).
///
/// # Errors
/// When the file cannot be written.
pub fn write_trajectories_geojson(
    run: &RunResult,
    origin: GeoPoint,
    path: &Path,
) -> io::Result<()> {
    let value = trajectories_geojson(run, origin);
    crate::atomic::write_file(path, |w| {
        serde_json::to_writer(&mut *w, &value).map_err(io::Error::other)?;
        w.write_all(b"\n")
    })
}
