use super::{count_in, nearest_in, InvalidShape, SurfacePoint};
use crate::math::{Aabb, Ray, Real, Transform, Vec2, Vec3};

/// A box given by its centre and half extents, turned by an orientation matrix about its centre
/// and placed by the modelview: world = modelview · translate(centre) · orientation · scale(half).
/// It is traced as the cube [-1, 1]³ in its own space by the slab method.
///
/// Edge cases: a ray that starts inside hits the exit face (glass boxes need it); a ray along a
/// face plane counts as touching (closed slabs).
#[derive(Clone, Debug, PartialEq)]
pub struct OrientedBox {
    to_world: Transform,
}

impl OrientedBox {
    /// A box with `center` and `half_size` in object space, turned about its centre by
    /// `orientation` (any invertible transform, its inverse stored with it;
    /// [`Transform::IDENTITY`] for none) and placed by `modelview`. Nothing is inverted here.
    ///
    /// # Errors
    /// [`InvalidShape`] for a half size that is not positive and finite (or too small for its
    /// reciprocal to be) or a centre that is not finite.
    pub fn new(
        modelview: &Transform,
        center: Vec3,
        half_size: Vec3,
        orientation: &Transform,
    ) -> Result<Self, InvalidShape> {
        if !(half_size.min_element() > 0.0 && half_size.is_finite() && center.is_finite()) {
            return Err(InvalidShape::new(
                "box half size must be positive and finite",
            ));
        }
        let scale = Transform::scale(half_size)
            .ok_or(InvalidShape::new("box half size is too small to scale by"))?;
        let to_world = *modelview * Transform::translation(center) * *orientation * scale;
        Ok(Self { to_world })
    }

    /// Entry and exit parameters of the object-space ray with the cube.
    #[inline]
    fn slabs(&self, ray: &Ray) -> Option<(Real, Real)> {
        let local = self.to_world.ray_to_object(ray);
        let inv = local.dir.recip();
        let t0 = (Vec3::NEG_ONE - local.origin) * inv;
        let t1 = (Vec3::ONE - local.origin) * inv;
        let near = t0.min(t1);
        let far = t0.max(t1);
        let enter = near.max_element();
        let exit = far.min_element();
        (enter <= exit).then_some((enter, exit))
    }

    /// The nearest hit in `(t_min, t_max)`: the entry face, or the exit face from inside.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_min: Real, t_max: Real) -> Option<Real> {
        nearest_in(self.slabs(ray), t_min, t_max)
    }

    /// Crossings of the surface in `(t_min, t_max)`: 0, 1 or 2.
    #[inline]
    pub fn crossings(&self, ray: &Ray, t_min: Real, t_max: Real) -> u32 {
        count_in(self.slabs(ray), t_min, t_max)
    }

    /// The surface at `t`: the face is the axis on which the object-space point is largest;
    /// texture coordinates are the other two coordinates mapped to [0, 1].
    pub fn surface(&self, ray: &Ray, t: Real) -> SurfacePoint {
        let p = self.to_world.ray_to_object(ray).at(t);
        let axis = p.abs().max_position();
        let mut local_n = Vec3::ZERO;
        local_n[axis] = p[axis].signum();
        let normal = self.to_world.normal(local_n).normalize();
        let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
        let uv = Vec2::new(p[a] * 0.5 + 0.5, p[b] * 0.5 + 0.5);
        SurfacePoint {
            point: ray.at(t),
            normal,
            shading_normal: normal,
            uv,
        }
    }

    /// World bounds.
    pub fn bounds(&self) -> Aabb {
        self.to_world.bounds(&Aabb::new(Vec3::NEG_ONE, Vec3::ONE))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Mat4;
    use approx::assert_relative_eq;

    const INF: Real = Real::INFINITY;

    fn unit_box() -> OrientedBox {
        OrientedBox::new(
            &Transform::IDENTITY,
            Vec3::ZERO,
            Vec3::ONE,
            &Transform::IDENTITY,
        )
        .unwrap()
    }

    #[test]
    fn hit_from_outside_and_exit_from_inside() {
        let b = unit_box();
        let ray = Ray::new(Vec3::new(-5.0, 0.2, 0.3), Vec3::X);
        assert_eq!(b.intersect(&ray, 0.0, INF), Some(4.0));
        assert_eq!(b.crossings(&ray, 0.0, INF), 2);
        let s = b.surface(&ray, 4.0);
        assert_relative_eq!(s.normal.x, -1.0);
        let inside = Ray::new(Vec3::new(0.0, 0.5, 0.0), Vec3::Y);
        assert_eq!(b.intersect(&inside, 0.0, INF), Some(0.5));
        assert_relative_eq!(b.surface(&inside, 0.5).normal.y, 1.0);
    }

    #[test]
    fn turned_box_matches_rotation() {
        // Turned 45° about y, a unit box reaches sqrt(2) along x.
        let rot =
            Transform::new(Mat4::from_rotation_y(std::f64::consts::FRAC_PI_4 as Real)).unwrap();
        let b = OrientedBox::new(&Transform::IDENTITY, Vec3::ZERO, Vec3::ONE, &rot).unwrap();
        let ray = Ray::new(Vec3::new(-5.0, 0.0, 0.0), Vec3::X);
        let t = b.intersect(&ray, 0.0, INF).unwrap();
        assert_relative_eq!(t, 5.0 - (2.0 as Real).sqrt(), epsilon = 1e-5);
        assert_relative_eq!(b.bounds().max.x, (2.0 as Real).sqrt(), epsilon = 1e-5);
    }

    #[test]
    fn miss_parallel_outside_slab() {
        let b = unit_box();
        let ray = Ray::new(Vec3::new(-5.0, 2.0, 0.0), Vec3::X);
        assert_eq!(b.intersect(&ray, 0.0, INF), None);
    }

    #[test]
    fn degenerate_box_is_rejected() {
        let t = Transform::IDENTITY;
        let e = OrientedBox::new(&t, Vec3::ZERO, Vec3::new(1.0, 0.0, 1.0), &t).unwrap_err();
        assert_eq!(e.reason, "box half size must be positive and finite");
        let tiny = Vec3::splat(Real::MIN_POSITIVE / 8.0);
        assert!(OrientedBox::new(&t, Vec3::ZERO, tiny, &t).is_err());
    }
}
