//! How a flight's summary is recorded, the same wherever it is written: the columns of a
//! study's summaries table (names, units and getters, in order) and the `summary.json`
//! document of one run. The command line writes them to Parquet, CSV and JSON; the Python
//! bindings hand them to Arrow and dicts.

use serde_json::Value;

use crate::column::Column;
use crate::event::EventRecord;
use crate::simulation::RunOutput;
use crate::study::{self, RunSpec, Study};
use crate::summary::FlightSummary;
use crate::termination::Termination;

/// One case's row of a study's summaries table.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseRow {
    /// Case index, from 0.
    pub case: u64,
    /// Run id, `run-0001` ...
    pub run: String,
    /// Legend label.
    pub label: String,
    /// The case's seed, for dispersed studies.
    pub seed: Option<u64>,
    /// Swept and drawn values, in the order of [`Study::keys`].
    pub values: Vec<Value>,
    /// The flight summary, or None for a case refused before integrating.
    pub summary: Option<FlightSummary>,
    /// `invalid` rows carry the reason here.
    pub invalid: Option<String>,
}

/// Builds and flies case `index` of `study` keeping no trajectory (a pure function of the
/// study and the index, wherever it runs); None past the end.
pub fn case_row(study: &Study, index: usize) -> Option<CaseRow> {
    let spec = study.spec(index)?;
    Some(spec_row(spec))
}

/// Flies the run `spec` keeping no trajectory: its row (a pure function of the spec).
pub fn spec_row(spec: RunSpec) -> CaseRow {
    let result = study::summarize(&spec);
    row_of(spec, result)
}

/// The row of a case from its spec and how it flew (shared with [`crate::fleet::Fleet`]).
pub(crate) fn row_of(spec: RunSpec, result: Result<FlightSummary, study::RunError>) -> CaseRow {
    let (summary, invalid) = match result {
        Ok(s) => (Some(s), None),
        Err(e) => (None, Some(e.to_string())),
    };
    CaseRow {
        case: spec.index as u64,
        seed: spec.seed,
        values: spec.point.into_iter().map(|(_, v)| v).collect(),
        run: spec.id,
        label: spec.label,
        summary,
        invalid,
    }
}

impl CaseRow {
    /// The row of a run of a study with per-run folders, from its spec and the
    /// `summary.json` it wrote: the same row as [`case_row`] gives (its metrics bit for bit;
    /// `rhs_evaluations` also counts the dense output of the run's samples, and `wall_time_s`
    /// is measured). None for a document that holds no flight summary and no refusal
    /// (written by an older samara).
    pub fn of_document(spec: &study::RunSpec, doc: &Value) -> Option<Self> {
        let (summary, invalid) =
            if doc.get("termination").and_then(Value::as_str) == Some("invalid") {
                let why = doc.get("error").and_then(Value::as_str).unwrap_or_default();
                (None, Some(why.to_string()))
            } else {
                (Some(flight_of_document(doc)?), None)
            };
        Some(Self {
            case: spec.index as u64,
            run: spec.id.clone(),
            label: spec.label.clone(),
            seed: spec.seed,
            values: spec.point.iter().map(|(_, v)| v.clone()).collect(),
            summary,
            invalid,
        })
    }

    /// The `termination` column: the summary's, or `invalid` for a refused case.
    pub fn termination(&self) -> &'static str {
        self.summary
            .as_ref()
            .map_or("invalid", |s| s.termination.as_str())
    }

    /// The `error` column: why the case was refused, or its failure.
    pub fn error(&self) -> Option<&str> {
        self.invalid
            .as_deref()
            .or_else(|| self.summary.as_ref().and_then(|s| s.error.as_deref()))
    }

    /// True if the case was refused or its flight failed.
    pub fn failed(&self) -> bool {
        self.summary
            .as_ref()
            .is_none_or(|s| s.termination.is_failure())
    }
}

/// A float column's getter.
pub type FloatGetter = fn(&FlightSummary) -> Option<f64>;

/// The float columns of a summaries-table row, with units: (name, unit, getter).
pub const FLOAT_COLUMNS: &[(&str, &str, FloatGetter)] = &[
    ("t_final_s", "s", |f| Some(f.t_final_s)),
    ("impact_x_m", "m", |f| f.impact_x_m),
    ("impact_y_m", "m", |f| f.impact_y_m),
    ("impact_t_s", "s", |f| f.impact_t_s),
    ("impact_speed_m_s", "m/s", |f| f.impact_speed_m_s),
    ("final_x_m", "m", |f| Some(f.final_position_m[0])),
    ("final_y_m", "m", |f| Some(f.final_position_m[1])),
    ("final_z_m", "m", |f| Some(f.final_position_m[2])),
    ("mean_rotation_rate_rev_s", "rev/s", |f| {
        f.mean_rotation_rate_rev_s
    }),
    ("mean_coning_angle_deg", "deg", |f| f.mean_coning_angle_deg),
    ("descent_rate_m_s", "m/s", |f| f.descent_rate_m_s),
    ("horizontal_displacement_m", "m", |f| {
        Some(f.horizontal_displacement_m)
    }),
    ("lateral_direction_deg", "deg", |f| f.lateral_direction_deg),
    ("glide_ratio", "1", |f| f.glide_ratio),
    ("miss_distance_m", "m", |f| f.miss_distance_m),
    ("wall_time_s", "s", |f| Some(f.wall_time_s)),
];

/// A counter column's getter.
pub type CountGetter = fn(&FlightSummary) -> u64;

/// The counter columns of a summaries-table row, after the float columns: (name, getter).
pub const COUNT_COLUMNS: &[(&str, CountGetter)] = &[
    ("rhs_evaluations", |s| s.rhs_evaluations),
    ("steps", |s| s.steps),
];

/// The unit of a scenario key, read from its suffix (`actuator.t1_s` is in `s`,
/// `environment.wind[0].velocity_m_s` in `m/s`); `1` for a dimensionless key.
pub fn unit_of_key(key: &str) -> &'static str {
    const SUFFIXES: &[(&str, &str)] = &[
        ("_m_s2", "m/s^2"),
        ("_kg_m3", "kg/m^3"),
        ("_kg_m2", "kg m^2"),
        ("_deg_s", "deg/s"),
        ("_rev_s", "rev/s"),
        ("_m_s", "m/s"),
        ("_kg", "kg"),
        ("_deg", "deg"),
        ("_rev", "rev"),
        ("_m", "m"),
        ("_s", "s"),
    ];
    // a vector form's key ends in its component index, e.g. `velocity_m_s` or `x_m`
    let name = key.rsplit('.').next().unwrap_or(key);
    let name = name.split('[').next().unwrap_or(name);
    SUFFIXES
        .iter()
        .find(|(s, _)| name.ends_with(s))
        .map_or("1", |(_, u)| u)
}

/// A key with its unit in the name, as scenario keys carry them: `x` in `m` is `x_m`, `vx` in
/// `m/s` is `vx_m_s`.
pub fn unit_key(name: &str, unit: &str) -> String {
    format!("{name}_{}", unit.replace('/', "_"))
}

/// A run's `summary.json` document: its [`FlightSummary`] (the metrics of the summaries
/// tables, by the same names) without its empty fields, the typed `failure`, the end state as
/// an object keyed by column name and again keyed with units (`end_state_si`), every event
/// that fired with the observation at its located crossing (SI, radians), and
/// `samara_version`; `miss_distance_m` is there when the scenario's `[controller]` sets a
/// target.
pub fn summary_document(run: &RunOutput) -> Value {
    summary_value(
        &run.flight,
        &run.termination,
        &run.events,
        &run.trajectory.names,
        &run.final_row,
    )
}

/// [`summary_document`] from its parts, for a flight whose samples were not kept (streamed
/// to files): the flight's summary, how it ended, the events, the output columns and the
/// final row.
pub fn summary_value(
    flight: &FlightSummary,
    termination: &Termination,
    events: &[EventRecord],
    names: &[Column],
    final_row: &[f64],
) -> Value {
    let mut v = serde_json::to_value(flight).expect("a summary serialises");
    v["failure"] = serde_json::to_value(termination.failure()).expect("a failure serialises");
    if let Some(obj) = v.as_object_mut() {
        // keep the file small and flat: the typed failure is in `failure`, text in `error`
        obj.retain(|_, x| !x.is_null());
    }
    let end: serde_json::Map<String, Value> = names
        .iter()
        .zip(final_row)
        .map(|(c, x)| (c.name().to_string(), serde_json::json!(x)))
        .collect();
    v["end_state"] = Value::Object(end);
    // the same final state keyed with units (`t_s`, `x_m`, `theta_rad`, `phi_dot_rad_s`);
    // `end_state` keeps the trajectory's column names (SI units and radians)
    let with_units: serde_json::Map<String, Value> = names
        .iter()
        .zip(final_row)
        .map(|(c, x)| (unit_key(c.name(), c.unit()), serde_json::json!(x)))
        .collect();
    v["end_state_si"] = Value::Object(with_units);
    v["events"] = serde_json::to_value(events).expect("events serialise");
    v["samara_version"] = Value::from(env!("CARGO_PKG_VERSION"));
    v
}

/// The flight summary a `summary.json` document holds (as [`summary_value`] writes it), or
/// None for a run refused before integrating or a document without the metrics (written by
/// an older samara).
pub fn flight_of_document(doc: &Value) -> Option<FlightSummary> {
    serde_json::from_value(doc.clone()).ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use crate::simulation::simulate;

    #[test]
    fn the_document_holds_the_end_state_by_column_and_no_nulls() {
        let s = Scenario::preset("baseline")
            .unwrap()
            .with("run.duration_s", 0.5)
            .unwrap();
        let run = simulate(&s).unwrap();
        let v = summary_document(&run);
        let z = *run
            .trajectory
            .column(crate::column::Column::Z)
            .unwrap()
            .last()
            .unwrap();
        assert_eq!(v["end_state"]["z"].as_f64(), Some(z));
        assert_eq!(v["termination"], "end-time");
        assert!(v.as_object().unwrap().values().all(|x| !x.is_null()));
        assert!(v["events"].is_array());
        // the document gives back the flight summary it was written from, bit for bit
        assert_eq!(flight_of_document(&v).as_ref(), Some(&run.flight));
        assert!(run.flight.mean_rotation_rate_rev_s.unwrap() > 1.0);
        assert!(flight_of_document(&serde_json::json!({"termination": "end-time"})).is_none());
    }

    #[test]
    fn column_names_are_unique() {
        let mut names: Vec<&str> = FLOAT_COLUMNS.iter().map(|c| c.0).collect();
        names.extend(COUNT_COLUMNS.iter().map(|c| c.0));
        let n = names.len();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), n);
    }
}
