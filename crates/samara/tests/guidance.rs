//! Guidance: sensors, estimator, controllers in flight, scenario form and errors.

use samara::column::Column;
use samara::estimation::Estimator;
use samara::guidance::{miss_distance, ControllerKind, ControllerSpec};
use samara::observation::Observation;
use samara::scenario::{FormulationKind, Scenario};
use samara::sensors::{SensorKind, SensorSuite, SensorsSpec};
use samara::simulation::simulate;

/// A 30-m drop with a 0.4 m moving mass at the library's fast tolerances.
fn drop(z: f64) -> Scenario {
    Scenario::preset("baseline")
        .unwrap()
        .with_overrides(&[
            format!("initial.z_m={z}").as_str(),
            "vehicle.moving_mass_fraction=0.4",
            "run.ground_altitude_m=0",
            "run.duration_s=80",
            "run.output_interval_s=0.01",
            "integrator.rtol=1e-6",
            "integrator.atol=1e-6",
        ])
        .unwrap()
}

fn with_controller(s: &Scenario, c: ControllerSpec) -> Scenario {
    let mut s = s.clone();
    s.controller = Some(c);
    s.validate().unwrap();
    s
}

fn landing(run: &samara::simulation::RunOutput) -> [f64; 2] {
    let x = run.trajectory.column(Column::X).unwrap();
    let y = run.trajectory.column(Column::Y).unwrap();
    [*x.last().unwrap(), *y.last().unwrap()]
}

fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

#[test]
fn sensor_noise_has_the_stated_mean_deviation_and_rate() {
    let mut spec = SensorsSpec {
        kind: SensorKind::Realistic,
        seed: 7,
        ..SensorsSpec::default()
    };
    spec.barometer.quantum = 0.0;
    spec.gyro.quantum = 0.0;
    let mut suite = SensorSuite::new(&spec);
    let (mut baro, mut gyro, mut gnss_x) = (vec![], vec![], vec![]);
    let truth_z = 12.0;
    let duration = 400.0;
    let dt = 0.001; // controller samples at 1 kHz, faster than every sensor
    let n = (duration / dt) as usize;
    for k in 0..n {
        let obs = Observation {
            t: k as f64 * dt,
            position: [3.0, -2.0, truth_z],
            body_rates: [0.0, 0.0, 1.0],
            ..Observation::default()
        };
        let m = suite.read(&obs);
        if m.altitude.fresh {
            baro.push(m.altitude.value);
        }
        if m.gyro.fresh {
            gyro.push(m.gyro.value[2].to_degrees());
        }
        if m.gnss_position.fresh {
            gnss_x.push(m.gnss_position.value[0]);
        }
    }
    // rates: one reading per 1/rate
    assert_eq!(baro.len(), (duration * spec.barometer.rate_hz) as usize);
    assert_eq!(gyro.len(), (duration * spec.gyro.rate_hz) as usize);
    assert_eq!(gnss_x.len(), (duration * spec.gnss.rate_hz) as usize);
    // mean = truth + bias within 4 standard errors; sd within 5 %
    let (m, sd) = mean_sd(&baro);
    let se = spec.barometer.noise_sd / (baro.len() as f64).sqrt();
    assert!((m - truth_z - spec.barometer.bias).abs() < 4.0 * se, "{m}");
    assert!((sd / spec.barometer.noise_sd - 1.0).abs() < 0.05, "{sd}");
    let (m, sd) = mean_sd(&gyro);
    let truth = 1f64.to_degrees();
    let se = spec.gyro.noise_sd / (gyro.len() as f64).sqrt();
    assert!((m - truth - spec.gyro.bias).abs() < 4.0 * se, "{m}");
    assert!((sd / spec.gyro.noise_sd - 1.0).abs() < 0.05, "{sd}");
    let (m, sd) = mean_sd(&gnss_x);
    let se = spec.gnss.horizontal_sd_m / (gnss_x.len() as f64).sqrt();
    assert!((m - 3.0).abs() < 4.0 * se, "{m}");
    assert!((sd / spec.gnss.horizontal_sd_m - 1.0).abs() < 0.05, "{sd}");
}

#[test]
fn quantised_readings_sit_on_the_grid() {
    let spec = SensorsSpec {
        kind: SensorKind::Realistic,
        ..SensorsSpec::default()
    };
    let mut suite = SensorSuite::new(&spec);
    for k in 0..200 {
        let obs = Observation {
            t: k as f64 * 0.04,
            position: [0.0, 0.0, 7.123456],
            ..Observation::default()
        };
        let m = suite.read(&obs);
        let steps = m.altitude.value / spec.barometer.quantum;
        assert!((steps - steps.round()).abs() < 1e-9, "{}", m.altitude.value);
    }
}

/// A synthetic flight: constant velocity, constant rotation rate about the body z axis.
fn synthetic(t: f64) -> Observation {
    let w = 78.0;
    Observation {
        t,
        position: [1.0 + 0.05 * t, -2.0 - 0.03 * t, 30.0 - 0.8 * t],
        velocity: [0.05, -0.03, -0.8],
        attitude: [0.0, 0.3 + w * t, 0.0],
        attitude_rate: [0.0, w, 0.0],
        body_rates: [0.0, 0.0, w],
    }
}

fn wrap(a: f64) -> f64 {
    a.sin().atan2(a.cos())
}

#[test]
fn the_estimator_converges_without_noise_and_stays_bounded_with_it() {
    let mut quiet = SensorsSpec {
        kind: SensorKind::Realistic,
        ..SensorsSpec::default()
    };
    for c in [
        &mut quiet.gyro.noise_sd,
        &mut quiet.gyro.bias,
        &mut quiet.gyro.quantum,
    ] {
        *c = 0.0;
    }
    quiet.magnetometer.noise_sd = 0.0;
    quiet.magnetometer.bias = 0.0;
    quiet.magnetometer.quantum = 0.0;
    quiet.barometer.noise_sd = 0.0;
    quiet.barometer.bias = 0.0;
    quiet.barometer.quantum = 0.0;
    quiet.gnss.horizontal_sd_m = 0.0;
    quiet.gnss.vertical_sd_m = 0.0;
    quiet.gnss.velocity_sd_m_s = 0.0;
    let noisy = SensorsSpec {
        kind: SensorKind::Realistic,
        seed: 3,
        ..SensorsSpec::default()
    };
    let run = |spec: &SensorsSpec, tiny: f64| {
        let mut suite = SensorSuite::new(spec);
        let mut est = Estimator::new(
            [
                tiny.max(spec.gnss.horizontal_sd_m),
                tiny.max(spec.gnss.horizontal_sd_m),
                tiny.max(spec.gnss.vertical_sd_m),
            ],
            tiny.max(spec.gnss.velocity_sd_m_s),
            tiny.max(spec.barometer.noise_sd),
        );
        let mut worst = [0.0f64; 3]; // position, velocity, rotation phase, after 10 s
        for k in 0..=1500 {
            let obs = synthetic(k as f64 * 0.02);
            let e = est.update(&suite.read(&obs));
            if obs.t > 10.0 {
                let dp = (0..3)
                    .map(|i| (e.position[i] - obs.position[i]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let dv = (0..3)
                    .map(|i| (e.velocity[i] - obs.velocity[i]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let dphi = wrap(e.rotation_phase - obs.phi()).abs();
                worst = [worst[0].max(dp), worst[1].max(dv), worst[2].max(dphi)];
            }
        }
        worst
    };
    let w = run(&quiet, 1e-6);
    assert!(w[0] < 1e-3 && w[1] < 1e-3 && w[2] < 1e-6, "{w:?}");
    let w = run(&noisy, 0.0);
    // bounded over 20 s: inside one GNSS sigma for position (the barometer's 0.5 m bias
    // included), a quarter of a m/s, a few degrees of rotation phase
    assert!(
        w[0] < 1.5 && w[1] < 0.25 && w[2] < 5f64.to_radians(),
        "{w:?}"
    );
}

#[test]
fn with_zero_target_offset_the_closed_loop_does_no_worse_than_nothing() {
    for formulation in [FormulationKind::Thesis, FormulationKind::RigidBody] {
        let mut base = drop(10.0);
        base.formulation = formulation;
        let passive = simulate(&base).unwrap();
        let p = landing(&passive);
        // the target is where the passive drop lands
        // the law that steers each formulation (docs/guidance.md); with `thesis` the predictive
        // law pumps on the precession transient and misses by about a metre here
        let laws: &[ControllerKind] = match formulation {
            FormulationKind::RigidBody => &[ControllerKind::Predictive, ControllerKind::PhasePulse],
            _ => &[ControllerKind::PhasePulse, ControllerKind::Passive],
        };
        for &kind in laws {
            let s = with_controller(&base, ControllerSpec::new(kind, p[0], p[1]));
            let run = simulate(&s).unwrap();
            let miss = miss_distance(&s, &run).unwrap();
            // the passive drop misses its own landing point by 0; allow the 5-cm deadband and
            // 1 cm for the landing prediction's error at the start of guidance (the drift
            // estimate is still settling then; rigid-body predictive measured 0.052 m)
            assert!(miss <= 0.05 + 0.01, "{formulation:?} {kind:?}: {miss}");
        }
    }
}

#[test]
fn the_closed_loop_steers_to_a_near_target_with_both_formulations() {
    // `thesis` phase-pulse at 0.2: at 0.4 its pulses point inconsistently (18 deg of spread
    // on far targets, docs/guidance.md) and it does not beat the passive drop near the release
    for (formulation, kind, fraction) in [
        (FormulationKind::Thesis, ControllerKind::PhasePulse, 0.2),
        (FormulationKind::RigidBody, ControllerKind::Predictive, 0.4),
    ] {
        let mut base = drop(30.0)
            .with("vehicle.moving_mass_fraction", fraction)
            .unwrap();
        base.formulation = formulation;
        let passive = landing(&simulate(&base).unwrap());
        let target = [0.47, 0.17];
        let s = with_controller(&base, ControllerSpec::new(kind, target[0], target[1]));
        let run = simulate(&s).unwrap();
        let miss = miss_distance(&s, &run).unwrap();
        let passive_miss = (passive[0] - target[0]).hypot(passive[1] - target[1]);
        assert!(
            miss < 0.75 * passive_miss,
            "{formulation:?}: {miss} against {passive_miss}"
        );
        // the rail limits hold in flight
        let c = s.controller.unwrap();
        let sv = run.trajectory.column(Column::S).unwrap();
        let sd = run.trajectory.column(Column::SDot).unwrap();
        let travel = s.vehicle.rail_end();
        assert!(sv.iter().all(|&x| (-1e-12..=travel + 1e-12).contains(&x)));
        assert!(sd
            .iter()
            .all(|&v| v.abs() <= c.max_rail_speed_m_s * (1.0 + 1e-9)));
        assert!(sv.iter().any(|&x| x > 1e-3), "the mass moved");
    }
}

/// The phase offsets are calibrated against the moving-mass fraction on far targets
/// (`guidance::offsets`); here the phase-pulse law steers towards 2-m targets in four
/// directions at two fractions other than 0.4, each closer than the passive drop.
#[test]
fn the_phase_pulse_law_steers_in_four_directions_at_fractions_0_2_and_0_6() {
    for fraction in [0.2, 0.6] {
        let mut base = drop(30.0)
            .with("vehicle.moving_mass_fraction", fraction)
            .unwrap();
        base.run.output_interval_s = 0.0;
        let passive = landing(&simulate(&base).unwrap());
        let mut total = (0.0, 0.0);
        for (dx, dy) in [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)] {
            let target = [2.0 * dx, 2.0 * dy];
            let c = ControllerSpec::new(ControllerKind::PhasePulse, target[0], target[1]);
            let s = with_controller(&base, c);
            let miss = miss_distance(&s, &simulate(&s).unwrap()).unwrap();
            let passive_miss = (passive[0] - target[0]).hypot(passive[1] - target[1]);
            assert!(
                miss < 0.6 * passive_miss,
                "fraction {fraction}, target {target:?}: {miss} against {passive_miss}"
            );
            total = (total.0 + miss, total.1 + passive_miss);
        }
        assert!(total.0 < 0.5 * total.1, "fraction {fraction}: {total:?}");
    }
}

/// The wind-estimating option: believing in still air while a steady 3 m/s wind carries the
/// vehicle, the in-flight estimate converges on the true wind (the passive law adds no glide of
/// its own). What it does for the landing is measured in the report's wind table.
#[test]
fn the_wind_estimate_converges_on_the_true_wind() {
    let wind = serde_json::json!([{"kind": "steady", "velocity_m_s": [3.0, 0.0, 0.0]}]);
    let mut base = drop(30.0)
        .with("environment.wind", wind)
        .unwrap()
        .with("initial.moving_with_air", true)
        .unwrap()
        .with("vehicle.moving_mass_fraction", 0.2)
        .unwrap();
    base.run.output_interval_s = 0.0;
    let mut c = ControllerSpec::new(ControllerKind::Passive, 0.0, 0.0);
    c.wind_estimate_tau_s = Some(5.0);
    let s = with_controller(&base, c);
    let mut act = samara::guidance::GuidedActuator::of(&s).unwrap();
    samara::simulation::Simulation::new(&s)
        .actuator(&mut act)
        .run()
        .unwrap();
    let w = act.wind_m_s();
    assert!((w[0] - 3.0).abs() < 0.1 && w[1].abs() < 0.1, "{w:?}");
}

#[test]
fn same_seed_same_flight_bit_for_bit() {
    let mut s = with_controller(
        &drop(8.0),
        ControllerSpec::new(ControllerKind::PhasePulse, 0.3, -0.2),
    );
    s.sensors = Some(SensorsSpec {
        kind: SensorKind::Realistic,
        seed: 11,
        ..SensorsSpec::default()
    });
    let a = simulate(&s).unwrap();
    let b = simulate(&s).unwrap();
    let bits = |r: &samara::simulation::RunOutput| {
        r.final_row.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(a.trajectory.columns, b.trajectory.columns);
    // another seed is another flight
    let mut t = s.clone();
    t.sensors.as_mut().unwrap().seed = 12;
    assert_ne!(bits(&a), bits(&simulate(&t).unwrap()));
}

#[test]
fn bad_controller_and_sensor_input_names_the_key() {
    use serde_json::json;
    let base = drop(5.0);
    let ctl = |extra: serde_json::Value| {
        let mut c = json!({"kind": "phase-pulse", "target_x_m": 1.0, "target_y_m": 0.0});
        for (k, v) in extra.as_object().unwrap() {
            c[k] = v.clone();
        }
        base.with("controller", c).unwrap_err().to_string()
    };
    let e = ctl(json!({"max_rail_speed_m_s": 0.0}));
    assert!(
        e.contains("controller.max_rail_speed_m_s") && e.contains("> 0"),
        "{e}"
    );
    let e = ctl(json!({"travel_m": 0.5}));
    assert!(
        e.contains("controller.travel_m") && e.contains("0.041"),
        "{e}"
    );
    let e = ctl(json!({"sample_rate_hz": -5.0}));
    assert!(e.contains("controller.sample_rate_hz"), "{e}");
    let e = ctl(json!({"gain": 2.0}));
    assert!(e.contains("controller") && e.contains("gain"), "{e}");
    let e = ctl(json!({"kind": "loop"}));
    assert!(e.contains("controller") && e.contains("loop"), "{e}");
    let e = base
        .with(
            "sensors",
            json!({"kind": "realistic", "gnss": {"rate_hz": 0.0}}),
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("sensors.gnss.rate_hz"), "{e}");
    let e = base
        .with(
            "sensors",
            json!({"kind": "realistic", "barometer": {"noise_sd": -1.0}}),
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("sensors.barometer.noise_sd"), "{e}");
    // a controller needs the mass to itself
    let e = Scenario::preset("case2")
        .unwrap()
        .with(
            "controller",
            json!({"kind": "phase-pulse", "target_x_m": 1.0, "target_y_m": 0.0}),
        )
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("controller.kind") && e.contains("actuator.kind"),
        "{e}"
    );
}
