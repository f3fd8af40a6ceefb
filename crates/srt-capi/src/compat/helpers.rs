//! The original's value helpers (`srtMath.h`, `srtVector.h`, `srtColor.h`, `srtMatrix.h`,
//! `srtShapes.h`, `srtRay.h`): each reads its pointers, calls [`srt_api::original`], and
//! writes the results. A null pointer where a value is needed records `SRT_INVALID_VALUE`
//! and gives a zero result (the original crashed); null out-pointers are skipped.

use crate::{srtReal, with_state};
use srt_api::original::{color, matrix, ray, scalar, shapes, vector};
use srt_api::original::{BoxShape, Color, Hit, Ray, Sphere, Vector3};
use srt_api::ApiError;
use std::ffi::{c_char, c_double, c_int, c_uint};

extern "C" {
    /// The C library's printf, so that the print helpers interleave with the program's own
    /// buffered output.
    fn printf(format: *const c_char, ...) -> c_int;
}

/// The original's `srtPolygon`: vertices, their count, and the plane n·x = d.
#[repr(C)]
pub struct srtPolygon {
    v: *mut Vector3,
    n: c_int,
    plane_normal: Vector3,
    plane_distance: srtReal,
}

fn invalid() {
    with_state(|s| s.record(ApiError::InvalidValue));
}

/// Reads a value through a pointer that may be null (recording `SRT_INVALID_VALUE`).
///
/// # Safety
/// `p` is null or points to a valid `T`.
unsafe fn read<T: Copy>(p: *const T) -> Option<T> {
    // SAFETY: the caller promises null or valid.
    let v = unsafe { p.as_ref() }.copied();
    if v.is_none() {
        invalid();
    }
    v
}

/// Writes through an out-pointer unless it is null.
///
/// # Safety
/// `p` is null or points to writable memory for a `T`.
unsafe fn write<T>(p: *mut T, v: T) {
    if !p.is_null() {
        // SAFETY: non-null, and the caller promises it is writable.
        unsafe { p.write(v) };
    }
}

/// `count` values from `p` (null or a negative count record `SRT_INVALID_VALUE`).
///
/// # Safety
/// `p` is null or points to `count` valid values.
unsafe fn slice<'a, T>(p: *const T, count: c_int) -> Option<&'a [T]> {
    if p.is_null() || count < 0 {
        invalid();
        return None;
    }
    // SAFETY: non-null, and the caller promises `count` readable values.
    Some(unsafe { std::slice::from_raw_parts(p, count as usize) })
}

/// 16 values (a matrix) from `m`.
///
/// # Safety
/// `m` is null or points to 16 valid values.
unsafe fn mat(m: *const srtReal) -> Option<matrix::Matrix44> {
    // SAFETY: forwarded.
    unsafe { read(m as *const matrix::Matrix44) }
}

// ----- srtMath.h ------------------------------------------------------------------------------

/// `srtCos`: the C library's cosine, in radians.
#[no_mangle]
pub extern "C" fn srtCos(x: srtReal) -> srtReal {
    x.cos()
}

/// `srtSin`.
#[no_mangle]
pub extern "C" fn srtSin(x: srtReal) -> srtReal {
    x.sin()
}

/// `srtTan`.
#[no_mangle]
pub extern "C" fn srtTan(x: srtReal) -> srtReal {
    x.tan()
}

/// `srtSqrt`.
#[no_mangle]
pub extern "C" fn srtSqrt(x: srtReal) -> srtReal {
    x.sqrt()
}

/// `srtMin`: the second argument unless `a < b`.
#[no_mangle]
pub extern "C" fn srtMin(a: srtReal, b: srtReal) -> srtReal {
    scalar::min(a, b)
}

/// `srtMax`: the second argument unless `a > b`.
#[no_mangle]
pub extern "C" fn srtMax(a: srtReal, b: srtReal) -> srtReal {
    scalar::max(a, b)
}

/// `srtClamp`.
#[no_mangle]
pub extern "C" fn srtClamp(value: srtReal, min: srtReal, max: srtReal) -> srtReal {
    scalar::clamp(value, min, max)
}

/// `degreesToRadians`, through `SRT_PI`.
#[no_mangle]
pub extern "C" fn degreesToRadians(degrees: srtReal) -> srtReal {
    scalar::degrees_to_radians(degrees)
}

/// `radiansToDegrees`, through `SRT_PI`.
#[no_mangle]
pub extern "C" fn radiansToDegrees(radians: srtReal) -> srtReal {
    scalar::radians_to_degrees(radians)
}

// ----- srtVector.h ----------------------------------------------------------------------------

/// Applies `f` to two values read through pointers (the default result if either is null).
///
/// # Safety
/// Both are null or valid.
unsafe fn both<T: Copy, R: Default>(a: *const T, b: *const T, f: impl FnOnce(&T, &T) -> R) -> R {
    // SAFETY: forwarded.
    match unsafe { (read(a), read(b)) } {
        (Some(a), Some(b)) => f(&a, &b),
        _ => R::default(),
    }
}

/// `srtVec3_Add`: a + b.
///
/// # Safety
/// `a` and `b` are null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtVec3_Add(a: *const Vector3, b: *const Vector3) -> Vector3 {
    // SAFETY: forwarded.
    unsafe { both(a, b, vector::add) }
}

/// `srtVec3_Sub`: a − b.
///
/// # Safety
/// `a` and `b` are null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtVec3_Sub(a: *const Vector3, b: *const Vector3) -> Vector3 {
    // SAFETY: forwarded.
    unsafe { both(a, b, vector::sub) }
}

/// `srtVec3_Cross`: right-handed.
///
/// # Safety
/// `u` and `v` are null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtVec3_Cross(u: *const Vector3, v: *const Vector3) -> Vector3 {
    // SAFETY: forwarded.
    unsafe { both(u, v, vector::cross) }
}

/// `srtVec3_Reflect`: v − 2(v·n)n.
///
/// # Safety
/// `v` and `n` are null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtVec3_Reflect(v: *const Vector3, n: *const Vector3) -> Vector3 {
    // SAFETY: forwarded.
    unsafe { both(v, n, vector::reflect) }
}

/// `srtVec3_Mult`: v × s (a float scalar).
///
/// # Safety
/// `v` is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtVec3_Mult(v: *const Vector3, s: f32) -> Vector3 {
    // SAFETY: forwarded.
    unsafe { read(v) }.map_or_else(Vector3::default, |v| vector::mult(&v, s))
}

/// `srtVec3_Dot`: in float.
///
/// # Safety
/// `u` and `v` are null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtVec3_Dot(u: *const Vector3, v: *const Vector3) -> f32 {
    // SAFETY: forwarded.
    unsafe { both(u, v, vector::dot) }
}

/// `srtVec3_Equals`: 1 if all three components are exactly equal.
///
/// # Safety
/// `u` and `v` are null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtVec3_Equals(u: *const Vector3, v: *const Vector3) -> c_int {
    // SAFETY: forwarded.
    unsafe { both(u, v, |u, v| vector::equals(u, v) as c_int) }
}

/// `srtVec3_Normalize`: in place; a squared length ≤ `SRT_REAL_EPSILON` is left as it is.
///
/// # Safety
/// `v` is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtVec3_Normalize(v: *mut Vector3) {
    // SAFETY: forwarded.
    if let Some(mut x) = unsafe { read(v) } {
        vector::normalize(&mut x);
        // SAFETY: read succeeded, so `v` is valid.
        unsafe { write(v, x) };
    }
}

/// `srtVec3_Print`: `{ x, y, z }` with `%f`, no newline, through C's stdout.
///
/// # Safety
/// `v` is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtVec3_Print(v: *const Vector3) {
    // SAFETY: forwarded.
    if let Some(v) = unsafe { read(v) } {
        let f = |x: f32| x as c_double;
        // SAFETY: the format takes three doubles.
        unsafe { printf(c"{ %f, %f, %f }".as_ptr(), f(v.x), f(v.y), f(v.z)) };
    }
}

// ----- srtColor.h -----------------------------------------------------------------------------

/// `srtColor_Mult`: component-wise, alpha included.
///
/// # Safety
/// `a` and `b` are null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtColor_Mult(a: *const Color, b: *const Color) -> Color {
    // SAFETY: forwarded.
    unsafe { both(a, b, color::mult) }
}

/// `srtColor_Add`: all four summed.
///
/// # Safety
/// `a` and `b` are null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtColor_Add(a: *const Color, b: *const Color) -> Color {
    // SAFETY: forwarded.
    unsafe { both(a, b, color::add) }
}

/// `srtColor_Mult_Scalar`: all four × s.
///
/// # Safety
/// `a` is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtColor_Mult_Scalar(a: *const Color, s: srtReal) -> Color {
    // SAFETY: forwarded.
    unsafe { read(a) }.map_or_else(Color::default, |a| color::mult_scalar(&a, s))
}

/// `srtColor_Saturate`: clamps the four components to [0, 1] in place.
///
/// # Safety
/// `c` is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtColor_Saturate(c: *mut Color) {
    // SAFETY: forwarded.
    if let Some(mut x) = unsafe { read(c) } {
        color::saturate(&mut x);
        // SAFETY: read succeeded, so `c` is valid.
        unsafe { write(c, x) };
    }
}

/// `srtColor_Equals`: exact, on all four.
///
/// # Safety
/// `a` and `b` are null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtColor_Equals(a: *const Color, b: *const Color) -> c_int {
    // SAFETY: forwarded.
    unsafe { both(a, b, |a, b| color::equals(a, b) as c_int) }
}

/// `srtColor_Print`: `{ a, r, g, b }` with `%f`, no newline.
///
/// # Safety
/// `c` is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtColor_Print(c: *const Color) {
    // SAFETY: forwarded.
    if let Some(c) = unsafe { read(c) } {
        let f = |x: srtReal| x as c_double;
        // SAFETY: the format takes four doubles.
        unsafe {
            printf(
                c"{ %f, %f, %f, %f }".as_ptr(),
                f(c.a),
                f(c.r),
                f(c.g),
                f(c.b),
            )
        };
    }
}

/// `srtColor_MapRGBA`: 0xAARRGGBB, each channel × 255 truncated.
///
/// # Safety
/// `c` is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtColor_MapRGBA(c: *const Color) -> c_uint {
    // SAFETY: forwarded.
    unsafe { read(c) }.map_or(0, |c| color::map_rgba(&c))
}

// ----- srtMatrix.h ----------------------------------------------------------------------------

/// Writes 16 values through `out` (nothing when it is null).
///
/// # Safety
/// `out` is null or has room for 16 values.
unsafe fn write_mat(out: *mut srtReal, m: matrix::Matrix44) {
    // SAFETY: forwarded.
    unsafe { write(out as *mut matrix::Matrix44, m) };
}

/// `srtMat44_Add`: element-wise (the output may alias either input).
///
/// # Safety
/// Each pointer is null or points to 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtMat44_Add(a: *const srtReal, b: *const srtReal, sum: *mut srtReal) {
    // SAFETY: forwarded; both inputs are copied before the output is written.
    if let (Some(a), Some(b)) = unsafe { (mat(a), mat(b)) } {
        unsafe { write_mat(sum, matrix::add(&a, &b)) };
    }
}

/// `srtMat44_Mult(a, b, p)`: p = b·a in the column-vector reading (a first, then b). The
/// output may alias an input (it could not in the original).
///
/// # Safety
/// Each pointer is null or points to 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtMat44_Mult(
    a: *const srtReal,
    b: *const srtReal,
    product: *mut srtReal,
) {
    // SAFETY: forwarded; both inputs are copied before the output is written.
    if let (Some(a), Some(b)) = unsafe { (mat(a), mat(b)) } {
        unsafe { write_mat(product, matrix::mult(&a, &b)) };
    }
}

/// Overwrites a matrix that may be null (recording `SRT_INVALID_VALUE`).
///
/// # Safety
/// `m` is null or has room for 16 values.
unsafe fn overwrite(m: *mut srtReal, f: impl FnOnce(&mut matrix::Matrix44)) {
    if m.is_null() {
        return invalid();
    }
    let mut x = matrix::IDENTITY;
    f(&mut x);
    // SAFETY: forwarded.
    unsafe { write_mat(m, x) };
}

/// `srtMat44_Identity`.
///
/// # Safety
/// `m` is null or has room for 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtMat44_Identity(m: *mut srtReal) {
    // SAFETY: forwarded.
    unsafe { overwrite(m, matrix::identity) };
}

/// `srtMat44_Translation`.
///
/// # Safety
/// `m` is null or has room for 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtMat44_Translation(
    m: *mut srtReal,
    tx: srtReal,
    ty: srtReal,
    tz: srtReal,
) {
    // SAFETY: forwarded.
    unsafe { overwrite(m, |x| matrix::translation(x, tx, ty, tz)) };
}

/// `srtMat44_Scale`.
///
/// # Safety
/// `m` is null or has room for 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtMat44_Scale(m: *mut srtReal, sx: srtReal, sy: srtReal, sz: srtReal) {
    // SAFETY: forwarded.
    unsafe { overwrite(m, |x| matrix::scale(x, sx, sy, sz)) };
}

/// `srtMat44_RotationX`: radians.
///
/// # Safety
/// `m` is null or has room for 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtMat44_RotationX(m: *mut srtReal, rx: srtReal) {
    // SAFETY: forwarded.
    unsafe { overwrite(m, |x| matrix::rotation_x(x, rx)) };
}

/// `srtMat44_RotationY`: radians.
///
/// # Safety
/// `m` is null or has room for 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtMat44_RotationY(m: *mut srtReal, ry: srtReal) {
    // SAFETY: forwarded.
    unsafe { overwrite(m, |x| matrix::rotation_y(x, ry)) };
}

/// `srtMat44_RotationZ`: radians.
///
/// # Safety
/// `m` is null or has room for 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtMat44_RotationZ(m: *mut srtReal, rz: srtReal) {
    // SAFETY: forwarded.
    unsafe { overwrite(m, |x| matrix::rotation_z(x, rz)) };
}

/// `srtMat44_Inverse`: 1 and the inverse, or 0 with `inverse` untouched for a singular
/// matrix. The determinant is a `srtReal` (the original's `float` one was a bug); `inverse`
/// may alias `m`.
///
/// # Safety
/// Each pointer is null or points to 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtMat44_Inverse(m: *const srtReal, inverse: *mut srtReal) -> c_int {
    // SAFETY: forwarded.
    match unsafe { mat(m) }.and_then(|m| matrix::inverse(&m)) {
        Some(inv) => {
            // SAFETY: forwarded.
            unsafe { write_mat(inverse, inv) };
            1
        }
        None => 0,
    }
}

/// `srtMat44_Transpose` (in place works; it did not in the original).
///
/// # Safety
/// Each pointer is null or points to 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtMat44_Transpose(m: *const srtReal, transpose: *mut srtReal) {
    // SAFETY: forwarded.
    if let Some(m) = unsafe { mat(m) } {
        unsafe { write_mat(transpose, matrix::transpose(&m)) };
    }
}

/// `srtMat44_Transform_Point`: M·(x, y, z, 1), the vector first.
///
/// # Safety
/// `v` is null or valid; `m` is null or points to 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtMat44_Transform_Point(v: *const Vector3, m: *const srtReal) -> Vector3 {
    // SAFETY: forwarded.
    match unsafe { (read(v), mat(m)) } {
        (Some(v), Some(m)) => matrix::transform_point(&v, &m),
        _ => Vector3::default(),
    }
}

/// `srtMat44_Transform_Normal`: the upper-left 3×3 times v.
///
/// # Safety
/// `v` is null or valid; `m` is null or points to 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtMat44_Transform_Normal(
    v: *const Vector3,
    m: *const srtReal,
) -> Vector3 {
    // SAFETY: forwarded.
    match unsafe { (read(v), mat(m)) } {
        (Some(v), Some(m)) => matrix::transform_normal(&v, &m),
        _ => Vector3::default(),
    }
}

/// `srtMat44_Print`: four lines `{ m[r], m[4+r], m[8+r], m[12+r] }`, one per row, with `%f`.
///
/// # Safety
/// `m` is null or points to 16 values.
#[no_mangle]
pub unsafe extern "C" fn srtMat44_Print(m: *const srtReal) {
    // SAFETY: forwarded.
    if let Some(m) = unsafe { mat(m) } {
        for r in 0..4 {
            let f = |i: usize| m[4 * i + r] as c_double;
            // SAFETY: the format takes four doubles.
            unsafe { printf(c"{ %f, %f, %f, %f }\n".as_ptr(), f(0), f(1), f(2), f(3)) };
        }
    }
}

// ----- srtShapes.h ----------------------------------------------------------------------------

/// `srtPoly_Plane`: the unit normal of (v1 − v0) × (v[N−1] − v0) and d = n·centroid.
///
/// # Safety
/// `v` is null or holds `n` vectors; the others are null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtPoly_Plane(
    v: *const Vector3,
    n: c_int,
    centroid: *const Vector3,
    pn: *mut Vector3,
    pd: *mut srtReal,
) {
    // SAFETY: forwarded.
    let (v, c) = unsafe { (slice(v, n), read(centroid)) };
    let (Some(v), Some(c)) = (v, c) else { return };
    match shapes::poly_plane(v, &c) {
        Some((normal, d)) => unsafe {
            // SAFETY: forwarded.
            write(pn, normal);
            write(pd, d);
        },
        None => invalid(),
    }
}

/// `srtTri_IsCCW`: counter-clockwise seen from +y (y ignored).
///
/// # Safety
/// Each is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtTri_IsCCW(
    a: *const Vector3,
    b: *const Vector3,
    c: *const Vector3,
) -> c_int {
    // SAFETY: forwarded.
    match unsafe { (read(a), read(b), read(c)) } {
        (Some(a), Some(b), Some(c)) => shapes::tri_is_ccw(&a, &b, &c) as c_int,
        _ => 0,
    }
}

/// `srtTri_Area`.
///
/// # Safety
/// Each is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtTri_Area(
    a: *const Vector3,
    b: *const Vector3,
    c: *const Vector3,
) -> srtReal {
    // SAFETY: forwarded.
    match unsafe { (read(a), read(b), read(c)) } {
        (Some(a), Some(b), Some(c)) => shapes::tri_area(&a, &b, &c),
        _ => 0.0,
    }
}

/// `srtTri_Centroid`.
///
/// # Safety
/// Each is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtTri_Centroid(
    a: *const Vector3,
    b: *const Vector3,
    c: *const Vector3,
) -> Vector3 {
    // SAFETY: forwarded.
    match unsafe { (read(a), read(b), read(c)) } {
        (Some(a), Some(b), Some(c)) => shapes::tri_centroid(&a, &b, &c),
        _ => Vector3::default(),
    }
}

/// `srtPoly_Centroid`: area-weighted (the vertex mean for a zero area).
///
/// # Safety
/// `v` is null or holds `n` vectors.
#[no_mangle]
pub unsafe extern "C" fn srtPoly_Centroid(v: *const Vector3, n: c_int) -> Vector3 {
    // SAFETY: forwarded.
    unsafe { slice(v, n) }.map_or_else(Vector3::default, shapes::poly_centroid)
}

/// The vertices of a polygon struct.
///
/// # Safety
/// `p` is null or valid, with `v` holding `N` vectors.
unsafe fn poly<'a>(p: *const srtPolygon) -> Option<(&'a [Vector3], Vector3, srtReal)> {
    // SAFETY: forwarded.
    let p = unsafe { p.as_ref() };
    let Some(p) = p else {
        invalid();
        return None;
    };
    // SAFETY: forwarded.
    let v = unsafe { slice(p.v, p.n) }?;
    Some((v, p.plane_normal, p.plane_distance))
}

/// `srtPoly_ContainsPt`: whether the point, on the polygon's plane, is inside it (any planar
/// polygon; the original's worked in the xz plane only).
///
/// # Safety
/// `p` is null or valid; `pt` is null or valid.
#[no_mangle]
pub unsafe extern "C" fn srtPoly_ContainsPt(p: *const srtPolygon, pt: *const Vector3) -> c_int {
    // SAFETY: forwarded.
    match unsafe { (poly(p), read(pt)) } {
        (Some((v, _, _)), Some(pt)) => shapes::poly_contains_pt(v, &pt) as c_int,
        _ => 0,
    }
}

// ----- srtRay.h -------------------------------------------------------------------------------

/// Writes a hit through the out-pointers and returns 1, or returns 0.
///
/// # Safety
/// Each out-pointer is null or writable.
unsafe fn report(hit: Option<Hit>, t: *mut srtReal, pt: *mut Vector3, n: *mut Vector3) -> c_int {
    match hit {
        Some(h) => {
            // SAFETY: forwarded.
            unsafe {
                write(t, h.t);
                write(pt, h.point);
                write(n, h.normal);
            }
            1
        }
        None => 0,
    }
}

/// `srtRay_Sphere`: 1 and t (clamped to 0), the point and the outward unit normal, or 0.
///
/// # Safety
/// `r` and `s` are null or valid; the out-pointers are null or writable.
#[no_mangle]
pub unsafe extern "C" fn srtRay_Sphere(
    r: *const Ray,
    s: *const Sphere,
    t: *mut srtReal,
    pt: *mut Vector3,
    normal: *mut Vector3,
) -> c_int {
    // SAFETY: forwarded.
    let hit = match unsafe { (read(r), read(s)) } {
        (Some(r), Some(s)) => ray::sphere(&r, &s),
        _ => None,
    };
    // SAFETY: forwarded.
    unsafe { report(hit, t, pt, normal) }
}

/// `srtRay_Plane`: 1 when t ≥ 0; t is written unless the ray is parallel.
///
/// # Safety
/// `r` and `pn` are null or valid; `t` is null or writable.
#[no_mangle]
pub unsafe extern "C" fn srtRay_Plane(
    r: *const Ray,
    pn: *const Vector3,
    pd: srtReal,
    t: *mut srtReal,
) -> c_int {
    // SAFETY: forwarded.
    let (Some(r), Some(n)) = (unsafe { (read(r), read(pn)) }) else {
        return 0;
    };
    match ray::plane(&r, &n, pd) {
        Some((tt, ahead)) => {
            // SAFETY: forwarded.
            unsafe { write(t, tt) };
            ahead as c_int
        }
        None => 0,
    }
}

/// `srtRay_Polygon`: the plane hit inside the polygon, with the normal facing the origin.
///
/// # Safety
/// `r` and `p` are null or valid; the out-pointers are null or writable.
#[no_mangle]
pub unsafe extern "C" fn srtRay_Polygon(
    r: *const Ray,
    p: *const srtPolygon,
    t: *mut srtReal,
    pt: *mut Vector3,
    normal: *mut Vector3,
) -> c_int {
    // SAFETY: forwarded.
    let hit = match unsafe { (read(r), poly(p)) } {
        (Some(r), Some((v, n, d))) => ray::polygon(&r, v, &n, d),
        _ => None,
    };
    // SAFETY: forwarded.
    unsafe { report(hit, t, pt, normal) }
}

/// `srtRay_AABB`: the segment origin → origin + direction against [min, max].
///
/// # Safety
/// `r`, `min` and `max` are null or valid; the out-pointers are null or writable.
#[no_mangle]
pub unsafe extern "C" fn srtRay_AABB(
    r: *const Ray,
    min: *const Vector3,
    max: *const Vector3,
    t: *mut srtReal,
    pt: *mut Vector3,
    normal: *mut Vector3,
) -> c_int {
    // SAFETY: forwarded.
    let hit = match unsafe { (read(r), read(min), read(max)) } {
        (Some(r), Some(lo), Some(hi)) => ray::aabb(&r, &lo, &hi),
        _ => None,
    };
    // SAFETY: forwarded.
    unsafe { report(hit, t, pt, normal) }
}

/// `srtRay_Box`: world t, point and normal (the original's were ÷ 5000 and in box space).
///
/// # Safety
/// `r` and `b` are null or valid; the out-pointers are null or writable.
#[no_mangle]
pub unsafe extern "C" fn srtRay_Box(
    r: *const Ray,
    b: *const BoxShape,
    t: *mut srtReal,
    pt: *mut Vector3,
    normal: *mut Vector3,
) -> c_int {
    // SAFETY: forwarded.
    let hit = match unsafe { (read(r), read(b)) } {
        (Some(r), Some(b)) => ray::boxed(&r, &b),
        _ => None,
    };
    // SAFETY: forwarded.
    unsafe { report(hit, t, pt, normal) }
}
