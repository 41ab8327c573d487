//! The air conditions of the wind study and its flights: the still air, steady breeze,
//! log-law shear and turbulence it flies each vehicle in, and the study of those flights.

use crate::scenario::{FormulationKind, Scenario};
use crate::wind::{Severity, WindSpec};

use crate::thesis::studies::Study;
use crate::thesis::Labelled;

/// The vehicles compared: the uncontrolled baseline first, then Cases 1 to 4.
pub const VEHICLES: [&str; 5] = ["baseline", "case1", "case2", "case3", "case4"];

/// Release height above the ground (m).
pub const RELEASE_HEIGHT_M: f64 = 20.0;

/// Seeds flown per turbulence severity: seeds 1 to this.
pub const SEEDS_PER_SEVERITY: u64 = 20;

/// The longest flight (s): eight times the uncontrolled vehicle's 24.8-s still-air fall. A
/// flight still aloft then (riding an updraft) is counted as not landed, not averaged in.
pub const DURATION_S: f64 = 200.0;

/// Output interval of the study's trajectories (s). The integration does not depend on it
/// (the samples are taken on the integrator's dense output); the landing is the last row.
pub const OUTPUT_INTERVAL_S: f64 = 0.05;

/// Window (s) of the moving mean of the air-relative descent rate that [`Outcome`](super::Outcome) tests.
pub const DESCENT_WINDOW_S: f64 = 1.0;

/// A flight lost autorotation when its air-relative descent rate, averaged over
/// [`DESCENT_WINDOW_S`], exceeds this many times the uncontrolled vehicle's still-air descent
/// rate. The blade-element loads grow with the square of the airspeed (eqs 3-11 to 3-26), so a
/// vehicle still autorotating at three times its descent rate would carry about nine times its
/// weight and could not hold that speed for a second; only a vehicle whose wing has stopped
/// carrying it falls so fast relative to the air.
pub const LOST_AUTOROTATION_FACTOR: f64 = 3.0;

/// kt to m/s.
const KT: f64 = 1852.0 / 3600.0;

/// Height of MIL-F-8785C's "20 ft" wind (m).
const H20_M: f64 = 6.096;

/// One kind of air.
#[derive(Debug, Clone, PartialEq)]
pub struct AirCondition {
    /// Label of this air, e.g. the group's label then ", seed 2".
    pub label: String,
    /// Label of the column this air belongs to (a turbulence severity shares one over its
    /// seeds), naming its mean wind and W20, e.g. "light turbulence (W20 = 7.72 m/s = 15 kt;
    /// mean wind: log law, 7.72 m/s at 20 ft; 20 seeds)".
    pub group: String,
    /// The mean wind at 20 ft (6.1 m) above the ground (m/s); 0 in still air.
    pub mean_wind_20ft_m_s: f64,
    /// The turbulence's W20 (m/s), None without turbulence.
    pub w20_m_s: Option<f64>,
    /// The turbulence seed, None without turbulence.
    pub seed: Option<u64>,
    /// The wind components.
    pub wind: Vec<WindSpec>,
}

fn log_law(w_6m: f64) -> WindSpec {
    // the mean wind of MIL-F-8785C's low-altitude model is given at 20 ft = 6.1 m
    WindSpec::LogLaw {
        velocity_ref_m_s: [w_6m, 0.0],
        reference_height_m: H20_M,
        roughness_length_m: 0.03,
        ground_altitude_m: 0.0,
    }
}

fn turbulent(severity: Severity, w20: f64, seed: u64) -> Vec<WindSpec> {
    vec![
        log_law(w20),
        WindSpec::Turbulence {
            model: Default::default(),
            severity: Some(severity),
            wind_20ft_m_s: None,
            toward_deg: 0.0,
            reference_height_m: None,
            ground_altitude_m: 0.0,
            seed,
            modes: None,
            smallest_eddy_m: None,
        },
    ]
}

/// The air conditions, in table order: still, steady 3 m/s, log-law shear with 3 m/s at
/// 20 ft, then light (W20 = 15 kt) and moderate (30 kt) turbulence on a log-law mean wind of
/// W20 at 20 ft, seeds 1 to [`SEEDS_PER_SEVERITY`] each.
pub fn conditions() -> Vec<AirCondition> {
    let calm = |group: &str, mean: f64, wind: Vec<WindSpec>| AirCondition {
        label: group.into(),
        group: group.into(),
        mean_wind_20ft_m_s: mean,
        w20_m_s: None,
        seed: None,
        wind,
    };
    let mut out = vec![
        calm("still air (no mean wind, no turbulence)", 0.0, vec![]),
        calm(
            "steady wind (mean wind 3.00 m/s at every height; no turbulence)",
            3.0,
            vec![WindSpec::Steady {
                velocity_m_s: [3.0, 0.0, 0.0],
            }],
        ),
        calm(
            "log-law shear (mean wind 3.00 m/s at 20 ft; no turbulence)",
            3.0,
            vec![log_law(3.0)],
        ),
    ];
    for (name, severity, kt) in [
        ("light turbulence", Severity::Light, 15.0),
        ("moderate turbulence", Severity::Moderate, 30.0),
    ] {
        let w20 = kt * KT;
        let group = format!(
            "{name} (W20 = {w20:.2} m/s = {kt:.0} kt; mean wind: log law, {w20:.2} m/s at 20 ft; \
             {SEEDS_PER_SEVERITY} seeds)"
        );
        for seed in 1..=SEEDS_PER_SEVERITY {
            out.push(AirCondition {
                label: format!("{group}, seed {seed}"),
                group: group.clone(),
                mean_wind_20ft_m_s: w20,
                w20_m_s: Some(w20),
                seed: Some(seed),
                wind: turbulent(severity, w20, seed),
            });
        }
    }
    out
}

/// The scenario of `vehicle` in `air`: rigid-body, released at [`RELEASE_HEIGHT_M`] drifting
/// with the air, flown until it lands (or [`DURATION_S`]), the wind at the vehicle output.
pub fn scenario(vehicle: &str, air: &AirCondition) -> Scenario {
    let mut s = Scenario::preset(vehicle).expect("built-in preset");
    s.name = format!("{vehicle} in {}", air.label);
    s.formulation = FormulationKind::RigidBody;
    s.initial.z_m = RELEASE_HEIGHT_M;
    s.initial.moving_with_air = true;
    s.run.ground_altitude_m = Some(0.0);
    s.run.duration_s = DURATION_S;
    s.run.output_interval_s = OUTPUT_INTERVAL_S;
    s.run.output_wind = true;
    s.environment.wind = air.wind.clone();
    s
}

/// The runs: for each condition, the five vehicles, in [`VEHICLES`] order.
pub fn drift_study() -> Study {
    let mut runs = Vec::new();
    for c in conditions() {
        for v in VEHICLES {
            runs.push(Labelled::new(v, scenario(v, &c)));
        }
    }
    Study {
        name: "wind-drift".into(),
        figures: vec!["wind-1".into(), "wind-2".into()],
        runs,
    }
}
