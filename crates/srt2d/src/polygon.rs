use crate::exact::orient;
use crate::ring::{cast_ring, turns, Ring};
use crate::{in_range2, CastInput, Hit2, ShapeError};
use glam::DVec2;

/// A simple polygon, convex or concave, in either winding (detected at construction; the
/// vertices keep the caller's order, so edge `i` is always vertex `i` to `i + 1`).
///
/// Edge cases, each tested by name:
/// - origin inside: [`crate::Inside`] decides (t = 0, the exit with an inward normal, or none);
/// - origin on the boundary: a hit at t = 0 (touching counts);
/// - a ray through a vertex is one crossing; grazing a vertex from outside hits it;
/// - the side of a normal: outward where the ray arrives from outside or along the boundary,
///   inward where it arrives from inside (a concave shape's re-entry, seen from an inside
///   origin, is outward again);
/// - at a vertex, the normal is that of the adjacent edge whose normal (on that side) faces
///   the ray most (the smaller `normal · dir`, compared exactly); on a tie, the edge ending at
///   the vertex (edge `i - 1` at vertex `i`);
/// - a ray along an edge hits its nearer end, with the normal of the adjacent edge it enters
///   through; with the origin inside the edge, at t = 0, with that edge's outward normal
///   whichever way the ray runs;
/// - a ray parallel to an edge but off its line does not hit that edge.
///
/// These choices are exact, so they do not change when the scene is moved or scaled exactly
/// (by a power of two). "Faces most" compares angles, which a non-uniform scale changes: see
/// [`RayCast2::cast_transformed`](crate::RayCast2::cast_transformed).
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    vertices: Vec<DVec2>,
    normals: Vec<DVec2>,
    turns: Vec<i8>,
    counter_clockwise: bool,
    min: DVec2,
    max: DVec2,
}

/// Polygons with more vertices than this are not checked for self-intersection (the check is
/// quadratic).
pub const SIMPLICITY_CHECK_LIMIT: usize = 4096;

impl Polygon {
    /// A polygon through `vertices`, in either winding.
    ///
    /// # Errors
    ///
    /// Checked in this order:
    /// - [`ShapeError::TooFewVertices`] for fewer than 3 vertices;
    /// - [`ShapeError::NotFinite`] when a coordinate is not finite;
    /// - [`ShapeError::OutOfRange`] when one is outside the supported range
    ///   ([`crate::in_range`]);
    /// - [`ShapeError::ZeroLength`] when all vertices are equal or an edge (the closing one
    ///   too) is not longer than [`crate::MIN_RELATIVE_SIZE`] times the polygon's extent (the
    ///   larger side of its bounding box);
    /// - [`ShapeError::ZeroArea`] when twice the area is not more than
    ///   [`crate::MIN_RELATIVE_SIZE`] times the extent squared;
    /// - [`ShapeError::SelfIntersecting`] when two edges cross, tested exactly, only for up to
    ///   4096 vertices (`SIMPLICITY_CHECK_LIMIT`; a larger polygon is not checked).
    pub fn new(vertices: &[DVec2]) -> Result<Self, ShapeError> {
        let n = vertices.len();
        if n < 3 {
            return Err(ShapeError::TooFewVertices);
        }
        if !vertices.iter().all(|v| v.is_finite()) {
            return Err(ShapeError::NotFinite);
        }
        if !vertices.iter().all(|&v| in_range2(v)) {
            return Err(ShapeError::OutOfRange);
        }
        let min = vertices
            .iter()
            .fold(DVec2::splat(f64::INFINITY), |m, &v| m.min(v));
        let max = vertices
            .iter()
            .fold(DVec2::splat(f64::NEG_INFINITY), |m, &v| m.max(v));
        // Lengths and areas in units of a power of two near the extent, so that squares
        // neither overflow nor underflow anywhere in the range.
        let size = (max - min).max_element();
        if size == 0.0 {
            return Err(ShapeError::ZeroLength);
        }
        let unit = f64::from_bits(size.to_bits() & (0x7ff << 52));
        let size = size / unit;
        let edge = |i: usize| (vertices[(i + 1) % n] - vertices[i]) / unit;
        if (0..n).any(|i| !(edge(i).length() > crate::MIN_RELATIVE_SIZE * size)) {
            return Err(ShapeError::ZeroLength);
        }
        let origin = vertices[0];
        let twice_area: f64 = (1..n - 1)
            .map(|i| ((vertices[i] - origin) / unit).perp_dot((vertices[i + 1] - origin) / unit))
            .sum();
        if !(twice_area.abs() > crate::MIN_RELATIVE_SIZE * size * size) {
            return Err(ShapeError::ZeroArea);
        }
        if n <= SIMPLICITY_CHECK_LIMIT && !is_simple(vertices) {
            return Err(ShapeError::SelfIntersecting);
        }
        // The winding, exactly: the turn at the lowest-then-leftmost vertex, which is convex.
        let lowest = (0..n)
            .min_by(|&a, &b| {
                let (p, q) = (vertices[a], vertices[b]);
                p.y.total_cmp(&q.y).then(p.x.total_cmp(&q.x))
            })
            .unwrap_or(0);
        let turn = orient(
            vertices[(lowest + n - 1) % n],
            vertices[lowest],
            vertices[(lowest + 1) % n],
        );
        let counter_clockwise = if turn != 0 {
            turn > 0
        } else {
            twice_area > 0.0
        };
        let normals = (0..n)
            .map(|i| {
                let e = edge(i).normalize();
                // Outward: right of a counter-clockwise edge, left of a clockwise one.
                if counter_clockwise {
                    DVec2::new(e.y, -e.x)
                } else {
                    DVec2::new(-e.y, e.x)
                }
            })
            .collect();
        Ok(Self {
            vertices: vertices.to_vec(),
            normals,
            turns: turns(vertices, counter_clockwise),
            counter_clockwise,
            min,
            max,
        })
    }

    /// The vertices, in the caller's order.
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    /// The unit outward normal of each edge.
    pub fn normals(&self) -> &[DVec2] {
        &self.normals
    }

    /// True when the vertices run counter-clockwise.
    pub fn is_counter_clockwise(&self) -> bool {
        self.counter_clockwise
    }

    /// The bounding box as (min, max).
    pub fn bounds(&self) -> (DVec2, DVec2) {
        (self.min, self.max)
    }
}

/// True when no two edges meet except neighbours at their shared vertex (exact tests).
fn is_simple(v: &[DVec2]) -> bool {
    let n = v.len();
    let on_segment = |a: DVec2, b: DVec2, p: DVec2| {
        p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
    };
    let meet = |a: DVec2, b: DVec2, c: DVec2, d: DVec2| {
        let (d1, d2) = (orient(a, b, c), orient(a, b, d));
        let (d3, d4) = (orient(c, d, a), orient(c, d, b));
        if d1 * d2 < 0 && d3 * d4 < 0 {
            return true;
        }
        (d1 == 0 && on_segment(a, b, c))
            || (d2 == 0 && on_segment(a, b, d))
            || (d3 == 0 && on_segment(c, d, a))
            || (d4 == 0 && on_segment(c, d, b))
    };
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        for j in i + 1..n {
            let (c, d) = (v[j], v[(j + 1) % n]);
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if adjacent {
                // Neighbours share one vertex; they must not fold back over each other.
                let (shared, p, q) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                if orient(p, shared, q) == 0 && folds_back(p, shared, q) {
                    return false;
                }
                continue;
            }
            if meet(a, b, c, d) {
                return false;
            }
        }
    }
    true
}

/// For collinear `p`, `shared`, `q`: whether `p` and `q` lie on the same side of `shared`
/// (exact: coordinate comparisons along a line).
fn folds_back(p: DVec2, shared: DVec2, q: DVec2) -> bool {
    let sign = |x: f64| (x > 0.0) as i8 - (x < 0.0) as i8;
    let along = |a: DVec2| {
        let k = if (p - shared).x != 0.0 { 0 } else { 1 };
        sign(a[k] - shared[k])
    };
    along(p) * along(q) > 0
}

impl Polygon {
    /// [`RayCast2::cast_input`] for a usable input (the `World` checks the ray once).
    pub(crate) fn cast_usable(
        &self,
        input: &CastInput,
        crossings: Option<&mut Vec<Hit2>>,
    ) -> Option<Hit2> {
        let ring = Ring {
            vertices: &self.vertices,
            normals: &self.normals,
            turns: &self.turns,
            counter_clockwise: self.counter_clockwise,
        };
        cast_ring(&ring, input, crossings)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RayCast2;
    use crate::{Inside, Ray2};

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn square() -> Polygon {
        Polygon::new(&[v(-1.0, -1.0), v(1.0, -1.0), v(1.0, 1.0), v(-1.0, 1.0)]).unwrap()
    }

    /// A "U": the notch x in (-1, 1), y in (0, 2) is outside.
    fn u_shape() -> Polygon {
        Polygon::new(&[
            v(-2.0, -1.0),
            v(2.0, -1.0),
            v(2.0, 2.0),
            v(1.0, 2.0),
            v(1.0, 0.0),
            v(-1.0, 0.0),
            v(-1.0, 2.0),
            v(-2.0, 2.0),
        ])
        .unwrap()
    }

    #[test]
    fn a_sliver_is_a_polygon_and_rounding_noise_is_not() {
        // Twice the area 1e-13 of the extent squared: thin, but far above rounding.
        let sliver = Polygon::new(&[v(0.0, 0.0), v(1.0, 0.0), v(0.5, 1e-13)]).unwrap();
        let hit = sliver.cast(&Ray2::new(v(0.5, -1.0), v(0.0, 1.0))).unwrap();
        assert_eq!((hit.t, hit.edge), (1.0, Some(0)));
        // A third vertex off the line by a few ulps of the extent is zero area.
        let flat = [v(0.0, 0.0), v(1.0, 0.0), v(0.5, 2.0 * f64::EPSILON)];
        assert_eq!(Polygon::new(&flat).err(), Some(ShapeError::ZeroArea));
    }

    #[test]
    fn box2d_vector_square_entry() {
        // SPEC.md §8.6: p1 = (-2, 0), p2 = (2, 0): fraction 0.25, normal (-1, 0).
        let hit = square()
            .cast(&Ray2::new(v(-2.0, 0.0), v(4.0, 0.0)))
            .unwrap();
        assert_eq!((hit.t, hit.normal, hit.edge), (0.25, v(-1.0, 0.0), Some(3)));
    }

    #[test]
    fn winding_is_detected_and_either_works() {
        let cw = Polygon::new(&[v(-1.0, 1.0), v(1.0, 1.0), v(1.0, -1.0), v(-1.0, -1.0)]).unwrap();
        assert!(!cw.is_counter_clockwise());
        assert!(square().is_counter_clockwise());
        let hit = cw.cast(&Ray2::new(v(-2.0, 0.0), v(1.0, 0.0))).unwrap();
        assert_eq!((hit.t, hit.normal, hit.edge), (1.0, v(-1.0, 0.0), Some(3)));
    }

    #[test]
    fn origin_inside_solid_hollow_and_miss() {
        let ray = Ray2::new(v(0.0, 0.0), v(1.0, 0.0));
        let solid = square().cast_input(&CastInput::new(ray), None).unwrap();
        assert_eq!(
            (solid.t, solid.normal, solid.edge),
            (0.0, DVec2::ZERO, None)
        );
        let hollow = square()
            .cast_input(&CastInput::new(ray).with_inside(Inside::Hollow), None)
            .unwrap();
        assert_eq!(
            (hollow.t, hollow.normal, hollow.edge),
            (1.0, v(-1.0, 0.0), Some(1))
        );
        assert!(square()
            .cast_input(&CastInput::new(ray).with_inside(Inside::Miss), None)
            .is_none());
    }

    #[test]
    fn ray_through_a_vertex_is_one_crossing() {
        // Along the diagonal y = x: through (-1,-1) and (1,1).
        let all = square().cast_all(&Ray2::new(v(-3.0, -3.0), v(1.0, 1.0)), f64::INFINITY);
        let ts: Vec<f64> = all.iter().map(|h| h.t).collect();
        assert_eq!(ts, vec![2.0, 4.0]);
        // A concave polygon whose reflex vertex lies on the ray: the ray passes through it once.
        let arrow = Polygon::new(&[v(0.0, 0.0), v(2.0, -1.0), v(1.0, 0.0), v(2.0, 1.0)]).unwrap();
        let all = arrow.cast_all(&Ray2::new(v(-1.0, 0.0), v(1.0, 0.0)), f64::INFINITY);
        let ts: Vec<f64> = all.iter().map(|h| h.t).collect();
        assert_eq!(
            ts,
            vec![1.0, 2.0],
            "the tip, then the reflex vertex (one contact each)"
        );
    }

    #[test]
    fn grazing_a_vertex_from_outside_hits_with_the_facing_edge() {
        // Touch the corner (-1, 1) along y = x + 2 going up-right.
        let hit = square()
            .cast(&Ray2::new(v(-3.0, -1.0), v(1.0, 1.0)))
            .unwrap();
        assert_eq!(hit.t, 2.0);
        assert_eq!(hit.point, v(-1.0, 1.0));
        assert_eq!(
            (hit.normal, hit.edge),
            (v(-1.0, 0.0), Some(3)),
            "the left edge faces the ray, the top one does not"
        );
        assert!(hit.normal.dot(v(1.0, 1.0)) <= 0.0);
    }

    #[test]
    fn ray_along_an_edge_enters_through_the_adjacent_edge() {
        // Along the top edge's line y = 1 from the left: the corner (-1, 1), the left edge's normal.
        let hit = square()
            .cast(&Ray2::new(v(-3.0, 1.0), v(1.0, 0.0)))
            .unwrap();
        assert_eq!(
            (hit.t, hit.point, hit.normal, hit.edge),
            (2.0, v(-1.0, 1.0), v(-1.0, 0.0), Some(3))
        );
        // From a point on that edge: t = 0.
        let on = square().cast(&Ray2::new(v(0.0, 1.0), v(1.0, 0.0))).unwrap();
        assert_eq!(on.t, 0.0);
        // Parallel to the edge, just outside: no hit at all.
        assert!(square()
            .cast(&Ray2::new(v(-3.0, 1.0 + 1e-12), v(1.0, 0.0)))
            .is_none());
    }

    #[test]
    fn concave_notch_and_t_max() {
        let u = u_shape();
        // Down the notch's middle from above: the notch floor at y = 0.
        let hit = u.cast(&Ray2::new(v(0.0, 5.0), v(0.0, -1.0))).unwrap();
        assert_eq!((hit.t, hit.normal, hit.edge), (5.0, v(0.0, 1.0), Some(4)));
        assert!(u
            .cast_max(&Ray2::new(v(0.0, 5.0), v(0.0, -1.0)), 4.9)
            .is_none());
        // Across the arms at y = 1: enters the left arm, leaves, enters the right arm.
        let all = u.cast_all(&Ray2::new(v(-3.0, 1.0), v(1.0, 0.0)), f64::INFINITY);
        let ts: Vec<f64> = all.iter().map(|h| h.t).collect();
        assert_eq!(ts, vec![1.0, 2.0, 4.0, 5.0]);
    }

    #[test]
    fn degenerate_polygons_are_errors() {
        assert_eq!(
            Polygon::new(&[v(0.0, 0.0), v(1.0, 0.0)]),
            Err(ShapeError::TooFewVertices)
        );
        assert_eq!(
            Polygon::new(&[v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)]),
            Err(ShapeError::ZeroArea)
        );
        assert_eq!(
            Polygon::new(&[v(0.0, 0.0), v(0.0, 0.0), v(1.0, 1.0)]),
            Err(ShapeError::ZeroLength)
        );
        assert_eq!(
            Polygon::new(&[v(0.0, f64::NAN), v(1.0, 0.0), v(1.0, 1.0)]),
            Err(ShapeError::NotFinite)
        );
        // A lopsided bow tie (non-zero area) crosses itself.
        assert_eq!(
            Polygon::new(&[v(0.0, 0.0), v(2.0, 2.0), v(2.0, 0.0), v(0.0, 1.0)]),
            Err(ShapeError::SelfIntersecting)
        );
    }

    #[test]
    fn answers_do_not_change_with_scale_or_offset() {
        let base = [
            v(-1.0, -1.0),
            v(1.0, -1.0),
            v(1.0, 1.0),
            v(0.0, 0.25),
            v(-1.0, 1.0),
        ];
        let rays = [
            (v(-3.0, 1.0), v(1.0, 0.0)), // along the top edges' line: touches (-1,1) and (1,1)
            (v(0.0, 3.0), v(0.0, -1.0)), // down onto the reflex vertex (0, 0.25)
            (v(-3.0, -3.0), v(1.0, 1.0)), // through two vertices
            (v(-2.0, -1.0), v(1.0, 0.0)), // along the bottom edge
        ];
        let reference: Vec<Vec<(f64, Option<usize>)>> = rays
            .iter()
            .map(|&(o, d)| {
                Polygon::new(&base)
                    .unwrap()
                    .cast_all(&Ray2::new(o, d), f64::INFINITY)
                    .iter()
                    .map(|h| (h.t, h.edge))
                    .collect()
            })
            .collect();
        // Scales by powers of two and offsets that keep every coordinate exact, so the rays
        // still pass exactly through the vertices: the answers must be the same.
        for (scale, offset) in [
            (2f64.powi(-20), v(0.0, 0.0)),
            (2f64.powi(20), v(0.0, 0.0)),
            (1.0, v(1e6, -3e6)),
            (2f64.powi(-10), v(12345.0, 0.5)),
            (2f64.powi(-380), v(0.0, 0.0)),
            (2f64.powi(480), v(0.0, 0.0)),
        ] {
            let p: Vec<DVec2> = base.iter().map(|&q| q * scale + offset).collect();
            let poly = Polygon::new(&p).unwrap();
            for (k, &(o, d)) in rays.iter().enumerate() {
                let got: Vec<(f64, Option<usize>)> = poly
                    .cast_all(&Ray2::new(o * scale + offset, d * scale), f64::INFINITY)
                    .iter()
                    .map(|h| (h.t, h.edge))
                    .collect();
                assert_eq!(
                    got.len(),
                    reference[k].len(),
                    "scale {scale} offset {offset}: ray {k}"
                );
                for (g, r) in got.iter().zip(&reference[k]) {
                    assert_eq!(g.1, r.1, "edge, scale {scale}, ray {k}");
                    assert!(
                        (g.0 - r.0).abs() <= 1e-9 * r.0.max(1.0),
                        "t {} vs {}, scale {scale}, ray {k}",
                        g.0,
                        r.0
                    );
                }
            }
        }
    }
}

#[cfg(test)]
mod transformed {
    use super::*;
    use crate::{CastInput, Ray2, RayCast2};
    use glam::DAffine2;

    #[test]
    fn cast_with_a_transform_moves_the_shape_not_t() {
        let square = Polygon::new(&[
            DVec2::new(-1.0, -1.0),
            DVec2::new(1.0, -1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(-1.0, 1.0),
        ])
        .unwrap();
        // Turned 90° and moved to (10, 0): the ray from (5, 0) meets its left face at x = 9.
        let place =
            DAffine2::from_angle_translation(std::f64::consts::FRAC_PI_2, DVec2::new(10.0, 0.0));
        let ray = Ray2::new(DVec2::new(5.0, 0.0), DVec2::new(2.0, 0.0));
        let hit = square
            .cast_transformed(&place, &CastInput::new(ray))
            .unwrap();
        assert!(
            (hit.t - 2.0).abs() < 1e-12,
            "t = {} in units of the world ray",
            hit.t
        );
        assert!((hit.point - DVec2::new(9.0, 0.0)).length() < 1e-12);
        assert!((hit.normal - DVec2::new(-1.0, 0.0)).length() < 1e-12);
        // A non-uniform scale: the normal still comes back perpendicular to the world face.
        let stretch = DAffine2::from_scale(DVec2::new(3.0, 1.0));
        let diagonal = Ray2::new(DVec2::new(-10.0, 0.5), DVec2::new(1.0, 0.0));
        let hit = square
            .cast_transformed(&stretch, &CastInput::new(diagonal))
            .unwrap();
        assert!(
            (hit.point.x + 3.0).abs() < 1e-12
                && (hit.normal - DVec2::new(-1.0, 0.0)).length() < 1e-12
        );
        assert!(
            square
                .cast_transformed(&DAffine2::from_scale(DVec2::ZERO), &CastInput::new(ray))
                .is_none(),
            "singular"
        );
    }
}
