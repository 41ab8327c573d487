//! The drift-in-wind study of the report (`samara::thesis::wind`): what must hold of it
//! whatever the turbulence draws. The whole study is flown once and shared by the tests.

use std::sync::OnceLock;

use samara::thesis::run_all;
use samara::thesis::wind::{
    classify, conditions, drift_study, drifts, quartiles, summary, table, Drift, Outcome,
    DURATION_S, SEEDS_PER_SEVERITY, VEHICLES,
};

fn study() -> &'static [Drift] {
    static D: OnceLock<Vec<Drift>> = OnceLock::new();
    D.get_or_init(|| {
        let runs = run_all(drift_study().runs, &|_| {}).unwrap();
        for r in &runs {
            assert!(
                r.run.termination.failure().is_none(),
                "{}: {}",
                r.scenario.name,
                r.run.termination
            );
        }
        drifts(&runs).unwrap()
    })
}

fn find<'a>(d: &'a [Drift], v: &str, group_starts: &str, seed: Option<u64>) -> &'a Drift {
    d.iter()
        .find(|x| x.vehicle == v && x.group.starts_with(group_starts) && x.seed == seed)
        .unwrap()
}

#[test]
fn the_study_flies_twenty_seeds_a_severity_to_the_ground_and_labels_every_column() {
    let c = conditions();
    assert_eq!(drift_study().runs.len(), c.len() * VEHICLES.len());
    for name in ["light turbulence", "moderate turbulence"] {
        let seeds: Vec<u64> = c
            .iter()
            .filter(|x| x.group.starts_with(name))
            .filter_map(|x| x.seed)
            .collect();
        assert!(seeds.len() >= 20, "{name}: {seeds:?}");
        assert_eq!(seeds, (1..=SEEDS_PER_SEVERITY).collect::<Vec<_>>());
    }
    // every column header names its mean wind, and W20 where there is turbulence
    for x in &c {
        assert!(x.group.contains("mean wind"), "{}", x.group);
        match x.w20_m_s {
            Some(w) => assert!(
                x.group.contains(&format!("W20 = {w:.2} m/s")),
                "{}",
                x.group
            ),
            None => assert!(x.group.contains("no turbulence"), "{}", x.group),
        }
    }
    let d = study();
    let (head, rows) = table(d);
    for x in &c {
        assert!(head.contains(&x.group), "{head:?} lacks {}", x.group);
    }
    // every flight landed or is reported as not landed, none silently cut
    for x in d {
        match x.outcome {
            Outcome::NotLanded => assert!((x.t_end - DURATION_S).abs() < 1e-9),
            Outcome::Failed => {}
            _ => assert!(x.t_end < DURATION_S, "{}: {}", x.condition, x.t_end),
        }
    }
    let counts = rows
        .iter()
        .filter(|r| r[0].contains("flights counted"))
        .count();
    assert_eq!(counts, VEHICLES.len());
    // the counts add up to the seeds of each turbulent column
    for r in rows
        .iter()
        .filter(|r| r[0].starts_with("baseline: flights"))
    {
        let light: Vec<usize> = r[4]
            .split(" / ")
            .map(|s| s.split(' ').next().unwrap().parse().unwrap())
            .collect();
        assert_eq!(
            light[0] + light[1] + light[2],
            SEEDS_PER_SEVERITY as usize,
            "{r:?}"
        );
    }
    assert!(summary(d).len() == 2);
}

#[test]
fn regress_the_wind_study_keeps_galilean_steering_and_lands_every_seed() {
    let d = study();
    let still_air = "still air";
    for v in VEHICLES {
        let still = find(d, v, still_air, None);
        let steady = find(d, v, "steady wind", None);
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
        assert!((steady.t_end - still.t_end).abs() < 1e-9);
    }
    // the still-air baseline autorotates, Case 4's resonance makes it tumble (thesis 4.3.4)
    assert_eq!(
        find(d, "baseline", still_air, None).outcome,
        Outcome::Autorotating
    );
    assert_eq!(
        find(d, "case4", still_air, None).outcome,
        Outcome::LostAutorotation
    );
    // different seeds, different air
    let a = find(d, "baseline", "light", Some(1)).end;
    let b = find(d, "baseline", "light", Some(2)).end;
    assert!((a[0] - b[0]).hypot(a[1] - b[1]) > 1.0);
    // with the evolving field every uncontrolled flight comes down within the cap; with the
    // old frozen field 1 of 20 light and 4 of 20 moderate flights were still aloft at 150 s
    for x in d.iter().filter(|x| x.vehicle == "baseline") {
        assert_ne!(x.outcome, Outcome::NotLanded, "{}", x.condition);
    }
    // stronger turbulence on a stronger mean wind carries the vehicle further (medians)
    let median_x = |g: &str| {
        let v: Vec<f64> = d
            .iter()
            .filter(|x| x.vehicle == "baseline" && x.group.starts_with(g))
            .map(|x| x.end[0])
            .collect();
        quartiles(&v).unwrap().median
    };
    let steady_x = find(d, "baseline", "steady wind", None).end[0];
    assert!(median_x("moderate") > median_x("light") && median_x("light") > steady_x);
    // the spreads the report compares with the old field's (light turbulence: flight-time
    // interquartile range 21.0 s, largest crosswind drift 141.0 m) are narrower now
    let light: Vec<&Drift> = d
        .iter()
        .filter(|x| x.vehicle == "baseline" && x.group.starts_with("light"))
        .collect();
    let t = quartiles(&light.iter().map(|x| x.t_end).collect::<Vec<_>>()).unwrap();
    let y_max = light.iter().map(|x| x.end[1].abs()).fold(0.0, f64::max);
    assert!(t.q3 - t.q1 < 0.75 * 21.0, "{t:?}");
    assert!(y_max < 0.75 * 141.0, "{y_max}");
}

#[test]
fn the_same_seed_flies_the_same_flight() {
    let c = conditions();
    let air = c.iter().find(|x| x.seed == Some(3)).unwrap();
    let s = samara::thesis::wind::scenario("baseline", air);
    let jobs = vec![
        samara::thesis::Labelled::new("a", s.clone()),
        samara::thesis::Labelled::new("b", s),
    ];
    let runs = run_all(jobs, &|_| {}).unwrap();
    let (a, b) = (runs[0].trajectory(), runs[1].trajectory());
    let x = samara::column::Column::X;
    assert_eq!(a.column(x).unwrap(), b.column(x).unwrap());
    // and it is the study's flight
    let d = find(study(), "baseline", "light", Some(3));
    assert_eq!(d.end[0], *a.column(x).unwrap().last().unwrap());
}

/// A synthetic flight of `vehicle` in column `group`.
fn flight(vehicle: &str, group: &str, seed: Option<u64>, t: f64, steered_x: f64) -> Drift {
    Drift {
        vehicle: vehicle.into(),
        condition: format!("{group} {seed:?}"),
        group: group.into(),
        seed,
        end: [steered_x + 100.0, 0.0],
        t_end: t,
        max_air_descent_m_s: 0.8,
        outcome: Outcome::Autorotating,
        steered: [steered_x, 0.0],
        baseline_outcome: Outcome::Autorotating,
    }
}

#[test]
fn one_tumbling_flight_does_not_move_the_statistics() {
    let mut d = vec![];
    for v in VEHICLES {
        d.push(flight(v, "still", None, 25.0, 1.0));
    }
    for seed in 1..=20 {
        for v in VEHICLES {
            d.push(flight(
                v,
                "turbulent",
                Some(seed),
                20.0 + seed as f64,
                seed as f64 * 0.1,
            ));
        }
    }
    // the still-air case 4 tumbles, as in the study
    d[4].max_air_descent_m_s = 7.9;
    let mut clean = d.clone();
    classify(&mut clean);
    let (_, before) = table(&clean);
    // one more seed in which case1 tumbles: a huge descent rate, an absurd flight
    let mut tumble = flight("case1", "turbulent", Some(21), 5.0, -500.0);
    tumble.max_air_descent_m_s = 8.0;
    let mut with = d.clone();
    with.push(tumble);
    classify(&mut with);
    assert_eq!(
        with.last().unwrap().outcome,
        Outcome::LostAutorotation,
        "the threshold is 3 x the still-air baseline's 0.8 m/s"
    );
    let (_, after) = table(&with);
    let row = |rows: &[Vec<String>], name: &str| {
        rows.iter()
            .find(|r| r[0].starts_with(name))
            .unwrap()
            .clone()
    };
    let (b, a) = (row(&before, "case1: along"), row(&after, "case1: along"));
    assert_eq!(b, a, "the tumbling flight moved case1's steering");
    assert_eq!(row(&after, "case1: flights")[2], "20 / 1 / 0");
    assert_eq!(row(&before, "case1: flights")[2], "20 / 0 / 0");
    // a mean would have moved by 500 / 21 = 24 m
    // the uncontrolled vehicle losing autorotation takes its seed out of every case's steering
    let mut base_lost = d.clone();
    let k = base_lost
        .iter()
        .position(|x| x.vehicle == "baseline" && x.seed == Some(20))
        .unwrap();
    base_lost[k].max_air_descent_m_s = 5.0;
    classify(&mut base_lost);
    assert!(base_lost
        .iter()
        .filter(|x| x.seed == Some(20))
        .all(|x| x.baseline_outcome == Outcome::LostAutorotation));
    let (_, rows) = table(&base_lost);
    let case2 = row(&rows, "case2: along");
    // 19 seeds left: steering 0.1 .. 1.9, median 1.0
    assert!(case2[2].starts_with("1.00 [0.55, 1.45]"), "{case2:?}");
    // and Case 4, which tumbles in still air too, keeps its tumbling flights
    let mut c4 = d.clone();
    for x in c4.iter_mut().filter(|x| x.vehicle == "case4") {
        x.max_air_descent_m_s = 6.0;
    }
    classify(&mut c4);
    assert!(row(&table(&c4).1, "case4: flights")[2].starts_with("20 / 20 / 0"));
}

#[test]
fn quartiles_interpolate_and_resist_an_outlier() {
    let q = quartiles(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
    assert_eq!((q.q1, q.median, q.q3), (2.0, 3.0, 4.0));
    let q = quartiles(&[1.0, 2.0, 3.0, 4.0]).unwrap();
    assert_eq!((q.q1, q.median, q.q3), (1.75, 2.5, 3.25));
    let outlier = quartiles(&[1.0, 2.0, 3.0, 4.0, 1e9]).unwrap();
    assert_eq!(outlier.median, 3.0);
    assert!(quartiles(&[f64::NAN]).is_none());
}
