//! Helpers shared by the command-line tests.

// each test file uses the helpers it needs
#![allow(dead_code)]

use std::ffi::OsStr;
use std::path::PathBuf;
use std::process::Command;

/// Runs the `samara` binary with `args`; returns its exit code (-1 if killed by a signal) and
/// its standard error.
pub fn samara<S: AsRef<OsStr>>(args: &[S]) -> (i32, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_samara"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A fresh, empty scratch folder `samara-TAG-PID` in the system's temporary folder (whatever
/// an earlier test process of the same id left there is removed first). The tag names the
/// test file and the test, so tests running at once never share one.
pub fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("samara-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}
