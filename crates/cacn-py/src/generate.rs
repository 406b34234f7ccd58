//! The options of `cacn.generate`, checked as `cacn generate` checks its flags: an option the
//! family does not take is refused (a typo must not give another scenario than the one asked
//! for), numbers are finite and within the range of what a scenario may hold, lengths,
//! speeds and densities positive, and the scenario is validated before it is handed back.
//!
//! The rules are those of the CLI's `cmd/generate.rs`, with the keyword names `distance_m`
//! for `--distance-m`.

use cacn::generate::{Family, Generator};
use cacn::scenario::{ALTITUDE_RANGE_M, MAX_HORIZONTAL_M, MAX_UAVS, SPEED_RANGE_MPS};

/// The value of one keyword option.
#[derive(Debug, Clone, Copy)]
pub enum OptionValue {
    /// A number.
    Number(f64),
    /// A whole number (`flows`, `rows`, `cols`).
    Count(usize),
    /// `band_m=(LOW, HIGH)`.
    Band(f64, f64),
}

/// Whether keyword `key` takes a whole number.
pub fn is_count(key: &str) -> bool {
    matches!(key, "flows" | "rows" | "cols")
}

/// The keywords each family takes (`n` and `seed` are arguments of their own).
fn accepted(family: Family) -> &'static [&'static str] {
    match family {
        Family::HeadOn => &["distance_m", "offset_m", "altitude_m"],
        Family::Crossing => &["distance_m", "angle_deg", "altitude_m"],
        Family::Overtake => &["gap_m", "slow_mps", "fast_mps", "altitude_m"],
        Family::ClimbThrough => &["distance_m", "level_m", "climb_m"],
        Family::Circle => &["n", "radius_m", "altitude_m"],
        Family::RandomCircle => &["n", "radius_m", "band_m", "goal_jitter_deg"],
        Family::RandomAirspace => &["n", "density", "route_m", "band_m"],
        Family::Streams => &[
            "n",
            "flows",
            "angle_deg",
            "spacing_m",
            "distance_m",
            "altitude_m",
            "altitude_step_m",
        ],
        Family::Grid => &["n", "rows", "cols", "spacing_m", "lead_m", "altitude_m"],
    }
}

/// The range of a numeric keyword (the CLI's ranges).
fn range(key: &str) -> (f64, f64) {
    match key {
        "altitude_m" | "level_m" | "band_m" => ALTITUDE_RANGE_M,
        "slow_mps" | "fast_mps" => SPEED_RANGE_MPS,
        "angle_deg" => (-360.0, 360.0),
        "goal_jitter_deg" => (-180.0, 180.0),
        "density" => (0.001, 10_000.0),
        _ => (-MAX_HORIZONTAL_M, MAX_HORIZONTAL_M),
    }
}

/// Keywords that must be positive.
const POSITIVE: [&str; 8] = [
    "distance_m",
    "radius_m",
    "spacing_m",
    "density",
    "route_m",
    "slow_mps",
    "fast_mps",
    "lead_m",
];

/// The scenario of `family` with `n`, `seed` and the options `given`, checked.
///
/// # Errors
/// A message naming the keyword (or the scenario's problems), for a `ValueError`.
pub fn generate(
    family: &str,
    n: Option<usize>,
    seed: Option<u64>,
    given: &[(String, OptionValue)],
) -> Result<cacn::Scenario, String> {
    let family: Family = family.parse()?;
    let allowed = accepted(family);
    if n.is_some() && !allowed.contains(&"n") {
        return Err(refused("n", family, allowed));
    }
    let mut numbers = std::collections::HashMap::new();
    let mut counts = std::collections::HashMap::new();
    let mut band = None;
    for (key, value) in given {
        if !allowed.contains(&key.as_str()) {
            return Err(refused(key, family, allowed));
        }
        let (lo, hi) = range(key);
        let check = |v: f64| {
            if !v.is_finite() {
                Err(format!("{key} must be a finite number, got {v}"))
            } else if !(lo..=hi).contains(&v) {
                Err(format!("{key} must be within [{lo}, {hi}], got {v}"))
            } else if POSITIVE.contains(&key.as_str()) && v <= 0.0 {
                Err(format!("{key} must be > 0, got {v}"))
            } else {
                Ok(v)
            }
        };
        match *value {
            OptionValue::Number(v) => {
                numbers.insert(key.as_str(), check(v)?);
            }
            OptionValue::Count(c) => {
                counts.insert(key.as_str(), c);
            }
            OptionValue::Band(a, b) => {
                let (a, b) = (check(a)?, check(b)?);
                if a > b {
                    return Err(format!("band_m: LOW ({a}) must not exceed HIGH ({b})"));
                }
                band = Some((a, b));
            }
        }
    }
    let num = |key: &str, slot: &mut f64| {
        if let Some(&v) = numbers.get(key) {
            *slot = v;
        }
    };
    let seed_value = seed.unwrap_or(1);
    let mut g = Generator::default_for(family);
    match &mut g {
        Generator::HeadOn(o) => {
            num("distance_m", &mut o.distance_m);
            num("offset_m", &mut o.offset_m);
            num("altitude_m", &mut o.altitude_m);
        }
        Generator::Crossing(o) => {
            num("distance_m", &mut o.distance_m);
            num("angle_deg", &mut o.angle_deg);
            num("altitude_m", &mut o.altitude_m);
        }
        Generator::Overtake(o) => {
            num("gap_m", &mut o.gap_m);
            num("slow_mps", &mut o.slow_mps);
            num("fast_mps", &mut o.fast_mps);
            num("altitude_m", &mut o.altitude_m);
        }
        Generator::ClimbThrough(o) => {
            num("distance_m", &mut o.distance_m);
            num("level_m", &mut o.level_m);
            num("climb_m", &mut o.climb_m);
        }
        Generator::Circle(o) => {
            o.n = n.unwrap_or(o.n);
            num("radius_m", &mut o.radius_m);
            num("altitude_m", &mut o.altitude_m);
        }
        Generator::RandomCircle(o) => {
            o.n = n.unwrap_or(o.n);
            o.seed = seed_value;
            num("radius_m", &mut o.radius_m);
            if let Some(b) = band {
                o.altitude_m = b;
            }
            if let Some(&j) = numbers.get("goal_jitter_deg") {
                o.goal_jitter_rad = j.abs().to_radians();
            }
        }
        Generator::RandomAirspace(o) => {
            o.n = n.unwrap_or(o.n);
            o.seed = seed_value;
            num("density", &mut o.density_per_km2);
            num("route_m", &mut o.route_m);
            if let Some(b) = band {
                o.altitude_m = b;
            }
        }
        Generator::Streams(o) => {
            o.per_flow = n.unwrap_or(o.per_flow);
            o.flows = counts.get("flows").copied().unwrap_or(o.flows);
            num("angle_deg", &mut o.angle_deg);
            num("spacing_m", &mut o.spacing_m);
            num("distance_m", &mut o.distance_m);
            num("altitude_m", &mut o.altitude_m);
            num("altitude_step_m", &mut o.altitude_step_m);
        }
        Generator::Grid(o) => {
            if let Some(n) = n {
                o.rows = n;
                o.cols = n;
            }
            o.rows = counts.get("rows").copied().unwrap_or(o.rows);
            o.cols = counts.get("cols").copied().unwrap_or(o.cols);
            num("spacing_m", &mut o.spacing_m);
            num("lead_m", &mut o.lead_m);
            num("altitude_m", &mut o.altitude_m);
        }
    }
    let wanted = g.uav_count();
    if wanted == 0 || wanted > MAX_UAVS {
        return Err(format!(
            "the {family} scenario would hold {wanted} UAVs; give between 1 and {MAX_UAVS}"
        ));
    }
    let mut scenario = g.build();
    scenario.params.seed = seed.unwrap_or(scenario.params.seed);
    if scenario.uavs.len() < wanted {
        return Err(format!(
            "could place only {} of {wanted} UAVs at least 1.5 separations apart; {}",
            scenario.uavs.len(),
            if family == Family::RandomCircle {
                "enlarge radius_m or lower n"
            } else {
                "lower density or n"
            }
        ));
    }
    let problems = scenario.validate();
    if !problems.is_empty() {
        let lines: Vec<String> = problems.iter().map(|p| format!("  {p}")).collect();
        return Err(format!(
            "these options make an invalid {family} scenario:\n{}",
            lines.join("\n")
        ));
    }
    Ok(scenario)
}

fn refused(key: &str, family: Family, allowed: &[&str]) -> String {
    format!(
        "{key} does not apply to the {family} family (its options: {})",
        if allowed.is_empty() {
            "none".to_owned()
        } else {
            allowed.join(", ")
        }
    )
}
