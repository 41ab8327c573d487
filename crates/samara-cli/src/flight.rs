//! One flight flown straight to its files: the samples stream to `trajectory.csv` (buffered)
//! and `trajectory.parquet` (row groups of 32 768 rows) as the integrator produces them, so
//! memory does not grow with the number of samples. The summary is then built by reading the
//! samples back (its windows are the last half of the run, known only at the end), and
//! `summary.json` is written last: its presence marks a finished run.

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result};
use arrow_array::{Array, ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::ArrowWriter;
use samara::column::Column;
use samara::observer::Observer;
use samara::scenario::Scenario;
use samara::simulation::{SetupError, Simulation};
use samara::summary::{RunStats, SummaryBuilder};
use samara::termination::Termination;

use crate::output::{remove_temps_of, sync_dir, temp_path, write_atomic};
use crate::scenario_file::InputFile;

/// The files of one run, in the order [`fly`] finishes them (summary.json last).
pub const RUN_FILES: [&str; 4] = [
    "trajectory.csv",
    "trajectory.parquet",
    "scenario.toml",
    "summary.json",
];

/// Rows buffered before they go to both writers.
const BATCH_ROWS: usize = 8192;
/// Rows per Parquet row group (the most the Parquet writer holds).
const ROW_GROUP_ROWS: usize = 32_768;

/// What a flight written to its folder did.
#[derive(Debug)]
pub struct Flown {
    /// How it ended.
    pub termination: Termination,
    /// Samples written.
    pub samples: usize,
    /// The summary as written to `summary.json`.
    pub summary: serde_json::Value,
}

/// Streams samples to the two trajectory files (temporary until [`TrajectoryWriter::finish`]).
struct TrajectoryWriter<'a> {
    dir: &'a Path,
    metadata: &'a [(&'a str, String)],
    names: Vec<Column>,
    buffer: Vec<Vec<f64>>,
    csv: Option<csv::Writer<BufWriter<fs::File>>>,
    parquet: Option<ArrowWriter<BufWriter<fs::File>>>,
    schema: Option<Arc<Schema>>,
    samples: usize,
    /// The first error; writing stops there and the run's files are not finished.
    error: Option<anyhow::Error>,
}

impl<'a> TrajectoryWriter<'a> {
    fn new(dir: &'a Path, metadata: &'a [(&'a str, String)]) -> Self {
        Self {
            dir,
            metadata,
            names: Vec::new(),
            buffer: Vec::new(),
            csv: None,
            parquet: None,
            schema: None,
            samples: 0,
            error: None,
        }
    }

    fn csv_path(&self) -> PathBuf {
        temp_path(&self.dir.join("trajectory.csv"))
    }

    fn parquet_path(&self) -> PathBuf {
        temp_path(&self.dir.join("trajectory.parquet"))
    }

    fn open(&mut self, columns: &[Column]) -> Result<()> {
        self.names = columns.to_vec();
        self.buffer = vec![Vec::with_capacity(BATCH_ROWS); columns.len()];
        fs::create_dir_all(self.dir).with_context(|| format!("creating {}", self.dir.display()))?;
        let names: Vec<&str> = columns.iter().map(|c| c.name()).collect();
        let csv_path = self.csv_path();
        let mut csv = csv::Writer::from_writer(BufWriter::new(
            fs::File::create(&csv_path)
                .with_context(|| format!("creating {}", csv_path.display()))?,
        ));
        csv.write_record(&names)?;
        self.csv = Some(csv);
        let schema = Arc::new(
            Schema::new(
                columns
                    .iter()
                    .map(|c| {
                        // each column's unit in its field metadata (pyarrow: field.metadata)
                        Field::new(c.name(), DataType::Float64, false).with_metadata(
                            std::collections::HashMap::from([(
                                "unit".to_string(),
                                c.unit().to_string(),
                            )]),
                        )
                    })
                    .collect::<Vec<_>>(),
            )
            .with_metadata(
                self.metadata
                    .iter()
                    .map(|(k, v)| (k.to_string(), v.clone()))
                    .collect::<std::collections::HashMap<_, _>>(),
            ),
        );
        let props = crate::output::writer_properties(self.metadata)?
            .into_builder()
            .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
            // floats seldom repeat: a dictionary would only cost memory
            .set_dictionary_enabled(false)
            // no statistics and no page index: the footer the writer keeps until it closes
            // grows by as little as possible per row group
            .set_statistics_enabled(parquet::file::properties::EnabledStatistics::None)
            .set_offset_index_disabled(true)
            // pages of 64 KiB, not 1 MiB: their buffers stay below glibc's mmap threshold and
            // are reused from row group to row group instead of freed and grown again
            .set_data_page_size_limit(64 * 1024)
            .build();
        let pq_path = self.parquet_path();
        let file = fs::File::create(&pq_path)
            .with_context(|| format!("creating {}", pq_path.display()))?;
        self.parquet = Some(ArrowWriter::try_new(
            BufWriter::new(file),
            schema.clone(),
            Some(props),
        )?);
        self.schema = Some(schema);
        Ok(())
    }

    fn flush(&mut self) -> Result<()> {
        let n = self.buffer.first().map_or(0, Vec::len);
        if n == 0 {
            return Ok(());
        }
        if let Some(csv) = &mut self.csv {
            let mut fmt = ryu::Buffer::new();
            let mut rec = csv::ByteRecord::new();
            for i in 0..n {
                rec.clear();
                for c in &self.buffer {
                    rec.push_field(crate::output::shortest(c[i], &mut fmt).as_bytes());
                }
                csv.write_byte_record(&rec)?;
            }
        }
        if let (Some(pq), Some(schema)) = (&mut self.parquet, &self.schema) {
            // the column vectors move into the batch without a copy and come back after the
            // write, so every batch reuses the same buffers: nothing freed and grown again
            let arrays: Vec<Float64Array> = self
                .buffer
                .iter_mut()
                .map(|c| Float64Array::from(std::mem::take(c)))
                .collect();
            let batch = RecordBatch::try_new(
                schema.clone(),
                arrays
                    .iter()
                    .map(|a| Arc::new(a.clone()) as ArrayRef)
                    .collect(),
            )?;
            pq.write(&batch)?;
            drop(batch);
            for (c, a) in self.buffer.iter_mut().zip(arrays) {
                let (_, values, _) = a.into_parts();
                *c = values
                    .into_inner()
                    .into_vec::<f64>()
                    .unwrap_or_else(|_| Vec::with_capacity(BATCH_ROWS));
            }
        }
        for c in &mut self.buffer {
            c.clear();
        }
        Ok(())
    }

    /// Flushes and closes both files, syncs them and renames them into place.
    fn finish(mut self) -> Result<usize> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.flush()?;
        let durable = crate::output::durable();
        if let Some(csv) = self.csv.take() {
            let file = csv
                .into_inner()
                .map_err(|e| anyhow::anyhow!("writing trajectory.csv: {e}"))?
                .into_inner()
                .map_err(|e| anyhow::anyhow!("writing trajectory.csv: {e}"))?;
            if durable {
                file.sync_all()?;
            }
        }
        if let Some(pq) = self.parquet.take() {
            let mut w = pq.into_inner()?;
            w.flush()?;
            let file = w
                .into_inner()
                .map_err(|e| anyhow::anyhow!("writing trajectory.parquet: {e}"))?;
            if durable {
                file.sync_all()?;
            }
        }
        let (csv, pq) = (self.csv_path(), self.parquet_path());
        fs::rename(&csv, self.dir.join("trajectory.csv"))?;
        fs::rename(&pq, self.dir.join("trajectory.parquet"))?;
        if durable {
            sync_dir(self.dir)?;
        }
        Ok(self.samples)
    }
}

impl Observer for TrajectoryWriter<'_> {
    fn start(&mut self, columns: &[Column]) {
        if let Err(e) = self.open(columns) {
            self.error = Some(e);
        }
    }

    fn sample(&mut self, row: &[f64]) {
        if self.error.is_some() {
            return;
        }
        for (c, x) in self.buffer.iter_mut().zip(row) {
            c.push(*x);
        }
        self.samples += 1;
        if self.buffer[0].len() >= BATCH_ROWS {
            if let Err(e) = self.flush() {
                self.error = Some(e);
            }
        }
    }
}

/// Reads the samples of `trajectory.parquet` back, batch by batch, into a summary builder.
fn summary_from_file(path: &Path, names: &[Column], t_final: f64) -> Result<SummaryBuilder> {
    let mut b = SummaryBuilder::new(names, t_final);
    let file = fs::File::open(path).with_context(|| format!("opening {}", path.display()))?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)?
        .with_batch_size(BATCH_ROWS)
        .build()?;
    let mut row = vec![0.0; names.len()];
    for batch in reader {
        let batch = batch?;
        let cols: Vec<&Float64Array> = batch
            .columns()
            .iter()
            .map(|c| {
                c.as_any()
                    .downcast_ref::<Float64Array>()
                    .context("a trajectory column is not Float64")
            })
            .collect::<Result<_>>()?;
        for i in 0..batch.num_rows() {
            for (x, c) in row.iter_mut().zip(&cols) {
                *x = c.value(i);
            }
            b.push(&row);
        }
    }
    Ok(b)
}

/// Flies `scenario` into `dir`: `trajectory.csv` and `trajectory.parquet` streamed as the run
/// goes, then `scenario.toml`, then `summary.json` (with the `stamp` entries added), each
/// atomic and (unless `SAMARA_NO_FSYNC` is set) synced with its folder before the next.
/// Returns the scenario's setup error as the inner error (nothing is written then), and any
/// I/O error as the outer one (temporary files are removed).
pub fn fly(
    dir: &Path,
    scenario: &Scenario,
    inputs: &[InputFile],
    metadata: &[(&str, String)],
    stamp: &[(&str, serde_json::Value)],
) -> Result<std::result::Result<Flown, SetupError>> {
    // the input files' contents are in the scenario (tables); their names and content
    // hashes head scenario.toml and go into the Parquet metadata
    let mut scenario_toml = String::new();
    for f in inputs {
        scenario_toml.push_str(&format!(
            "# {} was read from `{}` (FNV-1a 64 of its bytes: {})\n",
            f.key, f.path, f.fnv1a
        ));
    }
    scenario_toml.push_str(&toml::to_string(scenario)?);
    let mut meta: Vec<(&str, String)> = vec![
        ("samara.version", env!("CARGO_PKG_VERSION").to_string()),
        ("samara.commit", crate::version::COMMIT.to_string()),
        ("samara.scenario", scenario_toml.clone()),
    ];
    if !inputs.is_empty() {
        meta.push(("samara.inputs", serde_json::to_string(inputs)?));
    }
    meta.extend(metadata.iter().cloned());
    let mut writer = TrajectoryWriter::new(dir, &meta);
    let run = match Simulation::new(scenario)
        .observer(&mut writer)
        .record(false)
        .run()
    {
        Ok(run) => run,
        Err(e) => {
            drop(writer);
            remove_temps_of(dir, &["trajectory.csv", "trajectory.parquet"]);
            return Ok(Err(e));
        }
    };
    let names = writer.names.clone();
    let result = (|| -> Result<Flown> {
        let samples = writer.finish()?;
        let t = names.iter().position(|&c| c == Column::T);
        let t_final = t.and_then(|i| run.final_row.get(i)).copied().unwrap_or(0.0);
        let summary = summary_from_file(&dir.join("trajectory.parquet"), &names, t_final)?.finish(
            &run.termination,
            &run.final_row,
            RunStats {
                rhs_evaluations: run.rhs_evaluations,
                steps: run.steps,
                wall_time_s: run.wall_time_s,
            },
        );
        write_atomic(&dir.join("scenario.toml"), scenario_toml.as_bytes())?;
        let mut value = samara::summary_record::summary_value(
            &summary,
            &run.events,
            &names,
            &run.final_row,
            scenario,
        );
        for (k, v) in stamp {
            value[*k] = v.clone();
        }
        // summary.json goes last: its presence marks the run as finished
        write_atomic(
            &dir.join("summary.json"),
            serde_json::to_string_pretty(&value)?.as_bytes(),
        )?;
        Ok(Flown {
            termination: run.termination.clone(),
            samples,
            summary: value,
        })
    })();
    if result.is_err() {
        remove_temps_of(dir, &["trajectory.csv", "trajectory.parquet"]);
    }
    result.map(Ok)
}
