//! Rendering a [`Scene`] into an [`Image`]: tiles in parallel with rayon, each pixel a pure
//! function of the scene, the settings and its position, so the bytes do not depend on the
//! thread count or on the order in which tiles finish.
//!
//! ```
//! use srt_core::render::{render, RenderSettings};
//! use srt_core::scene::{Scene, SceneParts};
//! let scene = Scene::new(SceneParts::default()).unwrap();
//! let out = render(&scene, &RenderSettings { width: 8, height: 4, ..RenderSettings::default() }).unwrap();
//! assert_eq!(out.image.width(), 8);
//! ```

mod sampler;
mod whitted;

pub use sampler::{hash3, Sampling};
pub use whitted::{fresnel_dielectric, reflect, refract, RayCounts, Tracer};

use crate::image::Image;
use crate::math::{Real, Rgba, Vec4};
use crate::scene::Scene;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// How to render: image size, sampling, recursion and threads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// How pixels are sampled.
    pub sampling: Sampling,
    /// Depth limit; primary rays are depth 1 (the original SRT's default is 6).
    pub max_depth: u32,
    /// A child ray whose weight along the path falls below this is not traced (POV-Ray's
    /// `adc_bailout`, 1/255); 0 traces every child.
    pub cutoff: Real,
    /// Worker threads; 0 means one per core.
    pub threads: usize,
    /// Tile edge in pixels.
    pub tile_size: u32,
    /// Render a debug channel of the centre rays instead of the colour.
    pub aov: Option<Aov>,
    /// Camera rays that hit nothing are transparent (alpha 0, whatever the clear colour's
    /// alpha), and a pixel's colour is the alpha-weighted mean of its samples, so the
    /// background does not bleed into the edges: straight (not premultiplied) alpha, with the
    /// fraction of samples that hit as the alpha of an edge. Reflections and refractions still
    /// see the clear colour. Off, a pixel is the plain mean of its samples (GL's rule).
    pub transparent_background: bool,
}

/// A debug channel ("arbitrary output variable") of the primary rays through pixel centres,
/// written as raw values (for PFM); [`display_aov`] maps it to something a PNG can show.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Aov {
    /// Depth of the first hit in front of the camera (eye-space -z: the distance from the
    /// camera's position along its viewing direction), in all three channels; infinity for none.
    Depth,
    /// The shading normal at the first hit, turned to face the ray (xyz); zero for none.
    Normal,
    /// The id of the shape hit, plus one (0 for none), in all three channels.
    Id,
}

/// Maps a raw AOV image to displayable colours, in place (no second image): depth to grey over
/// the visible range (the nearest hit white, the farthest 0.2, no hit black), normals to
/// `n / 2 + 1/2`, ids to distinct hashed colours.
pub fn display_aov(mut image: Image, aov: Aov) -> Image {
    let (near, far) = image
        .pixels()
        .iter()
        .map(|p| p[0])
        .filter(|d| d.is_finite())
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), d| {
            (lo.min(d), hi.max(d))
        });
    let range = far - near;
    for p in image.pixels_mut() {
        *p = match aov {
            Aov::Depth if p[0].is_finite() => {
                let g = if range > 0.0 {
                    1.0 - 0.8 * (p[0] - near) / range
                } else {
                    1.0
                };
                [g, g, g, 1.0]
            }
            Aov::Depth => [0.0, 0.0, 0.0, 1.0],
            Aov::Normal => [p[0] * 0.5 + 0.5, p[1] * 0.5 + 0.5, p[2] * 0.5 + 0.5, 1.0],
            Aov::Id if p[0] == 0.0 => [0.0, 0.0, 0.0, 1.0],
            Aov::Id => {
                let h = hash3(0, p[0] as u64, 0);
                let c = |k: u32| ((h >> (8 * k)) & 0xff) as f32 / 255.0 * 0.8 + 0.2;
                [c(0), c(1), c(2), 1.0]
            }
        };
    }
    image
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            width: 800,
            height: 600,
            sampling: Sampling::Single,
            max_depth: 6,
            cutoff: 1.0 / 255.0,
            threads: 0,
            tile_size: 16,
            aov: None,
            transparent_background: false,
        }
    }
}

/// Why a render could not start.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RenderError {
    /// The image is empty or too large to hold.
    BadSize(u32, u32),
    /// The camera's pose or lens is singular.
    SingularCamera,
    /// The thread pool could not be made.
    Threads(String),
    /// The frame buffer (this many bytes) or a tile's buffer could not be had.
    OutOfMemory(u64),
    /// The region or tile to render does not lie inside the image.
    OutsideImage(PixelBounds),
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RenderError::BadSize(w, h) => write!(f, "image size {w}x{h} is not renderable"),
            RenderError::SingularCamera => f.write_str("the camera's pose or lens is singular"),
            RenderError::Threads(e) => write!(f, "cannot start worker threads: {e}"),
            RenderError::OutOfMemory(bytes) => write!(
                f,
                "out of memory: the frame buffer needs {bytes} bytes ({:.1} GiB)",
                *bytes as f64 / (1u64 << 30) as f64
            ),
            RenderError::OutsideImage(b) => write!(
                f,
                "pixels {},{} to {},{} are not all inside the image",
                b.x0, b.y0, b.x1, b.y1
            ),
        }
    }
}

impl std::error::Error for RenderError {}

/// A finished rectangle of the image, handed to the observer as soon as it is done.
#[derive(Clone, Debug)]
pub struct Tile {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The pixels, row by row from the top, clamped to [0, 1].
    pub pixels: Vec<[f32; 4]>,
    /// The rays this tile traced.
    pub rays: RayCounts,
}

/// What a render produced.
#[derive(Clone, Debug)]
pub struct RenderOutput {
    /// The image.
    pub image: Image,
    /// Rays traced.
    pub rays: RayCounts,
    /// Wall-clock time.
    pub elapsed: Duration,
}

/// Renders the scene.
///
/// # Errors
///
/// As [`render_with`].
pub fn render(scene: &Scene, settings: &RenderSettings) -> Result<RenderOutput, RenderError> {
    render_with(scene, settings, &|_: &Tile, _: usize, _: usize| {})
}

/// The most pixels an image may have (2^28, a 16384×16384 image): the API, the C API, the
/// scene files and the CLI all refuse more, and [`render_with`] refuses more with `BadSize`.
pub const MAX_PIXELS: u64 = 1 << 28;
/// The longest side that scene files and the CLI accept (2^15 pixels).
pub const MAX_SIDE: u32 = 1 << 15;

/// Renders the scene, calling `on_tile(tile, done, total)` from the worker threads as each
/// tile finishes (for progress bars and windows).
///
/// # Errors
///
/// Checked before any tracing:
/// - [`RenderError::BadSize`] when `settings.width` or `settings.height` is 0 or their product
///   exceeds [`MAX_PIXELS`].
/// - [`RenderError::SingularCamera`] when the inverse of the lens matrix times the inverse
///   pose is not finite (a singular pose or lens).
/// - [`RenderError::OutOfMemory`] (with the frame buffer's bytes) when the frame buffer or the
///   tile list cannot be had.
/// - [`RenderError::Threads`] when `settings.threads` is nonzero and rayon cannot build a pool
///   of that many threads.
///
/// During the render, [`RenderError::OutOfMemory`] when a tile's pixel buffer cannot be had;
/// the render stops and no image is returned. `on_tile` has then been called for the tiles
/// that finished.
pub fn render_with(
    scene: &Scene,
    settings: &RenderSettings,
    on_tile: &(dyn Fn(&Tile, usize, usize) + Sync),
) -> Result<RenderOutput, RenderError> {
    let (w, h) = (settings.width, settings.height);
    let full = PixelBounds::new(0, 0, w, h).ok_or(RenderError::BadSize(w, h))?;
    render_region_with(scene, settings, full, on_tile)
}

/// A rectangle of an image's pixels: columns `x0..x1` and rows `y0..y1`, half-open (so
/// `x1 - x0` is the width) and counted from the top-left corner, as [`Tile`]s are; never
/// empty. pbrt's `--pixelbounds`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PixelBounds {
    x0: u32,
    y0: u32,
    x1: u32,
    y1: u32,
}

impl PixelBounds {
    /// The rectangle of columns `x0..x1` and rows `y0..y1`; `None` when it is empty
    /// (`x0 >= x1` or `y0 >= y1`).
    pub fn new(x0: u32, y0: u32, x1: u32, y1: u32) -> Option<Self> {
        (x0 < x1 && y0 < y1).then_some(Self { x0, y0, x1, y1 })
    }

    /// Left column.
    pub fn x0(&self) -> u32 {
        self.x0
    }

    /// Top row.
    pub fn y0(&self) -> u32 {
        self.y0
    }

    /// One past the right column.
    pub fn x1(&self) -> u32 {
        self.x1
    }

    /// One past the bottom row.
    pub fn y1(&self) -> u32 {
        self.y1
    }

    /// Width in pixels (at least 1).
    pub fn width(&self) -> u32 {
        self.x1 - self.x0
    }

    /// Height in pixels (at least 1).
    pub fn height(&self) -> u32 {
        self.y1 - self.y0
    }

    /// The number of pixels.
    pub fn area(&self) -> u64 {
        self.width() as u64 * self.height() as u64
    }

    /// Whether the rectangle lies inside a `width`×`height` image.
    pub fn fits(&self, width: u32, height: u32) -> bool {
        self.x1 <= width && self.y1 <= height
    }

    /// The pixels both rectangles hold, if any.
    pub fn intersection(&self, other: &Self) -> Option<Self> {
        Self::new(
            self.x0.max(other.x0),
            self.y0.max(other.y0),
            self.x1.min(other.x1),
            self.y1.min(other.y1),
        )
    }

    /// The rectangle cut into tiles of `size`×`size` pixels (`size` 0 counts as 1) from its
    /// top-left corner, row by row; the last column and row of tiles may be narrower.
    pub fn tiles(&self, size: u32) -> impl Iterator<Item = PixelBounds> {
        let size = size.max(1);
        let b = *self;
        (0..b.height().div_ceil(size)).flat_map(move |ty| {
            (0..b.width().div_ceil(size)).map(move |tx| {
                let (x0, y0) = (b.x0 + tx * size, b.y0 + ty * size);
                PixelBounds {
                    x0,
                    y0,
                    x1: (x0 + size).min(b.x1),
                    y1: (y0 + size).min(b.y1),
                }
            })
        })
    }
}

/// [`render_with`] of the pixels in `region` only: the image has the region's size and each
/// of its pixels the value it has in the whole image (a pixel depends only on the scene, the
/// settings and its position, adaptive super sampling included), so regions rendered apart
/// and put together give the whole image's values exactly. The tiles handed to `on_tile`
/// carry their place in the whole image.
///
/// # Errors
///
/// As [`render_with`], checked in its order; [`RenderError::OutsideImage`] right after
/// `BadSize` when `region` does not lie inside the `settings.width`×`settings.height` image.
pub fn render_region_with(
    scene: &Scene,
    settings: &RenderSettings,
    region: PixelBounds,
    on_tile: &(dyn Fn(&Tile, usize, usize) + Sync),
) -> Result<RenderOutput, RenderError> {
    let start = Instant::now();
    let (w, h) = (region.width(), region.height());
    check_region(settings, region)?;
    let rays = ray_generator(scene, settings)?;
    // The frame buffer is had (or refused) before any work, and tiles are copied into it as
    // they finish, so the image is held once.
    let frame =
        Image::try_new(w, h, [0.0; 4]).ok_or(RenderError::OutOfMemory(Image::bytes_for(w, h)))?;
    let ts = settings.tile_size;
    let mut tiles: Vec<PixelBounds> = Vec::new();
    let count = h.div_ceil(ts.max(1)) as usize * w.div_ceil(ts.max(1)) as usize;
    tiles
        .try_reserve_exact(count)
        .map_err(|_| RenderError::OutOfMemory(Image::bytes_for(w, h)))?;
    tiles.extend(region.tiles(ts));
    let image = std::sync::Mutex::new(frame);
    let rays = trace_tiles(scene, settings, &rays, &tiles, &|tile, done, total| {
        on_tile(tile, done, total);
        let mut frame = image.lock().unwrap_or_else(|e| e.into_inner());
        for row in 0..tile.height {
            for col in 0..tile.width {
                frame.set_pixel(
                    tile.x - region.x0 + col,
                    tile.y - region.y0 + row,
                    tile.pixels[(row * tile.width + col) as usize],
                );
            }
        }
    })?;
    Ok(RenderOutput {
        image: image.into_inner().unwrap_or_else(|e| e.into_inner()),
        rays,
        elapsed: start.elapsed(),
    })
}

/// `BadSize` unless the settings' image is renderable.
fn check_size(settings: &RenderSettings) -> Result<(), RenderError> {
    let (w, h) = (settings.width, settings.height);
    if w == 0 || h == 0 || (w as u64 * h as u64) > MAX_PIXELS {
        return Err(RenderError::BadSize(w, h));
    }
    Ok(())
}

/// The size and region checks of [`render_region_with`].
fn check_region(settings: &RenderSettings, region: PixelBounds) -> Result<(), RenderError> {
    check_size(settings)?;
    if !region.fits(settings.width, settings.height) {
        return Err(RenderError::OutsideImage(region));
    }
    Ok(())
}

/// Renders the given tiles of the `settings.width`×`settings.height` image (in any order, on
/// the worker threads) and hands each to `on_tile(tile, done, total)` as it finishes, without
/// assembling an image: for callers that keep tiles themselves (a checkpoint file that
/// resumes a render, a window). Returns the rays traced. Each pixel has the value it has in
/// [`render_with`]'s image, whatever the tiles are.
///
/// # Errors
///
/// As [`render_with`], checked in its order, without the frame buffer;
/// [`RenderError::OutsideImage`] (the first such tile) right after `BadSize` when a tile does
/// not lie inside the image.
pub fn render_tiles(
    scene: &Scene,
    settings: &RenderSettings,
    tiles: &[PixelBounds],
    on_tile: &(dyn Fn(&Tile, usize, usize) + Sync),
) -> Result<RayCounts, RenderError> {
    check_size(settings)?;
    if let Some(outside) = tiles
        .iter()
        .find(|t| !t.fits(settings.width, settings.height))
    {
        return Err(RenderError::OutsideImage(*outside));
    }
    let rays = ray_generator(scene, settings)?;
    trace_tiles(scene, settings, &rays, tiles, on_tile)
}

/// The camera's rays for the settings' image size; `SingularCamera` if it has none.
fn ray_generator(
    scene: &Scene,
    settings: &RenderSettings,
) -> Result<crate::camera::RayGenerator, RenderError> {
    scene
        .camera()
        .ray_generator(settings.width, settings.height)
        .ok_or(RenderError::SingularCamera)
}

/// Renders checked tiles on the worker threads, each handed to `on_tile` when done.
fn trace_tiles(
    scene: &Scene,
    settings: &RenderSettings,
    rays: &crate::camera::RayGenerator,
    tiles: &[PixelBounds],
    on_tile: &(dyn Fn(&Tile, usize, usize) + Sync),
) -> Result<RayCounts, RenderError> {
    let total = tiles.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let counts = std::sync::Mutex::new(RayCounts::default());
    let work = || {
        tiles.par_iter().try_for_each(|b| {
            let tile = render_tile(scene, settings, rays, b.x0, b.y0, b.width(), b.height())?;
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            on_tile(&tile, n, total);
            counts
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .add(&tile.rays);
            Ok(())
        })
    };
    if settings.threads == 0 {
        work()
    } else {
        rayon::ThreadPoolBuilder::new()
            .num_threads(settings.threads)
            .build()
            .map_err(|e| RenderError::Threads(e.to_string()))?
            .install(work)
    }?;
    Ok(counts.into_inner().unwrap_or_else(|e| e.into_inner()))
}

/// Clamps a sample to [0, 1] (each sample is clamped before averaging).
#[inline]
fn clamp01(c: Rgba) -> Rgba {
    c.clamp(Vec4::ZERO, Vec4::ONE)
}

/// A colour as the framebuffer's `f32`s.
#[inline]
fn to_f32(c: Rgba) -> [f32; 4] {
    [c.x as f32, c.y as f32, c.z as f32, c.w as f32]
}

/// The raw AOV value of one ray.
fn aov_value(
    scene: &Scene,
    ray: &crate::math::Ray,
    aov: Aov,
    view: &crate::math::Mat4,
) -> [f32; 4] {
    let Some((id, t)) = scene.intersect(ray, 0.0, Real::INFINITY) else {
        return match aov {
            Aov::Depth => [f32::INFINITY, f32::INFINITY, f32::INFINITY, 0.0],
            _ => [0.0, 0.0, 0.0, 0.0],
        };
    };
    match aov {
        Aov::Depth => {
            let d = -view.transform_point3(ray.at(t)).z as f32;
            [d, d, d, 1.0]
        }
        Aov::Normal => {
            let sp = scene.surface(id, ray, t);
            let n = if sp.shading_normal.dot(ray.dir) > 0.0 {
                -sp.shading_normal
            } else {
                sp.shading_normal
            };
            [n.x as f32, n.y as f32, n.z as f32, 1.0]
        }
        Aov::Id => {
            let v = (id + 1) as f32;
            [v, v, v, 1.0]
        }
    }
}

fn render_tile(
    scene: &Scene,
    s: &RenderSettings,
    rays: &crate::camera::RayGenerator,
    x0: u32,
    y0: u32,
    tw: u32,
    th: u32,
) -> Result<Tile, RenderError> {
    let mut tracer = Tracer::new(scene, s.max_depth, s.cutoff);
    let mut offsets = Vec::new();
    let mut sample_pixel = |tracer: &mut Tracer, px: u32, py: u32, sampling: &Sampling| -> Rgba {
        let index = py as u64 * s.width as u64 + px as u64;
        sampling.offsets(index, &mut offsets);
        if s.transparent_background {
            // Straight alpha: the colour of what was hit, weighted by its alpha.
            let (mut color, mut alpha) = (crate::math::Vec3::ZERO, 0.0);
            for &(ox, oy) in &offsets {
                let ray = rays.ray(px as Real + ox, py as Real + oy);
                if let Some(c) = tracer.trace_primary_hit(&ray).map(clamp01) {
                    color += c.truncate() * c.w;
                    alpha += c.w;
                }
            }
            return if alpha > 0.0 {
                (color / alpha).extend(alpha / offsets.len() as Real)
            } else {
                scene.parts().background.truncate().extend(0.0)
            };
        }
        let mut sum = Rgba::ZERO;
        for &(ox, oy) in &offsets {
            let ray = rays.ray(px as Real + ox, py as Real + oy);
            sum += clamp01(tracer.trace_primary(&ray));
        }
        sum / offsets.len() as Real
    };
    let oom = || RenderError::OutOfMemory(crate::image::Image::bytes_for(s.width, s.height));
    let mut pixels = Vec::new();
    pixels
        .try_reserve_exact((tw * th) as usize)
        .map_err(|_| oom())?;
    match (s.aov, s.sampling) {
        (Some(aov), _) => {
            let view = scene.camera().pose.inverse();
            for py in y0..y0 + th {
                for px in x0..x0 + tw {
                    let ray = rays.ray(px as Real + 0.5, py as Real + 0.5);
                    tracer.counts.primary += 1;
                    pixels.push(aov_value(scene, &ray, aov, &view));
                }
            }
        }
        (None, Sampling::Adaptive { n, threshold }) => {
            // Centre samples of the tile and a one-pixel border, so the decision for every
            // pixel is the same whatever the tiling.
            let (bx0, by0) = (x0.saturating_sub(1), y0.saturating_sub(1));
            let (bx1, by1) = ((x0 + tw + 1).min(s.width), (y0 + th + 1).min(s.height));
            let bw = bx1 - bx0;
            let mut centre = Vec::new();
            centre
                .try_reserve_exact((bw * (by1 - by0)) as usize)
                .map_err(|_| oom())?;
            for py in by0..by1 {
                for px in bx0..bx1 {
                    centre.push(sample_pixel(&mut tracer, px, py, &Sampling::Single));
                }
            }
            let at = |px: u32, py: u32| centre[((py - by0) * bw + (px - bx0)) as usize];
            let grid = Sampling::Grid { n };
            for py in y0..y0 + th {
                for px in x0..x0 + tw {
                    let c = at(px, py);
                    let differs = |q: Rgba| (q - c).truncate().abs().element_sum() > threshold;
                    let busy = (px > 0 && differs(at(px - 1, py)))
                        || (py > 0 && differs(at(px, py - 1)))
                        || (px + 1 < s.width && differs(at(px + 1, py)))
                        || (py + 1 < s.height && differs(at(px, py + 1)));
                    let v = if busy {
                        sample_pixel(&mut tracer, px, py, &grid)
                    } else {
                        c
                    };
                    pixels.push(to_f32(v));
                }
            }
        }
        (None, sampling) => {
            for py in y0..y0 + th {
                for px in x0..x0 + tw {
                    pixels.push(to_f32(sample_pixel(&mut tracer, px, py, &sampling)));
                }
            }
        }
    }
    Ok(Tile {
        x: x0,
        y: y0,
        width: tw,
        height: th,
        pixels,
        rays: tracer.counts,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_display_spans_the_visible_range() {
        // Hits between 100 and 110 would all be a dull 0.2-0.27 grey if scaled from 0.
        let mut depth = Image::new(4, 1, [0.0; 4]);
        for (x, d) in [100.0, 105.0, 110.0, f32::INFINITY].into_iter().enumerate() {
            depth.set_pixel(x as u32, 0, [d, d, d, 1.0]);
        }
        let shown = display_aov(depth, Aov::Depth);
        let grey: Vec<f32> = (0..4).map(|x| shown.pixel(x, 0)[0]).collect();
        for (g, want) in grey.iter().zip([1.0, 0.6, 0.2, 0.0]) {
            assert!((g - want).abs() < 1e-6, "{grey:?}");
        }
    }

    fn sphere_scene(material: crate::material::Material, lighting: bool) -> Scene {
        use crate::math::{Transform, Vec3};
        use crate::scene::SceneParts;
        use crate::shape::{Shape, Sphere};
        let mut parts = SceneParts::default();
        let m = parts.add_material(material);
        let sphere = Sphere::new(&Transform::IDENTITY, Vec3::new(0.0, 0.0, -4.0), 1.0).unwrap();
        parts.add_shape(Shape::Sphere(sphere), m);
        parts.background = Rgba::new(0.0, 0.0, 1.0, 1.0);
        parts.lighting = lighting;
        Scene::new(parts).unwrap()
    }

    #[test]
    fn tiles_cover_a_region_exactly_once() {
        let region = PixelBounds::new(3, 5, 40, 22).unwrap();
        let mut hits = vec![0u8; 64 * 32];
        for t in region.tiles(16) {
            assert!(
                t.intersection(&region) == Some(t),
                "{t:?} leaves the region"
            );
            for y in t.y0()..t.y1() {
                for x in t.x0()..t.x1() {
                    hits[(y * 64 + x) as usize] += 1;
                }
            }
        }
        for y in 0..32 {
            for x in 0..64 {
                let inside = (3..40).contains(&x) && (5..22).contains(&y);
                assert_eq!(hits[(y * 64 + x) as usize], inside as u8, "pixel {x},{y}");
            }
        }
        assert_eq!(
            region.tiles(0).count() as u64,
            region.area(),
            "size 0 counts as 1"
        );
        assert!(PixelBounds::new(2, 0, 2, 5).is_none(), "empty");
    }

    #[test]
    fn a_region_holds_the_whole_image_pixels_for_every_sampling() {
        let material = crate::material::Material {
            diffuse: Rgba::new(1.0, 0.5, 0.0, 1.0),
            ..Default::default()
        };
        let scene = sphere_scene(material, true);
        for sampling in [
            Sampling::Single,
            Sampling::Jittered { n: 3, seed: 7 },
            Sampling::Adaptive {
                n: 3,
                threshold: 0.1,
            },
        ] {
            let settings = RenderSettings {
                width: 37,
                height: 29,
                sampling,
                tile_size: 8,
                ..RenderSettings::default()
            };
            let whole = render(&scene, &settings).unwrap().image;
            // Regions that cut tiles and the silhouette, a single pixel and the whole image.
            for (x0, y0, x1, y1) in [
                (5, 3, 30, 20),
                (0, 14, 37, 15),
                (36, 28, 37, 29),
                (0, 0, 37, 29),
            ] {
                let region = PixelBounds::new(x0, y0, x1, y1).unwrap();
                let part = render_region_with(&scene, &settings, region, &|_, _, _| {})
                    .unwrap()
                    .image;
                assert_eq!((part.width(), part.height()), (x1 - x0, y1 - y0));
                for y in y0..y1 {
                    for x in x0..x1 {
                        assert_eq!(
                            part.pixel(x - x0, y - y0),
                            whole.pixel(x, y),
                            "{sampling:?} pixel {x},{y} of {region:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn regions_and_tiles_outside_the_image_are_refused() {
        let scene = sphere_scene(crate::material::Material::default(), false);
        let settings = RenderSettings {
            width: 10,
            height: 10,
            ..RenderSettings::default()
        };
        let outside = PixelBounds::new(5, 5, 11, 10).unwrap();
        let err = render_region_with(&scene, &settings, outside, &|_, _, _| {}).unwrap_err();
        assert_eq!(err, RenderError::OutsideImage(outside));
        let inside = PixelBounds::new(0, 0, 4, 4).unwrap();
        let err = render_tiles(&scene, &settings, &[inside, outside], &|_, _, _| {}).unwrap_err();
        assert_eq!(err, RenderError::OutsideImage(outside));
        // The tiles rendered are handed over, with their place.
        let seen = std::sync::Mutex::new(Vec::new());
        render_tiles(&scene, &settings, &[inside], &|t, done, total| {
            seen.lock()
                .unwrap()
                .push((t.x, t.y, t.width, t.height, done, total));
        })
        .unwrap();
        assert_eq!(*seen.lock().unwrap(), vec![(0, 0, 4, 4, 1, 1)]);
    }

    #[test]
    fn a_transparent_background_gives_coverage_alpha_and_straight_colour() {
        let material = crate::material::Material {
            diffuse: Rgba::new(1.0, 0.5, 0.0, 1.0),
            ..Default::default()
        };
        let scene = sphere_scene(material, false);
        let settings = RenderSettings {
            width: 32,
            height: 32,
            sampling: Sampling::Grid { n: 4 },
            transparent_background: true,
            ..RenderSettings::default()
        };
        let img = render(&scene, &settings).unwrap().image;
        assert_eq!(img.pixel(0, 0), [0.0, 0.0, 1.0, 0.0], "background: alpha 0");
        assert_eq!(img.pixel(16, 16), [1.0, 0.5, 0.0, 1.0], "inside: opaque");
        // Along the silhouette: partial coverage, and the colour is the sphere's alone (the
        // blue background does not bleed in).
        let edges: Vec<[f32; 4]> = img
            .pixels()
            .iter()
            .copied()
            .filter(|p| p[3] > 0.0 && p[3] < 1.0)
            .collect();
        assert!(edges.len() > 20, "{} edge pixels", edges.len());
        for p in &edges {
            assert!((p[0] - 1.0).abs() < 1e-6 && (p[1] - 0.5).abs() < 1e-6 && p[2] < 1e-6);
        }
        // Off, the same pixels mix the background in and are opaque (the clear alpha is 1).
        let plain = render(
            &scene,
            &RenderSettings {
                transparent_background: false,
                ..settings
            },
        )
        .unwrap()
        .image;
        assert_eq!(plain.pixel(0, 0), [0.0, 0.0, 1.0, 1.0]);
        assert!(plain.pixels().iter().any(|p| p[2] > 0.0 && p[0] > 0.0));
    }

    #[test]
    fn a_reflected_background_keeps_the_surface_alpha() {
        let mirror = crate::material::Material {
            ambient: Rgba::new(0.0, 0.0, 0.0, 1.0),
            diffuse: Rgba::new(0.0, 0.0, 0.0, 1.0),
            specular: Rgba::new(0.0, 0.0, 0.0, 1.0),
            reflectivity: 1.0,
            ..Default::default()
        };
        let scene = sphere_scene(mirror, true);
        let settings = RenderSettings {
            width: 16,
            height: 16,
            transparent_background: true,
            ..RenderSettings::default()
        };
        let img = render(&scene, &settings).unwrap().image;
        let centre = img.pixel(8, 8);
        assert_eq!(centre[3], 1.0, "{centre:?}");
        assert!(
            centre[2] > 0.99 && centre[0] < 1e-6,
            "the blue background reflected"
        );
    }
}
