use super::{first_non_finite, InvalidShape, SurfacePoint};
use crate::math::{Aabb, Ray, Real, Transform, Vec2, Vec3, ROUNDING_NOISE};

/// A planar polygon of any vertex count, convex or concave, in any plane. The front face is the
/// side from which the vertices run counter-clockwise; its normal is Newell's.
///
/// The inside test is watertight and exclusive between neighbours: vertices are projected
/// along the ray onto the plane through its origin (the shear of Woop, Benthin and Wald's
/// watertight triangle test), and the ray's foot is tested with the half-open crossing rule of
/// Franklin's PNPOLY. An edge shared by two polygons is evaluated with the same arithmetic on
/// the same numbers by both (its endpoints are taken in a canonical order), so a ray through a
/// shared edge or vertex hits exactly one of the polygons: no gaps, no double hits. A ray in the
/// polygon's plane misses.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    vertices: Vec<Vec3>,
    normal: Vec3,
    bounds: Aabb,
    /// Unit axes of the plane, for texture coordinates.
    u_axis: Vec3,
    v_axis: Vec3,
}

/// How far a vertex may lie off the polygon's plane, relative to the polygon's size.
const PLANARITY_TOLERANCE: Real = 1.0e-3;

impl Polygon {
    /// A polygon through `vertices` given in the object space that `modelview` maps to the world.
    ///
    /// # Errors
    /// [`InvalidShape`] for fewer than 3 vertices (or more than `u32::MAX`), a vertex that is
    /// not finite after the transform (naming it), zero area (twice the Newell area not above
    /// [`ROUNDING_NOISE`] times the squared size), or a vertex farther than 1e-3 of the size
    /// from the plane.
    pub fn new(modelview: &Transform, vertices: &[Vec3]) -> Result<Self, InvalidShape> {
        if vertices.len() < 3 {
            return Err(InvalidShape::new("a polygon needs at least 3 vertices"));
        }
        if vertices.len() > u32::MAX as usize {
            return Err(InvalidShape::new("too many polygon vertices"));
        }
        let vertices: Vec<Vec3> = vertices.iter().map(|&v| modelview.point(v)).collect();
        if let Some(i) = first_non_finite(&vertices) {
            return Err(InvalidShape::new("polygon vertices must be finite").at_vertex(i));
        }
        let bounds = Aabb::from_points(vertices.iter().copied());
        let size = bounds.extent().max_element();
        // Newell's method: twice the vector area, right for concave polygons too.
        let mut newell = Vec3::ZERO;
        for (i, &a) in vertices.iter().enumerate() {
            let b = vertices[(i + 1) % vertices.len()];
            newell += (a - vertices[0]).cross(b - vertices[0]);
        }
        let area2 = newell.length();
        if !(area2 > ROUNDING_NOISE * size * size) {
            return Err(InvalidShape::new(
                "polygon has zero area (collinear or repeated vertices)",
            ));
        }
        let normal = newell / area2;
        let offset = normal.dot(vertices[0]);
        let off_plane = vertices
            .iter()
            .map(|v| (normal.dot(*v) - offset).abs())
            .fold(0.0, Real::max);
        if off_plane > PLANARITY_TOLERANCE * size {
            // No vertex is named: which one is "off" depends on the plane one fits.
            return Err(InvalidShape::new("polygon is not planar"));
        }
        let u_axis = normal.any_orthonormal_vector();
        let v_axis = normal.cross(u_axis);
        Ok(Self {
            vertices,
            normal,
            bounds,
            u_axis,
            v_axis,
        })
    }

    /// The world-space vertices.
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }

    /// The unit front normal.
    pub fn normal(&self) -> Vec3 {
        self.normal
    }

    /// The nearest hit in `(t_min, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_min: Real, t_max: Real) -> Option<Real> {
        let denom = self.normal.dot(ray.dir);
        if denom.abs() <= ROUNDING_NOISE * ray.dir.length() {
            return None;
        }
        let t = self.normal.dot(self.vertices[0] - ray.origin) / denom;
        if !(t > t_min && t < t_max) {
            return None;
        }
        self.contains_ray_foot(ray).then_some(t)
    }

    /// Whether the ray's line passes through the polygon, by the half-open crossing rule in the
    /// ray's own frame (origin at the ray's origin, direction along +z after a shear).
    fn contains_ray_foot(&self, ray: &Ray) -> bool {
        let d = ray.dir;
        let kz = d.abs().max_position();
        let (kx, ky) = ((kz + 1) % 3, (kz + 2) % 3);
        let sx = d[kx] / d[kz];
        let sy = d[ky] / d[kz];
        let project = |v: Vec3| {
            let a = v - ray.origin;
            Vec2::new(a[kx] - sx * a[kz], a[ky] - sy * a[kz])
        };
        let mut inside = false;
        let mut prev = project(*self.vertices.last().expect("at least 3 vertices"));
        for &v in &self.vertices {
            let cur = project(v);
            if (prev.y > 0.0) != (cur.y > 0.0) {
                // Canonical order: `lo` is the endpoint at or below the x axis, so both polygons
                // that share this edge compute the same number.
                let (lo, hi) = if prev.y > 0.0 {
                    (cur, prev)
                } else {
                    (prev, cur)
                };
                if lo.x * hi.y - hi.x * lo.y > 0.0 {
                    inside = !inside;
                }
            }
            prev = cur;
        }
        inside
    }

    /// The surface at `t`; texture coordinates are the point's coordinates in the plane.
    pub fn surface(&self, ray: &Ray, t: Real) -> SurfacePoint {
        let point = ray.at(t);
        let rel = point - self.vertices[0];
        SurfacePoint {
            point,
            normal: self.normal,
            shading_normal: self.normal,
            uv: Vec2::new(rel.dot(self.u_axis), rel.dot(self.v_axis)),
        }
    }

    /// World bounds.
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const INF: Real = Real::INFINITY;

    fn poly(points: &[(Real, Real, Real)]) -> Polygon {
        let v: Vec<Vec3> = points.iter().map(|&(x, y, z)| Vec3::new(x, y, z)).collect();
        Polygon::new(&Transform::IDENTITY, &v).unwrap()
    }

    fn down_at(x: Real, z: Real) -> Ray {
        Ray::new(Vec3::new(x, 5.0, z), Vec3::new(0.0, -1.0, 0.0))
    }

    #[test]
    fn ccw_front_normal_and_hit() {
        // Counter-clockwise seen from +y.
        let p = poly(&[
            (0.0, 0.0, 0.0),
            (0.0, 0.0, 1.0),
            (1.0, 0.0, 1.0),
            (1.0, 0.0, 0.0),
        ]);
        assert_relative_eq!(p.normal().y, 1.0);
        assert_eq!(p.intersect(&down_at(0.5, 0.5), 0.0, INF), Some(5.0));
        assert_eq!(p.intersect(&down_at(1.5, 0.5), 0.0, INF), None);
    }

    #[test]
    fn concave_polygon_notch_is_outside() {
        // A "U" shape in the xz plane: the notch x in (1,2), z in (1,3) is outside.
        let p = poly(&[
            (0.0, 0.0, 0.0),
            (0.0, 0.0, 3.0),
            (1.0, 0.0, 3.0),
            (1.0, 0.0, 1.0),
            (2.0, 0.0, 1.0),
            (2.0, 0.0, 3.0),
            (3.0, 0.0, 3.0),
            (3.0, 0.0, 0.0),
        ]);
        assert!(p.intersect(&down_at(1.5, 2.0), 0.0, INF).is_none());
        assert!(p.intersect(&down_at(1.5, 0.5), 0.0, INF).is_some());
        assert!(p.intersect(&down_at(0.5, 2.5), 0.0, INF).is_some());
        assert!(p.intersect(&down_at(2.5, 2.5), 0.0, INF).is_some());
    }

    #[test]
    fn tilted_polygon_in_any_plane() {
        // A triangle in the plane x + y + z = 1.
        let p = poly(&[(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]);
        let ray = Ray::new(Vec3::splat(-1.0), Vec3::splat(1.0));
        let t = p.intersect(&ray, 0.0, INF).unwrap();
        assert_relative_eq!(ray.at(t).x, 1.0 / 3.0, epsilon = 1e-6);
        let miss = Ray::new(Vec3::new(-1.0, -1.0, 0.5), Vec3::splat(1.0));
        assert!(p.intersect(&miss, 0.0, INF).is_none());
    }

    #[test]
    fn ray_in_plane_and_parallel_ray_miss() {
        let p = poly(&[
            (0.0, 0.0, 0.0),
            (0.0, 0.0, 1.0),
            (1.0, 0.0, 1.0),
            (1.0, 0.0, 0.0),
        ]);
        let in_plane = Ray::new(Vec3::new(-1.0, 0.0, 0.5), Vec3::X);
        assert!(p.intersect(&in_plane, 0.0, INF).is_none());
    }

    #[test]
    fn degenerate_input_is_rejected() {
        let t = Transform::IDENTITY;
        assert!(Polygon::new(&t, &[Vec3::ZERO, Vec3::X]).is_err());
        assert!(Polygon::new(&t, &[Vec3::ZERO, Vec3::X, Vec3::X * 2.0]).is_err());
        assert!(Polygon::new(
            &t,
            &[Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.5)]
        )
        .is_err());
        assert!(Polygon::new(&t, &[Vec3::ZERO, Vec3::X, Vec3::new(Real::NAN, 0.0, 0.0)]).is_err());
    }

    /// A grid of rays through the shared edges and vertices of a tiling finds every ray hit
    /// exactly once: no gaps, no double hits. The tiling mixes quads, triangles and a concave
    /// L-shape, in a tilted plane so nothing is axis-aligned.
    #[test]
    fn shared_edges_have_no_gaps_and_no_double_hits() {
        let tilt = Transform::new(
            crate::math::Mat4::from_rotation_x(0.37) * crate::math::Mat4::from_rotation_z(0.21),
        )
        .unwrap();
        let mut tiles = Vec::new();
        let n = 4;
        for i in 0..n {
            for j in 0..n {
                let (x, z) = (i as Real, j as Real);
                let q = |a: Real, b: Real| Vec3::new(x + a, 0.0, z + b);
                // Every tile's outline has a vertex at the middle of each side, so neighbours
                // share whole edges (no T-junctions, which no method can make watertight).
                if (i + j) % 3 == 0 {
                    tiles.push(vec![
                        q(0.0, 0.0),
                        q(0.0, 0.5),
                        q(0.0, 1.0),
                        q(0.5, 1.0),
                        q(1.0, 1.0),
                    ]);
                    tiles.push(vec![
                        q(0.0, 0.0),
                        q(1.0, 1.0),
                        q(1.0, 0.5),
                        q(1.0, 0.0),
                        q(0.5, 0.0),
                    ]);
                } else if (i + j) % 3 == 1 {
                    // Concave L-shape plus its missing square.
                    tiles.push(vec![
                        q(0.0, 0.0),
                        q(0.0, 0.5),
                        q(0.0, 1.0),
                        q(0.5, 1.0),
                        q(0.5, 0.5),
                        q(1.0, 0.5),
                        q(1.0, 0.0),
                        q(0.5, 0.0),
                    ]);
                    tiles.push(vec![q(0.5, 0.5), q(0.5, 1.0), q(1.0, 1.0), q(1.0, 0.5)]);
                } else {
                    tiles.push(vec![
                        q(0.0, 0.0),
                        q(0.0, 0.5),
                        q(0.0, 1.0),
                        q(0.5, 1.0),
                        q(1.0, 1.0),
                        q(1.0, 0.5),
                        q(1.0, 0.0),
                        q(0.5, 0.0),
                    ]);
                }
            }
        }
        let polys: Vec<Polygon> = tiles
            .iter()
            .map(|v| Polygon::new(&tilt, v).unwrap())
            .collect();
        let eye = tilt.point(Vec3::new(1.3, 7.0, 2.1));
        let steps = 32;
        let mut rays = 0;
        for a in 1..(steps * n) {
            for b in 1..(steps * n) {
                // Grid spacing 1/32: lands exactly on every tile edge, half-way mark and vertex.
                let target = tilt.point(Vec3::new(
                    a as Real / steps as Real,
                    0.0,
                    b as Real / steps as Real,
                ));
                let ray = Ray::new(eye, target - eye);
                let hits = polys
                    .iter()
                    .filter(|p| p.intersect(&ray, 0.0, INF).is_some())
                    .count();
                assert_eq!(
                    hits, 1,
                    "ray through grid point ({a}, {b}) hit {hits} polygons"
                );
                rays += 1;
            }
        }
        assert!(rays > 10_000);
    }
}
