//! An exact oracle for srt2d: every input `f64` is taken as the rational number it is, and
//! the contacts of the ray with the shape are found with big-rational arithmetic by a method of
//! its own (line/segment intersection per edge, point location by crossing parity, the side of
//! the boundary the ray arrives from by locating the midpoint before each contact), then
//! compared with srt2d: hit or miss, the contact list, `t` (within 4 units of rounding of the
//! exact value), the edge and the normal.
//!
//! The cases are drawn where floating point goes wrong: rays exactly through vertices and
//! exactly along edges from full-mantissa origins, directions far below an ulp of the origin,
//! origins inside concave polygons, on vertices and inside edges, axis-aligned `World`
//! queries along box sides, and all of it scaled by powers of two to the ends of the supported
//! range. `SRT2D_ORACLE_CASES` sets the number of cases per family (default 400),
//! `SRT2D_ORACLE_SEED` draws other cases.

use glam::DVec2;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use srt2d::{
    Aabb, CastInput, Control, Hit2, Inside, Polygon, Ray2, RayCast2, Segment, Shape2, World,
};
use std::cmp::Ordering;

type Q = BigRational;

fn q(x: f64) -> Q {
    Q::from_float(x).expect("finite")
}

#[derive(Clone, Debug)]
struct P {
    x: Q,
    y: Q,
}

fn p(v: DVec2) -> P {
    P {
        x: q(v.x),
        y: q(v.y),
    }
}

fn sub(a: &P, b: &P) -> P {
    P {
        x: &a.x - &b.x,
        y: &a.y - &b.y,
    }
}

fn cross(a: &P, b: &P) -> Q {
    &a.x * &b.y - &a.y * &b.x
}

fn dot(a: &P, b: &P) -> Q {
    &a.x * &b.x + &a.y * &b.y
}

fn at(o: &P, d: &P, t: &Q) -> P {
    P {
        x: &o.x + &d.x * t,
        y: &o.y + &d.y * t,
    }
}

/// splitmix64.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn int(&mut self, lo: i64, hi: i64) -> i64 {
        lo + (self.next() % (hi - lo + 1) as u64) as i64
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.next() as usize % items.len()]
    }
    /// A number in [lo, hi) whose mantissa has at most `bits` significant bits.
    fn bits(&mut self, lo: f64, hi: f64, bits: u32) -> f64 {
        let x = self.range(lo, hi);
        if x == 0.0 {
            return x;
        }
        let e = x.abs().log2().floor() as i32;
        let step = 2f64.powi(e - bits as i32 + 1);
        (x / step).round() * step
    }
}

/// The generator for a family, reseeded by `SRT2D_ORACLE_SEED` for a fresh draw.
fn rng(family: u64) -> Rng {
    let seed = std::env::var("SRT2D_ORACLE_SEED")
        .ok()
        .and_then(|s| s.parse::<u64>().ok())
        .unwrap_or(0);
    Rng(family ^ seed.wrapping_mul(0x9e37_79b9_7f4a_7c15))
}

fn cases() -> usize {
    std::env::var("SRT2D_ORACLE_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(400)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Loc {
    Inside,
    Outside,
    Boundary,
}

fn on_segment(a: &P, b: &P, x: &P) -> bool {
    cross(&sub(b, a), &sub(x, a)).is_zero()
        && x.x >= a.x.clone().min(b.x.clone())
        && x.x <= a.x.clone().max(b.x.clone())
        && x.y >= a.y.clone().min(b.y.clone())
        && x.y <= a.y.clone().max(b.y.clone())
}

/// Point location by crossing parity along +x (a method of its own, not srt2d's winding).
fn locate(vs: &[P], x: &P) -> Loc {
    let n = vs.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (&vs[i], &vs[(i + 1) % n]);
        if on_segment(a, b, x) {
            return Loc::Boundary;
        }
        if (a.y > x.y) != (b.y > x.y) {
            let xi = &a.x + (&x.y - &a.y) * (&b.x - &a.x) / (&b.y - &a.y);
            if xi > x.x {
                inside = !inside;
            }
        }
    }
    if inside {
        Loc::Inside
    } else {
        Loc::Outside
    }
}

/// An expected contact: its exact `t`, the edge, and whether the normal is the outward one.
#[derive(Clone, Debug)]
struct Expect {
    t: Q,
    edge: usize,
    outward: bool,
    at_vertex: bool,
}

/// Every contact of the ray with the ring, t >= 0, in order of t, with srt2d's documented
/// normal rule applied to exact geometry; the origin's location; whether the ray runs along an
/// edge (at t >= 0).
fn ring_oracle(verts: &[DVec2], o: DVec2, d: DVec2) -> (Loc, Vec<Expect>, bool) {
    let vs: Vec<P> = verts.iter().map(|&v| p(v)).collect();
    let (o, d) = (p(o), p(d));
    let n = vs.len();
    let area: Q = (0..n).fold(Q::zero(), |s, i| s + cross(&vs[i], &vs[(i + 1) % n]));
    let ccw = area.is_positive();
    let dd = dot(&d, &d);
    // (t, kind): kind 0 = edge interior, 1 = vertex, 2 = origin inside a collinear edge.
    let mut all: Vec<(Q, u8, usize)> = Vec::new();
    let mut along = false;
    for i in 0..n {
        let (a, b) = (&vs[i], &vs[(i + 1) % n]);
        let e = sub(b, a);
        let ao = sub(a, &o);
        let den = cross(&d, &e);
        if cross(&d, &ao).is_zero() {
            all.push((dot(&ao, &d) / &dd, 1, i));
        }
        if !den.is_zero() {
            let t = cross(&ao, &e) / &den;
            let u = cross(&ao, &d) / &den;
            if u.is_positive() && u < Q::one() {
                all.push((t, 0, i));
            }
        } else if cross(&ao, &d).is_zero() {
            // Collinear edge: the origin strictly inside it is a contact of its own.
            let (ta, tb) = (dot(&ao, &d) / &dd, dot(&sub(b, &o), &d) / &dd);
            along |= !ta.is_negative() || !tb.is_negative();
            if (ta.is_negative() && tb.is_positive()) || (ta.is_positive() && tb.is_negative()) {
                all.push((Q::zero(), 2, i));
            }
        }
    }
    all.sort_by(|a, b| a.0.cmp(&b.0));
    let outward_faces = |edge: usize| {
        let e = sub(&vs[(edge + 1) % n], &vs[edge]);
        let normal = if ccw {
            P {
                x: e.y.clone(),
                y: -e.x.clone(),
            }
        } else {
            P {
                x: -e.y.clone(),
                y: e.x.clone(),
            }
        };
        dot(&normal, &d)
    };
    let mut out = Vec::new();
    for (k, (t, kind, i)) in all.iter().enumerate() {
        if t.is_negative() {
            continue;
        }
        let prev = if k > 0 {
            all[k - 1].0.clone()
        } else {
            t - Q::one()
        };
        let before = at(&o, &d, &((&prev + t) / Q::from_integer(BigInt::from(2))));
        let outward = locate(&vs, &before) != Loc::Inside;
        let sigma = if outward { 1 } else { -1 };
        let faces = |edge: usize| outward_faces(edge) * Q::from_integer(BigInt::from(sigma));
        let edge = match kind {
            0 | 2 => *i,
            _ => {
                // The adjacent edge whose unit normal (on that side) has the smaller
                // normal · dir, the ending edge on a tie: compare f / |e| through squares.
                let prev_edge = (i + n - 1) % n;
                let (fp, fi) = (faces(prev_edge), faces(*i));
                let len2 = |edge: usize| {
                    let e = sub(&vs[(edge + 1) % n], &vs[edge]);
                    dot(&e, &e)
                };
                let key = |f: &Q, l: Q| {
                    // sign(f) · f² / l, compared without square roots.
                    let m = f * f / l;
                    if f.is_negative() {
                        -m
                    } else {
                        m
                    }
                };
                if key(&fi, len2(*i)) < key(&fp, len2(prev_edge)) {
                    *i
                } else {
                    prev_edge
                }
            }
        };
        out.push(Expect {
            t: t.clone(),
            edge,
            outward: *kind == 2 || outward,
            at_vertex: *kind == 1,
        });
    }
    (locate(&vs, &o), out, along)
}

/// Within 4 units of rounding of the exact value; exactly +0.0 for zero.
fn t_close(got: f64, exact: &Q) -> bool {
    if exact.is_zero() {
        return got.to_bits() == 0;
    }
    let e = exact.to_f64().unwrap();
    let ulp = (f64::from_bits(e.abs().to_bits() + 1) - e.abs()).max(f64::MIN_POSITIVE);
    (got - e).abs() <= 4.0 * ulp
}

/// Cases and the cases that disagree (each counted once, with its first disagreement), and
/// how many cases were of the hard kinds.
#[derive(Default)]
struct Tally {
    cases: usize,
    failures: Vec<String>,
    current_failed: bool,
    through_vertex: usize,
    along_edge: usize,
    from_inside: usize,
    tiny_dir: usize,
}

impl Tally {
    fn begin(&mut self) {
        self.cases += 1;
        self.current_failed = false;
    }
    fn check(&mut self, ok: bool, what: impl FnOnce() -> String) {
        if !ok && !self.current_failed {
            self.current_failed = true;
            self.failures.push(what());
        }
    }
    fn kinds(&mut self, vertex: bool, along: bool, inside: bool, ray: &Ray2) {
        self.through_vertex += usize::from(vertex);
        self.along_edge += usize::from(along);
        self.from_inside += usize::from(inside);
        self.tiny_dir += usize::from(ray.origin + ray.dir == ray.origin);
    }
    fn finish(self, family: &str) {
        eprintln!(
            "{family}: {} cases ({} with a vertex on the ray, {} along an edge, {} from inside, \
             {} with a direction below half an ulp of the origin), {} disagreements",
            self.cases,
            self.through_vertex,
            self.along_edge,
            self.from_inside,
            self.tiny_dir,
            self.failures.len()
        );
        assert!(
            self.failures.is_empty(),
            "{family}: {} of {} cases disagree with the exact oracle; first:\n{}",
            self.failures.len(),
            self.cases,
            self.failures[..self.failures.len().min(5)].join("\n")
        );
    }
}

/// Compares a ring cast (polygon or box) with the oracle in every mode.
fn check_ring(
    tally: &mut Tally,
    shape: &dyn RayCast2,
    verts: &[DVec2],
    normals: &[DVec2],
    ray: Ray2,
) {
    tally.begin();
    let (loc, expect, along) = ring_oracle(verts, ray.origin, ray.dir);
    tally.kinds(
        expect.iter().any(|e| e.at_vertex),
        along,
        loc == Loc::Inside,
        &ray,
    );
    let describe = || format!("vertices {verts:?}, ray {ray:?}");
    let matches = |h: &Hit2, e: &Expect| {
        let sign = if e.outward { 1.0 } else { -1.0 };
        h.edge == Some(e.edge) && h.normal == normals[e.edge] * sign && t_close(h.t, &e.t)
    };
    // The contact list, in every inside mode (item 4: with Miss too).
    for inside in [Inside::Hollow, Inside::Miss, Inside::Solid] {
        let mut got = Vec::new();
        let first = shape.cast_input(&CastInput::new(ray).with_inside(inside), Some(&mut got));
        let same = got.len() == expect.len() && {
            let mut used = vec![false; got.len()];
            expect.iter().all(|e| {
                let k = (0..got.len()).find(|&k| !used[k] && matches(&got[k], e));
                k.map(|k| used[k] = true).is_some()
            })
        };
        tally.check(same, || {
            format!(
                "{}: {inside:?} contacts {got:?}, expected {expect:?}",
                describe()
            )
        });
        tally.check(
            got.iter()
                .all(|h| h.normal.dot(ray.dir) <= 1e-12 * ray.dir.length()),
            || format!("{}: a normal does not face the ray: {got:?}", describe()),
        );
        let expected_first = match (loc, inside) {
            (Loc::Inside, Inside::Solid) => Some(None),
            (Loc::Inside, Inside::Miss) => None,
            _ => expect.first().map(Some),
        };
        let ok = match (first, expected_first) {
            (None, None) => true,
            (Some(h), Some(None)) => h.t == 0.0 && h.edge.is_none() && h.normal == DVec2::ZERO,
            (Some(h), Some(Some(e))) => {
                // Two contacts within rounding of each other may come in either order.
                matches(&h, e)
                    || expect
                        .get(1)
                        .is_some_and(|e2| matches(&h, e2) && t_close(e2.t.to_f64().unwrap(), &e.t))
            }
            _ => false,
        };
        tally.check(ok, || {
            format!(
                "{}: {inside:?} first {first:?}, expected {expect:?} ({loc:?})",
                describe()
            )
        });
    }
    // t_max: the first contact from outside is dropped by half its t and kept by twice it.
    if let (Loc::Outside, Some(e)) = (loc, expect.first()) {
        let t = e.t.to_f64().unwrap();
        tally.check(
            shape.cast_max(&ray, t * 0.5).is_none()
                && shape
                    .cast_max(&ray, t * 2.0)
                    .is_some_and(|h| t_close(h.t, &e.t)),
            || format!("{}: t_max around {t}", describe()),
        );
    }
}

/// The bounding box of `verts` as (min, max).
fn bounds(verts: &[DVec2]) -> (DVec2, DVec2) {
    verts.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), &q| (lo.min(q), hi.max(q)),
    )
}

/// A star-shaped polygon with integer vertices around `center` (concave for most draws).
fn star(rng: &mut Rng, center: DVec2, radius: f64) -> Option<Vec<DVec2>> {
    let n = rng.int(3, 11) as usize;
    let mut angles: Vec<f64> = (0..n)
        .map(|_| rng.range(0.0, std::f64::consts::TAU))
        .collect();
    angles.sort_by(f64::total_cmp);
    let verts: Vec<DVec2> = angles
        .iter()
        .map(|&a| {
            let r = radius * rng.range(0.3, 1.0);
            (center + DVec2::new(a.cos(), a.sin()) * r).round()
        })
        .collect();
    Polygon::new(&verts).ok().map(|_| verts)
}

/// `o` with `o + k·d == target` exactly, for a full-mantissa-ish `d`; `None` when no such
/// `o` is a float.
fn origin_before(target: DVec2, d: DVec2, k: f64) -> Option<DVec2> {
    let o = target - d * k;
    let (po, pd, pt) = (p(o), p(d), p(target));
    let k = q(k);
    (&po.x + &pd.x * &k == pt.x && &po.y + &pd.y * &k == pt.y).then_some(o)
}

/// A ray of one of the hard kinds against the polygon `verts`.
fn hard_ray(rng: &mut Rng, verts: &[DVec2], inside_point: Option<DVec2>) -> Ray2 {
    let n = verts.len();
    let k = rng.int(0, n as i64 - 1) as usize;
    let (v, next) = (verts[k], verts[(k + 1) % n]);
    let (lo, hi) = bounds(verts);
    let span = (hi - lo).max_element();
    let random_origin = |rng: &mut Rng| {
        inside_point.unwrap_or_else(|| {
            DVec2::new(
                rng.range(lo.x - span, hi.x + span),
                rng.range(lo.y - span, hi.y + span),
            )
        })
    };
    for _ in 0..20 {
        let kind = rng.int(0, 6);
        let ray = match kind {
            // Exactly through a vertex from a full-mantissa origin.
            0 => {
                let a = rng.range(0.0, std::f64::consts::TAU);
                let bits = rng.int(30, 44) as u32;
                let len = span * rng.range(0.05, 0.5);
                let d = DVec2::new(
                    rng.bits(-1.0, 1.0, bits) * len,
                    rng.bits(-1.0, 1.0, bits) * len,
                );
                let _ = a;
                let steps = rng.pick(&[1.0, 2.0, 3.0, 8.0, 0.5, 1.25]);
                origin_before(v, d, steps).map(|o| Ray2::new(o, d))
            }
            // Exactly along an edge, from before it.
            1 => {
                let r = rng.bits(0.1, 2.0, 20);
                let d = (next - v) * r;
                let steps = rng.pick(&[1.0, 2.0, 0.75, 5.0]);
                origin_before(v, d, steps).map(|o| Ray2::new(o, d))
            }
            // Along an edge from a point inside it, either way.
            2 => {
                let f = rng.bits(0.05, 0.95, 12);
                let o = v + (next - v) * f;
                let sign = rng.pick(&[1.0, -1.0]);
                (p(o).x == &p(v).x + (&p(next).x - &p(v).x) * q(f)
                    && p(o).y == &p(v).y + (&p(next).y - &p(v).y) * q(f))
                .then(|| Ray2::new(o, (next - v) * sign))
            }
            // A direction far below an ulp of the origin, often along a row of vertices.
            3 => {
                let o = if rng.int(0, 1) == 0 {
                    DVec2::new(rng.range(lo.x, hi.x), v.y)
                } else {
                    random_origin(rng)
                };
                let tiny = 2f64.powi(-rng.int(30, 60) as i32);
                let oblique = DVec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)) * tiny;
                let d = rng.pick(&[
                    DVec2::new(tiny, -0.0),
                    DVec2::new(-tiny, 0.0),
                    DVec2::new(0.0, tiny),
                    oblique,
                ]);
                Some(Ray2::new(o, d))
            }
            // From a vertex itself.
            4 => {
                let a = rng.range(0.0, std::f64::consts::TAU);
                Some(Ray2::new(v, DVec2::new(a.cos(), a.sin())))
            }
            // At a vertex from a random (or the inside) origin: exact only when the
            // difference rounds to nothing, which the oracle does not need.
            5 => {
                let o = random_origin(rng);
                (o != v).then(|| Ray2::new(o, v - o))
            }
            // Random.
            _ => {
                let a = rng.range(0.0, std::f64::consts::TAU);
                Some(Ray2::new(
                    random_origin(rng),
                    DVec2::new(a.cos(), a.sin()) * rng.range(0.01, 100.0),
                ))
            }
        };
        if let Some(ray) = ray.filter(|r| r.is_valid()) {
            return ray;
        }
    }
    Ray2::new(lo - DVec2::splat(span), DVec2::new(1.0, 0.7))
}

fn scaled(verts: &[DVec2], ray: Ray2, k: i32) -> (Vec<DVec2>, Ray2) {
    let s = 2f64.powi(k);
    (
        verts.iter().map(|&v| v * s).collect(),
        Ray2::new(ray.origin * s, ray.dir * s),
    )
}

#[test]
fn polygons_agree_with_the_exact_oracle() {
    let mut rng = rng(8);
    let mut tally = Tally::default();
    for _ in 0..cases() {
        let center = DVec2::new(rng.range(-9000.0, 9000.0), rng.range(-9000.0, 9000.0));
        let radius = rng.range(20.0, 400.0);
        let Some(verts) = star(&mut rng, center, radius) else {
            continue;
        };
        let inside_point = (rng.int(0, 2) == 0).then(|| {
            // A full-mantissa point inside (the oracle says), or none.
            let (lo, hi) = bounds(&verts);
            let vs: Vec<P> = verts.iter().map(|&v| p(v)).collect();
            (0..20)
                .map(|_| DVec2::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y)))
                .find(|&c| locate(&vs, &p(c)) == Loc::Inside)
                .unwrap_or(center)
        });
        let ray = hard_ray(&mut rng, &verts, inside_point);
        // At the crate's own scale, and scaled by a power of two toward either end of the range.
        let any = rng.int(-390, 470) as i32;
        let k = rng.pick(&[0, 0, -380, 380, any]);
        let (verts, ray) = scaled(&verts, ray, k);
        if !ray.is_valid() {
            continue;
        }
        let poly = Polygon::new(&verts).unwrap();
        check_ring(&mut tally, &poly, &verts, poly.normals(), ray);
    }
    // The draw reaches the hard cases (a share of each, or the comparison proves little).
    let share = |k: usize| k * 20 >= tally.cases;
    assert!(
        share(tally.through_vertex) && share(tally.along_edge),
        "too few exact cases"
    );
    assert!(
        share(tally.from_inside) && share(tally.tiny_dir),
        "too few inside/tiny cases"
    );
    tally.finish("polygons");
}

#[test]
fn boxes_agree_with_the_exact_oracle() {
    let mut rng = rng(88);
    let mut tally = Tally::default();
    for _ in 0..cases() {
        let min = DVec2::new(rng.int(-50, 50) as f64, rng.int(-50, 50) as f64);
        let max = min + DVec2::new(rng.int(1, 40) as f64, rng.int(1, 40) as f64);
        let corners = [min, DVec2::new(max.x, min.y), max, DVec2::new(min.x, max.y)];
        let normals = [
            DVec2::new(0.0, -1.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
            DVec2::new(-1.0, 0.0),
        ];
        let ray = hard_ray(&mut rng, &corners, None);
        let k = rng.pick(&[0, -300, 300]);
        let (corners, ray) = scaled(&corners, ray, k);
        let b = Aabb::new(corners[0], corners[2]).unwrap();
        check_ring(&mut tally, &b, &corners, &normals, ray);
    }
    tally.finish("boxes");
}

/// The segment's contacts, exactly: interior crossing, ends on the line, or the collinear
/// overlap's first point and far end; the right perpendicular turned to face the ray unless
/// the ray runs along the segment.
fn segment_oracle(a: DVec2, b: DVec2, o: DVec2, d: DVec2) -> Vec<(Q, bool)> {
    let (pa, pb, po, pd) = (p(a), p(b), p(o), p(d));
    let e = sub(&pb, &pa);
    let ao = sub(&pa, &po);
    let den = cross(&pd, &e);
    let dd = dot(&pd, &pd);
    let turned = den.is_positive();
    if den.is_zero() {
        if !cross(&ao, &pd).is_zero() {
            return Vec::new();
        }
        let (ta, tb) = (dot(&ao, &pd) / &dd, dot(&sub(&pb, &po), &pd) / &dd);
        let (near, far) = if ta <= tb { (ta, tb) } else { (tb, ta) };
        if far.is_negative() {
            return Vec::new();
        }
        let first = if near.is_negative() { Q::zero() } else { near };
        let mut out = vec![(first.clone(), false)];
        if far > first {
            out.push((far, false));
        }
        return out;
    }
    let t = cross(&ao, &e) / &den;
    let u = cross(&ao, &pd) / &den;
    if t.is_negative() || u.is_negative() || u > Q::one() {
        return Vec::new();
    }
    vec![(t, turned)]
}

#[test]
fn segments_agree_with_the_exact_oracle() {
    let mut rng = rng(888);
    let mut tally = Tally::default();
    for _ in 0..cases() {
        let a = DVec2::new(rng.int(-9000, 9000) as f64, rng.int(-9000, 9000) as f64);
        let b = a + DVec2::new(rng.int(-300, 300) as f64, rng.int(-300, 300) as f64);
        let Ok(seg) = Segment::new(a, b) else {
            continue;
        };
        // A degenerate two-vertex "ring" is enough for hard_ray's kinds.
        let ray = hard_ray(&mut rng, &[a, b], None);
        let k = rng.pick(&[0, -380, 380]);
        let s = 2f64.powi(k);
        let (a, b, ray) = (a * s, b * s, Ray2::new(ray.origin * s, ray.dir * s));
        if !ray.is_valid() {
            continue;
        }
        let seg = if k == 0 {
            seg
        } else {
            Segment::new(a, b).unwrap()
        };
        tally.begin();
        let expect = segment_oracle(a, b, ray.origin, ray.dir);
        tally.kinds(
            [a, b]
                .iter()
                .any(|&e| cross(&p(ray.dir), &sub(&p(e), &p(ray.origin))).is_zero()),
            expect.len() == 2,
            false,
            &ray,
        );
        let got = seg.cast_all(&ray, f64::INFINITY);
        let ok = got.len() == expect.len()
            && got.iter().zip(&expect).all(|(h, (t, turned))| {
                let n = if *turned { -seg.normal() } else { seg.normal() };
                t_close(h.t, t) && h.normal == n && h.edge == Some(0)
            })
            && seg.cast(&ray) == got.first().copied();
        tally.check(ok, || {
            format!("segment {a:?}-{b:?}, ray {ray:?}: {got:?}, expected {expect:?}")
        });
    }
    tally.finish("segments");
}

/// Axis-aligned rays along box sides and through corners, diagonal and random rays, against
/// a World of boxes and segments on an integer grid: every query equals the shapes' own casts
/// (each checked against the oracle by the tests above), with no subtree lost.
#[test]
fn world_axis_aligned_queries_agree_with_brute_force() {
    let mut rng = rng(8888);
    let mut tally = Tally::default();
    for _ in 0..cases().div_ceil(8) {
        let mut shapes = Vec::new();
        for _ in 0..rng.int(1, 40) {
            let min = DVec2::new(rng.int(-20, 20) as f64, rng.int(-20, 20) as f64);
            let size = DVec2::new(rng.int(1, 6) as f64, rng.int(1, 6) as f64);
            shapes.push(if rng.int(0, 3) == 0 {
                Shape2::Segment(Segment::new(min, min + size * rng.pick(&[1.0, -1.0])).unwrap())
            } else {
                Shape2::Aabb(Aabb::new(min, min + size).unwrap())
            });
        }
        let k = rng.pick(&[0, -350, 350]);
        let s = 2f64.powi(k);
        let shapes: Vec<Shape2> = shapes
            .iter()
            .map(|sh| match sh {
                Shape2::Segment(g) => Shape2::Segment(Segment::new(g.a() * s, g.b() * s).unwrap()),
                Shape2::Aabb(b) => Shape2::Aabb(Aabb::new(b.min() * s, b.max() * s).unwrap()),
                _ => unreachable!(),
            })
            .collect();
        let world = World::new(shapes.clone());
        for _ in 0..8 {
            let grid = DVec2::new(rng.int(-25, 25) as f64, rng.int(-25, 25) as f64);
            let dir = match rng.int(0, 3) {
                0 => {
                    rng.pick(&[
                        DVec2::new(1.0, 0.0),
                        DVec2::new(-1.0, 0.0),
                        DVec2::new(0.0, 1.0),
                        DVec2::new(0.0, -1.0),
                    ]) * rng.pick(&[1.0, 0.5, 3.0, 2f64.powi(-45)])
                }
                1 => DVec2::new(rng.pick(&[1.0, -1.0]), rng.pick(&[1.0, -1.0])),
                _ => {
                    let a = rng.range(0.0, std::f64::consts::TAU);
                    DVec2::new(a.cos(), a.sin())
                }
            };
            let ray = Ray2::new(grid * s, dir * s);
            let t_max = rng.pick(&[f64::INFINITY, 10.0, 3.0]);
            tally.begin();
            // Axis-aligned along a box side's line: what the slab test used to lose.
            let side_line = shapes.iter().any(|sh| match sh {
                Shape2::Aabb(b) => {
                    (ray.dir.y == 0.0 && (ray.origin.y == b.min().y || ray.origin.y == b.max().y))
                        || (ray.dir.x == 0.0
                            && (ray.origin.x == b.min().x || ray.origin.x == b.max().x))
                }
                _ => false,
            });
            tally.kinds(false, side_line, false, &ray);
            let brute: Vec<(usize, Hit2)> = shapes
                .iter()
                .enumerate()
                .filter_map(|(i, sh)| sh.cast_max(&ray, t_max).map(|h| (i, h)))
                .collect();
            let nearest = brute
                .iter()
                .copied()
                .min_by(|a, b| a.1.t.total_cmp(&b.1.t).then(a.0.cmp(&b.0)));
            let got = world.cast_closest(&ray, t_max);
            tally.check(got == nearest, || {
                format!("ray {ray:?} t_max {t_max}: closest {got:?}, brute force {nearest:?}")
            });
            let mut seen = Vec::new();
            world.cast_all(&ray, t_max, |id, h| {
                seen.push((id, *h));
                Control::Continue
            });
            seen.sort_by_key(|a| a.0);
            tally.check(seen == brute, || {
                format!("ray {ray:?}: cast_all {seen:?}, brute force {brute:?}")
            });
            let mut stops = 0;
            world.cast_all(&ray, t_max, |_, _| {
                stops += 1;
                Control::Stop
            });
            tally.check(stops == usize::from(!brute.is_empty()), || {
                format!("ray {ray:?}: Stop after {stops} calls")
            });
            let mut clipped = f64::INFINITY;
            world.cast_all(&ray, t_max, |_, h| {
                clipped = clipped.min(h.t);
                Control::Clip
            });
            let want = nearest.map_or(f64::INFINITY, |n| n.1.t);
            tally.check(clipped == want, || {
                format!("ray {ray:?}: Clip ends at {clipped}, nearest {want}")
            });
        }
    }
    assert!(
        tally.along_edge * 20 >= tally.cases,
        "too few rays along box sides"
    );
    tally.finish("world");
}

#[test]
fn the_oracle_itself_finds_known_answers() {
    // The U from (-1.5, 1): exit at 0.5 (inward), re-entry at 2.5 (outward), exit 3.5.
    let u = [
        DVec2::new(-2.0, -1.0),
        DVec2::new(2.0, -1.0),
        DVec2::new(2.0, 2.0),
        DVec2::new(1.0, 2.0),
        DVec2::new(1.0, 0.0),
        DVec2::new(-1.0, 0.0),
        DVec2::new(-1.0, 2.0),
        DVec2::new(-2.0, 2.0),
    ];
    let (loc, e, along) = ring_oracle(&u, DVec2::new(-1.5, 1.0), DVec2::new(1.0, 0.0));
    assert!(!along);
    assert_eq!(loc, Loc::Inside);
    let got: Vec<(f64, usize, bool)> = e
        .iter()
        .map(|c| (c.t.to_f64().unwrap(), c.edge, c.outward))
        .collect();
    assert_eq!(got, vec![(0.5, 5, false), (2.5, 3, true), (3.5, 1, false)]);
    assert!(t_close(1.0 + f64::EPSILON * 4.0, &q(1.0)));
    assert!(!t_close(1.0 + f64::EPSILON * 5.0, &q(1.0)));
    assert_eq!(
        segment_oracle(
            DVec2::new(0.0, -1.0),
            DVec2::new(0.0, 1.0),
            DVec2::new(0.0, -5.0),
            DVec2::new(0.0, 2.0)
        ),
        vec![(q(2.0), false), (q(3.0), false)]
    );
    let ordering = q(1.0).cmp(&q(2.0));
    assert_eq!(ordering, Ordering::Less);
}
