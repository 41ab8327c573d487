//! Post-processing of sampled trajectories (thesis chapter 4): autorotation period, precession
//! cycles of the lateral motion (Figure 4-5), trajectory speed, glide ratio, lateral
//! displacement, and phi at a given time for choosing trigger times (Tables 4-5, 4-6).
//!
//! All functions take uniformly or non-uniformly sampled columns (`t` increasing).

use std::f64::consts::TAU;

use crate::kinematics::unwrap_angle;

/// Linear interpolation of `y(t)` at `at`; None outside the samples.
pub fn value_at(t: &[f64], y: &[f64], at: f64) -> Option<f64> {
    if t.is_empty() || at < t[0] || at > *t.last()? {
        return None;
    }
    let i = t.partition_point(|&x| x < at);
    if i == 0 {
        return Some(y[0]);
    }
    let f = (at - t[i - 1]) / (t[i] - t[i - 1]);
    Some(y[i - 1] + f * (y[i] - y[i - 1]))
}

/// The samples with `from <= t <= to` (indices i0..i1).
fn window(t: &[f64], from: f64, to: f64) -> (usize, usize) {
    (
        t.partition_point(|&x| x < from),
        t.partition_point(|&x| x <= to),
    )
}

/// Time average of `y` over the samples with `from <= t <= to` (trapezoid rule); None with
/// fewer than two samples there. The one window mean of samara's summaries and claims.
pub fn window_mean(t: &[f64], y: &[f64], from: f64, to: f64) -> Option<f64> {
    let (i0, i1) = window(t, from, to);
    if i1 < i0 + 2 || t[i1 - 1] <= t[i0] {
        return None;
    }
    let area: f64 = (i0..i1 - 1)
        .map(|i| 0.5 * (y[i] + y[i + 1]) * (t[i + 1] - t[i]))
        .sum();
    Some(area / (t[i1 - 1] - t[i0]))
}

/// Time average of `y` over exactly [from, to] (trapezoid rule over the samples, `y` linearly
/// interpolated at `from` and `to`); None unless `t[0] <= from < to <= t[last]`. The window
/// of a flight's summary over its steps, whose times do not fall on the window's ends.
pub fn interval_mean(t: &[f64], y: &[f64], from: f64, to: f64) -> Option<f64> {
    let (first, last) = (*t.first()?, *t.last()?);
    if !(first <= from && from < to && to <= last) {
        return None;
    }
    let (ya, yb) = (value_at(t, y, from)?, value_at(t, y, to)?);
    // samples strictly inside the window, between the two interpolated ends
    let (i0, i1) = (
        t.partition_point(|&x| x <= from),
        t.partition_point(|&x| x < to),
    );
    let (mut area, mut tp, mut yp) = (0.0, from, ya);
    for i in i0..i1 {
        area += 0.5 * (yp + y[i]) * (t[i] - tp);
        (tp, yp) = (t[i], y[i]);
    }
    area += 0.5 * (yp + yb) * (to - tp);
    Some(area / (to - from))
}

/// Mean rate of change of `y` over the samples with `from <= t <= to`: (last - first) over the
/// time between them; None with fewer than two samples there.
pub fn window_slope(t: &[f64], y: &[f64], from: f64, to: f64) -> Option<f64> {
    let (i0, i1) = window(t, from, to);
    (i1 >= i0 + 2 && t[i1 - 1] > t[i0]).then(|| (y[i1 - 1] - y[i0]) / (t[i1 - 1] - t[i0]))
}

/// The first time at or after `after` where `y(t)` reaches `level` (rising or falling),
/// by linear interpolation; used to find when phi reaches a given revolution.
pub fn time_of_level(t: &[f64], y: &[f64], level: f64, after: f64) -> Option<f64> {
    let start = t.partition_point(|&x| x < after).max(1);
    (start..t.len()).find_map(|i| {
        let (a, b) = (y[i - 1] - level, y[i] - level);
        (a == 0.0 || a * b < 0.0 || b == 0.0).then(|| {
            if b == a {
                t[i]
            } else {
                t[i - 1] + (t[i] - t[i - 1]) * (-a / (b - a))
            }
        })
    })
}

/// Mean autorotation period T_phi (s) over [t_from, t_to]: 2 pi over the mean of phi_dot.
pub fn rotation_period(t: &[f64], phi: &[f64], t_from: f64, t_to: f64) -> Option<f64> {
    let a = value_at(t, phi, t_from)?;
    let b = value_at(t, phi, t_to)?;
    let rate = (b - a) / (t_to - t_from);
    (rate.abs() > 0.0).then(|| TAU / rate.abs())
}

/// Centred moving average over `window` seconds (a boxcar; shorter near the ends).
pub fn moving_average(t: &[f64], y: &[f64], window: f64) -> Vec<f64> {
    let n = t.len();
    let mut prefix = vec![0.0; n + 1];
    for i in 0..n {
        prefix[i + 1] = prefix[i] + y[i];
    }
    let half = 0.5 * window;
    let mut out = Vec::with_capacity(n);
    let (mut lo, mut hi) = (0usize, 0usize);
    for i in 0..n {
        while t[lo] < t[i] - half {
            lo += 1;
        }
        while hi < n && t[hi] <= t[i] + half {
            hi += 1;
        }
        out.push((prefix[hi] - prefix[lo]) / (hi - lo) as f64);
    }
    out
}

/// Precession cycles of the lateral trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Precession {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Cumulative number of precession cycles at each sample (heading turns of the smoothed
    /// horizontal velocity / 2 pi, signed by the sense of the precession).
    pub cycles: Vec<f64>,
    /// Mean period T_P (s) from a straight-line fit of the cycle count.
    pub period: Option<f64>,
    /// Times at which each whole cycle completes (s).
    pub cycle_ends: Vec<f64>,
    /// Centre (mean x, y) of each whole cycle (m).
    pub centres: Vec<[f64; 2]>,
    /// Distance between consecutive cycle centres (m), one shorter than `centres`.
    pub centre_steps: Vec<f64>,
}

/// Analyses the precession cycle: the heading of the horizontal velocity, smoothed over one
/// autorotation period `smooth_window` (s) to remove the per-revolution ripple, turns once per
/// precession cycle.
pub fn precession(
    t: &[f64],
    x: &[f64],
    y: &[f64],
    vx: &[f64],
    vy: &[f64],
    smooth_window: f64,
) -> Precession {
    let sx = moving_average(t, vx, smooth_window);
    let sy = moving_average(t, vy, smooth_window);
    let mut heading = Vec::with_capacity(t.len());
    let mut prev = 0.0;
    for i in 0..t.len() {
        let h = unwrap_angle(prev, sy[i].atan2(sx[i]));
        heading.push(h);
        prev = h;
    }
    let h0 = heading.first().copied().unwrap_or(0.0);
    let cycles: Vec<f64> = heading.iter().map(|h| (h - h0) / TAU).collect();
    let sense = if cycles.last().copied().unwrap_or(0.0) < 0.0 {
        -1.0
    } else {
        1.0
    };
    let cycles: Vec<f64> = cycles.iter().map(|c| sense * c).collect();
    let period = {
        // least-squares slope of cycles against time over the second half of the record
        let n = t.len();
        let i0 = n / 2;
        let m = (n - i0) as f64;
        if n - i0 >= 3 {
            let mt = t[i0..].iter().sum::<f64>() / m;
            let mc = cycles[i0..].iter().sum::<f64>() / m;
            let num: f64 = t[i0..]
                .iter()
                .zip(&cycles[i0..])
                .map(|(a, b)| (a - mt) * (b - mc))
                .sum();
            let den: f64 = t[i0..].iter().map(|a| (a - mt).powi(2)).sum();
            let slope = num / den;
            (slope > 0.0).then(|| 1.0 / slope)
        } else {
            None
        }
    };
    let mut cycle_ends = Vec::new();
    let mut centres = Vec::new();
    let mut start = 0usize;
    let mut k = 1.0;
    for i in 1..t.len() {
        if cycles[i] >= k {
            cycle_ends.push(t[i]);
            let n = (i - start + 1) as f64;
            let cx = x[start..=i].iter().sum::<f64>() / n;
            let cy = y[start..=i].iter().sum::<f64>() / n;
            centres.push([cx, cy]);
            start = i;
            k += 1.0;
        }
    }
    let centre_steps = centres
        .windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .collect();
    Precession {
        t: t.to_vec(),
        cycles,
        period,
        cycle_ends,
        centres,
        centre_steps,
    }
}

/// Mean radius (m) of the precession over [t_from, t_to]: the mean distance of the
/// position, smoothed over `smooth_window` seconds (one autorotation period), from its centroid
/// over that interval.
pub fn precession_radius(
    t: &[f64],
    x: &[f64],
    y: &[f64],
    smooth_window: f64,
    t_from: f64,
    t_to: f64,
) -> Option<f64> {
    let (i0, i1) = (
        t.partition_point(|&s| s < t_from),
        t.partition_point(|&s| s <= t_to),
    );
    if i1 < i0 + 2 {
        return None;
    }
    let sx = moving_average(t, x, smooth_window);
    let sy = moving_average(t, y, smooth_window);
    let n = (i1 - i0) as f64;
    let cx = sx[i0..i1].iter().sum::<f64>() / n;
    let cy = sy[i0..i1].iter().sum::<f64>() / n;
    Some(
        (i0..i1)
            .map(|i| (sx[i] - cx).hypot(sy[i] - cy))
            .sum::<f64>()
            / n,
    )
}

/// Trajectory speed (m/s): the magnitude of the velocity averaged over `smooth_window`
/// seconds (one autorotation period removes the per-revolution ripple of the seed centre).
pub fn trajectory_speed(
    t: &[f64],
    vx: &[f64],
    vy: &[f64],
    vz: &[f64],
    smooth_window: f64,
) -> Vec<f64> {
    let (sx, sy, sz) = (
        moving_average(t, vx, smooth_window),
        moving_average(t, vy, smooth_window),
        moving_average(t, vz, smooth_window),
    );
    (0..t.len())
        .map(|i| (sx[i] * sx[i] + sy[i] * sy[i] + sz[i] * sz[i]).sqrt())
        .collect()
}

/// Net lateral displacement from the first to the last sample: (distance in m, direction in
/// rad measured from +X towards +Y).
pub fn lateral_displacement(x: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    let (x0, y0, x1, y1) = (*x.first()?, *y.first()?, *x.last()?, *y.last()?);
    let (dx, dy) = (x1 - x0, y1 - y0);
    Some((dx.hypot(dy), dy.atan2(dx)))
}

/// Glide ratio: net horizontal displacement over altitude lost between the first and last
/// samples.
pub fn glide_ratio(x: &[f64], y: &[f64], z: &[f64]) -> Option<f64> {
    let (d, _) = lateral_displacement(x, y)?;
    let drop = z.first()? - z.last()?;
    (drop > 0.0).then(|| d / drop)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, dt: f64) -> Vec<f64> {
        (0..n).map(|i| i as f64 * dt).collect()
    }

    #[test]
    fn the_interval_mean_is_exact_for_a_line_on_uneven_samples_and_any_window() {
        // trapezoids are exact for a linear y, whatever the sample times and window ends
        let t = [0.0, 0.3, 0.35, 1.1, 2.0, 2.05, 3.7];
        let y: Vec<f64> = t.iter().map(|&s| 2.0 - 3.0 * s).collect();
        for (a, b) in [
            (0.0, 3.7),
            (0.1, 0.2),
            (0.31, 2.02),
            (1.1, 2.0),
            (1.85, 3.7),
        ] {
            let want = 2.0 - 3.0 * 0.5 * (a + b);
            let got = interval_mean(&t, &y, a, b).unwrap();
            assert!(
                (got - want).abs() < 1e-14,
                "[{a}, {b}]: {got} against {want}"
            );
        }
        assert_eq!(interval_mean(&t, &y, 1.0, 1.0), None);
        assert_eq!(interval_mean(&t, &y, -0.1, 1.0), None);
        assert_eq!(interval_mean(&t, &y, 1.0, 3.8), None);
        // a sine over whole periods averages to zero, to the trapezoid's error
        let t = grid(4001, 0.001);
        let y: Vec<f64> = t.iter().map(|&s| (TAU * 5.0 * s).sin()).collect();
        assert!(interval_mean(&t, &y, 0.0505, 3.0505).unwrap().abs() < 1e-6);
    }

    #[test]
    fn phi_at_time_and_time_of_level_invert_each_other() {
        let t = grid(2001, 0.001);
        let phi: Vec<f64> = t
            .iter()
            .map(|&s| 75.0 * s + 0.3 * (5.0 * s).sin())
            .collect();
        let at = value_at(&t, &phi, 1.2345).unwrap();
        let want = 75.0 * 1.2345 + 0.3 * (5.0f64 * 1.2345).sin();
        assert!((at - want).abs() < 1e-5);
        let back = time_of_level(&t, &phi, at, 0.0).unwrap();
        assert!((back - 1.2345).abs() < 1e-7);
        assert_eq!(value_at(&t, &phi, 3.0), None);
    }

    #[test]
    fn rotation_period_of_a_steady_spin() {
        let t = grid(10001, 0.001);
        let phi: Vec<f64> = t.iter().map(|&s| TAU * 12.0 * s).collect();
        let p = rotation_period(&t, &phi, 2.0, 9.0).unwrap();
        assert!((p - 1.0 / 12.0).abs() < 1e-12);
    }

    #[test]
    fn precession_of_a_rippled_circle_has_the_right_period_centres_and_speed() {
        // A slow circle (period 2.36 s, radius 0.5 m) drifting at 0.05 m/s in x, with a fast
        // 12-Hz ripple of radius 5 mm on top, as the seed centre traces it.
        let (tp, rad, fr, rr, drift) = (2.36, 0.5, 12.0, 0.005, 0.05);
        let t = grid(20001, 0.001);
        let w = TAU / tp;
        let wr = TAU * fr;
        let x: Vec<f64> = t
            .iter()
            .map(|&s| drift * s + rad * (w * s).cos() + rr * (wr * s).cos())
            .collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&s| rad * (w * s).sin() + rr * (wr * s).sin())
            .collect();
        let vx: Vec<f64> = t
            .iter()
            .map(|&s| drift - rad * w * (w * s).sin() - rr * wr * (wr * s).sin())
            .collect();
        let vy: Vec<f64> = t
            .iter()
            .map(|&s| rad * w * (w * s).cos() + rr * wr * (wr * s).cos())
            .collect();
        let p = precession(&t, &x, &y, &vx, &vy, 1.0 / fr);
        let period = p.period.unwrap();
        assert!((period - tp).abs() < 0.01, "T_P = {period}");
        assert_eq!(p.cycle_ends.len(), (20.0 / tp) as usize);
        // centres step by drift * T_P each cycle (the first cycle is shortened by the
        // smoothing window at the start of the record)
        for d in &p.centre_steps[1..] {
            assert!((d - drift * tp).abs() < 0.002, "centre step {d}");
        }
        let vz = vec![-0.8; t.len()];
        let speed = trajectory_speed(&t, &vx, &vy, &vz, 1.0 / fr);
        // with the ripple smoothed away, |v| lies between sqrt((r w -+ drift)^2 + 0.8^2)
        let (lo, hi) = (
            ((rad * w - drift).powi(2) + 0.64).sqrt(),
            ((rad * w + drift).powi(2) + 0.64).sqrt(),
        );
        for v in &speed[1000..19000] {
            assert!(*v > lo - 0.01 && *v < hi + 0.01, "{v} not in [{lo}, {hi}]");
        }
    }

    #[test]
    fn precession_radius_of_a_rippled_circle() {
        let t = grid(20001, 0.001);
        let w = TAU / 2.36;
        let x: Vec<f64> = t
            .iter()
            .map(|&s| 0.3 * (w * s).cos() + 0.004 * (TAU * 12.0 * s).cos())
            .collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&s| 0.3 * (w * s).sin() + 0.004 * (TAU * 12.0 * s).sin())
            .collect();
        // 4 whole cycles from 5 s: the centroid is the centre and the radius 0.3 m (the
        // smoothing over 1/12 s shrinks it by a factor sinc(w/24) ~ 0.99999)
        let r = precession_radius(&t, &x, &y, 1.0 / 12.0, 5.0, 5.0 + 4.0 * 2.36).unwrap();
        assert!((r - 0.3).abs() < 1e-3, "{r}");
    }

    #[test]
    fn displacement_direction_and_glide_ratio() {
        let x = [0.0, 1.0, 3.0];
        let y = [0.0, 2.0, 4.0];
        let z = [0.0, -5.0, -10.0];
        let (d, dir) = lateral_displacement(&x, &y).unwrap();
        assert!((d - 5.0).abs() < 1e-15);
        assert!((dir - (4.0f64).atan2(3.0)).abs() < 1e-15);
        assert!((glide_ratio(&x, &y, &z).unwrap() - 0.5).abs() < 1e-15);
        assert_eq!(glide_ratio(&x, &y, &[0.0, 0.0, 0.0]), None);
    }

    #[test]
    fn moving_average_of_a_sine_over_its_period_is_zero() {
        let t = grid(5001, 0.001);
        let y: Vec<f64> = t.iter().map(|&s| (TAU * 10.0 * s).sin() + 2.0).collect();
        let m = moving_average(&t, &y, 0.1);
        for v in &m[200..4800] {
            assert!((v - 2.0).abs() < 0.02, "{v}");
        }
    }
}
