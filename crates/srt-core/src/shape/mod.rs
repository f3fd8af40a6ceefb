//! The shapes SRT can trace: a closed enum with one file per shape.
//!
//! Every shape answers the same queries (pbrt's `Intersect`/`IntersectP`, parry's `RayCast`):
//! - [`Shape::intersect`]: the nearest `t` in `(t_min, t_max)` (closest hit, for shading);
//! - [`Shape::occluded`]: whether any hit lies in the interval (any hit, for shadows);
//! - [`Shape::crossings`]: how many times the ray crosses the surface in the interval (shadow
//!   rays through transmitting shapes multiply the transmission once per crossing);
//! - [`Shape::surface`]: the point, normals and texture coordinates at a `t` found above;
//! - [`Shape::bounds`]: the world-space box.
//!
//! Shapes are stored in world space: the modelview current at creation is applied once.
//!
//! ```
//! use srt_core::math::{Ray, Real, Transform, Vec3};
//! use srt_core::shape::{Shape, Sphere};
//! let s = Shape::Sphere(Sphere::new(&Transform::IDENTITY, Vec3::ZERO, 1.0).unwrap());
//! let ray = Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::new(0.0, 0.0, -1.0));
//! assert_eq!(s.intersect(&ray, 0.0, Real::INFINITY), Some(4.0));
//! ```

mod cone;
mod mesh;
mod oriented_box;
mod polygon;
mod sphere;
pub(crate) mod triangle;

pub use cone::Cone;
pub use mesh::{MeshData, Meshes};
pub use oriented_box::OrientedBox;
pub use polygon::Polygon;
pub use sphere::Sphere;
pub(crate) use triangle::TriRay;
pub use triangle::{Triangle, TriangleAttributes};

use crate::math::{Aabb, Ray, Real, Vec2, Vec3};

/// Why a shape could not be made: what was degenerate and, where one vertex is at fault,
/// which. The API reports it as `srt_api::ApiError::InvalidShape` (OpenGL's `INVALID_VALUE`),
/// and loaders print it in their warnings.
///
/// ```
/// use srt_core::math::{Real, Transform, Vec3};
/// use srt_core::shape::Polygon;
/// let bad = [Vec3::ZERO, Vec3::X, Vec3::new(0.0, Real::NAN, 0.0)];
/// let e = Polygon::new(&Transform::IDENTITY, &bad).unwrap_err();
/// assert_eq!(e.vertex, Some(2));
/// assert_eq!(e.to_string(), "polygon vertices must be finite (vertex 2)");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct InvalidShape {
    /// What was wrong, e.g. "polygon is not planar".
    pub reason: &'static str,
    /// The vertex at fault (0-based, in the order given), where one is.
    pub vertex: Option<usize>,
}

impl InvalidShape {
    /// A reason with no vertex named.
    pub const fn new(reason: &'static str) -> Self {
        Self {
            reason,
            vertex: None,
        }
    }

    /// The same reason, naming vertex `i` (0-based).
    pub const fn at_vertex(self, i: usize) -> Self {
        Self {
            vertex: Some(i),
            ..self
        }
    }
}

impl std::fmt::Display for InvalidShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.reason)?;
        match self.vertex {
            Some(i) => write!(f, " (vertex {i})"),
            None => Ok(()),
        }
    }
}

/// The index of the first vector that is not finite, if any.
pub(crate) fn first_non_finite(points: &[Vec3]) -> Option<usize> {
    points.iter().position(|v| !v.is_finite())
}

impl std::error::Error for InvalidShape {}

/// What shading needs to know about a hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// The hit point in world space.
    pub point: Vec3,
    /// The unit geometric normal, on the shape's front (outer) side.
    pub normal: Vec3,
    /// The unit shading normal (interpolated for smooth triangles, else the geometric one),
    /// on the same side as `normal`.
    pub shading_normal: Vec3,
    /// Texture coordinates.
    pub uv: Vec2,
}

/// One traceable shape.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A sphere, or an ellipsoid when made under a non-uniform transform.
    Sphere(Sphere),
    /// A planar polygon, convex or concave.
    Polygon(Box<Polygon>),
    /// An oriented box.
    Box(Box<OrientedBox>),
    /// A triangle with optional per-vertex normals and texture coordinates.
    Triangle(Triangle),
    /// An open truncated cone or cylinder.
    Cone(Box<Cone>),
}

impl Shape {
    /// The nearest hit parameter in the open interval `(t_min, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_min: Real, t_max: Real) -> Option<Real> {
        match self {
            Shape::Sphere(s) => s.intersect(ray, t_min, t_max),
            Shape::Polygon(s) => s.intersect(ray, t_min, t_max),
            Shape::Box(s) => s.intersect(ray, t_min, t_max),
            Shape::Triangle(s) => s.intersect(ray, t_min, t_max),
            Shape::Cone(s) => s.intersect(ray, t_min, t_max),
        }
    }

    /// Whether any hit lies in `(t_min, t_max)`.
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_min: Real, t_max: Real) -> bool {
        self.intersect(ray, t_min, t_max).is_some()
    }

    /// How many times the ray crosses the surface in `(t_min, t_max)`.
    #[inline]
    pub fn crossings(&self, ray: &Ray, t_min: Real, t_max: Real) -> u32 {
        match self {
            Shape::Sphere(s) => s.crossings(ray, t_min, t_max),
            Shape::Box(s) => s.crossings(ray, t_min, t_max),
            Shape::Cone(s) => s.crossings(ray, t_min, t_max),
            Shape::Polygon(_) | Shape::Triangle(_) => u32::from(self.occluded(ray, t_min, t_max)),
        }
    }

    /// The surface at the parameter `t` that `intersect` returned for this ray.
    pub fn surface(&self, ray: &Ray, t: Real) -> SurfacePoint {
        self.surface_with(ray, t, true)
    }

    /// [`Shape::surface`], where `uv: false` says the texture coordinates are not needed: a
    /// sphere or cone then leaves out its trigonometry and returns `Vec2::ZERO` (other shapes
    /// get theirs for next to nothing and return them anyway). Everything else is the same.
    pub fn surface_with(&self, ray: &Ray, t: Real, uv: bool) -> SurfacePoint {
        match self {
            Shape::Sphere(s) => s.surface_with(ray, t, uv),
            Shape::Polygon(s) => s.surface(ray, t),
            Shape::Box(s) => s.surface(ray, t),
            Shape::Triangle(s) => s.surface(ray, t),
            Shape::Cone(s) => s.surface_with(ray, t, uv),
        }
    }

    /// The world-space bounds.
    pub fn bounds(&self) -> Aabb {
        match self {
            Shape::Sphere(s) => s.bounds(),
            Shape::Polygon(s) => s.bounds(),
            Shape::Box(s) => s.bounds(),
            Shape::Triangle(s) => s.bounds(),
            Shape::Cone(s) => s.bounds(),
        }
    }
}

/// The roots of `a t² + 2 h t + c = 0` in ascending order, computed without cancellation
/// (Ray Tracing Gems, ch. 7). `disc` is `h² - a c`, passed in so that callers can compute it
/// in a cancellation-free way of their own.
#[inline]
pub(crate) fn quadratic_roots(a: Real, h: Real, c: Real, disc: Real) -> Option<(Real, Real)> {
    if disc < 0.0 || a == 0.0 {
        return None;
    }
    let q = -(h + h.signum() * disc.sqrt());
    if q == 0.0 {
        // h = 0 and disc = 0: a double root at 0 (c = 0).
        return Some((0.0, 0.0));
    }
    let (t0, t1) = (c / q, q / a);
    Some(if t0 <= t1 { (t0, t1) } else { (t1, t0) })
}

/// Counts how many of two parameters (roots, or entry and exit) lie in `(t_min, t_max)`.
#[inline]
pub(crate) fn count_in(roots: Option<(Real, Real)>, t_min: Real, t_max: Real) -> u32 {
    match roots {
        None => 0,
        Some((a, b)) => u32::from(a > t_min && a < t_max) + u32::from(b > t_min && b < t_max),
    }
}

/// The nearest of two ascending parameters in `(t_min, t_max)`: a quadratic's roots, or a
/// box's entry and exit (a `NaN` second root never matches).
#[inline]
pub(crate) fn nearest_in(roots: Option<(Real, Real)>, t_min: Real, t_max: Real) -> Option<Real> {
    let (a, b) = roots?;
    if a > t_min && a < t_max {
        Some(a)
    } else if b > t_min && b < t_max {
        Some(b)
    } else {
        None
    }
}

/// Longitude/latitude coordinates of a unit direction: u from atan2(x, z) in [0,1], v from the
/// pole +y (v = 1) to -y (v = 0).
#[inline]
pub(crate) fn spherical_uv(p: Vec3) -> Vec2 {
    let u = 0.5 + p.x.atan2(p.z) / (2.0 * std::f64::consts::PI as Real);
    let v = 1.0 - p.y.clamp(-1.0, 1.0).acos() / std::f64::consts::PI as Real;
    Vec2::new(u, v)
}
