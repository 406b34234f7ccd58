//! Conflict resolution: the [`Resolver`] trait that the paper's method and every baseline
//! implement, and [`Decide`], what a resolver reads (the picture and its threat network) and
//! says (commands) during one step.
//!
//! The paper's method is [`cn`] (Algorithm 1 with its key node, sense and manoeuvre); the
//! baselines are one file each; what they share is in [`common`] (and, for the three that
//! turn, `sgta`, `ripna` and `gom`, in [`lateral`]); [`registry`] names them all.

pub mod cn;
pub mod common;
mod gom;
pub mod lateral;
mod mvp;
mod mvp3d;
mod none;
mod orca;
pub mod registry;
mod ripna;
mod sgta;
mod tcas;

pub use cn::{CnResolver, SenseChoice, residual_threat};
pub use gom::{GomResolver, combined_optimum, tangent_headings};
pub use mvp::{
    ConflictSet, MvpResolver, VerticalCorrection, VerticalShare, vertical_corrections,
    vertical_share,
};
pub use mvp3d::{Mvp3dResolver, horizontal_correction};
pub use none::NoResolution;
pub use orca::{
    OrcaResolver, VerticalHalfLine, choose_vertical_speed, orca_half_line,
    vertical_velocity_obstacle,
};
pub use registry::{METHODS, MethodVariantError, UnknownMethod, method_variant, resolver_by_name};
pub use ripna::{RipnaResolver, Threat, avoidance_direction, most_threatening, time_to_go_and_zem};
pub use sgta::{
    CAUTION_Q, OFFSETS_DEG, SgtaResolver, most_satisficing, rejectability, selectability,
};
pub use tcas::{Encounter, TcasResolver, choose_sense};

use crate::math::Real;
use crate::network::ThreatNetwork;
use crate::params::Params;
use crate::picture::{
    Command, Commanded, Event, EventKind, Flight, Picture, Traffic, VerticalCommand,
};

/// A conflict-resolution method. Each step, after detection, a host hands it the picture and
/// its threat network through [`Decide`]; it answers with commands
/// ([`Decide::command`]), which the host applies to the vehicles.
pub trait Resolver {
    /// The name used by `--method` and in output files.
    fn name(&self) -> &str;

    /// Resolve the alerts of this step.
    fn resolve(&mut self, ctx: &mut Decide<'_>);
}

/// What a resolver sees and says during one step: the picture (positions, velocities,
/// intents) and its threat network, both updated by every command so the next choice of the
/// step sees it, and the commands and log of the step.
pub struct Decide<'a> {
    /// Current time (s).
    pub t: Real,
    /// Parameters.
    pub params: &'a Params,
    /// The picture's traffic rows; kept in step with `flights` by [`Self::command`].
    pub(crate) traffic: &'a mut Traffic,
    /// The picture's flight models (intent and prediction) of every track.
    pub(crate) flights: &'a mut [Flight],
    /// Which tracks take commands.
    cooperative: &'a [bool],
    /// The threat network; kept in step with `traffic` by [`Self::command`].
    pub(crate) network: &'a mut ThreatNetwork,
    /// The commands of this step, in the order issued, by track index.
    pub(crate) commands: Vec<(usize, Command)>,
    /// Tracks commanded during this step.
    pub commanded: Vec<bool>,
    /// Events of this step.
    pub events: Vec<Event>,
    /// Tracks chosen as key nodes during this step.
    pub key_nodes: Vec<usize>,
    /// Residual threat factor RTF_t of each key-node selection of this step (eq. 20).
    pub rtf_samples: Vec<Real>,
    /// Sense reversals commanded during this step: a command whose sense differs from the
    /// one in force of a track still in its encounter (avoiding or returning).
    pub reversals: usize,
    /// Key-node selections of this step whose key track was in a traffic alert.
    pub key_nodes_in_alert: usize,
    /// Whether the returns of this step must be verified by flying them ahead against all
    /// traffic ([`crate::step::returns`]); the resolver sets it (the CN resolver's covering
    /// loop does).
    pub verify_returns: bool,
    /// The resolver's kept paths, lent to the returns of this step.
    pub(crate) paths: crate::resolve::cn::verify::SharedPaths,
}

impl<'a> Decide<'a> {
    /// The decision of one step over `picture` and its `network`.
    pub fn new(
        params: &'a Params,
        picture: &'a mut Picture,
        network: &'a mut ThreatNetwork,
    ) -> Self {
        let t = picture.t();
        let n = picture.len();
        let Picture {
            traffic,
            flights,
            cooperative,
            ..
        } = picture;
        Self {
            t,
            params,
            traffic,
            flights,
            cooperative,
            network,
            commands: Vec::new(),
            commanded: vec![false; n],
            events: Vec::new(),
            key_nodes: Vec::new(),
            rtf_samples: Vec::new(),
            reversals: 0,
            key_nodes_in_alert: 0,
            verify_returns: false,
            paths: Default::default(),
        }
    }

    /// Positions, velocities and commanded levels of every track (predicted: commands of this
    /// step included).
    pub fn traffic(&self) -> &Traffic {
        self.traffic
    }

    /// Every track's flight model: its intent and the step it is predicted to fly.
    pub fn flights(&self) -> &[Flight] {
        self.flights
    }

    /// The threat network of the predicted picture.
    pub fn network(&self) -> &ThreatNetwork {
        self.network
    }

    /// Whether track `k` takes commands (non-cooperative traffic must be avoided by others).
    pub fn is_cooperative(&self, k: usize) -> bool {
        self.cooperative.get(k).copied().unwrap_or(true)
    }

    /// The commands issued so far in this step, in order, by track index.
    pub fn commands(&self) -> &[(usize, Command)] {
        &self.commands
    }

    /// Logs the residual threat factor around key node `k`; call after commanding it (eq. 20
    /// measures the threat left after the manoeuvre).
    pub fn record_residual_threat(&mut self, k: usize) {
        self.rtf_samples.push(residual_threat(
            self.traffic,
            self.network,
            k,
            self.params.rtf_radius(),
        ));
    }

    /// Puts track `k` on `cmd`: re-predicts its step, updates the traffic and the network, logs a
    /// `maneuver` event. A command equal to the one in force (same sense, target within 1 m)
    /// is kept and not logged again, so a persisting alert does not inflate the count. A
    /// non-cooperative track is never commanded.
    pub fn command(&mut self, k: usize, cmd: VerticalCommand) {
        if !self.is_cooperative(k) {
            return;
        }
        self.commanded[k] = true;
        self.fly(k, Command::Vertical(cmd));
    }

    /// Puts track `k` on `cmd` as [`Self::command`] does, without counting it as commanded in
    /// this step, so the resolver may still choose it: the hold of a returning track that runs
    /// into an alert (docs/spec.md §6).
    pub fn hold(&mut self, k: usize, cmd: VerticalCommand) {
        if !self.is_cooperative(k) {
            return;
        }
        self.fly(k, Command::Vertical(cmd));
    }

    /// Puts track `k`, avoiding, on track `track_rad` (the horizontal baselines): its guidance
    /// holds it until it leaves the avoid mode. Re-predicts, updates traffic and network; not
    /// logged (the vertical command it comes with is).
    pub fn command_track(&mut self, k: usize, track_rad: Real) {
        if !self.is_cooperative(k) {
            return;
        }
        let cmd = Command::Track { track_rad };
        self.flights[k].apply(&cmd, self.params);
        self.traffic.refresh(k, &self.flights[k]);
        self.network.update_node(self.traffic, k, self.params);
        self.commands.push((k, cmd));
    }

    /// Logs a manoeuvre of track `k` with its command in force (a change of track alone, which
    /// [`Self::command`] would not log), and counts it as commanded.
    pub fn log_maneuver(&mut self, k: usize) {
        if let Some(cmd) = self.flights[k].command {
            self.commanded[k] = true;
            self.events.push(Event {
                t: self.t,
                kind: EventKind::Maneuver {
                    uav: k,
                    sense: cmd.sense,
                    target_z: cmd.target_z,
                },
            });
        }
    }

    /// Re-predicts, refreshes the traffic and the network, records the command and logs the
    /// manoeuvre, unless `cmd` is the command in force.
    fn fly(&mut self, k: usize, cmd: Command) {
        let Commanded::Flown { reversal } = self.flights[k].apply(&cmd, self.params) else {
            return;
        };
        if reversal {
            self.reversals += 1;
        }
        self.traffic.refresh(k, &self.flights[k]);
        self.network.update_node(self.traffic, k, self.params);
        self.commands.push((k, cmd));
        if let Command::Vertical(c) = cmd {
            self.events.push(Event {
                t: self.t,
                kind: EventKind::Maneuver {
                    uav: k,
                    sense: c.sense,
                    target_z: c.target_z,
                },
            });
        }
    }

    /// Starts track `k` back to its route (the return rule's decision); re-predicts and
    /// updates traffic and network.
    pub(crate) fn start_return(&mut self, k: usize) {
        let cmd = Command::Return;
        self.flights[k].apply(&cmd, self.params);
        self.traffic.refresh(k, &self.flights[k]);
        self.network.update_node(self.traffic, k, self.params);
        self.commands.push((k, cmd));
    }

    /// Logs the choice of key node `k` in `space`; call before commanding it.
    pub fn record_key_node(&mut self, k: usize, method: &str, space: &[usize]) {
        let in_alert = self.network.in_alert(k);
        self.record_key_node_in(k, method, space, in_alert);
    }

    /// [`Self::record_key_node`] with whether `k` is in a traffic alert given: a track
    /// commanded beside a key node (the covering loop's coordinated partner) is in alert in
    /// the picture the choice was made on or in the one the key node's command made, which
    /// may end the one alert or start the other before the partner's command is sent.
    pub fn record_key_node_in(&mut self, k: usize, method: &str, space: &[usize], in_alert: bool) {
        self.key_nodes.push(k);
        if in_alert {
            self.key_nodes_in_alert += 1;
        }
        self.events.push(Event {
            t: self.t,
            kind: EventKind::KeyNode {
                uav: k,
                method: method.to_string(),
                collision_space: space.to_vec(),
            },
        });
    }
}
