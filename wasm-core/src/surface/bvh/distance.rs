//! The squared distances from a point to a pair's two boxes, both at once. In WASM
//! with SIMD the two boxes are the two lanes of each vector: V8 turns a scalar
//! f64 select into a branch (x64 has no scalar conditional move for floats),
//! `f64x2.pmax` into one `maxpd`. Both give the same answers bit for bit (`pmax`
//! is the comparison written out, `a < b ? b : a`, not IEEE `max`).

use super::Node;
use glam::DVec3;

/// The squared distance from `p` to each box of `pair` (0 inside).
#[cfg(not(target_feature = "simd128"))]
#[inline(always)]
pub(super) fn pair_distances(p: DVec3, pair: &[Node; 2]) -> [f64; 2] {
    pair.map(|n| box_distance_squared(p, n.min(), n.max()))
}

#[cfg(not(target_feature = "simd128"))]
fn box_distance_squared(p: DVec3, min: DVec3, max: DVec3) -> f64 {
    let d = crate::surface::upper(crate::surface::upper(min - p, DVec3::ZERO), p - max);
    d.length_squared()
}

/// `pair_distances`, the two boxes in the two lanes.
#[cfg(target_feature = "simd128")]
#[inline(always)]
pub(super) fn pair_distances(p: DVec3, pair: &[Node; 2]) -> [f64; 2] {
    use core::arch::wasm32::*;
    // upper(upper(min − p, 0), p − max), squared: `x > y ? x : y` is pmax(y, x).
    let square = |(lo, hi): (v128, v128), p: f64| {
        let p = f64x2_splat(p);
        let d = f64x2_pmax(
            f64x2_sub(p, hi),
            f64x2_pmax(f64x2_splat(0.0), f64x2_sub(lo, p)),
        );
        f64x2_mul(d, d)
    };
    let ([x, y, z], [px, py, pz]) = (super::lanes::pair_lanes(pair), p.to_array());
    // x·x + y·y + z·z, left to right, as `DVec3::length_squared`.
    let sum = f64x2_add(f64x2_add(square(x, px), square(y, py)), square(z, pz));
    [f64x2_extract_lane::<0>(sum), f64x2_extract_lane::<1>(sum)]
}
