//! The manoeuvre (eq. 19, spec §6): the target flight level for a sense, the vertical-rate
//! command that reaches it by the closest approach, and the test for going back to the route.

use crate::detect::{PairGeometry, interval_within};
use crate::math::{Real, horizontal};
use crate::network::ThreatNetwork;
use crate::params::{Params, RateRule, TargetRule};
use crate::picture::Sense;
use crate::picture::Traffic;
use crate::picture::{Flight, Mode, VerticalCommand, velocity_of};
use crate::resolve::common::{most_urgent_intruder, predicted_altitude};

/// A UAV whose altitude constrains k's flight-level change: while it is horizontally within
/// the protected radius of k, its altitude spans `lo..=hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevelConstraint {
    /// The other UAV.
    pub uav: usize,
    /// Its lowest predicted altitude while horizontally close (m).
    pub lo: Real,
    /// Its highest predicted altitude while horizontally close (m).
    pub hi: Real,
    /// When it comes within the protected radius of k (s from now; 0 if it is already).
    pub t_in: Real,
    /// When it leaves it again (s from now, at most the look-ahead).
    pub t_out: Real,
    /// Its altitude now (m).
    pub z_now: Real,
    /// The level it is committed to, when it is in traffic alert with k and flies a vertical
    /// command (avoiding: its target; returning: its route): two UAVs of one encounter that
    /// both manoeuvre must not cross each other's level (TCAS's complementary senses).
    pub committed: Option<Real>,
}

/// The UAVs whose altitude matters for k's flight-level change: those that are, or will be
/// within the look-ahead, horizontally closer to k than the protected radius
/// max(DMOD, S)·m, with their altitude range over that time, ascending.
///
/// The candidates come from the network's broad phase ([`ThreatNetwork::candidates`]), a
/// superset of the UAVs that can come that close, each then tested exactly: the result is
/// that of testing every UAV.
///
/// # Complexity
/// O(c + m log m) for c UAVs in the grid cells around k and m constraints; O(n + m log m) for a
/// network built without the grid.
pub fn level_constraints(
    traffic: &Traffic,
    network: &ThreatNetwork,
    flights: &[Flight],
    k: usize,
    params: &Params,
) -> Vec<LevelConstraint> {
    let radius = params.dmod_m.max(params.separation_m) * params.margin;
    let speed_k = horizontal(traffic.vel[k]).length();
    let mut out = Vec::new();
    let partners = network.alert_partners(k);
    // The order of the constraints does not matter to their users (sorted by altitude and
    // UAV, or folded by min and max); they come ascending for readers.
    network.for_each_candidate(traffic, k, speed_k, radius, params.t_net(), |j| {
        let r = traffic.pos[j] - traffic.pos[k];
        let v = traffic.vel[j] - traffic.vel[k];
        let flat = |x: crate::math::Vec3| crate::math::Vec3::new(x.x, x.y, 0.0);
        let Some((t_in, t_out)) = interval_within(flat(r), flat(v), radius, params.t_net()) else {
            return;
        };
        let za = predicted_altitude(&flights[j], traffic.vel[j].z, t_in);
        let zb = predicted_altitude(&flights[j], traffic.vel[j].z, t_out);
        out.push(LevelConstraint {
            uav: j,
            lo: za.min(zb),
            hi: za.max(zb),
            t_in,
            t_out,
            z_now: traffic.pos[j].z,
            committed: partners
                .binary_search(&j)
                .is_ok()
                .then(|| committed_level(&flights[j]))
                .flatten(),
        });
    });
    out.sort_unstable_by_key(|c| c.uav);
    out
}

/// The target altitude z* for sense `s` (spec §6): from k's altitude, pushed past every
/// constraining UAV whose altitude range comes within m·S of it, so the level that clears the
/// intruder does not meet the next UAV. Against the intruder alone this is the spec's
/// z_j(t_cpa) + s·m·S for a level intruder.
///
/// Returns `None` when the target lies beyond the floor or the ceiling, or beyond the level of
/// a UAV that is already horizontally within the protected radius on that side: crossing its
/// level now cannot be done without losing separation, so that sense is closed.
pub fn target_altitude(
    z_k: Real,
    sense: Sense,
    constraints: &[LevelConstraint],
    params: &Params,
) -> Option<Real> {
    let s = sense.sign();
    let gap = params.margin * params.separation_m;
    let mut z = z_k;
    let mut sorted: Vec<&LevelConstraint> = constraints.iter().collect();
    // Climbing, the constraints are passed in order of their tops; descending, of their
    // bottoms. One pass suffices: z only moves in the sense, away from those already passed.
    sorted.sort_by(|a, b| {
        let ka = if s > 0.0 { a.hi } else { -a.lo };
        let kb = if s > 0.0 { b.hi } else { -b.lo };
        ka.total_cmp(&kb).then(a.uav.cmp(&b.uav))
    });
    // The nearest level of an adjacent UAV lying beyond k in the sense: no target may pass it.
    let wall = constraints
        .iter()
        .filter(|c| c.t_in <= 0.0 && s * (if s > 0.0 { c.lo } else { c.hi } - z_k) > 0.0)
        .map(|c| s * (if s > 0.0 { c.lo } else { c.hi }))
        .fold(Real::INFINITY, Real::min);
    for c in sorted {
        if z > c.lo - gap && z < c.hi + gap {
            z = if s > 0.0 { c.hi + gap } else { c.lo - gap };
        }
    }
    if s * z > wall {
        return None;
    }
    (params.min_altitude_m..=params.max_altitude_m)
        .contains(&z)
        .then_some(z)
}

/// The level UAV `u` flies to under a vertical command: its target while avoiding, its route
/// while returning; `None` in straight flight.
fn committed_level(u: &Flight) -> Option<Real> {
    match (u.mode, u.command) {
        (Mode::Avoid, Some(c)) => Some(c.target_z),
        (Mode::Return, Some(_)) => Some(u.route_altitude_at(u.pos)),
        _ => None,
    }
}

/// Below this vertical distance (m) two UAVs count as co-altitude: neither is above the other.
const LEVEL_TIE_M: Real = 1.0;

/// Whether k, flying from `z_k` to `target`, swaps levels with constraint `c`, a UAV that
/// flies to a committed level of its own: the order of the two levels at the end is the
/// reverse of their order now. Two co-altitude UAVs cross when both leave the level in the
/// same sense (TCAS coordinates them into opposite senses); a co-altitude UAV holding its
/// level is crossed by nobody.
fn crosses(z_k: Real, target: Real, c: &LevelConstraint) -> bool {
    let Some(z_j_end) = c.committed else {
        return false;
    };
    let now = z_k - c.z_now;
    let end = target - z_j_end;
    if now.abs() <= LEVEL_TIE_M {
        let moving_j = z_j_end - c.z_now;
        let moving_k = target - z_k;
        return moving_j.abs() > LEVEL_TIE_M && moving_j * moving_k > 0.0;
    }
    now * end < 0.0
}

/// The paper's target for sense `s` against the most urgent intruder alone: its altitude at
/// the closest approach, z_j(t_cpa), plus s·m·S, never against the sense (spec §6). `None`
/// beyond the floor or the ceiling.
fn intruder_target(
    z_k: Real,
    vz_k: Real,
    sense: Sense,
    intruder: Option<(usize, PairGeometry)>,
    params: &Params,
) -> Option<Real> {
    let s = sense.sign();
    let gap = params.margin * params.separation_m;
    let z = match intruder {
        // z_at_cpa = r_z + (vz_j − vz_k)·t_cpa, so j's own altitude then is
        // z_k + z_at_cpa + vz_k·t_cpa.
        Some((_, g)) => z_k + g.z_at_cpa + vz_k * g.cpa.t_cpa + s * gap,
        None => z_k + s * gap,
    };
    let z = if s * (z - z_k) < 0.0 { z_k } else { z };
    (params.min_altitude_m..=params.max_altitude_m)
        .contains(&z)
        .then_some(z)
}

/// A command and whether it can be flown in time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannedCommand {
    /// The command.
    pub command: VerticalCommand,
    /// Whether the climb or descent stays clear of every constraining UAV on the way.
    pub reachable: bool,
    /// Whether the target lies across the level of a UAV that flies a vertical command of its
    /// own (it is above k and k ends above it, or the reverse): the two would swap levels
    /// while both manoeuvre, which TCAS's coordination forbids.
    pub crossing: bool,
    /// How deep (m) the path still cuts into the protected zone of the worst constraining UAV;
    /// 0 when reachable. Between two senses that cannot be flown cleanly, the shallower wins.
    pub violation_m: Real,
}

/// How deep k's vertical path cuts into the protected zones of the constraints when k moves
/// from `z_k` toward `target` at `rate`: for each constraint, k's altitude range during the
/// time the other UAV is horizontally close must lie wholly above its top plus the gap or
/// wholly below its bottom minus the gap.
fn path_violation(
    z_k: Real,
    target: Real,
    rate: Real,
    constraints: &[LevelConstraint],
    gap: Real,
) -> Real {
    let dz = target - z_k;
    let at = |t: Real| z_k + dz.signum() * (rate * t).min(dz.abs());
    constraints
        .iter()
        .map(|c| {
            let (za, zb) = (at(c.t_in), at(c.t_out));
            let (a, b) = (za.min(zb), za.max(zb));
            let (lo, hi) = (c.lo - gap, c.hi + gap);
            if b <= lo || a >= hi {
                0.0
            } else {
                (b - lo).min(hi - a)
            }
        })
        .fold(0.0, Real::max)
}

/// What choosing a key UAV's manoeuvre needs to know of its surroundings, found once per key
/// UAV: both senses, and the kept-sense test before them, plan against the same traffic.
#[derive(Debug, Clone, PartialEq)]
pub struct Surroundings {
    /// The key UAV.
    pub k: usize,
    /// Its most urgent intruder and their geometry ([`most_urgent_intruder`]).
    pub intruder: Option<(usize, PairGeometry)>,
    /// The UAVs its flight-level change must clear ([`level_constraints`]).
    pub constraints: Vec<LevelConstraint>,
}

impl Surroundings {
    /// The surroundings of UAV `k` now.
    ///
    /// # Complexity
    /// O(c + m log m) for c UAVs in the grid cells around k and m constraints.
    pub fn of(
        traffic: &Traffic,
        network: &ThreatNetwork,
        flights: &[Flight],
        k: usize,
        params: &Params,
    ) -> Self {
        Self {
            k,
            intruder: most_urgent_intruder(traffic, network, k, params),
            constraints: level_constraints(traffic, network, flights, k, params),
        }
    }

    /// The vertical command for the key UAV `uav` with sense `sense` (spec §6).
    ///
    /// The spec's rate is (z* − z_k)/max(t_cpa, Δt). It is kept when it clears every UAV on
    /// the way; otherwise the gentlest faster rate that does, up to the pitch bound. For a
    /// head-on pair the two coincide, but for UAVs converging slowly on near-parallel tracks,
    /// or a level to be crossed before another UAV arrives, the separation is lost long
    /// before the closest approach, which a target reached only at t_cpa would not prevent.
    ///
    /// Returns `None` when the sense is blocked by the floor or the ceiling.
    pub fn plan(
        &self,
        uav: &Flight,
        sense: Sense,
        t: Real,
        params: &Params,
    ) -> Option<PlannedCommand> {
        let constraints = &self.constraints;
        let z_k = uav.pos.z;
        let target_z = match params.cn.target {
            TargetRule::All => target_altitude(z_k, sense, constraints, params)?,
            TargetRule::Intruder => {
                intruder_target(z_k, uav.velocity().z, sense, self.intruder, params)?
            }
        };
        let gap = params.margin * params.separation_m;
        let max_rate = (uav.speed * params.pitch_max_rad.sin()).max(Real::MIN_POSITIVE);
        let t_cpa = self.intruder.map_or(0.0, |(_, g)| g.cpa.t_cpa);
        // The floor of 1 mm/s keeps a command from stalling; a UAV whose pitch bound allows
        // less (a very slow UAV, a tiny pitch_max_rad) climbs at what it can.
        let spec_rate = ((target_z - z_k).abs() / t_cpa.max(params.step_s))
            .clamp(1e-3_f64.min(max_rate), max_rate);
        let ladder: &[Real] = match params.cn.rate {
            RateRule::Ladder => &[0.125, 0.25, 0.5, 0.75, 1.0],
            RateRule::Spec => &[],
        };
        let faster = ladder
            .iter()
            .map(|f| f * max_rate)
            .filter(|&r| r > spec_rate);
        let mut best = (Real::INFINITY, spec_rate);
        for rate in std::iter::once(spec_rate).chain(faster) {
            let v = path_violation(z_k, target_z, rate, constraints, gap);
            if v < best.0 - 1e-9 {
                best = (v, rate);
            }
            if v <= 0.0 {
                break;
            }
        }
        Some(PlannedCommand {
            command: VerticalCommand {
                sense,
                target_z,
                rate_mps: best.1,
                intruder: self.intruder.map(|(j, _)| j),
                issued_at: t,
            },
            reachable: best.0 <= 0.0,
            crossing: constraints.iter().any(|c| crosses(z_k, target_z, c)),
            violation_m: best.0,
        })
    }
}

impl Surroundings {
    /// Levelling off where the key UAV `uav` is now, as a planned command: the third option
    /// beside climb and descend when neither can be flown cleanly. Its sense is that of the
    /// vertical motion it stops (descend when level). It crosses nobody; its violation is how
    /// deep the level now lies in the protected zone of the worst constraining UAV.
    pub fn hold(&self, uav: &Flight, t: Real, params: &Params) -> PlannedCommand {
        let z_k = uav.pos.z;
        let gap = params.margin * params.separation_m;
        let rate = (uav.speed * params.pitch_max_rad.sin()).max(Real::MIN_POSITIVE);
        let violation = path_violation(z_k, z_k, rate, &self.constraints, gap);
        let sense = match uav.command.filter(|_| uav.mode != Mode::Cruise) {
            Some(c) => c.sense,
            None if uav.velocity().z > 0.0 => Sense::Climb,
            None => Sense::Descend,
        };
        PlannedCommand {
            command: VerticalCommand {
                sense,
                target_z: z_k,
                rate_mps: rate,
                intruder: self.intruder.map(|(j, _)| j),
                issued_at: t,
            },
            reachable: violation <= 0.0,
            crossing: false,
            violation_m: violation,
        }
    }
}

/// The vertical command for UAV `k` with sense `s` against its most urgent intruder
/// ([`Surroundings::plan`] of [`Surroundings::of`]).
///
/// Returns `None` when the sense is blocked by the floor or the ceiling.
pub fn vertical_command(
    traffic: &Traffic,
    network: &ThreatNetwork,
    flights: &[Flight],
    k: usize,
    sense: Sense,
    t: Real,
    params: &Params,
) -> Option<PlannedCommand> {
    Surroundings::of(traffic, network, flights, k, params).plan(&flights[k], sense, t, params)
}

/// The velocity k would fly under `cmd` once its pitch has settled (for predictions).
pub fn commanded_velocity(
    uav: &Flight,
    cmd: &VerticalCommand,
    params: &Params,
) -> crate::math::Vec3 {
    let vz = cmd.sense.sign() * cmd.rate_mps;
    let pitch = (vz / uav.speed)
        .clamp(-1.0, 1.0)
        .asin()
        .clamp(-params.pitch_max_rad, params.pitch_max_rad);
    velocity_of(uav.speed, uav.heading, pitch)
}
