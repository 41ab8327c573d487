//! The sweep engine through the `samara` binary: resume, failures, changed definitions, shards.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::scratch;

fn samara() -> Command {
    Command::new(env!("CARGO_BIN_EXE_samara"))
}

fn study(dir: &Path, values: &str) -> PathBuf {
    let p = dir.join("study.toml");
    std::fs::write(
        &p,
        format!(
            "name = \"t\"\npreset = \"case1\"\nset = [\"run.duration_s=1.0\", \"run.output_interval_s=0.01\", \"actuator.t1_s=0.5\"]\n\
             [[sweep]]\nkey = \"vehicle.moving_mass_fraction\"\nvalues = {values}\n\
             [[sweep]]\nkey = \"run.max_coning_deg\"\nvalues = [89.0, 5.0]\n"
        ),
    )
    .unwrap();
    p
}

fn run(args: &[&std::ffi::OsStr]) -> (i32, String) {
    let o = samara().args(args).output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn summaries(out: &Path) -> Vec<String> {
    std::fs::read_to_string(out.join("summaries.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(String::from)
        .collect()
}

#[test]
fn failures_are_recorded_and_do_not_stop_the_others() {
    let d = scratch("sweep-fail");
    let s = study(&d, "[0.6, 0.95]");
    let out = d.join("out");
    let (code, err) = run(&[
        "sweep".as_ref(),
        s.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ]);
    // some runs failed: exit 1 (not 0, not 2: not every run was invalid)
    assert_eq!(code, 1, "{err}");
    let rows = summaries(&out);
    assert_eq!(rows.len(), 4);
    // 0.6 with the 89-deg limit flies to the end; the 5-deg limit stops it early; 0.95 is invalid
    assert!(rows[0].contains(",end-time,"), "{}", rows[0]);
    assert!(
        rows[1].contains(",failed,") && rows[1].contains("coning angle"),
        "{}",
        rows[1]
    );
    assert!(
        rows[2].contains(",invalid,") && rows[2].contains("moving_mass_fraction"),
        "{}",
        rows[2]
    );
    assert!(rows[3].contains(",invalid,"));
    // the failed run still wrote what it computed
    assert!(out.join("runs/run-0002/trajectory.csv").exists());
    assert!(out.join("summaries.parquet").metadata().unwrap().len() > 100);
}

#[test]
fn resume_redoes_nothing_finished_and_loses_nothing() {
    let d = scratch("sweep-resume");
    let s = study(&d, "[0.6, 0.4, 0.2]");
    let out = d.join("out");
    let args = |extra: &[&str]| {
        let mut a: Vec<std::ffi::OsString> = vec![
            "sweep".into(),
            s.clone().into(),
            "--out".into(),
            out.clone().into(),
            "--quiet".into(),
        ];
        a.extend(extra.iter().map(|x| x.into()));
        a
    };
    // half the runs stop at the 5-deg coning limit: exit 1
    let first = samara().args(args(&[])).output().unwrap();
    assert_eq!(first.status.code(), Some(1));
    let kept: Vec<(PathBuf, Vec<u8>)> = (1..=6)
        .filter(|i| *i != 3)
        .map(|i| {
            let p = out.join(format!("runs/run-{i:04}/summary.json"));
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect();
    // an interruption: run 3 never finished
    std::fs::remove_file(out.join("runs/run-0003/summary.json")).unwrap();
    let again = samara().args(args(&["--resume"])).output().unwrap();
    let err = String::from_utf8_lossy(&again.stderr);
    assert_eq!(again.status.code(), Some(1), "{err}");
    assert!(err.contains("1 runs computed, 5 already finished"), "{err}");
    for (p, bytes) in kept {
        assert_eq!(
            std::fs::read(&p).unwrap(),
            bytes,
            "{} was redone",
            p.display()
        );
    }
    assert!(out.join("runs/run-0003/summary.json").exists());
    assert_eq!(summaries(&out).len(), 6);
    // without --resume the folder is refused
    let (code, err) = run(&[
        "sweep".as_ref(),
        s.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--resume"));
}

#[test]
fn a_grown_study_keeps_the_runs_that_did_not_change() {
    let d = scratch("sweep-grown");
    let out = d.join("out");
    let sweep = |s: &Path, extra: &[&str]| {
        let mut a: Vec<&std::ffi::OsStr> = vec![
            "sweep".as_ref(),
            s.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
            "--quiet".as_ref(),
        ];
        a.extend(extra.iter().map(|x| std::ffi::OsStr::new(*x)));
        run(&a)
    };
    let s = study(&d, "[0.6]");
    assert_eq!(sweep(&s, &[]).0, 1);
    let before: Vec<Vec<u8>> = (1..=2)
        .map(|i| std::fs::read(out.join(format!("runs/run-{i:04}/summary.json"))).unwrap())
        .collect();
    // one more value, in front: the two 0.6 runs become runs 3 and 4
    let s = study(&d, "[0.5, 0.6]");
    let (code, err) = sweep(&s, &[]);
    assert_eq!(
        code, 2,
        "a changed study without --resume is refused: {err}"
    );
    assert!(err.contains("--resume"), "{err}");
    let (code, err) = sweep(&s, &["--resume"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("2 runs computed, 2 already finished (2 kept from an earlier definition)"),
        "{err}"
    );
    for (i, bytes) in (3..=4).zip(&before) {
        let now = std::fs::read(out.join(format!("runs/run-{i:04}/summary.json"))).unwrap();
        assert_eq!(&now, bytes, "run {i} was recomputed, not kept");
    }
    let rows = summaries(&out);
    assert_eq!(rows.len(), 4);
    assert!(
        rows[0].contains(",0.5,") && rows[2].contains(",0.6,"),
        "{rows:?}"
    );
    // resumed again: nothing to do
    let (code, err) = sweep(&s, &["--resume"]);
    assert_eq!(code, 1);
    assert!(err.contains("0 runs computed, 4 already finished"), "{err}");
}

#[test]
fn a_foreign_run_in_the_folder_is_refused_on_resume() {
    let d = scratch("sweep-foreign");
    let out = d.join("out");
    let s = study(&d, "[0.6]");
    let args = |extra: &str| {
        vec![
            "sweep".into(),
            s.clone().into_os_string(),
            "--out".into(),
            out.clone().into_os_string(),
            "--quiet".into(),
            extra.into(),
        ]
    };
    let a: Vec<std::ffi::OsString> = args("--resume");
    let argv: Vec<&std::ffi::OsStr> = a.iter().map(|x| x.as_os_str()).collect();
    assert_eq!(run(&argv[..5]).0, 1);
    // a run whose summary says another study wrote it (as two studies mixed in one folder)
    let p = out.join("runs/run-0001/summary.json");
    let text = std::fs::read_to_string(&p).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["study_fingerprint"] = "0123456789abcdef".into();
    std::fs::write(&p, v.to_string()).unwrap();
    let (code, err) = run(&argv);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("another study") && err.contains("0123456789abcdef"),
        "{err}"
    );
}

#[test]
fn shards_together_cover_the_study_once() {
    let d = scratch("sweep-shard");
    let s = study(&d, "[0.6, 0.4]");
    let out = d.join("out");
    // shards of the same study share one folder without --resume (as Slurm array tasks would)
    for i in ["0/2", "1/2"] {
        let mut c = samara();
        c.args([
            "sweep".as_ref(),
            s.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
            "--quiet".as_ref(),
            "--shard".as_ref(),
            i.as_ref(),
        ]);
        let o = c.output().unwrap();
        // shard 1 holds the runs at the 5-deg coning limit, which fail
        let want = if i == "0/2" { 0 } else { 1 };
        assert_eq!(
            o.status.code(),
            Some(want),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("2 runs computed"), "{err}");
    }
    assert_eq!(summaries(&out).len(), 4);
    let (code, err) = run(&[
        "sweep".as_ref(),
        s.as_os_str(),
        "--out".as_ref(),
        d.join("o2").as_os_str(),
        "--shard".as_ref(),
        "2/2".as_ref(),
    ]);
    assert_eq!(code, 2, "{err}");
}

/// A planform CSV of constant width `w` (w/b).
fn planform(w: f64) -> String {
    format!("r_over_R,w_over_b\n0.0,{w}\n1.0,{w}\n")
}

/// The named column of every row of `out/summaries.csv`.
fn column(out: &Path, name: &str) -> Vec<String> {
    let mut r = csv::Reader::from_path(out.join("summaries.csv")).unwrap();
    let i = r.headers().unwrap().iter().position(|h| h == name).unwrap();
    r.records().map(|x| x.unwrap()[i].to_string()).collect()
}

#[test]
fn files_named_only_beside_another_sweep_value_or_by_a_choice_are_read_before_any_run() {
    let d = scratch("sweep-combined-files");
    std::fs::write(d.join("wide.csv"), planform(0.5)).unwrap();
    std::fs::write(d.join("narrow.csv"), planform(0.4)).unwrap();
    // the whole `aero` table of sweep[0] names the planform with r0 above rf: invalid alone,
    // valid with sweep[1]'s r0
    let combined = d.join("combined.toml");
    std::fs::write(
        &combined,
        "name = \"c\"\npreset = \"baseline\"\nset = [\"run.duration_s=0.3\"]\n\
         [[sweep]]\nkey = \"aero\"\nvalues = [{enabled = true, cd0 = 0.126, planform = \"narrow.csv\", radius_m = 0.035, r0_over_radius = 0.95, rf_over_radius = 0.9, nodes_per_panel = 5}]\n\
         [[sweep]]\nkey = \"aero.r0_over_radius\"\nvalues = [0.2, 0.3]\n",
    )
    .unwrap();
    // a Monte Carlo choosing between two wings
    let chosen = d.join("choice.toml");
    std::fs::write(
        &chosen,
        "name = \"m\"\npreset = \"baseline\"\nset = [\"run.duration_s=0.3\"]\nsamples = 6\nseed = 2\n\
         [[disperse]]\nkey = \"aero.planform\"\ndist = \"choice\"\nvalues = [\"wide.csv\", \"narrow.csv\"]\n",
    )
    .unwrap();
    for (s, named) in [
        (&combined, "aero.planform (sweep[0].values[0])"),
        (&chosen, "aero.planform (disperse[0].values[1])"),
    ] {
        for summaries_only in [false, true] {
            let out = d.join(format!(
                "out-{}-{summaries_only}",
                s.file_stem().unwrap().to_string_lossy()
            ));
            let mut args: Vec<&std::ffi::OsStr> = vec![
                "sweep".as_ref(),
                s.as_os_str(),
                "--out".as_ref(),
                out.as_os_str(),
                "--quiet".as_ref(),
            ];
            if summaries_only {
                args.push("--summaries-only".as_ref());
            }
            let (code, err) = run(&args);
            assert_eq!(code, 0, "{}: {err}", s.display());
            let ends = column(&out, "termination");
            assert!(ends.iter().all(|t| t == "end-time"), "{ends:?}");
            let manifest = std::fs::read_to_string(out.join("study.json")).unwrap();
            assert!(manifest.contains(named), "{manifest}");
            if !summaries_only {
                let first =
                    std::fs::read_to_string(out.join("runs/run-0001/scenario.toml")).unwrap();
                assert!(
                    first.contains(".csv"),
                    "the run lists the file it read: {first}"
                );
            }
        }
    }
    // the chooser flew both wings: two descent rates
    let out = d.join("out-choice-true");
    let mut rates = column(&out, "descent_rate_m_s");
    let wings = column(&out, "aero.planform");
    assert!(
        wings.iter().any(|w| w == "wide.csv") && wings.iter().any(|w| w == "narrow.csv"),
        "{wings:?}"
    );
    rates.sort();
    rates.dedup();
    assert_eq!(rates.len(), 2, "{rates:?}");
    // a chosen file that is not there: exit 2 before any run, naming the value and the file
    std::fs::remove_file(d.join("wide.csv")).unwrap();
    let out = d.join("missing");
    let (code, err) = run(&[
        "sweep".as_ref(),
        chosen.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("disperse[0].values[0]")
            && err.contains("aero.planform")
            && err.contains("wide.csv"),
        "{err}"
    );
    assert!(!out.join("runs").exists());
}
