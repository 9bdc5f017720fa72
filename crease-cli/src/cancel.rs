//! Ctrl-C (SIGINT) during a long run.
//!
//! The first Ctrl-C asks the running flow to stop: its progress callback returns `false`, the
//! flow returns the current iterate with the stop reason `cancelled`, and the command writes it
//! as usual (outputs are written atomically, so they are complete or absent) and exits with
//! status 130. A second Ctrl-C aborts at once: the temporary files of the outputs being written
//! and the outputs this run has already written (those that did not exist before it) are removed,
//! and the command exits with status 130 having left nothing behind.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Exit status of a run ended by Ctrl-C (128 + SIGINT).
pub const EXIT_STATUS: i32 = 130;

static PRESSES: AtomicUsize = AtomicUsize::new(0);
/// Outputs of the run: the path and whether it existed before the run.
static OUTPUTS: Mutex<Vec<(PathBuf, bool)>> = Mutex::new(Vec::new());

/// Installs the handler for a run that writes `outputs`. Installing fails only when a handler is
/// already installed, which is then kept.
pub fn install(outputs: &[&Path]) {
    if let Ok(mut o) = OUTPUTS.lock() {
        o.extend(outputs.iter().map(|p| (p.to_path_buf(), p.exists())));
    }
    let _ = ctrlc::set_handler(|| {
        if PRESSES.fetch_add(1, Ordering::SeqCst) == 0 {
            eprintln!(
                "\ncrease: stopping at the current iterate (Ctrl-C again to abort without writing)"
            );
        } else {
            abort();
        }
    });
}

/// Whether the run was asked to stop.
pub fn requested() -> bool {
    PRESSES.load(Ordering::SeqCst) > 0
}

/// Whether `name` is a temporary file of the atomic writer for the output `output` of this
/// process (`.<name>.<pid>.<n>.tmp`).
fn is_temporary_of(name: &str, output: &str) -> bool {
    let prefix = format!(".{output}.{}.", std::process::id());
    name.starts_with(&prefix) && name.ends_with(".tmp")
}

/// Removes what the run has written and exits with [`EXIT_STATUS`].
fn abort() -> ! {
    let outputs = OUTPUTS.lock().map(|o| o.clone()).unwrap_or_default();
    for (path, existed) in &outputs {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let Some(name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else {
            continue;
        };
        if let Ok(entries) = std::fs::read_dir(&dir) {
            for e in entries.flatten() {
                if is_temporary_of(&e.file_name().to_string_lossy(), &name) {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
        if !existed {
            let _ = std::fs::remove_file(path);
        }
    }
    eprintln!("crease: aborted; nothing written");
    std::process::exit(EXIT_STATUS);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names() {
        let pid = std::process::id();
        assert!(is_temporary_of(&format!(".out.obj.{pid}.3.tmp"), "out.obj"));
        assert!(!is_temporary_of(
            &format!(".out.obj.{}.3.tmp", pid + 1),
            "out.obj"
        ));
        assert!(!is_temporary_of("out.obj", "out.obj"));
    }
}
