//! Slab tests: where a ray enters a BVH pair's two boxes, both at once.
//!
//! Per axis the slab's near side is picked by the direction's sign (`backward`), so
//! no swap per box; an axis whose slab gives NaN (0 · ∞: the ray runs in a face of
//! the box) does not constrain, as a NaN fails both comparisons (the same answers
//! as testing for it). In WASM with SIMD the two boxes are the two lanes of each
//! vector: V8 turns a scalar f64 select into a branch (on x64 there is no scalar
//! conditional move for floats), `f64x2.pmax` into one `maxpd`. Both give the same
//! answers bit for bit: the same subtractions and products, and `pmax`/`pmin` are
//! the comparisons written out (`a < b ? b : a`), not IEEE `max`/`min`.

use crate::surface::bvh::Node;
use glam::{BVec3, DVec3};

/// One ray's slab constants, made once per ray.
pub(super) struct Slabs {
    #[cfg(not(target_feature = "simd128"))]
    origin: DVec3,
    #[cfg(not(target_feature = "simd128"))]
    inverse: DVec3,
    #[cfg(target_feature = "simd128")]
    lanes: [(core::arch::wasm32::v128, core::arch::wasm32::v128); 3],
    backward: BVec3,
}

impl Slabs {
    pub(super) fn new(origin: DVec3, inverse: DVec3, backward: BVec3) -> Slabs {
        Slabs {
            #[cfg(not(target_feature = "simd128"))]
            origin,
            #[cfg(not(target_feature = "simd128"))]
            inverse,
            #[cfg(target_feature = "simd128")]
            lanes: [
                (origin.x, inverse.x),
                (origin.y, inverse.y),
                (origin.z, inverse.z),
            ]
            .map(|(o, i)| {
                use core::arch::wasm32::f64x2_splat;
                (f64x2_splat(o), f64x2_splat(i))
            }),
            backward,
        }
    }

    /// Where the ray enters each box of `pair`, if it meets it for some t in [0, limit].
    #[cfg(not(target_feature = "simd128"))]
    #[inline(always)]
    pub(super) fn entries(&self, pair: &[Node; 2], limit: f64) -> [Option<f64>; 2] {
        // (Not `pair.map`: that was not inlined, and took 45 % of a native ray cast's
        // instructions.)
        let [a, b] = pair;
        [
            self.entry(a.min(), a.max(), limit),
            self.entry(b.min(), b.max(), limit),
        ]
    }

    #[cfg(not(target_feature = "simd128"))]
    #[inline(always)]
    fn entry(&self, min: DVec3, max: DVec3, limit: f64) -> Option<f64> {
        let near_side = DVec3::select(self.backward, max, min);
        let far_side = DVec3::select(self.backward, min, max);
        let a = (near_side - self.origin) * self.inverse;
        let b = (far_side - self.origin) * self.inverse;
        // Written out, axis by axis: each a select (a maximum or minimum instruction;
        // f64::min/max are libm calls in WASM).
        let later = |t: f64, near: f64| if t > near { t } else { near };
        let sooner = |t: f64, far: f64| if t < far { t } else { far };
        let near = later(a.z, later(a.y, later(a.x, 0.0)));
        let far = sooner(b.z, sooner(b.y, sooner(b.x, limit)));
        (near <= far).then_some(near)
    }

    /// `entries`, the two boxes in the two lanes.
    #[cfg(target_feature = "simd128")]
    #[inline(always)]
    pub(super) fn entries(&self, pair: &[Node; 2], limit: f64) -> [Option<f64>; 2] {
        use core::arch::wasm32::*;
        let mut near = f64x2_splat(0.0);
        let mut far = f64x2_splat(limit);
        let sides = [self.backward.x, self.backward.y, self.backward.z];
        let boxes = crate::surface::bvh::lanes::pair_lanes(pair);
        for ((&(lo, hi), &(origin, inverse)), backward) in boxes.iter().zip(&self.lanes).zip(sides)
        {
            let (near_side, far_side) = if backward { (hi, lo) } else { (lo, hi) };
            let t_near = f64x2_mul(f64x2_sub(near_side, origin), inverse);
            let t_far = f64x2_mul(f64x2_sub(far_side, origin), inverse);
            // `t > near ? t : near` and `t < far ? t : far`, as in the scalar test.
            near = f64x2_pmax(near, t_near);
            far = f64x2_pmin(far, t_far);
        }
        let meets = f64x2_le(near, far);
        [
            (i64x2_extract_lane::<0>(meets) != 0).then(|| f64x2_extract_lane::<0>(near)),
            (i64x2_extract_lane::<1>(meets) != 0).then(|| f64x2_extract_lane::<1>(near)),
        ]
    }
}
