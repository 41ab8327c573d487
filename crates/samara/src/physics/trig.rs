//! Sine and cosine of several angles at once, written so the compiler can keep them in vector
//! registers (SSE2 two at a time, AVX2 four at a time when the caller is compiled for it).
//!
//! Method: Cody-Waite range reduction x = k pi/2 + r with pi/2 split in three parts
//! ([`PIO2_1`] and [`PIO2_2`] have 33 significant bits, so k PIO2_1 and k PIO2_2 are exact
//! for |k| < 2^20), then the fdlibm kernels `__kernel_sin` / `__kernel_cos` on |r| <= pi/4
//! (minimax polynomials, error below 2^-58 on that interval), and the quadrant of k to pick
//! and sign the results. The code is plain `+`, `-`, `*` with no explicit fused multiply-add
//! (Rust does not contract `a * b + c`), so a lane's result is the same bits on every x86-64,
//! with or without AVX2, and whichever lane it sits in.
//!
//! Valid range: |x| <= [`REDUCTION_LIMIT`] (1e6 rad). Lanes beyond it, infinities and NaN go
//! to the standard library's `f64::sin_cos`, lane by lane. Accuracy against `f64::sin_cos`
//! is within 2 ulp over [-1e5, 1e5] (tested with proptest in `tests/trig.rs`).

/// Largest |x| (rad) reduced by the three-part Cody-Waite step; beyond it each lane falls back
/// to `f64::sin_cos`. |x| / (pi/2) < 2^20 there, so k PIO2_1 and k PIO2_2 are exact.
pub const REDUCTION_LIMIT: f64 = 1.0e6;

/// 2/pi rounded to the nearest double.
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
/// First part of pi/2: its leading 33 significant bits.
pub const PIO2_1: f64 = 1.570_796_326_734_125_6;
/// Second part of pi/2: the next 33 significant bits.
pub const PIO2_2: f64 = 6.077_100_506_303_966e-11;
/// Third part of pi/2: the remainder pi/2 - PIO2_1 - PIO2_2 rounded to a double.
pub const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;
/// 1.5 * 2^52: adding and subtracting it rounds |y| < 2^51 to the nearest integer (ties to
/// even), and the low bits of the sum are that integer modulo a power of two.
const ROUNDER: f64 = 6_755_399_441_055_744.0;
/// Below this |r| sin(r) rounds to r (fdlibm's 2^-27 cut); returning r keeps the sign of -0.
const TINY: f64 = 7.450_580_596_923_828e-9;

// fdlibm __kernel_sin: sin(r) ~ r + S1 r^3 + ... + S6 r^13 on |r| <= pi/4.
const S1: f64 = -0.16666666666666632;
const S2: f64 = 0.00833333333332249;
const S3: f64 = -0.0001984126982985795;
const S4: f64 = 2.7557313707070068e-06;
const S5: f64 = -2.5050760253406863e-08;
const S6: f64 = 1.58969099521155e-10;
// fdlibm __kernel_cos: cos(r) ~ 1 - r^2/2 + C1 r^4 + ... + C6 r^14 on |r| <= pi/4.
const C1: f64 = 0.0416666666666666;
const C2: f64 = -0.001388888888887411;
const C3: f64 = 2.480158728947673e-05;
const C4: f64 = -2.7557314351390663e-07;
const C5: f64 = 2.087572321298175e-09;
const C6: f64 = -1.1359647557788195e-11;

/// Whether `x` is within the Cody-Waite range; false for infinities and NaN.
#[inline(always)]
fn reducible(x: f64) -> bool {
    x.abs() <= REDUCTION_LIMIT
}

/// sin and cos of every lane of `x`, as (sin, cos). Inlined into the caller so it is compiled
/// with the caller's target features; see the module notes for the method and its accuracy.
#[inline(always)]
pub fn sin_cos_lanes<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    // written as whole-array steps, one simple loop each, which the compiler vectorises
    // (a single loop with the integer quadrant logic inside it stays scalar)
    let mut shifted = [0.0; N];
    let mut r = [0.0; N];
    for i in 0..N {
        // k = nearest integer to x 2/pi; its quadrant k mod 4 is in the low bits of `shifted`
        shifted[i] = x[i] * TWO_OVER_PI + ROUNDER;
        let k = shifted[i] - ROUNDER;
        // Cody-Waite: r = ((x - k P1) - k P2) - k P3, the first two products exact
        r[i] = ((x[i] - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    }
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    for i in 0..N {
        let (ri, z) = (r[i], r[i] * r[i]);
        // __kernel_sin, its polynomial in z = r^2 by Estrin's scheme (pairs of terms formed
        // side by side, then combined with z^2 and z^4), which shortens the chain of
        // dependent operations that every later step of a right-hand side waits on
        let (z2, zr) = (z * z, z * ri);
        let z4 = z2 * z2;
        let poly_s = (S2 + z * S3) + z2 * (S4 + z * S5) + z4 * S6;
        let si = ri + zr * (S1 + z * poly_s);
        // s = r where |r| < TINY, by a bit mask (a plain `if` becomes a branch that stops
        // the vectorisation)
        let tiny = 0u64.wrapping_sub((ri.abs() < TINY) as u64);
        s[i] = f64::from_bits((ri.to_bits() & tiny) | (si.to_bits() & !tiny));
        // __kernel_cos, with 1 - z/2 compensated so the rounding of w is added back
        let poly_c = z * ((C1 + z * C2) + z2 * (C3 + z * C4) + z4 * (C5 + z * C6));
        let hz = 0.5 * z;
        let w = 1.0 - hz;
        c[i] = w + (((1.0 - w) - hz) + z * poly_c);
    }
    by_quadrant(x, shifted, s, c)
}

/// sin and cos of every lane of `x` from the kernels' values `s` = sin r and `c` = cos r on the
/// reduced argument and the rounded quadrant in `shifted`'s low bits: quadrant q gives
/// sin x = (s, c, -s, -c)[q] and cos x = (c, -s, -c, s)[q], picked and signed with bit
/// operations (no branch); lanes the reduction cannot take go to `f64::sin_cos`.
#[inline(always)]
fn by_quadrant<const N: usize>(
    x: [f64; N],
    shifted: [f64; N],
    s: [f64; N],
    c: [f64; N],
) -> ([f64; N], [f64; N]) {
    let mut sin = [0.0; N];
    let mut cos = [0.0; N];
    for i in 0..N {
        let quadrant = shifted[i].to_bits() & 3;
        let (sb, cb) = (s[i].to_bits(), c[i].to_bits());
        let swap = 0u64.wrapping_sub(quadrant & 1);
        let sv = (cb & swap) | (sb & !swap);
        let cv = (sb & swap) | (cb & !swap);
        sin[i] = f64::from_bits(sv ^ ((quadrant & 2) << 62));
        cos[i] = f64::from_bits(cv ^ (((quadrant + 1) & 2) << 62));
    }
    let outside = x.iter().fold(false, |o, &xi| o | !reducible(xi));
    if outside {
        for i in 0..N {
            if !reducible(x[i]) {
                (sin[i], cos[i]) = x[i].sin_cos();
            }
        }
    }
    (sin, cos)
}

// The short kernels of [`sin_cos_short_lanes`]: musl's `__sindf` / `__cosdf` minimax
// polynomials on |r| <= pi/4 (made for single-precision results computed in double):
// |sin(r)/r - s(r)| < 2^-37.5 and |cos(r) - c(r)| < 2^-34.1.
const SS1: f64 = -0.166_666_666_416_265_24;
const SS2: f64 = 0.008_333_329_385_889_463;
const SS3: f64 = -0.000_198_393_348_360_966_32;
const SS4: f64 = 0.000_002_718_311_493_989_822;
const SC0: f64 = -0.499_999_997_251_031;
const SC1: f64 = 0.041_666_623_323_739_06;
const SC2: f64 = -0.001_388_676_377_460_993;
const SC3: f64 = 0.000_024_390_448_796_277_41;

/// sin and cos of every lane of `x` to about 1e-10 (absolute), as (sin, cos): for sums of
/// waves with random phases (the turbulence field), where fdlibm's accuracy buys nothing.
/// Cheaper than [`sin_cos_lanes`]: two-part Cody-Waite reduction (the third part, below
/// 1.3e-15 for |x| <= [`REDUCTION_LIMIT`], is dropped), musl's single-precision kernels
/// evaluated in double (errors below 2^-37.5 relative for sin, 2^-34.1 for cos), no tiny-r
/// branch and no compensated 1 - r^2/2; the same quadrant logic. Plain `+`, `-`, `*` and no
/// fused multiply-add, so the same bits in every lane and build; lanes beyond
/// [`REDUCTION_LIMIT`], infinities and NaN go to `f64::sin_cos`, as there.
#[inline(always)]
pub fn sin_cos_short_lanes<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    let mut shifted = [0.0; N];
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    for i in 0..N {
        shifted[i] = x[i] * TWO_OVER_PI + ROUNDER;
        let k = shifted[i] - ROUNDER;
        let r = (x[i] - k * PIO2_1) - k * PIO2_2;
        let z = r * r;
        let w = z * z;
        // musl __sindf and __cosdf, as written there
        let zr = z * r;
        s[i] = (r + zr * (SS1 + z * SS2)) + zr * w * (SS3 + z * SS4);
        c[i] = ((1.0 + z * SC0) + w * SC1) + (w * z) * (SC2 + z * SC3);
    }
    by_quadrant(x, shifted, s, c)
}

/// [`sin_cos_short_lanes`] of four angles in an AVX2 register: the same operations in the
/// same order on each lane, so the same bits (tested in `turbulence`'s unit tests, which
/// compare the two builds of the field).
///
/// # Safety
///
/// The CPU must have AVX2: call it from code compiled for AVX2 (where the call is safe), or
/// after checking for it.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
pub fn sin_cos_short_avx2(
    x: std::arch::x86_64::__m256d,
) -> (std::arch::x86_64::__m256d, std::arch::x86_64::__m256d) {
    use std::arch::x86_64::*;
    let c = _mm256_set1_pd;
    let (add, sub, mul) = (_mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd);
    let shifted = add(mul(x, c(TWO_OVER_PI)), c(ROUNDER));
    let k = sub(shifted, c(ROUNDER));
    let r = sub(sub(x, mul(k, c(PIO2_1))), mul(k, c(PIO2_2)));
    let z = mul(r, r);
    let w = mul(z, z);
    let zr = mul(z, r);
    let s = add(
        add(r, mul(zr, add(c(SS1), mul(z, c(SS2))))),
        mul(mul(zr, w), add(c(SS3), mul(z, c(SS4)))),
    );
    let co = add(
        add(add(c(1.0), mul(z, c(SC0))), mul(w, c(SC1))),
        mul(mul(w, z), add(c(SC2), mul(z, c(SC3)))),
    );
    let (one, two) = (_mm256_set1_epi64x(1), _mm256_set1_epi64x(2));
    let quadrant = _mm256_and_si256(_mm256_castpd_si256(shifted), _mm256_set1_epi64x(3));
    let (sb, cb) = (_mm256_castpd_si256(s), _mm256_castpd_si256(co));
    let swap = _mm256_sub_epi64(_mm256_setzero_si256(), _mm256_and_si256(quadrant, one));
    let sv = _mm256_or_si256(_mm256_and_si256(cb, swap), _mm256_andnot_si256(swap, sb));
    let cv = _mm256_or_si256(_mm256_and_si256(sb, swap), _mm256_andnot_si256(swap, cb));
    let sin_sign = _mm256_slli_epi64::<62>(_mm256_and_si256(quadrant, two));
    let cos_sign = _mm256_slli_epi64::<62>(_mm256_and_si256(_mm256_add_epi64(quadrant, one), two));
    let mut sin = _mm256_castsi256_pd(_mm256_xor_si256(sv, sin_sign));
    let mut cos = _mm256_castsi256_pd(_mm256_xor_si256(cv, cos_sign));
    // lanes beyond the reduction (and NaN: unordered) to f64::sin_cos, as the portable code
    let abs = _mm256_andnot_pd(c(-0.0), x);
    let outside = _mm256_cmp_pd::<_CMP_NLE_UQ>(abs, c(REDUCTION_LIMIT));
    if _mm256_movemask_pd(outside) != 0 {
        let (mut xs, mut ss, mut cs) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        // SAFETY: each array holds four f64, the width of the unaligned stores and loads.
        unsafe {
            _mm256_storeu_pd(xs.as_mut_ptr(), x);
            _mm256_storeu_pd(ss.as_mut_ptr(), sin);
            _mm256_storeu_pd(cs.as_mut_ptr(), cos);
        }
        for i in 0..4 {
            if !reducible(xs[i]) {
                (ss[i], cs[i]) = xs[i].sin_cos();
            }
        }
        // SAFETY: as above.
        unsafe {
            sin = _mm256_loadu_pd(ss.as_ptr());
            cos = _mm256_loadu_pd(cs.as_ptr());
        }
    }
    (sin, cos)
}

/// sin and cos of four angles, as (sin, cos); see the module notes.
#[inline(always)]
pub fn sin_cos4(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    sin_cos_lanes(x)
}

/// sin and cos of one angle from the same code as [`sin_cos4`], so a scalar caller gets the
/// same bits as a lane.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let (s, c) = sin_cos_lanes([x]);
    (s[0], c[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_three_parts_sum_to_half_pi() {
        // P1 + P2 is pi/2 to 66 bits; adding P3 rounds back to the double nearest pi/2.
        assert_eq!(PIO2_1 + (PIO2_2 + PIO2_3), std::f64::consts::FRAC_PI_2);
        // the first two parts have at most 33 significant bits, so k P is exact for k < 2^20
        for p in [PIO2_1, PIO2_2] {
            assert_eq!(p.to_bits() & ((1 << 20) - 1), 0, "{p}");
        }
    }

    #[test]
    fn short_kernels_are_within_their_bounds() {
        // the quoted kernel bounds on |r| <= pi/4, and 1e-10 over many periods against
        // f64::sin_cos; the same bits one lane at a time as eight side by side
        let n = 200_000;
        let (mut es, mut ec, mut ewide) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..=n {
            let r = std::f64::consts::FRAC_PI_4 * (2.0 * i as f64 / n as f64 - 1.0);
            let (s, c) = sin_cos_short_lanes([r]);
            if r != 0.0 {
                es = es.max((s[0] / r - r.sin() / r).abs());
            }
            ec = ec.max((c[0] - r.cos()).abs());
        }
        assert!(
            es < 2f64.powf(-37.5) && ec < 2f64.powf(-34.1),
            "{es:e} {ec:e}"
        );
        let mut x = [0.0; 8];
        for i in 0..n {
            let v = -1.0e5 + 1.000_37 * i as f64 - 0.3 * (i % 7) as f64;
            x[i % 8] = v;
            let (s, c) = sin_cos_short_lanes([v]);
            ewide = ewide
                .max((s[0] - v.sin()).abs())
                .max((c[0] - v.cos()).abs());
            if i % 8 == 7 {
                let (s8, c8) = sin_cos_short_lanes(x);
                for (j, &xj) in x.iter().enumerate() {
                    let (s1, c1) = sin_cos_short_lanes([xj]);
                    assert_eq!(
                        (s8[j].to_bits(), c8[j].to_bits()),
                        (s1[0].to_bits(), c1[0].to_bits())
                    );
                }
            }
        }
        assert!(ewide < 1e-10, "{ewide:e}");
        let (s, c) = sin_cos_short_lanes([f64::NAN, 2e6, f64::INFINITY]);
        assert!(s[0].is_nan() && c[0].is_nan() && s[2].is_nan());
        assert_eq!((s[1], c[1]), 2e6f64.sin_cos());
    }

    #[test]
    fn rounder_gives_the_quadrant_of_negative_multiples() {
        for k in -9i64..=9 {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            let shifted = x * TWO_OVER_PI + ROUNDER;
            assert_eq!((shifted - ROUNDER) as i64, k);
            assert_eq!(shifted.to_bits() & 3, k.rem_euclid(4) as u64);
        }
    }
}
