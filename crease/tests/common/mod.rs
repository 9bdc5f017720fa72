//! Helpers shared by the flow test files.

use crease::flow::{curvature_flow, FlowOptions, FlowReport};
use crease::Mesh;

/// Runs the curvature flow to its end (no cancelling).
pub fn run(mesh: &Mesh, opts: &FlowOptions) -> (Mesh, FlowReport) {
    curvature_flow(mesh, opts, &mut |_| true).expect("flow runs")
}

/// Mean angle, in degrees, between corresponding face normals of two meshes with the same
/// faces.
pub fn mean_angle_deg(a: &Mesh, b: &Mesh) -> f64 {
    let na = a.face_normals();
    let nb = b.face_normals();
    na.iter()
        .zip(&nb)
        .map(|(x, y)| x.dot(*y).clamp(-1.0, 1.0).acos().to_degrees())
        .sum::<f64>()
        / na.len() as f64
}
