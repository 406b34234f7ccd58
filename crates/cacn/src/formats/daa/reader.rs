//! The reader: lines to fields, the parameters, header and units lines, rows to aircraft
//! states, rows grouped into snapshots by time; and the file's size guard.

use std::collections::HashMap;
use std::path::Path;

use super::error::{DaaError, DaaErrorKind};
use super::layout::{Layout, Role};
use super::model::{DaaAircraft, DaaPosition, DaaSnapshot, DaaTrace};
use super::units::parse_unit;
use crate::geo::GeoPoint;
use crate::math::{Real, Vec3};

/// The fields of a line: split at runs of `,`, `;`, space and tab.
fn fields(line: &str) -> Vec<&str> {
    line.split([',', ';', ' ', '\t'])
        .filter(|f| !f.is_empty())
        .collect()
}

/// Whether a line after the header is a units line: a bracketed field, or only unit names.
fn is_units_line(fs: &[&str]) -> bool {
    fs.iter().any(|f| f.starts_with('['))
        || (!fs.is_empty() && fs.iter().all(|f| matches!(parse_unit(f), Ok(Some(_)))))
}

/// Parses the text of a `.daa` file.
///
/// # Errors
/// A [`DaaError`] with the line of the first problem (see the module documentation).
///
/// # Complexity
/// O(n log n) time for n rows (the sort by time), O(n) space.
///
/// # Examples
/// ```
/// use cacn::formats::daa::parse_daa;
/// let text = "NAME sx sy sz vx vy vz time\n\
///             [none] [m] [m] [m] [m/s] [m/s] [m/s] [s]\n\
///             own 0 0 100 10 0 0 0\n\
///             intr 1000 0 100 -10 0 0 0\n";
/// let trace = parse_daa(text).unwrap();
/// assert_eq!(trace.snapshots.len(), 1);
/// assert_eq!(trace.snapshots[0].aircraft[1].name, "intr");
/// let bad = parse_daa("NAME sx sy sz vx vy vz time\n[none] [m] [furlong] [m] [m/s] [m/s] [m/s] [s]\n");
/// assert_eq!(bad.unwrap_err().line, Some(2));
/// ```
pub fn parse_daa(text: &str) -> Result<DaaTrace, DaaError> {
    let mut parameters = Vec::new();
    let mut layout: Option<Layout> = None;
    let mut units_seen = false;
    let mut names: HashMap<String, usize> = HashMap::new();
    let mut rows: Vec<(Real, usize, DaaAircraft)> = Vec::new();
    let mut previous_name: Option<String> = None;

    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let Some(lay) = layout.as_mut() else {
            if let Some((key, value)) = content.split_once('=') {
                parameters.push((key.trim().to_ascii_lowercase(), value.trim().to_string()));
                continue;
            }
            let headings = fields(content)
                .iter()
                .map(|h| h.to_ascii_lowercase())
                .collect();
            layout = Some(Layout::from_header(headings, line)?);
            continue;
        };
        let fs = fields(content);
        if !units_seen {
            units_seen = true;
            if is_units_line(&fs) {
                lay.set_units(&fs, line)?;
                continue;
            }
        }
        if fs.len() != lay.headings.len() {
            return Err(DaaError::at(
                line,
                DaaErrorKind::FieldCount {
                    expected: lay.headings.len(),
                    found: fs.len(),
                },
            ));
        }
        rows.push(read_row(lay, &fs, line, &mut previous_name, &mut names)?);
    }
    let Some(lay) = layout else {
        return Err(DaaError {
            line: None,
            kind: DaaErrorKind::NoHeader,
        });
    };
    let snapshots = group_by_time(rows);
    check_horizon(&snapshots)?;
    Ok(DaaTrace {
        parameters,
        geographic: lay.geographic,
        snapshots,
    })
}

/// Every geographic aircraft less than 90° of arc from its snapshot's ownship (see
/// [`DaaErrorKind::BeyondHorizon`]); the arc on a sphere, which is within a fraction of a
/// degree of the ellipsoid's.
fn check_horizon(snapshots: &[DaaSnapshot]) -> Result<(), DaaError> {
    let unit = |g: &GeoPoint| {
        let (lat, lon) = (g.lat_deg.to_radians(), g.lon_deg.to_radians());
        Vec3::new(lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin())
    };
    for s in snapshots {
        let Some((own, others)) = s.aircraft.split_first() else {
            continue;
        };
        let DaaPosition::Geodetic(o) = own.position else {
            continue;
        };
        let uo = unit(&o);
        for a in others {
            if let DaaPosition::Geodetic(g) = a.position {
                let ua = unit(&g);
                let arc = ua.cross(uo).length().atan2(ua.dot(uo)).to_degrees();
                if arc >= 90.0 {
                    return Err(DaaError::at(
                        a.line,
                        DaaErrorKind::BeyondHorizon {
                            name: a.name.clone(),
                            ownship: own.name.clone(),
                            arc_deg: arc,
                        },
                    ));
                }
            }
        }
    }
    Ok(())
}

/// One data row: its time, the index of its aircraft's name and its state.
fn read_row(
    lay: &Layout,
    fs: &[&str],
    line: usize,
    previous_name: &mut Option<String>,
    names: &mut HashMap<String, usize>,
) -> Result<(Real, usize, DaaAircraft), DaaError> {
    let name_field = lay.col(Role::Name).map_or("", |i| fs[i]);
    let name = if name_field == "\"" {
        previous_name
            .clone()
            .ok_or_else(|| DaaError::at(line, DaaErrorKind::NoPreviousName))?
    } else {
        name_field.to_string()
    };
    *previous_name = Some(name.clone());
    let next = names.len();
    let order = *names.entry(name.clone()).or_insert(next);
    let v = |role| lay.value(fs, role, line);
    let t = if lay.col(Role::Clock).is_some() {
        v(Role::Clock)?
    } else {
        v(Role::Time)?
    };
    let position = if lay.geographic {
        let lat = v(Role::Lat)?;
        if lat.abs() > 90.0 {
            return Err(DaaError::at(line, DaaErrorKind::LatitudeOutOfRange(lat)));
        }
        DaaPosition::Geodetic(GeoPoint::new(lat, v(Role::Lon)?, v(lay.z)?))
    } else {
        DaaPosition::Euclidean(Vec3::new(v(Role::Sx)?, v(Role::Sy)?, v(lay.z)?))
    };
    let velocity = if lay.polar {
        let (s, c) = v(Role::Trk)?.to_radians().sin_cos();
        let gs = v(Role::Gs)?;
        Vec3::new(gs * s, gs * c, v(Role::Vz)?)
    } else {
        Vec3::new(v(Role::Vx)?, v(Role::Vy)?, v(Role::Vz)?)
    };
    Ok((
        t,
        order,
        DaaAircraft {
            name,
            position,
            velocity,
            line,
        },
    ))
}

/// Snapshots in increasing time, aircraft by first appearance, the last row of an aircraft at
/// a time winning.
fn group_by_time(mut rows: Vec<(Real, usize, DaaAircraft)>) -> Vec<DaaSnapshot> {
    // Stable: rows of one aircraft at one time keep file order, so the last is the latest.
    rows.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut snapshots: Vec<DaaSnapshot> = Vec::new();
    let mut last_order: Option<usize> = None;
    for (t, order, aircraft) in rows {
        match snapshots.last_mut() {
            Some(s) if s.t_s == t => {
                if last_order == Some(order) {
                    if let Some(slot) = s.aircraft.last_mut() {
                        *slot = aircraft;
                    }
                } else {
                    s.aircraft.push(aircraft);
                }
            }
            _ => snapshots.push(DaaSnapshot {
                t_s: t,
                aircraft: vec![aircraft],
            }),
        }
        last_order = Some(order);
    }
    snapshots
}

/// Reads and parses a `.daa` file.
///
/// # Errors
/// [`DaaErrorKind::Io`] when the file cannot be read or is not UTF-8 text, otherwise as
/// [`parse_daa`].
pub fn load_daa(path: impl AsRef<Path>) -> Result<DaaTrace, DaaError> {
    use std::io::Read;
    let io = |message: String| DaaError {
        line: None,
        kind: DaaErrorKind::Io(message),
    };
    let file = std::fs::File::open(path.as_ref()).map_err(|e| io(e.to_string()))?;
    let mut bytes = Vec::new();
    file.take(MAX_DAA_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| io(e.to_string()))?;
    if bytes.len() as u64 > MAX_DAA_BYTES {
        return Err(io(format!(
            "larger than {} MiB: not a .daa trace this reader takes",
            MAX_DAA_BYTES >> 20
        )));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        io(format!(
            "not UTF-8 text (byte {} of the file)",
            e.utf8_error().valid_up_to()
        ))
    })?;
    parse_daa(&text)
}

/// The largest `.daa` file read (64 MiB, about a million rows): a guard against a device or
/// a huge unrelated file; parsing takes about three bytes of memory per byte of text.
pub const MAX_DAA_BYTES: u64 = 64 << 20;
