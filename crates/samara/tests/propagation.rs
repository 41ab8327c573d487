//! The propagator: located ground impact, exact sample times, breakpoints, stops at
//! singularities, and the two methods agreeing.

use samara::actuator::MovingMassProfile;
use samara::column::Column;
use samara::propagate::Method;
use samara::scenario::Scenario;
use samara::simulation::simulate;
use samara::termination::{Failure, Termination};

#[test]
fn ground_impact_is_located_and_nothing_is_sampled_past_it() {
    let mut s = Scenario::preset("baseline").unwrap();
    s.aero.enabled = false;
    s.run.output_interval_s = 0.01;
    s.run.ground_altitude_m = Some(-10.0);
    for method in [Method::Dop853, Method::Dopri5] {
        s.integrator.method = method;
        let run = simulate(&s).unwrap();
        assert!(run.termination.is_event("ground"), "{:?}", run.termination);
        let t = run.trajectory.column(Column::T).unwrap();
        let z = run.trajectory.column(Column::Z).unwrap();
        let t_hit = (2.0 * 10.0 / 9.81f64).sqrt();
        let n = t.len();
        assert!(
            (t[n - 1] - t_hit).abs() < 1e-9,
            "{method:?}: impact at {} s, exact {t_hit}",
            t[n - 1]
        );
        assert!((z[n - 1] + 10.0).abs() < 1e-9);
        for (k, tk) in t[..n - 1].iter().enumerate() {
            assert!((tk - 0.01 * k as f64).abs() < 1e-12, "sample {k} at {tk}");
            assert!(*tk < t_hit);
        }
    }
}

#[test]
fn the_mass_law_of_each_segment_is_the_profile_between_its_breakpoints() {
    for preset in ["case1", "case2", "case3"] {
        let mut s = Scenario::preset(preset).unwrap();
        s.run.duration_s = 12.0;
        s.run.output_interval_s = 0.005;
        let run = simulate(&s).unwrap();
        let t = run.trajectory.column(Column::T).unwrap();
        let sm = run.trajectory.column(Column::S).unwrap();
        let sd = run.trajectory.column(Column::SDot).unwrap();
        for i in 0..t.len() {
            let (want, want_dot) = s.actuator.eval_time_driven(t[i], 0.0, 0.0);
            assert!(
                (sm[i] - want).abs() < 1e-12,
                "{preset} s({}) = {} vs {want}",
                t[i],
                sm[i]
            );
            // at a breakpoint either one-sided rate is right
            let on_break = s
                .actuator
                .breakpoints()
                .iter()
                .any(|b| (b - t[i]).abs() < 1e-9);
            assert!(on_break || (sd[i] - want_dot).abs() < 1e-12);
        }
    }
    let _ = MovingMassProfile::None;
}

#[test]
fn a_run_near_the_euler_singularity_stops_with_time_and_cause_and_keeps_its_samples() {
    let mut s = Scenario::preset("baseline").unwrap();
    s.run.max_coning_deg = 10.0; // the spin-up overshoots 10 deg within a fraction of a second
    let run = simulate(&s).unwrap();
    let Termination::Failed(failure @ Failure::ConingLimit { t, theta_deg, .. }) = &run.termination
    else {
        panic!("expected a stop, got {:?}", run.termination)
    };
    // the limit is located on the dense output, not taken at the end of a step
    assert!((theta_deg.abs() - 10.0).abs() < 1e-9, "{theta_deg}");
    let cause = failure.to_string();
    assert!(
        cause.contains("coning angle") && cause.contains("cos(theta)"),
        "{cause}"
    );
    assert!(cause.contains(&format!("t = {t:.6} s")), "{cause}");
    let theta = run.trajectory.column(Column::Theta).unwrap();
    assert!(theta.len() > 10);
    let n = theta.len();
    assert!(theta[..n - 1].iter().all(|v| v.abs() < 10f64.to_radians()));
    assert!((theta[n - 1].abs() - 10f64.to_radians()).abs() < 1e-9);
    assert!(*t > 0.0 && *t < 1.0);
}

#[test]
fn dopri5_and_dop853_agree_on_the_baseline() {
    let mut s = Scenario::preset("baseline").unwrap();
    s.run.duration_s = 5.0;
    s.integrator.rtol = 1e-11;
    s.integrator.atol = 1e-11;
    let a = simulate(&s).unwrap();
    s.integrator.method = Method::Dopri5;
    let b = simulate(&s).unwrap();
    for col in [Column::Phi, Column::Z, Column::X, Column::Theta] {
        let (u, v) = (
            a.trajectory.column(col).unwrap(),
            b.trajectory.column(col).unwrap(),
        );
        let worst = u
            .iter()
            .zip(v)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-6, "{col}: methods differ by {worst}");
    }
}

/// A run that flies to its end records into columns reserved for it up front (no regrowth,
/// so no copies), on the scalar path and in the lanes alike; the reservation is the sample
/// count or one more (a sample on the end is also the final state).
#[test]
fn recorded_runs_fill_columns_reserved_for_their_planned_samples() {
    use samara::trajectory::Trajectory;
    let mut s = Scenario::preset("baseline").unwrap();
    s.run.duration_s = 0.5;
    for dt in [0.001, 0.003, 0.0007] {
        s.run.output_interval_s = dt;
        let planned = Trajectory::planned_samples(s.run.duration_s, dt);
        let scalar = simulate(&s).unwrap().trajectory;
        let lane =
            samara::lanes::stepper::fly_recorded(&[&s], &samara::simulation::own_actuators(&[&s]))
                .pop()
                .unwrap()
                .unwrap()
                .trajectory;
        for t in [&scalar, &lane] {
            let n = t.len();
            assert!(
                n == planned || n + 1 == planned,
                "dt {dt}: {n} of {planned}"
            );
            for c in &t.columns {
                assert_eq!(c.capacity(), planned, "dt {dt}: a column grew");
            }
        }
    }
    assert_eq!(Trajectory::planned_samples(10.0, 0.0), 2);
    assert_eq!(
        Trajectory::planned_samples(1e9, 1e-3),
        Trajectory::MAX_RESERVED
    );
}
