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

/// Reads a PNG or JPEG file as a repeating image texture, rows flipped so that v = 0 is the
/// bottom of the picture (GL's convention).
///
/// ```no_run
/// let floor = srt_core::texture::load_texture("scenes/floor.png").unwrap();
/// ```
pub fn load_texture(path: impl AsRef<Path>) -> Result<Texture, TextureError> {
    load_texture_with(path.as_ref(), Wrap::Repeat)
}

/// [`load_texture`] with a choice of wrapping.
pub fn load_texture_with(path: &Path, wrap: Wrap) -> Result<Texture, TextureError> {
    let img = image::open(path)
        .map_err(|e| TextureError(format!("cannot read the texture {}: {e}", path.display())))?
        .to_rgba32f();
    let (w, h) = img.dimensions();
    let mut texels = Vec::with_capacity(w as usize * h as usize);
    for y in (0..h).rev() {
        for x in 0..w {
            texels.push(img.get_pixel(x, y).0);
        }
    }
    Texture::image(w, h, texels, wrap)
        .ok_or_else(|| TextureError(format!("the texture {} is empty", path.display())))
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
