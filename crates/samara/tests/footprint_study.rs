//! The footprint study of the report (`samara::thesis::footprint`) and Monte Carlo case
//! determinism: a case is the same alone, in a shard or on many threads.

use samara::fleet::Fleet;
use samara::study::{summarize, Shard};
use samara::thesis::footprint::{footprints, study};

#[test]
fn regress_both_vehicles_land_in_tight_footprints_about_their_nominal_points() {
    let f = footprints(200, &|_| {});
    assert_eq!(f.len(), 2);
    for v in &f {
        let fp = v.footprint.as_ref().expect("landings");
        eprintln!(
            "{}: n {} abnormal {} mean {:?} nominal {:?} cep50 {:.3} r95 {:.3} cep50@nominal {:.3}",
            v.vehicle,
            fp.n,
            fp.abnormal,
            fp.mean,
            v.nominal,
            fp.cep50_about_mean,
            fp.r95_about_mean,
            fp.cep50_about_target
        );
        assert_eq!(fp.n + fp.abnormal, 200);
        assert!(
            fp.abnormal_fraction < 0.05,
            "{}: {} abnormal",
            v.vehicle,
            fp.abnormal
        );
        // 30 m at about 0.8 m/s in a 0.3 +- 0.05 m/s breeze: about 11 m downwind
        assert!(fp.mean[0] > 5.0 && fp.mean[0] < 20.0, "{:?}", fp.mean);
        assert!(fp.cep50_about_mean > 0.05 && fp.cep50_about_mean < fp.r95_about_mean);
        let iv = v.intervals.as_ref().unwrap();
        assert!(
            iv.cep50_about_mean.low <= fp.cep50_about_mean
                && fp.cep50_about_mean <= iv.cep50_about_mean.high
        );
    }
}

#[test]
fn a_dispersed_case_is_bit_identical_alone_sharded_and_on_many_threads() {
    let st = study("case2", 64);
    let alone: Vec<_> = [5usize, 17, 61]
        .iter()
        .map(|&i| summarize(&st.spec(i).unwrap()).unwrap())
        .collect();
    // the same cases inside a shard, run in parallel with all the others
    let shard: Vec<usize> = st.shard(Shard { index: 1, count: 4 }).collect();
    assert!(shard.contains(&5) && shard.contains(&17) && shard.contains(&61));
    let all: Vec<_> = Fleet::new()
        .each(&shard, |&i| (i, summarize(&st.spec(i).unwrap()).unwrap()))
        .into_iter()
        .map(Result::unwrap)
        .collect();
    for (k, &i) in [5usize, 17, 61].iter().enumerate() {
        let (_, s) = all.iter().find(|(j, _)| *j == i).unwrap();
        let strip = |mut f: samara::summary::FlightSummary| {
            f.wall_time_s = 0.0;
            f
        };
        assert_eq!(strip(s.clone()), strip(alone[k].clone()), "case {i}");
        // and a study built again draws the same case
        assert_eq!(
            study("case2", 64).spec(i).unwrap().point,
            st.spec(i).unwrap().point
        );
    }
}

/// The footprint's tolerance is converged for what the report prints (millimetres): the first
/// cases of both vehicles land within 1e-4 m of where tolerances 100 times tighter put them
/// (7.0e-5 m at most over all 300 cases of Case 2; 6.8e-4 m over these at 1e-5, which this
/// would catch).
#[test]
fn regress_the_footprint_tolerance_moves_no_landing_by_a_tenth_of_a_millimetre() {
    use samara::thesis::footprint::FOOTPRINT_TOLERANCE;
    for v in ["baseline", "case2"] {
        let st = study(v, 300);
        let at: Vec<samara::scenario::Scenario> = (0..24)
            .map(|i| st.spec(i).unwrap().scenario.unwrap())
            .collect();
        assert!(at.iter().all(|s| s.integrator.rtol == FOOTPRINT_TOLERANCE));
        let tight: Vec<samara::scenario::Scenario> = at
            .iter()
            .map(|s| {
                let mut s = s.clone();
                s.integrator.rtol = FOOTPRINT_TOLERANCE / 100.0;
                s.integrator.atol = FOOTPRINT_TOLERANCE / 100.0;
                s
            })
            .collect();
        let fly = |ss: &[samara::scenario::Scenario]| {
            let refs: Vec<&samara::scenario::Scenario> = ss.iter().collect();
            Fleet::new().summaries(&refs)
        };
        let (a, b) = (fly(&at), fly(&tight));
        let worst = a
            .iter()
            .zip(&b)
            .map(|(a, b)| {
                let (a, b) = (a.as_ref().unwrap(), b.as_ref().unwrap());
                let dx = a.impact_x_m.unwrap() - b.impact_x_m.unwrap();
                let dy = a.impact_y_m.unwrap() - b.impact_y_m.unwrap();
                dx.hypot(dy)
            })
            .fold(0.0, f64::max);
        eprintln!("{v}: largest landing shift {worst:e} m");
        assert!(worst < 1e-4, "{v}: {worst:e} m");
    }
}
