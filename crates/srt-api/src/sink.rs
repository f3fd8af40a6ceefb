//! [`SceneSink`]: the calls a scene loader makes, which are calls a user makes (pbrt's
//! `ParserTarget`). `Context` implements it; a test implements it with a recorder, so a
//! loader test is "this file makes these calls", with no rendering.

use crate::{ApiResult, Context};
use srt_core::light::Light;
use srt_core::material::Material;
use srt_core::math::{Real, Rgba, Vec3, Vec4};
use srt_core::shape::TriangleAttributes;
use srt_core::texture::Texture;

/// The part of [`Context`]'s API that scene loaders drive. Each method means what the
/// `Context` method of the same name means.
#[allow(missing_docs)]
pub trait SceneSink {
    fn set_size(&mut self, width: u32, height: u32) -> ApiResult;
    fn perspective(&mut self, fovy_degrees: Real, aspect: Real, near: Real) -> ApiResult;
    fn look_at(&mut self, eye: Vec3, center: Vec3, up: Vec3) -> ApiResult;
    fn clear_color(&mut self, c: Rgba) -> ApiResult;
    fn light_model_ambient(&mut self, c: Rgba) -> ApiResult;
    fn max_depth(&mut self, depth: u32) -> ApiResult;
    fn begin_scene(&mut self) -> ApiResult;
    fn light_index(&mut self, index: usize) -> ApiResult;
    fn enable_light(&mut self, index: usize, on: bool) -> ApiResult;
    fn light_ambient(&mut self, c: Rgba) -> ApiResult;
    fn light_diffuse(&mut self, c: Rgba) -> ApiResult;
    fn light_specular(&mut self, c: Rgba) -> ApiResult;
    fn light_position(&mut self, p: Vec4) -> ApiResult;
    /// A light of the scene being built, beyond the numbered ones: scene files are not held
    /// to [`crate::MAX_LIGHTS`].
    fn add_light(&mut self, light: Light) -> ApiResult;
    fn set_material(&mut self, m: Material) -> ApiResult;
    fn create_sphere(&mut self, center: Vec3, radius: Real) -> ApiResult;
    fn create_polygon(&mut self, vertices: &[Vec3]) -> ApiResult;
    fn create_cone(
        &mut self,
        base: Vec3,
        base_radius: Real,
        apex: Vec3,
        apex_radius: Real,
    ) -> ApiResult;
    fn create_triangle(&mut self, vertices: [Vec3; 3], attributes: TriangleAttributes)
        -> ApiResult;
    fn create_texture(&mut self, texture: Texture) -> ApiResult<u32>;
    fn end_scene(&mut self) -> ApiResult;
}

impl SceneSink for Context {
    fn set_size(&mut self, width: u32, height: u32) -> ApiResult {
        Context::set_size(self, width, height)
    }
    fn perspective(&mut self, fovy_degrees: Real, aspect: Real, near: Real) -> ApiResult {
        Context::perspective(self, fovy_degrees, aspect, near)
    }
    fn look_at(&mut self, eye: Vec3, center: Vec3, up: Vec3) -> ApiResult {
        Context::look_at(self, eye, center, up)
    }
    fn clear_color(&mut self, c: Rgba) -> ApiResult {
        Context::clear_color(self, c)
    }
    fn light_model_ambient(&mut self, c: Rgba) -> ApiResult {
        Context::light_model_ambient(self, c)
    }
    fn max_depth(&mut self, depth: u32) -> ApiResult {
        Context::max_depth(self, depth)
    }
    fn begin_scene(&mut self) -> ApiResult {
        Context::begin_scene(self)
    }
    fn light_index(&mut self, index: usize) -> ApiResult {
        Context::light_index(self, index)
    }
    fn enable_light(&mut self, index: usize, on: bool) -> ApiResult {
        Context::enable_light(self, index, on)
    }
    fn light_ambient(&mut self, c: Rgba) -> ApiResult {
        Context::light_ambient(self, c)
    }
    fn light_diffuse(&mut self, c: Rgba) -> ApiResult {
        Context::light_diffuse(self, c)
    }
    fn light_specular(&mut self, c: Rgba) -> ApiResult {
        Context::light_specular(self, c)
    }
    fn light_position(&mut self, p: Vec4) -> ApiResult {
        Context::light_position(self, p)
    }
    fn add_light(&mut self, light: Light) -> ApiResult {
        Context::add_light(self, light)
    }
    fn set_material(&mut self, m: Material) -> ApiResult {
        Context::set_material(self, m)
    }
    fn create_sphere(&mut self, center: Vec3, radius: Real) -> ApiResult {
        Context::create_sphere(self, center, radius)
    }
    fn create_polygon(&mut self, vertices: &[Vec3]) -> ApiResult {
        Context::create_polygon(self, vertices)
    }
    fn create_cone(
        &mut self,
        base: Vec3,
        base_radius: Real,
        apex: Vec3,
        apex_radius: Real,
    ) -> ApiResult {
        Context::create_cone(self, base, base_radius, apex, apex_radius)
    }
    fn create_triangle(
        &mut self,
        vertices: [Vec3; 3],
        attributes: TriangleAttributes,
    ) -> ApiResult {
        Context::create_triangle(self, vertices, attributes)
    }
    fn create_texture(&mut self, texture: Texture) -> ApiResult<u32> {
        Context::create_texture(self, texture)
    }
    fn end_scene(&mut self) -> ApiResult {
        Context::end_scene(self).map(|_| ())
    }
}
