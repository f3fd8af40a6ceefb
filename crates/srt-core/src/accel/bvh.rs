// Loops over child slots index several parallel arrays (boxes, links, counts) at once.
#![allow(clippy::needless_range_loop)]

use super::simd::{self, Stack};
use super::Visit;
use crate::math::{Aabb, Ray, Real, Vec3};
use rayon::prelude::*;

/// An 8-wide bounding volume hierarchy built by binned SAH (Wald 2007), stored flat with `u32`
/// links. Each node holds the boxes of its (up to) eight children as `f32` in structure-of-arrays
/// form (`corner[0][axis][child]` the lower corners, `corner[1][axis][child]` the upper ones),
/// rounded outward from the primitives' [`Aabb::padded`] boxes; the slab test runs in `f32`
/// too, four children at a time (two SSE halves of a node), with the ray's origin and limits rounded outward and the
/// parameters widened (see `simd`), so a ray that the exact test would let through is never
/// lost, whatever the precision of [`Real`]. A child is either
/// another node or a leaf: a range `indices[first..first + count]` of primitives handed to the
/// intersector at once ([`Bvh::closest_by_leaf`], [`Bvh::visit_ordered_by_leaf`]) or one
/// after the other.
///
/// Building is O(n log n) and parallel: every node splits its primitives by binned SAH into two
/// parts and goes on splitting the part with the largest box until it has eight children; the
/// subtrees of big nodes are built on rayon's threads, each into its own array, and appended in
/// child order, so the arrays (and the images) are the same for any number of threads.
///
/// Queries: [`Bvh::closest`] visits children nearest first and shrinks `t_max` as hits are
/// found; [`Bvh::visit_ordered`] walks nearest first and stops at the first primitive the
/// visitor says stop to (any hit for shadows, and shadows through glass); [`Bvh::visit`]
/// does the same in slot order.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    indices: Vec<u32>,
    bounds: Aabb,
    /// [`Bvh::depth`], measured once after the build (for statistics).
    depth: usize,
}

/// Children per node. Eight (two SSE halves per box test) rather than four: on the bunny,
/// one thread, 512², interleaved rounds, 7 % more primary rays per second, 10 % more random
/// and 13 % more shadow rays, for 10 % more instructions per ray and 44.6 → 48.5 bytes per
/// triangle; the same build time. (At 1024² on two threads, camera rays were about 4 %
/// slower, random and shadow rays 20–30 % faster: README, Performance.)
pub(crate) const WIDTH: usize = 8;

/// A child slot with no child: its box is empty and its link is this.
const NO_CHILD: u32 = u32::MAX;

/// One node: eight child boxes (f32, rounded outward) and eight links. For each child, `count`
/// is 0 for an inner node (`child` is its node index) or the number of primitives of a leaf
/// (`child` is the first index into `indices`); an unused slot has `child == NO_CHILD` and a box
/// at +inf that no ray meets.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct Node {
    /// Corners: `corner[0][axis][child]` lower, `corner[1][axis][child]` upper (indexed by
    /// side, so that a ray picks its entry and exit planes per axis without a branch).
    pub(crate) corner: [[[f32; WIDTH]; 3]; 2],
    child: [u32; WIDTH],
    count: [u32; WIDTH],
}

impl Node {
    pub(crate) const EMPTY: Node = Node {
        corner: [[[f32::INFINITY; WIDTH]; 3]; 2],
        child: [NO_CHILD; WIDTH],
        count: [0; WIDTH],
    };

    /// Bit `s` is set when slot `s` holds a child. The walks need not mask with it: the box
    /// test never reports an unused slot (its box at +∞ gives an entry of NaN or an exit of
    /// −∞ for any ray), which they assert in debug builds.
    #[inline]
    fn used(&self) -> u32 {
        let mut m = 0;
        for s in 0..WIDTH {
            m |= u32::from(self.child[s] != NO_CHILD) << s;
        }
        m
    }

    pub(crate) fn set_box(&mut self, slot: usize, b: &Aabb) {
        for axis in 0..3 {
            self.corner[0][axis][slot] = round_down(b.min[axis]);
            self.corner[1][axis][slot] = round_up(b.max[axis]);
        }
    }
}

/// The largest `f32` not above `x`.
#[inline(always)]
pub(crate) fn round_down(x: Real) -> f32 {
    let f = x as f32;
    if (f as Real) > x {
        f.next_down()
    } else {
        f
    }
}

/// The smallest `f32` not below `x`.
#[inline(always)]
pub(crate) fn round_up(x: Real) -> f32 {
    let f = x as f32;
    if (f as Real) < x {
        f.next_up()
    } else {
        f
    }
}

/// An `f32` not below `x` (by at most three ulps), without a branch: the per-query roundings of
/// the origin and the limits, where [`round_up`]'s exactness cost more than the ulp it saves
/// (its `next_up` was a tenth of a bunny ray's instructions). Proof sketch for a finite `x`
/// of magnitude below `f32::MAX`: `y = x + (|x|·2⁻²³ + 2⁻¹⁴⁹)` exceeds `x` by at least
/// `|x|·2⁻²³·(1 − 2⁻⁵¹)` plus the subnormal step, and converting `y` to `f32` moves it by at
/// most half an ulp, `|y|·2⁻²⁴` (or 2⁻¹⁵⁰ among subnormals), which is less. ±∞ stays.
#[inline(always)]
pub(crate) fn above(x: Real) -> f32 {
    const STEP: Real = 1.0 / (1u32 << 23) as Real;
    const TINY: Real = f32::from_bits(1) as Real;
    (x + (x.abs() * STEP + TINY)) as f32
}

/// An `f32` not above `x` (by at most three ulps): [`above`] mirrored.
#[inline(always)]
pub(crate) fn below(x: Real) -> f32 {
    -above(-x)
}

/// The ray as the `f32` box test wants it, per axis (see `simd` for why it never misses):
/// the side of the box the ray enters by, the origin rounded for the entry and for the exit,
/// and the reciprocal of the direction.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BoxRay {
    /// The entry plane's side: 0 (lower corner) for a direction component `>= +0`, 1 (upper)
    /// for one `<= -0`. The exit plane is the other side.
    pub(crate) near_side: [usize; 3],
    /// The origin rounded toward the entry plane's side, so that `plane − origin` is no
    /// larger than exactly (positive direction) or no smaller (negative).
    pub(crate) o_near: [f32; 3],
    /// The origin rounded the other way, for the exit plane.
    pub(crate) o_far: [f32; 3],
    /// [`crate::math::safe_recip`] of the direction in `f32`, clamped to `±f32::MAX`.
    pub(crate) inv: [f32; 3],
}

impl BoxRay {
    #[inline(always)]
    pub(crate) fn new(ray: &Ray) -> Self {
        let inv = crate::math::safe_recip(ray.dir);
        let mut r = Self {
            near_side: [0; 3],
            o_near: [0.0; 3],
            o_far: [0.0; 3],
            inv: [0.0; 3],
        };
        for axis in 0..3 {
            let o = ray.origin[axis];
            let negative = inv[axis].is_sign_negative();
            let (down, up) = (below(o), above(o));
            r.near_side[axis] = usize::from(negative);
            (r.o_near[axis], r.o_far[axis]) = if negative { (down, up) } else { (up, down) };
            r.inv[axis] = (inv[axis] as f32).clamp(-f32::MAX, f32::MAX);
        }
        r
    }
}

/// Buckets per axis in the binned SAH.
const BINS: usize = 12;
/// Leaves never hold more primitives than this unless they cannot be split.
const MAX_LEAF: usize = 8;
/// Cost of visiting a node relative to intersecting one primitive, in the binary SAH. Chosen
/// by measurement (callgrind, bunny 512², and the SPD scenes; same image bytes for every
/// value): 2.0 → 1.5 took 4 % off a primary ray's instructions, 6 % off a shadow ray's and
/// 4.5 % off a random ray's (balls 3 %), for smaller leaves: 49 → 55 bytes per triangle with
/// the tree, and about a tenth more build time. 1.0 saved 3 % more but cost 65 bytes per
/// triangle, over the 64 the tree is allowed. (Measured with triangles costing 1 each; since
/// they cost [`GROUP_COST`] per group of four, leaves are bigger: 45 bytes per triangle.)
const TRAVERSAL_COST: Real = 1.5;
/// What testing four triangles at once costs, in single tests (see [`grouped`]).
const GROUP_COST: Real = 3.0;
/// The deepest a binary split sequence can get; deeper parts become leaves. Bounds the
/// traversal stack (each node level pushes at most `WIDTH - 1` entries).
const MAX_DEPTH: usize = 60;
/// Entries of a traversal stack enough for a tree of [`Bvh::depth`] `depth`: a visit pushes at
/// most `WIDTH - 1` entries more than it pops per node level, and there are `depth + 1`
/// levels (one level of margin).
const fn stack_len(depth: usize) -> usize {
    (WIDTH - 1) * (depth + 2) + 2
}
/// Entries of the traversal stack: enough for `MAX_DEPTH + 1` node levels. The stack is not
/// zeroed on a query ([`Stack`]): zeroing one this size cost more than walking a shallow tree
/// (gears.nff: twice the instructions).
const STACK: usize = stack_len(MAX_DEPTH);
/// Nodes with at least this many primitives build their subtrees in parallel.
const PARALLEL_MIN: usize = 4096;

/// A part of the primitives on its way to becoming a child: its range in the node's slice,
/// its box, its split depth and, when it is to be split further, where.
#[derive(Clone, Copy, Debug)]
struct Part {
    start: usize,
    end: usize,
    bounds: Aabb,
    depth: usize,
    split: Option<usize>,
}

struct Builder<'a> {
    bounds: &'a [Aabb],
    centroids: &'a [Vec3],
    costs: Costs<'a>,
}

/// What testing a primitive costs, for the SAH of [`Bvh::build_with_costs`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TestCost {
    /// Tested by itself, at this cost relative to one triangle test (a cost that is not a
    /// positive finite number counts as 1).
    Alone(Real),
    /// Tested four at a time with the other such primitives of its leaf (triangles: see
    /// `Scene::intersect`), two single tests per group of four.
    InFours,
}

/// The costs of a build: the same for every primitive, or one each.
#[derive(Clone, Copy)]
enum Costs<'a> {
    /// Every primitive costs this.
    All(TestCost),
    /// Primitive `i` costs `costs[i]` (and 1 where the slice is too short).
    Each(&'a [TestCost]),
}

impl Costs<'_> {
    /// Primitive `i`'s cost: (its single-test cost, 0) or (0, 1 primitive tested in fours).
    #[inline]
    fn of(&self, i: u32) -> (Real, usize) {
        let c = match self {
            Costs::All(c) => *c,
            Costs::Each(costs) => costs
                .get(i as usize)
                .copied()
                .unwrap_or(TestCost::Alone(1.0)),
        };
        match c {
            TestCost::Alone(c) if c > 0.0 && c.is_finite() => (c, 0),
            TestCost::Alone(_) => (1.0, 0),
            TestCost::InFours => (0.0, 1),
        }
    }
}

impl Builder<'_> {
    fn part(&self, prims: &mut [u32], start: usize, end: usize, depth: usize) -> Part {
        let slice = &mut prims[start..end];
        let bounds = slice.iter().fold(Aabb::EMPTY, |b, &i| {
            b.union(self.bounds[i as usize].padded())
        });
        let split = if slice.len() <= 1 || depth >= MAX_DEPTH {
            None
        } else {
            split(slice, self.bounds, self.centroids, self.costs, &bounds)
        };
        Part {
            start,
            end,
            bounds,
            depth,
            split,
        }
    }

    /// Builds the node for `prims` (whose split is `whole.split`, already partitioned) and its
    /// subtree into `out`; `first` is where `prims` start in the index array. Returns the
    /// node's index. The layout is the node, then each inner child's subtree in child order,
    /// whether built here or on other threads.
    fn node(&self, prims: &mut [u32], first: usize, whole: Part, out: &mut Vec<Node>) -> u32 {
        // Split the part with the largest box until there are WIDTH children.
        let mut parts: Vec<Part> = vec![whole];
        while parts.len() < WIDTH {
            let Some((k, _)) = parts
                .iter()
                .enumerate()
                .filter(|(_, p)| p.split.is_some())
                .max_by(|a, b| {
                    a.1.bounds
                        .half_area()
                        .partial_cmp(&b.1.bounds.half_area())
                        .unwrap_or(std::cmp::Ordering::Equal)
                        .then(b.0.cmp(&a.0))
                })
            else {
                break;
            };
            let p = parts[k];
            let mid = p.start + p.split.unwrap_or(0);
            let left = self.part(prims, p.start, mid, p.depth + 1);
            let right = self.part(prims, mid, p.end, p.depth + 1);
            parts.splice(k..=k, [left, right]);
        }
        let index = out.len();
        let mut node = Node::EMPTY;
        for (slot, p) in parts.iter().enumerate() {
            node.set_box(slot, &p.bounds);
            if p.split.is_none() {
                node.child[slot] = (first + p.start) as u32;
                node.count[slot] = (p.end - p.start) as u32;
            }
        }
        out.push(node);
        let inner = |p: &Part| p.split.is_some();
        if prims.len() >= PARALLEL_MIN && parts.iter().filter(|p| inner(p)).count() > 1 {
            // Hand each inner child its own slice and array; append them in child order.
            let mut slices = Vec::with_capacity(parts.len());
            let mut rest = &mut prims[..];
            let mut at = 0;
            for p in &parts {
                let (_, tail) = std::mem::take(&mut rest).split_at_mut(p.start - at);
                let (mine, tail) = tail.split_at_mut(p.end - p.start);
                rest = tail;
                at = p.end;
                slices.push((mine, *p));
            }
            let subtrees: Vec<Option<Vec<Node>>> = slices
                .into_par_iter()
                .map(|(slice, p)| {
                    inner(&p).then(|| {
                        let mut sub = Vec::new();
                        let whole = Part {
                            start: 0,
                            end: slice.len(),
                            ..p
                        };
                        self.node(slice, first + p.start, whole, &mut sub);
                        sub
                    })
                })
                .collect();
            for (slot, sub) in subtrees.into_iter().enumerate() {
                let Some(sub) = sub else { continue };
                let base = out.len() as u32;
                out[index].child[slot] = base;
                out.extend(sub.into_iter().map(|mut n| {
                    for s in 0..WIDTH {
                        if n.count[s] == 0 && n.child[s] != NO_CHILD {
                            n.child[s] += base;
                        }
                    }
                    n
                }));
            }
        } else {
            for (slot, p) in parts.iter().enumerate() {
                if inner(p) {
                    let slice = &mut prims[p.start..p.end];
                    let whole = Part {
                        start: 0,
                        end: slice.len(),
                        ..*p
                    };
                    let child = self.node(slice, first + p.start, whole, out);
                    out[index].child[slot] = child;
                }
            }
        }
        index as u32
    }
}

impl Bvh {
    /// Builds the tree over primitives with these world bounds. Primitives with empty or
    /// non-finite bounds are left out (no ray can hit them). Node boxes hold the primitives'
    /// [`Aabb::padded`] boxes, so the slab test never loses a touching ray. Every primitive
    /// costs the same to test ([`Bvh::build_with_costs`] with all costs 1).
    pub fn build(bounds: &[Aabb]) -> Self {
        Self::build_in(bounds, Costs::All(TestCost::Alone(1.0)))
    }

    /// [`Bvh::build`] where testing primitive `i` costs `costs[i]`: the SAH weighs a leaf
    /// by the sum of its primitives' single-test costs plus two per (started) group of four
    /// of its [`TestCost::InFours`] primitives, instead of by its count, so
    /// dear primitives (polygons, quadrics) end in smaller leaves and triangles in leaves of
    /// about four. All costs `Alone(1.0)` build the very tree [`Bvh::build`] builds. A
    /// primitive beyond the end of `costs` costs `Alone(1.0)`.
    pub fn build_with_costs(bounds: &[Aabb], costs: &[TestCost]) -> Self {
        Self::build_in(bounds, Costs::Each(costs))
    }

    /// [`Bvh::build_with_costs`] where every primitive is [`TestCost::InFours`] (a scene
    /// of triangles only).
    pub fn build_in_fours(bounds: &[Aabb]) -> Self {
        Self::build_in(bounds, Costs::All(TestCost::InFours))
    }

    fn build_in(bounds: &[Aabb], costs: Costs) -> Self {
        let mut indices: Vec<u32> = (0..bounds.len() as u32)
            .filter(|&i| {
                let b = &bounds[i as usize];
                !b.is_empty() && b.min.is_finite() && b.max.is_finite()
            })
            .collect();
        let centroids: Vec<Vec3> = if bounds.len() >= PARALLEL_MIN {
            bounds.par_iter().map(Aabb::center).collect()
        } else {
            bounds.iter().map(Aabb::center).collect()
        };
        let builder = Builder {
            bounds,
            centroids: &centroids,
            costs,
        };
        let mut nodes = Vec::new();
        let n = indices.len();
        let mut root_bounds = Aabb::EMPTY;
        if n > 0 {
            let whole = builder.part(&mut indices, 0, n, 0);
            root_bounds = whole.bounds;
            if whole.split.is_some() {
                nodes.reserve(n / 2 + 1);
                builder.node(&mut indices, 0, whole, &mut nodes);
            } else {
                let mut root = Node::EMPTY;
                root.set_box(0, &whole.bounds);
                root.child[0] = 0;
                root.count[0] = n as u32;
                nodes.push(root);
            }
        }
        nodes.shrink_to_fit();
        let mut bvh = Self {
            nodes,
            indices,
            bounds: root_bounds,
            depth: 0,
        };
        bvh.depth = bvh.measure_depth();
        bvh
    }

    /// Number of nodes (for statistics).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The bytes the tree takes (nodes and primitive indices), for statistics.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node>() + self.indices.len() * 4
    }

    /// The depth of the deepest leaf: the number of nodes above it less one (a leaf in the
    /// root node is depth 0, as is an empty tree).
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// [`Bvh::depth`], found by walking the tree.
    fn measure_depth(&self) -> usize {
        let mut deepest = 0;
        let mut stack = Vec::new();
        if !self.nodes.is_empty() {
            stack.push((0u32, 0usize));
        }
        while let Some((node, depth)) = stack.pop() {
            let n = &self.nodes[node as usize];
            for s in 0..WIDTH {
                if n.child[s] == NO_CHILD {
                    continue;
                }
                if n.count[s] > 0 {
                    deepest = deepest.max(depth);
                } else {
                    stack.push((n.child[s], depth + 1));
                }
            }
        }
        deepest
    }

    /// The bounds of everything in the tree.
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// The nearest hit: `hit(i, t_max)` intersects primitive `i` and returns its parameter if
    /// it is below `t_max`. Returns the primitive and parameter; of hits at the same `t`, the
    /// lowest primitive index wins (as in [`super::list::closest`]).
    #[inline]
    pub fn closest(
        &self,
        ray: &Ray,
        t_min: Real,
        t_max: Real,
        mut hit: impl FnMut(u32, Real) -> Option<Real>,
    ) -> Option<(u32, Real)> {
        self.closest_by_leaf(ray, t_min, t_max, |leaf, nearest| {
            for &i in leaf {
                if let Some(t) = hit(i, nearest.reach()) {
                    nearest.offer(i, t);
                }
            }
        })
    }

    /// [`Bvh::closest`] a leaf at a time: `leaf(ids, nearest)` tests the primitives `ids` (in
    /// any order, several at once if it likes) below [`Nearest::reach`] and hands each hit to
    /// [`Nearest::offer`]. The answer is the same whatever the order: the hit of lowest `t`,
    /// and of those the lowest primitive index.
    #[inline]
    pub fn closest_by_leaf(
        &self,
        ray: &Ray,
        t_min: Real,
        t_max: Real,
        leaf: impl FnMut(&[u32], &mut Nearest),
    ) -> Option<(u32, Real)> {
        if self.nodes.is_empty() {
            return None;
        }
        self.closest_in(ray, t_min, t_max, leaf)
    }

    /// The walk of [`Bvh::closest_by_leaf`].
    #[inline]
    fn closest_in(
        &self,
        ray: &Ray,
        t_min: Real,
        t_max: Real,
        mut leaf: impl FnMut(&[u32], &mut Nearest),
    ) -> Option<(u32, Real)> {
        let r = BoxRay::new(ray);
        let mut nearest = Nearest {
            best: None,
            limit: t_max,
        };
        // The limits as the f32 box test wants them: rounded outward.
        let t_low = below(t_min);
        let mut limit_high = above(t_max);
        let mut stack = Stack::<(u32, u32, f32), STACK>::new();
        // The entry being visited: (link, count, entry t); count 0 is a node.
        let mut cur = (0u32, 0u32);
        loop {
            if cur.1 == 0 {
                let n = &self.nodes[cur.0 as usize];
                let (mask, enter) = simd::hit_boxes(n, &r, t_low, limit_high);
                debug_assert_eq!(mask & !n.used(), 0, "an unused slot was hit");
                if mask != 0 {
                    let (order, k) = nearest_first(mask, &enter);
                    for j in (1..k).rev() {
                        let s = rank(order, j);
                        stack.push((n.child[s], n.count[s], enter[s]));
                    }
                    let s = rank(order, 0);
                    cur = (n.child[s], n.count[s]);
                    continue;
                }
            } else {
                let first = cur.0 as usize;
                let before = nearest.limit;
                leaf(&self.indices[first..first + cur.1 as usize], &mut nearest);
                if nearest.limit != before {
                    limit_high = above(nearest.limit);
                }
            }
            // Next: the nearest pushed entry that still starts before the limit.
            loop {
                let Some((link, count, t)) = stack.pop() else {
                    return nearest.best;
                };
                if t <= limit_high {
                    cur = (link, count);
                    break;
                }
            }
        }
    }

    /// Calls `visit` for every primitive whose box the ray meets in `[t_min, t_max]`, in no
    /// particular order, until it says stop. Returns true when stopped (an any-hit query stops
    /// at the first hit).
    #[inline]
    pub fn visit(
        &self,
        ray: &Ray,
        t_min: Real,
        t_max: Real,
        visit: impl FnMut(u32) -> Visit,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        self.visit_in(ray, t_min, t_max, visit)
    }

    /// The walk of [`Bvh::visit`].
    #[inline]
    fn visit_in(
        &self,
        ray: &Ray,
        t_min: Real,
        t_max: Real,
        mut visit: impl FnMut(u32) -> Visit,
    ) -> bool {
        let r = BoxRay::new(ray);
        let (t_low, t_high) = (below(t_min), above(t_max));
        let mut stack = Stack::<u32, STACK>::new();
        stack.push(0);
        while let Some(node) = stack.pop() {
            let n = &self.nodes[node as usize];
            let (mask, _) = simd::hit_boxes(n, &r, t_low, t_high);
            debug_assert_eq!(mask & !n.used(), 0, "an unused slot was hit");
            for s in 0..WIDTH {
                if mask & (1 << s) == 0 {
                    continue;
                }
                if n.count[s] == 0 {
                    stack.push(n.child[s]);
                } else {
                    let first = n.child[s] as usize;
                    for &i in &self.indices[first..first + n.count[s] as usize] {
                        if visit(i) == Visit::Stop {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }

    /// [`Bvh::visit`] nearest child first: primitives come roughly in the order the ray meets
    /// them, which finds a blocker sooner (any hit: shadow rays) and is the order shadows
    /// through glass multiply their factors in. Stops at the first primitive the visitor
    /// says stop to. The order is that of [`Bvh::closest`] when no hit shrinks its limit:
    /// the hit children of a node sorted by entry distance (slot order among equal ones),
    /// depth first.
    #[inline]
    pub fn visit_ordered(
        &self,
        ray: &Ray,
        t_min: Real,
        t_max: Real,
        mut visit: impl FnMut(u32) -> Visit,
    ) -> bool {
        self.visit_ordered_by_leaf(ray, t_min, t_max, |leaf| {
            for &i in leaf {
                if visit(i) == Visit::Stop {
                    return Visit::Stop;
                }
            }
            Visit::Continue
        })
    }

    /// [`Bvh::visit_ordered`] a leaf at a time: `leaf(ids)` sees the primitives of each leaf
    /// the walk reaches (in the order `visit_ordered` would hand them over one by one) and
    /// says whether to go on.
    #[inline]
    pub fn visit_ordered_by_leaf(
        &self,
        ray: &Ray,
        t_min: Real,
        t_max: Real,
        leaf: impl FnMut(&[u32]) -> Visit,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        self.visit_ordered_in(ray, t_min, t_max, leaf)
    }

    /// The walk of [`Bvh::visit_ordered_by_leaf`].
    /// No entry on the stack is ever skipped: a child is pushed only when its entry is at
    /// most `t_max`, which stays the limit.
    #[inline]
    fn visit_ordered_in(
        &self,
        ray: &Ray,
        t_min: Real,
        t_max: Real,
        mut leaf: impl FnMut(&[u32]) -> Visit,
    ) -> bool {
        let r = BoxRay::new(ray);
        let (t_low, t_high) = (below(t_min), above(t_max));
        let mut stack = Stack::<(u32, u32), STACK>::new();
        // The entry being visited: (link, count); count 0 is a node.
        let mut cur = (0u32, 0u32);
        loop {
            if cur.1 == 0 {
                let n = &self.nodes[cur.0 as usize];
                let (mask, enter) = simd::hit_boxes(n, &r, t_low, t_high);
                debug_assert_eq!(mask & !n.used(), 0, "an unused slot was hit");
                if mask != 0 {
                    let (order, k) = nearest_first(mask, &enter);
                    for j in (1..k).rev() {
                        let s = rank(order, j);
                        stack.push((n.child[s], n.count[s]));
                    }
                    let s = rank(order, 0);
                    cur = (n.child[s], n.count[s]);
                    continue;
                }
            } else {
                let first = cur.0 as usize;
                if leaf(&self.indices[first..first + cur.1 as usize]) == Visit::Stop {
                    return true;
                }
            }
            let Some(next) = stack.pop() else {
                return false;
            };
            cur = next;
        }
    }

    #[cfg(test)]
    pub(crate) fn nodes(&self) -> &[Node] {
        &self.nodes
    }
}

/// The nearest hit a [`Bvh::closest_by_leaf`] query has found so far.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest {
    best: Option<(u32, Real)>,
    limit: Real,
}

impl Nearest {
    /// The bound to test primitives below: the query's `t_max` until a hit is found, then
    /// just above the nearest hit (the shapes' interval is open), so that a hit at the same
    /// `t` is seen and can win by a lower index, as in the list.
    #[inline(always)]
    pub fn reach(&self) -> Real {
        if self.best.is_some() {
            self.limit.next_up()
        } else {
            self.limit
        }
    }

    /// Offers primitive `i`'s hit at `t`, found below [`Nearest::reach`] (at the time of
    /// the test or earlier in the leaf): kept when nearer than the nearest so far, or as
    /// near with a lower index.
    #[inline(always)]
    pub fn offer(&mut self, i: u32, t: Real) {
        if t < self.limit || (t == self.limit && self.best.is_some_and(|b| i < b.0)) {
            self.limit = t;
            self.best = Some((i, t));
        }
    }
}

/// The slots that `mask` names, nearest entry first (an insertion sort of at most eight;
/// equal entries keep slot order), packed one per byte (slot of rank `j` in bits `8j..8j+3`,
/// read with [`rank`]), and how many. Kept in a register: sorting `(entry, link, count)`
/// tuples in an array wrote them field by field and read the array back 16 bytes at a time,
/// which stalled store-to-load forwarding (a seventh of the walk's time on the bunny,
/// `perf annotate`). `mask` is not 0.
#[inline(always)]
fn nearest_first(mask: u32, enter: &[f32; WIDTH]) -> (u64, usize) {
    debug_assert_ne!(mask, 0);
    // The lowest slot first, the others inserted after it (most masks name one or two).
    let first = mask.trailing_zeros();
    let mut order = first as u64;
    let mut k = 1;
    let mut rest = mask & (mask - 1);
    while rest != 0 {
        let s = rest.trailing_zeros() as usize;
        rest &= rest - 1;
        let mut j = k;
        while j > 0 && enter[rank(order, j - 1)] > enter[s] {
            j -= 1;
        }
        // Insert slot `s` at rank `j`: the ranks from `j` on move up one byte.
        let below = (1u64 << (8 * j)) - 1;
        order = (order & below) | ((order & !below) << 8) | ((s as u64) << (8 * j));
        k += 1;
    }
    (order, k)
}

/// The slot of rank `j` in an order from [`nearest_first`].
#[inline(always)]
fn rank(order: u64, j: usize) -> usize {
    ((order >> (8 * j)) & 7) as usize
}

/// The SAH cost of testing in one leaf primitives of summed single-test cost `alone` and
/// `fours` primitives tested four at a time: [`GROUP_COST`] per started group of four.
#[inline]
fn leaf_cost((alone, fours): (Real, usize)) -> Real {
    alone + fours.div_ceil(4) as Real * GROUP_COST
}

/// Chooses a split of `prims` by binned SAH and partitions them in place. Returns the size of
/// the left part, or `None` when a leaf is cheaper (and small enough).
fn split(
    prims: &mut [u32],
    bounds: &[Aabb],
    centroids: &[Vec3],
    costs: Costs,
    node_bounds: &Aabb,
) -> Option<usize> {
    let centroid_bounds = prims
        .iter()
        .fold(Aabb::EMPTY, |b, &i| b.include(centroids[i as usize]));
    let axis = centroid_bounds.longest_axis();
    let (lo, hi) = (centroid_bounds.min[axis], centroid_bounds.max[axis]);
    if !(hi > lo) {
        // All centroids coincide: split in the middle if the leaf would be too big.
        return (prims.len() > MAX_LEAF).then_some(prims.len() / 2);
    }
    let scale = BINS as Real / (hi - lo);
    let bin_of = |i: u32| (((centroids[i as usize][axis] - lo) * scale) as usize).min(BINS - 1);
    let mut bin_bounds = [Aabb::EMPTY; BINS];
    let mut bin_count = [0usize; BINS];
    // The summed single-test costs of each bin (with all costs 1, the counts) and how many
    // of its primitives are tested in fours.
    let mut bin_cost = [(0.0 as Real, 0usize); BINS];
    let mut leaf = (0.0 as Real, 0usize);
    for &i in prims.iter() {
        let b = bin_of(i);
        bin_bounds[b] = bin_bounds[b].union(bounds[i as usize]);
        bin_count[b] += 1;
        let (c, fours) = costs.of(i);
        bin_cost[b] = (bin_cost[b].0 + c, bin_cost[b].1 + fours);
        leaf = (leaf.0 + c, leaf.1 + fours);
    }
    // Sweep from the right to get the area, count and cost of every right part.
    let mut right_area = [0.0; BINS];
    let mut right_count = [0usize; BINS];
    let mut right_cost = [0.0 as Real; BINS];
    let (mut acc, mut n, mut c) = (Aabb::EMPTY, 0, (0.0 as Real, 0usize));
    for b in (1..BINS).rev() {
        acc = acc.union(bin_bounds[b]);
        n += bin_count[b];
        c = (c.0 + bin_cost[b].0, c.1 + bin_cost[b].1);
        right_area[b] = acc.half_area();
        right_count[b] = n;
        right_cost[b] = leaf_cost(c);
    }
    let (mut acc, mut n, mut c) = (Aabb::EMPTY, 0, (0.0 as Real, 0usize));
    let mut best = (Real::INFINITY, 0usize);
    for b in 0..BINS - 1 {
        acc = acc.union(bin_bounds[b]);
        n += bin_count[b];
        c = (c.0 + bin_cost[b].0, c.1 + bin_cost[b].1);
        let cost = acc.half_area() * leaf_cost(c) + right_area[b + 1] * right_cost[b + 1];
        if n > 0 && right_count[b + 1] > 0 && cost < best.0 {
            best = (cost, b);
        }
    }
    let parent_area = node_bounds.half_area().max(Real::MIN_POSITIVE);
    let split_cost = TRAVERSAL_COST + best.0 / parent_area;
    if best.0.is_infinite() || (split_cost >= leaf_cost(leaf) && prims.len() <= MAX_LEAF) {
        return None;
    }
    // Partition: bins 0..=best.1 go left.
    let mut left = 0;
    for k in 0..prims.len() {
        if bin_of(prims[k]) <= best.1 {
            prims.swap(k, left);
            left += 1;
        }
    }
    Some(left)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::list;

    fn grid_boxes(n: usize) -> Vec<Aabb> {
        (0..n)
            .map(|i| {
                let c =
                    Vec3::new((i % 17) as Real, ((i / 17) % 13) as Real, (i / 221) as Real) * 2.0;
                Aabb::new(c - Vec3::splat(0.4), c + Vec3::splat(0.4))
            })
            .collect()
    }

    /// Every leaf range, with the box its parent keeps for it (as a Real box).
    fn leaves(bvh: &Bvh) -> Vec<(Aabb, usize, usize)> {
        let mut out = Vec::new();
        for n in &bvh.nodes {
            for s in 0..WIDTH {
                if n.count[s] > 0 {
                    let b = Aabb {
                        min: Vec3::from_array(n.corner[0].map(|c| c[s] as Real)),
                        max: Vec3::from_array(n.corner[1].map(|c| c[s] as Real)),
                    };
                    out.push((b, n.child[s] as usize, n.count[s] as usize));
                }
            }
        }
        out
    }

    #[test]
    fn every_primitive_is_in_exactly_one_leaf_inside_its_box() {
        let boxes = grid_boxes(1000);
        let bvh = Bvh::build(&boxes);
        let mut seen = vec![0; boxes.len()];
        for (b, first, count) in leaves(&bvh) {
            for &i in &bvh.indices[first..first + count] {
                seen[i as usize] += 1;
                assert!(b.union(boxes[i as usize]) == b, "{b:?}");
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
        // Eight children a node: fewer nodes than leaves (a binary tree has one less).
        let n = leaves(&bvh).len();
        assert!(
            bvh.node_count() < n * 2 / 3,
            "{} nodes, {n} leaves",
            bvh.node_count()
        );
    }

    #[test]
    fn f32_boxes_are_rounded_outward() {
        let x: Real = 0.1;
        assert!((round_down(x) as Real) <= x && (round_up(x) as Real) >= x);
        assert!((round_down(-x) as Real) <= -x && (round_up(-x) as Real) >= -x);
        assert_eq!(round_up(Real::INFINITY), f32::INFINITY);
        // The branch-free roundings of the queries: outward, by at most three ulps, for
        // values of every magnitude and sign, f32 values themselves, subnormals and 0.
        let mut x: Real = 3.0e-45;
        while x < 1.0e38 {
            for v in [x, -x, (x as f32) as Real, -((x as f32) as Real)] {
                let (lo, hi) = (below(v), above(v));
                assert!(
                    (lo as Real) <= v && (hi as Real) >= v,
                    "{v:e}: {lo:e} {hi:e}"
                );
                let three_up = round_up(v).next_up().next_up().next_up();
                let three_down = round_down(v).next_down().next_down().next_down();
                assert!(hi <= three_up, "{v:e}: {hi:e}");
                assert!(lo >= three_down, "{v:e}: {lo:e}");
            }
            x *= 1.37;
        }
        assert!(above(0.0) >= 0.0 && below(0.0) <= 0.0);
        assert_eq!(above(Real::INFINITY), f32::INFINITY);
        assert_eq!(below(Real::NEG_INFINITY), f32::NEG_INFINITY);
        // A box whose corners are not f32 values still holds them as f32.
        let b = Aabb::new(Vec3::splat(0.1), Vec3::splat(0.3));
        let bvh = Bvh::build(&[b]);
        let (got, _, _) = leaves(&bvh)[0];
        assert!(got.union(b) == got);
    }

    #[test]
    fn same_tree_for_any_thread_count() {
        let boxes: Vec<Aabb> = (0..30_000)
            .map(|i| {
                let a = i as Real * 0.618;
                let c = Vec3::new(a.sin() * 40.0, (a * 1.3).cos() * 30.0, (i % 97) as Real);
                Aabb::new(c, c + Vec3::new(0.5, (i % 7) as Real * 0.1, 0.3))
            })
            .collect();
        let build = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| Bvh::build(&boxes))
        };
        let (one, three) = (build(1), build(3));
        assert_eq!(one.nodes, three.nodes);
        assert_eq!(one.indices, three.indices);
        assert!(one.node_count() > 100);
    }

    #[test]
    fn closest_box_matches_list() {
        let boxes = grid_boxes(500);
        let bvh = Bvh::build(&boxes);
        for k in 0..200 {
            let a = k as Real * 0.37;
            let ray = Ray::new(
                Vec3::new(-3.0, 5.0, 4.0),
                Vec3::new(a.cos() + 1.2, a.sin(), (a * 0.3).cos()),
            );
            let inv = crate::math::safe_recip(ray.dir);
            let f = |i: u32, t_max: Real| boxes[i as usize].hit(ray.origin, inv, 0.0, t_max);
            let from_bvh = bvh.closest(&ray, 0.0, Real::INFINITY, f);
            let from_list = list::closest(boxes.len(), Real::INFINITY, f);
            assert_eq!(from_bvh.map(|h| h.1), from_list.map(|h| h.1));
            // Ordered and unordered visits see the same primitives.
            let (mut a, mut b) = (Vec::new(), Vec::new());
            bvh.visit(&ray, 0.0, Real::INFINITY, |i| {
                a.push(i);
                Visit::Continue
            });
            bvh.visit_ordered(&ray, 0.0, Real::INFINITY, |i| {
                b.push(i);
                Visit::Continue
            });
            a.sort_unstable();
            b.sort_unstable();
            assert_eq!(a, b);
        }
    }

    #[test]
    fn unit_costs_build_the_same_tree_and_dear_primitives_smaller_leaves() {
        let boxes = grid_boxes(3000);
        let plain = Bvh::build(&boxes);
        let unit = Bvh::build_with_costs(&boxes, &vec![TestCost::Alone(1.0); boxes.len()]);
        assert_eq!(plain.nodes, unit.nodes);
        assert_eq!(plain.indices, unit.indices);
        // Bad or missing costs count as 1.
        let bad =
            Bvh::build_with_costs(&boxes, &[TestCost::Alone(Real::NAN), TestCost::Alone(-1.0)]);
        assert_eq!(plain.nodes, bad.nodes);
        let dear = Bvh::build_with_costs(&boxes, &vec![TestCost::Alone(6.0); boxes.len()]);
        let mean_leaf = |b: &Bvh| boxes.len() as Real / leaves(b).len() as Real;
        assert!(
            mean_leaf(&dear) < mean_leaf(&plain),
            "{} vs {}",
            mean_leaf(&dear),
            mean_leaf(&plain)
        );
    }

    /// Primitives tested in fours cost a leaf per started group of four, so they end in
    /// bigger leaves than primitives tested alone, never over [`MAX_LEAF`] (the grid can be
    /// cut anywhere); `build_in_fours` is `build_with_costs` with every cost `InFours`.
    #[test]
    fn primitives_tested_in_fours_share_leaves() {
        let boxes = grid_boxes(3000);
        let alone = Bvh::build(&boxes);
        let fours = Bvh::build_in_fours(&boxes);
        let each = Bvh::build_with_costs(&boxes, &vec![TestCost::InFours; boxes.len()]);
        assert_eq!(fours.nodes, each.nodes);
        assert_eq!(fours.indices, each.indices);
        let sizes = |b: &Bvh| leaves(b).iter().map(|l| l.2).collect::<Vec<_>>();
        let mean = |v: &[usize]| v.iter().sum::<usize>() as Real / v.len() as Real;
        let (a, f) = (sizes(&alone), sizes(&fours));
        assert!(mean(&f) > mean(&a) + 0.5, "{} vs {}", mean(&f), mean(&a));
        assert!(f.iter().all(|&n| n <= MAX_LEAF), "{f:?}");
        // Every primitive is still in the tree.
        assert_eq!(f.iter().sum::<usize>(), boxes.len());
    }

    /// The ordered visit meets primitives in the order `closest` does when no hit shrinks its
    /// limit (shadows through glass multiply in this order), and stops when told.
    #[test]
    fn ordered_visit_is_closests_order_and_stops() {
        let boxes = grid_boxes(2000);
        let bvh = Bvh::build(&boxes);
        for k in 0..100 {
            let a = k as Real * 0.53;
            let ray = Ray::new(
                Vec3::new(-2.0, 3.0 + a.sin(), 1.0),
                Vec3::new(1.0, a.cos() * 0.4, (a * 0.7).sin() * 0.5),
            );
            let (mut by_closest, mut ordered) = (Vec::new(), Vec::new());
            bvh.closest(&ray, 0.0, 40.0, |i, _| {
                by_closest.push(i);
                None
            });
            bvh.visit_ordered(&ray, 0.0, 40.0, |i| {
                ordered.push(i);
                Visit::Continue
            });
            assert_eq!(by_closest, ordered);
            if let Some(&third) = ordered.get(2) {
                let mut seen = Vec::new();
                assert!(bvh.visit_ordered(&ray, 0.0, 40.0, |i| {
                    seen.push(i);
                    if i == third {
                        Visit::Stop
                    } else {
                        Visit::Continue
                    }
                }));
                assert_eq!(seen, ordered[..3]);
            }
        }
    }

    #[test]
    fn identical_boxes_do_not_recurse_forever() {
        let boxes = vec![Aabb::new(Vec3::ZERO, Vec3::ONE); 10_000];
        let bvh = Bvh::build(&boxes);
        let ray = Ray::new(Vec3::new(0.5, 0.5, -1.0), Vec3::Z);
        let mut n = 0;
        bvh.visit(&ray, 0.0, Real::INFINITY, |_| {
            n += 1;
            Visit::Continue
        });
        assert_eq!(n, 10_000);
        let mut m = 0;
        bvh.visit_ordered(&ray, 0.0, Real::INFINITY, |_| {
            m += 1;
            Visit::Continue
        });
        assert_eq!(m, 10_000);
    }

    #[test]
    fn empty_tree_answers_nothing() {
        let bvh = Bvh::build(&[]);
        let ray = Ray::new(Vec3::ZERO, Vec3::X);
        assert!(bvh
            .closest(&ray, 0.0, Real::INFINITY, |_, _| Some(1.0))
            .is_none());
        assert!(!bvh.visit(&ray, 0.0, Real::INFINITY, |_| Visit::Stop));
        assert_eq!(bvh.depth(), 0);
    }
}

#[cfg(test)]
mod grazing {
    use super::*;

    /// A ray lying in the plane of a flat (zero-thickness) box, parallel to it, still reaches
    /// the primitive: the node boxes are padded.
    #[test]
    fn axis_aligned_ray_in_a_flat_box_reaches_its_primitive() {
        let flat = Aabb::new(Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, 1.0));
        let bvh = Bvh::build(&[
            flat,
            flat.union(Aabb::new(Vec3::splat(5.0), Vec3::splat(6.0))),
        ]);
        let ray = Ray::new(Vec3::new(-3.0, 0.0, 0.0), Vec3::X);
        let mut seen = Vec::new();
        bvh.visit(&ray, 0.0, Real::INFINITY, |i| {
            seen.push(i);
            Visit::Continue
        });
        assert!(seen.contains(&0), "{seen:?}");
    }
}
