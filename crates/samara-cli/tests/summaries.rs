//! Summaries-only studies through the binary: one typed table, and a study killed with
//! SIGKILL at random moments and resumed gives exactly the table of an uninterrupted run.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use arrow_array::{Array, Float64Array, RecordBatch, StringArray, UInt64Array};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

mod common;
use common::scratch;

fn study(dir: &Path, n: usize) -> PathBuf {
    study_with(dir, n, "")
}

fn study_with(dir: &Path, n: usize, extra: &str) -> PathBuf {
    let p = dir.join("study.toml");
    let values: Vec<String> = (0..n)
        .map(|i| format!("{:.4}", 0.5 + 0.0005 * i as f64))
        .collect();
    std::fs::write(
        &p,
        format!(
            "name = \"s\"\npreset = \"case2\"\nset = [\"run.duration_s=3.0\", \"initial.z_m=2.0\", \"run.ground_altitude_m=0\"{extra}]\n\
             [[sweep]]\nkey = \"actuator.t1_s\"\nvalues = [{}]\n",
            values.join(", ")
        ),
    )
    .unwrap();
    p
}

fn sweep(study: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_samara"));
    c.arg("sweep")
        .arg(study)
        .arg("--out")
        .arg(out)
        .args(["--quiet", "--summaries-only"])
        .args(extra);
    c
}

fn table(out: &Path) -> RecordBatch {
    let f = std::fs::File::open(out.join("summaries.parquet")).unwrap();
    let r = ParquetRecordBatchReaderBuilder::try_new(f)
        .unwrap()
        .build()
        .unwrap();
    let batches: Vec<RecordBatch> = r.map(|b| b.unwrap()).collect();
    arrow_select::concat::concat_batches(&batches[0].schema(), &batches).unwrap()
}

/// The table without the wall-time column (the only thing that differs between runs).
fn comparable(b: &RecordBatch) -> RecordBatch {
    let keep: Vec<usize> = (0..b.num_columns())
        .filter(|&i| b.schema().field(i).name() != "wall_time_s")
        .collect();
    b.project(&keep).unwrap()
}

#[test]
fn a_summaries_only_study_is_one_typed_table_with_impacts() {
    let d = scratch("sum-typed");
    let s = study(&d, 6);
    let out = d.join("out");
    assert!(sweep(&s, &out, &[]).status().unwrap().success());
    assert!(
        !out.join("runs").exists(),
        "summaries-only writes no run folders"
    );
    let t = table(&out);
    assert_eq!(t.num_rows(), 6);
    let case = t
        .column_by_name("case")
        .unwrap()
        .as_any()
        .downcast_ref::<UInt64Array>()
        .unwrap();
    assert_eq!(case.values().to_vec(), vec![0, 1, 2, 3, 4, 5]);
    let t1 = t
        .column_by_name("actuator.t1_s")
        .unwrap()
        .as_any()
        .downcast_ref::<Float64Array>()
        .unwrap();
    assert!((t1.value(2) - 0.501).abs() < 1e-12);
    let term = t
        .column_by_name("termination")
        .unwrap()
        .as_any()
        .downcast_ref::<StringArray>()
        .unwrap();
    assert!((0..6).all(|i| term.value(i) == "event"));
    let ix = t
        .column_by_name("impact_t_s")
        .unwrap()
        .as_any()
        .downcast_ref::<Float64Array>()
        .unwrap();
    assert!((0..6).all(|i| !ix.is_null(i) && ix.value(i) > 1.0 && ix.value(i) < 3.0));
    let unit = t
        .schema()
        .field_with_name("impact_x_m")
        .unwrap()
        .metadata()
        .get("unit")
        .cloned();
    assert_eq!(unit.as_deref(), Some("m"));
}

#[test]
fn a_study_killed_at_random_and_resumed_loses_and_repeats_nothing() {
    let d = scratch("sum-kill");
    // six chunks of 512 cases (a part each), short enough runs that kills land between parts
    let s = study(&d, 3000);
    let clean = d.join("clean");
    let started = std::time::Instant::now();
    assert!(sweep(&s, &clean, &[]).status().unwrap().success());
    // kill moments are scaled by the time a whole study takes on this machine now
    let whole = started.elapsed().as_millis() as u64;
    let want = comparable(&table(&clean));
    assert_eq!(want.num_rows(), 3000);

    let out = d.join("killed");
    // deterministic "random" moments, spread over the run
    let mut state: u64 = 0x9e3779b97f4a7c15;
    let mut kills = 0;
    let mut mid_study = 0; // kills that left some parts but not the whole table
    for round in 0..40 {
        let mut c = sweep(&s, &out, if round == 0 { &[] } else { &["--resume"] });
        let mut child = c.spawn().unwrap();
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        // wait for the next part (progress, whatever the machine's load), then kill at a
        // random moment within about a chunk's time: between parts or inside one
        let parts_now = || std::fs::read_dir(out.join("parts")).map_or(0, |d| d.count());
        let before = parts_now();
        while parts_now() <= before && child.try_wait().unwrap().is_none() {
            std::thread::sleep(Duration::from_millis(5));
        }
        std::thread::sleep(Duration::from_millis(state % (whole / 6).max(1)));
        match child.try_wait().unwrap() {
            Some(status) => {
                assert!(status.success());
                break;
            }
            None => {
                child.kill().unwrap(); // SIGKILL
                child.wait().unwrap();
                kills += 1;
                let parts = std::fs::read_dir(out.join("parts")).map_or(0, |d| d.count());
                if parts > 0 && !out.join("summaries.parquet").exists() {
                    mid_study += 1;
                }
            }
        }
    }
    // finish whatever is left
    assert!(sweep(&s, &out, &["--resume"]).status().unwrap().success());
    assert!(
        mid_study >= 2,
        "only {mid_study} of {kills} kills landed mid-study"
    );
    let got = comparable(&table(&out));
    assert_eq!(got, want, "after {kills} kills");
}

#[test]
fn a_study_with_run_folders_has_the_summaries_only_table_with_the_same_metrics() {
    let d = scratch("sum-both");
    // 10-ms samples in the run folders; the summaries-only study keeps none
    let s = study_with(&d, 4, ", \"run.output_interval_s=0.01\"");
    let (lean, full) = (d.join("lean"), d.join("full"));
    assert!(sweep(&s, &lean, &[]).status().unwrap().success());
    let mut c = Command::new(env!("CARGO_BIN_EXE_samara"));
    c.arg("sweep")
        .arg(&s)
        .arg("--out")
        .arg(&full)
        .arg("--quiet");
    assert!(c.status().unwrap().success());
    assert!(full.join("runs/run-0001/trajectory.csv").is_file());
    let (a, b) = (table(&lean), table(&full));
    let names = |t: &RecordBatch| -> Vec<String> {
        t.schema()
            .fields()
            .iter()
            .map(|f| f.name().clone())
            .collect()
    };
    assert_eq!(
        names(&a),
        names(&b),
        "the two kinds of study have one table"
    );
    for f in a.schema().fields() {
        assert_eq!(
            Some(f.as_ref()),
            b.schema().field_with_name(f.name()).ok(),
            "type or unit of {}",
            f.name()
        );
    }
    for n in [
        "impact_t_s",
        "glide_ratio",
        "lateral_direction_deg",
        "final_z_m",
    ] {
        assert!(names(&a).iter().any(|x| x == n), "no column {n}");
    }
    // every column equal but the measured wall time, the step and evaluation counts (the run
    // folders' samples cost dense-output evaluations; the summaries-only study flies in SIMD
    // lanes, see docs/lanes.md): text and counts bit for bit, metrics within the lanes'
    // stated agreement with the scalar path (1e-7 of max(|value|, 1e-3))
    for (i, f) in a.schema().fields().iter().enumerate() {
        if ["wall_time_s", "rhs_evaluations", "steps"].contains(&f.name().as_str()) {
            continue;
        }
        let (x, y) = (a.column(i), b.column(i));
        match (
            x.as_any().downcast_ref::<Float64Array>(),
            y.as_any().downcast_ref::<Float64Array>(),
        ) {
            (Some(x), Some(y)) => {
                assert_eq!(x.nulls(), y.nulls(), "nulls of {}", f.name());
                for (p, q) in x.iter().zip(y.iter()) {
                    if let (Some(p), Some(q)) = (p, q) {
                        let scale = p.abs().max(1e-3);
                        assert!(
                            (p - q).abs() <= 1e-7 * scale,
                            "column {}: {p} against {q}",
                            f.name()
                        );
                    }
                }
            }
            _ => assert_eq!(x.to_data(), y.to_data(), "column {}", f.name()),
        }
    }
    let col = |t: &RecordBatch, n: &str| {
        t.column_by_name(n)
            .unwrap()
            .as_any()
            .downcast_ref::<UInt64Array>()
            .unwrap()
            .values()
            .to_vec()
    };
    let (ea, eb) = (col(&a, "rhs_evaluations"), col(&b, "rhs_evaluations"));
    assert!(ea.iter().zip(&eb).all(|(x, y)| x < y), "{ea:?} {eb:?}");
    // and each run's summary.json holds its table's numbers under the same names
    let doc: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(full.join("runs/run-0002/summary.json")).unwrap(),
    )
    .unwrap();
    for n in [
        "impact_x_m",
        "mean_coning_angle_deg",
        "descent_rate_m_s",
        "glide_ratio",
    ] {
        let v = b
            .column_by_name(n)
            .unwrap()
            .as_any()
            .downcast_ref::<Float64Array>()
            .unwrap()
            .value(1);
        assert_eq!(doc[n].as_f64(), Some(v), "{n}");
    }
}
