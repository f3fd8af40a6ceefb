//! The immutable scene: shapes and triangle meshes with their materials, lights, camera and
//! background, and the BVH built over them when the scene is made.
//!
//! **Primitive ids.** The queries name a *primitive*: ids `0..shapes().len()` are the shapes
//! in creation order, and the ids after them are the triangles of the meshes
//! ([`SceneParts::meshes`]), in the order the meshes were added and, within a mesh, in the
//! order of its triangles. [`Scene::surface`] and [`Scene::material`] take such an id. Of two
//! hits at the same `t`, the lower id wins, in the BVH as in the list.
//!
//! ```
//! use srt_core::math::{Real, Ray, Transform, Vec3};
//! use srt_core::material::Material;
//! use srt_core::scene::{Scene, SceneParts};
//! use srt_core::shape::{Shape, Sphere};
//! let mut parts = SceneParts::default();
//! let m = parts.add_material(Material::default());
//! parts.add_shape(Shape::Sphere(Sphere::new(&Transform::IDENTITY, Vec3::ZERO, 1.0).unwrap()), m);
//! let scene = Scene::new(parts).unwrap();
//! let ray = Ray::new(Vec3::new(0.0, 0.0, 3.0), Vec3::new(0.0, 0.0, -1.0));
//! assert_eq!(scene.intersect(&ray, 0.0, Real::INFINITY), Some((0, 2.0)));
//! ```

use crate::accel::{list, Bvh, Corners4, TestCost, Triangles4, Visit};
use crate::camera::Camera;
use crate::light::Light;
use crate::material::Material;
use crate::math::Transform;
use crate::math::{Aabb, Ray, Real, Rgba, Vec3};
use crate::shape::{InvalidShape, MeshData, Meshes, Shape, SurfacePoint, TriRay};
use crate::texture::Texture;

/// Everything a scene is made of, before the BVH is built.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneParts {
    /// The shapes, in creation order (their index is their id).
    pub shapes: Vec<Shape>,
    /// For each shape, the index of its material.
    pub shape_materials: Vec<u32>,
    /// The materials.
    pub materials: Vec<Material>,
    /// The enabled lights.
    pub lights: Vec<Light>,
    /// The camera.
    pub camera: Camera,
    /// What a ray that hits nothing sees (the clear colour).
    pub background: Rgba,
    /// The scene ambient `a_cs` (SRT's default is 0, as in the original SRT).
    pub ambient: Rgba,
    /// Whether lighting is on; off, a hit shows its material's diffuse colour.
    pub lighting: bool,
    /// The textures materials refer to.
    pub textures: Vec<std::sync::Arc<Texture>>,
    /// The triangle meshes, each with its material index.
    pub meshes: Meshes,
}

impl Default for SceneParts {
    fn default() -> Self {
        Self {
            shapes: Vec::new(),
            shape_materials: Vec::new(),
            materials: Vec::new(),
            lights: vec![Light::gl_default(0)],
            camera: Camera::default(),
            background: Rgba::new(0.0, 0.0, 0.0, 0.0),
            ambient: Rgba::new(0.0, 0.0, 0.0, 1.0),
            lighting: true,
            textures: Vec::new(),
            meshes: Meshes::default(),
        }
    }
}

impl SceneParts {
    /// Adds a material, reusing the last one when it is equal; returns its index.
    pub fn add_material(&mut self, m: Material) -> u32 {
        if self.materials.last() != Some(&m) {
            self.materials.push(m);
        }
        (self.materials.len() - 1) as u32
    }

    /// Adds a shape with a material index; returns the shape's id.
    pub fn add_shape(&mut self, shape: Shape, material: u32) -> u32 {
        self.shapes.push(shape);
        self.shape_materials.push(material);
        (self.shapes.len() - 1) as u32
    }

    /// Adds a triangle mesh placed by `modelview` with a material index; returns the indices
    /// (in `mesh.triangles`) of the degenerate triangles left out ([`Meshes::add`]).
    ///
    /// # Errors
    ///
    /// Those of [`Meshes::add`], with nothing added: an [`InvalidShape`] when the normals or
    /// uvs are not one per position, then when an index is out of range, then when the store
    /// would outgrow `u32` indices.
    pub fn add_mesh(
        &mut self,
        modelview: &Transform,
        mesh: &MeshData,
        material: u32,
    ) -> Result<Vec<usize>, InvalidShape> {
        self.meshes.add(modelview, mesh, material)
    }
}

/// Why [`Scene::new`] refused its parts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SceneError {
    /// `shape_materials` does not have one entry per shape.
    MaterialCount {
        /// The number of shapes.
        shapes: usize,
        /// The number of material indices.
        materials: usize,
    },
    /// A shape or mesh triangle refers to a material that is not in `materials`.
    UnknownMaterial {
        /// The primitive's id (shapes first, then mesh triangles).
        shape: usize,
        /// The material index it names.
        material: u32,
    },
    /// More primitives (shapes and mesh triangles) than a `u32` id can name.
    TooManyShapes(usize),
}

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SceneError::MaterialCount { shapes, materials } => write!(
                f,
                "{shapes} shapes but {materials} material indices (one per shape is needed)"
            ),
            SceneError::UnknownMaterial { shape, material } => write!(
                f,
                "shape {shape} names material {material}, which does not exist"
            ),
            SceneError::TooManyShapes(n) => {
                write!(f, "{n} shapes and triangles are more than a u32 can name")
            }
        }
    }
}

impl std::error::Error for SceneError {}

/// A frozen scene, ready to render from any number of threads.
#[derive(Debug)]
pub struct Scene {
    parts: SceneParts,
    bvh: Bvh,
    /// Whether queries test triangles four at a time (see [`Scene::intersect`]): where the
    /// CPU can and the scene has triangles.
    triangles4: Option<Triangles4>,
}

/// The bytes a scene's geometry takes, for statistics.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SceneMemory {
    /// The shapes (their enum, and what they box).
    pub shapes: usize,
    /// The mesh store: vertices, normals, uvs, index triples.
    pub meshes: usize,
    /// The BVH: nodes and primitive indices.
    pub bvh: usize,
}

impl Scene {
    /// Freezes the parts and builds the BVH. The parts are checked first (in release builds
    /// too), so a scene that exists can always be rendered: one material index per shape, each
    /// naming a material.
    ///
    /// # Errors
    ///
    /// Checked in this order, before the BVH is built:
    /// - [`SceneError::MaterialCount`] when `shape_materials` does not have one entry per
    ///   shape.
    /// - [`SceneError::TooManyShapes`] when the shapes and mesh triangles together are more
    ///   than a `u32` id can name.
    /// - [`SceneError::UnknownMaterial`] for the first shape whose material index is not
    ///   below `materials.len()`, then for the first mesh triangle whose mesh's is not (its
    ///   primitive id counted after the shapes).
    pub fn new(parts: SceneParts) -> Result<Self, SceneError> {
        let (shapes, materials) = (parts.shapes.len(), parts.shape_materials.len());
        if shapes != materials {
            return Err(SceneError::MaterialCount { shapes, materials });
        }
        let triangles = parts.meshes.triangle_count();
        if shapes
            .checked_add(triangles)
            .is_none_or(|n| u32::try_from(n).is_err())
        {
            return Err(SceneError::TooManyShapes(shapes.saturating_add(triangles)));
        }
        if let Some((shape, &material)) = parts
            .shape_materials
            .iter()
            .enumerate()
            .find(|(_, &m)| m as usize >= parts.materials.len())
        {
            return Err(SceneError::UnknownMaterial { shape, material });
        }
        if parts
            .meshes
            .materials()
            .any(|m| m as usize >= parts.materials.len())
        {
            let (shape, material) = (0..triangles as u32)
                .map(|t| (t, parts.meshes.material(t)))
                .find(|&(_, m)| m as usize >= parts.materials.len())
                .map_or((shapes, u32::MAX), |(t, m)| (shapes + t as usize, m));
            return Err(SceneError::UnknownMaterial { shape, material });
        }
        let mut bounds: Vec<Aabb> = Vec::with_capacity(shapes + triangles);
        bounds.extend(parts.shapes.iter().map(Shape::bounds));
        let meshes = &parts.meshes;
        if triangles >= 4096 {
            use rayon::prelude::*;
            bounds.par_extend(
                (0..triangles as u32)
                    .into_par_iter()
                    .map(|t| meshes.bounds(t)),
            );
        } else {
            bounds.extend((0..triangles as u32).map(|t| meshes.bounds(t)));
        }
        let has_triangles =
            triangles > 0 || parts.shapes.iter().any(|s| matches!(s, Shape::Triangle(_)));
        // Triangles cost the SAH what they cost four at a time, on every CPU (the tree, and
        // so the order shadows through glass multiply in, does not depend on the CPU).
        let bvh = if parts.shapes.is_empty() {
            Bvh::build_in_fours(&bounds)
        } else {
            let mut costs: Vec<TestCost> = parts.shapes.iter().map(test_cost).collect();
            costs.resize(bounds.len(), TestCost::InFours);
            Bvh::build_with_costs(&bounds, &costs)
        };
        Ok(Self {
            parts,
            bvh,
            triangles4: has_triangles.then(Triangles4::detect).flatten(),
        })
    }

    /// The parts the scene was made of.
    pub fn parts(&self) -> &SceneParts {
        &self.parts
    }

    /// The shapes (primitive ids `0..shapes().len()`).
    pub fn shapes(&self) -> &[Shape] {
        &self.parts.shapes
    }

    /// The triangle meshes (primitive ids from `shapes().len()` on).
    pub fn meshes(&self) -> &Meshes {
        &self.parts.meshes
    }

    /// The number of primitives: shapes and mesh triangles.
    pub fn primitive_count(&self) -> usize {
        self.parts.shapes.len() + self.parts.meshes.triangle_count()
    }

    /// The bytes the geometry and the BVH take.
    pub fn memory(&self) -> SceneMemory {
        let shapes = self.parts.shapes.len() * std::mem::size_of::<Shape>()
            + self.parts.shape_materials.len() * 4;
        SceneMemory {
            shapes,
            meshes: self.parts.meshes.memory_bytes(),
            bvh: self.bvh.memory_bytes(),
        }
    }

    /// The material of primitive `id` (a shape or a mesh triangle).
    #[inline]
    pub fn material(&self, id: u32) -> &Material {
        let s = self.parts.shapes.len();
        let m = if (id as usize) < s {
            self.parts.shape_materials[id as usize]
        } else {
            self.parts.meshes.material(id - s as u32)
        };
        &self.parts.materials[m as usize]
    }

    /// The shading point of primitive `id` for the hit at `t` that [`Scene::intersect`]
    /// returned for this ray.
    pub fn surface(&self, id: u32, ray: &Ray, t: Real) -> SurfacePoint {
        self.surface_with(id, ray, t, true)
    }

    /// [`Scene::surface`]; `uv: false` says the texture coordinates are not needed (see
    /// [`Shape::surface_with`]).
    pub fn surface_with(&self, id: u32, ray: &Ray, t: Real, uv: bool) -> SurfacePoint {
        let s = self.parts.shapes.len();
        if (id as usize) < s {
            self.parts.shapes[id as usize].surface_with(ray, t, uv)
        } else {
            self.parts.meshes.surface(id - s as u32, ray, t)
        }
    }

    /// The nearest hit of primitive `id` in `(t_min, t_max)`; `tri` is the ray's shear for
    /// triangles ([`TriRay::new`]), made by the first triangle a query tests and kept for the
    /// others (a query that meets no triangle, a miss or a sphere scene, never makes it).
    #[inline(always)]
    fn hit(&self, id: u32, ray: &Ray, tri: &LazyTriRay, t_min: Real, t_max: Real) -> Option<Real> {
        let s = self.parts.shapes.len();
        if (id as usize) < s {
            match &self.parts.shapes[id as usize] {
                Shape::Triangle(t) => t.intersect_sheared(tri.get(ray), t_min, t_max),
                shape => shape.intersect(ray, t_min, t_max),
            }
        } else {
            self.parts
                .meshes
                .intersect_sheared(id - s as u32, tri.get(ray), t_min, t_max)
        }
    }

    /// How many times primitive `id` crosses the ray in `(t_min, t_max)`.
    #[inline]
    fn crossings(&self, id: u32, ray: &Ray, tri: &LazyTriRay, t_min: Real, t_max: Real) -> u32 {
        let s = self.parts.shapes.len();
        if (id as usize) < s {
            match &self.parts.shapes[id as usize] {
                Shape::Triangle(t) => {
                    u32::from(t.intersect_sheared(tri.get(ray), t_min, t_max).is_some())
                }
                shape => shape.crossings(ray, t_min, t_max),
            }
        } else {
            u32::from(self.hit(id, ray, tri, t_min, t_max).is_some())
        }
    }

    /// The material of primitive `id` with its texture applied at `uv` (GL's MODULATE of the
    /// ambient and diffuse colours, alpha included).
    #[inline]
    pub fn material_at(&self, id: u32, uv: crate::math::Vec2) -> Material {
        self.textured(self.material(id), uv)
    }

    /// `material` (one of this scene's) with its texture applied at `uv`, as
    /// [`Scene::material_at`] does: for a caller that has looked the material up already.
    #[inline]
    pub fn textured(&self, material: &Material, uv: crate::math::Vec2) -> Material {
        let mut m = *material;
        if let Some(t) = m.texture.and_then(|t| self.parts.textures.get(t as usize)) {
            let c = t.sample(uv);
            m.diffuse *= c;
            m.ambient = (m.ambient.truncate() * c.truncate()).extend(m.ambient.w);
        }
        m
    }

    /// The camera.
    pub fn camera(&self) -> &Camera {
        &self.parts.camera
    }

    /// The bounds of all primitives.
    pub fn bounds(&self) -> Aabb {
        self.bvh.bounds()
    }

    /// The number of BVH nodes.
    pub fn bvh_nodes(&self) -> usize {
        self.bvh.node_count()
    }

    /// The depth of the BVH's deepest leaf.
    pub fn bvh_depth(&self) -> usize {
        self.bvh.depth()
    }

    /// [`Scene::intersect`] that also counts the shape tests it made (for statistics).
    pub fn intersect_counting(
        &self,
        ray: &Ray,
        t_min: Real,
        t_max: Real,
        tests: &mut u64,
    ) -> Option<(u32, Real)> {
        let tri = LazyTriRay::default();
        self.bvh.closest(ray, t_min, t_max, |i, limit| {
            *tests += 1;
            self.hit(i, ray, &tri, t_min, limit)
        })
    }

    /// Closest hit through the BVH: the primitive id (see the module docs: a shape, or a
    /// mesh triangle after the shapes) and `t` in `(t_min, t_max)`. Where the CPU has AVX, a
    /// leaf's triangles (of meshes and standalone) are tested four at a time, with the same
    /// arithmetic as one at a time, so the same hits at the same bits.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_min: Real, t_max: Real) -> Option<(u32, Real)> {
        let tri = LazyTriRay::default();
        match self.triangles4 {
            Some(simd) => self
                .bvh
                .closest_by_leaf(ray, t_min, t_max, |leaf, nearest| {
                    self.in_fours(
                        simd,
                        leaf,
                        ray,
                        &tri,
                        t_min,
                        nearest,
                        |nearest| nearest.reach(),
                        |nearest, i| {
                            if let Some(t) = self.hit(i, ray, &tri, t_min, nearest.reach()) {
                                nearest.offer(i, t);
                            }
                            Visit::Continue
                        },
                        |nearest, i, t| {
                            nearest.offer(i, t);
                            Visit::Continue
                        },
                    );
                }),
            None => self.bvh.closest(ray, t_min, t_max, |i, limit| {
                self.hit(i, ray, &tri, t_min, limit)
            }),
        }
    }

    /// Tests the primitives of a BVH leaf in their order, runs of triangles (of meshes and
    /// standalone) four at a time: `alone(state, i)` tests primitive `i` by itself (every
    /// shape but a triangle, and a triangle with no other next to it), and a group of four
    /// is tested below `reach(state)` (the last group of a run filled up with copies of its
    /// last triangle, whose lanes are ignored) and `hit(state, i, t)` told each hit, in
    /// order. Stops when either says stop, and says so.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn in_fours<S>(
        &self,
        simd: Triangles4,
        leaf: &[u32],
        ray: &Ray,
        tri: &LazyTriRay,
        t_min: Real,
        state: &mut S,
        reach: impl Fn(&S) -> Real,
        mut alone: impl FnMut(&mut S, u32) -> Visit,
        mut hit: impl FnMut(&mut S, u32, Real) -> Visit,
    ) -> Visit {
        static NOWHERE: Vec3 = Vec3::ZERO;
        let shapes = self.parts.shapes.len();
        let mut group: Corners4 = [[&NOWHERE; 4]; 3];
        let mut ids = [0u32; 4];
        let mut n = 0;
        // Tests the `n` triangles gathered in `group` and `ids`; returns on a stop.
        macro_rules! flush {
            () => {
                if n == 1 {
                    if alone(state, ids[0]) == Visit::Stop {
                        return Visit::Stop;
                    }
                } else if n > 1 {
                    for c in 0..3 {
                        for j in n..4 {
                            group[c][j] = group[c][n - 1];
                        }
                    }
                    let (mask, t) = simd.hit(&group, tri.get(ray), t_min, reach(state));
                    for j in 0..n {
                        if mask & (1 << j) != 0 && hit(state, ids[j], t[j]) == Visit::Stop {
                            return Visit::Stop;
                        }
                    }
                }
            };
        }
        for &i in leaf {
            let corners = match self.parts.shapes.get(i as usize) {
                None => self.parts.meshes.corners(i - shapes as u32),
                Some(Shape::Triangle(t)) => t.corners(),
                Some(_) => {
                    flush!();
                    n = 0;
                    if alone(state, i) == Visit::Stop {
                        return Visit::Stop;
                    }
                    continue;
                }
            };
            for c in 0..3 {
                group[c][n] = corners[c];
            }
            ids[n] = i;
            n += 1;
            if n == 4 {
                flush!();
                n = 0;
            }
        }
        flush!();
        Visit::Continue
    }

    /// Closest hit by testing every primitive: the reference the BVH is tested against.
    pub fn intersect_reference(&self, ray: &Ray, t_min: Real, t_max: Real) -> Option<(u32, Real)> {
        let tri = LazyTriRay::default();
        list::closest(self.primitive_count(), t_max, |i, limit| {
            self.hit(i, ray, &tri, t_min, limit)
        })
    }

    /// The fraction of light that passes along the ray in `(t_min, t_max)`, per colour channel:
    /// the product of `transmission · filter` of every surface crossing (a closed glass sphere
    /// counts twice), 0 as soon as an opaque shape is in the way. Bending is ignored (no
    /// caustics), as in Whitted's model.
    #[inline]
    pub fn transmittance(&self, ray: &Ray, t_min: Real, t_max: Real) -> Vec3 {
        let mut factor = Vec3::ONE;
        let tri = LazyTriRay::default();
        match self.triangles4 {
            Some(simd) => self.shadow_in_fours(
                simd,
                ray,
                &tri,
                (t_min, t_max),
                &mut factor,
                |factor, i| self.pass(i, ray, &tri, t_min, t_max, factor),
                |factor, i, _| self.absorb(i, 1, factor),
            ),
            None => self.bvh.visit_ordered(ray, t_min, t_max, |i| {
                self.pass(i, ray, &tri, t_min, t_max, &mut factor)
            }),
        };
        factor
    }

    /// [`Scene::transmittance`] by testing every shape.
    pub fn transmittance_reference(&self, ray: &Ray, t_min: Real, t_max: Real) -> Vec3 {
        let mut factor = Vec3::ONE;
        let tri = LazyTriRay::default();
        list::visit_all(self.primitive_count(), |i| {
            self.pass(i, ray, &tri, t_min, t_max, &mut factor)
        });
        factor
    }

    /// Whether anything blocks the ray in `(t_min, t_max)` (any hit, transmitting or not):
    /// the BVH walks nearest child first and stops at the first hit it meets.
    pub fn occluded(&self, ray: &Ray, t_min: Real, t_max: Real) -> bool {
        let tri = LazyTriRay::default();
        let blocks = |i: u32| {
            if self.hit(i, ray, &tri, t_min, t_max).is_some() {
                Visit::Stop
            } else {
                Visit::Continue
            }
        };
        match self.triangles4 {
            Some(simd) => self.shadow_in_fours(
                simd,
                ray,
                &tri,
                (t_min, t_max),
                &mut (),
                |_, i| blocks(i),
                |_, _, _| Visit::Stop,
            ),
            None => self.bvh.visit_ordered(ray, t_min, t_max, blocks),
        }
    }

    /// The walk of a shadow query ([`Scene::transmittance`], [`Scene::occluded`]) where
    /// triangles are tested four at a time: every leaf the ray reaches in `(t_min, t_max)`,
    /// nearest first, through [`Scene::in_fours`] with `t_max` as the reach. True when
    /// stopped.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn shadow_in_fours<S>(
        &self,
        simd: Triangles4,
        ray: &Ray,
        tri: &LazyTriRay,
        (t_min, t_max): (Real, Real),
        state: &mut S,
        mut alone: impl FnMut(&mut S, u32) -> Visit,
        mut hit: impl FnMut(&mut S, u32, Real) -> Visit,
    ) -> bool {
        self.bvh.visit_ordered_by_leaf(ray, t_min, t_max, |leaf| {
            self.in_fours(
                simd,
                leaf,
                ray,
                tri,
                t_min,
                state,
                |_| t_max,
                &mut alone,
                &mut hit,
            )
        })
    }

    /// One primitive of a shadow ray's walk: its crossings first (most primitives the walk
    /// meets are missed, and then the material is not needed), then 0 and stop for an opaque
    /// one, or the factor times `transmission · filter` per crossing. A crossing exists
    /// exactly when the closest-hit test finds a hit (the same roots), so this is the test
    /// an opaque shape would get.
    #[inline]
    fn pass(
        &self,
        i: u32,
        ray: &Ray,
        tri: &LazyTriRay,
        t_min: Real,
        t_max: Real,
        factor: &mut Vec3,
    ) -> Visit {
        match self.crossings(i, ray, tri, t_min, t_max) {
            0 => Visit::Continue,
            n => self.absorb(i, n, factor),
        }
    }

    /// The second half of [`Scene::pass`]: primitive `i` crosses the shadow ray `n` times
    /// (`n` > 0).
    #[inline]
    fn absorb(&self, i: u32, n: u32, factor: &mut Vec3) -> Visit {
        let m = self.material(i);
        let t = m.transmission_weight().min(Vec3::ONE);
        if m.transmission <= 0.0 || t == Vec3::ZERO {
            *factor = Vec3::ZERO;
            return Visit::Stop;
        }
        let n = n as i32;
        *factor *= Vec3::new(t.x.powi(n), t.y.powi(n), t.z.powi(n));
        if *factor == Vec3::ZERO {
            Visit::Stop
        } else {
            Visit::Continue
        }
    }
}

/// A query's [`TriRay`], made when its first triangle is tested (`get`) and kept for the
/// rest of the query.
#[derive(Default)]
struct LazyTriRay(std::cell::OnceCell<TriRay>);

impl LazyTriRay {
    /// The shear of `ray` (always the query's ray).
    #[inline(always)]
    fn get(&self, ray: &Ray) -> &TriRay {
        self.0.get_or_init(|| TriRay::new(ray))
    }
}

/// What testing a shape costs relative to a (mesh) triangle, for the BVH's SAH
/// ([`Bvh::build_with_costs`]): a triangle is tested four at a time with its leaf's other
/// triangles (as a mesh's are), a polygon walks its vertices after a plane test, a box and a
/// cone transform the ray first. Rough figures from callgrind counts of the tests, so that
/// dear shapes end in smaller leaves; they change only how the tree is cut, never a result.
fn test_cost(shape: &Shape) -> TestCost {
    match shape {
        Shape::Sphere(_) => TestCost::Alone(1.0),
        Shape::Triangle(_) => TestCost::InFours,
        Shape::Polygon(p) => TestCost::Alone(1.0 + 0.5 * p.vertices().len() as Real),
        Shape::Box(_) | Shape::Cone(_) => TestCost::Alone(2.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Transform, Vec3};
    use crate::shape::Sphere;

    fn sphere() -> Shape {
        Shape::Sphere(Sphere::new(&Transform::IDENTITY, Vec3::ZERO, 1.0).unwrap())
    }

    #[test]
    fn mismatched_parts_are_refused_not_rendered() {
        let mut parts = SceneParts::default();
        let m = parts.add_material(Material::default());
        parts.add_shape(sphere(), m);
        assert!(Scene::new(parts.clone()).is_ok());
        let mut missing = parts.clone();
        missing.shapes.push(sphere());
        assert_eq!(
            Scene::new(missing).unwrap_err(),
            SceneError::MaterialCount {
                shapes: 2,
                materials: 1
            }
        );
        let mut dangling = parts;
        dangling.shape_materials[0] = 7;
        let err = Scene::new(dangling).unwrap_err();
        assert_eq!(
            err,
            SceneError::UnknownMaterial {
                shape: 0,
                material: 7
            }
        );
        assert!(err.to_string().contains("material 7"));
    }

    #[test]
    fn statistics_of_the_tree_and_of_a_query() {
        let mut parts = SceneParts::default();
        let m = parts.add_material(Material::default());
        for k in 0..32 {
            let s = Sphere::new(
                &Transform::IDENTITY,
                Vec3::new(3.0 * k as Real, 0.0, 0.0),
                1.0,
            );
            parts.add_shape(Shape::Sphere(s.unwrap()), m);
        }
        let scene = Scene::new(parts).unwrap();
        assert!(
            scene.bvh_depth() >= 1,
            "32 spheres need two levels of 8-wide nodes"
        );
        assert!(scene.bvh_depth() < scene.bvh_nodes());
        let mut tests = 0;
        let ray = Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::new(0.0, 0.0, -1.0));
        let hit = scene.intersect_counting(&ray, 0.0, Real::INFINITY, &mut tests);
        assert_eq!(hit, scene.intersect(&ray, 0.0, Real::INFINITY));
        assert!(
            (1..8).contains(&tests),
            "{tests} tests: the BVH skips far spheres"
        );
    }

    /// The four-at-a-time queries answer what the one-at-a-time ones do, bit for bit
    /// (transmittance too: the factors are multiplied in the same order): standalone and
    /// mesh triangles, some coincident (ties), some glass, beside spheres in the same leaves.
    #[test]
    fn queries_in_fours_equal_queries_one_at_a_time() {
        use crate::shape::{Triangle, TriangleAttributes};
        let mut parts = SceneParts::default();
        let glass = parts.add_material(Material {
            transmission: 0.7,
            filter: Vec3::new(1.0, 0.8, 0.6),
            ..Material::default()
        });
        let tinted = parts.add_material(Material {
            transmission: 0.9,
            filter: Vec3::new(0.3, 0.9, 0.7),
            ..Material::default()
        });
        let opaque = parts.add_material(Material::default());
        let mut d = MeshData::default();
        let n = 12u32;
        for y in 0..=n {
            for x in 0..=n {
                let (fx, fy) = (x as Real, y as Real);
                d.positions
                    .push(Vec3::new(fx, fy, (fx * 1.3).sin() * (fy * 0.7).cos()));
            }
        }
        for y in 0..n {
            for x in 0..n {
                let i = y * (n + 1) + x;
                d.triangles.push([i, i + 1, i + n + 2]);
                d.triangles.push([i, i + n + 2, i + n + 1]);
            }
        }
        parts.add_mesh(&Transform::IDENTITY, &d, glass).unwrap();
        // The same mesh again, above (glass above glass), and its first triangles once more
        // as standalone triangles (coincident: ties) and some spheres among them.
        let up = Transform::new(crate::math::Mat4::from_translation(Vec3::Z * 1.5)).unwrap();
        parts.add_mesh(&up, &d, tinted).unwrap();
        for (k, t) in d.triangles.iter().take(40).enumerate() {
            let p = t.map(|i| d.positions[i as usize]);
            let tri = Triangle::new(&Transform::IDENTITY, p, TriangleAttributes::default());
            let m = [glass, tinted, opaque][k % 3];
            parts.add_shape(Shape::Triangle(tri.unwrap()), m);
            if k % 5 == 0 {
                let s = Sphere::new(&Transform::IDENTITY, p[0] + Vec3::Z * 0.2, 0.3).unwrap();
                parts.add_shape(Shape::Sphere(s), glass);
            }
        }
        let mut scene = Scene::new(parts).unwrap();
        let Some(simd) = scene.triangles4 else {
            eprintln!("skipped: this CPU tests triangles one at a time only");
            return;
        };
        let mut seed = 0x1234_5678_9ABC_DEF1u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as Real / (1u64 << 53) as Real
        };
        let (mut hits, mut shadowed) = (0, 0);
        for k in 0..4000 {
            let o = Vec3::new(next() * 14.0 - 1.0, next() * 14.0 - 1.0, 4.0 + next() * 4.0);
            let aim = if k % 2 == 0 {
                // A vertex: through shared corners and edges.
                let i = (next() * d.positions.len() as Real) as usize;
                d.positions[i.min(d.positions.len() - 1)]
            } else {
                Vec3::new(next() * 12.0, next() * 12.0, next() * 2.0 - 1.0)
            };
            let ray = Ray::new(o, (aim - o).normalize());
            let t_max = (aim - o).length() * if k % 3 == 0 { 1.5 } else { 0.999 };
            scene.triangles4 = Some(simd);
            let a = (
                scene.intersect(&ray, 0.0, Real::INFINITY),
                scene.occluded(&ray, 0.0, t_max),
                scene.transmittance(&ray, 0.0, t_max),
            );
            scene.triangles4 = None;
            let b = (
                scene.intersect(&ray, 0.0, Real::INFINITY),
                scene.occluded(&ray, 0.0, t_max),
                scene.transmittance(&ray, 0.0, t_max),
            );
            assert_eq!(a.0, b.0, "closest hit of {ray:?}");
            assert_eq!(a.1, b.1, "occlusion of {ray:?}");
            assert_eq!(
                a.2.to_array().map(Real::to_bits),
                b.2.to_array().map(Real::to_bits)
            );
            hits += usize::from(a.0.is_some());
            shadowed += usize::from(a.2 != Vec3::ONE && a.2 != Vec3::ZERO);
        }
        assert!(
            hits > 2000 && shadowed > 500,
            "{hits} hits, {shadowed} through glass"
        );
    }
}
