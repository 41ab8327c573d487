//! The batched right-hand side against the scalar `Thesis::derivative`, and a lane's
//! independence from its neighbours, in still air, steady and varying winds.

use proptest::prelude::*;
use samara::actuator::MassLaw;
use samara::formulation::thesis::Thesis;
use samara::formulation::{Dynamics, Formulation};
use samara::lanes::{self, LaneModel, LaneState, LANES};
use samara::scenario::Scenario;

use crate::scenarios::{steady_wind, VARYING_WINDS};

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
