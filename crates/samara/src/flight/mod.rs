//! The flight room: one run from a validated scenario to its samples and summary.
//!
//! - [`simulation`]: the entry point, a scenario turned into a model and flown;
//! - [`propagate`]: integration between the actuator's segment boundaries, with fixed-interval
//!   output from the dense output, located events, observers and health checks;
//! - [`observation`]: what controllers, events and observers read of a state;
//! - [`event`]: scalar functions of the observation whose zero crossings are located;
//! - [`observer`]: callbacks that see every sample, event and (if asked) step;
//! - [`termination`]: why a run ended, and why it failed;
//! - [`column`](mod@column), [`trajectory`]: the typed output columns with their units, and
//!   the samples;
//! - [`summary`]: the flight's headline numbers, computed during the integration;
//! - [`run_output`]: the result of one run.
//!
//! The integrator ([`crate::integrator`]), the actuator seam ([`crate::control`]) and the SIMD
//! lanes ([`crate::lanes`]) belong to this room too but still sit at the crate root. Every
//! module here is also re-exported at the crate root (`samara::simulation` is
//! `samara::flight::simulation`), so either path names the same items.

pub mod column;
pub mod event;
pub mod observation;
pub mod observer;
pub mod propagate;
pub mod run_output;
pub mod simulation;
pub mod summary;
pub mod termination;
pub mod trajectory;
