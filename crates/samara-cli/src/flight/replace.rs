//! An earlier run's files in the folder a new run flies into (run --force, rerun): moved
//! aside once the new run is written, removed once it is in place, or put back on a failure.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use super::names::SUMMARY_JSON;
use crate::output::{replaced_path, sync_dir};

/// An earlier run's files moved aside in its folder (run --force, rerun): each file's name
/// and where it waits, in the order they were moved (summary.json first).
pub(super) type Aside = Vec<(PathBuf, PathBuf)>;

/// Takes an earlier run out of `dir` once the new one is written (its files wait under
/// temporary names): its `summary.json` first, so the folder no longer holds a finished
/// run, then those of `names` that are there, each renamed to its [`replaced_path`] (quick)
/// and recorded in `aside` (also when a later one fails, so [`put_back`] can restore them).
/// The moved files are removed by [`remove_files`] once the new run is in place: freeing a
/// synced 5 MB file waits for the file system (3 to 13 ms measured on a busy ext4), better
/// done in a thread beside the folder's last sync than inside a rename over it.
pub(super) fn move_earlier_aside(dir: &Path, names: &[&str], aside: &mut Aside) -> Result<()> {
    for name in std::iter::once(&SUMMARY_JSON).chain(names) {
        let (path, old) = (dir.join(name), replaced_path(&dir.join(name)));
        match fs::rename(&path, &old) {
            Ok(()) => aside.push((path, old)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e).with_context(|| format!("moving aside {}", path.display())),
        }
    }
    Ok(())
}

/// Renames the files of [`move_earlier_aside`] back, over any new file put in their place
/// (summary.json last, so the run is finished again only when its files are back). Returns
/// false if one could not be put back (it stays under its temporary name).
pub(super) fn put_back(aside: &Aside) -> bool {
    let mut all = true;
    for (path, old) in aside.iter().rev() {
        all &= fs::rename(old, path).is_ok();
    }
    if all && crate::output::durable() {
        if let Some(dir) = aside.first().and_then(|(p, _)| p.parent()) {
            let _ = sync_dir(dir);
        }
    }
    all
}

/// Removes the files moved aside, each in a thread of its own if `threaded` (the caller
/// joins them), else one after the other. Right after the new run's syncs each removal waits
/// for the file system's journal (3 to 8 ms each, measured on a busy ext4): side by side they
/// wait together (a forced default run, interleaved with one removing them in turn: median
/// 62 ms against 80). A file it fails to remove is a stale temporary file, which a study's
/// resume removes.
pub(super) fn remove_files(aside: Aside, threaded: bool) -> Vec<std::thread::JoinHandle<()>> {
    let mut removing = Vec::new();
    for (_, old) in aside {
        let spawned = threaded
            .then(|| {
                let path = old.clone();
                std::thread::Builder::new()
                    .name("samara-remove".into())
                    .spawn(move || {
                        let _ = fs::remove_file(path);
                    })
                    .ok()
            })
            .flatten();
        match spawned {
            Some(job) => removing.push(job),
            // no thread: removed here
            None => {
                let _ = fs::remove_file(old);
            }
        }
    }
    removing
}
