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

/// Options of random airspace at a given traffic density (spec §9, for density sweeps).
#[derive(Debug, Clone, PartialEq)]
pub struct RandomAirspace {
    /// Number of UAVs.
    pub n: usize,
    /// Traffic density: UAVs per km² of the square the starts are drawn in; the square's side
    /// is √(n / density) km.
    pub density_per_km2: Real,
    /// Length of every straight route (m); routes are level, so this is also the 3D length.
    pub route_m: Real,
    /// Altitude band [low, high] of the starts (m); each UAV keeps its altitude.
    pub altitude_m: (Real, Real),
    /// Seed.
    pub seed: u64,
}

impl Default for RandomAirspace {
    fn default() -> Self {
        Self {
            n: 24,
            density_per_km2: 10.0,
            route_m: 2000.0,
            altitude_m: (500.0, 800.0),
            seed: 1,
        }
    }
}

impl RandomAirspace {
    /// Side of the square of starts (m): √(n / density) km.
    pub fn side_m(&self) -> Real {
        if self.density_per_km2 > 0.0 {
            1000.0 * (self.n as Real / self.density_per_km2).sqrt()
        } else {
            0.0
        }
    }
}

/// Random airspace at a density (spec §9): `n` UAVs start uniformly at random in a square of
/// √(n / density) km side centred on the origin, at random altitudes of the band, each on a
/// level straight route of `route_m` in a uniformly random heading. Starts are at least 1.5
/// separations apart (drawn again until they are), as in [`random_circle`].
///
/// A square too dense to hold `n` such starts yields fewer UAVs after 100 000 draws; check
/// `uavs.len()` when the density is above about 200 per km².
///
/// # Examples
/// ```
/// use cacn::generate::{RandomAirspace, random_airspace};
/// let s = random_airspace(&RandomAirspace { n: 30, density_per_km2: 20.0, ..Default::default() });
/// assert_eq!(s.uavs.len(), 30);
/// let route = s.uavs[0].goal - s.uavs[0].start;
/// assert!((route.length() - 2000.0).abs() < 1e-9 && route.z == 0.0);
/// ```
pub fn random_airspace(o: &RandomAirspace) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
    rng.set_stream(0x6169_7273_7061_6365);
    let params = Params::default();
    let min_gap = params.separation_m * 1.5;
    let half = o.side_m() / 2.0;
    let (lo, hi) = o.altitude_m;
    let mut uavs: Vec<UavSpec> = Vec::with_capacity(o.n);
    let mut tries = 0;
    while uavs.len() < o.n && tries < 100_000 {
        tries += 1;
        let x = if half > 0.0 { rng.random_range(-half..half) } else { 0.0 };
        let y = if half > 0.0 { rng.random_range(-half..half) } else { 0.0 };
        let z = if hi > lo { rng.random_range(lo..hi) } else { lo };
        let heading: Real = rng.random_range(0.0..std::f64::consts::TAU);
        let start = Vec3::new(x, y, z);
        if uavs.iter().any(|u| (u.start - start).length() < min_gap) {
            continue;
        }
        let goal = start + Vec3::new(heading.cos(), heading.sin(), 0.0) * o.route_m;
        uavs.push(spec(format!("UAV{}", uavs.len() + 1), start, goal));
    }
    scenario(
        format!("random-airspace-n{}-d{}-s{}", o.n, o.density_per_km2, o.seed),
        uavs,
    )
}
