//! Colour maps for per-vertex scalars, and the colour bar that explains them.
//!
//! - [`ColorMap::Viridis`]: perceptually uniform, for non-negative scalars (|κ|, distances,
//!   angles); `t = (s − lo) / (hi − lo)`, dark purple `#440154` at `lo`, yellow `#fde725` at `hi`.
//! - [`ColorMap::Diverging`]: d3's RdBu reversed, for signed scalars (angle defect `k_G`): blue
//!   `#053061` at `lo`, near-white `(242, 239, 238)` at the middle, red `#67001f` at `hi`; its automatic
//!   range is symmetric, `[−m, m]` with `m = max |s|`, so zero is white and the sign is the hue.
//!
//! The tables are d3-scale-chromatic's, from the `colorous` crate. Scalars outside the range are
//! clamped to its ends; NaN (no value, e.g. at boundary vertices) is shown in [`MISSING`] grey.

use super::image::{Image, Rgb};
use super::text::{draw_text, Align};

/// Colour of surface points whose scalar is NaN.
pub const MISSING: Rgb = Rgb([150, 150, 150]);

/// A colour map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum ColorMap {
    /// Viridis for non-negative data, diverging when some value is negative (default).
    #[default]
    Auto,
    /// Viridis (perceptually uniform, sequential).
    Viridis,
    /// Blue–white–red (diverging, for signed data).
    Diverging,
}

impl ColorMap {
    /// The colour at `t` in `[0, 1]` (clamped). [`ColorMap::Auto`] is taken as viridis.
    pub fn eval(self, t: f64) -> Rgb {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let c = match self {
            ColorMap::Auto | ColorMap::Viridis => colorous::VIRIDIS.eval_continuous(t),
            ColorMap::Diverging => colorous::RED_BLUE.eval_continuous(1.0 - t),
        };
        Rgb([c.r, c.g, c.b])
    }
}

/// How scalars become colours: the map, the range and the colour bar's title.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ColorMapSpec {
    /// The map. Default [`ColorMap::Auto`].
    pub map: ColorMap,
    /// The scalar range `[lo, hi]` spanned by the map, in the scalar's unit. Default `None`: from
    /// the data (finite values only): `[min, max]` for a sequential map, `[−m, m]`,
    /// `m = max |s|`, for the diverging one.
    pub range: Option<[f64; 2]>,
    /// Title drawn above the colour bar (e.g. `"|κ| (rad)"`). Default `None`: no title.
    pub label: Option<String>,
}

impl ColorMapSpec {
    /// Resolves the map and range for the given scalar values.
    pub fn resolve<'a>(&self, values: impl IntoIterator<Item = &'a f64>) -> ResolvedColorMap {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &v in values {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        if lo > hi {
            (lo, hi) = (0.0, 0.0);
        }
        // Negative values that are round-off beside the positive ones (|lo| ≤ 1e-9 hi) do not
        // make the data signed.
        let signed = lo < 0.0 && -lo > 1e-9 * hi.max(0.0);
        let map = match self.map {
            ColorMap::Auto if signed => ColorMap::Diverging,
            ColorMap::Auto => ColorMap::Viridis,
            m => m,
        };
        let [lo, hi] = match self.range {
            Some(r) => r,
            None if map == ColorMap::Diverging => {
                let m = lo.abs().max(hi.abs());
                [-m, m]
            }
            None => [lo, hi],
        };
        ResolvedColorMap { map, lo, hi }
    }
}

/// A colour map with its range fixed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ResolvedColorMap {
    /// The map ([`ColorMap::Viridis`] or [`ColorMap::Diverging`]).
    pub map: ColorMap,
    /// Scalar at the map's start.
    pub lo: f64,
    /// Scalar at the map's end.
    pub hi: f64,
}

impl ResolvedColorMap {
    /// The position in `[0, 1]` of `s` on the map (0.5 when the range is empty; NaN for NaN).
    pub fn position(&self, s: f64) -> f64 {
        if s.is_nan() {
            return f64::NAN;
        }
        if self.hi > self.lo {
            ((s - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0)
        } else {
            0.5
        }
    }

    /// The colour of scalar `s` ([`MISSING`] for NaN).
    pub fn colour(&self, s: f64) -> Rgb {
        if s.is_nan() {
            MISSING
        } else {
            self.map.eval(self.position(s))
        }
    }
}

/// Formats a colour-bar label with four significant digits.
pub fn format_value(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e4).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.3e}")
    }
}

/// The size at which `text` fits in `width` pixels: `size`, or smaller when it would not fit.
fn fitting_size(text: &str, size: f32, width: f32) -> f32 {
    let w = super::text::text_width(text, size);
    if w > width && w > 0.0 {
        (size * width / w).max(1.0)
    } else {
        size
    }
}

/// Draws a vertical colour bar in the rectangle `(x, y, w, h)` of `img`: a gradient strip with a
/// frame, the maximum at the top and the minimum at the bottom as labels, and the title above.
/// `text_size` is the largest label size in pixels; the title and labels are drawn smaller when
/// they would not fit the rectangle's width, and all text shrinks when the rectangle is too low
/// for it, so the legend fits any picture size.
pub fn draw_color_bar(
    img: &mut Image,
    cmap: &ResolvedColorMap,
    title: Option<&str>,
    (x, y, w, h): (i64, i64, i64, i64),
    text_size: f32,
    ink: Rgb,
) {
    // Six text lines' worth of height at most go to text, the rest to the strip.
    let text_size = text_size.min(((h - 8) as f32 / 6.0).max(1.0));
    let ts = text_size as i64;
    let strip_w = (w / 4).clamp(6, 24);
    let top = y + ts * 2 + ts / 2;
    let bottom = y + h - ts * 2;
    let sx = x + (w - strip_w) / 2;
    if bottom - top < 4 {
        return;
    }
    let cx = (sx + strip_w / 2) as f32;
    let room = (w - 2).max(1) as f32;
    // Text is centred on the strip, which is centred in the rectangle.
    if let Some(t) = title {
        let size = fitting_size(t, text_size, room);
        draw_text(img, t, cx, y as f32, size, ink, Align::Centre);
    }
    let hi = format_value(cmap.hi);
    let lo = format_value(cmap.lo);
    let label_size = fitting_size(&hi, text_size, room).min(fitting_size(&lo, text_size, room));
    draw_text(
        img,
        &hi,
        cx,
        (top - ts - ts / 4) as f32,
        label_size,
        ink,
        Align::Centre,
    );
    draw_text(
        img,
        &lo,
        cx,
        (bottom + ts / 4) as f32,
        label_size,
        ink,
        Align::Centre,
    );
    let n = bottom - top;
    for r in 0..n {
        let t = 1.0 - (r as f64 + 0.5) / n as f64;
        img.fill_rect(sx, top + r, strip_w, 1, cmap.map.eval(t));
    }
    // Frame.
    img.fill_rect(sx - 1, top - 1, strip_w + 2, 1, ink);
    img.fill_rect(sx - 1, bottom, strip_w + 2, 1, ink);
    img.fill_rect(sx - 1, top - 1, 1, n + 2, ink);
    img.fill_rect(sx + strip_w, top - 1, 1, n + 2, ink);
}
