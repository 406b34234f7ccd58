//! The detection table of `cacn detect`: for each time and pair, every quantity the traffic
//! alert is decided on (spec §2), as a user inspecting an alert — or a missed one — asks for.
//!
//! # Conventions
//! For the pair (a, b), r = p_b − p_a and v = v_b − v_a in a local east-north-up frame
//! (x east, y north, z up, metres and m/s). Horizontal quantities use the (x, y) parts r_h,
//! v_h only; vertical ones the z parts.
//!
//! | column | meaning | when undefined |
//! |---|---|---|
//! | `range_h_m` | horizontal range \|r_h\| | — |
//! | `range_z_m` | vertical separation \|r_z\| | — |
//! | `closure_h_mps` | −d\|r_h\|/dt = −(r_h·v_h)/\|r_h\|: positive while closing, negative while opening | at \|r_h\| = 0 the one-sided (forward) rate, −\|v_h\| |
//! | `closure_z_mps` | −d\|r_z\|/dt = −sign(r_z) v_z | at r_z = 0 the forward rate, −\|v_z\| |
//! | `tcpa_s` | horizontal time to closest approach max(0, −(r_h·v_h)/\|v_h\|²) | 0 when diverging or at zero relative velocity (the closest approach is now), as DAIDALUS |
//! | `dcpa_m` | horizontal distance at that time \|r_h + t_cpa v_h\| | — |
//! | `tau_mod_s` | modified tau (DMOD² − \|r_h\|²)/(r_h·v_h) | empty unless closing horizontally and outside DMOD (τ_mod > 0), as DAIDALUS |
//! | `tcoa_s` | time to co-altitude −r_z/v_z | empty for a level pair (v_z = 0) and a vertically diverging one; 0 for a pair at co-altitude with v_z ≠ 0 |
//! | `ta` | the traffic alert of spec §2 with the thresholds given | — |
//!
//! Note that DAIDALUS's *closure rates* are the magnitudes of the relative velocity, \|v_h\|
//! and \|v_z\|, not range rates; its ranges, TCPA, DCPA and modified tau are the quantities
//! above.
//!
//! # Inputs
//! - a `.daa` trace ([`daa_rows`]): at each recorded time the ownship (a) against every other
//!   aircraft (b), in the ownship-centred tangent plane;
//! - a scenario ([`scenario_rows`]): flown without resolution, each step every pair of active
//!   UAVs close enough to possibly be in traffic alert.

use std::io::{self, Write};

use crate::detect::{AlertThresholds, PairGeometry};
use crate::formats::daa::DaaTrace;
use crate::geo::Ellipsoid;
use crate::math::{Real, Vec3, horizontal};
use crate::network::BroadPhase;
use crate::resolve::NoResolution;
use crate::scenario::Scenario;
use crate::sim::{Observer, Phase, Simulation, StepView};

/// The CSV header of the table, in column order.
pub const DETECT_CSV_HEADER: &str =
    "t,a,b,range_h_m,range_z_m,closure_h_mps,closure_z_mps,tcpa_s,dcpa_m,tau_mod_s,tcoa_s,ta";

/// One pair at one time (see the module documentation for signs and definitions).
#[derive(Debug, Clone, PartialEq)]
pub struct DetectRow {
    /// Time (s).
    pub t: Real,
    /// The first aircraft (the ownship of a `.daa` trace).
    pub a: String,
    /// The second aircraft.
    pub b: String,
    /// Horizontal range \|r_h\| (m).
    pub range_h_m: Real,
    /// Vertical separation \|r_z\| (m).
    pub range_z_m: Real,
    /// Horizontal closure rate −d\|r_h\|/dt (m/s, positive closing).
    pub closure_h_mps: Real,
    /// Vertical closure rate −d\|r_z\|/dt (m/s, positive closing).
    pub closure_z_mps: Real,
    /// Time to horizontal closest approach (s), 0 when not closing.
    pub tcpa_s: Real,
    /// Horizontal distance at closest approach (m).
    pub dcpa_m: Real,
    /// Modified tau (s), `None` unless closing horizontally outside DMOD.
    pub tau_mod_s: Option<Real>,
    /// Time to co-altitude (s), `None` when level or vertically diverging.
    pub tcoa_s: Option<Real>,
    /// Whether the traffic alert holds.
    pub ta: bool,
}

impl DetectRow {
    /// The row of aircraft `a` and `b` at time `t`, with relative position `r = p_b − p_a` and
    /// relative velocity `v = v_b − v_a`, computed from [`PairGeometry`].
    ///
    /// # Examples
    /// ```
    /// use cacn::detect::AlertThresholds;
    /// use cacn::detect_table::DetectRow;
    /// use cacn::math::Vec3;
    /// let th = AlertThresholds { t_ta_s: 50.0, dmod_m: 35.0, zthr_m: 35.0 };
    /// // Head-on, 30 m lateral offset, 1000 m apart along track, 20 m/s closure.
    /// let row = DetectRow::new(0.0, "A", "B", Vec3::new(1000.0, 30.0, 0.0), Vec3::new(-20.0, 0.0, 0.0), &th);
    /// assert_eq!(row.tcpa_s, 50.0);
    /// assert!((row.dcpa_m - 30.0).abs() < 1e-9);
    /// assert!(row.ta);
    /// assert_eq!(row.tcoa_s, None);
    /// ```
    pub fn new(
        t: Real,
        a: impl Into<String>,
        b: impl Into<String>,
        r: Vec3,
        v: Vec3,
        th: &AlertThresholds,
    ) -> Self {
        let g = PairGeometry::new(r, v, th);
        let (r_h, v_h) = (horizontal(r), horizontal(v));
        let range_h_m = g.cpa.range;
        let closure_h_mps = if range_h_m > 0.0 {
            -r_h.dot(v_h) / range_h_m
        } else {
            -v_h.length()
        };
        let closure_z_mps = if r.z != 0.0 {
            -r.z.signum() * v.z
        } else {
            -v.z.abs()
        };
        let tcoa_s = g
            .t_coa
            .or_else(|| (r.z == 0.0 && v.z != 0.0).then_some(0.0));
        Self {
            t,
            a: a.into(),
            b: b.into(),
            range_h_m,
            range_z_m: r.z.abs(),
            closure_h_mps,
            closure_z_mps,
            tcpa_s: g.cpa.t_cpa,
            dcpa_m: g.cpa.d_cpa,
            tau_mod_s: g.tau_mod.filter(|&tau| tau > 0.0),
            tcoa_s,
            ta: g.ta,
        }
    }

    /// Writes the row as one CSV line (numbers with six decimals, undefined cells empty,
    /// names quoted when they hold a comma, a quote or a line break).
    ///
    /// # Errors
    /// Any error of the writer.
    pub fn write_csv<W: Write + ?Sized>(&self, w: &mut W) -> io::Result<()> {
        let mut csv = csv::Writer::from_writer(w);
        self.write_record(&mut csv)?;
        csv.flush()
    }

    /// The row as one record of `csv`.
    fn write_record<W: Write>(&self, csv: &mut csv::Writer<W>) -> io::Result<()> {
        csv.write_record([
            num(self.t).as_str(),
            &self.a,
            &self.b,
            &num(self.range_h_m),
            &num(self.range_z_m),
            &num(self.closure_h_mps),
            &num(self.closure_z_mps),
            &num(self.tcpa_s),
            &num(self.dcpa_m),
            &self.tau_mod_s.map(num).unwrap_or_default(),
            &self.tcoa_s.map(num).unwrap_or_default(),
            if self.ta { "true" } else { "false" },
        ])?;
        Ok(())
    }
}

/// Writes the detection table as CSV (the `csv` crate: names quoted when they hold a comma,
/// a quote or a line break) one row at a time, so that a table of any length is written in
/// constant memory.
pub struct DetectCsvWriter<W: Write> {
    csv: csv::Writer<W>,
    rows: usize,
}

impl<W: Write> DetectCsvWriter<W> {
    /// A writer that has written the header.
    ///
    /// # Errors
    /// Any error of the writer.
    pub fn new(w: W) -> io::Result<Self> {
        let mut csv = csv::Writer::from_writer(w);
        csv.write_record(DETECT_CSV_HEADER.split(','))?;
        Ok(Self { csv, rows: 0 })
    }

    /// Writes one row.
    ///
    /// # Errors
    /// Any error of the writer.
    pub fn write(&mut self, row: &DetectRow) -> io::Result<()> {
        self.rows += 1;
        row.write_record(&mut self.csv)
    }

    /// The number of rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Flushes what is buffered.
    ///
    /// # Errors
    /// Any error of the writer.
    pub fn finish(mut self) -> io::Result<()> {
        self.csv.flush()
    }
}

/// A number with six decimals; `-0.000000` is written `0.000000`, and a non-finite value
/// (which only absurd inputs produce) as an empty cell.
fn num(x: Real) -> String {
    if !x.is_finite() {
        return String::new();
    }
    let s = format!("{x:.6}");
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|c| c == b'0' || c == b'.') => rest.to_string(),
        _ => s,
    }
}

/// Writes the header and every row as CSV.
///
/// # Errors
/// Any error of the writer.
pub fn write_detect_csv<W: Write + ?Sized>(rows: &[DetectRow], w: &mut W) -> io::Result<()> {
    let mut out = DetectCsvWriter::new(w)?;
    for row in rows {
        out.write(row)?;
    }
    out.finish()
}

/// The table of a `.daa` trace: at each time, in time order, the ownship against every other
/// aircraft in file order, in the tangent plane of `earth` at the ownship
/// ([`DaaSnapshot::local_states`](crate::formats::daa::DaaSnapshot::local_states)). Use
/// [`Ellipsoid::DAIDALUS_SPHERE`] to reproduce DAIDALUS's numbers, [`Ellipsoid::WGS84`] for
/// the exact geometry of WGS-84 positions (ranges differ by up to about 0.3%).
///
/// # Complexity
/// O(rows) time and space.
pub fn daa_rows(trace: &DaaTrace, th: &AlertThresholds, earth: Ellipsoid) -> Vec<DetectRow> {
    let mut rows = Vec::new();
    let _ = each_daa_row(trace, th, earth, &mut |row| {
        rows.push(row);
        Ok(())
    });
    rows
}

/// [`daa_rows`] one row at a time, in the same order, handed to `f`; stops at the first
/// error of `f`.
///
/// # Errors
/// The first error of `f`.
pub fn each_daa_row(
    trace: &DaaTrace,
    th: &AlertThresholds,
    earth: Ellipsoid,
    f: &mut dyn FnMut(DetectRow) -> io::Result<()>,
) -> io::Result<()> {
    for snapshot in &trace.snapshots {
        let states = snapshot.local_states(earth);
        let Some((own, traffic)) = states.split_first() else {
            continue;
        };
        for other in traffic {
            f(DetectRow::new(
                snapshot.t_s,
                own.name,
                other.name,
                other.position - own.position,
                other.velocity - own.velocity,
                th,
            ))?;
        }
    }
    Ok(())
}

/// The table of a scenario flown without resolution.
///
/// Each step, as the simulator does: every active UAV plans its step, the pairs are recorded
/// at t = k Δt with the planned velocities, then every UAV moves; the flight ends when all
/// have arrived or after ⌈max_time_s/Δt⌉ steps. A pair (i, j), i < j, both active, is
/// recorded when |r_h| ≤ T_TA (|v_i| + |v_j|) + DMOD: every pair that could be in traffic
/// alert is (τ_mod < T_TA implies |r_h| < T_TA |v| + DMOD), the far ones are left out. Names
/// are the UAV ids.
///
/// Parameters are taken as valid (as `scenario::load` guarantees); a step that is not a
/// positive finite number, or a maximum time that is not finite, yields no rows.
///
/// # Complexity
/// O(steps × n²) time, O(rows) space.
pub fn scenario_rows(scenario: &Scenario, th: &AlertThresholds) -> Vec<DetectRow> {
    let mut rows = Vec::new();
    let _ = each_scenario_row(scenario, th, &mut |row| {
        rows.push(row);
        Ok(())
    });
    rows
}

/// The most pair tests a scenario's table may take (pairs of UAVs × steps): a few seconds.
pub const MAX_PAIR_TESTS: u64 = 2_000_000_000;

/// Why a scenario's table would take too long, if it would: every step tests every pair of
/// UAVs, n(n − 1)/2 × ⌈max_time_s/Δt⌉ tests, at most [`MAX_PAIR_TESTS`].
pub fn scenario_table_budget(scenario: &Scenario) -> Result<(), String> {
    let p = &scenario.params;
    let n = scenario.uavs.len() as Real;
    let steps = (p.max_time_s / p.step_s).ceil();
    let tests = n * (n - 1.0) / 2.0 * steps;
    if tests <= MAX_PAIR_TESTS as Real {
        Ok(())
    } else {
        Err(format!(
            "{} UAVs over {steps} steps make {tests:e} pair tests, more than the {:e} the \
             table may take; lower params.max_time_s or the number of UAVs",
            scenario.uavs.len(),
            MAX_PAIR_TESTS as Real
        ))
    }
}

/// [`scenario_rows`] one row at a time, in the same order, handed to `f`; stops at the first
/// error of `f`.
///
/// # Errors
/// The first error of `f`.
pub fn each_scenario_row(
    scenario: &Scenario,
    th: &AlertThresholds,
    f: &mut dyn FnMut(DetectRow) -> io::Result<()>,
) -> io::Result<()> {
    let params = &scenario.params;
    let dt = params.step_s;
    if !(dt.is_finite() && dt > 0.0 && params.max_time_s.is_finite()) {
        return Ok(());
    }
    let max_steps = (params.max_time_s / dt).ceil().max(0.0) as u64;
    // The simulator's own schedule with no resolution, the table an observer of its
    // detection: the same guidance, the same steps.
    let mut sim = Simulation::new(scenario, BroadPhase::Grid);
    let mut rows = PairRows {
        scenario,
        th,
        f,
        error: None,
    };
    let mut step = 0u64;
    while step < max_steps && sim.fleet().any_active() && rows.error.is_none() {
        sim.step(&mut NoResolution, &mut rows);
        step += 1;
    }
    rows.error.map_or(Ok(()), Err)
}

/// The observer that turns each step's sensed picture into rows: every pair of active UAVs
/// close enough to be in alert, at the planned velocities.
struct PairRows<'s, 'f> {
    scenario: &'s Scenario,
    th: &'s AlertThresholds,
    f: &'f mut dyn FnMut(DetectRow) -> io::Result<()>,
    /// The first error of `f`; the flight stops there.
    error: Option<io::Error>,
}

impl Observer for PairRows<'_, '_> {
    fn on_phase_end(&mut self, phase: Phase, view: &StepView<'_, '_>) {
        if phase != Phase::Detect || self.error.is_some() {
            return;
        }
        let th = self.th;
        let traffic = view.sim.picture().traffic();
        let n = traffic.len();
        for i in 0..n {
            if !traffic.active[i] {
                continue;
            }
            for j in i + 1..n {
                if !traffic.active[j] {
                    continue;
                }
                let (vi, vj) = (traffic.vel[i], traffic.vel[j]);
                let r = traffic.pos[j] - traffic.pos[i];
                let reach = th.t_ta_s * (vi.length() + vj.length()) + th.dmod_m;
                if horizontal(r).length() <= reach {
                    let row = DetectRow::new(
                        view.t,
                        self.scenario.uavs[i].id.as_str(),
                        self.scenario.uavs[j].id.as_str(),
                        r,
                        vj - vi,
                        th,
                    );
                    if let Err(e) = (self.f)(row) {
                        self.error = Some(e);
                        return;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formats::daa::parse_daa;
    use crate::params::Params;
    use crate::scenario::UavSpec;

    const TH: AlertThresholds = AlertThresholds {
        t_ta_s: 50.0,
        dmod_m: 35.0,
        zthr_m: 35.0,
    };

    fn close(a: Real, b: Real) -> bool {
        (a - b).abs() <= 1e-9 * (1.0 + b.abs())
    }

    /// a at the origin with velocity `va`, b at `pb` with velocity `vb`.
    fn row(va: Vec3, pb: Vec3, vb: Vec3) -> DetectRow {
        DetectRow::new(0.0, "a", "b", pb, vb - va, &TH)
    }

    #[test]
    fn head_on_with_lateral_offset() {
        // a flies east at 10 m/s; b 1000 m east and 30 m north flies west at 10 m/s.
        let r = row(
            Vec3::new(10.0, 0.0, 0.0),
            Vec3::new(1000.0, 30.0, 0.0),
            Vec3::new(-10.0, 0.0, 0.0),
        );
        assert!(close(r.range_h_m, 1_000_900.0_f64.sqrt()));
        // −(r·v)/|r| = 20000/1000.45.
        assert!(close(r.closure_h_mps, 20_000.0 / 1_000_900.0_f64.sqrt()));
        assert_eq!(r.tcpa_s, 50.0);
        assert!(close(r.dcpa_m, 30.0));
        // (35² − 1000900)/(−20000) = 49.98375 s.
        assert!(close(r.tau_mod_s.unwrap(), 49.98375));
        assert_eq!((r.range_z_m, r.closure_z_mps, r.tcoa_s), (0.0, 0.0, None));
        assert!(r.ta);
    }

    #[test]
    fn crossing_at_right_angles() {
        // a east at 10 m/s from the origin; b north at 10 m/s from (500, −500): both reach
        // (500, 0) at t = 50 s.
        let r = row(
            Vec3::new(10.0, 0.0, 0.0),
            Vec3::new(500.0, -500.0, 0.0),
            Vec3::new(0.0, 10.0, 0.0),
        );
        assert!(close(r.range_h_m, 500.0 * 2.0_f64.sqrt()));
        assert!(close(r.closure_h_mps, 10.0 * 2.0_f64.sqrt()));
        assert!(close(r.tcpa_s, 50.0));
        assert!(r.dcpa_m < 1e-9);
        // (1225 − 500000)/(−10000) = 49.8775 s.
        assert!(close(r.tau_mod_s.unwrap(), 49.8775));
        assert!(r.ta);
    }

    #[test]
    fn overtaking() {
        // a at 20 m/s catches b, 300 m ahead and 10 m to the side, flying at 10 m/s.
        let r = row(
            Vec3::new(20.0, 0.0, 0.0),
            Vec3::new(300.0, 10.0, 0.0),
            Vec3::new(10.0, 0.0, 0.0),
        );
        assert!(close(r.range_h_m, 90_100.0_f64.sqrt()));
        assert!(close(r.closure_h_mps, 3000.0 / 90_100.0_f64.sqrt()));
        assert_eq!(r.tcpa_s, 30.0);
        assert!(close(r.dcpa_m, 10.0));
        // (1225 − 90100)/(−3000) = 29.625 s.
        assert!(close(r.tau_mod_s.unwrap(), 29.625));
        assert!(r.ta);
    }

    #[test]
    fn level_pair_vertically_separated() {
        let r = row(
            Vec3::new(10.0, 0.0, 0.0),
            Vec3::new(1000.0, 0.0, 50.0),
            Vec3::new(-10.0, 0.0, 0.0),
        );
        assert_eq!(r.range_z_m, 50.0);
        assert_eq!(r.closure_z_mps, 0.0);
        assert_eq!(r.tcoa_s, None);
        assert!(close(r.tau_mod_s.unwrap(), 49.93875));
        // 50 m apart at the closest approach: no alert.
        assert!(!r.ta);
    }

    #[test]
    fn climbing_and_descending_pairs() {
        // b 100 m above, descending at 2.5 m/s: co-altitude in 40 s, 25 m below a at the CPA.
        let r = row(
            Vec3::new(10.0, 0.0, 0.0),
            Vec3::new(1000.0, 0.0, 100.0),
            Vec3::new(-10.0, 0.0, -2.5),
        );
        assert_eq!(r.range_z_m, 100.0);
        assert_eq!(r.closure_z_mps, 2.5);
        assert_eq!(r.tcoa_s, Some(40.0));
        assert!(r.ta);
        // The same with a climbing at 2.5 m/s from 100 m below b's level: same relative motion.
        let r2 = DetectRow::new(
            0.0,
            "a",
            "b",
            Vec3::new(1000.0, 0.0, 100.0),
            Vec3::new(-20.0, 0.0, -2.5),
            &TH,
        );
        assert_eq!((r2.tcoa_s, r2.ta), (Some(40.0), true));
        // Co-altitude only after T_TA (2 m/s: 50 s): no alert.
        let r3 = row(
            Vec3::new(10.0, 0.0, 0.0),
            Vec3::new(1000.0, 0.0, 100.0),
            Vec3::new(-10.0, 0.0, -2.0),
        );
        assert_eq!((r3.tcoa_s, r3.ta), (Some(50.0), false));
        // Vertically diverging: no time to co-altitude, negative closure.
        let r4 = row(
            Vec3::ZERO,
            Vec3::new(1000.0, 0.0, 50.0),
            Vec3::new(-20.0, 0.0, 1.0),
        );
        assert_eq!((r4.tcoa_s, r4.closure_z_mps), (None, -1.0));
        // Below and climbing away downward... b below a, descending: diverging too.
        let r5 = row(
            Vec3::ZERO,
            Vec3::new(1000.0, 0.0, -50.0),
            Vec3::new(-20.0, 0.0, -1.0),
        );
        assert_eq!((r5.tcoa_s, r5.closure_z_mps), (None, -1.0));
        // Exactly co-altitude and moving vertically: co-altitude now.
        let r6 = row(
            Vec3::ZERO,
            Vec3::new(1000.0, 0.0, 0.0),
            Vec3::new(-20.0, 0.0, 1.0),
        );
        assert_eq!((r6.tcoa_s, r6.closure_z_mps), (Some(0.0), -1.0));
    }

    #[test]
    fn diverging_and_degenerate_pairs() {
        // Past each other: the closest approach is now.
        let r = row(
            Vec3::ZERO,
            Vec3::new(100.0, 0.0, 0.0),
            Vec3::new(20.0, 0.0, 0.0),
        );
        assert_eq!(
            (r.tcpa_s, r.dcpa_m, r.tau_mod_s, r.closure_h_mps),
            (0.0, 100.0, None, -20.0)
        );
        assert!(!r.ta);
        // Zero relative velocity.
        let r = row(
            Vec3::new(5.0, 0.0, 0.0),
            Vec3::new(300.0, 400.0, 0.0),
            Vec3::new(5.0, 0.0, 0.0),
        );
        assert_eq!(
            (r.tcpa_s, r.dcpa_m, r.tau_mod_s, r.closure_h_mps),
            (0.0, 500.0, None, 0.0)
        );
        // Coincident horizontally: forward rates.
        let r = row(
            Vec3::ZERO,
            Vec3::new(0.0, 0.0, 10.0),
            Vec3::new(3.0, 4.0, 0.0),
        );
        assert_eq!((r.range_h_m, r.closure_h_mps, r.dcpa_m), (0.0, -5.0, 0.0));
        assert!(r.ta);
        // Closing inside DMOD: tau is not reported (negative), the alert holds by range.
        let r = row(
            Vec3::ZERO,
            Vec3::new(20.0, 0.0, 0.0),
            Vec3::new(-1.0, 0.0, 0.0),
        );
        assert_eq!(r.tau_mod_s, None);
        assert!(r.ta && r.tcpa_s == 20.0);
    }

    #[test]
    fn csv_cells() {
        let r = row(
            Vec3::ZERO,
            Vec3::new(100.0, 0.0, 0.0),
            Vec3::new(20.0, 0.0, 0.0),
        );
        let mut out = Vec::new();
        write_detect_csv(&[r], &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(DETECT_CSV_HEADER));
        assert_eq!(
            lines.next(),
            Some(
                "0.000000,a,b,100.000000,0.000000,-20.000000,0.000000,0.000000,100.000000,,,false"
            )
        );
        assert_eq!(num(-1e-9), "0.000000");
        assert_eq!(num(-0.5), "-0.500000");
        assert_eq!(num(Real::NAN), "");
        // Names are quoted by the csv crate when they need it (RFC 4180).
        let r = DetectRow::new(0.0, "a,b", "say \"hi\"", Vec3::X, Vec3::ZERO, &TH);
        let mut out = Vec::new();
        r.write_csv(&mut out).unwrap();
        let line = String::from_utf8(out).unwrap();
        assert!(
            line.starts_with("0.000000,\"a,b\",\"say \"\"hi\"\"\","),
            "{line}"
        );
    }

    fn head_on_scenario() -> Scenario {
        Scenario {
            name: Some("head-on".into()),
            origin: None,
            params: Params::default(),
            disturbance: Default::default(),
            uavs: vec![
                UavSpec {
                    id: "A".into(),
                    start: Vec3::new(0.0, 0.0, 100.0),
                    goal: Vec3::new(2000.0, 0.0, 100.0),
                    speed_mps: None,
                    cooperative: true,
                },
                UavSpec {
                    id: "B".into(),
                    start: Vec3::new(2000.0, 0.0, 100.0),
                    goal: Vec3::new(0.0, 0.0, 100.0),
                    speed_mps: None,
                    cooperative: true,
                },
            ],
        }
    }

    #[test]
    fn scenario_head_on_flown_without_resolution() {
        let rows = scenario_rows(&head_on_scenario(), &TH);
        // Range 2000 − 20 t; recorded while within 50 s × 20 m/s + 35 m = 1035 m: t = 49…151.
        assert_eq!(rows.len(), 103);
        assert_eq!((rows[0].t, rows[102].t), (49.0, 151.0));
        assert!(rows.iter().all(|r| r.a == "A" && r.b == "B"));
        assert!(close(rows[0].range_h_m, 1020.0) && !rows[0].ta);
        // τ_mod at 1000 m is 49.94 s < 50 s: the first alert is at t = 50.
        let first = rows.iter().find(|r| r.ta).unwrap();
        assert_eq!(first.t, 50.0);
        assert!((first.tau_mod_s.unwrap() - 49.93875).abs() < 1e-6);
        assert!((first.tcpa_s - 50.0).abs() < 1e-9 && first.dcpa_m < 1e-6);
        // They meet at t = 100 and separate.
        let meet = &rows[51];
        assert_eq!(meet.t, 100.0);
        assert!(meet.range_h_m < 1e-6 && meet.ta);
        let last = &rows[102];
        assert!(last.closure_h_mps < 0.0 && last.tau_mod_s.is_none() && !last.ta);
    }

    #[test]
    fn scenario_with_invalid_step_yields_nothing() {
        let mut s = head_on_scenario();
        s.params.step_s = 0.0;
        assert!(scenario_rows(&s, &TH).is_empty());
        s.params.step_s = Real::NAN;
        assert!(scenario_rows(&s, &TH).is_empty());
    }

    #[test]
    fn daa_rows_pair_the_ownship_with_each_intruder() {
        let text = "NAME sx sy sz vx vy vz time\n\
            [none] [m] [m] [m] [m/s] [m/s] [m/s] [s]\n\
            own 0 0 100 10 0 0 0\n\
            i1 1000 30 100 -10 0 0 0\n\
            i2 500 -500 100 0 10 0 0\n\
            own 10 0 100 10 0 0 1\n\
            i1 990 30 100 -10 0 0 1\n";
        let trace = parse_daa(text).unwrap();
        let rows = daa_rows(&trace, &TH, Ellipsoid::DAIDALUS_SPHERE);
        let names: Vec<(Real, &str, &str)> = rows
            .iter()
            .map(|r| (r.t, r.a.as_str(), r.b.as_str()))
            .collect();
        assert_eq!(
            names,
            vec![(0.0, "own", "i1"), (0.0, "own", "i2"), (1.0, "own", "i1")]
        );
        assert!(close(rows[0].tau_mod_s.unwrap(), 49.98375));
        assert!(close(rows[1].tcpa_s, 50.0));
        assert!(close(rows[2].tcpa_s, 49.0) && close(rows[2].dcpa_m, 30.0));
    }

    #[test]
    fn daa_rows_of_a_geographic_head_on() {
        // Ownship flying north at 200 kn, intruder 0.5° of latitude north at the same
        // longitude flying south at 600 kn, both at 17000 ft: on the DAIDALUS sphere the range
        // is R sin(0.5°) with R = 1852 × 10800/π m.
        let text = "NAME lat lon alt vx vy vz time\n\
            [none] [deg] [deg] [ft] [knot] [knot] [fpm] [s]\n\
            own 34.0 -117.0 17000 0 200 0 0\n\
            intr 34.5 -117.0 17000 0 -600 0 0\n";
        let trace = parse_daa(text).unwrap();
        let th = AlertThresholds {
            t_ta_s: 35.0,
            dmod_m: 1222.32,
            zthr_m: 137.16,
        };
        let rows = daa_rows(&trace, &th, Ellipsoid::DAIDALUS_SPHERE);
        let r = &rows[0];
        let range = crate::geo::DAIDALUS_EARTH_RADIUS_M * 0.5_f64.to_radians().sin();
        assert!((r.range_h_m - range).abs() < 1e-6, "{}", r.range_h_m);
        assert_eq!(r.range_z_m, 0.0);
        // Closure 800 kn, rotated by the meridians' convergence only at second order.
        let closure = 800.0 * 1852.0 / 3600.0;
        assert!((r.closure_h_mps / closure - 1.0).abs() < 1e-4);
        assert!((r.tcpa_s - range / r.closure_h_mps).abs() < 1e-3 * r.tcpa_s);
        assert!(r.dcpa_m < 1.0);
        // WGS-84 gives a range shorter by the ratio of the radii of curvature (≈ 0.17%).
        let wgs = daa_rows(&trace, &th, Ellipsoid::WGS84);
        let ratio = wgs[0].range_h_m / r.range_h_m;
        assert!(ratio > 0.997 && ratio < 0.9995, "{ratio}");
    }
}
