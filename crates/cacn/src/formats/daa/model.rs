//! What a `.daa` trace is once read: snapshots of aircraft states by time, and their local
//! frame.

use crate::geo::{Ellipsoid, GeoPoint, TangentPlane};
use crate::math::{Real, Vec3};

/// Where an aircraft is, as the trace gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DaaPosition {
    /// Latitude, longitude (degrees) and altitude (m).
    Geodetic(GeoPoint),
    /// Euclidean east, north, up (m).
    Euclidean(Vec3),
}

/// One aircraft at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct DaaAircraft {
    /// The aircraft's name.
    pub name: String,
    /// Position.
    pub position: DaaPosition,
    /// Velocity (m/s): east, north, up in the aircraft's local level frame (geographic
    /// traces) or in the Euclidean frame.
    pub velocity: Vec3,
    /// The 1-based line of the row.
    pub line: usize,
}

/// Every aircraft recorded at one time; the first is the ownship.
#[derive(Debug, Clone, PartialEq)]
pub struct DaaSnapshot {
    /// Time (s).
    pub t_s: Real,
    /// The aircraft, ownship first, then in order of first appearance in the file.
    pub aircraft: Vec<DaaAircraft>,
}

/// A state in a snapshot's local frame (see [`DaaSnapshot::local_states`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalState<'a> {
    /// The aircraft's name.
    pub name: &'a str,
    /// Position (m).
    pub position: Vec3,
    /// Velocity (m/s).
    pub velocity: Vec3,
}

impl DaaSnapshot {
    /// The ownship, if any aircraft is recorded.
    pub fn ownship(&self) -> Option<&DaaAircraft> {
        self.aircraft.first()
    }

    /// Positions and velocities in one frame: for geographic states the tangent plane of
    /// `earth` at the ownship's position ([`TangentPlane`]: east, north, and altitude up),
    /// each velocity rotated from its aircraft's local level frame; Euclidean states as given.
    pub fn local_states(&self, earth: Ellipsoid) -> Vec<LocalState<'_>> {
        let plane = self.aircraft.iter().find_map(|a| match a.position {
            DaaPosition::Geodetic(g) => Some(TangentPlane::new(g, earth)),
            DaaPosition::Euclidean(_) => None,
        });
        self.aircraft
            .iter()
            .map(|a| {
                let (position, velocity) = match (a.position, plane) {
                    (DaaPosition::Geodetic(g), Some(plane)) => {
                        (plane.position(g), plane.velocity(g, a.velocity))
                    }
                    (DaaPosition::Euclidean(p), _) => (p, a.velocity),
                    // Unreachable: a geodetic state makes `plane` Some.
                    (DaaPosition::Geodetic(g), None) => (Vec3::new(0.0, 0.0, g.alt_m), a.velocity),
                };
                LocalState {
                    name: &a.name,
                    position,
                    velocity,
                }
            })
            .collect()
    }
}

/// A whole `.daa` trace.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DaaTrace {
    /// `key = value` lines before the table, in order, keys lower-cased.
    pub parameters: Vec<(String, String)>,
    /// Whether positions are geographic (lat/lon/alt) rather than Euclidean (sx/sy/sz).
    pub geographic: bool,
    /// Snapshots in increasing time.
    pub snapshots: Vec<DaaSnapshot>,
}
