//! Hooks into the simulator's step, as ripgrep's sinks and rapier's event handlers: what a run
//! records, what the bench times and what `cacn detect` tabulates are each an [`Observer`] of
//! the one schedule of [`Simulation::step`], so a new output or metric is a new observer, not
//! an edit of the loop.

use super::simulation::{Simulation, Step};

/// The phases of a step, in the order they run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    /// Guidance: every UAV plans its step.
    Plan,
    /// Sensing (the picture) and detection (the threat network and its alerts).
    Detect,
    /// The resolver's commands (holds of returning UAVs first), applied by the plant.
    Resolve,
    /// The return rule, applied by the plant.
    Returns,
    /// Motion and the separation monitor.
    Advance,
}

/// What an observer may look at when a phase ends.
pub struct StepView<'s, 'a> {
    /// The simulation: its truth, its picture, its time (still the step's during the step,
    /// the next step's after [`Phase::Advance`]).
    pub sim: &'s Simulation<'a>,
    /// The step's network and decision (from [`Phase::Detect`] to [`Phase::Returns`]).
    pub step: Option<&'s Step>,
    /// The UAVs that arrived during the step (after [`Phase::Advance`]).
    pub arrived: &'s [usize],
    /// The time of the step (s).
    pub t: f64,
}

/// Receives the phases of every step. Both hooks do nothing by default; `()` observes nothing
/// and a pair observes with both, in order.
pub trait Observer {
    /// A phase is about to run.
    fn on_phase_begin(&mut self, _phase: Phase) {}
    /// A phase has run.
    fn on_phase_end(&mut self, _phase: Phase, _view: &StepView<'_, '_>) {}
}

impl Observer for () {}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn on_phase_begin(&mut self, phase: Phase) {
        self.0.on_phase_begin(phase);
        self.1.on_phase_begin(phase);
    }
    fn on_phase_end(&mut self, phase: Phase, view: &StepView<'_, '_>) {
        self.0.on_phase_end(phase, view);
        self.1.on_phase_end(phase, view);
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn on_phase_begin(&mut self, phase: Phase) {
        (**self).on_phase_begin(phase);
    }
    fn on_phase_end(&mut self, phase: Phase, view: &StepView<'_, '_>) {
        (**self).on_phase_end(phase, view);
    }
}
