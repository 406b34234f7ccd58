//! Key-node selection (spec §4): which UAV of a collision space manoeuvres first.
//!
//! `degree` takes the node of largest strength; `contraction` the node of largest
//! node-contraction importance; `contraction-weighted` the paper's literal weighted importance
//! (an ablation); `random` a uniform pick from the run's seed. Ties go to the larger strength,
//! then to the UAV listed first in the scenario.

mod contraction;
mod degree;

pub use contraction::{
    contract, contraction_importance, contraction_importance_bruteforce,
    weighted_contraction_importance,
};
pub use degree::strengths;

use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::math::Real;
use crate::network::Graph;

/// How the key node is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KeyNodeMethod {
    /// Largest strength (weighted degree).
    Degree,
    /// Largest node-contraction importance.
    Contraction,
    /// The paper's literal weighted contraction importance (ablation).
    ContractionWeighted,
    /// Uniformly at random (the baseline).
    Random,
}

impl KeyNodeMethod {
    /// The name used on the command line and in output files.
    pub fn as_str(self) -> &'static str {
        match self {
            KeyNodeMethod::Degree => "degree",
            KeyNodeMethod::Contraction => "contraction",
            KeyNodeMethod::ContractionWeighted => "contraction-weighted",
            KeyNodeMethod::Random => "random",
        }
    }
}

/// Relative tolerance under which two importances count as tied.
const TIE_EPS: Real = 1e-12;

/// The key node of the collision space `g` among the `eligible` nodes (local indices); `None`
/// when no node is eligible.
///
/// # Complexity
/// O(n + m) for `degree` and `random`, O(n³) for the contraction methods.
pub fn select_key_node<R: rand::Rng + ?Sized>(
    method: KeyNodeMethod,
    g: &Graph,
    eligible: &[bool],
    rng: &mut R,
) -> Option<usize> {
    let candidates: Vec<usize> = (0..g.node_count()).filter(|&a| eligible[a]).collect();
    if candidates.is_empty() {
        return None;
    }
    let strength = strengths(g);
    let score = match method {
        KeyNodeMethod::Random => {
            return Some(candidates[rng.random_range(0..candidates.len())]);
        }
        KeyNodeMethod::Degree => strength.clone(),
        KeyNodeMethod::Contraction => contraction_importance(g),
        KeyNodeMethod::ContractionWeighted => weighted_contraction_importance(g),
    };
    let better = |a: usize, b: usize| -> bool {
        // Is a strictly better than b?
        let (sa, sb) = (score[a], score[b]);
        let tol = TIE_EPS * sa.abs().max(sb.abs()).max(1.0);
        if (sa - sb).abs() > tol {
            return sa > sb;
        }
        let (ta, tb) = (strength[a], strength[b]);
        let tol = TIE_EPS * ta.abs().max(tb.abs()).max(1e-300);
        if (ta - tb).abs() > tol {
            return ta > tb;
        }
        a < b
    };
    let mut best = candidates[0];
    for &c in &candidates[1..] {
        if better(c, best) {
            best = c;
        }
    }
    Some(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn degree_picks_the_strongest_and_contraction_the_hub() {
        // 1 has the heaviest edge; 0 is the hub of the star.
        let g = Graph::from_edges(5, &[(0, 1, 0.05), (0, 2, 0.01), (0, 3, 0.01), (1, 4, 0.2)]);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let all = [true; 5];
        assert_eq!(
            select_key_node(KeyNodeMethod::Degree, &g, &all, &mut rng),
            Some(1)
        );
        assert_eq!(
            select_key_node(KeyNodeMethod::Contraction, &g, &all, &mut rng),
            Some(0)
        );
    }

    #[test]
    fn ties_go_to_strength_then_order() {
        let g = Graph::from_edges(2, &[(0, 1, 0.1)]);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        assert_eq!(
            select_key_node(KeyNodeMethod::Contraction, &g, &[true, true], &mut rng),
            Some(0)
        );
        assert_eq!(
            select_key_node(KeyNodeMethod::Contraction, &g, &[false, true], &mut rng),
            Some(1)
        );
        assert_eq!(
            select_key_node(KeyNodeMethod::Degree, &g, &[false, false], &mut rng),
            None
        );
    }

    #[test]
    fn random_is_reproducible_and_covers_the_space() {
        let g = Graph::from_edges(4, &[(0, 1, 0.1), (1, 2, 0.1), (2, 3, 0.1)]);
        let all = [true; 4];
        let picks = |seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            (0..40)
                .map(|_| select_key_node(KeyNodeMethod::Random, &g, &all, &mut rng).unwrap())
                .collect::<Vec<_>>()
        };
        assert_eq!(picks(7), picks(7));
        assert_ne!(picks(7), picks(8));
        let p = picks(7);
        for k in 0..4 {
            assert!(p.contains(&k));
        }
    }
}
