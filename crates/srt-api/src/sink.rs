//! [`SceneSink`]: the calls a scene loader makes, which are calls a user makes (pbrt's
//! `ParserTarget`). `Context` implements it; a test implements it with a recorder, so a
//! loader test is "this file makes these calls", with no rendering.

use crate::{ApiResult, Context};
use srt_core::light::Light;
use srt_core::material::Material;
use srt_core::math::{Real, Rgba, Vec3, Vec4};
use srt_core::shape::{MeshData, TriangleAttributes};
use srt_core::texture::Texture;

/// The part of [`Context`]'s API that scene loaders drive. Each method means what the
/// `Context` method of the same name means, and a `Context` forwards each call to it; another
/// sink (the CLI's view overrides, a test's recorder) may change or record the call first.
///
/// # Errors
///
/// Each method returns the [`ApiError`](crate::ApiError) of the `Context` method it stands
/// for (which a `Context` also keeps as its sticky error): `InvalidValue` for a value out of
/// range, `InvalidOperation` for a call in the wrong state (a shape outside
/// `begin_scene`/`end_scene`, say), `OutOfMemory` when a list cannot grow.
pub trait SceneSink {
    /// The image size in pixels ([`Context::set_size`]); each side at least 1.
    fn set_size(&mut self, width: u32, height: u32) -> ApiResult;
    /// A perspective lens: vertical field of view in degrees (0 < fovy < 180), aspect ratio
    /// width/height (> 0) and near distance (> 0) ([`Context::perspective`]).
    fn perspective(&mut self, fovy_degrees: Real, aspect: Real, near: Real) -> ApiResult;
    /// The camera's pose, looking from `eye` at `center` with `up` upward, as `gluLookAt`
    /// ([`Context::look_at`]); `InvalidValue` if `eye == center` or `up` is parallel to the
    /// view direction.
    fn look_at(&mut self, eye: Vec3, center: Vec3, up: Vec3) -> ApiResult;
    /// The colour rays that hit nothing see; its alpha is the background's
    /// ([`Context::clear_color`]).
    fn clear_color(&mut self, c: Rgba) -> ApiResult;
    /// The scene ambient, `glLightModel(GL_LIGHT_MODEL_AMBIENT)`
    /// ([`Context::light_model_ambient`]).
    fn light_model_ambient(&mut self, c: Rgba) -> ApiResult;
    /// The recursion depth limit, at least 1; primary rays are depth 1
    /// ([`Context::max_depth`]).
    fn max_depth(&mut self, depth: u32) -> ApiResult;
    /// Starts a scene ([`Context::begin_scene`]); `InvalidOperation` if one is begun.
    fn begin_scene(&mut self) -> ApiResult;
    /// Chooses which numbered light the light calls below edit, below
    /// [`MAX_LIGHTS`](crate::MAX_LIGHTS) ([`Context::light_index`]).
    fn light_index(&mut self, index: usize) -> ApiResult;
    /// Turns numbered light `index` on or off ([`Context::enable_light`]).
    fn enable_light(&mut self, index: usize, on: bool) -> ApiResult;
    /// The selected light's ambient intensity ([`Context::light_ambient`]).
    fn light_ambient(&mut self, c: Rgba) -> ApiResult;
    /// The selected light's diffuse intensity ([`Context::light_diffuse`]).
    fn light_diffuse(&mut self, c: Rgba) -> ApiResult;
    /// The selected light's specular intensity ([`Context::light_specular`]).
    fn light_specular(&mut self, c: Rgba) -> ApiResult;
    /// The selected light's homogeneous position under the current modelview; `w = 0` makes
    /// it directional ([`Context::light_position`]).
    fn light_position(&mut self, p: Vec4) -> ApiResult;
    /// A light of the scene being built, beyond the numbered ones: scene files are not held
    /// to [`crate::MAX_LIGHTS`] ([`Context::add_light`]).
    fn add_light(&mut self, light: Light) -> ApiResult;
    /// Replaces the current material, which the shapes created after it take
    /// ([`Context::set_material`]).
    fn set_material(&mut self, m: Material) -> ApiResult;
    /// A sphere under the current modelview ([`Context::create_sphere`]); `InvalidValue` for
    /// a radius that is not positive and finite.
    fn create_sphere(&mut self, center: Vec3, radius: Real) -> ApiResult;
    /// A planar polygon of 3 or more vertices, convex or concave, counter-clockwise seen from
    /// its front ([`Context::create_polygon`]); `InvalidValue` for a degenerate one.
    fn create_polygon(&mut self, vertices: &[Vec3]) -> ApiResult;
    /// An open cone or cylinder from `base` (radius `base_radius`) to `apex` (radius
    /// `apex_radius`) ([`Context::create_cone`]).
    fn create_cone(
        &mut self,
        base: Vec3,
        base_radius: Real,
        apex: Vec3,
        apex_radius: Real,
    ) -> ApiResult;
    /// A triangle with optional per-vertex normals and texture coordinates
    /// ([`Context::create_triangle`]); `InvalidValue` for a degenerate one.
    fn create_triangle(&mut self, vertices: [Vec3; 3], attributes: TriangleAttributes)
        -> ApiResult;
    /// A triangle mesh: shared vertices with optional per-vertex normals and texture
    /// coordinates, and index triples ([`Context::create_mesh`]). Returns the indices of the
    /// degenerate triangles left out (not an error); `InvalidValue`, with nothing made, for an
    /// index out of range or normals or uvs that are not one per position.
    ///
    /// The provided method makes one [`SceneSink::create_triangle`] per triangle (for sinks
    /// that only look at triangles, such as a test's recorder); a sink in front of a `Context`
    /// forwards it to [`Context::create_mesh`], which stores the mesh as one.
    fn create_mesh(&mut self, mesh: &MeshData) -> ApiResult<Vec<usize>> {
        let n = mesh.positions.len();
        if mesh.triangles.iter().flatten().any(|&i| i as usize >= n)
            || mesh.normals.as_ref().is_some_and(|v| v.len() != n)
            || mesh.uvs.as_ref().is_some_and(|v| v.len() != n)
        {
            return Err(crate::ApiError::InvalidValue);
        }
        let mut dropped = Vec::new();
        for (k, t) in mesh.triangles.iter().enumerate() {
            let at = |i: u32| i as usize;
            let attributes = TriangleAttributes {
                normals: mesh.normals.as_ref().map(|v| t.map(|i| v[at(i)])),
                uvs: mesh.uvs.as_ref().map(|v| t.map(|i| v[at(i)])),
            };
            if self
                .create_triangle(t.map(|i| mesh.positions[at(i)]), attributes)
                .is_err()
            {
                dropped.push(k);
            }
        }
        Ok(dropped)
    }
    /// Adds a texture and returns its id, for the material's texture
    /// ([`Context::create_texture`]); textures outlive scenes.
    fn create_texture(&mut self, texture: Texture) -> ApiResult<u32>;
    /// Ends the scene: freezes the shapes with the lights, camera and lighting state as they
    /// are now and builds the BVH ([`Context::end_scene`]); `InvalidOperation` if no scene
    /// was begun.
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
    fn create_mesh(&mut self, mesh: &MeshData) -> ApiResult<Vec<usize>> {
        Context::create_mesh(self, mesh)
    }
    fn create_texture(&mut self, texture: Texture) -> ApiResult<u32> {
        Context::create_texture(self, texture)
    }
    fn end_scene(&mut self) -> ApiResult {
        Context::end_scene(self).map(|_| ())
    }
}
