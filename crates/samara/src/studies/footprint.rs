//! Landing-footprint statistics of many drops: where the impact points fall, how widely, and
//! how sure we are of it.
//!
//! [`footprint`] reduces impact points (m, horizontal plane) to the mean point of impact, the
//! sample covariance, empirical circular-error radii (CEP50, R95) about the mean and about a
//! target, and bivariate-normal probability ellipses from the covariance. [`bootstrap`] puts
//! percentile confidence intervals on those numbers, [`cep50_convergence`] shows how CEP50
//! settles as drops accumulate, and [`histogram2d`] bins the points for a density figure.
//!
//! Definitions:
//!
//! - **Empirical radii.** CEP50 and R95 are the 50th and 95th percentiles of the radial miss
//!   distances `r_i = |p_i - c|` (c the mean or the target), by linear interpolation between
//!   order statistics (Hyndman and Fan type 7, NumPy's default): with the distances sorted
//!   `r_(0) <= ... <= r_(n-1)`, `h = (n - 1) p`, the percentile is
//!   `r_(floor h) + (h - floor h) (r_(floor h + 1) - r_(floor h))`. They assume no
//!   distribution.
//! - **Probability ellipses.** From the eigen-decomposition of the sample covariance (closed
//!   form for 2 x 2), the ellipse holding probability `p` of a bivariate normal with that
//!   covariance has semi-axes `k sqrt(lambda)` with `k = sqrt(-2 ln(1 - p))`: 1.1774 for 50 %,
//!   2.4477 for 95 % (not 2 sigma, which holds 86.5 %). They assume normality; compare them
//!   with the empirical radii to see whether that holds.
//!
//! Non-finite points are refused (None or an empty result), never silently dropped, except
//! by [`histogram2d`], which cannot place them and says how many it skipped.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// `k = sqrt(-2 ln(1 - p))`: the Mahalanobis radius of the bivariate-normal ellipse holding
/// probability `p` (1.1774 for 0.5, 2.4477 for 0.95). NaN outside `0 <= p < 1`.
pub fn ellipse_scale(p: f64) -> f64 {
    if !(0.0..1.0).contains(&p) {
        return f64::NAN;
    }
    (-2.0 * (-p).ln_1p()).sqrt()
}

/// An ellipse: centre, semi-axes (major first) and the major axis's angle from +x towards +y
/// (rad, in (-pi/2, pi/2]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Ellipse {
    /// Centre (m).
    pub centre: [f64; 2],
    /// Semi-axes (m), major first; both >= 0.
    pub semi_axes: [f64; 2],
    /// Angle of the major axis from +x towards +y (rad), in (-pi/2, pi/2]; 0 for a circle.
    pub angle_rad: f64,
}

impl Ellipse {
    /// The probability-`p` ellipse of a bivariate normal with this `centre` and `covariance`
    /// (symmetric; the off-diagonal mean is used): eigen-decomposition in closed form,
    /// semi-axes `ellipse_scale(p) sqrt(lambda)`. A tiny negative eigenvalue from rounding
    /// (collinear points) is clamped to 0.
    pub fn from_covariance(centre: [f64; 2], covariance: [[f64; 2]; 2], p: f64) -> Ellipse {
        let (lambda, angle_rad) = eigen_sym2(covariance);
        let k = ellipse_scale(p);
        Ellipse {
            centre,
            semi_axes: [k * lambda[0].sqrt(), k * lambda[1].sqrt()],
            angle_rad,
        }
    }

    /// `n` points on the outline for plotting, counter-clockwise from the positive end of the
    /// major axis, the first repeated as the last so the line closes (n >= 2; one point for
    /// n = 1, none for 0).
    pub fn points(&self, n: usize) -> Vec<(f64, f64)> {
        let (s, c) = self.angle_rad.sin_cos();
        let [a, b] = self.semi_axes;
        let step = if n > 1 { TAU / (n - 1) as f64 } else { 0.0 };
        (0..n)
            .map(|i| {
                let (st, ct) = (i as f64 * step).sin_cos();
                let (u, v) = (a * ct, b * st);
                (
                    self.centre[0] + u * c - v * s,
                    self.centre[1] + u * s + v * c,
                )
            })
            .collect()
    }

    /// Whether `p` lies inside or on the ellipse. A degenerate ellipse (a zero semi-axis) is
    /// its segment (or its centre).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        let (s, c) = self.angle_rad.sin_cos();
        let (dx, dy) = (p[0] - self.centre[0], p[1] - self.centre[1]);
        let u = dx * c + dy * s;
        let v = -dx * s + dy * c;
        let [a, b] = self.semi_axes;
        if b == 0.0 {
            return v == 0.0 && u.abs() <= a;
        }
        (u / a).powi(2) + (v / b).powi(2) <= 1.0
    }
}

/// Eigenvalues (descending, the smaller clamped at 0) and the major eigenvector's angle in
/// (-pi/2, pi/2] of a symmetric 2 x 2 matrix.
fn eigen_sym2(m: [[f64; 2]; 2]) -> ([f64; 2], f64) {
    let (a, c) = (m[0][0], m[1][1]);
    let b = 0.5 * (m[0][1] + m[1][0]);
    let half_sum = 0.5 * (a + c);
    let radius = (0.5 * (a - c)).hypot(b);
    let l1 = (half_sum + radius).max(0.0);
    let l2 = (half_sum - radius).max(0.0);
    // tan(2 theta) = 2b / (a - c); atan2 picks the major axis. 0 for an isotropic matrix.
    let mut angle = 0.5 * (2.0 * b).atan2(a - c);
    if angle <= -FRAC_PI_2 {
        angle += PI;
    }
    ([l1, l2], angle)
}

/// Footprint statistics of impact points (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Footprint {
    /// Points used.
    pub n: usize,
    /// Runs that ended abnormally (given by the caller); not among the points.
    pub abnormal: usize,
    /// `abnormal / (n + abnormal)`.
    pub abnormal_fraction: f64,
    /// Mean point of impact (m).
    pub mean: [f64; 2],
    /// Sample covariance (divisor n - 1, m^2).
    pub covariance: [[f64; 2]; 2],
    /// Empirical radius about the mean holding 50 % of the points (m; type-7 percentile).
    pub cep50_about_mean: f64,
    /// Empirical radius about the mean holding 95 % of the points (m; type-7 percentile).
    pub r95_about_mean: f64,
    /// Empirical radius about the target holding 50 % of the points (m; type-7 percentile).
    pub cep50_about_target: f64,
    /// Empirical radius about the target holding 95 % of the points (m; type-7 percentile).
    pub r95_about_target: f64,
    /// Bivariate-normal 50 % ellipse from the covariance, about the mean (k = 1.1774).
    pub ellipse50: Ellipse,
    /// Bivariate-normal 95 % ellipse from the covariance, about the mean (k = 2.4477).
    pub ellipse95: Ellipse,
    /// The target the `*_about_target` radii are measured from (m).
    pub target: [f64; 2],
}

/// The statistics one bootstrap replicate needs (shared with [`footprint`] so both agree
/// to the bit).
struct Core {
    mean: [f64; 2],
    covariance: [[f64; 2]; 2],
    cep50_about_mean: f64,
    r95_about_mean: f64,
    cep50_about_target: f64,
    r95_about_target: f64,
}

fn mean_of(points: &[[f64; 2]]) -> [f64; 2] {
    let (mut sx, mut sy) = (0.0, 0.0);
    for p in points {
        sx += p[0];
        sy += p[1];
    }
    let n = points.len() as f64;
    [sx / n, sy / n]
}

/// Fills `radii` with the distances of `points` from `c`, sorted ascending.
fn sorted_radii(points: &[[f64; 2]], c: [f64; 2], radii: &mut Vec<f64>) {
    radii.clear();
    radii.extend(points.iter().map(|p| (p[0] - c[0]).hypot(p[1] - c[1])));
    radii.sort_unstable_by(f64::total_cmp);
}

/// Type-7 percentile (linear interpolation between order statistics) of ascending `sorted`
/// (non-empty), `p` in [0, 1].
pub fn percentile_sorted(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Points >= 2, all finite (checked by the callers).
fn core(
    points: &[[f64; 2]],
    target: [f64; 2],
    radii_mean: &mut Vec<f64>,
    radii_target: &mut Vec<f64>,
) -> Core {
    let mean = mean_of(points);
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in points {
        let (dx, dy) = (p[0] - mean[0], p[1] - mean[1]);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    let d = (points.len() - 1) as f64;
    let covariance = [[sxx / d, sxy / d], [sxy / d, syy / d]];
    sorted_radii(points, mean, radii_mean);
    sorted_radii(points, target, radii_target);
    Core {
        mean,
        covariance,
        cep50_about_mean: percentile_sorted(radii_mean, 0.5),
        r95_about_mean: percentile_sorted(radii_mean, 0.95),
        cep50_about_target: percentile_sorted(radii_target, 0.5),
        r95_about_target: percentile_sorted(radii_target, 0.95),
    }
}

fn all_finite(points: &[[f64; 2]]) -> bool {
    points.iter().all(|p| p[0].is_finite() && p[1].is_finite())
}

/// Footprint statistics of `points` (impact positions, m) about their mean and about
/// `target`; `abnormal` counts runs that ended abnormally and are not among the points (only
/// reported, as a count and a fraction of all runs). None for fewer than 2 points, a
/// non-finite point or a non-finite target.
pub fn footprint(points: &[[f64; 2]], target: [f64; 2], abnormal: usize) -> Option<Footprint> {
    if points.len() < 2 || !all_finite(points) || !all_finite(&[target]) {
        return None;
    }
    let (mut rm, mut rt) = (Vec::new(), Vec::new());
    let c = core(points, target, &mut rm, &mut rt);
    let n = points.len();
    Some(Footprint {
        n,
        abnormal,
        abnormal_fraction: abnormal as f64 / (n + abnormal) as f64,
        mean: c.mean,
        covariance: c.covariance,
        cep50_about_mean: c.cep50_about_mean,
        r95_about_mean: c.r95_about_mean,
        cep50_about_target: c.cep50_about_target,
        r95_about_target: c.r95_about_target,
        ellipse50: Ellipse::from_covariance(c.mean, c.covariance, 0.5),
        ellipse95: Ellipse::from_covariance(c.mean, c.covariance, 0.95),
        target,
    })
}

/// A statistic with a bootstrap percentile confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// The statistic of the full sample.
    pub estimate: f64,
    /// Lower bound: the `(1 - level) / 2` percentile of the bootstrap replicates.
    pub low: f64,
    /// Upper bound: the `(1 + level) / 2` percentile of the bootstrap replicates.
    pub high: f64,
    /// Confidence level, e.g. 0.95.
    pub level: f64,
}

impl Interval {
    /// Whether `x` lies in `[low, high]`.
    pub fn contains(&self, x: f64) -> bool {
        self.low <= x && x <= self.high
    }

    /// `high - low`.
    pub fn width(&self) -> f64 {
        self.high - self.low
    }
}

/// Bootstrap intervals of the main [`Footprint`] statistics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FootprintIntervals {
    /// Mean point of impact, x (m).
    pub mean_x: Interval,
    /// Mean point of impact, y (m).
    pub mean_y: Interval,
    /// CEP50 about the mean (m).
    pub cep50_about_mean: Interval,
    /// R95 about the mean (m).
    pub r95_about_mean: Interval,
    /// CEP50 about the target (m).
    pub cep50_about_target: Interval,
    /// R95 about the target (m).
    pub r95_about_target: Interval,
    /// Semi-major axis of the 95 % ellipse (m).
    pub semi_major95: Interval,
    /// Semi-minor axis of the 95 % ellipse (m).
    pub semi_minor95: Interval,
    /// Bootstrap resamples drawn.
    pub resamples: usize,
}

/// Uniform index in `0..n` from 64 random bits (multiply-shift; bias below n / 2^64).
fn index(rng: &mut ChaCha8Rng, n: usize) -> usize {
    ((rng.next_u64() as u128 * n as u128) >> 64) as usize
}

/// Percentile bootstrap: resample the points with replacement `resamples` times (indices from
/// `ChaCha8Rng::seed_from_u64(seed)`, so the same call gives the same intervals), recompute
/// the statistics of each resample, and take the `(1 -/+ level) / 2` percentiles (type 7) of
/// each statistic's replicates. Estimates are [`footprint`]'s. None for fewer than 2 points,
/// non-finite input, `resamples < 2` or `level` outside (0, 1).
///
/// Percentile intervals of radii of a tiny sample are poor (a resample of n points has only
/// about 0.63 n distinct ones); use hundreds of points and >= 1000 resamples for 95 %.
pub fn bootstrap(
    points: &[[f64; 2]],
    target: [f64; 2],
    resamples: usize,
    level: f64,
    seed: u64,
) -> Option<FootprintIntervals> {
    if resamples < 2 || !(level > 0.0 && level < 1.0) {
        return None;
    }
    let full = footprint(points, target, 0)?;
    let n = points.len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut sample = Vec::with_capacity(n);
    let (mut rm, mut rt) = (Vec::with_capacity(n), Vec::with_capacity(n));
    // replicates[s][r]: statistic s of resample r.
    let mut replicates: [Vec<f64>; 8] = std::array::from_fn(|_| Vec::with_capacity(resamples));
    let k95 = ellipse_scale(0.95);
    for _ in 0..resamples {
        sample.clear();
        sample.extend((0..n).map(|_| points[index(&mut rng, n)]));
        let c = core(&sample, target, &mut rm, &mut rt);
        let (lambda, _) = eigen_sym2(c.covariance);
        let stats = [
            c.mean[0],
            c.mean[1],
            c.cep50_about_mean,
            c.r95_about_mean,
            c.cep50_about_target,
            c.r95_about_target,
            k95 * lambda[0].sqrt(),
            k95 * lambda[1].sqrt(),
        ];
        for (r, s) in replicates.iter_mut().zip(stats) {
            r.push(s);
        }
    }
    let (p_lo, p_hi) = (0.5 * (1.0 - level), 0.5 * (1.0 + level));
    let mut interval = |s: usize, estimate: f64| {
        let r = &mut replicates[s];
        r.sort_unstable_by(f64::total_cmp);
        Interval {
            estimate,
            low: percentile_sorted(r, p_lo),
            high: percentile_sorted(r, p_hi),
            level,
        }
    };
    Some(FootprintIntervals {
        mean_x: interval(0, full.mean[0]),
        mean_y: interval(1, full.mean[1]),
        cep50_about_mean: interval(2, full.cep50_about_mean),
        r95_about_mean: interval(3, full.r95_about_mean),
        cep50_about_target: interval(4, full.cep50_about_target),
        r95_about_target: interval(5, full.r95_about_target),
        semi_major95: interval(6, full.ellipse95.semi_axes[0]),
        semi_minor95: interval(7, full.ellipse95.semi_axes[1]),
        resamples,
    })
}

/// The sample counts of [`cep50_convergence`]: `steps` counts log-spaced from 2 to `len`
/// (rounded, duplicates removed, so possibly fewer), ending at `len`. Empty for `len < 2` or
/// `steps == 0`; `[len]` for `steps == 1`.
pub fn convergence_counts(len: usize, steps: usize) -> Vec<usize> {
    if len < 2 || steps == 0 {
        return Vec::new();
    }
    if steps == 1 {
        return vec![len];
    }
    let ratio = (len as f64 / 2.0).ln();
    let mut counts: Vec<usize> = Vec::with_capacity(steps);
    for i in 0..steps {
        let c = if i + 1 == steps {
            len
        } else {
            ((2.0 * (ratio * i as f64 / (steps - 1) as f64).exp()).round() as usize).clamp(2, len)
        };
        if counts.last() != Some(&c) {
            counts.push(c);
        }
    }
    counts
}

/// CEP50 about the mean of the first n points, for the n of
/// [`convergence_counts`]`(points.len(), steps)` (for a convergence figure); the last entry
/// is [`footprint`]'s `cep50_about_mean`, to the bit. Empty for non-finite points.
pub fn cep50_convergence(points: &[[f64; 2]], steps: usize) -> Vec<(usize, f64)> {
    if !all_finite(points) {
        return Vec::new();
    }
    let mut radii = Vec::with_capacity(points.len());
    convergence_counts(points.len(), steps)
        .into_iter()
        .map(|n| {
            let head = &points[..n];
            sorted_radii(head, mean_of(head), &mut radii);
            (n, percentile_sorted(&radii, 0.5))
        })
        .collect()
}

/// A 2-D histogram of points on a regular grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Histogram2d {
    /// Left edge of the grid (m).
    pub x0: f64,
    /// Right edge of the grid (m).
    pub x1: f64,
    /// Lower edge of the grid (m).
    pub y0: f64,
    /// Upper edge of the grid (m).
    pub y1: f64,
    /// Bins along x.
    pub nx: usize,
    /// Bins along y.
    pub ny: usize,
    /// Counts, row-major: bin (ix, iy) is `counts[iy * nx + ix]`, ix along x from `x0`, iy
    /// along y from `y0`.
    pub counts: Vec<usize>,
    /// Points not counted: non-finite, or outside the box of [`histogram2d_over`].
    pub skipped: usize,
}

impl Histogram2d {
    /// The count of bin (ix, iy).
    pub fn count(&self, ix: usize, iy: usize) -> usize {
        self.counts[iy * self.nx + ix]
    }

    /// Bin width along x and y (m).
    pub fn bin_size(&self) -> [f64; 2] {
        [
            (self.x1 - self.x0) / self.nx as f64,
            (self.y1 - self.y0) / self.ny as f64,
        ]
    }
}

/// Relative padding of [`histogram2d`]'s box on each side, and the absolute one for a zero span.
const PAD: f64 = 0.05;
const PAD_ZERO_SPAN_M: f64 = 0.5;

/// A 2-D histogram: counts on an `nx` x `ny` grid over the points' bounding box padded by 5 %
/// of its span on each side (0.5 m for a zero span), with the box. Non-finite points are
/// skipped (and counted in `skipped`); `nx`, `ny` below 1 are taken as 1. With no finite
/// points the box is [-0.5, 0.5]^2.
pub fn histogram2d(points: &[[f64; 2]], nx: usize, ny: usize) -> Histogram2d {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in points
        .iter()
        .filter(|p| p[0].is_finite() && p[1].is_finite())
    {
        for a in 0..2 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    for a in 0..2 {
        if lo[a] > hi[a] {
            (lo[a], hi[a]) = (0.0, 0.0);
        }
        let span = hi[a] - lo[a];
        let pad = if span > 0.0 {
            PAD * span
        } else {
            PAD_ZERO_SPAN_M
        };
        lo[a] -= pad;
        hi[a] += pad;
    }
    histogram2d_over(points, [lo[0], hi[0]], [lo[1], hi[1]], nx, ny)
}

/// A 2-D histogram over a given box `x = [x0, x1]`, `y = [y0, y1]` (x0 < x1, y0 < y1, else
/// every point is skipped): bins are half-open `[lo, hi)` except the last along each axis,
/// which is closed, so a point on an edge of the box is counted exactly once. Points outside
/// the box or non-finite are skipped (counted in `skipped`); `nx`, `ny` below 1 are taken as 1.
pub fn histogram2d_over(
    points: &[[f64; 2]],
    x: [f64; 2],
    y: [f64; 2],
    nx: usize,
    ny: usize,
) -> Histogram2d {
    let (nx, ny) = (nx.max(1), ny.max(1));
    let mut h = Histogram2d {
        x0: x[0],
        x1: x[1],
        y0: y[0],
        y1: y[1],
        nx,
        ny,
        counts: vec![0; nx * ny],
        skipped: 0,
    };
    let bin = |v: f64, lo: f64, hi: f64, n: usize| -> Option<usize> {
        // Written to be false for NaN as well as outside the box.
        if !(lo < hi && v >= lo && v <= hi) {
            return None;
        }
        Some((((v - lo) / (hi - lo) * n as f64) as usize).min(n - 1))
    };
    for p in points {
        match (bin(p[0], x[0], x[1], nx), bin(p[1], y[0], y[1], ny)) {
            (Some(ix), Some(iy)) => h.counts[iy * nx + ix] += 1,
            _ => h.skipped += 1,
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Standard normals by Box-Muller from ChaCha8.
    struct Normal {
        rng: ChaCha8Rng,
        spare: Option<f64>,
    }

    impl Normal {
        fn new(seed: u64) -> Normal {
            Normal {
                rng: ChaCha8Rng::seed_from_u64(seed),
                spare: None,
            }
        }

        fn uniform(&mut self) -> f64 {
            // (0, 1]: safe for ln.
            ((self.rng.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
        }

        fn sample(&mut self) -> f64 {
            if let Some(z) = self.spare.take() {
                return z;
            }
            let r = (-2.0 * self.uniform().ln()).sqrt();
            let (s, c) = (TAU * self.uniform()).sin_cos();
            self.spare = Some(r * s);
            r * c
        }

        /// n points of a bivariate normal with mean `m`, sds `sd`, correlation `rho`.
        fn points(&mut self, n: usize, m: [f64; 2], sd: [f64; 2], rho: f64) -> Vec<[f64; 2]> {
            let q = (1.0 - rho * rho).sqrt();
            (0..n)
                .map(|_| {
                    let (z1, z2) = (self.sample(), self.sample());
                    [m[0] + sd[0] * z1, m[1] + sd[1] * (rho * z1 + q * z2)]
                })
                .collect()
        }
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn ellipse_scales_are_the_bivariate_normal_ones() {
        assert!((ellipse_scale(0.5) - 1.17741).abs() < 1e-5);
        assert!((ellipse_scale(0.95) - 2.44775).abs() < 1e-5);
        // 2 sigma holds 1 - e^-2 = 86.5 %, not 95 %.
        assert!((ellipse_scale(1.0 - (-2.0f64).exp()) - 2.0).abs() < 1e-12);
        assert!(ellipse_scale(1.0).is_nan() && ellipse_scale(-0.1).is_nan());
    }

    #[test]
    fn correlated_normal_recovers_mean_covariance_and_axes() {
        let (m, sd, rho) = ([3.0, -2.0], [2.0, 1.0], 0.6);
        let pts = Normal::new(1).points(100_000, m, sd, rho);
        let f = footprint(&pts, [0.0, 0.0], 0).unwrap();
        assert_eq!(f.n, 100_000);
        // Standard error of the mean: 2 / sqrt(1e5) = 0.0063 m.
        assert!((f.mean[0] - m[0]).abs() < 0.025, "{:?}", f.mean);
        assert!((f.mean[1] - m[1]).abs() < 0.0125, "{:?}", f.mean);
        // Var x = 4, var y = 1, cov = 0.6 * 2 * 1.
        assert!(rel(f.covariance[0][0], 4.0) < 0.02, "{:?}", f.covariance);
        assert!(rel(f.covariance[1][1], 1.0) < 0.02, "{:?}", f.covariance);
        assert!(rel(f.covariance[0][1], 1.2) < 0.03, "{:?}", f.covariance);
        assert_eq!(f.covariance[0][1], f.covariance[1][0]);
        // True eigenvalues 2.5 +- sqrt(1.5^2 + 1.2^2), angle atan2(2.4, 3) / 2.
        let r = 1.5f64.hypot(1.2);
        let (l1, l2, angle) = (2.5 + r, 2.5 - r, 0.5 * 2.4f64.atan2(3.0));
        let e = f.ellipse95;
        assert!(rel(e.semi_axes[0], 2.447747 * l1.sqrt()) < 0.01, "{e:?}");
        assert!(rel(e.semi_axes[1], 2.447747 * l2.sqrt()) < 0.01, "{e:?}");
        assert!((e.angle_rad - angle).abs() < 0.01, "{e:?} vs {angle}");
        assert_eq!(e.centre, f.mean);
        assert_eq!(f.ellipse50.angle_rad, e.angle_rad);
        assert!(
            rel(
                f.ellipse50.semi_axes[0] / e.semi_axes[0],
                ellipse_scale(0.5) / ellipse_scale(0.95)
            ) < 1e-12
        );
    }

    #[test]
    fn probability_ellipses_hold_their_probability() {
        let (m, sd, rho) = ([-10.0, 5.0], [3.0, 1.5], -0.7);
        let pts = Normal::new(2).points(100_000, m, sd, rho);
        let f = footprint(&pts, m, 0).unwrap();
        let fresh = Normal::new(3).points(100_000, m, sd, rho);
        for (e, p) in [(f.ellipse50, 0.5), (f.ellipse95, 0.95)] {
            for sample in [&pts, &fresh] {
                let inside = sample.iter().filter(|q| e.contains(**q)).count();
                let frac = inside as f64 / sample.len() as f64;
                assert!((frac - p).abs() < 0.005, "{p}: {frac}");
            }
        }
        // Negative correlation tilts the major axis into the fourth quadrant.
        assert!(f.ellipse95.angle_rad < 0.0 && f.ellipse95.angle_rad > -FRAC_PI_2);
        // The outline lies on the ellipse and closes.
        let outline = f.ellipse95.points(65);
        assert_eq!(outline.len(), 65);
        let (a, b) = (outline[0], outline[64]);
        assert!((a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
        let big = Ellipse {
            semi_axes: f.ellipse95.semi_axes.map(|s| s * (1.0 + 1e-9)),
            ..f.ellipse95
        };
        let small = Ellipse {
            semi_axes: f.ellipse95.semi_axes.map(|s| s * (1.0 - 1e-9)),
            ..f.ellipse95
        };
        for (x, y) in outline {
            assert!(big.contains([x, y]) && !small.contains([x, y]));
        }
    }

    #[test]
    fn circular_normal_cep50_and_r95() {
        let sigma = 4.0;
        let pts = Normal::new(4).points(100_000, [1.0, 2.0], [sigma, sigma], 0.0);
        let f = footprint(&pts, [1.0, 2.0], 0).unwrap();
        assert!(rel(f.cep50_about_mean, 1.177410 * sigma) < 0.02, "{f:?}");
        assert!(rel(f.r95_about_mean, 2.447747 * sigma) < 0.02, "{f:?}");
        // For a circular normal the empirical radii and the probability ellipses agree.
        assert!(rel(f.ellipse50.semi_axes[0], f.cep50_about_mean) < 0.02);
        assert!(rel(f.ellipse95.semi_axes[1], f.r95_about_mean) < 0.02);
    }

    #[test]
    fn percentiles_interpolate_between_order_statistics() {
        let s = [1.0, 2.0, 4.0, 8.0];
        assert_eq!(percentile_sorted(&s, 0.0), 1.0);
        assert_eq!(percentile_sorted(&s, 1.0), 8.0);
        // h = 3 * 0.5 = 1.5: halfway between 2 and 4.
        assert_eq!(percentile_sorted(&s, 0.5), 3.0);
        // h = 3 * 0.95 = 2.85: 4 + 0.85 * 4.
        assert!((percentile_sorted(&s, 0.95) - 7.4).abs() < 1e-12);
        // Points on the x axis at 1, 2, 4, 8 from a target at the origin.
        let pts = s.map(|x| [x, 0.0]);
        let f = footprint(&pts, [0.0, 0.0], 2).unwrap();
        assert_eq!(f.cep50_about_target, 3.0);
        assert!((f.r95_about_target - 7.4).abs() < 1e-12);
        assert_eq!(f.abnormal, 2);
        assert!((f.abnormal_fraction - 2.0 / 6.0).abs() < 1e-15);
    }

    /// P(|X - t| <= r) for a circular normal (sigma 1) whose mean is at distance d from t:
    /// the disk integral in polar coordinates about t (midpoint rule).
    fn offset_disk_probability(d: f64, r: f64) -> f64 {
        let (nr, nt) = (400, 400);
        let (dr, dt) = (r / nr as f64, TAU / nt as f64);
        let mut sum = 0.0;
        for i in 0..nr {
            let rho = (i as f64 + 0.5) * dr;
            for j in 0..nt {
                let (s, c) = ((j as f64 + 0.5) * dt).sin_cos();
                let (x, y) = (rho * c - d, rho * s);
                sum += rho * (-(x * x + y * y) / 2.0).exp();
            }
        }
        sum * dr * dt / TAU
    }

    /// The radius about t holding probability p (bisection).
    fn offset_quantile(d: f64, p: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, d + 5.0);
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if offset_disk_probability(d, mid) < p {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    #[test]
    fn radii_about_an_offset_target() {
        let pts = Normal::new(5).points(100_000, [0.0, 0.0], [1.0, 1.0], 0.0);
        // At d = 0 the quadrature must give the Rayleigh quantiles.
        assert!((offset_quantile(0.0, 0.5) - 1.177410).abs() < 1e-3);
        let mut last = 0.0;
        for (k, d) in [0.5, 1.0, 2.0, 4.0].into_iter().enumerate() {
            // Offsets in different directions: only the distance matters.
            let dir = 0.7 * k as f64;
            let target = [d * dir.cos(), d * dir.sin()];
            let f = footprint(&pts, target, 0).unwrap();
            let (c50, r95) = (offset_quantile(d, 0.5), offset_quantile(d, 0.95));
            assert!(rel(f.cep50_about_target, c50) < 0.02, "{d}: {f:?} vs {c50}");
            assert!(rel(f.r95_about_target, r95) < 0.02, "{d}: {f:?} vs {r95}");
            assert!(f.cep50_about_target > f.cep50_about_mean);
            assert!(f.r95_about_target > f.r95_about_mean);
            assert!(f.cep50_about_target > last);
            last = f.cep50_about_target;
        }
        // Far away the miss distance is about d (plus sigma^2 / (2d)).
        let f = footprint(&pts, [30.0, 0.0], 0).unwrap();
        assert!(
            (f.cep50_about_target - (30.0 + 1.0 / 60.0)).abs() < 0.02,
            "{f:?}"
        );
        // Target at the mean: the same radii.
        let at_mean = footprint(&pts, [0.0, 0.0], 0).unwrap();
        let f = footprint(&pts, at_mean.mean, 0).unwrap();
        assert_eq!(f.cep50_about_target, f.cep50_about_mean);
        assert_eq!(f.r95_about_target, f.r95_about_mean);
    }

    #[test]
    fn degenerate_inputs() {
        assert!(footprint(&[], [0.0, 0.0], 0).is_none());
        assert!(footprint(&[[1.0, 2.0]], [0.0, 0.0], 3).is_none());
        assert!(footprint(&[[1.0, 2.0], [f64::NAN, 0.0]], [0.0, 0.0], 0).is_none());
        assert!(footprint(&[[1.0, 2.0], [3.0, 0.0]], [f64::INFINITY, 0.0], 0).is_none());
        assert!(bootstrap(&[[1.0, 2.0]], [0.0, 0.0], 100, 0.95, 1).is_none());
        assert!(bootstrap(&[[1.0, 2.0], [2.0, 1.0]], [0.0, 0.0], 100, 1.0, 1).is_none());
        assert!(bootstrap(&[[1.0, 2.0], [2.0, 1.0]], [0.0, 0.0], 1, 0.9, 1).is_none());

        let same = vec![[7.0, -3.0]; 50];
        let f = footprint(&same, [7.0, -3.0], 0).unwrap();
        assert_eq!(f.mean, [7.0, -3.0]);
        assert_eq!(f.covariance, [[0.0; 2]; 2]);
        assert_eq!(
            [f.cep50_about_mean, f.r95_about_mean, f.cep50_about_target],
            [0.0; 3]
        );
        for e in [f.ellipse50, f.ellipse95] {
            assert_eq!(e.semi_axes, [0.0, 0.0]);
            assert_eq!(e.angle_rad, 0.0);
            assert!(e.contains([7.0, -3.0]) && !e.contains([7.0, -2.9]));
            assert!(e.points(5).iter().all(|p| *p == (7.0, -3.0)));
        }
        let b = bootstrap(&same, [0.0, 0.0], 50, 0.95, 9).unwrap();
        assert_eq!(b.cep50_about_mean.high, 0.0);
        assert_eq!(b.semi_major95.high, 0.0);
        assert!((b.cep50_about_target.low - 7.0f64.hypot(3.0)).abs() < 1e-12);

        // Spread only along y: the major axis is at pi / 2, not -pi / 2.
        let e = Ellipse::from_covariance([0.0, 0.0], [[1.0, 0.0], [0.0, 4.0]], 0.95);
        assert_eq!(e.angle_rad, FRAC_PI_2);
        assert!(rel(e.semi_axes[0], 2.0 * 2.447747) < 1e-6);
        assert!(rel(e.semi_axes[1], 2.447747) < 1e-6);
        let along_y: Vec<[f64; 2]> = (0..10).map(|i| [1.0, i as f64]).collect();
        let f = footprint(&along_y, [0.0, 0.0], 0).unwrap();
        assert_eq!(f.ellipse95.angle_rad, FRAC_PI_2);
        assert_eq!(f.ellipse95.semi_axes[1], 0.0);
        assert!(f.ellipse95.contains([1.0, 4.5]) && !f.ellipse95.contains([1.001, 4.5]));
        // Along x: angle 0; on the diagonals: +-pi / 4.
        let e = Ellipse::from_covariance([0.0, 0.0], [[4.0, 0.0], [0.0, 1.0]], 0.5);
        assert_eq!(e.angle_rad, 0.0);
        let e = Ellipse::from_covariance([0.0, 0.0], [[1.0, 0.9], [0.9, 1.0]], 0.5);
        assert!((e.angle_rad - FRAC_PI_2 / 2.0).abs() < 1e-12);
        let e = Ellipse::from_covariance([0.0, 0.0], [[1.0, -0.9], [-0.9, 1.0]], 0.5);
        assert!((e.angle_rad + FRAC_PI_2 / 2.0).abs() < 1e-12);
        // Collinear points on a diagonal: no NaN from a rounding-negative eigenvalue.
        let diag: Vec<[f64; 2]> = (0..7).map(|i| [0.1 * i as f64, 0.3 * i as f64]).collect();
        let f = footprint(&diag, [0.0, 0.0], 0).unwrap();
        assert!(f.ellipse95.semi_axes.iter().all(|s| s.is_finite()));
        assert!(f.ellipse95.semi_axes[1] < 1e-6 * f.ellipse95.semi_axes[0]);
    }

    /// True values for the coverage test: circular normal, sigma 1, mean (2, -1).
    const TRUE_MEAN: [f64; 2] = [2.0, -1.0];

    #[test]
    fn bootstrap_is_reproducible_and_brackets_its_estimates() {
        let pts = Normal::new(6).points(500, TRUE_MEAN, [1.0, 1.0], 0.0);
        let a = bootstrap(&pts, [0.0, 0.0], 400, 0.9, 42).unwrap();
        let b = bootstrap(&pts, [0.0, 0.0], 400, 0.9, 42).unwrap();
        let c = bootstrap(&pts, [0.0, 0.0], 400, 0.9, 43).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
        let f = footprint(&pts, [0.0, 0.0], 0).unwrap();
        assert_eq!(a.cep50_about_mean.estimate, f.cep50_about_mean);
        assert_eq!(a.semi_minor95.estimate, f.ellipse95.semi_axes[1]);
        for i in [
            a.mean_x,
            a.mean_y,
            a.cep50_about_mean,
            a.r95_about_mean,
            a.cep50_about_target,
            a.r95_about_target,
            a.semi_major95,
            a.semi_minor95,
        ] {
            assert!(i.low < i.estimate && i.estimate < i.high, "{i:?}");
            assert_eq!(i.level, 0.9);
        }
        // Mean: the percentile interval is close to estimate -+ 1.645 sigma / sqrt(n).
        let half = 1.644854 / (500f64).sqrt();
        assert!(rel(a.mean_x.width(), 2.0 * half) < 0.15, "{:?}", a.mean_x);
    }

    #[test]
    fn bootstrap_intervals_cover_the_truth_about_95_percent() {
        let (reps, n, resamples) = (200, 1000, 1000);
        let cep50 = 1.177410;
        let r95 = 2.447747;
        let mut hits = [0usize; 4];
        for rep in 0..reps {
            let pts = Normal::new(1000 + rep).points(n, TRUE_MEAN, [1.0, 1.0], 0.0);
            let b = bootstrap(&pts, TRUE_MEAN, resamples, 0.95, rep).unwrap();
            let truth = [
                (b.mean_x, TRUE_MEAN[0]),
                (b.mean_y, TRUE_MEAN[1]),
                (b.cep50_about_mean, cep50),
                (b.r95_about_mean, r95),
            ];
            for (h, (i, t)) in hits.iter_mut().zip(truth) {
                *h += usize::from(i.contains(t));
            }
        }
        let cover = hits.map(|h| h as f64 / reps as f64);
        eprintln!("coverage of 95 % intervals (mean x, mean y, CEP50, R95): {cover:?}");
        // Binomial sd over 200 repetitions: 1.5 %.
        for c in &cover[..3] {
            assert!((0.89..=0.99).contains(c), "{cover:?}");
        }
        // R95 (a tail percentile) is looser but must not be far off.
        assert!((0.85..=0.99).contains(&cover[3]), "{cover:?}");
    }

    #[test]
    fn bootstrap_intervals_shrink_like_one_over_root_n() {
        // Mean widths over a few samples at n and 16 n: ratio 4.
        let width = |n: usize| {
            let mut w = [0.0; 3];
            for rep in 0..8 {
                let pts = Normal::new(500 + rep).points(n, TRUE_MEAN, [1.0, 1.0], 0.0);
                let b = bootstrap(&pts, TRUE_MEAN, 500, 0.95, rep).unwrap();
                w[0] += b.mean_x.width();
                w[1] += b.cep50_about_mean.width();
                w[2] += b.semi_major95.width();
            }
            w
        };
        let (small, large) = (width(250), width(4000));
        for (s, l) in small.iter().zip(large) {
            let ratio = s / l;
            assert!((3.4..4.6).contains(&ratio), "{small:?} / {large:?}");
        }
        // And the mean's interval is 2 * 1.96 sigma / sqrt(n).
        assert!(rel(large[0] / 8.0, 2.0 * 1.959964 / 4000f64.sqrt()) < 0.1);
    }

    #[test]
    fn histogram_counts_every_point_once() {
        let pts = Normal::new(7).points(10_000, [5.0, -5.0], [2.0, 0.5], 0.3);
        let h = histogram2d(&pts, 30, 20);
        assert_eq!((h.nx, h.ny, h.counts.len()), (30, 20, 600));
        assert_eq!(h.counts.iter().sum::<usize>(), pts.len());
        assert_eq!(h.skipped, 0);
        let (xmin, xmax) = pts
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p[0]), b.max(p[0])));
        let span = xmax - xmin;
        assert!((h.x0 - (xmin - 0.05 * span)).abs() < 1e-12);
        assert!((h.x1 - (xmax + 0.05 * span)).abs() < 1e-12);
        // The densest bin is near the mean.
        let (imax, _) = h
            .counts
            .iter()
            .enumerate()
            .max_by_key(|(_, c)| **c)
            .unwrap();
        let [wx, wy] = h.bin_size();
        let (cx, cy) = (
            h.x0 + ((imax % 30) as f64 + 0.5) * wx,
            h.y0 + ((imax / 30) as f64 + 0.5) * wy,
        );
        assert!((cx - 5.0).abs() < 2.0 * wx && (cy + 5.0).abs() < 2.0 * wy);

        // Edges of a given box: corners, edge midpoints and interior bin edges, once each.
        let edge = [
            [0.0, 0.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [1.0, 0.0],
            [0.5, 1.0],
            [1.0, 0.25],
            [0.25, 0.5],
            [1.0 + 1e-12, 0.5],
            [f64::NAN, 0.5],
        ];
        let h = histogram2d_over(&edge, [0.0, 1.0], [0.0, 1.0], 4, 4);
        assert_eq!(h.counts.iter().sum::<usize>(), 7);
        assert_eq!(h.skipped, 2);
        // Bins [lo, hi) of width 0.25, the last closed.
        for (ix, iy) in [(0, 0), (3, 3), (0, 3), (3, 0), (2, 3), (3, 1), (1, 2)] {
            assert_eq!(h.count(ix, iy), 1, "({ix}, {iy}): {:?}", h.counts);
        }
    }

    #[test]
    fn histogram_of_one_repeated_point_and_of_nothing() {
        let h = histogram2d(&[[2.0, 3.0]; 5], 3, 3);
        assert_eq!((h.x0, h.x1, h.y0, h.y1), (1.5, 2.5, 2.5, 3.5));
        assert_eq!(h.count(1, 1), 5);
        let h = histogram2d(&[], 0, 2);
        assert_eq!((h.nx, h.ny, h.counts.iter().sum::<usize>()), (1, 2, 0));
        assert_eq!((h.x0, h.x1), (-0.5, 0.5));
    }

    #[test]
    fn convergence_ends_at_the_footprint_value() {
        let pts = Normal::new(8).points(5000, [1.0, 1.0], [3.0, 3.0], 0.0);
        let conv = cep50_convergence(&pts, 12);
        let f = footprint(&pts, [0.0, 0.0], 0).unwrap();
        assert_eq!(conv.len(), 12);
        assert_eq!(conv[0].0, 2);
        assert_eq!(*conv.last().unwrap(), (5000, f.cep50_about_mean));
        assert!(conv.windows(2).all(|w| w[0].0 < w[1].0));
        // Log spacing: each count about (2500)^(1/11) = 2.04 times the previous one.
        let ratio = conv[8].0 as f64 / conv[7].0 as f64;
        assert!((ratio - 2500f64.powf(1.0 / 11.0)).abs() < 0.05, "{conv:?}");
        // It settles: the last few within 5 % of the final value, which is near 1.1774 sigma.
        for (_, c) in &conv[9..] {
            assert!(rel(*c, f.cep50_about_mean) < 0.05, "{conv:?}");
        }
        assert!(rel(f.cep50_about_mean, 1.177410 * 3.0) < 0.03);
        // Few points: duplicates removed.
        assert_eq!(convergence_counts(5, 10), vec![2, 3, 4, 5]);
        assert_eq!(convergence_counts(1, 10), Vec::<usize>::new());
        assert_eq!(convergence_counts(9, 1), vec![9]);
        assert!(cep50_convergence(&pts[..1], 5).is_empty());
    }
}
