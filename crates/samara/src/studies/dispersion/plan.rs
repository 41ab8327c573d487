//! Validation of one `[[disperse]]` table into a plan: which parameters its `dist` takes, the
//! component count, the target key(s) and each component's marginal.

use crate::validate::{compact, InvalidValue};

use super::invalid::invalid;
use super::marginal::{Marginal, U_HI};
use super::normal::norm_cdf;
use super::spec::{DisperseSpec, KeySpec, ParamValue};

/// Where a spec's components go.
#[derive(Debug, Clone)]
pub(super) enum Target {
    /// One key, one scalar component.
    Scalar(String),
    /// One key set to the array of the components.
    Array(String),
    /// One key per component.
    Keys(Vec<String>),
}

/// A validated spec.
#[derive(Debug, Clone)]
pub(super) struct Plan {
    pub(super) target: Target,
    pub(super) components: Vec<Marginal>,
    /// The first dimension of its components (unused for seeds).
    pub(super) first_dim: usize,
}

const DISTS: &str = "uniform, normal, truncated_normal, lognormal, choice, seed";
const PARAMS: [&str; 7] = ["low", "high", "mean", "sd", "mu", "sigma", "values"];

/// The parameters `dist` takes, or `None` for an unknown dist.
fn takes(dist: &str) -> Option<&'static [&'static str]> {
    Some(match dist {
        "uniform" => &["low", "high"],
        "normal" => &["mean", "sd"],
        "truncated_normal" => &["mean", "sd", "low", "high"],
        "lognormal" => &["mu", "sigma"],
        "choice" => &["values"],
        "seed" => &[],
        _ => return None,
    })
}

/// Validates spec `i` (its first dimension `first_dim`) into a plan.
pub(super) fn plan(i: usize, s: &DisperseSpec, first_dim: usize) -> Result<Plan, InvalidValue> {
    let k = |name: &str| format!("disperse[{i}].{name}");
    let Some(taken) = takes(&s.dist) else {
        return Err(invalid(k("dist"), &s.dist, DISTS));
    };
    for p in PARAMS {
        let wanted = taken.contains(&p);
        if s.has(p) && !wanted {
            return Err(invalid(
                k(p),
                s.param_text(p),
                format!(
                    "absent: dist = \"{}\" takes {}",
                    s.dist,
                    if taken.is_empty() {
                        "no parameters".to_string()
                    } else {
                        taken.join(", ")
                    }
                ),
            ));
        }
        if wanted && !s.has(p) {
            return Err(invalid(
                k(p),
                "missing",
                format!("required by dist = \"{}\"", s.dist),
            ));
        }
    }

    // Component count: from the key list, else from array parameters, else one scalar.
    let mut vec_len: Option<(usize, &str)> = None;
    for &p in taken {
        let Some(len) = s.param(p).and_then(ParamValue::len) else {
            continue;
        };
        if !(2..=3).contains(&len) {
            return Err(invalid(
                k(p),
                s.param_text(p),
                "a number or an array of 2 or 3 numbers",
            ));
        }
        match vec_len {
            None => vec_len = Some((len, p)),
            Some((n, first)) if n != len => {
                return Err(invalid(
                    k(p),
                    s.param_text(p),
                    format!("an array of {n} numbers, as `{first}`"),
                ));
            }
            Some(_) => {}
        }
    }
    let target = match &s.key {
        KeySpec::One(key) => {
            if key.is_empty() {
                return Err(invalid(k("key"), "\"\"", "a dotted scenario key"));
            }
            if vec_len.is_some() {
                Target::Array(key.clone())
            } else {
                Target::Scalar(key.clone())
            }
        }
        KeySpec::Many(keys) => {
            if keys.is_empty() {
                return Err(invalid(k("key"), "[]", "a key or a non-empty list of keys"));
            }
            for (j, key) in keys.iter().enumerate() {
                if key.is_empty() {
                    return Err(invalid(
                        k(&format!("key[{j}]")),
                        "\"\"",
                        "a dotted scenario key",
                    ));
                }
            }
            if let Some((n, p)) = vec_len {
                if n != keys.len() {
                    return Err(invalid(
                        k(p),
                        s.param_text(p),
                        format!(
                            "a number or an array of {} numbers, one per key",
                            keys.len()
                        ),
                    ));
                }
            }
            Target::Keys(keys.clone())
        }
    };
    let n = match &target {
        Target::Scalar(_) => 1,
        Target::Array(_) => vec_len.map_or(1, |(n, _)| n),
        Target::Keys(keys) => keys.len(),
    };

    let mut components = Vec::with_capacity(n);
    for c in 0..n {
        // The full key of one component of a parameter: `disperse[i].sd` or `disperse[i].sd[1]`.
        let ck = |p: &str| match s.param(p) {
            Some(ParamValue::Vector(_)) => k(&format!("{p}[{c}]")),
            _ => k(p),
        };
        let get = |p: &str| s.param(p).map_or(f64::NAN, |v| v.get(c));
        let finite = |p: &str| -> Result<f64, InvalidValue> {
            let x = get(p);
            if x.is_finite() {
                Ok(x)
            } else {
                Err(invalid(ck(p), x, "a finite number"))
            }
        };
        let spread = |p: &str, zero_ok: bool| -> Result<f64, InvalidValue> {
            let x = get(p);
            if x.is_finite() && (x > 0.0 || (zero_ok && x == 0.0)) {
                Ok(x)
            } else {
                Err(invalid(
                    ck(p),
                    x,
                    if zero_ok {
                        "finite and >= 0"
                    } else {
                        "finite and > 0"
                    },
                ))
            }
        };
        let m = match s.dist.as_str() {
            "uniform" => {
                let low = finite("low")?;
                let high = finite("high")?;
                if high <= low {
                    return Err(invalid(
                        ck("high"),
                        high,
                        format!("finite and > low = {}", compact(low)),
                    ));
                }
                Marginal::Uniform { low, high }
            }
            "normal" => Marginal::Normal {
                mean: finite("mean")?,
                sd: spread("sd", true)?,
            },
            "truncated_normal" => {
                let mean = finite("mean")?;
                let sd = spread("sd", false)?;
                let low = get("low");
                if low.is_nan() || low == f64::INFINITY {
                    return Err(invalid(ck("low"), low, "a finite number or -inf"));
                }
                let high = get("high");
                if high.is_nan() || high == f64::NEG_INFINITY {
                    return Err(invalid(ck("high"), high, "a finite number or inf"));
                }
                if high <= low {
                    return Err(invalid(
                        ck("high"),
                        high,
                        format!("> low = {}", compact(low)),
                    ));
                }
                let (a, b) = ((low - mean) / sd, (high - mean) / sd);
                let upper = a >= 0.0;
                let (p0, mass) = if upper {
                    let q = norm_cdf(-a);
                    (q, q - norm_cdf(-b))
                } else {
                    let p = norm_cdf(a);
                    (p, norm_cdf(b) - p)
                };
                if mass.is_nan() || mass <= 0.0 {
                    return Err(invalid(
                        ck("low"),
                        low,
                        format!(
                            "a window [low, high] = [{}, {}] with probability > 0 \
                             under N({}, {}) (within about 37 sd of the mean)",
                            compact(low),
                            compact(high),
                            compact(mean),
                            compact(sd)
                        ),
                    ));
                }
                Marginal::TruncatedNormal {
                    mean,
                    sd,
                    low,
                    high,
                    upper,
                    p0,
                    mass,
                }
            }
            "lognormal" => Marginal::LogNormal {
                mu: finite("mu")?,
                sigma: spread("sigma", true)?,
            },
            "choice" => {
                let values = s.values.clone().unwrap_or_default();
                if values.is_empty() {
                    return Err(invalid(k("values"), "[]", "a non-empty list of values"));
                }
                Marginal::Choice(values)
            }
            _ => Marginal::Seed,
        };
        // No draw may be infinite: try the extremes of u.
        if !matches!(m, Marginal::Choice(_) | Marginal::Seed) {
            for u in [0.0, U_HI] {
                let x = m.number(u);
                if !x.is_finite() {
                    let p = match s.dist.as_str() {
                        "lognormal" => "sigma",
                        "uniform" => "high",
                        _ => "sd",
                    };
                    return Err(invalid(
                        ck(p),
                        get(p),
                        format!(
                            "small enough that every draw is finite (a draw gave {})",
                            compact(x)
                        ),
                    ));
                }
            }
        }
        components.push(m);
    }
    Ok(Plan {
        target,
        components,
        first_dim,
    })
}
