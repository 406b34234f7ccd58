//! Scenario generators for the standard encounter families, seeded and reproducible.
//!
//! Distances in metres, at UAV scale: the defaults put every conflict a few hundred metres
//! to a kilometre from the start, so alerts come after the first T_TA seconds of flight.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::math::{Real, Vec3};
use crate::params::Params;
use crate::scenario::{Scenario, UavSpec};

fn spec(id: String, start: Vec3, goal: Vec3) -> UavSpec {
    UavSpec {
        id,
        start,
        goal,
        speed_mps: None,
    }
}

fn scenario(name: String, uavs: Vec<UavSpec>) -> Scenario {
    Scenario {
        name: Some(name),
        params: Params::default(),
        uavs,
    }
}

/// Options of the paper's random encounters (spec §9).
#[derive(Debug, Clone, PartialEq)]
pub struct RandomCircle {
    /// Number of UAVs.
    pub n: usize,
    /// Radius of the start circle (m).
    pub radius_m: Real,
    /// Altitude band [low, high] of starts and goals (m).
    pub altitude_m: (Real, Real),
    /// Largest perturbation of a goal from the point opposite its start, as an angle on the
    /// circle (rad).
    pub goal_jitter_rad: Real,
    /// Seed.
    pub seed: u64,
}

impl Default for RandomCircle {
    fn default() -> Self {
        Self {
            n: 24,
            radius_m: 1000.0,
            altitude_m: (90.0, 110.0),
            goal_jitter_rad: 0.35,
            seed: 1,
        }
    }
}

/// The paper's random encounters (section 4.2, spec §9): UAVs start at random on a circle and
/// fly to perturbed opposite points, within an altitude band; starts are at least one
/// separation apart (drawn again until they are).
pub fn random_circle(o: &RandomCircle) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
    rng.set_stream(0x7363_656e_6172_696f);
    let params = Params::default();
    let min_gap = params.separation_m * 1.5;
    let (lo, hi) = o.altitude_m;
    let mut uavs: Vec<UavSpec> = Vec::with_capacity(o.n);
    let mut tries = 0;
    while uavs.len() < o.n && tries < 100_000 {
        tries += 1;
        let a: Real = rng.random_range(0.0..std::f64::consts::TAU);
        let z0 = if hi > lo { rng.random_range(lo..hi) } else { lo };
        let start = Vec3::new(o.radius_m * a.cos(), o.radius_m * a.sin(), z0);
        if uavs.iter().any(|u| (u.start - start).length() < min_gap) {
            continue;
        }
        let jitter = if o.goal_jitter_rad > 0.0 {
            rng.random_range(-o.goal_jitter_rad..o.goal_jitter_rad)
        } else {
            0.0
        };
        let b = a + std::f64::consts::PI + jitter;
        let z1 = if hi > lo { rng.random_range(lo..hi) } else { lo };
        let goal = Vec3::new(o.radius_m * b.cos(), o.radius_m * b.sin(), z1);
        uavs.push(spec(format!("UAV{}", uavs.len() + 1), start, goal));
    }
    scenario(format!("random-circle-n{}-s{}", o.n, o.seed), uavs)
}

/// N UAVs evenly spaced on a circle of `radius_m` at one altitude, each flying to the point
/// opposite: the "super conflict", every pair meeting at the centre at once.
pub fn circle(n: usize, radius_m: Real, altitude_m: Real) -> Scenario {
    let uavs = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as Real / n as Real;
            let start = Vec3::new(radius_m * a.cos(), radius_m * a.sin(), altitude_m);
            let goal = Vec3::new(-start.x, -start.y, altitude_m);
            spec(format!("UAV{}", i + 1), start, goal)
        })
        .collect();
    scenario(format!("circle-n{n}"), uavs)
}

/// Two UAVs meeting head-on at the same altitude, with a lateral offset (m).
pub fn head_on(distance_m: Real, offset_m: Real, altitude_m: Real) -> Scenario {
    let h = distance_m / 2.0;
    scenario(
        "head-on".into(),
        vec![
            spec("A".into(), Vec3::new(-h, 0.0, altitude_m), Vec3::new(h, 0.0, altitude_m)),
            spec(
                "B".into(),
                Vec3::new(h, offset_m, altitude_m),
                Vec3::new(-h, offset_m, altitude_m),
            ),
        ],
    )
}

/// Two UAVs whose routes cross at `angle_rad` at the origin, both reaching it after
/// `distance_m`.
pub fn crossing(distance_m: Real, angle_rad: Real, altitude_m: Real) -> Scenario {
    let d = Vec3::new(angle_rad.cos(), angle_rad.sin(), 0.0);
    let z = Vec3::new(0.0, 0.0, altitude_m);
    scenario(
        "crossing".into(),
        vec![
            spec(
                "A".into(),
                Vec3::new(-distance_m, 0.0, altitude_m),
                Vec3::new(distance_m, 0.0, altitude_m),
            ),
            spec("B".into(), z - d * distance_m, z + d * distance_m),
        ],
    )
}

/// A faster UAV overtaking a slower one on the same track.
pub fn overtake(gap_m: Real, slow_mps: Real, fast_mps: Real, altitude_m: Real) -> Scenario {
    let mut s = scenario(
        "overtake".into(),
        vec![
            spec(
                "SLOW".into(),
                Vec3::new(gap_m, 0.0, altitude_m),
                Vec3::new(gap_m + 3000.0, 0.0, altitude_m),
            ),
            spec(
                "FAST".into(),
                Vec3::new(0.0, 0.0, altitude_m),
                Vec3::new(gap_m + 3000.0 + 500.0, 0.0, altitude_m),
            ),
        ],
    );
    s.uavs[0].speed_mps = Some(slow_mps);
    s.uavs[1].speed_mps = Some(fast_mps);
    s
}

/// A UAV climbing through the level of another that crosses its track.
pub fn climb_through(distance_m: Real, level_m: Real, climb_m: Real) -> Scenario {
    scenario(
        "climb-through".into(),
        vec![
            spec(
                "LEVEL".into(),
                Vec3::new(-distance_m, 0.0, level_m),
                Vec3::new(distance_m, 0.0, level_m),
            ),
            spec(
                "CLIMBER".into(),
                Vec3::new(0.0, -distance_m, level_m - climb_m / 2.0),
                Vec3::new(0.0, distance_m, level_m + climb_m / 2.0),
            ),
        ],
    )
}
