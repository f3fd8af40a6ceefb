use super::{count_in, nearest_in, InvalidShape, SurfacePoint};
use crate::math::{Aabb, Ray, Real, Transform, Vec2, Vec3, ROUNDING_NOISE};

/// An open truncated cone (a cylinder when both radii are equal) between a base and an apex
/// circle, without caps, as NFF's `c` entity describes it. In its own space the axis runs along
/// z from 0 (base) to 1 (apex) and the radius goes linearly from `base_radius` to `apex_radius`.
///
/// Edge cases: a ray along the axis of a cylinder misses (it never meets the side); the rims
/// are included; a ray from inside hits the far wall.
#[derive(Clone, Debug, PartialEq)]
pub struct Cone {
    to_world: Transform,
    base_radius: Real,
    apex_radius: Real,
}

impl Cone {
    /// A cone between `base` (radius `base_radius`) and `apex` (radius `apex_radius`) in object
    /// space, placed by `modelview`.
    ///
    /// # Errors
    /// [`InvalidShape`] for a negative or non-finite radius, both radii zero, base and apex at
    /// the same place or not finite, or an axis so short or long that its frame's closed-form
    /// inverse is not finite.
    pub fn new(
        modelview: &Transform,
        base: Vec3,
        base_radius: Real,
        apex: Vec3,
        apex_radius: Real,
    ) -> Result<Self, InvalidShape> {
        let ok = base_radius >= 0.0
            && apex_radius >= 0.0
            && base_radius.is_finite()
            && apex_radius.is_finite();
        if !ok || base_radius + apex_radius == 0.0 {
            return Err(InvalidShape::new(
                "cone radii must be non-negative, finite and not both zero",
            ));
        }
        let axis = apex - base;
        if !(axis.length() > 0.0) || !axis.is_finite() || !base.is_finite() {
            return Err(InvalidShape::new(
                "cone base and apex must be distinct and finite",
            ));
        }
        let w = axis.normalize();
        let u = w.any_orthonormal_vector();
        let v = w.cross(u);
        let frame = Transform::orthogonal_frame(u, v, axis, base)
            .ok_or(InvalidShape::new("cone axis is too short or too long"))?;
        let to_world = *modelview * frame;
        Ok(Self {
            to_world,
            base_radius,
            apex_radius,
        })
    }

    /// The roots of the infinite cone's quadratic for the object-space ray, and that ray.
    #[inline]
    fn roots(&self, ray: &Ray) -> (Option<(Real, Real)>, Ray) {
        let l = self.to_world.ray_to_object(ray);
        let (o, d) = (l.origin, l.dir);
        let k = self.apex_radius - self.base_radius;
        let r_o = self.base_radius + k * o.z;
        let a = d.x * d.x + d.y * d.y - k * k * d.z * d.z;
        let h = o.x * d.x + o.y * d.y - k * d.z * r_o;
        let c = o.x * o.x + o.y * o.y - r_o * r_o;
        // `a` is a difference of terms up to (1 + k²)|d|²: below the rounding noise of those,
        // it is zero.
        let scale = d.length_squared() * (1.0 + k * k);
        if a.abs() <= ROUNDING_NOISE * scale {
            // The ray runs parallel to a generator line (or along a cylinder's axis): linear.
            if h == 0.0 {
                return (None, l);
            }
            let t = -c / (2.0 * h);
            return (Some((t, Real::NAN)), l);
        }
        let disc = h * h - a * c;
        (super::quadratic_roots(a, h, c, disc), l)
    }

    /// Keeps the roots whose object-space point lies between the rims.
    #[inline]
    fn on_side(roots: Option<(Real, Real)>, l: &Ray) -> Option<(Real, Real)> {
        let (a, b) = roots?;
        let inside = |t: Real| {
            let z = l.origin.z + t * l.dir.z;
            t.is_finite() && (0.0..=1.0).contains(&z)
        };
        match (inside(a), inside(b)) {
            (true, true) => Some((a, b)),
            (true, false) => Some((a, Real::NAN)),
            (false, true) => Some((b, Real::NAN)),
            (false, false) => None,
        }
    }

    /// The nearest hit in `(t_min, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_min: Real, t_max: Real) -> Option<Real> {
        let (roots, l) = self.roots(ray);
        nearest_in(Self::on_side(roots, &l), t_min, t_max)
    }

    /// Crossings of the surface in `(t_min, t_max)`: 0, 1 or 2.
    #[inline]
    pub fn crossings(&self, ray: &Ray, t_min: Real, t_max: Real) -> u32 {
        let (roots, l) = self.roots(ray);
        count_in(Self::on_side(roots, &l), t_min, t_max)
    }

    /// The surface at `t`; u goes round the axis, v along it.
    pub fn surface(&self, ray: &Ray, t: Real) -> SurfacePoint {
        self.surface_with(ray, t, true)
    }

    /// [`Cone::surface`], with the texture coordinates (an `atan2`) only when `uv` is true;
    /// `Vec2::ZERO` otherwise.
    pub fn surface_with(&self, ray: &Ray, t: Real, uv: bool) -> SurfacePoint {
        let p = self.to_world.ray_to_object(ray).at(t);
        let k = self.apex_radius - self.base_radius;
        let r = self.base_radius + k * p.z;
        let mut local_n = Vec3::new(p.x, p.y, -r * k);
        if local_n == Vec3::ZERO {
            local_n = Vec3::Z;
        }
        let normal = self.to_world.normal(local_n).normalize();
        let uv = if uv {
            Vec2::new(
                0.5 + p.y.atan2(p.x) / (2.0 * std::f64::consts::PI as Real),
                p.z,
            )
        } else {
            Vec2::ZERO
        };
        SurfacePoint {
            point: ray.at(t),
            normal,
            shading_normal: normal,
            uv,
        }
    }

    /// World bounds: the box around both rim circles (conservative).
    pub fn bounds(&self) -> Aabb {
        let r = self.base_radius.max(self.apex_radius);
        self.to_world
            .bounds(&Aabb::new(Vec3::new(-r, -r, 0.0), Vec3::new(r, r, 1.0)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const INF: Real = Real::INFINITY;

    fn cylinder() -> Cone {
        Cone::new(
            &Transform::IDENTITY,
            Vec3::ZERO,
            1.0,
            Vec3::new(0.0, 2.0, 0.0),
            1.0,
        )
        .unwrap()
    }

    #[test]
    fn cylinder_side_hit_and_normal() {
        let c = cylinder();
        let ray = Ray::new(Vec3::new(-5.0, 1.0, 0.0), Vec3::X);
        let t = c.intersect(&ray, 0.0, INF).unwrap();
        assert_relative_eq!(t, 4.0, epsilon = 1e-9);
        assert_eq!(c.crossings(&ray, 0.0, INF), 2);
        let s = c.surface(&ray, t);
        assert_relative_eq!(s.normal.x, -1.0, epsilon = 1e-9);
        // From inside, the far wall.
        let inside = Ray::new(Vec3::new(0.0, 1.0, 0.0), Vec3::X);
        assert_relative_eq!(c.intersect(&inside, 0.0, INF).unwrap(), 1.0, epsilon = 1e-9);
    }

    #[test]
    fn open_ends_and_axis_ray_miss() {
        let c = cylinder();
        // Above the top rim.
        assert!(c
            .intersect(&Ray::new(Vec3::new(-5.0, 2.5, 0.0), Vec3::X), 0.0, INF)
            .is_none());
        // Along the axis: never meets the side.
        assert!(c
            .intersect(&Ray::new(Vec3::new(0.0, -5.0, 0.0), Vec3::Y), 0.0, INF)
            .is_none());
    }

    #[test]
    fn true_cone_radius_and_normal() {
        // Base radius 1 at y = 0, apex radius 0 at y = 1: a 45° cone.
        let c = Cone::new(&Transform::IDENTITY, Vec3::ZERO, 1.0, Vec3::Y, 0.0).unwrap();
        let ray = Ray::new(Vec3::new(-5.0, 0.5, 0.0), Vec3::X);
        let t = c.intersect(&ray, 0.0, INF).unwrap();
        assert_relative_eq!(t, 4.5, epsilon = 1e-9);
        let n = c.surface(&ray, t).normal;
        assert_relative_eq!(
            n.dot(Vec3::new(-1.0, 1.0, 0.0).normalize()),
            1.0,
            epsilon = 1e-9
        );
        // A ray parallel to a generator line still finds its one hit.
        let par = Ray::new(Vec3::new(-1.5, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0));
        let t = c.intersect(&par, 0.0, INF).unwrap();
        let p = par.at(t);
        assert_relative_eq!(p.x, 0.25, epsilon = 1e-9);
        assert_relative_eq!(p.y, 0.75, epsilon = 1e-9);
    }

    #[test]
    fn degenerate_cone_is_rejected() {
        let t = Transform::IDENTITY;
        assert!(Cone::new(&t, Vec3::ZERO, 0.0, Vec3::Y, 0.0).is_err());
        assert!(Cone::new(&t, Vec3::ZERO, 1.0, Vec3::ZERO, 1.0).is_err());
        assert!(Cone::new(&t, Vec3::ZERO, -1.0, Vec3::Y, 1.0).is_err());
    }
}
