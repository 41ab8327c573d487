//! Tests of the dispersions, by role: the marginals and quantiles, the sampling plans, the
//! drawn overrides, and the validation and parsing of the tables. The spec builders and the
//! Kolmogorov-Smirnov helpers they share are here.

mod draws;
mod quantiles;
mod sampling;
mod validation;

use serde_json::Value;

use super::{norm_cdf, DisperseSpec, Dispersion, KeySpec, ParamValue, Sampling};

fn num(x: f64) -> Option<ParamValue> {
    Some(ParamValue::Scalar(x))
}

fn vecp(v: &[f64]) -> Option<ParamValue> {
    Some(ParamValue::Vector(v.to_vec()))
}

fn spec(key: &str, dist: &str) -> DisperseSpec {
    DisperseSpec {
        key: KeySpec::One(key.into()),
        dist: dist.into(),
        ..DisperseSpec::default()
    }
}

fn uniform(key: &str, low: f64, high: f64) -> DisperseSpec {
    DisperseSpec {
        low: num(low),
        high: num(high),
        ..spec(key, "uniform")
    }
}

fn normal(key: &str, mean: f64, sd: f64) -> DisperseSpec {
    DisperseSpec {
        mean: num(mean),
        sd: num(sd),
        ..spec(key, "normal")
    }
}

fn truncated(key: &str, mean: f64, sd: f64, low: f64, high: f64) -> DisperseSpec {
    DisperseSpec {
        mean: num(mean),
        sd: num(sd),
        low: num(low),
        high: num(high),
        ..spec(key, "truncated_normal")
    }
}

fn lognormal(key: &str, mu: f64, sigma: f64) -> DisperseSpec {
    DisperseSpec {
        mu: num(mu),
        sigma: num(sigma),
        ..spec(key, "lognormal")
    }
}

type Cdf = Box<dyn Fn(f64) -> f64>;
type Case = Vec<(String, Value)>;

/// The four continuous marginals with their CDFs.
fn marginals() -> (Vec<DisperseSpec>, Vec<Cdf>) {
    let (a, b) = ((0.5 - 1.0) / 2.0, (4.0 - 1.0) / 2.0);
    let (pa, pb) = (norm_cdf(a), norm_cdf(b));
    (
        vec![
            uniform("u", -2.0, 3.0),
            normal("n", 10.0, 2.5),
            truncated("t", 1.0, 2.0, 0.5, 4.0),
            lognormal("l", 0.3, 0.6),
        ],
        vec![
            Box::new(|x| ((x + 2.0) / 5.0).clamp(0.0, 1.0)),
            Box::new(|x| norm_cdf((x - 10.0) / 2.5)),
            Box::new(move |x| ((norm_cdf((x - 1.0) / 2.0) - pa) / (pb - pa)).clamp(0.0, 1.0)),
            Box::new(|x| {
                if x <= 0.0 {
                    0.0
                } else {
                    norm_cdf((x.ln() - 0.3) / 0.6)
                }
            }),
        ],
    )
}

/// The Kolmogorov-Smirnov statistic of `xs` against `cdf`.
fn ks(mut xs: Vec<f64>, cdf: &dyn Fn(f64) -> f64) -> f64 {
    xs.sort_by(f64::total_cmp);
    let n = xs.len() as f64;
    xs.iter()
        .enumerate()
        .map(|(i, &x)| {
            let f = cdf(x);
            (f - i as f64 / n).max((i + 1) as f64 / n - f)
        })
        .fold(0.0, f64::max)
}

/// KS statistics of the four marginals, `n` cases.
fn ks_all(sampling: Sampling, n: usize, seed: u64) -> Vec<f64> {
    let (specs, cdfs) = marginals();
    let d = Dispersion::new(&specs, sampling, n, seed).unwrap();
    let draws: Vec<_> = (0..n).map(|k| d.draw(k)).collect();
    (0..specs.len())
        .map(|j| {
            let xs = draws.iter().map(|c| c[j].1.as_f64().unwrap()).collect();
            ks(xs, &*cdfs[j])
        })
        .collect()
}
