use crate::ring::{cast_ring, Ring};
use crate::{in_range2, CastInput, Hit2, ShapeError};
use glam::DVec2;

/// An axis-aligned box, traced as the counter-clockwise polygon of its corners, so it follows
/// the polygon rules exactly (touching counts, a ray along a face enters through the adjacent
/// face). Edges: 0 bottom, 1 right, 2 top, 3 left.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    min: DVec2,
    max: DVec2,
}

const NORMALS: [DVec2; 4] = [
    DVec2::new(0.0, -1.0),
    DVec2::new(1.0, 0.0),
    DVec2::new(0.0, 1.0),
    DVec2::new(-1.0, 0.0),
];

impl Aabb {
    /// The box between two corners.
    ///
    /// # Errors
    ///
    /// Checked in this order:
    /// - [`ShapeError::NotFinite`] when a coordinate of `min` or `max` is not finite;
    /// - [`ShapeError::OutOfRange`] when one is outside the supported range
    ///   ([`crate::in_range`]);
    /// - [`ShapeError::ZeroArea`] unless `max.x > min.x` and `max.y > min.y`.
    pub fn new(min: DVec2, max: DVec2) -> Result<Self, ShapeError> {
        if !min.is_finite() || !max.is_finite() {
            return Err(ShapeError::NotFinite);
        }
        if !in_range2(min) || !in_range2(max) {
            return Err(ShapeError::OutOfRange);
        }
        if !(max.x > min.x && max.y > min.y) {
            return Err(ShapeError::ZeroArea);
        }
        Ok(Self { min, max })
    }

    /// The smallest corner.
    pub fn min(&self) -> DVec2 {
        self.min
    }

    /// The largest corner.
    pub fn max(&self) -> DVec2 {
        self.max
    }

    fn corners(&self) -> [DVec2; 4] {
        [
            self.min,
            DVec2::new(self.max.x, self.min.y),
            self.max,
            DVec2::new(self.min.x, self.max.y),
        ]
    }

    /// [`RayCast2::cast_input`] for a usable input (the `World` checks the ray once).
    pub(crate) fn cast_usable(
        &self,
        input: &CastInput,
        crossings: Option<&mut Vec<Hit2>>,
    ) -> Option<Hit2> {
        let ring = Ring {
            vertices: &self.corners(),
            normals: &NORMALS,
            turns: &[1; 4],
            counter_clockwise: true,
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

    #[test]
    fn faces_and_inside() {
        let b = Aabb::new(v(0.0, 0.0), v(2.0, 1.0)).unwrap();
        let hit = b.cast(&Ray2::new(v(1.0, 3.0), v(0.0, -1.0))).unwrap();
        assert_eq!((hit.t, hit.normal, hit.edge), (2.0, v(0.0, 1.0), Some(2)));
        let out = b
            .cast_input(
                &CastInput::new(Ray2::new(v(1.0, 0.5), v(1.0, 0.0))).with_inside(Inside::Hollow),
                None,
            )
            .unwrap();
        assert_eq!((out.t, out.normal, out.edge), (1.0, v(-1.0, 0.0), Some(1)));
        // Along the top face from the left: enters through the left face.
        let along = b.cast(&Ray2::new(v(-1.0, 1.0), v(1.0, 0.0))).unwrap();
        assert_eq!(
            (along.t, along.normal, along.edge),
            (1.0, v(-1.0, 0.0), Some(3))
        );
        assert_eq!(
            Aabb::new(v(0.0, 0.0), v(0.0, 1.0)),
            Err(ShapeError::ZeroArea)
        );
    }
}
