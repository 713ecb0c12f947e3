//! A BVH pair's two boxes as the two lanes of WASM SIMD vectors (first box, second
//! box), for the tests that take both at once (`ray/slab.rs`, `distance.rs`).

use super::Node;
use core::arch::wasm32::{f64x2, v128};

/// Per axis, the two boxes' lower sides and their upper sides, widened to f64.
#[inline(always)]
pub(crate) fn pair_lanes([a, b]: &[Node; 2]) -> [(v128, v128); 3] {
    let wide = |a: [f32; 3], b: [f32; 3]| {
        let ([ax, ay, az], [bx, by, bz]) = (a, b);
        [(ax, bx), (ay, by), (az, bz)].map(|(x, y)| f64x2(f64::from(x), f64::from(y)))
    };
    let ([lx, ly, lz], [hx, hy, hz]) = (wide(a.lo, b.lo), wide(a.hi, b.hi));
    [(lx, hx), (ly, hy), (lz, hz)]
}
