//! Tests of a flight's files: the full-output interval, an earlier run replaced or put back,
//! and both trajectory files holding every sample bit for bit.

use std::fs;

use arrow_array::{Array, Float64Array};
use samara::scenario::Scenario;

use super::names::{RUN_FILES, SCENARIO_TOML, SUMMARY_JSON};
use super::trajectory::BATCH_ROWS;
use super::{fly, fly_with, full_output, FlyOptions};
use crate::output::replaced_path;

#[test]
fn full_output_is_the_default_interval_within_the_sample_limit() {
    let off = |sets: &[&str]| {
        Scenario::preset("baseline")
            .unwrap()
            .with_overrides(&[&["run.output_interval_s=0"], sets].concat())
            .unwrap()
    };
    let mut s = off(&[]);
    assert_eq!(full_output(&mut s), Some(0.001));
    assert_eq!(s.run.output_interval_s, 0.001);
    // a long flight under a small limit: the finest interval the limit allows
    let mut s = off(&["run.duration_s=100", "run.max_output_samples=1002"]);
    assert_eq!(full_output(&mut s), Some(0.1));
    s.validate().unwrap();
    let mut s = off(&["run.duration_s=1", "run.max_output_samples=3"]);
    assert_eq!(full_output(&mut s), Some(1.0));
    s.validate().unwrap();
    // no room for more than the first and last state, or the output already on
    let mut s = off(&["run.max_output_samples=2"]);
    assert_eq!(full_output(&mut s), None);
    assert_eq!(s.run.output_interval_s, 0.0);
    let mut s = Scenario::preset("baseline")
        .unwrap()
        .with_overrides(&["run.output_interval_s=0.01"])
        .unwrap();
    assert_eq!(full_output(&mut s), None);
    assert_eq!(s.run.output_interval_s, 0.01);
}

/// Case 1 flown for `secs` seconds.
fn case1_for(secs: &str) -> Scenario {
    Scenario::preset("case1")
        .unwrap()
        .with_overrides(&[&format!("run.duration_s={secs}")])
        .unwrap()
}

/// A new scratch folder (named after `tag`) holding a finished 1-s Case 1 run.
fn folder_with_a_run(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("samara-fly-{tag}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fly(&dir, &case1_for("1"), &[], &[], &[]).unwrap().unwrap();
    dir
}

#[test]
fn a_run_without_a_trajectory_over_one_with_it_leaves_no_old_trajectory() {
    let dir = folder_with_a_run("notraj");
    for name in RUN_FILES {
        assert!(dir.join(name).is_file(), "{name} written");
    }
    for writer_threads in [true, false] {
        let opts = FlyOptions {
            trajectory: false,
            writer_threads,
        };
        let flown = fly_with(&dir, &case1_for("0.5"), &[], &[], &[], opts)
            .unwrap()
            .unwrap();
        assert_eq!(flown.samples, 0);
        let mut left: Vec<String> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        assert_eq!(
            left,
            [SCENARIO_TOML, SUMMARY_JSON],
            "threads {writer_threads}"
        );
        let summary = fs::read_to_string(dir.join(SUMMARY_JSON)).unwrap();
        assert!(summary.contains("\"t_final_s\": 0.5"), "{summary}");
    }
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn a_failure_while_the_earlier_run_is_moved_aside_puts_it_back() {
    let dir = folder_with_a_run("back");
    let before: Vec<Vec<u8>> = RUN_FILES
        .iter()
        .map(|n| fs::read(dir.join(n)).unwrap())
        .collect();
    // a folder holds scenario.toml's name aside: summary.json and the trajectory files
    // are moved aside, then scenario.toml cannot be
    let blocker = replaced_path(&dir.join(SCENARIO_TOML));
    fs::create_dir_all(blocker.join("x")).unwrap();
    for writer_threads in [true, false] {
        let opts = FlyOptions {
            trajectory: true,
            writer_threads,
        };
        let e = fly_with(&dir, &case1_for("0.5"), &[], &[], &[], opts).unwrap_err();
        let text = format!("{e:#}");
        assert!(
            text.starts_with(&format!(
                "no new run in {} (the earlier run there is kept): moving aside",
                dir.display()
            )),
            "{text}"
        );
        for (n, bytes) in RUN_FILES.iter().zip(&before) {
            assert_eq!(&fs::read(dir.join(n)).unwrap(), bytes, "{n} changed");
        }
        // nothing else is left but the blocking folder
        let mut left: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| *p != blocker)
            .collect();
        left.sort();
        let mut want: Vec<_> = RUN_FILES.iter().map(|n| dir.join(n)).collect();
        want.sort();
        assert_eq!(left, want, "threads {writer_threads}");
    }
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn both_files_hold_every_sample_bit_for_bit_and_the_summary_is_the_flights() {
    let dir = std::env::temp_dir().join(format!("samara-fly-test-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    // several batches and a partial last one
    let s = Scenario::preset("case1")
        .unwrap()
        .with_overrides(&["run.duration_s=5.0", "run.output_interval_s=0.001"])
        .unwrap();
    let flown = fly(&dir, &s, &[], &[], &[]).unwrap().unwrap();
    let run = samara::simulation::simulate(&s).unwrap();
    assert_eq!(flown.samples, run.trajectory.len());
    assert!(flown.samples > 2 * BATCH_ROWS && !flown.samples.is_multiple_of(BATCH_ROWS));
    let text = fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header, run.trajectory.column_names());
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), flown.samples);
    let file = fs::File::open(dir.join("trajectory.parquet")).unwrap();
    let reader = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap();
    let mut i = 0;
    for b in reader {
        let b = b.unwrap();
        for r in 0..b.num_rows() {
            for (j, c) in b.columns().iter().enumerate() {
                let pq = c.as_any().downcast_ref::<Float64Array>().unwrap().value(r);
                let want = run.trajectory.columns[j][i];
                assert_eq!(pq.to_bits(), want.to_bits(), "parquet row {i} col {j}");
                assert_eq!(rows[i][j].to_bits(), want.to_bits(), "csv row {i} col {j}");
            }
            i += 1;
        }
    }
    assert_eq!(i, flown.samples);
    // summary.json: the flight summary of the integration, not a second pass
    let doc: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        samara::summary_record::flight_of_document(&doc).map(|mut f| {
            f.wall_time_s = 0.0;
            f
        }),
        Some(samara::summary::FlightSummary {
            wall_time_s: 0.0,
            ..run.flight.clone()
        })
    );
    let left: Vec<_> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| crate::output::is_temp(n))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    let _ = fs::remove_dir_all(&dir);
}
