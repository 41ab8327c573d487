//! The guidance numbers of `docs/guidance.md`: miss distances of the closed-loop laws from a
//! 30-m drop, with perfect and realistic sensing, in still air and in a 3 m/s wind known to
//! +-0.5 m/s (with and without light turbulence; the closed loop trusting the believed wind
//! and estimating it in flight), and the lateral authority against the moving-mass fraction.
//! Prints Markdown tables.
//!
//! `cargo run --release -p samara --example guidance_study [-- quick]` (the `mpc` rows plan with
//! the thesis model; on the rigid-body rows they fly another model than they plan with)
//! (`quick`: 20 seeds instead of 200 and a smaller grid.)

use rayon::prelude::*;
use samara::footprint::footprint;
use samara::guidance::{drop_30m, miss_distance, ControllerKind, ControllerSpec, DROP_HEIGHT_M};
use samara::scenario::{FormulationKind, Scenario};
use samara::sensors::{SensorKind, SensorsSpec};
use samara::simulation::summarize;
use serde_json::json;

fn base(formulation: FormulationKind, fraction: f64) -> Scenario {
    let mut s = drop_30m(fraction).unwrap();
    s.formulation = formulation;
    s
}

/// Landing point (x, y) and flight time of a scenario.
fn land(s: &Scenario) -> ([f64; 2], f64) {
    let f = summarize(s).unwrap();
    (
        [
            f.impact_x_m.unwrap_or(f64::NAN),
            f.impact_y_m.unwrap_or(f64::NAN),
        ],
        f.impact_t_s.unwrap_or(f64::NAN),
    )
}

fn steered(s: &Scenario, kind: ControllerKind, target: [f64; 2]) -> Scenario {
    let mut s = s.clone();
    s.controller = Some(ControllerSpec::new(kind, target[0], target[1]));
    s
}

fn quantile(v: &mut [f64], q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    let i = ((v.len() as f64 - 1.0) * q).round() as usize;
    v[i]
}

fn main() {
    let quick = std::env::args().any(|a| a == "quick");
    let seeds: u64 = if quick { 20 } else { 200 };

    // 1. lateral authority: far targets (50 m) at 8 bearings, mean reach along the bearing
    println!("## Lateral authority (far targets at 8 bearings, 30-m drop, still air)\n");
    println!("| formulation | law | moving-mass fraction | mean reach along bearing (m) | m per m of fall | mean lateral speed (m/s) | worst direction error (deg) |");
    println!("|---|---|---|---|---|---|---|");
    let fractions: &[f64] = if quick { &[0.4] } else { &[0.2, 0.4, 0.6] };
    for (formulation, kind) in [
        (FormulationKind::Thesis, ControllerKind::PhasePulse),
        (FormulationKind::Thesis, ControllerKind::Predictive),
        (FormulationKind::RigidBody, ControllerKind::Predictive),
    ] {
        for &frac in fractions {
            let b = base(formulation, frac);
            let rows: Vec<(f64, f64, f64)> = (0..8)
                .into_par_iter()
                .map(|k| {
                    let a = k as f64 * std::f64::consts::FRAC_PI_4;
                    let s = steered(&b, kind, [50.0 * a.cos(), 50.0 * a.sin()]);
                    let (p, t) = land(&s);
                    let along = p[0] * a.cos() + p[1] * a.sin();
                    let err = (p[1].atan2(p[0]) - a)
                        .sin()
                        .atan2((p[1].atan2(p[0]) - a).cos());
                    (along, t, err.abs().to_degrees())
                })
                .collect();
            let reach = rows.iter().map(|r| r.0).sum::<f64>() / 8.0;
            let t = rows.iter().map(|r| r.1).sum::<f64>() / 8.0;
            let worst = rows.iter().map(|r| r.2).fold(0.0, f64::max);
            println!(
                "| {formulation:?} | {kind:?} | {frac} | {reach:.2} | {:.3} | {:.3} | {worst:.0} |",
                reach / DROP_HEIGHT_M,
                reach / t
            );
        }
    }

    // 2. perfect sensing, still air, a grid of targets
    let grid: Vec<[f64; 2]> = {
        let radii: &[f64] = if quick {
            &[0.5, 1.0]
        } else {
            &[0.25, 0.5, 1.0, 1.5, 2.0]
        };
        let n = if quick { 4 } else { 8 };
        radii
            .iter()
            .flat_map(|&r| {
                (0..n).map(move |k| {
                    let a = (k as f64 + 0.37) * std::f64::consts::TAU / n as f64;
                    [r * a.cos(), r * a.sin()]
                })
            })
            .collect()
    };
    println!("\n## Perfect sensing, still air: miss distance over a grid of targets\n");
    println!("| formulation | law | target radius (m) | targets | passive miss, median (m) | miss median (m) | miss worst (m) | under 0.5 m |");
    println!("|---|---|---|---|---|---|---|---|");
    for (formulation, kind) in [
        (FormulationKind::Thesis, ControllerKind::PhasePulse),
        (FormulationKind::Thesis, ControllerKind::Predictive),
        (FormulationKind::RigidBody, ControllerKind::Predictive),
        (FormulationKind::RigidBody, ControllerKind::PhasePulse),
        (FormulationKind::Thesis, ControllerKind::Mpc),
        // planned with the thesis model, flown with the rigid body: model mismatch
        (FormulationKind::RigidBody, ControllerKind::Mpc),
    ] {
        let b = base(formulation, 0.4);
        let (p0, _) = land(&b);
        let misses: Vec<(f64, f64, f64)> = grid
            .par_iter()
            .map(|&t| {
                let s = steered(&b, kind, t);
                let run = samara::simulation::simulate(&s).unwrap();
                let r = t[0].hypot(t[1]);
                (
                    r,
                    miss_distance(&s, &run).unwrap(),
                    (p0[0] - t[0]).hypot(p0[1] - t[1]),
                )
            })
            .collect();
        let mut radii: Vec<f64> = misses.iter().map(|m| m.0).collect();
        radii.sort_by(f64::total_cmp);
        radii.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        for r in radii {
            let mut m: Vec<f64> = misses
                .iter()
                .filter(|x| (x.0 - r).abs() < 1e-9)
                .map(|x| x.1)
                .collect();
            let mut pm: Vec<f64> = misses
                .iter()
                .filter(|x| (x.0 - r).abs() < 1e-9)
                .map(|x| x.2)
                .collect();
            let n = m.len();
            let under = m.iter().filter(|&&x| x < 0.5).count();
            println!(
                "| {formulation:?} | {kind:?} | {r:.2} | {n} | {:.2} | {:.2} | {:.2} | {under}/{n} |",
                quantile(&mut pm, 0.5),
                quantile(&mut m, 0.5),
                m.iter().copied().fold(0.0, f64::max)
            );
        }
    }

    // 3. realistic sensors, still air, 200 seeds; 4. wind 3 m/s known to +-0.5 m/s
    println!("\n## Seeded runs (CEP50 / R95 about the target, samara::footprint)\n");
    println!("| formulation | air | sensing | passive CEP50 / R95 (m) | closed loop CEP50 / R95 (m) | closed loop estimating the wind CEP50 / R95 (m) | runs |");
    println!("|---|---|---|---|---|---|---|");
    let target = [0.6, 0.3];
    for (formulation, kind) in [
        (FormulationKind::Thesis, ControllerKind::PhasePulse),
        (FormulationKind::RigidBody, ControllerKind::Predictive),
        (FormulationKind::Thesis, ControllerKind::Mpc),
        (FormulationKind::RigidBody, ControllerKind::Mpc),
    ] {
        let b = base(formulation, 0.4);
        // the passive fall time, for planning the release point in wind
        let (_, t_fall) = land(&b);
        for air in ["still", "wind 3 m/s", "wind 3 m/s + light turbulence"] {
            let cases: Vec<([f64; 2], [f64; 2], [f64; 2])> = (0..seeds)
                .into_par_iter()
                .map(|seed| {
                    let mut s = b.clone();
                    let mut known = [0.0, 0.0];
                    if air != "still" {
                        // the wind as believed: +-0.5 m/s per axis, uniform, from the seed
                        let u = |k: u64| {
                            let h = (seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ k)
                                .wrapping_mul(0xBF58_476D_1CE4_E5B9);
                            (h >> 11) as f64 / (1u64 << 53) as f64
                        };
                        known = [3.0 + (u(1) - 0.5), u(2) - 0.5];
                        let mut wind =
                            vec![json!({"kind": "steady", "velocity_m_s": [3.0, 0.0, 0.0]})];
                        if air.contains("turbulence") {
                            wind.push(
                                json!({"kind": "turbulence", "severity": "light", "seed": seed}),
                            );
                        }
                        s = s
                            .with("environment.wind", json!(wind))
                            .unwrap()
                            .with("initial.moving_with_air", true)
                            .unwrap()
                            // release planned from the believed wind and the still-air fall time
                            .with("initial.x_m", target[0] - known[0] * t_fall)
                            .unwrap()
                            .with("initial.y_m", target[1] - known[1] * t_fall)
                            .unwrap();
                    }
                    let (passive, _) = land(&s);
                    let mut c = ControllerSpec::new(kind, target[0], target[1]);
                    c.known_wind_m_s = known;
                    s.controller = Some(c);
                    s.sensors = Some(SensorsSpec {
                        kind: SensorKind::Realistic,
                        seed,
                        ..SensorsSpec::default()
                    });
                    let (closed, _) = land(&s);
                    // the same, estimating the wind in flight (5-s low-pass of the drift)
                    if let Some(c) = s.controller.as_mut() {
                        c.wind_estimate_tau_s = Some(5.0);
                    }
                    let (estimating, _) = land(&s);
                    (passive, closed, estimating)
                })
                .collect();
            // a flight that did not land (failed, or still airborne at 120 s) is abnormal
            let fp = |pts: Vec<[f64; 2]>| {
                let ok: Vec<[f64; 2]> = pts
                    .iter()
                    .copied()
                    .filter(|p| p[0].is_finite() && p[1].is_finite())
                    .collect();
                let f = footprint(&ok, target, pts.len() - ok.len()).unwrap();
                (f.cep50_about_target, f.r95_about_target, f.abnormal)
            };
            let (pc, pr, pa) = fp(cases.iter().map(|c| c.0).collect());
            let (cc, cr, ca) = fp(cases.iter().map(|c| c.1).collect());
            let (ec, er, ea) = fp(cases.iter().map(|c| c.2).collect());
            println!(
                "| {formulation:?} {kind:?} | {air} | realistic | {pc:.2} / {pr:.2} | {cc:.2} / {cr:.2} | {ec:.2} / {er:.2} | {seeds} (not landed: {pa} passive, {ca} closed loop, {ea} estimating) |"
            );
        }
    }
}
