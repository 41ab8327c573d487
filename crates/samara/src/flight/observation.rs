//! What controllers, events and observers read of a state: physical quantities, never a
//! formulation's raw state layout.

use serde::{Deserialize, Serialize};

use crate::kinematics::Vec3;

/// The observable quantities of a state at one time (SI units, radians).
///
/// `position` and `velocity` are those of the formulation's tracked point: the seed centre Q
/// for `thesis`, the centre of mass C for `rigid-body` and `reduced` (which moves only
/// vertically, so x = y = 0 there).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Observation {
    /// Time (s).
    pub t: f64,
    /// Inertial position of the tracked point (m).
    pub position: Vec3,
    /// Inertial velocity of the tracked point (m/s).
    pub velocity: Vec3,
    /// Euler angles (theta, phi, psi) of eq A-7 (rad). `rigid-body` gives phi and psi wrapped
    /// to (-pi, pi]; the Euler-angle formulations carry them continuously.
    pub attitude: Vec3,
    /// Euler-angle rates (theta_dot, phi_dot, psi_dot) (rad/s).
    pub attitude_rate: Vec3,
    /// Body angular velocity (eq B-9) (rad/s).
    pub body_rates: Vec3,
}

impl Observation {
    /// The coning angle theta (rad).
    #[inline]
    pub fn coning_angle(&self) -> f64 {
        self.attitude[0]
    }

    /// The revolution angle phi (rad).
    #[inline]
    pub fn phi(&self) -> f64 {
        self.attitude[1]
    }

    /// The rotation rate phi_dot (rad/s).
    #[inline]
    pub fn phi_dot(&self) -> f64 {
        self.attitude_rate[1]
    }

    /// Altitude Z of the tracked point (m).
    #[inline]
    pub fn altitude(&self) -> f64 {
        self.position[2]
    }
}
