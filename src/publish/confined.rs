//! File operations confined to a folder: nothing armsim writes, deletes or reads inside an
//! output folder (or a diff report folder) goes through a symbolic link out of it.
//!
//! How: every component of a path below the folder is checked with `symlink_metadata`
//! before acting, and a link is an error, never followed. The folder itself (`--out DIR`,
//! the folders given to `diff`) may be a link: the user named it. Files are then
//!
//! - written by a temporary file in the checked parent folder renamed over the name (a
//!   rename onto a link replaces the link itself, not its target; see
//!   [`crate::publish::output::AtomicFile::create_inside`]);
//! - deleted with `unlink`, which removes a link itself, never its target;
//! - read only if regular, opened with `O_NOFOLLOW | O_NONBLOCK` (a link swapped in after the
//!   check fails to open, a FIFO cannot block) and checked again on the open file (`fstat`),
//!   up to a size cap.
//!
//! Not guarded against: another process swapping a checked parent folder for a link between
//! the check and the act (only someone who can already write into the folder can).

use std::io::{self, Read};
use std::path::{Component, Path, PathBuf};

/// The most `diff` (and the gallery, and a manifest read) reads of one file: 1 GiB. A 16 384²
/// px PNG, the largest picture `render` writes, is well under it.
pub const MAX_READ_BYTES: u64 = 1 << 30;

fn refuse(path: &Path, why: &str) -> io::Error {
    io::Error::other(format!(
        "{} {why} (armsim follows no links inside an output folder)",
        crate::message::one_line(&path.display().to_string())
    ))
}

/// The components of `path` below `root`: `path` must be `root` joined with plain names.
fn below<'a>(root: &Path, path: &'a Path) -> io::Result<Vec<&'a std::ffi::OsStr>> {
    let relative = path.strip_prefix(root).map_err(|_| {
        io::Error::other(format!(
            "{} is not inside {}",
            path.display(),
            root.display()
        ))
    })?;
    relative
        .components()
        .map(|c| match c {
            Component::Normal(name) => Ok(name),
            _ => Err(io::Error::other(format!(
                "{} is not a plain path inside {}",
                path.display(),
                root.display()
            ))),
        })
        .collect()
}

/// Checks that no existing component of `path` below `root` is a symbolic link, and that
/// every one but the last is a folder. What does not exist yet is fine.
pub fn check(root: &Path, path: &Path) -> io::Result<()> {
    let parts = below(root, path)?;
    let mut at = root.to_path_buf();
    for (i, part) in parts.iter().enumerate() {
        at.push(part);
        match std::fs::symlink_metadata(&at) {
            Ok(m) if m.file_type().is_symlink() => return Err(refuse(&at, "is a symbolic link")),
            Ok(m) if i + 1 < parts.len() && !m.is_dir() => {
                return Err(refuse(&at, "is not a folder"));
            }
            Ok(_) => {}
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
            Err(e) => return Err(e),
        }
    }
    Ok(())
}

/// Makes folder `dir` below `root` and the folders between, refusing any that is a link.
pub(crate) fn create_dirs(root: &Path, dir: &Path) -> io::Result<()> {
    let parts = below(root, dir)?;
    let mut at = root.to_path_buf();
    for part in parts {
        at.push(part);
        match std::fs::symlink_metadata(&at) {
            Ok(m) if m.file_type().is_symlink() => return Err(refuse(&at, "is a symbolic link")),
            Ok(m) if !m.is_dir() => return Err(refuse(&at, "is not a folder")),
            Ok(_) => {}
            Err(e) if e.kind() == io::ErrorKind::NotFound => match std::fs::create_dir(&at) {
                Ok(()) => {}
                // Another render made it meanwhile: check it again.
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => {
                    if !std::fs::symlink_metadata(&at).is_ok_and(|m| m.is_dir()) {
                        return Err(refuse(&at, "is not a folder"));
                    }
                }
                Err(e) => return Err(e),
            },
            Err(e) => return Err(e),
        }
    }
    Ok(())
}

/// Deletes file `path` below `root` (a link there is removed, its target left alone); a
/// file that is not there is fine.
pub fn remove_file(root: &Path, path: &Path) -> io::Result<()> {
    check(root, path.parent().unwrap_or(root))?;
    match std::fs::remove_file(path) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        other => other,
    }
}

/// Opens `path` for reading with no-follow semantics: `O_NOFOLLOW` (a link fails to open)
/// and `O_NONBLOCK` (a FIFO swapped in cannot block the open).
fn open_no_follow(path: &Path) -> io::Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK);
    }
    options.open(path)
}

/// Reads regular file `path` below `root`, at most `cap` bytes: a link, a folder, a FIFO, a
/// device or a socket anywhere on the way is an error, and so is a longer file.
pub fn read(root: &Path, path: &Path, cap: u64) -> io::Result<Vec<u8>> {
    check(root, path)?;
    let metadata = std::fs::symlink_metadata(path)?;
    if !metadata.is_file() {
        return Err(io::Error::other(
            "is not a regular file (a folder, FIFO, device or socket); armsim reads only files",
        ));
    }
    let file = open_no_follow(path)?;
    let metadata = file.metadata()?;
    if !metadata.is_file() {
        return Err(io::Error::other("is not a regular file"));
    }
    let too_long = || {
        io::Error::other(format!(
            "is more than {} MiB, the most armsim reads of one file",
            cap >> 20
        ))
    };
    if metadata.len() > cap {
        return Err(too_long());
    }
    let mut bytes = Vec::with_capacity(metadata.len() as usize);
    file.take(cap + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > cap {
        return Err(too_long());
    }
    Ok(bytes)
}

/// Whether `path` is `root` or below it, compared as written (both made absolute).
pub(crate) fn is_within(root: &Path, path: &Path) -> bool {
    let absolute = |p: &Path| -> PathBuf {
        let p = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
        std::fs::canonicalize(&p).unwrap_or(p)
    };
    absolute(path).starts_with(absolute(root))
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::os::unix::fs::symlink;

    #[test]
    fn links_below_the_root_are_refused_and_the_root_may_be_one() {
        let base = tempfile::tempdir().unwrap();
        let outside = base.path().join("outside");
        std::fs::create_dir(&outside).unwrap();
        std::fs::write(outside.join("f.png"), b"outside").unwrap();
        let root = base.path().join("out");
        std::fs::create_dir(&root).unwrap();
        symlink(&outside, root.join("sy")).unwrap();
        symlink(outside.join("f.png"), root.join("f.png")).unwrap();
        assert!(check(&root, &root.join("sy/f.png")).is_err());
        assert!(create_dirs(&root, &root.join("sy/sub")).is_err());
        assert!(!outside.join("sub").exists());
        assert!(read(&root, &root.join("f.png"), MAX_READ_BYTES).is_err());
        assert!(read(&root, &root.join("sy/f.png"), MAX_READ_BYTES).is_err());
        assert!(remove_file(&root, &root.join("sy/f.png")).is_err());
        remove_file(&root, &root.join("f.png")).unwrap();
        assert_eq!(std::fs::read(outside.join("f.png")).unwrap(), b"outside");
        // The root itself is the user's to choose.
        let linked_root = base.path().join("linked");
        symlink(&outside, &linked_root).unwrap();
        assert_eq!(
            read(&linked_root, &linked_root.join("f.png"), 100).unwrap(),
            b"outside"
        );
        assert!(read(&linked_root, &linked_root.join("f.png"), 3).is_err());
        create_dirs(&root, &root.join("a/b")).unwrap();
        assert!(root.join("a/b").is_dir());
    }
}
