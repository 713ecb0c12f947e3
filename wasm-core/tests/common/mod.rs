//! Analytic mesh builders and track checks shared by the surface and walk tests.
#![allow(dead_code)]

use bloodstream_core::load::TriangleSoup;
use bloodstream_core::surface::{Surface, SurfaceOptions};
use bloodstream_core::walk::{Stop, Track};
use glam::DVec3;

/// Deterministic random numbers (SplitMix64), so failures reproduce.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn direction(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            if v.length() > 0.1 && v.length() <= 1.0 {
                return v.normalize();
            }
        }
    }
}

pub fn soup(positions: &[DVec3], triangles: &[[u32; 3]]) -> TriangleSoup {
    TriangleSoup {
        positions: positions.to_vec(),
        triangles: triangles.to_vec(),
        ..Default::default()
    }
}

pub fn surface(soup: &TriangleSoup) -> Surface {
    Surface::new(soup, &SurfaceOptions::default()).expect("test mesh builds")
}

/// An (n+1)×(n+1) grid over [-1, 1]² in x/z, interior points jittered by up to
/// `jitter` cells, diagonals chosen at random: an irregular triangulation.
/// `height(x, z)` gives y (y is up). `keep(i, j)` may pin points (no jitter).
pub fn grid(
    n: u32,
    jitter: f64,
    rng: &mut Rng,
    pin: impl Fn(u32, u32) -> bool,
    height: impl Fn(f64, f64) -> f64,
) -> TriangleSoup {
    let cell = 2.0 / n as f64;
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (mut x, mut z) = (-1.0 + i as f64 * cell, -1.0 + j as f64 * cell);
            let interior = i > 0 && i < n && j > 0 && j < n;
            if interior && !pin(i, j) {
                x += rng.range(-jitter, jitter) * cell;
                z += rng.range(-jitter, jitter) * cell;
            }
            positions.push(DVec3::new(x, height(x, z), z));
        }
    }
    soup(&positions, &grid_triangles(n, rng))
}

pub fn grid_triangles(n: u32, rng: &mut Rng) -> Vec<[u32; 3]> {
    let id = |i: u32, j: u32| j * (n + 1) + i;
    let mut triangles = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if rng.unit() < 0.5 {
                triangles.extend([[a, b, c], [a, c, d]]);
            } else {
                triangles.extend([[a, b, d], [b, c, d]]);
            }
        }
    }
    triangles
}

/// The same grid mapped onto the unit disc (square → disc, smooth inside).
pub fn disc(n: u32, jitter: f64, rng: &mut Rng, height: impl Fn(f64, f64) -> f64) -> TriangleSoup {
    let mut s = grid(n, jitter, rng, |_, _| false, |_, _| 0.0);
    for p in s.positions.iter_mut() {
        let (u, v) = (p.x, p.z);
        let x = u * (1.0 - v * v / 2.0).sqrt();
        let z = v * (1.0 - u * u / 2.0).sqrt();
        *p = DVec3::new(x, height(x, z), z);
    }
    s
}

/// Flat shading: every triangle gets its own three vertices.
pub fn split_vertices(s: &TriangleSoup) -> TriangleSoup {
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for t in &s.triangles {
        let base = positions.len() as u32;
        positions.extend(t.iter().map(|&v| s.positions[v as usize]));
        triangles.push([base, base + 1, base + 2]);
    }
    TriangleSoup {
        positions,
        triangles,
        ..s.clone()
    }
}

/// Loads with default limits, external buffers looked up by path.
pub fn load_by_path(
    bytes: &[u8],
    resolver: impl Fn(&str) -> Option<Vec<u8>>,
) -> bloodstream_core::Result<TriangleSoup> {
    let by_path = |request: bloodstream_core::load::BufferRequest| Ok(resolver(request.path));
    bloodstream_core::load::load(bytes, &by_path, &Default::default())
}

/// A unit sphere (subdivided octahedron) with radial noise of relative size `noise`.
pub fn blob(subdivisions: u32, noise: f64, rng: &mut Rng) -> TriangleSoup {
    let octa = [
        DVec3::X,
        DVec3::NEG_X,
        DVec3::Y,
        DVec3::NEG_Y,
        DVec3::Z,
        DVec3::NEG_Z,
    ];
    let faces = [
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    let k = subdivisions.max(1);
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    let mut index = std::collections::HashMap::new();
    let mut vertex = |p: DVec3, positions: &mut Vec<DVec3>| -> u32 {
        let key = (p * 1e6).round().as_ivec3().to_array();
        *index.entry(key).or_insert_with(|| {
            positions.push(p);
            positions.len() as u32 - 1
        })
    };
    for [a, b, c] in faces.map(|f| f.map(|i| octa[i])) {
        let at =
            |i: u32, j: u32| a + (b - a) * (i as f64 / k as f64) + (c - a) * (j as f64 / k as f64);
        for i in 0..k {
            for j in 0..k - i {
                let p = [at(i, j), at(i + 1, j), at(i, j + 1)].map(|p| vertex(p, &mut positions));
                triangles.push(p);
                if i + j + 1 < k {
                    let q = [at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]
                        .map(|p| vertex(p, &mut positions));
                    triangles.push(q);
                }
            }
        }
    }
    for p in positions.iter_mut() {
        *p = p.normalize() * (1.0 + noise * rng.range(-1.0, 1.0));
    }
    soup(&positions, &triangles)
}

pub fn height(gravity: DVec3, p: DVec3) -> f64 {
    -p.dot(gravity.normalize())
}

/// Invariants every track must satisfy: contiguous, each segment strictly
/// downhill, every point on the surface, a terminating reason.
pub fn check_track(surface: &Surface, track: &Track, gravity: DVec3) {
    let tolerance = 1e-9 * surface.scale();
    let mut at = track.start;
    for (i, s) in track.segments.iter().enumerate() {
        assert!(
            s.from.distance(at) <= tolerance,
            "segment {i} starts away from the last end"
        );
        assert!(
            height(gravity, s.to) < height(gravity, s.from),
            "segment {i} does not go down: {} → {}",
            height(gravity, s.from),
            height(gravity, s.to)
        );
        assert!(
            s.slope.is_finite() && s.slope >= 0.0,
            "segment {i} slope {}",
            s.slope
        );
        let on = surface.point_position(&surface.closest_point(s.to));
        assert!(
            s.to.distance(on) <= tolerance,
            "segment {i} ends off the surface"
        );
        assert!(
            surface.point_position(&s.end).distance(s.to) <= tolerance,
            "segment {i} end point"
        );
        at = s.to;
    }
    assert!(
        track.stop != Stop::MaxSteps,
        "walk did not terminate in {} steps",
        track.steps
    );
}

pub fn end_of(track: &Track) -> DVec3 {
    track.segments.last().map_or(track.start, |s| s.to)
}
