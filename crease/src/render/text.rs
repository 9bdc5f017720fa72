//! Text drawing with an embedded TrueType font, so that pictures and plots need no system fonts.
//!
//! The font is Hack Regular (from the `epaint_default_fonts` crate; MIT/OFL/Bitstream Vera
//! licences), which covers Latin, Greek (κ, π, σ, λ, …), superscript signs (⁺ ⁻) and common
//! mathematical symbols. Glyphs are rasterised by `ab_glyph` into coverage values in `[0, 1]` and
//! blended over the image, so text is anti-aliased. Sizes are in pixels (the font's ascent minus
//! descent, i.e. the line height without gap); positions are in pixels of the image.

use super::image::{Image, Rgb};
use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use std::sync::OnceLock;

/// The embedded font's bytes (Hack Regular).
pub const FONT_BYTES: &[u8] = epaint_default_fonts::HACK_REGULAR;

/// The embedded font, parsed once.
pub fn font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(FONT_BYTES).expect("the embedded font parses"))
}

/// Horizontal placement of text relative to the anchor's `x`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// The text starts at `x`.
    Left,
    /// The text is centred on `x`.
    Centre,
    /// The text ends at `x`.
    Right,
}

/// Whether the embedded font has a glyph for `c`.
pub fn has_glyph(c: char) -> bool {
    font().glyph_id(c).0 != 0
}

/// Width in pixels of `text` at line height `size`.
pub fn text_width(text: &str, size: f32) -> f32 {
    let f = font().as_scaled(PxScale::from(size));
    let mut w = 0.0;
    let mut prev = None;
    for c in text.chars() {
        let id = f.glyph_id(c);
        if let Some(p) = prev {
            w += f.kern(p, id);
        }
        w += f.h_advance(id);
        prev = Some(id);
    }
    w
}

/// Draws `text` with line height `size` pixels; `(x, y)` is the anchor, `y` the top of the line.
/// Returns the width drawn.
pub fn draw_text(
    img: &mut Image,
    text: &str,
    x: f32,
    y: f32,
    size: f32,
    colour: Rgb,
    align: Align,
) -> f32 {
    let f = font().as_scaled(PxScale::from(size));
    let width = text_width(text, size);
    let mut pen = match align {
        Align::Left => x,
        Align::Centre => x - 0.5 * width,
        Align::Right => x - width,
    };
    // Snap the baseline and start to whole pixels so that equal strings look the same anywhere.
    pen = pen.round();
    let baseline = (y + f.ascent()).round();
    let mut prev = None;
    for c in text.chars() {
        let id = f.glyph_id(c);
        if let Some(p) = prev {
            pen += f.kern(p, id);
        }
        let glyph = id.with_scale_and_position(size, ab_glyph::point(pen, baseline));
        if let Some(outlined) = font().outline_glyph(glyph) {
            let b = outlined.px_bounds();
            outlined.draw(|gx, gy, cov| {
                img.blend(
                    b.min.x as i64 + gx as i64,
                    b.min.y as i64 + gy as i64,
                    colour,
                    cov,
                );
            });
        }
        pen += f.h_advance(id);
        prev = Some(id);
    }
    width
}
