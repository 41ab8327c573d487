//! One flight flown straight to its files: the samples stream to `trajectory.csv` (buffered)
//! and `trajectory.parquet` (row groups of 32 768 rows) as the integrator produces them, so
//! memory does not grow with the number of samples. The summary is computed during the
//! integration by the library's summary observer (no second pass over the files), and
//! `summary.json` is written last: its presence marks a finished run.
//!
//! By role: flying a scenario into its folder ([`flying`]), the trajectory files written as
//! the samples come ([`trajectory`], their encoders in [`encode`], the threads or inline
//! writes they go through in [`sink`], the early writeback in [`write_behind`]),
//! `scenario.toml` written beside them ([`scenario_toml`]), and the earlier run's files moved
//! aside and removed, or put back ([`replace`]).

mod encode;
mod flying;
mod replace;
mod scenario_toml;
mod sink;
#[cfg(test)]
mod tests;
mod trajectory;
mod write_behind;

use samara::termination::Termination;

pub use flying::{fly, fly_with, full_output};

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
