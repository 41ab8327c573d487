//! Unit tests of the wind field.

use super::*;

const SPAN: FlightSpan = FlightSpan {
    duration_s: 20.0,
    release: [0.0, 0.0, 20.0],
};

fn field(spec: WindSpec) -> WindField {
    spec.validate(0).unwrap();
    WindField::new(&[spec], SPAN)
}

#[test]
fn shear_laws_match_their_formulas_and_their_height_derivatives() {
    let p = field(WindSpec::PowerLaw {
        velocity_ref_m_s: [3.0, -1.0],
        reference_height_m: 10.0,
        exponent: 0.2,
        ground_altitude_m: 1.0,
    });
    let l = field(WindSpec::LogLaw {
        velocity_ref_m_s: [3.0, -1.0],
        reference_height_m: 10.0,
        roughness_length_m: 0.05,
        ground_altitude_m: 1.0,
    });
    for h in [0.3, 1.0, 4.0, 10.0, 25.0] {
        let z = 1.0 + h;
        let wp = p.velocity(0.0, &[7.0, 2.0, z]);
        let expect = (h / 10.0f64).powf(0.2);
        assert!((wp[0] - 3.0 * expect).abs() < 1e-14 && (wp[1] + expect).abs() < 1e-14);
        let wl = l.velocity(0.0, &[7.0, 2.0, z]);
        let expect = (h / 0.05f64).ln() / (10.0f64 / 0.05).ln();
        assert!((wl[0] - 3.0 * expect).abs() < 1e-14 && wl[2] == 0.0);
        // derivative along a tilted span direction against central differences
        let dir = [0.6, 0.0, 0.8];
        for f in [&p, &l] {
            let (_, d) = f.at(0.0, &[7.0, 2.0, z], &dir);
            let e = 1e-6;
            let a = f.velocity(0.0, &[7.0 + 0.6 * e, 2.0, z + 0.8 * e]);
            let b = f.velocity(0.0, &[7.0 - 0.6 * e, 2.0, z - 0.8 * e]);
            for i in 0..3 {
                let fd = (a[i] - b[i]) / (2.0 * e);
                assert!((d[i] - fd).abs() < 1e-6 * (1.0 + fd.abs()), "h {h}: {d:?}");
            }
        }
    }
    assert_eq!(p.velocity(0.0, &[0.0, 0.0, 0.5]), [0.0; 3]);
    assert_eq!(l.velocity(0.0, &[0.0, 0.0, 1.04]), [0.0; 3]);
}

#[test]
fn a_gust_starts_and_ends_when_scheduled_with_the_1_cosine_shape() {
    let g = field(WindSpec::Gust {
        start_s: 5.0,
        ramp_up_s: 2.0,
        hold_s: 4.0,
        ramp_down_s: 2.0,
        amplitude_m_s: [0.0, 2.0, -1.0],
    });
    let at = |t: f64| g.velocity(t, &[0.0; 3]);
    assert_eq!(at(5.0), [0.0; 3]);
    assert_eq!(at(4.0), [0.0; 3]);
    assert!((at(6.0)[1] - 1.0).abs() < 1e-15); // half way up: A/2
    assert_eq!(at(7.0)[1], 2.0);
    assert_eq!(at(11.0)[1], 2.0);
    assert!((at(12.0)[1] - 1.0).abs() < 1e-15);
    assert!(at(13.0 - 1e-9)[1].abs() < 1e-15 && at(13.0) == [0.0; 3]);
    assert_eq!(at(20.0), [0.0; 3]);
    // smooth: continuous at the joints
    for tj in [5.0, 7.0, 11.0, 13.0] {
        let (a, b) = (at(tj - 1e-9), at(tj + 1e-9));
        assert!(
            (a[1] - b[1]).abs() < 1e-8 && (a[2] - b[2]).abs() < 1e-8,
            "at {tj}"
        );
    }
}

#[test]
fn components_add_and_tables_interpolate_and_hold() {
    let f = WindField::new(
        &[
            WindSpec::Steady {
                velocity_m_s: [1.0, 0.0, 0.5],
            },
            WindSpec::Table {
                axis: TableAxis::Height,
                at: vec![0.0, 10.0],
                velocity_m_s: vec![[0.0; 3], [2.0, 4.0, 0.0]],
                ground_altitude_m: 0.0,
                file: None,
            },
        ],
        SPAN,
    );
    assert_eq!(f.velocity(0.0, &[0.0, 0.0, 5.0]), [2.0, 2.0, 0.5]);
    assert_eq!(f.velocity(0.0, &[0.0, 0.0, 50.0]), [3.0, 4.0, 0.5]);
    assert_eq!(f.velocity(0.0, &[0.0, 0.0, -3.0]), [1.0, 0.0, 0.5]);
    let (_, d) = f.at(0.0, &[0.0, 0.0, 5.0], &[0.0, 0.0, 1.0]);
    assert_eq!(d, [0.2, 0.4, 0.0]);
    assert!(WindField::default().is_still());
}

#[test]
fn steady_components_sum_to_the_uniform_wind_the_field_gives_everywhere() {
    let steady = |v: [f64; 3]| WindSpec::Steady { velocity_m_s: v };
    let specs = [
        steady([0.1, -0.0, 2.5]),
        steady([0.2, -0.0, -1.0 / 3.0]),
        steady([1e-17, 0.0, 7.0]),
    ];
    let f = WindField::new(&specs, SPAN);
    let w = f.uniform().unwrap();
    // the same bits as the field at any time and place (0.1 + 0.2 rounds, -0 + -0 from +0
    // stays +0)
    for (t, pos) in [(0.0, [0.0; 3]), (13.0, [-40.0, 3.0, 1e3])] {
        let v = f.velocity(t, &pos);
        assert_eq!(w.map(f64::to_bits), v.map(f64::to_bits));
    }
    assert_eq!(w[0], 0.1 + 0.2);
    assert_eq!(w[1].to_bits(), 0.0f64.to_bits());
    assert_eq!(WindField::default().uniform(), Some([0.0; 3]));
    let mut varying = specs.to_vec();
    varying.push(WindSpec::Gust {
        start_s: 1.0,
        ramp_up_s: 1.0,
        hold_s: 1.0,
        ramp_down_s: 1.0,
        amplitude_m_s: [1.0, 0.0, 0.0],
    });
    assert_eq!(WindField::new(&varying, SPAN).uniform(), None);
}

#[test]
fn bad_wind_input_names_its_key() {
    let e = WindSpec::LogLaw {
        velocity_ref_m_s: [3.0, 0.0],
        reference_height_m: 10.0,
        roughness_length_m: -0.1,
        ground_altitude_m: 0.0,
    }
    .validate(2)
    .unwrap_err();
    assert_eq!(e.key, "environment.wind[2].roughness_length_m");
    let e = WindSpec::Table {
        axis: TableAxis::Time,
        at: vec![0.0, 1.0, 2.0],
        velocity_m_s: vec![[0.0; 3]; 2],
        ground_altitude_m: 0.0,
        file: None,
    }
    .validate(0)
    .unwrap_err();
    assert_eq!(e.key, "environment.wind[0].at");
    let e = WindSpec::Steady {
        velocity_m_s: [0.0, f64::NAN, 0.0],
    }
    .validate(1)
    .unwrap_err();
    assert_eq!(e.key, "environment.wind[1].velocity_m_s[1]");
    let e = WindSpec::Table {
        axis: TableAxis::Time,
        at: vec![0.0, 1.0, 1.0],
        velocity_m_s: vec![[0.0; 3]; 3],
        ground_altitude_m: 0.0,
        file: None,
    }
    .validate(0)
    .unwrap_err();
    assert_eq!(e.key, "environment.wind[0].at[2]");
}

fn turbulence(seed: u64) -> WindField {
    field(WindSpec::Turbulence {
        model: TurbulenceModel::Dryden,
        severity: Some(Severity::Moderate),
        wind_20ft_m_s: None,
        toward_deg: 30.0,
        reference_height_m: None,
        ground_altitude_m: -2.0,
        seed,
        modes: None,
        smallest_eddy_m: None,
    })
}

#[test]
fn turbulence_has_the_standard_intensities_on_the_wind_axes() {
    let f = turbulence(7);
    let w20 = 30.0 * 1852.0 / 3600.0;
    // 10 m above the ground at z = -2
    let (sigma, _) = turbulence::low_altitude(10.0, w20);
    let (e, c) = (
        [30f64.to_radians().cos(), 30f64.to_radians().sin(), 0.0],
        [-30f64.to_radians().sin(), 30f64.to_radians().cos(), 0.0],
    );
    // 1000 places 150 m apart across the wind, 200 times 5 s apart at each: the variance
    // of the space-time average is sigma^2 by construction (renormalised at the table
    // heights, of which 10 m is within 1 %); 5 % for the sampling (it fails for the
    // intensities of 20 m, 7 % lower for u and v)
    let mut sums = [0.0; 3];
    let mut n = 0.0;
    for p in 0..1000 {
        let pos = [150.0 * p as f64 * c[0], 150.0 * p as f64 * c[1], 8.0];
        for k in 0..200 {
            let w = f.velocity(5.0 * k as f64, &pos);
            let comps = [w[0] * e[0] + w[1] * e[1], w[0] * c[0] + w[1] * c[1], w[2]];
            for i in 0..3 {
                sums[i] += comps[i] * comps[i];
            }
            n += 1.0;
        }
    }
    for i in 0..3 {
        let sd = (sums[i] / n).sqrt();
        assert!(
            (sd / sigma[i] - 1.0).abs() < 0.05,
            "component {i}: {sd} vs {}",
            sigma[i]
        );
    }
    // the field of the turbulence module, above this component's ground
    let spec = turbulence::FieldSpec {
        toward_rad: 30f64.to_radians(),
        ..turbulence::FieldSpec::new(SpectrumForm::Dryden, w20, 7)
    };
    let direct = TurbulenceField::new(spec);
    let dir = [0.0, 0.6, 0.8];
    assert_eq!(
        f.at(3.5, &[4.0, -1.0, 18.0], &dir),
        direct.at(3.5, 4.0, -1.0, 20.0, &dir)
    );
    // seeded: the same seed is the same field, another is another
    let pos = [3.0, -2.0, 10.0];
    let g = turbulence(7);
    let h = turbulence(8);
    assert_eq!(f.velocity(1.5, &pos), g.velocity(1.5, &pos));
    assert_ne!(f.velocity(1.5, &pos), h.velocity(1.5, &pos));
}

#[test]
fn turbulence_needs_one_intensity_and_names_what_is_wrong() {
    let base = WindSpec::Turbulence {
        model: TurbulenceModel::VonKarman,
        severity: None,
        wind_20ft_m_s: None,
        toward_deg: 0.0,
        reference_height_m: None,
        ground_altitude_m: 0.0,
        seed: 0,
        modes: None,
        smallest_eddy_m: None,
    };
    assert_eq!(
        base.validate(0).unwrap_err().key,
        "environment.wind[0].severity"
    );
    let mut both = base.clone();
    if let WindSpec::Turbulence {
        severity,
        wind_20ft_m_s,
        ..
    } = &mut both
    {
        *severity = Some(Severity::Light);
        *wind_20ft_m_s = Some(5.0);
    }
    assert_eq!(
        both.validate(3).unwrap_err().key,
        "environment.wind[3].wind_20ft_m_s"
    );
    // each bad value names its key: negative or NaN intensity or scale height, absurd
    // mode counts (a billion modes would need hundreds of GB), eddies out of range
    let with = |f: &dyn Fn(&mut WindSpec)| {
        let mut s = base.clone();
        if let WindSpec::Turbulence { severity, .. } = &mut s {
            *severity = Some(Severity::Light);
        }
        f(&mut s);
        s.validate(1).err().map(|e| e.key)
    };
    assert_eq!(with(&|_| {}), None);
    macro_rules! set {
        ($field:ident = $v:expr) => {
            |s: &mut WindSpec| {
                if let WindSpec::Turbulence { $field, .. } = s {
                    *$field = $v;
                }
            }
        };
    }
    let key = |k: &str| Some(format!("environment.wind[1].{k}"));
    let no_severity = |s: &mut WindSpec| {
        if let WindSpec::Turbulence { severity, .. } = s {
            *severity = None;
        }
    };
    for w in [-1.0, f64::NAN, 1e6] {
        assert_eq!(
            with(&|s| {
                no_severity(s);
                set!(wind_20ft_m_s = Some(w))(s)
            }),
            key("wind_20ft_m_s")
        );
    }
    for h in [-5.0, 0.0, f64::NAN] {
        assert_eq!(
            with(&set!(reference_height_m = Some(h))),
            key("reference_height_m")
        );
    }
    for n in [0, 7, 1 << 30] {
        assert_eq!(with(&set!(modes = Some(n))), key("modes"));
    }
    for e in [-1.0, 0.0, f64::INFINITY, 1e3] {
        assert_eq!(
            with(&set!(smallest_eddy_m = Some(e))),
            key("smallest_eddy_m")
        );
    }
    assert_eq!(with(&set!(toward_deg = f64::NAN)), key("toward_deg"));
    assert_eq!(
        with(&set!(ground_altitude_m = f64::NAN)),
        key("ground_altitude_m")
    );
}
