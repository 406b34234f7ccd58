//! What a run records: one row per UAV per step, the events, and the network at the first
//! alert (the paper's Fig. 6).

use serde::Serialize;

use crate::math::{Real, Vec3};
use crate::metrics::Summary;
use crate::params::Params;
use crate::picture::Sense;
use crate::picture::{Event, Mode};

/// The state of one UAV at one step, with the paper's node attributes
/// {UAV, velocity, position, angle, t, state, sense, strength, approaching time, time cost,
/// key-node}.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryRow {
    /// Time (s).
    pub t: Real,
    /// UAV index (into [`RunResult::ids`]).
    pub uav: usize,
    /// Position (m).
    pub pos: Vec3,
    /// Velocity flown from `t` to `t + Δt` (m/s); zero once arrived.
    pub vel: Vec3,
    /// Heading θ (rad).
    pub heading: Real,
    /// Pitch φ (rad).
    pub pitch: Real,
    /// Mode (the paper's "state").
    pub mode: Mode,
    /// Sense of the command in force, if any.
    pub sense: Option<Sense>,
    /// Strength s_i in the threat network at this step (1/s).
    pub strength: Real,
    /// Smallest modified tau over the UAV's edges: the approaching time (s).
    pub approaching_time_s: Option<Real>,
    /// Flight time so far (s).
    pub time_cost_s: Real,
    /// Whether the UAV was chosen as a key node at this step.
    pub key_node: bool,
}

/// One episode of a threat-network edge: the pair was a potential threat (an edge, eq. 9-13)
/// at every step from `start` up to, not including, `end`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeSpan {
    /// The pair (i, j), i < j.
    pub pair: (usize, usize),
    /// The first step's time (s).
    pub start: Real,
    /// The time of the first step without the edge, or the run's end (s).
    pub end: Real,
}

/// The threat network at one moment, for drawing (Fig. 6).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NetworkSnapshot {
    /// Time (s).
    pub t: Real,
    /// Positions of every UAV (m).
    pub positions: Vec<Vec3>,
    /// Which UAVs were in the airspace.
    pub active: Vec<bool>,
    /// Edges (i, j, ω) of the whole network.
    pub edges: Vec<(usize, usize, Real)>,
    /// Pairs in traffic alert.
    pub alerts: Vec<(usize, usize)>,
    /// The collision space of the first key node.
    pub collision_space: Vec<usize>,
    /// The key node chosen, if any (none under `--method none`).
    pub key_node: Option<usize>,
}

/// Everything a run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// Scenario name.
    pub scenario: String,
    /// Resolver name.
    pub method: String,
    /// UAV ids, in scenario order.
    pub ids: Vec<String>,
    /// Parameters in force.
    pub params: Params,
    /// The disturbance the run flew in (`[disturbance]`; the default disturbs nothing).
    pub disturbance: crate::disturbance::Disturbance,
    /// Ids of the non-cooperative UAVs, in scenario order.
    pub non_cooperative: Vec<String>,
    /// Route starts (m).
    pub starts: Vec<Vec3>,
    /// Route goals (m).
    pub goals: Vec<Vec3>,
    /// One row per UAV per step, ordered by time then UAV.
    pub rows: Vec<TrajectoryRow>,
    /// Events ordered by time.
    pub events: Vec<Event>,
    /// Every edge episode of the threat network, ordered by start then pair: the network at
    /// any time, for the replay page.
    pub edges: Vec<EdgeSpan>,
    /// The network at the first traffic alert.
    pub first_alert: Option<NetworkSnapshot>,
    /// The metrics.
    pub summary: Summary,
}
