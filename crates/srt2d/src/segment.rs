use crate::line::RayLine;
use crate::{in_range2, CastInput, Hit2, ShapeError};
use glam::DVec2;
use std::cmp::Ordering;

/// A line segment from `a` to `b` (closed: its ends count).
///
/// Edge cases, each tested by name:
/// - the normal is the segment's right perpendicular `(d.y, -d.x)` of `d = b - a`, turned to
///   face the ray (decided exactly); for a ray along the segment (no side to face) it is left
///   unturned, whichever way the ray runs;
/// - a ray along the segment hits its nearer end, or t = 0 if the origin lies on it;
/// - a ray parallel to the segment but off its line misses;
/// - an end that lies on the ray is a hit (touching counts).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    a: DVec2,
    b: DVec2,
    normal: DVec2,
}

impl Segment {
    /// The segment from `a` to `b`.
    ///
    /// # Errors
    ///
    /// Checked in this order:
    /// - [`ShapeError::NotFinite`] when a coordinate of `a` or `b` is not finite;
    /// - [`ShapeError::OutOfRange`] when one is outside the supported range
    ///   ([`crate::in_range`]);
    /// - [`ShapeError::ZeroLength`] when `|b − a|` is not more than [`crate::MIN_RELATIVE_SIZE`] times
    ///   the largest coordinate magnitude of the two ends (zero length up to rounding).
    pub fn new(a: DVec2, b: DVec2) -> Result<Self, ShapeError> {
        if !a.is_finite() || !b.is_finite() {
            return Err(ShapeError::NotFinite);
        }
        if !in_range2(a) || !in_range2(b) {
            return Err(ShapeError::OutOfRange);
        }
        let d = b - a;
        let scale = a.abs().max(b.abs()).max_element();
        if !(d.length() > crate::MIN_RELATIVE_SIZE * scale) || d == DVec2::ZERO {
            return Err(ShapeError::ZeroLength);
        }
        let u = d.normalize();
        Ok(Self {
            a,
            b,
            normal: DVec2::new(u.y, -u.x),
        })
    }

    /// The first end.
    pub fn a(&self) -> DVec2 {
        self.a
    }

    /// The second end.
    pub fn b(&self) -> DVec2 {
        self.b
    }

    /// The unit right perpendicular of `b - a`.
    pub fn normal(&self) -> DVec2 {
        self.normal
    }

    /// A contact at `t` (at `point` when that is exact); `turn` when the right perpendicular
    /// points along the ray (`dir × (b - a) > 0`, decided exactly).
    fn hit(t: f64, point: DVec2, normal: DVec2, turn: bool) -> Hit2 {
        Hit2 {
            t: t + 0.0,
            point,
            normal: if turn { -normal } else { normal },
            edge: Some(0),
        }
    }

    /// [`RayCast2::cast_input`] for a usable input (the `World` checks the ray once).
    pub(crate) fn cast_usable(
        &self,
        input: &CastInput,
        crossings: Option<&mut Vec<Hit2>>,
    ) -> Option<Hit2> {
        let ray = input.ray;
        let line = RayLine::new(&ray);
        let (sa, sb) = (line.side(self.a), line.side(self.b));
        let within = |h: &Hit2| h.t <= input.t_max;
        let mut found: [Option<Hit2>; 2] = [None, None];
        if sa == 0 && sb == 0 {
            // Collinear: the ends in order, or the origin if it lies on the segment.
            let (near, far) = match line.order(self.a, self.b) {
                Ordering::Greater => (self.b, self.a),
                _ => (self.a, self.b),
            };
            if line.ahead(far) >= 0 {
                let first = if line.ahead(near) >= 0 {
                    Self::hit(line.t_on_line(near), near, self.normal, false)
                } else {
                    Self::hit(0.0, ray.origin, self.normal, false)
                };
                found[0] = Some(first).filter(within);
                if line.ahead(near) >= 0 || line.ahead(far) > 0 {
                    let second = Self::hit(line.t_on_line(far), far, self.normal, false);
                    found[1] = Some(second).filter(within);
                }
            }
        } else if sa == 0 || sb == 0 {
            let end = if sa == 0 { self.a } else { self.b };
            if line.ahead(end) >= 0 {
                // dir × (b - a) has the sign of sb - sa.
                let turn = if sa == 0 { sb > 0 } else { sa < 0 };
                found[0] =
                    Some(Self::hit(line.t_on_line(end), end, self.normal, turn)).filter(within);
            }
        } else if sa != sb {
            // The quick estimate rejects crossings behind the origin or beyond t_max.
            let t = match line.crossing_estimate(self.a, self.b, sb) {
                None => None,
                Some(e) if e.lower() > input.t_max => None,
                Some(e) if e.error == 0.0 => Some(e.t),
                Some(_) => line.crossing(self.a, self.b, sb),
            };
            if let Some(t) = t {
                let point = if t == 0.0 { ray.origin } else { ray.at(t) };
                found[0] = Some(Self::hit(t, point, self.normal, sb > 0)).filter(within);
            }
        }
        if let Some(out) = crossings {
            out.extend(found.iter().flatten());
        }
        found[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Ray2, RayCast2};

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn seg() -> Segment {
        Segment::new(v(0.0, -1.0), v(0.0, 1.0)).unwrap()
    }

    #[test]
    fn crossing_hit_and_normal_faces_the_ray() {
        let from_left = seg().cast(&Ray2::new(v(-2.0, 0.5), v(1.0, 0.0))).unwrap();
        assert_eq!(
            (from_left.t, from_left.point, from_left.normal),
            (2.0, v(0.0, 0.5), v(-1.0, 0.0))
        );
        let from_right = seg().cast(&Ray2::new(v(2.0, 0.5), v(-1.0, 0.0))).unwrap();
        assert_eq!(from_right.normal, v(1.0, 0.0));
    }

    #[test]
    fn endpoints_count() {
        let hit = seg().cast(&Ray2::new(v(-2.0, -1.0), v(1.0, 0.0))).unwrap();
        assert_eq!(hit.point, v(0.0, -1.0));
        assert!(seg()
            .cast(&Ray2::new(v(-2.0, 1.0 + 1e-12), v(1.0, 0.0)))
            .is_none());
    }

    #[test]
    fn collinear_ray_hits_the_nearer_end_or_the_origin() {
        let hit = seg().cast(&Ray2::new(v(0.0, -5.0), v(0.0, 2.0))).unwrap();
        assert_eq!((hit.t, hit.point), (2.0, v(0.0, -1.0)));
        let on = seg().cast(&Ray2::new(v(0.0, 0.5), v(0.0, 1.0))).unwrap();
        assert_eq!(on.t, 0.0);
        assert!(
            seg().cast(&Ray2::new(v(0.0, 2.0), v(0.0, 1.0))).is_none(),
            "collinear but behind"
        );
        assert_eq!(
            seg()
                .cast_all(&Ray2::new(v(0.0, -5.0), v(0.0, 1.0)), f64::INFINITY)
                .len(),
            2
        );
    }

    #[test]
    fn parallel_off_line_misses() {
        assert!(seg().cast(&Ray2::new(v(1e-9, -5.0), v(0.0, 1.0))).is_none());
    }

    #[test]
    fn zero_length_and_nan_are_errors() {
        assert_eq!(
            Segment::new(v(1.0, 1.0), v(1.0, 1.0)),
            Err(ShapeError::ZeroLength)
        );
        assert_eq!(
            Segment::new(v(1e6, 1.0), v(1e6 + 1e-12, 1.0)),
            Err(ShapeError::ZeroLength)
        );
        assert_eq!(
            Segment::new(v(f64::NAN, 1.0), v(1.0, 1.0)),
            Err(ShapeError::NotFinite)
        );
        // A tiny segment far from others is fine: the tolerance is relative.
        assert!(Segment::new(v(1e-9, 0.0), v(2e-9, 0.0)).is_ok());
    }

    #[test]
    fn t_max_bounds_the_hit_and_invalid_rays_miss() {
        assert!(seg()
            .cast_max(&Ray2::new(v(-2.0, 0.0), v(1.0, 0.0)), 1.5)
            .is_none());
        assert!(seg()
            .cast_max(&Ray2::new(v(-2.0, 0.0), v(1.0, 0.0)), 2.0)
            .is_some());
        assert!(seg().cast(&Ray2::new(v(-2.0, 0.0), DVec2::ZERO)).is_none());
        assert!(seg()
            .cast(&Ray2::new(v(-2.0, 0.0), v(f64::NAN, 0.0)))
            .is_none());
    }
}
