//! SRT core: geometry, shapes, the BVH, the Whitted renderer and image output.
//!
//! Build a [`scene::Scene`] (usually through `srt_api::Context`), then
//! [`render::render`] it into an [`image::Image`] and write that to a file.
//!
//! ```
//! use srt_core::math::{Transform, Vec3};
//! use srt_core::material::Material;
//! use srt_core::render::{render, RenderSettings};
//! use srt_core::scene::{Scene, SceneParts};
//! use srt_core::shape::{Shape, Sphere};
//!
//! let mut parts = SceneParts::default();
//! let m = parts.add_material(Material::default());
//! let sphere = Sphere::new(&Transform::IDENTITY, Vec3::new(0.0, 0.0, -5.0), 1.0).unwrap();
//! parts.add_shape(Shape::Sphere(sphere), m);
//! let out = render(&Scene::new(parts).unwrap(), &RenderSettings { width: 32, height: 24, ..Default::default() }).unwrap();
//! let centre = out.image.pixel(16, 12);
//! assert!(centre[0] > 0.5); // lit by GL's default light 0
//! ```
// `unsafe` only in `accel::simd` (SIMD loads and stores), allowed there alone.
#![deny(unsafe_code)]
#![warn(missing_docs)]
// `Real` is f32 or f64 by feature, so a cast that is a no-op in one precision is needed in the other.
#![allow(clippy::unnecessary_cast)]
// `!(x > 0.0)` is meant: it rejects NaN, which `x <= 0.0` would let through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod accel;
pub mod camera;
pub mod image;
pub mod light;
pub mod material;
pub mod math;
pub mod render;
pub mod scene;
pub mod shape;
pub mod texture;
