use super::{Real, Vec3};

/// A ray `origin + t * dir` for `t >= 0`. `dir` need not be unit length; every query reports
/// `t` in units of `dir`, so a ray transformed into a shape's object space keeps its `t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: Vec3,
    /// Which way it goes.
    pub dir: Vec3,
}

impl Ray {
    /// A ray from `origin` along `dir`.
    #[inline]
    pub fn new(origin: Vec3, dir: Vec3) -> Self {
        Self { origin, dir }
    }

    /// The point at parameter `t`.
    #[inline]
    pub fn at(&self, t: Real) -> Vec3 {
        self.origin + self.dir * t
    }
}
