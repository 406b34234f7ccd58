//! The random numbers of the disturbance models: one ChaCha8 stream per (run seed, model,
//! UAV), addressed by step.
//!
//! A stream's key is SHA-256 of the run's seed, the model's fixed tag and the UAV's id, so:
//! - a model added later, or a model switched on or off, does not shift another's draws;
//! - a UAV's draws do not depend on the other UAVs (adding one to a scenario, or listing them
//!   in another order, leaves the others' draws alone);
//! - the draws of step k are read at a fixed place in the stream ([`Stream::step`]), so they
//!   do not depend on how many draws earlier steps took: a UAV that arrives early under one
//!   method and late under another meets the same numbers at every step, and every method of
//!   a batch flies on the same disturbance (common random numbers, a paired comparison).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sha2::{Digest, Sha256};

use crate::math::Real;

/// A random model of the disturbance. The tags are fixed forever: changing one changes every
/// published disturbed result.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// Position error of a track in the picture.
    PositionNoise,
    /// Velocity error of a track in the picture.
    VelocityNoise,
    /// Whether a track's update arrives in a step.
    Dropout,
    /// The gust a UAV flies in.
    Gust,
    /// The choice of the non-cooperative UAVs of a batch's scenario.
    NonCooperative,
}

impl Model {
    /// The model's tag in the key of its streams.
    const fn tag(self) -> u64 {
        match self {
            Model::PositionNoise => 1,
            Model::VelocityNoise => 2,
            Model::Dropout => 3,
            Model::Gust => 4,
            Model::NonCooperative => 5,
        }
    }
}

/// 64-bit words of a stream reserved for each step: up to 16 uniforms or 16 Gaussians.
pub const WORDS_PER_STEP: u64 = 16;

/// The stream of random numbers of one model for one UAV of one run.
#[derive(Debug, Clone)]
pub struct Stream {
    rng: ChaCha8Rng,
    /// Words of the current step still unread.
    left: u64,
}

impl Stream {
    /// The stream of `model` for the UAV `uav_id` in a run of seed `seed`, at step 0.
    pub fn new(seed: u64, model: Model, uav_id: &str) -> Self {
        let mut h = Sha256::new();
        h.update(b"cacn-disturbance\0");
        h.update(seed.to_le_bytes());
        h.update(model.tag().to_le_bytes());
        h.update(uav_id.as_bytes());
        let key: [u8; 32] = h.finalize().into();
        Self {
            rng: ChaCha8Rng::from_seed(key),
            left: WORDS_PER_STEP,
        }
    }

    /// Moves to the start of step `k`'s draws (at most [`WORDS_PER_STEP`] words).
    pub fn step(&mut self, k: u64) -> &mut Self {
        // Two 32-bit words per 64-bit draw.
        self.rng
            .set_word_pos(u128::from(k) * u128::from(WORDS_PER_STEP) * 2);
        self.left = WORDS_PER_STEP;
        self
    }

    fn word(&mut self) -> u64 {
        // Reading past a step's words would take the next step's: a bug of the model, so
        // it is checked in tests; a release build wraps into the next step's words (still
        // deterministic).
        debug_assert!(
            self.left > 0,
            "more than {WORDS_PER_STEP} draws in one step"
        );
        self.left = self.left.saturating_sub(1);
        self.rng.next_u64()
    }

    /// A uniform number in [0, 1), 53 random bits.
    pub fn uniform(&mut self) -> Real {
        (self.word() >> 11) as Real * (1.0 / (1u64 << 53) as Real)
    }

    /// Whether an event of probability `p` happens (never for p ≤ 0, always for p ≥ 1).
    pub fn chance(&mut self, p: Real) -> bool {
        self.uniform() < p
    }

    /// Two independent standard normal numbers (Box-Muller, from two uniform words).
    pub fn gaussian_pair(&mut self) -> (Real, Real) {
        // u1 in (0, 1], so its logarithm is finite.
        let u1 = ((self.word() >> 11) + 1) as Real * (1.0 / (1u64 << 53) as Real);
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        (r * c, r * s)
    }

    /// Three independent standard normal numbers (four words).
    pub fn gaussian3(&mut self) -> [Real; 3] {
        let (a, b) = self.gaussian_pair();
        let (c, _) = self.gaussian_pair();
        [a, b, c]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_fixed_and_separate() {
        // (The value itself is pinned in tests/disturbance.rs.)
        let first = Stream::new(1, Model::PositionNoise, "UAV1")
            .step(0)
            .uniform();
        let other_model = Stream::new(1, Model::VelocityNoise, "UAV1")
            .step(0)
            .uniform();
        let other_uav = Stream::new(1, Model::PositionNoise, "UAV2")
            .step(0)
            .uniform();
        let other_seed = Stream::new(2, Model::PositionNoise, "UAV1")
            .step(0)
            .uniform();
        assert!(first != other_model && first != other_uav && first != other_seed);
        // Step k's draws do not depend on the draws taken before.
        let mut a = Stream::new(7, Model::Gust, "A");
        a.step(0).gaussian3();
        a.step(1).uniform();
        let late = a.step(5).gaussian_pair();
        let direct = Stream::new(7, Model::Gust, "A").step(5).gaussian_pair();
        assert_eq!(late, direct);
    }

    #[test]
    fn draws_have_the_right_moments() {
        let mut s = Stream::new(3, Model::PositionNoise, "X");
        let (mut sum, mut sq, mut hits) = (0.0, 0.0, 0);
        let n = 20_000u64;
        for k in 0..n {
            let z = s.step(k).gaussian3();
            sum += z.iter().sum::<Real>();
            sq += z.iter().map(|x| x * x).sum::<Real>();
            hits += usize::from(s.chance(0.25));
        }
        let m = 3.0 * n as Real;
        let mean = sum / m;
        let var = sq / m - mean * mean;
        // Standard errors: 1/sqrt(60000) = 0.004 for the mean, 0.006 for the variance.
        assert!(mean.abs() < 0.02, "{mean}");
        assert!((var - 1.0).abs() < 0.03, "{var}");
        let p = hits as Real / n as Real;
        assert!((p - 0.25).abs() < 0.015, "{p}");
        let mut t = Stream::new(3, Model::Dropout, "X");
        assert!((0..100).all(|k| !t.step(k).chance(0.0) && t.chance(1.0)));
    }
}
