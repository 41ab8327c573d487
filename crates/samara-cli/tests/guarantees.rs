//! The output guarantees through the binary: bounded output, flat memory, exclusive study
//! folders, temporary files cleaned, the first I/O error stops a study, exit codes,
//! --retry-failed, lazy studies of 10^6 runs and self-describing summary tables.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

mod common;
use common::scratch;

fn samara() -> Command {
    Command::new(env!("CARGO_BIN_EXE_samara"))
}

fn status(c: &mut Command) -> (i32, String) {
    let o = c.output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn write_study(dir: &Path, body: &str) -> PathBuf {
    let p = dir.join("study.toml");
    std::fs::write(&p, body).unwrap();
    p
}

fn sweep(study: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = samara();
    c.arg("sweep")
        .arg(study)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .args(extra);
    c
}

/// Peak resident memory (VmHWM, kB) of a child, read from /proc just before it exits: the
/// child is polled until it is a zombie-to-be (its status file gone is too late, so the
/// last value read while it ran is kept).
fn peak_kb(mut c: Command) -> (u64, i32) {
    let mut child = c
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let path = format!("/proc/{}/status", child.id());
    let mut peak = 0;
    loop {
        if let Ok(text) = std::fs::read_to_string(&path) {
            if let Some(kb) = text
                .lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<u64>().ok())
            {
                peak = peak.max(kb);
            }
        }
        if let Some(s) = child.try_wait().unwrap() {
            return (peak, s.code().unwrap_or(-1));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_long_fine_output_streams_to_disk_in_flat_memory() {
    let d = scratch("guar-flat");
    // the full thesis model (15 columns): the 3600-s files take about 1.1 GB, removed at once
    let flight = |duration: &str, out: &str| {
        let mut c = samara();
        c.args(["run", "--preset", "baseline", "--force", "--out"])
            .arg(d.join(out))
            .args(["--set", &format!("run.duration_s={duration}")])
            .args([
                "--set",
                "integrator.rtol=1e-6",
                "--set",
                "integrator.atol=1e-6",
            ])
            // glibc's allocator pinned: with its default sliding mmap threshold and one arena
            // per writer thread, the peak of freed-but-kept memory depends on how the writer
            // threads are scheduled (a 60-s flight read 12.4 to 15 MB), which is allocator
            // slack, not data; pinned, the peaks measure what is held
            .env("MALLOC_MMAP_THRESHOLD_", "65536")
            .env("MALLOC_ARENA_MAX", "1")
            .env("SAMARA_NO_FSYNC", "1");
        c
    };
    // the short flight's peak is the noisy side (it ends before the writer threads' queues
    // settle): its largest of three runs is the reference
    let mut short = 0;
    for _ in 0..3 {
        let (kb, code) = peak_kb(flight("60", "short"));
        assert_eq!(code, 0);
        short = short.max(kb);
    }
    let (long, code) = peak_kb(flight("3600", "long"));
    assert_eq!(code, 0);
    let csv = d.join("long/trajectory.csv");
    let rows = {
        use std::io::Read;
        let mut f = std::fs::File::open(&csv).unwrap();
        let (mut buf, mut n) = (vec![0u8; 1 << 20], 0usize);
        loop {
            let k = f.read(&mut buf).unwrap();
            if k == 0 {
                break n;
            }
            n += buf[..k].iter().filter(|&&b| b == b'\n').count();
        }
    };
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("long/summary.json")).unwrap())
            .unwrap();
    let _ = std::fs::remove_dir_all(&d);
    assert_eq!(rows, 1 + 3_600_001, "every sample written");
    // held in memory, 3.6 M samples would be 430 MB; streamed, and with the flight summary's
    // marks bounded (256 KiB whatever the steps), the peak stays that of 60 s
    let steps = summary["steps"].as_u64().unwrap();
    assert!(
        steps > 100_000,
        "{steps} steps: too few for the marks' bound to matter"
    );
    assert!(
        (long as f64) < 1.10 * short as f64,
        "peak RSS {long} kB for 3600 s against {short} kB for 60 s ({steps} steps)"
    );
}

#[test]
fn an_output_beyond_the_limit_is_refused_before_integrating() {
    let d = scratch("guar-limit");
    let (code, err) = status(
        samara()
            .args([
                "run",
                "--preset",
                "baseline",
                "--set",
                "run.output_interval_s=1e-9",
            ])
            .arg("--out")
            .arg(d.join("o")),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("run.output_interval_s")
            && (err.contains("1e-9") || err.contains("0.000000001"))
            && err.contains("run.max_output_samples"),
        "{err}"
    );
    assert!(!d.join("o/trajectory.csv").exists());
    // raising the limit lets it through
    let (code, err) = status(
        samara()
            .args([
                "run",
                "--preset",
                "baseline",
                "--set",
                "run.duration_s=0.01",
            ])
            .args(["--set", "run.output_interval_s=1e-6"])
            .args(["--set", "run.max_output_samples=20000"])
            .arg("--out")
            .arg(d.join("o")),
    );
    assert_eq!(code, 0, "{err}");
    let n = std::fs::read_to_string(d.join("o/trajectory.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(n, 1 + 10_001);
}

#[test]
fn a_study_of_a_million_runs_starts_at_once_in_little_memory() {
    let d = scratch("guar-million");
    let values: Vec<String> = (0..1000)
        .map(|i| format!("{:.4}", 1.0 + 1e-4 * i as f64))
        .collect();
    let s = write_study(
        &d,
        &format!(
            "name = \"m\"\npreset = \"case1\"\nset = [\"run.duration_s=0.01\", \"run.output_interval_s=0\"]\n\
             [[sweep]]\nkey = \"actuator.t1_s\"\nvalues = [{v}]\n[[sweep]]\nkey = \"actuator.r_ub_m\"\nvalues = [{r}]\n",
            v = values.join(", "),
            r = (1..=1000).map(|i| format!("{:.6}", 1e-5 * i as f64)).collect::<Vec<_>>().join(", ")
        ),
    );
    let out = d.join("out");
    let mut child = sweep(&s, &out, &[])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // the first run's files appear while the study is young: nothing was expanded first
    let first = out.join("runs/run-0001/summary.json");
    let mut peak = 0u64;
    for _ in 0..6000 {
        if first.exists() {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(first.exists(), "run 1 never finished");
    if let Ok(text) = std::fs::read_to_string(format!("/proc/{}/status", child.id())) {
        peak = text
            .lines()
            .find(|l| l.starts_with("VmHWM:"))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|v| v.parse().ok())
            .unwrap_or(0);
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let done = std::fs::read_dir(out.join("runs")).unwrap().count();
    assert!(done < 100_000, "{done} runs before the check: not a start");
    // 10^6 expanded specs took 1.8 GB; the definition is a few kB
    assert!(peak > 0 && peak < 100_000, "peak RSS {peak} kB");
    let manifest = std::fs::read_to_string(out.join("study.json")).unwrap();
    assert!(manifest.len() < 200_000, "study.json holds the expansion");
    assert!(manifest.contains("\"cases\": 1000000"));
    // an absurd study is refused at once, naming the sizes
    let s = write_study(
        &d,
        &format!(
            "name = \"huge\"\npreset = \"case1\"\n{}",
            (0..4)
                .map(|_| format!(
                    "[[sweep]]\nkey = \"actuator.t1_s\"\nvalues = [{}]\n",
                    values.join(", ")
                ))
                .collect::<String>()
        ),
    );
    let (code, err) = status(&mut sweep(&s, &d.join("huge"), &[]));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("1000 x 1000 x 1000 x 1000"), "{err}");
}

const SMALL: &str = "name = \"g\"\npreset = \"case1\"\nset = [\"run.duration_s=0.5\", \"run.output_interval_s=0.01\", \"actuator.t1_s=0.2\"]\n\
                     [[sweep]]\nkey = \"vehicle.moving_mass_fraction\"\nvalues = [0.6, 0.95, 0.4, 0.3]\n";

#[test]
fn a_second_study_into_a_folder_in_use_is_refused() {
    let d = scratch("guar-lock");
    let long = write_study(
        &d,
        "name = \"long\"\npreset = \"case1\"\nset = [\"run.duration_s=2000\", \"run.output_interval_s=0\", \"integrator.rtol=1e-12\"]\n\
         [[sweep]]\nkey = \"vehicle.moving_mass_fraction\"\nvalues = [0.6, 0.5, 0.4]\n",
    );
    let out = d.join("out");
    let mut first = sweep(&long, &out, &[])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    for _ in 0..500 {
        if out.join("study.json").exists() {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let other = d.join("other");
    std::fs::create_dir_all(&other).unwrap();
    let other = write_study(&other, SMALL);
    let (code, err) = status(&mut sweep(&other, &out, &["--resume"]));
    first.kill().unwrap();
    first.wait().unwrap();
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("in use"), "{err}");
    assert!(
        !out.join("runs/run-0001/summary.json").exists() || {
            let v = std::fs::read_to_string(out.join("runs/run-0001/summary.json")).unwrap();
            !v.contains("0.95")
        }
    );
}

#[test]
fn failures_set_the_exit_code_and_retry_failed_reruns_them() {
    let d = scratch("guar-retry");
    let s = write_study(&d, SMALL);
    let out = d.join("out");
    // 0.95 is an invalid mass fraction: one run of four fails, exit 1
    let (code, err) = status(&mut sweep(&s, &out, &[]));
    assert_eq!(code, 1, "{err}");
    let invalid = out.join("runs/run-0002/summary.json");
    let before = std::fs::read(&invalid).unwrap();
    let (code, err) = status(&mut sweep(&s, &out, &["--resume"]));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("0 runs computed, 4 already finished"), "{err}");
    let (code, err) = status(&mut sweep(&s, &out, &["--resume", "--retry-failed"]));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("1 runs computed, 3 already finished"), "{err}");
    assert!(
        std::fs::read(&invalid).unwrap() == before,
        "same input, same record"
    );
    let (code, err) = status(&mut sweep(&s, &out, &["--retry-failed"]));
    assert_eq!(code, 2, "--retry-failed without --resume: {err}");
    // every run invalid: exit 2
    let bad = d.join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    let s = write_study(
        &bad,
        "name = \"b\"\npreset = \"case1\"\n[[sweep]]\nkey = \"vehicle.moving_mass_fraction\"\nvalues = [0.9, 0.95]\n",
    );
    let (code, err) = status(&mut sweep(&s, &bad.join("out"), &[]));
    assert_eq!(code, 2, "{err}");
    // a key that is no scenario key fails before any run
    let s = write_study(
        &bad,
        "name = \"k\"\npreset = \"case1\"\n[[sweep]]\nkey = \"actuator.t1\"\nvalues = [1.0]\n",
    );
    let (code, err) = status(&mut sweep(&s, &bad.join("k"), &[]));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("actuator") && err.contains("t1"), "{err}");
    assert!(!bad.join("k/runs").exists());
}

#[test]
fn a_resumed_summaries_only_study_still_reports_its_earlier_failures() {
    let d = scratch("guar-resume-failed");
    let s = write_study(&d, SMALL);
    let out = d.join("out");
    // one case of four is invalid: exit 1, and a resume that computes nothing says so again
    let (code, err) = status(&mut sweep(&s, &out, &["--summaries-only"]));
    assert_eq!(code, 1, "{err}");
    let (code, err) = status(&mut sweep(&s, &out, &["--summaries-only", "--resume"]));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("0 runs computed, 4 already finished"), "{err}");
    assert!(err.contains("1 failed (1 invalid"), "{err}");
    // an all-invalid study stays exit 2 when resumed
    let bad = d.join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    let s = write_study(
        &bad,
        "name = \"b\"\npreset = \"case1\"\n[[sweep]]\nkey = \"vehicle.moving_mass_fraction\"\nvalues = [0.9, 0.95]\n",
    );
    let o = bad.join("out");
    assert_eq!(status(&mut sweep(&s, &o, &["--summaries-only"])).0, 2);
    let (code, err) = status(&mut sweep(&s, &o, &["--summaries-only", "--resume"]));
    assert_eq!(code, 2, "{err}");
}

#[test]
fn stale_temporary_files_go_on_resume_and_an_io_error_stops_the_study() {
    let d = scratch("guar-temps");
    let s = write_study(&d, SMALL);
    let out = d.join("out");
    assert_eq!(status(&mut sweep(&s, &out, &[])).0, 1);
    let stale = out.join("runs/run-0003/.trajectory.csv.99999.tmp");
    std::fs::write(&stale, "partial").unwrap();
    let stale_top = out.join(".summaries.parquet.99999.tmp");
    std::fs::write(&stale_top, "partial").unwrap();
    assert_eq!(status(&mut sweep(&s, &out, &["--resume"])).0, 1);
    assert!(
        !stale.exists() && !stale_top.exists(),
        "stale temporaries were kept"
    );

    // a run folder that cannot be made (a file in its place) stops the study at once
    let many = d.join("many");
    std::fs::create_dir_all(&many).unwrap();
    let values: Vec<String> = (0..60)
        .map(|i| format!("{:.3}", 0.1 + 0.005 * i as f64))
        .collect();
    let s = write_study(
        &many,
        &format!(
            "name = \"io\"\npreset = \"case1\"\nset = [\"run.duration_s=0.2\"]\n[[sweep]]\nkey = \"vehicle.moving_mass_fraction\"\nvalues = [{}]\n",
            values.join(", ")
        ),
    );
    let out = many.join("out");
    // the folder is the study's (its last run flown as a shard; a folder with files but no
    // study.json is refused), then a file takes run 1's place
    assert_eq!(status(&mut sweep(&s, &out, &["--shard", "59/60"])).0, 0);
    std::fs::write(out.join("runs/run-0001"), "not a folder").unwrap();
    let (code, err) = status(&mut sweep(&s, &out, &["--resume"]));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("stopped at the first error"), "{err}");
    let finished = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().join("summary.json").exists())
        .count();
    assert!(
        finished < 30,
        "{finished} of 60 runs computed after the error"
    );
    let temps = walk_temps(&out);
    assert!(temps.is_empty(), "failed writes left {temps:?}");
}

fn walk_temps(dir: &Path) -> Vec<PathBuf> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            v.extend(walk_temps(&p));
        } else if p.file_name().unwrap().to_str().unwrap().ends_with(".tmp") {
            v.push(p);
        }
    }
    v
}

#[test]
fn the_summaries_table_describes_itself() {
    let d = scratch("guar-describe");
    let s = write_study(&d, SMALL);
    let out = d.join("out");
    assert_eq!(status(&mut sweep(&s, &out, &[])).0, 1);
    let f = std::fs::File::open(out.join("summaries.parquet")).unwrap();
    let b = ParquetRecordBatchReaderBuilder::try_new(f).unwrap();
    // provenance on the Arrow schema (what pyarrow's schema.metadata and pandas show)
    let schema = b.schema().clone();
    let meta = schema.metadata();
    assert_eq!(
        meta.get("samara.version").map(String::as_str),
        Some(env!("CARGO_PKG_VERSION"))
    );
    assert!(meta
        .get("samara.definition")
        .unwrap()
        .contains("moving_mass_fraction"));
    assert!(meta.get("samara.scenario").unwrap().contains("[vehicle]"));
    assert!(meta.contains_key("samara.commit") && meta.contains_key("samara.fingerprint"));
    // ... and in the file's key-value metadata
    let kv = b.metadata().file_metadata().key_value_metadata().unwrap();
    assert!(kv.iter().any(|k| k.key == "samara.fingerprint"));
    for name in [
        "case",
        "run",
        "label",
        "vehicle.moving_mass_fraction",
        "termination",
        "event",
        "error",
        "t_final_s",
        "mean_rotation_rate_rev_s",
        "descent_rate_m_s",
        "rhs_evaluations",
    ] {
        assert!(schema.field_with_name(name).is_ok(), "no column {name}");
    }
    for f in schema.fields() {
        assert!(
            f.metadata().contains_key("unit"),
            "{} has no unit",
            f.name()
        );
    }
    let unit = |n: &str| schema.field_with_name(n).unwrap().metadata()["unit"].clone();
    assert_eq!(unit("t_final_s"), "s");
    assert_eq!(unit("mean_rotation_rate_rev_s"), "rev/s");
    assert_eq!(unit("vehicle.moving_mass_fraction"), "1");
    let t = b.build().unwrap().next().unwrap().unwrap();
    let col = |n: &str| t.column_by_name(n).unwrap().clone();
    let term = col("termination");
    let term = term
        .as_any()
        .downcast_ref::<arrow_array::StringArray>()
        .unwrap();
    assert_eq!(term.value(1), "invalid");
    let err = col("error");
    let err = err
        .as_any()
        .downcast_ref::<arrow_array::StringArray>()
        .unwrap();
    assert!(err.value(1).contains("moving_mass_fraction"));
    let v = col("vehicle.moving_mass_fraction");
    let v = v
        .as_any()
        .downcast_ref::<arrow_array::Float64Array>()
        .unwrap();
    assert_eq!(v.values().to_vec(), vec![0.6, 0.95, 0.4, 0.3]);
}

#[test]
fn input_files_are_known_by_content_and_an_edit_stops_a_resume() {
    let d = scratch("guar-inputs");
    std::fs::create_dir_all(d.join("wings")).unwrap();
    std::fs::write(
        d.join("wings/wing.csv"),
        "r_over_R,w_over_b\n0.0,0.5\n0.5,0.7\n1.0,0.4\n",
    )
    .unwrap();
    // the planform path is relative to the scenario file, which is relative to the study
    std::fs::write(
        d.join("wings/base.toml"),
        "preset = \"case1\"\n[aero]\nplanform = \"wing.csv\"\n[run]\nduration_s = 0.3\noutput_interval_s = 0.01\n",
    )
    .unwrap();
    let s = write_study(
        &d,
        "name = \"w\"\nscenario = \"wings/base.toml\"\n[[sweep]]\nkey = \"vehicle.moving_mass_fraction\"\nvalues = [0.6, 0.5]\n",
    );
    let out = d.join("out");
    // run from another folder: nothing resolves against the current directory
    let elsewhere = std::env::temp_dir();
    let (code, err) = status(sweep(&s, &out, &[]).current_dir(&elsewhere));
    assert_eq!(code, 0, "{err}");
    let toml = std::fs::read_to_string(out.join("runs/run-0001/scenario.toml")).unwrap();
    assert!(
        toml.contains("aero.planform was read from") && toml.contains("wing.csv"),
        "{toml}"
    );
    let f = std::fs::File::open(out.join("runs/run-0001/trajectory.parquet")).unwrap();
    let b = ParquetRecordBatchReaderBuilder::try_new(f).unwrap();
    let inputs = b.schema().metadata().get("samara.inputs").cloned().unwrap();
    assert!(
        inputs.contains("aero.planform") && inputs.contains("fnv1a"),
        "{inputs}"
    );
    // the wing is edited between a kill and the resume: refused, naming the file
    std::fs::remove_file(out.join("runs/run-0002/summary.json")).unwrap();
    std::fs::write(
        d.join("wings/wing.csv"),
        "r_over_R,w_over_b\n0.0,0.5\n0.5,0.8\n1.0,0.4\n",
    )
    .unwrap();
    let (code, err) = status(&mut sweep(&s, &out, &["--resume"]));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("aero.planform") && err.contains("wing.csv") && err.contains("changed"),
        "{err}"
    );
    assert!(!out.join("runs/run-0002/summary.json").exists());
}
