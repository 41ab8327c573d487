//! The turbulence field verified as field synthesisers are (Mann.rs, TurbSim, pyconturb):
//! spectra along a line against the Dryden / von Kármán forms, spatial correlations and
//! intensities against the standard at several heights, the velocity seen along paths carried
//! by the mean wind (falling or not) against Hanna's (1982) Lagrangian time scale and
//! Csanady's (1963) crossing trajectories, seeds, zero turbulence, memory; and the done-when
//! checks of issue 26 on 60-m drops.
//!
//! Each statistical check is a function that lists its misses, run on the right field (no
//! misses) and on deliberately wrong fields (`TurbulenceField::wrong`, or a wrong input such as
//! the other spectrum form or W20 10 % off), each of which must miss: so every tolerance is
//! shown, in the suite, to be tight enough to catch the mistake it names.

use std::f64::consts::PI;

use rustfft::num_complex::Complex;
use rustfft::FftPlannerScalar;
use samara::column::Column;
use samara::scenario::Scenario;
use samara::simulation::{simulate, RunOutput};
use samara::turbulence::{
    integral_scale, low_altitude, spectrum, FieldSpec, SpectrumForm, TurbulenceField, Waves,
    WrongField,
};

const FORMS: [SpectrumForm; 2] = [SpectrumForm::Dryden, SpectrumForm::VonKarman];
const UP: [f64; 3] = [0.0, 0.0, 1.0];

/// How a check builds its fields: (form, W20, seed) -> field.
type Make<'a> = &'a dyn Fn(SpectrumForm, f64, u64) -> TurbulenceField;

fn field(form: SpectrumForm, w20: f64, seed: u64) -> TurbulenceField {
    TurbulenceField::new(FieldSpec::new(form, w20, seed))
}

/// The field made wrong in the ways `w` says.
fn wrong(w: WrongField) -> impl Fn(SpectrumForm, f64, u64) -> TurbulenceField {
    move |form, w20, seed| TurbulenceField::wrong(FieldSpec::new(form, w20, seed), w)
}

/// Asserts that a check finds no miss on the right field and at least one on each wrong one.
fn passes_right_fails_wrong(right: Vec<String>, wrong: &[(&str, Vec<String>)]) {
    assert!(right.is_empty(), "the right field misses: {right:#?}");
    for (name, misses) in wrong {
        assert!(!misses.is_empty(), "the check passes a wrong field: {name}");
        println!("wrong field {name}: fails ({})", misses.join("; "));
    }
}

const HEIGHTS: [f64; 5] = [5.0, 15.0, 30.0, 60.0, 150.0];

/// Intensities at heights from 5 to 150 m, frozen in time, over 12 seeds: the standard
/// deviation of each component within 8 % of sigma(h) of the standard for W20 = `w20`.
/// `first`: stop at the first miss.
fn intensity_misses(make: Make, w20: f64, first: bool) -> Vec<String> {
    let mut misses = Vec::new();
    for form in FORMS {
        for h in HEIGHTS {
            let (sigma, _) = low_altitude(h, w20);
            let (mut var, mut n) = ([0.0; 3], 0.0);
            for seed in 0..12 {
                let f = make(form, w20, 100 + seed);
                for p in 0..150 {
                    // points 1.7 km apart across the wind, at random times
                    let v = f.at(37.0 * p as f64, 0.0, 1700.0 * p as f64, h, &UP).0;
                    for c in 0..3 {
                        var[c] += v[c] * v[c];
                    }
                    n += 1.0;
                }
            }
            for c in 0..3 {
                let ratio = (var[c] / n).sqrt() / sigma[c];
                if (ratio - 1.0).abs() >= 0.08 {
                    misses.push(format!("{form:?} h {h} c {c}: sd / sigma {ratio:.3}"));
                    if first {
                        return misses;
                    }
                }
            }
        }
    }
    misses
}

/// Intensities of the standard at 5-150 m. Fail: the intensities of twice the height (u 0.886
/// at 30 m; sigma_w is height-free in the standard), and W20 10 % high (1.087 at 5 m).
#[test]
fn intensities_follow_the_standard_at_several_heights() {
    let w20 = 5.0;
    passes_right_fails_wrong(
        intensity_misses(&field, w20, false),
        &[
            (
                "intensities of twice the height",
                intensity_misses(
                    &wrong(WrongField {
                        intensity_height_times: 2.0,
                        ..WrongField::NONE
                    }),
                    w20,
                    true,
                ),
            ),
            (
                "W20 10 % high",
                intensity_misses(&|f, w, s| field(f, 1.1 * w, s), w20, true),
            ),
        ],
    );
}

/// Integral scales along the wind at 5-150 m, frozen in time, over 12 seeds (to 5 L): within
/// [0.6, 1.6] of L_u for u and of L_w / 2 for w. Loose, because with 32 modes a realisation's
/// integral scale (its 1-D spectrum at k -> 0) scatters by tens of per cent even over 12 seeds
/// (measured u 0.67-1.02, w 1.04-1.43, highest near the ground).
fn scale_misses(make: Make, first: bool) -> Vec<String> {
    let w20 = 5.0;
    let mut misses = Vec::new();
    for form in FORMS {
        for h in HEIGHTS {
            let (_, l) = low_altitude(h, w20);
            let lags = 100; // to 5 L
            let (mut var, mut corr) = ([0.0; 3], vec![[0.0; 3]; lags]);
            for seed in 0..12 {
                let f = make(form, w20, 100 + seed);
                for p in 0..150 {
                    let (y, t) = (1700.0 * p as f64, 37.0 * p as f64);
                    let v0 = f.at(t, 0.0, y, h, &UP).0;
                    for c in [0, 2] {
                        var[c] += v0[c] * v0[c];
                        for (k, acc) in corr.iter_mut().enumerate() {
                            let v = f.at(t, k as f64 * 0.05 * l[c], y, h, &UP).0;
                            acc[c] += v0[c] * v[c];
                        }
                    }
                }
            }
            for c in [0, 2] {
                let step = 0.05 * l[c];
                let scale = corr
                    .windows(2)
                    .map(|w| 0.5 * (w[0][c] + w[1][c]) * step)
                    .sum::<f64>()
                    / var[c];
                let ratio = scale / integral_scale(c, l[c]);
                println!("{form:?} h {h} c {c}: integral scale / theory {ratio:.2}");
                if !(ratio > 0.6 && ratio < 1.6) {
                    misses.push(format!("{form:?} h {h} c {c}: scale / theory {ratio:.2}"));
                    if first {
                        return misses;
                    }
                }
            }
        }
    }
    misses
}

/// Integral scales of the standard. Fail: the scale lengths of twice the height (w at 5 m
/// 2.61x the theory) and of half the height (u at 5 m 0.27x).
#[test]
fn integral_scales_follow_the_standard_at_several_heights() {
    let scales = |times| {
        scale_misses(
            &wrong(WrongField {
                scale_height_times: times,
                ..WrongField::NONE
            }),
            true,
        )
    };
    passes_right_fails_wrong(
        scale_misses(&field, false),
        &[
            ("scales of twice the height", scales(2.0)),
            ("scales of half the height", scales(0.5)),
        ],
    );
}

/// One-sided periodogram of a record with spacing `dx`, averaged into third-decade bands:
/// (band centre k, estimate / target) for each band in [k_lo, k_hi].
fn band_ratios(
    records: &[Vec<f64>],
    dx: f64,
    target: &dyn Fn(f64) -> f64,
    k_lo: f64,
    k_hi: f64,
) -> Vec<(f64, f64)> {
    let n = records[0].len();
    let dk = 2.0 * PI / (n as f64 * dx);
    let fft = FftPlannerScalar::<f64>::new().plan_fft_forward(n);
    let mut p = vec![0.0; n / 2];
    for r in records {
        let mut buf: Vec<Complex<f64>> = r.iter().map(|&v| Complex::new(v, 0.0)).collect();
        fft.process(&mut buf);
        for j in 1..n / 2 {
            p[j] += 2.0 * buf[j].norm_sqr() / (n as f64).powi(2) / dk / records.len() as f64;
        }
    }
    let mut out = Vec::new();
    let mut lo = k_lo;
    while lo < k_hi {
        let hi = lo * 10f64.powf(1.0 / 3.0);
        let (mut est, mut tgt) = (0.0, 0.0);
        for (j, pj) in p.iter().enumerate().skip(1) {
            let k = j as f64 * dk;
            if k >= lo && k < hi {
                est += pj;
                tgt += target(k);
            }
        }
        out.push(((lo * hi).sqrt(), est / tgt));
        lo = hi;
    }
    out
}

/// Spectra along the wind at 30 m, frozen in time (a probe moving through the air), 16 seeds
/// averaged: every third-decade band from 2 pi / 400 m to 1.5 rad/m (a quarter of the shortest
/// mode's wavenumber) within [0.55, 1.8] of the `form` spectrum of the standard's scale at
/// 30 m; `make` builds the field checked against `form`.
fn spectrum_misses(form: SpectrumForm, make: Make, first: bool) -> Vec<String> {
    let (h, w20, dx, n) = (30.0, 5.0, 0.5, 4096);
    let (sigma, l) = low_altitude(h, w20);
    let mut recs: Vec<Vec<Vec<f64>>> = vec![Vec::new(); 3];
    for seed in 0..16 {
        let f = make(form, w20, 500 + seed);
        let mut r: Vec<Vec<f64>> = (0..3).map(|_| Vec::with_capacity(n)).collect();
        for i in 0..n {
            let v = f.at(0.0, i as f64 * dx, 0.0, h, &UP).0;
            for c in 0..3 {
                r[c].push(v[c]);
            }
        }
        for c in 0..3 {
            recs[c].push(std::mem::take(&mut r[c]));
        }
    }
    let mut misses = Vec::new();
    for c in 0..3 {
        let target = |k: f64| sigma[c] * sigma[c] * spectrum(form, c, l[c], k);
        let bands = band_ratios(&recs[c], dx, &target, 2.0 * PI / 400.0, 1.5);
        println!(
            "{form:?} c {c}: {:?}",
            bands
                .iter()
                .map(|b| (format!("{:.3}", b.0), format!("{:.2}", b.1)))
                .collect::<Vec<_>>()
        );
        for (k, ratio) in bands {
            if !(ratio > 0.55 && ratio < 1.8) {
                misses.push(format!("{form:?} c {c} k {k:.3}: ratio {ratio:.2}"));
                if first {
                    return misses;
                }
            }
        }
    }
    misses
}

/// Spectra along the wind match the standard's forms (measured bands 0.81-1.61). Fail: the
/// other form (the Dryden field's u band at 0.23 rad/m reads 3.2x the von Kármán form; the von
/// Kármán field's 0.54x at 0.11 rad/m of the Dryden form), and the scales of four times the
/// height (Dryden u 0.54 at 0.11 rad/m, von Kármán w 0.53 at 0.23 rad/m). Not caught here: the
/// scales of twice the height (w's bands fall to 0.57 at 1 rad/m for Dryden, inside the
/// tolerance); the integral-scale test catches those.
#[test]
fn spectra_along_the_wind_match_the_standard_forms() {
    let other = |form| match form {
        SpectrumForm::Dryden => SpectrumForm::VonKarman,
        SpectrumForm::VonKarman => SpectrumForm::Dryden,
    };
    for form in FORMS {
        passes_right_fails_wrong(
            spectrum_misses(form, &field, false),
            &[
                (
                    "the other form",
                    spectrum_misses(form, &|f, w, s| field(other(f), w, s), true),
                ),
                (
                    "scales of four times the height",
                    spectrum_misses(
                        form,
                        &wrong(WrongField {
                            scale_height_times: 4.0,
                            ..WrongField::NONE
                        }),
                        true,
                    ),
                ),
            ],
        );
    }
}

/// Statistics of the velocity seen along `paths` (start (x, y, h, t) -> the path's position
/// (x, y, h) at time t after its start) of 8 starts in each of 128 fields of `make`: per
/// component, the standard deviation over sigma(h) of the standard (each sample over the
/// sigma of its own height) and the integral time scale (s): the pooled autocorrelation (no
/// mean removed: the field's mean is zero) integrated to its first zero, sampled every `dt`
/// to 6 `t_l` (180 samples a path).
fn seen_statistics(
    make: &dyn Fn(u64) -> TurbulenceField,
    w20: f64,
    path: &dyn Fn(f64, f64, f64) -> [f64; 3],
    dt: f64,
) -> ([f64; 3], [f64; 3]) {
    let (n, lags) = (180, 60);
    let mut r = vec![[0.0; 3]; lags + 1];
    let mut count = vec![0.0; lags + 1];
    for seed in 0..128 {
        let f = make(9000 + seed);
        for p in 0..8 {
            // starts 2 km apart across the wind, at different times
            let (y0, t0) = (2000.0 * p as f64, 1000.0 * p as f64 + 77.0 * seed as f64);
            let rec: Vec<[f64; 3]> = (0..n)
                .map(|i| {
                    let tau = i as f64 * dt;
                    let [x, y, h] = path(y0, t0, tau);
                    let v = f.at(t0 + tau, x, y, h, &UP).0;
                    let (sigma, _) = low_altitude(h, w20);
                    std::array::from_fn(|c| v[c] / sigma[c])
                })
                .collect();
            for i in 0..n {
                for l in 0..=lags.min(n - 1 - i) {
                    for c in 0..3 {
                        r[l][c] += rec[i][c] * rec[i + l][c];
                    }
                    count[l] += 1.0;
                }
            }
        }
    }
    let mut sd = [0.0; 3];
    let mut t = [0.0; 3];
    for c in 0..3 {
        sd[c] = (r[0][c] / count[0]).sqrt();
        let rho: Vec<f64> = (0..=lags)
            .map(|l| r[l][c] / count[l] / (r[0][c] / count[0]))
            .collect();
        for l in 0..lags {
            if rho[l + 1] <= 0.0 {
                // to the zero crossing, linear between the samples
                t[c] += 0.5 * rho[l] * dt * rho[l] / (rho[l] - rho[l + 1]);
                break;
            }
            t[c] += 0.5 * (rho[l] + rho[l + 1]) * dt;
        }
    }
    (sd, t)
}

/// The Lagrangian checks with fields of `make` (W20 = 3 m/s, as the done-when drops):
/// - carried by the mean wind at 10 and 30 m: every component's standard deviation within
///   5 % of sigma(h); w's integral time scale within [0.8, 1.25] of Hanna's (1982)
///   T_L = 0.5 h / sigma_w; u's and v's within [0.8, 2.0] of it (a known miss, not
///   agreement: see the test);
/// - falling at 1 m/s (a samara's descent) through the field with the scales of 30 m
///   everywhere (homogeneous once each sample is divided by the sigma of its height),
///   carried by the mean wind: each component's time scale within [0.8, 1.25] of Csanady's
///   (1963) crossing-trajectories form T_L / sqrt(1 + (b beta w_f / sigma_w)^2),
///   beta = T_L sigma_w / L (Csanady's ratio of Lagrangian to Eulerian time scales) with L
///   the longitudinal scale of the component's mode set (L_w for w, L_u for u and v), b = 1
///   along the fall (w) and 2 across it (u, v).
///
/// Returns the misses and a line of the measured numbers.
fn lagrangian_misses(
    make: &dyn Fn(SpectrumForm, f64, Option<f64>, u64) -> TurbulenceField,
    first: bool,
) -> (Vec<String>, String) {
    let w20 = 3.0;
    let mut misses = Vec::new();
    let mut report = String::new();
    for form in FORMS {
        for h in [10.0, 30.0] {
            let (sigma, _) = low_altitude(h, w20);
            let t_l = 0.5 * h / sigma[2];
            let (sd, t) = seen_statistics(
                &|seed| make(form, w20, None, seed),
                w20,
                &|y0, t0, tau| [w20 * (t0 + tau), y0, h],
                t_l / 10.0,
            );
            let ratio = t.map(|t| t / t_l);
            report +=
                &format!("{form:?} carried at {h} m: sd / sigma {sd:.3?}, T / T_L {ratio:.2?}; ");
            for c in 0..3 {
                let (lo, hi) = if c == 2 { (0.8, 1.25) } else { (0.8, 2.0) };
                if (sd[c] - 1.0).abs() > 0.05 || !(ratio[c] > lo && ratio[c] < hi) {
                    misses.push(format!(
                        "{form:?} carried at {h} m, c {c}: sd {:.3}, T / T_L {:.2}",
                        sd[c], ratio[c]
                    ));
                    if first {
                        return (misses, report);
                    }
                }
            }
        }
        let (h_s, fall) = (30.0, 1.0);
        let (sigma, l) = low_altitude(h_s, w20);
        let t_l = 0.5 * h_s / sigma[2];
        let (sd, t) = seen_statistics(
            &|seed| make(form, w20, Some(h_s), seed),
            w20,
            &|y0, t0, tau| [w20 * (t0 + tau), y0, 400.0 - fall * tau],
            t_l / 10.0,
        );
        let csanady = |b: f64, l: f64| {
            let beta = t_l * sigma[2] / l;
            t_l / (1.0 + (b * beta * fall / sigma[2]).powi(2)).sqrt()
        };
        let theory = [csanady(2.0, l[0]), csanady(2.0, l[0]), csanady(1.0, l[2])];
        let ratio: [f64; 3] = std::array::from_fn(|c| t[c] / theory[c]);
        report += &format!(
            "{form:?} falling at {fall} m/s: sd / sigma {sd:.3?}, T / T_L {:.2?}, Csanady / T_L {:.2?}, T / Csanady {ratio:.2?}; ",
            t.map(|t| t / t_l),
            theory.map(|t| t / t_l)
        );
        for c in 0..3 {
            if (sd[c] - 1.0).abs() > 0.05 || !(ratio[c] > 0.8 && ratio[c] < 1.25) {
                misses.push(format!(
                    "{form:?} falling, c {c}: sd {:.3}, T / Csanady {:.2}",
                    sd[c], ratio[c]
                ));
                if first {
                    return (misses, report);
                }
            }
        }
    }
    (misses, report)
}

/// The velocity seen along air-following paths, against the Lagrangian models.
///
/// Measured (Dryden; von Kármán): carried at 10 m, T / T_L = u 1.10, v 1.12, w 1.11
/// (1.15, 1.17, 1.14); at 30 m u 1.38, v 1.44, w 1.01 (1.44, 1.48, 1.00); falling at
/// 1 m/s, w 0.51 T_L against Csanady's 0.51 (0.52), u 0.99 and v 0.96 against 0.84 (0.97,
/// 0.96); every sd within 1 % of sigma. w follows Hanna and Csanady. u and v decorrelate too
/// slowly, and that is a known miss of the construction, not noise: one frequency per mode
/// cannot give every height Hanna's T_L when L_u(h) is not proportional to h (the large eddies
/// that carry u's energy at 30 m also carry it at 300 m, where T_L is 10x longer); the
/// field's own expectation (`TurbulenceField::time_scales`, printed) is 1.1-3.2 T_L for u and
/// v at 3-100 m (its long-lag tail is beyond the 6 T_L measured). See `docs/model.md`.
///
/// Fail: the frozen field (no evolution: along the carried path nothing decorrelates, T reads
/// the whole 6 T_L), the frequencies doubled (u at 10 m 0.54 T_L), and waves that do not vary
/// with height (a falling probe crosses no eddies: w's T 1.76x Csanady's).
#[test]
fn seen_velocity_follows_hanna_and_csanady() {
    let build = |w: WrongField| {
        move |form, w20, scale_height_m, seed| {
            TurbulenceField::wrong(
                FieldSpec {
                    scale_height_m,
                    ..FieldSpec::new(form, w20, seed)
                },
                w,
            )
        }
    };
    let (right, report) = lagrangian_misses(&build(WrongField::NONE), false);
    println!("{report}");
    // the fields' own expectation (infinite lags), averaged over 32 seeds
    for form in FORMS {
        for h in [3.0, 5.0, 10.0, 17.0, 30.0, 54.0, 100.0, 170.0, 300.0] {
            let (sigma, _) = low_altitude(h, 3.0);
            let t_l = 0.5 * h / sigma[2];
            let mut mean = [0.0; 3];
            for seed in 0..32 {
                let t = field(form, 3.0, 9000 + seed).time_scales(h);
                for c in 0..3 {
                    mean[c] += t[c] / t_l / 32.0;
                }
            }
            println!("{form:?} at {h} m: the field's own T / T_L {mean:.2?}");
        }
    }
    let mut wrong = Vec::new();
    for (name, w) in [
        (
            "frozen",
            WrongField {
                frequency_times: 0.0,
                ..WrongField::NONE
            },
        ),
        (
            "frequencies doubled",
            WrongField {
                frequency_times: 2.0,
                ..WrongField::NONE
            },
        ),
        (
            "waves free of height",
            WrongField {
                waves: Waves::HeightFree,
                ..WrongField::NONE
            },
        ),
    ] {
        wrong.push((name, lagrangian_misses(&build(w), true).0));
    }
    passes_right_fails_wrong(right, &wrong);
}

/// A 60-m drop of the baseline vehicle (rigid-body) released drifting with a steady 3 m/s wind
/// with W20 = 3 m/s turbulence, from (0, `y`), the wind columns out.
fn drop(seed: u64, y: f64, formulation: &str) -> RunOutput {
    let s = Scenario::preset("baseline")
        .unwrap()
        .with_overrides(&[
            "initial.z_m=60",
            &format!("initial.y_m={y}"),
            "initial.moving_with_air=true",
            "run.ground_altitude_m=0",
            "run.duration_s=200",
            "run.output_interval_s=0.1",
            "run.output_wind=true",
            &format!("formulation=\"{formulation}\""),
        ])
        .unwrap()
        .with(
            "environment.wind",
            serde_json::json!([
                { "kind": "steady", "velocity_m_s": [3.0, 0.0, 0.0] },
                { "kind": "turbulence", "wind_20ft_m_s": 3.0, "seed": seed }
            ]),
        )
        .unwrap();
    let r = simulate(&s).unwrap();
    assert!(r.termination.is_event("ground"), "{}", r.termination);
    r
}

/// The gust a run saw (wind minus the 3 m/s mean), each component over sigma at 30 m.
fn seen(r: &RunOutput) -> [Vec<f64>; 3] {
    let (sigma, _) = low_altitude(30.0, 3.0);
    let col = |c| r.trajectory.column(c).unwrap();
    let (x, y, z) = (col(Column::WindX), col(Column::WindY), col(Column::WindZ));
    [
        x.iter().map(|v| (v - 3.0) / sigma[0]).collect(),
        y.iter().map(|v| v / sigma[1]).collect(),
        z.iter().map(|v| v / sigma[2]).collect(),
    ]
}

/// The gust field `f` gives along a run's recorded path (the tracked point, where the wind
/// columns are) moved `dy` across the wind, each component over sigma at 30 m: `seen` for
/// another field.
fn seen_in(r: &RunOutput, f: &TurbulenceField, dy: f64) -> [Vec<f64>; 3] {
    let (sigma, _) = low_altitude(30.0, 3.0);
    let col = |c| r.trajectory.column(c).unwrap();
    let (t, x, y, z) = (
        col(Column::T),
        col(Column::X),
        col(Column::Y),
        col(Column::Z),
    );
    let v: Vec<[f64; 3]> = (0..t.len())
        .map(|i| f.at(t[i], x[i], y[i] + dy, z[i], &UP).0)
        .collect();
    std::array::from_fn(|c| v.iter().map(|g| g[c] / sigma[c]).collect())
}

fn sd(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}

/// Pooled correlation of paired records (each record's own mean removed).
fn correlation(pairs: &[(&[f64], &[f64])]) -> f64 {
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (a, b) in pairs {
        let n = a.len().min(b.len());
        let ma = a[..n].iter().sum::<f64>() / n as f64;
        let mb = b[..n].iter().sum::<f64>() / n as f64;
        for i in 0..n {
            sab += (a[i] - ma) * (b[i] - mb);
            saa += (a[i] - ma).powi(2);
            sbb += (b[i] - mb).powi(2);
        }
    }
    sab / (saa * sbb).sqrt()
}

/// The seen gusts of one seed's three drops: from (0, 0), (0, 1 m) and (0, 600 m).
type Seen3 = ([Vec<f64>; 3], [Vec<f64>; 3], [Vec<f64>; 3]);

/// Issue 26's done-when checks on the seen gusts of drops (one `Seen3` a seed): the seen
/// gust's standard deviation over each flight (each component, over its sigma at 30 m) on
/// average >= 0.45 and none below 0.25; vehicles 1 m apart across the wind see the same air
/// (pooled correlation >= 0.9), 600 m apart unrelated air (|correlation| <= 0.3).
fn done_when_misses(runs: &[Seen3]) -> Vec<String> {
    let (mut ratios, mut near, mut far) = (Vec::new(), Vec::new(), Vec::new());
    for (a, b, c) in runs {
        for k in 0..3 {
            ratios.push(sd(&a[k]));
            near.push((a[k].as_slice(), b[k].as_slice()));
            far.push((a[k].as_slice(), c[k].as_slice()));
        }
    }
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    let min = ratios.iter().copied().fold(f64::INFINITY, f64::min);
    let (rn, rf) = (correlation(&near), correlation(&far));
    println!("seen sd / sigma(30 m): {ratios:.2?}; mean {mean:.2}, min {min:.2}; corr 1 m {rn:.3}, 600 m {rf:.3}");
    let mut misses = Vec::new();
    if !(mean >= 0.45 && min >= 0.25) {
        misses.push(format!("seen sd / sigma mean {mean:.2}, min {min:.2}"));
    }
    if rn < 0.9 {
        misses.push(format!("1 m apart: correlation {rn:.3}"));
    }
    if rf.abs() > 0.3 {
        misses.push(format!("600 m apart: correlation {rf:.3}"));
    }
    misses
}

/// Issue 26's done-when checks on 60-m drops moving with a 3 m/s wind (W20 = 3 m/s, seeds
/// 1-4, rigid-body): measured seen sd / sigma 0.36-1.15, mean 0.77; correlation 1 m apart
/// 0.93, 600 m apart -0.01. Each recorded path, resampled in the field, gives the recorded
/// wind (within 1e-9), so other fields can be read along the same paths.
///
/// Fail: each vehicle in its own field (the drop 1 m away flown with another seed:
/// correlation 1 m apart 0.10); and the old field's geometry, frozen and varying along the
/// wind only, read along the first drop's path and copies of it 1 m and 600 m across the wind:
/// 600 m apart correlation 1.00, and the seen sd's minimum 0.16 (its mean, 0.47, passes on
/// these paths; the old 1-D field flown gave mean 0.28).
#[test]
fn done_when_drops_meet_fresh_air_and_distant_vehicles_other_air() {
    let mut runs = Vec::new();
    let mut own_fields = Vec::new();
    let mut old_geometry = Vec::new();
    let frozen_1d = |seed| {
        TurbulenceField::wrong(
            FieldSpec::new(SpectrumForm::Dryden, 3.0, seed),
            WrongField {
                frequency_times: 0.0,
                waves: Waves::AlongWindOnly,
                ..WrongField::NONE
            },
        )
    };
    for seed in 1..=4 {
        let (a, b, c) = (
            drop(seed, 0.0, "rigid-body"),
            drop(seed, 1.0, "rigid-body"),
            drop(seed, 600.0, "rigid-body"),
        );
        // the recorded path, resampled in the right field, gives the recorded wind
        let right = field(SpectrumForm::Dryden, 3.0, seed);
        for (r, g) in [
            (&a, seen_in(&a, &right, 0.0)),
            (&c, seen_in(&c, &right, 0.0)),
        ] {
            for (k, rec) in seen(r).iter().enumerate() {
                let dev = rec
                    .iter()
                    .zip(&g[k])
                    .map(|(p, q)| (p - q).abs())
                    .fold(0.0, f64::max);
                assert!(dev < 1e-9, "seed {seed} c {k}: resampled off by {dev}");
            }
        }
        let old = frozen_1d(seed);
        // in it, vehicles across the wind from each other see the same air and fly the same
        // path: the first drop's path and copies of it 1 m and 600 m across the wind
        old_geometry.push((
            seen_in(&a, &old, 0.0),
            seen_in(&a, &old, 1.0),
            seen_in(&a, &old, 600.0),
        ));
        own_fields.push((
            seen(&a),
            seen(&drop(seed + 100, 1.0, "rigid-body")),
            seen(&c),
        ));
        runs.push((seen(&a), seen(&b), seen(&c)));
    }
    passes_right_fails_wrong(
        done_when_misses(&runs),
        &[
            (
                "each vehicle in its own field",
                done_when_misses(&own_fields),
            ),
            (
                "the old geometry: frozen, along the wind only",
                done_when_misses(&old_geometry),
            ),
        ],
    );
}
/// Zero turbulence (W20 = 0) flies exactly as still air, bit for bit.
#[test]
fn zero_turbulence_is_still_air_bit_for_bit() {
    let base = Scenario::preset("case2")
        .unwrap()
        .with_overrides(&["run.duration_s=5"])
        .unwrap();
    let zero = base
        .with(
            "environment.wind",
            serde_json::json!([{ "kind": "turbulence", "wind_20ft_m_s": 0.0, "seed": 3 }]),
        )
        .unwrap();
    let (a, b) = (simulate(&base).unwrap(), simulate(&zero).unwrap());
    assert_eq!(a.trajectory, b.trajectory);
    assert_eq!(a.rhs_evaluations, b.rhs_evaluations);
}

/// Memory is bounded and independent of the flight: the field for a 100-m drop in a 10 m/s
/// wind (and the largest allowed field) is far under 200 MB. A frozen 3-D grid at 0.5 m over
/// the 1.5 km x 0.2 km x 0.1 km of air such a drop passes would need about 14 GB and fail.
#[test]
fn turbulence_memory_is_bounded() {
    let default = field(SpectrumForm::VonKarman, 10.0, 1);
    let largest = TurbulenceField::new(FieldSpec {
        modes: 4096,
        smallest_eddy_m: 0.05,
        ..FieldSpec::new(SpectrumForm::VonKarman, 10.0, 1)
    });
    println!(
        "memory: default {} kB, largest {} kB",
        default.memory_bytes() / 1000,
        largest.memory_bytes() / 1000
    );
    assert!(default.memory_bytes() < 1_000_000);
    assert!(largest.memory_bytes() < 200_000_000);
}
