//! SRT's immediate-mode API, modelled on OpenGL 1.x: [`Context`] holds the matrix stacks, the
//! lens, lights, the current material and the scene being built; `end_scene` freezes an
//! immutable [`srt_core::scene::Scene`], and `render` traces it.
//!
//! ```
//! use srt_api::{Context, MatrixMode, ApiError};
//! let mut ctx = Context::default();
//! // A pop with nothing pushed is GL's STACK_UNDERFLOW; the first error sticks.
//! assert_eq!(ctx.pop_matrix(), Err(ApiError::StackUnderflow));
//! assert_eq!(ctx.get_error(), Some(ApiError::StackUnderflow));
//! assert_eq!(ctx.get_error(), None);
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// `Real` is f32 or f64 by feature, so a cast that is a no-op in one precision is needed in the other.
#![allow(clippy::unnecessary_cast)]
// `!(x > 0.0)` is meant: it rejects NaN, which `x <= 0.0` would let through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod context;
pub mod demo;
mod enums;
mod error;
mod framebuffer;
pub mod original;
mod sink;

pub use context::{ApiResult, Context, MatrixStack, MAX_LIGHTS, MAX_STACK_DEPTH};
pub use enums::{MatrixMode, Primitive, SuperSamplingMode};
pub use error::ApiError;
pub use framebuffer::{
    block_bytes, decode_texels, DrawJob, FrameBuffer, PixelFormat, PixelRect, PixelType, PixelsMut,
    Texels, TextureUnpack,
};
pub use sink::SceneSink;

// What a program using the API needs, so that `srt-api` is the one crate to import; the rest
// of srt-core is there as `srt_api::core`.
pub use srt_core as core;
pub use srt_core::camera::Lens;
pub use srt_core::image::{Image, ImageFormat, PngOptions};
pub use srt_core::material::Material;
pub use srt_core::math::{Mat4, Real, Rgba, Vec2, Vec3, Vec4};
pub use srt_core::render::{Aov, RayCounts, RenderOutput, RenderSettings};
pub use srt_core::scene::Scene;
pub use srt_core::texture::{load_texture, load_texture_with, Texture, TextureError, Wrap};

/// The Rust example of the repository's README, compiled as a doc test.
#[doc = include_str!("../../../README.md")]
#[cfg(doctest)]
pub struct ReadmeExample;
