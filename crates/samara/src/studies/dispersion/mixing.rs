//! SplitMix64 bit mixing: the hash behind case seeds, LHS permutations and jitter, and the
//! Sobol scramble, with the salts that keep those streams apart.

use super::marginal::U_LO;

/// The SplitMix64 increment, 2^64 over the golden ratio.
pub(super) const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;
pub(super) const SALT_LHS_PERM: u64 = 0x6C68_735F_7065_726D; // "lhs_perm"
pub(super) const SALT_LHS_JITTER: u64 = 0x6A69_7474_6572_2121; // "jitter!!"
pub(super) const SALT_SOBOL: u64 = 0x736F_626F_6C5F_5F5F; // "sobol___"

/// The SplitMix64 finaliser of `z + golden`: a bijection of u64 that mixes every bit.
pub(super) fn splitmix64(z: u64) -> u64 {
    let mut z = z.wrapping_add(GOLDEN);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The top 53 bits of `x` as a number in [0, 1).
pub(super) fn unit(x: u64) -> f64 {
    (x >> 11) as f64 * U_LO
}
