//! What the native figures share (bench, walk_profile, queries): the same random points.

use bloodstream_core::load::TriangleSoup;
use glam::DVec3;

/// Deterministic numbers in [0, 1) (a linear congruential generator).
pub fn generator(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = (s * 1103515245 + 12345) % 2147483648;
        s as f64 / 2147483648.0
    }
}

/// Points on the model (a random face, a random point of it), each coordinate moved by
/// up to ±`spread`. Faces are drawn from the file's own list (`soup`, scaled to meters
/// by `meters`), so the points do not depend on how the surface numbers its faces.
pub fn points_near(
    soup: &TriangleSoup,
    meters: f64,
    count: usize,
    spread: f64,
    seed: u64,
) -> Vec<DVec3> {
    let mut next = generator(seed);
    let faces = soup.triangles.len() as u32;
    let corner = |v: u32| soup.positions.get(v as usize).copied().unwrap_or_default() * meters;
    (0..count)
        .map(|_| {
            let face = ((next() * f64::from(faces)) as u32).min(faces.saturating_sub(1));
            let (mut u, mut v) = (next(), next());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            let triangle = soup
                .triangles
                .get(face as usize)
                .copied()
                .unwrap_or_default();
            let [a, b, c] = triangle.map(corner);
            let jitter = DVec3::new(next(), next(), next()) * 2.0 - 1.0;
            a * (1.0 - u - v) + b * u + c * v + jitter * spread
        })
        .collect()
}

/// Seconds this thread has run on a CPU (the machine is shared: wall time waits too).
#[allow(dead_code)] // each example is its own crate; queries times by the wall
pub fn cpu_s() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(0.0, |ns| ns / 1e9)
}
