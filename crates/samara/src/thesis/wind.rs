//! Beyond the thesis: its baseline and four cases in real air. The thesis flew every case in
//! still air and named wind as future work; this study drops each vehicle from 20 m, released
//! drifting with the air, in still air, a steady breeze, a log-law shear and MIL-F-8785C light
//! and moderate turbulence (three seeds each), with the physically consistent `rigid-body`
//! formulation (gusts tumble vehicles past the thesis formulation's Euler-angle singularity),
//! and asks how much of each case's lateral displacement survives: the displacement of a
//! case's vehicle relative to the uncontrolled vehicle in the same air.

use crate::column::{Column, MissingColumn};
use crate::scenario::{FormulationKind, Scenario};
use crate::wind::{Severity, WindSpec};

use super::studies::Study;
use super::{Labelled, Run};

/// The vehicles compared: the uncontrolled baseline first, then Cases 1 to 4.
pub const VEHICLES: [&str; 5] = ["baseline", "case1", "case2", "case3", "case4"];

/// Release height above the ground (m).
pub const RELEASE_HEIGHT_M: f64 = 20.0;

/// Seeds of the turbulent conditions.
pub const SEEDS: [u64; 3] = [1, 2, 3];

/// kt to m/s.
const KT: f64 = 1852.0 / 3600.0;

/// One kind of air.
#[derive(Debug, Clone, PartialEq)]
pub struct AirCondition {
    /// Label, e.g. "light turbulence, seed 2".
    pub label: String,
    /// Group the seeds of one severity share, e.g. "light turbulence".
    pub group: String,
    /// The wind components.
    pub wind: Vec<WindSpec>,
}

fn log_law(w_6m: f64) -> WindSpec {
    // the mean wind of MIL-F-8785C's low-altitude model is given at 20 ft = 6.1 m
    WindSpec::LogLaw {
        velocity_ref_m_s: [w_6m, 0.0],
        reference_height_m: 6.096,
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
/// 20 ft, then light (W20 = 15 kt) and moderate (30 kt) turbulence on their own mean wind.
pub fn conditions() -> Vec<AirCondition> {
    let one = |label: &str, wind: Vec<WindSpec>| AirCondition {
        label: label.into(),
        group: label.into(),
        wind,
    };
    let mut out = vec![
        one("still air", vec![]),
        one(
            "steady 3 m/s",
            vec![WindSpec::Steady {
                velocity_m_s: [3.0, 0.0, 0.0],
            }],
        ),
        one("log-law shear, 3 m/s at 20 ft", vec![log_law(3.0)]),
    ];
    for (group, severity, w20) in [
        ("light turbulence", Severity::Light, 15.0 * KT),
        ("moderate turbulence", Severity::Moderate, 30.0 * KT),
    ] {
        for seed in SEEDS {
            out.push(AirCondition {
                label: format!("{group}, seed {seed}"),
                group: group.into(),
                wind: turbulent(severity, w20, seed),
            });
        }
    }
    out
}

/// The runs: for each condition, the five vehicles, in [`VEHICLES`] order.
pub fn drift_study() -> Study {
    let mut runs = Vec::new();
    for c in conditions() {
        for v in VEHICLES {
            let mut s = Scenario::preset(v).expect("built-in preset");
            s.name = format!("{v} in {}", c.label);
            s.formulation = FormulationKind::RigidBody;
            s.initial.z_m = RELEASE_HEIGHT_M;
            s.initial.moving_with_air = true;
            s.run.ground_altitude_m = Some(0.0);
            s.run.output_interval_s = 0.01;
            s.environment.wind = c.wind.clone();
            runs.push(Labelled::new(v, s));
        }
    }
    Study {
        name: "wind-drift".into(),
        figures: vec!["wind-1".into(), "wind-2".into()],
        runs,
    }
}

/// Where a vehicle ended, and its displacement from the baseline in the same air.
#[derive(Debug, Clone, PartialEq)]
pub struct Drift {
    /// Vehicle, from [`VEHICLES`].
    pub vehicle: String,
    /// Condition label.
    pub condition: String,
    /// Condition group (severity).
    pub group: String,
    /// End point (m): landing or t = 20 s.
    pub end: [f64; 2],
    /// Time of the end (s).
    pub t_end: f64,
    /// End point relative to the baseline's at the same time (m): the steering that survives.
    pub steered: [f64; 2],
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

/// The drift of every run of [`drift_study`] (given in its order).
///
/// # Errors
/// Runs of a formulation without lateral motion.
pub fn drifts(runs: &[Run]) -> Result<Vec<Drift>, MissingColumn> {
    let conds = conditions();
    let mut out = Vec::with_capacity(runs.len());
    for (c, group) in conds.iter().zip(runs.chunks(VEHICLES.len())) {
        let base = &group[0];
        for (v, r) in VEHICLES.iter().zip(group) {
            let t = r.trajectory().column(Column::T)?;
            let t_end = t.last().copied().unwrap_or(0.0);
            let end = position_at(r, t_end)?;
            let b = position_at(base, t_end)?;
            out.push(Drift {
                vehicle: v.to_string(),
                condition: c.label.clone(),
                group: c.group.clone(),
                end,
                t_end,
                steered: [end[0] - b[0], end[1] - b[1]],
            });
        }
    }
    Ok(out)
}

/// Mean and sample standard deviation (0 for one value).
fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = if v.len() > 1 {
        v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (m, var.sqrt())
}

/// The table of the report: the uncontrolled vehicle's drift from its release point (first
/// row), then for each case the part of its displacement from the uncontrolled vehicle that
/// lies along its still-air displacement (m; mean +- sd over seeds), its share of the still-air
/// value, and the scatter across that direction: how much of the steering survives the air.
pub fn table(drifts: &[Drift]) -> (Vec<String>, Vec<Vec<String>>) {
    let mut groups: Vec<String> = Vec::new();
    for d in drifts {
        if !groups.contains(&d.group) {
            groups.push(d.group.clone());
        }
    }
    let mut head = vec!["vehicle".to_string()];
    head.extend(groups.iter().cloned());
    fn of<'a>(drifts: &'a [Drift], v: &'a str, g: &'a str) -> impl Iterator<Item = &'a Drift> {
        drifts
            .iter()
            .filter(move |d| d.vehicle == v && d.group == g)
    }
    let mut rows = Vec::new();
    let mut row = vec!["baseline: drift from release (m)".to_string()];
    for g in &groups {
        let v: Vec<f64> = of(drifts, "baseline", g)
            .map(|d| d.end[0].hypot(d.end[1]))
            .collect();
        let (m, sd) = mean_sd(&v);
        row.push(if v.len() > 1 {
            format!("{m:.1} +- {sd:.1}")
        } else {
            format!("{m:.2}")
        });
    }
    rows.push(row);
    for v in &VEHICLES[1..] {
        let Some(still) = of(drifts, v, &groups[0]).next().map(|d| d.steered) else {
            continue;
        };
        let len = still[0].hypot(still[1]);
        let dir = [still[0] / len, still[1] / len];
        let mut row = vec![format!(
            "{v}: along its still-air steering (m, share; across)"
        )];
        for g in &groups {
            let along: Vec<f64> = of(drifts, v, g)
                .map(|d| d.steered[0] * dir[0] + d.steered[1] * dir[1])
                .collect();
            let across: Vec<f64> = of(drifts, v, g)
                .map(|d| (d.steered[1] * dir[0] - d.steered[0] * dir[1]).abs())
                .collect();
            let (m, sd) = mean_sd(&along);
            let (c, _) = mean_sd(&across);
            row.push(if along.len() > 1 {
                format!("{m:.2} +- {sd:.2} ({:.0} %; {c:.2})", 100.0 * m / len)
            } else {
                format!("{m:.2} ({:.0} %; {c:.2})", 100.0 * m / len)
            });
        }
        rows.push(row);
    }
    (head, rows)
}
