//! Studies: a base scenario plus a sweep over scenario keys, run in parallel, resumable, and
//! shardable across machines (`--shard i/N`).
//!
//! A study file:
//! ```toml
//! name = "case1-mass"
//! preset = "case1"                 # or: scenario = "base.toml"
//! set = ["run.duration_s=20"]      # overrides of the base (optional)
//! mode = "grid"                    # "grid" (all combinations, default) or "zip" (paired)
//! [[sweep]]
//! key = "vehicle.moving_mass_fraction"
//! values = [0.8, 0.7, 0.6]
//! labels = ["run 1", "run 2", "run 3"]   # optional
//! ```
//! Output: `DIR/study.json` (definition fingerprint and run list), `DIR/runs/run-NNNN/` with
//! each run's files (`summary.json` last: its presence marks the run as finished), and
//! `DIR/summaries.csv` / `.parquet` with one row per finished run.

//!
//! The study model, its expansion into runs, shards, fingerprints and the parallel runner are
//! the library's (`samara::study`); this module keeps only the file, the folder, resume, the
//! writers and the progress bar.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use samara::study::{self, value_text, RunError, RunSpec, Shard, Study};
use samara::termination::TerminationKind;
use serde::{Deserialize, Serialize};

use crate::output::{parquet_bytes, progress_bar, write_atomic, write_run};
use crate::scenario_file::{self, input_error, InputError};
use crate::summaries;

/// The record kept in `DIR/study.json`.
#[derive(Debug, Serialize, Deserialize, PartialEq)]
struct Manifest {
    name: String,
    fingerprint: String,
    /// Number of runs.
    #[serde(default)]
    cases: usize,
    /// (id, label) of each run; left out for summaries-only studies, which can be large.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    runs: Vec<(String, String)>,
    /// The study file's text and folder, so `samara rerun` can rebuild any case.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    definition: Option<StoredDefinition>,
}

/// A study file as it was run.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct StoredDefinition {
    /// The file's text.
    pub text: String,
    /// The folder it was read from (relative paths in it resolve against this).
    pub dir: PathBuf,
}

/// What a finished run's `summary.json` says of its ending (all that resume reads).
#[derive(Debug, Deserialize)]
struct Finished {
    termination: TerminationKind,
}

/// Reads and expands a study file.
pub fn load(path: &Path) -> Result<(Study, StoredDefinition)> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError(format!("cannot read study {}: {e}", path.display())))?;
    let dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let study = from_text(&text, &dir, &path.display().to_string())?;
    Ok((study, StoredDefinition { text, dir }))
}

/// Expands a study file's text; relative paths resolve against `dir`.
pub fn from_text(text: &str, dir: &Path, origin: &str) -> Result<Study> {
    samara::scenario_file::study_from_text(text, dir, origin, &scenario_file::read_text)
        .map_err(scenario_file::from_library)
}

/// Case `case` of the study stored in `dir/study.json`, rebuilt from its definition and
/// checked against the stored fingerprint.
pub fn case_of(dir: &Path, case: usize) -> Result<(RunSpec, samara::scenario::Scenario)> {
    let path = dir.join("study.json");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| InputError(format!("cannot read {}: {e}", path.display())))?;
    let m: Manifest =
        serde_json::from_str(&text).with_context(|| format!("reading {}", path.display()))?;
    let Some(def) = m.definition else {
        return input_error(format!(
            "{} does not hold its study definition (written by an older samara): run the case from its study file",
            path.display()
        ));
    };
    let study = from_text(&def.text, &def.dir, &path.display().to_string())?;
    if study.fingerprint() != m.fingerprint {
        return input_error(format!(
            "the study in {} no longer expands to what ran (a file it reads has changed): fingerprint {} against {}",
            dir.display(),
            study.fingerprint(),
            m.fingerprint
        ));
    }
    let Some(spec) = study.spec(case) else {
        return input_error(format!(
            "case {case} is not in the study: it has cases 0 to {}",
            study.len().saturating_sub(1)
        ));
    };
    let scenario = spec
        .scenario
        .clone()
        .map_err(|e| InputError(format!("case {case}: {e}")))?;
    Ok((spec, scenario))
}

/// What running a study did.
#[derive(Debug, Default, PartialEq)]
pub struct Outcome {
    /// Runs computed now.
    pub computed: usize,
    /// Runs found finished and kept.
    pub skipped: usize,
    /// Runs that failed (invalid scenario or stopped early), computed now or before.
    pub failed: usize,
}

/// How to run a study.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// Continue an interrupted study.
    pub resume: bool,
    /// Run only this part.
    pub shard: Option<Shard>,
    /// Show a progress bar.
    pub progress: bool,
    /// Keep no per-run folders: one summary table, streamed in part files.
    pub summaries_only: bool,
    /// The study file as run (stored for `samara rerun`).
    pub definition: Option<StoredDefinition>,
}

/// Takes the folder for `study`: writes `study.json`, or checks that the one there is the same
/// study (refusing a changed definition, and an existing folder without --resume unless it is
/// a shard of the same study).
fn take_folder(study: &Study, out: &Path, opts: &Options) -> Result<()> {
    let manifest = Manifest {
        name: study.name.clone(),
        fingerprint: study.fingerprint(),
        cases: study.len(),
        runs: if opts.summaries_only {
            Vec::new()
        } else {
            study.runs().into_iter().map(|r| (r.id, r.label)).collect()
        },
        definition: opts.definition.clone(),
    };
    let manifest_path = out.join("study.json");
    if manifest_path.exists() {
        let old: Manifest = serde_json::from_str(&std::fs::read_to_string(&manifest_path)?)
            .with_context(|| format!("reading {}", manifest_path.display()))?;
        // shards of one study share the folder; anything else must say --resume
        let sharing = opts.shard.is_some() && old.fingerprint == manifest.fingerprint;
        if !(opts.resume || sharing) {
            return input_error(format!(
                "{} already holds study `{}`; pass --resume to continue it, or choose another --out",
                out.display(),
                old.name
            ));
        }
        if old.fingerprint != manifest.fingerprint {
            // (a changed definition is refused with or without --resume)
            return input_error(format!(
                "refusing to resume into {}: its study definition (fingerprint {}) differs from this one ({}); results would be mixed. Choose another --out",
                out.display(),
                old.fingerprint,
                manifest.fingerprint
            ));
        }
    } else {
        write_atomic(
            &manifest_path,
            serde_json::to_string_pretty(&manifest)?.as_bytes(),
        )?;
    }
    Ok(())
}

/// Runs `study` into `out`.
pub fn run_study(study: &Study, out: &Path, opts: &Options) -> Result<Outcome> {
    take_folder(study, out, opts)?;
    if opts.summaries_only {
        return run_summaries_only(study, out, opts);
    }
    let (resume, shard, progress) = (opts.resume, opts.shard, opts.progress);
    let specs = study.runs();
    let mine: Vec<&RunSpec> = specs
        .iter()
        .filter(|r| shard.is_none_or(|sh| sh.takes(r.index)))
        .collect();
    // finished runs are kept: their summary.json says how they ended
    let mut outcome = Outcome::default();
    let mut todo = Vec::with_capacity(mine.len());
    for r in mine {
        let summary = out.join("runs").join(&r.id).join("summary.json");
        if resume && summary.exists() {
            let done: Finished = serde_json::from_str(&std::fs::read_to_string(&summary)?)
                .with_context(|| format!("reading {}", summary.display()))?;
            outcome.skipped += 1;
            outcome.failed += usize::from(done.termination.is_failure());
        } else {
            todo.push(r);
        }
    }
    let bar = progress_bar(todo.len(), &study.name, progress);
    let results: Vec<Result<bool>> = study::run_parallel(
        &todo,
        |r| -> Result<bool> {
            let dir = out.join("runs").join(&r.id);
            match (study::run(r), &r.scenario) {
                (Ok(run), Ok(sc)) => {
                    // summary.json goes last: its presence marks the run as finished
                    write_run(&dir, sc, &run)?;
                    Ok(run.termination.failure().is_some())
                }
                (Err(e), _) => {
                    write_invalid(&dir, &e)?;
                    Ok(true)
                }
                (Ok(_), Err(e)) => {
                    write_invalid(&dir, &RunError::Invalid(e.clone()))?;
                    Ok(true)
                }
            }
        },
        || bar.inc(1),
    );
    bar.finish_and_clear();
    for r in results {
        outcome.computed += 1;
        outcome.failed += usize::from(r?);
    }
    write_summaries(study, out)?;
    Ok(outcome)
}

/// Summaries-only: every case's row streamed to part files (one per chunk of 512
/// consecutive cases), merged into `summaries.parquet` when the study is complete.
fn run_summaries_only(study: &Study, out: &Path, opts: &Options) -> Result<Outcome> {
    use std::collections::HashSet;

    let keys = study.keys();
    let done: HashSet<u64> = if opts.resume || opts.shard.is_some() {
        summaries::finished_cases(out)?.into_iter().collect()
    } else {
        HashSet::new()
    };
    // indices only: each case's scenario is built when it runs, so memory does not grow with
    // the number of cases
    let mut outcome = Outcome::default();
    let mut todo = (0..study.len())
        .filter(|&i| opts.shard.is_none_or(|sh| sh.takes(i)))
        .filter(|&i| !done.contains(&(i as u64)));
    let total = (0..study.len())
        .filter(|&i| opts.shard.is_none_or(|sh| sh.takes(i)))
        .count();
    outcome.skipped = done.len().min(total);
    // cases run in chunks of consecutive cases, each chunk one part file when it completes:
    // memory holds one chunk, a kill loses at most the chunk in flight, and the parts of an
    // unsharded study cover disjoint ranges, so merging them in name order sorts the table
    let bar = progress_bar(total - outcome.skipped, &study.name, opts.progress);
    let mut failed = 0usize;
    let mut chunk = Vec::with_capacity(512);
    loop {
        chunk.clear();
        chunk.extend(todo.by_ref().take(512));
        if chunk.is_empty() {
            break;
        }
        let rows: Vec<summaries::Row> = study::run_parallel(
            &chunk,
            |&i| samara::summary_record::case_row(study, i),
            || bar.inc(1),
        )
        .into_iter()
        .flatten()
        .collect();
        failed += rows.iter().filter(|r| r.failed()).count();
        outcome.computed += rows.len();
        summaries::write_part(out, &rows, &keys)?;
    }
    bar.finish_and_clear();
    outcome.failed = failed;
    if summaries::count_rows(out)? == study.len() {
        summaries::merge(
            out,
            &[
                ("samara.version", env!("CARGO_PKG_VERSION").to_string()),
                ("samara.study", study.name.clone()),
                ("samara.fingerprint", study.fingerprint()),
            ],
        )?;
    }
    Ok(outcome)
}

/// Records a run whose scenario was refused before integrating.
fn write_invalid(dir: &Path, e: &RunError) -> Result<()> {
    let v = serde_json::json!({
        "termination": TerminationKind::Invalid,
        "error": e.to_string(),
    });
    write_atomic(
        &dir.join("summary.json"),
        serde_json::to_string_pretty(&v)?.as_bytes(),
    )
}

/// Writes `summaries.csv` and `summaries.parquet` from every finished run's summary.json.
fn write_summaries(study: &Study, out: &Path) -> Result<()> {
    const NUMERIC: &[&str] = &[
        "t_final_s",
        "mean_rotation_rate_rev_s",
        "mean_coning_angle_deg",
        "descent_rate_m_s",
        "horizontal_displacement_m",
        "lateral_direction_deg",
        "glide_ratio",
        "rhs_evaluations",
        "wall_time_s",
    ];
    let mut text_rows: Vec<Vec<String>> = Vec::new();
    let mut numbers: Vec<Vec<f64>> = vec![Vec::new(); NUMERIC.len()];
    let mut index = Vec::new();
    let specs = study.runs();
    for (i, r) in specs.iter().enumerate() {
        let path = out.join("runs").join(&r.id).join("summary.json");
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        let v: serde_json::Value =
            serde_json::from_str(&text).with_context(|| format!("reading {}", path.display()))?;
        index.push((i + 1) as f64);
        let s = |k: &str| v.get(k).and_then(|x| x.as_str()).unwrap_or("").to_string();
        let mut row = vec![r.id.clone(), r.label.clone(), s("termination"), s("error")];
        row.extend(r.point.iter().map(|(_, v)| value_text(v)));
        text_rows.push(row);
        for (j, k) in NUMERIC.iter().enumerate() {
            numbers[j].push(v.get(*k).and_then(|x| x.as_f64()).unwrap_or(f64::NAN));
        }
    }
    // CSV with the text columns, Parquet with the numbers (run index ties them together)
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["run", "label", "termination", "error"];
    if let Some(first) = specs.first() {
        header.extend(first.point.iter().map(|(k, _)| k.as_str()));
    }
    header.extend(NUMERIC);
    w.write_record(&header)?;
    for (k, row) in text_rows.iter().enumerate() {
        let mut rec: Vec<String> = row.clone();
        rec.extend(numbers.iter().map(|c| c[k].to_string()));
        w.write_record(&rec)?;
    }
    write_atomic(&out.join("summaries.csv"), &w.into_inner()?)?;
    let mut names = vec!["run_index"];
    names.extend(NUMERIC);
    let mut cols = vec![index];
    cols.extend(numbers);
    let labels = text_rows
        .iter()
        .map(|r| format!("{}\t{}\t{}", r[0], r[1], r[2]))
        .collect::<Vec<_>>()
        .join("\n");
    write_atomic(
        &out.join("summaries.parquet"),
        &parquet_bytes(
            &names,
            &cols,
            &[
                ("samara.study", study.name.clone()),
                ("samara.runs", labels),
            ],
        )?,
    )?;
    Ok(())
}
