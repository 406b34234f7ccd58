//! The Modified Voltage Potential (Eby 1994; Hoekstra, Ruigrok and van Gent 2002, as
//! implemented in BlueSky's `traffic/asas/mvp.py`) restricted to vertical speed: the baseline
//! `mvp`.
//!
//! MVP treats every conflict as a repulsive potential: it takes the relative position of the
//! intruder at the closest point of approach (CPA), finds the displacement that pushes that
//! point out of the protected zone, and turns it into a velocity change by dividing by the time
//! to CPA. Cooperative: both UAVs of a conflict take half of the correction, in opposite
//! directions. Corrections add up over all the conflicts of a UAV.
//!
//! Restricted to vertical speed, the displacement is the vertical intrusion at CPA,
//! m·S_v − |Δz_cpa| with S_v = max(S, ZTHR) and the margin m of every resolver, and the change
//! of vertical speed of UAV i from the conflict (i, j) is ±(m·S_v − |Δz_cpa|)/(2·t_cpa).
//!
//! Two departures from BlueSky, both deliberate:
//! - BlueSky's vertical part gives a conflict whose relative vertical speed is zero the same
//!   correction, +iV/t, for both aircraft before each subtracts it: a level co-altitude pair,
//!   the most common encounter, is told to descend together and the vertical resolution does
//!   nothing. Here each UAV moves away from where the other will be at CPA; a tie (the two at
//!   the same predicted altitude) goes to the current relative altitude (the lower stays lower,
//!   TCAS's non-crossing preference), and a full tie to the indices: the lower index climbs.
//! - BlueSky's vertical intrusion uses the time to co-altitude as horizon and the full
//!   protected height as displacement whenever the pair closes vertically. Here the horizon is
//!   the time to CPA and the displacement is the intrusion at CPA, as the horizontal MVP does:
//!   the vertical miss at CPA becomes exactly m·S_v.
//!
//! The conflicts are the pairs in traffic alert (`network.alerts`); the command reaches, by the
//! most urgent conflict's CPA, the altitude the summed correction gives, then holds it; the
//! simulator's return rule brings the UAV back to its route once clear.

use super::maneuver::{most_urgent_intruder, predicted_altitude};
use super::{Resolver, StepContext};
use crate::detect::AlertThresholds;
use crate::math::Real;
use crate::motion::{Mode, Uav, VerticalCommand};
use crate::network::{ThreatNetwork, Traffic};
use crate::params::Params;
use crate::sense::Sense;

/// Two altitudes closer than this (m) are equal: the threshold of the tie-breaks.
pub(crate) const LEVEL_TIE_M: Real = 1e-6;

/// A correction that moves the level reached at CPA by less than this (m) is not flown: a UAV
/// already flying a command that resolves its conflicts keeps it, so re-evaluating MVP every
/// step does not re-command it.
pub(crate) const MIN_CORRECTION_M: Real = 0.5;

/// The vertical part of MVP for one conflict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalShare {
    /// The horizon (s): time to CPA, at least one step.
    pub horizon_s: Real,
    /// The vertical displacement at CPA taken by the first UAV of the pair (m, signed); the
    /// second takes the opposite. Each is half of the intrusion.
    pub dz_first: Real,
}

/// MVP's vertical correction for the conflict of UAVs `i` and `j`.
///
/// Predicts both altitudes at the horizontal CPA (each UAV's planned vertical speed, stopped at
/// the level it is commanded to), and shares the vertical intrusion m·S_v − |Δz| half and half:
/// `i` moves away from `j`'s predicted altitude, `j` away from `i`'s.
///
/// # Arguments
/// `traffic` holds the planned velocities of this step; `uavs` their commands.
///
/// # Returns
/// The horizon and `i`'s displacement; zero displacement when the miss is already m·S_v.
///
/// # Complexity
/// O(1).
pub fn vertical_share(traffic: &Traffic, uavs: &[Uav], i: usize, j: usize, params: &Params) -> VerticalShare {
    let th = AlertThresholds::from_params(params);
    let g = traffic.geometry(i, j, &th);
    let t_cpa = g.cpa.t_cpa;
    let zi = predicted_altitude(&uavs[i], traffic.vel[i].z, t_cpa);
    let zj = predicted_altitude(&uavs[j], traffic.vel[j].z, t_cpa);
    let dz = zj - zi;
    let required = params.margin * params.separation_m.max(params.zthr_m);
    let intrusion = (required - dz.abs()).max(0.0);
    VerticalShare {
        horizon_s: t_cpa.max(params.step_s),
        dz_first: away_sign(traffic, i, j, dz) * intrusion / 2.0,
    }
}

/// The direction (+1 up, −1 down) in which `i` moves away from `j`, given their vertical
/// offset `dz = z_j − z_i` at CPA; ties as in the module documentation.
pub(crate) fn away_sign(traffic: &Traffic, i: usize, j: usize, dz: Real) -> Real {
    if dz.abs() > LEVEL_TIE_M {
        return -dz.signum();
    }
    let rz = traffic.pos[j].z - traffic.pos[i].z;
    if rz.abs() > LEVEL_TIE_M {
        -rz.signum()
    } else if i < j {
        1.0
    } else {
        -1.0
    }
}

/// A UAV's summed vertical correction over its conflicts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalCorrection {
    /// The change of vertical speed (m/s): Σ displacement/horizon over its conflicts.
    pub dv_z: Real,
    /// The shortest horizon of its conflicts (s).
    pub horizon_s: Real,
}

/// The summed MVP vertical correction of every UAV; `None` for UAVs in no conflict.
///
/// # Complexity
/// O(n + alerts).
pub fn vertical_corrections(
    traffic: &Traffic,
    uavs: &[Uav],
    network: &ThreatNetwork,
    params: &Params,
) -> Vec<Option<VerticalCorrection>> {
    let mut out: Vec<Option<VerticalCorrection>> = vec![None; traffic.len()];
    for &(i, j) in &network.alerts {
        let s = vertical_share(traffic, uavs, i, j, params);
        for (k, dz) in [(i, s.dz_first), (j, -s.dz_first)] {
            let c = out[k].get_or_insert(VerticalCorrection {
                dv_z: 0.0,
                horizon_s: Real::INFINITY,
            });
            c.dv_z += dz / s.horizon_s;
            c.horizon_s = c.horizon_s.min(s.horizon_s);
        }
    }
    out
}

/// The command that flies correction `c` for UAV `k`: the altitude its current plan reaches at
/// the shortest horizon, moved by dv_z·horizon, within the floor and the ceiling, reached by
/// then at most at the pitch bound.
///
/// Returns `None` when the correction moves that level by less than [`MIN_CORRECTION_M`],
/// unless `force` (a command is needed anyway, e.g. to carry a heading change).
pub(crate) fn correction_command(ctx: &StepContext<'_>, k: usize, c: &VerticalCorrection, force: bool) -> Option<VerticalCommand> {
    let p = ctx.params;
    let uav = &ctx.uavs[k];
    let t = c.horizon_s;
    let shift = c.dv_z * t;
    if shift.abs() < MIN_CORRECTION_M && !force {
        return None;
    }
    let base = predicted_altitude(uav, ctx.traffic.vel[k].z, t);
    let target_z = (base + shift).clamp(p.min_altitude_m, p.max_altitude_m);
    let z = uav.pos.z;
    let max_rate = uav.speed * p.pitch_max_rad.sin();
    let sense = if shift.abs() >= MIN_CORRECTION_M {
        sense_of(shift)
    } else {
        sense_of(target_z - z)
    };
    Some(VerticalCommand {
        sense,
        target_z,
        rate_mps: ((target_z - z).abs() / t).clamp(1e-3, max_rate),
        intruder: most_urgent_intruder(ctx.traffic, ctx.network, k, p).map(|(j, _)| j),
        issued_at: ctx.t,
    })
}

/// Climb for a non-negative change, descend for a negative one.
pub(crate) fn sense_of(change: Real) -> Sense {
    if change >= 0.0 { Sense::Climb } else { Sense::Descend }
}

/// The `mvp` baseline: cooperative vertical-speed MVP summed over conflicts.
#[derive(Debug, Clone, Copy, Default)]
pub struct MvpResolver;

impl Resolver for MvpResolver {
    fn name(&self) -> &str {
        "mvp"
    }

    /// Every UAV in a conflict at once (MVP is simultaneous): corrections are computed from
    /// the state at the start of the step, then commanded. A UAV already avoiding whose
    /// correction is negligible keeps its command; the sense is the side of its unresolved
    /// trajectory the correction moves it to.
    ///
    /// # Complexity
    /// O(n + alerts·n): the intruder lookup of each command scans the alerts.
    fn resolve(&mut self, ctx: &mut StepContext<'_>) {
        let corrections = vertical_corrections(ctx.traffic, ctx.uavs, ctx.network, ctx.params);
        let commands: Vec<(usize, VerticalCommand)> = corrections
            .iter()
            .enumerate()
            .filter_map(|(k, c)| c.as_ref().and_then(|c| correction_command(ctx, k, c, false)).map(|cmd| (k, cmd)))
            .collect();
        for (k, cmd) in commands {
            if ctx.uavs[k].mode != Mode::Arrived {
                ctx.command(k, cmd);
            }
        }
    }
}
