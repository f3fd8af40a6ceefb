use super::{count_in, nearest_in, quadratic_roots, spherical_uv, InvalidShape, SurfacePoint};
use crate::math::{Aabb, Ray, Real, Transform, Vec2, Vec3};

/// A sphere. Under a transform that is a rotation and a uniform scale (the usual case) it is
/// stored as a world-space centre and radius; under any other transform it becomes an
/// ellipsoid, stored as the transform of the unit sphere, whose normals come from the inverse
/// transpose.
///
/// Edge cases: a ray that starts inside hits the far side (refraction needs it); a ray that
/// grazes the silhouette hits once (double root); `t` is in units of the ray's direction.
#[derive(Clone, Debug, PartialEq)]
pub struct Sphere {
    center: Vec3,
    radius: Real,
    /// Unit sphere to world, for ellipsoids.
    ellipsoid: Option<Box<Transform>>,
}

impl Sphere {
    /// A sphere of `radius` about `center`, both in the object space that `modelview` maps to
    /// the world: a sphere again under a similarity, an ellipsoid under any other transform
    /// (built by composing transforms, inverting none).
    ///
    /// # Errors
    /// [`InvalidShape`] for a radius that is not positive and finite (or so small its
    /// reciprocal is not finite), or a centre that is not finite.
    pub fn new(modelview: &Transform, center: Vec3, radius: Real) -> Result<Self, InvalidShape> {
        if !(radius > 0.0 && radius.is_finite() && center.is_finite()) {
            return Err(InvalidShape::new(
                "sphere radius must be positive and finite",
            ));
        }
        if let Some(scale) = modelview.uniform_scale() {
            return Ok(Self {
                center: modelview.point(center),
                radius: radius * scale,
                ellipsoid: None,
            });
        }
        let scale = Transform::scale(Vec3::splat(radius))
            .ok_or(InvalidShape::new("sphere radius is too small to scale by"))?;
        let t = *modelview * Transform::translation(center) * scale;
        Ok(Self {
            center: t.point(Vec3::ZERO),
            radius: 1.0,
            ellipsoid: Some(Box::new(t)),
        })
    }

    /// The world-space centre.
    pub fn center(&self) -> Vec3 {
        self.center
    }

    /// True when a non-uniform transform made this sphere an ellipsoid.
    pub fn is_ellipsoid(&self) -> bool {
        self.ellipsoid.is_some()
    }

    /// The ray in the space where the sphere is `|p - center| = radius`.
    #[inline]
    fn local_ray(&self, ray: &Ray) -> Ray {
        match &self.ellipsoid {
            None => *ray,
            Some(t) => t.ray_to_object(ray),
        }
    }

    #[inline]
    fn roots(&self, ray: &Ray) -> Option<(Real, Real)> {
        let (center, r) = if self.ellipsoid.is_some() {
            (Vec3::ZERO, 1.0)
        } else {
            (self.center, self.radius)
        };
        let f = ray.origin - center;
        let a = ray.dir.length_squared();
        let h = f.dot(ray.dir);
        // h² - a c = a (r² - |f⊥|²), where f⊥ is f without its component along dir: no
        // cancellation between two large numbers when the sphere is far away.
        let perp = f - ray.dir * (h / a);
        let disc = a * (r - perp.length()) * (r + perp.length());
        if disc < 0.0 {
            // A miss, as `quadratic_roots` would say: `c` (a second square root) is not needed.
            return None;
        }
        let c = (f.length() - r) * (f.length() + r);
        quadratic_roots(a, h, c, disc)
    }

    /// The nearest hit in `(t_min, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_min: Real, t_max: Real) -> Option<Real> {
        nearest_in(self.roots(&self.local_ray(ray)), t_min, t_max)
    }

    /// Crossings of the surface in `(t_min, t_max)`: 0, 1 or 2.
    #[inline]
    pub fn crossings(&self, ray: &Ray, t_min: Real, t_max: Real) -> u32 {
        count_in(self.roots(&self.local_ray(ray)), t_min, t_max)
    }

    /// The surface at `t`.
    pub fn surface(&self, ray: &Ray, t: Real) -> SurfacePoint {
        self.surface_with(ray, t, true)
    }

    /// [`Sphere::surface`], with the texture coordinates (an `atan2` and an `acos`) only when
    /// `uv` is true; `Vec2::ZERO` otherwise.
    pub fn surface_with(&self, ray: &Ray, t: Real, uv: bool) -> SurfacePoint {
        let point = ray.at(t);
        let (normal, local) = match &self.ellipsoid {
            None => {
                let n = (point - self.center) / self.radius;
                (n.normalize(), n)
            }
            Some(tr) => {
                let local = tr.ray_to_object(ray).at(t);
                (tr.normal(local).normalize(), local.normalize())
            }
        };
        SurfacePoint {
            point,
            normal,
            shading_normal: normal,
            uv: if uv { spherical_uv(local) } else { Vec2::ZERO },
        }
    }

    /// World bounds.
    pub fn bounds(&self) -> Aabb {
        match &self.ellipsoid {
            None => Aabb::new(
                self.center - Vec3::splat(self.radius),
                self.center + Vec3::splat(self.radius),
            ),
            Some(t) => {
                // Exact bounds of a transformed unit sphere: the half extent along axis i is the
                // length of row i of the linear part.
                let m = t.m;
                let half = Vec3::new(
                    m.row(0).truncate().length(),
                    m.row(1).truncate().length(),
                    m.row(2).truncate().length(),
                );
                Aabb::new(self.center - half, self.center + half)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Mat4;
    use approx::assert_relative_eq;

    const INF: Real = Real::INFINITY;

    fn unit() -> Sphere {
        Sphere::new(&Transform::IDENTITY, Vec3::ZERO, 1.0).unwrap()
    }

    #[test]
    fn hit_from_outside_and_inside() {
        let s = unit();
        let ray = Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::new(0.0, 0.0, -2.0));
        assert_eq!(s.intersect(&ray, 0.0, INF), Some(2.0));
        assert_eq!(s.crossings(&ray, 0.0, INF), 2);
        let inside = Ray::new(Vec3::ZERO, Vec3::X);
        assert_eq!(s.intersect(&inside, 0.0, INF), Some(1.0));
        assert_eq!(s.crossings(&inside, 0.0, INF), 1);
        let sp = s.surface(&inside, 1.0);
        assert_relative_eq!(sp.normal.x, 1.0);
    }

    #[test]
    fn surface_without_uv_is_the_surface_less_its_uv() {
        let plain = unit();
        let squashed = Sphere::new(
            &Transform::new(Mat4::from_scale(Vec3::new(1.0, 2.0, 0.5))).unwrap(),
            Vec3::new(0.5, 0.0, 0.0),
            1.0,
        )
        .unwrap();
        for s in [plain, squashed] {
            let ray = Ray::new(Vec3::new(0.3, 0.2, 5.0), Vec3::new(0.0, 0.0, -1.0));
            let t = s.intersect(&ray, 0.0, INF).unwrap();
            let (full, bare) = (s.surface(&ray, t), s.surface_with(&ray, t, false));
            assert_ne!(full.uv, Vec2::ZERO);
            assert_eq!(bare.uv, Vec2::ZERO);
            assert_eq!((bare.point, bare.normal), (full.point, full.normal));
            assert_eq!(bare.shading_normal, full.shading_normal);
        }
    }

    #[test]
    fn miss_and_bounds_of_interval() {
        let s = unit();
        let ray = Ray::new(Vec3::new(0.0, 1.5, 5.0), Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(s.intersect(&ray, 0.0, INF), None);
        let ray = Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::new(0.0, 0.0, -1.0));
        assert_eq!(s.intersect(&ray, 0.0, 3.9), None);
        assert_eq!(s.crossings(&ray, 0.0, 5.0), 1);
    }

    #[test]
    fn far_away_sphere_is_precise() {
        let s = Sphere::new(&Transform::IDENTITY, Vec3::new(0.0, 0.0, -1.0e6), 1.0).unwrap();
        let ray = Ray::new(Vec3::ZERO, Vec3::new(0.0, 0.0, -1.0));
        let t = s.intersect(&ray, 0.0, INF).unwrap();
        assert_relative_eq!(t, 1.0e6 - 1.0, max_relative = 1e-6);
    }

    #[test]
    fn ellipsoid_normals_are_gradients() {
        // Scale (2, 1, 1): the ellipsoid x²/4 + y² + z² = 1, whose normal at p is (x/4, y, z).
        let mv = Transform::new(Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0))).unwrap();
        let s = Sphere::new(&mv, Vec3::ZERO, 1.0).unwrap();
        assert!(s.is_ellipsoid());
        let ray = Ray::new(Vec3::new(1.0, 0.5, 5.0), Vec3::new(0.0, 0.0, -1.0));
        let t = s.intersect(&ray, 0.0, INF).unwrap();
        let sp = s.surface(&ray, t);
        let p = sp.point;
        assert_relative_eq!(p.x * p.x / 4.0 + p.y * p.y + p.z * p.z, 1.0, epsilon = 1e-5);
        let expected = Vec3::new(p.x / 4.0, p.y, p.z).normalize();
        assert_relative_eq!(sp.normal.dot(expected), 1.0, epsilon = 1e-5);
        let b = s.bounds();
        assert_relative_eq!(b.max.x, 2.0, epsilon = 1e-5);
        assert_relative_eq!(b.max.y, 1.0, epsilon = 1e-5);
    }

    #[test]
    fn degenerate_radius_is_rejected() {
        assert!(Sphere::new(&Transform::IDENTITY, Vec3::ZERO, 0.0).is_err());
        assert!(Sphere::new(&Transform::IDENTITY, Vec3::ZERO, -1.0).is_err());
        assert!(Sphere::new(&Transform::IDENTITY, Vec3::ZERO, Real::NAN).is_err());
    }
}
