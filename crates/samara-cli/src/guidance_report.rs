//! The guidance section of `samara reproduce`'s report: the still-air reachable set of one
//! pulse and the lateral authority against the moving-mass fraction, closed-loop landing
//! points for a grid of targets, the open-loop trigger optimisation's convergence, and the
//! miss-distance table (passive, best open-loop triggers, closed loop, closed loop estimating
//! the wind). Reduced run counts keep it to about a second; the full numbers come from
//! `cargo run --release -p samara --example guidance_study`.

use std::time::Instant;

use anyhow::{anyhow, Result};
use samara::actuator::MovingMassProfile;
use samara::column::Column;
use samara::fleet::Fleet;
use samara::footprint::footprint;
use samara::guidance::{drop_30m, miss_distance, ControllerKind, ControllerSpec, DROP_HEIGHT_M};
use samara::optimise::{Objective, Outcome, Problem, Solver, SolverKind, Variable};
use samara::reachable::{reachable_sets, Reach, ReachGrid};
use samara::scenario::{Scenario, THESIS_TRIGGER_S};
use samara::sensors::{SensorKind, SensorsSpec};
use samara::study::RunError;
use samara::summary::FlightSummary;
use samara::thesis::published::PRECESSION_PERIOD_S;
use serde_json::json;

use crate::figures::{Curve, Figure, Panel};
use crate::output::{csv_bytes, write_atomic};
use crate::report::{Block, Inline, Span};
use crate::thesis_figures::Sink;

/// The moving-mass fraction flown.
const FRACTION: f64 = 0.4;
/// Target of the seeded runs (m): 0.67 m from the release point.
const TARGET: [f64; 2] = [0.6, 0.3];
/// Seeded runs with realistic sensors in still air.
const STILL_SEEDS: u64 = 24;
/// Seeded runs per wind condition.
const WIND_SEEDS: u64 = 12;
/// The true steady wind (m/s, along +x) and the error of the belief in it (m/s per axis).
const WIND_M_S: f64 = 3.0;
const WIND_ERROR_M_S: f64 = 0.5;
/// Time constant of the wind-estimating closed loop (s).
const WIND_TAU_S: f64 = 5.0;

fn base(fraction: f64) -> Result<Scenario> {
    Ok(drop_30m(fraction)?)
}

/// The landing point and time of a flown summary (None: not landed, or not flown).
fn landing(f: &Result<FlightSummary, RunError>) -> Option<([f64; 2], f64)> {
    let f = f.as_ref().ok()?;
    Some(([f.impact_x_m?, f.impact_y_m?], f.impact_t_s?))
}

/// The landing points of `scenarios`, flown together in SIMD lanes where they allow
/// (`Fleet::summaries`, chunks in parallel); each a pure function of its scenario.
fn landings(scenarios: &[Scenario]) -> Vec<Option<[f64; 2]>> {
    let refs: Vec<&Scenario> = scenarios.iter().collect();
    Fleet::new()
        .summaries(&refs)
        .iter()
        .map(|f| landing(f).map(|l| l.0))
        .collect()
}

/// A uniform number in [0, 1) from (seed, stream): the belief's error, the same on every
/// machine.
fn uniform(seed: u64, stream: u64) -> f64 {
    let mut z = seed
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(stream.wrapping_mul(0xD1B5_4A32_D192_ED03));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    (z ^ (z >> 31)) as f64 / 2f64.powi(64)
}

/// The reachable sets of one pulse at each (fraction, sizes) (8 trigger phases over one
/// precession period), every flight in one batch.
fn reach(sets: &[(f64, Vec<f64>)]) -> Result<Vec<(f64, Reach)>> {
    let grids: Vec<ReachGrid> = sets
        .iter()
        .map(|(_, sizes_m)| ReachGrid {
            first_trigger_s: THESIS_TRIGGER_S,
            cycle_s: PRECESSION_PERIOD_S,
            phases: 8,
            sizes_m: sizes_m.clone(),
            ramp_s: 2.0,
            hold_s: 3.0,
        })
        .collect();
    let bases: Vec<Scenario> = sets.iter().map(|(f, _)| base(*f)).collect::<Result<_>>()?;
    let jobs: Vec<(&Scenario, &ReachGrid)> = bases.iter().zip(&grids).collect();
    reachable_sets(&jobs)
        .into_iter()
        .zip(sets)
        .map(|(r, (f, _))| Ok((*f, r?)))
        .collect()
}

/// Farthest landing of a full-rail (36 mm) pulse from the passive point, per metre of fall.
fn authority_36mm(r: &Reach) -> f64 {
    r.points
        .iter()
        .filter(|p| (p.size_m - 0.036).abs() < 1e-12)
        .map(|p| {
            let d = r.offset_m(p);
            d[0].hypot(d[1])
        })
        .fold(0.0, f64::max)
        / r.drop_m
}

/// The wind-condition scenario for seed `seed`: the true wind (with light turbulence if
/// asked), released drifting with the air from the point planned with the believed wind.
fn in_wind(b: &Scenario, seed: u64, turbulence: bool, t_fall: f64) -> Result<(Scenario, [f64; 2])> {
    let known = [
        WIND_M_S + WIND_ERROR_M_S * (2.0 * uniform(seed, 1) - 1.0),
        WIND_ERROR_M_S * (2.0 * uniform(seed, 2) - 1.0),
    ];
    let mut wind = vec![json!({"kind": "steady", "velocity_m_s": [WIND_M_S, 0.0, 0.0]})];
    if turbulence {
        wind.push(json!({"kind": "turbulence", "severity": "light", "seed": seed}));
    }
    let s = b
        .with("environment.wind", json!(wind))?
        .with("initial.moving_with_air", true)?
        .with("initial.x_m", TARGET[0] - known[0] * t_fall)?
        .with("initial.y_m", TARGET[1] - known[1] * t_fall)?;
    Ok((s, known))
}

fn steered(s: &Scenario, known: [f64; 2], seed: u64, wind_tau: Option<f64>) -> Scenario {
    let mut c = ControllerSpec::new(ControllerKind::PhasePulse, TARGET[0], TARGET[1]);
    c.known_wind_m_s = known;
    c.wind_estimate_tau_s = wind_tau;
    let mut s = s.clone();
    s.controller = Some(c);
    s.sensors = Some(SensorsSpec {
        kind: SensorKind::Realistic,
        seed,
        ..SensorsSpec::default()
    });
    s
}

/// "CEP50 / R95" about the target of `points` (None: not landed).
fn cep(points: &[Option<[f64; 2]>]) -> String {
    let ok: Vec<[f64; 2]> = points.iter().flatten().copied().collect();
    let lost = points.len() - ok.len();
    match footprint(&ok, TARGET, lost) {
        Some(f) if lost == 0 => format!("{:.2} / {:.2}", f.cep50_about_target, f.r95_about_target),
        Some(f) => format!(
            "{:.2} / {:.2} ({lost} not landed)",
            f.cep50_about_target, f.r95_about_target
        ),
        None => "n/a".into(),
    }
}

/// The open-loop plan: a Case 2 pulse (trigger time within one precession period after the
/// thesis's trigger, and its size) chosen to land on the target in the planned wind, by
/// Nelder-Mead and by the particle swarm.
fn plan(planned: &Scenario) -> Result<(Problem, Outcome, Outcome)> {
    let mut b = planned.clone();
    b.actuator = MovingMassProfile::case2_thesis(THESIS_TRIGGER_S);
    let problem = Problem {
        base: b,
        variables: vec![
            Variable {
                key: "actuator.t1_s".into(),
                low: THESIS_TRIGGER_S,
                high: THESIS_TRIGGER_S + PRECESSION_PERIOD_S,
                initial: None,
            },
            Variable {
                key: "actuator.r_ub_m".into(),
                low: 0.006,
                high: 0.036,
                initial: None,
            },
        ],
        objective: Objective::Miss {
            target_x_m: TARGET[0],
            target_y_m: TARGET[1],
        },
        obstacles: vec![],
        clearance_m: 0.0,
        penalty: 10.0,
    };
    // the two solvers are sequential in their flights; run them side by side
    let (nm, pso) = rayon::join(
        || {
            problem.solve(&Solver {
                max_iters: 15,
                ..Solver::default()
            })
        },
        || {
            problem.solve(&Solver {
                kind: SolverKind::ParticleSwarm,
                particles: 6,
                max_iters: 3,
                seed: 1,
                ..Solver::default()
            })
        },
    );
    Ok((problem, nm?, pso?))
}

fn plan_view(title: &str) -> Panel {
    let mut p = Panel::new(title, "x (m)", "y (m)", vec![]);
    p.equal_aspect = true;
    p
}

fn cells(row: &[String]) -> Vec<Inline> {
    row.iter().map(|c| vec![Span::Text(c.clone())]).collect()
}

/// Flies the section's studies, saves its figures into `sink` (their data beside them in
/// `dir`) and returns its blocks.
pub fn section(sink: &mut Sink, dir: &std::path::Path) -> Result<Vec<Block>> {
    let start = Instant::now();
    let b = base(FRACTION)?;
    // the flights that do not need the passive drop's fall time, each stage's in one batch:
    // the reachable sets, the closed-loop grid of targets (section 2), and the passive drop
    // with the still-air seeded runs (section 4)
    let targets: Vec<[f64; 2]> = [0.5, 1.0]
        .iter()
        .flat_map(|&r| {
            (0..8).map(move |k| {
                let a = (k as f64 + 0.37) * std::f64::consts::TAU / 8.0;
                [r * a.cos(), r * a.sin()]
            })
        })
        .collect();
    let grid_scenarios: Vec<Scenario> = targets
        .iter()
        .map(|t| {
            let mut s = b.clone();
            s.controller = Some(ControllerSpec::new(ControllerKind::PhasePulse, t[0], t[1]));
            s
        })
        .collect();
    let mut still_scenarios = vec![b.clone()];
    still_scenarios.extend((0..STILL_SEEDS).map(|seed| steered(&b, [0.0; 2], seed, None)));
    let (sets, (grid_runs, still_flown)) = rayon::join(
        || {
            reach(&[
                (0.2, vec![0.036]),
                (FRACTION, vec![0.018, 0.036]),
                (0.6, vec![0.036]),
            ])
        },
        || {
            rayon::join(
                || {
                    let refs: Vec<&Scenario> = grid_scenarios.iter().collect();
                    Fleet::new().flights(&refs)
                },
                || {
                    let refs: Vec<&Scenario> = still_scenarios.iter().collect();
                    Fleet::new().summaries(&refs)
                },
            )
        },
    );
    let sets = sets?;
    let (passive, t_fall) =
        landing(&still_flown[0]).ok_or_else(|| anyhow!("the passive 30-m drop did not land"))?;
    let still: Vec<Option<[f64; 2]>> = still_flown[1..]
        .iter()
        .map(|f| landing(f).map(|l| l.0))
        .collect();

    // 1. reachable set and authority
    let r04 = &sets[1].1;
    let mut plan_reach = plan_view(&format!(
        "(a) landing points of one pulse, fraction {FRACTION} (trigger phase round each loop)"
    ));
    for size in [0.018, 0.036] {
        let mut pts: Vec<(f64, f64)> = r04
            .points
            .iter()
            .filter(|p| (p.size_m - size).abs() < 1e-12)
            .map(|p| (p.landing_m[0], p.landing_m[1]))
            .collect();
        if let Some(&first) = pts.first() {
            pts.push(first);
        }
        plan_reach.curves.push(Curve {
            label: format!("pulse to {:.0} mm", size * 1e3),
            points: pts,
        });
    }
    plan_reach.markers = true;
    plan_reach
        .circles
        .push((r04.passive_m[0], r04.passive_m[1], 0.02));
    let authority: Vec<(f64, f64)> = sets.iter().map(|(f, r)| (*f, authority_36mm(r))).collect();
    let mut auth_panel = Panel::new(
        "(b) lateral authority of one 36-mm pulse",
        "moving-mass fraction",
        "reach per metre of fall (m/m)",
        vec![Curve {
            label: "best trigger phase".into(),
            points: authority.clone(),
        }],
    );
    auth_panel.markers = true;
    let mut cols = vec![Vec::new(); 5];
    for (f, r) in &sets {
        for p in &r.points {
            for (c, v) in
                cols.iter_mut()
                    .zip([*f, p.phase, p.size_m, p.landing_m[0], p.landing_m[1]])
            {
                c.push(v);
            }
        }
    }
    write_atomic(
        &dir.join("fig-guide-1.csv"),
        &csv_bytes(
            &[
                "moving_mass_fraction",
                "phase",
                "size_m",
                "landing_x_m",
                "landing_y_m",
            ],
            &cols,
        )?,
    )?;
    sink.save_linked(
        "fig-guide-1",
        Figure {
            title:
                "Guidance: reachable set of one pulse and lateral authority, 30-m drop, still air"
                    .into(),
            view3d: None,
            panels: vec![plan_reach, auth_panel],
            columns: 2,
            size: (1300, 620),
        },
        Some("fig-guide-1"),
    )?;

    // 2. closed loop, perfect sensing, still air: a grid of targets
    let grid: Vec<([f64; 2], [f64; 2], f64)> = targets
        .iter()
        .zip(&grid_scenarios)
        .zip(grid_runs)
        .map(|((&t, s), run)| {
            let run = run?;
            let miss = miss_distance(s, &run).ok_or_else(|| anyhow!("no miss distance"))?;
            let at = |c: Column| {
                run.trajectory
                    .names
                    .iter()
                    .position(|&n| n == c)
                    .map(|i| run.final_row[i])
                    .ok_or_else(|| anyhow!("no {c:?} column"))
            };
            Ok((t, [at(Column::X)?, at(Column::Y)?], miss))
        })
        .collect::<Result<_>>()?;
    let mut grid_panel =
        plan_view("landing points (dots), targets (grey discs), passive landing (large disc)");
    grid_panel.scatter = vec![Curve {
        label: "landing point, line to its target".into(),
        points: grid.iter().map(|g| (g.1[0], g.1[1])).collect(),
    }];
    for g in &grid {
        grid_panel.curves.push(Curve {
            label: String::new(),
            points: vec![(g.0[0], g.0[1]), (g.1[0], g.1[1])],
        });
        grid_panel.circles.push((g.0[0], g.0[1], 0.03));
    }
    grid_panel.circles.push((passive[0], passive[1], 0.06));
    let cols: Vec<Vec<f64>> = (0..5)
        .map(|k| {
            grid.iter()
                .map(|g| [g.0[0], g.0[1], g.1[0], g.1[1], g.2][k])
                .collect()
        })
        .collect();
    write_atomic(
        &dir.join("fig-guide-2.csv"),
        &csv_bytes(
            &[
                "target_x_m",
                "target_y_m",
                "landing_x_m",
                "landing_y_m",
                "miss_m",
            ],
            &cols,
        )?,
    )?;
    sink.save_linked(
        "fig-guide-2",
        Figure::single(
            format!(
                "Guidance: closed-loop landings, phase-pulse law, fraction {FRACTION}, still air"
            ),
            grid_panel,
            (760, 760),
        ),
        Some("fig-guide-2"),
    )?;

    // 3. open-loop triggers optimised against the planned (nominal) wind
    // the plan flies the believed wind, WIND_M_S along +x, released from its planned point
    let planned = in_wind(&b, 0, false, t_fall)?
        .0
        .with("initial.x_m", TARGET[0] - WIND_M_S * t_fall)?
        .with("initial.y_m", TARGET[1])?;
    // the seeded runs in wind (passive and both closed loops; section 4), flown in one batch
    // beside the plan (sequential flights)
    let mut wind_scenarios = Vec::new();
    for turbulence in [false, true] {
        for seed in 0..WIND_SEEDS {
            let (s, known) = in_wind(&b, seed, turbulence, t_fall)?;
            // in the table's order: passive, closed loop, closed loop estimating the wind
            let closed = steered(&s, known, seed, None);
            let estimating = steered(&s, known, seed, Some(WIND_TAU_S));
            wind_scenarios.extend([s, closed, estimating]);
        }
    }
    let (planned_out, wind_flown) = rayon::join(|| plan(&planned), || landings(&wind_scenarios));
    let (problem, nm, pso) = planned_out?;
    let best = if pso.best_cost < nm.best_cost {
        &pso
    } else {
        &nm
    };
    let mut conv = Panel::new(
        "best miss in the planned wind against flights",
        "flight",
        "best miss (m)",
        [
            ("Nelder-Mead", &nm),
            ("particle swarm (6 particles, seed 1)", &pso),
        ]
        .iter()
        .map(|(l, o)| Curve {
            label: (*l).into(),
            points: o
                .history
                .iter()
                .enumerate()
                .map(|(k, s)| (k as f64 + 1.0, s.best_cost))
                .collect(),
        })
        .collect(),
    );
    conv.log_y = true;
    let mut cols = vec![Vec::new(); 4];
    for (m, o) in [(0.0, &nm), (1.0, &pso)] {
        for (k, s) in o.history.iter().enumerate() {
            for (c, v) in cols
                .iter_mut()
                .zip([m, k as f64 + 1.0, s.cost, s.best_cost])
            {
                c.push(v);
            }
        }
    }
    write_atomic(
        &dir.join("fig-guide-3.csv"),
        &csv_bytes(
            &["method_particle_swarm", "flight", "cost_m", "best_cost_m"],
            &cols,
        )?,
    )?;
    sink.save_linked(
        "fig-guide-3",
        Figure::single("Guidance: open-loop Case 2 trigger time and size optimised against the planned 3 m/s wind", conv, (900, 560)),
        Some("fig-guide-3"),
    )?;
    let open_loop = problem.scenario(&best.best)?;

    // 4. seeded runs: the open-loop plan flown in the true winds (one batch), beside the rest
    let open_loop_scenarios: Vec<Scenario> = wind_scenarios
        .iter()
        .step_by(3)
        .map(|s| {
            let mut ol = s.clone();
            ol.actuator = open_loop.actuator.clone();
            ol
        })
        .collect();
    let open_loop_flown = landings(&open_loop_scenarios);
    let still_passive = vec![Some(passive); STILL_SEEDS as usize];
    let mut wind_rows = Vec::new();
    for (k, turbulence) in [false, true].into_iter().enumerate() {
        let seeds = k * WIND_SEEDS as usize..(k + 1) * WIND_SEEDS as usize;
        let runs: Vec<[Option<[f64; 2]>; 4]> = wind_flown[3 * seeds.start..3 * seeds.end]
            .chunks_exact(3)
            .zip(&open_loop_flown[seeds])
            .map(|(w, ol)| [w[0], *ol, w[1], w[2]])
            .collect();
        let col = |k: usize| cep(&runs.iter().map(|r| r[k]).collect::<Vec<_>>());
        wind_rows.push(vec![
            if turbulence {
                "3 m/s known to +-0.5 m/s, light turbulence".to_string()
            } else {
                "3 m/s known to +-0.5 m/s".to_string()
            },
            format!("{WIND_SEEDS}"),
            col(0),
            col(1),
            col(2),
            col(3),
        ]);
    }
    let under = grid.iter().filter(|g| g.2 < 0.5).count();
    let mut misses: Vec<f64> = grid.iter().map(|g| g.2).collect();
    misses.sort_by(f64::total_cmp);
    let median = 0.5 * (misses[misses.len() / 2 - 1] + misses[misses.len() / 2]);
    let passive_median = {
        let mut m: Vec<f64> = grid
            .iter()
            .map(|g| (g.0[0] - passive[0]).hypot(g.0[1] - passive[1]))
            .collect();
        m.sort_by(f64::total_cmp);
        0.5 * (m[m.len() / 2 - 1] + m[m.len() / 2])
    };
    let mut rows = vec![
        vec![
            format!("still air, perfect sensing, {} targets 0.5 and 1 m away (median miss; under 0.5 m)", grid.len()),
            format!("{}", grid.len()),
            format!("{passive_median:.2}"),
            "-".into(),
            format!("{median:.2}; {under}/{}", grid.len()),
            "-".into(),
        ],
        vec![
            "still air, realistic sensors".into(),
            format!("{STILL_SEEDS}"),
            cep(&still_passive),
            "-".into(),
            cep(&still),
            "-".into(),
        ],
    ];
    rows.extend(wind_rows);
    let head = [
        "conditions (thesis formulation, fraction 0.4, phase-pulse law, 30-m drop)",
        "runs",
        "passive CEP50 / R95 (m)",
        "best open-loop triggers CEP50 / R95 (m)",
        "closed loop CEP50 / R95 (m)",
        "closed loop estimating the wind CEP50 / R95 (m)",
    ];
    let auth_text: Vec<String> = authority
        .iter()
        .map(|(f, a)| {
            format!(
                "{:.2} m ({a:.4} m per m of fall) at fraction {f}",
                a * DROP_HEIGHT_M
            )
        })
        .collect();
    let best_eval = problem.evaluate(&best.best);
    let elapsed = start.elapsed().as_secs_f64();
    let t = |s: String| Block::Paragraph(vec![Span::Text(s)]);
    Ok(vec![
        Block::Heading(2, "Beyond the thesis: steering to a target".into()),
        t(format!(
            "The thesis names closed-loop control and trigger optimisation as future work; samara flies both (docs/guidance.md). From a {DROP_HEIGHT_M:.0}-m drop in still air one pulse of the mass moves the landing point in any direction, a 36-mm pulse by up to {} (Figure guide-1; the passive drop lands after {t_fall:.1} s at ({:.2}, {:.2}) m). The phase-pulse law fires such pulses at the estimated precession phase that points them at the target (Figure guide-2). The open-loop plan chooses one Case 2 pulse (trigger time within one precession period after 3.4263 s, and its size) to land on the target in the planned wind: Nelder-Mead ({} flights) reached a miss of {:.3} m, the particle swarm ({} flights) {:.3} m, and the better, a trigger at {:.3} s to {:.1} mm, is flown in the true winds (Figure guide-3).",
            auth_text.join(", "),
            passive[0],
            passive[1],
            nm.history.len(),
            nm.best_cost,
            pso.history.len(),
            pso.best_cost,
            best.best[0],
            best.best[1] * 1e3,
        )),
        t(format!(
            "The seeded runs aim at ({}, {}) m, 0.67 m from the release point, with the default sensors (MEMS gyro, magnetometer, barometer, 5-Hz consumer GNSS). In wind the believed wind is the true {WIND_M_S} m/s along +x plus a uniform error of +-{WIND_ERROR_M_S} m/s per axis drawn per seed, the release point is planned from it (target minus believed wind times the still-air fall time), and the vehicle is released drifting with the air. The wind-estimating closed loop replaces the believed wind by a {WIND_TAU_S}-s low-pass of the measured drift. CEP50 and R95 are about the target. Reduced run counts ({STILL_SEEDS} seeds in still air, {WIND_SEEDS} per wind condition, rtol 1e-6) keep this section to {elapsed:.1} s of this reproduction (wall time, flown beside the other sections); `cargo run --release -p samara --example guidance_study` flies 200 seeds per row for the passive drop and both closed loops (not the open-loop plan). The plan's landing in the planned wind is {:.3} m from the target; the wind error (up to 0.5 m/s over a {t_fall:.0}-s fall, about 18 m) is far beyond the control authority, so in wind no column lands near the target: what the vehicle cannot do is as much the result as what it can.",
            TARGET[0], TARGET[1], best_eval.objective_m,
        )),
        Block::Table(head.map(String::from).to_vec(), rows.iter().map(|r| cells(r)).collect()),
    ])
}

/// Puts the section's blocks before the report's "Choices samara made" heading (or at the end).
pub fn insert(mut doc: Vec<Block>, blocks: Vec<Block>) -> Vec<Block> {
    let at = doc
        .iter()
        .position(|b| matches!(b, Block::Heading(2, t) if t.starts_with("Choices")))
        .unwrap_or(doc.len());
    doc.splice(at..at, blocks);
    doc
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The section flies its studies, writes its figures' data, and its table has a row per
    /// condition with a number in every measured cell; it goes before the "Choices" heading.
    #[test]
    fn the_section_has_its_figures_and_its_miss_distance_table() {
        let dir = std::env::temp_dir().join(format!("samara-guidance-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut sink = Sink::new(&dir);
        let blocks = section(&mut sink, &dir).unwrap();
        let stems: Vec<&str> = sink.saved.iter().map(|f| f.stem.as_str()).collect();
        assert_eq!(stems, ["fig-guide-1", "fig-guide-2", "fig-guide-3"]);
        for stem in &stems {
            assert!(dir.join(format!("{stem}.csv")).metadata().unwrap().len() > 100);
        }
        assert!(matches!(&blocks[0], Block::Heading(2, t) if t.contains("steering to a target")));
        let Some(Block::Table(head, rows)) = blocks.iter().find(|b| matches!(b, Block::Table(..)))
        else {
            panic!("no table")
        };
        assert_eq!(head.len(), 6);
        assert!(head[3].contains("open-loop") && head[5].contains("estimating the wind"));
        assert_eq!(rows.len(), 4);
        let cell = |r: usize, c: usize| match &rows[r][c][0] {
            Span::Text(t) => t.clone(),
            other => panic!("{other:?}"),
        };
        // every measured cell starts with a number (CEP50 / R95 or a median miss)
        for (r, c) in [
            (0, 2),
            (0, 4),
            (1, 2),
            (1, 4),
            (2, 2),
            (2, 3),
            (2, 4),
            (2, 5),
            (3, 3),
        ] {
            let v = cell(r, c);
            let first: f64 = v.split([' ', ';']).next().unwrap().parse().unwrap();
            assert!(first.is_finite() && first >= 0.0, "{r},{c}: {v}");
        }
        // in wind the release is planned for the target, so the passive CEP50 is the wind
        // error's drift (up to about 0.5 m/s x 37 s): metres, not centimetres
        let wind_cep: f64 = cell(2, 2).split(' ').next().unwrap().parse().unwrap();
        assert!(wind_cep > 2.0 && wind_cep < 30.0, "{wind_cep}");
        let doc = insert(
            vec![
                Block::Heading(2, "A".into()),
                Block::Heading(2, "Choices samara made".into()),
            ],
            blocks,
        );
        assert!(matches!(&doc[1], Block::Heading(2, t) if t.contains("steering")));
        assert!(matches!(doc.last(), Some(Block::Heading(2, t)) if t.starts_with("Choices")));
        std::fs::remove_dir_all(&dir).ok();
    }
}
