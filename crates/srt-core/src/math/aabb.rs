use super::{gamma, Real, Vec3};

/// An axis-aligned bounding box. The empty box has `min = +inf`, `max = -inf`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// The smallest corner.
    pub min: Vec3,
    /// The largest corner.
    pub max: Vec3,
}

impl Default for Aabb {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl Aabb {
    /// The box that contains nothing; `union` with it is the identity.
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::splat(Real::INFINITY),
        max: Vec3::splat(Real::NEG_INFINITY),
    };

    /// The box spanned by two corners.
    #[inline]
    pub fn new(a: Vec3, b: Vec3) -> Self {
        Self {
            min: a.min(b),
            max: a.max(b),
        }
    }

    /// The smallest box holding all `points`.
    pub fn from_points(points: impl IntoIterator<Item = Vec3>) -> Self {
        points.into_iter().fold(Self::EMPTY, |b, p| b.include(p))
    }

    /// This box grown to hold `p`.
    #[inline]
    pub fn include(self, p: Vec3) -> Self {
        Self {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// The smallest box holding both.
    #[inline]
    pub fn union(self, o: Aabb) -> Self {
        Self {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// This box grown by a few units of rounding of its coordinates in every direction (and by
    /// at least the smallest positive number, so that no side has zero width): the BVH stores
    /// these, so that its slab test never loses a ray that touches a shape's bounds.
    #[inline]
    pub fn padded(self) -> Self {
        let pad = self.min.abs().max(self.max.abs()) * (8.0 * Real::EPSILON)
            + Vec3::splat(Real::MIN_POSITIVE);
        Self {
            min: self.min - pad,
            max: self.max + pad,
        }
    }

    /// True for the empty box.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.y > self.max.y || self.min.z > self.max.z
    }

    /// The centre.
    #[inline]
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// The size along each axis.
    #[inline]
    pub fn extent(&self) -> Vec3 {
        self.max - self.min
    }

    /// Half the surface area (what SAH compares); 0 for the empty box.
    #[inline]
    pub fn half_area(&self) -> Real {
        if self.is_empty() {
            return 0.0;
        }
        let e = self.extent();
        e.x * e.y + e.y * e.z + e.z * e.x
    }

    /// The axis (0, 1, 2) along which the box is longest.
    #[inline]
    pub fn longest_axis(&self) -> usize {
        let e = self.extent();
        if e.x >= e.y && e.x >= e.z {
            0
        } else if e.y >= e.z {
            1
        } else {
            2
        }
    }

    /// Slab test against a ray given by its origin and [`safe_recip`] of its direction.
    /// Returns the entry parameter when the ray meets the box within `[t_min, t_max]`.
    /// Conservative: the exit distance is widened by pbrt's `1 + 2 gamma(3)`, so a ray that
    /// touches the box is never lost to rounding. A zero direction component works: its
    /// reciprocal is huge but finite, so no `0 * inf` NaN arises, and the slab is all of the ray
    /// or none of it. The one case this loses is a ray lying exactly in a face plane and
    /// parallel to it; [`Aabb::padded`] boxes (as the BVH stores) cover it. With no NaN
    /// possible, the comparisons are plain `<`, single min/max instructions.
    #[inline]
    pub fn hit(&self, origin: Vec3, inv_dir: Vec3, t_min: Real, t_max: Real) -> Option<Real> {
        let t0 = (self.min - origin) * inv_dir;
        let t1 = (self.max - origin) * inv_dir;
        let lo = |a: Real, b: Real| if a < b { a } else { b };
        let hi = |a: Real, b: Real| if a > b { a } else { b };
        let enter = hi(
            hi(lo(t0.x, t1.x), lo(t0.y, t1.y)),
            hi(lo(t0.z, t1.z), t_min),
        );
        let exit = lo(lo(hi(t0.x, t1.x), hi(t0.y, t1.y)), hi(t0.z, t1.z)) * (1.0 + 2.0 * gamma(3));
        let exit = lo(exit, t_max);
        (enter <= exit).then_some(enter)
    }
}

/// The reciprocal of a direction with zero components replaced by the largest finite value of
/// their sign, for [`Aabb::hit`].
#[inline]
pub fn safe_recip(d: Vec3) -> Vec3 {
    let r = |v: Real| {
        if v == 0.0 {
            Real::MAX.copysign(v)
        } else {
            1.0 / v
        }
    };
    Vec3::new(r(d.x), r(d.y), r(d.z))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slab_hit_and_miss() {
        let b = Aabb::new(Vec3::splat(-1.0), Vec3::splat(1.0));
        let inv = safe_recip(Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(
            b.hit(Vec3::new(-3.0, 0.0, 0.0), inv, 0.0, Real::INFINITY),
            Some(2.0)
        );
        assert_eq!(
            b.hit(Vec3::new(-3.0, 2.0, 0.0), inv, 0.0, Real::INFINITY),
            None
        );
        assert_eq!(b.hit(Vec3::new(-3.0, 0.0, 0.0), inv, 0.0, 1.5), None);
        // Origin inside: the entry is clamped to t_min.
        assert_eq!(b.hit(Vec3::ZERO, inv, 0.0, Real::INFINITY), Some(0.0));
        // Grazing the face plane y = 1, parallel to it: the padded box (what the BVH stores)
        // counts it; a zero-width box padded has width.
        assert!(b
            .padded()
            .hit(Vec3::new(-3.0, 1.0, 0.0), inv, 0.0, Real::INFINITY)
            .is_some());
        let flat = Aabb::new(Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, 1.0)).padded();
        assert!(flat
            .hit(Vec3::new(-3.0, 0.0, 0.0), inv, 0.0, Real::INFINITY)
            .is_some());
        assert!(flat
            .hit(Vec3::new(-3.0, 1e-9, 0.0), inv, 0.0, Real::INFINITY)
            .is_none());
    }

    #[test]
    fn empty_box_and_area() {
        assert!(Aabb::EMPTY.is_empty());
        assert_eq!(Aabb::EMPTY.half_area(), 0.0);
        let b = Aabb::from_points([Vec3::ZERO, Vec3::new(1.0, 2.0, 3.0)]);
        assert_eq!(b.half_area(), 2.0 + 6.0 + 3.0);
        assert_eq!(b.longest_axis(), 2);
    }
}
