//! Ray casts against the surface through its BVH: where a falling drop lands,
//! what a click picks. Exact Möller–Trumbore per triangle, slab tests per box.

mod slab;

use super::bvh::{Bvh, ROOT};
use super::{Surface, SurfacePoint};
use glam::{BVec3, DVec3};
use slab::Slabs;

/// The first surface point a ray meets, and how far along it (in ray lengths).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayHit {
    pub point: SurfacePoint,
    pub position: DVec3,
    pub distance: f64,
}

impl Surface {
    /// The first hit of the ray `origin + t·direction`, 0 < t ≤ `max_distance`
    /// (`direction` need not be unit; `distance` is in its lengths). Faces are hit
    /// from either side.
    pub fn ray_cast(&self, origin: DVec3, direction: DVec3, max_distance: f64) -> Option<RayHit> {
        if !(origin.is_finite() && direction.is_finite()) || direction == DVec3::ZERO {
            return None;
        }
        let (face, t, bary) = self
            .bvh
            .ray(origin, direction, max_distance, &self.positions)?;
        let point = self.snap(SurfacePoint::Face { face, bary })?;
        Some(RayHit {
            point,
            position: origin + direction * t,
            distance: t,
        })
    }
}

impl Bvh {
    /// Nearest (face, t, barycentrics) along the ray within `max_t`.
    #[inline(never)]
    pub(crate) fn ray(
        &self,
        origin: DVec3,
        direction: DVec3,
        max_t: f64,
        positions: &[DVec3],
    ) -> Option<(u32, f64, DVec3)> {
        let inverse = direction.recip();
        // Negative (−0 too: its inverse is −∞): the slab is entered from its max
        // side. One walk per octant, so that no box picks its sides at run time.
        let ray = (origin, direction, inverse, max_t);
        match inverse.to_array().map(f64::is_sign_negative) {
            [false, false, false] => self.ray_in::<false, false, false>(ray, positions),
            [false, false, true] => self.ray_in::<false, false, true>(ray, positions),
            [false, true, false] => self.ray_in::<false, true, false>(ray, positions),
            [false, true, true] => self.ray_in::<false, true, true>(ray, positions),
            [true, false, false] => self.ray_in::<true, false, false>(ray, positions),
            [true, false, true] => self.ray_in::<true, false, true>(ray, positions),
            [true, true, false] => self.ray_in::<true, true, false>(ray, positions),
            [true, true, true] => self.ray_in::<true, true, true>(ray, positions),
        }
    }

    /// `ray` for a direction whose components are negative where `X`, `Y`, `Z`.
    fn ray_in<const X: bool, const Y: bool, const Z: bool>(
        &self,
        (origin, direction, inverse, max_t): (DVec3, DVec3, DVec3, f64),
        positions: &[DVec3],
    ) -> Option<(u32, f64, DVec3)> {
        let slabs = Slabs::new(origin, inverse, BVec3::new(X, Y, Z));
        let mut best: Option<(u32, f64, DVec3)> = None;
        // (node, where the ray enters its box): nearer boxes are visited first, so
        // the first hits found cut off the boxes behind them. A fixed array, no
        // allocation per ray: each level leaves at most one box behind.
        let mut stack = Stack::new();
        stack.push(ROOT, 0.0);
        while let Some(((first, count), enters)) = stack.pop() {
            let limit = best.map_or(max_t, |(_, t, _)| t);
            if enters > limit {
                continue;
            }
            if count == 0 {
                let Some(pair) = self.pair(first) else {
                    continue;
                };
                let [ea, eb] = slabs.entries(pair, limit);
                let [a, b] = pair.map(|n| (n.first, n.count));
                match (ea, eb) {
                    (Some(ta), Some(tb)) if ta <= tb => {
                        stack.push(b, tb);
                        stack.push(a, ta);
                    }
                    (Some(ta), Some(tb)) => {
                        stack.push(a, ta);
                        stack.push(b, tb);
                    }
                    (Some(ta), None) => stack.push(a, ta),
                    (None, Some(tb)) => stack.push(b, tb),
                    (None, None) => {}
                }
                continue;
            }
            // (The leaf's turned box is not tested: a ray that reaches a leaf's
            // box mostly meets its faces, and the test cost more than it saved.)
            let Some((start, faces)) = self.leaf_run(first, count) else {
                continue;
            };
            for (k, t) in faces.iter().enumerate() {
                let [a, b, c] = t.map(|v| positions.get(v as usize).copied().unwrap_or_default());
                if let Some((t, bary)) = intersect(origin, direction, a, b, c) {
                    let limit = best.map_or(max_t, |(_, t, _)| t);
                    if t <= limit && best.is_none_or(|(_, bt, _)| t < bt) {
                        best = Some((self.face(start + k), t, bary));
                    }
                }
            }
        }
        best
    }
}

/// Nodes still to visit, with where the ray enters them. A split halves a cell
/// of the 30-bit centroid grid or, within one cell, the faces, so the build's
/// trees are at most 30 + 32 levels deep and a query holds at most 63 entries;
/// a push past the end (impossible) is dropped rather than trapping.
pub(crate) struct Stack {
    items: [((u32, u32), f64); 64],
    len: usize,
}

impl Stack {
    pub(crate) fn new() -> Stack {
        Stack {
            items: [((0, 0), 0.0); 64],
            len: 0,
        }
    }

    #[inline]
    pub(crate) fn push(&mut self, index: (u32, u32), key: f64) {
        if let Some(slot) = self.items.get_mut(self.len) {
            *slot = (index, key);
            self.len += 1;
        }
    }

    #[inline]
    pub(crate) fn pop(&mut self) -> Option<((u32, u32), f64)> {
        self.len = self.len.checked_sub(1)?;
        self.items.get(self.len).copied()
    }
}

/// Möller–Trumbore: t > 0 and the barycentrics of the hit, either side of the face.
/// Rejects as soon as one coordinate falls outside, before computing the rest; the
/// parallel test compares squares (no square roots per face).
pub(crate) fn intersect(
    origin: DVec3,
    direction: DVec3,
    a: DVec3,
    b: DVec3,
    c: DVec3,
) -> Option<(f64, DVec3)> {
    let (e1, e2) = (b - a, c - a);
    let p = direction.cross(e2);
    let det = e1.dot(p);
    let s = origin - a;
    // Most faces a ray reaches are missed: rejected here without a division, by
    // margins wide enough that only what the exact test below rejects is.
    // (Not `signum`: its NaN test costs, and a NaN `size` passes every face on
    // to the exact test either way.)
    let (sign, size) = (1.0f64.copysign(det), det.abs());
    let u_scaled = s.dot(p) * sign;
    if u_scaled < -1e-9 * size || u_scaled > (1.0 + 1e-9) * size {
        return None;
    }
    let q = s.cross(e1);
    let v_scaled = direction.dot(q) * sign;
    if v_scaled < -1e-9 * size || u_scaled + v_scaled > (1.0 + 1e-9) * size {
        return None;
    }
    let scale = e1.length_squared() * e2.length_squared() * direction.length_squared();
    // |det| ≤ ε·|e1|·|e2|·|d|, squared; NaN falls through to the NaN checks below.
    if det * det <= f64::EPSILON * f64::EPSILON * scale {
        return None;
    }
    let u = s.dot(p) / det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let v = direction.dot(q) / det;
    if !(v >= 0.0 && u + v <= 1.0) {
        return None;
    }
    let t = e2.dot(q) / det;
    (t > 0.0 && t.is_finite()).then(|| (t, DVec3::new(1.0 - u - v, u, v)))
}
