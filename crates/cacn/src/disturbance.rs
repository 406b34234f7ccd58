//! Imperfect traffic: what a run's sensors and vehicles add to the ideal of the paper, which
//! assumes perfect, instantly shared state, instant response and still air (its future work).
//!
//! [`Disturbance`] is the `[disturbance]` table of a scenario file: the error of the picture
//! (Gaussian position and velocity noise, latency, dropped updates and stale tracks), the air
//! (a steady wind and a random gust correlated over `gust_tau_s`) and the response (the delay
//! from a command to the vehicle following it). Every setting is zero by default, and a zero
//! disturbance flies exactly the ideal run. The models are the simulator's
//! ([`crate::sim::disturbed`]): [`crate::sim::disturbed::draws`] gives each random model its own seeded
//! streams, one per UAV, so that runs rerun to the byte and every method of a batch meets the
//! same draws.

use serde::{Deserialize, Serialize};

use crate::math::Real;

/// The disturbances of a run: sensor errors, wind and response delay (units in the names).
///
/// Every field is optional in a file; the defaults disturb nothing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Disturbance {
    /// σ of the Gaussian error of each coordinate of a track's position in the picture (m).
    pub position_noise_m: Real,
    /// σ of the Gaussian error of each component of a track's velocity in the picture (m/s).
    pub velocity_noise_mps: Real,
    /// Age of the picture (s): it shows each track as it was this long ago.
    pub latency_s: Real,
    /// Probability that a track's update is missing in a step; the picture then coasts the
    /// last update received (straight at its velocity).
    pub dropout_prob: Real,
    /// A track not updated for this long is dropped from the picture (s); absent: never.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stale_after_s: Option<Real>,
    /// Steady wind `[east, north]` (m/s): the air the UAVs fly in moves so.
    #[serde(deserialize_with = "east_north")]
    pub wind_mps: [Real; 2],
    /// σ of each horizontal component of a random gust added to the wind (m/s).
    pub gust_mps: Real,
    /// Correlation time of the gust (s): an Ornstein-Uhlenbeck process of this time constant.
    pub gust_tau_s: Real,
    /// Time from a command to the vehicle starting to follow it (s): pilot or autopilot
    /// response (TCAS assumes 5 s for a first advisory).
    pub command_delay_s: Real,
}

impl Default for Disturbance {
    fn default() -> Self {
        Self {
            position_noise_m: 0.0,
            velocity_noise_mps: 0.0,
            latency_s: 0.0,
            dropout_prob: 0.0,
            stale_after_s: None,
            wind_mps: [0.0, 0.0],
            gust_mps: 0.0,
            gust_tau_s: DEFAULT_GUST_TAU_S,
            command_delay_s: 0.0,
        }
    }
}

/// `[east, north]`: exactly two numbers (serde's arrays would ignore a third).
fn east_north<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[Real; 2], D::Error> {
    let v = Vec::<Real>::deserialize(d)?;
    <[Real; 2]>::try_from(v.as_slice())
        .map_err(|_| serde::de::Error::invalid_length(v.len(), &"[east, north]: two numbers (m/s)"))
}

/// The default correlation time of a gust (s): the order of the Dryden model's L/V for a
/// small UAV at low altitude (a length scale of about 200 m flown at 10-20 m/s).
pub const DEFAULT_GUST_TAU_S: Real = 10.0;

impl Disturbance {
    /// Whether this is the default: nothing disturbed (a scenario file then has no
    /// `[disturbance]` table written).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// Whether the picture is exact: no noise, latency or dropouts.
    pub fn perfect_picture(&self) -> bool {
        self.position_noise_m == 0.0
            && self.velocity_noise_mps == 0.0
            && self.latency_s == 0.0
            && self.dropout_prob == 0.0
    }

    /// Whether the plant flies as commanded in still air: no wind, gust or delay.
    pub fn perfect_plant(&self) -> bool {
        self.wind_mps == [0.0, 0.0] && self.gust_mps == 0.0 && self.command_delay_s == 0.0
    }

    /// `(key, value)` of every scalar setting, in declaration order, with the keys of a
    /// file (`wind_mps` as its two components `wind_mps[0]`, `wind_mps[1]`; an absent
    /// `stale_after_s` left out): for validation and descriptions.
    pub fn numbers(&self) -> Vec<(&'static str, Real)> {
        let mut out = vec![
            ("position_noise_m", self.position_noise_m),
            ("velocity_noise_mps", self.velocity_noise_mps),
            ("latency_s", self.latency_s),
            ("dropout_prob", self.dropout_prob),
        ];
        if let Some(s) = self.stale_after_s {
            out.push(("stale_after_s", s));
        }
        out.extend([
            ("wind_mps[0]", self.wind_mps[0]),
            ("wind_mps[1]", self.wind_mps[1]),
            ("gust_mps", self.gust_mps),
            ("gust_tau_s", self.gust_tau_s),
            ("command_delay_s", self.command_delay_s),
        ]);
        out
    }
}

/// The scalar keys of `[disturbance]` that `cacn batch --sweep KEY=…` accepts; `wind_mps`
/// swept is a wind from the west of that speed (`[v, 0]`).
pub const SWEEP_KEYS: [&str; 9] = [
    "position_noise_m",
    "velocity_noise_mps",
    "latency_s",
    "dropout_prob",
    "stale_after_s",
    "wind_mps",
    "gust_mps",
    "gust_tau_s",
    "command_delay_s",
];

impl Disturbance {
    /// Sets the setting `key` of [`SWEEP_KEYS`] to `v`; `false` for an unknown key.
    pub fn set(&mut self, key: &str, v: Real) -> bool {
        match key {
            "position_noise_m" => self.position_noise_m = v,
            "velocity_noise_mps" => self.velocity_noise_mps = v,
            "latency_s" => self.latency_s = v,
            "dropout_prob" => self.dropout_prob = v,
            "stale_after_s" => self.stale_after_s = Some(v),
            "wind_mps" => self.wind_mps = [v, 0.0],
            "gust_mps" => self.gust_mps = v,
            "gust_tau_s" => self.gust_tau_s = v,
            "command_delay_s" => self.command_delay_s = v,
            _ => return false,
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_disturbs_nothing() {
        let d = Disturbance::default();
        assert!(d.is_default() && d.perfect_picture() && d.perfect_plant());
        let mut w = d;
        assert!(w.set("wind_mps", 5.0));
        assert_eq!(w.wind_mps, [5.0, 0.0]);
        assert!(!w.perfect_plant() && w.perfect_picture() && !w.is_default());
        for key in SWEEP_KEYS {
            let mut x = d;
            assert!(x.set(key, 0.5), "{key}");
            assert!(!x.is_default(), "{key}");
        }
        assert!(!w.set("nonsense", 1.0));
    }
}
