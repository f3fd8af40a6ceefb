//! SRT's C API: the calls of the original C SRT (`srtCreateWindow`, `srtPerspective`,
//! `srtTranslate`, `srtCreateSphere4`, `srtEndScene`, `srtPaintBuffer`, …) over
//! [`srt_api::Context`], built as `libsrt.a` and `libsrt.so` with the header `include/srt.h`.
//!
//! Every call does what the matching `Context` method does; no logic lives only here. The
//! rules of the boundary:
//! - OpenGL's error model: the first error sticks until `srtGetError` returns it, and the
//!   failing call changes nothing. Calls made before `srtCreateWindow` (there is no context yet)
//!   fail with `SRT_INVALID_OPERATION`.
//! - A null pointer, a negative count or a NaN is an error code, never a crash. No panic
//!   crosses the boundary: every entry point catches unwinding, recovers the state, and
//!   reports `SRT_OUT_OF_MEMORY` (the only way it can happen is an allocation failing).
//! - The state is one global context, guarded by a lock, usable from any thread; the window
//!   belongs to the thread that created it. A render does not hold the lock: the scene is
//!   frozen, so the lock is taken to find what to render and again to store the image, and
//!   `srtGetError` or any other call of another thread goes on meanwhile.
//! - Buffers whose size comes from the caller (the window, frame buffer, textures, polygons)
//!   are reserved without aborting: when memory cannot be had the call sets
//!   `SRT_OUT_OF_MEMORY` and the program lives on.
//!
//! The window is the `srt-window` crate's, which Rust code (such as the `srt` command line)
//! uses directly.
#![allow(non_snake_case, non_camel_case_types)]
#![warn(missing_docs)]
#![allow(clippy::unnecessary_cast)]

/// cbindgen:ignore
/// The original C SRT's names that `srt.h` lacks (declared by the headers in include/compat).
mod compat;

use srt_api::{
    block_bytes, decode_texels, ApiError, Context, FrameBuffer, PixelFormat, PixelRect, PixelType,
    PixelsMut, SuperSamplingMode, Texels, TextureUnpack,
};
use srt_core::math::{Real, Rgba, Vec3, Vec4};
use srt_core::texture::{Texture, Wrap};
use srt_window::Window;
use std::cell::RefCell;
use std::ffi::{c_char, c_int, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Mutex;

/// The scalar type of every coordinate and colour: `double`, or `float` when the library is
/// built with the `single` feature (compile C code against that library with `-DSRT_SINGLE`).
#[cfg(not(feature = "single"))]
pub type srtReal = f64;
/// The scalar type of every coordinate and colour (`float`: built with the `single` feature).
#[cfg(feature = "single")]
pub type srtReal = f32;

/// A point or vector.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct srtVector3 {
    /// x
    pub x: srtReal,
    /// y
    pub y: srtReal,
    /// z
    pub z: srtReal,
}

/// A 4×4 matrix, 16 values in column-major order (the translation is in elements 12, 13, 14).
pub type srtMatrix44 = [srtReal; 16];

/// Matrix mode: shapes and lights (GL_MODELVIEW).
pub const SRT_MODELVIEW: c_int = 0x1700;
/// Matrix mode: the camera's pose, camera to world (unlike GL, not the lens).
pub const SRT_PROJECTION: c_int = 0x1701;
/// `srtBegin`: every three vertices make a triangle.
pub const SRT_TRIANGLES: c_int = 0x0004;
/// `srtBegin`: every four vertices make a quad.
pub const SRT_QUADS: c_int = 0x0007;
/// `srtBegin`: all vertices make one polygon.
pub const SRT_POLYGON: c_int = 0x0009;
/// No error.
pub const SRT_NO_ERROR: c_int = 0;
/// An enum argument is not allowed.
pub const SRT_INVALID_ENUM: c_int = 0x0500;
/// A value is out of range, degenerate, NaN, or a null pointer.
pub const SRT_INVALID_VALUE: c_int = 0x0501;
/// The call is not allowed now (no window yet, a shape outside a scene, nesting).
pub const SRT_INVALID_OPERATION: c_int = 0x0502;
/// A push on a full matrix stack.
pub const SRT_STACK_OVERFLOW: c_int = 0x0503;
/// A pop of a stack's last matrix.
pub const SRT_STACK_UNDERFLOW: c_int = 0x0504;
/// Memory could not be had (or an internal failure was caught).
pub const SRT_OUT_OF_MEMORY: c_int = 0x0505;
/// `srtReadPixels` format: red, green, blue, alpha.
pub const SRT_RGBA: c_int = 0x1908;
/// `srtReadPixels` format: red, green, blue.
pub const SRT_RGB: c_int = 0x1907;
/// `srtReadPixels` type: one byte per channel, 0 to 255.
pub const SRT_UNSIGNED_BYTE: c_int = 0x1401;
/// `srtReadPixels` type: one `float` per channel, 0 to 1.
pub const SRT_FLOAT: c_int = 0x1406;

/// `srtTexWrap`: textures tile (the default).
pub const SRT_REPEAT: c_int = 0x2901;
/// `srtTexWrap`: the edge texels extend.
pub const SRT_CLAMP: c_int = 0x812F;

/// The global state behind the C calls.
struct State {
    ctx: Option<Context>,
    /// How `srtTexImage2D` wraps the textures it makes.
    unpack: TextureUnpack,
    /// The framebuffer (what `srtPaintBuffer` shows and `srtSaveImage` writes).
    framebuffer: FrameBuffer,
    /// An error raised while there was no context.
    orphan_error: Option<ApiError>,
}

static STATE: Mutex<State> = Mutex::new(State {
    ctx: None,
    unpack: TextureUnpack::new(),
    framebuffer: FrameBuffer::new(),
    orphan_error: None,
});

thread_local! {
    static WINDOW: RefCell<Option<Window>> = const { RefCell::new(None) };
}

impl State {
    fn record(&mut self, e: ApiError) {
        match self.ctx.as_mut() {
            Some(c) => c.record_error(e),
            None => {
                if self.orphan_error.is_none() {
                    self.orphan_error = Some(e);
                }
            }
        }
    }
}

/// Renders the ended scene into the framebuffer if it is not there yet (or `force`), holding
/// the lock only to find the job and to store the image (the render itself runs unlocked, so
/// other threads' calls are not blocked for its length). Errors are recorded.
fn draw(force: bool) -> Result<(), ApiError> {
    let job = try_with_state(|s| {
        let ctx = s.ctx.as_ref().ok_or(ApiError::InvalidOperation);
        ctx.and_then(|c| s.framebuffer.draw_job(c, force))
            .inspect_err(|&e| s.record(e))
    })?;
    let Some(job) = job else {
        return Ok(());
    };
    let rendered = catch_unwind(AssertUnwindSafe(|| {
        let render = |observer: srt_window::TileObserver| job.render(observer);
        WINDOW.with(|w| match w.borrow_mut().as_mut() {
            Some(window) if window.is_open() => {
                srt_window::render_showing(window, &|_, _, _| {}, render)
            }
            _ => render(&|_, _, _| {}),
        })
    }))
    .unwrap_or(Err(ApiError::OutOfMemory));
    try_with_state(|s| match rendered {
        Ok(out) => {
            // Kept only if the context still has this size (another thread may have resized).
            if let Some(c) = s.ctx.as_ref() {
                s.framebuffer.store(c, job, out.image);
            }
            Ok(())
        }
        Err(e) => {
            s.record(e);
            Err(e)
        }
    })
}

/// Whether the context has an ended scene (which the reading calls render first).
fn has_scene() -> bool {
    with_state(|s| s.ctx.as_ref().is_some_and(|c| c.scene().is_some()))
}

/// Runs `f` on the state with the lock held, catching any panic (reported as
/// `SRT_OUT_OF_MEMORY`) so that none crosses into C.
fn with_state<R: Default>(f: impl FnOnce(&mut State) -> R) -> R {
    try_with_state(|s| Ok(f(s))).unwrap_or_default()
}

/// [`with_state`] for results: a caught panic is `Err(OutOfMemory)`, also recorded.
fn try_with_state<R>(f: impl FnOnce(&mut State) -> Result<R, ApiError>) -> Result<R, ApiError> {
    let r = catch_unwind(AssertUnwindSafe(|| {
        let mut guard = STATE.lock().unwrap_or_else(|e| e.into_inner());
        f(&mut guard)
    }));
    r.unwrap_or_else(|_| {
        let mut guard = STATE.lock().unwrap_or_else(|e| e.into_inner());
        guard.record(ApiError::OutOfMemory);
        Err(ApiError::OutOfMemory)
    })
}

/// Runs a context call; without a context it is `SRT_INVALID_OPERATION`. Errors are recorded
/// by the context itself.
fn with_context(f: impl FnOnce(&mut Context) -> Result<(), ApiError>) {
    with_state(|s| match s.ctx.as_mut() {
        Some(c) => {
            // The context records its own errors; this records those of the argument checks
            // made here (null pointers, negative counts). Only the first one sticks.
            if let Err(e) = f(c) {
                c.record_error(e);
            }
        }
        None => s.record(ApiError::InvalidOperation),
    })
}

fn rgba(r: srtReal, g: srtReal, b: srtReal, a: srtReal) -> Rgba {
    Rgba::new(r as Real, g as Real, b as Real, a as Real)
}

fn flag(v: c_int) -> bool {
    v != 0
}

/// Reads a vector through a pointer that may be null.
///
/// # Safety
/// `p` is null or points to a valid `srtVector3`.
unsafe fn vec3(p: *const srtVector3) -> Option<Vec3> {
    // SAFETY: the caller promises `p` is null or valid; null is handled by `as_ref`.
    unsafe { p.as_ref() }.map(|v| Vec3::new(v.x as Real, v.y as Real, v.z as Real))
}

/// Reads 16 values through a pointer that may be null.
///
/// # Safety
/// `m` is null or points to 16 valid `srtReal`s.
unsafe fn mat16(m: *const srtReal) -> Option<[Real; 16]> {
    if m.is_null() {
        return None;
    }
    // SAFETY: non-null, and the caller promises 16 readable values.
    let s = unsafe { std::slice::from_raw_parts(m, 16) };
    Some(std::array::from_fn(|i| s[i] as Real))
}

// ----- window and frame ------------------------------------------------------------------

/// Creates the context (or resizes it) and opens a `width`×`height` window titled `title`
/// (which may be null). With no display, or `SRT_HEADLESS` set, the window is an off-screen
/// buffer and everything else works the same. `SRT_INVALID_VALUE` for a size ≤ 0 or over
/// 2^28 pixels; `SRT_OUT_OF_MEMORY` when the window's and frame buffer's memory (20 bytes a
/// pixel) cannot be had, and the context is left as it was.
///
/// # Safety
/// `title` is null or a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn srtCreateWindow(width: c_int, height: c_int, title: *const c_char) {
    let title = if title.is_null() {
        "SRT".to_owned()
    } else {
        // SAFETY: the caller promises a NUL-terminated string.
        unsafe { CStr::from_ptr(title) }
            .to_string_lossy()
            .into_owned()
    };
    with_state(|s| {
        if width <= 0 || height <= 0 {
            s.record(ApiError::InvalidValue);
            return;
        }
        let (w, h) = (width as u32, height as u32);
        if Context::with_size(w, h).is_err() {
            s.record(ApiError::InvalidValue);
            return;
        }
        // Room for the frame buffer a render will need (asked first: it is the larger, and
        // asking touches no memory), then the window's buffer.
        if let Err(e) = FrameBuffer::check_room(w, h) {
            s.record(e);
            return;
        }
        let Some(window) = Window::try_open(&title, w, h) else {
            s.record(ApiError::OutOfMemory);
            return;
        };
        // No display and SRT_HEADLESS are the user's choice; a display that refused the
        // window is worth a line, since the program goes on without one.
        if let Some(reason) = window.headless_reason() {
            if std::env::var_os("SRT_HEADLESS").is_none() && reason.starts_with("cannot open") {
                eprintln!("srt: srtCreateWindow: {reason}; going on headless");
            }
        }
        let made = match s.ctx.as_mut() {
            Some(c) => c.set_size(w, h),
            None => Context::with_size(w, h).map(|c| s.ctx = Some(c)),
        };
        if let Err(e) = made {
            s.record(e);
            return;
        }
        s.framebuffer.reset();
        WINDOW.with(|cell| *cell.borrow_mut() = Some(window));
    })
}

/// 1 while the window is open (0 once the user closed it or pressed Esc, and always 0 when
/// headless).
#[no_mangle]
pub extern "C" fn srtWindowOpen() -> c_int {
    with_state(|_| WINDOW.with(|w| w.borrow().as_ref().is_some_and(Window::is_open) as c_int))
}

/// Handles window events (keep calling it, or `srtWaitClose`, to keep the window responsive).
#[no_mangle]
pub extern "C" fn srtPollEvents() {
    with_state(|_| WINDOW.with(|w| w.borrow_mut().as_mut().map(Window::poll)));
}

/// Keeps the window up until the user closes it or presses Esc; returns at once when headless.
#[no_mangle]
pub extern "C" fn srtWaitClose() {
    // Not under the state lock: the wait is long and other threads may want the context.
    let _ = catch_unwind(|| WINDOW.with(|w| w.borrow_mut().as_mut().map(Window::wait_close)));
}

/// Fills the framebuffer with the clear colour.
#[no_mangle]
pub extern "C" fn srtClear() {
    with_state(|s| {
        let cleared = match s.ctx.as_ref() {
            Some(c) => s.framebuffer.clear(c),
            None => Err(ApiError::InvalidOperation),
        };
        if let Err(e) = cleared {
            s.record(e);
        }
    })
}

/// Renders the ended scene into the framebuffer (showing tiles in the window as they finish).
#[no_mangle]
pub extern "C" fn srtDrawScene() {
    let _ = draw(true);
}

/// Shows the framebuffer in the window, rendering the ended scene first if `srtDrawScene` has
/// not (so `srtEndScene(); srtPaintBuffer(); srtFlip();` and `srtEndScene(); srtDrawScene();
/// srtPaintBuffer(); srtFlip();` both render once).
#[no_mangle]
pub extern "C" fn srtPaintBuffer() {
    if has_scene() {
        let _ = draw(false);
    }
    with_state(|s| {
        match (s.framebuffer.image(), s.ctx.is_some()) {
            (Some(img), _) => WINDOW.with(|w| w.borrow_mut().as_mut().map(|w| w.set_image(img))),
            (None, true) => None,
            (None, false) => {
                s.record(ApiError::InvalidOperation);
                None
            }
        };
    })
}

/// Presents the window's buffer on screen.
#[no_mangle]
pub extern "C" fn srtFlip() {
    with_state(|s| {
        if s.ctx.is_none() {
            s.record(ApiError::InvalidOperation);
        }
        WINDOW.with(|w| w.borrow_mut().as_mut().map(Window::present));
    })
}

/// Writes the framebuffer (rendering the ended scene first if needed) to a `.png` or `.ppm`
/// (or `.pfm`) file, atomically. Returns 1 on success, 0 on failure with
/// `SRT_INVALID_VALUE` (null path, unknown extension, or the file cannot be written). The
/// path's bytes are the file's name exactly (on Unix they need not be UTF-8).
///
/// # Safety
/// `path` is null or a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn srtSaveImage(path: *const c_char) -> c_int {
    let path = if path.is_null() {
        None
    } else {
        // SAFETY: the caller promises a NUL-terminated string.
        let bytes = unsafe { CStr::from_ptr(path) }.to_bytes();
        path_from_bytes(bytes)
    };
    if path.is_some() && has_scene() && draw(false).is_err() {
        return 0;
    }
    with_state(|s| {
        let Some(path) = path else {
            s.record(ApiError::InvalidValue);
            return 0;
        };
        match s.framebuffer.save(&path) {
            Ok(()) => 1,
            Err(e) => {
                s.record(e);
                0
            }
        }
    })
}

/// A C path's bytes as a path: exactly those bytes on Unix; elsewhere it must be UTF-8 (else
/// `None`: an error, never a different name).
fn path_from_bytes(bytes: &[u8]) -> Option<std::path::PathBuf> {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        Some(std::ffi::OsStr::from_bytes(bytes).into())
    }
    #[cfg(not(unix))]
    {
        std::str::from_utf8(bytes).ok().map(Into::into)
    }
}

/// Copies a `width`×`height` block of the framebuffer whose lower-left corner is (`x`, `y`)
/// into `pixels`, as `glReadPixels` does: rows from the bottom up, `format` `SRT_RGBA` or
/// `SRT_RGB`, `type` `SRT_UNSIGNED_BYTE` or `SRT_FLOAT` (values as they are, clamped to 0..1).
/// Renders the ended scene first if needed. `SRT_INVALID_ENUM` for another format or type;
/// `SRT_INVALID_VALUE` for a null buffer, a negative size or a block outside the image.
///
/// **This call trusts the caller** that `pixels` has room for the block, as `glReadPixels`
/// does; `srtReadnPixels` takes the buffer's size and refuses a short one.
///
/// # Safety
/// `pixels` is null or has room for `width * height * channels` values of the given type.
#[no_mangle]
pub unsafe extern "C" fn srtReadPixels(
    x: c_int,
    y: c_int,
    width: c_int,
    height: c_int,
    format: c_int,
    kind: c_int,
    pixels: *mut c_void,
) {
    // SAFETY: forwarded from the caller, who promises room for the block.
    unsafe { read_pixels(x, y, width, height, format, kind, None, pixels) }
}

/// `srtReadPixels` with the size of `pixels` in bytes, as `glReadnPixels`: when the block
/// (`width * height * channels * (1 or 4)` bytes) does not fit in `bufsize`, nothing is written
/// and the error is `SRT_INVALID_OPERATION` (GL's code for it); otherwise as `srtReadPixels`.
///
/// # Safety
/// `pixels` is null or has room for `bufsize` bytes.
#[no_mangle]
pub unsafe extern "C" fn srtReadnPixels(
    x: c_int,
    y: c_int,
    width: c_int,
    height: c_int,
    format: c_int,
    kind: c_int,
    bufsize: usize,
    pixels: *mut c_void,
) {
    // SAFETY: forwarded from the caller, who promises `bufsize` bytes.
    unsafe { read_pixels(x, y, width, height, format, kind, Some(bufsize), pixels) }
}

/// Both reading calls; `bufsize` is `None` for the one that trusts the caller.
///
/// # Safety
/// `pixels` is null or has room for `bufsize` bytes (or the whole block when `None`).
#[allow(clippy::too_many_arguments)]
unsafe fn read_pixels(
    x: c_int,
    y: c_int,
    width: c_int,
    height: c_int,
    format: c_int,
    kind: c_int,
    bufsize: Option<usize>,
    pixels: *mut c_void,
) {
    let checked = with_state(|s| {
        let format = match format {
            SRT_RGBA => PixelFormat::Rgba,
            SRT_RGB => PixelFormat::Rgb,
            _ => {
                s.record(ApiError::InvalidEnum);
                return None;
            }
        };
        let kind = match kind {
            SRT_UNSIGNED_BYTE => PixelType::UnsignedByte,
            SRT_FLOAT => PixelType::Float,
            _ => {
                s.record(ApiError::InvalidEnum);
                return None;
            }
        };
        if pixels.is_null() || x < 0 || y < 0 || width < 0 || height < 0 {
            s.record(ApiError::InvalidValue);
            return None;
        }
        let needed = block_bytes(width as u32, height as u32, format, kind);
        if bufsize.is_some_and(|b| (b as u64) < needed) {
            s.record(ApiError::InvalidOperation);
            return None;
        }
        Some((format, kind))
    });
    let Some((format, kind)) = checked else {
        return;
    };
    if has_scene() && draw(false).is_err() {
        return;
    }
    with_state(|s| {
        let rect = PixelRect {
            x: x as u32,
            y: y as u32,
            width: width as u32,
            height: height as u32,
        };
        let read = s.framebuffer.block_len(rect, format).and_then(|count| {
            // SAFETY: the caller promises room for `count` values of the chosen type (checked
            // against `bufsize` above when it was given); the slice is made only for that type.
            let out = match kind {
                PixelType::UnsignedByte => PixelsMut::Bytes(unsafe {
                    std::slice::from_raw_parts_mut(pixels as *mut u8, count)
                }),
                PixelType::Float => PixelsMut::Floats(unsafe {
                    std::slice::from_raw_parts_mut(pixels as *mut f32, count)
                }),
            };
            s.framebuffer.read_pixels(rect, format, out)
        });
        if let Err(e) = read {
            s.record(e);
        }
    })
}

/// Takes the first error since the last call (`SRT_NO_ERROR` when there was none).
#[no_mangle]
pub extern "C" fn srtGetError() -> c_int {
    with_state(|s| {
        if let Some(e) = s.orphan_error.take() {
            return e.code() as c_int;
        }
        s.ctx
            .as_mut()
            .and_then(Context::get_error)
            .map_or(SRT_NO_ERROR, |e| e.code() as c_int)
    })
}

/// `sizeof(srtReal)` in the library: 8, or 4 when it was built with the `single` feature.
#[no_mangle]
pub extern "C" fn srtRealSize() -> c_int {
    std::mem::size_of::<srtReal>() as c_int
}

// ----- render state ------------------------------------------------------------------------

/// The clear colour (alpha 1).
#[no_mangle]
pub extern "C" fn srtClearColor3(r: srtReal, g: srtReal, b: srtReal) {
    with_context(|c| c.clear_color(rgba(r, g, b, 1.0)));
}

/// The clear colour with alpha.
#[no_mangle]
pub extern "C" fn srtClearColor4(r: srtReal, g: srtReal, b: srtReal, a: srtReal) {
    with_context(|c| c.clear_color(rgba(r, g, b, a)));
}

/// Lighting on (1, the default) or off (0: hits show the material's diffuse colour).
#[no_mangle]
pub extern "C" fn srtLightingEnabled(enabled: c_int) {
    with_context(|c| c.lighting_enabled(flag(enabled)));
}

/// Super sampling on (1) or off (0, the default).
#[no_mangle]
pub extern "C" fn srtSuperSamplingEnabled(enabled: c_int) {
    with_context(|c| c.super_sampling_enabled(flag(enabled)));
}

/// The super-sampling grid, `n`×`n` samples per pixel (1 to 16; 2 by default).
#[no_mangle]
pub extern "C" fn srtSuperSampling(n: c_int) {
    with_context(|c| {
        u32::try_from(n)
            .map_err(|_| ApiError::InvalidValue)
            .and_then(|n| c.super_sampling(n))
    });
}

/// Jittered super sampling from `seed` (0 goes back to the regular grid).
#[no_mangle]
pub extern "C" fn srtSuperSamplingJitter(seed: c_int) {
    let mode = if seed == 0 {
        SuperSamplingMode::Grid
    } else {
        SuperSamplingMode::Jittered {
            seed: seed as u32 as u64,
        }
    };
    with_context(|c| c.super_sampling_mode(mode));
}

/// Adaptive super sampling with a POV-Ray threshold (sum of absolute RGB differences; 0.3 is
/// POV-Ray's default); a negative threshold goes back to the regular grid.
#[no_mangle]
pub extern "C" fn srtSuperSamplingAdaptive(threshold: srtReal) {
    let mode = if threshold < 0.0 {
        SuperSamplingMode::Grid
    } else {
        SuperSamplingMode::Adaptive {
            threshold: threshold as Real,
        }
    };
    with_context(|c| c.super_sampling_mode(mode));
}

/// The recursion depth limit (primary rays are depth 1; 6 by default).
#[no_mangle]
pub extern "C" fn srtMaxDepth(depth: c_int) {
    with_context(|c| {
        u32::try_from(depth)
            .map_err(|_| ApiError::InvalidValue)
            .and_then(|d| c.max_depth(d))
    });
}

/// Rendering threads (0: one per core, the default).
#[no_mangle]
pub extern "C" fn srtThreads(n: c_int) {
    with_context(|c| {
        usize::try_from(n)
            .map_err(|_| ApiError::InvalidValue)
            .and_then(|n| c.threads(n))
    });
}

// ----- lens and matrices ---------------------------------------------------------------------

/// A perspective lens: vertical field of view in degrees, aspect, near clipping distance.
#[no_mangle]
pub extern "C" fn srtPerspective(fovy: srtReal, aspect: srtReal, near: srtReal) {
    with_context(|c| c.perspective(fovy as Real, aspect as Real, near as Real));
}

/// A `glFrustum` lens.
#[no_mangle]
pub extern "C" fn srtFrustum(
    left: srtReal,
    right: srtReal,
    bottom: srtReal,
    top: srtReal,
    near: srtReal,
    far: srtReal,
) {
    with_context(|c| {
        c.frustum(
            left as Real,
            right as Real,
            bottom as Real,
            top as Real,
            near as Real,
            far as Real,
        )
    });
}

/// A `glOrtho` lens (parallel rays).
#[no_mangle]
pub extern "C" fn srtOrtho(
    left: srtReal,
    right: srtReal,
    bottom: srtReal,
    top: srtReal,
    near: srtReal,
    far: srtReal,
) {
    with_context(|c| {
        c.ortho(
            left as Real,
            right as Real,
            bottom as Real,
            top as Real,
            near as Real,
            far as Real,
        )
    });
}

/// Sets the camera pose to look from the eye at the centre with the given up direction.
#[no_mangle]
pub extern "C" fn srtLookAt(
    eye_x: srtReal,
    eye_y: srtReal,
    eye_z: srtReal,
    center_x: srtReal,
    center_y: srtReal,
    center_z: srtReal,
    up_x: srtReal,
    up_y: srtReal,
    up_z: srtReal,
) {
    let v = |x: srtReal, y: srtReal, z: srtReal| Vec3::new(x as Real, y as Real, z as Real);
    with_context(|c| {
        c.look_at(
            v(eye_x, eye_y, eye_z),
            v(center_x, center_y, center_z),
            v(up_x, up_y, up_z),
        )
    });
}

/// Chooses the matrix stack: `SRT_MODELVIEW` or `SRT_PROJECTION` (the camera's pose).
#[no_mangle]
pub extern "C" fn srtMatrixMode(mode: c_int) {
    with_context(|c| c.matrix_mode_code(mode as u32));
}

/// Replaces the current matrix with the identity.
#[no_mangle]
pub extern "C" fn srtLoadIdentity() {
    with_context(Context::load_identity);
}

/// Replaces the current matrix with a column-major one.
///
/// # Safety
/// `m` is null or points to 16 `srtReal`s.
#[no_mangle]
pub unsafe extern "C" fn srtLoadMatrix(m: *const srtReal) {
    // SAFETY: forwarded from the caller.
    let m = unsafe { mat16(m) };
    with_context(|c| {
        m.ok_or(ApiError::InvalidValue)
            .and_then(|m| c.load_matrix(&m))
    });
}

/// Multiplies the current matrix by a column-major one (`C = C · M`).
///
/// # Safety
/// `m` is null or points to 16 `srtReal`s.
#[no_mangle]
pub unsafe extern "C" fn srtMultMatrix(m: *const srtReal) {
    // SAFETY: forwarded from the caller.
    let m = unsafe { mat16(m) };
    with_context(|c| {
        m.ok_or(ApiError::InvalidValue)
            .and_then(|m| c.mult_matrix(&m))
    });
}

/// `C = C · T(x, y, z)`.
#[no_mangle]
pub extern "C" fn srtTranslate(x: srtReal, y: srtReal, z: srtReal) {
    with_context(|c| c.translate(x as Real, y as Real, z as Real));
}

/// `C = C · R(angle in degrees, axis)`.
#[no_mangle]
pub extern "C" fn srtRotate(angle: srtReal, x: srtReal, y: srtReal, z: srtReal) {
    with_context(|c| c.rotate(angle as Real, x as Real, y as Real, z as Real));
}

/// `C = C · S(x, y, z)`.
#[no_mangle]
pub extern "C" fn srtScale(x: srtReal, y: srtReal, z: srtReal) {
    with_context(|c| c.scale(x as Real, y as Real, z as Real));
}

/// Pushes a copy of the current matrix (32 deep).
#[no_mangle]
pub extern "C" fn srtPushMatrix() {
    with_context(Context::push_matrix);
}

/// Pops the current matrix.
#[no_mangle]
pub extern "C" fn srtPopMatrix() {
    with_context(Context::pop_matrix);
}

// ----- lights ---------------------------------------------------------------------------------

/// Chooses which light (0 to 31) the light calls edit.
#[no_mangle]
pub extern "C" fn srtLightIndex(index: c_int) {
    with_context(|c| {
        usize::try_from(index)
            .map_err(|_| ApiError::InvalidValue)
            .and_then(|i| c.light_index(i))
    });
}

/// Turns light `index` on (light 0 is on at first).
#[no_mangle]
pub extern "C" fn srtEnableLight(index: c_int) {
    with_context(|c| {
        usize::try_from(index)
            .map_err(|_| ApiError::InvalidValue)
            .and_then(|i| c.enable_light(i, true))
    });
}

/// Turns light `index` off.
#[no_mangle]
pub extern "C" fn srtDisableLight(index: c_int) {
    with_context(|c| {
        usize::try_from(index)
            .map_err(|_| ApiError::InvalidValue)
            .and_then(|i| c.enable_light(i, false))
    });
}

/// The selected light's ambient intensity.
#[no_mangle]
pub extern "C" fn srtLightAmbient4(r: srtReal, g: srtReal, b: srtReal, a: srtReal) {
    with_context(|c| c.light_ambient(rgba(r, g, b, a)));
}

/// The selected light's diffuse intensity.
#[no_mangle]
pub extern "C" fn srtLightDiffuse4(r: srtReal, g: srtReal, b: srtReal, a: srtReal) {
    with_context(|c| c.light_diffuse(rgba(r, g, b, a)));
}

/// The selected light's specular intensity.
#[no_mangle]
pub extern "C" fn srtLightSpecular4(r: srtReal, g: srtReal, b: srtReal, a: srtReal) {
    with_context(|c| c.light_specular(rgba(r, g, b, a)));
}

/// The selected light's position (a point light), transformed by the current modelview.
#[no_mangle]
pub extern "C" fn srtLightPosition3(x: srtReal, y: srtReal, z: srtReal) {
    with_context(|c| c.light_position(Vec4::new(x as Real, y as Real, z as Real, 1.0)));
}

/// The selected light's homogeneous position; `w = 0` is a directional light.
#[no_mangle]
pub extern "C" fn srtLightPosition4(x: srtReal, y: srtReal, z: srtReal, w: srtReal) {
    with_context(|c| c.light_position(Vec4::new(x as Real, y as Real, z as Real, w as Real)));
}

/// The selected light's spot direction, transformed by the current modelview.
#[no_mangle]
pub extern "C" fn srtLightSpotDirection3(x: srtReal, y: srtReal, z: srtReal) {
    with_context(|c| c.spot_direction(Vec3::new(x as Real, y as Real, z as Real)));
}

/// The selected light's spot exponent (0 to 128).
#[no_mangle]
pub extern "C" fn srtLightSpotExponent(exponent: srtReal) {
    with_context(|c| c.spot_exponent(exponent as Real));
}

/// The selected light's spot cutoff in degrees (0 to 90, or 180 for none).
#[no_mangle]
pub extern "C" fn srtLightSpotCutoff(degrees: srtReal) {
    with_context(|c| c.spot_cutoff(degrees as Real));
}

/// The selected light's constant, linear and quadratic attenuation.
#[no_mangle]
pub extern "C" fn srtLightAttenuation3(constant: srtReal, linear: srtReal, quadratic: srtReal) {
    with_context(|c| c.attenuation(constant as Real, linear as Real, quadratic as Real));
}

/// The scene ambient (0 by default; GL's is 0.2).
#[no_mangle]
pub extern "C" fn srtLightModelAmbient4(r: srtReal, g: srtReal, b: srtReal, a: srtReal) {
    with_context(|c| c.light_model_ambient(rgba(r, g, b, a)));
}

// ----- material ---------------------------------------------------------------------------------

/// Material ambient reflectance.
#[no_mangle]
pub extern "C" fn srtMatAmbient4(r: srtReal, g: srtReal, b: srtReal, a: srtReal) {
    with_context(|c| c.mat_ambient(rgba(r, g, b, a)));
}

/// Material diffuse reflectance (its alpha is the pixel's).
#[no_mangle]
pub extern "C" fn srtMatDiffuse4(r: srtReal, g: srtReal, b: srtReal, a: srtReal) {
    with_context(|c| c.mat_diffuse(rgba(r, g, b, a)));
}

/// Material specular reflectance.
#[no_mangle]
pub extern "C" fn srtMatSpecular4(r: srtReal, g: srtReal, b: srtReal, a: srtReal) {
    with_context(|c| c.mat_specular(rgba(r, g, b, a)));
}

/// Material emission.
#[no_mangle]
pub extern "C" fn srtMatEmission4(r: srtReal, g: srtReal, b: srtReal, a: srtReal) {
    with_context(|c| c.mat_emission(rgba(r, g, b, a)));
}

/// Material shininess (0 to 128, OpenGL's range; `srtMatSpecularExponent` has no upper limit).
#[no_mangle]
pub extern "C" fn srtMatShininess(shininess: srtReal) {
    with_context(|c| c.mat_shininess(shininess as Real));
}

/// Weight of the reflected ray.
#[no_mangle]
pub extern "C" fn srtMatReflectivity(reflectivity: srtReal) {
    with_context(|c| c.mat_reflectivity(reflectivity as Real));
}

/// Weight of the refracted ray.
#[no_mangle]
pub extern "C" fn srtMatTransmission(transmission: srtReal) {
    with_context(|c| c.mat_transmission(transmission as Real));
}

/// Index of refraction.
#[no_mangle]
pub extern "C" fn srtMatRefraction(index: srtReal) {
    with_context(|c| c.mat_refraction(index as Real));
}

/// `srtMatSpecularModel`: OpenGL's Blinn–Phong highlight, `(N·H)^shininess` (the default).
pub const SRT_BLINN_PHONG: c_int = 0x1D10;
/// `srtMatSpecularModel`: Phong's own highlight, `(R·V)^shininess`, with `R` the light
/// direction mirrored about the normal (POV-Ray's `phong`, NFF's Shine).
pub const SRT_PHONG: c_int = 0x1D11;

/// Which highlight the current material has: `SRT_BLINN_PHONG` (the default, OpenGL's) or
/// `SRT_PHONG`; `SRT_INVALID_ENUM` for anything else. A program ported from the original SRT
/// gets Blinn–Phong highlights (the original's specular term was neither model); the original's
/// promise of "Phong illumination" is `srtMatSpecularModel(SRT_PHONG)`. For one exponent Phong's
/// highlight is tighter: Blinn–Phong needs about four times the exponent to match it.
#[no_mangle]
pub extern "C" fn srtMatSpecularModel(model: c_int) {
    use srt_core::material::SpecularModel;
    with_context(|c| match model {
        SRT_BLINN_PHONG => c.mat_specular_model(SpecularModel::BlinnPhong),
        SRT_PHONG => c.mat_specular_model(SpecularModel::Phong),
        _ => Err(ApiError::InvalidEnum),
    });
}

/// The specular exponent without `srtMatShininess`'s limit of 128 (any value ≥ 0), for Phong
/// highlights and for scenes that ask for more.
#[no_mangle]
pub extern "C" fn srtMatSpecularExponent(exponent: srtReal) {
    with_context(|c| c.mat_specular_exponent(exponent as Real));
}

/// The filter colour of transmitted light (each channel ≥ 0; white by default): the refracted
/// ray is weighted by transmission × filter, and shadow rays through the surface are multiplied
/// by it at each crossing (coloured glass; MTL's `Tf`, POV-Ray's `filter`).
#[no_mangle]
pub extern "C" fn srtMatFilter3(r: srtReal, g: srtReal, b: srtReal) {
    with_context(|c| c.mat_filter(Vec3::new(r as Real, g as Real, b as Real)));
}

// ----- scenes and shapes ----------------------------------------------------------------------------

/// Starts a scene.
#[no_mangle]
pub extern "C" fn srtBeginScene() {
    with_context(Context::begin_scene);
}

/// Ends the scene and builds its acceleration structure; the next `srtDrawScene`,
/// `srtPaintBuffer` or `srtSaveImage` renders it.
#[no_mangle]
pub extern "C" fn srtEndScene() {
    with_context(|c| c.end_scene().map(|_| ()));
}

/// A sphere.
///
/// # Safety
/// `center` is null or points to a valid `srtVector3`.
#[no_mangle]
pub unsafe extern "C" fn srtCreateSphere(center: *const srtVector3, radius: srtReal) {
    // SAFETY: forwarded from the caller.
    let center = unsafe { vec3(center) };
    with_context(|c| {
        center
            .ok_or(ApiError::InvalidValue)
            .and_then(|p| c.create_sphere(p, radius as Real))
    });
}

/// A sphere from its centre's coordinates and radius.
#[no_mangle]
pub extern "C" fn srtCreateSphere4(x: srtReal, y: srtReal, z: srtReal, radius: srtReal) {
    with_context(|c| c.create_sphere(Vec3::new(x as Real, y as Real, z as Real), radius as Real));
}

/// A planar polygon of `count` ≥ 3 vertices (convex or concave, counter-clockwise front).
///
/// # Safety
/// `vertices` is null or points to `count` valid `srtVector3`s.
#[no_mangle]
pub unsafe extern "C" fn srtCreatePolygon(vertices: *const srtVector3, count: c_int) {
    let points = if vertices.is_null() || count < 0 {
        None
    } else {
        // SAFETY: non-null, and the caller promises `count` readable vertices.
        let s = unsafe { std::slice::from_raw_parts(vertices, count as usize) };
        let mut points = Vec::new();
        Some(points.try_reserve_exact(s.len()).map(|_| {
            points.extend(
                s.iter()
                    .map(|v| Vec3::new(v.x as Real, v.y as Real, v.z as Real)),
            );
            points
        }))
    };
    with_context(|c| match points {
        None => Err(ApiError::InvalidValue),
        Some(Err(_)) => Err(ApiError::OutOfMemory),
        Some(Ok(p)) => c.create_polygon(&p),
    });
}

/// A box with a centre and half extents, turned about its centre by `orientation` (16
/// column-major values, or null for none), placed by the modelview.
///
/// # Safety
/// `center` and `half_size` are null or valid; `orientation` is null or points to 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtCreateBox(
    center: *const srtVector3,
    half_size: *const srtVector3,
    orientation: *const srtReal,
) {
    // SAFETY: forwarded from the caller.
    let (c0, h0, o) = unsafe { (vec3(center), vec3(half_size), mat16(orientation)) };
    with_context(|c| match (c0, h0) {
        (Some(p), Some(h)) => c.create_box(p, h, o.as_ref()),
        _ => Err(ApiError::InvalidValue),
    });
}

/// Starts a primitive: `SRT_TRIANGLES`, `SRT_QUADS` or `SRT_POLYGON`.
#[no_mangle]
pub extern "C" fn srtBegin(primitive: c_int) {
    with_context(|c| c.begin_code(primitive as u32));
}

/// Adds a vertex.
#[no_mangle]
pub extern "C" fn srtVertex3(x: srtReal, y: srtReal, z: srtReal) {
    with_context(|c| c.vertex3(x as Real, y as Real, z as Real));
}

/// Sets the current normal (vertices after it are smooth shaded).
#[no_mangle]
pub extern "C" fn srtNormal3(x: srtReal, y: srtReal, z: srtReal) {
    with_context(|c| c.normal3(x as Real, y as Real, z as Real));
}

/// Sets the current texture coordinates.
#[no_mangle]
pub extern "C" fn srtTexCoord2(s: srtReal, t: srtReal) {
    with_context(|c| c.tex_coord2(s as Real, t as Real));
}

/// Ends the primitive and creates its shapes.
#[no_mangle]
pub extern "C" fn srtEnd() {
    with_context(Context::end);
}

// ----- textures -------------------------------------------------------------------------------

/// How the next `srtTexImage2D` textures wrap: `SRT_REPEAT` (the default) or `SRT_CLAMP`.
#[no_mangle]
pub extern "C" fn srtTexWrap(mode: c_int) {
    with_state(|s| match mode {
        SRT_REPEAT => s.unpack.set_wrap(Wrap::Repeat),
        SRT_CLAMP => s.unpack.set_wrap(Wrap::Clamp),
        _ => s.record(ApiError::InvalidEnum),
    })
}

/// Makes an image texture from `width`×`height` texels, rows from the bottom (t = 0) up, as
/// `glTexImage2D`: `format` `SRT_RGBA` or `SRT_RGB`, `type` `SRT_UNSIGNED_BYTE` (0..255) or
/// `SRT_FLOAT`. Returns its id (1 or more) for `srtBindTexture`, or 0 on error
/// (`SRT_INVALID_ENUM` for a bad format or type, `SRT_INVALID_VALUE` for a null pointer, a
/// size ≤ 0 or over 2^28 texels, or a NaN; `SRT_OUT_OF_MEMORY` when its 16 bytes a texel
/// cannot be had).
///
/// # Safety
/// `pixels` is null or holds `width * height * channels` values of the given type.
#[no_mangle]
pub unsafe extern "C" fn srtTexImage2D(
    width: c_int,
    height: c_int,
    format: c_int,
    kind: c_int,
    pixels: *const c_void,
) -> c_int {
    let format = match format {
        SRT_RGBA => Some(PixelFormat::Rgba),
        SRT_RGB => Some(PixelFormat::Rgb),
        _ => None,
    };
    let read = match format {
        None => Err(ApiError::InvalidEnum),
        Some(_) if kind != SRT_UNSIGNED_BYTE && kind != SRT_FLOAT => Err(ApiError::InvalidEnum),
        Some(_)
            if pixels.is_null()
                || width <= 0
                || height <= 0
                || (width as u64 * height as u64) > srt_api::core::render::MAX_PIXELS =>
        {
            Err(ApiError::InvalidValue)
        }
        Some(format) => {
            let count = width as usize * height as usize * format.channels();
            let texels = if kind == SRT_UNSIGNED_BYTE {
                // SAFETY: the caller promises `count` bytes.
                Texels::Bytes(unsafe { std::slice::from_raw_parts(pixels as *const u8, count) })
            } else {
                // SAFETY: the caller promises `count` floats.
                Texels::Floats(unsafe { std::slice::from_raw_parts(pixels as *const f32, count) })
            };
            decode_texels(format, texels)
        }
    };
    with_state(|s| {
        let unpack = s.unpack;
        let Some(ctx) = s.ctx.as_mut() else {
            s.record(ApiError::InvalidOperation);
            return 0;
        };
        // The texels go into the texture as they are (no second copy).
        let made = read.and_then(|texels| unpack.image(width as u32, height as u32, texels));
        match made.and_then(|t| ctx.create_texture(t)) {
            Ok(id) => id as c_int + 1,
            Err(e) => {
                ctx.record_error(e);
                0
            }
        }
    })
}

/// Makes a checker texture of two colours with `squares` squares per unit of texture
/// coordinate; returns its id, or 0 on error.
#[no_mangle]
pub extern "C" fn srtCheckerTexture(
    r0: srtReal,
    g0: srtReal,
    b0: srtReal,
    r1: srtReal,
    g1: srtReal,
    b1: srtReal,
    squares: srtReal,
) -> c_int {
    let t = Texture::checker(
        rgba(r0, g0, b0, 1.0),
        rgba(r1, g1, b1, 1.0),
        squares as Real,
    );
    with_state(|s| {
        let Some(ctx) = s.ctx.as_mut() else {
            s.record(ApiError::InvalidOperation);
            return 0;
        };
        match t
            .ok_or(ApiError::InvalidValue)
            .and_then(|t| ctx.create_texture(t))
        {
            Ok(id) => id as c_int + 1,
            Err(e) => {
                ctx.record_error(e);
                0
            }
        }
    })
}

/// Makes texture `id` modulate the current material's ambient and diffuse colours (GL's
/// MODULATE); 0 unbinds. `SRT_INVALID_VALUE` for an id not made.
#[no_mangle]
pub extern "C" fn srtBindTexture(id: c_int) {
    with_context(|c| match id {
        0 => c.bind_texture(None),
        i if i > 0 => c.bind_texture(Some(i as u32 - 1)),
        _ => Err(ApiError::InvalidValue),
    });
}
