//! Scenarios: the UAVs of a run, their routes and the parameters, as read from a file or
//! built in code.

use serde::{Deserialize, Serialize};

use crate::math::{Real, Vec3};
use crate::params::Params;

/// One UAV of a scenario: a straight route from `start` to `goal` (metres, local ENU).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UavSpec {
    /// Unique, non-empty name.
    pub id: String,
    /// Start position (m).
    pub start: Vec3,
    /// Goal position (m).
    pub goal: Vec3,
    /// Cruise speed (m/s); `None` means `params.speed_mps`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_mps: Option<Real>,
}

/// A complete scenario: parameters and UAVs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// A human-readable name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Parameters; every key optional.
    #[serde(default)]
    pub params: Params,
    /// The UAVs (`[[uav]]` tables in TOML, the `uav` array in JSON).
    #[serde(default, rename = "uav")]
    pub uavs: Vec<UavSpec>,
}

impl Scenario {
    /// The cruise speed of UAV `i` (m/s).
    pub fn speed_of(&self, i: usize) -> Real {
        self.uavs[i].speed_mps.unwrap_or(self.params.speed_mps)
    }

    /// The scenario's display name, `"unnamed"` when it has none.
    pub fn display_name(&self) -> &str {
        self.name.as_deref().unwrap_or("unnamed")
    }
}
