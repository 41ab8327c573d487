//! Helpers shared by the command-line tests.

use std::ffi::OsStr;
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
