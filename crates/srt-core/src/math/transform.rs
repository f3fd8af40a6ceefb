use super::{Aabb, Mat3, Mat4, Ray, Real, Vec3};

/// An affine transform stored with its inverse (pbrt's `Transform`): points, vectors and
/// normals each have their own method, and normals use the inverse transpose, so a sphere
/// under a non-uniform scale gets the normals of the ellipsoid it became.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Object to world.
    pub m: Mat4,
    /// World to object.
    pub inv: Mat4,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform = Transform {
        m: Mat4::IDENTITY,
        inv: Mat4::IDENTITY,
    };

    /// A transform from its matrix, or `None` when the matrix is singular or not finite.
    pub fn new(m: Mat4) -> Option<Self> {
        let det = m.determinant();
        if !det.is_finite() || det == 0.0 || !m.is_finite() {
            return None;
        }
        let inv = m.inverse();
        inv.is_finite().then_some(Self { m, inv })
    }

    /// Transforms a point (w = 1).
    #[inline]
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.m.transform_point3(p)
    }

    /// Transforms a direction (w = 0).
    #[inline]
    pub fn vector(&self, v: Vec3) -> Vec3 {
        self.m.transform_vector3(v)
    }

    /// Transforms a surface normal by the inverse transpose (not normalised).
    #[inline]
    pub fn normal(&self, n: Vec3) -> Vec3 {
        let i = &self.inv;
        Vec3::new(
            i.x_axis.truncate().dot(n),
            i.y_axis.truncate().dot(n),
            i.z_axis.truncate().dot(n),
        )
    }

    /// Transforms a world-space ray into object space with the inverse; `t` is preserved.
    #[inline]
    pub fn ray_to_object(&self, ray: &Ray) -> Ray {
        Ray::new(
            self.inv.transform_point3(ray.origin),
            self.inv.transform_vector3(ray.dir),
        )
    }

    /// True when the linear part has a negative determinant (it mirrors, flipping front faces).
    pub fn flips_handedness(&self) -> bool {
        Mat3::from_mat4(self.m).determinant() < 0.0
    }

    /// If the linear part is a rotation times a uniform scale `s` (a similarity), returns `s`.
    pub fn uniform_scale(&self) -> Option<Real> {
        let l = Mat3::from_mat4(self.m);
        let (a, b, c) = (l.x_axis, l.y_axis, l.z_axis);
        let s2 = a.length_squared();
        let tol =
            1e-9 * s2.max(Real::MIN_POSITIVE) * if cfg!(feature = "single") { 1e4 } else { 1.0 };
        let ok = (b.length_squared() - s2).abs() <= tol
            && (c.length_squared() - s2).abs() <= tol
            && a.dot(b).abs() <= tol
            && b.dot(c).abs() <= tol
            && a.dot(c).abs() <= tol;
        ok.then(|| s2.sqrt())
    }

    /// The world bounds of an object-space box.
    pub fn bounds(&self, b: &Aabb) -> Aabb {
        let mut out = Aabb::EMPTY;
        for i in 0..8 {
            let p = Vec3::new(
                if i & 1 == 0 { b.min.x } else { b.max.x },
                if i & 2 == 0 { b.min.y } else { b.max.y },
                if i & 4 == 0 { b.min.z } else { b.max.z },
            );
            out = out.include(self.point(p));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn normal_of_scaled_plane_uses_inverse_transpose() {
        // Scale x by 2: the plane x + y = 0 has normal (1,1); after scaling its normal is (1,2)/..
        let t = Transform::new(Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0))).unwrap();
        let n = t.normal(Vec3::new(1.0, 1.0, 0.0)).normalize();
        let tangent = t.vector(Vec3::new(1.0, -1.0, 0.0));
        assert_relative_eq!(n.dot(tangent), 0.0, epsilon = 1e-6);
    }

    #[test]
    fn singular_matrix_is_rejected() {
        assert!(Transform::new(Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0))).is_none());
    }

    #[test]
    fn similarity_detection() {
        let r = Mat4::from_rotation_y(0.3) * Mat4::from_scale(Vec3::splat(2.5));
        assert_relative_eq!(
            Transform::new(r).unwrap().uniform_scale().unwrap(),
            2.5,
            epsilon = 1e-5
        );
        let s = Mat4::from_scale(Vec3::new(1.0, 2.0, 1.0));
        assert!(Transform::new(s).unwrap().uniform_scale().is_none());
        assert!(Transform::new(Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)))
            .unwrap()
            .flips_handedness());
    }
}
