//! The two-UAV encounters: head-on, crossing, overtake, climb-through.

use super::{scenario, spec};
use crate::math::{Real, Vec3};
use crate::scenario::Scenario;

/// Two UAVs meeting head-on at the same altitude, with a lateral offset (m).
pub fn head_on(distance_m: Real, offset_m: Real, altitude_m: Real) -> Scenario {
    let h = distance_m / 2.0;
    scenario(
        "head-on".into(),
        vec![
            spec(
                "A".into(),
                Vec3::new(-h, 0.0, altitude_m),
                Vec3::new(h, 0.0, altitude_m),
            ),
            spec(
                "B".into(),
                Vec3::new(h, offset_m, altitude_m),
                Vec3::new(-h, offset_m, altitude_m),
            ),
        ],
    )
}

/// Two UAVs whose routes cross at `angle_rad` at the origin, both reaching it after
/// `distance_m`.
pub fn crossing(distance_m: Real, angle_rad: Real, altitude_m: Real) -> Scenario {
    let d = Vec3::new(angle_rad.cos(), angle_rad.sin(), 0.0);
    let z = Vec3::new(0.0, 0.0, altitude_m);
    scenario(
        "crossing".into(),
        vec![
            spec(
                "A".into(),
                Vec3::new(-distance_m, 0.0, altitude_m),
                Vec3::new(distance_m, 0.0, altitude_m),
            ),
            spec("B".into(), z - d * distance_m, z + d * distance_m),
        ],
    )
}

/// A faster UAV overtaking a slower one on the same track.
pub fn overtake(gap_m: Real, slow_mps: Real, fast_mps: Real, altitude_m: Real) -> Scenario {
    let mut s = scenario(
        "overtake".into(),
        vec![
            spec(
                "SLOW".into(),
                Vec3::new(gap_m, 0.0, altitude_m),
                Vec3::new(gap_m + 3000.0, 0.0, altitude_m),
            ),
            spec(
                "FAST".into(),
                Vec3::new(0.0, 0.0, altitude_m),
                Vec3::new(gap_m + 3000.0 + 500.0, 0.0, altitude_m),
            ),
        ],
    );
    s.uavs[0].speed_mps = Some(slow_mps);
    s.uavs[1].speed_mps = Some(fast_mps);
    s
}

/// A UAV climbing through the level of another that crosses its track.
pub fn climb_through(distance_m: Real, level_m: Real, climb_m: Real) -> Scenario {
    scenario(
        "climb-through".into(),
        vec![
            spec(
                "LEVEL".into(),
                Vec3::new(-distance_m, 0.0, level_m),
                Vec3::new(distance_m, 0.0, level_m),
            ),
            spec(
                "CLIMBER".into(),
                Vec3::new(0.0, -distance_m, level_m - climb_m / 2.0),
                Vec3::new(0.0, distance_m, level_m + climb_m / 2.0),
            ),
        ],
    )
}

/// Options of [`head_on`].
#[derive(Debug, Clone, PartialEq)]
pub struct HeadOn {
    /// Distance between the two starts (m); each route is this long. Default 2000 m.
    pub distance_m: Real,
    /// Lateral offset of the second track (m): 0 is a collision course. Default 0 m.
    pub offset_m: Real,
    /// Altitude of both (m). Default 100 m.
    pub altitude_m: Real,
}

impl Default for HeadOn {
    fn default() -> Self {
        Self {
            distance_m: 2000.0,
            offset_m: 0.0,
            altitude_m: 100.0,
        }
    }
}

/// Options of [`crossing`].
#[derive(Debug, Clone, PartialEq)]
pub struct Crossing {
    /// Distance of each start from the crossing point (m). Default 1000 m.
    pub distance_m: Real,
    /// Angle between the two tracks (degrees, counter-clockwise from the first): 90 is a
    /// right-angle crossing, near 180 almost head-on, near 0 almost in trail. Default 90°.
    pub angle_deg: Real,
    /// Altitude of both (m). Default 100 m.
    pub altitude_m: Real,
}

impl Default for Crossing {
    fn default() -> Self {
        Self {
            distance_m: 1000.0,
            angle_deg: 90.0,
            altitude_m: 100.0,
        }
    }
}

/// Options of [`overtake`].
#[derive(Debug, Clone, PartialEq)]
pub struct Overtake {
    /// How far ahead the slow UAV starts (m). Default 200 m.
    pub gap_m: Real,
    /// Speed of the slow UAV (m/s). Default 5 m/s.
    pub slow_mps: Real,
    /// Speed of the fast UAV (m/s). Default 10 m/s.
    pub fast_mps: Real,
    /// Altitude of both (m). Default 100 m.
    pub altitude_m: Real,
}

impl Default for Overtake {
    fn default() -> Self {
        Self {
            gap_m: 200.0,
            slow_mps: 5.0,
            fast_mps: 10.0,
            altitude_m: 100.0,
        }
    }
}

/// Options of [`climb_through`].
#[derive(Debug, Clone, PartialEq)]
pub struct ClimbThrough {
    /// Distance of each start from the crossing point (m). Default 1000 m.
    pub distance_m: Real,
    /// Altitude of the level UAV (m); the climber passes through it at the crossing.
    /// Default 100 m.
    pub level_m: Real,
    /// Height the climber gains over its route (m), from `level − climb/2` to
    /// `level + climb/2`. Default 60 m.
    pub climb_m: Real,
}

impl Default for ClimbThrough {
    fn default() -> Self {
        Self {
            distance_m: 1000.0,
            level_m: 100.0,
            climb_m: 60.0,
        }
    }
}
