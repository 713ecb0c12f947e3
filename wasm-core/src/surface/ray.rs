//! Ray casts against the surface through its BVH: where a falling drop lands,
//! what a click picks. Exact Möller–Trumbore per triangle, slab tests per box.

use super::bvh::Bvh;
use super::{Surface, SurfacePoint};
use glam::DVec3;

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
        let (face, t, bary) = self.bvh.ray(
            origin,
            direction,
            max_distance,
            &self.positions,
            &self.triangles,
        )?;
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
    pub(crate) fn ray(
        &self,
        origin: DVec3,
        direction: DVec3,
        max_t: f64,
        positions: &[DVec3],
        triangles: &[[u32; 3]],
    ) -> Option<(u32, f64, DVec3)> {
        let inverse = direction.recip();
        let mut best: Option<(u32, f64, DVec3)> = None;
        let mut stack = vec![0usize];
        while let Some(index) = stack.pop() {
            let Some(node) = self.node(index) else {
                continue;
            };
            let limit = best.map_or(max_t, |(_, t, _)| t);
            if !slab_hit(origin, inverse, node.min, node.max, limit) {
                continue;
            }
            if node.count == 0 {
                stack.extend([node.first as usize, node.first as usize + 1]);
                continue;
            }
            for &face in self.leaf(node) {
                let Some(t) = triangles.get(face as usize) else {
                    continue;
                };
                let [a, b, c] = t.map(|v| positions.get(v as usize).copied().unwrap_or_default());
                if let Some((t, bary)) = intersect(origin, direction, a, b, c) {
                    if t <= limit && best.is_none_or(|(_, bt, _)| t < bt) {
                        best = Some((face, t, bary));
                    }
                }
            }
        }
        best
    }
}

/// Whether the ray meets the box for some t in [0, limit].
fn slab_hit(origin: DVec3, inverse: DVec3, min: DVec3, max: DVec3, limit: f64) -> bool {
    let a = (min - origin) * inverse;
    let b = (max - origin) * inverse;
    // NaN (0 · ∞ on a face of the box) counts as inside: min/max drop NaN.
    let near = a.min(b).max_element().max(0.0);
    let far = a.max(b).min_element().min(limit);
    near <= far
}

/// Möller–Trumbore: t > 0 and the barycentrics of the hit, either side of the face.
fn intersect(
    origin: DVec3,
    direction: DVec3,
    a: DVec3,
    b: DVec3,
    c: DVec3,
) -> Option<(f64, DVec3)> {
    let (e1, e2) = (b - a, c - a);
    let p = direction.cross(e2);
    let det = e1.dot(p);
    if det.abs() <= f64::EPSILON * e1.length() * e2.length() * direction.length() {
        return None;
    }
    let s = origin - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = direction.dot(q) / det;
    let t = e2.dot(q) / det;
    let inside = (0.0..=1.0).contains(&u) && v >= 0.0 && u + v <= 1.0;
    (inside && t > 0.0 && t.is_finite()).then(|| (t, DVec3::new(1.0 - u - v, u, v)))
}
