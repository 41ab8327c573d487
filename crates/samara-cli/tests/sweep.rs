//! The sweep engine through the `samara` binary: resume, failures, changed definitions, shards.

use std::path::{Path, PathBuf};
use std::process::Command;

fn samara() -> Command {
    Command::new(env!("CARGO_BIN_EXE_samara"))
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("samara-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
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
    let d = temp("fail");
    let s = study(&d, "[0.6, 0.95]");
    let out = d.join("out");
    let (code, err) = run(&[
        "sweep".as_ref(),
        s.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ]);
    assert_eq!(code, 0, "{err}");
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
    let d = temp("resume");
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
    let first = samara().args(args(&[])).output().unwrap();
    assert!(first.status.success());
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
    assert!(again.status.success(), "{err}");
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
fn resuming_a_changed_study_is_refused() {
    let d = temp("changed");
    let out = d.join("out");
    let s = study(&d, "[0.6]");
    assert_eq!(
        run(&[
            "sweep".as_ref(),
            s.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
            "--quiet".as_ref()
        ])
        .0,
        0
    );
    let s = study(&d, "[0.5]");
    let (code, err) = run(&[
        "sweep".as_ref(),
        s.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--resume".as_ref(),
        "--quiet".as_ref(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("refusing to resume"), "{err}");
    assert!(
        summaries(&out)[0].contains(",0.6,"),
        "old results untouched"
    );
}

#[test]
fn shards_together_cover_the_study_once() {
    let d = temp("shard");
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
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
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
