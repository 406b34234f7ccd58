//! The units a `.daa` file may name, each with its kind and its factor to SI (degrees for
//! angles).

use crate::math::Real;

/// The physical kind of a unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Dim {
    Length,
    Angle,
    Speed,
    Time,
    None,
    Other,
}

impl Dim {
    pub(super) fn article(self) -> &'static str {
        match self {
            Dim::Length => "a length",
            Dim::Angle => "an angle",
            Dim::Speed => "a speed",
            Dim::Time => "a time",
            Dim::None => "unitless",
            Dim::Other => "a unit",
        }
    }
}

/// A unit: its kind and the factor to metres, degrees, m/s or seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Unit {
    pub(super) dim: Dim,
    pub(super) factor: Real,
}

pub(super) const FT: Real = 0.3048;
pub(super) const NMI: Real = 1852.0;

/// The unit named `s` (brackets and case ignored), `Ok(None)` for "unspecified" (the
/// column's default), `Err(())` when unknown.
pub(super) fn parse_unit(s: &str) -> Result<Option<Unit>, ()> {
    let inner = s
        .trim()
        .trim_start_matches('[')
        .trim_end_matches(']')
        .trim();
    let u = |dim, factor| Ok(Some(Unit { dim, factor }));
    match inner.to_ascii_lowercase().as_str() {
        "unspecified" | "internal" => Ok(None),
        "" | "-" | "unitless" | "none" => u(Dim::None, 1.0),
        "m" | "meter" | "metre" | "meters" | "metres" => u(Dim::Length, 1.0),
        "km" | "kilometer" | "kilometre" => u(Dim::Length, 1000.0),
        "mm" => u(Dim::Length, 0.001),
        "ft" | "foot" | "feet" => u(Dim::Length, FT),
        "in" | "inch" => u(Dim::Length, FT / 12.0),
        "yard" | "yd" => u(Dim::Length, 3.0 * FT),
        "nmi" | "nm" | "nautical_mile" => u(Dim::Length, NMI),
        "mi" | "mile" => u(Dim::Length, 5280.0 * FT),
        "deg" | "degree" | "degrees" | "°" => u(Dim::Angle, 1.0),
        "rad" | "radian" | "radians" => u(Dim::Angle, 180.0 / std::f64::consts::PI),
        "m/s" | "mps" | "meter_per_second" | "metre_per_second" => u(Dim::Speed, 1.0),
        "knot" | "knots" | "kn" | "kt" | "kts" => u(Dim::Speed, NMI / 3600.0),
        "fpm" | "ft/min" | "foot_per_minute" | "feet_per_minute" => u(Dim::Speed, FT / 60.0),
        "ft/s" | "fps" | "foot_per_second" | "feet_per_second" | "feet/second" => u(Dim::Speed, FT),
        "km/h" | "kph" | "kmph" | "kilometer_per_hour" | "kilometre_per_hour" => {
            u(Dim::Speed, 1000.0 / 3600.0)
        }
        "mph" => u(Dim::Speed, 5280.0 * FT / 3600.0),
        "nmi/s" | "nm/s" | "nautical_mile_per_second" => u(Dim::Speed, NMI),
        "s" | "sec" | "second" | "seconds" => u(Dim::Time, 1.0),
        "ms" => u(Dim::Time, 0.001),
        "min" | "minute" | "minutes" => u(Dim::Time, 60.0),
        "h" | "hr" | "hour" | "hours" => u(Dim::Time, 3600.0),
        "deg/s" | "degree/s" | "rad/s" | "deg/s^2" | "rad/s^2" | "m/s^2" | "ft/s^2" | "g"
        | "hz" => u(Dim::Other, 1.0),
        _ => Err(()),
    }
}
