//! The reference "acceleration structure": every primitive, in order. Slow and obviously
//! right; the BVH is tested against it.

use super::Visit;
use crate::math::Real;

/// The nearest primitive hit among `0..count`, where `hit(i, t_max)` returns the hit parameter
/// of primitive `i` if it is below `t_max`. Ties go to the lower index.
pub fn closest(
    count: usize,
    t_max: Real,
    mut hit: impl FnMut(u32, Real) -> Option<Real>,
) -> Option<(u32, Real)> {
    let mut best: Option<(u32, Real)> = None;
    let mut limit = t_max;
    for i in 0..count as u32 {
        if let Some(t) = hit(i, limit) {
            if t < limit {
                limit = t;
                best = Some((i, t));
            }
        }
    }
    best
}

/// Calls `visit` for every primitive until it says stop. Returns true when stopped.
pub fn visit_all(count: usize, mut visit: impl FnMut(u32) -> Visit) -> bool {
    (0..count as u32).any(|i| visit(i) == Visit::Stop)
}
