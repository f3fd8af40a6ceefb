//! Exact arithmetic on `f64`: error-free transformations (Knuth's two-sum, Dekker's
//! two-product), nonoverlapping expansions (Shewchuk, "Adaptive Precision Floating-Point
//! Arithmetic and Fast Robust Geometric Predicates", 1997), and the filtered predicates built
//! on them: a cheap floating-point evaluation with a proven error bound, and the exact
//! expansion only when the bound cannot decide.
//!
//! The transformations are exact as long as no intermediate overflows or underflows, which
//! the crate's coordinate range ([`crate::MIN_MAGNITUDE`] ..= [`crate::MAX_MAGNITUDE`], or
//! zero) guarantees: every coordinate there is a multiple of 2^-452 below 2^501, so products
//! of two differences stay above 2^-904 and below 2^1004.

use crate::big::Big;
use glam::DVec2;
use std::cmp::Ordering;

/// The unit roundoff, 2^-53.
const U: f64 = f64::EPSILON / 2.0;
/// Dekker's splitter, 2^27 + 1.
const SPLITTER: f64 = 134_217_729.0;
/// Shewchuk's `ccwerrboundA`: the error of `ux * vy - uy * vx` evaluated in floating point,
/// with `u` and `v` themselves rounded differences, is below this times `|ux vy| + |uy vx|`.
const CROSS_ERROR: f64 = (3.0 + 16.0 * U) * U;

/// `a + b` as `(s, e)` with `s + e == a + b` exactly.
#[inline]
pub(crate) fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bv = s - a;
    let av = s - bv;
    (s, (a - av) + (b - bv))
}

/// `a - b` as `(s, e)` with `s + e == a - b` exactly.
#[inline]
pub(crate) fn two_diff(a: f64, b: f64) -> (f64, f64) {
    let s = a - b;
    let bv = a - s;
    let av = s + bv;
    (s, (a - av) + (bv - b))
}

/// `a` as `hi + lo`, each with at most 26 significant bits.
#[inline]
fn split(a: f64) -> (f64, f64) {
    let c = SPLITTER * a;
    let big = c - a;
    let hi = c - big;
    (hi, a - hi)
}

/// `a * b` as `(p, e)` with `p + e == a * b` exactly.
#[inline]
pub(crate) fn two_product(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    let err = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
    (p, err)
}

/// The exact difference `a - b` of two points as `(hi, lo)`, `hi` the rounded difference.
#[inline]
pub(crate) fn diff(a: DVec2, b: DVec2) -> (DVec2, DVec2) {
    let (xh, xl) = two_diff(a.x, b.x);
    let (yh, yl) = two_diff(a.y, b.y);
    (DVec2::new(xh, yh), DVec2::new(xl, yl))
}

/// A nonoverlapping expansion: an exact sum of components of increasing magnitude, none zero.
#[derive(Clone, Copy)]
struct Expansion {
    c: [f64; 16],
    n: usize,
}

impl Expansion {
    fn new() -> Self {
        Self { c: [0.0; 16], n: 0 }
    }

    /// Adds `b` exactly (Shewchuk's Grow-Expansion with zero elimination).
    fn add(&mut self, b: f64) {
        if b == 0.0 {
            return;
        }
        let mut q = b;
        let mut k = 0;
        for i in 0..self.n {
            let (s, e) = two_sum(q, self.c[i]);
            q = s;
            if e != 0.0 {
                self.c[k] = e;
                k += 1;
            }
        }
        if q != 0.0 {
            self.c[k] = q;
            k += 1;
        }
        self.n = k;
    }

    /// Adds the exact product `a * b`.
    fn add_product(&mut self, a: f64, b: f64) {
        if a != 0.0 && b != 0.0 {
            let (p, e) = two_product(a, b);
            self.add(e);
            self.add(p);
        }
    }

    /// The exact sign: that of the largest component.
    fn sign(&self) -> i8 {
        match self.n {
            0 => 0,
            n if self.c[n - 1] > 0.0 => 1,
            _ => -1,
        }
    }

    /// The value, rounded (summed from the smallest component up): its sign is exact and its
    /// relative error a few units of rounding.
    fn estimate(&self) -> f64 {
        self.c[..self.n].iter().fold(0.0, |s, &c| s + c)
    }
}

/// The exact `u × v` for `u = uh + ul`, `v = vh + vl` (each an exact difference).
fn cross_expansion(uh: DVec2, ul: DVec2, vh: DVec2, vl: DVec2) -> Expansion {
    let mut e = Expansion::new();
    for (a, b) in [(uh.x, vh.y), (uh.x, vl.y), (ul.x, vh.y), (ul.x, vl.y)] {
        e.add_product(a, b);
    }
    for (a, b) in [(uh.y, vh.x), (uh.y, vl.x), (ul.y, vh.x), (ul.y, vl.x)] {
        e.add_product(-a, b);
    }
    e
}

/// The exact sign of `u × v`, `u` and `v` the rounded values of exact quantities that
/// `exact` gives as an expansion: Shewchuk's first-stage filter, then the expansion.
#[inline]
fn cross_sign(u: DVec2, v: DVec2, exact: impl FnOnce() -> Expansion) -> i8 {
    let l = u.x * v.y;
    let r = u.y * v.x;
    let det = l - r;
    let bound = CROSS_ERROR * (l.abs() + r.abs());
    if det > bound {
        1
    } else if -det > bound {
        -1
    } else if bound == 0.0 {
        // Both products are exactly zero (no underflow in range), so is the determinant.
        0
    } else {
        exact().sign()
    }
}

/// The exact sign of `d × (p - o)`: positive when `p` is left of the line through `o` along
/// `d`. Nothing is rounded into the line: not `o + d`, which may equal `o`.
#[inline]
pub(crate) fn side(d: DVec2, o: DVec2, p: DVec2) -> i8 {
    cross_sign(d, p - o, || {
        let (wh, wl) = diff(p, o);
        cross_expansion(d, DVec2::ZERO, wh, wl)
    })
}

/// The exact sign of `(b - a) × (p - a)`: positive when `a`, `b`, `p` turn counter-clockwise.
#[inline]
pub(crate) fn orient(a: DVec2, b: DVec2, p: DVec2) -> i8 {
    cross_sign(b - a, p - a, || {
        let (uh, ul) = diff(b, a);
        let (vh, vl) = diff(p, a);
        cross_expansion(uh, ul, vh, vl)
    })
}

/// `u × v` for `u = uh + ul`, `v = vh + vl` (exact differences), with the exact sign and a
/// relative error below 2^-52: double-double evaluation, checked against its error bound, and
/// the exact expansion when the bound is not met (cancellation of more than ~45 bits).
pub(crate) fn cross_value(uh: DVec2, ul: DVec2, vh: DVec2, vl: DVec2) -> f64 {
    let (p, pe) = two_product(uh.x, vh.y);
    let (q, qe) = two_product(uh.y, vh.x);
    let (s, se) = two_diff(p, q);
    let mixed = (uh.x * vl.y + ul.x * vh.y) - (uh.y * vl.x + ul.y * vh.x);
    let low = ul.x * vl.y - ul.y * vl.x;
    let value = s + (((pe - qe) + se) + (mixed + low));
    // Every term of the correction is below 3u(|p| + |q|) and it takes 8 roundings: its error
    // is below 32 u² (|p| + |q|). Accepting only |value| ≥ 128 u (|p| + |q|) keeps that below
    // u/4 of the value, so the total error (with the last rounding) stays below 1.25 u.
    let sum = p.abs() + q.abs();
    if value.abs() >= 128.0 * U * sum && value != 0.0 {
        value
    } else if sum == 0.0 && ul == DVec2::ZERO && vl == DVec2::ZERO {
        0.0
    } else {
        cross_expansion(uh, ul, vh, vl).estimate()
    }
}

/// How squarely two edges face a direction, compared exactly: `|d × e1| / |e1|` against
/// `|d × e2| / |e2|` for `e1 = b1 - a1`, `e2 = b2 - a2` (the magnitudes of `normal · d` for
/// their unit normals). Floating point with a margin well above its error (a few units of
/// rounding) decides almost always; near a tie the squares, a polynomial of degree six, are
/// compared in big integers.
pub(crate) fn compare_facing(d: DVec2, a1: DVec2, b1: DVec2, a2: DVec2, b2: DVec2) -> Ordering {
    const MARGIN: f64 = 1.0 + 1.0 / (1u64 << 45) as f64;
    let (e1h, e1l) = diff(b1, a1);
    let (e2h, e2l) = diff(b2, a2);
    let f1 = cross_value(d, DVec2::ZERO, e1h, e1l).abs() / e1h.length();
    let f2 = cross_value(d, DVec2::ZERO, e2h, e2l).abs() / e2h.length();
    if f1 > f2 * MARGIN {
        return Ordering::Greater;
    }
    if f2 > f1 * MARGIN {
        return Ordering::Less;
    }
    let big = |p: DVec2| (Big::from_f64(p.x), Big::from_f64(p.y));
    let (dx, dy) = big(d);
    let edge = |a: DVec2, b: DVec2| {
        let ((ax, ay), (bx, by)) = (big(a), big(b));
        (bx.sub(&ax), by.sub(&ay))
    };
    let ((x1, y1), (x2, y2)) = (edge(a1, b1), edge(a2, b2));
    let c1 = dx.mul(&y1).sub(&dy.mul(&x1));
    let c2 = dx.mul(&y2).sub(&dy.mul(&x2));
    let l1 = x1.mul(&x1).add(&y1.mul(&y1));
    let l2 = x2.mul(&x2).add(&y2.mul(&y2));
    c1.mul(&c1).mul(&l2).cmp_abs(&c2.mul(&c2).mul(&l1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    #[test]
    fn error_free_transformations_are_exact() {
        let (s, e) = two_sum(1.0, 1e-20);
        assert_eq!((s, e), (1.0, 1e-20));
        let (d, e) = two_diff(1.0, 1e-20);
        assert_eq!((d, e), (1.0, -1e-20));
        let a = 1.0 + f64::EPSILON;
        let (p, e) = two_product(a, a);
        // (1 + 2^-52)^2 = 1 + 2^-51 + 2^-104.
        assert_eq!(
            (p, e),
            (1.0 + 2.0 * f64::EPSILON, f64::EPSILON * f64::EPSILON)
        );
    }

    #[test]
    fn side_is_exact_where_the_rounded_point_is_not() {
        // origin + dir == origin in f64, yet the direction is not zero: points off the line
        // are off it.
        let o = v(4911.5739278793335, 7323.0);
        let d = v(2f64.powi(-41), -0.0);
        assert_eq!(side(d, o, v(4927.0, 7311.0)), -1);
        assert_eq!(side(d, o, v(4927.0, 7323.0)), 0);
        assert_eq!(side(d, o, v(1.0, 7323.0 + 7323.0 * f64::EPSILON)), 1);
        // A point exactly on the line through a full-mantissa origin.
        let o = v(8142.480096747365, 7663.278231112049);
        let d = v(42.564987906579404, 104.21522111099387);
        assert_eq!(side(d, o, v(8483.0, 8497.0)), 0);
        assert_eq!(side(d, o, v(8483.0, 8497.0 + 8497.0 * f64::EPSILON)), 1);
        assert_eq!(side(d, o, v(8483.0, 8497.0 - 8497.0 * f64::EPSILON)), -1);
    }

    #[test]
    fn orient_detects_exact_collinearity() {
        assert_eq!(orient(v(0.0, 0.0), v(1.0, 1.0), v(3.0, 3.0)), 0);
        assert_eq!(
            orient(v(0.0, 0.0), v(1.0, 1.0), v(3.0, 3.0 + 4.0 * f64::EPSILON)),
            1
        );
        assert_eq!(orient(v(12.0, 12.0), v(24.0, 24.0), v(0.5, 0.5)), 0);
        assert_eq!(orient(v(0.0, 0.0), v(1.0, 0.0), v(0.5, -1e-300)), -1);
    }

    #[test]
    fn facing_comparison_is_exact_at_and_near_ties() {
        let d = v(1.0, 1.0);
        let o = DVec2::ZERO;
        // The two edges of a square's corner face a diagonal equally.
        assert_eq!(
            compare_facing(d, o, v(0.0, 1.0), o, v(1.0, 0.0)),
            Ordering::Equal
        );
        assert_eq!(
            compare_facing(d, o, v(0.0, 1.0), o, v(2.0, 0.0)),
            Ordering::Equal
        );
        // Tilted by far less than the float margin: still decided.
        // |d × e| = 1 + 2^-60 against 1, with |e| equal to within 2^-121.
        let tilt = v(1.0, -(2f64.powi(-60)));
        assert_eq!(compare_facing(d, o, v(0.0, 1.0), o, tilt), Ordering::Less);
        assert_eq!(
            compare_facing(d, o, tilt, o, v(0.0, 1.0)),
            Ordering::Greater
        );
        assert_eq!(
            compare_facing(v(1.0, 3.0), o, v(0.0, 1.0), o, v(1.0, 0.0)),
            Ordering::Less
        );
    }

    #[test]
    fn cross_value_is_accurate_under_cancellation() {
        // u = (1, 1 + ε), v = (1 + 2ε, 1): u × v = 1 − (1 + ε)(1 + 2ε) = −(3ε + 2ε²), all but
        // the last bits cancel.
        let e = f64::EPSILON;
        let (uh, ul) = diff(v(3.0, 1.0 + e), v(2.0, 0.0));
        let (vh, vl) = diff(v(1.0 + 2.0 * e, 2.0), v(0.0, 1.0));
        let exact = -(3.0 * e + 2.0 * e * e);
        assert_eq!(cross_value(uh, ul, vh, vl), exact);
        // The lo parts carry the whole answer: (2^60 + 1) − 2^60 as differences.
        let big = 2f64.powi(60);
        let (uh, ul) = diff(v(1.0, 0.0), v(0.0, -big));
        assert_eq!((uh.y, ul.y), (big, 0.0));
        let (uh, ul) = diff(v(1.0, 1.0), v(0.0, -big));
        assert_eq!((uh.y, ul.y), (big, 1.0));
        // (1, 2^60 + 1) × (1, 2^60) = 2^60 − 2^60 − 1 = −1.
        let (vh, vl) = (v(1.0, big), DVec2::ZERO);
        assert_eq!(cross_value(uh, ul, vh, vl), -1.0);
        assert_eq!(
            cross_value(v(2.0, 4.0), DVec2::ZERO, v(1.0, 2.0), DVec2::ZERO),
            0.0
        );
    }
}
