//! UAVs on a circle: evenly spaced swapping places (the super conflict) and the paper's
//! random encounters.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::spacing::SpacedPoints;
use super::{scenario, spec};
use crate::math::{Real, Vec3};
use crate::params::Params;
use crate::scenario::{Scenario, UavSpec};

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

/// Options of [`circle`].
#[derive(Debug, Clone, PartialEq)]
pub struct Circle {
    /// Number of UAVs. Default 8.
    pub n: usize,
    /// Radius of the circle (m). Default 1000 m.
    pub radius_m: Real,
    /// Altitude of all (m). Default 100 m.
    pub altitude_m: Real,
}

impl Default for Circle {
    fn default() -> Self {
        Self {
            n: 8,
            radius_m: 1000.0,
            altitude_m: 100.0,
        }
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
            altitude_m: (500.0, 800.0),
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
    let (mut starts, mut goals) = (SpacedPoints::new(min_gap), SpacedPoints::new(min_gap));
    let mut tries = 0;
    while uavs.len() < o.n && tries < 100_000 {
        tries += 1;
        let a: Real = rng.random_range(0.0..std::f64::consts::TAU);
        let z0 = if hi > lo {
            rng.random_range(lo..hi)
        } else {
            lo
        };
        let start = Vec3::new(o.radius_m * a.cos(), o.radius_m * a.sin(), z0);
        if !starts.is_clear(start) {
            continue;
        }
        // More than half a turn either way only wraps around (and a huge value would overflow
        // the draw's range).
        let max_jitter = o.goal_jitter_rad.min(std::f64::consts::PI);
        let jitter = if max_jitter > 0.0 {
            rng.random_range(-max_jitter..max_jitter)
        } else {
            0.0
        };
        let b = a + std::f64::consts::PI + jitter;
        let z1 = if hi > lo {
            rng.random_range(lo..hi)
        } else {
            lo
        };
        let goal = Vec3::new(o.radius_m * b.cos(), o.radius_m * b.sin(), z1);
        // Goals as far apart horizontally as starts are in 3D: two UAVs bound for one spot at
        // different altitudes would have to swap levels over it.
        let goal_h = Vec3::new(goal.x, goal.y, 0.0);
        if !goals.is_clear(goal_h) {
            continue;
        }
        starts.insert(start);
        goals.insert(goal_h);
        uavs.push(spec(format!("UAV{}", uavs.len() + 1), start, goal));
    }
    scenario(format!("random-circle-n{}-s{}", o.n, o.seed), uavs)
}
