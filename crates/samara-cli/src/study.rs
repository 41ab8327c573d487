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

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use indicatif::{ParallelProgressIterator, ProgressBar, ProgressStyle};
use rayon::prelude::*;
use samara::scenario::Scenario;
use samara::simulation::simulate;
use serde::{Deserialize, Serialize};

use crate::output::{parquet_bytes, write_atomic, write_run};
use crate::scenario_file::{self, input_error, InputError};

/// One swept key.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// Dotted scenario key, e.g. `actuator.t1_s`.
    pub key: String,
    /// Values, any TOML type the key takes.
    pub values: Vec<toml::Value>,
    /// Optional legend labels, one per value.
    #[serde(default)]
    pub labels: Vec<String>,
}

/// How several sweeps combine.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq, Default)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Every combination.
    #[default]
    Grid,
    /// The i-th values of every sweep together.
    Zip,
}

/// A study file.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Study name.
    pub name: String,
    /// Base preset.
    #[serde(default)]
    pub preset: Option<String>,
    /// Base scenario file (relative to the study file).
    #[serde(default)]
    pub scenario: Option<PathBuf>,
    /// Overrides of the base, `key=value`.
    #[serde(default)]
    pub set: Vec<String>,
    /// How sweeps combine.
    #[serde(default)]
    pub mode: Mode,
    /// The sweeps.
    #[serde(default)]
    pub sweep: Vec<Sweep>,
}

/// One run of a study.
#[derive(Debug, Clone)]
pub struct RunSpec {
    /// `run-0001` ...
    pub id: String,
    /// Legend label.
    pub label: String,
    /// The swept (key, value) pairs.
    pub point: Vec<(String, String)>,
    /// The scenario, or the reason it is invalid.
    pub scenario: Result<Scenario, String>,
}

/// A study expanded into runs.
#[derive(Debug, Clone)]
pub struct Study {
    /// Name.
    pub name: String,
    /// Runs in order.
    pub runs: Vec<RunSpec>,
}

/// The record kept in `DIR/study.json`.
#[derive(Debug, Serialize, Deserialize, PartialEq)]
struct Manifest {
    name: String,
    fingerprint: String,
    runs: Vec<(String, String)>,
}

fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

impl Study {
    /// Reads and expands a study file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| InputError(format!("cannot read study {}: {e}", path.display())))?;
        let file: StudyFile = {
            let de = toml::Deserializer::parse(&text)
                .map_err(|e| InputError(format!("{}: {e}", path.display())))?;
            serde_path_to_error::deserialize(de).map_err(|e| {
                InputError(format!(
                    "{}: key `{}`: {}",
                    path.display(),
                    e.path(),
                    e.inner()
                ))
            })?
        };
        let base_dir = path.parent().unwrap_or(Path::new("."));
        Self::expand(&file, base_dir)
    }

    /// Expands a study definition into its runs.
    pub fn expand(file: &StudyFile, base_dir: &Path) -> Result<Self> {
        let scenario_path = file.scenario.as_ref().map(|p| base_dir.join(p));
        let base =
            scenario_file::load(file.preset.as_deref(), scenario_path.as_deref(), &file.set)?;
        let base_table = scenario_file::scenario_table(&base)?;
        for (i, s) in file.sweep.iter().enumerate() {
            if s.values.is_empty() {
                return input_error(format!("sweep[{i}] ({}): `values` is empty", s.key));
            }
            if !s.labels.is_empty() && s.labels.len() != s.values.len() {
                return input_error(format!(
                    "sweep[{i}] ({}): {} labels for {} values",
                    s.key,
                    s.labels.len(),
                    s.values.len()
                ));
            }
        }
        // index tuples into the sweeps
        let combos: Vec<Vec<usize>> = match file.mode {
            Mode::Zip => {
                let n = file.sweep.first().map_or(1, |s| s.values.len());
                if let Some(s) = file.sweep.iter().find(|s| s.values.len() != n) {
                    return input_error(format!(
                        "mode = \"zip\" needs sweeps of equal length: `{}` has {} values, the first has {n}",
                        s.key,
                        s.values.len()
                    ));
                }
                (0..n).map(|i| vec![i; file.sweep.len()]).collect()
            }
            Mode::Grid => file.sweep.iter().fold(vec![vec![]], |acc, s| {
                acc.into_iter()
                    .flat_map(|c| {
                        (0..s.values.len()).map(move |i| {
                            let mut c = c.clone();
                            c.push(i);
                            c
                        })
                    })
                    .collect()
            }),
        };
        let runs = combos
            .into_iter()
            .enumerate()
            .map(|(n, combo)| {
                let mut table = base_table.clone();
                let mut point = Vec::new();
                let mut labels = Vec::new();
                for (s, &i) in file.sweep.iter().zip(&combo) {
                    let v = s.values[i].clone();
                    point.push((s.key.clone(), value_text(&v)));
                    labels.push(
                        s.labels
                            .get(i)
                            .cloned()
                            .unwrap_or_else(|| format!("{} = {}", s.key, value_text(&v))),
                    );
                    // a bad key path is a study error; a bad value is this run's error
                    scenario_file::set_path(&mut table, &s.key, v)?;
                }
                let id = format!("run-{:04}", n + 1);
                let scenario = scenario_file::scenario_from_table(table, &id)
                    .map(|mut sc| {
                        sc.name = format!("{}/{id}", file.name);
                        sc
                    })
                    .map_err(|e| e.to_string());
                Ok(RunSpec {
                    id,
                    label: if labels.is_empty() {
                        "base".into()
                    } else {
                        labels.join(", ")
                    },
                    point,
                    scenario,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            name: file.name.clone(),
            runs,
        })
    }

    /// A fingerprint of the expanded definition: FNV-1a over every run's resolved scenario.
    pub fn fingerprint(&self) -> String {
        let mut h: u64 = 0xcbf29ce484222325;
        let mut eat = |bytes: &[u8]| {
            for b in bytes {
                h ^= u64::from(*b);
                h = h.wrapping_mul(0x100000001b3);
            }
        };
        eat(self.name.as_bytes());
        for r in &self.runs {
            eat(r.id.as_bytes());
            match &r.scenario {
                Ok(s) => eat(toml::to_string(s).unwrap_or_default().as_bytes()),
                Err(e) => eat(e.as_bytes()),
            }
        }
        format!("{h:016x}")
    }
}

/// Which part of a study this process runs: `i/N` takes runs with index % N == i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shard {
    /// This shard, 0-based.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (a, b) = s
            .split_once('/')
            .ok_or_else(|| format!("--shard `{s}`: expected i/N, e.g. 0/4"))?;
        let index: usize = a
            .trim()
            .parse()
            .map_err(|_| format!("--shard `{s}`: i is not a whole number"))?;
        let count: usize = b
            .trim()
            .parse()
            .map_err(|_| format!("--shard `{s}`: N is not a whole number"))?;
        if count == 0 || index >= count {
            return Err(format!("--shard `{s}`: need 0 <= i < N"));
        }
        Ok(Self { index, count })
    }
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

/// Runs `study` into `out`.
pub fn run_study(
    study: &Study,
    out: &Path,
    resume: bool,
    shard: Option<Shard>,
    progress: bool,
) -> Result<Outcome> {
    let manifest = Manifest {
        name: study.name.clone(),
        fingerprint: study.fingerprint(),
        runs: study
            .runs
            .iter()
            .map(|r| (r.id.clone(), r.label.clone()))
            .collect(),
    };
    let manifest_path = out.join("study.json");
    if manifest_path.exists() {
        let old: Manifest = serde_json::from_str(&std::fs::read_to_string(&manifest_path)?)
            .with_context(|| format!("reading {}", manifest_path.display()))?;
        // shards of one study share the folder; anything else must say --resume
        let sharing = shard.is_some() && old.fingerprint == manifest.fingerprint;
        if !(resume || sharing) {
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

    let mine: Vec<&RunSpec> = study
        .runs
        .iter()
        .enumerate()
        .filter(|(i, _)| shard.is_none_or(|s| i % s.count == s.index))
        .map(|(_, r)| r)
        .collect();
    let bar = if progress {
        ProgressBar::new(mine.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} runs {elapsed} eta {eta}")
            .unwrap()
            .progress_chars("=> "),
    );
    bar.set_prefix(study.name.clone());
    let results: Vec<Result<(bool, bool)>> = mine
        .par_iter()
        .progress_with(bar)
        .map(|r| -> Result<(bool, bool)> {
            let dir = out.join("runs").join(&r.id);
            let summary = dir.join("summary.json");
            if resume && summary.exists() {
                let failed = std::fs::read_to_string(&summary)?.contains("\"error\": \"");
                return Ok((false, failed));
            }
            match &r.scenario {
                Err(msg) => {
                    let v = serde_json::json!({ "termination": "invalid", "error": msg });
                    write_atomic(&summary, serde_json::to_string_pretty(&v)?.as_bytes())?;
                    Ok((true, true))
                }
                Ok(sc) => {
                    let res = scenario_file::planform(sc).and_then(|p| Ok(simulate(sc, &p)?));
                    match res {
                        Ok(run) => {
                            // summary.json goes last: its presence marks the run as finished
                            let failed = run.summary().error.is_some();
                            write_run(&dir, sc, &run)?;
                            Ok((true, failed))
                        }
                        Err(e) => {
                            let v = serde_json::json!({ "termination": "invalid", "error": format!("{e:#}") });
                            write_atomic(&summary, serde_json::to_string_pretty(&v)?.as_bytes())?;
                            Ok((true, true))
                        }
                    }
                }
            }
        })
        .collect();
    let mut outcome = Outcome::default();
    for r in results {
        let (computed, failed) = r?;
        if computed {
            outcome.computed += 1;
        } else {
            outcome.skipped += 1;
        }
        outcome.failed += usize::from(failed);
    }
    write_summaries(study, out)?;
    Ok(outcome)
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
    for (i, r) in study.runs.iter().enumerate() {
        let path = out.join("runs").join(&r.id).join("summary.json");
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        let v: serde_json::Value =
            serde_json::from_str(&text).with_context(|| format!("reading {}", path.display()))?;
        index.push((i + 1) as f64);
        let s = |k: &str| v.get(k).and_then(|x| x.as_str()).unwrap_or("").to_string();
        let mut row = vec![r.id.clone(), r.label.clone(), s("termination"), s("error")];
        row.extend(r.point.iter().map(|(_, v)| v.clone()));
        text_rows.push(row);
        for (j, k) in NUMERIC.iter().enumerate() {
            numbers[j].push(v.get(*k).and_then(|x| x.as_f64()).unwrap_or(f64::NAN));
        }
    }
    // CSV with the text columns, Parquet with the numbers (run index ties them together)
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["run", "label", "termination", "error"];
    if let Some(first) = study.runs.first() {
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
