//! RGB images: an 8-bit sRGB pixel buffer, box downsampling (the anti-aliasing filter) and PNG
//! encoding and decoding.
//!
//! Conventions: pixel `(x, y)` is column `x` from the left and row `y` from the top; pixels are
//! stored row by row, 3 bytes each (red, green, blue, sRGB, no alpha). [`Image::save_png`] writes
//! a temporary file in the destination's folder and renames it over the destination, so that a
//! reader never sees a half-written picture.

use super::RenderError;
use rayon::prelude::*;
use std::path::Path;

/// An 8-bit sRGB colour.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct Rgb(pub [u8; 3]);

impl Rgb {
    /// White.
    pub const WHITE: Rgb = Rgb([255, 255, 255]);
    /// Black.
    pub const BLACK: Rgb = Rgb([0, 0, 0]);

    /// The colour with components in `[0, 1]` (clamped, rounded to nearest).
    pub fn from_f32(c: [f32; 3]) -> Rgb {
        let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
        Rgb([q(c[0]), q(c[1]), q(c[2])])
    }

    /// Components in `[0, 1]`.
    pub fn to_f32(self) -> [f32; 3] {
        self.0.map(|v| v as f32 / 255.0)
    }

    /// `self · (1 − t) + other · t`, `t` in `[0, 1]`.
    pub fn lerp(self, other: Rgb, t: f32) -> Rgb {
        let a = self.to_f32();
        let b = other.to_f32();
        Rgb::from_f32([0, 1, 2].map(|k| a[k] + (b[k] - a[k]) * t))
    }
}

/// An RGB image, 8 bits per channel, rows from the top.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    width: u32,
    height: u32,
    data: Vec<u8>,
}

impl Image {
    /// A `width × height` image filled with `colour`.
    pub fn new(width: u32, height: u32, colour: Rgb) -> Image {
        let n = width as usize * height as usize;
        let mut data = Vec::with_capacity(n * 3);
        for _ in 0..n {
            data.extend_from_slice(&colour.0);
        }
        Image {
            width,
            height,
            data,
        }
    }

    /// Wraps raw RGB bytes (`3 · width · height` of them), or `None` when the length is wrong.
    pub fn from_raw(width: u32, height: u32, data: Vec<u8>) -> Option<Image> {
        (data.len() == 3 * width as usize * height as usize).then_some(Image {
            width,
            height,
            data,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The raw RGB bytes, row by row from the top.
    pub fn as_raw(&self) -> &[u8] {
        &self.data
    }

    /// Mutable raw RGB bytes.
    pub fn as_raw_mut(&mut self) -> &mut [u8] {
        &mut self.data
    }

    /// The pixel at `(x, y)`.
    ///
    /// # Panics
    /// If `(x, y)` is outside the image.
    pub fn get(&self, x: u32, y: u32) -> Rgb {
        assert!(x < self.width && y < self.height, "pixel out of range");
        let i = 3 * (y as usize * self.width as usize + x as usize);
        Rgb([self.data[i], self.data[i + 1], self.data[i + 2]])
    }

    /// Sets the pixel at `(x, y)`; does nothing outside the image.
    pub fn set(&mut self, x: i64, y: i64, c: Rgb) {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return;
        }
        let i = 3 * (y as usize * self.width as usize + x as usize);
        self.data[i..i + 3].copy_from_slice(&c.0);
    }

    /// Blends `c` over the pixel at `(x, y)` with opacity `alpha` in `[0, 1]`; does nothing
    /// outside the image.
    pub fn blend(&mut self, x: i64, y: i64, c: Rgb, alpha: f32) {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 || alpha <= 0.0 {
            return;
        }
        let old = self.get(x as u32, y as u32);
        self.set(x, y, old.lerp(c, alpha.min(1.0)));
    }

    /// Fills the rectangle `[x0, x0 + w) × [y0, y0 + h)` (clipped to the image).
    pub fn fill_rect(&mut self, x0: i64, y0: i64, w: i64, h: i64, c: Rgb) {
        for y in y0.max(0)..(y0 + h).min(self.height as i64) {
            for x in x0.max(0)..(x0 + w).min(self.width as i64) {
                self.set(x, y, c);
            }
        }
    }

    /// Copies `src` with its top-left corner at `(x0, y0)` (clipped to the image).
    pub fn blit(&mut self, src: &Image, x0: i64, y0: i64) {
        for y in 0..src.height as i64 {
            let ty = y0 + y;
            if ty < 0 || ty >= self.height as i64 {
                continue;
            }
            let xs = (-x0).max(0);
            let xe = (src.width as i64).min(self.width as i64 - x0);
            if xs >= xe {
                continue;
            }
            let s = 3 * (y as usize * src.width as usize + xs as usize);
            let d = 3 * (ty as usize * self.width as usize + (x0 + xs) as usize);
            let n = 3 * (xe - xs) as usize;
            self.data[d..d + n].copy_from_slice(&src.data[s..s + n]);
        }
    }

    /// Box-filters the image down by an integer `factor` (each output pixel is the rounded mean
    /// of a `factor × factor` block); the width and height must be multiples of `factor`.
    ///
    /// # Panics
    /// If `factor` is 0 or does not divide both dimensions (a programming error).
    pub fn downsample(&self, factor: u32) -> Image {
        assert!(factor > 0, "factor must be positive");
        assert!(
            self.width % factor == 0 && self.height % factor == 0,
            "dimensions must be multiples of the factor"
        );
        if factor == 1 {
            return self.clone();
        }
        let (w, h) = (self.width / factor, self.height / factor);
        let f = factor as usize;
        let sw = self.width as usize;
        let n = (f * f) as u32;
        let mut out = vec![0u8; 3 * w as usize * h as usize];
        out.par_chunks_mut(3 * w as usize)
            .enumerate()
            .for_each(|(oy, row)| {
                for ox in 0..w as usize {
                    let mut sum = [0u32; 3];
                    for dy in 0..f {
                        let base = 3 * ((oy * f + dy) * sw + ox * f);
                        for dx in 0..f {
                            for (k, s) in sum.iter_mut().enumerate() {
                                *s += self.data[base + 3 * dx + k] as u32;
                            }
                        }
                    }
                    for k in 0..3 {
                        row[3 * ox + k] = ((sum[k] + n / 2) / n) as u8;
                    }
                }
            });
        Image {
            width: w,
            height: h,
            data: out,
        }
    }

    /// Encodes the image as an 8-bit RGB PNG.
    ///
    /// # Errors
    /// [`RenderError::Png`] if the encoder fails (for example a zero-sized image).
    pub fn encode_png(&self) -> Result<Vec<u8>, RenderError> {
        let mut buf = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut buf, self.width, self.height);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            let mut writer = enc
                .write_header()
                .map_err(|e| RenderError::Png(e.to_string()))?;
            writer
                .write_image_data(&self.data)
                .map_err(|e| RenderError::Png(e.to_string()))?;
            writer
                .finish()
                .map_err(|e| RenderError::Png(e.to_string()))?;
        }
        Ok(buf)
    }

    /// Decodes an 8-bit RGB or RGBA PNG (alpha is dropped; grey is expanded).
    ///
    /// # Errors
    /// [`RenderError::Png`] if the bytes are not such a PNG.
    pub fn decode_png(bytes: &[u8]) -> Result<Image, RenderError> {
        let err = |e: png::DecodingError| RenderError::Png(e.to_string());
        let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
        let mut reader = decoder.read_info().map_err(err)?;
        let size = reader
            .output_buffer_size()
            .ok_or_else(|| RenderError::Png("image too large".into()))?;
        let mut buf = vec![0u8; size];
        let info = reader.next_frame(&mut buf).map_err(err)?;
        let (w, h) = (info.width, info.height);
        let channels = info.color_type.samples();
        let mut data = Vec::with_capacity(3 * w as usize * h as usize);
        for y in 0..h as usize {
            let row = &buf[y * info.line_size..];
            for x in 0..w as usize {
                let p = &row[x * channels..(x + 1) * channels];
                match channels {
                    1 | 2 => data.extend_from_slice(&[p[0], p[0], p[0]]),
                    _ => data.extend_from_slice(&p[..3]),
                }
            }
        }
        Ok(Image {
            width: w,
            height: h,
            data,
        })
    }

    /// Writes the image as a PNG file, atomically (temporary file in the same folder, then
    /// rename).
    ///
    /// # Errors
    /// [`RenderError::Io`] naming the path if the file cannot be written; [`RenderError::Png`]
    /// if encoding fails.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), RenderError> {
        let bytes = self.encode_png()?;
        write_atomic(path.as_ref(), &bytes)
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so that
/// `path` is either untouched or complete.
///
/// # Errors
/// [`RenderError::Io`] naming the path.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RenderError> {
    crate::mesh::io::write_atomically(path, |w| w.write_all(bytes)).map_err(|e| RenderError::Io {
        path: path.to_path_buf(),
        source: e.into(),
    })
}
