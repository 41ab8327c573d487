//! A scenario's own events (`[[events]]`) fly in the SIMD lanes: each lane locates them on its
//! own dense output, records them and stops at a terminal one, as the scalar path does.

use samara::event::{Crossing, EventSpec};
use samara::fleet::Fleet;
use samara::lanes::{self, stepper};
use samara::scenario::Scenario;
use samara::simulation::simulate;
use samara::termination::Termination;

/// Case 2 released 6 m up with three events of its own: a recorded altitude crossing, a
/// recorded time and (with `terminal`) an altitude crossing that ends the flight.
fn with_events(terminal_at_m: Option<f64>, fraction: f64) -> Scenario {
    let mut s = Scenario::preset("case2")
        .unwrap()
        .with_overrides(&[
            "initial.z_m=6",
            "run.ground_altitude_m=0",
            "run.duration_s=12",
            "run.output_interval_s=0.01",
        ])
        .unwrap()
        .with("vehicle.moving_mass_fraction", fraction)
        .unwrap();
    s.events.push(EventSpec::Altitude {
        name: Some("five-metres".into()),
        altitude_m: 5.0,
        direction: Crossing::Falling,
        terminal: false,
    });
    s.events.push(EventSpec::Time {
        name: Some("half-second".into()),
        at_s: 0.5,
        terminal: false,
    });
    if let Some(z) = terminal_at_m {
        s.events.push(EventSpec::Altitude {
            name: Some("stop".into()),
            altitude_m: z,
            direction: Crossing::Falling,
            terminal: true,
        });
    }
    s
}

#[test]
fn scenario_events_are_located_in_lanes_as_alone() {
    let flights = [
        with_events(None, 0.4),
        with_events(Some(2.5), 0.4),
        with_events(Some(4.0), 0.6),
        with_events(None, 0.2),
        with_events(Some(1.0), 0.3),
    ];
    let refs: Vec<&Scenario> = flights.iter().collect();
    assert!(refs.iter().all(|s| lanes::batchable(s)));
    let in_lanes = stepper::fly_recorded(&refs, &samara::simulation::own_actuators(&refs));
    for (i, (s, lane)) in flights.iter().zip(&in_lanes).enumerate() {
        let lane = lane.as_ref().unwrap();
        let alone = simulate(s).unwrap();
        let names = |r: &samara::simulation::RunOutput| -> Vec<String> {
            r.events.iter().map(|e| e.name.clone()).collect()
        };
        assert_eq!(names(lane), names(&alone), "flight {i}");
        assert!(names(lane).contains(&"five-metres".to_string()));
        assert!(names(lane).contains(&"half-second".to_string()));
        for (a, b) in lane.events.iter().zip(&alone.events) {
            let (ta, tb) = (a.observation.t, b.observation.t);
            assert!(
                (ta - tb).abs() < 1e-7,
                "flight {i} {}: {ta} vs {tb}",
                a.name
            );
            if a.name == "half-second" {
                assert!((ta - 0.5).abs() < 1e-12, "{ta}");
            } else {
                // located on the crossing itself
                let target = if a.name == "five-metres" { 5.0 } else { -1.0 };
                if target > 0.0 {
                    assert!((a.observation.altitude() - target).abs() < 1e-9);
                }
            }
        }
        match (&lane.termination, &alone.termination) {
            (Termination::Event { name: a, t: ta }, Termination::Event { name: b, t: tb }) => {
                assert_eq!(a, b, "flight {i}");
                assert!((ta - tb).abs() < 1e-7, "flight {i}: {ta} vs {tb}");
            }
            (a, b) => assert_eq!(a.kind(), b.kind(), "flight {i}"),
        }
        // a terminal event ends the flight at its altitude, before the ground
        if let Some(EventSpec::Altitude { altitude_m, .. }) = s
            .events
            .iter()
            .find(|e| matches!(e, EventSpec::Altitude { terminal: true, .. }))
        {
            let z = *lane.final_row.get(3).unwrap();
            assert!((z - altitude_m).abs() < 1e-9, "flight {i}: z = {z}");
        }
        assert_eq!(lane.trajectory.len(), alone.trajectory.len(), "flight {i}");
    }
    // the runner sends them to the lanes: the same bits as the lanes alone
    let via_fleet = Fleet::new().flights(&refs);
    for (a, b) in via_fleet.iter().zip(&in_lanes) {
        assert_eq!(a.as_ref().unwrap().final_row, b.as_ref().unwrap().final_row);
    }
}
