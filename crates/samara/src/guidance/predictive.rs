//! The predictive law: predict where the vehicle lands from the current estimate and correct
//! its drift continuously. It asks for the horizontal velocity relative to the air that
//! closes the predicted miss in the time left, `v_des = miss / time_to_go` (the miss taken
//! from the position carried by the known wind, [`Aim::miss_at_rest`]), and pumps the mass
//! in step with the precession to push the drift towards it: out while the estimated
//! precession phase chi puts `chi + phase_offset` within a half-cycle of the bearing of
//! `v_des - v_drift`, in proportion to how well it points (s = stroke max(0, cos e)), the
//! stroke in proportion to the velocity error (full travel from [`FULL_STROKE_SPEED_M_S`]).
//! Pumping at the precession frequency is what gives this vehicle its largest lateral
//! authority (about 0.5 m/s, `docs/guidance.md`). It stops `min_time_to_go_s` before the
//! ground.

use super::aim::Aim;
use super::phase_pulse::PhasePulseParams;
use crate::estimation::Estimate;

/// Velocity error at which the law uses the full travel (m/s).
pub const FULL_STROKE_SPEED_M_S: f64 = 0.2;

/// The predictive law (it reads the offset, deadband and minimum time to go).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Predictive {
    params: PhasePulseParams,
}

impl Predictive {
    /// The law with `params`.
    pub fn new(params: PhasePulseParams) -> Self {
        Self { params }
    }

    /// The rail command (m) at the estimate `est`, for a travel of `travel_m`.
    pub fn command(&self, est: &Estimate, aim: &Aim, travel_m: f64) -> f64 {
        let p = self.params;
        let tg = aim.time_to_go(est);
        if tg <= p.min_time_to_go_s {
            return 0.0;
        }
        // nothing to correct while the predicted landing (drift included) is inside the
        // deadband
        let predicted = aim.miss(est);
        if predicted[0].hypot(predicted[1]) <= p.deadband_m {
            return 0.0;
        }
        let miss = aim.miss_at_rest(est);
        let d = miss[0].hypot(miss[1]);
        // dv = miss / t_go - (v_drift - w_air), s = travel min(1, |dv| / v_full) max(0, cos e):
        // samara's law, not in the thesis
        let scale = if d <= p.deadband_m { 0.0 } else { 1.0 / tg };
        let dv = [
            miss[0] * scale - (est.drift_velocity[0] - aim.wind_m_s[0]),
            miss[1] * scale - (est.drift_velocity[1] - aim.wind_m_s[1]),
        ];
        let bearing = dv[1].atan2(dv[0]);
        let e = est.precession_phase() + p.phase_offset_deg.to_radians() - bearing;
        let size = (dv[0].hypot(dv[1]) / FULL_STROKE_SPEED_M_S).min(1.0);
        travel_m * size * e.cos().max(0.0)
    }
}
