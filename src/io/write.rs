//! Files appear whole or not at all: write to a temporary file beside the target, then rename.

use crate::error::Error;
use std::path::Path;

/// Writes `contents` to `path` atomically (same-directory temporary file, then rename).
pub fn write_atomic(path: &Path, contents: &str) -> Result<(), Error> {
    write_atomic_with(path, "", |tmp| {
        std::fs::write(tmp, contents).map_err(|source| Error::Output {
            path: path.to_path_buf(),
            source,
        })
    })
}

/// Lets `write` fill a temporary file beside `path` (its name ends in `suffix`, which some
/// encoders read), then syncs it and renames it over `path`. Nothing is left behind on error.
pub fn write_atomic_with(
    path: &Path,
    suffix: &str,
    write: impl FnOnce(&Path) -> Result<(), Error>,
) -> Result<(), Error> {
    let fail = |source| Error::Output {
        path: path.to_path_buf(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        let missing = std::io::Error::new(
            std::io::ErrorKind::NotFound,
            format!("no directory {}", dir.display()),
        );
        return Err(fail(missing));
    }
    let mut builder = tempfile::Builder::new();
    builder.prefix(".craneplan-").suffix(suffix);
    // A new file gets the usual permissions (0666 less the umask), not the private 0600 of
    // a temporary file.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let tmp = builder.tempfile_in(dir).map_err(|e| {
        // tempfile names its random file in the error; name only the target.
        fail(std::io::Error::from(e.kind()))
    })?;
    write(tmp.path())?;
    // Writers that open the path write into the same file (truncated, not replaced).
    tmp.as_file().sync_all().map_err(fail)?;
    tmp.persist(path).map_err(|e| fail(e.error))?;
    Ok(())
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
}
