//! Triangle meshes: shared vertices and index triples, instead of one [`Shape`](super::Shape)
//! per triangle.
//!
//! A [`MeshData`] is what a user or a loader hands over (object space, one index per corner
//! naming a position and, where given, its normal and texture coordinates). [`Meshes`] is the
//! store of a scene: all its meshes' world-space positions, unit normals and uvs in shared
//! arrays, the index triples after them, and per mesh its first triangle, its vertex arrays'
//! offsets and its material. A triangle costs 12 bytes of indices plus its share of the
//! vertices (about half a vertex per triangle in a closed mesh); nothing is precomputed per
//! triangle. The intersection and surface are those of [`Triangle`](super::Triangle) (the same
//! functions), so a mesh renders the same bits as its triangles made one by one.
//!
//! ```
//! use srt_core::math::{Ray, Real, Transform, Vec3};
//! use srt_core::shape::{MeshData, Meshes};
//! let quad = MeshData {
//!     positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
//!     triangles: vec![[0, 1, 2], [0, 2, 3]],
//!     ..MeshData::default()
//! };
//! let mut meshes = Meshes::default();
//! let dropped = meshes.add(&Transform::IDENTITY, &quad, 0).unwrap();
//! assert!(dropped.is_empty());
//! let ray = Ray::new(Vec3::new(0.25, 0.75, 1.0), Vec3::new(0.0, 0.0, -1.0));
//! assert_eq!(meshes.intersect(1, &ray, 0.0, Real::INFINITY), Some(1.0));
//! assert_eq!(meshes.intersect(0, &ray, 0.0, Real::INFINITY), None);
//! ```

use super::triangle::{has_area, hit, hit_sheared, surface, TriRay};
use super::{InvalidShape, SurfacePoint};
use crate::math::{Aabb, Ray, Real, Transform, Vec2, Vec3};

/// A triangle mesh as given: object-space positions, optional per-position normals and
/// texture coordinates (as many as positions), and counter-clockwise index triples.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshData {
    /// Vertex positions (object space).
    pub positions: Vec<Vec3>,
    /// One normal per position (object space), for smooth shading; `None` shades flat.
    pub normals: Option<Vec<Vec3>>,
    /// One texture coordinate per position.
    pub uvs: Option<Vec<Vec2>>,
    /// Triangles: three indices into `positions` each, counter-clockwise seen from the front.
    pub triangles: Vec<[u32; 3]>,
}

/// One mesh of the store: where its triangles and vertex data begin, and its material.
#[derive(Clone, Copy, Debug, PartialEq)]
struct MeshRange {
    first_triangle: u32,
    first_vertex: u32,
    /// Where its normals begin in `normals` (they follow its vertices one to one).
    normals: Option<u32>,
    /// Where its uvs begin in `uvs`.
    uvs: Option<u32>,
    material: u32,
}

/// The triangle meshes of a scene in one store (see the module docs). Triangles are numbered
/// from 0 across all meshes, in the order the meshes were added.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Meshes {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    uvs: Vec<Vec2>,
    triangles: Vec<[u32; 3]>,
    meshes: Vec<MeshRange>,
}

impl Meshes {
    /// Adds `data` placed by `modelview`, with material index `material`. The triangles that
    /// [`Triangle::new`](super::Triangle::new) would refuse (non-finite or zero-area in world
    /// space, a zero or non-finite normal, non-finite texture coordinates) are left out, and
    /// their indices in `data.triangles` returned.
    ///
    /// # Errors
    ///
    /// An [`InvalidShape`], with nothing added, checked in this order:
    /// - when `data.normals` or `data.uvs` is given and not one per position;
    /// - when a triangle's index is not below `data.positions.len()`;
    /// - when the store's vertices or triangles would be more than `u32` indices can name.
    pub fn add(
        &mut self,
        modelview: &Transform,
        data: &MeshData,
        material: u32,
    ) -> Result<Vec<usize>, InvalidShape> {
        let n = data.positions.len();
        if data.normals.as_ref().is_some_and(|v| v.len() != n)
            || data.uvs.as_ref().is_some_and(|v| v.len() != n)
        {
            return Err(InvalidShape::new(
                "a mesh needs as many normals and texture coordinates as positions",
            ));
        }
        if data.triangles.iter().flatten().any(|&i| i as usize >= n) {
            return Err(InvalidShape::new(
                "a mesh triangle names a vertex it does not have",
            ));
        }
        let fits = |have: usize, more: usize| {
            have.checked_add(more)
                .is_some_and(|t| u32::try_from(t).is_ok())
        };
        if !fits(self.positions.len(), n) || !fits(self.triangles.len(), data.triangles.len()) {
            return Err(InvalidShape::new(
                "a mesh store holds at most 2^32 - 1 vertices",
            ));
        }
        let positions: Vec<Vec3> = data.positions.iter().map(|&p| modelview.point(p)).collect();
        let normals: Option<Vec<Vec3>> = data.normals.as_ref().map(|v| {
            v.iter()
                .map(|&m| modelview.normal(m).normalize_or_zero())
                .collect()
        });
        let good_normal = |i: u32| {
            normals.as_ref().is_none_or(|v| {
                let m = v[i as usize];
                m != Vec3::ZERO && m.is_finite()
            })
        };
        let good_uv = |i: u32| data.uvs.as_ref().is_none_or(|v| v[i as usize].is_finite());
        let mut dropped = Vec::new();
        let base = self.positions.len() as u32;
        let mut kept = Vec::with_capacity(data.triangles.len());
        for (k, t) in data.triangles.iter().enumerate() {
            let p = t.map(|i| positions[i as usize]);
            if has_area(&p) && t.iter().all(|&i| good_normal(i) && good_uv(i)) {
                kept.push(t.map(|i| base + i));
            } else {
                dropped.push(k);
            }
        }
        let range = MeshRange {
            first_triangle: self.triangles.len() as u32,
            first_vertex: base,
            normals: normals.as_ref().map(|_| self.normals.len() as u32),
            uvs: data.uvs.as_ref().map(|_| self.uvs.len() as u32),
            material,
        };
        self.positions.extend(positions);
        if let Some(v) = normals {
            self.normals.extend(v);
        }
        if let Some(v) = &data.uvs {
            self.uvs.extend_from_slice(v);
        }
        self.triangles.extend(kept);
        self.meshes.push(range);
        Ok(dropped)
    }

    /// The number of triangles in all meshes.
    #[inline]
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The number of meshes.
    pub fn mesh_count(&self) -> usize {
        self.meshes.len()
    }

    /// The bytes the store takes (for statistics).
    pub fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        self.positions.len() * size_of::<Vec3>()
            + self.normals.len() * size_of::<Vec3>()
            + self.uvs.len() * size_of::<Vec2>()
            + self.triangles.len() * size_of::<[u32; 3]>()
            + self.meshes.len() * size_of::<MeshRange>()
    }

    /// The mesh that triangle `tri` belongs to.
    #[inline]
    fn mesh_of(&self, tri: u32) -> &MeshRange {
        let k = self.meshes.partition_point(|m| m.first_triangle <= tri);
        &self.meshes[k.saturating_sub(1)]
    }

    /// The material index of triangle `tri`.
    #[inline]
    pub fn material(&self, tri: u32) -> u32 {
        self.mesh_of(tri).material
    }

    /// The material indices of the meshes, in the order they were added.
    pub fn materials(&self) -> impl Iterator<Item = u32> + '_ {
        self.meshes.iter().map(|m| m.material)
    }

    /// The world-space vertices of triangle `tri`.
    #[inline(always)]
    pub fn vertices(&self, tri: u32) -> [Vec3; 3] {
        self.triangles[tri as usize].map(|i| self.positions[i as usize])
    }

    /// The world-space vertices of triangle `tri` where the store keeps them (for a test of
    /// several triangles at once).
    #[inline(always)]
    pub(crate) fn corners(&self, tri: u32) -> [&Vec3; 3] {
        self.triangles[tri as usize].map(|i| &self.positions[i as usize])
    }

    /// The nearest hit of triangle `tri` in `(t_min, t_max)`.
    #[inline]
    pub fn intersect(&self, tri: u32, ray: &Ray, t_min: Real, t_max: Real) -> Option<Real> {
        hit(&self.vertices(tri), ray, t_min, t_max).map(|h| h.0)
    }

    /// [`Meshes::intersect`] with the ray's shear made once per query (the same bits).
    #[inline(always)]
    pub(crate) fn intersect_sheared(
        &self,
        tri: u32,
        ray: &TriRay,
        t_min: Real,
        t_max: Real,
    ) -> Option<Real> {
        hit_sheared(&self.vertices(tri), ray, t_min, t_max).map(|h| h.0)
    }

    /// The surface of triangle `tri` at the `t` that [`Meshes::intersect`] returned.
    pub fn surface(&self, tri: u32, ray: &Ray, t: Real) -> SurfacePoint {
        let m = self.mesh_of(tri);
        let idx = self.triangles[tri as usize];
        let local = |i: u32| (i - m.first_vertex) as usize;
        let normals = m
            .normals
            .map(|b| idx.map(|i| self.normals[b as usize + local(i)]));
        let uvs = m.uvs.map(|b| idx.map(|i| self.uvs[b as usize + local(i)]));
        surface(&self.vertices(tri), normals, uvs, ray, t)
    }

    /// The world bounds of triangle `tri`.
    #[inline]
    pub fn bounds(&self, tri: u32) -> Aabb {
        Aabb::from_points(self.vertices(tri))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::{Triangle, TriangleAttributes};

    fn grid(n: u32, normals: bool, uvs: bool) -> MeshData {
        let mut d = MeshData::default();
        for y in 0..=n {
            for x in 0..=n {
                let (fx, fy) = (x as Real / n as Real, y as Real / n as Real);
                d.positions
                    .push(Vec3::new(fx, fy, (fx * 3.0).sin() * (fy * 2.0).cos() * 0.2));
            }
        }
        if normals {
            d.normals = Some(
                d.positions
                    .iter()
                    .map(|p| Vec3::new(-p.x * 0.3, p.y * 0.2, 1.0))
                    .collect(),
            );
        }
        if uvs {
            d.uvs = Some(d.positions.iter().map(|p| Vec2::new(p.x, p.y)).collect());
        }
        for y in 0..n {
            for x in 0..n {
                let i = y * (n + 1) + x;
                d.triangles.push([i, i + 1, i + n + 2]);
                d.triangles.push([i, i + n + 2, i + n + 1]);
            }
        }
        d
    }

    /// A mesh gives the same bits as its triangles made one by one, under a modelview.
    #[test]
    fn mesh_triangles_equal_standalone_triangles() {
        use crate::math::Mat4;
        let mv = Transform::new(
            Mat4::from_translation(Vec3::new(0.1, -0.2, 0.3))
                * Mat4::from_rotation_y(0.3)
                * Mat4::from_scale(Vec3::new(2.0, 1.0, 0.5)),
        )
        .unwrap();
        for (normals, uvs) in [(false, false), (true, true), (true, false)] {
            let d = grid(6, normals, uvs);
            let mut meshes = Meshes::default();
            assert!(meshes.add(&mv, &d, 3).unwrap().is_empty());
            for (k, t) in d.triangles.iter().enumerate() {
                let one = Triangle::new(
                    &mv,
                    t.map(|i| d.positions[i as usize]),
                    TriangleAttributes {
                        normals: d.normals.as_ref().map(|n| t.map(|i| n[i as usize])),
                        uvs: d.uvs.as_ref().map(|u| t.map(|i| u[i as usize])),
                    },
                )
                .unwrap();
                let c = one.bounds().center();
                let ray = Ray::new(c + Vec3::new(0.01, 0.02, 3.0), Vec3::new(0.0, 0.0, -1.0));
                let a = meshes.intersect(k as u32, &ray, 0.0, Real::INFINITY);
                let b = one.intersect(&ray, 0.0, Real::INFINITY);
                assert_eq!(a, b);
                if let Some(t) = a {
                    assert_eq!(meshes.surface(k as u32, &ray, t), one.surface(&ray, t));
                }
                assert_eq!(meshes.bounds(k as u32), one.bounds());
                assert_eq!(meshes.material(k as u32), 3);
            }
        }
    }

    #[test]
    fn degenerate_triangles_are_left_out_and_bad_indices_refused() {
        let mut d = grid(2, true, false);
        d.triangles.push([0, 1, 0]); // two corners the same: no area
        d.normals.as_mut().unwrap()[8] = Vec3::ZERO; // the last vertex's normal
        let mut meshes = Meshes::default();
        let dropped = meshes.add(&Transform::IDENTITY, &d, 0).unwrap();
        // Vertex 8 is used by the last cell's triangles, 6 ([4, 5, 8]) and 7 ([4, 8, 7]).
        assert_eq!(dropped, vec![6, 7, 8]);
        assert_eq!(meshes.triangle_count(), 6);
        let mut bad = grid(1, false, false);
        bad.triangles.push([0, 1, 4]);
        assert!(meshes.add(&Transform::IDENTITY, &bad, 1).is_err());
        bad.triangles.pop();
        bad.uvs = Some(vec![Vec2::ZERO]);
        assert!(meshes.add(&Transform::IDENTITY, &bad, 1).is_err());
        assert_eq!(meshes.mesh_count(), 1, "a refused mesh adds nothing");
    }

    #[test]
    fn triangles_of_later_meshes_find_their_mesh() {
        let mut meshes = Meshes::default();
        meshes
            .add(&Transform::IDENTITY, &grid(1, false, true), 0)
            .unwrap();
        meshes
            .add(&Transform::IDENTITY, &grid(2, true, false), 1)
            .unwrap();
        meshes
            .add(&Transform::IDENTITY, &grid(1, false, false), 2)
            .unwrap();
        let m: Vec<u32> = (0..meshes.triangle_count() as u32)
            .map(|t| meshes.material(t))
            .collect();
        assert_eq!(m, [0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 2, 2]);
        assert!(meshes.memory_bytes() > 12 * 12);
    }
}
