//! Procedural planar test shapes: the L-shape of the paper's Fig. 1 and 3, circles, and seeded
//! normal noise.
//!
//! The L is the union `[0, 2]×[0, 1] ∪ [0, 1]×[0, 2]` (area 3, perimeter 8), listed
//! counter-clockwise from the origin: corners `(0,0)`, `(2,0)`, `(2,1)`, `(1,1)` (the reflex
//! one), `(1,2)`, `(0,2)`. Noise displaces every vertex along its normal (the perpendicular of
//! the chord between its two neighbours) by an amount uniform in `[−a, a]`, with amplitude
//! `a = noise × spacing`, drawn from [`StableRng`] so that a seed gives the same shape on every
//! platform. Being bounded, noise below half the spacing cannot make an evenly spaced simple
//! polygon (with corners no sharper than 90°) cross itself.

use super::shape::Shape;
use crate::rng::StableRng;
use glam::DVec2;
use std::f64::consts::TAU;

/// Corners of the L-shape, counter-clockwise; index 3 is the reflex corner.
pub const L_SHAPE_CORNERS: [DVec2; 6] = [
    DVec2::new(0.0, 0.0),
    DVec2::new(2.0, 0.0),
    DVec2::new(2.0, 1.0),
    DVec2::new(1.0, 1.0),
    DVec2::new(1.0, 2.0),
    DVec2::new(0.0, 2.0),
];

/// Area of the L-shape.
pub const L_SHAPE_AREA: f64 = 3.0;

/// The clean L-shape with vertices every `spacing` (rounded so that every unit side is divided
/// into `max(1, round(1/spacing))` equal edges; the corners are vertices).
pub fn l_shape(spacing: f64) -> Shape {
    let k = (1.0 / spacing).round().max(1.0) as usize;
    let mut pts = Vec::new();
    for c in 0..6 {
        let (a, b) = (L_SHAPE_CORNERS[c], L_SHAPE_CORNERS[(c + 1) % 6]);
        let m = k * (a.distance(b).round() as usize);
        for s in 0..m {
            pts.push(a.lerp(b, s as f64 / m as f64));
        }
    }
    Shape::from_oriented(vec![pts])
}

/// Adds noise along the vertex normals, uniform in `[−amplitude, amplitude]` (a length).
pub fn add_normal_noise(shape: &Shape, amplitude: f64, seed: u64) -> Shape {
    let mut rng = StableRng::new(seed);
    let polygons = shape
        .polygons
        .iter()
        .map(|p| {
            let n = p.len();
            (0..n)
                .map(|i| {
                    let chord = p[(i + 1) % n] - p[(i + n - 1) % n];
                    let nrm = DVec2::new(chord.y, -chord.x).normalize_or_zero();
                    p[i] + rng.range(-amplitude, amplitude) * nrm
                })
                .collect()
        })
        .collect();
    Shape::from_oriented(polygons)
}

/// The L-shape of [`l_shape`] with normal noise of amplitude `noise × spacing`
/// (spacing as rounded by [`l_shape`]), seeded.
pub fn noisy_l_shape(spacing: f64, noise: f64, seed: u64) -> Shape {
    let clean = l_shape(spacing);
    let h = clean.mean_edge_length();
    add_normal_noise(&clean, noise * h, seed)
}

/// A regular `n`-gon inscribed in the circle of radius `radius` about `centre`,
/// counter-clockwise, starting on the positive x-axis.
pub fn circle(centre: DVec2, radius: f64, n: usize) -> Shape {
    let pts = (0..n)
        .map(|i| {
            let a = TAU * i as f64 / n as f64;
            centre + radius * DVec2::new(a.cos(), a.sin())
        })
        .collect();
    Shape::from_oriented(vec![pts])
}

/// The circle of [`circle`] with normal noise of amplitude `noise ×` its edge length.
pub fn noisy_circle(centre: DVec2, radius: f64, n: usize, noise: f64, seed: u64) -> Shape {
    let clean = circle(centre, radius, n);
    let h = clean.mean_edge_length();
    add_normal_noise(&clean, noise * h, seed)
}
