//! Ear clipping of a polygon that may be concave and a little non-planar (never a fan: a fan
//! is wrong for concave faces).

use srt_core::math::{Real, Vec2, Vec3};

/// Triangles (as vertex indices, in the polygon's winding) covering the polygon, found by
/// ear clipping in the plane of its Newell normal. Returns fewer triangles (possibly none)
/// for a degenerate or self-intersecting outline.
pub fn ear_clip(vertices: &[Vec3]) -> Vec<[usize; 3]> {
    let n = vertices.len();
    if n < 3 {
        return Vec::new();
    }
    let mut normal = Vec3::ZERO;
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[(i + 1) % n]);
        normal += Vec3::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        );
    }
    if normal.length_squared() == 0.0 || !normal.is_finite() {
        return Vec::new();
    }
    let normal = normal.normalize();
    let u = normal.any_orthonormal_vector();
    let w = normal.cross(u);
    let p: Vec<Vec2> = vertices
        .iter()
        .map(|v| Vec2::new(v.dot(u), v.dot(w)))
        .collect();
    let cross = |a: Vec2, b: Vec2, c: Vec2| (b - a).perp_dot(c - a);
    let mut idx: Vec<usize> = (0..n).collect();
    let mut out = Vec::with_capacity(n - 2);
    let mut guard = 0;
    while idx.len() > 3 && guard < 2 * n * n {
        guard += 1;
        let m = idx.len();
        let mut clipped = false;
        for k in 0..m {
            let (ia, ib, ic) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            let (a, b, c) = (p[ia], p[ib], p[ic]);
            // Convex corner (counter-clockwise in this plane, which the Newell normal makes the
            // polygon's own winding), with no other vertex inside the triangle.
            if cross(a, b, c) <= 0.0 {
                continue;
            }
            let blocked = idx.iter().any(|&j| {
                if j == ia || j == ib || j == ic {
                    return false;
                }
                let q = p[j];
                cross(a, b, q) >= 0.0 && cross(b, c, q) >= 0.0 && cross(c, a, q) >= 0.0
            });
            if blocked {
                continue;
            }
            out.push([ia, ib, ic]);
            idx.remove(k);
            clipped = true;
            break;
        }
        if !clipped {
            break;
        }
    }
    if idx.len() == 3 {
        let (a, b, c) = (p[idx[0]], p[idx[1]], p[idx[2]]);
        if cross(a, b, c).abs() > Real::EPSILON * (b - a).length_squared() {
            out.push([idx[0], idx[1], idx[2]]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(vs: &[Vec3], tris: &[[usize; 3]]) -> Real {
        tris.iter()
            .map(|t| 0.5 * (vs[t[1]] - vs[t[0]]).cross(vs[t[2]] - vs[t[0]]).length())
            .sum()
    }

    #[test]
    fn concave_polygon_is_covered_exactly() {
        // An L of area 3, in a tilted plane.
        let l: Vec<Vec3> = [
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]
        .iter()
        .map(|&(x, y)| Vec3::new(x, y, 0.3 * x))
        .collect();
        let tris = ear_clip(&l);
        assert_eq!(tris.len(), 4);
        // The plane z = 0.3 x stretches areas by sqrt(1 + 0.3²).
        let expected = 3.0 * (1.0 + 0.09 as Real).sqrt();
        assert!(
            (area(&l, &tris) - expected).abs() < 1e-6,
            "{}",
            area(&l, &tris)
        );
    }

    #[test]
    fn clockwise_input_works_too() {
        let sq: Vec<Vec3> = [(0.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, 0.0)]
            .iter()
            .map(|&(x, y)| Vec3::new(x, y, 0.0))
            .collect();
        assert_eq!(ear_clip(&sq).len(), 2);
        assert!((area(&sq, &ear_clip(&sq)) - 1.0).abs() < 1e-9);
    }
}
