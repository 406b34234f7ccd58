//! Plots of a run as SVG files (feature `plot`, on by default).
//!
//! [`write_run_plots`] draws everything a run's output folder holds: the trajectories from
//! above, altitude over time, the pairwise separation against S (the paper's Fig. 5) and the
//! threat network at the first alert (Fig. 6). Each is also available alone
//! ([`trajectories_xy`], [`altitude`], [`separation`], [`network`]), and the generic
//! [`line_chart`] and [`box_plot`] serve batch experiments (Fig. 7).
//!
//! Text is measured with the DejaVu Sans font embedded in the crate, so plots come out the
//! same on a machine without fonts, and the same input always gives byte-identical files.
//!
//! # Examples
//! ```
//! use cacn::plot::{ChartOptions, RefLine, Series, line_chart};
//! let dir = std::env::temp_dir().join(format!("cacn-doc-plot-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let d = Series::new("UAV1–UAV2", vec![(0.0, 400.0), (10.0, 60.0), (20.0, 300.0)]);
//! let s = RefLine { y: 35.0, label: "S = 35 m".into() };
//! let options = ChartOptions { y_from_zero: true, ref_lines: vec![s], ..Default::default() };
//! line_chart(&dir.join("d.svg"), "Separation", "time (s)", "distance (m)", &[d], &options)
//!     .unwrap();
//! assert!(std::fs::read_to_string(dir.join("d.svg")).unwrap().starts_with("<svg"));
//! ```

mod altitude;
mod canvas;
mod chart;
mod network;
mod separation;
mod tracks;
mod trajectories;

use std::path::{Path, PathBuf};

pub use altitude::altitude;
pub use canvas::{MarkShape, Rgb, SIZE, palette};
pub use chart::{
    BoxCluster, BoxStats, ChartOptions, Marks, RefLine, Series, box_plot, box_stats,
    grouped_box_plot, line_chart,
};
pub use network::network;
pub use separation::separation;
pub use trajectories::trajectories_xy;

use crate::sim::RunResult;

/// Why a plot could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The file or its folder could not be written (permissions, full disk, a file where the
    /// folder should be). Nothing is left half-written: a plot is written in one go.
    #[error("cannot write plot {}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// Drawing failed inside the plotting library; a bug rather than bad input, since every
    /// input is drawn somehow.
    #[error("cannot draw plot {}: {message}", path.display())]
    Draw {
        /// The file being drawn.
        path: PathBuf,
        /// The library's message.
        message: String,
    },
    /// The embedded font could not be loaded (a corrupt build).
    #[error("the embedded plot font could not be loaded")]
    Font,
}

/// The title of a run plot: what it shows, then the scenario and the method, so that plots of
/// several runs side by side cannot be confused.
pub(crate) fn title(what: &str, run: &RunResult) -> String {
    let scenario = if run.scenario.is_empty() {
        "unnamed scenario"
    } else {
        &run.scenario
    };
    format!("{what} — {scenario} ({})", run.method)
}

/// Writes the plots of `run` into the folder `dir` (created if missing) and returns their
/// paths, in this order:
///
/// - `trajectories_xy.svg`: [`trajectories_xy`], the top view;
/// - `altitude.svg`: [`altitude`], altitude over time;
/// - `separation.svg`: [`separation`], pairwise 3D distance against S;
/// - `network.svg`: [`network`], the threat network at the first alert — only if the run had
///   one ([`RunResult::first_alert`]).
///
/// Any run can be drawn, including one without rows or with a single UAV: axes are then
/// padded around what there is.
///
/// # Errors
/// [`PlotError::Io`] if the folder or a file cannot be written, [`PlotError::Draw`] if drawing
/// fails; plots written before the failure stay.
pub fn write_run_plots(run: &RunResult, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(dir).map_err(|source| PlotError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut written = Vec::new();
    let mut write = |name: &str, draw: &dyn Fn(&Path) -> Result<(), PlotError>| {
        let path = dir.join(name);
        draw(&path)?;
        written.push(path);
        Ok::<(), PlotError>(())
    };
    write("trajectories_xy.svg", &|p| trajectories_xy(run, p))?;
    write("altitude.svg", &|p| altitude(run, p))?;
    write("separation.svg", &|p| separation(run, p))?;
    if let Some(snapshot) = &run.first_alert {
        write("network.svg", &|p| network(run, snapshot, p))?;
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;
    use crate::metrics::Summary;
    use crate::params::Params;
    use crate::picture::Mode;
    use crate::picture::Sense;
    use crate::picture::{Event, EventKind};
    use crate::sim::{NetworkSnapshot, TrajectoryRow};

    /// A fresh folder under the system's temporary folder.
    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("cacn-plot-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Two UAVs head-on along x at 100 m, 10 m/s each; UAV_A climbs from t = 20 s and returns
    /// after t = 50 s.
    fn head_on() -> RunResult {
        let ids = vec!["UAV_A".to_owned(), "UAV_B".to_owned()];
        let starts = vec![Vec3::new(0.0, 0.0, 100.0), Vec3::new(1000.0, 0.0, 100.0)];
        let goals = vec![starts[1], starts[0]];
        let mut rows = Vec::new();
        for k in 0..=100 {
            let t = f64::from(k);
            let climb = (t - 20.0).clamp(0.0, 30.0) - (t - 60.0).clamp(0.0, 30.0);
            let mode_a = match k {
                20..=49 => Mode::Avoid,
                50..=89 => Mode::Return,
                _ => Mode::Cruise,
            };
            let row = |uav: usize, pos: Vec3, vel: Vec3, mode: Mode| TrajectoryRow {
                t,
                uav,
                pos,
                vel,
                heading: 0.0,
                pitch: 0.0,
                mode,
                sense: (mode == Mode::Avoid).then_some(Sense::Climb),
                strength: 0.0,
                approaching_time_s: None,
                time_cost_s: t,
                key_node: k == 20 && uav == 0,
            };
            rows.push(row(
                0,
                Vec3::new(10.0 * t, 0.0, 100.0 + climb),
                Vec3::X * 10.0,
                mode_a,
            ));
            rows.push(row(
                1,
                Vec3::new(1000.0 - 10.0 * t, 0.0, 100.0),
                Vec3::X * -10.0,
                Mode::Cruise,
            ));
        }
        let events = vec![
            Event {
                t: 20.0,
                kind: EventKind::Ta { pair: (0, 1) },
            },
            Event {
                t: 20.0,
                kind: EventKind::KeyNode {
                    uav: 0,
                    method: "contraction".to_owned(),
                    collision_space: vec![0, 1],
                },
            },
            Event {
                t: 20.0,
                kind: EventKind::Maneuver {
                    uav: 0,
                    sense: Sense::Climb,
                    target_z: 130.0,
                },
            },
            Event {
                t: 50.0,
                kind: EventKind::Return { uav: 0 },
            },
        ];
        let first_alert = Some(NetworkSnapshot {
            t: 20.0,
            positions: vec![Vec3::new(200.0, 0.0, 100.0), Vec3::new(800.0, 0.0, 100.0)],
            active: vec![true, true],
            edges: vec![(0, 1, 20.0 / 600.0)],
            alerts: vec![(0, 1)],
            collision_space: vec![0, 1],
            key_node: Some(0),
        });
        RunResult {
            scenario: "head-on pair".to_owned(),
            method: "contraction".to_owned(),
            ids,
            params: Params::default(),
            disturbance: Default::default(),
            non_cooperative: Vec::new(),
            starts,
            goals,
            rows,
            events,
            edges: vec![crate::sim::EdgeSpan {
                pair: (0, 1),
                start: 10.0,
                end: 60.0,
            }],
            first_alert,
            summary: Summary::default(),
        }
    }

    #[test]
    fn plot_run_plots_are_svg_with_ids_and_titles() {
        let dir = temp_dir("run");
        let written = write_run_plots(&head_on(), &dir).unwrap();
        let names: Vec<_> = written
            .iter()
            .map(|p| p.file_name().unwrap().to_str().unwrap().to_owned())
            .collect();
        assert_eq!(
            names,
            [
                "trajectories_xy.svg",
                "altitude.svg",
                "separation.svg",
                "network.svg"
            ]
        );
        for path in &written {
            let svg = std::fs::read_to_string(path).unwrap();
            assert!(svg.starts_with("<svg"), "{}", path.display());
            assert!(svg.trim_end().ends_with("</svg>"), "{}", path.display());
            assert!(
                svg.contains("UAV_A") && svg.contains("UAV_B"),
                "{}",
                path.display()
            );
            assert!(
                svg.contains("head-on pair (contraction)"),
                "{}",
                path.display()
            );
        }
        let network = std::fs::read_to_string(dir.join("network.svg")).unwrap();
        assert!(network.contains("key: UAV_A"));
        let separation = std::fs::read_to_string(dir.join("separation.svg")).unwrap();
        assert!(separation.contains("separation S = 35 m"));
    }

    #[test]
    fn plot_separation_axis_reaches_every_alert_start() {
        // The alert begins 600 m apart, beyond 10·S = 350 m: its diamond must be on the plot.
        let dir = temp_dir("far-ta");
        write_run_plots(&head_on(), &dir).unwrap();
        let svg = std::fs::read_to_string(dir.join("separation.svg")).unwrap();
        assert!(svg.contains(">\n600\n<"), "the y axis reaches 600 m");
        let mut one = head_on();
        one.ids.truncate(1);
        one.rows.retain(|r| r.uav == 0);
        one.events.clear();
        one.first_alert = None;
        write_run_plots(&one, &dir).unwrap();
        let svg = std::fs::read_to_string(dir.join("separation.svg")).unwrap();
        assert!(svg.contains("one UAV: no pairs"));
        assert!(
            svg.contains(">\n100\n<"),
            "the time axis spans the run (0-100 s)"
        );
    }

    #[test]
    fn plot_writing_twice_gives_identical_bytes() {
        let run = head_on();
        let (a, b) = (temp_dir("twice-a"), temp_dir("twice-b"));
        let first = write_run_plots(&run, &a).unwrap();
        let second = write_run_plots(&run, &b).unwrap();
        for (p, q) in first.iter().zip(&second) {
            assert_eq!(
                std::fs::read(p).unwrap(),
                std::fs::read(q).unwrap(),
                "{}",
                p.display()
            );
        }
    }

    #[test]
    fn plot_odd_runs_draw_without_panicking() {
        let dir = temp_dir("odd");
        let mut empty = head_on();
        empty.rows.clear();
        empty.events.clear();
        empty.first_alert = None;
        assert_eq!(write_run_plots(&empty, &dir).unwrap().len(), 3);

        let mut one = head_on();
        one.ids.truncate(1);
        one.starts.truncate(1);
        one.goals.truncate(1);
        one.rows.retain(|r| r.uav == 0 && r.t < 1.0);
        one.events.clear();
        let snap = one.first_alert.as_mut().unwrap();
        snap.positions.truncate(1);
        snap.active.truncate(1);
        snap.edges.clear();
        snap.alerts.clear();
        snap.collision_space = vec![0, 7];
        snap.key_node = Some(7);
        assert_eq!(write_run_plots(&one, &dir).unwrap().len(), 4);

        // Rows naming a UAV without an id, events naming missing UAVs, non-finite values.
        let mut odd = head_on();
        odd.rows[3].uav = 4;
        odd.rows[5].pos = Vec3::NAN;
        odd.events.push(Event {
            t: f64::NAN,
            kind: EventKind::Los {
                pair: (0, 9),
                distance_m: 1.0,
                duration_s: -1.0,
                severity: 0.9,
            },
        });
        odd.params.separation_m = 0.0;
        assert!(write_run_plots(&odd, &dir).is_ok());
    }

    #[test]
    fn plot_generic_charts_accept_empty_input() {
        let dir = temp_dir("generic");
        line_chart(
            &dir.join("l.svg"),
            "t",
            "x",
            "y",
            &[],
            &ChartOptions::default(),
        )
        .unwrap();
        let banded = Series::new("m", vec![(1.0, 2.0), (2.0, 3.0)])
            .with_band(vec![(1.0, 1.5, 2.5), (2.0, 2.0, 4.0)]);
        line_chart(
            &dir.join("b.svg"),
            "t",
            "x",
            "y",
            &[banded],
            &ChartOptions::default(),
        )
        .unwrap();
        box_plot(&dir.join("e.svg"), "t", "x", "y", &[]).unwrap();
        let groups = vec![
            ("none".to_owned(), vec![]),
            ("cn".to_owned(), vec![1.0, 2.0, 3.0, 10.0]),
        ];
        box_plot(&dir.join("g.svg"), "t", "x", "y", &groups).unwrap();
    }

    #[test]
    fn plot_unwritable_folder_is_an_io_error_naming_it() {
        let dir = temp_dir("blocked");
        let file = dir.join("a-file");
        std::fs::write(&file, "x").unwrap();
        let err = write_run_plots(&head_on(), &file.join("sub")).unwrap_err();
        assert!(matches!(err, PlotError::Io { .. }));
        assert!(err.to_string().contains("a-file"));
    }
}
