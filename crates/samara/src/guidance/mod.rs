//! Steering to a target: a `[controller]` reads the `[sensors]` through the
//! [`crate::estimation`] filter at its sample rate and commands the moving mass through a
//! rate-limited rail ([`rail`]); the laws are the phase-triggered pulse ([`phase_pulse`]) and
//! a predictive law ([`predictive`]). The controller is an [`crate::control::Actuator`]
//! ([`GuidedActuator`]), so it runs with every formulation that has a moving mass (`thesis`,
//! `rigid-body`).
//!
//! The thesis leaves closed-loop control as future work, so no equation here has a thesis
//! number: each is samara's own and says so where it is written; the pulses the laws fire
//! are the thesis's Case 1-3 manoeuvres (Eqs 4-1 to 4-3) with free timing.
//!
//! ```
//! use samara::scenario::Scenario;
//! let s = Scenario::preset("baseline").unwrap().with_overrides(&[
//!     "vehicle.moving_mass_fraction=0.4", "initial.z_m=5", "run.ground_altitude_m=0",
//!     "run.duration_s=30", "run.output_interval_s=0", "integrator.rtol=1e-6",
//!     r#"controller={"kind": "phase-pulse", "target_x_m": 0.3, "target_y_m": 0.0}"#,
//! ]).unwrap();
//! let run = samara::simulation::simulate(&s).unwrap();
//! assert!(samara::guidance::miss_distance(&s, &run).unwrap() < 1.0);
//! ```

mod aim;
pub(crate) mod controller;
pub mod mpc;
pub mod offsets;
pub mod phase_pulse;
pub mod predictive;
pub mod rail;

pub use crate::scenario::{ControllerKind, ControllerSpec};
pub use aim::{Aim, DRIFT_DECAY_S};
pub use controller::GuidedActuator;

use crate::column::Column;
use crate::scenario::{Scenario, ScenarioError};
use crate::simulation::RunOutput;

/// The release height of [`drop_30m`] (m above the ground at z = 0).
pub const DROP_HEIGHT_M: f64 = 30.0;

/// The guidance studies' drop: the `baseline` preset released at 30 m over ground at 0 m,
/// 120 s long with only the final row kept, at rtol = atol = 1e-6, flying the moving-mass
/// `fraction`. `samara reproduce`'s guidance section and the `guidance_study` and
/// `guidance_calibration` examples all start from it.
///
/// # Errors
///
/// [`ScenarioError`] for a `fraction` out of range.
pub fn drop_30m(fraction: f64) -> Result<Scenario, ScenarioError> {
    Scenario::preset("baseline")
        .expect("the baseline preset is built in")
        .with("initial.z_m", DROP_HEIGHT_M)?
        .with_overrides(&[
            "run.ground_altitude_m=0",
            "run.duration_s=120",
            "run.output_interval_s=0",
            "integrator.rtol=1e-6",
            "integrator.atol=1e-6",
        ])?
        .with("vehicle.moving_mass_fraction", fraction)
}

/// Horizontal distance from the landing (final) point of `run` to the scenario's
/// `[controller]` target (m); None without a controller or without x, y columns.
pub fn miss_distance(scenario: &Scenario, run: &RunOutput) -> Option<f64> {
    miss_distance_at(scenario, &run.trajectory.names, &run.final_row)
}

/// [`miss_distance`] from a flight's output columns and final row.
pub fn miss_distance_at(scenario: &Scenario, names: &[Column], final_row: &[f64]) -> Option<f64> {
    let c = scenario.controller.as_ref()?;
    let at = |col: Column| {
        names
            .iter()
            .position(|&n| n == col)
            .and_then(|i| final_row.get(i).copied())
    };
    let (x, y) = (at(Column::X)?, at(Column::Y)?);
    Some((x - c.target_x_m).hypot(y - c.target_y_m))
}
