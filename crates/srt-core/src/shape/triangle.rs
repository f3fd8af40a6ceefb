use super::{first_non_finite, InvalidShape, SurfacePoint};
use crate::math::{Aabb, Ray, Real, Transform, Vec2, Vec3, ROUNDING_NOISE};

/// Optional per-vertex data of a triangle.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct TriangleAttributes {
    /// Object-space vertex normals (for smooth shading); transformed to world at creation.
    pub normals: Option<[Vec3; 3]>,
    /// Texture coordinates.
    pub uvs: Option<[Vec2; 3]>,
}

/// A triangle, counter-clockwise front, with optional per-vertex normals and texture
/// coordinates. The test is Woop, Benthin and Wald's watertight one (JCGT 2013): a ray through
/// an edge shared by two triangles hits at least one of them. Where vertex normals are given,
/// the geometric normal is turned to the side they point to.
#[derive(Clone, Debug, PartialEq)]
pub struct Triangle {
    p: [Vec3; 3],
    attributes: Option<Box<TriangleAttributes>>,
}

impl Triangle {
    /// A triangle from object-space vertices and optional attributes under `modelview`.
    ///
    /// # Errors
    /// [`InvalidShape`] when a vertex is not finite (naming it), when twice the area is not
    /// above [`ROUNDING_NOISE`] times the squared size of its bounds, when a vertex normal is
    /// zero or not finite after the transform, or when a texture coordinate is not finite (each
    /// naming the vertex).
    pub fn new(
        modelview: &Transform,
        p: [Vec3; 3],
        attributes: TriangleAttributes,
    ) -> Result<Self, InvalidShape> {
        let p = p.map(|v| modelview.point(v));
        if let Some(i) = first_non_finite(&p) {
            return Err(InvalidShape::new("triangle vertices must be finite").at_vertex(i));
        }
        let size = Aabb::from_points(p).extent().max_element();
        let area2 = (p[1] - p[0]).cross(p[2] - p[0]).length();
        if !(area2 > ROUNDING_NOISE * size * size) {
            return Err(InvalidShape::new("triangle has zero area"));
        }
        let normals = match attributes.normals {
            None => None,
            Some(n) => {
                let n = n.map(|n| modelview.normal(n).normalize_or_zero());
                if let Some(i) = n.iter().position(|n| *n == Vec3::ZERO || !n.is_finite()) {
                    return Err(InvalidShape::new(
                        "triangle vertex normals must be non-zero and finite",
                    )
                    .at_vertex(i));
                }
                Some(n)
            }
        };
        if let Some(uv) = attributes.uvs {
            if let Some(i) = uv.iter().position(|t| !t.is_finite()) {
                return Err(
                    InvalidShape::new("triangle texture coordinates must be finite").at_vertex(i),
                );
            }
        }
        let attributes = TriangleAttributes {
            normals,
            uvs: attributes.uvs,
        };
        let attributes =
            (attributes != TriangleAttributes::default()).then(|| Box::new(attributes));
        Ok(Self { p, attributes })
    }

    /// The world-space vertices.
    pub fn vertices(&self) -> [Vec3; 3] {
        self.p
    }

    /// The world-space vertices where they are kept (for a test of several triangles at once).
    #[inline(always)]
    pub(crate) fn corners(&self) -> [&Vec3; 3] {
        [&self.p[0], &self.p[1], &self.p[2]]
    }

    /// The watertight test: `(t, b0, b1, b2)` for a hit in `(t_min, t_max)`.
    #[inline]
    fn hit(&self, ray: &Ray, t_min: Real, t_max: Real) -> Option<(Real, Real, Real, Real)> {
        hit(&self.p, ray, t_min, t_max)
    }

    /// The nearest hit in `(t_min, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_min: Real, t_max: Real) -> Option<Real> {
        self.hit(ray, t_min, t_max).map(|h| h.0)
    }

    /// [`Triangle::intersect`] with the ray's shear made once per query (the same bits).
    #[inline(always)]
    pub(crate) fn intersect_sheared(&self, ray: &TriRay, t_min: Real, t_max: Real) -> Option<Real> {
        hit_sheared(&self.p, ray, t_min, t_max).map(|h| h.0)
    }

    /// The surface at `t`, with interpolated normal and texture coordinates.
    pub fn surface(&self, ray: &Ray, t: Real) -> SurfacePoint {
        let attr = self.attributes.as_deref();
        surface(
            &self.p,
            attr.and_then(|a| a.normals),
            attr.and_then(|a| a.uvs),
            ray,
            t,
        )
    }

    /// World bounds.
    pub fn bounds(&self) -> Aabb {
        Aabb::from_points(self.p)
    }
}

/// The part of Woop, Benthin and Wald's watertight test that depends on the ray only: the
/// axis the ray moves along most (`kz`), the two others (swapped for a negative `kz`
/// direction, to keep the winding) and the shear. Made once per query and shared by every
/// triangle the query tests, so that a triangle test is only its own arithmetic.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TriRay {
    pub(crate) origin: Vec3,
    pub(crate) kx: usize,
    pub(crate) ky: usize,
    pub(crate) kz: usize,
    pub(crate) sx: Real,
    pub(crate) sy: Real,
    pub(crate) sz: Real,
}

impl TriRay {
    /// The shear of `ray`.
    #[inline]
    pub(crate) fn new(ray: &Ray) -> Self {
        let d = ray.dir;
        let kz = d.abs().max_position();
        let (mut kx, mut ky) = ((kz + 1) % 3, (kz + 2) % 3);
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        Self {
            origin: ray.origin,
            kx,
            ky,
            kz,
            sx: d[kx] / d[kz],
            sy: d[ky] / d[kz],
            sz: 1.0 / d[kz],
        }
    }
}

/// Woop, Benthin and Wald's watertight test of the triangle `p`: `(t, b0, b1, b2)` for a hit
/// in `(t_min, t_max)`. Shared by [`Triangle`] and the triangles of a mesh, so both give the
/// same bits.
#[inline]
pub(crate) fn hit(
    p: &[Vec3; 3],
    ray: &Ray,
    t_min: Real,
    t_max: Real,
) -> Option<(Real, Real, Real, Real)> {
    hit_sheared(p, &TriRay::new(ray), t_min, t_max)
}

/// [`hit`] with the ray's shear made beforehand ([`TriRay::new`]): the same operations in
/// the same order, so the same bits.
#[inline(always)]
pub(crate) fn hit_sheared(
    p: &[Vec3; 3],
    r: &TriRay,
    t_min: Real,
    t_max: Real,
) -> Option<(Real, Real, Real, Real)> {
    let (kx, ky, kz) = (r.kx, r.ky, r.kz);
    let (sx, sy, sz) = (r.sx, r.sy, r.sz);
    // As arrays: indexing a vector by a run-time axis is a three-way branch.
    let a = (p[0] - r.origin).to_array();
    let b = (p[1] - r.origin).to_array();
    let c = (p[2] - r.origin).to_array();
    let (ax, ay) = (a[kx] - sx * a[kz], a[ky] - sy * a[kz]);
    let (bx, by) = (b[kx] - sx * b[kz], b[ky] - sy * b[kz]);
    let (cx, cy) = (c[kx] - sx * c[kz], c[ky] - sy * c[kz]);
    let (mut u, mut v, mut w) = (cx * by - cy * bx, ax * cy - ay * cx, bx * ay - by * ax);
    if cfg!(feature = "single") && (u == 0.0 || v == 0.0 || w == 0.0) {
        // Woop et al.'s fallback: an edge function that rounds to zero is redone in f64.
        let e = |px: Real, py: Real, qx: Real, qy: Real| {
            (px as f64 * qy as f64 - py as f64 * qx as f64) as Real
        };
        (u, v, w) = (e(cx, cy, bx, by), e(ax, ay, cx, cy), e(bx, by, ax, ay));
    }
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + v + w;
    if det == 0.0 {
        return None;
    }
    let t_scaled = u * (sz * a[kz]) + v * (sz * b[kz]) + w * (sz * c[kz]);
    let t = t_scaled / det;
    if !(t > t_min && t < t_max) {
        return None;
    }
    Some((t, u / det, v / det, w / det))
}

/// The surface of the triangle `p` at `t` (found by [`hit`]), with interpolated unit vertex
/// normals and texture coordinates where given.
pub(crate) fn surface(
    p: &[Vec3; 3],
    normals: Option<[Vec3; 3]>,
    uvs: Option<[Vec2; 3]>,
    ray: &Ray,
    t: Real,
) -> SurfacePoint {
    let (b0, b1, b2) = match hit(p, ray, Real::NEG_INFINITY, Real::INFINITY) {
        Some((_, b0, b1, b2)) => (b0, b1, b2),
        None => (1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0),
    };
    let mut normal = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
    let mut shading_normal = normal;
    let mut uv = Vec2::new(b1, b2);
    if let Some(n) = normals {
        let s = (n[0] * b0 + n[1] * b1 + n[2] * b2).normalize_or_zero();
        if s != Vec3::ZERO {
            shading_normal = s;
            if normal.dot(s) < 0.0 {
                normal = -normal;
            }
        }
    }
    if let Some(t) = uvs {
        uv = t[0] * b0 + t[1] * b1 + t[2] * b2;
    }
    SurfacePoint {
        point: ray.at(t),
        normal,
        shading_normal,
        uv,
    }
}

/// Whether the world-space triangle `p` has the area [`Triangle::new`] asks for (and finite
/// vertices).
pub(crate) fn has_area(p: &[Vec3; 3]) -> bool {
    if !p.iter().all(|v| v.is_finite()) {
        return false;
    }
    let size = Aabb::from_points(*p).extent().max_element();
    let area2 = (p[1] - p[0]).cross(p[2] - p[0]).length();
    area2 > 64.0 * Real::EPSILON * size * size
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const INF: Real = Real::INFINITY;

    fn tri(attributes: TriangleAttributes) -> Triangle {
        Triangle::new(
            &Transform::IDENTITY,
            [Vec3::ZERO, Vec3::X, Vec3::Y],
            attributes,
        )
        .unwrap()
    }

    #[test]
    fn hit_inside_and_miss_outside() {
        let t = tri(TriangleAttributes::default());
        let ray = Ray::new(Vec3::new(0.25, 0.25, 2.0), Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(t.intersect(&ray, 0.0, INF), Some(2.0));
        let sp = t.surface(&ray, 2.0);
        assert_relative_eq!(sp.normal.z, 1.0);
        assert_relative_eq!(sp.uv.x, 0.25);
        let miss = Ray::new(Vec3::new(0.75, 0.75, 2.0), Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(t.intersect(&miss, 0.0, INF), None);
    }

    #[test]
    fn smooth_normals_interpolate() {
        let n = [
            Vec3::new(-1.0, -1.0, 1.0),
            Vec3::new(1.0, 0.0, 1.0),
            Vec3::new(0.0, 1.0, 1.0),
        ];
        let t = tri(TriangleAttributes {
            normals: Some(n),
            uvs: Some([Vec2::ZERO, Vec2::X, Vec2::Y]),
        });
        // At vertex 1 the shading normal is vertex 1's normal.
        let ray = Ray::new(Vec3::new(1.0 - 2e-6, 1e-6, 1.0), Vec3::new(0.0, 0.0, -1.0));
        let s = t.surface(&ray, t.intersect(&ray, 0.0, INF).unwrap());
        assert_relative_eq!(s.shading_normal.dot(n[1].normalize()), 1.0, epsilon = 1e-4);
        assert_relative_eq!(s.uv.x, 1.0, epsilon = 1e-4);
    }

    #[test]
    fn shared_edge_is_watertight() {
        let a = Triangle::new(
            &Transform::IDENTITY,
            [Vec3::ZERO, Vec3::X, Vec3::Y],
            Default::default(),
        )
        .unwrap();
        let b = Triangle::new(
            &Transform::IDENTITY,
            [Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y],
            Default::default(),
        )
        .unwrap();
        // Inner points of the shared edge (its ends are corners of the square, where a ray may
        // rightly pass outside both).
        for i in 1..100 {
            let s = i as Real / 100.0;
            let p = Vec3::new(s, 1.0 - s, 0.0);
            let ray = Ray::new(Vec3::new(0.3, 0.2, 3.0), p - Vec3::new(0.3, 0.2, 3.0));
            assert!(a.intersect(&ray, 0.0, INF).is_some() || b.intersect(&ray, 0.0, INF).is_some());
        }
    }

    #[test]
    fn degenerate_triangle_is_rejected() {
        let t = Transform::IDENTITY;
        assert!(
            Triangle::new(&t, [Vec3::ZERO, Vec3::X, Vec3::X * 2.0], Default::default()).is_err()
        );
        let zero_normal = TriangleAttributes {
            normals: Some([Vec3::ZERO; 3]),
            uvs: None,
        };
        assert!(Triangle::new(&t, [Vec3::ZERO, Vec3::X, Vec3::Y], zero_normal).is_err());
    }
}
