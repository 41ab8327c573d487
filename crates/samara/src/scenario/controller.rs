//! The `[controller]` table as data: the guidance law, its target, rail limits and settings,
//! validated by name, and the phase offsets the laws default to. The behaviour is in
//! [`crate::guidance`]; this is plain data below both the scenario and the guidance.

use serde::{Deserialize, Serialize};

use super::kinds::{FormulationKind, THESIS_TRIGGER_S};
use crate::validate::{check, finite, finite_at_least, positive, InvalidValue};

/// Which guidance law drives the mass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// The phase-triggered pulse law ([`crate::guidance::phase_pulse`]).
    PhasePulse,
    /// The predictive law ([`crate::guidance::predictive`]).
    Predictive,
    /// No guidance: the mass stays at 0 (the passive drop through the same rail and sensors).
    Passive,
    /// The model-predictive law ([`crate::guidance::mpc`]): plans the pumping of the mass by
    /// flying candidate plans to the ground through the vehicle's own model, and replans.
    Mpc,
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
    /// formulation and the moving-mass fraction, [`calibrated_offset_deg`].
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
    /// The formulation the `mpc` planner flies its rollouts with (the plant is the scenario's
    /// `formulation`, so a different one studies model mismatch): `thesis` (the default) or
    /// `rigid-body`, both flown in SIMD lanes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<FormulationKind>,
    /// Time between the `mpc` planner's replanning instants (s). Absent: 3
    /// ([`ControllerSpec::replan_s`]).
    #[serde(default, skip_serializing_if = "Option::is_none", rename = "replan_s")]
    pub replan_interval_s: Option<f64>,
    /// Relative (and absolute) tolerance of the `mpc` planner's rollouts. Absent: 1e-5 (1e-7 with `model = "rigid-body"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rollout_rtol: Option<f64>,
}

/// A kind's name as a file spells it (`phase-pulse`).
pub fn kind_name(kind: ControllerKind) -> &'static str {
    match kind {
        ControllerKind::PhasePulse => "phase-pulse",
        ControllerKind::Predictive => "predictive",
        ControllerKind::Passive => "passive",
        ControllerKind::Mpc => "mpc",
    }
}

impl ControllerSpec {
    /// The first setting given (different from its default) that the law of `kind` does
    /// not read: `(key, value, the kinds that read it)`. The settings of one law only:
    /// `full_pulse_distance_m`, `hold_s`, `rest_s` (phase-pulse), `deadband_m`,
    /// `phase_offset_deg` (phase-pulse, predictive), `model`, `replan_s`, `rollout_rtol`
    /// (mpc).
    pub fn unread_setting(&self) -> Option<(&'static str, String, &'static str)> {
        use ControllerKind::*;
        let d = PhasePulseParams::default();
        let num = |x: f64| crate::validate::compact(x);
        let pulse = "phase-pulse controllers";
        let aimed = "phase-pulse and predictive controllers";
        let planner = "mpc controllers";
        let settings: [(
            &'static str,
            Option<String>,
            &[ControllerKind],
            &'static str,
        ); 8] = [
            (
                "full_pulse_distance_m",
                (self.full_pulse_distance_m != d.full_pulse_distance_m)
                    .then(|| num(self.full_pulse_distance_m)),
                &[PhasePulse],
                pulse,
            ),
            (
                "hold_s",
                (self.hold_s != d.hold_s).then(|| num(self.hold_s)),
                &[PhasePulse],
                pulse,
            ),
            (
                "rest_s",
                (self.rest_s != d.rest_s).then(|| num(self.rest_s)),
                &[PhasePulse],
                pulse,
            ),
            (
                "deadband_m",
                (self.deadband_m != d.deadband_m).then(|| num(self.deadband_m)),
                &[PhasePulse, Predictive],
                aimed,
            ),
            (
                "phase_offset_deg",
                self.phase_offset_deg.map(num),
                &[PhasePulse, Predictive],
                aimed,
            ),
            (
                "model",
                self.model
                    .map(|m| serde_json::to_string(&m).unwrap_or_default()),
                &[Mpc],
                planner,
            ),
            ("replan_s", self.replan_interval_s.map(num), &[Mpc], planner),
            ("rollout_rtol", self.rollout_rtol.map(num), &[Mpc], planner),
        ];
        settings
            .into_iter()
            .find_map(|(key, given, readers, who)| match given {
                Some(v) if !readers.contains(&self.kind) => Some((key, v, who)),
                _ => None,
            })
    }
}

/// The `mpc` planner's replanning interval when the scenario gives none (s).
pub const DEFAULT_REPLAN_S: f64 = 3.0;
/// The `mpc` planner's rollout tolerance when the scenario gives none.
pub const DEFAULT_ROLLOUT_RTOL: f64 = 1e-5;

/// The `mpc` planner's default rollout tolerance with `controller.model = "rigid-body"`: its
/// landing point is far more sensitive to the rollouts' round-off than the thesis model's
/// (30-m drop to (0, -2) m, fraction 0.4, perfect sensing: 0.17 m off at 1e-5,
/// 1.1 m at 1e-6, 3 mm at 1e-7).
pub const DEFAULT_RIGID_BODY_ROLLOUT_RTOL: f64 = 1e-7;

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
    THESIS_TRIGGER_S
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
            model: None,
            replan_interval_s: None,
            rollout_rtol: None,
        }
    }

    /// The `mpc` planner's replanning interval (s).
    pub fn replan_s(&self) -> f64 {
        self.replan_interval_s.unwrap_or(DEFAULT_REPLAN_S)
    }

    /// The `mpc` planner's rollout tolerance: `controller.rollout_rtol`, or by default
    /// [`DEFAULT_ROLLOUT_RTOL`] for the thesis model and [`DEFAULT_RIGID_BODY_ROLLOUT_RTOL`]
    /// for the rigid body.
    pub fn rollout_rtol(&self) -> f64 {
        self.rollout_rtol
            .unwrap_or(match self.model.unwrap_or(FormulationKind::Thesis) {
                FormulationKind::RigidBody => DEFAULT_RIGID_BODY_ROLLOUT_RTOL,
                _ => DEFAULT_ROLLOUT_RTOL,
            })
    }

    /// The law's parameters with the `thesis` formulation at moving-mass fraction 0.4.
    pub fn law(&self) -> PhasePulseParams {
        self.law_for(FormulationKind::Thesis, 0.4)
    }

    /// The law's parameters with `formulation` at `moving_mass_fraction` (which set the
    /// default offset, [`calibrated_offset_deg`]).
    pub fn law_for(
        &self,
        formulation: FormulationKind,
        moving_mass_fraction: f64,
    ) -> PhasePulseParams {
        let offset = calibrated_offset_deg(self.kind, formulation, moving_mass_fraction);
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
    /// A setting the law of `kind` does not read ([`ControllerSpec::unread_setting`]) is
    /// refused: it would change nothing.
    pub fn validate(&self, rail_end: f64) -> Result<(), InvalidValue> {
        if let Some((key, value, readers)) = self.unread_setting() {
            return Err(InvalidValue {
                key: format!("controller.{key}"),
                value,
                allowed: format!(
                    "absent for a {} controller, which does not read it (only {readers} do); set controller.kind first",
                    kind_name(self.kind)
                ),
            });
        }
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
        if let Some(m) = self.model {
            if m == FormulationKind::Reduced {
                return Err(InvalidValue {
                    key: "controller.model".into(),
                    value: serde_json::to_string(&m).unwrap_or_default(),
                    allowed: "\"thesis\" or \"rigid-body\": the reduced-order model has no moving mass to plan".into(),
                });
            }
        }
        if let Some(r) = self.replan_interval_s {
            check(
                "controller.replan_s",
                r,
                r.is_finite() && r >= 1.0 / self.sample_rate_hz && r <= 1e6,
                "at least one control sample (1 / controller.sample_rate_hz) and at most 1e6 s",
            )?;
        }
        if let Some(r) = self.rollout_rtol {
            let (lo, hi) = crate::validate::RTOL_RANGE;
            check(
                "controller.rollout_rtol",
                r,
                (lo..=hi).contains(&r),
                &format!("[{lo:e}, {hi}]"),
            )?;
        }
        self.law().validate()
    }
}

/// Parameters of the phase-pulse law (`[controller]` keys).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhasePulseParams {
    /// Direction of a pulse's displacement relative to the precession phase at its trigger
    /// (deg), a property of the vehicle and the rail limits (calibrated in
    /// `docs/guidance.md`).
    pub phase_offset_deg: f64,
    /// Miss at which a pulse uses the full travel (m); smaller misses scale the stroke down.
    pub full_pulse_distance_m: f64,
    /// Time from a pulse's trigger to the command back to 0 (s).
    pub hold_s: f64,
    /// Rest after a pulse before the next may fire (s).
    pub rest_s: f64,
    /// Misses below this are left alone (m).
    pub deadband_m: f64,
    /// No pulse fires with less than this time to the ground left (s).
    pub min_time_to_go_s: f64,
}

impl Default for PhasePulseParams {
    fn default() -> Self {
        Self {
            phase_offset_deg: calibrated_offset_deg(
                ControllerKind::PhasePulse,
                FormulationKind::Thesis,
                0.4,
            ),
            full_pulse_distance_m: 0.5,
            hold_s: 1.2,
            rest_s: 1.5,
            deadband_m: 0.05,
            min_time_to_go_s: 3.0,
        }
    }
}

impl PhasePulseParams {
    /// Checks the values, naming keys `controller.<name>`.
    pub fn validate(&self) -> Result<(), InvalidValue> {
        finite("controller.phase_offset_deg", self.phase_offset_deg)?;
        positive(
            "controller.full_pulse_distance_m",
            self.full_pulse_distance_m,
        )?;
        positive("controller.hold_s", self.hold_s)?;
        finite_at_least("controller.rest_s", self.rest_s, 0.0)?;
        finite_at_least("controller.deadband_m", self.deadband_m, 0.0)?;
        finite_at_least("controller.min_time_to_go_s", self.min_time_to_go_s, 0.0)
    }
}

/// The tabulated moving-mass fractions.
pub const FRACTIONS: [f64; 8] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8];

/// `thesis`, phase-pulse: offset (deg) at [`FRACTIONS`].
pub const THESIS_PHASE_PULSE_DEG: [f64; 8] =
    [-172.0, 169.0, 139.0, 150.0, 165.0, 165.0, 142.0, 116.0];
/// `thesis`, predictive.
pub const THESIS_PREDICTIVE_DEG: [f64; 8] = [79.0, 79.0, 75.0, 71.0, 82.0, 75.0, 98.0, 86.0];
/// `rigid-body`, phase-pulse (consistent at 0.1-0.3 only).
pub const RIGID_BODY_PHASE_PULSE_DEG: [f64; 8] =
    [128.0, 112.0, 105.0, 142.0, -60.0, 0.0, 30.0, -90.0];
/// `rigid-body`, predictive (consistent at 0.1-0.2 only).
pub const RIGID_BODY_PREDICTIVE_DEG: [f64; 8] =
    [75.0, 105.0, 82.0, 15.0, -120.0, -94.0, -180.0, -172.0];

fn wrap_deg(a: f64) -> f64 {
    let r = a.to_radians();
    r.sin().atan2(r.cos()).to_degrees()
}

/// The calibrated offset (deg, in (-180, 180]) of law `kind` flown with `formulation` at
/// moving-mass fraction `fraction`; 0 for the passive law, which fires nothing.
pub fn calibrated_offset_deg(
    kind: ControllerKind,
    formulation: FormulationKind,
    fraction: f64,
) -> f64 {
    let table = match (kind, formulation) {
        (ControllerKind::Passive | ControllerKind::Mpc, _) => return 0.0,
        (ControllerKind::PhasePulse, FormulationKind::RigidBody) => &RIGID_BODY_PHASE_PULSE_DEG,
        (ControllerKind::Predictive, FormulationKind::RigidBody) => &RIGID_BODY_PREDICTIVE_DEG,
        (ControllerKind::PhasePulse, _) => &THESIS_PHASE_PULSE_DEG,
        (ControllerKind::Predictive, _) => &THESIS_PREDICTIVE_DEG,
    };
    let f = fraction.clamp(FRACTIONS[0], FRACTIONS[FRACTIONS.len() - 1]);
    let i = FRACTIONS
        .windows(2)
        .position(|w| f <= w[1])
        .unwrap_or(FRACTIONS.len() - 2);
    let u = (f - FRACTIONS[i]) / (FRACTIONS[i + 1] - FRACTIONS[i]);
    wrap_deg(table[i] + u * wrap_deg(table[i + 1] - table[i]))
}
