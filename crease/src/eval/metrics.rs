//! Quality metrics between a result mesh and its ground truth, as used by published denoising
//! work.
//!
//! # Formulas
//! With `D` the diagonal of the reference's axis-aligned bounding box:
//! - **Mean normal angle** (degrees; published code calls it "MSAE" though it is not squared):
//!   `(1/m') Σ_f acos(n_f · n'_f)` over the faces `f` whose unit normals `n_f` (result) and `n'_f`
//!   (reference) are both defined; needs identical face lists (same indices in the same order).
//! - **Ev** (Cascaded Normal Regression / Hyper-MD convention):
//!   `(1/n) Σ_i min_j |x_i − y_j| / D`, the mean distance from each result vertex to the nearest
//!   reference *vertex*.
//! - **RMS**: `√((1/n) Σ_i d(x_i, S_ref)²) / D`, from each result vertex to the nearest point of
//!   the reference *surface*.
//! - **Hausdorff** (symmetric): `max(max_i d(x_i, S_ref), max_j d(y_j, S_res)) / D`, sampled at
//!   the vertices of each mesh.
//! - **Volume change**: `(V_res − V_ref) / |V_ref|`, signed volumes, only when both meshes are
//!   closed manifolds.
//!
//! # Conventions
//! Both meshes are scaled by the same exact power of two to a unit box first
//! ([`crate::mesh::pow2_exponent`] of the larger), so squared distances and volumes never overflow
//! or underflow; every metric is a ratio and does not change, and `diagonal` is scaled back.
//! Distance metrics are relative (divided by `D`); `diagonal` reports `D` to convert back. They
//! use exact nearest queries through bounding-volume hierarchies ([`super::nearest`]), parallel over vertices, summed in vertex
//! order (deterministic). Faces whose normal is undefined (zero area) in either mesh are left
//! out of the mean angle and counted in `degenerate_faces`.

use super::nearest::{triangle_distance2, NearestDistance, SurfaceIndex, VertexIndex};
use crate::mesh::Mesh;

/// The metrics of [`compare`]. Serialised keys are the field names.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Comparison {
    /// Mean angle between corresponding face normals, degrees; `None` when the faces differ.
    pub mean_angle_deg: Option<f64>,
    /// Why `mean_angle_deg` is `None`.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub mean_angle_note: Option<String>,
    /// Mean result-vertex to nearest reference-vertex distance, relative to `diagonal`.
    pub ev: f64,
    /// RMS result-vertex to reference-surface distance, relative to `diagonal`.
    pub rms: f64,
    /// Symmetric vertex-sampled Hausdorff distance, relative to `diagonal`.
    pub hausdorff: f64,
    /// Relative signed-volume change, `None` unless both meshes are closed manifolds.
    pub volume_change: Option<f64>,
    /// Whether both meshes have the same face list.
    pub same_faces: bool,
    /// Reference bounding-box diagonal `D` (mesh units).
    pub diagonal: f64,
    /// Faces left out of the mean angle because a normal is undefined.
    pub degenerate_faces: usize,
}

/// Errors of [`compare`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CompareError {
    /// One of the meshes has no vertices.
    #[error("the {0} mesh has no vertices")]
    Empty(&'static str),
}

/// Mean normal angle between meshes with the same faces: `(angle_deg, degenerate faces)`, or
/// `None` with the reason when the faces differ. The angle is `None` too when every face is
/// degenerate.
pub fn mean_normal_angle(result: &Mesh, reference: &Mesh) -> Result<(Option<f64>, usize), String> {
    if result.num_faces() != reference.num_faces() {
        return Err(format!(
            "faces differ: the result has {} faces, the reference {}",
            result.num_faces(),
            reference.num_faces()
        ));
    }
    if let Some(f) = (0..result.num_faces()).find(|&f| result.faces()[f] != reference.faces()[f]) {
        return Err(format!(
            "faces differ: face {f} is {:?} in the result and {:?} in the reference",
            result.faces()[f],
            reference.faces()[f]
        ));
    }
    let a = result.face_normals();
    let b = reference.face_normals();
    let mut sum = 0.0;
    let mut count = 0usize;
    for (x, y) in a.iter().zip(&b) {
        if x.length_squared() == 0.0 || y.length_squared() == 0.0 {
            continue;
        }
        // atan2 of |x × y| and x · y is accurate at small angles, where acos is not
        let angle = x.cross(*y).length().atan2(x.dot(*y));
        sum += angle.to_degrees();
        count += 1;
    }
    let degenerate = a.len() - count;
    Ok(((count > 0).then(|| sum / count as f64), degenerate))
}

/// Compares a result with its reference (see the module docs).
///
/// # Errors
/// [`CompareError::Empty`] when either mesh has no vertices.
///
/// # Example
/// ```
/// use crease::eval::metrics::compare;
/// let a = crease::shapes::icosphere(2);
/// let c = compare(&a, &a).unwrap();
/// assert_eq!(c.mean_angle_deg, Some(0.0));
/// assert_eq!(c.hausdorff, 0.0);
/// ```
pub fn compare(result: &Mesh, reference: &Mesh) -> Result<Comparison, CompareError> {
    let k = crate::mesh::pow2_exponent(result).max(crate::mesh::pow2_exponent(reference));
    if k == 0 {
        return compare_unit(result, reference);
    }
    let (mut a, mut b) = (result.clone(), reference.clone());
    a.scale_by_pow2(-k);
    b.scale_by_pow2(-k);
    let mut c = compare_unit(&a, &b)?;
    c.diagonal = crate::mesh::scale_pow2(c.diagonal, k);
    Ok(c)
}

/// [`compare`] on meshes already scaled to a unit box.
fn compare_unit(result: &Mesh, reference: &Mesh) -> Result<Comparison, CompareError> {
    if result.num_vertices() == 0 {
        return Err(CompareError::Empty("result"));
    }
    let (lo, hi) = reference
        .bounding_box()
        .ok_or(CompareError::Empty("reference"))?;
    let diag = (hi - lo).length();
    // A single-point reference has no extent: report absolute distances then.
    let scale = if diag > 0.0 { 1.0 / diag } else { 1.0 };

    let (mean_angle_deg, mean_angle_note, degenerate_faces, same_faces) =
        match mean_normal_angle(result, reference) {
            Ok((angle, deg)) => {
                let note = angle
                    .is_none()
                    .then(|| "every face is degenerate (no normals)".to_string());
                (angle, note, deg, true)
            }
            Err(reason) => (None, Some(reason), 0, false),
        };

    // Indexes built in parallel. When both meshes have as many vertices (a result and its
    // ground truth usually correspond), vertex i of the other mesh and its faces give tight
    // upper bounds that prune the exact searches.
    let ((ref_vertices, ref_surface), res_surface) = rayon::join(
        || {
            rayon::join(
                || VertexIndex::new(reference),
                || SurfaceIndex::new(reference),
            )
        },
        || SurfaceIndex::new(result),
    );
    let corresponding = result.num_vertices() == reference.num_vertices();
    let face_bound = |mesh: &Mesh, v: usize, p: glam::DVec3| -> f64 {
        mesh.topology()
            .faces_of(v)
            .iter()
            .map(|&f| triangle_distance2(p, &mesh.triangle(f as usize)))
            .fold(f64::INFINITY, f64::min)
    };
    let (rp, fp) = (result.positions(), reference.positions());
    let ev_d = ref_vertices
        .distances_with_hint(rp, |i| {
            if corresponding {
                (rp[i] - fp[i]).length_squared()
            } else {
                f64::INFINITY
            }
        })
        .ok_or(CompareError::Empty("reference"))?;
    let to_ref = ref_surface
        .distances_with_hint(rp, |i| {
            if corresponding {
                face_bound(reference, i, rp[i])
            } else {
                f64::INFINITY
            }
        })
        .ok_or(CompareError::Empty("reference"))?;
    let to_res = res_surface
        .distances_with_hint(fp, |j| {
            if corresponding {
                face_bound(result, j, fp[j])
            } else {
                f64::INFINITY
            }
        })
        .ok_or(CompareError::Empty("result"))?;
    let n = result.num_vertices() as f64;
    let ev = ev_d.iter().sum::<f64>() / n * scale;
    let rms = (to_ref.iter().map(|d| d * d).sum::<f64>() / n).sqrt() * scale;
    let hausdorff = to_ref.iter().chain(&to_res).fold(0.0f64, |m, &d| m.max(d)) * scale;

    let volume_change = {
        let (tr, tf) = (result.topology(), reference.topology());
        let v_ref = reference.signed_volume();
        (tr.is_closed_manifold()
            && tf.is_closed_manifold()
            && result.num_faces() > 0
            && reference.num_faces() > 0
            && v_ref != 0.0)
            .then(|| (result.signed_volume() - v_ref) / v_ref.abs())
    };

    Ok(Comparison {
        mean_angle_deg,
        mean_angle_note,
        ev,
        rms,
        hausdorff,
        volume_change,
        same_faces,
        diagonal: diag,
        degenerate_faces,
    })
}
