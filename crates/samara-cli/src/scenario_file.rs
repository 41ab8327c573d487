//! Reading scenarios: presets or TOML files, `--set key=value` overrides, and the planform.

use std::path::Path;

use anyhow::Result;
use samara::planform::Planform;
use samara::scenario::Scenario;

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

/// Parses the text of a `--set` value as a TOML value (number, bool, string, array, inline
/// table); anything that is not valid TOML is taken as a bare string.
pub fn parse_value(text: &str) -> toml::Value {
    let doc = format!("v = {text}");
    match toml::from_str::<toml::Table>(&doc) {
        Ok(mut t) => t.remove("v").unwrap_or(toml::Value::String(text.into())),
        Err(_) => toml::Value::String(text.to_string()),
    }
}

/// Sets the dotted `key` in `table` to `value`, creating tables on the way.
pub fn set_path(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<()> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return input_error(format!("override key `{key}` has an empty part"));
    }
    let mut t = table;
    for p in &parts[..parts.len() - 1] {
        let entry = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = match entry {
            toml::Value::Table(inner) => inner,
            _ => return input_error(format!("override key `{key}`: `{p}` is not a table")),
        };
    }
    t.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

/// Applies `key=value` overrides to a scenario table.
pub fn apply_overrides(table: &mut toml::Table, sets: &[String]) -> Result<()> {
    for s in sets {
        let Some((k, v)) = s.split_once('=') else {
            return input_error(format!("--set `{s}`: expected section.key=value"));
        };
        set_path(table, k.trim(), parse_value(v.trim()))?;
    }
    Ok(())
}

/// Deserialises a scenario table, naming the full key path of any unknown key or wrong type,
/// then validates it.
pub fn scenario_from_table(table: toml::Table, origin: &str) -> Result<Scenario> {
    let text = toml::to_string(&table)?;
    let de = toml::Deserializer::parse(&text).map_err(|e| InputError(format!("{origin}: {e}")))?;
    let scenario: Scenario = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner().to_string();
        let inner = inner.lines().last().unwrap_or("").trim().to_string();
        InputError(format!("{origin}: key `{path}`: {inner}"))
    })?;
    scenario
        .validate()
        .map_err(|e| InputError(format!("{origin}: {e}")))?;
    Ok(scenario)
}

/// A scenario as a TOML table.
pub fn scenario_table(s: &Scenario) -> Result<toml::Table> {
    Ok(toml::Table::try_from(s)?)
}

/// Loads a preset or a TOML file and applies overrides.
pub fn load(preset: Option<&str>, file: Option<&Path>, sets: &[String]) -> Result<Scenario> {
    let (mut table, origin) = match (preset, file) {
        (Some(name), None) => match Scenario::preset(name) {
            Some(s) => (scenario_table(&s)?, format!("preset `{name}`")),
            None => {
                let names: Vec<&str> = samara::scenario::PRESETS.iter().map(|p| p.0).collect();
                return input_error(format!(
                    "unknown preset `{name}`; the presets are: {}",
                    names.join(", ")
                ));
            }
        },
        (None, Some(path)) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| InputError(format!("cannot read scenario {}: {e}", path.display())))?;
            let table: toml::Table = toml::from_str(&text)
                .map_err(|e| InputError(format!("{}: {e}", path.display())))?;
            (table, path.display().to_string())
        }
        (Some(_), Some(_)) => {
            return input_error("give either --preset NAME or FILE.toml, not both")
        }
        (None, None) => return input_error("give --preset NAME or a scenario FILE.toml"),
    };
    apply_overrides(&mut table, sets)?;
    scenario_from_table(table, &origin)
}

/// The planform a scenario names: `builtin` or a CSV file.
pub fn planform(s: &Scenario) -> Result<Planform> {
    if s.aero.planform == "builtin" {
        return Ok(Planform::default_table());
    }
    let text = std::fs::read_to_string(&s.aero.planform).map_err(|e| {
        InputError(format!(
            "aero.planform = `{}`: cannot read the planform table: {e}",
            s.aero.planform
        ))
    })?;
    Planform::parse_csv(&text)
        .map_err(|e| InputError(format!("aero.planform = `{}`: {e}", s.aero.planform)).into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_set_nested_keys_with_typed_values() {
        let mut t = scenario_table(&Scenario::preset("case1").unwrap()).unwrap();
        apply_overrides(
            &mut t,
            &[
                "actuator.t1_s=4.0".into(),
                "vehicle.moving_mass_fraction = 0.3".into(),
            ],
        )
        .unwrap();
        let s = scenario_from_table(t, "test").unwrap();
        assert_eq!(s.vehicle.moving_mass_fraction, 0.3);
        match s.actuator {
            samara::actuator::MovingMassProfile::Case1 { t1_s, .. } => assert_eq!(t1_s, 4.0),
            _ => panic!(),
        }
    }

    #[test]
    fn unknown_keys_and_wrong_types_name_the_path() {
        let mut t = scenario_table(&Scenario::preset("baseline").unwrap()).unwrap();
        apply_overrides(&mut t, &["vehicle.mass_gramms=1".into()]).unwrap();
        let e = scenario_from_table(t, "test").unwrap_err().to_string();
        assert!(e.contains("vehicle") && e.contains("mass_gramms"), "{e}");

        let mut t = scenario_table(&Scenario::preset("baseline").unwrap()).unwrap();
        apply_overrides(&mut t, &["run.duration_s=\"long\"".into()]).unwrap();
        let e = scenario_from_table(t, "test").unwrap_err().to_string();
        assert!(e.contains("run.duration_s"), "{e}");

        let mut t = scenario_table(&Scenario::preset("baseline").unwrap()).unwrap();
        apply_overrides(&mut t, &["integrator.rtol=-1".into()]).unwrap();
        let e = scenario_from_table(t, "test").unwrap_err().to_string();
        assert!(
            e.contains("integrator.rtol") && e.contains("-1") && e.contains("> 0"),
            "{e}"
        );
    }

    #[test]
    fn round_trip_through_toml_is_exact() {
        for (name, _) in samara::scenario::PRESETS {
            let s = Scenario::preset(name).unwrap();
            let text = toml::to_string(&s).unwrap();
            let back = scenario_from_table(toml::from_str(&text).unwrap(), name).unwrap();
            assert_eq!(s, back, "{name}");
        }
    }
}
