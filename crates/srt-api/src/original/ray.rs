//! `srtRay.h`: rays and the ray–shape helpers. Each returns the hit (the ray parameter `t`,
//! the point and the normal) or `None` for a miss.

use super::matrix::{self, Matrix44};
use super::shapes;
use super::vector::{self, Vector3};
use srt_core::math::{Real, Vec3};

/// The original's `srtRay`: float origin and direction.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: Vector3,
    /// Its direction (unit for `srtRay_Sphere`'s `t` to be a distance).
    pub direction: Vector3,
}

/// The original's `srtSphere`: centre and radius.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sphere {
    /// Centre.
    pub c: Vector3,
    /// Radius.
    pub r: Real,
}

/// The original's `srtBox`: centre, half extents, the rotation given at creation (`xform`) and
/// the matrix taking centre-relative points into box space (`inv_transpose`, an inverse
/// despite its name).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxShape {
    /// Centre.
    pub c: Vector3,
    /// Half extents.
    pub r: Vector3,
    /// The box's rotation (box space to world, about the centre).
    pub xform: Matrix44,
    /// World (relative to the centre) to box space.
    pub inv_transpose: Matrix44,
}

/// A hit: the ray parameter, the point, and the unit normal facing the ray's side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// The ray parameter, in units of the direction's length.
    pub t: Real,
    /// The point hit.
    pub point: Vector3,
    /// The normal there.
    pub normal: Vector3,
}

impl Ray {
    /// origin + t·direction, in `Real`, rounded to float.
    pub fn at(&self, t: Real) -> Vector3 {
        Vector3::from_vec3(self.origin.to_vec3() + self.direction.to_vec3() * t)
    }
}

/// `srtRay_Sphere`: a miss when the line misses, or the origin is outside and the ray points
/// away. On a hit `t` is the nearer root **clamped to 0** (from inside or on the surface the
/// hit is the origin); the normal is the unit outward (point − centre), zero at the centre.
/// (The original required a unit direction; here `t` is in units of the direction's length
/// for any direction.)
pub fn sphere(r: &Ray, s: &Sphere) -> Option<Hit> {
    let (o, d, c) = (r.origin.to_vec3(), r.direction.to_vec3(), s.c.to_vec3());
    let l = o - c;
    let a = d.dot(d);
    let half_b = l.dot(d);
    let cc = l.dot(l) - s.r * s.r;
    let disc = half_b * half_b - a * cc;
    if a == 0.0 || disc < 0.0 || (cc > 0.0 && half_b > 0.0) {
        return None;
    }
    let t = ((-half_b - disc.sqrt()) / a).max(0.0);
    let point = r.at(t);
    let mut normal = vector::sub(&point, &s.c);
    vector::normalize(&mut normal);
    Some(Hit { t, point, normal })
}

/// `srtRay_Plane`, the plane n·x = d: `None` for an exactly parallel direction; otherwise
/// `Some((t, t >= 0))` with t = (d − n·origin)/(n·direction), which the C call writes even
/// on a miss.
pub fn plane(r: &Ray, n: &Vector3, d: Real) -> Option<(Real, bool)> {
    let (o, dir, n) = (r.origin.to_vec3(), r.direction.to_vec3(), n.to_vec3());
    let denom = n.dot(dir);
    if denom == 0.0 {
        return None;
    }
    let t = (d - n.dot(o)) / denom;
    Some((t, t >= 0.0))
}

/// `srtRay_Polygon`: the plane hit, then [`shapes::poly_contains_pt`]. The normal is the plane
/// normal or its negation, whichever faces the ray's origin. **Fixed:** the original chose it
/// by the sign of n·origin + d instead of n·origin − d, right only for planes through the
/// origin.
pub fn polygon(r: &Ray, v: &[Vector3], n: &Vector3, d: Real) -> Option<Hit> {
    let (t, ahead) = plane(r, n, d)?;
    if !ahead {
        return None;
    }
    let point = r.at(t);
    if !shapes::poly_contains_pt(v, &point) {
        return None;
    }
    let side = n.to_vec3().dot(r.origin.to_vec3()) - d;
    let normal = if side < 0.0 {
        vector::sub(&vector::ZERO, n) // 0 − n: no negative zeros
    } else {
        *n
    };
    Some(Hit { t, point, normal })
}

/// The slab test from an origin outside the box [min, max], for t in [0, t_max]: the entry
/// parameter and the outward normal of the entry face (in the box's frame).
fn slabs(o: Vec3, d: Vec3, min: Vec3, max: Vec3, t_max: Real) -> Option<(Real, Vec3)> {
    let inside = (0..3).all(|k| o[k] >= min[k] && o[k] <= max[k]);
    if inside {
        return None;
    }
    let (mut t0, mut t1, mut axis) = (Real::NEG_INFINITY, t_max, 0);
    for k in 0..3 {
        if d[k] == 0.0 {
            if o[k] < min[k] || o[k] > max[k] {
                return None;
            }
            continue;
        }
        let (mut near, mut far) = ((min[k] - o[k]) / d[k], (max[k] - o[k]) / d[k]);
        if near > far {
            std::mem::swap(&mut near, &mut far);
        }
        if near > t0 {
            t0 = near;
            axis = k;
        }
        t1 = t1.min(far);
    }
    if t0 > t1 || t0 < 0.0 {
        return None;
    }
    let mut normal = Vec3::ZERO;
    normal[axis] = -d[axis].signum();
    Some((t0, normal))
}

/// `srtRay_AABB`: treats the ray as the **segment** origin → origin + direction (t in [0, 1]
/// is a fraction of it; farther is a miss). An origin inside is a miss. The normal is the
/// outward axis normal of the entry face.
pub fn aabb(r: &Ray, min: &Vector3, max: &Vector3) -> Option<Hit> {
    let (o, d) = (r.origin.to_vec3(), r.direction.to_vec3());
    let (t, n) = slabs(o, d, min.to_vec3(), max.to_vec3(), 1.0)?;
    Some(Hit {
        t,
        point: r.at(t),
        normal: Vector3::from_vec3(n),
    })
}

/// `srtRay_Box`: the ray moved into box space (minus the centre, then `inv_transpose`) and
/// tested against [−r, r], with no length limit. **Fixed:** the original stretched the
/// direction ×5000 and used the segment test, so its `t` was the distance ÷ 5000, and it
/// returned the point and normal in box space (and printed debug lines); here `t` is the
/// world ray's parameter, and the point and unit normal are in world space.
pub fn boxed(r: &Ray, b: &BoxShape) -> Option<Hit> {
    let rel = vector::sub(&r.origin, &b.c);
    let o = matrix::transform_point(&rel, &b.inv_transpose).to_vec3();
    let d = matrix::transform_normal(&r.direction, &b.inv_transpose).to_vec3();
    let half = b.r.to_vec3().abs();
    let (t, n) = slabs(o, d, -half, half, Real::INFINITY)?;
    // Normals go back to the world by the inverse transpose of the world-to-box map.
    let back = matrix::transpose(&b.inv_transpose);
    let mut normal = matrix::transform_normal(&Vector3::from_vec3(n), &back);
    vector::normalize(&mut normal);
    Some(Hit {
        t,
        point: r.at(t),
        normal,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::original::matrix::IDENTITY;

    fn ray(o: [f32; 3], d: [f32; 3]) -> Ray {
        Ray {
            origin: Vector3::new(o[0], o[1], o[2]),
            direction: Vector3::new(d[0], d[1], d[2]),
        }
    }

    #[test]
    fn sphere_hits_clamp_to_zero_inside() {
        let s = Sphere {
            c: Vector3::new(0.0, 0.0, -5.0),
            r: 1.0,
        };
        let h = sphere(&ray([0.0; 3], [0.0, 0.0, -1.0]), &s).unwrap();
        assert_eq!(h.t, 4.0);
        assert_eq!(h.point, Vector3::new(0.0, 0.0, -4.0));
        assert_eq!(h.normal, Vector3::new(0.0, 0.0, 1.0));
        // A direction of length 2 gives t in its units (2 for the point 4 away).
        assert_eq!(sphere(&ray([0.0; 3], [0.0, 0.0, -2.0]), &s).unwrap().t, 2.0);
        // Pointing away, or missing the line.
        assert_eq!(sphere(&ray([0.0; 3], [0.0, 0.0, 1.0]), &s), None);
        assert_eq!(sphere(&ray([0.0; 3], [0.0, 1.0, 0.0]), &s), None);
        // From inside: t = 0, the origin.
        let h = sphere(&ray([0.0, 0.5, -5.0], [0.0, 0.0, 1.0]), &s).unwrap();
        assert_eq!((h.t, h.point), (0.0, Vector3::new(0.0, 0.5, -5.0)));
        assert_eq!(h.normal, Vector3::new(0.0, 1.0, 0.0));
    }

    #[test]
    fn plane_writes_t_even_behind() {
        let n = Vector3::new(0.0, 1.0, 0.0);
        assert_eq!(
            plane(&ray([0.0, 5.0, 0.0], [0.0, -1.0, 0.0]), &n, 2.0),
            Some((3.0, true))
        );
        assert_eq!(
            plane(&ray([0.0, 5.0, 0.0], [0.0, 1.0, 0.0]), &n, 2.0),
            Some((-3.0, false))
        );
        assert_eq!(plane(&ray([0.0, 5.0, 0.0], [1.0, 0.0, 0.0]), &n, 2.0), None);
    }

    #[test]
    fn polygon_normal_faces_the_origin() {
        let v = [
            Vector3::new(-1.0, 2.6, 1.0),
            Vector3::new(1.0, 2.6, 1.0),
            Vector3::new(1.0, 2.6, -1.0),
            Vector3::new(-1.0, 2.6, -1.0),
        ];
        let n = Vector3::new(0.0, 1.0, 0.0);
        let below = polygon(&ray([0.0, -2.0, 0.0], [0.0, 1.0, 0.0]), &v, &n, 2.6).unwrap();
        assert_eq!(below.normal, Vector3::new(0.0, -1.0, 0.0));
        assert!(below.normal.x.is_sign_positive());
        assert!((below.t - 4.6).abs() < 1e-6);
        let above = polygon(&ray([0.0, 5.0, 0.0], [0.0, -1.0, 0.0]), &v, &n, 2.6).unwrap();
        assert_eq!(above.normal, n);
        assert_eq!(
            polygon(&ray([3.0, 5.0, 0.0], [0.0, -1.0, 0.0]), &v, &n, 2.6),
            None
        );
    }

    #[test]
    fn aabb_is_a_segment_test() {
        let (min, max) = (Vector3::new(-1.0, -1.0, -1.0), Vector3::new(1.0, 1.0, 1.0));
        let h = aabb(&ray([0.0, 0.0, 3.0], [0.0, 0.0, -4.0]), &min, &max).unwrap();
        assert_eq!(
            (h.t, h.point, h.normal),
            (
                0.5,
                Vector3::new(0.0, 0.0, 1.0),
                Vector3::new(0.0, 0.0, 1.0)
            )
        );
        assert_eq!(
            aabb(&ray([0.0, 0.0, 4.0], [0.0, 0.0, -1.0]), &min, &max),
            None
        );
        assert_eq!(aabb(&ray([0.0; 3], [0.0, 0.0, -1.0]), &min, &max), None);
    }

    #[test]
    fn box_hits_are_in_world_space() {
        // A unit box at (0, 0, -5) turned 90° about y.
        let mut rot = IDENTITY;
        matrix::rotation_y(&mut rot, std::f64::consts::FRAC_PI_2 as Real);
        let b = BoxShape {
            c: Vector3::new(0.0, 0.0, -5.0),
            r: Vector3::new(2.0, 0.5, 0.5),
            xform: rot,
            inv_transpose: matrix::inverse(&rot).unwrap(),
        };
        // Turned, the long side runs along z: the front face is 2 from the centre.
        let h = boxed(&ray([0.0, 0.0, 0.0], [0.0, 0.0, -1.0]), &b).unwrap();
        assert!((h.t - 3.0).abs() < 1e-5, "{h:?}");
        assert!((h.point.z + 3.0).abs() < 1e-5);
        assert!((h.normal.z - 1.0).abs() < 1e-6 && h.normal.x.abs() < 1e-6);
        let side = boxed(&ray([3.0, 0.0, -5.5], [-1.0, 0.0, 0.0]), &b).unwrap();
        assert!((side.t - 2.5).abs() < 1e-5 && (side.normal.x - 1.0).abs() < 1e-6);
        assert_eq!(boxed(&ray([3.0, 0.0, 0.0], [0.0, 0.0, -1.0]), &b), None);
    }
}
