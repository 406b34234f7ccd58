//! The airspace picture: what every algorithm sees, and what it says back.
//!
//! Detection, the threat network, key-node selection, sense choice and every resolver read a
//! [`Picture`] — per track its position, velocity, intent where known (mode, command in force,
//! route) and whether it is cooperative — and answer with [`Command`]s. None of them sees a
//! host's truth: the simulator fills the picture through a sensor and applies the commands
//! through a plant, a live service fills it from telemetry and sends the commands out.
//!
//! Within one decision a command also updates the picture (the commanded track re-plans its
//! step with the [`Flight`] model, eq. 19), so the next choice of the same step sees it: the
//! picture a decision ends with is the predicted one.
//!
//! # Examples
//! ```
//! use cacn_core::math::Vec3;
//! use cacn_core::picture::{Intent, Picture, Route, Track, TrackId};
//! let mut picture = Picture::new(0.0);
//! let east = Route { start: Vec3::new(0.0, 0.0, 100.0), goal: Vec3::new(2000.0, 0.0, 100.0) };
//! let a = picture.push(
//!     Track::new(TrackId(7), Vec3::new(0.0, 0.0, 100.0), Vec3::new(10.0, 0.0, 0.0))
//!         .with_intent(Intent::cruise(east)),
//! );
//! let b = picture.push(
//!     Track::new(TrackId(9), Vec3::new(900.0, 0.0, 100.0), Vec3::new(-10.0, 0.0, 0.0))
//!         .non_cooperative(),
//! );
//! assert_eq!((a, b), (0, 1));
//! assert!(picture.is_cooperative(a) && !picture.is_cooperative(b));
//! assert_eq!(picture.id(b), TrackId(9));
//! ```

mod command;
mod event;
mod flight;
mod traffic;

pub use command::{Command, Mode, Sense, VerticalCommand};
pub use event::{Event, EventKind};
pub use flight::{Commanded, Flight, model_key, velocity_of};
pub use traffic::Traffic;

use crate::math::{Real, Vec3};

/// A track's identity, stable from one picture to the next (the simulator: the UAV's slot in
/// its fleet; a live service: the vehicle's system id). Indices into a picture are per picture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TrackId(pub u32);

/// A straight route leg; its altitude along the track is the level a return goes back to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Route {
    /// Start of the leg (m).
    pub start: Vec3,
    /// End of the leg (m).
    pub goal: Vec3,
}

/// What a cooperative track is doing, as far as its host knows: its route, its mode and the
/// command in force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intent {
    /// The route flown (and returned to).
    pub route: Route,
    /// Cruise, avoid or return.
    pub mode: Mode,
    /// The resolution command in force (avoiding), or last in force (returning).
    pub command: Option<VerticalCommand>,
    /// Sense reversals of the encounter so far ([`Flight::reversals`]): a host that drops
    /// them would let every decision reverse again, past the one reversal allowed.
    pub reversals: u32,
}

impl Intent {
    /// Flying its route.
    pub fn cruise(route: Route) -> Self {
        Self {
            route,
            mode: Mode::Cruise,
            command: None,
            reversals: 0,
        }
    }

    /// Flying the resolution command `command`.
    pub fn avoiding(route: Route, command: VerticalCommand) -> Self {
        Self {
            route,
            mode: Mode::Avoid,
            command: Some(command),
            reversals: 0,
        }
    }

    /// On its way back to the route after `command`.
    pub fn returning(route: Route, command: VerticalCommand) -> Self {
        Self {
            route,
            mode: Mode::Return,
            command: Some(command),
            reversals: 0,
        }
    }

    /// The same intent `reversals` sense reversals into its encounter.
    pub fn with_reversals(mut self, reversals: u32) -> Self {
        self.reversals = reversals;
        self
    }
}

/// One track as a host reports it, before it joins a [`Picture`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Track {
    id: TrackId,
    vel: Vec3,
    flight: Flight,
    cooperative: bool,
}

/// How far ahead the route of a track without a known intent reaches (s at its speed).
const STRAIGHT_AHEAD_S: Real = 3600.0;

impl Track {
    /// A cooperative track at `pos` flying `vel` (m, m/s, local frame), its intent unknown:
    /// it is predicted straight ahead at its present level.
    pub fn new(id: TrackId, pos: Vec3, vel: Vec3) -> Self {
        let ahead = pos + Vec3::new(vel.x, vel.y, 0.0) * STRAIGHT_AHEAD_S;
        Self {
            id,
            vel,
            flight: Flight::observed(pos, vel, pos, ahead),
            cooperative: true,
        }
    }

    /// A track whose full flight state the host knows (the simulator's perfect sensor): the
    /// velocity is the flight's own.
    pub fn of_flight(id: TrackId, flight: Flight) -> Self {
        Self {
            id,
            vel: flight.velocity(),
            flight,
            cooperative: true,
        }
    }

    /// The same track with a known intent.
    pub fn with_intent(mut self, intent: Intent) -> Self {
        self.flight.start = intent.route.start;
        self.flight.goal = intent.route.goal;
        self.flight.mode = intent.mode;
        self.flight.command = intent.command;
        self.flight.reversals = intent.reversals;
        self
    }

    /// The same track with the speed (m/s), heading and pitch (rad) it flies and the pitch it
    /// flew during the last step, where the host knows them apart from the velocity (the
    /// simulator observes after guidance has planned the step; eq. 1 inverted from a velocity
    /// is exact only to the last bits). The pitch-rate limit of eq. 19 is measured from
    /// `pitch_flown_rad`. Without it: all from the observed velocity, the pitch flown its pitch.
    pub fn with_attitude(
        mut self,
        speed_mps: Real,
        heading_rad: Real,
        pitch_rad: Real,
        pitch_flown_rad: Real,
    ) -> Self {
        self.flight.speed = speed_mps;
        self.flight.heading = heading_rad;
        self.flight.pitch = pitch_rad;
        self.flight.pitch_flown = pitch_flown_rad;
        self
    }

    /// The same track as traffic that takes no commands and cannot be a key node.
    pub fn non_cooperative(mut self) -> Self {
        self.cooperative = false;
        self
    }

    /// The track's identity.
    pub fn id(&self) -> TrackId {
        self.id
    }

    /// The flight model the picture predicts the track with.
    pub fn flight(&self) -> &Flight {
        &self.flight
    }
}

/// What a host declares of its picture's errors and of its vehicles' response, for a decision
/// that allows for them ([`crate::params::Harden`]). All zero, the default: the picture is
/// exact and current and commands are followed at once, the paper's assumption.
///
/// A declaration is the host's knowledge of its sensors and vehicles (a sensor's stated
/// accuracy and latency, a pilot's response time), never the truth of one track.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Uncertainty {
    /// σ of the error of each coordinate of a track's position (m).
    pub position_sigma_m: Real,
    /// σ of the error of each component of a track's velocity (m/s).
    pub velocity_sigma_mps: Real,
    /// Age of the tracks (s): each shows its vehicle as it was this long ago.
    pub age_s: Real,
    /// Time from a command to the vehicle starting to follow it (s).
    pub response_s: Real,
}

/// The airspace at one time, as the algorithms see it: one entry per track, by index.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Picture {
    t: Real,
    /// What the host declares of the picture's errors; kept by [`Picture::clear`].
    pub(crate) uncertainty: Uncertainty,
    /// How far (s) the tracks of this picture were already predicted forward for its
    /// declared age (`crate::step::allow_for`); reset by [`Picture::clear`], so a host that
    /// declares once and refills the picture gets every picture predicted again.
    pub(crate) predicted_s: Real,
    /// Positions, velocities and commanded levels, in arrays for detection.
    pub(crate) traffic: Traffic,
    /// Each track's flight model: its intent and how it is predicted to fly the step.
    pub(crate) flights: Vec<Flight>,
    pub(crate) ids: Vec<TrackId>,
    pub(crate) cooperative: Vec<bool>,
}

impl Picture {
    /// An empty picture at time `t_s`.
    pub fn new(t_s: Real) -> Self {
        Self {
            t: t_s,
            ..Self::default()
        }
    }

    /// Declares the picture's errors and the vehicles' response ([`Uncertainty`]); the
    /// declaration stands for every later picture of this value until declared again.
    pub fn declare(&mut self, uncertainty: Uncertainty) {
        self.uncertainty = uncertainty;
    }

    /// What the host declared of the picture's errors (zero unless declared).
    pub fn uncertainty(&self) -> Uncertainty {
        self.uncertainty
    }

    /// Empties the picture for time `t_s`, keeping its buffers (and its declared
    /// [`Uncertainty`]).
    pub fn clear(&mut self, t_s: Real) {
        self.t = t_s;
        self.predicted_s = 0.0;
        self.traffic.pos.clear();
        self.traffic.vel.clear();
        self.traffic.active.clear();
        self.traffic.level_s.clear();
        self.flights.clear();
        self.ids.clear();
        self.cooperative.clear();
    }

    /// Makes room for `n` more tracks, so that filling a picture of a large fleet does not
    /// grow its arrays step by step.
    pub fn reserve(&mut self, n: usize) {
        self.traffic.pos.reserve(n);
        self.traffic.vel.reserve(n);
        self.traffic.active.reserve(n);
        self.traffic.level_s.reserve(n);
        self.flights.reserve(n);
        self.ids.reserve(n);
        self.cooperative.reserve(n);
    }

    /// Adds `track`; returns its index in this picture.
    pub fn push(&mut self, track: Track) -> usize {
        let f = &track.flight;
        self.traffic.pos.push(f.pos);
        self.traffic.vel.push(track.vel);
        self.traffic.active.push(f.is_active());
        self.traffic.level_s.push(f.time_to_level_at(track.vel.z));
        self.flights.push(track.flight);
        self.ids.push(track.id);
        self.cooperative.push(track.cooperative);
        self.flights.len() - 1
    }

    /// The time of the picture (s).
    pub fn t(&self) -> Real {
        self.t
    }

    /// Number of tracks.
    pub fn len(&self) -> usize {
        self.flights.len()
    }

    /// Whether there is no track.
    pub fn is_empty(&self) -> bool {
        self.flights.is_empty()
    }

    /// Positions, velocities and commanded levels of every track.
    pub fn traffic(&self) -> &Traffic {
        &self.traffic
    }

    /// Every track's flight model (intent and prediction), by index.
    pub fn flights(&self) -> &[Flight] {
        &self.flights
    }

    /// The identity of track `k`.
    pub fn id(&self, k: usize) -> TrackId {
        self.ids[k]
    }

    /// Every track's identity, by index.
    pub fn ids(&self) -> &[TrackId] {
        &self.ids
    }

    /// Whether track `k` takes commands (and may be a key node).
    pub fn is_cooperative(&self, k: usize) -> bool {
        self.cooperative[k]
    }
}
