//! Exact orientation tests and the boundary walk shared by polygons and boxes.
//!
//! The ray's line is the line through `origin` and `origin + dir` (as computed). Each vertex is
//! classified once, exactly, as left of, right of, or on that line; an edge is crossed only
//! when its two ends are on strictly opposite sides, and a vertex on the line is a contact of
//! its own. So a ray through a vertex meets it once, whatever the rounding, and a ray along an
//! edge meets its two ends.

use crate::{CastInput, Hit2, Inside};
use glam::DVec2;
use robust::{orient2d, Coord};

#[inline]
fn c(p: DVec2) -> Coord<f64> {
    Coord { x: p.x, y: p.y }
}

/// Twice the signed area of (a, b, p): positive when p is left of a→b. The sign is exact.
#[inline]
pub(crate) fn orient(a: DVec2, b: DVec2, p: DVec2) -> f64 {
    orient2d(c(a), c(b), c(p))
}

/// The ray's line, for exact side tests.
pub(crate) struct Line {
    pub origin: DVec2,
    pub through: DVec2,
    pub dir: DVec2,
    pub dir_len2: f64,
}

impl Line {
    pub fn new(origin: DVec2, dir: DVec2) -> Self {
        Self {
            origin,
            through: origin + dir,
            dir,
            dir_len2: dir.length_squared(),
        }
    }

    /// Exact side of `p`: > 0 left of the ray, < 0 right, 0 on its line.
    #[inline]
    pub fn side(&self, p: DVec2) -> f64 {
        orient(self.origin, self.through, p)
    }

    /// The parameter of a point on the line.
    #[inline]
    pub fn t_of(&self, p: DVec2) -> f64 {
        (p - self.origin).dot(self.dir) / self.dir_len2
    }

    /// Where the line crosses edge a→b whose ends are on strictly opposite sides `sa`, `sb`
    /// (exact signs from [`Line::side`]). t = cross(a - o, b - a) / cross(d, b - a), with the
    /// numerator's sign exact and the denominator written as the sum of the two ends' distances
    /// (opposite signs, so no cancellation). The magnitudes come from the direct products, not
    /// from the predicate, whose value is only sign-accurate.
    #[inline]
    pub fn crossing(&self, a: DVec2, b: DVec2, sa: f64, sb: f64) -> f64 {
        let num_sign = orient(self.origin, a, b);
        if num_sign == 0.0 {
            return 0.0;
        }
        let num = with_sign((a - self.origin).perp_dot(b - a), num_sign);
        let da = with_sign(self.dir.perp_dot(a - self.origin), sa);
        let db = with_sign(self.dir.perp_dot(b - self.origin), sb);
        num / (db - da)
    }
}

/// `value` with the sign of `sign` (which is exact); a value that rounded to zero or to the
/// wrong sign becomes the smallest number of the right sign.
#[inline]
fn with_sign(value: f64, sign: f64) -> f64 {
    let m = value.abs().max(f64::MIN_POSITIVE);
    if sign > 0.0 {
        m
    } else {
        -m
    }
}

/// Where a point lies relative to a closed ring of vertices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Location {
    Inside,
    Outside,
    Boundary,
}

/// Winding-number point location with exact orientation tests (Sunday's crossing rule).
pub(crate) fn locate(vertices: &[DVec2], p: DVec2) -> Location {
    let mut winding = 0i64;
    let n = vertices.len();
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[(i + 1) % n]);
        let o = orient(a, b, p);
        if o == 0.0
            && p.x >= a.x.min(b.x)
            && p.x <= a.x.max(b.x)
            && p.y >= a.y.min(b.y)
            && p.y <= a.y.max(b.y)
        {
            return Location::Boundary;
        }
        if a.y <= p.y {
            if b.y > p.y && o > 0.0 {
                winding += 1;
            }
        } else if b.y <= p.y && o < 0.0 {
            winding -= 1;
        }
    }
    if winding != 0 {
        Location::Inside
    } else {
        Location::Outside
    }
}

/// One contact of the ray with the ring's boundary.
#[derive(Clone, Copy, Debug)]
struct Contact {
    t: f64,
    /// The edge it is on; for a vertex, the edge that ends there.
    edge: usize,
    /// For a vertex, the edge that starts there (the other candidate for the normal).
    next_edge: Option<usize>,
}

/// Casts against a closed ring of `vertices` with unit outward `normals` (normal `i` is edge
/// `i`'s, from vertex `i` to `i + 1`).
///
/// The normal at a vertex is that of the adjacent edge which faces the ray most (the smaller
/// `normal · dir`, with the outward normals from outside and the inward ones from inside); on a
/// tie, the edge that ends at the vertex. A ray along an edge therefore gets the normal of the
/// edge it enters through, as in Box2D.
pub(crate) fn cast_ring(
    vertices: &[DVec2],
    normals: &[DVec2],
    input: &CastInput,
    crossings: Option<&mut Vec<Hit2>>,
) -> Option<Hit2> {
    let ray = input.ray;
    if !ray.is_valid() || !(input.t_max >= 0.0) {
        return None;
    }
    let location = locate(vertices, ray.origin);
    if location == Location::Inside {
        match input.inside {
            Inside::Miss => return None,
            Inside::Solid if crossings.is_none() => {
                return Some(Hit2 {
                    t: 0.0,
                    point: ray.origin,
                    normal: DVec2::ZERO,
                    edge: None,
                });
            }
            _ => {}
        }
    }
    let facing = if location == Location::Inside {
        -1.0
    } else {
        1.0
    };
    let line = Line::new(ray.origin, ray.dir);
    let n = vertices.len();
    let mut contacts: Vec<Contact> = Vec::new();
    let mut sides = [0.0f64; 64];
    let mut side_vec;
    let sides: &mut [f64] = if n <= 64 {
        &mut sides[..n]
    } else {
        side_vec = vec![0.0; n];
        &mut side_vec
    };
    for (s, &v) in sides.iter_mut().zip(vertices) {
        *s = line.side(v);
    }
    let mut best: Option<Contact> = None;
    let mut consider = |c: Contact, contacts: &mut Vec<Contact>, keep: bool| {
        if !(c.t >= 0.0 && c.t <= input.t_max) {
            return;
        }
        if keep {
            contacts.push(c);
        }
        if best.is_none_or(|b| c.t < b.t) {
            best = Some(c);
        }
    };
    let keep = crossings.is_some();
    for i in 0..n {
        let j = (i + 1) % n;
        let (si, sj) = (sides[i], sides[j]);
        if (si > 0.0 && sj < 0.0) || (si < 0.0 && sj > 0.0) {
            let t = line.crossing(vertices[i], vertices[j], si, sj);
            consider(
                Contact {
                    t,
                    edge: i,
                    next_edge: None,
                },
                &mut contacts,
                keep,
            );
        } else if si == 0.0 {
            // Vertex i is on the line: one contact, shared by edge i-1 (ending there) and edge i.
            let t = line.t_of(vertices[i]);
            consider(
                Contact {
                    t,
                    edge: (i + n - 1) % n,
                    next_edge: Some(i),
                },
                &mut contacts,
                keep,
            );
            // Along edge i with the origin strictly inside it: the contact is the origin.
            if sj == 0.0 && location == Location::Boundary {
                let (ti, tj) = (line.t_of(vertices[i]), line.t_of(vertices[j]));
                if ti.min(tj) < 0.0 && ti.max(tj) > 0.0 {
                    consider(
                        Contact {
                            t: 0.0,
                            edge: i,
                            next_edge: None,
                        },
                        &mut contacts,
                        keep,
                    );
                }
            }
        }
    }
    let dir = ray.dir;
    let to_hit = |c: &Contact| {
        let mut edge = c.edge;
        let mut normal = normals[c.edge] * facing;
        if let Some(next) = c.next_edge {
            let other = normals[next] * facing;
            if other.dot(dir) < normal.dot(dir) {
                edge = next;
                normal = other;
            }
        }
        if facing > 0.0 && normal.dot(dir) > 0.0 {
            normal = -normal;
        }
        Hit2 {
            t: c.t,
            point: ray.at(c.t),
            normal,
            edge: Some(edge),
        }
    };
    if let Some(out) = crossings {
        contacts.sort_by(|a, b| a.t.total_cmp(&b.t));
        out.extend(contacts.iter().map(to_hit));
    }
    if location == Location::Inside && input.inside == Inside::Solid {
        return Some(Hit2 {
            t: 0.0,
            point: ray.origin,
            normal: DVec2::ZERO,
            edge: None,
        });
    }
    best.map(|b| to_hit(&b))
}
