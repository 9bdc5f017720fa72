//! Errors of the curve models and of curve file input/output.

use std::path::PathBuf;

/// What can go wrong with a planar shape, a flow's options, or a curve file.
#[derive(Debug, thiserror::Error)]
pub enum CurveError {
    /// A shape with no polygon at all.
    #[error("the shape has no polygon")]
    Empty,
    /// A polygon with fewer than 3 distinct vertices.
    #[error("polygon {polygon} has {count} distinct point(s); a closed polygon needs at least 3")]
    TooFewPoints {
        /// Index of the polygon in the shape.
        polygon: usize,
        /// Number of distinct vertices it has.
        count: usize,
    },
    /// A coordinate that is NaN or infinite.
    #[error("polygon {polygon}, point {vertex}: coordinate is not a finite number")]
    NonFinite {
        /// Index of the polygon.
        polygon: usize,
        /// Index of the vertex.
        vertex: usize,
    },
    /// Two edges of the shape touch or cross (a polygon crossing itself, or two polygons).
    #[error(
        "the shape is not simple: edge {edge_a} of polygon {polygon_a} meets edge {edge_b} of polygon {polygon_b} near ({x}, {y})"
    )]
    SelfIntersecting {
        /// Polygon of the first edge.
        polygon_a: usize,
        /// First edge (from vertex `edge_a` to the next).
        edge_a: usize,
        /// Polygon of the second edge.
        polygon_b: usize,
        /// Second edge.
        edge_b: usize,
        /// x of a point near the meeting.
        x: f64,
        /// y of a point near the meeting.
        y: f64,
    },
    /// A mask with no pixel inside.
    #[error("the mask has no pixel above half intensity (nothing is inside)")]
    EmptyMask,
    /// An option out of range.
    #[error("invalid option: {0}")]
    InvalidOption(String),
    /// The flow produced non-finite coordinates (step too large for the options given).
    #[error("the flow diverged at step {step} (non-finite values); try a smaller step")]
    Diverged {
        /// Step at which it was detected.
        step: usize,
    },
    /// A file could not be read or written.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// A file's content could not be understood.
    #[error("{}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the line or byte offset where it applies.
        message: String,
    },
    /// A file was read but its shape is invalid.
    #[error("{}: {error}", path.display())]
    InvalidFile {
        /// The file.
        path: PathBuf,
        /// What is wrong with the shape.
        error: Box<CurveError>,
    },
    /// A file name whose extension names no supported format.
    #[error("{}: unsupported file type (expected .svg, .csv or .png)", path.display())]
    UnsupportedFormat {
        /// The file.
        path: PathBuf,
    },
}
