//! Scenario generators for the standard encounter families, seeded and reproducible.
//!
//! Distances in metres, at UAV scale: the defaults put every conflict a few hundred metres
//! to a kilometre from the start, so alerts come after the first T_TA seconds of flight.
//!
//! Each family ([`Family`]) has a function of its own ([`head_on`], [`crossing`], [`overtake`],
//! [`climb_through`], [`circle`], [`random_circle`], [`random_airspace`], [`streams`],
//! [`grid`]) and an options struct whose `Default` holds the documented defaults; [`Generator`]
//! joins them, for `cacn generate FAMILY` and for tests that sweep every family.
//!
//! | family | UAVs | what | defaults |
//! |---|---|---|---|
//! | `head-on` | 2 | opposite directions on one line | 2000 m apart, offset 0 m, 100 m up |
//! | `crossing` | 2 | routes crossing at an angle, both at the crossing together | 1000 m to the crossing, 90°, 100 m |
//! | `overtake` | 2 | a fast UAV behind a slow one on one track | gap 200 m, 5 and 10 m/s, 100 m |
//! | `climb-through` | 2 | a climber crossing a level UAV's track through its level | 1000 m to the crossing, level 100 m, climb 60 m |
//! | `circle` | n = 8 | evenly on a circle, each to the opposite point: the super conflict | radius 1000 m, 100 m |
//! | `random-circle` | n = 24 | the paper's random encounters (section 4.2) | radius 1000 m, 500-800 m, jitter 0.35 rad |
//! | `random-airspace` | n = 24 | random starts and headings at a traffic density | 10 per km², routes 2000 m, 500-800 m |
//! | `streams` | flows × n = 2 × 5 | flows of UAVs in trail crossing at one point | 90° apart, spacing 200 m, 1000 m to the crossing, 100 m |
//! | `grid` | 2n = 2 × 4 | east-bound rows and north-bound columns of a route matrix | spacing 300 m, 500 m lead-in, 100 m |
//!
//! The families live one group to a file (the two-UAV encounters, the circles, random
//! airspace, streams, the grid); this module holds their table, [`Family`] and [`Generator`],
//! which `cacn generate` and the tests read. Their options by name, with their bounds, are
//! [`Generator::with_options`] and [`Generator::generate`] (`options.rs`): the one front door
//! of `cacn generate` and of the Python package's `cacn.generate`.

mod airspace;
mod circles;
mod encounters;
mod grid;
mod options;
mod spacing;
mod streams;

pub use airspace::{RandomAirspace, random_airspace};
pub use circles::{Circle, RandomCircle, circle, random_circle};
pub use encounters::{
    ClimbThrough, Crossing, HeadOn, Overtake, climb_through, crossing, head_on, overtake,
};
pub use grid::{Grid, grid};
pub use options::{OptionError, OptionKind, OptionValue, option_kind};
pub use streams::{Streams, streams};

use crate::math::Vec3;
use crate::params::Params;
use crate::scenario::{Scenario, UavSpec};

fn spec(id: String, start: Vec3, goal: Vec3) -> UavSpec {
    UavSpec {
        id,
        start,
        goal,
        speed_mps: None,
        cooperative: true,
    }
}

fn scenario(name: String, uavs: Vec<UavSpec>) -> Scenario {
    Scenario {
        name: Some(name),
        origin: None,
        params: Params::default(),
        disturbance: Default::default(),
        uavs,
    }
}

/// The standard encounter families of `cacn generate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Family {
    /// Two UAVs head-on ([`head_on`]).
    HeadOn,
    /// Two UAVs crossing at an angle ([`crossing`]).
    Crossing,
    /// A fast UAV overtaking a slow one ([`overtake`]).
    Overtake,
    /// A climber crossing a level UAV's track through its level ([`climb_through`]).
    ClimbThrough,
    /// N UAVs swapping places across a circle: the super conflict ([`circle`]).
    Circle,
    /// The paper's random encounters ([`random_circle`]).
    RandomCircle,
    /// Random airspace at a traffic density ([`random_airspace`]).
    RandomAirspace,
    /// Flows of UAVs in trail crossing at one point ([`streams`]).
    Streams,
    /// A matrix of crossing routes ([`grid`]).
    Grid,
}

impl Family {
    /// Every family, in the order of the documentation.
    pub const ALL: [Family; 9] = [
        Family::HeadOn,
        Family::Crossing,
        Family::Overtake,
        Family::ClimbThrough,
        Family::Circle,
        Family::RandomCircle,
        Family::RandomAirspace,
        Family::Streams,
        Family::Grid,
    ];

    /// The family's name on the command line (`head-on`, `random-circle`…).
    pub const fn name(self) -> &'static str {
        match self {
            Family::HeadOn => "head-on",
            Family::Crossing => "crossing",
            Family::Overtake => "overtake",
            Family::ClimbThrough => "climb-through",
            Family::Circle => "circle",
            Family::RandomCircle => "random-circle",
            Family::RandomAirspace => "random-airspace",
            Family::Streams => "streams",
            Family::Grid => "grid",
        }
    }

    /// Whether the family draws at random (its scenarios depend on the seed).
    pub const fn is_random(self) -> bool {
        matches!(self, Family::RandomCircle | Family::RandomAirspace)
    }
}

impl std::fmt::Display for Family {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Family {
    type Err = String;

    /// A family by its name, case-insensitively; `_` may stand for `-`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let wanted = s.trim().to_ascii_lowercase().replace('_', "-");
        Family::ALL
            .into_iter()
            .find(|f| f.name() == wanted)
            .ok_or_else(|| {
                let names: Vec<&str> = Family::ALL.iter().map(|f| f.name()).collect();
                format!("unknown family {s:?}; known: {}", names.join(", "))
            })
    }
}

/// A family with its options: one value per scenario to generate.
#[derive(Debug, Clone, PartialEq)]
pub enum Generator {
    /// [`head_on`].
    HeadOn(HeadOn),
    /// [`crossing`].
    Crossing(Crossing),
    /// [`overtake`].
    Overtake(Overtake),
    /// [`climb_through`].
    ClimbThrough(ClimbThrough),
    /// [`circle`].
    Circle(Circle),
    /// [`random_circle`].
    RandomCircle(RandomCircle),
    /// [`random_airspace`].
    RandomAirspace(RandomAirspace),
    /// [`streams`].
    Streams(Streams),
    /// [`grid`].
    Grid(Grid),
}

impl Generator {
    /// The family with its default options.
    pub fn default_for(family: Family) -> Self {
        match family {
            Family::HeadOn => Generator::HeadOn(HeadOn::default()),
            Family::Crossing => Generator::Crossing(Crossing::default()),
            Family::Overtake => Generator::Overtake(Overtake::default()),
            Family::ClimbThrough => Generator::ClimbThrough(ClimbThrough::default()),
            Family::Circle => Generator::Circle(Circle::default()),
            Family::RandomCircle => Generator::RandomCircle(RandomCircle::default()),
            Family::RandomAirspace => Generator::RandomAirspace(RandomAirspace::default()),
            Family::Streams => Generator::Streams(Streams::default()),
            Family::Grid => Generator::Grid(Grid::default()),
        }
    }

    /// Which family this is.
    pub fn family(&self) -> Family {
        match self {
            Generator::HeadOn(_) => Family::HeadOn,
            Generator::Crossing(_) => Family::Crossing,
            Generator::Overtake(_) => Family::Overtake,
            Generator::ClimbThrough(_) => Family::ClimbThrough,
            Generator::Circle(_) => Family::Circle,
            Generator::RandomCircle(_) => Family::RandomCircle,
            Generator::RandomAirspace(_) => Family::RandomAirspace,
            Generator::Streams(_) => Family::Streams,
            Generator::Grid(_) => Family::Grid,
        }
    }

    /// The number of UAVs asked for (saturating): what [`Self::build`] places unless a random
    /// family runs out of room.
    pub fn uav_count(&self) -> usize {
        match self {
            Generator::HeadOn(_)
            | Generator::Crossing(_)
            | Generator::Overtake(_)
            | Generator::ClimbThrough(_) => 2,
            Generator::Circle(o) => o.n,
            Generator::RandomCircle(o) => o.n,
            Generator::RandomAirspace(o) => o.n,
            Generator::Streams(o) => o.flows.saturating_mul(o.per_flow),
            Generator::Grid(o) => o.rows.saturating_add(o.cols),
        }
    }

    /// The scenario, with the family's function. Its `params` are the defaults; set
    /// `params.seed` and others on the result.
    pub fn build(&self) -> Scenario {
        match self {
            Generator::HeadOn(o) => head_on(o.distance_m, o.offset_m, o.altitude_m),
            Generator::Crossing(o) => {
                crossing(o.distance_m, o.angle_deg.to_radians(), o.altitude_m)
            }
            Generator::Overtake(o) => overtake(o.gap_m, o.slow_mps, o.fast_mps, o.altitude_m),
            Generator::ClimbThrough(o) => climb_through(o.distance_m, o.level_m, o.climb_m),
            Generator::Circle(o) => circle(o.n, o.radius_m, o.altitude_m),
            Generator::RandomCircle(o) => random_circle(o),
            Generator::RandomAirspace(o) => random_airspace(o),
            Generator::Streams(o) => streams(o),
            Generator::Grid(o) => grid(o),
        }
    }
}
