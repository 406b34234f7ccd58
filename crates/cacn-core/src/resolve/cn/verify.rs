//! Verification by flying ahead (docs/spec.md §7, revised): a command is checked by flying the
//! vehicle's own response to it, step by step with the guidance of eq. 19 (pitch bound, pitch-rate
//! limit, levelling off, floor and ceiling), against every other track flying its own intent, and
//! measuring the smallest 3-D distance between the two paths, exactly between the samples.
//!
//! A level change planned with an instant response arrives late on a slow vehicle (at 0.15 rad/s
//! of pitch rate a 10 m/s UAV needs over 3 s to reach its climb rate, and as long to level off);
//! flying the guidance itself makes the check honour whatever the vehicle's performance is, so a
//! slower vehicle is told to start earlier or climb faster instead of arriving late.

use crate::math::{Real, Vec3, horizontal};
use crate::params::{Params, ProtectedVolume};
use crate::picture::{Command, Flight, Mode, Traffic, VerticalCommand};

/// The positions of one track at now and at each of the coming steps (`pos[i]` after i steps of
/// Δt); shorter than the horizon when the track arrives (it then leaves the airspace).
pub type Path = Vec<Vec3>;

/// Flies `flight` ahead for `steps` steps of Δt with its own guidance: the step already planned
/// first, then each later step planned by [`Flight::plan_step`] from the pitch just flown, as the
/// simulator's vehicles do. Arrival ends the path (within a step of the goal, or over it within
/// three separations vertically, as the simulator decides).
///
/// # Complexity
/// O(steps).
pub fn fly_ahead(flight: &Flight, params: &Params, steps: usize) -> Path {
    let mut f = *flight;
    let mut out = Vec::with_capacity(steps + 1);
    out.push(f.pos);
    if f.mode != Mode::Arrived {
        fly_on(&mut f, &mut out, steps, params);
    }
    out
}

/// Flies `f` on for at most `steps` steps of [`fly_ahead`]'s loop, each sample pushed on
/// `path`; whether arrival ended it (`f` is then left at its last step before the goal).
fn fly_on(f: &mut Flight, path: &mut Path, steps: usize, params: &Params) -> bool {
    for _ in 0..steps {
        match step_ahead(f, params) {
            Ahead::Moved(p) => path.push(p),
            Ahead::Arrived(goal) => {
                path.push(goal);
                return true;
            }
        }
    }
    false
}

/// One step of [`fly_ahead`].
enum Ahead {
    /// The position after the step; the flight is re-planned for the next.
    Moved(Vec3),
    /// Arrival: the goal, where the path ends (the flight is left as it was).
    Arrived(Vec3),
}

/// One step of [`fly_ahead`]'s loop on `f`: the same code whether a path is flown whole or
/// resumed ([`PathMemory`]), so both give the same samples bit for bit.
fn step_ahead(f: &mut Flight, params: &Params) -> Ahead {
    let dt = params.step_s;
    let to_goal = f.goal - f.pos;
    let over_goal = horizontal(to_goal).length() <= f.speed * dt
        && to_goal.z.abs() <= 3.0 * params.separation_m;
    if to_goal.length() <= f.speed * dt || over_goal {
        return Ahead::Arrived(f.goal);
    }
    f.pitch_flown = f.pitch;
    f.pos += f.velocity() * dt;
    f.pos.z = f.pos.z.clamp(params.min_altitude_m, params.max_altitude_m);
    let p = f.pos;
    f.plan_step(params);
    Ahead::Moved(p)
}

/// Every bit of a flight's state that its path depends on: two flights with the same bits fly
/// the same path (`==` on floats would take −0 for +0 and never match a NaN). The state is
/// taken apart field by field, so a field added to [`Flight`] or its command does not compile
/// here until it is added to the key.
fn flight_bits(f: &Flight) -> [u64; 23] {
    let Flight {
        pos,
        speed,
        heading,
        pitch,
        pitch_flown,
        track_override,
        start,
        goal,
        mode,
        command,
        reversals,
    } = *f;
    let v = |x: Vec3| [x.x.to_bits(), x.y.to_bits(), x.z.to_bits()];
    let (p, s, g) = (v(pos), v(start), v(goal));
    let c = command.map(|c| {
        let VerticalCommand {
            sense,
            target_z,
            rate_mps,
            intruder,
            issued_at,
        } = c;
        [
            sense as u64,
            target_z.to_bits(),
            rate_mps.to_bits(),
            intruder.map_or(u64::MAX, |j| j as u64),
            issued_at.to_bits(),
        ]
    });
    let c = c.unwrap_or([0, 0, 0, u64::MAX, 0]);
    [
        p[0],
        p[1],
        p[2],
        speed.to_bits(),
        heading.to_bits(),
        pitch.to_bits(),
        pitch_flown.to_bits(),
        u64::from(track_override.is_some()),
        track_override.map_or(0, Real::to_bits),
        s[0],
        s[1],
        s[2],
        g[0],
        g[1],
        g[2],
        mode as u64,
        u64::from(command.is_some()),
        c[0],
        c[1],
        c[2],
        c[3],
        c[4],
        u64::from(reversals),
    ]
}

/// A kept path and where it can be resumed from.
#[derive(Debug, Clone)]
struct Kept {
    /// The state the path was flown from, and when (s).
    at: Flight,
    t: Real,
    /// The state after its last step, to fly on from.
    end: Flight,
    /// Whether arrival ended it before the horizon.
    ended: bool,
    /// The path (empty while lent to a [`Rollouts`]).
    path: Path,
    /// Its boxes, lent with it: refilled in place when the path is resumed, so a step of a
    /// million tracks does not allocate (and fault in) a fresh list for each.
    bounds: Bounds,
}

/// The paths of cooperative tracks flown at one decision, kept for the next by track index.
/// A track flying its intent between two decisions m steps apart is, at the second, in the
/// state its path had after m steps (the vehicles fly the same guidance,
/// [`Flight::plan_step`]): its new path is the old one less its first m samples plus m steps
/// more, 2m steps of guidance instead of a horizon's. Whether that holds is checked bit for bit
/// on the whole state, never assumed: a track commanded, re-sensed or re-ordered since is flown
/// whole. Decisions are the same with or without it.
#[derive(Debug, Clone, Default)]
pub struct PathMemory {
    /// The flight model's parameters and the horizon the paths were flown with (any change
    /// forgets them all).
    params: [u64; 8],
    steps: usize,
    kept: Vec<Option<Kept>>,
    /// How many paths were resumed rather than flown whole.
    resumed: usize,
}

impl PathMemory {
    /// Ready for a decision over `n` tracks with `params` and a horizon of `steps`.
    fn prepare(&mut self, n: usize, params: &Params, steps: usize) {
        let key = crate::picture::model_key(params);
        if key != self.params || steps != self.steps {
            self.kept.clear();
            self.params = key;
            self.steps = steps;
        }
        self.kept.resize(n, None);
    }

    /// [`fly_ahead`] of `flight`, track `k`, at time `t`, for the prepared horizon: resumed
    /// from the path kept for it where its state is the one that path foresaw, and lent out
    /// (handed back by [`PathMemory::restore`]).
    fn fly(&mut self, k: usize, flight: &Flight, t: Real, params: &Params) -> (Path, Bounds) {
        let (path, bounds, resumed) = fly_slot(&mut self.kept[k], flight, t, params, self.steps);
        self.resumed += usize::from(resumed);
        (path, bounds)
    }

    /// Takes back the path of track `k` and its boxes lent by [`PathMemory::fly`].
    fn restore(&mut self, k: usize, path: Path, bounds: Bounds) {
        if let Some(kept) = self.kept.get_mut(k).and_then(Option::as_mut) {
            kept.path = path;
            kept.bounds = bounds;
        }
    }

    /// Forgets track `k` (its intent changed).
    fn forget(&mut self, k: usize) {
        if let Some(x) = self.kept.get_mut(k) {
            *x = None;
        }
    }
}

/// [`PathMemory::fly`] on one slot of the memory: the path, its boxes, and whether it was
/// resumed.
fn fly_slot(
    slot: &mut Option<Kept>,
    flight: &Flight,
    t: Real,
    params: &Params,
    steps: usize,
) -> (Path, Bounds, bool) {
    if flight.mode == Mode::Arrived {
        *slot = None;
        let path = vec![flight.pos];
        let bounds = Bounds::of(&path);
        return (path, bounds, false);
    }
    let bits = flight_bits(flight);
    if let Some(kept) = slot.as_mut().filter(|x| !x.path.is_empty()) {
        if flight_bits(&kept.at) == bits {
            return (
                std::mem::take(&mut kept.path),
                std::mem::take(&mut kept.bounds),
                false,
            );
        }
        let m = ((t - kept.t) / params.step_s).round();
        if m >= 1.0 && m < kept.path.len() as Real {
            let m = m as usize;
            let mut f = kept.at;
            let reached = (0..m).all(|_| matches!(step_ahead(&mut f, params), Ahead::Moved(_)));
            if reached && flight_bits(&f) == bits {
                kept.path.drain(..m);
                if !kept.ended {
                    kept.ended = fly_on(&mut kept.end, &mut kept.path, m, params);
                }
                kept.at = *flight;
                kept.t = t;
                kept.bounds.refill(&kept.path);
                return (
                    std::mem::take(&mut kept.path),
                    std::mem::take(&mut kept.bounds),
                    true,
                );
            }
        }
    }
    let mut f = *flight;
    let mut path = Vec::with_capacity(steps + 1);
    path.push(f.pos);
    let ended = fly_on(&mut f, &mut path, steps, params);
    // The boxes' list of the path this one replaces, if it was given back.
    let mut bounds = slot.take().map(|k| k.bounds).unwrap_or_default();
    bounds.refill(&path);
    *slot = Some(Kept {
        at: *flight,
        t,
        end: f,
        ended,
        path: Vec::new(),
        bounds: Bounds::default(),
    });
    (path, bounds, false)
}

/// A track known only by its position and velocity (non-cooperative traffic: no intent to
/// fly), predicted straight ahead.
pub fn straight_ahead(pos: Vec3, vel: Vec3, params: &Params, steps: usize) -> Path {
    (0..=steps)
        .map(|i| pos + vel * (i as Real * params.step_s))
        .collect()
}

/// The smallest distance (m) between two paths over the steps both exist, exactly between the
/// samples (each step's segments are straight: the closest approach of their relative motion).
/// Infinite when the two share fewer than one sample.
///
/// # Complexity
/// O(min(|a|, |b|)).
pub fn min_distance(a: &[Vec3], b: &[Vec3]) -> Real {
    let n = a.len().min(b.len());
    if n == 0 {
        return Real::INFINITY;
    }
    let mut best = (b[0] - a[0]).length_squared();
    for i in 1..n {
        let r0 = b[i - 1] - a[i - 1];
        let r1 = b[i] - a[i];
        let dr = r1 - r0;
        let dd = dr.length_squared();
        let d2 = if dd > 0.0 {
            let s = (-r0.dot(dr) / dd).clamp(0.0, 1.0);
            (r0 + dr * s).length_squared()
        } else {
            r0.length_squared()
        };
        best = best.min(d2).min(r1.length_squared());
    }
    best.sqrt()
}

/// [`min_distance`] in the metric of the protected volume ([`Params::protected_volume`]). For
/// the sphere of S this is the 3-D distance. For the cylinder of horizontal radius
/// R = `z_scale`·S and half-height S, as TCAS, DO-365's well clear and BlueSky's protected zone
/// define theirs, the distance is max(h, `z_scale`·|Δz|): a pair inside the cylinder scaled by
/// m is closer than m·R. The cylinder with R = S is not the sphere: a pair 30 m apart
/// horizontally and vertically is 42 m from the sphere's centre but inside the cylinder of
/// 35 m by 35 m. Between samples the motion is linear, so h and |Δz| are convex in time and so
/// is their maximum: its least value per segment is found by golden-section search.
///
/// # Complexity
/// O(min(|a|, |b|)) (40 evaluations per segment for the cylinder).
pub fn protected_distance(a: &[Vec3], b: &[Vec3], volume: ProtectedVolume) -> Real {
    let z_scale = match volume {
        ProtectedVolume::Sphere => return min_distance(a, b),
        ProtectedVolume::Cylinder { z_scale } => z_scale,
    };
    let n = a.len().min(b.len());
    if n == 0 {
        return Real::INFINITY;
    }
    let metric = |r: Vec3| horizontal(r).length().max(z_scale * r.z.abs());
    let mut best = metric(b[0] - a[0]);
    for i in 1..n {
        let r0 = b[i - 1] - a[i - 1];
        let dr = (b[i] - a[i]) - r0;
        let at = |s: Real| metric(r0 + dr * s);
        best = best.min(at(1.0));
        // Golden-section search of the convex max(h, z_scale·|Δz|) over [0, 1].
        const INV_PHI: Real = 0.618_033_988_749_894_9;
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut x1 = hi - INV_PHI * (hi - lo);
        let mut x2 = lo + INV_PHI * (hi - lo);
        let (mut f1, mut f2) = (at(x1), at(x2));
        for _ in 0..38 {
            if f1 <= f2 {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - INV_PHI * (hi - lo);
                f1 = at(x1);
            } else {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + INV_PHI * (hi - lo);
                f2 = at(x2);
            }
        }
        best = best.min(f1).min(f2);
    }
    best
}

/// Segments per box of [`Bounds`]: 8 steps of 1 s are 120 m of travel at 15 m/s, so a
/// neighbour that passes a few hundred metres away is ruled out by six or seven box tests
/// instead of fifty segment approaches.
const CHUNK: usize = 8;

/// Time-aligned bounds of a path: for each run of 8 segments, the box of its samples.
/// Between samples the motion is straight, so the box holds the path over that time; two
/// paths whose boxes of the same time are apart cannot come closer than the boxes' gap then.
/// The box of the whole path first: most tracks within reach of a manoeuvre never come near
/// it, and one test rules each of those out. Stored as one list, the whole path's box before
/// the runs' (a track's bounds are one pointer and two lengths: a million tracks' empty bounds
/// are 24 MB, allocated at every decision).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Bounds(Vec<(Vec3, Vec3)>);

impl Bounds {
    /// The boxes of `path`: box c holds samples c·CHUNK ..= (c+1)·CHUNK.
    ///
    /// # Complexity
    /// O(|path|).
    pub fn of(path: &[Vec3]) -> Self {
        let mut bounds = Self::default();
        bounds.refill(path);
        bounds
    }

    /// [`Bounds::of`] `path`, in this list's place.
    pub fn refill(&mut self, path: &[Vec3]) {
        let boxes = &mut self.0;
        boxes.clear();
        if path.is_empty() {
            return;
        }
        let chunks = (path.len() - 1).div_ceil(CHUNK).max(1);
        boxes.reserve(chunks + 1);
        boxes.push((path[0], path[0]));
        for c in 0..chunks {
            let end = ((c + 1) * CHUNK).min(path.len() - 1);
            let run = path[c * CHUNK..=end]
                .iter()
                .fold((path[c * CHUNK], path[c * CHUNK]), |(lo, hi), &x| {
                    (lo.min(x), hi.max(x))
                });
            boxes[0] = (boxes[0].0.min(run.0), boxes[0].1.max(run.1));
            boxes.push(run);
        }
    }

    /// The box of the whole path, if it has a sample.
    fn whole(&self) -> Option<(Vec3, Vec3)> {
        self.0.first().copied()
    }

    /// The boxes of its runs of segments, in time order.
    fn runs(&self) -> &[(Vec3, Vec3)] {
        self.0.get(1..).unwrap_or(&[])
    }
}

/// Rounding slack (m) of the box test: a box gap is a lower bound of the sampled distances
/// exactly (float subtraction is monotone), and of the points between samples within rounding
/// of coordinates of at most some 10⁶ m; a millimetre is far beyond both.
const BOUND_SLACK_M: Real = 1e-3;

/// [`protected_distance`] where it is below `cap`, bit for bit; otherwise some value at least
/// `cap` (infinite when no part of the two paths comes near). Runs of segments whose boxes
/// ([`Bounds`], of the same paths) are farther apart than `cap` are skipped: the covering loop
/// asks only whether a command keeps m·S and, when it does not, how close it passes, so the
/// distance of a pair that never comes near is not needed, and it is most of the pairs.
///
/// # Complexity
/// O(min(|a|, |b|) / CHUNK) box tests, plus O(CHUNK) per run of segments within `cap`.
pub fn protected_distance_below(
    a: &[Vec3],
    ba: &Bounds,
    b: &[Vec3],
    bb: &Bounds,
    volume: ProtectedVolume,
    cap: Real,
) -> Real {
    let n = a.len().min(b.len());
    if n == 0 {
        return Real::INFINITY;
    }
    let reach = cap + BOUND_SLACK_M;
    let near = |(alo, ahi): (Vec3, Vec3), (blo, bhi): (Vec3, Vec3)| {
        let gap = (alo - bhi).max(blo - ahi).max(Vec3::ZERO);
        match volume {
            ProtectedVolume::Sphere => gap.length_squared() <= reach * reach,
            ProtectedVolume::Cylinder { z_scale } => {
                gap.x * gap.x + gap.y * gap.y <= reach * reach && z_scale * gap.z <= reach
            }
        }
    };
    // The whole paths' boxes hold every run's, so apart they rule out every run.
    if let (Some(wa), Some(wb)) = (ba.whole(), bb.whole())
        && !near(wa, wb)
    {
        return Real::INFINITY;
    }
    let mut best = Real::INFINITY;
    for (c, (&ra, &rb)) in ba.runs().iter().zip(bb.runs()).enumerate() {
        let start = c * CHUNK;
        if start >= n {
            break;
        }
        if !near(ra, rb) {
            continue;
        }
        let end = ((c + 1) * CHUNK).min(n - 1);
        best = best.min(protected_distance(&a[start..=end], &b[start..=end], volume));
    }
    best
}

/// The sample (index into both paths) nearest to the closest approach of two paths; `None`
/// when they share no sample. Tells on which side of a path another passes, e.g. which sense
/// moves a partner away from a key node (TCAS's complementary senses, by geometry).
pub fn closest_sample(a: &[Vec3], b: &[Vec3]) -> Option<usize> {
    (0..a.len().min(b.len())).min_by(|&i, &j| {
        (b[i] - a[i])
            .length_squared()
            .total_cmp(&(b[j] - a[j]).length_squared())
    })
}

/// A candidate command of a track as a key: the sense, target, rate, intruder and time of its
/// level change and the track flown beside it, bit for bit. With the track's state, it decides
/// the path the track would fly ([`fly_command`]).
pub type CommandKey = [u64; 6];

/// The key of the commands `commands` (a level change, and a track before it for `3d`).
pub fn command_key(commands: &[Command]) -> CommandKey {
    let mut key = [u64::MAX; 6];
    for c in commands {
        match c {
            Command::Vertical(v) => {
                key[0] = u64::from(v.sense == crate::picture::Sense::Climb);
                key[1] = v.target_z.to_bits();
                key[2] = v.rate_mps.to_bits();
                key[3] = v.intruder.map_or(u64::MAX, |j| j as u64);
                key[4] = v.issued_at.to_bits();
            }
            Command::Track { track_rad } => key[5] = track_rad.to_bits(),
            _ => {}
        }
    }
    key
}

/// A resolver's [`PathMemory`] lent to the rest of its step: the covering loop hands it to
/// [`crate::step::returns`] through the decision, whose return tests fly the same neighbours
/// (their paths of this step already kept) and keep the returned tracks' paths for the next.
/// A clone is a copy of the memory, not a second handle on it, so two resolvers never share
/// one; two decisions compare equal whatever their handles hold (it changes none of them).
#[derive(Default)]
pub struct SharedPaths(Option<std::sync::Arc<std::sync::Mutex<PathMemory>>>);

impl SharedPaths {
    /// A memory of its own, empty.
    pub fn new() -> Self {
        Self(Some(std::sync::Arc::default()))
    }

    /// A second handle on the same memory, for the decision of this step.
    pub fn lend(&self) -> Self {
        Self(self.0.clone())
    }

    /// The memory, taken out (empty if none or if another holder took it).
    pub fn take(&self) -> Option<PathMemory> {
        let m = self.0.as_ref()?;
        Some(std::mem::take(
            &mut *m.lock().unwrap_or_else(std::sync::PoisonError::into_inner),
        ))
    }

    /// Puts `memory` back.
    pub fn put(&self, memory: PathMemory) {
        if let Some(m) = &self.0 {
            *m.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = memory;
        }
    }
}

impl Clone for SharedPaths {
    fn clone(&self) -> Self {
        match &self.0 {
            None => Self(None),
            Some(m) => {
                let copy = m
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner)
                    .clone();
                Self(Some(std::sync::Arc::new(std::sync::Mutex::new(copy))))
            }
        }
    }
}

impl PartialEq for SharedPaths {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for SharedPaths {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.0.is_some() {
            "SharedPaths(lent)"
        } else {
            "SharedPaths(none)"
        })
    }
}

/// The distances of one track's candidate commands: per command, (track, its generation, the
/// distance to its path) in ascending track order.
type Misses = rustc_hash::FxHashMap<CommandKey, KeptMiss>;

/// The distances of one command of one track to its neighbours: (neighbour, the generation of
/// its path, the distance), in neighbour order ([`Rollouts::miss_kept`]).
pub type KeptMiss = Vec<(u32, u32, Real)>;

/// The miss of a command and the track at it, or a track found closer than the cap
/// ([`Rollouts::miss_kept`]).
pub type MissOrCloser = Result<(Real, Option<usize>), usize>;

/// The most distances [`Rollouts`] keeps (16 bytes each: 64 MiB); past it the kept ones are
/// dropped and flown again when asked. A percolated layer of 10,000 UAVs asks for about 60
/// million in its first decision: kept whole, they took a gigabyte.
const MAX_KEPT_MISSES: usize = 1 << 22;

/// The paths of a picture's tracks over one decision, flown on demand and kept until the track
/// is commanded again, and the distances of candidate commands to them. A pass of the covering
/// loop commands one or two tracks, and the next verifies nearly the same candidates against
/// nearly the same neighbours: a distance is flown again only when one of its two paths has
/// changed (the track's generation, [`Rollouts::generation`]), which leaves every decision as
/// it was and removes the repetition that was nearly all of a dense step.
#[derive(Debug, Clone, Default)]
pub struct Rollouts {
    steps: usize,
    paths: Vec<Option<Path>>,
    /// The boxes of each flown path ([`Bounds`]).
    bounds: Vec<Bounds>,
    generations: Vec<u32>,
    misses: rustc_hash::FxHashMap<usize, Misses>,
    /// How many distances `misses` holds (at most about [`MAX_KEPT_MISSES`]).
    kept: usize,
    /// The paths of the last decision ([`PathMemory`]).
    memory: PathMemory,
    /// The time of the decision (s).
    t: Real,
}

impl Rollouts {
    /// An empty cache for `n` tracks and a horizon of `steps` steps.
    pub fn new(n: usize, steps: usize) -> Self {
        Self {
            steps,
            paths: vec![None; n],
            bounds: vec![Bounds::default(); n],
            generations: vec![0; n],
            misses: rustc_hash::FxHashMap::default(),
            kept: 0,
            memory: PathMemory::default(),
            t: 0.0,
        }
    }

    /// [`Rollouts::new`] for a decision at time `t` (s) with `params`, resuming the paths of
    /// the last decision kept in `memory` (handed back by [`Rollouts::into_memory`]).
    pub fn with_memory(
        n: usize,
        steps: usize,
        t: Real,
        params: &Params,
        mut memory: PathMemory,
    ) -> Self {
        memory.prepare(n, params, steps);
        Self {
            memory,
            t,
            ..Self::new(n, steps)
        }
    }

    /// The paths of this decision, for the next.
    pub fn into_memory(mut self) -> PathMemory {
        for (k, p) in self.paths.iter_mut().enumerate() {
            if let Some(p) = p.take() {
                self.memory
                    .restore(k, p, std::mem::take(&mut self.bounds[k]));
            }
        }
        self.memory
    }

    /// How many times track `k`'s path has been forgotten ([`Rollouts::invalidate`]).
    pub fn generation(&self, k: usize) -> u32 {
        self.generations.get(k).copied().unwrap_or(0)
    }

    /// The least distance, in the metric of `volume`, from `path` (track `k` flying the
    /// commands of `key`) to the paths of `near` (ascending, each already flown by
    /// [`Rollouts::path`]; one not flown is skipped), and the track at it (the first of equals).
    /// The same as the fold of [`protected_distance`] over them where it is below `cap`
    /// ([`protected_distance_below`]: beyond it, some value at least `cap` and a track at it),
    /// distances of unchanged pairs taken from the last call with the same `cap`.
    pub fn miss(
        &mut self,
        k: usize,
        key: CommandKey,
        path: &Path,
        near: &[usize],
        volume: ProtectedVolume,
        cap: Real,
    ) -> (Real, Option<usize>) {
        let (miss, fresh) = self.miss_kept(k, key, path, near, volume, cap, None);
        if let Some(fresh) = fresh {
            self.keep_miss(k, key, fresh);
        }
        miss.expect("without a hint every distance is taken")
    }

    /// [`Rollouts::miss`] when `path` keeps `cap` from all of `near`; otherwise `Err` with the
    /// first track found closer, `hint` looked at first (the track that bound the last command
    /// tried is the likeliest to bind this one): a command that does not keep the separation is
    /// needed whole only when no command does, so most of the distances of the commands tried
    /// are not taken. With `hint` `None`, every distance is taken. Nothing is kept: the
    /// distances taken whole are handed back, for [`Rollouts::keep_miss`]; it only reads, so
    /// the candidates of a pass can be weighed side by side.
    #[allow(clippy::too_many_arguments)]
    pub fn miss_kept(
        &self,
        k: usize,
        key: CommandKey,
        path: &Path,
        near: &[usize],
        volume: ProtectedVolume,
        cap: Real,
        hint: Option<usize>,
    ) -> (MissOrCloser, Option<KeptMiss>) {
        let bounds = Bounds::of(path);
        let old: &[(u32, u32, Real)] = self
            .misses
            .get(&k)
            .and_then(|m| m.get(&key))
            .map_or(&[], Vec::as_slice);
        let kept_distance = |j: usize, gj: u32| {
            old.binary_search_by_key(&(j as u32), |x| x.0)
                .ok()
                .map(|at| old[at])
                .filter(|x| x.1 == gj)
                .map(|x| x.2)
        };
        let distance = |j: usize| {
            let pj = self.paths.get(j).and_then(Option::as_ref)?;
            let gj = self.generations[j];
            Some(kept_distance(j, gj).unwrap_or_else(|| {
                protected_distance_below(path, &bounds, pj, &self.bounds[j], volume, cap)
            }))
        };
        let early = hint.filter(|h| near.binary_search(h).is_ok());
        let first = early.and_then(|h| distance(h).map(|d| (h, d)));
        if let Some((h, d)) = first
            && d < cap
        {
            return (Err(h), None);
        }
        let mut fresh = Vec::with_capacity(near.len());
        let mut best = (Real::INFINITY, None);
        for &j in near {
            let d = match first {
                Some((h, d)) if h == j => Some(d),
                _ => distance(j),
            };
            let Some(d) = d else {
                continue;
            };
            if hint.is_some() && d < cap {
                return (Err(j), None);
            }
            // Track indices of a picture fit in u32 (its arrays are indexed by them).
            fresh.push((j as u32, self.generations[j], d));
            if d < best.0 {
                best = (d, Some(j));
            }
        }
        (Ok(best), Some(fresh))
    }

    /// Keeps the distances of track `k` flying the commands of `key` taken by
    /// [`Rollouts::miss_kept`], for the next time they are asked for.
    pub fn keep_miss(&mut self, k: usize, key: CommandKey, fresh: KeptMiss) {
        if self.kept + fresh.len() > MAX_KEPT_MISSES {
            self.misses.clear();
            self.kept = 0;
        }
        let slot = self.misses.entry(k).or_default().entry(key).or_default();
        self.kept = self.kept + fresh.len() - slot.len();
        *slot = fresh;
    }

    /// The horizon (steps).
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The path of track `k` flying its intent (straight ahead when it is not cooperative).
    pub fn path(
        &mut self,
        k: usize,
        flights: &[Flight],
        traffic: &Traffic,
        cooperative: bool,
        params: &Params,
    ) -> &Path {
        let steps = self.steps;
        if self.paths[k].is_none() {
            let (p, b) = if self.remembered(k, traffic, cooperative) {
                self.memory.fly(k, &flights[k], self.t, params)
            } else {
                let p = path_of(k, flights, traffic, cooperative, params, steps);
                let b = Bounds::of(&p);
                (p, b)
            };
            self.bounds[k] = b;
            self.paths[k] = Some(p);
        }
        self.paths[k].as_ref().expect("flown above")
    }

    /// Whether track `k`'s path comes from the memory ([`PathMemory`]): a cooperative track
    /// in the airspace, with a memory prepared for this horizon.
    fn remembered(&self, k: usize, traffic: &Traffic, cooperative: bool) -> bool {
        cooperative && traffic.active[k] && self.memory.steps == self.steps
    }

    /// [`Rollouts::path`] of each track of `ks` (ascending, no repeats), the cooperative ones
    /// the memory keeps flown on the pool where there is one: each path is its own track's
    /// work, so the paths are the ones flown one by one.
    pub fn prefetch(
        &mut self,
        ks: &[usize],
        flights: &[Flight],
        traffic: &Traffic,
        cooperative: impl Fn(usize) -> bool + Sync,
        params: &Params,
    ) {
        self.prefetch_from(ks, flights, traffic, cooperative, params, 2048);
    }

    /// [`Rollouts::prefetch`], on the pool from `min` paths to fly (a pass's neighbourhood is
    /// a few dozen; the first look at a step's alerts, thousands).
    pub fn prefetch_from(
        &mut self,
        ks: &[usize],
        flights: &[Flight],
        traffic: &Traffic,
        cooperative: impl Fn(usize) -> bool + Sync,
        params: &Params,
        min: usize,
    ) {
        let steps = self.steps;
        let pooled: Vec<usize> = ks
            .iter()
            .copied()
            .filter(|&k| self.paths[k].is_none() && self.remembered(k, traffic, cooperative(k)))
            .collect();
        if crate::par::on_pool(pooled.len(), min) {
            let slots: Vec<std::sync::Mutex<Option<Kept>>> = pooled
                .iter()
                .map(|&k| std::sync::Mutex::new(self.memory.kept[k].take()))
                .collect();
            let t = self.t;
            let flown = crate::par::map(pooled.len(), |i| {
                let mut slot = slots[i]
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner);
                fly_slot(&mut slot, &flights[pooled[i]], t, params, steps)
            });
            for ((&k, slot), (path, bounds, resumed)) in pooled.iter().zip(slots).zip(flown) {
                self.memory.kept[k] = slot
                    .into_inner()
                    .unwrap_or_else(std::sync::PoisonError::into_inner);
                self.memory.resumed += usize::from(resumed);
                self.bounds[k] = bounds;
                self.paths[k] = Some(path);
            }
        }
        for &k in ks {
            self.path(k, flights, traffic, cooperative(k), params);
        }
    }

    /// The boxes of track `k`'s path ([`Bounds`]; empty if it has not been flown).
    pub fn bounds(&self, k: usize) -> &Bounds {
        &self.bounds[k]
    }

    /// Whether the paths of tracks `a` and `b`, both flown, pass closer than `cap` in the
    /// metric of `volume` ([`protected_distance_below`]); `None` when one is not flown.
    pub fn closer_than(
        &self,
        a: usize,
        b: usize,
        volume: ProtectedVolume,
        cap: Real,
    ) -> Option<bool> {
        let (pa, pb) = (self.get(a)?, self.get(b)?);
        Some(protected_distance_below(pa, &self.bounds[a], pb, &self.bounds[b], volume, cap) < cap)
    }

    /// The path of track `k` if it has been flown ([`Rollouts::path`]).
    pub fn get(&self, k: usize) -> Option<&Path> {
        self.paths.get(k).and_then(Option::as_ref)
    }

    /// Forgets track `k`'s path (its intent changed).
    pub fn invalidate(&mut self, k: usize) {
        if let Some(p) = self.paths.get_mut(k) {
            *p = None;
        }
        if let Some(g) = self.generations.get_mut(k) {
            *g = g.wrapping_add(1);
        }
        self.memory.forget(k);
        if let Some(m) = self.misses.remove(&k) {
            self.kept -= m.values().map(Vec::len).sum::<usize>();
        }
    }
}

/// The path of track `k` flying its intent for `steps` steps: its flight model when it is
/// cooperative, straight ahead when it is not, its position alone once it has arrived.
pub fn path_of(
    k: usize,
    flights: &[Flight],
    traffic: &Traffic,
    cooperative: bool,
    params: &Params,
    steps: usize,
) -> Path {
    if !traffic.active[k] {
        vec![traffic.pos[k]]
    } else if cooperative {
        fly_ahead(&flights[k], params, steps)
    } else {
        straight_ahead(traffic.pos[k], traffic.vel[k], params, steps)
    }
}

/// The path of `flight` after `cmd` is applied to a copy of it.
pub fn fly_command(flight: &Flight, cmds: &[Command], params: &Params, steps: usize) -> Path {
    let mut f = *flight;
    for c in cmds {
        f.apply(c, params);
    }
    fly_ahead(&f, params, steps)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::picture::{Sense, VerticalCommand};

    /// A straight path of 11 samples from `a` at velocity `v` (m/s, 1 s apart).
    fn line(a: Vec3, v: Vec3) -> Path {
        (0..11).map(|i| a + v * i as Real).collect()
    }

    /// Track `j`'s path is `p`, as [`Rollouts::path`] keeps it.
    fn set(r: &mut Rollouts, j: usize, p: Path) {
        r.bounds[j] = Bounds::of(&p);
        r.paths[j] = Some(p);
    }

    /// The fold `Rollouts::miss` stands for.
    fn fold(
        r: &Rollouts,
        path: &Path,
        near: &[usize],
        volume: ProtectedVolume,
    ) -> (Real, Option<usize>) {
        near.iter()
            .filter_map(|&j| {
                r.get(j)
                    .map(|p| (protected_distance(path, p, volume), Some(j)))
            })
            .fold((Real::INFINITY, None), |a, b| if b.0 < a.0 { b } else { a })
    }

    #[test]
    fn kept_misses_are_the_fold_of_the_distances_after_tracks_change() {
        let mut r = Rollouts::new(6, 10);
        for j in 1..6 {
            let y = 40.0 * j as Real;
            set(
                &mut r,
                j,
                line(Vec3::new(200.0, y, 100.0), Vec3::new(-10.0, -2.0, 0.0)),
            );
        }
        let near = [1, 2, 3, 4, 5];
        let key = [1, 2, 3, 4, 5, 6];
        let path = line(
            Vec3::ZERO + Vec3::new(0.0, 0.0, 100.0),
            Vec3::new(10.0, 0.0, 0.0),
        );
        for volume in [
            ProtectedVolume::Sphere,
            ProtectedVolume::Cylinder { z_scale: 1.0 },
        ] {
            assert_eq!(
                r.miss(0, key, &path, &near, volume, Real::INFINITY),
                fold(&r, &path, &near, volume)
            );
            // Track 3 is commanded: its path changes and its distance is flown again; the
            // others are taken from the last call.
            r.invalidate(3);
            set(
                &mut r,
                3,
                line(Vec3::new(150.0, 0.0, 100.0), Vec3::new(-10.0, 0.0, 0.0)),
            );
            let got = r.miss(0, key, &path, &near, volume, Real::INFINITY);
            assert_eq!(got, fold(&r, &path, &near, volume));
            assert_eq!(got.1, Some(3));
            // A track not flown is skipped, as by the fold.
            r.invalidate(4);
            assert_eq!(
                r.miss(0, key, &path, &near, volume, Real::INFINITY),
                fold(&r, &path, &near, volume)
            );
            set(
                &mut r,
                4,
                line(Vec3::new(200.0, 160.0, 100.0), Vec3::new(-10.0, -2.0, 0.0)),
            );
            // The candidate itself commanded: everything it kept is dropped.
            r.invalidate(0);
            assert!(!r.misses.contains_key(&0));
            r.misses.clear();
            r.kept = 0;
        }
    }

    /// A track flown step by step as the vehicles fly, its path asked at every step: the
    /// memory's resumed path is the path flown whole, bit for bit, through a climb command, its
    /// level-off and the arrival at the goal; a command between two steps is flown whole.
    #[test]
    fn a_resumed_path_is_the_path_flown_whole() {
        let p = Params {
            pitch_rate_max_rad_s: 0.1524,
            ..Params::default()
        };
        let steps = 50;
        let mut memory = PathMemory::default();
        memory.prepare(1, &p, steps);
        let mut f = Flight::new(
            Vec3::new(0.0, 0.0, 100.0),
            Vec3::new(700.0, 300.0, 100.0),
            10.0,
            &p,
        );
        let bits = |path: &Path| {
            path.iter()
                .map(|x| x.to_array().map(f64::to_bits))
                .collect::<Vec<_>>()
        };
        for t in 0..120 {
            if t == 10 {
                f.apply(
                    &Command::Vertical(VerticalCommand {
                        sense: Sense::Climb,
                        target_z: 160.0,
                        rate_mps: 3.0,
                        intruder: None,
                        issued_at: t as Real,
                    }),
                    &p,
                );
            }
            // Asked at every step, then every third step from 40 s on (a track that leaves
            // the decisions for a while and comes back).
            if t < 40 || t % 3 == 0 {
                let whole = fly_ahead(&f, &p, steps);
                let (kept, boxes) = memory.fly(0, &f, t as Real, &p);
                assert_eq!(bits(&kept), bits(&whole), "step {t}");
                // The boxes lent with it are the resumed path's, refilled in place.
                assert_eq!(boxes, Bounds::of(&whole), "step {t}");
                // Asked twice in one decision: the same path and boxes.
                memory.restore(0, kept, boxes);
                let (again, boxes) = memory.fly(0, &f, t as Real, &p);
                assert_eq!(bits(&again), bits(&whole), "step {t}");
                assert_eq!(boxes, Bounds::of(&whole), "step {t}");
                memory.restore(0, again, boxes);
            }
            if f.mode == Mode::Arrived {
                break;
            }
            if let Ahead::Arrived(goal) = step_ahead(&mut f, &p) {
                f.pos = goal;
                f.mode = Mode::Arrived;
            }
        }
        // Every decision but the first, the one after the command and the arrival resumed.
        assert!(memory.resumed > 45, "{}", memory.resumed);
    }

    fn east(z: Real) -> Flight {
        Flight::new(
            Vec3::new(0.0, 0.0, z),
            Vec3::new(3000.0, 0.0, z),
            10.0,
            &Params::default(),
        )
    }

    /// A level UAV flies its route: 10 m per step, straight.
    #[test]
    fn a_level_flight_flies_its_route() {
        let p = Params::default();
        let path = fly_ahead(&east(100.0), &p, 5);
        assert_eq!(path.len(), 6);
        for (i, x) in path.iter().enumerate() {
            assert!(
                (x.x - 10.0 * i as Real).abs() < 1e-9 && x.z == 100.0,
                "{x:?}"
            );
        }
    }

    /// Flown ahead, a climb command respects the pitch-rate limit of eq. 19: the vertical
    /// speed grows by at most v·Δφ_max·Δt per step, and the UAV levels off at the target.
    #[test]
    fn a_climb_flown_ahead_honours_the_pitch_rate_and_levels_off() {
        let p = Params {
            pitch_max_rad: std::f64::consts::FRAC_PI_6,
            pitch_rate_max_rad_s: 0.1524,
            ..Params::default()
        };
        let cmd = VerticalCommand {
            sense: Sense::Climb,
            target_z: 150.0,
            rate_mps: 5.0,
            intruder: None,
            issued_at: 0.0,
        };
        let path = fly_command(&east(100.0), &[Command::Vertical(cmd)], &p, 60);
        let vz: Vec<Real> = path.windows(2).map(|w| w[1].z - w[0].z).collect();
        for w in vz.windows(2) {
            assert!((w[1] - w[0]).abs() <= 10.0 * 0.1524 + 1e-9, "{vz:?}");
        }
        assert!(vz[0] <= 10.0 * (0.1524f64).sin() + 1e-9, "{vz:?}");
        let end = path.last().unwrap().z;
        assert!((end - 150.0).abs() < 1e-6, "levels at the target: {end}");
        // The level-off bound is the continuous one (√(2·b·|err|)) and the pitch answers a step
        // late: it may pass the target by a few metres (at most the 8 m a 5 m/s climb needs to
        // stop at 1.5 m/s²) before settling.
        let top = path.iter().map(|x| x.z).fold(f64::MIN, f64::max);
        assert!(top <= 150.0 + 8.3, "overshoot to {top}");
    }

    /// The distance between two paths is taken between the samples: two UAVs crossing between
    /// steps are found at 0 m, not at the 5 m of the samples.
    /// The cylinder's distance max(h, (R/S)·|Δz|): a pair crossing at 0.85 R horizontally and
    /// 0.85 S vertically is inside the cylinder (0.85 R) though outside its inscribed ellipsoid
    /// (1.2 R); with z_scale 1 the metric is the 3-D distance.
    #[test]
    fn protected_distance_is_the_cylinder_of_the_thresholds() {
        let (r, h) = (9260.0, 304.8);
        let zs = r / h;
        // Head-on along x, offset 0.85 R in y and 0.85 H in z, 100 m/s each, 1 s samples.
        let a: Path = (0..=200)
            .map(|i| Vec3::new(-10_000.0 + 100.0 * i as Real, 0.0, 0.0))
            .collect();
        let b: Path = (0..=200)
            .map(|i| Vec3::new(10_000.0 - 100.0 * i as Real, 0.85 * r, 0.85 * h))
            .collect();
        let d = protected_distance(&a, &b, ProtectedVolume::Cylinder { z_scale: zs });
        assert!((d - 0.85 * r).abs() < 1e-3 * r, "{d}");
        assert!(d < 1.1 * r);
        assert_eq!(
            protected_distance(&a, &b, ProtectedVolume::Sphere),
            min_distance(&a, &b)
        );
        // Between samples: two tracks crossing at one point between samples meet at 0.
        let c: Path = vec![Vec3::new(0.0, -50.0, 0.0), Vec3::new(0.0, 50.0, 0.0)];
        let e: Path = vec![Vec3::new(-50.0, 0.0, 0.0), Vec3::new(50.0, 0.0, 0.0)];
        assert!(protected_distance(&c, &e, ProtectedVolume::Cylinder { z_scale: 10.0 }) < 1e-6);
    }

    /// The sphere and the cylinder of the same radius differ at the rim: a pair passing 30 m
    /// apart horizontally and 30 m vertically (42 m in 3-D) is clear of the sphere of 35 m
    /// (the defaults) but a loss in the cylinder of 35 m by 35 m, which an explicit
    /// `separation_horizontal_m` of 35 m protects (BlueSky's UAV zone).
    #[test]
    fn an_explicit_radius_equal_to_s_protects_the_cylinder_not_the_sphere() {
        let sphere = Params::default();
        let cylinder = Params {
            separation_horizontal_m: Some(35.0),
            ..Params::default()
        };
        assert_eq!(sphere.separation_m, 35.0);
        assert_eq!(sphere.protected_volume(), ProtectedVolume::Sphere);
        assert_eq!(sphere.protected_radius_m(), 35.0);
        assert_eq!(
            cylinder.protected_volume(),
            ProtectedVolume::Cylinder { z_scale: 1.0 }
        );
        assert_eq!(cylinder.protected_radius_m(), 35.0);
        // Head-on along x, offset 30 m in y and 30 m in z, 10 m/s each, 1 s samples.
        let a: Path = (0..=20)
            .map(|i| Vec3::new(-100.0 + 10.0 * i as Real, 0.0, 100.0))
            .collect();
        let b: Path = (0..=20)
            .map(|i| Vec3::new(100.0 - 10.0 * i as Real, 30.0, 130.0))
            .collect();
        let ds = protected_distance(&a, &b, sphere.protected_volume());
        let dc = protected_distance(&a, &b, cylinder.protected_volume());
        assert!((ds - Real::sqrt(1800.0)).abs() < 1e-6, "{ds}");
        assert!(ds >= sphere.protected_radius_m(), "{ds}");
        assert!((dc - 30.0).abs() < 1e-6, "{dc}");
        assert!(dc < cylinder.protected_radius_m(), "{dc}");
    }

    proptest::proptest! {
        /// The bounded distance is the distance bit for bit where it is below the cap, and at
        /// least the cap elsewhere, for both volumes and paths of unequal lengths.
        #[test]
        fn the_bounded_distance_is_exact_below_its_cap(
            a0 in proptest::array::uniform3(-300.0..300.0f64),
            b0 in proptest::array::uniform3(-300.0..300.0f64),
            va in proptest::array::uniform3(-15.0..15.0f64),
            vb in proptest::array::uniform3(-15.0..15.0f64),
            turn in -0.3..0.3f64,
            la in 1usize..60,
            lb in 1usize..60,
            cap in 1.0..200.0f64,
            cylinder in proptest::bool::ANY,
        ) {
            // Paths that bend (a turn rate and a climb that changes), not only straight lines.
            let bend = |p0: [f64; 3], v: [f64; 3], n: usize| -> Path {
                let mut x = Vec3::from_array(p0);
                let mut v = Vec3::from_array(v);
                (0..n).map(|_| {
                    let here = x;
                    x += v;
                    let (s, c) = turn.sin_cos();
                    v = Vec3::new(v.x * c - v.y * s, v.x * s + v.y * c, v.z * 0.9);
                    here
                }).collect()
            };
            let (a, b) = (bend(a0, va, la), bend(b0, vb, lb));
            let volume = if cylinder {
                ProtectedVolume::Cylinder { z_scale: 2.5 }
            } else {
                ProtectedVolume::Sphere
            };
            let exact = protected_distance(&a, &b, volume);
            let bounded = protected_distance_below(&a, &Bounds::of(&a), &b, &Bounds::of(&b), volume, cap);
            if exact < cap {
                proptest::prop_assert_eq!(bounded.to_bits(), exact.to_bits());
            } else {
                proptest::prop_assert!(bounded >= cap, "{} {}", bounded, exact);
            }
        }
    }

    proptest::proptest! {
        /// With a hint, the miss stops at a track found closer than the cap, and only then:
        /// that track's distance is below the cap (so the whole miss is), and a miss taken
        /// whole is the one taken without a hint, bit for bit, both before and after a stop
        /// (a stop keeps nothing it did not measure whole).
        #[test]
        fn a_miss_stops_only_at_a_track_closer_than_the_cap(
            starts in proptest::collection::vec(proptest::array::uniform3(-400.0..400.0f64), 1..8),
            vels in proptest::collection::vec(proptest::array::uniform3(-15.0..15.0f64), 8),
            lens in proptest::collection::vec(2usize..40, 8),
            hint in 0usize..10,
            cap in 5.0..150.0f64,
            cylinder in proptest::bool::ANY,
        ) {
            let n = starts.len() + 1;
            let mut r = Rollouts::new(n + 2, 40);
            let near: Vec<usize> = (1..n).collect();
            for (i, p0) in starts.iter().enumerate() {
                let p = line(Vec3::from_array(*p0), Vec3::from_array(vels[i]));
                set(&mut r, i + 1, p[..lens[i].min(p.len())].to_vec());
            }
            let volume = if cylinder {
                ProtectedVolume::Cylinder { z_scale: 2.5 }
            } else {
                ProtectedVolume::Sphere
            };
            let path = line(Vec3::new(0.0, 0.0, 0.0), Vec3::new(12.0, 3.0, 1.0));
            let key = [7; 6];
            let mut fresh = Rollouts::new(n + 2, 40);
            for &j in &near {
                set(&mut fresh, j, r.get(j).expect("set").clone());
            }
            let whole = fresh.miss(0, key, &path, &near, volume, cap);
            for _ in 0..2 {
                let (miss, fresh) = r.miss_kept(0, key, &path, &near, volume, cap, Some(hint));
                if let Some(fresh) = fresh {
                    r.keep_miss(0, key, fresh);
                }
                match miss {
                    Err(j) => {
                        proptest::prop_assert!(near.contains(&j));
                        let d = protected_distance(&path, r.get(j).expect("flown"), volume);
                        proptest::prop_assert!(d < cap, "{} {}", d, cap);
                        proptest::prop_assert!(whole.0 < cap);
                    }
                    Ok(miss) => {
                        proptest::prop_assert_eq!(miss.0.to_bits(), whole.0.to_bits());
                        proptest::prop_assert_eq!(miss.1, whole.1);
                        proptest::prop_assert!(miss.0 >= cap);
                    }
                }
                let again = r.miss(0, key, &path, &near, volume, cap);
                proptest::prop_assert_eq!(again.0.to_bits(), whole.0.to_bits());
                proptest::prop_assert_eq!(again.1, whole.1);
            }
        }
    }

    #[test]
    fn min_distance_is_exact_between_samples() {
        let a = vec![Vec3::new(0.0, 0.0, 0.0), Vec3::new(10.0, 0.0, 0.0)];
        let b = vec![Vec3::new(10.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 0.0)];
        assert!(min_distance(&a, &b) < 1e-9);
        let c = vec![Vec3::new(0.0, 5.0, 0.0), Vec3::new(10.0, 5.0, 0.0)];
        assert!((min_distance(&a, &c) - 5.0).abs() < 1e-12);
        assert_eq!(min_distance(&a, &[]), Real::INFINITY);
        // Symmetric.
        assert_eq!(min_distance(&a, &b), min_distance(&b, &a));
    }
}
