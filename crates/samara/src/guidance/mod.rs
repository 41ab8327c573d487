//! Steering to a target: a `[controller]` reads the `[sensors]` through the
//! [`crate::estimation`] filter at its sample rate and commands the moving mass through a
//! rate-limited rail ([`rail`]); the laws are the phase-triggered pulse ([`phase_pulse`]) and
//! a predictive law ([`predictive`]). The controller is an [`Actuator`], so it runs with
//! every formulation that has a moving mass (`thesis`, `rigid-body`).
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

pub mod offsets;
pub mod phase_pulse;
pub mod predictive;
pub mod rail;

use serde::{Deserialize, Serialize};

use crate::actuator::MassLaw;
use crate::column::Column;
use crate::control::Actuator;
use crate::estimation::{Estimate, Estimator};
use crate::observation::Observation;
use crate::scenario::{FormulationKind, Scenario, ScenarioError};
use crate::sensors::{SensorKind, SensorSuite, SensorsSpec};
use crate::simulation::RunOutput;
use crate::validate::{check, finite, finite_at_least, positive, InvalidValue};
use phase_pulse::{PhasePulse, PhasePulseParams};
use predictive::Predictive;
use rail::{RailLimits, RailServo};

/// Which guidance law drives the mass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// The phase-triggered pulse law ([`phase_pulse`]).
    PhasePulse,
    /// The predictive law ([`predictive`]).
    Predictive,
    /// No guidance: the mass stays at 0 (the passive drop through the same rail and sensors).
    Passive,
}

/// The `[controller]` table.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// The law: `"phase-pulse"`, `"predictive"` or `"passive"`.
    pub kind: ControllerKind,
    /// Target x in the frame of the trajectory columns (m).
    pub target_x_m: f64,
    /// Target y (m).
    pub target_y_m: f64,
    /// Control sample rate (Hz). Default 50.
    #[serde(default = "default_rate")]
    pub sample_rate_hz: f64,
    /// Travel of the mass on the rail, 0 to this (m). Absent: the whole rail, l/2 + a.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub travel_m: Option<f64>,
    /// Maximum rail speed (m/s). Default 0.1.
    #[serde(default = "default_speed")]
    pub max_rail_speed_m_s: f64,
    /// Maximum rail acceleration (m/s^2). Default 1.
    #[serde(default = "default_accel")]
    pub max_rail_accel_m_s2: f64,
    /// The wind the controller believes in, (x, y) (m/s): the landing point is predicted as
    /// the estimated position carried by it for the time to go. Default still air.
    #[serde(default)]
    pub known_wind_m_s: [f64; 2],
    /// Estimate the steady wind in flight instead of trusting `known_wind_m_s`: the wind the
    /// landing prediction uses starts at `known_wind_m_s` and follows the estimated drift
    /// (the slow mean of the measured horizontal velocity) through a first-order low-pass of
    /// this time constant (s). Absent: the believed wind is trusted to the ground.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind_estimate_tau_s: Option<f64>,
    /// Guidance starts at this time (s), after the release transient. Default 3.4263 (the
    /// thesis's trigger time, about one precession cycle).
    #[serde(default = "default_start")]
    pub start_s: f64,
    /// See [`PhasePulseParams::phase_offset_deg`]. Absent: the law's value calibrated for the
    /// formulation and the moving-mass fraction, [`offsets::calibrated_offset_deg`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phase_offset_deg: Option<f64>,
    /// See [`PhasePulseParams::full_pulse_distance_m`]. Default 0.5.
    #[serde(default = "d_full")]
    pub full_pulse_distance_m: f64,
    /// See [`PhasePulseParams::hold_s`] (phase-pulse only). Default 1.2.
    #[serde(default = "d_hold")]
    pub hold_s: f64,
    /// See [`PhasePulseParams::rest_s`] (phase-pulse only). Default 1.5.
    #[serde(default = "d_rest")]
    pub rest_s: f64,
    /// See [`PhasePulseParams::deadband_m`]. Default 0.05.
    #[serde(default = "d_deadband")]
    pub deadband_m: f64,
    /// See [`PhasePulseParams::min_time_to_go_s`]. Default 3.
    #[serde(default = "d_min_tg")]
    pub min_time_to_go_s: f64,
}

/// How long the vehicle's drift relative to the air is assumed to last (s), in the landing
/// prediction.
pub const DRIFT_DECAY_S: f64 = 3.0;

fn d_full() -> f64 {
    PhasePulseParams::default().full_pulse_distance_m
}
fn d_hold() -> f64 {
    PhasePulseParams::default().hold_s
}
fn d_rest() -> f64 {
    PhasePulseParams::default().rest_s
}
fn d_deadband() -> f64 {
    PhasePulseParams::default().deadband_m
}
fn d_min_tg() -> f64 {
    PhasePulseParams::default().min_time_to_go_s
}

fn default_rate() -> f64 {
    50.0
}
fn default_speed() -> f64 {
    0.1
}
fn default_accel() -> f64 {
    1.0
}
fn default_start() -> f64 {
    crate::scenario::THESIS_TRIGGER_S
}

impl ControllerSpec {
    /// A controller of `kind` aiming at (x, y), every other key at its default.
    pub fn new(kind: ControllerKind, target_x_m: f64, target_y_m: f64) -> Self {
        Self {
            kind,
            target_x_m,
            target_y_m,
            sample_rate_hz: default_rate(),
            travel_m: None,
            max_rail_speed_m_s: default_speed(),
            max_rail_accel_m_s2: default_accel(),
            known_wind_m_s: [0.0; 2],
            wind_estimate_tau_s: None,
            start_s: default_start(),
            phase_offset_deg: None,
            full_pulse_distance_m: d_full(),
            hold_s: d_hold(),
            rest_s: d_rest(),
            deadband_m: d_deadband(),
            min_time_to_go_s: d_min_tg(),
        }
    }

    /// The law's parameters with the `thesis` formulation at moving-mass fraction 0.4.
    pub fn law(&self) -> PhasePulseParams {
        self.law_for(FormulationKind::Thesis, 0.4)
    }

    /// The law's parameters with `formulation` at `moving_mass_fraction` (which set the
    /// default offset, [`offsets::calibrated_offset_deg`]).
    pub fn law_for(
        &self,
        formulation: FormulationKind,
        moving_mass_fraction: f64,
    ) -> PhasePulseParams {
        let offset = offsets::calibrated_offset_deg(self.kind, formulation, moving_mass_fraction);
        PhasePulseParams {
            phase_offset_deg: self.phase_offset_deg.unwrap_or(offset),
            full_pulse_distance_m: self.full_pulse_distance_m,
            hold_s: self.hold_s,
            rest_s: self.rest_s,
            deadband_m: self.deadband_m,
            min_time_to_go_s: self.min_time_to_go_s,
        }
    }

    /// Checks the values against a rail of length `rail_end` (m), naming keys `controller.*`.
    pub fn validate(&self, rail_end: f64) -> Result<(), InvalidValue> {
        finite("controller.target_x_m", self.target_x_m)?;
        finite("controller.target_y_m", self.target_y_m)?;
        finite("controller.known_wind_m_s[0]", self.known_wind_m_s[0])?;
        finite("controller.known_wind_m_s[1]", self.known_wind_m_s[1])?;
        check(
            "controller.sample_rate_hz",
            self.sample_rate_hz,
            self.sample_rate_hz.is_finite()
                && self.sample_rate_hz > 0.0
                && self.sample_rate_hz <= 10_000.0,
            "(0, 10000] Hz",
        )?;
        if let Some(t) = self.travel_m {
            check(
                "controller.travel_m",
                t,
                t.is_finite() && t > 0.0 && t <= rail_end,
                &format!("(0, {rail_end}] m: the rail ends at l/2 + a"),
            )?;
        }
        positive("controller.max_rail_speed_m_s", self.max_rail_speed_m_s)?;
        positive("controller.max_rail_accel_m_s2", self.max_rail_accel_m_s2)?;
        if let Some(tau) = self.wind_estimate_tau_s {
            positive("controller.wind_estimate_tau_s", tau)?;
        }
        finite_at_least("controller.start_s", self.start_s, 0.0)?;
        self.law().validate()
    }
}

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

#[derive(Debug, Clone, Copy, PartialEq)]
enum Law {
    PhasePulse(PhasePulse),
    Predictive(Predictive),
    Passive,
}

/// A sampled guidance controller as the moving mass's actuator: sensors, estimator, law and
/// rail servo.
#[derive(Debug, Clone)]
pub struct GuidedActuator {
    spec: ControllerSpec,
    aim: Aim,
    travel_m: f64,
    sensors: SensorSuite,
    estimator: Estimator,
    law: Law,
    servo: RailServo,
    last_estimate: Option<Estimate>,
}

/// The in-flight wind estimate (`controller.wind_estimate_tau_s`): a first-order low-pass of
/// the estimated drift velocity. A samara drifts with the air, so its mean horizontal velocity
/// is the wind plus its own glide relative to the air (a few cm/s passive; up to about
/// 0.5 m/s while a law pumps, which then leaks into the estimate).
fn follow_wind(wind: [f64; 2], est: &Estimate, dt: f64, tau_s: f64) -> [f64; 2] {
    // exact first-order low-pass over dt, w += (1 - e^(-dt/tau)) (v_drift - w): samara's, not
    // in the thesis
    let a = 1.0 - (-dt / tau_s).exp();
    [
        wind[0] + a * (est.drift_velocity[0] - wind[0]),
        wind[1] + a * (est.drift_velocity[1] - wind[1]),
    ]
}

impl GuidedActuator {
    /// The controller of `spec` reading `sensors` on a vehicle whose rail ends at `rail_end`
    /// (m), landing on `ground_m` (the scenario's `run.ground_altitude_m`; 0 if absent),
    /// flown with `formulation` at `moving_mass_fraction` (the last two choose the calibrated
    /// phase offset when the spec gives none).
    pub fn new(
        spec: &ControllerSpec,
        sensors: &SensorsSpec,
        rail_end: f64,
        ground_m: f64,
        formulation: FormulationKind,
        moving_mass_fraction: f64,
    ) -> Self {
        let travel_m = spec.travel_m.unwrap_or(rail_end);
        let g = sensors.gnss;
        let (gnss_sd, vel_sd, baro_sd) = match sensors.kind {
            SensorKind::Perfect => ([0.0; 3], 0.0, 0.0),
            SensorKind::Realistic => (
                [g.horizontal_sd_m, g.horizontal_sd_m, g.vertical_sd_m],
                g.velocity_sd_m_s,
                sensors.barometer.noise_sd,
            ),
        };
        let law = match spec.kind {
            ControllerKind::PhasePulse => Law::PhasePulse(PhasePulse::new(
                spec.law_for(formulation, moving_mass_fraction),
            )),
            ControllerKind::Predictive => Law::Predictive(Predictive::new(
                spec.law_for(formulation, moving_mass_fraction),
            )),
            ControllerKind::Passive => Law::Passive,
        };
        Self {
            spec: *spec,
            aim: Aim {
                target: [spec.target_x_m, spec.target_y_m],
                ground_m,
                wind_m_s: spec.known_wind_m_s,
            },
            travel_m,
            sensors: SensorSuite::new(sensors),
            estimator: Estimator::new(gnss_sd, vel_sd, baro_sd),
            law,
            servo: RailServo::new(
                RailLimits {
                    travel_m,
                    max_speed_m_s: spec.max_rail_speed_m_s,
                    max_accel_m_s2: spec.max_rail_accel_m_s2,
                },
                0.0,
            ),
            last_estimate: None,
        }
    }

    /// The controller a scenario with a `[controller]` runs (None without one).
    pub fn of(scenario: &Scenario) -> Option<Self> {
        let c = scenario.controller.as_ref()?;
        Some(Self::new(
            c,
            &scenario.sensors.unwrap_or_default(),
            scenario.vehicle.rail_end(),
            scenario.run.ground_altitude_m.unwrap_or(0.0),
            scenario.formulation,
            scenario.vehicle.moving_mass_fraction,
        ))
    }

    /// The estimate at the last sample.
    pub fn last_estimate(&self) -> Option<Estimate> {
        self.last_estimate
    }

    /// The wind (x, y) the landing prediction uses now (m/s): `known_wind_m_s`, or its
    /// in-flight estimate with `wind_estimate_tau_s`.
    pub fn wind_m_s(&self) -> [f64; 2] {
        self.aim.wind_m_s
    }
}

impl Actuator<MassLaw> for GuidedActuator {
    fn next_breakpoint(&self, _t: f64) -> Option<f64> {
        None
    }

    fn next_sample(&self, t: f64) -> Option<f64> {
        let r = self.spec.sample_rate_hz;
        Some(((t * r).floor() + 1.0) / r)
    }

    fn input(&mut self, t_start: f64, t_end: f64, obs: &Observation) -> MassLaw {
        let m = self.sensors.read(obs);
        let est = self.estimator.update(&m);
        if let (Some(tau), Some(prev)) = (self.spec.wind_estimate_tau_s, self.last_estimate) {
            let dt = (est.t - prev.t).max(0.0);
            self.aim.wind_m_s = follow_wind(self.aim.wind_m_s, &est, dt, tau);
        }
        self.last_estimate = Some(est);
        let command = if t_start < self.spec.start_s {
            0.0
        } else {
            match &mut self.law {
                Law::PhasePulse(l) => l.command(&est, &self.aim, self.travel_m),
                Law::Predictive(l) => l.command(&est, &self.aim, self.travel_m),
                Law::Passive => 0.0,
            }
        };
        self.servo.command(t_start, t_end, command)
    }
}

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
