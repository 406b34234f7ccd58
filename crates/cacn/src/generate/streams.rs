//! Flows of UAVs in trail crossing at one point.

use super::{scenario, spec};
use crate::math::{Real, Vec3};
use crate::scenario::Scenario;

/// Options of [`streams`].
#[derive(Debug, Clone, PartialEq)]
pub struct Streams {
    /// Number of flows (at least 1; 2 or more make conflicts). Default 2.
    pub flows: usize,
    /// UAVs in each flow. Default 5.
    pub per_flow: usize,
    /// Angle between successive flows (degrees): flow k heads k × angle counter-clockwise from
    /// east. Default 90°.
    pub angle_deg: Real,
    /// Along-track spacing between successive UAVs of a flow (m). Default 200 m.
    pub spacing_m: Real,
    /// Distance of each flow's leader from the crossing point (m). Default 1000 m.
    pub distance_m: Real,
    /// Altitude of the first flow (m). Default 100 m.
    pub altitude_m: Real,
    /// Altitude added per flow (m): 0 puts every flow at one level. Default 0 m.
    pub altitude_step_m: Real,
}

impl Default for Streams {
    fn default() -> Self {
        Self {
            flows: 2,
            per_flow: 5,
            angle_deg: 90.0,
            spacing_m: 200.0,
            distance_m: 1000.0,
            altitude_m: 100.0,
            altitude_step_m: 0.0,
        }
    }
}

/// Streams of UAVs (spec §9's structured traffic): `flows` flows of `per_flow` UAVs in trail,
/// flow k heading at `k × angle_deg` from east, all through the origin. In each flow the leader
/// starts `distance_m` before the crossing and each follower `spacing_m` behind the one before;
/// every route is `2·distance_m + (per_flow − 1)·spacing_m` long, so the last UAV of a flow
/// ends `distance_m` past the crossing. Flows share the leader distance, so their leaders
/// reach the crossing together: each UAV meets the UAV of the same rank in every other flow.
///
/// UAVs are named `F{flow}U{rank}` (from 1). With `altitude_step_m` the flows are stacked.
///
/// # Examples
/// ```
/// use cacn::generate::{Streams, streams};
/// let s = streams(&Streams::default());
/// assert_eq!(s.uavs.len(), 10);
/// assert!(s.validate().is_empty());
/// // The second flow heads north: its leader starts 1000 m south of the crossing.
/// assert!((s.uavs[5].start.y - -1000.0).abs() < 1e-9 && s.uavs[5].start.x.abs() < 1e-9);
/// ```
///
/// # Complexity
/// O(flows × per_flow).
pub fn streams(o: &Streams) -> Scenario {
    let length = 2.0 * o.distance_m + o.per_flow.saturating_sub(1) as Real * o.spacing_m;
    let mut uavs = Vec::with_capacity(o.flows * o.per_flow);
    for k in 0..o.flows {
        let heading = (k as Real * o.angle_deg).to_radians();
        let d = Vec3::new(heading.cos(), heading.sin(), 0.0);
        let z = Vec3::new(0.0, 0.0, o.altitude_m + k as Real * o.altitude_step_m);
        for j in 0..o.per_flow {
            let start = z - d * (o.distance_m + j as Real * o.spacing_m);
            let goal = start + d * length;
            uavs.push(spec(format!("F{}U{}", k + 1, j + 1), start, goal));
        }
    }
    scenario(
        format!("streams-{}x{}-a{}", o.flows, o.per_flow, o.angle_deg),
        uavs,
    )
}
