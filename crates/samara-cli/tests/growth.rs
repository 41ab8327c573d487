//! `--summaries-only` studies that grow and retry, through the binary: a resumed, changed
//! definition keeps every row whose run did not change (by run fingerprint) and flies only
//! the new or changed ones; `--retry-failed` flies the failed rows again and replaces them.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::scratch;

/// Runs `samara sweep STUDY --out OUT --quiet --summaries-only EXTRA...`.
fn sweep(study: &Path, out: &Path, extra: &[&str]) -> (i32, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_samara"))
        .arg("sweep")
        .arg(study)
        .arg("--out")
        .arg(out)
        .args(["--quiet", "--summaries-only"])
        .args(extra)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn write(dir: &Path, name: &str, body: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, body).unwrap();
    p
}

/// A study of case 1 over trigger times `values` (0.4-s flights).
fn trigger_study(dir: &Path, name: &str, duration: &str, values: &str) -> PathBuf {
    write(
        dir,
        name,
        &format!(
            "name = \"grow\"\npreset = \"case1\"\nset = [\"run.duration_s={duration}\"]\n\
             [[sweep]]\nkey = \"actuator.t1_s\"\nvalues = {values}\n"
        ),
    )
}

/// The merged table as rows of named text cells (exactly as `summaries.csv` writes them).
fn table(out: &Path) -> Vec<HashMap<String, String>> {
    let mut r = csv::Reader::from_path(out.join("summaries.csv")).unwrap();
    let names: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            names
                .iter()
                .cloned()
                .zip(rec.iter().map(String::from))
                .collect()
        })
        .collect()
}

/// What a row's run produced: every cell from `termination` on (wall time included, so a
/// row flown again differs).
fn outcome(row: &HashMap<String, String>, names: &[String]) -> Vec<String> {
    let start = names.iter().position(|n| n == "termination").unwrap();
    names[start..].iter().map(|n| row[n].clone()).collect()
}

fn header(out: &Path) -> Vec<String> {
    let mut r = csv::Reader::from_path(out.join("summaries.csv")).unwrap();
    r.headers().unwrap().iter().map(String::from).collect()
}

fn by_value(out: &Path, key: &str) -> HashMap<String, Vec<String>> {
    let names = header(out);
    table(out)
        .iter()
        .map(|r| (r[key].clone(), outcome(r, &names)))
        .collect()
}

#[test]
fn a_sweep_extended_by_one_value_flies_only_that_run() {
    let d = scratch("growth-extend");
    let out = d.join("out");
    let a = trigger_study(&d, "a.toml", "0.4", "[0.1, 0.2, 0.3]");
    assert_eq!(sweep(&a, &out, &[]).0, 0);
    let before = std::fs::read_to_string(out.join("summaries.csv")).unwrap();
    let old = by_value(&out, "actuator.t1_s");
    // without --resume a changed definition is refused
    let b = trigger_study(&d, "b.toml", "0.4", "[0.1, 0.2, 0.3, 0.35]");
    let (code, err) = sweep(&b, &out, &[]);
    assert_eq!(code, 2, "{err}");
    let (code, err) = sweep(&b, &out, &["--resume"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("1 runs computed, 3 already finished (3 kept from an earlier definition)"),
        "{err}"
    );
    // appended at the end: the three earlier rows keep case, run and label, so they are the
    // same lines of text, wall times included
    let after = std::fs::read_to_string(out.join("summaries.csv")).unwrap();
    let old_lines: Vec<&str> = before.lines().collect();
    let new_lines: Vec<&str> = after.lines().collect();
    assert_eq!(new_lines.len(), 5);
    assert_eq!(&new_lines[..4], &old_lines[..], "the kept rows changed");
    // the earlier definition's parts and table are kept under previous/
    let previous: Vec<PathBuf> = std::fs::read_dir(out.join("previous"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(previous.len(), 1);
    assert!(previous[0].join("parts").is_dir());
    assert_eq!(
        std::fs::read_to_string(previous[0].join("summaries.csv")).unwrap(),
        before
    );
    // a value in front moves every run: the rows follow their values, not their cases
    let c = trigger_study(&d, "c.toml", "0.4", "[0.05, 0.1, 0.2, 0.3, 0.35]");
    let (code, err) = sweep(&c, &out, &["--resume"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("1 runs computed, 4 already finished"), "{err}");
    let now = by_value(&out, "actuator.t1_s");
    for (v, o) in &old {
        assert_eq!(&now[v], o, "t1_s = {v} was flown again");
    }
    let rows = table(&out);
    let order: Vec<&str> = rows.iter().map(|r| r["actuator.t1_s"].as_str()).collect();
    assert_eq!(order, ["0.05", "0.1", "0.2", "0.3", "0.35"]);
    assert_eq!(rows[1]["run"], "run-0002");
    // the merged table carries no bookkeeping column; the parts do
    assert!(!header(&out).iter().any(|n| n == "run_fingerprint"));
    // resumed once more: nothing to do
    let (code, err) = sweep(&c, &out, &["--resume"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("0 runs computed, 5 already finished"), "{err}");
}

#[test]
fn a_changed_base_flies_every_run_again() {
    let d = scratch("growth-base");
    let out = d.join("out");
    let a = trigger_study(&d, "a.toml", "0.4", "[0.1, 0.2]");
    assert_eq!(sweep(&a, &out, &[]).0, 0);
    let b = trigger_study(&d, "b.toml", "0.5", "[0.1, 0.2]");
    let (code, err) = sweep(&b, &out, &["--resume"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("2 runs computed, 0 already finished (0 kept"),
        "{err}"
    );
    let rows = table(&out);
    assert!(rows.iter().all(|r| r["t_final_s"] == "0.5"), "{rows:?}");
}

fn monte_carlo(dir: &Path, name: &str, samples: usize, sampling: &str) -> PathBuf {
    write(
        dir,
        name,
        &format!(
            "name = \"mc\"\npreset = \"baseline\"\nset = [\"run.duration_s=0.3\", \"run.output_interval_s=0\"]\n\
             samples = {samples}\nseed = 3\nsampling = \"{sampling}\"\n\
             [[disperse]]\nkey = \"initial.theta_deg\"\ndist = \"normal\"\nmean = 0.0\nsd = 5.0\n"
        ),
    )
}

#[test]
fn a_monte_carlo_with_more_cases_flies_only_the_new_cases() {
    let d = scratch("growth-mc");
    let out = d.join("out");
    assert_eq!(
        sweep(&monte_carlo(&d, "a.toml", 6, "random"), &out, &[]).0,
        0
    );
    let before = std::fs::read_to_string(out.join("summaries.csv")).unwrap();
    let (code, err) = sweep(&monte_carlo(&d, "b.toml", 9, "random"), &out, &["--resume"]);
    assert_eq!(code, 0, "{err}");
    // random sampling: case k's draws come from (seed, k) alone
    assert!(
        err.contains("3 runs computed, 6 already finished (6 kept"),
        "{err}"
    );
    let after = std::fs::read_to_string(out.join("summaries.csv")).unwrap();
    let old: Vec<&str> = before.lines().collect();
    assert_eq!(&after.lines().collect::<Vec<_>>()[..7], &old[..]);
    assert_eq!(after.lines().count(), 10);
    // Latin hypercube strata depend on the number of cases: every draw changes
    let l = d.join("lhs");
    assert_eq!(sweep(&monte_carlo(&d, "c.toml", 4, "lhs"), &l, &[]).0, 0);
    let (code, err) = sweep(&monte_carlo(&d, "e.toml", 6, "lhs"), &l, &["--resume"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("6 runs computed, 0 already finished"), "{err}");
}

/// Four runs: two coning limits (5 deg fails in flight) by two mass fractions (0.95 is
/// refused before flying).
fn failing_study(dir: &Path) -> PathBuf {
    write(
        dir,
        "f.toml",
        "name = \"f\"\npreset = \"case1\"\nset = [\"run.duration_s=1.0\", \"actuator.t1_s=0.5\"]\n\
         [[sweep]]\nkey = \"vehicle.moving_mass_fraction\"\nvalues = [0.6, 0.95, 0.4]\n\
         [[sweep]]\nkey = \"run.max_coning_deg\"\nvalues = [89.0, 5.0]\n",
    )
}

#[test]
fn retry_failed_replaces_exactly_the_failed_rows() {
    let d = scratch("growth-retry");
    let out = d.join("out");
    let s = failing_study(&d);
    let (code, err) = sweep(&s, &out, &[]);
    assert_eq!(code, 1, "{err}");
    let before = table(&out);
    let failed: Vec<usize> = (0..before.len())
        .filter(|&i| matches!(before[i]["termination"].as_str(), "failed" | "invalid"))
        .collect();
    let flight_failures = failed
        .iter()
        .filter(|&&i| before[i]["termination"] == "failed")
        .count();
    assert!(
        flight_failures >= 1 && failed.len() > flight_failures && failed.len() < before.len(),
        "the study should mix finished, failed and invalid runs: {before:?}"
    );
    let (code, err) = sweep(&s, &out, &["--resume", "--retry-failed"]);
    assert_eq!(code, 1, "the same input fails the same way: {err}");
    assert!(
        err.contains(&format!(
            "{} runs computed, {} already finished",
            failed.len(),
            before.len() - failed.len()
        )),
        "{err}"
    );
    let after = table(&out);
    assert_eq!(after.len(), before.len());
    for (i, (a, b)) in after.iter().zip(&before).enumerate() {
        assert_eq!(a["case"], b["case"]);
        assert_eq!(a["termination"], b["termination"], "row {i}");
        if !failed.contains(&i) {
            assert_eq!(a, b, "row {i} did not fail and must be kept as it was");
        } else if b["termination"] == "failed" {
            // flown again: the same flight, another wall time
            assert_ne!(
                a["wall_time_s"], b["wall_time_s"],
                "row {i} was not flown again"
            );
            assert_eq!(a["t_final_s"], b["t_final_s"]);
        }
    }
    // a plain resume afterwards keeps everything
    let (code, err) = sweep(&s, &out, &["--resume"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("0 runs computed, 6 already finished"), "{err}");
}

#[test]
fn shards_grow_a_study_together_and_a_running_earlier_shard_stops_growth() {
    let d = scratch("growth-shards");
    let out = d.join("out");
    let a = trigger_study(&d, "a.toml", "0.4", "[0.1, 0.2, 0.3]");
    for i in 0..2 {
        let (code, err) = sweep(&a, &out, &["--shard", &format!("{i}/2")]);
        assert_eq!(code, 0, "{err}");
    }
    assert_eq!(sweep(&a, &out, &["--resume"]).0, 0);
    let old = by_value(&out, "actuator.t1_s");
    let b = trigger_study(&d, "b.toml", "0.4", "[0.15, 0.1, 0.2, 0.3]");
    {
        // a shard of the earlier definition still holds the folder: growth must wait
        let lock = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(out.join(".lock"))
            .unwrap();
        lock.lock_shared().unwrap();
        let (code, err) = sweep(&b, &out, &["--resume", "--shard", "0/2"]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("cannot grow"), "{err}");
    }
    // the four runs of the grown study: shard 0 takes cases 0 and 2, shard 1 cases 1 and 3
    let mut computed = 0;
    for i in 0..2 {
        let (code, err) = sweep(&b, &out, &["--resume", "--shard", &format!("{i}/2")]);
        assert_eq!(code, 0, "{err}");
        let n: usize = err
            .split(" runs computed")
            .next()
            .unwrap()
            .rsplit(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        computed += n;
    }
    assert_eq!(computed, 1, "only t1_s = 0.15 is new");
    let (code, err) = sweep(&b, &out, &["--resume"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("0 runs computed, 4 already finished"), "{err}");
    let now = by_value(&out, "actuator.t1_s");
    assert_eq!(now.len(), 4);
    for (v, o) in &old {
        assert_eq!(&now[v], o, "t1_s = {v} was flown again");
    }
}

/// A planform CSV of constant width `w` (w/b).
fn planform(w: f64) -> String {
    format!("r_over_R,w_over_b\n0.0,{w}\n1.0,{w}\n")
}

#[test]
fn files_named_by_set_and_sweep_values_are_read_beside_the_study_and_fingerprinted() {
    let d = scratch("growth-files");
    std::fs::write(d.join("wide.csv"), planform(0.5)).unwrap();
    std::fs::write(d.join("narrow.csv"), planform(0.4)).unwrap();
    std::fs::write(
        d.join("sounding.csv"),
        "at,vx,vy,vz\n0,0.5,0,0\n100,0.5,0,0\n",
    )
    .unwrap();
    let s = write(
        &d,
        "s.toml",
        "name = \"files\"\npreset = \"baseline\"\n\
         set = [\"run.duration_s=0.3\", \"environment.wind=[{kind=\\\"table\\\", file=\\\"sounding.csv\\\"}]\"]\n\
         [[sweep]]\nkey = \"aero.planform\"\nvalues = [\"wide.csv\", \"narrow.csv\"]\n",
    );
    for summaries_only in [false, true] {
        let out = d.join(format!("out-{summaries_only}"));
        let mut args = vec!["sweep".to_string(), s.display().to_string()];
        args.extend(["--out".into(), out.display().to_string(), "--quiet".into()]);
        if summaries_only {
            args.push("--summaries-only".into());
        }
        // run from another folder: relative paths resolve against the study file
        let run = |extra: &[&str]| {
            let o = Command::new(env!("CARGO_BIN_EXE_samara"))
                .current_dir(std::env::temp_dir())
                .args(&args)
                .args(extra)
                .output()
                .unwrap();
            (
                o.status.code().unwrap_or(-1),
                String::from_utf8_lossy(&o.stderr).into_owned(),
            )
        };
        let (code, err) = run(&[]);
        assert_eq!(code, 0, "{err}");
        let rows = table(&out);
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[1]["aero.planform"], "narrow.csv");
        // two wings, two flights: the files were read, not refused
        assert!(
            rows.iter().all(|r| r["termination"] == "end-time"),
            "{rows:?}"
        );
        assert_ne!(rows[0]["descent_rate_m_s"], rows[1]["descent_rate_m_s"]);
        // recorded by content in study.json (and each run's own files at the head of its
        // scenario.toml)
        let manifest = std::fs::read_to_string(out.join("study.json")).unwrap();
        let narrow_hash = format!("{:016x}", fnv1a(planform(0.4).as_bytes()));
        assert!(manifest.contains(&narrow_hash), "{manifest}");
        assert!(
            manifest.contains("aero.planform (sweep[0].values[1])"),
            "{manifest}"
        );
        if !summaries_only {
            let run2 = std::fs::read_to_string(out.join("runs/run-0002/scenario.toml")).unwrap();
            assert!(run2.contains(&narrow_hash), "{run2}");
            assert!(run2.contains("sounding.csv"), "{run2}");
            let run1 = std::fs::read_to_string(out.join("runs/run-0001/scenario.toml")).unwrap();
            assert!(
                !run1.contains(&narrow_hash),
                "run 1 flew the wide wing: {run1}"
            );
        }
        // an edited file between a kill and --resume is refused, naming the key and the file
        std::fs::write(d.join("narrow.csv"), planform(0.41)).unwrap();
        let (code, err) = run(&["--resume"]);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains("aero.planform (sweep[0].values[1])") && err.contains("narrow.csv"),
            "{err}"
        );
        std::fs::write(d.join("narrow.csv"), planform(0.4)).unwrap();
        let (code, err) = run(&["--resume"]);
        assert_eq!(code, 0, "restored, the study resumes: {err}");
        assert!(err.contains("0 runs computed, 2 already finished"), "{err}");
    }
    // a file that is not there fails before any run, naming the sweep value and the key
    let s = write(
        &d,
        "missing.toml",
        "name = \"m\"\npreset = \"baseline\"\n[[sweep]]\nkey = \"aero.planform\"\nvalues = [\"wide.csv\", \"gone.csv\"]\n",
    );
    let out = d.join("missing");
    let (code, err) = sweep(&s, &out, &[]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("sweep[0].values[1]")
            && err.contains("aero.planform")
            && err.contains("gone.csv"),
        "{err}"
    );
    assert!(!out.join("parts").exists());
}

/// FNV-1a 64, written out here to check the recorded hashes independently.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100000001b3)
    })
}

#[test]
fn shards_grow_a_study_with_run_folders_keeping_each_finished_run() {
    let d = scratch("growth-shard-folders");
    let out = d.join("out");
    let run = |s: &Path, extra: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_samara"))
            .arg("sweep")
            .arg(s)
            .arg("--out")
            .arg(&out)
            .arg("--quiet")
            .args(extra)
            .output()
            .unwrap();
        (
            o.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let a = trigger_study(&d, "a.toml", "0.4", "[0.1, 0.2, 0.3]");
    assert_eq!(run(&a, &[]).0, 0);
    let before: Vec<Vec<u8>> = (1..=3)
        .map(|i| std::fs::read(out.join(format!("runs/run-{i:04}/summary.json"))).unwrap())
        .collect();
    let b = trigger_study(&d, "b.toml", "0.4", "[0.1, 0.2, 0.3, 0.35]");
    let mut computed = 0;
    for i in 0..2 {
        let (code, err) = run(&b, &["--resume", "--shard", &format!("{i}/2")]);
        assert_eq!(code, 0, "{err}");
        let n: usize = err
            .split(" runs computed")
            .next()
            .unwrap()
            .rsplit(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        computed += n;
    }
    assert_eq!(computed, 1, "only t1_s = 0.35 is new");
    for (i, bytes) in (1..=3).zip(&before) {
        let now = std::fs::read(out.join(format!("runs/run-{i:04}/summary.json"))).unwrap();
        assert_eq!(&now, bytes, "run {i} was flown again");
    }
    let (code, err) = run(&b, &["--resume"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("0 runs computed, 4 already finished"), "{err}");
    assert_eq!(table(&out).len(), 4);
}

/// Rewrites every part file of `out` through `edit` (its batch), keeping the footer's study
/// fingerprint only if `stamped` (an older samara wrote none).
fn rewrite_parts(
    out: &Path,
    stamped: bool,
    edit: impl Fn(arrow_array::RecordBatch) -> arrow_array::RecordBatch,
) {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    for e in std::fs::read_dir(out.join("parts")).unwrap() {
        let p = e.unwrap().path();
        let r = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(&p).unwrap()).unwrap();
        let kv = r
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .cloned()
            .unwrap_or_default();
        let batches: Vec<_> = r.build().unwrap().map(|b| b.unwrap()).collect();
        let b = edit(arrow_select::concat::concat_batches(&batches[0].schema(), &batches).unwrap());
        let props = parquet::file::properties::WriterProperties::builder()
            .set_key_value_metadata(stamped.then_some(kv))
            .build();
        let mut buf = Vec::new();
        let mut w =
            parquet::arrow::ArrowWriter::try_new(&mut buf, b.schema(), Some(props)).unwrap();
        w.write(&b).unwrap();
        w.close().unwrap();
        std::fs::write(&p, buf).unwrap();
    }
}

/// The number in "N runs computed" of a sweep's report.
fn computed(err: &str) -> usize {
    err.split(" runs computed")
        .next()
        .unwrap()
        .rsplit(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

#[test]
fn parts_of_an_older_samara_without_fingerprints_merge_with_new_shards_and_fly_again_on_growth() {
    let d = scratch("growth-old-parts");
    let out = d.join("out");
    let a = trigger_study(&d, "a.toml", "0.4", "[0.1, 0.2, 0.3, 0.35]");
    // shard 0 ran under an older samara: its part (cases 0 and 2) has no run_fingerprint
    // column and no study fingerprint
    let (code, err) = sweep(&a, &out, &["--shard", "0/2"]);
    assert_eq!(code, 0, "{err}");
    rewrite_parts(&out, false, |b| {
        let keep: Vec<usize> = (0..b.num_columns())
            .filter(|&i| b.schema().field(i).name() != "run_fingerprint")
            .collect();
        b.project(&keep).unwrap()
    });
    // shard 1 runs now, beside it (cases 1 and 3: the parts' case ranges overlap), and the
    // table merges both
    let (code, err) = sweep(&a, &out, &["--shard", "1/2"]);
    assert_eq!(code, 0, "{err}");
    let (code, err) = sweep(&a, &out, &["--resume"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("0 runs computed, 4 already finished"), "{err}");
    let rows = table(&out);
    let cases: Vec<&str> = rows.iter().map(|r| r["case"].as_str()).collect();
    assert_eq!(cases, ["0", "1", "2", "3"]);
    assert!(!header(&out).iter().any(|n| n == "run_fingerprint"));
    let old = by_value(&out, "actuator.t1_s");
    // grown with a value in front (every case renumbered): the rows without fingerprints
    // cannot be matched to a run, so t1_s = 0.1 and 0.3 fly again with the new 0.05; the
    // stamped rows of shard 1 are kept
    let b = trigger_study(&d, "b.toml", "0.4", "[0.05, 0.1, 0.2, 0.3, 0.35]");
    let (code, err) = sweep(&b, &out, &["--resume"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("3 runs computed, 2 already finished (2 kept"),
        "{err}"
    );
    let rows = table(&out);
    let order: Vec<&str> = rows.iter().map(|r| r["actuator.t1_s"].as_str()).collect();
    assert_eq!(order, ["0.05", "0.1", "0.2", "0.3", "0.35"]);
    let now = by_value(&out, "actuator.t1_s");
    for v in ["0.2", "0.35"] {
        assert_eq!(now[v], old[v], "t1_s = {v} was flown again");
    }
    for v in ["0.1", "0.3"] {
        assert_ne!(now[v], old[v], "t1_s = {v} was not flown again");
    }
    // the older part moved aside with its definition
    let moved = std::fs::read_dir(out.join("previous"))
        .unwrap()
        .map(|g| g.unwrap().path().join("parts/part-000000000000.parquet"))
        .filter(|p| p.exists())
        .count();
    assert_eq!(moved, 1, "the older part is under previous/");
}

#[test]
fn a_part_of_other_columns_is_refused_naming_it() {
    let d = scratch("growth-other-columns");
    let out = d.join("out");
    let a = trigger_study(&d, "a.toml", "0.4", "[0.1, 0.2]");
    assert_eq!(sweep(&a, &out, &["--shard", "0/2"]).0, 0);
    // a part of a samara whose table had no glide ratio
    rewrite_parts(&out, true, |b| {
        let keep: Vec<usize> = (0..b.num_columns())
            .filter(|&i| b.schema().field(i).name() != "glide_ratio")
            .collect();
        b.project(&keep).unwrap()
    });
    let (code, err) = sweep(&a, &out, &["--shard", "1/2"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("cannot merge")
            && err.contains("part-000000000000.parquet")
            && err.contains("glide_ratio"),
        "{err}"
    );
}

#[test]
fn an_empty_termination_counts_as_refused_for_resume_growth_and_retries() {
    use arrow_array::{Array, StringArray};
    let d = scratch("growth-empty-termination");
    let out = d.join("out");
    let a = trigger_study(&d, "a.toml", "0.4", "[0.1, 0.2, 0.3]");
    assert_eq!(sweep(&a, &out, &[]).0, 0);
    // case 1's termination cell null, case 2's empty
    rewrite_parts(&out, true, |b| {
        let i = b.schema().index_of("termination").unwrap();
        let mut fields: Vec<_> = b
            .schema()
            .fields()
            .iter()
            .map(|f| f.as_ref().clone())
            .collect();
        fields[i] = fields[i].clone().with_nullable(true);
        let mut cols = b.columns().to_vec();
        cols[i] = std::sync::Arc::new(StringArray::from(vec![Some("end-time"), None, Some("")]));
        assert_eq!(cols[i].null_count(), 1);
        arrow_array::RecordBatch::try_new(
            std::sync::Arc::new(arrow_schema::Schema::new(fields)),
            cols,
        )
        .unwrap()
    });
    // resumed: both count as refused runs (exit 1), none is flown
    let (code, err) = sweep(&a, &out, &["--resume"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("0 runs computed, 3 already finished"), "{err}");
    assert!(err.contains("2 failed (2 invalid"), "{err}");
    // grown by a value: the earlier rows are taken as they are, so the two still count
    let b = trigger_study(&d, "b.toml", "0.4", "[0.1, 0.2, 0.3, 0.35]");
    let (code, err) = sweep(&b, &out, &["--resume"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("1 runs computed, 3 already finished (3 kept"),
        "{err}"
    );
    assert!(err.contains("2 failed (2 invalid"), "{err}");
    // and --retry-failed flies exactly those two again
    let (code, err) = sweep(&b, &out, &["--resume", "--retry-failed"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(computed(&err), 2, "{err}");
    let rows = table(&out);
    assert!(
        rows.iter().all(|r| r["termination"] == "end-time"),
        "{rows:?}"
    );
}
