//! Records the git commit the binary is built from, for `samara --version` and the provenance
//! of output files. Outside a git checkout (a source tarball, `cargo install` from a registry)
//! the commit is "unknown" and the build goes on.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    let text = String::from_utf8(out.stdout).ok()?;
    (out.status.success() && !text.trim().is_empty()).then(|| text.trim().to_string())
}

fn main() {
    let commit = git(&["rev-parse", "--short=12", "HEAD"]).map_or_else(
        || "unknown".to_string(),
        |c| {
            // a build from a tree with uncommitted changes says so
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"]).is_some();
            if dirty {
                format!("{c}-modified")
            } else {
                c
            }
        },
    );
    println!("cargo:rustc-env=SAMARA_GIT_COMMIT={commit}");
    // the target triple, for the minimum-Rust-version test (`cargo metadata --filter-platform`)
    let target = std::env::var("TARGET").unwrap_or_default();
    println!("cargo:rustc-env=SAMARA_BUILD_TARGET={target}");
    // rebuild when HEAD moves (a commit appends to logs/HEAD) or the index changes; a path that
    // does not exist would make cargo rerun this script on every build, so only existing ones
    for what in ["HEAD", "logs/HEAD", "index"] {
        if let Some(p) = git(&["rev-parse", "--git-path", what]) {
            if std::path::Path::new(&p).exists() {
                println!("cargo:rerun-if-changed={p}");
            }
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
}
