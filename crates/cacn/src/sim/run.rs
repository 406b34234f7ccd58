//! The time loop and its log: drives [`Simulation`] and records what each step did.

use std::collections::BTreeSet;
use std::time::Instant;

use rustc_hash::FxHashMap;

use super::fleet::Uav;
use super::record::{EdgeSpan, NetworkSnapshot, RunResult, TrajectoryRow};
use super::simulation::{Simulation, Step};
use crate::math::Real;
use crate::metrics::Summary;
use crate::network::BroadPhase;
use crate::picture::{Event, EventKind};
use crate::resolve::Resolver;
use crate::scenario::Scenario;

/// Flies `scenario` with `resolver` until every UAV has arrived or `max_time_s` is reached.
///
/// Each step (spec §7): every UAV plans its step (route, command or return); every pair that
/// the broad phase cannot rule out is tested for traffic alerts and the threat network is
/// built (the same network as testing all pairs); the resolver commands key UAVs; UAVs clear of
/// their threats start back to their routes; everyone moves by Δt. The step is
/// [`Simulation`]'s; this function adds the trajectory rows, events, first-alert snapshot and
/// summary. The run is deterministic: the same scenario, resolver and seed give the same
/// result, bit for bit, except the wall-clock `compute_s`. UAVs are flown and listed in the
/// order of their ids ([`Scenario::in_id_order`]), so the same scenario with its UAVs listed
/// in another order gives the same result too.
///
/// # Examples
/// ```
/// use cacn::{Scenario, UavSpec, math::Vec3};
/// use cacn::resolve::resolver_by_name;
/// let scenario = Scenario {
///     name: Some("head-on".into()),
///     origin: None,
///     params: Default::default(),
///     uavs: vec![
///         UavSpec { id: "A".into(), start: Vec3::new(0.0, 0.0, 100.0), goal: Vec3::new(2000.0, 0.0, 100.0), speed_mps: None },
///         UavSpec { id: "B".into(), start: Vec3::new(2000.0, 0.0, 100.0), goal: Vec3::new(0.0, 0.0, 100.0), speed_mps: None },
///     ],
/// };
/// let mut resolver = resolver_by_name("contraction", 1).unwrap();
/// let run = cacn::sim::run(&scenario, resolver.as_mut());
/// assert_eq!(run.summary.arrived, 2);
/// assert_eq!(run.summary.los_events, 0);
/// assert!(run.summary.min_separation_m.unwrap() >= 35.0);
/// ```
pub fn run(scenario: &Scenario, resolver: &mut dyn Resolver) -> RunResult {
    // UAVs are flown, and listed in every output, in the order of their ids: the file's
    // order never decides a tie.
    let scenario = &*scenario.in_id_order();
    let params = &scenario.params;
    let n = scenario.uavs.len();
    let dt = params.step_s;
    let mut sim = Simulation::new(scenario, BroadPhase::Grid);
    let ids: Vec<String> = scenario.uavs.iter().map(|u| u.id.clone()).collect();
    let mut rows = Vec::new();
    let mut events = Vec::new();
    let mut previous_alerts: BTreeSet<(usize, usize)> = BTreeSet::new();
    // Edges present at the previous step, with the time each episode began.
    let mut open_edges: FxHashMap<(usize, usize), Real> = FxHashMap::default();
    let mut edges: Vec<EdgeSpan> = Vec::new();
    let mut first_alert: Option<NetworkSnapshot> = None;
    let mut conflicts = 0usize;
    let mut rtf_samples: Vec<Real> = Vec::new();
    let mut key_node_selections = 0usize;
    let (mut reversals, mut key_in_alert) = (0usize, 0usize);
    let (mut space_sum, mut space_max) = (0usize, 0usize);
    // Start of each traffic-alert episode, per pair, for the warning before a loss.
    let mut ta_starts: std::collections::BTreeMap<(usize, usize), Vec<Real>> = Default::default();
    let (mut detect_s, mut resolve_s) = (0.0, 0.0);
    let max_steps = (params.max_time_s / dt).ceil() as usize;
    let th = crate::detect::AlertThresholds::from_params(params);

    while sim.steps() < max_steps && sim.uavs().iter().any(|u| u.is_active()) {
        let t = sim.t();
        sim.plan();
        let clock = Instant::now();
        let mut step = sim.detect();
        detect_s += clock.elapsed().as_secs_f64();

        for &pair in step.network.alerts.difference(&previous_alerts) {
            conflicts += 1;
            ta_starts.entry(pair).or_default().push(t);
            events.push(Event {
                t,
                kind: EventKind::Ta { pair },
            });
        }
        for &pair in previous_alerts.difference(&step.network.alerts) {
            events.push(Event {
                t,
                kind: EventKind::TaEnd { pair },
            });
        }
        previous_alerts = step.network.alerts.clone();
        track_edges(&mut open_edges, &mut edges, &step.network.graph, t);
        let snapshot_before =
            (first_alert.is_none() && !step.network.alerts.is_empty()).then(|| NetworkSnapshot {
                t,
                positions: sim.picture().traffic().pos.clone(),
                active: sim.picture().traffic().active.clone(),
                edges: step.network.graph.edges().collect(),
                alerts: step.network.alerts.iter().copied().collect(),
                collision_space: Vec::new(),
                key_node: None,
            });

        let clock = Instant::now();
        sim.resolve(&mut step, resolver);
        sim.returns(&mut step);
        resolve_s += clock.elapsed().as_secs_f64();
        let Step { network, decision } = step;
        let crate::step::Decision {
            events: step_events,
            key_nodes,
            rtf_samples: step_rtf,
            returned,
            reversals: step_reversals,
            key_nodes_in_alert: step_key_in_alert,
            ..
        } = decision;
        let traffic = sim.picture().traffic();
        reversals += step_reversals;
        key_in_alert += step_key_in_alert;
        for e in &step_events {
            if let EventKind::KeyNode {
                collision_space, ..
            } = &e.kind
            {
                space_sum += collision_space.len();
                space_max = space_max.max(collision_space.len());
            }
        }
        for uav in returned {
            events.push(Event {
                t,
                kind: EventKind::Return { uav },
            });
        }

        if let Some(mut snap) = snapshot_before {
            if let Some(Event {
                kind:
                    EventKind::KeyNode {
                        uav,
                        collision_space,
                        ..
                    },
                ..
            }) = step_events
                .iter()
                .find(|e| matches!(e.kind, EventKind::KeyNode { .. }))
            {
                snap.key_node = Some(*uav);
                snap.collision_space = collision_space.clone();
            } else if let Some(space) = network.collision_spaces().into_iter().next() {
                snap.collision_space = space;
            }
            first_alert = Some(snap);
        }
        key_node_selections += key_nodes.len();
        rtf_samples.extend(step_rtf);
        events.extend(step_events);

        // Log the state at t with the velocity flown from t.
        for (i, u) in sim.uavs().iter().enumerate() {
            let approaching = network
                .graph
                .neighbors(i)
                .iter()
                .filter_map(|&(j, _)| traffic.geometry(i, j, &th).tau_mod)
                .min_by(Real::total_cmp);
            rows.push(TrajectoryRow {
                strength: network.graph.strength(i),
                approaching_time_s: approaching,
                key_node: key_nodes.contains(&i),
                ..state_row(t, i, u)
            });
        }

        for i in sim.advance() {
            events.push(Event {
                t: sim.uavs()[i].arrived_at.unwrap_or(t + dt),
                kind: EventKind::Arrived { uav: i },
            });
        }
    }
    let t = sim.t();
    let steps = sim.steps();
    edges.extend(open_edges.into_iter().map(|(pair, start)| EdgeSpan {
        pair,
        start,
        end: t,
    }));
    edges.sort_by(|a, b| a.start.total_cmp(&b.start).then(a.pair.cmp(&b.pair)));
    let (uavs, report) = sim.finish();
    // The final state, so every trajectory ends where the UAV stopped.
    for (i, u) in uavs.iter().enumerate() {
        rows.push(state_row(t, i, u));
    }

    let s = params.separation_m;
    for ep in &report.los {
        events.push(Event {
            t: ep.start,
            kind: EventKind::Los {
                pair: ep.pair,
                distance_m: ep.min_distance,
                duration_s: ep.duration,
                severity: if s > 0.0 {
                    (s - ep.min_distance) / s
                } else {
                    0.0
                },
            },
        });
    }
    // Stable: events of one time keep the order they were logged in.
    events.sort_by(|a, b| a.t.total_cmp(&b.t));

    let maneuvers = events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::Maneuver { .. }))
        .count();
    let los_events = report.los.len();
    let mut extra_time = 0.0;
    let mut extra_per_uav = Vec::with_capacity(n);
    let (mut nominal_len, mut flown_len) = (0.0, 0.0);
    for (i, u) in uavs.iter().enumerate() {
        let nominal = u.route_length();
        nominal_len += nominal;
        flown_len += u.path_length;
        let extra = u.arrived_at.map(|a| snap_to_zero(a - nominal / u.speed));
        if let Some(e) = extra {
            extra_time += e;
        }
        extra_per_uav.push((ids[i].clone(), extra));
    }
    let summary = Summary {
        scenario: scenario.display_name().to_string(),
        method: resolver.name().to_string(),
        uav_count: n,
        steps,
        sim_time_s: t,
        arrived: uavs.iter().filter(|u| u.arrived_at.is_some()).count(),
        min_separation_m: report.min.map(|m| m.0),
        min_separation_pair: report
            .min
            .map(|(_, (i, j), _)| (ids[i].clone(), ids[j].clone())),
        min_separation_t: report.min.map(|m| m.2),
        los_events,
        los_time_s: report.los.iter().map(|e| e.duration).sum::<Real>() + 0.0,
        los_max_severity: report
            .los
            .iter()
            .map(|e| {
                if s > 0.0 {
                    (s - e.min_distance) / s
                } else {
                    0.0
                }
            })
            .fold(0.0, Real::max),
        cylinder_violations: report.cylinder.len(),
        conflicts,
        ipr: (conflicts > 0).then(|| (conflicts as Real - los_events as Real) / conflicts as Real),
        maneuvers,
        maneuvers_per_conflict: (conflicts > 0).then(|| maneuvers as Real / conflicts as Real),
        key_node_selections,
        collision_space_mean: if key_node_selections > 0 {
            space_sum as Real / key_node_selections as Real
        } else {
            0.0
        },
        collision_space_max: space_max,
        key_nodes_in_alert_fraction: (key_node_selections > 0)
            .then(|| key_in_alert as Real / key_node_selections as Real),
        sense_reversals: reversals,
        alert_lead_min_s: report
            .los
            .iter()
            .map(|ep| {
                ta_starts
                    .get(&ep.pair)
                    .and_then(|starts| starts.iter().rev().find(|&&s| s <= ep.start + 1e-9))
                    .map_or(0.0, |&s| (ep.start - s).max(0.0))
            })
            .min_by(Real::total_cmp),
        rtf_mean: if rtf_samples.is_empty() {
            0.0
        } else {
            rtf_samples.iter().sum::<Real>() / rtf_samples.len() as Real
        },
        rtf_sum: rtf_samples.iter().sum::<Real>() + 0.0,
        extra_time_s: extra_time,
        extra_time_per_uav_s: extra_per_uav,
        extra_path_m: snap_to_zero(flown_len - nominal_len),
        route_efficiency: if flown_len > 0.0 {
            nominal_len / flown_len
        } else {
            1.0
        },
        compute_s: detect_s + resolve_s,
        detect_s,
        resolve_s,
    };
    RunResult {
        scenario: summary.scenario.clone(),
        method: summary.method.clone(),
        ids,
        params: params.clone(),
        starts: scenario.uavs.iter().map(|u| u.start).collect(),
        goals: scenario.uavs.iter().map(|u| u.goal).collect(),
        rows,
        events,
        edges,
        first_alert,
        summary,
    }
}

/// Closes the edge episodes of `open` that are not in `graph` at time `t` (into `closed`) and
/// opens those that are new.
fn track_edges(
    open: &mut FxHashMap<(usize, usize), Real>,
    closed: &mut Vec<EdgeSpan>,
    graph: &crate::network::Graph,
    t: Real,
) {
    let mut now: FxHashMap<(usize, usize), Real> = FxHashMap::default();
    for (a, b, _) in graph.edges() {
        let start = open.get(&(a, b)).copied().unwrap_or(t);
        now.insert((a, b), start);
    }
    for (&pair, &start) in open.iter() {
        if !now.contains_key(&pair) {
            closed.push(EdgeSpan {
                pair,
                start,
                end: t,
            });
        }
    }
    *open = now;
}

/// Rounding noise of a straight flight (|x| < 1 µs or 1 µm) is reported as the exact 0 it is.
fn snap_to_zero(x: Real) -> Real {
    if x.abs() < 1e-6 { 0.0 } else { x }
}

/// The row of UAV `i` at time `t` with its kinematic state; the network attributes empty.
fn state_row(t: Real, i: usize, u: &Uav) -> TrajectoryRow {
    TrajectoryRow {
        t,
        uav: i,
        pos: u.pos,
        vel: u.velocity(),
        heading: u.heading,
        pitch: if u.is_active() { u.pitch } else { 0.0 },
        mode: u.mode,
        sense: u.command.map(|c| c.sense),
        strength: 0.0,
        approaching_time_s: None,
        time_cost_s: u.arrived_at.unwrap_or(t),
        key_node: false,
    }
}
