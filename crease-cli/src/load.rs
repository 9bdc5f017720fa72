//! Loading meshes for the commands: reads the file and prints the reader's warnings on stderr
//! (not with `--quiet`), worded for what the command does with the mesh.

use std::path::Path;
use std::sync::atomic::{AtomicU8, Ordering};

/// What the command does with boundary and non-manifold vertices, for the warnings' wording.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// The command does not move vertices (the denoiser's rule is not mentioned).
    NotMoved = 0,
    /// The denoiser holds them fixed.
    Fixed = 1,
    /// The denoiser moves them (`--move-boundary`).
    Moved = 2,
    /// Print no warnings (`--quiet`).
    Quiet = 3,
}

static BOUNDARY: AtomicU8 = AtomicU8::new(0);

/// Sets how the warnings of later loads are worded (or that none is printed).
pub fn set_wording(b: Boundary) {
    BOUNDARY.store(b as u8, Ordering::Relaxed);
}

/// A reader's warning reworded for the command: the reader's sentences end with what the
/// denoiser does with such vertices by default (`; the denoiser holds ... fixed`).
fn reword(warning: &str, b: u8) -> String {
    let Some(i) = warning.find("; the denoiser holds") else {
        return warning.to_string();
    };
    let head = &warning[..i];
    if b == Boundary::Moved as u8 {
        format!("{head}; --move-boundary lets the denoiser move their vertices")
    } else if b == Boundary::Fixed as u8 {
        warning.to_string()
    } else {
        head.to_string()
    }
}

/// Reads a mesh file, printing each warning of the load report on stderr as
/// `crease: warning: <file>: <sentence>` (the sentence says what is done with those elements).
///
/// # Errors
/// The reader's error, whose message names the file, the line or byte offset, and the problem.
pub fn load_mesh(path: &Path) -> anyhow::Result<crease::Mesh> {
    Ok(load_mesh_to_rewrite(path)?.0)
}

/// As [`load_mesh`], with the options that write a result in the input's encoding
/// ([`crease::mesh::io::WriteOptions::like`]).
///
/// # Errors
/// As [`load_mesh`].
pub fn load_mesh_to_rewrite(
    path: &Path,
) -> anyhow::Result<(crease::Mesh, crease::mesh::io::WriteOptions)> {
    if path.is_dir() {
        anyhow::bail!("{}: is a folder, not a mesh file", path.display());
    }
    let loaded = crease::mesh::io::read_mesh(path)?;
    let b = BOUNDARY.load(Ordering::Relaxed);
    if b != Boundary::Quiet as u8 {
        for warning in loaded.report.warnings() {
            eprintln!(
                "crease: warning: {}: {}",
                path.display(),
                reword(&warning, b)
            );
        }
    }
    let options = crease::mesh::io::WriteOptions::like(&loaded.report);
    Ok((loaded.mesh, options))
}

/// Prints the warnings a mesh writer returned (attributes recomputed, or dropped by the output
/// format) on stderr as `crease: warning: <file>: <sentence>` (none with `--quiet`).
#[allow(dead_code)]
pub fn print_write_warnings(path: &Path, warnings: Vec<String>) {
    if BOUNDARY.load(Ordering::Relaxed) == Boundary::Quiet as u8 {
        return;
    }
    for warning in warnings {
        eprintln!("crease: warning: {}: {warning}", path.display());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn warnings_say_what_this_command_does() {
        let w =
            "2 boundary edges (the surface is open); the denoiser holds boundary vertices fixed";
        assert_eq!(reword(w, 0), "2 boundary edges (the surface is open)");
        assert_eq!(reword(w, 1), w);
        assert!(reword(w, 2).ends_with("--move-boundary lets the denoiser move their vertices"));
        assert_eq!(reword("3 polygons", 0), "3 polygons");
    }

    #[test]
    fn loads_open_mesh_and_names_file_in_errors() {
        let dir = std::env::temp_dir().join(format!("crease-load-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let ok = dir.join("open.obj");
        std::fs::write(&ok, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        let mesh = load_mesh(&ok).unwrap();
        assert_eq!(mesh.num_faces(), 1);
        let bad = dir.join("bad.obj");
        std::fs::write(&bad, "v 0 0 0\nf 1 2 3\n").unwrap();
        let e = format!("{:#}", load_mesh(&bad).unwrap_err());
        assert!(e.contains("bad.obj") && e.contains("line 2"), "{e}");
        let e = format!("{:#}", load_mesh(&dir.join("none.ply")).unwrap_err());
        assert!(e.contains("none.ply"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
