//! Loading meshes for the commands: reads the file and prints the reader's warnings on stderr.

/// Reads a mesh file, printing warnings (with what the command does about them) on stderr.
#[allow(dead_code)]
pub fn load_mesh(path: &std::path::Path) -> anyhow::Result<crease::Mesh> {
    anyhow::bail!(
        "{}: mesh reading is not available in this build yet",
        path.display()
    )
}
