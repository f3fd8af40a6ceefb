//! Acceleration structures: an 8-wide binned-SAH [`Bvh`] with f32 child boxes and the plain [`list`] it is tested
//! against. Both are generic over "something with bounds": the caller passes the boxes at
//! build time and a closure that intersects primitive `i` at query time.
//!
//! ```
//! use srt_core::accel::Bvh;
//! use srt_core::math::{Aabb, Ray, Real, Vec3};
//! let boxes: Vec<Aabb> = (0..10).map(|i| {
//!     let c = Vec3::new(i as Real * 3.0, 0.0, 0.0);
//!     Aabb::new(c - Vec3::ONE, c + Vec3::ONE)
//! }).collect();
//! let bvh = Bvh::build(&boxes);
//! let ray = Ray::new(Vec3::new(-5.0, 0.0, 0.0), Vec3::X);
//! // "Intersect" primitive i at its box's entry distance.
//! let hit = bvh.closest(&ray, 0.0, Real::INFINITY, |i, t_max| {
//!     boxes[i as usize].hit(ray.origin, srt_core::math::safe_recip(ray.dir), 0.0, t_max)
//! });
//! assert_eq!(hit.map(|h| h.0), Some(0));
//! ```

mod bvh;
pub mod list;
#[allow(unsafe_code)]
mod simd;

pub use bvh::{Bvh, Nearest, TestCost};
pub(crate) use simd::{Corners4, Triangles4};

/// What a visitor wants after seeing a primitive.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Visit {
    /// Keep visiting.
    Continue,
    /// Stop the traversal.
    Stop,
}
