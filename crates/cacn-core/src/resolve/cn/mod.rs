//! The paper's method (Algorithm 1, docs/spec.md §7): per collision space, one key UAV at a
//! time, a flight-level change in the sense the objective prefers, then re-prediction.
//!
//! In this folder: the loop ([`CnResolver`]), the sense objective of eq. 15-18 ([`sense`]),
//! the manoeuvre of eq. 19 ([`maneuver`]) and the residual threat factor of eq. 20-21
//! ([`rtf`]). The key-node methods of eq. 12-14 are in [`select`].

pub mod cover;
pub mod maneuver;
pub mod rtf;
pub mod select;
pub mod sense;
pub mod verify;

pub use rtf::residual_threat;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use self::maneuver::Surroundings;
use self::select::{KeyNodeCache, KeyNodeMethod, select_key_node_cached};
use self::sense::{SpaceView, select_sense_with};
use super::common::urgency;
use super::{Decide, Resolver};
use crate::detect::AlertThresholds;
use crate::math::Real;
use crate::params::{CollisionSpaceRule, EligibleRule, LoopRule, SenseRule};
use crate::picture::Sense;
use crate::picture::{Mode, VerticalCommand};

/// How the key UAV's sense is decided once its options are scored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SenseChoice {
    /// The objective O_k of eq. 18.
    Objective,
    /// A fair coin instead of the objective: the paper's Fig. 7 baseline read as "randomly
    /// selected sense" (method `random-sense`).
    CoinFlip,
}

/// The complex-network resolver with a key-node selection method.
#[derive(Debug, Clone)]
pub struct CnResolver {
    method: KeyNodeMethod,
    sense: SenseChoice,
    rng: ChaCha8Rng,
    /// The covering loop's paths, kept for the returns and the next step (they change no
    /// decision: [`verify::PathMemory`]).
    paths: verify::SharedPaths,
}

impl CnResolver {
    /// A resolver selecting key nodes by `method`; `seed` drives `random`.
    pub fn new(method: KeyNodeMethod, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        // A stream of its own, so other random draws of a run never shift this one.
        rng.set_stream(0x6b65_795f_6e6f_6465);
        Self {
            method,
            sense: SenseChoice::Objective,
            rng,
            paths: verify::SharedPaths::new(),
        }
    }

    /// The resolver choosing key nodes by `method` and senses by `sense`.
    pub fn with_sense(method: KeyNodeMethod, sense: SenseChoice, seed: u64) -> Self {
        Self {
            sense,
            ..Self::new(method, seed)
        }
    }
}

impl Resolver for CnResolver {
    fn name(&self) -> &str {
        match self.sense {
            SenseChoice::Objective => self.method.as_str(),
            SenseChoice::CoinFlip => "random-sense",
        }
    }

    /// Algorithm 1's while-loop, made to terminate (spec §7): the alerting pairs are taken most
    /// urgent first (smallest modified tau, pairs already inside DMOD first, then by UAV); for
    /// each pair still in alert with a member not yet commanded in this step, its collision
    /// space is formed ([`crate::params::CnOptions::collision_space`]), one key node is chosen among its
    /// eligible UAVs, its sense chosen and its command flown in the prediction, so every later
    /// choice of the step sees it. Each pass commands one more UAV, so the loop ends within n
    /// passes. Under [`LoopRule::OnePerSpace`] a collision space gets one key node per step:
    /// pairs with a member in a space already served wait for the next step.
    ///
    /// Eligible are the UAVs not yet commanded in this step, except those already avoiding
    /// whose command works (they have no alert): re-commanding them would only make the
    /// resolution flap.
    fn resolve(&mut self, ctx: &mut Decide<'_>) {
        let opts = ctx.params.cn;
        if matches!(opts.eligible, EligibleRule::Alert | EligibleRule::Open) {
            self.cover(ctx);
            return;
        }
        let th = AlertThresholds::from_params(ctx.params);
        // One cache per collision space met in this step (spaces change with every command,
        // and a later pass may come back to an earlier one).
        // By collision space: a map, not a scan (the spaces of a dense step are many).
        let mut caches: std::collections::BTreeMap<Vec<usize>, KeyNodeCache> =
            std::collections::BTreeMap::new();
        let mut served = vec![false; ctx.flights.len()];
        let open = |ctx: &Decide<'_>, served: &[bool], (a, b): (usize, usize)| {
            (!ctx.commanded[a] || !ctx.commanded[b])
                && !(opts.loop_rule == LoopRule::OnePerSpace && (served[a] || served[b]))
        };
        loop {
            // The pairs open at the start of this round, most urgent first; commands of the
            // round may close some and open others (the next round takes those).
            let mut round: Vec<((usize, usize), Real)> = ctx
                .network
                .alerts
                .iter()
                .copied()
                .filter(|&p| open(ctx, &served, p))
                .map(|(a, b)| ((a, b), urgency(&ctx.traffic.geometry(a, b, &th))))
                .collect();
            if round.is_empty() {
                break;
            }
            round.sort_by(|x, y| x.1.total_cmp(&y.1).then(x.0.cmp(&y.0)));
            let mut progressed = false;
            for ((a, b), _) in round {
                if !ctx.network.alerts.contains(&(a, b)) || !open(ctx, &served, (a, b)) {
                    continue;
                }
                let space = collision_space(ctx, a, b);
                let graph = ctx.network.graph.induced(&space);
                let eligible: Vec<bool> = space
                    .iter()
                    .map(|&u| {
                        !ctx.commanded[u]
                            && ctx.is_cooperative(u)
                            && (ctx.flights[u].mode != Mode::Avoid || ctx.network.in_alert(u))
                    })
                    .collect();
                // Only unweighted contraction has anything worth keeping between passes.
                let mut scratch = KeyNodeCache::default();
                let cache = if self.method == KeyNodeMethod::Contraction {
                    caches.entry(space.clone()).or_default()
                } else {
                    &mut scratch
                };
                // The open alert has an uncommanded member, which is eligible: never None.
                let Some(local) =
                    select_key_node_cached(self.method, &graph, &eligible, &mut self.rng, cache)
                else {
                    continue;
                };
                let k = space[local];
                let around = Surroundings::of(ctx.traffic, ctx.network, ctx.flights, k, ctx.params);
                let kept = match opts.sense_rule {
                    SenseRule::Safety => keep_sense_command(ctx, &around),
                    SenseRule::Objective => None,
                };
                let command = kept.unwrap_or_else(|| {
                    let coin = match self.sense {
                        SenseChoice::Objective => None,
                        SenseChoice::CoinFlip => Some(if self.rng.random_bool(0.5) {
                            Sense::Climb
                        } else {
                            Sense::Descend
                        }),
                    };
                    select_sense_with(
                        &around,
                        ctx.traffic,
                        ctx.network,
                        ctx.flights,
                        &SpaceView {
                            members: &space,
                            graph: Some(&graph),
                        },
                        ctx.t,
                        ctx.params,
                        coin,
                    )
                    .command
                });
                let command = match opts.sense_rule {
                    SenseRule::Safety => safest(ctx, &around, command),
                    SenseRule::Objective => command,
                };
                ctx.record_key_node(k, self.method.as_str(), &space);
                ctx.command(k, command);
                ctx.record_residual_threat(k);
                if opts.loop_rule == LoopRule::OnePerSpace {
                    for &u in &space {
                        served[u] = true;
                    }
                }
                progressed = true;
            }
            if !progressed {
                break;
            }
        }
    }
}

/// The collision space of the alerting pair (a, b) under
/// [`crate::params::CnOptions::collision_space`] (eq. 12, spec §3): the pair and its network
/// neighbours, or the connected component that holds it.
fn collision_space(ctx: &Decide<'_>, a: usize, b: usize) -> Vec<usize> {
    let opts = ctx.params.cn;
    match opts.collision_space {
        CollisionSpaceRule::Local => ctx.network.local_collision_space(a, b, opts.space_max),
        CollisionSpaceRule::Component => ctx
            .network
            .collision_space_of(a)
            .unwrap_or_else(|| vec![a, b]),
    }
}

/// A UAV chosen again while avoiding keeps its sense, with a target recomputed for the traffic
/// now, unless that sense can no longer be flown cleanly and the opposite one can, or cuts
/// clearly (1 m) less deep into a protected zone: as in TCAS, a sense is reversed only when the
/// reversal resolves what the current sense cannot. Without
/// this, a key UAV chosen at consecutive steps flaps between climb and descend.
fn keep_sense_command(ctx: &Decide<'_>, around: &Surroundings) -> Option<VerticalCommand> {
    let uav = &ctx.flights[around.k];
    let previous = uav.command.filter(|_| uav.mode == Mode::Avoid)?;
    let plan = |sense| around.plan(uav, sense, ctx.t, ctx.params);
    // Only some branches need the hold; it scans every constraint, so it is made on demand.
    let hold = || around.hold(uav, ctx.t, ctx.params);
    // The reversals of this encounter: against another intruder a reversal is a new one.
    let spent =
        previous.intruder == around.intruder.map(|(j, _)| j) && uav.reversals >= MAX_REVERSALS;
    let Some(kept) = plan(previous.sense) else {
        // The kept sense is closed (floor, ceiling, an adjacent UAV's level): choose afresh,
        // or hold the level if reversing is spent.
        return spent.then(|| hold().command);
    };
    if kept.reachable && !kept.crossing {
        return Some(kept.command);
    }
    // At most one reversal per encounter: a sense reversed once is flown to the end, or held
    // where holding is safer.
    let reversal = plan(previous.sense.opposite()).filter(|r| !spent && !r.crossing);
    match reversal {
        Some(r) if kept.crossing || r.reachable || r.violation_m < kept.violation_m - 1.0 => None,
        _ if kept.crossing => {
            let hold = hold();
            Some(if hold.violation_m <= kept.violation_m {
                hold.command
            } else {
                kept.command
            })
        }
        _ => Some(kept.command),
    }
}

/// The command `chosen` for the key UAV of `around`, checked against every UAV whose path it
/// meets ([`Surroundings::predicted_miss`]): when it is predicted to pass closer than the
/// separation, the other sense and levelling off are tried, and the one predicted to pass
/// farthest (by at least 1 m) is flown instead. A sense that would swap levels with a
/// manoeuvring alert partner, or a second reversal of the encounter, is never tried.
fn safest(ctx: &Decide<'_>, around: &Surroundings, chosen: VerticalCommand) -> VerticalCommand {
    let uav = &ctx.flights[around.k];
    let horizon = ctx.params.t_net().min(CHECK_HORIZON_S);
    let miss = |c: &VerticalCommand| around.predicted_miss(uav, c, horizon);
    let mut best = (miss(&chosen), chosen);
    if best.0 >= ctx.params.separation_m {
        return chosen;
    }
    let previous = uav.command.filter(|_| uav.mode == Mode::Avoid);
    let spent = |c: &VerticalCommand| {
        previous.is_some_and(|p| {
            p.sense != c.sense
                && (c.target_z - uav.pos.z).abs() >= 1.0
                && p.intruder == c.intruder
                && uav.reversals >= MAX_REVERSALS
        })
    };
    let options = [Sense::Climb, Sense::Descend]
        .into_iter()
        .filter_map(|s| around.plan(uav, s, ctx.t, ctx.params))
        .filter(|p| !p.crossing)
        .chain(std::iter::once(around.hold(uav, ctx.t, ctx.params)))
        .map(|p| p.command);
    for c in options {
        if (c.sense == chosen.sense && (c.target_z - chosen.target_z).abs() < 1.0) || spent(&c) {
            continue;
        }
        let m = miss(&c);
        if m > best.0 + 1.0 {
            best = (m, c);
        }
    }
    best.1
}

/// How far ahead (s) [`safest`] checks a command: later predictions are overtaken by the
/// commands of the coming steps. Measured on the acceptance batch (seed 11), runs losing
/// separation were 16 of 400 checking 50 s ahead, 15 at 30 s, 10 at 25 s and at 20 s; with
/// the profiles ordered by time inside the zones, over that batch and three more of 900 runs
/// (seeds 3, 5, 7; 24-48 UAVs, three CN methods), 88 of 3,100 at 15 s, 81 at 20 s, 86 at 25 s.
const CHECK_HORIZON_S: Real = 20.0;

/// Sense reversals allowed per UAV per encounter (TCAS allows one).
const MAX_REVERSALS: u32 = 1;
