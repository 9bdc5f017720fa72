//! PNG masks. Reading: every pixel whose intensity is above half is inside (intensity = Rec. 601
//! luma of the colour, times the alpha where there is one, after expanding palettes and bit
//! depths to 8 bits). Pixel units: x to the right, y down, pixel `(i, j)` centred at
//! `(i + 0.5, j + 0.5)` (so [`Mask::origin`] is `(0.5, 0.5)` and `dx = 1`). Writing: an 8-bit
//! greyscale image, 255 where the pixel centre is inside the shape, 0 elsewhere.

use super::{parse_err, read_bytes, Raster};
use crate::curve::error::CurveError;
use crate::curve::fidelity::InsideTest;
use crate::curve::grid::Mask;
use crate::curve::shape::Shape;
use glam::DVec2;
use std::path::Path;

/// Reads a PNG mask.
///
/// # Errors
/// [`CurveError::Io`], [`CurveError::Parse`] for an undecodable image,
/// [`CurveError::InvalidFile`] wrapping [`CurveError::EmptyMask`] when no pixel is inside.
pub fn read(path: &Path) -> Result<Mask, CurveError> {
    let bytes = read_bytes(path)?;
    let mut dec = ::png::Decoder::new(std::io::Cursor::new(&bytes[..]));
    dec.set_transformations(::png::Transformations::normalize_to_color8());
    let mut reader = dec
        .read_info()
        .map_err(|e| parse_err(path, format!("not a readable PNG: {e}")))?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| parse_err(path, "image too large"))?;
    let mut buf = vec![0u8; size];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| parse_err(path, format!("not a readable PNG: {e}")))?;
    let (w, h) = (info.width as usize, info.height as usize);
    let ch = info.color_type.samples();
    let mut inside = Vec::with_capacity(w * h);
    for j in 0..h {
        let row = &buf[j * info.line_size..];
        for i in 0..w {
            let px = &row[i * ch..i * ch + ch];
            let (lum, alpha) = match ch {
                1 => (px[0] as f64, 255.0),
                2 => (px[0] as f64, px[1] as f64),
                3 => (
                    0.299 * px[0] as f64 + 0.587 * px[1] as f64 + 0.114 * px[2] as f64,
                    255.0,
                ),
                _ => (
                    0.299 * px[0] as f64 + 0.587 * px[1] as f64 + 0.114 * px[2] as f64,
                    px[3] as f64,
                ),
            };
            inside.push(lum * alpha / 255.0 > 127.5);
        }
    }
    let mask = Mask {
        nx: w,
        ny: h,
        origin: DVec2::splat(0.5),
        dx: 1.0,
        inside,
    };
    if mask.count() == 0 {
        return Err(CurveError::InvalidFile {
            path: path.to_path_buf(),
            error: Box::new(CurveError::EmptyMask),
        });
    }
    Ok(mask)
}

/// Encodes the filled shape on `raster` as an 8-bit greyscale PNG.
///
/// # Errors
/// The encoder's error (only for impossible sizes).
pub fn encode(shape: &Shape, raster: &Raster) -> Result<Vec<u8>, ::png::EncodingError> {
    let t = InsideTest::new(shape);
    let mut data = Vec::with_capacity(raster.nx * raster.ny);
    for j in 0..raster.ny {
        for i in 0..raster.nx {
            let q = raster.origin + raster.dx * DVec2::new(i as f64, j as f64);
            data.push(if t.contains(q) { 255u8 } else { 0 });
        }
    }
    let mut out = Vec::new();
    {
        let mut enc = ::png::Encoder::new(&mut out, raster.nx as u32, raster.ny as u32);
        enc.set_color(::png::ColorType::Grayscale);
        enc.set_depth(::png::BitDepth::Eight);
        let mut w = enc.write_header()?;
        w.write_image_data(&data)?;
    }
    Ok(out)
}

/// Encodes a mask as an 8-bit greyscale PNG (255 inside).
///
/// # Errors
/// The encoder's error.
pub fn encode_mask(mask: &Mask) -> Result<Vec<u8>, ::png::EncodingError> {
    let data: Vec<u8> = mask
        .inside
        .iter()
        .map(|&b| if b { 255 } else { 0 })
        .collect();
    let mut out = Vec::new();
    {
        let mut enc = ::png::Encoder::new(&mut out, mask.nx as u32, mask.ny as u32);
        enc.set_color(::png::ColorType::Grayscale);
        enc.set_depth(::png::BitDepth::Eight);
        let mut w = enc.write_header()?;
        w.write_image_data(&data)?;
    }
    Ok(out)
}
