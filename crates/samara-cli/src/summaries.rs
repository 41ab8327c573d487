//! The summaries table of a study: one typed row per case (its id, seed and drawn or swept
//! values, how it ended and the flight summary: impact point, final point, the last-half
//! windows, displacement, glide ratio, miss distance, cost). A `--summaries-only` study
//! streams it to Parquet part files as cases finish and merges them, sorted by case, into
//! `summaries.parquet`; a study with per-run folders writes the same table from its runs'
//! `summary.json`.
//!
//! Part files are written atomically, so after a kill -9 a part either holds its rows or does
//! not exist; resume reads the cases of the parts and runs the others: nothing is lost and
//! nothing is repeated.

use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result};
use arrow_array::{
    Array, ArrayRef, Float64Array, RecordBatch, StringArray, UInt32Array, UInt64Array,
};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::arrow::ArrowWriter;
use parquet::file::properties::WriterProperties;
use samara::study::value_text;
use samara::summary_record::{COUNT_COLUMNS, FLOAT_COLUMNS};
use serde_json::Value;

use crate::output::{write_atomic, writer_properties};

/// One case's row (the library's).
pub use samara::summary_record::CaseRow as Row;

/// A column with its unit in the field metadata (`unit`): an SI unit, `deg`, `rev/s`, `1` for
/// a pure number, `-` for text and identifiers. Every column carries one.
fn field(name: &str, t: DataType, nullable: bool, unit: &str) -> Field {
    let unit = if unit.is_empty() { "-" } else { unit };
    Field::new(name, t, nullable)
        .with_metadata(HashMap::from([("unit".to_string(), unit.to_string())]))
}

/// The identifying and value columns every summaries table starts with: `case`, `run`,
/// `label`, then (if `seed`) `seed`, then one column per swept or drawn key (numbers as
/// Float64 with the key's unit, anything else as its JSON text).
fn head_columns(
    cases: Vec<u64>,
    runs: Vec<&str>,
    labels: Vec<&str>,
    seeds: Option<Vec<Option<u64>>>,
    values: &[&[Value]],
    keys: &Keys,
) -> (Vec<Field>, Vec<ArrayRef>) {
    let mut fields = vec![
        field("case", DataType::UInt64, false, "1"),
        field("run", DataType::Utf8, false, ""),
        field("label", DataType::Utf8, false, ""),
    ];
    let mut cols: Vec<ArrayRef> = vec![
        Arc::new(UInt64Array::from(cases)),
        Arc::new(StringArray::from(runs)),
        Arc::new(StringArray::from(labels)),
    ];
    if let Some(seeds) = seeds {
        fields.push(field("seed", DataType::UInt64, true, "1"));
        cols.push(Arc::new(UInt64Array::from(seeds)));
    }
    for (j, (k, numeric)) in keys.iter().enumerate() {
        if *numeric {
            fields.push(field(
                k,
                DataType::Float64,
                true,
                samara::summary_record::unit_of_key(k),
            ));
            cols.push(Arc::new(Float64Array::from(
                values
                    .iter()
                    .map(|r| r.get(j).and_then(Value::as_f64))
                    .collect::<Vec<_>>(),
            )));
        } else {
            fields.push(field(k, DataType::Utf8, true, ""));
            cols.push(Arc::new(StringArray::from(
                values
                    .iter()
                    .map(|r| r.get(j).map(value_text))
                    .collect::<Vec<_>>(),
            )));
        }
    }
    (fields, cols)
}

/// The value columns of a study: each key with whether all its values (over the whole study,
/// so every part has the same schema) are numbers.
pub type Keys = [(String, bool)];

/// The rows as one record batch with `keys` as value columns (numbers as Float64, anything
/// else as its JSON text).
pub fn batch(rows: &[Row], keys: &Keys) -> Result<RecordBatch> {
    let values: Vec<&[Value]> = rows.iter().map(|r| r.values.as_slice()).collect();
    let (mut fields, mut cols) = head_columns(
        rows.iter().map(|r| r.case).collect(),
        rows.iter().map(|r| r.run.as_str()).collect(),
        rows.iter().map(|r| r.label.as_str()).collect(),
        Some(rows.iter().map(|r| r.seed).collect()),
        &values,
        keys,
    );
    let text = |f: &dyn Fn(&Row) -> Option<String>| -> ArrayRef {
        Arc::new(StringArray::from(rows.iter().map(f).collect::<Vec<_>>()))
    };
    fields.push(field("termination", DataType::Utf8, false, ""));
    cols.push(text(&|r| Some(r.termination().to_string())));
    fields.push(field("event", DataType::Utf8, true, ""));
    cols.push(text(&|r| r.summary.as_ref().and_then(|s| s.event.clone())));
    fields.push(field("error", DataType::Utf8, true, ""));
    cols.push(text(&|r| r.error().map(str::to_string)));
    for (name, unit, get) in FLOAT_COLUMNS {
        fields.push(field(name, DataType::Float64, true, unit));
        cols.push(Arc::new(Float64Array::from(
            rows.iter()
                .map(|r| r.summary.as_ref().and_then(get))
                .collect::<Vec<_>>(),
        )));
    }
    for (name, get) in COUNT_COLUMNS {
        fields.push(field(name, DataType::UInt64, true, "1"));
        cols.push(Arc::new(UInt64Array::from(
            rows.iter()
                .map(|r| r.summary.as_ref().map(get))
                .collect::<Vec<_>>(),
        )));
    }
    Ok(RecordBatch::try_new(Arc::new(Schema::new(fields)), cols)?)
}

/// Writes `summaries.parquet` and `summaries.csv` of a per-run-folder study, atomically: the
/// same table as a `--summaries-only` study's (the rows of the runs' `summary.json`), with
/// the provenance in `metadata`.
pub fn write_folder_table(
    out: &Path,
    rows: &[Row],
    keys: &Keys,
    metadata: &[(&str, String)],
) -> Result<()> {
    let b = batch(rows, keys)?;
    let b = b
        .clone()
        .with_schema(with_provenance(&b.schema(), metadata))?;
    let mut csv = CsvBatches::new(Vec::new());
    csv.write(&b)?;
    write_atomic(&out.join("summaries.csv"), &csv.finish()?)?;
    // a small table (a few runs) is written uncompressed: no zstd compressor per column
    let compression = crate::output::compression_for(rows.len(), 3)?;
    write_atomic(
        &out.join("summaries.parquet"),
        &parquet_of(&[b], metadata, compression)?,
    )
}

fn parquet_of(
    batches: &[RecordBatch],
    metadata: &[(&str, String)],
    compression: parquet::basic::Compression,
) -> Result<Vec<u8>> {
    let schema = batches.first().context("no rows to write")?.schema();
    let props = writer_properties(metadata)?
        .into_builder()
        .set_compression(compression)
        .build();
    let mut buf = Vec::new();
    let mut w = ArrowWriter::try_new(&mut buf, schema, Some(props))?;
    for b in batches {
        w.write(b)?;
    }
    w.close()?;
    Ok(buf)
}

/// The part files of a study folder, in name order.
pub fn parts(out: &Path) -> Result<Vec<PathBuf>> {
    let dir = out.join("parts");
    let mut v = Vec::new();
    if let Ok(entries) = fs::read_dir(&dir) {
        for e in entries {
            let p = e?.path();
            if p.extension().is_some_and(|x| x == "parquet") {
                v.push(p);
            }
        }
    }
    v.sort();
    Ok(v)
}

/// Writes a part's batch (rows in case order, with their [`RUN_FINGERPRINT`] column) as part
/// file `part-{first case}.parquet`, atomically, with `metadata` (the study's fingerprint).
pub fn write_part_batch(out: &Path, b: &RecordBatch, metadata: &[(&str, String)]) -> Result<()> {
    let Some(first) = b
        .column_by_name("case")
        .and_then(|c| c.as_any().downcast_ref::<UInt64Array>())
        .filter(|c| !c.is_empty())
        .map(|c| c.value(0))
    else {
        return Ok(());
    };
    write_part_file(
        &out.join("parts").join(format!("part-{first:012}.parquet")),
        b,
        metadata,
    )
}

/// Writes `b` to the part file `path`, atomically (a new part, or one rewritten in place).
pub fn write_part_file(path: &Path, b: &RecordBatch, metadata: &[(&str, String)]) -> Result<()> {
    // parts stay compressed: one compressor per column for 512 cases costs little
    let zstd = parquet::basic::Compression::ZSTD(parquet::basic::ZstdLevel::try_new(3)?);
    write_atomic(path, &parquet_of(std::slice::from_ref(b), metadata, zstd)?)
}

/// The column of a part file that holds each row's run fingerprint (what resume and growth
/// match rows by); the merged table leaves it out, so it equals the Python bindings' table.
pub const RUN_FINGERPRINT: &str = "run_fingerprint";

/// A part's batch as the merged table shows it: without [`RUN_FINGERPRINT`].
fn without_bookkeeping(b: RecordBatch) -> Result<RecordBatch> {
    match b.schema().index_of(RUN_FINGERPRINT) {
        Ok(i) => {
            let keep: Vec<usize> = (0..b.num_columns()).filter(|&j| j != i).collect();
            Ok(b.project(&keep)?)
        }
        Err(_) => Ok(b),
    }
}

/// A Parquet file opened with its footer read (its metadata, ready to read its batches).
pub fn open_parquet(path: &Path) -> Result<ParquetRecordBatchReaderBuilder<fs::File>> {
    let file = fs::File::open(path).with_context(|| format!("opening {}", path.display()))?;
    ParquetRecordBatchReaderBuilder::try_new(file)
        .with_context(|| format!("reading {}", path.display()))
}

/// Every record batch of a Parquet file.
pub fn read_batches(path: &Path) -> Result<Vec<RecordBatch>> {
    let reader = open_parquet(path)?.build()?;
    reader
        .collect::<Result<Vec<_>, _>>()
        .with_context(|| format!("reading {}", path.display()))
}

/// The number of rows the part files hold.
pub fn count_rows(out: &Path) -> Result<usize> {
    let mut n = 0;
    for p in parts(out)? {
        n += open_parquet(&p)?.metadata().file_metadata().num_rows() as usize;
    }
    Ok(n)
}

/// A case the part files already hold, with how it ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FinishedCase {
    /// The case index.
    pub case: u64,
    /// Its flight failed or it was refused (`termination` is `failed` or `invalid`).
    pub failed: bool,
    /// It was refused before integrating (`termination` is `invalid`).
    pub invalid: bool,
}

/// How a row's `termination` ended it: (its flight failed or it was refused, it was refused
/// before integrating). The one rule for every reader of part files and run summaries:
/// `end-time` and `event` finished, `failed` failed, and anything else (`invalid`, a null or
/// empty cell, a word this samara does not know) counts as refused, so it is never taken for
/// a finished flight and `--retry-failed` flies it again.
pub fn ended(termination: Option<&str>) -> (bool, bool) {
    match termination {
        Some("end-time" | "event") => (false, false),
        Some("failed") => (true, false),
        _ => (true, true),
    }
}

/// The `termination` cell of row `i` (None if null).
pub fn termination_at(column: &StringArray, i: usize) -> Option<&str> {
    column.is_valid(i).then(|| column.value(i))
}

/// The cases the part files already hold, with how each ended (so a resumed study's exit
/// status counts the failures of earlier parts too).
pub fn finished_cases(out: &Path) -> Result<Vec<FinishedCase>> {
    let mut cases = Vec::new();
    for p in parts(out)? {
        for b in read_batches(&p)? {
            let c = b
                .column_by_name("case")
                .and_then(|c| c.as_any().downcast_ref::<UInt64Array>())
                .with_context(|| format!("{}: no case column", p.display()))?;
            let t = b
                .column_by_name("termination")
                .and_then(|c| c.as_any().downcast_ref::<StringArray>())
                .with_context(|| format!("{}: no termination column", p.display()))?;
            cases.extend(c.values().iter().zip(t.iter()).map(|(&case, t)| {
                let (failed, invalid) = ended(t);
                FinishedCase {
                    case,
                    failed,
                    invalid,
                }
            }));
        }
    }
    Ok(cases)
}

/// The first and last case of a part file, from its footer's column statistics.
fn footer_case_range(path: &Path) -> Result<Option<(u64, u64)>> {
    use parquet::file::statistics::Statistics;
    let builder = open_parquet(path)?;
    let meta = builder.metadata();
    let mut range: Option<(u64, u64)> = None;
    for rg in meta.row_groups() {
        let Some(col) = rg
            .columns()
            .iter()
            .find(|c| c.column_path().string() == "case")
        else {
            return Ok(None);
        };
        let Some(Statistics::Int64(st)) = col.statistics() else {
            return Ok(None);
        };
        let (Some(lo), Some(hi)) = (st.min_opt(), st.max_opt()) else {
            return Ok(None);
        };
        let (lo, hi) = (*lo as u64, *hi as u64);
        range = Some(range.map_or((lo, hi), |r| (r.0.min(lo), r.1.max(hi))));
    }
    Ok(range)
}

/// Merges every part into `summaries.parquet` (one row group per part) with `metadata`, and
/// `summaries.csv` up to 100 000 rows; returns the number of rows. Parts over disjoint case
/// ranges (any unsharded study) are streamed one at a time in case order, so memory holds one
/// part; overlapping ones (shards) are sorted in memory. The parts stay: they are the
/// resumable record.
///
/// A part of an older samara without the [`RUN_FINGERPRINT`] column merges with the others
/// (the merged table leaves that column out anyway); a part whose table columns differ from
/// the first part's (names or types, in order) is refused, naming both and what to do.
pub fn merge(out: &Path, metadata: &[(&str, String)]) -> Result<usize> {
    let mut ranges = Vec::new();
    let mut first: Option<(PathBuf, Vec<(String, DataType)>)> = None;
    for p in parts(out)? {
        // the case range from the footer's statistics (every part is written with them)
        let r = footer_case_range(&p)?
            .with_context(|| format!("{}: no statistics for the case column", p.display()))?;
        let columns = table_columns(&p)?;
        match &first {
            None => first = Some((p.clone(), columns)),
            Some((q, want)) if *want != columns => {
                let show = |c: &[(String, DataType)]| {
                    c.iter()
                        .map(|(n, t)| format!("{n}: {t}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                return crate::scenario_file::input_error(format!(
                    "cannot merge the parts of {}: {} has the columns [{}], {} has [{}] (parts written by different samara versions); move {} aside and resume to fly its cases again, or run the study into a new --out",
                    out.display(),
                    p.display(),
                    show(&columns),
                    q.display(),
                    show(want),
                    p.display()
                ));
            }
            Some(_) => {}
        }
        ranges.push((r, p));
    }
    ranges.sort_by_key(|(r, _)| r.0);
    if ranges.is_empty() {
        return Ok(0);
    }
    let disjoint = ranges.windows(2).all(|w| w[0].0 .1 < w[1].0 .0);
    // row groups of 2048 rows: the writer holds at most one, whatever the number of cases
    let props = writer_properties(metadata)?
        .into_builder()
        .set_max_row_group_row_count(Some(2048))
        // statistics per row group, not per page: no page index accumulates until close
        .set_statistics_enabled(parquet::file::properties::EnabledStatistics::Chunk)
        .build();
    let pq_tmp = out.join(format!(".summaries.parquet.{}.tmp", std::process::id()));
    let csv_tmp = out.join(format!(".summaries.csv.{}.tmp", std::process::id()));
    let merged = write_merged(out, &ranges, disjoint, metadata, props, &pq_tmp, &csv_tmp);
    if merged.is_err() {
        // a full disk, say: no temporary file waits for the next resume
        let _ = fs::remove_file(&pq_tmp);
        let _ = fs::remove_file(&csv_tmp);
    }
    merged
}

/// [`merge`]'s writing: the parts' rows into `pq_tmp` and `csv_tmp`, renamed into place; every
/// error names the file it was writing.
fn write_merged(
    out: &Path,
    ranges: &[((u64, u64), PathBuf)],
    disjoint: bool,
    metadata: &[(&str, String)],
    props: WriterProperties,
    pq_tmp: &Path,
    csv_tmp: &Path,
) -> Result<usize> {
    let (pq_final, csv_final) = (out.join("summaries.parquet"), out.join("summaries.csv"));
    let writing =
        |file: &Path, tmp: &Path| format!("writing {} (as {})", file.display(), tmp.display());
    let mut rows = 0usize;
    {
        // provenance on the Arrow schema too, so pyarrow's `schema.metadata` and pandas see it
        let schema = with_provenance(
            &without_bookkeeping(
                read_batches(&ranges[0].1)?
                    .into_iter()
                    .next()
                    .context("an empty part")?,
            )?
            .schema(),
            metadata,
        );
        let pq_file = fs::File::create(pq_tmp).with_context(|| writing(&pq_final, pq_tmp))?;
        let mut pq = ArrowWriter::try_new(pq_file, schema.clone(), Some(props))
            .with_context(|| writing(&pq_final, pq_tmp))?;
        let mut csv = CsvBatches::create(csv_tmp).with_context(|| writing(&csv_final, csv_tmp))?;
        let mut write = |b: &RecordBatch| -> Result<()> {
            let b = &conform(b, &schema)?;
            pq.write(b).with_context(|| writing(&pq_final, pq_tmp))?;
            csv.write(b).with_context(|| writing(&csv_final, csv_tmp))?;
            rows += b.num_rows();
            Ok(())
        };
        if disjoint {
            for (_, p) in ranges {
                for b in read_batches(p)? {
                    write(&b)?;
                }
            }
        } else {
            // parts with and without the fingerprint column (an older samara's) side by side:
            // each in the merged table's columns first
            let mut batches = Vec::new();
            for (_, p) in ranges {
                for b in read_batches(p)? {
                    batches.push(conform(&b, &schema)?);
                }
            }
            let all = arrow_select::concat::concat_batches(&schema, &batches)?;
            let case = all
                .column_by_name("case")
                .and_then(|c| c.as_any().downcast_ref::<UInt64Array>())
                .context("no case column")?;
            let mut order: Vec<u32> = (0..all.num_rows() as u32).collect();
            order.sort_by_key(|&i| case.value(i as usize));
            write(&arrow_select::take::take_record_batch(
                &all,
                &UInt32Array::from(order),
            )?)?;
        }
        let file = pq
            .into_inner()
            .with_context(|| writing(&pq_final, pq_tmp))?;
        let csv_file = csv.finish().with_context(|| writing(&csv_final, csv_tmp))?;
        if crate::output::durable() {
            file.sync_all()
                .with_context(|| writing(&pq_final, pq_tmp))?;
            csv_file
                .sync_all()
                .with_context(|| writing(&csv_final, csv_tmp))?;
        }
    }
    fs::rename(pq_tmp, &pq_final)
        .with_context(|| format!("renaming into {}", pq_final.display()))?;
    if rows <= 100_000 {
        fs::rename(csv_tmp, &csv_final)
            .with_context(|| format!("renaming into {}", csv_final.display()))?;
    } else {
        fs::remove_file(csv_tmp)?;
    }
    Ok(rows)
}

/// The table columns of a part file (all but [`RUN_FINGERPRINT`]), by name and type, from its
/// footer.
fn table_columns(path: &Path) -> Result<Vec<(String, DataType)>> {
    Ok(open_parquet(path)?
        .schema()
        .fields()
        .iter()
        .filter(|f| f.name() != RUN_FINGERPRINT)
        .map(|f| (f.name().clone(), f.data_type().clone()))
        .collect())
}

/// `b`'s columns of `schema` (by name, in its order) under `schema`: drops the bookkeeping
/// column, whatever field metadata the part's writer gave.
fn conform(b: &RecordBatch, schema: &Arc<Schema>) -> Result<RecordBatch> {
    let cols = schema
        .fields()
        .iter()
        .map(|f| {
            b.column_by_name(f.name())
                .cloned()
                .with_context(|| format!("a part has no {} column", f.name()))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(RecordBatch::try_new(schema.clone(), cols)?)
}

/// `schema` with samara's provenance (version, commit, study, scenario) as its metadata.
fn with_provenance(schema: &Schema, metadata: &[(&str, String)]) -> Arc<Schema> {
    Arc::new(
        schema.clone().with_metadata(
            metadata
                .iter()
                .map(|(k, v)| (k.to_string(), v.clone()))
                .collect::<HashMap<_, _>>(),
        ),
    )
}

/// A CSV file written batch by batch: header once, floats in shortest round-trip form.
struct CsvBatches<W: std::io::Write = fs::File> {
    w: csv::Writer<std::io::BufWriter<W>>,
    header: bool,
}

impl CsvBatches<fs::File> {
    fn create(path: &Path) -> Result<Self> {
        Ok(Self::new(fs::File::create(path)?))
    }
}

impl<W: std::io::Write> CsvBatches<W> {
    fn new(inner: W) -> Self {
        Self {
            w: csv::Writer::from_writer(std::io::BufWriter::new(inner)),
            header: false,
        }
    }

    fn write(&mut self, b: &RecordBatch) -> Result<()> {
        if !self.header {
            self.w
                .write_record(b.schema().fields().iter().map(|f| f.name().as_str()))?;
            self.header = true;
        }
        for i in 0..b.num_rows() {
            let rec: Vec<String> = b.columns().iter().map(|c| cell(c.as_ref(), i)).collect();
            self.w.write_record(&rec)?;
        }
        Ok(())
    }

    fn finish(self) -> Result<W> {
        self.w
            .into_inner()
            .map_err(|e| anyhow::anyhow!("writing CSV: {e}"))?
            .into_inner()
            .map_err(|e| anyhow::anyhow!("writing CSV: {e}"))
    }
}

/// Row `i` of a column as a CSV cell: empty if null, a float as [`crate::output::float_text`]
/// writes it, a count or a text as it is.
fn cell(c: &dyn Array, i: usize) -> String {
    if c.is_null(i) {
        return String::new();
    }
    if let Some(a) = c.as_any().downcast_ref::<Float64Array>() {
        return crate::output::float_text(a.value(i), &mut zmij::Buffer::new());
    }
    if let Some(a) = c.as_any().downcast_ref::<UInt64Array>() {
        return a.value(i).to_string();
    }
    if let Some(a) = c.as_any().downcast_ref::<StringArray>() {
        return a.value(i).to_string();
    }
    String::new()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 28, N9: a merge that fails for want of space (its temporary file on /dev/full)
    /// names the file it was writing and leaves no temporary file.
    #[cfg(target_os = "linux")]
    #[test]
    fn a_merge_on_a_full_disk_names_the_file_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("samara-merge-full-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        let b = RecordBatch::try_from_iter([
            (
                "case",
                Arc::new(UInt64Array::from(vec![0u64, 1])) as arrow_array::ArrayRef,
            ),
            ("x", Arc::new(Float64Array::from(vec![1.0, 2.0])) as _),
        ])
        .unwrap();
        write_part_file(&dir.join("parts/part-000000000000.parquet"), &b, &[]).unwrap();
        assert_eq!(merge(&dir, &[]).unwrap(), 2);
        fs::remove_file(dir.join("summaries.parquet")).unwrap();
        let tmp = dir.join(format!(".summaries.parquet.{}.tmp", std::process::id()));
        std::os::unix::fs::symlink("/dev/full", &tmp).unwrap();
        let e = format!("{:#}", merge(&dir, &[]).unwrap_err());
        assert!(
            e.contains("summaries.parquet") && e.contains("No space left"),
            "{e}"
        );
        assert!(fs::symlink_metadata(&tmp).is_err(), "the temporary stayed");
        let csv_tmp = dir.join(format!(".summaries.csv.{}.tmp", std::process::id()));
        assert!(!csv_tmp.exists());
        fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_float_cell_is_the_text_of_ryu_and_a_non_finite_one_that_of_rust() {
        let values = [
            0.0,
            -0.0,
            3.0,
            20.0,
            0.1 + 0.2,
            1e-7,
            1.8608695025355e-11,
            123456789.0,
            9.5e15,
            1e16,
            -2.5e300,
            f64::MAX,
            f64::MIN_POSITIVE,
            5e-324,
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        let column: Vec<Option<f64>> = values.iter().copied().map(Some).chain([None]).collect();
        let a = Float64Array::from(column);
        // what the summary tables were written with before zmij: ryu for a finite float,
        // Rust's own text otherwise
        let mut r = ryu::Buffer::new();
        for (i, v) in values.iter().enumerate() {
            let want = if v.is_finite() {
                r.format(*v).to_string()
            } else {
                v.to_string()
            };
            assert_eq!(cell(&a, i), want, "{v:e}");
        }
        assert_eq!(cell(&a, values.len()), "");
    }
}
