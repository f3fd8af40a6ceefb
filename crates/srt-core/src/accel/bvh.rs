use super::Visit;
use crate::math::{Aabb, Ray, Real, Vec3};

/// A flat bounding volume hierarchy built by binned SAH (Wald 2007). Nodes live in one array
/// with `u32` links: an interior node's children are `first` and `first + 1`; a leaf holds
/// `count > 0` primitives at `indices[first..first + count]`.
///
/// Building is O(n log n): each level bins centroids into 12 buckets (`BINS`) and partitions in
/// place. Traversal visits the nearer child first and shrinks `t_max` as hits are found.
#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    indices: Vec<u32>,
}

#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Aabb,
    first: u32,
    count: u32,
}

/// Buckets per axis in the binned SAH.
const BINS: usize = 12;
/// Leaves never hold more primitives than this unless they cannot be split.
const MAX_LEAF: usize = 8;
/// Cost of visiting a node relative to intersecting one primitive.
const TRAVERSAL_COST: Real = 1.0;
/// The deepest a tree can get; deeper splits become leaves. Bounds the traversal stack.
const MAX_DEPTH: usize = 60;

impl Bvh {
    /// Builds the tree over primitives with these world bounds. Primitives with empty or
    /// non-finite bounds are left out (no ray can hit them). Node boxes hold the primitives'
    /// [`Aabb::padded`] boxes, so the slab test never loses a touching ray.
    pub fn build(bounds: &[Aabb]) -> Self {
        let mut indices: Vec<u32> = (0..bounds.len() as u32)
            .filter(|&i| {
                let b = &bounds[i as usize];
                !b.is_empty() && b.min.is_finite() && b.max.is_finite()
            })
            .collect();
        let centroids: Vec<Vec3> = bounds.iter().map(Aabb::center).collect();
        let mut nodes = Vec::with_capacity(2 * indices.len().max(1));
        nodes.push(Node {
            bounds: Aabb::EMPTY,
            first: 0,
            count: indices.len() as u32,
        });
        // (node, start, end, depth)
        let mut stack = vec![(0usize, 0usize, indices.len(), 0usize)];
        while let Some((node, start, end, depth)) = stack.pop() {
            let prims = &mut indices[start..end];
            let node_bounds = prims
                .iter()
                .fold(Aabb::EMPTY, |b, &i| b.union(bounds[i as usize].padded()));
            nodes[node].bounds = node_bounds;
            nodes[node].first = start as u32;
            nodes[node].count = prims.len() as u32;
            if prims.len() <= 1 || depth >= MAX_DEPTH {
                continue;
            }
            let Some(mid) = split(prims, bounds, &centroids, &node_bounds) else {
                continue;
            };
            let left = nodes.len();
            nodes.push(Node {
                bounds: Aabb::EMPTY,
                first: 0,
                count: 0,
            });
            nodes.push(Node {
                bounds: Aabb::EMPTY,
                first: 0,
                count: 0,
            });
            nodes[node].first = left as u32;
            nodes[node].count = 0;
            stack.push((left + 1, start + mid, end, depth + 1));
            stack.push((left, start, start + mid, depth + 1));
        }
        Self { nodes, indices }
    }

    /// Number of nodes (for statistics).
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The depth of the deepest leaf (the root alone is depth 0; for statistics).
    pub fn depth(&self) -> usize {
        let mut deepest = 0;
        let mut stack = vec![(0usize, 0usize)];
        while let Some((node, depth)) = stack.pop() {
            let Some(n) = self.nodes.get(node) else {
                continue;
            };
            deepest = deepest.max(depth);
            if n.count == 0 && !self.indices.is_empty() {
                stack.push((n.first as usize, depth + 1));
                stack.push((n.first as usize + 1, depth + 1));
            }
        }
        deepest
    }

    /// The bounds of everything in the tree.
    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map_or(Aabb::EMPTY, |n| n.bounds)
    }

    /// The nearest hit: `hit(i, t_max)` intersects primitive `i` and returns its parameter if
    /// it is below `t_max`. Returns the primitive and parameter.
    #[inline]
    pub fn closest(
        &self,
        ray: &Ray,
        t_min: Real,
        t_max: Real,
        mut hit: impl FnMut(u32, Real) -> Option<Real>,
    ) -> Option<(u32, Real)> {
        let inv = crate::math::safe_recip(ray.dir);
        let mut best: Option<(u32, Real)> = None;
        let mut limit = t_max;
        let mut stack = [0u32; MAX_DEPTH + 4];
        let mut top = 0usize;
        if self.indices.is_empty()
            || self.nodes[0]
                .bounds
                .hit(ray.origin, inv, t_min, limit)
                .is_none()
        {
            return None;
        }
        let mut node = 0u32;
        loop {
            let n = &self.nodes[node as usize];
            if n.count > 0 {
                let first = n.first as usize;
                for &i in &self.indices[first..first + n.count as usize] {
                    // Once there is a hit, ask for hits at `limit` too (the shapes' interval
                    // is open), so that a tie goes to the lower id, as in the list.
                    let reach = if best.is_some() {
                        limit.next_up()
                    } else {
                        limit
                    };
                    if let Some(t) = hit(i, reach) {
                        if t < limit || (t == limit && best.is_some_and(|b| i < b.0)) {
                            limit = t;
                            best = Some((i, t));
                        }
                    }
                }
            } else {
                let (a, b) = (n.first, n.first + 1);
                let ta = self.nodes[a as usize]
                    .bounds
                    .hit(ray.origin, inv, t_min, limit);
                let tb = self.nodes[b as usize]
                    .bounds
                    .hit(ray.origin, inv, t_min, limit);
                match (ta, tb) {
                    (Some(x), Some(y)) => {
                        let (near, far) = if x <= y { (a, b) } else { (b, a) };
                        stack[top] = far;
                        top += 1;
                        node = near;
                        continue;
                    }
                    (Some(_), None) => {
                        node = a;
                        continue;
                    }
                    (None, Some(_)) => {
                        node = b;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            if top == 0 {
                break;
            }
            top -= 1;
            node = stack[top];
        }
        best
    }

    /// Calls `visit` for every primitive whose box the ray meets in `[t_min, t_max]`, until it
    /// says stop. Returns true when stopped (an any-hit query stops at the first hit).
    #[inline]
    pub fn visit(
        &self,
        ray: &Ray,
        t_min: Real,
        t_max: Real,
        mut visit: impl FnMut(u32) -> Visit,
    ) -> bool {
        let inv = crate::math::safe_recip(ray.dir);
        let mut stack = [0u32; MAX_DEPTH + 4];
        let mut top = 0usize;
        if self.indices.is_empty() {
            return false;
        }
        stack[0] = 0;
        top += 1;
        while top > 0 {
            top -= 1;
            let n = &self.nodes[stack[top] as usize];
            if n.bounds.hit(ray.origin, inv, t_min, t_max).is_none() {
                continue;
            }
            if n.count > 0 {
                let first = n.first as usize;
                for &i in &self.indices[first..first + n.count as usize] {
                    if visit(i) == Visit::Stop {
                        return true;
                    }
                }
            } else {
                stack[top] = n.first + 1;
                stack[top + 1] = n.first;
                top += 2;
            }
        }
        false
    }
}

/// Chooses a split of `prims` by binned SAH and partitions them in place. Returns the size of
/// the left part, or `None` when a leaf is cheaper (and small enough).
fn split(
    prims: &mut [u32],
    bounds: &[Aabb],
    centroids: &[Vec3],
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
    for &i in prims.iter() {
        let b = bin_of(i);
        bin_bounds[b] = bin_bounds[b].union(bounds[i as usize]);
        bin_count[b] += 1;
    }
    // Sweep from the right to get the area and count of every right part.
    let mut right_area = [0.0; BINS];
    let mut right_count = [0usize; BINS];
    let (mut acc, mut n) = (Aabb::EMPTY, 0);
    for b in (1..BINS).rev() {
        acc = acc.union(bin_bounds[b]);
        n += bin_count[b];
        right_area[b] = acc.half_area();
        right_count[b] = n;
    }
    let (mut acc, mut n) = (Aabb::EMPTY, 0);
    let mut best = (Real::INFINITY, 0usize);
    for b in 0..BINS - 1 {
        acc = acc.union(bin_bounds[b]);
        n += bin_count[b];
        let cost = acc.half_area() * n as Real + right_area[b + 1] * right_count[b + 1] as Real;
        if n > 0 && right_count[b + 1] > 0 && cost < best.0 {
            best = (cost, b);
        }
    }
    let parent_area = node_bounds.half_area().max(Real::MIN_POSITIVE);
    let split_cost = TRAVERSAL_COST + best.0 / parent_area;
    if best.0.is_infinite() || (split_cost >= prims.len() as Real && prims.len() <= MAX_LEAF) {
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

    #[test]
    fn every_primitive_is_in_exactly_one_leaf() {
        let boxes = grid_boxes(1000);
        let bvh = Bvh::build(&boxes);
        let mut seen = vec![0; boxes.len()];
        for n in &bvh.nodes {
            if n.count > 0 {
                for &i in &bvh.indices[n.first as usize..(n.first + n.count) as usize] {
                    seen[i as usize] += 1;
                    assert!(n.bounds.union(boxes[i as usize]) == n.bounds);
                }
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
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
    }

    #[test]
    fn empty_tree_answers_nothing() {
        let bvh = Bvh::build(&[]);
        let ray = Ray::new(Vec3::ZERO, Vec3::X);
        assert!(bvh
            .closest(&ray, 0.0, Real::INFINITY, |_, _| Some(1.0))
            .is_none());
        assert!(!bvh.visit(&ray, 0.0, Real::INFINITY, |_| Visit::Stop));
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
