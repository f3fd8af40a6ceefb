//! Scene building: begin and end a scene, the shape calls, render.

use super::*;
use srt_core::shape::MeshData;

impl Context {
    /// Starts a scene.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidOperation`] when a scene is already begun.
    pub fn begin_scene(&mut self) -> ApiResult {
        let r = self.outside_primitive().and_then(|_| {
            if self.building.is_some() {
                return Err(ApiError::InvalidOperation);
            }
            // No lights yet: the numbered ones join at `end_scene`, `add_light` adds others.
            self.building = Some(SceneParts {
                lights: Vec::new(),
                ..SceneParts::default()
            });
            Ok(())
        });
        self.check(r)
    }

    /// Whether a scene is being built.
    pub fn in_scene(&self) -> bool {
        self.building.is_some()
    }

    /// Ends the scene: freezes the shapes with the lights, camera, clear colour and lighting
    /// state as they are now, and builds the BVH.
    ///
    /// # Errors
    ///
    /// - [`ApiError::InvalidOperation`] between `begin` and `end` (the scene stays open).
    /// - [`ApiError::InvalidOperation`] when no scene was begun.
    /// - [`ApiError::InvalidOperation`] if [`Scene::new`] refuses the parts, which the
    ///   builder keeps consistent, so that would be a bug; the scene is then closed.
    pub fn end_scene(&mut self) -> ApiResult<Arc<Scene>> {
        let r = self.outside_primitive().and_then(|_| {
            let mut parts = self.building.take().ok_or(ApiError::InvalidOperation)?;
            // The enabled numbered lights first, then those added to this scene.
            let added = std::mem::take(&mut parts.lights);
            parts.lights = (0..MAX_LIGHTS)
                .filter(|&i| self.light_enabled[i])
                .map(|i| self.lights[i])
                .chain(added)
                .collect();
            parts.camera = Camera {
                pose: self.matrix(MatrixMode::Projection),
                lens: self.lens,
            };
            parts.background = self.clear_color;
            parts.ambient = self.scene_ambient;
            parts.lighting = self.lighting;
            parts.textures = self.textures.clone();
            // The builder keeps the parts consistent; a refusal would be a bug here.
            let scene = Arc::new(Scene::new(parts).map_err(|_| ApiError::InvalidOperation)?);
            self.scene = Some(scene.clone());
            Ok(scene)
        });
        self.check(r)
    }

    /// The last scene ended.
    pub fn scene(&self) -> Option<&Arc<Scene>> {
        self.scene.as_ref()
    }

    /// Renders the last scene with the current settings.
    ///
    /// # Errors
    ///
    /// Those of [`Context::render_with`].
    pub fn render(&mut self) -> ApiResult<RenderOutput> {
        self.render_with(&|_, _, _| {})
    }

    /// [`Context::render`] with a callback for each finished tile (progress, windows).
    ///
    /// # Errors
    ///
    /// Checked in this order:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidOperation`] while a scene is being built.
    /// - [`ApiError::InvalidOperation`] when no scene was ended.
    /// - [`ApiError::InvalidValue`] when the renderer refuses the camera (a singular pose or
    ///   lens: [`render::RenderError::SingularCamera`]).
    /// - [`ApiError::OutOfMemory`] when the frame buffer, a tile's buffer or a thread pool
    ///   of [`Context::threads`] threads cannot be had ([`render::RenderError::OutOfMemory`],
    ///   [`render::RenderError::Threads`]); the render stops and no image is returned.
    pub fn render_with(
        &mut self,
        on_tile: &(dyn Fn(&render::Tile, usize, usize) + Sync),
    ) -> ApiResult<RenderOutput> {
        let r = (|| {
            self.outside_primitive()?;
            if self.building.is_some() {
                return Err(ApiError::InvalidOperation);
            }
            let scene = self.scene.clone().ok_or(ApiError::InvalidOperation)?;
            render::render_with(&scene, &self.render_settings(), on_tile).map_err(ApiError::from)
        })();
        self.check(r)
    }

    /// Adds a shape with the current material; `InvalidOperation` outside a scene.
    pub(super) fn add_shape(
        &mut self,
        make: impl FnOnce(&Transform) -> ApiResult<Shape>,
    ) -> ApiResult {
        let r = (|| {
            self.outside_primitive()?;
            let material = self.material;
            let mv = self.modelview.transform().ok_or(ApiError::InvalidValue)?;
            let parts = self.building.as_mut().ok_or(ApiError::InvalidOperation)?;
            let shape = make(&mv)?;
            parts.shapes.try_reserve(1)?;
            parts.shape_materials.try_reserve(1)?;
            parts.materials.try_reserve(1)?;
            let m = parts.add_material(material);
            parts.add_shape(shape, m);
            Ok(())
        })();
        self.check(r)
    }

    /// A sphere under the current modelview (an ellipsoid under a non-uniform one).
    ///
    /// # Errors
    ///
    /// Checked in this order; nothing is added on error:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when the modelview is singular or not finite.
    /// - [`ApiError::InvalidOperation`] outside `begin_scene` … `end_scene`.
    /// - [`ApiError::InvalidShape`] with the reason [`Sphere::new`] gives: a radius that is
    ///   not positive and finite, or a centre that is not finite.
    /// - [`ApiError::OutOfMemory`] when the scene's shape list cannot grow.
    pub fn create_sphere(&mut self, center: Vec3, radius: Real) -> ApiResult {
        self.add_shape(|mv| Ok(Shape::Sphere(Sphere::new(mv, center, radius)?)))
    }

    /// A planar polygon (3 or more vertices, convex or concave, counter-clockwise front).
    ///
    /// # Errors
    ///
    /// Checked in this order; nothing is added on error:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when the modelview is singular or not finite.
    /// - [`ApiError::InvalidOperation`] outside `begin_scene` … `end_scene`.
    /// - [`ApiError::InvalidShape`] with the reason [`Polygon::new`] gives: fewer than 3
    ///   vertices, a vertex not finite after the modelview, zero area, or a vertex off the
    ///   plane.
    /// - [`ApiError::OutOfMemory`] when the scene's shape list cannot grow.
    pub fn create_polygon(&mut self, vertices: &[Vec3]) -> ApiResult {
        self.add_shape(|mv| Ok(Shape::Polygon(Box::new(Polygon::new(mv, vertices)?))))
    }

    /// A box with `center` and `half_size`, turned about its centre by `orientation`
    /// (column-major; `None` for none), placed by the modelview.
    ///
    /// # Errors
    ///
    /// Checked in this order; nothing is added on error:
    /// - [`ApiError::InvalidValue`] when an entry of `orientation` is not finite.
    /// - [`ApiError::InvalidShape`] ("box orientation matrix is singular") when
    ///   `orientation` cannot be inverted.
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when the modelview is singular or not finite.
    /// - [`ApiError::InvalidOperation`] outside `begin_scene` … `end_scene`.
    /// - [`ApiError::InvalidShape`] with the reason [`OrientedBox::new`] gives: a half size
    ///   that is not positive and finite, or a centre that is not finite.
    /// - [`ApiError::OutOfMemory`] when the scene's shape list cannot grow.
    pub fn create_box(
        &mut self,
        center: Vec3,
        half_size: Vec3,
        orientation: Option<&[Real; 16]>,
    ) -> ApiResult {
        let o = match orientation {
            None => Transform::IDENTITY,
            Some(m) => {
                let r = finite(m).and_then(|()| {
                    // The user's matrix is inverted once, here, as a matrix the API is given.
                    Transform::new(Mat4::from_cols_array(m)).ok_or(ApiError::InvalidShape(
                        InvalidShape::new("box orientation matrix is singular"),
                    ))
                });
                self.check(r)?
            }
        };
        self.add_shape(|mv| {
            Ok(Shape::Box(Box::new(OrientedBox::new(
                mv, center, half_size, &o,
            )?)))
        })
    }

    /// An open cone or cylinder from `base` (radius `base_radius`) to `apex` (`apex_radius`).
    ///
    /// # Errors
    ///
    /// Checked in this order; nothing is added on error:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when the modelview is singular or not finite.
    /// - [`ApiError::InvalidOperation`] outside `begin_scene` … `end_scene`.
    /// - [`ApiError::InvalidShape`] with the reason [`Cone::new`] gives: a negative or
    ///   non-finite radius, both radii zero, or base and apex at the same place or not finite.
    /// - [`ApiError::OutOfMemory`] when the scene's shape list cannot grow.
    pub fn create_cone(
        &mut self,
        base: Vec3,
        base_radius: Real,
        apex: Vec3,
        apex_radius: Real,
    ) -> ApiResult {
        self.add_shape(|mv| {
            Ok(Shape::Cone(Box::new(Cone::new(
                mv,
                base,
                base_radius,
                apex,
                apex_radius,
            )?)))
        })
    }

    /// A triangle mesh under the current modelview with the current material: shared
    /// vertices with optional per-vertex normals and texture coordinates, and index triples
    /// (see [`MeshData`]). Triangles that [`Context::create_triangle`] would refuse as
    /// degenerate are left out, which is not an error: their indices in `mesh.triangles` are
    /// returned.
    ///
    /// # Errors
    ///
    /// Checked in this order; nothing is made on error:
    /// - [`ApiError::InvalidValue`] when the modelview is singular or not finite.
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidOperation`] outside `begin_scene` … `end_scene`.
    /// - [`ApiError::OutOfMemory`] when the scene's material list cannot grow.
    /// - [`ApiError::InvalidShape`] with the reason [`Meshes::add`](srt_core::shape::Meshes::add)
    ///   gives: normals or uvs that are not one per position, an index out of range, or a
    ///   store that would outgrow `u32` indices.
    pub fn create_mesh(&mut self, mesh: &MeshData) -> ApiResult<Vec<usize>> {
        let r = (|| {
            let mv = self.modelview.transform().ok_or(ApiError::InvalidValue)?;
            self.add_mesh(&mv, mesh)
        })();
        self.check(r)
    }

    /// Adds a mesh placed by `modelview` with the current material; the degenerate
    /// triangles' indices come back.
    pub(super) fn add_mesh(
        &mut self,
        modelview: &Transform,
        mesh: &MeshData,
    ) -> ApiResult<Vec<usize>> {
        self.outside_primitive()?;
        let material = self.material;
        let parts = self.building.as_mut().ok_or(ApiError::InvalidOperation)?;
        parts.materials.try_reserve(1)?;
        let m = parts.add_material(material);
        Ok(parts.add_mesh(modelview, mesh, m)?)
    }

    /// A triangle with optional per-vertex normals and texture coordinates.
    ///
    /// # Errors
    ///
    /// Checked in this order; nothing is added on error:
    /// - [`ApiError::InvalidOperation`] between `begin` and `end`.
    /// - [`ApiError::InvalidValue`] when the modelview is singular or not finite.
    /// - [`ApiError::InvalidOperation`] outside `begin_scene` … `end_scene`.
    /// - [`ApiError::InvalidShape`] with the reason [`Triangle::new`] gives, naming the
    ///   vertex: a vertex not finite, zero area, a normal zero or not finite after the
    ///   modelview, or a texture coordinate not finite.
    /// - [`ApiError::OutOfMemory`] when the scene's shape list cannot grow.
    pub fn create_triangle(
        &mut self,
        vertices: [Vec3; 3],
        attributes: TriangleAttributes,
    ) -> ApiResult {
        self.add_shape(|mv| Ok(Shape::Triangle(Triangle::new(mv, vertices, attributes)?)))
    }
}
