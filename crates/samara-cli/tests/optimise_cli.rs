//! `samara optimise` through the binary: the Figure 5-2 study reaches its target and clears
//! each obstacle by the stated margin; bad input exits 2 naming the key.

use std::path::{Path, PathBuf};

mod common;
use common::{samara, scratch};

fn study_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies/fig-5-2-obstacles.toml")
}

#[test]
fn the_figure_5_2_study_passes_its_obstacles_and_reaches_the_target() {
    let out = scratch("optcli-fig52");
    let (code, err) = samara(&[
        "optimise",
        study_file().to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    let margin = r["required_clearance_m"].as_f64().unwrap();
    assert_eq!(margin, 0.03);
    let clear = r["clearance_m"].as_array().unwrap();
    assert_eq!(clear.len(), 2);
    for c in clear {
        assert!(
            c.as_f64().unwrap() >= margin,
            "clearance {c} below {margin} m"
        );
    }
    // the landing is within 2 cm of the target (0.8, 0): the straight line to it is blocked
    let (x, y) = (
        r["landing_x_m"].as_f64().unwrap(),
        r["landing_y_m"].as_f64().unwrap(),
    );
    assert!((x - 0.8).hypot(y) < 0.02, "landed at ({x}, {y})");
    // best.toml is a scenario the CLI runs, with the chosen triggers in it
    let best = std::fs::read_to_string(out.join("best.toml")).unwrap();
    let t0 = r["best"]["actuator.moves[0].at_s"].as_f64().unwrap();
    assert!((2.0..=5.0).contains(&t0));
    assert!(best.contains("programmed"));
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    assert!(history.starts_with("evaluation,cost,best_cost,actuator.moves[0].at_s"));
    assert!(out.join("optimise.png").exists());
    let (code, err) = samara(&[
        "run",
        out.join("best.toml").to_str().unwrap(),
        "--out",
        out.join("rerun").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn bad_optimisation_input_exits_2_naming_the_key() {
    let dir = scratch("optcli-bad");
    let good = std::fs::read_to_string(study_file()).unwrap();
    for (from, to, key) in [
        (
            "radius_m = 0.06",
            "radius_m = -0.06",
            "obstacle[0].radius_m",
        ),
        ("high = 5.0", "high = 1.0", "variable[0].high"),
        ("max_iters = 150", "max_iters = 0", "solver.max_iters"),
        ("moves[0].at_s", "moves[0].nope_s", "nope_s"),
        ("clearance_m = 0.03", "clearance_m = -1", "clearance_m"),
        (
            "kind = \"nelder-mead\"",
            "kind = \"simplex\"",
            "solver.kind",
        ),
    ] {
        let f = dir.join("study.toml");
        std::fs::write(&f, good.replacen(from, to, 1)).unwrap();
        let (code, err) = samara(&[
            "optimise",
            f.to_str().unwrap(),
            "--out",
            dir.join("out").to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{key}: {err}");
        assert!(err.contains(key), "{key}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn reachable_writes_the_set_and_the_authority_and_rejects_a_bad_size() {
    let out = scratch("optcli-reach");
    let o = out.to_str().unwrap();
    let base = [
        "reachable",
        "--preset",
        "baseline",
        "--set",
        "initial.z_m=6",
        "--set",
        "run.ground_altitude_m=0",
        "--set",
        "run.output_interval_s=0",
        "--set",
        "integrator.rtol=1e-6",
        "--set",
        "integrator.atol=1e-6",
        "--phases",
        "4",
        "--fractions",
        "0.4,0.2",
        "--out",
        o,
    ];
    let (code, err) = samara(&base);
    assert_eq!(code, 0, "{err}");
    let points = std::fs::read_to_string(out.join("reachable.csv")).unwrap();
    // 2 fractions x 3 default sizes x 4 phases, and a header
    assert_eq!(points.lines().count(), 1 + 2 * 3 * 4);
    let authority = std::fs::read_to_string(out.join("authority.csv")).unwrap();
    let rows: Vec<Vec<f64>> = authority
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2);
    for r in &rows {
        // reach per metre of fall is reach over the 6-m drop
        assert!((r[3] * 6.0 - r[2]).abs() < 1e-12 && r[2] > 0.0, "{r:?}");
    }
    assert!(out.join("reachable.png").exists());
    let mut bad = base.to_vec();
    bad.push("--sizes-m=-0.01");
    let (code, err) = samara(&bad);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("sizes_m") && err.contains("-0.01"), "{err}");
    std::fs::remove_dir_all(&out).ok();
}

/// `[solver] method = "particle-swarm"` through the binary: seeded, so a rerun writes the same
/// history byte for byte; a one-particle swarm exits 2 naming `solver.particles`.
#[test]
fn a_particle_swarm_study_is_the_same_on_rerun() {
    let dir = scratch("optcli-pso");
    let study = dir.join("pso.toml");
    let text = |particles: u32| {
        format!(
            "name = \"pso\"\npreset = \"case2\"\nset = [\"run.duration_s=9\", \"run.output_interval_s=0.05\", \"integrator.rtol=1e-6\", \"integrator.atol=1e-6\"]\nobjective = {{ kind = \"max-displacement\" }}\n[[variable]]\nkey = \"actuator.t1_s\"\nlow = 2.0\nhigh = 5.0\n[solver]\nmethod = \"particle-swarm\"\nparticles = {particles}\nmax_iters = 2\nseed = 5\n"
        )
    };
    std::fs::write(&study, text(4)).unwrap();
    let run = |tag: &str| {
        let out = dir.join(tag);
        let (code, err) = samara(&[
            "optimise",
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        std::fs::read_to_string(out.join("history.csv")).unwrap()
    };
    let (a, b) = (run("a"), run("b"));
    assert_eq!(a, b);
    // the first swarm and two iterations of 4 particles
    assert_eq!(a.lines().count(), 1 + 4 * 3, "{a}");
    std::fs::write(&study, text(1)).unwrap();
    let (code, err) = samara(&[
        "optimise",
        study.to_str().unwrap(),
        "--out",
        dir.join("c").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("solver.particles"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
