//! Measurements on trajectories that the claims share.

use crate::analysis;
use crate::column::{Column, MissingColumn};
use crate::thesis::Run;
use crate::trajectory::Trajectory;

/// Net horizontal displacement (m) and its direction (rad from +x towards +y).
pub(super) fn direction(r: &Run) -> Result<(f64, f64), MissingColumn> {
    let t = r.trajectory();
    Ok(
        analysis::lateral_displacement(t.column(Column::X)?, t.column(Column::Y)?)
            .unwrap_or((0.0, 0.0)),
    )
}

/// Altitude lost by time `at` (m).
pub(super) fn fall_at(tr: &Trajectory, at: f64) -> Result<f64, MissingColumn> {
    Ok(-analysis::value_at(tr.column(Column::T)?, tr.column(Column::Z)?, at).unwrap_or(f64::NAN))
}

/// Peak-to-peak of `y` over `from <= t < to`.
pub(super) fn peak_to_peak(t: &[f64], y: &[f64], from: f64, to: f64) -> f64 {
    let (i0, i1) = (
        t.partition_point(|&s| s < from),
        t.partition_point(|&s| s < to),
    );
    let (lo, hi) = y[i0..i1]
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    hi - lo
}

/// Horizontal velocity smoothed over a window (one revolution or one precession cycle).
pub(super) struct SmoothVelocity<'a> {
    /// Sample times (s).
    pub t: &'a [f64],
    vx: Vec<f64>,
    vy: Vec<f64>,
}

impl<'a> SmoothVelocity<'a> {
    /// The horizontal velocity of `tr` smoothed over `window` seconds.
    pub fn of(tr: &'a Trajectory, window: f64) -> Result<Self, MissingColumn> {
        let t = tr.column(Column::T)?;
        Ok(Self {
            t,
            vx: analysis::moving_average(t, tr.column(Column::Vx)?, window),
            vy: analysis::moving_average(t, tr.column(Column::Vy)?, window),
        })
    }

    fn index(&self, at: f64) -> usize {
        self.t
            .partition_point(|&s| s < at)
            .min(self.t.len().saturating_sub(1))
    }

    /// Horizontal speed (m/s) at `at`.
    pub fn speed_at(&self, at: f64) -> f64 {
        let i = self.index(at);
        self.vx[i].hypot(self.vy[i])
    }

    /// Heading (rad from +x towards +y) at sample `i`.
    pub fn heading(&self, i: usize) -> f64 {
        self.vy[i].atan2(self.vx[i])
    }
}

/// Straightness of the horizontal path over `from <= t`: net distance over path length of the
/// position smoothed over `window` seconds (1 = a straight line).
pub(super) fn straightness(tr: &Trajectory, window: f64, from: f64) -> Result<f64, MissingColumn> {
    let t = tr.column(Column::T)?;
    let x = analysis::moving_average(t, tr.column(Column::X)?, window);
    let y = analysis::moving_average(t, tr.column(Column::Y)?, window);
    let i0 = t.partition_point(|&s| s < from);
    let n = t.len();
    if n < i0 + 2 {
        return Ok(f64::NAN);
    }
    let path: f64 = (i0..n - 1)
        .map(|i| (x[i + 1] - x[i]).hypot(y[i + 1] - y[i]))
        .sum();
    Ok((x[n - 1] - x[i0]).hypot(y[n - 1] - y[i0]) / path)
}

/// Spearman rank correlation of two equally long samples without ties.
pub(super) fn rank_correlation(a: &[f64], b: &[f64]) -> f64 {
    let ranks = |v: &[f64]| {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&i, &j| v[i].total_cmp(&v[j]));
        let mut r = vec![0.0; v.len()];
        for (rank, i) in idx.into_iter().enumerate() {
            r[i] = rank as f64;
        }
        r
    };
    let (ra, rb) = (ranks(a), ranks(b));
    let n = a.len() as f64;
    let d2: f64 = ra.iter().zip(&rb).map(|(x, y)| (x - y).powi(2)).sum();
    1.0 - 6.0 * d2 / (n * (n * n - 1.0))
}

/// An angle wrapped to (-180, 180] degrees.
pub(super) fn wrap_deg(a: f64) -> f64 {
    let w = (a + 180.0).rem_euclid(360.0) - 180.0;
    if w == -180.0 {
        180.0
    } else {
        w
    }
}

pub(super) fn fractions(runs: &[Run]) -> Vec<f64> {
    runs.iter()
        .map(|r| r.scenario.vehicle.moving_mass_fraction)
        .collect()
}

pub(super) fn round2(v: &[f64]) -> Vec<f64> {
    v.iter().map(|v| (v * 100.0).round() / 100.0).collect()
}

/// Net horizontal displacement of a run (m), 0 if it has no samples.
///
/// # Errors
/// A run of a formulation without lateral motion (the reduced model).
pub fn horizontal(r: &Run) -> Result<f64, MissingColumn> {
    Ok(direction(r)?.0)
}

/// Net horizontal displacement over altitude lost (NaN if no altitude was lost).
///
/// # Errors
/// A run of a formulation without lateral motion (the reduced model).
pub fn glide(r: &Run) -> Result<f64, MissingColumn> {
    let t = r.trajectory();
    Ok(analysis::glide_ratio(
        t.column(Column::X)?,
        t.column(Column::Y)?,
        t.column(Column::Z)?,
    )
    .unwrap_or(f64::NAN))
}

/// Mean radius (m) of the per-revolution ripple of Q's horizontal path over `from <= t`: the
/// distance of (x, y) from its moving average over one revolution `t_phi` (s). If Q circles
/// the centre of mass C at the offset rho_x, it is rho_x cos(theta).
///
/// # Errors
/// A trajectory without lateral motion (the reduced model).
pub fn ripple_radius(tr: &Trajectory, t_phi: f64, from: f64) -> Result<f64, MissingColumn> {
    let (t, x, y) = (
        tr.column(Column::T)?,
        tr.column(Column::X)?,
        tr.column(Column::Y)?,
    );
    let sx = analysis::moving_average(t, x, t_phi);
    let sy = analysis::moving_average(t, y, t_phi);
    let (i0, i1) = (t.partition_point(|&s| s < from), t.len());
    Ok((i0..i1)
        .map(|i| (x[i] - sx[i]).hypot(y[i] - sy[i]))
        .sum::<f64>()
        / (i1 - i0).max(1) as f64)
}
