//! The manoeuvre (eq. 19, spec §6): the target flight level for a sense, the vertical-rate
//! command that reaches it by the closest approach, and the test for going back to the route.

use crate::detect::{AlertThresholds, PairGeometry};
use crate::math::{Real, horizontal};
use crate::motion::{Mode, Uav, VerticalCommand, velocity_of};
use crate::network::{ThreatNetwork, Traffic};
use crate::params::Params;
use crate::sense::Sense;

/// The intruder of `k` with the smallest time to act on: among its alerting partners the
/// smallest modified tau (UAVs already inside DMOD first), else among its network neighbours.
pub fn most_urgent_intruder(
    traffic: &Traffic,
    network: &ThreatNetwork,
    k: usize,
    params: &Params,
) -> Option<(usize, PairGeometry)> {
    let th = AlertThresholds::from_params(params);
    let partners: Vec<usize> = network
        .alerts
        .iter()
        .filter_map(|&(a, b)| {
            if a == k {
                Some(b)
            } else if b == k {
                Some(a)
            } else {
                None
            }
        })
        .collect();
    let candidates: Vec<usize> = if partners.is_empty() {
        network.graph.neighbors(k).iter().map(|&(b, _)| b).collect()
    } else {
        partners
    };
    candidates
        .into_iter()
        .map(|j| (j, traffic.geometry(k, j, &th)))
        .min_by(|(ja, a), (jb, b)| {
            urgency(a)
                .total_cmp(&urgency(b))
                .then(ja.cmp(jb))
        })
}

/// Time left to act on a pair: negative inside DMOD (already there), else modified tau, else
/// the time of closest approach.
fn urgency(g: &PairGeometry) -> Real {
    g.tau_mod.unwrap_or(g.cpa.t_cpa)
}

/// A UAV whose altitude at its closest approach with `k` constrains k's target level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevelConstraint {
    /// The other UAV.
    pub uav: usize,
    /// Its predicted altitude at the horizontal closest approach with k (m).
    pub z_at_cpa: Real,
    /// The time of that closest approach (s).
    pub t_cpa: Real,
}

/// The UAVs whose altitude matters for k's flight-level change: those that will pass within
/// the protected horizontal radius of k inside the look-ahead, or are within it now.
pub fn level_constraints(traffic: &Traffic, k: usize, params: &Params) -> Vec<LevelConstraint> {
    let th = AlertThresholds::from_params(params);
    let radius = params.dmod_m.max(params.separation_m) * params.margin;
    let mut out = Vec::new();
    for j in 0..traffic.len() {
        if j == k || !traffic.active[j] {
            continue;
        }
        let g = traffic.geometry(k, j, &th);
        let near_now = g.cpa.range < radius;
        let will_pass =
            g.cpa.closing && g.cpa.d_cpa < radius && g.cpa.t_cpa < params.t_net();
        if near_now || will_pass {
            let t = g.cpa.t_cpa;
            out.push(LevelConstraint {
                uav: j,
                z_at_cpa: traffic.pos[j].z + traffic.vel[j].z * t,
                t_cpa: t,
            });
        }
    }
    out
}

/// The target altitude z* for sense `s` against intruder `j` (spec §6): z_j(t_cpa) + s·m·S,
/// then pushed past every constraining UAV whose predicted altitude lies within m·S of it, so
/// the target that clears one intruder does not meet the next.
///
/// Returns `None` when the target lies beyond the floor or the ceiling: that sense is not
/// available.
pub fn target_altitude(
    j_z_at_cpa: Real,
    sense: Sense,
    constraints: &[LevelConstraint],
    params: &Params,
) -> Option<Real> {
    let s = sense.sign();
    let gap = params.margin * params.separation_m;
    let mut z = j_z_at_cpa + s * gap;
    let mut levels: Vec<Real> = constraints.iter().map(|c| c.z_at_cpa).collect();
    levels.sort_by(|a, b| (s * a).total_cmp(&(s * b)));
    // One pass in the direction of the sense suffices: z only moves in that direction, so the
    // levels already passed stay at least m·S behind.
    for zc in levels {
        if (z - zc).abs() < gap {
            z = zc + s * gap;
        }
    }
    (params.min_altitude_m..=params.max_altitude_m)
        .contains(&z)
        .then_some(z)
}

/// The vertical command for UAV `k` with sense `s` against its most urgent intruder `j`: the
/// rate (z* − z_k)/max(t_cpa, Δt), within the pitch bound.
///
/// Returns `None` when the sense is blocked by the floor or the ceiling.
pub fn vertical_command(
    traffic: &Traffic,
    uav: &Uav,
    k: usize,
    intruder: Option<(usize, PairGeometry)>,
    sense: Sense,
    t: Real,
    params: &Params,
) -> Option<VerticalCommand> {
    let constraints = level_constraints(traffic, k, params);
    let (j, t_cpa, z_ref) = match intruder {
        Some((j, g)) => (
            Some(j),
            g.cpa.t_cpa,
            traffic.pos[j].z + traffic.vel[j].z * g.cpa.t_cpa,
        ),
        None => (None, 0.0, traffic.pos[k].z),
    };
    let target_z = target_altitude(z_ref, sense, &constraints, params)?;
    let max_rate = uav.speed * params.pitch_max_rad.sin();
    let rate = ((target_z - uav.pos.z).abs() / t_cpa.max(params.step_s)).min(max_rate);
    Some(VerticalCommand {
        sense,
        target_z,
        rate_mps: rate.max(1e-3),
        intruder: j,
        issued_at: t,
    })
}

/// The velocity k would fly under `cmd` once its pitch has settled (for predictions).
pub fn commanded_velocity(uav: &Uav, cmd: &VerticalCommand, params: &Params) -> crate::math::Vec3 {
    let vz = cmd.sense.sign() * cmd.rate_mps;
    let pitch = (vz / uav.speed)
        .clamp(-1.0, 1.0)
        .asin()
        .clamp(-params.pitch_max_rad, params.pitch_max_rad);
    velocity_of(uav.speed, uav.heading, pitch)
}

/// Whether UAV `k`, now avoiding, may start back to its route (spec §6): it has no alert, its
/// intruder is diverging and at least S away, and flying the return raises no alert with
/// anyone.
pub fn may_return(traffic: &Traffic, network: &ThreatNetwork, uavs: &[Uav], k: usize, params: &Params) -> bool {
    let uav = &uavs[k];
    let Some(cmd) = uav.command else {
        return true;
    };
    if uav.mode != Mode::Avoid || network.in_alert(k) {
        return false;
    }
    if let Some(j) = cmd.intruder
        && traffic.active[j]
    {
        let r = traffic.pos[j] - traffic.pos[k];
        let v = traffic.vel[j] - traffic.vel[k];
        let diverging = horizontal(r).dot(horizontal(v)) >= 0.0;
        if !diverging || r.length() < params.separation_m {
            return false;
        }
    }
    let mut trial = uav.clone();
    trial.mode = Mode::Return;
    trial.plan_step(params);
    let v_return = trial.velocity();
    let th = AlertThresholds::from_params(params);
    (0..traffic.len()).all(|j| {
        j == k
            || !traffic.active[j]
            || !PairGeometry::new(traffic.pos[j] - traffic.pos[k], traffic.vel[j] - v_return, &th).ta
    })
}
