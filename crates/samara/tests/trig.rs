//! `samara::trig` against the standard library's `f64::sin_cos`: within 2 ulp over
//! [-1e5, 1e5], exact at the special values, the same bits in every lane and in the scalar form,
//! and the per-lane fallback beyond the reduction limit.

use proptest::prelude::*;
use samara::trig::{sin_cos, sin_cos4, REDUCTION_LIMIT};
use std::f64::consts::FRAC_PI_2;

/// Distance in units in the last place between two finite doubles (0 for +0 vs -0).
fn ulps(a: f64, b: f64) -> u64 {
    let key = |x: f64| {
        let bits = x.to_bits() as i64;
        if bits < 0 {
            i64::MIN - bits
        } else {
            bits
        }
    };
    key(a).abs_diff(key(b))
}

fn assert_close(x: f64) {
    let (s, c) = sin_cos(x);
    let (es, ec) = x.sin_cos();
    assert!(
        ulps(s, es) <= 2,
        "sin({x:e}) = {s:e}, libm {es:e}, {} ulp",
        ulps(s, es)
    );
    assert!(
        ulps(c, ec) <= 2,
        "cos({x:e}) = {c:e}, libm {ec:e}, {} ulp",
        ulps(c, ec)
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    #[test]
    fn within_two_ulp_of_libm_over_the_flight_range(x in -1.0e5f64..1.0e5) {
        assert_close(x);
    }

    #[test]
    fn within_two_ulp_near_multiples_of_half_pi(k in -60_000i64..60_000, d in -1e-3f64..1e-3) {
        assert_close(k as f64 * FRAC_PI_2 + d);
    }

    #[test]
    fn within_two_ulp_for_small_angles(x in -1.0f64..1.0, e in -30i32..0) {
        assert_close(x * 2f64.powi(e));
    }

    #[test]
    fn a_lane_is_the_scalar_result_whatever_its_neighbours(
        x in -1.0e5f64..1.0e5, others in proptest::array::uniform3(-2.0e6f64..2.0e6), lane in 0usize..4
    ) {
        let mut v = [0.0; 4];
        let mut j = 0;
        for (i, slot) in v.iter_mut().enumerate() {
            if i == lane { *slot = x } else { *slot = others[j]; j += 1 }
        }
        let (s4, c4) = sin_cos4(v);
        let (s, c) = sin_cos(x);
        prop_assert_eq!(s4[lane].to_bits(), s.to_bits());
        prop_assert_eq!(c4[lane].to_bits(), c.to_bits());
    }
}

#[test]
fn special_values() {
    let (s, c) = sin_cos(0.0);
    assert_eq!((s.to_bits(), c), (0.0f64.to_bits(), 1.0));
    let (s, c) = sin_cos(-0.0);
    assert_eq!((s.to_bits(), c), ((-0.0f64).to_bits(), 1.0));
    for tiny in [1e-300, -1e-300, 5e-324, 1e-9, -2e-8, f64::MIN_POSITIVE] {
        let (s, c) = sin_cos(tiny);
        assert_eq!(s, tiny, "sin of tiny {tiny:e}");
        assert_eq!(c, tiny.cos(), "cos of tiny {tiny:e}");
    }
    // multiples of pi/2: the double nearest k pi/2, against libm
    for k in -2000i64..=2000 {
        assert_close(k as f64 * FRAC_PI_2);
    }
    // exact signs at the first quadrants
    let (s, c) = sin_cos(FRAC_PI_2);
    assert_eq!(s, 1.0);
    assert!(c > 0.0 && c < 1e-16);
    let (s, c) = sin_cos(std::f64::consts::PI);
    assert!(s > 0.0 && s < 1e-15);
    assert_eq!(c, -1.0);
}

#[test]
fn beyond_the_limit_each_lane_falls_back_to_libm() {
    let big = [REDUCTION_LIMIT * 1.5, 1e300, f64::INFINITY, 0.5];
    let (s, c) = sin_cos4(big);
    for i in 0..3 {
        let (es, ec) = big[i].sin_cos();
        assert_eq!(s[i].to_bits(), es.to_bits());
        assert_eq!(c[i].to_bits(), ec.to_bits());
    }
    // the in-range lane still comes from the polynomial path
    assert_eq!(s[3].to_bits(), sin_cos(0.5).0.to_bits());
    let (s, c) = sin_cos4([f64::NAN, 1.0, 2.0, 3.0]);
    assert!(s[0].is_nan() && c[0].is_nan());
    assert_eq!(s[1].to_bits(), sin_cos(1.0).0.to_bits());
}

#[test]
fn within_two_ulp_up_to_the_limit() {
    // a deterministic sweep of the band [1e5, 1e6] where the reduction is still Cody-Waite
    let mut x = 1.0e5f64;
    while x <= REDUCTION_LIMIT {
        assert_close(x);
        assert_close(-x);
        x = x * 1.000_01 + 0.123;
    }
}
