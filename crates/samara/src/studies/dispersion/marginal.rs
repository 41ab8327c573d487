//! The validated distribution of one scalar component and its inverse CDF: a uniform `u`
//! becomes a value.

use serde_json::Value;

use super::normal::norm_inv;

/// A distribution of one scalar component, validated.
#[derive(Debug, Clone)]
pub(super) enum Marginal {
    Uniform {
        low: f64,
        high: f64,
    },
    Normal {
        mean: f64,
        sd: f64,
    },
    TruncatedNormal {
        mean: f64,
        sd: f64,
        low: f64,
        high: f64,
        /// The window lies above the mean: draw by the upper tail, `z = -Phi^-1(q)`.
        upper: bool,
        /// `Phi(a)` or, when `upper`, `Phi(-a)`.
        p0: f64,
        /// `Phi(b) - Phi(a)`, or when `upper` `Phi(-a) - Phi(-b)`.
        mass: f64,
    },
    LogNormal {
        mu: f64,
        sigma: f64,
    },
    Choice(Vec<Value>),
    Seed,
}

/// Smallest and largest `u` a quantile sees.
pub(super) const U_LO: f64 = 1.0 / (1u64 << 53) as f64;
pub(super) const U_HI: f64 = 1.0 - U_LO;

impl Marginal {
    pub(super) fn value(&self, u: f64) -> Value {
        match self {
            Marginal::Choice(v) => {
                let i = ((u * v.len() as f64) as usize).min(v.len() - 1);
                v[i].clone()
            }
            Marginal::Seed => unreachable!("seed values are not drawn from u"),
            _ => Value::from(self.number(u)),
        }
    }

    pub(super) fn number(&self, u: f64) -> f64 {
        let g = u.clamp(U_LO, U_HI);
        match *self {
            Marginal::Uniform { low, high } => {
                let v = (1.0 - u) * low + u * high;
                if v >= high {
                    high.next_down()
                } else {
                    v.max(low)
                }
            }
            Marginal::Normal { mean, sd } => mean + sd * norm_inv(g),
            Marginal::TruncatedNormal {
                mean,
                sd,
                low,
                high,
                upper,
                p0,
                mass,
            } => {
                // p0 + u mass (or, above the mean, p0 - u mass by the upper tail), kept
                // inside (0, 1) so the quantile is finite whatever the rounding.
                let z = if upper {
                    -norm_inv((p0 - g * mass).clamp(f64::MIN_POSITIVE, U_HI))
                } else {
                    norm_inv((p0 + g * mass).clamp(f64::MIN_POSITIVE, U_HI))
                };
                (mean + sd * z).clamp(low, high)
            }
            Marginal::LogNormal { mu, sigma } => libm::exp(mu + sigma * norm_inv(g)),
            Marginal::Choice(_) | Marginal::Seed => unreachable!("not a number"),
        }
    }
}
