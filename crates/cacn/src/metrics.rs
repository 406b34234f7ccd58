//! The paper's evaluation (section 4, eq. 20-21, spec §8): separation, losses of separation,
//! conflicts, residual threat, extra flight time and path, and compute time.

use serde::{Deserialize, Serialize};

use crate::math::Real;

/// The metrics of one run, as written to `summary.json`.
///
/// Every key of `shared/design/interfaces.md` is here; the rest are additions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Resolver name.
    pub method: String,
    /// Number of UAVs.
    pub uav_count: usize,
    /// Simulation steps run.
    pub steps: usize,
    /// Simulated time (s).
    pub sim_time_s: Real,
    /// UAVs that reached their goals.
    pub arrived: usize,
    /// Smallest 3D distance of any pair at any time, exact between samples (m); `null` with
    /// fewer than two UAVs.
    pub min_separation_m: Option<Real>,
    /// The pair (ids) and time of the smallest distance.
    pub min_separation_pair: Option<(String, String)>,
    /// Time of the smallest distance (s).
    pub min_separation_t: Option<Real>,
    /// Loss-of-separation episodes (contiguous periods of a pair below S in 3D).
    pub los_events: usize,
    /// Total time pairs spent below S (s).
    pub los_time_s: Real,
    /// Largest severity (S − d_min)/S of any episode; 0 without losses.
    pub los_max_severity: Real,
    /// Cylinder-violation episodes (horizontal < S and vertical < S at once).
    pub cylinder_violations: usize,
    /// Traffic-alert episodes (contiguous periods per unordered pair).
    pub conflicts: usize,
    /// Intrusion prevention rate (conflicts − LoS)/conflicts; `null` without conflicts.
    pub ipr: Option<Real>,
    /// Resolution commands issued.
    pub maneuvers: usize,
    /// Commands per conflict; `null` without conflicts.
    pub maneuvers_per_conflict: Option<Real>,
    /// Key-node selections made.
    pub key_node_selections: usize,
    /// Mean residual threat factor over the key-node selections (eq. 20-21, 1/s).
    pub rtf_mean: Real,
    /// Sum of the residual threat factor over the key-node selections (1/s).
    pub rtf_sum: Real,
    /// Extra flight time summed over the UAVs that arrived (s).
    pub extra_time_s: Real,
    /// Extra flight time of each UAV, by id (s); `null` for a UAV that did not arrive.
    pub extra_time_per_uav_s: Vec<(String, Option<Real>)>,
    /// Extra path length summed over the UAVs (m).
    pub extra_path_m: Real,
    /// Nominal over flown length, over all UAVs.
    pub route_efficiency: Real,
    /// Wall time in detection and resolution (s); not deterministic.
    pub compute_s: Real,
    /// Of which detection and network building (s).
    pub detect_s: Real,
    /// Of which key-node and sense selection and commands (s).
    pub resolve_s: Real,
}
