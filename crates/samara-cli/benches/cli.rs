//! The command line end to end, as a user runs it: `samara reproduce` (every study, figure
//! and the report into a fresh folder) and a default `samara run` (the 20-s baseline at 1 ms
//! output, CSV and Parquet, replaced each time). Wall time of the built binary, process start
//! and file writing included. `cargo bench -p samara-cli --bench cli`.

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};

const SAMARA: &str = env!("CARGO_BIN_EXE_samara");

/// Runs the binary with `args`, failing the benchmark (not timing a failure) if it fails.
fn samara(args: &[&str]) {
    let out = Command::new(SAMARA)
        .args(args)
        .output()
        .expect("the samara binary starts");
    assert!(
        out.status.success(),
        "samara {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("samara-bench-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn reproduce(c: &mut Criterion) {
    let dir = scratch("reproduce");
    let mut g = c.benchmark_group("cli");
    g.sample_size(10).measurement_time(Duration::from_secs(60));
    // the previous output is removed before each timed run, outside the timing
    g.bench_function("reproduce", |b| {
        b.iter_batched(
            || {
                let _ = std::fs::remove_dir_all(&dir);
            },
            |()| samara(&["reproduce", "--out", path(&dir)]),
            BatchSize::PerIteration,
        )
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

fn run_default(c: &mut Criterion) {
    let dir = scratch("run");
    let mut g = c.benchmark_group("cli");
    g.sample_size(40);
    let run = |force: bool| {
        let mut args = vec!["run", "--preset", "baseline", "--out", path(&dir)];
        if force {
            args.push("--force");
        }
        samara(&args)
    };
    // a default run into a new folder (the earlier one removed outside the timing)
    g.bench_function("run_default", |b| {
        b.iter_batched(
            || {
                let _ = std::fs::remove_dir_all(&dir);
            },
            |()| run(false),
            BatchSize::PerIteration,
        )
    });
    // `--force` over a finished run: the earlier run is kept until the new one is synced,
    // then removed
    run(true);
    g.bench_function("run_force_over_a_run", |b| b.iter(|| run(true)));
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

fn path(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temporary directory")
}

criterion_group!(benches, reproduce, run_default);
criterion_main!(benches);
