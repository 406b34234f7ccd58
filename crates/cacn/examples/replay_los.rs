//! Replays the losses of separation of one batch run and prints what led to each: the pair's
//! alerts, every command of either UAV, and their states over the last seconds.
//! `cargo run --release -p cacn --example replay_los -- SIZE SEED [METHOD] [--paper]`
//! with SIZE and SEED as in a batch's results.csv (seed column), circle family defaults.
use cacn::generate::{RandomCircle, random_circle};
use cacn::picture::EventKind;
use cacn::resolve::resolver_by_name;
use cacn::sim::run;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args[1].parse().unwrap();
    let seed: u64 = args[2].parse().unwrap();
    let method = args.get(3).map(String::as_str).unwrap_or("contraction");
    let mut s = random_circle(&RandomCircle {
        n,
        seed,
        ..Default::default()
    });
    s.params.seed = seed;
    if args.iter().any(|a| a == "--paper") {
        s.params.cn = cacn::params::CnOptions::paper();
    }
    let mut r = resolver_by_name(method, seed).unwrap();
    let res = run(&s, r.as_mut());
    println!(
        "conflicts {} los {} man {} minsep {:?}",
        res.summary.conflicts,
        res.summary.los_events,
        res.summary.maneuvers,
        res.summary.min_separation_m
    );
    for e in &res.events {
        let EventKind::Los {
            pair,
            distance_m,
            duration_s,
            ..
        } = &e.kind
        else {
            continue;
        };
        let (a, b) = *pair;
        println!(
            "\n=== LOS t={:.1} {}-{} d={:.1} dur={:.1}",
            e.t, res.ids[a], res.ids[b], distance_m, duration_s
        );
        let from = e.t - 40.0;
        for ev in res
            .events
            .iter()
            .filter(|x| x.t >= from && x.t <= e.t + 1.0)
        {
            let show = match &ev.kind {
                EventKind::Ta { pair } => pair.0 == a || pair.0 == b || pair.1 == a || pair.1 == b,
                EventKind::Maneuver { uav, .. } | EventKind::Return { uav } => {
                    *uav == a || *uav == b
                }
                EventKind::KeyNode {
                    uav,
                    collision_space,
                    ..
                } => {
                    (*uav == a || *uav == b)
                        || (collision_space.contains(&a) && collision_space.contains(&b))
                }
                _ => false,
            };
            if show {
                let txt = match &ev.kind {
                    EventKind::Ta { pair } => format!("TA {}-{}", res.ids[pair.0], res.ids[pair.1]),
                    EventKind::Maneuver {
                        uav,
                        sense,
                        target_z,
                    } => {
                        format!("MAN {} {:?} to {:.1}", res.ids[*uav], sense, target_z)
                    }
                    EventKind::Return { uav } => format!("RET {}", res.ids[*uav]),
                    EventKind::KeyNode {
                        uav,
                        collision_space,
                        ..
                    } => {
                        format!("KEY {} space {}", res.ids[*uav], collision_space.len())
                    }
                    _ => String::new(),
                };
                println!("  t={:5.1} {}", ev.t, txt);
            }
        }
        for row in res
            .rows
            .iter()
            .filter(|r| (r.uav == a || r.uav == b) && r.t >= e.t - 12.0 && r.t <= e.t + 2.0)
        {
            println!(
                "   {:>6} t={:5.1} pos=({:7.1},{:7.1},{:6.1}) vz={:5.2} {:?} {:?} tau={:?}",
                res.ids[row.uav],
                row.t,
                row.pos.x,
                row.pos.y,
                row.pos.z,
                row.vel.z,
                row.mode,
                row.sense,
                row.approaching_time_s.map(|x| (x * 10.0).round() / 10.0)
            );
        }
    }
}
