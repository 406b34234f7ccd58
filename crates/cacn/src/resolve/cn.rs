//! The paper's method (Algorithm 1, spec §7): per collision space, one key UAV at a time, a
//! flight-level change in the sense the objective prefers, then re-prediction.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::maneuver::Surroundings;
use super::{Resolver, StepContext};
use crate::motion::{Mode, VerticalCommand};
use crate::select::{KeyNodeCache, KeyNodeMethod, select_key_node_cached};
use crate::sense::{SpaceView, select_sense_in};

/// The complex-network resolver with a key-node selection method.
#[derive(Debug, Clone)]
pub struct CnResolver {
    method: KeyNodeMethod,
    rng: ChaCha8Rng,
}

impl CnResolver {
    /// A resolver selecting key nodes by `method`; `seed` drives `random`.
    pub fn new(method: KeyNodeMethod, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        // A stream of its own, so other random draws of a run never shift this one.
        rng.set_stream(0x6b65_795f_6e6f_6465);
        Self { method, rng }
    }
}

impl Resolver for CnResolver {
    fn name(&self) -> &str {
        self.method.as_str()
    }

    /// Algorithm 1's while-loop, made to terminate (spec §7): while an alert remains among UAVs
    /// not yet commanded in this step, take its collision space, choose one key node among the
    /// eligible UAVs, choose its sense, command it and re-predict. Each pass commands one more
    /// UAV, so the loop ends within n passes.
    ///
    /// Eligible are the UAVs not yet commanded in this step, except those already avoiding
    /// whose command works (they have no alert): re-commanding them would only make the
    /// resolution flap.
    fn resolve(&mut self, ctx: &mut StepContext<'_>) {
        // One cache per collision space met in this step (spaces change with every command,
        // and a later pass may come back to an earlier one).
        let mut caches: Vec<(Vec<usize>, KeyNodeCache)> = Vec::new();
        loop {
            let open = ctx
                .network
                .alerts
                .iter()
                .find(|&&(a, b)| !ctx.commanded[a] || !ctx.commanded[b])
                .copied();
            let Some((a, _)) = open else { break };
            let space = ctx.network.collision_space_of(a).unwrap_or_default();
            let graph = ctx.network.graph.induced(&space);
            let eligible: Vec<bool> = space
                .iter()
                .map(|&u| {
                    !ctx.commanded[u]
                        && (ctx.uavs[u].mode != Mode::Avoid || ctx.network.in_alert(u))
                })
                .collect();
            // Only unweighted contraction has anything worth keeping between passes.
            let mut scratch = KeyNodeCache::default();
            let cache = if self.method == KeyNodeMethod::Contraction {
                let slot = match caches.iter().position(|(s, _)| *s == space) {
                    Some(i) => i,
                    None => {
                        caches.push((space.clone(), KeyNodeCache::default()));
                        caches.len() - 1
                    }
                };
                &mut caches[slot].1
            } else {
                &mut scratch
            };
            // The open alert has an uncommanded member, which is eligible: never None.
            let Some(local) =
                select_key_node_cached(self.method, &graph, &eligible, &mut self.rng, cache)
            else {
                break;
            };
            let k = space[local];
            let around = Surroundings::of(ctx.traffic, ctx.network, ctx.uavs, k, ctx.params);
            let command = keep_sense_command(ctx, &around).unwrap_or_else(|| {
                select_sense_in(
                    &around,
                    ctx.traffic,
                    ctx.network,
                    ctx.uavs,
                    &SpaceView {
                        members: &space,
                        graph: Some(&graph),
                    },
                    ctx.t,
                    ctx.params,
                )
                .command
            });
            ctx.record_key_node(k, self.method.as_str(), &space);
            ctx.command(k, command);
            ctx.record_residual_threat(k);
        }
    }
}

/// A UAV chosen again while avoiding keeps its sense, with a target recomputed for the traffic
/// now, unless that sense can no longer be flown cleanly and the opposite one can, or cuts
/// clearly (1 m) less deep into a protected zone: as in TCAS, a sense is reversed only when the
/// reversal resolves what the current sense cannot. Without
/// this, a key UAV chosen at consecutive steps flaps between climb and descend.
fn keep_sense_command(ctx: &StepContext<'_>, around: &Surroundings) -> Option<VerticalCommand> {
    let uav = &ctx.uavs[around.k];
    let previous = uav.command.filter(|_| uav.mode == Mode::Avoid)?;
    let plan = |sense| around.plan(uav, sense, ctx.t, ctx.params);
    let kept = plan(previous.sense)?;
    if kept.reachable {
        return Some(kept.command);
    }
    match plan(previous.sense.opposite()) {
        Some(reversal) if reversal.reachable || reversal.violation_m < kept.violation_m - 1.0 => {
            None
        }
        _ => Some(kept.command),
    }
}
