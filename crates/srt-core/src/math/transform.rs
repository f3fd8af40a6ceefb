use super::{Aabb, Mat3, Mat4, Ray, Real, Vec3};

/// How far (relative to the squared scale) the columns of a linear part may be from equal
/// length and orthogonal for [`Transform::uniform_scale`] to call it a similarity: the
/// rounding of a few composed rotations and scales (1024 units in the last place), not more,
/// so that any deliberate squash larger than rounding makes an ellipsoid.
pub const SIMILARITY_TOLERANCE: Real = 1024.0 * Real::EPSILON;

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

    /// A translation by `v`, with its inverse in closed form.
    pub fn translation(v: Vec3) -> Self {
        Self {
            m: Mat4::from_translation(v),
            inv: Mat4::from_translation(-v),
        }
    }

    /// A scale by `s` on each axis, with its inverse in closed form; `None` when a factor is
    /// zero, not finite, or so small that its reciprocal is not finite.
    pub fn scale(s: Vec3) -> Option<Self> {
        let r = s.recip();
        (s.is_finite() && r.is_finite()).then(|| Self {
            m: Mat4::from_scale(s),
            inv: Mat4::from_scale(r),
        })
    }

    /// The frame whose axes are the columns `x`, `y`, `z` (mutually orthogonal, any lengths)
    /// and whose origin is `origin`, with its inverse in closed form: row `i` of the inverse's
    /// linear part is column `i` over its squared length. `None` when an axis is zero or the
    /// result is not finite.
    pub fn orthogonal_frame(x: Vec3, y: Vec3, z: Vec3, origin: Vec3) -> Option<Self> {
        let (rx, ry, rz) = (
            x / x.length_squared(),
            y / y.length_squared(),
            z / z.length_squared(),
        );
        let linear_inv = Mat3::from_cols(rx, ry, rz).transpose();
        let inv = Mat4::from_mat3_translation(linear_inv, -(linear_inv * origin));
        let m = Mat4::from_cols(
            x.extend(0.0),
            y.extend(0.0),
            z.extend(0.0),
            origin.extend(1.0),
        );
        (m.is_finite() && inv.is_finite()).then_some(Self { m, inv })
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
        let tol = SIMILARITY_TOLERANCE * s2.max(Real::MIN_POSITIVE);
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

/// `outer * inner` applies `inner` first, then `outer` (the matrix product), and its inverse is
/// `inner.inv * outer.inv`: composing never inverts a matrix (pbrt's `Transform::operator*`).
impl std::ops::Mul for Transform {
    type Output = Transform;

    fn mul(self, inner: Transform) -> Transform {
        Transform {
            m: self.m * inner.m,
            inv: inner.inv * self.inv,
        }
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

    /// The largest difference between `t.m * t.inv` and the identity.
    fn inverse_error(t: &Transform) -> Real {
        let p = (t.m * t.inv).to_cols_array();
        let i = Mat4::IDENTITY.to_cols_array();
        p.iter()
            .zip(i)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, Real::max)
    }

    #[test]
    fn closed_form_inverses_and_composition_are_inverses() {
        let tol = 64.0 * Real::EPSILON;
        let t = Transform::translation(Vec3::new(1.5, -2.0, 3.25));
        assert!(inverse_error(&t) <= tol);
        let s = Transform::scale(Vec3::new(0.5, 4.0, -3.0)).unwrap();
        assert!(inverse_error(&s) <= tol);
        assert!(Transform::scale(Vec3::new(1.0, 0.0, 1.0)).is_none());
        assert!(Transform::scale(Vec3::splat(Real::MIN_POSITIVE / 8.0)).is_none());
        let w = Vec3::new(1.0, 2.0, -0.5);
        let u = w.normalize().any_orthonormal_vector();
        let v = w.normalize().cross(u);
        let f = Transform::orthogonal_frame(2.0 * u, v, w, Vec3::new(-1.0, 0.5, 2.0)).unwrap();
        assert!(inverse_error(&f) <= tol, "{}", inverse_error(&f));
        assert!(Transform::orthogonal_frame(u, v, Vec3::ZERO, Vec3::ZERO).is_none());
        let r = Transform::new(Mat4::from_rotation_y(0.7)).unwrap();
        let c = r * t * s * f;
        assert!(inverse_error(&c) <= 16.0 * tol, "{}", inverse_error(&c));
        // The product is the matrix product, applied right to left.
        let p = Vec3::new(0.25, -1.0, 2.0);
        let expected = r.point(t.point(s.point(f.point(p))));
        assert!((c.point(p) - expected).length() <= 16.0 * tol * expected.length().max(1.0));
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
