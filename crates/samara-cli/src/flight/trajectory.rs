//! The trajectory files streamed as the integrator produces the samples: the observer that
//! buffers them and hands each block to both files' writers.

use std::fs;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use samara::column::Column;
use samara::observer::Observer;

use super::encode::{CsvFile, ParquetFile, Rows};
use super::names::{SCENARIO_TOML, TRAJECTORY_CSV, TRAJECTORY_PARQUET};
use super::scenario_toml::ScenarioFile;
use super::sink::Sink;
use super::write_behind::WriteBehind;
use crate::output::temp_path;

/// Rows buffered before they go to both writers (small, so the writers work while the
/// integration goes on).
pub(super) const BATCH_ROWS: usize = 2048;
/// Rows per Parquet row group (the most the Parquet writer holds).
const ROW_GROUP_ROWS: usize = 32_768;

/// Streams samples to the two trajectory files (temporary until [`TrajectoryWriter::finish`]),
/// each written by its own thread: the CSV text is formatted and the Parquet pages encoded
/// and compressed while the integration goes on.
pub(super) struct TrajectoryWriter<'a> {
    dir: &'a Path,
    metadata: &'a [(&'a str, String)],
    names: Vec<Column>,
    /// Samples not yet handed to the writers, row by row.
    buffer: Vec<f64>,
    csv: Option<Sink>,
    parquet: Option<Sink>,
    schema: Option<Arc<Schema>>,
    samples: usize,
    /// Each file written by its own thread.
    threads: bool,
    /// The most samples the flight can have (its duration over the output interval).
    expected: usize,
    /// The first error; writing stops there and the run's files are not finished.
    error: Option<anyhow::Error>,
    /// `scenario.toml`, written by the time the trajectory files are finished.
    scenario: ScenarioFile,
}

impl<'a> TrajectoryWriter<'a> {
    pub(super) fn new(
        dir: &'a Path,
        metadata: &'a [(&'a str, String)],
        threads: bool,
        expected: usize,
        scenario_toml: Vec<u8>,
    ) -> Self {
        Self {
            dir,
            metadata,
            threads,
            expected,
            scenario: ScenarioFile::Pending(dir.join(SCENARIO_TOML), scenario_toml),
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
        temp_path(&self.dir.join(TRAJECTORY_CSV))
    }

    fn parquet_path(&self) -> PathBuf {
        temp_path(&self.dir.join(TRAJECTORY_PARQUET))
    }

    fn open(&mut self, columns: &[Column]) -> Result<()> {
        self.names = columns.to_vec();
        self.buffer = Vec::with_capacity(BATCH_ROWS * columns.len());
        fs::create_dir_all(self.dir).with_context(|| format!("creating {}", self.dir.display()))?;
        let names: Vec<&str> = columns.iter().map(|c| c.name()).collect();
        let header = crate::output::csv_header(&names)?;
        let csv_path = self.csv_path();
        let file = fs::File::create(&csv_path)
            .with_context(|| format!("creating {}", csv_path.display()))?;
        let csv = CsvFile {
            file: WriteBehind::new(file),
            text: header,
            path: csv_path,
            columns: columns.len(),
        };
        self.csv = Some(Sink::new("csv", Box::new(csv), self.threads)?);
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
            // the bytes of each float split into streams (sign and exponent bytes apart from
            // the noisy mantissa): 20 % smaller than plain, and zstd level 1 compresses the
            // streams about as well as level 3 in 70 % of the time (1 ms trajectories)
            .set_encoding(parquet::basic::Encoding::BYTE_STREAM_SPLIT)
            .set_compression(crate::output::compression_for(self.expected, 1)?)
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
        let writer = ArrowWriter::try_new(
            // a page (about 50 kB) and its header in one write, not two
            BufWriter::with_capacity(256 * 1024, WriteBehind::new(file)),
            schema.clone(),
            Some(props),
        )?;
        let pq = ParquetFile {
            writer,
            path: pq_path,
            schema: schema.clone(),
        };
        self.parquet = Some(Sink::new("parquet", Box::new(pq), self.threads)?);
        self.schema = Some(schema);
        if self.threads {
            self.scenario.start()?;
        }
        Ok(())
    }

    /// Hands the buffered rows to both writers (one block, shared without a copy).
    fn flush(&mut self) -> Result<()> {
        if self.schema.is_none() || self.buffer.is_empty() {
            return Ok(());
        }
        let next = Vec::with_capacity(BATCH_ROWS * self.names.len());
        let b: Rows = Arc::new(std::mem::replace(&mut self.buffer, next));
        let mut sent = true;
        for sink in [&mut self.csv, &mut self.parquet].into_iter().flatten() {
            sent &= sink.send(&b)?;
        }
        if !sent {
            // a writer stopped: its error is the one to report
            self.close()?;
            anyhow::bail!("a trajectory writer stopped");
        }
        Ok(())
    }

    /// Waits for both writers.
    fn close(&mut self) -> Result<()> {
        let csv = self.csv.as_mut().map_or(Ok(()), Sink::close);
        let pq = self.parquet.as_mut().map_or(Ok(()), Sink::close);
        csv.context("writing trajectory.csv")?;
        pq.context("writing trajectory.parquet")
    }

    /// Flushes and closes both files (synced by their threads) and `scenario.toml`; `also`
    /// runs meanwhile. The caller renames them into place ([`TrajectoryWriter::rename`]).
    pub(super) fn finish(&mut self, also: impl FnOnce() -> Result<()>) -> Result<usize> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.flush()?;
        let other = also();
        let scenario = self.scenario.finish();
        self.close()?;
        scenario?;
        other?;
        Ok(self.samples)
    }

    /// Renames the finished files into place.
    pub(super) fn rename(&self) -> Result<()> {
        if self.schema.is_none() {
            return Ok(());
        }
        fs::rename(self.csv_path(), self.dir.join(TRAJECTORY_CSV))?;
        fs::rename(self.parquet_path(), self.dir.join(TRAJECTORY_PARQUET))?;
        Ok(())
    }
}

impl Drop for TrajectoryWriter<'_> {
    fn drop(&mut self) {
        // never leave a thread writing a file that is about to be removed
        if let ScenarioFile::Thread(_) = self.scenario {
            let _ = self.scenario.finish();
        }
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
        if row.len() != self.names.len() {
            self.error = Some(anyhow::anyhow!(
                "a sample of {} values for the {} trajectory columns",
                row.len(),
                self.names.len()
            ));
            return;
        }
        self.buffer.extend_from_slice(row);
        self.samples += 1;
        if self.buffer.len() >= BATCH_ROWS * self.names.len() {
            if let Err(e) = self.flush() {
                self.error = Some(e);
            }
        }
    }
}
