//! `srtShapes.h`: the triangle and polygon helpers.

use super::vector::{self, Vector3};
use super::ONE_THIRD;
use srt_core::math::{Real, Vec3};

/// `srtPoly_Plane`: the unit normal n of (v1 − v0) × (v[N−1] − v0), so counter-clockwise
/// vertices face the viewer, and d = n·centroid (the plane n·x = d). `None` for fewer than
/// three vertices.
pub fn poly_plane(v: &[Vector3], centroid: &Vector3) -> Option<(Vector3, Real)> {
    if v.len() < 3 {
        return None;
    }
    let e1 = vector::sub(&v[1], &v[0]);
    let e2 = vector::sub(&v[v.len() - 1], &v[0]);
    let mut n = vector::cross(&e1, &e2);
    vector::normalize(&mut n);
    Some((n, vector::dot(&n, centroid) as Real))
}

/// `srtTri_IsCCW`: **ignores y**: whether a → b → c turns counter-clockwise seen from +y
/// looking down, that is whether the triangle's right-hand normal has a positive y.
/// Collinear and vertical triangles are not.
pub fn tri_is_ccw(a: &Vector3, b: &Vector3, c: &Vector3) -> bool {
    let (a, b, c) = (a.to_vec3(), b.to_vec3(), c.to_vec3());
    (b.z - a.z) * (c.x - a.x) - (b.x - a.x) * (c.z - a.z) > 0.0
}

/// `srtTri_Area`: half the length of the cross product of two edges.
pub fn tri_area(v0: &Vector3, v1: &Vector3, v2: &Vector3) -> Real {
    let c = vector::cross(&vector::sub(v1, v0), &vector::sub(v2, v0));
    0.5 * c.to_vec3().length()
}

/// `srtTri_Centroid`: the mean of the three vertices.
pub fn tri_centroid(v0: &Vector3, v1: &Vector3, v2: &Vector3) -> Vector3 {
    Vector3::from_vec3((v0.to_vec3() + v1.to_vec3() + v2.to_vec3()) * ONE_THIRD)
}

/// `srtPoly_Centroid`: the area-weighted centroid of the fan of triangles from `v[0]`. A polygon
/// of zero area (where the original divided by zero) gives the mean of its vertices; no
/// vertices give the origin.
pub fn poly_centroid(v: &[Vector3]) -> Vector3 {
    if v.is_empty() {
        return Vector3::default();
    }
    let (mut sum, mut area) = (Vec3::ZERO, 0.0);
    for k in 1..v.len().saturating_sub(1) {
        let a = tri_area(&v[0], &v[k], &v[k + 1]);
        sum += tri_centroid(&v[0], &v[k], &v[k + 1]).to_vec3() * a;
        area += a;
    }
    if area > 0.0 {
        Vector3::from_vec3(sum / area)
    } else {
        let mean = v.iter().map(|p| p.to_vec3()).sum::<Vec3>() / v.len() as Real;
        Vector3::from_vec3(mean)
    }
}

/// `srtPoly_ContainsPt`: whether `pt`, projected onto the polygon's plane, lies inside it
/// (even-odd rule, so concave polygons work too). **Fixed:** the original worked in the xz
/// plane only, with a binary search that was right only for convex polygons wound
/// counter-clockwise seen from +y (and always 0 for the others and for vertical ones); this
/// gives the same answers for those and the right ones for every planar polygon.
pub fn poly_contains_pt(v: &[Vector3], pt: &Vector3) -> bool {
    if v.len() < 3 {
        return false;
    }
    // Newell's normal picks the axis to drop.
    let pts: Vec<Vec3> = v.iter().map(|p| p.to_vec3()).collect();
    let mut n = Vec3::ZERO;
    for (i, p) in pts.iter().enumerate() {
        let q = pts[(i + 1) % pts.len()];
        n += Vec3::new(
            (p.y - q.y) * (p.z + q.z),
            (p.z - q.z) * (p.x + q.x),
            (p.x - q.x) * (p.y + q.y),
        );
    }
    let a = n.abs();
    if a.max_element() == 0.0 {
        return false;
    }
    let (u, w) = if a.x >= a.y && a.x >= a.z {
        (1, 2)
    } else if a.y >= a.z {
        (2, 0)
    } else {
        (0, 1)
    };
    let p = pt.to_vec3();
    let (px, py) = (p[u], p[w]);
    let mut inside = false;
    for (i, a) in pts.iter().enumerate() {
        let b = pts[(i + 1) % pts.len()];
        let (ax, ay, bx, by) = (a[u], a[w], b[u], b[w]);
        if (ay > py) != (by > py) && px < ax + (py - ay) * (bx - ax) / (by - ay) {
            inside = !inside;
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square_ccw_from_above() -> Vec<Vector3> {
        // Counter-clockwise seen from +y: x → −z.
        vec![
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(2.0, 1.0, 0.0),
            Vector3::new(2.0, 1.0, -2.0),
            Vector3::new(0.0, 1.0, -2.0),
        ]
    }

    #[test]
    fn is_ccw_looks_down_from_plus_y() {
        let (a, b, c) = (
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 5.0, 0.0),
            Vector3::new(0.0, -3.0, -1.0),
        );
        assert!(tri_is_ccw(&a, &b, &c));
        assert!(!tri_is_ccw(&a, &c, &b));
        // Vertical (in the xy plane): not counter-clockwise.
        assert!(!tri_is_ccw(
            &a,
            &Vector3::new(1.0, 0.0, 0.0),
            &Vector3::new(0.0, 1.0, 0.0)
        ));
    }

    #[test]
    fn plane_area_and_centroids() {
        let sq = square_ccw_from_above();
        let c = poly_centroid(&sq);
        assert_eq!(c, Vector3::new(1.0, 1.0, -1.0));
        let (n, d) = poly_plane(&sq, &c).unwrap();
        assert_eq!((n, d), (Vector3::new(0.0, 1.0, 0.0), 1.0));
        assert_eq!(tri_area(&sq[0], &sq[1], &sq[2]), 2.0);
        assert_eq!(
            tri_centroid(&sq[0], &sq[1], &sq[2]),
            Vector3::new(4.0 / 3.0, 1.0, -2.0 / 3.0)
        );
        // Zero area: the vertex mean, not a division by zero.
        let line = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(2.0, 0.0, 0.0),
        ];
        assert_eq!(poly_centroid(&line), Vector3::new(1.0, 0.0, 0.0));
        assert_eq!(poly_plane(&line[..2], &c), None);
    }

    #[test]
    fn contains_point_for_any_planar_polygon() {
        let sq = square_ccw_from_above();
        assert!(poly_contains_pt(&sq, &Vector3::new(1.0, 1.0, -1.0)));
        assert!(!poly_contains_pt(&sq, &Vector3::new(3.0, 1.0, -1.0)));
        // Wound the other way (the original always said 0).
        let rev: Vec<Vector3> = sq.iter().rev().copied().collect();
        assert!(poly_contains_pt(&rev, &Vector3::new(1.0, 1.0, -1.0)));
        // Vertical, in the xy plane, and concave (an L).
        let l = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(2.0, 0.0, 0.0),
            Vector3::new(2.0, 1.0, 0.0),
            Vector3::new(1.0, 1.0, 0.0),
            Vector3::new(1.0, 2.0, 0.0),
            Vector3::new(0.0, 2.0, 0.0),
        ];
        assert!(poly_contains_pt(&l, &Vector3::new(0.5, 1.5, 0.0)));
        assert!(!poly_contains_pt(&l, &Vector3::new(1.5, 1.5, 0.0)));
    }
}
