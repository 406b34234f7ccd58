//! The semantic rules of a scenario: what serde's types cannot say (finite numbers, ranges,
//! unique ids, flyable routes, separated starts). Shared by files and scenarios built in code.

use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::f64::consts::FRAC_PI_2;

use super::Scenario;
use super::error::Problem;
use crate::math::{Real, Vec3, horizontal};
use crate::params::Params;

/// At most this many "starts too close" problems are listed one by one; a scenario that puts
/// thousands of UAVs on one spot gets a count for the rest instead of millions of lines.
const MAX_PAIR_PROBLEMS: usize = 100;

impl Scenario {
    /// Every problem of the scenario, without locations (see [`super::load`] for located
    /// ones). Empty means valid: every number finite and within its range (an origin's
    /// latitude within ±90°), at least one UAV,
    /// ids non-empty and unique, starts and goals between the altitude limits, each route no
    /// steeper than the pitch bound, and no two UAVs starting closer than the separation.
    ///
    /// A rule that depends on an invalid value is skipped rather than reported twice (a NaN
    /// start is reported as such, not also as "below the floor").
    ///
    /// # Complexity
    /// O(n) expected time and space in the number of UAVs n: the start-separation check hashes
    /// starts into cells of the separation's size.
    pub fn validate(&self) -> Vec<Problem> {
        let mut c = Checker {
            problems: non_finite(self),
        };
        if let Some(o) = self.origin
            && o.lat_deg.is_finite()
            && o.lat_deg.abs() > 90.0
        {
            c.push(
                "origin.lat_deg",
                format!(
                    "latitude must be within [-90, 90] degrees, got {}",
                    o.lat_deg
                ),
            );
        }
        let limits = check_params(&mut c, &self.params);
        check_uavs(&mut c, self, limits);
        c.problems
    }
}

/// Every number of the scenario that is NaN or infinite (TOML has `nan` and `inf`
/// literals), one problem each.
pub(super) fn non_finite(s: &Scenario) -> Vec<Problem> {
    let mut out = Vec::new();
    let mut check = |field: &dyn Fn() -> String, v: Real| {
        if !v.is_finite() {
            out.push(Problem::new(
                field(),
                format!("must be a finite number, got {v}"),
            ));
        }
    };
    let p = &s.params;
    let w = &p.sense_weights;
    let params = [
        ("step_s", Some(p.step_s)),
        ("separation_m", Some(p.separation_m)),
        ("speed_mps", Some(p.speed_mps)),
        ("t_ta_s", Some(p.t_ta_s)),
        ("dmod_m", Some(p.dmod_m)),
        ("zthr_m", Some(p.zthr_m)),
        ("pitch_max_rad", Some(p.pitch_max_rad)),
        ("pitch_rate_max_rad_s", Some(p.pitch_rate_max_rad_s)),
        ("min_altitude_m", Some(p.min_altitude_m)),
        ("max_altitude_m", Some(p.max_altitude_m)),
        ("max_time_s", Some(p.max_time_s)),
        ("t_net_s", p.t_net_s),
        ("margin", Some(p.margin)),
        ("sense_weights.intruders", Some(w.intruders)),
        ("sense_weights.robustness", Some(w.robustness)),
        ("sense_weights.components", Some(w.components)),
        ("rtf_radius_m", p.rtf_radius_m),
    ];
    for (name, v) in params {
        if let Some(v) = v {
            check(&|| format!("params.{name}"), v);
        }
    }
    if let Some(o) = s.origin {
        for (name, v) in [
            ("lat_deg", o.lat_deg),
            ("lon_deg", o.lon_deg),
            ("alt_m", o.alt_m),
        ] {
            check(&|| format!("origin.{name}"), v);
        }
    }
    for (i, u) in s.uavs.iter().enumerate() {
        for (name, point) in [("start", u.start), ("goal", u.goal)] {
            for (k, v) in point.to_array().into_iter().enumerate() {
                check(&|| format!("uav[{i}].{name}[{k}]"), v);
            }
        }
        if let Some(v) = u.speed_mps {
            check(&|| format!("uav[{i}].speed_mps"), v);
        }
    }
    out
}

/// Collects problems. Each check returns whether the value passed, so dependent rules can
/// be skipped; non-finite values fail silently, [`non_finite`] having reported them.
struct Checker {
    problems: Vec<Problem>,
}

impl Checker {
    fn push(&mut self, field: impl Into<String>, message: impl Into<String>) {
        self.problems.push(Problem::new(field, message));
    }

    fn positive(&mut self, field: &str, what: &str, v: Real) -> bool {
        if !v.is_finite() {
            return false;
        }
        if v > 0.0 {
            true
        } else {
            self.push(field, format!("{what} must be > 0, got {v}"));
            false
        }
    }

    fn at_least(&mut self, field: &str, what: &str, v: Real, min: Real) -> bool {
        if !v.is_finite() {
            return false;
        }
        if v >= min {
            true
        } else {
            self.push(field, format!("{what} must be >= {min}, got {v}"));
            false
        }
    }

    /// An angle strictly between 0 and π/2.
    fn angle(&mut self, field: &str, what: &str, v: Real) -> bool {
        if !v.is_finite() {
            return false;
        }
        if v > 0.0 && v < FRAC_PI_2 {
            true
        } else {
            self.push(
                field,
                format!("{what} must be in (0, pi/2) = (0, {FRAC_PI_2:.6}), got {v}"),
            );
            false
        }
    }
}

/// The parameters that the UAV rules depend on, known to be valid.
struct Limits {
    separation_m: Option<Real>,
    altitude: Option<(Real, Real)>,
    pitch_max_rad: Option<Real>,
}

fn check_params(c: &mut Checker, p: &Params) -> Limits {
    c.positive("params.step_s", "time step", p.step_s);
    let separation = c.at_least("params.separation_m", "separation", p.separation_m, 0.0);
    c.positive("params.speed_mps", "speed", p.speed_mps);
    c.positive("params.t_ta_s", "traffic-alert time threshold", p.t_ta_s);
    c.at_least("params.dmod_m", "DMOD", p.dmod_m, 0.0);
    c.at_least("params.zthr_m", "ZTHR", p.zthr_m, 0.0);
    let pitch = c.angle("params.pitch_max_rad", "pitch bound", p.pitch_max_rad);
    c.angle(
        "params.pitch_rate_max_rad_s",
        "pitch-rate limit",
        p.pitch_rate_max_rad_s,
    );
    let mut altitude = None;
    if p.min_altitude_m.is_finite() && p.max_altitude_m.is_finite() {
        if p.min_altitude_m < p.max_altitude_m {
            altitude = Some((p.min_altitude_m, p.max_altitude_m));
        } else {
            c.push(
                "params.max_altitude_m",
                format!(
                    "maximum altitude must be > min_altitude_m = {}, got {}",
                    p.min_altitude_m, p.max_altitude_m
                ),
            );
        }
    }
    c.positive("params.max_time_s", "time limit", p.max_time_s);
    if let Some(t) = p.t_net_s {
        c.positive("params.t_net_s", "network look-ahead", t);
    }
    c.at_least("params.margin", "vertical margin", p.margin, 1.0);
    let w = &p.sense_weights;
    let weights = [
        ("params.sense_weights.intruders", w.intruders),
        ("params.sense_weights.robustness", w.robustness),
        ("params.sense_weights.components", w.components),
    ];
    let mut weights_ok = true;
    for (field, v) in weights {
        weights_ok &= c.at_least(field, "sense weight", v, 0.0);
    }
    if weights_ok && weights.iter().all(|&(_, v)| v == 0.0) {
        c.push(
            "params.sense_weights",
            "sense weights must not all be zero (the objective would not choose)",
        );
    }
    if let Some(r) = p.rtf_radius_m {
        c.positive("params.rtf_radius_m", "residual-threat radius", r);
    }
    Limits {
        separation_m: separation.then_some(p.separation_m),
        altitude,
        pitch_max_rad: pitch.then_some(p.pitch_max_rad),
    }
}

fn check_uavs(c: &mut Checker, s: &Scenario, limits: Limits) {
    if s.uavs.is_empty() {
        c.push(
            "uav",
            "a scenario needs at least one UAV (a [[uav]] table, or the `uav` array in JSON)",
        );
        return;
    }
    let mut first_index: HashMap<&str, usize> = HashMap::with_capacity(s.uavs.len());
    // Indices of the UAVs whose start is finite and within the limits, for the pair check.
    let mut placed = Vec::with_capacity(s.uavs.len());
    for (i, u) in s.uavs.iter().enumerate() {
        let f = |name: &str| format!("uav[{i}].{name}");
        check_id(c, &f("id"), &u.id, i, &mut first_index);
        if let Some(v) = u.speed_mps {
            c.positive(&f("speed_mps"), "speed", v);
        }
        let start_ok = u.start.is_finite();
        let goal_ok = u.goal.is_finite();
        let start_in = start_ok && check_altitude(c, &f("start[2]"), "start", u.start, &limits);
        let goal_in = goal_ok && check_altitude(c, &f("goal[2]"), "goal", u.goal, &limits);
        if start_in {
            placed.push(i);
        }
        if !(start_ok && goal_ok) {
            continue;
        }
        let d = u.goal - u.start;
        if d == Vec3::ZERO {
            c.push(
                f("goal"),
                format!(
                    "goal equals start {}: the route has no length",
                    fmt_point(u.start)
                ),
            );
            continue;
        }
        if let (Some(pitch_max), true, true) = (limits.pitch_max_rad, start_in, goal_in) {
            let run = horizontal(d).length();
            let climb = d.z.abs().atan2(run);
            if climb > pitch_max {
                c.push(
                    f("goal"),
                    format!(
                        "the route {} at {climb:.4} rad ({:.1} deg: {} m over {} m \
                         horizontally), steeper than pitch_max_rad = {pitch_max}; \
                         a UAV cannot fly it",
                        if d.z > 0.0 { "climbs" } else { "descends" },
                        climb.to_degrees(),
                        fmt_num(d.z.abs()),
                        fmt_num(run),
                    ),
                );
            }
        }
    }
    if let Some(sep) = limits.separation_m {
        check_start_separation(c, s, &placed, sep);
    }
}

fn check_id<'a>(
    c: &mut Checker,
    field: &str,
    id: &'a str,
    i: usize,
    first_index: &mut HashMap<&'a str, usize>,
) {
    if id.trim().is_empty() {
        c.push(field, format!("id must not be empty, got {id:?}"));
        return;
    }
    if id.chars().any(char::is_control) {
        c.push(
            field,
            format!("id must not contain control characters (tabs, newlines), got {id:?}"),
        );
    }
    match first_index.entry(id) {
        Entry::Occupied(e) => c.push(
            field,
            format!("duplicate id {id:?}: uav[{}] has it already", e.get()),
        ),
        Entry::Vacant(e) => {
            e.insert(i);
        }
    }
}

fn check_altitude(c: &mut Checker, field: &str, what: &str, p: Vec3, limits: &Limits) -> bool {
    let Some((floor, ceiling)) = limits.altitude else {
        return true;
    };
    if p.z < floor {
        c.push(
            field,
            format!(
                "{what} altitude is below min_altitude_m = {floor}, got {}",
                p.z
            ),
        );
        false
    } else if p.z > ceiling {
        c.push(
            field,
            format!(
                "{what} altitude is above max_altitude_m = {ceiling}, got {}",
                p.z
            ),
        );
        false
    } else {
        true
    }
}

/// Reports each pair of UAVs (among `placed`) whose starts are closer (3D) than `sep`.
fn check_start_separation(c: &mut Checker, s: &Scenario, placed: &[usize], sep: Real) {
    if sep <= 0.0 {
        return;
    }
    // Cells of side `sep`: a pair closer than `sep` lies in the same or adjacent cells.
    // `as i64` saturates, so far-away points share the outermost cells but stay correct.
    let cell = |p: Vec3| {
        [
            (p.x / sep).floor() as i64,
            (p.y / sep).floor() as i64,
            (p.z / sep).floor() as i64,
        ]
    };
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    let mut pairs = Vec::new();
    for &j in placed {
        let pj = s.uavs[j].start;
        let [cx, cy, cz] = cell(pj);
        for dx in -1..=1_i64 {
            for dy in -1..=1_i64 {
                for dz in -1..=1_i64 {
                    let key = [
                        cx.saturating_add(dx),
                        cy.saturating_add(dy),
                        cz.saturating_add(dz),
                    ];
                    let Some(members) = grid.get(&key) else {
                        continue;
                    };
                    for &i in members {
                        let d = s.uavs[i].start.distance(pj);
                        if d < sep {
                            pairs.push((i, j, d));
                        }
                    }
                }
            }
        }
        grid.entry([cx, cy, cz]).or_default().push(j);
    }
    // Saturated cells can be visited twice for the same pair: report each pair once.
    pairs.sort_by_key(|&(i, j, _)| (j, i));
    pairs.dedup_by_key(|&mut (i, j, _)| (i, j));
    let total = pairs.len();
    for &(i, j, d) in pairs.iter().take(MAX_PAIR_PROBLEMS) {
        let (a, b) = (&s.uavs[i].id, &s.uavs[j].id);
        c.push(
            format!("uav[{j}].start"),
            format!(
                "{b:?} starts {} m from {a:?} (uav[{i}]), closer than separation_m = {sep}",
                fmt_num(d)
            ),
        );
    }
    if total > MAX_PAIR_PROBLEMS {
        c.push(
            "uav",
            format!(
                "and {} more pairs of UAVs start closer than separation_m = {sep}",
                total - MAX_PAIR_PROBLEMS
            ),
        );
    }
}

/// A length for a message: three decimals at most, no trailing zeros.
fn fmt_num(v: Real) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

fn fmt_point(p: Vec3) -> String {
    format!("[{}, {}, {}]", p.x, p.y, p.z)
}
