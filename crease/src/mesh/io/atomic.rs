//! Writing a file atomically: all of it or nothing.
//!
//! The content goes to a new temporary file in the destination's folder (so that the final
//! rename stays on one file system), which is flushed, synced and then renamed over the
//! destination. If writing fails, or the writer panics, the temporary file is removed and the
//! destination is untouched: a failed run never leaves half a file.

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

    #[test]
    fn missing_folder_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("no/such/dir/d.txt");
        let e = write_atomically(&p, |w| w.write_all(b"x")).unwrap_err();
        assert!(matches!(e, IoError::Io { .. }));
        assert!(e.to_string().contains("d.txt"));
    }
}
