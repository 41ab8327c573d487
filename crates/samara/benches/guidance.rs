//! Criterion benchmark of the model-predictive law's cost: the guidance studies' 30-m drop
//! flown passive and steered by `controller.kind = "mpc"` to a target 2 m away (the rail
//! commanded at the default 50 Hz and at 10 Hz), back to back
//! in one group, each alone on one thread through the scalar path (`simulate`), as
//! `samara run` flies it. The bound: the guided drop at most 100x the passive one.
//!
//! `cargo bench -p samara --bench guidance` (measured in docs/guidance.md: 61x at 50 Hz).

use criterion::{criterion_group, criterion_main, Criterion};
use samara::guidance::{drop_30m, ControllerKind, ControllerSpec};
use samara::simulation::simulate;
use std::hint::black_box;

fn drop_30m_guided(c: &mut Criterion) {
    let passive = drop_30m(0.4).unwrap();
    let mut mpc = passive.clone();
    mpc.controller = Some(ControllerSpec::new(ControllerKind::Mpc, 1.5, 1.3));
    let mut g = c.benchmark_group("drop_30m");
    g.sample_size(10);
    g.bench_function("passive", |b| {
        b.iter(|| black_box(simulate(black_box(&passive)).unwrap().final_row[3]))
    });
    g.bench_function("mpc", |b| {
        b.iter(|| black_box(simulate(black_box(&mpc)).unwrap().final_row[3]))
    });
    // the same law commanding the rail at 10 Hz (its rollouts sample as the flight does)
    let mut slow = mpc.clone();
    slow.controller.as_mut().unwrap().sample_rate_hz = 10.0;
    g.bench_function("mpc_10hz", |b| {
        b.iter(|| black_box(simulate(black_box(&slow)).unwrap().final_row[3]))
    });
    g.finish();
}

criterion_group!(benches, drop_30m_guided);
criterion_main!(benches);
