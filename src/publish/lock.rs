//! Advisory locks that let renders share an output folder: one per scenario folder, held
//! while it is rendered, and one per output folder, held while its manifests and gallery
//! are rewritten and stale files deleted (exclusive), or while `diff` reads the folder
//! (shared). Always taken in that order (scenario, then folder), so two renders never wait
//! on each other in a circle.
//!
//! The locks are `flock`-style locks from the standard library (`File::lock`, stable since
//! Rust 1.89): the kernel drops them when the process dies, so a killed render never leaves
//! a folder locked. The lock files stay; removing them would race with a render opening one.
//! A wait is polled ([`POLL`]) so that it ends at a deadline (`render --timeout`).

use std::fs::{File, OpenOptions, TryLockError};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::publish::output::OutputError;

/// The folder of an output folder's lock files (and of the entries a render has taken out
/// of the manifests while it replaces their files), so scenario folders hold only outputs.
pub(crate) const LOCKS: &str = ".armsim-locks";

/// How often a waiting render tries the lock again.
pub const POLL: Duration = Duration::from_millis(50);

/// A held lock; dropping it releases the lock.
#[derive(Debug)]
pub struct Lock {
    _file: File,
}

pub use crate::deadline::Deadline;

/// Taking a lock failed.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    #[error(transparent)]
    Io(#[from] OutputError),
    #[error(
        "timed out after {} waiting for the lock on {} held by another render",
        crate::deadline::seconds(*.limit),
        crate::message::one_line(&.folder.display().to_string())
    )]
    TimedOut { folder: PathBuf, limit: Duration },
}

/// Exclusive or shared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Exclusive,
    Shared,
}

/// Takes the exclusive lock of scenario folder `name` of output folder `out`, waiting
/// while another process holds it, until `deadline` if there is one; `on_wait` is called
/// once, before waiting, if it has to wait.
pub fn scenario(
    out: &Path,
    name: &str,
    deadline: Option<Deadline>,
    on_wait: impl FnOnce(&Path),
) -> Result<Lock, LockError> {
    let path = out.join(LOCKS).join(format!("{name}.lock"));
    acquire(
        out,
        &path,
        &out.join(name),
        Mode::Exclusive,
        deadline,
        on_wait,
    )
}

/// Takes the exclusive lock of output folder `out`'s manifests and gallery, waiting until
/// `deadline` if there is one.
pub fn folder(out: &Path, deadline: Option<Deadline>) -> Result<Lock, LockError> {
    acquire(
        out,
        &folder_lock(out),
        out,
        Mode::Exclusive,
        deadline,
        |_| {},
    )
}

/// Takes output folder `out`'s lock shared, to read its manifests and files while no render
/// rewrites them. A folder without a manifest is not locked (and gets no lock folder), nor
/// one that cannot hold a lock file (read-only: no render can write there either): `None`.
pub(crate) fn folder_shared(out: &Path) -> Result<Option<Lock>, LockError> {
    if crate::publish::manifest::manifest_files(out).map_or(true, |files| files.is_empty()) {
        return Ok(None);
    }
    match acquire(out, &folder_lock(out), out, Mode::Shared, None, |_| {}) {
        Ok(lock) => Ok(Some(lock)),
        Err(LockError::Io(error))
            if matches!(
                error.reason.kind(),
                std::io::ErrorKind::PermissionDenied | std::io::ErrorKind::ReadOnlyFilesystem
            ) =>
        {
            Ok(None)
        }
        Err(error) => Err(error),
    }
}

/// Takes the lock file `path` of `folder` (below output folder `out`; made if missing, no
/// link followed) in `mode`.
fn acquire(
    out: &Path,
    path: &Path,
    folder: &Path,
    mode: Mode,
    deadline: Option<Deadline>,
    on_wait: impl FnOnce(&Path),
) -> Result<Lock, LockError> {
    let fail = |reason| OutputError {
        path: path.to_path_buf(),
        reason,
    };
    if let Some(parent) = path.parent() {
        crate::publish::confined::create_dirs(out, parent).map_err(fail)?;
    }
    let mut options = OpenOptions::new();
    options.create(true).truncate(false).write(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // A link planted as the lock file is not followed (ELOOP), nor a FIFO waited on.
        options.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK);
    }
    let file = options.open(path).map_err(fail)?;
    let attempt = |file: &File| match mode {
        Mode::Exclusive => file.try_lock(),
        Mode::Shared => file.try_lock_shared(),
    };
    match attempt(&file) {
        Ok(()) => return Ok(Lock { _file: file }),
        Err(TryLockError::WouldBlock) => on_wait(folder),
        Err(TryLockError::Error(reason)) => return Err(fail(reason).into()),
    }
    let Some(deadline) = deadline else {
        match mode {
            Mode::Exclusive => file.lock(),
            Mode::Shared => file.lock_shared(),
        }
        .map_err(fail)?;
        return Ok(Lock { _file: file });
    };
    loop {
        let now = Instant::now();
        if now >= deadline.at {
            return Err(LockError::TimedOut {
                folder: folder.to_path_buf(),
                limit: deadline.limit,
            });
        }
        std::thread::sleep(POLL.min(deadline.at - now));
        match attempt(&file) {
            Ok(()) => return Ok(Lock { _file: file }),
            Err(TryLockError::WouldBlock) => {}
            Err(TryLockError::Error(reason)) => return Err(fail(reason).into()),
        }
    }
}

/// The lock file of output folder `out`'s manifests and gallery (a name no scenario folder's
/// lock can take: those end in `.lock` after a file stem, this has no stem).
fn folder_lock(out: &Path) -> PathBuf {
    out.join(LOCKS).join(".manifest")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_holder_waits_and_says_so_once() {
        let folder = tempfile::tempdir().unwrap();
        let out = folder.path().to_path_buf();
        let first = scenario(&out, "x", None, |_| panic!("nobody holds it yet")).unwrap();
        let (sender, receiver) = std::sync::mpsc::channel();
        let waiter = {
            let out = out.clone();
            std::thread::spawn(move || {
                let mut told = 0;
                let _lock = scenario(&out, "x", None, |_| told += 1).unwrap();
                sender.send(told).unwrap();
            })
        };
        std::thread::sleep(Duration::from_millis(100));
        assert!(receiver.try_recv().is_err(), "the waiter did not wait");
        drop(first);
        assert_eq!(receiver.recv().unwrap(), 1);
        waiter.join().unwrap();
    }

    #[test]
    fn a_wait_ends_at_the_deadline_with_the_folder_named() {
        let dir = tempfile::tempdir().unwrap();
        let _held = folder(dir.path(), None).unwrap();
        let started = Instant::now();
        let error = folder(
            dir.path(),
            Some(Deadline::after(Duration::from_millis(300))),
        )
        .unwrap_err();
        let waited = started.elapsed();
        assert!(waited >= Duration::from_millis(300), "{waited:?}");
        assert!(waited < Duration::from_secs(2), "{waited:?}");
        let message = error.to_string();
        assert!(
            message.starts_with("timed out after 0.3 s waiting for the lock on ")
                && message.ends_with(" held by another render"),
            "{message}"
        );
    }

    #[test]
    fn shared_holders_do_not_wait_for_each_other_but_a_writer_does() {
        let dir = tempfile::tempdir().unwrap();
        assert!(
            folder_shared(dir.path()).unwrap().is_none(),
            "no manifest, no lock"
        );
        assert!(!dir.path().join(LOCKS).exists());
        std::fs::write(dir.path().join("manifest.json"), "[]").unwrap();
        let a = folder_shared(dir.path()).unwrap().unwrap();
        let b = folder_shared(dir.path()).unwrap().unwrap();
        let short = || Some(Deadline::after(Duration::from_millis(100)));
        assert!(matches!(
            folder(dir.path(), short()),
            Err(LockError::TimedOut { .. })
        ));
        drop((a, b));
        folder(dir.path(), short()).unwrap();
    }
}
