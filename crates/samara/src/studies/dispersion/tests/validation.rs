//! Validation errors that name their key, and the TOML form of a study's dispersion.

use serde_json::Value;

use super::{lognormal, normal, num, spec, truncated, uniform, vecp};
use crate::dispersion::{DisperseSpec, Dispersion, DispersionDefinition, KeySpec, Sampling};
use crate::validate::InvalidValue;

fn err(specs: &[DisperseSpec]) -> InvalidValue {
    Dispersion::new(specs, Sampling::Random, 10, 0).unwrap_err()
}

#[test]
fn bad_inputs_name_their_key() {
    let ok = uniform("a", 0.0, 1.0);
    let cases: Vec<(Vec<DisperseSpec>, &str)> = vec![
        (vec![ok.clone(), normal("b", 0.0, -1.0)], "disperse[1].sd"),
        (vec![normal("b", 0.0, f64::NAN)], "disperse[0].sd"),
        (vec![normal("b", 0.0, f64::INFINITY)], "disperse[0].sd"),
        (vec![normal("b", f64::INFINITY, 1.0)], "disperse[0].mean"),
        (vec![lognormal("b", 0.0, -0.1)], "disperse[0].sigma"),
        (vec![lognormal("b", 0.0, f64::NAN)], "disperse[0].sigma"),
        (vec![lognormal("b", 700.0, 10.0)], "disperse[0].sigma"),
        (vec![normal("b", 0.0, 1e308)], "disperse[0].sd"),
        (vec![spec("b", "gamma")], "disperse[0].dist"),
        (
            vec![ok.clone(), uniform("a2", 0.0, 1.0), uniform("c", 1.0, 1.0)],
            "disperse[2].high",
        ),
        (
            vec![ok.clone(), uniform("a2", 0.0, 1.0), uniform("c", 2.0, 1.0)],
            "disperse[2].high",
        ),
        (vec![uniform("c", f64::NAN, 1.0)], "disperse[0].low"),
        (vec![truncated("c", 0.0, 1.0, 1.0, 0.5)], "disperse[0].high"),
        (vec![truncated("c", 0.0, 0.0, 0.0, 1.0)], "disperse[0].sd"),
        (
            vec![truncated("c", 0.0, 1.0, 40.0, 41.0)],
            "disperse[0].low",
        ),
        (
            vec![truncated("c", 0.0, 1.0, f64::INFINITY, f64::INFINITY)],
            "disperse[0].low",
        ),
        (
            vec![DisperseSpec {
                sd: num(1.0),
                ..uniform("c", 0.0, 1.0)
            }],
            "disperse[0].sd",
        ),
        (
            vec![DisperseSpec {
                values: Some(vec![Value::from(1)]),
                ..normal("c", 0.0, 1.0)
            }],
            "disperse[0].values",
        ),
        (
            vec![DisperseSpec {
                mean: num(0.0),
                ..spec("c", "seed")
            }],
            "disperse[0].mean",
        ),
        (
            vec![DisperseSpec {
                high: None,
                ..uniform("c", 0.0, 1.0)
            }],
            "disperse[0].high",
        ),
        (vec![spec("c", "lognormal")], "disperse[0].mu"),
        (vec![spec("c", "choice")], "disperse[0].values"),
        (
            vec![DisperseSpec {
                values: Some(vec![]),
                ..spec("c", "choice")
            }],
            "disperse[0].values",
        ),
        (
            vec![DisperseSpec {
                mean: vecp(&[0.0, 0.0]),
                sd: vecp(&[1.0, 1.0, 1.0]),
                ..spec("w", "normal")
            }],
            "disperse[0].sd",
        ),
        (
            vec![DisperseSpec {
                mean: vecp(&[0.0, 0.0, 0.0, 0.0]),
                sd: num(1.0),
                ..spec("w", "normal")
            }],
            "disperse[0].mean",
        ),
        (
            vec![DisperseSpec {
                mean: vecp(&[0.0]),
                sd: num(1.0),
                ..spec("w", "normal")
            }],
            "disperse[0].mean",
        ),
        (
            vec![DisperseSpec {
                key: KeySpec::Many(vec!["x".into(), "y".into()]),
                mean: vecp(&[0.0, 0.0, 0.0]),
                sd: num(1.0),
                ..spec("", "normal")
            }],
            "disperse[0].mean",
        ),
        (
            vec![DisperseSpec {
                mean: vecp(&[0.0, 0.0]),
                sd: vecp(&[1.0, -1.0]),
                ..spec("w", "normal")
            }],
            "disperse[0].sd[1]",
        ),
        (
            vec![DisperseSpec {
                low: vecp(&[0.0, 5.0]),
                high: vecp(&[1.0, 5.0]),
                ..spec("w", "uniform")
            }],
            "disperse[0].high[1]",
        ),
        (
            vec![DisperseSpec {
                key: KeySpec::Many(vec![]),
                ..normal("", 0.0, 1.0)
            }],
            "disperse[0].key",
        ),
        (
            vec![DisperseSpec {
                key: KeySpec::Many(vec!["x".into(), "".into()]),
                ..normal("", 0.0, 1.0)
            }],
            "disperse[0].key[1]",
        ),
        (vec![normal("", 0.0, 1.0)], "disperse[0].key"),
        (
            vec![
                ok.clone(),
                DisperseSpec {
                    key: KeySpec::Many(vec!["x".into(), "a".into()]),
                    ..normal("", 0.0, 1.0)
                },
            ],
            "disperse[1].key[1]",
        ),
    ];
    for (specs, key) in cases {
        let e = err(&specs);
        assert_eq!(e.key, key, "{e}");
        assert!(!e.allowed.is_empty());
    }
    // samples.
    let e = Dispersion::new(std::slice::from_ref(&ok), Sampling::Lhs, 0, 0).unwrap_err();
    assert_eq!(e.key, "samples");
    let e = Dispersion::new(std::slice::from_ref(&ok), Sampling::Sobol, 65_537, 0).unwrap_err();
    assert_eq!(e.key, "samples");
    assert!(Dispersion::new(std::slice::from_ref(&ok), Sampling::Sobol, 65_536, 0).is_ok());
    // Sobol's 256 dimensions: 85 three-vectors fit, an 86th does not.
    let wind = |i: usize| DisperseSpec {
        mean: vecp(&[0.0, 0.0, 0.0]),
        sd: num(1.0),
        ..spec(&format!("w{i}"), "normal")
    };
    let mut specs: Vec<_> = (0..85).map(wind).collect();
    specs.push(ok.clone());
    assert!(Dispersion::new(&specs, Sampling::Sobol, 10, 0).is_ok());
    specs.push(uniform("b", 0.0, 1.0));
    let e = Dispersion::new(&specs, Sampling::Sobol, 10, 0).unwrap_err();
    assert_eq!(e.key, "disperse[86]");
    assert!(Dispersion::new(&specs, Sampling::Lhs, 10, 0).is_ok());
    // Edge values that are fine.
    assert!(Dispersion::new(&[normal("a", 0.0, 0.0)], Sampling::Random, 1, 0).is_ok());
    assert!(Dispersion::new(&[lognormal("a", 0.0, 0.0)], Sampling::Random, 1, 0).is_ok());
    assert!(Dispersion::new(&[], Sampling::Sobol, 1, 0).is_ok());
}

#[test]
fn the_toml_form_parses() {
    let text = r#"
        samples = 64
        seed = 7
        sampling = "sobol"
        name = "other study keys are ignored here"

        [[disperse]]
        key = "vehicle.moving_mass_fraction"
        dist = "uniform"
        low = 0.4
        high = 0.6

        [[disperse]]
        key = ["initial.x_m", "initial.y_m"]
        dist = "normal"
        mean = [0, 0]
        sd = [5, 5]

        [[disperse]]
        key = "environment.wind[0].velocity_m_s"
        dist = "truncated_normal"
        mean = [3, 0, 0]
        sd = [1, 1, 0.2]
        low = [0, -3, -1]
        high = [6, 3, 1]

        [[disperse]]
        key = "vehicle.mass_kg"
        dist = "lognormal"
        mu = -1.2
        sigma = 0.05

        [[disperse]]
        key = "environment.wind[0].kind"
        dist = "choice"
        values = ["steady", "shear"]

        [[disperse]]
        key = "environment.turbulence.seed"
        dist = "seed"
    "#;
    let def: DispersionDefinition = toml::from_str(text).unwrap();
    assert_eq!(def.sampling, Sampling::Sobol);
    assert_eq!(def.disperse.len(), 6);
    assert_eq!(def.disperse[1].mean, vecp(&[0.0, 0.0]));
    assert_eq!(
        def.disperse[1].key,
        KeySpec::Many(vec!["initial.x_m".into(), "initial.y_m".into()])
    );
    let d = Dispersion::from_definition(&def).unwrap();
    assert_eq!(d.dimensions(), 1 + 2 + 3 + 1 + 1);
    let c = d.draw(5);
    assert_eq!(c.len(), 7);
    assert_eq!(
        c.iter().map(|(k, _)| k.clone()).collect::<Vec<_>>(),
        d.keys()
    );
    assert!(c[4].1.is_number());
    assert!(["steady", "shear"].contains(&c[5].1.as_str().unwrap()));
    assert!(c[6].1.is_u64());
    // The spec round-trips through JSON, and serialises in the same form.
    let json = serde_json::to_string(&def).unwrap();
    let back: DispersionDefinition = serde_json::from_str(&json).unwrap();
    assert_eq!(back, def);
    // Default sampling; unknown fields in a table, bad types.
    let def: DispersionDefinition = toml::from_str("samples = 2\nseed = 0").unwrap();
    assert_eq!(def.sampling, Sampling::Random);
    let bad = "samples = 2\nseed = 0\n[[disperse]]\nkey = \"a\"\ndist = \"normal\"\nmean = 0\nsd = 1\nstd = 2";
    let e = toml::from_str::<DispersionDefinition>(bad).unwrap_err();
    assert!(e.to_string().contains("std"), "{e}");
    let bad = "samples = 2\nseed = 0\n[[disperse]]\nkey = \"a\"\ndist = \"normal\"\nmean = \"zero\"\nsd = 1";
    let e = toml::from_str::<DispersionDefinition>(bad).unwrap_err();
    assert!(e.to_string().contains("a number or an array"), "{e}");
    let bad = "samples = 2\nseed = 0\nsampling = \"halton\"";
    assert!(toml::from_str::<DispersionDefinition>(bad).is_err());
}
