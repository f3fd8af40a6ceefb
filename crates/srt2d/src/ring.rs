//! The boundary walk shared by polygons and boxes, and exact point location.
//!
//! Each vertex is classified once, exactly, as left of, right of, or on the ray's line (the
//! sign of `dir × (v - origin)`); an edge is crossed only when its two ends are on strictly
//! opposite sides, and a vertex on the line is a contact of its own. So a ray through a vertex
//! meets it once, whatever the rounding, and a ray along an edge meets its two ends. Which
//! side of the boundary the ray comes from, and so which normal faces it, is decided from the
//! same exact signs.

use crate::exact::{compare_facing, orient};
use crate::line::{Estimate, RayLine};
use crate::{CastInput, Hit2, Inside};
use glam::DVec2;
use std::cmp::Ordering;

/// A closed ring of vertices as the walk needs it.
pub(crate) struct Ring<'a> {
    pub vertices: &'a [DVec2],
    /// Unit outward normal of edge `i` (vertex `i` to `i + 1`).
    pub normals: &'a [DVec2],
    /// Per vertex: 1 convex, -1 reflex, 0 straight (independent of the winding).
    pub turns: &'a [i8],
    pub counter_clockwise: bool,
}

/// Where a point lies relative to a closed ring of vertices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Location {
    Inside,
    Outside,
    Boundary,
}

/// Winding-number point location with exact orientation tests (Sunday's crossing rule); the
/// orientation is computed only for edges that reach `p`'s row or contain it in their box.
pub(crate) fn locate(vertices: &[DVec2], p: DVec2) -> Location {
    let mut winding = 0i64;
    let n = vertices.len();
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[if i + 1 == n { 0 } else { i + 1 }]);
        let upward = a.y <= p.y && b.y > p.y;
        let downward = a.y > p.y && b.y <= p.y;
        let in_box = p.x >= a.x.min(b.x)
            && p.x <= a.x.max(b.x)
            && p.y >= a.y.min(b.y)
            && p.y <= a.y.max(b.y);
        if !(upward || downward || in_box) {
            continue;
        }
        let o = orient(a, b, p);
        if o == 0 && in_box {
            return Location::Boundary;
        }
        if upward && o > 0 {
            winding += 1;
        } else if downward && o < 0 {
            winding -= 1;
        }
    }
    if winding != 0 {
        Location::Inside
    } else {
        Location::Outside
    }
}

/// The turn at each vertex of a ring wound `counter_clockwise`: 1 convex, -1 reflex, 0 straight.
pub(crate) fn turns(vertices: &[DVec2], counter_clockwise: bool) -> Vec<i8> {
    let n = vertices.len();
    (0..n)
        .map(|i| {
            let o = orient(
                vertices[(i + n - 1) % n],
                vertices[i],
                vertices[(i + 1) % n],
            );
            if counter_clockwise {
                o
            } else {
                -o
            }
        })
        .collect()
}

/// Where a neighbour of a vertex on the line lies, seen from that vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Toward {
    Left,
    Right,
    Ahead,
    Behind,
}

/// Whether the ray, just before it reaches a vertex on its line, is inside the shape, outside
/// it, or running along an edge. The interior at the vertex is the wedge turning
/// counter-clockwise from the direction `first` to `second` (for a counter-clockwise ring:
/// first = toward the next vertex, second = toward the previous one); `turn` is the vertex's
/// (positive when that wedge is below 180°). The direction "just before" is `-dir`, at 180°
/// from the ray, between the left half (0°, 180°) and the right half (180°, 360°).
fn arriving_from(first: Toward, second: Toward, turn: i8) -> Location {
    use Toward::*;
    match (first, second) {
        (Behind, _) | (_, Behind) => Location::Boundary,
        (Left | Ahead, Right | Ahead) => Location::Inside,
        (Right, Left | Ahead) => Location::Outside,
        // Both in the same half: the wedge contains 180° exactly when it is reflex.
        (Left | Ahead, Left) | (Right, Right) => {
            if turn < 0 {
                Location::Inside
            } else {
                Location::Outside
            }
        }
    }
}

/// Casts against a ring (`input` usable: see [`CastInput::is_usable`]). The normal rule, for
/// every contact, from exact signs:
/// - the side: the outward normal if the ray arrives at the contact from outside the shape or
///   along its boundary, the inward one if it arrives from inside;
/// - an edge crossed in its interior gives its own normal;
/// - at a vertex, of the two adjacent edges' normals on that side, the one facing the ray
///   most (the smaller `normal · dir`, compared exactly), the edge ending at the vertex on a
///   tie; so the edge lying along the ray (`normal · dir = 0`) only when the other does not
///   face the ray.
pub(crate) fn cast_ring(
    ring: &Ring,
    input: &CastInput,
    mut crossings: Option<&mut Vec<Hit2>>,
) -> Option<Hit2> {
    let ray = input.ray;
    let location = locate(ring.vertices, ray.origin);
    let solid = Hit2 {
        t: 0.0,
        point: ray.origin,
        normal: DVec2::ZERO,
        edge: None,
    };
    if location == Location::Inside && crossings.is_none() {
        match input.inside {
            Inside::Solid => return Some(solid),
            Inside::Miss => return None,
            Inside::Hollow => {}
        }
    }
    let line = RayLine::new(&ray);
    let (vertices, normals) = (ring.vertices, ring.normals);
    let n = vertices.len();
    let mut side_buf = [0i8; 64];
    let mut side_vec;
    let sides: &mut [i8] = if n <= 64 {
        &mut side_buf[..n]
    } else {
        side_vec = vec![0i8; n];
        &mut side_vec
    };
    for (s, &v) in sides.iter_mut().zip(vertices) {
        *s = line.side(v);
    }
    // +1 when counter-clockwise: the interior is left of each edge.
    let w: i8 = if ring.counter_clockwise { 1 } else { -1 };
    let keep = crossings.is_some();
    let start = crossings.as_ref().map_or(0, |c| c.len());
    let mut best: Option<Hit2> = None;
    let t_max = input.t_max;
    let record = |hit: Hit2, best: &mut Option<Hit2>, crossings: &mut Option<&mut Vec<Hit2>>| {
        if !(hit.t <= t_max) {
            return;
        }
        if let Some(out) = crossings.as_deref_mut() {
            out.push(hit);
        }
        if best.is_none_or(|b| hit.t < b.t) {
            *best = Some(hit);
        }
    };
    let mut pending = [(Estimate { t: 0.0, error: 0.0 }, 0usize); 8];
    let mut pending_len = 0;
    // The crossing of edge i, with the normal on the side the ray comes from: outward when
    // entering, that is when the edge's start is on the interior's side of the ray.
    let crossing_hit = |i: usize, estimate: Estimate| {
        let j = if i + 1 == n { 0 } else { i + 1 };
        let t = if estimate.error == 0.0 {
            estimate.t
        } else {
            line.crossing(vertices[i], vertices[j], sides[j])?
        };
        let sigma = if w * sides[i] > 0 { 1.0 } else { -1.0 };
        Some(Hit2 {
            t: t + 0.0,
            point: if t == 0.0 { ray.origin } else { ray.at(t) },
            normal: normals[i] * sigma,
            edge: Some(i),
        })
    };
    let toward = |from: usize, to: usize, s: i8| match s {
        1 => Toward::Left,
        -1 => Toward::Right,
        _ => match line.order(vertices[to], vertices[from]) {
            Ordering::Greater => Toward::Ahead,
            _ => Toward::Behind,
        },
    };
    for i in 0..n {
        let j = if i + 1 == n { 0 } else { i + 1 };
        let (si, sj) = (sides[i], sides[j]);
        if si * sj < 0 {
            let Some(estimate) = line.crossing_estimate(vertices[i], vertices[j], sj) else {
                continue;
            };
            if estimate.lower() > t_max {
                continue;
            }
            // Without a list, crossings wait until all are known and only those that may be
            // the nearest are computed fully.
            if !keep && pending_len < pending.len() {
                pending[pending_len] = (estimate, i);
                pending_len += 1;
                continue;
            }
            if let Some(hit) = crossing_hit(i, estimate) {
                record(hit, &mut best, &mut crossings);
            }
        } else if si == 0 {
            if line.ahead(vertices[i]) >= 0 {
                let p = if i == 0 { n - 1 } else { i - 1 };
                let sp = sides[p];
                let (to_prev, to_next) = (toward(i, p, sp), toward(i, j, sj));
                let arriving = if ring.counter_clockwise {
                    arriving_from(to_next, to_prev, ring.turns[i])
                } else {
                    arriving_from(to_prev, to_next, ring.turns[i])
                };
                let sigma: i8 = if arriving == Location::Inside { -1 } else { 1 };
                // normal · dir has the sign of -w·sp for the outward normal of edge p (ending
                // here) and of w·sq for that of edge i (starting here).
                let (prev_faces, next_faces) = (sigma * w * sp > 0, -sigma * w * sj > 0);
                let edge = match (prev_faces, next_faces) {
                    // Both face the ray: the one facing it more, the ending edge on a tie.
                    (true, true) => {
                        let (a, b, c) = (vertices[p], vertices[i], vertices[j]);
                        match compare_facing(ray.dir, a, b, b, c) {
                            Ordering::Less => i,
                            _ => p,
                        }
                    }
                    (true, false) => p,
                    (false, true) => i,
                    // Neither strictly: the edge along the ray.
                    (false, false) if sp == 0 => p,
                    (false, false) => i,
                };
                let t = line.t_on_line(vertices[i]);
                let hit = Hit2 {
                    t,
                    point: vertices[i],
                    normal: normals[edge] * f64::from(sigma),
                    edge: Some(edge),
                };
                record(hit, &mut best, &mut crossings);
            }
            // Along edge i with the origin strictly inside it: the contact is the origin, with
            // the edge's outward normal whichever way the ray runs.
            if sj == 0 && line.ahead(vertices[i]) * line.ahead(vertices[j]) < 0 {
                let hit = Hit2 {
                    t: 0.0,
                    point: ray.origin,
                    normal: normals[i],
                    edge: Some(i),
                };
                record(hit, &mut best, &mut crossings);
            }
        }
    }
    let waiting = &mut pending[..pending_len];
    waiting.sort_by(|a, b| a.0.lower().total_cmp(&b.0.lower()));
    for &(estimate, i) in waiting.iter() {
        // Past the best by more than both errors: certainly later.
        if best.is_some_and(|b| estimate.lower() > b.t + b.t * (16.0 * f64::EPSILON)) {
            break;
        }
        if let Some(hit) = crossing_hit(i, estimate) {
            record(hit, &mut best, &mut crossings);
        }
    }
    if let Some(out) = crossings {
        out[start..].sort_by(|a, b| a.t.total_cmp(&b.t));
    }
    if location == Location::Inside {
        return match input.inside {
            Inside::Solid => Some(solid),
            Inside::Miss => None,
            Inside::Hollow => best,
        };
    }
    best
}
