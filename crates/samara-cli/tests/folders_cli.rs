//! Output folders under contention and misuse (issue 28): a run folder another process is
//! writing is refused, naming it.

mod common;
use common::{samara, scratch};

/// N7: while another process holds a run folder, `samara run` into it exits 2 naming it
/// (with or without `--force`), and writes nothing; once released, the run goes ahead.
#[test]
fn a_run_folder_another_process_is_writing_is_refused() {
    let dir = scratch("folders-lock");
    let out = dir.join("run");
    std::fs::create_dir_all(&out).unwrap();
    let held = std::fs::File::open(&out).unwrap();
    held.try_lock().unwrap();
    let args = [
        "run",
        "--preset",
        "baseline",
        "--set",
        "run.duration_s=0.2",
        "--out",
        out.to_str().unwrap(),
    ];
    for force in [false, true] {
        let mut a = args.to_vec();
        if force {
            a.push("--force");
        }
        let (code, err) = samara(&a);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains(out.to_str().unwrap()) && err.contains("another samara process"),
            "{err}"
        );
        assert_eq!(std::fs::read_dir(&out).unwrap().count(), 0);
    }
    drop(held);
    // a child that another test thread forked while the lock was held keeps it until its
    // exec: try again for a moment
    let mut last = (-1, String::new());
    for _ in 0..100 {
        last = samara(&args);
        if last.0 == 0 {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let (code, err) = last;
    assert_eq!(code, 0, "{err}");
    assert!(out.join("summary.json").is_file());
    std::fs::remove_dir_all(&dir).ok();
}

/// N7: two runs started at once into one new folder: exactly one writes it, the other exits
/// 2 (taken, or already full), so the files are never mixed.
#[test]
fn two_runs_into_one_new_folder_never_both_write_it() {
    let dir = scratch("folders-race");
    for round in 0..4 {
        let out = dir.join(format!("run-{round}"));
        let spawn = |duration: &str| {
            std::process::Command::new(env!("CARGO_BIN_EXE_samara"))
                .args([
                    "run",
                    "--preset",
                    "baseline",
                    "--set",
                    &format!("run.duration_s={duration}"),
                    "--out",
                    out.to_str().unwrap(),
                    "-q",
                ])
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        };
        let (a, b) = (spawn("0.3"), spawn("0.4"));
        let codes: Vec<i32> = [a, b]
            .into_iter()
            .map(|c| c.wait_with_output().unwrap().status.code().unwrap_or(-1))
            .collect();
        let mut sorted = codes.clone();
        sorted.sort();
        assert_eq!(sorted, [0, 2], "round {round}: {codes:?}");
        // the files are one flight's: its scenario's duration matches its trajectory's end
        let winner = if codes[0] == 0 { "0.3" } else { "0.4" };
        let scenario = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
        assert!(
            scenario.contains(&format!("duration_s = {winner}")),
            "{scenario}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A two-run study of short flights named `name`.
fn tiny_study(dir: &std::path::Path, name: &str) -> std::path::PathBuf {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(
        &path,
        format!(
            "name = \"{name}\"\npreset = \"baseline\"\nset = [\"run.duration_s=0.2\"]\n\
             [[sweep]]\nkey = \"vehicle.mass_kg\"\nvalues = [0.00013, 0.00014]\n"
        ),
    )
    .unwrap();
    path
}

/// N8 and N16: a folder with files but no `study.json` (one that was lost, or a folder of
/// other files) is not written into: exit 2 naming it, and no `study.json` is written there.
#[test]
fn a_folder_with_files_but_no_study_is_refused_and_left_as_it_was() {
    let dir = scratch("folders-nostudy");
    let (a, b) = (tiny_study(&dir, "a"), tiny_study(&dir, "b"));
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let (code, err) = samara(&["sweep", a.to_str().unwrap(), "--out", o, "-q"]);
    assert_eq!(code, 0, "{err}");
    std::fs::remove_file(out.join("study.json")).unwrap();
    for extra in [
        &[][..],
        &["--resume"][..],
        &["--summaries-only", "--resume"][..],
    ] {
        let mut args = vec!["sweep", b.to_str().unwrap(), "--out", o];
        args.extend_from_slice(extra);
        let (code, err) = samara(&args);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert!(err.contains("no study.json") && err.contains(o), "{err}");
        assert!(
            !out.join("study.json").exists(),
            "{extra:?}: study.json rewritten"
        );
    }
    let other = dir.join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("notes.txt"), "mine").unwrap();
    let (code, err) = samara(&[
        "sweep",
        a.to_str().unwrap(),
        "--out",
        other.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("notes.txt"), "{err}");
    assert_eq!(std::fs::read_dir(&other).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).ok();
}

/// N16: a damaged `study.json` is bad input (exit 2 naming it) for `rerun` and `sweep
/// --resume`; `--out` naming a file says so.
#[test]
fn a_damaged_study_record_and_a_file_for_a_folder_exit_2_naming_them() {
    let dir = scratch("folders-damaged");
    let a = tiny_study(&dir, "a");
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let (code, err) = samara(&["sweep", a.to_str().unwrap(), "--out", o, "-q"]);
    assert_eq!(code, 0, "{err}");
    std::fs::write(out.join("study.json"), "{ not json").unwrap();
    for args in [
        vec!["rerun", o, "0", "--out", dir.join("re").to_str().unwrap()],
        vec!["sweep", a.to_str().unwrap(), "--out", o, "--resume"],
    ] {
        let (code, err) = samara(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("study.json"), "{err}");
    }
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let (code, err) = samara(&[
        "sweep",
        a.to_str().unwrap(),
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("is not a folder") && !err.contains("os error"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
