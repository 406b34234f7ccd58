//! Prints every loss of separation of a generated scenario with the moves that led to it:
//! `cargo run --release -p cacn --example trace_los -- circle 12` or `-- rc 36 SEED [METHOD]`.
use cacn::generate::{RandomCircle, circle, random_circle};
use cacn::resolve::resolver_by_name;
use cacn::sim::{EventKind, run};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let s = if args[1] == "circle" {
        circle(args[2].parse().unwrap(), 1000.0, 100.0)
    } else {
        random_circle(&RandomCircle {
            n: args[2].parse().unwrap(),
            seed: args[3].parse().unwrap(),
            ..Default::default()
        })
    };
    let method = args.get(4).map(String::as_str).unwrap_or("contraction");
    let mut r = resolver_by_name(method, 1).unwrap();
    let res = run(&s, r.as_mut());
    println!(
        "conflicts {} los {} man {} minsep {:?}",
        res.summary.conflicts,
        res.summary.los_events,
        res.summary.maneuvers,
        res.summary.min_separation_m
    );
    for e in &res.events {
        if let EventKind::Los {
            pair,
            distance_m,
            duration_s,
            ..
        } = &e.kind
        {
            println!(
                "LOS t={:.1} {}-{} d={:.1} dur={:.1}",
                e.t, res.ids[pair.0], res.ids[pair.1], distance_m, duration_s
            );
            let tt = e.t.floor();
            for p in [pair.0, pair.1] {
                for row in res
                    .rows
                    .iter()
                    .filter(|r| r.uav == p && (r.t - tt).abs() <= 0.5)
                {
                    println!(
                        "   {} t={} pos=({:.0},{:.0},{:.1}) vz={:.2} mode={:?} sense={:?}",
                        res.ids[p],
                        row.t,
                        row.pos.x,
                        row.pos.y,
                        row.pos.z,
                        row.vel.z,
                        row.mode,
                        row.sense
                    );
                }
            }
            // events of these UAVs before
            for ev in res
                .events
                .iter()
                .filter(|ev| ev.t <= e.t && ev.t >= e.t - 60.0)
            {
                let involved = match &ev.kind {
                    EventKind::Maneuver { uav, .. }
                    | EventKind::Return { uav }
                    | EventKind::KeyNode { uav, .. } => *uav == pair.0 || *uav == pair.1,
                    EventKind::Ta { pair: q } => q == pair,
                    _ => false,
                };
                if involved {
                    match &ev.kind {
                        EventKind::Maneuver {
                            uav,
                            sense,
                            target_z,
                        } => println!(
                            "     t={} maneuver {} {:?} -> {:.1}",
                            ev.t, res.ids[*uav], sense, target_z
                        ),
                        EventKind::Return { uav } => {
                            println!("     t={} return {}", ev.t, res.ids[*uav])
                        }
                        EventKind::KeyNode {
                            uav,
                            collision_space,
                            ..
                        } => println!(
                            "     t={} key {} space {}",
                            ev.t,
                            res.ids[*uav],
                            collision_space.len()
                        ),
                        EventKind::Ta { .. } => println!("     t={} TA", ev.t),
                        _ => {}
                    }
                }
            }
        }
    }
}
