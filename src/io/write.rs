//! Where output goes, and how it gets there whole or not at all.
//!
//! A destination path is resolved first ([`Destination::of`]):
//!
//! * `-` is standard output, and so is any path that leads to the file standard output
//!   writes to (`/dev/stdout`, `/proc/self/fd/1`): the stream itself is written, so a shell's
//!   pipe or append (`>>`) gets what it asked for;
//! * a special file (a terminal, a FIFO, a socket, `/dev/null`) is written through: opened
//!   and written, never replaced (a rename would put a regular file in its place);
//! * a symbolic link is followed to its target, which is then written like any file (the
//!   link stays a link);
//! * a directory is refused;
//! * anything else is a regular file, new or to be replaced: the output goes to a temporary
//!   file beside it, which is synced and renamed over it, so a reader sees the old file or the
//!   new one, never half of one. A replaced file keeps its permissions; a new one gets
//!   `0666` less the umask.
//!
//! [`write_set`] writes several files into a directory (created when missing) as a set: every
//! file is written to a temporary first, and only when all are written are they renamed into
//! place, so a failure leaves no partial set behind.

use crate::error::Error;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A resolved output destination.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Destination {
    /// Standard output (`-`).
    Stdout,
    /// A special file, written through.
    Special(PathBuf),
    /// A regular file (new, or replaced atomically), symbolic links followed.
    File(PathBuf),
}

/// Most symbolic links followed in a row before a path is refused (a loop).
const MAX_LINKS: usize = 32;

fn failure(path: &Path, source: std::io::Error) -> Error {
    Error::Output {
        path: path.to_path_buf(),
        source,
    }
}

fn refused(path: &Path, why: String) -> Error {
    failure(path, std::io::Error::other(why))
}

impl Destination {
    /// Resolves `path` (module docs).
    pub fn of(path: &Path) -> Result<Self, Error> {
        if path.as_os_str() == "-" {
            return Ok(Destination::Stdout);
        }
        match std::fs::metadata(path) {
            Ok(meta) if is_standard_output(&meta) => Ok(Destination::Stdout),
            Ok(meta) if meta.is_dir() => Err(refused(path, "it is a directory".into())),
            Ok(meta) if meta.is_file() => std::fs::canonicalize(path)
                .map(Destination::File)
                .map_err(|e| failure(path, e)),
            Ok(_) => Ok(Destination::Special(path.to_path_buf())),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                dangling_target(path).map(Destination::File)
            }
            Err(e) => Err(failure(path, e)),
        }
    }
}

/// Whether `meta` is the file this process's standard output writes to (`/dev/stdout`,
/// `/proc/self/fd/1`, or the file a shell redirected it to): then writing to the stream
/// itself keeps what the shell asked for (an append stays an append).
fn is_standard_output(meta: &std::fs::Metadata) -> bool {
    #[cfg(unix)]
    {
        use std::os::fd::AsFd;
        use std::os::unix::fs::MetadataExt;
        let stdout = std::io::stdout();
        let Ok(fd) = stdout.as_fd().try_clone_to_owned() else {
            return false;
        };
        match std::fs::File::from(fd).metadata() {
            Ok(own) => own.dev() == meta.dev() && own.ino() == meta.ino(),
            Err(_) => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = meta;
        false
    }
}

/// The file a path that does not exist yet names: itself, or the end of its chain of
/// symbolic links when it is a dangling link (the file is created there).
fn dangling_target(path: &Path) -> Result<PathBuf, Error> {
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match std::fs::symlink_metadata(&current) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let target = std::fs::read_link(&current).map_err(|e| failure(path, e))?;
                current = match current.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            }
            _ => return Ok(current),
        }
    }
    Err(refused(
        path,
        format!("more than {MAX_LINKS} symbolic links in a row (a loop?)"),
    ))
}

/// Writes `contents` to `path` (module docs).
pub fn write_atomic(path: &Path, contents: &str) -> Result<(), Error> {
    write_bytes(path, contents.as_bytes())
}

/// Writes `bytes` to `path` (module docs).
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    match Destination::of(path)? {
        Destination::Stdout => {
            let mut out = std::io::stdout().lock();
            out.write_all(bytes)
                .and_then(|_| out.flush())
                .map_err(|e| failure(path, e))
        }
        Destination::Special(target) => std::fs::OpenOptions::new()
            .write(true)
            .open(&target)
            .and_then(|mut f| f.write_all(bytes))
            .map_err(|e| failure(path, e)),
        Destination::File(target) => replace_with(path, &target, "", |tmp| {
            std::fs::write(tmp, bytes).map_err(|e| failure(path, e))
        }),
    }
}

/// Lets `write` fill a file whose name ends in `suffix` (which some encoders read), then puts
/// its bytes at `path` (module docs). Nothing is left behind on error.
pub fn write_atomic_with(
    path: &Path,
    suffix: &str,
    write: impl FnOnce(&Path) -> Result<(), Error>,
) -> Result<(), Error> {
    match Destination::of(path)? {
        Destination::File(target) => replace_with(path, &target, suffix, write),
        Destination::Stdout | Destination::Special(_) => {
            let tmp = tempfile::Builder::new()
                .prefix(".craneplan-")
                .suffix(suffix)
                .tempfile()
                .map_err(|e| failure(path, std::io::Error::from(e.kind())))?;
            write(tmp.path())?;
            let bytes = std::fs::read(tmp.path()).map_err(|e| failure(path, e))?;
            write_bytes(path, &bytes)
        }
    }
}

/// A temporary file beside `target`, filled by `write`, synced, then renamed over `target`
/// with `target`'s permissions when it exists. `shown` is the path as the user gave it.
fn replace_with(
    shown: &Path,
    target: &Path,
    suffix: &str,
    write: impl FnOnce(&Path) -> Result<(), Error>,
) -> Result<(), Error> {
    let tmp = temporary_beside(shown, target, suffix)?;
    write(tmp.path())?;
    tmp.as_file().sync_all().map_err(|e| failure(shown, e))?;
    tmp.persist(target).map_err(|e| failure(shown, e.error))?;
    Ok(())
}

/// An empty temporary file in `target`'s directory with the permissions `target` should end
/// with: its own when it exists, else `0666` less the umask.
fn temporary_beside(
    shown: &Path,
    target: &Path,
    suffix: &str,
) -> Result<tempfile::NamedTempFile, Error> {
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        let missing = std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!("no directory {}", dir.display()),
        );
        return Err(failure(shown, missing));
    }
    let mut builder = tempfile::Builder::new();
    builder.prefix(".craneplan-").suffix(suffix);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    // tempfile names its random file in the error; name only the target.
    let tmp = builder
        .tempfile_in(dir)
        .map_err(|e| failure(shown, std::io::Error::from(e.kind())))?;
    if let Ok(meta) = std::fs::metadata(target) {
        std::fs::set_permissions(tmp.path(), meta.permissions()).map_err(|e| failure(shown, e))?;
    }
    Ok(tmp)
}

/// Writes `files` (name, contents) into `dir`, created when missing, as a set (module docs).
pub fn write_set(dir: &Path, files: &[(String, String)]) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| failure(dir, e))?;
    let mut written = Vec::with_capacity(files.len());
    for (name, contents) in files {
        let path = dir.join(name);
        let target = match Destination::of(&path)? {
            Destination::File(target) => target,
            _ => return Err(refused(&path, "not a regular file".into())),
        };
        let tmp = temporary_beside(&path, &target, "")?;
        std::fs::write(tmp.path(), contents)
            .and_then(|_| tmp.as_file().sync_all())
            .map_err(|e| failure(&path, e))?;
        written.push((path, target, tmp));
    }
    // Every file is written: only renames are left.
    for (path, target, tmp) in written {
        tmp.persist(&target).map_err(|e| failure(&path, e.error))?;
    }
    Ok(())
}

/// Whether two output paths end at the same place (both `-`, or the same file after links).
pub fn same_destination(a: &Path, b: &Path) -> bool {
    match (Destination::of(a), Destination::of(b)) {
        (Ok(Destination::Stdout), Ok(Destination::Stdout)) => true,
        (Ok(Destination::File(x)), Ok(Destination::File(y)))
        | (Ok(Destination::Special(x)), Ok(Destination::Special(y))) => {
            let canonical = |p: &Path| {
                let dir = p.parent().filter(|d| !d.as_os_str().is_empty());
                let dir = dir.map_or_else(|| PathBuf::from("."), Path::to_path_buf);
                std::fs::canonicalize(&dir)
                    .map(|d| d.join(p.file_name().unwrap_or_default()))
                    .unwrap_or_else(|_| p.to_path_buf())
            };
            canonical(&x) == canonical(&y)
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_whole_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.json");
        write_atomic(&path, "{}\n").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "{}\n");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_missing_directory_is_an_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("no/such/dir/out.json");
        let msg = write_atomic(&path, "x").unwrap_err().to_string();
        assert!(
            msg.starts_with("cannot write ") && msg.contains("out.json"),
            "{msg}"
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_followed_and_stays_a_link() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("real.txt");
        let link = dir.path().join("link.txt");
        std::fs::write(&target, "old").unwrap();
        std::os::unix::fs::symlink("real.txt", &link).unwrap();
        write_atomic(&link, "new").unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    }

    #[cfg(unix)]
    #[test]
    fn a_replaced_file_keeps_its_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        std::fs::write(&path, "old").unwrap();
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_atomic(&path, "new").unwrap();
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
    }

    #[cfg(unix)]
    #[test]
    fn a_special_file_is_written_through_not_replaced() {
        // Unless standard output is /dev/null itself (then it is the stream).
        let dest = Destination::of(Path::new("/dev/null")).unwrap();
        assert!(
            matches!(dest, Destination::Special(_) | Destination::Stdout),
            "{dest:?}"
        );
        write_atomic(Path::new("/dev/null"), "discarded").unwrap();
        let meta = std::fs::symlink_metadata("/dev/null").unwrap();
        assert!(!meta.file_type().is_file());
    }

    #[test]
    fn a_set_is_written_into_a_new_directory_or_not_at_all() {
        let dir = tempfile::tempdir().unwrap();
        let set = dir.path().join("new/sub");
        let files = vec![
            ("a.csv".to_string(), "1".to_string()),
            ("b.csv".into(), "2".into()),
        ];
        write_set(&set, &files).unwrap();
        assert_eq!(std::fs::read_to_string(set.join("b.csv")).unwrap(), "2");
        // A name that is a directory fails the set before anything is renamed.
        std::fs::create_dir(set.join("d.csv")).unwrap();
        let files = vec![
            ("c.csv".to_string(), "3".to_string()),
            ("d.csv".into(), "4".into()),
        ];
        assert!(write_set(&set, &files).is_err());
        assert!(!set.join("c.csv").exists());
        let names: Vec<_> = std::fs::read_dir(&set)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 3, "{names:?}");
    }

    #[test]
    fn the_same_destination_is_recognized_through_links_and_dashes() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("x.svg");
        assert!(same_destination(&a, &dir.path().join("./x.svg")));
        assert!(same_destination(Path::new("-"), Path::new("-")));
        assert!(!same_destination(&a, &dir.path().join("y.svg")));
    }
}
