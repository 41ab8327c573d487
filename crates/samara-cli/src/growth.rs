//! Growth and retries of a `--summaries-only` study.
//!
//! Every row of a part file carries its run's fingerprint (column
//! [`summaries::RUN_FINGERPRINT`]) and every part file the fingerprint of the study definition
//! that wrote it (`samara.fingerprint` in its metadata). A study resumed with a changed
//! definition moves the parts of the earlier one to `DIR/previous/K-FINGERPRINT/parts/`
//! ([`retire_parts`]); a case of the new definition whose run fingerprint is among their rows
//! ([`PreviousRows`]) takes that row instead of flying again: its outcome and metrics byte for
//! byte, its case, run id, label, seed and values from the new definition. `--retry-failed`
//! flies the failed and invalid cases again and replaces their rows where they are
//! ([`retry_failed`]).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result};
use arrow_array::{Array, ArrayRef, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use samara::study::{RunSpec, Shard, Study};

use crate::scenario_file::input_error;
use crate::summaries::{self, Keys, Row, RUN_FINGERPRINT};

/// The part file metadata key holding the fingerprint of the definition that wrote it.
pub const STUDY_KEY: &str = "samara.fingerprint";

/// `b` with the run fingerprints as its last column.
pub fn with_fingerprints(b: &RecordBatch, fps: &[String]) -> Result<RecordBatch> {
    let mut fields: Vec<Field> = b
        .schema()
        .fields()
        .iter()
        .map(|f| f.as_ref().clone())
        .collect();
    fields.push(
        Field::new(RUN_FINGERPRINT, DataType::Utf8, false)
            .with_metadata(HashMap::from([("unit".to_string(), "-".to_string())])),
    );
    let mut cols = b.columns().to_vec();
    cols.push(Arc::new(StringArray::from_iter_values(fps)));
    Ok(RecordBatch::try_new(Arc::new(Schema::new(fields)), cols)?)
}

/// The rows of flown cases as one part batch (in the given order), with their fingerprints.
pub fn flown_batch(rows: &[(Row, String)], keys: &Keys) -> Result<RecordBatch> {
    let (rows, fps): (Vec<Row>, Vec<String>) = rows.iter().cloned().unzip();
    with_fingerprints(&summaries::batch(&rows, keys)?, &fps)
}

/// The fingerprint of the definition that wrote a part file (None for parts of an older
/// samara, which wrote none).
fn part_study(path: &Path) -> Result<Option<String>> {
    Ok(summaries::open_parquet(path)?
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .and_then(|kv| kv.iter().find(|k| k.key == STUDY_KEY))
        .and_then(|k| k.value.clone()))
}

/// Where the files of earlier definition `fp` go: `DIR/previous/K-FP`, K its (last) position
/// in `earlier` from 1.
pub fn generation_dir(out: &Path, earlier: &[String], fp: &str) -> Option<PathBuf> {
    let k = earlier.iter().rposition(|e| e == fp)? + 1;
    Some(out.join("previous").join(format!("{k}-{fp}")))
}

/// Moves every part file written by an earlier definition of the study (`earlier`) to its
/// generation's `previous/K-FP/parts/`, keeping those of the `current` one; refuses (exit 2)
/// a folder holding a part of another study. A part of an older samara carries no study
/// fingerprint: it is kept as the current definition's, unless `unstamped` names the
/// definition the folder grows from now (then it moves with that one's parts; its rows have
/// no run fingerprints either, so no case takes them and they fly again). Returns the number
/// moved.
pub fn retire_parts(
    out: &Path,
    current: &str,
    earlier: &[String],
    unstamped: Option<&str>,
) -> Result<usize> {
    let mut moved = 0;
    for p in summaries::parts(out)? {
        let Some(fp) = part_study(&p)?.or_else(|| unstamped.map(str::to_string)) else {
            continue;
        };
        if fp == current {
            continue;
        }
        let Some(generation) = generation_dir(out, earlier, &fp) else {
            return input_error(format!(
                "{} was written by another study (fingerprint {fp}, not this folder's {current}): results would be mixed; choose another --out",
                p.display()
            ));
        };
        let dir = generation.join("parts");
        std::fs::create_dir_all(&dir)?;
        let name = p.file_name().context("a part file has a name")?;
        std::fs::rename(&p, dir.join(name))
            .with_context(|| format!("moving {} to {}", p.display(), dir.display()))?;
        moved += 1;
    }
    Ok(moved)
}

/// A row of an earlier definition's part file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Found {
    part: u32,
    row: u32,
    /// Its flight failed or it was refused.
    pub failed: bool,
    /// It was refused before integrating.
    pub invalid: bool,
}

/// The rows of earlier definitions of a study (`DIR/previous/*/parts/`), by run fingerprint:
/// 16 bytes a row (the fingerprint, the part, the row and how it ended), in one vector
/// sorted by fingerprint and sized from the parts' footers, so 10^6 earlier rows take 16 MB.
#[derive(Debug, Default)]
pub struct PreviousRows {
    parts: Vec<PathBuf>,
    index: Vec<Entry>,
}

/// One indexed row: its run fingerprint, its part, and its row with the two flags of
/// [`Found`] in the top bits.
#[derive(Debug, Clone, Copy)]
struct Entry {
    fp: u64,
    part: u32,
    row_flags: u32,
}

const FAILED_BIT: u32 = 1 << 31;
const INVALID_BIT: u32 = 1 << 30;
/// The most rows a part may have (its row number shares 32 bits with the flags).
const MAX_PART_ROWS: usize = 1 << 30;

/// The hexadecimal fingerprint as a number (the index holds 8 bytes a row, not a string).
fn fp_key(fp: &str) -> Option<u64> {
    u64::from_str_radix(fp, 16).ok()
}

/// The columns a reused row takes from its earlier part: the outcome and every metric, from
/// `termination` on, as the table of `keys` has them (name and type).
fn outcome_fields(keys: &Keys) -> Result<Vec<Field>> {
    let schema = summaries::batch(&[], keys)?.schema();
    let start = schema.index_of("termination")?;
    Ok(schema.fields()[start..]
        .iter()
        .map(|f| f.as_ref().clone())
        .collect())
}

/// A part file's rows as one batch.
fn read_part(path: &Path) -> Result<RecordBatch> {
    let batches = summaries::read_batches(path)?;
    let schema = batches.first().context("an empty part")?.schema();
    Ok(arrow_select::concat::concat_batches(&schema, &batches)?)
}

fn column<'a, T: 'static>(b: &'a RecordBatch, name: &str, path: &Path) -> Result<&'a T> {
    b.column_by_name(name)
        .and_then(|c| c.as_any().downcast_ref::<T>())
        .with_context(|| format!("{}: no {name} column", path.display()))
}

impl PreviousRows {
    /// Indexes the rows of every earlier part whose outcome columns match the table of `keys`
    /// (parts of an older samara with other columns, or without run fingerprints, are left
    /// out: their cases fly again). Only the fingerprint and termination columns are read.
    pub fn scan(out: &Path, keys: &Keys) -> Result<Self> {
        let want = outcome_fields(keys)?;
        let mut found = Self::default();
        let Ok(generations) = std::fs::read_dir(out.join("previous")) else {
            return Ok(found);
        };
        let mut files = Vec::new();
        for g in generations {
            let dir = g?.path().join("parts");
            if let Ok(entries) = std::fs::read_dir(&dir) {
                for e in entries {
                    let p = e?.path();
                    if p.extension().is_some_and(|x| x == "parquet") {
                        files.push(p);
                    }
                }
            }
        }
        files.sort();
        // the parts that fit, from their footers, and the room their rows need
        let mut fitting = Vec::new();
        let mut rows = 0usize;
        for p in files {
            let builder = summaries::open_parquet(&p)?;
            let schema = builder.schema();
            let fits = want.iter().all(|f| {
                schema
                    .field_with_name(f.name())
                    .is_ok_and(|g| g.data_type() == f.data_type())
            }) && schema
                .field_with_name(RUN_FINGERPRINT)
                .is_ok_and(|f| f.data_type() == &DataType::Utf8);
            if fits {
                let n = builder.metadata().file_metadata().num_rows() as usize;
                if n > MAX_PART_ROWS {
                    return input_error(format!(
                        "{}: {n} rows, more than the {MAX_PART_ROWS} a part may have",
                        p.display()
                    ));
                }
                rows += n;
                fitting.push(p);
            }
        }
        found.index.reserve_exact(rows);
        for p in fitting {
            let builder = summaries::open_parquet(&p)?;
            let mask = parquet::arrow::ProjectionMask::columns(
                builder.parquet_schema(),
                [RUN_FINGERPRINT, "termination"],
            );
            let b = {
                let batches = builder
                    .with_projection(mask)
                    .build()?
                    .collect::<Result<Vec<_>, _>>()
                    .with_context(|| format!("reading {}", p.display()))?;
                let schema = batches.first().context("an empty part")?.schema();
                arrow_select::concat::concat_batches(&schema, &batches)?
            };
            let fps = column::<StringArray>(&b, RUN_FINGERPRINT, &p)?;
            let termination = column::<StringArray>(&b, "termination", &p)?;
            let part = found.parts.len() as u32;
            for row in 0..b.num_rows().min(MAX_PART_ROWS) {
                let Some(fp) = fps.is_valid(row).then(|| fp_key(fps.value(row))).flatten() else {
                    continue;
                };
                let (failed, invalid) =
                    summaries::ended(summaries::termination_at(termination, row));
                let flags =
                    if failed { FAILED_BIT } else { 0 } | if invalid { INVALID_BIT } else { 0 };
                found.index.push(Entry {
                    fp,
                    part,
                    row_flags: row as u32 | flags,
                });
            }
            found.parts.push(p);
        }
        // by fingerprint; of rows with one fingerprint the last read (the latest generation's)
        // first, and only it kept. In place: no second copy of the index.
        found.index.sort_unstable_by(|a, b| {
            a.fp.cmp(&b.fp).then(b.part.cmp(&a.part)).then(
                (b.row_flags & !(FAILED_BIT | INVALID_BIT))
                    .cmp(&(a.row_flags & !(FAILED_BIT | INVALID_BIT))),
            )
        });
        found.index.dedup_by_key(|e| e.fp);
        found.index.shrink_to_fit();
        Ok(found)
    }

    /// The earlier row of the run with fingerprint `fp`.
    pub fn find(&self, fp: &str) -> Option<Found> {
        let key = fp_key(fp)?;
        let i = self.index.binary_search_by_key(&key, |e| e.fp).ok()?;
        let e = self.index[i];
        Some(Found {
            part: e.part,
            row: e.row_flags & !(FAILED_BIT | INVALID_BIT),
            failed: e.row_flags & FAILED_BIT != 0,
            invalid: e.row_flags & INVALID_BIT != 0,
        })
    }

    /// The rows of the runs `picks` (each with where its earlier row is) as one part batch:
    /// case, run, label, seed and values from the spec, everything from `termination` on
    /// (and the fingerprint) from the earlier row, unchanged.
    pub fn rows(&self, picks: &[(RunSpec, Found)], keys: &Keys) -> Result<RecordBatch> {
        let heads: Vec<Row> = picks
            .iter()
            .map(|(spec, _)| Row {
                case: spec.index as u64,
                run: spec.id.clone(),
                label: spec.label.clone(),
                seed: spec.seed,
                values: spec.point.iter().map(|(_, v)| v.clone()).collect(),
                summary: None,
                invalid: None,
            })
            .collect();
        let shell = summaries::batch(&heads, keys)?;
        let mut slot_of: HashMap<u32, usize> = HashMap::new();
        let mut sources = Vec::new();
        for (_, f) in picks {
            if let std::collections::hash_map::Entry::Vacant(e) = slot_of.entry(f.part) {
                e.insert(sources.len());
                sources.push(read_part(&self.parts[f.part as usize])?);
            }
        }
        let indices: Vec<(usize, usize)> = picks
            .iter()
            .map(|(_, f)| (slot_of[&f.part], f.row as usize))
            .collect();
        let schema = shell.schema();
        let start = schema.index_of("termination")?;
        let mut cols: Vec<ArrayRef> = shell.columns()[..start].to_vec();
        let taken = |name: &str| -> Result<ArrayRef> {
            let arrays: Vec<&dyn Array> = sources
                .iter()
                .map(|b| b.column_by_name(name).map(|c| c.as_ref()))
                .collect::<Option<_>>()
                .with_context(|| format!("an earlier part has no {name} column"))?;
            Ok(arrow_select::interleave::interleave(&arrays, &indices)?)
        };
        for f in &schema.fields()[start..] {
            let mut c = taken(f.name())?;
            if !f.is_nullable() && c.null_count() > 0 {
                // a null termination (a part not of this samara) is written as what it
                // counts as: `invalid` (see summaries::ended)
                let text = c
                    .as_any()
                    .downcast_ref::<StringArray>()
                    .with_context(|| format!("an earlier part's {} is not text", f.name()))?;
                c = Arc::new(StringArray::from_iter_values(
                    text.iter().map(|x| x.unwrap_or("invalid")),
                ));
            }
            cols.push(c);
        }
        let b = RecordBatch::try_new(schema, cols)?;
        let fps = taken(RUN_FINGERPRINT)?;
        let fps = fps
            .as_any()
            .downcast_ref::<StringArray>()
            .context("run fingerprints are text")?;
        let fps: Vec<String> = fps
            .iter()
            .map(|x| x.unwrap_or_default().to_string())
            .collect();
        with_fingerprints(&b, &fps)
    }
}

/// Rows sorted by case.
pub fn sorted_by_case(b: &RecordBatch) -> Result<RecordBatch> {
    let case = column::<UInt64Array>(b, "case", Path::new("a part"))?;
    let mut order: Vec<u32> = (0..b.num_rows() as u32).collect();
    order.sort_by_key(|&i| case.value(i as usize));
    Ok(arrow_select::take::take_record_batch(
        b,
        &arrow_array::UInt32Array::from(order),
    )?)
}

/// Flies every failed or invalid case of the part files (of `shard`'s cases) again and
/// replaces its row where it is: each part is read again and rewritten (atomically) under the
/// folder's study lock `guard`, so shards retrying at once never lose one another's rows. A
/// kill leaves every part either as it was or with its retried rows. Returns the number of
/// cases flown again.
pub fn retry_failed(
    study: &Study,
    out: &Path,
    shard: Option<Shard>,
    keys: &Keys,
    meta: &[(&str, String)],
    guard: &Path,
) -> Result<usize> {
    let mut retried = 0;
    let mut group: Vec<(PathBuf, Vec<u64>)> = Vec::new();
    let mut pending = 0;
    let parts = summaries::parts(out)?;
    for (n, p) in parts.iter().enumerate() {
        let b = read_part(p)?;
        let case = column::<UInt64Array>(&b, "case", p)?;
        let termination = column::<StringArray>(&b, "termination", p)?;
        let failed: Vec<u64> = (0..b.num_rows())
            .filter(|&i| summaries::ended(summaries::termination_at(termination, i)).0)
            .map(|i| case.value(i))
            .filter(|&c| shard.is_none_or(|sh| sh.takes(c as usize)))
            .collect();
        if !failed.is_empty() {
            pending += failed.len();
            group.push((p.clone(), failed));
        }
        if pending >= 512 || (n + 1 == parts.len() && pending > 0) {
            retried += replace_rows(study, &group, keys, meta, guard)?;
            group.clear();
            pending = 0;
        }
    }
    Ok(retried)
}

/// Flies `specs` (each with its run fingerprint) through the library's runner
/// ([`samara::fleet::Fleet`]: the batchable ones four to a set of SIMD lanes, chunks over the
/// current rayon pool), calling `done(n)` as `n` more land; the rows come back in order, each
/// with its fingerprint.
pub fn fly(specs: Vec<(RunSpec, String)>, done: impl Fn(usize) + Sync) -> Vec<(Row, String)> {
    let (specs, fps): (Vec<RunSpec>, Vec<String>) = specs.into_iter().unzip();
    let rows = samara::fleet::Fleet::new().progress(&done).spec_rows(specs);
    rows.into_iter().zip(fps).collect()
}

/// Flies the cases of `group` and writes each part with their new rows in place.
fn replace_rows(
    study: &Study,
    group: &[(PathBuf, Vec<u64>)],
    keys: &Keys,
    meta: &[(&str, String)],
    guard: &Path,
) -> Result<usize> {
    let cases: Vec<usize> = group
        .iter()
        .flat_map(|(_, c)| c.iter().map(|&c| c as usize))
        .collect();
    let specs: Vec<(RunSpec, String)> = cases
        .iter()
        .filter_map(|&i| study.spec(i))
        .map(|spec| {
            let fp = spec.fingerprint();
            (spec, fp)
        })
        .collect();
    let flown = fly(specs, |_| {});
    let by_case: HashMap<u64, usize> = flown
        .iter()
        .enumerate()
        .map(|(j, (r, _))| (r.case, j))
        .collect();
    let new = flown_batch(&flown, keys)?;
    for (path, _) in group {
        let lock = crate::run_folder::open_lock(guard)?;
        lock.lock()?;
        let old = read_part(path)?;
        let case = column::<UInt64Array>(&old, "case", path)?;
        // the new rows' columns in the old part's order (a part of an older samara may lack
        // the fingerprint column)
        let indices: Vec<(usize, usize)> = (0..old.num_rows())
            .map(|i| match by_case.get(&case.value(i)) {
                Some(&j) => (1, j),
                None => (0, i),
            })
            .collect();
        let mut cols = Vec::with_capacity(old.num_columns());
        for f in old.schema().fields() {
            let theirs = new.column_by_name(f.name()).with_context(|| {
                format!("{}: column {} is not the table's", path.display(), f.name())
            })?;
            let ours = old
                .column_by_name(f.name())
                .context("a column of the part")?;
            cols.push(arrow_select::interleave::interleave(
                &[ours.as_ref(), theirs.as_ref()],
                &indices,
            )?);
        }
        let b = RecordBatch::try_new(old.schema(), cols)?;
        summaries::write_part_file(path, &b, meta)?;
        drop(lock);
    }
    Ok(flown.len())
}
