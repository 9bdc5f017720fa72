//! Shading: the colour of each z-buffer fragment, from its normal, a fixed light and the surface
//! colour (uniform, or a colour-mapped per-vertex scalar), with the optional wireframe overlay.
//!
//! Lighting is Blinn–Phong with one directional light fixed relative to the camera (from the upper
//! left, in front): `c = base · (A + D · max(0, n·l)) + S · max(0, n·h)^P · white`, with
//! `A = 0.38`, `D = 0.62`, `S = 0.12`, `P = 40`, `h` the half vector between `l` and the direction to
//! the eye (orthographic: the view direction). Colours are combined in sRGB values.
//!
//! Normals: [`Shading::Flat`] uses each face's normal; [`Shading::Smooth`] interpolates the
//! area-weighted vertex normals with the fragment's barycentric weights. A face seen from behind
//! (through a hole in an open mesh) is lit with its normal reversed and a darker base colour, so
//! the inside of a surface is told from the outside.
//!
//! Wireframe: a fragment is drawn in the wire colour when it lies within half the line width of
//! its face's edges, the distance to edge `k` being `b_k · 2|A| / |e_k|` in samples (`b_k` the
//! barycentric weight of the opposite corner, `A` the face's screen area). Only edges of visible
//! faces are drawn, which is the depth test; supersampling anti-aliases the lines.

use super::camera::Camera;
use super::colormap::ResolvedColorMap;
use super::image::{Image, Rgb};
use super::raster::{FragmentBuffer, NO_FACE};
use crate::mesh::Mesh;
use glam::DVec3;
use rayon::prelude::*;

/// How surface normals are obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Shading {
    /// One normal per face: facets are visible (shows noise and creases as they are).
    Flat,
    /// Vertex normals interpolated across faces (default).
    #[default]
    Smooth,
}

/// Light direction in camera coordinates (right, up, towards the eye), normalised at use.
const LIGHT: [f64; 3] = [-0.45, 0.6, 1.0];
const AMBIENT: f32 = 0.38;
const DIFFUSE: f32 = 0.62;
const SPECULAR: f32 = 0.12;
const SHININESS: i32 = 40;
/// Factor applied to the base colour of faces seen from behind.
const BACK_FACTOR: f32 = 0.7;

/// Everything the shading pass needs besides the fragments.
pub struct ShadeInput<'a> {
    /// The mesh.
    pub mesh: &'a Mesh,
    /// Screen positions `[x, y, depth]` of the vertices, in samples.
    pub screen: &'a [[f64; 3]],
    /// The camera the screen positions come from.
    pub camera: &'a Camera,
    /// Per-vertex scalars and their colour map, if the surface is colour-mapped.
    pub scalars: Option<(&'a [f64], &'a ResolvedColorMap)>,
    /// Normal mode.
    pub shading: Shading,
    /// Surface colour when there are no scalars.
    pub surface: Rgb,
    /// Background colour.
    pub background: Rgb,
    /// Wireframe colour and half line width in samples, if drawn.
    pub wireframe: Option<(Rgb, f64)>,
}

/// The fixed light of a camera: its direction and the half vector, in world space.
#[derive(Debug, Clone, Copy)]
pub struct Light {
    l: DVec3,
    h: DVec3,
}

impl Light {
    /// The light fixed relative to `camera`.
    pub fn new(camera: &Camera) -> Light {
        let l = (camera.right * LIGHT[0] + camera.up * LIGHT[1] + camera.forward * LIGHT[2])
            .normalize();
        let h = (l + camera.forward).normalize();
        Light { l, h }
    }

    /// Lights `base` for unit normal `n` (already facing the eye).
    pub fn apply(&self, base: Rgb, n: DVec3) -> Rgb {
        let diff = n.dot(self.l).max(0.0) as f32;
        let spec = n.dot(self.h).max(0.0).powi(SHININESS) as f32;
        let b = base.to_f32();
        Rgb::from_f32(b.map(|c| c * (AMBIENT + DIFFUSE * diff) + SPECULAR * spec))
    }
}

fn scale(c: Rgb, k: f32) -> Rgb {
    Rgb::from_f32(c.to_f32().map(|v| v * k))
}

/// Shades every fragment of `fb` into an image of the same size.
pub fn shade(fb: &FragmentBuffer, input: &ShadeInput<'_>) -> Image {
    let mesh = input.mesh;
    let faces = mesh.faces();
    let face_normals = mesh.face_normals();
    let vertex_normals = match input.shading {
        Shading::Smooth => mesh.vertex_normals(),
        Shading::Flat => Vec::new(),
    };
    let light = Light::new(input.camera);
    let mut img = Image::new(fb.width as u32, fb.height as u32, input.background);
    if fb.width == 0 {
        return img;
    }
    img.as_raw_mut()
        .par_chunks_mut(3 * fb.width)
        .zip(fb.fragments.par_chunks(fb.width))
        .for_each(|(row, frags)| {
            for (px, frag) in row.chunks_mut(3).zip(frags) {
                if frag.face == NO_FACE {
                    continue;
                }
                let fi = frag.face as usize;
                let f = faces[fi];
                let b = [
                    1.0 - frag.bary[0] as f64 - frag.bary[1] as f64,
                    frag.bary[0] as f64,
                    frag.bary[1] as f64,
                ];
                let fnorm = face_normals[fi];
                let front = fnorm.dot(input.camera.forward) >= 0.0;
                let mut n = match input.shading {
                    Shading::Flat => fnorm,
                    Shading::Smooth => {
                        let s = vertex_normals[f[0] as usize] * b[0]
                            + vertex_normals[f[1] as usize] * b[1]
                            + vertex_normals[f[2] as usize] * b[2];
                        let s = s.normalize_or_zero();
                        if s == DVec3::ZERO {
                            fnorm
                        } else {
                            s
                        }
                    }
                };
                if !front {
                    n = -n;
                }
                let mut base = match input.scalars {
                    Some((s, cmap)) => cmap.colour(
                        s[f[0] as usize] * b[0] + s[f[1] as usize] * b[1] + s[f[2] as usize] * b[2],
                    ),
                    None => input.surface,
                };
                if !front {
                    base = scale(base, BACK_FACTOR);
                }
                let mut c = light.apply(base, n);
                if let Some((wire, half)) = input.wireframe {
                    let p = f.map(|v| input.screen[v as usize]);
                    let area2 = ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1])
                        - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]))
                        .abs();
                    let near = (0..3).any(|k| {
                        let (a, c) = (p[(k + 1) % 3], p[(k + 2) % 3]);
                        let len = ((a[0] - c[0]).powi(2) + (a[1] - c[1]).powi(2)).sqrt();
                        len > 0.0 && b[k] * area2 < half * len
                    });
                    if near {
                        c = wire;
                    }
                }
                px.copy_from_slice(&c.0);
            }
        });
    img
}
