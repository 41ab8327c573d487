//! The names of a run's files, which flying, the trajectory writer and the replacing of an
//! earlier run share.

/// The files of one run, in the order [`super::fly`] finishes them (summary.json last).
pub const RUN_FILES: [&str; 4] = [
    "trajectory.csv",
    "trajectory.parquet",
    "scenario.toml",
    "summary.json",
];
pub(super) const TRAJECTORY_CSV: &str = RUN_FILES[0];
pub(super) const TRAJECTORY_PARQUET: &str = RUN_FILES[1];
pub(super) const SCENARIO_TOML: &str = RUN_FILES[2];
pub(super) const SUMMARY_JSON: &str = RUN_FILES[3];
