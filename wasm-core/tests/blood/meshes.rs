//! Scenes for blood: a box over a plate, a sphere, a bowl.

use super::common::{soup, surface};
use bloodstream_core::surface::Surface;
use glam::DVec3;

/// A closed 10 cm box, its bottom at y = 0.05, over a 40 cm square plate at y = 0.
pub fn box_over_plate() -> Surface {
    let (lo, hi) = (DVec3::new(-0.05, 0.05, -0.05), DVec3::new(0.05, 0.15, 0.05));
    let corner = |i: u32| {
        DVec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    };
    let mut positions: Vec<DVec3> = (0..8).map(corner).collect();
    // Outward-facing quads of the box, as corner ids.
    let quads = [
        [0, 4, 6, 2], // -x
        [1, 3, 7, 5], // +x
        [0, 1, 5, 4], // -y (the underside)
        [2, 6, 7, 3], // +y
        [0, 2, 3, 1], // -z
        [4, 5, 7, 6], // +z
    ];
    let mut triangles: Vec<[u32; 3]> = quads
        .iter()
        .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
        .collect();
    let base = positions.len() as u32;
    for (x, z) in [(-0.2, -0.2), (0.2, -0.2), (0.2, 0.2), (-0.2, 0.2)] {
        positions.push(DVec3::new(x, 0.0, z));
    }
    triangles.extend([[base, base + 2, base + 1], [base, base + 3, base + 2]]);
    surface(&soup(&positions, &triangles))
}

/// A UV sphere of radius `r` centred at `centre`, outward normals.
pub fn sphere(r: f64, centre: DVec3, rings: u32, segments: u32) -> Surface {
    let mut positions = vec![centre + DVec3::Y * r];
    for i in 1..rings {
        let phi = std::f64::consts::PI * i as f64 / rings as f64;
        for j in 0..segments {
            let theta = std::f64::consts::TAU * j as f64 / segments as f64;
            let d = DVec3::new(phi.sin() * theta.cos(), phi.cos(), phi.sin() * theta.sin());
            positions.push(centre + d * r);
        }
    }
    positions.push(centre - DVec3::Y * r);
    let bottom = positions.len() as u32 - 1;
    let ring = |i: u32, j: u32| 1 + (i - 1) * segments + j % segments;
    let mut triangles = Vec::new();
    for j in 0..segments {
        triangles.push([0, ring(1, j + 1), ring(1, j)]);
        triangles.push([bottom, ring(rings - 1, j), ring(rings - 1, j + 1)]);
        for i in 1..rings - 1 {
            let (a, b, c, d) = (
                ring(i, j),
                ring(i, j + 1),
                ring(i + 1, j + 1),
                ring(i + 1, j),
            );
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    surface(&soup(&positions, &triangles))
}

/// The first hit of a ray, by testing every triangle (independent of the BVH).
pub fn brute_force_ray(s: &Surface, origin: DVec3, direction: DVec3) -> Option<DVec3> {
    let mut best: Option<f64> = None;
    for f in 0..s.face_count() {
        let [a, b, c] = s.corners(f);
        let n = (b - a).cross(c - a);
        let denom = n.dot(direction);
        if denom.abs() < 1e-15 {
            continue;
        }
        let t = n.dot(a - origin) / denom;
        if t <= 1e-9 {
            continue;
        }
        let p = origin + direction * t;
        let inside = [(a, b), (b, c), (c, a)]
            .iter()
            .all(|&(u, v)| (v - u).cross(p - u).dot(n) >= -1e-12);
        if inside && best.is_none_or(|bt| t < bt) {
            best = Some(t);
        }
    }
    best.map(|t| origin + direction * t)
}

/// A square bowl y = a·(x² + z²) over [−half, half]², normals up (open at its rim).
pub fn bowl(a: f64, half: f64, n: u32) -> Surface {
    let mut positions = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, z) = (
                -half + 2.0 * half * i as f64 / n as f64,
                -half + 2.0 * half * j as f64 / n as f64,
            );
            positions.push(DVec3::new(x, a * (x * x + z * z), z));
        }
    }
    let id = |i: u32, j: u32| j * (n + 1) + i;
    let mut triangles = Vec::new();
    for j in 0..n {
        for i in 0..n {
            triangles.push([id(i, j), id(i, j + 1), id(i + 1, j)]);
            triangles.push([id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)]);
        }
    }
    surface(&soup(&positions, &triangles))
}
