//! The input files a scenario names (a planform table, wind tables), read through the
//! caller's [`Reader`] or from texts already read, and [`InputError`], the error of bad input.
//! [`crate::scenario_file`] (scenario and study files) and [`crate::study`] (whose generated
//! runs read the files their values name) both build on it; nothing here touches a file.

use std::path::Path;

use thiserror::Error;

use crate::planform::{Planform, PlanformSource};
use crate::scenario::{Scenario, ScenarioError};
use crate::validate::InvalidValue;

/// Gives the text of the file at a path, or why it cannot; the first argument is the key that
/// names the file (`aero.planform`, `environment.wind[0].file`, `scenario` for a study's base),
/// so a caller can record what it read.
pub type Reader<'a> = &'a dyn Fn(&str, &Path) -> Result<String, String>;

/// Bad input in a scenario or study text. The message names the key; when the problem is one
/// key's value, `key`, `value` and `allowed` say which, what it was and what is allowed.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{message}")]
pub struct InputError {
    /// The whole message, as the command line prints it.
    pub message: String,
    /// The full key path, where one key is at fault.
    pub key: Option<String>,
    /// The offending value as text, for a value out of range.
    pub value: Option<String>,
    /// The allowed range, for a value out of range.
    pub allowed: Option<String>,
}

impl InputError {
    /// An error that names no single key.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            key: None,
            value: None,
            allowed: None,
        }
    }

    /// A value out of range, its message prefixed by `origin: ` unless `origin` is empty.
    pub fn invalid(origin: &str, e: &InvalidValue) -> Self {
        Self {
            message: prefixed(origin, e),
            key: Some(e.key.clone()),
            value: Some(e.value.clone()),
            allowed: Some(e.allowed.clone()),
        }
    }

    /// A scenario error, its message prefixed by `origin: ` unless `origin` is empty.
    pub fn scenario(origin: &str, e: &ScenarioError) -> Self {
        match e {
            ScenarioError::Invalid(v) => Self::invalid(origin, v),
            ScenarioError::Key { key, .. } => Self {
                key: Some(key.clone()),
                ..Self::new(prefixed(origin, e))
            },
        }
    }

    /// This error with `origin: ` before its message.
    pub(crate) fn within(mut self, origin: &str) -> Self {
        self.message = prefixed(origin, &self.message);
        self
    }
}

fn prefixed(origin: &str, e: &dyn std::fmt::Display) -> String {
    if origin.is_empty() {
        e.to_string()
    } else {
        format!("{origin}: {e}")
    }
}

/// Reads a wind table's text: CSV `at,vx,vy,vz` through [`crate::csv_table::read`] (the
/// header required and checked, `#` comments and a byte-order mark skipped, every row read or
/// the file refused naming the line).
fn parse_wind_table(text: &str, path: &str, key: &str) -> Result<WindTable, InputError> {
    let rows = crate::csv_table::read(text, &["at", "vx", "vy", "vz"]).map_err(|e| InputError {
        key: Some(key.to_string()),
        ..InputError::new(format!("{key} = `{path}`: {e}"))
    })?;
    Ok(rows
        .into_iter()
        .map(|(_, v)| (v[0], [v[1], v[2], v[3]]))
        .unzip())
}

type WindTable = (Vec<f64>, Vec<[f64; 3]>);

/// Replaces file paths (the planform, wind tables) by the tables they hold, read through
/// `read`, so the scenario is self-contained and what ran is what its TOML says.
///
/// # Errors
/// A file that cannot be read or parsed, or a table out of range, naming the key.
pub fn resolve_files(mut s: Scenario, read: Reader<'_>) -> Result<Scenario, InputError> {
    for (i, w) in s.environment.wind.iter_mut().enumerate() {
        if let crate::wind::WindSpec::Table {
            at,
            velocity_m_s,
            file,
            ..
        } = w
        {
            if let Some(path) = file.take() {
                let key = format!("environment.wind[{i}].file");
                let text = read(&key, Path::new(&path)).map_err(|e| InputError {
                    key: Some(key.clone()),
                    ..InputError::new(format!("{key} = `{path}`: cannot read the wind table: {e}"))
                })?;
                (*at, *velocity_m_s) = parse_wind_table(&text, &path, &key)?;
            }
        }
    }
    s.validate().map_err(|e| InputError::invalid("", &e))?;
    let Some(path) = s.aero.planform.file().map(str::to_string) else {
        return Ok(s);
    };
    let origin = format!("aero.planform = `{path}`");
    let with_key = |message: String| InputError {
        key: Some("aero.planform".into()),
        ..InputError::new(message)
    };
    let text = read("aero.planform", Path::new(&path))
        .map_err(|e| with_key(format!("{origin}: cannot read the planform table: {e}")))?;
    let table = Planform::parse_csv(&text).map_err(|e| with_key(format!("{origin}: {e}")))?;
    s.aero.planform = PlanformSource::table(&table);
    s.validate().map_err(|e| InputError::invalid(&origin, &e))?;
    Ok(s)
}

/// The input files a scenario names and has not read: `(key, path)` for a planform file and
/// each wind-table file, paths as written.
pub fn named_files(s: &Scenario) -> Vec<(String, String)> {
    let mut named = Vec::new();
    if let Some(p) = s.aero.planform.file() {
        named.push(("aero.planform".to_string(), p.to_string()));
    }
    for (i, w) in s.environment.wind.iter().enumerate() {
        if let crate::wind::WindSpec::Table { file: Some(p), .. } = w {
            named.push((format!("environment.wind[{i}].file"), p.clone()));
        }
    }
    named
}

/// A reader of the texts already read, by path as written.
fn from_texts(files: &InputTexts) -> impl Fn(&str, &Path) -> Result<String, String> + '_ {
    |_key: &str, p: &Path| {
        files.get(&*p.to_string_lossy()).cloned().ok_or_else(|| {
            "the study did not read it (a study reads the files that its base, `set`, `choice` values and each sweep value, alone or beside one value of another sweep, name)"
                .to_string()
        })
    }
}

/// The texts of input files, by path as the study file writes it.
pub type InputTexts = std::collections::BTreeMap<String, String>;

/// `s` with the files it names read from `files` (see [`resolve_files`]), and the paths read.
///
/// # Errors
/// A file not in `files`, or one that cannot be parsed or holds a table out of range, naming
/// the key.
pub fn resolve_from_texts(
    s: Scenario,
    files: &InputTexts,
) -> Result<(Scenario, Vec<String>), InputError> {
    let named = named_files(&s);
    if named.is_empty() {
        return Ok((s, Vec::new()));
    }
    let s = resolve_files(s, &from_texts(files))?;
    Ok((s, named.into_iter().map(|(_, p)| p).collect()))
}
