//! The bounds on every size-driven input, in one place: each input that sets how much memory
//! or how many threads a call takes (threads, cases held in memory, grid points, particles,
//! turbulence modes, the nesting depth of a value) passes [`Bound::check`] before anything is
//! allocated, and the error names the key, the value and the bound with what it protects.
//!
//! ```
//! use samara::limits::THREADS;
//! assert!(THREADS.check("threads", 4).is_ok());
//! let e = THREADS.check("threads", 1_000_000).unwrap_err();
//! assert_eq!(e.key, "threads");
//! assert!(e.allowed.starts_with("[1, 65535]"), "{}", e.allowed);
//! ```

use crate::validate::InvalidValue;

/// An inclusive range a count must lie in, and what the upper end protects.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bound {
    /// The smallest allowed count.
    pub min: usize,
    /// The largest allowed count.
    pub max: usize,
    /// Why the bound is there (what exceeding it would cost), for the error.
    pub why: &'static str,
}

impl Bound {
    /// Fails naming `key`, `n` and the bound unless `min <= n <= max`.
    pub fn check(&self, key: &str, n: usize) -> Result<(), InvalidValue> {
        self.check_u128(key, n as u128)
    }

    /// [`Bound::check`] for a count that may not fit a `usize` (a product of counts).
    pub fn check_u128(&self, key: &str, n: u128) -> Result<(), InvalidValue> {
        if n >= self.min as u128 && n <= self.max as u128 {
            Ok(())
        } else {
            Err(InvalidValue {
                key: key.to_string(),
                value: n.to_string(),
                allowed: format!("[{}, {}]: {}", self.min, self.max, self.why),
            })
        }
    }
}

/// Worker threads of a pool (`--threads`, Python's `threads=`).
pub const THREADS: Bound = Bound {
    min: 1,
    max: 65_535,
    why: "worker threads of one process (each reserves a stack)",
};

/// Cases one in-memory batch flies and returns at once (Python's `run_batch`, a study's
/// rows held in memory): about 1 kB a row, so at most about 10 GB.
pub const BATCH_CASES: Bound = Bound {
    min: 0,
    max: 10_000_000,
    why: "cases one in-memory batch holds (about 1 kB a row); run larger studies with `samara sweep --summaries-only` or in slices",
};

/// Flights of one reachable-set job (phases x sizes, per fraction).
pub const REACHABLE_FLIGHTS: Bound = Bound {
    min: 1,
    max: 1_000_000,
    why: "flights of one reachable set (phases x sizes; each keeps its scenario in memory)",
};

/// Particles of the particle-swarm optimiser.
pub const PARTICLES: Bound = Bound {
    min: 2,
    max: 100_000,
    why: "particles of the swarm (each flies once per iteration and keeps its vectors)",
};

/// Fourier modes of every turbulence component of one scenario together (each mode costs
/// about 0.9 kB over its two sets, and 2 ns a sample): four components of the most modes.
pub const TURBULENCE_MODES: Bound = Bound {
    min: 0,
    max: 16_384,
    why: "Fourier modes of all turbulence components together (about 0.9 kB each, so the fields take at most about 15 MB)",
};

/// Nesting depth of a value converted to scenario data (Python values, JSON): deep enough
/// for every scenario (a wind table's rows are 4 levels down), shallow enough that the
/// recursive converters cannot overflow the stack.
pub const VALUE_DEPTH: Bound = Bound {
    min: 0,
    max: 64,
    why: "nesting depth of a scenario value (scenario data is at most a few levels deep)",
};

/// The largest seed: the files seeds are written to (TOML) hold signed 64-bit integers, so a
/// larger seed could be used but not read back.
pub const MAX_SEED: u64 = i64::MAX as u64;

/// Fails naming `key` unless `seed <= MAX_SEED`.
pub fn seed(key: &str, seed: u64) -> Result<(), InvalidValue> {
    if seed <= MAX_SEED {
        Ok(())
    } else {
        Err(InvalidValue {
            key: key.to_string(),
            value: seed.to_string(),
            allowed: format!(
                "[0, {MAX_SEED}] (2^63 - 1: scenario and study files hold signed 64-bit integers)"
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bound_names_key_value_and_range() {
        let e = THREADS.check("threads", 1_000_000).unwrap_err();
        assert_eq!((e.key.as_str(), e.value.as_str()), ("threads", "1000000"));
        assert!(e.allowed.contains("65535"), "{}", e.allowed);
        assert!(THREADS.check("threads", 0).is_err());
        assert!(THREADS.check("threads", 65_535).is_ok());
        assert!(REACHABLE_FLIGHTS
            .check_u128("phases", u128::from(u64::MAX) * 3)
            .is_err());
        assert!(seed("sensors.seed", 1 << 63).is_err());
        assert!(seed("sensors.seed", MAX_SEED).is_ok());
    }

    #[test]
    fn the_turbulence_bound_states_the_memory_it_allows() {
        use crate::turbulence::{FieldSpec, SpectrumForm, TurbulenceField, MODES_RANGE};
        let mut spec = FieldSpec::new(SpectrumForm::Dryden, 5.0, 1);
        spec.modes = MODES_RANGE.1;
        let per_mode = TurbulenceField::new(spec).memory_bytes() as f64 / spec.modes as f64;
        assert!(
            (800.0..1000.0).contains(&per_mode),
            "{per_mode} bytes a mode"
        );
        assert!(per_mode * TURBULENCE_MODES.max as f64 <= 15e6);
    }
}
