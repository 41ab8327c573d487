//! Where each flight of the wind study ended, how (autorotating, lost autorotation, not
//! landed), and its displacement from the uncontrolled vehicle in the same air.

use crate::column::{Column, MissingColumn};
use crate::thesis::Run;

use super::air::{conditions, DESCENT_WINDOW_S, LOST_AUTOROTATION_FACTOR, VEHICLES};

/// How a flight ended, for the statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// It landed with its air-relative descent rate within [`LOST_AUTOROTATION_FACTOR`] times
    /// the uncontrolled vehicle's still-air descent rate all the way down.
    Autorotating,
    /// It landed, but fell faster than that relative to the air for [`DESCENT_WINDOW_S`] or
    /// more: its wing stopped carrying it.
    LostAutorotation,
    /// It was still aloft at [`DURATION_S`](super::DURATION_S).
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
    /// End point (m): the landing point, or where it was at [`DURATION_S`](super::DURATION_S).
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

/// The drift of every run of [`drift_study`](super::drift_study) (given in its order), each classified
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
