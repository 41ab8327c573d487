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

mod invalid;
mod marginal;
mod mixing;
mod normal;
mod overrides;
mod permutation;
mod plan;
mod sampling;
mod spec;
#[cfg(test)]
mod tests;

use serde_json::Value;

use crate::validate::InvalidValue;

pub use normal::{norm_cdf, norm_inv};
pub use spec::{DisperseSpec, DispersionDefinition, KeySpec, ParamValue, Sampling};

use invalid::invalid;
use marginal::Marginal;
use mixing::{splitmix64, GOLDEN, SALT_LHS_PERM, SALT_SOBOL};
use permutation::IndexPermutation;
use plan::{plan, Plan};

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
}
