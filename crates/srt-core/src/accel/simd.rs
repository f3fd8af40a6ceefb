//! The box test of a 4-wide node and the traversal stack: the one module of srt-core with
//! `unsafe` (SIMD loads and stores through `std::arch`, and a stack whose free slots are left
//! uninitialised, [`Stack`]). [`hit4`] tests the four child boxes at once in `f32` with SSE
//! on x86_64 (part of that architecture's baseline, so always present: no detection is
//! needed) and with [`hit4_scalar`] elsewhere. Both compute the same operations in the same
//! order (the SIMD `min`/`max` are `a < b ? a : b` and `a > b ? a : b`, as the scalar code
//! writes them), so they agree bit for bit; a test checks it on random boxes and rays.
//!
//! # Why `f32` never loses a hit
//!
//! The boxes are `f32`, rounded outward; the ray is `Real` (f64 by default). The test is
//! made conservative, never exact: a ray that meets a box in exact arithmetic (so every ray
//! that hits a primitive inside it) is always reported, and a few that graze it are too.
//! [`BoxRay::new`](super::bvh::BoxRay) prepares, per axis, the slab plane the ray enters by
//! (the lower one for a positive direction, the upper one for a negative one) and the
//! origin rounded to `f32` *toward* that plane for the entry and *away* from the exit plane
//! for the exit, so that `plane − origin` is exactly no larger (entry) or no smaller (exit)
//! in the direction's sense than with the `Real` origin: rounding the origin moves the
//! interval outward, never in, however close the origin lies to a plane (a secondary ray
//! starts on a surface, so this is the common case). What is left is the relative error of
//! three roundings per slab parameter (the subtraction, the product and the reciprocal's
//! conversion to `f32`). The exit is widened by [`WIDEN`] (an upper bound, as in pbrt's
//! robust slab test, Ize 2013) and the entry moved toward −∞ by as much (`e − |e|·SLACK`, a
//! lower bound), so the entry is never later than the exact one: a child whose box starts
//! just before the nearest hit so far is still visited, and the entries can prune and order
//! the walk. The limits are rounded outward too: `t_min` down, `t_max` up. Reciprocals
//! beyond `f32::MAX` (a direction component of 0, or below 3·10⁻³⁹) are clamped to it, so
//! that `0 · inv` is 0 and never NaN. A ray parallel to a slab and outside it gets an exit
//! below zero there (a miss), or an entry that is huge (a miss unless `t_max` is larger: a
//! harmless extra visit) or +∞, whose lower bound is NaN, which `max(t_min, NaN)` keeps and
//! `NaN <= x` rejects: a miss, as in exact arithmetic.

// Loops over child slots index several parallel arrays (boxes, links, counts) at once.
#![allow(clippy::needless_range_loop)]

use super::bvh::{BoxRay, Node, WIDTH};
use std::mem::MaybeUninit;

/// A stack of at most `N` entries that is not zeroed when made: a traversal makes one per
/// ray, and filling a few kilobytes with zeros cost more than walking a small tree. Pushing
/// onto a full stack panics (an index out of bounds), as an array would; the walks size it
/// for the deepest tree the build makes.
pub(crate) struct Stack<T: Copy, const N: usize> {
    items: [MaybeUninit<T>; N],
    len: usize,
}

impl<T: Copy, const N: usize> Stack<T, N> {
    /// An empty stack.
    #[inline(always)]
    pub(crate) fn new() -> Self {
        Self {
            items: [const { MaybeUninit::uninit() }; N],
            len: 0,
        }
    }

    /// Puts `item` on top.
    #[inline(always)]
    pub(crate) fn push(&mut self, item: T) {
        self.items[self.len].write(item);
        self.len += 1;
    }

    /// Takes the top item off, if any.
    #[inline(always)]
    pub(crate) fn pop(&mut self) -> Option<T> {
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        // SAFETY: every slot below `len` was written by `push` before `len` passed it, and
        // `T: Copy`, so reading it out leaves nothing to drop or double-free.
        Some(unsafe { self.items[self.len].assume_init() })
    }
}

/// The factor an exit parameter is widened by: `1 + 2·γ(5)` in `f32` (with γ(n) the bound
/// `n·u / (1 − n·u)` on `n` roundings, `u = 2⁻²⁴`), rounded up. Three roundings per slab
/// parameter and one in this product would need `1 + 2·γ(4)`; the fifth is margin.
pub(crate) const WIDEN: f32 = {
    let e = f32::EPSILON as f64 * 0.5 * 5.0;
    let w = 1.0 + 2.0 * (e / (1.0 - e));
    let f = w as f32;
    if (f as f64) < w {
        f.next_up()
    } else {
        f
    }
};

// A few ulps above one, as the bound says.
const _: () = assert!(WIDEN > 1.0 && WIDEN < 1.0 + 16.0 * f32::EPSILON);

/// `WIDEN − 1`: the relative amount an entry parameter is moved toward −∞ by. Three
/// roundings of the slab parameter and two in `e − |e|·SLACK` need under `2·γ(4)`.
const SLACK: f32 = WIDEN - 1.0;

/// The scalar test of the four child boxes of `n`: bit `s` of the mask is set when the ray
/// meets child `s`'s box within `[t_min, t_max]` (already rounded outward to `f32`), and
/// `enter[s]` is then a lower bound of its exact entry parameter (and at least `t_min`). An
/// unused slot (a box at +∞) is never reported.
#[cfg(any(test, not(target_arch = "x86_64")))]
#[inline]
pub(crate) fn hit4_scalar(n: &Node, r: &BoxRay, t_min: f32, t_max: f32) -> (u32, [f32; WIDTH]) {
    let lo = |a: f32, b: f32| if a < b { a } else { b };
    let hi = |a: f32, b: f32| if a > b { a } else { b };
    let mut mask = 0;
    let mut enter = [0.0; WIDTH];
    for s in 0..WIDTH {
        let mut near = [0.0; 3];
        let mut far = [0.0; 3];
        for axis in 0..3 {
            let side = r.near_side[axis];
            near[axis] = (n.corner[side][axis][s] - r.o_near[axis]) * r.inv[axis];
            far[axis] = (n.corner[1 - side][axis][s] - r.o_far[axis]) * r.inv[axis];
        }
        let e = hi(hi(near[0], near[1]), near[2]);
        let e = hi(t_min, e - e.abs() * SLACK);
        let x = lo(lo(far[0], far[1]), far[2]) * WIDEN;
        let x = lo(x, t_max);
        mask |= u32::from(e <= x) << s;
        enter[s] = e;
    }
    (mask, enter)
}

/// [`hit4_scalar`], four children at a time with SSE.
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn hit4(n: &Node, r: &BoxRay, t_min: f32, t_max: f32) -> (u32, [f32; WIDTH]) {
    use std::arch::x86_64::*;
    let mut enter = [0.0f32; WIDTH];
    // SAFETY: SSE is in the x86_64 baseline, so every intrinsic here is available on any
    // x86_64 CPU. Each load reads four f32 from a `[f32; 4]` of the node (`side` and
    // `1 - side` are 0 or 1, `axis` below 3, so the indexing is checked and in bounds), and
    // the store writes four f32 into `enter`, a `[f32; 4]`; the unaligned forms need no
    // alignment.
    let mask = unsafe {
        let mut near = [_mm_setzero_ps(); 3];
        let mut far = [_mm_setzero_ps(); 3];
        for axis in 0..3 {
            let side = r.near_side[axis];
            let inv = _mm_set1_ps(r.inv[axis]);
            let entry_plane = _mm_loadu_ps(n.corner[side][axis].as_ptr());
            let exit_plane = _mm_loadu_ps(n.corner[1 - side][axis].as_ptr());
            near[axis] = _mm_mul_ps(_mm_sub_ps(entry_plane, _mm_set1_ps(r.o_near[axis])), inv);
            far[axis] = _mm_mul_ps(_mm_sub_ps(exit_plane, _mm_set1_ps(r.o_far[axis])), inv);
        }
        let e = _mm_max_ps(_mm_max_ps(near[0], near[1]), near[2]);
        let magnitude = _mm_andnot_ps(_mm_set1_ps(-0.0), e);
        let e = _mm_sub_ps(e, _mm_mul_ps(magnitude, _mm_set1_ps(SLACK)));
        let e = _mm_max_ps(_mm_set1_ps(t_min), e);
        let x = _mm_mul_ps(
            _mm_min_ps(_mm_min_ps(far[0], far[1]), far[2]),
            _mm_set1_ps(WIDEN),
        );
        let x = _mm_min_ps(x, _mm_set1_ps(t_max));
        _mm_storeu_ps(enter.as_mut_ptr(), e);
        _mm_movemask_ps(_mm_cmple_ps(e, x)) as u32
    };
    (mask, enter)
}

/// [`hit4_scalar`] where there is no SIMD path.
#[cfg(not(target_arch = "x86_64"))]
#[inline]
pub(crate) fn hit4(n: &Node, r: &BoxRay, t_min: f32, t_max: f32) -> (u32, [f32; WIDTH]) {
    hit4_scalar(n, r, t_min, t_max)
}

#[cfg(test)]
mod tests {
    use super::super::bvh::{above, below};
    use super::*;
    use crate::accel::Bvh;
    use crate::math::{safe_recip, Aabb, Ray, Real, Vec3};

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

    fn random_boxes(rng: &mut Rng, n: usize) -> Vec<Aabb> {
        (0..n)
            .map(|_| {
                let c = Vec3::new(rng.next(), rng.next(), rng.next()) * 20.0 - 10.0;
                let h = Vec3::new(rng.next(), rng.next(), rng.next());
                Aabb::new(c - h, c + h)
            })
            .collect()
    }

    #[test]
    fn simd_and_scalar_box_tests_agree_bit_for_bit() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let bvh = Bvh::build(&random_boxes(&mut rng, 4000));
        let mut checked = 0;
        for k in 0..400 {
            let o = Vec3::new(rng.next(), rng.next(), rng.next()) * 30.0 - 15.0;
            let mut d = Vec3::new(rng.next(), rng.next(), rng.next()) * 2.0 - 1.0;
            // Axis-parallel rays too (a zero component's reciprocal is huge).
            if k % 5 == 0 {
                d.y = 0.0;
            }
            if k % 7 == 0 {
                d.x = -0.0;
            }
            let ray = BoxRay::new(&Ray::new(o, d));
            let t_max = if k % 3 == 0 { f32::INFINITY } else { 12.0 };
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

    /// The `f32` test reports every box the `Real` slab test ([`Aabb::hit`]) reports, with
    /// an entry no later, for the rays where rounding matters most: origins on a box's faces,
    /// edges and corners and just inside or outside them, rays along a face, axis-parallel
    /// rays, rays that graze an edge or a corner, and boxes far from the origin of the
    /// coordinates (where an f32 origin is off by far more than the distance to the face).
    #[test]
    fn f32_test_never_misses_what_the_real_test_hits() {
        let mut rng = Rng(0x2545_F491_4F6C_DD1D);
        let mut hits = 0;
        for k in 0..20_000 {
            let far_away = if k % 2 == 0 { 0.0 } else { 1.0e5 };
            let c = Vec3::new(rng.next(), rng.next(), rng.next()) * 4.0 - 2.0 + far_away;
            let h = Vec3::new(rng.next(), rng.next(), rng.next()) * 0.5 + 1.0e-3;
            let b = Aabb::new(c - h, c + h);
            // The box as the node keeps it (f32, rounded outward), as a Real box too.
            let mut node = Node::EMPTY;
            node.set_box(0, &b);
            let kept = Aabb {
                min: Vec3::new(
                    node.corner[0][0][0] as Real,
                    node.corner[0][1][0] as Real,
                    node.corner[0][2][0] as Real,
                ),
                max: Vec3::new(
                    node.corner[1][0][0] as Real,
                    node.corner[1][1][0] as Real,
                    node.corner[1][2][0] as Real,
                ),
            };
            // An origin on the kept box's surface (a face, an edge or a corner), nudged by
            // a few ulps in or out now and then, or anywhere near the box.
            let mut o = Vec3::new(rng.next(), rng.next(), rng.next()) * 3.0 - 1.5;
            o = c + o * h;
            if k % 3 != 2 {
                for axis in 0..3 {
                    if rng.next() < 0.6 {
                        let v = if rng.next() < 0.5 {
                            kept.min[axis]
                        } else {
                            kept.max[axis]
                        };
                        let nudge = (rng.next() * 8.0) as i32 - 4;
                        let mut v2 = v;
                        for _ in 0..nudge.abs() {
                            v2 = if nudge > 0 {
                                v2.next_up()
                            } else {
                                v2.next_down()
                            };
                        }
                        o[axis] = v2;
                    }
                }
            }
            let mut d = Vec3::new(rng.next(), rng.next(), rng.next()) * 2.0 - 1.0;
            match k % 5 {
                0 => d.x = 0.0,
                1 => {
                    d.y = -0.0;
                    d.z = 0.0;
                }
                _ => {}
            }
            if d == Vec3::ZERO {
                continue;
            }
            let mut d = d.normalize();
            // Now and then a ray aimed at a point on an edge or a corner of the box: it
            // grazes it, entering and leaving at about the same t.
            if k % 7 == 3 {
                let mut aim = c;
                for axis in 0..3 {
                    aim[axis] = match (rng.next() * 3.0) as u32 {
                        0 => kept.min[axis],
                        1 => kept.max[axis],
                        _ => c[axis] + (rng.next() * 2.0 - 1.0) * h[axis],
                    };
                }
                if aim == o {
                    continue;
                }
                d = (aim - o).normalize();
            }
            let mut t_min = if k % 4 == 0 { 1.0e-9 } else { 0.0 };
            // A grazing ray whose walk starts where it meets the box (a secondary ray leaving
            // a surface on the box's edge): entry, exit and t_min all about equal.
            if k % 7 == 3 && k % 2 == 0 {
                if let Some(e) = kept.hit(o, safe_recip(d), 0.0, Real::INFINITY) {
                    t_min = e;
                }
            }
            let t_max = if k % 3 == 0 {
                Real::INFINITY
            } else {
                rng.next() * 4.0
            };
            let Some(exact) = kept.hit(o, safe_recip(d), t_min, t_max) else {
                continue;
            };
            let r = BoxRay::new(&Ray::new(o, d));
            let (mask, enter) = hit4(&node, &r, below(t_min), above(t_max));
            assert_eq!(mask & !1, 0, "an unused slot was hit by {o:?} {d:?}");
            assert!(
                mask & 1 == 1,
                "missed: box {kept:?}, origin {o:?}, dir {d:?}, t in [{t_min}, {t_max}]"
            );
            assert!(
                enter[0] as Real <= exact,
                "entry {} after {exact}",
                enter[0]
            );
            hits += 1;
        }
        assert!(hits > 5000, "{hits} hits checked");
    }

    #[test]
    fn stack_pops_what_was_pushed_last_first() {
        let mut stack = Stack::<(u32, f32), 4>::new();
        assert_eq!(stack.pop(), None);
        for i in 0..4 {
            stack.push((i, i as f32 * 0.5));
        }
        assert_eq!(stack.pop(), Some((3, 1.5)));
        stack.push((9, 9.0));
        let rest: Vec<_> = std::iter::from_fn(|| stack.pop()).collect();
        assert_eq!(rest, [(9, 9.0), (2, 1.0), (1, 0.5), (0, 0.0)]);
    }

    #[test]
    #[should_panic]
    fn pushing_onto_a_full_stack_panics() {
        let mut stack = Stack::<u32, 1>::new();
        stack.push(1);
        stack.push(2);
    }
}
