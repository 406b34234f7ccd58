//! The sensor model: the picture of the traffic that the resolution sees, made from the true
//! states with Gaussian noise, latency, dropped updates, coasting and stale tracks.

use std::collections::VecDeque;

use super::draws::{Model, Stream};
use crate::disturbance::Disturbance;
use crate::math::{Real, Vec3};

/// The last update of a track that reached the picture.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Update {
    t: Real,
    pos: Vec3,
    vel: Vec3,
}

/// The true states of a step, as the sensor samples them.
#[derive(Debug, Clone)]
struct Sample {
    t: Real,
    /// Position and velocity of each UAV; `None` once it has arrived.
    states: Vec<Option<(Vec3, Vec3)>>,
}

/// Makes the picture of each step from the true states.
///
/// Each step, each UAV's update reaches the picture with probability 1 − `dropout_prob`
/// (its own stream); an update shows the UAV's state `latency_s` ago (interpolated between
/// the steps, extrapolated straight before t = 0), plus Gaussian noise of σ
/// `position_noise_m` per axis on the position and `velocity_noise_mps` on the velocity (its
/// own streams). A track whose update is missing coasts its last update straight at its
/// velocity; one not updated for `stale_after_s` is dropped, as is one never received.
#[derive(Debug, Clone)]
pub struct Sensor {
    d: Disturbance,
    position: Vec<Stream>,
    velocity: Vec<Stream>,
    dropout: Vec<Stream>,
    last: Vec<Option<Update>>,
    /// The true states of the last steps, oldest first: as many as the latency needs.
    history: VecDeque<Sample>,
}

impl Sensor {
    /// The sensor of a run of seed `seed` over the UAVs `ids` (in flight order).
    pub fn new(d: &Disturbance, seed: u64, ids: &[String]) -> Self {
        let streams = |m: Model| ids.iter().map(|id| Stream::new(seed, m, id)).collect();
        Self {
            d: *d,
            position: streams(Model::PositionNoise),
            velocity: streams(Model::VelocityNoise),
            dropout: streams(Model::Dropout),
            last: vec![None; ids.len()],
            history: VecDeque::new(),
        }
    }

    /// The picture of step `k` at time `t` from the true `states` (position and ground
    /// velocity, `None` for an arrived UAV): each track's position and velocity as the
    /// picture shows them, `None` for a UAV absent from it (arrived, dropped or never heard).
    pub fn observe(
        &mut self,
        k: u64,
        t: Real,
        states: &[Option<(Vec3, Vec3)>],
    ) -> Vec<Option<(Vec3, Vec3)>> {
        self.remember(t, states);
        let d = self.d;
        (0..states.len())
            .map(|i| {
                states[i]?;
                let received = !self.dropout[i].step(k).chance(d.dropout_prob);
                if received && let Some((pos, vel)) = self.delayed(i, t) {
                    let mut pos = pos;
                    let mut vel = vel;
                    if d.position_noise_m > 0.0 {
                        let z = self.position[i].step(k).gaussian3();
                        pos += Vec3::from_array(z) * d.position_noise_m;
                    }
                    if d.velocity_noise_mps > 0.0 {
                        let z = self.velocity[i].step(k).gaussian3();
                        vel += Vec3::from_array(z) * d.velocity_noise_mps;
                    }
                    self.last[i] = Some(Update { t, pos, vel });
                }
                let u = self.last[i]?;
                let age = t - u.t;
                if d.stale_after_s.is_some_and(|s| age > s + 1e-9) {
                    return None;
                }
                Some((u.pos + u.vel * age, u.vel))
            })
            .collect()
    }

    /// Keeps the states of this step and as many earlier ones as the latency reaches.
    fn remember(&mut self, t: Real, states: &[Option<(Vec3, Vec3)>]) {
        if self.d.latency_s <= 0.0 {
            self.history.clear();
        }
        self.history.push_back(Sample {
            t,
            states: states.to_vec(),
        });
        let oldest = t - self.d.latency_s;
        while self.history.len() > 2 && self.history[1].t <= oldest + 1e-9 {
            self.history.pop_front();
        }
    }

    /// UAV `i`'s true state `latency_s` before `t`: linear between the two samples around
    /// that time, straight back from the first sample before it; `None` if the UAV was not in
    /// the air then.
    fn delayed(&self, i: usize, t: Real) -> Option<(Vec3, Vec3)> {
        let at = t - self.d.latency_s;
        let first = self.history.front()?;
        let (p0, v0) = first.states[i]?;
        if at <= first.t + 1e-9 || self.history.len() == 1 {
            return Some((p0 + v0 * (at - first.t).min(0.0), v0));
        }
        let later = self.history.iter().position(|s| s.t >= at - 1e-9)?;
        let (a, b) = (&self.history[later.saturating_sub(1)], &self.history[later]);
        let (pb, vb) = b.states[i]?;
        let Some((pa, va)) = a.states[i] else {
            return Some((pb, vb));
        };
        let span = b.t - a.t;
        if span <= 0.0 {
            return Some((pb, vb));
        }
        let f = ((at - a.t) / span).clamp(0.0, 1.0);
        Some((pa + (pb - pa) * f, va + (vb - va) * f))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ids(n: usize) -> Vec<String> {
        (0..n).map(|i| format!("U{i}")).collect()
    }

    /// A UAV flying east at 10 m/s from the origin, sampled at steps of 1 s.
    fn truth(t: Real) -> Vec<Option<(Vec3, Vec3)>> {
        vec![Some((
            Vec3::new(10.0 * t, 0.0, 100.0),
            Vec3::new(10.0, 0.0, 0.0),
        ))]
    }

    #[test]
    fn a_perfect_sensor_shows_the_truth() {
        let mut s = Sensor::new(&Disturbance::default(), 1, &ids(1));
        for k in 0..5 {
            let t = k as Real;
            assert_eq!(s.observe(k, t, &truth(t)), truth(t));
        }
        let gone = [None];
        assert_eq!(s.observe(5, 5.0, &gone), vec![None]);
    }

    #[test]
    fn latency_shows_the_past_and_extrapolates_before_the_start() {
        let d = Disturbance {
            latency_s: 2.5,
            ..Disturbance::default()
        };
        let mut s = Sensor::new(&d, 1, &ids(1));
        let first = s.observe(0, 0.0, &truth(0.0))[0].unwrap();
        assert!((first.0.x - -25.0).abs() < 1e-9, "{first:?}");
        for k in 1..10 {
            let t = k as Real;
            let (p, _) = s.observe(k, t, &truth(t))[0].unwrap();
            assert!((p.x - 10.0 * (t - 2.5)).abs() < 1e-9, "t {t}: {p:?}");
        }
        assert!(s.history.len() <= 4);
    }

    #[test]
    fn dropouts_coast_and_go_stale() {
        let d = Disturbance {
            dropout_prob: 1.0,
            ..Disturbance::default()
        };
        // Never received: never in the picture.
        let mut s = Sensor::new(&d, 1, &ids(1));
        assert_eq!(s.observe(0, 0.0, &truth(0.0)), vec![None]);
        // Received once, then coasting at the last velocity until stale.
        let mut s = Sensor::new(
            &Disturbance {
                dropout_prob: 0.0,
                stale_after_s: Some(3.0),
                ..d
            },
            1,
            &ids(1),
        );
        s.observe(0, 0.0, &truth(0.0));
        s.d.dropout_prob = 1.0;
        let turned = |t: Real| vec![Some((Vec3::new(10.0 * t, 50.0, 100.0), Vec3::ZERO))];
        for k in 1..=3 {
            let t = k as Real;
            let (p, v) = s.observe(k, t, &turned(t))[0].unwrap();
            assert_eq!(
                (p, v),
                (Vec3::new(10.0 * t, 0.0, 100.0), Vec3::new(10.0, 0.0, 0.0))
            );
        }
        assert_eq!(s.observe(4, 4.0, &turned(4.0)), vec![None]);
    }

    #[test]
    fn noise_and_dropouts_follow_their_settings_and_seed() {
        let d = Disturbance {
            position_noise_m: 5.0,
            velocity_noise_mps: 1.0,
            dropout_prob: 0.3,
            ..Disturbance::default()
        };
        let run = |seed| {
            let mut s = Sensor::new(&d, seed, &ids(1));
            // Without a stale time a track, once heard, stays: only the first steps may
            // be empty.
            (0..2000)
                .filter_map(|k| s.observe(k, k as Real, &truth(k as Real))[0])
                .collect::<Vec<_>>()
        };
        let a = run(1);
        assert_eq!(a, run(1));
        assert_ne!(a, run(2));
        // Updates that arrived differ from the truth by the noise; coasted ones repeat a
        // noisy update's velocity.
        let errors: Vec<Real> = a.iter().map(|(p, _)| p.y).filter(|&y| y != 0.0).collect();
        let sd = (errors.iter().map(|e| e * e).sum::<Real>() / errors.len() as Real).sqrt();
        assert!(sd > 4.0 && sd < 7.0, "{sd}");
        let repeats = a.windows(2).filter(|w| w[0].1 == w[1].1).count();
        let share = repeats as Real / (a.len() - 1) as Real;
        assert!((share - 0.3).abs() < 0.05, "{share}");
    }
}
