//! The seed of each scenario of a batch.

/// The SplitMix64 finaliser (Steele, Lea and Flood 2014): a bijection of u64 whose output bits
/// all depend on every input bit.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The seed of scenario (`size`, `run`) of a batch with base seed `seed`:
/// `mix(mix(mix(seed) ^ size) ^ run) >> 1`, with `mix` the SplitMix64 finaliser. The shift
/// keeps it below 2⁶³, so that it can be written as `params.seed` of a TOML scenario file
/// (TOML integers are signed 64-bit) and the scenario replayed with `cacn generate` and
/// `cacn run`.
///
/// It depends on nothing else (not the other sizes, the number of runs, the methods, the
/// shard or the thread), so a scenario is the same in every batch that contains it, and
/// nearby seeds, sizes and runs give unrelated scenarios.
///
/// # Examples
/// ```
/// use cacn::experiment::scenario_seed;
/// assert_eq!(scenario_seed(1, 24, 1), scenario_seed(1, 24, 1));
/// assert_ne!(scenario_seed(1, 24, 1), scenario_seed(1, 24, 2));
/// assert_ne!(scenario_seed(1, 24, 1), scenario_seed(2, 24, 1));
/// ```
pub fn scenario_seed(seed: u64, size: usize, run: usize) -> u64 {
    mix(mix(mix(seed) ^ size as u64) ^ run as u64) >> 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_is_fixed_forever() {
        // Changing the derivation changes every published batch: pin it.
        assert_eq!(mix(0), 0xe220_a839_7b1d_cdaf);
        let a = scenario_seed(1, 24, 1);
        assert_eq!(a, scenario_seed(1, 24, 1));
        let mut seen = std::collections::BTreeSet::new();
        for size in [24, 30, 36, 42, 48] {
            for run in 1..=100 {
                let s = scenario_seed(1, size, run);
                assert!(s <= i64::MAX as u64);
                assert!(seen.insert(s));
            }
        }
    }
}
