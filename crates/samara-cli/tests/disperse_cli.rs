//! Monte Carlo studies through the binary: bad dispersions fail before any run with exit 2
//! naming the key; `samara rerun` replays one case with full output.

use std::path::{Path, PathBuf};

mod common;
use common::{samara, scratch};

fn write(dir: &Path, disperse: &str) -> PathBuf {
    let p = dir.join("s.toml");
    std::fs::write(
        &p,
        format!(
            "name = \"mc\"\npreset = \"baseline\"\nset = [\"run.duration_s=1.0\", \"run.output_interval_s=0.01\"]\n\
             samples = 8\nseed = 3\nsampling = \"lhs\"\n{disperse}"
        ),
    )
    .unwrap();
    p
}

#[test]
fn bad_dispersions_fail_before_any_run_naming_the_key() {
    let d = scratch("disp-bad");
    for (disperse, key) in [
        ("[[disperse]]\nkey = \"initial.theta_deg\"\ndist = \"normal\"\nmean = 0.0\nsd = -1.0\n", "disperse[0].sd"),
        ("[[disperse]]\nkey = \"initial.theta_deg\"\ndist = \"uniform\"\nlow = 2.0\nhigh = 1.0\n", "disperse[0].high"),
        ("[[disperse]]\nkey = \"initial.theta_deg\"\ndist = \"gaussian\"\nmean = 0.0\nsd = 1.0\n", "disperse[0].dist"),
        ("[[disperse]]\nkey = \"initial.theta\"\ndist = \"normal\"\nmean = 0.0\nsd = 1.0\n", "initial.theta"),
    ] {
        let s = write(&d, disperse);
        let out = d.join("out");
        let (code, err) = samara(&["sweep".as_ref(), s.as_os_str(), "--out".as_ref(), out.as_os_str(), "--quiet".as_ref()]);
        assert_eq!(code, 2, "{disperse}: {err}");
        assert!(err.contains(key), "{disperse}: {err}");
        assert!(!out.join("runs").exists(), "no run may start");
    }
}

#[test]
fn rerun_replays_a_dispersed_case_with_full_output() {
    let d = scratch("disp-rerun");
    let s = write(
        &d,
        "[[disperse]]\nkey = \"initial.theta_deg\"\ndist = \"normal\"\nmean = 0.0\nsd = 5.0\n",
    );
    let out = d.join("out");
    let (code, err) = samara(&[
        "sweep".as_ref(),
        s.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
        "--summaries-only".as_ref(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, err) = samara(&["rerun".as_ref(), out.as_os_str(), "5".as_ref()]);
    assert_eq!(code, 0, "{err}");
    let case = out.join("rerun/case-000005");
    let scenario = std::fs::read_to_string(case.join("scenario.toml")).unwrap();
    // the replayed case carries its drawn value, the same as the table's
    let mut table = csv::Reader::from_path(out.join("summaries.csv")).unwrap();
    let col = table
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "initial.theta_deg")
        .unwrap();
    let row = table.records().nth(5).unwrap().unwrap();
    assert_eq!(&row[0], "5");
    let theta: f64 = row[col].parse().unwrap();
    let line = scenario
        .lines()
        .find(|l| l.starts_with("theta_deg"))
        .unwrap();
    let got: f64 = line.split('=').nth(1).unwrap().trim().parse().unwrap();
    assert_eq!(got, theta);
    assert!(case.join("trajectory.parquet").exists());
    let (code, err) = samara(&["rerun".as_ref(), out.as_os_str(), "99".as_ref()]);
    assert_eq!(code, 2);
    assert!(err.contains("cases 0 to 7"), "{err}");
}

#[test]
fn a_latin_hypercube_of_a_billion_cases_starts_at_once_and_absurd_ones_are_refused() {
    let d = scratch("disp-huge-lhs");
    let study = |samples: u64| {
        let p = d.join(format!("s{samples}.toml"));
        std::fs::write(
            &p,
            format!(
                "name = \"big\"\npreset = \"baseline\"\nset = [\"run.duration_s=0.3\", \"run.output_interval_s=0.05\"]\n\
                 samples = {samples}\nseed = 3\nsampling = \"lhs\"\n\
                 [[disperse]]\nkey = \"initial.theta_deg\"\ndist = \"uniform\"\nlow = -5.0\nhigh = 5.0\n\
                 [[disperse]]\nkey = \"initial.phi_dot_rev_s\"\ndist = \"uniform\"\nlow = 0.0\nhigh = 2.0\n"
            ),
        )
        .unwrap();
        p
    };
    // 10^9 cases (the most a study may have): the last shard of 10^9 flies the last case;
    // a stored permutation would be 8 GB before the first run
    let s = study(1_000_000_000);
    let out = d.join("out");
    let last = "999999999";
    let (code, err) = samara(&[
        "sweep".as_ref(),
        s.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
        "--summaries-only".as_ref(),
        "--shard".as_ref(),
        format!("{last}/1000000000").as_ref(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("1 runs computed"), "{err}");
    // ... and `rerun` draws it again from the stored definition
    let (code, err) = samara(&["rerun".as_ref(), out.as_os_str(), last.as_ref()]);
    assert_eq!(code, 0, "{err}");
    let scenario =
        std::fs::read_to_string(out.join(format!("rerun/case-{last}/scenario.toml"))).unwrap();
    let theta: f64 = scenario
        .lines()
        .find(|l| l.starts_with("theta_deg"))
        .and_then(|l| l.split('=').nth(1))
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    assert!((-5.0..5.0).contains(&theta), "{theta}");
    // more cases than a study may have: refused before anything runs, naming the limit
    let out = d.join("too-many");
    let (code, err) = samara(&[
        "sweep".as_ref(),
        study(2_000_000_000).as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
        "--summaries-only".as_ref(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("2000000000 runs") && err.contains("1000000000"),
        "{err}"
    );
    // beyond lhs's own range: the key, the value and the range
    let (code, err) = samara(&[
        "sweep".as_ref(),
        study(5_000_000_000).as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
        "--summaries-only".as_ref(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("samples")
            && err.contains("5000000000")
            && err.contains("4294967296")
            && err.contains("use random"),
        "{err}"
    );
    assert!(!out.join("parts").exists(), "no run may start");
}
