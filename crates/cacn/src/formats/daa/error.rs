//! What is wrong with a `.daa` file, and on which line.

use std::fmt;

use crate::math::Real;

/// What is wrong with a `.daa` file.
#[derive(Debug, Clone, PartialEq)]
pub enum DaaErrorKind {
    /// The file could not be read.
    Io(String),
    /// The file has no header line.
    NoHeader,
    /// A required column is absent.
    MissingColumn(&'static str),
    /// Two columns have the same meaning.
    DuplicateColumn(String),
    /// Both geographic and Euclidean position columns are present.
    MixedPositions,
    /// A unit that is not known.
    UnknownUnit {
        /// The column.
        column: String,
        /// The unit as written.
        unit: String,
    },
    /// A known unit of the wrong kind for its column.
    WrongUnit {
        /// The column.
        column: String,
        /// The unit as written.
        unit: String,
        /// What the column needs: "a length", "an angle", …
        expected: &'static str,
    },
    /// The units line does not have one field per column.
    UnitCount {
        /// Columns in the header.
        expected: usize,
        /// Fields found.
        found: usize,
    },
    /// A row does not have one field per column.
    FieldCount {
        /// Columns in the header.
        expected: usize,
        /// Fields found.
        found: usize,
    },
    /// A field that should be a number is not one (or is not finite).
    NotANumber {
        /// The column.
        column: String,
        /// The field as written.
        value: String,
    },
    /// A latitude beyond ±90°.
    LatitudeOutOfRange(Real),
    /// A value outside the physically meaningful range of its column (in SI units, degrees
    /// for angles): a longitude beyond [-180, 360]°, a position beyond ±10,000 km, an
    /// altitude outside [-1 km, 100 km], a speed above 1000 m/s, a time beyond ±1e9 s.
    OutOfRange {
        /// The column.
        column: String,
        /// The value (SI units, degrees for angles).
        value: Real,
        /// The range it must lie in.
        range: (Real, Real),
        /// The unit of the value and range.
        unit: &'static str,
    },
    /// An aircraft a quarter of the Earth or more from the ownship: the orthographic
    /// projection onto the ownship's tangent plane folds the far hemisphere back onto the
    /// near one (an antipodal aircraft would land at range 0).
    BeyondHorizon {
        /// The aircraft.
        name: String,
        /// The ownship at that time.
        ownship: String,
        /// The angle between them at the Earth's centre (degrees).
        arc_deg: Real,
    },
    /// A `"` name on the first row: there is no previous name to repeat.
    NoPreviousName,
}

/// A problem with a `.daa` file, with the 1-based line where it is (`None` for the file as a
/// whole: unreadable, or without a header).
#[derive(Debug, Clone, PartialEq)]
pub struct DaaError {
    /// 1-based line.
    pub line: Option<usize>,
    /// What is wrong.
    pub kind: DaaErrorKind,
}

impl DaaError {
    pub(super) fn at(line: usize, kind: DaaErrorKind) -> Self {
        Self {
            line: Some(line),
            kind,
        }
    }
}

impl fmt::Display for DaaErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io(e) => write!(f, "cannot read: {e}"),
            Self::NoHeader => f.write_str("no header line naming the columns"),
            Self::MissingColumn(c) => write!(f, "missing column `{c}`"),
            Self::DuplicateColumn(c) => write!(f, "column `{c}` given twice"),
            Self::MixedPositions => f.write_str(
                "both geographic (lat/lon/alt) and Euclidean (sx/sy/sz) position columns",
            ),
            Self::UnknownUnit { column, unit } => {
                write!(f, "column `{column}`: unknown unit `{unit}`")
            }
            Self::WrongUnit {
                column,
                unit,
                expected,
            } => write!(f, "column `{column}`: unit `{unit}` is not {expected}"),
            Self::UnitCount { expected, found } => {
                write!(
                    f,
                    "units line has {found} fields, the header names {expected} columns"
                )
            }
            Self::FieldCount { expected, found } => {
                write!(
                    f,
                    "row has {found} fields, the header names {expected} columns"
                )
            }
            Self::NotANumber { column, value } => {
                write!(f, "column `{column}`: `{value}` is not a finite number")
            }
            Self::LatitudeOutOfRange(lat) => write!(f, "latitude {lat}° is beyond ±90°"),
            Self::OutOfRange {
                column,
                value,
                range,
                unit,
            } => write!(
                f,
                "column `{column}`: {value:e} {unit} is outside [{}, {}] {unit}",
                range.0, range.1
            ),
            Self::BeyondHorizon {
                name,
                ownship,
                arc_deg,
            } => write!(
                f,
                "aircraft `{name}` is {arc_deg:.1}° of arc from the ownship `{ownship}`: \
                 at 90° or more the tangent-plane projection folds back, so detection \
                 cannot place it"
            ),
            Self::NoPreviousName => f.write_str("name `\"` (same as above) on the first row"),
        }
    }
}

/// `line N: message`.
impl fmt::Display for DaaError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.line {
            write!(f, "line {line}: ")?;
        }
        self.kind.fmt(f)
    }
}

impl std::error::Error for DaaError {}
