//! What built this binary: the crate version and the git commit (from `build.rs`).

/// The version line of `samara --version`: `0.1.0 (commit 0123456789ab)`.
pub const LONG: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (commit ",
    env!("SAMARA_GIT_COMMIT"),
    ")"
);

/// The git commit the binary was built from, `unknown` outside a git checkout, with
/// `-modified` appended when the tree had uncommitted changes.
pub const COMMIT: &str = env!("SAMARA_GIT_COMMIT");
