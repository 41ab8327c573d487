//! Reading scenarios: presets or TOML files (which may name a `preset` and give only what
//! differs from it), `--set key=value` overrides, and planform files.

use std::path::Path;

use anyhow::Result;
use samara::planform::{Planform, PlanformSource};
use samara::scenario::{Scenario, PRESETS};
use serde_json::Value;

/// Bad user input: reported with exit code 2.
#[derive(Debug)]
pub struct InputError(pub String);

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// Fails with an [`InputError`].
pub fn input_error<T>(msg: impl Into<String>) -> Result<T> {
    Err(InputError(msg.into()).into())
}

/// Fails naming the full key path of the first NaN or infinite number in `v` (they cannot be
/// valid scenario values, and the library's value tree has no room for them).
fn reject_non_finite(v: &toml::Value, path: &str) -> Result<()> {
    match v {
        toml::Value::Float(x) if !x.is_finite() => input_error(format!(
            "invalid value for `{path}`: {x} (allowed: a finite number)"
        )),
        toml::Value::Array(a) => a
            .iter()
            .enumerate()
            .try_for_each(|(i, x)| reject_non_finite(x, &format!("{path}[{i}]"))),
        toml::Value::Table(t) => t.iter().try_for_each(|(k, x)| {
            let p = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            reject_non_finite(x, &p)
        }),
        _ => Ok(()),
    }
}

/// Parses the text of a `--set` value as a TOML value (number, bool, string, array, inline
/// table); anything that is not valid TOML is taken as a bare string.
pub fn parse_value(text: &str) -> Value {
    let doc = format!("v = {text}");
    match toml::from_str::<toml::Table>(&doc) {
        Ok(mut t) => t
            .remove("v")
            .and_then(|v| serde_json::to_value(v).ok())
            .unwrap_or(Value::String(text.into())),
        Err(_) => Value::String(text.to_string()),
    }
}

/// Splits `key=value` overrides into (key, value) pairs.
pub fn parse_overrides(sets: &[String]) -> Result<Vec<(String, Value)>> {
    sets.iter()
        .map(|s| match s.split_once('=') {
            Some((k, v)) => {
                let (k, v) = (k.trim(), v.trim());
                if let Ok(mut t) = toml::from_str::<toml::Table>(&format!("v = {v}")) {
                    if let Some(x) = t.remove("v") {
                        reject_non_finite(&x, k)?;
                    }
                }
                Ok((k.to_string(), parse_value(v)))
            }
            None => input_error(format!("--set `{s}`: expected section.key=value")),
        })
        .collect()
}

/// A built-in preset by name, or an error listing them.
pub fn preset(name: &str) -> Result<Scenario> {
    match Scenario::preset(name) {
        Some(s) => Ok(s),
        None => {
            let names: Vec<&str> = PRESETS.iter().map(|p| p.0).collect();
            input_error(format!(
                "unknown preset `{name}`; the presets are: {}",
                names.join(", ")
            ))
        }
    }
}

/// Reads a scenario file: a TOML table that may say `preset = "NAME"` and give only the keys
/// that differ from it (without `preset`, from the defaults, which are the baseline). A
/// relative planform path is taken relative to the file.
pub fn read_file(path: &Path) -> Result<Scenario> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError(format!("cannot read scenario {}: {e}", path.display())))?;
    let mut table: toml::Table =
        toml::from_str(&text).map_err(|e| InputError(format!("{}: {e}", path.display())))?;
    let base = match table.remove("preset") {
        None => Scenario::default(),
        Some(toml::Value::String(name)) => preset(&name)?,
        Some(other) => {
            return input_error(format!(
                "{}: key `preset`: expected a preset name, found {other}",
                path.display()
            ))
        }
    };
    let dir = path.parent().unwrap_or(Path::new("."));
    let beside = |p: &mut String| {
        if Path::new(p.as_str()).is_relative() {
            *p = dir.join(p.as_str()).display().to_string();
        }
    };
    if let Some(toml::Value::Table(aero)) = table.get_mut("aero") {
        if let Some(toml::Value::String(p)) = aero.get_mut("planform") {
            if p != "builtin" {
                beside(p);
            }
        }
    }
    if let Some(toml::Value::Table(env)) = table.get_mut("environment") {
        if let Some(toml::Value::Array(winds)) = env.get_mut("wind") {
            for w in winds {
                if let Some(toml::Value::String(p)) = w.get_mut("file") {
                    beside(p);
                }
            }
        }
    }
    reject_non_finite(&toml::Value::Table(table.clone()), "")
        .map_err(|e| InputError(format!("{}: {e}", path.display())))?;
    let overlay = serde_json::to_value(&table)?;
    base.overlaid(&overlay)
        .map_err(|e| InputError(format!("{}: {e}", path.display())).into())
}

/// An input file read into a scenario (a planform or a wind table), identified by content.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct InputFile {
    /// The scenario key that named it, e.g. `aero.planform`.
    pub key: String,
    /// The path as read (relative paths already resolved against the naming file).
    pub path: String,
    /// FNV-1a 64 of its bytes (`samara::study::Fnv`), 16 hex digits.
    pub fnv1a: String,
}

impl InputFile {
    fn read(key: &str, path: &str, inputs: &mut Vec<InputFile>) -> std::io::Result<String> {
        let text = std::fs::read_to_string(path)?;
        inputs.push(InputFile {
            key: key.to_string(),
            path: path.to_string(),
            fnv1a: samara::study::Fnv::of(text.as_bytes()),
        });
        Ok(text)
    }

    /// The file's hash now, or None if it cannot be read.
    pub fn current_hash(&self) -> Option<String> {
        std::fs::read(&self.path)
            .ok()
            .map(|b| samara::study::Fnv::of(&b))
    }
}

/// Loads a preset or a TOML file, applies overrides and reads a planform file if one is named.
pub fn load(preset_name: Option<&str>, file: Option<&Path>, sets: &[String]) -> Result<Scenario> {
    load_recording(preset_name, file, sets, &mut Vec::new())
}

/// As [`load`], also listing the input files read, with their content hashes.
pub fn load_recording(
    preset_name: Option<&str>,
    file: Option<&Path>,
    sets: &[String],
    inputs: &mut Vec<InputFile>,
) -> Result<Scenario> {
    let (base, origin) = match (preset_name, file) {
        (Some(name), None) => (preset(name)?, format!("preset `{name}`")),
        (None, Some(path)) => (read_file(path)?, path.display().to_string()),
        (Some(_), Some(_)) => {
            return input_error("give either --preset NAME or FILE.toml, not both")
        }
        (None, None) => return input_error("give --preset NAME or a scenario FILE.toml"),
    };
    let pairs = parse_overrides(sets)?;
    let s = base
        .with_all(pairs.iter().map(|(k, v)| (k.as_str(), v.clone())))
        .map_err(|e| InputError(format!("{origin}: {e}")))?;
    resolve_files_recording(s, inputs)
}

/// Reads a wind table file: CSV `at,vx,vy,vz` (a header line; `#` comments).
fn read_wind_table(
    path: &str,
    key: &str,
    inputs: &mut Vec<InputFile>,
) -> Result<(Vec<f64>, Vec<[f64; 3]>)> {
    let text = InputFile::read(key, path, inputs)
        .map_err(|e| InputError(format!("{key} = `{path}`: cannot read the wind table: {e}")))?;
    let (mut at, mut v) = (Vec::new(), Vec::new());
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let nums: Vec<Result<f64, _>> = line.split(',').map(|c| c.trim().parse::<f64>()).collect();
        match nums.as_slice() {
            [Ok(a), Ok(x), Ok(y), Ok(z)] => {
                at.push(*a);
                v.push([*x, *y, *z]);
            }
            _ if at.is_empty() && i == 0 => {} // the header
            _ => {
                return input_error(format!(
                    "{key} = `{path}` line {}: expected four numbers `at,vx,vy,vz`, found `{line}`",
                    i + 1
                ))
            }
        }
    }
    Ok((at, v))
}

/// Replaces file paths (the planform, wind tables) by the tables they hold, so the scenario is
/// self-contained and what ran is what its `scenario.toml` says.
/// The files read are listed in `inputs`, with their content hashes.
pub fn resolve_files_recording(mut s: Scenario, inputs: &mut Vec<InputFile>) -> Result<Scenario> {
    for (i, w) in s.environment.wind.iter_mut().enumerate() {
        if let samara::wind::WindSpec::Table {
            at,
            velocity_m_s,
            file,
            ..
        } = w
        {
            if let Some(path) = file.take() {
                let key = format!("environment.wind[{i}].file");
                (*at, *velocity_m_s) = read_wind_table(&path, &key, inputs)?;
            }
        }
    }
    s.validate().map_err(|e| InputError(e.to_string()))?;
    let Some(path) = s.aero.planform.file().map(str::to_string) else {
        return Ok(s);
    };
    let text = InputFile::read("aero.planform", &path, inputs).map_err(|e| {
        InputError(format!(
            "aero.planform = `{path}`: cannot read the planform table: {e}"
        ))
    })?;
    let table = Planform::parse_csv(&text)
        .map_err(|e| InputError(format!("aero.planform = `{path}`: {e}")))?;
    s.aero.planform = PlanformSource::table(&table);
    s.validate()
        .map_err(|e| InputError(format!("aero.planform = `{path}`: {e}")))?;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(preset_name: &str, sets: &[&str]) -> Result<Scenario> {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        load(Some(preset_name), None, &sets)
    }

    #[test]
    fn overrides_set_nested_keys_with_typed_values() {
        let s = with(
            "case1",
            &["actuator.t1_s=4.0", "vehicle.moving_mass_fraction = 0.3"],
        )
        .unwrap();
        assert_eq!(s.vehicle.moving_mass_fraction, 0.3);
        match s.actuator {
            samara::actuator::MovingMassProfile::Case1 { t1_s, .. } => assert_eq!(t1_s, 4.0),
            _ => panic!(),
        }
        // TOML inline tables and arrays as values
        let s = with(
            "baseline",
            &["actuator={ kind = \"programmed\", moves = [{ at_s = 1.0, to_m = 0.01, over_s = 0.5 }] }"],
        )
        .unwrap();
        assert!(matches!(
            s.actuator,
            samara::actuator::MovingMassProfile::Programmed { .. }
        ));
    }

    #[test]
    fn unknown_keys_and_wrong_types_name_the_path() {
        let e = with("baseline", &["vehicle.mass_gramms=1"])
            .unwrap_err()
            .to_string();
        assert!(e.contains("vehicle") && e.contains("mass_gramms"), "{e}");
        let e = with("baseline", &["run.duration_s=\"long\""])
            .unwrap_err()
            .to_string();
        assert!(e.contains("run.duration_s"), "{e}");
        let e = with("baseline", &["integrator.rtol=-1"])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("integrator.rtol") && e.contains("-1") && e.contains("> 0"),
            "{e}"
        );
    }

    #[test]
    fn round_trip_through_toml_is_exact() {
        for (name, _) in PRESETS {
            let s = Scenario::preset(name).unwrap();
            let text = toml::to_string(&s).unwrap();
            let dir = std::env::temp_dir().join(format!("samara-rt-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let p = dir.join(format!("{name}.toml"));
            std::fs::write(&p, text).unwrap();
            assert_eq!(s, read_file(&p).unwrap(), "{name}");
        }
    }

    #[test]
    fn a_partial_file_names_its_preset_and_a_relative_planform_is_beside_it() {
        let dir = std::env::temp_dir().join(format!("samara-partial-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("wing.csv"),
            "r_over_R,w_over_b\n0.0,0.5\n1.0,0.5\n",
        )
        .unwrap();
        let p = dir.join("s.toml");
        std::fs::write(
            &p,
            "preset = \"case2\"\n[vehicle]\nmoving_mass_fraction = 0.5\n[aero]\nplanform = \"wing.csv\"\n",
        )
        .unwrap();
        let s = load(None, Some(&p), &[]).unwrap();
        assert_eq!(s.vehicle.moving_mass_fraction, 0.5);
        assert_eq!(s.actuator, Scenario::preset("case2").unwrap().actuator);
        let table = s.aero.planform.resolve().unwrap();
        assert_eq!(table.widths(), &[0.5, 0.5]);
    }

    #[test]
    fn a_wind_table_file_is_read_into_the_scenario_and_bad_rows_name_the_line() {
        let dir = std::env::temp_dir().join(format!("samara-windfile-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("sounding.csv"), "at,vx,vy,vz\n0,0,0,0\n10,3,1,0\n").unwrap();
        let p = dir.join("s.toml");
        std::fs::write(
            &p,
            "[[environment.wind]]\nkind = \"table\"\nfile = \"sounding.csv\"\n",
        )
        .unwrap();
        let s = load(None, Some(&p), &[]).unwrap();
        match &s.environment.wind[0] {
            samara::wind::WindSpec::Table {
                at,
                velocity_m_s,
                file,
                ..
            } => {
                assert_eq!(at, &[0.0, 10.0]);
                assert_eq!(velocity_m_s[1], [3.0, 1.0, 0.0]);
                assert!(file.is_none());
            }
            other => panic!("{other:?}"),
        }
        std::fs::write(dir.join("sounding.csv"), "at,vx,vy,vz\n0,0,0\n").unwrap();
        let e = load(None, Some(&p), &[]).unwrap_err().to_string();
        assert!(
            e.contains("environment.wind[0].file") && e.contains("line 2"),
            "{e}"
        );
    }
}
