//! The overrides a case sets: (dotted key, value) pairs drawn from the plans, and the keys,
//! numeric keys and `choice` values every case shares.

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

use super::marginal::Marginal;
use super::plan::Target;
use super::Dispersion;

impl Dispersion {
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
