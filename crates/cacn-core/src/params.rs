//! Simulation and algorithm parameters: every constant of the paper, with the defaults of
//! the specification (docs/design.md). Each is a key of a scenario file's `[params]` table.

#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

use crate::math::Real;

/// Weights of the three terms of the sense-selection objective (eq. 18).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct SenseWeights {
    /// w1: intruders lying in the chosen direction (eq. 15).
    pub intruders: Real,
    /// w2: remaining threat per active node, the network's robustness (eq. 16).
    pub robustness: Real,
    /// w3: connected components per active node (eq. 17).
    pub components: Real,
}

impl Default for SenseWeights {
    fn default() -> Self {
        Self {
            intruders: 1.0 / 3.0,
            robustness: 1.0 / 3.0,
            components: 1.0 / 3.0,
        }
    }
}

/// The rule that decides which pairs are joined in the threat network.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum EdgeRule {
    /// Spec §3: closing horizontally, not safely apart vertically, within the look-ahead.
    #[default]
    Lookahead,
    /// Eq. 9 as printed: horizontal and vertical range rates both negative, no range limit.
    /// It never joins a level co-altitude pair; kept for ablation only.
    LiteralEq9,
}

/// Which UAVs form the collision space of an alerting pair (spec §3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum CollisionSpaceRule {
    /// The pair and the UAVs that threaten either of them within the look-ahead (their
    /// network neighbours), at most [`CnOptions::space_max`]: "all the possible UAV numbers to
    /// be hit in the future" by that pair.
    #[default]
    Local,
    /// The connected component of the whole airspace's threat network that holds the pair
    /// (the first reading; it percolates at the paper's densities). An ablation.
    Component,
}

/// How many key nodes Algorithm 1 selects per collision space in one step (spec §7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum LoopRule {
    /// Until no alert remains with a member not yet commanded in the step.
    #[default]
    All,
    /// One key node per collision space per step: the paper's "only one UAV performs conflict
    /// resolution at one time", read literally. An ablation.
    OnePerSpace,
}

/// How the key UAV's sense is chosen (eq. 15-18).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum SenseRule {
    /// Safety first: a sense that can be flown cleanly beats one that cannot, a kept sense is
    /// reversed at most once per encounter, then the objective O_k decides.
    #[default]
    Safety,
    /// The objective O_k of eq. 18 alone, as the paper states it. An ablation.
    Objective,
}

/// Which UAVs the manoeuvre's target level must clear (spec §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum TargetRule {
    /// Every UAV that comes horizontally close to the key UAV within the look-ahead.
    #[default]
    All,
    /// The most urgent intruder only: z* = z_j(t_cpa) ± m·S, the paper's "target point at the
    /// predicted CPA". An ablation.
    Intruder,
}

/// How fast the key UAV changes level (spec §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum RateRule {
    /// The spec's rate when it clears every UAV on the way, else the gentlest faster rate of a
    /// ladder up to the pitch bound that does.
    #[default]
    Ladder,
    /// (z* − z_k)/max(t_cpa, Δt) alone. An ablation.
    Spec,
}

/// Which UAVs may be the key node of an alerting pair (spec §7, revised).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum EligibleRule {
    /// The members of the alert being served, the most urgent one open: an alert between a
    /// and b depends on a and b only, so a UAV outside it cannot clear it and would only add a
    /// manoeuvre. Each candidate's manoeuvre is verified by flying it ahead against all
    /// traffic, and the network chooses which of the two moves: the one whose verified
    /// manoeuvre clears the most alerts and adds the least threat to the predicted network
    /// (eq. 16), key-node importance in the collision space ranking them. The default
    /// (docs/experiments.md measures it on held-out traffic).
    #[default]
    Alert,
    /// The members of every open alert of the collision space (the covering loop's first
    /// rule): a member of another alert, clearing more alerts at once, may be chosen first,
    /// and a most urgent pair then waits while its neighbours' commands close its options
    /// (docs/performance.md: the losses of a fresh thin layer). An ablation.
    Open,
    /// Every UAV of the collision space that is not yet commanded (the first reading: a key
    /// node may be a bystander of the alert), with the loop of that reading. An ablation, and
    /// the paper preset's.
    Space,
}

/// Which manoeuvres the key UAV may fly (spec §1: the paper's is a flight-level change only).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum ManoeuvreRule {
    /// A flight-level change: climb, descend or hold (the paper's manoeuvre).
    #[default]
    Vertical,
    /// When no level change verifies (vertical room or time has run out), a heading change
    /// beside it: the key UAV turns off its track while it avoids.
    #[cfg_attr(feature = "serde", serde(rename = "3d"))]
    ThreeD,
}

/// The switches of the complex-network resolver: the default is the safe method; each
/// alternative is the paper's literal reading of one step, for ablation (`--preset paper` sets
/// them all).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct CnOptions {
    /// Which UAVs form the collision space of an alerting pair.
    pub collision_space: CollisionSpaceRule,
    /// The largest local collision space (UAVs); the most threatening neighbours are kept.
    pub space_max: usize,
    /// Key nodes per collision space per step.
    #[cfg_attr(feature = "serde", serde(rename = "loop"))]
    pub loop_rule: LoopRule,
    /// How the sense is chosen.
    pub sense_rule: SenseRule,
    /// Which UAVs the target level clears.
    pub target: TargetRule,
    /// How fast the level changes.
    pub rate: RateRule,
    /// Which UAVs may be key nodes.
    pub eligible: EligibleRule,
    /// Which manoeuvres the key UAV may fly.
    pub manoeuvre: ManoeuvreRule,
}

impl Default for CnOptions {
    fn default() -> Self {
        Self {
            collision_space: CollisionSpaceRule::Local,
            space_max: 24,
            loop_rule: LoopRule::All,
            sense_rule: SenseRule::Safety,
            target: TargetRule::All,
            rate: RateRule::Ladder,
            eligible: EligibleRule::Alert,
            manoeuvre: ManoeuvreRule::Vertical,
        }
    }
}

impl CnOptions {
    /// The paper's literal reading of every switch: component collision spaces, one key node
    /// per space per step, the objective alone, the intruder's level, the spec's rate.
    pub fn paper() -> Self {
        Self {
            collision_space: CollisionSpaceRule::Component,
            loop_rule: LoopRule::OnePerSpace,
            sense_rule: SenseRule::Objective,
            target: TargetRule::Intruder,
            rate: RateRule::Spec,
            eligible: EligibleRule::Space,
            manoeuvre: ManoeuvreRule::Vertical,
            ..Self::default()
        }
    }
}

/// A switch's value by its name in scenario files (`[params.cn]`), so that a flag, a Python
/// keyword and a file spell it alike; the error is serde's (`unknown variant ..., expected ...`).
#[cfg(feature = "serde")]
fn by_name<T: serde::de::DeserializeOwned>(s: &str) -> Result<T, String> {
    use serde::de::IntoDeserializer;
    T::deserialize(s.into_deserializer()).map_err(|e: serde::de::value::Error| e.to_string())
}

#[cfg(feature = "serde")]
macro_rules! from_name {
    ($($t:ty),*) => {$(
        impl std::str::FromStr for $t {
            type Err = String;

            /// The value by its name in `[params.cn]` (kebab-case).
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                by_name(s)
            }
        }
    )*};
}

#[cfg(feature = "serde")]
from_name!(
    CollisionSpaceRule,
    LoopRule,
    SenseRule,
    TargetRule,
    RateRule,
    EligibleRule,
    ManoeuvreRule
);

/// Every CN switch at once: the safe method's defaults, or the paper's literal reading
/// (`--preset`, `preset=` in Python).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CnPreset {
    /// [`CnOptions::default`].
    Default,
    /// [`CnOptions::paper`].
    Paper,
}

impl std::str::FromStr for CnPreset {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "paper" => Ok(CnPreset::Paper),
            "default" => Ok(CnPreset::Default),
            _ => Err(format!("{s:?} is neither \"paper\" nor \"default\"")),
        }
    }
}

impl CnOptions {
    /// The switches of `preset`.
    pub fn preset(preset: CnPreset) -> Self {
        match preset {
            CnPreset::Default => Self::default(),
            CnPreset::Paper => Self::paper(),
        }
    }
}

/// The CN switches asked for on top of a scenario's `[params.cn]`: the flags of `run`,
/// `demo`, `batch` and `bench`, the keywords of the Python package. One home, so that both
/// apply them alike: the preset first, then each switch given, which overrides it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CnSwitches {
    /// Every switch at once.
    pub preset: Option<CnPreset>,
    /// [`CnOptions::collision_space`].
    pub collision_space: Option<CollisionSpaceRule>,
    /// [`CnOptions::loop_rule`].
    pub loop_rule: Option<LoopRule>,
    /// [`CnOptions::sense_rule`].
    pub sense_rule: Option<SenseRule>,
    /// [`CnOptions::target`].
    pub target: Option<TargetRule>,
    /// [`CnOptions::rate`].
    pub rate: Option<RateRule>,
    /// [`CnOptions::eligible`].
    pub eligible: Option<EligibleRule>,
    /// [`CnOptions::manoeuvre`].
    pub manoeuvre: Option<ManoeuvreRule>,
}

impl CnSwitches {
    /// The switches by name, as keys of `[params.cn]` (`preset` beside them).
    pub const NAMES: [&'static str; 8] = [
        "preset",
        "collision_space",
        "loop",
        "sense_rule",
        "target",
        "rate",
        "eligible",
        "manoeuvre",
    ];

    /// The switch called `name` (`-` may stand for `_`; `loop_rule` for `loop`), or `None`.
    fn canonical(name: &str) -> Option<&'static str> {
        let name = name.replace('-', "_");
        let name = if name == "loop_rule" { "loop" } else { &name };
        Self::NAMES.into_iter().find(|n| *n == name)
    }

    /// Whether `name` is a switch.
    ///
    /// # Errors
    /// `NAME: not a switch of the CN resolver (...)`, listing them.
    pub fn check_name(name: &str) -> Result<(), String> {
        match Self::canonical(name) {
            Some(_) => Ok(()),
            None => Err(format!(
                "{name}: not a switch of the CN resolver ({})",
                Self::NAMES.join(", ")
            )),
        }
    }

    /// Sets switch `name` to the value named `value`.
    ///
    /// # Errors
    /// A message naming the switch as given: not a switch, or not one of its values.
    #[cfg(feature = "serde")]
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), String> {
        let bad = |e: String| format!("{name}: {value:?}: {e}");
        match Self::canonical(name) {
            Some("preset") => {
                self.preset = Some(value.parse().map_err(|e| format!("{name}: {e}"))?);
            }
            Some("collision_space") => self.collision_space = Some(value.parse().map_err(bad)?),
            Some("loop") => self.loop_rule = Some(value.parse().map_err(bad)?),
            Some("sense_rule") => self.sense_rule = Some(value.parse().map_err(bad)?),
            Some("target") => self.target = Some(value.parse().map_err(bad)?),
            Some("eligible") => self.eligible = Some(value.parse().map_err(bad)?),
            Some("manoeuvre") => self.manoeuvre = Some(value.parse().map_err(bad)?),
            Some(_) => self.rate = Some(value.parse().map_err(bad)?),
            None => Self::check_name(name)?,
        }
        Ok(())
    }

    /// `options` with the preset, then each switch given. A preset keeps `space_max`: a
    /// bound on the work, not a reading of the paper.
    pub fn apply(&self, options: &mut CnOptions) {
        if let Some(p) = self.preset {
            *options = CnOptions {
                space_max: options.space_max,
                ..CnOptions::preset(p)
            };
        }
        if let Some(v) = self.collision_space {
            options.collision_space = v;
        }
        if let Some(v) = self.loop_rule {
            options.loop_rule = v;
        }
        if let Some(v) = self.sense_rule {
            options.sense_rule = v;
        }
        if let Some(v) = self.target {
            options.target = v;
        }
        if let Some(v) = self.rate {
            options.rate = v;
        }
        if let Some(v) = self.eligible {
            options.eligible = v;
        }
        if let Some(v) = self.manoeuvre {
            options.manoeuvre = v;
        }
    }
}

/// How a decision allows for the uncertainty its picture declares
/// ([`crate::picture::Uncertainty`]): every switch off, the default, takes the picture as exact
/// and current (the paper's assumption), whatever it declares. `[params.harden]` in a
/// scenario file; `cacn batch --harden`. The robustness curves that measure each switch are in
/// docs/robustness.md.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Harden {
    /// Latency compensation: every track is predicted forward by the picture's age, straight
    /// at its velocity, a climb or descent stopping at its commanded level; a command given
    /// less than the age ago, not yet seen flown, is predicted flown.
    pub extrapolate: bool,
    /// Buffers: DMOD, ZTHR and S widened by 2√2·σ of the position error (a 2σ bound on each
    /// axis of a pair's relative position, both tracks in error), for detection (eq. 8), the
    /// network (eq. 9) and the manoeuvre targets (eq. 19).
    pub buffer: bool,
    /// Lead: T_TA (and T_net) lengthened by the vehicles' response time, and by the picture's
    /// age when it is not extrapolated, so that alerts come that much earlier; and a command
    /// given less than the response time ago is predicted flown, not taken for level flight.
    pub lead: bool,
}

impl Harden {
    /// Whether every switch is off (the paper's decision).
    pub fn is_off(&self) -> bool {
        *self == Self::default()
    }
}

/// Every tunable constant of a run. Units are SI; angles in radians.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(Serialize, Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct Params {
    /// Simulation step Δt (s).
    pub step_s: Real,
    /// Separation S (m): a 3D distance below it is a loss of separation.
    pub separation_m: Real,
    /// Default cruise speed |v| of every UAV (m/s).
    pub speed_mps: Real,
    /// Traffic-alert time threshold T_TA (s), eq. 8.
    pub t_ta_s: Real,
    /// Horizontal distance modification DMOD (m) of TCAS's modified tau: 45 m over S = 35 m,
    /// as TCAS's DMOD and ZTHR exceed the volume they protect, so that a pair predicted to pass
    /// just outside S still alerts (docs/experiments.md; the case study keeps the paper's 35).
    pub dmod_m: Real,
    /// Vertical threshold ZTHR (m): 45 m over S, as DMOD.
    pub zthr_m: Real,
    /// Pitch bound φ_max (rad), eq. 2.
    pub pitch_max_rad: Real,
    /// Pitch-rate limit Δφ_max (rad/s), eq. 19.
    pub pitch_rate_max_rad_s: Real,
    /// The floor that no manoeuvre goes below (m).
    pub min_altitude_m: Real,
    /// The ceiling that no manoeuvre goes above (m).
    pub max_altitude_m: Real,
    /// The simulation stops at this time even if some UAV has not arrived (s).
    pub max_time_s: Real,
    /// Seed of everything random in a run (the `random` key-node selector).
    pub seed: u64,
    /// Look-ahead T_net of the threat network (s); `None` means T_TA.
    pub t_net_s: Option<Real>,
    /// Vertical margin m of the manoeuvre target: the target clears an intruder by m·S.
    pub margin: Real,
    /// Weights of the sense-selection objective.
    pub sense_weights: SenseWeights,
    /// Radius ρ of the residual-threat area around a key node (m); `None` means v·T_TA.
    pub rtf_radius_m: Option<Real>,
    /// Which pairs become edges of the threat network.
    pub edge_rule: EdgeRule,
    /// How far ahead (s) the CN resolver flies a command to verify it against all traffic
    /// ([`EligibleRule::Alert`]); later predictions are overtaken by the commands of the
    /// coming steps.
    pub verify_horizon_s: Real,
    /// The vehicle's largest climb or descent rate (m/s), where it is lower than what the pitch
    /// bound allows (v·sin φ_max); `None`: the pitch bound alone.
    pub vz_max_mps: Option<Real>,
    /// The horizontal radius (m) of the volume the CN resolver's verification protects. Set,
    /// the volume is the cylinder of this radius and half-height S (TCAS, DO-365's well clear,
    /// BlueSky's protected zone), also when the radius equals S: a simulator that counts a
    /// loss inside its cylinder (BlueSky's UAV zone of 35 m by 35 m) sees the pairs that pass
    /// beyond the sphere of S but through the cylinder's rim. `None`: the radius is S times
    /// the alerting volume's aspect DMOD/ZTHR (at least 1), the sphere of S when that equals S
    /// (the paper's UAV separation, at the defaults) and an aircraft's cylinder otherwise
    /// (DO-365's 4000 ft by 450 ft).
    pub separation_horizontal_m: Option<Real>,
    /// The switches of the complex-network resolver (`[params.cn]`).
    pub cn: CnOptions,
    /// How a decision allows for its picture's declared uncertainty (`[params.harden]`);
    /// off by default, and then not written.
    #[cfg_attr(feature = "serde", serde(skip_serializing_if = "Harden::is_off"))]
    pub harden: Harden,
}

/// The volume the CN resolver's verification keeps every other track out of
/// ([`Params::protected_volume`]), and so the metric its distances are measured in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProtectedVolume {
    /// The sphere of S: the 3-D distance.
    Sphere,
    /// The cylinder of horizontal radius `z_scale`·S and half-height S: the distance is
    /// max(h, `z_scale`·|Δz|), so a pair inside the cylinder scaled by m is closer than m·R.
    Cylinder {
        /// How much a vertical distance weighs against a horizontal one (R/S).
        z_scale: Real,
    },
}

impl Default for Params {
    fn default() -> Self {
        Self {
            step_s: 1.0,
            separation_m: 35.0,
            speed_mps: 10.0,
            t_ta_s: 50.0,
            dmod_m: 45.0,
            zthr_m: 45.0,
            pitch_max_rad: 0.785,
            pitch_rate_max_rad_s: 0.785,
            min_altitude_m: 0.0,
            max_altitude_m: 10_000.0,
            max_time_s: 3600.0,
            seed: 1,
            t_net_s: None,
            margin: 1.1,
            sense_weights: SenseWeights::default(),
            rtf_radius_m: None,
            edge_rule: EdgeRule::default(),
            verify_horizon_s: 50.0,
            vz_max_mps: None,
            separation_horizontal_m: None,
            cn: CnOptions::default(),
            harden: Harden::default(),
        }
    }
}

impl Params {
    /// The network look-ahead T_net (s).
    pub fn t_net(&self) -> Real {
        self.t_net_s.unwrap_or(self.t_ta_s)
    }

    /// The residual-threat radius ρ (m).
    pub fn rtf_radius(&self) -> Real {
        self.rtf_radius_m.unwrap_or(self.speed_mps * self.t_ta_s)
    }

    /// The largest vertical speed (m/s) a UAV of speed `speed` may be commanded: the pitch
    /// bound's v·sin φ_max (eq. 2), or the vehicle's climb-rate limit where lower.
    pub fn vz_limit(&self, speed: Real) -> Real {
        let pitch = speed * self.pitch_max_rad.sin();
        self.vz_max_mps.map_or(pitch, |m| pitch.min(m))
    }

    /// The horizontal radius (m) of the protected volume: [`Params::separation_horizontal_m`],
    /// else S·max(DMOD/ZTHR, 1). For the sphere it is S.
    pub fn protected_radius_m(&self) -> Real {
        self.separation_horizontal_m.unwrap_or_else(|| {
            if self.zthr_m > 0.0 && self.dmod_m > self.zthr_m {
                self.separation_m * (self.dmod_m / self.zthr_m)
            } else {
                self.separation_m
            }
        })
    }

    /// The shape of the volume the CN resolver's verification protects
    /// (`resolve::cn::verify::protected_distance`): the cylinder of
    /// [`Params::protected_radius_m`] and half-height S when
    /// [`Params::separation_horizontal_m`] is set or the radius exceeds S, else the sphere of S.
    pub fn protected_volume(&self) -> ProtectedVolume {
        let r = self.protected_radius_m();
        if self.separation_horizontal_m.is_none() && r == self.separation_m {
            ProtectedVolume::Sphere
        } else {
            ProtectedVolume::Cylinder {
                z_scale: r / self.separation_m,
            }
        }
    }

    /// The largest pitch change allowed in one step (rad).
    pub fn pitch_step_max(&self) -> Real {
        self.pitch_rate_max_rad_s * self.step_s
    }
}

// The switches by name need serde.
#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;

    #[test]
    fn a_preset_applies_first_and_keeps_space_max_then_each_switch_overrides() {
        let base = CnOptions {
            space_max: 7,
            ..CnOptions::default()
        };
        let mut o = base;
        CnSwitches::default().apply(&mut o);
        assert_eq!(o, base);
        let mut s = CnSwitches::default();
        s.set("rate", "ladder").unwrap();
        s.set("preset", "paper").unwrap();
        let mut o = base;
        s.apply(&mut o);
        assert_eq!(
            o,
            CnOptions {
                space_max: 7,
                rate: RateRule::Ladder,
                ..CnOptions::paper()
            }
        );
        s.preset = Some(CnPreset::Default);
        let mut o = CnOptions::paper();
        s.apply(&mut o);
        assert_eq!(o, CnOptions::default());
    }

    #[test]
    fn switches_are_set_by_name_and_refused_by_name() {
        let mut s = CnSwitches::default();
        s.set("collision-space", "component").unwrap();
        s.set("loop_rule", "one-per-space").unwrap();
        s.set("sense_rule", "objective").unwrap();
        s.set("target", "intruder").unwrap();
        assert_eq!(
            s,
            CnSwitches {
                collision_space: Some(CollisionSpaceRule::Component),
                loop_rule: Some(LoopRule::OnePerSpace),
                sense_rule: Some(SenseRule::Objective),
                target: Some(TargetRule::Intruder),
                ..CnSwitches::default()
            }
        );
        assert_eq!(
            s.set("speed", "fast"),
            Err("speed: not a switch of the CN resolver \
                 (preset, collision_space, loop, sense_rule, target, rate, eligible, manoeuvre)"
                .to_owned())
        );
        assert_eq!(
            s.set("preset", "literal"),
            Err("preset: \"literal\" is neither \"paper\" nor \"default\"".to_owned())
        );
        let e = s.set("rate", "warp").unwrap_err();
        assert!(
            e.starts_with("rate: \"warp\": unknown variant `warp`"),
            "{e}"
        );
        assert_eq!(s.rate, None);
    }
}
