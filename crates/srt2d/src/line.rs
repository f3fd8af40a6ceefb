//! The ray's line, with exact side and order tests and accurate crossing parameters: the
//! vocabulary shared by segments, polygons and boxes.

use crate::exact::{self, cross_value, diff};
use crate::Ray2;
use glam::DVec2;
use std::cmp::Ordering;

/// Unit roundoff, 2^-53.
const U: f64 = f64::EPSILON / 2.0;
/// Shewchuk's `ccwerrboundA` (see `exact`).
const CROSS_ERROR: f64 = (3.0 + 16.0 * U) * U;

/// The line through `origin` along `dir`, never rounded into a second point.
pub(crate) struct RayLine {
    origin: DVec2,
    dir: DVec2,
    /// The axis of `dir`'s larger component (never zero for a valid ray).
    axis: usize,
}

impl RayLine {
    pub fn new(ray: &Ray2) -> Self {
        Self {
            origin: ray.origin,
            dir: ray.dir,
            axis: if ray.dir.x.abs() >= ray.dir.y.abs() {
                0
            } else {
                1
            },
        }
    }

    /// Exact side of `p`: 1 left of the ray, -1 right, 0 on its line.
    #[inline]
    pub fn side(&self, p: DVec2) -> i8 {
        exact::side(self.dir, self.origin, p)
    }

    /// For `p` on the line: the exact sign of its `t` (1 ahead, 0 at the origin, -1 behind).
    #[inline]
    pub fn ahead(&self, p: DVec2) -> i8 {
        let k = self.axis;
        // The rounded difference has the sign of the exact one.
        let delta = p[k] - self.origin[k];
        let s = if delta > 0.0 {
            1
        } else if delta < 0.0 {
            -1
        } else {
            0
        };
        if self.dir[k] > 0.0 {
            s
        } else {
            -s
        }
    }

    /// For `p` and `q` on the line: how their `t` compare, exactly.
    #[inline]
    pub fn order(&self, p: DVec2, q: DVec2) -> Ordering {
        let k = self.axis;
        // partial_cmp: -0.0 and 0.0 are the same coordinate.
        let o = p[k].partial_cmp(&q[k]).unwrap_or(Ordering::Equal);
        if self.dir[k] > 0.0 {
            o
        } else {
            o.reverse()
        }
    }

    /// `t` of a point on the line: one division of an exact difference, within one unit of
    /// rounding, and `+0.0` at the origin.
    #[inline]
    pub fn t_on_line(&self, p: DVec2) -> f64 {
        let k = self.axis;
        (p[k] - self.origin[k]) / self.dir[k] + 0.0
    }

    /// Where the line crosses edge `a → b`, whose ends are strictly on opposite sides (`sb`
    /// the side of `b`): a quick estimate with a bound on its relative error, or `None` when
    /// the crossing is exactly behind the origin. `t = ((a - o) × (b - a)) / (d × (b - a))`;
    /// the denominator's sign is that of `sb`, exactly.
    #[inline]
    pub fn crossing_estimate(&self, a: DVec2, b: DVec2, sb: i8) -> Option<Estimate> {
        let (o, d) = (self.origin, self.dir);
        let (wx, wy) = (a.x - o.x, a.y - o.y);
        let (ex, ey) = (b.x - a.x, b.y - a.y);
        let (l, r) = (wx * ey, wy * ex);
        let num = l - r;
        let num_bound = CROSS_ERROR * (l.abs() + r.abs());
        if num_bound == 0.0 {
            // Both products exactly zero: the origin is on the edge.
            return Some(Estimate { t: 0.0, error: 0.0 });
        }
        let known = num.abs() > num_bound;
        if known && (num > 0.0) != (sb > 0) {
            return None;
        }
        let (l2, r2) = (d.x * ey, d.y * ex);
        let den = l2 - r2;
        let den_bound = CROSS_ERROR * (l2.abs() + r2.abs());
        let t = num / den;
        let error = if known && den.abs() > den_bound {
            (num_bound / num.abs() + den_bound / den.abs() + 2.0 * U) * t.abs()
        } else {
            f64::INFINITY
        };
        Some(Estimate { t, error })
    }

    /// The crossing's `t` (see [`RayLine::crossing_estimate`]) within two units of rounding,
    /// with its sign exact, or `None` when it is behind the origin.
    pub fn crossing(&self, a: DVec2, b: DVec2, sb: i8) -> Option<f64> {
        let (wh, wl) = diff(a, self.origin);
        let (eh, el) = diff(b, a);
        let num = cross_value(wh, wl, eh, el);
        if num == 0.0 {
            return Some(0.0);
        }
        if (num > 0.0) != (sb > 0) {
            return None;
        }
        let den = cross_value(self.dir, DVec2::ZERO, eh, el);
        Some(num / den)
    }
}

/// A quick crossing parameter: `|t - exact| <= error`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Estimate {
    pub t: f64,
    pub error: f64,
}

impl Estimate {
    /// The smallest `t` it allows, with a margin (`-∞` for an unbounded error).
    pub fn lower(&self) -> f64 {
        self.t - self.error * 2.0
    }
}
