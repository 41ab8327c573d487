//! The drawn overrides: pure functions of the case, fresh seeds, vector forms and choices.

use serde_json::Value;

use super::{normal, num, spec, uniform, vecp, Case};
use crate::dispersion::{DisperseSpec, Dispersion, KeySpec, Sampling};

#[test]
fn draws_are_pure_functions_of_the_case() {
    let specs = vec![
        uniform("a", 0.0, 1.0),
        normal("b", 0.0, 1.0),
        DisperseSpec {
            values: Some(vec![Value::from("x"), Value::from(2), Value::from(true)]),
            ..spec("c", "choice")
        },
        spec("d", "seed"),
        DisperseSpec {
            key: KeySpec::One("e".into()),
            mean: vecp(&[0.0, 1.0, 2.0]),
            sd: num(1.0),
            ..spec("", "normal")
        },
    ];
    for sampling in [Sampling::Random, Sampling::Lhs, Sampling::Sobol] {
        let n = 300;
        let one = Dispersion::new(&specs, sampling, n, 99).unwrap();
        let two = Dispersion::new(&specs, sampling, n, 99).unwrap();
        let forward: Vec<_> = (0..n).map(|k| one.draw(k)).collect();
        let mut backward: Vec<_> = (0..n).rev().map(|k| two.draw(k)).collect();
        backward.reverse();
        assert_eq!(forward, backward, "{sampling:?}");
        // Bit-identical, not just equal as numbers.
        let bits = |c: &Vec<(String, Value)>| serde_json::to_string(c).unwrap();
        assert!(forward
            .iter()
            .zip(&backward)
            .all(|(a, b)| bits(a) == bits(b)));
        // Four threads, each taking every fourth case, from fresh objects.
        let threaded: Vec<Vec<(usize, Case)>> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..4)
                .map(|t| {
                    let specs = &specs;
                    s.spawn(move || {
                        let d = Dispersion::new(specs, sampling, n, 99).unwrap();
                        (t..n).step_by(4).map(|k| (k, d.draw(k))).collect()
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for (k, c) in threaded.into_iter().flatten() {
            assert_eq!(c, forward[k], "{sampling:?} case {k}");
        }
        // Shared across threads too.
        std::thread::scope(|s| {
            for t in 0..2 {
                let (one, forward) = (&one, &forward);
                s.spawn(move || {
                    for k in (t..n).step_by(2) {
                        assert_eq!(one.draw(k), forward[k]);
                    }
                });
            }
        });
        // Another seed, other draws.
        let other = Dispersion::new(&specs, sampling, n, 100).unwrap();
        let differ = (0..n).filter(|&k| other.draw(k) != forward[k]).count();
        assert_eq!(differ, n, "{sampling:?}");
        assert_ne!(one.case_seed(0), other.case_seed(0));
    }
}

#[test]
fn case_seeds_are_distinct_and_seeds_are_fresh() {
    let d = Dispersion::new(
        &[
            spec("environment.turbulence.seed", "seed"),
            DisperseSpec {
                key: KeySpec::Many(vec!["s1".into(), "s2".into()]),
                ..spec("", "seed")
            },
        ],
        Sampling::Lhs,
        5000,
        3,
    )
    .unwrap();
    assert_eq!(d.dimensions(), 0);
    assert_eq!(d.keys(), ["environment.turbulence.seed", "s1", "s2"]);
    let mut case_seeds: Vec<u64> = (0..5000).map(|k| d.case_seed(k)).collect();
    let mut seeds: Vec<u64> = (0..5000)
        .flat_map(|k| d.draw(k))
        .map(|(_, v)| v.as_u64().unwrap())
        .collect();
    assert!(seeds.iter().all(|&s| s < 1 << 53));
    // Their top bits are spread (a draw, not a counter).
    assert!(seeds.iter().filter(|&&s| s >= 1 << 52).count() > 7000);
    case_seeds.sort_unstable();
    case_seeds.dedup();
    assert_eq!(case_seeds.len(), 5000);
    seeds.sort_unstable();
    seeds.dedup();
    assert_eq!(seeds.len(), 15_000);
}

#[test]
fn vector_forms_set_arrays_or_one_key_per_component() {
    let specs = [
        DisperseSpec {
            key: KeySpec::One("environment.wind[0].velocity_m_s".into()),
            mean: vecp(&[3.0, 0.0, -1.0]),
            sd: vecp(&[1.0, 0.5, 0.0]),
            ..spec("", "normal")
        },
        DisperseSpec {
            key: KeySpec::Many(vec!["initial.x_m".into(), "initial.y_m".into()]),
            low: vecp(&[-10.0, 100.0]),
            high: vecp(&[10.0, 200.0]),
            ..spec("", "uniform")
        },
        DisperseSpec {
            key: KeySpec::Many(vec!["p".into(), "q".into()]),
            sd: num(2.0),
            mean: num(5.0),
            ..spec("", "normal")
        },
    ];
    let d = Dispersion::new(&specs, Sampling::Random, 2000, 8).unwrap();
    assert_eq!(d.dimensions(), 7);
    assert_eq!(
        d.keys(),
        [
            "environment.wind[0].velocity_m_s",
            "initial.x_m",
            "initial.y_m",
            "p",
            "q"
        ]
    );
    let mut sum = [0.0; 7];
    for k in 0..2000 {
        let c = d.draw(k);
        assert_eq!(c.len(), 5);
        let keys: Vec<&str> = c.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, d.keys());
        let w = c[0].1.as_array().unwrap();
        assert_eq!(w.len(), 3);
        assert_eq!(w[2].as_f64().unwrap(), -1.0, "sd 0 gives the mean");
        let x = c[1].1.as_f64().unwrap();
        let y = c[2].1.as_f64().unwrap();
        assert!((-10.0..10.0).contains(&x) && (100.0..200.0).contains(&y));
        let vals = [
            w[0].as_f64().unwrap(),
            w[1].as_f64().unwrap(),
            w[2].as_f64().unwrap(),
            x,
            y,
            c[3].1.as_f64().unwrap(),
            c[4].1.as_f64().unwrap(),
        ];
        for (s, v) in sum.iter_mut().zip(vals) {
            *s += v / 2000.0;
        }
    }
    let want = [3.0, 0.0, -1.0, 0.0, 150.0, 5.0, 5.0];
    let tol = [0.1, 0.05, 1e-9, 0.6, 3.0, 0.2, 0.2];
    for j in 0..7 {
        assert!((sum[j] - want[j]).abs() <= tol[j], "mean {j}: {}", sum[j]);
    }
    // The components are independent: the two scalar keys are not the same draw.
    let c = d.draw(0);
    assert_ne!(c[3].1, c[4].1);
}

#[test]
fn choice_picks_listed_values_evenly() {
    let values = vec![
        Value::from("calm"),
        Value::from(3.5),
        Value::from(vec![1, 2]),
    ];
    let n = 30_000;
    for sampling in [Sampling::Random, Sampling::Lhs, Sampling::Sobol] {
        let n = if sampling == Sampling::Sobol {
            1 << 15
        } else {
            n
        };
        let d = Dispersion::new(
            &[DisperseSpec {
                values: Some(values.clone()),
                ..spec("environment.preset", "choice")
            }],
            sampling,
            n,
            21,
        )
        .unwrap();
        let mut counts = [0usize; 3];
        for k in 0..n {
            let (_, v) = d.draw(k).pop().unwrap();
            let i = values.iter().position(|x| *x == v).expect("a listed value");
            counts[i] += 1;
        }
        for c in counts {
            let f = c as f64 / n as f64;
            // 5 sigma of a binomial with p = 1/3.
            assert!((f - 1.0 / 3.0).abs() < 5.0 * (2.0 / 9.0 / n as f64).sqrt());
        }
    }
}
