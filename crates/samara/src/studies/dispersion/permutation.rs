//! The keyed index permutation behind Latin hypercube sampling: a Feistel network with cycle
//! walking, evaluated at one case without storing anything per case.

use super::mixing::{splitmix64, GOLDEN};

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
pub(super) struct IndexPermutation {
    n: u64,
    lo_bits: u32,
    hi_bits: u32,
    keys: [u64; FEISTEL_ROUNDS],
}

impl IndexPermutation {
    pub(super) fn new(n: u64, key: u64) -> Self {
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
    pub(super) fn at(&self, i: u64) -> u64 {
        debug_assert!(i < self.n);
        let mut x = self.feistel(i);
        while x >= self.n {
            x = self.feistel(x);
        }
        x
    }
}
