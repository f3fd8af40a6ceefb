//! Scalars, vectors, rays, boxes and transforms.
//!
//! `Real` is `f64` unless the `single` feature makes it `f32`; the vector and matrix types are
//! the matching `glam` types, so code is written once for both precisions.
//!
//! ```
//! use srt_core::math::{Real, Vec3, Ray};
//! let ray = Ray::new(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0));
//! assert_eq!(ray.at(2.0 as Real), Vec3::new(0.0, 0.0, -2.0));
//! ```

mod aabb;
mod ray;
mod transform;

pub use aabb::{safe_recip, Aabb};
pub use ray::Ray;
pub use transform::Transform;

#[cfg(not(feature = "single"))]
mod precision {
    /// The scalar type of geometry and shading (`f64`; `f32` with the `single` feature).
    pub type Real = f64;
    /// A 2D vector of `Real`.
    pub type Vec2 = glam::DVec2;
    /// A 3D vector of `Real`.
    pub type Vec3 = glam::DVec3;
    /// A 4D vector of `Real` (homogeneous points, RGBA colours).
    pub type Vec4 = glam::DVec4;
    /// A 3×3 matrix of `Real`.
    pub type Mat3 = glam::DMat3;
    /// A 4×4 column-major matrix of `Real`.
    pub type Mat4 = glam::DMat4;
}

#[cfg(feature = "single")]
mod precision {
    /// The scalar type of geometry and shading (`f32` with the `single` feature).
    pub type Real = f32;
    /// A 2D vector of `Real`.
    pub type Vec2 = glam::Vec2;
    /// A 3D vector of `Real`.
    pub type Vec3 = glam::Vec3;
    /// A 4D vector of `Real` (homogeneous points, RGBA colours).
    pub type Vec4 = glam::Vec4;
    /// A 3×3 matrix of `Real`.
    pub type Mat3 = glam::Mat3;
    /// A 4×4 column-major matrix of `Real`.
    pub type Mat4 = glam::Mat4;
}

pub use precision::{Mat3, Mat4, Real, Vec2, Vec3, Vec4};

/// An RGBA colour with linear components (not clamped).
pub type Rgba = Vec4;

/// Relative size of the offset that moves secondary rays off a surface: the offset is this
/// times the magnitude of the hit point (and of the ray that found it), so it scales with the
/// scene and the image does not change when the scene is scaled.
#[cfg(not(feature = "single"))]
pub const OFFSET_RELATIVE: Real = 1.0e-9;
/// Relative size of the offset that moves secondary rays off a surface (single precision).
#[cfg(feature = "single")]
pub const OFFSET_RELATIVE: Real = 2.0e-4;

/// A relative size below which a quantity computed in [`Real`] is rounding noise and is taken
/// as zero: 64 units in the last place of the quantities it is measured against. Used for a
/// shape's zero area, a ray parallel to a plane and a cone's vanishing quadratic term.
pub const ROUNDING_NOISE: Real = 64.0 * Real::EPSILON;

/// `gamma(n)` of pbrt: a bound on the relative rounding error of `n` floating-point operations.
#[inline]
pub fn gamma(n: u32) -> Real {
    let e = Real::EPSILON * 0.5 * n as Real;
    e / (1.0 - e)
}
