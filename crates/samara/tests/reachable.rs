//! The reachable set: it moves with the release point (still air is the same everywhere), and
//! the authority numbers agree with the points.

use samara::reachable::{reachable_set, ReachGrid};
use samara::scenario::Scenario;

fn drop(x_m: f64) -> Scenario {
    Scenario::preset("baseline")
        .unwrap()
        .with_overrides(&[
            "initial.z_m=8",
            "run.ground_altitude_m=0",
            "run.duration_s=60",
            "run.output_interval_s=0",
            "integrator.rtol=1e-6",
            "integrator.atol=1e-6",
            "vehicle.moving_mass_fraction=0.4",
        ])
        .unwrap()
        .with("initial.x_m", x_m)
        .unwrap()
}

fn grid() -> ReachGrid {
    ReachGrid {
        first_trigger_s: 2.0,
        cycle_s: 2.0,
        phases: 4,
        sizes_m: vec![0.018, 0.036],
        ramp_s: 0.5,
        hold_s: 1.5,
    }
}

#[test]
fn the_set_moves_with_the_release_point() {
    let a = reachable_set(&drop(0.0), &grid()).unwrap();
    let b = reachable_set(&drop(2.5), &grid()).unwrap();
    assert_eq!(a.points.len(), 8);
    // every landing moves by the release offset; the offsets from the passive point do not
    let turn = |p: [f64; 2]| [p[0] + 2.5, p[1]];
    let scale = a.authority().reach_m.max(1e-3);
    for (p, q) in a.points.iter().zip(&b.points) {
        let r = turn(p.landing_m);
        let err = (r[0] - q.landing_m[0]).hypot(r[1] - q.landing_m[1]);
        assert!(err < 1e-3 * scale + 1e-6, "{p:?} vs {q:?}");
        let (da, db) = (a.offset_m(p), b.offset_m(q));
        assert!((da[0] - db[0]).hypot(da[1] - db[1]) < 1e-3 * scale + 1e-6);
    }
}

#[test]
fn authority_is_the_farthest_offset_and_pulses_move_the_landing() {
    let r = reachable_set(&drop(0.0), &grid()).unwrap();
    let a = r.authority();
    let far = r
        .points
        .iter()
        .map(|p| {
            let d = r.offset_m(p);
            d[0].hypot(d[1])
        })
        .fold(0.0, f64::max);
    assert_eq!(a.reach_m, far);
    assert!(a.reach_m > 1e-3, "a pulse moves the landing point: {a:?}");
    assert!((a.per_m_fall * r.drop_m - a.reach_m).abs() < 1e-12);
    assert!(a.lateral_speed_m_s > 0.0 && a.lateral_speed_m_s < a.reach_m);
    // same grid, same set, bit for bit
    assert_eq!(reachable_set(&drop(0.0), &grid()).unwrap(), r);
}

#[test]
fn a_bad_grid_names_the_key() {
    let mut g = grid();
    g.sizes_m = vec![-0.01];
    let e = reachable_set(&drop(0.0), &g).unwrap_err().to_string();
    assert!(e.contains("sizes_m") && e.contains("-0.01"), "{e}");
    let mut g = grid();
    g.phases = 0;
    assert!(reachable_set(&drop(0.0), &g)
        .unwrap_err()
        .to_string()
        .contains("phases"));
}

/// A release with the wing edge-on (psi = 90 deg: the chord vertical) has no lift to start the
/// autorotation: the vehicle falls almost freely while the drag on the wing pitches the span
/// seed-down through theta = 90 deg within half a second. The `thesis` formulation stops
/// there (its Euler angles are singular), and the reachable set says so instead of asking for
/// a longer run; the quaternion `rigid-body` formulation dives through the vertical, recovers
/// into autorotation and lands.
#[test]
fn an_edge_on_release_names_the_coning_limit_and_rigid_body_lands_it() {
    let edge_on = drop(0.0).with("initial.psi_deg", 90.0).unwrap();
    let e = reachable_set(&edge_on, &grid()).unwrap_err().to_string();
    assert!(
        e.contains("coning angle") && !e.contains("raise run.duration_s"),
        "{e}"
    );
    let f = samara::simulation::summarize(&edge_on).unwrap();
    assert!(f.impact_t_s.is_none() && f.t_final_s < 0.5, "{f:?}");
    // a degree off edge-on gives the wing lift: it autorotates and lands
    let near = drop(0.0).with("initial.psi_deg", 89.0).unwrap();
    assert!(samara::simulation::summarize(&near)
        .unwrap()
        .impact_t_s
        .is_some());
    let mut rb = edge_on.clone();
    rb.formulation = samara::scenario::FormulationKind::RigidBody;
    let f = samara::simulation::summarize(&rb).unwrap();
    assert!(f.impact_t_s.is_some(), "{f:?}");
}
