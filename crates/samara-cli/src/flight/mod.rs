//! One flight flown straight to its files: the samples stream to `trajectory.csv` (buffered)
//! and `trajectory.parquet` (row groups of 32 768 rows) as the integrator produces them, so
//! memory does not grow with the number of samples. The summary is computed during the
//! integration by the library's summary observer (no second pass over the files), and
//! `summary.json` is written last: its presence marks a finished run.
//!
//! By role: flying a scenario into its folder ([`flying`]), the trajectory files written as
//! the samples come ([`trajectory`], their encoders in [`encode`], the threads or inline
//! writes they go through in [`sink`], the early writeback in [`write_behind`]),
//! `scenario.toml` written beside them ([`scenario_toml`]), the earlier run's files moved
//! aside and removed, or put back ([`replace`]), and the run files' names ([`names`]).

mod encode;
mod flying;
mod names;
mod replace;
mod scenario_toml;
mod sink;
#[cfg(test)]
mod tests;
mod trajectory;
mod write_behind;

pub use flying::{fly, fly_with, full_output, FlyOptions};
pub use names::RUN_FILES;
