//! `samara run` and `samara rerun` through the binary: a disk error inside the trajectory
//! writer threads fails cleanly (exit 1, the file named, no file left as finished, nor a
//! temporary one), `--force` replaces an earlier run's files (and keeps them when the new run
//! fails), and a case of a study with its output off reruns with full output.

use std::path::Path;
use std::process::Command;

mod common;
use common::{samara, scratch};

/// `samara run --preset baseline --out OUT --force` (20 s at 1 ms: a 5 MB CSV and a 1.5 MB
/// Parquet file) with the file size limit at `blocks` of 512 bytes (`ulimit -f` of the POSIX
/// shell; SIGXFSZ ignored, so a write past the limit fails with EFBIG instead of killing the
/// process): a disk that fills up in the middle of the run.
fn run_with_file_limit(out: &Path, blocks: u64) -> (i32, String) {
    let o = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -f {blocks} && trap '' XFSZ && exec \"$0\" run --preset baseline --out \"$1\" --force"
        ))
        .arg(env!("CARGO_BIN_EXE_samara"))
        .arg(out)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    v.sort();
    v
}

#[test]
fn a_disk_error_in_the_writer_threads_fails_cleanly_and_force_replaces_a_run() {
    let d = scratch("runfiles-full");
    // 4000 blocks: 2 MB (4 MB in a shell counting kB), below the CSV and above the Parquet
    // file, so the CSV writer fails part-way while the Parquet writer finishes; 100 blocks:
    // both fail
    for blocks in [4000, 100] {
        let out = d.join(format!("out-{blocks}"));
        let (code, err) = run_with_file_limit(&out, blocks);
        assert_eq!(code, 1, "{blocks}: {err}");
        assert!(
            err.starts_with("error: writing trajectory.csv")
                && err.contains(".trajectory.csv.")
                && err.contains("File too large"),
            "{blocks}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
        // nothing is left: no finished file, no temporary one
        assert_eq!(names(&out), Vec::<String>::new(), "{blocks}");
    }

    // a finished run, then a --force run into its folder that succeeds: it replaces every
    // file and leaves nothing else behind (the earlier files are moved aside and removed)
    let out = d.join("earlier");
    let run = |secs: &str, force: bool| {
        let set = format!("run.duration_s={secs}");
        let mut args = vec!["run", "--preset", "baseline", "--set", &set, "-q", "--out"];
        args.push(out.to_str().unwrap());
        if force {
            args.push("--force");
        }
        samara(&args)
    };
    let (code, err) = run("2", false);
    assert_eq!(code, 0, "{err}");
    let files = [
        "scenario.toml",
        "summary.json",
        "trajectory.csv",
        "trajectory.parquet",
    ];
    assert_eq!(names(&out), files);
    let before: Vec<Vec<u8>> = files
        .iter()
        .map(|n| std::fs::read(out.join(n)).unwrap())
        .collect();
    let (code, err) = run("1", true);
    assert_eq!(code, 0, "{err}");
    assert_eq!(names(&out), files);
    for (n, bytes) in files.iter().zip(&before) {
        assert_ne!(
            &std::fs::read(out.join(n)).unwrap(),
            bytes,
            "{n} was not replaced"
        );
    }
    let rows = std::fs::read_to_string(out.join("trajectory.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 1 + 1001, "1 s at 1 ms and the header");

    // then a --force run that fails: the earlier run stays, every file as it was, readable,
    // and the error says so; no temporary file is left
    let before: Vec<Vec<u8>> = files
        .iter()
        .map(|n| std::fs::read(out.join(n)).unwrap())
        .collect();
    let (code, err) = run_with_file_limit(&out, 4000);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.starts_with(&format!(
            "error: no new run in {} (the earlier run there is kept): writing trajectory.csv",
            out.display()
        )) && err.contains("File too large"),
        "{err}"
    );
    assert_eq!(names(&out), files);
    for (n, bytes) in files.iter().zip(&before) {
        assert_eq!(&std::fs::read(out.join(n)).unwrap(), bytes, "{n} changed");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["t_final_s"].as_f64(), Some(1.0), "{summary}");
    let rows = std::fs::read_to_string(out.join("trajectory.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(
        rows,
        1 + 1001,
        "the earlier run's 1 s at 1 ms and the header"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// A run killed while it wrote, or while it swapped an earlier run for its own, leaves its
/// temporary files (`.NAME.PID.tmp`, `.NAME.PID.replaced.tmp`); the next run that finishes
/// in the folder removes them, and nothing else: a user's dot-files, and names of that shape
/// for files that are not run files or without a process number, stay.
#[test]
fn a_finished_run_removes_the_temporary_files_a_killed_run_left() {
    let d = scratch("runfiles-stale");
    let out = d.join("run");
    std::fs::create_dir_all(&out).unwrap();
    let stale = [
        ".trajectory.csv.4000000001.replaced.tmp",
        ".summary.json.4000000001.replaced.tmp",
        ".trajectory.parquet.4000000002.tmp",
        ".scenario.toml.17.tmp",
    ];
    let kept = [
        ".notes.tmp",
        ".trajectory.csv.draft.tmp",
        ".results.csv.17.tmp",
    ];
    for n in stale.iter().chain(&kept) {
        std::fs::write(out.join(n), b"left over").unwrap();
    }
    let path = out.to_str().unwrap();
    let args = [
        "run",
        "--preset",
        "baseline",
        "--set",
        "run.duration_s=1",
        "-q",
        "--force",
    ];
    let (code, err) = samara(&[&args[..], &["--out", path]].concat());
    assert_eq!(code, 0, "{err}");
    let mut expected: Vec<String> = kept.iter().map(|s| s.to_string()).collect();
    expected.extend(
        [
            "scenario.toml",
            "summary.json",
            "trajectory.csv",
            "trajectory.parquet",
        ]
        .map(String::from),
    );
    expected.sort();
    assert_eq!(names(&out), expected);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_case_of_a_study_with_output_off_reruns_with_full_output() {
    let d = scratch("runfiles-rerun");
    let study = d.join("study.toml");
    std::fs::write(
        &study,
        "name = \"off\"\npreset = \"case1\"\nset = [\"run.duration_s=1.5\", \"run.output_interval_s=0\"]\n\
         [[sweep]]\nkey = \"vehicle.moving_mass_fraction\"\nvalues = [0.2, 0.4]\n",
    )
    .unwrap();
    let out = d.join("out");
    let (code, err) = samara(&[
        "sweep",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    // the study's run wrote no trajectory, only its end state
    let run_dir = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            std::fs::read_to_string(p.join("scenario.toml"))
                .is_ok_and(|t| t.contains("moving_mass_fraction = 0.4"))
        })
        .unwrap();
    assert!(!run_dir.join("trajectory.csv").exists());
    let study_summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run_dir.join("summary.json")).unwrap())
            .unwrap();

    let (code, err) = samara(&["rerun", out.to_str().unwrap(), "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("run.output_interval_s = 0") && err.contains("every 0.001 s"),
        "{err}"
    );
    let case = out.join("rerun/case-000001");
    // every millisecond of the 1.5 s, not the first and the last state only
    let text = std::fs::read_to_string(case.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() >= 1501, "{} rows", rows.len());
    for w in rows.windows(2) {
        assert!(
            w[1][0] > w[0][0] && w[1][0] - w[0][0] <= 0.001 + 1e-12,
            "{:?}",
            w[1][0]
        );
    }
    // the same flight: its last row is the end state the study recorded
    let end = &study_summary["end_state"];
    let last = rows.last().unwrap();
    for (j, name) in header.iter().enumerate() {
        let want = end[*name].as_f64().unwrap();
        assert_eq!(
            last[j].to_bits(),
            want.to_bits(),
            "{name}: {} against {want}",
            last[j]
        );
    }
    // its scenario.toml says what it wrote, so it reruns to the same files
    let scenario = std::fs::read_to_string(case.join("scenario.toml")).unwrap();
    assert!(
        scenario.contains("output_interval_s = 0.001")
            && scenario.contains("moving_mass_fraction = 0.4"),
        "{scenario}"
    );
    assert!(case.join("trajectory.parquet").exists() && case.join("summary.json").exists());
    let _ = std::fs::remove_dir_all(&d);
}
