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

/// Seconds this thread has run on a CPU (Linux: /proc/thread-self/schedstat), so that
/// time other processes take on a shared machine does not count; elsewhere `None`.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = stat.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// How long a run took, in seconds.
// Each example is a crate of its own, and not every one reads both.
#[allow(dead_code)]
pub struct Spent {
    pub wall: f64,
    /// On this thread's CPU; the wall time where the system does not report it.
    pub cpu: f64,
}

/// `run`'s result and how long it took.
pub fn timed<T>(run: impl FnOnce() -> T) -> (T, Spent) {
    let (t, cpu) = (std::time::Instant::now(), cpu_seconds());
    let out = run();
    let wall = t.elapsed().as_secs_f64();
    let cpu = cpu.zip(cpu_seconds()).map_or(wall, |(a, b)| b - a);
    (out, Spent { wall, cpu })
}
