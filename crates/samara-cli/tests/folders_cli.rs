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
    let (code, err) = samara(&args);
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
