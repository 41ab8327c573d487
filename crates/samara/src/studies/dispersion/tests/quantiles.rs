//! The normal quantile, and the marginals' distributions under each sampling method.

use super::{ks, ks_all, marginals, truncated};
use crate::dispersion::marginal::{U_HI, U_LO};
use crate::dispersion::{norm_cdf, norm_inv, Dispersion, Sampling};

#[test]
fn quantile_is_accurate() {
    let known = [
        (0.975, 1.959_963_984_540_054),
        (0.5, 0.0),
        (0.8413447460685429, 1.0),
        (1e-10, -6.361_340_902_404_056),
        (1e-300, -37.047_096_299_361_2),
        (0.001, -3.090_232_306_167_813_5),
    ];
    for (p, x) in known {
        let y = norm_inv(p);
        assert!(
            (y - x).abs() <= 1e-14 * x.abs().max(1.0),
            "Phi^-1({p}) = {y}, not {x}"
        );
    }
    // A round trip through the CDF on the lower half (where Phi has relative precision).
    for i in 1..2000 {
        let p = 0.5 * f64::from(i) / 2000.0;
        let back = norm_cdf(norm_inv(p));
        let x = norm_inv(p);
        // One ulp of x moves Phi(x) by about x^2 ulps in the tail: no float x does better.
        let tol = |p: f64, x: f64| 4e-15 * p * (1.0 + x * x);
        assert!((back - p).abs() <= tol(p, x), "Phi(Phi^-1({p})) = {back}");
        let q = 10f64.powf(-f64::from(i) / 10.0);
        let x = norm_inv(q);
        let back = norm_cdf(x);
        let tol = tol(q, x);
        assert!((back - q).abs() <= tol, "Phi(Phi^-1({q})) = {back}");
    }
    assert_eq!(norm_inv(0.0), f64::NEG_INFINITY);
    assert_eq!(norm_inv(1.0), f64::INFINITY);
    assert!(norm_inv(1.5).is_nan());
    assert_eq!(norm_inv(0.25), -norm_inv(0.75));
}

#[test]
fn random_marginals_pass_kolmogorov_smirnov() {
    let n = 20_000;
    let crit = 1.63 / (n as f64).sqrt();
    // (Over seeds 0..30 the 120 statistics sqrt(n) D looked Kolmogorov-distributed, mean
    // 0.87, one of them above 1.63, as a 1 % level should give.)
    for seed in [0, 1] {
        let d = ks_all(Sampling::Random, n, seed);
        for (j, dj) in d.iter().enumerate() {
            assert!(*dj < crit, "seed {seed} marginal {j}: D = {dj} >= {crit}");
        }
    }
}

#[test]
fn lhs_and_sobol_marginals_do_better() {
    let n = 20_000;
    for (j, dj) in ks_all(Sampling::Lhs, n, 3).iter().enumerate() {
        // One case per stratum: the empirical CDF is within 1/n of the true one.
        assert!(*dj <= 1.0 / n as f64 + 1e-12, "lhs marginal {j}: D = {dj}");
    }
    let n = 1 << 14;
    for (j, dj) in ks_all(Sampling::Sobol, n, 3).iter().enumerate() {
        assert!(*dj <= 1.0 / n as f64 + 1e-9, "sobol marginal {j}: D = {dj}");
    }
    // Not a power of two: still far below the random critical value.
    let n = 10_000;
    let crit = 1.63 / (n as f64).sqrt();
    for (j, dj) in ks_all(Sampling::Sobol, n, 4).iter().enumerate() {
        assert!(*dj < 0.1 * crit, "sobol marginal {j}: D = {dj}");
    }
}

#[test]
fn draws_stay_finite_and_in_bounds_at_the_extremes_of_u() {
    let (specs, _) = marginals();
    let d = Dispersion::new(&specs, Sampling::Random, 1, 0).unwrap();
    for p in &d.plans {
        for m in &p.components {
            for u in [0.0, U_LO, 0.5, U_HI] {
                assert!(m.number(u).is_finite());
            }
        }
    }
    let m = &d.plans[2].components[0];
    assert!(m.number(0.0) >= 0.5 && m.number(0.0) < 0.5 + 1e-14);
    assert!(m.number(U_HI) <= 4.0);
    let m = &d.plans[0].components[0];
    assert_eq!(m.number(0.0), -2.0);
    assert!(m.number(U_HI) < 3.0);
    // Windows far in a tail and one-sided windows.
    for (mean, sd, low, high) in [
        (0.0, 1.0, 30.0, 31.0),
        (0.0, 1.0, -31.0, -30.0),
        (0.0, 1.0, 2.0, f64::INFINITY),
        (0.0, 1.0, f64::NEG_INFINITY, -2.0),
    ] {
        let d = Dispersion::new(
            &[truncated("t", mean, sd, low, high)],
            Sampling::Random,
            4000,
            1,
        )
        .unwrap();
        let xs: Vec<f64> = (0..4000)
            .map(|k| d.draw(k)[0].1.as_f64().unwrap())
            .collect();
        assert!(xs.iter().all(|x| x.is_finite() && *x >= low && *x <= high));
        let (a, b) = ((low - mean) / sd, (high - mean) / sd);
        let cdf = move |x: f64| {
            if a >= 0.0 {
                let (qa, qb) = (norm_cdf(-a), norm_cdf(-b));
                ((qa - norm_cdf(-(x - mean) / sd)) / (qa - qb)).clamp(0.0, 1.0)
            } else {
                let (pa, pb) = (norm_cdf(a), norm_cdf(b));
                ((norm_cdf((x - mean) / sd) - pa) / (pb - pa)).clamp(0.0, 1.0)
            }
        };
        let dks = ks(xs, &cdf);
        assert!(dks < 1.63 / 4000f64.sqrt(), "[{low}, {high}]: D = {dks}");
    }
}
