//! Tests of the scenario data model.

use super::*;

#[test]
fn override_values_read_toml_then_json_then_bare_text_and_refuse_non_finite() {
    let p = |t: &str| parse_value("k", t).unwrap();
    assert_eq!(p(" 4.0 "), serde_json::json!(4.0));
    assert_eq!(p("3"), serde_json::json!(3));
    assert_eq!(p("true"), serde_json::json!(true));
    assert_eq!(p("\"case1\""), serde_json::json!("case1"));
    assert_eq!(p("case1"), serde_json::json!("case1"));
    assert_eq!(p("[1, 2.5]"), serde_json::json!([1, 2.5]));
    // one table in either notation
    let toml_table = p("{ kind = \"steady\", velocity_m_s = [1.0, 0.0, 0.0] }");
    let json_table = p("{\"kind\": \"steady\", \"velocity_m_s\": [1.0, 0.0, 0.0]}");
    assert_eq!(toml_table, json_table);
    assert_eq!(toml_table["kind"], "steady");
    let e = parse_value("run.duration_s", "nan").unwrap_err();
    assert_eq!(e.key, "run.duration_s");
    let e = parse_value("environment.wind", "[{ velocity_m_s = [inf, 0, 0] }]").unwrap_err();
    assert_eq!(e.key, "environment.wind[0].velocity_m_s[0]");
    // the library's overrides read values as the command line does
    let s = Scenario::preset("baseline").unwrap();
    let a = s
        .with_overrides(&["environment.wind=[{ kind = \"steady\", velocity_m_s = [0.5, 0, 0] }]"])
        .unwrap();
    let b = s
        .with_overrides(&[
            "environment.wind=[{\"kind\": \"steady\", \"velocity_m_s\": [0.5, 0, 0]}]",
        ])
        .unwrap();
    assert_eq!(a, b);
    assert_ne!(a, s);
    let e = s.with_overrides(&["run.duration_s=inf"]).unwrap_err();
    assert!(e.to_string().contains("run.duration_s"), "{e}");
}

#[test]
fn every_preset_is_valid() {
    for (name, _) in PRESETS {
        let s = Scenario::preset(name).unwrap();
        s.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    assert!(Scenario::preset("nope").is_none());
}

#[test]
fn bad_values_name_key_value_and_range() {
    let mut s = Scenario::preset("baseline").unwrap();
    s.vehicle.moving_mass_fraction = 0.9;
    let e = s.validate().unwrap_err();
    assert_eq!(e.key, "vehicle.moving_mass_fraction");
    assert_eq!(e.value, "0.9");
    assert!(e.allowed.contains("sum below 1"));

    let mut s = Scenario::preset("baseline").unwrap();
    s.vehicle.mass_kg = 0.0;
    assert_eq!(s.validate().unwrap_err().key, "vehicle.mass_kg");

    let mut s = Scenario::preset("baseline").unwrap();
    s.aero.rf_over_radius = 0.1;
    assert_eq!(s.validate().unwrap_err().key, "aero.rf_over_radius");

    let mut s = Scenario::preset("baseline").unwrap();
    s.integrator.rtol = 0.0;
    assert_eq!(s.validate().unwrap_err().key, "integrator.rtol");

    let mut s = Scenario::preset("case2").unwrap();
    if let MovingMassProfile::Case2 { r_ub_m, .. } = &mut s.actuator {
        *r_ub_m = 0.05;
    }
    let e = s.validate().unwrap_err();
    assert_eq!(e.key, "actuator.r_ub_m");
    assert!(e.allowed.contains("0.041"), "{e}");
}

#[test]
fn the_finest_output_interval_is_the_one_the_sample_limit_accepts() {
    for (duration, limit) in [(100.0, 1002), (20.0, 10_000_000), (1.0, 3), (7.3, 1000)] {
        let mut s = Scenario::preset("baseline").unwrap();
        s.run.duration_s = duration;
        s.run.max_output_samples = limit;
        let finest = s.run.finest_output_interval_s();
        s.run.output_interval_s = finest;
        s.validate().unwrap();
        assert!((duration / finest).floor() + 2.0 <= limit as f64);
        // one sample more is refused, and the message gives this bound
        s.run.output_interval_s = duration / (limit as f64 - 1.0) * (1.0 - 1e-9);
        let e = s.validate().unwrap_err();
        assert_eq!(e.key, "run.output_interval_s");
        assert!(e.allowed.starts_with(&format!(">= {finest:.3e} s")), "{e}");
    }
}

#[test]
fn keys_address_array_entries_and_bad_paths_say_why() {
    let s = Scenario::preset("baseline")
        .unwrap()
        .with(
            "environment.wind",
            serde_json::json!([{ "kind": "steady", "velocity_m_s": [1.0, 0.0, 0.0] }]),
        )
        .unwrap();
    let t = s
        .with(
            "environment.wind[0].velocity_m_s",
            serde_json::json!([2.0, 3.0, 0.0]),
        )
        .unwrap();
    assert_eq!(
        t.environment.wind[0],
        crate::wind::WindSpec::Steady {
            velocity_m_s: [2.0, 3.0, 0.0]
        }
    );
    let t = s.with("environment.wind[0].velocity_m_s[1]", 4.0).unwrap();
    assert!(matches!(
        t.environment.wind[0],
        crate::wind::WindSpec::Steady {
            velocity_m_s: [1.0, 4.0, 0.0]
        }
    ));
    let e = s.with("environment.wind[3].velocity_m_s", 1.0).unwrap_err();
    assert!(
        e.to_string().contains("index 3 is beyond the 1 entries"),
        "{e}"
    );
    let e = s.with("vehicle.mass_kg[0]", 1.0).unwrap_err();
    assert!(e.to_string().contains("not an array"), "{e}");
    let e = s.with("vehicle..mass_kg", 1.0).unwrap_err();
    assert!(e.to_string().contains("is not a key"), "{e}");
}
