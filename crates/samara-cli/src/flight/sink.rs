//! Where a trajectory file's blocks go: a writer thread of its own, or written at once.

use anyhow::{Context, Result};

use super::encode::{Encode, Rows};

/// Batches queued for each writer thread before the integration waits for them (bounds the
/// memory when the disk is slower than the flight; a 3600-s flight outruns the disk and
/// fills the queues, a 60-s one does not: 8 put it 10 % over a 60-s flight's peak under CI's
/// load, and 2 are as fast for a default run, 22-25 ms either way, measured side by side).
const QUEUE: usize = 2;

/// Where a file's batches go: to its own thread (formatting and compressing while the
/// integration goes on), or written at once in the flight's thread (a study's runs, which
/// the study already runs in parallel on every core).
pub(super) enum Sink {
    Thread {
        tx: Option<std::sync::mpsc::SyncSender<Rows>>,
        done: Option<std::thread::JoinHandle<Result<()>>>,
    },
    Inline(Option<Box<dyn Encode>>),
}

impl Sink {
    pub(super) fn new(
        name: &'static str,
        mut file: Box<dyn Encode>,
        threaded: bool,
    ) -> Result<Self> {
        if !threaded {
            return Ok(Self::Inline(Some(file)));
        }
        let (tx, rx) = std::sync::mpsc::sync_channel::<Rows>(QUEUE);
        let done = std::thread::Builder::new()
            .name(format!("samara-{name}"))
            .spawn(move || {
                for b in rx {
                    file.batch(&b)?;
                }
                file.finish()
            })
            .with_context(|| format!("starting the {name} writer"))?;
        Ok(Self::Thread {
            tx: Some(tx),
            done: Some(done),
        })
    }

    /// Writes or queues a batch; false if the writer has stopped (its error comes with
    /// `close`).
    pub(super) fn send(&mut self, b: &Rows) -> Result<bool> {
        match self {
            Self::Thread { tx, .. } => Ok(tx.as_ref().is_some_and(|tx| tx.send(b.clone()).is_ok())),
            Self::Inline(Some(f)) => f.batch(b).map(|()| true),
            Self::Inline(None) => Ok(false),
        }
    }

    /// Finishes the file (waits for its writer).
    pub(super) fn close(&mut self) -> Result<()> {
        match self {
            Self::Thread { tx, done } => {
                *tx = None;
                match done.take().map(std::thread::JoinHandle::join) {
                    None => Ok(()),
                    Some(Ok(r)) => r,
                    Some(Err(_)) => Err(anyhow::anyhow!("a trajectory writer thread panicked")),
                }
            }
            Self::Inline(f) => f.take().map_or(Ok(()), Encode::finish),
        }
    }
}

impl Drop for Sink {
    fn drop(&mut self) {
        // never leave a thread writing a file that is about to be removed
        if let Self::Thread { .. } = self {
            let _ = self.close();
        }
    }
}
