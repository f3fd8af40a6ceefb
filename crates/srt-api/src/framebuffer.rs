//! The frame buffer of an immediate-mode program (what the C API's `srtClear` fills,
//! `srtDrawScene` renders into, `srtPaintBuffer` shows, `srtReadPixels` reads and
//! `srtSaveImage` writes), and the pixel formats it is read in.
//!
//! ```
//! use srt_api::{Context, FrameBuffer, PixelFormat, PixelRect, PixelsMut, Rgba};
//! let mut ctx = Context::with_size(4, 2).unwrap();
//! ctx.clear_color(Rgba::new(1.0, 0.5, 0.0, 1.0)).unwrap();
//! let mut fb = FrameBuffer::new();
//! fb.clear(&ctx).unwrap();
//! let mut rgb = [0u8; 3];
//! let corner = PixelRect { x: 0, y: 0, width: 1, height: 1 };
//! fb.read_pixels(corner, PixelFormat::Rgb, PixelsMut::Bytes(&mut rgb)).unwrap();
//! assert_eq!(rgb, [255, 128, 0]);
//! ```

use crate::{ApiError, ApiResult, Context};
use srt_core::image::{quantize, Image, PngOptions};
use srt_core::render::{RenderOutput, RenderSettings, Tile};
use srt_core::scene::Scene;
use srt_core::texture::{Texture, Wrap};
use std::path::Path;
use std::sync::Arc;

/// The channels of pixels read or written (`GL_RGBA`, `GL_RGB`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelFormat {
    /// Red, green, blue, alpha.
    Rgba,
    /// Red, green, blue (alpha dropped when reading, 1 when writing).
    Rgb,
}

impl PixelFormat {
    /// The channels a pixel has: 4 or 3.
    pub fn channels(self) -> usize {
        match self {
            PixelFormat::Rgba => 4,
            PixelFormat::Rgb => 3,
        }
    }
}

/// The type of each channel (`GL_UNSIGNED_BYTE`, `GL_FLOAT`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelType {
    /// One byte, 0 to 255.
    UnsignedByte,
    /// One `f32`, 0 to 1.
    Float,
}

impl PixelType {
    /// Bytes per channel: 1 or 4.
    pub fn bytes(self) -> u64 {
        match self {
            PixelType::UnsignedByte => 1,
            PixelType::Float => 4,
        }
    }
}

/// The bytes a `width`×`height` block takes in `format` and `kind` (what `glReadnPixels`
/// compares its buffer size with).
pub fn block_bytes(width: u32, height: u32, format: PixelFormat, kind: PixelType) -> u64 {
    u64::from(width) * u64::from(height) * format.channels() as u64 * kind.bytes()
}

/// A block of pixels: its lower-left corner (`x`, `y`), rows counted from the bottom as in
/// GL, and its size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelRect {
    /// Left column.
    pub x: u32,
    /// Bottom row, counted from the bottom of the image.
    pub y: u32,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

/// Where [`FrameBuffer::read_pixels`] writes: bytes (quantized) or floats (clamped to 0..1).
#[derive(Debug)]
pub enum PixelsMut<'a> {
    /// One byte a channel.
    Bytes(&'a mut [u8]),
    /// One `f32` a channel.
    Floats(&'a mut [f32]),
}

impl PixelsMut<'_> {
    fn len(&self) -> usize {
        match self {
            PixelsMut::Bytes(b) => b.len(),
            PixelsMut::Floats(f) => f.len(),
        }
    }
}

/// Texels given to [`decode_texels`]: bytes (0..255) or floats, rows from the bottom up.
#[derive(Clone, Copy, Debug)]
pub enum Texels<'a> {
    /// One byte a channel.
    Bytes(&'a [u8]),
    /// One `f32` a channel.
    Floats(&'a [f32]),
}

/// Converts texels of `format` into the RGBA floats of [`Texture::image`] (alpha 1 for
/// [`PixelFormat::Rgb`]); a trailing partial texel is ignored.
///
/// # Errors
/// `OutOfMemory` when the 16 bytes a texel cannot be had.
pub fn decode_texels(format: PixelFormat, texels: Texels<'_>) -> ApiResult<Vec<[f32; 4]>> {
    let channels = format.channels();
    let count = match texels {
        Texels::Bytes(b) => b.len(),
        Texels::Floats(f) => f.len(),
    } / channels;
    let texel = |c: &[f32]| [c[0], c[1], c[2], if channels == 4 { c[3] } else { 1.0 }];
    let mut out: Vec<[f32; 4]> = Vec::new();
    out.try_reserve_exact(count)
        .map_err(|_| ApiError::OutOfMemory)?;
    match texels {
        Texels::Bytes(bytes) => out.extend(bytes.chunks_exact(channels).map(|b| {
            let mut c = [1.0f32; 4];
            for (v, &b) in c.iter_mut().zip(b) {
                *v = b as f32 / 255.0;
            }
            texel(&c)
        })),
        Texels::Floats(floats) => out.extend(floats.chunks_exact(channels).map(texel)),
    }
    Ok(out)
}

/// The texture state of `glTexImage2D`'s kind: how the image textures made next wrap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TextureUnpack {
    wrap: Wrap,
}

impl Default for TextureUnpack {
    fn default() -> Self {
        Self::new()
    }
}

impl TextureUnpack {
    /// Textures repeat (GL's default).
    pub const fn new() -> Self {
        TextureUnpack { wrap: Wrap::Repeat }
    }

    /// How the next textures wrap.
    pub fn wrap(&self) -> Wrap {
        self.wrap
    }

    /// Sets how the next textures wrap.
    pub fn set_wrap(&mut self, wrap: Wrap) {
        self.wrap = wrap;
    }

    /// An image texture of `width`×`height` decoded texels (see [`decode_texels`]) with this
    /// wrap; the texels go into the texture as they are (no second copy).
    ///
    /// # Errors
    /// `InvalidValue` when the texel count is not `width * height` or the size is not allowed.
    pub fn image(&self, width: u32, height: u32, texels: Vec<[f32; 4]>) -> ApiResult<Texture> {
        Texture::image(width, height, texels, self.wrap).ok_or(ApiError::InvalidValue)
    }
}

/// A render the frame buffer is waiting for: the ended scene and the settings to render it
/// with (see [`FrameBuffer::draw_job`]). It owns what it needs, so it runs without the
/// context.
#[derive(Clone, Debug)]
pub struct DrawJob {
    scene: Arc<Scene>,
    settings: RenderSettings,
}

impl DrawJob {
    /// The settings the job renders with.
    pub fn settings(&self) -> &RenderSettings {
        &self.settings
    }

    /// Renders the scene, passing each finished tile to `observer(tile, done, total)`.
    ///
    /// # Errors
    /// What the renderer reports (`OutOfMemory` for an image whose memory cannot be had).
    pub fn render(
        &self,
        observer: &(dyn Fn(&Tile, usize, usize) + Sync),
    ) -> ApiResult<RenderOutput> {
        srt_core::render::render_with(&self.scene, &self.settings, observer).map_err(ApiError::from)
    }
}

/// The frame buffer: an image (none until the first clear or render) and which scene and
/// settings were last rendered into it, so that a scene is rendered once however many
/// calls show, read or save it.
#[derive(Debug, Default)]
pub struct FrameBuffer {
    image: Option<Image>,
    drawn: Option<DrawJob>,
}

impl FrameBuffer {
    /// An empty frame buffer.
    pub const fn new() -> Self {
        FrameBuffer {
            image: None,
            drawn: None,
        }
    }

    /// Whether a frame buffer of `width`×`height` (16 bytes a pixel) could be had now; asking
    /// touches no memory.
    ///
    /// # Errors
    /// `OutOfMemory` when it could not.
    pub fn check_room(width: u32, height: u32) -> ApiResult {
        Vec::<[f32; 4]>::new()
            .try_reserve_exact(width as usize * height as usize)
            .map_err(|_| ApiError::OutOfMemory)
    }

    /// The image, if there is one.
    pub fn image(&self) -> Option<&Image> {
        self.image.as_ref()
    }

    /// The image for writing, if there is one.
    pub fn image_mut(&mut self) -> Option<&mut Image> {
        self.image.as_mut()
    }

    /// Replaces the image (a frame written pixel by pixel); the scene last drawn is kept.
    pub fn set_image(&mut self, image: Image) {
        self.image = Some(image);
    }

    /// Lets go of the image and of what was drawn (the window changed size).
    pub fn reset(&mut self) {
        *self = FrameBuffer::new();
    }

    /// Fills the frame buffer with `ctx`'s clear colour at `ctx`'s size (`glClear`). The
    /// scene drawn before is still counted as drawn, so showing the buffer does not render it
    /// again over the cleared image.
    ///
    /// # Errors
    /// `OutOfMemory` when the image cannot be had (the buffer is then empty: the old frame
    /// is let go first, so that two are never held).
    pub fn clear(&mut self, ctx: &Context) -> ApiResult {
        let (w, h) = ctx.size();
        let c = ctx.clear_value();
        let fill = [c.x as f32, c.y as f32, c.z as f32, c.w as f32];
        self.image = None;
        self.image = Some(Image::try_new(w, h, fill).ok_or(ApiError::OutOfMemory)?);
        Ok(())
    }

    /// What must be rendered to bring the frame buffer up to date with `ctx`: its ended scene
    /// with its current settings, or `None` when those are already drawn (and not `force`).
    ///
    /// # Errors
    /// `InvalidOperation` inside a scene or when no scene has been ended.
    pub fn draw_job(&self, ctx: &Context, force: bool) -> ApiResult<Option<DrawJob>> {
        if ctx.in_scene() {
            return Err(ApiError::InvalidOperation);
        }
        let scene = ctx.scene().cloned().ok_or(ApiError::InvalidOperation)?;
        let settings = ctx.render_settings();
        let current = self
            .drawn
            .as_ref()
            .is_some_and(|d| Arc::ptr_eq(&d.scene, &scene) && d.settings == settings);
        Ok((!current || force).then_some(DrawJob { scene, settings }))
    }

    /// Stores the image `job` rendered, if `ctx` still has the job's size (the context may
    /// have been resized while the job ran); returns whether it was stored.
    pub fn store(&mut self, ctx: &Context, job: DrawJob, image: Image) -> bool {
        let fits = ctx.size() == (job.settings.width, job.settings.height);
        if fits {
            self.image = Some(image);
            self.drawn = Some(job);
        }
        fits
    }

    /// Renders `job` now and stores its image (a [`FrameBuffer::draw_job`] and
    /// [`FrameBuffer::store`] for a caller that need not let go of the context meanwhile).
    ///
    /// # Errors
    /// Those of [`FrameBuffer::draw_job`] and [`DrawJob::render`].
    pub fn draw(&mut self, ctx: &Context, force: bool) -> ApiResult {
        if let Some(job) = self.draw_job(ctx, force)? {
            let out = job.render(&|_, _, _| {})?;
            self.store(ctx, job, out.image);
        }
        Ok(())
    }

    /// Writes the image to a `.png`, `.ppm` or `.pfm` file (by its extension), atomically.
    ///
    /// # Errors
    /// `InvalidOperation` with no image; `InvalidValue` for an unknown extension or a file
    /// that cannot be written.
    pub fn save(&self, path: &Path) -> ApiResult {
        let img = self.image.as_ref().ok_or(ApiError::InvalidOperation)?;
        img.save(path, PngOptions::default())
            .map_err(|_| ApiError::InvalidValue)
    }

    /// The number of values [`FrameBuffer::read_pixels`] writes for this block.
    ///
    /// # Errors
    /// `InvalidOperation` with no image; `InvalidValue` for a block not inside the image.
    pub fn block_len(&self, rect: PixelRect, format: PixelFormat) -> ApiResult<usize> {
        let img = self.image.as_ref().ok_or(ApiError::InvalidOperation)?;
        let (x, y, w, h) = (
            rect.x as u64,
            rect.y as u64,
            rect.width as u64,
            rect.height as u64,
        );
        if x + w > img.width() as u64 || y + h > img.height() as u64 {
            return Err(ApiError::InvalidValue);
        }
        Ok((w * h) as usize * format.channels())
    }

    /// Copies the block `rect` into `out`, as
    /// `glReadPixels` does: rows from the bottom up, bytes quantized, floats clamped to 0..1.
    ///
    /// # Errors
    /// Those of [`FrameBuffer::block_len`]; `InvalidOperation` when `out` is shorter than
    /// the block (nothing is written).
    pub fn read_pixels(
        &self,
        rect: PixelRect,
        format: PixelFormat,
        mut out: PixelsMut<'_>,
    ) -> ApiResult {
        let count = self.block_len(rect, format)?;
        let PixelRect {
            x,
            y,
            width,
            height,
        } = rect;
        if out.len() < count {
            return Err(ApiError::InvalidOperation);
        }
        let Some(img) = self.image.as_ref() else {
            return Err(ApiError::InvalidOperation);
        };
        let channels = format.channels();
        let mut k = 0;
        for row in 0..height {
            // GL rows count from the bottom; the image's row 0 is the top.
            let image_row = img.height() - 1 - (y + row);
            for col in 0..width {
                let p = img.pixel(x + col, image_row);
                for &v in &p[..channels] {
                    match &mut out {
                        PixelsMut::Bytes(b) => b[k] = quantize(v),
                        PixelsMut::Floats(f) => f[k] = v.clamp(0.0, 1.0),
                    }
                    k += 1;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Rgba, Vec3};

    fn rect(x: u32, y: u32, width: u32, height: u32) -> PixelRect {
        PixelRect {
            x,
            y,
            width,
            height,
        }
    }

    fn context(w: u32, h: u32) -> Context {
        let mut ctx = Context::with_size(w, h).unwrap();
        ctx.clear_color(Rgba::new(0.25, 0.5, 1.0, 1.0)).unwrap();
        ctx
    }

    fn red_sphere_scene(ctx: &mut Context) {
        ctx.lighting_enabled(false).unwrap();
        ctx.mat_diffuse(Rgba::new(1.0, 0.0, 0.0, 1.0)).unwrap();
        ctx.begin_scene().unwrap();
        ctx.create_sphere(Vec3::new(0.0, 0.0, -5.0), 1.0).unwrap();
        ctx.end_scene().unwrap();
    }

    #[test]
    fn clear_fills_with_the_clear_colour_at_the_context_size() {
        let ctx = context(3, 2);
        let mut fb = FrameBuffer::new();
        assert!(fb.image().is_none());
        fb.clear(&ctx).unwrap();
        let img = fb.image().unwrap();
        assert_eq!((img.width(), img.height()), (3, 2));
        assert!(img.pixels().iter().all(|p| *p == [0.25, 0.5, 1.0, 1.0]));
    }

    #[test]
    fn read_pixels_counts_rows_from_the_bottom_and_converts() {
        let ctx = context(2, 2);
        let mut fb = FrameBuffer::new();
        fb.clear(&ctx).unwrap();
        let img = fb.image_mut().unwrap();
        img.set_pixel(0, 1, [2.0, -1.0, 0.5, 1.0]); // bottom-left, out of range on purpose
        let mut floats = [9.0f32; 4];
        fb.read_pixels(
            rect(0, 0, 1, 1),
            PixelFormat::Rgba,
            PixelsMut::Floats(&mut floats),
        )
        .unwrap();
        assert_eq!(floats, [1.0, 0.0, 0.5, 1.0]);
        let mut bytes = [0u8; 6];
        fb.read_pixels(
            rect(0, 0, 2, 1),
            PixelFormat::Rgb,
            PixelsMut::Bytes(&mut bytes),
        )
        .unwrap();
        assert_eq!(bytes, [255, 0, 128, 64, 128, 255]);
    }

    #[test]
    fn read_pixels_refuses_a_block_outside_a_short_buffer_or_no_image() {
        let mut fb = FrameBuffer::new();
        let mut bytes = [7u8; 16];
        let read = |fb: &FrameBuffer, x, w, out: &mut [u8]| {
            fb.read_pixels(rect(x, 0, w, 1), PixelFormat::Rgba, PixelsMut::Bytes(out))
        };
        assert_eq!(read(&fb, 0, 1, &mut bytes), Err(ApiError::InvalidOperation));
        fb.clear(&context(2, 2)).unwrap();
        assert_eq!(read(&fb, 1, 2, &mut bytes), Err(ApiError::InvalidValue));
        assert_eq!(
            read(&fb, 0, 2, &mut bytes[..7]),
            Err(ApiError::InvalidOperation)
        );
        assert_eq!(bytes, [7; 16], "nothing written on error");
        assert_eq!(fb.block_len(rect(0, 0, 2, 2), PixelFormat::Rgb), Ok(12));
        assert_eq!(block_bytes(2, 3, PixelFormat::Rgba, PixelType::Float), 96);
    }

    #[test]
    fn a_scene_is_drawn_once_until_it_or_the_settings_change() {
        let mut ctx = context(8, 8);
        let mut fb = FrameBuffer::new();
        assert_eq!(
            fb.draw_job(&ctx, false).err(),
            Some(ApiError::InvalidOperation)
        );
        red_sphere_scene(&mut ctx);
        let job = fb
            .draw_job(&ctx, false)
            .unwrap()
            .expect("nothing drawn yet");
        let out = job.render(&|_, _, _| {}).unwrap();
        assert!(fb.store(&ctx, job, out.image));
        assert_eq!(fb.image().unwrap().pixel(4, 4), [1.0, 0.0, 0.0, 1.0]);
        assert_eq!(fb.image().unwrap().pixel(0, 0), [0.25, 0.5, 1.0, 1.0]);
        assert!(fb.draw_job(&ctx, false).unwrap().is_none(), "already drawn");
        assert!(fb.draw_job(&ctx, true).unwrap().is_some(), "forced");
        ctx.max_depth(2).unwrap();
        assert!(
            fb.draw_job(&ctx, false).unwrap().is_some(),
            "settings changed"
        );
        // A clear keeps the drawn scene: showing the buffer then shows the cleared image.
        ctx.max_depth(6).unwrap();
        fb.clear(&ctx).unwrap();
        fb.draw(&ctx, false).unwrap();
        assert_eq!(fb.image().unwrap().pixel(4, 4), [0.25, 0.5, 1.0, 1.0]);
    }

    #[test]
    fn a_render_for_another_size_is_not_stored() {
        let mut ctx = context(4, 4);
        red_sphere_scene(&mut ctx);
        let mut fb = FrameBuffer::new();
        let job = fb.draw_job(&ctx, false).unwrap().unwrap();
        let out = job.render(&|_, _, _| {}).unwrap();
        ctx.set_size(5, 4).unwrap();
        assert!(!fb.store(&ctx, job, out.image));
        assert!(fb.image().is_none());
    }

    #[test]
    fn save_needs_an_image_and_a_known_extension() {
        let dir = std::env::temp_dir().join(format!("srt-api-fb-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut fb = FrameBuffer::new();
        let png = dir.join("f.png");
        assert_eq!(fb.save(&png), Err(ApiError::InvalidOperation));
        fb.clear(&context(2, 2)).unwrap();
        assert_eq!(fb.save(&dir.join("f.xyz")), Err(ApiError::InvalidValue));
        fb.save(&png).unwrap();
        assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn texels_decode_to_rgba_floats_with_the_wrap_set() {
        let rgb = decode_texels(PixelFormat::Rgb, Texels::Bytes(&[255, 0, 51, 0, 255, 0])).unwrap();
        assert_eq!(rgb, vec![[1.0, 0.0, 0.2, 1.0], [0.0, 1.0, 0.0, 1.0]]);
        let rgba =
            decode_texels(PixelFormat::Rgba, Texels::Floats(&[0.5, 0.25, 0.0, 0.75])).unwrap();
        assert_eq!(rgba, vec![[0.5, 0.25, 0.0, 0.75]]);
        let mut unpack = TextureUnpack::new();
        assert_eq!(unpack.wrap(), Wrap::Repeat);
        unpack.set_wrap(Wrap::Clamp);
        assert_eq!(unpack.wrap(), Wrap::Clamp);
        assert!(unpack.image(2, 1, rgb.clone()).is_ok());
        assert_eq!(unpack.image(3, 1, rgb).err(), Some(ApiError::InvalidValue));
    }
}
