//! Pictures of meshes: one mesh, or several side by side with captions and one colour bar, all
//! seen from one camera.
//!
//! Layout of a `width × height` picture with `n` panels in `c` columns and `r = ⌈n / c⌉` rows:
//! when any panel has scalars, a strip of width `min(max(6·t, width/10), width/2)` on the right
//! holds the colour bar (`t` the text size); the rest is divided into `c × r` equal cells. When
//! any panel has a caption, each cell keeps a strip of height `1.8·t` at its bottom for it. The
//! remaining viewport of each cell shows its mesh.
//!
//! Camera ([`Framing`]): by default one orthographic [`Camera`] fitted to the union of the meshes'
//! bounding boxes (see [`super::camera`]) and used for every panel, so that meshes in the same place
//! appear in the same place, at the same scale; when the meshes' sizes (bounding-box diagonals)
//! differ by more than a factor 2, each panel is instead framed on its own mesh, so that a small
//! mesh is not a speck beside a large one. [`Framing::Shared`] and [`Framing::PerPanel`] force
//! either. Scalars share one colour range (see
//! [`ColorMapSpec::resolve`]) over all panels, so equal colours mean equal values.
//!
//! Anti-aliasing: each viewport is rasterised and shaded at `supersample` times its size in each
//! direction and box-filtered down. Text and colour bar are drawn at the final size.

use super::camera::{Camera, UpAxis};
use super::colormap::{draw_color_bar, ColorMapSpec};
use super::image::{Image, Rgb};
use super::raster::rasterise;
use super::shading::{shade, ShadeInput, Shading};
use super::text::{draw_text, Align};
use super::RenderError;
use crate::mesh::Mesh;
use glam::DVec3;
use rayon::prelude::*;

/// Options of [`render_mesh`] and [`render_panels`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RenderOptions {
    /// Width of the whole picture, pixels. Default 800.
    pub width: u32,
    /// Height of the whole picture, pixels. Default 600.
    pub height: u32,
    /// View azimuth, degrees (rotation about the up axis; 0 looks along −Z for +Y up). Default 30.
    pub azimuth_deg: f64,
    /// View elevation, degrees above the horizontal plane. Default 20.
    pub elevation_deg: f64,
    /// World axis shown upwards. Default [`UpAxis::Y`].
    pub up: UpAxis,
    /// Normals: flat (per face) or smooth (interpolated vertex normals). Default
    /// [`Shading::Smooth`].
    pub shading: Shading,
    /// Draw the mesh's edges over the surface. Default false.
    pub wireframe: bool,
    /// Wireframe line width, pixels of the final picture. Default 1.0.
    pub wire_width: f64,
    /// Wireframe colour. Default dark grey `(40, 40, 40)`.
    pub wire_colour: Rgb,
    /// Supersampling factor per direction (1 = none, 3 = 9 samples per pixel). Default 3.
    pub supersample: u32,
    /// Background colour. Default white.
    pub background: Rgb,
    /// Surface colour of meshes without scalars. Default light blue-grey `(200, 205, 215)`.
    pub surface: Rgb,
    /// Colour of text and frames. Default black.
    pub ink: Rgb,
    /// Fraction of each viewport side left empty around the fitted bounding box. Default 0.05.
    pub margin: f64,
    /// Text size (line height), pixels; 0 chooses `clamp(height / 32, 12, 28)`. Default 0.
    pub text_size: f32,
    /// Panels per row; `None` puts all panels in one row. Default `None`.
    pub columns: Option<usize>,
    /// One camera for all panels or one per panel. Default [`Framing::Auto`].
    #[serde(default)]
    pub framing: Framing,
}

/// How the panels of one picture are framed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Framing {
    /// [`Framing::Shared`] unless the largest bounding-box diagonal is more than
    /// [`AUTO_FRAMING_RATIO`] times the smallest, then [`Framing::PerPanel`] (default).
    #[default]
    Auto,
    /// One camera fitted to the union of the bounding boxes, for every panel.
    Shared,
    /// Each panel's camera fitted to its own mesh's bounding box.
    PerPanel,
}

/// Size ratio above which [`Framing::Auto`] frames each panel on its own mesh.
pub const AUTO_FRAMING_RATIO: f64 = 2.0;

/// Whether panels showing meshes with these bounding boxes get one camera each.
pub fn frames_per_panel(framing: Framing, boxes: &[(DVec3, DVec3)]) -> bool {
    match framing {
        Framing::Shared => false,
        Framing::PerPanel => true,
        Framing::Auto => {
            let diag: Vec<f64> = boxes.iter().map(|(lo, hi)| (*hi - *lo).length()).collect();
            let max = diag.iter().copied().fold(0.0, f64::max);
            let min = diag.iter().copied().fold(f64::INFINITY, f64::min);
            boxes.len() > 1 && max > AUTO_FRAMING_RATIO * min
        }
    }
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            width: 800,
            height: 600,
            azimuth_deg: 30.0,
            elevation_deg: 20.0,
            up: UpAxis::Y,
            shading: Shading::Smooth,
            wireframe: false,
            wire_width: 1.0,
            wire_colour: Rgb([40, 40, 40]),
            supersample: 3,
            background: Rgb::WHITE,
            surface: Rgb([200, 205, 215]),
            ink: Rgb::BLACK,
            margin: 0.05,
            text_size: 0.0,
            columns: None,
            framing: Framing::Auto,
        }
    }
}

/// Largest number of samples (pixels × supersample²) of one picture: 150 million, some 2.4 GB of
/// z-buffer.
pub const MAX_SAMPLES: u64 = 150_000_000;

/// One panel of a side-by-side picture.
#[derive(Debug, Clone, Copy)]
pub struct Panel<'a> {
    /// The mesh shown.
    pub mesh: &'a Mesh,
    /// Per-vertex scalars to colour by (one per vertex; NaN for "no value"), or `None`.
    pub scalars: Option<&'a [f64]>,
    /// Caption under the panel (may be empty).
    pub caption: &'a str,
}

impl<'a> Panel<'a> {
    /// A panel showing `mesh` uniformly coloured, with no caption.
    pub fn new(mesh: &'a Mesh) -> Panel<'a> {
        Panel {
            mesh,
            scalars: None,
            caption: "",
        }
    }

    /// The same panel coloured by `scalars`.
    pub fn with_scalars(self, scalars: &'a [f64]) -> Panel<'a> {
        Panel {
            scalars: Some(scalars),
            ..self
        }
    }

    /// The same panel with a caption.
    pub fn with_caption(self, caption: &'a str) -> Panel<'a> {
        Panel { caption, ..self }
    }
}

/// Renders one mesh into a `width × height` picture, coloured by `scalars` when given (with a
/// colour bar), else uniformly.
///
/// # Errors
/// As [`render_panels`].
///
/// # Example
/// ```
/// use crease::render::{render_mesh, ColorMapSpec, RenderOptions};
/// let mesh = crease::shapes::icosphere(2);
/// let opts = RenderOptions { width: 120, height: 90, ..Default::default() };
/// let img = render_mesh(&mesh, None, &ColorMapSpec::default(), &opts).unwrap();
/// assert_eq!((img.width(), img.height()), (120, 90));
/// ```
pub fn render_mesh(
    mesh: &Mesh,
    scalars: Option<&[f64]>,
    cmap: &ColorMapSpec,
    options: &RenderOptions,
) -> Result<Image, RenderError> {
    render_panels(
        &[Panel {
            mesh,
            scalars,
            caption: "",
        }],
        cmap,
        options,
    )
}

/// The text size actually used for `options`.
pub fn text_size(options: &RenderOptions) -> f32 {
    if options.text_size > 0.0 {
        options.text_size
    } else {
        (options.height as f32 / 32.0).clamp(12.0, 28.0)
    }
}

/// Where the parts of a picture go (see the module documentation), in pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Size `[width, height]` of every panel's viewport (the mesh's drawing area).
    pub viewport: [u32; 2],
    /// Top-left corner `[x, y]` of each panel's viewport; its caption is centred below it.
    pub origins: Vec<[i64; 2]>,
    /// The colour bar's rectangle `[x, y, width, height]`, when there is one.
    pub bar: Option<[i64; 4]>,
    /// Text size in pixels.
    pub text_size: f32,
}

/// The layout of a picture of `panels` panels, with or without scalars (a colour bar) and
/// captions.
pub fn layout(
    panels: usize,
    has_scalars: bool,
    has_captions: bool,
    options: &RenderOptions,
) -> Layout {
    let (w, h) = (options.width as i64, options.height as i64);
    let ts = text_size(options);
    let n = panels.max(1);
    let cols = options.columns.unwrap_or(n).clamp(1, n);
    let rows = n.div_ceil(cols);
    let bar_w = if has_scalars {
        ((6.0 * ts) as i64).max(w / 10).min(w / 2)
    } else {
        0
    };
    let cap_h = if has_captions {
        (1.8 * ts).ceil() as i64
    } else {
        0
    };
    let cell_w = (w - bar_w) / cols as i64;
    let cell_h = h / rows as i64;
    let pad = (ts as i64) / 2;
    Layout {
        viewport: [cell_w.max(0) as u32, (cell_h - cap_h).max(0) as u32],
        origins: (0..panels)
            .map(|i| [(i % cols) as i64 * cell_w, (i / cols) as i64 * cell_h])
            .collect(),
        bar: has_scalars.then_some([w - bar_w, pad, bar_w - pad, h - 2 * pad]),
        text_size: ts,
    }
}

/// Renders several meshes side by side, with captions, one colour bar, and one shared camera or
/// one per panel (see [`Framing`]).
///
/// # Errors
/// [`RenderError::ScalarCount`] when a panel's scalars do not have one value per vertex;
/// [`RenderError::BadOptions`] for a zero size, a supersampling factor outside 1..=8, more than
/// [`MAX_SAMPLES`] samples, or no panels.
///
/// # Example
/// ```
/// use crease::render::{render_panels, ColorMapSpec, Panel, RenderOptions};
/// let a = crease::shapes::cube(2);
/// let b = crease::shapes::icosphere(2);
/// let opts = RenderOptions { width: 200, height: 100, supersample: 2, ..Default::default() };
/// let panels = [Panel::new(&a).with_caption("cube"), Panel::new(&b).with_caption("sphere")];
/// let img = render_panels(&panels, &ColorMapSpec::default(), &opts).unwrap();
/// assert_eq!(img.width(), 200);
/// ```
pub fn render_panels(
    panels: &[Panel<'_>],
    cmap: &ColorMapSpec,
    options: &RenderOptions,
) -> Result<Image, RenderError> {
    if options.width == 0 || options.height == 0 {
        return Err(RenderError::BadOptions(
            "the picture size must be positive".into(),
        ));
    }
    if options.supersample == 0 || options.supersample > 8 {
        return Err(RenderError::BadOptions(
            "the supersampling factor must be between 1 and 8".into(),
        ));
    }
    if panels.is_empty() {
        return Err(RenderError::BadOptions("there is nothing to render".into()));
    }
    let samples = (options.width as u64 * options.supersample as u64)
        * (options.height as u64 * options.supersample as u64);
    if samples > MAX_SAMPLES {
        return Err(RenderError::BadOptions(format!(
            "{}x{} pixels with {}x{} supersampling is more than {MAX_SAMPLES} samples; \
             reduce the size or the supersampling",
            options.width, options.height, options.supersample, options.supersample
        )));
    }
    for (i, p) in panels.iter().enumerate() {
        if let Some(s) = p.scalars {
            if s.len() != p.mesh.num_vertices() {
                return Err(RenderError::ScalarCount {
                    panel: i,
                    expected: p.mesh.num_vertices(),
                    got: s.len(),
                });
            }
        }
    }
    let has_scalars = panels.iter().any(|p| p.scalars.is_some());
    let has_captions = panels.iter().any(|p| !p.caption.is_empty());
    let lay = layout(panels.len(), has_scalars, has_captions, options);
    let ts = lay.text_size;
    let (vp_w, vp_h) = (lay.viewport[0], lay.viewport[1]);
    let resolved = cmap.resolve(panels.iter().flat_map(|p| p.scalars.unwrap_or(&[]).iter()));
    let mut img = Image::new(options.width, options.height, options.background);

    let boxes: Vec<(DVec3, DVec3)> = panels
        .iter()
        .filter_map(|p| p.mesh.bounding_box())
        .collect();
    let per_panel = frames_per_panel(options.framing, &boxes);
    let union = boxes
        .iter()
        .copied()
        .reduce(|(lo, hi): (DVec3, DVec3), (l, u)| (lo.min(l), hi.max(u)));
    let fit = |bbox| {
        Camera::fit(
            bbox,
            options.azimuth_deg,
            options.elevation_deg,
            options.up,
            (vp_w as f64, vp_h as f64),
            options.margin,
        )
        .scaled(options.supersample as f64)
    };
    if let (Some(union), true) = (union, vp_w > 0 && vp_h > 0) {
        let shared = fit(union);
        let ss = options.supersample;
        for (i, p) in panels.iter().enumerate() {
            let cam = match (per_panel, p.mesh.bounding_box()) {
                (true, Some(own)) => fit(own),
                _ => shared,
            };
            let view = render_view(p, &cam, vp_w * ss, vp_h * ss, &resolved, options);
            let small = view.downsample(ss);
            let [cx, cy] = lay.origins[i];
            img.blit(&small, cx, cy);
        }
    }
    for (i, p) in panels.iter().enumerate() {
        if p.caption.is_empty() {
            continue;
        }
        let [cx, cy] = lay.origins[i];
        draw_text(
            &mut img,
            p.caption,
            (cx + vp_w as i64 / 2) as f32,
            (cy + vp_h as i64) as f32 + 0.35 * ts,
            ts,
            options.ink,
            Align::Centre,
        );
    }
    if let Some(bar) = lay.bar {
        draw_color_bar(
            &mut img,
            &resolved,
            cmap.label.as_deref(),
            (bar[0], bar[1], bar[2], bar[3]),
            ts,
            options.ink,
        );
    }
    Ok(img)
}

/// Rasterises and shades one panel at the supersampled size.
fn render_view(
    panel: &Panel<'_>,
    camera: &Camera,
    width: u32,
    height: u32,
    resolved: &super::colormap::ResolvedColorMap,
    options: &RenderOptions,
) -> Image {
    let mesh = panel.mesh;
    let screen: Vec<[f64; 3]> = mesh
        .positions()
        .par_iter()
        .map(|&p| camera.project(p))
        .collect();
    let fb = rasterise(&screen, mesh.faces(), width as usize, height as usize);
    let half = 0.5 * options.wire_width * options.supersample as f64;
    shade(
        &fb,
        &ShadeInput {
            mesh,
            screen: &screen,
            camera,
            scalars: panel.scalars.map(|s| (s, resolved)),
            shading: options.shading,
            surface: options.surface,
            background: options.background,
            wireframe: options.wireframe.then_some((options.wire_colour, half)),
        },
    )
}
