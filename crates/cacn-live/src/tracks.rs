//! The tracks of the service: MAVLink vehicles keyed by source address and system id, ADS-B
//! traffic keyed by ICAO address, each with its latest state and the time it arrived; packet
//! streams checked for duplicates and reordering; a per-address budget against floods.

use std::collections::HashMap;
use std::net::SocketAddr;

use cacn::geo::GeoPoint;
use cacn::math::Real;
use mavlink::MavlinkVersion;
use mavlink::dialects::common::{ADSB_VEHICLE_DATA, AdsbFlags, GLOBAL_POSITION_INT_DATA};

use crate::adapter::{Advisory, Phase};

/// A vehicle: the address its packets come from and the system id it claims.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct VehicleKey {
    /// Source address of its packets; advisories go back there.
    pub addr: SocketAddr,
    /// Its MAVLink system id.
    pub sysid: u8,
}

/// A geodetic state: position, velocity in the local level frame at the aircraft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoState {
    /// Position; `alt_m` is the altitude as the source reports it (MSL for
    /// `GLOBAL_POSITION_INT.alt`).
    pub at: GeoPoint,
    /// Velocity east, north, up (m/s).
    pub vel_enu: [Real; 3],
    /// Service time of arrival (s).
    pub rx_s: Real,
}

/// The encounter state the service keeps for a vehicle between ticks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EncounterState {
    /// Cruise, avoiding, or returning.
    pub phase: Phase,
    /// The advisory in force, its intruder as a track reference.
    pub advisory: Option<(Advisory, Option<TrackRef>)>,
    /// The altitude held when the first advisory of the encounter began (m, the vehicle's
    /// altitude reference).
    pub route_alt_m: Option<Real>,
    /// Sense reversals of the encounter.
    pub reversals: u32,
    /// Release messages sent so far (while returning).
    pub releases: u32,
}

impl Default for EncounterState {
    fn default() -> Self {
        Self {
            phase: Phase::Cruise,
            advisory: None,
            route_alt_m: None,
            reversals: 0,
            releases: 0,
        }
    }
}

/// A track across ticks: a vehicle or an ADS-B aircraft.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TrackRef {
    /// A MAVLink vehicle.
    Vehicle(VehicleKey),
    /// ADS-B traffic, by ICAO address.
    Adsb(u32),
}

/// One MAVLink vehicle.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Component id of its position reports (the autopilot's); advisories address it.
    pub compid: u8,
    /// MAVLink version of its last frame; advisories use the same.
    pub version: MavlinkVersion,
    /// Its latest position report.
    pub state: Option<GeoState>,
    /// `time_boot_ms` of that report.
    pub time_boot_ms: u32,
    /// Height above its home (m), from `relative_alt`.
    pub relative_alt_m: Real,
    /// Service time of its last accepted packet (s).
    pub last_rx_s: Real,
    /// MAV_TYPE of its heartbeat, if one came.
    pub mav_type: Option<u32>,
    /// Encounter state.
    pub encounter: EncounterState,
    /// Sequence number of the next packet the service sends it.
    pub tx_seq: u8,
}

/// One ADS-B aircraft.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adsb {
    /// Its latest state.
    pub state: GeoState,
    /// Callsign, if valid.
    pub callsign: [u8; 9],
}

/// What a position report did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Update {
    /// Applied.
    Applied,
    /// Older than the state held (reordered): not applied.
    Older,
    /// Values out of range (no fix, latitude beyond ±90°, absurd speed): not applied.
    Invalid,
    /// The table is full: not applied.
    Full,
}

/// What a frame's sequence number says about its stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeqCheck {
    /// The next one, or after a gap of `lost` frames.
    InOrder {
        /// Frames missing before it.
        lost: u8,
    },
    /// The same number and message as the last frame: a duplicate.
    Duplicate,
    /// Behind the last one: arrived out of order.
    Reordered,
}

/// Sequence numbers per (address, system, component): duplicates and reordering.
#[derive(Debug, Default)]
pub struct Streams {
    last: HashMap<(SocketAddr, u8, u8), (u8, u32)>,
}

/// Most streams remembered; beyond it the table starts again (a flood of invented ids).
const MAX_STREAMS: usize = 100_000;

impl Streams {
    /// Checks the frame of `msg_id` numbered `seq` on its stream.
    pub fn check(
        &mut self,
        addr: SocketAddr,
        sysid: u8,
        compid: u8,
        seq: u8,
        msg_id: u32,
    ) -> SeqCheck {
        if self.last.len() >= MAX_STREAMS {
            self.last.clear();
        }
        let key = (addr, sysid, compid);
        let Some(&(last, last_id)) = self.last.get(&key) else {
            self.last.insert(key, (seq, msg_id));
            return SeqCheck::InOrder { lost: 0 };
        };
        let ahead = seq.wrapping_sub(last);
        if ahead == 0 {
            return if last_id == msg_id {
                SeqCheck::Duplicate
            } else {
                // Some senders number each message kind apart; not a duplicate.
                self.last.insert(key, (seq, msg_id));
                SeqCheck::InOrder { lost: 0 }
            };
        }
        if ahead >= 128 {
            return SeqCheck::Reordered;
        }
        self.last.insert(key, (seq, msg_id));
        SeqCheck::InOrder { lost: ahead - 1 }
    }
}

/// A token bucket per source address: at most `rate` frames per second on average, bursts of
/// `burst`; frames beyond are dropped before they are decoded.
#[derive(Debug)]
pub struct FloodGuard {
    rate: Real,
    burst: Real,
    buckets: HashMap<SocketAddr, (Real, Real)>,
}

/// Most addresses with a bucket; beyond it, buckets full again are forgotten.
const MAX_BUCKETS: usize = 65_536;

impl FloodGuard {
    /// A guard of `rate` frames per second and bursts of `burst` per address.
    pub fn new(rate: Real, burst: Real) -> Self {
        Self {
            rate,
            burst,
            buckets: HashMap::new(),
        }
    }

    /// Whether a frame from `addr` at time `t` (s) is within its budget; takes a token.
    pub fn admit(&mut self, addr: SocketAddr, t: Real) -> bool {
        if self.buckets.len() >= MAX_BUCKETS && !self.buckets.contains_key(&addr) {
            let (rate, burst) = (self.rate, self.burst);
            self.buckets
                .retain(|_, (tokens, at)| *tokens + (t - *at) * rate < burst);
            if self.buckets.len() >= MAX_BUCKETS {
                return false;
            }
        }
        let (tokens, at) = self.buckets.entry(addr).or_insert((self.burst, t));
        *tokens = (*tokens + (t - *at).max(0.0) * self.rate).min(self.burst);
        *at = t;
        if *tokens >= 1.0 {
            *tokens -= 1.0;
            true
        } else {
            false
        }
    }
}

/// Most vehicles and most ADS-B aircraft held; reports of new ones beyond are refused.
pub const MAX_TRACKS: usize = 20_000;

/// The highest speed taken for real (m/s): faster reports are refused as invalid.
const MAX_SPEED_MPS: Real = 400.0;

/// Every vehicle and ADS-B aircraft heard.
#[derive(Debug, Default)]
pub struct Table {
    /// Vehicles by key.
    pub vehicles: HashMap<VehicleKey, Vehicle>,
    /// ADS-B aircraft by ICAO address.
    pub adsb: HashMap<u32, Adsb>,
}

impl Table {
    /// Whether another live vehicle (heard within `within_s` of `t`) claims `sysid` from
    /// another address.
    pub fn clashes(&self, key: VehicleKey, t: Real, within_s: Real) -> bool {
        self.vehicles
            .iter()
            .any(|(k, v)| k.sysid == key.sysid && k.addr != key.addr && t - v.last_rx_s <= within_s)
    }

    /// The vehicle of `key`, created if new (`None` when the table is full).
    pub fn vehicle(
        &mut self,
        key: VehicleKey,
        compid: u8,
        version: MavlinkVersion,
        t: Real,
    ) -> Option<&mut Vehicle> {
        if !self.vehicles.contains_key(&key) && self.vehicles.len() >= MAX_TRACKS {
            return None;
        }
        let v = self.vehicles.entry(key).or_insert_with(|| Vehicle {
            compid,
            version,
            state: None,
            time_boot_ms: 0,
            relative_alt_m: 0.0,
            last_rx_s: t,
            mav_type: None,
            encounter: EncounterState::default(),
            tx_seq: 0,
        });
        v.version = version;
        v.last_rx_s = t;
        Some(v)
    }

    /// Applies a `GLOBAL_POSITION_INT` of vehicle `key` received at `t`.
    pub fn position(
        &mut self,
        key: VehicleKey,
        compid: u8,
        version: MavlinkVersion,
        m: &GLOBAL_POSITION_INT_DATA,
        t: Real,
    ) -> Update {
        let Some(state) = global_position(m, t) else {
            return Update::Invalid;
        };
        let Some(v) = self.vehicle(key, compid, version, t) else {
            return Update::Full;
        };
        if v.state.is_some() {
            // Older than the last report, unless far older: the autopilot rebooted.
            let back = v.time_boot_ms.wrapping_sub(m.time_boot_ms);
            if m.time_boot_ms <= v.time_boot_ms && back < 10_000 {
                return Update::Older;
            }
        }
        v.compid = compid;
        v.state = Some(state);
        v.time_boot_ms = m.time_boot_ms;
        v.relative_alt_m = Real::from(m.relative_alt) / 1000.0;
        Update::Applied
    }

    /// Applies an `ADSB_VEHICLE` received at `t`.
    pub fn adsb(&mut self, m: &ADSB_VEHICLE_DATA, t: Real) -> Update {
        let Some(state) = adsb_state(m, t) else {
            return Update::Invalid;
        };
        if !self.adsb.contains_key(&m.ICAO_address) && self.adsb.len() >= MAX_TRACKS {
            return Update::Full;
        }
        let mut callsign = [0u8; 9];
        if m.flags.contains(AdsbFlags::ADSB_FLAGS_VALID_CALLSIGN) {
            callsign.copy_from_slice(m.callsign.as_ref());
        }
        self.adsb.insert(m.ICAO_address, Adsb { state, callsign });
        Update::Applied
    }

    /// Forgets tracks silent for longer than `forget_s` at time `t`.
    pub fn forget(&mut self, t: Real, forget_s: Real) {
        self.vehicles.retain(|_, v| t - v.last_rx_s <= forget_s);
        self.adsb.retain(|_, a| t - a.state.rx_s <= forget_s);
    }
}

/// The state of a `GLOBAL_POSITION_INT`, `None` when out of range: no fix (0°, 0°), a
/// latitude beyond ±90°, a longitude beyond ±180°, or a speed no aircraft flies.
/// Its velocity is north, east, down in cm/s; the state's is east, north, up in m/s.
pub fn global_position(m: &GLOBAL_POSITION_INT_DATA, t: Real) -> Option<GeoState> {
    let lat = Real::from(m.lat) * 1e-7;
    let lon = Real::from(m.lon) * 1e-7;
    if (m.lat == 0 && m.lon == 0) || lat.abs() > 90.0 || lon.abs() > 180.0 {
        return None;
    }
    let vel = [
        Real::from(m.vy) / 100.0,
        Real::from(m.vx) / 100.0,
        -Real::from(m.vz) / 100.0,
    ];
    if vel.iter().map(|c| c * c).sum::<Real>().sqrt() > MAX_SPEED_MPS {
        return None;
    }
    Some(GeoState {
        at: GeoPoint::new(lat, lon, Real::from(m.alt) / 1000.0),
        vel_enu: vel,
        rx_s: t,
    })
}

/// The state of an `ADSB_VEHICLE`, `None` without valid coordinates and altitude. Heading and
/// horizontal speed count only when flagged valid, the vertical speed (cm/s, up) likewise.
pub fn adsb_state(m: &ADSB_VEHICLE_DATA, t: Real) -> Option<GeoState> {
    let need = AdsbFlags::ADSB_FLAGS_VALID_COORDS | AdsbFlags::ADSB_FLAGS_VALID_ALTITUDE;
    if !m.flags.contains(need) {
        return None;
    }
    let lat = Real::from(m.lat) * 1e-7;
    let lon = Real::from(m.lon) * 1e-7;
    if lat.abs() > 90.0 || lon.abs() > 180.0 {
        return None;
    }
    let (mut ve, mut vn) = (0.0, 0.0);
    if m.flags
        .contains(AdsbFlags::ADSB_FLAGS_VALID_HEADING | AdsbFlags::ADSB_FLAGS_VALID_VELOCITY)
    {
        let speed = Real::from(m.hor_velocity) / 100.0;
        let hdg = (Real::from(m.heading) / 100.0).to_radians();
        ve = speed * hdg.sin();
        vn = speed * hdg.cos();
    }
    let vu = if m
        .flags
        .contains(AdsbFlags::ADSB_FLAGS_VERTICAL_VELOCITY_VALID)
    {
        Real::from(m.ver_velocity) / 100.0
    } else {
        0.0
    };
    if (ve * ve + vn * vn + vu * vu).sqrt() > MAX_SPEED_MPS {
        return None;
    }
    Some(GeoState {
        at: GeoPoint::new(lat, lon, Real::from(m.altitude) / 1000.0),
        vel_enu: [ve, vn, vu],
        rx_s: t,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn addr(p: u16) -> SocketAddr {
        SocketAddr::from(([127, 0, 0, 1], p))
    }

    #[test]
    fn sequence_numbers_tell_duplicates_reordering_and_gaps() {
        let mut s = Streams::default();
        let a = addr(1);
        assert_eq!(s.check(a, 1, 1, 10, 33), SeqCheck::InOrder { lost: 0 });
        assert_eq!(s.check(a, 1, 1, 10, 33), SeqCheck::Duplicate);
        assert_eq!(s.check(a, 1, 1, 13, 33), SeqCheck::InOrder { lost: 2 });
        assert_eq!(s.check(a, 1, 1, 12, 33), SeqCheck::Reordered);
        assert_eq!(s.check(a, 1, 1, 14, 0), SeqCheck::InOrder { lost: 0 });
        // Wrapping around 255.
        assert_eq!(s.check(a, 2, 1, 255, 0), SeqCheck::InOrder { lost: 0 });
        assert_eq!(s.check(a, 2, 1, 0, 0), SeqCheck::InOrder { lost: 0 });
    }

    #[test]
    fn the_flood_guard_lets_the_rate_through_and_no_more() {
        let mut g = FloodGuard::new(100.0, 10.0);
        let a = addr(2);
        let admitted = (0..1000).filter(|i| g.admit(a, *i as Real * 1e-4)).count();
        // 0.1 s at 100/s plus the burst of 10.
        assert!((19..=21).contains(&admitted), "{admitted}");
        assert!(g.admit(addr(3), 0.1));
    }

    #[test]
    fn positions_out_of_range_and_older_reports_are_not_applied() {
        let mut t = Table::default();
        let key = VehicleKey {
            addr: addr(4),
            sysid: 3,
        };
        let mut m = GLOBAL_POSITION_INT_DATA {
            time_boot_ms: 5000,
            lat: 473_977_420,
            lon: 85_455_940,
            alt: 500_000,
            relative_alt: 50_000,
            vx: 1000,
            vy: 0,
            vz: -100,
            hdg: 0,
        };
        assert_eq!(
            t.position(key, 1, MavlinkVersion::V2, &m, 0.0),
            Update::Applied
        );
        let s = t.vehicles[&key].state.unwrap();
        assert!((s.vel_enu[1] - 10.0).abs() < 1e-12 && (s.vel_enu[2] - 1.0).abs() < 1e-12);
        m.time_boot_ms = 4000;
        assert_eq!(
            t.position(key, 1, MavlinkVersion::V2, &m, 0.1),
            Update::Older
        );
        m.time_boot_ms = 6000;
        m.lat = 0;
        m.lon = 0;
        assert_eq!(
            t.position(key, 1, MavlinkVersion::V2, &m, 0.2),
            Update::Invalid
        );
        m.lat = 950_000_000;
        assert_eq!(
            t.position(key, 1, MavlinkVersion::V2, &m, 0.2),
            Update::Invalid
        );
    }
}
