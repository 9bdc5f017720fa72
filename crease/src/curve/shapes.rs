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

use super::grid::Mask;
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

/// Adds Gaussian noise along the vertex normals: every vertex moves by `σ·z`, `z ~ N(0, 1)`
/// from [`StableRng::normal`] (seeded, platform-independent), along the perpendicular of the
/// chord between its two neighbours (outward for a counter-clockwise loop). Unlike
/// [`add_normal_noise`] the noise is unbounded, so a large σ can make the polygon cross itself
/// near corners; rasterising it with [`Mask::from_shape`] (even-odd rule) still gives a mask.
pub fn add_gaussian_normal_noise(shape: &Shape, sigma: f64, seed: u64) -> Shape {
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
                    p[i] + sigma * rng.normal() * nrm
                })
                .collect()
        })
        .collect();
    Shape::from_oriented(polygons)
}

/// The shapes of the generated test masks ([`mask_test_shape`], [`noisy_mask`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MaskShape {
    /// The L of [`l_shape`] scaled by `100/256` of the mask size (200 px wide on 256²), centred:
    /// five convex corners and a reflex one, turning energy 3π.
    L,
    /// An axis-aligned square of side `160/256` of the size, centred: energy 2π.
    Square,
    /// A disc of radius `80/256` of the size, centred: energy 2π.
    Disc,
    /// A plus sign (arms `80/256` wide, span `200/256`), centred: eight convex corners and four
    /// reflex ones, turning energy 6π.
    Cross,
}

impl MaskShape {
    /// Every shape, in a fixed order.
    pub const ALL: [MaskShape; 4] = [
        MaskShape::L,
        MaskShape::Square,
        MaskShape::Disc,
        MaskShape::Cross,
    ];
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            MaskShape::L => "L",
            MaskShape::Square => "square",
            MaskShape::Disc => "disc",
            MaskShape::Cross => "cross",
        }
    }
}

/// Vertex spacing, in pixels, of the polygon whose vertices [`noisy_mask`] displaces: the noise
/// is Gaussian at the vertices and linear between them, so it is correlated over about 4 px.
pub const NOISE_SPACING_PX: f64 = 4.0;

/// The clean shape `kind` in the pixel coordinates of a `size × size` mask (PNG convention: pixel
/// `(i, j)` centred at `(i + ½, j + ½)`), with vertices at most [`NOISE_SPACING_PX`] apart (the
/// disc is a regular polygon with that edge length, within 0.03 px of its circle at size 256).
pub fn mask_test_shape(kind: MaskShape, size: usize) -> Shape {
    let s = size as f64 / 256.0;
    let c = DVec2::splat(0.5 * size as f64);
    let from = |pts: &[(f64, f64)]| {
        Shape::from_oriented(vec![pts
            .iter()
            .map(|&(x, y)| c + s * DVec2::new(x, y))
            .collect()])
    };
    let shape = match kind {
        MaskShape::L => {
            let u = 100.0 * s;
            let lo = c - DVec2::splat(u);
            Shape::from_oriented(vec![L_SHAPE_CORNERS.iter().map(|&p| lo + u * p).collect()])
        }
        MaskShape::Square => from(&[(-80.0, -80.0), (80.0, -80.0), (80.0, 80.0), (-80.0, 80.0)]),
        MaskShape::Cross => {
            let (a, b) = (40.0, 100.0);
            from(&[
                (-a, -b),
                (a, -b),
                (a, -a),
                (b, -a),
                (b, a),
                (a, a),
                (a, b),
                (-a, b),
                (-a, a),
                (-b, a),
                (-b, -a),
                (-a, -a),
            ])
        }
        MaskShape::Disc => {
            let r = 80.0 * s;
            let n = (TAU * r / NOISE_SPACING_PX).round().max(8.0) as usize;
            return circle(c, r, n);
        }
    };
    super::redistribute::subdivide(&shape, NOISE_SPACING_PX)
}

/// A `size × size` mask (origin `(½, ½)`, `dx = 1`, as a PNG mask is read) of `kind` whose
/// boundary carries Gaussian noise of standard deviation `sigma` pixels along its normals
/// ([`add_gaussian_normal_noise`] on the vertices of [`mask_test_shape`], [`NOISE_SPACING_PX`]
/// apart), seeded. `sigma = 0` gives the clean shape's mask.
pub fn noisy_mask(kind: MaskShape, size: usize, sigma: f64, seed: u64) -> Mask {
    let clean = mask_test_shape(kind, size);
    let noisy = if sigma > 0.0 {
        add_gaussian_normal_noise(&clean, sigma, seed)
    } else {
        clean
    };
    Mask::from_shape(&noisy, size, size, DVec2::splat(0.5), 1.0)
}
