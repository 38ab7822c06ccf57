//! All file output: artifacts are written to a temporary file beside their destination and
//! renamed into place when complete, so no file ever appears truncated under its final name.

use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

/// Writing an output failed.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {reason}", crate::message::one_line(&path.display().to_string()))]
pub struct OutputError {
    pub path: PathBuf,
    pub reason: io::Error,
}

/// A destination given on the command line: a file, or `-` for standard output.
pub(crate) enum Sink {
    Stdout(BufWriter<io::Stdout>),
    File(AtomicFile),
    /// An existing device, FIFO or socket (`/dev/null`, a named pipe): written in place,
    /// never replaced by a rename.
    Special {
        path: PathBuf,
        writer: BufWriter<std::fs::File>,
    },
}

/// Whether `path` exists and is something other than a regular file or folder, following
/// symbolic links (a device, a FIFO, a socket).
fn is_special(path: &Path) -> bool {
    std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Opens `path` with `options`, never waiting for the other end: a named pipe that nothing
/// reads is an error at once ("a named pipe with no reader"), not a command that hangs past
/// its `--timeout`. Once open, writes block as usual (they wait for a slow reader).
pub(crate) fn open_without_waiting(
    options: &mut std::fs::OpenOptions,
    path: &Path,
) -> io::Result<std::fs::File> {
    #[cfg(unix)]
    {
        use std::os::fd::AsRawFd;
        use std::os::unix::fs::OpenOptionsExt;
        let file =
            options
                .custom_flags(libc::O_NONBLOCK)
                .open(path)
                .map_err(|error| match error.raw_os_error() {
                    // Not BrokenPipe: that is a reader who left, which armsim meets quietly.
                    Some(libc::ENXIO) => {
                        io::Error::other("a named pipe with no reader (start what reads it first)")
                    }
                    _ => error,
                })?;
        // SAFETY: F_GETFL and F_SETFL on a descriptor this function owns, open for its
        // lifetime; they touch only the descriptor's status flags.
        unsafe {
            let fd = file.as_raw_fd();
            let flags = libc::fcntl(fd, libc::F_GETFL);
            if flags >= 0 {
                libc::fcntl(fd, libc::F_SETFL, flags & !libc::O_NONBLOCK);
            }
        }
        Ok(file)
    }
    #[cfg(not(unix))]
    {
        options.open(path)
    }
}

impl Sink {
    /// Opens `path`, or standard output for `-`.
    pub fn open(path: &Path) -> Result<Self, OutputError> {
        if path == Path::new("-") {
            return Ok(Sink::Stdout(BufWriter::new(io::stdout())));
        }
        if is_special(path) {
            let file = open_without_waiting(std::fs::OpenOptions::new().write(true), path)
                .map_err(|reason| OutputError {
                    path: path.to_path_buf(),
                    reason,
                })?;
            return Ok(Sink::Special {
                path: path.to_path_buf(),
                writer: BufWriter::new(file),
            });
        }
        AtomicFile::create(path).map(Sink::File)
    }

    pub(crate) fn write_all(&mut self, bytes: &[u8]) -> Result<(), OutputError> {
        match self {
            Sink::Stdout(out) => out.write_all(bytes).map_err(|reason| OutputError {
                path: PathBuf::from("<stdout>"),
                reason,
            }),
            Sink::File(file) => file.write_all(bytes),
            Sink::Special { path, writer } => {
                writer.write_all(bytes).map_err(|reason| OutputError {
                    path: path.clone(),
                    reason,
                })
            }
        }
    }

    /// Flushes standard output or a special file, or puts the file in place.
    pub fn finish(self) -> Result<(), OutputError> {
        match self {
            Sink::Stdout(mut out) => out.flush().map_err(|reason| OutputError {
                path: PathBuf::from("<stdout>"),
                reason,
            }),
            Sink::File(file) => file.commit(),
            Sink::Special { path, mut writer } => writer
                .flush()
                .map_err(|reason| OutputError { path, reason }),
        }
    }
}

/// A file being written under a temporary name in its destination's folder; dropped
/// without [`commit`](Self::commit), it is removed.
pub struct AtomicFile {
    path: PathBuf,
    writer: BufWriter<Temporary>,
}

/// A failure to create the temporary file, said of the destination: a missing folder by
/// its name ("folder missing/ does not exist"), anything else as the system's own error
/// without tempfile's "at path …" (the temporary name, which the user never gave).
fn without_temporary_name(error: io::Error, folder: &Path) -> io::Error {
    match std::fs::metadata(folder) {
        Err(_) if std::fs::symlink_metadata(folder).is_err() => io::Error::new(
            io::ErrorKind::NotFound,
            format!("folder {}/ does not exist", folder.display()),
        ),
        Ok(metadata) if !metadata.is_dir() => io::Error::new(
            io::ErrorKind::NotADirectory,
            format!("{} is a file, not a folder", folder.display()),
        ),
        // tempfile keeps the system's error inside its own, without its code: the kind
        // is what can be said of it ("permission denied").
        _ => io::Error::from(error.kind()),
    }
}

/// The temporary file, written through its `File`: tempfile's own `Write` adds the
/// temporary name to every error ("… at path \".x.csv.09lK9i.part\""), a name the user
/// never gave; the error names the destination instead.
struct Temporary(NamedTempFile);

impl Write for Temporary {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        self.0.as_file_mut().write(bytes)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.0.as_file_mut().flush()
    }
}

impl AtomicFile {
    /// Starts writing `path`, a destination named on the command line. Renaming over
    /// anything but a regular file would replace it, so an existing device, FIFO, socket or
    /// folder there is an error (a symbolic link is followed, and its target replaced: the
    /// user named it). Files inside an output folder use [`create_inside`](Self::create_inside).
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        let fail = |reason| OutputError {
            path: path.to_path_buf(),
            reason,
        };
        if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
            return Err(fail(io::Error::other(
                "is not a regular file, and would be replaced",
            )));
        }
        let resolved;
        let path = match std::fs::symlink_metadata(path) {
            Ok(m) if m.file_type().is_symlink() => {
                resolved = std::fs::canonicalize(path).map_err(fail)?;
                resolved.as_path()
            }
            _ => path,
        };
        let folder = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        Self::temporary(path, folder)
    }

    /// Starts writing `path`, a file below output folder `root`: the folders between are
    /// made, and neither they nor anything already at `path` is followed if it is a
    /// symbolic link (see [`crate::publish::confined`]). A link at `path` itself is replaced by the
    /// file, its target left alone; a folder, device, FIFO or socket there is an error.
    pub fn create_inside(root: &Path, path: &Path) -> Result<Self, OutputError> {
        let fail = |reason| OutputError {
            path: path.to_path_buf(),
            reason,
        };
        let folder = path.parent().unwrap_or(root);
        crate::publish::confined::create_dirs(root, folder).map_err(fail)?;
        match std::fs::symlink_metadata(path) {
            Ok(m) if !m.is_file() && !m.file_type().is_symlink() => {
                return Err(fail(io::Error::other(
                    "is not a regular file, and would be replaced",
                )));
            }
            _ => {}
        }
        Self::temporary(path, folder)
    }

    /// A temporary file in `folder` that [`commit`](Self::commit) renames to `path`.
    fn temporary(path: &Path, folder: &Path) -> Result<Self, OutputError> {
        let fail = |reason| OutputError {
            path: path.to_path_buf(),
            reason,
        };
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let prefix = format!(".{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".part");
        // Artifacts are ordinary files (0666 less the umask), not tempfile's private 0600.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let temp = builder
            .tempfile_in(folder)
            .map_err(|error| fail(without_temporary_name(error, folder)))?;
        Ok(Self {
            path: path.to_path_buf(),
            writer: BufWriter::with_capacity(1 << 16, Temporary(temp)),
        })
    }

    pub(crate) fn write_all(&mut self, bytes: &[u8]) -> Result<(), OutputError> {
        self.writer.write_all(bytes).map_err(|reason| OutputError {
            path: self.path.clone(),
            reason,
        })
    }

    /// Flushes, syncs and renames the file to its destination.
    pub fn commit(self) -> Result<(), OutputError> {
        let path = self.path;
        let fail = |reason| OutputError {
            path: path.clone(),
            reason,
        };
        let Temporary(temp) = self.writer.into_inner().map_err(|e| fail(e.into_error()))?;
        temp.as_file().sync_all().map_err(fail)?;
        temp.persist(&path).map_err(|e| fail(e.error))?;
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        self.writer.write(bytes)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer.flush()
    }
}

/// Counts and hashes (SHA-256) what passes through to `inner`.
pub(crate) struct Hashing<W> {
    pub inner: W,
    hasher: sha2::Sha256,
    bytes: u64,
}

impl<W: Write> Hashing<W> {
    pub fn new(inner: W) -> Self {
        use sha2::Digest;
        Self {
            inner,
            hasher: sha2::Sha256::new(),
            bytes: 0,
        }
    }

    /// The writer, the byte count and the lowercase hex SHA-256 of everything written.
    pub fn finish(self) -> (W, u64, String) {
        use sha2::Digest;
        (self.inner, self.bytes, hex(&self.hasher.finalize()))
    }
}

impl<W: Write> Write for Hashing<W> {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        use sha2::Digest;
        let written = self.inner.write(bytes)?;
        self.hasher.update(&bytes[..written]);
        self.bytes += written as u64;
        Ok(written)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

/// Lowercase hex of `bytes`.
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The SHA-256 of `bytes`, lowercase hex.
pub fn sha256(bytes: &[u8]) -> String {
    use sha2::Digest;
    hex(&sha2::Sha256::digest(bytes))
}

/// Removes temporary files that a killed earlier write of `path` left beside it
/// (`.<name>.*.part`); missing folders and files are fine.
pub(crate) fn remove_stale_parts(path: &Path) {
    let (Some(folder), Some(name)) = (path.parent(), path.file_name()) else {
        return;
    };
    let folder = if folder.as_os_str().is_empty() {
        Path::new(".")
    } else {
        folder
    };
    let prefix = format!(".{}.", name.to_string_lossy());
    let Ok(entries) = std::fs::read_dir(folder) else {
        return;
    };
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let file_name = file_name.to_string_lossy();
        if file_name.starts_with(&prefix) && file_name.ends_with(".part") {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Writes `bytes` to `path`, below output folder `root`, atomically and without following a
/// symbolic link ([`AtomicFile::create_inside`]).
pub fn write_inside(root: &Path, path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut file = AtomicFile::create_inside(root, path)?;
    file.write_all(bytes)?;
    file.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Writes `bytes` to `path` atomically.
    fn write_file(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
        let mut file = AtomicFile::create(path)?;
        file.write_all(bytes)?;
        file.commit()
    }

    #[test]
    fn nothing_appears_until_commit_and_a_dropped_file_leaves_nothing() {
        let folder = tempfile::tempdir().unwrap();
        let path = folder.path().join("a.csv");
        let mut file = AtomicFile::create(&path).unwrap();
        file.write_all(b"partial").unwrap();
        assert!(!path.exists());
        drop(file);
        assert_eq!(std::fs::read_dir(folder.path()).unwrap().count(), 0);
        write_file(&path, b"whole").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"whole");
        assert_eq!(std::fs::read_dir(folder.path()).unwrap().count(), 1);
    }

    #[cfg(unix)]
    #[test]
    fn devices_are_written_in_place_never_renamed_over() {
        use std::os::unix::fs::FileTypeExt;
        let mut sink = Sink::open(Path::new("/dev/null")).unwrap();
        sink.write_all(b"discarded").unwrap();
        sink.finish().unwrap();
        assert!(
            std::fs::metadata("/dev/null")
                .unwrap()
                .file_type()
                .is_char_device()
        );
        assert!(AtomicFile::create(Path::new("/dev/null")).is_err());
        let folder = tempfile::tempdir().unwrap();
        assert!(
            AtomicFile::create(folder.path()).is_err(),
            "a folder is not replaced"
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_symbolic_link_is_followed() {
        let folder = tempfile::tempdir().unwrap();
        let target = folder.path().join("target.csv");
        std::fs::write(&target, b"old").unwrap();
        let link = folder.path().join("link.csv");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        write_file(&link, b"new").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
    }

    #[cfg(unix)]
    #[test]
    fn inside_an_output_folder_a_link_is_replaced_never_followed() {
        let folder = tempfile::tempdir().unwrap();
        let target = folder.path().join("target.png");
        std::fs::write(&target, b"old").unwrap();
        let root = folder.path().join("out");
        std::fs::create_dir(&root).unwrap();
        let link = root.join("f.png");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        write_inside(&root, &link, b"new").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"old");
        assert_eq!(std::fs::read(&link).unwrap(), b"new");
        assert!(std::fs::symlink_metadata(&link).unwrap().is_file());
        std::os::unix::fs::symlink(folder.path(), root.join("sy")).unwrap();
        assert!(write_inside(&root, &root.join("sy/target.png"), b"new").is_err());
        assert!(write_inside(&root, &root.join("sy/sub/x.png"), b"new").is_err());
        assert_eq!(std::fs::read(&target).unwrap(), b"old");
        assert!(!folder.path().join("sub").exists());
    }

    #[test]
    fn stale_parts_of_a_file_are_removed_and_nothing_else() {
        let folder = tempfile::tempdir().unwrap();
        let path = folder.path().join("arm.gif");
        for name in [
            ".arm.gif.x1.part",
            ".arm.gif.x2.part",
            ".other.gif.x.part",
            "arm.gif",
        ] {
            std::fs::write(folder.path().join(name), b"x").unwrap();
        }
        remove_stale_parts(&path);
        let mut left: Vec<_> = std::fs::read_dir(folder.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        assert_eq!(left, [".other.gif.x.part", "arm.gif"]);
    }

    #[test]
    fn hashes_match_known_digests() {
        // FIPS 180-2 example: SHA-256("abc").
        assert_eq!(
            sha256(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        let mut writer = Hashing::new(Vec::new());
        writer.write_all(b"a").unwrap();
        writer.write_all(b"bc").unwrap();
        let (inner, bytes, digest) = writer.finish();
        assert_eq!((inner, bytes), (b"abc".to_vec(), 3));
        assert_eq!(digest, sha256(b"abc"));
    }

    #[test]
    fn unwritable_folder_names_the_path() {
        let error = write_file(Path::new("/nonexistent-folder/a.csv"), b"x").unwrap_err();
        assert!(
            error
                .to_string()
                .starts_with("cannot write /nonexistent-folder/a.csv: ")
        );
    }
}
