//! Headline numbers of one run.

use serde::Serialize;

use crate::analysis;
use crate::propagate::Termination;
use crate::simulation::RunOutput;
use crate::trajectory::Trajectory;

/// Summary statistics of a run (SI units unless the name says otherwise).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Summary {
    /// `end-time`, `ground` or `failed`.
    pub termination: String,
    /// The failure message, if any.
    pub error: Option<String>,
    /// Final time (s).
    pub t_final_s: f64,
    /// Final state, by column name.
    pub end_state: Vec<(String, f64)>,
    /// Mean rotation rate phi_dot / 2 pi over the last half of the run (rev/s).
    pub mean_rotation_rate_rev_s: Option<f64>,
    /// Mean coning angle over the last half (deg).
    pub mean_coning_angle_deg: Option<f64>,
    /// Mean descent rate -dz/dt over the last half (m/s).
    pub descent_rate_m_s: Option<f64>,
    /// Horizontal distance from the start to the end point (m).
    pub horizontal_displacement_m: Option<f64>,
    /// Direction of that displacement, from +X towards +Y (deg).
    pub lateral_direction_deg: Option<f64>,
    /// Glide ratio: horizontal displacement over altitude lost.
    pub glide_ratio: Option<f64>,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Accepted steps.
    pub steps: u64,
    /// Wall time of the integration (s).
    pub wall_time_s: f64,
    /// samara version.
    pub samara_version: String,
}

/// A statistic of a column from a sample index on.
type ColumnStat = dyn Fn(&[f64], &[f64], usize) -> Option<f64>;

/// Index of the first sample at or after `t`.
fn first_at(t: &[f64], at: f64) -> usize {
    t.partition_point(|&x| x < at)
}

/// Time average of a column over samples from index `i0` (trapezoid rule).
fn time_mean(t: &[f64], y: &[f64], i0: usize) -> Option<f64> {
    let n = t.len();
    if n < i0 + 2 {
        return None;
    }
    let span = t[n - 1] - t[i0];
    if span <= 0.0 {
        return None;
    }
    let area: f64 = (i0..n - 1)
        .map(|i| 0.5 * (y[i] + y[i + 1]) * (t[i + 1] - t[i]))
        .sum();
    Some(area / span)
}

impl Summary {
    /// Computes the summary of a run from its samples.
    pub fn of(run: &RunOutput) -> Self {
        let tr: &Trajectory = &run.trajectory;
        let t = tr.column("t").unwrap_or(&[]);
        let t_final = t.last().copied().unwrap_or(0.0);
        let i_half = first_at(t, 0.5 * t_final);
        let over_half = |name: &str, f: &ColumnStat| tr.column(name).and_then(|y| f(t, y, i_half));
        let slope = |t: &[f64], y: &[f64], i0: usize| -> Option<f64> {
            let n = t.len();
            (n >= i0 + 2 && t[n - 1] > t[i0]).then(|| (y[n - 1] - y[i0]) / (t[n - 1] - t[i0]))
        };
        let rotation = over_half("phi", &slope).map(|w| w / std::f64::consts::TAU);
        let coning = over_half("theta", &time_mean).map(f64::to_degrees);
        let descent = over_half("z", &slope).map(|v| -v);
        let lateral = match (tr.column("x"), tr.column("y")) {
            (Some(x), Some(y)) => analysis::lateral_displacement(x, y),
            _ => None,
        };
        let glide = match (tr.column("x"), tr.column("y"), tr.column("z")) {
            (Some(x), Some(y), Some(z)) => analysis::glide_ratio(x, y, z),
            _ => None,
        };
        let (termination, error) = match &run.termination {
            Termination::EndTime => ("end-time".to_string(), None),
            Termination::Ground => ("ground".to_string(), None),
            Termination::Failed { cause, .. } => ("failed".to_string(), Some(cause.clone())),
        };
        Summary {
            termination,
            error,
            t_final_s: t_final,
            end_state: tr
                .names
                .iter()
                .zip(&run.final_row)
                .map(|(n, v)| (n.to_string(), *v))
                .collect(),
            mean_rotation_rate_rev_s: rotation,
            mean_coning_angle_deg: coning,
            descent_rate_m_s: descent,
            horizontal_displacement_m: lateral.map(|l| l.0),
            lateral_direction_deg: lateral.map(|l| l.1.to_degrees()),
            glide_ratio: glide,
            rhs_evaluations: run.rhs_evaluations,
            steps: run.steps,
            wall_time_s: run.wall_time_s,
            samara_version: env!("CARGO_PKG_VERSION").to_string(),
        }
    }
}
