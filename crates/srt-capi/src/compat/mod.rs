//! The original C SRT's names that `srt.h` does not have, as thin `extern "C"` shims over
//! [`srt_api::original`] (the numeric work) and the calls in the crate root (the state). The
//! compatibility headers in `include/compat` declare them; `srt.h` does not (cbindgen skips this
//! module), so it stays clean for new programs. `ORIGINAL_API.md` is the reference, and
//! `docs/PORTING.md` lists the departures.
//!
//! Names the original has and `srt.h` declares differently get a `srtCompat_` symbol here,
//! and the compatibility headers map the original name onto it with a macro: the three shape
//! calls (float vectors), `srtMatrixMode` (modes 0 and 1), the calls that touch the colour
//! buffer behind `srtGetPixel` (`srtCreateWindow`, `srtClear`, `srtDrawScene`,
//! `srtPaintBuffer`) and the SDL event shim.

mod globals;
mod helpers;
mod state;

use std::ffi::{c_char, c_int, CStr};

/// The original's `srtAssertionFailureFunc`: condition, file, line, message, and (from
/// `SRT_ASSERT_MSG`) the text of the extra arguments.
pub type srtAssertionFailureFunc = Option<
    unsafe extern "C" fn(
        condition: *const c_char,
        file: *const c_char,
        line: c_int,
        msg: *const c_char,
        ...
    ),
>;

/// The original's assertion hook, assigned by the program; failed assertions are silent while
/// it is null. The C macros `SRT_ASSERT` and `SRT_ASSERT_MSG` call it, and so do the few calls
/// here whose originals asserted (`srtRecursiveDepth`, `srtMatrixMode`).
#[no_mangle]
#[allow(non_upper_case_globals)]
pub static mut g_srtOnAssertFailure: srtAssertionFailureFunc = None;

/// Calls the assertion hook, if one is set, as `SRT_ASSERT_MSG(condition, msg)` in the
/// original header `file` would. Never call it with the state locked: the handler may call
/// back into the library.
fn assertion_failed(condition: &CStr, file: &CStr, msg: &CStr) {
    // SAFETY: a plain read of a pointer-sized global that C code assigns; nothing holds a
    // reference to it.
    let hook = unsafe { std::ptr::addr_of!(g_srtOnAssertFailure).read() };
    if let Some(f) = hook {
        // SAFETY: the program installed a handler of the original's type; every argument is
        // a NUL-terminated string that lives through the call.
        unsafe {
            f(
                condition.as_ptr(),
                file.as_ptr(),
                0,
                msg.as_ptr(),
                c"".as_ptr(),
            )
        };
    }
}
