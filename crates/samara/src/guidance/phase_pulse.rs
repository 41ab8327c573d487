//! The phase-triggered pulse law: move the mass out and back at a chosen phase of the
//! estimated precession cycle, so that the drift the pulse leaves points at the target.
//!
//! A single out-hold-back pulse displaces the landing point by a fraction of a metre in a
//! direction fixed, relative to the precession phase at the trigger, by the vehicle (thesis
//! cases 1-3, Eqs 4-1 to 4-3: the drift direction is set by when the mass moves relative to the precession
//! cycle). The law predicts the landing point ([`Aim`]), waits for the precession phase chi
//! at which `chi + phase_offset` points along the miss, and fires a pulse whose stroke grows
//! with the miss (full travel from `full_pulse_distance_m` on) and that it only fires while
//! enough height is left for the pulse to act (`min_time_to_go_s`). Between pulses it rests
//! `rest_s` so the vehicle settles and the estimate of the new drift catches up.

use super::aim::Aim;
use crate::estimation::Estimate;
pub use crate::scenario::PhasePulseParams;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Stage {
    Ready { since: f64 },
    Out { until: f64, stroke: f64 },
}

/// The phase-pulse law's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhasePulse {
    params: PhasePulseParams,
    stage: Stage,
    last_error: Option<f64>,
    /// Pulses fired so far.
    pub pulses: u32,
}

fn wrap(a: f64) -> f64 {
    a.sin().atan2(a.cos())
}

impl PhasePulse {
    /// The law with `params`, ready to fire.
    pub fn new(params: PhasePulseParams) -> Self {
        Self {
            params,
            stage: Stage::Ready {
                since: f64::NEG_INFINITY,
            },
            last_error: None,
            pulses: 0,
        }
    }

    /// The rail command (m) at the estimate `est`, for a travel of `travel_m`.
    pub fn command(&mut self, est: &Estimate, aim: &Aim, travel_m: f64) -> f64 {
        let p = self.params;
        let t = est.t;
        match self.stage {
            Stage::Out { until, stroke } => {
                if t < until {
                    return stroke;
                }
                self.stage = Stage::Ready {
                    since: t + p.rest_s,
                };
                self.last_error = None;
                0.0
            }
            Stage::Ready { since } => {
                let miss = aim.miss(est);
                let d = miss[0].hypot(miss[1]);
                let bearing = miss[1].atan2(miss[0]);
                // where a pulse fired now would push the landing point, against the miss:
                // e = wrap(chi + offset - bearing), samara's law, not in the thesis
                let e = wrap(est.precession_phase() + p.phase_offset_deg.to_radians() - bearing);
                let prev = self.last_error.replace(e);
                let go = t >= since
                    && d > p.deadband_m
                    && aim.time_to_go(est) > p.min_time_to_go_s
                    && est.precession_speed() > 1e-4
                    && prev.is_some_and(|e0| (e0 < 0.0) != (e < 0.0) && (e - e0).abs() < 1.0);
                if go {
                    // stroke = travel min(1, d / d_full): samara's, not in the thesis
                    let stroke = travel_m * (d / p.full_pulse_distance_m).min(1.0);
                    self.stage = Stage::Out {
                        until: t + p.hold_s,
                        stroke,
                    };
                    self.pulses += 1;
                    stroke
                } else {
                    0.0
                }
            }
        }
    }
}
