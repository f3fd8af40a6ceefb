use crate::exact::{cross_value, diff};
use crate::{in_range, in_range2, CastInput, Hit2, Inside, ShapeError};
use glam::DVec2;

/// A circle (a disc when solid).
///
/// Edge cases: a tangent ray hits at the point of tangency; an origin on the circle hits at
/// t = 0; from inside, [`Inside`] decides (the exit has the inward normal when hollow).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    center: DVec2,
    radius: f64,
}

impl Circle {
    /// A circle.
    ///
    /// # Errors
    ///
    /// Checked in this order:
    /// - [`ShapeError::NotFinite`] when `radius` or a coordinate of `center` is not finite;
    /// - [`ShapeError::OutOfRange`] when one is outside the supported range
    ///   ([`crate::in_range`]);
    /// - [`ShapeError::ZeroArea`] when `radius` is not positive.
    pub fn new(center: DVec2, radius: f64) -> Result<Self, ShapeError> {
        if !center.is_finite() || !radius.is_finite() {
            return Err(ShapeError::NotFinite);
        }
        if !in_range2(center) || !in_range(radius) {
            return Err(ShapeError::OutOfRange);
        }
        if !(radius > 0.0) {
            return Err(ShapeError::ZeroArea);
        }
        Ok(Self { center, radius })
    }

    /// The centre.
    pub fn center(&self) -> DVec2 {
        self.center
    }

    /// The radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// [`RayCast2::cast_input`] for a usable input (the `World` checks the ray once).
    pub(crate) fn cast_usable(
        &self,
        input: &CastInput,
        crossings: Option<&mut Vec<Hit2>>,
    ) -> Option<Hit2> {
        let ray = input.ray;
        let f = ray.origin - self.center;
        let a = ray.dir.length_squared();
        let h = f.dot(ray.dir);
        // The centre's distance from the ray's line, |d × (c - o)| / |d|, with the cross
        // product accurate to an ulp (so a tangent is decided to an ulp of the radius, not of
        // the distance to the origin), then r² - perp² without cancellation.
        let (wh, wl) = diff(self.center, ray.origin);
        let perp = cross_value(ray.dir, DVec2::ZERO, wh, wl).abs() / a.sqrt();
        let r = self.radius;
        let disc = (r - perp) * (r + perp);
        if disc < 0.0 {
            return None;
        }
        let c = (f.length() - r) * (f.length() + r);
        // sqrt(a) sqrt(disc), not sqrt(a disc), which overflows in the upper range.
        let q = -(h + h.signum() * (a.sqrt() * disc.sqrt()));
        let (t0, t1) = if q == 0.0 {
            (0.0, 0.0)
        } else {
            ((c / q).min(q / a), (c / q).max(q / a))
        };
        let inside = c < 0.0;
        let hit = |t: f64, inward: bool| {
            let point = ray.at(t);
            let n = (point - self.center).normalize();
            Hit2 {
                t: t + 0.0,
                point,
                normal: if inward { -n } else { n },
                edge: None,
            }
        };
        let within = |t: f64| t >= 0.0 && t <= input.t_max;
        if let Some(out) = crossings {
            if within(t0) && !inside {
                out.push(hit(t0, false));
            }
            if within(t1) && t1 > t0 {
                out.push(hit(t1, true));
            }
        }
        if inside {
            return match input.inside {
                Inside::Solid => Some(Hit2 {
                    t: 0.0,
                    point: ray.origin,
                    normal: DVec2::ZERO,
                    edge: None,
                }),
                Inside::Hollow => within(t1).then(|| hit(t1, true)),
                Inside::Miss => None,
            };
        }
        // Outside or on the circle: the nearer root, if ahead.
        let t = if t0 >= 0.0 {
            t0
        } else if c == 0.0 {
            0.0
        } else {
            return None;
        };
        within(t).then(|| hit(t, false))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Ray2, RayCast2};

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn hit_normal_and_tangent() {
        let c = Circle::new(v(0.0, 0.0), 1.0).unwrap();
        let hit = c.cast(&Ray2::new(v(-3.0, 0.0), v(2.0, 0.0))).unwrap();
        assert_eq!(
            (hit.t, hit.point, hit.normal),
            (1.0, v(-1.0, 0.0), v(-1.0, 0.0))
        );
        let tangent = c.cast(&Ray2::new(v(-3.0, 1.0), v(1.0, 0.0))).unwrap();
        assert_eq!(tangent.point, v(0.0, 1.0));
        assert!(c
            .cast(&Ray2::new(v(-3.0, 1.0 + 1e-9), v(1.0, 0.0)))
            .is_none());
        assert!(
            c.cast(&Ray2::new(v(3.0, 0.0), v(1.0, 0.0))).is_none(),
            "behind"
        );
    }

    #[test]
    fn inside_modes() {
        let c = Circle::new(v(0.0, 0.0), 2.0).unwrap();
        let ray = Ray2::new(v(0.0, 0.0), v(1.0, 0.0));
        assert_eq!(c.cast(&ray).unwrap().t, 0.0);
        let hollow = c
            .cast_input(&CastInput::new(ray).with_inside(Inside::Hollow), None)
            .unwrap();
        assert_eq!((hollow.t, hollow.normal), (2.0, v(-1.0, 0.0)));
        assert!(c
            .cast_input(&CastInput::new(ray).with_inside(Inside::Miss), None)
            .is_none());
    }

    #[test]
    fn tangency_is_decided_to_the_radius_not_the_distance() {
        // From 1e10 away a distance computed from f = origin - centre is off by ~1e-6; the
        // cross product keeps the error at an ulp of the radius.
        let c = Circle::new(v(0.0, 0.0), 1.0).unwrap();
        assert!(c
            .cast(&Ray2::new(v(-1e10, 1.0 + 1e-12), v(1.0, 0.0)))
            .is_none());
        let tangent = c.cast(&Ray2::new(v(-1e10, 1.0), v(1.0, 0.0))).unwrap();
        assert!((tangent.point - v(0.0, 1.0)).length() < 1e-5);
        assert_eq!(tangent.t, 1e10);
        // So the World's padded box of the circle holds every hit the circle reports.
        let world = crate::World::new(vec![crate::Shape2::Circle(c)]);
        for y in [1.0, 1.0 - 1e-15, 1.0 + 1e-15, -1.0] {
            let ray = Ray2::new(v(-1e10, y), v(1.0, 0.0));
            assert_eq!(
                world.cast_closest(&ray, f64::INFINITY).map(|h| h.1),
                c.cast(&ray),
                "{y}"
            );
        }
    }

    #[test]
    fn degenerate_circles_are_errors() {
        assert_eq!(Circle::new(v(0.0, 0.0), 0.0), Err(ShapeError::ZeroArea));
        assert_eq!(
            Circle::new(v(0.0, 0.0), f64::NAN),
            Err(ShapeError::NotFinite)
        );
    }
}
