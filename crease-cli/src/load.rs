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
