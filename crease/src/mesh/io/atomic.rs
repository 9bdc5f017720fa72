//! Writing a file atomically: all of it or nothing.
//!
//! The content goes to a new temporary file in the destination's folder (so that the final
//! rename stays on one file system), which is flushed, synced and then renamed over the
//! destination. If writing fails, or the writer panics, the temporary file is removed and the
//! destination is untouched: a failed run never leaves half a file.
//!
//! A destination that exists keeps its permissions (the new file takes them before the rename);
//! one the user may not write (a read-only file) is an error, as it would be for a plain write.
//! A destination that is a symbolic link is written through: the file it points to is replaced,
//! the link stays.

use super::error::IoError;
use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Removes the temporary file on drop unless it was renamed into place.
struct TempGuard {
    path: PathBuf,
    armed: bool,
}

impl Drop for TempGuard {
    fn drop(&mut self) {
        if self.armed {
            let _ = fs::remove_file(&self.path);
        }
    }
}

/// Creates a fresh temporary file next to `path` (`.<name>.<pid>.<n>.tmp`).
fn create_temp(path: &Path) -> io::Result<(File, PathBuf)> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{name}.{}.{n}.tmp", std::process::id()));
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => return Ok((f, tmp)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
}

/// Writes `path` atomically: `f` writes the whole content to a buffered temporary file in the
/// same folder, which then replaces `path` by a rename.
///
/// # Errors
/// [`IoError::Io`] naming `path` when the temporary file cannot be created, written (including
/// any error `f` returns), synced or renamed; `path` is then left as it was.
///
/// # Example
/// ```no_run
/// use std::io::Write;
/// crease::mesh::io::write_atomically(std::path::Path::new("out.csv"), |w| {
///     writeln!(w, "vertex,value")
/// })
/// .unwrap();
/// ```
pub fn write_atomically(
    path: &Path,
    f: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), IoError> {
    let file_name = path.display().to_string();
    let err = |action: &'static str, source: io::Error| IoError::Io {
        file: file_name.clone(),
        action,
        source,
    };
    if path.is_dir() {
        return Err(err("cannot write", io::Error::other("it is a folder")));
    }
    // write through a symbolic link to the file it names (a dangling link is replaced)
    let resolved;
    let path = match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => match fs::canonicalize(path) {
            Ok(p) => {
                resolved = p;
                resolved.as_path()
            }
            Err(_) => path,
        },
        _ => path,
    };
    let existing = match fs::metadata(path) {
        Ok(m) if m.is_file() => {
            // a file the user may not write is not replaced behind its back (the rename alone
            // would need only the folder's permission)
            if let Err(e) = OpenOptions::new().write(true).open(path) {
                return Err(err("cannot write", e));
            }
            Some(m.permissions())
        }
        _ => None,
    };
    let (file, tmp) = create_temp(path).map_err(|e| err("cannot create a file beside it", e))?;
    let mut guard = TempGuard {
        path: tmp,
        armed: true,
    };
    let mut w = BufWriter::with_capacity(1 << 16, file);
    f(&mut w).map_err(|e| err("cannot write", e))?;
    let file = w
        .into_inner()
        .map_err(|e| err("cannot write", e.into_error()))?;
    if let Some(perm) = existing {
        file.set_permissions(perm)
            .map_err(|e| err("cannot give the new file the permissions of", e))?;
    }
    file.sync_all().map_err(|e| err("cannot write", e))?;
    drop(file);
    fs::rename(&guard.path, path).map_err(|e| err("cannot rename the finished file to", e))?;
    guard.armed = false;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn writes_whole_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write_atomically(&p, |w| w.write_all(b"hello")).unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"hello");
        write_atomically(&p, |w| w.write_all(b"bye")).unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"bye");
        assert_eq!(entries(dir.path()), vec!["a.txt"]);
    }

    #[test]
    fn failure_leaves_nothing_and_keeps_old_content() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("b.txt");
        let e = write_atomically(&p, |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("boom"))
        })
        .unwrap_err();
        assert!(e.to_string().contains("b.txt"), "{e}");
        assert!(entries(dir.path()).is_empty());
        fs::write(&p, b"old").unwrap();
        let _ = write_atomically(&p, |_| Err(io::Error::other("boom")));
        assert_eq!(fs::read(&p).unwrap(), b"old");
        assert_eq!(entries(dir.path()), vec!["b.txt"]);
    }

    #[test]
    fn panic_in_writer_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.txt");
        let r = std::panic::catch_unwind(|| {
            let _ = write_atomically(&p, |w| {
                w.write_all(b"x")?;
                panic!("writer panicked");
            });
        });
        assert!(r.is_err());
        assert!(entries(dir.path()).is_empty());
    }

    #[cfg(unix)]
    #[test]
    fn an_existing_file_keeps_its_permissions_and_a_link_stays_a_link() {
        use std::os::unix::fs::{symlink, PermissionsExt};
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("e.txt");
        fs::write(&p, b"old").unwrap();
        fs::set_permissions(&p, fs::Permissions::from_mode(0o600)).unwrap();
        write_atomically(&p, |w| w.write_all(b"new")).unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"new");
        let mode = fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o600);
        // through a link: the target is replaced, the link is kept
        let link = dir.path().join("link.txt");
        symlink(&p, &link).unwrap();
        write_atomically(&link, |w| w.write_all(b"via link")).unwrap();
        assert!(fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(fs::read(&p).unwrap(), b"via link");
        assert_eq!(entries(dir.path()), vec!["e.txt", "link.txt"]);
    }

    #[cfg(unix)]
    #[test]
    fn a_read_only_file_is_not_replaced() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("ro.txt");
        fs::write(&p, b"old").unwrap();
        fs::set_permissions(&p, fs::Permissions::from_mode(0o444)).unwrap();
        // root may write any file, so the refusal is only checked where a plain open refuses
        let refused = OpenOptions::new().write(true).open(&p).is_err();
        let r = write_atomically(&p, |w| w.write_all(b"new"));
        if refused {
            let e = r.unwrap_err();
            assert!(e.to_string().contains("ro.txt"), "{e}");
            assert_eq!(fs::read(&p).unwrap(), b"old");
        } else {
            r.unwrap();
            assert_eq!(fs::read(&p).unwrap(), b"new");
        }
        assert_eq!(entries(dir.path()), vec!["ro.txt"]);
    }

    #[test]
    fn missing_folder_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("no/such/dir/d.txt");
        let e = write_atomically(&p, |w| w.write_all(b"x")).unwrap_err();
        assert!(matches!(e, IoError::Io { .. }));
        assert!(e.to_string().contains("d.txt"));
    }
}
