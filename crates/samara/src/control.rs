//! The actuator seam: what drives the vehicle's inputs (for samara, the moving mass) between
//! integration segments.
//!
//! The propagator integrates from one boundary to the next with the input held fixed: a
//! boundary is a breakpoint (where a profile's law changes, so no step straddles a kink) or a
//! sample time of a sampled controller. At each boundary it asks the actuator for the input of
//! the next segment, giving it the current [`Observation`]. Open-loop profiles (the thesis's
//! cases 1 to 4, programmed moves) and sampled feedback controllers are both actuators; the
//! propagator knows neither.

use crate::observation::Observation;

/// Chooses the input `I` held over each integration segment.
pub trait Actuator<I> {
    /// The first breakpoint strictly after `t` (s), where the input law changes; None if
    /// there is none.
    fn next_breakpoint(&self, t: f64) -> Option<f64>;

    /// The first sample time strictly after `t` (s) of a sampled controller; None (the
    /// default) for open-loop profiles.
    fn next_sample(&self, _t: f64) -> Option<f64> {
        None
    }

    /// The input for the segment [`t_start`, `t_end`), chosen from the observation at
    /// `t_start`. Called once per segment, in time order.
    fn input(&mut self, t_start: f64, t_end: f64, obs: &Observation) -> I;

    /// Whether a flight in SIMD lanes may carry its step size over a segment start instead of
    /// choosing its first step afresh by Hairer's heuristic (one evaluation fewer per segment,
    /// and no small first steps): false by default, so a flight's steps are the scalar
    /// path's. A planner's rollouts, which sample at the control rate, say true.
    fn warm_restarts(&self) -> bool {
        false
    }

    /// What the actuator has to say about the flight once it ends (a planner that found no
    /// plan, say), for the flight's summary (`FlightSummary::notes`); none by default.
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }
}

impl<I, A: Actuator<I> + ?Sized> Actuator<I> for Box<A> {
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        (**self).next_breakpoint(t)
    }
    fn next_sample(&self, t: f64) -> Option<f64> {
        (**self).next_sample(t)
    }
    fn input(&mut self, t_start: f64, t_end: f64, obs: &Observation) -> I {
        (**self).input(t_start, t_end, obs)
    }
    fn warm_restarts(&self) -> bool {
        (**self).warm_restarts()
    }
    fn notes(&self) -> Vec<String> {
        (**self).notes()
    }
}

impl<I, A: Actuator<I> + ?Sized> Actuator<I> for &mut A {
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        (**self).next_breakpoint(t)
    }
    fn next_sample(&self, t: f64) -> Option<f64> {
        (**self).next_sample(t)
    }
    fn input(&mut self, t_start: f64, t_end: f64, obs: &Observation) -> I {
        (**self).input(t_start, t_end, obs)
    }
    fn warm_restarts(&self) -> bool {
        (**self).warm_restarts()
    }
    fn notes(&self) -> Vec<String> {
        (**self).notes()
    }
}
