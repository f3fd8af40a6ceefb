use crate::predicates::Line;
use crate::{CastInput, Hit2, RayCast2, ShapeError};
use glam::DVec2;

/// A line segment from `a` to `b` (closed: its ends count).
///
/// Edge cases, each tested by name:
/// - the normal is the segment's right perpendicular `(d.y, -d.x)` of `d = b - a`, turned to
///   face the ray; for a ray along the segment (no side to face) it is left unturned;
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
    /// The segment from `a` to `b`. Fails for non-finite ends, or ends closer than a few units
    /// of rounding of their coordinates (a zero-length segment).
    pub fn new(a: DVec2, b: DVec2) -> Result<Self, ShapeError> {
        if !a.is_finite() || !b.is_finite() {
            return Err(ShapeError::NotFinite);
        }
        let d = b - a;
        let scale = a.abs().max(b.abs()).max_element();
        if !(d.length() > 8.0 * f64::EPSILON * scale) || d == DVec2::ZERO {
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

    fn hit(&self, input: &CastInput, t: f64, along: bool) -> Hit2 {
        let ray = input.ray;
        let facing = if !along && self.normal.dot(ray.dir) > 0.0 {
            -self.normal
        } else {
            self.normal
        };
        Hit2 {
            t,
            point: ray.at(t),
            normal: facing,
            edge: Some(0),
        }
    }
}

impl RayCast2 for Segment {
    fn cast_input(&self, input: &CastInput, crossings: Option<&mut Vec<Hit2>>) -> Option<Hit2> {
        let ray = input.ray;
        if !ray.is_valid() || !(input.t_max >= 0.0) {
            return None;
        }
        let line = Line::new(ray.origin, ray.dir);
        let (sa, sb) = (line.side(self.a), line.side(self.b));
        let within = |t: f64| t >= 0.0 && t <= input.t_max;
        let mut found: [Option<Hit2>; 2] = [None, None];
        if sa == 0.0 && sb == 0.0 {
            // Collinear: the ends in order, or the origin if it lies on the segment.
            let (ta, tb) = (line.t_of(self.a), line.t_of(self.b));
            let (near, far) = (ta.min(tb), ta.max(tb));
            if far >= 0.0 {
                let first = near.max(0.0);
                if within(first) {
                    found[0] = Some(self.hit(input, first, true));
                }
                if far > first && within(far) {
                    found[1] = Some(self.hit(input, far, true));
                }
            }
        } else if sa == 0.0 || sb == 0.0 {
            let t = line.t_of(if sa == 0.0 { self.a } else { self.b });
            if within(t) {
                found[0] = Some(self.hit(input, t, false));
            }
        } else if (sa > 0.0) != (sb > 0.0) {
            let t = line.crossing(self.a, self.b, sa, sb);
            if within(t) {
                found[0] = Some(self.hit(input, t, false));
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
    use crate::Ray2;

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
