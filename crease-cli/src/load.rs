//! Loading meshes for the commands: reads the file and prints the reader's warnings on stderr.

use std::path::Path;

/// Reads a mesh file, printing each warning of the load report on stderr as
/// `crease: warning: <file>: <sentence>` (the sentence says what is done with those elements).
///
/// # Errors
/// The reader's error, whose message names the file, the line or byte offset, and the problem.
#[allow(dead_code)]
pub fn load_mesh(path: &Path) -> anyhow::Result<crease::Mesh> {
    let loaded = crease::mesh::io::read_mesh(path)?;
    for warning in loaded.report.warnings() {
        eprintln!("crease: warning: {}: {warning}", path.display());
    }
    Ok(loaded.mesh)
}

/// Prints the warnings a mesh writer returned (attributes recomputed, or dropped by the output
/// format) on stderr as `crease: warning: <file>: <sentence>`.
#[allow(dead_code)]
pub fn print_write_warnings(path: &Path, warnings: Vec<String>) {
    for warning in warnings {
        eprintln!("crease: warning: {}: {warning}", path.display());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
