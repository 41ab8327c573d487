//! The guidance study (`samara::thesis::guidance_study`) and the reachable set of `mpc`
//! (`samara::thesis::mpc_reach`): the miss statistics and their bootstrap intervals, the
//! conditions and their named-key errors, the comparison with the passive drop, and a few
//! real flights (the `mpc` row beats passive in still air; the reach search lands on what it
//! says it reaches).

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use samara::fleet::Fleet;
use samara::footprint::{footprint, Interval};
use samara::guidance::{drop_30m, ControllerKind};
use samara::scenario::FormulationKind;
use samara::sensors::SensorKind;
use samara::thesis::guidance_study::{
    self as study, Air, Condition, ConditionResult, Counts, LawResult, MissStats, Targets,
};
use samara::thesis::mpc_reach::{mpc_reach, MpcReach, Ray, ReachSearch};

/// `n` misses from a fixed skewed distribution (|normal|-like, from ChaCha8 seed 5).
fn misses(n: usize) -> Vec<Option<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    (0..n)
        .map(|_| {
            let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            Some(-0.3 * (1.0 - u).ln())
        })
        .collect()
}

/// The intervals hold their estimates, narrow as the sample grows (about 1/sqrt(n): 40 against
/// 640 misses), and are the same bits for the same seed and different for another.
#[test]
fn bootstrap_intervals_hold_the_estimate_and_narrow_with_more_flights() {
    let small = study::miss_stats(&misses(40), 2000, 0.95, 1).unwrap();
    let large = study::miss_stats(&misses(640), 2000, 0.95, 1).unwrap();
    for s in [&small, &large] {
        assert!(s.cep50.contains(s.cep50.estimate), "{s:?}");
        assert!(s.r95.contains(s.r95.estimate), "{s:?}");
        assert!(s.cep50.width() > 0.0 && s.r95.width() > 0.0);
    }
    // 16 times the flights: about a quarter of the width (allow a factor 2 either way)
    for (a, b) in [(small.cep50, large.cep50), (small.r95, large.r95)] {
        let ratio = b.width() / a.width();
        assert!(ratio > 0.125 && ratio < 0.5, "{a:?} -> {b:?}: {ratio}");
    }
    // the median of an exponential of mean 0.3 is 0.3 ln 2 = 0.208, its 95th percentile 0.899
    assert!(large.cep50.contains(0.3 * 2f64.ln()), "{:?}", large.cep50);
    assert!(large.r95.contains(0.3 * 20f64.ln()), "{:?}", large.r95);
    assert_eq!(study::miss_stats(&misses(40), 2000, 0.95, 1), Some(small));
    assert_ne!(study::miss_stats(&misses(40), 2000, 0.95, 2), Some(small));
}

/// For one target the estimates are the footprint's radii about it, to the bit; flights that
/// did not land are counted and left out; bad input gives None.
#[test]
fn miss_statistics_agree_with_the_footprint_and_refuse_bad_input() {
    let target = [2.0, -1.0];
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let points: Vec<[f64; 2]> = (0..57)
        .map(|_| [2.0 + u() - 0.5, -1.0 + 2.0 * u() - 1.0])
        .collect();
    let mut m: Vec<Option<f64>> = points
        .iter()
        .map(|p| Some((p[0] - target[0]).hypot(p[1] - target[1])))
        .collect();
    m.push(None);
    let s = study::miss_stats(&m, 100, 0.9, 3).unwrap();
    let f = footprint(&points, target, 1).unwrap();
    assert_eq!(s.cep50.estimate, f.cep50_about_target);
    assert_eq!(s.r95.estimate, f.r95_about_target);
    assert_eq!((s.landed, s.not_landed), (57, 1));
    assert_eq!(s.cep50.level, 0.9);
    assert!(study::miss_stats(&[Some(1.0), None], 100, 0.95, 0).is_none());
    assert!(study::miss_stats(&m, 1, 0.95, 0).is_none());
    assert!(study::miss_stats(&m, 100, 1.0, 0).is_none());
    assert!(study::miss_stats(&[Some(1.0), Some(f64::NAN)], 100, 0.95, 0).is_none());
}

/// Bad counts and search settings are refused naming the field.
#[test]
fn bad_counts_are_refused_by_name() {
    let bad = |c: Counts, key: &str| {
        let e = study::conditions(&c).unwrap_err();
        assert_eq!(e.key, key, "{e}");
    };
    bad(
        Counts {
            seeds: 1,
            ..Counts::reproduce()
        },
        "counts.seeds",
    );
    bad(
        Counts {
            directions: 0,
            ..Counts::reproduce()
        },
        "counts.directions",
    );
    bad(
        Counts {
            radii_m: vec![1.0, -2.0],
            ..Counts::reproduce()
        },
        "counts.radii_m[1]",
    );
    bad(
        Counts {
            mismatch_radii_m: vec![f64::NAN],
            ..Counts::reproduce()
        },
        "counts.mismatch_radii_m[0]",
    );
    let e = study::fly(&Fleet::new(), &[], 1).unwrap_err();
    assert!(e.to_string().contains("counts.resamples"), "{e}");
    let s = drop_30m(0.4).unwrap();
    for (search, key) in [
        (
            ReachSearch {
                directions: 2,
                ..ReachSearch::reproduce()
            },
            "search.directions",
        ),
        (
            ReachSearch {
                probes: 0,
                ..ReachSearch::reproduce()
            },
            "search.probes",
        ),
        (
            ReachSearch {
                tolerance_m: 0.0,
                ..ReachSearch::reproduce()
            },
            "search.tolerance_m",
        ),
    ] {
        let e = mpc_reach(&Fleet::new(), &s, [0.0; 2], &search).unwrap_err();
        assert_eq!(e.key, key);
    }
}

/// The conditions are those the study promises: rings of perfect sensing up to the largest
/// radius, realistic sensors, the wind believed to +-0.2 and +-0.5 m/s, light turbulence, and
/// the rigid-body plant; every seeded one flies `seeds` runs.
#[test]
fn the_conditions_cover_the_study() {
    let c = Counts::full();
    let all = study::conditions(&c).unwrap();
    let rings = all
        .iter()
        .filter(|x| matches!(x.targets, Targets::Ring { .. }) && !x.mismatched())
        .count();
    assert_eq!(rings, c.radii_m.len());
    let has = |f: &dyn Fn(&Condition) -> bool| all.iter().any(f);
    assert!(has(&|x| x.air == Air::Still
        && x.sensors == SensorKind::Realistic
        && !x.mismatched()));
    for e in [0.2, 0.5] {
        assert!(has(&|x| x.air
            == Air::Wind {
                belief_error_m_s: e
            }
            && x.sensors == SensorKind::Realistic));
    }
    assert!(has(&|x| matches!(x.air, Air::Turbulent { .. })));
    assert!(has(
        &|x| x.plant == FormulationKind::RigidBody && x.sensors == SensorKind::Realistic
    ));
    for x in all.iter().filter(|x| x.targets == Targets::Fixed) {
        assert_eq!(x.runs, c.seeds, "{}", x.label);
    }
}

fn stats(cep: f64, r95: f64) -> Option<MissStats> {
    let i = |e: f64| Interval {
        estimate: e,
        low: 0.9 * e,
        high: 1.1 * e,
        level: 0.95,
    };
    Some(MissStats {
        landed: 10,
        not_landed: 0,
        cep50: i(cep),
        r95: i(r95),
    })
}

/// A law whose CEP50 or R95 exceeds the passive one is said to be worse, "clearly" when its
/// interval lies wholly above the passive value, and the table marks the same cells.
#[test]
fn the_report_says_where_a_law_is_worse_than_passive() {
    let law = |kind, s| LawResult {
        law: kind,
        stats: s,
        farther_than_passive: 3,
        landings: vec![Some([0.0; 2]); 10],
    };
    let r = ConditionResult {
        condition: study::conditions(&Counts::reproduce()).unwrap()[0].clone(),
        targets: vec![[1.0, 0.0]; 10],
        passive_landings: vec![Some([0.0; 2]); 10],
        passive: stats(1.0, 2.0),
        laws: vec![
            law(ControllerKind::PhasePulse, stats(0.5, 2.1)), // R95 a little worse
            law(ControllerKind::Predictive, stats(5.0, 6.0)), // clearly worse
            law(ControllerKind::Mpc, stats(0.1, 0.2)),        // better
        ],
    };
    let w: Vec<_> = r
        .laws
        .iter()
        .map(|l| l.worse_than(&r.passive).unwrap())
        .collect();
    assert!(!w[0].cep50 && w[0].r95 && !w[0].clearly);
    assert!(w[1].cep50 && w[1].r95 && w[1].clearly);
    assert!(!w[2].any());
    let said = study::worse_than_passive(std::slice::from_ref(&r));
    assert_eq!(said.len(), 2, "{said:?}");
    assert!(said[0].starts_with("phase-pulse is worse than passive in R95"));
    assert!(said[1].starts_with("clearly: predictive is worse than passive in CEP50 and R95"));
    let row = &study::table_rows(std::slice::from_ref(&r))[0];
    assert_eq!(row.len(), study::table_header().len());
    assert!(row[3].ends_with("; worse than passive"));
    assert!(row[4].ends_with("clearly worse than passive"));
    assert!(!row[5].contains("worse"));
    assert!(row[5].starts_with("0.10 [0.09, 0.11] / 0.20 [0.18, 0.22]; 3/10"));
}

/// Flown: on a ring of three targets 3 m from the passive landing (still air, perfect
/// sensing) `mpc` lands within 0.10 m of each, the passive drop misses by 3 m, and the row
/// says mpc is no worse than passive (measured: millimetres).
#[test]
fn the_studys_mpc_row_beats_passive_in_still_air() {
    let c = Condition {
        label: "ring".into(),
        plant: FormulationKind::Thesis,
        air: Air::Still,
        sensors: SensorKind::Perfect,
        targets: Targets::Ring { radius_m: 3.0 },
        runs: 3,
    };
    let r = &study::fly(&Fleet::new(), &[c], 200).unwrap()[0];
    let passive = r.passive.unwrap();
    assert!((passive.cep50.estimate - 3.0).abs() < 1e-9);
    let mpc = r
        .laws
        .iter()
        .find(|l| l.law == ControllerKind::Mpc)
        .unwrap();
    let s = mpc.stats.unwrap();
    assert!(s.r95.estimate <= 0.10, "{s:?}");
    assert_eq!(mpc.farther_than_passive, 0);
    assert!(!mpc.worse_than(&r.passive).unwrap().any());
    for (t, l) in r.targets.iter().zip(&mpc.landings) {
        let l = l.unwrap();
        assert!((l[0] - t[0]).hypot(l[1] - t[1]) <= 0.10);
    }
}

/// The reachable set's geometry: a boundary interpolated between rays, what lies inside.
#[test]
fn the_reachable_set_contains_what_lies_inside_its_boundary() {
    let ray = |k: usize, d: f64| Ray {
        angle_rad: std::f64::consts::FRAC_PI_2 * k as f64,
        far_m: d,
        reached_m: d,
        missed_m: None,
        probes: vec![],
    };
    let set = MpcReach {
        passive_m: [1.0, 1.0],
        rays: vec![ray(0, 4.0), ray(1, 2.0), ray(2, 4.0), ray(3, 2.0)],
        tolerance_m: 0.1,
    };
    // on the side from (4, 0) to (0, 2) about the passive landing: x / 4 + y / 2 = 1
    let diagonal = 4.0 / 3.0 * std::f64::consts::SQRT_2;
    assert!((set.radius_at(std::f64::consts::FRAC_PI_4) - diagonal).abs() < 1e-12);
    assert!((set.radius_at(-std::f64::consts::FRAC_PI_4) - diagonal).abs() < 1e-12);
    assert!((set.radius_at(0.0) - 4.0).abs() < 1e-12);
    assert!(set.contains([4.9, 1.0]) && !set.contains([5.1, 1.0]));
    assert!(set.contains([1.0, 2.9]) && !set.contains([1.0, 3.1]));
    // either side of the side's midpoint (2, 1) from the passive landing
    assert!(set.contains([2.95, 1.95]) && !set.contains([3.05, 2.05]));
    let b = set.boundary();
    assert_eq!(b.len(), 5);
    assert_eq!(b[0], b[4]);
    assert!((b[1][1] - 3.0).abs() < 1e-12);
}

/// Flown: three rays, one probe each: the search says how far the law gets, and the target it
/// says is reached is landed within the tolerance, several metres out (measured 13-18 m).
#[test]
fn the_reach_search_lands_on_what_it_reaches() {
    let s = drop_30m(0.4).unwrap();
    let passive = Fleet::new().summaries(&[&s])[0].clone().unwrap();
    let p0 = [passive.impact_x_m.unwrap(), passive.impact_y_m.unwrap()];
    let search = ReachSearch {
        directions: 3,
        probes: 1,
        rounds: 1,
        tolerance_m: 0.10,
    };
    let set = mpc_reach(&Fleet::new(), &s, p0, &search).unwrap();
    assert_eq!(set.flights(), 6);
    for r in &set.rays {
        assert!(r.far_m > 8.0, "{r:?}");
        assert_eq!(r.probes.len(), 1);
        let (d, miss) = r.probes[0];
        assert!((d - 0.85 * r.far_m).abs() < 1e-9);
        if miss <= 0.10 {
            assert_eq!(r.reached_m, d);
            assert_eq!(r.missed_m, None);
        } else {
            assert_eq!(r.reached_m, 0.0);
            assert_eq!(r.missed_m, Some(d));
        }
    }
    // at least two of the three rays reach 85 % of how far the law gets
    assert!(
        set.rays.iter().filter(|r| r.reached_m > 0.0).count() >= 2,
        "{set:?}"
    );
}
