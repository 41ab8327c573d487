//! A trajectory file whose writeback to the disk starts while it is written.

use std::fs;
use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};

/// Bytes written to a trajectory file between two hand-overs to the disk ([`WriteBehind`]).
const WRITE_BEHIND_BYTES: u64 = 256 * 1024;

/// A trajectory file whose bytes are handed to the disk as they are written (Linux:
/// `sync_file_range(SYNC_FILE_RANGE_WRITE)` starts their writeback and does not wait), so the
/// fsync that finishes the file has little left to write: the 5 MB of a 20-s run at 1 ms are
/// mostly on the disk by the end of the flight. The fsync is still what makes the file
/// durable; only when it runs at all (not under `SAMARA_NO_FSYNC`) is the writeback started.
pub(super) struct WriteBehind {
    file: fs::File,
    /// Bytes written.
    written: u64,
    /// Bytes whose writeback was started.
    handed: u64,
}

impl WriteBehind {
    pub(super) fn new(file: fs::File) -> Self {
        Self {
            file,
            written: 0,
            handed: 0,
        }
    }

    /// Starts the writeback of what was written since the last call.
    fn hand_over(&mut self) {
        #[cfg(target_os = "linux")]
        if crate::output::durable() && self.written > self.handed {
            use std::os::fd::AsRawFd;
            let (from, len) = (self.handed, self.written - self.handed);
            if let (Ok(from), Ok(len)) = (i64::try_from(from), i64::try_from(len)) {
                // SAFETY: a system call on the file's open descriptor, touching no memory of
                // this process. Its result is ignored: it only starts the writeback early,
                // and a failed write of these bytes comes back from the fsync
                let _ = unsafe {
                    libc::sync_file_range(
                        self.file.as_raw_fd(),
                        from,
                        len,
                        libc::SYNC_FILE_RANGE_WRITE,
                    )
                };
            }
        }
        self.handed = self.written;
    }

    /// Syncs the file (unless `SAMARA_NO_FSYNC`).
    pub(super) fn sync(&self, path: &Path) -> Result<()> {
        if crate::output::durable() {
            self.file
                .sync_all()
                .with_context(|| format!("syncing {}", path.display()))?;
        }
        Ok(())
    }
}

impl Write for WriteBehind {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.file.write(buf)?;
        self.written += n as u64;
        if self.written - self.handed >= WRITE_BEHIND_BYTES {
            self.hand_over();
        }
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush()
    }
}
