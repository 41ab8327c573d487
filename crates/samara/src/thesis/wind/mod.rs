//! Beyond the thesis: its baseline and four cases in real air. The thesis flew every case in
//! still air and named wind as future work; this study drops each vehicle from 20 m, released
//! drifting with the air, in still air, a steady breeze, a log-law shear and MIL-F-8785C light
//! and moderate turbulence ([`SEEDS_PER_SEVERITY`] seeds each), with the physically consistent
//! `rigid-body` formulation (gusts tumble vehicles past the thesis formulation's Euler-angle
//! singularity), every flight to the ground, and asks how much of each case's lateral
//! displacement survives: the displacement of a case's vehicle relative to the uncontrolled
//! vehicle in the same air. Turbulent flights are summarised by medians and interquartile
//! ranges over the flights that kept autorotation and landed; the others are counted apart
//! ([`Outcome`]), so one flight that tumbled cannot move a column.

mod table;

pub use table::{quartiles, summary, table, Quartiles};

use crate::column::{Column, MissingColumn};
use crate::scenario::{FormulationKind, Scenario};
use crate::wind::{Severity, WindSpec};

use super::studies::Study;
use super::{Labelled, Run};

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

/// Window (s) of the moving mean of the air-relative descent rate that [`Outcome`] tests.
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

/// How a flight ended, for the statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// It landed with its air-relative descent rate within [`LOST_AUTOROTATION_FACTOR`] times
    /// the uncontrolled vehicle's still-air descent rate all the way down.
    Autorotating,
    /// It landed, but fell faster than that relative to the air for [`DESCENT_WINDOW_S`] or
    /// more: its wing stopped carrying it.
    LostAutorotation,
    /// It was still aloft at [`DURATION_S`].
    NotLanded,
    /// The integration failed.
    Failed,
}

impl Outcome {
    /// The outcome's name in the report.
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Autorotating => "autorotating",
            Outcome::LostAutorotation => "lost autorotation",
            Outcome::NotLanded => "not landed",
            Outcome::Failed => "failed",
        }
    }
}

/// Where a vehicle ended, and its displacement from the baseline in the same air.
#[derive(Debug, Clone, PartialEq)]
pub struct Drift {
    /// Vehicle, from [`VEHICLES`].
    pub vehicle: String,
    /// Condition label.
    pub condition: String,
    /// Condition group (the table's column).
    pub group: String,
    /// Turbulence seed, None without turbulence.
    pub seed: Option<u64>,
    /// End point (m): the landing point, or where it was at [`DURATION_S`].
    pub end: [f64; 2],
    /// Time of the end (s): the flight time of a flight that landed.
    pub t_end: f64,
    /// The largest air-relative descent rate averaged over [`DESCENT_WINDOW_S`] (m/s).
    pub max_air_descent_m_s: f64,
    /// How the flight ended ([`Outcome::Autorotating`] until [`classify`] is applied).
    pub outcome: Outcome,
    /// Its position relative to the baseline's in the same air at the first of the two
    /// landings (m), while both still fly: the steering that survives. Galilean invariant.
    pub steered: [f64; 2],
    /// The baseline's [`Outcome`] in the same air.
    pub baseline_outcome: Outcome,
}

/// Position of a run at time `t`, interpolated (held after it ends).
fn position_at(r: &Run, t: f64) -> Result<[f64; 2], MissingColumn> {
    let tr = r.trajectory();
    let (tc, x, y) = (
        tr.column(Column::T)?,
        tr.column(Column::X)?,
        tr.column(Column::Y)?,
    );
    let t = t.min(tc.last().copied().unwrap_or(0.0));
    Ok([
        crate::analysis::value_at(tc, x, t).unwrap_or(f64::NAN),
        crate::analysis::value_at(tc, y, t).unwrap_or(f64::NAN),
    ])
}

/// The largest moving mean over `window_s` of the air-relative descent rate
/// (wind_z - v_z at the tracked point) of a run flown with `run.output_wind`; over the whole
/// flight when it is shorter than the window.
///
/// # Errors
/// A run without the wind columns.
pub fn max_air_descent(r: &Run, window_s: f64) -> Result<f64, MissingColumn> {
    let tr = r.trajectory();
    let (t, vz, wz) = (
        tr.column(Column::T)?,
        tr.column(Column::Vz)?,
        tr.column(Column::WindZ)?,
    );
    let d: Vec<f64> = wz.iter().zip(vz).map(|(w, v)| w - v).collect();
    // trapezoidal running integral, so the moving mean holds for uneven samples
    let mut integral = vec![0.0; d.len()];
    for i in 1..d.len() {
        integral[i] = integral[i - 1] + 0.5 * (d[i] + d[i - 1]) * (t[i] - t[i - 1]);
    }
    let (Some(&t0), Some(&t1)) = (t.first(), t.last()) else {
        return Ok(0.0);
    };
    if t1 - t0 <= window_s {
        return Ok(if t1 > t0 {
            integral[d.len() - 1] / (t1 - t0)
        } else {
            0.0
        });
    }
    let mut best = f64::NEG_INFINITY;
    let mut j = 0;
    for i in 0..t.len() {
        while j < t.len() && t[j] - t[i] < window_s {
            j += 1;
        }
        if j == t.len() {
            break;
        }
        best = best.max((integral[j] - integral[i]) / (t[j] - t[i]));
    }
    Ok(best)
}

/// The drift of every run of [`drift_study`] (given in its order), each classified
/// ([`classify`]).
///
/// # Errors
/// Runs without lateral motion or without the wind columns.
pub fn drifts(runs: &[Run]) -> Result<Vec<Drift>, MissingColumn> {
    let conds = conditions();
    let mut out = Vec::with_capacity(runs.len());
    for (c, group) in conds.iter().zip(runs.chunks(VEHICLES.len())) {
        let base = &group[0];
        let t_base = base.trajectory().column(Column::T)?;
        let t_base_end = t_base.last().copied().unwrap_or(0.0);
        let mut rows = Vec::with_capacity(group.len());
        for (v, r) in VEHICLES.iter().zip(group) {
            let t = r.trajectory().column(Column::T)?;
            let t_end = t.last().copied().unwrap_or(0.0);
            let end = position_at(r, t_end)?;
            // compare while both fly: a steady wind carries both alike
            let t_cmp = t_end.min(t_base_end);
            let (p, b) = (position_at(r, t_cmp)?, position_at(base, t_cmp)?);
            let landed = r.run.termination.event_name().is_some();
            rows.push((
                Drift {
                    vehicle: v.to_string(),
                    condition: c.label.clone(),
                    group: c.group.clone(),
                    seed: c.seed,
                    end,
                    t_end,
                    max_air_descent_m_s: max_air_descent(r, DESCENT_WINDOW_S)?,
                    outcome: Outcome::Autorotating,
                    steered: [p[0] - b[0], p[1] - b[1]],
                    baseline_outcome: Outcome::Autorotating,
                },
                r.run.termination.failure().is_some(),
                landed,
            ));
        }
        out.extend(rows.into_iter().map(|(mut d, failed, landed)| {
            d.outcome = if failed {
                Outcome::Failed
            } else if !landed {
                Outcome::NotLanded
            } else {
                Outcome::Autorotating
            };
            d
        }));
    }
    classify(&mut out);
    Ok(out)
}

/// Sets each landed flight's [`Outcome`] from its [`Drift::max_air_descent_m_s`] against
/// [`LOST_AUTOROTATION_FACTOR`] times the still-air baseline's (the first row of the first
/// group), and each row's [`Drift::baseline_outcome`] from the baseline in its air. Failed and
/// not-landed flights keep their outcome.
pub fn classify(drifts: &mut [Drift]) {
    let Some(reference) = drifts
        .iter()
        .find(|d| d.vehicle == VEHICLES[0])
        .map(|d| d.max_air_descent_m_s)
    else {
        return;
    };
    let limit = LOST_AUTOROTATION_FACTOR * reference;
    for d in drifts.iter_mut() {
        if matches!(d.outcome, Outcome::Autorotating | Outcome::LostAutorotation) {
            d.outcome = if d.max_air_descent_m_s > limit {
                Outcome::LostAutorotation
            } else {
                Outcome::Autorotating
            };
        }
    }
    let bases: Vec<(String, Outcome)> = drifts
        .iter()
        .filter(|d| d.vehicle == VEHICLES[0])
        .map(|d| (d.condition.clone(), d.outcome))
        .collect();
    for d in drifts.iter_mut() {
        if let Some((_, o)) = bases.iter().find(|(c, _)| *c == d.condition) {
            d.baseline_outcome = *o;
        }
    }
}
