//! srt2d against oracles: parry2d (f64) for segments, circles, boxes and convex polygons, and
//! a brute-force closest-edge search for concave polygons; plus the adversarial cases (rays
//! through vertices, along edges, nearly parallel, from far away, tiny and huge polygons).

use glam::DVec2;
use parry2d_f64::math::Vector as PVec;
use parry2d_f64::query::{Ray as PRay, RayCast};
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, Segment as PSegment};
use proptest::prelude::*;
use srt2d::{Aabb, CastInput, Circle, Inside, Polygon, Ray2, RayCast2, Segment};

fn pv(v: DVec2) -> PVec {
    PVec::new(v.x, v.y)
}

fn gv(v: PVec) -> DVec2 {
    DVec2::new(v.x, v.y)
}

fn parry_cast(
    shape: &impl RayCast,
    ray: &Ray2,
    offset: DVec2,
    solid: bool,
) -> Option<(f64, DVec2)> {
    let r = PRay::new(pv(ray.origin - offset), pv(ray.dir));
    shape
        .cast_local_ray_and_get_normal(&r, f64::MAX, solid)
        .map(|h| (h.time_of_impact, gv(h.normal)))
}

fn point() -> impl Strategy<Value = DVec2> {
    (-10.0..10.0f64, -10.0..10.0f64).prop_map(|(x, y)| DVec2::new(x, y))
}

fn direction() -> impl Strategy<Value = DVec2> {
    (0.0..std::f64::consts::TAU, 0.1..10.0f64)
        .prop_map(|(a, len)| DVec2::new(a.cos(), a.sin()) * len)
}

/// t values agree relative to the scale of the problem.
fn close(a: f64, b: f64, scale: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * scale.max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn segments_agree_with_parry(a in point(), b in point(), o in point(), d in direction()) {
        prop_assume!((b - a).length() > 1e-3);
        let ours = Segment::new(a, b).unwrap().cast(&Ray2::new(o, d));
        let theirs = parry_cast(&PSegment::new(pv(a), pv(b)), &Ray2::new(o, d), DVec2::ZERO, true);
        // Skip rays within rounding of an end or of parallel: there both answers are defensible.
        let e = b - a;
        let cross = d.perp_dot(e) / (d.length() * e.length());
        let u = if cross.abs() > 1e-9 { (o - a).perp_dot(d) / e.perp_dot(d) } else { 0.5 };
        prop_assume!(cross.abs() > 1e-9 && u.abs() > 1e-9 && (u - 1.0).abs() > 1e-9);
        match (ours, theirs) {
            (None, None) => {}
            (Some(h), Some((t, n))) => {
                prop_assert!(close(h.t, t, 1.0, 1e-9), "t {} vs {}", h.t, t);
                prop_assert!(h.normal.dot(n) > 0.999999, "normal {:?} vs {:?}", h.normal, n);
                prop_assert!(h.normal.dot(d) <= 0.0);
            }
            (x, y) => prop_assert!(false, "ours {:?}, parry {:?}", x, y),
        }
    }

    #[test]
    fn circles_agree_with_parry(c in point(), r in 0.05..5.0f64, o in point(), d in direction()) {
        let ray = Ray2::new(o, d);
        let circle = Circle::new(c, r).unwrap();
        for (inside, solid) in [(Inside::Solid, true), (Inside::Hollow, false)] {
            let ours = circle.cast_input(&CastInput::new(ray).with_inside(inside), None);
            let theirs = parry_cast(&Ball::new(r), &ray, c, solid);
            // Skip grazing rays within rounding of the tangent.
            let f = o - c;
            let miss_distance = (f.perp_dot(d) / d.length()).abs();
            prop_assume!((miss_distance - r).abs() > 1e-9);
            match (ours, theirs) {
                (None, None) => {}
                (Some(h), Some((t, n))) => {
                    prop_assert!(close(h.t, t, 1.0, 1e-9), "t {} vs {}", h.t, t);
                    if h.t > 0.0 {
                        prop_assert!(h.normal.dot(n) > 0.999999, "{:?} vs {:?}", h.normal, n);
                    }
                }
                (x, y) => prop_assert!(false, "{:?}: ours {:?}, parry {:?}", inside, x, y),
            }
        }
    }

    #[test]
    fn boxes_agree_with_parry(c in point(), hx in 0.05..5.0f64, hy in 0.05..5.0f64, o in point(), d in direction()) {
        let half = DVec2::new(hx, hy);
        let ray = Ray2::new(o, d);
        let ours = Aabb::new(c - half, c + half).unwrap().cast(&ray);
        let theirs = parry_cast(&Cuboid::new(pv(half)), &ray, c, true);
        match (ours, theirs) {
            (None, None) => {}
            (Some(h), Some((t, n))) => {
                prop_assert!(close(h.t, t, 1.0, 1e-9), "t {} vs {}", h.t, t);
                // Away from corners (where either face is right) the normals agree.
                let p = h.point - c;
                let near_corner = (p.x.abs() - hx).abs() < 1e-6 && (p.y.abs() - hy).abs() < 1e-6;
                if h.t > 0.0 && !near_corner {
                    prop_assert!(h.normal.dot(n) > 0.999999, "{:?} vs {:?}", h.normal, n);
                }
            }
            (x, y) => {
                // A ray within rounding of a corner may touch in one and miss in the other.
                let grazes = [DVec2::new(-1.0, -1.0), DVec2::new(1.0, -1.0), DVec2::new(1.0, 1.0), DVec2::new(-1.0, 1.0)]
                    .iter()
                    .any(|s| ((c + half * *s - o).perp_dot(d) / d.length()).abs() < 1e-9);
                prop_assert!(grazes, "ours {:?}, parry {:?}", x, y);
            }
        }
    }

    #[test]
    fn convex_polygons_agree_with_parry(pts in prop::collection::vec(point(), 3..12), o in point(), d in direction()) {
        let p: Vec<PVec> = pts.iter().map(|&q| pv(q)).collect();
        let Some(hull) = ConvexPolygon::from_convex_hull(&p) else { return Ok(()); };
        let verts: Vec<DVec2> = hull.points().iter().map(|&q| gv(q)).collect();
        let Ok(poly) = Polygon::new(&verts) else { return Ok(()); };
        let ray = Ray2::new(o, d);
        let ours = poly.cast(&ray);
        let theirs = parry_cast(&hull, &ray, DVec2::ZERO, true);
        // parry's convex polygons go through GJK, which is approximate (SPEC.md §7.4): compare
        // loosely, and not within its tolerance of a vertex.
        let near_vertex = verts.iter().any(|&v| ((v - o).perp_dot(d) / d.length()).abs() < 1e-5);
        match (ours, theirs) {
            (None, None) => {}
            (Some(h), Some((t, n))) => {
                prop_assert!(close(h.t, t, 10.0, 1e-6), "t {} vs {}", h.t, t);
                if h.t > 0.0 && !near_vertex {
                    prop_assert!(h.normal.dot(n) > 0.999, "{:?} vs {:?}", h.normal, n);
                }
            }
            (x, y) => prop_assert!(near_vertex, "ours {:?}, parry {:?}", x, y),
        }
    }

    #[test]
    fn concave_polygons_agree_with_brute_force(
        radii in prop::collection::vec(0.3..3.0f64, 5..24),
        c in point(),
        o in point(),
        d in direction(),
        scale_exp in -6i32..7,
    ) {
        let scale = 10f64.powi(scale_exp);
        let n = radii.len();
        let verts: Vec<DVec2> = radii
            .iter()
            .enumerate()
            .map(|(i, &r)| {
                let a = i as f64 / n as f64 * std::f64::consts::TAU;
                (c + DVec2::new(a.cos(), a.sin()) * r) * scale
            })
            .collect();
        let poly = Polygon::new(&verts).unwrap();
        let ray = Ray2::new(o * scale, d * scale);
        // Hollow: the first boundary contact, whether the origin is inside or out.
        let ours = poly.cast_input(&CastInput::new(ray).with_inside(Inside::Hollow), None);
        let mut brute: Option<(f64, usize)> = None;
        for i in 0..n {
            let (a, b) = (verts[i], verts[(i + 1) % n]);
            let e = b - a;
            let den = ray.dir.perp_dot(e);
            if den == 0.0 {
                continue;
            }
            let t = (a - ray.origin).perp_dot(e) / den;
            let u = (a - ray.origin).perp_dot(ray.dir) / den;
            if t >= 0.0 && (0.0..=1.0).contains(&u) && brute.is_none_or(|(bt, _)| t < bt) {
                brute = Some((t, i));
            }
        }
        let near_vertex = verts.iter().any(|&v| ((v - ray.origin).perp_dot(ray.dir) / ray.dir.length()).abs() < 1e-9 * scale * 10.0);
        match (ours, brute) {
            (None, None) => {}
            (Some(h), Some((t, e))) => {
                prop_assert!(close(h.t, t, 1.0, 1e-9), "t {} vs {}", h.t, t);
                if !near_vertex {
                    prop_assert_eq!(h.edge, Some(e));
                }
                prop_assert!(h.normal.dot(ray.dir) <= 0.0, "the normal faces the ray");
            }
            (x, y) => prop_assert!(near_vertex, "ours {:?}, brute force {:?}", x, y),
        }
    }

    /// Rays aimed exactly at a vertex, or exactly along an edge, of integer polygons (exact in
    /// f64) at power-of-two scales and offsets: always a hit, at or before the vertex, with a
    /// normal that faces the ray; the brute-force method misses or double counts some of these.
    #[test]
    fn rays_through_vertices_and_along_edges_always_hit(
        radii in prop::collection::vec(1i32..6, 5..16),
        which in 0usize..16,
        from in (-40i32..40, -40i32..40),
        along in any::<bool>(),
        scale_exp in -20i32..21,
        offset in (-1000i32..1000, -1000i32..1000),
    ) {
        let n = radii.len();
        // A star polygon with integer vertices: unit directions rounded outward.
        let dirs = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)];
        let mut verts = Vec::new();
        for (i, &r) in radii.iter().enumerate() {
            let (dx, dy) = dirs[i * 8 / n % 8];
            let k = (i * 8 % n) as i32 + 1;
            verts.push(DVec2::new((dx * r * k) as f64, (dy * r * k) as f64));
        }
        verts.dedup();
        let scale = 2f64.powi(scale_exp);
        let off = DVec2::new(offset.0 as f64, offset.1 as f64) * 1024.0;
        let Ok(poly) = Polygon::new(&verts.iter().map(|&v| v * scale + off).collect::<Vec<_>>()) else { return Ok(()); };
        let k = which % verts.len();
        let (v, next) = (verts[k], verts[(k + 1) % verts.len()]);
        let (origin, dir) = if along {
            (v - (next - v) * 3.0, next - v)
        } else {
            let o = DVec2::new(from.0 as f64, from.1 as f64) * 16.0;
            prop_assume!(o != v);
            (o, v - o)
        };
        let ray = Ray2::new(origin * scale + off, dir * scale);
        let hit = poly.cast_input(&CastInput::new(ray).with_inside(Inside::Hollow), None);
        let target_t = if along { 3.0 } else { 1.0 };
        prop_assert!(hit.is_some(), "a ray at vertex {} missed", k);
        let h = hit.unwrap();
        prop_assert!(h.t <= target_t * (1.0 + 1e-12), "hit at t = {}, after the vertex at {}", h.t, target_t);
        prop_assert!(h.normal.dot(ray.dir) <= 0.0, "normal {:?} does not face {:?}", h.normal, ray.dir);
        // Through a vertex: the crossing list has the vertex once.
        let all = poly.cast_all(&ray, f64::INFINITY);
        let at_vertex = all.iter().filter(|c| (c.t - target_t).abs() <= 1e-12 * target_t).count();
        prop_assert_eq!(at_vertex, 1, "the vertex counted {} times", at_vertex);
    }
}

#[test]
fn far_away_rays_and_huge_polygons() {
    let square = |s: f64, c: DVec2| {
        Polygon::new(&[
            c + DVec2::new(-s, -s),
            c + DVec2::new(s, -s),
            c + DVec2::new(s, s),
            c + DVec2::new(-s, s),
        ])
        .unwrap()
    };
    // From 1e9 away onto a unit square: t is exact to the rounding of the numbers involved.
    let hit = square(1.0, DVec2::ZERO)
        .cast(&Ray2::new(DVec2::new(-1e9, 0.5), DVec2::new(1.0, 0.0)))
        .unwrap();
    assert_eq!((hit.t, hit.edge), (1e9 - 1.0, Some(3)));
    // A huge square far from the origin, a tiny one near it.
    let big = square(1e12, DVec2::new(3e12, 0.0))
        .cast(&Ray2::new(DVec2::ZERO, DVec2::new(1.0, 0.0)))
        .unwrap();
    assert_eq!(big.t, 2e12);
    let tiny = square(1e-12, DVec2::new(1e-9, 0.0))
        .cast(&Ray2::new(DVec2::ZERO, DVec2::new(1.0, 0.0)))
        .unwrap();
    assert!((tiny.t - (1e-9 - 1e-12)).abs() < 1e-24);
}
