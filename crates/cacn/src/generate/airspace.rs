//! Random airspace at a traffic density.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::spacing::SpacedPoints;
use super::{scenario, spec};
use crate::math::{Real, Vec3};
use crate::params::Params;
use crate::scenario::{Scenario, UavSpec};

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
/// separations apart (drawn again until they are), as in [`random_circle`](super::random_circle).
///
/// A square too dense to hold `n` such starts yields fewer UAVs after max(100 000, 20n + 1000)
/// draws; check `uavs.len()` when the density is above about 200 per km².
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
    let mut starts = SpacedPoints::new(min_gap);
    let mut tries = 0;
    while uavs.len() < o.n && tries < (20 * o.n + 1000).max(100_000) {
        tries += 1;
        let x = if half > 0.0 {
            rng.random_range(-half..half)
        } else {
            0.0
        };
        let y = if half > 0.0 {
            rng.random_range(-half..half)
        } else {
            0.0
        };
        let z = if hi > lo {
            rng.random_range(lo..hi)
        } else {
            lo
        };
        let heading: Real = rng.random_range(0.0..std::f64::consts::TAU);
        let start = Vec3::new(x, y, z);
        if !starts.is_clear(start) {
            continue;
        }
        starts.insert(start);
        let goal = start + Vec3::new(heading.cos(), heading.sin(), 0.0) * o.route_m;
        uavs.push(spec(format!("UAV{}", uavs.len() + 1), start, goal));
    }
    scenario(
        format!(
            "random-airspace-n{}-d{}-s{}",
            o.n, o.density_per_km2, o.seed
        ),
        uavs,
    )
}
