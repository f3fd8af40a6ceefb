//! Renders that are more than one whole image in one go: a `--region`, a `--tile` part, a
//! render kept in a `--checkpoint`, or one that writes `--write-partial` images. The image's
//! rectangles are cut into the renderer's tiles; tiles a checkpoint already holds are taken
//! from it, the others rendered, recorded and put in place as they finish.

use crate::checkpoint::Checkpoint;
use srt_core::image::Image;
use srt_core::render::{render_tiles, PixelBounds, RayCounts, RenderSettings, Tile};
use srt_core::scene::Scene;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The pixels of some rectangles of an image, each rectangle's rows from the top, in order.
#[derive(Clone, Debug)]
pub struct Canvas {
    rects: Vec<PixelBounds>,
    /// Where each rectangle's pixels start in `pixels`.
    starts: Vec<usize>,
    pixels: Vec<[f32; 4]>,
}

impl Canvas {
    /// Black, transparent rectangles; `None` when their pixels cannot be had.
    pub fn new(rects: &[PixelBounds]) -> Option<Self> {
        let mut starts = Vec::with_capacity(rects.len());
        let mut total = 0usize;
        for r in rects {
            starts.push(total);
            total = total.checked_add(usize::try_from(r.area()).ok()?)?;
        }
        let mut pixels = Vec::new();
        pixels.try_reserve_exact(total).ok()?;
        pixels.resize(total, [0.0; 4]);
        Some(Self {
            rects: rects.to_vec(),
            starts,
            pixels,
        })
    }

    /// Copies a tile's pixels to their place; a tile outside every rectangle is ignored.
    pub fn put(&mut self, tile: &Tile, pixels: &[[f32; 4]]) {
        let Some(bounds) =
            PixelBounds::new(tile.x, tile.y, tile.x + tile.width, tile.y + tile.height)
        else {
            return;
        };
        let Some(i) = self
            .rects
            .iter()
            .position(|r| r.intersection(&bounds) == Some(bounds))
        else {
            return;
        };
        let r = self.rects[i];
        for row in 0..tile.height {
            let from = (row * tile.width) as usize;
            let to =
                self.starts[i] + ((tile.y + row - r.y0()) * r.width() + tile.x - r.x0()) as usize;
            self.pixels[to..to + tile.width as usize]
                .copy_from_slice(&pixels[from..from + tile.width as usize]);
        }
    }

    /// The pixels, rectangle after rectangle.
    pub fn into_pixels(self) -> Vec<[f32; 4]> {
        self.pixels
    }

    /// The first rectangle as an image of its size (the whole canvas when it has one);
    /// `None` for a canvas of no rectangles or when the image's memory cannot be had.
    pub fn first_image(&self) -> Option<Image> {
        let r = self.rects.first()?;
        let mut image = Image::try_new(r.width(), r.height(), [0.0; 4])?;
        let n = r.area() as usize;
        image.pixels_mut().copy_from_slice(&self.pixels[..n]);
        Some(image)
    }
}

/// Writes the image so far (`--write-partial`): the first rectangle, or `None` when its
/// memory could not be had.
pub type PartialWriter<'a> = &'a (dyn Fn(Option<Image>) + Sync);

/// What a tiled render does besides rendering.
pub struct Extras<'a> {
    /// The checkpoint to take finished tiles from and record new ones in.
    pub checkpoint: Option<&'a Checkpoint>,
    /// Called with the image so far every `interval` (`--write-partial`).
    pub partial: Option<(Duration, PartialWriter<'a>)>,
    /// Called as each tile finishes (or is taken from the checkpoint): `(tile, done, total)`.
    pub on_tile: &'a (dyn Fn(&Tile, usize, usize) + Sync),
}

/// What a tiled render produced.
pub struct Rendered {
    /// The rectangles' pixels.
    pub canvas: Canvas,
    /// Rays traced by this run (tiles from the checkpoint traced none).
    pub rays: RayCounts,
    /// The first failure to record a tile in the checkpoint (the render went on).
    pub checkpoint_error: Option<String>,
}

/// Renders the rectangles `rects` of the `settings` image (they must not overlap).
///
/// # Errors
///
/// The renderer's error (`BadSize`, `OutsideImage`, `SingularCamera`, `OutOfMemory`,
/// `Threads`), or `OutOfMemory` when the canvas cannot be had.
pub fn render(
    scene: &Scene,
    settings: &RenderSettings,
    rects: &[PixelBounds],
    extras: Extras,
) -> Result<Rendered, srt_core::render::RenderError> {
    let oom = || {
        srt_core::render::RenderError::OutOfMemory(
            rects.iter().map(PixelBounds::area).sum::<u64>() * 16,
        )
    };
    let canvas = Mutex::new(Canvas::new(rects).ok_or_else(oom)?);
    let wanted: Vec<PixelBounds> = rects
        .iter()
        .flat_map(|r| r.tiles(settings.tile_size))
        .collect();
    let total = wanted.len();
    let mut todo = Vec::new();
    let mut resumed = 0;
    for t in wanted {
        match extras.checkpoint.and_then(|c| c.done.get(&t)) {
            Some(pixels) => {
                let tile = Tile {
                    x: t.x0(),
                    y: t.y0(),
                    width: t.width(),
                    height: t.height(),
                    pixels: Vec::new(),
                    rays: RayCounts::default(),
                };
                resumed += 1;
                lock(&canvas).put(&tile, pixels);
                (extras.on_tile)(&tile, resumed, total);
            }
            None => todo.push(t),
        }
    }
    let checkpoint_error = Mutex::new(None);
    let last_partial = Mutex::new(Instant::now());
    let rays = render_tiles(scene, settings, &todo, &|tile, done, _| {
        if let Some(cp) = extras.checkpoint {
            if let Err(e) = cp.record(tile) {
                lock(&checkpoint_error)
                    .get_or_insert_with(|| format!("{}: {e}", cp.path().display()));
            }
        }
        lock(&canvas).put(tile, &tile.pixels);
        (extras.on_tile)(tile, resumed + done, total);
        if let Some((interval, write)) = extras.partial {
            // One writer at a time; the others go on rendering.
            if let Ok(mut last) = last_partial.try_lock() {
                if last.elapsed() >= interval {
                    let snapshot = lock(&canvas).first_image();
                    write(snapshot);
                    *last = Instant::now();
                }
            }
        }
    })?;
    Ok(Rendered {
        canvas: canvas.into_inner().unwrap_or_else(|e| e.into_inner()),
        rays,
        checkpoint_error: checkpoint_error
            .into_inner()
            .unwrap_or_else(|e| e.into_inner()),
    })
}

/// A lock that a panicked holder does not poison for the others.
fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}
