//! Beyond the thesis: where a batch of vehicles lands. The uncontrolled baseline and the
//! steered Case 2 are dropped from 30 m, each case with a dispersed release attitude and spin,
//! a mass tolerance and a dispersed light breeze (the same draws for both vehicles: common
//! random numbers), and their landing footprints are compared.

use crate::dispersion::{DisperseSpec, Dispersion, KeySpec, ParamValue, Sampling};
use crate::footprint::{bootstrap, footprint, Footprint, FootprintIntervals};
use crate::scenario::Scenario;
use crate::study::{Study, StudyDefinition};
use crate::summary::FlightSummary;
use crate::termination::TerminationKind;

/// The vehicles compared.
pub const VEHICLES: [&str; 2] = ["baseline", "case2"];

/// Release height (m).
pub const RELEASE_HEIGHT_M: f64 = 30.0;

/// Cases per vehicle in the report.
pub const SAMPLES: usize = 300;

/// Relative and absolute integrator tolerance of the drops.
pub const FOOTPRINT_TOLERANCE: f64 = 1e-6;

/// The dispersions of the drop.
pub fn dispersions() -> Vec<DisperseSpec> {
    let scalar = |key: &str, dist: &str| DisperseSpec {
        key: KeySpec::One(key.into()),
        dist: dist.into(),
        ..DisperseSpec::default()
    };
    vec![
        DisperseSpec {
            mean: Some(ParamValue::Scalar(0.0)),
            sd: Some(ParamValue::Scalar(5.0)),
            ..scalar("initial.theta_deg", "normal")
        },
        DisperseSpec {
            mean: Some(ParamValue::Scalar(0.0)),
            sd: Some(ParamValue::Scalar(5.0)),
            ..scalar("initial.psi_deg", "normal")
        },
        DisperseSpec {
            low: Some(ParamValue::Scalar(0.0)),
            high: Some(ParamValue::Scalar(2.0)),
            ..scalar("initial.phi_dot_rev_s", "uniform")
        },
        DisperseSpec {
            mean: Some(ParamValue::Scalar(0.00013)),
            sd: Some(ParamValue::Scalar(0.00013 * 0.02)),
            low: Some(ParamValue::Scalar(0.00013 * 0.94)),
            high: Some(ParamValue::Scalar(0.00013 * 1.06)),
            ..scalar("vehicle.mass_kg", "truncated_normal")
        },
        DisperseSpec {
            mean: Some(ParamValue::Vector(vec![0.3, 0.0, 0.0])),
            sd: Some(ParamValue::Vector(vec![0.05, 0.05, 0.0])),
            ..scalar("environment.wind[0].velocity_m_s", "normal")
        },
    ]
}

/// The base scenario of `vehicle`: released at 30 m into a light breeze along +x, drifting with
/// it, landing on the ground at z = 0; tolerances 1e-6 (as the guidance drops) and no
/// samples (summaries only). 1e-6 is converged for the footprint: over the report's 300 cases
/// per vehicle the landing points move by at most 7.0e-5 m against tolerances of 1e-8
/// (5.8e-6 m for the baseline), while the table prints millimetres
/// (`tests/footprint_study.rs` checks a subset).
pub fn base(vehicle: &str) -> Scenario {
    let mut s = Scenario::preset(vehicle).expect("built-in preset");
    s.initial.z_m = RELEASE_HEIGHT_M;
    s.initial.moving_with_air = true;
    s.run.ground_altitude_m = Some(0.0);
    s.run.duration_s = 120.0;
    s.run.output_interval_s = 0.0;
    s.integrator.rtol = FOOTPRINT_TOLERANCE;
    s.integrator.atol = FOOTPRINT_TOLERANCE;
    s.environment.wind = vec![crate::wind::WindSpec::Steady {
        velocity_m_s: [0.3, 0.0, 0.0],
    }];
    s
}

/// The Monte Carlo study of `vehicle` with `samples` cases (Latin hypercube, seed 2026).
pub fn study(vehicle: &str, samples: usize) -> Study {
    let dispersion = Dispersion::new(&dispersions(), Sampling::Lhs, samples, 2026)
        .expect("the built-in dispersions are valid");
    Study::new(&StudyDefinition {
        name: format!("footprint-{vehicle}"),
        base: base(vehicle),
        overrides: vec![],
        mode: Default::default(),
        sweep: vec![],
        dispersion: Some(dispersion),
    })
    .expect("the built-in study is valid")
}

/// One vehicle's footprint.
#[derive(Debug, Clone)]
pub struct VehicleFootprint {
    /// Vehicle.
    pub vehicle: String,
    /// Where the undispersed vehicle lands (the target).
    pub nominal: [f64; 2],
    /// Impact points of the cases that landed.
    pub impacts: Vec<[f64; 2]>,
    /// The statistics (None with fewer than two landings).
    pub footprint: Option<Footprint>,
    /// Bootstrap 95 % intervals (1000 resamples).
    pub intervals: Option<FootprintIntervals>,
    /// Every case's summary.
    pub cases: Vec<FlightSummary>,
}

/// Flies every case of both vehicles and computes their footprints (`done(n)` as `n` more are done:
/// the cases, a refused one included, and each vehicle's undispersed drop,
/// `VEHICLES.len() * (samples + 1)` in all). The cases and the undispersed drop fly in SIMD
/// lanes ([`crate::fleet::Fleet::summaries`], chunks of [`crate::fleet::CHUNK`] in
/// parallel): each summary is a pure function of its scenario, and agrees with the scalar
/// `summarize` to the lanes' round-off (impact points within about 2e-7 m, docs/lanes.md).
pub fn footprints(samples: usize, done: &(dyn Fn(usize) + Sync)) -> Vec<VehicleFootprint> {
    let studies: Vec<(Study, Scenario)> = VEHICLES
        .iter()
        .map(|v| (study(v, samples), base(v)))
        .collect();
    VEHICLES
        .iter()
        .zip(fly(&studies, done))
        .map(|(v, mut mine)| {
            let nominal = mine
                .pop()
                .flatten()
                .and_then(|f| Some([f.impact_x_m?, f.impact_y_m?]))
                .unwrap_or([f64::NAN; 2]);
            let cases: Vec<FlightSummary> = mine.into_iter().flatten().collect();
            let impacts: Vec<[f64; 2]> = cases
                .iter()
                .filter(|c| c.termination == TerminationKind::Event)
                .filter_map(|c| Some([c.impact_x_m?, c.impact_y_m?]))
                .collect();
            let abnormal = samples - impacts.len();
            VehicleFootprint {
                vehicle: v.to_string(),
                nominal,
                footprint: footprint(&impacts, nominal, abnormal),
                intervals: bootstrap(&impacts, nominal, 1000, 0.95, 7),
                impacts,
                cases,
            }
        })
        .collect()
}

/// Per (study, base): the summaries of the study's cases (None for a case whose spec fails or
/// whose flight is refused), then the base's, every flight of every study in one batch
/// ([`crate::fleet::Fleet::summaries`]); `done(n)` as `n` more cases and bases are done, for
/// a case whose spec fails at once.
fn fly(
    studies: &[(Study, Scenario)],
    done: &(dyn Fn(usize) + Sync),
) -> Vec<Vec<Option<FlightSummary>>> {
    let per_study: Vec<Vec<Option<Scenario>>> = studies
        .iter()
        .map(|(st, base)| {
            (0..st.len())
                .map(|i| st.spec(i).and_then(|s| s.scenario.ok()))
                .chain(std::iter::once(Some(base.clone())))
                .collect()
        })
        .collect();
    per_study
        .iter()
        .flatten()
        .filter(|s| s.is_none())
        .for_each(|_| done(1));
    let all: Vec<&Scenario> = per_study.iter().flatten().flatten().collect();
    let mut flown = crate::fleet::Fleet::new()
        .progress(done)
        .summaries(&all)
        .into_iter();
    per_study
        .iter()
        .map(|scenarios| {
            scenarios
                .iter()
                .map(|s| {
                    s.as_ref()
                        .and_then(|_| flown.next().expect("one summary per scenario").ok())
                })
                .collect()
        })
        .collect()
}

/// The report's table: per vehicle, landings, mean point of impact, CEP50 and R95 about the
/// mean and about the nominal landing point with 95 % bootstrap intervals, and the 95 %
/// ellipse.
pub fn table(v: &[VehicleFootprint]) -> (Vec<String>, Vec<Vec<String>>) {
    let head = [
        "vehicle",
        "landed / abnormal",
        "nominal landing (m)",
        "mean impact (m)",
        "CEP50 about mean (m)",
        "R95 about mean (m)",
        "CEP50 about nominal (m)",
        "95 % ellipse semi-axes (m), angle (deg)",
    ]
    .map(String::from)
    .to_vec();
    let ci =
        |i: &crate::footprint::Interval| format!("{:.3} [{:.3}, {:.3}]", i.estimate, i.low, i.high);
    let rows = v
        .iter()
        .map(|f| match (&f.footprint, &f.intervals) {
            (Some(fp), Some(iv)) => vec![
                f.vehicle.clone(),
                format!("{} / {}", fp.n, fp.abnormal),
                format!("({:.2}, {:.2})", f.nominal[0], f.nominal[1]),
                format!("({:.2}, {:.2})", fp.mean[0], fp.mean[1]),
                ci(&iv.cep50_about_mean),
                ci(&iv.r95_about_mean),
                ci(&iv.cep50_about_target),
                format!(
                    "{:.3} x {:.3}, {:.0}",
                    fp.ellipse95.semi_axes[0],
                    fp.ellipse95.semi_axes[1],
                    fp.ellipse95.angle_rad.to_degrees()
                ),
            ],
            _ => vec![f.vehicle.clone(), format!("{} landed", f.impacts.len())],
        })
        .collect();
    (head, rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::Sweep;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// `done` ticks once per flight: per vehicle its cases and its undispersed drop, and a
    /// case whose spec fails (a mass that is not a number) as well, which flies not but
    /// leaves its place empty.
    #[test]
    fn every_flight_and_every_refused_case_ticks_once() {
        let ticks = AtomicUsize::new(0);
        let tick = |n: usize| {
            ticks.fetch_add(n, Ordering::Relaxed);
        };
        let v = footprints(2, &tick);
        assert_eq!(ticks.load(Ordering::Relaxed), VEHICLES.len() * (2 + 1));
        assert!(v.iter().all(|f| f.cases.len() == 2));

        let masses = [serde_json::json!("heavy"), serde_json::json!(1.3e-4)];
        let refusing = Study::new(&StudyDefinition {
            name: "refusing".into(),
            base: base("baseline"),
            overrides: vec![],
            mode: Default::default(),
            sweep: vec![Sweep::new("vehicle.mass_kg", masses)],
            dispersion: None,
        })
        .unwrap();
        assert!(refusing.spec(0).unwrap().scenario.is_err());
        ticks.store(0, Ordering::Relaxed);
        let flown = fly(&[(refusing, base("baseline"))], &tick);
        assert_eq!(ticks.load(Ordering::Relaxed), 3);
        assert!(flown[0][0].is_none());
        assert!(flown[0][1..].iter().all(|f| f
            .as_ref()
            .is_some_and(|f| f.termination == TerminationKind::Event)));
    }
}
