//! The thesis as data: its published numbers ([`published`]), the chapter 4 and 5 studies
//! that reproduce its figures ([`studies`]), its quantitative claims with samara's verdicts
//! ([`claims`]) and the comparison of its model with the rigid-body one ([`comparison`]).
//!
//! Everything here is pure analysis; [`run_all`] is the one place that simulates (through
//! the library's one parallel runner).

pub mod claims;
pub mod comparison;
pub mod footprint;
pub mod published;
pub mod studies;
pub mod wind;

use thiserror::Error;

use crate::scenario::Scenario;
use crate::simulation::{RunOutput, SetupError};
use crate::trajectory::Trajectory;

/// A scenario with the label its curve carries in a figure legend.
#[derive(Debug, Clone, PartialEq)]
pub struct Labelled {
    /// Legend label, e.g. "run 3: m_m = 0.6m".
    pub label: String,
    /// The scenario to run.
    pub scenario: Scenario,
}

impl Labelled {
    /// A labelled scenario.
    pub fn new(label: impl Into<String>, scenario: Scenario) -> Self {
        Self {
            label: label.into(),
            scenario,
        }
    }
}

/// A labelled scenario and its result.
#[derive(Debug, Clone)]
pub struct Run {
    /// Legend label.
    pub label: String,
    /// The scenario that was run.
    pub scenario: Scenario,
    /// Its result.
    pub run: RunOutput,
}

impl Run {
    /// The trajectory of the run.
    pub fn trajectory(&self) -> &Trajectory {
        &self.run.trajectory
    }

    /// A copy relabelled `label` with the trajectory cut after `t_end` seconds (termination
    /// and final row are kept; Figure 4-1 compares the first 20 s).
    pub fn first_seconds(&self, label: &str, t_end: f64) -> Run {
        let mut cut = Run {
            label: label.into(),
            scenario: self.scenario.clone(),
            run: self.run.clone(),
        };
        cut.run.trajectory.truncate_after(t_end);
        cut
    }
}

/// A run that could not be set up.
#[derive(Debug, Error)]
#[error("run {label}: {source}")]
pub struct RunError {
    /// Label of the failing run.
    pub label: String,
    /// Why it could not be set up.
    pub source: SetupError,
}

/// Runs `jobs` in parallel, in order, through [`crate::lanes::simulate_batch`]: the
/// thesis-formulation flights four at a time in SIMD lanes (trajectories sampled on each
/// lane's dense output, in any wind and with or without a controller), the others (reduced,
/// rigid-body) through the scalar `simulate`; `on_done` is called after each job (for a
/// progress bar). A scenario that several jobs
/// share (a sweep's run that another sweep repeats, e.g. a case's T_phi and T_P sweeps both
/// start at its mass sweep's run at the preset fraction) is flown once and its output copied:
/// a flight is a pure function of its scenario, so the copy is the output flying it again
/// would give (its wall time aside).
///
/// # Errors
/// The first run whose scenario cannot be set up.
pub fn run_all(jobs: Vec<Labelled>, on_done: &(dyn Fn() + Sync)) -> Result<Vec<Run>, RunError> {
    // the first job with each scenario flies; the others point at it
    let mut flown: Vec<usize> = Vec::new();
    let source: Vec<usize> = (0..jobs.len())
        .map(|i| {
            let same = flown
                .iter()
                .position(|&u| jobs[u].scenario == jobs[i].scenario);
            same.unwrap_or_else(|| {
                flown.push(i);
                flown.len() - 1
            })
        })
        .collect();
    let scenarios: Vec<&Scenario> = flown.iter().map(|&u| &jobs[u].scenario).collect();
    let results = crate::lanes::simulate_batch(&scenarios, on_done);
    for _ in flown.len()..jobs.len() {
        on_done();
    }
    // the last job of each flight takes its output, the others copy it
    let mut last = vec![0; flown.len()];
    for (i, &u) in source.iter().enumerate() {
        last[u] = i;
    }
    let mut results: Vec<Option<_>> = results.into_iter().map(Some).collect();
    jobs.into_iter()
        .zip(source)
        .enumerate()
        .map(|(i, (j, u))| {
            let out = if last[u] == i {
                results[u].take()
            } else {
                results[u].clone()
            };
            let run = out.expect("a flight's output is taken by its last job");
            let run = run.map_err(|source| RunError {
                label: j.label.clone(),
                source,
            })?;
            Ok(Run {
                label: j.label,
                scenario: j.scenario,
                run,
            })
        })
        .collect()
}
