//! Advisory locks that let renders share an output folder: one per scenario folder, held
//! while it is rendered, and one per output folder, held while its manifests and gallery
//! are rewritten. Always taken in that order (scenario, then folder), so two renders never
//! wait on each other in a circle.
//!
//! The locks are `flock`-style locks from the standard library (`File::lock`, stable since
//! Rust 1.89): the kernel drops them when the process dies, so a killed render never leaves
//! a folder locked. The lock files stay; removing them would race with a render opening one.

use std::fs::{File, OpenOptions, TryLockError};
use std::path::{Path, PathBuf};

use crate::output::OutputError;

/// The folder of an output folder's lock files, so scenario folders hold only outputs.
pub const LOCKS: &str = ".armsim-locks";

/// A held lock; dropping it releases the lock.
#[derive(Debug)]
pub struct Lock {
    _file: File,
}

/// Takes the exclusive lock on `path` (created if missing), waiting as long as another
/// process holds it; `on_wait` is called once, before waiting, if it has to wait.
pub fn acquire(path: &Path, on_wait: impl FnOnce(&Path)) -> Result<Lock, OutputError> {
    let fail = |reason| OutputError {
        path: path.to_path_buf(),
        reason,
    };
    if let Some(folder) = path.parent() {
        std::fs::create_dir_all(folder).map_err(fail)?;
    }
    let file = OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(path)
        .map_err(fail)?;
    match file.try_lock() {
        Ok(()) => {}
        Err(TryLockError::WouldBlock) => {
            on_wait(path);
            file.lock().map_err(fail)?;
        }
        Err(TryLockError::Error(reason)) => return Err(fail(reason)),
    }
    Ok(Lock { _file: file })
}

/// The lock file of scenario folder `name` of output folder `out`.
pub fn scenario_lock(out: &Path, name: &str) -> PathBuf {
    out.join(LOCKS).join(format!("{name}.lock"))
}

/// The lock file of output folder `out`'s manifests and gallery (a name no scenario folder's
/// lock can take: those end in `.lock` after a file stem, this has no stem).
pub fn folder_lock(out: &Path) -> PathBuf {
    out.join(LOCKS).join(".manifest")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_holder_waits_and_says_so_once() {
        let folder = tempfile::tempdir().unwrap();
        let path = folder.path().join("x.lock");
        let first = acquire(&path, |_| panic!("nobody holds it yet")).unwrap();
        let (sender, receiver) = std::sync::mpsc::channel();
        let waiter = {
            let path = path.clone();
            std::thread::spawn(move || {
                let mut told = 0;
                let _lock = acquire(&path, |_| told += 1).unwrap();
                sender.send(told).unwrap();
            })
        };
        std::thread::sleep(std::time::Duration::from_millis(100));
        assert!(receiver.try_recv().is_err(), "the waiter did not wait");
        drop(first);
        assert_eq!(receiver.recv().unwrap(), 1);
        waiter.join().unwrap();
    }
}
