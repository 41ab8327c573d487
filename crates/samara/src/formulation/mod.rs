//! Formulations of the equations of motion, one file each. A formulation turns
//! (t, state, moving-mass law) into the state derivative and maps its state to output columns.

use crate::actuator::MassLaw;

/// The output columns of the 6-DoF formulations, optionally followed by more.
macro_rules! six_dof_columns {
    ($($extra:literal),*) => {
        &[
            "t", "x", "y", "z", "vx", "vy", "vz", "theta", "phi", "psi", "theta_dot", "phi_dot",
            "psi_dot", "s", "s_dot" $(, $extra)*
        ]
    };
}

pub mod reduced;
pub mod rigid_body;
pub mod thesis;

/// The seam every formulation implements; `N` is its state dimension.
pub trait Dynamics<const N: usize>: Sync {
    /// Output column names, starting with `t`.
    fn columns(&self) -> &'static [&'static str];

    /// The state derivative dy/dt. Must not allocate.
    fn derivative(&self, t: f64, y: &[f64; N], law: &MassLaw, dy: &mut [f64; N]);

    /// Revolution angle phi and its rate (rad, rad/s), read by state-driven profiles.
    fn revolution(&self, y: &[f64; N]) -> (f64, f64);

    /// Altitude Z (m) of the tracked point, for the ground event.
    fn altitude(&self, y: &[f64; N]) -> f64;

    /// `Err(cause)` if the state is unusable: non-finite, or too near a model singularity.
    fn health(&self, y: &[f64; N]) -> Result<(), String>;

    /// Writes one output row (`columns().len()` values) for state `y` at time `t`.
    fn output_row(&self, t: f64, y: &[f64; N], law: &MassLaw, row: &mut [f64]);

    /// Output columns holding wrapped angles that the recorder must unwrap (phi counts
    /// revolutions). Empty when the state carries the angles continuously.
    fn unwrapped_columns(&self) -> &'static [usize] {
        &[]
    }
}

/// Shared health check: every component finite.
pub(crate) fn check_finite(y: &[f64]) -> Result<(), String> {
    match y.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(format!(
            "the state became non-finite (component {i} = {}); the simulation diverged",
            y[i]
        )),
    }
}

/// Shared health check for Euler-angle formulations: |theta| must stay below `max_theta`.
pub(crate) fn check_coning(theta: f64, max_theta: f64) -> Result<(), String> {
    if theta.abs() < max_theta {
        Ok(())
    } else {
        Err(format!(
            "the coning angle theta = {:.3} deg reached the limit of {:.3} deg: the Euler-angle \
             equations (D-57, D-58) divide by cos(theta) and are singular at 90 deg; use \
             formulation = \"rigid-body\" for tumbling flight",
            theta.to_degrees(),
            max_theta.to_degrees()
        ))
    }
}
