//! The declared minimum Rust version is the real one: the highest `rust-version` that any
//! package of the resolved dependency tree (normal, build and dev, for this platform) declares.
//! A dependency update that needs a newer Rust fails here until the workspace says so.

use std::process::Command;

/// "1.88" or "1.88.0" as (1, 88, 0).
fn version(text: &str) -> (u64, u64, u64) {
    let mut parts = text.split('.').map(|p| p.parse::<u64>().unwrap_or(0));
    (
        parts.next().unwrap_or(0),
        parts.next().unwrap_or(0),
        parts.next().unwrap_or(0),
    )
}

#[test]
fn declared_rust_version_is_the_highest_any_dependency_needs() {
    let mut cmd = Command::new(env!("CARGO"));
    cmd.args(["metadata", "--format-version", "1", "--locked"])
        .current_dir(env!("CARGO_MANIFEST_DIR"));
    let target = env!("SAMARA_BUILD_TARGET");
    if !target.is_empty() {
        cmd.args(["--filter-platform", target]);
    }
    let out = cmd.output().expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let in_tree: std::collections::HashSet<&str> = meta["resolve"]["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|n| n["id"].as_str())
        .collect();
    let members: std::collections::HashSet<&str> = meta["workspace_members"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|m| m.as_str())
        .collect();
    let mut declared = None;
    let mut needed = ((0, 0, 0), String::new());
    for p in meta["packages"].as_array().unwrap() {
        let id = p["id"].as_str().unwrap_or_default();
        let Some(rv) = p["rust_version"].as_str() else {
            continue;
        };
        if members.contains(id) {
            let v = version(rv);
            assert!(
                declared.is_none_or(|d| d == v),
                "workspace members disagree on rust-version"
            );
            declared = Some(v);
        } else if in_tree.contains(id) && version(rv) > needed.0 {
            needed = (version(rv), format!("{} {}", p["name"], p["version"]));
        }
    }
    let declared = declared.expect("the workspace declares rust-version");
    assert_eq!(
        declared, needed.0,
        "Cargo.toml declares rust-version {declared:?} but the dependencies need {:?} ({}): \
         set the workspace's rust-version (and the README) to it",
        needed.0, needed.1
    );
}
