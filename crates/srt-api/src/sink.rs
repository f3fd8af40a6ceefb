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
/// range, `InvalidShape` (GL's `INVALID_VALUE`, with the reason) for a degenerate shape,
/// `InvalidOperation` for a call in the wrong state (a shape outside
/// `begin_scene`/`end_scene`, say), `OutOfMemory` when a list cannot grow. Each method's
/// section says which; other sinks may accept everything.
pub trait SceneSink {
    /// The image size in pixels ([`Context::set_size`]); each side at least 1.
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::set_size`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a side is 0 or the pixel count exceeds
    ///   [`MAX_PIXELS`](srt_core::render::MAX_PIXELS).
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    fn set_size(&mut self, width: u32, height: u32) -> ApiResult;
    /// A perspective lens: vertical field of view in degrees (0 < fovy < 180), aspect ratio
    /// width/height (> 0) and near distance (> 0) ([`Context::perspective`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::perspective`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a value is not finite or out of its range.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    fn perspective(&mut self, fovy_degrees: Real, aspect: Real, near: Real) -> ApiResult;
    /// The camera's pose, looking from `eye` at `center` with `up` upward, as `gluLookAt`
    /// ([`Context::look_at`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::look_at`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component is not finite, `eye == center`,
    ///   `up` is zero or `up` is parallel to the view direction.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    fn look_at(&mut self, eye: Vec3, center: Vec3, up: Vec3) -> ApiResult;
    /// The colour rays that hit nothing see; its alpha is the background's
    /// ([`Context::clear_color`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::clear_color`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component is not finite.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    fn clear_color(&mut self, c: Rgba) -> ApiResult;
    /// The scene ambient, `glLightModel(GL_LIGHT_MODEL_AMBIENT)`
    /// ([`Context::light_model_ambient`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::light_model_ambient`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component is not finite.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    fn light_model_ambient(&mut self, c: Rgba) -> ApiResult;
    /// The recursion depth limit, at least 1; primary rays are depth 1
    /// ([`Context::max_depth`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::max_depth`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when `depth` is outside 1 to 64.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    fn max_depth(&mut self, depth: u32) -> ApiResult;
    /// Starts a scene ([`Context::begin_scene`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::begin_scene`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidOperation`] when a scene is already begun.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    fn begin_scene(&mut self) -> ApiResult;
    /// Chooses which numbered light the light calls below edit, below
    /// [`MAX_LIGHTS`](crate::MAX_LIGHTS) ([`Context::light_index`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::light_index`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when `index` is not below `MAX_LIGHTS`.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    fn light_index(&mut self, index: usize) -> ApiResult;
    /// Turns numbered light `index` on or off ([`Context::enable_light`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::enable_light`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when `index` is not below `MAX_LIGHTS`.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    fn enable_light(&mut self, index: usize, on: bool) -> ApiResult;
    /// The selected light's ambient intensity ([`Context::light_ambient`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::light_ambient`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component of `c` is not finite.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    fn light_ambient(&mut self, c: Rgba) -> ApiResult;
    /// The selected light's diffuse intensity ([`Context::light_diffuse`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::light_diffuse`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component of `c` is not finite.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    fn light_diffuse(&mut self, c: Rgba) -> ApiResult;
    /// The selected light's specular intensity ([`Context::light_specular`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::light_specular`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component of `c` is not finite.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    fn light_specular(&mut self, c: Rgba) -> ApiResult;
    /// The selected light's homogeneous position under the current modelview; `w = 0` makes
    /// it directional ([`Context::light_position`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::light_position`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a component of `p` is not finite.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    fn light_position(&mut self, p: Vec4) -> ApiResult;
    /// A light of the scene being built, beyond the numbered ones: scene files are not held
    /// to [`crate::MAX_LIGHTS`] ([`Context::add_light`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::add_light`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when a value is one the single light setters refuse.
    /// - [`ApiError::InvalidOperation`] outside `begin_scene` … `end_scene`.
    /// - [`ApiError::OutOfMemory`] when the scene's light list cannot grow.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    /// [`ApiError::OutOfMemory`]: crate::ApiError::OutOfMemory
    fn add_light(&mut self, light: Light) -> ApiResult;
    /// Replaces the current material, which the shapes created after it take
    /// ([`Context::set_material`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::set_material`]:
    /// - [`ApiError::InvalidValue`] when a value is one the single material setters
    ///   refuse, or `m.texture` names a texture that was not made (allowed between `begin`
    ///   and `end`).
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    fn set_material(&mut self, m: Material) -> ApiResult;
    /// A sphere under the current modelview ([`Context::create_sphere`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::create_sphere`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when the modelview is singular or not finite.
    /// - [`ApiError::InvalidOperation`] outside `begin_scene` … `end_scene`.
    /// - [`ApiError::InvalidShape`] for a radius that is not positive and finite, or a centre
    ///   that is not finite.
    /// - [`ApiError::OutOfMemory`] when the shape list cannot grow.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    /// [`ApiError::InvalidShape`]: crate::ApiError::InvalidShape
    /// [`ApiError::OutOfMemory`]: crate::ApiError::OutOfMemory
    fn create_sphere(&mut self, center: Vec3, radius: Real) -> ApiResult;
    /// A planar polygon of 3 or more vertices, convex or concave, counter-clockwise seen from
    /// its front ([`Context::create_polygon`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::create_polygon`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when the modelview is singular or not finite.
    /// - [`ApiError::InvalidOperation`] outside `begin_scene` … `end_scene`.
    /// - [`ApiError::InvalidShape`] for a degenerate polygon (fewer than 3 vertices, a vertex
    ///   not finite, zero area, a vertex off the plane).
    /// - [`ApiError::OutOfMemory`] when the shape list cannot grow.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    /// [`ApiError::InvalidShape`]: crate::ApiError::InvalidShape
    /// [`ApiError::OutOfMemory`]: crate::ApiError::OutOfMemory
    fn create_polygon(&mut self, vertices: &[Vec3]) -> ApiResult;
    /// An open cone or cylinder from `base` (radius `base_radius`) to `apex` (radius
    /// `apex_radius`) ([`Context::create_cone`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::create_cone`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when the modelview is singular or not finite.
    /// - [`ApiError::InvalidOperation`] outside `begin_scene` … `end_scene`.
    /// - [`ApiError::InvalidShape`] for a negative or non-finite radius, both radii zero, or
    ///   base and apex at the same place or not finite.
    /// - [`ApiError::OutOfMemory`] when the shape list cannot grow.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    /// [`ApiError::InvalidShape`]: crate::ApiError::InvalidShape
    /// [`ApiError::OutOfMemory`]: crate::ApiError::OutOfMemory
    fn create_cone(
        &mut self,
        base: Vec3,
        base_radius: Real,
        apex: Vec3,
        apex_radius: Real,
    ) -> ApiResult;
    /// A triangle with optional per-vertex normals and texture coordinates
    /// ([`Context::create_triangle`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::create_triangle`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when the modelview is singular or not finite.
    /// - [`ApiError::InvalidOperation`] outside `begin_scene` … `end_scene`.
    /// - [`ApiError::InvalidShape`] for a degenerate triangle (a vertex not finite, zero area,
    ///   a normal zero or not finite, a texture coordinate not finite), naming the vertex.
    /// - [`ApiError::OutOfMemory`] when the shape list cannot grow.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    /// [`ApiError::InvalidShape`]: crate::ApiError::InvalidShape
    /// [`ApiError::OutOfMemory`]: crate::ApiError::OutOfMemory
    fn create_triangle(&mut self, vertices: [Vec3; 3], attributes: TriangleAttributes)
        -> ApiResult;
    /// A triangle mesh: shared vertices with optional per-vertex normals and texture
    /// coordinates, and index triples ([`Context::create_mesh`]). Returns the indices of the
    /// degenerate triangles left out (not an error).
    ///
    /// The provided method makes one [`SceneSink::create_triangle`] per triangle (for sinks
    /// that only look at triangles, such as a test's recorder); a sink in front of a `Context`
    /// forwards it to [`Context::create_mesh`], which stores the mesh as one.
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::create_mesh`], in this order, with nothing
    /// made: [`ApiError::InvalidValue`] when the modelview is singular or not finite,
    /// [`ApiError::InvalidOperation`] between `begin` and `end` or outside `begin_scene` …
    /// `end_scene`, [`ApiError::OutOfMemory`] when the material list cannot grow, and
    /// [`ApiError::InvalidShape`] for normals or uvs that are not one per position, an index
    /// out of range, or a mesh store that would outgrow `u32` indices.
    ///
    /// The provided method returns [`ApiError::InvalidValue`], with nothing made, when an
    /// index is out of range or the normals or uvs are not one per position; a triangle its
    /// `create_triangle` refuses is left out and its index returned, not an error. Other
    /// sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidValue`]: crate::ApiError::InvalidValue
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
    /// [`ApiError::OutOfMemory`]: crate::ApiError::OutOfMemory
    /// [`ApiError::InvalidShape`]: crate::ApiError::InvalidShape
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
    ///
    /// # Errors
    ///
    /// A `Context` returns [`ApiError::OutOfMemory`] when the texture list cannot grow or the
    /// new id would not fit a `u32` ([`Context::create_texture`]).
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::OutOfMemory`]: crate::ApiError::OutOfMemory
    fn create_texture(&mut self, texture: Texture) -> ApiResult<u32>;
    /// Ends the scene: freezes the shapes with the lights, camera and lighting state as they
    /// are now and builds the BVH ([`Context::end_scene`]).
    ///
    /// # Errors
    ///
    /// A `Context` returns the errors of [`Context::end_scene`], in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidOperation`] when no scene was begun.
    ///
    /// Other sinks (the loaders' recording sink) may accept everything.
    ///
    /// [`ApiError::InvalidOperation`]: crate::ApiError::InvalidOperation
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
