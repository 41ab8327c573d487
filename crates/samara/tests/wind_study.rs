//! The drift-in-wind study of the report (`samara::thesis::wind`): what must hold of it
//! whatever the turbulence draws.

use samara::thesis::run_all;
use samara::thesis::wind::{conditions, drift_study, drifts, VEHICLES};

#[test]
fn regress_the_wind_study_keeps_galilean_steering_and_every_run_flies() {
    let study = drift_study();
    assert_eq!(study.runs.len(), conditions().len() * VEHICLES.len());
    let runs = run_all(study.runs, &|_| {}).unwrap();
    for r in &runs {
        assert!(
            r.run.termination.failure().is_none(),
            "{}: {}",
            r.scenario.name,
            r.run.termination
        );
    }
    let d = drifts(&runs).unwrap();
    let find = |v: &str, c: &str| {
        d.iter()
            .find(|x| x.vehicle == v && x.condition == c)
            .unwrap()
    };
    for v in VEHICLES {
        let still = find(v, "still air");
        let steady = find(v, "steady 3 m/s");
        // a uniform steady wind carries everything along: the steering is unchanged
        for i in 0..2 {
            assert!(
                (still.steered[i] - steady.steered[i]).abs() < 1e-4,
                "{v}: {:?} vs {:?}",
                still.steered,
                steady.steered
            );
        }
        assert!((steady.end[0] - still.end[0] - 3.0 * steady.t_end).abs() < 1e-4);
    }
    // different seeds, different air
    let a = find("baseline", "light turbulence, seed 1").end;
    let b = find("baseline", "light turbulence, seed 2").end;
    assert!((a[0] - b[0]).hypot(a[1] - b[1]) > 1.0);
    // stronger turbulence on a stronger mean wind carries the vehicle further
    let light = find("baseline", "light turbulence, seed 1").end[0];
    let moderate = find("baseline", "moderate turbulence, seed 1").end[0];
    assert!(moderate > light && light > find("baseline", "steady 3 m/s").end[0]);
}
