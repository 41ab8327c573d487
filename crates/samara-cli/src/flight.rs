//! One flight flown straight to its files: the samples stream to `trajectory.csv` (buffered)
//! and `trajectory.parquet` (row groups of 32 768 rows) as the integrator produces them, so
//! memory does not grow with the number of samples. The summary is computed during the
//! integration by the library's summary observer (no second pass over the files), and
//! `summary.json` is written last: its presence marks a finished run.

use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result};
use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use samara::column::Column;
use samara::observer::Observer;
use samara::scenario::Scenario;
use samara::simulation::{SetupError, Simulation};
use samara::termination::Termination;

use crate::output::{
    remove_stale_temps_of, remove_temps_of, replaced_path, sync_dir, temp_path, write_synced_temp,
};
use crate::scenario_file::InputFile;

/// The files of one run, in the order [`fly`] finishes them (summary.json last).
pub const RUN_FILES: [&str; 4] = [
    "trajectory.csv",
    "trajectory.parquet",
    "scenario.toml",
    "summary.json",
];
const TRAJECTORY_CSV: &str = RUN_FILES[0];
const TRAJECTORY_PARQUET: &str = RUN_FILES[1];
const SCENARIO_TOML: &str = RUN_FILES[2];
const SUMMARY_JSON: &str = RUN_FILES[3];

/// Rows buffered before they go to both writers (small, so the writers work while the
/// integration goes on).
const BATCH_ROWS: usize = 2048;
/// Rows per Parquet row group (the most the Parquet writer holds).
const ROW_GROUP_ROWS: usize = 32_768;
/// Batches queued for each writer thread before the integration waits for them (bounds the
/// memory when the disk is slower than the flight; a 3600-s flight outruns the disk and
/// fills the queues, a 60-s one does not: 8 put it 10 % over a 60-s flight's peak under CI's
/// load, and 2 are as fast for a default run, 22-25 ms either way, measured side by side).
const QUEUE: usize = 2;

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

/// Bytes written to a trajectory file between two hand-overs to the disk ([`WriteBehind`]).
const WRITE_BEHIND_BYTES: u64 = 256 * 1024;

/// A trajectory file whose bytes are handed to the disk as they are written (Linux:
/// `sync_file_range(SYNC_FILE_RANGE_WRITE)` starts their writeback and does not wait), so the
/// fsync that finishes the file has little left to write: the 5 MB of a 20-s run at 1 ms are
/// mostly on the disk by the end of the flight. The fsync is still what makes the file
/// durable; only when it runs at all (not under `SAMARA_NO_FSYNC`) is the writeback started.
struct WriteBehind {
    file: fs::File,
    /// Bytes written.
    written: u64,
    /// Bytes whose writeback was started.
    handed: u64,
}

impl WriteBehind {
    fn new(file: fs::File) -> Self {
        Self {
            file,
            written: 0,
            handed: 0,
        }
    }

    /// Starts the writeback of what was written since the last call.
    fn hand_over(&mut self) {
        #[cfg(target_os = "linux")]
        if crate::output::durable() && self.written > self.handed {
            use std::os::fd::AsRawFd;
            let (from, len) = (self.handed, self.written - self.handed);
            if let (Ok(from), Ok(len)) = (i64::try_from(from), i64::try_from(len)) {
                // SAFETY: a system call on the file's open descriptor, touching no memory of
                // this process. Its result is ignored: it only starts the writeback early,
                // and a failed write of these bytes comes back from the fsync
                let _ = unsafe {
                    libc::sync_file_range(
                        self.file.as_raw_fd(),
                        from,
                        len,
                        libc::SYNC_FILE_RANGE_WRITE,
                    )
                };
            }
        }
        self.handed = self.written;
    }

    /// Syncs the file (unless `SAMARA_NO_FSYNC`).
    fn sync(&self, path: &Path) -> Result<()> {
        if crate::output::durable() {
            self.file
                .sync_all()
                .with_context(|| format!("syncing {}", path.display()))?;
        }
        Ok(())
    }
}

impl Write for WriteBehind {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.written += n as u64;
        if self.written - self.handed >= WRITE_BEHIND_BYTES {
            self.hand_over();
        }
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}

/// A block of samples, row by row (each row all the columns), shared by both writers: the
/// flight's thread only appends each sample's row to it, and each writer reads it its own
/// way (the CSV row by row, the Parquet file column by column).
type Rows = Arc<Vec<f64>>;

/// A trajectory file being written from blocks of samples.
trait Encode: Send {
    /// Writes one block.
    fn batch(&mut self, rows: &[f64]) -> Result<()>;
    /// Finishes the file and syncs it (unless `SAMARA_NO_FSYNC`).
    fn finish(self: Box<Self>) -> Result<()>;
}

/// The CSV file: the header, then each batch's rows formatted and written.
struct CsvFile {
    file: WriteBehind,
    text: Vec<u8>,
    path: PathBuf,
    columns: usize,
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
struct ParquetFile {
    writer: ArrowWriter<BufWriter<WriteBehind>>,
    path: PathBuf,
    schema: Arc<Schema>,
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

/// Where a file's batches go: to its own thread (formatting and compressing while the
/// integration goes on), or written at once in the flight's thread (a study's runs, which
/// the study already runs in parallel on every core).
enum Sink {
    Thread {
        tx: Option<std::sync::mpsc::SyncSender<Rows>>,
        done: Option<std::thread::JoinHandle<Result<()>>>,
    },
    Inline(Option<Box<dyn Encode>>),
}

impl Sink {
    fn new(name: &'static str, mut file: Box<dyn Encode>, threaded: bool) -> Result<Self> {
        if !threaded {
            return Ok(Self::Inline(Some(file)));
        }
        let (tx, rx) = std::sync::mpsc::sync_channel::<Rows>(QUEUE);
        let done = std::thread::Builder::new()
            .name(format!("samara-{name}"))
            .spawn(move || {
                for b in rx {
                    file.batch(&b)?;
                }
                file.finish()
            })
            .with_context(|| format!("starting the {name} writer"))?;
        Ok(Self::Thread {
            tx: Some(tx),
            done: Some(done),
        })
    }

    /// Writes or queues a batch; false if the writer has stopped (its error comes with
    /// `close`).
    fn send(&mut self, b: &Rows) -> Result<bool> {
        match self {
            Self::Thread { tx, .. } => Ok(tx.as_ref().is_some_and(|tx| tx.send(b.clone()).is_ok())),
            Self::Inline(Some(f)) => f.batch(b).map(|()| true),
            Self::Inline(None) => Ok(false),
        }
    }

    /// Finishes the file (waits for its writer).
    fn close(&mut self) -> Result<()> {
        match self {
            Self::Thread { tx, done } => {
                *tx = None;
                match done.take().map(std::thread::JoinHandle::join) {
                    None => Ok(()),
                    Some(Ok(r)) => r,
                    Some(Err(_)) => Err(anyhow::anyhow!("a trajectory writer thread panicked")),
                }
            }
            Self::Inline(f) => f.take().map_or(Ok(()), Encode::finish),
        }
    }
}

impl Drop for Sink {
    fn drop(&mut self) {
        // never leave a thread writing a file that is about to be removed
        if let Self::Thread { .. } = self {
            let _ = self.close();
        }
    }
}

/// An earlier run's files moved aside in its folder (run --force, rerun): each file's name
/// and where it waits, in the order they were moved (summary.json first).
type Aside = Vec<(PathBuf, PathBuf)>;

/// Takes an earlier run out of `dir` once the new one is written (its files wait under
/// temporary names): its `summary.json` first, so the folder no longer holds a finished
/// run, then those of `names` that are there, each renamed to its [`replaced_path`] (quick)
/// and recorded in `aside` (also when a later one fails, so [`put_back`] can restore them).
/// The moved files are removed by [`remove_files`] once the new run is in place: freeing a
/// synced 5 MB file waits for the file system (3 to 13 ms measured on a busy ext4), better
/// done in a thread beside the folder's last sync than inside a rename over it.
fn move_earlier_aside(dir: &Path, names: &[&str], aside: &mut Aside) -> Result<()> {
    for name in std::iter::once(&SUMMARY_JSON).chain(names) {
        let (path, old) = (dir.join(name), replaced_path(&dir.join(name)));
        match fs::rename(&path, &old) {
            Ok(()) => aside.push((path, old)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e).with_context(|| format!("moving aside {}", path.display())),
        }
    }
    Ok(())
}

/// Renames the files of [`move_earlier_aside`] back, over any new file put in their place
/// (summary.json last, so the run is finished again only when its files are back). Returns
/// false if one could not be put back (it stays under its temporary name).
fn put_back(aside: &Aside) -> bool {
    let mut all = true;
    for (path, old) in aside.iter().rev() {
        all &= fs::rename(old, path).is_ok();
    }
    if all && crate::output::durable() {
        if let Some(dir) = aside.first().and_then(|(p, _)| p.parent()) {
            let _ = sync_dir(dir);
        }
    }
    all
}

/// Removes the files moved aside, each in a thread of its own if `threaded` (the caller
/// joins them), else one after the other. Right after the new run's syncs each removal waits
/// for the file system's journal (3 to 8 ms each, measured on a busy ext4): side by side they
/// wait together (a forced default run, interleaved with one removing them in turn: median
/// 62 ms against 80). A file it fails to remove is a stale temporary file, which a study's
/// resume removes.
fn remove_files(aside: Aside, threaded: bool) -> Vec<std::thread::JoinHandle<()>> {
    let mut removing = Vec::new();
    for (_, old) in aside {
        let spawned = threaded
            .then(|| {
                let path = old.clone();
                std::thread::Builder::new()
                    .name("samara-remove".into())
                    .spawn(move || {
                        let _ = fs::remove_file(path);
                    })
                    .ok()
            })
            .flatten();
        match spawned {
            Some(job) => removing.push(job),
            // no thread: removed here
            None => {
                let _ = fs::remove_file(old);
            }
        }
    }
    removing
}

/// `scenario.toml`'s temporary file: known before the flight, so with writer threads it is
/// written and synced by a thread of its own while the flight goes on (its fsync off the
/// end of the run), else in the flight's thread when the trajectory files are finished.
enum ScenarioFile {
    Pending(PathBuf, Vec<u8>),
    Thread(std::thread::JoinHandle<Result<()>>),
    Done,
}

impl ScenarioFile {
    /// Starts writing it in its own thread (if still pending).
    fn start(&mut self) -> Result<()> {
        if let Self::Pending(path, bytes) = std::mem::replace(self, Self::Done) {
            let job = std::thread::Builder::new()
                .name("samara-scenario".into())
                .spawn(move || write_synced_temp(&path, &bytes))
                .context("starting the scenario.toml writer")?;
            *self = Self::Thread(job);
        }
        Ok(())
    }

    /// Writes it now, or waits for its thread.
    fn finish(&mut self) -> Result<()> {
        match std::mem::replace(self, Self::Done) {
            Self::Pending(path, bytes) => write_synced_temp(&path, &bytes),
            Self::Thread(job) => job
                .join()
                .unwrap_or_else(|_| Err(anyhow::anyhow!("the scenario.toml writer panicked"))),
            Self::Done => Ok(()),
        }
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

/// Streams samples to the two trajectory files (temporary until [`TrajectoryWriter::finish`]),
/// each written by its own thread: the CSV text is formatted and the Parquet pages encoded
/// and compressed while the integration goes on.
struct TrajectoryWriter<'a> {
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
    fn new(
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
    fn finish(&mut self, also: impl FnOnce() -> Result<()>) -> Result<usize> {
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
    fn rename(&self) -> Result<()> {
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

/// How [`fly_with`] writes a flight.
#[derive(Debug, Clone, Copy)]
pub struct FlyOptions {
    /// Write `trajectory.csv` and `trajectory.parquet` (false: only `scenario.toml` and
    /// `summary.json`, whose end state and metrics need no samples).
    pub trajectory: bool,
    /// Write each trajectory file in its own thread while the flight goes on (for one flight;
    /// a study's runs already fill the cores).
    pub writer_threads: bool,
}

impl Default for FlyOptions {
    fn default() -> Self {
        Self {
            trajectory: true,
            writer_threads: true,
        }
    }
}

/// The most output samples a flight of `scenario` can have: every interval of its duration,
/// the first and the final state.
fn expected_samples(scenario: &Scenario) -> usize {
    let (d, dt) = (scenario.run.duration_s, scenario.run.output_interval_s);
    if dt > 0.0 && d.is_finite() {
        // bounded by run.max_output_samples, checked before any flight
        (d / dt).ceil().min(1e12) as usize + 2
    } else {
        2
    }
}

/// Turns the output of `scenario` on if it is off (`run.output_interval_s = 0`: the first and
/// the last state only), for a rerun "with full output": the default interval (1 ms), or the
/// finest that `run.max_output_samples` allows over `run.duration_s`. Returns the interval
/// set, `None` if the output was already on (or `run.max_output_samples` = 2 allows no
/// more). The flight itself is unchanged (samples come from the dense output, not from extra
/// steps).
pub fn full_output(scenario: &mut Scenario) -> Option<f64> {
    let run = &mut scenario.run;
    if run.output_interval_s > 0.0 || run.max_output_samples < 3 {
        return None;
    }
    let default = samara::scenario::RunSettings::default().output_interval_s;
    run.output_interval_s = default.max(run.finest_output_interval_s());
    Some(run.output_interval_s)
}

/// [`fly_with`] with the default options (both trajectory files, each by its own thread), as
/// `run` and `rerun` fly into a folder of the user's: once the new run is in place, the
/// temporary run files an earlier process left there when it was killed are removed
/// ([`remove_stale_temps_of`]; the folder holds a whole run, so they are nobody's). A study
/// flies its cases by [`fly_with`] and clears its own folder's temporaries on resume.
///
/// # Errors
/// As [`fly_with`].
pub fn fly(
    dir: &Path,
    scenario: &Scenario,
    inputs: &[InputFile],
    metadata: &[(&str, String)],
    stamp: &[(&str, serde_json::Value)],
) -> Result<std::result::Result<Flown, SetupError>> {
    let flown = fly_with(
        dir,
        scenario,
        inputs,
        metadata,
        stamp,
        FlyOptions::default(),
    )?;
    if flown.is_ok() {
        remove_stale_temps_of(dir, &RUN_FILES);
    }
    Ok(flown)
}

/// Flies `scenario` into `dir`: `trajectory.csv` and `trajectory.parquet` streamed as the run
/// goes, then `scenario.toml`, then `summary.json` (with the `stamp` entries added), each
/// atomic and (unless `SAMARA_NO_FSYNC` is set) synced with its folder before the next.
/// An earlier run in `dir` (run --force, rerun) stays whole until the new run's files are
/// all written and synced under temporary names; then it is moved aside (`summary.json`
/// first), the new files renamed into place, and the earlier files removed once the new
/// `summary.json` is in place. A failure before that puts the earlier run back and says so
/// in the error. Returns the scenario's setup error as the inner error (nothing is written
/// then), and any I/O error as the outer one (temporary files are removed).
pub fn fly_with(
    dir: &Path,
    scenario: &Scenario,
    inputs: &[InputFile],
    metadata: &[(&str, String)],
    stamp: &[(&str, serde_json::Value)],
    opts: FlyOptions,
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
    let mut writer = TrajectoryWriter::new(
        dir,
        &meta,
        opts.writer_threads,
        expected_samples(scenario),
        scenario_toml.into_bytes(),
    );
    let mut none = ();
    let observer: &mut dyn Observer = if opts.trajectory {
        &mut writer
    } else {
        &mut none
    };
    let run = match Simulation::new(scenario)
        .observer(observer)
        .record(false)
        .run()
    {
        Ok(run) => run,
        Err(e) => {
            drop(writer);
            remove_temps_of(dir, &RUN_FILES);
            return Ok(Err(e));
        }
    };
    let names = run.trajectory.names.clone();
    // the earlier run's files while they are moved aside, and whether the new summary.json
    // is in place (until then a failure puts the earlier run back)
    let mut aside = Aside::new();
    let mut placed = false;
    let result = (|| -> Result<Flown> {
        // scenario.toml (during the flight, with writer threads) and summary.json are
        // written and synced while the trajectory writers finish; then the three others are
        // renamed into place and their folder synced, and only then does summary.json appear
        // (its presence marks the run as finished, so it must not outrun the files it vouches
        // for)
        let mut value = samara::summary_record::summary_value(
            &run.flight,
            &run.termination,
            &run.events,
            &names,
            &run.final_row,
        );
        for (k, v) in stamp {
            value[*k] = v.clone();
        }
        let summary_text = serde_json::to_string_pretty(&value)?;
        let scenario_path = dir.join(SCENARIO_TOML);
        let summary_path = dir.join(SUMMARY_JSON);
        fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let samples =
            writer.finish(|| write_synced_temp(&summary_path, summary_text.as_bytes()))?;
        // the new run is written: only now is an earlier run in the folder (run --force,
        // rerun) taken out, its summary.json first; from here until the new one is in place
        // the folder holds no finished run, and a failure puts the earlier one back
        // all of the earlier run's files, also those the new run does not write (a run
        // without a trajectory over one with it must not leave the old trajectory beside
        // its summary)
        let earlier: Vec<&str> = RUN_FILES
            .into_iter()
            .filter(|&n| n != SUMMARY_JSON)
            .collect();
        move_earlier_aside(dir, &earlier, &mut aside)?;
        writer.rename()?;
        let place = |path: &Path| {
            fs::rename(temp_path(path), path)
                .with_context(|| format!("renaming into {}", path.display()))
        };
        place(&scenario_path)?;
        let durable = crate::output::durable();
        if durable {
            sync_dir(dir)?;
        }
        place(&summary_path)?;
        placed = true;
        // the earlier files are removed while the folder is synced
        let removing = remove_files(std::mem::take(&mut aside), opts.writer_threads);
        if durable {
            sync_dir(dir)?;
        }
        for r in removing {
            let _ = r.join();
        }
        Ok(Flown {
            termination: run.termination.clone(),
            samples,
            summary: value,
        })
    })();
    result.map(Ok).map_err(|e| {
        drop(writer);
        if !placed && !put_back(&aside) {
            // the earlier run's files stay where they are, under their temporary names
            return e.context(format!(
                "no new run in {}, and the earlier run's files could not be put back: they are \
                 its .NAME.{}.replaced.tmp files",
                dir.display(),
                std::process::id()
            ));
        }
        remove_temps_of(dir, &RUN_FILES);
        if !placed && dir.join(SUMMARY_JSON).is_file() {
            // the summary.json there is the earlier run's: it is whole again
            e.context(format!(
                "no new run in {} (the earlier run there is kept)",
                dir.display()
            ))
        } else {
            e
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::Array;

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
}
