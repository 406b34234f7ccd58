//! The plant model: how the vehicles carry out what the resolution decides, in moving air.
//!
//! - **Wind and gust**: the air moves at the steady `wind_mps` plus a gust per UAV, an
//!   Ornstein-Uhlenbeck process of σ `gust_mps` per horizontal axis and correlation time
//!   `gust_tau_s` (exact discretisation: g ← a·g + σ·√(1 − a²)·N, a = e^(−Δt/τ), started
//!   from its stationary law). Guidance sees its own ground track: a UAV holds its airspeed
//!   and crabs so that its ground track points along its planned track, against the wind it
//!   measured over the last step (the steady wind at the start); the gust's change over a
//!   step drifts it, and the next step corrects. A crosswind above the airspeed cannot be
//!   crabbed out; a headwind above it blows the UAV back.
//! - **Command delay**: a decision (a command, a hold, a return) reaches the vehicle
//!   `command_delay_s` after it is made; until then it flies what it flew.
//! - **Non-cooperative UAVs** never take a decision: they fly their routes.

use std::collections::VecDeque;

use super::draws::{Model, Stream};
use crate::disturbance::Disturbance;
use crate::math::{Real, Vec3, horizontal};

/// The horizontal ground velocity of a UAV whose planned (air) velocity is `air`, crabbing
/// against the wind `w` to hold the planned track: the airspeed is kept, the track is held
/// while the crosswind is below the horizontal airspeed; the vertical speed is unchanged.
pub fn ground_velocity(air: Vec3, w: [Real; 2]) -> Vec3 {
    let (wx, wy) = (w[0], w[1]);
    if wx == 0.0 && wy == 0.0 {
        return air;
    }
    let h = horizontal(air);
    let a = h.length();
    if a <= 1e-12 {
        return Vec3::new(wx, wy, air.z);
    }
    let (ux, uy) = (h.x / a, h.y / a);
    // Along and across the track (n = u rotated +90°).
    let along = wx * ux + wy * uy;
    let across = -wx * uy + wy * ux;
    let sin_d = (-across / a).clamp(-1.0, 1.0);
    let cos_d = (1.0 - sin_d * sin_d).sqrt();
    let g_along = a * cos_d + along;
    let g_across = a * sin_d + across;
    Vec3::new(
        ux * g_along - uy * g_across,
        uy * g_along + ux * g_across,
        air.z,
    )
}

/// What the resolution controls of a vehicle: a decision, as the plant queues it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision<T> {
    /// When the vehicle starts to follow it (s).
    pub at: Real,
    /// The decision.
    pub what: T,
}

/// The wind, gusts and response delays of a run.
#[derive(Debug, Clone)]
pub struct Plant<T> {
    d: Disturbance,
    gust: Vec<[Real; 2]>,
    streams: Vec<Stream>,
    /// The wind each UAV measured over its last step (what it crabs against).
    measured: Vec<[Real; 2]>,
    /// Decisions made and not yet reached the vehicle, per UAV, oldest first.
    queue: Vec<VecDeque<Decision<T>>>,
}

impl<T: Copy> Plant<T> {
    /// The plant of a run of seed `seed` over the UAVs `ids`, gusts at their stationary law.
    pub fn new(d: &Disturbance, seed: u64, ids: &[String]) -> Self {
        let mut streams: Vec<Stream> = ids
            .iter()
            .map(|id| Stream::new(seed, Model::Gust, id))
            .collect();
        let gust = streams
            .iter_mut()
            .map(|s| {
                if d.gust_mps > 0.0 {
                    let (a, b) = s.step(0).gaussian_pair();
                    [a * d.gust_mps, b * d.gust_mps]
                } else {
                    [0.0, 0.0]
                }
            })
            .collect();
        Self {
            d: *d,
            gust,
            streams,
            measured: vec![d.wind_mps; ids.len()],
            queue: vec![VecDeque::new(); ids.len()],
        }
    }

    /// Whether the air moves.
    pub fn windy(&self) -> bool {
        self.d.wind_mps != [0.0, 0.0] || self.d.gust_mps > 0.0
    }

    /// The wind UAV `i` flies in during the coming step (m/s, east and north).
    pub fn wind(&self, i: usize) -> [Real; 2] {
        [
            self.d.wind_mps[0] + self.gust[i][0],
            self.d.wind_mps[1] + self.gust[i][1],
        ]
    }

    /// The ground velocity UAV `i` plans for the coming step from its planned air velocity:
    /// crabbed against the wind it measured ([`ground_velocity`]).
    pub fn planned_ground_velocity(&self, i: usize, air: Vec3) -> Vec3 {
        ground_velocity(air, self.measured[i])
    }

    /// Where UAV `i`, which flew `air` for `dt` from `from` (its position moved by `air·dt`
    /// to `moved`), really is: its crabbed ground velocity plus the wind it did not expect.
    pub fn drift(&self, i: usize, air: Vec3, moved: Vec3, dt: Real) -> Vec3 {
        let planned = self.planned_ground_velocity(i, air);
        let w = self.wind(i);
        let crab = planned - air;
        let correction = Vec3::new(
            crab.x + w[0] - self.measured[i][0],
            crab.y + w[1] - self.measured[i][1],
            0.0,
        );
        moved + correction * dt
    }

    /// Ends step `k`: each UAV has measured the wind it flew in, and the gusts move on to
    /// step `k + 1`.
    pub fn end_step(&mut self, k: u64, dt: Real) {
        for i in 0..self.gust.len() {
            self.measured[i] = self.wind(i);
        }
        if self.d.gust_mps > 0.0 {
            let a = (-dt / self.d.gust_tau_s).exp();
            let b = self.d.gust_mps * (1.0 - a * a).max(0.0).sqrt();
            for (g, s) in self.gust.iter_mut().zip(&mut self.streams) {
                let (x, y) = s.step(k + 1).gaussian_pair();
                *g = [a * g[0] + b * x, a * g[1] + b * y];
            }
        }
    }

    /// Queues decision `what`, made at `t`, for UAV `i`: it reaches the vehicle after
    /// `command_delay_s`.
    pub fn decide(&mut self, i: usize, t: Real, what: T) {
        self.queue[i].push_back(Decision {
            at: t + self.d.command_delay_s,
            what,
        });
    }

    /// The decisions of UAV `i` that reach the vehicle by `t`, oldest first.
    pub fn due(&mut self, i: usize, t: Real) -> Vec<T> {
        let mut out = Vec::new();
        while self.queue[i].front().is_some_and(|d| d.at <= t + 1e-9) {
            if let Some(d) = self.queue[i].pop_front() {
                out.push(d.what);
            }
        }
        out
    }

    /// The decisions of UAV `i` not yet with the vehicle, oldest first.
    pub fn pending_all(&self, i: usize) -> Vec<T> {
        self.queue[i].iter().map(|d| d.what).collect()
    }

    /// The latest decision of UAV `i` not yet with the vehicle.
    pub fn pending(&self, i: usize) -> Option<T> {
        self.queue[i].back().map(|d| d.what)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crabbing_holds_the_track_and_keeps_the_airspeed() {
        let air = Vec3::new(10.0, 0.0, 1.0);
        assert_eq!(ground_velocity(air, [0.0, 0.0]), air);
        // A headwind slows, a tailwind speeds up, along the track.
        assert_eq!(ground_velocity(air, [-4.0, 0.0]), Vec3::new(6.0, 0.0, 1.0));
        assert_eq!(ground_velocity(air, [4.0, 0.0]), Vec3::new(14.0, 0.0, 1.0));
        // A crosswind is crabbed out: on track, slower (8 = √(10² − 6²)).
        let g = ground_velocity(air, [0.0, 6.0]);
        assert!((g.x - 8.0).abs() < 1e-12 && g.y.abs() < 1e-12, "{g:?}");
        // Above the airspeed it cannot be.
        let g = ground_velocity(air, [0.0, 12.0]);
        assert!(g.y > 1.9, "{g:?}");
    }

    #[test]
    fn gusts_are_seeded_correlated_and_of_the_right_size() {
        let d = Disturbance {
            gust_mps: 2.0,
            gust_tau_s: 10.0,
            ..Disturbance::default()
        };
        let ids = vec!["A".to_string()];
        let series = |seed| {
            let mut p: Plant<()> = Plant::new(&d, seed, &ids);
            (0..20_000)
                .map(|k| {
                    let w = p.wind(0);
                    p.end_step(k, 1.0);
                    w
                })
                .collect::<Vec<_>>()
        };
        let s = series(1);
        assert_eq!(s, series(1));
        assert_ne!(s, series(2));
        let n = s.len() as Real;
        let var = s.iter().map(|w| w[0] * w[0]).sum::<Real>() / n;
        assert!((var.sqrt() - 2.0).abs() < 0.25, "{}", var.sqrt());
        let lag = s.windows(11).map(|w| w[0][0] * w[10][0]).sum::<Real>() / (n - 10.0);
        // Autocorrelation at τ: e^-1.
        let r = lag / var;
        assert!((r - (-1.0f64).exp()).abs() < 0.12, "{r}");
    }

    #[test]
    fn decisions_reach_the_vehicle_after_the_delay() {
        let d = Disturbance {
            command_delay_s: 5.0,
            ..Disturbance::default()
        };
        let mut p: Plant<u32> = Plant::new(&d, 1, &["A".to_string()]);
        p.decide(0, 10.0, 1);
        p.decide(0, 12.0, 2);
        assert_eq!(p.pending(0), Some(2));
        assert!(p.due(0, 14.0).is_empty());
        assert_eq!(p.due(0, 15.0), [1]);
        assert_eq!(p.due(0, 17.0), [2]);
        assert_eq!(p.pending(0), None);
    }
}
