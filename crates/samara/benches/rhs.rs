//! Criterion benchmarks: one right-hand-side evaluation, and whole 20-s baseline flights.

use criterion::{criterion_group, criterion_main, Criterion};
use samara::actuator::MovingMassProfile;
use samara::formulation::reduced::Reduced;
use samara::formulation::rigid_body::RigidBody;
use samara::formulation::thesis::Thesis;
use samara::formulation::{Dynamics, Formulation};
use samara::scenario::Scenario;
use samara::simulation::simulate;
use std::hint::black_box;

fn rhs(c: &mut Criterion) {
    let s = Scenario::preset("case2").unwrap();
    let model = Thesis::build(&s).unwrap();
    // a mid-flight state with the mass moving (Case 2 ramp)
    let law = s.actuator.law_on(4.0, 5.0, 0.0);
    let y = [
        0.3, -0.2, -3.0, 0.2, -0.1, -0.85, 0.25, 260.0, 0.02, 0.4, 75.0, -0.3,
    ];
    let mut dy = [0.0; 12];
    c.bench_function("rhs/thesis", |b| {
        b.iter(|| {
            model.derivative(black_box(4.5), black_box(&y), &law, &mut dy);
            black_box(dy[11])
        })
    });
    // the same with the node loop forced to the portable (SSE2) kernel
    let mut portable = model.clone();
    portable
        .aero
        .set_kernel(samara::aero::NodeKernel::Portable)
        .unwrap();
    c.bench_function("rhs/thesis/portable", |b| {
        b.iter(|| {
            portable.derivative(black_box(4.5), black_box(&y), &law, &mut dy);
            black_box(dy[11])
        })
    });
    let rb = RigidBody::build(&s).unwrap();
    let mut yq = [0.0; 12];
    yq.copy_from_slice(&y);
    let yr13 = rb.state_from_q(&yq, 0.018, 0.009);
    let mut dy13 = [0.0; 13];
    c.bench_function("rhs/rigid-body", |b| {
        b.iter(|| {
            rb.derivative(black_box(4.5), black_box(&yr13), &law, &mut dy13);
            black_box(dy13[12])
        })
    });
    let red = Reduced::build(&Scenario::preset("reduced").unwrap()).unwrap();
    let yr = [-3.0, -0.85, 0.25, 260.0, 0.4, 75.0];
    let mut dyr = [0.0; 6];
    let none = MovingMassProfile::None.law_on(0.0, 1.0, 0.0);
    c.bench_function("rhs/reduced", |b| {
        b.iter(|| {
            red.derivative(black_box(4.5), black_box(&yr), &none, &mut dyr);
            black_box(dyr[5])
        })
    });
}

fn flights(c: &mut Criterion) {
    let mut g = c.benchmark_group("flight");
    g.sample_size(20);
    for rtol in [1e-10, 1e-6] {
        let mut s = Scenario::preset("baseline").unwrap();
        s.integrator.rtol = rtol;
        s.integrator.atol = rtol;
        s.run.output_interval_s = 0.0; // output off
        g.bench_function(format!("baseline_20s/dop853/rtol={rtol:e}"), |b| {
            b.iter(|| black_box(simulate(&s).unwrap().rhs_evaluations))
        });
    }
    // thesis against rigid-body, same scenario and tolerance: cost per simulated second
    for formulation in [
        samara::scenario::FormulationKind::Thesis,
        samara::scenario::FormulationKind::RigidBody,
    ] {
        for preset in ["baseline", "case2"] {
            let mut s = Scenario::preset(preset).unwrap();
            s.formulation = formulation;
            s.run.output_interval_s = 0.0;
            g.bench_function(format!("{preset}_20s/{formulation:?}/rtol=1e-10"), |b| {
                b.iter(|| black_box(simulate(&s).unwrap().rhs_evaluations))
            });
        }
    }
    let mut s = Scenario::preset("baseline").unwrap();
    s.integrator.method = samara::propagate::Method::Dopri5;
    s.integrator.rtol = 1e-6;
    s.integrator.atol = 1e-6;
    s.run.output_interval_s = 0.0;
    g.bench_function("baseline_20s/dopri5/rtol=1e-6", |b| {
        b.iter(|| black_box(simulate(&s).unwrap().rhs_evaluations))
    });
    g.finish();
}

/// The cost of real air: the 20-s baseline (thesis, rtol 1e-10, output off) in still air, in
/// steady wind, in log-law shear and in shear with moderate turbulence, in one run; and one
/// right-hand side with turbulence.
fn air(c: &mut Criterion) {
    let still = {
        let mut s = Scenario::preset("baseline").unwrap();
        s.initial.z_m = 20.0;
        s.initial.moving_with_air = true;
        s.run.output_interval_s = 0.0;
        s
    };
    let with = |wind: serde_json::Value| still.with("environment.wind", wind).unwrap();
    let cases = [
        ("still", still.clone()),
        (
            "steady",
            with(serde_json::json!([{ "kind": "steady", "velocity_m_s": [3.0, 0.0, 0.0] }])),
        ),
        (
            "log-law",
            with(serde_json::json!([{ "kind": "log-law", "velocity_ref_m_s": [3.0, 0.0] }])),
        ),
        (
            "log-law+turbulence",
            with(serde_json::json!([
                { "kind": "log-law", "velocity_ref_m_s": [3.0, 0.0] },
                { "kind": "turbulence", "wind_20ft_m_s": 3.0, "seed": 1 }
            ])),
        ),
    ];
    let mut g = c.benchmark_group("air");
    g.sample_size(20);
    for (name, s) in &cases {
        g.bench_function(format!("baseline_20s/{name}"), |b| {
            b.iter(|| black_box(simulate(s).unwrap().rhs_evaluations))
        });
    }
    g.finish();
    let turbulent = Thesis::build(&cases[3].1).unwrap();
    let calm = Thesis::build(&cases[0].1).unwrap();
    let law = cases[0].1.actuator.law_on(0.0, 1.0, 0.0);
    let y = [
        0.3, -0.2, 15.0, 3.2, -0.1, -0.85, 0.25, 260.0, 0.02, 0.4, 75.0, -0.3,
    ];
    let mut dy = [0.0; 12];
    for (name, model) in [("still", &calm), ("turbulence", &turbulent)] {
        c.bench_function(&format!("rhs/thesis/{name}"), |b| {
            b.iter(|| {
                model.derivative(black_box(4.5), black_box(&y), &law, &mut dy);
                black_box(dy[11])
            })
        });
    }
}

criterion_group!(benches, rhs, flights, air);
criterion_main!(benches);
