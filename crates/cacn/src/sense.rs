//! Sense selection (eq. 15-18): climb or descend for the key UAV.

use serde::{Deserialize, Serialize};

/// The direction of a flight-level change.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sense {
    /// Up (+1).
    Climb,
    /// Down (−1).
    Descend,
}

impl Sense {
    /// +1 for climb, −1 for descend.
    pub fn sign(self) -> f64 {
        match self {
            Sense::Climb => 1.0,
            Sense::Descend => -1.0,
        }
    }

    /// The name used in output files.
    pub fn as_str(self) -> &'static str {
        match self {
            Sense::Climb => "climb",
            Sense::Descend => "descend",
        }
    }

    /// The other sense.
    pub fn opposite(self) -> Sense {
        match self {
            Sense::Climb => Sense::Descend,
            Sense::Descend => Sense::Climb,
        }
    }
}
