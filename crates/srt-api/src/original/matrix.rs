//! `srtMatrix.h`: 4×4 matrices in OpenGL's layout (`m[4*c + r]` is row r, column c of a
//! matrix acting on column vectors; the translation in `m[12..14]`). Rotations take radians.

use super::vector::Vector3;
use srt_core::math::{Mat4, Real};

/// The original's `srtMatrix44`.
pub type Matrix44 = [Real; 16];

/// `SRT_MATRIX44_IDENTITY`.
pub const IDENTITY: Matrix44 = [
    1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
];

/// `srtMat44_Add`: the element-wise sum.
pub fn add(a: &Matrix44, b: &Matrix44) -> Matrix44 {
    std::array::from_fn(|i| a[i] + b[i])
}

/// `srtMat44_Mult(a, b, p)`: the row-by-column product of the arrays read row-major, which in
/// the column-vector reading is **b·a**: the result applies `a` first, then `b`.
pub fn mult(a: &Matrix44, b: &Matrix44) -> Matrix44 {
    std::array::from_fn(|k| {
        let (i, j) = (k / 4, k % 4);
        (0..4).map(|n| a[4 * i + n] * b[4 * n + j]).sum()
    })
}

/// `srtMat44_Identity`.
pub fn identity(m: &mut Matrix44) {
    *m = IDENTITY;
}

/// `srtMat44_Translation`: overwrites `m` with a translation.
pub fn translation(m: &mut Matrix44, tx: Real, ty: Real, tz: Real) {
    *m = IDENTITY;
    m[12] = tx;
    m[13] = ty;
    m[14] = tz;
}

/// `srtMat44_Scale`: overwrites `m` with a diagonal scale.
pub fn scale(m: &mut Matrix44, sx: Real, sy: Real, sz: Real) {
    *m = IDENTITY;
    m[0] = sx;
    m[5] = sy;
    m[10] = sz;
}

/// Overwrites `m` with a rotation by `angle` radians in the plane of axes `i` → `j`
/// (counter-clockwise seen from the third axis).
fn rotation(m: &mut Matrix44, i: usize, j: usize, angle: Real) {
    let (s, c) = angle.sin_cos();
    *m = IDENTITY;
    m[5 * i] = c;
    m[4 * i + j] = s;
    m[4 * j + i] = -s;
    m[5 * j] = c;
}

/// `srtMat44_RotationX`: radians, right-handed (+y turns toward +z).
pub fn rotation_x(m: &mut Matrix44, rx: Real) {
    rotation(m, 1, 2, rx);
}

/// `srtMat44_RotationY`: radians, right-handed (+z turns toward +x).
pub fn rotation_y(m: &mut Matrix44, ry: Real) {
    rotation(m, 2, 0, ry);
}

/// `srtMat44_RotationZ`: radians, right-handed (+x turns toward +y).
pub fn rotation_z(m: &mut Matrix44, rz: Real) {
    rotation(m, 0, 1, rz);
}

/// `srtMat44_Inverse`: the inverse, or `None` for a singular matrix (a zero or non-finite
/// determinant, or a non-finite result). **Fixed:** the original held the determinant in a
/// `float`, so tiny regular matrices (uniform scale 1e-20) failed and results were rounded to
/// float; here it is a `Real`.
pub fn inverse(m: &Matrix44) -> Option<Matrix44> {
    let mat = Mat4::from_cols_array(m);
    let det = mat.determinant();
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = mat.inverse().to_cols_array();
    inv.iter().all(|v| v.is_finite()).then_some(inv)
}

/// `srtMat44_Transpose`. (Fixed: in place works; the original had no temporary.)
pub fn transpose(m: &Matrix44) -> Matrix44 {
    std::array::from_fn(|k| m[4 * (k % 4) + k / 4])
}

/// `srtMat44_Transform_Point`: M·(x, y, z, 1) with the bottom row ignored (no divide), in
/// `Real`, rounded to float.
pub fn transform_point(v: &Vector3, m: &Matrix44) -> Vector3 {
    let w = transform_normal_real(v, m);
    Vector3::new(
        (w[0] + m[12]) as f32,
        (w[1] + m[13]) as f32,
        (w[2] + m[14]) as f32,
    )
}

fn transform_normal_real(v: &Vector3, m: &Matrix44) -> [Real; 3] {
    let (x, y, z) = (v.x as Real, v.y as Real, v.z as Real);
    std::array::from_fn(|r| m[r] * x + m[4 + r] * y + m[8 + r] * z)
}

/// `srtMat44_Transform_Normal`: only the upper-left 3×3 times v (no translation, no inverse
/// transpose, no normalisation: right for normals under rotations and uniform scales).
pub fn transform_normal(v: &Vector3, m: &Matrix44) -> Vector3 {
    let w = transform_normal_real(v, m);
    Vector3::new(w[0] as f32, w[1] as f32, w[2] as f32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::original::vector::{UNIT_X, UNIT_Y, UNIT_Z};

    fn close(a: Vector3, b: Vector3) -> bool {
        (a.x - b.x).abs() < 1e-6 && (a.y - b.y).abs() < 1e-6 && (a.z - b.z).abs() < 1e-6
    }

    fn quarter() -> Real {
        std::f64::consts::FRAC_PI_2 as Real
    }

    #[test]
    fn rotations_are_right_handed() {
        let mut m = IDENTITY;
        rotation_x(&mut m, quarter());
        assert!(close(transform_normal(&UNIT_Y, &m), UNIT_Z));
        rotation_y(&mut m, quarter());
        assert!(close(transform_normal(&UNIT_Z, &m), UNIT_X));
        assert!(close(
            transform_normal(&UNIT_X, &m),
            Vector3::new(0.0, 0.0, -1.0)
        ));
        rotation_z(&mut m, quarter());
        assert!(close(transform_normal(&UNIT_X, &m), UNIT_Y));
    }

    #[test]
    fn mult_applies_its_first_argument_first() {
        let (mut t, mut r) = (IDENTITY, IDENTITY);
        translation(&mut t, 10.0, 0.0, 0.0);
        rotation_y(&mut r, quarter());
        let p = transform_point(&Vector3::new(1.0, 2.0, 3.0), &mult(&t, &r));
        assert!(close(p, Vector3::new(3.0, 2.0, -11.0)), "{p:?}");
        assert_eq!(mult(&IDENTITY, &t), t);
    }

    #[test]
    fn transforms_ignore_what_they_should() {
        let mut s = IDENTITY;
        scale(&mut s, 2.0, 3.0, 4.0);
        s[12] = 5.0;
        s[3] = 7.0; // the bottom row is never read
        let v = Vector3::new(1.0, 1.0, 1.0);
        assert_eq!(transform_normal(&v, &s), Vector3::new(2.0, 3.0, 4.0));
        assert_eq!(transform_point(&v, &s), Vector3::new(7.0, 3.0, 4.0));
    }

    #[test]
    fn inverse_uses_a_real_determinant() {
        let mut s = IDENTITY;
        scale(&mut s, 3.0, 3.0, 3.0);
        let inv = inverse(&s).unwrap();
        assert!((inv[0] - 1.0 / 3.0).abs() < 1e-6);
        #[cfg(not(feature = "single"))]
        {
            scale(&mut s, 1e-20, 1e-20, 1e-20);
            assert_eq!(inverse(&s).unwrap()[0], 1e20);
        }
        assert_eq!(inverse(&[0.0; 16]), None);
        let mut t = IDENTITY;
        translation(&mut t, 1.0, 2.0, 3.0);
        assert_eq!(inverse(&t).unwrap()[12..15], [-1.0, -2.0, -3.0]);
    }

    #[test]
    fn add_and_transpose() {
        let m: Matrix44 = std::array::from_fn(|i| i as Real);
        assert_eq!(add(&m, &m)[15], 30.0);
        let t = transpose(&m);
        assert_eq!((t[1], t[4], t[12]), (4.0, 1.0, 3.0));
        assert_eq!(transpose(&t), m);
    }
}
