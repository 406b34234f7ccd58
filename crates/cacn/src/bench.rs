//! Per-step cost at scale (issue 5): the simulation step of [`crate::sim::run`] on a random
//! airspace of thousands of UAVs, timed phase by phase, with the broad phase or with the
//! all-pairs reference.
//!
//! A step here is the step of `sim::run` without its log: the same [`Simulation`], driven
//! phase by phase and timed between phases (see [`StepTimes`]), so the bench times the
//! algorithm that `cacn run` flies. The two runs of a comparison fly the same UAVs, so they
//! must end in the same state; [`BenchRun::digest`] checks it.

use std::hash::{Hash, Hasher};
use std::time::Instant;

use crate::generate::{RandomAirspace, random_airspace};
use crate::math::Real;
use crate::network::BroadPhase;
use crate::picture::Mode;
use crate::resolve::{UnknownMethod, resolver_by_name};
use crate::scenario::Scenario;
use crate::sim::{Observer, Phase, Simulation, StepView};

/// The paper's traffic density (UAVs per km²): its random scenarios put 24 to 48 UAVs in a
/// circle of about 1 km radius (section 4.2, spec §9), 7.6 to 15.3 per km²; the densest is the
/// default.
pub const PAPER_DENSITY_PER_KM2: Real = 48.0 / std::f64::consts::PI;

/// What to benchmark.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchOptions {
    /// Number of UAVs.
    pub uavs: usize,
    /// Steps to time.
    pub steps: usize,
    /// Traffic density (UAVs per km² of the square of starts).
    pub density_per_km2: Real,
    /// Resolution method, by its `--method` name.
    pub method: String,
    /// Altitude band [low, high] of the UAVs (m); each flies level at its altitude.
    pub altitude_m: (Real, Real),
    /// Cruise speed (m/s).
    pub speed_mps: Real,
    /// Seed of the airspace and of the resolver.
    pub seed: u64,
    /// Rules of the CN resolver.
    pub cn: crate::params::CnOptions,
}

impl Default for BenchOptions {
    fn default() -> Self {
        Self {
            uavs: 1000,
            steps: 20,
            density_per_km2: PAPER_DENSITY_PER_KM2,
            method: "contraction".to_string(),
            altitude_m: (500.0, 800.0),
            speed_mps: 10.0,
            seed: 1,
            cn: crate::params::CnOptions::default(),
        }
    }
}

/// Random airspace: `uavs` UAVs start uniformly in a square of √(uavs/density) km side,
/// centred on the origin, at least 1.5 separations apart, at uniform altitudes of the band,
/// each on a level straight route of 20 km in a uniformly random heading, at `speed_mps`:
/// [`crate::generate::random_airspace`] with the bench's route length and speed.
pub fn airspace(o: &BenchOptions) -> Scenario {
    let mut s = random_airspace(&RandomAirspace {
        n: o.uavs,
        density_per_km2: o.density_per_km2,
        route_m: 20_000.0,
        altitude_m: o.altitude_m,
        seed: o.seed,
    });
    s.name = Some(format!(
        "bench-n{}-d{:.1}-s{}",
        o.uavs, o.density_per_km2, o.seed
    ));
    s.params.speed_mps = o.speed_mps;
    s.params.cn = o.cn;
    s.params.seed = o.seed;
    s
}

/// Wall time of each phase of one step (s): the phases of [`Simulation`], and apart from them
/// the bench's own count of the collision spaces between detection and resolution.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepTimes {
    /// Guidance: every UAV plans its step ([`Simulation::plan`]).
    pub plan: Real,
    /// Detection: the threat network and its alerts, found by the broad phase (or all pairs)
    /// and classified pair by pair in one pass ([`Simulation::detect`]).
    pub detect: Real,
    /// The bench's count of the collision spaces (the components of the network that hold an
    /// alert, [`StepLoad::largest_component`]), timed apart: no host's step computes them (the
    /// resolver forms each alert's own space), so they are not in `total`. At a million UAVs
    /// the walk over their components took a tenth of a second of the step.
    pub network: Real,
    /// Selection and commands: holds of returning UAVs in alert, then the resolver (key nodes,
    /// senses, manoeuvres, re-prediction) ([`Simulation::resolve`]).
    pub resolve: Real,
    /// The return test of every avoiding UAV, and the returns it decides
    /// ([`Simulation::returns`]).
    pub returns: Real,
    /// Motion and the separation monitor ([`Simulation::advance`]).
    pub advance: Real,
    /// The whole step: the simulation's phases, without the bench's count of the spaces.
    pub total: Real,
}

impl StepTimes {
    /// The phases of the step by name, in the order they run: plan, detect, resolve,
    /// returns, advance (their sum is the step, up to the observer's own time).
    pub fn phases(&self) -> [(&'static str, Real); 5] {
        [
            ("plan", self.plan),
            ("detect", self.detect),
            ("resolve", self.resolve),
            ("returns", self.returns),
            ("advance", self.advance),
        ]
    }
}

/// The slowest step of a run ([`BenchRun::slowest_step`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlowestStep {
    /// Its index (0: the first step).
    pub step: usize,
    /// Its wall-clock time (ms).
    pub ms: Real,
    /// The phase it spent most of that time in.
    pub phase: &'static str,
    /// That phase's time (ms).
    pub phase_ms: Real,
}

/// What a step found, to see the load behind the times.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StepLoad {
    /// Pairs in traffic alert.
    pub alerts: usize,
    /// Edges of the threat network.
    pub edges: usize,
    /// Connected components of the network that hold an alert.
    pub spaces: usize,
    /// UAVs in the largest such component (the whole airspace once the network percolates).
    pub largest_component: usize,
    /// UAVs in the largest collision space a key node was chosen in by the resolver.
    pub largest_space: usize,
    /// Key-node selections made by the resolver.
    pub key_nodes: usize,
    /// UAVs avoiding after the step's commands.
    pub avoiding: usize,
}

/// One timed run.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchRun {
    /// How pairs were found.
    pub phase: BroadPhase,
    /// UAVs actually placed (fewer than asked only at densities too high for the spacing).
    pub uavs: usize,
    /// Per-step wall-clock times.
    pub times: Vec<StepTimes>,
    /// Per-step CPU times of the thread that ran the step (work of other threads excluded),
    /// where the system tells them (Unix): on a shared machine they leave out the time spent
    /// waiting for a core. Empty when unavailable.
    pub cpu_times: Vec<StepTimes>,
    /// Per-step load.
    pub load: Vec<StepLoad>,
    /// Peak resident memory of the process during the run (MB), where the system tells it.
    pub peak_rss_mb: Option<Real>,
    /// Losses of separation and smallest distance seen by the monitor.
    pub los_events: usize,
    /// Smallest 3D distance over the run (m).
    pub min_separation_m: Option<Real>,
    /// A digest of the final state of every UAV and of the events: equal digests, same flight.
    pub digest: u64,
}

/// The median and the 99th percentile (nearest rank) of `xs`.
pub fn median_p99(xs: &[Real]) -> (Real, Real) {
    if xs.is_empty() {
        return (Real::NAN, Real::NAN);
    }
    let mut v = xs.to_vec();
    v.sort_by(Real::total_cmp);
    let n = v.len();
    let median = if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    };
    let rank = ((0.99 * n as Real).ceil() as usize).clamp(1, n);
    (median, v[rank - 1])
}

impl BenchRun {
    /// Median and p99 of one phase, wall clock, in milliseconds.
    pub fn ms(&self, phase: impl Fn(&StepTimes) -> Real) -> (Real, Real) {
        let xs: Vec<Real> = self.times.iter().map(|t| phase(t) * 1e3).collect();
        median_p99(&xs)
    }

    /// The slowest step by wall clock: its index, its time and the phase it spent most of it
    /// in, with that phase's time (ms); `None` before any step. A burst (the first step
    /// resolving every alert at once) shows here with the phase that pays for it.
    pub fn slowest_step(&self) -> Option<SlowestStep> {
        let (step, t) = self
            .times
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total.total_cmp(&b.1.total))?;
        let (phase, phase_s) = t
            .phases()
            .into_iter()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or(("plan", 0.0));
        Some(SlowestStep {
            step,
            ms: t.total * 1e3,
            phase,
            phase_ms: phase_s * 1e3,
        })
    }

    /// Median and p99 of one phase, thread CPU time, in milliseconds; `None` when unavailable.
    pub fn cpu_ms(&self, phase: impl Fn(&StepTimes) -> Real) -> Option<(Real, Real)> {
        if self.cpu_times.is_empty() {
            return None;
        }
        let xs: Vec<Real> = self.cpu_times.iter().map(|t| phase(t) * 1e3).collect();
        Some(median_p99(&xs))
    }
}

/// The CPU time this thread has run (s): `CLOCK_THREAD_CPUTIME_ID`, on Unix.
pub fn thread_cpu_s() -> Option<Real> {
    #[cfg(unix)]
    {
        let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
        Some(t.tv_sec as Real + t.tv_nsec as Real * 1e-9)
    }
    #[cfg(not(unix))]
    {
        None
    }
}

/// Wall-clock and thread CPU time since the last lap.
struct Clock {
    wall: Instant,
    cpu: Option<Real>,
}

impl Clock {
    fn start() -> Self {
        Self {
            wall: Instant::now(),
            cpu: thread_cpu_s(),
        }
    }

    /// (wall, cpu) seconds since the last lap, and restart.
    fn lap(&mut self) -> (Real, Real) {
        let wall = self.wall.elapsed().as_secs_f64();
        let now = thread_cpu_s();
        let cpu = match (self.cpu, now) {
            (Some(a), Some(b)) => b - a,
            _ => Real::NAN,
        };
        *self = Self {
            wall: Instant::now(),
            cpu: now,
        };
        (wall, cpu)
    }
}

/// The observer that times every phase of every step (wall and thread CPU), sizes the step's
/// load, and hashes its decisions into the run's digest.
struct PhaseTimer {
    times: Vec<StepTimes>,
    cpu_times: Vec<StepTimes>,
    load: Vec<StepLoad>,
    events: std::collections::hash_map::DefaultHasher,
    st: StepTimes,
    cpu: StepTimes,
    ld: StepLoad,
    clock: Option<Clock>,
    whole: Option<Clock>,
    step: usize,
}

impl PhaseTimer {
    fn new(steps: usize) -> Self {
        Self {
            times: Vec::with_capacity(steps),
            cpu_times: Vec::with_capacity(steps),
            load: Vec::with_capacity(steps),
            events: std::collections::hash_map::DefaultHasher::new(),
            st: StepTimes::default(),
            cpu: StepTimes::default(),
            ld: StepLoad::default(),
            clock: None,
            whole: None,
            step: 0,
        }
    }
}

impl Observer for PhaseTimer {
    fn on_phase_begin(&mut self, phase: Phase) {
        if phase == Phase::Plan {
            self.whole = Some(Clock::start());
        }
        self.clock = Some(Clock::start());
    }

    fn on_phase_end(&mut self, phase: Phase, view: &StepView<'_, '_>) {
        let (wall, cpu) = self.clock.as_mut().map_or((0.0, 0.0), Clock::lap);
        let (st, c) = (&mut self.st, &mut self.cpu);
        match phase {
            Phase::Plan => (st.plan, c.plan) = (wall, cpu),
            Phase::Detect => {
                (st.detect, c.detect) = (wall, cpu);
                // The collision spaces, the components that hold an alert: the bench's own
                // phase, to size the percolation the resolver no longer pays for.
                if let (Some(step), Some(clock)) = (view.step, self.clock.as_mut()) {
                    let spaces = step.network.collision_spaces();
                    (st.network, c.network) = clock.lap();
                    self.ld = StepLoad {
                        alerts: step.network.alerts().len(),
                        edges: step.network.graph.edge_count(),
                        spaces: spaces.len(),
                        largest_component: spaces.iter().map(Vec::len).max().unwrap_or(0),
                        ..StepLoad::default()
                    };
                }
            }
            Phase::Resolve => {
                (st.resolve, c.resolve) = (wall, cpu);
                if let Some(step) = view.step {
                    self.ld.key_nodes = step.decision.key_nodes.len();
                    self.ld.largest_space = step
                        .decision
                        .events
                        .iter()
                        .filter_map(|e| match &e.kind {
                            crate::picture::EventKind::KeyNode {
                                collision_space, ..
                            } => Some(collision_space.len()),
                            _ => None,
                        })
                        .max()
                        .unwrap_or(0);
                }
            }
            Phase::Returns => {
                (st.returns, c.returns) = (wall, cpu);
                self.ld.avoiding = view
                    .sim
                    .uavs()
                    .iter()
                    .filter(|u| u.mode == Mode::Avoid)
                    .count();
            }
            Phase::Advance => {
                (st.advance, c.advance) = (wall, cpu);
                let (wall, cpu) = self.whole.as_mut().map_or((0.0, 0.0), Clock::lap);
                // The bench's own count of the spaces is not the step's.
                (st.total, c.total) = (wall - st.network, cpu - c.network);
                if let Some(step) = view.step {
                    let d = &step.decision;
                    (self.step, d.events.len(), &d.key_nodes, &d.returned).hash(&mut self.events);
                }
                self.times.push(std::mem::take(&mut self.st));
                self.cpu_times.push(std::mem::take(&mut self.cpu));
                self.load.push(std::mem::take(&mut self.ld));
                self.step += 1;
            }
        }
    }
}

/// The peak resident set size of this process (MB), from `/proc/self/status` (Linux).
pub fn peak_rss_mb() -> Option<Real> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: Real = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// Resets the peak resident set size to the current one, so the next [`peak_rss_mb`] is the
/// peak of what follows (Linux 4.0 and later; a no-op elsewhere).
pub fn reset_peak_rss() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// Flies `scenario` for `steps` steps with the resolver called `method`, finding pairs by
/// `phase`, and times every phase of every step.
///
/// # Errors
/// [`UnknownMethod`] when `method` is not a resolver's name.
pub fn run_scenario(
    scenario: &Scenario,
    steps: usize,
    method: &str,
    phase: BroadPhase,
) -> Result<BenchRun, UnknownMethod> {
    let scenario = &*scenario.in_id_order();
    let mut resolver = resolver_by_name(method, scenario.params.seed)?;
    reset_peak_rss();
    let mut sim = Simulation::new(scenario, phase);
    let mut timer = PhaseTimer::new(steps);
    for _ in 0..steps {
        sim.step(resolver.as_mut(), &mut timer);
    }
    let PhaseTimer {
        times,
        cpu_times,
        load,
        events,
        ..
    } = timer;
    let peak = peak_rss_mb();
    let (uavs, report) = sim.finish();
    let mut h = std::collections::hash_map::DefaultHasher::new();
    events.finish().hash(&mut h);
    for u in &uavs {
        for x in [u.pos.x, u.pos.y, u.pos.z, u.pitch, u.heading] {
            x.to_bits().hash(&mut h);
        }
        (u.mode as u8).hash(&mut h);
        u.command.map(|c| c.target_z.to_bits()).hash(&mut h);
    }
    report.min.map(|m| (m.0.to_bits(), m.1)).hash(&mut h);
    report.los.len().hash(&mut h);
    Ok(BenchRun {
        phase,
        uavs: uavs.len(),
        times,
        cpu_times: if thread_cpu_s().is_some() {
            cpu_times
        } else {
            Vec::new()
        },
        load,
        peak_rss_mb: peak,
        los_events: report.los.len(),
        min_separation_m: report.min.map(|m| m.0),
        digest: h.finish(),
    })
}

/// Builds the airspace of `o` and times it with `phase` (see [`run_scenario`]).
///
/// # Errors
/// [`UnknownMethod`] when `o.method` is not a resolver's name.
///
/// # Examples
/// ```
/// use cacn::bench::{BenchOptions, run};
/// use cacn::network::BroadPhase;
/// let o = BenchOptions { uavs: 200, steps: 3, ..BenchOptions::default() };
/// let grid = run(&o, BroadPhase::Grid).unwrap();
/// let reference = run(&o, BroadPhase::AllPairs).unwrap();
/// assert_eq!(grid.times.len(), 3);
/// assert_eq!(grid.digest, reference.digest);
/// ```
pub fn run(o: &BenchOptions, phase: BroadPhase) -> Result<BenchRun, UnknownMethod> {
    let scenario = airspace(o);
    run_scenario(&scenario, o.steps, &o.method, phase)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn airspace_has_the_density_and_spacing_asked() {
        let o = BenchOptions {
            uavs: 2000,
            ..BenchOptions::default()
        };
        let s = airspace(&o);
        assert_eq!(s.uavs.len(), 2000);
        let side = 1000.0 * (2000.0 / PAPER_DENSITY_PER_KM2).sqrt();
        for u in &s.uavs {
            assert!(u.start.x.abs() <= side / 2.0 && u.start.y.abs() <= side / 2.0);
            assert!((500.0..800.0).contains(&u.start.z));
            assert_eq!(u.goal.z, u.start.z);
        }
        // Nobody starts within 1.5 separations of another.
        for (a, u) in s.uavs.iter().enumerate() {
            for w in &s.uavs[a + 1..] {
                assert!((u.start - w.start).length() >= 52.5);
            }
        }
    }

    #[test]
    fn percentiles_by_nearest_rank() {
        let xs: Vec<Real> = (1..=100).map(Real::from).collect();
        assert_eq!(median_p99(&xs), (50.5, 99.0));
        assert_eq!(median_p99(&[3.0, 1.0, 2.0]), (2.0, 3.0));
    }

    /// The bench flies what `sim::run` flies: the same UAVs avoiding after each step's
    /// returns, the same key nodes, the same separation.
    #[test]
    fn bench_flies_what_run_flies() {
        let o = BenchOptions {
            uavs: 150,
            density_per_km2: 60.0,
            altitude_m: (500.0, 520.0),
            ..BenchOptions::default()
        };
        let steps = 60;
        let mut scenario = airspace(&o);
        scenario.params.max_time_s = steps as Real * scenario.params.step_s;
        let mut resolver = resolver_by_name(&o.method, o.seed).unwrap();
        let flown = crate::sim::run(&scenario, resolver.as_mut());
        let timed = run_scenario(&scenario, steps, &o.method, BroadPhase::Grid).unwrap();
        assert_eq!(flown.summary.steps, steps);
        let n = scenario.uavs.len();
        let avoiding: Vec<usize> = flown.rows[..steps * n]
            .chunks(n)
            .map(|rows| rows.iter().filter(|r| r.mode == Mode::Avoid).count())
            .collect();
        let timed_avoiding: Vec<usize> = timed.load.iter().map(|l| l.avoiding).collect();
        assert_eq!(timed_avoiding, avoiding);
        let key_nodes: usize = timed.load.iter().map(|l| l.key_nodes).sum();
        assert_eq!(key_nodes, flown.summary.key_node_selections);
        assert_eq!(timed.los_events, flown.summary.los_events);
        assert_eq!(timed.min_separation_m, flown.summary.min_separation_m);
        // The scenario exercises returns and holds, where the two could drift apart.
        let returns = flown
            .events
            .iter()
            .filter(|e| matches!(e.kind, crate::picture::EventKind::Return { .. }))
            .count();
        assert!(returns > 0);
    }

    #[test]
    fn grid_and_reference_fly_the_same() {
        let o = BenchOptions {
            uavs: 400,
            steps: 6,
            density_per_km2: 60.0,
            altitude_m: (500.0, 520.0),
            ..BenchOptions::default()
        };
        let g = run(&o, BroadPhase::Grid).unwrap();
        let r = run(&o, BroadPhase::AllPairs).unwrap();
        assert_eq!(g.load, r.load);
        assert_eq!(g.digest, r.digest);
        assert!(g.load.iter().any(|l| l.alerts > 0 && l.key_nodes > 0));
    }
}
