//! Pictures and plots, on the CPU: meshes to PNG with a z-buffer rasteriser, and line plots to
//! PNG and SVG.
//!
//! - [`render_mesh`] / [`render_panels`]: one mesh, or several side by side with captions, seen by
//!   an orthographic camera fitted to their bounding boxes, shared or one per panel ([`camera`],
//!   [`Framing`]), rasterised with a
//!   z-buffer ([`raster`]), shaded flat or smooth with a fixed light and an optional wireframe
//!   ([`shading`]), optionally coloured by a per-vertex scalar with a colour bar ([`colormap`]),
//!   supersampled and box-filtered for anti-aliasing ([`compose`]; [`compose::layout`] tells
//!   where panels, captions and the colour bar go). [`Image::save_png`] writes atomically.
//! - [`LinePlot`]: named `(x, y)` series with axis labels and an optional log-y axis ([`plot`]),
//!   per-step histories such as energy and mean normal angle ([`steps_plot`]), and the paper's
//!   Fig. 7 and Fig. 8 plots ([`fig7_plot`], [`fig8_plot`]), saved with [`LinePlot::save`]
//!   (`.svg` → SVG, else PNG).
//! - Text uses an embedded TrueType font ([`text`]): no system fonts are needed.
//!
//! Output is deterministic: the same input and options give the same bytes, for any number of
//! threads (work is split into row bands, each drawing faces in index order).
//!
//! # Example
//! ```no_run
//! use crease::render::{render_panels, ColorMapSpec, Panel, RenderOptions, Shading};
//! let clean = crease::shapes::cube(8);
//! let noisy = crease::shapes::add_normal_noise(&clean, 0.02, 1);
//! let opts = RenderOptions { shading: Shading::Flat, width: 1200, height: 500, ..Default::default() };
//! let panels = [
//!     Panel::new(&noisy).with_caption("noisy"),
//!     Panel::new(&clean).with_caption("clean"),
//! ];
//! render_panels(&panels, &ColorMapSpec::default(), &opts)?.save_png("cubes.png")?;
//! # Ok::<(), crease::render::RenderError>(())
//! ```

pub mod camera;
pub mod colormap;
pub mod compose;
pub mod figures;
pub mod image;
pub mod plot;
pub mod raster;
pub mod shading;
pub mod text;

pub use camera::{Camera, UpAxis};
pub use colormap::{ColorMap, ColorMapSpec, ResolvedColorMap};
pub use compose::{layout, render_mesh, render_panels, Framing, Layout, Panel, RenderOptions};
pub use image::{Image, Rgb};
pub use plot::{fig7_exact, fig7_plot, fig8_plot, steps_plot, LinePlot, Series, SeriesStyle};
pub use shading::Shading;

use std::path::PathBuf;

/// Errors of rendering, plotting and writing pictures.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// A file could not be written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// PNG encoding or decoding failed.
    #[error("PNG: {0}")]
    Png(String),
    /// The plotting backend failed.
    #[error("plot: {0}")]
    Plot(String),
    /// A panel's scalars do not have one value per vertex.
    #[error("panel {panel}: {got} scalar values for a mesh of {expected} vertices")]
    ScalarCount {
        /// 0-based panel index.
        panel: usize,
        /// Number of vertices.
        expected: usize,
        /// Number of values given.
        got: usize,
    },
    /// Options that cannot be rendered (zero size, bad factor, nothing to draw).
    #[error("bad render options: {0}")]
    BadOptions(String),
}
