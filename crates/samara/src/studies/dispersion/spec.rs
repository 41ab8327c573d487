//! The `[[disperse]]` tables as parsed: the sampling method, the key(s), the numeric
//! parameters (a number or the vector form) and the whole dispersion part of a study file.

use std::fmt;

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::validate::compact;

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
    pub(super) fn name(self) -> &'static str {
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
    pub(super) fn len(&self) -> Option<usize> {
        match self {
            ParamValue::Scalar(_) => None,
            ParamValue::Vector(v) => Some(v.len()),
        }
    }

    pub(super) fn get(&self, c: usize) -> f64 {
        match self {
            ParamValue::Scalar(x) => *x,
            ParamValue::Vector(v) => v[c],
        }
    }

    pub(super) fn text(&self) -> String {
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
/// parameters. Which parameters a `dist` takes is checked by
/// [`Dispersion::new`](super::Dispersion::new).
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

impl DisperseSpec {
    pub(super) fn param(&self, name: &str) -> Option<&ParamValue> {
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

    pub(super) fn has(&self, name: &str) -> bool {
        match name {
            "values" => self.values.is_some(),
            _ => self.param(name).is_some(),
        }
    }

    pub(super) fn param_text(&self, name: &str) -> String {
        match name {
            "values" => serde_json::to_string(&self.values).unwrap_or_default(),
            _ => self.param(name).map(ParamValue::text).unwrap_or_default(),
        }
    }
}
