//! The trajectory rows of a run rearranged for drawing: per step, per UAV; and pair distances
//! that include the closest approach between samples.

use crate::detect::closest_approach_within;
use crate::math::{Real, Vec3};
use crate::picture::Mode;
use crate::sim::{RunResult, TrajectoryRow};

/// The rows of a run as frames: `frames[k][i]` is UAV `i`'s row at `times[k]`, if any.
///
/// Built from the rows in any order (they are sorted by time, then UAV), ignoring rows with a
/// non-finite time or position, so that odd input draws what it can instead of panicking.
pub(crate) struct Timeline<'r> {
    /// The sample times, ascending and distinct.
    pub times: Vec<Real>,
    /// One entry per time, one slot per UAV.
    pub frames: Vec<Vec<Option<&'r TrajectoryRow>>>,
    /// Number of UAVs: the ids, or more if rows name higher indices.
    pub n: usize,
}

impl<'r> Timeline<'r> {
    /// The frames of `run`.
    pub fn new(run: &'r RunResult) -> Self {
        let mut rows: Vec<&TrajectoryRow> = run
            .rows
            .iter()
            .filter(|r| r.t.is_finite() && r.pos.is_finite())
            .collect();
        rows.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.uav.cmp(&b.uav)));
        let n = rows
            .iter()
            .map(|r| r.uav + 1)
            .max()
            .unwrap_or(0)
            .max(run.ids.len());
        let mut times = Vec::new();
        let mut frames: Vec<Vec<Option<&TrajectoryRow>>> = Vec::new();
        for row in rows {
            if times.last() != Some(&row.t) {
                times.push(row.t);
                frames.push(vec![None; n]);
            }
            if let Some(frame) = frames.last_mut() {
                frame[row.uav] = Some(row);
            }
        }
        Self { times, frames, n }
    }

    /// The rows of UAV `i` in time order.
    pub fn track(&self, i: usize) -> impl Iterator<Item = &'r TrajectoryRow> + '_ {
        self.frames
            .iter()
            .filter_map(move |f| f.get(i).copied().flatten())
    }

    /// The position of UAV `i` at frame `k` while it is in the airspace (not yet arrived).
    pub fn airborne(&self, k: usize, i: usize) -> Option<Vec3> {
        let row = self.frames.get(k)?.get(i).copied().flatten()?;
        (row.mode != Mode::Arrived).then_some(row.pos)
    }

    /// The distance of pair (i, j) over time: at every sample both are airborne, plus the
    /// closest approach inside each step when it falls between samples, so that the curve
    /// reaches the true minimum (positions move linearly between samples).
    pub fn pair_distance(&self, i: usize, j: usize) -> Vec<(Real, Real)> {
        let mut out = Vec::new();
        for k in 0..self.frames.len() {
            let (Some(pi), Some(pj)) = (self.airborne(k, i), self.airborne(k, j)) else {
                continue;
            };
            out.push((self.times[k], (pj - pi).length()));
            if let Some((t, d, _)) = self.closest_in_step(k, i, j) {
                out.push((t, d));
            }
        }
        out
    }

    /// The smallest distance of every pair over the run, samples and between them, as a flat
    /// `n × n` matrix (entry `i * n + j`, i < j; infinite where a pair is never both airborne).
    ///
    /// # Complexity
    /// O(steps · n²) time, O(n²) space: one pass over the frames, no allocation per pair.
    pub fn pair_minima(&self) -> Vec<Real> {
        let n = self.n;
        let mut min = vec![Real::INFINITY; n * n];
        let positions =
            |k: usize| -> Vec<Option<Vec3>> { (0..n).map(|i| self.airborne(k, i)).collect() };
        let mut now = if self.frames.is_empty() {
            Vec::new()
        } else {
            positions(0)
        };
        for k in 0..self.frames.len() {
            let next = if k + 1 < self.frames.len() {
                positions(k + 1)
            } else {
                vec![None; n]
            };
            let dt = self.times.get(k + 1).map_or(0.0, |t1| t1 - self.times[k]);
            for i in 0..n {
                let Some(pi) = now[i] else { continue };
                for j in i + 1..n {
                    let Some(pj) = now[j] else { continue };
                    let r = pj - pi;
                    let d = match (next[i], next[j]) {
                        (Some(qi), Some(qj)) if dt > 0.0 => {
                            closest_approach_within(r, ((qj - qi) - r) / dt, dt).0
                        }
                        _ => r.length(),
                    };
                    let slot = &mut min[i * n + j];
                    *slot = slot.min(d);
                }
            }
            now = next;
        }
        min
    }

    /// The closest approach of (i, j) strictly inside step k → k+1, as (time, distance,
    /// midpoint of the pair), if both are airborne at both ends and it is not at an end.
    fn closest_in_step(&self, k: usize, i: usize, j: usize) -> Option<(Real, Real, Vec3)> {
        let (pi, pj) = (self.airborne(k, i)?, self.airborne(k, j)?);
        let (qi, qj) = (self.airborne(k + 1, i)?, self.airborne(k + 1, j)?);
        let dt = self.times[k + 1] - self.times[k];
        if dt <= 0.0 {
            return None;
        }
        let (r, v) = (pj - pi, ((qj - qi) - (pj - pi)) / dt);
        let (d, tau) = closest_approach_within(r, v, dt);
        if tau <= 1e-9 || tau >= dt - 1e-9 {
            return None;
        }
        let s = tau / dt;
        let mid = 0.5 * (pi.lerp(qi, s) + pj.lerp(qj, s));
        Some((self.times[k] + tau, d, mid))
    }

    /// The closest approach of (i, j) over [t0, t1] (samples and between them), as (time,
    /// distance, midpoint of the pair); `None` if they are never both airborne then.
    pub fn pair_closest(
        &self,
        i: usize,
        j: usize,
        t0: Real,
        t1: Real,
    ) -> Option<(Real, Real, Vec3)> {
        let mut best: Option<(Real, Real, Vec3)> = None;
        let mut consider = |c: (Real, Real, Vec3)| {
            if best.is_none_or(|b| c.1 < b.1) {
                best = Some(c);
            }
        };
        for k in 0..self.frames.len() {
            let t = self.times[k];
            if t > t1 + 1e-9 {
                break;
            }
            let in_window = t >= t0 - 1e-9;
            if let (true, Some(pi), Some(pj)) =
                (in_window, self.airborne(k, i), self.airborne(k, j))
            {
                consider((t, (pj - pi).length(), 0.5 * (pi + pj)));
            }
            if let Some(c) = self
                .closest_in_step(k, i, j)
                .filter(|c| c.0 >= t0 && c.0 <= t1)
            {
                consider(c);
            }
        }
        best
    }

    /// The position of UAV `i` at time `t`, interpolated between its samples; `None` outside
    /// its track.
    pub fn position_at(&self, i: usize, t: Real) -> Option<Vec3> {
        let k = self
            .times
            .partition_point(|&s| s <= t + 1e-9)
            .checked_sub(1)?;
        let p = self.frames[k].get(i).copied().flatten()?.pos;
        let dt = t - self.times[k];
        if dt <= 1e-9 {
            return Some(p);
        }
        let q = self.frames.get(k + 1)?.get(i).copied().flatten()?.pos;
        Some(p + (q - p) * (dt / (self.times[k + 1] - self.times[k])))
    }
}

/// The id of UAV `i`, or `#i` when the run has fewer ids than rows name.
pub(crate) fn uav_name(run: &RunResult, i: usize) -> String {
    run.ids.get(i).cloned().unwrap_or_else(|| format!("#{i}"))
}
