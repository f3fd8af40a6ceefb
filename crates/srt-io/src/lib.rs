//! SRT's scene loaders: NFF ([`load_nff`]) and Wavefront OBJ/MTL ([`load_obj`]). Each drives a [`srt_api::SceneSink`], the same calls a user makes,
//! and reports problems with `file:line:column`, the offending line and what was expected;
//! warnings are returned, never printed.
//!
//! ```
//! use srt_api::Context;
//! let nff = "v\nfrom 0 0 5\nat 0 0 0\nup 0 1 0\nangle 45\nhither 1\nresolution 64 48\n\
//!            l 2 2 5\nf 1 0 0 0.8 0.2 20 0 1\ns 0 0 0 1\n";
//! let mut ctx = Context::default();
//! let report = srt_io::load_nff("demo.nff", nff, Default::default(), &mut ctx).unwrap();
//! assert_eq!((report.shapes, report.size), (1, (64, 48)));
//! let scene = ctx.end_scene().unwrap();
//! assert_eq!(scene.shapes().len(), 1);
//! let bad = srt_io::load_nff("bad.nff", "v\nfrom 0 0 x\n", Default::default(), &mut Context::default());
//! assert!(bad.unwrap_err().to_string().starts_with("bad.nff:2:10: expected the eye (from) z"));
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![allow(clippy::unnecessary_cast)]
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod error;
mod files;
mod nff;
mod obj;
mod tokens;
mod triangulate;

pub use error::{FileLoc, LoadError, Warning};
pub use files::{
    check_sandbox, decode_text, decode_text_owned, open_regular, read_file, FileError, FilePolicy,
};
pub use nff::{load_nff, LoadReport, NffOptions};
pub use obj::{load_obj, load_obj_with, ObjOptions};
pub use triangulate::ear_clip;

/// The scene formats SRT knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Eric Haines' NFF (the SPD).
    Nff,
    /// Wavefront OBJ.
    Obj,
}

/// Guesses the format from the content (the first statement), not the name: NFF's `v` stands
/// alone on its line and its other keywords (`b`, `l`, `s`, `p`, `pp`, `c`) are not OBJ's;
/// OBJ's `v` has coordinates. `None` when neither fits.
pub fn detect_format(text: &str) -> Option<Format> {
    for line in text.lines() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut words = line.split_whitespace();
        let first = words.next()?;
        let has_args = words.next().is_some();
        return match first {
            "v" if !has_args => Some(Format::Nff),
            "b" | "l" | "s" | "p" | "pp" | "c" | "nff" => Some(Format::Nff),
            "v" | "vt" | "vn" | "o" | "g" | "mtllib" | "usemtl" | "f" => Some(Format::Obj),
            _ => None,
        };
    }
    None
}
