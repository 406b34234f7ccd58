//! The manoeuvre (eq. 19, spec §6): the target flight level for a sense, the vertical-rate
//! command that reaches it by the closest approach, and the test for going back to the route.

use crate::detect::{PairGeometry, interval_within};
use crate::math::{Real, Vec3, horizontal};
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
    /// Its position now (m).
    pub pos: Vec3,
    /// Its velocity now (m/s).
    pub vel: Vec3,
    /// The level its vertical motion stops at (its target while avoiding, its route while
    /// returning), as in [`predicted_altitude`].
    pub stop: Option<Real>,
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
            pos: traffic.pos[j],
            vel: traffic.vel[j],
            stop: committed_level(&flights[j]),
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
        if timed(params) {
            return self.plan_in_time(uav, sense, t, params);
        }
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

/// Whether the default target and rate rules are in force: the plan is then made in time
/// ([`Surroundings::plan`]).
fn timed(params: &Params) -> bool {
    params.cn.target == TargetRule::All && params.cn.rate == RateRule::Ladder
}

/// A vertical profile of the key UAV: level until `delay`, then at `rate` toward `target`,
/// level there.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Profile {
    z0: Real,
    target: Real,
    rate: Real,
    delay: Real,
}

impl Profile {
    /// When the climb or descent ends (s from now).
    fn arrival(&self) -> Real {
        self.delay + (self.target - self.z0).abs() / self.rate
    }

    /// The altitude `t` seconds from now.
    fn z(&self, t: Real) -> Real {
        let dz = self.target - self.z0;
        let moved = (self.rate * (t - self.delay).max(0.0)).min(dz.abs());
        self.z0 + dz.signum() * moved
    }
}

impl LevelConstraint {
    /// Its predicted altitude `t` seconds from now ([`predicted_altitude`] on the stored
    /// state).
    fn z(&self, t: Real) -> Real {
        let linear = self.pos.z + self.vel.z * t;
        match self.stop {
            Some(level)
                if (level - self.pos.z) * self.vel.z >= 0.0
                    && (linear - self.pos.z).abs() > (level - self.pos.z).abs() =>
            {
                level
            }
            _ => linear,
        }
    }

    /// When it levels off at its committed level (s from now), if it does.
    fn levels_at(&self) -> Option<Real> {
        let level = self.stop?;
        let dz = level - self.pos.z;
        (self.vel.z.abs() > 1e-9 && dz * self.vel.z > 0.0).then(|| dz / self.vel.z)
    }
}

impl Surroundings {
    /// The plan for sense `sense` made in time (the default target and rate rules): the
    /// nearest level in that sense that keeps m·S of vertical distance from every constraining
    /// UAV during the time it is horizontally close to k, flown at the gentlest rate of the
    /// ladder that does so, starting now or, when a UAV still beside k blocks the way, a few
    /// seconds later (the command is then to hold the level until the way is open). A UAV
    /// that passes k before k reaches its level, or arrives after k has passed it, does not
    /// push the target: only the levels met while close count. When no level is clean, the
    /// profile that cuts least deep into a protected zone.
    ///
    /// The windows of horizontal proximity are found at both of k's horizontal speeds, level
    /// and during the climb or descent (v·cos φ), and joined.
    ///
    /// # Complexity
    /// O(l·d·r·m) for l candidate levels (two per constraint), d start times, r rates and m
    /// constraints; the search stops at the first clean profile.
    fn plan_in_time(
        &self,
        uav: &Flight,
        sense: Sense,
        t: Real,
        params: &Params,
    ) -> Option<PlannedCommand> {
        let s = sense.sign();
        let z_k = uav.pos.z;
        let gap = params.margin * params.separation_m;
        let band = params.min_altitude_m..=params.max_altitude_m;
        let mut levels: Vec<Real> = self
            .constraints
            .iter()
            .flat_map(|c| [c.lo - gap, c.hi + gap])
            .chain(std::iter::once(z_k + s * gap))
            .filter(|z| s * (z - z_k) > LEVEL_TIE_M && band.contains(z))
            .collect();
        if let Some(z) = target_altitude_unwalled(z_k, sense, &self.constraints, params) {
            levels.push(z);
        }
        if levels.is_empty() {
            return None;
        }
        levels.sort_by(|a, b| (a - z_k).abs().total_cmp(&(b - z_k).abs()));
        levels.dedup_by(|a, b| (*a - *b).abs() < 0.5);
        let max_rate = (uav.speed * params.pitch_max_rad.sin()).max(Real::MIN_POSITIVE);
        let t_cpa = self.intruder.map_or(0.0, |(_, g)| g.cpa.t_cpa);
        let mut best: Option<(Cut, Profile)> = None;
        // The windows of each speed, computed once for the whole search.
        let level_windows = self.windows(uav, uav.speed, params);
        let mut during_windows: Vec<(u64, Windows)> = Vec::new();
        'search: for &target in &levels {
            let spec_rate = ((target - z_k).abs() / t_cpa.max(params.step_s))
                .clamp(1e-3_f64.min(max_rate), max_rate);
            for delay in START_DELAYS_S {
                for rate in std::iter::once(spec_rate).chain(
                    RATE_LADDER
                        .iter()
                        .map(|f| f * max_rate)
                        .filter(|&r| r > spec_rate),
                ) {
                    let p = Profile {
                        z0: z_k,
                        target,
                        rate,
                        delay,
                    };
                    let vh = (uav.speed * uav.speed - p.rate * p.rate).max(0.0).sqrt();
                    let during = if (p.target - p.z0).abs() > LEVEL_TIE_M {
                        let at = match during_windows.iter().position(|(v, _)| *v == vh.to_bits()) {
                            Some(at) => at,
                            None => {
                                during_windows.push((vh.to_bits(), self.windows(uav, vh, params)));
                                during_windows.len() - 1
                            }
                        };
                        Some(during_windows[at].1.as_slice())
                    } else {
                        None
                    };
                    // A profile cutting deeper than the best so far cannot replace it.
                    let bound = best.map(|(b, _)| b.depth + CUT_DEPTH_TIE_M);
                    let Some(cut) = self.profile_cut_in(&p, gap, &level_windows, during, bound)
                    else {
                        continue;
                    };
                    if best.is_none_or(|(b, _)| cut.less_than(&b)) {
                        best = Some((cut, p));
                    }
                    if cut.depth <= 0.0 {
                        break 'search;
                    }
                }
            }
        }
        let (cut, p) = best?;
        let violation = cut.depth;
        let command = VerticalCommand {
            sense,
            target_z: if p.delay > 0.0 { z_k } else { p.target },
            rate_mps: p.rate,
            intruder: self.intruder.map(|(j, _)| j),
            issued_at: t,
        };
        Some(PlannedCommand {
            command,
            reachable: violation <= 0.0,
            crossing: self.constraints.iter().any(|c| crosses(z_k, p.target, c)),
            violation_m: violation,
        })
    }

    /// How far profile `p` of the key UAV `uav` cuts into the protected zones: how deep (m·S
    /// less the smallest vertical distance to the worst constraining UAV while the two are
    /// horizontally within the protected radius; 0 when it never does), and for how long (the
    /// seconds, summed over the constraining UAVs, during which k is within m·S vertically of
    /// one while horizontally within the protected radius of it).
    ///
    /// The duration matters when the other UAV is already horizontally close: k's level now
    /// then sets the depth of every profile alike, and only the time spent inside tells a
    /// climb that leaves the zone at once from one that lingers.
    fn profile_cut(&self, uav: &Flight, p: &Profile, gap: Real, params: &Params) -> Cut {
        let level = self.windows(uav, uav.speed, params);
        let vh = (uav.speed * uav.speed - p.rate * p.rate).max(0.0).sqrt();
        let during = ((p.target - p.z0).abs() > LEVEL_TIE_M).then(|| self.windows(uav, vh, params));
        self.profile_cut_in(p, gap, &level, during.as_deref(), None)
            .expect("no bound, no cut-off")
    }

    /// Per constraint, when the key UAV flying `uav`'s heading at horizontal speed `speed` is
    /// within the protected radius of it over the network horizon (the windows of
    /// [`Surroundings::profile_cut`], the same for every profile of one speed: computed once
    /// per speed by the search in time).
    fn windows(&self, uav: &Flight, speed: Real, params: &Params) -> Windows {
        let radius = params.dmod_m.max(params.separation_m) * params.margin;
        let horizon = params.t_net();
        let (sh, ch) = uav.heading.sin_cos();
        let flat = |x: Vec3| Vec3::new(x.x, x.y, 0.0);
        self.constraints
            .iter()
            .map(|c| {
                interval_within(
                    flat(c.pos - uav.pos),
                    flat(c.vel) - Vec3::new(ch * speed, sh * speed, 0.0),
                    radius,
                    horizon,
                )
            })
            .collect()
    }

    /// [`Surroundings::profile_cut`] with its windows given: `level` at the UAV's speed,
    /// `during` at its speed while it climbs or descends (`None` when `p` holds the level);
    /// `None` as soon as it is found deeper than `deeper_than` (m), which the search's best
    /// profile so far makes a bound: such a profile can never be chosen.
    fn profile_cut_in(
        &self,
        p: &Profile,
        gap: Real,
        level: &[Option<(Real, Real)>],
        during: Option<&[Option<(Real, Real)>]>,
        deeper_than: Option<Real>,
    ) -> Option<Cut> {
        let mut worst: Real = 0.0;
        let mut seconds: Real = 0.0;
        for (i, c) in self.constraints.iter().enumerate() {
            let (t_in, t_out) = match (level[i], during.and_then(|d| d[i])) {
                (Some(a), Some(b)) => (a.0.min(b.0), a.1.max(b.1)),
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => continue,
            };
            let mut times = [
                t_in,
                t_out,
                p.delay,
                p.arrival(),
                c.levels_at().unwrap_or(t_in),
            ];
            for x in &mut times {
                *x = x.clamp(t_in, t_out);
            }
            times.sort_by(Real::total_cmp);
            let mut min_d = Real::INFINITY;
            let mut last: Option<(Real, Real)> = None;
            for &at in &times {
                let d = p.z(at) - c.z(at);
                if let Some((t0, d0)) = last {
                    if d0 * d < 0.0 {
                        min_d = 0.0;
                    }
                    seconds += time_within(d0, d, at - t0, gap);
                }
                min_d = min_d.min(d.abs());
                last = Some((at, d));
            }
            worst = worst.max(gap - min_d);
            if deeper_than.is_some_and(|b| worst > b) {
                return None;
            }
        }
        Some(Cut {
            depth: worst,
            seconds,
        })
    }
}

/// Per constraint of a [`Surroundings`], the time window (s) within the protected radius of it,
/// if any ([`Surroundings::profile_cut`]).
type Windows = Vec<Option<(Real, Real)>>;

/// How far a profile of the key UAV cuts into the protected zones it meets
/// ([`Surroundings::profile_cut`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cut {
    /// m·S less the smallest vertical distance to the worst constraining UAV (m); ≤ 0 clean.
    depth: Real,
    /// Seconds within m·S vertically of a constraining UAV while horizontally close to it.
    seconds: Real,
}

/// Two cut depths closer than this (m) are equally deep ([`Cut::less_than`]).
const CUT_DEPTH_TIE_M: Real = 1e-9;

impl Cut {
    /// The order of the search: less deep first; among equally deep cuts, the shorter.
    fn less_than(&self, other: &Cut) -> bool {
        self.depth < other.depth - CUT_DEPTH_TIE_M
            || (self.depth <= other.depth + CUT_DEPTH_TIE_M && self.seconds < other.seconds - 1e-6)
    }
}

/// The time (s) within an interval of `span` seconds during which a vertical distance going
/// linearly from `d0` to `d1` is less than `gap` in magnitude.
fn time_within(d0: Real, d1: Real, span: Real, gap: Real) -> Real {
    if span <= 0.0 {
        return 0.0;
    }
    let slope = d1 - d0;
    if slope.abs() < 1e-12 {
        return if d0.abs() < gap { span } else { 0.0 };
    }
    let (a, b) = ((-gap - d0) / slope, (gap - d0) / slope);
    let (lo, hi) = (a.min(b).clamp(0.0, 1.0), a.max(b).clamp(0.0, 1.0));
    (hi - lo) * span
}

/// [`target_altitude`] without the closing wall: the level past every constraint in the
/// sense, within the band.
fn target_altitude_unwalled(
    z_k: Real,
    sense: Sense,
    constraints: &[LevelConstraint],
    params: &Params,
) -> Option<Real> {
    let mut open: Vec<LevelConstraint> = constraints.to_vec();
    for c in &mut open {
        c.t_in = c.t_in.max(Real::MIN_POSITIVE);
    }
    target_altitude(z_k, sense, &open, params)
}

/// Start times (s from now) the plan in time tries: a UAV beside k may block a level change
/// that is open a few seconds later.
const START_DELAYS_S: [Real; 3] = [0.0, 2.0, 5.0];

/// The faster rates the plan tries, as fractions of the top vertical speed v·sin φ_max.
const RATE_LADDER: [Real; 5] = [0.125, 0.25, 0.5, 0.75, 1.0];

impl Surroundings {
    /// Levelling off where the key UAV `uav` is now, as a planned command: the third option
    /// beside climb and descend when neither can be flown cleanly. Its sense is that of the
    /// vertical motion it stops (descend when level). It crosses nobody; its violation is how
    /// deep the level now lies in the protected zone of the worst constraining UAV.
    pub fn hold(&self, uav: &Flight, t: Real, params: &Params) -> PlannedCommand {
        let z_k = uav.pos.z;
        let gap = params.margin * params.separation_m;
        let rate = (uav.speed * params.pitch_max_rad.sin()).max(Real::MIN_POSITIVE);
        let violation = if timed(params) {
            let level = Profile {
                z0: z_k,
                target: z_k,
                rate,
                delay: 0.0,
            };
            self.profile_cut(uav, &level, gap, params).depth
        } else {
            path_violation(z_k, z_k, rate, &self.constraints, gap)
        };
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

impl Surroundings {
    /// The smallest 3-D distance (m) the key UAV `uav` is predicted to come to any constraining
    /// UAV within `horizon` seconds when it flies `cmd`: k climbs or descends at the command's
    /// rate to its target and levels off there (horizontal speed v·cos φ while it does, v
    /// after), every other UAV flies its own intent (its vertical speed, stopped at the level
    /// it is committed to). Infinite when nobody comes horizontally close.
    ///
    /// This is the check of a command against every UAV whose path it meets, network
    /// neighbour or not: a command that clears its intruder but climbs into a third UAV shows
    /// here as a small distance.
    ///
    /// # Complexity
    /// O(m·w/δ) for m constraints, windows of w seconds and samples δ = 0.5 s apart.
    pub fn predicted_miss(&self, uav: &Flight, cmd: &VerticalCommand, horizon: Real) -> Real {
        let dz = cmd.target_z - uav.pos.z;
        let rate = cmd.rate_mps.clamp(1e-9, uav.speed);
        let t_level = dz.abs() / rate;
        let vh_moving = (uav.speed * uav.speed - rate * rate).max(0.0).sqrt();
        let (sh, ch) = uav.heading.sin_cos();
        let at_k = |t: Real| {
            let moving = t.min(t_level);
            let d = vh_moving * moving + uav.speed * (t - moving);
            Vec3::new(
                uav.pos.x + ch * d,
                uav.pos.y + sh * d,
                uav.pos.z + dz.signum() * rate * moving,
            )
        };
        let mut miss = Real::INFINITY;
        for c in &self.constraints {
            let from = (c.t_in - MISS_PAD_S).max(0.0);
            let to = (c.t_out + MISS_PAD_S).min(horizon);
            let mut t = from;
            while t <= to {
                let linear = c.pos.z + c.vel.z * t;
                let z = match c.stop {
                    Some(level)
                        if (level - c.pos.z) * c.vel.z >= 0.0
                            && (linear - c.pos.z).abs() > (level - c.pos.z).abs() =>
                    {
                        level
                    }
                    _ => linear,
                };
                let p_j = Vec3::new(c.pos.x + c.vel.x * t, c.pos.y + c.vel.y * t, z);
                miss = miss.min((p_j - at_k(t)).length());
                t += MISS_STEP_S;
            }
        }
        miss
    }
}

/// Seconds added before and after a constraint's window in [`Surroundings::predicted_miss`]:
/// the window is found at k's speed now, which a climb or descent lowers.
const MISS_PAD_S: Real = 3.0;

/// Sampling interval (s) of [`Surroundings::predicted_miss`].
const MISS_STEP_S: Real = 0.5;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    /// Key UAV 0 at 600 m flies east; UAV 1, 40 m above and beside it, is leaving to the north
    /// (out of the protected radius in about 2.5 s); UAV 2, 20 m below, comes head-on and is
    /// close from about 13 s on.
    fn beside_and_head_on(with_beside: bool) -> (Vec<Flight>, Traffic, ThreatNetwork, Params) {
        let p = Params::default();
        let mut flights = vec![
            Flight::new(
                Vec3::new(0.0, 0.0, 600.0),
                Vec3::new(3000.0, 0.0, 600.0),
                10.0,
                &p,
            ),
            Flight::new(
                Vec3::new(300.0, 0.0, 580.0),
                Vec3::new(-3000.0, 0.0, 580.0),
                10.0,
                &p,
            ),
        ];
        if with_beside {
            flights.push(Flight::new(
                Vec3::new(10.0, 5.0, 640.0),
                Vec3::new(10.0, 3000.0, 640.0),
                10.0,
                &p,
            ));
        }
        let traffic = Traffic::from_flights(&flights);
        let network = ThreatNetwork::build(&traffic, &p);
        (flights, traffic, network, p)
    }

    /// The wall rule closes the climb (the UAV above is beside k now); the plan in time sees
    /// that it leaves before k would reach its level and climbs a little later instead: it
    /// holds now, with the climb as its sense, and is clean.
    #[test]
    fn a_uav_leaving_k_delays_the_climb_instead_of_closing_it() {
        let (flights, traffic, network, p) = beside_and_head_on(true);
        let around = Surroundings::of(&traffic, &network, &flights, 0, &p);
        assert_eq!(around.constraints.len(), 2, "{:?}", around.constraints);
        assert_eq!(
            target_altitude(600.0, Sense::Climb, &around.constraints, &p),
            None
        );
        let climb = around.plan(&flights[0], Sense::Climb, 0.0, &p).unwrap();
        assert!(climb.reachable, "{climb:?}");
        assert_eq!(climb.command.sense, Sense::Climb);
        assert_eq!(climb.command.target_z, 600.0, "holds until the way is open");
        // Without the UAV beside it, the climb starts now, to the level that clears the
        // head-on intruder by m·S.
        let (flights, traffic, network, p) = beside_and_head_on(false);
        let around = Surroundings::of(&traffic, &network, &flights, 0, &p);
        let climb = around.plan(&flights[0], Sense::Climb, 0.0, &p).unwrap();
        assert!(climb.reachable, "{climb:?}");
        let gap = p.margin * p.separation_m;
        assert!(
            (climb.command.target_z - (580.0 + gap)).abs() < 1e-9,
            "{climb:?}"
        );
    }

    /// A level passed only while the other UAV is far away does not count: against a UAV
    /// that is close only from 13 s on, a clean descent is one that is below its level by
    /// m·S by then.
    #[test]
    fn the_plan_in_time_clears_the_intruder_by_the_time_it_is_close() {
        let (flights, traffic, network, p) = beside_and_head_on(false);
        let around = Surroundings::of(&traffic, &network, &flights, 0, &p);
        let down = around.plan(&flights[0], Sense::Descend, 0.0, &p).unwrap();
        assert!(down.reachable, "{down:?}");
        let c = &around.constraints[0];
        let profile = Profile {
            z0: 600.0,
            target: down.command.target_z,
            rate: down.command.rate_mps,
            delay: 0.0,
        };
        let gap = p.margin * p.separation_m;
        assert!(
            c.z(c.t_in) - profile.z(c.t_in) >= gap - 1e-9,
            "{down:?} {c:?}"
        );
        assert_eq!(
            around.profile_cut(&flights[0], &profile, gap, &p).depth,
            0.0
        );
    }

    /// The search's bound cuts a profile off only when it is deeper than the bound, and then
    /// it could not have been chosen; below the bound the cut is the one scored without it.
    #[test]
    fn a_profile_is_cut_off_only_when_deeper_than_the_best_so_far() {
        let (flights, traffic, network, p) = beside_and_head_on(true);
        let around = Surroundings::of(&traffic, &network, &flights, 0, &p);
        let uav = &flights[0];
        let gap = p.margin * p.separation_m;
        let level = around.windows(uav, uav.speed, &p);
        let mut cut_off = 0;
        for target in [540.0, 570.0, 600.0, 615.0, 635.0, 660.0, 690.0] {
            for rate in [0.5, 1.5, 3.0] {
                for delay in [0.0, 2.0, 5.0] {
                    let profile = Profile {
                        z0: 600.0,
                        target,
                        rate,
                        delay,
                    };
                    let vh = (uav.speed * uav.speed - rate * rate).max(0.0).sqrt();
                    let during = around.windows(uav, vh, &p);
                    let during = ((target - 600.0_f64).abs() > LEVEL_TIE_M).then_some(&during[..]);
                    let whole = around
                        .profile_cut_in(&profile, gap, &level, during, None)
                        .expect("no bound");
                    for bound in [0.0, whole.depth - 1.0, whole.depth, whole.depth + 1.0] {
                        match around.profile_cut_in(&profile, gap, &level, during, Some(bound)) {
                            None => {
                                assert!(whole.depth > bound, "{profile:?} {bound}");
                                cut_off += 1;
                            }
                            Some(cut) => assert_eq!(cut, whole, "{profile:?} {bound}"),
                        }
                    }
                }
            }
        }
        assert!(cut_off > 0, "some profiles cut deeper than a bound");
    }

    /// The time inside ±gap of a linear vertical distance: all of it, none, and the part
    /// between the crossings of the band's edges.
    #[test]
    fn time_within_the_band_of_a_linear_distance() {
        assert_eq!(time_within(5.0, 5.0, 4.0, 10.0), 4.0);
        assert_eq!(time_within(20.0, 30.0, 4.0, 10.0), 0.0);
        // From -20 to 20 over 4 s: inside from -10 to 10, half the span.
        assert!((time_within(-20.0, 20.0, 4.0, 10.0) - 2.0).abs() < 1e-12);
        // From 0 to 40 over 8 s: inside until 10, a quarter.
        assert!((time_within(0.0, 40.0, 8.0, 10.0) - 2.0).abs() < 1e-12);
        assert_eq!(time_within(0.0, 40.0, 0.0, 10.0), 0.0);
    }

    /// The check against every UAV whose path a command meets: climbing at the top rate toward
    /// the UAV 40 m above and beside k passes closer to it than holding does.
    #[test]
    fn the_predicted_miss_sees_a_climb_into_the_uav_beside() {
        let (flights, traffic, network, p) = beside_and_head_on(true);
        let around = Surroundings::of(&traffic, &network, &flights, 0, &p);
        let climb = VerticalCommand {
            sense: Sense::Climb,
            target_z: 700.0,
            rate_mps: 10.0 * p.pitch_max_rad.sin(),
            intruder: Some(1),
            issued_at: 0.0,
        };
        let hold = VerticalCommand {
            target_z: 600.0,
            ..climb
        };
        let horizon = 10.0;
        let (up, level) = (
            around.predicted_miss(&flights[0], &climb, horizon),
            around.predicted_miss(&flights[0], &hold, horizon),
        );
        assert!(level >= p.separation_m && up < level - 4.0, "{up} {level}");
        // Over 20 s the head-on intruder 20 m below comes within the separation of the hold.
        assert!(around.predicted_miss(&flights[0], &hold, 20.0) < p.separation_m);
    }
}
