//! Monte Carlo dispersions: `[[disperse]]` tables that draw scenario keys from distributions,
//! sampled by plain pseudo-random numbers, Latin hypercube or an Owen-scrambled Sobol
//! sequence, each case a pure function of the study's seed and the case's index.
//!
//! A study file gives `samples`, `seed` and `sampling`, and one `[[disperse]]` table per
//! dispersed key (or vector of keys):
//!
//! ```toml
//! samples = 1000
//! seed = 7
//! sampling = "lhs"            # "random" (the default), "lhs" or "sobol"
//!
//! [[disperse]]
//! key = "vehicle.moving_mass_fraction"
//! dist = "uniform"
//! low = 0.4
//! high = 0.6
//!
//! [[disperse]]                # a vector form on scalar keys, one component each
//! key = ["initial.x_m", "initial.y_m"]
//! dist = "normal"
//! mean = [0, 0]
//! sd = [5, 5]
//!
//! [[disperse]]                # a vector form on one array-valued key
//! key = "environment.wind[0].velocity_m_s"
//! dist = "truncated_normal"
//! mean = [3, 0, 0]
//! sd = [1, 1, 0.2]
//! low = [0, -3, -1]
//! high = [6, 3, 1]
//!
//! [[disperse]]
//! key = "environment.turbulence.seed"
//! dist = "seed"
//! ```
//!
//! The distributions and the parameters each takes (all required, no others allowed):
//!
//! | `dist` | parameters | value |
//! | --- | --- | --- |
//! | `uniform` | `low`, `high` | uniform on `[low, high)` |
//! | `normal` | `mean`, `sd` (`sd >= 0`) | `mean + sd z` |
//! | `truncated_normal` | `mean`, `sd` (`> 0`), `low`, `high` (`-inf`/`inf` allowed) | `N(mean, sd)` restricted to `[low, high]` |
//! | `lognormal` | `mu`, `sigma` (`sigma >= 0`) | `exp(mu + sigma z)` |
//! | `choice` | `values` (any values) | one of `values`, each with probability `1/n` |
//! | `seed` | none | a fresh integer seed in `[0, 2^53)`, drawn from the case's seed |
//!
//! Numeric parameters are a number or an array of 2 or 3 numbers (the **vector form**: each
//! component drawn independently, numbers broadcast to every component). With `key` one
//! string and array parameters the key is set to the array of the components; with `key` a
//! list of strings each key gets one component (array parameters must then have one entry
//! per key). `choice` and `seed` with a key list draw each key independently.
//!
//! Sampling of case `k` (0-based) and dimension `d` (every scalar non-seed component is one
//! dimension, numbered in spec and component order):
//!
//! * `random`: `ChaCha8Rng` seeded with [`Dispersion::case_seed`]`(k)`, stream 0, one
//!   `next_u64` per dimension in order, its top 53 bits as `u`;
//! * `lhs`: `u = (perm_d(k) + jitter(seed, k, d)) / samples`, `perm_d` a permutation of
//!   `0..samples` keyed by `(seed, d)` and computed from `k` alone (an 8-round Feistel
//!   network on the smallest power of two of at least 4 that holds `samples`, SplitMix64
//!   round functions, cycle-walked back into `0..samples`), the jitter a SplitMix64 hash of
//!   `(seed, k, d)`: each of the `samples` strata of each dimension holds exactly one case,
//!   and nothing is stored per case (a study of 10^9 cases costs what one of ten does);
//! * `sobol`: `sobol_burley::sample(k, d, s)` with `s` a 32-bit hash of the seed, moved to the
//!   middle of its `2^-23` cell (so never 0); `sobol_burley` supports at most 2^16 = 65 536
//!   cases and 256 dimensions, and [`Dispersion::new`] refuses more.
//!
//! `seed` specs draw no dimension: their values come from a `ChaCha8Rng` seeded with the case
//! seed on stream 1, one `next_u64 >> 11` per seed value in spec order, so they are below
//! 2^53 and survive TOML's i64 and JSON readers that hold numbers as doubles.
//!
//! `u` becomes a value through the inverse CDF. The normal quantile is Acklam's rational
//! approximation (relative error 1.15e-9) refined by one Halley step on `libm`'s `erfc`, good
//! to a few ulps; `libm`'s `exp`, `log` and `erfc` are pure Rust, so a case's values are the
//! same bits on every platform. Before a quantile `u` is held to `[2^-53, 1 - 2^-53]`, so no
//! value is ever infinite (a normal draw is within about 8.2 sd of its mean).
//!
//! ```
//! use samara::dispersion::{DisperseSpec, Dispersion, KeySpec, ParamValue, Sampling};
//! let spec = DisperseSpec {
//!     key: KeySpec::One("vehicle.moving_mass_fraction".into()),
//!     dist: "uniform".into(),
//!     low: Some(ParamValue::Scalar(0.4)),
//!     high: Some(ParamValue::Scalar(0.6)),
//!     ..DisperseSpec::default()
//! };
//! let d = Dispersion::new(&[spec], Sampling::Lhs, 100, 7).unwrap();
//! let case = d.draw(3);
//! assert_eq!(case[0].0, "vehicle.moving_mass_fraction");
//! let x = case[0].1.as_f64().unwrap();
//! assert!((0.4..0.6).contains(&x));
//! assert_eq!(d.draw(3), Dispersion::new(&d.specs().to_vec(), Sampling::Lhs, 100, 7).unwrap().draw(3));
//! ```

use std::fmt;

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::validate::{compact, InvalidValue};

/// How the uniform numbers behind the draws are made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Sampling {
    /// Independent pseudo-random numbers (ChaCha8 per case).
    #[default]
    Random,
    /// Latin hypercube: every dimension stratified into `samples` equal strata, one case each.
    Lhs,
    /// An Owen-scrambled Sobol sequence (low discrepancy; at most 65 536 cases, 256 dimensions).
    Sobol,
}

impl Sampling {
    fn name(self) -> &'static str {
        match self {
            Sampling::Random => "random",
            Sampling::Lhs => "lhs",
            Sampling::Sobol => "sobol",
        }
    }
}

/// The `key` of a `[[disperse]]` table: one dotted scenario key, or a list of them.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(untagged)]
pub enum KeySpec {
    /// One key: a scalar value, or (with array parameters) the array of the components.
    One(String),
    /// Several scalar keys, one component each.
    Many(Vec<String>),
}

impl Default for KeySpec {
    fn default() -> Self {
        KeySpec::One(String::new())
    }
}

impl<'de> Deserialize<'de> for KeySpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = KeySpec;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a dotted scenario key or an array of them")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<KeySpec, E> {
                Ok(KeySpec::One(s.to_string()))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<KeySpec, A::Error> {
                let mut keys = Vec::new();
                while let Some(k) = seq.next_element::<String>()? {
                    keys.push(k);
                }
                Ok(KeySpec::Many(keys))
            }
        }
        d.deserialize_any(V)
    }
}

/// A numeric parameter: one number, or an array of 2 or 3 (the vector form).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// One number, used for every component.
    Scalar(f64),
    /// One number per component.
    Vector(Vec<f64>),
}

impl ParamValue {
    fn len(&self) -> Option<usize> {
        match self {
            ParamValue::Scalar(_) => None,
            ParamValue::Vector(v) => Some(v.len()),
        }
    }

    fn get(&self, c: usize) -> f64 {
        match self {
            ParamValue::Scalar(x) => *x,
            ParamValue::Vector(v) => v[c],
        }
    }

    fn text(&self) -> String {
        match self {
            ParamValue::Scalar(x) => compact(*x),
            ParamValue::Vector(v) => format!(
                "[{}]",
                v.iter().map(|x| compact(*x)).collect::<Vec<_>>().join(", ")
            ),
        }
    }
}

impl<'de> Deserialize<'de> for ParamValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ParamValue;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a number or an array of numbers")
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> Result<ParamValue, E> {
                Ok(ParamValue::Scalar(x))
            }
            fn visit_i64<E: de::Error>(self, x: i64) -> Result<ParamValue, E> {
                Ok(ParamValue::Scalar(x as f64))
            }
            fn visit_u64<E: de::Error>(self, x: u64) -> Result<ParamValue, E> {
                Ok(ParamValue::Scalar(x as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<ParamValue, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    v.push(x);
                }
                Ok(ParamValue::Vector(v))
            }
        }
        d.deserialize_any(V)
    }
}

impl From<f64> for ParamValue {
    fn from(x: f64) -> Self {
        ParamValue::Scalar(x)
    }
}

impl From<Vec<f64>> for ParamValue {
    fn from(v: Vec<f64>) -> Self {
        ParamValue::Vector(v)
    }
}

/// One `[[disperse]]` table as parsed: the key(s), the distribution's name and its
/// parameters. Which parameters a `dist` takes is checked by [`Dispersion::new`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct DisperseSpec {
    /// The dispersed key, or a list of scalar keys (one component each).
    pub key: KeySpec,
    /// `uniform`, `normal`, `truncated_normal`, `lognormal`, `choice` or `seed`.
    pub dist: String,
    /// Lower bound (`uniform`, `truncated_normal`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub low: Option<ParamValue>,
    /// Upper bound (`uniform`, `truncated_normal`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub high: Option<ParamValue>,
    /// Mean (`normal`, `truncated_normal`; before truncation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mean: Option<ParamValue>,
    /// Standard deviation (`normal`, `truncated_normal`; before truncation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sd: Option<ParamValue>,
    /// Mean of the logarithm (`lognormal`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mu: Option<ParamValue>,
    /// Standard deviation of the logarithm (`lognormal`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<ParamValue>,
    /// The values to choose from (`choice`), of whatever type the key takes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<Value>>,
}

/// The dispersion part of a study file: `samples`, `seed`, `sampling` and the `[[disperse]]`
/// tables. Other keys of the file are ignored, so the whole study table can be read into it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DispersionDefinition {
    /// Number of cases.
    pub samples: usize,
    /// The study seed.
    pub seed: u64,
    /// How the cases are sampled (default `random`).
    #[serde(default)]
    pub sampling: Sampling,
    /// The dispersed keys.
    #[serde(default)]
    pub disperse: Vec<DisperseSpec>,
}

/// A distribution of one scalar component, validated.
#[derive(Debug, Clone)]
enum Marginal {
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
const U_LO: f64 = 1.0 / (1u64 << 53) as f64;
const U_HI: f64 = 1.0 - U_LO;

impl Marginal {
    fn value(&self, u: f64) -> Value {
        match self {
            Marginal::Choice(v) => {
                let i = ((u * v.len() as f64) as usize).min(v.len() - 1);
                v[i].clone()
            }
            Marginal::Seed => unreachable!("seed values are not drawn from u"),
            _ => Value::from(self.number(u)),
        }
    }

    fn number(&self, u: f64) -> f64 {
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

/// Where a spec's components go.
#[derive(Debug, Clone)]
enum Target {
    /// One key, one scalar component.
    Scalar(String),
    /// One key set to the array of the components.
    Array(String),
    /// One key per component.
    Keys(Vec<String>),
}

/// A validated spec.
#[derive(Debug, Clone)]
struct Plan {
    target: Target,
    components: Vec<Marginal>,
    /// The first dimension of its components (unused for seeds).
    first_dim: usize,
}

/// A validated dispersion with its sampling plan: draws the overrides of any case.
#[derive(Debug, Clone)]
pub struct Dispersion {
    specs: Vec<DisperseSpec>,
    plans: Vec<Plan>,
    sampling: Sampling,
    samples: usize,
    seed: u64,
    dims: usize,
    /// LHS: one permutation of `0..samples` per dimension, each computed from the case.
    lhs: Vec<IndexPermutation>,
    sobol_seed: u32,
}

const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;
const SALT_LHS_PERM: u64 = 0x6C68_735F_7065_726D; // "lhs_perm"
const SALT_LHS_JITTER: u64 = 0x6A69_7474_6572_2121; // "jitter!!"
const SALT_SOBOL: u64 = 0x736F_626F_6C5F_5F5F; // "sobol___"

/// The SplitMix64 finaliser of `z + golden`: a bijection of u64 that mixes every bit.
fn splitmix64(z: u64) -> u64 {
    let mut z = z.wrapping_add(GOLDEN);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The top 53 bits of `x` as a number in [0, 1).
fn unit(x: u64) -> f64 {
    (x >> 11) as f64 * U_LO
}

/// Rounds of [`IndexPermutation`]'s Feistel network.
const FEISTEL_ROUNDS: usize = 8;

/// A keyed pseudo-random permutation of `0..n`, evaluated at one index in O(1) time and
/// memory: a Feistel network on `b`-bit numbers (`2^b` the smallest power of two of at least
/// 4 and `n`; the low half has `b / 2` bits, the high half the rest; round `r` XORs into one
/// half the SplitMix64 hash of the other half and the round's key, the halves alternating),
/// which is a bijection of `0..2^b`, restricted to `0..n` by cycle walking (applied again
/// until the value is below `n`: a bijection of `0..n`, since the walk from `i < n` follows
/// `i`'s own cycle; `2^b` is below `2n` for `n >= 3`, so on average under two passes).
#[derive(Debug, Clone)]
struct IndexPermutation {
    n: u64,
    lo_bits: u32,
    hi_bits: u32,
    keys: [u64; FEISTEL_ROUNDS],
}

impl IndexPermutation {
    fn new(n: u64, key: u64) -> Self {
        let bits = (64 - n.saturating_sub(1).leading_zeros()).max(2);
        let mut keys = [0; FEISTEL_ROUNDS];
        for (r, k) in keys.iter_mut().enumerate() {
            *k = splitmix64(key ^ (r as u64 + 1).wrapping_mul(GOLDEN));
        }
        Self {
            n,
            lo_bits: bits / 2,
            hi_bits: bits - bits / 2,
            keys,
        }
    }

    /// One pass of the network over `0..2^b`.
    fn feistel(&self, x: u64) -> u64 {
        let lo_mask = (1u64 << self.lo_bits) - 1;
        let hi_mask = (1u64 << self.hi_bits) - 1;
        let (mut lo, mut hi) = (x & lo_mask, x >> self.lo_bits);
        for (r, k) in self.keys.iter().enumerate() {
            if r % 2 == 0 {
                lo ^= splitmix64(hi ^ k) & lo_mask;
            } else {
                hi ^= splitmix64(lo ^ k) & hi_mask;
            }
        }
        (hi << self.lo_bits) | lo
    }

    /// The image of `i < n`.
    fn at(&self, i: u64) -> u64 {
        debug_assert!(i < self.n);
        let mut x = self.feistel(i);
        while x >= self.n {
            x = self.feistel(x);
        }
        x
    }
}

const DISTS: &str = "uniform, normal, truncated_normal, lognormal, choice, seed";
const PARAMS: [&str; 7] = ["low", "high", "mean", "sd", "mu", "sigma", "values"];

fn invalid(key: String, value: impl Shown, allowed: impl Into<String>) -> InvalidValue {
    InvalidValue {
        key,
        value: value.shown(),
        allowed: allowed.into(),
    }
}

/// A value as an error message shows it: numbers in [`compact`] form (never 300 digits).
trait Shown {
    fn shown(&self) -> String;
}

impl Shown for f64 {
    fn shown(&self) -> String {
        compact(*self)
    }
}

impl Shown for &str {
    fn shown(&self) -> String {
        self.to_string()
    }
}

impl Shown for String {
    fn shown(&self) -> String {
        self.clone()
    }
}

impl Shown for &String {
    fn shown(&self) -> String {
        self.to_string()
    }
}

impl Shown for usize {
    fn shown(&self) -> String {
        self.to_string()
    }
}

impl Shown for i32 {
    fn shown(&self) -> String {
        self.to_string()
    }
}

impl DisperseSpec {
    fn param(&self, name: &str) -> Option<&ParamValue> {
        match name {
            "low" => self.low.as_ref(),
            "high" => self.high.as_ref(),
            "mean" => self.mean.as_ref(),
            "sd" => self.sd.as_ref(),
            "mu" => self.mu.as_ref(),
            "sigma" => self.sigma.as_ref(),
            _ => None,
        }
    }

    fn has(&self, name: &str) -> bool {
        match name {
            "values" => self.values.is_some(),
            _ => self.param(name).is_some(),
        }
    }

    fn param_text(&self, name: &str) -> String {
        match name {
            "values" => serde_json::to_string(&self.values).unwrap_or_default(),
            _ => self.param(name).map(ParamValue::text).unwrap_or_default(),
        }
    }
}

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
fn plan(i: usize, s: &DisperseSpec, first_dim: usize) -> Result<Plan, InvalidValue> {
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

impl Dispersion {
    /// Validates every spec and prepares the sampling plan: O(dimensions) time and memory
    /// whatever `samples` (an `lhs` permutation is computed from the case, never stored).
    ///
    /// # Errors
    /// An [`InvalidValue`] naming the full key: `samples` when it is 0 (or, for `sobol`, above
    /// 65 536; for `lhs`, above 2^32); `disperse[i].dist` for an unknown dist;
    /// `disperse[i].<param>` for a parameter the dist does not take or lacks, an array of a
    /// length other than 2 or 3 or unlike the other parameters' or the key list's, a non-finite
    /// number, a negative or non-finite `sd`/`sigma` (`sd` of a truncated normal must be > 0),
    /// `high <= low`, a truncation window of no probability, parameters so large that a draw
    /// would be infinite, or an empty `values`; `disperse[i].sd[c]` (and so on) for component
    /// `c` of an array parameter; `disperse[i].key` (or `key[j]`) for an empty key or key
    /// list, or a key another spec already sets; `disperse[i]` for a spec beyond sobol's 256
    /// dimensions.
    pub fn new(
        specs: &[DisperseSpec],
        sampling: Sampling,
        samples: usize,
        seed: u64,
    ) -> Result<Self, InvalidValue> {
        if samples == 0 {
            return Err(invalid("samples".into(), 0, ">= 1"));
        }
        let max_samples: u64 = match sampling {
            Sampling::Random => u64::MAX,
            Sampling::Lhs => 1 << 32,
            Sampling::Sobol => 1 << 16,
        };
        if samples as u64 > max_samples {
            return Err(invalid(
                "samples".into(),
                samples,
                format!(
                    "1 to {max_samples} with sampling = \"{}\"{}",
                    sampling.name(),
                    match sampling {
                        Sampling::Sobol =>
                            " (the length of sobol_burley's sequence); use lhs or random beyond",
                        Sampling::Lhs => " (strata of at least 2^-32); use random beyond",
                        Sampling::Random => "",
                    }
                ),
            ));
        }
        let mut plans = Vec::with_capacity(specs.len());
        let mut dims = 0;
        let mut seen: Vec<(String, String)> = Vec::new();
        for (i, s) in specs.iter().enumerate() {
            let p = plan(i, s, dims)?;
            let keys: Vec<(String, String)> = match &s.key {
                KeySpec::One(key) => vec![(key.clone(), format!("disperse[{i}].key"))],
                KeySpec::Many(keys) => keys
                    .iter()
                    .enumerate()
                    .map(|(j, key)| (key.clone(), format!("disperse[{i}].key[{j}]")))
                    .collect(),
            };
            for (key, at) in keys {
                if let Some((_, first)) = seen.iter().find(|(k, _)| *k == key) {
                    return Err(invalid(
                        at,
                        &key,
                        format!("a key no other disperse table sets (`{first}` sets it)"),
                    ));
                }
                seen.push((key, format!("disperse[{i}].key")));
            }
            if !matches!(p.components[0], Marginal::Seed) {
                dims += p.components.len();
            }
            if sampling == Sampling::Sobol && dims > sobol_burley::NUM_DIMENSIONS as usize {
                return Err(invalid(
                    format!("disperse[{i}]"),
                    format!("dimensions {}..{}", p.first_dim, dims),
                    format!(
                        "at most {} scalar dimensions in all with sampling = \"sobol\"; \
                         use lhs or random",
                        sobol_burley::NUM_DIMENSIONS
                    ),
                ));
            }
            plans.push(p);
        }
        let lhs = if sampling == Sampling::Lhs {
            (0..dims)
                .map(|d| {
                    IndexPermutation::new(
                        samples as u64,
                        splitmix64(
                            splitmix64(seed ^ SALT_LHS_PERM) ^ (d as u64).wrapping_mul(GOLDEN),
                        ),
                    )
                })
                .collect()
        } else {
            Vec::new()
        };
        Ok(Self {
            specs: specs.to_vec(),
            plans,
            sampling,
            samples,
            seed,
            dims,
            lhs,
            sobol_seed: (splitmix64(seed ^ SALT_SOBOL) >> 32) as u32,
        })
    }

    /// Validates and prepares a [`DispersionDefinition`], as [`Dispersion::new`].
    ///
    /// # Errors
    /// As [`Dispersion::new`].
    pub fn from_definition(def: &DispersionDefinition) -> Result<Self, InvalidValue> {
        Self::new(&def.disperse, def.sampling, def.samples, def.seed)
    }

    /// The specs it was made from.
    pub fn specs(&self) -> &[DisperseSpec] {
        &self.specs
    }

    /// The sampling method.
    pub fn sampling(&self) -> Sampling {
        self.sampling
    }

    /// Number of cases.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The study seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Number of scalar dimensions drawn per case (`seed` specs draw none).
    pub fn dimensions(&self) -> usize {
        self.dims
    }

    /// The per-case seed, a pure function of (study seed, case): record it with the case.
    /// SplitMix64 of `seed ^ case * 0x9E3779B97F4A7C15`, so distinct cases of one study have
    /// distinct seeds. It seeds `random` sampling (stream 0) and `seed` values (stream 1).
    pub fn case_seed(&self, case: usize) -> u64 {
        splitmix64(self.seed ^ (case as u64).wrapping_mul(GOLDEN))
    }

    /// The uniform numbers in [0, 1) of case `case`, one per dimension (for tests and records).
    ///
    /// With `random` and `sobol` sampling a case does not depend on `samples` (a study made
    /// longer keeps its first cases); with `lhs` it does.
    ///
    /// # Panics
    /// If `case >= samples`.
    pub fn uniforms(&self, case: usize) -> Vec<f64> {
        assert!(
            case < self.samples,
            "case {case} of a dispersion of {} samples",
            self.samples
        );
        match self.sampling {
            Sampling::Random => {
                let mut rng = ChaCha8Rng::seed_from_u64(self.case_seed(case));
                rng.set_stream(0);
                (0..self.dims).map(|_| unit(rng.next_u64())).collect()
            }
            Sampling::Lhs => {
                let n = self.samples as f64;
                let jitter_key = splitmix64(self.seed ^ SALT_LHS_JITTER);
                (0..self.dims)
                    .map(|d| {
                        let p = self.lhs[d].at(case as u64) as f64;
                        let h = splitmix64(
                            splitmix64(jitter_key ^ (case as u64).wrapping_mul(GOLDEN))
                                ^ (d as u64).wrapping_mul(GOLDEN),
                        );
                        let mut u = (p + unit(h)) / n;
                        // Rounding may carry u across a stratum edge: step it back by ulps so
                        // that floor(u * samples) is exactly the stratum.
                        loop {
                            let s = (u * n).floor();
                            if s > p {
                                u = u.next_down();
                            } else if s < p {
                                u = u.next_up();
                            } else {
                                break u;
                            }
                        }
                    })
                    .collect()
            }
            Sampling::Sobol => (0..self.dims)
                .map(|d| {
                    // f32 in [0, 1) on a 2^-23 grid; the middle of its cell is never 0 and
                    // stays in every elementary interval the corner is in.
                    let x = sobol_burley::sample(case as u32, d as u32, self.sobol_seed);
                    f64::from(x) + 1.0 / (1u64 << 24) as f64
                })
                .collect(),
        }
    }

    /// The overrides of case `case`: (dotted key, value) pairs to set on the base scenario,
    /// in spec order. A pure function of (study seed, samples, sampling, specs, case): case k
    /// is bit-identical whether drawn alone, in any order, in any shard or on any thread.
    ///
    /// # Panics
    /// If `case >= samples`.
    pub fn draw(&self, case: usize) -> Vec<(String, Value)> {
        let u = self.uniforms(case);
        let mut seeds: Option<ChaCha8Rng> = None;
        let mut out = Vec::new();
        for plan in &self.plans {
            let values: Vec<Value> = plan
                .components
                .iter()
                .enumerate()
                .map(|(c, m)| match m {
                    Marginal::Seed => {
                        let rng = seeds.get_or_insert_with(|| {
                            let mut r = ChaCha8Rng::seed_from_u64(self.case_seed(case));
                            r.set_stream(1);
                            r
                        });
                        Value::from(rng.next_u64() >> 11)
                    }
                    _ => m.value(u[plan.first_dim + c]),
                })
                .collect();
            match &plan.target {
                Target::Scalar(k) => out.push((k.clone(), values.into_iter().next().unwrap())),
                Target::Array(k) => out.push((k.clone(), Value::Array(values))),
                Target::Keys(ks) => out.extend(ks.iter().cloned().zip(values)),
            }
        }
        out
    }

    /// True if the values drawn for `key` are always numbers (every dist but a `choice` of
    /// non-numbers; an array-valued key is not a number).
    pub fn numeric(&self, key: &str) -> bool {
        self.plans.iter().any(|plan| {
            let scalar = match &plan.target {
                Target::Scalar(k) => k == key,
                Target::Keys(ks) => ks.iter().any(|k| k == key),
                Target::Array(_) => false,
            };
            scalar
                && plan.components.iter().all(|m| match m {
                    Marginal::Choice(values) => values.iter().all(Value::is_number),
                    _ => true,
                })
        })
    }

    /// A text of everything that decides the draws (specs, sampling, samples, seed), for a
    /// study's fingerprint. With `lhs` it also names the permutation (`"lhs": "feistel8"`):
    /// the strata of an earlier samara came from a stored Fisher-Yates shuffle, so an `lhs`
    /// study begun by it is another study now, and a resume grows it (every case flies
    /// again) instead of mixing the two permutations' strata in one table.
    pub fn fingerprint_text(&self) -> String {
        let mut v = serde_json::json!({
            "specs": self.specs,
            "sampling": self.sampling,
            "samples": self.samples,
            "seed": self.seed,
        });
        if self.sampling == Sampling::Lhs {
            v["lhs"] = Value::from("feistel8");
        }
        v.to_string()
    }

    /// The `choice` specs: (spec index, key, the values it chooses from), one per key (a key
    /// list gives each key), in spec order; for a study to read, before any case, the input
    /// files that chosen values name.
    pub fn choices(&self) -> Vec<(usize, &str, &[Value])> {
        let mut out = Vec::new();
        for (i, plan) in self.plans.iter().enumerate() {
            let keys: Vec<&str> = match &plan.target {
                Target::Scalar(k) | Target::Array(k) => vec![k.as_str()],
                Target::Keys(ks) => ks.iter().map(String::as_str).collect(),
            };
            for (c, m) in plan.components.iter().enumerate() {
                if let (Marginal::Choice(values), Some(k)) = (m, keys.get(c).or(keys.first())) {
                    out.push((i, *k, values.as_slice()));
                }
            }
        }
        out
    }

    /// The keys every case sets, in order (for table columns; vector specs give one per key).
    pub fn keys(&self) -> Vec<String> {
        let mut out = Vec::new();
        for plan in &self.plans {
            match &plan.target {
                Target::Scalar(k) | Target::Array(k) => out.push(k.clone()),
                Target::Keys(ks) => out.extend(ks.iter().cloned()),
            }
        }
        out
    }
}

/// The standard normal CDF, `erfc(-x / sqrt 2) / 2` (libm's erfc: accurate in the tails).
pub fn norm_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

/// The standard normal quantile `Phi^-1(p)` for `p` in (0, 1) (`-inf` at 0, `inf` at 1, NaN
/// outside): P. J. Acklam's rational approximation (relative error below 1.15e-9), refined
/// by one Halley step on [`norm_cdf`], after which it is good to a few ulps. Computed on the
/// lower half (`p <= 1/2`, with `1 - p` exact above) so the tails keep their precision.
pub fn norm_inv(p: f64) -> f64 {
    if p.is_nan() || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if p == 0.0 {
        return f64::NEG_INFINITY;
    }
    if p == 1.0 {
        return f64::INFINITY;
    }
    if p > 0.5 {
        return -norm_inv_lower(1.0 - p);
    }
    norm_inv_lower(p)
}

/// `Phi^-1(p)` for `0 < p <= 1/2`.
fn norm_inv_lower(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_671_010_229_528,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let x = if p < 0.02425 {
        let q = (-2.0 * libm::log(p)).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    };
    // One Halley step on f(x) = Phi(x) - p: f' = phi(x), f''/f' = -x.
    let e = norm_cdf(x) - p;
    let u = e * (2.0 * std::f64::consts::PI).sqrt() * libm::exp(0.5 * x * x);
    let refined = x - u / (1.0 + 0.5 * x * u);
    if refined.is_finite() {
        refined
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn lhs_fills_every_stratum_once() {
        for n in [1, 2, 7, 1000, 4097] {
            let specs = [
                uniform("a", 0.0, 1.0),
                DisperseSpec {
                    key: KeySpec::Many(vec!["b".into(), "c".into(), "d".into()]),
                    ..normal("", 0.0, 1.0)
                },
            ];
            let d = Dispersion::new(&specs, Sampling::Lhs, n, 11).unwrap();
            assert_eq!(d.dimensions(), 4);
            let mut hit = vec![vec![0u32; n]; 4];
            for k in 0..n {
                for (dim, u) in d.uniforms(k).into_iter().enumerate() {
                    assert!((0.0..1.0).contains(&u));
                    hit[dim][(u * n as f64).floor() as usize] += 1;
                }
            }
            assert!(hit.iter().flatten().all(|&h| h == 1), "n = {n}");
            // The dimensions are not the same permutation.
            if n > 2 {
                let col = |dim: usize| -> Vec<u64> {
                    (0..n)
                        .map(|k| (d.uniforms(k)[dim] * n as f64) as u64)
                        .collect()
                };
                assert_ne!(col(0), col(1));
            }
        }
    }

    #[test]
    fn the_index_permutation_is_a_bijection_of_every_size() {
        for n in (1..=300).chain([511, 512, 513, 4097, 65_537]) {
            for key in [0, 1, 0xDEAD_BEEF] {
                let p = IndexPermutation::new(n, key);
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let j = p.at(i);
                    assert!(j < n, "n = {n}: {i} -> {j}");
                    assert!(!seen[j as usize], "n = {n}, key {key}: {j} twice");
                    seen[j as usize] = true;
                }
            }
        }
        // Other keys, other permutations.
        let image = |key| {
            (0..1000)
                .map(|i| IndexPermutation::new(1000, key).at(i))
                .collect::<Vec<_>>()
        };
        assert_ne!(image(1), image(2));
    }

    /// Spearman's rank correlation of two permutations of `0..n` given as ranks.
    fn rank_correlation(a: &[u64], b: &[u64]) -> f64 {
        let n = a.len() as f64;
        let d2: f64 = a
            .iter()
            .zip(b)
            .map(|(&x, &y)| (x as f64 - y as f64).powi(2))
            .sum();
        1.0 - 6.0 * d2 / (n * (n * n - 1.0))
    }

    #[test]
    fn lhs_dimensions_are_independent_permutations() {
        // Rank correlations between dimensions and with the case index are those of random
        // permutations (sd 1 / sqrt(n - 1)), and every pair of dimensions fills an 8 x 8 grid
        // of cells evenly (chi-square with 63 degrees of freedom below its 0.1 % point, 103.4).
        let n = 6400;
        let specs: Vec<DisperseSpec> = (0..4)
            .map(|i| uniform(&format!("k{i}"), 0.0, 1.0))
            .collect();
        for seed in [0, 5] {
            let d = Dispersion::new(&specs, Sampling::Lhs, n, seed).unwrap();
            let cols: Vec<Vec<u64>> = (0..4)
                .map(|dim| {
                    (0..n)
                        .map(|k| (d.uniforms(k)[dim] * n as f64) as u64)
                        .collect()
                })
                .collect();
            let index: Vec<u64> = (0..n as u64).collect();
            let limit = 4.0 / (n as f64 - 1.0).sqrt();
            for a in 0..4 {
                let r = rank_correlation(&cols[a], &index);
                assert!(r.abs() < limit, "seed {seed}: dimension {a} against k: {r}");
                for b in a + 1..4 {
                    let r = rank_correlation(&cols[a], &cols[b]);
                    assert!(r.abs() < limit, "seed {seed}: dimensions {a}, {b}: {r}");
                    let mut cells = [0u32; 64];
                    for k in 0..n {
                        cells[(cols[a][k] * 8 / n as u64 * 8 + cols[b][k] * 8 / n as u64)
                            as usize] += 1;
                    }
                    let e = n as f64 / 64.0;
                    let chi2: f64 = cells.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
                    assert!(
                        chi2 < 103.4,
                        "seed {seed}: dimensions {a}, {b}: chi2 = {chi2}"
                    );
                }
            }
        }
    }

    #[test]
    fn lhs_of_the_most_samples_holds_nothing_per_case() {
        // 2^32 cases of 6 dimensions: a stored permutation would be 96 GiB; the computed one
        // draws any case at once, and distinct cases fall in distinct strata.
        let n = 1usize << 32;
        let specs: Vec<DisperseSpec> = (0..6)
            .map(|i| uniform(&format!("k{i}"), 0.0, 1.0))
            .collect();
        let d = Dispersion::new(&specs, Sampling::Lhs, n, 9).unwrap();
        let cases: Vec<usize> = (0..2000)
            .map(|j| (splitmix64(j) % n as u64) as usize)
            .chain([0, 1, n - 2, n - 1])
            .collect();
        for dim in 0..6 {
            let mut strata: Vec<u64> = cases
                .iter()
                .map(|&k| {
                    let u = d.uniforms(k)[dim];
                    assert!((0.0..1.0).contains(&u));
                    (u * n as f64).floor() as u64
                })
                .collect();
            let mut ks = cases.clone();
            ks.sort_unstable();
            ks.dedup();
            strata.sort_unstable();
            strata.dedup();
            assert_eq!(
                strata.len(),
                ks.len(),
                "two cases share a stratum of dimension {dim}"
            );
        }
        assert!(Dispersion::new(&specs, Sampling::Lhs, n + 1, 9).is_err());
    }

    #[test]
    fn sobol_is_a_net() {
        // Any two-dimensional projection of the first 2^m points of dimensions 0 and 1 puts
        // exactly one point in each elementary box of 2^a x 2^(m-a), for every a.
        let specs = [uniform("a", 0.0, 1.0), uniform("b", 0.0, 1.0)];
        for m in [4u32, 8, 10, 12] {
            let n = 1usize << m;
            let d = Dispersion::new(&specs, Sampling::Sobol, n, 5).unwrap();
            let pts: Vec<Vec<f64>> = (0..n).map(|k| d.uniforms(k)).collect();
            for a in 0..=m {
                let (nx, ny) = (1usize << a, 1usize << (m - a));
                let mut hit = vec![0u32; n];
                for p in &pts {
                    let i = (p[0] * nx as f64) as usize;
                    let j = (p[1] * ny as f64) as usize;
                    hit[i * ny + j] += 1;
                }
                assert!(hit.iter().all(|&h| h == 1), "m = {m}, {nx} x {ny} boxes");
            }
        }
        // Random sampling is not (with overwhelming probability).
        let d = Dispersion::new(&specs, Sampling::Random, 256, 5).unwrap();
        let mut hit = vec![0u32; 256];
        for k in 0..256 {
            let u = d.uniforms(k);
            hit[(u[0] * 16.0) as usize * 16 + (u[1] * 16.0) as usize] += 1;
        }
        assert!(hit.iter().any(|&h| h != 1));
    }

    #[test]
    fn draws_are_pure_functions_of_the_case() {
        let specs = vec![
            uniform("a", 0.0, 1.0),
            normal("b", 0.0, 1.0),
            DisperseSpec {
                values: Some(vec![Value::from("x"), Value::from(2), Value::from(true)]),
                ..spec("c", "choice")
            },
            spec("d", "seed"),
            DisperseSpec {
                key: KeySpec::One("e".into()),
                mean: vecp(&[0.0, 1.0, 2.0]),
                sd: num(1.0),
                ..spec("", "normal")
            },
        ];
        for sampling in [Sampling::Random, Sampling::Lhs, Sampling::Sobol] {
            let n = 300;
            let one = Dispersion::new(&specs, sampling, n, 99).unwrap();
            let two = Dispersion::new(&specs, sampling, n, 99).unwrap();
            let forward: Vec<_> = (0..n).map(|k| one.draw(k)).collect();
            let mut backward: Vec<_> = (0..n).rev().map(|k| two.draw(k)).collect();
            backward.reverse();
            assert_eq!(forward, backward, "{sampling:?}");
            // Bit-identical, not just equal as numbers.
            let bits = |c: &Vec<(String, Value)>| serde_json::to_string(c).unwrap();
            assert!(forward
                .iter()
                .zip(&backward)
                .all(|(a, b)| bits(a) == bits(b)));
            // Four threads, each taking every fourth case, from fresh objects.
            let threaded: Vec<Vec<(usize, Case)>> = std::thread::scope(|s| {
                let handles: Vec<_> = (0..4)
                    .map(|t| {
                        let specs = &specs;
                        s.spawn(move || {
                            let d = Dispersion::new(specs, sampling, n, 99).unwrap();
                            (t..n).step_by(4).map(|k| (k, d.draw(k))).collect()
                        })
                    })
                    .collect();
                handles.into_iter().map(|h| h.join().unwrap()).collect()
            });
            for (k, c) in threaded.into_iter().flatten() {
                assert_eq!(c, forward[k], "{sampling:?} case {k}");
            }
            // Shared across threads too.
            std::thread::scope(|s| {
                for t in 0..2 {
                    let (one, forward) = (&one, &forward);
                    s.spawn(move || {
                        for k in (t..n).step_by(2) {
                            assert_eq!(one.draw(k), forward[k]);
                        }
                    });
                }
            });
            // Another seed, other draws.
            let other = Dispersion::new(&specs, sampling, n, 100).unwrap();
            let differ = (0..n).filter(|&k| other.draw(k) != forward[k]).count();
            assert_eq!(differ, n, "{sampling:?}");
            assert_ne!(one.case_seed(0), other.case_seed(0));
        }
    }

    #[test]
    fn random_and_sobol_cases_do_not_depend_on_samples() {
        let specs = [normal("a", 0.0, 1.0), uniform("b", 0.0, 1.0)];
        for sampling in [Sampling::Random, Sampling::Sobol] {
            let short = Dispersion::new(&specs, sampling, 10, 1).unwrap();
            let long = Dispersion::new(&specs, sampling, 1000, 1).unwrap();
            for k in 0..10 {
                assert_eq!(short.draw(k), long.draw(k));
            }
        }
    }

    #[test]
    fn case_seeds_are_distinct_and_seeds_are_fresh() {
        let d = Dispersion::new(
            &[
                spec("environment.turbulence.seed", "seed"),
                DisperseSpec {
                    key: KeySpec::Many(vec!["s1".into(), "s2".into()]),
                    ..spec("", "seed")
                },
            ],
            Sampling::Lhs,
            5000,
            3,
        )
        .unwrap();
        assert_eq!(d.dimensions(), 0);
        assert_eq!(d.keys(), ["environment.turbulence.seed", "s1", "s2"]);
        let mut case_seeds: Vec<u64> = (0..5000).map(|k| d.case_seed(k)).collect();
        let mut seeds: Vec<u64> = (0..5000)
            .flat_map(|k| d.draw(k))
            .map(|(_, v)| v.as_u64().unwrap())
            .collect();
        assert!(seeds.iter().all(|&s| s < 1 << 53));
        // Their top bits are spread (a draw, not a counter).
        assert!(seeds.iter().filter(|&&s| s >= 1 << 52).count() > 7000);
        case_seeds.sort_unstable();
        case_seeds.dedup();
        assert_eq!(case_seeds.len(), 5000);
        seeds.sort_unstable();
        seeds.dedup();
        assert_eq!(seeds.len(), 15_000);
    }

    #[test]
    fn vector_forms_set_arrays_or_one_key_per_component() {
        let specs = [
            DisperseSpec {
                key: KeySpec::One("environment.wind[0].velocity_m_s".into()),
                mean: vecp(&[3.0, 0.0, -1.0]),
                sd: vecp(&[1.0, 0.5, 0.0]),
                ..spec("", "normal")
            },
            DisperseSpec {
                key: KeySpec::Many(vec!["initial.x_m".into(), "initial.y_m".into()]),
                low: vecp(&[-10.0, 100.0]),
                high: vecp(&[10.0, 200.0]),
                ..spec("", "uniform")
            },
            DisperseSpec {
                key: KeySpec::Many(vec!["p".into(), "q".into()]),
                sd: num(2.0),
                mean: num(5.0),
                ..spec("", "normal")
            },
        ];
        let d = Dispersion::new(&specs, Sampling::Random, 2000, 8).unwrap();
        assert_eq!(d.dimensions(), 7);
        assert_eq!(
            d.keys(),
            [
                "environment.wind[0].velocity_m_s",
                "initial.x_m",
                "initial.y_m",
                "p",
                "q"
            ]
        );
        let mut sum = [0.0; 7];
        for k in 0..2000 {
            let c = d.draw(k);
            assert_eq!(c.len(), 5);
            let keys: Vec<&str> = c.iter().map(|(k, _)| k.as_str()).collect();
            assert_eq!(keys, d.keys());
            let w = c[0].1.as_array().unwrap();
            assert_eq!(w.len(), 3);
            assert_eq!(w[2].as_f64().unwrap(), -1.0, "sd 0 gives the mean");
            let x = c[1].1.as_f64().unwrap();
            let y = c[2].1.as_f64().unwrap();
            assert!((-10.0..10.0).contains(&x) && (100.0..200.0).contains(&y));
            let vals = [
                w[0].as_f64().unwrap(),
                w[1].as_f64().unwrap(),
                w[2].as_f64().unwrap(),
                x,
                y,
                c[3].1.as_f64().unwrap(),
                c[4].1.as_f64().unwrap(),
            ];
            for (s, v) in sum.iter_mut().zip(vals) {
                *s += v / 2000.0;
            }
        }
        let want = [3.0, 0.0, -1.0, 0.0, 150.0, 5.0, 5.0];
        let tol = [0.1, 0.05, 1e-9, 0.6, 3.0, 0.2, 0.2];
        for j in 0..7 {
            assert!((sum[j] - want[j]).abs() <= tol[j], "mean {j}: {}", sum[j]);
        }
        // The components are independent: the two scalar keys are not the same draw.
        let c = d.draw(0);
        assert_ne!(c[3].1, c[4].1);
    }

    #[test]
    fn choice_picks_listed_values_evenly() {
        let values = vec![
            Value::from("calm"),
            Value::from(3.5),
            Value::from(vec![1, 2]),
        ];
        let n = 30_000;
        for sampling in [Sampling::Random, Sampling::Lhs, Sampling::Sobol] {
            let n = if sampling == Sampling::Sobol {
                1 << 15
            } else {
                n
            };
            let d = Dispersion::new(
                &[DisperseSpec {
                    values: Some(values.clone()),
                    ..spec("environment.preset", "choice")
                }],
                sampling,
                n,
                21,
            )
            .unwrap();
            let mut counts = [0usize; 3];
            for k in 0..n {
                let (_, v) = d.draw(k).pop().unwrap();
                let i = values.iter().position(|x| *x == v).expect("a listed value");
                counts[i] += 1;
            }
            for c in counts {
                let f = c as f64 / n as f64;
                // 5 sigma of a binomial with p = 1/3.
                assert!((f - 1.0 / 3.0).abs() < 5.0 * (2.0 / 9.0 / n as f64).sqrt());
            }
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

    fn err(specs: &[DisperseSpec]) -> InvalidValue {
        Dispersion::new(specs, Sampling::Random, 10, 0).unwrap_err()
    }

    #[test]
    fn bad_inputs_name_their_key() {
        let ok = uniform("a", 0.0, 1.0);
        let cases: Vec<(Vec<DisperseSpec>, &str)> = vec![
            (vec![ok.clone(), normal("b", 0.0, -1.0)], "disperse[1].sd"),
            (vec![normal("b", 0.0, f64::NAN)], "disperse[0].sd"),
            (vec![normal("b", 0.0, f64::INFINITY)], "disperse[0].sd"),
            (vec![normal("b", f64::INFINITY, 1.0)], "disperse[0].mean"),
            (vec![lognormal("b", 0.0, -0.1)], "disperse[0].sigma"),
            (vec![lognormal("b", 0.0, f64::NAN)], "disperse[0].sigma"),
            (vec![lognormal("b", 700.0, 10.0)], "disperse[0].sigma"),
            (vec![normal("b", 0.0, 1e308)], "disperse[0].sd"),
            (vec![spec("b", "gamma")], "disperse[0].dist"),
            (
                vec![ok.clone(), uniform("a2", 0.0, 1.0), uniform("c", 1.0, 1.0)],
                "disperse[2].high",
            ),
            (
                vec![ok.clone(), uniform("a2", 0.0, 1.0), uniform("c", 2.0, 1.0)],
                "disperse[2].high",
            ),
            (vec![uniform("c", f64::NAN, 1.0)], "disperse[0].low"),
            (vec![truncated("c", 0.0, 1.0, 1.0, 0.5)], "disperse[0].high"),
            (vec![truncated("c", 0.0, 0.0, 0.0, 1.0)], "disperse[0].sd"),
            (
                vec![truncated("c", 0.0, 1.0, 40.0, 41.0)],
                "disperse[0].low",
            ),
            (
                vec![truncated("c", 0.0, 1.0, f64::INFINITY, f64::INFINITY)],
                "disperse[0].low",
            ),
            (
                vec![DisperseSpec {
                    sd: num(1.0),
                    ..uniform("c", 0.0, 1.0)
                }],
                "disperse[0].sd",
            ),
            (
                vec![DisperseSpec {
                    values: Some(vec![Value::from(1)]),
                    ..normal("c", 0.0, 1.0)
                }],
                "disperse[0].values",
            ),
            (
                vec![DisperseSpec {
                    mean: num(0.0),
                    ..spec("c", "seed")
                }],
                "disperse[0].mean",
            ),
            (
                vec![DisperseSpec {
                    high: None,
                    ..uniform("c", 0.0, 1.0)
                }],
                "disperse[0].high",
            ),
            (vec![spec("c", "lognormal")], "disperse[0].mu"),
            (vec![spec("c", "choice")], "disperse[0].values"),
            (
                vec![DisperseSpec {
                    values: Some(vec![]),
                    ..spec("c", "choice")
                }],
                "disperse[0].values",
            ),
            (
                vec![DisperseSpec {
                    mean: vecp(&[0.0, 0.0]),
                    sd: vecp(&[1.0, 1.0, 1.0]),
                    ..spec("w", "normal")
                }],
                "disperse[0].sd",
            ),
            (
                vec![DisperseSpec {
                    mean: vecp(&[0.0, 0.0, 0.0, 0.0]),
                    sd: num(1.0),
                    ..spec("w", "normal")
                }],
                "disperse[0].mean",
            ),
            (
                vec![DisperseSpec {
                    mean: vecp(&[0.0]),
                    sd: num(1.0),
                    ..spec("w", "normal")
                }],
                "disperse[0].mean",
            ),
            (
                vec![DisperseSpec {
                    key: KeySpec::Many(vec!["x".into(), "y".into()]),
                    mean: vecp(&[0.0, 0.0, 0.0]),
                    sd: num(1.0),
                    ..spec("", "normal")
                }],
                "disperse[0].mean",
            ),
            (
                vec![DisperseSpec {
                    mean: vecp(&[0.0, 0.0]),
                    sd: vecp(&[1.0, -1.0]),
                    ..spec("w", "normal")
                }],
                "disperse[0].sd[1]",
            ),
            (
                vec![DisperseSpec {
                    low: vecp(&[0.0, 5.0]),
                    high: vecp(&[1.0, 5.0]),
                    ..spec("w", "uniform")
                }],
                "disperse[0].high[1]",
            ),
            (
                vec![DisperseSpec {
                    key: KeySpec::Many(vec![]),
                    ..normal("", 0.0, 1.0)
                }],
                "disperse[0].key",
            ),
            (
                vec![DisperseSpec {
                    key: KeySpec::Many(vec!["x".into(), "".into()]),
                    ..normal("", 0.0, 1.0)
                }],
                "disperse[0].key[1]",
            ),
            (vec![normal("", 0.0, 1.0)], "disperse[0].key"),
            (
                vec![
                    ok.clone(),
                    DisperseSpec {
                        key: KeySpec::Many(vec!["x".into(), "a".into()]),
                        ..normal("", 0.0, 1.0)
                    },
                ],
                "disperse[1].key[1]",
            ),
        ];
        for (specs, key) in cases {
            let e = err(&specs);
            assert_eq!(e.key, key, "{e}");
            assert!(!e.allowed.is_empty());
        }
        // samples.
        let e = Dispersion::new(std::slice::from_ref(&ok), Sampling::Lhs, 0, 0).unwrap_err();
        assert_eq!(e.key, "samples");
        let e = Dispersion::new(std::slice::from_ref(&ok), Sampling::Sobol, 65_537, 0).unwrap_err();
        assert_eq!(e.key, "samples");
        assert!(Dispersion::new(std::slice::from_ref(&ok), Sampling::Sobol, 65_536, 0).is_ok());
        // Sobol's 256 dimensions: 85 three-vectors fit, an 86th does not.
        let wind = |i: usize| DisperseSpec {
            mean: vecp(&[0.0, 0.0, 0.0]),
            sd: num(1.0),
            ..spec(&format!("w{i}"), "normal")
        };
        let mut specs: Vec<_> = (0..85).map(wind).collect();
        specs.push(ok.clone());
        assert!(Dispersion::new(&specs, Sampling::Sobol, 10, 0).is_ok());
        specs.push(uniform("b", 0.0, 1.0));
        let e = Dispersion::new(&specs, Sampling::Sobol, 10, 0).unwrap_err();
        assert_eq!(e.key, "disperse[86]");
        assert!(Dispersion::new(&specs, Sampling::Lhs, 10, 0).is_ok());
        // Edge values that are fine.
        assert!(Dispersion::new(&[normal("a", 0.0, 0.0)], Sampling::Random, 1, 0).is_ok());
        assert!(Dispersion::new(&[lognormal("a", 0.0, 0.0)], Sampling::Random, 1, 0).is_ok());
        assert!(Dispersion::new(&[], Sampling::Sobol, 1, 0).is_ok());
    }

    #[test]
    fn the_toml_form_parses() {
        let text = r#"
            samples = 64
            seed = 7
            sampling = "sobol"
            name = "other study keys are ignored here"

            [[disperse]]
            key = "vehicle.moving_mass_fraction"
            dist = "uniform"
            low = 0.4
            high = 0.6

            [[disperse]]
            key = ["initial.x_m", "initial.y_m"]
            dist = "normal"
            mean = [0, 0]
            sd = [5, 5]

            [[disperse]]
            key = "environment.wind[0].velocity_m_s"
            dist = "truncated_normal"
            mean = [3, 0, 0]
            sd = [1, 1, 0.2]
            low = [0, -3, -1]
            high = [6, 3, 1]

            [[disperse]]
            key = "vehicle.mass_kg"
            dist = "lognormal"
            mu = -1.2
            sigma = 0.05

            [[disperse]]
            key = "environment.wind[0].kind"
            dist = "choice"
            values = ["steady", "shear"]

            [[disperse]]
            key = "environment.turbulence.seed"
            dist = "seed"
        "#;
        let def: DispersionDefinition = toml::from_str(text).unwrap();
        assert_eq!(def.sampling, Sampling::Sobol);
        assert_eq!(def.disperse.len(), 6);
        assert_eq!(def.disperse[1].mean, vecp(&[0.0, 0.0]));
        assert_eq!(
            def.disperse[1].key,
            KeySpec::Many(vec!["initial.x_m".into(), "initial.y_m".into()])
        );
        let d = Dispersion::from_definition(&def).unwrap();
        assert_eq!(d.dimensions(), 1 + 2 + 3 + 1 + 1);
        let c = d.draw(5);
        assert_eq!(c.len(), 7);
        assert_eq!(
            c.iter().map(|(k, _)| k.clone()).collect::<Vec<_>>(),
            d.keys()
        );
        assert!(c[4].1.is_number());
        assert!(["steady", "shear"].contains(&c[5].1.as_str().unwrap()));
        assert!(c[6].1.is_u64());
        // The spec round-trips through JSON, and serialises in the same form.
        let json = serde_json::to_string(&def).unwrap();
        let back: DispersionDefinition = serde_json::from_str(&json).unwrap();
        assert_eq!(back, def);
        // Default sampling; unknown fields in a table, bad types.
        let def: DispersionDefinition = toml::from_str("samples = 2\nseed = 0").unwrap();
        assert_eq!(def.sampling, Sampling::Random);
        let bad = "samples = 2\nseed = 0\n[[disperse]]\nkey = \"a\"\ndist = \"normal\"\nmean = 0\nsd = 1\nstd = 2";
        let e = toml::from_str::<DispersionDefinition>(bad).unwrap_err();
        assert!(e.to_string().contains("std"), "{e}");
        let bad = "samples = 2\nseed = 0\n[[disperse]]\nkey = \"a\"\ndist = \"normal\"\nmean = \"zero\"\nsd = 1";
        let e = toml::from_str::<DispersionDefinition>(bad).unwrap_err();
        assert!(e.to_string().contains("a number or an array"), "{e}");
        let bad = "samples = 2\nseed = 0\nsampling = \"halton\"";
        assert!(toml::from_str::<DispersionDefinition>(bad).is_err());
    }
}
