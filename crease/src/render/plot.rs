//! Line plots as PNG and SVG: named `(x, y)` series with axis labels and an optional logarithmic
//! y axis, drawn by `plotters`, plus the plots of the paper's Fig. 7 and Fig. 8 and of per-step
//! histories (energy, mean normal angle).
//!
//! Text uses the embedded font of [`super::text`], registered with `plotters` under the family
//! name `sans-serif`, so no system font or fontconfig is needed; SVG files name that family and
//! leave the glyphs to the viewer. Axis ranges come from the data with 5% padding; on a log axis
//! points with `y ≤ 0` or non-finite coordinates are left out (they have no place on it), as are
//! non-finite points on a linear axis.
//!
//! Fig. 7 (paper §4): `|κ|` at the tip of a cone of height `h` over a regular `n`-gon of unit
//! circumradius tends to `2π(1 − 1/√(h² + 1))` as `n` grows ([`fig7_exact`]). Fig. 8: `k⁺`, `k⁻`
//! and `|κ| = k⁺ + k⁻` at a centre vertex against a perturbation amplitude, through the change of
//! star type. Both take the computed data from the caller.

use super::image::{write_atomic, Image};
use super::text::FONT_BYTES;
use super::RenderError;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// The family name under which the embedded font is registered.
const FAMILY: &str = "sans-serif";

fn register() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The embedded font is known to parse (see `text::font`), so this cannot fail.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT_BYTES);
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum SeriesStyle {
    /// A polyline through the points (default).
    #[default]
    Line,
    /// A marker at each point.
    Markers,
    /// A polyline and a marker at each point.
    LineMarkers,
}

/// One named series of `(x, y)` points.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Series {
    /// Name shown in the legend.
    pub name: String,
    /// Points, drawn in the given order.
    pub points: Vec<(f64, f64)>,
    /// Line, markers or both.
    pub style: SeriesStyle,
}

/// A line plot. Build it with [`LinePlot::new`] and the chained setters, then save it.
///
/// # Example
/// ```
/// use crease::render::LinePlot;
/// let plot = LinePlot::new("Energy")
///     .x_label("step")
///     .y_label("E20")
///     .line("flow", vec![(0.0, 30.0), (1.0, 20.0), (2.0, 15.0)]);
/// let svg = plot.to_svg().unwrap();
/// assert!(svg.contains("<svg"));
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LinePlot {
    /// Title above the plot (may be empty).
    pub title: String,
    /// Label of the x axis.
    pub x_label: String,
    /// Label of the y axis.
    pub y_label: String,
    /// Logarithmic y axis. Default false.
    pub log_y: bool,
    /// The series, drawn in order, coloured from a fixed palette.
    pub series: Vec<Series>,
    /// Width in pixels (SVG: user units). Default 800.
    pub width: u32,
    /// Height in pixels (SVG: user units). Default 500.
    pub height: u32,
}

/// Series colours (Tableau 10).
const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

impl LinePlot {
    /// An empty 800 × 500 plot with a title.
    pub fn new(title: impl Into<String>) -> LinePlot {
        LinePlot {
            title: title.into(),
            x_label: String::new(),
            y_label: String::new(),
            log_y: false,
            series: Vec::new(),
            width: 800,
            height: 500,
        }
    }

    /// Sets the x-axis label.
    pub fn x_label(mut self, label: impl Into<String>) -> LinePlot {
        self.x_label = label.into();
        self
    }

    /// Sets the y-axis label.
    pub fn y_label(mut self, label: impl Into<String>) -> LinePlot {
        self.y_label = label.into();
        self
    }

    /// Sets a logarithmic (`true`) or linear y axis.
    pub fn log_y(mut self, log: bool) -> LinePlot {
        self.log_y = log;
        self
    }

    /// Sets the size in pixels.
    pub fn size(mut self, width: u32, height: u32) -> LinePlot {
        self.width = width;
        self.height = height;
        self
    }

    /// Adds a series drawn in `style`.
    pub fn series(
        mut self,
        name: impl Into<String>,
        points: Vec<(f64, f64)>,
        style: SeriesStyle,
    ) -> LinePlot {
        self.series.push(Series {
            name: name.into(),
            points,
            style,
        });
        self
    }

    /// Adds a series drawn as a line.
    pub fn line(self, name: impl Into<String>, points: Vec<(f64, f64)>) -> LinePlot {
        self.series(name, points, SeriesStyle::Line)
    }

    /// Adds a series drawn as markers.
    pub fn markers(self, name: impl Into<String>, points: Vec<(f64, f64)>) -> LinePlot {
        self.series(name, points, SeriesStyle::Markers)
    }

    /// The points of series `s` that can be drawn on this plot's axes.
    fn drawable(&self, s: &Series) -> Vec<(f64, f64)> {
        s.points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite() && (!self.log_y || *y > 0.0))
            .collect()
    }

    /// The axis ranges `(x0, x1, y0, y1)` from the drawable data, padded.
    fn ranges(&self) -> (f64, f64, f64, f64) {
        let mut r = [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for s in &self.series {
            for (x, y) in self.drawable(s) {
                r[0] = r[0].min(x);
                r[1] = r[1].max(x);
                r[2] = r[2].min(y);
                r[3] = r[3].max(y);
            }
        }
        let pad = |lo: f64, hi: f64, log: bool| -> (f64, f64) {
            if lo > hi {
                return if log { (0.1, 10.0) } else { (0.0, 1.0) };
            }
            if log {
                let (a, b) = (lo.ln(), hi.ln());
                let p = if b > a { 0.05 * (b - a) } else { 1.0 };
                ((a - p).exp(), (b + p).exp())
            } else {
                let p = if hi > lo {
                    0.05 * (hi - lo)
                } else {
                    0.5 * lo.abs().max(1.0)
                };
                (lo - p, hi + p)
            }
        };
        let (x0, x1) = pad(r[0], r[1], false);
        let (y0, y1) = pad(r[2], r[3], self.log_y);
        (x0, x1, y0, y1)
    }

    /// Draws the plot on `root`, whose size is `scale` times the plot's (for supersampling).
    fn draw<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, plotters::coord::Shift>,
        scale: u32,
    ) -> Result<(), String> {
        register();
        let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        root.fill(&WHITE).map_err(err)?;
        let (x0, x1, y0, y1) = self.ranges();
        // A log axis is drawn as a linear axis of log10(y), labelled with the values of y.
        let ty = |y: f64| if self.log_y { y.log10() } else { y };
        let k = scale as f64;
        let text = self.height.clamp(200, 2000) as f64 / 30.0 * k;
        let log_y = self.log_y;
        // Tick values within rounding of zero (e.g. −1.1e−16) are labelled 0.
        let (xs, ys) = (x1 - x0, ty(y1) - ty(y0));
        let snap = |v: f64, span: f64| if v.abs() < 1e-9 * span { 0.0 } else { v };
        let y_fmt = move |v: &f64| {
            if log_y {
                super::colormap::format_value(10f64.powf(*v))
            } else {
                super::colormap::format_value(snap(*v, ys))
            }
        };
        let x_fmt = move |v: &f64| super::colormap::format_value(snap(*v, xs));
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, (FAMILY, text * 1.3))
            .margin(text * 0.8)
            .x_label_area_size(text * 3.0)
            .y_label_area_size(text * 5.0)
            .build_cartesian_2d(x0..x1, ty(y0)..ty(y1))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .label_style((FAMILY, text * 0.9))
            .axis_desc_style((FAMILY, text))
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .bold_line_style(RGBColor(215, 215, 215).stroke_width(scale))
            .light_line_style(RGBColor(240, 240, 240).stroke_width(scale))
            .max_light_lines(1)
            .axis_style(BLACK.stroke_width(scale))
            .draw()
            .map_err(err)?;
        for (i, s) in self.series.iter().enumerate() {
            let colour = PALETTE[i % PALETTE.len()];
            let stroke = colour.stroke_width(2 * scale);
            let pts: Vec<(f64, f64)> = self
                .drawable(s)
                .into_iter()
                .map(|(x, y)| (x, ty(y)))
                .collect();
            let r = (text * 0.22).max(2.0) as i32;
            let lw = (20 * scale) as i32;
            let line = matches!(s.style, SeriesStyle::Line | SeriesStyle::LineMarkers);
            let marks = matches!(s.style, SeriesStyle::Markers | SeriesStyle::LineMarkers);
            if line {
                let anno = chart
                    .draw_series(LineSeries::new(pts.iter().copied(), stroke))
                    .map_err(err)?;
                anno.label(s.name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + lw, y)], stroke));
            }
            if marks {
                let anno = chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, r, colour.filled())))
                    .map_err(err)?;
                if !line {
                    anno.label(s.name.as_str())
                        .legend(move |(x, y)| Circle::new((x + lw / 2, y), r, colour.filled()));
                }
            }
        }
        if self.series.iter().any(|s| !s.name.is_empty()) {
            chart
                .configure_series_labels()
                .label_font((FAMILY, text * 0.9))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.stroke_width(scale))
                .legend_area_size((25 * scale) as i32)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(err)?;
        }
        root.present().map_err(err)
    }

    /// Draws the plot into an image of `width × height` pixels.
    ///
    /// # Errors
    /// [`RenderError::Plot`] if drawing fails; [`RenderError::BadOptions`] for a zero size.
    pub fn to_image(&self) -> Result<Image, RenderError> {
        if self.width == 0 || self.height == 0 {
            return Err(RenderError::BadOptions(
                "the plot size must be positive".into(),
            ));
        }
        // Drawn at twice the size and box-filtered down: the backend does not anti-alias lines.
        const SS: u32 = 2;
        let (w, h) = (self.width * SS, self.height * SS);
        let mut buf = vec![0u8; 3 * w as usize * h as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            self.draw(root, SS).map_err(RenderError::Plot)?;
        }
        let big = Image::from_raw(w, h, buf).expect("buffer has the image's size");
        Ok(big.downsample(SS))
    }

    /// Draws the plot as an SVG document.
    ///
    /// # Errors
    /// [`RenderError::Plot`] if drawing fails; [`RenderError::BadOptions`] for a zero size.
    pub fn to_svg(&self) -> Result<String, RenderError> {
        if self.width == 0 || self.height == 0 {
            return Err(RenderError::BadOptions(
                "the plot size must be positive".into(),
            ));
        }
        let mut s = String::new();
        {
            let root =
                SVGBackend::with_string(&mut s, (self.width, self.height)).into_drawing_area();
            self.draw(root, 1).map_err(RenderError::Plot)?;
        }
        Ok(s)
    }

    /// Writes the plot as a PNG file (atomically).
    ///
    /// # Errors
    /// As [`LinePlot::to_image`] and [`Image::save_png`].
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), RenderError> {
        self.to_image()?.save_png(path)
    }

    /// Writes the plot as an SVG file (atomically).
    ///
    /// # Errors
    /// As [`LinePlot::to_svg`]; [`RenderError::Io`] naming the path.
    pub fn save_svg(&self, path: impl AsRef<Path>) -> Result<(), RenderError> {
        let s = self.to_svg()?;
        write_atomic(path.as_ref(), s.as_bytes())
    }

    /// Writes the plot as SVG when `path` ends in `.svg` (any case), else as PNG.
    ///
    /// # Errors
    /// As [`LinePlot::save_png`] and [`LinePlot::save_svg`].
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), RenderError> {
        let path = path.as_ref();
        let svg = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
        if svg {
            self.save_svg(path)
        } else {
            self.save_png(path)
        }
    }
}

/// A plot of per-step values: each named sequence `values[k]` is drawn against the step index `k`.
/// For example the energy (`log_y = true` shows its decay) or the mean normal angle of a report.
pub fn steps_plot(title: &str, y_label: &str, series: &[(&str, &[f64])], log_y: bool) -> LinePlot {
    let mut plot = LinePlot::new(title)
        .x_label("step")
        .y_label(y_label)
        .log_y(log_y);
    for (name, values) in series {
        let pts = values
            .iter()
            .enumerate()
            .map(|(k, &v)| (k as f64, v))
            .collect();
        plot = plot.line(*name, pts);
    }
    plot
}

/// The limit of `|κ|` at a cone tip of height `h` over a regular polygon of unit circumradius:
/// `2π(1 − 1/√(h² + 1))` (radians; paper Fig. 7).
pub fn fig7_exact(h: f64) -> f64 {
    std::f64::consts::TAU * (1.0 - 1.0 / (h * h + 1.0).sqrt())
}

/// The paper's Fig. 7: `|κ|` at a cone tip against the height `h`, the exact curve
/// ([`fig7_exact`], sampled at 200 heights over the computed data's range, or `[0, 2]` when there
/// is none) and the `computed` points `(h, |κ|)`.
pub fn fig7_plot(computed: &[(f64, f64)]) -> LinePlot {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &(h, _) in computed {
        if h.is_finite() {
            lo = lo.min(h);
            hi = hi.max(h);
        }
    }
    if lo >= hi {
        (lo, hi) = (0.0, 2.0);
    }
    let exact = (0..200)
        .map(|i| {
            let h = lo + (hi - lo) * i as f64 / 199.0;
            (h, fig7_exact(h))
        })
        .collect();
    LinePlot::new("Fig. 7: |κ| at a cone tip")
        .x_label("height h")
        .y_label("|κ| (rad)")
        .line("exact 2π(1 − 1/√(h²+1))", exact)
        .series("computed", computed.to_vec(), SeriesStyle::LineMarkers)
}

/// The paper's Fig. 8: `k⁺`, `k⁻` and `|κ|` at a centre vertex against a perturbation amplitude,
/// each series given as `(amplitude, value)` points (radians).
pub fn fig8_plot(k_plus: &[(f64, f64)], k_minus: &[(f64, f64)], k_abs: &[(f64, f64)]) -> LinePlot {
    LinePlot::new("Fig. 8: curvatures at a centre vertex")
        .x_label("perturbation amplitude")
        .y_label("curvature (rad)")
        .series("k⁺", k_plus.to_vec(), SeriesStyle::LineMarkers)
        .series("k⁻", k_minus.to_vec(), SeriesStyle::LineMarkers)
        .series("|κ| = k⁺ + k⁻", k_abs.to_vec(), SeriesStyle::LineMarkers)
}
