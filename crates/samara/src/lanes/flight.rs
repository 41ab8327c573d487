//! A flight in a lane: its model, actuator, events, observer and integrator scalars, what a
//! recorded flight keeps, and how a flight's result is concluded. The lock-step stepper
//! ([`super::stepper`]) holds four of them.

use std::time::Instant;

use super::kernel::{LaneRef, LANES};
use crate::actuator::MassLaw;
use crate::control::Actuator;
use crate::event::{ConingLimit, Event, Ground, ScenarioEvent};
use crate::formulation::{Formulation, Output};
use crate::observer::Recorder;
use crate::propagate::Sampler;
use crate::run_output::RunOutput;
use crate::scenario::Scenario;
use crate::summary::{FlightSummary, RunStats, SummaryObserver};
use crate::termination::Termination;
use crate::trajectory::Trajectory;
use crate::validate::SetupError;

/// The events of a batched flight, in the scalar path's order: the ground, the coning limit,
/// then the scenario's own (`[[events]]`).
pub(super) enum LaneEvent {
    Ground(Ground),
    Coning(ConingLimit),
    Listed(ScenarioEvent),
}

impl LaneEvent {
    pub(super) fn event(&self) -> &dyn Event {
        match self {
            LaneEvent::Ground(g) => g,
            LaneEvent::Coning(c) => c,
            LaneEvent::Listed(e) => e,
        }
    }
}

/// One flight in a lane: its model, actuator, events, observer and integrator scalars.
pub(super) struct Flight<F, const N: usize> {
    /// Position of the scenario in the caller's list.
    pub(super) index: usize,
    pub(super) model: F,
    /// Whether the wind varies in time or space (evaluated per lane from `model`'s field).
    pub(super) varying: bool,
    /// Started or restarted, its first derivative and step not yet taken ([`Batch::prime`]).
    pub(super) pending: bool,
    /// Restarted keeping its step size ([`Actuator::warm_restarts`]): no initial-step
    /// heuristic at the restart.
    pub(super) warm: bool,
    /// The caller's ([`Driver`]).
    pub(super) actuator: Box<dyn Actuator<MassLaw>>,
    pub(super) law: MassLaw,
    pub(super) events: Vec<LaneEvent>,
    pub(super) g_prev: Vec<f64>,
    pub(super) g_curr: Vec<f64>,
    pub(super) observer: SummaryObserver,
    pub(super) t_end: f64,
    pub(super) seg_end: f64,
    pub(super) max_steps: usize,
    /// Integrator scalars of the lane (see `integrator::Stepper`).
    pub(super) h: f64,
    pub(super) h_used: f64,
    pub(super) last_rejected: bool,
    pub(super) segment_steps: usize,
    pub(super) tiny_h: Option<f64>,
    pub(super) evaluations: u64,
    pub(super) steps: u64,
    pub(super) started: Instant,
    /// Dense output of the last accepted step, once built.
    pub(super) dense: Option<[[f64; N]; 8]>,
    /// The samples, events and final row, for a flight that keeps its trajectory.
    pub(super) rec: Option<Recording>,
}

impl<F: Formulation<N>, const N: usize> Flight<F, N> {
    /// The flight as its lane's kernel sees it.
    pub(super) fn lane_ref(&self) -> LaneRef<'_, F> {
        LaneRef {
            model: &self.model,
            varying: self.varying,
        }
    }
}

/// Each lane's flight as the kernel sees it (None for an idle lane).
pub(super) fn refs<F: Formulation<N>, const N: usize>(
    flights: &[Option<Box<Flight<F, N>>>; LANES],
) -> [Option<LaneRef<'_, F>>; LANES] {
    std::array::from_fn(|l| flights[l].as_deref().map(Flight::lane_ref))
}

/// What a recorded flight keeps besides its summary, as `Simulation::run` keeps it: the
/// samples (taken by `propagate`'s own [`Sampler`], at t_k = k dt interpolated on the dense
/// output), the events that fired, and the final row.
pub(super) struct Recording {
    pub(super) sampler: Sampler,
    pub(super) recorder: Recorder,
    pub(super) events: Vec<crate::event::EventRecord>,
}

impl Recording {
    pub(super) fn new<F: Output<N>, const N: usize>(model: &F, scenario: &Scenario) -> Self {
        let dt = scenario.run.output_interval_s;
        Self {
            sampler: Sampler::new(model, 0.0, (dt > 0.0).then_some(dt)),
            recorder: Recorder {
                trajectory: Trajectory::with_capacity(
                    model.columns(),
                    Trajectory::planned_samples(scenario.run.duration_s, dt),
                ),
                expected_samples: 0,
            },
            events: Vec::new(),
        }
    }
}

/// A flight's result: its summary and, for a recorded flight, its run output.
pub(super) type Flown = Result<(FlightSummary, Option<RunOutput>), SetupError>;

/// How a lane's flight ended: its index and result.
pub(super) type Finished = (usize, Flown);

/// The flight's summary; its wall time is its share of the batch's: its time in a lane over
/// the lane count.
pub(super) fn finish<F, const N: usize>(
    fl: &Flight<F, N>,
    termination: &Termination,
) -> FlightSummary {
    let mut summary = fl.observer.finish(
        termination,
        RunStats {
            rhs_evaluations: fl.evaluations,
            steps: fl.steps,
            wall_time_s: fl.started.elapsed().as_secs_f64() / LANES as f64,
        },
    );
    summary.notes = fl.actuator.notes();
    summary
}

/// The end of flight `fl` with `termination` at its final state (t, y): its summary and, if
/// it keeps a recording, its run output (the record closed by the final state).
pub(super) fn conclude<F: Formulation<N>, const N: usize>(
    mut fl: Flight<F, N>,
    termination: Termination,
    t: f64,
    y: &[f64; N],
) -> Finished {
    let summary = finish(&fl, &termination);
    let out = fl.rec.take().map(|mut rec| {
        rec.sampler
            .close(&fl.model, t, y, &fl.law, &mut rec.recorder);
        RunOutput {
            trajectory: rec.recorder.trajectory,
            termination,
            events: rec.events,
            final_row: rec.sampler.row,
            flight: summary.clone(),
            rhs_evaluations: fl.evaluations,
            steps: fl.steps,
            wall_time_s: summary.wall_time_s,
        }
    });
    (fl.index, Ok((summary, out)))
}
