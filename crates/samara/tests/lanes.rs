//! Vehicles in SIMD lanes (`samara::lanes`): the batched right-hand side against the scalar
//! `Thesis::derivative`, a lane's independence from its neighbours, and batched study rows
//! against the scalar `summarize`, bit-identical across lanes, companions, threads and shards.

use proptest::prelude::*;
use samara::actuator::MassLaw;
use samara::fleet::Fleet;
use samara::formulation::thesis::Thesis;
use samara::formulation::{Dynamics, Formulation};
use samara::lanes::{self, LaneModel, LaneState, LANES};
use samara::scenario::Scenario;
use samara::study::{Shard, Study};
use samara::summary::FlightSummary;
use samara::summary_record::{CaseRow, FLOAT_COLUMNS};
use samara::wind::WindSpec;

/// `environment.wind` of steady components with these velocities (m/s); none is still air.
fn steady_wind(terms: &[[f64; 3]]) -> String {
    let parts: Vec<String> = terms
        .iter()
        .map(|w| {
            format!(
                "{{kind=\"steady\", velocity_m_s=[{}, {}, {}]}}",
                w[0], w[1], w[2]
            )
        })
        .collect();
    format!("environment.wind=[{}]", parts.join(", "))
}

/// The baseline vehicle with this moving-mass fraction, mass and node count in the steady
/// wind of `wind` (components), beside `VARYING_WINDS[k]` for `varying` = Some(k).
fn vehicle(
    frac: f64,
    mass: f64,
    nodes: usize,
    wind: &[[f64; 3]],
    varying: Option<usize>,
) -> Thesis {
    let steady = steady_wind(wind);
    let steady = steady
        .trim_start_matches("environment.wind=[")
        .trim_end_matches(']');
    let parts: Vec<&str> = [steady]
        .into_iter()
        .filter(|p| !p.is_empty())
        .chain(varying.map(|k| VARYING_WINDS[k]))
        .collect();
    let s = Scenario::preset("baseline")
        .unwrap()
        .with_overrides(&[
            &format!("vehicle.moving_mass_fraction={frac}"),
            &format!("vehicle.mass_kg={mass}"),
            &format!("aero.nodes_per_panel={nodes}"),
            &format!("environment.wind=[{}]", parts.join(", ")),
        ])
        .unwrap();
    assert!(lanes::batchable(&s));
    Thesis::build(&s).unwrap()
}

fn law(kind: u8, a: f64, b: f64) -> MassLaw {
    match kind {
        0 => MassLaw::hold(a),
        1 => MassLaw::Linear {
            t0: 0.3,
            s0: a,
            slope: b,
        },
        2 => MassLaw::TimeSine { t1: 0.5, r_ub: a },
        _ => MassLaw::PhaseSine { phi1: 1.0, r_ub: a },
    }
}

/// A random autorotation-like state: theta within the coning limit, any phi up to 1.6e3 rad.
fn state() -> impl Strategy<Value = [f64; 12]> {
    (
        proptest::array::uniform6(-5.0f64..5.0),
        -1.3f64..1.3,
        -1.6e3f64..1.6e3,
        -3.0f64..3.0,
        proptest::array::uniform3(-100.0f64..100.0),
    )
        .prop_map(|(pv, th, ph, ps, r)| {
            [
                pv[0], pv[1], pv[2], pv[3], pv[4], pv[5], th, ph, ps, r[0], r[1], r[2],
            ]
        })
}

/// A steady wind of 0 (still air) to 3 components, each within +-5.77/k m/s per axis for k
/// components, so the sum's |W| is at most 10 m/s.
fn wind() -> impl Strategy<Value = Vec<[f64; 3]>> {
    (0usize..4).prop_flat_map(|k| {
        let bound = 5.77 / k.max(1) as f64;
        proptest::collection::vec(proptest::array::uniform3(-bound..bound), k)
    })
}

/// One lane: (moving-mass fraction, mass, nodes per panel), (law kind, law parameters), t, y,
/// the steady wind's components.
type LaneCase = (
    (f64, f64, usize),
    (u8, f64, f64),
    f64,
    [f64; 12],
    Vec<[f64; 3]>,
);

/// One lane's vehicle, law, point and wind.
fn lane_case() -> impl Strategy<Value = LaneCase> {
    (
        (0.0f64..0.8, 5e-5f64..5e-4, 2usize..8),
        (0u8..4, 0.0f64..0.03, -0.05f64..0.05),
        0.0f64..20.0,
        state(),
        wind(),
    )
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-12 * scale
}

/// One lane's case and the kind of its varying wind (`VARYING_WINDS`), if any.
type VaryingCase = (LaneCase, Option<usize>);

/// One lane's case with a varying wind (the kind of `VARYING_WINDS`, or none).
fn varying_case() -> impl Strategy<Value = VaryingCase> {
    (
        lane_case(),
        proptest::option::of(0usize..VARYING_WINDS.len()),
    )
}

/// Fills lanes with `cases` (Q raised 10 m, so the shear and height tables blow) and returns
/// the lanes' derivative and each lane's scalar one.
fn fill(cases: &[VaryingCase]) -> (LaneState, Vec<[f64; 12]>) {
    let mut models = Vec::new();
    let mut t = [0.0; LANES];
    let mut y: LaneState = [[0.0; LANES]; 12];
    let mut laws = [MassLaw::hold(0.0); LANES];
    let mut scalar = Vec::new();
    for (l, (((frac, mass, nodes), (kind, a, b), tl, yl, w), varying)) in cases.iter().enumerate() {
        let th = vehicle(*frac, *mass, *nodes, w, *varying);
        let mut yl = *yl;
        yl[2] += 10.0;
        t[l] = *tl;
        laws[l] = law(*kind, *a, *b);
        for n in 0..12 {
            y[n][l] = yl[n];
        }
        let mut d = [0.0; 12];
        th.derivative(*tl, &yl, &laws[l], &mut d);
        scalar.push(d);
        models.push(th);
    }
    let mut model = LaneModel::default();
    for (l, th) in models.iter().enumerate() {
        model.set_lane(l, th);
    }
    let winds: [Option<&samara::wind::WindField>; LANES] = std::array::from_fn(|l| {
        // a lane whose wind is not uniform and steady takes its field (as set_lane decides)
        let w = &models[l].air.wind;
        w.uniform().is_none().then_some(w)
    });
    let mut dy = [[0.0; LANES]; 12];
    if winds.iter().all(Option::is_none) {
        model.derivative(&t, &y, &laws, &mut dy);
    } else {
        model.derivative_in(&t, &y, &laws, &winds, &mut dy);
    }
    (dy, scalar)
}

/// Each lane's derivative of `cases` is the scalar one to 1e-12 relative: component i of lane
/// l against `Thesis::derivative`, relative to the size of the terms that make it up (the
/// largest |dy| among the translational components, or among the rotational ones and the
/// products of two Euler rates).
fn agrees_with_the_scalar(cases: &[VaryingCase]) -> Result<(), TestCaseError> {
    let (dy, scalar) = fill(cases);
    for (l, d) in scalar.iter().enumerate() {
        let trans = d[3..6].iter().fold(0.0f64, |m, v| m.max(v.abs())) + 1e-300;
        // the gyroscopic terms (products of two rates) are part of every rotational
        // component, and cancel in some
        let yl = &(cases[l].0).3;
        let rates = yl[9..12].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let rot = d[9..12].iter().fold(rates * rates, |m, v| m.max(v.abs())) + 1e-300;
        for n in 0..12 {
            let scale = if n < 6 {
                trans.max(d[n].abs())
            } else {
                rot.max(d[n].abs())
            };
            prop_assert!(
                close(dy[n][l], d[n], scale),
                "lane {l} component {n}: {} vs scalar {} (scale {scale:e})",
                dy[n][l],
                d[n]
            );
        }
    }
    Ok(())
}

/// Lane `slot`'s derivative, `me` beside `others`, is the same bits as `me` in every lane.
fn same_bits_beside_others(
    me: VaryingCase,
    others: &[VaryingCase],
    slot: usize,
) -> Result<(), TestCaseError> {
    let mut mixed = others.to_vec();
    mixed.insert(slot, me.clone());
    let (alone, _) = fill(&[me.clone(), me.clone(), me.clone(), me]);
    let (with_others, _) = fill(&mixed);
    for n in 0..12 {
        prop_assert_eq!(with_others[n][slot].to_bits(), alone[n][0].to_bits());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Each lane's derivative is the scalar one to 1e-12 relative ([`agrees_with_the_scalar`]),
    /// in still air or a steady wind of up to three components (|W| up to 10 m/s).
    #[test]
    fn each_lane_agrees_with_the_scalar_right_hand_side(
        cases in proptest::array::uniform4(lane_case())
    ) {
        agrees_with_the_scalar(&cases.map(|c| (c, None)))?;
    }

    /// A lane's derivative is the same bits whatever the other lanes hold and whichever lane
    /// it sits in (other lanes get other vehicles, node counts, laws, states and winds).
    #[test]
    fn a_lane_is_bit_identical_whatever_its_neighbours(
        me in lane_case(), others in proptest::array::uniform3(lane_case()), slot in 0usize..LANES
    ) {
        same_bits_beside_others((me, None), &others.map(|c| (c, None)), slot)?;
    }
}

/// A study of `n` flights over moving-mass fractions 0..0.8 at rtol 1e-6 dropped from 12 m
/// onto the ground, every third one with the Case 2 move of the mass (three segments).
fn fraction_sweep(n: usize, extra: &[&str]) -> Study {
    let extra: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
    sweep(n, |_| extra.clone())
}

/// [`fraction_sweep`] in steady winds, different for every case, all batchable: every fourth
/// case in still air, the others in a wind of 0 to 2.5 m/s in any horizontal direction (with a
/// vertical part in every second one), as one component or split into two; one in three of the
/// windy cases is released at rest relative to the ground (the wind strikes it as a sudden
/// gust), the others drifting with the air (`initial.moving_with_air`).
fn windy_sweep(n: usize) -> Study {
    sweep(n, |i| {
        if i % 4 == 3 {
            return Vec::new();
        }
        let speed = 2.5 * (0.618_034 * i as f64).fract();
        let (s, c) = (2.4 * i as f64).sin_cos();
        let vertical = if i % 2 == 0 { 0.0 } else { 0.1 * s };
        let w = [speed * c, speed * s, vertical];
        let terms = if i % 4 == 1 {
            vec![
                [0.5 * w[0], 0.25 * w[1], w[2]],
                [0.5 * w[0], 0.75 * w[1], 0.0],
            ]
        } else {
            vec![w]
        };
        vec![
            steady_wind(&terms),
            format!("initial.moving_with_air={}", i % 3 != 0),
        ]
    })
}

/// The study of [`fraction_sweep`] with overrides `extra(i)` for case i.
fn sweep(n: usize, extra: impl Fn(usize) -> Vec<String>) -> Study {
    let runs = (0..n).map(|i| {
        let frac = 0.8 * i as f64 / n as f64;
        let base = Scenario::preset(if i % 3 == 2 { "case2" } else { "baseline" }).unwrap();
        let mut o = vec![
            format!("vehicle.moving_mass_fraction={frac}"),
            "integrator.rtol=1e-6".to_string(),
            "integrator.atol=1e-6".to_string(),
            "initial.z_m=12".to_string(),
            "run.ground_altitude_m=0".to_string(),
        ];
        o.extend(extra(i));
        let refs: Vec<&str> = o.iter().map(String::as_str).collect();
        (format!("f{frac}"), base.with_overrides(&refs).unwrap())
    });
    Study::of_scenarios("fractions", runs)
}

/// A row without its wall time (the one field that is a measurement).
fn key(row: &CaseRow) -> String {
    let mut r = row.clone();
    if let Some(s) = r.summary.as_mut() {
        s.wall_time_s = 0.0;
    }
    format!("{r:?}")
}

fn bits(s: &FlightSummary) -> Vec<Option<u64>> {
    FLOAT_COLUMNS
        .iter()
        .filter(|c| c.0 != "wall_time_s")
        .map(|c| c.2(s).map(f64::to_bits))
        .collect()
}

#[test]
fn a_case_row_is_the_same_bits_whatever_its_lane_batch_threads_and_shard() {
    rows_do_not_depend_on_placement(&fraction_sweep(13, &["run.duration_s=6"]));
}

/// The same in steady winds, each case its own (so every lane's neighbours fly in other winds).
#[test]
fn a_case_row_in_steady_wind_is_the_same_bits_whatever_its_lane_batch_threads_and_shard() {
    rows_do_not_depend_on_placement(&windy_sweep(13));
}

/// Flies `study` (13 cases) on one and two threads, reversed, one case at a time and in three
/// shards, and requires each row (the wall time aside) to be the same bits every time.
fn rows_do_not_depend_on_placement(study: &Study) {
    let all: Vec<usize> = (0..study.len()).collect();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let reference: Vec<String> = one
        .install(|| Fleet::new().case_rows(study, &all))
        .iter()
        .map(|r| key(r.as_ref().unwrap()))
        .collect();
    // two threads
    let rows = two.install(|| Fleet::new().case_rows(study, &all));
    for (r, k) in rows.iter().zip(&reference) {
        assert_eq!(&key(r.as_ref().unwrap()), k);
    }
    // reversed order (every case in another lane, beside other companions)
    let rev: Vec<usize> = all.iter().rev().copied().collect();
    let rows = two.install(|| Fleet::new().case_rows(study, &rev));
    for (i, r) in rev.iter().zip(&rows) {
        assert_eq!(&key(r.as_ref().unwrap()), &reference[*i]);
    }
    // each case alone, and in shards of 3
    for i in [0, 5, 12] {
        let r = Fleet::new().case_rows(study, &[i]);
        assert_eq!(key(r[0].as_ref().unwrap()), reference[i]);
    }
    for s in 0..3 {
        let shard = Shard { index: s, count: 3 };
        let idx: Vec<usize> = study.shard(shard).collect();
        let rows = one.install(|| Fleet::new().case_rows(study, &idx));
        for (i, r) in idx.iter().zip(&rows) {
            assert_eq!(&key(r.as_ref().unwrap()), &reference[*i]);
        }
    }
    // an index past the end is None; a mixed batch with a scalar-only case keeps the others
    assert!(Fleet::new().case_rows(study, &[99])[0].is_none());
    let summaries: Vec<_> = rows_bits(study, &all);
    assert_eq!(summaries.len(), 13);
}

fn rows_bits(study: &Study, idx: &[usize]) -> Vec<Vec<Option<u64>>> {
    Fleet::new()
        .case_rows(study, idx)
        .into_iter()
        .map(|r| bits(r.unwrap().summary.as_ref().unwrap()))
        .collect()
}

/// Largest relative difference of each summary metric between the lanes and the scalar path,
/// over a sweep of `n` flights.
fn worst_difference(n: usize, extra: &[&str]) -> Vec<(&'static str, f64)> {
    worst_difference_of(&fraction_sweep(n, extra)).worst
}

/// How the lanes' summaries of a study compare with the scalar path's.
struct Agreement {
    /// Each metric's largest relative difference.
    worst: Vec<(&'static str, f64)>,
    /// Each case's largest relative difference over its metrics.
    per_case: Vec<f64>,
    /// The scalar path's summaries (each flown once).
    scalar: Vec<FlightSummary>,
}

/// The largest relative difference of the metrics of `a` and `b` (below 1e-3 in their unit:
/// absolute), the wall time aside.
fn relative_difference(a: &FlightSummary, b: &FlightSummary) -> f64 {
    let mut d = 0.0f64;
    for c in FLOAT_COLUMNS.iter().filter(|c| c.0 != "wall_time_s") {
        if let (Some(x), Some(y)) = (c.2(a), c.2(b)) {
            d = d.max((x - y).abs() / y.abs().max(1e-3));
        }
    }
    d
}

/// Largest relative difference of each summary metric between the lanes and the scalar path
/// over `study`, every case of which must be batchable, and each case's largest over its
/// metrics; the terminations and events equal, the step counts within 3 %.
fn worst_difference_of(study: &Study) -> Agreement {
    let n = study.len();
    for i in 0..n {
        let spec = study.spec(i).unwrap();
        assert!(
            lanes::batchable(spec.scenario.as_ref().unwrap()),
            "case {i}"
        );
    }
    let idx: Vec<usize> = (0..n).collect();
    let batched = Fleet::new().case_rows(study, &idx);
    let mut worst: Vec<(&'static str, f64)> = FLOAT_COLUMNS
        .iter()
        .filter(|c| c.0 != "wall_time_s")
        .map(|c| (c.0, 0.0))
        .collect();
    let mut per_case = vec![0.0f64; n];
    let mut scalars = Vec::with_capacity(n);
    for (i, row) in batched.iter().enumerate() {
        let lane = row.as_ref().unwrap().summary.clone().unwrap();
        let scalar = samara::summary_record::case_row(study, i)
            .unwrap()
            .summary
            .unwrap();
        assert_eq!(lane.termination, scalar.termination, "case {i}");
        assert_eq!(lane.event, scalar.event, "case {i}");
        let cols = FLOAT_COLUMNS.iter().filter(|c| c.0 != "wall_time_s");
        for (w, c) in worst.iter_mut().zip(cols) {
            match (c.2(&lane), c.2(&scalar)) {
                (Some(a), Some(b)) => {
                    let d = (a - b).abs() / b.abs().max(1e-3);
                    w.1 = w.1.max(d);
                    per_case[i] = per_case[i].max(d);
                }
                (None, None) => {}
                other => panic!("case {i} {}: {other:?}", c.0),
            }
        }
        // the step counts of the two paths are near each other
        let ratio = lane.steps as f64 / scalar.steps as f64;
        assert!(
            (0.97..1.03).contains(&ratio),
            "case {i}: steps {} vs {}",
            lane.steps,
            scalar.steps
        );
        scalars.push(scalar);
    }
    Agreement {
        worst,
        per_case,
        scalar: scalars,
    }
}

/// Every summary metric of a batched flight agrees with the scalar `summarize` to 1e-7
/// relative (metrics below 1e-3 in their unit: to 1e-10 absolute), on a 40-flight sweep with
/// the ground and the Case 2 move of the mass; measured: 1.6e-9 over 200 flights
/// (docs/lanes.md).
#[test]
fn batched_summaries_agree_with_the_scalar_path() {
    let worst = worst_difference(40, &[]);
    for (name, d) in &worst {
        assert!(*d < 1e-7, "{name}: {d:e}");
    }
}

/// The same in steady winds (one or two components, up to 2.5 m/s, with and without
/// `initial.moving_with_air`; two of the flights tumble past the coning limit) on 40 flights;
/// measured: 8e-9 here (docs/lanes.md for 200).
#[test]
fn batched_summaries_agree_with_the_scalar_path_in_steady_wind() {
    let worst = worst_difference_of(&windy_sweep(40)).worst;
    for (name, d) in &worst {
        assert!(*d < 1e-7, "{name}: {d:e}");
    }
}

/// Every kind of wind flies in lanes (alone or beside a steady component); ISA air, gravity
/// that varies with height, another formulation or DOPRI5 keep a scenario on the scalar path.
#[test]
fn every_wind_is_batchable_but_not_varying_air_or_gravity() {
    let base = Scenario::preset("baseline").unwrap();
    let with = |w: &str| base.with_overrides(&[&format!("environment.wind=[{w}]")]);
    let steady = "{kind=\"steady\", velocity_m_s=[1.0, 0.0, 0.0]}";
    assert!(lanes::batchable(&with(steady).unwrap()));
    assert!(lanes::batchable(
        &with(&format!("{steady}, {steady}")).unwrap()
    ));
    for other in VARYING_WINDS {
        assert!(lanes::batchable(&with(other).unwrap()), "{other}");
        assert!(
            lanes::batchable(&with(&format!("{steady}, {other}")).unwrap()),
            "{other}"
        );
    }
    for o in [
        "environment.atmosphere=\"isa\"",
        "environment.gravity_model=\"inverse-square\"",
        "formulation=\"rigid-body\"",
        "integrator.method=\"dopri5\"",
    ] {
        assert!(
            !lanes::batchable(&base.with_overrides(&[o]).unwrap()),
            "{o}"
        );
    }
}

/// A wind component of each kind that varies in time or space: shear (power and log laws),
/// a gust, a height table and turbulence.
const VARYING_WINDS: [&str; 6] = [
    "{kind=\"power-law\", velocity_ref_m_s=[1.5, -0.5]}",
    "{kind=\"log-law\", velocity_ref_m_s=[1.0, 0.7]}",
    "{kind=\"gust\", start_s=1.0, amplitude_m_s=[1.0, -0.6, 0.3]}",
    "{kind=\"table\", axis=\"height\", at=[0.0, 6.0, 14.0], velocity_m_s=[[0.0, 0.0, 0.0], [1.5, 0.5, 0.0], [2.5, -0.5, 0.1]]}",
    "{kind=\"table\", axis=\"time\", at=[0.0, 2.0], velocity_m_s=[[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]]}",
    "{kind=\"turbulence\", severity=\"moderate\", seed=3}",
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// Each lane's derivative in a wind that varies (shear, gust, tables, turbulence, beside
    /// 0 to 3 steady components) is the scalar one to 1e-12 relative, as in steady air.
    #[test]
    fn each_lane_agrees_with_the_scalar_right_hand_side_in_varying_wind(
        cases in proptest::array::uniform4(varying_case())
    ) {
        agrees_with_the_scalar(&cases)?;
    }

    /// A lane in a varying wind (or beside lanes in one) is the same bits whatever its
    /// neighbours and whichever lane it sits in.
    #[test]
    fn a_lane_in_varying_wind_is_bit_identical_whatever_its_neighbours(
        me in varying_case(), others in proptest::array::uniform3(varying_case()),
        slot in 0usize..LANES
    ) {
        same_bits_beside_others(me, &others, slot)?;
    }
}

/// [`fraction_sweep`] in winds that vary, different for every case: every fifth case in
/// still air, every fifth in a steady wind, the others in one of `VARYING_WINDS` (turbulence
/// light and seeded per case), beside a steady 1-m/s component in every second one; every
/// windy case released drifting with the air (released at rest, the sudden wind sets some
/// tumbling, and such flights move as far when the wind changes by 1e-15: see the
/// steady-wind sweep in docs/lanes.md).
fn varying_sweep(n: usize) -> Study {
    sweep(n, |i| {
        let mut o = vec!["initial.moving_with_air=true".to_string()];
        match i % 5 {
            0 => return Vec::new(),
            1 => o.push(steady_wind(&[[0.8, -0.3, 0.0]])),
            _ => {
                let k = i % VARYING_WINDS.len();
                let v = VARYING_WINDS[k]
                    .replace("seed=3", &format!("seed={i}"))
                    .replace("moderate", "light");
                let steady = if i % 2 == 1 {
                    "{kind=\"steady\", velocity_m_s=[1.0, 0.0, 0.0]}, "
                } else {
                    ""
                };
                o.push(format!("environment.wind=[{steady}{v}]"));
            }
        }
        o
    })
}

/// Rows in varying winds are the same bits whatever the lane, companions, threads and shard.
#[test]
fn a_case_row_in_varying_wind_is_the_same_bits_whatever_its_lane_batch_threads_and_shard() {
    rows_do_not_depend_on_placement(&varying_sweep(13));
}

/// Summaries in varying winds agree with the scalar `summarize` (40 flights): the same
/// terminations and events, step counts within 3 %, every metric within 1e-7 relative for the
/// flights that land in a deterministic wind (shear, gust, tables); within 5e-3 for the
/// flights in turbulence or that tumble past the coning limit, which the scalar path moves by
/// as much when the wind changes by 1e-15 relative (measured in docs/lanes.md).
#[test]
fn batched_summaries_agree_with_the_scalar_path_in_varying_wind() {
    let study = varying_sweep(40);
    let agreement = worst_difference_of(&study);
    for (i, (d, scalar)) in agreement.per_case.iter().zip(&agreement.scalar).enumerate() {
        let scenario = study.spec(i).unwrap().scenario.unwrap();
        let turbulent = turbulent(&scenario);
        let tumbled = scalar.termination.is_failure();
        let bound = if turbulent || tumbled { 5e-3 } else { 1e-7 };
        assert!(
            *d < bound,
            "case {i} (turbulent {turbulent}, tumbled {tumbled}): {d:e}"
        );
    }
}

/// The measurement quoted in docs/lanes.md: 200 flights, printed (run with --ignored).
#[test]
#[ignore]
fn measure_agreement_over_200_flights() {
    for (name, d) in worst_difference(200, &[]) {
        println!("{name}: {d:.3e}");
    }
    println!("in steady wind:");
    let study = windy_sweep(200);
    let Agreement {
        worst,
        per_case,
        scalar,
    } = worst_difference_of(&study);
    for (name, d) in worst {
        println!("{name}: {d:.3e}");
    }
    // a case beyond 1e-7: how far the scalar path itself moves when the wind's x component
    // changes by 1e-15 relative (the flight's own conditioning)
    for (i, d) in per_case.iter().enumerate().filter(|(_, d)| **d > 1e-7) {
        let scenario = study.spec(i).unwrap().scenario.unwrap();
        let mut nudged = scenario.clone();
        if let Some(WindSpec::Steady { velocity_m_s }) = nudged.environment.wind.first_mut() {
            velocity_m_s[0] *= 1.0 + 1e-15;
        }
        let other = samara::simulation::summarize(&nudged).unwrap();
        let own = relative_difference(&other, &scalar[i]);
        println!(
            "case {i} ({:?}, moving with the air: {}): lanes against scalar {d:.3e}, scalar \
             against scalar with W_x (1 + 1e-15) {own:.3e}",
            scenario.environment.wind, scenario.initial.moving_with_air
        );
    }
    println!("in varying wind:");
    let study = varying_sweep(200);
    let agreement = worst_difference_of(&study);
    let (mut det, mut rough) = (0.0f64, 0.0f64);
    for (i, (d, base)) in agreement.per_case.iter().zip(&agreement.scalar).enumerate() {
        let scenario = study.spec(i).unwrap().scenario.unwrap();
        let turbulent = turbulent(&scenario);
        let tumbled = base.termination.is_failure();
        if turbulent || tumbled {
            rough = rough.max(*d);
        } else {
            det = det.max(*d);
        }
        if *d > 1e-7 {
            // the scalar path against itself with the vehicle's mass changed by 1e-15
            let mut nudged = scenario.clone();
            nudged.vehicle.mass_kg *= 1.0 + 1e-15;
            let other = samara::simulation::summarize(&nudged).unwrap();
            let own = relative_difference(&other, base);
            println!(
                "case {i} (turbulent {turbulent}, tumbled {tumbled}): lanes against scalar \
                 {d:.3e}, scalar against scalar with m (1 + 1e-15) {own:.3e}"
            );
        }
    }
    println!("deterministic winds, landed: {det:.3e}; turbulent or tumbled: {rough:.3e}");
}

/// Scenarios with trajectories for the recorded-flight tests: short Case 1 to 4 flights and
/// baseline drops onto the ground (a terminal event, so the last samples come before it and
/// the record closes at the located impact), at a few output intervals (one of them not a
/// divisor of the duration, one zero: first and last states only), a closed-loop drop and a
/// flight in shear and turbulence.
fn recorded_scenarios() -> Vec<Scenario> {
    let mut out = Vec::new();
    for (k, preset) in ["case1", "case2", "case3", "case4", "baseline"]
        .iter()
        .enumerate()
    {
        let mut s = Scenario::preset(preset).unwrap();
        s.run.duration_s = 4.0 + 0.25 * k as f64;
        s.run.output_interval_s = [0.001, 0.0037, 0.01, 0.0, 0.002][k];
        out.push(s);
    }
    for (k, frac) in [0.2, 0.5, 0.7].iter().enumerate() {
        let mut s = Scenario::preset("case2").unwrap();
        s.vehicle.moving_mass_fraction = *frac;
        s.initial.z_m = 3.0 + k as f64;
        s.run.ground_altitude_m = Some(0.0);
        s.run.duration_s = 20.0;
        s.run.output_interval_s = 0.005;
        out.push(s);
    }
    // a closed loop (realistic sensors, 50-Hz samples) dropped from 6 m in a steady wind, and
    // 4 s in shear with light turbulence
    let mut s = Scenario::preset("baseline")
        .unwrap()
        .with_overrides(&[
            "initial.z_m=6",
            "run.ground_altitude_m=0",
            "run.duration_s=30",
            "run.output_interval_s=0.01",
            &steady_wind(&[[1.0, 0.5, 0.0]]),
            "initial.moving_with_air=true",
        ])
        .unwrap();
    let mut c = samara::guidance::ControllerSpec::new(
        samara::guidance::ControllerKind::PhasePulse,
        0.4,
        -0.3,
    );
    c.known_wind_m_s = [1.0, 0.5];
    s.controller = Some(c);
    s.sensors = Some(samara::sensors::SensorsSpec {
        kind: samara::sensors::SensorKind::Realistic,
        seed: 7,
        ..Default::default()
    });
    out.push(s);
    let s = Scenario::preset("case2")
        .unwrap()
        .with_overrides(&[
            "run.duration_s=4",
            "run.output_interval_s=0.002",
            "initial.moving_with_air=true",
            &format!(
                "environment.wind=[{}, {}]",
                VARYING_WINDS[0],
                VARYING_WINDS[5].replace("moderate", "light")
            ),
        ])
        .unwrap();
    out.push(s);
    for s in &out {
        assert!(lanes::batchable(s));
    }
    out
}

/// Everything of a run output but its wall time, as bits.
fn output_bits(o: &samara::simulation::RunOutput) -> (Vec<Vec<u64>>, Vec<u64>, String, String) {
    (
        o.trajectory
            .columns
            .iter()
            .map(|c| c.iter().map(|v| v.to_bits()).collect())
            .collect(),
        o.final_row.iter().map(|v| v.to_bits()).collect(),
        format!("{:?}", o.termination),
        format!("{:?}", o.events),
    )
}

#[test]
fn a_recorded_flight_is_the_same_bits_whatever_its_lane_and_companions() {
    let all = recorded_scenarios();
    let refs: Vec<&Scenario> = all.iter().collect();
    let forward = lanes::stepper::fly_recorded(&refs);
    let reversed: Vec<&Scenario> = refs.iter().rev().copied().collect();
    let mut backward = lanes::stepper::fly_recorded(&reversed);
    backward.reverse();
    for (i, s) in all.iter().enumerate() {
        let alone = lanes::stepper::fly_recorded(&[s]);
        let a = output_bits(alone[0].as_ref().unwrap());
        assert_eq!(
            output_bits(forward[i].as_ref().unwrap()),
            a,
            "case {i} among all"
        );
        assert_eq!(
            output_bits(backward[i].as_ref().unwrap()),
            a,
            "case {i} reversed"
        );
    }
    // and through the batch entry point, in chunks on the pool
    let batch = Fleet::new().flights(&refs);
    for (i, r) in batch.iter().enumerate() {
        assert_eq!(
            output_bits(r.as_ref().unwrap()),
            output_bits(forward[i].as_ref().unwrap()),
            "case {i} in Fleet::flights"
        );
    }
}

/// The lanes take a recorded flight's samples where the scalar `simulate` takes them (both
/// through `propagate`'s sampler): the same count and the same times to the bit, over output
/// intervals that divide the flight, do not, exceed it or are off (the first and last states
/// only), in Case 2 (the mass's profile restarts the integration at its breakpoints) and in
/// drops the ground stops between two samples (the last time, the located impact, within
/// 1e-9 s).
#[test]
fn recorded_flights_take_the_samples_of_the_scalar_simulate() {
    for preset in ["case2", "baseline"] {
        for dt in [0.0, 0.05, 0.0123, 0.5, 2.5, 40.0] {
            let mut s = Scenario::preset(preset).unwrap();
            s.run.output_interval_s = dt;
            s.run.duration_s = 2.5;
            if preset == "baseline" {
                s.initial.z_m = 1.0;
                s.run.ground_altitude_m = Some(0.0);
                s.run.duration_s = 30.0;
            }
            let lane = lanes::stepper::fly_recorded(&[&s]).pop().unwrap().unwrap();
            let scalar = samara::simulation::simulate(&s).unwrap();
            let (tl, ts) = (&lane.trajectory.columns[0], &scalar.trajectory.columns[0]);
            assert_eq!(tl.len(), ts.len(), "{preset}, dt {dt}: sample count");
            let n = tl.len();
            assert!(n >= 2, "{preset}, dt {dt}");
            assert_eq!(tl[..n - 1], ts[..n - 1], "{preset}, dt {dt}: times");
            let stopped = scalar.termination.is_event("ground");
            assert_eq!(stopped, preset == "baseline", "{preset}, dt {dt}");
            if stopped {
                assert!((tl[n - 1] - ts[n - 1]).abs() < 1e-9, "{preset}, dt {dt}");
            } else {
                assert_eq!(tl[n - 1], ts[n - 1], "{preset}, dt {dt}: last time");
            }
        }
    }
}

#[test]
fn recorded_flights_agree_with_the_scalar_simulate() {
    for (i, s) in recorded_scenarios().iter().enumerate() {
        // in turbulence the scalar path moves as far against itself when the vehicle's mass
        // changes by 1e-15 relative (up to 8.6e-7 of a column's largest value, measured on
        // the turbulent flight here: lanes 9.4e-7)
        let turbulent = turbulent(s);
        let tol = if turbulent { 1e-5 } else { 1e-7 };
        let lane = lanes::stepper::fly_recorded(&[s]).pop().unwrap().unwrap();
        let scalar = samara::simulation::simulate(s).unwrap();
        let (tl, ts) = (&lane.trajectory, &scalar.trajectory);
        assert_eq!(tl.names, ts.names, "case {i}");
        assert_eq!(tl.len(), ts.len(), "case {i}: sample count");
        assert!(tl.len() >= 2, "case {i}");
        assert_eq!(
            lane.termination.kind(),
            scalar.termination.kind(),
            "case {i}"
        );
        assert_eq!(lane.events.len(), scalar.events.len(), "case {i}");
        // sample times are k dt in both (the last one, at a located event, within 1e-9 s)
        let n = tl.len();
        assert_eq!(
            tl.columns[0][..n - 1],
            ts.columns[0][..n - 1],
            "case {i}: times"
        );
        for (j, (cl, cs)) in tl.columns.iter().zip(&ts.columns).enumerate() {
            let scale = cs.iter().fold(1e-3_f64, |m, v| m.max(v.abs()));
            let worst = cl
                .iter()
                .zip(cs)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                worst <= tol * scale,
                "case {i}, column {:?}: {worst:e} of {scale:e}",
                tl.names[j]
            );
        }
        for (a, b) in lane.final_row.iter().zip(&scalar.final_row) {
            assert!(
                (a - b).abs() <= tol * b.abs().max(1.0),
                "case {i}: final row"
            );
        }
    }
}

/// A study of `n` closed-loop drops from 12 m (phase-pulse law at 50 Hz, moving-mass
/// fractions 0.3 to 0.5, targets round a 0.5-m circle): every second with realistic sensors
/// (seeded per case), every third in a steady wind of 1 m/s released drifting with the air
/// (the controller told the wind), every fourth estimating the wind in flight.
fn controlled_sweep(n: usize) -> Study {
    use samara::guidance::{ControllerKind, ControllerSpec};
    use samara::sensors::{SensorKind, SensorsSpec};
    let runs = (0..n).map(|i| {
        let frac = 0.3 + 0.1 * (i % 3) as f64;
        let mut s = Scenario::preset("baseline")
            .unwrap()
            .with_overrides(&[
                &format!("vehicle.moving_mass_fraction={frac}"),
                "integrator.rtol=1e-6",
                "integrator.atol=1e-6",
                "initial.z_m=12",
                "run.ground_altitude_m=0",
                "run.duration_s=60",
                "run.output_interval_s=0",
            ])
            .unwrap();
        let a = 0.9 * i as f64;
        let mut c = ControllerSpec::new(ControllerKind::PhasePulse, 0.5 * a.cos(), 0.5 * a.sin());
        if i % 3 == 1 {
            let w = [1.0 * (0.3 * i as f64).cos(), 1.0 * (0.3 * i as f64).sin()];
            s = s
                .with_overrides(&[
                    &steady_wind(&[[w[0], w[1], 0.0]]),
                    "initial.moving_with_air=true",
                ])
                .unwrap();
            c.known_wind_m_s = w;
        }
        if i % 4 == 2 {
            c.wind_estimate_tau_s = Some(5.0);
        }
        s.controller = Some(c);
        if i % 2 == 1 {
            s.sensors = Some(SensorsSpec {
                kind: SensorKind::Realistic,
                seed: i as u64,
                ..SensorsSpec::default()
            });
        }
        (format!("c{i}"), s)
    });
    Study::of_scenarios("controlled", runs)
}

/// Closed-loop flights (a controller reading its sensors at 50 Hz) fly in lanes, and their rows
/// are the same bits whatever the lane, companions, threads and shard.
#[test]
fn a_controlled_case_row_is_the_same_bits_whatever_its_lane_batch_threads_and_shard() {
    let study = controlled_sweep(13);
    for i in 0..study.len() {
        assert!(lanes::batchable(
            study.spec(i).unwrap().scenario.as_ref().unwrap()
        ));
    }
    rows_do_not_depend_on_placement(&study);
}

/// Landing points of closed-loop 30-m drops (the guidance section's drop,
/// `guidance::drop_30m`), lanes against the scalar `summarize`: still air and steady wind,
/// perfect and realistic sensors, the wind known or estimated in flight. Measured: within
/// the tolerance asserted here (docs/lanes.md).
#[test]
fn closed_loop_landings_agree_with_the_scalar_path() {
    use samara::guidance::{drop_30m, ControllerKind, ControllerSpec};
    use samara::sensors::{SensorKind, SensorsSpec};
    let mut all = Vec::new();
    for i in 0..8 {
        let mut s = drop_30m(0.4).unwrap();
        let a = 0.8 * i as f64 + 0.37;
        let r = if i % 2 == 0 { 0.5 } else { 1.0 };
        let mut c = ControllerSpec::new(ControllerKind::PhasePulse, r * a.cos(), r * a.sin());
        if i >= 4 {
            let w = [3.0, 0.4 * (i as f64 - 5.5)];
            s = s
                .with_overrides(&[
                    &steady_wind(&[[3.0, 0.0, 0.0]]),
                    "initial.moving_with_air=true",
                ])
                .unwrap();
            c.known_wind_m_s = w;
            if i >= 6 {
                c.wind_estimate_tau_s = Some(5.0);
            }
        }
        s.controller = Some(c);
        if i % 4 >= 2 {
            s.sensors = Some(SensorsSpec {
                kind: SensorKind::Realistic,
                seed: i as u64,
                ..SensorsSpec::default()
            });
        }
        assert!(lanes::batchable(&s));
        all.push(s);
    }
    let refs: Vec<&Scenario> = all.iter().collect();
    let batched = Fleet::new().summaries(&refs);
    let mut worst = 0.0f64;
    let mut worst_t = 0.0f64;
    for (i, (s, lane)) in all.iter().zip(&batched).enumerate() {
        let lane = lane.as_ref().unwrap();
        let scalar = samara::simulation::summarize(s).unwrap();
        assert_eq!(lane.termination, scalar.termination, "case {i}");
        assert_eq!(lane.event, scalar.event, "case {i}");
        let d = (lane.impact_x_m.unwrap() - scalar.impact_x_m.unwrap())
            .hypot(lane.impact_y_m.unwrap() - scalar.impact_y_m.unwrap());
        let dt = (lane.impact_t_s.unwrap() - scalar.impact_t_s.unwrap()).abs();
        println!("case {i}: landing {d:.3e} m apart, impact time {dt:.3e} s");
        worst = worst.max(d);
        worst_t = worst_t.max(dt);
    }
    println!("worst: {worst:.3e} m, {worst_t:.3e} s");
    // the controller acted in the lanes: the still-air closed loops land away from the
    // passive drop
    let passive = samara::simulation::summarize(&drop_30m(0.4).unwrap()).unwrap();
    for lane in &batched[..4] {
        let lane = lane.as_ref().unwrap();
        let d = (lane.impact_x_m.unwrap() - passive.impact_x_m.unwrap())
            .hypot(lane.impact_y_m.unwrap() - passive.impact_y_m.unwrap());
        assert!(d > 0.05, "{d} m from the passive landing");
    }
    assert!(worst < 1e-6, "{worst:e} m");
    assert!(worst_t < 1e-6, "{worst_t:e} s");
}

/// The optimiser's batched evaluation (a particle swarm's generation in lanes) agrees with
/// evaluating one vector at a time through the scalar `simulate` (cost and landing point to
/// 1e-7), inside and outside the bounds, and each evaluation is the same bits whatever the
/// rest of its batch.
#[test]
fn batched_optimiser_evaluations_agree_with_one_at_a_time() {
    use samara::optimise::{Objective, Obstacle, Problem, Variable};
    let base = Scenario::preset("case2")
        .unwrap()
        .with_overrides(&[
            "run.duration_s=9",
            "run.output_interval_s=0.05",
            "integrator.rtol=1e-6",
            "integrator.atol=1e-6",
        ])
        .unwrap();
    let p = Problem {
        base,
        variables: vec![Variable {
            key: "actuator.t1_s".into(),
            low: 2.0,
            high: 5.0,
            initial: None,
        }],
        objective: Objective::Miss {
            target_x_m: 0.3,
            target_y_m: -0.2,
        },
        obstacles: vec![Obstacle {
            x_m: 0.1,
            y_m: 0.1,
            radius_m: 0.05,
        }],
        clearance_m: 0.02,
        penalty: 10.0,
    };
    let xs: Vec<Vec<f64>> = [2.0, 2.7, 3.4263, 4.1, 5.0, 6.5, 1.0]
        .iter()
        .map(|&t| vec![t])
        .collect();
    let batch = p.evaluate_batch(&xs);
    for (x, b) in xs.iter().zip(&batch) {
        let one = p.evaluate(x);
        assert!(
            (b.cost - one.cost).abs() <= 1e-7 * one.cost.abs().max(1.0),
            "{x:?}"
        );
        assert!((b.objective_m - one.objective_m).abs() <= 1e-7, "{x:?}");
        for k in 0..2 {
            assert!((b.landing_m[k] - one.landing_m[k]).abs() <= 1e-7, "{x:?}");
        }
        assert!((b.violation - one.violation).abs() <= 1e-7, "{x:?}");
    }
    let rev: Vec<Vec<f64>> = xs.iter().rev().cloned().collect();
    let mut back = p.evaluate_batch(&rev);
    back.reverse();
    for (a, b) in batch.iter().zip(&back) {
        assert_eq!(a.cost.to_bits(), b.cost.to_bits());
        assert_eq!(a.landing_m.map(f64::to_bits), b.landing_m.map(f64::to_bits));
    }
}

/// Whether `s` flies in turbulence (a flight whose step sequence round-off changes).
fn turbulent(s: &Scenario) -> bool {
    s.environment
        .wind
        .iter()
        .any(|w| matches!(w, WindSpec::Turbulence { .. }))
}
