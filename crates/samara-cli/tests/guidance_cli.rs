//! Guidance through the command line: a run with a `[controller]` target writes
//! `miss_distance_m` (the landing point's distance to the target); bad controller or sensor
//! input exits 2 naming the key.

mod common;
use common::{samara, scratch};

const DROP: [&str; 8] = [
    "--set",
    "initial.z_m=4",
    "--set",
    "run.ground_altitude_m=0",
    "--set",
    "vehicle.moving_mass_fraction=0.4",
    "--set",
    "run.output_interval_s=0.01",
];

#[test]
fn a_target_gives_the_miss_distance_of_the_landing_point() {
    let out = scratch("guidecli");
    let o = out.to_str().unwrap();
    let mut args = vec!["run", "--preset", "baseline"];
    args.extend(DROP);
    args.extend([
        "--set",
        r#"controller={kind="phase-pulse", target_x_m=0.3, target_y_m=-0.4}"#,
        "--set",
        r#"sensors={kind="realistic", seed=5}"#,
        "--out",
        o,
    ]);
    let (code, err) = samara(&args);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let (x, y) = (
        v["end_state"]["x"].as_f64().unwrap(),
        v["end_state"]["y"].as_f64().unwrap(),
    );
    let miss = v["miss_distance_m"].as_f64().unwrap();
    assert!((miss - (x - 0.3).hypot(y + 0.4)).abs() < 1e-12, "{miss}");
    // the written scenario reruns to the same flight
    let again = out.join("again");
    let (code, err) = samara(&[
        "run",
        out.join("scenario.toml").to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let w: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(again.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(v["miss_distance_m"], w["miss_distance_m"]);
    // no target, no miss distance
    let mut args = vec!["run", "--preset", "baseline"];
    args.extend(DROP);
    args.extend(["--out", o, "--force"]);
    assert_eq!(samara(&args).0, 0);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(v.get("miss_distance_m").is_none());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn bad_guidance_input_exits_2_naming_the_key() {
    let out = scratch("guidecli-bad");
    for (set, key) in [
        (
            r#"controller={kind="phase-pulse", target_x_m=1.0, target_y_m=0.0, max_rail_accel_m_s2=-1.0}"#,
            "controller.max_rail_accel_m_s2",
        ),
        (
            r#"sensors={kind="realistic", gyro={rate_hz=0.0}}"#,
            "sensors.gyro.rate_hz",
        ),
    ] {
        let mut args = vec!["run", "--preset", "baseline"];
        args.extend(DROP);
        args.extend(["--set", set, "--out", out.to_str().unwrap()]);
        let (code, err) = samara(&args);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(key), "{err}");
    }
    let _ = std::fs::remove_dir_all(&out);
}
