//! The original's colour buffer: the [`Color`]s behind `srtGetPixel` and `srtPutPixel`, a
//! mirror of the [`FrameBuffer`] that a program may write pixel by pixel.
//!
//! ```
//! use srt_api::original::{color, ColorBuffer};
//! use srt_api::{Context, FrameBuffer};
//! let ctx = Context::with_size(2, 2).unwrap();
//! let mut fb = FrameBuffer::new();
//! let mut colors = ColorBuffer::new();
//! *colors.pixel_mut(&ctx, &fb, 0, 0).unwrap() = color::RED; // the bottom-left pixel
//! colors.store(&mut fb).unwrap();
//! assert_eq!(fb.image().unwrap().pixel(0, 1), [1.0, 0.0, 0.0, 1.0]);
//! ```

use super::Color;
use crate::{ApiError, ApiResult, Context, FrameBuffer, Real};
use srt_core::image::Image;

/// `srtColor`s, top row first. It is refilled from the frame buffer after every call that
/// changes the frame buffer ([`ColorBuffer::reload`]), in place so that pointers into it stay
/// valid, and copied back ([`ColorBuffer::store`]) when pixels were handed out or written.
#[derive(Debug, Default)]
pub struct ColorBuffer {
    width: u32,
    height: u32,
    colors: Vec<Color>,
    touched: bool,
}

impl ColorBuffer {
    /// An empty colour buffer (0×0).
    pub const fn new() -> Self {
        ColorBuffer {
            width: 0,
            height: 0,
            colors: Vec::new(),
            touched: false,
        }
    }

    /// The size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Whether a pixel was handed out since the last reload (and may have been written).
    pub fn is_touched(&self) -> bool {
        self.touched
    }

    /// The colours, top row first.
    pub fn colors(&self) -> &[Color] {
        &self.colors
    }

    /// Refills the buffer at `ctx`'s size from `fb` (the clear colour where `fb` has no image
    /// of that size), in place when the size is unchanged.
    ///
    /// # Errors
    /// `OutOfMemory` when the buffer cannot grow; it is then left empty (0×0).
    pub fn reload(&mut self, ctx: &Context, fb: &FrameBuffer) -> ApiResult {
        let (w, h) = ctx.size();
        let n = w as usize * h as usize;
        let clear = Color::from_rgba(ctx.clear_value());
        if n > self.colors.len()
            && self
                .colors
                .try_reserve_exact(n - self.colors.len())
                .is_err()
        {
            *self = ColorBuffer::new();
            return Err(ApiError::OutOfMemory);
        }
        self.colors.resize(n, clear);
        match fb.image() {
            Some(img) if (img.width(), img.height()) == (w, h) => {
                for (c, p) in self.colors.iter_mut().zip(img.pixels()) {
                    *c = Color::argb(p[3] as Real, p[0] as Real, p[1] as Real, p[2] as Real);
                }
            }
            _ => self.colors.fill(clear),
        }
        (self.width, self.height, self.touched) = (w, h, false);
        Ok(())
    }

    /// Copies the buffer into `fb` (making a black image of its size when `fb` has none);
    /// nothing when `fb`'s image has another size.
    ///
    /// # Errors
    /// `OutOfMemory` when the image cannot be had.
    pub fn store(&self, fb: &mut FrameBuffer) -> ApiResult {
        if fb.image().is_none() {
            let img = Image::try_new(self.width, self.height, [0.0; 4]);
            fb.set_image(img.ok_or(ApiError::OutOfMemory)?);
        }
        let Some(img) = fb.image_mut() else {
            return Ok(());
        };
        if (img.width(), img.height()) != (self.width, self.height) {
            return Ok(());
        }
        for (i, c) in self.colors.iter().enumerate() {
            let (x, y) = (i as u32 % self.width, i as u32 / self.width);
            img.set_pixel(x, y, [c.r as f32, c.g as f32, c.b as f32, c.a as f32]);
        }
        Ok(())
    }

    /// The pixel at (`x`, `y`), `y` counted from the bottom row, for reading and writing
    /// (reloaded from `fb` first when `ctx`'s size has changed). The buffer counts as touched.
    ///
    /// # Errors
    /// `OutOfMemory` from the reload; `InvalidValue` outside the image.
    pub fn pixel_mut(
        &mut self,
        ctx: &Context,
        fb: &FrameBuffer,
        x: i64,
        y: i64,
    ) -> ApiResult<&mut Color> {
        let (w, h) = ctx.size();
        if self.size() != (w, h) {
            self.reload(ctx, fb)?;
        }
        if x < 0 || y < 0 || x >= i64::from(w) || y >= i64::from(h) {
            return Err(ApiError::InvalidValue);
        }
        self.touched = true;
        let i = (h - 1 - y as u32) as usize * w as usize + x as usize;
        Ok(&mut self.colors[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::original::color;
    use crate::Rgba;

    #[test]
    fn it_mirrors_the_frame_buffer_or_the_clear_colour() {
        let mut ctx = Context::with_size(2, 1).unwrap();
        ctx.clear_color(Rgba::new(0.0, 0.0, 1.0, 0.5)).unwrap();
        let mut fb = FrameBuffer::new();
        let mut b = ColorBuffer::new();
        b.reload(&ctx, &fb).unwrap();
        assert_eq!(b.colors(), &[Color::argb(0.5, 0.0, 0.0, 1.0); 2]);
        fb.clear(&ctx).unwrap();
        fb.image_mut()
            .unwrap()
            .set_pixel(1, 0, [1.0, 0.5, 0.25, 1.0]);
        b.reload(&ctx, &fb).unwrap();
        assert_eq!(b.colors()[1], Color::argb(1.0, 1.0, 0.5, 0.25));
        assert!(!b.is_touched());
    }

    #[test]
    fn pixels_count_from_the_bottom_and_are_checked() {
        let ctx = Context::with_size(3, 2).unwrap();
        let fb = FrameBuffer::new();
        let mut b = ColorBuffer::new();
        *b.pixel_mut(&ctx, &fb, 2, 1).unwrap() = color::GREEN;
        assert_eq!(b.size(), (3, 2), "reloaded at the context's size");
        assert!(b.is_touched());
        assert_eq!(b.colors()[2], color::GREEN, "top row, last column");
        for (x, y) in [(-1, 0), (0, -1), (3, 0), (0, 2)] {
            assert_eq!(
                b.pixel_mut(&ctx, &fb, x, y).err(),
                Some(ApiError::InvalidValue)
            );
        }
    }

    #[test]
    fn store_writes_into_an_image_of_its_size_only() {
        let mut ctx = Context::with_size(2, 2).unwrap();
        ctx.clear_color(Rgba::new(0.5, 0.5, 0.5, 1.0)).unwrap();
        let mut fb = FrameBuffer::new();
        let mut b = ColorBuffer::new();
        *b.pixel_mut(&ctx, &fb, 1, 0).unwrap() = color::WHITE;
        b.store(&mut fb).unwrap();
        assert_eq!(fb.image().unwrap().pixel(1, 1), [1.0; 4]);
        assert_eq!(fb.image().unwrap().pixel(0, 0), [0.5, 0.5, 0.5, 1.0]);
        ctx.set_size(3, 3).unwrap();
        ctx.clear_color(Rgba::new(0.0, 0.0, 0.0, 1.0)).unwrap();
        fb.clear(&ctx).unwrap();
        b.store(&mut fb).unwrap();
        assert_eq!(fb.image().unwrap().pixel(1, 1), [0.0, 0.0, 0.0, 1.0]);
    }
}
