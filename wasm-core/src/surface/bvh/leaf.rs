//! A leaf's own frame: a box turned to the leaf's faces (one axis along their
//! mean normal), which hugs a patch of surface far closer than the axis-aligned
//! box around it does. A query tests it before reading the leaf's faces: near a
//! surface most leaves whose axis-aligned box is in reach are not (on the bench
//! organ, with leaves of 8 and no frames, the closest point opened 17 leaves a
//! query and read 134 faces).

use glam::{DVec3, Vec3};

/// A leaf's turned box: `{x : lo ≤ axes·(x − centre) ≤ hi}`
/// (per axis). Two axes are stored, unit vectors rounded to f32, and the third is
/// their cross product, worked out the same way when the box is measured and when
/// it is asked: near enough orthonormal for `distance_squared_below`, and the box
/// holds every corner, widened by a margin for rounding. 64 bytes, aligned: a
/// query reads one cache line a leaf (a closest point tests some 14 leaves).
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
pub(crate) struct Leaf {
    centre: [f32; 3],
    normal: [f32; 3],
    across: [f32; 3],
    lo: [f32; 3],
    hi: [f32; 3],
}

/// The rounded axes are orthonormal to within ~1e-6 (f32), so the squared
/// distance to the turned box is at least its sum of squared excesses shrunk by
/// this (a generous allowance).
const SHRINK: f64 = 1.0 - 1e-5;

impl Leaf {
    /// The frame of a leaf's faces, whose corners are `faces`, and their axis-aligned
    /// box. This runs for every leaf at every load, so it is cheap: the normal from
    /// three faces (a leaf is a small, nearly flat patch), and each corner measured
    /// along the three axes and the coordinate axes in one pass.
    pub(crate) fn new(faces: &[[DVec3; 3]]) -> (Leaf, (DVec3, DVec3)) {
        let face = |k: usize| faces.get(k).copied().unwrap_or_default();
        let n = faces.len();
        let normal: DVec3 = [0, n / 2, n.saturating_sub(1)]
            .map(|i| {
                let [a, b, c] = face(i);
                (b - a).cross(c - a)
            })
            .iter()
            .sum();
        let [corner, _, _] = face(0);
        let centre = corner.as_vec3();
        let [normal, across] = frame(normal).map(|a| a.as_vec3());
        let axes = axes(normal, across);
        let offset_from = centre.as_dvec3();
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        let (mut lowest, mut highest) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        // In place, per coordinate: in WASM this measured 4-9 ms faster over the
        // bench organ's leaves than `lower`/`upper`, which build vectors.
        let widen = |low: &mut [f64; 3], high: &mut [f64; 3], x: [f64; 3]| {
            for ((low, high), x) in low.iter_mut().zip(high.iter_mut()).zip(x) {
                if x < *low {
                    *low = x;
                }
                if x > *high {
                    *high = x;
                }
            }
        };
        for k in 0..n {
            for p in face(k) {
                let offset = p - offset_from;
                widen(&mut lo, &mut hi, axes.map(|a| a.dot(offset)));
                widen(&mut lowest, &mut highest, p.to_array());
            }
        }
        let (lowest, highest) = (DVec3::from_array(lowest), DVec3::from_array(highest));
        // Rounding of the offsets and dot products, here and in the queries, is
        // far below a billionth of the coordinates' magnitude.
        let reach = super::super::upper(lowest.abs(), highest.abs())
            .max_element()
            .max(offset_from.abs().max_element());
        let margin = 1e-9 * reach + f64::MIN_POSITIVE;
        let leaf = Leaf {
            centre: centre.to_array(),
            normal: normal.to_array(),
            across: across.to_array(),
            lo: lo.map(|x| super::f32_below(x - margin)),
            hi: hi.map(|x| super::f32_above(x + margin)),
        };
        (leaf, (lowest, highest))
    }

    /// A lower bound of the squared distance from `p` to the leaf's faces.
    #[inline]
    pub(crate) fn distance_squared_below(&self, p: DVec3) -> f64 {
        let offset = p - Vec3::from_array(self.centre).as_dvec3();
        let axes = axes(Vec3::from_array(self.normal), Vec3::from_array(self.across));
        let mut sum = 0.0;
        for ((&lo, &hi), axis) in self.lo.iter().zip(&self.hi).zip(axes) {
            let t = axis.dot(offset);
            let (lo, hi) = (f64::from(lo), f64::from(hi));
            let excess = if t < lo {
                lo - t
            } else if t > hi {
                t - hi
            } else {
                0.0
            };
            sum += excess * excess;
        }
        sum * SHRINK
    }
}

/// The three axes of a frame from the two stored: the third is their cross product.
#[inline(always)]
fn axes(normal: Vec3, across: Vec3) -> [DVec3; 3] {
    let (u, v) = (normal.as_dvec3(), across.as_dvec3());
    [u, v, u.cross(v)]
}

/// Two orthonormal axes, the first along `normal` (the coordinate axes when it is
/// zero or not finite: the turned box is then the axis-aligned one).
fn frame(normal: DVec3) -> [DVec3; 2] {
    let Some(n) = normal.try_normalize() else {
        return [DVec3::X, DVec3::Y];
    };
    [n, n.any_orthonormal_pair().0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::triangle::nearest_on_triangle;

    /// The bound is a lower bound: never above the squared distance to any face
    /// of the leaf, for flat, tilted, far-off and degenerate leaves, and points
    /// near, on and far from them.
    #[test]
    fn the_turned_box_never_bounds_above_a_face() {
        let mut next = crate::test_numbers::centred(7);
        for round in 0..400 {
            let offset = [0.0, 1e5, -3e7][round % 3];
            let centre = DVec3::splat(offset) + DVec3::new(next(), next(), next());
            let tilt = DVec3::new(next(), next(), next()) * 0.02 * (round % 4) as f64;
            let faces: Vec<[DVec3; 3]> = (0..1 + round % 8)
                .map(|_| {
                    [0; 3].map(|_| {
                        let (u, v) = (next() * 0.1, next() * 0.1);
                        let flat = if round % 5 == 0 { 0.0 } else { 0.001 * next() };
                        centre + DVec3::new(u, v, flat) + tilt * (u + v)
                    })
                })
                .collect();
            let corners = faces.iter().flatten();
            let lowest = corners.clone().fold(DVec3::INFINITY, |m, &p| m.min(p));
            let highest = corners.fold(DVec3::NEG_INFINITY, |m, &p| m.max(p));
            let (leaf, bound) = Leaf::new(&faces);
            assert_eq!(bound, (lowest, highest), "the box of the corners");
            for k in 0..20 {
                let reach = [0.0, 1e-6, 0.01, 0.3, 1e3][k % 5];
                let p = match k % 7 {
                    // On a corner or inside a face: distance 0.
                    0 => faces[0][k % 3],
                    1 => (faces[0][0] + faces[0][1] + faces[0][2]) / 3.0,
                    _ => centre + DVec3::new(next(), next(), next()) * reach,
                };
                let below = leaf.distance_squared_below(p);
                for &face in &faces {
                    let d = p.distance_squared(nearest_on_triangle(p, face).1);
                    assert!(
                        below <= d,
                        "round {round}, point {k}: bound {below} above {d}"
                    );
                }
            }
        }
    }
}
