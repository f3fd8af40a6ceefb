//! The original's state calls that `srt.h` lacks or declares differently: the pointer forms,
//! `srtRecursiveDepth`, `srtMatReset`, the float-vector shape calls, `srtMatrixMode` with 0
//! and 1, the colour buffer behind `srtPutPixel` / `srtGetPixel`, and the SDL event shim.

use super::assertion_failed;
use crate::{srtReal, srtVector3, with_context, with_state, State};
use crate::{SRT_MODELVIEW, SRT_PROJECTION};
use srt_api::original::{Color, ColorBuffer, Vector3};
use srt_api::ApiError;
use srt_core::material::Material;
use std::ffi::{c_char, c_int};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

// ----- pointer forms ------------------------------------------------------------------------

/// `srtClearColor`: `srtClearColor4` of the colour's r, g, b, a (not clamped, like
/// `srtClearColor4` in `srt.h`; the original clamped).
///
/// # Safety
/// `color` is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtClearColor(color: *const Color) {
    // SAFETY: the caller promises null or valid.
    match unsafe { color.as_ref() } {
        Some(c) => crate::srtClearColor4(c.r, c.g, c.b, c.a),
        None => with_state(|s| s.record(ApiError::InvalidValue)),
    }
}

/// `srtLightAmbient`: `srtLightAmbient4` of the colour's r, g, b, a (the original copied
/// alpha into blue).
///
/// # Safety
/// `color` is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtLightAmbient(color: *const Color) {
    // SAFETY: the caller promises null or valid.
    match unsafe { color.as_ref() } {
        Some(c) => crate::srtLightAmbient4(c.r, c.g, c.b, c.a),
        None => with_state(|s| s.record(ApiError::InvalidValue)),
    }
}

/// `srtLightPosition`: `srtLightPosition3` of the vector's components (transformed by the
/// current modelview, as in `srt.h`).
///
/// # Safety
/// `position` is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtLightPosition(position: *const Vector3) {
    // SAFETY: the caller promises null or valid.
    match unsafe { position.as_ref() } {
        Some(p) => crate::srtLightPosition3(p.x as srtReal, p.y as srtReal, p.z as srtReal),
        None => with_state(|s| s.record(ApiError::InvalidValue)),
    }
}

// ----- scene state --------------------------------------------------------------------------

/// `srtRecursiveDepth`: `srtMaxDepth`. As its message says, it calls the assertion hook when
/// a scene is begun (the original's check was inverted) and for a depth ≤ 0; the depth is
/// set regardless, within `srtMaxDepth`'s 1–64 (outside it, `SRT_INVALID_VALUE`).
#[no_mangle]
pub extern "C" fn srtRecursiveDepth(depth: c_int) {
    if depth <= 0 {
        assertion_failed(
            c"depth > 0",
            c"srtScene.h",
            c"The recursive depth must be at least 1",
        );
    }
    if with_state(|s| s.ctx.as_ref().is_some_and(|c| c.in_scene())) {
        assertion_failed(
            c"SRT_SCENE_STATE != SRT_BEGUN_STATE",
            c"srtScene.h",
            c"The recursive depth can only be set before beginning the scene",
        );
    }
    crate::srtMaxDepth(depth);
}

/// `srtMatReset`: the current material goes back to the default (GL's: ambient 0.2, diffuse
/// 0.8, no specular, emission, reflection or transmission, index 1, no texture).
#[no_mangle]
pub extern "C" fn srtMatReset() {
    with_context(|c| c.set_material(Material::default()));
}

/// `srtMatrixMode` of the compatibility headers: the original's 0 (`SRT_MODELVIEW`) and 1
/// (`SRT_PROJECTION`), and `srt.h`'s codes. Another value calls the assertion hook and is
/// `SRT_INVALID_ENUM` (the mode is unchanged).
#[no_mangle]
pub extern "C" fn srtCompat_MatrixMode(mode: c_int) {
    let code = match mode {
        0 => SRT_MODELVIEW,
        1 => SRT_PROJECTION,
        m => {
            if m != SRT_MODELVIEW && m != SRT_PROJECTION {
                assertion_failed(
                    c"mode == SRT_MODELVIEW || mode == SRT_PROJECTION",
                    c"srtScene.h",
                    c"Invalid matrix mode",
                );
            }
            m
        }
    };
    crate::srtMatrixMode(code);
}

fn native(v: &Vector3) -> srtVector3 {
    srtVector3 {
        x: v.x as srtReal,
        y: v.y as srtReal,
        z: v.z as srtReal,
    }
}

/// `srtCreateSphere` with the original's float vector.
///
/// # Safety
/// `center` is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtCompat_CreateSphere(center: *const Vector3, radius: srtReal) {
    // SAFETY: the caller promises null or valid.
    let c = unsafe { center.as_ref() }.map(native);
    // SAFETY: a pointer to a local, or null (which srtCreateSphere reports).
    unsafe { crate::srtCreateSphere(c.as_ref().map_or(std::ptr::null(), |c| c), radius) };
}

/// `srtCreatePolygon` with the original's float vectors.
///
/// # Safety
/// `vertices` is null or holds `count` vectors.
#[no_mangle]
pub unsafe extern "C" fn srtCompat_CreatePolygon(vertices: *const Vector3, count: c_int) {
    if vertices.is_null() || count < 0 {
        // SAFETY: null is reported by srtCreatePolygon.
        return unsafe { crate::srtCreatePolygon(std::ptr::null(), count) };
    }
    // SAFETY: non-null, and the caller promises `count` vectors.
    let v: Vec<srtVector3> = unsafe { std::slice::from_raw_parts(vertices, count as usize) }
        .iter()
        .map(native)
        .collect();
    // SAFETY: `v` holds `count` vectors.
    unsafe { crate::srtCreatePolygon(v.as_ptr(), count) };
}

/// `srtCreateBox` with the original's float vectors.
///
/// # Safety
/// `center` and `half_size` are null or valid; `orientation` is null or holds 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtCompat_CreateBox(
    center: *const Vector3,
    half_size: *const Vector3,
    orientation: *const srtReal,
) {
    // SAFETY: the caller promises null or valid.
    let (c, h) = unsafe { (center.as_ref().map(native), half_size.as_ref().map(native)) };
    let ptr = |v: &Option<srtVector3>| v.as_ref().map_or(std::ptr::null(), |v| v as *const _);
    // SAFETY: pointers to locals or null; `orientation` is forwarded.
    unsafe { crate::srtCreateBox(ptr(&c), ptr(&h), orientation) };
}

// ----- the colour buffer --------------------------------------------------------------------

/// The original's colour buffer ([`ColorBuffer`]) that `srtGetPixel` points into.
static COLOR_BUFFER: Mutex<ColorBuffer> = Mutex::new(ColorBuffer::new());

fn color_buffer() -> std::sync::MutexGuard<'static, ColorBuffer> {
    COLOR_BUFFER.lock().unwrap_or_else(|e| e.into_inner())
}

/// Refills the colour buffer from the framebuffer (see [`ColorBuffer::reload`]); errors are
/// recorded.
fn reload(s: &mut State, b: &mut ColorBuffer) {
    let Some(ctx) = s.ctx.as_ref() else {
        return;
    };
    if let Err(e) = b.reload(ctx, &s.framebuffer) {
        s.record(e);
    }
}

/// The pixel at (x, y), y counted from the bottom row, in the colour buffer; errors are
/// recorded.
fn pixel(s: &mut State, x: c_int, y: c_int) -> Option<*mut Color> {
    let Some(ctx) = s.ctx.as_ref() else {
        s.record(ApiError::InvalidOperation);
        return None;
    };
    let mut b = color_buffer();
    match b.pixel_mut(ctx, &s.framebuffer, x.into(), y.into()) {
        Ok(c) => Some(c as *mut Color),
        Err(e) => {
            drop(b);
            s.record(e);
            None
        }
    }
}

/// `srtPutPixel`: stores a colour at (x, y), y from the bottom row; it reaches the window at
/// the next `srtPaintBuffer`. Outside the image, `SRT_INVALID_VALUE` (the original had no
/// check).
///
/// # Safety
/// `color` is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtPutPixel(x: c_int, y: c_int, color: *const Color) {
    // SAFETY: the caller promises null or valid.
    let c = unsafe { color.as_ref() }.copied();
    with_state(|s| match (c, pixel(s, x, y)) {
        // SAFETY: the pointer is into the colour buffer, which outlives this call.
        (Some(c), Some(p)) => unsafe { p.write(c) },
        (None, _) => s.record(ApiError::InvalidValue),
        _ => {}
    });
}

/// `srtGetPixel`: a writable pointer into the colour buffer at (x, y), y from the bottom row,
/// or null outside the image (`SRT_INVALID_VALUE`). Writes through it reach the window at
/// the next `srtPaintBuffer`; it stays valid until the window size changes.
#[no_mangle]
pub extern "C" fn srtGetPixel(x: c_int, y: c_int) -> *mut Color {
    with_state(|s| pixel(s, x, y)).unwrap_or(std::ptr::null_mut())
}

/// Refills the colour buffer after a call that changed the framebuffer.
fn refresh() {
    with_state(|s| reload(s, &mut color_buffer()));
}

/// `srtCreateWindow` of the compatibility headers (the title is `char *` in the original).
///
/// # Safety
/// `title` is null or a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn srtCompat_CreateWindow(width: c_int, height: c_int, title: *const c_char) {
    // SAFETY: forwarded.
    unsafe { crate::srtCreateWindow(width, height, title) };
    refresh();
}

/// `srtClear`, keeping the colour buffer in step.
#[no_mangle]
pub extern "C" fn srtCompat_Clear() {
    crate::srtClear();
    refresh();
}

/// `srtDrawScene`, keeping the colour buffer in step.
#[no_mangle]
pub extern "C" fn srtCompat_DrawScene() {
    crate::srtDrawScene();
    refresh();
}

/// `srtPaintBuffer`, first copying pixels written with `srtPutPixel` or through
/// `srtGetPixel` into the framebuffer.
#[no_mangle]
pub extern "C" fn srtCompat_PaintBuffer() {
    with_state(|s| {
        let b = color_buffer();
        if b.is_touched() && s.ctx.is_some() {
            if let Err(e) = b.store(&mut s.framebuffer) {
                s.record(e);
            }
        }
    });
    crate::srtPaintBuffer();
    refresh();
}

// ----- SDL ------------------------------------------------------------------------------------

/// `SDL_QUIT`, SDL 1.2's value.
const SDL_QUIT: u8 = 12;

/// Whether the last poll after the window closed delivered `SDL_QUIT`.
static QUIT_DELIVERED: AtomicBool = AtomicBool::new(false);

/// `SDL_PollEvent` of the shim `SDL/SDL.h`: services the window (`srtPollEvents`, paced at 60
/// frames a second) and returns 0 while it is open. Once it is closed (at once when headless)
/// calls alternate: 1 with `SDL_QUIT` in `event->type`, then 0 (no event pending), and so on,
/// so that both the usual `while (SDL_PollEvent(&e))` drain loop and a loop that waits for a
/// later `SDL_QUIT` end.
///
/// # Safety
/// `event` is null or points to an `SDL_Event` (its first byte is the type).
#[no_mangle]
pub unsafe extern "C" fn srtCompat_SDL_PollEvent(event: *mut u8) -> c_int {
    crate::srtPollEvents();
    if crate::srtWindowOpen() != 0 {
        return 0;
    }
    // Each quit is followed by one empty poll, as when SDL's queue has been drained.
    if QUIT_DELIVERED.fetch_xor(true, Ordering::Relaxed) {
        return 0;
    }
    if !event.is_null() {
        // SAFETY: the caller promises an SDL_Event, whose first member is `Uint8 type`.
        unsafe { event.write(SDL_QUIT) };
    }
    1
}

/// `SDL_Quit` of the shim. The window goes with the process; when the environment variable
/// `SRT_SAVE_ON_QUIT` names a `.png`, `.ppm` or `.pfm` file, the framebuffer is saved there
/// first (as `srtSaveImage` saves it), so that an unchanged old program run headless leaves
/// its picture behind.
#[no_mangle]
pub extern "C" fn srtCompat_SDL_Quit() {
    let Some(path) = std::env::var_os("SRT_SAVE_ON_QUIT") else {
        return;
    };
    match std::ffi::CString::new(path.as_encoded_bytes()) {
        // SAFETY: a NUL-terminated string that lives through the call.
        Ok(p) => unsafe {
            crate::srtSaveImage(p.as_ptr());
        },
        Err(_) => with_state(|s| s.record(ApiError::InvalidValue)),
    }
}
