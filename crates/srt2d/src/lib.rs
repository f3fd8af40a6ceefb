//! `srt2d`: casting 2D rays against segments, polygons (convex or concave, either winding),
//! circles and boxes, with the distance, the contact point and the edge normal of the closest
//! hit, and a defined answer in every case the classic method leaves open.
//!
//! ```
//! use glam::DVec2;
//! use srt2d::{Polygon, Ray2, RayCast2};
//! let square = Polygon::new(&[DVec2::new(-1.0, -1.0), DVec2::new(1.0, -1.0), DVec2::new(1.0, 1.0), DVec2::new(-1.0, 1.0)]).unwrap();
//! let hit = square.cast(&Ray2::new(DVec2::new(-2.0, 0.0), DVec2::new(4.0, 0.0))).unwrap();
//! assert_eq!(hit.t, 0.25); // Box2D's fraction: the direction need not be unit length
//! assert_eq!(hit.normal, DVec2::new(-1.0, 0.0));
//! assert_eq!(hit.point, DVec2::new(-1.0, 0.0));
//! ```
//!
//! The rules, which every shape follows and the tests check by name:
//! - `t` is in units of `dir` and bounded by [`CastInput::t_max`] (infinite by default); a
//!   contact at the origin has `t = +0.0`, never `-0.0`.
//! - Touching counts: a ray that grazes a vertex or runs along an edge hits.
//! - Exact: which side of the ray's line each vertex lies on is the exact sign of
//!   `dir × (vertex - origin)` (the point `origin + dir` is never formed, so full-mantissa
//!   origins and directions far below an ulp of the origin are exact too); inside or outside,
//!   hit or miss, which edge or vertex, and which normal follow from such exact signs alone.
//!   `t` is within a few units of rounding of the exact value. (Circles are computed in
//!   floating point: a ray within rounding of tangent may touch or miss.)
//! - A ray collinear with an edge hits where it first reaches the edge; see [`Polygon`] for
//!   the normal at vertices and along edges.
//! - An origin inside a shape: [`Inside`] chooses between a hit at t = 0 (solid), the exit point
//!   with the normal facing inward (hollow), or no hit (the classic method's answer).
//! - Every contact's normal faces the ray (`normal · dir ≤ 0`, zero only for a ray along an
//!   edge or tangent to a circle): the outward normal where the ray arrives from outside, the
//!   inward one where it arrives from inside (every exit, also after re-entering a concave
//!   shape from an inside origin).
//! - The supported range: every coordinate, radius and direction component is zero or has a
//!   magnitude in [`MIN_MAGNITUDE`] ..= [`MAX_MAGNITUDE`] (2^-400 ≈ 3.9e-121 to 2^500 ≈
//!   3.3e150). Shapes outside it are [`ShapeError::OutOfRange`]; a ray outside it fails
//!   [`Ray2::validate`] with [`RayError::OutOfRange`] and hits nothing. Within it no
//!   intermediate overflows or underflows, so the answers above hold for every ray.
//! - Degenerate shapes (zero length, zero area, fewer than 3 vertices, NaN) are errors at
//!   construction; a ray with a zero or non-finite direction hits nothing.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// `!(x > 0.0)` is meant: it rejects NaN, which `x <= 0.0` would let through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod aabb;
mod big;
mod circle;
mod exact;
mod line;
mod polygon;
mod ring;
mod segment;
mod world;

pub use aabb::Aabb;
pub use circle::Circle;
pub use polygon::Polygon;
pub use segment::Segment;
pub use world::{Control, Shape2, World};

use glam::{DAffine2, DVec2};

/// A length not above this times a shape's scale (a segment's largest coordinate magnitude, a
/// polygon's extent), or an area not above it times the scale squared, is zero up to the
/// rounding of the subtraction that made it: such a segment, edge or polygon is refused.
pub const MIN_RELATIVE_SIZE: f64 = 8.0 * f64::EPSILON;

/// The smallest magnitude of a non-zero coordinate, radius or direction component: 2^-400.
pub const MIN_MAGNITUDE: f64 = f64::from_bits((1023 - 400) << 52);

/// The largest magnitude of a coordinate, radius or direction component: 2^500.
pub const MAX_MAGNITUDE: f64 = f64::from_bits((1023 + 500) << 52);

/// Whether `x` is in the supported range: zero, or a magnitude in
/// [`MIN_MAGNITUDE`] ..= [`MAX_MAGNITUDE`]. NaN and infinities are not.
pub fn in_range(x: f64) -> bool {
    x == 0.0 || (x.abs() >= MIN_MAGNITUDE && x.abs() <= MAX_MAGNITUDE)
}

fn in_range2(p: DVec2) -> bool {
    in_range(p.x) && in_range(p.y)
}

/// Why a ray can hit nothing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RayError {
    /// A coordinate of the origin or the direction is NaN or infinite.
    NotFinite,
    /// The direction is zero.
    ZeroDirection,
    /// A coordinate is outside the supported range (see [`in_range`]).
    OutOfRange,
}

impl std::fmt::Display for RayError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            RayError::NotFinite => "a ray coordinate is not finite",
            RayError::ZeroDirection => "the ray's direction is zero",
            RayError::OutOfRange => {
                "a ray coordinate is outside the supported range (0 or 2^-400 ..= 2^500)"
            }
        })
    }
}

impl std::error::Error for RayError {}

/// A ray `origin + t * dir`, `t >= 0`. `dir` need not be unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray2 {
    /// Where it starts.
    pub origin: DVec2,
    /// Which way it goes, and the unit of `t`.
    pub dir: DVec2,
}

impl Ray2 {
    /// A ray from `origin` along `dir`.
    pub fn new(origin: DVec2, dir: DVec2) -> Self {
        Self { origin, dir }
    }

    /// The point at `t`.
    pub fn at(&self, t: f64) -> DVec2 {
        self.origin + self.dir * t
    }

    /// Whether the ray can hit something. Every cast of a ray that fails this returns `None`
    /// and appends no crossings.
    ///
    /// # Errors
    ///
    /// Checked in this order:
    /// - [`RayError::NotFinite`] when a coordinate of the origin or direction is not finite;
    /// - [`RayError::ZeroDirection`] when the direction is zero;
    /// - [`RayError::OutOfRange`] when a coordinate is outside the supported range
    ///   ([`in_range`]).
    pub fn validate(&self) -> Result<(), RayError> {
        if !self.origin.is_finite() || !self.dir.is_finite() {
            Err(RayError::NotFinite)
        } else if self.dir == DVec2::ZERO {
            Err(RayError::ZeroDirection)
        } else if !in_range2(self.origin) || !in_range2(self.dir) {
            Err(RayError::OutOfRange)
        } else {
            Ok(())
        }
    }

    /// `validate().is_ok()`.
    pub fn is_valid(&self) -> bool {
        self.validate().is_ok()
    }
}

/// What a cast reports: the first contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit2 {
    /// The ray parameter of the contact, in units of `dir` (`+0.0` at the origin).
    pub t: f64,
    /// The contact point: the vertex for a contact at a vertex, the origin at `t = 0`,
    /// otherwise `origin + t * dir` as computed.
    pub point: DVec2,
    /// The unit normal of the surface at the contact, facing the ray (`normal · dir ≤ 0`):
    /// outward where the ray arrives from outside, inward where it arrives from inside;
    /// zero for a solid hit from inside.
    pub normal: DVec2,
    /// The edge hit (edge `i` runs from vertex `i` to vertex `i + 1`; a box's edges are bottom,
    /// right, top, left; a segment is edge 0), or `None` for circles and solid inside hits.
    pub edge: Option<usize>,
}

/// What a cast answers when the ray starts inside a shape (segments have no inside).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Inside {
    /// The shape is solid: a hit at t = 0 with a zero normal and no edge (parry's `solid =
    /// true`, Box2D v3.1's initial overlap).
    #[default]
    Solid,
    /// The shape is a hollow outline: the exit point, with the normal facing inward (toward the
    /// ray), as parry's `solid = false`.
    Hollow,
    /// No hit: the classic crossing-count method's answer, and Box2D v2.4's.
    Miss,
}

/// The input of a cast, as a value (Box2D's `b2RayCastInput`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CastInput {
    /// The ray.
    pub ray: Ray2,
    /// Hits beyond this `t` are ignored.
    pub t_max: f64,
    /// What an origin inside the shape gives.
    pub inside: Inside,
}

impl CastInput {
    /// An infinite cast of `ray`, solid shapes.
    pub fn new(ray: Ray2) -> Self {
        Self {
            ray,
            t_max: f64::INFINITY,
            inside: Inside::Solid,
        }
    }

    /// The same cast bounded by `t_max`.
    pub fn with_t_max(self, t_max: f64) -> Self {
        Self { t_max, ..self }
    }

    /// The same cast with another inside rule.
    pub fn with_inside(self, inside: Inside) -> Self {
        Self { inside, ..self }
    }

    /// A valid ray and a `t_max` that is not negative or NaN: anything else hits nothing.
    pub(crate) fn is_usable(&self) -> bool {
        self.ray.is_valid() && self.t_max >= 0.0
    }
}

/// Why a shape could not be made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeError {
    /// A coordinate or radius is NaN or infinite.
    NotFinite,
    /// A polygon needs at least 3 vertices.
    TooFewVertices,
    /// A segment or a polygon edge has zero length (relative to the shape's size).
    ZeroLength,
    /// A polygon, box or circle has zero area (relative to its size).
    ZeroArea,
    /// Two edges of a polygon cross or touch (it is not simple).
    SelfIntersecting,
    /// A coordinate or radius is outside the supported range (see [`in_range`]).
    OutOfRange,
}

impl std::fmt::Display for ShapeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ShapeError::NotFinite => "a coordinate or radius is not finite",
            ShapeError::TooFewVertices => "a polygon needs at least 3 vertices",
            ShapeError::ZeroLength => "a segment or edge has zero length",
            ShapeError::ZeroArea => "the shape has zero area",
            ShapeError::SelfIntersecting => "the polygon's edges cross (it is not simple)",
            ShapeError::OutOfRange => {
                "a coordinate or radius is outside the supported range (0 or 2^-400 ..= 2^500)"
            }
        })
    }
}

impl std::error::Error for ShapeError {}

/// `RayCast2` for the shapes: the input checked once, then the shape's own cast.
macro_rules! checked_ray_cast {
    ($($shape:ty),*) => {$(
        impl RayCast2 for $shape {
            fn cast_input(&self, input: &CastInput, crossings: Option<&mut Vec<Hit2>>) -> Option<Hit2> {
                if !input.is_usable() {
                    return None;
                }
                self.cast_usable(input, crossings)
            }
        }
    )*};
}

checked_ray_cast!(Segment, Polygon, Circle, Aabb);

/// Ray casting, with one required method and the rest provided (parry's `RayCast`).
pub trait RayCast2 {
    /// The first contact for `input`. When `crossings` is given, every contact of the ray with
    /// the boundary within `[0, t_max]` is appended to it in order of `t`, whatever
    /// `input.inside` says: each edge crossing once, each vertex on the ray once (a vertex the
    /// ray passes through is one crossing, not two or none), each with a normal facing the
    /// ray.
    fn cast_input(&self, input: &CastInput, crossings: Option<&mut Vec<Hit2>>) -> Option<Hit2>;

    /// The first contact of an infinite ray (solid shapes).
    fn cast(&self, ray: &Ray2) -> Option<Hit2> {
        self.cast_input(&CastInput::new(*ray), None)
    }

    /// The first contact with `t <= t_max`.
    fn cast_max(&self, ray: &Ray2, t_max: f64) -> Option<Hit2> {
        self.cast_input(&CastInput::new(*ray).with_t_max(t_max), None)
    }

    /// Whether the ray meets the shape within `t_max` (solid).
    fn intersects(&self, ray: &Ray2, t_max: f64) -> bool {
        self.cast_max(ray, t_max).is_some()
    }

    /// Every boundary contact in order of `t` (see [`RayCast2::cast_input`]).
    fn cast_all(&self, ray: &Ray2, t_max: f64) -> Vec<Hit2> {
        let mut out = Vec::new();
        self.cast_input(
            &CastInput::new(*ray)
                .with_t_max(t_max)
                .with_inside(Inside::Hollow),
            Some(&mut out),
        );
        out
    }

    /// The first contact with the shape placed by `transform` (any invertible affine map):
    /// the ray is taken into the shape's space, so `t` is unchanged; point and normal come
    /// back to world space (the normal by the inverse transpose). `None` for a singular map
    /// or a ray that leaves the supported range in shape space.
    ///
    /// The edge and normal are chosen in shape space, by the shape's rules applied to the ray
    /// as mapped into it (rounded: a world ray exactly through a placed vertex may pass beside
    /// it there). Sides, inside or outside and hit or miss are the same in both spaces; under a
    /// non-uniform scale or a shear the vertex rule's "faces the ray most" compares angles
    /// that the map changes, so at a vertex the edge may differ from the one the same polygon
    /// placed in world space would give (the normal returned is always that edge's world
    /// normal, facing the world ray).
    fn cast_transformed(&self, transform: &DAffine2, input: &CastInput) -> Option<Hit2> {
        if transform.matrix2.determinant() == 0.0 || !transform.is_finite() {
            return None;
        }
        let inv = transform.inverse();
        let local = CastInput {
            ray: Ray2::new(
                inv.transform_point2(input.ray.origin),
                inv.transform_vector2(input.ray.dir),
            ),
            ..*input
        };
        let hit = self.cast_input(&local, None)?;
        let normal = inv.matrix2.transpose() * hit.normal;
        let normal = if normal == DVec2::ZERO {
            normal
        } else {
            normal.normalize()
        };
        Some(Hit2 {
            point: input.ray.at(hit.t),
            normal,
            ..hit
        })
    }
}
