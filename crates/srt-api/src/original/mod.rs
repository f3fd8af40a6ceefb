//! The value types and utilities of the original C SRT (its `srtVec3_*`, `srtColor_*`,
//! `srtMat44_*`, `srtTri_*`, `srtPoly_*` and `srtRay_*` helpers), computed as the original
//! computed them, for the C compatibility headers (`crates/srt-capi/include/compat`) and for
//! Rust code that ports an old program. `ORIGINAL_API.md` is the reference.
//!
//! Conventions kept from the original:
//! - [`Vector3`] holds three `f32`s: every stored point is rounded to float, while the scalars
//!   ([`Real`], `srtReal`) are `f64` (or `f32` with the `single` feature).
//! - [`Color`] stores alpha first: `a, r, g, b`.
//! - A [`Matrix44`] is 16 values, `m[4*c + r]` row r, column c of a matrix acting on column
//!   vectors (OpenGL's layout); [`matrix::mult`] applies its first argument first.
//!
//! Where the original is plainly broken, these do what its names promise, and say so on the
//! function: the determinant of [`matrix::inverse`] is a `Real`, not a `float`; in-place
//! [`matrix::transpose`] and [`matrix::mult`] work; [`ray::polygon`] picks the normal on the
//! origin's side; [`ray::boxed`] reports world distances, points and normals;
//! [`shapes::poly_contains_pt`] works for any planar polygon.
//!
//! ```
//! use srt_api::original::{matrix, vector::Vector3};
//! let mut t = [0.0; 16];
//! matrix::translation(&mut t, 10.0, 0.0, 0.0);
//! let mut r = [0.0; 16];
//! matrix::rotation_y(&mut r, std::f64::consts::FRAC_PI_2 as _);
//! // The original's product applies its first argument first: translate, then turn.
//! let p = matrix::transform_point(&Vector3::new(1.0, 2.0, 3.0), &matrix::mult(&t, &r));
//! assert!((p.x - 3.0).abs() < 1e-5 && (p.y - 2.0).abs() < 1e-5 && (p.z + 11.0).abs() < 1e-5);
//! ```

pub mod color;
pub mod color_buffer;
pub mod matrix;
pub mod ray;
pub mod scalar;
pub mod shapes;
pub mod vector;

pub use color::Color;
pub use color_buffer::ColorBuffer;
pub use matrix::Matrix44;
pub use ray::{BoxShape, Hit, Ray, Sphere};
pub use vector::Vector3;

use srt_core::math::Real;

/// The original's `SRT_PI`: π to ten decimals (3.1415926536), not the exact constant.
#[allow(clippy::approx_constant, clippy::excessive_precision)] // the original's value, kept
pub const PI: Real = 3.1415926536;

/// The original's `SRT_ONE_THIRD`.
pub const ONE_THIRD: Real = 1.0 / 3.0;

/// The original's default field of view, `SRT_DEFAULT_FOV` (degrees).
pub const DEFAULT_FOV: Real = 45.0;

/// The original's default recursion limit, `SRT_DEFAULT_RECURSIVE_DEPTH`.
pub const DEFAULT_RECURSIVE_DEPTH: u32 = 6;
