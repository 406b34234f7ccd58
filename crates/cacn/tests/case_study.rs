//! The paper's case study (section 4.1) end to end.

use cacn::case_study::case_study;
use cacn::picture::EventKind;
use cacn::resolve::resolver_by_name;
use cacn::sim::{RunResult, run};

fn fly(method: &str) -> RunResult {
    let scenario = case_study();
    let mut r = resolver_by_name(method, scenario.params.seed).unwrap();
    run(&scenario, r.as_mut())
}

fn first_key_node(run: &RunResult) -> (String, String) {
    let (t, k) = run
        .events
        .iter()
        .find_map(|e| match &e.kind {
            EventKind::KeyNode { uav, .. } => Some((e.t, *uav)),
            _ => None,
        })
        .expect("a key node");
    let sense = run
        .events
        .iter()
        .find_map(|e| match &e.kind {
            EventKind::Maneuver { uav, sense, .. } if *uav == k && e.t == t => Some(sense.as_str()),
            _ => None,
        })
        .expect("a manoeuvre of the key node");
    (run.ids[k].clone(), sense.to_string())
}

fn first_ta(run: &RunResult) -> (f64, String, String) {
    run.events
        .iter()
        .find_map(|e| match &e.kind {
            EventKind::Ta { pair } => Some((e.t, run.ids[pair.0].clone(), run.ids[pair.1].clone())),
            _ => None,
        })
        .expect("a traffic alert")
}

#[test]
fn without_resolution_there_are_four_conflicts_and_losses() {
    let r = fly("none");
    assert_eq!(r.summary.conflicts, 4);
    assert!(r.summary.los_events >= 1);
    assert_eq!(r.summary.maneuvers, 0);
    assert_eq!(first_ta(&r), (3.0, "UAV1".into(), "UAV9".into()));
    assert_eq!(r.summary.arrived, 9);
}

#[test]
fn degree_picks_uav1_descending_and_keeps_separation() {
    let r = fly("degree");
    println!("{:#?}", r.summary);
    assert_eq!(first_ta(&r), (3.0, "UAV1".into(), "UAV9".into()));
    assert_eq!(first_key_node(&r), ("UAV1".into(), "descend".into()));
    assert_eq!(r.summary.arrived, 9);
    assert_eq!(r.summary.los_events, 0);
    assert!(r.summary.min_separation_m.unwrap() >= 35.0);
    assert!(r.summary.maneuvers >= 1);
}

#[test]
fn contraction_picks_uav9_and_keeps_separation() {
    let r = fly("contraction");
    println!("{:#?}", r.summary);
    assert_eq!(first_ta(&r), (3.0, "UAV1".into(), "UAV9".into()));
    assert_eq!(first_key_node(&r), ("UAV9".into(), "descend".into()));
    assert_eq!(r.summary.arrived, 9);
    assert_eq!(r.summary.los_events, 0);
    assert!(r.summary.min_separation_m.unwrap() >= 35.0);
    assert!(r.summary.maneuvers >= 1);
}
