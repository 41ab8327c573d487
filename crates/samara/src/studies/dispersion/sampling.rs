//! The uniform numbers of a case: one per dimension, from plain pseudo-random numbers, the
//! Latin hypercube or the scrambled Sobol sequence, and the per-case seed behind them.

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::mixing::{splitmix64, unit, GOLDEN, SALT_LHS_JITTER};
use super::{Dispersion, Sampling};

impl Dispersion {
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
}
