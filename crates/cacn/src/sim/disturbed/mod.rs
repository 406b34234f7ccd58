//! The disturbance models as the simulator's [`Sensor`] and [`Plant`]: the sensor fills the
//! picture from the truth through the picture model ([`sensor`]), the plant carries the
//! decisions out through the vehicle model ([`plant`]). They share one state: the
//! picture shows the decisions already made (a command still on its way is part of a track's
//! intent), and the ground velocity the vehicles plan in the wind.
//!
//! Each step: the decisions whose delay has passed reach their vehicles and guidance plans
//! (`plan`); the picture shows each UAV where the sensor sees it, moving as it sees it, with
//! the last decision made for it, absent when its track is lost, non-cooperative ones marked so
//! (`observe`); the decisions go to the plant, at once or after the delay (`apply`); the
//! vehicles move and the wind drifts them (`advance`).

pub mod draws;
pub mod plant;
pub mod sensor;

use std::cell::RefCell;
use std::rc::Rc;

use self::plant::Plant as Vehicles;
use self::sensor::Sensor as Picturing;
use super::{Fleet, Plant, Sensor};
use crate::disturbance::Disturbance;
use crate::math::{Real, Vec3};
use crate::params::Params;
use crate::picture::{Command, Mode, Picture, Track, TrackId, Uncertainty};
use crate::scenario::Scenario;

/// What the sensor and the plant of a disturbed run share.
#[derive(Debug)]
struct Shared {
    d: Disturbance,
    /// `None` when the picture is exact.
    picturing: Option<Picturing>,
    vehicles: Vehicles<Command>,
    /// Non-cooperative UAVs, by fleet slot.
    passive: Vec<bool>,
    /// The time of the coming step (s).
    now: Real,
    /// The air velocity each UAV flies this step.
    air: Vec<Vec3>,
}

/// The picture of a disturbed run ([`sensor::Sensor`] on the fleet's truth).
#[derive(Debug, Clone)]
pub struct DisturbedSensor(Rc<RefCell<Shared>>);

/// The vehicles of a disturbed run ([`plant::Plant`]: wind, gusts, command delay;
/// non-cooperative UAVs take no command).
#[derive(Debug, Clone)]
pub struct DisturbedPlant(Rc<RefCell<Shared>>);

/// The sensor and plant of `scenario` (its UAVs in flight order, fleet slot = index), or
/// `None` when nothing is disturbed and every UAV cooperates: the run is then the ideal one,
/// flown with the perfect sensor and still air.
pub fn models(scenario: &Scenario) -> Option<(DisturbedSensor, DisturbedPlant)> {
    let d = scenario.disturbance;
    if d.is_default() && !scenario.has_non_cooperative() {
        return None;
    }
    let ids: Vec<String> = scenario.uavs.iter().map(|u| u.id.clone()).collect();
    let seed = scenario.params.seed;
    let shared = Rc::new(RefCell::new(Shared {
        d,
        picturing: (!d.perfect_picture()).then(|| Picturing::new(&d, seed, &ids)),
        vehicles: Vehicles::new(&d, seed, &ids),
        passive: scenario.uavs.iter().map(|u| !u.cooperative).collect(),
        now: 0.0,
        air: Vec::new(),
    }));
    Some((DisturbedSensor(shared.clone()), DisturbedPlant(shared)))
}

/// The step of time `t` (the draws of the models are addressed by it).
fn step_of(t: Real, params: &Params) -> u64 {
    (t / params.step_s).round().max(0.0) as u64
}

impl Sensor for DisturbedSensor {
    fn observe(&mut self, fleet: &Fleet, t: Real, params: &Params, picture: &mut Picture) {
        let s = &mut *self.0.borrow_mut();
        picture.clear(t);
        // What this host knows of its sensor and its vehicles, for a decision that allows
        // for it (params.harden); the errors drawn are never shown.
        picture.declare(Uncertainty {
            position_sigma_m: s.d.position_noise_m,
            velocity_sigma_mps: s.d.velocity_noise_mps,
            age_s: s.d.latency_s,
            response_s: s.d.command_delay_s,
        });
        let windy = s.vehicles.windy();
        let truth: Vec<Option<(Vec3, Vec3)>> = fleet
            .uavs()
            .iter()
            .enumerate()
            .map(|(k, u)| {
                (fleet.is_present(k) && u.is_active())
                    .then(|| (u.pos, s.vehicles.planned_ground_velocity(k, u.velocity())))
            })
            .collect();
        let seen = match &mut s.picturing {
            Some(p) => p.observe(step_of(t, params), t, &truth),
            None => truth,
        };
        for (k, u) in fleet.uavs().iter().enumerate() {
            if !fleet.is_present(k) {
                continue;
            }
            let truth = u.flight;
            let mut f = truth;
            let pending = s.vehicles.pending_all(k);
            if !pending.is_empty() {
                // The decisions made and not yet flown are the track's intent; it still
                // moves as it flies.
                for c in &pending {
                    f.apply(c, params);
                }
                f.pos = truth.pos;
                f.speed = truth.speed;
                f.heading = truth.heading;
                f.pitch = truth.pitch;
                f.pitch_flown = truth.pitch_flown;
            }
            if truth.is_active() {
                match seen[k] {
                    // Lost: kept at its index, out of the airspace for this step.
                    None => f.mode = Mode::Arrived,
                    Some((pos, vel)) if s.picturing.is_some() || windy => {
                        f.pos = pos;
                        let speed = vel.length();
                        if speed > 1e-9 {
                            f.speed = speed;
                            f.heading = vel.y.atan2(vel.x);
                            f.pitch = (vel.z / speed).clamp(-1.0, 1.0).asin();
                        }
                    }
                    Some(_) => {}
                }
            }
            let mut track = Track::of_flight(TrackId(k as u32), f);
            if s.passive.get(k).copied().unwrap_or(false) {
                track = track.non_cooperative();
            }
            picture.push(track);
        }
    }
}

impl Plant for DisturbedPlant {
    fn plan(&mut self, fleet: &mut Fleet, params: &Params) {
        let s = &mut *self.0.borrow_mut();
        for k in 0..fleet.len() {
            if !fleet.is_present(k) {
                continue;
            }
            for c in s.vehicles.due(k, s.now) {
                if fleet.uavs()[k].is_active() {
                    fleet.uav_mut(k).flight.apply(&c, params);
                }
            }
        }
        for u in fleet.uavs_mut() {
            u.flight.plan_step(params);
        }
    }

    fn apply(
        &mut self,
        fleet: &mut Fleet,
        commands: &[(TrackId, Command)],
        t: Real,
        params: &Params,
    ) {
        let s = &mut *self.0.borrow_mut();
        for (id, cmd) in commands {
            let k = id.0 as usize;
            if !fleet.is_present(k) || s.passive.get(k).copied().unwrap_or(false) {
                continue;
            }
            if s.d.command_delay_s > 0.0 {
                s.vehicles.decide(k, t, *cmd);
            } else {
                fleet.uav_mut(k).flight.apply(cmd, params);
            }
        }
    }

    fn advance(&mut self, fleet: &mut Fleet, t: Real, params: &Params) {
        let s = &mut *self.0.borrow_mut();
        let dt = params.step_s;
        s.air.clear();
        s.air.extend(fleet.uavs().iter().map(|u| u.velocity()));
        let windy = s.vehicles.windy();
        for k in 0..fleet.len() {
            if !fleet.is_present(k) {
                continue;
            }
            let u = fleet.uav_mut(k);
            let was_active = u.is_active();
            let from = u.pos;
            u.advance(t, params);
            if windy && was_active && u.is_active() {
                let moved = u.pos;
                let pos = s.vehicles.drift(k, s.air[k], moved, dt);
                u.path_length += (pos - from).length() - (moved - from).length();
                u.flight.pos = pos;
            }
        }
        s.vehicles.end_step(step_of(t, params), dt);
        s.now = t + dt;
    }
}
