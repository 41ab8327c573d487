//! Studies and batches: cases flown on a rayon pool of the requested size with the
//! interpreter released, returned as the columns of the command line's summaries-only table
//! (the same names, types, units and values), for the package to assemble into a
//! `pyarrow.Table`.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use samara::study::{value_text, Study as Inner};
use samara::summary_record::{unit_of_key, CaseRow, COUNT_COLUMNS, FLOAT_COLUMNS};

use crate::convert::validation_error;
use crate::scenario::{read_text, Scenario};
use samara::scenario_file::InputError;

/// A study: its cases, generated on demand. Built from a study file's text, or from a list
/// of scenarios.
#[pyclass(module = "samara._samara", frozen)]
pub struct Study {
    inner: Arc<Inner>,
}

#[pymethods]
impl Study {
    /// From a study file's text; relative paths in it resolve against `base_dir`.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = ".", origin = "study"))]
    fn from_toml(py: Python<'_>, text: &str, base_dir: &str, origin: &str) -> PyResult<Self> {
        let inner =
            samara::scenario_file::study_from_text(text, Path::new(base_dir), origin, &read_text)
                .map_err(|e| validation_error(py, &e))?;
        Ok(Self {
            inner: Arc::new(inner),
        })
    }

    /// One case per scenario, in order, labelled by the scenarios' names.
    #[staticmethod]
    fn of_scenarios(name: &str, scenarios: Vec<PyRef<'_, Scenario>>) -> Self {
        let inner = Inner::of_scenarios(
            name,
            scenarios
                .iter()
                .map(|s| (s.inner.name.clone(), s.inner.clone())),
        );
        Self {
            inner: Arc::new(inner),
        }
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// The study's name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// The fingerprint of its definition (as in the command line's `study.json`).
    fn fingerprint(&self) -> String {
        self.inner.fingerprint()
    }

    /// Case `index`'s scenario, or a `ValidationError` if its values are invalid.
    fn scenario(&self, py: Python<'_>, index: usize) -> PyResult<Scenario> {
        let spec = self.inner.spec(index).ok_or_else(|| {
            pyo3::exceptions::PyIndexError::new_err(format!(
                "case {index} is not in the study: it has {} cases",
                self.inner.len()
            ))
        })?;
        spec.scenario
            .map(|inner| Scenario { inner })
            .map_err(|e| crate::convert::scenario_error(py, &format!("case {index}"), &e))
    }

    fn __repr__(&self) -> String {
        format!(
            "Study(name={:?}, cases={})",
            self.inner.name,
            self.inner.len()
        )
    }
}

/// Flies cases `start..stop` of `study` on `threads` threads (None: rayon's default, one per
/// core) and returns the table's columns in order, each
/// `(name, type, nullable, unit, values, valid)` with `type` one of `u64`, `f64`, `str`;
/// numeric `values` are numpy arrays (NaN or 0 where `valid` is False), text is a list.
///
/// `threads` within [`samara::limits::THREADS`] and the number of cases within
/// [`samara::limits::BATCH_CASES`], else a `ValidationError` before anything is allocated.
/// The cases fly in chunks on a worker thread while this thread checks for signals every
/// [`SIGNAL_POLL`]: on Ctrl-C the exception (`KeyboardInterrupt`) is raised within that time,
/// carrying the columns of the cases finished so far (a prefix of the cases, in order) as its
/// `columns` attribute; the chunk in flight finishes in the background and is dropped.
#[pyfunction]
#[pyo3(signature = (study, start, stop, threads = None))]
pub fn run_cases<'py>(
    py: Python<'py>,
    study: &Study,
    start: usize,
    stop: usize,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyList>> {
    let stop = stop.min(study.inner.len());
    let start = start.min(stop);
    let bounded = |r: Result<(), samara::validate::InvalidValue>| {
        r.map_err(|e| validation_error(py, &InputError::invalid("", &e)))
    };
    if let Some(n) = threads {
        bounded(samara::limits::THREADS.check("threads", n))?;
    }
    bounded(samara::limits::BATCH_CASES.check("cases", stop - start))?;
    let pool = match threads {
        None => None,
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| {
                    pyo3::exceptions::PyRuntimeError::new_err(format!("threads = {n}: {e}"))
                })?,
        ),
    };
    let workers = pool
        .as_ref()
        .map_or_else(rayon::current_num_threads, |p| p.current_num_threads());
    // chunks long enough to keep every worker busy, short enough that little is left to
    // finish after an interrupt
    let chunk = (16 * workers).max(64);
    let inner = Arc::clone(&study.inner);
    let cancel = Arc::new(AtomicBool::new(false));
    let (send, receive) = mpsc::channel::<Vec<CaseRow>>();
    // a Receiver is not Sync: the lock lets the detached closure borrow it
    let receive = std::sync::Mutex::new(receive);
    {
        let (inner, cancel) = (Arc::clone(&inner), Arc::clone(&cancel));
        std::thread::Builder::new()
            .name("samara-batch".into())
            .spawn(move || {
                let mut first = start;
                while first < stop && !cancel.load(Ordering::Relaxed) {
                    let indices: Vec<usize> = (first..(first + chunk).min(stop)).collect();
                    first += indices.len();
                    // the library's runner flies them (in SIMD lanes where it can) and guards
                    // each flight: a panic becomes that case's `invalid` reason
                    let work = || -> Vec<CaseRow> {
                        samara::fleet::Fleet::new()
                            .case_rows(&inner, &indices)
                            .into_iter()
                            .flatten()
                            .collect()
                    };
                    let rows = match &pool {
                        None => work(),
                        Some(p) => p.install(work),
                    };
                    if send.send(rows).is_err() {
                        break;
                    }
                }
            })
            .map_err(|e| {
                pyo3::exceptions::PyRuntimeError::new_err(format!("starting the batch: {e}"))
            })?;
    }
    let mut rows: Vec<CaseRow> = Vec::with_capacity((stop - start).min(1 << 16));
    while rows.len() < stop - start {
        match py.detach(|| {
            receive
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .recv_timeout(SIGNAL_POLL)
        }) {
            Ok(chunk_rows) => rows.extend(chunk_rows),
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(pyo3::exceptions::PyRuntimeError::new_err(
                    "the batch's worker thread ended early",
                ))
            }
        }
        if let Err(e) = py.check_signals() {
            cancel.store(true, Ordering::Relaxed);
            // the rows finished so far go with the exception
            let done = columns(py, &inner, &rows)?;
            e.value(py).setattr("columns", done)?;
            return Err(e);
        }
    }
    columns(py, &inner, &rows)
}

/// How often a long call checks for signals (Ctrl-C) while its flights run.
pub const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// The summaries-only table's columns of `rows` (as the command line's `summaries.rs` lays
/// them out).
fn columns<'py>(py: Python<'py>, study: &Inner, rows: &[CaseRow]) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    let add = |name: &str,
               kind: &str,
               nullable: bool,
               unit: &str,
               values: Bound<'py, PyAny>,
               valid: Option<Vec<bool>>|
     -> PyResult<()> {
        let valid: Bound<'py, PyAny> = match valid {
            Some(v) => PyArray1::from_vec(py, v).into_any(),
            None => py.None().into_bound(py),
        };
        out.append(PyTuple::new(
            py,
            [
                name.into_pyobject(py)?.into_any(),
                kind.into_pyobject(py)?.into_any(),
                pyo3::types::PyBool::new(py, nullable).to_owned().into_any(),
                unit.into_pyobject(py)?.into_any(),
                values,
                valid,
            ],
        )?)
    };
    let u64s = |v: Vec<Option<u64>>| -> (Bound<'py, PyAny>, Vec<bool>) {
        let valid = v.iter().map(Option::is_some).collect();
        (
            PyArray1::from_vec(py, v.into_iter().map(|x| x.unwrap_or(0)).collect()).into_any(),
            valid,
        )
    };
    let f64s = |v: Vec<Option<f64>>| -> (Bound<'py, PyAny>, Vec<bool>) {
        let valid = v.iter().map(Option::is_some).collect();
        (
            PyArray1::from_vec(py, v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
                .into_any(),
            valid,
        )
    };
    let texts = |v: Vec<Option<String>>| -> PyResult<Bound<'py, PyAny>> {
        Ok(PyList::new(py, v)?.into_any())
    };
    let (case, _) = u64s(rows.iter().map(|r| Some(r.case)).collect());
    add("case", "u64", false, "1", case, None)?;
    add(
        "run",
        "str",
        false,
        "",
        texts(rows.iter().map(|r| Some(r.run.clone())).collect())?,
        None,
    )?;
    add(
        "label",
        "str",
        false,
        "",
        texts(rows.iter().map(|r| Some(r.label.clone())).collect())?,
        None,
    )?;
    let (seed, valid) = u64s(rows.iter().map(|r| r.seed).collect());
    add("seed", "u64", true, "1", seed, Some(valid))?;
    for (j, (key, numeric)) in study.keys().iter().enumerate() {
        if *numeric {
            let (v, valid) = f64s(
                rows.iter()
                    .map(|r| r.values.get(j).and_then(|x| x.as_f64()))
                    .collect(),
            );
            add(key, "f64", true, unit_of_key(key), v, Some(valid))?;
        } else {
            let v = texts(
                rows.iter()
                    .map(|r| r.values.get(j).map(value_text))
                    .collect(),
            )?;
            add(key, "str", true, "", v, None)?;
        }
    }
    add(
        "termination",
        "str",
        false,
        "",
        texts(
            rows.iter()
                .map(|r| Some(r.termination().to_string()))
                .collect(),
        )?,
        None,
    )?;
    add(
        "event",
        "str",
        true,
        "",
        texts(
            rows.iter()
                .map(|r| r.summary.as_ref().and_then(|s| s.event.clone()))
                .collect(),
        )?,
        None,
    )?;
    add(
        "error",
        "str",
        true,
        "",
        texts(rows.iter().map(|r| r.error().map(str::to_string)).collect())?,
        None,
    )?;
    for (name, unit, get) in FLOAT_COLUMNS {
        let (v, valid) = f64s(
            rows.iter()
                .map(|r| r.summary.as_ref().and_then(get))
                .collect(),
        );
        add(name, "f64", true, unit, v, Some(valid))?;
    }
    for (name, get) in COUNT_COLUMNS {
        let (v, valid) = u64s(rows.iter().map(|r| r.summary.as_ref().map(get)).collect());
        add(name, "u64", true, "1", v, Some(valid))?;
    }
    Ok(out)
}
