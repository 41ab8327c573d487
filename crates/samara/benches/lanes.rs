//! Criterion benchmarks of vehicles in SIMD lanes, each scalar/lanes pair in one group so
//! they run back to back: one right-hand side per vehicle (scalar `Thesis::derivative` against
//! `LaneModel::derivative` over four vehicles), and a 200-flight mass-fraction sweep at rtol
//! 1e-6 with the summary metrics on one thread (scalar `summarize` against `lanes::stepper::fly`).
//! Throughput is per vehicle (RHS) and per flight (sweep).
//!
//! `cargo bench -p samara --bench lanes`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use samara::formulation::thesis::Thesis;
use samara::formulation::{Dynamics, Formulation};
use samara::lanes::{LaneModel, LaneState, LANES};
use samara::scenario::Scenario;
use std::hint::black_box;

fn rhs(c: &mut Criterion) {
    let s = Scenario::preset("case2").unwrap();
    let model = Thesis::build(&s).unwrap();
    // the mid-flight state of benches/rhs.rs, with the mass moving (Case 2 ramp)
    let law = s.actuator.law_on(4.0, 5.0, 0.0);
    let y = [
        0.3, -0.2, -3.0, 0.2, -0.1, -0.85, 0.25, 260.0, 0.02, 0.4, 75.0, -0.3,
    ];
    let mut g = c.benchmark_group("lanes_rhs");
    g.throughput(Throughput::Elements(1));
    let mut dy = [0.0; 12];
    g.bench_function("scalar", |b| {
        b.iter(|| {
            model.derivative(black_box(4.5), black_box(&y), &law, &mut dy);
            black_box(dy[11])
        })
    });
    let mut lanes = LaneModel::default();
    let mut ys: LaneState = [[0.0; LANES]; 12];
    for l in 0..LANES {
        lanes.set_lane(l, &model);
    }
    for (row, yn) in ys.iter_mut().zip(y) {
        for (l, v) in row.iter_mut().enumerate() {
            // four nearby states, so no lane repeats another's work
            *v = yn * (1.0 + 1e-3 * l as f64);
        }
    }
    let laws = [law; LANES];
    let t = [4.5; LANES];
    let mut dys: LaneState = [[0.0; LANES]; 12];
    g.throughput(Throughput::Elements(LANES as u64));
    g.bench_function("lanes", |b| {
        b.iter(|| {
            lanes.derivative(black_box(&t), black_box(&ys), &laws, &mut dys);
            black_box(dys[11][0])
        })
    });
    g.finish();
}

/// 200 baseline flights (20 s, output off) over moving-mass fractions 0 to 0.8, rtol 1e-6.
pub fn sweep() -> Vec<Scenario> {
    (0..200)
        .map(|i| {
            let frac = 0.8 * i as f64 / 200.0;
            Scenario::preset("baseline")
                .unwrap()
                .with_overrides(&[
                    &format!("vehicle.moving_mass_fraction={frac}"),
                    "integrator.rtol=1e-6",
                    "integrator.atol=1e-6",
                ])
                .unwrap()
        })
        .collect()
}

fn flights(c: &mut Criterion) {
    let scenarios = sweep();
    let refs: Vec<&Scenario> = scenarios.iter().collect();
    let mut g = c.benchmark_group("lanes_sweep");
    g.sample_size(10);
    g.throughput(Throughput::Elements(scenarios.len() as u64));
    g.bench_function("scalar", |b| {
        b.iter(|| {
            let n: u64 = scenarios
                .iter()
                .map(|s| samara::simulation::summarize(s).unwrap().steps)
                .sum();
            black_box(n)
        })
    });
    g.bench_function("lanes", |b| {
        b.iter(|| {
            let n: u64 =
                samara::lanes::stepper::fly(&refs, &samara::simulation::own_actuators(&refs))
                    .into_iter()
                    .map(|r| r.unwrap().steps)
                    .sum();
            black_box(n)
        })
    });
    g.finish();
}

criterion_group!(benches, rhs, flights);
criterion_main!(benches);
