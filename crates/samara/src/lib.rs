//! # samara
//!
//! Flight dynamics of samara-inspired (maple-seed-like) autorotating vehicles steered by a
//! moving mass on a rail along the wing, after the thesis "Effects of a Single Moving Mass on
//! the Dynamics of a Samara-Inspired Vehicle".
//!
//! Data flows one way: a validated [`scenario::Scenario`] becomes a model (a
//! [`formulation`] over a [`vehicle::Vehicle`], [`aero`] loads and an [`environment`]), the
//! [`propagate`] module integrates it between the segment boundaries of an
//! [`control::Actuator`] (the moving-mass profiles of [`actuator`], or a caller's controller),
//! locating [`event`]s and showing every sample to an [`observer`]; the result is a
//! [`trajectory::Trajectory`] plus a [`summary::Summary`]. [`study`] expands sweeps and
//! dispersions into runs, and [`fleet`] flies many scenarios in parallel (in SIMD lanes where
//! it can); [`thesis`] holds the thesis's published numbers, its studies and its claims
//! with their verdicts. This crate does no I/O.
//!
//! ```
//! use samara::{column::Column, scenario::Scenario, simulation::simulate};
//! let s = Scenario::preset("baseline").unwrap().with("run.duration_s", 0.5).unwrap();
//! let run = simulate(&s).unwrap();
//! assert!(run.trajectory.column(Column::Z).unwrap().last().unwrap() < &0.0);
//! ```

#![deny(missing_docs)]

pub mod flight;
pub mod physics;
pub mod studies;

// physics: re-exported at the root, so `samara::aero` is `samara::physics::aero`
#[doc(no_inline)]
pub use physics::{
    actuator, aero, environment, formulation, kinematics, planform, trig, turbulence, vehicle, wind,
};

// flight: re-exported at the root, so `samara::simulation` is `samara::flight::simulation`
#[doc(no_inline)]
pub use flight::{
    column, event, observation, observer, propagate, run_output, simulation, summary, termination,
    trajectory,
};

// studies: re-exported at the root, so `samara::study` is `samara::studies::study`
#[doc(no_inline)]
pub use studies::{analysis, dispersion, footprint, optimise, reachable, study, summary_record};

pub mod control;
pub mod estimation;
pub mod fleet;
pub mod guidance;
// read through the re-exports of `scenario_file`
mod input_files;
pub mod integrator;
pub mod lanes;
pub mod scenario;
pub mod scenario_file;
pub mod sensors;
pub mod thesis;
pub mod validate;
