//! Textures: images (bilinear, repeat or clamp) and a procedural checker. A texture modulates
//! the material's ambient and diffuse colours (GL's `MODULATE`), alpha included.
//!
//! Texture coordinates follow GL: (0, 0) is the first texel row given (the bottom of the
//! image), `u` to the right, `v` up; texel centres are at `(i + 0.5) / width`.
//!
//! ```
//! use srt_core::math::{Rgba, Vec2};
//! use srt_core::texture::{Texture, Wrap};
//! let t = Texture::image(2, 1, vec![[1.0, 0.0, 0.0, 1.0], [0.0, 0.0, 1.0, 1.0]], Wrap::Clamp).unwrap();
//! assert_eq!(t.sample(Vec2::new(0.25, 0.5)), Rgba::new(1.0, 0.0, 0.0, 1.0));
//! assert_eq!(t.sample(Vec2::new(0.5, 0.5)), Rgba::new(0.5, 0.0, 0.5, 1.0));
//! ```

use crate::math::{Real, Rgba, Vec2};
use std::path::Path;

/// Why [`load_texture`] failed: the file's path and the reason.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TextureError(pub String);

impl std::fmt::Display for TextureError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for TextureError {}

/// The most texels [`load_texture`] decodes (64 Mi, 1 GiB as RGBA floats); scene loaders set
/// their own limit and pass it to [`decode_texture`].
pub const DEFAULT_MAX_TEXTURE_TEXELS: u64 = 64 << 20;

/// Reads a PNG or JPEG file as a repeating image texture, rows flipped so that v = 0 is the
/// bottom of the picture (GL's convention).
///
/// ```no_run
/// let floor = srt_core::texture::load_texture("scenes/floor.png").unwrap();
/// ```
///
/// # Errors
/// The file cannot be read or decoded, is empty, has more than
/// [`DEFAULT_MAX_TEXTURE_TEXELS`] texels, or its texels cannot be allocated.
pub fn load_texture(path: impl AsRef<Path>) -> Result<Texture, TextureError> {
    load_texture_with(path.as_ref(), Wrap::Repeat)
}

/// [`load_texture`] with a choice of wrapping.
///
/// # Errors
/// As [`load_texture`].
pub fn load_texture_with(path: &Path, wrap: Wrap) -> Result<Texture, TextureError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path)
        .map_err(|e| TextureError(format!("cannot read the texture {name}: {e}")))?;
    decode_texture(&bytes, &name, DEFAULT_MAX_TEXTURE_TEXELS, wrap)
}

fn image_reader<'b>(
    bytes: &'b [u8],
    name: &str,
) -> Result<image::ImageReader<std::io::Cursor<&'b [u8]>>, TextureError> {
    image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| TextureError(format!("cannot read the texture {name}: {e}")))
}

/// The width and height that an encoded image's header claims, read without decoding it.
///
/// # Errors
/// The bytes are not a PNG or JPEG header.
pub fn texture_size(bytes: &[u8], name: &str) -> Result<(u32, u32), TextureError> {
    image_reader(bytes, name)?
        .into_dimensions()
        .map_err(|e| TextureError(format!("cannot read the texture {name}: {e}")))
}

/// Decodes an encoded PNG or JPEG image (`name` is for messages) as an image texture, rows
/// flipped so that v = 0 is the bottom. The header is read first: more than `max_texels`
/// texels is refused before anything is allocated, and the decoder then runs under `image`'s
/// [`image::Limits`] for the size the header gave.
///
/// # Errors
/// Not an image, empty, over `max_texels`, refused by the decoder's limits, or out of memory.
pub fn decode_texture(
    bytes: &[u8],
    name: &str,
    max_texels: u64,
    wrap: Wrap,
) -> Result<Texture, TextureError> {
    let (w, h) = texture_size(bytes, name)?;
    let n = w as u64 * h as u64;
    if n == 0 {
        return Err(TextureError(format!("the texture {name} is empty")));
    }
    if n > max_texels {
        return Err(TextureError(format!(
            "the texture {name} is {w}x{h}, more than the limit of {max_texels} texels a texture"
        )));
    }
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(w);
    limits.max_image_height = Some(h);
    // The largest decoded form (16-bit RGBA, 8 bytes a texel) and some room.
    limits.max_alloc = Some(n * 8 + (1 << 20));
    let mut decoder = image_reader(bytes, name)?;
    decoder.limits(limits);
    let img = decoder
        .decode()
        .map_err(|e| TextureError(format!("cannot read the texture {name}: {e}")))?;
    let mut texels: Vec<[f32; 4]> = Vec::new();
    texels
        .try_reserve_exact(n as usize)
        .map_err(|_| TextureError(format!("out of memory for the texture {name} ({w}x{h})")))?;
    // Texel by texel from the decoded image, with no second full-size copy: 16-bit sources
    // keep their precision, everything else (8-bit, palette, grey) goes through RGBA8.
    use image::{DynamicImage, GenericImageView, Pixel};
    let wide = |p: image::Rgba<u16>| p.0.map(|c| c as f32 / 65535.0);
    for y in (0..h).rev() {
        match &img {
            DynamicImage::ImageRgba16(b) => {
                texels.extend((0..w).map(|x| wide(*b.get_pixel(x, y))));
            }
            DynamicImage::ImageRgb16(b) => {
                texels.extend((0..w).map(|x| wide(b.get_pixel(x, y).to_rgba())));
            }
            DynamicImage::ImageLuma16(b) => {
                texels.extend((0..w).map(|x| wide(b.get_pixel(x, y).to_rgba())));
            }
            DynamicImage::ImageLumaA16(b) => {
                texels.extend((0..w).map(|x| wide(b.get_pixel(x, y).to_rgba())));
            }
            _ => texels.extend((0..w).map(|x| img.get_pixel(x, y).0.map(|c| c as f32 / 255.0))),
        }
    }
    Texture::image(w, h, texels, wrap)
        .ok_or_else(|| TextureError(format!("the texture {name} is empty")))
}

/// What happens outside [0, 1].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Wrap {
    /// The image tiles (GL's `REPEAT`, the default).
    #[default]
    Repeat,
    /// The edge texels extend (GL's `CLAMP_TO_EDGE`).
    Clamp,
}

/// A texture.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// An image, sampled bilinearly.
    Image {
        /// Width in texels.
        width: u32,
        /// Height in texels.
        height: u32,
        /// RGBA texels, row by row from `v = 0`.
        texels: Vec<[f32; 4]>,
        /// Outside [0, 1].
        wrap: Wrap,
    },
    /// Squares of two colours, `squares` per unit of texture coordinate.
    Checker {
        /// The colour where `floor(u·n) + floor(v·n)` is even.
        even: Rgba,
        /// The other colour.
        odd: Rgba,
        /// Squares per unit.
        squares: Real,
    },
}

impl Texture {
    /// An image texture; `None` if the size is zero or does not match the texels, or a value
    /// is not finite.
    pub fn image(width: u32, height: u32, texels: Vec<[f32; 4]>, wrap: Wrap) -> Option<Self> {
        let ok = width > 0 && height > 0 && texels.len() == width as usize * height as usize;
        (ok && texels.iter().flatten().all(|v| v.is_finite())).then_some(Texture::Image {
            width,
            height,
            texels,
            wrap,
        })
    }

    /// A checker; `None` unless `squares` is positive and the colours finite.
    pub fn checker(even: Rgba, odd: Rgba, squares: Real) -> Option<Self> {
        (squares > 0.0 && squares.is_finite() && even.is_finite() && odd.is_finite())
            .then_some(Texture::Checker { even, odd, squares })
    }

    /// The colour at `uv`.
    pub fn sample(&self, uv: Vec2) -> Rgba {
        match self {
            Texture::Checker { even, odd, squares } => {
                let k = (uv.x * squares).floor() as i64 + (uv.y * squares).floor() as i64;
                if k.rem_euclid(2) == 0 {
                    *even
                } else {
                    *odd
                }
            }
            Texture::Image {
                width,
                height,
                texels,
                wrap,
            } => {
                let (w, h) = (*width as i64, *height as i64);
                let fetch = |x: i64, y: i64| {
                    let (x, y) = match wrap {
                        Wrap::Repeat => (x.rem_euclid(w), y.rem_euclid(h)),
                        Wrap::Clamp => (x.clamp(0, w - 1), y.clamp(0, h - 1)),
                    };
                    let t = texels[(y * w + x) as usize];
                    Rgba::new(t[0] as Real, t[1] as Real, t[2] as Real, t[3] as Real)
                };
                if !uv.is_finite() {
                    return fetch(0, 0);
                }
                // Texel centres at (i + 0.5) / w.
                let x = uv.x * w as Real - 0.5;
                let y = uv.y * h as Real - 0.5;
                let (x0, y0) = (x.floor(), y.floor());
                let (fx, fy) = (x - x0, y - y0);
                let (x0, y0) = (x0 as i64, y0 as i64);
                let top = fetch(x0, y0) * (1.0 - fx) + fetch(x0 + 1, y0) * fx;
                let bottom = fetch(x0, y0 + 1) * (1.0 - fx) + fetch(x0 + 1, y0 + 1) * fx;
                top * (1.0 - fy) + bottom * fy
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_by_two(wrap: Wrap) -> Texture {
        let t = vec![
            [0.0, 0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0, 1.0],
            [0.0, 1.0, 0.0, 1.0],
            [1.0, 1.0, 0.0, 1.0],
        ];
        Texture::image(2, 2, t, wrap).unwrap()
    }

    #[test]
    fn texel_centres_are_exact_and_between_is_bilinear() {
        let t = two_by_two(Wrap::Clamp);
        assert_eq!(
            t.sample(Vec2::new(0.25, 0.25)),
            Rgba::new(0.0, 0.0, 0.0, 1.0)
        );
        assert_eq!(
            t.sample(Vec2::new(0.75, 0.75)),
            Rgba::new(1.0, 1.0, 0.0, 1.0)
        );
        assert_eq!(t.sample(Vec2::new(0.5, 0.5)), Rgba::new(0.5, 0.5, 0.0, 1.0));
        assert_eq!(
            t.sample(Vec2::new(0.5, 0.25)),
            Rgba::new(0.5, 0.0, 0.0, 1.0)
        );
    }

    #[test]
    fn repeat_and_clamp_differ_outside() {
        // At u = 1.25 (a quarter past the right edge): repeat is texel 0's centre, clamp texel 1.
        assert_eq!(
            two_by_two(Wrap::Repeat).sample(Vec2::new(1.25, 0.25)).x,
            0.0
        );
        assert_eq!(two_by_two(Wrap::Clamp).sample(Vec2::new(1.25, 0.25)).x, 1.0);
        assert_eq!(
            two_by_two(Wrap::Repeat).sample(Vec2::new(-0.75, 0.25)).x,
            0.0
        );
    }

    #[test]
    fn checker_alternates_and_bad_textures_are_refused() {
        let c = Texture::checker(Rgba::ONE, Rgba::ZERO, 2.0).unwrap();
        assert_eq!(c.sample(Vec2::new(0.1, 0.1)), Rgba::ONE);
        assert_eq!(c.sample(Vec2::new(0.6, 0.1)), Rgba::ZERO);
        assert_eq!(c.sample(Vec2::new(-0.1, 0.1)), Rgba::ZERO);
        assert!(Texture::checker(Rgba::ONE, Rgba::ZERO, 0.0).is_none());
        assert!(Texture::image(2, 2, vec![[0.0; 4]; 3], Wrap::Repeat).is_none());
        assert!(Texture::image(1, 1, vec![[f32::NAN, 0.0, 0.0, 1.0]], Wrap::Repeat).is_none());
    }

    #[test]
    fn load_texture_reads_a_png_bottom_row_first() {
        let path = std::env::temp_dir().join(format!("srt-texture-{}.png", std::process::id()));
        // 1x2: red on top, blue below.
        let mut img = crate::image::Image::new(1, 2, [1.0, 0.0, 0.0, 1.0]);
        img.set_pixel(0, 1, [0.0, 0.0, 1.0, 1.0]);
        img.write_png(&path, Default::default()).unwrap();
        let t = load_texture(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(
            t.sample(Vec2::new(0.5, 0.25)),
            Rgba::new(0.0, 0.0, 1.0, 1.0)
        );
        assert_eq!(
            t.sample(Vec2::new(0.5, 0.75)),
            Rgba::new(1.0, 0.0, 0.0, 1.0)
        );
        let err = load_texture("/nonexistent/t.png").unwrap_err();
        assert!(err
            .to_string()
            .contains("cannot read the texture /nonexistent/t.png"));
    }
}
