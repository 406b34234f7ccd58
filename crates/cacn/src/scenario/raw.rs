//! The scenario as the file holds it, before positions are placed in the local frame: each
//! `start` and `goal` is either `[x, y, z]` in metres or `{ lat_deg, lon_deg, alt_m }`, and an
//! optional `[origin]` anchors the local east-north-up frame on the WGS-84 ellipsoid.
//!
//! [`RawScenario::into_scenario`] converts geographic positions to metres with
//! [`geodetic_to_enu`], reporting every position that cannot be placed (no origin, latitude out
//! of range) as a [`Problem`] of its own field.

use std::fmt;

use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};

use super::error::Problem;
use super::{Scenario, UavSpec};
use crate::disturbance::Disturbance;
use crate::geo::{GeoPoint, geodetic_to_enu};
use crate::math::{Real, Vec3};
use crate::params::Params;

/// A geographic position as written in a file: every key required, no other key allowed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawGeo {
    lat_deg: Real,
    lon_deg: Real,
    alt_m: Real,
}

impl From<RawGeo> for GeoPoint {
    fn from(g: RawGeo) -> Self {
        GeoPoint::new(g.lat_deg, g.lon_deg, g.alt_m)
    }
}

/// A position of a UAV as written: metres in the local frame, or geographic.
///
/// Deserialised as an untagged enum (an array is metres, a table is geographic), by hand so
/// that a malformed position says what was expected instead of serde's "did not match any
/// variant".
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum RawPosition {
    /// `[x, y, z]`, metres east, north, up of the origin.
    Metres(Vec3),
    /// `{ lat_deg, lon_deg, alt_m }`, WGS-84.
    Geo(RawGeo),
}

impl<'de> Deserialize<'de> for RawPosition {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(PositionVisitor)
    }
}

struct PositionVisitor;

impl<'de> Visitor<'de> for PositionVisitor {
    type Value = RawPosition;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a position: [x, y, z] in metres or { lat_deg, lon_deg, alt_m }")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut xyz = [0.0; 3];
        for (k, slot) in xyz.iter_mut().enumerate() {
            *slot = seq
                .next_element::<Real>()?
                .ok_or_else(|| de::Error::invalid_length(k, &"[x, y, z]: three numbers (m)"))?;
        }
        let mut extra = 0;
        while seq.next_element::<de::IgnoredAny>()?.is_some() {
            extra += 1;
        }
        if extra > 0 {
            return Err(de::Error::invalid_length(
                3 + extra,
                &"[x, y, z]: three numbers (m)",
            ));
        }
        Ok(RawPosition::Metres(Vec3::from_array(xyz)))
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
        RawGeo::deserialize(de::value::MapAccessDeserializer::new(map)).map(RawPosition::Geo)
    }
}

/// One UAV as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawUav {
    id: String,
    start: RawPosition,
    goal: RawPosition,
    #[serde(default)]
    speed_mps: Option<Real>,
    #[serde(default = "yes")]
    cooperative: bool,
}

fn yes() -> bool {
    true
}

/// A scenario as written: the same keys as [`Scenario`], positions not yet placed.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    /// The schema an editor checks the file against (`"$schema": "…"`, the usual first key of
    /// a JSON file); read and ignored.
    #[serde(default, rename = "$schema")]
    _schema: Option<String>,
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    origin: Option<RawGeo>,
    #[serde(default)]
    params: Params,
    #[serde(default)]
    disturbance: Disturbance,
    #[serde(default, rename = "uav")]
    uavs: Vec<RawUav>,
}

/// What placing the positions found: the problems, and the positions left unplaced (NaN),
/// whose "not finite" echoes from validation are to be dropped.
#[derive(Debug, Default)]
pub(super) struct Placing {
    pub(super) problems: Vec<Problem>,
    /// Field prefixes `uav[i].start[` of the positions left NaN.
    unplaced: Vec<String>,
}

impl Placing {
    /// The problems of placing, then those of `validation` that are not echoes of an
    /// unplaced position.
    pub(super) fn merge(mut self, validation: Vec<Problem>) -> Vec<Problem> {
        let unplaced = self.unplaced;
        self.problems.extend(
            validation
                .into_iter()
                .filter(|p| !unplaced.iter().any(|u| p.field.starts_with(u.as_str()))),
        );
        self.problems
    }
}

impl RawScenario {
    /// The scenario with every position in metres, and what placing them found.
    ///
    /// A position that cannot be placed (geographic without an `[origin]`, or with invalid
    /// coordinates, or relative to an invalid origin) becomes NaN in the scenario; its problem
    /// is reported here, except for an invalid origin, which [`Scenario::validate`] reports.
    pub(super) fn into_scenario(self) -> (Scenario, Placing) {
        let mut placing = Placing::default();
        let origin = self.origin.map(GeoPoint::from);
        let origin_ok = origin.filter(GeoPoint::is_valid);
        let uavs = self
            .uavs
            .into_iter()
            .enumerate()
            .map(|(i, u)| {
                let mut place = |name: &str, p: RawPosition| match p {
                    RawPosition::Metres(v) => v,
                    RawPosition::Geo(g) => {
                        let field = format!("uav[{i}].{name}");
                        let g = GeoPoint::from(g);
                        let placed = if origin.is_none() {
                            placing.problems.push(Problem::new(
                                &field,
                                "a geographic position { lat_deg, lon_deg, alt_m } needs an \
                                 [origin] table (lat_deg, lon_deg, alt_m) that anchors the \
                                 local frame; add one, or give the position as [x, y, z] in \
                                 metres",
                            ));
                            None
                        } else if check_geo(&mut placing.problems, &field, g) {
                            origin_ok.map(|o| place(g, o))
                        } else {
                            None
                        };
                        placed.unwrap_or_else(|| {
                            placing.unplaced.push(format!("{field}["));
                            Vec3::NAN
                        })
                    }
                };
                let start = place("start", u.start);
                let goal = place("goal", u.goal);
                UavSpec {
                    id: u.id,
                    start,
                    goal,
                    speed_mps: u.speed_mps,
                    cooperative: u.cooperative,
                }
            })
            .collect();
        let scenario = Scenario {
            name: self.name,
            origin,
            params: self.params,
            disturbance: self.disturbance,
            uavs,
        };
        (scenario, placing)
    }
}

/// The position (m) of `g` in the local ENU frame at `origin` ([`geodetic_to_enu`], exact),
/// rounded to the micrometre.
///
/// The rounding makes a metric scenario written in geographic coordinates (at full
/// precision) read back as the same numbers to the bit, instead of within the conversion's
/// 1e-9 m: otherwise an exact tie of the metric scenario (two UAVs at one altitude) would be
/// broken by rounding noise in the geographic one, and the two would fly differently. A
/// micrometre is far below any positioning accuracy.
pub(crate) fn place(g: GeoPoint, origin: GeoPoint) -> Vec3 {
    let snap = |v: Real| (v * 1e6).round() / 1e6;
    let p = geodetic_to_enu(g, origin);
    Vec3::new(snap(p.x), snap(p.y), snap(p.z))
}

/// Reports each invalid coordinate of a geographic point at `field.lat_deg` etc.; whether the
/// point is valid.
fn check_geo(problems: &mut Vec<Problem>, field: &str, g: GeoPoint) -> bool {
    let before = problems.len();
    for (key, v) in [
        ("lat_deg", g.lat_deg),
        ("lon_deg", g.lon_deg),
        ("alt_m", g.alt_m),
    ] {
        if !v.is_finite() {
            problems.push(Problem::new(
                format!("{field}.{key}"),
                format!("must be a finite number, got {v}"),
            ));
        }
    }
    if g.lat_deg.is_finite() && g.lat_deg.abs() > 90.0 {
        problems.push(Problem::new(
            format!("{field}.lat_deg"),
            format!(
                "latitude must be within [-90, 90] degrees, got {}",
                g.lat_deg
            ),
        ));
    }
    problems.len() == before
}

impl TryFrom<RawScenario> for Scenario {
    type Error = String;

    /// For serde users (`toml::from_str::<Scenario>`): positions placed, problems of placing
    /// them as one message. [`super::parse_str`] reports them one by one, located.
    fn try_from(raw: RawScenario) -> Result<Self, Self::Error> {
        let (scenario, placing) = raw.into_scenario();
        if placing.problems.is_empty() {
            Ok(scenario)
        } else {
            Err(placing
                .problems
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join("; "))
        }
    }
}
