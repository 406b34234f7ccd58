//! The flight model of a track (eq. 1-3, 19): constant speed, heading and pitch; the pitch
//! bound and the pitch-rate limit; straight routes from start to goal; a floor and a ceiling.
//! The same model is the simulator's truth (`sim::Uav` wraps one) and, in the picture, the
//! prediction of what a track will fly: a resolver re-plans a track's step with it to see
//! where a command takes it.
//!
//! Resolution only ever changes a UAV's pitch (a flight-level change, spec §1): heading and
//! speed magnitude stay, so the horizontal speed `v cos φ` drops while climbing or descending,
//! which is where the extra flight time of the paper's Fig. 7 comes from.

use super::command::{Mode, Sense, VerticalCommand};
use crate::math::{Real, Vec3, horizontal};
use crate::params::Params;

/// The kinematic state of one UAV, its route and its intent (mode and command in force).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flight {
    /// Position (m).
    pub pos: Vec3,
    /// Speed magnitude |v| (m/s), constant.
    pub speed: Real,
    /// Heading θ (rad), counter-clockwise from +x (east).
    pub heading: Real,
    /// Pitch φ (rad), positive up: the pitch planned for the coming step.
    pub pitch: Real,
    /// The pitch flown during the last step: the pitch-rate limit of eq. 19 is measured from
    /// it, however often the coming step is re-planned.
    pub pitch_flown: Real,
    /// A track (rad) flown instead of the heading to the goal while avoiding; only the
    /// horizontal baselines (`mvp3d`) set it, the paper's method changes flight level only.
    pub track_override: Option<Real>,
    /// Route start (m).
    pub start: Vec3,
    /// Route goal (m).
    pub goal: Vec3,
    /// What it is doing.
    pub mode: Mode,
    /// The resolution command in force (in `Avoid` and `Return`).
    pub command: Option<VerticalCommand>,
    /// Sense reversals of the current encounter: commands whose sense differs from the one in
    /// force, since the UAV last left its route. Back on the route, it starts again from 0.
    pub reversals: u32,
}

impl Flight {
    /// A UAV at the start of its route, heading and pitched toward its goal (eq. 1), the
    /// pitch clamped to the bound (eq. 2).
    pub fn new(start: Vec3, goal: Vec3, speed: Real, params: &Params) -> Self {
        let d = goal - start;
        let heading = d.y.atan2(d.x);
        let pitch =
            d.z.atan2(horizontal(d).length())
                .clamp(-params.pitch_max_rad, params.pitch_max_rad);
        Self::cruising(start, speed, heading, pitch, start, goal)
    }

    /// A flight in cruise at `pos` with this speed and attitude, on the route `start` to
    /// `goal`: what every constructor ends in.
    fn cruising(
        pos: Vec3,
        speed: Real,
        heading: Real,
        pitch: Real,
        start: Vec3,
        goal: Vec3,
    ) -> Self {
        Self {
            pos,
            speed,
            heading,
            pitch,
            pitch_flown: pitch,
            track_override: None,
            start,
            goal,
            mode: Mode::Cruise,
            command: None,
            reversals: 0,
        }
    }

    /// Velocity from speed, heading and pitch (eq. 1); zero once arrived.
    pub fn velocity(&self) -> Vec3 {
        if self.mode == Mode::Arrived {
            return Vec3::ZERO;
        }
        velocity_of(self.speed, self.heading, self.pitch)
    }

    /// Seconds until the planned vertical motion stops at the commanded level (avoiding) or at
    /// the route (returning); infinite in straight flight.
    pub fn time_to_level(&self) -> Real {
        self.time_to_level_at(self.velocity().z)
    }

    /// [`Flight::time_to_level`] for a known vertical speed `vz` (saves recomputing the velocity).
    pub fn time_to_level_at(&self, vz: Real) -> Real {
        let level = match (self.mode, self.command) {
            (Mode::Avoid, Some(c)) => c.target_z,
            (Mode::Return, Some(_)) => self.route_altitude_at(self.pos),
            _ => return Real::INFINITY,
        };
        let dz = level - self.pos.z;
        if vz.abs() < 1e-9 {
            0.0
        } else if dz * vz <= 0.0 {
            Real::INFINITY
        } else {
            dz / vz
        }
    }

    /// Whether the UAV is still in the airspace.
    pub fn is_active(&self) -> bool {
        self.mode != Mode::Arrived
    }

    /// Length of the straight route (m).
    pub fn route_length(&self) -> Real {
        (self.goal - self.start).length()
    }

    /// The route's altitude at the along-track position of `p`: the straight line from start
    /// to goal, parametrised by horizontal progress.
    pub fn route_altitude_at(&self, p: Vec3) -> Real {
        let d = horizontal(self.goal - self.start);
        let len2 = d.length_squared();
        if len2 <= 0.0 {
            return self.goal.z;
        }
        let f = (horizontal(p - self.start).dot(d) / len2).clamp(0.0, 1.0);
        self.start.z + f * (self.goal.z - self.start.z)
    }

    /// Sets heading and pitch for the coming step from the mode (nominal guidance, the
    /// command, or the return), within the pitch bound, the pitch-rate limit, the floor and the
    /// ceiling. Switches `Return` to `Cruise` once the route's altitude is regained.
    ///
    /// Reads of `params` only what [`model_key`] holds: a path kept for resuming
    /// (`resolve::cn::verify::PathMemory`) is trusted while that key is unchanged.
    pub fn plan_step(&mut self, params: &Params) {
        if self.mode == Mode::Arrived {
            return;
        }
        let to_goal = self.goal - self.pos;
        let dist_h = horizontal(to_goal).length();
        if self.mode != Mode::Avoid {
            self.track_override = None;
        }
        if let Some(track) = self.track_override {
            self.heading = track;
        } else if dist_h > 1e-9 {
            self.heading = to_goal.y.atan2(to_goal.x);
        }
        let dt = params.step_s;
        let desired_vz = match (self.mode, self.command) {
            (Mode::Avoid, Some(cmd)) => approach_rate(
                cmd.target_z - self.pos.z,
                cmd.rate_mps,
                dt,
                self.braking(params),
            ),
            (Mode::Return, Some(cmd)) => {
                let err = self.route_altitude_at(self.pos) - self.pos.z;
                if err.abs() < 1e-6 {
                    self.mode = Mode::Cruise;
                    self.command = None;
                    self.reversals = 0;
                    self.nominal_vz(to_goal, dist_h)
                } else {
                    self.route_slope_vz()
                        + approach_rate(
                            err,
                            self.return_rate(cmd, err, dist_h),
                            dt,
                            self.braking(params),
                        )
                }
            }
            _ => self.nominal_vz(to_goal, dist_h),
        };
        // Slow enough near the floor and the ceiling to level off on them within the
        // pitch-rate limit (eq. 19): the band is never overshot, so pitch_for's last resort
        // (the band before the rate limit) stays unused.
        let braking = self.braking(params) * params.pitch_max_rad.cos();
        let desired_vz = desired_vz.clamp(
            -discrete_stop_rate(self.pos.z - params.min_altitude_m, dt, braking),
            discrete_stop_rate(params.max_altitude_m - self.pos.z, dt, braking),
        );
        // The vehicle's climb-rate limit, where one is set (a multirotor's, an aircraft's).
        let desired_vz = match params.vz_max_mps {
            Some(m) => desired_vz.clamp(-m, m),
            None => desired_vz,
        };
        let pitch = self.pitch_for(desired_vz, params);
        self.pitch = pitch;
    }

    /// The pitch that yields vertical speed `vz` (eq. 1 inverted), bounded by eq. 2, by the
    /// pitch-rate limit of eq. 19 and by the floor and ceiling.
    pub fn pitch_for(&self, vz: Real, params: &Params) -> Real {
        let max = params.pitch_max_rad;
        let mut pitch = asin_or_zero((vz / self.speed).clamp(-1.0, 1.0)).clamp(-max, max);
        let dp = params.pitch_step_max();
        pitch = pitch.clamp(self.pitch_flown - dp, self.pitch_flown + dp);
        // Floor and ceiling take precedence over the rate limit: never leave the band.
        let dt = params.step_s;
        let z_next = self.pos.z + self.speed * sin_or_zero(pitch) * dt;
        if z_next < params.min_altitude_m {
            let vz_max_down = (params.min_altitude_m - self.pos.z) / dt;
            pitch = (vz_max_down / self.speed)
                .clamp(-1.0, 1.0)
                .asin()
                .clamp(-max, max);
        } else if z_next > params.max_altitude_m {
            let vz_max_up = (params.max_altitude_m - self.pos.z) / dt;
            pitch = (vz_max_up / self.speed)
                .clamp(-1.0, 1.0)
                .asin()
                .clamp(-max, max);
        }
        pitch
    }

    /// The vertical speed of the return: the manoeuvre's own rate (Table 2 climbs back as it
    /// descended), but at least a tenth of the speed (Table 2's 0.85 m/s at 10 m/s) and fast
    /// enough to regain the route before the goal, so a UAV whose last command was a hold
    /// (rate near zero) does not drift back for ever.
    fn return_rate(&self, cmd: VerticalCommand, err: Real, dist_h: Real) -> Real {
        let v_h = (self.speed * self.pitch.cos()).max(1e-9);
        let to_goal = (dist_h / v_h).max(1e-9);
        cmd.rate_mps
            .max(0.1 * self.speed)
            .max(2.0 * err.abs() / to_goal)
    }

    /// The vertical deceleration the pitch-rate limit allows (m/s²), v·Δφ_max. (Within the
    /// pitch bound ż = v·sin φ changes by at least v·cos φ_max·Δφ per step: the guard of the
    /// floor and ceiling uses that.)
    fn braking(&self, params: &Params) -> Real {
        self.speed * params.pitch_rate_max_rad_s
    }

    /// Nominal guidance: straight at the goal in 3D.
    fn nominal_vz(&self, to_goal: Vec3, dist_h: Real) -> Real {
        // A level route (most of them) needs no libm: atan2(±0, x) = ±0 = sin(±0) for x ≥ +0,
        // and `dist_h`, a length, is never −0.
        if to_goal.z == 0.0 && dist_h >= 0.0 {
            return self.speed * to_goal.z;
        }
        let pitch = to_goal.z.atan2(dist_h);
        self.speed * pitch.sin()
    }

    /// Vertical speed that keeps to the route's slope at the current horizontal speed.
    fn route_slope_vz(&self) -> Real {
        let d = self.goal - self.start;
        let len_h = horizontal(d).length();
        if len_h <= 0.0 {
            return 0.0;
        }
        self.speed * self.pitch.cos() * d.z / len_h
    }
}

/// asin(x), without the libm call at ±0, where it is ±0 exactly: level flight is most of it.
fn asin_or_zero(x: Real) -> Real {
    if x == 0.0 { x } else { x.asin() }
}

/// sin(x), without the libm call at ±0, where it is ±0 exactly.
fn sin_or_zero(x: Real) -> Real {
    if x == 0.0 { x } else { x.sin() }
}

/// The parameters the flight model reads ([`Flight::plan_step`], [`Flight::pitch_for`] and the
/// arrival of a path flown ahead), bit for bit: two parameter sets with the same key fly every
/// flight the same. Whoever makes the model read another parameter adds it here.
pub fn model_key(params: &Params) -> [u64; 8] {
    [
        params.step_s.to_bits(),
        params.separation_m.to_bits(),
        params.min_altitude_m.to_bits(),
        params.max_altitude_m.to_bits(),
        params.pitch_max_rad.to_bits(),
        params.pitch_rate_max_rad_s.to_bits(),
        u64::from(params.vz_max_mps.is_some()),
        params.vz_max_mps.map_or(0, Real::to_bits),
    ]
}

/// Velocity from speed, heading and pitch (eq. 1).
pub fn velocity_of(speed: Real, heading: Real, pitch: Real) -> Vec3 {
    // Level flight, most of it, skips a sine and cosine: sin(±0) = ±0 and cos(±0) = 1 exactly.
    let (sp, cp) = if pitch == 0.0 {
        (pitch, 1.0)
    } else {
        pitch.sin_cos()
    };
    let (sh, ch) = heading.sin_cos();
    Vec3::new(speed * cp * ch, speed * cp * sh, speed * sp)
}

/// The vertical speed that closes an altitude error `err` at most at `rate`, slow enough to
/// level off in time under the pitch-rate limit (`braking`, the vertical deceleration it
/// allows, m/s²: stopping from ż takes ż²/(2·braking)), and landing on the target exactly
/// instead of overshooting it within the step.
fn approach_rate(err: Real, rate: Real, dt: Real, braking: Real) -> Real {
    err.signum()
        * (err.abs() / dt)
            .min(rate)
            .min((2.0 * braking * err.abs()).sqrt())
}

/// The largest vertical speed toward a wall `room` metres away from which the UAV still
/// levels off on it, the vertical speed falling once per step of `dt` by at most
/// a = braking·dt (the pitch-rate limit of eq. 19).
///
/// Exact for the discrete stop: from ż, the steps cover dt·(ż + (ż − a) + … + (ż − n·a)) with
/// n = ⌊ż/a⌋, more than the continuous ż²/(2·braking). With u = room/(a·dt) and n the largest
/// integer with n(n+1)/2 ≤ u, the speed a·(n/2 + u/(n+1)) followed by decrements of a covers
/// exactly `room` in n + 1 steps; any faster speed overshoots (room/dt when n = 0).
fn discrete_stop_rate(room: Real, dt: Real, braking: Real) -> Real {
    // No bound from an unknown or unlimited pitch rate; none possible from a zero one.
    if braking.is_nan() || braking == Real::INFINITY || braking < 0.0 {
        return Real::INFINITY;
    }
    let room = room.max(0.0);
    let a = braking * dt;
    if a <= 0.0 {
        return 0.0;
    }
    let u = room / (a * dt);
    let n = ((8.0 * u + 1.0).sqrt() - 1.0) / 2.0;
    // Rounding can leave n(n+1)/2 a hair above u at a triangular number: step down then.
    let mut n = n.floor();
    if n * (n + 1.0) / 2.0 > u {
        n -= 1.0;
    }
    let n = n.max(0.0);
    a * (n / 2.0 + u / (n + 1.0))
}

/// What [`Flight::command`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Commanded {
    /// The command equals the one in force (same sense, target within 1 m): kept, nothing
    /// re-planned, so a persisting alert does not inflate the count of manoeuvres.
    Kept,
    /// The command is in force and the step re-planned.
    Flown {
        /// Whether it reverses the sense in force of a UAV still in its encounter (avoiding
        /// or returning).
        reversal: bool,
    },
}

impl Flight {
    /// The flight a host knows only from an observation: position and velocity (speed,
    /// heading and pitch from it, eq. 1 inverted), flying `route`, cruising. A live host with no
    /// flight plan gives the straight leg ahead on the current ground track.
    pub fn observed(pos: Vec3, vel: Vec3, start: Vec3, goal: Vec3) -> Self {
        let speed = vel.length();
        let heading = vel.y.atan2(vel.x);
        let pitch = if speed > 0.0 {
            (vel.z / speed).clamp(-1.0, 1.0).asin()
        } else {
            0.0
        };
        Self::cruising(pos, speed, heading, pitch, start, goal)
    }

    /// Puts the flight on `cmd` and re-plans its step, unless `cmd` is the command in force.
    /// A command of another sense than the one in force, while still in the encounter, is a
    /// reversal; the count restarts against another intruder (an encounter is the pair).
    pub fn command(&mut self, cmd: VerticalCommand, params: &Params) -> Commanded {
        let same = self.mode == Mode::Avoid
            && self
                .command
                .is_some_and(|c| c.sense == cmd.sense && (c.target_z - cmd.target_z).abs() < 1.0);
        if same {
            return Commanded::Kept;
        }
        // The sense in force: the command's while avoiding, the way back while returning.
        let in_force = self.command.and_then(|c| match self.mode {
            Mode::Avoid => Some(c.sense),
            Mode::Return if self.route_altitude_at(self.pos) > self.pos.z => Some(Sense::Climb),
            Mode::Return => Some(Sense::Descend),
            _ => None,
        });
        let mut reversal = false;
        if let Some(c) = self.command
            && in_force.is_some_and(|s| s != cmd.sense)
            && (cmd.target_z - self.pos.z).abs() >= 1.0
        {
            self.reversals = if c.intruder == cmd.intruder {
                self.reversals + 1
            } else {
                0
            };
            reversal = true;
        }
        self.mode = Mode::Avoid;
        self.command = Some(cmd);
        self.plan_step(params);
        Commanded::Flown { reversal }
    }

    /// Holds `track_rad` instead of the heading to the goal while avoiding (the guidance keeps
    /// it until the flight leaves the avoid mode).
    pub fn hold_track(&mut self, track_rad: Real) {
        self.track_override = Some(track_rad);
        self.heading = track_rad;
    }

    /// Starts back to the route's altitude and re-plans the step.
    pub fn start_return(&mut self, params: &Params) {
        self.mode = Mode::Return;
        self.plan_step(params);
    }

    /// Applies a resolver's command (what a host's plant does, and what the picture's
    /// prediction does within a step).
    pub fn apply(&mut self, cmd: &super::Command, params: &Params) -> Commanded {
        match *cmd {
            super::Command::Vertical(c) => self.command(c, params),
            super::Command::Track { track_rad } => {
                self.hold_track(track_rad);
                Commanded::Flown { reversal: false }
            }
            super::Command::Return => {
                self.start_return(params);
                Commanded::Flown { reversal: false }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Flying the bound step by step, the vertical speed falling by a = braking·dt each step
    /// (never below the bound of the room left), ends on the wall, never past it, from any
    /// room; and a speed a little above the bound cannot stop in time.
    #[test]
    fn the_discrete_stop_lands_on_the_wall() {
        for (dt, braking) in [(1.0, 1.0), (1.0, 0.6), (0.5, 3.0), (0.1, 0.2)] {
            let a = braking * dt;
            for k in 0..400 {
                let room0 = 0.037 * k as Real * (1.0 + a);
                let mut room = room0;
                let mut vz = discrete_stop_rate(room, dt, braking);
                for _ in 0..10_000 {
                    if vz <= 1e-12 {
                        break;
                    }
                    room -= vz * dt;
                    assert!(
                        room >= -1e-9,
                        "overshoot {room} from {room0} (dt {dt}, b {braking})"
                    );
                    vz = (vz - a).max(0.0).min(discrete_stop_rate(room, dt, braking));
                }
                assert!(
                    room.abs() < 1e-6,
                    "stopped {room} short of the wall from {room0}"
                );
                // Faster than the bound by 1 %: decrements of a overshoot.
                let mut room = room0;
                let mut vz = discrete_stop_rate(room0, dt, braking) * 1.01;
                while vz > 0.0 {
                    room -= vz * dt;
                    vz -= a;
                }
                assert!(room0 == 0.0 || room < 0.0, "{room0}: {room}");
            }
        }
        assert_eq!(discrete_stop_rate(5.0, 1.0, 0.0), 0.0);
        assert_eq!(discrete_stop_rate(5.0, 1.0, Real::INFINITY), Real::INFINITY);
        assert_eq!(discrete_stop_rate(5.0, 1.0, Real::NAN), Real::INFINITY);
        assert_eq!(discrete_stop_rate(-3.0, 1.0, 1.0), 0.0);
    }
}
