//! The optimiser: a known optimum of a synthetic objective, a reachable target found through
//! the flight, obstacle clearance, and named-key errors.

use samara::optimise::{minimise, path_clearance, Objective, Obstacle, Problem, Solver, Variable};
use samara::scenario::Scenario;

/// A short Case 2 flight: the mass moves out at `actuator.t1_s` and back, so the drift
/// direction follows the trigger time.
fn short_case2() -> Scenario {
    Scenario::preset("case2")
        .unwrap()
        .with_overrides(&[
            "run.duration_s=9",
            "run.output_interval_s=0.05",
            "integrator.rtol=1e-6",
            "integrator.atol=1e-6",
        ])
        .unwrap()
}

fn problem(objective: Objective) -> Problem {
    Problem {
        base: short_case2(),
        variables: vec![Variable {
            key: "actuator.t1_s".into(),
            low: 2.0,
            high: 5.0,
            initial: None,
        }],
        objective,
        obstacles: vec![],
        clearance_m: 0.0,
        penalty: 10.0,
    }
}

#[test]
fn finds_the_minimum_of_a_shifted_quadratic_bowl() {
    // f = (x - 1.3)^2 + 4 (y + 0.7)^2 + 2: minimum 2 at (1.3, -0.7), inside the box
    let f = |x: &[f64]| (x[0] - 1.3).powi(2) + 4.0 * (x[1] + 0.7).powi(2) + 2.0;
    let solver = Solver {
        max_iters: 400,
        tolerance: 1e-12,
        ..Solver::default()
    };
    let out = minimise(&f, &[-3.0, -2.0], &[3.0, 2.0], &[-2.0, 1.5], &solver).unwrap();
    assert!((out.best[0] - 1.3).abs() < 1e-4, "{:?}", out.best);
    assert!((out.best[1] + 0.7).abs() < 1e-4, "{:?}", out.best);
    assert!((out.best_cost - 2.0).abs() < 1e-8);
    // the history is monotone in its best cost and ends at the best
    assert!(out
        .history
        .windows(2)
        .all(|w| w[1].best_cost <= w[0].best_cost));
    assert_eq!(out.history.last().unwrap().best_cost, out.best_cost);
    assert!(out.iterations <= 400);
}

#[test]
fn a_minimum_on_the_bound_is_found_through_the_excursion_penalty() {
    // unconstrained minimum at x = 5, box ends at 2: the best is on the bound
    let f = |x: &[f64]| {
        let c = x[0].clamp(0.0, 2.0);
        (c - 5.0).powi(2) + 10.0 * (x[0] - c).abs()
    };
    let out = minimise(&f, &[0.0], &[2.0], &[0.5], &Solver::default()).unwrap();
    assert!((out.best[0] - 2.0).abs() < 1e-3, "{:?}", out.best);
}

#[test]
fn lands_on_a_reachable_target_by_choosing_the_trigger_time() {
    // the target is where the trigger t1 = 4.1 s lands, so it is in the reachable set and
    // the optimum miss is zero; the optimiser starts from the middle (3.5 s)
    let truth = problem(Objective::MaxDisplacement);
    let hit = truth.evaluate(&[4.1]).landing_m;
    // no pulse within the flight: the passive landing point
    let mut late = truth.clone();
    late.variables[0].high = 100.0;
    let passive = late.evaluate(&[100.0]).landing_m;
    // the trigger's authority: how far the pulse moves the landing point
    let authority = (hit[0] - passive[0]).hypot(hit[1] - passive[1]);
    assert!(authority > 0.02, "authority {authority} m");
    let p = problem(Objective::Miss {
        target_x_m: hit[0],
        target_y_m: hit[1],
    });
    let start_miss = p.evaluate(&p.start()).objective_m;
    let out = p
        .solve(&Solver {
            max_iters: 25,
            ..Solver::default()
        })
        .unwrap();
    let best = p.evaluate(&out.best);
    // within 5 % of the authority, and far better than the start
    assert!(
        best.objective_m < 0.05 * authority,
        "miss {} m of {authority} m",
        best.objective_m
    );
    assert!(best.objective_m < 0.2 * start_miss);
    // the evaluation is a pure function of the vector: bit for bit
    assert_eq!(p.evaluate(&out.best), best);
}

#[test]
fn clearance_counts_the_segments_between_samples() {
    let o = Obstacle {
        x_m: 0.5,
        y_m: 0.1,
        radius_m: 0.05,
    };
    // the samples are 0.5 m from the centre, the segment passes 0.1 m from it
    let path = [[0.0, 0.0], [1.0, 0.0]];
    assert!((path_clearance(&path, &o) - 0.05).abs() < 1e-12);
    assert!(path_clearance(&[[0.5, 0.1]], &o) < 0.0);
}

#[test]
fn an_obstacle_on_the_path_costs_a_penalty() {
    let mut p = problem(Objective::MaxDisplacement);
    let free = p.evaluate(&[4.1]);
    let mid = short_case2().with("actuator.t1_s", 4.1).unwrap();
    let run = samara::simulation::simulate(&mid).unwrap();
    let x = run.trajectory.column(samara::column::Column::X).unwrap();
    let y = run.trajectory.column(samara::column::Column::Y).unwrap();
    let k = x.len() / 2;
    p.obstacles = vec![Obstacle {
        x_m: x[k],
        y_m: y[k],
        radius_m: 0.01,
    }];
    p.clearance_m = 0.02;
    let blocked = p.evaluate(&[4.1]);
    assert!(blocked.clearance_m[0] < 0.0);
    // the shortfall is the margin plus the depth inside
    let shortfall = 0.02 - blocked.clearance_m[0];
    assert!((blocked.cost - free.cost - 10.0 * shortfall).abs() < 1e-12);
}

#[test]
fn bad_problems_name_the_key() {
    let mut p = problem(Objective::MaxDisplacement);
    p.variables[0].high = 1.0;
    assert!(p
        .validate()
        .unwrap_err()
        .to_string()
        .contains("variable[0].high"));
    let mut p = problem(Objective::MaxDisplacement);
    p.variables[0].key = "actuator.nope_s".into();
    assert!(p.validate().unwrap_err().to_string().contains("nope_s"));
    let mut p = problem(Objective::MaxDisplacement);
    p.obstacles = vec![Obstacle {
        x_m: 0.0,
        y_m: 0.0,
        radius_m: -1.0,
    }];
    assert!(p
        .validate()
        .unwrap_err()
        .to_string()
        .contains("obstacle[0].radius_m"));
    let mut p = problem(Objective::MaxDisplacement);
    p.obstacles = vec![Obstacle {
        x_m: 0.0,
        y_m: 0.0,
        radius_m: 1.0,
    }];
    p.base.run.output_interval_s = 0.0;
    assert!(p
        .validate()
        .unwrap_err()
        .to_string()
        .contains("run.output_interval_s"));
    let s = Solver {
        max_iters: 0,
        ..Solver::default()
    };
    assert!(s
        .validate()
        .unwrap_err()
        .to_string()
        .contains("solver.max_iters"));
}

fn swarm(seed: u64, max_iters: u64) -> Solver {
    Solver {
        kind: samara::optimise::SolverKind::ParticleSwarm,
        particles: 16,
        seed,
        max_iters,
        ..Solver::default()
    }
}

#[test]
fn the_particle_swarm_finds_the_global_minimum_of_a_rippled_bowl_bit_for_bit() {
    // a shifted Rastrigin function: global minimum 0 at (1.3, -0.7), a local minimum near
    // every integer offset from it (the nearest about 1 higher)
    let f = |x: &[f64]| {
        let (a, b) = (x[0] - 1.3, x[1] + 0.7);
        20.0 + a * a + b * b
            - 10.0 * (std::f64::consts::TAU * a).cos()
            - 10.0 * (std::f64::consts::TAU * b).cos()
    };
    let (low, high, start) = ([-3.0, -3.0], [3.0, 3.0], [-2.5, 2.5]);
    let out = minimise(&f, &low, &high, &start, &swarm(7, 150)).unwrap();
    assert!(
        (out.best[0] - 1.3).abs() < 0.02 && (out.best[1] + 0.7).abs() < 0.02,
        "{:?} cost {}",
        out.best,
        out.best_cost
    );
    assert!(out.best_cost < 0.1);
    assert_eq!(out.history.len() as u64, 16 * (out.iterations + 1));
    // seeded: the same seed gives the same history bit for bit, another seed another one
    assert_eq!(
        minimise(&f, &low, &high, &start, &swarm(7, 150)).unwrap(),
        out
    );
    let other = minimise(&f, &low, &high, &start, &swarm(8, 150)).unwrap();
    assert_ne!(other.history, out.history);
    // bad settings name the key
    let mut bad = swarm(7, 10);
    bad.particles = 1;
    assert!(minimise(&f, &low, &high, &start, &bad)
        .unwrap_err()
        .to_string()
        .contains("solver.particles"));
}

#[test]
fn the_particle_swarm_lands_on_a_reachable_target() {
    let truth = problem(Objective::MaxDisplacement);
    let hit = truth.evaluate(&[4.1]).landing_m;
    let mut late = truth.clone();
    late.variables[0].high = 100.0;
    let passive = late.evaluate(&[100.0]).landing_m;
    let authority = (hit[0] - passive[0]).hypot(hit[1] - passive[1]);
    let p = problem(Objective::Miss {
        target_x_m: hit[0],
        target_y_m: hit[1],
    });
    let out = p.solve(&swarm(3, 12)).unwrap();
    let best = p.evaluate(&out.best);
    assert!(
        best.objective_m < 0.05 * authority,
        "miss {} m of {authority} m at t1 = {:?}",
        best.objective_m,
        out.best
    );
}
