//! The live service's reader of the network (`cacn serve`) on arbitrary datagrams: frames
//! split, checked and decoded (MAVLink 1 and 2, checksums, signatures), vehicles and ADS-B
//! tracks taken in, and decisions ticked on whatever state they left. It never panics, and
//! the tracks it keeps stay within the table's bound.
//!
//! The input is a sequence of records `[from, len, bytes…]`: `from`'s low three bits choose
//! one of eight source addresses, its top bit ticks a decision after the datagram, its bit 6
//! advances the clock by a second instead of a tenth (so tracks go stale and are forgotten);
//! `len` bytes follow (fewer at the end of the input). The first byte of the input chooses
//! the service: unsigned, or requiring MAVLink 2 signatures with a fixed key.
#![no_main]

use std::cell::{Cell, RefCell};
use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, Ordering};

use cacn::geo::GeoPoint;
use cacn_live::tracks::MAX_TRACKS;
use cacn_live::{Config, Service};
use libfuzzer_sys::fuzz_target;

thread_local! {
    /// The two services (unsigned, signed), bound once per process to a port the system
    /// chooses; each input starts from the state the inputs before it left, as a long-running
    /// service does. (A resolver is not `Send`: the fuzzer's one thread keeps them.)
    static SERVICES: RefCell<[Option<Service>; 2]> = const { RefCell::new([None, None]) };
    /// The clock continues from input to input: a service's time only moves forward.
    static CLOCK: Cell<f64> = const { Cell::new(0.0) };
}

fn service(signed: bool) -> Option<Service> {
    let mut cfg = Config::new();
    cfg.listen = SocketAddr::from(([127, 0, 0, 1], 0));
    // An origin near the seeds' vehicles, so that ticks build pictures and decide.
    cfg.origin = Some(GeoPoint {
        lat_deg: 47.397742,
        lon_deg: 8.545594,
        alt_m: 488.0,
    });
    cfg.rate_hz = 10.0;
    if signed {
        cfg.signing_key = Some([7u8; 32]);
    }
    Service::bind(cfg).ok()
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let signed = mode & 1 == 1;
    SERVICES.with_borrow_mut(|services| {
        let slot = &mut services[usize::from(signed)];
        if slot.is_none() {
            *slot = service(signed);
        }
        if let Some(svc) = slot.as_mut() {
            feed(svc, rest);
        }
    });
});

/// The records of one input, datagram by datagram.
fn feed(svc: &mut Service, mut rest: &[u8]) {
    while let [from, len, tail @ ..] = rest {
        let n = usize::from(*len).min(tail.len());
        let (datagram, next) = tail.split_at(n);
        rest = next;
        // Replies go to the discard port of loopback addresses: sent, never answered.
        let addr = SocketAddr::from(([127, 0, 0, 1 + (from & 7)], 9));
        let t = CLOCK.get() + if from & 0x40 != 0 { 1.0 } else { 0.1 };
        CLOCK.set(t);
        svc.receive(datagram, addr, t);
        if from & 0x80 != 0 {
            let _ = svc.tick(t);
        }
    }
    // The table stays within its bound however many sources and aircraft were invented
    // (checked every 4,096 inputs: the summary sorts the tick times).
    static INPUTS: AtomicU64 = AtomicU64::new(0);
    if INPUTS.fetch_add(1, Ordering::Relaxed).is_multiple_of(4096) {
        let summary = svc.summary();
        assert!(summary.vehicles <= MAX_TRACKS && summary.adsb <= MAX_TRACKS);
    }
}
