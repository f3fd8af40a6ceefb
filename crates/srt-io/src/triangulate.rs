//! Ear clipping of a polygon that may be concave and a little non-planar (never a fan: a fan
//! is wrong for concave faces).
//!
//! Plain ear clipping is quadratic, so a polygon of more than [`SMALL_POLYGON`] vertices is
//! triangulated otherwise, in bounded time:
//! - **convex** (within a tolerance, so that circles and discs whose coordinates were rounded
//!   pass): by halving, in linear time: every other corner is cut off as a triangle, and again
//!   on what is left, so the triangles stay well shaped (a fan would make slivers); every cut
//!   is checked to turn left, so a dent or a bay sends the polygon to the next rule;
//! - concave, up to [`MAX_CONCAVE`] vertices: by the `earcut` crate (georust's port of
//!   Mapbox's earcut: ear clipping over a z-order hash, fast on real outlines but quadratic on
//!   adversarial ones, about 1 s at the cap), its triangles turned to the polygon's winding;
//! - a concave polygon past that gives no triangles: the loader reports it as skipped.

use srt_core::math::{Real, Vec2, Vec3};

/// Polygons up to this many vertices are ear clipped here; larger ones by `earcut`.
pub const SMALL_POLYGON: usize = 64;

/// The most vertices triangulated; a larger polygon gives no triangles, so it is reported as
/// degenerate.
const MAX_VERTICES: usize = 1 << 24;

/// The most vertices of a concave polygon handed to `earcut`, whose worst case is quadratic
/// (a 2^15-vertex star takes about a second).
pub const MAX_CONCAVE: usize = 1 << 15;

/// How concave (as twice a triangle's area over the polygon's squared extent) a cut of the
/// halving fan may be and still be taken: the slight concavity of vertices on a circle or line
/// printed to a few digits, as SPD files print them, which is input noise rather than
/// rounding in the arithmetic, hence a fixed value for both precisions.
const HALVING_CONCAVITY: Real = 1e-9;

/// Triangles of a convex outline `p` (counter-clockwise) by halving: cut off every other
/// corner, then again on what is left; `n - 2` triangles in linear time, in the outline's
/// winding, well shaped (a fan would make slivers). `None` unless the outline turns once in
/// all and every corner cut, at every level, turns left or straight within
/// [`HALVING_CONCAVITY`] of the squared diameter (so rounded coordinates pass, a dent or a bay does not).
fn halving(p: &[Vec2]) -> Option<Vec<[usize; 3]>> {
    let n = p.len();
    let mut turning = 0.0f64;
    for i in 0..n {
        let (a, b, c) = (p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
        let (e1, e2) = (b - a, c - b);
        turning += (e1.perp_dot(e2) as f64).atan2(e1.dot(e2) as f64);
    }
    if (turning - std::f64::consts::TAU).abs() > 0.01 {
        return None;
    }
    let (lo, hi) = p
        .iter()
        .fold((p[0], p[0]), |(lo, hi), &q| (lo.min(q), hi.max(q)));
    let tolerance = -HALVING_CONCAVITY * (hi - lo).length_squared();
    let cut = |t: [usize; 3], out: &mut Vec<[usize; 3]>| {
        let (a, b, c) = (p[t[0]], p[t[1]], p[t[2]]);
        out.push(t);
        (b - a).perp_dot(c - a) >= tolerance
    };
    let mut out = Vec::with_capacity(n - 2);
    let mut idx: Vec<usize> = (0..n).collect();
    while idx.len() > 3 {
        let m = idx.len();
        // Corners 1, 3, 5, … are cut; with an even count the last triangle closes on corner 0.
        let last = if m % 2 == 0 { m / 2 } else { (m - 1) / 2 };
        for j in 0..last {
            if !cut([idx[2 * j], idx[2 * j + 1], idx[(2 * j + 2) % m]], &mut out) {
                return None;
            }
        }
        idx = idx.into_iter().step_by(2).collect();
        if idx.len() < 3 {
            return Some(out);
        }
    }
    cut([idx[0], idx[1], idx[2]], &mut out).then_some(out)
}

/// Triangles of a large polygon from `earcut`, counter-clockwise in the plane like `p`.
fn earcut_large(p: &[Vec2]) -> Vec<[usize; 3]> {
    let mut flat: Vec<usize> = Vec::new();
    earcut::Earcut::new().earcut(
        p.iter().map(|q| [q.x as f64, q.y as f64]),
        &[] as &[usize],
        &mut flat,
    );
    flat.chunks_exact(3)
        .map(|t| {
            let (a, b, c) = (p[t[0]], p[t[1]], p[t[2]]);
            if (b - a).perp_dot(c - a) < 0.0 {
                [t[0], t[2], t[1]]
            } else {
                [t[0], t[1], t[2]]
            }
        })
        .collect()
}

/// Triangles (as vertex indices, in the polygon's winding) covering the polygon, found by
/// ear clipping in the plane of its Newell normal. Returns fewer triangles (possibly none)
/// for a degenerate or self-intersecting outline.
pub fn ear_clip(vertices: &[Vec3]) -> Vec<[usize; 3]> {
    let n = vertices.len();
    if !(3..=MAX_VERTICES).contains(&n) {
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
    if n > SMALL_POLYGON {
        return match halving(&p) {
            Some(tris) => tris,
            None if n <= MAX_CONCAVE => earcut_large(&p),
            None => Vec::new(),
        };
    }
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

    /// A star of `n` points (concave), in the plane z = 0.2 y.
    fn star(n: usize) -> Vec<Vec3> {
        (0..n)
            .map(|i| {
                let a = i as Real / n as Real * std::f64::consts::TAU as Real;
                let r = if i % 2 == 0 { 1.0 } else { 0.6 };
                Vec3::new(r * a.cos(), r * a.sin(), 0.2 * r * a.sin())
            })
            .collect()
    }

    #[test]
    fn large_polygons_are_covered_exactly_in_their_winding() {
        for n in [SMALL_POLYGON + 2, 1000, 8000] {
            let vs = star(n);
            let tris = ear_clip(&vs);
            assert_eq!(tris.len(), n - 2, "n = {n}");
            // The area of the star equals the sum of its fan triangles (it is star-shaped
            // about the origin), and every triangle faces the same way as the outline.
            let o = Vec3::ZERO;
            let fan: Real = (0..n)
                .map(|i| 0.5 * (vs[i] - o).cross(vs[(i + 1) % n] - o).length())
                .sum();
            // Summing thousands of areas: f32 keeps about 3 digits of the total.
            let tolerance = if std::mem::size_of::<Real>() == 4 {
                1e-3
            } else {
                1e-6
            };
            assert!((area(&vs, &tris) - fan).abs() < tolerance * fan, "n = {n}");
            let normal = (vs[0] - o).cross(vs[1] - o);
            assert!(tris
                .iter()
                .all(|t| { (vs[t[1]] - vs[t[0]]).cross(vs[t[2]] - vs[t[0]]).dot(normal) > 0.0 }));
        }
    }

    #[test]
    fn rounded_circles_are_halved_into_well_shaped_triangles() {
        for n in [SMALL_POLYGON + 1, 1000, 1001, 1 << 18] {
            // Coordinates rounded to 7 decimals: tiny concavities everywhere.
            let vs: Vec<Vec3> = (0..n)
                .map(|i| {
                    let a = i as f64 / n as f64 * std::f64::consts::TAU;
                    let r = |v: f64| ((v * 1e7).round() / 1e7) as Real;
                    Vec3::new(r(a.cos()), r(a.sin()), 0.0)
                })
                .collect();
            let tris = ear_clip(&vs);
            assert_eq!(tris.len(), n - 2, "n = {n}");
            let circle = (n as Real) * 0.5 * (std::f64::consts::TAU as Real / n as Real).sin();
            assert!((area(&vs, &tris) - circle).abs() < 1e-4, "n = {n}");
            let mut used = vec![0usize; n];
            for t in &tris {
                for &i in t {
                    used[i] += 1;
                }
            }
            assert!(used.iter().all(|&u| u > 0), "every vertex is a corner");
        }
    }

    #[test]
    fn a_crescent_is_not_halved() {
        // A finely tessellated crescent: every corner turns by little, but the inner arc bends
        // the wrong way, so halving would fill its bay; earcut covers it exactly.
        let n = 400;
        let mut vs = Vec::new();
        for i in 0..n {
            let a = i as Real / n as Real * 3.0;
            vs.push(Vec3::new(a.cos() * 2.0, a.sin() * 2.0, 0.0));
        }
        for i in 0..n {
            let a = 3.0 - i as Real / n as Real * 3.0;
            vs.push(Vec3::new(a.cos() * 1.8, a.sin() * 1.8, 0.0));
        }
        let tris = ear_clip(&vs);
        let ring = 0.5 * 3.0 * (2.0 * 2.0 - 1.8 * 1.8);
        assert!(
            (area(&vs, &tris) - ring).abs() < 0.01 * ring,
            "{}",
            area(&vs, &tris)
        );
    }

    #[test]
    fn a_huge_concave_outline_is_refused_in_bounded_time() {
        let vs = star(MAX_CONCAVE + 2);
        assert!(ear_clip(&vs).is_empty());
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
