//! The box test of an 8-wide node, the four-triangle test and the traversal stack: the one
//! module of srt-core with `unsafe` (SIMD loads and stores through `std::arch`, and a stack
//! whose free slots are left uninitialised, [`Stack`]). [`hit_boxes`] tests the eight child boxes
//! in `f32` with SSE on x86_64, four at a time (part of that architecture's baseline, so
//! always present: no detection is needed), and with [`hit_boxes_scalar`] elsewhere. Both compute the same
//! operations in the same order (the SIMD `min`/`max` are `a < b ? a : b` and
//! `a > b ? a : b`, as the scalar code writes them), so they agree bit for bit; a test checks
//! it on random boxes and rays.
//!
//! [`Triangles4::hit`] runs the watertight triangle test on four triangles at once in `f64`
//! lanes with AVX, detected at run time ([`Triangles4::detect`]; without it, and in the
//! `single` build, the scene tests triangles one at a time). It gathers the corners from
//! where they are kept (a mesh's shared vertices, a triangle's own) and computes what the
//! scalar test computes, operation for operation; IEEE arithmetic rounds each lane as the
//! scalar code rounds, so the hits and their `t` are the same bits (a test checks it). On the
//! bunny, 1 thread, with SAH leaves of about four triangles, it traced 7 % (primary), 19 %
//! (random) and 29 % (shadow) more rays per second than the scalar test, while running 6–15 %
//! more instructions: it has no data-dependent branch where the scalar test's early exits have
//! several (callgrind's branch simulator: 16.5 → 13.5 mispredictions per random ray).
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
use crate::math::{Real, Vec3};
use crate::shape::triangle::TriRay;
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

/// The scalar test of the eight child boxes of `n`: bit `s` of the mask is set when the ray
/// meets child `s`'s box within `[t_min, t_max]` (already rounded outward to `f32`), and
/// `enter[s]` is then a lower bound of its exact entry parameter (and at least `t_min`). An
/// unused slot (a box at +∞) is never reported.
#[cfg(any(test, not(target_arch = "x86_64")))]
#[inline]
pub(crate) fn hit_boxes_scalar(
    n: &Node,
    r: &BoxRay,
    t_min: f32,
    t_max: f32,
) -> (u32, [f32; WIDTH]) {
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

/// [`hit_boxes_scalar`], four children at a time with SSE (two halves of a node).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn hit_boxes(n: &Node, r: &BoxRay, t_min: f32, t_max: f32) -> (u32, [f32; WIDTH]) {
    let (m0, e0) = hit_half(n, r, t_min, t_max, 0);
    let (m1, e1) = hit_half(n, r, t_min, t_max, 4);
    let mut enter = [0.0f32; WIDTH];
    enter[..4].copy_from_slice(&e0);
    enter[4..].copy_from_slice(&e1);
    (m0 | m1 << 4, enter)
}

/// The SSE test of children `h..h + 4` of `n` (`h` is 0 or 4): the mask of those four (bit
/// `s` for child `h + s`) and their entries.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn hit_half(n: &Node, r: &BoxRay, t_min: f32, t_max: f32, h: usize) -> (u32, [f32; 4]) {
    use std::arch::x86_64::*;
    let mut enter = [0.0f32; 4];
    // SAFETY: SSE is in the x86_64 baseline, so every intrinsic here is available on any
    // x86_64 CPU. Each load reads four f32 from a four-element slice `[h..h + 4]` of a node's
    // `[f32; WIDTH]` (`side` and `1 - side` are 0 or 1, `axis` below 3, and the slicing is
    // checked, so in bounds), and the store writes four f32 into `enter`, a `[f32; 4]`; the
    // unaligned forms need no alignment.
    let mask = unsafe {
        let mut near = [_mm_setzero_ps(); 3];
        let mut far = [_mm_setzero_ps(); 3];
        for axis in 0..3 {
            let side = r.near_side[axis];
            let inv = _mm_set1_ps(r.inv[axis]);
            let entry_plane = _mm_loadu_ps(n.corner[side][axis][h..h + 4].as_ptr());
            let exit_plane = _mm_loadu_ps(n.corner[1 - side][axis][h..h + 4].as_ptr());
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

/// [`hit_boxes_scalar`] where there is no SIMD path.
#[cfg(not(target_arch = "x86_64"))]
#[inline]
pub(crate) fn hit_boxes(n: &Node, r: &BoxRay, t_min: f32, t_max: f32) -> (u32, [f32; WIDTH]) {
    hit_boxes_scalar(n, r, t_min, t_max)
}

/// Four triangles' corners for [`Triangles4::hit`]: `corners[c][lane]` is corner `c` of the
/// triangle in `lane`, where it is kept (a mesh store's shared vertex or a triangle's own).
pub(crate) type Corners4<'a> = [[&'a Vec3; 4]; 3];

/// Proof that the CPU runs the four-triangle test in SIMD: made only by [`Triangles4::detect`]
/// where the CPU has AVX (x86_64, `f64` builds), so [`Triangles4::hit`] needs no check.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Triangles4(());

impl Triangles4 {
    /// The proof, where the CPU can run the test (AVX, detected at run time), or `None`: then
    /// triangles are tested one at a time.
    pub(crate) fn detect() -> Option<Self> {
        #[cfg(all(target_arch = "x86_64", not(feature = "single")))]
        if std::arch::is_x86_feature_detected!("avx") {
            return Some(Self(()));
        }
        None
    }

    /// Woop, Benthin and Wald's watertight test of four triangles against one ray, a lane
    /// each: bit `j` of the mask is set when triangle `j` is hit in `(t_min, t_max)`, at
    /// `t[j]`. The same operations in the same order as the scalar test
    /// ([`hit_sheared`](crate::shape::triangle::hit_sheared)), each correctly rounded in its
    /// lane, so the same hits at the same bits (a test checks it).
    #[inline]
    pub(crate) fn hit(
        self,
        corners: &Corners4,
        r: &TriRay,
        t_min: Real,
        t_max: Real,
    ) -> (u32, [Real; 4]) {
        #[cfg(all(target_arch = "x86_64", not(feature = "single")))]
        {
            // SAFETY: a `Triangles4` exists only where `detect` found AVX on this CPU.
            unsafe { hit_triangles4_avx(corners, r, t_min, t_max) }
        }
        #[cfg(not(all(target_arch = "x86_64", not(feature = "single"))))]
        {
            hit_triangles4_scalar(corners, r, t_min, t_max)
        }
    }
}

/// [`Triangles4::hit`] one lane at a time, with the scalar test: the reference the SIMD test
/// is checked against.
#[cfg(any(test, not(all(target_arch = "x86_64", not(feature = "single")))))]
pub(crate) fn hit_triangles4_scalar(
    corners: &Corners4,
    r: &TriRay,
    t_min: Real,
    t_max: Real,
) -> (u32, [Real; 4]) {
    let mut mask = 0;
    let mut t = [0.0; 4];
    for j in 0..4 {
        let p = [*corners[0][j], *corners[1][j], *corners[2][j]];
        if let Some(h) = crate::shape::triangle::hit_sheared(&p, r, t_min, t_max) {
            mask |= 1 << j;
            t[j] = h.0;
        }
    }
    (mask, t)
}

// The AVX test reads a vertex's x and y as two adjacent f64: glam's DVec3 is `repr(C)`.
#[cfg(all(target_arch = "x86_64", not(feature = "single")))]
const _: () = assert!(
    std::mem::size_of::<Vec3>() == 24
        && std::mem::offset_of!(Vec3, x) == 0
        && std::mem::offset_of!(Vec3, y) == 8
        && std::mem::offset_of!(Vec3, z) == 16
);

/// [`Triangles4::hit`] with AVX: four `f64` lanes.
///
/// # Safety
///
/// The CPU must have AVX.
#[cfg(all(target_arch = "x86_64", not(feature = "single")))]
#[target_feature(enable = "avx")]
unsafe fn hit_triangles4_avx(
    corners: &Corners4,
    r: &TriRay,
    t_min: f64,
    t_max: f64,
) -> (u32, [f64; 4]) {
    use std::arch::x86_64::*;
    let o = r.origin.to_array();
    // rel[c][axis]: corner c of the four triangles less the ray's origin, one axis a vector.
    let mut rel = [[_mm256_setzero_pd(); 3]; 3];
    for c in 0..3 {
        let v = &corners[c];
        // SAFETY: each pointer comes from a `&Vec3` (24 bytes, x, y and z at offsets 0, 8
        // and 16: asserted above), and the 16-byte loads read its x and y, in bounds; the
        // unaligned form needs no alignment. AVX is enabled for this function.
        let (x, y) = unsafe {
            let xy = |k: usize| _mm_loadu_pd((v[k] as *const Vec3).cast::<f64>());
            let even = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(xy(0)), xy(2));
            let odd = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(xy(1)), xy(3));
            (_mm256_unpacklo_pd(even, odd), _mm256_unpackhi_pd(even, odd))
        };
        let z = _mm256_set_pd(v[3].z, v[2].z, v[1].z, v[0].z);
        rel[c] = [
            _mm256_sub_pd(x, _mm256_set1_pd(o[0])),
            _mm256_sub_pd(y, _mm256_set1_pd(o[1])),
            _mm256_sub_pd(z, _mm256_set1_pd(o[2])),
        ];
    }
    let (a, b, c) = (rel[0], rel[1], rel[2]);
    let (kx, ky, kz) = (r.kx, r.ky, r.kz);
    let (sx, sy, sz) = (
        _mm256_set1_pd(r.sx),
        _mm256_set1_pd(r.sy),
        _mm256_set1_pd(r.sz),
    );
    let shear =
        |p: &[__m256d; 3], k: usize, s: __m256d| _mm256_sub_pd(p[k], _mm256_mul_pd(s, p[kz]));
    let (ax, ay) = (shear(&a, kx, sx), shear(&a, ky, sy));
    let (bx, by) = (shear(&b, kx, sx), shear(&b, ky, sy));
    let (cx, cy) = (shear(&c, kx, sx), shear(&c, ky, sy));
    let u = _mm256_sub_pd(_mm256_mul_pd(cx, by), _mm256_mul_pd(cy, bx));
    let v = _mm256_sub_pd(_mm256_mul_pd(ax, cy), _mm256_mul_pd(ay, cx));
    let w = _mm256_sub_pd(_mm256_mul_pd(bx, ay), _mm256_mul_pd(by, ax));
    let zero = _mm256_setzero_pd();
    let any = |f: fn(__m256d, __m256d) -> __m256d| {
        _mm256_or_pd(_mm256_or_pd(f(u, zero), f(v, zero)), f(w, zero))
    };
    let negative = any(|p, q| _mm256_cmp_pd::<_CMP_LT_OQ>(p, q));
    let positive = any(|p, q| _mm256_cmp_pd::<_CMP_GT_OQ>(p, q));
    let det = _mm256_add_pd(_mm256_add_pd(u, v), w);
    let t_scaled = _mm256_add_pd(
        _mm256_add_pd(
            _mm256_mul_pd(u, _mm256_mul_pd(sz, a[kz])),
            _mm256_mul_pd(v, _mm256_mul_pd(sz, b[kz])),
        ),
        _mm256_mul_pd(w, _mm256_mul_pd(sz, c[kz])),
    );
    let t = _mm256_div_pd(t_scaled, det);
    let inside = _mm256_and_pd(
        _mm256_cmp_pd::<_CMP_GT_OQ>(t, _mm256_set1_pd(t_min)),
        _mm256_cmp_pd::<_CMP_LT_OQ>(t, _mm256_set1_pd(t_max)),
    );
    // Mixed signs miss. A zero determinant needs no test of its own: its `t` is NaN or
    // infinite, which `inside` rejects, as the scalar test's early return does.
    let hit = _mm256_andnot_pd(_mm256_and_pd(negative, positive), inside);
    let mut out = [0.0f64; 4];
    // SAFETY: the store writes four f64 into `out`, a `[f64; 4]`; the unaligned form needs
    // no alignment. AVX is enabled for this function.
    unsafe { _mm256_storeu_pd(out.as_mut_ptr(), t) };
    (_mm256_movemask_pd(hit) as u32, out)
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
                let (m1, e1) = hit_boxes(n, &ray, 0.0, t_max);
                let (m2, e2) = hit_boxes_scalar(n, &ray, 0.0, t_max);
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
            let (mask, enter) = hit_boxes(&node, &r, below(t_min), above(t_max));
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

    /// The SIMD four-triangle test gives the scalar test's hits at the same bits: triangles
    /// of a bumpy grid (shared edges and corners), rays aimed at corners, edge midpoints and
    /// random points (so many pass through an edge or a corner shared by several lanes), rays
    /// in a triangle's plane (a zero determinant), and limits that cut hits off.
    #[test]
    fn simd_and_scalar_triangle_tests_agree_bit_for_bit() {
        let Some(simd) = Triangles4::detect() else {
            eprintln!("skipped: this CPU has no SIMD four-triangle test (AVX)");
            return;
        };
        let mut rng = Rng(0x0DDB_1A5E_5BAD_5EED);
        const N: usize = 8;
        let vertex = |x: usize, y: usize| {
            let (fx, fy) = (x as Real, y as Real);
            Vec3::new(fx, fy, (fx * 1.7).sin() * (fy * 0.9).cos())
        };
        let grid: Vec<Vec3> = (0..=N)
            .flat_map(|y| (0..=N).map(move |x| (x, y)))
            .map(|(x, y)| vertex(x, y))
            .collect();
        let mut triangles = Vec::new();
        for y in 0..N {
            for x in 0..N {
                let i = y * (N + 1) + x;
                triangles.push([i, i + 1, i + N + 2]);
                triangles.push([i, i + N + 2, i + N + 1]);
            }
        }
        let (mut hits, mut misses) = (0, 0);
        for k in 0..20_000 {
            let first = (rng.next() * (triangles.len() - 4) as Real) as usize;
            // Neighbours (they share edges) or any four.
            let lanes: [usize; 4] = if k % 2 == 0 {
                [first, first + 1, first + 2, first + 3]
            } else {
                std::array::from_fn(|_| (rng.next() * triangles.len() as Real) as usize)
            };
            let corners: Corners4 =
                std::array::from_fn(|c| std::array::from_fn(|j| &grid[triangles[lanes[j]][c]]));
            let t = triangles[lanes[(rng.next() * 4.0) as usize]];
            let p = t.map(|i| grid[i]);
            let aim = match k % 4 {
                0 => p[(rng.next() * 3.0) as usize],
                1 => (p[0] + p[1]) * 0.5,
                2 => p[0] * 0.2 + p[1] * 0.3 + p[2] * 0.5,
                _ => Vec3::new(rng.next() * N as Real, rng.next() * N as Real, 0.0),
            };
            let origin = if k % 9 == 0 {
                // In the triangle's plane, beside it: the ray lies in that plane.
                p[0] + (p[0] - p[1]) * (1.0 + rng.next())
            } else {
                Vec3::new(rng.next(), rng.next(), rng.next()) * 20.0 - 10.0
                    + Vec3::new(0.0, 0.0, 12.0 * (rng.next() - 0.5))
            };
            let Some(dir) = (aim - origin).try_normalize() else {
                continue;
            };
            let ray = TriRay::new(&crate::math::Ray::new(origin, dir));
            let t_min = if k % 3 == 0 { 1.0e-9 } else { 0.0 };
            let t_max = if k % 5 == 0 {
                (aim - origin).length() * (0.5 + rng.next())
            } else {
                Real::INFINITY
            };
            let (m1, t1) = simd.hit(&corners, &ray, t_min, t_max);
            let (m2, t2) = hit_triangles4_scalar(&corners, &ray, t_min, t_max);
            assert_eq!(m1, m2, "lanes {lanes:?}, origin {origin:?}, dir {dir:?}");
            for j in 0..4 {
                if m1 & (1 << j) != 0 {
                    assert_eq!(t1[j].to_bits(), t2[j].to_bits(), "lane {j} of {lanes:?}");
                    hits += 1;
                } else {
                    misses += 1;
                }
            }
        }
        assert!(
            hits > 5_000 && misses > 5_000,
            "{hits} hits, {misses} misses"
        );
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
