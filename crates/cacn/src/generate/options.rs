//! The options of the families by name, checked: the one front door of `cacn generate` and of
//! the Python package's `cacn.generate`, so that both take the same options with the same
//! bounds and refuse the same requests with the same messages.
//!
//! An option the family does not take is an error, so that a typo does not give a scenario
//! other than the one asked for. Numbers must be finite and within the range of what a
//! scenario may hold; lengths, speeds and densities must be positive; the count of UAVs must
//! be one a scenario may hold (checked before anything is allocated). What passes may still
//! make an invalid scenario, which [`Generator::generate`] then reports as such.

use std::fmt;

use super::{Family, Generator};
use crate::math::Real;
use crate::scenario::{
    ALTITUDE_RANGE_M, MAX_HORIZONTAL_M, MAX_UAVS, Problem, SPEED_RANGE_MPS, Scenario,
};

/// The value of one option.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OptionValue {
    /// A number (m, m/s, degrees, UAVs per km²).
    Number(Real),
    /// A whole number (`n`, `flows`, `rows`, `cols`).
    Count(usize),
    /// An altitude band `(LOW, HIGH)` (m) (`band-m`).
    Band(Real, Real),
}

/// What kind of value an option takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OptionKind {
    /// [`OptionValue::Number`].
    Number,
    /// [`OptionValue::Count`].
    Count,
    /// [`OptionValue::Band`].
    Band,
}

/// One option of the table.
struct Spec {
    /// Its name (kebab-case, as `cacn generate`'s flag without `--`).
    name: &'static str,
    /// The name an error gives it: an old spelling is named by the one spelling.
    canonical: &'static str,
    kind: OptionKind,
    /// Must be > 0 (lengths that divide or space, speeds, densities).
    positive: bool,
}

const fn spec(name: &'static str, kind: OptionKind, positive: bool) -> Spec {
    Spec {
        name,
        canonical: name,
        kind,
        positive,
    }
}

/// Every option of every family. `altitude-min-m` and `altitude-max-m` are the old spellings
/// of `band-m`'s LOW and HIGH, still read.
const OPTIONS: [Spec; 23] = {
    use OptionKind::{Band, Count, Number};
    [
        spec("n", Count, false),
        spec("distance-m", Number, true),
        spec("offset-m", Number, false),
        spec("altitude-m", Number, false),
        spec("angle-deg", Number, false),
        spec("gap-m", Number, false),
        spec("slow-mps", Number, true),
        spec("fast-mps", Number, true),
        spec("level-m", Number, false),
        spec("climb-m", Number, false),
        spec("radius-m", Number, true),
        spec("band-m", Band, false),
        Spec {
            name: "altitude-min-m",
            canonical: "band-m",
            kind: Number,
            positive: false,
        },
        Spec {
            name: "altitude-max-m",
            canonical: "band-m",
            kind: Number,
            positive: false,
        },
        spec("goal-jitter-deg", Number, false),
        spec("density", Number, true),
        spec("route-m", Number, true),
        spec("flows", Count, false),
        spec("spacing-m", Number, true),
        spec("altitude-step-m", Number, false),
        spec("rows", Count, false),
        spec("cols", Count, false),
        spec("lead-m", Number, true),
    ]
};

/// The option called `name` (`_` may stand for `-`).
fn lookup(name: &str) -> Option<&'static Spec> {
    let wanted = name.replace('_', "-");
    OPTIONS.iter().find(|s| s.name == wanted)
}

/// The kind of value the option `name` takes (`_` may stand for `-`), or `None` for a name
/// that no family takes.
pub fn option_kind(name: &str) -> Option<OptionKind> {
    lookup(name).map(|s| s.kind)
}

/// The range of a number given to option `canonical`: lengths within the horizontal extent of
/// a scenario, altitudes (both ends of the band) within its altitude range, speeds within its
/// speed range, angles within a turn, the goal jitter within half a turn (a goal further round
/// is nearer the other way), densities from one UAV per 1000 km² to one per 100 m².
fn range(canonical: &str) -> (Real, Real) {
    match canonical {
        "altitude-m" | "level-m" | "band-m" => ALTITUDE_RANGE_M,
        "slow-mps" | "fast-mps" => SPEED_RANGE_MPS,
        "angle-deg" => (-360.0, 360.0),
        "goal-jitter-deg" => (-180.0, 180.0),
        "density" => (0.001, 10_000.0),
        _ => (-MAX_HORIZONTAL_M, MAX_HORIZONTAL_M),
    }
}

impl Family {
    /// The options the family takes, by name, in the order of the documentation.
    pub const fn options(self) -> &'static [&'static str] {
        match self {
            Family::HeadOn => &["distance-m", "offset-m", "altitude-m"],
            Family::Crossing => &["distance-m", "angle-deg", "altitude-m"],
            Family::Overtake => &["gap-m", "slow-mps", "fast-mps", "altitude-m"],
            Family::ClimbThrough => &["distance-m", "level-m", "climb-m"],
            Family::Circle => &["n", "radius-m", "altitude-m"],
            Family::RandomCircle => &["n", "radius-m", "band-m", "goal-jitter-deg"],
            Family::RandomAirspace => &["n", "density", "route-m", "band-m"],
            Family::Streams => &[
                "n",
                "flows",
                "angle-deg",
                "spacing-m",
                "distance-m",
                "altitude-m",
                "altitude-step-m",
            ],
            Family::Grid => &["n", "rows", "cols", "spacing-m", "lead-m", "altitude-m"],
        }
    }
}

/// Why a request for a generated scenario is refused. Each names the option (by its name in
/// the table; [`OptionError::message`] spells it as the caller's users write it) and the bound.
#[derive(Debug, Clone, PartialEq)]
pub enum OptionError {
    /// The option is not one the family takes (or no family's).
    NotAccepted {
        /// The option.
        option: String,
        /// The family.
        family: Family,
    },
    /// The value is not of the option's kind.
    Kind {
        /// The option.
        option: String,
        /// What it takes.
        expected: OptionKind,
    },
    /// A number that is NaN or infinite.
    NotFinite {
        /// The option.
        option: String,
        /// The value.
        value: Real,
    },
    /// A number outside the option's range.
    OutOfRange {
        /// The option.
        option: String,
        /// The least value allowed.
        low: Real,
        /// The greatest value allowed.
        high: Real,
        /// The value.
        value: Real,
    },
    /// A number that must be positive is not.
    NotPositive {
        /// The option.
        option: String,
        /// The value.
        value: Real,
    },
    /// The band's LOW exceeds its HIGH.
    BandOrder {
        /// LOW (m).
        low: Real,
        /// HIGH (m).
        high: Real,
    },
    /// The options ask for no UAV, or for more than a scenario may hold.
    Count {
        /// The family.
        family: Family,
        /// UAVs asked for.
        count: usize,
    },
    /// A random family could not place every UAV at least 1.5 separations apart.
    NotPlaced {
        /// The family.
        family: Family,
        /// UAVs placed.
        placed: usize,
        /// UAVs asked for.
        wanted: usize,
    },
    /// The options make a scenario that fails validation.
    Invalid {
        /// The family.
        family: Family,
        /// What is wrong with the scenario.
        problems: Vec<Problem>,
    },
}

impl OptionError {
    /// The message, with every option name spelled by `spell` (`--distance-m` on the command
    /// line, `distance_m` in Python); [`fmt::Display`] uses the names as they are.
    pub fn message(&self, spell: impl Fn(&str) -> String) -> String {
        match self {
            OptionError::NotAccepted { option, family } => {
                let allowed: Vec<String> = family.options().iter().map(|o| spell(o)).collect();
                format!(
                    "{} does not apply to the {family} family (its options: {})",
                    spell(option),
                    if allowed.is_empty() {
                        "none".to_owned()
                    } else {
                        allowed.join(", ")
                    }
                )
            }
            OptionError::Kind { option, expected } => format!(
                "{}: expected {}",
                spell(option),
                match expected {
                    OptionKind::Number => "a number",
                    OptionKind::Count => "a whole number ≥ 0",
                    OptionKind::Band => "a pair (LOW, HIGH) of numbers (m)",
                }
            ),
            OptionError::NotFinite { option, value } => {
                format!("{} must be a finite number, got {value}", spell(option))
            }
            OptionError::OutOfRange {
                option,
                low,
                high,
                value,
            } => format!(
                "{} must be within [{low}, {high}], got {value}",
                spell(option)
            ),
            OptionError::NotPositive { option, value } => {
                format!("{} must be > 0, got {value}", spell(option))
            }
            OptionError::BandOrder { low, high } => format!(
                "{}: LOW ({low}) must not exceed HIGH ({high})",
                spell("band-m")
            ),
            OptionError::Count { family, count } => format!(
                "the {family} scenario would hold {count} UAVs; give between 1 and {MAX_UAVS}"
            ),
            OptionError::NotPlaced {
                family,
                placed,
                wanted,
            } => format!(
                "could place only {placed} of {wanted} UAVs at least 1.5 separations apart; {}",
                if *family == Family::RandomCircle {
                    format!("enlarge {} or lower {}", spell("radius-m"), spell("n"))
                } else {
                    format!("lower {} or {}", spell("density"), spell("n"))
                }
            ),
            OptionError::Invalid { family, problems } => {
                let lines: Vec<String> = problems.iter().map(|p| format!("  {p}")).collect();
                format!(
                    "these options make an invalid {family} scenario:\n{}",
                    lines.join("\n")
                )
            }
        }
    }
}

impl fmt::Display for OptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message(str::to_owned))
    }
}

impl std::error::Error for OptionError {}

/// The options given, checked, by canonical name; a later value of one option replaces an
/// earlier one.
#[derive(Default)]
struct Given {
    numbers: Vec<(&'static str, Real)>,
    counts: Vec<(&'static str, usize)>,
    band: Option<(Real, Real)>,
    band_low: Option<Real>,
    band_high: Option<Real>,
}

impl Given {
    fn number(&self, name: &str) -> Option<Real> {
        self.numbers
            .iter()
            .rev()
            .find(|(n, _)| *n == name)
            .map(|p| p.1)
    }

    fn count(&self, name: &str) -> Option<usize> {
        self.counts
            .iter()
            .rev()
            .find(|(n, _)| *n == name)
            .map(|p| p.1)
    }

    fn set(&self, name: &str, slot: &mut Real) {
        if let Some(v) = self.number(name) {
            *slot = v;
        }
    }

    /// The band: `band-m`, then its old spellings' LOW and HIGH over it.
    fn set_band(&self, band: &mut (Real, Real)) -> Result<(), OptionError> {
        if let Some(b) = self.band {
            *band = b;
        }
        band.0 = self.band_low.unwrap_or(band.0);
        band.1 = self.band_high.unwrap_or(band.1);
        if band.0 > band.1 {
            return Err(OptionError::BandOrder {
                low: band.0,
                high: band.1,
            });
        }
        Ok(())
    }
}

/// `value` checked for option `option`: finite, then within its range.
fn check_number(option: &str, value: Real) -> Result<Real, OptionError> {
    if !value.is_finite() {
        return Err(OptionError::NotFinite {
            option: option.to_owned(),
            value,
        });
    }
    let (low, high) = range(option);
    if !(low..=high).contains(&value) {
        return Err(OptionError::OutOfRange {
            option: option.to_owned(),
            low,
            high,
            value,
        });
    }
    Ok(value)
}

impl Generator {
    /// The family's defaults with `options` set, each checked (in the order given): the family
    /// takes it, its value is finite and within range; then every positive option is > 0, the
    /// band's LOW does not exceed its HIGH, and the count of UAVs is between 1 and
    /// [`MAX_UAVS`]. Names are those of [`Family::options`] (`_` may stand for `-`). `n` sets
    /// both `rows` and `cols` of a grid, which they then override. The random families keep
    /// their default seed; [`Self::generate`] draws with the seed asked for.
    ///
    /// # Errors
    /// The first option refused, naming it and its bound.
    pub fn with_options(
        family: Family,
        options: &[(&str, OptionValue)],
    ) -> Result<Self, OptionError> {
        let allowed = family.options();
        let mut given = Given::default();
        for &(name, value) in options {
            let spec = lookup(name)
                .filter(|s| allowed.contains(&s.canonical))
                .ok_or_else(|| OptionError::NotAccepted {
                    option: lookup(name).map_or_else(|| name.to_owned(), |s| s.canonical.into()),
                    family,
                })?;
            let option = spec.canonical;
            match (spec.kind, value) {
                (OptionKind::Number, OptionValue::Number(v)) => {
                    let v = check_number(option, v)?;
                    match spec.name {
                        "altitude-min-m" => given.band_low = Some(v),
                        "altitude-max-m" => given.band_high = Some(v),
                        _ => given.numbers.push((option, v)),
                    }
                }
                (OptionKind::Count, OptionValue::Count(c)) => given.counts.push((option, c)),
                (OptionKind::Band, OptionValue::Band(low, high)) => {
                    given.band = Some((check_number(option, low)?, check_number(option, high)?));
                }
                (expected, _) => {
                    return Err(OptionError::Kind {
                        option: option.to_owned(),
                        expected,
                    });
                }
            }
        }
        for &(name, value) in options {
            if let (Some(spec), OptionValue::Number(v)) = (lookup(name), value)
                && spec.positive
                && v <= 0.0
            {
                return Err(OptionError::NotPositive {
                    option: spec.canonical.to_owned(),
                    value: v,
                });
            }
        }
        let mut g = Generator::default_for(family);
        match &mut g {
            Generator::HeadOn(o) => {
                given.set("distance-m", &mut o.distance_m);
                given.set("offset-m", &mut o.offset_m);
                given.set("altitude-m", &mut o.altitude_m);
            }
            Generator::Crossing(o) => {
                given.set("distance-m", &mut o.distance_m);
                given.set("angle-deg", &mut o.angle_deg);
                given.set("altitude-m", &mut o.altitude_m);
            }
            Generator::Overtake(o) => {
                given.set("gap-m", &mut o.gap_m);
                given.set("slow-mps", &mut o.slow_mps);
                given.set("fast-mps", &mut o.fast_mps);
                given.set("altitude-m", &mut o.altitude_m);
            }
            Generator::ClimbThrough(o) => {
                given.set("distance-m", &mut o.distance_m);
                given.set("level-m", &mut o.level_m);
                given.set("climb-m", &mut o.climb_m);
            }
            Generator::Circle(o) => {
                o.n = given.count("n").unwrap_or(o.n);
                given.set("radius-m", &mut o.radius_m);
                given.set("altitude-m", &mut o.altitude_m);
            }
            Generator::RandomCircle(o) => {
                o.n = given.count("n").unwrap_or(o.n);
                given.set("radius-m", &mut o.radius_m);
                given.set_band(&mut o.altitude_m)?;
                if let Some(j) = given.number("goal-jitter-deg") {
                    o.goal_jitter_rad = j.abs().to_radians();
                }
            }
            Generator::RandomAirspace(o) => {
                o.n = given.count("n").unwrap_or(o.n);
                given.set("density", &mut o.density_per_km2);
                given.set("route-m", &mut o.route_m);
                given.set_band(&mut o.altitude_m)?;
            }
            Generator::Streams(o) => {
                o.per_flow = given.count("n").unwrap_or(o.per_flow);
                o.flows = given.count("flows").unwrap_or(o.flows);
                given.set("angle-deg", &mut o.angle_deg);
                given.set("spacing-m", &mut o.spacing_m);
                given.set("distance-m", &mut o.distance_m);
                given.set("altitude-m", &mut o.altitude_m);
                given.set("altitude-step-m", &mut o.altitude_step_m);
            }
            Generator::Grid(o) => {
                if let Some(n) = given.count("n") {
                    o.rows = n;
                    o.cols = n;
                }
                o.rows = given.count("rows").unwrap_or(o.rows);
                o.cols = given.count("cols").unwrap_or(o.cols);
                given.set("spacing-m", &mut o.spacing_m);
                given.set("lead-m", &mut o.lead_m);
                given.set("altitude-m", &mut o.altitude_m);
            }
        }
        let count = g.uav_count();
        if count == 0 || count > MAX_UAVS {
            return Err(OptionError::Count { family, count });
        }
        Ok(g)
    }

    /// The scenario, checked: the random families drawn with `seed`, which is also its
    /// `params.seed`; refused when a random family could not place every UAV asked for (a
    /// scenario with fewer than asked is not the one asked for) or the scenario is invalid.
    ///
    /// # Errors
    /// [`OptionError::NotPlaced`], [`OptionError::Invalid`].
    pub fn generate(&self, seed: u64) -> Result<Scenario, OptionError> {
        let mut g = self.clone();
        match &mut g {
            Generator::RandomCircle(o) => o.seed = seed,
            Generator::RandomAirspace(o) => o.seed = seed,
            _ => {}
        }
        let mut scenario = g.build();
        scenario.params.seed = seed;
        let family = g.family();
        let wanted = g.uav_count();
        if scenario.uavs.len() < wanted {
            return Err(OptionError::NotPlaced {
                family,
                placed: scenario.uavs.len(),
                wanted,
            });
        }
        let problems = scenario.validate();
        if !problems.is_empty() {
            return Err(OptionError::Invalid { family, problems });
        }
        Ok(scenario)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A value each option takes alone, for every family that takes it.
    fn sample(name: &str) -> OptionValue {
        match option_kind(name) {
            Some(OptionKind::Count) => OptionValue::Count(3),
            Some(OptionKind::Band) => OptionValue::Band(100.0, 200.0),
            _ => OptionValue::Number(50.0),
        }
    }

    #[test]
    fn every_family_takes_its_options_and_refuses_the_others() {
        let every: Vec<&str> = OPTIONS.iter().map(|s| s.canonical).collect();
        for family in Family::ALL {
            assert_eq!(
                Generator::with_options(family, &[]),
                Ok(Generator::default_for(family))
            );
            for &name in &every {
                let got = Generator::with_options(family, &[(name, sample(name))]);
                if family.options().contains(&name) {
                    assert!(got.is_ok(), "{family} {name}: {got:?}");
                } else {
                    assert_eq!(
                        got,
                        Err(OptionError::NotAccepted {
                            option: name.to_owned(),
                            family
                        }),
                        "{family} {name}"
                    );
                }
            }
        }
    }

    #[test]
    fn options_set_the_family_fields() {
        let g = Generator::with_options(
            Family::Crossing,
            &[
                ("angle_deg", OptionValue::Number(60.0)),
                ("distance-m", OptionValue::Number(1500.0)),
            ],
        );
        let Ok(Generator::Crossing(o)) = g else {
            panic!("{g:?}")
        };
        assert_eq!((o.angle_deg, o.distance_m), (60.0, 1500.0));
        // n sets both sides of a grid, rows and cols override it, in whatever order given.
        let g = Generator::with_options(
            Family::Grid,
            &[
                ("rows", OptionValue::Count(2)),
                ("n", OptionValue::Count(5)),
            ],
        );
        let Ok(Generator::Grid(o)) = g else {
            panic!("{g:?}")
        };
        assert_eq!((o.rows, o.cols), (2, 5));
        // The old spellings of the band set its ends over band-m.
        let g = Generator::with_options(
            Family::RandomCircle,
            &[
                ("band-m", OptionValue::Band(100.0, 200.0)),
                ("altitude-max-m", OptionValue::Number(300.0)),
                ("goal-jitter-deg", OptionValue::Number(-10.0)),
            ],
        );
        let Ok(Generator::RandomCircle(o)) = g else {
            panic!("{g:?}")
        };
        assert_eq!(o.altitude_m, (100.0, 300.0));
        assert!((o.goal_jitter_rad - 10f64.to_radians()).abs() < 1e-15);
    }

    #[test]
    fn a_bound_violated_names_the_option_and_the_bound() {
        let refuse = |family, name, value| {
            Generator::with_options(family, &[(name, value)])
                .expect_err(name)
                .to_string()
        };
        use OptionValue::{Band, Count, Number};
        assert_eq!(
            refuse(Family::Crossing, "angle-deg", Number(400.0)),
            "angle-deg must be within [-360, 360], got 400"
        );
        assert_eq!(
            refuse(Family::Overtake, "fast-mps", Number(2000.0)),
            "fast-mps must be within [0.1, 1000], got 2000"
        );
        assert_eq!(
            refuse(Family::HeadOn, "altitude-m", Number(2e5)),
            "altitude-m must be within [-1000, 100000], got 200000"
        );
        assert_eq!(
            refuse(Family::RandomAirspace, "density", Number(1e-4)),
            "density must be within [0.001, 10000], got 0.0001"
        );
        assert_eq!(
            refuse(Family::Circle, "radius-m", Number(-5.0)),
            "radius-m must be > 0, got -5"
        );
        assert_eq!(
            refuse(Family::Circle, "radius-m", Number(f64::NAN)),
            "radius-m must be a finite number, got NaN"
        );
        assert_eq!(
            refuse(Family::RandomCircle, "goal-jitter-deg", Number(-190.0)),
            "goal-jitter-deg must be within [-180, 180], got -190"
        );
        assert_eq!(
            refuse(Family::RandomAirspace, "band-m", Band(500.0, 2e5)),
            "band-m must be within [-1000, 100000], got 200000"
        );
        assert_eq!(
            refuse(Family::RandomAirspace, "band-m", Band(-5000.0, 100.0)),
            "band-m must be within [-1000, 100000], got -5000"
        );
        assert_eq!(
            refuse(Family::RandomCircle, "altitude-max-m", Number(2e5)),
            "band-m must be within [-1000, 100000], got 200000"
        );
        assert_eq!(
            refuse(Family::RandomAirspace, "band-m", Band(100.0, f64::INFINITY)),
            "band-m must be a finite number, got inf"
        );
        assert_eq!(
            refuse(Family::RandomAirspace, "band-m", Band(900.0, 800.0)),
            "band-m: LOW (900) must not exceed HIGH (800)"
        );
        assert_eq!(
            refuse(Family::RandomAirspace, "altitude-min-m", Number(900.0)),
            "band-m: LOW (900) must not exceed HIGH (800)"
        );
        assert_eq!(
            refuse(Family::HeadOn, "altitude-min-m", Number(5.0)),
            "band-m does not apply to the head-on family \
             (its options: distance-m, offset-m, altitude-m)"
        );
        assert_eq!(
            refuse(Family::Circle, "n", Count(0)),
            format!("the circle scenario would hold 0 UAVs; give between 1 and {MAX_UAVS}")
        );
        assert_eq!(
            refuse(Family::Grid, "rows", Number(2.0)),
            "rows: expected a whole number ≥ 0"
        );
        // Every positive option refuses 0, named: by its range where that excludes 0.
        for family in Family::ALL {
            for &name in family.options() {
                if lookup(name).is_some_and(|s| s.positive) {
                    let (low, high) = range(name);
                    let want = if low > 0.0 {
                        format!("{name} must be within [{low}, {high}], got 0")
                    } else {
                        format!("{name} must be > 0, got 0")
                    };
                    assert_eq!(refuse(family, name, Number(0.0)), want);
                }
            }
        }
        // Range checks come before positive checks, in the order given.
        let e = Generator::with_options(
            Family::Crossing,
            &[("distance-m", Number(-5.0)), ("angle-deg", Number(1000.0))],
        );
        assert!(
            matches!(e, Err(OptionError::OutOfRange { ref option, .. }) if option == "angle-deg")
        );
    }

    #[test]
    fn messages_spell_the_names_as_the_caller_does() {
        let e = Generator::with_options(Family::HeadOn, &[("n", OptionValue::Count(4))])
            .expect_err("head-on has no n");
        assert_eq!(
            e.message(|n| format!("--{n}")),
            "--n does not apply to the head-on family \
             (its options: --distance-m, --offset-m, --altitude-m)"
        );
        assert_eq!(
            e.message(|n| n.replace('-', "_")),
            "n does not apply to the head-on family (its options: distance_m, offset_m, altitude_m)"
        );
    }

    #[test]
    fn generate_refuses_what_it_cannot_place_or_an_invalid_scenario() {
        let g = Generator::with_options(
            Family::RandomCircle,
            &[
                ("n", OptionValue::Count(500)),
                ("radius-m", OptionValue::Number(100.0)),
            ],
        )
        .expect("options in range");
        let e = g.generate(1).expect_err("500 UAVs do not fit");
        assert!(
            matches!(e, OptionError::NotPlaced { wanted: 500, placed, .. } if placed < 500),
            "{e:?}"
        );
        assert!(
            e.message(|n| format!("--{n}"))
                .ends_with("; enlarge --radius-m or lower --n"),
            "{e}"
        );
        let g =
            Generator::with_options(Family::Crossing, &[("angle-deg", OptionValue::Number(0.0))])
                .expect("0 is in range");
        let e = g.generate(1).expect_err("parallel tracks start too close");
        assert!(
            matches!(
                e,
                OptionError::Invalid {
                    family: Family::Crossing,
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(
            e.to_string()
                .starts_with("these options make an invalid crossing scenario:\n  ")
        );
        // The seed draws the random families and is params.seed.
        let g = Generator::default_for(Family::RandomCircle);
        let (a, b) = (g.generate(3).unwrap(), g.generate(4).unwrap());
        assert_eq!((a.params.seed, b.params.seed), (3, 4));
        assert_ne!(a.uavs, b.uavs);
        assert_eq!(a, g.generate(3).unwrap());
    }
}
