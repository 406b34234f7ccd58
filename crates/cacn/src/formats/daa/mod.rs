//! The DAIDALUS `.daa` trace reader: aircraft states over time, as NASA's DAIDALUS and its
//! encounter sets record them.
//!
//! # Format
//! A table of comma-, semicolon-, space- or tab-separated fields (runs of separators count as
//! one). Everything from `#` to the end of a line is a comment; blank lines are skipped. Lines
//! of the form `key = value` before the table are parameters (kept, not interpreted). Then:
//!
//! 1. the header, naming the columns (case-insensitive);
//! 2. optionally, the units of each column, in brackets (`[deg]`, `[ft]`, `[knot]`, …; `-`,
//!    `unitless`, `[none]` and `[-]` for none); a column without units takes its default;
//! 3. one row per aircraft and time.
//!
//! | quantity | column names | default unit |
//! |---|---|---|
//! | aircraft name | `NAME`, `aircraft`, `id` | — |
//! | geographic position | `lat`/`latitude`, `lon`/`long`/`longitude`, `alt`/`altitude` | deg, deg, ft |
//! | Euclidean position | `sx`, `sy`, `sz` (east, north, up) | nmi, nmi, ft |
//! | Cartesian velocity | `vx`, `vy`, `vz` (east, north, up) | knot, knot, fpm |
//! | polar velocity | `trk`/`track`, `gs`/`groundspeed`, `vs`/`verticalspeed`/`hdot` | deg, knot, fpm |
//! | time | `time`, `tm`, `st` (a number) or `clock` (`HH:MM:SS`) | s |
//!
//! `trk` is the true track, degrees clockwise from north: the velocity is
//! (gs sin trk, gs cos trk, vs) in east-north-up. `vs` and `vz` are interchangeable, as in
//! DAIDALUS. A name of `"` repeats the previous row's. Other columns (DAIDALUS's `alerter`,
//! the `*_std` uncertainties, …) are ignored, but their units must still be units.
//!
//! Units (case-insensitive): length `m`, `km`, `ft`, `nmi`/`NM`/`nm`, `mi`, …; angle `deg`,
//! `rad`; speed `m/s`, `knot`/`kn`/`kts`, `fpm`/`ft/min`, `ft/s`, `km/h`, `mph`, `nmi/s`; time
//! `s`, `ms`, `min`, `h`. A unit of the wrong kind for a column (`[ft]` on `trk`) is an error.
//!
//! # Times and the ownship
//! Rows are grouped by time, in increasing order. Within a time the aircraft are ordered by
//! their first appearance in the file, and the first present is the ownship, as DAIDALUS's file
//! walker does; a second row for the same aircraft and time replaces the first.
//!
//! # Errors
//! Every problem is a [`DaaError`] naming its 1-based line: a missing header or required
//! column, an unknown unit or one of the wrong kind, a row with the wrong number of fields, a
//! field that is not a finite number, a latitude beyond ±90°.
//!
//! # Layout of the reader
//! [`model`](DaaTrace) holds what a trace is; `reader` splits lines and groups rows by time;
//! `layout` maps the header's columns to quantities and reads each value in its unit;
//! `units` names the units; `error` says what is wrong and where.

mod error;
mod layout;
mod model;
mod reader;
#[cfg(test)]
mod tests;
mod units;

pub use error::{DaaError, DaaErrorKind};
pub use model::{DaaAircraft, DaaPosition, DaaSnapshot, DaaTrace, LocalState};
pub use reader::{MAX_DAA_BYTES, load_daa, parse_daa};
