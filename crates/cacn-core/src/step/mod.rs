//! The host-independent half of a step (docs/spec.md §7): detection over a picture, then the
//! decision — returning tracks that run into an alert hold their level, the resolver commands
//! key tracks, tracks clear of their threats start back to their routes. Every host runs this
//! one schedule: the simulator (`cacn::sim::Simulation`), `cacn advise` over a recorded
//! trace, a live service over telemetry.
//!
//! # Examples
//! ```
//! use cacn_core::math::Vec3;
//! use cacn_core::picture::{Command, Intent, Picture, Route, Track, TrackId};
//! use cacn_core::resolve::resolver_by_name;
//! use cacn_core::Params;
//! let params = Params::default();
//! let mut picture = Picture::new(0.0);
//! for (id, x, vx) in [(1, 0.0, 10.0), (2, 600.0, -10.0)] {
//!     let pos = Vec3::new(x, 0.0, 100.0);
//!     let route = Route { start: pos, goal: Vec3::new(600.0 - x, 0.0, 100.0) };
//!     picture.push(Track::new(TrackId(id), pos, Vec3::new(vx, 0.0, 0.0)).with_intent(Intent::cruise(route)));
//! }
//! let mut resolver = resolver_by_name("contraction", 1).unwrap();
//! let decision = cacn_core::step::decide(&mut picture, &params, resolver.as_mut());
//! // A head-on pair 600 m apart closing at 20 m/s is in alert: one of them is told to move.
//! assert!(decision.commands.iter().any(|(_, c)| matches!(c, Command::Vertical(_))));
//! ```

mod harden;
mod returns;

pub use harden::allow_for;
pub use returns::may_return;

use crate::math::Real;
use crate::network::{BroadPhase, ThreatNetwork};
use crate::params::Params;
use crate::picture::{Command, Event, EventKind, Mode, Picture};
use crate::resolve::{Decide, Resolver};

/// What one decision said and logged.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Decision {
    /// The commands, by track index of the picture, in the order issued (holds and returns
    /// included): a host applies them in this order.
    pub commands: Vec<(usize, Command)>,
    /// Tracks commanded by the resolver during the step (holds included).
    pub commanded: Vec<bool>,
    /// Events of the resolution, holds included, in the order they happened.
    pub events: Vec<Event>,
    /// Key nodes chosen by the resolver.
    pub key_nodes: Vec<usize>,
    /// Residual threat factor of each key-node selection (eq. 20).
    pub rtf_samples: Vec<Real>,
    /// Tracks that started back to their routes, in the order they were decided.
    pub returned: Vec<usize>,
    /// Sense reversals commanded during the step.
    pub reversals: usize,
    /// Key-node selections whose key track was in a traffic alert.
    pub key_nodes_in_alert: usize,
    /// Whether the returns are verified by flying them ahead ([`returns`]).
    pub verify_returns: bool,
    /// The resolver's kept paths for the return tests ([`crate::resolve::cn::verify::SharedPaths`]).
    pub(crate) paths: crate::resolve::cn::verify::SharedPaths,
}

/// Detection: the threat network of `picture` and its traffic alerts (eq. 8-13), candidate
/// pairs found by `phase` ([`BroadPhase::AllPairs`] is the reference).
pub fn detect(picture: &Picture, params: &Params, phase: BroadPhase) -> ThreatNetwork {
    ThreatNetwork::build_with(picture.traffic(), params, phase)
}

/// Detection, [`resolve`] and [`returns`]: the whole decision of one step over `picture`, which
/// ends as the predicted picture (every command of the step applied to its prediction). With
/// `params.harden`, the picture is first prepared and the thresholds widened for its declared
/// uncertainty ([`allow_for`]).
pub fn decide(picture: &mut Picture, params: &Params, resolver: &mut dyn Resolver) -> Decision {
    let params = allow_for(picture, params);
    let params = &*params;
    let mut network = detect(picture, params, BroadPhase::Grid);
    let mut decision = resolve(picture, &mut network, params, resolver);
    returns(picture, &mut network, params, &mut decision);
    decision
}

/// The resolution of one step over `picture` and its `network`: returning tracks that run into
/// an alert hold their level, then `resolver` commands key tracks. `picture` and `network` end
/// predicted.
pub fn resolve(
    picture: &mut Picture,
    network: &mut ThreatNetwork,
    params: &Params,
    resolver: &mut dyn Resolver,
) -> Decision {
    let mut ctx = Decide::new(params, picture, network);
    hold_returns_in_alert(&mut ctx);
    resolver.resolve(&mut ctx);
    Decision {
        commands: ctx.commands,
        commanded: ctx.commanded,
        events: ctx.events,
        key_nodes: ctx.key_nodes,
        rtf_samples: ctx.rtf_samples,
        returned: Vec::new(),
        reversals: ctx.reversals,
        key_nodes_in_alert: ctx.key_nodes_in_alert,
        verify_returns: ctx.verify_returns,
        paths: ctx.paths,
    }
}

/// Returns (docs/spec.md §6): avoiding tracks clear of their threats, and not commanded in
/// this step, start back to their routes ([`may_return`]); added to `decision`'s commands and
/// `returned`.
///
/// One at a time, each tested against the returns already decided (the traffic and the network
/// are updated after each): two tracks of a pair returning together would meet again.
pub fn returns(
    picture: &mut Picture,
    network: &mut ThreatNetwork,
    params: &Params,
    decision: &mut Decision,
) {
    let mut ctx = Decide::new(params, picture, network);
    let steps = ((params.verify_horizon_s / params.step_s).ceil() as usize).max(1);
    // The paths of the tracks near the returns, flown once for all of them, resumed from the
    // resolver's where it lent them.
    use crate::resolve::cn::verify::Rollouts;
    let n = ctx.flights.len();
    let mut rollouts = match decision.paths.take() {
        Some(memory) => Rollouts::with_memory(n, steps, ctx.t, params, memory),
        None => Rollouts::new(n, steps),
    };
    for k in 0..ctx.flights.len() {
        if decision.commanded.get(k).copied().unwrap_or(false)
            || ctx.flights[k].mode != Mode::Avoid
            || !ctx.is_cooperative(k)
            || !may_return(ctx.traffic, ctx.network, ctx.flights, k, ctx.params)
            || (decision.verify_returns && !return_verified(&ctx, &mut rollouts, k))
        {
            continue;
        }
        ctx.start_return(k);
        rollouts.invalidate(k);
        decision.returned.push(k);
    }
    decision.commands.append(&mut ctx.commands);
    decision.paths.put(rollouts.into_memory());
}

/// Whether the return of track `k` keeps m·S from every track within the verification horizon,
/// flown ahead with the vehicle's own response ([`crate::resolve::cn::verify`]): a return that
/// the straight-line test lets go can still meet a track whose own manoeuvre has not ended.
fn return_verified(
    ctx: &Decide<'_>,
    rollouts: &mut crate::resolve::cn::verify::Rollouts,
    k: usize,
) -> bool {
    use crate::resolve::cn::verify::{Bounds, fly_command, protected_distance_below};
    let params = ctx.params;
    let steps = rollouts.steps();
    let sp = params.margin * params.protected_radius_m();
    let zs = params.protected_volume();
    let uav = &ctx.flights()[k];
    let path = fly_command(uav, &[Command::Return], params, steps);
    let bounds = Bounds::of(&path);
    let traffic = ctx.traffic();
    let speed_k = crate::math::horizontal(traffic.vel[k])
        .length()
        .max(uav.speed);
    let mut clear = true;
    ctx.network().for_each_candidate(
        traffic,
        k,
        speed_k,
        sp,
        steps as Real * params.step_s,
        |j| {
            if clear {
                rollouts.path(j, ctx.flights(), traffic, ctx.is_cooperative(j), params);
                let pj = rollouts.get(j).expect("flown above");
                clear =
                    protected_distance_below(&path, &bounds, pj, rollouts.bounds(j), zs, sp) >= sp;
            }
        },
    );
    clear
}

/// A track on its way back to the route that runs into an alert stops where it is and holds
/// that level (docs/spec.md §6: "unless the return itself would raise a TA, then hold"). The
/// hold is a command like any other: it is logged, and the resolver may still choose the track.
fn hold_returns_in_alert(ctx: &mut Decide<'_>) {
    for k in 0..ctx.flights.len() {
        let flight = &ctx.flights[k];
        if flight.mode != Mode::Return || !ctx.network.in_alert(k) {
            continue;
        }
        if let Some(mut cmd) = flight.command {
            cmd.target_z = flight.pos.z;
            cmd.issued_at = ctx.t;
            ctx.hold(k, cmd);
        }
    }
}

/// The events of a decision's returns, at time `t`.
pub fn return_events(decision: &Decision, t: Real) -> impl Iterator<Item = Event> + '_ {
    decision.returned.iter().map(move |&uav| Event {
        t,
        kind: EventKind::Return { uav },
    })
}
