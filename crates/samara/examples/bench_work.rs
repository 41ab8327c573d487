//! Fixed work for instruction counts (perf stat), old against new: WORK=thesis|lanes|rigid|rigid_lanes|rhs|rigid_rhs
use samara::scenario::Scenario;
fn sweep(f: &str) -> Vec<Scenario> {
    (0..200)
        .map(|i| {
            let frac = 0.8 * i as f64 / 200.0;
            Scenario::preset("baseline")
                .unwrap()
                .with_overrides(&[
                    &format!("vehicle.moving_mass_fraction={frac}"),
                    &format!("formulation=\"{f}\""),
                    "integrator.rtol=1e-6",
                    "integrator.atol=1e-6",
                ])
                .unwrap()
        })
        .collect()
}
fn main() {
    let work = std::env::var("WORK").unwrap();
    let mut acc = 0u64;
    match work.as_str() {
        "thesis" | "rigid" => {
            let f = if work == "thesis" {
                "thesis"
            } else {
                "rigid-body"
            };
            for s in sweep(f) {
                acc += samara::simulation::summarize(&s).unwrap().steps;
            }
        }
        "lanes" | "rigid_lanes" => {
            let f = if work == "lanes" {
                "thesis"
            } else {
                "rigid-body"
            };
            let sc = sweep(f);
            let refs: Vec<&Scenario> = sc.iter().collect();
            for r in samara::fleet::Fleet::new().summaries(&refs) {
                acc += r.unwrap().steps;
            }
        }
        _ => panic!(),
    }
    println!("{acc}");
}
