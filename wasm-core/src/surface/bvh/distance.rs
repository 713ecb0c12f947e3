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
pub(super) fn pair_distances(p: DVec3, [a, b]: &[Node; 2]) -> [f64; 2] {
    use core::arch::wasm32::*;
    let ([a_lo, a_hi], [b_lo, b_hi]) = (a.bounds(), b.bounds());
    let zero = f64x2_splat(0.0);
    // x·x + y·y + z·z, left to right, as `DVec3::length_squared`.
    let mut sum: Option<v128> = None;
    for (((&a_lo, &a_hi), (&b_lo, &b_hi)), p) in a_lo
        .iter()
        .zip(&a_hi)
        .zip(b_lo.iter().zip(&b_hi))
        .zip(p.to_array())
    {
        let lo = f64x2(f64::from(a_lo), f64::from(b_lo));
        let hi = f64x2(f64::from(a_hi), f64::from(b_hi));
        let p = f64x2_splat(p);
        // upper(upper(min − p, 0), p − max): `x > y ? x : y` is pmax(y, x).
        let d = f64x2_pmax(f64x2_sub(p, hi), f64x2_pmax(zero, f64x2_sub(lo, p)));
        let square = f64x2_mul(d, d);
        sum = Some(sum.map_or(square, |s| f64x2_add(s, square)));
    }
    let sum = sum.unwrap_or(zero);
    [f64x2_extract_lane::<0>(sum), f64x2_extract_lane::<1>(sum)]
}
