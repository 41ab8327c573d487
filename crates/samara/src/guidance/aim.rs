//! Where a controller aims, and its prediction of where the vehicle lands, which the laws
//! ([`super::phase_pulse`], [`super::predictive`]) steer by.

use crate::estimation::Estimate;

/// How long the vehicle's drift relative to the air is assumed to last (s), in the landing
/// prediction.
pub const DRIFT_DECAY_S: f64 = 3.0;

/// Where the controller aims, and its prediction of where the vehicle lands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aim {
    /// Target (x, y) (m).
    pub target: [f64; 2],
    /// Altitude of the ground (m).
    pub ground_m: f64,
    /// The wind the controller believes in, (x, y) (m/s).
    pub wind_m_s: [f64; 2],
}

impl Aim {
    /// Time left to the ground at the estimated mean descent rate (s).
    pub fn time_to_go(&self, est: &Estimate) -> f64 {
        // t_go = (z - z_ground) / max(-w, 0.05): samara's, not in the thesis
        let descent = (-est.drift_velocity[2]).max(0.05);
        ((est.position[2] - self.ground_m) / descent).max(0.0)
    }

    /// The predicted landing point: the estimated position carried by the known wind for the
    /// time to go, plus the estimated drift relative to that wind carried for at most
    /// [`DRIFT_DECAY_S`]. (The drift is not extrapolated to the ground: in still air it is
    /// mostly the decaying transient of the last pulse, and carried over 30 s of fall it would
    /// swamp the prediction.)
    pub fn predicted_landing(&self, est: &Estimate) -> [f64; 2] {
        let tg = self.time_to_go(est);
        // x_land = x + w_air t_go + (v_drift - w_air) min(t_go, DRIFT_DECAY_S): samara's, not
        // in the thesis; the drift relative to the air is assumed to die away over DRIFT_DECAY_S
        let carry = tg.min(DRIFT_DECAY_S);
        [
            est.position[0]
                + self.wind_m_s[0] * tg
                + (est.drift_velocity[0] - self.wind_m_s[0]) * carry,
            est.position[1]
                + self.wind_m_s[1] * tg
                + (est.drift_velocity[1] - self.wind_m_s[1]) * carry,
        ]
    }

    /// Target minus the estimated position carried by the known wind for the time to go (m).
    pub fn miss_at_rest(&self, est: &Estimate) -> [f64; 2] {
        let tg = self.time_to_go(est);
        // target - (x + w_air t_go): samara's, not in the thesis
        [
            self.target[0] - est.position[0] - self.wind_m_s[0] * tg,
            self.target[1] - est.position[1] - self.wind_m_s[1] * tg,
        ]
    }

    /// Target minus predicted landing point (m).
    pub fn miss(&self, est: &Estimate) -> [f64; 2] {
        let p = self.predicted_landing(est);
        [self.target[0] - p[0], self.target[1] - p[1]]
    }
}
