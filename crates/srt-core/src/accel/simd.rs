//! The box test of a 4-wide node: the one module of srt-core with `unsafe` (SIMD loads and
//! stores through `std::arch`). [`hit4`] uses SSE2 on x86_64 (part of that architecture's
//! baseline, so always present: no detection is needed) and [`hit4_scalar`] elsewhere.
//! Every path computes exactly what [`Aabb::hit`](crate::math::Aabb::hit) computes for each
//! child, operation for operation (the SIMD `min`/`max` are `a < b ? a : b` and
//! `a > b ? a : b`, as the scalar code writes them), so they agree bit for bit; a test checks
//! it on random boxes and rays.

// Loops over child slots index several parallel arrays (boxes, links, counts) at once.
#![allow(clippy::needless_range_loop)]

use super::bvh::{BoxRay, Node, WIDTH};
use crate::math::{gamma, Real};

/// The scalar test of the four child boxes of `n`: bit `s` of the mask is set when the ray
/// meets child `s`'s box within `[t_min, t_max]`, and `enter[s]` is then its entry parameter.
/// Unused slots may report anything; the caller masks them.
#[cfg(any(test, not(target_arch = "x86_64")))]
#[inline]
pub(crate) fn hit4_scalar(n: &Node, r: &BoxRay, t_min: Real, t_max: Real) -> (u32, [Real; WIDTH]) {
    let lo = |a: Real, b: Real| if a < b { a } else { b };
    let hi = |a: Real, b: Real| if a > b { a } else { b };
    let widen = 1.0 + 2.0 * gamma(3);
    let mut mask = 0;
    let mut enter = [0.0; WIDTH];
    for s in 0..WIDTH {
        let mut near = [0.0; 3];
        let mut far = [0.0; 3];
        for axis in 0..3 {
            let t0 = (n.lo[axis][s] as Real - r.origin[axis]) * r.inv[axis];
            let t1 = (n.hi[axis][s] as Real - r.origin[axis]) * r.inv[axis];
            near[axis] = lo(t0, t1);
            far[axis] = hi(t0, t1);
        }
        let e = hi(hi(near[0], near[1]), hi(near[2], t_min));
        let x = lo(lo(far[0], far[1]), far[2]) * widen;
        let x = lo(x, t_max);
        mask |= u32::from(e <= x) << s;
        enter[s] = e;
    }
    (mask, enter)
}

/// [`hit4_scalar`], four children at a time with SSE (`single` build: four f32 lanes).
#[cfg(all(target_arch = "x86_64", feature = "single"))]
#[inline]
pub(crate) fn hit4(n: &Node, r: &BoxRay, t_min: Real, t_max: Real) -> (u32, [Real; WIDTH]) {
    use std::arch::x86_64::*;
    let widen = 1.0 + 2.0 * gamma(3);
    let mut enter = [0.0 as f32; WIDTH];
    // SAFETY: SSE is in the x86_64 baseline, so every intrinsic here is available on any
    // x86_64 CPU. The loads read four f32 from `[f32; 4]` arrays and the store writes four
    // f32 into `enter`, a `[f32; 4]`; the unaligned forms need no alignment.
    let mask = unsafe {
        let mut near = [_mm_setzero_ps(); 3];
        let mut far = [_mm_setzero_ps(); 3];
        for axis in 0..3 {
            let o = _mm_set1_ps(r.origin[axis]);
            let inv = _mm_set1_ps(r.inv[axis]);
            let t0 = _mm_mul_ps(_mm_sub_ps(_mm_loadu_ps(n.lo[axis].as_ptr()), o), inv);
            let t1 = _mm_mul_ps(_mm_sub_ps(_mm_loadu_ps(n.hi[axis].as_ptr()), o), inv);
            near[axis] = _mm_min_ps(t0, t1);
            far[axis] = _mm_max_ps(t0, t1);
        }
        let e = _mm_max_ps(
            _mm_max_ps(near[0], near[1]),
            _mm_max_ps(near[2], _mm_set1_ps(t_min)),
        );
        let x = _mm_mul_ps(
            _mm_min_ps(_mm_min_ps(far[0], far[1]), far[2]),
            _mm_set1_ps(widen),
        );
        let x = _mm_min_ps(x, _mm_set1_ps(t_max));
        _mm_storeu_ps(enter.as_mut_ptr(), e);
        _mm_movemask_ps(_mm_cmple_ps(e, x)) as u32
    };
    (mask, enter)
}

/// [`hit4_scalar`] with SSE2, two children per register (f64 build).
#[cfg(all(target_arch = "x86_64", not(feature = "single")))]
#[inline]
pub(crate) fn hit4(n: &Node, r: &BoxRay, t_min: Real, t_max: Real) -> (u32, [Real; WIDTH]) {
    use std::arch::x86_64::*;
    let widen = 1.0 + 2.0 * gamma(3);
    let mut enter = [0.0 as f64; WIDTH];
    // SAFETY: SSE2 is in the x86_64 baseline, so every intrinsic here is available on any
    // x86_64 CPU. The loads read four f32 from `[f32; 4]` arrays; each store writes two f64
    // into `enter[2 * half..]`, inside the `[f64; 4]`; the unaligned forms need no alignment.
    let mask = unsafe {
        let mut mask = 0;
        for half in 0..2 {
            let mut near = [_mm_setzero_pd(); 3];
            let mut far = [_mm_setzero_pd(); 3];
            for axis in 0..3 {
                let widen_f32 = |v: __m128| {
                    if half == 0 {
                        _mm_cvtps_pd(v)
                    } else {
                        _mm_cvtps_pd(_mm_movehl_ps(v, v))
                    }
                };
                let o = _mm_set1_pd(r.origin[axis]);
                let inv = _mm_set1_pd(r.inv[axis]);
                let lo = widen_f32(_mm_loadu_ps(n.lo[axis].as_ptr()));
                let hi = widen_f32(_mm_loadu_ps(n.hi[axis].as_ptr()));
                let t0 = _mm_mul_pd(_mm_sub_pd(lo, o), inv);
                let t1 = _mm_mul_pd(_mm_sub_pd(hi, o), inv);
                near[axis] = _mm_min_pd(t0, t1);
                far[axis] = _mm_max_pd(t0, t1);
            }
            let e = _mm_max_pd(
                _mm_max_pd(near[0], near[1]),
                _mm_max_pd(near[2], _mm_set1_pd(t_min)),
            );
            let x = _mm_mul_pd(
                _mm_min_pd(_mm_min_pd(far[0], far[1]), far[2]),
                _mm_set1_pd(widen),
            );
            let x = _mm_min_pd(x, _mm_set1_pd(t_max));
            _mm_storeu_pd(enter.as_mut_ptr().add(2 * half), e);
            mask |= (_mm_movemask_pd(_mm_cmple_pd(e, x)) as u32) << (2 * half);
        }
        mask
    };
    (mask, enter)
}

/// [`hit4_scalar`] where there is no SIMD path.
#[cfg(not(target_arch = "x86_64"))]
#[inline]
pub(crate) fn hit4(n: &Node, r: &BoxRay, t_min: Real, t_max: Real) -> (u32, [Real; WIDTH]) {
    hit4_scalar(n, r, t_min, t_max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::Bvh;
    use crate::math::{Aabb, Vec3};

    /// A small deterministic generator (xorshift), so the test needs no dependency.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> Real {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as Real / (1u64 << 53) as Real
        }
    }

    #[test]
    fn simd_and_scalar_box_tests_agree_bit_for_bit() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let boxes: Vec<Aabb> = (0..4000)
            .map(|_| {
                let c = Vec3::new(rng.next(), rng.next(), rng.next()) * 20.0 - 10.0;
                let h = Vec3::new(rng.next(), rng.next(), rng.next());
                Aabb::new(c - h, c + h)
            })
            .collect();
        let bvh = Bvh::build(&boxes);
        let mut checked = 0;
        for k in 0..400 {
            let o = Vec3::new(rng.next(), rng.next(), rng.next()) * 30.0 - 15.0;
            let mut d = Vec3::new(rng.next(), rng.next(), rng.next()) * 2.0 - 1.0;
            // Axis-parallel rays too (a zero component's reciprocal is huge).
            if k % 5 == 0 {
                d.y = 0.0;
            }
            let ray = BoxRay {
                origin: o.to_array(),
                inv: crate::math::safe_recip(d).to_array(),
            };
            let t_max = if k % 3 == 0 { Real::INFINITY } else { 12.0 };
            for n in bvh.nodes() {
                let (m1, e1) = hit4(n, &ray, 0.0, t_max);
                let (m2, e2) = hit4_scalar(n, &ray, 0.0, t_max);
                assert_eq!(m1, m2);
                for s in 0..WIDTH {
                    if m1 & (1 << s) != 0 {
                        assert_eq!(e1[s].to_bits(), e2[s].to_bits());
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 1000, "{checked} hits compared");
    }
}
