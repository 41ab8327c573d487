//! The result of one run ([`RunOutput`]) and what a run's actuator sees at its start: plain
//! data below both ways of flying (the scalar [`crate::simulation`] and the SIMD
//! [`crate::lanes`]).

use crate::event::EventRecord;
use crate::observation::Observation;
use crate::summary::{FlightSummary, RunStats, Summary};
use crate::termination::Termination;
use crate::trajectory::Trajectory;

/// The result of one run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// Sampled time histories (empty when recording was switched off).
    pub trajectory: Trajectory,
    /// Why the run stopped.
    pub termination: Termination,
    /// Every event that fired, in time order.
    pub events: Vec<EventRecord>,
    /// The final output row (same columns as the trajectory).
    pub final_row: Vec<f64>,
    /// The flight's summary, computed from every accepted step during the integration (the
    /// metrics of `summary.json` and of the summaries tables; independent of the output
    /// interval).
    pub flight: FlightSummary,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted integrator steps.
    pub steps: u64,
    /// Wall-clock time of the integration (s).
    pub wall_time_s: f64,
}

impl RunOutput {
    /// Summary statistics of the recorded samples (which may have been cut; see
    /// [`Summary`]); the integration's own are in [`RunOutput::flight`].
    pub fn summary(&self) -> Summary {
        Summary::new(
            &self.trajectory,
            &self.termination,
            &self.final_row,
            RunStats {
                rhs_evaluations: self.rhs_evaluations,
                steps: self.steps,
                wall_time_s: self.wall_time_s,
            },
        )
    }
}

/// What the actuator sees at t = 0: the initial conditions as given (Q state; body rates not
/// yet known). Shared with the lanes, which start each flight as `Simulation::run` does.
#[inline]
pub fn initial_observation(q0: &[f64; 12]) -> Observation {
    Observation {
        t: 0.0,
        position: [q0[0], q0[1], q0[2]],
        velocity: [q0[3], q0[4], q0[5]],
        attitude: [q0[6], q0[7], q0[8]],
        attitude_rate: [q0[9], q0[10], q0[11]],
        body_rates: [0.0; 3],
    }
}
