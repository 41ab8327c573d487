//! `samara.Scenario`: a validated scenario. Every change goes through the library's key-path
//! overrides and validation, so a Scenario object is always valid; it pickles as its TOML
//! text, so it crosses process boundaries as plain data.

use std::path::Path;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use samara::scenario::{Scenario as Inner, PRESETS};
use samara::scenario_file::{self, InputError};

use crate::convert::{scenario_error, to_python, to_value, validation_error};

/// Reads a file's text for the library's readers.
pub fn read_text(_key: &str, path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| e.to_string())
}

/// The built-in presets, `[(name, description), ...]`.
#[pyfunction]
pub fn presets() -> Vec<(&'static str, &'static str)> {
    PRESETS.to_vec()
}

/// A validated scenario (see the package's documentation).
#[pyclass(module = "samara", eq)]
#[derive(Clone, PartialEq)]
pub struct Scenario {
    /// The library's scenario.
    pub inner: Inner,
}

fn input(py: Python<'_>) -> impl Fn(InputError) -> PyErr + '_ {
    move |e| validation_error(py, &e)
}

#[pymethods]
impl Scenario {
    /// A built-in preset by name.
    #[staticmethod]
    fn preset(py: Python<'_>, name: &str) -> PyResult<Self> {
        let inner = scenario_file::preset(name).map_err(input(py))?;
        Ok(Self { inner })
    }

    /// From the TOML text of a scenario file; relative file paths are taken from `base_dir`
    /// (default: the current folder) and the files they name are read now.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = None, origin = "scenario"))]
    fn from_toml(
        py: Python<'_>,
        text: &str,
        base_dir: Option<&str>,
        origin: &str,
    ) -> PyResult<Self> {
        let dir = Path::new(base_dir.unwrap_or("."));
        let s = scenario_file::scenario_from_text(text, dir, origin).map_err(input(py))?;
        let inner = scenario_file::resolve_files(s, &read_text).map_err(input(py))?;
        Ok(Self { inner })
    }

    /// From a scenario file: its TOML text, with relative paths taken from its folder.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path).map_err(|e| {
            validation_error(
                py,
                &InputError::new(format!("cannot read scenario {}: {e}", path.display())),
            )
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let origin = path.display().to_string();
        let s = scenario_file::scenario_from_text(&text, dir, &origin).map_err(input(py))?;
        let inner = scenario_file::resolve_files(s, &read_text).map_err(input(py))?;
        Ok(Self { inner })
    }

    /// From a scenario tree (a dict shaped like the TOML file, all keys optional; `preset`
    /// names the base).
    #[staticmethod]
    fn from_dict(py: Python<'_>, tree: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut value = to_value(tree.as_any(), "")?;
        let base = match value.as_object_mut().and_then(|m| m.remove("preset")) {
            None => Inner::default(),
            Some(serde_json::Value::String(name)) => {
                scenario_file::preset(&name).map_err(input(py))?
            }
            Some(other) => {
                return Err(validation_error(
                    py,
                    &InputError {
                        key: Some("preset".into()),
                        ..InputError::new(format!(
                            "key `preset`: expected a preset name, found {other}"
                        ))
                    },
                ))
            }
        };
        let s = base
            .overlaid(&value)
            .map_err(|e| scenario_error(py, "", &e))?;
        let inner = scenario_file::resolve_files(s, &read_text).map_err(input(py))?;
        Ok(Self { inner })
    }

    /// Sets the dotted `key` (`"actuator.t1_s"`, `"environment.wind[0].velocity_m_s"`) to
    /// `value`, validated; on error the scenario is unchanged. Returns the scenario.
    fn set<'py>(
        mut slf: PyRefMut<'py, Self>,
        key: &str,
        value: &Bound<'py, PyAny>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let py = slf.py();
        let v = to_value(value, key)?;
        let next = slf
            .inner
            .with(key, v)
            .map_err(|e| scenario_error(py, "", &e))?;
        slf.inner = scenario_file::resolve_files(next, &read_text).map_err(input(py))?;
        Ok(slf)
    }

    /// The scenario as the TOML text of a scenario file (every key resolved).
    fn to_toml(&self) -> String {
        scenario_file::scenario_to_text(&self.inner)
    }

    /// The scenario as a tree of Python values (the TOML file's shape).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.inner.to_value())
    }

    /// An independent copy.
    fn copy(&self) -> Self {
        self.clone()
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// The formulation: `thesis`, `reduced` or `rigid-body`.
    #[getter]
    fn formulation(&self) -> PyResult<String> {
        Ok(self.inner.to_value()["formulation"]
            .as_str()
            .unwrap_or("")
            .to_string())
    }

    fn __repr__(&self) -> PyResult<String> {
        let v = self.inner.to_value();
        let actuator = v["actuator"]["kind"].as_str().unwrap_or("none").to_string();
        Ok(format!(
            "Scenario(name={:?}, formulation={:?}, actuator={:?}, duration_s={})",
            self.inner.name,
            v["formulation"].as_str().unwrap_or(""),
            actuator,
            self.inner.run.duration_s
        ))
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    /// Pickles as `Scenario.from_toml(self.to_toml())`: plain text across processes.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let f = py.get_type::<Scenario>().getattr("from_toml")?;
        Ok((f, (self.to_toml(),)))
    }
}
