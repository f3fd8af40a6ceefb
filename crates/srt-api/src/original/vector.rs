//! `srtVector.h`: the original's float vector and its helpers.

use srt_core::math::{Real, Vec3};

/// The original's `srtVector3`: three `f32`s (12 bytes), whatever `Real` is.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Vector3 {
    /// x
    pub x: f32,
    /// y
    pub y: f32,
    /// z
    pub z: f32,
}

/// `SRT_VECTOR3_ZERO`.
pub const ZERO: Vector3 = Vector3::new(0.0, 0.0, 0.0);
/// `SRT_VECTOR3_UNIT_X`.
pub const UNIT_X: Vector3 = Vector3::new(1.0, 0.0, 0.0);
/// `SRT_VECTOR3_UNIT_Y`.
pub const UNIT_Y: Vector3 = Vector3::new(0.0, 1.0, 0.0);
/// `SRT_VECTOR3_UNIT_Z`.
pub const UNIT_Z: Vector3 = Vector3::new(0.0, 0.0, 1.0);

impl Vector3 {
    /// A vector from its components.
    pub const fn new(x: f32, y: f32, z: f32) -> Self {
        Self { x, y, z }
    }

    /// The vector in `Real` precision.
    pub fn to_vec3(self) -> Vec3 {
        Vec3::new(self.x as Real, self.y as Real, self.z as Real)
    }

    /// A `Real` vector rounded to float, as the original stores every point.
    pub fn from_vec3(v: Vec3) -> Self {
        Self::new(v.x as f32, v.y as f32, v.z as f32)
    }
}

/// `srtVec3_Add`: a + b.
pub fn add(a: &Vector3, b: &Vector3) -> Vector3 {
    Vector3::new(a.x + b.x, a.y + b.y, a.z + b.z)
}

/// `srtVec3_Sub`: a − b.
pub fn sub(a: &Vector3, b: &Vector3) -> Vector3 {
    Vector3::new(a.x - b.x, a.y - b.y, a.z - b.z)
}

/// `srtVec3_Mult`: v × s, with a float scalar.
pub fn mult(v: &Vector3, s: f32) -> Vector3 {
    Vector3::new(v.x * s, v.y * s, v.z * s)
}

/// `srtVec3_Dot`: the dot product, in float.
pub fn dot(u: &Vector3, v: &Vector3) -> f32 {
    u.x * v.x + u.y * v.y + u.z * v.z
}

/// `srtVec3_Equals`: all three components exactly equal.
pub fn equals(u: &Vector3, v: &Vector3) -> bool {
    u.x == v.x && u.y == v.y && u.z == v.z
}

/// `srtVec3_Normalize`: in place. The squared length is taken in `Real`; when it is at most
/// `Real::EPSILON` the vector is left as it is (the zero vector stays zero, with no NaN).
pub fn normalize(v: &mut Vector3) {
    let (x, y, z) = (v.x as Real, v.y as Real, v.z as Real);
    let len2 = x * x + y * y + z * z;
    if len2 <= Real::EPSILON {
        return;
    }
    let len = len2.sqrt();
    *v = Vector3::new((x / len) as f32, (y / len) as f32, (z / len) as f32);
}

/// `srtVec3_Reflect`: v mirrored about the plane with unit normal n, v − 2(v·n)n, so an
/// incoming direction becomes the outgoing one.
pub fn reflect(v: &Vector3, n: &Vector3) -> Vector3 {
    sub(v, &mult(n, 2.0 * dot(v, n)))
}

/// `srtVec3_Cross`: the right-handed cross product (X × Y = Z).
pub fn cross(u: &Vector3, v: &Vector3) -> Vector3 {
    Vector3::new(
        u.y * v.z - u.z * v.y,
        u.z * v.x - u.x * v.z,
        u.x * v.y - u.y * v.x,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_is_componentwise_in_float() {
        let a = Vector3::new(1.0, 2.0, 3.0);
        let b = Vector3::new(0.5, -1.0, 4.0);
        assert_eq!(add(&a, &b), Vector3::new(1.5, 1.0, 7.0));
        assert_eq!(sub(&a, &b), Vector3::new(0.5, 3.0, -1.0));
        assert_eq!(mult(&a, 2.0), Vector3::new(2.0, 4.0, 6.0));
        assert_eq!(dot(&a, &b), 0.5 - 2.0 + 12.0);
        assert!(equals(&a, &a) && !equals(&a, &b));
        // 0.1 is stored as a float.
        assert_eq!(Vector3::from_vec3(Vec3::new(0.1, 0.0, 0.0)).x, 0.1f32);
    }

    #[test]
    fn cross_is_right_handed() {
        assert_eq!(cross(&UNIT_X, &UNIT_Y), UNIT_Z);
        assert_eq!(cross(&UNIT_Y, &UNIT_Z), UNIT_X);
        assert_eq!(cross(&UNIT_Z, &UNIT_X), UNIT_Y);
    }

    #[test]
    fn normalize_leaves_tiny_vectors_alone() {
        let mut v = Vector3::new(3.0, 0.0, 4.0);
        normalize(&mut v);
        assert_eq!(v, Vector3::new(0.6, 0.0, 0.8));
        let mut zero = ZERO;
        normalize(&mut zero);
        assert_eq!(zero, ZERO);
        let mut tiny = Vector3::new(1e-9, 0.0, 0.0);
        normalize(&mut tiny);
        assert_eq!(tiny, Vector3::new(1e-9, 0.0, 0.0));
    }

    #[test]
    fn reflect_turns_an_incoming_direction_into_the_outgoing_one() {
        let r = reflect(&Vector3::new(1.0, -1.0, 0.0), &UNIT_Y);
        assert_eq!(r, Vector3::new(1.0, 1.0, 0.0));
    }
}
