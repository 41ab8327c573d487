//! The trajectory files' encoders: blocks of samples written as CSV text or as Parquet row
//! groups.

use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context, Result};
use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::Schema;
use parquet::arrow::ArrowWriter;

use super::write_behind::WriteBehind;

/// A block of samples, row by row (each row all the columns), shared by both writers: the
/// flight's thread only appends each sample's row to it, and each writer reads it its own
/// way (the CSV row by row, the Parquet file column by column).
pub(super) type Rows = Arc<Vec<f64>>;

/// A trajectory file being written from blocks of samples.
pub(super) trait Encode: Send {
    /// Writes one block.
    fn batch(&mut self, rows: &[f64]) -> Result<()>;
    /// Finishes the file and syncs it (unless `SAMARA_NO_FSYNC`).
    fn finish(self: Box<Self>) -> Result<()>;
}

/// The CSV file: the header, then each batch's rows formatted and written.
pub(super) struct CsvFile {
    pub(super) file: WriteBehind,
    pub(super) text: Vec<u8>,
    pub(super) path: PathBuf,
    pub(super) columns: usize,
}

impl Encode for CsvFile {
    fn batch(&mut self, rows: &[f64]) -> Result<()> {
        csv_rows(rows, self.columns, &mut self.text);
        self.file
            .write_all(&self.text)
            .with_context(|| format!("writing {}", self.path.display()))?;
        self.text.clear();
        Ok(())
    }
    fn finish(mut self: Box<Self>) -> Result<()> {
        self.file
            .write_all(&self.text)
            .with_context(|| format!("writing {}", self.path.display()))?;
        self.file.sync(&self.path)
    }
}

/// The Parquet file.
pub(super) struct ParquetFile {
    pub(super) writer: ArrowWriter<BufWriter<WriteBehind>>,
    pub(super) path: PathBuf,
    pub(super) schema: Arc<Schema>,
}

impl Encode for ParquetFile {
    fn batch(&mut self, rows: &[f64]) -> Result<()> {
        // the rows' columns, one Arrow array each
        let n = self.schema.fields().len();
        let arrays: Vec<ArrayRef> = (0..n)
            .map(|j| {
                let column: Vec<f64> = rows.chunks_exact(n).map(|row| row[j]).collect();
                Arc::new(Float64Array::from(column)) as ArrayRef
            })
            .collect();
        let b = RecordBatch::try_new(self.schema.clone(), arrays)?;
        Ok(self.writer.write(&b)?)
    }
    fn finish(self: Box<Self>) -> Result<()> {
        let mut w = self.writer.into_inner()?;
        w.flush()?;
        let file = w
            .into_inner()
            .map_err(|e| anyhow::anyhow!("writing trajectory.parquet: {e}"))?;
        file.sync(&self.path)
    }
}

/// The CSV text of a block of rows (`columns` values each), appended to `out`: floats in
/// shortest round-trip form, comma-separated (a float never needs quoting), one row a line.
fn csv_rows(rows: &[f64], columns: usize, out: &mut Vec<u8>) {
    let mut fmt = zmij::Buffer::new();
    // a float is at most 24 bytes, 25 with its separator: one allocation for the block
    out.reserve(rows.len() * 25);
    for row in rows.chunks_exact(columns.max(1)) {
        crate::output::push_csv_row(out, row.iter().copied(), &mut fmt);
    }
}
