//! The model-predictive law (`controller.kind = "mpc"`) on the guidance studies' 30-m drop:
//! it lands where it is sent anywhere inside its reach, never drives the mass past the rail's
//! limits, is deterministic, and refuses bad settings by name.

use samara::column::Column;
use samara::fleet::Fleet;
use samara::guidance::{drop_30m, miss_distance, ControllerKind, ControllerSpec};
use samara::scenario::{FormulationKind, Scenario};
use samara::simulation::{simulate, RunOutput};

fn guided(fraction: f64, target: [f64; 2]) -> Scenario {
    let mut s = drop_30m(fraction).unwrap();
    s.controller = Some(ControllerSpec::new(
        ControllerKind::Mpc,
        target[0],
        target[1],
    ));
    s
}

fn landing(run: &RunOutput) -> [f64; 2] {
    let f = &run.flight;
    [f.impact_x_m.unwrap(), f.impact_y_m.unwrap()]
}

/// Every target within 80 % of the reach in its direction lands within 0.10 m: the reach is
/// measured first, in each of eight directions, as how far the law gets towards a target
/// 60 m away (from the passive landing); then targets at 80 % of it, and at 1 to 4 m, are
/// flown. Fractions 0.4 (eight directions) and 0.6 (four).
#[test]
fn mpc_lands_within_ten_centimetres_anywhere_inside_its_reach() {
    for (fraction, directions) in [(0.4, 8), (0.6, 4)] {
        let passive = simulate(&drop_30m(fraction).unwrap()).unwrap();
        let p0 = landing(&passive);
        let unit: Vec<[f64; 2]> = (0..directions)
            .map(|k| {
                let a = std::f64::consts::TAU * (k as f64 + 0.3) / directions as f64;
                [a.cos(), a.sin()]
            })
            .collect();
        let far: Vec<Scenario> = unit
            .iter()
            .map(|u| guided(fraction, [p0[0] + 60.0 * u[0], p0[1] + 60.0 * u[1]]))
            .collect();
        let refs: Vec<&Scenario> = far.iter().collect();
        let reach: Vec<f64> = Fleet::new()
            .flights(&refs)
            .iter()
            .zip(&unit)
            .map(|(r, u)| {
                let l = landing(r.as_ref().unwrap());
                (l[0] - p0[0]) * u[0] + (l[1] - p0[1]) * u[1]
            })
            .collect();
        // the law reaches several metres every way (about 12-17 m at 0.4)
        assert!(
            reach.iter().all(|&r| r > 4.0),
            "fraction {fraction}: {reach:?}"
        );
        let mut targets: Vec<[f64; 2]> = unit
            .iter()
            .zip(&reach)
            .map(|(u, r)| [p0[0] + 0.8 * r * u[0], p0[1] + 0.8 * r * u[1]])
            .collect();
        // and near targets, 1 to 4 m from the passive landing
        for (k, d) in [1.0, 2.0, 3.0, 4.0].iter().enumerate() {
            let u = unit[(2 * k + 1) % directions];
            targets.push([p0[0] + d * u[0], p0[1] + d * u[1]]);
        }
        let flights: Vec<Scenario> = targets.iter().map(|&t| guided(fraction, t)).collect();
        let refs: Vec<&Scenario> = flights.iter().collect();
        for ((s, r), t) in flights
            .iter()
            .zip(Fleet::new().flights(&refs))
            .zip(&targets)
        {
            let run = r.unwrap();
            let miss = miss_distance(s, &run).unwrap();
            let from_passive = (t[0] - p0[0]).hypot(t[1] - p0[1]);
            assert!(
                miss <= 0.10,
                "fraction {fraction}, target {t:?} ({from_passive:.2} m from passive): \
                 miss {miss:.3} m"
            );
        }
    }
}

/// The mass stays on the rail, under its speed and acceleration limits, however the planner
/// commands it (sampled every 10 ms; the limits of the default rail: travel l/2 + a, 0.1 m/s,
/// 1 m/s^2, here with a slower rail of 0.05 m/s and 0.5 m/s^2).
#[test]
fn the_planned_mass_never_leaves_the_rails_limits() {
    let mut s = guided(0.4, [6.0, -3.0]);
    let c = s.controller.as_mut().unwrap();
    c.max_rail_speed_m_s = 0.05;
    c.max_rail_accel_m_s2 = 0.5;
    s.run.output_interval_s = 0.01;
    let travel = s.vehicle.rail_end();
    let run = simulate(&s).unwrap();
    let col = |c: Column| run.trajectory.column(c).unwrap();
    let (t, m, v) = (col(Column::T), col(Column::S), col(Column::SDot));
    let most = m.iter().copied().fold(0.0, f64::max);
    assert!(most > 0.25 * travel, "the planner pumps: s at most {most}");
    for i in 0..t.len() {
        assert!(
            (-1e-12..=travel + 1e-12).contains(&m[i]),
            "s = {} at {}",
            m[i],
            t[i]
        );
        assert!(v[i].abs() <= 0.05 + 1e-12, "s' = {} at {}", v[i], t[i]);
    }
    // the acceleration between samples, from the rate
    for i in 1..t.len() {
        let a = (v[i] - v[i - 1]) / (t[i] - t[i - 1]);
        assert!(a.abs() <= 0.5 + 1e-6, "s'' = {a} at {}", t[i]);
    }
}

/// The same scenario gives the same flight, bit for bit, and the planner replans on its
/// schedule from the controller's start.
#[test]
fn the_planner_is_deterministic_and_replans_on_schedule() {
    let s = guided(0.4, [-2.0, 2.5]);
    let (a, b) = (simulate(&s).unwrap(), simulate(&s).unwrap());
    assert_eq!(a.final_row, b.final_row);
    assert_eq!(a.steps, b.steps);
    let mut g = samara::guidance::GuidedActuator::of(&s).unwrap();
    let replans = {
        // fly it with this actuator to read its replanning record
        let run = samara::simulation::Simulation::new(&s)
            .actuator(&mut g)
            .run()
            .unwrap();
        assert_eq!(run.final_row, a.final_row);
        g.replans().to_vec()
    };
    let c = s.controller.unwrap();
    assert!(replans.len() >= 10, "{} replans", replans.len());
    assert!((replans[0].t - c.start_s).abs() <= 1.0 / c.sample_rate_hz + 1e-9);
    for w in replans.windows(2) {
        let dt = w[1].t - w[0].t;
        assert!(
            (dt - c.replan_s()).abs() <= 1.0 / c.sample_rate_hz + 1e-9,
            "{dt}"
        );
    }
    // the first instant searches a ring (17 rollouts and its Newton steps), later ones fewer
    assert!(replans[0].rollouts >= 17);
    assert!(replans[1..].iter().all(|r| r.rollouts < 17));
    // each plan within the travel
    let travel = s.vehicle.rail_end();
    assert!(replans
        .iter()
        .all(|r| r.plan[0].hypot(r.plan[1]) <= travel * (1.0 + 1e-12)));
}

#[test]
fn bad_planner_settings_are_refused_by_name() {
    let base = guided(0.4, [1.0, 0.0]);
    type Edit = fn(&mut ControllerSpec);
    let cases: [(&str, Edit); 4] = [
        ("controller.model", |c| {
            c.model = Some(FormulationKind::RigidBody)
        }),
        ("controller.replan_s", |c| c.replan_interval_s = Some(0.0)),
        ("controller.replan_s", |c| {
            c.replan_interval_s = Some(f64::NAN)
        }),
        ("controller.rollout_rtol", |c| c.rollout_rtol = Some(2.0)),
    ];
    for (key, edit) in cases {
        let mut s = base.clone();
        edit(s.controller.as_mut().unwrap());
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains(key), "{key}: {e}");
    }
    // and through the key path, as a file or --set gives it
    let e = base
        .with("controller.model", "reduced")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("controller.model") && e.contains("thesis"),
        "{e}"
    );
}
