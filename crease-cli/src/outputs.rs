//! Checks of output paths, run before any work: one helper for every subcommand and every option
//! that names a file to write (`-o`, `--report`, `--json`, `--csv`, pictures).
//!
//! A path passes when
//! - it is not empty and not an existing folder;
//! - its extension is one of the formats the option writes (case-insensitive);
//! - its folder exists, is a folder, and a file can be created in it (tried with a probe file
//!   that is removed at once);
//! - if it is an existing file, the user may write it (a read-only file is refused; the write
//!   keeps an existing file's permissions);
//! - it is not one of the command's input files (compared by device and inode, so another spelling
//!   or a hard link of the input is caught too), unless `--overwrite` is given; even then the
//!   input stays intact until the result is complete, since every output is written atomically;
//! - no two outputs of one run name the same file.
//!
//! Messages are one line and name the path as it was typed: `nodir/x.obj: the folder nodir does
//! not exist`.

use anyhow::{bail, Result};
use std::path::{Path, PathBuf};

/// Extensions of the mesh formats the commands write.
pub const MESH: &[&str] = &["obj", "off", "ply", "stl"];
/// The JSON report extension.
pub const JSON: &[&str] = &["json"];
/// The CSV extension.
pub const CSV: &[&str] = &["csv"];
/// The picture extension.
pub const PNG: &[&str] = &["png"];
/// Extensions `crease curve` writes.
pub const CURVE: &[&str] = &["svg", "csv", "png"];

/// One file a command is going to write.
#[derive(Debug, Clone)]
pub struct Output<'a> {
    /// The option that names it, as the user would type it (`-o`, `--report`).
    pub option: &'a str,
    /// The path as given.
    pub path: &'a Path,
    /// Extensions (lowercase, no dot) this option writes.
    pub formats: &'a [&'a str],
}

impl<'a> Output<'a> {
    /// An output named by `option`, written in one of `formats`.
    pub fn new(option: &'a str, path: &'a Path, formats: &'a [&'a str]) -> Output<'a> {
        Output {
            option,
            path,
            formats,
        }
    }
}

/// Identity of an existing file (device and inode), `None` when it does not exist.
fn file_id(path: &Path) -> Option<(u64, u64)> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        std::fs::canonicalize(path).ok().map(|p| {
            use std::hash::{Hash, Hasher};
            let mut h = std::collections::hash_map::DefaultHasher::new();
            p.hash(&mut h);
            (0, h.finish())
        })
    }
}

/// The folder a path is written into (`.` for a bare file name).
fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// A list of extensions as `.a, .b or .c`.
fn list(formats: &[&str]) -> String {
    let dotted: Vec<String> = formats.iter().map(|f| format!(".{f}")).collect();
    match dotted.len() {
        0 => String::new(),
        1 => dotted[0].clone(),
        n => format!("{} or {}", dotted[..n - 1].join(", "), dotted[n - 1]),
    }
}

/// Checks that a file can be created in `dir` by creating and removing a probe file.
fn probe_writable(dir: &Path) -> std::io::Result<()> {
    let probe = dir.join(format!(".crease-probe-{}", std::process::id()));
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .map(drop)?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// The operating system's reason without the `(os error N)` suffix.
fn os_reason(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error") {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}

/// Checks one output path (see the module documentation).
///
/// # Errors
/// A one-line message naming the path as given and the problem.
pub fn check(out: &Output<'_>, inputs: &[&Path], overwrite: bool) -> Result<()> {
    let shown = out.path.display();
    if out.path.as_os_str().is_empty() {
        bail!("{} needs a file name", out.option);
    }
    if out.path.is_dir() {
        bail!("{shown}: is a folder; {} needs a file name", out.option);
    }
    let ext = out
        .path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if !out.formats.iter().any(|f| *f == ext) {
        let found = if ext.is_empty() {
            "has no extension".to_string()
        } else {
            format!("has the extension .{ext}")
        };
        bail!(
            "{shown}: {found}; {} writes {}",
            out.option,
            list(out.formats)
        );
    }
    let dir = folder_of(out.path);
    match std::fs::metadata(&dir) {
        Err(_) => bail!("{shown}: the folder {} does not exist", dir.display()),
        Ok(m) if !m.is_dir() => bail!("{shown}: {} is not a folder", dir.display()),
        Ok(_) => {}
    }
    if let Err(e) = probe_writable(&dir) {
        bail!(
            "{shown}: cannot create a file in the folder {}: {}",
            dir.display(),
            os_reason(&e)
        );
    }
    if out.path.is_file() {
        // an existing file the user may not write (read-only) is refused before the run, as
        // the final write would refuse it
        if let Err(e) = std::fs::OpenOptions::new().write(true).open(out.path) {
            bail!("{shown}: cannot be written: {}", os_reason(&e));
        }
    }
    if let Some(id) = file_id(out.path) {
        for input in inputs {
            if file_id(input) == Some(id) && !overwrite {
                bail!(
                    "{shown}: is the input {}; give --overwrite to replace it",
                    input.display()
                );
            }
        }
    }
    Ok(())
}

/// Checks every output of a run, and that no two of them name the same file.
///
/// # Errors
/// The first failing check's message.
pub fn check_all(outputs: &[Output<'_>], inputs: &[&Path], overwrite: bool) -> Result<()> {
    for out in outputs {
        check(out, inputs, overwrite)?;
    }
    for (i, a) in outputs.iter().enumerate() {
        for b in &outputs[i + 1..] {
            let same = a.path == b.path
                || matches!((file_id(a.path), file_id(b.path)), (Some(x), Some(y)) if x == y);
            if same {
                bail!(
                    "{}: given to both {} and {}",
                    a.path.display(),
                    a.option,
                    b.option
                );
            }
        }
    }
    Ok(())
}

/// Checks an output folder (created when missing, with its parents): it must not be a file, and
/// its nearest existing ancestor must be a folder a file can be created in.
///
/// # Errors
/// A one-line message naming the folder as given.
pub fn check_folder(option: &str, dir: &Path) -> Result<()> {
    let shown = dir.display();
    if dir.as_os_str().is_empty() {
        bail!("{option} needs a folder name");
    }
    if dir.exists() && !dir.is_dir() {
        bail!("{shown}: is a file, not a folder");
    }
    let mut existing = dir.to_path_buf();
    while !existing.exists() {
        match existing.parent() {
            Some(p) if !p.as_os_str().is_empty() => existing = p.to_path_buf(),
            _ => {
                existing = PathBuf::from(".");
                break;
            }
        }
    }
    if !existing.is_dir() {
        bail!("{shown}: {} is not a folder", existing.display());
    }
    if let Err(e) = probe_writable(&existing) {
        bail!(
            "{shown}: cannot create files in {}: {}",
            existing.display(),
            os_reason(&e)
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_problem_has_its_message() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("in.obj");
        std::fs::write(&input, "v 0 0 0\n").unwrap();
        let ins = [input.as_path()];
        let msg = |p: &Path, f: &[&str], ow: bool| {
            check(&Output::new("-o", p, f), &ins, ow)
                .err()
                .map(|e| e.to_string())
        };
        let missing = dir.path().join("nodir/x.obj");
        let m = msg(&missing, MESH, false).unwrap();
        assert!(m.ends_with("nodir does not exist"), "{m}");
        let m = msg(&dir.path().join("x.xyz"), MESH, false).unwrap();
        assert!(m.ends_with("has the extension .xyz; -o writes .obj, .off, .ply or .stl"));
        let m = msg(dir.path(), MESH, false).unwrap();
        assert!(m.contains("is a folder"), "{m}");
        let m = msg(&input, MESH, false).unwrap();
        assert!(
            m.contains("is the input") && m.contains("--overwrite"),
            "{m}"
        );
        assert!(msg(&input, MESH, true).is_none());
        // Another spelling of the input is the input.
        let other = dir.path().join(".").join("in.obj");
        assert!(msg(&other, MESH, false).is_some());
        assert!(msg(&dir.path().join("OUT.PLY"), MESH, false).is_none());
        // Nothing is left in the folder by the checks.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        let a = dir.path().join("r.json");
        let e = check_all(
            &[
                Output::new("--report", &a, JSON),
                Output::new("--json", &a, JSON),
            ],
            &[],
            false,
        )
        .unwrap_err();
        assert!(e.to_string().contains("both --report and --json"));
    }

    #[test]
    fn folders() {
        let dir = tempfile::tempdir().unwrap();
        assert!(check_folder("DIR", &dir.path().join("a/b")).is_ok());
        let f = dir.path().join("file");
        std::fs::write(&f, "").unwrap();
        assert!(check_folder("DIR", &f).is_err());
        assert!(check_folder("DIR", &f.join("sub")).is_err());
    }
}
