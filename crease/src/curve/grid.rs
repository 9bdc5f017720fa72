//! Uniform grids for the level-set model: a scalar field ([`Grid`]) and a binary mask ([`Mask`]).
//!
//! Node `(i, j)` (column `i`, row `j`) sits at `origin + dx (i, j)`, and values are stored row by
//! row: index `j·nx + i`. For a PNG mask, `origin = (0.5, 0.5)` and `dx = 1`: pixel `(i, j)` is
//! centred at `(i + 0.5, j + 0.5)` in pixel units with y pointing down the image, so results
//! overlay the image.

use super::fidelity::InsideTest;
use super::shape::Shape;
use glam::DVec2;

/// A scalar field on a uniform grid.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Grid {
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// Position of node `(0, 0)`.
    pub origin: DVec2,
    /// Node spacing.
    pub dx: f64,
    /// Values, row by row (`j·nx + i`).
    pub values: Vec<f64>,
}

impl Grid {
    /// A grid filled with `value`.
    pub fn new(nx: usize, ny: usize, origin: DVec2, dx: f64, value: f64) -> Grid {
        Grid {
            nx,
            ny,
            origin,
            dx,
            values: vec![value; nx * ny],
        }
    }
    /// Value at node `(i, j)`.
    #[inline]
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.values[j * self.nx + i]
    }
    /// Position of node `(i, j)`.
    #[inline]
    pub fn point(&self, i: usize, j: usize) -> DVec2 {
        self.origin + self.dx * DVec2::new(i as f64, j as f64)
    }
}

/// A binary mask on a uniform grid (same layout as [`Grid`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Mask {
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// Position of node `(0, 0)`.
    pub origin: DVec2,
    /// Node spacing.
    pub dx: f64,
    /// Inside flags, row by row.
    pub inside: Vec<bool>,
}

impl Mask {
    /// The nodes of an `nx × ny` grid that lie inside `shape`.
    pub fn from_shape(shape: &Shape, nx: usize, ny: usize, origin: DVec2, dx: f64) -> Mask {
        let t = InsideTest::new(shape);
        let mut inside = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                inside.push(t.contains(origin + dx * DVec2::new(i as f64, j as f64)));
            }
        }
        Mask {
            nx,
            ny,
            origin,
            dx,
            inside,
        }
    }

    /// A grid covering `shape`'s bounding box with `margin` empty nodes on every side, and the
    /// mask of `shape` on it.
    pub fn covering(shape: &Shape, dx: f64, margin: usize) -> Mask {
        let (lo, _) = shape.bounding_box();
        let origin = lo - DVec2::splat(margin as f64 * dx);
        let (nx, ny) = Mask::covering_size(shape, dx, margin);
        Mask::from_shape(shape, nx as usize, ny as usize, origin, dx)
    }

    /// The node counts `(nx, ny)` of [`Mask::covering`], as floats: what the grid would take,
    /// known before it is allocated.
    pub fn covering_size(shape: &Shape, dx: f64, margin: usize) -> (f64, f64) {
        let (lo, hi) = shape.bounding_box();
        let n = |extent: f64| (extent / dx).ceil() + (2 * margin + 1) as f64;
        (n(hi.x - lo.x), n(hi.y - lo.y))
    }

    /// Number of inside nodes.
    pub fn count(&self) -> usize {
        self.inside.iter().filter(|&&b| b).count()
    }

    /// The mask as a grid of ±½ (inside positive), whose ½-crossings lie midway between nodes.
    pub fn to_grid(&self) -> Grid {
        Grid {
            nx: self.nx,
            ny: self.ny,
            origin: self.origin,
            dx: self.dx,
            values: self
                .inside
                .iter()
                .map(|&b| if b { 0.5 } else { -0.5 })
                .collect(),
        }
    }
}
