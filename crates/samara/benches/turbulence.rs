//! Criterion benchmarks of turbulence: a 30-m drop of the baseline vehicle (thesis and
//! rigid-body formulations, rtol 1e-10, output off) released drifting with a steady 3 m/s
//! wind, in still air and with W20 = 3 m/s turbulence on that wind (issue 26's budget: at most
//! 3x the still-air drop); and one evaluation of the field.

use criterion::{criterion_group, criterion_main, Criterion};
use samara::scenario::Scenario;
use samara::simulation::simulate;
use samara::turbulence::{FieldSpec, SpectrumForm, TurbulenceField};
use std::hint::black_box;

fn drops(c: &mut Criterion) {
    let mut g = c.benchmark_group("turbulence");
    g.sample_size(10);
    for formulation in ["thesis", "rigid-body"] {
        let still = Scenario::preset("baseline")
            .unwrap()
            .with_overrides(&[
                "initial.z_m=30",
                "initial.moving_with_air=true",
                "run.ground_altitude_m=0",
                "run.duration_s=200",
                "run.output_interval_s=0",
                &format!("formulation=\"{formulation}\""),
            ])
            .unwrap();
        let turbulent = still
            .with(
                "environment.wind",
                serde_json::json!([
                    { "kind": "steady", "velocity_m_s": [3.0, 0.0, 0.0] },
                    { "kind": "turbulence", "wind_20ft_m_s": 3.0, "seed": 1 }
                ]),
            )
            .unwrap();
        for (name, s) in [("still", &still), ("turbulent", &turbulent)] {
            g.bench_function(format!("drop_30m/{formulation}/{name}"), |b| {
                b.iter(|| black_box(simulate(s).unwrap().rhs_evaluations))
            });
        }
    }
    g.finish();
    let field = TurbulenceField::new(FieldSpec::new(SpectrumForm::VonKarman, 3.0, 1));
    c.bench_function("turbulence/field_at", |b| {
        b.iter(|| {
            field.at(
                black_box(12.5),
                black_box(37.0),
                black_box(-4.0),
                black_box(17.0),
                &[0.0, 0.6, 0.8],
            )
        })
    });
}

criterion_group!(benches, drops);
criterion_main!(benches);
