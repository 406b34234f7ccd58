//! The threat network (eq. 9-13, spec §3): UAVs as nodes, potential threats as weighted edges,
//! and the collision spaces, the connected components that hold a traffic alert.

mod graph;
mod weight;

pub use graph::Graph;
pub use weight::{COINCIDENT_RANGE_M, is_potential_threat, threat_weight};

use std::collections::BTreeSet;

use crate::detect::{AlertThresholds, PairGeometry, VerticalIntent};
use crate::math::{Real, Vec3};
use crate::motion::Uav;
use crate::params::Params;

/// The positions and velocities of every UAV at one moment; inactive (arrived) UAVs take no
/// part in detection.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Traffic {
    /// Positions (m).
    pub pos: Vec<Vec3>,
    /// Velocities for the coming step (m/s).
    pub vel: Vec<Vec3>,
    /// Whether each UAV is still in the airspace.
    pub active: Vec<bool>,
    /// Seconds until each UAV levels off at its commanded level (infinite in straight flight);
    /// empty means every UAV flies straight. See [`crate::detect::VerticalIntent`].
    pub level_s: Vec<Real>,
}

impl Traffic {
    /// The traffic of `uavs` now, with their commanded levels.
    pub fn from_uavs(uavs: &[Uav]) -> Self {
        Self {
            pos: uavs.iter().map(|u| u.pos).collect(),
            vel: uavs.iter().map(Uav::velocity).collect(),
            active: uavs.iter().map(Uav::is_active).collect(),
            level_s: uavs.iter().map(Uav::time_to_level).collect(),
        }
    }

    /// Updates UAV `k` after its plan changed.
    pub fn refresh(&mut self, k: usize, uav: &Uav) {
        self.pos[k] = uav.pos;
        self.vel[k] = uav.velocity();
        self.active[k] = uav.is_active();
        if let Some(l) = self.level_s.get_mut(k) {
            *l = uav.time_to_level();
        }
    }

    /// The vertical intents of the pair (i, j).
    pub fn intent(&self, i: usize, j: usize) -> VerticalIntent {
        let level = |k: usize| self.level_s.get(k).copied().unwrap_or(Real::INFINITY);
        VerticalIntent {
            vz_i: self.vel[i].z,
            vz_j: self.vel[j].z,
            level_i_s: level(i),
            level_j_s: level(j),
        }
    }

    /// Number of UAVs, active or not.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether there are no UAVs.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// The detection quantities of the pair (i, j), relative to i, with their commanded levels.
    pub fn geometry(&self, i: usize, j: usize, th: &AlertThresholds) -> PairGeometry {
        let intent = self.intent(i, j);
        PairGeometry::with_intent(self.pos[j] - self.pos[i], self.vel[j] - self.vel[i], Some(&intent), th)
    }
}

/// What a pair is to the network: an alert, a potential threat, or nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairStatus {
    /// The traffic alert holds.
    pub ta: bool,
    /// The pair is an edge; every alerting pair is one (so the collision space holds it).
    pub edge: bool,
    /// The edge weight ω (1/s).
    pub weight: f64,
}

/// Classifies the pair (i, j) of `traffic`.
pub fn pair_status(traffic: &Traffic, i: usize, j: usize, params: &Params) -> PairStatus {
    let th = AlertThresholds::from_params(params);
    let r = traffic.pos[j] - traffic.pos[i];
    let v = traffic.vel[j] - traffic.vel[i];
    let g = traffic.geometry(i, j, &th);
    let edge = g.ta || is_potential_threat(&g, r, v, params);
    PairStatus {
        ta: g.ta,
        edge,
        weight: if edge { threat_weight(r, v) } else { 0.0 },
    }
}

/// The threat network of the whole airspace and its alerting pairs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ThreatNetwork {
    /// Nodes are UAV indices; inactive UAVs are isolated.
    pub graph: Graph,
    /// Pairs (i, j), i < j, in traffic alert.
    pub alerts: BTreeSet<(usize, usize)>,
}

impl ThreatNetwork {
    /// Builds the network over all pairs of active UAVs: the all-pairs reference.
    ///
    /// # Complexity
    /// O(n²) time.
    pub fn build(traffic: &Traffic, params: &Params) -> Self {
        let n = traffic.len();
        let mut net = Self {
            graph: Graph::with_nodes(n),
            alerts: BTreeSet::new(),
        };
        for i in 0..n {
            if !traffic.active[i] {
                continue;
            }
            for j in i + 1..n {
                if traffic.active[j] {
                    net.insert_pair(traffic, i, j, params);
                }
            }
        }
        net
    }

    fn insert_pair(&mut self, traffic: &Traffic, i: usize, j: usize, params: &Params) {
        let s = pair_status(traffic, i, j, params);
        if s.ta {
            self.alerts.insert((i, j));
        }
        if s.edge {
            self.graph.add_edge(i, j, s.weight);
        }
    }

    /// Recomputes every pair of UAV `k` after its velocity changed in `traffic`.
    pub fn update_node(&mut self, traffic: &Traffic, k: usize, params: &Params) {
        self.graph.clear_edges(k);
        self.alerts.retain(|&(a, b)| a != k && b != k);
        if !traffic.active[k] {
            return;
        }
        for j in 0..traffic.len() {
            if j != k && traffic.active[j] {
                let (a, b) = if k < j { (k, j) } else { (j, k) };
                self.insert_pair(traffic, a, b, params);
            }
        }
    }

    /// The collision spaces: connected components holding at least one alerting pair, each
    /// sorted, in order of their smallest UAV.
    pub fn collision_spaces(&self) -> Vec<Vec<usize>> {
        self.graph
            .components()
            .into_iter()
            .filter(|c| c.len() > 1 && self.alerts.iter().any(|&(a, _)| c.binary_search(&a).is_ok()))
            .collect()
    }

    /// Whether UAV `k` is in any alerting pair.
    pub fn in_alert(&self, k: usize) -> bool {
        self.alerts.iter().any(|&(a, b)| a == k || b == k)
    }
}
