//! The columns of a `.daa` table: which quantity each heading names, its unit, and the
//! reading of one field as a number in SI units (degrees for angles).

use super::error::{DaaError, DaaErrorKind};
use super::units::{Dim, FT, NMI, Unit, parse_unit};
use crate::math::Real;

/// The columns this reader interprets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Role {
    Name,
    Lat,
    Lon,
    Alt,
    Sx,
    Sy,
    Sz,
    Vx,
    Vy,
    Vz,
    Trk,
    Gs,
    Time,
    Clock,
}

impl Role {
    /// The range of the column's values (after conversion to SI units, degrees for angles),
    /// if bounded beyond being finite; latitudes have their own error.
    pub(super) fn range(self) -> Option<((Real, Real), &'static str)> {
        use crate::scenario::{ALTITUDE_RANGE_M, MAX_HORIZONTAL_M, SPEED_RANGE_MPS};
        let speed = SPEED_RANGE_MPS.1;
        Some(match self {
            Role::Name | Role::Lat => return None,
            Role::Lon => ((-180.0, 360.0), "deg"),
            Role::Trk => ((-360.0, 720.0), "deg"),
            Role::Alt | Role::Sz => (ALTITUDE_RANGE_M, "m"),
            Role::Sx | Role::Sy => ((-MAX_HORIZONTAL_M, MAX_HORIZONTAL_M), "m"),
            Role::Vx | Role::Vy | Role::Vz | Role::Gs => ((-speed, speed), "m/s"),
            Role::Time | Role::Clock => ((-1e9, 1e9), "s"),
        })
    }

    pub(super) fn of(heading: &str) -> Option<Role> {
        Some(match heading {
            "name" | "aircraft" | "id" => Role::Name,
            "lat" | "latitude" => Role::Lat,
            "lon" | "long" | "longitude" => Role::Lon,
            "alt" | "altitude" => Role::Alt,
            "sx" => Role::Sx,
            "sy" => Role::Sy,
            "sz" => Role::Sz,
            "vx" => Role::Vx,
            "vy" => Role::Vy,
            "vz" | "vs" | "verticalspeed" | "hdot" => Role::Vz,
            "trk" | "track" => Role::Trk,
            "gs" | "groundspeed" | "groundspd" => Role::Gs,
            "time" | "tm" | "st" => Role::Time,
            "clock" => Role::Clock,
            _ => return None,
        })
    }

    /// The kind of unit the column takes and its default unit.
    pub(super) fn unit(self) -> (Dim, Unit) {
        let unit = |dim, factor| (dim, Unit { dim, factor });
        match self {
            Role::Name => unit(Dim::None, 1.0),
            Role::Lat | Role::Lon | Role::Trk => unit(Dim::Angle, 1.0),
            Role::Alt | Role::Sz => unit(Dim::Length, FT),
            Role::Sx | Role::Sy => unit(Dim::Length, NMI),
            Role::Vx | Role::Vy | Role::Gs => unit(Dim::Speed, NMI / 3600.0),
            Role::Vz => unit(Dim::Speed, FT / 60.0),
            Role::Time | Role::Clock => unit(Dim::Time, 1.0),
        }
    }
}

/// Where each interpreted column is, and its unit.
#[derive(Debug, Clone)]
pub(super) struct Layout {
    pub(super) headings: Vec<String>,
    index: [Option<usize>; 14],
    units: Vec<Option<Unit>>,
    pub(super) geographic: bool,
    pub(super) polar: bool,
    /// The column of the vertical position: `alt` or `sz`.
    pub(super) z: Role,
}

impl Layout {
    pub(super) fn col(&self, role: Role) -> Option<usize> {
        self.index[role as usize]
    }

    pub(super) fn from_header(headings: Vec<String>, line: usize) -> Result<Self, DaaError> {
        let mut index = [None; 14];
        for (i, h) in headings.iter().enumerate() {
            if let Some(role) = Role::of(h) {
                let slot = &mut index[role as usize];
                if slot.is_some() {
                    return Err(DaaError::at(line, DaaErrorKind::DuplicateColumn(h.clone())));
                }
                *slot = Some(i);
            }
        }
        let has = |r: Role| index[r as usize].is_some();
        // As DAIDALUS: geographic iff a latitude or longitude column, polar iff a track
        // column; the vertical position is `alt` or `sz`, whichever the frame's is if both.
        let geographic = has(Role::Lat) || has(Role::Lon);
        let euclidean = has(Role::Sx) || has(Role::Sy);
        if geographic && euclidean {
            return Err(DaaError::at(line, DaaErrorKind::MixedPositions));
        }
        let polar = has(Role::Trk);
        let (z_own, z_other, z_name) = if euclidean {
            (Role::Sz, Role::Alt, "sz")
        } else {
            (Role::Alt, Role::Sz, "alt")
        };
        let z = if has(z_own) || !has(z_other) {
            z_own
        } else {
            z_other
        };
        let mut required = vec![(Role::Name, "NAME")];
        if euclidean {
            required.extend([(Role::Sx, "sx"), (Role::Sy, "sy"), (z, z_name)]);
        } else {
            required.extend([(Role::Lat, "lat"), (Role::Lon, "lon"), (z, z_name)]);
        }
        if polar {
            required.extend([(Role::Trk, "trk"), (Role::Gs, "gs"), (Role::Vz, "vs")]);
        } else {
            required.extend([(Role::Vx, "vx"), (Role::Vy, "vy"), (Role::Vz, "vz")]);
        }
        if let Some((_, name)) = required.iter().find(|(r, _)| !has(*r)) {
            return Err(DaaError::at(line, DaaErrorKind::MissingColumn(name)));
        }
        let n = headings.len();
        Ok(Self {
            headings,
            index,
            units: vec![None; n],
            geographic: !euclidean,
            polar,
            z,
        })
    }

    /// The role of column `i`, if interpreted.
    pub(super) fn role_of(&self, i: usize) -> Option<Role> {
        Role::of(&self.headings[i]).filter(|r| self.col(*r) == Some(i))
    }

    /// Reads the units line `fields`.
    pub(super) fn set_units(&mut self, fields: &[&str], line: usize) -> Result<(), DaaError> {
        if fields.len() != self.headings.len() {
            return Err(DaaError::at(
                line,
                DaaErrorKind::UnitCount {
                    expected: self.headings.len(),
                    found: fields.len(),
                },
            ));
        }
        for (i, field) in fields.iter().enumerate() {
            let column = self.headings[i].clone();
            let unit = parse_unit(field).map_err(|()| {
                DaaError::at(
                    line,
                    DaaErrorKind::UnknownUnit {
                        column: column.clone(),
                        unit: (*field).to_string(),
                    },
                )
            })?;
            if let (Some(role), Some(unit)) = (self.role_of(i), unit) {
                let (dim, _) = role.unit();
                if role == Role::Name {
                    // Any unit on the name column is as good as none.
                    continue;
                }
                if unit.dim != dim {
                    return Err(DaaError::at(
                        line,
                        DaaErrorKind::WrongUnit {
                            column,
                            unit: (*field).to_string(),
                            expected: dim.article(),
                        },
                    ));
                }
            }
            self.units[i] = unit;
        }
        Ok(())
    }

    /// The value of column `role` in `fields`, in metres, degrees, m/s or seconds.
    pub(super) fn value(&self, fields: &[&str], role: Role, line: usize) -> Result<Real, DaaError> {
        let Some(i) = self.col(role) else {
            return Ok(0.0);
        };
        let text = fields[i];
        let not_a_number = || {
            DaaError::at(
                line,
                DaaErrorKind::NotANumber {
                    column: self.headings[i].clone(),
                    value: text.to_string(),
                },
            )
        };
        let raw = if role == Role::Clock {
            parse_clock(text).ok_or_else(not_a_number)?
        } else {
            parse_number(text).ok_or_else(not_a_number)?
        };
        let unit = self.units[i].unwrap_or(role.unit().1);
        let v = raw * unit.factor;
        if !v.is_finite() {
            return Err(not_a_number());
        }
        if let Some((range, unit)) = role.range()
            && !(range.0..=range.1).contains(&v)
        {
            return Err(DaaError::at(
                line,
                DaaErrorKind::OutOfRange {
                    column: self.headings[i].clone(),
                    value: v,
                    range,
                    unit,
                },
            ));
        }
        Ok(v)
    }
}

/// A finite decimal number (Rust's float syntax, without `inf`/`NaN`).
fn parse_number(s: &str) -> Option<Real> {
    let v: Real = s.parse().ok()?;
    v.is_finite().then_some(v)
}

/// `HH:MM:SS(.s)`, `MM:SS` or plain seconds, to seconds.
fn parse_clock(s: &str) -> Option<Real> {
    let mut total = 0.0;
    let parts: Vec<&str> = s.split(':').collect();
    if parts.len() > 3 {
        return None;
    }
    for p in &parts {
        total = total * 60.0 + parse_number(p)?;
    }
    total.is_finite().then_some(total)
}
