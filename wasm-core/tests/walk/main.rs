//! The walk on analytic surfaces: where the track goes, why it stops, and the
//! invariants every track keeps (downhill, on the surface, terminating).

#[path = "../common/mod.rs"]
mod common;
mod corpus;
mod invariance;
mod limits;
mod nodes;
mod robustness;
mod shapes;

use bloodstream_core::load::TriangleSoup;
use bloodstream_core::surface::{Surface, SurfacePoint};
use bloodstream_core::walk::{trace, Carrier, Step, Stop, Track, WalkOptions, Walker};
use common::{check_track, end_of, height, soup, surface, Rng};
use glam::{DMat3, DQuat, DVec3};

pub const DOWN: DVec3 = DVec3::NEG_Y;

pub fn options(gravity: DVec3) -> WalkOptions {
    WalkOptions {
        gravity,
        ..WalkOptions::default()
    }
}

/// Droplet dropped above (x, z): the closest surface point to a point high above.
pub fn start_above(s: &Surface, x: f64, z: f64) -> SurfacePoint {
    let hit = s.closest_point(DVec3::new(x, 10.0, z));
    s.closest_point(DVec3::new(x, s.point_position(&hit).y, z))
}

/// Rebuilds y = f(x, z) after snapping x and z to multiples of 2⁻¹², so that a
/// linear f is exact in f32 and the mesh is exactly what the test says it is.
pub fn exact_heights(mut s: TriangleSoup, f: impl Fn(f64, f64) -> f64) -> TriangleSoup {
    let q = |v: f64| (v * 4096.0).round() / 4096.0;
    for p in s.positions.iter_mut() {
        let (x, z) = (q(p.x), q(p.z));
        *p = DVec3::new(x, f(x, z), z);
    }
    s
}

pub fn paraboloid(n: u32, seed: u64) -> TriangleSoup {
    common::disc(n, 0.3, &mut Rng(seed), |x, z| 0.5 * (x * x + z * z))
}

pub fn points(track: &Track) -> Vec<DVec3> {
    std::iter::once(track.start)
        .chain(track.segments.iter().map(|s| s.to))
        .collect()
}

pub fn distance_to_polyline(p: DVec3, line: &[DVec3]) -> f64 {
    line.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let t = ((p - a).dot(b - a) / (b - a).length_squared().max(1e-300)).clamp(0.0, 1.0);
            p.distance(a + (b - a) * t)
        })
        .fold(
            line.first().map_or(f64::INFINITY, |a| p.distance(*a)),
            f64::min,
        )
}
