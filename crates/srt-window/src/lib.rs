//! The window that shows an image as it renders (minifb over X11, loaded at run time).
//!
//! [`Window::open`] makes a real window when a display is there and `SRT_HEADLESS` is not set;
//! otherwise it is headless: an off-screen buffer of the same size, so the same program still
//! runs (and saves images) on a server. [`render_into`] renders a context's scene while the
//! window shows each tile as it finishes. Esc or the close button closes the window.
//! Used by the `srt` command line and by the C API (`srtCreateWindow`).
//!
//! ```no_run
//! use srt_window::{render_into, Window};
//! let mut ctx = srt_api::Context::with_size(320, 240).unwrap();
//! srt_api::demo::original_demo(&mut ctx).unwrap();
//! let mut window = Window::open("demo", 320, 240);
//! let out = render_into(&mut window, &mut ctx).unwrap();
//! window.wait_close();
//! ```

#![warn(missing_docs)]

use srt_api::{ApiResult, Context};
use srt_core::image::{quantize, Image};
use srt_core::render::{RenderOutput, Tile};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Duration;

/// A window, or its headless stand-in.
pub struct Window {
    handle: Option<minifb::Window>,
    buffer: Vec<u32>,
    width: usize,
    height: usize,
    why_headless: Option<String>,
}

impl std::fmt::Debug for Window {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Window")
            .field("width", &self.width)
            .field("height", &self.height)
            .field("headless", &self.why_headless)
            .finish()
    }
}

/// 0RGB, as minifb wants it, from a linear pixel shown as it is.
#[inline]
fn pack(p: [f32; 4]) -> u32 {
    (u32::from(quantize(p[0])) << 16) | (u32::from(quantize(p[1])) << 8) | u32::from(quantize(p[2]))
}

impl Window {
    /// Opens a window of `width`×`height` titled `title`, or a headless buffer when there is no
    /// display, `SRT_HEADLESS` is set, or the window cannot be made. When even the buffer's
    /// memory cannot be had, the window is headless with no buffer (the render that follows
    /// reports the memory it lacks).
    pub fn open(title: &str, width: u32, height: u32) -> Window {
        Self::try_open(title, width, height).unwrap_or_else(|| Window {
            handle: None,
            buffer: Vec::new(),
            width: 0,
            height: 0,
            why_headless: Some(format!(
                "out of memory for a {width}x{height} window buffer"
            )),
        })
    }

    /// [`Window::open`], or `None` when the window's buffer (4 bytes a pixel) cannot be had.
    pub fn try_open(title: &str, width: u32, height: u32) -> Option<Window> {
        let (w, h) = (width as usize, height as usize);
        let mut buffer = Vec::new();
        buffer.try_reserve_exact(w.checked_mul(h)?).ok()?;
        buffer.resize(w * h, 0);
        let mut window = Window {
            handle: None,
            buffer,
            width: w,
            height: h,
            why_headless: None,
        };
        if std::env::var_os("SRT_HEADLESS").is_some() {
            window.why_headless = Some("SRT_HEADLESS is set".into());
        } else if std::env::var_os("DISPLAY").is_none()
            && std::env::var_os("WAYLAND_DISPLAY").is_none()
        {
            window.why_headless = Some("no display (DISPLAY is not set)".into());
        } else {
            match minifb::Window::new(title, w, h, minifb::WindowOptions::default()) {
                Ok(mut handle) => {
                    handle.set_target_fps(60);
                    window.handle = Some(handle);
                    window.present();
                }
                Err(e) => window.why_headless = Some(format!("cannot open a window: {e}")),
            }
        }
        Some(window)
    }

    /// Why the window is headless, or `None` for a real window.
    pub fn headless_reason(&self) -> Option<&str> {
        self.why_headless.as_deref()
    }

    /// The size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.width as u32, self.height as u32)
    }

    /// True while a real window is open (false once the user closed it, pressed Esc, or for a
    /// headless one).
    pub fn is_open(&self) -> bool {
        self.handle
            .as_ref()
            .is_some_and(|h| h.is_open() && !h.is_key_down(minifb::Key::Escape))
    }

    /// Copies a whole image into the window's buffer (shown at the next `present`). An image of
    /// another size is drawn from the top-left corner and clipped.
    pub fn set_image(&mut self, image: &Image) {
        let (w, h) = (
            self.width.min(image.width() as usize),
            self.height.min(image.height() as usize),
        );
        for y in 0..h {
            for x in 0..w {
                self.buffer[y * self.width + x] = pack(image.pixel(x as u32, y as u32));
            }
        }
    }

    /// Shows the buffer and handles input.
    pub fn present(&mut self) {
        if let Some(h) = self.handle.as_mut() {
            if let Err(e) = h.update_with_buffer(&self.buffer, self.width, self.height) {
                eprintln!("srt: the window went away ({e}); going on without it");
                self.handle = None;
                self.why_headless = Some(format!("the window went away: {e}"));
            }
        }
    }

    /// Handles input without redrawing much (minifb redraws the last buffer).
    pub fn poll(&mut self) {
        self.present();
    }

    /// Keeps the window up until the user closes it (returns at once when headless).
    pub fn wait_close(&mut self) {
        while self.is_open() {
            self.present();
            std::thread::sleep(Duration::from_millis(15));
        }
    }

    /// Closes the window (it becomes headless).
    pub fn close(&mut self) {
        self.handle = None;
        self.why_headless = Some("closed".into());
    }
}

fn copy_tile(buffer: &mut [u32], width: usize, tile: &Tile) {
    for row in 0..tile.height as usize {
        for col in 0..tile.width as usize {
            let p = tile.pixels[row * tile.width as usize + col];
            buffer[(tile.y as usize + row) * width + tile.x as usize + col] = pack(p);
        }
    }
}

/// Renders `ctx`'s scene, showing each tile in `window` as soon as it is done, and the whole
/// image at the end. Headless, it just renders.
///
/// # Errors
///
/// As [`Context::render_with`]: `InvalidOperation` while a scene is being built, between
/// `begin` and `end` or when no scene was ended; `InvalidValue` when the renderer refuses the
/// size or the camera; `OutOfMemory` when memory or worker threads cannot be had. On error
/// the window shows what it showed, with the tiles that finished before the error.
pub fn render_into(window: &mut Window, ctx: &mut Context) -> ApiResult<RenderOutput> {
    render_into_with(window, ctx, &|_, _, _| {})
}

/// [`render_into`], also calling `on_tile(tile, done, total)` for each finished tile.
///
/// # Errors
///
/// As [`render_into`].
pub fn render_into_with(
    window: &mut Window,
    ctx: &mut Context,
    on_tile: &(dyn Fn(&Tile, usize, usize) + Sync),
) -> ApiResult<RenderOutput> {
    render_showing(window, on_tile, |observer| ctx.render_with(observer))
}

/// A tile observer, as the renderer takes it.
pub type TileObserver<'a> = &'a (dyn Fn(&Tile, usize, usize) + Sync);

/// Runs `render` (which must pass each finished tile to the observer it is given) while
/// `window` shows the tiles as they come, then shows the whole image. Headless, it just
/// renders. For renders that are not a context's (the C API renders a frozen scene without
/// holding its lock).
///
/// # Errors
///
/// The error `render` returns. The window then shows what it showed before, with any tiles
/// that finished before the error (headless, nothing changes).
///
/// # Panics
///
/// When `render` panics: the panic goes on on the caller's thread, once the window has its
/// buffer back.
pub fn render_showing(
    window: &mut Window,
    on_tile: TileObserver,
    render: impl FnOnce(TileObserver) -> ApiResult<RenderOutput> + Send,
) -> ApiResult<RenderOutput> {
    if window.handle.is_none() {
        let out = render(on_tile)?;
        window.set_image(&out.image);
        return Ok(out);
    }
    let (w, h) = (window.width, window.height);
    let shared = Mutex::new(std::mem::take(&mut window.buffer));
    let done = AtomicBool::new(false);
    let result = std::thread::scope(|s| {
        let worker = s.spawn(|| {
            let out = render(&|tile: &Tile, done, total| {
                on_tile(tile, done, total);
                if tile.x as usize + tile.width as usize <= w
                    && tile.y as usize + tile.height as usize <= h
                {
                    let mut buf = shared.lock().unwrap_or_else(|e| e.into_inner());
                    copy_tile(&mut buf, w, tile);
                }
            });
            done.store(true, Ordering::Release);
            out
        });
        // The window lives on this thread: redraw while the worker renders.
        while !done.load(Ordering::Acquire) {
            {
                let buf = shared.lock().unwrap_or_else(|e| e.into_inner());
                if let Some(handle) = window.handle.as_mut() {
                    let _ = handle.update_with_buffer(&buf, w, h);
                }
            }
            std::thread::sleep(Duration::from_millis(30));
        }
        worker.join()
    });
    window.buffer = shared.into_inner().unwrap_or_else(|e| e.into_inner());
    let out = match result {
        Ok(r) => r?,
        Err(panic) => std::panic::resume_unwind(panic),
    };
    window.set_image(&out.image);
    window.present();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn headless(width: usize, height: usize) -> Window {
        Window {
            handle: None,
            buffer: vec![0; width * height],
            width,
            height,
            why_headless: Some("test".into()),
        }
    }

    #[test]
    fn pixels_pack_as_0rgb_bytes_clamped() {
        assert_eq!(pack([1.0, 0.5, 0.0, 0.25]), 0x00FF_8000);
        assert_eq!(pack([2.0, -1.0, 0.2, 1.0]), 0x00FF_0033);
    }

    #[test]
    fn a_tile_lands_at_its_place_in_the_buffer() {
        let mut w = headless(4, 3);
        let tile = Tile {
            x: 1,
            y: 1,
            width: 2,
            height: 2,
            pixels: vec![[1.0, 0.0, 0.0, 1.0]; 4],
            rays: Default::default(),
        };
        copy_tile(&mut w.buffer, w.width, &tile);
        let red: Vec<usize> = (0..12).filter(|&i| w.buffer[i] == 0xFF_0000).collect();
        assert_eq!(red, vec![5, 6, 9, 10]);
        assert_eq!(w.buffer.iter().filter(|&&p| p != 0).count(), 4);
    }

    #[test]
    fn an_image_of_another_size_is_clipped_at_the_top_left() {
        let mut w = headless(2, 2);
        let mut img = Image::new(3, 1, [0.0, 0.0, 1.0, 1.0]);
        img.set_pixel(1, 0, [0.0, 1.0, 0.0, 1.0]);
        w.set_image(&img);
        assert_eq!(w.buffer, vec![0x0000FF, 0x00FF00, 0, 0]);
    }

    #[test]
    fn headless_it_renders_and_keeps_the_image() {
        let mut ctx = Context::with_size(16, 12).unwrap();
        crate_demo(&mut ctx);
        let mut w = headless(16, 12);
        let tiles = std::sync::atomic::AtomicUsize::new(0);
        let out = render_into_with(&mut w, &mut ctx, &|_, _, _| {
            tiles.fetch_add(1, Ordering::Relaxed);
        })
        .unwrap();
        assert!(
            tiles.load(Ordering::Relaxed) > 0,
            "the observer saw the tiles"
        );
        assert!(!w.is_open());
        let expect: Vec<u32> = out.image.pixels().iter().map(|&p| pack(p)).collect();
        assert_eq!(w.buffer, expect);
        assert!(
            w.buffer.iter().any(|&p| p != w.buffer[0]),
            "not one flat colour"
        );
    }

    fn crate_demo(ctx: &mut Context) {
        srt_api::demo::original_demo(ctx).unwrap();
    }
}
