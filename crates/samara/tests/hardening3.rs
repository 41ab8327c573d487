//! Hostile input through the library, round 3 (issue 28): keys set twice by a study, the rail
//! under an absurd acceleration, keys that do nothing in kind-tagged tables.

use std::path::Path;

use samara::scenario_file::study_from_text;

fn no_files(_key: &str, path: &Path) -> Result<String, String> {
    Err(format!("no file {}", path.display()))
}

/// A key swept twice, swept and dispersed, or swept whole and in part, is refused before any
/// run, naming the key and both places that set it.
#[test]
fn a_key_set_twice_by_a_study_is_refused_naming_it() {
    let sweep = |key: &str| format!("[[sweep]]\nkey = \"{key}\"\nvalues = [4.0, 5.0]\n");
    let disperse = |key: &str| {
        format!("samples = 2\nseed = 1\n[[disperse]]\nkey = \"{key}\"\ndist = \"uniform\"\nlow = 3.0\nhigh = 6.0\n")
    };
    let head = "name = \"twice\"\npreset = \"case2\"\n";
    for (body, key, by) in [
        (
            format!("{}{}", sweep("actuator.t1_s"), sweep("actuator.t1_s")),
            "actuator.t1_s",
            "sweep[1]",
        ),
        (
            format!("{}{}", disperse("actuator.t1_s"), sweep("actuator.t1_s")),
            "actuator.t1_s",
            "disperse",
        ),
        (
            format!(
                "[[sweep]]\nkey = \"actuator\"\nvalues = [{{kind = \"none\"}}]\n{}",
                sweep("actuator.t1_s")
            ),
            "actuator",
            "sweep[1]",
        ),
    ] {
        let text = format!("{head}{body}");
        let e = study_from_text(&text, Path::new("."), "s.toml", &no_files)
            .expect_err("a key set twice is refused");
        assert_eq!(e.key.as_deref(), Some(key), "{}", e.message);
        assert!(e.message.contains(by), "{}", e.message);
    }
    // keys that only share a prefix of their names are different keys
    let text = format!(
        "{head}{}{}",
        sweep("actuator.t1_s"),
        sweep("actuator.t2_after_t1_s")
    );
    assert!(study_from_text(&text, Path::new("."), "s.toml", &no_files).is_ok());
}

/// N5: a rail acceleration of 1e18 m/s^2 commanded every 1000 s never takes the mass past the
/// rail's end (0.041 m); before, it reached 0.1 m and the run ended normally.
#[test]
fn an_absurd_rail_acceleration_keeps_the_mass_on_the_rail() {
    use samara::column::Column;
    let s = samara::scenario::Scenario::preset("baseline")
        .unwrap()
        .with_overrides(&[
            "vehicle.moving_mass_fraction=0.4",
            "initial.z_m=30",
            "run.ground_altitude_m=0",
            "run.duration_s=120",
            "run.output_interval_s=0.01",
            "integrator.rtol=1e-7",
            "integrator.atol=1e-7",
            r#"controller={kind="predictive", target_x_m=1e6, target_y_m=3, max_rail_accel_m_s2=1e18, start_s=0, sample_rate_hz=0.001}"#,
        ])
        .unwrap();
    let run = samara::simulation::simulate(&s).unwrap();
    let rail = run.trajectory.column(Column::S).unwrap();
    let far = rail.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let near = rail.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(
        near >= -1e-12 && far <= 0.041 + 1e-12,
        "s in [{near}, {far}]"
    );
}
