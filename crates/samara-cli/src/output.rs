//! Output files, each written atomically (temporary file, then rename).

use std::fs;
use std::path::Path;
use std::sync::Arc;

use anyhow::{Context, Result};
use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use samara::scenario::Scenario;
use samara::simulation::RunOutput;
use samara::trajectory::Trajectory;

/// Writes `bytes` to `path` atomically: a temporary sibling, then a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    fs::write(&tmp, bytes).with_context(|| format!("writing {}", tmp.display()))?;
    fs::rename(&tmp, path).with_context(|| format!("renaming into {}", path.display()))?;
    Ok(())
}

/// `v` in its shortest round-trip form (`ryu`: `1.8608695025355e-11`, not 28 digits of
/// zeros); whole numbers below 2^53 without a fraction (`3`, not `3.0`).
pub fn shortest(v: f64, buf: &mut ryu::Buffer) -> &str {
    if v.fract() == 0.0 && v.abs() < 9.0e15 {
        // exact: |v| < 2^53, so the integer is the same number
        return buf.format(v).trim_end_matches(".0");
    }
    buf.format(v)
}

/// A table as CSV text with a header row; floats in shortest round-trip form.
pub fn csv_bytes(names: &[&str], columns: &[Vec<f64>]) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(names)?;
    let n = columns.first().map_or(0, Vec::len);
    let mut buf = ryu::Buffer::new();
    for i in 0..n {
        for c in columns {
            w.write_field(shortest(c[i], &mut buf))?;
        }
        w.write_record(None::<&[u8]>)?;
    }
    Ok(w.into_inner()?)
}

/// samara's Parquet settings: zstd level 3 and the file's key-value metadata.
pub fn writer_properties(metadata: &[(&str, String)]) -> Result<WriterProperties> {
    Ok(WriterProperties::builder()
        .set_compression(Compression::ZSTD(ZstdLevel::try_new(3)?))
        .set_key_value_metadata(Some(
            metadata
                .iter()
                .map(|(k, v)| KeyValue::new(k.to_string(), v.clone()))
                .collect(),
        ))
        .build())
}

/// A table as a Parquet file (zstd) with key-value metadata.
pub fn parquet_bytes(
    names: &[&str],
    columns: &[Vec<f64>],
    metadata: &[(&str, String)],
) -> Result<Vec<u8>> {
    parquet_bytes_with_units(names, &vec![None; names.len()], columns, metadata)
}

/// [`parquet_bytes`] with each column's unit in its field metadata (`unit`), so pyarrow shows
/// it in `schema.field(name).metadata`.
pub fn parquet_bytes_with_units(
    names: &[&str],
    units: &[Option<&str>],
    columns: &[Vec<f64>],
    metadata: &[(&str, String)],
) -> Result<Vec<u8>> {
    let schema = Arc::new(Schema::new(
        names
            .iter()
            .zip(units)
            .map(|(n, u)| {
                let f = Field::new(*n, DataType::Float64, false);
                match u {
                    Some(u) => f.with_metadata(std::collections::HashMap::from([(
                        "unit".to_string(),
                        u.to_string(),
                    )])),
                    None => f,
                }
            })
            .collect::<Vec<_>>(),
    ));
    let arrays: Vec<ArrayRef> = columns
        .iter()
        .map(|c| Arc::new(Float64Array::from(c.clone())) as ArrayRef)
        .collect();
    let batch = RecordBatch::try_new(schema.clone(), arrays)?;
    let props = writer_properties(metadata)?;
    let mut buf = Vec::new();
    let mut w = ArrowWriter::try_new(&mut buf, schema, Some(props))?;
    w.write(&batch)?;
    w.close()?;
    Ok(buf)
}

/// The summary of a run as pretty JSON, with the end state as an object.
pub fn summary_json(run: &RunOutput) -> Result<String> {
    Ok(serde_json::to_string_pretty(
        &samara::summary_record::summary_document(run),
    )?)
}

/// The files of one run, in the order [`write_run`] writes them (summary.json last).
pub const RUN_FILES: [&str; 4] = [
    "trajectory.csv",
    "trajectory.parquet",
    "scenario.toml",
    "summary.json",
];

/// Writes trajectory.csv, trajectory.parquet, scenario.toml and summary.json into `dir`.
pub fn write_run(dir: &Path, scenario: &Scenario, run: &RunOutput) -> Result<()> {
    let scenario_toml = toml::to_string(scenario)?;
    write_trajectory(dir, &run.trajectory, &scenario_toml)?;
    write_atomic(&dir.join("scenario.toml"), scenario_toml.as_bytes())?;
    let mut summary = summary_json(run)?;
    if let Some(miss) = samara::guidance::miss_distance(scenario, run) {
        // the horizontal distance from the landing point to the [controller] target
        let mut v: serde_json::Value = serde_json::from_str(&summary)?;
        v["miss_distance_m"] = serde_json::json!(miss);
        summary = serde_json::to_string_pretty(&v)?;
    }
    write_atomic(&dir.join("summary.json"), summary.as_bytes())?;
    Ok(())
}

/// Writes a trajectory as CSV and Parquet.
pub fn write_trajectory(dir: &Path, tr: &Trajectory, scenario_toml: &str) -> Result<()> {
    write_atomic(
        &dir.join("trajectory.csv"),
        &csv_bytes(&tr.column_names(), &tr.columns)?,
    )?;
    let meta = [
        ("samara.version", env!("CARGO_PKG_VERSION").to_string()),
        ("samara.commit", crate::version::COMMIT.to_string()),
        ("samara.scenario", scenario_toml.to_string()),
    ];
    let units: Vec<Option<&str>> = tr.names.iter().map(|c| Some(c.unit())).collect();
    write_atomic(
        &dir.join("trajectory.parquet"),
        &parquet_bytes_with_units(&tr.column_names(), &units, &tr.columns, &meta)?,
    )?;
    Ok(())
}

/// A progress bar titled `name` over `n` runs (hidden unless `show`).
pub fn progress_bar(n: usize, name: &str, show: bool) -> indicatif::ProgressBar {
    let bar = if show {
        indicatif::ProgressBar::new(n as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{prefix:>24} [{bar:30}] {pos}/{len} runs {elapsed} eta {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar.set_prefix(name.to_string());
    bar
}
