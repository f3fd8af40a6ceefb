//! Many shapes behind a broad phase: a static AABB tree (median split, flat nodes) built once.
//!
//! ```
//! use glam::DVec2;
//! use srt2d::{Control, Ray2, Segment, Shape2, World};
//! let walls: Vec<Shape2> = (0..100)
//!     .map(|i| Shape2::Segment(Segment::new(DVec2::new(i as f64, -1.0), DVec2::new(i as f64, 1.0)).unwrap()))
//!     .collect();
//! let world = World::new(walls);
//! let ray = Ray2::new(DVec2::new(10.5, 0.0), DVec2::new(1.0, 0.0));
//! let (id, hit) = world.cast_closest(&ray, f64::INFINITY).unwrap();
//! assert_eq!((id, hit.t), (11, 0.5));
//! let mut seen = 0;
//! world.cast_all(&ray, 5.0, |_, _| { seen += 1; Control::Continue });
//! assert_eq!(seen, 5); // the walls at x = 11 ..= 15
//! ```

use crate::{Aabb, CastInput, Circle, Hit2, Polygon, Ray2, RayCast2, Segment};
use glam::{BVec2, DVec2};

/// A shape in a world (a closed set of kinds, dispatched by `match`).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape2 {
    /// A segment.
    Segment(Segment),
    /// A polygon.
    Polygon(Polygon),
    /// A circle.
    Circle(Circle),
    /// A box.
    Aabb(Aabb),
}

impl Shape2 {
    /// The bounding box as (min, max).
    pub fn bounds(&self) -> (DVec2, DVec2) {
        match self {
            Shape2::Segment(s) => (s.a().min(s.b()), s.a().max(s.b())),
            Shape2::Polygon(p) => p.bounds(),
            Shape2::Circle(c) => {
                // Widened past the rounding of centre ± radius and of the cast's tangency test.
                let pad = (c.center().abs().max_element() + c.radius()) * (64.0 * f64::EPSILON);
                (
                    c.center() - (c.radius() + pad),
                    c.center() + (c.radius() + pad),
                )
            }
            Shape2::Aabb(b) => (b.min(), b.max()),
        }
    }
}

impl Shape2 {
    /// The first contact for a usable input, without checking it again.
    fn cast_usable(&self, input: &CastInput) -> Option<Hit2> {
        match self {
            Shape2::Segment(s) => s.cast_usable(input, None),
            Shape2::Polygon(p) => p.cast_usable(input, None),
            Shape2::Circle(c) => c.cast_usable(input, None),
            Shape2::Aabb(b) => b.cast_usable(input, None),
        }
    }
}

impl RayCast2 for Shape2 {
    fn cast_input(&self, input: &CastInput, crossings: Option<&mut Vec<Hit2>>) -> Option<Hit2> {
        match self {
            Shape2::Segment(s) => s.cast_input(input, crossings),
            Shape2::Polygon(p) => p.cast_input(input, crossings),
            Shape2::Circle(c) => c.cast_input(input, crossings),
            Shape2::Aabb(b) => b.cast_input(input, crossings),
        }
    }
}

/// What a `cast_all` callback wants next (Box2D's returned fraction, as an enum).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    /// Keep reporting hits.
    Continue,
    /// Stop now.
    Stop,
    /// Report only hits nearer than this one from now on.
    Clip,
}

#[derive(Clone, Copy, Debug)]
struct Node {
    min: DVec2,
    max: DVec2,
    /// Leaf: first index into `order`; interior: the left child (the right is `first + 1`).
    first: u32,
    /// Leaf: how many shapes; interior: 0.
    count: u32,
}

/// Shapes and their AABB tree.
#[derive(Clone, Debug)]
pub struct World {
    shapes: Vec<Shape2>,
    nodes: Vec<Node>,
    order: Vec<u32>,
}

const LEAF_SIZE: usize = 4;

/// The most nodes a traversal holds at once. A median split halves the shapes at each level
/// and a leaf holds up to [`LEAF_SIZE`], so the leaves of a tree over at most 2^32 shapes
/// (ids are `u32`) are at most 30 levels below the root; a depth-first walk that pops a node
/// and pushes its two children holds at most one deferred sibling a level plus two: 32.
const STACK_DEPTH: usize = 32;

/// The traversal's stack of node indices: a fixed array on the call stack, so a cast
/// allocates nothing.
struct NodeStack {
    nodes: [u32; STACK_DEPTH],
    len: usize,
}

impl NodeStack {
    /// A stack holding the root.
    fn new() -> Self {
        Self {
            nodes: [0; STACK_DEPTH],
            len: 1,
        }
    }

    fn pop(&mut self) -> Option<u32> {
        self.len = self.len.checked_sub(1)?;
        Some(self.nodes[self.len])
    }

    /// Pushes `first`, then `second` (popped first).
    fn push_pair(&mut self, first: u32, second: u32) {
        self.nodes[self.len] = first;
        self.nodes[self.len + 1] = second;
        self.len += 2;
    }
}

impl World {
    /// Builds the tree over `shapes` (O(n log n)); a shape's id is its index.
    pub fn new(shapes: Vec<Shape2>) -> Self {
        let bounds: Vec<(DVec2, DVec2)> = shapes.iter().map(Shape2::bounds).collect();
        let mut order: Vec<u32> = (0..shapes.len() as u32).collect();
        let mut nodes = vec![Node {
            min: DVec2::ZERO,
            max: DVec2::ZERO,
            first: 0,
            count: 0,
        }];
        let mut stack = vec![(0usize, 0usize, order.len())];
        while let Some((node, start, end)) = stack.pop() {
            let items = &mut order[start..end];
            let (min, max) = items.iter().fold(
                (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
                |(lo, hi), &i| (lo.min(bounds[i as usize].0), hi.max(bounds[i as usize].1)),
            );
            nodes[node] = Node {
                min,
                max,
                first: start as u32,
                count: items.len() as u32,
            };
            if items.len() <= LEAF_SIZE {
                continue;
            }
            let axis = if max.x - min.x >= max.y - min.y { 0 } else { 1 };
            let key = |i: &u32| {
                let (lo, hi) = bounds[*i as usize];
                (lo + hi)[axis]
            };
            let mid = items.len() / 2;
            items.select_nth_unstable_by(mid, |a, b| key(a).total_cmp(&key(b)));
            let left = nodes.len();
            nodes.push(nodes[node]);
            nodes.push(nodes[node]);
            nodes[node].first = left as u32;
            nodes[node].count = 0;
            stack.push((left, start, start + mid));
            stack.push((left + 1, start + mid, end));
        }
        Self {
            shapes,
            nodes,
            order,
        }
    }

    /// The shapes, by id.
    pub fn shapes(&self) -> &[Shape2] {
        &self.shapes
    }

    /// Slab test of the ray against a node's box within `[0, t_max]`, closed and conservative:
    /// it never drops a box the ray touches. An axis the ray does not move along (`flat`)
    /// is an exact interval test of the origin's coordinate, whatever `0 × ∞` gave. The other
    /// bounds are widened past their rounding, and past that of the shapes' own `t`, so a hit
    /// a shape would report at or before `t_max` is never pruned.
    #[inline]
    fn box_entry(node: &Node, origin: DVec2, inv: DVec2, flat: BVec2, t_max: f64) -> Option<f64> {
        const SLACK: f64 = 64.0 * f64::EPSILON;
        let t0 = (node.min - origin) * inv;
        let t1 = (node.max - origin) * inv;
        let (lo, hi) = if flat.any() {
            let within = origin.cmpge(node.min) & origin.cmple(node.max);
            let open = DVec2::select(within, DVec2::INFINITY, DVec2::NEG_INFINITY);
            (
                DVec2::select(flat, -open, t0.min(t1)),
                DVec2::select(flat, open, t0.max(t1)),
            )
        } else {
            (t0.min(t1), t0.max(t1))
        };
        // The signs of the bounds are exact (rounded differences keep their sign): a
        // negative `far` is a box behind the origin. Widening the non-negative bounds apart
        // is one scaling, which keeps infinities: near (1 - 2 SLACK) <= far.
        let near = lo.max_element().max(0.0);
        let far = hi.min_element().min(t_max);
        (near * (1.0 - 2.0 * SLACK) <= far).then_some(near)
    }

    /// Visits the shapes whose boxes the ray meets, nearer boxes first, while `visit` returns
    /// a limit; the limit shrinks the search.
    fn traverse(&self, ray: &Ray2, mut t_max: f64, mut visit: impl FnMut(u32, f64) -> Option<f64>) {
        if self.shapes.is_empty() || !CastInput::new(*ray).with_t_max(t_max).is_usable() {
            return;
        }
        let inv = ray.dir.recip();
        let flat = ray.dir.cmpeq(DVec2::ZERO);
        let mut stack = NodeStack::new();
        while let Some(n) = stack.pop() {
            let node = &self.nodes[n as usize];
            if Self::box_entry(node, ray.origin, inv, flat, t_max).is_none() {
                continue;
            }
            if node.count > 0 {
                for &id in &self.order[node.first as usize..(node.first + node.count) as usize] {
                    match visit(id, t_max) {
                        Some(limit) if limit < 0.0 => return,
                        Some(limit) => t_max = t_max.min(limit),
                        None => {}
                    }
                }
            } else {
                let (a, b) = (node.first, node.first + 1);
                let ta = Self::box_entry(&self.nodes[a as usize], ray.origin, inv, flat, t_max);
                let tb = Self::box_entry(&self.nodes[b as usize], ray.origin, inv, flat, t_max);
                // Push the farther first so the nearer is visited first.
                if ta.unwrap_or(f64::INFINITY) <= tb.unwrap_or(f64::INFINITY) {
                    stack.push_pair(b, a);
                } else {
                    stack.push_pair(a, b);
                }
            }
        }
    }

    /// The nearest hit among all shapes within `t_max` (solid shapes), with the shape's id.
    /// Ties go to the lower id.
    pub fn cast_closest(&self, ray: &Ray2, t_max: f64) -> Option<(usize, Hit2)> {
        let mut best: Option<(usize, Hit2)> = None;
        self.traverse(ray, t_max, |id, limit| {
            let hit =
                self.shapes[id as usize].cast_usable(&CastInput::new(*ray).with_t_max(limit))?;
            let better =
                best.is_none_or(|(bid, b)| hit.t < b.t || (hit.t == b.t && (id as usize) < bid));
            if better {
                best = Some((id as usize, hit));
            }
            Some(hit.t)
        });
        best
    }

    /// Calls `callback(id, hit)` for every shape the ray hits within `t_max`, in no particular
    /// order (nearer subtrees first), until it returns [`Control::Stop`]; [`Control::Clip`]
    /// drops every later hit farther than this one.
    pub fn cast_all(
        &self,
        ray: &Ray2,
        t_max: f64,
        mut callback: impl FnMut(usize, &Hit2) -> Control,
    ) {
        self.traverse(ray, t_max, |id, limit| {
            let hit =
                self.shapes[id as usize].cast_usable(&CastInput::new(*ray).with_t_max(limit))?;
            match callback(id as usize, &hit) {
                Control::Continue => None,
                Control::Stop => Some(-1.0),
                Control::Clip => Some(hit.t),
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    fn mixed_world() -> World {
        let mut shapes = Vec::new();
        for i in 0..40 {
            let x = i as f64 * 3.0;
            shapes.push(match i % 4 {
                0 => Shape2::Segment(Segment::new(v(x, -1.0), v(x + 0.5, 1.0)).unwrap()),
                1 => Shape2::Circle(Circle::new(v(x, 0.3), 0.8).unwrap()),
                2 => Shape2::Aabb(Aabb::new(v(x - 0.5, -0.5), v(x + 0.5, 0.7)).unwrap()),
                _ => Shape2::Polygon(
                    Polygon::new(&[
                        v(x - 1.0, -1.0),
                        v(x + 1.0, -1.0),
                        v(x, 0.0),
                        v(x + 1.0, 1.0),
                        v(x - 1.0, 1.0),
                    ])
                    .unwrap(),
                ),
            });
        }
        World::new(shapes)
    }

    #[test]
    fn closest_matches_brute_force() {
        let world = mixed_world();
        for k in 0..500 {
            let a = k as f64 * 0.7;
            let ray = Ray2::new(
                v(-5.0 + (k % 37) as f64 * 3.3, (a * 1.3).sin() * 3.0),
                v(a.cos(), a.sin()),
            );
            let brute = world
                .shapes()
                .iter()
                .enumerate()
                .filter_map(|(i, s)| s.cast(&ray).map(|h| (i, h)))
                .min_by(|a, b| a.1.t.total_cmp(&b.1.t).then(a.0.cmp(&b.0)));
            assert_eq!(
                world
                    .cast_closest(&ray, f64::INFINITY)
                    .map(|h| (h.0, h.1.t)),
                brute.map(|h| (h.0, h.1.t))
            );
        }
    }

    #[test]
    fn cast_all_stop_and_clip() {
        let world = mixed_world();
        let ray = Ray2::new(v(-5.0, 0.1), v(1.0, 0.0));
        let mut all = 0;
        world.cast_all(&ray, f64::INFINITY, |_, _| {
            all += 1;
            Control::Continue
        });
        assert_eq!(all, 40);
        let mut first = 0;
        world.cast_all(&ray, f64::INFINITY, |_, _| {
            first += 1;
            Control::Stop
        });
        assert_eq!(first, 1);
        let mut nearest = f64::INFINITY;
        world.cast_all(&ray, f64::INFINITY, |_, h| {
            assert!(h.t <= nearest);
            nearest = h.t;
            Control::Clip
        });
        assert_eq!(
            nearest,
            world.cast_closest(&ray, f64::INFINITY).unwrap().1.t
        );
    }

    /// The deepest leaf's level (the root is level 0).
    fn leaf_depth(world: &World) -> usize {
        let mut deepest = 0;
        let mut stack = vec![(0usize, 0usize)];
        while let Some((n, level)) = stack.pop() {
            let node = world.nodes[n];
            if node.count == 0 && world.nodes.len() > 1 {
                let a = node.first as usize;
                stack.extend([(a, level + 1), (a + 1, level + 1)]);
            } else {
                deepest = deepest.max(level);
            }
        }
        deepest
    }

    #[test]
    fn the_tree_is_as_shallow_as_the_fixed_stack_assumes() {
        // The median split: ceil(log2(n / LEAF_SIZE)) levels, whatever the shapes' layout
        // (here all on one spot, which a split by position could not separate).
        for n in [1usize, 4, 5, 1000, 4096, 4097] {
            let shapes = vec![Shape2::Circle(Circle::new(v(0.0, 0.0), 1.0).unwrap()); n];
            let world = World::new(shapes);
            let bound = (n.div_ceil(LEAF_SIZE) as f64).log2().ceil() as usize;
            assert_eq!(leaf_depth(&world), bound, "{n} shapes");
            // And every shape is still found through the fixed stack.
            let mut seen = 0;
            let ray = Ray2::new(v(-5.0, 0.0), v(1.0, 0.0));
            world.cast_all(&ray, f64::INFINITY, |_, _| {
                seen += 1;
                Control::Continue
            });
            assert_eq!(seen, n);
        }
        // 2^32 shapes would be 30 levels: within the stack's 32 with the two children pushed.
        assert!((1u64 << 32).div_ceil(LEAF_SIZE as u64).ilog2() as usize + 2 <= STACK_DEPTH);
    }

    #[test]
    fn empty_world_hits_nothing() {
        let world = World::new(Vec::new());
        assert!(world
            .cast_closest(&Ray2::new(v(0.0, 0.0), v(1.0, 0.0)), f64::INFINITY)
            .is_none());
    }
}
