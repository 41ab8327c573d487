//! Bounded resources through the binary (issue 28): every size-driven input is refused before
//! anything is allocated, with exit code 2 and an error naming the key and the bound; output
//! folders of `reachable` and `optimise` are checked before any flight.

use std::path::{Path, PathBuf};

mod common;
use common::{samara, scratch};

fn study_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies/fig-5-2-obstacles.toml")
}

/// `samara reachable --phases 100000000` is refused at once, naming `phases` and the bound.
#[test]
fn a_huge_reachable_grid_exits_2_naming_phases_and_the_bound() {
    let out = scratch("bounds-reach");
    let (code, err) = samara(&[
        "reachable",
        "--preset",
        "baseline",
        "--set",
        "initial.z_m=6",
        "--set",
        "run.ground_altitude_m=0",
        "--phases",
        "100000000",
        "--out",
        out.join("r").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("`phases`") && err.contains("1000000"), "{err}");
    std::fs::remove_dir_all(&out).ok();
}

/// An output path under a file: exit 2 naming the path, before any flight (reachable and
/// optimise alike).
#[test]
fn reachable_and_optimise_refuse_an_unusable_folder_with_exit_2_naming_it() {
    let dir = scratch("bounds-folder");
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let bad = file.join("out");
    let (code, err) = samara(&[
        "reachable",
        "--preset",
        "baseline",
        "--set",
        "initial.z_m=6",
        "--set",
        "run.ground_altitude_m=0",
        "--phases",
        "1",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(bad.to_str().unwrap()), "{err}");
    let (code, err) = samara(&[
        "optimise",
        study_file().to_str().unwrap(),
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(bad.to_str().unwrap()), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A swarm of 10^8 particles is refused naming `solver.particles` and the bound.
#[test]
fn a_huge_swarm_exits_2_naming_solver_particles() {
    let dir = scratch("bounds-pso");
    let study = dir.join("pso.toml");
    std::fs::write(
        &study,
        "name = \"pso\"\npreset = \"case2\"\nobjective = { kind = \"max-displacement\" }\n\
         [[variable]]\nkey = \"actuator.t1_s\"\nlow = 2.0\nhigh = 5.0\n[solver]\n\
         method = \"particle-swarm\"\nparticles = 100000000\nmax_iters = 2\n",
    )
    .unwrap();
    let (code, err) = samara(&[
        "optimise",
        study.to_str().unwrap(),
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("solver.particles") && err.contains("100000"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Seeds of 2^63 and more cannot be written back to a scenario file: refused naming the key.
#[test]
fn a_seed_of_2_to_the_63_exits_2_naming_the_key() {
    let wind = "environment.wind=[{kind=\"turbulence\", severity=\"light\"}]";
    for (set, key) in [
        ("sensors.seed=9223372036854775808", "sensors.seed"),
        (
            "environment.wind[0].seed=18446744073709551615",
            "environment.wind[0].seed",
        ),
    ] {
        let (code, err) = samara(&[
            "show-scenario",
            "--preset",
            "baseline",
            "--set",
            wind,
            "--set",
            set,
        ]);
        assert_eq!(code, 2, "{set}: {err}");
        assert!(err.contains(key), "{set}: {err}");
    }
}

/// More turbulence modes in all than the bound: refused naming the wind and the bound.
#[test]
fn turbulence_modes_in_all_are_bounded() {
    let one = "{kind=\"turbulence\", severity=\"light\", modes=4096}";
    let winds = [one; 5].join(", ");
    let (code, err) = samara(&[
        "show-scenario",
        "--preset",
        "baseline",
        "--set",
        &format!("environment.wind=[{winds}]"),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("environment.wind") && err.contains("16384"),
        "{err}"
    );
}
