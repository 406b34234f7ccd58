//! The covering loop of the CN resolver
//! ([`EligibleRule::Alert`], docs/spec.md §7 revised):
//! Algorithm 1's "while TA is issued" made to terminate and to serve every alert by one of its
//! own members.
//!
//! An alert between a and b depends on a and b only, so a key node outside every alert cannot
//! clear one: it only adds a manoeuvre. Per step, while an alert is open (its two tracks, each
//! flying its intent, are predicted to pass closer than m·S within the verification horizon):
//! 1. take the most urgent open alert and its collision space (eq. 12);
//! 2. the candidates are that alert's own members that take commands and have not been
//!    commanded in this step (`--eligible open`, the ablation: the members of every open alert
//!    of the space, which let a most urgent pair wait while its neighbours were commanded);
//! 3. each candidate's manoeuvre is planned and verified by flying it ahead
//!    ([`super::verify`]) against all traffic with the vehicle's own response: the cheapest
//!    command that keeps m·S from everyone, else the one that passes farthest;
//! 4. the network decides who moves: the candidate whose verified manoeuvre clears the most
//!    open alerts and adds the least threat to the predicted network (the M of eq. 16), key-node
//!    importance (contraction, eq. 14, or degree, eq. 10) ranking the candidates and breaking
//!    ties; `random` draws the candidate instead (the fair baseline: a random alert member with
//!    the same verified manoeuvre);
//! 5. the command is flown in the prediction and the loop repeats. When the chosen manoeuvre
//!    cannot keep m·S, the alert's other member, if it may still move, is given the
//!    complementary sense (TCAS's coordination) and verified in turn.

use std::collections::BTreeSet;

use rand::RngExt;

use super::maneuver::Surroundings;
use super::select::{KeyNodeCache, KeyNodeMethod, rank_key_nodes};
use super::verify::{
    Bounds, CommandKey, KeptMiss, Path, Rollouts, closest_sample, command_key, fly_command,
    min_distance, protected_distance_below,
};
use super::{CnResolver, SenseChoice};
use crate::detect::AlertThresholds;
use crate::math::{Real, horizontal};
use crate::params::{EligibleRule, ManoeuvreRule, ProtectedVolume};
use crate::picture::{Command, Mode, Sense, VerticalCommand};
use crate::resolve::Decide;
use crate::resolve::common::urgency;

/// A manoeuvre of one track, verified.
#[derive(Debug, Clone, PartialEq)]
pub struct Verified {
    /// The level change.
    pub vertical: VerticalCommand,
    /// A track flown beside it while avoiding (`--manoeuvre 3d`), if any.
    pub track_rad: Option<Real>,
    /// The smallest distance (m) to any track within the horizon when it is flown, in the
    /// protected volume's metric ([`Params::protected_volume`](crate::params::Params::protected_volume)).
    pub min_distance_m: Real,
    /// The smallest 3-D distance (m) to any track within the horizon: `min_distance_m` for
    /// the sphere. Between two commands that clear no cylinder equally, the one that passes
    /// farther in 3-D: the cylinder's metric ignores a vertical offset smaller than the
    /// horizontal miss, so holding level ties with a climb that gains a partial offset.
    pub min_distance_3d_m: Real,
    /// The track that passes at that distance (the binding one), if any comes near.
    pub closest: Option<usize>,
    /// What it costs: metres of level change, there and back, and penalties for a faster
    /// rate, a reversal and a turn.
    pub cost: Real,
    /// Its path.
    pub path: Path,
}

/// Between two commands that clear nobody and pass equally close in the protected volume's
/// metric: whether `v` passes clearly farther in 3-D than `b`, or as far and costs less. For
/// the sphere the 3-D distances are the tied ones, so this is the cost alone.
fn farther_3d_or_cheaper(v: &Verified, b: &Verified) -> bool {
    v.min_distance_3d_m > b.min_distance_3d_m + DISTANCE_TIE_M
        || (v.min_distance_3d_m > b.min_distance_3d_m - DISTANCE_TIE_M && v.cost < b.cost)
}

impl Verified {
    /// Whether it keeps the planning separation m·S from everyone.
    pub fn clears(&self, sp: Real) -> bool {
        self.min_distance_m >= sp
    }

    /// The commands to send, in order (track first: the level change re-plans with it).
    pub fn commands(&self) -> Vec<Command> {
        let mut out = Vec::with_capacity(2);
        if let Some(t) = self.track_rad {
            out.push(Command::Track { track_rad: t });
        }
        out.push(Command::Vertical(self.vertical));
        out
    }
}

/// Fractions of the vehicle's top vertical speed that candidate commands try.
const RATES: [Real; 3] = [0.4, 0.7, 1.0];

/// Level changes (in planning separations m·S) that candidate commands try in each sense.
const STEPS_SP: [Real; 5] = [1.0, 1.5, 2.0, 3.0, 4.0];

/// Turns (rad) off the current track that `--manoeuvre 3d` tries when no level change verifies.
const TURNS_RAD: [Real; 4] = [0.35, -0.35, 0.7, -0.7];

/// Penalty (m of level change) of a sense reversal: TCAS reverses only when it must.
const REVERSAL_COST_SP: Real = 2.0;

/// Penalty (m of level change per radian) of a turn.
const TURN_COST_M_PER_RAD: Real = 150.0;

/// Two distances closer than this (m) count as equal when neither clears.
const DISTANCE_TIE_M: Real = 0.5;

/// Tolerance of the threat comparison (1/s).
const THREAT_TIE: Real = 1e-6;

/// Neighbours' paths to fly from which a pass flies them on the pool: one path is some fifty
/// steps of guidance, a few microseconds, so a handful does not pay for waking a thread.
const NEAR_ON_POOL: usize = 24;

/// The best manoeuvre of track `k` now (step 3 of the module doc): among the candidate
/// commands (hold, the plans in time of both senses, a ladder of levels and rates, and the
/// command in force), the cheapest that keeps `sp` (m·S, or m times the protected volume's
/// horizontal radius in its metric) from every track within the horizon; if none
/// does, the one that passes farthest. `only` restricts the senses tried (a coordinated
/// partner, a coin flip); holding is always tried.
///
/// # Complexity
/// O(c·m·h) for c candidate commands, m tracks that can come within `sp` and h steps.
pub fn best_manoeuvre(
    ctx: &Decide<'_>,
    rollouts: &mut Rollouts,
    k: usize,
    only: Option<Sense>,
    sp: Real,
) -> Verified {
    let near = fly_near(ctx, rollouts, k, sp);
    let (v, kept) = weigh(ctx, rollouts, k, &near, only, sp);
    for (key, fresh) in kept {
        rollouts.keep_miss(k, key, fresh);
    }
    v
}

/// The tracks that can come within `sp` of track `k` within the horizon, in index order, their
/// paths flown ([`best_manoeuvre`]'s first half).
fn fly_near(ctx: &Decide<'_>, rollouts: &mut Rollouts, k: usize, sp: Real) -> Vec<usize> {
    let near = near_of(ctx, rollouts.steps(), k, sp);
    fly_paths(ctx, rollouts, &near);
    near
}

/// The paths of `tracks` (ascending, no repeats), flown on the pool when there are enough to
/// share ([`Rollouts::prefetch_from`]).
fn fly_paths(ctx: &Decide<'_>, rollouts: &mut Rollouts, tracks: &[usize]) {
    rollouts.prefetch_from(
        tracks,
        ctx.flights,
        ctx.traffic,
        |u| ctx.is_cooperative(u),
        ctx.params,
        NEAR_ON_POOL,
    );
}

/// The tracks that can come within `sp` of track `k` within a horizon of `steps`, in index
/// order, each once ([`fly_near`] without flying them).
fn near_of(ctx: &Decide<'_>, steps: usize, k: usize, sp: Real) -> Vec<usize> {
    let params = ctx.params;
    let speed_k = horizontal(ctx.traffic.vel[k])
        .length()
        .max(ctx.flights[k].speed);
    let mut near = Vec::new();
    ctx.network.for_each_candidate(
        ctx.traffic,
        k,
        speed_k,
        sp,
        steps as Real * params.step_s,
        |j| near.push(j),
    );
    near.sort_unstable();
    near.dedup();
    near
}

/// [`best_manoeuvre`]'s second half, over the paths of `near` already flown: it only reads,
/// so the candidates of a pass are weighed side by side, and hands back the misses it took
/// whole for the caller to keep ([`Rollouts::keep_miss`]).
fn weigh(
    ctx: &Decide<'_>,
    rollouts: &Rollouts,
    k: usize,
    near: &[usize],
    only: Option<Sense>,
    sp: Real,
) -> (Verified, Vec<(CommandKey, KeptMiss)>) {
    let params = ctx.params;
    let steps = rollouts.steps();
    let uav = ctx.flights[k];
    // Distances in the protected volume's metric; level changes in m·S.
    let zs = params.protected_volume();
    let sv = params.margin * params.separation_m;
    // The distances taken whole, handed back for the caller to keep.
    let mut kept = Vec::new();
    // The miss of a candidate path: the least distance to any neighbour's (kept per pair
    // while neither path changes, Rollouts::miss_kept), stopped at the first track closer
    // than `sp` when there is a hint.
    let miss_unless = |kept: &mut Vec<_>, cmds: &[Command], path: &Path, hint: Option<usize>| {
        let key = command_key(cmds);
        let (miss, fresh) = rollouts.miss_kept(k, key, path, near, zs, sp, hint);
        if let Some(fresh) = fresh {
            kept.push((key, fresh));
        }
        miss
    };
    let miss = |kept: &mut Vec<_>, cmds: &[Command], path: &Path| {
        miss_unless(kept, cmds, path, None).expect("without a hint every distance is taken")
    };
    // The 3-D miss, where the volume is a cylinder (for the sphere it is the miss itself).
    let miss_3d = |path: &Path, miss: Real| match zs {
        ProtectedVolume::Sphere => miss,
        ProtectedVolume::Cylinder { .. } => near
            .iter()
            .filter_map(|&j| rollouts.get(j))
            .map(|p| min_distance(path, p))
            .fold(Real::INFINITY, Real::min),
    };
    let allowed = |s: Sense| only.is_none_or(|o| o == s);
    let z0 = uav.pos.z;
    let zr = uav.route_altitude_at(uav.pos);
    let top = params.vz_limit(uav.speed).max(1e-3);
    let in_force = uav
        .command
        .filter(|_| uav.mode == Mode::Avoid)
        .map(|c| c.sense);
    let intruder = super::super::common::most_urgent_intruder(ctx.traffic, ctx.network, k, params)
        .map(|(j, _)| j);
    let band = params.min_altitude_m..=params.max_altitude_m;
    let make = |sense: Sense, target: Real, rate: Real| VerticalCommand {
        sense,
        target_z: target,
        rate_mps: rate,
        intruder,
        issued_at: ctx.t,
    };
    let hold_sense = in_force.unwrap_or(if ctx.traffic.vel[k].z > 0.0 {
        Sense::Climb
    } else {
        Sense::Descend
    });
    let mut options: Vec<VerticalCommand> = vec![make(hold_sense, z0, top)];
    if let (Mode::Avoid, Some(c)) = (uav.mode, uav.command)
        && allowed(c.sense)
    {
        options.push(c);
    }
    let around = Surroundings::of(ctx.traffic, ctx.network, ctx.flights, k, params);
    for sense in [Sense::Climb, Sense::Descend] {
        if !allowed(sense) {
            continue;
        }
        if let Some(p) = around.plan(&uav, sense, ctx.t, params) {
            options.push(p.command);
        }
        for f in STEPS_SP {
            let target = z0 + sense.sign() * f * sv;
            if !band.contains(&target) {
                continue;
            }
            for r in RATES {
                options.push(make(sense, target, r * top));
            }
        }
    }
    let cost = |c: &VerticalCommand, turn: Real| {
        let mut x = (c.target_z - z0).abs() + (c.target_z - zr).abs() + 5.0 * c.rate_mps / top;
        if in_force.is_some_and(|s| s != c.sense) && (c.target_z - z0).abs() >= 1.0 {
            x += REVERSAL_COST_SP * sv;
        }
        if uav.command == Some(*c) && uav.mode == Mode::Avoid {
            // Keeping the command in force sends nothing new.
            x = 0.0;
        }
        x + TURN_COST_M_PER_RAD * turn.abs()
    };
    let mut best: Option<Verified> = None;
    let consider = |best: &mut Option<Verified>, v: Verified| {
        let better = match best {
            None => true,
            Some(b) => match (v.clears(sp), b.clears(sp)) {
                (true, false) => true,
                (false, true) => false,
                (true, true) => v.cost < b.cost,
                (false, false) => {
                    v.min_distance_m > b.min_distance_m + DISTANCE_TIE_M
                        || (v.min_distance_m > b.min_distance_m - DISTANCE_TIE_M
                            && farther_3d_or_cheaper(&v, b))
                }
            },
        };
        if better {
            *best = Some(v);
        }
    };
    // Flown cheapest first: the first that clears is the answer (among those that clear the
    // cheapest wins, the first listed of equal cost), and none after it can be better, so the
    // rest are not flown. An option that does not clear is dropped at the first track found
    // closer than `sp` (the last one found first); only when none clears are the misses of all
    // taken whole and the farthest chosen in the listed order, as the tie tolerance makes that
    // choice depend on the order.
    let mut order: Vec<usize> = (0..options.len()).collect();
    order.sort_by(|&i, &j| cost(&options[i], 0.0).total_cmp(&cost(&options[j], 0.0)));
    let mut flown: Vec<Option<Path>> = vec![None; options.len()];
    let mut binding = None;
    for i in order {
        let c = options[i];
        let cmds = [Command::Vertical(c)];
        let path = fly_command(&uav, &cmds, params, steps);
        // Any hint makes the search stop at the first track closer than `sp`.
        let hint = binding.or(near.first().copied());
        match miss_unless(&mut kept, &cmds, &path, hint) {
            Ok((min_distance_m, closest)) => {
                let d3 = miss_3d(&path, min_distance_m);
                best = Some(Verified {
                    vertical: c,
                    track_rad: None,
                    min_distance_m,
                    min_distance_3d_m: d3,
                    closest,
                    cost: cost(&c, 0.0),
                    path,
                });
                break;
            }
            Err(j) => {
                binding = Some(j);
                flown[i] = Some(path);
            }
        }
    }
    if best.is_none() {
        for (i, path) in flown.into_iter().enumerate() {
            let Some(path) = path else {
                continue;
            };
            let c = options[i];
            let cmds = [Command::Vertical(c)];
            let (min_distance_m, closest) = miss(&mut kept, &cmds, &path);
            let v = Verified {
                vertical: c,
                track_rad: None,
                min_distance_m,
                min_distance_3d_m: miss_3d(&path, min_distance_m),
                closest,
                cost: cost(&c, 0.0),
                path,
            };
            consider(&mut best, v);
        }
    }
    let mut best = best.expect("holding is always an option");
    if params.cn.manoeuvre == ManoeuvreRule::ThreeD && !best.clears(sp) {
        let vertical = best.vertical;
        let mut slot = Some(best);
        for turn in TURNS_RAD {
            let track = uav.heading + turn;
            let cmds = [
                Command::Track { track_rad: track },
                Command::Vertical(vertical),
            ];
            let path = fly_command(&uav, &cmds, params, steps);
            let (min_distance_m, closest) = miss(&mut kept, &cmds, &path);
            let v = Verified {
                vertical,
                track_rad: Some(track),
                min_distance_m,
                min_distance_3d_m: miss_3d(&path, min_distance_m),
                closest,
                cost: cost(&vertical, turn),
                path,
            };
            consider(&mut slot, v);
        }
        best = slot.expect("kept");
    }
    (best, kept)
}

/// Whether the alert (a, b) is open: the two tracks, each flying its intent, pass closer than
/// `sp` within the horizon.
fn is_open(ctx: &Decide<'_>, rollouts: &mut Rollouts, (a, b): (usize, usize), sp: Real) -> bool {
    let p = ctx.params;
    rollouts.path(a, ctx.flights, ctx.traffic, ctx.is_cooperative(a), p);
    rollouts.path(b, ctx.flights, ctx.traffic, ctx.is_cooperative(b), p);
    rollouts
        .closer_than(a, b, p.protected_volume(), sp)
        .unwrap_or(true)
}

/// The threat (eq. 16's M, 1/s) that track `k`'s edges carry now, and would carry if it flew
/// `v`'s first step: the difference is the threat the manoeuvre adds to the predicted network.
fn threat_change(ctx: &Decide<'_>, k: usize, v: &Verified) -> Real {
    let now: Real = ctx.network.graph.neighbors(k).iter().map(|&(_, w)| w).sum();
    let mut trial = ctx.flights[k];
    for c in v.commands() {
        trial.apply(&c, ctx.params);
    }
    let vel = trial.velocity();
    let level = trial.time_to_level();
    let after: Real = ctx
        .network
        .predicted_edges(ctx.traffic, k, vel, level, ctx.params)
        .iter()
        .map(|&(_, w)| w)
        .sum();
    after - now
}

/// Whether track `u` may still be commanded in this step.
fn movable(ctx: &Decide<'_>, u: usize) -> bool {
    !ctx.commanded[u] && ctx.is_cooperative(u)
}

/// An open alert's place in the order of the covering loop: most urgent first (eq. 13's
/// modified tau, else the time of closest approach), then by pair.
#[derive(Debug, Clone, Copy)]
struct ByUrgency(Real, (usize, usize));

impl PartialEq for ByUrgency {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == std::cmp::Ordering::Equal
    }
}

impl Eq for ByUrgency {}

impl PartialOrd for ByUrgency {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for ByUrgency {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0).then(self.1.cmp(&other.1))
    }
}

/// The open alerts of one covering loop: those whose two tracks, flying their intent, pass
/// closer than m·S and of which one may still move, not given up; in the loop's order, with
/// the open partners of each track.
#[derive(Debug)]
struct OpenAlerts {
    order: BTreeSet<ByUrgency>,
    urgency: rustc_hash::FxHashMap<(usize, usize), Real>,
    partners: Vec<Vec<usize>>,
    /// Whether each alert is open, with the generations of the two paths it was found on.
    verdicts: rustc_hash::FxHashMap<(usize, usize), (u32, u32, bool)>,
}

impl OpenAlerts {
    fn new(n: usize) -> Self {
        Self {
            order: BTreeSet::new(),
            urgency: rustc_hash::FxHashMap::default(),
            partners: vec![Vec::new(); n],
            verdicts: rustc_hash::FxHashMap::default(),
        }
    }

    /// The most urgent open alert.
    fn most_urgent(&self) -> Option<(usize, usize)> {
        self.order.first().map(|x| x.1)
    }

    /// Whether track `u` is in an open alert.
    fn has_member(&self, u: usize) -> bool {
        !self.partners[u].is_empty()
    }

    /// The open partners of track `k`.
    fn partners(&self, k: usize) -> &[usize] {
        &self.partners[k]
    }

    /// Takes `pair` out (given up, or about to be looked at again).
    fn remove(&mut self, pair: (usize, usize)) {
        if let Some(u) = self.urgency.remove(&pair) {
            self.order.remove(&ByUrgency(u, pair));
            let (a, b) = pair;
            self.partners[a].retain(|&x| x != b);
            self.partners[b].retain(|&x| x != a);
        }
    }

    /// Looks at alert `pair` again: open or not, as the full scan of the alerts would find it.
    fn refresh(
        &mut self,
        ctx: &Decide<'_>,
        rollouts: &mut Rollouts,
        given_up: &BTreeSet<(usize, usize)>,
        pair: (usize, usize),
        sp: Real,
        th: &AlertThresholds,
    ) {
        self.remove(pair);
        let (a, b) = pair;
        if given_up.contains(&pair) || (!movable(ctx, a) && !movable(ctx, b)) {
            return;
        }
        let generations = (rollouts.generation(a), rollouts.generation(b));
        let open_now = match self.verdicts.get(&pair) {
            Some(&(ga, gb, v)) if (ga, gb) == generations => v,
            _ => {
                let v = is_open(ctx, rollouts, pair, sp);
                self.verdicts
                    .insert(pair, (generations.0, generations.1, v));
                v
            }
        };
        if open_now {
            self.open(pair, urgency(&ctx.traffic.geometry(a, b, th)));
        }
    }

    /// Puts `pair`, found open with urgency `u`, in the loop's order.
    fn open(&mut self, pair: (usize, usize), u: Real) {
        let (a, b) = pair;
        self.order.insert(ByUrgency(u, pair));
        self.urgency.insert(pair, u);
        self.partners[a].push(b);
        self.partners[b].push(a);
    }

    /// The first look at every alert of the step, as [`OpenAlerts::refresh`] of each would
    /// give: the paths of their tracks flown, and their verdicts and urgencies taken, on the
    /// pool where there is one (each is the work of its own track or pair).
    fn fill(
        &mut self,
        ctx: &Decide<'_>,
        rollouts: &mut Rollouts,
        alerts: &[(usize, usize)],
        sp: Real,
        th: &AlertThresholds,
    ) {
        let pairs: Vec<(usize, usize)> = alerts
            .iter()
            .copied()
            .filter(|&(a, b)| movable(ctx, a) || movable(ctx, b))
            .collect();
        let mut members: Vec<usize> = pairs.iter().flat_map(|&(a, b)| [a, b]).collect();
        members.sort_unstable();
        members.dedup();
        rollouts.prefetch(
            &members,
            ctx.flights,
            ctx.traffic,
            |u| ctx.is_cooperative(u),
            ctx.params,
        );
        let volume = ctx.params.protected_volume();
        let traffic: &crate::picture::Traffic = ctx.traffic;
        let flown: &Rollouts = rollouts;
        let found = crate::par::map(pairs.len(), |i| {
            let (a, b) = pairs[i];
            let open = flown.closer_than(a, b, volume, sp).unwrap_or(true);
            open.then(|| urgency(&traffic.geometry(a, b, th)))
        });
        for (pair, u) in pairs.into_iter().zip(found) {
            let (a, b) = pair;
            let generations = (rollouts.generation(a), rollouts.generation(b));
            self.verdicts
                .insert(pair, (generations.0, generations.1, u.is_some()));
            if let Some(u) = u {
                self.open(pair, u);
            }
        }
    }

    /// Track `k` was commanded: its alerts (the network's, re-predicted) are looked at again;
    /// the others depend on other tracks only and stand.
    fn moved(
        &mut self,
        ctx: &Decide<'_>,
        rollouts: &mut Rollouts,
        given_up: &BTreeSet<(usize, usize)>,
        k: usize,
        sp: Real,
        th: &AlertThresholds,
    ) {
        for j in std::mem::take(&mut self.partners[k]) {
            self.remove((k.min(j), k.max(j)));
        }
        for j in ctx.network.alert_partners(k) {
            self.refresh(ctx, rollouts, given_up, (k.min(j), k.max(j)), sp, th);
        }
    }
}

impl CnResolver {
    /// The covering loop (module doc).
    pub(super) fn cover(&mut self, ctx: &mut Decide<'_>) {
        let params = ctx.params;
        let sp = params.margin * params.protected_radius_m();
        let steps = ((params.verify_horizon_s / params.step_s).ceil() as usize).max(1);
        let n = ctx.flights.len();
        let th = AlertThresholds::from_params(params);
        let mut rollouts = Rollouts::with_memory(
            n,
            steps,
            ctx.t,
            params,
            self.paths.take().unwrap_or_default(),
        );
        let mut given_up: BTreeSet<(usize, usize)> = BTreeSet::new();
        // By collision space: a map, not a scan (the spaces of a dense step are many).
        let mut caches: std::collections::BTreeMap<Vec<usize>, KeyNodeCache> =
            std::collections::BTreeMap::new();
        // The open alerts, kept from pass to pass: whether an alert is open depends on its
        // two tracks alone (their paths, whether they may still move, their geometry), and a
        // pass commands one or two tracks, so only the alerts of those are looked at again
        // (scanning every alert at every pass made a dense step quadratic in its alerts).
        let mut open = OpenAlerts::new(n);
        let alerts: Vec<(usize, usize)> = ctx.network.alerts.iter().copied().collect();
        open.fill(ctx, &mut rollouts, &alerts, sp, &th);
        ctx.verify_returns = true;
        // The served alert's own members are the candidates (`--eligible alert`), or every
        // open alert's of its space (`--eligible open`, the ablation).
        let own_only = params.cn.eligible == EligibleRule::Alert;
        // Each pass commands a track or gives up on an alert: at most n + alerts passes.
        for _ in 0..(2 * n + alerts.len() + 1) {
            let Some((a, b)) = open.most_urgent() else {
                break;
            };
            let space = super::collision_space(ctx, a, b);
            let eligible: Vec<bool> = space
                .iter()
                .map(|&u| {
                    open.has_member(u)
                        && (!own_only || u == a || u == b)
                        && !ctx.commanded[u]
                        && ctx.is_cooperative(u)
                })
                .collect();
            if !eligible.iter().any(|&e| e) {
                given_up.insert((a, b));
                open.remove((a, b));
                continue;
            }
            let graph = ctx.network.graph.induced(&space);
            let cache = caches.entry(space.clone()).or_default();
            let ranked: Vec<usize> =
                rank_key_nodes(self.method, &graph, &eligible, &mut self.rng, cache)
                    .into_iter()
                    .map(|l| space[l])
                    .collect();
            let coin = match self.sense {
                SenseChoice::Objective => None,
                SenseChoice::CoinFlip => Some(if self.rng.random_bool(0.5) {
                    Sense::Climb
                } else {
                    Sense::Descend
                }),
            };
            let (k, plan) = if self.method == KeyNodeMethod::Random {
                let k = ranked[0];
                (k, best_manoeuvre(ctx, &mut rollouts, k, coin, sp))
            } else {
                self.choose(ctx, &mut rollouts, &ranked, &open, coin, sp)
            };
            // Whether the partner coordinated below is in a traffic alert before the key node's
            // command re-predicts the network (or after it, below).
            let other = plan.closest.unwrap_or(if k == a { b } else { a });
            let other_in_alert = !plan.clears(sp) && ctx.network.in_alert(other);
            let in_alert = ctx.network.in_alert(k);
            self.send(ctx, &mut rollouts, k, &plan, &space, in_alert);
            open.moved(ctx, &mut rollouts, &given_up, k, sp, &th);
            // Coordination: when the key node alone cannot keep the separation, the track that
            // binds its manoeuvre (the alert's other member, or whoever passes closest) moves
            // too, away from the key node's path where they come closest (TCAS's complementary
            // senses, by geometry: a key node that holds its level has no sense to oppose).
            if !plan.clears(sp) && other != k && movable(ctx, other) {
                rollouts.path(other, ctx.flights, ctx.traffic, true, params);
                let sense = rollouts
                    .get(other)
                    .and_then(|po| closest_sample(&plan.path, po).map(|i| (po, i)))
                    .map_or(plan.vertical.sense.opposite(), |(po, i)| {
                        if po[i].z < plan.path[i].z {
                            Sense::Descend
                        } else {
                            Sense::Climb
                        }
                    });
                let second = best_manoeuvre(ctx, &mut rollouts, other, Some(sense), sp);
                let in_alert = other_in_alert || ctx.network.in_alert(other);
                self.send(ctx, &mut rollouts, other, &second, &space, in_alert);
                open.moved(ctx, &mut rollouts, &given_up, other, sp, &th);
            }
        }
        self.paths.put(rollouts.into_memory());
        ctx.paths = self.paths.lend();
    }

    /// Step 4 of the module doc: the candidate (in `ranked`, best key node first) whose verified
    /// manoeuvre clears, then clears the most open alerts, then adds the least threat; ties go
    /// to the better-ranked key node.
    fn choose(
        &mut self,
        ctx: &Decide<'_>,
        rollouts: &mut Rollouts,
        ranked: &[usize],
        open: &OpenAlerts,
        coin: Option<Sense>,
        sp: Real,
    ) -> (usize, Verified) {
        let zs = ctx.params.protected_volume();
        let mut best: Option<(usize, Verified, usize, Real)> = None;
        // The candidates' manoeuvres, weighed side by side on the pool where there is one
        // (weighing only reads; what it found is kept after, in the candidates' order).
        let nears: Vec<Vec<usize>> = ranked
            .iter()
            .map(|&k| near_of(ctx, rollouts.steps(), k, sp))
            .collect();
        // Their neighbours' paths, flown together.
        let mut all: Vec<usize> = nears.concat();
        all.sort_unstable();
        all.dedup();
        fly_paths(ctx, rollouts, &all);
        let weighed = {
            let flown: &Rollouts = rollouts;
            let one = |i: usize| weigh(ctx, flown, ranked[i], &nears[i], coin, sp);
            if crate::par::on_pool(ranked.len(), 2) {
                crate::par::map(ranked.len(), one)
            } else {
                (0..ranked.len()).map(one).collect::<Vec<_>>()
            }
        };
        for (&k, (v, kept)) in ranked.iter().zip(weighed) {
            for (key, fresh) in kept {
                rollouts.keep_miss(k, key, fresh);
            }
            let bounds = Bounds::of(&v.path);
            let cleared = open
                .partners(k)
                .iter()
                .filter(|&&j| {
                    rollouts.path(
                        j,
                        ctx.flights,
                        ctx.traffic,
                        ctx.is_cooperative(j),
                        ctx.params,
                    );
                    rollouts.get(j).is_some_and(|pj| {
                        protected_distance_below(&v.path, &bounds, pj, rollouts.bounds(j), zs, sp)
                            >= sp
                    })
                })
                .count();
            let threat = threat_change(ctx, k, &v);
            let better = match &best {
                None => true,
                Some((_, b, bc, bt)) => match (v.clears(sp), b.clears(sp)) {
                    (true, false) => true,
                    (false, true) => false,
                    (false, false) => {
                        v.min_distance_m > b.min_distance_m + DISTANCE_TIE_M
                            || (v.min_distance_m > b.min_distance_m - DISTANCE_TIE_M
                                && v.min_distance_3d_m > b.min_distance_3d_m + DISTANCE_TIE_M)
                    }
                    (true, true) => cleared > *bc || (cleared == *bc && threat < *bt - THREAT_TIE),
                },
            };
            if better {
                best = Some((k, v, cleared, threat));
            }
        }
        let (k, v, _, _) = best.expect("at least one candidate");
        (k, v)
    }

    /// Logs key node `k` of `space` (in a traffic alert or not, as `in_alert` says) and flies
    /// its manoeuvre in the prediction.
    fn send(
        &mut self,
        ctx: &mut Decide<'_>,
        rollouts: &mut Rollouts,
        k: usize,
        plan: &Verified,
        space: &[usize],
        in_alert: bool,
    ) {
        ctx.record_key_node_in(k, self.method.as_str(), space, in_alert);
        if let Some(t) = plan.track_rad {
            ctx.command_track(k, t);
        }
        ctx.command(k, plan.vertical);
        ctx.record_residual_threat(k);
        rollouts.invalidate(k);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn verified(min_distance_m: Real, min_distance_3d_m: Real, target_z: Real) -> Verified {
        Verified {
            vertical: VerticalCommand {
                sense: Sense::Climb,
                target_z,
                rate_mps: 1.0,
                intruder: None,
                issued_at: 0.0,
            },
            track_rad: None,
            min_distance_m,
            min_distance_3d_m,
            closest: None,
            cost: target_z,
            path: Vec::new(),
        }
    }

    /// Two commands that clear nobody and tie in the cylinder's metric (a horizontal miss of
    /// 25 m): the climb that gains 20 m (32 m in 3-D) wins over holding level (25 m), though
    /// it costs more; with equal 3-D misses the cheaper wins, as for the sphere, where the 3-D
    /// miss is the tied one.
    #[test]
    fn a_tie_in_the_cylinder_goes_to_the_farther_in_3d_then_the_cheaper() {
        let hold = verified(25.0, 25.0, 0.0);
        let climb = verified(25.0, Real::sqrt(25.0 * 25.0 + 20.0 * 20.0), 20.0);
        assert!(farther_3d_or_cheaper(&climb, &hold));
        assert!(!farther_3d_or_cheaper(&hold, &climb));
        let sphere_climb = verified(25.2, 25.2, 20.0);
        assert!(farther_3d_or_cheaper(&hold, &sphere_climb));
        assert!(!farther_3d_or_cheaper(&sphere_climb, &hold));
    }
}
