//! Unit tests of the turbulence field.

use super::*;

const FORMS: [SpectrumForm; 2] = [SpectrumForm::Dryden, SpectrumForm::VonKarman];
const UP: [f64; 3] = [0.0, 0.0, 1.0];

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn turbulence_spectrum_integrates_to_one() {
    // k = e^s: the integrand Phi(e^s) e^s decays exponentially at both ends, so the
    // trapezoid rule on s in [-40, 60] converges fast.
    for form in FORMS {
        for c in 0..3 {
            for l in [1.0, 10.0, 67.0, 533.4] {
                let h = 1e-3;
                let n = (100.0 / h) as usize;
                let mut sum = 0.0;
                for i in 0..=n {
                    let s = -40.0 + i as f64 * h;
                    let w = if i == 0 || i == n { 0.5 } else { 1.0 };
                    sum += w * spectrum(form, c, l, s.exp()) * s.exp();
                }
                let integral = sum * h;
                // 1.339 is a rounding of 1.33898..., so von Kármán is 1 within ~1e-5.
                assert!(
                    (integral - 1.0).abs() < 2e-5,
                    "{form:?} c={c} L={l}: {integral}"
                );
            }
        }
    }
}

#[test]
fn turbulence_spectrum_at_zero_gives_integral_scale() {
    for form in FORMS {
        for c in 0..3 {
            let l = 67.0;
            let from_spectrum = 0.5 * PI * spectrum(form, c, l, 0.0);
            assert!(rel(from_spectrum, integral_scale(c, l)) < 1e-12);
            assert_eq!(spectrum(form, c, l, -0.3), spectrum(form, c, l, 0.3));
        }
        assert!(spectrum(form, 3, 1.0, 0.1).is_nan());
    }
    assert!(integral_scale(3, 1.0).is_nan());
}

#[test]
fn turbulence_low_altitude_hand_values() {
    // Severities: 15, 30, 45 kt x 0.514444 m/s per kt.
    assert!(rel(Severity::Light.wind_20ft_m_s(), 7.716_667) < 1e-6);
    assert!(rel(Severity::Moderate.wind_20ft_m_s(), 15.433_333) < 1e-6);
    assert!(rel(Severity::Severe.wind_20ft_m_s(), 23.15) < 1e-6);

    // h = 50 ft = 15.24 m, W20 = 15 kt (light):
    //   sigma_w = 1.5 kt = 0.77167 m/s;
    //   d = 0.177 + 0.000823 * 50 = 0.21815; d^0.4 = 0.54388; d^1.2 = 0.16088;
    //   sigma_u = sigma_v = 0.77167 / 0.54388 = 1.41882 m/s;
    //   L_w = 50 ft = 15.24 m; L_u = L_v = 50 / 0.16088 = 310.79 ft = 94.728 m.
    let (s, l) = low_altitude(50.0 * 0.3048, Severity::Light.wind_20ft_m_s());
    assert!(rel(s[2], 0.77167) < 1e-4, "{s:?}");
    assert!(rel(s[0], 1.41882) < 1e-4, "{s:?}");
    assert_eq!(s[0], s[1]);
    assert!(rel(l[2], 15.24) < 1e-9, "{l:?}");
    assert!(rel(l[0], 94.728) < 1e-4, "{l:?}");
    assert_eq!(l[0], l[1]);

    // h = 10 m = 32.808 ft, W20 = 7.7 m/s: d = 0.20400; L_u = 32.808 / 0.14903 ft
    //   = 220.15 ft = 67.366 m; sigma_u / sigma_w = 1 / 0.52948 = 1.88863.
    let (s, l) = low_altitude(10.0, 7.7);
    assert!(rel(l[0], 67.366) < 1e-4, "{l:?}");
    assert!(rel(l[2], 10.0) < 1e-12, "{l:?}");
    assert!(rel(s[2], 0.77) < 1e-12);
    assert!(rel(s[0] / s[2], 1.88863) < 1e-4, "{s:?}");

    // At 1000 ft (304.8 m) d = 1: isotropic, L = 1000 ft = 304.8 m; above it is clamped.
    for h in [304.8, 1000.0] {
        let (s, l) = low_altitude(h, 10.0);
        for c in 0..3 {
            assert!(rel(s[c], 1.0) < 1e-12, "{s:?}");
            assert!(rel(l[c], 304.8) < 1e-12, "{l:?}");
        }
    }
    // Below 10 ft (3.048 m) it is clamped to 10 ft: L_w = 3.048 m,
    //   L_u = 10 / (0.18523)^1.2 ft = 75.64 ft = 23.055 m.
    for h in [0.0, 1.0, 3.048] {
        let (_, l) = low_altitude(h, 10.0);
        assert!(rel(l[2], 3.048) < 1e-12, "{l:?}");
        assert!(rel(l[0], 23.055) < 1e-4, "{l:?}");
    }
}

#[test]
fn turbulence_field_spec_validation_names_the_bad_input() {
    let ok = FieldSpec::new(SpectrumForm::Dryden, 3.0, 1);
    assert!(ok.validate().is_ok());
    let bad = |f: &dyn Fn(&mut FieldSpec)| {
        let mut s = ok;
        f(&mut s);
        s.validate().unwrap_err()
    };
    assert!(bad(&|s| s.w20_m_s = -1.0).contains("w20_m_s"));
    assert!(bad(&|s| s.w20_m_s = f64::NAN).contains("w20_m_s"));
    assert!(bad(&|s| s.toward_rad = f64::INFINITY).contains("toward_rad"));
    assert!(bad(&|s| s.scale_height_m = Some(-3.0)).contains("scale_height_m"));
    assert!(bad(&|s| s.modes = 1 << 30).contains("modes"));
    assert!(bad(&|s| s.modes = 0).contains("modes"));
    assert!(bad(&|s| s.smallest_eddy_m = f64::NAN).contains("smallest_eddy_m"));
    assert!(bad(&|s| s.smallest_eddy_m = 1e-9).contains("smallest_eddy_m"));
}

/// Release builds: bad input does not panic; the field is NaN.
#[cfg(not(debug_assertions))]
#[test]
fn turbulence_bad_input_gives_nan_without_panic() {
    let mut s = FieldSpec::new(SpectrumForm::Dryden, 3.0, 1);
    s.modes = usize::MAX;
    let f = TurbulenceField::new(s);
    assert_eq!(f.modes(), LANES);
    let (v, d) = f.at(1.0, 2.0, 3.0, 10.0, &[0.0, 0.0, 1.0]);
    assert!(v.iter().chain(&d).all(|x| x.is_nan()));
}

#[test]
fn turbulence_field_is_deterministic_per_seed_and_shared() {
    let spec = FieldSpec::new(SpectrumForm::VonKarman, 5.0, 42);
    let a = TurbulenceField::new(spec);
    let b = TurbulenceField::shared(spec);
    let c = TurbulenceField::new(FieldSpec { seed: 43, ..spec });
    assert!(Arc::ptr_eq(&b, &TurbulenceField::shared(spec)));
    assert_eq!(&a, b.as_ref());
    let mut max_diff: f64 = 0.0;
    for i in 0..2000 {
        let x = -300.0 + 0.617 * i as f64;
        let (va, da) = a.at(
            0.1 * i as f64,
            x,
            0.3 * x,
            2.0 + 0.05 * i as f64,
            &[0.0, 0.6, 0.8],
        );
        let (vb, db) = b.at(
            0.1 * i as f64,
            x,
            0.3 * x,
            2.0 + 0.05 * i as f64,
            &[0.0, 0.6, 0.8],
        );
        let (vc, _) = c.at(
            0.1 * i as f64,
            x,
            0.3 * x,
            2.0 + 0.05 * i as f64,
            &[0.0, 0.6, 0.8],
        );
        for k in 0..3 {
            assert_eq!(va[k].to_bits(), vb[k].to_bits());
            assert_eq!(da[k].to_bits(), db[k].to_bits());
            max_diff = max_diff.max((va[k] - vc[k]).abs());
        }
    }
    assert!(
        max_diff > 0.5,
        "seeds 42 and 43 give near-identical fields: {max_diff}"
    );
    // the cache stays bounded: after SHARED_FIELDS others, the first is built anew
    for seed in 0..SHARED_FIELDS as u64 + 1 {
        let _ = TurbulenceField::shared(FieldSpec {
            seed: 1000 + seed,
            ..spec
        });
    }
    let again = TurbulenceField::shared(spec);
    assert!(!Arc::ptr_eq(&b, &again) && *again == a);
}

#[test]
fn turbulence_avx2_and_portable_sums_are_the_same_bits() {
    // every lane, chunk and component, inside and outside the table and the reduction
    // range (t beyond 1e5 s sends the fastest phases past 1e6 rad), NaN included
    for (form, modes) in [(SpectrumForm::Dryden, 32), (SpectrumForm::VonKarman, 44)] {
        let f = TurbulenceField::new(FieldSpec {
            modes,
            ..FieldSpec::new(form, 9.0, 3)
        });
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for i in 0..4000 {
            let t = if i % 50 == 0 {
                3e5
            } else {
                200.0 * uniform(&mut rng)
            };
            let x = 2000.0 * uniform(&mut rng) - 1000.0;
            let y = 2000.0 * uniform(&mut rng) - 1000.0;
            let h = 500.0 * uniform(&mut rng).powi(2) - 5.0;
            let a = 2.0 * PI * uniform(&mut rng);
            let dir = [0.6 * a.cos(), 0.6 * a.sin(), 0.8];
            let (va, da) = f.at(t, x, y, h, &dir);
            let (vb, db) = f.at_any(t, x, y, h, &dir);
            for c in 0..3 {
                assert_eq!(va[c].to_bits(), vb[c].to_bits(), "{i} {c}");
                assert_eq!(da[c].to_bits(), db[c].to_bits(), "{i} {c}");
            }
        }
        let (v, _) = f.at(f64::NAN, 1.0, 2.0, 3.0, &UP);
        assert!(v.iter().all(|x| x.is_nan()));
    }
    println!("AVX2 in use: {}", avx2_available());
}

#[test]
fn turbulence_zero_intensity_is_exactly_zero() {
    let f = TurbulenceField::new(FieldSpec::new(SpectrumForm::Dryden, 0.0, 9));
    for i in 0..500 {
        let (v, d) = f.at(
            0.37 * i as f64,
            3.0 * i as f64,
            -1.0,
            0.2 * i as f64,
            &[0.6, 0.0, 0.8],
        );
        assert!(v.iter().chain(&d).all(|x| x.to_bits() == 0), "{v:?} {d:?}");
    }
}

#[test]
fn turbulence_derivative_matches_finite_difference() {
    // the derivative along dir includes the amplitudes' change with height; checked inside
    // the table, across its levels, and where it is clamped (below 10 ft, above 1000 ft)
    for form in [SpectrumForm::Dryden, SpectrumForm::VonKarman] {
        let f = TurbulenceField::new(FieldSpec::new(form, 8.0, 5));
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let e = 1e-6;
        for _ in 0..500 {
            let t = 100.0 * uniform(&mut rng);
            let x = 400.0 * uniform(&mut rng) - 200.0;
            let y = 400.0 * uniform(&mut rng) - 200.0;
            let h = 0.5 + 400.0 * uniform(&mut rng).powi(3);
            let a = 2.0 * PI * uniform(&mut rng);
            let dir = [0.6 * a.cos(), 0.6 * a.sin(), 0.8];
            let (_, d) = f.at(t, x, y, h, &dir);
            let (p, _) = f.at(t, x + e * dir[0], y + e * dir[1], h + e * dir[2], &dir);
            let (m, _) = f.at(t, x - e * dir[0], y - e * dir[1], h - e * dir[2], &dir);
            for c in 0..3 {
                let fd = (p[c] - m[c]) / (2.0 * e);
                assert!(
                    (d[c] - fd).abs() < 1e-5 * (1.0 + d[c].abs()),
                    "h {h} c {c}: {} vs {fd}",
                    d[c]
                );
            }
        }
        assert!(f.at(f64::NAN, 0.0, 0.0, 10.0, &[0.0, 0.0, 1.0]).0[0].is_nan());
        assert!(f.at(0.0, 0.0, 0.0, f64::NAN, &[0.0, 0.0, 1.0]).0[2].is_nan());
    }
}

/// The cost of `at`: `cargo test --release -p samara --lib turbulence -- --ignored
/// --nocapture`.
#[test]
#[ignore]
fn turbulence_at_cost() {
    use std::time::Instant;
    for modes in [32, 64, 128] {
        let spec = FieldSpec {
            modes,
            ..FieldSpec::new(SpectrumForm::VonKarman, 3.0, 1)
        };
        let t0 = Instant::now();
        let field = TurbulenceField::new(spec);
        let gen = t0.elapsed();
        let n = 2_000_000;
        let mut acc = 0.0;
        let t0 = Instant::now();
        for i in 0..n {
            let x = std::hint::black_box(0.0385 * i as f64 - 1000.0);
            let (v, d) = field.at(
                0.01 * i as f64,
                x,
                1.0,
                20.0 - 1e-5 * i as f64,
                &[0.0, 0.6, 0.8],
            );
            acc += v[0] + v[1] + v[2] + d[2];
        }
        let el = t0.elapsed();
        std::hint::black_box(acc);
        println!(
            "{modes} modes per set: {:.1} KiB, built in {:.2} ms, {:.1} ns per at()",
            field.memory_bytes() as f64 / 1024.0,
            gen.as_secs_f64() * 1e3,
            el.as_secs_f64() * 1e9 / n as f64
        );
    }
}
