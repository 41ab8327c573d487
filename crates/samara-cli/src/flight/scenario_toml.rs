//! `scenario.toml` of a run, written by a thread of its own during the flight or at its end.

use std::path::PathBuf;

use anyhow::{Context, Result};

use crate::output::write_synced_temp;

/// `scenario.toml`'s temporary file: known before the flight, so with writer threads it is
/// written and synced by a thread of its own while the flight goes on (its fsync off the
/// end of the run), else in the flight's thread when the trajectory files are finished.
pub(super) enum ScenarioFile {
    Pending(PathBuf, Vec<u8>),
    Thread(std::thread::JoinHandle<Result<()>>),
    Done,
}

impl ScenarioFile {
    /// Starts writing it in its own thread (if still pending).
    pub(super) fn start(&mut self) -> Result<()> {
        if let Self::Pending(path, bytes) = std::mem::replace(self, Self::Done) {
            let job = std::thread::Builder::new()
                .name("samara-scenario".into())
                .spawn(move || write_synced_temp(&path, &bytes))
                .context("starting the scenario.toml writer")?;
            *self = Self::Thread(job);
        }
        Ok(())
    }

    /// Writes it now, or waits for its thread.
    pub(super) fn finish(&mut self) -> Result<()> {
        match std::mem::replace(self, Self::Done) {
            Self::Pending(path, bytes) => write_synced_temp(&path, &bytes),
            Self::Thread(job) => job
                .join()
                .unwrap_or_else(|_| Err(anyhow::anyhow!("the scenario.toml writer panicked"))),
            Self::Done => Ok(()),
        }
    }
}
