//! The switches of the complex-network resolver, shared by `run`, `demo`, `batch` and `bench`:
//! each alternative is the paper's literal reading of one step, for ablation. Their names,
//! values and the order they apply in are [`cacn::params::CnSwitches`]'s, which the Python
//! package shares; this is their spelling as flags.

use std::str::FromStr;

use cacn::params::{
    CnOptions, CnPreset, CnSwitches, CollisionSpaceRule, EligibleRule, LoopRule, ManoeuvreRule,
    RateRule, SenseRule, TargetRule,
};
use clap::builder::{PossibleValuesParser, TypedValueParser};

/// Arguments choosing the CN resolver's rules; unset ones keep the scenario's.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct CnArgs {
    /// The paper's literal reading of every switch below (component, one-per-space,
    /// objective, intruder, spec); a switch given beside it overrides it.
    #[arg(long, value_parser = PossibleValuesParser::new(["paper", "default"]).try_map(|s| CnPreset::from_str(&s)), help_heading = "CN resolver")]
    pub preset: Option<CnPreset>,
    /// Collision space of an alerting pair: `local` (the pair and its network neighbours) or
    /// `component` (the whole connected component).
    #[arg(long, value_parser = CollisionSpaceRule::from_str, value_name = "local|component", help_heading = "CN resolver")]
    pub collision_space: Option<CollisionSpaceRule>,
    /// Key nodes per collision space per step: `all` (until no alert has an uncommanded
    /// member) or `one-per-space` (the paper's "one UAV at a time").
    #[arg(long = "loop", value_parser = LoopRule::from_str, value_name = "all|one-per-space", help_heading = "CN resolver")]
    pub loop_rule: Option<LoopRule>,
    /// Sense choice: `safety` (coordinated, clean senses first, one reversal per encounter,
    /// then the objective) or `objective` (eq. 18 alone).
    #[arg(long, value_parser = SenseRule::from_str, value_name = "safety|objective", help_heading = "CN resolver")]
    pub sense_rule: Option<SenseRule>,
    /// Target level clears `all` UAVs that come close, or the most urgent `intruder` only.
    #[arg(long, value_parser = TargetRule::from_str, value_name = "all|intruder", help_heading = "CN resolver")]
    pub target: Option<TargetRule>,
    /// Vertical rate: `ladder` (faster when the spec's rate cannot clear) or `spec` alone.
    #[arg(long, value_parser = RateRule::from_str, value_name = "ladder|spec", help_heading = "CN resolver")]
    pub rate: Option<RateRule>,
    /// Key-node candidates: `alert` (the two members of the alert being served, each
    /// manoeuvre verified by flying it ahead, the network choosing which moves), `open` (the
    /// members of every open alert of the collision space, the covering loop's first rule) or
    /// `space` (any UAV of the collision space, the first reading).
    #[arg(long, value_parser = EligibleRule::from_str, value_name = "alert|open|space", help_heading = "CN resolver")]
    pub eligible: Option<EligibleRule>,
    /// Manoeuvres of the key UAV: `vertical` (a flight-level change, the paper's) or `3d` (a
    /// heading change beside it when no level change verifies).
    #[arg(long, value_parser = ManoeuvreRule::from_str, value_name = "vertical|3d", help_heading = "CN resolver")]
    pub manoeuvre: Option<ManoeuvreRule>,
}

impl CnArgs {
    /// The switches given.
    pub fn switches(&self) -> CnSwitches {
        CnSwitches {
            preset: self.preset,
            collision_space: self.collision_space,
            loop_rule: self.loop_rule,
            sense_rule: self.sense_rule,
            target: self.target,
            rate: self.rate,
            eligible: self.eligible,
            manoeuvre: self.manoeuvre,
        }
    }

    /// `base` with the preset, then each switch given, applied.
    pub fn apply(&self, mut base: CnOptions) -> CnOptions {
        self.switches().apply(&mut base);
        base
    }
}
