//! `[disturbance]`, `cooperative = false` and `cacn batch --sweep` from the command line.

mod common;

use common::{fails, ok};

const HEAD_ON: &str = "\
name = \"head-on\"
[[uav]]
id = \"A\"
start = [0.0, 0.0, 100.0]
goal = [2000.0, 0.0, 100.0]
[[uav]]
id = \"B\"
start = [2000.0, 0.0, 100.0]
goal = [0.0, 0.0, 100.0]
";

#[test]
fn bad_disturbance_values_exit_2_naming_the_key() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        (
            "position_noise_m = -1.0",
            "disturbance.position_noise_m",
            11,
            20,
        ),
        ("dropout_prob = 1.5", "disturbance.dropout_prob", 11, 16),
        ("latency_s = nan", "disturbance.latency_s", 11, 13),
        ("wind_mps = [1.0]", "disturbance.wind_mps", 11, 12),
    ];
    for (line, key, l, c) in cases {
        let path = tmp.path().join("d.toml");
        std::fs::write(&path, format!("{HEAD_ON}[disturbance]\n{line}\n")).unwrap();
        let err = fails(&["validate", "d.toml"], tmp.path());
        assert!(
            err.contains(&format!("d.toml:{l}:{c}: {key}: ")),
            "{line}: {err}"
        );
        fails(&["run", "d.toml", "--out", "r"], tmp.path());
    }
    let err = fails(
        &[
            "batch",
            "--sizes",
            "4",
            "--runs",
            "1",
            "--sweep",
            "dropout_prob=0,2",
        ],
        tmp.path(),
    );
    assert!(
        err.contains("--sweep dropout_prob=2: dropout probability must be at most 1"),
        "{err}"
    );
    let err = fails(&["batch", "--sweep", "position_noise_m=-5"], tmp.path());
    assert!(err.contains("position_noise_m"), "{err}");
    let err = fails(&["batch", "--sweep", "noise=1"], tmp.path());
    assert!(err.contains("unknown key `noise`"), "{err}");
}

#[test]
fn validate_lists_the_disturbance_and_a_non_cooperative_intruder_is_avoided() {
    let tmp = tempfile::tempdir().unwrap();
    let text = HEAD_ON.replace("id = \"B\"\n", "id = \"B\"\ncooperative = false\n")
        + "[disturbance]\nposition_noise_m = 2.0\n";
    std::fs::write(tmp.path().join("h.toml"), text).unwrap();
    let out = ok(&["validate", "h.toml"], tmp.path());
    assert!(out.contains("position_noise_m = 2 (default 0)"), "{out}");
    assert!(
        out.contains("non-cooperative UAVs (fly their routes, ignore commands): 1 (B)"),
        "{out}"
    );
    ok(&["run", "h.toml", "--out", "r"], tmp.path());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("r/summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["los_events"], 0, "{summary}");
    assert_eq!(summary["arrived"], 2);
    assert_eq!(summary["disturbance"]["position_noise_m"], 2.0, "{summary}");
    assert_eq!(summary["non_cooperative"][0], "B", "{summary}");
}

#[test]
fn a_sweep_gives_a_row_per_combination_and_its_zero_point_is_the_plain_batch() {
    let tmp = tempfile::tempdir().unwrap();
    let base = [
        "batch",
        "--sizes",
        "6",
        "--runs",
        "2",
        "--methods",
        "contraction,none",
    ];
    let swept: Vec<&str> = base
        .iter()
        .copied()
        .chain([
            "--sweep",
            "position_noise_m=0,5",
            "--sweep",
            "latency_s=0,1",
            "--out",
            "s",
        ])
        .collect();
    ok(&swept, tmp.path());
    let plain: Vec<&str> = base.iter().copied().chain(["--out", "p"]).collect();
    ok(&plain, tmp.path());
    let read = |f: &str| std::fs::read_to_string(tmp.path().join(f)).unwrap();
    let results = read("s/results.csv");
    let mut lines = results.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("size,run,seed,method,position_noise_m,latency_s,scenario,"),
        "{header}"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // 2 runs × 4 combinations × 2 methods.
    assert_eq!(rows.len(), 16);
    let combos: std::collections::BTreeSet<(&str, &str)> =
        rows.iter().map(|r| (r[4], r[5])).collect();
    assert_eq!(combos.len(), 4, "{combos:?}");
    // The zero combination is the batch without a sweep, cell for cell.
    let plain_results = read("p/results.csv");
    let plain_rows: Vec<Vec<&str>> = plain_results
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let zero: Vec<Vec<&str>> = rows
        .iter()
        .filter(|r| r[4] == "0" && r[5] == "0")
        .map(|r| r[..4].iter().chain(&r[6..]).copied().collect())
        .collect();
    assert_eq!(zero, plain_rows);
    let summary = read("s/summary.csv");
    assert!(
        summary.starts_with("size,method,position_noise_m,latency_s,runs,"),
        "{summary}"
    );
    assert_eq!(summary.lines().count(), 1 + 4 * 2);
    let timing = read("s/timing.csv");
    assert!(timing.starts_with("size,run,seed,method,position_noise_m,latency_s,compute_s"));
    let batch = read("s/batch.json");
    assert!(batch.contains("\"sweep\""), "{batch}");
    assert!(!read("p/batch.json").contains("sweep"));
    // Resumable and mergeable like any batch: two shards merge to the same rows.
    for k in ["1/2", "2/2"] {
        let out = format!("sh{}", &k[..1]);
        let args: Vec<&str> = swept
            .iter()
            .copied()
            .take(swept.len() - 2)
            .chain(["--shard", k, "--out", &out])
            .collect();
        ok(&args, tmp.path());
    }
    ok(&["batch", "merge", "sh1", "sh2", "--out", "m"], tmp.path());
    assert_eq!(read("m/results.csv"), results);
    assert_eq!(read("m/summary.csv"), summary);
    for metric in ["los_events", "min_separation_m", "extra_time_s"] {
        for key in ["position_noise_m", "latency_s"] {
            let plot = format!("robustness_{metric}_{key}.svg");
            assert!(tmp.path().join("s").join(&plot).exists(), "{plot}");
            assert!(tmp.path().join("m").join(&plot).exists(), "{plot}");
        }
    }
    assert!(
        !tmp.path()
            .join("p/robustness_los_events_latency_s.svg")
            .exists()
    );
}
